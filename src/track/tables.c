/* Two-rail results as tables with named, unit-suffixed columns (for the writers). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "floqtrack/track.h"

static const char *const quantity[FT_SLEEPER_N_RESPONSES] = {
    "w_seat0_m_per_n", "w_seat1_m_per_n", "w_centre_m_per_n", "heave_m_per_n",
    "roll_rad_per_n", "pitch_rad_per_n", "moment_seat0_nm_per_n", "moment_seat1_nm_per_n",
    "moment_centre_nm_per_n"};

/* A table's columns: names and types, n_cols of them. */
typedef struct table_spec {
    const char *const *names;
    const ft_column_type *types;
    size_t n_cols;
} table_spec;

/* Create the tables of a list of specifications (stopping at the first failure). */
static ft_status create_all(ft_table **t, const table_spec *spec, int n)
{
    ft_status st = FT_OK;
    for (int i = 0; st == FT_OK && i < n; i++)
        st = ft_table_create(t + i, spec[i].n_cols, spec[i].names, spec[i].types);
    return st;
}

static void destroy_all(ft_table **t, int n)
{
    for (int i = 0; i < n; i++) {
        ft_table_destroy(t[i]);
        t[i] = NULL;
    }
}

static ft_status band_rows(ft_table *t, const char *family, const ft_band *b, size_t n)
{
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < n; i++) {
        const double dv[] = {0.0, 0.0, 0.0, b[i].f_lo_hz, b[i].f_hi_hz};
        const long iv[] = {0, (long)i + 1, 0, 0, 0};
        const char *const sv[] = {family, NULL, b[i].kind == FT_BAND_PASS ? "pass" : "stop",
                                  NULL, NULL};
        st = ft_table_add_row(t, dv, iv, sv);
    }
    return st;
}

ft_status ft_track_bands_tables(const ft_track_bands_result *r, ft_table **bands,
                                ft_table **edges, ft_table **pp, ft_table **modes)
{
    ft_table *t[4] = {NULL, NULL, NULL, NULL};
    static const char *const bn[] = {"f_hz", "wave", "family", "mu_re", "mu_im", "decay_db_per_m"};
    static const ft_column_type bt[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const en[] = {"family", "band", "kind", "f_lo_hz", "f_hi_hz"};
    static const ft_column_type et[] = {FT_COL_TEXT, FT_COL_INT, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};
    static const char *const pn[] = {"span_m", "mode", "f_hz"};
    static const ft_column_type pt[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE};
    static const char *const mn[] = {"sleeper", "mode", "f_hz"};
    static const ft_column_type mt[] = {FT_COL_INT, FT_COL_INT, FT_COL_DOUBLE};
    const table_spec spec[4] = {{bn, bt, 6}, {en, et, 5}, {pn, pt, 3}, {mn, mt, 3}};
    ft_status st = create_all(t, spec, 4);
    for (size_t i = 0; st == FT_OK && i < r->n_freq; i++)
        for (size_t k = 0; st == FT_OK && k < r->n_waves; k++) {
            const double complex mu = r->mu[i * r->n_waves + k];
            const double dv[] = {r->f_hz[i], 0.0, 0.0, creal(mu), cimag(mu),
                                 r->decay_db_per_m[i * r->n_waves + k]};
            const long iv[] = {0, (long)k + 1, 0, 0, 0, 0};
            const char *const sv[] = {NULL, NULL, ft_wave_family_name(r->family[k]), NULL, NULL,
                                      NULL};
            st = ft_table_add_row(t[0], dv, iv, sv);
        }
    static const char *const fam[3] = {"all", "symmetric", "antisymmetric"};
    for (int s = 0; st == FT_OK && s < 3; s++)
        st = band_rows(t[1], fam[s], r->bands[s], r->n_bands[s]);
    for (size_t i = 0; st == FT_OK && i < r->n_pinned_pinned; i++) {
        const ft_pinned_pinned *p = &r->pinned_pinned[i];
        const double dv[] = {p->span_m, 0.0, p->f_hz};
        const long iv[] = {0, p->mode, 0};
        st = ft_table_add_row(t[2], dv, iv, NULL);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_sleeper_modes; i++) {
        const ft_sleeper_mode *m = &r->sleeper_modes[i];
        const double dv[] = {0.0, 0.0, m->f_hz};
        const long iv[] = {(long)m->sleeper, m->mode, 0};
        st = ft_table_add_row(t[3], dv, iv, NULL);
    }
    if (st != FT_OK)
        destroy_all(t, 4);
    *bands = t[0];
    *edges = t[1];
    *pp = t[2];
    *modes = t[3];
    return st;
}

static ft_status receptance_rows(ft_table *t, const ft_track_receptance_result *r,
                                 const ft_track_receptance_request *req)
{
    ft_status st = FT_OK;
    /* one block of rows per (load, response, rail), b = (i n_resp + j) 2 + rail */
    for (size_t b = 0; b < r->n_load * r->n_resp * 2; b++) {
        const size_t i = b / (2 * r->n_resp), j = (b / 2) % r->n_resp;
        const long rail = (long)(b % 2);
        for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
            const double complex a = r->alpha[k * r->n_load * r->n_resp * 2 + b];
            const double dv[] = {r->f_hz[k], 0.0, req->loads[i].x, 0.0, r->resp_offsets[j],
                                 creal(a), cimag(a), cabs(a), carg(a) * 180.0 / M_PI};
            const long iv[] = {0, 0, 0, rail, 0, 0, 0, 0, 0};
            const char *const sv[] = {NULL, ft_track_load_kind_name(req->loads[i].kind), NULL,
                                      NULL, NULL, NULL, NULL, NULL, NULL};
            st = ft_table_add_row(t, dv, iv, sv);
        }
    }
    return st;
}

static ft_status decay_rows(ft_table *t, const double *f, const double *v, size_t n)
{
    ft_status st = FT_OK;
    for (size_t k = 0; st == FT_OK && k < n; k++) {
        const double dv[] = {f[k], v[3 * k], v[3 * k + 1], v[3 * k + 2]};
        st = ft_table_add_row(t, dv, NULL, NULL);
    }
    return st;
}

static ft_status sleeper_rows(ft_table *t, const ft_track_receptance_result *r,
                              const ft_track_receptance_request *req)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < r->n_load; i++)
        for (size_t s = 0; s < r->n_sleepers; s++)
            for (int q = 0; q < FT_SLEEPER_N_RESPONSES; q++)
                for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
                    const double complex a =
                        r->sleeper[((k * r->n_load + i) * r->n_sleepers + s)
                                   * FT_SLEEPER_N_RESPONSES + (size_t)q];
                    const double dv[] = {r->f_hz[k], 0.0, 0.0, 0.0, creal(a), cimag(a), cabs(a)};
                    const long iv[] = {0, 0, req->sleepers[s], 0, 0, 0, 0};
                    const char *const sv[] = {NULL, ft_track_load_kind_name(req->loads[i].kind),
                                              NULL, quantity[q], NULL, NULL, NULL};
                    st = ft_table_add_row(t, dv, iv, sv);
                }
    return st;
}

ft_status ft_track_receptance_tables(const ft_track_receptance_result *r,
                                     const ft_track_receptance_request *req, ft_table **rec,
                                     ft_table **decay, ft_table **third, ft_table **sleeper)
{
    ft_table *t[4] = {NULL, NULL, NULL, NULL};
    static const char *const rn[] = {"f_hz", "load", "load_x_m", "response_rail",
                                     "response_offset_m", "re_m_per_n", "im_m_per_n",
                                     "abs_m_per_n", "phase_deg"};
    static const ft_column_type rt[] = {FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_INT,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const dn[] = {"f_hz", "rail0_db_per_m", "in_phase_db_per_m",
                                     "out_of_phase_db_per_m"};
    static const ft_column_type dt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};
    static const char *const sn[] = {"f_hz", "load", "sleeper", "quantity", "re", "im", "abs"};
    static const ft_column_type stp[] = {FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_INT, FT_COL_TEXT,
                                         FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    const table_spec spec[4] = {{rn, rt, 9}, {dn, dt, 4}, {dn, dt, 4}, {sn, stp, 7}};
    ft_status st = create_all(t, spec, 4);
    if (st == FT_OK)
        st = receptance_rows(t[0], r, req);
    if (st == FT_OK)
        st = decay_rows(t[1], r->f_hz, r->tdr_db_per_m, r->n_freq);
    if (st == FT_OK)
        st = decay_rows(t[2], r->third_f_hz, r->third_db_per_m, r->n_third);
    if (st == FT_OK)
        st = sleeper_rows(t[3], r, req);
    if (st != FT_OK)
        destroy_all(t, 4);
    *rec = t[0];
    *decay = t[1];
    *third = t[2];
    *sleeper = t[3];
    return st;
}
