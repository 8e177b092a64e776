/* Headline figures of a track for layout comparisons (docs/theory-receptance.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/bands.h"
#include "floqtrack/receptance.h"
#include "util/error.h"

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

void ft_layout_metrics_free(ft_layout_metrics *m)
{
    if (!m)
        return;
    ft_receptance_result_free(&m->rec);
}

ft_status ft_layout_metrics_compute(const ft_cell *cell, ft_layout_metrics *m, char *err,
                                    size_t errlen)
{
    memset(m, 0, sizeof *m);
    m->pp1_hz = m->pp_peak_hz = m->pp_ratio = NAN;
    m->stop1_lo_hz = m->stop1_hi_hz = m->stop1_width_hz = NAN;
    const double f_min = 10.0, f_max = 5000.0;
    const ft_position at[2] = {{FT_POS_SUPPORT, 0.0}, {FT_POS_MIDSPAN, 0.0}};
    ft_receptance_request rq = {.f_min = f_min, .f_max = f_max, .points = 400, .log_spacing = 1,
                                .n_load = 2, .load_at = at, .tdr_load_offset = -1.0};
    ft_status st = ft_receptance_analyse(cell, &rq, &m->rec, err, errlen);
    if (st != FT_OK)
        return st;
    const ft_receptance_result *r = &m->rec;

    /* largest point receptance: the grid and the refined peaks */
    m->peak_receptance_m_per_n = 0.0;
    for (size_t k = 0; k < r->n_freq; k++)
        for (size_t l = 0; l < 2; l++) {
            const double a = cabs(r->alpha[(k * r->n_load + l) * r->n_resp]);
            if (a > m->peak_receptance_m_per_n) {
                m->peak_receptance_m_per_n = a;
                m->peak_f_hz = r->f_hz[k];
            }
        }
    for (size_t i = 0; i < r->n_resonances; i++)
        if (strcmp(r->resonances[i].name, "pinned-pinned-dip") != 0
            && r->resonances[i].abs_m_per_n > m->peak_receptance_m_per_n) {
            m->peak_receptance_m_per_n = r->resonances[i].abs_m_per_n;
            m->peak_f_hz = r->resonances[i].f_hz;
        }

    /* decay rates in the one-third octave bands of 250, 500, 1000 and 2000 Hz */
    const double centres[4] = {250.0, 500.0, 1000.0, 2000.0};
    for (int b = 0; b < 4; b++) {
        m->decay_db_per_m[b] = NAN;
        for (size_t i = 0; i < r->n_third; i++)
            if (fabs(log10(r->third_f_hz[i] / centres[b])) < 0.02)
                m->decay_db_per_m[b] = r->third_db_per_m[i];
    }

    const double longest = ft_cell_longest_span(cell);
    if (!(longest > 0.0))
        return FT_OK;
    m->pp1_hz = ft_pinned_pinned_hz(&cell->rail, longest, 1);
    for (size_t i = 0; i < r->n_resonances; i++)
        if (strcmp(r->resonances[i].name, "pinned-pinned-peak") == 0)
            m->pp_peak_hz = r->resonances[i].f_hz;
    if (isfinite(m->pp_peak_hz)) {
        const double xs[2] = {ft_position_x(cell, &at[0]), ft_position_x(cell, &at[1])};
        ft_receptance_plan *plan = NULL;
        double complex a[4];
        st = ft_receptance_plan_create(&plan, cell, xs, 2, xs, 2, f_max);
        if (st == FT_OK)
            st = ft_receptance_eval(plan, 2.0 * M_PI * m->pp_peak_hz, 0, a);
        if (st != FT_OK) {
            SET_ERR("comparison: %s", ft_receptance_errmsg(plan));
            ft_receptance_plan_destroy(plan);
            return st;
        }
        m->pp_ratio = cabs(a[3]) / cabs(a[0]); /* mid-span / above the support, point values */
        ft_receptance_plan_destroy(plan);
    }

    ft_bands_request br = {.f_min = f_min, .f_max = f_max, .points = 2};
    ft_bands_plan *bp = NULL;
    ft_bands_result res;
    st = ft_bands_plan_create(&bp, cell, &br);
    if (st == FT_OK)
        st = ft_bands_execute(bp, &res);
    if (st != FT_OK) {
        SET_ERR("comparison: %s", ft_bands_errmsg(bp));
        ft_bands_plan_destroy(bp);
        return st;
    }
    for (size_t i = 0; i < res.n_bands; i++)
        if (res.bands[i].kind == FT_BAND_STOP && res.bands[i].f_hi_hz > m->pp1_hz * (1.0 - 1e-9)
            && res.bands[i].f_hi_hz < f_max) {
            m->stop1_lo_hz = res.bands[i].f_lo_hz;
            m->stop1_hi_hz = res.bands[i].f_hi_hz;
            m->stop1_width_hz = m->stop1_hi_hz - m->stop1_lo_hz;
            break;
        }
    ft_bands_result_free(&res);
    ft_bands_plan_destroy(bp);
    return FT_OK;
}
