/* tests/reference — reference 6: invariants that any correct Floquet solver must keep.
 *
 *  - folding: a supercell of N identical bays has lambda_N = lambda^N (the transfer matrix of
 *    the supercell is T^N), so cosh mu_N = cosh(N mu) and Re mu_N = N Re mu;
 *  - bi-periodic with L1 = L2 is the classic cell with the period doubled;
 *  - a double-fastener sleeper with zero gap is one support with both pads in parallel
 *    (pad stiffness and damping doubled);
 *  - the eigenvalues do not depend on where the cell is cut (cyclic permutation of the
 *    transfer-matrix product is a similarity);
 *  - undamped: the undamped flag equals zeroing every loss; waves flagged propagating have
 *    |lambda| = 1; decay vanishes linearly as the loss factors go to zero;
 *  - reciprocity: the library's cut stiffness is symmetric and its lambda solve the quadratic
 *    pencil lambda^2 D_LR + lambda (D_LL + D_RR) + D_RL built from it, and so do 1/lambda.
 */
#include "refharness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static ref_beam tim(void)
{
    return ref_uic60(REF_TIMOSHENKO);
}

/* The library's rail of that beam. */
static ft_rail tim_rail(void)
{
    const ref_beam b = tim();
    return ref_ft_rail(&b);
}

static int build_classic(ft_cell *cell, double d, const ft_support *sup)
{
    const ft_rail rail = tim_rail();
    ft_layout lay = ref_ft_classic_layout(d);
    return ref_ft_build(cell, &rail, sup, NULL, &lay);
}

static int build_supercell(ft_cell *cell, int N, double d, const ft_support *sup)
{
    const ft_rail rail = tim_rail();
    ft_custom_support *cs = calloc((size_t)N, sizeof *cs);
    if (!cs)
        return -1;
    for (int j = 0; j < N; j++) {
        cs[j].x = (j + 0.5) * d;
        cs[j].support = *sup;
    }
    ft_layout lay;
    memset(&lay, 0, sizeof lay);
    lay.kind = FT_LAYOUT_CUSTOM;
    lay.period = N * d;
    lay.n_custom = (size_t)N;
    lay.custom = cs;
    int r = ref_ft_build(cell, &rail, sup, NULL, &lay);
    free(cs);
    return r;
}

static void folding(int N, int nf)
{
    ft_support sup = ref_ft_classic_support();
    ft_cell c1, cN;
    char buf[160];
    if (build_classic(&c1, 0.6, &sup) != 0 || build_supercell(&cN, N, 0.6, &sup) != 0) {
        ftt_require("build supercell", 0, NULL);
        return;
    }
    ft_floquet *f1 = NULL, *fN = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    if (ft_floquet_create(&f1, &c1, &opt) != FT_OK || ft_floquet_create(&fN, &cN, &opt) != FT_OK) {
        snprintf(buf, sizeof buf, "N = %d: %s", N, fN ? ft_floquet_errmsg(fN) : "create failed");
        ftt_require("floquet plans", 0, buf);
    } else {
        ref_worst wc = REF_WORST_INIT, wr = REF_WORST_INIT;
        int fails = 0;
        for (int i = 0; i < nf; i++) {
            double f = ftt_logspace(10.0, 5000.0, i, nf), omega = 2 * REF_PI * f;
            ft_bloch_wave a[2], bN[2];
            if (ft_floquet_solve(f1, omega, 0, a) != FT_OK ||
                ft_floquet_solve(fN, omega, 0, bN) != FT_OK) {
                fails++;
                continue;
            }
            cplx want = ccosh(N * a[0].mu), got = ccosh(bN[0].mu);
            ref_worst_add(&wc, ref_relerr_floor(got, want, 1.0), f, 0);
            ref_worst_add(&wr, fabs(creal(bN[0].mu) - N * creal(a[0].mu)) /
                                   fabs(N * creal(a[0].mu)), f, 0);
        }
        snprintf(buf, sizeof buf, "N = %d: %d failures", N, fails);
        ftt_require("supercell solves succeed", fails == 0, buf);
        /* The classic mu is good to ~1e-13; cosh(N mu) amplifies a relative error in mu by
         * |N mu tanh(N mu)| <= ~N (pi + |Re mu|) ~ 400 at N = 100: ~1e-10. 1e-8 keeps margin
         * and still fails for any folding error (a wrong bay changes Re mu at 1e-3 level). */
        snprintf(buf, sizeof buf, "N = %d, damped, at %.1f Hz", N, wc.at);
        ftt_within("supercell: cosh mu_N = cosh(N mu), least attenuated", wc.err, 1e-8, buf);
        snprintf(buf, sizeof buf, "N = %d, damped, at %.1f Hz", N, wr.at);
        /* the brief's 1e-6 */
        ftt_within("supercell: Re mu_N = N Re mu (relative)", wr.err, 1e-6, buf);
    }
    ft_floquet_destroy(f1);
    ft_floquet_destroy(fN);
    ft_cell_free(&c1);
    ft_cell_free(&cN);
}

/* Compare the two waves of cells a and b with z_b = 2 cosh(fold * mu_a), over a sweep. */
static double compare_cells(const ft_cell *a, const ft_cell *b, int fold, int undamped, int nf,
                            double *at)
{
    ft_floquet *fa = NULL, *fb = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    double worst = 0.0;
    *at = 0.0;
    if (ft_floquet_create(&fa, a, &opt) != FT_OK || ft_floquet_create(&fb, b, &opt) != FT_OK ||
        ft_floquet_wave_count(fa) != ft_floquet_wave_count(fb)) {
        worst = NAN;
    } else {
        size_t nw = ft_floquet_wave_count(fa);
        for (int i = 0; i < nf; i++) {
            double f = ftt_logspace(10.0, 5000.0, i, nf), omega = 2 * REF_PI * f;
            ft_bloch_wave wa[2], wb[2];
            if (ft_floquet_solve(fa, omega, undamped, wa) != FT_OK ||
                ft_floquet_solve(fb, omega, undamped, wb) != FT_OK) {
                worst = NAN;
                break;
            }
            cplx za[2], zb[2];
            for (size_t j = 0; j < nw; j++) {
                za[j] = 2.0 * ccosh(fold * wa[j].mu);
                zb[j] = 2.0 * ccosh(wb[j].mu);
            }
            double e = ref_match(zb, za, nw, 1.0, NULL);
            if (!(e <= worst)) {
                worst = e;
                *at = f;
            }
        }
    }
    ft_floquet_destroy(fa);
    ft_floquet_destroy(fb);
    return worst;
}

/* compare_cells damped and undamped, each within 1e-9 (the same physics by two code paths:
 * round-off only); frees both cells. */
static void same_waves(ft_cell *a, ft_cell *b, int fold, const char *what)
{
    char buf[120];
    for (int und = 0; und <= 1; und++) {
        double at, e = compare_cells(a, b, fold, und, 120, &at);
        snprintf(buf, sizeof buf, "%s, at %.1f Hz", und ? "undamped" : "damped", at);
        ftt_within(what, e, 1e-9, buf);
    }
    ft_cell_free(a);
    ft_cell_free(b);
}

static void biperiodic_equal(void)
{
    const ft_rail rail = tim_rail();
    ft_support sup = ref_ft_classic_support();
    const ft_layout lay = {.kind = FT_LAYOUT_BIPERIODIC, .spacings = {0.6, 0.6}};
    ft_cell bi, c1;
    if (ref_ft_build(&bi, &rail, &sup, NULL, &lay) != 0 || build_classic(&c1, 0.6, &sup) != 0) {
        ftt_require("build bi-periodic 0.6 + 0.6", 0, NULL);
        return;
    }
    /* same physics, two code paths: round-off only; 1e-9 relative (floor 1) in z */
    same_waves(&c1, &bi, 2, "bi-periodic L1 = L2 = classic with period doubled");
}

static void double_fastener_zero_gap(void)
{
    const ft_rail rail = tim_rail();
    ft_support sup = ref_ft_classic_support();
    sup.pad.damping = 3e4; /* exercise the viscous part too */
    const ft_layout lay = {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.6, .fastener_gap = 0.0};
    ft_cell df, c2;
    if (ref_ft_build(&df, &rail, &sup, NULL, &lay) != 0) {
        ftt_require("double-fastener with fastener_gap = 0 builds", 0, NULL);
        return;
    }
    ft_support sup2 = sup;
    sup2.pad.stiffness *= 2.0;
    sup2.pad.damping *= 2.0;
    if (build_classic(&c2, 0.6, &sup2) != 0) {
        ft_cell_free(&df);
        return;
    }
    /* two pads in parallel at one point: identical physics; round-off only */
    same_waves(&c2, &df, 1, "double fastener gap 0 = classic with pad doubled");
}

static void cut_independence(void)
{
    const ft_rail rail = tim_rail();
    ft_support sup = ref_ft_classic_support();
    double d = 0.6, x0 = 0.0, x1 = 0.37 * d;
    ft_cell a, c;
    if (ref_ft_hand_cell(&a, &rail, d, 1, &x0, &sup) != 0 ||
        ref_ft_hand_cell(&c, &rail, d, 1, &x1, &sup) != 0) {
        ftt_require("hand-built cells (support at 0 and 0.37 d)", 0, NULL);
        return;
    }
    /* the cut moves, the eigenvalues may not: round-off only */
    same_waves(&a, &c, 1, "support at x = 0 vs x = 0.37 d: same waves");
}

/* The library's own choice of cut vs forced cuts (ft_floquet_options.force_cut). */
static void forced_cuts(void)
{
    ft_support sup = ref_ft_classic_support();
    double x[2] = {0.0, 0.5};
    ft_support s2[2] = {sup, ref_ft_pad_support(90e6, 0.2, 1e4)};
    const ft_rail rail = tim_rail();
    ft_cell cell;
    if (ref_ft_hand_cell(&cell, &rail, 1.2, 2, x, s2) != 0)
        return;
    double cuts[3] = {0.1, 0.37, 0.95};
    ft_floquet *f0 = NULL;
    ft_floquet_options o0 = ref_ft_opts(5000.0);
    ft_floquet_create(&f0, &cell, &o0);
    for (int k = 0; k < 3; k++) {
        ft_floquet_options o = ref_ft_opts(5000.0);
        o.force_cut = 1;
        o.cut_x = cuts[k];
        ft_floquet *fc = NULL;
        double worst = 0.0, at = 0.0, xc = NAN;
        if (!f0 || ft_floquet_create(&fc, &cell, &o) != FT_OK) {
            worst = NAN;
        } else {
            xc = ft_floquet_cut_position(fc);
            for (int i = 0; i < 100; i++) {
                double f = ftt_logspace(10.0, 5000.0, i, 100), omega = 2 * REF_PI * f;
                ft_bloch_wave a[2], c[2];
                if (ft_floquet_solve(f0, omega, 0, a) != FT_OK ||
                    ft_floquet_solve(fc, omega, 0, c) != FT_OK) {
                    worst = NAN;
                    break;
                }
                cplx za[2] = {a[0].z, a[1].z}, zc[2] = {c[0].z, c[1].z};
                double e = ref_match(zc, za, 2, 1.0, NULL);
                if (!(e <= worst)) {
                    worst = e;
                    at = f;
                }
            }
        }
        char buf[120];
        snprintf(buf, sizeof buf, "cut_x %.2f (reported %.4g) at %.1f Hz", cuts[k], xc, at);
        /* a similarity of the cell transfer matrix: round-off only */
        ftt_within("forced cut position: same waves", worst, 1e-9, buf);
        ft_floquet_destroy(fc);
    }
    ft_floquet_destroy(f0);
    ft_cell_free(&cell);
}

static ft_support scaled_losses(ft_support s, double eps)
{
    s.pad.loss_factor *= eps;
    s.pad.damping *= eps;
    s.ballast.loss_factor *= eps;
    s.ballast.damping *= eps;
    s.ballast_pitch.loss_factor *= eps;
    s.ballast_pitch.damping *= eps;
    return s;
}

static void damping_to_zero(void)
{
    ref_beam b = tim();
    ft_support sup = ref_ft_classic_support();
    ft_cell cell;
    char buf[200];
    if (build_classic(&cell, 0.6, &sup) != 0)
        return;
    /* bands on the undamped model */
    ft_bands_request req = ref_ft_bands_req(10.0, 5000.0, 100);
    ft_bands_plan *plan = NULL;
    ft_bands_result res = {0};
    if (ft_bands_plan_create(&plan, &cell, &req) != FT_OK || ft_bands_execute(plan, &res) != FT_OK) {
        ftt_require("ft_bands_execute (classic Timoshenko)", 0,
                    plan ? ft_bands_errmsg(plan) : NULL);
        ft_bands_plan_destroy(plan);
        ft_cell_free(&cell);
        return;
    }
    /* structure: consecutive, covering [f_min, f_max], alternating kinds */
    int consecutive = res.n_bands > 0 && fabs(res.bands[0].f_lo_hz - 10.0) < 1e-9 &&
                      fabs(res.bands[res.n_bands - 1].f_hi_hz - 5000.0) < 1e-6;
    for (size_t k = 0; k + 1 < res.n_bands; k++)
        if (res.bands[k].f_hi_hz != res.bands[k + 1].f_lo_hz ||
            res.bands[k].f_hi_hz <= res.bands[k].f_lo_hz)
            consecutive = 0;
    snprintf(buf, sizeof buf, "%zu bands", res.n_bands);
    ftt_require("bands consecutive and covering [f_min, f_max]", consecutive, buf);
    for (size_t k = 0; k < res.n_bands; k++)
        printf("     band %zu %s %.6f .. %.6f Hz, %d propagating\n", k,
               res.bands[k].kind == FT_BAND_PASS ? "pass" : "stop", res.bands[k].f_lo_hz,
               res.bands[k].f_hi_hz, res.bands[k].n_propagating);

    /* a cell with every loss set to zero (rail and supports) */
    ft_cell lossless;
    ft_cell_copy(&lossless, &cell);
    lossless.rail.loss_factor = 0.0;
    for (size_t j = 0; j < lossless.n_bodies; j++)
        lossless.bodies[j].support = scaled_losses(lossless.bodies[j].support, 0.0);

    ft_floquet *fd = NULL, *fl = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    ft_floquet_create(&fd, &cell, &opt);
    ft_floquet_create(&fl, &lossless, &opt);
    ref_worst wflag = REF_WORST_INIT, wre = REF_WORST_INIT, wlin = REF_WORST_INIT;
    int bad_count = 0, n_pass_pts = 0;
    for (int i = 0; i < 300 && fd && fl; i++) {
        double f = ftt_logspace(10.0, 5000.0, i, 300), omega = 2 * REF_PI * f;
        ft_bloch_wave wu[2], wz[2];
        if (ft_floquet_solve(fd, omega, 1, wu) != FT_OK ||
            ft_floquet_solve(fl, omega, 0, wz) != FT_OK) {
            ref_worst_add(&wflag, NAN, f, 0);
            continue;
        }
        cplx a[2] = {wu[0].z, wu[1].z}, c2[2] = {wz[0].z, wz[1].z};
        ref_worst_add(&wflag, ref_match(a, c2, 2, 1.0, NULL), f, 0);
        int nprop = 0;
        for (int j = 0; j < 2; j++)
            if (wu[j].propagating) {
                nprop++;
                ref_worst_add(&wre, fabs(creal(wu[j].mu)), f, j);
            }
        /* the band containing f (away from its edges) must report the same count */
        for (size_t k = 0; k < res.n_bands; k++) {
            const ft_band *bd = &res.bands[k];
            if (f > bd->f_lo_hz * (1 + 1e-6) && f < bd->f_hi_hz * (1 - 1e-6)) {
                if (bd->n_propagating != nprop)
                    bad_count++;
                if (bd->kind == FT_BAND_PASS && nprop > 0)
                    n_pass_pts++;
            }
        }
        /* linear vanishing of decay: losses scaled by 1e-3 and 1e-4 */
        if (nprop == 1) {
            ft_cell e3, e4;
            ft_cell_copy(&e3, &cell);
            ft_cell_copy(&e4, &cell);
            e3.rail.loss_factor *= 1e-3;
            e4.rail.loss_factor *= 1e-4;
            for (size_t j = 0; j < cell.n_bodies; j++) {
                e3.bodies[j].support = scaled_losses(e3.bodies[j].support, 1e-3);
                e4.bodies[j].support = scaled_losses(e4.bodies[j].support, 1e-4);
            }
            ft_bloch_wave w3[2], w4[2];
            size_t n3 = ref_ft_solve_once(&e3, omega, 0, w3);
            size_t n4 = ref_ft_solve_once(&e4, omega, 0, w4);
            if (n3 == 2 && n4 == 2 && creal(w3[0].mu) != 0.0) {
                /* Re mu = eps * (d Re mu / d eps) + O(eps^2): the ratio is 0.1 to ~1e-3 */
                double ratio = creal(w4[0].mu) / creal(w3[0].mu);
                ref_worst_add(&wlin, fabs(ratio - 0.1) / 0.1, f, 0);
            } else {
                ref_worst_add(&wlin, NAN, f, 0);
            }
            ft_cell_free(&e3);
            ft_cell_free(&e4);
        }
    }
    (void)b;
    snprintf(buf, sizeof buf, "at %.1f Hz", wflag.at);
    /* identical physics by two routes: round-off only */
    ftt_within("undamped flag = all losses zeroed", wflag.err, 1e-11, buf);
    snprintf(buf, sizeof buf, "at %.1f Hz", wre.at);
    /* |lambda| = 1 to round-off for a propagating wave */
    ftt_within("undamped: |Re mu| of waves flagged propagating", wre.err, 1e-10, buf);
    snprintf(buf, sizeof buf, "%d points disagree, %d passing-band points", bad_count, n_pass_pts);
    ftt_require("n_propagating of the band = waves flagged propagating", bad_count == 0 &&
                n_pass_pts > 10, buf);
    snprintf(buf, sizeof buf, "at %.1f Hz", wlin.at);
    /* first-order perturbation: the O(eps^2) term is ~eps relative at eps = 1e-3 (allowing
     * a factor 10 for the size of the second derivative) */
    ftt_within("decay -> 0 linearly with the losses (ratio 0.1)", wlin.err, 1e-2, buf);
    ft_floquet_destroy(fd);
    ft_floquet_destroy(fl);
    ft_cell_free(&lossless);
    ft_bands_result_free(&res);
    ft_bands_plan_destroy(plan);
    ft_cell_free(&cell);
}

static void sigma_ratio(cplx P[2][2], double *r)
{
    double fro2 = 0.0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            fro2 += pow(cabs(P[i][j]), 2);
    double det = cabs(P[0][0] * P[1][1] - P[0][1] * P[1][0]);
    /* s1^2 + s2^2 = fro2, s1 s2 = det: s2/s1 */
    double disc = sqrt(fmax(fro2 * fro2 - 4 * det * det, 0.0));
    double s1 = sqrt(0.5 * (fro2 + disc));
    double s2 = s1 > 0 ? det / s1 : 0.0;
    *r = s1 > 0 ? s2 / s1 : 0.0;
}

static void pencil_reciprocity(void)
{
    ft_support sup = ref_ft_classic_support();
    ft_cell cell;
    if (build_classic(&cell, 0.6, &sup) != 0)
        return;
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(5000.0);
    if (ft_floquet_create(&fq, &cell, &opt) != FT_OK) {
        ft_cell_free(&cell);
        return;
    }
    ref_worst wl = REF_WORST_INIT, winv = REF_WORST_INIT;
    double d = cell.period;
    for (int i = 0; i < 80; i++) {
        double f, omega;
        ft_bloch_wave w[2];
        if (!ref_ft_sweep_solve(fq, i, 80, 0, &f, &omega, w)) {
            ref_worst_add(&wl, NAN, f, 0);
            continue;
        }
        const double complex *D = ft_floquet_cut_stiffness(fq);
        if (!D) {
            ref_worst_add(&wl, NAN, f, 0);
            continue;
        }
        /* dofs scaled to (w, d psi) for a balanced pencil */
        double sc[4] = {1.0, 1.0 / d, 1.0, 1.0 / d};
        cplx M[4][4];
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                M[r][c] = D[4 * r + c] * sc[r] * sc[c];
        for (int j = 0; j < 2; j++)
            for (int inv = 0; inv <= 1; inv++) {
                cplx lam = cexp(w[j].mu);
                if (inv)
                    lam = 1.0 / lam;
                /* scale by 1/max(1,|lambda|^2) implicitly through the ratio of singular values */
                cplx P[2][2];
                for (int r = 0; r < 2; r++)
                    for (int c = 0; c < 2; c++)
                        P[r][c] = lam * lam * M[r][c + 2] + lam * (M[r][c] + M[r + 2][c + 2]) +
                                  M[r + 2][c];
                double ratio;
                sigma_ratio(P, &ratio);
                ref_worst_add(inv ? &winv : &wl, ratio, f, j);
            }
    }
    char buf[96];
    snprintf(buf, sizeof buf, "at %.1f Hz wave %d", wl.at, wl.wave);
    /* a singular pencil to round-off: sigma_min/sigma_max ~ eps * cond; 1e-8 */
    ftt_within("library lambda are eigenvalues of its own cut-stiffness pencil", wl.err, 1e-8, buf);
    snprintf(buf, sizeof buf, "at %.1f Hz wave %d", winv.at, winv.wave);
    ftt_within("... and so are 1/lambda (reciprocity)", winv.err, 1e-8, buf);
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
}

int main(void)
{
    folding(2, 120);
    folding(5, 120);
    folding(20, 80);
    folding(100, 40);
    biperiodic_equal();
    double_fastener_zero_gap();
    cut_independence();
    forced_cuts();
    damping_to_zero();
    pencil_reciprocity();
    return ftt_summary("invariants");
}
