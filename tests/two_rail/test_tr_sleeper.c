/* The sleeper models against closed forms and limits (issue 14, second group of checks):
 *  (a) free-free bending modes of a beam sleeper on a uniform Winkler bed: Euler-Bernoulli
 *      omega_n^2 = (EI (beta_n / l)^4 + k_w) / (rho A), beta_n the roots of
 *      cos(beta) cosh(beta) = 1 (found here by bisection), plus the heave and roll modes at
 *      omega^2 = k_w / (rho A); a hinge at the centre: three rigid-body modes there (heave,
 *      roll, the V of the halves), the symmetric bending modes of the free-free half (length
 *      l/2) and the whole beam's antisymmetric ones; an intact joint off the centre changes
 *      nothing. Tolerance 1e-10 for a simple mode (bisection of an exact Wittrick-Williams count
 *      to 1e-12), 1e-8 for the coincident rigid-body modes (round-off in K separates the zero
 *      crossings of their eigenvalues);
 *  (b) a beam sleeper stiffened without limit tends to the rigid sleeper of the same mass,
 *      roll inertia (M l^2 / 12, the uniform bar; a Timoshenko beam adds its sections' rotary
 *      inertia rho I l) and bed: the difference in the rail's point and cross receptances and
 *      in the sleeper's deflections, roll and bending moments (the rigid body's from its
 *      equilibrium) falls like 1/EI (order 1: the bending compliance of the sleeper is
 *      proportional to 1/EI), checked as an observed order within 0.1 of 1;
 *  (c) a crack whose joint has full stiffness (infinite rotational stiffness, rigid in shear)
 *      is the intact sleeper to 1e-12 (only a node more); a finite joint k tends to it like
 *      1/k (order within 0.1 of 1);
 *  (d) a V-shaped track at angle 0 is the classic track: its two-sleeper cell folds the
 *      classic bands (mu_V = 2 mu_classic mod 2 pi i, 1e-10) and gives the same receptances and
 *      sleeper responses (1e-11: two cells condensed and closed each its own way); the
 *      general eight-wave solver (no_split) reproduces the family split on symmetric cells
 *      (1e-10: eigenvalues of a linearisation, corrected with their own vectors), bands and
 *      receptances (a uniform bed given as two zones, which the cell does not see as
 *      symmetric);
 *  (e) a supercell of 40 identical sleepers folds the classic bands, mu_40 = 40 mu (mod 2 pi i;
 *      1e-10 of |mu_40|: the strongly evanescent waves through the chain's log det(S_LR)).
 */
#include "trt.h"

static const ft_rail uic60 = FTT_UIC60;

/* ---- (a) free-free modes ------------------------------------------------------------------ */

static int cmp_d(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Roots of cos(b) cosh(b) = 1 (b > 0), by bisection between (n + 1/2) pi -/+ 0.5. */
static double ff_root(int n)
{
    double lo = (n + 0.5) * FTT_PI - 0.5, hi = lo + 1.0;
    double flo = cos(lo) * cosh(lo) - 1.0;
    for (int it = 0; it < 200; it++) {
        const double mid = 0.5 * (lo + hi);
        const double fm = cos(mid) * cosh(mid) - 1.0;
        if ((fm < 0.0) == (flo < 0.0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

/* The closed-form modes of an EB free-free beam of length l on a bed k_w up to f_max:
 * the rigid pair (twice) and the bending modes. */
static size_t ff_closed(double EI, double mu, double kw, double l, double f_max, double *f,
                        size_t max)
{
    size_t n = 0;
    const double f0 = sqrt(kw / mu) / (2.0 * FTT_PI);
    f[n++] = f0;
    f[n++] = f0;
    for (int k = 1; n < max; k++) {
        const double b = ff_root(k) / l;
        const double fk = sqrt((EI * b * b * b * b + kw) / mu) / (2.0 * FTT_PI);
        if (fk > f_max)
            break;
        f[n++] = fk;
    }
    return n;
}

static void check_modes(const char *name, const ft_sleeper *s, const double *want, size_t nw,
                        double f_max)
{
    double got[64];
    size_t n = 0;
    char err[256];
    if (ft_sleeper_modes(s, f_max, 4000, got, 64, &n, err, sizeof err) != FT_OK) {
        ftt_fail("%s: %s", name, err);
        return;
    }
    /* errors relative to the tolerance: 1e-10 for a simple mode (bisection to 1e-12 of an
     * exact count), 1e-8 for the coincident rigid-body modes at k_w / (rho A) (two or three
     * eigenvalues of K(omega) cross zero together; round-off in K separates their crossings) */
    double worst = n == nw ? 0.0 : INFINITY;
    for (size_t i = 0; i < n && i < nw; i++) {
        const double tol = fabs(want[i] - want[0]) <= 1e-12 * want[0] ? 1e-8 : 1e-10;
        worst = fmax(worst, fabs(got[i] - want[i]) / want[i] / tol);
    }
    char detail[96];
    snprintf(detail, sizeof detail, "%zu modes to %.0f Hz (closed form %zu), err / tol", n,
             f_max, nw);
    ftt_within(name, worst, 1.0, detail);
}

static void free_free(void)
{
    ft_sleeper s = trt_beam(FT_BEAM_EULER_BERNOULLI);
    const double EI = s.E * s.second_moment, mu = s.mass / s.length;
    const double kw = s.bed[0].modulus.stiffness, fmax = 3000.0;
    double want[64], half[64];
    size_t nw = ff_closed(EI, mu, kw, s.length, fmax, want, 64);
    check_modes("free-free EB sleeper on its bed = closed form", &s, want, nw, fmax);
    /* an intact joint off the centre: nothing changes */
    ft_sleeper c = s;
    c.crack.present = 1;
    c.crack.position = 0.31;
    c.crack.rotational.stiffness = INFINITY;
    check_modes("intact joint at 0.31 m: the same modes", &c, want, nw, fmax);
    /* a hinge at the centre (uniform bed): the rigid motions a + b y of each half are modes at
     * k_w / (rho A) (three: heave, roll and the V of the halves); the symmetric bending modes
     * are those of the free-free half (length l/2), the antisymmetric ones those of the whole
     * beam (its even-numbered bending modes: the hinge carries no moment in them) */
    c.crack.position = 0.0;
    c.crack.rotational.stiffness = 0.0;
    double hb[64];
    const size_t nh = ff_closed(EI, mu, kw, 0.5 * s.length, fmax, hb, 64);
    size_t n = 0;
    half[n++] = want[0];
    half[n++] = want[0];
    /* the whole beam's antisymmetric bending modes: beta_2, beta_4, ... */
    for (size_t i = 3; i < nw; i += 2)
        half[n++] = want[i];
    /* the symmetric family of the hinged beam: the half beam's bending modes (its rigid pair
     * counted once more: the half's own roll is the hinged beam's symmetric "V" mode) */
    half[n++] = want[0];
    for (size_t i = 2; i < nh; i++)
        half[n++] = hb[i];
    qsort(half, n, sizeof *half, cmp_d);
    check_modes("centre hinge: free-free halves + antisymmetric modes", &c, half, n, fmax);
}

/* ---- receptances and sleeper responses of a track -------------------------------------------- */

enum { NQ = 4 + FT_SLEEPER_N_RESPONSES - 2 }; /* rail w (2 loads x 2 rails), sleeper responses */

/* Rail responses (load on rail 0 and in phase, each rail) and sleeper 0's responses to the
 * rail-0 load, at f (Hz), for the classic track on `sl` (0.6 m). */
static int track_q(const ft_track_cell *cell, double f, double complex *q)
{
    const double x = cell->sleepers[0].x_seat[0] + 0.07;
    const ft_track_load loads[2] = {{FT_LOAD_RAIL0, x}, {FT_LOAD_IN_PHASE, x}};
    const ft_track_point pts[2] = {{0, x}, {1, x + 1.3}};
    const long sl = 0;
    ft_track_receptance_plan *p = NULL;
    double complex a[4], s[2 * FT_SLEEPER_N_RESPONSES];
    char err[256] = "";
    ft_status st = ft_track_receptance_plan_create(&p, cell, NULL, 0, loads, 2, pts, 2, &sl, 1,
                                                   3000.0, err, sizeof err);
    if (st == FT_OK)
        st = ft_track_receptance_eval(p, 2.0 * FTT_PI * f, 0, a, s);
    if (st != FT_OK) {
        ftt_fail("receptance: %s %s", err, p ? ft_track_receptance_errmsg(p) : "");
        ft_track_receptance_plan_destroy(p);
        return -1;
    }
    for (int i = 0; i < 4; i++)
        q[i] = a[i];
    /* the sleeper's responses without pitch (zero here) and the roll split off */
    int k = 4;
    for (int r = 0; r < FT_SLEEPER_N_RESPONSES; r++)
        if (r != FT_SLEEPER_PITCH && r != FT_SLEEPER_HEAVE)
            q[k++] = s[r];
    ft_track_receptance_plan_destroy(p);
    return 0;
}

static ft_track_cell classic_on(const ft_sleeper *s)
{
    const ft_layout L = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = *s;
    const ft_support pad = trt_pad();
    return trt_cell(&uic60, &pad, &L, &tk);
}

static const double qf[] = {30.0, 100.0, 300.0, 1000.0, 2000.0};
#define NQF (sizeof qf / sizeof qf[0])

/* The largest relative difference of the quantities of two sleepers' tracks over qf (a
 * quantity relative to its own size, moments relative to the largest moment). */
static double track_diff(const ft_sleeper *a, const ft_sleeper *b)
{
    ft_track_cell ca = classic_on(a), cb = classic_on(b);
    double worst = 0.0;
    for (size_t i = 0; i < NQF; i++) {
        double complex qa[NQ], qb[NQ];
        if (track_q(&ca, qf[i], qa) != 0 || track_q(&cb, qf[i], qb) != 0)
            return INFINITY;
        double mscale = 0.0;
        for (int k = NQ - 3; k < NQ; k++)
            mscale = fmax(mscale, cabs(qb[k]));
        for (int k = 0; k < NQ; k++)
            worst = fmax(worst, cabs(qa[k] - qb[k]) / (k >= NQ - 3 ? mscale : cabs(qb[k])));
    }
    ft_track_cell_free(&ca);
    ft_track_cell_free(&cb);
    return worst;
}

/* e(x_i) for a ladder x_i = x0 * 10^i; the observed order log10(e_i / e_{i+1}) of the last
 * step above the round-off floor must be within 0.1 of 1. */
static void order_one(const char *name, const double *e, int n, const char *what)
{
    int last = -1;
    for (int i = 0; i + 1 < n; i++) {
        printf("     %s: step %d: %.3e -> %.3e, order %.3f\n", name, i, e[i], e[i + 1],
               log10(e[i] / e[i + 1]));
        if (e[i + 1] > 1e-9)
            last = i;
    }
    const double p = last >= 0 ? log10(e[last] / e[last + 1]) : NAN;
    char d[96];
    snprintf(d, sizeof d, "%s, order %.3f", what, p);
    ftt_require(name, fabs(p - 1.0) < 0.1, d);
}

static void beam_to_rigid(void)
{
    for (int th = 0; th < 2; th++) {
        const ft_beam_theory theory = th ? FT_BEAM_TIMOSHENKO : FT_BEAM_EULER_BERNOULLI;
        ft_sleeper beam = trt_beam(theory);
        ft_sleeper rigid = beam;
        rigid.model = FT_SLEEPER_RIGID;
        /* the beam's roll inertia: the uniform bar plus, for Timoshenko, the sections' own
         * rotary inertia rho I l */
        rigid.roll_inertia = beam.mass * beam.length * beam.length / 12.0
                             + (th ? beam.mass * beam.second_moment / beam.A : 0.0);
        double e[5];
        for (int i = 0; i < 5; i++) {
            ft_sleeper b = beam;
            const double s = pow(10.0, 1.0 + i);
            b.E *= s;
            b.G *= s;
            e[i] = track_diff(&b, &rigid);
        }
        order_one(th ? "Timoshenko sleeper, EI x 10^k -> rigid" : "EB sleeper, EI x 10^k -> rigid",
                  e, 5, "k = 1..5");
    }
}

static void crack_joint(void)
{
    const ft_sleeper intact = trt_beam(FT_BEAM_TIMOSHENKO);
    ft_sleeper c = intact;
    c.crack.present = 1;
    c.crack.position = 0.31;
    c.crack.rotational.stiffness = INFINITY;
    ftt_within("crack of full stiffness = intact sleeper", track_diff(&c, &intact), 1e-12,
               "rail, cross, sleeper responses");
    double e[4];
    for (int i = 0; i < 4; i++) {
        c.crack.rotational.stiffness = 1e8 * pow(10.0, i);
        e[i] = track_diff(&c, &intact);
    }
    order_one("crack joint k_theta -> infinity: intact", e, 4, "k_theta = 1e8..1e11 N m/rad");
}

/* ---- (d) V-shaped at angle 0, the general solver ----------------------------------------- */

/* min over the pairings of two sets of n multipliers of the worst relative difference */
static double set_diff(const double complex *a, const double complex *b, int n)
{
    int perm[4] = {0, 1, 2, 3};
    double best = INFINITY;
    /* n <= 4: every permutation (Heap's algorithm would do; 24 cases by nested loops) */
    for (int i0 = 0; i0 < n; i0++)
        for (int i1 = 0; i1 < n; i1++)
            for (int i2 = 0; i2 < n; i2++)
                for (int i3 = 0; i3 < n; i3++) {
                    const int p[4] = {i0, i1, i2, i3};
                    int ok = 1;
                    for (int x = 0; x < n && ok; x++)
                        for (int y = x + 1; y < n; y++)
                            ok = ok && p[x] != p[y];
                    if (!ok || (n < 4 && (i3 || (n < 3 && (i2 || (n < 2 && i1))))))
                        continue;
                    double w = 0.0;
                    for (int x = 0; x < n; x++)
                        w = fmax(w, cabs(a[x] - b[p[x]]) / fmax(cabs(b[p[x]]), 1e-300));
                    best = fmin(best, w);
                }
    (void)perm;
    return best;
}

static void v_at_zero(void)
{
    const ft_sleeper sl = trt_beam(FT_BEAM_TIMOSHENKO);
    const ft_track_cell classic = classic_on(&sl);
    const ft_layout V = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 0.0};
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = sl;
    const ft_support pad = trt_pad();
    const ft_track_cell v = trt_cell(&uic60, &pad, &V, &tk);
    ft_track_floquet *fc = NULL, *fv = NULL, *fg = NULL;
    const ft_track_floquet_options o = {.f_max_hz = 3000.0}, og = {.f_max_hz = 3000.0, .no_split = 1};
    char err[256] = "";
    if (ft_track_floquet_create(&fc, &classic, &o, err, sizeof err) != FT_OK
        || ft_track_floquet_create(&fv, &v, &o, err, sizeof err) != FT_OK
        || ft_track_floquet_create(&fg, &classic, &og, err, sizeof err) != FT_OK) {
        ftt_fail("floquet: %s", err);
        ft_track_floquet_destroy(fc);
        ft_track_floquet_destroy(fv);
        return;
    }
    double fold = 0.0, gen = 0.0;
    for (int und = 0; und < 2; und++)
        for (int i = 0; i < 300; i++) {
            const double w = 2.0 * FTT_PI * ftt_logspace(10.0, 3000.0, i, 300);
            ft_track_wave a[4], b[4], g[4];
            if (ft_track_floquet_solve(fc, w, und, a) != FT_OK
                || ft_track_floquet_solve(fv, w, und, b) != FT_OK
                || ft_track_floquet_solve(fg, w, und, g) != FT_OK) {
                fold = gen = INFINITY;
                break;
            }
            double complex la[4], lb[4], lg[4];
            for (int k = 0; k < 4; k++) {
                la[k] = cexp(2.0 * a[k].mu); /* two classic cells */
                lb[k] = cexp(b[k].mu);
                lg[k] = cexp(g[k].mu);
            }
            fold = fmax(fold, fmax(set_diff(lb, la, 2), set_diff(lb + 2, la + 2, 2)));
            for (int k = 0; k < 4; k++)
                la[k] = cexp(a[k].mu);
            gen = fmax(gen, set_diff(lg, la, 4));
        }
    ftt_within("V-shaped at angle 0: folds the classic bands", fold, 1e-10,
               "lambda_V = lambda_classic^2");
    ftt_within("general eight-wave solver = family split", gen, 1e-10, "lambda, as sets");
    ft_track_floquet_destroy(fc);
    ft_track_floquet_destroy(fv);
    ft_track_floquet_destroy(fg);
    /* receptances and sleeper responses */
    double worst = 0.0;
    for (size_t i = 0; i < NQF; i++) {
        double complex qa[NQ], qb[NQ];
        if (track_q(&classic, qf[i], qa) != 0 || track_q(&v, qf[i], qb) != 0) {
            worst = INFINITY;
            break;
        }
        for (int k = 0; k < NQ; k++)
            worst = fmax(worst, cabs(qa[k] - qb[k]) / cabs(qa[k]));
    }
    /* two cells of different length, condensed and closed each its own way: round-off of the
     * condensations (1e-14 each) amplified by the resonances of the lightly damped track */
    ftt_within("V-shaped at angle 0: receptances = classic", worst, 1e-11,
               "rail, cross, sleeper responses");
    ft_track_cell c1 = classic, c2 = v;
    ft_track_cell_free(&c1);
    ft_track_cell_free(&c2);
    /* the receptance through the general solver: a bed of two equal zones split at 0.4 m is
     * the uniform bed, but the cell no longer looks symmetric */
    ft_sleeper split = sl;
    split.n_bed = 2;
    split.bed[1] = split.bed[0];
    split.bed[0].to = split.bed[1].from = 0.4;
    const ft_track_cell asym = classic_on(&split);
    ftt_require("two equal bed zones split off the centre", !ft_track_cell_symmetric(&asym),
                "not recognised as symmetric");
    ftt_within("general eight-wave receptance = family split", track_diff(&split, &sl), 1e-10,
               "rail, cross, sleeper responses");
    ft_track_cell c3 = asym;
    ft_track_cell_free(&c3);
}

/* A supercell of N identical sleepers folds the classic bands: mu_N = N mu (mod 2 pi i), the
 * strongly evanescent waves too (the chain's log det(S_LR) keeps them; 1e-10 of |mu_N|). */
static void supercell(void)
{
    enum { NS = 40 };
    const ft_sleeper sl = trt_beam(FT_BEAM_TIMOSHENKO);
    const ft_track_cell classic = classic_on(&sl);
    ft_custom_support cs[NS];
    for (int i = 0; i < NS; i++)
        cs[i] = (ft_custom_support){0.6 * i, trt_pad()};
    const ft_layout L = {.kind = FT_LAYOUT_CUSTOM, .period = 0.6 * NS, .n_custom = NS, .custom = cs};
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = sl;
    const ft_support pad = trt_pad();
    ft_track_cell big = trt_cell(&uic60, &pad, &L, &tk);
    ft_track_floquet *fc = NULL, *fb = NULL;
    const ft_track_floquet_options o = {.f_max_hz = 3000.0};
    char err[256] = "";
    if (ft_track_floquet_create(&fc, &classic, &o, err, sizeof err) != FT_OK
        || ft_track_floquet_create(&fb, &big, &o, err, sizeof err) != FT_OK) {
        ftt_fail("supercell: %s", err);
        ft_track_floquet_destroy(fc);
        return;
    }
    double worst = 0.0;
    for (int i = 0; i < 60; i++) {
        const double w = 2.0 * FTT_PI * ftt_logspace(10.0, 3000.0, i, 60);
        ft_track_wave a[4], b[4];
        if (ft_track_floquet_solve(fc, w, 0, a) != FT_OK || ft_track_floquet_solve(fb, w, 0, b) != FT_OK) {
            worst = INFINITY;
            break;
        }
        for (int k = 0; k < 4; k++) {
            /* N mu folded into (-pi, pi] */
            double complex m = NS * a[k].mu;
            const double im = cimag(m) - 2.0 * FTT_PI * floor((cimag(m) + FTT_PI) / (2.0 * FTT_PI));
            m = CMPLX(creal(m), im);
            double best = INFINITY;
            for (int j = 0; j < 4; j++)
                if (b[j].family == a[k].family) {
                    double d = cabs(b[j].mu - m);
                    d = fmin(d, cabs(b[j].mu - m + 2.0 * FTT_PI * I));
                    d = fmin(d, cabs(b[j].mu - m - 2.0 * FTT_PI * I));
                    best = fmin(best, d / cabs(m));
                }
            worst = fmax(worst, best);
        }
    }
    ftt_within("40-sleeper supercell folds the classic bands", worst, 1e-10, "mu_N = N mu");
    ft_track_floquet_destroy(fc);
    ft_track_floquet_destroy(fb);
    ft_track_cell c1 = classic;
    ft_track_cell_free(&c1);
    ft_track_cell_free(&big);
}

int main(void)
{
    supercell();
    free_free();
    beam_to_rigid();
    crack_joint();
    v_at_zero();
    return ftt_summary("test_tr_sleeper");
}
