/* The periodic-track moving load at one (V, f) point (docs/theory-moving-periodic.md, section 6):
 * quadrature panels, the central wavenumber integral, the free-rail tails, the exact
 * load-point tails; a(t) over one passage and its statistics; ft_moving_periodic_eval. */
#include "moving/periodic_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/util.h"

/* The integrands of the quadrature (src/util/quadrature.h) carry the plan in their context. */
typedef struct mp_central {
    ft_moving_periodic_plan *pl;
    const mp_point *pt;
} mp_central;

typedef struct mp_tailctx {
    ft_moving_periodic_plan *pl;
    mp_point pt;
    double K;
    double sign;
} mp_tailctx;

/* One integral on workspace `level` (0 outer; 1 inner: phi_0 is integrated inside the
 * integrand of the exact tails), its target as in ft__quad_target. */
static ft_status integrate(ft_moving_periodic_plan *pl, int level, ft__quad_fn fn, void *ctx,
                           size_t nc, size_t main, const double *edges, size_t n_edges,
                           double complex extra, double rtol, double atol, double complex *res,
                           ft__quad_out *qo)
{
    const ft__quad_target t = {.main = main, .extra = extra, .rtol = rtol, .atol = atol,
                               .max_intervals = MP_MAX_INTERVALS};
    const ft_status st = ft__quad_adaptive(&pl->qw[level], fn, ctx, nc, edges, n_edges, &t, res,
                                           qo);
    if (st == FT_ERR_NOMEM)
        ft__mp_fail(pl, st, "out of memory");
    return st;
}

/* The central integrand, its exact components tapered beyond K_taper. */
static ft_status mp_fn_central(void *ctx, double u, double complex *out)
{
    const mp_central *c = ctx;
    ft_moving_periodic_plan *pl = c->pl;
    const mp_point *pt = c->pt;
    ft_status st = ft__mp_integrand_at(pl, pt, u, out);
    if (st == FT_OK && pt->w_taper > 0.0 && fabs(u) > pt->K_taper)
        for (size_t i = 0; i < pl->n_exact; i++)
            out[2 * pl->N + 1 + i] *= ft__mp_chi((fabs(u) - pt->K_taper) / pl->wtap[i]);
    return st;
}

/* k = sign K / t, dk = K / t^2 dt: one component */
static ft_status mp_fn_tail(void *ctx, double t, double complex *out)
{
    const mp_tailctx *c = ctx;
    ft_moving_periodic_plan *pl = c->pl;
    const double k = c->sign * c->K / t;
    pl->n_eval++;
    out[0] = ft__mp_htail(pl, &c->pt, k) * (c->K / (t * t));
    if (!isfinite(creal(out[0])) || !isfinite(cimag(out[0])))
        return ft__mp_fail(pl, FT_ERR_NUMERIC, "non-finite tail integrand");
    return FT_OK;
}

static ft_status mp_push_edge(ft_moving_periodic_plan *pl, size_t *n, double x)
{
    if (*n >= pl->edge_cap) {
        const size_t cap = pl->edge_cap ? 2 * pl->edge_cap : 4096;
        double *e = realloc(pl->edges, cap * sizeof *e);
        if (!e)
            return ft__mp_fail(pl, FT_ERR_NOMEM, "out of memory");
        pl->edges = e;
        pl->edge_cap = cap;
    }
    pl->edges[(*n)++] = x;
    return FT_OK;
}

/* Panel edges on [a, b]: width c gamma near the centre (|k| <= kfine), pi/P growing linearly
 * beyond; break points at kstar (if finite). */
static ft_status mp_make_edges(ft_moving_periodic_plan *pl, const mp_point *pt, double kfine,
                               double a, double b, double kstar, size_t *n_out)
{
    const double hbz = MP_PI / pl->P;
    double hmin = 1e-3 * hbz;
    for (int attempt = 0; attempt < 30; attempt++) {
        size_t n = 0;
        ft_status st = mp_push_edge(pl, &n, a);
        if (st != FT_OK)
            return st;
        double x = a;
        int too_many = 0;
        while (x < b) {
            double h;
            for (int pass = 0; pass < 2; pass++) {
                const double xx = pass == 0 ? x : fmin(x + h, b);
                double hh;
                if (fabs(xx) <= kfine) {
                    hh = MP_PANEL_FACTOR * ft__mp_gamma(pl, pt->Om + xx * pt->V);
                    hh = fmin(fmax(hh, hmin), hbz);
                } else {
                    hh = hbz + 0.3 * (fabs(xx) - kfine);
                }
                h = pass == 0 ? hh : fmin(h, hh);
            }
            double nx = x + h;
            if (nx > b - 0.25 * h)
                nx = b;
            st = mp_push_edge(pl, &n, nx);
            if (st != FT_OK)
                return st;
            x = nx;
            if (n > MP_MAX_PANELS) {
                too_many = 1;
                break;
            }
        }
        if (too_many) {
            hmin *= 2.0;
            continue;
        }
        if (isfinite(kstar) && kstar > a && kstar < b) {
            st = mp_push_edge(pl, &n, kstar);
            if (st != FT_OK)
                return st;
            qsort(pl->edges, n, sizeof *pl->edges, ft__cmp_double);
        }
        /* drop near-duplicates */
        size_t u = 1;
        for (size_t i = 1; i < n; i++)
            if (pl->edges[i] - pl->edges[u - 1] > 1e-12 * fmax(1.0, fabs(pl->edges[i])))
                pl->edges[u++] = pl->edges[i];
            else if (i == n - 1)
                pl->edges[u - 1] = pl->edges[i];
        *n_out = u;
        return FT_OK;
    }
    return ft__mp_fail(pl, FT_ERR_NUMERIC, "too many quadrature panels");
}

/* The free-rail tails (F / 2 pi factor not applied) beyond |k| = K on both sides, k = K / t. */
static ft_status mp_tails(ft_moving_periodic_plan *pl, const mp_point *pt, double K, double kstar,
                          double rtol, double atol, double complex tail[2], ft__quad_out *qo)
{
    qo->err = 0.0;
    qo->converged = 1;
    for (int side = 0; side < 2; side++) {
        mp_tailctx c = {pl, *pt, K, side == 0 ? 1.0 : -1.0};
        double e[6] = {0.0, 0.125, 0.25, 0.5, 1.0, 0.0};
        size_t ne = 5;
        if (isfinite(kstar) && c.sign * kstar > K) {
            e[5] = K / fabs(kstar);
            ne = 6;
            qsort(e, ne, sizeof *e, ft__cmp_double);
        }
        double complex r = 0.0;
        ft__quad_out q;
        ft_status st = integrate(pl, 0, mp_fn_tail, &c, 1, 0, e, ne, 0.0, rtol, atol, &r, &q);
        if (st != FT_OK)
            return st;
        tail[side] = r;
        qo->err += q.err;
        if (!q.converged)
            qo->converged = 0;
    }
    return FT_OK;
}

typedef struct mp_phictx {
    ft_moving_periodic_plan *pl;
    double omega;
} mp_phictx;

static ft_status mp_fn_phi(void *ctx, double q, double complex *out)
{
    const mp_phictx *c = ctx;
    c->pl->n_eval++;
    return ft__mp_phi(c->pl, c->omega, q, out);
}

/* phi_0(omega): the Brillouin-zone mean of Phi~ at fixed omega, every pair (inner
 * workspace). */
static ft_status mp_phi0(ft_moving_periodic_plan *pl, double omega, double atol,
                         double complex *phi0, double *qerr)
{
    const double p = MP_TWO_PI / pl->P;
    double h = MP_PANEL_FACTOR * ft__mp_gamma(pl, omega);
    h = fmin(fmax(h, p / 256.0), p / 4.0);
    const size_t n = (size_t)ceil(p / h);
    double e[260];
    const size_t ne = n + 1 < 257 ? n + 1 : 257;
    for (size_t i = 0; i < ne; i++)
        e[i] = -0.5 * p + p * (double)i / (double)(ne - 1);
    for (size_t i = 0; i < pl->n_pair; i++)
        phi0[i] = 0.0;
    mp_phictx c = {pl, omega};
    ft__quad_out q;
    ft_status st = integrate(pl, 1, mp_fn_phi, &c, pl->n_pair, 0, e, ne, 0.0, 0.0, atol * p,
                             phi0, &q);
    if (st != FT_OK)
        return st;
    for (size_t i = 0; i < pl->n_pair; i++)
        phi0[i] /= p;
    *qerr = q.err / p;
    return FT_OK;
}

typedef struct mp_xtctx {
    ft_moving_periodic_plan *pl;
    mp_point pt;
    double sign;
    double K;
    double atol_phi;
    const double complex *phi_const; /* V = 0: phi_0 once for all */
} mp_xtctx;

/* k = sign K / t: out[i] = (1 - chi_i) H (1 - sum_pairs(i) phi_0) K / t^2, the 1 only at
 * xi = 0 (eq. 9.3) */
static ft_status mp_fn_xtail(void *ctx, double t, double complex *out)
{
    const mp_xtctx *c = ctx;
    ft_moving_periodic_plan *pl = c->pl;
    const double k = c->sign * c->K / t;
    const int beyond = fabs(k) > c->pt.K_taper;
    const double complex h = ft__mp_htail(pl, &c->pt, k) * (c->K / (t * t));
    pl->n_eval++;
    const double complex *phi = c->phi_const;
    double complex *tmp = pl->xtail + pl->n_exact; /* n_pair values */
    if (!phi && pl->n_pair > 0 && beyond) {
        double qe;
        ft_status st = mp_phi0(pl, c->pt.Om + k * c->pt.V, c->atol_phi, tmp, &qe);
        if (st != FT_OK)
            return st;
        phi = tmp;
    }
    for (size_t i = 0; i < pl->n_exact; i++)
        out[i] = 0.0;
    if (!beyond)
        return FT_OK;
    for (size_t i = 0; i < pl->n_exact; i++)
        if (pl->free_tail[i])
            out[i] = h * (1.0 - ft__mp_chi((fabs(k) - c->pt.K_taper) / pl->wtap[i]));
    if (phi)
        for (size_t pi = 0; pi < pl->n_pair; pi++) {
            const size_t i = pl->pair[pi].ix;
            out[i] -= h * (1.0 - ft__mp_chi((fabs(k) - c->pt.K_taper) / pl->wtap[i])) * phi[pi];
        }
    return FT_OK;
}

/* Tails of the exact load-point components beyond |k| = K (taper from K to K + wt). */
static ft_status mp_exact_tails(ft_moving_periodic_plan *pl, const mp_point *pt, double kstar,
                                double atol, double complex *xt, double *qerr, int *conv)
{
    const double K = pt->K_taper, wt = pt->w_taper;
    const size_t ne = pl->n_exact;
    double complex *phic = NULL;
    double complex *buf = pl->xtail + pl->n_exact + pl->n_pair; /* n_pair */
    *qerr = 0.0;
    /* |tail| ~ |Int H| over the tail: the phi_0 accuracy needed */
    double complex tH[2];
    ft__quad_out qh;
    ft_status st = mp_tails(pl, pt, K, kstar, 1e-6, 0.0, tH, &qh);
    if (st != FT_OK)
        return st;
    const double scale = fmax(cabs(tH[0]) + cabs(tH[1]), 1e-300);
    const double atol_phi = fmin(fmax(0.2 * atol / scale, 1e-13), 1e-3);
    if (pt->V == 0.0 && pl->n_pair > 0) {
        double qe;
        st = mp_phi0(pl, pt->Om, atol_phi, buf, &qe);
        if (st != FT_OK)
            return st;
        phic = buf;
    }
    for (size_t i = 0; i < ne; i++)
        xt[i] = 0.0;
    for (int side = 0; side < 2; side++) {
        const double sg = side == 0 ? 1.0 : -1.0;
        mp_xtctx c = {pl, *pt, sg, K, atol_phi, phic};
        double e[8];
        size_t n = 0;
        e[n++] = 0.0;
        const double tr = K / (K + wt);
        e[n++] = 0.5 * tr;
        e[n++] = tr;
        for (int j = 1; j < 4; j++)
            e[n++] = tr + (1.0 - tr) * 0.25 * (double)j;
        e[n++] = 1.0;
        if (isfinite(kstar) && sg * kstar > K) {
            e[n++] = K / fabs(kstar);
            qsort(e, n, sizeof *e, ft__cmp_double);
        }
        ft__quad_out q;
        st = integrate(pl, 0, mp_fn_xtail, &c, ne, 0, e, n, 0.0, 0.0, 0.5 * atol, xt, &q);
        if (st != FT_OK)
            return st;
        *qerr += q.err;
        if (!q.converged)
            *conv = 0;
    }
    return FT_OK;
}

/* The central integral over the two bands K <= |k| <= K2, added to W; their error estimates
 * add to *err and a band that did not converge clears *conv. */
static ft_status mp_integrate_bands(ft_moving_periodic_plan *pl, const mp_point *pt, double kfine,
                                    double K, double K2, double kstar, double complex tails,
                                    double rtol, double complex *W, double *err, int *conv)
{
    for (int side = 0; side < 2; side++) {
        const double lo = side == 0 ? K : -K2, hi = side == 0 ? K2 : -K;
        size_t ned;
        ft_status st = mp_make_edges(pl, pt, kfine, lo, hi, kstar, &ned);
        if (st != FT_OK)
            return st;
        ft__quad_out q;
        mp_central c = {pl, pt};
        st = integrate(pl, 0, mp_fn_central, &c, pl->nc, pl->N, pl->edges, ned, tails, rtol, 0.0,
                       W, &q);
        if (st != FT_OK)
            return st;
        *err += q.err;
        if (!q.converged)
            *conv = 0;
    }
    return FT_OK;
}

/* The truncation wavenumber K: beyond it the supports change the load's own harmonic by the
 * relative amount rho(K) = |c_0 - H| / |H|, which decreases with |k|. K doubles (the bands
 * K <= |k| <= 2 K added to W, the tails recomputed) until the neglected part is below a tenth
 * of the tolerance. */
static ft_status extend_k(ft_moving_periodic_plan *pl, const mp_point *pt, double kfine,
                          double kstar, double *K, double complex tail[2], ft__quad_out *qt,
                          double complex *W, double *err, int *conv)
{
    const size_t N = pl->N;
    const double rtol = pl->rtol;
    for (int round = 0; round < MP_TAIL_ROUNDS && !pl->continuous; round++) {
        const double w0 = cabs(W[N] + tail[0] + tail[1]);
        double est = 0.0;
        for (int side = 0; side < 2; side++) {
            const double k = side == 0 ? *K : -*K;
            ft_status st = ft__mp_integrand_at(pl, pt, k, pl->outk);
            if (st != FT_OK)
                return st;
            const double complex h = ft__mp_htail(pl, pt, k);
            est += cabs(pl->outk[N] - h) / cabs(h) * cabs(tail[side]);
        }
        if (est <= 0.1 * rtol * w0)
            break;
        if (round == MP_TAIL_ROUNDS - 1) {
            *conv = 0;
            *err += est;
            break;
        }
        const double K2 = 2.0 * *K;
        ft_status st = mp_integrate_bands(pl, pt, kfine, *K, K2, kstar, tail[0] + tail[1],
                                          0.02 * rtol, W, err, conv);
        if (st != FT_OK)
            return st;
        *K = K2;
        st = mp_tails(pl, pt, *K, kstar, 0.02 * rtol, 0.0, tail, qt);
        if (st != FT_OK)
            return st;
        if (!qt->converged)
            *conv = 0;
    }
    return FT_OK;
}

/* The exact components beyond K: the central integrand tapered over [K, K + wt] (the bands
 * added to W, the tails moved to K + wt), then the smooth tail formula into pl->xtail. */
static ft_status exact_beyond_k(ft_moving_periodic_plan *pl, mp_point *pt, double kfine,
                                double kstar, double K, double complex tail[2],
                                ft__quad_out *qt, double complex *W, double *err, int *conv)
{
    const size_t N = pl->N;
    const double rtol = pl->rtol, p = MP_TWO_PI / pl->P;
    double wt = 20.0 * p;
    for (size_t i = 0; i < pl->n_exact; i++)
        wt = fmax(wt, pl->wtap[i]);
    pt->K_taper = K;
    pt->w_taper = wt;
    const double K2 = K + wt;
    const double w0 = cabs(W[N] + tail[0] + tail[1]);
    ft_status st = mp_integrate_bands(pl, pt, kfine, K, K2, kstar, tail[0] + tail[1],
                                      0.02 * rtol, W, err, conv);
    if (st != FT_OK)
        return st;
    st = mp_tails(pl, pt, K2, kstar, 0.02 * rtol, 0.0, tail, qt);
    if (st != FT_OK)
        return st;
    if (!qt->converged)
        *conv = 0;
    double qe;
    st = mp_exact_tails(pl, pt, kstar, 0.05 * rtol * w0, pl->xtail, &qe, conv);
    if (st != FT_OK)
        return st;
    *err += qe;
    return FT_OK;
}

/* The point's fields from W (already scaled by F / 2 pi). */
static void point_info(const ft_moving_periodic_plan *pl, double V, double f_hz,
                       const double complex *W, double err, int conv, size_t n_eval,
                       ft_moving_periodic_point *info)
{
    const size_t N = pl->N;
    memset(info, 0, sizeof *info);
    info->speed_m_s = V;
    info->f_hz = f_hz;
    info->passing_hz = V / pl->P;
    info->mean_m = W[N];
    info->abs_mean_m = cabs(W[N]);
    info->phase_deg = carg(W[N] / pl->F) * 180.0 / MP_PI;
    info->quad_error_m = err;
    info->truncation = N > 0 ? fmax(cabs(W[0]), cabs(W[2 * N])) / cabs(W[N]) : 0.0;
    info->n_eval = n_eval;
    info->converged = conv;
}

ft_status ft__mp_eval(ft_moving_periodic_plan *pl, double V, double f_hz, double complex *W,
                      ft_moving_periodic_point *info)
{
    const size_t N = pl->N, nc = pl->nc, ne = pl->n_exact;
    const double P = pl->P;
    mp_point pt = {V, MP_TWO_PI * f_hz, 0.0, 0.0};
    const size_t eval0 = pl->n_eval;
    pl->errmsg[0] = '\0';
    const double kfine = ft__mp_kfine(pl, V, pt.Om);
    double K = fmax(2.0 * kfine, kfine + 8.0 * MP_PI / P);
    const double kstar = V > 0.0 ? -pt.Om / V : NAN;
    for (size_t i = 0; i < nc; i++)
        W[i] = 0.0;
    double complex tail[2];
    ft__quad_out qt, qc;
    const double rtol = pl->rtol;
    ft_status st = mp_tails(pl, &pt, K, kstar, 0.02 * rtol, 0.0, tail, &qt);
    if (st != FT_OK)
        return st;
    size_t ned;
    st = mp_make_edges(pl, &pt, kfine, -K, K, kstar, &ned);
    if (st != FT_OK)
        return st;
    mp_central cc = {pl, &pt};
    st = integrate(pl, 0, mp_fn_central, &cc, nc, N, pl->edges, ned, tail[0] + tail[1],
                   0.3 * rtol, 0.0, W, &qc);
    if (st != FT_OK)
        return st;
    double err = qc.err;
    int conv = qc.converged && qt.converged;
    st = extend_k(pl, &pt, kfine, kstar, &K, tail, &qt, W, &err, &conv);
    if (st == FT_OK && ne > 0 && !pl->continuous)
        st = exact_beyond_k(pl, &pt, kfine, kstar, K, tail, &qt, W, &err, &conv);
    if (st != FT_OK)
        return st;
    err += qt.err;
    W[N] += tail[0] + tail[1];
    for (size_t i = 0; i < ne; i++)
        W[2 * N + 1 + i] += pl->continuous ? tail[0] + tail[1] : pl->xtail[i];
    const double scale = pl->F / MP_TWO_PI;
    for (size_t i = 0; i < nc; i++)
        W[i] *= scale;
    err *= fabs(scale);
    if (err > rtol * cabs(W[N]) * 1.0000001)
        conv = 0;
    if (info)
        point_info(pl, V, f_hz, W, err, conv, pl->n_eval - eval0, info);
    return FT_OK;
}

/* a(t_j) = sum_n W_n e^{i 2 pi n j / n_points} over one passage, and its statistics. */
void ft__mp_history(const ft_moving_periodic_plan *pl, const double complex *W,
                    double complex *hist, ft_moving_periodic_point *info)
{
    const size_t N = pl->N, np = pl->npts;
    double amax = -1.0, amin = INFINITY, asum = 0.0;
    size_t jmax = 0, jmin = 0;
    for (size_t j = 0; j < np; j++) {
        const double ph = MP_TWO_PI * (double)j / (double)np;
        double complex a = W[N];
        for (size_t n = 1; n <= N; n++) {
            const double complex e = cexp(I * (ph * (double)n));
            a += W[N + n] * e + W[N - n] * conj(e);
        }
        if (hist)
            hist[j] = a;
        const double v = cabs(a);
        asum += v;
        if (v > amax) {
            amax = v;
            jmax = j;
        }
        if (v < amin) {
            amin = v;
            jmin = j;
        }
    }
    if (info) {
        info->abs_max_m = amax;
        info->abs_min_m = amin;
        info->mean_abs_m = asum / (double)np;
        info->x_max_m = pl->x_start + pl->P * (double)jmax / (double)np;
        info->x_min_m = pl->x_start + pl->P * (double)jmin / (double)np;
        info->modulation = info->abs_mean_m > 0.0 ? (amax - amin) / info->abs_mean_m : 0.0;
    }
}

static ft_status mp_check_point(const ft_moving_periodic_plan *pl, double V, double f)
{
    if (!(V >= 0.0) || !isfinite(V) || !(f >= 0.0) || !isfinite(f))
        return FT_ERR_INVALID;
    if (V >= pl->v_limit)
        return FT_ERR_UNSUPPORTED;
    return FT_OK;
}

ft_status ft_moving_periodic_eval(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz,
                                  double complex *harmonics, double complex *history,
                                  double complex *exact, ft_moving_periodic_point *point)
{
    if (!plan)
        return FT_ERR_INVALID;
    ft_status st = mp_check_point(plan, speed_m_s, f_hz);
    if (st != FT_OK)
        return ft__mp_fail(plan, st, st == FT_ERR_INVALID
                                     ? "speed and frequency must be finite and >= 0"
                                     : "speed above 0.9 of the rail's lowest wave speed");
    double complex *W = malloc(plan->nc * sizeof *W);
    if (!W)
        return ft__mp_fail(plan, FT_ERR_NOMEM, "out of memory");
    ft_moving_periodic_point info;
    st = ft__mp_eval(plan, speed_m_s, f_hz, W, &info);
    if (st == FT_OK) {
        ft__mp_history(plan, W, history, &info);
        if (harmonics)
            memcpy(harmonics, W, (2 * plan->N + 1) * sizeof *W);
        if (exact)
            memcpy(exact, W + 2 * plan->N + 1, plan->n_exact * sizeof *W);
        if (point)
            *point = info;
    }
    free(W);
    return st;
}

/* The test hook of periodic.h. */
ft_status ft__mp_tail(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz, double K,
                      double complex *tail)
{
    const mp_point pt = {speed_m_s, MP_TWO_PI * f_hz, 0.0, 0.0};
    double complex t[2];
    ft__quad_out q;
    const double kstar = speed_m_s > 0.0 ? -pt.Om / speed_m_s : NAN;
    ft_status st = mp_tails(plan, &pt, K, kstar, 1e-13, 0.0, t, &q);
    *tail = (t[0] + t[1]) * plan->F / MP_TWO_PI;
    return st;
}
