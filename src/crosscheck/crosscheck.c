/* The crosscheck analysis: the time-domain model against the exact frequency domain
 * (crosscheck.h, docs/theory-time-domain.md, "The crosscheck analysis"). */
#include "crosscheck/crosscheck_internal.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/bands.h"
#include "floqtrack/receptance.h"
#include "util/util.h"

void ft_crosscheck_result_free(ft_crosscheck_result *r)
{
    if (!r)
        return;
    free(r->rows);
    memset(r, 0, sizeof *r);
}

int ft__xc_add_row(ft_crosscheck_result *r, size_t *cap, const char *check, const char *pos,
                   double f, double fd, double td, double diff)
{
    ft_crosscheck_row *rows = ft__reserve_one(r->rows, r->n_rows, cap, sizeof *rows, 64);
    if (!rows)
        return -1;
    r->rows = rows;
    ft_crosscheck_row *x = &r->rows[r->n_rows++];
    memset(x, 0, sizeof *x);
    snprintf(x->check, sizeof x->check, "%s", check);
    snprintf(x->position, sizeof x->position, "%s", pos);
    x->f_hz = f;
    x->frequency_domain = fd;
    x->time_domain = td;
    x->rel_diff = diff;
    return 0;
}

static void viscous_spring(ft_spring *s, double w)
{
    s->damping += s->loss_factor * s->stiffness / w;
    s->loss_factor = 0.0;
}

static ft_status viscous_cell(const ft_cell *src, double w, ft_cell *dst)
{
    const ft_status st = ft_cell_copy(dst, src);
    if (st != FT_OK)
        return st;
    for (size_t i = 0; i < dst->n_bodies; i++) {
        ft_support *s = &dst->bodies[i].support;
        /* a Maxwell law is causal and carried exactly by both domains: its loss factors stay
         * as given (docs/theory-time-domain.md, "Damping of (b) and (c)") */
        if (s->loss_law == FT_LOSS_MAXWELL)
            continue;
        viscous_spring(&s->pad, w);
        viscous_spring(&s->ballast, w);
        viscous_spring(&s->ballast_pitch, w);
    }
    return FT_OK;
}

/* The viscous cell for omega_ref = w and its time-domain track (replacing earlier ones). */
static ft_status viscous_setup(xc_ctx *c, double w)
{
    ft_time_domain_plan_destroy(c->vplan);
    c->vplan = NULL;
    ft_cell_free(&c->visc);
    c->w_visc = w;
    ft_status st = viscous_cell(c->cell, w, &c->visc);
    if (st == FT_OK) {
        st = ft_time_domain_plan_create(&c->vplan, &c->visc, c->rq);
        if (st != FT_OK)
            SET_ERR_C(c, "crosscheck: %s", ft_time_domain_errmsg(c->vplan));
        else
            ft_time_domain_plan_info_get(c->vplan, &c->vinfo);
    }
    return st;
}

double ft__xc_longest_span_middle(const ft_cell *cell)
{
    double x[64];
    size_t n = 0;
    for (size_t b = 0; b < cell->n_bodies; b++)
        for (int k = 0; k < cell->bodies[b].n_fasteners && n < 64; k++)
            x[n++] = cell->bodies[b].x[k];
    qsort(x, n, sizeof *x, ft__cmp_double);
    double best = -1.0, mid = 0.5 * cell->period;
    for (size_t i = 0; i < n; i++) {
        const double a = x[i], b = i + 1 < n ? x[i + 1] : x[0] + cell->period;
        if (b - a > best + 1e-12) {
            best = b - a;
            mid = 0.5 * (a + b);
        }
    }
    return mid - cell->period * floor(mid / cell->period);
}

double ft__xc_parabola_vertex(const double y[3])
{
    const double den = y[0] - 2.0 * y[1] + y[2];
    return den != 0.0 ? 0.5 * (y[0] - y[2]) / den : 0.0;
}

/* The frequency domain's pinned-pinned peak for check (d): the local maximum of the exact
 * receptance |alpha(xm, xm)| in the middle xm of the longest span that lies nearest to that span's
 * pinned-pinned frequency fpp (scan of 0.6 - 1.6 fpp in 2000 steps, a parabola through the top),
 * and the band solver's stopping-band edge nearest to that peak. */
static ft_status pp_reference(const ft_cell *cell, double fpp, double xm, double *f_peak,
                              double *f_edge, char *err, size_t errlen)
{
    enum { NS = 2000 };
    const double f0 = 0.6 * fpp, f1 = 1.6 * fpp, h = (f1 - f0) / NS;
    ft_receptance_plan *rp = NULL;
    ft_status st = ft_receptance_plan_create(&rp, cell, &xm, 1, &xm, 1, 1.01 * f1);
    double *a = st == FT_OK ? malloc((NS + 1) * sizeof *a) : NULL;
    if (st == FT_OK && !a)
        st = FT_ERR_NOMEM;
    for (size_t k = 0; st == FT_OK && k <= NS; k++) {
        double complex al;
        st = ft_receptance_eval(rp, 2.0 * M_PI * (f0 + h * (double)k), 0, &al);
        a[k] = cabs(al);
    }
    if (st != FT_OK) {
        SET_ERR("crosscheck (d): %s", ft_receptance_errmsg(rp));
        ft_receptance_plan_destroy(rp);
        free(a);
        return st;
    }
    ft_receptance_plan_destroy(rp);
    size_t best = 0;
    for (size_t k = 1; k < NS; k++)
        if (a[k] > a[k - 1] && a[k] >= a[k + 1]
            && (best == 0 || fabs(f0 + h * (double)k - fpp) < fabs(f0 + h * (double)best - fpp)))
            best = k;
    if (best == 0) {
        free(a);
        SET_ERR("crosscheck (d): the receptance in the middle of the longest span has no peak "
                "between %.1f and %.1f Hz", f0, f1);
        return FT_ERR_NUMERIC;
    }
    *f_peak = f0 + h * ((double)best + ft__xc_parabola_vertex(a + best - 1));
    free(a);
    const ft_bands_request bq = {.f_min = f0, .f_max = f1, .points = 2};
    ft_bands_plan *bp = NULL;
    ft_bands_result br;
    memset(&br, 0, sizeof br);
    st = ft_bands_plan_create(&bp, cell, &bq);
    if (st == FT_OK)
        st = ft_bands_execute(bp, &br);
    ft_bands_plan_destroy(bp);
    if (st != FT_OK) {
        SET_ERR("crosscheck (d): the band solver failed (%s)", ft_status_string(st));
        return st;
    }
    double e = NAN;
    for (size_t b = 0; b < br.n_bands; b++) {
        if (br.bands[b].kind != FT_BAND_STOP)
            continue;
        const double ed[2] = {br.bands[b].f_lo_hz, br.bands[b].f_hi_hz};
        for (int i = 0; i < 2; i++)
            if (ed[i] > f0 && ed[i] < f1 && (isnan(e) || fabs(ed[i] - *f_peak) < fabs(e - *f_peak)))
                e = ed[i];
    }
    ft_bands_result_free(&br);
    if (isnan(e)) {
        SET_ERR("crosscheck (d): the band solver finds no stopping band between %.1f and %.1f Hz",
                f0, f1);
        return FT_ERR_NUMERIC;
    }
    *f_edge = e;
    return FT_OK;
}

/* The checks on the cell as given (static, (a), (d)). */
typedef struct xc_main {
    const ft_cell *cell;
    ft_time_domain_plan *plan;  /* the cell's finite track                                  */
    ft_receptance_plan *rp;     /* the infinite track, loads and responses at xs             */
    double xs[2];               /* a support and mid-span, cell coordinates                  */
    double xc;                  /* start of a cell near the middle of the track              */
    ft_crosscheck_result *r;
    size_t cap;
    char *err;
    size_t errlen;
    ft_crosscheck_progress_fn progress;
    void *user;
    size_t done, total;
} xc_main;

/* One step of the checks done (ft_crosscheck_run_progress). */
static void step(xc_main *m)
{
    m->done++;
    if (m->progress)
        m->progress(m->done, m->total, m->user);
}

/* the two positions of (a) and (static), named as the position kinds are */
static const char *xc_name(int i)
{
    return ft_position_kind_name(i == 0 ? FT_POS_SUPPORT : FT_POS_MIDSPAN);
}

size_t ft__xc_speeds(const ft_crosscheck_request *req, const double **kmh)
{
    static const double def[] = XC_SPEEDS_KMH_DEFAULT;
    const size_t n = req->n_speeds;
    *kmh = n > 0 ? req->speeds_kmh : def;
    return n > 0 ? (n < 8 ? n : 8) : sizeof def / sizeof def[0];
}

void ft_crosscheck_request_defaults(ft_crosscheck_request *request)
{
    static const double speeds[] = XC_SPEEDS_KMH_DEFAULT;
    memset(request, 0, sizeof *request);
    request->f_min = XC_F_MIN_DEFAULT;
    request->f_max = XC_F_MAX_DEFAULT;
    request->points = XC_POINTS_DEFAULT;
    request->track_length = XC_TRACK_LENGTH_DEFAULT;
    request->n_cells = XC_N_CELLS_DEFAULT;
    request->n_speeds = sizeof speeds / sizeof speeds[0];
    memcpy(request->speeds_kmh, speeds, sizeof speeds);
}

/* (static) the weightless track under a unit force against the undamped receptance at 0.01 Hz
 * (its dynamic part is ~1e-9 there). */
static ft_status check_static(xc_main *m)
{
    for (int i = 0; i < 2; i++) {
        double complex a[4];
        double w;
        const double x = m->xc + m->xs[i];
        ft_status st = ft_receptance_eval(m->rp, 2.0 * M_PI * 0.01, 1, a);
        if (st == FT_OK)
            st = ft_time_domain_static_deflection(m->plan, x, 1.0, x, &w);
        if (st != FT_OK) {
            SET_ERR_C(m, "crosscheck (b): %s", ft_time_domain_errmsg(m->plan));
            return st;
        }
        const double fd = creal(a[3 * i]), d = fabs(w / fd - 1.0);
        if (ft__xc_add_row(m->r, &m->cap, "static", xc_name(i), 0.0, fd, w, d))
            return FT_ERR_NOMEM;
        m->r->worst_static = fmax(m->r->worst_static, d);
    }
    step(m);
    return FT_OK;
}

/* (a) the harmonic amplitude and phase at nf log-spaced frequencies. */
static ft_status check_harmonic(xc_main *m, double f_min, double f_max, size_t nf)
{
    for (size_t k = 0; k < nf; k++) {
        const double f = f_min * pow(f_max / f_min, (double)k / (double)(nf - 1));
        double complex a[4];
        ft_status st = ft_receptance_eval(m->rp, 2.0 * M_PI * f, 0, a);
        if (st != FT_OK) {
            SET_ERR_C(m, "crosscheck (a): %s", ft_receptance_errmsg(m->rp));
            return st;
        }
        for (int i = 0; i < 2; i++) {
            const double x = m->xc + m->xs[i];
            const ft_time_domain_harmonic h = {.x_force = x, .x_response = x, .f_hz = f};
            ft_time_domain_harmonic_result hr;
            st = ft_time_domain_harmonic_run(m->plan, &h, &hr);
            if (st == FT_OK && !hr.converged) {
                SET_ERR_C(m, "crosscheck (a): no steady state at %g Hz", f);
                st = FT_ERR_NUMERIC;
            }
            if (st != FT_OK) {
                if (!(m->err && m->err[0]))
                    SET_ERR_C(m, "crosscheck (a): %s", ft_time_domain_errmsg(m->plan));
                return st;
            }
            const double complex ref = a[3 * i];
            const double d = fabs(hr.amplitude_m / cabs(ref) - 1.0);
            const double dph = fabs(carg(hr.receptance / ref));
            if (ft__xc_add_row(m->r, &m->cap, "a", xc_name(i), f, cabs(ref), hr.amplitude_m, d)
                || ft__xc_add_row(m->r, &m->cap, "a-phase", xc_name(i), f, carg(ref),
                                  carg(hr.receptance), dph))
                return FT_ERR_NOMEM;
            m->r->worst_a = fmax(m->r->worst_a, d);
            m->r->worst_phase_a = fmax(m->r->worst_phase_a, dph);
        }
        step(m);
    }
    return FT_OK;
}

/* (d) the pinned-pinned peak in the middle xm of the longest span: five time-domain runs 1.5 %
 * apart around the frequency domain's peak f_ref and a parabola through the top, against f_ref
 * and the band edge f_edge (fpp: the span's pinned-pinned frequency, for the rows). */
static ft_status check_peak(xc_main *m, double xm, double fpp, double f_ref, double f_edge)
{
    double fr[5], amp[5];
    int best = 0;
    for (int k = 0; k < 5; k++) {
        fr[k] = f_ref * (1.0 + 0.015 * (k - 2));
        const ft_time_domain_harmonic h = {.x_force = m->xc + xm, .x_response = m->xc + xm,
                                           .f_hz = fr[k]};
        ft_time_domain_harmonic_result hr;
        const ft_status st = ft_time_domain_harmonic_run(m->plan, &h, &hr);
        if (st != FT_OK) {
            SET_ERR_C(m, "crosscheck (d): %s", ft_time_domain_errmsg(m->plan));
            return st;
        }
        amp[k] = hr.amplitude_m;
        if (amp[k] > amp[best])
            best = k;
        step(m);
    }
    if (best == 0 || best == 4) {
        SET_ERR_C(m, "crosscheck (d): the time-domain response has no peak within 3 %% of the "
                  "frequency domain's %.2f Hz", f_ref);
        return FT_ERR_NUMERIC;
    }
    const int c = best;
    const double fpeak = fr[c] + ft__xc_parabola_vertex(amp + c - 1) * (fr[c + 1] - fr[c]);
    const double d_peak = fabs(fpeak / f_ref - 1.0), d_edge = fabs(fpeak / f_edge - 1.0);
    m->r->worst_d = fmax(d_peak, d_edge);
    if (ft__xc_add_row(m->r, &m->cap, "d", "peak", fpp, f_ref, fpeak, d_peak)
        || ft__xc_add_row(m->r, &m->cap, "d", "band-edge", fpp, f_edge, fpeak, d_edge))
        return FT_ERR_NOMEM;
    return FT_OK;
}

/* (b) and (c): both domains on the cell with viscous support damping (at 100 Hz for (b), at
 * the pinned-pinned frequency for (c)). */
static ft_status check_viscous(xc_main *m, const ft_crosscheck_request *req,
                               const ft_time_domain_request *rq, double f_min, double f_max,
                               double fpp)
{
    xc_ctx c = {.cell = m->cell, .req = req, .r = m->r, .cap = m->cap, .err = m->err,
                .errlen = m->errlen, .f_min = f_min, .f_max = f_max, .xc = m->xc, .rq = rq};
    ft_status st = viscous_setup(&c, OMEGA_VISCOUS);
    if (st == FT_OK)
        st = ft__xc_check_moving(&c);
    if (st == FT_OK) {
        step(m);
        st = viscous_setup(&c, 2.0 * M_PI * fpp);
    }
    if (st == FT_OK)
        st = ft__xc_check_impulse(&c);
    if (st == FT_OK)
        step(m);
    if (st == FT_ERR_NOMEM && m->err && m->errlen && !m->err[0])
        SET_ERR_C(m, "crosscheck: out of memory");
    ft_time_domain_plan_destroy(c.vplan);
    ft_cell_free(&c.visc);
    return st;
}

ft_status ft_crosscheck_run(const ft_cell *cell, const ft_crosscheck_request *req,
                            ft_crosscheck_result *r, char *err, size_t errlen)
{
    return ft_crosscheck_run_progress(cell, req, r, err, errlen, NULL, NULL);
}

ft_status ft_crosscheck_run_progress(const ft_cell *cell, const ft_crosscheck_request *req,
                                     ft_crosscheck_result *r, char *err, size_t errlen,
                                     ft_crosscheck_progress_fn progress, void *user)
{
    memset(r, 0, sizeof *r);
    if (err && errlen)
        err[0] = '\0';
    const double f_min = req->f_min > 0.0 ? req->f_min : XC_F_MIN_DEFAULT;
    const double f_max = req->f_max > 0.0 ? req->f_max : XC_F_MAX_DEFAULT;
    const size_t nf = req->points > 0 ? req->points : XC_POINTS_DEFAULT;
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
    rq.track_length = req->track_length > 0.0 ? req->track_length : XC_TRACK_LENGTH_DEFAULT;
    /* the mesh must carry the pinned-pinned check and the top of the sweep; 20 elements per
     * bending wavelength keep the element's dispersion error near 0.3 % (theory note) */
    /* (d)'s reference first: the runs around it must lie below the plan's f_max */
    const double xm = ft__xc_longest_span_middle(cell);
    double f_ref, f_edge;
    ft_status st = pp_reference(cell, fpp, xm, &f_ref, &f_edge, err, errlen);
    if (st != FT_OK)
        return st;
    rq.f_max_hz = fmax(f_max, 1.1 * fmax(fpp, f_ref));
    rq.elements_per_wavelength = 20;
    /* steps: static, the nf frequencies of (a), the 5 runs of (d), (b), (c) */
    xc_main m = {.cell = cell, .r = r, .err = err, .errlen = errlen, .progress = progress,
                 .user = user, .total = 1 + nf + 5 + 2};
    st = ft_time_domain_plan_create(&m.plan, cell, &rq);
    if (st != FT_OK) {
        SET_ERR("crosscheck: %s", ft_time_domain_errmsg(m.plan));
        ft_time_domain_plan_destroy(m.plan);
        return st;
    }
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(m.plan, &info);
    /* a cell in the middle of the finite track, measured like the infinite one */
    const ft_position at[2] = {{FT_POS_SUPPORT, 0.0}, {FT_POS_MIDSPAN, 0.0}};
    m.xs[0] = ft_position_x(cell, &at[0]);
    m.xs[1] = ft_position_x(cell, &at[1]);
    m.xc = cell->period * floor(0.5 * info.track_length / cell->period);
    st = ft_receptance_plan_create(&m.rp, cell, m.xs, 2, m.xs, 2, rq.f_max_hz);
    if (st != FT_OK)
        SET_ERR("crosscheck: %s", ft_receptance_errmsg(m.rp));
    if (st == FT_OK)
        st = check_static(&m);
    if (st == FT_OK)
        st = check_harmonic(&m, f_min, f_max, nf);
    if (st == FT_OK)
        st = check_peak(&m, xm, fpp, f_ref, f_edge);
    if (st == FT_OK)
        st = check_viscous(&m, req, &rq, f_min, f_max, fpp);
    ft_receptance_plan_destroy(m.rp);
    ft_time_domain_plan_destroy(m.plan);
    if (st != FT_OK)
        ft_crosscheck_result_free(r);
    return st;
}
