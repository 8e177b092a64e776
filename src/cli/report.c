/* floqtrack — the command-line tool: plots of the written tables and the headline figures on
 * stdout. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "output/output.h"

/* The gnuplot script drawn from each table (plots/<script>, images <base>.png and .svg): the
 * first entry of a table whose column is NULL or one the table has (the two-rail tables of
 * the same names have their own columns and scripts). */
static const struct {
    const char *table, *column, *script, *base;
} plots[] = {
    {"bands.csv", "family", "dispersion_two_rail.gp", "dispersion"},
    {"bands.csv", NULL, "dispersion.gp", "dispersion"},
    {"receptance.csv", "response_rail", "receptance_two_rail.gp", "receptance"},
    {"receptance.csv", NULL, "receptance.gp", "receptance"},
    {"decay_rate.csv", "in_phase_db_per_m", "decay_rate_two_rail.gp", "decay_rate"},
    {"decay_rate.csv", NULL, "decay_rate.gp", "decay_rate"},
    {"sleeper_response.csv", NULL, "sleeper_response.gp", "sleeper_response"},
    {"regions.csv", NULL, "regions.gp", "regions"},
    {"moving_response.csv", NULL, "moving_response.gp", "moving_response"},
    {"contact_vs_speed.csv", NULL, "contact_vs_speed.gp", "contact_vs_speed"},
    {"crosscheck.csv", NULL, "crosscheck.gp", "crosscheck"},
    {"periodic_response.csv", NULL, "periodic_response.gp", "periodic_response"},
    {"periodic_oscillating.csv", NULL, "periodic_oscillating.gp", "periodic_oscillating"},
    {"moving_profile.csv", NULL, "moving_profile.gp", "moving_profile"},
};

/* 1 when a plot entry fits the table: it names no column, or one the table has. */
static int fits(const ft_table *t, const char *column)
{
    return !column || ft_table_find_column(t, column, NULL) == FT_OK;
}

/* 1 once gnuplot was found missing: said once, then no more plots are tried. */
static int no_gnuplot;
static pthread_mutex_t no_gnuplot_lock = PTHREAD_MUTEX_INITIALIZER;

/* Render one plot into the staged folder dir; 1 if it failed (message printed), CLI_PLOTS_NO_SPACE
 * if it failed because the disk is full (nothing printed), 0 if it was
 * drawn or gnuplot is missing (a warning, said once: --no-plot is the way to say "no plots"). */
static int render(const char *script, const char *dir, const char *title, const char *base)
{
    char err[1024];
    pthread_mutex_lock(&no_gnuplot_lock);
    const int missing = no_gnuplot;
    pthread_mutex_unlock(&no_gnuplot_lock);
    if (missing)
        return 0;
    const ft_status st = ft_plot_render(script, dir, title, base, err, sizeof err);
    if (st == FT_ERR_UNSUPPORTED) {
        pthread_mutex_lock(&no_gnuplot_lock);
        const int first = !no_gnuplot;
        no_gnuplot = 1;
        pthread_mutex_unlock(&no_gnuplot_lock);
        if (first)
            cli_eprint("floqtrack: warning: no plots: %s\n", err);
        return 0;
    }
    if (st == FT_ERR_IO && !strncmp(err, FT_OUTPUT_NO_SPACE, strlen(FT_OUTPUT_NO_SPACE)))
        return CLI_PLOTS_NO_SPACE; /* an I/O failure of the whole output: the caller says so */
    if (st != FT_OK)
        cli_eprint("floqtrack: plot %s not drawn: %s\n", base, err);
    return st != FT_OK;
}

int cli_render_case(const char *dir, const char *title, const ft_run *run)
{
    int bad = 0;
    const size_t n = sizeof plots / sizeof plots[0];
    for (size_t i = 0; i < n; i++) {
        const ft_table *t = ft_run_find_table(run, plots[i].table);
        int drawn = 0; /* by an earlier entry of the same table */
        for (size_t j = 0; j < i; j++)
            drawn |= !strcmp(plots[j].table, plots[i].table) && fits(t, plots[j].column);
        if (t && !drawn && fits(t, plots[i].column))
            bad += render(plots[i].script, dir, title, plots[i].base);
    }
    /* time histories: the script reads the table its title names */
    for (size_t i = 0; i < ft_run_table_count(run); i++) {
        const char *name;
        ft_run_table(run, i, &name);
        char base[80];
        const size_t len = strlen(name);
        if (strncmp(name, "history_", 8) != 0 || len < 5 || len - 4 >= sizeof base)
            continue;
        memcpy(base, name, len - 4);
        base[len - 4] = '\0';
        bad += render("history.gp", dir, base, base);
    }
    return bad;
}

int cli_render_search(const char *dir, const ft_study *study, const cli_case *c)
{
    const char *title = study->title;
    if (c->opt) {
        /* the objective's name and unit go into the title (the column is "objective") */
        char name[96], full[512];
        ft_probe_name(&study->optimise->objective, name, sizeof name);
        snprintf(full, sizeof full, "%s\n%s %s (%s)", title,
                 study->optimise->target ? "target for" : study->optimise->maximise ? "maximise"
                                                                                  : "minimise",
                 name, ft_probe_unit(&study->optimise->objective));
        return render("optimise_history.gp", dir, full, "optimise_history");
    }
    int bad = render("fit_history.gp", dir, title, "fit_history");
    int has_receptance = 0;
    for (size_t d = 0; c->fit && d < FT_FIT_MAX_DATA; d++)
        has_receptance |= c->fit->n_points[d] > 0; /* checked per kind by the script */
    if (has_receptance)
        bad += render("fit_receptance.gp", dir, title, "fit_receptance");
    return bad;
}

/* 1 when the CSV file of folder dir has the column in its header line. */
static int header_has(const char *dir, const char *file, const char *column)
{
    char path[4096], line[1024];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    FILE *f = fopen(path, "r");
    int has = 0;
    if (f && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = '\0';
        for (char *tok = strtok(line, ","); tok && !has; tok = strtok(NULL, ","))
            has = !strcmp(tok, column);
    }
    if (f)
        fclose(f);
    return has;
}

int cli_render_summary(const char *dir, const char *title, int is_sweep, int has_band,
                       int is_compare)
{
    /* the sweep plot draws the first stopping band of every case: a sweep that has none
     * (no bands analysis) gets no plot */
    int bad = 0;
    if (is_sweep && has_band)
        bad += render("cases.gp", dir, title, "cases");
    /* two-rail variants are compared by their own receptances (a column the one-rail
     * comparison table does not have says which) */
    if (is_compare && header_has(dir, "comparison_receptance.csv", "response_rail")) {
        bad += render("comparison_receptance_two_rail.gp", dir, title, "comparison_receptance");
        bad += render("comparison_decay_two_rail.gp", dir, title, "comparison_decay");
    } else if (is_compare && header_has(dir, "comparison_receptance.csv", "load_at")) {
        bad += render("comparison_receptance.gp", dir, title, "comparison_receptance");
        bad += render("comparison_decay.gp", dir, title, "comparison_decay");
    }
    return bad;
}

/* The optimum of a search: its key values and the objective (or the fit's residual). */
static void print_search(FILE *f, const cli_case *c)
{
    const ft_override *ov = c->opt ? c->opt->optimum : c->fit->optimum;
    const size_t n = c->opt ? c->opt->n_optimum : c->fit->n_optimum;
    if (c->opt)
        fprintf(f, "  optimum after %zu evaluations (%s, %s): objective %.10g\n",
               c->opt->n_evaluations, c->opt->algorithms, ft_opt_stop_name(c->opt->stop),
               c->opt->objective);
    else
        fprintf(f, "  fit after %zu evaluations (%s): residual standard deviation %.4g\n",
               c->fit->n_evaluations, ft_opt_stop_name(c->fit->stop), c->fit->sigma);
    for (size_t i = 0; i < n; i++) {
        if (c->fit && isfinite(c->fit->std_error[i]))
            fprintf(f, "  %-36s %12.6g +- %.2g%s\n", ov[i].path, strtod(ov[i].value, NULL),
                   c->fit->std_error[i], c->fit->at_bound[i] ? " (at a bound)" : "");
        else
            fprintf(f, "  %-36s %s%s\n", ov[i].path, ov[i].value,
                   c->fit && c->fit->at_bound[i] ? " (at a bound)" : "");
    }
    fprintf(f, "  the optimum's results: optimum/\n");
}

void cli_print_case(FILE *f, const char *dir, const ft_study *study, const cli_case *c)
{
    fprintf(f, "%s: %s\n", dir, study->title);
    if (c->optimum_run)
        print_search(f, c);
    const ft_run *run = c->optimum_run ? c->optimum_run : c->run;
    const ft_table *edges = ft_run_find_table(run, "band_edges.csv");
    size_t kind = 1, family = 0; /* two rails: a family column first */
    const int two_rail = ft_table_find_column(edges, "family", &family) == FT_OK;
    if (two_rail)
        kind = 2;
    for (size_t i = 0; i < ft_table_rows(edges); i++)
        fprintf(f, "  %s%s%s band %9.3f - %9.3f Hz\n",
               two_rail ? ft_table_get_text(edges, i, family) : "", two_rail ? ": " : "",
               ft_table_get_text(edges, i, kind), ft_table_get_double(edges, i, kind + 1),
               ft_table_get_double(edges, i, kind + 2));
    for (size_t i = 0; i < ft_run_figure_count(run); i++) {
        const ft_figure *g = ft_run_figure(run, i);
        /* the one-third octave decay rates are many: they are in tdr_third_octave.csv */
        if (strncmp(g->name, "tdr.", 4) != 0 && strncmp(g->name, "layout.tdr_", 11) != 0)
            fprintf(f, "  %-36s %12.6g %s\n", g->name, g->value,
                    strcmp(g->unit, "1") ? g->unit : "");
    }
}
