/* The band analysis of the two-rail track: sweep of every wave, passing and stopping bands of
 * all waves and of each family, pinned-pinned frequencies, the sleepers' own modes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "track/track_plan.h"
#include "util/util.h"

#define MAX_SPANS 64

struct ft_track_bands_plan {
    ft_track_cell cell;
    ft_bands_request req;
    ft_track_floquet *fq;
    double *f_hz;
    size_t n_freq;
    char errmsg[256];
};

ft_status ft_track_bands_plan_create(ft_track_bands_plan **out, const ft_track_cell *cell,
                                     const ft_bands_request *request)
{
    *out = NULL;
    ft_track_bands_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    *out = p;
    p->req = *request;
    if (p->req.edge_rel_tol <= 0.0)
        p->req.edge_rel_tol = 1e-12;
    if (p->req.edge_scan_points == 0)
        p->req.edge_scan_points = 4000;
    ft_status st = ft_bands_grid(&p->req, &p->f_hz, &p->n_freq);
    if (st != FT_OK) {
        snprintf(p->errmsg, sizeof p->errmsg,
                 "bands: invalid frequency grid (f_min > 0, f_max > f_min, f_step > 0 or points >= 2)");
        return st;
    }
    st = ft_track_cell_copy(&p->cell, cell);
    if (st != FT_OK)
        return st;
    const ft_track_floquet_options fo = {.f_max_hz = p->req.f_max};
    st = ft_track_floquet_create(&p->fq, &p->cell, &fo);
    if (st != FT_OK)
        snprintf(p->errmsg, sizeof p->errmsg, "%s", ft_track_floquet_errmsg(p->fq));
    return st;
}

const char *ft_track_bands_errmsg(const ft_track_bands_plan *p) { return p ? p->errmsg : "out of memory"; }

void ft_track_bands_plan_destroy(ft_track_bands_plan *p)
{
    if (!p)
        return;
    ft_track_floquet_destroy(p->fq);
    ft_track_cell_free(&p->cell);
    free(p->f_hz);
    free(p);
}

void ft_track_bands_result_free(ft_track_bands_result *r)
{
    if (!r)
        return;
    free(r->f_hz);
    free(r->mu);
    free(r->decay_db_per_m);
    free(r->family);
    for (int i = 0; i < 3; i++)
        free(r->bands[i]);
    free(r->pinned_pinned);
    free(r->sleeper_modes);
    memset(r, 0, sizeof *r);
}

/* Solve at f; exactly on a singular point (a natural frequency of the cell held at its cut or
 * of a sleeper held at its fasteners) the frequency moves by a relative 1e-13. */
static ft_status solve_at(ft_track_bands_plan *p, double f, int undamped, ft_track_wave *w)
{
    ft_status st = ft_track_floquet_solve(p->fq, 2.0 * M_PI * f, undamped, w);
    if (st == FT_ERR_NUMERIC)
        st = ft_track_floquet_solve(p->fq, 2.0 * M_PI * f * (1.0 + 1e-13), undamped, w);
    if (st != FT_OK)
        snprintf(p->errmsg, sizeof p->errmsg, "bands: at %.9g Hz: %s", f,
                 ft_track_floquet_errmsg(p->fq));
    return st;
}

/* Propagating waves at f: all, symmetric and antisymmetric family. */
static ft_status count_at(ft_track_bands_plan *p, double f, int np[3])
{
    ft_track_wave w[FT_TRACK_WAVES];
    ft_status st = solve_at(p, f, 1, w);
    np[0] = np[1] = np[2] = 0;
    for (int k = 0; st == FT_OK && k < FT_TRACK_WAVES; k++)
        if (w[k].propagating) {
            np[0]++;
            np[w[k].family == FT_FAMILY_ANTISYMMETRIC ? 2 : 1]++;
        }
    return st;
}

typedef struct edges {
    size_t n, cap;
    double *f;
} edges;

static int push(edges *e, double f)
{
    if (e->n == e->cap) {
        const size_t cap = e->cap ? 2 * e->cap : 16;
        double *nf = realloc(e->f, cap * sizeof *nf);
        if (!nf)
            return -1;
        e->f = nf;
        e->cap = cap;
    }
    e->f[e->n++] = f;
    return 0;
}

/* Every pass/stop transition of set s in (a, b), a passing iff pa. */
static ft_status bisect(ft_track_bands_plan *p, int s, double a, int pa, double b, int pb, edges *e)
{
    while (pa != pb) {
        double lo = a, hi = b;
        while (hi - lo > p->req.edge_rel_tol * hi) {
            const double mid = 0.5 * (lo + hi);
            if (mid <= lo || mid >= hi)
                break;
            int np[3];
            ft_status st = count_at(p, mid, np);
            if (st != FT_OK)
                return st;
            if ((np[s] > 0) == pa)
                lo = mid;
            else
                hi = mid;
        }
        if (push(e, 0.5 * (lo + hi)) != 0)
            return FT_ERR_NOMEM;
        a = hi;
        int np[3];
        ft_status st = count_at(p, a, np);
        if (st != FT_OK)
            return st;
        pa = np[s] > 0;
    }
    return FT_OK;
}

/* The bands of the sets: 0 all waves, and with the split 1 and 2, the families. */
static ft_status find_bands(ft_track_bands_plan *p, ft_track_bands_result *r)
{
    const int nset = r->split ? 3 : 1;
    const size_t ns = p->req.edge_scan_points;
    const double f0 = p->req.f_min, f1 = p->req.f_max;
    edges e[3] = {{0, 0, NULL}, {0, 0, NULL}, {0, 0, NULL}};
    int prev[3] = {0, 0, 0}, first[3] = {0, 0, 0};
    double fprev = f0;
    ft_status st = FT_OK;
    for (size_t i = 0; i <= ns && st == FT_OK; i++) {
        const double f = f0 + (f1 - f0) * (double)i / (double)ns;
        int np[3];
        st = count_at(p, f, np);
        for (int s = 0; st == FT_OK && s < nset; s++) {
            const int pass = np[s] > 0;
            if (i == 0)
                first[s] = pass;
            else if (pass != prev[s])
                st = bisect(p, s, fprev, prev[s], f, pass, &e[s]);
            prev[s] = pass;
        }
        fprev = f;
    }
    for (int s = 0; st == FT_OK && s < nset; s++) {
        r->n_bands[s] = e[s].n + 1;
        r->bands[s] = calloc(r->n_bands[s], sizeof *r->bands[s]);
        if (!r->bands[s]) {
            st = FT_ERR_NOMEM;
            break;
        }
        for (size_t k = 0; st == FT_OK && k < r->n_bands[s]; k++) {
            ft_band *b = &r->bands[s][k];
            b->f_lo_hz = k == 0 ? f0 : e[s].f[k - 1];
            b->f_hi_hz = k == e[s].n ? f1 : e[s].f[k];
            b->kind = ((k % 2 == 0) == (first[s] != 0)) ? FT_BAND_PASS : FT_BAND_STOP;
            int np[3];
            st = count_at(p, 0.5 * (b->f_lo_hz + b->f_hi_hz), np);
            b->n_propagating = np[s];
        }
    }
    for (int s = 0; s < 3; s++)
        free(e[s].f);
    return st;
}

static ft_status pinned_pinned(const ft_track_bands_plan *p, ft_track_bands_result *r)
{
    double spans[MAX_SPANS];
    const size_t ns = ft_track_cell_span_lengths(&p->cell, spans, MAX_SPANS);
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
            r->pinned_pinned[r->n_pinned_pinned++] = (ft_pinned_pinned){spans[i], n, f};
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

ft_status ft_track_bands_execute(ft_track_bands_plan *p, ft_track_bands_result *r)
{
    memset(r, 0, sizeof *r);
    const size_t nw = FT_TRACK_WAVES;
    r->period_m = p->cell.period;
    r->split = ft_track_floquet_split(p->fq);
    r->n_freq = p->n_freq;
    r->n_waves = nw;
    r->f_hz = malloc(p->n_freq * sizeof *r->f_hz);
    r->mu = malloc(p->n_freq * nw * sizeof *r->mu);
    r->decay_db_per_m = malloc(p->n_freq * nw * sizeof *r->decay_db_per_m);
    r->family = malloc(nw * sizeof *r->family);
    if (!r->f_hz || !r->mu || !r->decay_db_per_m || !r->family) {
        ft_track_bands_result_free(r);
        return FT_ERR_NOMEM;
    }
    const double db_per_np = 20.0 / log(10.0);
    double t0 = ft__now_seconds();
    for (size_t i = 0; i < p->n_freq; i++) {
        ft_track_wave w[FT_TRACK_WAVES];
        ft_status st = solve_at(p, p->f_hz[i], 0, w);
        if (st != FT_OK) {
            ft_track_bands_result_free(r);
            return st;
        }
        r->f_hz[i] = p->f_hz[i];
        for (size_t k = 0; k < nw; k++) {
            r->mu[i * nw + k] = w[k].mu;
            r->decay_db_per_m[i * nw + k] = -db_per_np * creal(w[k].mu) / p->cell.period;
            r->family[k] = w[k].family;
        }
    }
    r->solve_seconds = ft__now_seconds() - t0;
    t0 = ft__now_seconds();
    ft_status st = find_bands(p, r);
    if (st == FT_OK)
        st = pinned_pinned(p, r);
    if (st == FT_OK)
        st = sleeper_modes(p, r);
    r->edges_seconds = ft__now_seconds() - t0;
    if (st != FT_OK)
        ft_track_bands_result_free(r);
    return st;
}
