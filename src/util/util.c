/* Small helpers shared across the library's stages (src/util/util.h). */
#include "util/util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int ft__cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

char *ft__strdup(const char *s)
{
    const size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static void swap_bytes(unsigned char *a, unsigned char *b, size_t size)
{
    unsigned char t[64];
    while (size > 0) {
        const size_t k = size < sizeof t ? size : sizeof t;
        memcpy(t, a, k);
        memcpy(a, b, k);
        memcpy(b, t, k);
        a += k;
        b += k;
        size -= k;
    }
}

void ft__sort_stable(void *base, size_t n, size_t size,
                     int (*before)(const void *a, const void *b, void *ctx), void *ctx)
{
    unsigned char *p = base;
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && before(p + j * size, p + (j - 1) * size, ctx); j--)
            swap_bytes(p + j * size, p + (j - 1) * size, size);
}

int ft__bisect(int (*side)(void *ctx, double x), void *ctx, double *lo, double *hi,
               double rel_tol, int max_it)
{
    for (int it = 0; it < max_it && *hi - *lo > rel_tol * fabs(*hi); it++) {
        const double mid = 0.5 * (*lo + *hi);
        if (mid <= *lo || mid >= *hi)
            break;
        const int s = side(ctx, mid);
        if (s < 0)
            return s;
        if (s)
            *lo = mid;
        else
            *hi = mid;
    }
    return 0;
}

void *ft__realloc_keep(void *p, size_t bytes, int *bad)
{
    void *q = realloc(p, bytes);
    if (!q) {
        *bad = 1;
        return p;
    }
    return q;
}

void *ft__reserve_one(void *arr, size_t n, size_t *cap, size_t elem, size_t first)
{
    if (n < *cap)
        return arr;
    const size_t nc = *cap ? 2 * *cap : first;
    void *q = realloc(arr, nc * elem);
    if (q)
        *cap = nc;
    return q;
}

double ft__now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
