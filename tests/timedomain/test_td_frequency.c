/* Cross-checks of the time-domain track against the exact frequency-domain receptance of the
 * infinite periodic track (ft_receptance_eval).
 *
 * (b) Static load: the deflection under and beside a unit load equals the receptance of the
 *     undamped track at 0.01 Hz. The beam elements are exact in statics and the supports are
 *     discrete springs, so only the truncation of the 60 m track (static decay e^{-beta x},
 *     beta ~ 1.1/m: e^{-30} at the ends) and the inertia left in the 0.01 Hz receptance
 *     (omega^2 m / k ~ 1e-9) remain: tolerance 1e-7. A continuous (Winkler) layout is not exact
 *     in statics: the foundation is a distributed load, and the Timoshenko element's shear
 *     strain is constant per element, so the error falls as h^2: tolerance 1e-3 at 8 elements
 *     per bending wavelength of 2 kHz (measured 5.9e-4) and 3e-4 at 16 (measured 1.5e-4).
 * (a) Stationary harmonic force at midspan and above a sleeper, 16 log-spaced frequencies
 *     20 Hz - 2 kHz: the steady-state amplitude within 2 % of |alpha|. The viscous mapping is
 *     exact at the driving frequency (omega_ref = omega). Mesh: 20 elements per bending
 *     wavelength at 2 kHz (the Timoshenko element's dispersion error is O((kh)^2): 0.2 % there);
 *     64 steps per period (Newmark period error (omega dt)^2 / 12 = 0.08 %); 60 m track with
 *     9 m absorbing layers (the least-decaying wave, 0.5 dB/m above 500 Hz, loses > 40 dB on the
 *     way to the ends and back). The phase must agree within 0.05 rad.
 * (a') Other layouts, the same tolerances: a double-fastener sleeper (heave and pitch, pitch
 *     inertia 4 kg m^2, ballast pitch k_b g^2 / 4), static (1e-7) and harmonic at 100, 400 and
 *     800 Hz (2 %); a rigid-support layout (eliminated deflections) and a layout with every
 *     second sleeper hanging on its pads (ft_support.hanging), static (1e-7).
 * (d) The pinned-pinned peak of the midspan response: located by a parabola through the
 *     largest of five harmonic runs at f_pp (1 +- 0.015 k), within 2 % of ft_pinned_pinned_hz
 *     (the peak of the damped track sits at the band edge; 2 % covers the damping shift and the
 *     1.5 % frequency spacing of the runs). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/receptance.h"
#include "floqtrack/time_domain.h"
#include "tdtest.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;
static const ft_time_domain_vehicle wheel = FTT_WHEEL;

static ft_time_domain_plan *make_plan(const ft_cell *cell, double length, double f_max, int nlam)
{
    ft_time_domain_request rq = {.speeds = {0.0, 0.0, 0.0, FT_TD_SPEED_M_S}, .vehicle = wheel,
                                 .track_length = length, .f_max_hz = f_max,
                                 .elements_per_wavelength = nlam};
    return tdt_plan(cell, &rq);
}

static void static_check(const ft_cell *cell, double tol, const char *name, int nlam)
{
    ft_time_domain_plan *p = make_plan(cell, 60.0, 2000.0, nlam);
    if (!p)
        return;
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(p, &info);
    const double P = cell->period, xc = P * floor(0.5 * info.track_length / P);
    const double xs[3] = {0.0, 0.5 * P, 0.23 * P};
    ft_receptance_plan *rp = NULL;
    if (ft_receptance_plan_create(&rp, cell, xs, 3, xs, 3, 100.0) != FT_OK) {
        ftt_fail("receptance plan: %s", ft_receptance_errmsg(rp));
    } else {
        double complex a[9];
        if (ft_receptance_eval(rp, 2.0 * M_PI * 0.01, 1, a) != FT_OK) {
            ftt_fail("receptance: %s", ft_receptance_errmsg(rp));
        } else {
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double w;
                    if (ft_time_domain_static_deflection(p, xc + xs[i], 1.0, xc + xs[j], &w)
                        != FT_OK) {
                        ftt_fail("static: %s", ft_time_domain_errmsg(p));
                        continue;
                    }
                    char what[96];
                    snprintf(what, sizeof what, "(b) %s/%d static load %.2fP, response %.2fP",
                             name, nlam, xs[i] / P, xs[j] / P);
                    ftt_rel_report(what, w, creal(a[3 * i + j]), tol);
                }
        }
    }
    ft_receptance_plan_destroy(rp);
    ft_time_domain_plan_destroy(p);
}

int main(void)
{
    char err[256];
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&uic60, &chain, NULL, &classic);
    const ft_spring winkler = {.stiffness = 80e6, .loss_factor = 0.3, .damping = 0.0};
    const ft_layout cl = {.kind = FT_LAYOUT_CONTINUOUS, .period = 0.6};
    ft_cell cont = ftt_cell_or_exit(&uic60, NULL, &winkler, &cl);

    /* (b) */
    static_check(&cell, 1e-7, "classic", 8);
    static_check(&cont, 1e-3, "winkler", 8);
    static_check(&cont, 3e-4, "winkler", 16);

    /* (a') double-fastener and rigid layouts */
    {
        ft_support df = chain;
        df.sleeper_mass = 200.0;
        df.sleeper_pitch_inertia = 4.0;
        const ft_layout dfl = {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65,
                               .fastener_gap = 0.25};
        ft_cell dcell;
        if (ft_cell_build(&dcell, &uic60, &df, NULL, &dfl, err, sizeof err) != FT_OK) {
            ftt_fail("double-fastener cell: %s", err);
        } else {
            static_check(&dcell, 1e-7, "double-fastener", 8);
            ft_time_domain_plan *pd = make_plan(&dcell, 60.0, 1000.0, 16);
            ft_receptance_plan *rd = NULL;
            const double xl = 0.0;
            if (pd && ft_receptance_plan_create(&rd, &dcell, &xl, 1, &xl, 1, 2000.0) == FT_OK) {
                ft_time_domain_plan_info in;
                ft_time_domain_plan_info_get(pd, &in);
                const double xc = dcell.period * floor(0.5 * in.track_length / dcell.period);
                const double fs[3] = {100.0, 400.0, 800.0};
                for (int k = 0; k < 3; k++) {
                    double complex a;
                    const ft_time_domain_harmonic h = {.x_force = xc + xl, .x_response = xc + xl,
                                                       .f_hz = fs[k]};
                    ft_time_domain_harmonic_result r;
                    if (ft_receptance_eval(rd, 2.0 * M_PI * fs[k], 0, &a) != FT_OK
                        || ft_time_domain_harmonic_run(pd, &h, &r) != FT_OK) {
                        ftt_fail("double-fastener harmonic %g Hz", fs[k]);
                        continue;
                    }
                    char what[96];
                    snprintf(what, sizeof what, "(a') double-fastener |alpha| %5.0f Hz", fs[k]);
                    ftt_rel_report(what, r.amplitude_m, cabs(a), 0.02);
                }
            }
            ft_receptance_plan_destroy(rd);
            ft_time_domain_plan_destroy(pd);
            ft_cell_free(&dcell);
        }
        /* a cell with a hanging sleeper (ft_support.hanging: on its pads alone) every 2nd bay */
        ft_support hang = chain;
        hang.hanging = 1;
        ft_custom_support hs[2] = {{.x = 0.0, .support = chain}, {.x = 0.6, .support = hang}};
        const ft_layout hl = {.kind = FT_LAYOUT_CUSTOM, .period = 1.2, .n_custom = 2,
                              .custom = hs};
        ft_cell hcell;
        if (ft_cell_build(&hcell, &uic60, NULL, NULL, &hl, err, sizeof err) != FT_OK) {
            ftt_fail("hanging cell: %s", err);
        } else {
            static_check(&hcell, 1e-7, "hanging every 2nd", 8);
            ft_cell_free(&hcell);
        }
        const ft_support pin = {.kind = FT_SUPPORT_RIGID};
        ft_cell rcell;
        ft_custom_support cs[2] = {{.x = 0.0, .support = pin}, {.x = 0.3, .support = chain}};
        const ft_layout cu = {.kind = FT_LAYOUT_CUSTOM, .period = 0.6, .n_custom = 2,
                              .custom = cs};
        if (ft_cell_build(&rcell, &uic60, NULL, NULL, &cu, err, sizeof err) != FT_OK) {
            ftt_fail("rigid cell: %s", err);
        } else {
            static_check(&rcell, 1e-7, "rigid+elastic", 8);
            ft_cell_free(&rcell);
        }
    }

    /* (a) and (d) */
    ft_time_domain_plan *p = make_plan(&cell, 60.0, 2000.0, 20);
    if (!p)
        return 1;
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(p, &info);
    printf("plan: %zu elements (%.4f m), %zu dofs, absorbing layers %.1f m\n", info.n_elements,
           info.element_max, info.n_dofs, info.absorbing_length);
    const double P = cell.period, xc = P * floor(0.5 * info.track_length / P);
    const double xs[2] = {0.5 * P, 0.0};
    const char *where[2] = {"midspan", "above sleeper"};
    ft_receptance_plan *rp = NULL;
    if (ft_receptance_plan_create(&rp, &cell, xs, 2, xs, 2, 3000.0) != FT_OK) {
        printf("FAIL receptance plan: %s\n", ft_receptance_errmsg(rp));
        return 1;
    }
    double worst = 0.0;
    /* FT_TEST_LIGHT (sanitizer builds): 6 of the frequencies, the same span 20 Hz - 2 kHz */
    const int nf = ftt_light() ? 6 : 16;
    for (int k = 0; k < nf; k++) {
        const double f = 20.0 * pow(100.0, (double)k / (nf - 1));
        double complex a[4];
        if (ft_receptance_eval(rp, 2.0 * M_PI * f, 0, a) != FT_OK) {
            ftt_fail("receptance at %g Hz", f);
            continue;
        }
        for (int i = 0; i < 2; i++) {
            const ft_time_domain_harmonic h = {.x_force = xc + xs[i], .x_response = xc + xs[i],
                                               .f_hz = f};
            ft_time_domain_harmonic_result r;
            if (ft_time_domain_harmonic_run(p, &h, &r) != FT_OK || !r.converged) {
                ftt_fail("harmonic %g Hz: %s (converged %d)", f, ft_time_domain_errmsg(p),
                         r.converged);
                continue;
            }
            const double complex ref = a[3 * i];
            const double e = fabs(r.amplitude_m / cabs(ref) - 1.0);
            const double dph = fabs(carg(r.receptance / ref));
            worst = fmax(worst, e);
            char what[96];
            snprintf(what, sizeof what, "(a) |alpha| %7.1f Hz %s", f, where[i]);
            ftt_rel_report(what, r.amplitude_m, cabs(ref), 0.02);
            ftt_expect(dph <= 0.05, "phase %g Hz %s: %.3f rad", f, where[i], dph);
        }
    }
    printf("(a) largest amplitude error 20 Hz - 2 kHz: %.3f %%\n", 100.0 * worst);

    const double fpp = ft_pinned_pinned_hz(&uic60, P, 1);
    double fr[5], amp[5];
    int best = 0;
    for (int k = 0; k < 5; k++) {
        fr[k] = fpp * (1.0 + 0.015 * (k - 2));
        const ft_time_domain_harmonic h = {.x_force = xc + 0.5 * P, .x_response = xc + 0.5 * P,
                                           .f_hz = fr[k]};
        ft_time_domain_harmonic_result r;
        if (ft_time_domain_harmonic_run(p, &h, &r) != FT_OK) {
            ftt_fail("harmonic %g Hz: %s", fr[k], ft_time_domain_errmsg(p));
            amp[k] = 0.0;
            continue;
        }
        amp[k] = r.amplitude_m;
        if (amp[k] > amp[best])
            best = k;
    }
    int c = best < 1 ? 1 : best > 3 ? 3 : best;
    const double y0 = amp[c - 1], y1 = amp[c], y2 = amp[c + 1];
    const double den = y0 - 2.0 * y1 + y2;
    const double shift = den != 0.0 ? 0.5 * (y0 - y2) / den : 0.0;
    const double fpeak = fr[c] + shift * (fr[c + 1] - fr[c]);
    ftt_rel_report("(d) pinned-pinned peak of the midspan response, Hz", fpeak, fpp, 0.02);

    ft_receptance_plan_destroy(rp);
    ft_time_domain_plan_destroy(p);
    ft_cell_free(&cell);
    ft_cell_free(&cont);
    return ftt_summary("test_td_frequency");
}
