/* Receptance of the infinite classic track vs an independent LONG FINITE MODEL (rtest.c).
 *
 * The finite model: N = 2M+1 supports at x_j = j d (j = -M..M, d = 0.6 m), each a pad
 * kp(1 + i eta_p) to its own sleeper mass Ms on a ballast kb(1 + i eta_b); the rail between
 * the nodes in exact span elements; free rail ends at -(M + 1/2) d and (M + 1/2) d (mid-span);
 * the unit force above the support at 0 or at mid-span 0.3 m, responses at the load and 3 and
 * 10 spans away on both sides. Its only difference from the infinite track is the reflection
 * at the free ends: a wave leaving the load comes back to the response point with the extra
 * attenuation |lambda_1|^(excess path / d), lambda_1 the least attenuated Bloch wave per
 * period (from ft_floquet_solve), excess path = 2 (x_right - max(x_load, x_resp)) at the right
 * end and 2 (min(x_load, x_resp) - x_left) at the left end. So, relative to the response,
 *
 *     err(N) ~ R rho(N),
 *     rho(N) = |lambda_1|^(2 (x_right - max)/d) + |lambda_1|^(2 (min - x_left)/d)
 *
 * with R the reflection coefficient of a free end (|R| <= about 2 for the flexural wave with
 * its near field). The checks:
 *   (a) the finite model itself (spans: closed form vs matrix exponential, static limits,
 *       Timoshenko pinned-pinned root, symmetry);
 *   (b) at every frequency and N: err <= 10 rho(N) + 1e-10 (the end reflection bounds the
 *       difference; 1e-10 for the round-off of two exact methods);
 *   (c) convergence: over N = 51, 101, 201, 401, 801, 1601 the error falls like rho (the
 *       observed decay per period, -ln(err(N2)/err(N1))/(N2 - N1), is -ln|lambda_1| within
 *       2 % wherever rho(N1) <= 1e-3 (one reflection dominates) and err(N2) >= 1e-9 (above
 *       round-off));
 *   (d) at every N: 1e-6 relative where 10 rho(N) <= 1e-7, i.e. where the decay is large
 *       enough that the end reflection cannot reach the tolerance (the qualifying frequencies
 *       are printed for N = 201 and 1601); at the largest N = 1601 (480 m of track on each
 *       side) every frequency of 10 Hz - 5 kHz must qualify. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define D_SP 0.6
#define NF 60
#define NN 6
#define NL 2
#define NR 10

static const double x_load[NL] = {0.0, 0.3};
/* responses: the load points, 3 and 10 spans away on both sides of each */
static const double x_resp[NR] = {0.0, 0.3, 1.8, -1.8, 6.0, -6.0, 2.1, -1.5, 6.3, -5.7};
/* which responses belong to which load (pairs reported and checked) */
static const int pair_resp[NL][5] = {{0, 2, 3, 4, 5}, {1, 6, 7, 8, 9}};
static const char *pair_name[NL][5] = {{"point, support", "+3 spans", "-3 spans", "+10 spans",
                                        "-10 spans"},
                                       {"point, mid-span", "+3 spans", "-3 spans", "+10 spans",
                                        "-10 spans"}};

static double maxabs16(const double complex *K)
{
    double m = 0.0;
    for (int i = 0; i < 16; i++)
        m = cabs(K[i]) > m ? cabs(K[i]) : m;
    return m;
}

/* (a) the finite model's own pieces */
static void self_checks(void)
{
    /* closed-form Euler-Bernoulli span vs the matrix exponential of the EB state matrix:
     * two independent derivations. Round-off: the closed form loses eps / D, D = 1 - cos cosh
     * ~ (beta L)^4 / 6 >= 5e-5 here (10 Hz, 0.3 m); the exponential route loses about
     * eps e^(2 beta L) in inverting T12 (beta L <= 6 at 5 kHz on the 0.6 m spans the finite
     * model uses: 2e-11). So 1e-9 of the largest entry, on the span lengths of the model. */
    ft_rail eb = ftt_uic60(FT_BEAM_EULER_BERNOULLI);
    rt_worst w;
    rt_worst_init(&w);
    const double fs[] = {10.0, 97.0, 1000.0, 3100.0, 5000.0};
    const double Ls[] = {0.3, 0.45, 0.6};
    for (size_t i = 0; i < sizeof fs / sizeof fs[0]; i++)
        for (size_t j = 0; j < sizeof Ls / sizeof Ls[0]; j++) {
            double complex K1[16], K2[16];
            fm_span_eb(&eb, 2 * M_PI * fs[i], Ls[j], 0, K1);
            if (fm_span_expm(&eb, 2 * M_PI * fs[i], Ls[j], 0, K2) != 0) {
                ftt_fail("expm span");
                continue;
            }
            double e = 0.0;
            for (int k = 0; k < 16; k++)
                e = fmax(e, cabs(K1[k] - K2[k]));
            rt_worst_update(&w, e / maxabs16(K1), fs[i], "L = %.2f m", Ls[j]);
        }
    rt_worst_report(&w, "finite model: EB closed form vs expm span", 1e-9);

    /* static limits: Euler-Bernoulli and shear-flexible (Phi = 12 EI / (kGA L^2)) beam
     * stiffness at omega = 1e-2 rad/s (the inertia terms are ~1e-14 of the stiffness) */
    rt_worst_init(&w);
    for (int theory = 0; theory < 2; theory++) {
        ft_rail r = ftt_uic60(theory ? FT_BEAM_TIMOSHENKO : FT_BEAM_EULER_BERNOULLI);
        r.loss_factor = 0.0;
        for (size_t j = 0; j < sizeof Ls / sizeof Ls[0]; j++) {
            const double L = Ls[j], EI = r.E * r.second_moment;
            const double Phi = theory ? 12.0 * EI / (r.kappa * r.G * r.A * L * L) : 0.0;
            const double s = EI / ((1.0 + Phi) * L * L * L);
            const double a4 = (4 + Phi) * L * L * s, a2 = (2 - Phi) * L * L * s;
            const double Ks[16] = {12 * s, 6 * L * s, -12 * s, 6 * L * s,
                                   6 * L * s, a4, -6 * L * s, a2,
                                   -12 * s, -6 * L * s, 12 * s, -6 * L * s,
                                   6 * L * s, a2, -6 * L * s, a4};
            double complex K[16];
            fm_span_expm(&r, 1e-2, L, 0, K);
            double e = 0.0, m = 0.0;
            for (int k = 0; k < 16; k++) {
                e = fmax(e, cabs(K[k] - Ks[k]));
                m = fmax(m, fabs(Ks[k]));
            }
            rt_worst_update(&w, e / m, 0.0, "%s L = %.2f", theory ? "timoshenko" : "eb", L);
        }
    }
    rt_worst_report(&w, "finite model: static limit (EB, Timoshenko)", 1e-9);

    /* the Timoshenko span pinned at both ends (w = 0 both ends, moments free) has a natural
     * frequency where the rotation block of K is singular. Own frequency equation for
     * w = sin(n pi x / L): rhoA rhoI W^2 - (kGA rhoI + rhoA EI + rhoA kGA / k^2) k^2 W
     * + kGA EI k^4 = 0, W = omega^2, lower root. At that omega, |det K_psipsi| must be ~1e-8 or
     * less of |K22 K44| (round-off, amplified by the slope of det), and >= 1e-3 of it 10 % off
     * the root. */
    {
        ft_rail r = ftt_uic60(FT_BEAM_TIMOSHENKO);
        r.loss_factor = 0.0;
        const double L = 0.6, k = M_PI / L, EI = r.E * r.second_moment;
        const double kGA = r.kappa * r.G * r.A, rA = r.mass, rI = r.mass / r.A * r.second_moment;
        const double qa = rA * rI, qb = (kGA * rI + rA * EI) * k * k + rA * kGA;
        const double qc = kGA * EI * k * k * k * k;
        const double W = (qb - sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
        const double om = sqrt(W);
        double ratio[2];
        for (int t = 0; t < 2; t++) {
            double complex K[16];
            fm_span_expm(&r, om * (t ? 0.9 : 1.0), L, 0, K);
            ratio[t] = cabs(K[5] * K[15] - K[7] * K[13]) / cabs(K[5] * K[15]);
        }
        ftt_check(ratio[0] <= 1e-8 && ratio[1] >= 1e-3,
                  "finite model: Timoshenko pinned-pinned at %.3f Hz: |det|/|K22 K44| = %.2e "
                  "(root), %.2e (0.9 f)", om / (2 * M_PI), ratio[0], ratio[1]);
    }

    /* symmetry (reciprocity of one span; round-off eps e^(2 beta L) ~ 2e-11 at 5 kHz, 0.6 m)
     * and T(L1) T(L2) = T(L1 + L2): 1e-10 */
    rt_worst_init(&w);
    for (int theory = 0; theory < 3; theory++) {
        const ft_rail r = ftt_uic60((ft_beam_theory)theory);
        for (size_t i = 0; i < sizeof fs / sizeof fs[0]; i++) {
            double complex K[16], T1[16], T2[16], T3[16], P[16];
            fm_span_expm(&r, 2 * M_PI * fs[i], 0.6, 0, K);
            double e = 0.0;
            for (int a = 0; a < 4; a++)
                for (int b = 0; b < 4; b++)
                    e = fmax(e, cabs(K[4 * a + b] - K[4 * b + a]));
            rt_worst_update(&w, e / maxabs16(K), fs[i], "%s symmetry",
                            ft_beam_theory_name(r.beam));
            fm_transfer_expm(&r, 2 * M_PI * fs[i], 0.25, 0, T1);
            fm_transfer_expm(&r, 2 * M_PI * fs[i], 0.35, 0, T2);
            fm_transfer_expm(&r, 2 * M_PI * fs[i], 0.6, 0, T3);
            /* compare in the balanced units (w, L psi, L^2 M/EI, L^3 Q/EI) */
            const double L = 0.6, EI = r.E * r.second_moment;
            const double Dg[4] = {1.0, L, L * L / EI, L * L * L / EI};
            for (int a = 0; a < 4; a++)
                for (int b = 0; b < 4; b++) {
                    double complex acc = 0.0;
                    for (int c = 0; c < 4; c++)
                        acc += T2[4 * a + c] * T1[4 * c + b];
                    P[4 * a + b] = (acc - T3[4 * a + b]) * Dg[a] / Dg[b];
                    T3[4 * a + b] *= Dg[a] / Dg[b];
                }
            rt_worst_update(&w, maxabs16(P) / maxabs16(T3), fs[i], "%s T(a)T(b)=T(a+b)",
                            ft_beam_theory_name(r.beam));
        }
    }
    rt_worst_report(&w, "finite model: span symmetry and transfer composition", 1e-10);
}

static void make_finite(fm_model *m, fm_body *bodies, const ft_rail *rail, int M)
{
    const ft_support s = ftt_chain();
    for (int j = -M; j <= M; j++) {
        fm_body *b = &bodies[j + M];
        memset(b, 0, sizeof *b);
        b->n_f = 1;
        b->x[0] = j * D_SP;
        b->xc = b->x[0];
        b->s = s;
    }
    m->rail = *rail;
    m->use_expm = rail->beam != FT_BEAM_EULER_BERNOULLI;
    m->x_left = -(M + 0.5) * D_SP;
    m->x_right = (M + 0.5) * D_SP;
    m->n_body = (size_t)(2 * M + 1);
    m->body = bodies;
}

static void compare_beam(ft_beam_theory theory)
{
    const ft_rail rail = ftt_uic60(theory);
    const ft_support chain = ftt_chain();
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = D_SP};
    ft_cell cell;
    if (rt_build(&cell, &rail, &chain, NULL, &lay) != 0)
        return;
    const char *bn = ft_beam_theory_name(theory);
    double f[NF];
    for (int k = 0; k < NF; k++)
        f[k] = ftt_logspace(10.0, 5000.0, k, NF);
    double complex *lib = malloc(NF * NL * NR * sizeof *lib);
    double lam1[NF];
    ft_floquet *fq = NULL;
    const ft_floquet_options fo = {.f_max_hz = 5000.0};
    if (!lib || ft_floquet_create(&fq, &cell, &fo) != FT_OK) {
        ftt_fail("%s: setup", bn);
        free(lib);
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
        return;
    }
    for (int k = 0; k < NF; k++) {
        ft_bloch_wave wv[2];
        if (ft_floquet_solve(fq, 2 * M_PI * f[k], 0, wv) != FT_OK)
            ftt_fail("%s: ft_floquet_solve at %g Hz", bn, f[k]);
        lam1[k] = exp(creal(wv[0].mu));
    }
    ft_floquet_destroy(fq);
    rt_library(&cell, x_load, NL, x_resp, NR, f, NF, 0, lib);

    const int Ms[NN] = {25, 50, 100, 200, 400, 800}; /* N = 2M + 1 supports */
    static double err[NN][NF][NL][5], rho[NN][NF][NL][5];
    for (int n = 0; n < NN; n++) {
        const int M = Ms[n];
        fm_body *bodies = malloc((size_t)(2 * M + 1) * sizeof *bodies);
        fm_model fm;
        if (!bodies) {
            ftt_fail("oom");
            break;
        }
        make_finite(&fm, bodies, &rail, M);
        for (int k = 0; k < NF; k++)
            for (int i = 0; i < NL; i++) {
                double complex w[NR];
                if (fm_receptance(&fm, 2 * M_PI * f[k], x_load[i], x_resp, NR, w) != 0) {
                    ftt_fail("%s: finite model at %g Hz", bn, f[k]);
                    continue;
                }
                for (int p = 0; p < 5; p++) {
                    const int j = pair_resp[i][p];
                    const double lo = fmin(x_load[i], x_resp[j]), hi = fmax(x_load[i], x_resp[j]);
                    rho[n][k][i][p] = pow(lam1[k], 2.0 * (fm.x_right - hi) / D_SP)
                                      + pow(lam1[k], 2.0 * (lo - fm.x_left) / D_SP);
                    err[n][k][i][p] = rt_relerr(lib[(k * NL + i) * NR + j], w[j]);
                }
            }
        free(bodies);
    }

    for (int n = 0; n < NN; n++) {
        const int N = 2 * Ms[n] + 1;
        /* (b) the difference is bounded by the end reflection, every N and frequency */
        rt_worst wb, wq;
        rt_worst_init(&wb);
        rt_worst_init(&wq);
        double worst_norm = 0.0;
        int nq = 0;
        for (int k = 0; k < NF; k++) {
            int q_all = 1;
            for (int i = 0; i < NL; i++)
                for (int p = 0; p < 5; p++) {
                    const double e = err[n][k][i][p], r = rho[n][k][i][p];
                    rt_worst_update(&wb, e / (10.0 * r + 1e-10), f[k], "%s, load %.1f",
                                    pair_name[i][p], x_load[i]);
                    if (r > 1e-9)
                        worst_norm = fmax(worst_norm, e / r);
                    /* (d) qualifying: the end reflection is 10x below the tolerance */
                    if (10.0 * r <= 1e-7)
                        rt_worst_update(&wq, e, f[k], "%s, load %.1f", pair_name[i][p],
                                        x_load[i]);
                    else
                        q_all = 0;
                }
            nq += q_all;
        }
        char name[128];
        snprintf(name, sizeof name, "%s N=%d: err / (10 rho + 1e-10)", bn, N);
        rt_worst_report(&wb, name, 1.0);
        if (worst_norm > 0.0)
            printf("     %s N=%d: largest err/rho where rho > 1e-9: %.3f\n", bn, N, worst_norm);
        snprintf(name, sizeof name, "%s N=%d: 1e-6 where 10 rho <= 1e-7 (%d of %d f)", bn, N,
                 nq, NF);
        if (wq.where[0])
            rt_worst_report(&wq, name, 1e-6);
        if (n == NN - 1 && nq != NF)
            ftt_fail("%s N=%d: only %d of %d frequencies qualify", bn, N, nq, NF);
        if (N == 201 || n == NN - 1) {
            printf("     %s N=%d: frequencies where every pair qualifies:", bn, N);
            int in = 0;
            for (int k = 0; k <= NF; k++) {
                int q = k < NF;
                for (int i = 0; q && i < NL; i++)
                    for (int p = 0; p < 5; p++)
                        q = q && 10.0 * rho[n][k][i][p] <= 1e-7;
                if (q && !in)
                    printf(" [%.1f", f[k]);
                if (!q && in)
                    printf(" - %.1f]", f[k - 1]);
                in = q;
            }
            printf(" Hz\n");
        }
    }

    /* (c) convergence with N, in the linear regime (rho(N) <= 1e-3: multiple reflections
     * below 1e-6 of the first) and above round-off (err(2N) >= 1e-9): the observed decay per
     * period -ln(err(2N) / err(N)) / (2N - N) must be -ln|lambda_1| within 2 % (the
     * amplitude ratio of the reflections at N and 2N is exactly |lambda_1|^N up to O(rho):
     * the rate is off by O(rho) / ln(err(N)/err(2N)), below 1e-3 here). */
    printf("     %s convergence, point receptance above the support: err (predicted rho)\n", bn);
    printf("     %8s %7s", "f_Hz", "dB/m");
    for (int n = 0; n < NN; n++)
        printf(" |  N=%-4d          ", 2 * Ms[n] + 1);
    printf("\n");
    rt_worst wc;
    rt_worst_init(&wc);
    int n_conv = 0;
    for (int k = 0; k < NF; k++) {
        const double dbm = -20.0 * log10(lam1[k]) / D_SP;
        if (k % 4 == 0 || k == NF - 1) {
            printf("     %8.1f %7.3f", f[k], dbm);
            for (int n = 0; n < NN; n++)
                printf(" | %.1e (%.0e)", err[n][k][0][0], rho[n][k][0][0]);
            printf("\n");
        }
        for (int i = 0; i < NL; i++)
            for (int p = 0; p < 5; p++)
                for (int n = 0; n + 1 < NN; n++) {
                    const double e0 = err[n][k][i][p], e1 = err[n + 1][k][i][p];
                    const double dN = 2.0 * (Ms[n + 1] - Ms[n]);
                    if (rho[n][k][i][p] <= 1e-3 && e1 >= 1e-9) {
                        const double obs = -log(e1 / e0) / dN, pred = -log(lam1[k]);
                        rt_worst_update(&wc, fabs(obs / pred - 1.0), f[k],
                                        "%s load %.1f N=%d->%d: %.5f vs %.5f /period",
                                        pair_name[i][p], x_load[i], 2 * Ms[n] + 1,
                                        2 * Ms[n + 1] + 1, obs, pred);
                        n_conv++;
                    }
                }
    }
    char name[128];
    snprintf(name, sizeof name, "%s convergence rate vs -ln|lambda1| (%d cases)", bn, n_conv);
    rt_worst_report(&wc, name, 0.02);
    if (n_conv < 20)
        ftt_fail("%s: only %d cases to observe the convergence rate", bn, n_conv);

    free(lib);
    ft_cell_free(&cell);
}

int main(void)
{
    self_checks();
    compare_beam(FT_BEAM_EULER_BERNOULLI);
    compare_beam(FT_BEAM_TIMOSHENKO);
    compare_beam(FT_BEAM_RAYLEIGH);
    return ftt_summary("test_rec_finite");
}
