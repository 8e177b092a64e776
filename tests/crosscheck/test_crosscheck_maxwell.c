/* Cross-checks (a) and (b) on the standard UIC60 track whose pad and ballast carry the causal
 * Maxwell loss law with their loss factors as given (pad 0.25, ballast 1; 12 terms over
 * 1-2000 Hz): both domains carry the law exactly (the time domain by the branches' internal
 * variables, src/timedomain/maxwell.c), so (b), the constant load moving at 50, 100 and
 * 200 km/h, must agree within the 3 % (measured: docs/theory-time-domain.md) where the
 * sign-corrected hysteretic law was -25.6 %; and (a), the harmonic steady state of the finite
 * track against the exact receptance with the law, is an independent check of the branches'
 * integration: 2 % as in test_crosscheck (the Newmark step's frequency warping, 16 steps or
 * more a period, is below 0.5 %). The static check (1e-6) holds because k*(0) = k. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/crosscheck.h"
#include "floqtrack/floqtrack.h"

int main(void)
{
    const ft_rail rail = {.beam = FT_BEAM_TIMOSHENKO, .E = 2.1e11, .second_moment = 3.055e-5,
                          .mass = 60.0, .A = 7.69e-3, .G = 8.1e10, .kappa = 0.4,
                          .loss_factor = 0.02};
    ft_support chain = {.kind = FT_SUPPORT_ELASTIC, .pad = {120e6, 0.25, 0.0},
                        .has_sleeper = 1, .sleeper_mass = 140.0, .has_ballast = 1,
                        .ballast = {50e6, 1.0, 0.0}, .loss_law = FT_LOSS_MAXWELL,
                        .maxwell_terms = 12, .maxwell_band_hz = {10.0, 2000.0}};
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell;
    char err[512];
    if (ft_support_loss_law_check(&chain, err, sizeof err) != FT_OK
        || ft_cell_build(&cell, &rail, &chain, NULL, &classic, err, sizeof err) != FT_OK) {
        printf("FAIL cell: %s\n", err);
        return 1;
    }
    ft_crosscheck_request rq = {.f_min = 20, .f_max = 2000, .points = 3, .track_length = 120,
                                .speeds_kmh = {50.0, 100.0, 200.0}, .n_speeds = 3};
    ft_crosscheck_result r;
    if (ft_crosscheck_run(&cell, &rq, &r, err, sizeof err) != FT_OK) {
        printf("FAIL crosscheck: %s\n", err);
        ft_cell_free(&cell);
        return 1;
    }
    int failures = 0;
    for (size_t i = 0; i < r.n_rows; i++) {
        const ft_crosscheck_row *x = &r.rows[i];
        if (strcmp(x->check, "b") == 0)
            printf("(b) %5.0f km/h: mean deflection frequency domain %.6e m, time domain %.6e m, "
                   "worst step %.3f %%\n", x->speed_kmh, x->frequency_domain, x->time_domain,
                   100.0 * x->rel_diff);
    }
    printf("(a) %.3f %%, phase %.4f rad; static %.2e; (b) %.3f %%; (c) %.3f %%; (d) %.3f %%\n",
           100 * r.worst_a, r.worst_phase_a, r.worst_static, 100 * r.worst_b, 100 * r.worst_c,
           100 * r.worst_d);
    failures += !(r.worst_b < 0.03);
    failures += !(r.worst_a < 0.02);
    failures += !(r.worst_phase_a < 0.05);
    failures += !(r.worst_static < 1e-6);
    printf("%s: (b) < 3 %%, (a) < 2 %% and 0.05 rad, static < 1e-6\n", failures ? "FAIL" : "ok");
    ft_crosscheck_result_free(&r);
    ft_cell_free(&cell);
    return failures ? 1 : 0;
}
