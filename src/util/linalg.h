/* Small dense linear algebra shared by the solvers (not installed): one complex LU with partial
 * pivoting and one real Cholesky factorisation. The systems are small (a cell's interior, the
 * support reactions of a period, the 4 x 4 closed structure), where LAPACK's call overhead and
 * its blocked code paths cost more than they save.
 *
 * A matrix is addressed by strides: element (i, j) of A is A[i * rs + j * cs] (row-major:
 * rs = n, cs = 1; column-major: rs = 1, cs = n), so that both storage orders of the callers are
 * served without copies. */
#ifndef FT_UTIL_LINALG_H
#define FT_UTIL_LINALG_H

#include <complex.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* |re| + |im|: the magnitude by which a pivot is chosen (as LAPACK's izamax), without hypot. */
static inline double ft__mag1(double complex z) { return fabs(creal(z)) + fabs(cimag(z)); }

/* 1 if an entry of x[0 .. m) is infinite or not a number (as !isfinite of a part): an
 * exponent field of all ones, found by integer operations alone (adding 2^52 to the field
 * carries into the sign bit only then), which the compiler can run on several entries at
 * once. */
static inline int ft__any_nonfinite(const double complex *x, size_t m)
{
    const uint64_t e = 0x7ff0000000000000u, one = 0x0010000000000000u;
    const double *d = (const double *)x;
    uint64_t acc = 0;
    for (size_t k = 0; k < 2 * m; k++) {
        uint64_t u;
        memcpy(&u, d + k, sizeof u);
        acc |= (u & e) + one;
    }
    return (int)(acc >> 63);
}

/* LU factorisation P A = L U in place, partial pivoting by rows: at step k the entry of largest
 * |re| + |im| on or below the diagonal of column k becomes the pivot (the first of equals), and
 * row k is swapped with that row piv[k] >= k over the whole width. The multipliers l_ik =
 * a_ik (1 / u_kk) are stored below the diagonal (unit diagonal implied), U on and above it.
 * Returns 0, or -1 if a pivot is zero or not finite (A is then unusable). */
int ft__zlu_factor(double complex *A, size_t n, size_t rs, size_t cs, size_t *piv);

/* B := A^-1 B with the factor of ft__zlu_factor: B is n x nrhs, element (i, j) at
 * B[i * brs + j * bcs]. The row interchanges, the forward substitution (zero multipliers
 * skipped) and the back substitution dividing by u_ii. */
void ft__zlu_solve(const double complex *A, size_t n, size_t rs, size_t cs, const size_t *piv,
                   double complex *B, size_t nrhs, size_t brs, size_t bcs);

/* The same factorisation and solve for a column-major n x n A (element (i, j) at A[i + j n])
 * whose entries with |i - j| > kl are zero (a band of half width kl, stored whole): the
 * operations of ft__zlu_factor and ft__zlu_solve that involve only the band and the fill-in
 * of partial pivoting, in the same order, so that the factor and the solution have the same
 * bits as theirs; what is left out multiplies an exact zero (the structural zeros outside the
 * band, and a right-hand side's leading zero rows in the forward substitution), which changes
 * no finite result. prof (2 n entries, set by the factorisation, read by the solve): prof[i]
 * the last column in which row i of U may be non-zero, prof[n + j] the last row in which
 * column j of L may be. Where ft__zlu_factor stores a zero multiplier (of either sign) outside
 * that profile, these leave the entry as it was (zero). B is n x nrhs, column-major (element
 * (i, j) at B[i + j n]). */
#define FT__ZLU_BAND_MAX 32 /* the largest n of ft__zlu_factor_band (else it returns -1) */
int ft__zlu_factor_band(double complex *A, size_t n, size_t kl, size_t *piv, size_t *prof);
void ft__zlu_solve_band(const double complex *A, size_t n, const size_t *piv, const size_t *prof,
                        double complex *B, size_t nrhs);

/* Cholesky factorisation A = L L^T of a symmetric positive definite n x n row-major A: L
 * overwrites the lower triangle (the strict upper triangle is not read). Returns 0, or -1 if A
 * is not positive definite (a pivot <= 0 or not a number). */
int ft__chol_factor(double *A, size_t n);

/* b := A^-1 b with the factor of ft__chol_factor (forward, then backward substitution). */
void ft__chol_solve(const double *L, size_t n, double *b);

/* Inertia counts (Sylvester's law of inertia: congruence keeps the number of negative
 * eigenvalues) for the Wittrick-Williams counts of natural frequencies (docs/theory-bands.md,
 * "Counting natural frequencies").
 *
 * The number of negative eigenvalues of the real symmetric band matrix W (n x n, half
 * bandwidth kl, lower band stored by columns: element (i, j), j <= i <= j + kl, at
 * W[j * (kl + 1) + i - j]; overwritten) by an LDL^T factorisation without pivoting: the
 * pivots are the ratios of consecutive leading principal minors, and a pivot that is tiny
 * because a leading minor is nearly singular is followed by a large one of the other sign, so
 * the pair counts one negative eigenvalue whichever sign round-off gives the tiny one (the
 * Sturm-sequence argument). An exactly zero pivot is replaced by +eps scale[j] (scale: the sum
 * of the magnitudes of the contributions to each diagonal entry; may be NULL). */
size_t ft__sym_band_negcount(double *W, size_t n, size_t kl, const double *scale);

#endif
