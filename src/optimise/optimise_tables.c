/* The tables of an optimisation and of a fit (optimise.h). Values that may be undefined at a
 * point (a figure that does not exist there, an undetermined standard error) are text columns,
 * empty where undefined: a table never holds NaN. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "optimise/opt_internal.h"
#include "output/output.h"
#include "util/error.h"

static const char *num(double v, char *buf)
{
    if (!isfinite(v))
        return "";
    buf[ft__fmt_double17(v, buf)] = '\0';
    return buf;
}

/* A table of n_lead leading columns (names, types) and n_text text columns named text[i]. */
static ft_status make_table(ft_table **t, size_t n_lead, const char *const *lead,
                            const ft_column_type *lead_types, size_t n_text,
                            const char *const *text)
{
    const size_t nc = n_lead + n_text;
    const char **names = calloc(nc, sizeof *names);
    ft_column_type *types = calloc(nc, sizeof *types);
    ft_status st = names && types ? FT_OK : FT_ERR_NOMEM;
    for (size_t i = 0; st == FT_OK && i < nc; i++) {
        names[i] = i < n_lead ? lead[i] : text[i - n_lead];
        types[i] = i < n_lead ? lead_types[i] : FT_COL_TEXT;
    }
    if (st == FT_OK)
        st = ft_table_create(t, nc, names, types);
    free(names);
    free(types);
    return st == FT_OK ? st : ft__fail(st, "optimise tables: %s (a key path named twice?)",
                                       ft_status_string(st));
}

ft_status ft_optimise_history_table(const ft_optimise_spec *s, const ft_optimise_result *r,
                                    ft_table **t)
{
    *t = NULL;
    const size_t nv = s->n_variables, nk = s->n_constraints, nc = nv + 2 + nk + 1;
    static const char *const lead[] = {"evaluation", "phase"};
    static const ft_column_type lt[] = {FT_COL_INT, FT_COL_INT};
    char con[FT_OPT_MAX_CONSTRAINTS][128];
    const char *text[FT_OPT_MAX_VARIABLES + FT_OPT_MAX_CONSTRAINTS + 3];
    for (size_t i = 0; i < nv; i++)
        text[i] = s->variables[i].path;
    /* the objective's own name is in run.json: the column names stay fixed for the plot */
    text[nv] = "objective";
    text[nv + 1] = "best_objective";
    for (size_t k = 0; k < nk; k++) {
        char p[96] = "linear";
        if (!s->constraints[k].linear)
            ft_probe_name(&s->constraints[k].probe, p, sizeof p);
        snprintf(con[k], sizeof con[k], "constraint%zu_%s", k + 1, p);
        text[nv + 2 + k] = con[k];
    }
    text[nc - 1] = "feasible";
    ft_status st = make_table(t, 2, lead, lt, nc, text);
    char buf[FT_OPT_MAX_VARIABLES + FT_OPT_MAX_CONSTRAINTS + 3][FT_FMT_DOUBLE_MAX];
    const char *sv[FT_OPT_MAX_VARIABLES + FT_OPT_MAX_CONSTRAINTS + 5];
    double best = NAN; /* the best feasible objective so far, in the spec's sense */
    for (size_t e = 0; st == FT_OK && e < r->n_evaluations; e++) {
        const ft_opt_evaluation *h = &r->history[e];
        const long iv[2] = {(long)e + 1, (long)h->phase};
        if (h->feasible && isfinite(h->objective)) {
            const double v = s->target ? fabs(h->objective - s->target_value) : h->objective;
            const double b = s->target ? fabs(best - s->target_value) : best;
            if (!isfinite(best) || (s->maximise && !s->target ? v > b : v < b))
                best = h->objective;
        }
        sv[0] = sv[1] = "";
        for (size_t i = 0; i < nv; i++)
            sv[2 + i] = num(h->x[i], buf[i]);
        sv[2 + nv] = num(h->objective, buf[nv]);
        sv[3 + nv] = num(best, buf[nv + 1]);
        for (size_t k = 0; k < nk; k++)
            sv[4 + nv + k] = num(h->constraint[k], buf[nv + 2 + k]);
        sv[2 + nc - 1] = h->feasible ? "1" : "0";
        st = ft_table_add_row(*t, NULL, iv, sv);
    }
    if (st != FT_OK) {
        ft_table_destroy(*t);
        *t = NULL;
    }
    return st;
}

static const char *const fit_names[FT_FIT_N_TABLES] = {
    "fit_parameters.csv", "fit_correlation.csv", "fit_residuals.csv", "fit_history.csv"};

const char *ft_fit_table_name(int table)
{
    return table >= 0 && table < FT_FIT_N_TABLES ? fit_names[table] : NULL;
}

static ft_status parameter_rows(const ft_fit_spec *s, const ft_fit_result *r, ft_table *t)
{
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < s->n_parameters; i++) {
        char b[FT_FMT_DOUBLE_MAX];
        const ft_opt_variable *v = &s->parameters[i];
        const double dv[] = {0, r->x[i], 0, v->lower, v->upper, 0};
        const long iv[] = {0, 0, 0, 0, 0, r->at_bound[i]};
        const char *const sv[] = {v->path, NULL, num(r->std_error[i], b), NULL, NULL, NULL};
        st = ft_table_add_row(t, dv, iv, sv);
    }
    return st;
}

static ft_status correlation_rows(const ft_fit_spec *s, const ft_fit_result *r, ft_table *t)
{
    const size_t n = s->n_parameters;
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < n; i++) {
        char b[FT_OPT_MAX_VARIABLES][FT_FMT_DOUBLE_MAX];
        const char *sv[FT_OPT_MAX_VARIABLES + 1] = {s->parameters[i].path};
        for (size_t j = 0; j < n; j++)
            sv[1 + j] = num(r->correlation[i * n + j], b[j]);
        st = ft_table_add_row(t, NULL, NULL, sv);
    }
    return st;
}

static ft_status residual_rows(const ft_fit_spec *s, const ft_fit_result *r, ft_table *t)
{
    ft_status st = FT_OK;
    for (size_t d = 0; st == FT_OK && d < s->n_data; d++) {
        const long iv[] = {(long)d + 1, 0, 0, 0, 0, 0, 0};
        const ft_measured *m = &s->data[d];
        const double w = m->weight > 0.0 ? m->weight : 1.0;
        for (size_t k = 0; st == FT_OK && k < m->n; k++) {
            const double complex f = r->fitted[d][k];
            if (m->kind == FT_MEASURED_DECAY_RATE) {
                const double meas = m->decay_db_per_m[k];
                const double dv[] = {0, 0, m->f_hz[k], 0, meas, creal(f), w * log(creal(f) / meas)};
                const char *const sv[] = {NULL, m->file, NULL, "decay_db_per_m", NULL, NULL, NULL};
                st = ft_table_add_row(t, dv, iv, sv);
                continue;
            }
            /* a receptance: its magnitude rows, then its phase rows (a plot draws each as
             * one line) */
            const double complex a = m->receptance[k];
            const double d1[] = {0, 0, m->f_hz[k], 0, cabs(a), cabs(f), w * log(cabs(f) / cabs(a))};
            const char *const s1[] = {NULL, m->file, NULL, "abs_m_per_n", NULL, NULL, NULL};
            st = ft_table_add_row(t, d1, iv, s1);
        }
        for (size_t k = 0; st == FT_OK && m->kind == FT_MEASURED_RECEPTANCE && k < m->n; k++) {
            const double complex a = m->receptance[k], f = r->fitted[d][k];
            const double d2[] = {0, 0, m->f_hz[k], 0, carg(a) * 180.0 / M_PI,
                                 carg(f) * 180.0 / M_PI, w * carg(f / a)};
            const char *const s2[] = {NULL, m->file, NULL, "phase_deg", NULL, NULL, NULL};
            st = ft_table_add_row(t, d2, iv, s2);
        }
    }
    return st;
}

static ft_status history_rows(const ft_fit_spec *s, const ft_fit_result *r, ft_table *t)
{
    const size_t n = s->n_parameters;
    ft_status st = FT_OK;
    double dv[FT_OPT_MAX_VARIABLES + 2];
    long iv[FT_OPT_MAX_VARIABLES + 2] = {0};
    for (size_t e = 0; st == FT_OK && e < r->n_evaluations; e++) {
        iv[0] = (long)e + 1;
        dv[0] = 0;
        for (size_t i = 0; i < n; i++)
            dv[1 + i] = r->history_x[e * n + i];
        dv[1 + n] = r->history_ssr[e];
        st = ft_table_add_row(t, dv, iv, NULL);
    }
    return st;
}

ft_status ft_fit_tables(const ft_fit_spec *s, const ft_fit_result *r,
                        ft_table *t[FT_FIT_N_TABLES])
{
    const size_t n = s->n_parameters;
    const char *paths[FT_OPT_MAX_VARIABLES + 1];
    for (size_t i = 0; i < n; i++)
        paths[i] = s->parameters[i].path;
    for (int i = 0; i < FT_FIT_N_TABLES; i++)
        t[i] = NULL;
    static const char *const pn[] = {"parameter", "value", "std_error", "lower", "upper",
                                     "at_bound"};
    static const ft_column_type pt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_INT};
    static const char *const rn[] = {"set", "data", "f_hz", "quantity", "measured", "fitted",
                                     "residual"};
    static const ft_column_type rt[] = {FT_COL_INT, FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_TEXT,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const cl[] = {"parameter"};
    static const ft_column_type ct[] = {FT_COL_TEXT};
    ft_status st = ft_table_create(&t[FT_FIT_TABLE_PARAMETERS], 6, pn, pt);
    if (st == FT_OK)
        st = make_table(&t[FT_FIT_TABLE_CORRELATION], 1, cl, ct, n, paths);
    if (st == FT_OK)
        st = ft_table_create(&t[FT_FIT_TABLE_RESIDUALS], 7, rn, rt);
    if (st == FT_OK) {
        const char *hn[FT_OPT_MAX_VARIABLES + 2] = {"evaluation"};
        ft_column_type ht[FT_OPT_MAX_VARIABLES + 2] = {FT_COL_INT};
        for (size_t i = 0; i <= n; i++) {
            hn[1 + i] = i < n ? paths[i] : "ssr";
            ht[1 + i] = FT_COL_DOUBLE;
        }
        st = ft_table_create(&t[FT_FIT_TABLE_HISTORY], n + 2, hn, ht);
    }
    if (st == FT_OK)
        st = parameter_rows(s, r, t[FT_FIT_TABLE_PARAMETERS]);
    if (st == FT_OK)
        st = correlation_rows(s, r, t[FT_FIT_TABLE_CORRELATION]);
    if (st == FT_OK)
        st = residual_rows(s, r, t[FT_FIT_TABLE_RESIDUALS]);
    if (st == FT_OK)
        st = history_rows(s, r, t[FT_FIT_TABLE_HISTORY]);
    if (st != FT_OK) {
        ft__tables_destroy(t, FT_FIT_N_TABLES);
        return ft__fail_status(st);
    }
    return FT_OK;
}
