/* floqtrack — the command-line tool: the headline figures of a case on stdout. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "output/output.h"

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
    for (size_t i = 0; i < ft_table_rows(edges); i++)
        fprintf(f, "  %s band %9.3f - %9.3f Hz\n", ft_table_get_text(edges, i, 1),
               ft_table_get_double(edges, i, 2), ft_table_get_double(edges, i, 3));
    for (size_t i = 0; i < ft_run_figure_count(run); i++) {
        const ft_figure *g = ft_run_figure(run, i);
        /* the one-third octave decay rates are many: they are in tdr_third_octave.csv */
        if (strncmp(g->name, "tdr.", 4) != 0 && strncmp(g->name, "layout.tdr_", 11) != 0)
            fprintf(f, "  %-36s %12.6g %s\n", g->name, g->value,
                    strcmp(g->unit, "1") ? g->unit : "");
    }
}
