/* Small helpers shared across the library's stages (not installed). */
#ifndef FT_UTIL_UTIL_H
#define FT_UTIL_UTIL_H

#include <stddef.h>

/* qsort comparator for doubles, ascending: (x > y) - (x < y) (NaNs compare equal to all). */
int ft__cmp_double(const void *a, const void *b);

/* A malloc'd copy of the NUL-terminated string s (one malloc), or NULL if out of memory. */
char *ft__strdup(const char *s);

/* Seconds on the monotonic clock (CLOCK_MONOTONIC), for timings. */
double ft__now_seconds(void);

/* Stable insertion sort of n elements of `size` bytes: an element moves before its
 * predecessor while before(element, predecessor, ctx) is nonzero (a strict order, so equal
 * elements keep their order). For the short lists of the analyses (roots, breaks, critical
 * speeds, resonances), most of them nearly sorted. */
void ft__sort_stable(void *base, size_t n, size_t size,
                     int (*before)(const void *a, const void *b, void *ctx), void *ctx);

/* Bisection of a bracket [*lo, *hi] across which a predicate changes: side(x) is 1 on lo's side,
 * 0 on hi's, or negative to stop (an error). The midpoint replaces the end of its side while
 * hi - lo > rel_tol |hi|, the midpoint lies strictly between them and fewer than max_it steps
 * were taken. Returns 0, or side's negative value (the bracket as far as it got). */
int ft__bisect(int (*side)(void *ctx, double x), void *ctx, double *lo, double *hi,
               double rel_tol, int max_it);

/* realloc(p, bytes) that keeps p when it fails: the new block, or p with *bad set to 1 (so
 * that several arrays can grow before one check). */
void *ft__realloc_keep(void *p, size_t bytes, int *bad);

/* Room for element n of a growing array of elem-byte elements with capacity *cap (doubled,
 * from `first`): the array, possibly moved, or NULL when out of memory (arr stays valid). */
void *ft__reserve_one(void *arr, size_t n, size_t *cap, size_t elem, size_t first);

#endif
