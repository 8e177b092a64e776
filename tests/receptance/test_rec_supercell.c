/* A custom supercell of N identical supports (FT_LAYOUT_CUSTOM, period N d, supports at j d)
 * describes the same infinite track as the classic cell of spacing d, so it must give the same
 * receptance for any load and response positions: N = 1, 3, 7, UIC60 on the standard chain,
 * d = 0.6 m, Euler-Bernoulli and Timoshenko, damped and undamped, 10 Hz - 5 kHz.
 *
 * The supercell's Bloch waves are the N-th powers of the classic ones (lambda^N), its second
 * wave is extremely evanescent for N = 7 (|lambda_2|^7 down to ~1e-30), responses lie in other
 * supercells for most points, and the load sits in different supercell positions: all paths of
 * the wave propagation are exercised. Tolerance 1e-9 relative: both are exact; the difference
 * is round-off in the cell condensation (amplified by the growth of the evanescent wave over
 * the supercell, e^(|Re mu_2| N) eps at most ~1e-12 with the library's span splitting) and in
 * lambda^k over up to 20 periods. Requested points are multiples of 0.15 m, so no very short
 * span appears in either model.
 *
 * Error scale: |alpha_classic(x_load -> x_load)| |lambda_1|^(|x_resp - x_load| / d), the
 * envelope of the field at that distance (lambda_1 the least attenuated classic Bloch wave).
 * The transfer receptance itself passes near zeros where the two waves interfere (undamped,
 * below the first resonance: 14.6 Hz, 4.5 m from the load it is 6e-6 of the point value), and
 * a relative error there says nothing about the method. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define NF 50
#define D_SP 0.6

static const double x_load[] = {0.0, 0.3, 0.45 + D_SP, 2.7, -0.15};
static const double offs[] = {0.0, 0.6, -0.6, 1.8, -1.8, 3.3, -4.5, 7.2, -8.7, 12.0, -12.15};
#define NL (sizeof x_load / sizeof x_load[0])
#define NO (sizeof offs / sizeof offs[0])

static void run(ft_beam_theory theory, int undamped, int N)
{
    const ft_rail rail = ftt_uic60(theory);
    const ft_support chain = ftt_chain();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = D_SP};
    ft_custom_support cs[7];
    for (int j = 0; j < N; j++) {
        cs[j].x = j * D_SP;
        cs[j].support = chain;
    }
    const ft_layout custom = {.kind = FT_LAYOUT_CUSTOM, .period = N * D_SP, .n_custom = (size_t)N,
                              .custom = cs};
    ft_cell c1, cN;
    if (rt_build(&c1, &rail, &chain, NULL, &classic) != 0)
        return;
    if (rt_build(&cN, &rail, NULL, NULL, &custom) != 0) {
        ft_cell_free(&c1);
        return;
    }
    double f[NF];
    for (int k = 0; k < NF; k++)
        f[k] = ftt_logspace(10.0, 5000.0, k, NF);
    double lam1[NF];
    rt_lambda1(&c1, f, NF, undamped, lam1);
    rt_worst w;
    rt_worst_init(&w);
    for (size_t i = 0; i < NL; i++) {
        double xr[NO];
        for (size_t j = 0; j < NO; j++)
            xr[j] = x_load[i] + offs[j];
        double complex a1[NF * NO], aN[NF * NO];
        rt_library(&c1, &x_load[i], 1, xr, NO, f, NF, undamped, a1);
        rt_library(&cN, &x_load[i], 1, xr, NO, f, NF, undamped, aN);
        for (int k = 0; k < NF; k++)
            for (size_t j = 0; j < NO; j++) {
                /* offs[0] = 0: the point receptance */
                const double env = cabs(a1[k * NO]) * pow(lam1[k], fabs(offs[j]) / D_SP);
                rt_worst_update(&w, cabs(aN[k * NO + j] - a1[k * NO + j]) / env, f[k],
                                "load %.2f, resp %+.2f", x_load[i], xr[j]);
            }
    }
    char name[160];
    snprintf(name, sizeof name, "custom supercell N=%d vs classic, %s, %s", N,
             ft_beam_theory_name(theory), undamped ? "undamped" : "damped");
    rt_worst_report(&w, name, 1e-9);
    ft_cell_free(&c1);
    ft_cell_free(&cN);
}

int main(void)
{
    const int Ns[3] = {1, 3, 7};
    for (int t = 0; t < 2; t++)
        for (int u = 0; u < 2; u++)
            for (int n = 0; n < 3; n++)
                run(t ? FT_BEAM_TIMOSHENKO : FT_BEAM_EULER_BERNOULLI, u, Ns[n]);
    return ftt_summary("test_rec_supercell");
}
