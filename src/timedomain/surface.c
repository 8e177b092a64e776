/* Rail surface heights r(x) (positive up) and the measured-profile reader
 * (docs/theory-time-domain.md, "Rail surface").
 *
 * Seed 001 eqs. 1-2, re-derived (the extracted text is garbled): with s = x - start in [0, L],
 *   unimodal  Y_V(s) = (a1/2)(cos(2 pi s / L) - 1): one trough of depth a1 at s = L/2;
 *   bimodal   Y_W(s) = (a1/2)(cos(pi s / l) - 1)                             0 <= s < l
 *                    = ((a2 - a1)/2) cos(2 pi (s - l)/(L - 2 l)) - (a1 + a2)/2    l <= s < L - l
 *                    = -(a1/2)(cos(pi (s - L + l)/l) + 1)                     L - l <= s <= L
 * (l the flank length, the paper's lambda): troughs of depth a1 at s = l and s = L - l, the
 * middle hump rises to -a2 at s = L/2. Both shapes and their slopes are continuous (C1) at every
 * joint and vanish at both ends (checked in tests/timedomain/test_td_surface.c). */
#include "timedomain/td_internal.h"
#include "util/util.h"
#include "util/error.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

static double bimodal(double a1, double a2, double l, double L, double s)
{
    if (s < l)
        return 0.5 * a1 * (cos(M_PI * s / l) - 1.0);
    if (s < L - l)
        return 0.5 * (a2 - a1) * cos(2.0 * M_PI * (s - l) / (L - 2.0 * l)) - 0.5 * (a1 + a2);
    return -0.5 * a1 * (cos(M_PI * (s - L + l) / l) + 1.0);
}

double ft__td_surface_height(const ft_time_domain_surface *s, double x, size_t *hint)
{
    switch (s->kind) {
    case FT_TD_SURFACE_SMOOTH:
        return 0.0;
    case FT_TD_SURFACE_CORRUGATION:
        if (x < s->start || (s->end > s->start && x > s->end))
            return 0.0;
        return s->amplitude * sin(2.0 * M_PI * (x - s->start) / s->wavelength);
    case FT_TD_SURFACE_UNIMODAL: {
        const double u = x - s->start;
        if (u < 0.0 || u > s->wavelength)
            return 0.0;
        return 0.5 * s->amplitude * (cos(2.0 * M_PI * u / s->wavelength) - 1.0);
    }
    case FT_TD_SURFACE_BIMODAL: {
        const double u = x - s->start, L = s->wavelength;
        if (u < 0.0 || u > L)
            return 0.0;
        const double a2 = s->depth2 > 0.0 ? s->depth2 : s->amplitude / 3.0;
        const double l = s->flank > 0.0 ? s->flank : L / 4.0;
        return bimodal(s->amplitude, a2, l, L, u);
    }
    case FT_TD_SURFACE_MEASURED: {
        const double *px = s->profile_x, *pz = s->profile_z;
        const size_t n = s->profile_n;
        const double u = x - s->profile_offset;
        if (u <= px[0])
            return pz[0];
        if (u >= px[n - 1])
            return pz[n - 1];
        size_t k = hint ? *hint : 0;
        if (k + 1 >= n || px[k] > u)
            k = ft__td_bracket(px, n, u);
        while (k + 2 < n && px[k + 1] <= u)
            k++;
        if (hint)
            *hint = k;
        const double t = (u - px[k]) / (px[k + 1] - px[k]);
        return pz[k] + t * (pz[k + 1] - pz[k]);
    }
    }
    return 0.0;
}

double ft_time_domain_surface_height(const ft_time_domain_surface *s, double x)
{
    return ft__td_surface_height(s, x, NULL);
}

double ft__td_surface_shortest_wavelength(const ft_time_domain_surface *s)
{
    switch (s->kind) {
    case FT_TD_SURFACE_CORRUGATION:
        return s->wavelength;
    case FT_TD_SURFACE_UNIMODAL:
        return s->wavelength;
    case FT_TD_SURFACE_BIMODAL: {
        const double L = s->wavelength;
        const double l = s->flank > 0.0 ? s->flank : L / 4.0;
        return fmin(2.0 * l, L - 2.0 * l);
    }
    case FT_TD_SURFACE_MEASURED: {
        /* four samples per wavelength: the shortest wave the samples describe */
        double dmin = INFINITY;
        for (size_t i = 0; i + 1 < s->profile_n; i++)
            dmin = fmin(dmin, s->profile_x[i + 1] - s->profile_x[i]);
        return 4.0 * dmin;
    }
    default:
        return INFINITY;
    }
}

static int fin(double v) { return isfinite(v); }

ft_status ft_time_domain_surface_check(const ft_time_domain_surface *s, char *err, size_t errlen)
{
    if (!s) {
        SET_ERR("rail_surface: missing");
        return FT_ERR_INVALID;
    }
    switch (s->kind) {
    case FT_TD_SURFACE_SMOOTH:
        return FT_OK;
    case FT_TD_SURFACE_CORRUGATION:
        if (!(s->amplitude >= 0.0) || !fin(s->amplitude) || !(s->wavelength > 0.0)
            || !fin(s->wavelength) || !fin(s->start) || !fin(s->end)) {
            SET_ERR("rail_surface corrugation: amplitude must be >= 0 and wavelength > 0 "
                    "(got %g m, %g m)", s->amplitude, s->wavelength);
            return FT_ERR_INVALID;
        }
        return FT_OK;
    case FT_TD_SURFACE_UNIMODAL:
    case FT_TD_SURFACE_BIMODAL:
        if (!(s->amplitude >= 0.0) || !fin(s->amplitude) || !(s->wavelength > 0.0)
            || !fin(s->wavelength) || !fin(s->start)) {
            SET_ERR("rail_surface %s: amplitude (depth a1) must be >= 0 and wavelength "
                    "(length L) > 0 (got %g m, %g m)",
                    ft_td_surface_kind_name(s->kind), s->amplitude, s->wavelength);
            return FT_ERR_INVALID;
        }
        if (s->kind == FT_TD_SURFACE_BIMODAL) {
            const double l = s->flank > 0.0 ? s->flank : s->wavelength / 4.0;
            if (!(s->flank >= 0.0) || !(l < 0.5 * s->wavelength) || !(s->depth2 >= 0.0)
                || !fin(s->depth2)) {
                SET_ERR("rail_surface bimodal: flank must be in (0, L/2) and depth2 >= 0 "
                        "(got flank %g m, L %g m, depth2 %g m)", l, s->wavelength, s->depth2);
                return FT_ERR_INVALID;
            }
        }
        return FT_OK;
    case FT_TD_SURFACE_MEASURED:
        if (!s->profile_x || !s->profile_z || s->profile_n < 2) {
            SET_ERR("rail_surface measured: at least two profile samples are needed");
            return FT_ERR_INVALID;
        }
        for (size_t i = 0; i < s->profile_n; i++) {
            if (!fin(s->profile_x[i]) || !fin(s->profile_z[i])) {
                SET_ERR("rail_surface measured: sample %zu is not finite", i + 1);
                return FT_ERR_INVALID;
            }
            if (i > 0 && !(s->profile_x[i] > s->profile_x[i - 1])) {
                SET_ERR("rail_surface measured: x must increase strictly (sample %zu: %g m "
                        "after %g m)", i + 1, s->profile_x[i], s->profile_x[i - 1]);
                return FT_ERR_INVALID;
            }
        }
        if (!fin(s->profile_offset)) {
            SET_ERR("rail_surface measured: profile_offset is not finite");
            return FT_ERR_INVALID;
        }
        return FT_OK;
    }
    SET_ERR("rail_surface: unknown kind %d", (int)s->kind);
    return FT_ERR_INVALID;
}

/* ---- CSV ------------------------------------------------------------------------------------ */

void ft_time_domain_profile_free(ft_time_domain_profile *p)
{
    if (!p)
        return;
    free(p->x);
    free(p->z);
    memset(p, 0, sizeof *p);
}

/* Parse "x,z" with optional blanks; 0 on success, else the 1-based column in line of the
 * first character that does not fit (for the message's FILE:LINE:COL). */
static size_t parse_row(char *line, double *x, double *z)
{
    char *end;
    errno = 0;
    *x = strtod(line, &end);
    if (end == line || errno || !isfinite(*x))
        return 1;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != ',')
        return (size_t)(end - line) + 1;
    char *p = end + 1;
    while (*p == ' ' || *p == '\t')
        p++;
    *z = strtod(p, &end);
    if (end == p || errno || !isfinite(*z))
        return (size_t)(p - line) + 1;
    while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n')
        end++;
    if (*end != '\0')
        return (size_t)(end - line) + 1;
    return 0;
}

ft_status ft_time_domain_profile_read_csv(const char *path, ft_time_domain_profile *p, char *err,
                                          size_t errlen)
{
    memset(p, 0, sizeof *p);
    char why[128], excerpt[64];
    /* A regular file of bounded size, read with that bound: a device or a FIFO would never
     * end or never start. */
    FILE *fp = ft__fopen_data(path, FT__DATA_MAX_BYTES, why, sizeof why);
    if (!fp) {
        SET_ERR("cannot open profile '%s': %s", path, why);
        return FT_ERR_IO;
    }
    size_t cap = 0, lineno = 0, bytes = 0;
    char buf[512];
    int seen_data = 0, seen_any = 0;
    ft_status st = FT_OK;
    while (fgets(buf, sizeof buf, fp)) {
        lineno++;
        const size_t len = strlen(buf);
        if ((bytes += len) > FT__DATA_MAX_BYTES) {
            SET_ERR("%s: larger than %zu MiB", path, FT__DATA_MAX_BYTES >> 20);
            st = FT_ERR_INVALID;
            break;
        }
        if (len == sizeof buf - 1 && buf[len - 1] != '\n' && !feof(fp)) {
            SET_ERR("%s:%zu:%zu: line too long", path, lineno, sizeof buf - 1);
            st = FT_ERR_INVALID;
            break;
        }
        char *s = buf;
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == '#' || *s == '\n' || *s == '\r' || *s == '\0')
            continue;
        double x = 0.0, z = 0.0;
        const size_t col = parse_row(s, &x, &z);
        if (col != 0) {
            if (!seen_any) { /* a header line */
                seen_any = 1;
                continue;
            }
            /* a short excerpt at most: the file may be anything (not ours to print) */
            SET_ERR("%s:%zu:%zu: expected two numbers 'x_m,z_m' (got %s)", path, lineno,
                    (size_t)(s - buf) + col,
                    ft__excerpt(excerpt, sizeof excerpt, s, strcspn(s, "\r\n")));
            st = FT_ERR_INVALID;
            break;
        }
        seen_any = 1;
        if (seen_data && !(x > p->x[p->n - 1])) {
            SET_ERR("%s:%zu:%zu: x_m = %g is not greater than the previous %g", path, lineno,
                    (size_t)(s - buf) + 1, x, p->x[p->n - 1]);
            st = FT_ERR_INVALID;
            break;
        }
        if (p->n == cap) {
            cap = cap ? 2 * cap : 256;
            double *nx = realloc(p->x, cap * sizeof *nx);
            if (!nx) {
                st = FT_ERR_NOMEM;
                break;
            }
            p->x = nx;
            double *nz = realloc(p->z, cap * sizeof *nz);
            if (!nz) {
                st = FT_ERR_NOMEM;
                break;
            }
            p->z = nz;
        }
        p->x[p->n] = x;
        p->z[p->n] = z;
        p->n++;
        seen_data = 1;
    }
    if (st == FT_OK && ferror(fp)) {
        SET_ERR("%s: read error", path);
        st = FT_ERR_IO;
    }
    fclose(fp);
    if (st == FT_OK && p->n < 2) {
        SET_ERR("%s: at least two rows 'x_m,z_m' are needed (found %zu)", path, p->n);
        st = FT_ERR_INVALID;
    }
    if (st != FT_OK)
        ft_time_domain_profile_free(p);
    return st;
}
