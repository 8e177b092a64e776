/* One-dimensional extremum refinement (not installed): Brent's method, then the vertex of a
 * parabola extrapolated over the spacings the rounding noise of the function allows.
 *
 * Brent's method (Brent 1973, "Algorithms for minimization without derivatives", ch. 5):
 * parabolic interpolation through the three best points, with a golden-section step wherever
 * the parabola is not trusted, on a bracket that shrinks around the best point.
 *
 * Near an extremum x* a function is flat: f(x* + d) = f* + f'' d^2 / 2 + f''' d^3 / 6 + ...,
 * and its computed values carry a relative rounding noise e. Comparisons of values (golden
 * section, Brent) cannot tell points apart closer than about l sqrt(2 e), l = sqrt(|f* / f''|)
 * the length over which f changes by itself: for a resonance peak of damping ratio zeta,
 * l = zeta f_peak / sqrt(2) and e = 1e-16 give 1e-9 relative at zeta = 0.1, so a 1e-10 target
 * is not reached by comparisons alone. The vertex v(h) of the parabola through x, x +- h is not
 * limited that way: its noise error is ~ e l^2 / h only, and its bias is a series in h^2
 * (-f''' h^2 / (6 f'') first), which Richardson extrapolation over h, h/2, h/4, ... removes
 * (Romberg's table: ~ l e^(4/5), 1e-13 l at e = 1e-16, where the higher derivatives scale
 * with l; a peak skewed on a shorter length is followed down the table until the noise
 * dominates). So the search ends, where the comparisons were noise-limited, with that
 * extrapolated vertex. */
#ifndef FT_UTIL_EXTREMUM_H
#define FT_UTIL_EXTREMUM_H

#include <stddef.h>

#include "floqtrack/status.h"

/* f(x) into *fx; a status other than FT_OK stops the search and is returned. */
typedef ft_status (*ft__fn1)(void *ctx, double x, double *fx);

typedef struct ft__extremum_opts {
    int sign;            /* +1: a maximum, -1: a minimum                                      */
    double rel_tol;      /* wanted relative accuracy of the abscissa                          */
    double noise;        /* relative rounding noise of the values of f; 0: 4 DBL_EPSILON       */
    size_t max_eval;     /* evaluations of f at most; 0: 200                                   */
} ft__extremum_opts;

typedef struct ft__extremum_result {
    double x, fx;        /* the extremum and f there                                           */
    size_t n_eval;
    int converged;       /* Brent met rel_tol (or the noise limit) within max_eval             */
    int polished;        /* the extrapolated vertex was used                                    */
} ft__extremum_result;

/* The extremum of f in the bracket [a, b] around x0 (a < x0 < b with f(x0) at least as good as
 * f(a) and f(b), e.g. the best point of a grid and its neighbours; x0 outside (a, b) or NaN: the
 * golden-section point is used). f0 = f(x0) if known, else NaN. */
ft_status ft__extremum(ft__fn1 f, void *ctx, double a, double b, double x0, double f0,
                       const ft__extremum_opts *opts, ft__extremum_result *res);

#endif
