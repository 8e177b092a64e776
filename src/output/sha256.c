/* floqtrack — SHA-256 (FIPS 180-4, section 6.2), for the checksums of the files a run writes
 * (run.json). Written from the standard; checked against its test vectors and sha256sum
 * (tests/output/test_sha256.c, run with the SHA extensions and, FT_SHA256_PORTABLE=1, without). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <cpuid.h>
#include <immintrin.h>
#define FT_SHA_NI 1
#endif

#include "output/output.h"

/* The first 32 bits of the fractional parts of the cube roots of the first 64 primes (4.2.2). */
static const uint32_t K[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
    0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
    0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
    0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
    0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
    0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
    0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
    0xc67178f2};

static uint32_t rotr(uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

/* One 64-byte block into the hash state h (6.2.2). */
static void block_portable(uint32_t h[8], const unsigned char *p)
{
    uint32_t w[64];
    for (int t = 0; t < 16; t++)
        w[t] = (uint32_t)p[4 * t] << 24 | (uint32_t)p[4 * t + 1] << 16 |
               (uint32_t)p[4 * t + 2] << 8 | (uint32_t)p[4 * t + 3];
    for (int t = 16; t < 64; t++) {
        const uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
        const uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
        w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
    for (int t = 0; t < 64; t++) {
        const uint32_t t1 = k + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) +
                            K[t] + w[t];
        const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
        k = g;
        g = f;
        f = e;
        e = d + t1;
        d = c;
        c = b;
        b = a;
        a = t1 + t2;
    }
    h[0] += a;
    h[1] += b;
    h[2] += c;
    h[3] += d;
    h[4] += e;
    h[5] += f;
    h[6] += g;
    h[7] += k;
}

static void blocks_portable(uint32_t h[8], const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        block_portable(h, p + 64 * i);
}

#ifdef FT_SHA_NI
/* The same compression with the x86 SHA extensions (Intel SDM vol. 2, SHA256RNDS2, SHA256MSG1,
 * SHA256MSG2): why: the portable rounds hash ~200 MB/s, which made the checksums of run.json
 * the largest single cost of a 10,000-frequency bands run (1.6 MB of CSV); these do ~1.5 GB/s.
 * SHA256RNDS2 works on the state as the pairs ABEF and CDGH (A, C in the top lane), does two
 * rounds with the two message-plus-constant words in the low lanes of its third operand;
 * SHA256MSG1/MSG2 give W[t] of 6.2.2 step 1 for four t at a time:
 * MSG1(W[t-16..], W[t-12..]) adds sigma0(W[t-15]), the add of the words t-7 (an alignr of the
 * two previous groups), MSG2 adds sigma1(W[t-2]) in sequence. */
__attribute__((target("sha,sse4.1,ssse3"))) static void blocks_ni(uint32_t h[8],
                                                                const unsigned char *p, size_t n)
{
    const __m128i bswap = _mm_set_epi64x(0x0c0d0e0f08090a0bLL, 0x0405060700010203LL);
    __m128i t = _mm_loadu_si128((const __m128i *)(const void *)&h[0]);      /* D C B A */
    __m128i cdgh = _mm_loadu_si128((const __m128i *)(const void *)&h[4]);   /* H G F E */
    t = _mm_shuffle_epi32(t, 0xB1);                                          /* C D A B */
    cdgh = _mm_shuffle_epi32(cdgh, 0x1B);                                    /* E F G H */
    __m128i abef = _mm_alignr_epi8(t, cdgh, 8);                              /* A B E F */
    cdgh = _mm_blend_epi16(cdgh, t, 0xF0);                                   /* C D G H */
    for (size_t b = 0; b < n; b++, p += 64) {
        const __m128i abef0 = abef, cdgh0 = cdgh;
        __m128i m[4];
        for (int g = 0; g < 16; g++) {
            if (g < 4)
                m[g] = _mm_shuffle_epi8(
                    _mm_loadu_si128((const __m128i *)(const void *)(p + 16 * g)), bswap);
            else
                m[g & 3] = _mm_sha256msg2_epu32(
                    _mm_add_epi32(_mm_sha256msg1_epu32(m[g & 3], m[(g + 1) & 3]),
                                  _mm_alignr_epi8(m[(g + 3) & 3], m[(g + 2) & 3], 4)),
                    m[(g + 3) & 3]);
            __m128i wk =
                _mm_add_epi32(m[g & 3], _mm_loadu_si128((const __m128i *)(const void *)&K[4 * g]));
            cdgh = _mm_sha256rnds2_epu32(cdgh, abef, wk);
            wk = _mm_shuffle_epi32(wk, 0x0E);
            abef = _mm_sha256rnds2_epu32(abef, cdgh, wk);
        }
        abef = _mm_add_epi32(abef, abef0);
        cdgh = _mm_add_epi32(cdgh, cdgh0);
    }
    t = _mm_shuffle_epi32(abef, 0x1B);                                       /* F E B A */
    cdgh = _mm_shuffle_epi32(cdgh, 0xB1);                                    /* D C H G */
    abef = _mm_blend_epi16(t, cdgh, 0xF0);                                   /* D C B A */
    cdgh = _mm_alignr_epi8(cdgh, t, 8);                                      /* H G F E */
    _mm_storeu_si128((__m128i *)(void *)&h[0], abef);
    _mm_storeu_si128((__m128i *)(void *)&h[4], cdgh);
}

static int have_sha_ni(void)
{
    unsigned a, b, c, d;
    if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & bit_SSE4_1) || !(c & bit_SSSE3))
        return 0;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d))
        return 0;
    return (b & bit_SHA) != 0;
}
#endif

/* n blocks: with the SHA extensions where the processor has them (FT_SHA256_PORTABLE=1 in the
 * environment forces the portable rounds, for the tests that compare the two). */
static void blocks(uint32_t h[8], const unsigned char *p, size_t n)
{
#ifdef FT_SHA_NI
    static int ni = -1; /* a benign race: every thread computes the same value */
    if (ni < 0) {
        const char *e = getenv("FT_SHA256_PORTABLE");
        ni = (e && e[0] == '1') ? 0 : have_sha_ni();
    }
    if (ni) {
        blocks_ni(h, p, n);
        return;
    }
#endif
    blocks_portable(h, p, n);
}

void ft__sha256_init(ft_sha256 *s)
{
    /* the first 32 bits of the fractional parts of the square roots of the first 8 primes */
    static const uint32_t h0[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                   0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    memcpy(s->h, h0, sizeof h0);
    s->len = 0;
    s->n = 0;
}

void ft__sha256_update(ft_sha256 *s, const void *data, size_t len)
{
    const unsigned char *p = data;
    s->len += len;
    if (s->n == 0 && len >= 64) { /* whole blocks straight from the caller's buffer */
        blocks(s->h, p, len / 64);
        p += len / 64 * 64;
        len %= 64;
    }
    while (len > 0) {
        size_t take = 64 - s->n < len ? 64 - s->n : len;
        memcpy(s->buf + s->n, p, take);
        s->n += take;
        p += take;
        len -= take;
        if (s->n == 64) {
            blocks(s->h, s->buf, 1);
            s->n = 0;
        }
    }
}

void ft__sha256_hex(ft_sha256 *s, char out[65])
{
    /* padding (5.1.1): a 1 bit, zeros, the message length in bits as 64 bits big-endian */
    const uint64_t bits = s->len * 8u;
    unsigned char pad[72] = {0x80};
    const size_t n_pad = (s->n < 56 ? 56 - s->n : 120 - s->n);
    for (int i = 0; i < 8; i++)
        pad[n_pad + (size_t)i] = (unsigned char)(bits >> (56 - 8 * i));
    ft__sha256_update(s, pad, n_pad + 8);
    for (int i = 0; i < 8; i++)
        snprintf(out + 8 * i, 9, "%08x", (unsigned)s->h[i]);
}

int ft__sha256_file(int dirfd, const char *path, char out[65], uint64_t *size)
{
    const int fd = openat(dirfd, path, O_RDONLY | O_NOFOLLOW);
    if (fd < 0)
        return -1;
    ft_sha256 s;
    ft__sha256_init(&s);
    unsigned char buf[65536];
    for (;;) {
        const ssize_t r = read(fd, buf, sizeof buf);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            close(fd);
            return -1;
        }
        if (r == 0)
            break;
        ft__sha256_update(&s, buf, (size_t)r);
    }
    close(fd);
    if (size)
        *size = s.len;
    ft__sha256_hex(&s, out);
    return 0;
}
