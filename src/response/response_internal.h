/* floqtrack — what the receptance analyses share (internal to the library): the search for the
 * resonances of a point receptance, used by the one-rail analysis (analysis.c) and the
 * two-rail runner (src/run/run_track.c). */
#ifndef FT_RESPONSE_INTERNAL_H
#define FT_RESPONSE_INTERNAL_H

#include <stddef.h>

#include "floqtrack/receptance.h"

/* One load's point receptance: |alpha| at the grid frequencies and at any frequency. */
typedef struct ft__point_curve {
    size_t n_freq;
    const double *f_hz;
    double (*grid)(size_t k, void *user);           /* |alpha| at f_hz[k]                   */
    int (*eval)(double f, void *user, double *abs); /* |alpha| at f: 0, or -1 on failure    */
    void *user;
    /* closed-form estimates of the full-track and rail-on-pad resonances of the support chain
     * (ft__chain_resonances; the two-rail runner: each family's chain), Hz; 0: the chain has no
     * such resonance. have_estimates 0: the first two maxima above a support take the names
     * (the two-rail runner's loads on one rail). */
    double f_est[2];
    int have_estimates;
} ft__point_curve;

/* The full-track (rail and sleeper on the ballast, f[0]) and rail-on-pad (rail on its pads
 * against the sleeper, f[1]) resonances of a cell's support chain as a two-mass system: the
 * rail mass m P / n per fastener (n fasteners per period P) on the mean pad stiffness per
 * fastener k_p, the sleeper's share m_s on the ballast k_b, the two roots of
 * m_r m_s x^2 - (m_r (k_p + k_b) + m_s k_p) x + k_p k_b = 0, x = omega^2 (the classic track:
 * 84 and 329 Hz against its receptance peaks at 78 and 326 Hz). A pad to the ground has the
 * rail-on-pad resonance only, sqrt(k_p / m_r); a pad in series with the ballast without a
 * sleeper mass, and a continuous foundation (sqrt(c / m)), the full-track one only; rigid
 * supports none (0). */
void ft__chain_resonances(const ft_cell *cell, double f[2]);

/* The two modes of the chain rail mass mr on the pad kp on the sleeper mass ms on the bed kb
 * (all per fastener), Hz, ascending: the roots above. */
void ft__chain2_resonances(double mr, double kp, double ms, double kb, double f[2]);

/* Called for each resonance found, in ascending frequency: 0 to go on, -1 (out of memory). */
typedef int (*ft__resonance_push)(const char *name, double f_hz, double abs_m_per_n, void *user);

/* The resonances of a point receptance (docs/theory-receptance.md): every local extremum of the
 * grid refined by Brent's method to 1e-10 relative (util/extremum.h), named by where the load
 * is: above a support the maximum nearest to each closed-form estimate (within a factor 1.6)
 * is full-track or rail-on-pad (without estimates: the first two maxima), a minimum within 15 % of the
 * pinned-pinned frequency fpp (0: none) is pinned-pinned-dip; at mid-span a maximum there is
 * pinned-pinned-peak; every other maximum is a peak (other minima are not reported).
 * Returns 0, -1 when an evaluation failed, -2 when push failed. */
int ft__point_resonances(const ft__point_curve *curve, ft_position_kind load, double fpp,
                         ft__resonance_push push, void *user);

#endif
