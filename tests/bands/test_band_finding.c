/* Every band, whatever the scan (issue 16, item 1; docs/theory-bands.md, "Counting natural
 * frequencies"):
 * 1. stopping bands that close continuously: a bi-periodic cell of spacings 0.6 (1 -+ d) is the
 *    classic cell of 0.6 m folded for d = 0, whose folded bands touch; for d > 0 each touching
 *    point opens into a stopping band of width c d + O(d^2) (first-order perturbation: the
 *    gap is the perturbation's Fourier component at the folding wavenumber). With the default
 *    scan (4000 points, a step of 0.75 Hz) the three gaps below 2 kHz are found for d = 1e-3 ..
 *    1e-8, i.e. relative widths 1e-4 .. 1e-9 (the scan step is 4e-4 .. 5e-3 of their frequency);
 *    the width / d is the same at every d to 1 % (the edges are exact to 1e-12 relative, the
 *    narrowest gap 1e-9: 2e-3 of its width, plus the O(d) term); for gaps wider than 1e-6 of
 *    their frequency, nothing propagates at a gap's centre and something does 10 widths
 *    outside it by the roots' own classification (narrower gaps are below its round-off: z
 *    leaves [-2, 2] by about (w / f)^2 only; the counts see them, and the linear law checks);
 * 2. the same for a support of a three-support custom cell moved by d from its regular place;
 * 3. every shipped layout (classic Timoshenko and Euler-Bernoulli, bi-periodic, v-shaped,
 *    double-fastener, custom) against a plain scan 100 times finer (400,000 points) written
 *    here: every change of state that scan sees is an edge within one of its steps, every
 *    edge found is such a change or bounds a band narrower than one fine step whose centre has
 *    the other state. Main missed none of these at the shipped layouts, but the fine scan is
 *    the only independent reference for them;
 * 4. complex stopping bands (no count changes across them) that close continuously, and the
 *    same bands whatever the scan;
 * 5. the same complex bands on a cell with a banded interior system. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floquet/floquet_internal.h" /* part 5: the quadratic on the solve's S */
#include "ft_test.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;

static int passes(ft_floquet *fq, double f)
{
    ft_bloch_wave w[2];
    if (ft_floquet_solve(fq, 2.0 * FTT_PI * f, 1, w) != FT_OK)
        return -1;
    int np = 0;
    for (size_t i = 0; i < ft_floquet_wave_count(fq); i++)
        np += w[i].propagating;
    return np > 0;
}

static int bands_of(const ft_cell *cell, double f0, double f1, size_t scan, ft_bands_result *r)
{
    ft_bands_request rq;
    ft_bands_request_defaults(&rq);
    rq.f_min = f0;
    rq.f_max = f1;
    rq.points = 2;
    if (scan)
        rq.edge_scan_points = scan;
    ft_bands_plan *p = NULL;
    if (ft_bands_plan_create(&p, cell, &rq) != FT_OK) {
        ftt_fail("bands plan: %s", ft_errmsg());
        return -1;
    }
    const int ok = ft_bands_execute(p, r) == FT_OK;
    if (!ok)
        ftt_fail("bands: %s", ft_bands_errmsg(p));
    ft_bands_plan_destroy(p);
    return ok ? 0 : -1;
}

/* The stopping band that contains f (NULL if f passes). */
static const ft_band *stop_at(const ft_bands_result *r, double f)
{
    for (size_t k = 0; k < r->n_bands; k++)
        if (r->bands[k].kind == FT_BAND_STOP && r->bands[k].f_lo_hz < f && f < r->bands[k].f_hi_hz)
            return &r->bands[k];
    return NULL;
}

/* A closing family: cell(d) for d = 1e-3 .. 1e-8; near each of the n frequencies fc a gap of
 * width proportional to d, checked as the header says. */
typedef int (*family)(double d, ft_cell *cell);

static void closing(const char *name, family make, const double *fc, int n)
{
    double ratio0[8] = {0};
    double narrowest = 1.0;
    for (int e = 3; e <= 8; e++) {
        const double d = pow(10.0, -e);
        ft_cell cell;
        if (make(d, &cell) != 0) {
            ftt_fail("%s: cell", name);
            return;
        }
        ft_bands_result r;
        ft_floquet *fq = NULL;
        const ft_floquet_options o = {.f_max_hz = 3000};
        if (bands_of(&cell, 1.0, 3000.0, 0, &r) != 0 || ft_floquet_create(&fq, &cell, &o) != FT_OK) {
            ft_cell_free(&cell);
            return;
        }
        for (int g = 0; g < n; g++) {
            /* the gap near fc[g]: the stopping band that holds the centre of the pair of edges
             * nearest to it (gaps move by O(d^2) only) */
            const ft_band *b = NULL;
            for (size_t k = 0; k < r.n_bands; k++)
                if (r.bands[k].kind == FT_BAND_STOP && fabs(r.bands[k].f_lo_hz - fc[g]) < 1e-3 * fc[g]
                    && r.bands[k].f_hi_hz - r.bands[k].f_lo_hz < 2e-3 * fc[g])
                    b = &r.bands[k];
            if (!ftt_require(name, b != NULL, "the closing gap is found")) {
                printf("    d = %g: no stopping band near %g Hz\n", d, fc[g]);
                continue;
            }
            const double w = b->f_hi_hz - b->f_lo_hz, mid = 0.5 * (b->f_lo_hz + b->f_hi_hz);
            narrowest = fmin(narrowest, w / mid);
            if (e == 3)
                ratio0[g] = w / d;
            else
                ftt_rel(name, w / d, ratio0[g], 1e-2);
            CHECK(stop_at(&r, mid) == b);
            if (w > 1e-6 * mid) {
                /* z -+ 2 is quadratic in the distance to the gap's centre, about (w / f)^2:
                 * the roots' classification sees the gap while that is above round-off */
                CHECK(passes(fq, mid) == 0);
                CHECK(passes(fq, b->f_lo_hz - 10.0 * w) == 1);
                CHECK(passes(fq, b->f_hi_hz + 10.0 * w) == 1);
            }
        }
        ft_floquet_destroy(fq);
        ft_bands_result_free(&r);
        ft_cell_free(&cell);
    }
    printf("  %s: gaps found down to a relative width of %.2g\n", name, narrowest);
    ftt_le("narrowest gap found (relative width)", narrowest, 2e-9);
}

static int biperiodic(double d, ft_cell *cell)
{
    const ft_layout l = {.kind = FT_LAYOUT_BIPERIODIC, .spacings = {0.6 * (1.0 - d), 0.6 * (1.0 + d)}};
    return ft_cell_build(cell, &uic60, &chain, NULL, &l, NULL, 0) == FT_OK ? 0 : -1;
}

static int moved_support(double d, ft_cell *cell)
{
    ft_custom_support s[3];
    for (int i = 0; i < 3; i++)
        s[i] = (ft_custom_support){.x = 0.6 * i + 0.3, .support = chain};
    s[1].x += 0.6 * d;
    const ft_layout l = {.kind = FT_LAYOUT_CUSTOM, .period = 1.8, .n_custom = 3, .custom = s};
    return ft_cell_build(cell, &uic60, &chain, NULL, &l, NULL, 0) == FT_OK ? 0 : -1;
}

/* 4. Complex stopping bands (both waves propagate on either side; no count changes across
 * them). (a) The classic Timoshenko cell with its pad stiffness scaled by s: at s = 0 the rail
 * is free and its two folded waves cross (near 5608.56 and 7723.89 Hz); the supports couple
 * them, and each crossing opens into a band of width c s + O(s^2) where the pair of roots
 * leaves the real axis (their group velocities have opposite signs there: contra-directional
 * coupling). Found at the default scan (4000 points over 1 Hz - 10 kHz, a step of 2.5 Hz) for
 * s = 0.1 .. 3e-6, down to 1.1e-9 and 8.1e-10 of f, with width / s the same to 1 %. The
 * discriminant dips to about -C w^2 (C ~ 40 here: -4.4e-17 and -2.4e-17 at s = 3e-6),
 * under its double round-off (~1e-15 at 5608 Hz, ~1e-13 at 7724 Hz) below s = 1e-4 and 1e-3
 * (main stopped there, at 3.6e-8 and 2.7e-7 of f): such shallow dips are judged, and their
 * edges bisected, with the quadratic formed in binary128 from the double S (src/floquet/
 * cell_quad.c; round-off 4e-23 .. 8e-22 here). The edges are then located to the bisection's
 * edge tolerance, 1e-12 of f (that round-off over the slope of dhat at an edge, ~4 C w, moves
 * them by ~4e-14 f only); checked where the band is
 * 1e-9 wide: its centre moves as s^2 (O(s^4) beyond), so the centre at s = 3e-6 is that at
 * s = 1e-5 plus the s^2 law fitted on s = 1e-3 .. 1e-5, to 3e-12 of f (the two edges' 1e-12
 * each, and the fit's O(s^4) ~1e-15 f). The roots' double classification (ft_floquet_solve) still
 * sees the centre stop where the dip is above the double round-off (down to s = 1e-4 and 1e-3),
 * and both waves propagate 10 widths outside (1000 widths below those s, where 10 widths
 * out the pair is within the round-off of meeting).
 * (b) No band is invented where a pair only passes close by: near 9727.54 Hz the two folded
 * waves cross with group velocities of one sign (co-directional coupling), so the supports push
 * the roots apart on the real axis: dhat has a positive minimum, 2.7e-7 s^2 (measured in
 * binary128 at s = 1e-3 .. 1e-5). At s = 3e-6 and 6e-10 the roots come within 8e-9 and 1e-12
 * of meeting (dhat 2.4e-18 and 1e-25, far under the double round-off, where a double dip goes
 * below zero at single points), and no band is reported there.
 * (c) The same bands whatever the scan: on the standard cell over 3.2 - 16.5 kHz, scans of
 * 100 .. 4000 points give the bands of a 40,000-point scan, each edge within 1e-9 of f (the
 * complex edges' round-off, ~1e-10; count-detected edges agree to 1e-12). Main before this
 * test missed the 2 Hz band at 5611.3 - 5613.4 Hz at 400 points: the discriminant's local
 * minimum on that scan was 0.375, above the 1/4 it refined, and its normalisation by
 * |z1| + |z2| made it 1 wherever the two roots had opposite signs. */
static int pad_scaled(double s, ft_cell *cell)
{
    ft_support c = chain;
    c.pad.stiffness *= s;
    const ft_layout l = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    return ft_cell_build(cell, &uic60, &c, NULL, &l, NULL, 0) == FT_OK ? 0 : -1;
}

/* The stopping band within 1 Hz of fc in r, NULL if none. */
static const ft_band *stop_near(const ft_bands_result *r, double fc)
{
    const ft_band *b = NULL;
    for (size_t k = 0; k < r->n_bands; k++)
        if (r->bands[k].kind == FT_BAND_STOP && fabs(r->bands[k].f_lo_hz - fc) < 1.0)
            b = &r->bands[k];
    return b;
}

/* Both waves propagate at f. */
static int both_propagate(ft_floquet *fq, double f)
{
    ft_bloch_wave wv[2];
    return ft_floquet_solve(fq, 2.0 * FTT_PI * f, 1, wv) == FT_OK && wv[0].propagating
           && wv[1].propagating;
}

static void complex_closing(void)
{
    enum { NS = 6 };
    const double sv[NS] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 3e-6};
    const struct {
        double fc;
        int seen; /* the double classification sees the centre for sv[0 .. seen] */
    } gap[] = {{5608.5566, 3}, {7723.8869, 2}};
    const double f_pass = 9727.535; /* the co-directional crossing: no band */
    double ratio0[2] = {0}, mid[2][NS] = {{0}}, narrowest[2] = {1.0, 1.0};
    for (int e = 0; e <= NS; e++) {
        const double sc = e < NS ? sv[e] : 6e-10;
        ft_cell cell;
        ft_bands_result r;
        if (pad_scaled(sc, &cell) != 0 || bands_of(&cell, 1.0, 10000.0, 0, &r) != 0) {
            ftt_fail("pad scaled by %g: cell or bands", sc);
            return;
        }
        ft_floquet *fq = NULL;
        const ft_floquet_options o = {.f_max_hz = 10000.0};
        CHECK(ft_floquet_create(&fq, &cell, &o) == FT_OK);
        if (!ftt_require("close pass", stop_near(&r, f_pass) == NULL, "no band invented"))
            printf("    s = %g: a stopping band near %g Hz\n", sc, f_pass);
        for (int g = 0; g < 2 && fq && e < NS; g++) {
            const ft_band *b = stop_near(&r, gap[g].fc);
            if (!ftt_require("complex band", b != NULL, "found at the default scan")) {
                printf("    s = %g: no stopping band near %g Hz\n", sc, gap[g].fc);
                continue;
            }
            const double w = b->f_hi_hz - b->f_lo_hz;
            mid[g][e] = 0.5 * (b->f_lo_hz + b->f_hi_hz);
            narrowest[g] = fmin(narrowest[g], w / mid[g][e]);
            if (e == 0)
                ratio0[g] = w / sc;
            else
                ftt_rel("complex band width / s", w / sc, ratio0[g], 1e-2);
            /* a complex band: both waves propagate outside it, none at its centre */
            if (e <= gap[g].seen)
                CHECK(passes(fq, mid[g][e]) == 0);
            const double out = e <= gap[g].seen ? 10.0 * w : 1000.0 * w;
            CHECK(both_propagate(fq, mid[g][e] - out) && both_propagate(fq, mid[g][e] + out));
        }
        ft_floquet_destroy(fq);
        ft_bands_result_free(&r);
        ft_cell_free(&cell);
    }
    for (int g = 0; g < 2; g++) {
        /* the centre's law c0 + c1 s + c2 s^2 through s = 1e-3, 1e-4, 1e-5 (Lagrange),
         * carried on to s = 3e-6 */
        double pred = 0.0;
        for (int i = 2; i <= 4; i++) {
            double l = 1.0;
            for (int j = 2; j <= 4; j++)
                if (j != i)
                    l *= (sv[5] - sv[j]) / (sv[i] - sv[j]);
            pred += l * mid[g][i];
        }
        printf("  centres at s = 1e-3 .. 3e-6: %.12f %.12f %.12f %.12f Hz\n", mid[g][2], mid[g][3],
               mid[g][4], mid[g][5]);
        ftt_close("complex band centre at s = 3e-6 (its law in s)", mid[g][5], pred, 3e-12, 0.0);
        printf("  complex band near %g Hz: found down to s = %g, width %.2g of f\n", gap[g].fc,
               sv[NS - 1], narrowest[g]);
        ftt_le("narrowest complex band found (relative width)", narrowest[g], 1.2e-9);
    }
}

/* 5. The same complex bands on a banded cell (issue 16, item 1): the classic cell of part 4
 * taken twice (a custom cell of 1.2 m, identical supports at 0.3 and 0.9 m, pads scaled by s).
 * Its Bloch factor is the classic one squared, so it has the classic cell's bands, the complex
 * ones near 5608.56 and 7723.89 Hz of width c s + O(s^2) with the classic cell's c. Its interior
 * system has 28 unknowns there (banded LU, against the classic cell's dense 14); its shallow
 * dips are judged on the double S with the quadratic formed in binary128 as there (cell_quad.c;
 * dhat to ~2e-23 .. 4e-21, against ~1e-13 in doubles, which found these bands only down to
 * 4e-7 and 2.7e-8 of f, the first 10 % too wide at s = 1e-3). Checked: found at the default scan
 * (over 5 - 10 kHz) for s = 1e-2 .. 3e-6, down to about 1e-9 of f, width / s that of the
 * classic cell at s = 1e-2 to 1 % (part 4's law); no band near 9727.54 Hz, where the two waves
 * pass close by, at s = 1e-2 .. 3e-6 and at s = 6e-10, where the roots come within ~1e-25 of
 * meeting, far under this path's round-off (~4e-21 there: such a dip can go below zero at
 * single points; the two-sided rule at offsets of 1e-11 f, where the smooth rise ~1e-20 is
 * above that round-off, rejects it). */
static int two_pads_scaled(double s, ft_cell *cell)
{
    ft_support c = chain;
    c.pad.stiffness *= s;
    ft_custom_support sp[2] = {{.x = 0.3, .support = c}, {.x = 0.9, .support = c}};
    const ft_layout l = {.kind = FT_LAYOUT_CUSTOM, .period = 1.2, .n_custom = 2, .custom = sp};
    return ft_cell_build(cell, &uic60, &c, NULL, &l, NULL, 0) == FT_OK ? 0 : -1;
}

static void complex_banded(void)
{
    enum { NS = 5 };
    const double sv[NS] = {1e-2, 1e-3, 1e-4, 1e-5, 3e-6};
    const double fc[2] = {5608.5566, 7723.8869}, f_pass = 9727.535;
    double ratio0[2] = {0}, narrowest[2] = {1.0, 1.0};
    for (int e = -1; e <= NS; e++) {
        const double s = e < 0 ? sv[0] : e < NS ? sv[e] : 6e-10;
        const char *what = e < 0 ? " (the classic cell)" : "";
        ft_cell cell;
        ft_bands_result r;
        if ((e < 0 ? pad_scaled(s, &cell) : two_pads_scaled(s, &cell)) != 0
            || bands_of(&cell, 5000.0, 10000.0, 0, &r) != 0) {
            ftt_fail("two supports, pads scaled by %g: cell or bands", s);
            return;
        }
        if (!ftt_require("close pass (banded)", stop_near(&r, f_pass) == NULL, "no band invented"))
            printf("    s = %g%s: a stopping band near %g Hz\n", s, what, f_pass);
        for (int g = 0; g < 2 && e < NS; g++) {
            const ft_band *b = stop_near(&r, fc[g]);
            if (!ftt_require("complex band (banded)", b != NULL, "found at the default scan")) {
                printf("    s = %g%s: no stopping band near %g Hz\n", s, what, fc[g]);
                continue;
            }
            const double w = b->f_hi_hz - b->f_lo_hz, mid = 0.5 * (b->f_lo_hz + b->f_hi_hz);
            if (e < 0) {
                ratio0[g] = w / s;
                continue;
            }
            narrowest[g] = fmin(narrowest[g], w / mid);
            ftt_rel("two supports: band width / s against the classic cell's", w / s, ratio0[g],
                    1e-2);
        }
        ft_bands_result_free(&r);
        ft_cell_free(&cell);
    }
    for (int g = 0; g < 2; g++) {
        printf("  two supports (banded): complex band near %g Hz found down to %.2g of f\n", fc[g],
               narrowest[g]);
        ftt_le("narrowest complex band found, banded cell (relative width)", narrowest[g], 1.2e-9);
    }
}

/* 5 (continued). The shallow dips' quadratic in binary128 is formed from the solve's own S where
 * the last condensation of the cut was undamped at that very omega (the band finder solves, then
 * asks there), and from an undamped condensation made again otherwise. Both must give the same
 * bits: dhat, zstar, the roots and real_pair, at the three meetings of parts 4 and 5 (s = 3e-6)
 * and 1e-9 of f either side, on the classic cell (a dense interior system, 14 unknowns) and on
 * the two classic supports (banded, 28), each (a) just after ft__floquet_solve_count, (b) after a
 * damped condensation at the same omega (whose S, with the pads' and ballast's loss factors, is
 * not the undamped one: it must be condensed again) and (c) after (b)'s own undamped
 * condensation (read as in (a)). */
static void quad_reads_solve_S(void)
{
    int same = 1, n = 0;
    for (int two = 0; two <= 1; two++) {
        ft_cell cell;
        ft_floquet *fq = NULL;
        const ft_floquet_options o = {.f_max_hz = 10000.0};
        if ((two ? two_pads_scaled(3e-6, &cell) : pad_scaled(3e-6, &cell)) != 0
            || ft_floquet_create(&fq, &cell, &o) != FT_OK) {
            ftt_fail("pads scaled by 3e-6: cell or solver");
            ft_floquet_destroy(fq);
            return;
        }
        const double fc[3] = {5608.5566, 7723.8869, 9727.535};
        for (int g = 0; g < 3; g++)
            for (int k = -1; k <= 1; k++) {
                const double omega = 2.0 * FTT_PI * fc[g] * (1.0 + 1e-9 * k);
                ft_bloch_wave w[2];
                long cnt[2];
                if (ft__floquet_solve_count(fq, omega, w, cnt) != FT_OK) {
                    ftt_fail("solve at %g Hz", omega / (2.0 * FTT_PI));
                    continue;
                }
                ft_floquet *cut = ft__floquet_cut(fq);
                CHECK((cut->n_int > DENSE_MAX) == two); /* the dense LU, then the banded one */
                double d[3], zs[3];
                double complex z[3][2];
                int rp[3], how[3];
                how[0] = ft__floquet_pair_quad(cut, omega, &d[0], &zs[0], z[0], &rp[0]);
                CHECK(ft__floquet_condense(cut, omega, 0) == FT_OK);
                CHECK(cimag(ft_floquet_cut_stiffness(cut)[0]) != 0.0); /* a damped S now */
                how[1] = ft__floquet_pair_quad(cut, omega, &d[1], &zs[1], z[1], &rp[1]);
                how[2] = ft__floquet_pair_quad(cut, omega, &d[2], &zs[2], z[2], &rp[2]);
                for (int j = 0; j < 3; j++) {
                    CHECK(how[j] == 0);
                    same &= memcmp(&d[j], &d[0], sizeof d[0]) == 0
                            && memcmp(&zs[j], &zs[0], sizeof zs[0]) == 0
                            && memcmp(z[j], z[0], sizeof z[0]) == 0 && rp[j] == rp[0];
                }
                n++;
            }
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
    }
    if (!ftt_require("binary128 quadratic on the solve's S", same && n == 18,
                     "the bits of an undamped condensation made again"))
        printf("    %d of 18 frequencies solved\n", n);
    printf("  dhat from the solve's S = from a new condensation, bit for bit, at %d frequencies\n",
           n);
}

static void complex_any_scan(void)
{
    const ft_layout l = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&uic60, &chain, NULL, &l);
    ft_bands_result ref;
    if (bands_of(&cell, 3200.0, 16500.0, 40000, &ref) != 0) {
        ft_cell_free(&cell);
        return;
    }
    size_t n_complex = 0;
    for (size_t k = 0; k < ref.n_bands; k++)
        n_complex += ref.bands[k].kind == FT_BAND_STOP && ref.bands[k].f_lo_hz > 5500.0
                     && ref.bands[k].f_hi_hz < 5700.0;
    CHECK(n_complex == 1); /* the 5611.3 - 5613.4 Hz band is in the reference */
    const size_t scans[] = {100, 400, 1000, 4000};
    for (size_t i = 0; i < sizeof scans / sizeof scans[0]; i++) {
        ft_bands_result r;
        if (bands_of(&cell, 3200.0, 16500.0, scans[i], &r) != 0)
            break;
        if (!ftt_require("coarse scan", r.n_bands == ref.n_bands, "the 40,000-point scan's bands"))
            printf("    %zu points: %zu bands, the reference %zu\n", scans[i], r.n_bands,
                   ref.n_bands);
        for (size_t k = 0; k + 1 < r.n_bands && r.n_bands == ref.n_bands; k++) {
            CHECK(r.bands[k].kind == ref.bands[k].kind);
            ftt_rel("coarse scan edge", r.bands[k].f_hi_hz, ref.bands[k].f_hi_hz, 1e-9);
        }
        ft_bands_result_free(&r);
    }
    printf("  classic 3.2-16.5 kHz: %zu bands at 100 .. 4000 scan points as at 40,000\n",
           ref.n_bands);
    ft_bands_result_free(&ref);
    ft_cell_free(&cell);
}

/* Every default edge in [f0, f1] against a plain scan of n_fine points. */
static void against_fine_scan(const char *name, const ft_cell *cell, double f0, double f1,
                              size_t n_fine)
{
    const double h = (f1 - f0) / (double)n_fine;
    ft_bands_result r;
    ft_floquet *fq = NULL;
    const ft_floquet_options o = {.f_max_hz = f1};
    if (bands_of(cell, f0, f1, 0, &r) != 0 || ft_floquet_create(&fq, cell, &o) != FT_OK)
        return;
    size_t n_ref = 0, unmatched = 0;
    int prev = passes(fq, f0);
    for (size_t i = 1; i <= n_fine; i++) {
        const double f = f0 + (f1 - f0) * (double)i / (double)n_fine;
        const int s = passes(fq, f);
        if (s < 0) {
            ftt_fail("%s: solve at %g Hz", name, f);
            break;
        }
        if (s != prev) {
            n_ref++;
            int found = 0;
            for (size_t k = 1; k < r.n_bands; k++)
                found |= fabs(r.bands[k].f_lo_hz - (f - 0.5 * h)) <= 0.5 * h * (1.0 + 1e-9);
            if (!found) {
                unmatched++;
                printf("    %s: the fine scan changes state near %.6f Hz, no edge there\n", name, f);
            }
        }
        prev = s;
    }
    CHECK(unmatched == 0);
    /* the other way: each edge is a change of state the fine scan saw, or bounds a band
     * narrower than its step */
    size_t extra = 0;
    for (size_t k = 1; k < r.n_bands; k++) {
        const double e = r.bands[k].f_lo_hz;
        const int below = passes(fq, e - h), above = passes(fq, e + h);
        if (below != above)
            continue;
        const ft_band *nb = r.bands[k].f_hi_hz - e < h ? &r.bands[k] : &r.bands[k - 1];
        if (nb->f_hi_hz - nb->f_lo_hz < h
            && passes(fq, 0.5 * (nb->f_lo_hz + nb->f_hi_hz)) == (nb->kind == FT_BAND_PASS))
            continue;
        extra++;
        printf("    %s: an edge at %.9f Hz that the fine scan does not see\n", name, e);
    }
    CHECK(extra == 0);
    printf("  %s, %g-%g Hz: %zu edges, %zu changes of state on the fine scan\n", name, f0, f1,
           r.n_bands - 1, n_ref);
    ft_floquet_destroy(fq);
    ft_bands_result_free(&r);
}

static void shipped_layouts(size_t n_fine)
{
    ft_support df = chain; /* a sleeper that pitches between its two fasteners */
    df.sleeper_pitch_inertia = 4.0;
    df.sleeper_mass = 200.0;
    ft_support soft = chain;
    soft.pad.stiffness = 60e6;
    ft_custom_support cs[2] = {{.x = 0.0, .support = chain}, {.x = 0.55, .support = soft}};
    const struct {
        const char *name;
        ft_beam_theory beam;
        ft_layout l;
        const ft_support *s;
    } cases[] = {
        {"classic", FT_BEAM_TIMOSHENKO, {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6}, &chain},
        {"classic (Euler-Bernoulli)", FT_BEAM_EULER_BERNOULLI,
         {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6}, &chain},
        {"bi-periodic", FT_BEAM_TIMOSHENKO, {.kind = FT_LAYOUT_BIPERIODIC, .spacings = {0.5, 0.7}},
         &chain},
        {"v-shaped", FT_BEAM_TIMOSHENKO,
         {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 10, .gauge = 1.5}, &chain},
        {"double-fastener", FT_BEAM_TIMOSHENKO,
         {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65, .fastener_gap = 0.25}, &df},
        {"custom", FT_BEAM_TIMOSHENKO,
         {.kind = FT_LAYOUT_CUSTOM, .period = 1.2, .n_custom = 2, .custom = cs}, &chain},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const ft_rail rail = ftt_uic60(cases[i].beam);
        ft_cell cell = ftt_cell_or_exit(&rail, cases[i].s, NULL, &cases[i].l);
        against_fine_scan(cases[i].name, &cell, 1.0, 3000.0, n_fine);
        /* above the rail's shear cut-off (5.15 kHz) two waves propagate, and their roots can
         * meet and leave the real axis: the complex stopping bands of part 4 */
        if (cases[i].beam == FT_BEAM_TIMOSHENKO)
            against_fine_scan(cases[i].name, &cell, 3000.0, 12000.0, n_fine);
        ft_cell_free(&cell);
    }
}

int main(void)
{
    const double bi_gaps[] = {141.106, 442.5316, 1978.6135};
    closing("bi-periodic 0.6 (1 -+ d)", biperiodic, bi_gaps, 3);
    /* a three-support cell folds the classic bands at theta = 2 pi / 3: gaps open at the
     * frequencies where the classic wave has cos(theta) = -1/2 (found on the d = 1e-3 cell) */
    ft_cell c3;
    if (moved_support(1e-3, &c3) == 0) {
        ft_bands_result r;
        double g3[8];
        int n3 = 0;
        if (bands_of(&c3, 1.0, 3000.0, 0, &r) == 0) {
            for (size_t k = 1; k + 1 < r.n_bands && n3 < 8; k++)
                if (r.bands[k].kind == FT_BAND_STOP
                    && r.bands[k].f_hi_hz - r.bands[k].f_lo_hz < 2e-3 * r.bands[k].f_lo_hz)
                    g3[n3++] = r.bands[k].f_lo_hz;
            ft_bands_result_free(&r);
        }
        ft_cell_free(&c3);
        CHECK(n3 >= 2);
        closing("three supports, the middle one moved by 0.6 d", moved_support, g3, n3);
    }
    complex_closing();
    complex_banded();
    quad_reads_solve_S();
    complex_any_scan();
    shipped_layouts(400000);
    return ftt_summary("band_finding");
}
