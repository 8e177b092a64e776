/* Small dense linear algebra (src/util/linalg.h). */
#include "util/linalg.h"

#include <math.h>

int ft__zlu_factor(double complex *A, size_t n, size_t rs, size_t cs, size_t *piv)
{
    for (size_t k = 0; k < n; k++) {
        double complex *rk = A + k * rs;
        size_t p = k;
        double best = ft__mag1(rk[k * cs]);
        for (size_t i = k + 1; i < n; i++) {
            const double v = ft__mag1(A[i * rs + k * cs]);
            if (v > best) {
                best = v;
                p = i;
            }
        }
        if (!(best > 0.0) || !isfinite(best))
            return -1;
        piv[k] = p;
        if (p != k) {
            double complex *rp = A + p * rs;
            for (size_t j = 0; j < n; j++) {
                const double complex t = rk[j * cs];
                rk[j * cs] = rp[j * cs];
                rp[j * cs] = t;
            }
        }
        const double complex inv = 1.0 / rk[k * cs];
        for (size_t i = k + 1; i < n; i++) {
            double complex *ri = A + i * rs;
            const double complex l = ri[k * cs] * inv;
            ri[k * cs] = l;
            if (l == 0.0)
                continue;
            for (size_t j = k + 1; j < n; j++)
                ri[j * cs] -= l * rk[j * cs];
        }
    }
    return 0;
}

void ft__zlu_solve(const double complex *A, size_t n, size_t rs, size_t cs, const size_t *piv,
                   double complex *B, size_t nrhs, size_t brs, size_t bcs)
{
    for (size_t k = 0; k < n; k++)
        if (piv[k] != k) {
            double complex *bk = B + k * brs, *bp = B + piv[k] * brs;
            for (size_t j = 0; j < nrhs; j++) {
                const double complex t = bk[j * bcs];
                bk[j * bcs] = bp[j * bcs];
                bp[j * bcs] = t;
            }
        }
    for (size_t k = 0; k < n; k++) {
        const double complex *bk = B + k * brs;
        for (size_t i = k + 1; i < n; i++) {
            const double complex l = A[i * rs + k * cs];
            if (l == 0.0)
                continue;
            double complex *bi = B + i * brs;
            for (size_t j = 0; j < nrhs; j++)
                bi[j * bcs] -= l * bk[j * bcs];
        }
    }
    for (size_t i = n; i-- > 0;) {
        const double complex *ri = A + i * rs;
        double complex *bi = B + i * brs;
        for (size_t j = 0; j < nrhs; j++) {
            double complex s = bi[j * bcs];
            for (size_t c = i + 1; c < n; c++)
                s -= ri[c * cs] * B[c * brs + j * bcs];
            bi[j * bcs] = s / ri[i * cs];
        }
    }
}

int ft__chol_factor(double *A, size_t n)
{
    for (size_t j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (size_t k = 0; k < j; k++)
            d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0.0))
            return -1;
        d = sqrt(d);
        A[j * n + j] = d;
        for (size_t i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (size_t k = 0; k < j; k++)
                s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / d;
        }
    }
    return 0;
}

void ft__chol_solve(const double *L, size_t n, double *b)
{
    for (size_t i = 0; i < n; i++) {
        double s = b[i];
        for (size_t k = 0; k < i; k++)
            s -= L[i * n + k] * b[k];
        b[i] = s / L[i * n + i];
    }
    for (size_t i = n; i-- > 0;) {
        double s = b[i];
        for (size_t k = i + 1; k < n; k++)
            s -= L[k * n + i] * b[k];
        b[i] = s / L[i * n + i];
    }
}

size_t ft__sym_band_negcount(double *W, size_t n, size_t kl, const double *scale)
{
    const size_t ld = kl + 1;
    size_t neg = 0;
    for (size_t j = 0; j < n; j++) {
        double *cj = W + j * ld; /* cj[i - j]: element (i, j) */
        double d = cj[0];
        if (d == 0.0)
            d = cj[0] = 2.2e-16 * (scale && scale[j] > 0.0 ? scale[j] : 1.0);
        if (d < 0.0)
            neg++;
        const size_t m = n - 1 - j < kl ? n - 1 - j : kl;
        /* the trailing block minus l l^T d, l = column j / d (lower triangle only) */
        for (size_t k = 1; k <= m; k++) {
            const double lk = cj[k] / d;
            if (lk == 0.0)
                continue;
            double *ck = W + (j + k) * ld; /* column j + k */
            for (size_t i = k; i <= m; i++)
                ck[i - k] -= lk * cj[i];
        }
    }
    return neg;
}
