/* The band-edge finder (edges.c) for any cell whose waves of one set come with exact counts of
 * the natural frequencies with periodic and anti-periodic ends: the one-rail cell
 * (src/floquet) and each family of the two-rail track (src/track/count.c). */
#ifndef FT_FLOQUET_EDGES_H
#define FT_FLOQUET_EDGES_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/status.h"

/* The pairs of four roots z. */
#define FT__EDGE_PAIRS 6

/* FT__EDGE_PRECISE: extended precision, dhat to ~5e-21 (the double S, the quadratic in
 * binary128: cell_quad.c) */
enum { FT__EDGE_ASK_PRECISE = 1, FT__EDGE_PRECISE = 2 };

/* One evaluated frequency of a set of waves. */
typedef struct ft__edge_pt {
    double f;
    int np;         /* propagating wave pairs of the set                                   */
    long n[2];      /* N0, Npi: natural frequencies below f, periodic / anti-periodic ends  */
    double dhat;    /* the scaled discriminant of the two roots that may meet inside (-2, 2)
                       and leave the real axis (< 0: they have; ft__pair_dhat); FT__DHAT_NONE
                       when there are none                                                */
    double zstar;   /* Re (z1 + z2) / 2 of those roots, where they meet                    */
    /* a line of more than two waves: every pair of roots that may meet inside (-2, 2) or has
     * met there (both propagating, or a conjugate pair near the axis or in |z| < 2), each
     * followed on its own between scan points (edges.c, complex_gap); 0 for two waves      */
    int n_pair;
    double pair_dhat[FT__EDGE_PAIRS], pair_zstar[FT__EDGE_PAIRS];
    /* on entry FT__EDGE_ASK_PRECISE asks for the set's extended-precision np, dhat and zstar
     * where it has them (the one-rail cell's quadratic in binary128, for edges.c's shallow
     * dips), else 0; FT__EDGE_PRECISE on return if they are that (an evaluation without one
     * may leave the field as it was)                                                      */
    int precise;
} ft__edge_pt;

/* The scaled discriminant of two roots z1, z2 of the Bloch quadratic(s),
 *     dhat = Re (z1 - z2)^2 / (4 + |z1|^2 + |z2|^2),
 * and *zstar = Re (z1 + z2) / 2, where they meet. (z1 - z2)^2 is the quadratic's discriminant,
 * real through the meeting (negative once the roots are a conjugate pair) and as smooth as the
 * roots' coefficients, so a pair that meets and parts between two scan points leaves a local
 * minimum on the scan; the scale keeps it within [-2, 2] near a pole of the condensed cell
 * (a root through infinity) without flattening it where the roots are small: the earlier
 * ((z1 - z2) / (|z1| + |z2|))^2 is 1 for any two real roots of opposite signs, so a pair that
 * met near z = 0 (theta = pi / 2) left no minimum at all. */
#define FT__DHAT_NONE 2.0
static inline double ft__pair_dhat(double complex z1, double complex z2, double *zstar)
{
    const double complex d = z1 - z2;
    const double a1 = cabs(z1), a2 = cabs(z2);
    *zstar = 0.5 * creal(z1 + z2);
    return creal(d * d) / (4.0 + a1 * a1 + a2 * a2);
}

/* The evaluation of the set at f Hz; a failure leaves its message with the caller's ctx. */
typedef ft_status (*ft__edge_eval)(void *ctx, double f, ft__edge_pt *p);

/* Every pass/stop edge of the set in (f0, f1): a scan of n_scan intervals, each split where the
 * counts show more than one natural frequency with periodic or anti-periodic ends, edges
 * bisected to rel_tol; with gaps, local minima of dhat between scan points refined (the
 * complex stopping bands): gaps 1 for two waves (between passing points of equal counts), 2 for
 * more (wherever the middle point has two roots inside; each listed pair's minima too, the
 * count changes of passing stretches probed, intervals with count changes sub-scanned).
 * *edges (ascending, caller frees), *first_pass the state at f0. */
ft_status ft__edges_find(ft__edge_eval eval, void *ctx, double f0, double f1, size_t n_scan,
                         double rel_tol, int gaps, double **edges, size_t *n_edges,
                         int *first_pass);

/* The same scan on n_workers threads (util/parallel.h), ctx[k] the context of worker k
 * (contexts of the same set, built alike: the same numbers on any of them): the edges are
 * bit-identical on any number of workers. On a failure *failed_worker (may be NULL) says whose
 * context holds the message (the lowest failing scan point's, or interval's once every scan
 * point is evaluated). */
ft_status ft__edges_find_par(ft__edge_eval eval, void *const *ctx, int n_workers, double f0,
                             double f1, size_t n_scan, double rel_tol, int gaps, double **edges,
                             size_t *n_edges, int *first_pass, int *failed_worker);

#endif
