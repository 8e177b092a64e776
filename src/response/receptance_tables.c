/* The receptance analysis's result tables (receptance.h: ft_receptance_tables). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/receptance.h"
#include "output/output.h"

static const char *const table_names[FT_RECEPTANCE_N_TABLES] = {
    "receptance.csv", "decay_rate.csv", "tdr_third_octave.csv", "resonances.csv",
    "defect_modes.csv"};

const char *ft_receptance_table_name(int table)
{
    return table >= 0 && table < FT_RECEPTANCE_N_TABLES ? table_names[table] : NULL;
}

/* The label of response j of load i: the load's own label for the point receptance, else the
 * response position from the support in metres ("midspan+0.6" from a mid-span load). */
static void response_label(const ft_receptance_result *r, const ft_receptance_request *rq,
                           size_t i, size_t j, char *buf, size_t len)
{
    if (j == 0) {
        snprintf(buf, len, "%s", r->load_labels[i]);
        return;
    }
    if (rq->load_at[i].kind == FT_POS_MIDSPAN) {
        snprintf(buf, len, "midspan%+.10g", r->resp_offsets[j]);
        return;
    }
    const double base = rq->load_at[i].kind == FT_POS_OFFSET ? rq->load_at[i].offset : 0.0;
    const ft_position p = {FT_POS_OFFSET, base + r->resp_offsets[j]};
    ft_position_label(&p, buf, len);
}

static ft_status receptance_rows(const ft_receptance_result *r, const ft_receptance_request *rq,
                                 ft_table *t)
{
    ft_status st = FT_OK;
    /* one block of rows per (load, response) pair, frequencies ascending */
    for (size_t i = 0; st == FT_OK && i < r->n_load; i++)
        for (size_t j = 0; st == FT_OK && j < r->n_resp; j++) {
            char label[32];
            response_label(r, rq, i, j, label, sizeof label);
            for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
                const double complex a = r->alpha[(k * r->n_load + i) * r->n_resp + j];
                const double dv[] = {r->f_hz[k], 0, 0, creal(a), cimag(a), cabs(a),
                                     atan2(cimag(a), creal(a)) * 180.0 / M_PI};
                const char *const sv[] = {NULL, r->load_labels[i], label, NULL, NULL, NULL, NULL};
                st = ft_table_add_row(t, dv, NULL, sv);
            }
        }
    return st;
}

ft_status ft_receptance_tables(const ft_receptance_result *r, const ft_receptance_request *rq,
                               ft_table *t[FT_RECEPTANCE_N_TABLES])
{
    static const char *const rn[] = {"f_hz", "load_at", "response_at", "re_m_per_n",
                                     "im_m_per_n", "abs_m_per_n", "phase_deg"};
    static const ft_column_type rt[] = {FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const dn[] = {"f_hz", "decay_db_per_m", "wave_decay_db_per_m"};
    static const ft_column_type dt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const tn[] = {"f_hz", "decay_db_per_m"};
    static const ft_column_type tt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const sn[] = {"name", "f_hz", "abs_m_per_n", "position"};
    static const ft_column_type stt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_TEXT};
    static const char *const mn[] = {"mode", "f_hz"};
    static const ft_column_type mt[] = {FT_COL_INT, FT_COL_DOUBLE};
    const ft_table_columns spec[FT_RECEPTANCE_N_TABLES] = {
        {7, rn, rt}, {3, dn, dt}, {2, tn, tt}, {4, sn, stt}, {2, mn, mt}};
    ft_status st = ft__tables_create(t, spec, FT_RECEPTANCE_N_TABLES);
    if (st == FT_OK)
        st = receptance_rows(r, rq, t[FT_RECEPTANCE_TABLE_RECEPTANCE]);
    for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
        const double dv[] = {r->f_hz[k], r->tdr_db_per_m[k], r->wave_decay_db_per_m[k]};
        st = ft_table_add_row(t[FT_RECEPTANCE_TABLE_DECAY_RATE], dv, NULL, NULL);
    }
    for (size_t k = 0; st == FT_OK && k < r->n_third; k++) {
        const double dv[] = {r->third_f_hz[k], r->third_db_per_m[k]};
        st = ft_table_add_row(t[FT_RECEPTANCE_TABLE_THIRD_OCTAVE], dv, NULL, NULL);
    }
    for (size_t k = 0; st == FT_OK && k < r->n_resonances; k++) {
        const ft_resonance *x = &r->resonances[k];
        const double dv[] = {0, x->f_hz, x->abs_m_per_n, 0};
        const char *const sv[] = {x->name, NULL, NULL, x->position};
        st = ft_table_add_row(t[FT_RECEPTANCE_TABLE_RESONANCES], dv, NULL, sv);
    }
    for (size_t k = 0; st == FT_OK && k < r->n_defect_modes; k++) {
        const double dv[] = {0, r->defect_modes_hz[k]};
        const long iv[] = {(long)k + 1, 0};
        st = ft_table_add_row(t[FT_RECEPTANCE_TABLE_DEFECT_MODES], dv, iv, NULL);
    }
    if (st == FT_OK && rq->n_defects == 0) { /* the table exists with defects only */
        ft_table_destroy(t[FT_RECEPTANCE_TABLE_DEFECT_MODES]);
        t[FT_RECEPTANCE_TABLE_DEFECT_MODES] = NULL;
    }
    if (st != FT_OK)
        ft__tables_destroy(t, FT_RECEPTANCE_N_TABLES);
    return st;
}
