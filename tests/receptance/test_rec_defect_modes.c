/* Localised defect modes (ft_receptance_defect_modes, a count: src/floquet/defect_modes.c) vs
 * an independent LONG FINITE MODEL (rtest.c, fm_count).
 *
 * The finite model: M cells of the regular track on each side of the defect segment, the rail
 * in exact span elements cut into pieces of at most H_MAX (so that no piece has a clamped mode
 * in the range, checked), every sleeper its own dof, the rail ends clamped or free. Its natural
 * frequencies are counted (Wittrick-Williams on the assembled real matrix by its own L D L^T)
 * and bisected to 1e-13. In a stopping band of the regular track its modes are the defect modes
 * and modes localised at the two ends; the end modes move with the end condition, the defect
 * modes do not (and move with M only by the truncation exp(-2 M Re mu)). So a defect mode of
 * the finite model is one of the clamped model that the free model also has within TOL; the
 * checks, in every stopping band of 10 Hz - 5 kHz:
 *   (a) every library mode has a finite-model mode within TOL = 1e-9 relative (M chosen so that
 *       exp(-M |Re mu|) <= 1e-12 at the mode, |Re mu| the least decay per period there);
 *   (b) in a model of at most M_BAND cells a side, long enough for the band's modes that so
 *       many cells can hold: every defect mode of the finite model is a library mode (none
 *       missed), and every library mode it holds is one of them (same count);
 * cases: a missing support (the 2900.67 Hz and 4705.33 Hz), a hanging sleeper, a
 * fractured one (factor 0.3), two defects (missing + hanging three sleepers apart), a missing
 * support of a bi-periodic track, the three defects of studies/defects.yaml; a mode that needs a
 * longer model than the case's m_cap cells a side (localised over thousands of cells, within
 * about 1e-6 of an edge) is listed and not checked (the missing support's cap holds all its
 * modes, the 2900.67 and 4705.33 Hz among them: 2 x 29309 cells);
 *   (c) a fractured sleeper whose mode tends to a band edge as the factor tends to 1: found
 *       while the distance from the edge is down to 1e-9 relative;
 *   (d) the count never decreases with frequency inside a band (through ft_receptance_defect_
 *       modes' own check: it fails on a decrease) and the modes come out ascending;
 *   (e) above the rail's shear cut-off (5.15 kHz), 5-20 kHz at the default scan, where the
 *       modes lie 1e-8 - 1e-9 below narrow bands' upper edges and no finite model holds them:
 *       no numerical trouble, every mode decays by at least 5e-6 per period (the documented
 *       localisation limit) and the range [5, 20] kHz cut at interior points gives the same
 *       modes (the count at a band's end was wrong a hair from an edge and dropped the
 *       7728.49 Hz mode of a missing support with f_hi = 20 kHz, found with f_hi = 7728.6). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define F_LO 10.0
#define F_HI 5000.0
#define TOL 1e-9
#define MAXM 64
#define M_BAND 400

typedef struct dcase {
    const char *name;
    int m_cap;          /* the longest finite model of check (a), cells a side              */
    ft_layout layout;
    size_t n_def;
    ft_defect def[3];
} dcase;

/* The library's modes and the stopping bands of the regular track. */
static size_t lib_modes(const ft_cell *cell, const ft_defect *def, size_t n_def, double *f)
{
    ft_receptance_plan *p = NULL;
    const double x0 = ft_sleeper_x(cell, 0) + 0.5 * cell->period / (double)cell->n_bodies;
    size_t n = 0;
    if (ft_receptance_plan_create_defects(&p, cell, def, n_def, &x0, 1, &x0, 1, F_HI) != FT_OK)
        ftt_fail("plan: %s", ft_receptance_errmsg(p));
    else if (ft_receptance_defect_modes(p, F_LO, F_HI, 4000, f, MAXM, &n) != FT_OK)
        ftt_fail("defect modes: %s", ft_receptance_errmsg(p));
    else if (n > MAXM) {
        ftt_fail("defect modes: %zu found, more than the %d this test holds", n, MAXM);
        n = MAXM;
    }
    ft_receptance_plan_destroy(p);
    return n;
}

static int stop_bands(const ft_cell *cell, ft_bands_result *r)
{
    ft_bands_request q;
    ft_bands_request_defaults(&q);
    q.f_min = F_LO;
    q.f_max = F_HI;
    q.points = 2;
    ft_bands_plan *bp = NULL;
    int rc = -1;
    if (ft_bands_plan_create(&bp, cell, &q) == FT_OK && ft_bands_execute(bp, r) == FT_OK)
        rc = 0;
    else
        ftt_fail("bands: %s", ft_bands_errmsg(bp));
    ft_bands_plan_destroy(bp);
    return rc;
}

/* The least decay per period |Re mu| of the undamped regular track at f. */
static double decay(const ft_cell *cell, double f)
{
    ft_floquet *fq = NULL;
    ft_bloch_wave w[2];
    double d = NAN;
    const ft_floquet_options fo = {.f_max_hz = F_HI};
    if (ft_floquet_create(&fq, cell, &fo) == FT_OK
        && ft_floquet_solve(fq, 2 * M_PI * f, 1, w) == FT_OK)
        d = fabs(creal(w[0].mu));
    ft_floquet_destroy(fq);
    return d;
}

/* The finite model: cells -M .. M-1 of the regular track with the defects (sleeper k of cell c
 * is sleeper c n_b + k), the rail from -M P + x_e to M P + x_e, x_e a free point (half-way
 * across the largest gap between fasteners). */
static fm_body *finite_model(const ft_cell *cell, const dcase *c, int M, fm_model *m)
{
    const size_t nb = cell->n_bodies;
    const double P = cell->period;
    /* M cells beyond the farthest defect on each side */
    int ext = 0;
    for (size_t d = 0; d < c->n_def; d++) {
        const int e = (int)(labs(c->def[d].sleeper) / (long)nb) + 1;
        ext = e > ext ? e : ext;
    }
    M += ext;
    fm_body *b = calloc(2 * (size_t)M * nb, sizeof *b);
    if (!b)
        return NULL;
    size_t n = 0;
    for (long cc = -M; cc < M; cc++)
        for (size_t k = 0; k < nb; k++) {
            const ft_support_body *src = &cell->bodies[k];
            const long s = cc * (long)nb + (long)k;
            fm_body q = {.n_f = src->n_fasteners, .xc = src->x_centre + (double)cc * P,
                         .s = src->support};
            for (int j = 0; j < src->n_fasteners; j++)
                q.x[j] = src->x[j] + (double)cc * P;
            int missing = 0;
            for (size_t d = 0; d < c->n_def; d++) {
                if (c->def[d].sleeper != s)
                    continue;
                if (c->def[d].kind == FT_DEFECT_MISSING) {
                    missing = 1;
                } else if (c->def[d].kind == FT_DEFECT_HANGING) {
                    q.s.ballast.stiffness = 0.0;
                    q.s.ballast_pitch.stiffness = 0.0;
                } else {
                    const double g = c->def[d].stiffness_factor;
                    q.s.pad.stiffness *= g;
                    q.s.ballast.stiffness *= g;
                    q.s.ballast_pitch.stiffness *= g;
                }
            }
            if (!missing)
                b[n++] = q;
        }
    /* the largest gap between consecutive fasteners of a cell (cyclically) */
    double xs[8], gap = 0.0, xe = 0.0;
    size_t nx = 0;
    for (size_t k = 0; k < nb; k++)
        for (int j = 0; j < cell->bodies[k].n_fasteners && nx < 8; j++)
            xs[nx++] = cell->bodies[k].x[j];
    for (size_t i = 0; i < nx; i++) {
        double nxt = INFINITY;
        for (size_t j = 0; j < nx; j++) {
            const double d = xs[j] > xs[i] ? xs[j] : xs[j] + P;
            nxt = fmin(nxt, d);
        }
        if (nxt - xs[i] > gap) {
            gap = nxt - xs[i];
            xe = xs[i] + 0.5 * gap;
        }
    }
    double xmin = INFINITY;
    for (size_t i = 0; i < nx; i++)
        xmin = fmin(xmin, xs[i]);
    if (xe > xmin)
        xe -= P; /* left of every fastener of its cell, within one period */
    *m = (fm_model){.rail = cell->rail, .use_expm = 1, .x_left = -M * P + xe,
                    .x_right = M * P + xe, .n_body = n, .body = b};
    return b;
}

typedef struct fctx {
    const fm_model *m;
    int clamped;
    double h;
    int bad;
} fctx;

static long fcount(fctx *c, double f)
{
    long n = 0;
    if (fm_count(c->m, 2 * M_PI * f, c->clamped, c->h, &n) != 0)
        c->bad = 1;
    return n;
}

/* Every natural frequency of the finite model in (lo, hi) (counts nlo, nhi), bisected. */
static void fm_modes(fctx *c, double lo, long nlo, double hi, long nhi, double *out, size_t *n)
{
    if (nhi <= nlo || c->bad)
        return;
    const double mid = 0.5 * (lo + hi);
    if (hi - lo <= 1e-13 * hi) {
        for (long k = nlo; k < nhi && *n < 4 * MAXM; k++)
            out[(*n)++] = mid;
        return;
    }
    const long nm = fcount(c, mid);
    fm_modes(c, lo, nlo, mid, nm, out, n);
    fm_modes(c, mid, nm, hi, nhi, out, n);
}

static size_t fm_band_modes(const fm_model *m, int clamped, double a, double b, double *out)
{
    fctx c = {m, clamped, fm_piece_max(&m->rail, 2 * M_PI * b, 0.6), 0};
    size_t n = 0;
    const long na = fcount(&c, a), nb = fcount(&c, b);
    fm_modes(&c, a, na, b, nb, out, &n);
    if (c.bad)
        ftt_fail("fm_count failed in %.3f - %.3f Hz", a, b);
    return n;
}

static int near(const double *f, size_t n, double x, double tol)
{
    for (size_t i = 0; i < n; i++)
        if (fabs(f[i] - x) <= tol * x)
            return 1;
    return 0;
}

/* The model length for a mode decaying by d per period: a mode's frequency moves with the end
 * condition by about its squared amplitude there, exp(-2 M d); 1e-12 of it. */
static int cells_for(double d) { return (int)ceil(log(1e12) / (2.0 * d)) + 4; }

/* (a) for one library mode f: in a model of cells_for(d) cells a side, clamped and free, exactly
 * one natural frequency within TOL of f; the clamped one bisected. Returns its relative
 * distance from f (INFINITY if the bracket does not hold exactly one in both models). */
static double check_mode(const ft_cell *cell, const dcase *c, double f)
{
    const double d = decay(cell, f);
    const int M = cells_for(d);
    if (M > c->m_cap) {
        printf("  mode %.9f Hz: decay %.2e per period, needs M = %d > %d: not checked\n", f, d,
               M, c->m_cap);
        return 0.0;
    }
    fm_model m;
    fm_body *bodies = finite_model(cell, c, M, &m);
    if (!bodies)
        return INFINITY;
    const double lo = f * (1 - TOL), hi = f * (1 + TOL);
    const double h = fm_piece_max(&m.rail, 2 * M_PI * hi, 0.6);
    fctx cc = {&m, 1, h, 0}, cf = {&m, 0, h, 0};
    const long c0 = fcount(&cc, lo), c1 = fcount(&cc, hi);
    const long f0 = fcount(&cf, lo), f1 = fcount(&cf, hi);
    double err = INFINITY;
    if (!cc.bad && !cf.bad && c1 - c0 == 1 && f1 - f0 == 1) {
        double g[4];
        size_t ng = 0;
        fm_modes(&cc, lo, c0, hi, c1, g, &ng);
        err = ng == 1 ? fabs(g[0] - f) / f : INFINITY;
    }
    printf("  mode %.9f Hz: decay %.2e per period, M = %5d: clamped %ld, free %ld in +-%.0e; "
           "%.2e from the finite model\n", f, d, M, c1 - c0, f1 - f0, TOL, err);
    free(bodies);
    return err;
}

/* (a), (b) of one case. Returns the library's modes in *lib (n). */
static size_t run_case(const dcase *c, double *lib)
{
    ft_cell cell;
    const ft_rail rail = FTT_UIC60;
    const ft_support sup = FTT_CHAIN;
    if (rt_build(&cell, &rail, &sup, NULL, &c->layout) != 0)
        return 0;
    const size_t n = lib_modes(&cell, c->def, c->n_def, lib);
    printf("%s: %zu modes:", c->name, n);
    for (size_t i = 0; i < n; i++)
        printf(" %.6f", lib[i]);
    printf(" Hz\n");
    for (size_t i = 1; i < n; i++)
        ftt_expect(lib[i] >= lib[i - 1], "%s: modes not ascending", c->name);
    ft_bands_result br;
    memset(&br, 0, sizeof br);
    if (stop_bands(&cell, &br) != 0) {
        ft_cell_free(&cell);
        return n;
    }
    double worst = 0.0;
    for (size_t k = 0; k < br.n_bands; k++) {
        const ft_band *bd = &br.bands[k];
        if (bd->kind != FT_BAND_STOP)
            continue;
        const double a = bd->f_lo_hz * (1 + 1e-12), b = bd->f_hi_hz * (1 - 1e-12);
        /* (b): a model long enough for every mode of the band that M_BAND cells a side can
         * hold; its defect modes (the same, within TOL, clamped and free) are counted */
        size_t nlib = 0, nheld = 0;
        int M = 8;
        for (size_t i = 0; i < n; i++)
            if (lib[i] > a && lib[i] < b) {
                nlib++;
                const int Mi = cells_for(decay(&cell, lib[i]));
                const double e = check_mode(&cell, c, lib[i]);
                worst = fmax(worst, e);
                ftt_expect(e <= TOL, "%s: mode %.9f Hz: %.2e from the finite model", c->name,
                           lib[i], e);
                if (Mi <= M_BAND) {
                    nheld++;
                    M = Mi > M ? Mi : M;
                }
            }
        if (nlib == 0)
            M = cells_for(decay(&cell, 0.5 * (a + b)));
        if (nheld < nlib)
            M = M_BAND;
        M = M > M_BAND ? M_BAND : M;
        fm_model m;
        fm_body *bodies = finite_model(&cell, c, M, &m);
        if (!bodies) {
            ftt_fail("oom");
            continue;
        }
        double fc[4 * MAXM], ff[4 * MAXM];
        const size_t nc = fm_band_modes(&m, 1, a, b, fc);
        const size_t nf = fm_band_modes(&m, 0, a, b, ff);
        size_t ndef = 0;
        for (size_t i = 0; i < nc; i++) {
            if (!near(ff, nf, fc[i], TOL))
                continue; /* an end mode */
            ndef++;
            /* 1e-6: the model may be too short for this mode's 1e-9 (it is held to TOL by
             * check_mode); a missed mode would be a whole mode away */
            ftt_expect(near(lib, n, fc[i], 1e-6), "%s: the finite model's defect mode %.9f Hz "
                       "is not in the library's list", c->name, fc[i]);
        }
        printf("  stop %9.3f - %9.3f Hz: library %zu modes (%zu held by M = %d): the finite "
               "model %zu defect modes (%zu clamped, %zu free-end modes)\n", a, b, nlib, nheld,
               M, ndef, nc, nf);
        /* every mode the model holds is found; one localised over more cells may be too */
        ftt_expect(nheld <= ndef && ndef <= nlib, "%s: %zu library modes (%zu held) vs %zu "
                   "finite-model defect modes in %.3f - %.3f Hz", c->name, nlib, nheld, ndef, a,
                   b);
        free(bodies);
    }
    ftt_check(worst <= TOL, "%s: library modes vs long finite model: worst %.2e (tol %.0e)",
              c->name, worst, TOL);
    ft_bands_result_free(&br);
    ft_cell_free(&cell);
    return n;
}

/* The classic track of the checks (FTT_UIC60 on FTT_CHAIN, 0.6 m). */
static int classic_cell(ft_cell *cell)
{
    const ft_rail rail = FTT_UIC60;
    const ft_support sup = FTT_CHAIN;
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    return rt_build(cell, &rail, &sup, NULL, &classic);
}

/* (c): a fractured sleeper, factor g -> 1: its mode in the stopping band `band` tends to the
 * band's upper edge (a weaker defect binds less); found at every g until it lies within 1e-9
 * (relative) of the edge, the distance falling at every step. */
static void edge_approach(void)
{
    ft_cell cell;
    if (classic_cell(&cell) != 0)
        return;
    ft_bands_result br;
    memset(&br, 0, sizeof br);
    if (stop_bands(&cell, &br) != 0) {
        ft_cell_free(&cell);
        return;
    }
    const ft_band *bd = NULL; /* the stopping band that holds 280 Hz */
    for (size_t k = 0; k < br.n_bands; k++)
        if (br.bands[k].kind == FT_BAND_STOP && br.bands[k].f_lo_hz < 280.0
            && br.bands[k].f_hi_hz > 280.0)
            bd = &br.bands[k];
    if (!bd) {
        ftt_fail("no stopping band at 280 Hz");
        ft_bands_result_free(&br);
        ft_cell_free(&cell);
        return;
    }
    const double E = bd->f_hi_hz, lo = 0.5 * (bd->f_lo_hz + E), hi = E * (1 + 1e-6);
    const double x0 = 0.3;
    double prev = INFINITY, dist = INFINITY;
    int found_all = 1, falling = 1;
    for (int k = 0; k < 40 && dist > 1e-9; k++) {
        const double g = 1.0 - 0.7 * pow(0.5, k);
        ft_defect d = {.sleeper = 0, .kind = FT_DEFECT_FRACTURED, .stiffness_factor = g};
        ft_receptance_plan *p = NULL;
        double f[8];
        size_t n = 0;
        if (ft_receptance_plan_create_defects(&p, &cell, &d, 1, &x0, 1, &x0, 1, 1000) != FT_OK
            || ft_receptance_defect_modes(p, lo, hi, 200, f, 8, &n) != FT_OK) {
            ftt_fail("g = %.17g: %s", g, ft_receptance_errmsg(p));
            ft_receptance_plan_destroy(p);
            break;
        }
        ft_receptance_plan_destroy(p);
        if (n != 1) {
            found_all = 0;
            printf("  1 - g = %.3e: %zu modes in %.3f - %.3f Hz\n", 1 - g, n, lo, hi);
            break;
        }
        dist = (E - f[0]) / E;
        printf("  1 - g = %.3e: mode %.12f Hz, %.3e below the edge %.12f Hz\n", 1 - g, f[0],
               dist, E);
        falling = falling && dist < prev;
        prev = dist;
    }
    ftt_check(found_all && falling && dist <= 1e-9,
              "fractured sleeper, g -> 1: the mode found down to %.2e below the band edge", dist);
    ft_bands_result_free(&br);
    ft_cell_free(&cell);
}

/* 1 if the modes of [a, b] (scan n_scan) are those of the whole range's all[] that lie in it,
 * each within rtol; else says how they differ (or that the call failed) and returns 0. */
static int same_modes(ft_receptance_plan *p, double a, double b, size_t n_scan,
                      const double *all, size_t n_all, double rtol)
{
    double f[MAXM];
    size_t n = 0, want = 0;
    if (ft_receptance_defect_modes(p, a, b, n_scan, f, MAXM, &n) != FT_OK || n > MAXM) {
        ftt_fail("%.3f - %.3f Hz: %zu modes: %s", a, b, n, ft_receptance_errmsg(p));
        return 0;
    }
    int ok = 1;
    for (size_t i = 0; i < n_all; i++)
        if (all[i] > a && all[i] < b) {
            want++;
            ok &= near(f, n, all[i], rtol);
        }
    if (n != want || !ok) {
        printf("  %.3f - %.3f Hz: %zu modes, %zu in the whole range%s\n", a, b, n, want,
               ok ? "" : ", not all within rtol");
        return 0;
    }
    return 1;
}

/* (d): the modes of any sub-range are those of the whole range that lie in it (the count is
 * evaluated afresh at the sub-range's ends; a count that decreased would be an error, one that
 * jumped by a non-integer or wrong amount would give other modes). 40 sub-ranges. */
static void subranges(const double *all, size_t n_all)
{
    ft_cell cell;
    if (classic_cell(&cell) != 0)
        return;
    ft_defect d = {.sleeper = 0, .kind = FT_DEFECT_MISSING};
    const double x0 = 0.3;
    ft_receptance_plan *p = NULL;
    if (ft_receptance_plan_create_defects(&p, &cell, &d, 1, &x0, 1, &x0, 1, F_HI) != FT_OK) {
        ftt_fail("plan: %s", ft_receptance_errmsg(p));
        ft_cell_free(&cell);
        return;
    }
    unsigned long long r = 12345;
    int bad = 0;
    for (int t = 0; t < 40; t++) {
        double u[2];
        for (int j = 0; j < 2; j++) {
            r = r * 6364136223846793005ULL + 1442695040888963407ULL;
            u[j] = F_LO + (F_HI - F_LO) * (double)(r >> 11) / 9007199254740992.0;
        }
        bad |= !same_modes(p, fmin(u[0], u[1]), fmax(u[0], u[1]), 400, all, n_all, 1e-12);
    }
    ftt_check(!bad, "missing support: 40 sub-ranges give the modes of the whole range in them");
    ft_receptance_plan_destroy(p);
    ft_cell_free(&cell);
}

/* (e) for one case: [F_CUT_LO, F_CUT_HI] whole and cut at interior points, default scan. */
#define F_CUT_LO 5000.0
#define F_CUT_HI 20000.0
static void above_cutoff(const char *name, const ft_defect *def, size_t n_def)
{
    ft_cell cell;
    if (classic_cell(&cell) != 0)
        return;
    const double x0 = 0.3;
    ft_receptance_plan *p = NULL;
    double all[MAXM];
    size_t n_all = 0;
    if (ft_receptance_plan_create_defects(&p, &cell, def, n_def, &x0, 1, &x0, 1, F_CUT_HI) != FT_OK
        || ft_receptance_defect_modes(p, F_CUT_LO, F_CUT_HI, 4000, all, MAXM, &n_all) != FT_OK
        || n_all > MAXM) {
        ftt_fail("%s, %.0f - %.0f Hz: %zu modes: %s", name, F_CUT_LO, F_CUT_HI, n_all,
                 ft_receptance_errmsg(p));
        ft_receptance_plan_destroy(p);
        ft_cell_free(&cell);
        return;
    }
    printf("%s, %.0f - %.0f Hz: %zu modes:", name, F_CUT_LO, F_CUT_HI, n_all);
    double least = INFINITY;
    for (size_t i = 0; i < n_all; i++) {
        printf(" %.6f", all[i]);
        least = fmin(least, decay(&cell, all[i]));
    }
    printf(" Hz\n");
    ftt_check(n_all > 0 && least >= 5e-6, "%s above the cut-off: %zu modes, least decay %.3g "
              "per period (limit 5e-6)", name, n_all, least);
    /* Cut points between the modes and in the middle of the bands that hold them: the same
     * modes on each side. Tolerance 1e-9: so near an edge the closure is ill-conditioned and
     * the count's bisection reproduces a mode to ~1e-10 from other band ends. */
    int bad = 0;
    const double cuts[] = {7727.0, 10048.0, 12423.0, 14000.0, 17231.0};
    for (size_t c = 0; c < sizeof cuts / sizeof cuts[0]; c++)
        for (int side = 0; side < 2; side++) {
            const double a = side ? cuts[c] : F_CUT_LO, b = side ? F_CUT_HI : cuts[c];
            bad |= !same_modes(p, a, b, 4000, all, n_all, 1e-9);
        }
    ftt_check(!bad, "%s above the cut-off: the range cut at 5 points gives the same modes "
              "(rtol 1e-9)", name);
    ft_receptance_plan_destroy(p);
    ft_cell_free(&cell);
}

int main(void)
{
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_layout biper = {.kind = FT_LAYOUT_BIPERIODIC, .spacings = {0.5, 0.7}};
    const dcase cases[] = {
        {"missing", 30000, classic, 1, {{.sleeper = 0, .kind = FT_DEFECT_MISSING}}},
        {"hanging", 3000, classic, 1, {{.sleeper = 0, .kind = FT_DEFECT_HANGING, .gap = 1e-3}}},
        {"fractured 0.3", 3000, classic, 1,
         {{.sleeper = 0, .kind = FT_DEFECT_FRACTURED, .stiffness_factor = 0.3}}},
        {"missing + hanging", 3000, classic, 2,
         {{.sleeper = 0, .kind = FT_DEFECT_MISSING},
          {.sleeper = 3, .kind = FT_DEFECT_HANGING, .gap = 1e-3}}},
        {"bi-periodic, missing", 3000, biper, 1, {{.sleeper = 1, .kind = FT_DEFECT_MISSING}}},
        /* studies/defects.yaml (its rail and support are FTT_UIC60, FTT_CHAIN) */
        {"hanging + fractured 0.3 + missing", 7000, classic, 3,
         {{.sleeper = 0, .kind = FT_DEFECT_HANGING, .gap = 1e-3},
          {.sleeper = 3, .kind = FT_DEFECT_FRACTURED, .stiffness_factor = 0.3},
          {.sleeper = 7, .kind = FT_DEFECT_MISSING}}},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double lib[MAXM];
        const size_t n = run_case(&cases[k], lib);
        if (k == 0) {
            /* the figures, at the default settings */
            const double want[2] = {2900.67, 4705.33};
            for (int i = 0; i < 2; i++)
                ftt_check(near(lib, n, want[i], 1e-5), "missing support: a mode near %.2f Hz",
                          want[i]);
            subranges(lib, n);
        }
    }
    edge_approach();
    above_cutoff("missing", &cases[0].def[0], 1);
    above_cutoff("hanging + fractured 0.3 + missing", cases[5].def, 3);
    return ftt_summary("rec_defect_modes");
}
