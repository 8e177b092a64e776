/* Crosscheck (b): a constant unit force moving at each speed over the finite track against the
 * periodic-track moving-load solution (docs/theory-time-domain.md, "The crosscheck analysis"). */
#include "crosscheck/crosscheck_internal.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/moving_periodic.h"
#include "model/loss_law.h"

/* (b) a constant unit force moving at V: the deflection under it at every step of the result
 * window against the periodic-track solution w(s) = Re sum_n W_n e^{i 2 pi n s / P}, s the
 * load's cell coordinate. */
/* The longest relaxation time of the cell's Maxwell laws (0 without): the time domain starts at
 * rest with its branches relaxed, and the start's trace decays with it. */
static double longest_relaxation(const ft_cell *cell)
{
    double t = 0.0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        t = fmax(t, ft__maxwell_longest_tau(&cell->bodies[i].support));
    return t;
}

double ft__xc_b_run_in(const ft_cell *cell, double V)
{
    /* 4 relaxation times of the slowest Maxwell branch: with a band from 1 Hz (0.5 s) the
     * 0.2 s run-in left 4.7 % at 50 km/h, with one from 10 Hz 0.27 % */
    return fmax(ft__xc_run_in(cell->period, V), 4.0 * longest_relaxation(cell) * V);
}

ft_status ft__xc_check_moving(xc_ctx *c)
{
    const double *kmh = NULL;
    const size_t n = ft__xc_speeds(c->req, &kmh);
    double V[8];
    for (size_t i = 0; i < n; i++)
        V[i] = kmh[i] / 3.6;
    const ft_moving_periodic_request mq = {.speeds_m_s = V, .n_speeds = n, .force_n = 1.0,
                                           .n_harmonics = B_HARMONICS,
                                           .loss_model = FT_MOVING_LOSS_CAUSAL, .rel_tol = 1e-9};
    ft_moving_periodic_plan *mp = NULL;
    ft_moving_periodic_result mr;
    memset(&mr, 0, sizeof mr);
    ft_status st = ft_moving_periodic_check_request(&c->visc, &mq, c->err, c->errlen);
    if (st == FT_OK)
        st = ft_moving_periodic_plan_create(&mp, &c->visc, &mq);
    if (st == FT_OK)
        st = ft_moving_periodic_execute(mp, &mr);
    if (st != FT_OK) {
        if (!(c->err && c->err[0]))
            SET_ERR_C(c, "crosscheck (b): %s", ft_moving_periodic_errmsg(mp));
        ft_moving_periodic_plan_destroy(mp);
        return st;
    }
    const double P = c->cell->period, dt = c->vinfo.dt_s;
    const double w0 = c->vinfo.window_start, w1 = c->vinfo.window_end;
    const size_t nh = 2 * mr.n_harmonics + 1;
    for (size_t i = 0; i < n && st == FT_OK; i++) {
        if (!mr.points[i].converged) {
            SET_ERR_C(c, "crosscheck (b): the periodic-track solution did not converge at %g km/h",
                      kmh[i]);
            st = FT_ERR_NUMERIC;
            break;
        }
        const double run_in = ft__xc_b_run_in(c->cell, V[i]);
        const double x0 = w0 - run_in;
        if (x0 < c->vinfo.absorbing_length) {
            SET_ERR_C(c, "crosscheck (b): at %g km/h the run-in of %g m does not fit on the track "
                      "before the result window; lengthen track_length", kmh[i], run_in);
            st = FT_ERR_INVALID;
            break;
        }
        const size_t ns = (size_t)ceil((w1 - x0) / (V[i] * dt));
        double *w = malloc((ns + 1) * sizeof *w);
        if (!w) {
            st = FT_ERR_NOMEM;
            break;
        }
        const ft_time_domain_force_request fq = {.x_force = x0, .speed_m_s = V[i], .force_n = 1.0,
                                                 .n_steps = ns, .omega_ref = c->w_visc};
        st = ft_time_domain_force_run(c->vplan, &fq, w, NULL);
        if (st != FT_OK) {
            SET_ERR_C(c, "crosscheck (b): %s", ft_time_domain_errmsg(c->vplan));
            free(w);
            break;
        }
        const double complex *H = mr.harmonics + i * nh;
        double worst = 0.0, sfd = 0.0, std = 0.0;
        size_t cnt = 0;
        for (size_t k = 0; k <= ns; k++) {
            const double x = x0 + V[i] * dt * (double)k;
            if (x < w0)
                continue;
            const double s = x - P * floor(x / P);
            double complex a = 0.0;
            for (size_t h = 0; h < nh; h++)
                a += H[h] * cexp(2.0 * M_PI * I * ((double)h - (double)mr.n_harmonics) * s / P);
            const double fd = creal(a);
            worst = fmax(worst, fabs(w[k] / fd - 1.0));
            sfd += fd;
            std += w[k];
            cnt++;
        }
        free(w);
        if (ft__xc_add_row(c->r, &c->cap, "b", "load", 0.0, sfd / (double)cnt, std / (double)cnt, worst)) {
            st = FT_ERR_NOMEM;
            break;
        }
        c->r->rows[c->r->n_rows - 1].speed_kmh = kmh[i];
        c->r->worst_b = fmax(c->r->worst_b, worst);
    }
    ft_moving_periodic_result_free(&mr);
    ft_moving_periodic_plan_destroy(mp);
    return st;
}

