/* Adaptive vector Gauss-Kronrod quadrature (src/util/quadrature.h). */
#include "util/quadrature.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/util.h"

#define QUAD_MAX_INTERVALS 200000 /* default panel limit of one integral                   */
#define QUAD_RESUM_EVERY 512      /* bisections between exact re-sums of the error estimate */

/* Nodes and weights of the 7/15 pair (Kronrod 1965; the values of QUADPACK's qk15). */
static const double gk_xk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double gk_wk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double gk_wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

void ft__quad_gk15_rule(const double **xk, const double **wk, const double **wg)
{
    *xk = gk_xk;
    *wk = gk_wk;
    *wg = gk_wg;
}

ft_status ft__quad_ws_init(ft__quad_ws *ws, size_t nc_max)
{
    memset(ws, 0, sizeof *ws);
    const size_t n = nc_max ? nc_max : 1;
    ws->nc_max = n;
    ws->total = malloc(5 * n * sizeof *ws->total);
    if (!ws->total)
        return FT_ERR_NOMEM;
    ws->fk = ws->total + n;
    ws->fg = ws->fk + n;
    ws->f1 = ws->fg + n;
    ws->f2 = ws->f1 + n;
    return FT_OK;
}

void ft__quad_ws_free(ft__quad_ws *ws)
{
    FT__FREE_AND_ZERO(ws, ws->pan, ws->res, ws->heap, ws->total);
}

/* Room for n panels (the arrays double; on failure the old ones stay valid). */
static ft_status reserve(ft__quad_ws *ws, size_t n)
{
    if (n <= ws->cap)
        return FT_OK;
    size_t cap = ws->cap ? ws->cap : 1024;
    while (cap < n)
        cap *= 2;
    int bad = 0;
    ws->pan = ft__realloc_keep(ws->pan, cap * sizeof *ws->pan, &bad);
    ws->heap = ft__realloc_keep(ws->heap, cap * sizeof *ws->heap, &bad);
    ws->res = ft__realloc_keep(ws->res, cap * ws->nc_max * sizeof *ws->res, &bad);
    if (bad)
        return FT_ERR_NOMEM;
    ws->cap = cap;
    return FT_OK;
}

/* K15 on [a, b] for nc components into res; *err = the largest |K15 - G7| of a component. */
static ft_status gk15(ft__quad_ws *ws, ft__quad_fn fn, void *ctx, size_t nc, double a, double b,
                      double complex *res, double *err)
{
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    double complex *fK = ws->fk, *fG = ws->fg, *f1 = ws->f1, *f2 = ws->f2;
    ft_status st = fn(ctx, c, f1);
    if (st != FT_OK)
        return st;
    for (size_t i = 0; i < nc; i++) {
        fK[i] = gk_wk[7] * f1[i];
        fG[i] = gk_wg[3] * f1[i];
    }
    for (int j = 0; j < 7; j++) {
        const double dx = h * gk_xk[j];
        st = fn(ctx, c - dx, f1);
        if (st != FT_OK)
            return st;
        st = fn(ctx, c + dx, f2);
        if (st != FT_OK)
            return st;
        for (size_t i = 0; i < nc; i++) {
            const double complex sum = f1[i] + f2[i];
            fK[i] += gk_wk[j] * sum;
            if (j & 1)
                fG[i] += gk_wg[j / 2] * sum;
        }
    }
    double e = 0.0;
    for (size_t i = 0; i < nc; i++) {
        res[i] = h * fK[i];
        e = fmax(e, cabs(h * (fK[i] - fG[i])));
    }
    *err = e;
    return FT_OK;
}

static void heap_up(ft__quad_ws *ws, size_t pos)
{
    size_t *hp = ws->heap;
    while (pos > 0) {
        const size_t par = (pos - 1) / 2;
        if (ws->pan[hp[par]].err >= ws->pan[hp[pos]].err)
            break;
        const size_t t = hp[par];
        hp[par] = hp[pos];
        hp[pos] = t;
        pos = par;
    }
}

static void heap_down(ft__quad_ws *ws, size_t n, size_t pos)
{
    size_t *hp = ws->heap;
    for (;;) {
        const size_t l = 2 * pos + 1, r = l + 1;
        size_t big = pos;
        if (l < n && ws->pan[hp[l]].err > ws->pan[hp[big]].err)
            big = l;
        if (r < n && ws->pan[hp[r]].err > ws->pan[hp[big]].err)
            big = r;
        if (big == pos)
            break;
        const size_t t = hp[big];
        hp[big] = hp[pos];
        hp[pos] = t;
        pos = big;
    }
}

/* The initial panels: one K15 each, into the heap; *n panels, their sums in ws->total. */
static ft_status first_pass(ft__quad_ws *ws, ft__quad_fn fn, void *ctx, size_t nc,
                            const double *edges, size_t np, size_t *n, double *esum)
{
    for (size_t i = 0; i < nc; i++)
        ws->total[i] = 0.0;
    *esum = 0.0;
    *n = 0;
    for (size_t p = 0; p < np; p++) {
        if (!(edges[p + 1] > edges[p]))
            continue;
        const size_t k = *n;
        double e;
        ft_status st = gk15(ws, fn, ctx, nc, edges[p], edges[p + 1], ws->res + k * nc, &e);
        if (st != FT_OK)
            return st;
        ws->pan[k].a = edges[p];
        ws->pan[k].b = edges[p + 1];
        ws->pan[k].err = e;
        for (size_t i = 0; i < nc; i++)
            ws->total[i] += ws->res[k * nc + i];
        *esum += e;
        ws->heap[k] = k;
        heap_up(ws, k);
        (*n)++;
    }
    return FT_OK;
}

ft_status ft__quad_adaptive(ft__quad_ws *ws, ft__quad_fn fn, void *ctx, size_t nc,
                            const double *edges, size_t n_edges, const ft__quad_target *tg,
                            double complex *res, ft__quad_out *out)
{
    out->err = 0.0;
    out->converged = 1;
    if (n_edges < 2)
        return FT_OK;
    const size_t max_iv = tg->max_intervals ? tg->max_intervals : QUAD_MAX_INTERVALS;
    const size_t np = n_edges - 1;
    ft_status st = reserve(ws, np + 16);
    if (st != FT_OK)
        return st;
    double complex *total = ws->total;
    double esum, frozen = 0.0;
    size_t n;
    st = first_pass(ws, fn, ctx, nc, edges, np, &n, &esum);
    if (st != FT_OK)
        return st;
    size_t iter = 0;
    for (;;) {
        const double target =
            fmax(tg->rtol * cabs(total[tg->main] + res[tg->main] + tg->extra), tg->atol);
        if (esum + frozen <= target || n == 0)
            break;
        if (esum <= 0.0 || n >= max_iv) {
            out->converged = 0;
            break;
        }
        st = reserve(ws, n + 2);
        if (st != FT_OK)
            return st;
        const size_t i = ws->heap[0];
        const double a = ws->pan[i].a, b = ws->pan[i].b;
        const double mid = 0.5 * (a + b);
        if (!(mid > a && mid < b) || (b - a) <= 1e-13 * fmax(1.0, fabs(a) + fabs(b))) {
            /* cannot be split further: keep its error aside */
            frozen += ws->pan[i].err;
            esum -= ws->pan[i].err;
            ws->pan[i].err = 0.0;
            heap_down(ws, n, 0);
            continue;
        }
        double el, er;
        double complex *rl = ws->res + i * nc, *rr = ws->res + n * nc;
        for (size_t c = 0; c < nc; c++)
            total[c] -= rl[c];
        esum -= ws->pan[i].err;
        st = gk15(ws, fn, ctx, nc, a, mid, rl, &el);
        if (st != FT_OK)
            return st;
        st = gk15(ws, fn, ctx, nc, mid, b, rr, &er);
        if (st != FT_OK)
            return st;
        for (size_t c = 0; c < nc; c++)
            total[c] += rl[c] + rr[c];
        ws->pan[i].b = mid;
        ws->pan[i].err = el;
        ws->pan[n].a = mid;
        ws->pan[n].b = b;
        ws->pan[n].err = er;
        esum += el + er;
        heap_down(ws, n, 0);
        ws->heap[n] = n;
        heap_up(ws, n);
        n++;
        if (++iter % QUAD_RESUM_EVERY == 0) { /* the running sum drifts by round-off */
            esum = 0.0;
            for (size_t j = 0; j < n; j++)
                esum += ws->pan[j].err;
        }
    }
    for (size_t c = 0; c < nc; c++)
        res[c] += total[c];
    out->err = esum + frozen;
    return FT_OK;
}
