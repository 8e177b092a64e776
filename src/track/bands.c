/* The band analysis of the two-rail track: sweep of every wave, passing and stopping bands of
 * all waves and of each family, pinned-pinned frequencies, the sleepers' own modes
 * (docs/theory-two-rail.md, "Bands"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "track/count.h"
#include "track/track_plan.h"
#include "util/util.h"

#define MAX_SPANS 64
/* the sets of waves whose bands are reported: bit s set when set s passes */
enum { SET_ALL = 0, SET_SYM = 1, SET_ANTI = 2, N_SETS = 3 };

struct ft_track_bands_plan {
    ft_track_cell cell;
    ft_bands_request req;
    ft_track_floquet *fq;
    ft__tr_counter *cnt;
    double *f_hz;
    size_t n_freq;
    char errmsg[256];
};

/* A list of n items of `size` bytes grown (doubling) to hold one more: the list, or NULL out of
 * memory (the old list is then still the caller's). */
static void *grow(void *list, size_t *cap, size_t n, size_t size)
{
    if (n < *cap)
        return list;
    const size_t c = *cap ? 2 * *cap : 16;
    void *q = realloc(list, c * size);
    if (q)
        *cap = c;
    return q;
}

static ft_status plan_create(ft_track_bands_plan **out, const ft_track_cell *cell,
                             const ft_bands_request *request, char *err, size_t errlen)
{
    *out = NULL;
    ft_track_bands_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    p->req = *request;
    p->req.edge_rel_tol = request->edge_rel_tol > 0.0 ? request->edge_rel_tol : 1e-12;
    p->req.edge_scan_points = request->edge_scan_points ? request->edge_scan_points : 4000;
    ft_status st = ft_bands_grid(&p->req, &p->f_hz, &p->n_freq);
    if (st != FT_OK)
        snprintf(err, errlen, "bands: invalid frequency grid (f_min > 0, f_max > f_min, "
                 "f_step > 0 or points >= 2)");
    else if ((st = ft_track_cell_copy(&p->cell, cell)) != FT_OK)
        snprintf(err, errlen, "bands: out of memory");
    if (st == FT_OK) {
        const ft_track_floquet_options fo = {.f_max_hz = p->req.f_max};
        st = ft_track_floquet_create(&p->fq, &p->cell, &fo, err, errlen);
    }
    if (st == FT_OK)
        st = ft__tr_counter_create(&p->cnt, p->fq, err, errlen);
    if (st == FT_OK)
        *out = p;
    else
        ft_track_bands_plan_destroy(p);
    return st;
}

ft_status ft_track_bands_plan_create(ft_track_bands_plan **out, const ft_track_cell *cell,
                                     const ft_bands_request *request, char *err, size_t errlen)
{
    char msg[512] = "";
    return ft__tr_publish(plan_create(out, cell, request, msg, sizeof msg), msg, err, errlen);
}

void ft_track_bands_plan_destroy(ft_track_bands_plan *p)
{
    if (!p)
        return;
    ft__tr_counter_destroy(p->cnt);
    ft_track_floquet_destroy(p->fq);
    ft_track_cell_free(&p->cell);
    TR_FREE_ALL(p->f_hz, p);
}

void ft_track_bands_result_free(ft_track_bands_result *r)
{
    if (!r)
        return;
    TR_FREE_ALL(r->f_hz, r->mu, r->decay_db_per_m, r->family, r->bands[0], r->bands[1],
                r->bands[2], r->pinned_pinned, r->sleeper_modes);
    memset(r, 0, sizeof *r);
}

/* The waves at f; exactly on a singular point (a natural frequency of the cell held at its cut
 * or of a sleeper held at its fasteners) the frequency moves by a relative 1e-13. */
static ft_status waves_at(ft_track_bands_plan *p, double f, int undamped, ft_track_wave *w)
{
    for (int attempt = 0; attempt < 2; attempt++) {
        const double omega = 2.0 * M_PI * f * (attempt ? 1.0 + 1e-13 : 1.0);
        const ft_status st = ft_track_floquet_solve(p->fq, omega, undamped, w);
        if (st == FT_OK)
            return FT_OK;
        if (st != FT_ERR_NUMERIC || attempt) {
            snprintf(p->errmsg, sizeof p->errmsg, "bands: at %.9g Hz: %s", f,
                     ft_track_floquet_errmsg(p->fq));
            return st;
        }
    }
    return FT_ERR_NUMERIC;
}

typedef struct edges {
    size_t n;
    double *f;
} edges;

/* The propagating waves of every set at f, by the counts (count.c): line 0 is the symmetric
 * family of a split cell, line 1 the antisymmetric; one line holds all the waves otherwise. */
static ft_status set_counts(ft_track_bands_plan *p, double f, int count[N_SETS])
{
    char e[200];
    int np[2] = {0, 0};
    for (int l = 0; l < p->fq->n_lines; l++) {
        const ft_status st = ft__tr_count_np(p->cnt, l, f, &np[l], e, sizeof e);
        if (st != FT_OK) {
            snprintf(p->errmsg, sizeof p->errmsg, "bands: %s", e);
            return st;
        }
    }
    count[SET_SYM] = np[0];
    count[SET_ANTI] = np[1];
    count[SET_ALL] = np[0] + np[1];
    return FT_OK;
}

/* The bands of a set from its edges: consecutive, alternating, covering [f_min, f_max]. */
static ft_status bands_of(ft_track_bands_plan *p, int s, int first, const edges *e,
                          ft_track_bands_result *r)
{
    const size_t n = e->n + 1;
    ft_band *b = calloc(n, sizeof *b);
    if (!b)
        return FT_ERR_NOMEM;
    r->bands[s] = b;
    r->n_bands[s] = n;
    for (size_t k = 0; k < n; k++) {
        b[k].f_lo_hz = k ? e->f[k - 1] : p->req.f_min;
        b[k].f_hi_hz = k < e->n ? e->f[k] : p->req.f_max;
        b[k].kind = (k % 2 == 0) == (first != 0) ? FT_BAND_PASS : FT_BAND_STOP;
        /* the number of propagating waves of the set at the band's centre */
        int count[N_SETS];
        const ft_status st = set_counts(p, 0.5 * (b[k].f_lo_hz + b[k].f_hi_hz), count);
        if (st != FT_OK)
            return st;
        b[k].n_propagating = count[s];
    }
    return FT_OK;
}

/* The edges of the union of two sets' passing bands (where either passes): the changes of
 * (a or b) as their edges are passed in order; two within the tolerance of each other bound no
 * band (as the finder's own edges, edges.c). */
static ft_status union_edges(const edges *a, int fa, const edges *b, int fb, double tol,
                             edges *u)
{
    u->f = malloc((a->n + b->n + 1) * sizeof *u->f);
    if (!u->f)
        return FT_ERR_NOMEM;
    u->n = 0;
    int sa = fa, sb = fb, su = fa || fb;
    for (size_t i = 0, j = 0; i < a->n || j < b->n;) {
        const int from_a = j == b->n || (i < a->n && a->f[i] <= b->f[j]);
        const double f = from_a ? a->f[i++] : b->f[j++];
        if (from_a)
            sa = !sa;
        else
            sb = !sb;
        if ((sa || sb) == su)
            continue;
        su = sa || sb;
        if (u->n > 0 && f - u->f[u->n - 1] <= 2.0 * tol * fabs(f))
            u->n--;
        else
            u->f[u->n++] = f;
    }
    return FT_OK;
}

/* Every band edge of every set, by the counts of each line (count.c, the finder of
 * src/floquet/edges.c): none missed whatever the scan. */
static ft_status find_bands(ft_track_bands_plan *p, ft_track_bands_result *r)
{
    const int nl = p->fq->n_lines;
    edges e[N_SETS];
    memset(e, 0, sizeof e);
    int first[N_SETS] = {0, 0, 0};
    char msg[200] = "out of memory";
    ft_status st = FT_OK;
    /* a split cell: lines 0, 1 are the sets SYM, ANTI; otherwise line 0 is ALL */
    for (int l = 0; l < nl && st == FT_OK; l++) {
        const int s = nl == 2 ? (l == 0 ? SET_SYM : SET_ANTI) : SET_ALL;
        st = ft__tr_count_edges(p->cnt, l, p->req.f_min, p->req.f_max, p->req.edge_scan_points,
                                p->req.edge_rel_tol, &e[s].f, &e[s].n, &first[s], msg,
                                sizeof msg);
        if (st != FT_OK)
            snprintf(p->errmsg, sizeof p->errmsg, "bands: %s", msg);
    }
    if (st == FT_OK && nl == 2) {
        st = union_edges(&e[SET_SYM], first[SET_SYM], &e[SET_ANTI], first[SET_ANTI],
                         p->req.edge_rel_tol, &e[SET_ALL]);
        first[SET_ALL] = first[SET_SYM] || first[SET_ANTI];
    }
    for (int s = 0; st == FT_OK && s < (r->split ? N_SETS : 1); s++)
        st = bands_of(p, s, first[s], &e[s], r);
    for (int s = 0; s < N_SETS; s++)
        free(e[s].f);
    return st;
}

/* Every pinned-pinned mode of every span of either rail up to f_max (at least mode 1). */
static ft_status pinned_pinned(ft_track_bands_plan *p, ft_track_bands_result *r)
{
    double spans[MAX_SPANS];
    size_t cap = 0;
    for (size_t i = 0, ns = ft_track_cell_span_lengths(&p->cell, spans, MAX_SPANS); i < ns; i++)
        for (int mode = 1; mode < 1000; mode++) {
            const double f = ft_pinned_pinned_hz(&p->cell.rail, spans[i], mode);
            if (mode > 1 && f > p->req.f_max)
                break;
            ft_pinned_pinned *pp = grow(r->pinned_pinned, &cap, r->n_pinned_pinned, sizeof *pp);
            if (!pp)
                return FT_ERR_NOMEM;
            r->pinned_pinned = pp;
            pp[r->n_pinned_pinned++] = (ft_pinned_pinned){spans[i], mode, f};
        }
    return FT_OK;
}

/* The free-free modes of every distinct sleeper of the cell on its bed. */
static ft_status sleeper_modes(ft_track_bands_plan *p, ft_track_bands_result *r)
{
    enum { MAXM = 64 };
    for (size_t i = 0; i < p->cell.n_sleepers; i++) {
        int seen = 0;
        for (size_t j = 0; j < i && !seen; j++)
            seen = memcmp(&p->cell.sleepers[j].body, &p->cell.sleepers[i].body,
                          sizeof p->cell.sleepers[i].body) == 0;
        if (seen)
            continue;
        double f[MAXM];
        size_t n = 0;
        ft_status st = ft_sleeper_modes(&p->cell.sleepers[i].body, p->req.f_max, 0, f, MAXM, &n,
                                        p->errmsg, sizeof p->errmsg);
        if (st != FT_OK)
            return st;
        ft_sleeper_mode *nm = realloc(r->sleeper_modes,
                                      (r->n_sleeper_modes + n + 1) * sizeof *nm);
        if (!nm)
            return FT_ERR_NOMEM;
        r->sleeper_modes = nm;
        for (size_t k = 0; k < n; k++)
            r->sleeper_modes[r->n_sleeper_modes++] = (ft_sleeper_mode){i, (int)k + 1, f[k]};
    }
    return FT_OK;
}

/* The damped sweep: every wave at every frequency of the grid. */
static ft_status sweep(ft_track_bands_plan *p, ft_track_bands_result *r)
{
    const size_t nw = FT_TRACK_WAVES;
    r->f_hz = malloc(p->n_freq * sizeof *r->f_hz);
    r->mu = malloc(p->n_freq * nw * sizeof *r->mu);
    r->decay_db_per_m = malloc(p->n_freq * nw * sizeof *r->decay_db_per_m);
    r->family = malloc(nw * sizeof *r->family);
    if (!r->f_hz || !r->mu || !r->decay_db_per_m || !r->family)
        return FT_ERR_NOMEM;
    const double db_per_np = 20.0 / log(10.0);
    for (size_t i = 0; i < p->n_freq; i++) {
        ft_track_wave w[FT_TRACK_WAVES];
        const ft_status st = waves_at(p, p->f_hz[i], 0, w);
        if (st != FT_OK)
            return st;
        r->f_hz[i] = p->f_hz[i];
        for (size_t k = 0; k < nw; k++) {
            r->mu[i * nw + k] = w[k].mu;
            r->decay_db_per_m[i * nw + k] = -db_per_np * creal(w[k].mu) / p->cell.period;
            r->family[k] = w[k].family;
        }
    }
    return FT_OK;
}

ft_status ft_track_bands_execute(ft_track_bands_plan *p, ft_track_bands_result *r)
{
    memset(r, 0, sizeof *r);
    r->period_m = p->cell.period;
    r->split = ft_track_floquet_split(p->fq);
    r->n_freq = p->n_freq;
    r->n_waves = FT_TRACK_WAVES;
    double t = ft__now_seconds();
    ft_status st = sweep(p, r);
    r->solve_seconds = ft__now_seconds() - t;
    t = ft__now_seconds();
    /* then the undamped analyses */
    ft_status (*const step[])(ft_track_bands_plan *, ft_track_bands_result *) = {
        find_bands, pinned_pinned, sleeper_modes};
    for (size_t k = 0; st == FT_OK && k < sizeof step / sizeof step[0]; k++)
        st = step[k](p, r);
    r->edges_seconds = ft__now_seconds() - t;
    if (st != FT_OK)
        ft_track_bands_result_free(r);
    return st;
}

const char *ft_track_bands_errmsg(const ft_track_bands_plan *p)
{
    return p ? p->errmsg : "out of memory";
}
