/* Small dense complex LU for the two-rail solvers (the interiors of classic cells, sleepers,
 * 8 x 8 closures): the factorisation of LAPACK's zgetrf (unit lower L below the diagonal, U on
 * and above it, the row interchanges in piv, 1-based) without its call overhead, which
 * dominates for systems of a few unknowns. */
#include <math.h>
#include <string.h>

#include "track/track_internal.h"

int ft__tr_lu(double complex *A, size_t n, size_t lda, lapack_int *piv)
{
    for (size_t k = 0; k < n; k++) {
        double complex *col = A + k * lda;
        size_t p = k;
        double big = ft__tr_mag(col[k]);
        for (size_t i = k + 1; i < n; i++)
            if (ft__tr_mag(col[i]) > big) {
                big = ft__tr_mag(col[i]);
                p = i;
            }
        piv[k] = (lapack_int)p + 1;
        if (!(big > 0.0) || !isfinite(big))
            return -1;
        if (p != k)
            for (size_t j = 0; j < n; j++) {
                const double complex t = A[j * lda + k];
                A[j * lda + k] = A[j * lda + p];
                A[j * lda + p] = t;
            }
        const double complex inv = 1.0 / col[k];
        for (size_t i = k + 1; i < n; i++)
            col[i] *= inv;
        for (size_t j = k + 1; j < n; j++) {
            double complex *cj = A + j * lda;
            const double complex u = cj[k];
            if (u != 0.0)
                for (size_t i = k + 1; i < n; i++)
                    cj[i] -= col[i] * u;
        }
    }
    return 0;
}

void ft__tr_lu_solve(const double complex *restrict A, size_t n, size_t lda,
                 const lapack_int *restrict piv, double complex *restrict B, size_t nrhs,
                 size_t ldb)
{
    for (size_t c = 0; c < nrhs; c++) {
        double complex *restrict b = B + c * ldb;
        for (size_t k = 0; k < n; k++) {
            const size_t p = (size_t)piv[k] - 1;
            if (p != k) {
                const double complex t = b[k];
                b[k] = b[p];
                b[p] = t;
            }
        }
        for (size_t k = 0; k < n; k++) /* L y = b, unit diagonal */
            if (b[k] != 0.0)
                for (size_t i = k + 1; i < n; i++)
                    b[i] -= A[k * lda + i] * b[k];
        for (size_t k = n; k-- > 0;) { /* U x = y */
            b[k] /= A[k * lda + k];
            if (b[k] != 0.0)
                for (size_t i = 0; i < k; i++)
                    b[i] -= A[k * lda + i] * b[k];
        }
    }
}

int ft__tr_solve(int n, double complex *A, double complex *B, int nrhs)
{
    double complex a[64], b[64];
    lapack_int piv[8];
    if (n > 8 || nrhs > 8)
        return -1;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            a[j * n + i] = A[i * n + j];
        for (int j = 0; j < nrhs; j++)
            b[j * n + i] = B[i * nrhs + j];
    }
    if (ft__tr_lu(a, (size_t)n, (size_t)n, piv) != 0)
        return -1;
    ft__tr_lu_solve(a, (size_t)n, (size_t)n, piv, b, (size_t)nrhs, (size_t)n);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < nrhs; j++)
            B[i * nrhs + j] = b[j * n + i];
    return 0;
}

int ft__tr_inverse(int n, const double complex *A, double complex *Ai)
{
    double complex a[64];
    memcpy(a, A, (size_t)(n * n) * sizeof *a);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            Ai[i * n + j] = i == j ? 1.0 : 0.0;
    return ft__tr_solve(n, a, Ai, n);
}
