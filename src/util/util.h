/* Small helpers shared across the library's stages (not installed). */
#ifndef FT_UTIL_UTIL_H
#define FT_UTIL_UTIL_H

/* qsort comparator for doubles, ascending: (x > y) - (x < y) (NaNs compare equal to all). */
int ft__cmp_double(const void *a, const void *b);

/* A malloc'd copy of the NUL-terminated string s (one malloc), or NULL if out of memory. */
char *ft__strdup(const char *s);

/* Seconds on the monotonic clock (CLOCK_MONOTONIC), for timings. */
double ft__now_seconds(void);

#endif
