/* tests/two_rail — an independent LONG FINITE MODEL of the two-rail track (trfm.c).
 *
 * Both rails and every sleeper as exact Euler-Bernoulli beam elements, written here from
 * scratch: the state (w, w', w'', w''') of w'''' = beta^4 w, beta^4 = (mu omega^2 - k)/EI*, is
 * carried across an element by the Krylov functions g_j(x) = sum_n beta^(4n) x^(4n+j)/(4n+j)!
 * (entire in beta^4, no fourth root and no cancellation for the short elements used,
 * |beta| L <= 2), and the element's dynamic stiffness follows from the end states by virtual
 * work (end forces (EI w''', -EI w'') at 0 and (-EI w''', EI w'') at L). A sleeper is a beam
 * along y on its bed zones (an under-sleeper pad in series), with its crack (a rotational
 * spring, a hinge, a shear spring) and a torsion-rigid pitch for two fasteners a seat; or a
 * rigid body (heave, roll, pitch) whose bed integrals are taken here. Pads couple the rail
 * nodes to the sleeper's seats. The rails end free at x_left and x_right; everything is one
 * banded complex system (LAPACKE_zgbsv) ordered along the track. It uses no library code:
 * only the plain structs ft_rail, ft_spring and ft_sleeper carry the parameters.
 */
#ifndef FT_TRFM_H
#define FT_TRFM_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/track.h"

/* One sleeper of the finite model (explicit: every derived value given). */
typedef struct fm2_sleeper {
    double x_seat[2];       /* rail positions of the two rail seats (seat centres), m       */
    double y_seat[2];       /* their positions along the sleeper from its centre, m         */
    int n_f;                /* fasteners a seat: 1 or 2 (at x_seat -/+ gap/2)              */
    double gap;
    ft_spring pad[2];       /* per fastener, rail 0 / rail 1; stiffness 0: no fastening     */
    ft_sleeper body;        /* model, section, explicit bed zones, usp, crack, hanging,
                               roll_inertia (rigid, explicit), pitch_inertia, ballast_pitch
                               (explicit)                                                  */
} fm2_sleeper;

typedef struct fm2_model {
    ft_rail rail;           /* both rails, Euler-Bernoulli                                  */
    double x_left, x_right; /* free rail ends, m                                            */
    size_t n;
    const fm2_sleeper *sl;
} fm2_model;

typedef struct fm2_load {
    int kind;               /* 0 rail 0, 1 rail 1, 2 in phase, 3 out of phase (+1, -1)     */
    double x;
} fm2_load;

/* Unit loads (n_load <= 8, one factorisation), rail deflections at the points (rail, x):
 * w[l * n_pt + j]; and, if sl_index < n, that sleeper's deflections at its seats and centre and
 * bending moments there (M = EI w''): out[l * 6 + (w_seat0, w_seat1, w_centre, M_seat0,
 * M_seat1, M_centre)] (a rigid sleeper: moments 0). Returns 0 on success. */
int fm2_solve(const fm2_model *m, double omega, const fm2_load *loads, size_t n_load,
              const ft_track_point *pts, size_t n_pt, double complex *w, size_t sl_index,
              double complex *out);

#endif
