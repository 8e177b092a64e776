/* Crosscheck (c) of two rails: the transmission of an impulse pair (in phase or out of phase)
 * through N cells of the finite two-rail track against the family's least attenuated Bloch
 * wave and the exact transfer receptances of the infinite track (crosscheck.h). The loss
 * factors: the time domain's force run makes each a viscous damper eta k / omega_ref (rail
 * and beam sleepers: stiffness-proportional), the complex stiffness k (1 + i eta omega /
 * omega_ref) at omega; the frequency domain gets exactly that with every loss factor scaled
 * by omega / omega_ref. */
#include "crosscheck/track_xc.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void scale_spring(ft_spring *d, const ft_spring *s, double k)
{
    d->loss_factor = s->loss_factor * k;
}

void ft__txc_map_springs(ft_track_cell *dst, const ft_track_cell *src,
                         void (*fn)(ft_spring *d, const ft_spring *s, double k), double k)
{
    for (size_t i = 0; i < src->n_sleepers; i++) {
        const ft_track_sleeper *s = &src->sleepers[i];
        ft_track_sleeper *d = &dst->sleepers[i];
        for (int r = 0; r < 2; r++)
            fn(&d->pad[r], &s->pad[r], k);
        for (int z = 0; z < FT_BED_MAX_ZONES; z++)
            fn(&d->body.bed[z].modulus, &s->body.bed[z].modulus, k);
        fn(&d->body.ballast_pitch, &s->body.ballast_pitch, k);
        fn(&d->body.usp, &s->body.usp, k);
        fn(&d->body.crack.rotational, &s->body.crack.rotational, k);
        fn(&d->body.crack.shear, &s->body.crack.shear, k);
    }
}

/* dst (a copy of src) with every loss factor of src times k. */
static void scale_losses(ft_track_cell *dst, const ft_track_cell *src, double k)
{
    dst->rail.loss_factor = src->rail.loss_factor * k;
    for (size_t i = 0; i < src->n_sleepers; i++)
        dst->sleepers[i].body.loss_factor = src->sleepers[i].body.loss_factor * k;
    ft__txc_map_springs(dst, src, scale_spring, k);
}

/* The frequency domain at f on cf (the cell's loss factors at f): the family's least
 * attenuated Bloch wave (split cells) and the transfer receptance ratio; the rows. */
static ft_status transmission_rows(txc_ctx *c, int fam, ft_track_cell *cf, double f,
                                   double ttd, double xf, const double *xr, size_t N,
                                   double wref)
{
    const double om = 2.0 * M_PI * f;
    scale_losses(cf, c->cell, om / wref);
    char err[256] = "";
    ft_status st = FT_OK;
    if (c->r->split) {
        ft_track_floquet *fq = NULL;
        const ft_track_floquet_options fo = {.f_max_hz = 1.01 * c->f_max};
        ft_track_wave bw[FT_TRACK_WAVES];
        st = ft_track_floquet_create(&fq, cf, &fo, err, sizeof err);
        if (st == FT_OK && (st = ft_track_floquet_solve(fq, om, 0, bw)) != FT_OK)
            snprintf(err, sizeof err, "%s", ft_track_floquet_errmsg(fq));
        ft_track_floquet_destroy(fq);
        if (st != FT_OK)
            return ft__fail(st, "crosscheck (c): the Bloch solver failed at %g Hz (%s)", f, err);
        /* the family's two waves, least attenuated first (track.h); one carries the response
         * past the near field only where the other decays much faster (crosscheck.c) */
        const ft_track_wave *w0 = &bw[2 * fam], *w1 = &bw[2 * fam + 1];
        const double tfd = exp((double)N * creal(w0->mu));
        const int single = C_NEAR_CELLS * creal(w0->mu - w1->mu) > C_SINGLE_NP;
        const double d = fabs(ttd / tfd - 1.0);
        st = ft__txc_add_row(c, fam, "c", single ? "transmission" : "two-waves", f, tfd, ttd, d);
        if (st != FT_OK)
            return st;
        if (single && tfd >= 0.1)
            c->r->worst_c[fam] = fmax(c->r->worst_c[fam], d);
    }
    const ft_track_load ld = {ft__txc_load(fam), xf};
    const ft_track_point pts[2] = {{0, xr[0]}, {0, xr[1]}};
    ft_track_receptance_plan *rp = NULL;
    double complex al[2];
    st = ft_track_receptance_plan_create(&rp, cf, NULL, 0, &ld, 1, pts, 2, NULL, 0,
                                         1.01 * c->f_max, err, sizeof err);
    if (st == FT_OK && (st = ft_track_receptance_eval(rp, om, 0, al, NULL)) != FT_OK)
        snprintf(err, sizeof err, "%s", ft_track_receptance_errmsg(rp));
    ft_track_receptance_plan_destroy(rp);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (c): the receptance failed at %g Hz (%s)", f, err);
    const double tr = cabs(al[1]) / cabs(al[0]), dr = fabs(ttd / tr - 1.0);
    st = ft__txc_add_row(c, fam, "c-rec", "transmission", f, tr, ttd, dr);
    if (st == FT_OK && tr >= 1e-3)
        c->r->worst_c_rec[fam] = fmax(c->r->worst_c_rec[fam], dr);
    return st;
}

ft_status ft__txc_check_impulse(txc_ctx *c, int fam)
{
    const double P = c->cell->period, dt = c->info.dt_s / C_DT_DIVIDE;
    const size_t N = c->req->n_cells > 0 ? c->req->n_cells : XC_N_CELLS_DEFAULT;
    const double xf = c->x0 - P * floor(0.5 * (double)(N + C_NEAR_CELLS)) + c->xm;
    const double xr[2] = {xf + C_NEAR_CELLS * P, xf + (double)(C_NEAR_CELLS + N) * P};
    if (xf < c->info.absorbing_length
        || xr[1] > c->info.track_length - c->info.absorbing_length)
        return ft__fail(FT_ERR_INVALID, "crosscheck (c): %zu + %d cells do not fit between the "
                        "absorbing layers; lengthen track_length or lower n_cells", N,
                        C_NEAR_CELLS);
    /* the time domain's loss factors mapped at the pinned-pinned frequency (crosscheck.c) */
    const double wref = 2.0 * M_PI * c->fpp;
    const size_t ns = (size_t)ceil(C_RECORD_S / dt);
    double *w = malloc(2 * (ns + 1) * sizeof *w);
    if (!w)
        return ft__fail(FT_ERR_NOMEM, "crosscheck: out of memory");
    ft__xc_pulse q = {.sigma = 0.25 / c->f_max};
    q.t0 = 6.0 * q.sigma;
    const ft_track_point pts[2] = {{0, xr[0]}, {0, xr[1]}};
    const ft_track_td_force_request fq = {.kind = ft__txc_load(fam), .x_force = xf,
                                          .force = ft__xc_pulse_force, .user = &q,
                                          .response = pts, .n_response = 2, .dt_s = dt,
                                          .n_steps = ns, .omega_ref = wref};
    ft_status st = ft_track_td_force_run(c->plan, &fq, NULL, w);
    if (st != FT_OK)
        st = ft__fail(st, "crosscheck (c): %s", ft_track_td_errmsg(c->plan));
    ft_track_cell cf;
    memset(&cf, 0, sizeof cf);
    if (st == FT_OK && (st = ft_track_cell_copy(&cf, c->cell)) != FT_OK)
        st = ft__fail(st, "crosscheck: out of memory");
    for (size_t j = 0; st == FT_OK && j < TXC_C_POINTS; j++) {
        const double f = c->f_min + (c->f_max - c->f_min) * (double)j / (TXC_C_POINTS - 1);
        const double ttd = ft__xc_record_ratio(w, ns, dt, f);
        st = transmission_rows(c, fam, &cf, f, ttd, xf, xr, N, wref);
    }
    ft_track_cell_free(&cf);
    free(w);
    return st;
}
