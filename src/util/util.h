/* Small helpers shared across the library's stages (not installed). */
#ifndef FT_UTIL_UTIL_H
#define FT_UTIL_UTIL_H

#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* free() each of n owned blocks: the clear and destroy functions list what they own in one
 * table (FT__FREE_ALL(a->x, a->y, ...)) rather than a line each. */
static inline void ft__free_all(void *const *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(p[i]);
}
#define FT__FREE_ALL(...)                                                                          \
    do {                                                                                           \
        void *const owned_[] = {__VA_ARGS__};                                                      \
        ft__free_all(owned_, sizeof owned_ / sizeof owned_[0]);                                    \
    } while (0)

/* A result's free function: every owned array of the struct *s freed and *s zeroed (s may be
 * NULL). */
#define FT__FREE_AND_ZERO(s, ...)                                                                  \
    do {                                                                                           \
        if (s) {                                                                                   \
            FT__FREE_ALL(__VA_ARGS__);                                                             \
            memset((s), 0, sizeof *(s));                                                           \
        }                                                                                          \
    } while (0)

/* qsort comparator for doubles, ascending: (x > y) - (x < y) (NaNs compare equal to all). */
int ft__cmp_double(const void *a, const void *b);

/* A malloc'd copy of the NUL-terminated string s (one malloc), or NULL if out of memory. */
char *ft__strdup(const char *s);

/* Seconds on the monotonic clock (CLOCK_MONOTONIC), for timings. */
double ft__now_seconds(void);

#include <stddef.h>
#include <stdio.h>

#include "floqtrack/status.h"

/* One name <-> value table per public enum (values 0 .. n-1, in order), behind the public
 * pair ft_<enum>_name / ft_<enum>_from_name that FT__ENUM_NAMES defines: the name of a value,
 * or NULL outside the enum; the value of a name, FT_OK, or FT_ERR_INVALID (value untouched). */
const char *ft__enum_name(const char *const *names, size_t n, long value);
int ft__enum_index(const char *const *names, size_t n, const char *name);
#define FT__ENUM_NAMES(type, fn, table)                                                            \
    const char *fn##_name(type value)                                                              \
    {                                                                                              \
        return ft__enum_name(table, sizeof table / sizeof table[0], (long)value);                  \
    }                                                                                              \
    ft_status fn##_from_name(const char *name, type *value)                                        \
    {                                                                                              \
        const int i = ft__enum_index(table, sizeof table / sizeof table[0], name);                 \
        if (i < 0 || !value)                                                                       \
            return FT_ERR_INVALID;                                                                 \
        *value = (type)i;                                                                          \
        return FT_OK;                                                                              \
    }

/* Length of the UTF-8 sequence at s (n >= 1 bytes available), or 0 when it is not
 * well-formed: overlong forms, surrogates and code points above U+10FFFF are refused
 * (RFC 3629). */
size_t ft__utf8_length(const unsigned char *s, size_t n);

/* Copy the n bytes of src into dst (cap bytes, always NUL-terminated when cap > 0) so that they
 * are safe to print on a terminal, on one line: newline, tab and carriage return become \n,
 * \t, \r; other control characters (C0, DEL) and bytes that are not UTF-8 become \xHH; the
 * C1 controls U+0080-U+009F (which some terminals obey) become \u00HH. An escape or a
 * character is never cut. Returns the length of the whole escaped text (as snprintf does). */
size_t ft__escape(char *dst, size_t cap, const char *src, size_t n);

/* What a message about a line of a data file may quote of it (issue 10 item 12: the file may be
 * anything, a password file or a key): when the line is text (UTF-8 without control characters
 * but tabs), its first FT__EXCERPT_BYTES bytes (never a cut character) in double quotes, with
 * "..." when the line goes on; otherwise, for a line that is not text, no byte of it but the
 * words "a line that is not text". Returns dst (cap >= 48). */
#define FT__EXCERPT_BYTES 16
const char *ft__excerpt(char *dst, size_t cap, const char *line, size_t n);

/* Data files a study names (measured profiles) are regular files of at most this size:
 * docs/study-format.md. */
#define FT__DATA_MAX_BYTES ((size_t)64 << 20)

/* Open a data file for reading: a regular file of at most max_bytes, under the data root if
 * one is set (ft__data_open). Never blocks (a FIFO is refused, not waited on). On failure
 * returns NULL and writes why into why (whylen bytes), e.g. "not a regular file (a character
 * device)". */
FILE *ft__fopen_data(const char *path, size_t max_bytes, char *why, size_t whylen);

/* The data root (data_root.c; ft_study_set_data_root): set from an absolute path without links
 * (realpath's; NULL: none; -1 if too long), read (NULL: none), and whether the absolute path
 * without links real lies in it (1 without a root). */
int ft__data_root_set(const char *real);
const char *ft__data_root(void);
int ft__data_root_holds(const char *real);
/* open(2) path with flags; with a data root, only if it resolves inside it, opened so that a
 * link put in its way after the check is refused, not followed (the fd is the file that was
 * checked). -1 and why on failure. */
int ft__data_open(const char *path, int flags, char *why, size_t whylen);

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

/* An estimate of what a plan allocates and of its work, computed in floating point from its
 * request before anything is allocated (src/run/estimate.c adds them up per analysis): bytes of
 * memory, work in floating-point operations, nodes the size of its mesh, steps its time steps
 * (time domain). */
typedef struct ft__estimate {
    double bytes;
    double run_bytes; /* of bytes, what each further thread's run holds again (time domain) */
    double work;
    double nodes;
    double steps;
    double run_in_track_steps; /* of steps, those run on a short track (time domain) */
} ft__estimate;

#endif
