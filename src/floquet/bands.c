/* The band analysis: frequency sweep, band edges by bracketing and bisection on the undamped
 * model, pinned-pinned frequencies (docs/theory-bands.md). */
#include "floqtrack/bands.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floquet.h"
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
    if (st != FT_OK) {
        ft__publish(st, p ? p->errmsg : NULL);
        ft_bands_plan_destroy(p);
        p = NULL;
    }
    *out = p;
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
    if (!r)
        return;
    free(r->f_hz);
    free(r->mu);
    free(r->decay_db_per_m);
    free(r->bands);
    free(r->pinned_pinned);
    memset(r, 0, sizeof *r);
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

static ft_status n_propagating(bands_worker *bw, double f, int *np)
{
    ft_bloch_wave w[2];
    ft_status st = solve_at(bw, f, 1, w);
    if (st != FT_OK)
        return st;
    *np = 0;
    for (size_t i = 0; i < ft_floquet_wave_count(bw->fq); i++)
        *np += w[i].propagating;
    return FT_OK;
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

typedef struct edge_list {
    size_t n, cap;
    double *f;
} edge_list;

static int push_edge(edge_list *e, double f)
{
    if (e->n == e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 16;
        double *nf = realloc(e->f, cap * sizeof *nf);
        if (!nf)
            return -1;
        e->f = nf;
        e->cap = cap;
    }
    e->f[e->n++] = f;
    return 0;
}

/* The side of a band edge f lies on (ft__bisect): 1 where it passes as the bracket's lower end
 * does (pa), 0 where not, -1 on a solver error (kept in st). */
typedef struct edge_side {
    bands_worker *bw;
    int pa;
    ft_status st;
} edge_side;

static int edge_side_at(void *ctx, double f)
{
    edge_side *c = ctx;
    int nm;
    c->st = n_propagating(c->bw, f, &nm);
    if (c->st != FT_OK)
        return -1;
    return (nm > 0) == c->pa;
}

/* Find every pass/stop transition in (a, b), given whether a and b pass. */
static ft_status bisect_edges(const ft_bands_plan *p, bands_worker *bw, double a, int pa, double b,
                              int pb, edge_list *e)
{
    while (pa != pb) {
        double lo = a, hi = b;
        edge_side c = {bw, pa, FT_OK};
        if (ft__bisect(edge_side_at, &c, &lo, &hi, p->req.edge_rel_tol, INT_MAX) < 0)
            return c.st;
        if (push_edge(e, 0.5 * (lo + hi)) != 0) {
            snprintf(bw->errmsg, sizeof bw->errmsg, "bands: out of memory");
            return FT_ERR_NOMEM;
        }
        /* continue past this edge: hi has the other state */
        a = hi;
        int na;
        ft_status st = n_propagating(bw, a, &na);
        if (st != FT_OK)
            return st;
        pa = na > 0;
    }
    return FT_OK;
}

/* The edge search on the plan's threads: the pass/stop state at every point of the scan grid,
 * then the bisection of every bracket on its own (each edge list is its bracket's), then the
 * band centres. Every step is the one a single thread takes, so the edges are too. */
typedef struct edge_scan {
    ft_bands_plan *p;
    double f0, f1;
    size_t ns;
    int *pass;           /* ns + 1 scan points                                  */
    size_t *bracket;     /* scan index i of each transition between i - 1 and i */
    edge_list *edges;    /* one per bracket                                     */
    ft_band *bands;
} edge_scan;

static double scan_f(const edge_scan *s, size_t i)
{
    return s->f0 + (s->f1 - s->f0) * (double)i / (double)s->ns;
}

static int scan_point(void *ctx, size_t i, int worker)
{
    edge_scan *s = ctx;
    int np = 0;
    const ft_status st = n_propagating(&s->p->w[worker], scan_f(s, i), &np);
    s->pass[i] = np > 0;
    return (int)st;
}

static int bracket_edges(void *ctx, size_t k, int worker)
{
    edge_scan *s = ctx;
    const size_t i = s->bracket[k];
    return (int)bisect_edges(s->p, &s->p->w[worker], scan_f(s, i - 1), s->pass[i - 1],
                             scan_f(s, i), s->pass[i], &s->edges[k]);
}

/* the largest number of propagating waves at a band's centre */
static int band_centre(void *ctx, size_t k, int worker)
{
    edge_scan *s = ctx;
    ft_band *b = &s->bands[k];
    return (int)n_propagating(&s->p->w[worker], 0.5 * (b->f_lo_hz + b->f_hi_hz),
                              &b->n_propagating);
}

static ft_status find_bands(ft_bands_plan *p, ft_bands_result *r)
{
    edge_scan s = {.p = p, .f0 = p->req.f_min, .f1 = p->req.f_max, .ns = p->req.edge_scan_points};
    size_t nb = 0, n_edges = 0;
    ft_status st = FT_ERR_NOMEM;
    s.pass = malloc((s.ns + 1) * sizeof *s.pass);
    s.bracket = malloc((s.ns + 1) * sizeof *s.bracket);
    if (!s.pass || !s.bracket)
        goto done;
    st = sweep(p, s.ns + 1, scan_point, &s);
    if (st != FT_OK)
        goto done;
    for (size_t i = 1; i <= s.ns; i++)
        if (s.pass[i] != s.pass[i - 1])
            s.bracket[nb++] = i;
    st = FT_ERR_NOMEM;
    s.edges = calloc(nb ? nb : 1, sizeof *s.edges);
    if (!s.edges)
        goto done;
    st = sweep(p, nb, bracket_edges, &s);
    if (st != FT_OK)
        goto done;
    for (size_t k = 0; k < nb; k++)
        n_edges += s.edges[k].n;
    r->n_bands = n_edges + 1;
    r->bands = calloc(r->n_bands, sizeof *r->bands);
    st = FT_ERR_NOMEM;
    if (!r->bands)
        goto done;
    const int first = s.pass[0];
    for (size_t k = 0, j = 0; k < nb; k++)
        for (size_t e = 0; e < s.edges[k].n; e++, j++) {
            r->bands[j].f_hi_hz = s.edges[k].f[e];
            r->bands[j + 1].f_lo_hz = s.edges[k].f[e];
        }
    for (size_t k = 0; k < r->n_bands; k++) {
        ft_band *b = &r->bands[k];
        if (k == 0)
            b->f_lo_hz = s.f0;
        if (k == n_edges)
            b->f_hi_hz = s.f1;
        b->kind = ((k % 2 == 0) == (first != 0)) ? FT_BAND_PASS : FT_BAND_STOP;
    }
    s.bands = r->bands;
    st = sweep(p, r->n_bands, band_centre, &s);
done:
    if (st == FT_ERR_NOMEM && !p->errmsg[0])
        snprintf(p->errmsg, sizeof p->errmsg, "bands: out of memory");
    for (size_t k = 0; s.edges && k < nb; k++)
        free(s.edges[k].f);
    free(s.edges);
    free(s.bracket);
    free(s.pass);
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
