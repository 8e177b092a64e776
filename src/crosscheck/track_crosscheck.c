/* The crosscheck of two rails (crosscheck.h, docs/theory-two-rail-time-domain.md, "The
 * crosscheck"): the finite two-rail track of the time domain against the infinite two-rail
 * track of the frequency domain, per family: an in-phase pair of unit forces (the symmetric
 * family of a symmetric cell) and an out-of-phase pair (the antisymmetric family), the
 * responses on rail 0. The checks are the one-rail crosscheck's (crosscheck.c): static, (a)
 * harmonic at a seat and mid-span, (d) the pinned-pinned peak; (c), the impulse through N
 * cells, is in track_impulse.c. */
#include "crosscheck/track_xc.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/util.h"

static const char *const family_names[2] = {"symmetric", "antisymmetric"};
static const ft_track_load_kind family_loads[2] = {FT_LOAD_IN_PHASE, FT_LOAD_OUT_OF_PHASE};

ft_track_load_kind ft__txc_load(int family)
{
    return family_loads[family];
}

void ft_track_crosscheck_result_free(ft_track_crosscheck_result *r)
{
    if (!r)
        return;
    free(r->rows);
    memset(r, 0, sizeof *r);
}

ft_status ft__txc_add_row(txc_ctx *c, int family, const char *check, const char *pos, double f,
                          double fd, double td, double diff)
{
    ft_track_crosscheck_result *r = c->r;
    ft_track_crosscheck_row *rows = ft__reserve_one(r->rows, r->n_rows, &c->cap, sizeof *rows,
                                                    64);
    if (!rows)
        return ft__fail(FT_ERR_NOMEM, "crosscheck: out of memory");
    r->rows = rows;
    ft_track_crosscheck_row *x = &r->rows[r->n_rows++];
    memset(x, 0, sizeof *x);
    snprintf(x->family, sizeof x->family, "%s", family_names[family]);
    snprintf(x->row.check, sizeof x->row.check, "%s", check);
    snprintf(x->row.position, sizeof x->row.position, "%s", pos);
    x->row.f_hz = f;
    x->row.frequency_domain = fd;
    x->row.time_domain = td;
    x->row.rel_diff = diff;
    return FT_OK;
}

void ft__txc_step(txc_ctx *c)
{
    c->done++;
    if (c->progress)
        c->progress(c->done, c->total, c->user);
}

/* Rail 0's fasteners of the cell in [0, period), sorted; the count (at most max). */
static size_t rail0_fasteners(const ft_track_cell *cell, double *x, size_t max)
{
    size_t n = 0;
    for (size_t i = 0; i < cell->n_sleepers; i++) {
        const ft_track_sleeper *s = &cell->sleepers[i];
        if (s->pad[0].stiffness == 0.0)
            continue;
        for (int k = 0; k < s->n_fasteners && n < max; k++) {
            const double off = s->n_fasteners == 2 ? (k ? 0.5 : -0.5) * s->fastener_gap : 0.0;
            const double xf = s->x_seat[0] + off;
            x[n++] = xf - cell->period * floor(xf / cell->period);
        }
    }
    qsort(x, n, sizeof *x, ft__cmp_double);
    return n;
}

/* A rail-0 fastener, the mid-span after it, and the middle of rail 0's longest span with its
 * length (cell coordinates in [0, period)). */
static int rail0_positions(const ft_track_cell *cell, double *seat, double *mid, double *xm,
                           double *span)
{
    double x[64];
    const size_t n = rail0_fasteners(cell, x, 64);
    if (n == 0)
        return -1;
    *seat = x[0];
    *mid = 0.5 * (x[0] + (n > 1 ? x[1] : x[0] + cell->period));
    double best = -1.0, m = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double a = x[i], b = i + 1 < n ? x[i + 1] : x[0] + cell->period;
        if (b - a > best + 1e-12) {
            best = b - a;
            m = 0.5 * (a + b);
        }
    }
    *xm = m - cell->period * floor(m / cell->period);
    *span = best;
    return 0;
}

/* (d)'s frequency-domain references of a family: the local maximum of |alpha| (the family's
 * pair at xm, rail 0 at xm) nearest to fpp (0.6 - 1.6 fpp in D_SCAN steps, a parabola through
 * the top) and the family's stopping-band edge of the undamped track nearest to it. */
static ft_status pp_reference(txc_ctx *c, int fam, double *f_peak, double *f_edge)
{
    const double fpp = c->fpp, f0 = 0.6 * fpp, f1 = 1.6 * fpp, h = (f1 - f0) / TXC_D_SCAN;
    const ft_track_load ld = {family_loads[fam], c->xm};
    const ft_track_point pt = {0, c->xm};
    char err[256] = "";
    ft_track_receptance_plan *rp = NULL;
    ft_status st = ft_track_receptance_plan_create(&rp, c->cell, NULL, 0, &ld, 1, &pt, 1, NULL,
                                                   0, 1.01 * f1, err, sizeof err);
    double a[TXC_D_SCAN + 1];
    for (size_t k = 0; st == FT_OK && k <= TXC_D_SCAN; k++) {
        double complex al;
        st = ft_track_receptance_eval(rp, 2.0 * M_PI * (f0 + h * (double)k), 0, &al, NULL);
        a[k] = cabs(al);
        if (st != FT_OK)
            snprintf(err, sizeof err, "%s", ft_track_receptance_errmsg(rp));
    }
    ft_track_receptance_plan_destroy(rp);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (d): %s", err);
    size_t best = 0;
    for (size_t k = 1; k < TXC_D_SCAN; k++)
        if (a[k] > a[k - 1] && a[k] >= a[k + 1]
            && (best == 0 || fabs(f0 + h * (double)k - fpp) < fabs(f0 + h * (double)best - fpp)))
            best = k;
    if (best == 0)
        return ft__fail(FT_ERR_NUMERIC, "crosscheck (d): the %s receptance in the middle of the "
                        "longest span has no peak between %.1f and %.1f Hz", family_names[fam],
                        f0, f1);
    *f_peak = f0 + h * ((double)best + ft__xc_parabola_vertex(a + best - 1));
    const ft_bands_request bq = {.f_min = f0, .f_max = f1, .points = 2};
    ft_track_bands_plan *bp = NULL;
    ft_track_bands_result br;
    memset(&br, 0, sizeof br);
    st = ft_track_bands_plan_create(&bp, c->cell, &bq, err, sizeof err);
    if (st == FT_OK && (st = ft_track_bands_execute(bp, &br)) != FT_OK)
        snprintf(err, sizeof err, "%s", ft_track_bands_errmsg(bp));
    ft_track_bands_plan_destroy(bp);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (d): the band solver failed (%s)", err);
    const int set = br.split ? 1 + fam : 0;
    double e = NAN;
    for (size_t b = 0; b < br.n_bands[set]; b++) {
        const ft_band *bd = &br.bands[set][b];
        if (bd->kind != FT_BAND_STOP)
            continue;
        const double ed[2] = {bd->f_lo_hz, bd->f_hi_hz};
        for (int i = 0; i < 2; i++)
            if (ed[i] > f0 && ed[i] < f1 && (isnan(e) || fabs(ed[i] - *f_peak) < fabs(e - *f_peak)))
                e = ed[i];
    }
    ft_track_bands_result_free(&br);
    if (isnan(e))
        return ft__fail(FT_ERR_NUMERIC, "crosscheck (d): the band solver finds no %s stopping "
                        "band between %.1f and %.1f Hz", family_names[fam], f0, f1);
    *f_edge = e;
    return FT_OK;
}

/* (static) the weightless track under the family's unit pair against the undamped receptance
 * at 1e-3 rad/s (its dynamic part is ~1e-12 there), at the seat and mid-span. */
static ft_status check_static(txc_ctx *c, int fam, ft_track_receptance_plan *rp)
{
    double complex a[4];
    ft_status st = ft_track_receptance_eval(rp, 1e-3, 1, a, NULL);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (static): %s", ft_track_receptance_errmsg(rp));
    for (int i = 0; i < 2; i++) {
        const ft_track_point pt = {0, c->xs[i]};
        double w;
        st = ft_track_td_static(c->plan, family_loads[fam], c->xs[i], 1.0, &pt, 1, &w, NULL, 0,
                                NULL);
        if (st != FT_OK)
            return ft__fail(st, "crosscheck (static): %s", ft_track_td_errmsg(c->plan));
        const double fd = creal(a[3 * i]), d = fabs(w / fd - 1.0);
        if ((st = ft__txc_add_row(c, fam, "static", c->pos_name[i], 0.0, fd, w, d)) != FT_OK)
            return st;
        c->r->worst_static[fam] = fmax(c->r->worst_static[fam], d);
    }
    ft__txc_step(c);
    return FT_OK;
}

/* (a) amplitude and phase of the steady state at nf log-spaced frequencies. */
static ft_status check_harmonic(txc_ctx *c, int fam, ft_track_receptance_plan *rp)
{
    for (size_t k = 0; k < c->nf; k++) {
        const double f = c->f_min * pow(c->f_max / c->f_min, (double)k / (double)(c->nf - 1));
        double complex a[4];
        ft_status st = ft_track_receptance_eval(rp, 2.0 * M_PI * f, 0, a, NULL);
        if (st != FT_OK)
            return ft__fail(st, "crosscheck (a): %s", ft_track_receptance_errmsg(rp));
        for (int i = 0; i < 2; i++) {
            const ft_track_td_harmonic h = {.kind = family_loads[fam], .x_force = c->xs[i],
                                            .response = {0, c->xs[i]}, .f_hz = f};
            ft_time_domain_harmonic_result hr;
            st = ft_track_td_harmonic_run(c->plan, &h, &hr);
            if (st != FT_OK)
                return ft__fail(st, "crosscheck (a): %s", ft_track_td_errmsg(c->plan));
            if (!hr.converged)
                return ft__fail(FT_ERR_NUMERIC, "crosscheck (a): no steady state at %g Hz", f);
            const double complex ref = a[3 * i];
            const double d = fabs(hr.amplitude_m / cabs(ref) - 1.0);
            const double dph = fabs(carg(hr.receptance / ref));
            if ((st = ft__txc_add_row(c, fam, "a", c->pos_name[i], f, cabs(ref), hr.amplitude_m,
                                      d)) != FT_OK
                || (st = ft__txc_add_row(c, fam, "a-phase", c->pos_name[i], f, carg(ref),
                                         carg(hr.receptance), dph)) != FT_OK)
                return st;
            c->r->worst_a[fam] = fmax(c->r->worst_a[fam], d);
            c->r->worst_phase_a[fam] = fmax(c->r->worst_phase_a[fam], dph);
        }
        ft__txc_step(c);
    }
    return FT_OK;
}

/* (d) five harmonic runs 1.5 % apart around the family's peak f_ref, a parabola through the
 * top, against f_ref and the band edge f_edge. */
static ft_status check_peak(txc_ctx *c, int fam, double f_ref, double f_edge)
{
    double fr[5], amp[5];
    int best = 0;
    for (int k = 0; k < 5; k++) {
        fr[k] = f_ref * (1.0 + 0.015 * (k - 2));
        const ft_track_td_harmonic h = {.kind = family_loads[fam], .x_force = c->x0 + c->xm,
                                        .response = {0, c->x0 + c->xm}, .f_hz = fr[k]};
        ft_time_domain_harmonic_result hr;
        const ft_status st = ft_track_td_harmonic_run(c->plan, &h, &hr);
        if (st != FT_OK)
            return ft__fail(st, "crosscheck (d): %s", ft_track_td_errmsg(c->plan));
        amp[k] = hr.amplitude_m;
        best = amp[k] > amp[best] ? k : best;
        ft__txc_step(c);
    }
    if (best == 0 || best == 4)
        return ft__fail(FT_ERR_NUMERIC, "crosscheck (d): the %s time-domain response has no "
                        "peak within 3 %% of the frequency domain's %.2f Hz", family_names[fam],
                        f_ref);
    const double fpeak = fr[best]
                         + ft__xc_parabola_vertex(amp + best - 1) * (fr[best + 1] - fr[best]);
    const double d_peak = fabs(fpeak / f_ref - 1.0), d_edge = fabs(fpeak / f_edge - 1.0);
    c->r->worst_d[fam] = fmax(d_peak, d_edge);
    ft_status st = ft__txc_add_row(c, fam, "d", "peak", c->fpp, f_ref, fpeak, d_peak);
    return st == FT_OK ? ft__txc_add_row(c, fam, "d", "band-edge", c->fpp, f_edge, fpeak, d_edge)
                       : st;
}

/* Static, (a) and (d) of one family. */
static ft_status check_family(txc_ctx *c, int fam, double f_ref, double f_edge)
{
    const ft_track_load loads[2] = {{family_loads[fam], c->xs[0]},
                                    {family_loads[fam], c->xs[1]}};
    const ft_track_point pts[2] = {{0, c->xs[0]}, {0, c->xs[1]}};
    char err[256] = "";
    ft_track_receptance_plan *rp = NULL;
    ft_status st = ft_track_receptance_plan_create(&rp, c->cell, NULL, 0, loads, 2, pts, 2,
                                                   NULL, 0, c->f_plan, err, sizeof err);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck: %s", err);
    /* alpha[i * 2 + j]: the pair at xs[i], rail 0 at xs[j]; the point receptances a[3 i] */
    st = check_static(c, fam, rp);
    if (st == FT_OK)
        st = check_harmonic(c, fam, rp);
    ft_track_receptance_plan_destroy(rp);
    if (st == FT_OK)
        st = check_peak(c, fam, f_ref, f_edge);
    if (st == FT_OK)
        st = ft__txc_check_impulse(c, fam);
    if (st == FT_OK)
        ft__txc_step(c);
    return st;
}

void ft__txc_td_request(const txc_ctx *c, ft_track_td_request *rq)
{
    const ft_crosscheck_request *req = c->req;
    memset(rq, 0, sizeof *rq);
    rq->speeds = (ft_time_domain_speeds){.min = 0.0, .max = 0.0, .step = 1.0,
                                         .unit = FT_TD_SPEED_M_S};
    rq->wheelset.side = req->vehicle;
    if (!(rq->wheelset.side.wheel_mass > 0.0)) {
        rq->wheelset.side.wheel_mass = 586.0;
        rq->wheelset.side.hertz_constant = 9.3e10;
    }
    rq->track_length = req->track_length > 0.0 ? req->track_length : XC_TRACK_LENGTH_DEFAULT;
    rq->f_max_hz = c->f_plan;
    /* 20 elements per bending wavelength: the element's dispersion near 0.3 % (crosscheck.c) */
    rq->elements_per_wavelength = 20;
}

static ft_status plan_create(txc_ctx *c)
{
    ft_track_td_request rq;
    ft__txc_td_request(c, &rq);
    ft_status st = ft_track_td_plan_create(&c->plan, c->cell, &rq);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck: %s", ft_errmsg());
    ft_track_td_plan_info_get(c->plan, &c->info);
    c->r->split = c->info.split;
    c->x0 = c->cell->period * floor(0.5 * c->info.track_length / c->cell->period);
    return FT_OK;
}

ft_status ft_track_crosscheck_run(const ft_track_cell *cell, const ft_crosscheck_request *req,
                                  ft_track_crosscheck_result *r,
                                  ft_crosscheck_progress_fn progress, void *user)
{
    memset(r, 0, sizeof *r);
    ft__error_clear();
    txc_ctx c = {.cell = cell, .req = req, .r = r, .progress = progress, .user = user,
                 .pos_name = {ft_position_kind_name(FT_POS_SUPPORT),
                              ft_position_kind_name(FT_POS_MIDSPAN)}};
    c.f_min = req->f_min > 0.0 ? req->f_min : XC_F_MIN_DEFAULT;
    c.f_max = req->f_max > 0.0 ? req->f_max : XC_F_MAX_DEFAULT;
    c.nf = req->points > 0 ? req->points : XC_POINTS_DEFAULT;
    if (!(c.f_max > c.f_min) || c.nf < 2)
        return ft__fail(FT_ERR_INVALID, "crosscheck: need f_min < f_max and at least 2 points");
    double seat, mid, span;
    if (rail0_positions(cell, &seat, &mid, &c.xm, &span))
        return ft__fail(FT_ERR_INVALID, "crosscheck: rail 0 has no fastenings");
    c.fpp = ft_pinned_pinned_hz(&cell->rail, span, 1);
    double f_ref[2], f_edge[2];
    ft_status st = FT_OK;
    for (int fam = 0; st == FT_OK && fam < 2; fam++)
        st = pp_reference(&c, fam, &f_ref[fam], &f_edge[fam]);
    if (st != FT_OK)
        return st;
    c.f_plan = fmax(c.f_max, 1.1 * fmax(c.fpp, fmax(f_ref[0], f_ref[1])));
    /* steps per family: static, the nf frequencies of (a), the 5 runs of (d), (c); then (b)
     * per family and speed on a symmetric cell (the periodic two-rail moving load splits) */
    const double *kmh;
    const int moving = ft_track_cell_symmetric(cell);
    c.total = 2 * (1 + c.nf + 5 + 1) + (moving ? 2 * ft__xc_speeds(c.req, &kmh) : 0);
    st = plan_create(&c);
    c.xs[0] = c.x0 + seat;
    c.xs[1] = c.x0 + mid;
    for (int fam = 0; st == FT_OK && fam < 2; fam++)
        st = check_family(&c, fam, f_ref[fam], f_edge[fam]);
    ft_track_td_plan_destroy(c.plan);
    c.plan = NULL;
    if (st == FT_OK && moving)
        st = ft__txc_check_moving(&c);
    if (st != FT_OK)
        ft_track_crosscheck_result_free(r);
    return st;
}
