/* Small dense linear algebra (src/util/linalg.h). */
#include "util/linalg.h"

#include <math.h>
#include <stdint.h>

/* The pivot of a column among its rows k .. im (row i at c[i * rs]): the first of the
 * largest |re| + |im|; SIZE_MAX if that is zero or not finite. */
static inline size_t pivot_of(const double complex *c, size_t rs, size_t k, size_t im)
{
    size_t p = k;
    double best = ft__mag1(c[k * rs]);
    for (size_t i = k + 1; i <= im; i++) {
        const double v = ft__mag1(c[i * rs]);
        if (v > best) {
            best = v;
            p = i;
        }
    }
    return best > 0.0 && isfinite(best) ? p : SIZE_MAX;
}

int ft__zlu_factor(double complex *A, size_t n, size_t rs, size_t cs, size_t *piv)
{
    for (size_t k = 0; k < n; k++) {
        double complex *rk = A + k * rs;
        const size_t p = pivot_of(A + k * cs, rs, k, n - 1);
        if (p == SIZE_MAX)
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

/* Why the left-out operations change nothing (ft__zlu_factor_band, linalg.h): an entry that
 * starts as +0 and is only ever decreased by products with an exact zero factor stays +0, and
 * x - (+-0) = x for any x that is not -0; no entry of the active matrix or of the right-hand
 * sides is -0 (they start as sums of +0 and finite values, and a difference a - b is -0 only
 * if a is). Row i of the active matrix at step k is non-zero in columns k .. prof[i] at most,
 * and only the rows k .. k + kl below the diagonal of column k can be non-zero there (a row
 * below k + kl has not been swapped or eliminated yet), as in LAPACK's zgbtrf. The later
 * interchanges, applied over the whole width as in ft__zlu_factor, move a multiplier of
 * column j further down, to a row prof[n + j] at most. */
int ft__zlu_factor_band(double complex *A, size_t n, size_t kl, size_t *piv, size_t *prof)
{
    if (n > FT__ZLU_BAND_MAX)
        return -1;

    size_t *last = prof, *lend = prof + n;
    for (size_t i = 0; i < n; i++)
        last[i] = i + kl < n ? i + kl : n - 1;
    for (size_t k = 0; k < n; k++) {
        double complex *ak = A + k * n; /* column k */
        const size_t im = k + kl < n ? k + kl : n - 1;
        const size_t p = pivot_of(ak, 1, k, im);
        if (p == SIZE_MAX)
            return -1;
        piv[k] = p;
        lend[k] = im;
        if (p != k) {
            const size_t jm = last[p] > last[k] ? last[p] : last[k];
            for (size_t j = 0; j <= jm; j++) {
                const double complex t = A[k + j * n];
                A[k + j * n] = A[p + j * n];
                A[p + j * n] = t;
            }
            const size_t t = last[k];
            last[k] = last[p];
            last[p] = t;
            for (size_t j = 0; j < k; j++)
                if (lend[j] >= k && lend[j] < p)
                    lend[j] = p;
        }
        const double complex inv = 1.0 / ak[k];
        const size_t jm = last[k];
        size_t rows[FT__ZLU_BAND_MAX], nr = 0; /* the rows of non-zero multipliers */
        for (size_t i = k + 1; i <= im; i++) {
            ak[i] *= inv;
            if (ak[i] != 0.0) {
                rows[nr++] = i;
                if (last[i] < jm)
                    last[i] = jm;
            }
        }
        /* each entry takes one update a_ij -= l_ik u_kj per step: by columns, as by rows */
        for (size_t j = k + 1; nr && j <= jm; j++) {
            double complex *aj = A + j * n;
            const double complex u = aj[k];
            for (size_t r = 0; r < nr; r++)
                aj[rows[r]] -= ak[rows[r]] * u;
        }
    }
    return 0;
}

/* Up to four columns b[0 .. m) of the solve, their updates interleaved (independent chains
 * of operations; each entry's own sequence is that of ft__zlu_solve). A column's rows above
 * its first non-zero one stay zero through the forward substitution. Inlined with m = 4, the
 * common count, the column loops unroll. */
static inline void solve_block(const double complex *A, size_t n, const size_t *last,
                               const size_t *lend, double complex *const *b, size_t m)
{
    size_t first[4], k0 = n;
    for (size_t j = 0; j < m; j++) {
        first[j] = 0;
        while (first[j] < n && b[j][first[j]] == 0.0)
            first[j]++;
        if (first[j] < k0)
            k0 = first[j];
    }
    for (size_t k = k0; k + 1 < n; k++) {
        const double complex *ak = A + k * n;
        for (size_t i = k + 1; i <= lend[k]; i++) {
            const double complex l = ak[i];
            if (l == 0.0)
                continue;
            for (size_t j = 0; j < m; j++)
                if (first[j] <= k)
                    b[j][i] -= l * b[j][k];
        }
    }
    for (size_t i = n; i-- > 0;) {
        double complex s[4];
        for (size_t j = 0; j < m; j++)
            s[j] = b[j][i];
        for (size_t c = i + 1; c <= last[i]; c++) {
            const double complex u = A[i + c * n];
            for (size_t j = 0; j < m; j++)
                s[j] -= u * b[j][c];
        }
        const double complex d = A[i + i * n];
        for (size_t j = 0; j < m; j++)
            b[j][i] = s[j] / d;
    }
}

void ft__zlu_solve_band(const double complex *A, size_t n, const size_t *piv, const size_t *prof,
                        double complex *B, size_t nrhs)
{
    const size_t *last = prof, *lend = prof + n;
    for (size_t k = 0; k < n; k++)
        if (piv[k] != k)
            for (size_t j = 0; j < nrhs; j++) {
                double complex *b = B + j * n;
                const double complex t = b[k];
                b[k] = b[piv[k]];
                b[piv[k]] = t;
            }
    for (size_t j0 = 0; j0 < nrhs; j0 += 4) {
        double complex *b[4] = {NULL, NULL, NULL, NULL};
        const size_t m = nrhs - j0 < 4 ? nrhs - j0 : 4;
        for (size_t j = 0; j < m; j++)
            b[j] = B + (j0 + j) * n;
        if (m == 4)
            solve_block(A, n, last, lend, b, 4);
        else
            solve_block(A, n, last, lend, b, m);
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
