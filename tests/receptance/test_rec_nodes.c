/* The receptance between two points must not depend on which OTHER points the plan is asked
 * for. Every requested point becomes a node of the cell model (docs/theory-receptance.md), i.e.
 * an exact split of a rail span; mathematically nothing changes.
 *
 * Classic UIC60 track (standard chain, 0.6 m), Euler-Bernoulli, Rayleigh and Timoshenko,
 * damped, 10 Hz - 5 kHz. Reference plan: load at mid-span 0.3, responses at 0.3 and 0.3 + 6 m
 * (10 spans away). Perturbed plans add one response at 0.3 + delta, delta = 10 cm, 1 cm, 1 mm,
 * 0.1 mm, 10 um (a new node delta away from the load node). Tolerance 1e-9 relative (the
 * transfer point relative to the envelope |alpha_point| |lambda_1|^10): both plans compute the
 * same exact quantity; the extra node only adds an exact span split.
 *
 * Known numerical mechanism when this fails: a span of length delta has stiffness entries up to
 * 12 EI / delta^3 (7.7e16 N/m for 1 mm of UIC60 Euler-Bernoulli rail against ~1e8 N/m of track
 * stiffness); any relative error e of that span matrix that does not respect its rigid-body null
 * space acts on the whole cell as a spurious stiffness e 12 EI / delta^3, so a model that makes
 * every requested point a node loses about eps 12 EI / (delta^3 K_track) of relative accuracy
 * (1e-7 at 1 mm, 0.1 at 10 um). Timoshenko spans are shear-limited (kappa G A / delta: 2.5e13
 * N/m at 10 um) and far less sensitive. This test documents that loss: it fails where the
 * library's answer depends on an unrelated requested point by more than 1e-9. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define NF 40

int main(void)
{
    double f[NF];
    for (int k = 0; k < NF; k++)
        f[k] = ftt_logspace(10.0, 5000.0, k, NF);
    const double deltas[] = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
    const size_t nd = sizeof deltas / sizeof deltas[0];
    const ft_beam_theory th[3] = {FT_BEAM_EULER_BERNOULLI, FT_BEAM_RAYLEIGH, FT_BEAM_TIMOSHENKO};
    for (int t = 0; t < 3; t++) {
        const ft_rail rail = ftt_uic60(th[t]);
        const ft_support chain = ftt_chain();
        const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
        ft_cell cell;
        if (rt_build(&cell, &rail, &chain, NULL, &lay) != 0)
            continue;
        double lam[NF];
        ft_floquet *fq = NULL;
        const ft_floquet_options fo = {.f_max_hz = 5000.0};
        if (ft_floquet_create(&fq, &cell, &fo) == FT_OK) {
            for (int k = 0; k < NF; k++) {
                ft_bloch_wave wv[2];
                ft_floquet_solve(fq, 2 * M_PI * f[k], 0, wv);
                lam[k] = exp(creal(wv[0].mu));
            }
        }
        ft_floquet_destroy(fq);
        const double xl = 0.3;
        const double xr0[2] = {0.3, 6.3};
        double complex ref[NF * 2];
        rt_library(&cell, &xl, 1, xr0, 2, f, NF, 0, ref);
        for (size_t i = 0; i < nd; i++) {
            const double xr[3] = {0.3, 6.3, 0.3 + deltas[i]};
            double complex a[NF * 3];
            rt_library(&cell, &xl, 1, xr, 3, f, NF, 0, a);
            rt_worst w;
            rt_worst_init(&w);
            for (int k = 0; k < NF; k++) {
                rt_worst_update(&w, rt_relerr(a[3 * k], ref[2 * k]), f[k], "point");
                rt_worst_update(&w, cabs(a[3 * k + 1] - ref[2 * k + 1])
                                        / (cabs(ref[2 * k]) * pow(lam[k], 10.0)),
                                f[k], "10 spans");
            }
            char name[160];
            snprintf(name, sizeof name, "%s: extra response %g m from the load",
                     ft_beam_theory_name(th[t]), deltas[i]);
            rt_worst_report(&w, name, 1e-9);
        }
        ft_cell_free(&cell);
    }
    return ftt_summary("test_rec_nodes");
}
