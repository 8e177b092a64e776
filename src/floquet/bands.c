/* The band analysis: frequency sweep, band edges by bracketing and bisection on the undamped
 * model, pinned-pinned frequencies (docs/theory-bands.md). */
#include "floqtrack/bands.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floquet.h"
#include "floquet/floquet_internal.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/util.h"

#define MAX_SPANS 64

/* What one thread of a sweep writes to: its own solver (ft_floquet keeps work arrays) and its
 * message. Worker 0's solver is the plan's. */
typedef struct bands_worker {
    ft_floquet *fq;
    char errmsg[256];
} bands_worker;

struct ft_bands_plan {
    ft_cell cell;
    ft_bands_request req;
    ft_floquet *fq;
    int n_workers;
    bands_worker *w;
    double *f_hz;
    size_t n_freq;
    char errmsg[256];
};

ft_status ft_bands_grid(const ft_bands_request *r, double **f_hz, size_t *n)
{
    *f_hz = NULL;
    *n = 0;
    if (!(r->f_min > 0.0) || !(r->f_max > r->f_min) || !isfinite(r->f_max))
        return FT_ERR_INVALID;
    size_t count;
    if (r->f_step > 0.0) {
        /* f_min + i f_step up to f_max, tolerating round-off in the last step */
        const double span = (r->f_max - r->f_min) / r->f_step;
        if (!(span < 1e8))
            return FT_ERR_INVALID;
        count = (size_t)floor(span + 1e-9) + 1;
    } else {
        if (r->points < 2 || r->points > 100000000)
            return FT_ERR_INVALID;
        count = r->points;
    }
    double *f = malloc(count * sizeof *f);
    if (!f)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < count; i++) {
        if (r->f_step > 0.0)
            f[i] = r->f_min + (double)i * r->f_step;
        else if (r->log_spacing)
            f[i] = r->f_min * pow(r->f_max / r->f_min, (double)i / (double)(count - 1));
        else
            f[i] = r->f_min + (r->f_max - r->f_min) * (double)i / (double)(count - 1);
    }
    if (r->f_step <= 0.0)
        f[count - 1] = r->f_max;
    *f_hz = f;
    *n = count;
    return FT_OK;
}

/* The defaults of ft_bands_request, here only (bands.h). */
#define EDGE_REL_TOL_DEFAULT 1e-12
#define EDGE_SCAN_POINTS_DEFAULT 4000

void ft_bands_request_defaults(ft_bands_request *request)
{
    memset(request, 0, sizeof *request);
    request->edge_rel_tol = EDGE_REL_TOL_DEFAULT;
    request->edge_scan_points = EDGE_SCAN_POINTS_DEFAULT;
}

static ft_status plan_create(ft_bands_plan **out, const ft_cell *cell,
                             const ft_bands_request *request)
{
    *out = NULL;
    ft_bands_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    *out = p;
    p->req = *request;
    if (p->req.edge_rel_tol <= 0.0)
        p->req.edge_rel_tol = EDGE_REL_TOL_DEFAULT;
    if (p->req.edge_scan_points == 0)
        p->req.edge_scan_points = EDGE_SCAN_POINTS_DEFAULT;
    ft_status st = ft_bands_grid(&p->req, &p->f_hz, &p->n_freq);
    if (st != FT_OK) {
        snprintf(p->errmsg, sizeof p->errmsg,
                 "bands: invalid frequency grid (f_min > 0, f_max > f_min, f_step > 0 or points >= 2)");
        return st;
    }
    st = ft_cell_copy(&p->cell, cell);
    if (st != FT_OK)
        return st;
    const ft_floquet_options fo = {.f_max_hz = p->req.f_max};
    st = ft_floquet_create(&p->fq, &p->cell, &fo);
    if (st != FT_OK) {
        snprintf(p->errmsg, sizeof p->errmsg, "%s", ft_floquet_errmsg(p->fq));
        return st;
    }
    /* one solver per thread, each built the same way from the same cell: the same numbers */
    const size_t most = p->n_freq > p->req.edge_scan_points + 1 ? p->n_freq
                                                                 : p->req.edge_scan_points + 1;
    p->n_workers = ft__parallel_workers(most, p->req.n_threads);
    p->w = calloc((size_t)p->n_workers, sizeof *p->w);
    if (!p->w)
        return FT_ERR_NOMEM;
    p->w[0].fq = p->fq;
    for (int k = 1; k < p->n_workers; k++) {
        st = ft_floquet_create(&p->w[k].fq, &p->cell, &fo);
        if (st != FT_OK) {
            snprintf(p->errmsg, sizeof p->errmsg, "%s", ft_floquet_errmsg(p->w[k].fq));
            return st;
        }
    }
    return FT_OK;
}

/* The one way to fail (status.h): NULL and the message in the thread's channel. */
ft_status ft_bands_plan_create(ft_bands_plan **out, const ft_cell *cell,
                               const ft_bands_request *request)
{
    ft_bands_plan *p = NULL;
    const ft_status st = plan_create(&p, cell, request);
    FT__FINISH_CREATE(out, st, p, ft_bands_plan_destroy);
    return st;
}

/* NULL (a plan that could not be made): the thread's last message. */
const char *ft_bands_errmsg(const ft_bands_plan *plan) { return plan ? plan->errmsg : ft_errmsg(); }

void ft_bands_plan_destroy(ft_bands_plan *plan)
{
    if (!plan)
        return;
    for (int k = 1; plan->w && k < plan->n_workers; k++)
        ft_floquet_destroy(plan->w[k].fq);
    free(plan->w);
    ft_floquet_destroy(plan->fq);
    ft_cell_free(&plan->cell);
    free(plan->f_hz);
    free(plan);
}

void ft_bands_result_free(ft_bands_result *r)
{
    FT__FREE_AND_ZERO(r, r->f_hz, r->mu, r->decay_db_per_m, r->bands, r->pinned_pinned);
}

/* Solve at f; a frequency that hits a singular point exactly (a natural frequency of the
 * cell clamped at its cut) is moved by a relative 1e-13, far below any tolerance. */
static ft_status solve_at(bands_worker *bw, double f, int undamped, ft_bloch_wave *w)
{
    ft_status st = ft_floquet_solve(bw->fq, 2.0 * M_PI * f, undamped, w);
    if (st == FT_ERR_NUMERIC)
        st = ft_floquet_solve(bw->fq, 2.0 * M_PI * f * (1.0 + 1e-13), undamped, w);
    if (st != FT_OK)
        snprintf(bw->errmsg, sizeof bw->errmsg, "bands: at %.9g Hz: %s", f,
                 ft_floquet_errmsg(bw->fq));
    return st;
}

/* A sweep of the plan's points on its workers; a failure's message (the lowest failing
 * point's, as on one thread) becomes the plan's. */
static ft_status sweep(ft_bands_plan *p, size_t n, int (*body)(void *, size_t, int), void *ctx)
{
    ft__parallel par = {.n = n, .n_threads = p->n_workers, .body = body, .ctx = ctx};
    const int v = ft__parallel_for(&par);
    if (v == 0)
        return FT_OK;
    snprintf(p->errmsg, sizeof p->errmsg, "%s", p->w[par.failed_worker].errmsg);
    return (ft_status)v;
}

/* The bands of the undamped cell (edges.c: every edge, whatever the scan), each with the
 * number of propagating wave pairs at its centre. */
static ft_status find_bands(ft_bands_plan *p, ft_bands_result *r)
{
    const double f0 = p->req.f_min, f1 = p->req.f_max;
    char msg[200] = "";
    double *e = NULL;
    size_t ne = 0;
    int first = 0;
    ft_floquet *fq[FT__PARALLEL_MAX_THREADS];
    for (int k = 0; k < p->n_workers && k < FT__PARALLEL_MAX_THREADS; k++)
        fq[k] = p->w[k].fq;
    ft_status st = ft__floquet_band_edges(fq, p->n_workers, f0, f1, p->req.edge_scan_points,
                                          p->req.edge_rel_tol, &e, &ne, &first, msg, sizeof msg);
    r->n_bands = ne + 1;
    r->bands = st == FT_OK ? calloc(r->n_bands, sizeof *r->bands) : NULL;
    if (st == FT_OK && !r->bands)
        st = FT_ERR_NOMEM;
    for (size_t k = 0; st == FT_OK && k < r->n_bands; k++) {
        ft_band *b = &r->bands[k];
        b->f_lo_hz = k == 0 ? f0 : e[k - 1];
        b->f_hi_hz = k == ne ? f1 : e[k];
        b->kind = ((k % 2 == 0) == (first != 0)) ? FT_BAND_PASS : FT_BAND_STOP;
        st = ft__floquet_n_propagating(p->fq, 0.5 * (b->f_lo_hz + b->f_hi_hz), &b->n_propagating,
                                       msg, sizeof msg);
    }
    if (st != FT_OK && msg[0])
        snprintf(p->errmsg, sizeof p->errmsg, "bands: %s", msg);
    free(e);
    return st;
}

static ft_status pinned_pinned(ft_bands_plan *p, ft_bands_result *r)
{
    double spans[MAX_SPANS];
    const size_t ns = ft_cell_span_lengths(&p->cell, spans, MAX_SPANS);
    size_t cap = 0;
    for (size_t i = 0; i < ns; i++) {
        int n = 1;
        while (n < 1000 && ft_pinned_pinned_hz(&p->cell.rail, spans[i], n + 1) <= p->req.f_max)
            n++;
        cap += (size_t)n;
    }
    r->pinned_pinned = calloc(cap ? cap : 1, sizeof *r->pinned_pinned);
    if (!r->pinned_pinned)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < ns; i++)
        for (int n = 1; n < 1000; n++) {
            const double f = ft_pinned_pinned_hz(&p->cell.rail, spans[i], n);
            if (n > 1 && f > p->req.f_max)
                break;
            ft_pinned_pinned *pp = &r->pinned_pinned[r->n_pinned_pinned++];
            pp->span_m = spans[i];
            pp->mode = n;
            pp->f_hz = f;
        }
    return FT_OK;
}

/* One frequency of the sweep: its waves in its own rows of the result. */
typedef struct solve_sweep {
    ft_bands_plan *p;
    ft_bands_result *r;
} solve_sweep;

static int solve_point(void *ctx, size_t i, int worker)
{
    solve_sweep *s = ctx;
    const ft_bands_plan *p = s->p;
    ft_bands_result *r = s->r;
    const size_t nw = r->n_waves;
    /* 20 log10(e): dB per neper */
    const double db_per_np = 20.0 / log(10.0);
    ft_bloch_wave w[2];
    const ft_status st = solve_at(&s->p->w[worker], p->f_hz[i], 0, w);
    if (st != FT_OK)
        return (int)st;
    r->f_hz[i] = p->f_hz[i];
    for (size_t k = 0; k < nw; k++) {
        r->mu[i * nw + k] = w[k].mu;
        r->decay_db_per_m[i * nw + k] = -db_per_np * creal(w[k].mu) / p->cell.period;
    }
    return 0;
}

static ft_status execute(ft_bands_plan *p, ft_bands_result *r)
{
    memset(r, 0, sizeof *r);
    p->errmsg[0] = '\0';
    const size_t nw = ft_floquet_wave_count(p->fq);
    r->period_m = p->cell.period;
    r->n_freq = p->n_freq;
    r->n_waves = nw;
    r->f_hz = malloc(p->n_freq * sizeof *r->f_hz);
    r->mu = malloc(p->n_freq * nw * sizeof *r->mu);
    r->decay_db_per_m = malloc(p->n_freq * nw * sizeof *r->decay_db_per_m);
    if (!r->f_hz || !r->mu || !r->decay_db_per_m) {
        ft_bands_result_free(r);
        return FT_ERR_NOMEM;
    }
    double t0 = ft__now_seconds();
    solve_sweep sw = {p, r};
    ft_status st = sweep(p, p->n_freq, solve_point, &sw);
    if (st != FT_OK) {
        ft_bands_result_free(r);
        return st;
    }
    r->solve_seconds = ft__now_seconds() - t0;
    t0 = ft__now_seconds();
    st = find_bands(p, r);
    if (st == FT_OK)
        st = pinned_pinned(p, r);
    r->edges_seconds = ft__now_seconds() - t0;
    if (st != FT_OK)
        ft_bands_result_free(r);
    return st;
}

ft_status ft_bands_execute(ft_bands_plan *plan, ft_bands_result *result)
{
    return ft__publish(execute(plan, result), plan->errmsg);
}
