/* Issue 16 item 6: the deflection behind a supercritical constant load is larger than ahead of
 * it on a track whose supports carry the causal Maxwell loss law (src/model/loss_law.c), the
 * periodic-track moving load's deflection line (docs/theory-moving-periodic.md, section 9).
 *
 * Above the critical speed the track's bending waves are left behind the load: the energy the
 * load feeds them is radiated backwards and the line is asymmetric. A loss law that is not
 * causal hides this: k (1 + i eta) at every ground frequency (FT_MOVING_LOSS_AS_WRITTEN, the
 * issue's "as written") damps the waves of negative ground frequency with the wrong sign, and
 * the constant load's line at any speed comes out symmetric, w(-xi) = w(xi) (its ground
 * frequency is kV: the as-written stiffness is even in k, the response even in xi). The test
 * shows that contrast: the as-written line is symmetric to round-off (so the test below can
 * fail), the Maxwell line is not.
 *
 * Track: UIC60 Timoshenko rail on pads to the ground (20 MN/m, eta 0.25, no sleeper) at 0.6 m,
 * the pad's law Maxwell over 1-2000 Hz, 12 branches. Its static continuous critical speed
 * (4 k EI / m^2)^(1/4), k = 20e6 / 0.6 N/m^2, is 698 m/s (the law stiffens the pad at frequency,
 * docs/theory-bands.md, which raises it somewhat). The load runs at 1400 m/s, twice that and
 * below the module's limit (0.9 of the shear wave speed, 1834 m/s). Measure: the largest |w|
 * over 1 <= |xi| <= 12 m behind (xi < 0) and ahead (xi > 0), the load at mid-span; the
 * threshold, behind > 2 x ahead, is well below the measured 5.1 (Maxwell) and 15.5 (the
 * sign-corrected law) and far above the as-written 1.000. */
#include "floqtrack/moving_analysis.h"
#include "mptest.h"

#define N_XI 12

/* The largest |w| behind and ahead of the load (its line at xi = +-1 .. +-12 m, load at
 * x = 0.3 m, mid-span) at speed V with the given loss model. */
static void line(const ft_cell *c, double V, ft_moving_loss_model model, double *behind,
                 double *ahead, double *asym)
{
    double xl[2 * N_XI], xr[2 * N_XI];
    for (int k = 0; k < N_XI; k++) {
        xl[2 * k] = xl[2 * k + 1] = 0.3;
        xr[2 * k] = 0.3 - (double)(k + 1); /* behind: the load moves towards +x */
        xr[2 * k + 1] = 0.3 + (double)(k + 1);
    }
    const double f0 = 0.0;
    ft_moving_periodic_request rq = mpt_request(&V, 1, &f0, 1);
    rq.loss_model = model;
    rq.rel_tol = 1e-8;
    rq.n_harmonics = 16;
    rq.x_exact_m = xl;
    rq.x_response_m = xr;
    rq.n_exact = 2 * N_XI;
    double complex W[33], ex[2 * N_XI];
    mpt_eval_once(c, &rq, V, 0.0, W, NULL, ex);
    *behind = *ahead = *asym = 0.0;
    double wmax = 0.0;
    for (int k = 0; k < N_XI; k++) {
        *behind = fmax(*behind, cabs(ex[2 * k]));
        *ahead = fmax(*ahead, cabs(ex[2 * k + 1]));
        wmax = fmax(wmax, fmax(cabs(ex[2 * k]), cabs(ex[2 * k + 1])));
    }
    for (int k = 0; k < N_XI; k++)
        *asym = fmax(*asym, cabs(ex[2 * k] - ex[2 * k + 1]));
    *asym /= wmax;
}

/* The moving-load analysis on a cell whose supports carry the law: the continuous module (a
 * Winkler foundation of one ft_spring, the supports smeared) cannot carry it, and the smeared
 * foundation's loss factor at omega -> 0 is 0 under the law, so its damped outputs (the
 * response map, the constant load against speed) are refused, flagged law_not_smeared, not
 * computed as an undamped foundation's; the undamped maps and the periodic track (with the
 * law) are there. The same cell with the constant law computes them all. */
static void analysis_refusal(const ft_cell *cm, const ft_cell *cc)
{
    const ft_moving_analysis_request rq = {.speed_min_m_s = 50.0, .speed_max_m_s = 50.0,
                                           .speed_points = 1, .f_min_hz = 0.0, .f_max_hz = 10.0,
                                           .f_points = 2, .force_constant_n = 1e5};
    ft_moving_analysis a;
    ft_status st = ft_moving_analyse(cm, &rq, &a);
    ftt_check(st == FT_OK && a.law_not_smeared && !a.constant_abs_w_m && a.n_constant == 0
                  && a.continuous.n_response == 0 && a.continuous.n_regions > 0 && a.has_periodic
                  && a.n_profile > 0,
              "maxwell cell, moving_load analysis: status %d (%s), law_not_smeared %d; the "
              "smeared foundation's constant load (%zu) and response map (%zu) not computed, its "
              "regions (%zu), the periodic track (%d) and its deflection lines (%zu) computed",
              (int)st, st == FT_OK ? "ok" : ft_errmsg(), a.law_not_smeared, a.n_constant,
              a.continuous.n_response, a.continuous.n_regions, a.has_periodic, a.n_profile);
    ft_moving_analysis_free(&a);
    st = ft_moving_analyse(cc, &rq, &a);
    ftt_check(st == FT_OK && !a.law_not_smeared && a.n_constant == 1
                  && a.continuous.n_response > 0,
              "constant-law cell, moving_load analysis: law_not_smeared %d, constant load %zu, "
              "response map %zu", a.law_not_smeared, a.n_constant, a.continuous.n_response);
    ft_moving_analysis_free(&a);
}

int main(void)
{
    ft_support s;
    memset(&s, 0, sizeof s);
    s.kind = FT_SUPPORT_ELASTIC;
    s.pad.stiffness = 20e6;
    s.pad.loss_factor = 0.25;
    ft_support m = s;
    m.loss_law = FT_LOSS_MAXWELL;
    m.maxwell_terms = 12;
    m.maxwell_band_hz[0] = 1.0;
    m.maxwell_band_hz[1] = 2000.0;
    ft_cell cc = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_CLASSIC);
    ft_cell cm = mpt_cell(FT_BEAM_TIMOSHENKO, &m, FT_LAYOUT_CLASSIC);
    const double V = 1400.0;
    double b, a, asym;
    /* the as-written law: a symmetric line (the defect of the issue) */
    line(&cc, V, FT_MOVING_LOSS_AS_WRITTEN, &b, &a, &asym);
    ftt_check(asym <= 1e-6, "as-written k (1 + i eta), V = %g m/s: the line is symmetric, "
              "max |w(-xi) - w(xi)| / max |w| = %.2e (<= 1e-6): behind %.4e, ahead %.4e m/N; "
              "a test of behind > ahead fails on it", V, asym, b, a);
    /* the Maxwell law: the waves behind the load */
    line(&cm, V, FT_MOVING_LOSS_CAUSAL, &b, &a, &asym);
    ftt_check(b > 2.0 * a, "maxwell, V = %g m/s: behind %.4e m/N > 2 x ahead %.4e m/N "
              "(ratio %.2f; asymmetry %.2f)", V, b, a, b / a, asym);
    /* the sign-corrected hysteretic law, the moving-load default, agrees in kind */
    line(&cc, V, FT_MOVING_LOSS_CAUSAL, &b, &a, &asym);
    ftt_check(b > 2.0 * a, "causal k (1 + i eta sgn omega), V = %g m/s: behind %.4e m/N > 2 x "
              "ahead %.4e m/N (ratio %.2f)", V, b, a, b / a);
    analysis_refusal(&cm, &cc);
    ft_cell_free(&cc);
    ft_cell_free(&cm);
    return ftt_summary("test_mp_supercritical");
}
