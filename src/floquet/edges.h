/* The band-edge finder (edges.c) for any cell whose waves of one set come with exact counts of
 * the natural frequencies with periodic and anti-periodic ends: the one-rail cell
 * (src/floquet) and each family of the two-rail track (src/track/count.c). */
#ifndef FT_FLOQUET_EDGES_H
#define FT_FLOQUET_EDGES_H

#include <stddef.h>

#include "floqtrack/status.h"

/* One evaluated frequency of a set of waves. */
typedef struct ft__edge_pt {
    double f;
    int np;         /* propagating wave pairs of the set                                   */
    long n[2];      /* N0, Npi: natural frequencies below f, periodic / anti-periodic ends  */
    double dhat;    /* the normalised discriminant of the two roots that may meet inside
                       (-2, 2) and leave the real axis (< 0: they have); 1 when none       */
    double zstar;   /* Re (z1 + z2) / 2 of those roots, where they meet                    */
} ft__edge_pt;

/* The evaluation of the set at f Hz; a failure leaves its message with the caller's ctx. */
typedef ft_status (*ft__edge_eval)(void *ctx, double f, ft__edge_pt *p);

/* Every pass/stop edge of the set in (f0, f1): a scan of n_scan intervals, each split where the
 * counts show more than one natural frequency with periodic or anti-periodic ends, edges
 * bisected to rel_tol; with gaps, local minima of dhat between scan points refined (the
 * complex stopping bands): gaps 1 for two waves (between passing points of equal counts), 2 for
 * more (wherever the middle point has two roots inside). *edges (ascending, caller frees), *first_pass the state at f0. */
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
