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
} ft__point_curve;

/* Called for each resonance found, in ascending frequency: 0 to go on, -1 (out of memory). */
typedef int (*ft__resonance_push)(const char *name, double f_hz, double abs_m_per_n, void *user);

/* The resonances of a point receptance (docs/theory-receptance.md): every local extremum of the
 * grid refined by Brent's method to 1e-10 relative (util/extremum.h), named by where the load is: above a support
 * the first two maxima are full-track and rail-on-pad, a minimum within 15 % of the
 * pinned-pinned frequency fpp (0: none) is pinned-pinned-dip; at mid-span a maximum there is
 * pinned-pinned-peak; every other maximum is a peak (other minima are not reported).
 * Returns 0, -1 when an evaluation failed, -2 when push failed. */
int ft__point_resonances(const ft__point_curve *curve, ft_position_kind load, double fpp,
                         ft__resonance_push push, void *user);

#endif
