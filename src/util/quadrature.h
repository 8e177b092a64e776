/* Adaptive Gauss-Kronrod quadrature of vector-valued complex integrands (not installed).
 *
 * The 7-point Gauss / 15-point Kronrod pair on every panel; the error estimate of a panel is the
 * largest |K15 - G7| over the components. Global adaptive bisection: the panel with the largest
 * error estimate is halved until the summed estimate meets the target (Piessens et al.,
 * QUADPACK, 1983, the QAG strategy; the vector form keeps one panel list for all components,
 * so components that share a resonance share its refinement). A workspace holds the panel
 * list; integrals can be nested by giving each level its own workspace. */
#ifndef FT_UTIL_QUADRATURE_H
#define FT_UTIL_QUADRATURE_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/status.h"

/* The integrand: nc components at x into out (nc as given to ft__quad_adaptive). A status other
 * than FT_OK stops the integration and is returned. */
typedef ft_status (*ft__quad_fn)(void *ctx, double x, double complex *out);

/* A panel: its ends and error estimate. */
typedef struct ft__quad_panel {
    double a, b, err;
} ft__quad_panel;

typedef struct ft__quad_ws {
    size_t nc_max;          /* components the buffers hold                                   */
    size_t cap;             /* panels the panel arrays hold (grown on demand)                 */
    ft__quad_panel *pan;
    double complex *res;    /* cap x nc_max: the K15 values of each panel                     */
    size_t *heap;           /* max-heap of panels by error estimate                           */
    double complex *total;  /* nc_max each: the running sum and the rule's scratch vectors    */
    double complex *fk, *fg, *f1, *f2;
} ft__quad_ws;

/* An empty workspace for integrands of up to nc_max components (FT_OK or FT_ERR_NOMEM, then
 * nothing is left allocated). */
ft_status ft__quad_ws_init(ft__quad_ws *ws, size_t nc_max);
void ft__quad_ws_free(ft__quad_ws *ws);

/* When to stop: the summed error estimate <= max(rtol |res[main] + extra|, atol), res[main]
 * the running value of component `main` including what res held on entry (extra: a part of
 * the same quantity integrated elsewhere, e.g. tails); at most max_intervals panels (0:
 * 200000). */
typedef struct ft__quad_target {
    size_t main;
    double complex extra;
    double rtol, atol;
    size_t max_intervals;
} ft__quad_target;

typedef struct ft__quad_out {
    double err;             /* the summed error estimate (panels too small to split included) */
    int converged;          /* 0: the panel limit was reached, or no panel could be split       */
} ft__quad_out;

/* Integrate fn over the panels edges[0] < edges[1] < ... < edges[n_edges - 1] (empty panels
 * are skipped) and add the nc components to res. FT_OK (convergence is reported in *out, not
 * as an error), the integrand's status, or FT_ERR_NOMEM. */
ft_status ft__quad_adaptive(ft__quad_ws *ws, ft__quad_fn fn, void *ctx, size_t nc,
                            const double *edges, size_t n_edges, const ft__quad_target *target,
                            double complex *res, ft__quad_out *out);

/* The Gauss-Kronrod 7/15 rule on [-1, 1]: xk[0..7] (xk[7] = 0), wk[0..7], wg[0..3] (the Gauss
 * weights of xk[1], xk[3], xk[5], xk[7]). */
void ft__quad_gk15_rule(const double **xk, const double **wk, const double **wg);

#endif
