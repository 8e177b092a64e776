/* Two-rail band edges by count (issue 16 item 1 for two rails; docs/theory-two-rail.md, "Band
 * edges by count"):
 * 1. every shipped two-rail layout (classic with a rigid sleeper, with the concrete monoblock
 *    beam, the beam on zoned ballast with under-sleeper pads; v-shaped sleepers of 10 degrees
 *    and a track offset on its sleepers, neither symmetric: all eight waves on one line) against
 *    a plain scan 100 times finer written here: in every step of the fine scan the number of
 *    edges found is odd where the scan sees the state change and even where not (a band
 *    narrower than the fine step, found by the counts, is the even case). The v-shaped track
 *    has a complex stopping band of 0.32 Hz at 2282.4 Hz beside a count change, where the
 *    roots move fast (the finder's sub-steps of such intervals, edges.c, find it);
 * 2. stopping bands that close continuously: a bi-periodic cell of spacings 0.6 (1 -+ d) folds
 *    the classic cell for d = 0, whose folded bands touch; for d > 0 each touching point opens
 *    into a gap of width c d + O(d^2) (first-order perturbation). At the default scan the same
 *    gaps are found for d = 1e-4 .. 1e-8 (relative widths down to about 1e-9; the beam
 *    sleeper's smallest ones to 4e-12) and width / d is the same at every d to 1 % where the
 *    width is above 5e-10 of the frequency (the edges are exact to 1e-12 relative: 2e-3 of
 *    it), for the rigid and the beam sleeper, symmetric and antisymmetric family. (The track
 *    of both rails on one line has no such gap: where one wave's folded bands touch, another
 *    passes.)
 * 3. the split is exact for the counts: the symmetric and antisymmetric families' counts (closed
 *    periodically and anti-periodically) add up to those of the line of both rails (no_split),
 *    at 300 frequencies, for the rigid sleeper, the beam sleeper and the zoned bed with USP
 *    (each family's sleeper count on its own reflection subspace, count.c), and never
 *    decrease with the frequency. */
#include "trt.h"
/* after trt.h (<math.h>): the library's internal hooks, for check 3 */
#include "track/count.h"

static const ft_rail uic60 = FTT_UIC60;

static ft_track_bands_result bands_of(const ft_track_cell *cell, double f0, double f1,
                                      size_t scan, int *ok)
{
    ft_bands_request rq;
    ft_bands_request_defaults(&rq);
    rq.f_min = f0;
    rq.f_max = f1;
    rq.points = 2;
    rq.edge_scan_points = scan;
    ft_track_bands_plan *p = NULL;
    ft_track_bands_result r;
    memset(&r, 0, sizeof r);
    char err[256] = "";
    *ok = ft_track_bands_plan_create(&p, cell, &rq, err, sizeof err) == FT_OK
          && ft_track_bands_execute(p, &r) == FT_OK;
    if (!*ok)
        ftt_fail("two-rail bands: %s %s", err, ft_track_bands_errmsg(p));
    ft_track_bands_plan_destroy(p);
    return r;
}

/* The state of set s (0 all, 1 symmetric, 2 antisymmetric) at f from the waves alone. */
static int passes(ft_track_floquet *fq, int s, double f)
{
    ft_track_wave w[FT_TRACK_WAVES];
    if (ft_track_floquet_solve(fq, 2.0 * FTT_PI * f, 1, w) != FT_OK
        && ft_track_floquet_solve(fq, 2.0 * FTT_PI * f * (1.0 + 1e-13), 1, w) != FT_OK)
        return -1;
    int np = 0;
    for (int k = 0; k < FT_TRACK_WAVES; k++)
        if (w[k].propagating
            && (s == 0 || (s == 1) == (w[k].family != FT_FAMILY_ANTISYMMETRIC)))
            np++;
    return np > 0;
}

/* The states of a plain scan of nf steps over (f0, f1), each set (s = 0 .. n_sets - 1) at
 * st[s * (nf + 1) + i]; -1 where the waves cannot be solved. */
static signed char *plain_scan(ft_track_floquet *fq, int n_sets, double f0, double f1, size_t nf)
{
    signed char *st = malloc((size_t)n_sets * (nf + 1));
    for (int s = 0; st && s < n_sets; s++)
        for (size_t i = 0; i <= nf; i++) {
            const double f = i == nf ? f1 : f0 + (f1 - f0) * (double)i / (double)nf;
            st[(size_t)s * (nf + 1) + i] = (signed char)passes(fq, s, f);
        }
    return st;
}

/* The edges of r against the plain scan: in every fine step the number of edges found is odd
 * where the scan sees the state change and even where not (a band narrower than the fine
 * step, found by the counts, is the even case). Returns the mismatches. */
static size_t fine_mismatch(const char *name, const ft_track_bands_result *r,
                            const signed char *st, double f0, double f1, size_t nf,
                            size_t *changes, size_t *narrow)
{
    size_t bad = 0;
    *changes = *narrow = 0;
    for (int s = 0; s < (r->split ? 3 : 1); s++) {
        const ft_band *b = r->bands[s];
        const size_t nb = r->n_bands[s];
        const signed char *ss = st + (size_t)s * (nf + 1);
        size_t k = 1; /* the next edge: b[k].f_lo_hz, k < nb */
        int prev = ss[0];
        bad += prev != (b[0].kind == FT_BAND_PASS);
        for (size_t i = 1; i <= nf; i++) {
            const double fa = f0 + (f1 - f0) * (double)(i - 1) / (double)nf;
            const double fb = i == nf ? f1 : f0 + (f1 - f0) * (double)i / (double)nf;
            const int cur = ss[i];
            size_t m = 0;
            while (k < nb && b[k].f_lo_hz <= fb) {
                m++;
                k++;
            }
            if (cur < 0) {
                bad++;
                break;
            }
            *changes += cur != prev;
            *narrow += cur == prev && m > 0;
            if ((m % 2 == 1) != (cur != prev)) {
                bad++;
                printf("     %s set %d: %zu edges in (%.9g, %.9g] Hz, state %d -> %d\n", name, s,
                       m, fa, fb, prev, cur);
            }
            prev = cur;
        }
    }
    return bad;
}

/* The largest relative difference of the edges of r and ref, INFINITY if their bands differ in
 * number or kind. */
static double edges_diff(const ft_track_bands_result *r, const ft_track_bands_result *ref)
{
    double worst = 0.0;
    for (int s = 0; s < (r->split ? 3 : 1); s++) {
        if (r->n_bands[s] != ref->n_bands[s])
            return INFINITY;
        for (size_t k = 0; k < r->n_bands[s]; k++) {
            const ft_band *a = &r->bands[s][k], *b = &ref->bands[s][k];
            if (a->kind != b->kind)
                return INFINITY;
            worst = fmax(worst, fabs(a->f_lo_hz - b->f_lo_hz) / b->f_lo_hz);
            worst = fmax(worst, fabs(a->f_hi_hz - b->f_hi_hz) / b->f_hi_hz);
        }
    }
    return worst;
}

/* Checks 1 and 4 for one cell: the finder at 1000 scan points against a plain scan of
 * 100,000 written here (check 1), and at the other scans against the same plain scan, with
 * the same edges as at 1000 to 2e-12 (check 4). */
static void against_fine_scan(const char *name, const ft_track_cell *cell, double f0, double f1)
{
    enum { SCAN = 1000, FINE = 100 };
    static const size_t others[] = {100, 200, 333, 500, 2000, 4000};
    int ok;
    ft_track_bands_result r = bands_of(cell, f0, f1, SCAN, &ok);
    if (!ok)
        return;
    ft_track_floquet *fq = NULL;
    char err[256];
    const ft_track_floquet_options fo = {.f_max_hz = f1};
    if (ft_track_floquet_create(&fq, cell, &fo, err, sizeof err) != FT_OK) {
        ftt_fail("%s: floquet: %s", name, err);
        ft_track_bands_result_free(&r);
        return;
    }
    const size_t nf = (size_t)FINE * SCAN;
    signed char *st = plain_scan(fq, r.split ? 3 : 1, f0, f1, nf);
    ft_track_floquet_destroy(fq);
    if (!st) {
        ftt_fail("%s: out of memory", name);
        ft_track_bands_result_free(&r);
        return;
    }
    size_t changes, narrow;
    const size_t bad = fine_mismatch(name, &r, st, f0, f1, nf, &changes, &narrow);
    char what[160], detail[160];
    snprintf(what, sizeof what, "%s: edges = fine scan", name);
    snprintf(detail, sizeof detail, "%zu changes, %zu narrow bands in a fine step, %zu x %zu "
             "points", changes, narrow, (size_t)SCAN, (size_t)FINE);
    ftt_require(what, bad == 0, detail);
    /* Check 4. Every edge is the middle of a bisection bracket of at most 1e-12 of f around
     * the frequency where the computed state changes (edge_tolerance), so two scans' edges
     * differ by at most 1e-12 plus the spread of that frequency by round-off: the counts'
     * inertia and the discriminant's zero (about 1e-13 over its slope), bounded here by
     * another 1e-12 (measured: at most 7.3e-13 over 100 .. 4000 points). */
    double worst = 0.0;
    size_t bad4 = 0;
    for (size_t j = 0; j < sizeof others / sizeof others[0]; j++) {
        ft_track_bands_result q = bands_of(cell, f0, f1, others[j], &ok);
        if (!ok)
            break;
        size_t c2, n2;
        const size_t b2 = fine_mismatch(name, &q, st, f0, f1, nf, &c2, &n2);
        const double d = edges_diff(&q, &r);
        if (b2 || !(d <= 2e-12))
            printf("     %s at %zu scan points: %zu fine-scan mismatches, edges differ by %.3g\n",
                   name, others[j], b2, d);
        bad4 += b2;
        worst = fmax(worst, d);
        ft_track_bands_result_free(&q);
    }
    snprintf(what, sizeof what, "%s: 100 .. 4000 scan points = fine scan", name);
    snprintf(detail, sizeof detail, "%zu fine-scan mismatches; edges against %d points",
             bad4, SCAN);
    ftt_within(what, bad4 ? INFINITY : worst, 2e-12, detail);
    free(st);
    ft_track_bands_result_free(&r);
}

/* The stopping bands of set s narrower than d of their frequency (the gaps that close). */
static size_t gaps(const ft_track_bands_result *r, int s, double d, double *fc, double *w,
                   size_t max)
{
    size_t n = 0;
    for (size_t k = 0; k < r->n_bands[s]; k++) {
        const ft_band *b = &r->bands[s][k];
        const double c = 0.5 * (b->f_lo_hz + b->f_hi_hz), h = b->f_hi_hz - b->f_lo_hz;
        if (b->kind == FT_BAND_STOP && h < d * c && n < max) {
            fc[n] = c;
            w[n++] = h;
        }
    }
    return n;
}

/* Check 2 for one track on the bi-periodic layout. */
static void closing_gaps(const char *name, const ft_track *tk, int s)
{
    enum { MAXG = 16 };
    const double ds[] = {1e-4, 1e-6, 1e-7, 1e-8};
    double fc0[MAXG], w0[MAXG];
    size_t n0 = 0;
    double worst = 0.0, narrowest = INFINITY;
    const ft_support pad = trt_pad();
    for (size_t i = 0; i < sizeof ds / sizeof ds[0]; i++) {
        const double d = ds[i];
        const ft_layout lay = {.kind = FT_LAYOUT_BIPERIODIC,
                               .spacings = {0.6 * (1.0 - d), 0.6 * (1.0 + d)}};
        ft_track_cell cell = trt_cell(&uic60, &pad, &lay, tk);
        int ok;
        ft_track_bands_result r = bands_of(&cell, 10.0, 2000.0, 0, &ok);
        ft_track_cell_free(&cell);
        if (!ok)
            return;
        double fc[MAXG], w[MAXG];
        const size_t n = gaps(&r, s, d, fc, w, MAXG);
        ft_track_bands_result_free(&r);
        if (i == 0) {
            n0 = n;
            memcpy(fc0, fc, sizeof fc);
            memcpy(w0, w, sizeof w);
            ftt_expect(n0 > 0, "%s: no gap at d = %g", name, d);
            continue;
        }
        if (!ftt_expect(n == n0, "%s: %zu gaps at d = %g, %zu at d = %g", name, n, d, n0, ds[0]))
            return;
        for (size_t k = 0; k < n; k++) {
            ftt_expect(fabs(fc[k] - fc0[k]) < 1e-3 * fc0[k], "%s: gap %zu at %g Hz, was %g", name,
                       k, fc[k], fc0[k]);
            /* the law checked where the edges' 1e-12 are below 2e-3 of the width */
            if (w[k] > 5e-10 * fc[k])
                worst = fmax(worst, fabs((w[k] / d) / (w0[k] / ds[0]) - 1.0));
            narrowest = fmin(narrowest, w[k] / fc[k]);
        }
    }
    char what[160], detail[120];
    snprintf(what, sizeof what, "%s: %zu closing gaps, width / d constant", name, n0);
    snprintf(detail, sizeof detail, "d = 1e-4 .. 1e-8, narrowest %.2g relative", narrowest);
    ftt_within(what, worst, 0.01, detail);
    ftt_expect(narrowest < 3e-9, "%s: the narrowest gap is %g relative", name, narrowest);
}

/* Check 5: the v-shaped track of angle a folds the classic track at a = 0 (period 1.2 m),
 * whose folded bands touch; for a > 0 the touching points near 304.4 and 2282.4 Hz open into
 * stopping bands of width c a + O(a^2) on the line of all eight waves (no split: the track is
 * not symmetric), bounded by complex edges (two roots meeting inside (-2, 2)) or a complex
 * edge and a count edge. Found on a scan of 100 points over 20 and 15 Hz (steps of 0.2 and
 * 0.15 Hz, wider than every band here) for a = 0.1 .. 1e-6 degrees, one stopping band in each
 * window, width / a the same at every a to 1 % where the width is above 5e-10 of the frequency
 * (the edges are exact to 1e-12 relative: 2e-3 of it; the O(a^2) term is 1e-3 of it at 0.1
 * degrees, measured). */
static void closing_vshaped(const ft_track *tk)
{
    static const double angles[] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    static const double win[2][2] = {{295.0, 315.0}, {2275.0, 2290.0}};
    const ft_support pad = trt_pad();
    for (int g = 0; g < 2; g++) {
        double c0 = 0.0, worst = 0.0, narrowest = INFINITY;
        size_t found = 0;
        for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++) {
            const ft_layout lay = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6,
                                   .angle_deg = angles[i]};
            ft_track_cell cell = trt_cell(&uic60, &pad, &lay, tk);
            int ok;
            ft_track_bands_result r = bands_of(&cell, win[g][0], win[g][1], 100, &ok);
            ft_track_cell_free(&cell);
            if (!ok)
                return;
            double fc[4], w[4];
            const size_t n = r.split ? 0 : gaps(&r, 0, 1.0, fc, w, 4);
            ft_track_bands_result_free(&r);
            if (!ftt_expect(n == 1, "v-shaped at %g degrees: %zu stopping bands in %g .. %g Hz",
                            angles[i], n, win[g][0], win[g][1]))
                continue;
            found++;
            narrowest = fmin(narrowest, w[0] / fc[0]);
            if (i == 0)
                c0 = w[0] / angles[i];
            else if (w[0] > 5e-10 * fc[0])
                worst = fmax(worst, fabs((w[0] / angles[i]) / c0 - 1.0));
        }
        char what[160], detail[160];
        snprintf(what, sizeof what, "v-shaped: the band near %g Hz closes, width / angle "
                 "constant", win[g][0]);
        snprintf(detail, sizeof detail, "%zu of 6 angles 0.1 .. 1e-6 deg, width %.3g Hz/deg, "
                 "narrowest %.2g relative", found, c0, narrowest);
        ftt_within(what, found == 6 ? worst : INFINITY, 0.01, detail);
    }
}

/* The counts of line i of a cell solved split or not. */
static int counts_at(ft_track_floquet *fq, ft__tr_counter *c, int i, double f, long n[2])
{
    ft__tr_waves w;
    if (ft__tr_count_line(c, i, 2.0 * FTT_PI * f, &w, n) == FT_OK)
        return 0;
    (void)fq;
    return ft__tr_count_line(c, i, 2.0 * FTT_PI * f * (1.0 + 1e-13), &w, n) == FT_OK ? 0 : -1;
}

/* Check 3 for one symmetric cell. */
static void split_counts(const char *name, const ft_track_cell *cell)
{
    ft_track_floquet *fs = NULL, *fa = NULL;
    ft__tr_counter *cs = NULL, *ca = NULL;
    char err[256] = "";
    const ft_track_floquet_options os = {.f_max_hz = 3000.0};
    const ft_track_floquet_options oa = {.f_max_hz = 3000.0, .no_split = 1};
    if (ft_track_floquet_create(&fs, cell, &os, err, sizeof err) != FT_OK
        || ft_track_floquet_create(&fa, cell, &oa, err, sizeof err) != FT_OK
        || ft__tr_counter_create(&cs, fs, err, sizeof err) != FT_OK
        || ft__tr_counter_create(&ca, fa, err, sizeof err) != FT_OK) {
        ftt_fail("%s: %s", name, err);
    } else {
        size_t bad = 0;
        long prev[2] = {0, 0}, top[2] = {0, 0};
        for (int k = 1; k <= 300; k++) {
            const double f = 10.0 * k;
            long s0[2], s1[2], a[2];
            if (counts_at(fs, cs, 0, f, s0) || counts_at(fs, cs, 1, f, s1)
                || counts_at(fa, ca, 0, f, a)) {
                bad++;
                continue;
            }
            for (int j = 0; j < 2; j++) {
                if (s0[j] + s1[j] != a[j] || a[j] < prev[j]) {
                    bad++;
                    printf("     %s at %g Hz (%s): %ld + %ld, both rails %ld (before %ld)\n",
                           name, f, j ? "anti-periodic" : "periodic", s0[j], s1[j], a[j],
                           prev[j]);
                }
                prev[j] = a[j];
                top[j] = a[j];
            }
        }
        char what[160], detail[80];
        snprintf(what, sizeof what, "%s: family counts add up to both rails'", name);
        snprintf(detail, sizeof detail, "300 frequencies, %ld / %ld at 3 kHz", top[0], top[1]);
        ftt_require(what, bad == 0, detail);
    }
    ft__tr_counter_destroy(cs);
    ft__tr_counter_destroy(ca);
    ft_track_floquet_destroy(fs);
    ft_track_floquet_destroy(fa);
}

int main(void)
{
    const ft_support half = FTT_CHAIN;
    ft_track rigid = {.gauge = TRT_GAUGE};
    rigid.sleeper = trt_rigid(&half);
    ft_track beam = {.gauge = TRT_GAUGE};
    beam.sleeper = trt_beam(FT_BEAM_TIMOSHENKO);
    /* under-sleeper-pads.yaml: zoned ballast and a USP */
    ft_track usp = beam;
    usp.sleeper.n_bed = 3;
    usp.sleeper.bed[0] = (ft_bed_zone){-1.3, -0.5, {6e7, 1.0, 0.0}};
    usp.sleeper.bed[1] = (ft_bed_zone){-0.5, 0.5, {3e7, 1.0, 0.0}};
    usp.sleeper.bed[2] = (ft_bed_zone){0.5, 1.3, {6e7, 1.0, 0.0}};
    usp.sleeper.has_usp = 1;
    usp.sleeper.usp = (ft_spring){50e6, 0.1, 0.0};
    ft_track offset = rigid;
    offset.offset = 0.1;
    const ft_support pad = trt_pad();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_layout vs = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 10.0};
    /* the finder at 1000 points (a step of 3 Hz, four times the default), the plain scan at
     * 100,000; the finder at 100 .. 4000 points against both */
    const struct {
        const char *name;
        const ft_layout *lay;
        const ft_track *tk;
    } cases[] = {{"classic, rigid sleeper", &classic, &rigid},
                 {"classic, beam sleeper", &classic, &beam},
                 {"classic, zoned bed and USP", &classic, &usp},
                 {"v-shaped, beam sleeper", &vs, &beam},
                 {"classic, offset track", &classic, &offset}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (getenv("H20_ONLY") && !strstr(cases[i].name, getenv("H20_ONLY")))
            continue;
        ft_track_cell cell = trt_cell(&uic60, &pad, cases[i].lay, cases[i].tk);
        against_fine_scan(cases[i].name, &cell, 10.0, 3000.0);
        ft_track_cell_free(&cell);
    }
    for (size_t i = 0; i < 3; i++) {
        ft_track_cell cell = trt_cell(&uic60, &pad, cases[i].lay, cases[i].tk);
        split_counts(cases[i].name, &cell);
        ft_track_cell_free(&cell);
    }
    closing_gaps("bi-periodic, rigid: symmetric family", &rigid, 1);
    closing_gaps("bi-periodic, rigid: antisymmetric family", &rigid, 2);
    closing_gaps("bi-periodic, beam: symmetric family", &beam, 1);
    closing_gaps("bi-periodic, beam: antisymmetric family", &beam, 2);
    closing_vshaped(&beam);
    return ftt_summary("test_tr_count");
}
