/* Resonances named by their physics (issue 16 item 5): above a support, the receptance maximum
 * nearest (within a factor 1.6) to each closed-form resonance of the support chain is named
 * after it, and a resonance the chain does not have is not named.
 *
 * The independent reference is the two-mass model of the chain per fastener, rail mass
 * m_r = m d on the pad k_p, sleeper m_s on the ballast k_b:
 *   m_r m_s x^2 - (m_r (k_p + k_b) + m_s k_p) x + k_p k_b = 0,  x = omega^2,
 * computed here by its own quadratic formula; a pad to the ground (slab, no sleeper) has the
 * single rail-on-pad resonance sqrt(k_p / m_r). The infinite track's peaks lie within 10 % of
 * it (the rail's bending spreads the mass over more than one bay: measured 78 vs 84 Hz and 326
 * vs 329 Hz on the classic track).
 * 1. classic ballasted track: full-track near 84 Hz and rail-on-pad near 329 Hz, each once;
 * 2. slab-type track (pads to the ground, no sleeper): the peak near sqrt(k_p / m_r) is
 *    rail-on-pad, no full-track (main called it full-track and a peak near 1 kHz rail-on-pad);
 *    other maxima are plain peaks. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rtest.h"

static void check(const char *name, const ft_support *s, double f_ft, double f_rp)
{
    const ft_rail rail = ftt_uic60(FT_BEAM_TIMOSHENKO);
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&rail, s, NULL, &lay);
    const ft_position at[2] = {{FT_POS_SUPPORT, 0.0}, {FT_POS_MIDSPAN, 0.0}};
    const ft_receptance_request rq = {.f_min = 10.0, .f_max = 3000.0, .points = 400,
                                      .log_spacing = 1, .n_load = 2, .load_at = at,
                                      .tdr_load_offset = -1.0};
    ft_receptance_result r;
    char err[256] = "";
    if (ft_receptance_analyse(&cell, &rq, &r, err, sizeof err) != FT_OK) {
        ftt_fail("%s: %s", name, err);
        ft_cell_free(&cell);
        return;
    }
    int n_ft = 0, n_rp = 0;
    for (size_t i = 0; i < r.n_resonances; i++) {
        const ft_resonance *x = &r.resonances[i];
        printf("  %s: %-20s %-10s %9.3f Hz\n", name, x->name, x->position, x->f_hz);
        if (!strcmp(x->name, "full-track")) {
            n_ft++;
            CHECK(f_ft > 0.0 && fabs(log(x->f_hz / f_ft)) < log(1.1));
        } else if (!strcmp(x->name, "rail-on-pad")) {
            n_rp++;
            CHECK(f_rp > 0.0 && fabs(log(x->f_hz / f_rp)) < log(1.1));
        }
    }
    char what[96];
    snprintf(what, sizeof what, "%s: full-track named %d times, rail-on-pad %d", name, n_ft, n_rp);
    ftt_require(what, n_ft == (f_ft > 0.0) && n_rp == (f_rp > 0.0), "each resonance it has, once");
    ft_receptance_result_free(&r);
    ft_cell_free(&cell);
}

int main(void)
{
    const double mr = 60.0 * 0.6, w = 2.0 * M_PI;
    const ft_support chain = ftt_chain();
    {
        const double kp = chain.pad.stiffness, kb = chain.ballast.stiffness, ms = chain.sleeper_mass;
        const double a = mr * ms, b = mr * (kp + kb) + ms * kp, c = kp * kb;
        const double x1 = (b - sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
        const double x2 = (b + sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
        check("ballasted", &chain, sqrt(x1) / w, sqrt(x2) / w);
    }
    {
        ft_support slab = {.kind = FT_SUPPORT_ELASTIC, .pad = {60e6, 0.25, 0.0}};
        check("slab", &slab, 0.0, sqrt(slab.pad.stiffness / mr) / w);
    }
    return ftt_summary("rec_names");
}
