/* Unit tests of the exact span solutions (src/floquet/span.c).
 * - the transfer matrix composes: T(L1) T(L2) = T(L1 + L2), det T = 1 (1e-12 relative: the
 *   closed form is exact, the tolerance covers round-off of entries up to e^{kL});
 * - the span dynamic stiffness is symmetric and, as omega -> 0, tends to the static stiffness of
 *   an Euler-Bernoulli beam (12EI/L^3, 6EI/L^2, 4EI/L, 2EI/L) and of a Timoshenko beam
 *   (the same divided by 1 + Phi, Phi = 12 EI/(kappa G A L^2); 4EI(1+Phi/4)/(L(1+Phi)) ...);
 *   at 1e-3 Hz the dynamic correction is ~ (m w^2 L^4/EI) ~ 1e-12, so 1e-9 relative holds. */
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "floquet/span.h"
#include "ft_test.h"

static double complex det4(const double complex *M)
{
    double complex A[16];
    for (int i = 0; i < 16; i++)
        A[i] = M[i];
    double complex det = 1.0;
    for (int k = 0; k < 4; k++) {
        int p = k;
        for (int i = k + 1; i < 4; i++)
            if (cabs(A[4 * i + k]) > cabs(A[4 * p + k]))
                p = i;
        if (p != k) {
            for (int j = 0; j < 4; j++) {
                double complex t = A[4 * k + j]; A[4 * k + j] = A[4 * p + j]; A[4 * p + j] = t;
            }
            det = -det;
        }
        det *= A[4 * k + k];
        for (int i = k + 1; i < 4; i++) {
            const double complex l = A[4 * i + k] / A[4 * k + k];
            for (int j = k; j < 4; j++)
                A[4 * i + j] -= l * A[4 * k + j];
        }
    }
    return det;
}

int main(void)
{
    ft_rail rail = FTT_UIC60;
    const ft_beam_theory theories[] = {FT_BEAM_EULER_BERNOULLI, FT_BEAM_RAYLEIGH,
                                       FT_BEAM_TIMOSHENKO};
    for (int t = 0; t < 3; t++) {
        rail.beam = theories[t];
        const double freqs[] = {10.0, 300.0, 1000.0, 4000.0};
        for (int fi = 0; fi < 4; fi++) {
            ft__beam b;
            ft__beam_at(&b, &rail, NULL, 2.0 * M_PI * freqs[fi], 0);
            double complex T1[16], T2[16], T12[16], T[16];
            ft__span_transfer(&b, 0.25, T1);
            ft__span_transfer(&b, 0.35, T2);
            ft__span_transfer(&b, 0.6, T);
            ftt_mat4_mul(T1, T2, T12);
            /* entries differ in units by many orders of magnitude: bound each entry's error by
             * the size of the terms that make it, (|T1| |T2|)_ij */
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++) {
                    double bound = 0.0;
                    for (int k = 0; k < 4; k++)
                        bound += cabs(T1[4 * i + k]) * cabs(T2[4 * k + j]);
                    const double e = cabs(T12[4 * i + j] - T[4 * i + j]) / bound;
                    ftt_expect(e < 1e-13, "%s %g Hz T(L1)T(L2) entry %d,%d: %.3e of its terms",
                               ft_beam_theory_name(rail.beam), freqs[fi], i, j, e);
                }
            ftt_rel("det T = 1", cabs(det4(T)), 1.0, 1e-11);
            double complex D[16];
            if (ft__span_stiffness(&b, 0.6, D, NULL, INFINITY) != 0) {
                ftt_fail("span stiffness singular");
                continue;
            }
            for (int i = 0; i < 4; i++)
                for (int j = i + 1; j < 4; j++) {
                    const double s = cabs(D[4 * i + i]) + cabs(D[4 * j + j]);
                    ftt_rel("D symmetric", cabs(D[4 * i + j] - D[4 * j + i]) / s + 1.0, 1.0, 1e-12);
                }
        }
        /* static limit */
        ft__beam b;
        ft__beam_at(&b, &rail, NULL, 2.0 * M_PI * 1e-3, 1);
        const double L = 0.6, EI = rail.E * rail.second_moment;
        const double phi = rail.beam == FT_BEAM_TIMOSHENKO
                               ? 12.0 * EI / (rail.kappa * rail.G * rail.A * L * L) : 0.0;
        double complex D[16];
        ft__span_stiffness(&b, L, D, NULL, INFINITY);
        ftt_rel("k_ww", creal(D[0]), 12.0 * EI / (L * L * L * (1.0 + phi)), 1e-9);
        ftt_rel("k_wpsi", creal(D[1]), 6.0 * EI / (L * L * (1.0 + phi)), 1e-9);
        ftt_rel("k_psipsi", creal(D[5]), (4.0 + phi) * EI / (L * (1.0 + phi)), 1e-9);
        ftt_rel("k_psi_psiR", creal(D[7]), (2.0 - phi) * EI / (L * (1.0 + phi)), 1e-9);
        ftt_rel("k_w_wR", creal(D[2]), -12.0 * EI / (L * L * L * (1.0 + phi)), 1e-9);
    }
    return ftt_summary("span");
}
