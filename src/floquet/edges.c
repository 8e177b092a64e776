/* Passing and stopping bands of the undamped cell (docs/theory-bands.md, "Passing and
 * stopping bands, band edges"): every band edge in a frequency range, whatever the scan.
 *
 * A band edge is a frequency where the number of propagating waves changes between none and
 * some. Two kinds exist: a wave's z = 2 cosh mu reaching +2 or -2 (a natural frequency of the
 * cell with periodic or anti-periodic ends), and the two roots z of the Bloch quadratic
 * meeting inside (-2, 2) and leaving the real axis as a complex pair. The first kind is
 * counted exactly (count.c): N0(f), Npi(f), the natural frequencies below f with periodic and
 * anti-periodic ends, so a scan interval that holds more than one of them is split until each
 * piece holds at most one, however close two of them are (a stopping band of any width above
 * the edge tolerance between two passing bands that nearly touch). The second kind, where the
 * scan sees no change, is found by following the scaled discriminant of the quadratic
 * (ft__pair_dhat) between scan points: every local minimum on the scan is refined (Brent), and
 * resolved on both sides if it goes below zero by more than its round-off; a shallow one, within
 * reach of the double round-off, is refined, judged and resolved with the quadratic formed in
 * binary128 where the set has it (the one-rail cell: cell_quad.c). Its floor and accuracy are
 * in docs/theory-bands.md. A line of four roots (the two-rail track of all eight
 * waves, docs/theory-two-rail.md, "Band edges by count") also follows each pair of roots on its
 * own, and probes every count change in a passing stretch for a band bounded by it and a
 * complex edge.
 *
 * The number of propagating wave pairs is taken from the counts where they decide it: each
 * propagating wave changes N_theta(f) by one as theta runs from 0 to pi, so N0 - Npi has the
 * parity of their number; |N0 - Npi| = 1 (2) means one (two) propagate. Only N0 = Npi leaves
 * 0 or 2 open, which the root farther from the boundary |z| = 2 decides (both roots are then
 * inside or both outside). A wave whose z lies within round-off of +-2, in a band 1e-9 wide,
 * is thus never misjudged. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floquet/edges.h"
#include "floquet/floquet_internal.h"
#include "util/extremum.h"
#include "util/parallel.h"
#include "util/util.h"

/* One evaluated frequency (edges.h); for the one-rail cell dhat = ft__pair_dhat(z1, z2),
 * FT__DHAT_NONE when a root is beyond the range of doubles. */
typedef ft__edge_pt pt;

typedef struct edge {
    double f;
    int pass_above;
} edge;

typedef struct finder {
    ft__edge_eval eval_fn;
    void *ctx;
    double tol;
    int gaps;       /* ft__edges_find's gaps: 2 probes the count changes (count_edge_probe) */
    int precise;    /* evaluate in extended precision where the set can (refine_dip)       */
    edge *e;
    size_t n_e, cap_e;
} finder;

/* The one-rail cell's evaluation context. */
typedef struct cell_ctx {
    ft_floquet *fq;
    char *err;
    size_t errlen;
} cell_ctx;

static int robust_np(size_t nw, const ft_bloch_wave *w, const long n[2])
{
    const long d = labs(n[0] - n[1]);
    if (nw == 1)
        return d >= 1;
    if (d == 1)
        return 1;
    if (d >= 2)
        return 2;
    /* none or both propagate: the root farther from |z| = 2 decides */
    if (w[0].propagating == w[1].propagating)
        return w[0].propagating ? 2 : 0;
    const double m0 = isfinite(cabs(w[0].z)) ? fabs(cabs(w[0].z) - 2.0) : INFINITY;
    const double m1 = isfinite(cabs(w[1].z)) ? fabs(cabs(w[1].z) - 2.0) : INFINITY;
    return (m0 >= m1 ? w[0].propagating : w[1].propagating) ? 2 : 0;
}

/* The binary128 dhat, zstar and np at omega (ft__floquet_pair_quad: the quadratic formed in
 * binary128 from the solve's own S, the undamped condensation at this omega), on the cut the
 * double solve used (ft__floquet_cut: the other one near a pole of this one); the counts stay
 * the double solve's (exact integers). p is left as it is where that path declines. */
static void precise_pair(ft_floquet *fq, double omega, pt *p)
{
    ft_floquet *cut = ft__floquet_cut(fq);
    ft_bloch_wave w[2];
    double complex z[2];
    int real_pair;
    double dhat, zstar;
    if (ft__floquet_pair_quad(cut, omega, &dhat, &zstar, z, &real_pair) != 0)
        return;
    p->dhat = dhat;
    p->zstar = zstar;
    for (int k = 0; k < 2; k++) {
        w[k].z = z[k];
        w[k].propagating = real_pair && fabs(creal(z[k])) <= 2.0;
    }
    p->np = robust_np(2, w, p->n);
    p->precise = FT__EDGE_PRECISE;
}

/* Evaluate at f; a frequency on a singular point of the condensation (a natural frequency of
 * a piece of the model) is moved by a relative 1e-13, far below any tolerance. */
static ft_status cell_eval(void *ctx, double f, pt *p)
{
    cell_ctx *c = ctx;
    const int ask = p->precise == FT__EDGE_ASK_PRECISE;
    ft_bloch_wave w[2];
    double omega = 2.0 * M_PI * f;
    ft_status st = ft__floquet_solve_count(c->fq, omega, w, p->n);
    if (st == FT_ERR_NUMERIC) {
        omega = 2.0 * M_PI * f * (1.0 + 1e-13);
        st = ft__floquet_solve_count(c->fq, omega, w, p->n);
    }
    if (st != FT_OK) {
        snprintf(c->err, c->errlen, "at %.9g Hz: %s", f, ft_floquet_errmsg(c->fq));
        return st;
    }
    const size_t nw = ft_floquet_wave_count(c->fq);
    p->f = f;
    p->np = robust_np(nw, w, p->n);
    p->dhat = FT__DHAT_NONE;
    p->zstar = 0.0;
    p->n_pair = 0;
    p->precise = 0;
    if (nw == 2 && isfinite(cabs(w[0].z)) && isfinite(cabs(w[1].z)))
        p->dhat = ft__pair_dhat(w[0].z, w[1].z, &p->zstar);
    if (ask && nw == 2)
        precise_pair(c->fq, omega, p);
    return FT_OK;
}

static ft_status eval(finder *F, double f, pt *p)
{
    p->precise = F->precise ? FT__EDGE_ASK_PRECISE : 0;
    return F->eval_fn(F->ctx, f, p);
}

static ft_status push_edge(finder *F, double f, int pass_above)
{
    edge *e = ft__reserve_one(F->e, F->n_e, &F->cap_e, sizeof *e, 16);
    if (!e)
        return FT_ERR_NOMEM;
    F->e = e;
    F->e[F->n_e++] = (edge){f, pass_above};
    return FT_OK;
}

/* The side of a band edge f lies on (ft__bisect): 1 where it passes as the bracket's lower end
 * does, 0 where not, -1 on a solver error (kept in st). */
typedef struct side_ctx {
    finder *F;
    int pa;
    ft_status st;
} side_ctx;

static int side_at(void *ctx, double f)
{
    side_ctx *c = ctx;
    pt p;
    c->st = eval(c->F, f, &p);
    if (c->st != FT_OK)
        return -1;
    return (p.np > 0) == c->pa;
}

/* Every pass/stop transition in (a, b), given the states at both ends: the first from a by
 * bisection, then on from the far side of it. */
static ft_status bisect_edges(finder *F, pt a, const pt *b)
{
    while ((a.np > 0) != (b->np > 0)) {
        double lo = a.f, hi = b->f;
        side_ctx c = {F, a.np > 0, FT_OK};
        if (ft__bisect(side_at, &c, &lo, &hi, F->tol, 10000) < 0)
            return c.st;
        ft_status st = push_edge(F, 0.5 * (lo + hi), !(a.np > 0));
        if (st == FT_OK)
            st = eval(F, hi, &a);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

static ft_status resolve(finder *F, const pt *a, const pt *b);

/* A line of more than two waves (gaps == 2): (a, b) holds one natural frequency with periodic
 * or anti-periodic ends (a root z crossing +-2) and has the same state at both ends. The state
 * may still change twice inside: the wave that crosses is the only one that propagates on one
 * side of the crossing, and on that side two other roots meet inside (-2, 2) (a complex pair
 * reaching or leaving the real axis), which no count sees: a stopping band bounded by a count
 * edge and a complex edge (the v-shaped track's 2282.44-2282.75 Hz). Its count edge is found
 * by bisection on the counts, to the edge tolerance; the bracket's upper end is then inside
 * any such band above it wider than the tolerance, and its lower end inside one below it, so
 * every point of the bisection is also tested for the other state, and the first one found in
 * it splits (a, b) into two intervals whose ends differ, resolved as any. With the same state
 * throughout, the bisection costs the search only. */
static ft_status count_edge_probe(finder *F, const pt *a, const pt *b)
{
    const long top = b->n[0] + b->n[1];
    pt lo = *a, hi = *b;
    while (hi.f - lo.f > F->tol * fabs(hi.f)) {
        pt mid;
        ft_status st = eval(F, 0.5 * (lo.f + hi.f), &mid);
        if (st != FT_OK)
            return st;
        if ((mid.np > 0) != (a->np > 0)) {
            st = resolve(F, a, &mid);
            return st == FT_OK ? resolve(F, &mid, b) : st;
        }
        if (mid.n[0] + mid.n[1] < top)
            lo = mid;
        else
            hi = mid;
    }
    return FT_OK;
}

/* The interval (a, b): split while it holds two or more natural frequencies with periodic or
 * anti-periodic ends, then bisect what changes state. */
static ft_status resolve(finder *F, const pt *a, const pt *b)
{
    long m = (b->n[0] - a->n[0]) + (b->n[1] - a->n[1]);
    if (m < 0)
        m = 2; /* counts that decrease (round-off at a singular point): look closer */
    if (m <= 1 || b->f - a->f <= F->tol * fabs(b->f)) {
        if ((a->np > 0) != (b->np > 0))
            return bisect_edges(F, *a, b);
        return F->gaps == 2 && m == 1 ? count_edge_probe(F, a, b) : FT_OK;
    }
    pt mid;
    ft_status st = eval(F, 0.5 * (a->f + b->f), &mid);
    if (st == FT_OK)
        st = resolve(F, a, &mid);
    if (st == FT_OK)
        st = resolve(F, &mid, b);
    return st;
}

/* The dhat of the listed pair of p whose meeting point is nearest zs (a line of more than two
 * waves: the same pair of roots from one frequency to the next, as long as the pairs' meeting
 * points stay apart), FT__DHAT_NONE if p lists none. */
static double pair_near(const pt *p, double zs)
{
    double d = FT__DHAT_NONE, best = INFINITY;
    for (int k = 0; k < p->n_pair; k++)
        if (fabs(p->pair_zstar[k] - zs) < best) {
            best = fabs(p->pair_zstar[k] - zs);
            d = p->pair_dhat[k];
        }
    return d;
}

/* The normalised discriminant at f, for the extremum search: the point's (follow = 0) or that
 * of the pair nearest zs (follow = 1). */
typedef struct dhat_ctx {
    finder *F;
    pt last;
    int follow;
    double zs;
} dhat_ctx;

static ft_status dhat_at(void *ctx, double f, double *v)
{
    dhat_ctx *c = ctx;
    const ft_status st = eval(c->F, f, &c->last);
    *v = c->follow ? pair_near(&c->last, c->zs) : c->last.dhat;
    return st;
}

/* The round-off of dhat and the two-sided rule (docs/theory-bands.md). In doubles dhat carries
 * about 1e-13 (some 100 ulp of the quadratic's coefficients formed from S); with the quadratic
 * formed in binary128 from the same double S (cell_quad.c) ~4e-23 .. 5e-21 (measured: the
 * second differences of dhat over 40 consecutive doubles of omega, pads scaled by 3e-6, scatter
 * by 8e-22, 4e-23 and 3e-22 rms at the classic cell's 5608, 7724 and 9727.5 Hz, 2e-23, 4e-22 and
 * 4e-21 on two classic supports). A refined minimum below DIP_REACH may hide a band under the
 * double round-off and is refined again in binary128 where the set has it (q = 1); a minimum
 * above -dip_shallow[q] (10^4 round-offs in doubles, 2000 and more in binary128) is a band only
 * where dhat is also negative at the offsets dip_step[q] j of f, j = +-1 .. 3, on both sides (a
 * pair that only passes close by can go below zero at single points). In doubles the smooth
 * part there differs from the minimum by (3e-12 f)^2 dhat''/2 only, ~1e-20 (dhat'' f^2 up to
 * ~3e3), far below the dips it judges. In binary128 the offsets are 1e-11 of f: there the
 * smooth rise of a pair that only passes close by, (1e-11 f)^2 dhat''/2, is twice the
 * round-off or more at j = 1 and 18 times or more at j = 3 (5e-22 at the flattest measured pass,
 * dhat'' f^2 = 11, the classic cell's 9727.5 Hz; 1e-20 at the two supports', 205), which 1e-12
 * would not be; a band keeps its minimum's sign at 3e-11 of f if it is wider than 6e-11 of f
 * (dhat'' f^2 up to 3e3: the 7724 Hz meeting of two supports). */
#define DIP_REACH 1e-11
static const double dip_shallow[2] = {1e-9, 1e-17}, dip_step[2] = {1e-12, 1e-11};

/* The minimum r of a shallow dip again, in binary128 (over the same bracket, from r->x): sets
 * F->precise and *q = 1 if the set evaluates so, else leaves r and *q = 0. */
static ft_status precise_dip(finder *F, const pt *p0, const pt *p2, dhat_ctx *c,
                             ft__extremum_result *r, int *q)
{
    double v;
    F->precise = 1;
    ft_status st = dhat_at(c, r->x, &v);
    *q = st == FT_OK && c->last.precise == FT__EDGE_PRECISE;
    F->precise = *q != 0;
    if (!*q)
        return st;
    const ft__extremum_opts o = {.sign = -1, .rel_tol = 1e-13, .max_eval = 100};
    return ft__extremum(dhat_at, c, p0->f, p2->f, r->x, v, &o, r);
}

/* A local minimum v1 > 0 at p1 of the discriminant c follows, refined (Brent) over the two
 * steps around it; below zero the roots have left the real axis between the scan points: a
 * narrow complex stopping band, whose two sides are resolved as scan intervals (a root may also
 * cross +-2 beside it within the same steps). A minimum that stays above zero (the roots pass
 * close by) costs the search only. A shallow one (within reach of the round-off) is refined and
 * judged in binary128 where the set has it, and its band's sides are then resolved with every
 * evaluation in binary128 too (the double state is noise there); the ordinary scan and the
 * deeper dips keep doubles. */
static ft_status refine_dip(finder *F, const pt *p0, const pt *p1, const pt *p2, dhat_ctx *c,
                            double v1)
{
    const ft__extremum_opts o = {.sign = -1, .rel_tol = 1e-13, .max_eval = 100};
    ft__extremum_result r;
    ft_status st = ft__extremum(dhat_at, c, p0->f, p2->f, p1->f, v1, &o, &r);
    if (st != FT_OK || !(r.fx < DIP_REACH))
        return st;
    int q = 0;
    if (r.fx > -dip_shallow[0] && (st = precise_dip(F, p0, p2, c, &r, &q)) != FT_OK)
        goto done;
    if (!(r.fx < 0.0))
        goto done;
    /* A dip within the round-off can go below zero at single points: a shallow one is a band
     * only where dhat is negative on both sides of the minimum as well (a deeper one is a
     * band; its pair may even leave the two-rail candidates there). */
    for (int j = -3; j <= 3 && r.fx > -dip_shallow[q]; j++) {
        double v = r.fx;
        if (j != 0 && (st = dhat_at(c, r.x * (1.0 + dip_step[q] * j), &v)) != FT_OK)
            goto done;
        if (!(v < 0.0))
            goto done;
    }
    pt m;
    st = eval(F, r.x, &m);
    if (st == FT_OK)
        st = resolve(F, p0, &m);
    if (st == FT_OK)
        st = resolve(F, &m, p2);
done:
    F->precise = 0;
    return st;
}

/* Three consecutive scan points whose middle one passes with both roots real inside (-2, 2):
 * where the roots come closest (a local minimum of dhat on the scan, any depth: a pair that
 * meets and parts between two scan points leaves one, since dhat is smooth there), refine_dip.
 * A line of more than two waves (gaps == 2) also follows each listed pair of p1 on its own
 * (pair_near): the closest pair of one point need not be that of the next (the v-shaped
 * track's 300.2-306.1 Hz band between scan points 288.3, 297.3 and 306.3 Hz at 333 points:
 * three roots propagate at 288.3 Hz, two of them closer than the pair that meets), so the
 * point's dhat may have no minimum where a pair's has. The pair the point's dhat followed
 * already is not followed again. */
static ft_status complex_gap(finder *F, const pt *p0, const pt *p1, const pt *p2)
{
    if (p1->np < 2)
        return FT_OK;
    const int at_min = p1->dhat > 0.0 && p1->dhat <= p0->dhat && p1->dhat <= p2->dhat
                       && fabs(p1->zstar) < 2.0;
    ft_status st = FT_OK;
    if (at_min) {
        dhat_ctx c = {F, *p1, 0, 0.0};
        st = refine_dip(F, p0, p1, p2, &c, p1->dhat);
    }
    for (int k = 0; k < p1->n_pair && F->gaps == 2 && st == FT_OK; k++) {
        const double v = p1->pair_dhat[k], zs = p1->pair_zstar[k];
        if (at_min && v == p1->dhat && zs == p1->zstar)
            continue;
        if (v > 0.0 && fabs(zs) < 2.0 && v <= pair_near(p0, zs) && v <= pair_near(p2, zs)) {
            dhat_ctx c = {F, *p1, 1, zs};
            st = refine_dip(F, p0, p1, p2, &c, v);
        }
    }
    return st;
}

/* A line of more than two waves (gaps == 2): an interval whose counts change and whose ends
 * have the same state is looked at on 8 sub-steps, with the same tests: where a root crosses
 * +-2 the roots move fast (near a pole of the condensed cell, where one passes through
 * infinity), and two others may meet and part again inside the step. */
static ft_status sub_scan(finder *F, const pt *a, const pt *b)
{
    enum { NSUB = 8 };
    if (a->n[0] == b->n[0] && a->n[1] == b->n[1])
        return FT_OK;
    pt q[NSUB + 1];
    q[0] = *a;
    q[NSUB] = *b;
    ft_status st = FT_OK;
    for (int k = 1; k <= NSUB && st == FT_OK; k++) {
        if (k < NSUB)
            st = eval(F, a->f + (b->f - a->f) * (double)k / NSUB, &q[k]);
        if (st == FT_OK)
            st = resolve(F, &q[k - 1], &q[k]);
        if (st == FT_OK && k >= 2)
            st = complex_gap(F, &q[k - 2], &q[k - 1], &q[k]);
    }
    return st;
}

static int edge_before(const void *a, const void *b, void *ctx)
{
    (void)ctx;
    return ((const edge *)a)->f < ((const edge *)b)->f;
}

/* The scan on n_workers threads (ctx[k] the context of worker k: contexts of the same set,
 * built alike, give the same numbers). Phase 1 evaluates the scan points, phase 2 resolves each
 * scan interval (its splits and bisections, its sub-scan, and the complex gap that ends at it)
 * into edges of its own, in the order one thread meets them; the intervals' edges joined in scan
 * order are those a single thread pushes, in the same order, so the stable sort below gives
 * bit-identical edges on any number of threads. */
typedef struct scan {
    ft__edge_eval eval_fn;
    void *const *ctx;
    double f0, f1, tol;
    size_t n_scan;
    int gaps;
    pt *p;      /* the n_scan + 1 scan points               */
    finder *iv; /* interval i (1 .. n_scan) at iv[i - 1]    */
} scan;

/* The point's first access is a write (precise = 0, as calloc left it): the eval reads
 * precise first, and a read of a fresh calloc page maps the shared zero page, which the
 * write after it must then copy, with a TLB shootdown of the other sweep thread's core
 * (157 of them a 4001-point scan, perf: ptep_clear_flush from do_wp_page). */
static int scan_point(void *ctx, size_t i, int worker)
{
    const scan *s = ctx;
    const double f = s->f0 + (s->f1 - s->f0) * (double)i / (double)s->n_scan;
    s->p[i].precise = 0;
    return (int)s->eval_fn(s->ctx[worker], f, &s->p[i]);
}

static int scan_interval(void *ctx, size_t k, int worker)
{
    const scan *s = ctx;
    const size_t i = k + 1;
    finder *F = &s->iv[k];
    F->eval_fn = s->eval_fn;
    F->ctx = s->ctx[worker];
    F->tol = s->tol;
    F->gaps = s->gaps;
    const pt *p = s->p;
    ft_status st = resolve(F, &p[i - 1], &p[i]);
    if (st == FT_OK && s->gaps == 2 && (p[i - 1].np > 0) == (p[i].np > 0))
        st = sub_scan(F, &p[i - 1], &p[i]);
    if (st == FT_OK && i >= 2 && s->gaps)
        st = complex_gap(F, &p[i - 2], &p[i - 1], &p[i]);
    return (int)st;
}

static ft_status scan_phase(scan *s, size_t n, int n_workers, int (*body)(void *, size_t, int),
                            int *failed_worker)
{
    ft__parallel par = {.n = n, .n_threads = n_workers, .body = body, .ctx = s};
    const int v = ft__parallel_for(&par);
    if (v != 0 && failed_worker)
        *failed_worker = par.failed_worker;
    return (ft_status)v;
}

/* The intervals' edges joined in scan order, sorted, each a change of state (a transition
 * found twice is one). */
static ft_status join_edges(const scan *s, int first, double **edges, size_t *n_edges)
{
    size_t total = 0;
    for (size_t k = 0; k < s->n_scan; k++)
        total += s->iv[k].n_e;
    edge *all = malloc((total ? total : 1) * sizeof *all);
    double *out = malloc((total ? total : 1) * sizeof *out);
    if (!all || !out) {
        free(all);
        free(out);
        return FT_ERR_NOMEM;
    }
    size_t m = 0;
    for (size_t k = 0; k < s->n_scan; k++)
        for (size_t j = 0; j < s->iv[k].n_e; j++)
            all[m++] = s->iv[k].e[j];
    ft__sort_stable(all, m, sizeof *all, edge_before, NULL);
    int state = first;
    size_t n = 0;
    for (size_t k = 0; k < m; k++) {
        if (all[k].pass_above == state)
            continue;
        state = all[k].pass_above;
        /* two edges within the tolerance of each other bound no band that can be resolved:
         * the state a round-off count or root gives at a touching point (two passing bands
         * of a supercell of identical supports meet with zero width) */
        if (n > 0 && all[k].f - out[n - 1] <= 2.0 * s->tol * fabs(all[k].f))
            n--;
        else
            out[n++] = all[k].f;
    }
    free(all);
    *edges = out;
    *n_edges = n;
    return FT_OK;
}

ft_status ft__edges_find_par(ft__edge_eval eval_fn, void *const *ctx, int n_workers, double f0,
                             double f1, size_t n_scan, double rel_tol, int gaps, double **edges,
                             size_t *n_edges, int *first_pass, int *failed_worker)
{
    *edges = NULL;
    *n_edges = 0;
    if (failed_worker)
        *failed_worker = 0;
    if (n_workers < 1)
        n_workers = 1;
    if (n_scan < 1)
        n_scan = 1;
    scan s = {eval_fn, ctx, f0, f1, rel_tol, n_scan, gaps, calloc(n_scan + 1, sizeof *s.p),
              calloc(n_scan, sizeof *s.iv)};
    ft_status st = s.p && s.iv ? FT_OK : FT_ERR_NOMEM;
    if (st == FT_OK)
        st = scan_phase(&s, n_scan + 1, n_workers, scan_point, failed_worker);
    if (st == FT_OK) {
        *first_pass = s.p[0].np > 0;
        st = scan_phase(&s, n_scan, n_workers, scan_interval, failed_worker);
    }
    if (st == FT_OK)
        st = join_edges(&s, *first_pass, edges, n_edges);
    for (size_t k = 0; s.iv && k < n_scan; k++)
        free(s.iv[k].e);
    free(s.iv);
    free(s.p);
    return st;
}

ft_status ft__edges_find(ft__edge_eval eval_fn, void *ctx, double f0, double f1, size_t n_scan,
                         double rel_tol, int gaps, double **edges, size_t *n_edges,
                         int *first_pass)
{
    void *const c[1] = {ctx};
    return ft__edges_find_par(eval_fn, c, 1, f0, f1, n_scan, rel_tol, gaps, edges, n_edges,
                              first_pass, NULL);
}

ft_status ft__floquet_band_edges(ft_floquet *const *fq, int n_workers, double f0, double f1,
                                 size_t n_scan, double rel_tol, double **edges, size_t *n_edges,
                                 int *first_pass, char *err, size_t errlen)
{
    if (n_workers < 1)
        n_workers = 1;
    if (n_workers > FT__PARALLEL_MAX_THREADS)
        n_workers = FT__PARALLEL_MAX_THREADS;
    cell_ctx c[FT__PARALLEL_MAX_THREADS];
    void *cp[FT__PARALLEL_MAX_THREADS];
    char msg[FT__PARALLEL_MAX_THREADS][200];
    for (int k = 0; k < n_workers; k++) {
        msg[k][0] = '\0';
        c[k] = (cell_ctx){fq[k], msg[k], sizeof msg[k]};
        cp[k] = &c[k];
    }
    int failed = 0;
    const ft_status st =
        ft__edges_find_par(cell_eval, cp, n_workers, f0, f1, n_scan, rel_tol,
                           ft_floquet_wave_count(fq[0]) == 2, edges, n_edges, first_pass, &failed);
    if (st != FT_OK && errlen > 0)
        snprintf(err, errlen, "%s", msg[failed]);
    return st;
}

ft_status ft__floquet_n_propagating(ft_floquet *fq, double f, int *np, char *err, size_t errlen)
{
    cell_ctx c = {fq, err, errlen};
    pt p;
    p.precise = 0;
    const ft_status st = cell_eval(&c, f, &p);
    if (st == FT_OK)
        *np = p.np;
    return st;
}
