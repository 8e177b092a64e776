/* Band results as tables with named, unit-suffixed columns. */
#include <stdint.h>
#include <stdlib.h>

#include "floqtrack/bands.h"
#include "output/output.h"
#include "util/util.h"

static const char *const band_kind_names[] = {"stop", "pass"};
FT__ENUM_NAMES(ft_band_kind, ft_band_kind, band_kind_names)

ft_status ft_bands_tables(const ft_bands_result *r, ft_table **bands, ft_table **edges,
                          ft_table **pp)
{
    *bands = *edges = *pp = NULL;
    static const char *const bn[] = {"f_hz", "wave", "mu_re", "mu_im", "decay_db_per_m"};
    static const ft_column_type bt[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};
    static const char *const en[] = {"band", "kind", "f_lo_hz", "f_hi_hz"};
    static const ft_column_type et[] = {FT_COL_INT, FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const pn[] = {"span_m", "mode", "f_hz"};
    static const ft_column_type pt[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE};
    ft_status st = ft_table_create(bands, 5, bn, bt);
    if (st == FT_OK)
        st = ft_table_create(edges, 4, en, et);
    if (st == FT_OK)
        st = ft_table_create(pp, 3, pn, pt);
    /* the rows in one allocation (issue 12: 20,000 rows of a 10,000-frequency sweep) */
    if (st == FT_OK && r->n_waves > 0 && r->n_freq > SIZE_MAX / r->n_waves)
        st = FT_ERR_NOMEM;
    if (st == FT_OK)
        st = ft__table_reserve(*bands, r->n_freq * r->n_waves);
    for (size_t i = 0; st == FT_OK && i < r->n_freq; i++)
        for (size_t k = 0; st == FT_OK && k < r->n_waves; k++) {
            const double complex mu = r->mu[i * r->n_waves + k];
            const double dv[] = {r->f_hz[i], 0.0, creal(mu), cimag(mu),
                                 r->decay_db_per_m[i * r->n_waves + k]};
            const long iv[] = {0, (long)k + 1, 0, 0, 0};
            st = ft_table_add_row(*bands, dv, iv, NULL);
        }
    for (size_t i = 0; st == FT_OK && i < r->n_bands; i++) {
        const ft_band *b = &r->bands[i];
        const double dv[] = {0.0, 0.0, b->f_lo_hz, b->f_hi_hz};
        const long iv[] = {(long)i + 1, 0, 0, 0};
        const char *const sv[] = {NULL, ft_band_kind_name(b->kind), NULL, NULL};
        st = ft_table_add_row(*edges, dv, iv, sv);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_pinned_pinned; i++) {
        const ft_pinned_pinned *p = &r->pinned_pinned[i];
        const double dv[] = {p->span_m, 0.0, p->f_hz};
        const long iv[] = {0, p->mode, 0};
        st = ft_table_add_row(*pp, dv, iv, NULL);
    }
    if (st != FT_OK) {
        ft_table_destroy(*bands);
        ft_table_destroy(*edges);
        ft_table_destroy(*pp);
        *bands = *edges = *pp = NULL;
    }
    return st;
}

const ft_band *ft_bands_first_stop(const ft_bands_result *r)
{
    for (size_t i = 1; i < r->n_bands; i++)
        if (r->bands[i].kind == FT_BAND_STOP && r->bands[i - 1].kind == FT_BAND_PASS)
            return &r->bands[i];
    return NULL;
}
