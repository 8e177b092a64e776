/* The crosscheck analysis must show the time domain agreeing with the frequency domain on the
 * standard UIC60 track within the 2 % for (a) the harmonic amplitude (phase within
 * 0.05 rad) and (d) the pinned-pinned peak; (b) the static deflection of the same finite
 * element model is exact in statics, 1e-6 (the 120 m track and its absorbing ends leave ~1e-8). */
#include <math.h>
#include <stdio.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"

int main(void)
{
    const ft_rail rail = {.beam = FT_BEAM_TIMOSHENKO, .E = 2.1e11, .second_moment = 3.055e-5,
                          .mass = 60.0, .A = 7.69e-3, .G = 8.1e10, .kappa = 0.4,
                          .loss_factor = 0.02};
    const ft_support chain = {.kind = FT_SUPPORT_ELASTIC, .pad = {120e6, 0.25, 0.0},
                              .has_sleeper = 1, .sleeper_mass = 140.0, .has_ballast = 1,
                              .ballast = {50e6, 1.0, 0.0}};
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell;
    char err[512];
    if (ft_cell_build(&cell, &rail, &chain, NULL, &classic, err, sizeof err) != FT_OK) {
        printf("FAIL cell: %s\n", err);
        return 1;
    }
    const ft_crosscheck_request rq = {.f_min = 20, .f_max = 2000, .points = 8, .track_length = 120};
    ft_crosscheck_result r;
    if (ft_crosscheck_run(&cell, &rq, &r, err, sizeof err) != FT_OK) {
        printf("FAIL crosscheck: %s\n", err);
        ft_cell_free(&cell);
        return 1;
    }
    printf("(a) %.3f %%, phase %.4f rad; (b) %.2e; (d) %.3f %%\n", 100 * r.worst_a,
           r.worst_phase_a, r.worst_b, 100 * r.worst_d);
    int failures = 0;
    failures += !(r.worst_a < 0.02);
    failures += !(r.worst_phase_a < 0.05);
    failures += !(r.worst_b < 1e-6);
    failures += !(r.worst_d < 0.02);
    failures += r.n_rows != 2 + 4 * 8 + 1;
    printf(failures ? "%d failures\n" : "crosscheck: all checks passed\n", failures);
    ft_crosscheck_result_free(&r);
    ft_cell_free(&cell);
    return failures ? 1 : 0;
}
