/* floqtrack — the command-line tool: the plots of a case folder, one gnuplot script per table,
 * titled from the resolved study (ft__plot_title) and given what the script cannot read from
 * its tables (ft__plot_render_vars): the legend names of the load positions, whether a layout is
 * continuous, the swept keys of a sweep. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/output.h"
#include "output/present.h"

/* The variables of one plot: names and values live in the struct. */
typedef struct plot_vars {
    ft__plot_var v[FT_PLOT_MAX_VARS];
    char names[FT_PLOT_MAX_VARS][FT_PLOT_VAR_NAME_MAX + 1];
    char values[FT_PLOT_MAX_VARS][256];
    size_t n;
} plot_vars;

static void var(plot_vars *pv, const char *name, const char *value)
{
    if (pv->n == FT_PLOT_MAX_VARS)
        return;
    snprintf(pv->names[pv->n], sizeof pv->names[pv->n], "%s", name);
    snprintf(pv->values[pv->n], sizeof pv->values[pv->n], "%s", value);
    pv->v[pv->n].name = pv->names[pv->n];
    pv->v[pv->n].value = pv->values[pv->n];
    pv->n++;
}

/* ---- what each script is told -----------------------------------------------------------------
 */

static void vars_dispersion(const ft__plot_ctx *x, const ft_run *run, plot_vars *pv)
{
    (void)run;
    /* a continuous foundation has no period: its phase is unwrapped into a wavenumber */
    var(pv, "continuous", x->study->layout.kind == FT_LAYOUT_CONTINUOUS ? "1" : "0");
    char p[64];
    snprintf(p, sizeof p, "%.10g", x->study->layout.kind == FT_LAYOUT_CONTINUOUS
                                       ? x->study->layout.period : 0.0);
    var(pv, "period", p);
}

/* moving_profile.csv of a discrete layout has two instants (column load_at) */
static void vars_profile(const ft__plot_ctx *x, const ft_run *run, plot_vars *pv)
{
    (void)x;
    const ft_table *t = ft_run_find_table(run, "moving_profile.csv");
    size_t c;
    var(pv, "periodic", t && ft_table_find_column(t, "load_at", &c) == FT_OK ? "1" : "0");
}

/* The legend name of load i: where it is and, when it stands over one, the defect there. */
static void load_name(const ft_study *s, const ft_cell *cell, size_t i, char *buf, size_t len)
{
    const ft_position *p = &s->receptance.load_at[i];
    if (p->kind == FT_POS_SUPPORT)
        snprintf(buf, len, "load at x = 0, above a support");
    else if (p->kind == FT_POS_MIDSPAN)
        snprintf(buf, len, "load at mid-span");
    else
        snprintf(buf, len, "load at x = %.6g m", p->offset);
    if (!cell)
        return;
    const double x = ft_position_x(cell, p);
    for (size_t d = 0; d < s->n_defects; d++)
        if (fabs(ft_sleeper_x(cell, s->defects[d].sleeper) - x) < 1e-9) {
            const size_t n = strlen(buf);
            snprintf(buf + n, len - n, ", sleeper %ld %s", s->defects[d].sleeper,
                     ft_defect_kind_name(s->defects[d].kind));
            return;
        }
    if (s->n_defects && p->kind == FT_POS_OFFSET) {
        const size_t n = strlen(buf);
        snprintf(buf + n, len - n, ", regular track");
    }
}

static void vars_receptance(const ft__plot_ctx *x, const ft_run *run, plot_vars *pv)
{
    (void)run;
    const ft_study *s = x->study;
    ft_cell cell;
    char err[256];
    const int have_cell = ft_study_build_cell(s, &cell, err, sizeof err) == FT_OK;
    for (size_t i = 0; i < s->receptance.n_load && i + 1 < FT_PLOT_MAX_VARS; i++) {
        char name[16], text[256];
        snprintf(name, sizeof name, "load%zu", i + 1);
        load_name(s, have_cell ? &cell : NULL, i, text, sizeof text);
        var(pv, name, text);
    }
    if (have_cell)
        ft_cell_free(&cell);
}

static void vars_contact(const ft__plot_ctx *x, const ft_run *run, plot_vars *pv)
{
    (void)x;
    var(pv, "settled", ft_run_find_table(run, "contact_vs_speed_settled.csv") ? "1" : "0");
}

/* The gnuplot script drawn from each table (plots/<script>, images <base>.png and .svg): the
 * first entry of a table whose column is NULL or one the table has (the two-rail tables of
 * the same names have their own columns and scripts). */
static const struct {
    const char *table, *column, *script, *base, *what;
    void (*vars)(const ft__plot_ctx *x, const ft_run *run, plot_vars *pv);
} plots[] = {
    {"bands.csv", "family", "dispersion_two_rail.gp", "dispersion",
     "Floquet bands of the two-rail track", NULL},
    {"bands.csv", NULL, "dispersion.gp", "dispersion", "Floquet bands", vars_dispersion},
    {"receptance.csv", "response_rail", "receptance_two_rail.gp", "receptance",
     "receptance of the two-rail track", NULL},
    {"receptance.csv", NULL, "receptance.gp", "receptance", "receptance", vars_receptance},
    {"decay_rate.csv", "in_phase_db_per_m", "decay_rate_two_rail.gp", "decay_rate",
     "track decay rate of the two-rail track", NULL},
    {"decay_rate.csv", NULL, "decay_rate.gp", "decay_rate", "track decay rate", NULL},
    {"sleeper_response.csv", NULL, "sleeper_response.gp", "sleeper_response",
     "sleeper response", NULL},
    {"regions.csv", NULL, "regions.gp", "regions", "regions of the moving oscillating load", NULL},
    {"moving_response.csv", NULL, "moving_response.gp", "moving_response",
     "moving load on the continuous foundation", NULL},
    {"contact_vs_speed.csv", NULL, "contact_vs_speed.gp", "contact_vs_speed",
     "wheel-rail contact force", vars_contact},
    {"settlement.csv", NULL, "settlement.gp", "settlement", "ballast settlement (Hettler)", NULL},
    {"crosscheck.csv", "family", "crosscheck_two_rail.gp", "crosscheck",
     "two-rail time domain against frequency domain, per family", NULL},
    {"crosscheck.csv", NULL, "crosscheck.gp", "crosscheck", "time domain against frequency domain",
     NULL},
    {"periodic_response.csv", "pair", "periodic_response_two_rail.gp", "periodic_response",
     "pairs of loads moving on the periodic two-rail track", NULL},
    {"periodic_response.csv", NULL, "periodic_response.gp", "periodic_response",
     "moving constant load on the periodic track", NULL},
    {"periodic_oscillating.csv", NULL, "periodic_oscillating.gp", "periodic_oscillating",
     "moving oscillating load on the periodic track", NULL},
    {"moving_profile.csv", NULL, "moving_profile.gp", "moving_profile", NULL, vars_profile},
};

/* 1 when a plot entry fits the table: it names no column, or one the table has. */
static int fits(const ft_table *t, const char *column)
{
    return !column || ft_table_find_column(t, column, NULL) == FT_OK;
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
        char *save = NULL;
        for (char *tok = strtok_r(line, ",", &save); tok && !has; tok = strtok_r(NULL, ",", &save))
            has = !strcmp(tok, column);
    }
    if (f)
        fclose(f);
    return has;
}

/* ---- rendering ---------------------------------------------------------------------------------
 */

/* 1 once gnuplot was found missing: said once, then no more plots are tried. */
static int no_gnuplot;
static pthread_mutex_t no_gnuplot_lock = PTHREAD_MUTEX_INITIALIZER;

/* Render one plot into the staged folder dir; 1 if it failed (message printed, its name added
 * to failed), FT__PLOTS_NO_SPACE if a full disk cut it short (nothing printed: the case fails as
 * an I/O error), 0 if it was drawn or gnuplot is missing (a warning, said once: --no-plot is the
 * way to say "no plots"). */
static int render(const ft__plot_ctx *x, const char *script, const char *dir, const char *title,
                  const plot_vars *pv, const char *base, ft__plot_log *log)
{
    char err[1024];
    pthread_mutex_lock(&no_gnuplot_lock);
    const int missing = no_gnuplot;
    pthread_mutex_unlock(&no_gnuplot_lock);
    if (missing) {
        if (log)
            log->missing = 1;
        return 0;
    }
    const ft_status st = ft__plot_render_vars(script, dir, title, pv ? pv->v : NULL,
                                             pv ? pv->n : 0, base, err, sizeof err);
    if (st == FT_ERR_UNSUPPORTED) {
        pthread_mutex_lock(&no_gnuplot_lock);
        const int first = !no_gnuplot;
        no_gnuplot = 1;
        pthread_mutex_unlock(&no_gnuplot_lock);
        if (first)
            ft__eprint(x->o, FT_BATCH_MSG_WARNING, "floqtrack: warning: no plots: %s\n", err);
        if (log)
            log->missing = 1;
        return 0;
    }
    if (st == FT_ERR_IO && !strncmp(err, FT_OUTPUT_NO_SPACE, strlen(FT_OUTPUT_NO_SPACE)))
        return FT__PLOTS_NO_SPACE; /* an I/O failure of the whole output: the caller says so */
    if (st != FT_OK) {
        ft__eprint(x->o, FT_BATCH_MSG_ERROR, "floqtrack: plot %s not drawn: %s\n", base, err);
        if (log && log->n_failed < FT__MAX_PLOTS)
            snprintf(log->failed[log->n_failed++], sizeof log->failed[0], "%s", base);
    } else if (log && log->n_drawn < FT__MAX_PLOTS) {
        snprintf(log->drawn[log->n_drawn++], sizeof log->drawn[0], "%s", base);
    }
    return st != FT_OK;
}

int ft__render_case(const char *dir, const ft__plot_ctx *x, const ft_run *run, ft__plot_log *log)
{
    int bad = 0;
    char title[1024];
    for (size_t i = 0; i < sizeof plots / sizeof plots[0]; i++) {
        const ft_table *t = ft_run_find_table(run, plots[i].table);
        int drawn = 0; /* by an earlier entry of the same table */
        for (size_t j = 0; j < i; j++)
            drawn |= !strcmp(plots[j].table, plots[i].table) && fits(t, plots[j].column);
        if (!t || drawn || !fits(t, plots[i].column))
            continue;
        plot_vars pv = {.n = 0};
        if (plots[i].vars)
            plots[i].vars(x, run, &pv);
        /* a discrete layout's profile is the periodic track's, at two instants */
        const char *what = plots[i].what ? plots[i].what
                           : x->study->layout.kind == FT_LAYOUT_CONTINUOUS
                               ? "rail deflection around the moving load"
                               : "rail deflection around the moving load on the periodic track "
                                 "(load above a support: solid, at mid-span: dashed)";
        ft__plot_title(x, what, title, sizeof title);
        bad += render(x, plots[i].script, dir, title, &pv, plots[i].base, log);
    }
    /* time histories: the script reads the table named by the variable table */
    for (size_t i = 0; i < ft_run_table_count(run); i++) {
        const char *name;
        const ft_table *t = ft_run_table(run, i, &name);
        char base[80], what[128];
        const size_t len = strlen(name);
        if (strncmp(name, "history_", 8) != 0 || len < 13 || len - 4 >= sizeof base)
            continue;
        /* a wheel's (contact_n) or a wheelset's on two rails (contact0_n, contact1_n) */
        /* a streamed history is not held by the run (t NULL): its file's header tells */
        const int wheelset = t ? fits(t, "contact0_n") : header_has(dir, name, "contact0_n");
        if (!wheelset && !(t ? fits(t, "contact_n") : header_has(dir, name, "contact_n")))
            continue;
        memcpy(base, name, len - 4);
        base[len - 4] = '\0';
        snprintf(what, sizeof what, "the %s at %s %s", wheelset ? "wheelset" : "wheel", base + 8,
                 ft_td_speed_unit_name(x->study->time_domain.speeds.unit));
        plot_vars pv = {.n = 0};
        var(&pv, "table", name);
        ft__plot_title(x, what, title, sizeof title);
        bad += render(x, wheelset ? "history_two_rail.gp" : "history.gp", dir, title, &pv, base,
                      log);
    }
    return bad;
}

int ft__render_search(const char *dir, const ft__plot_ctx *x, const ft_optimise_result *opt,
                      const ft_fit_result *fit, ft__plot_log *log)
{
    const ft_study *study = x->study;
    char title[1024];
    if (opt) {
        /* the objective's name and unit go into the title (the column is "objective") */
        char name[96], what[256];
        ft_probe_name(&study->optimise->objective, name, sizeof name);
        snprintf(what, sizeof what, "%s %s (%s)",
                 study->optimise->target ? "target for" : study->optimise->maximise ? "maximise"
                                                                                  : "minimise",
                 name, ft_probe_unit(&study->optimise->objective));
        ft__plot_title(x, what, title, sizeof title);
        return render(x, "optimise_history.gp", dir, title, NULL, "optimise_history", log);
    }
    ft__plot_title(x, "fit", title, sizeof title);
    int bad = render(x, "fit_history.gp", dir, title, NULL, "fit_history", log);
    int has_receptance = 0;
    for (size_t d = 0; fit && d < FT_FIT_MAX_DATA; d++)
        has_receptance |= fit->n_points[d] > 0; /* checked per kind by the script */
    if (has_receptance)
        bad += render(x, "fit_receptance.gp", dir, title, NULL, "fit_receptance", log);
    return bad;
}

int ft__render_summary(const char *dir, const ft__plot_ctx *x, int has_band, int is_compare,
                       ft__plot_log *log)
{
    /* the sweep plot draws the first stopping band of every case: a sweep that has none
     * (no bands analysis) gets no plot */
    int bad = 0;
    char title[1024];
    if (!is_compare && has_band) {
        plot_vars pv = {.n = 0};
        /* the swept keys' columns of cases.csv (each ends in its key's unit) */
        char cols[1024] = "", path[256];
        for (const char *p = x->swept ? x->swept : ""; *p;) {
            const size_t n = strcspn(p, " ");
            snprintf(path, sizeof path, "%.*s", (int)n, p);
            const size_t used = strlen(cols);
            if (n && used + 1 < sizeof cols) {
                char col[300];
                ft_study_key_column(path, col, sizeof col);
                snprintf(cols + used, sizeof cols - used, "%s%s", used ? " " : "", col);
            }
            p += n + (p[n] == ' ');
        }
        var(&pv, "swept", cols);
        ft__plot_title(x, "first stopping band of every case", title, sizeof title);
        bad += render(x, "cases.gp", dir, title, &pv, "cases", log);
    }
    if (is_compare) {
        static const char *const base[] = {"comparison_receptance", "comparison_decay"};
        static const char *const what[] = {"point receptances", "track decay rates"};
        /* two-rail variants are compared by their own receptances (a column the one-rail
         * comparison table does not have says which) */
        const int two_rail = header_has(dir, "comparison_receptance.csv", "response_rail");
        const int one_rail = header_has(dir, "comparison_receptance.csv", "load_at");
        for (size_t i = 0; i < 2 && (two_rail || one_rail); i++) {
            char script[64];
            snprintf(script, sizeof script, "%s%s.gp", base[i], two_rail ? "_two_rail" : "");
            ft__plot_title(x, what[i], title, sizeof title);
            bad += render(x, script, dir, title, NULL, base[i], log);
        }
        /* the moving load, from the variants' own folders (already committed) */
        char path[2048];
        const char *first = x->variants ? x->variants : "";
        const size_t n = strcspn(first, " ");
        snprintf(path, sizeof path, "%s/%.*s/periodic_response.csv", x->casedir ? x->casedir : dir,
                 (int)n, first);
        if (n && access(path, R_OK) == 0) {
            plot_vars pv = {.n = 0};
            var(&pv, "casedir", x->casedir ? x->casedir : dir);
            var(&pv, "variants", x->variants);
            ft__plot_title(x, "moving constant load on the periodic track", title, sizeof title);
            bad += render(x, "comparison_moving.gp", dir, title, &pv, "comparison_moving", log);
        }
    }
    return bad;
}
