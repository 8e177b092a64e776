/* Crosscheck (c): the transmission of an impulse through N cells of the finite track against the
 * Bloch waves and the exact transfer receptances of the infinite track, and the largest loss
 * near every stopping band (docs/theory-time-domain.md, "The crosscheck analysis"). */
#include "crosscheck/crosscheck_internal.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/bands.h"
#include "floqtrack/floquet.h"
#include "floqtrack/receptance.h"
#include "util/util.h"

double ft__xc_pulse_force(double t, void *user)
{
    const ft__xc_pulse *q = user;
    const double u = (t - q->t0) / q->sigma;
    return exp(-u * u);
}

/* The frequencies of (c) into f (room for C_POINTS + C_BAND_POINTS per stopping band): a
 * uniform grid and a finer one over every stopping band of br (clipped to the range, repeats
 * dropped); returns the count. */
static size_t impulse_grid(const xc_ctx *c, const ft_bands_result *br, double *f)
{
    size_t m = 0;
    for (size_t k = 0; k < C_POINTS; k++)
        f[m++] = c->f_min + (c->f_max - c->f_min) * (double)k / (C_POINTS - 1);
    for (size_t b = 0; b < br->n_bands; b++) {
        if (br->bands[b].kind != FT_BAND_STOP)
            continue;
        const double lo = br->bands[b].f_lo_hz, hi = br->bands[b].f_hi_hz, hw = 0.5 * (hi - lo);
        for (size_t k = 0; k < C_BAND_POINTS; k++) {
            const double x = lo - hw + 4.0 * hw * (double)k / (C_BAND_POINTS - 1);
            f[m++] = fmin(fmax(x, c->f_min), c->f_max);
        }
    }
    qsort(f, m, sizeof *f, ft__cmp_double);
    size_t mu = 0; /* drop repeats (the band grids are clipped to the range) */
    for (size_t j = 0; j < m; j++)
        if (mu == 0 || f[j] > f[mu - 1])
            f[mu++] = f[j];
    return mu;
}

double ft__xc_record_ratio(const double *w, size_t ns, double dt, double f)
{
    const double om = 2.0 * M_PI * f;
    const double complex rot = cexp(-I * om * dt);
    double complex e = 1.0, W0 = 0.0, W1 = 0.0;
    for (size_t k = 0; k <= ns; k++) {
        W0 += w[2 * k] * e;
        W1 += w[2 * k + 1] * e;
        e *= rot;
        if ((k & 1023) == 1023)
            e = cexp(-I * om * dt * (double)(k + 1)); /* no drift of the rotation */
    }
    return cabs(W1) / cabs(W0);
}

/* The frequency domain at f on cf (the cell with the time domain's rail damping
 * eta omega / omega_ref): the least attenuated Bloch wave's exp(-N Re mu) into *tfd and the
 * rows "c" against it and "c-rec" against the exact transfer receptances (both waves) of the
 * load at xf and the two response points. */
static ft_status transmission_rows(xc_ctx *c, ft_cell *cf, double f, double ttd, double xf,
                                   size_t N, double *tfd)
{
    const ft_cell *cell = &c->visc;
    const double P = cell->period, om = 2.0 * M_PI * f;
    cf->rail.loss_factor = cell->rail.loss_factor * om / c->w_visc;
    ft_floquet *fl = NULL;
    const ft_floquet_options fo = {.f_max_hz = 1.01 * c->f_max};
    ft_bloch_wave bw[2];
    size_t nw = 0;
    ft_status st = ft_floquet_create(&fl, cf, &fo);
    if (st == FT_OK) {
        nw = ft_floquet_wave_count(fl);
        st = ft_floquet_solve(fl, om, 0, bw);
    }
    if (st != FT_OK)
        SET_ERR_C(c, "crosscheck (c): the Bloch solver failed at %g Hz (%s)", f,
                  ft_floquet_errmsg(fl));
    ft_floquet_destroy(fl);
    if (st != FT_OK)
        return st;
    *tfd = exp((double)N * creal(bw[0].mu));
    /* one wave carries the response past the near field only where the second decays much
     * faster; where both decay alike (the complex band below the first cut-on) the
     * transmission at a point is their interference, not exp(-N Re mu) */
    const int single = nw < 2 || C_NEAR_CELLS * creal(bw[0].mu - bw[1].mu) > C_SINGLE_NP;
    const double d = fabs(ttd / *tfd - 1.0);
    if (ft__xc_add_row(c->r, &c->cap, "c", single ? "transmission" : "two-waves", f, *tfd, ttd,
                       d))
        return FT_ERR_NOMEM;
    if (single && *tfd >= 0.1)
        c->r->worst_c = fmax(c->r->worst_c, d);
    if (single && *tfd >= 1e-3)
        c->r->worst_c_db = fmax(c->r->worst_c_db, fabs(20.0 * log10(ttd / *tfd)));
    /* both waves: the same ratio from the exact transfer receptances of the infinite track
     * (the load and the two response points of the time domain, in cell coordinates) */
    const double xl = xf - c->xc, xs[2] = {xl + C_NEAR_CELLS * P,
                                           xl + (double)(C_NEAR_CELLS + N) * P};
    ft_receptance_plan *rp = NULL;
    double complex al[2];
    st = ft_receptance_plan_create(&rp, cf, &xl, 1, xs, 2, 1.01 * c->f_max);
    if (st == FT_OK)
        st = ft_receptance_eval(rp, om, 0, al);
    if (st != FT_OK)
        SET_ERR_C(c, "crosscheck (c): the receptance failed at %g Hz (%s)", f,
                  ft_receptance_errmsg(rp));
    ft_receptance_plan_destroy(rp);
    if (st != FT_OK)
        return st;
    const double tr = cabs(al[1]) / cabs(al[0]), dr = fabs(ttd / tr - 1.0);
    if (ft__xc_add_row(c->r, &c->cap, "c-rec", "transmission", f, tr, ttd, dr))
        return FT_ERR_NOMEM;
    if (tr >= 1e-3)
        c->r->worst_c_rec = fmax(c->r->worst_c_rec, dr);
    return FT_OK;
}

/* Every stopping band: where in [lo - w/2, hi + w/2] the time domain and the (damped)
 * frequency domain lose most; a band whose damped loss has no peak inside that window (a
 * narrow band next to a wider one, or smeared by the damping) is listed as "smeared". */
static ft_status band_rows(xc_ctx *c, const ft_bands_result *br, const double *f,
                           const double *tfd, const double *ttd, size_t m)
{
    for (size_t b = 0; b < br->n_bands; b++) {
        if (br->bands[b].kind != FT_BAND_STOP)
            continue;
        const double lo = br->bands[b].f_lo_hz, hi = br->bands[b].f_hi_hz, hw = 0.5 * (hi - lo);
        size_t j0 = m, j1 = 0, btd = m, bfd = m;
        for (size_t j = 0; j < m; j++)
            if (f[j] >= lo - hw && f[j] <= hi + hw) {
                j0 = j < j0 ? j : j0;
                j1 = j;
                if (btd == m || ttd[j] < ttd[btd])
                    btd = j;
                if (bfd == m || tfd[j] < tfd[bfd])
                    bfd = j;
            }
        if (btd == m)
            continue;
        /* a peak at the band's lower end of the analysed range (the band below the first
         * cut-on starts at f_min) counts as inside */
        const int fd_peak = (bfd > j0 || f[j0] <= c->f_min) && bfd < j1;
        const double fp = f[btd];
        const int inside = fp >= lo && fp <= hi;
        const char *label = !fd_peak ? "smeared" : inside ? "inside" : "outside";
        const double out = fp < lo ? (lo - fp) / (hi - lo) : fp > hi ? (fp - hi) / (hi - lo) : 0.0;
        if (ft__xc_add_row(c->r, &c->cap, "c-band", label, fp, lo, hi, out))
            return FT_ERR_NOMEM;
        if (fd_peak) {
            c->r->c_bands++;
            c->r->c_bands_inside += inside;
        }
    }
    return FT_OK;
}

/* The stopping bands of the undamped cell (band solver) over the range of (c). */
static ft_status stopping_bands(xc_ctx *c, ft_bands_result *br)
{
    const ft_bands_request bq = {.f_min = c->f_min, .f_max = c->f_max, .points = 2};
    ft_bands_plan *bp = NULL;
    memset(br, 0, sizeof *br);
    ft_status st = ft_bands_plan_create(&bp, &c->visc, &bq);
    if (st == FT_OK)
        st = ft_bands_execute(bp, br);
    ft_bands_plan_destroy(bp);
    if (st != FT_OK)
        SET_ERR_C(c, "crosscheck (c): the band solver failed (%s)", ft_status_string(st));
    return st;
}

/* (c) the transmission of an impulse through N cells against exp(-N Re mu). */
ft_status ft__xc_check_impulse(xc_ctx *c)
{
    const ft_cell *cell = &c->visc;
    const size_t N = c->req->n_cells > 0 ? c->req->n_cells : XC_N_CELLS_DEFAULT;
    const double P = cell->period, dt = c->vinfo.dt_s / C_DT_DIVIDE;
    const double xf = c->xc - P * floor(0.5 * (double)(N + C_NEAR_CELLS))
                      + ft__xc_longest_span_middle(cell);
    const double xr[2] = {xf + C_NEAR_CELLS * P, xf + (double)(C_NEAR_CELLS + N) * P};
    if (xf < c->vinfo.absorbing_length
        || xr[1] > c->vinfo.track_length - c->vinfo.absorbing_length) {
        SET_ERR_C(c, "crosscheck (c): %zu + %d cells do not fit between the absorbing layers; "
                  "lengthen track_length or lower n_cells", N, C_NEAR_CELLS);
        return FT_ERR_INVALID;
    }
    ft_bands_result br;
    ft_status st = stopping_bands(c, &br);
    if (st != FT_OK)
        return st;
    size_t nf = C_POINTS;
    for (size_t b = 0; b < br.n_bands; b++)
        nf += br.bands[b].kind == FT_BAND_STOP ? C_BAND_POINTS : 0;
    double *f = malloc(3 * nf * sizeof *f); /* f, then tfd and ttd */
    double *w = NULL;
    const size_t ns = (size_t)ceil(C_RECORD_S / dt);
    if (f)
        w = malloc(2 * (ns + 1) * sizeof *w);
    if (!f || !w) {
        free(f);
        ft_bands_result_free(&br);
        return FT_ERR_NOMEM;
    }
    double *tfd = f + nf, *ttd = tfd + nf;
    const size_t m = impulse_grid(c, &br, f);
    /* the time domain: a pulse at mid-span, the deflections N cells apart */
    ft__xc_pulse q = {.sigma = 0.25 / c->f_max};
    q.t0 = 6.0 * q.sigma;
    const ft_time_domain_force_request fq = {.x_force = xf, .force = ft__xc_pulse_force, .user = &q,
                                             .x_response = xr, .n_response = 2, .n_steps = ns,
                                             .dt_s = dt,
                                             .omega_ref = c->w_visc};
    st = ft_time_domain_force_run(c->vplan, &fq, NULL, w);
    if (st != FT_OK)
        SET_ERR_C(c, "crosscheck (c): %s", ft_time_domain_errmsg(c->vplan));
    ft_cell cf;
    memset(&cf, 0, sizeof cf);
    if (st == FT_OK)
        st = ft_cell_copy(&cf, cell);
    for (size_t j = 0; j < m && st == FT_OK; j++) {
        ttd[j] = ft__xc_record_ratio(w, ns, dt, f[j]);
        st = transmission_rows(c, &cf, f[j], ttd[j], xf, N, &tfd[j]);
    }
    ft_cell_free(&cf);
    if (st == FT_OK)
        st = band_rows(c, &br, f, tfd, ttd, m);
    free(w);
    free(f);
    ft_bands_result_free(&br);
    return st;
}
