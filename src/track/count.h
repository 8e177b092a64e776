/* Counting the natural frequencies of the two-rail cell (count.c; docs/theory-two-rail.md,
 * "Band edges by count"): the Wittrick-Williams count J = J0 + s{K} of each line closed
 * periodically and anti-periodically, and the band edges of each family from it. */
#ifndef FT_TRACK_COUNT_H
#define FT_TRACK_COUNT_H

#include "track/track_plan.h"

typedef struct ft__tr_counter ft__tr_counter;

/* A counter for the lines of fq (its work attached to fq's lines and types until destroyed;
 * destroy it before fq). FT_OK, FT_ERR_NOMEM, or FT_ERR_INVALID with a message (a sleeper of a
 * symmetric cell whose mesh is not symmetric). */
ft_status ft__tr_counter_create(ft__tr_counter **out, ft_track_floquet *fq, char *err,
                                size_t errlen);
void ft__tr_counter_destroy(ft__tr_counter *c);

/* The undamped waves of line i (a family of a split cell, or the two-rail line) at omega and
 * counts[0], counts[1]: its natural frequencies below omega closed periodically and
 * anti-periodically. FT_ERR_NUMERIC with fq->errmsg on a singular point. */
ft_status ft__tr_count_line(ft__tr_counter *c, int i, double omega, ft__tr_waves *w,
                            long counts[2]);

/* The band edges of line i in (f0, f1) (ascending, *edges malloc'd) and its state at f0: the
 * finder of src/floquet/edges.c on the counts. A message "at F Hz: ..." in err on failure. */
ft_status ft__tr_count_edges(ft__tr_counter *c, int i, double f0, double f1, size_t n_scan,
                             double rel_tol, double **edges, size_t *n_edges, int *first_pass,
                             char *err, size_t errlen);

/* The propagating wave pairs of line i at f Hz (undamped), decided by the counts where
 * round-off could not. */
ft_status ft__tr_count_np(ft__tr_counter *c, int i, double f, int *np, char *err, size_t errlen);

/* The number of negative eigenvalues of the real symmetric n x n matrix K (column-major,
 * overwritten) from LAPACK's symmetric indefinite factorisation (inertia of the block diagonal
 * factor: Sylvester's law); -1 if the factorisation fails. ipiv: n, work: lwork >= n. */
long ft__tr_sym_negcount(double *K, size_t n, lapack_int *ipiv, double *work, lapack_int lwork);

/* The number of negative eigenvalues of the real part of a line's interior system K_II, as
 * assembled (line.c calls it before the factorisation when counting). */
long ft__tr_line_kii_negcount(const ft__tr_line *ln);

#endif
