/* The two-rail crosscheck's table (crosscheck.h: ft_track_crosscheck_table). */
#include "floqtrack/crosscheck.h"

ft_status ft_track_crosscheck_table(const ft_track_crosscheck_result *r, ft_table **t)
{
    static const char *const n[] = {"check", "family", "position", "f_hz", "speed_kmh",
                                    "frequency_domain", "time_domain", "rel_diff"};
    static const ft_column_type ty[] = {FT_COL_TEXT, FT_COL_TEXT, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};
    ft_status st = ft_table_create(t, 8, n, ty);
    for (size_t i = 0; st == FT_OK && i < r->n_rows; i++) {
        const ft_crosscheck_row *x = &r->rows[i].row;
        const double dv[] = {0, 0, 0, x->f_hz, x->speed_kmh, x->frequency_domain,
                             x->time_domain, x->rel_diff};
        const char *const sv[] = {x->check, r->rows[i].family, x->position, NULL, NULL, NULL,
                                  NULL, NULL};
        st = ft_table_add_row(*t, dv, NULL, sv);
    }
    if (st != FT_OK) {
        ft_table_destroy(*t);
        *t = NULL;
    }
    return st;
}
