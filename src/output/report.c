/* floqtrack — the command-line tool: the headline figures of a case on stdout. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <json-c/json.h>

#include "output/output.h"
#include "output/present.h"

/* The optimum of a search: its key values and the objective (or the fit's residual). */
static void print_search(FILE *f, const ft_optimise_result *opt, const ft_fit_result *fit)
{
    const ft_override *ov = opt ? opt->optimum : fit->optimum;
    const size_t n = opt ? opt->n_optimum : fit->n_optimum;
    if (opt)
        fprintf(f, "  optimum after %zu evaluations (%s, %s): objective %.10g\n",
               opt->n_evaluations, opt->algorithms, ft_opt_stop_name(opt->stop),
               opt->objective);
    else
        fprintf(f, "  fit after %zu evaluations (%s): residual standard deviation %.4g\n",
               fit->n_evaluations, ft_opt_stop_name(fit->stop), fit->sigma);
    for (size_t i = 0; i < n; i++) {
        if (fit && isfinite(fit->std_error[i]))
            fprintf(f, "  %-36s %12.6g +- %.2g%s\n", ov[i].path, strtod(ov[i].value, NULL),
                   fit->std_error[i], fit->at_bound[i] ? " (at a bound)" : "");
        else
            fprintf(f, "  %-36s %s%s\n", ov[i].path, ov[i].value,
                   fit && fit->at_bound[i] ? " (at a bound)" : "");
    }
    fprintf(f, "  the optimum's results: optimum/\n");
}

/* The moving-load tables asked for and not computed, with the reason run.json's moving_load
 * entry gives ("skipped"): a missing table is said where the figures are. */
static void print_skipped(FILE *f, const ft_run *run)
{
    struct json_object *j = json_tokener_parse(ft_run_json(run)), *m, *sk;
    if (j && json_object_object_get_ex(j, "moving_load", &m)
        && json_object_object_get_ex(m, "skipped", &sk))
        for (size_t i = 0; i < json_object_array_length(sk); i++) {
            struct json_object *e = json_object_array_get_idx(sk, i), *t, *r;
            if (json_object_object_get_ex(e, "table", &t)
                && json_object_object_get_ex(e, "reason", &r))
                fprintf(f, "  %s not written: %s\n", json_object_get_string(t),
                        json_object_get_string(r));
        }
    json_object_put(j);
}

void ft__print_case(FILE *f, const char *dir, const ft_study *study, const ft_run *run,
                    const ft_optimise_result *opt, const ft_fit_result *fit,
                    const ft_run *optimum_run)
{
    fprintf(f, "%s: %s\n", dir, study->title);
    if (optimum_run) {
        print_search(f, opt, fit);
        run = optimum_run;
    }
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
    print_skipped(f, run);
}

/* ---- warnings: results a track engineer should not take at face value --------------------- */

/* 1 if any spring of the track has a loss factor (a complex stiffness at zero frequency). */
static int has_loss_factor(const ft_study *s)
{
    if (s->has_foundation && s->foundation.loss_factor > 0.0)
        return 1;
    const ft_support *p = &s->support;
    return s->has_support && p->kind == FT_SUPPORT_ELASTIC &&
           (p->pad.loss_factor > 0.0 || (p->has_ballast && p->ballast.loss_factor > 0.0));
}

/* |w| and Re w under the constant load (xi nearest 0 in moving_profile.csv) at the speed where
 * they differ most: 0 if the table is not there. */
static int profile_at_load(const ft_run *run, double *abs_w, double *re_w, double *speed)
{
    const ft_table *t = ft_run_find_table(run, "moving_profile.csv");
    size_t cs, cx, cr, ca;
    if (!t || ft_table_find_column(t, "speed_m_s", &cs) != FT_OK ||
        ft_table_find_column(t, "xi_m", &cx) != FT_OK ||
        ft_table_find_column(t, "re_w_m", &cr) != FT_OK ||
        ft_table_find_column(t, "abs_w_m", &ca) != FT_OK || ft_table_rows(t) == 0)
        return 0;
    double worst = -1.0;
    for (size_t i = 0; i < ft_table_rows(t);) {
        const double v = ft_table_get_double(t, i, cs);
        double best = INFINITY, a = 0.0, re = 0.0;
        for (; i < ft_table_rows(t) && ft_table_get_double(t, i, cs) == v; i++) {
            const double xi = fabs(ft_table_get_double(t, i, cx));
            if (xi < best) {
                best = xi;
                a = ft_table_get_double(t, i, ca);
                re = ft_table_get_double(t, i, cr);
            }
        }
        if (a > 0.0 && (a - fabs(re)) / a > worst) {
            worst = (a - fabs(re)) / a;
            *abs_w = a;
            *re_w = re;
            *speed = v;
        }
    }
    return worst >= 0.0;
}

size_t ft__case_warnings(const ft_study *study, const ft_run *run, char (*w)[FT__WARNING_LEN],
                         size_t max)
{
    size_t n = 0;
    double a = 0.0, re = 0.0, v = 0.0;
    /* only the loss model as written makes the static stiffness complex (the causal one,
     * the default, signs eta by the ground frequency) */
    if (n < max && study->moving_enabled && study->moving.F0 != 0.0 && has_loss_factor(study) &&
        study->moving.loss_model == FT_MOVING_LOSS_AS_WRITTEN &&
        profile_at_load(run, &a, &re, &v) && fabs(a - fabs(re)) > 0.05 * a)
        snprintf(w[n++], FT__WARNING_LEN,
                 "moving constant load on a track with loss factors: a loss factor makes the "
                 "static stiffness complex, k (1 + i eta), so the constant load's deflection is "
                 "complex too (at %.4g m/s |w| = %.3g mm under the load, Re w = %.3g mm): "
                 "physically doubtful. "
                 "Give the foundation and the pads viscous damping (damping: N s/m instead of "
                 "loss_factor), or drop loss_model: as-written (the causal model, the "
                 "default, signs eta by the ground frequency)",
                 v, 1e3 * a, 1e3 * re);
    return n;
}
