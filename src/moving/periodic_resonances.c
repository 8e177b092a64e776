/* The periodic-track moving load: resonances of the result (docs/theory-moving-periodic.md,
 * section 7): the speed peaks of abs_max over the speed grid, the speeds where the comb meets a
 * span's pinned-pinned frequency, and the critical speed of the equivalent continuous track. */
#include "moving/periodic_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/moving_load.h"
#include "util/extremum.h"
#include "util/util.h"

/* The orders of ft__sort_stable: resonances by speed, speed indices by their speed. */
static int resonance_before(const void *a, const void *b, void *ctx)
{
    (void)ctx;
    return ((const ft_moving_periodic_resonance *)a)->speed_m_s
           < ((const ft_moving_periodic_resonance *)b)->speed_m_s;
}

static int speed_index_before(const void *a, const void *b, void *ctx)
{
    const double *V = ctx;
    return V[*(const size_t *)a] < V[*(const size_t *)b];
}

ft_status ft_moving_periodic_pinned_pinned_speeds(const ft_cell *cell, double f_hz,
                                                  double v_min, double v_max, int max_order,
                                                  ft_moving_periodic_resonance *out, size_t max,
                                                  size_t *n)
{
    *n = 0;
    if (!cell || cell->continuous || cell->n_bodies == 0)
        return FT_OK;
    size_t nx = 1;
    for (size_t i = 0; i < cell->n_bodies; i++)
        nx += (size_t)cell->bodies[i].n_fasteners;
    double *spans = malloc(nx * sizeof *spans); /* every distinct span (at most one a fastener) */
    if (!spans)
        return FT_ERR_NOMEM;
    const size_t ns = ft_cell_span_lengths(cell, spans, nx);
    size_t cnt = 0;
    ft_status st = FT_OK;
    for (size_t i = 0; i < ns; i++) {
        const double fpp = ft_pinned_pinned_hz(&cell->rail, spans[i], 1);
        if (!(fabs(fpp - f_hz) > 0.0))
            continue;
        for (int ord = 1; ord <= max_order; ord++) {
            const double v = cell->period * fabs(fpp - f_hz) / (double)ord;
            if (v < v_min || v > v_max)
                continue;
            if (cnt < max && out) {
                ft_moving_periodic_resonance *e = &out[cnt];
                memset(e, 0, sizeof *e);
                e->kind = FT_MP_RES_PINNED_PINNED;
                e->speed_m_s = v;
                e->f_hz = f_hz;
                e->order = fpp > f_hz ? ord : -ord;
                e->track_f_hz = fpp;
                e->span_m = spans[i];
            } else {
                st = FT_ERR_NUMERIC;
            }
            cnt++;
        }
    }
    free(spans);
    *n = cnt;
    if (out) {
        /* ascending speed (what was written) */
        ft__sort_stable(out, cnt < max ? cnt : max, sizeof *out, resonance_before, NULL);
    }
    return st;
}

static int mp_cmp_res(const void *pa, const void *pb)
{
    const ft_moving_periodic_resonance *a = pa, *b = pb;
    if (a->f_hz != b->f_hz)
        return (a->f_hz > b->f_hz) - (a->f_hz < b->f_hz);
    return (a->speed_m_s > b->speed_m_s) - (a->speed_m_s < b->speed_m_s);
}

static ft_status mp_add_res(ft_moving_periodic_result *res, size_t *cap,
                            const ft_moving_periodic_resonance *e)
{
    ft_moving_periodic_resonance *p =
        ft__reserve_one(res->resonances, res->n_resonances, cap, sizeof *p, 32);
    if (!p)
        return FT_ERR_NOMEM;
    res->resonances = p;
    res->resonances[res->n_resonances++] = *e;
    return FT_OK;
}

/* abs_max at one speed (for the refinement). */
typedef struct absmax_ctx {
    ft_moving_periodic_plan *pl;
    double f;
    double complex *W;
} absmax_ctx;

static ft_status mp_absmax(void *ctx, double V, double *y)
{
    const absmax_ctx *c = ctx;
    ft_moving_periodic_point info;
    ft_status st = ft__mp_eval(c->pl, V, c->f, c->W, &info);
    if (st != FT_OK)
        return st;
    ft__mp_history(c->pl, c->W, NULL, &info);
    *y = info.abs_max_m;
    return FT_OK;
}

/* A speed peak between the grid points a < b < c: the vertex of the parabola through them or,
 * with refine_peaks, Brent's method in [a, c] to 1e-5 relative in V (util/extremum.h; the
 * values carry the quadrature's relative error rtol as their noise). */
static ft_status speed_peak(ft_moving_periodic_plan *pl, double f,
                            const ft_moving_periodic_point *a, const ft_moving_periodic_point *b,
                            const ft_moving_periodic_point *c, double complex *W,
                            ft_moving_periodic_resonance *e)
{
    memset(e, 0, sizeof *e);
    e->kind = FT_MP_RES_SPEED_PEAK;
    e->f_hz = f;
    /* parabola through the three points */
    const double x0 = a->speed_m_s, x1 = b->speed_m_s, x2 = c->speed_m_s;
    const double y0 = a->abs_max_m, y1 = b->abs_max_m, y2 = c->abs_max_m;
    const double d1 = (y1 - y0) / (x1 - x0), d2 = (y2 - y1) / (x2 - x1);
    const double curv = (d2 - d1) / (x2 - x0);
    double xv = x1, yv = y1;
    if (curv < 0.0) {
        xv = 0.5 * (x0 + x1) - d1 / (2.0 * curv);
        xv = fmin(fmax(xv, x0), x2);
        yv = y0 + d1 * (xv - x0) + curv * (xv - x0) * (xv - x1);
    }
    e->speed_m_s = xv;
    e->abs_max_m = yv;
    if (!pl->refine)
        return FT_OK;
    absmax_ctx ctx = {pl, f, W};
    const ft__extremum_opts o = {.sign = 1, .rel_tol = 1e-5, .noise = pl->rtol};
    ft__extremum_result r;
    const ft_status st = ft__extremum(mp_absmax, &ctx, x0, x2, x1, y1, &o, &r);
    if (st != FT_OK)
        return st;
    e->speed_m_s = r.x;
    e->abs_max_m = r.fx;
    e->refined = 1;
    return FT_OK;
}

/* The speed peaks of load frequency jf over the speeds in ascending order ord. */
static ft_status speed_peaks(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res,
                             size_t *cap, const size_t *ord, size_t jf, double complex *W)
{
    const size_t ns = pl->n_speeds, nf = pl->n_freq;
    const double f = pl->freqs[jf];
    ft_status st = FT_OK;
    for (size_t q = 1; q + 1 < ns && st == FT_OK; q++) {
        const ft_moving_periodic_point *a = &res->points[ord[q - 1] * nf + jf];
        const ft_moving_periodic_point *b = &res->points[ord[q] * nf + jf];
        const ft_moving_periodic_point *c = &res->points[ord[q + 1] * nf + jf];
        if (!(b->abs_max_m > a->abs_max_m && b->abs_max_m >= c->abs_max_m))
            continue;
        if (!(a->speed_m_s < b->speed_m_s && b->speed_m_s < c->speed_m_s))
            continue;
        ft_moving_periodic_resonance e;
        st = speed_peak(pl, f, a, b, c, W, &e);
        if (st == FT_OK)
            st = mp_add_res(res, cap, &e);
    }
    return st;
}

/* The pinned-pinned speeds of load frequency f inside [vmin, vmax]. */
static ft_status pinned_pinned(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res,
                               size_t *cap, double f, double vmin, double vmax)
{
    size_t npp = 0;
    ft_moving_periodic_pinned_pinned_speeds(&pl->cell, f, vmin, vmax, (int)pl->N, NULL, 0, &npp);
    if (npp == 0)
        return FT_OK;
    ft_moving_periodic_resonance *pp = malloc(npp * sizeof *pp);
    if (!pp)
        return FT_ERR_NOMEM;
    size_t n2;
    ft_moving_periodic_pinned_pinned_speeds(&pl->cell, f, vmin, vmax, (int)pl->N, pp, npp, &n2);
    ft_status st = FT_OK;
    for (size_t i = 0; i < npp && st == FT_OK; i++)
        st = mp_add_res(res, cap, &pp[i]);
    free(pp);
    return st;
}

/* The critical speed of the equivalent continuous track: the static support stiffness smeared
 * over the period (none with a rigid support). */
static ft_status continuous_critical(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res,
                                     size_t *cap)
{
    double c = 0.0;
    for (size_t b = 0; b < pl->nb; b++)
        if (pl->body[b].rigid)
            return FT_OK;
    double complex *K = calloc(4 * (pl->nb ? pl->nb : 1), sizeof *K);
    if (!K)
        return FT_ERR_NOMEM;
    if (ft__mp_bodies_stiffness(pl, 0.0, 0.0, K) == 0)
        for (size_t b = 0; b < pl->nb; b++)
            for (int i = 0; i < pl->body[b].nf; i++)
                for (int j = 0; j < pl->body[b].nf; j++)
                    c += creal(K[4 * b + 2 * (size_t)i + (size_t)j]);
    free(K);
    if (!(c > 0.0))
        return FT_OK;
    ft_spring fnd = {c / pl->P, 0.0, 0.0};
    ft_rail rail = pl->cell.rail;
    ft_moving_critical_speed cs[16];
    size_t ncs = 0;
    if (ft_moving_continuous_critical_speeds(&rail, &fnd, cs, 16, &ncs) != FT_OK || ncs == 0)
        return FT_OK;
    ft_moving_periodic_resonance e;
    memset(&e, 0, sizeof e);
    e.kind = FT_MP_RES_CONTINUOUS;
    e.speed_m_s = cs[0].speed_m_s;
    e.f_hz = 0.0;
    return mp_add_res(res, cap, &e);
}

ft_status ft__mp_resonances(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res)
{
    size_t cap = 0;
    const size_t ns = pl->n_speeds;
    size_t *ord = malloc(ns * sizeof *ord);
    double complex *W = malloc(pl->nc * sizeof *W);
    if (!ord || !W) {
        free(ord);
        free(W);
        return FT_ERR_NOMEM;
    }
    for (size_t i = 0; i < ns; i++)
        ord[i] = i;
    ft__sort_stable(ord, ns, sizeof *ord, speed_index_before, pl->speeds);
    double vmin = INFINITY, vmax = -INFINITY;
    for (size_t i = 0; i < ns; i++) {
        vmin = fmin(vmin, pl->speeds[i]);
        vmax = fmax(vmax, pl->speeds[i]);
    }
    ft_status st = FT_OK;
    for (size_t jf = 0; jf < pl->n_freq && st == FT_OK; jf++) {
        st = speed_peaks(pl, res, &cap, ord, jf, W);
        if (st == FT_OK)
            st = pinned_pinned(pl, res, &cap, pl->freqs[jf], vmin, vmax);
    }
    if (st == FT_OK && !pl->continuous)
        st = continuous_critical(pl, res, &cap);
    free(ord);
    free(W);
    if (st == FT_OK && res->n_resonances > 1)
        qsort(res->resonances, res->n_resonances, sizeof *res->resonances, mp_cmp_res);
    return st;
}
