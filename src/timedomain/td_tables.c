/* The time-domain analysis's result tables (time_domain_analysis.h). */
#include "floqtrack/time_domain_analysis.h"
#include "output/output.h"

static const char *const table_names[FT_TIME_DOMAIN_N_TABLES] = {
    "contact_vs_speed.csv", "contact_vs_speed_settled.csv", "settlement.csv"};

static const char *const history_columns[FT_TIME_DOMAIN_HISTORY_COLUMNS] = {
    "t_s", "x_m", "contact_n", "w_rail_m", "w_wheel_m"};

const char *ft_time_domain_table_name(int table)
{
    return table >= 0 && table < FT_TIME_DOMAIN_N_TABLES ? table_names[table] : NULL;
}

const char *ft_time_domain_history_column(int column)
{
    return column >= 0 && column < FT_TIME_DOMAIN_HISTORY_COLUMNS ? history_columns[column] : NULL;
}

static ft_status contact_rows(const ft_time_domain_summary *td, size_t n,
                              const ft_time_domain_speeds *sp, ft_table *t)
{
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < n; i++) {
        const ft_time_domain_summary *s = &td[i];
        /* the speed as the study wrote it, not converted back and forth */
        const double kmh = sp->unit == FT_TD_SPEED_KM_H ? sp->min + (double)i * sp->step
                                                        : s->speed_kmh;
        const double dv[] = {kmh, s->f_min_n, s->f_max_n, s->f_mean_n, s->f_static_n, 0};
        const long iv[] = {0, 0, 0, 0, 0, s->contact_lost};
        st = ft_table_add_row(t, dv, iv, NULL);
    }
    return st;
}

ft_status ft_time_domain_analysis_tables(const ft_time_domain_analysis *a,
                                         ft_table *t[FT_TIME_DOMAIN_N_TABLES])
{
    static const char *const cn[] = {"speed_kmh", "f_min_n", "f_max_n", "f_mean_n", "f_static_n",
                                     "contact_lost"};
    static const ft_column_type ct[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_INT};
    static const char *const sn[] = {"x_m", "max_ballast_force_n", "settlement_m", "gap_m"};
    static const ft_column_type stp[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                         FT_COL_DOUBLE};
    const ft_table_columns spec[FT_TIME_DOMAIN_N_TABLES] = {{6, cn, ct}, {6, cn, ct}, {4, sn, stp}};
    ft_status st = ft__tables_create(t, spec, FT_TIME_DOMAIN_N_TABLES);
    if (st == FT_OK)
        st = contact_rows(a->summary, a->n_speeds, &a->speeds, t[FT_TIME_DOMAIN_TABLE_CONTACT]);
    if (st == FT_OK && a->settled)
        st = contact_rows(a->settled, a->n_speeds, &a->speeds,
                          t[FT_TIME_DOMAIN_TABLE_CONTACT_SETTLED]);
    for (size_t i = 0; st == FT_OK && a->settled && i < a->n_supports; i++) {
        const double dv[] = {a->support_x_m[i], a->max_ballast_force_n[i], a->settlement_m[i],
                             a->gap_m[i]};
        st = ft_table_add_row(t[FT_TIME_DOMAIN_TABLE_SETTLEMENT], dv, NULL, NULL);
    }
    if (st != FT_OK) {
        ft__tables_destroy(t, FT_TIME_DOMAIN_N_TABLES);
        return st;
    }
    if (!a->settled)
        ft__tables_destroy(t + FT_TIME_DOMAIN_TABLE_CONTACT_SETTLED, 2);
    return FT_OK;
}
