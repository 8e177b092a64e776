/* floqtrack — fast, exact "%.17g" and "%ld" formatting for the CSV writer.
 *
 * Why: glibc's printf("%.17g") costs ~170 ns per number, which alone makes a 20,000 x 5 table
 * take ~18 ms. This formatter produces the same bytes at a fraction of the cost.
 *
 * Why it is exact. A finite non-zero double is v = m * 2^q with an integer m < 2^53. Its
 * 17-significant-digit decimal form is N * 10^-k where N is v * 10^k rounded to the nearest
 * integer (ties to even, like glibc in the default rounding mode) and k is chosen so that
 * 10^16 <= N < 10^17. We write
 *
 *     v * 10^k = (m * 5^k) * 2^(q + k)
 *
 * and, for 0 <= k <= 27 (so that 5^k < 2^64), compute P = m * 5^k exactly as a 128-bit integer
 * (two 64-bit halves). With t = -(q + k), floor(v * 10^k) is P shifted right by t bits (or left
 * by -t) and the discarded bits give the exact remainder, hence exact round-to-nearest-even.
 * No floating-point arithmetic is involved, so the digits are the correctly rounded ones, i.e.
 * exactly those printed by glibc (whose printf is exact too). Values outside that window
 * (|v| < ~1e-11 or |v| >= ~1e17, subnormals, inf, nan) fall back to snprintf. The layout (fixed
 * or exponent form, trailing-zero removal) follows the C standard's %g rules. The unit test
 * tests/output/test_numfmt.c compares the two byte for byte over millions of values.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "output/output.h"

typedef struct u128 {
    uint64_t hi, lo;
} u128;

static u128 mul_64x64(uint64_t a, uint64_t b)
{
    u128 r;
#if defined(__SIZEOF_INT128__)
    /* one multiplication instruction where the compiler has 128-bit integers (__extension__:
     * not ISO C, hence the marker for -Wpedantic) */
    __extension__ typedef unsigned __int128 wide;
    const wide p = (wide)a * b;
    r.lo = (uint64_t)p;
    r.hi = (uint64_t)(p >> 64);
#else
    uint64_t a_lo = a & 0xffffffffu, a_hi = a >> 32;
    uint64_t b_lo = b & 0xffffffffu, b_hi = b >> 32;
    uint64_t p0 = a_lo * b_lo;
    uint64_t p1 = a_lo * b_hi;
    uint64_t p2 = a_hi * b_lo;
    uint64_t p3 = a_hi * b_hi;
    uint64_t mid = (p0 >> 32) + (p1 & 0xffffffffu) + (p2 & 0xffffffffu);
    r.lo = (mid << 32) | (p0 & 0xffffffffu);
    r.hi = p3 + (p1 >> 32) + (p2 >> 32) + (mid >> 32);
#endif
    return r;
}

/* Bit i (0..127) of x. */
static unsigned bit_at(u128 x, unsigned i)
{
    return (unsigned)((i < 64 ? x.lo >> i : x.hi >> (i - 64)) & 1u);
}

/* Whether any of the bits 0..n-1 (n <= 128) of x is set. */
static int low_bits_nonzero(u128 x, unsigned n)
{
    if (n == 0)
        return 0;
    if (n < 64)
        return (x.lo & ((UINT64_C(1) << n) - 1)) != 0;
    if (x.lo != 0)
        return 1;
    if (n == 64)
        return 0;
    if (n < 128)
        return (x.hi & ((UINT64_C(1) << (n - 64)) - 1)) != 0;
    return x.hi != 0;
}

static const uint64_t pow5[28] = {
    UINT64_C(1),
    UINT64_C(5),
    UINT64_C(25),
    UINT64_C(125),
    UINT64_C(625),
    UINT64_C(3125),
    UINT64_C(15625),
    UINT64_C(78125),
    UINT64_C(390625),
    UINT64_C(1953125),
    UINT64_C(9765625),
    UINT64_C(48828125),
    UINT64_C(244140625),
    UINT64_C(1220703125),
    UINT64_C(6103515625),
    UINT64_C(30517578125),
    UINT64_C(152587890625),
    UINT64_C(762939453125),
    UINT64_C(3814697265625),
    UINT64_C(19073486328125),
    UINT64_C(95367431640625),
    UINT64_C(476837158203125),
    UINT64_C(2384185791015625),
    UINT64_C(11920928955078125),
    UINT64_C(59604644775390625),
    UINT64_C(298023223876953125),
    UINT64_C(1490116119384765625),
    UINT64_C(7450580596923828125),
};

#define TEN16 UINT64_C(10000000000000000)
#define TEN17 UINT64_C(100000000000000000)

/* floor(m * 2^q * 10^k) into *n and the rounding information; 0 if it does not fit 64 bits. */
static int scaled_floor(uint64_t m, int q, int k, uint64_t *n, unsigned *round_bit, int *sticky)
{
    u128 p = mul_64x64(m, pow5[k]);
    int t = -(q + k);
    if (t <= 0) {
        /* v * 10^k is an integer: P << -t. It must stay below 2^64. */
        unsigned s = (unsigned)(-t);
        if (p.hi != 0 || s >= 64 || (s > 0 && (p.lo >> (64 - s)) != 0))
            return 0;
        *n = p.lo << s;
        *round_bit = 0;
        *sticky = 0;
        return 1;
    }
    if (t >= 128) {
        *n = 0;
        *round_bit = 0;
        *sticky = 1;
        return 1;
    }
    unsigned ut = (unsigned)t;
    if (ut < 64) {
        if ((p.hi >> ut) != 0)
            return 0;
        *n = (p.lo >> ut) | (p.hi << (64 - ut));
    } else {
        *n = ut == 64 ? p.hi : p.hi >> (ut - 64);
    }
    *round_bit = bit_at(p, ut - 1);
    *sticky = low_bits_nonzero(p, ut - 1);
    return 1;
}

/* "00" "01" ... "99": two digits a lookup */
static const char two_digits[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/* The 8 decimal digits of v < 10^8 (leading zeros kept) into out[0..8): 32-bit divisions,
 * two digits at a time. */
static void put_digits8(uint32_t v, char *out)
{
    const uint32_t hi = v / 10000, lo = v % 10000;
    memcpy(out, two_digits + 2 * (hi / 100), 2);
    memcpy(out + 2, two_digits + 2 * (hi % 100), 2);
    memcpy(out + 4, two_digits + 2 * (lo / 100), 2);
    memcpy(out + 6, two_digits + 2 * (lo % 100), 2);
}

/* The 17 decimal digits of n < 10^17 (leading zeros kept) into out[0..17). */
static void put_digits17(uint64_t n, char *out)
{
    const uint64_t head = n / 100000000u; /* < 10^9 */
    const uint32_t tail = (uint32_t)(n % 100000000u);
    out[0] = (char)('0' + (int)(head / 100000000u));
    put_digits8((uint32_t)(head % 100000000u), out + 1);
    put_digits8(tail, out + 9);
}

static size_t fallback(double v, char *buf)
{
    char tmp[FT_FMT_DOUBLE_MAX + 8];
    int len = snprintf(tmp, sizeof tmp, "%.17g", v);
    if (len < 0)
        len = 0;
    if ((size_t)len >= FT_FMT_DOUBLE_MAX)
        len = FT_FMT_DOUBLE_MAX - 1; /* cannot happen: "%.17g" is at most 24 bytes */
    memcpy(buf, tmp, (size_t)len);
    return (size_t)len;
}

size_t ft__fmt_double17(double v, char *buf)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int negative = (int)(bits >> 63);
    int bexp = (int)((bits >> 52) & 0x7ff);
    uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);

    if (bexp == 0 && frac == 0) {
        size_t len = 0;
        if (negative)
            buf[len++] = '-';
        buf[len++] = '0';
        return len;
    }
    if (bexp == 0 || bexp == 0x7ff)
        return fallback(v, buf); /* subnormal, inf, nan */

    uint64_t m = frac | (UINT64_C(1) << 52);
    int q = bexp - 1075;

    /* Decimal exponent estimate: |v| is in [2^(q+52), 2^(q+53)), so floor(log10|v|) is
     * floor((q+52) log10 2) or one more. 78913 / 2^18 approximates log10 2 well enough for the
     * small exponents that reach the fast path; the loop below corrects any miss exactly. */
    int x = q + 52;
    if (x < -60 || x > 60)
        return fallback(v, buf);
    int prod = x * 78913;
    int e = prod >= 0 ? prod / 262144 : -((-prod + 262143) / 262144);
    int k = 16 - e;

    uint64_t n = 0;
    unsigned round_bit = 0;
    int sticky = 0;
    for (int iter = 0;; ++iter) {
        if (k < 0 || k > 27 || iter > 3)
            return fallback(v, buf);
        if (!scaled_floor(m, q, k, &n, &round_bit, &sticky)) {
            --k; /* far too large: use fewer digits */
            continue;
        }
        if (n >= TEN17) {
            --k;
            continue;
        }
        if (n < TEN16) {
            ++k;
            continue;
        }
        break;
    }
    if (round_bit && (sticky || (n & 1u)))
        ++n;
    if (n == TEN17) {
        n = TEN16;
        --k;
    }
    int dexp = 16 - k; /* decimal exponent of the rounded value, as %e would print it */

    char digits[17];
    put_digits17(n, digits);
    int ndig = 17;
    while (ndig > 1 && digits[ndig - 1] == '0')
        --ndig;

    size_t len = 0;
    if (negative)
        buf[len++] = '-';
    if (dexp >= -4 && dexp < 17) {
        if (dexp >= 0) {
            const int int_digits = dexp + 1;
            memcpy(buf + len, digits, (size_t)int_digits);
            len += (size_t)int_digits;
            if (ndig > int_digits) {
                buf[len++] = '.';
                memcpy(buf + len, digits + int_digits, (size_t)(ndig - int_digits));
                len += (size_t)(ndig - int_digits);
            }
        } else {
            buf[len++] = '0';
            buf[len++] = '.';
            for (int i = 0; i < -dexp - 1; ++i)
                buf[len++] = '0';
            memcpy(buf + len, digits, (size_t)ndig);
            len += (size_t)ndig;
        }
    } else {
        buf[len++] = digits[0];
        if (ndig > 1) {
            buf[len++] = '.';
            memcpy(buf + len, digits + 1, (size_t)(ndig - 1));
            len += (size_t)(ndig - 1);
        }
        buf[len++] = 'e';
        buf[len++] = dexp < 0 ? '-' : '+';
        int ax = dexp < 0 ? -dexp : dexp;
        if (ax >= 100)
            buf[len++] = (char)('0' + ax / 100);
        buf[len++] = (char)('0' + (ax / 10) % 10);
        buf[len++] = (char)('0' + ax % 10);
    }
    return len;
}

size_t ft__fmt_long(long v, char *buf)
{
    char tmp[24];
    size_t n = 0;
    unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
    do {
        tmp[n++] = (char)('0' + (int)(u % 10u));
        u /= 10u;
    } while (u != 0);
    size_t len = 0;
    if (v < 0)
        buf[len++] = '-';
    while (n > 0)
        buf[len++] = tmp[--n];
    return len;
}
