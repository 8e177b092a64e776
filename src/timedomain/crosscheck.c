/* The crosscheck analysis: the time-domain model against the exact frequency domain (see
 * time_domain.h and docs/theory-time-domain.md). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/receptance.h"
#include "floqtrack/time_domain.h"

#define SET_ERR(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); } while (0)

void ft_crosscheck_result_free(ft_crosscheck_result *r)
{
    if (!r)
        return;
    free(r->rows);
    memset(r, 0, sizeof *r);
}

static int add_row(ft_crosscheck_result *r, size_t cap, const char *check, const char *pos,
                   double f, double fd, double td, double diff)
{
    if (r->n_rows == cap)
        return -1;
    ft_crosscheck_row *x = &r->rows[r->n_rows++];
    snprintf(x->check, sizeof x->check, "%s", check);
    snprintf(x->position, sizeof x->position, "%s", pos);
    x->f_hz = f;
    x->frequency_domain = fd;
    x->time_domain = td;
    x->rel_diff = diff;
    return 0;
}

ft_status ft_crosscheck_run(const ft_cell *cell, const ft_crosscheck_request *req,
                            ft_crosscheck_result *r, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    const double f_min = req->f_min > 0.0 ? req->f_min : 20.0;
    const double f_max = req->f_max > 0.0 ? req->f_max : 2000.0;
    const size_t nf = req->points > 0 ? req->points : 12;
    if (!(f_max > f_min) || nf < 2) {
        SET_ERR("crosscheck: need f_min < f_max and at least 2 points");
        return FT_ERR_INVALID;
    }
    if (cell->continuous || cell->n_bodies == 0) {
        SET_ERR("crosscheck: needs discrete supports (no pinned-pinned mode on a foundation)");
        return FT_ERR_INVALID;
    }
    double spans[16];
    const size_t ns = ft_cell_span_lengths(cell, spans, 16);
    const double fpp = ft_pinned_pinned_hz(&cell->rail, spans[ns - 1], 1);
    ft_time_domain_request rq;
    memset(&rq, 0, sizeof rq);
    rq.vehicle = req->vehicle;
    if (!(rq.vehicle.wheel_mass > 0.0)) {
        rq.vehicle.wheel_mass = 586.0;
        rq.vehicle.hertz_constant = 9.3e10;
    }
    rq.track_length = req->track_length > 0.0 ? req->track_length : 120.0;
    /* the mesh must carry the pinned-pinned check and the top of the sweep; 20 elements per
     * bending wavelength keep the element's dispersion error near 0.3 % (theory note) */
    rq.f_max_hz = fmax(f_max, 1.1 * fpp);
    rq.elements_per_wavelength = 20;
    ft_time_domain_plan *plan = NULL;
    ft_receptance_plan *rp = NULL;
    ft_status st = ft_time_domain_plan_create(&plan, cell, &rq);
    if (st != FT_OK) {
        SET_ERR("crosscheck: %s", ft_time_domain_errmsg(plan));
        ft_time_domain_plan_destroy(plan);
        return st;
    }
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(plan, &info);
    /* a cell in the middle of the finite track, measured like the infinite one */
    const ft_position at[2] = {{FT_POS_SUPPORT, 0.0}, {FT_POS_MIDSPAN, 0.0}};
    const char *names[2] = {"support", "midspan"};
    const double xs[2] = {ft_position_x(cell, &at[0]), ft_position_x(cell, &at[1])};
    const double xc = cell->period * floor(0.5 * info.track_length / cell->period);
    const size_t cap = 4 * nf + 8;
    r->rows = calloc(cap, sizeof *r->rows);
    if (!r->rows) {
        st = FT_ERR_NOMEM;
        goto out;
    }
    st = ft_receptance_plan_create(&rp, cell, xs, 2, xs, 2, rq.f_max_hz);
    if (st != FT_OK) {
        SET_ERR("crosscheck: %s", ft_receptance_errmsg(rp));
        goto out;
    }
    /* (b) static: the weightless track under a unit force against the undamped receptance at
     * 0.01 Hz (its dynamic part is ~1e-9 there) */
    for (int i = 0; i < 2; i++) {
        double complex a[4];
        double w;
        st = ft_receptance_eval(rp, 2.0 * M_PI * 0.01, 1, a);
        if (st == FT_OK)
            st = ft_time_domain_static_deflection(plan, xc + xs[i], 1.0, xc + xs[i], &w);
        if (st != FT_OK) {
            SET_ERR("crosscheck (b): %s", ft_time_domain_errmsg(plan));
            goto out;
        }
        const double fd = creal(a[3 * i]), d = fabs(w / fd - 1.0);
        add_row(r, cap, "b", names[i], 0.0, fd, w, d);
        r->worst_b = fmax(r->worst_b, d);
    }
    /* (a) harmonic amplitude and phase */
    for (size_t k = 0; k < nf; k++) {
        const double f = f_min * pow(f_max / f_min, (double)k / (double)(nf - 1));
        double complex a[4];
        st = ft_receptance_eval(rp, 2.0 * M_PI * f, 0, a);
        if (st != FT_OK) {
            SET_ERR("crosscheck (a): %s", ft_receptance_errmsg(rp));
            goto out;
        }
        for (int i = 0; i < 2; i++) {
            const ft_time_domain_harmonic h = {.x_force = xc + xs[i], .x_response = xc + xs[i],
                                               .f_hz = f};
            ft_time_domain_harmonic_result hr;
            st = ft_time_domain_harmonic_run(plan, &h, &hr);
            if (st == FT_OK && !hr.converged) {
                SET_ERR("crosscheck (a): no steady state at %g Hz", f);
                st = FT_ERR_NUMERIC;
            }
            if (st != FT_OK) {
                if (!(err && err[0]))
                    SET_ERR("crosscheck (a): %s", ft_time_domain_errmsg(plan));
                goto out;
            }
            const double complex ref = a[3 * i];
            const double d = fabs(hr.amplitude_m / cabs(ref) - 1.0);
            const double dph = fabs(carg(hr.receptance / ref));
            add_row(r, cap, "a", names[i], f, cabs(ref), hr.amplitude_m, d);
            add_row(r, cap, "a-phase", names[i], f, carg(ref), carg(hr.receptance), dph);
            r->worst_a = fmax(r->worst_a, d);
            r->worst_phase_a = fmax(r->worst_phase_a, dph);
        }
    }
    /* (d) pinned-pinned peak at mid-span: five runs 1.5 % apart, a parabola through the top */
    {
        double fr[5], amp[5];
        int best = 0;
        for (int k = 0; k < 5; k++) {
            fr[k] = fpp * (1.0 + 0.015 * (k - 2));
            const ft_time_domain_harmonic h = {.x_force = xc + xs[1], .x_response = xc + xs[1],
                                               .f_hz = fr[k]};
            ft_time_domain_harmonic_result hr;
            st = ft_time_domain_harmonic_run(plan, &h, &hr);
            if (st != FT_OK) {
                SET_ERR("crosscheck (d): %s", ft_time_domain_errmsg(plan));
                goto out;
            }
            amp[k] = hr.amplitude_m;
            if (amp[k] > amp[best])
                best = k;
        }
        const int c = best < 1 ? 1 : best > 3 ? 3 : best;
        const double den = amp[c - 1] - 2.0 * amp[c] + amp[c + 1];
        const double shift = den != 0.0 ? 0.5 * (amp[c - 1] - amp[c + 1]) / den : 0.0;
        const double fpeak = fr[c] + shift * (fr[c + 1] - fr[c]);
        r->worst_d = fabs(fpeak / fpp - 1.0);
        add_row(r, cap, "d", "midspan", fpp, fpp, fpeak, r->worst_d);
    }
out:
    ft_receptance_plan_destroy(rp);
    ft_time_domain_plan_destroy(plan);
    if (st != FT_OK)
        ft_crosscheck_result_free(r);
    return st;
}
