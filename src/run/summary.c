/* The tables of a whole sweep or comparison, built from the cases' figures (run.h:
 * ft_run_summary_tables). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/output.h"
#include "run/figcols.h"
#include "run/run_internal.h"
#include "util/error.h"
#include "util/util.h"

int ft__figcols_add(ft__figcols *s, const char *name, size_t rank, double key)
{
    if (ft__figcols_find(s, name) < s->n)
        return 0;
    ft__figcol *c = ft__reserve_one(s->c, s->n, &s->cap, sizeof *s->c, 64);
    if (!c)
        return -1;
    s->c = c;
    ft__figcol *col = &s->c[s->n++];
    snprintf(col->name, sizeof col->name, "%s", name);
    col->rank = rank;
    col->key = key;
    return 0;
}

static int column_order(const void *a, const void *b)
{
    const ft__figcol *x = a, *y = b;
    if (x->rank != y->rank)
        return x->rank < y->rank ? -1 : 1;
    return (x->key > y->key) - (x->key < y->key);
}

void ft__figcols_sort(ft__figcols *s)
{
    if (s->n > 1)
        qsort(s->c, s->n, sizeof *s->c, column_order);
}

size_t ft__figcols_find(const ft__figcols *s, const char *name)
{
    size_t j = 0;
    while (j < s->n && strcmp(s->c[j].name, name) != 0)
        j++;
    return j;
}

void ft__figcols_free(ft__figcols *s)
{
    free(s->c);
    memset(s, 0, sizeof *s);
}

/* The union of the cases' figure names, in catalogue order. */
static ft_status figure_columns(ft_run *const *runs, size_t n_runs, ft__figcols *cols)
{
    memset(cols, 0, sizeof *cols);
    for (size_t c = 0; c < n_runs; c++)
        for (size_t i = 0; i < runs[c]->n_figures; i++) {
            const ft_figure *f = &runs[c]->figures[i];
            if (ft__figcols_add(cols, f->name, ft__figure_rank(f), runs[c]->figure_keys[i])) {
                ft__figcols_free(cols);
                return ft__fail(FT_ERR_NOMEM, "out of memory");
            }
        }
    ft__figcols_sort(cols);
    return FT_OK;
}

/* A figure as table text ("%.17g", as every CSV number); "" where the case lacks it. */
static const char *figure_text(const ft_run *run, const char *name, char *buf)
{
    const ft_figure *f = ft_run_find_figure(run, name);
    if (!f)
        return "";
    buf[ft__fmt_double17(f->value, buf)] = '\0';
    return buf;
}

/* One table: the leading text columns lead[0..n_lead) of every case, then its figures. */
static ft_status figure_table(ft_run *const *runs, size_t n_runs, size_t n_lead,
                              const char *const *lead_names, const ft_column_type *lead_types,
                              const char *const *(*lead)(size_t c, void *u, long *iv), void *u,
                              ft_table **out)
{
    ft__figcols fig;
    ft_status st = figure_columns(runs, n_runs, &fig);
    const size_t nf = fig.n, nc = n_lead + nf;
    const char **names = calloc(nc ? nc : 1, sizeof *names);
    ft_column_type *types = calloc(nc ? nc : 1, sizeof *types);
    const char **sv = calloc(nc ? nc : 1, sizeof *sv);
    char (*buf)[FT_FMT_DOUBLE_MAX] = calloc(nf ? nf : 1, sizeof *buf);
    long *iv = calloc(nc ? nc : 1, sizeof *iv);
    if (st == FT_OK && (!names || !types || !sv || !buf || !iv))
        st = ft__fail(FT_ERR_NOMEM, "out of memory");
    for (size_t i = 0; st == FT_OK && i < nc; i++) {
        names[i] = i < n_lead ? lead_names[i] : fig.c[i - n_lead].name;
        types[i] = i < n_lead ? lead_types[i] : FT_COL_TEXT;
    }
    if (st == FT_OK)
        st = ft_table_create(out, nc, names, types);
    for (size_t c = 0; st == FT_OK && c < n_runs; c++) {
        const char *const *lv = lead(c, u, iv);
        for (size_t i = 0; i < n_lead; i++)
            sv[i] = lv[i];
        for (size_t i = 0; i < nf; i++)
            sv[n_lead + i] = figure_text(runs[c], fig.c[i].name, buf[i]);
        st = ft_table_add_row(*out, NULL, iv, sv);
    }
    if (st != FT_OK && *out) {
        ft_table_destroy(*out);
        *out = NULL;
    }
    ft__figcols_free(&fig);
    free(names);
    free(types);
    free(sv);
    free(buf);
    free(iv);
    return st;
}

/* cases.csv: case number, the swept values as written. */
typedef struct sweep_lead {
    const ft_study_set *set;
    const char **values;
} sweep_lead;

static const char *const *sweep_values(size_t c, void *u, long *iv)
{
    sweep_lead *s = u;
    const ft_study_case *sc = &s->set->cases[c];
    iv[0] = (long)c + 1;
    s->values[0] = NULL;
    for (size_t k = 0; k < sc->n_swept; k++)
        s->values[1 + k] = sc->swept_values[k];
    return s->values;
}

/* comparison.csv: variant name, its changes "path=value; ...". */
typedef struct compare_lead {
    const ft_study_set *set;
    char changes[1024];
    const char *values[2];
} compare_lead;

static const char *const *compare_values(size_t c, void *u, long *iv)
{
    compare_lead *s = u;
    const ft_study_case *sc = &s->set->cases[c];
    size_t used = 0;
    s->changes[0] = '\0';
    for (size_t k = 0; k < sc->n_swept && used < sizeof s->changes; k++)
        used += (size_t)snprintf(s->changes + used, sizeof s->changes - used, "%s%s=%s",
                                 k ? "; " : "", sc->swept_paths[k], sc->swept_values[k]);
    iv[0] = 0;
    s->values[0] = sc->name;
    s->values[1] = s->changes;
    return s->values;
}

/* comparison_receptance.csv and comparison_decay.csv from the layout metrics. */
static ft_status metrics_tables(const ft_study_set *set, ft_run *const *runs, ft_table **tr,
                                ft_table **td)
{
    static const char *const rn[] = {"variant", "f_hz", "load_at", "abs_m_per_n"};
    static const ft_column_type rt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_DOUBLE};
    static const char *const dn[] = {"variant", "f_hz", "decay_db_per_m"};
    static const ft_column_type dt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE};
    ft_table *t[2];
    const ft_table_columns spec[2] = {{4, rn, rt}, {3, dn, dt}};
    ft_status st = ft__tables_create(t, spec, 2);
    for (size_t c = 0; st == FT_OK && c < set->n_cases; c++) {
        if (!runs[c]->has_metrics)
            return ft__fail(FT_ERR_INVALID, "comparison: variant %s was run without the layout "
                            "metrics", set->cases[c].name);
        const char *name = set->cases[c].name;
        const ft_receptance_result *r = &runs[c]->metrics.rec;
        for (size_t l = 0; st == FT_OK && l < r->n_load; l++)
            for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
                const double dv[] = {0, r->f_hz[k], 0,
                                     cabs(r->alpha[(k * r->n_load + l) * r->n_resp])};
                const char *const s2[] = {name, NULL, r->load_labels[l], NULL};
                st = ft_table_add_row(t[0], dv, NULL, s2);
            }
        for (size_t k = 0; st == FT_OK && k < r->n_third; k++) {
            const double dv[] = {0, r->third_f_hz[k], r->third_db_per_m[k]};
            const char *const s3[] = {name, NULL, NULL};
            st = ft_table_add_row(t[1], dv, NULL, s3);
        }
    }
    if (st != FT_OK) {
        ft__tables_destroy(t, 2);
        return ft__fail_status(st);
    }
    *tr = t[0];
    *td = t[1];
    return FT_OK;
}

/* Two rails: the variants' own curves (their layout metrics would be one-rail figures):
 * comparison_receptance.csv (variant,f_hz,load,load_x_m,response_rail,abs_m_per_n: each load's
 * point receptance on the loaded rail, both rails for a wheelset, which a defect near one
 * rail tells apart) and comparison_decay.csv
 * (variant,f_hz,rail0_db_per_m,in_phase_db_per_m,out_of_phase_db_per_m: one-third octave
 * bands), from each variant's receptance.csv and tdr_third_octave.csv. */
static ft_status track_curves(const ft_study_set *set, ft_run *const *runs, ft_table **tr,
                              ft_table **td)
{
    static const char *const rn[] = {"variant", "f_hz", "load", "load_x_m", "response_rail",
                                     "abs_m_per_n"};
    static const ft_column_type rt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_INT, FT_COL_DOUBLE};
    static const char *const dn[] = {"variant", "f_hz", "rail0_db_per_m", "in_phase_db_per_m",
                                     "out_of_phase_db_per_m"};
    static const ft_column_type dt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE};
    ft_table *t[2];
    const ft_table_columns spec[2] = {{6, rn, rt}, {5, dn, dt}};
    ft_status st = ft__tables_create(t, spec, 2);
    for (size_t c = 0; st == FT_OK && c < set->n_cases; c++) {
        const char *name = set->cases[c].name;
        const ft_table *r = ft_run_find_table(runs[c], "receptance.csv");
        size_t col[6] = {0};
        static const char *const rc[6] = {"f_hz", "load", "load_x_m", "response_rail",
                                          "response_offset_m", "abs_m_per_n"};
        for (int k = 0; k < 6; k++)
            ft_table_find_column(r, rc[k], &col[k]);
        for (size_t i = 0; st == FT_OK && i < ft_table_rows(r); i++) {
            const char *load = ft_table_get_text(r, i, col[1]);
            const long rail = ft_table_get_int(r, i, col[3]);
            const int other = (!strcmp(load, ft_track_load_kind_name(FT_LOAD_RAIL0)) && rail != 0)
                              || (!strcmp(load, ft_track_load_kind_name(FT_LOAD_RAIL1))
                                  && rail != 1);
            if (ft_table_get_double(r, i, col[4]) != 0.0 || other)
                continue;
            const double dv[] = {0, ft_table_get_double(r, i, col[0]), 0,
                                 ft_table_get_double(r, i, col[2]), 0,
                                 ft_table_get_double(r, i, col[5])};
            const long iv[] = {0, 0, 0, 0, rail, 0};
            const char *const sv[] = {name, NULL, load, NULL, NULL, NULL};
            st = ft_table_add_row(t[0], dv, iv, sv);
        }
        const ft_table *d = ft_run_find_table(runs[c], "tdr_third_octave.csv");
        for (size_t i = 0; st == FT_OK && i < ft_table_rows(d); i++) {
            const double dv[] = {0, ft_table_get_double(d, i, 0), ft_table_get_double(d, i, 1),
                                 ft_table_get_double(d, i, 2), ft_table_get_double(d, i, 3)};
            const char *const sv[] = {name, NULL, NULL, NULL, NULL};
            st = ft_table_add_row(t[1], dv, NULL, sv);
        }
    }
    if (st != FT_OK) {
        ft__tables_destroy(t, 2);
        return ft__fail_status(st);
    }
    *tr = t[0];
    *td = t[1];
    return FT_OK;
}

ft_status ft_run_summary_tables(const ft_study_set *set, ft_run *const *runs, size_t *n,
                                const char **names, ft_table **tables)
{
    *n = 0;
    ft__error_clear();
    if (!set || set->n_cases == 0 || (!set->is_sweep && !set->is_compare))
        return FT_OK;
    ft_status st;
    if (set->is_compare) {
        static const char *const ln[] = {"variant", "changes"};
        static const ft_column_type lt[] = {FT_COL_TEXT, FT_COL_TEXT};
        compare_lead lead = {.set = set};
        st = figure_table(runs, set->n_cases, 2, ln, lt, compare_values, &lead, &tables[0]);
        /* the layout metrics are one-rail figures: two-rail variants are compared by their own
         * receptances, where every variant is two-rail and has them */
        int two_rail = 0, receptance = 1;
        for (size_t c = 0; c < set->n_cases; c++) {
            two_rail |= set->cases[c].study.rails == 2;
            receptance &= set->cases[c].study.rails == 2
                          && ft_run_find_table(runs[c], "receptance.csv") != NULL;
        }
        if (st == FT_OK && !two_rail)
            st = metrics_tables(set, runs, &tables[1], &tables[2]);
        else if (st == FT_OK && receptance)
            st = track_curves(set, runs, &tables[1], &tables[2]);
        if (st != FT_OK) {
            ft_table_destroy(tables[0]);
            return ft__fail_status(st);
        }
        names[0] = "comparison.csv";
        names[1] = "comparison_receptance.csv";
        names[2] = "comparison_decay.csv";
        *n = !two_rail || receptance ? 3 : 1;
        return FT_OK;
    }
    const size_t ns = set->cases[0].n_swept;
    const char **ln = calloc(1 + ns, sizeof *ln);
    ft_column_type *lt = calloc(1 + ns, sizeof *lt);
    const char **values = calloc(1 + ns, sizeof *values);
    char (*cn)[256] = calloc(ns ? ns : 1, sizeof *cn);
    if (!ln || !lt || !values || !cn) {
        free(ln);
        free(lt);
        free(values);
        free(cn);
        return ft__fail(FT_ERR_NOMEM, "out of memory");
    }
    ln[0] = "case";
    lt[0] = FT_COL_INT;
    for (size_t k = 0; k < ns; k++) { /* a swept key's column ends in its unit */
        ft_study_key_column(set->cases[0].swept_paths[k], cn[k], sizeof cn[k]);
        ln[1 + k] = cn[k];
        lt[1 + k] = FT_COL_TEXT;
    }
    sweep_lead lead = {set, values};
    st = figure_table(runs, set->n_cases, 1 + ns, ln, lt, sweep_values, &lead, &tables[0]);
    free(ln);
    free(lt);
    free(values);
    free(cn);
    if (st != FT_OK)
        return ft__fail_status(st);
    names[0] = "cases.csv";
    *n = 1;
    return FT_OK;
}

void ft_run_figure_order(const ft_run *run, size_t i, size_t *rank, double *key)
{
    const int ok = run && i < run->n_figures;
    *rank = ok ? ft__figure_rank(&run->figures[i]) : (size_t)-1;
    *key = ok ? run->figure_keys[i] : 0.0;
}
