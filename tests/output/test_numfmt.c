/* tests/output — ft__fmt_double17 must print exactly what snprintf("%.17g") prints, and
 * ft__fmt_long exactly what "%ld" prints. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "output/output.h"
#include "testutil.h"

static uint64_t rng_state = UINT64_C(0x9e3779b97f4a7c15);

static uint64_t rng(void)
{
    /* xorshift64* */
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * UINT64_C(2685821657736338717);
}

static long n_checked = 0;
static int n_reported = 0;

static void check_double(double v)
{
    char want[64], got[FT_FMT_DOUBLE_MAX + 1];
    snprintf(want, sizeof want, "%.17g", v);
    size_t n = ft__fmt_double17(v, got);
    got[n] = '\0';
    n_checked++;
    if (strcmp(want, got) != 0) {
        ftt_count(0);
        if (n_reported++ < 20) {
            uint64_t bits;
            memcpy(&bits, &v, sizeof bits);
            fprintf(stderr, "mismatch for 0x%016llx: printf \"%s\", ft_fmt \"%s\"\n",
                    (unsigned long long)bits, want, got);
        }
    }
}

static void check_both_signs(double v)
{
    check_double(v);
    check_double(-v);
}

static void check_long(long v)
{
    char want[32], got[32];
    snprintf(want, sizeof want, "%ld", v);
    size_t n = ft__fmt_long(v, got);
    got[n] = '\0';
    CHECK_MSG(strcmp(want, got) == 0, want);
}

int main(int argc, char **argv)
{
    long n_random = argc > 1 ? atol(argv[1]) : 1000000;

    /* special values */
    const double specials[] = {0.0,
                               1.0,
                               0.1,
                               0.2,
                               0.3,
                               1.0 / 3.0,
                               2.0 / 3.0,
                               3.141592653589793,
                               2.718281828459045,
                               12.5,
                               1e-5,
                               1e-4,
                               9.9999999999999991e-5,
                               1.0000000000000001e-4,
                               0.0001,
                               0.00011,
                               9.99999999999999e16,
                               1e16,
                               1e17,
                               99999999999999984.0,
                               1e-11,
                               1e-12,
                               9.999999999999999e-12,
                               123456789012345678.0,
                               4503599627370496.0,
                               9007199254740992.0,
                               9007199254740993.0,
                               DBL_MAX,
                               DBL_MIN,
                               DBL_TRUE_MIN,
                               DBL_EPSILON,
                               1e300,
                               1e-300,
                               5e-324,
                               0.5,
                               0.25,
                               100.0,
                               1000000.0,
                               1234.5678,
                               INFINITY,
                               NAN};
    for (size_t i = 0; i < sizeof specials / sizeof specials[0]; ++i)
        check_both_signs(specials[i]);

    /* exact ties (18 significant digits ending in 5): round half to even */
    check_both_signs(ldexp(1.0, -25)); /* 2.98023223876953125e-08 */
    check_both_signs(ldexp(1.0, -26));
    check_both_signs(ldexp(3.0, -27));

    /* powers of two and ten and their neighbours */
    for (int e = -1074; e <= 1023; ++e) {
        double v = ldexp(1.0, e);
        check_both_signs(v);
        check_both_signs(nextafter(v, 0.0));
        check_both_signs(nextafter(v, INFINITY));
    }
    for (int e = -323; e <= 308; ++e) {
        char s[32];
        snprintf(s, sizeof s, "1e%d", e);
        double v = strtod(s, NULL);
        check_both_signs(v);
        check_both_signs(nextafter(v, 0.0));
        check_both_signs(nextafter(v, INFINITY));
    }

    /* short binary fractions m * 2^q: many have short or tie decimal expansions */
    for (int q = -70; q <= 70; ++q)
        for (int m = 1; m <= 3000; ++m)
            check_double(ldexp((double)m, q));

    /* integers and decimal grids as an analysis produces them */
    for (long i = 0; i <= 200000; ++i) {
        check_double((double)i);
        check_double((double)i * 0.1);
        check_double((double)i * 0.25 + 1.0);
        check_double((double)i / 7.0);
    }

    /* random doubles with exponents in and around the fast path */
    for (long i = 0; i < n_random; ++i) {
        uint64_t r = rng();
        uint64_t frac = r & ((UINT64_C(1) << 52) - 1);
        int bexp = 1023 - 70 + (int)((r >> 52) % 141); /* 2^-70 .. 2^70 */
        uint64_t bits = ((uint64_t)bexp << 52) | frac | (r >> 63 << 63);
        double v;
        memcpy(&v, &bits, sizeof v);
        check_double(v);
    }
    /* random bit patterns anywhere (mostly the snprintf fallback) */
    for (long i = 0; i < n_random / 10; ++i) {
        uint64_t bits = rng();
        double v;
        memcpy(&v, &bits, sizeof v);
        check_double(v);
    }
    /* physically typical magnitudes */
    for (long i = 0; i < n_random; ++i) {
        double u = (double)(rng() >> 11) * 0x1p-53;
        double mag = pow(10.0, -9.0 + 14.0 * (double)(rng() >> 11) * 0x1p-53);
        check_both_signs(u * mag);
    }

    const long longs[] = {0, 1, -1, 9, 10, -10, 123456789, LONG_MAX, LONG_MIN, LONG_MIN + 1};
    for (size_t i = 0; i < sizeof longs / sizeof longs[0]; ++i)
        check_long(longs[i]);
    for (int i = 0; i < 100000; ++i)
        check_long((long)rng());

    printf("compared %ld doubles\n", n_checked);
    return ftt_summary("test_numfmt");
}
