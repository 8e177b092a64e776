/* tests/reference — self-checks of the reference implementations (no library code).
 *
 * Before the library is compared with refmath.c, the references are checked against each other
 * and against textbook values, so that a disagreement found later points at the library:
 *  - expm of the EB span generator vs the closed-form EB transfer matrix (Krylov functions);
 *  - expm(A) expm(-A) = 1; det T = 1 and eigenvalues in pairs (lambda, 1/lambda);
 *  - z from zgeev pair sums vs z from the characteristic polynomial;
 *  - the EB point-spring closed form (ref 2) vs the EB transfer-matrix cell (ref 3);
 *  - Mead's rigid formula (ref 1) as the K -> infinity limit of ref 2;
 *  - clamped-clamped roots vs published values;
 *  - pinned-pinned frequencies (ref 4) make the transfer-matrix pinned-pinned determinant vanish;
 *  - Winkler wavenumbers (ref 5) are the eigenvalues of the span generator with a foundation;
 *  - the cut stiffness from a transfer matrix reduces to the textbook EB beam element;
 *  - the group-velocity rule for the direction of propagating waves agrees with adding a tiny
 *    rail loss (limiting absorption).
 */
#include "refmath.h"
#include "ft_test.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

/* UIC60 classic support of the brief: pad 120e6 eta 0.25, sleeper 140 kg, ballast 50e6 eta 1 */
static cplx classic_K(double omega, int undamped)
{
    cplx kp = ref_spring(120e6, 0.25, 0.0, omega, undamped);
    cplx kb = ref_spring(50e6, 1.0, 0.0, omega, undamped);
    return ref_chain(kp, 140.0, kb, omega, 1);
}

/* Closed-form EB span transfer matrix (unscaled): w = S w0 + T/k psi0 + U/k^2 M0/EI
 * - V/k^3 Q0/EI, with the Krylov functions S, T, U, V of k x; psi = w', M = EI w'',
 * Q = -EI w''' (the EB limit of the equations in refmath.h). */
static void eb_krylov(cplx EI, double m, double omega, double L, cplx T[4][4])
{
    cplx k = cpow(m * omega * omega / EI, 0.25), x = k * L;
    cplx S = 0.5 * (ccosh(x) + ccos(x)), Tk = 0.5 * (csinh(x) + csin(x));
    cplx U = 0.5 * (ccosh(x) - ccos(x)), V = 0.5 * (csinh(x) - csin(x));
    cplx f0[4] = {S, Tk / k, U / (k * k), V / (k * k * k)};
    cplx f1[4] = {k * V, S, Tk / k, U / (k * k)};
    cplx f2[4] = {k * k * U, k * V, S, Tk / k};
    cplx f3[4] = {k * k * k * Tk, k * k * U, k * V, S};
    cplx col[4] = {1.0, 1.0, 1.0 / EI, -1.0 / EI}; /* c = (w0, psi0, M0/EI, -Q0/EI) */
    for (int j = 0; j < 4; j++) {
        T[0][j] = f0[j] * col[j];
        T[1][j] = f1[j] * col[j];
        T[2][j] = EI * f2[j] * col[j];
        T[3][j] = -EI * f3[j] * col[j];
    }
}

static void check_expm(void)
{
    ref_beam eb = ref_uic60(REF_EB);
    ref_worst w;
    ref_worst_init(&w);
    for (int undamped = 0; undamped <= 1; undamped++)
        for (int i = 0; i < 60; i++) {
            double f = ftt_logspace(1.0, 20000.0, i, 60), omega = 2 * REF_PI * f;
            for (int l = 0; l < 3; l++) {
                double L = (double[]){0.05, 0.6, 2.0}[l];
                ref_tm tm;
                ref_tm_init(&tm, &eb, undamped, omega, L, 0.0);
                ref_m4 Ts;
                ref_tm_span(&tm, L, &Ts);
                cplx EI;
                ref_beam_props(&eb, undamped, &EI, NULL, NULL, NULL);
                cplx Ta[4][4];
                eb_krylov(EI, eb.mass, omega, L, Ta);
                double s = tm.s, EI0 = eb.E * eb.Iy;
                double dsc[4] = {1.0, 1.0 / s, 1.0 / (EI0 * s * s), 1.0 / (EI0 * s * s * s)};
                ref_m4 diff;
                for (int r = 0; r < 4; r++)
                    for (int c = 0; c < 4; c++)
                        diff.a[r][c] = Ts.a[r][c] - Ta[r][c] * dsc[r] / dsc[c];
                ref_worst_add(&w, ref_m4_norm1(&diff) / ref_m4_norm1(&Ts), f, l);
            }
        }
    char buf[128];
    snprintf(buf, sizeof buf, "at %.1f Hz", w.at);
    /* Taylor + squaring in double: normwise error a few ulps times the number of squarings
     * (<= 10 here) and the growth of exp (||e^A|| ~ e^{kL}, kL <= 28); 1e-11 is ample. */
    ftt_within("expm(EB span) vs closed-form Krylov matrix (normwise)", w.err, 1e-11, buf);

    ref_beam tb = ref_uic60(REF_TIMOSHENKO);
    ref_worst_init(&w);
    for (int i = 0; i < 40; i++) {
        double f = ftt_logspace(10.0, 5000.0, i, 40), omega = 2 * REF_PI * f;
        ref_tm tm;
        ref_tm_init(&tm, &tb, 0, omega, 0.6, 0.0);
        ref_m4 A, E1, E2, P;
        ref_tm_generator(&tm, &A);
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                A.a[r][c] *= 0.6;
        ref_m4_expm(&E1, &A);
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                A.a[r][c] = -A.a[r][c];
        ref_m4_expm(&E2, &A);
        ref_m4_mul(&P, &E1, &E2);
        for (int r = 0; r < 4; r++)
            P.a[r][r] -= 1.0;
        ref_worst_add(&w, ref_m4_norm1(&P), f, 0);
    }
    snprintf(buf, sizeof buf, "at %.1f Hz", w.at);
    /* ||e^A|| ||e^-A|| is at most ~1e4 here; eps times that is ~1e-12. */
    ftt_within("expm(A) expm(-A) = 1, Timoshenko span 0.6 m", w.err, 1e-10, buf);
}

/* |det M| computed with every product of the Laplace expansion taken in absolute value: the
 * rounding error of an expanded determinant is a small multiple of eps times this. */
static double det_abs(const ref_m4 *m)
{
    ref_m4 a;
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++)
            a.a[r][c] = cabs(m->a[r][c]);
    double s = 0.0;
    for (int p0 = 0; p0 < 4; p0++)
        for (int p1 = 0; p1 < 4; p1++)
            for (int p2 = 0; p2 < 4; p2++)
                for (int p3 = 0; p3 < 4; p3++)
                    if (p0 != p1 && p0 != p2 && p0 != p3 && p1 != p2 && p1 != p3 && p2 != p3)
                        s += creal(a.a[0][p0] * a.a[1][p1] * a.a[2][p2] * a.a[3][p3]);
    return s;
}

static void check_reciprocity(void)
{
    ref_worst wdet, wpair, wz;
    ref_worst_init(&wdet);
    ref_worst_init(&wpair);
    ref_worst_init(&wz);
    for (int th = 0; th < 3; th++) {
        ref_beam b = ref_uic60((ref_theory)th);
        for (int i = 0; i < 80; i++) {
            double f = ftt_logspace(10.0, 5000.0, i, 80), omega = 2 * REF_PI * f;
            ref_tm tm;
            ref_tm_init(&tm, &b, 0, omega, 0.6, 0.0);
            double x[3] = {0.0, 0.45, 0.8};
            cplx K[3] = {classic_K(omega, 0), 2.0 * classic_K(omega, 0), 50e6};
            ref_m4 T;
            ref_tm_cell(&tm, 1.3, 3, x, K, &T);
            /* errors normalised by eps times their first-order bound */
            ref_worst_add(&wdet, cabs(ref_m4_det(&T) - 1.0) / (DBL_EPSILON * det_abs(&T)), f, th);
            cplx ev[4], z[2], zc[2];
            double res, lmax = 0.0;
            ref_m4_eig(&T, ev);
            for (int e = 0; e < 4; e++)
                lmax = fmax(lmax, cabs(ev[e]));
            ref_tm_z(&T, z, &res);
            ref_worst_add(&wpair, res / (DBL_EPSILON * ref_m4_norm1(&T) * lmax), f, th);
            ref_tm_z_charpoly(&T, zc);
            for (int j = 0; j < 2; j++)
                ref_worst_add(&wz, ref_relerr_floor(zc[j], z[j], 1.0), f, th);
        }
    }
    char buf[128];
    snprintf(buf, sizeof buf, "at %.1f Hz, units of eps*sum|terms|", wdet.at);
    /* tr A = 0, so det expm(A L) = 1 exactly, and each support matrix is unit triangular:
     * |det T - 1| must be round-off, i.e. a modest multiple of eps * sum|terms|. */
    ftt_within("det T = 1 (3-support cell, EB/R/T, damped)", wdet.err, 100.0, buf);
    snprintf(buf, sizeof buf, "at %.1f Hz, units of eps*||T||*max|lambda|", wpair.at);
    /* |lambda_i lambda_j - 1| <= |dlambda_small| |lambda_big| + ..., dlambda ~ eps ||T|| */
    ftt_within("eigenvalues in pairs lambda, 1/lambda", wpair.err, 1000.0, buf);
    snprintf(buf, sizeof buf, "at %.1f Hz", wz.at);
    ftt_within("z from zgeev pairs vs characteristic polynomial", wz.err, 1e-9, buf);
}

static void check_eb_elastic_vs_tm(void)
{
    ref_beam eb = ref_uic60(REF_EB);
    ref_worst w;
    ref_worst_init(&w);
    for (int undamped = 0; undamped <= 1; undamped++)
        for (int i = 0; i < 200; i++) {
            double f = ftt_logspace(10.0, 5000.0, i, 200), omega = 2 * REF_PI * f;
            cplx EI;
            ref_beam_props(&eb, undamped, &EI, NULL, NULL, NULL);
            cplx K = classic_K(omega, undamped), u[2];
            ref_eb_elastic_u(EI, eb.mass, omega, 0.6, K, u);
            ref_tm tm;
            ref_tm_init(&tm, &eb, undamped, omega, 0.6, 0.0);
            ref_m4 T;
            double x0 = 0.3;
            ref_tm_cell(&tm, 0.6, 1, &x0, &K, &T);
            cplx z[2];
            ref_tm_z(&T, z, NULL);
            /* match by distance (the two orderings differ) */
            cplx zc0 = 2.0 + 2.0 * u[0], zc1 = 2.0 + 2.0 * u[1];
            double e1 = fmax(ref_relerr_floor(z[0], zc0, 1.0), ref_relerr_floor(z[1], zc1, 1.0));
            double e2 = fmax(ref_relerr_floor(z[0], zc1, 1.0), ref_relerr_floor(z[1], zc0, 1.0));
            ref_worst_add(&w, fmin(e1, e2), f, undamped);
        }
    char buf[128];
    snprintf(buf, sizeof buf, "at %.1f Hz (%s)", w.at, w.wave ? "undamped" : "damped");
    /* two independent exact formulations, both to round-off */
    ftt_within("ref2 EB point-spring closed form vs ref3 EB transfer matrix", w.err, 1e-10, buf);
}

static void check_mead_limit(void)
{
    ref_beam eb = ref_uic60(REF_EB);
    ref_worst w;
    ref_worst_init(&w);
    for (int i = 0; i < 100; i++) {
        double f = ftt_logspace(10.0, 5000.0, i, 100), omega = 2 * REF_PI * f;
        cplx EI;
        ref_beam_props(&eb, 0, &EI, NULL, NULL, NULL);
        cplx k = cpow(eb.mass * omega * omega / EI, 0.25);
        cplx K = 4.0 * EI * k * k * k * 1e15; /* beta = 1e-15 */
        cplx u[2];
        ref_eb_elastic_u(EI, eb.mass, omega, 0.6, K, u);
        cplx c = ref_mead_rigid_cosh(EI, eb.mass, omega, 0.6);
        ref_worst_add(&w, ref_relerr_floor(1.0 + u[0], c, 1.0), f, 0);
    }
    char buf[128];
    snprintf(buf, sizeof buf, "at %.1f Hz", w.at);
    /* the K -> infinity root differs from Mead's by O(beta): measured 742 beta at 10 Hz
     * (the coefficient falls with frequency), so 1e-12 at beta = 1e-15 */
    ftt_within("ref1 Mead rigid = K -> infinity limit of ref2", w.err, 1e-11, buf);
}

static void check_clamped_roots(void)
{
    /* Published roots of cos l cosh l = 1 (e.g. Blevins, Formulas for Natural Frequency and
     * Mode Shape, table 8-1, and many longer tabulations). */
    static const double pub[5] = {4.730040744862704, 7.853204624095838, 10.995607838001671,
                                  14.137165491257464, 17.278759657399480};
    double worst = 0.0, resid = 0.0;
    for (int n = 1; n <= 5; n++) {
        double l = ref_clamped_root(n);
        worst = fmax(worst, fabs(l - pub[n - 1]) / pub[n - 1]);
        /* in units of the spacing of doubles at l (f' = -sin l ~ +-1 there) */
        resid = fmax(resid, fabs(cos(l) - 1.0 / cosh(l)) / (nextafter(l, 100.0) - l));
    }
    /* the tabulated values carry 16 significant digits */
    ftt_within("clamped-clamped roots vs published values", worst, 1e-14, "n = 1..5");
    /* the root is one of the two doubles bracketing it: residual <= ~1 ulp of l */
    ftt_within("clamped-clamped residual |cos l - sech l| / ulp(l)", resid, 1.5, "n = 1..5");
}

static void check_pp_determinant(void)
{
    double worst = 0.0;
    for (int th = 0; th < 3; th++) {
        ref_beam b = ref_uic60((ref_theory)th);
        for (int n = 1; n <= 4; n++)
            for (int l = 0; l < 2; l++) {
                double L = l ? 0.7 : 0.6;
                double omega = ref_pp_omega(&b, L, n);
                ref_tm tm;
                ref_tm_init(&tm, &b, 1, omega, L, 0.0);
                ref_m4 T;
                ref_tm_span(&tm, L, &T);
                /* w(0) = M(0) = 0: [w(L); M(L)] = [T01 T03; T21 T23] [psi0; Q0] */
                cplx det = T.a[0][1] * T.a[2][3] - T.a[0][3] * T.a[2][1];
                double scale = cabs(T.a[0][1] * T.a[2][3]) + cabs(T.a[0][3] * T.a[2][1]);
                worst = fmax(worst, cabs(det) / scale);
            }
    }
    /* a simple root of the determinant: its relative size is ~ eps times its slope */
    ftt_within("pinned-pinned omega zeroes the transfer-matrix determinant", worst, 1e-10,
               "EB/R/T, n = 1..4");
}

static void check_winkler_generator(void)
{
    double worst = 0.0;
    for (int th = 0; th < 3; th++) {
        ref_beam b = ref_uic60((ref_theory)th);
        for (int i = 0; i < 30; i++) {
            double f = ftt_logspace(10.0, 5000.0, i, 30), omega = 2 * REF_PI * f;
            cplx c = 5.9e7 * CMPLX(1.0, 0.3);
            ref_tm tm;
            ref_tm_init(&tm, &b, 0, omega, 1.0, c);
            ref_m4 A;
            ref_tm_generator(&tm, &A);
            cplx ev[4], g[2];
            ref_m4_eig(&A, ev);
            ref_winkler_gamma(&b, 0, omega, c, g);
            for (int j = 0; j < 2; j++) {
                double best = INFINITY;
                for (int e = 0; e < 4; e++)
                    best = fmin(best, cabs(ev[e] - g[j]) / cabs(g[j]));
                worst = fmax(worst, best);
            }
        }
    }
    ftt_within("Winkler dispersion roots = eigenvalues of span generator", worst, 1e-10,
               "EB/R/T, damped foundation");
}

static void check_cut_stiffness(void)
{
    ref_beam eb = ref_uic60(REF_EB);
    double L = 0.6, EI = eb.E * eb.Iy, omega = 1e-3;
    ref_tm tm;
    ref_tm_init(&tm, &eb, 1, omega, L, 0.0);
    ref_m4 T;
    ref_tm_span(&tm, L, &T);
    cplx D[16];
    ref_tm_cut_stiffness(&tm, &T, D);
    double k[16] = {12, 6 * L, -12, 6 * L, 6 * L, 4 * L * L, -6 * L, 2 * L * L,
                    -12, -6 * L, 12, -6 * L, 6 * L, 2 * L * L, -6 * L, 4 * L * L};
    double worst = 0.0;
    for (int i = 0; i < 16; i++)
        worst = fmax(worst, cabs(D[i] - k[i] * EI / (L * L * L)) / (12 * EI / (L * L * L)));
    /* inertia at 1e-3 rad/s changes D by ~ m w^2 L^4 / EI ~ 1e-12; the transfer-matrix
     * inversion loses ~ eps * cond(T12) */
    ftt_within("cut stiffness of a static EB span = beam element matrix", worst, 1e-8, NULL);

    ref_beam tb = ref_uic60(REF_TIMOSHENKO);
    double worst_sym = 0.0;
    for (int i = 0; i < 30; i++) {
        double f = ftt_logspace(10.0, 5000.0, i, 30);
        ref_tm_init(&tm, &tb, 0, 2 * REF_PI * f, 0.6, 0.0);
        double x0 = 0.3;
        cplx K = classic_K(2 * REF_PI * f, 0);
        ref_tm_cell(&tm, 0.6, 1, &x0, &K, &T);
        ref_tm_cut_stiffness(&tm, &T, D);
        double nrm = 0.0, asym = 0.0;
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++) {
                /* scale rows/cols to common units: w, psi * 1 m */
                nrm = fmax(nrm, cabs(D[4 * r + c]) * ((r % 2) ? 1.0 : 0.6) * ((c % 2) ? 1.0 : 0.6));
                asym = fmax(asym, cabs(D[4 * r + c] - D[4 * c + r]) * ((r % 2) ? 1.0 : 0.6) *
                                      ((c % 2) ? 1.0 : 0.6));
            }
        worst_sym = fmax(worst_sym, asym / nrm);
    }
    /* reciprocity: the condensed dynamic stiffness is complex symmetric */
    ftt_within("cut stiffness symmetric (Timoshenko cell, damped)", worst_sym, 1e-9, NULL);
}

/* Energy direction of an undamped propagating wave. With exp(+i w t) and lambda = e^{i phi},
 * energy goes to +x iff the group velocity is positive iff d phi / d omega < 0; with
 * cos phi = c(omega): sign(sin phi) = sign(dc/d omega). Checked here against the limiting
 * absorption principle (the +x-going wave decays towards +x once a tiny loss is added). */
static void check_energy_rule(void)
{
    int n = 0, bad = 0;
    for (int i = 0; i < 400; i++) {
        double f = ftt_logspace(10.0, 5000.0, i, 400), omega = 2 * REF_PI * f;
        ref_beam eb = ref_uic60(REF_EB);
        cplx EI;
        ref_beam_props(&eb, 1, &EI, NULL, NULL, NULL);
        cplx u[2];
        ref_eb_elastic_u(EI, eb.mass, omega, 0.6, classic_K(omega, 1), u);
        for (int j = 0; j < 2; j++) {
            cplx c = 1.0 + u[j];
            if (fabs(cimag(c)) > 1e-9 || fabs(creal(c)) > 0.99)
                continue; /* not propagating, or too near a band edge */
            double h = 1e-6 * omega, up[2], dn[2];
            cplx uu[2];
            ref_eb_elastic_u(EI, eb.mass, omega + h, 0.6, classic_K(omega + h, 1), uu);
            up[0] = creal(uu[0]); up[1] = creal(uu[1]);
            ref_eb_elastic_u(EI, eb.mass, omega - h, 0.6, classic_K(omega - h, 1), uu);
            dn[0] = creal(uu[0]); dn[1] = creal(uu[1]);
            double dcdw = (up[j] - dn[j]) / (2 * h);
            double sign_rule = dcdw > 0 ? 1.0 : -1.0;
            cplx EIe = EI * CMPLX(1.0, 1e-7), ue[2];
            ref_eb_elastic_u(EIe, eb.mass, omega, 0.6, classic_K(omega, 1), ue);
            /* the perturbed root closest to the unperturbed one */
            int jj = cabs(ue[0] - u[j]) < cabs(ue[1] - u[j]) ? 0 : 1;
            cplx mu = ref_mu_from_u(ue[jj]);
            double sign_abs = cimag(mu) > 0 ? 1.0 : -1.0;
            n++;
            if (sign_rule != sign_abs)
                bad++;
        }
    }
    char buf[96];
    snprintf(buf, sizeof buf, "%d of %d propagating points disagree", bad, n);
    ftt_require("group-velocity direction rule = limiting absorption", bad == 0 && n > 50, buf);
}

/* Discrete springs K = c d at spacing d tend to a Winkler foundation c: the per-metre
 * wavenumber mu/d converges to gamma; the observed order is recorded for the library test. */
static void check_winkler_order(void)
{
    ref_beam eb = ref_uic60(REF_EB);
    cplx EI;
    ref_beam_props(&eb, 0, &EI, NULL, NULL, NULL);
    double fs[2] = {50.0, 200.0};
    double min_order = INFINITY;
    for (int fi = 0; fi < 2; fi++) {
        double omega = 2 * REF_PI * fs[fi];
        cplx c = classic_K(omega, 0) / 0.6;
        cplx g[2];
        ref_winkler_gamma(&eb, 0, omega, c, g);
        double prev = NAN;
        for (int lev = 1; lev <= 6; lev++) {
            double d = 0.6 / (1 << lev);
            cplx u[2];
            ref_eb_elastic_u(EI, eb.mass, omega, d, c * d, u);
            double err = 0.0;
            for (int j = 0; j < 2; j++) {
                cplx mu = ref_mu_from_u(u[j]) / d;
                double e = fmin(cabs(mu - g[0]) / cabs(g[0]), cabs(mu - g[1]) / cabs(g[1]));
                err = fmax(err, e);
            }
            if (lev > 2)
                min_order = fmin(min_order, log2(prev / err));
            printf("     winkler ref2 f=%5.0f d=%.5f rel.diff %.3e\n", fs[fi], d, err);
            prev = err;
        }
    }
    char buf[64];
    snprintf(buf, sizeof buf, "min observed order %.3f", min_order);
    /* the exact EB discrete model converges at order 4 (d^4); anything below 3.9 would mean
     * the reference itself has lost accuracy at small kd */
    ftt_require("ref2 discrete springs -> Winkler at order 4 (>= 3.9)", min_order >= 3.9, buf);
}

int main(void)
{
    check_expm();
    check_reciprocity();
    check_eb_elastic_vs_tm();
    check_mead_limit();
    check_clamped_roots();
    check_pp_determinant();
    check_winkler_generator();
    check_cut_stiffness();
    check_energy_rule();
    check_winkler_order();
    return ftt_summary("reference self-check");
}
