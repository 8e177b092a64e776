/* The moving-load analysis's result tables (moving_analysis.h: ft_moving_analysis_tables). */
#include <math.h>

#include "floqtrack/moving_analysis.h"
#include "moving/periodic_internal.h"
#include "output/output.h"
#include "util/error.h"

static const char *const table_names[FT_MOVING_N_TABLES] = {
    "regions.csv",         "boundaries.csv",        "critical_speeds.csv",
    "moving_response.csv", "constant_load.csv",     "moving_profile.csv",
    "periodic_response.csv", "periodic_resonances.csv", "periodic_oscillating.csv"};

const char *ft_moving_table_name(int table)
{
    return table >= 0 && table < FT_MOVING_N_TABLES ? table_names[table] : NULL;
}

const char *ft_moving_table_skipped(const ft_moving_analysis *a,
                                    const ft_moving_analysis_request *rq, int table)
{
    /* ft_moving_analyse: a damped track without the law computes the response map, so none
     * computed means one of the two reasons */
    static const char *const maxwell =
        "a support carries loss_law maxwell, which the continuous module's smeared foundation "
        "(one spring) cannot: it would keep the law's static stiffness and none of its loss; "
        "the periodic track's tables carry the law";
    static const char *const undamped =
        "the track is undamped: the steady state is not unique past the critical speed";
    const char *why = a->law_not_smeared ? maxwell : undamped;
    switch (table) {
    case FT_MOVING_TABLE_RESPONSE:
        return a->continuous.n_response == 0 ? why : NULL;
    case FT_MOVING_TABLE_CONSTANT:
        return rq->force_constant_n > 0.0 && a->n_constant == 0 ? why : NULL;
    case FT_MOVING_TABLE_PROFILE: /* the periodic track's on a layout with the law */
        return a->n_profile == 0 ? undamped : NULL;
    default:
        return NULL;
    }
}

double ft_speed_kmh(double v_m_s) { return nearbyint(3.6 * v_m_s * 1e9) / 1e9; }

/* regions, boundaries, critical speeds and the response map of the continuous maps */
static ft_status continuous_rows(const ft_moving_continuous_result *r, ft_table **t)
{
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < r->n_regions; i++) {
        const ft_moving_region_point *p = &r->regions[i];
        const double dv[] = {p->speed_m_s, p->f_hz, p->V0, p->Omega, 0, 0, 0};
        const long iv[] = {0, 0, 0, 0, 0, p->n_propagating, p->region};
        const char *const sv[] = {NULL, NULL, NULL, NULL, ft_moving_region_name(p->region), NULL,
                                  NULL};
        st = ft_table_add_row(t[FT_MOVING_TABLE_REGIONS], dv, iv, sv);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_boundary; i++) {
        const ft_moving_boundary_point *p = &r->boundary[i];
        const double dv[] = {0, p->V0, p->Omega, p->speed_m_s, p->f_hz};
        const long iv[] = {p->curve, 0, 0, 0, 0};
        st = ft_table_add_row(t[FT_MOVING_TABLE_BOUNDARIES], dv, iv, NULL);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_critical; i++) {
        const ft_moving_critical_speed *p = &r->critical[i];
        const double dv[] = {0, p->speed_m_s, p->V0, ft_speed_kmh(p->speed_m_s)};
        const char *const sv[] = {ft_moving_critical_kind_name(p->kind), NULL, NULL, NULL};
        st = ft_table_add_row(t[FT_MOVING_TABLE_CRITICAL], dv, NULL, sv);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_response; i++) {
        const ft_moving_response_point *p = &r->response[i];
        const double dv[] = {p->speed_m_s, p->f_hz, p->abs_w_under_load_m, p->phase_deg};
        st = ft_table_add_row(t[FT_MOVING_TABLE_RESPONSE], dv, NULL, NULL);
    }
    return st;
}

/* A point the quadrature did not converge at is never written (ft_moving_analyse refuses it
 * already; a result built otherwise is checked here). */
static ft_status check_converged(const ft_moving_periodic_point *q, const char *what)
{
    if (q->converged)
        return FT_OK;
    return ft__fail(FT_ERR_NUMERIC, "moving_load (%s): the quadrature did not converge at %g m/s, "
                    "%g Hz", what, q->speed_m_s, q->f_hz);
}

/* The rows of one periodic result: the response (constant load, FT__MP_TABLE_RESPONSE columns)
 * or the oscillating grid (FT__MP_TABLE_OSCILLATING) into resp, the resonances into res (may be
 * NULL); with pair, a first text column naming the pair (two rails). */
ft_status ft__mp_table_rows(const ft_moving_periodic_result *r, const char *pair, int oscillating,
                            ft_table *resp, ft_table *res)
{
    const size_t o = pair ? 1 : 0;
    const char *what = oscillating ? "periodic track, oscillating load" : "periodic track";
    ft_status st = FT_OK;
    /* speed-major, as the library orders the grid: point (i_speed, i_freq) */
    for (size_t i = 0; st == FT_OK && i < r->n_speeds * r->n_freq; i++) {
        const ft_moving_periodic_point *q = &r->points[i];
        st = check_converged(q, what);
        double dv[9] = {0};
        const char *sv[9] = {pair};
        const double w[8] = {q->mean_abs_m, q->abs_max_m, q->abs_min_m, q->modulation,
                             oscillating ? q->phase_deg : q->x_max_m, q->phase_deg};
        dv[o] = q->speed_m_s;
        dv[o + 1] = ft_speed_kmh(q->speed_m_s);
        const size_t k0 = o + 2 + (size_t)(oscillating != 0);
        if (oscillating)
            dv[o + 2] = q->f_hz;
        for (size_t k = 0; k < 6 - (size_t)(oscillating != 0); k++)
            dv[k0 + k] = w[k];
        if (st == FT_OK)
            st = ft_table_add_row(resp, dv, NULL, sv);
    }
    for (size_t i = 0; res && st == FT_OK && i < r->n_resonances; i++) {
        const ft_moving_periodic_resonance *q = &r->resonances[i];
        double dv[7] = {0};
        long iv[7] = {0};
        const char *sv[7] = {pair};
        sv[o] = ft_moving_periodic_resonance_kind_name(q->kind);
        dv[o + 1] = q->speed_m_s;
        dv[o + 2] = ft_speed_kmh(q->speed_m_s);
        iv[o + 3] = q->order;
        dv[o + 4] = q->track_f_hz;
        dv[o + 5] = q->abs_max_m;
        st = ft_table_add_row(res, dv, iv, sv);
    }
    return st;
}

/* The columns of the periodic tables: FT__MP_TABLE_RESPONSE, _RESONANCES, _OSCILLATING; with_pair
 * puts the text column "pair" first. names and types hold at least 9 entries. */
ft_table_columns ft__mp_table_columns(int table, int with_pair, const char **names,
                                      ft_column_type *types)
{
    static const char *const pn[] = {"speed_m_s", "speed_kmh", "mean_abs_w_m", "max_abs_w_m",
                                     "min_abs_w_m", "modulation", "x_max_m", "phase_deg"};
    static const char *const qn[] = {"kind", "speed_m_s", "speed_kmh", "order", "track_f_hz",
                                     "abs_max_w_m"};
    static const ft_column_type qt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_INT,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const on[] = {"speed_m_s", "speed_kmh", "f_hz", "mean_abs_w_m",
                                     "max_abs_w_m", "min_abs_w_m", "modulation", "phase_deg"};
    const char *const *n = table == FT__MP_TABLE_RESPONSE ? pn : table == FT__MP_TABLE_OSCILLATING
                                                                     ? on
                                                                     : qn;
    const size_t nc = table == FT__MP_TABLE_RESONANCES ? 6 : 8, o = with_pair ? 1 : 0;
    if (with_pair) {
        names[0] = "pair";
        types[0] = FT_COL_TEXT;
    }
    for (size_t i = 0; i < nc; i++) {
        names[o + i] = n[i];
        types[o + i] = table == FT__MP_TABLE_RESONANCES ? qt[i] : FT_COL_DOUBLE;
    }
    const ft_table_columns c = {nc + o, names, types};
    return c;
}

ft_status ft_moving_analysis_tables(const ft_moving_analysis *a, ft_table *t[FT_MOVING_N_TABLES])
{
    static const char *const gn[] = {"speed_m_s", "f_hz", "V0", "Omega", "region",
                                     "n_propagating", "region_code"};
    static const ft_column_type gt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_TEXT, FT_COL_INT, FT_COL_INT};
    static const char *const bn[] = {"curve", "V0", "Omega", "speed_m_s", "f_hz"};
    static const ft_column_type bt[] = {FT_COL_INT, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};
    static const char *const cn[] = {"kind", "speed_m_s", "V0", "speed_kmh"};
    static const ft_column_type ct[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const rn[] = {"speed_m_s", "f_hz", "abs_w_under_load_m", "phase_deg"};
    static const char *const kn[] = {"speed_m_s", "speed_kmh", "abs_w_under_load_m"};
    static const char *const fn[] = {"speed_m_s", "speed_kmh", "xi_m", "re_w_m", "im_w_m",
                                     "abs_w_m"};
    const char *pnames[3][9];
    ft_column_type ptypes[3][9];
    /* a discrete layout's deflection lines: the instant (load_at) after speed_kmh */
    static const char *const fpn[] = {"speed_m_s", "speed_kmh", "load_at", "xi_m", "re_w_m",
                                      "im_w_m", "abs_w_m"};
    static const ft_column_type fpt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_TEXT,
                                         FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                         FT_COL_DOUBLE};
    /* every other column is a double */
    static const ft_column_type dd[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    const ft_table_columns fc = a->profile_load_at ? (ft_table_columns){7, fpn, fpt}
                                                   : (ft_table_columns){6, fn, dd};
    const ft_table_columns spec[FT_MOVING_N_TABLES] = {
        {7, gn, gt}, {5, bn, bt}, {4, cn, ct}, {4, rn, dd}, {3, kn, dd},
        fc,
        ft__mp_table_columns(FT__MP_TABLE_RESPONSE, 0, pnames[0], ptypes[0]),
        ft__mp_table_columns(FT__MP_TABLE_RESONANCES, 0, pnames[1], ptypes[1]),
        ft__mp_table_columns(FT__MP_TABLE_OSCILLATING, 0, pnames[2], ptypes[2])};
    ft_status st = ft__tables_create(t, spec, FT_MOVING_N_TABLES);
    if (st == FT_OK)
        st = continuous_rows(&a->continuous, t);
    for (size_t i = 0; st == FT_OK && i < a->n_constant; i++) {
        const double dv[] = {a->constant_speed_m_s[i], ft_speed_kmh(a->constant_speed_m_s[i]),
                             a->constant_abs_w_m[i]};
        st = ft_table_add_row(t[FT_MOVING_TABLE_CONSTANT], dv, NULL, NULL);
    }
    for (size_t i = 0; st == FT_OK && i < a->n_profile; i++) {
        const double complex w = a->profile_w_m[i];
        const double v = a->profile_speed_m_s[i], kmh = ft_speed_kmh(v);
        if (a->profile_load_at) {
            const double dv[] = {v, kmh, 0.0, a->profile_xi_m[i], creal(w), cimag(w), cabs(w)};
            const char *const sv[] = {NULL, NULL,
                                      a->profile_load_at[i] ? "midspan" : "support", NULL, NULL,
                                      NULL, NULL};
            st = ft_table_add_row(t[FT_MOVING_TABLE_PROFILE], dv, NULL, sv);
        } else {
            const double dv[] = {v, kmh, a->profile_xi_m[i], creal(w), cimag(w), cabs(w)};
            st = ft_table_add_row(t[FT_MOVING_TABLE_PROFILE], dv, NULL, NULL);
        }
    }
    if (st == FT_OK && a->has_periodic)
        st = ft__mp_table_rows(&a->periodic, NULL, 0, t[FT_MOVING_TABLE_PERIODIC],
                               t[FT_MOVING_TABLE_PERIODIC_RESONANCES]);
    if (st == FT_OK && a->has_oscillating)
        st = ft__mp_table_rows(&a->oscillating, NULL, 1, t[FT_MOVING_TABLE_OSCILLATING], NULL);
    if (st != FT_OK) {
        ft__tables_destroy(t, FT_MOVING_N_TABLES);
        return st;
    }
    /* the tables of what was not computed are left out */
    const int have[FT_MOVING_N_TABLES] = {1, 1, 1, a->continuous.n_response > 0,
                                          a->n_constant > 0, a->n_profile > 0, a->has_periodic,
                                          a->has_periodic, a->has_oscillating};
    for (int i = 0; i < FT_MOVING_N_TABLES; i++)
        if (!have[i]) {
            ft_table_destroy(t[i]);
            t[i] = NULL;
        }
    return FT_OK;
}
