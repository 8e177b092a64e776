/* The two-rail time-domain analysis of a study (track_time_domain.h): the speed sweep with
 * the observed sleepers' extremes, the history runs, the tables. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/track_time_domain.h"
#include "output/output.h"
#include "timedomain/td_internal.h"
#include "util/error.h"
#include "util/util.h"

void ft_track_td_analysis_free(ft_track_td_analysis *a)
{
    FT__FREE_AND_ZERO(a, a->summary, a->observe, a->observe_x_m, a->sleeper_min, a->sleeper_max);
}

typedef struct history_forward {
    const ft_track_td_analysis_request *rq;
    size_t index;
} history_forward;

static int forward_row(const ft_track_td_history_row *row, void *user)
{
    const history_forward *h = user;
    return h->rq->history(h->index, row, h->rq->history_user);
}

/* The results' arrays for the plan's speeds and observed sleepers. */
static ft_status allocate(ft_track_td_analysis *a, const ft_track_td_plan *plan)
{
    const size_t ns = a->n_speeds ? a->n_speeds : 1, no = a->n_observe;
    a->summary = calloc(ns, sizeof *a->summary);
    a->observe = calloc(no, sizeof *a->observe);
    a->observe_x_m = calloc(no, sizeof *a->observe_x_m);
    a->sleeper_min = calloc(ns * no * FT_TTD_N_QUANTITIES, sizeof *a->sleeper_min);
    a->sleeper_max = calloc(ns * no * FT_TTD_N_QUANTITIES, sizeof *a->sleeper_max);
    if (!a->summary || !a->observe || !a->observe_x_m || !a->sleeper_min || !a->sleeper_max)
        return ft__fail(FT_ERR_NOMEM, "time_domain: out of memory");
    ft_track_td_observed(plan, a->observe, a->observe_x_m);
    return FT_OK;
}

ft_status ft_track_td_analyse(const ft_track_cell *cell, const ft_track_td_analysis_request *rq,
                              ft_track_td_analysis *a)
{
    memset(a, 0, sizeof *a);
    ft__error_clear();
    a->speeds = rq->run.speeds;
    ft_track_td_plan *plan = NULL;
    ft_status st = ft_track_td_plan_create(&plan, cell, &rq->run);
    if (st != FT_OK)
        return ft__fail(st, "time_domain: %s", ft_errmsg());
    ft_track_td_plan_info_get(plan, &a->plan);
    a->n_speeds = ft_time_domain_speed_count(&rq->run.speeds);
    a->n_observe = a->plan.n_observe;
    st = allocate(a, plan);
    if (st == FT_OK)
        st = ft_track_td_run_all(plan, rq->n_threads > 0 ? rq->n_threads : 2, a->summary,
                                 a->sleeper_min, a->sleeper_max, rq->progress, rq->progress_user);
    for (size_t h = 0; st == FT_OK && h < rq->n_history; h++) {
        ft_track_td_summary sum;
        history_forward fw = {rq, h};
        const double V = rq->history_speeds[h] * ft__td_unit_m_s(&rq->run.speeds);
        st = ft_track_td_run(plan, V, &sum, NULL, NULL, rq->history ? forward_row : NULL, &fw);
    }
    if (st != FT_OK)
        ft__fail(st, "time_domain: %s", ft_track_td_errmsg(plan));
    ft_track_td_plan_destroy(plan);
    if (st != FT_OK)
        ft_track_td_analysis_free(a);
    return st;
}

/* ---- histories ------------------------------------------------------------------------------ */

static const char *const fixed_columns[8] = {"t_s", "x_m", "contact0_n", "contact1_n",
                                             "w_rail0_m", "w_rail1_m", "axle_z_m",
                                             "axle_roll_rad"};

size_t ft_track_td_history_n_columns(size_t n_observe)
{
    return 8 + n_observe * FT_TTD_N_QUANTITIES;
}

void ft_track_td_history_column_name(const long *observe, size_t n_observe, size_t col,
                                     char *buf, size_t len)
{
    if (!buf || !len)
        return;
    buf[0] = '\0';
    if (col < 8) {
        snprintf(buf, len, "%s", fixed_columns[col]);
        return;
    }
    const size_t k = col - 8, o = k / FT_TTD_N_QUANTITIES;
    if (o < n_observe)
        snprintf(buf, len, "s%ld_%s", observe[o],
                 ft_track_td_quantity_name((int)(k % FT_TTD_N_QUANTITIES)));
}

void ft_track_td_history_values(const ft_track_td_history_row *row, double *v)
{
    const double f[8] = {row->t_s, row->x_m, row->contact_n[0], row->contact_n[1],
                         row->w_rail_m[0], row->w_rail_m[1], row->axle_z_m, row->axle_roll_rad};
    memcpy(v, f, sizeof f);
    memcpy(v + 8, row->sleeper, row->n_observe * FT_TTD_N_QUANTITIES * sizeof *v);
}

/* ---- tables --------------------------------------------------------------------------------- */

static const char *const table_names[FT_TRACK_TD_N_TABLES] = {"contact_vs_speed.csv",
                                                              "sleeper_vs_speed.csv"};

const char *ft_track_td_table_name(int table)
{
    return table >= 0 && table < FT_TRACK_TD_N_TABLES ? table_names[table] : NULL;
}

/* The speed of row i as the study wrote it (km/h), not converted back and forth. */
static double speed_kmh(const ft_track_td_analysis *a, size_t i)
{
    const ft_time_domain_speeds *sp = &a->speeds;
    return sp->unit == FT_TD_SPEED_KM_H ? sp->min + (double)i * sp->step : a->summary[i].speed_kmh;
}

static ft_status fill(const ft_track_td_analysis *a, ft_table *const t[FT_TRACK_TD_N_TABLES])
{
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < a->n_speeds; i++) {
        const ft_track_td_summary *s = &a->summary[i];
        for (int j = 0; st == FT_OK && j < 2; j++) {
            const ft_track_td_wheel *w = &s->wheel[j];
            const double dv[] = {speed_kmh(a, i), 0, w->f_min_n, w->f_max_n, w->f_mean_n,
                                 s->f_static_n, 0, w->w_rail_min_m, w->w_rail_max_m};
            const long iv[] = {0, j, 0, 0, 0, 0, w->contact_lost, 0, 0};
            st = ft_table_add_row(t[FT_TRACK_TD_TABLE_CONTACT], dv, iv, NULL);
        }
        for (size_t o = 0; st == FT_OK && o < a->n_observe; o++)
            for (int q = 0; st == FT_OK && q < FT_TTD_N_QUANTITIES; q++) {
                const size_t k = (i * a->n_observe + o) * FT_TTD_N_QUANTITIES + (size_t)q;
                const double dv[] = {speed_kmh(a, i), 0, a->observe_x_m[o], 0,
                                     a->sleeper_min[k], a->sleeper_max[k]};
                const long iv[] = {0, a->observe[o], 0, 0, 0, 0};
                const char *sv[] = {NULL, NULL, NULL, ft_track_td_quantity_name(q), NULL, NULL};
                st = ft_table_add_row(t[FT_TRACK_TD_TABLE_SLEEPER], dv, iv, sv);
            }
    }
    return st;
}

ft_status ft_track_td_analysis_tables(const ft_track_td_analysis *a,
                                      ft_table *t[FT_TRACK_TD_N_TABLES])
{
    static const char *const cn[] = {"speed_kmh", "wheel", "f_min_n", "f_max_n", "f_mean_n",
                                     "f_static_n", "contact_lost", "w_rail_min_m",
                                     "w_rail_max_m"};
    static const ft_column_type ct[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};
    static const char *const sn[] = {"speed_kmh", "sleeper", "x_m", "quantity", "min", "max"};
    static const ft_column_type stp[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE, FT_COL_TEXT,
                                         FT_COL_DOUBLE, FT_COL_DOUBLE};
    const ft_table_columns spec[FT_TRACK_TD_N_TABLES] = {{9, cn, ct}, {6, sn, stp}};
    ft_status st = ft__tables_create(t, spec, FT_TRACK_TD_N_TABLES);
    if (st == FT_OK)
        st = fill(a, t);
    if (st != FT_OK)
        ft__tables_destroy(t, FT_TRACK_TD_N_TABLES);
    return st;
}
