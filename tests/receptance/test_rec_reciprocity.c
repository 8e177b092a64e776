/* Reciprocity of the infinite-track receptance: alpha(x_a <- x_b) = alpha(x_b <- x_a).
 *
 * The track is a linear, passive structure with a symmetric dynamic stiffness (rail spans,
 * supports and the sleeper bodies all derive from energies, loss factors only make them
 * complex-symmetric), and the radiation condition (waves decaying, or carrying energy, away
 * from the load) is the same for both loads; so the infinite track's Green's function is
 * symmetric, with or without damping (Maxwell-Betti). The library computes the two numbers by
 * different routes: load in the cell of x_b and response in another cell, through the waves
 * decaying to one side, against load in the cell of x_a and the waves decaying to the other.
 *
 * Cells built with ft_cell_build: bi-periodic spacings {0.5, 0.7}; double-fastener spacing
 * 0.65, fastener gap 0.25, sleeper 140 kg, pitch inertia 4 kg m^2 (default pitch ballast); the
 * classic cell for reference. UIC60 rail, Euler-Bernoulli and Timoshenko, damped and
 * undamped, 10 Hz - 5 kHz. Every pair has x_a and x_b in different cells. Tolerance 1e-9 of the
 * envelope sqrt(|alpha_aa| |alpha_bb|) |lambda_1|^(|x_a - x_b|/P) of the field at that distance
 * (lambda_1: least attenuated Bloch wave; the transfer receptance itself can pass near a zero
 * where the two waves interfere): both numbers are exact and computed in double precision; the
 * wave propagation over k cells (lambda^k) and the 2x2 and 4x4 solves cost a few 1e-13 (the
 * requested points are kept at least 5 cm apart modulo the period so that no very short rail
 * span enters the cell model). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define NF 50
#define NP 8

typedef struct rcase {
    const char *name;
    ft_layout layout;
    ft_support support;
    double x[NP]; /* points; every pair (i, j), i != j, in different cells is checked */
} rcase;

static void run(const rcase *c, ft_beam_theory theory, int undamped)
{
    ft_cell cell;
    if (rt_uic60_cell(&cell, theory, &c->support, &c->layout) != 0)
        return;
    const double P = cell.period;
    double f[NF];
    for (int k = 0; k < NF; k++)
        f[k] = ftt_logspace(10.0, 5000.0, k, NF);
    double complex *a = malloc(NF * NP * NP * sizeof *a);
    if (!a) {
        ftt_fail("oom");
        ft_cell_free(&cell);
        return;
    }
    rt_library(&cell, c->x, NP, c->x, NP, f, NF, undamped, a);
    double lam1[NF];
    rt_lambda1(&cell, f, NF, undamped, lam1);
    rt_worst w;
    rt_worst_init(&w);
    int npairs = 0;
    for (int i = 0; i < NP; i++)
        for (int j = i + 1; j < NP; j++) {
            if (floor(c->x[i] / P) == floor(c->x[j] / P))
                continue; /* same cell: not what is asked here */
            npairs++;
            for (int k = 0; k < NF; k++) {
                const double complex ab = a[(k * NP + i) * NP + j], ba = a[(k * NP + j) * NP + i];
                const double aa = cabs(a[(k * NP + i) * NP + i]), bb = cabs(a[(k * NP + j) * NP + j]);
                const double env = sqrt(aa * bb) * pow(lam1[k], fabs(c->x[i] - c->x[j]) / P);
                rt_worst_update(&w, cabs(ab - ba) / env, f[k], "x_a %.3f, x_b %.3f", c->x[i],
                                c->x[j]);
            }
        }
    char name[160];
    snprintf(name, sizeof name, "reciprocity %s, %s, %s (%d pairs)", c->name,
             ft_beam_theory_name(theory), undamped ? "undamped" : "damped", npairs);
    rt_worst_report(&w, name, 1e-9);
    free(a);
    ft_cell_free(&cell);
}

int main(void)
{
    const ft_support chain = ftt_chain();
    const ft_support df = rt_double_fastener_support();
    const rcase cases[3] = {
        /* cell coordinates (period 1.2): a support, mid-short-span, mid-long-span, the other
         * support, and off-symmetric points; cells -3 .. 5 */
        {"bi-periodic {0.5, 0.7}", rt_layout(FT_LAYOUT_BIPERIODIC, 0.5, 0.7), chain,
         {0.0, 0.25 + 1.2, 0.85 - 2.4, 0.5 + 3.6, 0.66 - 3.6, 1.07 + 6.0, 0.37 + 1.2, 0.13 - 1.2}},
        /* sleeper centre, fastener (0.125), between sleepers (0.325), the other fastener
         * (0.525), points on the rail over a sleeper (0.06) and in the free gap (0.25) */
        {"double-fastener 0.65/0.25", rt_layout(FT_LAYOUT_DOUBLE_FASTENER, 0.65, 0.25), df,
         {0.0, 0.125 + 0.65, 0.325 - 1.3, 0.525 + 1.95, 0.06 - 1.95, 0.25 + 3.25, 0.45 + 0.65,
          0.6 - 0.65}},
        {"classic 0.6", rt_layout(FT_LAYOUT_CLASSIC, 0.6, 0.0), chain,
         {0.0, 0.3 + 0.6, 0.1 - 1.8, 0.45 + 6.0, 0.2 - 6.0, 0.53 + 1.2, 0.37 - 0.6, 0.0 + 3.0}},
    };

    for (int c = 0; c < 3; c++)
        for (int t = 0; t < 2; t++)
            for (int u = 0; u < 2; u++)
                run(&cases[c], t ? FT_BEAM_TIMOSHENKO : FT_BEAM_EULER_BERNOULLI, u);
    return ftt_summary("test_rec_reciprocity");
}
