/* The crosscheck analysis: the time-domain model against the exact frequency domain (see
 * time_domain.h and docs/theory-time-domain.md). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/bands.h"
#include "floqtrack/floquet.h"
#include "floqtrack/moving_periodic.h"
#include "floqtrack/receptance.h"
#include "floqtrack/time_domain.h"
#include "util/util.h"

#define SET_ERR(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); } while (0)
#define SET_ERR_C(c, ...) \
    do { if ((c)->err && (c)->errlen) snprintf((c)->err, (c)->errlen, __VA_ARGS__); } while (0)

void ft_crosscheck_result_free(ft_crosscheck_result *r)
{
    if (!r)
        return;
    free(r->rows);
    memset(r, 0, sizeof *r);
}

/* Append a row (the array grows as needed); -1 when out of memory. */
static int add_row(ft_crosscheck_result *r, size_t *cap, const char *check, const char *pos,
                   double f, double fd, double td, double diff)
{
    if (r->n_rows == *cap) {
        const size_t nc = *cap ? 2 * *cap : 64;
        ft_crosscheck_row *rows = realloc(r->rows, nc * sizeof *rows);
        if (!rows)
            return -1;
        r->rows = rows;
        *cap = nc;
    }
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

/* (b) and (c) run both domains with viscous support damping c = eta k / omega_ref at this
 * omega_ref (the time domain's mapping for a smooth rail). */
#define OMEGA_VISCOUS (2.0 * M_PI * 100.0)
/* (b): the run starts this long (s of travel, at least 4 cells) before the result window: the
 * start transient (free waves from the sudden start) has left or decayed by then */
#define B_RUN_IN_S 0.2
#define B_HARMONICS 32        /* comb harmonics of the periodic-track solution             */
/* (c): cells between the impulse and the first response point (the near field of the
 * evanescent wave, |lambda_2| < e^-2 per cell, is below 1e-3 there), record length (the track
 * with its support damping mapped at the pinned-pinned frequency is lightly damped at low
 * frequencies: after 1 s its ringing is below the accuracy of the transmission, after 0.5 s it
 * still cost 8 % below 70 Hz), frequency grid */
#define C_NEAR_CELLS 4
#define C_RECORD_S 1.0
#define C_POINTS 600
#define C_BAND_POINTS 41
#define C_SINGLE_NP 6.9      /* ln 1000: the second wave is below 1e-3 at the first point  */
#define C_DT_DIVIDE 2        /* (c) steps at half the plan's dt: the Newmark period error
                                (omega dt)^2 / 12 is 0.2 % at f_max                           */

typedef struct xc_ctx {
    const ft_cell *cell;
    ft_cell visc;               /* the cell with viscous support damping */
    const ft_crosscheck_request *req;
    ft_crosscheck_result *r;
    size_t cap;
    char *err;
    size_t errlen;
    double f_min, f_max;
    ft_time_domain_plan *vplan; /* the time-domain track of the viscous cell */
    ft_time_domain_plan_info vinfo;
    double w_visc;              /* omega_ref of the viscous supports, rad/s */
    double xc;                  /* start of a cell near the middle of the track */
    const ft_time_domain_request *rq;
} xc_ctx;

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

/* The defaults of ft_crosscheck_request, here only (time_domain.h). */
#define XC_F_MIN_DEFAULT 20.0
#define XC_F_MAX_DEFAULT 2000.0
#define XC_POINTS_DEFAULT 12
#define XC_TRACK_LENGTH_DEFAULT 120.0
#define XC_N_CELLS_DEFAULT 10
#define XC_SPEEDS_KMH_DEFAULT {100.0, 200.0, 300.0}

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

/* (b) a constant unit force moving at V: the deflection under it at every step of the result
 * window against the periodic-track solution w(s) = Re sum_n W_n e^{i 2 pi n s / P}, s the
 * load's cell coordinate. */
static ft_status check_moving(xc_ctx *c)
{
    static const double def[] = XC_SPEEDS_KMH_DEFAULT;
    const size_t n_def = sizeof def / sizeof def[0];
    const size_t n = c->req->n_speeds > 0 ? (c->req->n_speeds < 8 ? c->req->n_speeds : 8) : n_def;
    const double *kmh = c->req->n_speeds > 0 ? c->req->speeds_kmh : def;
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
            SET_ERR_C(c, "crosscheck (b): %s", mp ? ft_moving_periodic_errmsg(mp)
                                                  : ft_status_string(st));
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
        const double run_in = fmax(4.0 * P, B_RUN_IN_S * V[i]);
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
        if (add_row(c->r, &c->cap, "b", "load", 0.0, sfd / (double)cnt, std / (double)cnt, worst)) {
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

/* The middle of the cell's longest span between consecutive fasteners (cell coordinates): the
 * antinode of its pinned-pinned mode. */
static double longest_span_middle(const ft_cell *cell)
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

/* A Gaussian force pulse: its spectrum exp(-(pi f sigma)^2) keeps half its height at f_max. */
typedef struct pulse {
    double t0, sigma;
} pulse;

static double pulse_force(double t, void *user)
{
    const pulse *q = user;
    const double u = (t - q->t0) / q->sigma;
    return exp(-u * u);
}

/* (c) the transmission of an impulse through N cells against exp(-N Re mu). */
static ft_status check_impulse(xc_ctx *c)
{
    const ft_cell *cell = &c->visc;
    const size_t N = c->req->n_cells > 0 ? c->req->n_cells : XC_N_CELLS_DEFAULT;
    const double P = cell->period, dt = c->vinfo.dt_s / C_DT_DIVIDE;
    const double xf = c->xc - P * floor(0.5 * (double)(N + C_NEAR_CELLS)) + longest_span_middle(cell);
    const double xr[2] = {xf + C_NEAR_CELLS * P, xf + (double)(C_NEAR_CELLS + N) * P};
    if (xf < c->vinfo.absorbing_length || xr[1] > c->vinfo.track_length - c->vinfo.absorbing_length) {
        SET_ERR_C(c, "crosscheck (c): %zu + %d cells do not fit between the absorbing layers; "
                  "lengthen track_length or lower n_cells", N, C_NEAR_CELLS);
        return FT_ERR_INVALID;
    }
    /* the stopping bands of the undamped cell (band solver) */
    const ft_bands_request bq = {.f_min = c->f_min, .f_max = c->f_max, .points = 2};
    ft_bands_plan *bp = NULL;
    ft_bands_result br;
    memset(&br, 0, sizeof br);
    ft_status st = ft_bands_plan_create(&bp, cell, &bq);
    if (st == FT_OK)
        st = ft_bands_execute(bp, &br);
    ft_bands_plan_destroy(bp);
    if (st != FT_OK) {
        SET_ERR_C(c, "crosscheck (c): the band solver failed (%s)", ft_status_string(st));
        return st;
    }
    /* frequencies: a uniform grid and a finer one over every stopping band */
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
    size_t m = 0;
    for (size_t k = 0; k < C_POINTS; k++)
        f[m++] = c->f_min + (c->f_max - c->f_min) * (double)k / (C_POINTS - 1);
    for (size_t b = 0; b < br.n_bands; b++) {
        if (br.bands[b].kind != FT_BAND_STOP)
            continue;
        const double lo = br.bands[b].f_lo_hz, hi = br.bands[b].f_hi_hz, hw = 0.5 * (hi - lo);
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
    m = mu;
    /* the time domain: a pulse at mid-span, the deflections N cells apart */
    pulse q = {.sigma = 0.25 / c->f_max};
    q.t0 = 6.0 * q.sigma;
    const ft_time_domain_force_request fq = {.x_force = xf, .force = pulse_force, .user = &q,
                                             .x_response = xr, .n_response = 2, .n_steps = ns,
                                             .dt_s = dt,
                                             .omega_ref = c->w_visc};
    st = ft_time_domain_force_run(c->vplan, &fq, NULL, w);
    if (st != FT_OK)
        SET_ERR_C(c, "crosscheck (c): %s", ft_time_domain_errmsg(c->vplan));
    /* spectra by direct Fourier sums at the grid frequencies (the record holds the whole
     * response: it has decayed by many orders at its end) and the Bloch waves of the cell with
     * the time domain's rail damping eta omega / omega_ref */
    ft_cell cf;
    memset(&cf, 0, sizeof cf);
    if (st == FT_OK)
        st = ft_cell_copy(&cf, cell);
    for (size_t j = 0; j < m && st == FT_OK; j++) {
        const double om = 2.0 * M_PI * f[j];
        const double complex rot = cexp(-I * om * dt);
        double complex e = 1.0, W0 = 0.0, W1 = 0.0;
        for (size_t k = 0; k <= ns; k++) {
            W0 += w[2 * k] * e;
            W1 += w[2 * k + 1] * e;
            e *= rot;
            if ((k & 1023) == 1023)
                e = cexp(-I * om * dt * (double)(k + 1)); /* no drift of the rotation */
        }
        ttd[j] = cabs(W1) / cabs(W0);
        cf.rail.loss_factor = cell->rail.loss_factor * om / c->w_visc;
        ft_floquet *fl = NULL;
        const ft_floquet_options fo = {.f_max_hz = 1.01 * c->f_max};
        ft_bloch_wave bw[2];
        size_t nw = 0;
        st = ft_floquet_create(&fl, &cf, &fo);
        if (st == FT_OK) {
            nw = ft_floquet_wave_count(fl);
            st = ft_floquet_solve(fl, om, 0, bw);
        }
        if (st != FT_OK)
            SET_ERR_C(c, "crosscheck (c): the Bloch solver failed at %g Hz (%s)", f[j],
                      fl ? ft_floquet_errmsg(fl) : ft_status_string(st));
        ft_floquet_destroy(fl);
        if (st == FT_OK) {
            tfd[j] = exp((double)N * creal(bw[0].mu));
            /* one wave carries the response past the near field only where the second decays
             * much faster; where both decay alike (the complex band below the first cut-on)
             * the transmission at a point is their interference, not exp(-N Re mu) */
            const int single = nw < 2 || C_NEAR_CELLS * creal(bw[0].mu - bw[1].mu) > C_SINGLE_NP;
            const double d = fabs(ttd[j] / tfd[j] - 1.0);
            if (add_row(c->r, &c->cap, "c", single ? "transmission" : "two-waves", f[j], tfd[j],
                        ttd[j], d))
                st = FT_ERR_NOMEM;
            if (single && tfd[j] >= 0.1)
                c->r->worst_c = fmax(c->r->worst_c, d);
            if (single && tfd[j] >= 1e-3)
                c->r->worst_c_db = fmax(c->r->worst_c_db, fabs(20.0 * log10(ttd[j] / tfd[j])));
        }
        /* both waves: the same ratio from the exact transfer receptances of the infinite track
         * (the load and the two response points of the time domain, in cell coordinates) */
        if (st == FT_OK) {
            const double xl = xf - c->xc, xs[2] = {xl + C_NEAR_CELLS * P,
                                                   xl + (double)(C_NEAR_CELLS + N) * P};
            ft_receptance_plan *rp = NULL;
            double complex al[2];
            st = ft_receptance_plan_create(&rp, &cf, &xl, 1, xs, 2, 1.01 * c->f_max);
            if (st == FT_OK)
                st = ft_receptance_eval(rp, om, 0, al);
            if (st != FT_OK)
                SET_ERR_C(c, "crosscheck (c): the receptance failed at %g Hz (%s)", f[j],
                          rp ? ft_receptance_errmsg(rp) : ft_status_string(st));
            ft_receptance_plan_destroy(rp);
            if (st == FT_OK) {
                const double tr = cabs(al[1]) / cabs(al[0]), d = fabs(ttd[j] / tr - 1.0);
                if (add_row(c->r, &c->cap, "c-rec", "transmission", f[j], tr, ttd[j], d))
                    st = FT_ERR_NOMEM;
                if (tr >= 1e-3)
                    c->r->worst_c_rec = fmax(c->r->worst_c_rec, d);
            }
        }
    }
    ft_cell_free(&cf);
    /* every stopping band: where in [lo - w/2, hi + w/2] the time domain and the (damped)
     * frequency domain lose most; a band whose damped loss has no peak inside that window (a
     * narrow band next to a wider one, or smeared by the damping) is listed as "smeared" */
    for (size_t b = 0; b < br.n_bands && st == FT_OK; b++) {
        if (br.bands[b].kind != FT_BAND_STOP)
            continue;
        const double lo = br.bands[b].f_lo_hz, hi = br.bands[b].f_hi_hz, hw = 0.5 * (hi - lo);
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
        if (add_row(c->r, &c->cap, "c-band", label, fp, lo, hi, out))
            st = FT_ERR_NOMEM;
        if (fd_peak) {
            c->r->c_bands++;
            c->r->c_bands_inside += inside;
        }
    }
    free(w);
    free(f);
    ft_bands_result_free(&br);
    return st;
}

/* The vertex of the parabola through three equally spaced values y[0], y[1], y[2], in steps
 * from the middle one (0 when they lie on a line). */
static double parabola_vertex(const double y[3])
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
        SET_ERR("crosscheck (d): %s", rp ? ft_receptance_errmsg(rp) : ft_status_string(st));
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
    *f_peak = f0 + h * ((double)best + parabola_vertex(a + best - 1));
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

ft_status ft_crosscheck_run(const ft_cell *cell, const ft_crosscheck_request *req,
                            ft_crosscheck_result *r, char *err, size_t errlen)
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
    const double xm = longest_span_middle(cell);
    double f_ref, f_edge;
    ft_status st0 = pp_reference(cell, fpp, xm, &f_ref, &f_edge, err, errlen);
    if (st0 != FT_OK)
        return st0;
    rq.f_max_hz = fmax(f_max, 1.1 * fmax(fpp, f_ref));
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
    const char *names[2] = {ft_position_kind_name(at[0].kind), ft_position_kind_name(at[1].kind)};
    const double xs[2] = {ft_position_x(cell, &at[0]), ft_position_x(cell, &at[1])};
    const double xc = cell->period * floor(0.5 * info.track_length / cell->period);
    size_t cap = 0;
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
        if (add_row(r, &cap, "static", names[i], 0.0, fd, w, d)) {
            st = FT_ERR_NOMEM;
            goto out;
        }
        r->worst_static = fmax(r->worst_static, d);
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
            if (add_row(r, &cap, "a", names[i], f, cabs(ref), hr.amplitude_m, d)
                || add_row(r, &cap, "a-phase", names[i], f, carg(ref), carg(hr.receptance), dph)) {
                st = FT_ERR_NOMEM;
                goto out;
            }
            r->worst_a = fmax(r->worst_a, d);
            r->worst_phase_a = fmax(r->worst_phase_a, dph);
        }
    }
    /* (d) the pinned-pinned peak in the middle of the longest span: the frequency domain's
     * peak and band edge, then five time-domain runs 1.5 % apart around the peak and a parabola
     * through the top */
    {
        double fr[5], amp[5];
        int best = 0;
        for (int k = 0; k < 5; k++) {
            fr[k] = f_ref * (1.0 + 0.015 * (k - 2));
            const ft_time_domain_harmonic h = {.x_force = xc + xm, .x_response = xc + xm,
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
        if (best == 0 || best == 4) {
            SET_ERR("crosscheck (d): the time-domain response has no peak within 3 %% of the "
                    "frequency domain's %.2f Hz", f_ref);
            st = FT_ERR_NUMERIC;
            goto out;
        }
        const int c = best;
        const double fpeak = fr[c] + parabola_vertex(amp + c - 1) * (fr[c + 1] - fr[c]);
        const double d_peak = fabs(fpeak / f_ref - 1.0), d_edge = fabs(fpeak / f_edge - 1.0);
        r->worst_d = fmax(d_peak, d_edge);
        if (add_row(r, &cap, "d", "peak", fpp, f_ref, fpeak, d_peak)
            || add_row(r, &cap, "d", "band-edge", fpp, f_edge, fpeak, d_edge)) {
            st = FT_ERR_NOMEM;
            goto out;
        }
    }
    /* (b) and (c): both domains on the cell with viscous support damping */
    {
        xc_ctx c = {.cell = cell, .req = req, .r = r, .cap = cap, .err = err, .errlen = errlen,
                    .f_min = f_min, .f_max = f_max, .xc = xc, .rq = &rq};
        st = viscous_setup(&c, OMEGA_VISCOUS);
        if (st == FT_OK)
            st = check_moving(&c);
        if (st == FT_OK)
            st = viscous_setup(&c, 2.0 * M_PI * fpp);
        if (st == FT_OK)
            st = check_impulse(&c);
        if (st == FT_ERR_NOMEM && err && errlen && !err[0])
            SET_ERR("crosscheck: out of memory");
        ft_time_domain_plan_destroy(c.vplan);
        ft_cell_free(&c.visc);
    }
out:
    ft_receptance_plan_destroy(rp);
    ft_time_domain_plan_destroy(plan);
    if (st != FT_OK)
        ft_crosscheck_result_free(r);
    return st;
}
