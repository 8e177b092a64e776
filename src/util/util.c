/* Small helpers shared across the library's stages (src/util/util.h). */
#include "util/util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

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

size_t ft__utf8_length(const unsigned char *s, size_t n)
{
    unsigned char lo = 0x80, hi = 0xBF;
    size_t len;
    if (s[0] < 0x80)
        return 1;
    if (s[0] >= 0xC2 && s[0] <= 0xDF)
        len = 2;
    else if (s[0] >= 0xE0 && s[0] <= 0xEF)
        len = 3;
    else if (s[0] >= 0xF0 && s[0] <= 0xF4)
        len = 4;
    else
        return 0;
    if (s[0] == 0xE0)
        lo = 0xA0; /* overlong */
    else if (s[0] == 0xED)
        hi = 0x9F; /* surrogates */
    else if (s[0] == 0xF0)
        lo = 0x90; /* overlong */
    else if (s[0] == 0xF4)
        hi = 0x8F; /* above U+10FFFF */
    if (n < len || s[1] < lo || s[1] > hi)
        return 0;
    for (size_t k = 2; k < len; k++)
        if (s[k] < 0x80 || s[k] > 0xBF)
            return 0;
    return len;
}

size_t ft__escape(char *dst, size_t cap, const char *src, size_t n)
{
    const unsigned char *s = (const unsigned char *)src;
    size_t used = 0, total = 0;
    int full = cap == 0;
    for (size_t i = 0; i < n;) {
        char esc[8];
        const char *piece = esc;
        size_t len = ft__utf8_length(s + i, n - i), step = len ? len : 1;
        if (s[i] == '\n' || s[i] == '\t' || s[i] == '\r') {
            esc[0] = '\\';
            esc[1] = s[i] == '\n' ? 'n' : s[i] == '\t' ? 't' : 'r';
            len = 2;
        } else if (len == 0 || s[i] < 0x20 || s[i] == 0x7F) {
            snprintf(esc, sizeof esc, "\\x%02x", s[i]);
            len = 4;
        } else if (len == 2 && s[i] == 0xC2 && s[i + 1] < 0xA0) {
            snprintf(esc, sizeof esc, "\\u%04x", s[i + 1]);
            len = 6;
        } else {
            piece = src + i;
        }
        if (!full && used + len < cap) {
            memcpy(dst + used, piece, len);
            used += len;
        } else {
            full = 1;
        }
        total += len;
        i += step;
    }
    if (cap)
        dst[used] = '\0';
    return total;
}

const char *ft__excerpt(char *dst, size_t cap, const char *line, size_t n)
{
    const unsigned char *s = (const unsigned char *)line;
    size_t keep = 0;
    for (size_t i = 0; i < n;) {
        const size_t len = ft__utf8_length(s + i, n - i);
        if (len == 0 || (s[i] < 0x20 && s[i] != '\t') || s[i] == 0x7F ||
            (s[i] == 0xC2 && s[i + 1] < 0xA0)) {
            snprintf(dst, cap, "a line that is not text");
            return dst;
        }
        if (i + len <= FT__EXCERPT_BYTES)
            keep = i + len;
        i += len;
    }
    char text[4 * FT__EXCERPT_BYTES + 1];
    ft__escape(text, sizeof text, line, keep); /* only tabs are left to escape */
    snprintf(dst, cap, "\"%s%s\"", text, keep < n ? "..." : "");
    return dst;
}

FILE *ft__fopen_data(const char *path, size_t max_bytes, char *why, size_t whylen)
{
    struct stat sb;
    const char *kind = NULL;
    FILE *fp;
    /* O_NONBLOCK: opening a FIFO would otherwise wait for a writer. */
    int fd = ft__data_open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY, why, whylen);
    if (fd < 0)
        return NULL;
    if (fstat(fd, &sb) != 0) {
        snprintf(why, whylen, "%s", strerror(errno));
        close(fd);
        return NULL;
    }
    if (!S_ISREG(sb.st_mode)) {
        kind = S_ISDIR(sb.st_mode)    ? "a directory"
               : S_ISCHR(sb.st_mode)  ? "a character device"
               : S_ISBLK(sb.st_mode)  ? "a block device"
               : S_ISFIFO(sb.st_mode) ? "a FIFO"
               : S_ISSOCK(sb.st_mode) ? "a socket"
                                      : "a special file";
        snprintf(why, whylen, "not a regular file (%s)", kind);
        close(fd);
        return NULL;
    }
    if ((unsigned long long)sb.st_size > (unsigned long long)max_bytes) {
        snprintf(why, whylen, "too large (%lld bytes, at most %zu MiB)", (long long)sb.st_size,
                 max_bytes >> 20);
        close(fd);
        return NULL;
    }
    /* A regular file never blocks; reads stay blocking as stdio expects. */
    (void)fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    fp = fdopen(fd, "rb");
    if (!fp) {
        snprintf(why, whylen, "%s", strerror(errno));
        close(fd);
    }
    return fp;
}

const char *ft__enum_name(const char *const *names, size_t n, long value)
{
    return value >= 0 && (size_t)value < n ? names[value] : NULL;
}

int ft__enum_index(const char *const *names, size_t n, const char *name)
{
    for (size_t i = 0; name && i < n; i++)
        if (strcmp(names[i], name) == 0)
            return (int)i;
    return -1;
}
