/* tests/util — the dense LU and Cholesky of src/util/linalg.h:
 * - LU solve of A x = b for the rank-one update A = D + u v^T (D diagonal, complex), whose
 *   inverse is Sherman-Morrison's closed form A^-1 = D^-1 - D^-1 u v^T D^-1 / (1 + v^T D^-1 u):
 *   x to 1e-13 relative, n = 1 .. 24, with two right-hand sides, in row-major and in
 *   column-major storage (both must give bit-identical solutions: the same operations);
 * - a matrix whose (0, 0) entry is zero (pivoting needed) and a singular one (refused);
 * - the pivot is the entry of largest |re| + |im|, the first of equals;
 * - Cholesky of the second-difference matrix tridiag(-1, 2, -1), whose inverse is
 *   min(i, j) (n + 1 - max(i, j)) / (n + 1) (1-based): the solution for e_1 to 1e-13;
 *   an indefinite matrix is refused;
 * - the inertia count of a symmetric band matrix (ft__sym_band_negcount, the Wittrick-Williams
 *   counts of src/floquet/count.c): tridiag(-1, 2, -1) - sigma I and the pentadiagonal square of
 *   tridiag(-1, 2, -1) minus sigma I, whose eigenvalues are 2 - 2 cos(k pi / (n + 1)) and their
 *   squares: the number below sigma exactly, for sigma on a grid and 1e-12 of the matrix norm
 *   either side of each eigenvalue (a backward-stable count errs only within eps |A| n), n = 1
 *   .. 60;
 * - the band form of the LU (ft__zlu_factor_band / ft__zlu_solve_band, the cell solver's
 *   interior systems): on band matrices n = 1 .. 24, half widths 1 .. n - 1, entries of
 *   magnitudes spread over 1e-3 .. 1e3 (so that rows are swapped often), complex or real (the
 *   undamped systems, whose +0 imaginary parts must stay +0), with exact zeros inside the band,
 *   and right-hand sides with leading zero rows (the cut's columns of K_IB): the same pivots,
 *   factor and solution bits (memcmp) as the dense LU, whose accuracy the first check shows. */
#include <math.h>
#include <string.h>

#include "ft_test.h"
#include "util/linalg.h"

#define NMAX 24

static void test_lu_closed_form(void)
{
    double worst = 0.0;
    int identical = 1;
    for (size_t n = 1; n <= NMAX; n++) {
        double complex d[NMAX], u[NMAX], v[NMAX], b[2][NMAX];
        for (size_t i = 0; i < n; i++) {
            d[i] = CMPLX(1.0 + 0.3 * (double)i, 0.2 * sin((double)i));
            u[i] = CMPLX(cos(1.7 * (double)i), 0.5);
            v[i] = CMPLX(0.4, sin(2.3 * (double)i + 0.1));
            b[0][i] = CMPLX((double)i - 3.0, 1.0);
            b[1][i] = CMPLX(0.5, -(double)(i % 5));
        }
        double complex Ar[NMAX * NMAX], Ac[NMAX * NMAX], Br[NMAX * 2], Bc[2 * NMAX];
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++) {
                const double complex a = (i == j ? d[i] : 0.0) + u[i] * v[j];
                Ar[i * n + j] = a;
                Ac[j * n + i] = a;
            }
        for (size_t i = 0; i < n; i++)
            for (int r = 0; r < 2; r++) {
                Br[i * 2 + (size_t)r] = b[r][i];
                Bc[(size_t)r * n + i] = b[r][i];
            }
        size_t pr[NMAX], pc[NMAX];
        CHECK(ft__zlu_factor(Ar, n, n, 1, pr) == 0);
        CHECK(ft__zlu_factor(Ac, n, 1, n, pc) == 0);
        ft__zlu_solve(Ar, n, n, 1, pr, Br, 2, 2, 1);
        ft__zlu_solve(Ac, n, 1, n, pc, Bc, 2, 1, n);
        for (int r = 0; r < 2; r++) {
            /* Sherman-Morrison */
            double complex vdb = 0.0, vdu = 0.0;
            for (size_t i = 0; i < n; i++) {
                vdb += v[i] * b[r][i] / d[i];
                vdu += v[i] * u[i] / d[i];
            }
            double num = 0.0, den = 0.0;
            for (size_t i = 0; i < n; i++) {
                const double complex x = b[r][i] / d[i] - u[i] / d[i] * vdb / (1.0 + vdu);
                num = fmax(num, cabs(Br[i * 2 + (size_t)r] - x));
                den = fmax(den, cabs(x));
                if (Br[i * 2 + (size_t)r] != Bc[(size_t)r * n + i])
                    identical = 0;
            }
            worst = fmax(worst, num / den);
        }
    }
    ftt_le("LU against Sherman-Morrison, n = 1..24 (max-norm relative)", worst, 1e-13);
    ftt_check(identical, "row-major and column-major storage give identical solutions");
}

static void test_lu_pivoting(void)
{
    /* [[0, 1], [2, 1]] x = [1, 3]: x = (1, 1) needs the row swap */
    double complex A[4] = {0.0, 1.0, 2.0, 1.0}, b[2] = {1.0, 3.0};
    size_t p[2];
    const int ok = ft__zlu_factor(A, 2, 2, 1, p) == 0;
    ft__zlu_solve(A, 2, 2, 1, p, b, 1, 1, 1);
    ftt_check(ok && p[0] == 1 && b[0] == 1.0 && b[1] == 1.0,
              "zero leading entry: rows swapped, x = (1, 1) exactly");
    /* pivot by |re| + |im|: 3 + 3i (6) beats 5 (5) although |3 + 3i| = 4.24 < 5 */
    double complex B[4] = {5.0, 1.0, CMPLX(3.0, 3.0), 1.0};
    ft__zlu_factor(B, 2, 2, 1, p);
    ftt_check(p[0] == 1, "the pivot is the entry of largest |re| + |im|");
    double complex E[4] = {2.0, 1.0, -2.0, 1.0};
    ft__zlu_factor(E, 2, 2, 1, p);
    ftt_check(p[0] == 0, "the first of equal pivots is kept");
    double complex S[9] = {1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 1.0, 0.0, 1.0};
    size_t q[3];
    ftt_check(ft__zlu_factor(S, 3, 3, 1, q) != 0, "a singular matrix is refused");
}

static void test_cholesky(void)
{
    double worst = 0.0;
    for (size_t n = 1; n <= NMAX; n++) {
        double A[NMAX * NMAX], b[NMAX];
        memset(A, 0, sizeof A);
        for (size_t i = 0; i < n; i++) {
            A[i * n + i] = 2.0;
            if (i > 0)
                A[i * n + i - 1] = A[(i - 1) * n + i] = -1.0;
            b[i] = i == 0 ? 1.0 : 0.0;
        }
        CHECK(ft__chol_factor(A, n) == 0);
        ft__chol_solve(A, n, b);
        for (size_t i = 0; i < n; i++) {
            const double x = (double)(n - i) / (double)(n + 1); /* column 1 of the inverse */
            worst = fmax(worst, fabs(b[i] - x) / x);
        }
    }
    ftt_le("Cholesky of tridiag(-1, 2, -1) against its inverse, n = 1..24", worst, 1e-13);
    double M[4] = {1.0, 2.0, 2.0, 1.0};
    ftt_check(ft__chol_factor(M, 2) != 0, "an indefinite matrix is refused");
}

static void test_band_inertia(void)
{
    size_t bad = 0, cases = 0;
    for (size_t n = 1; n <= 60; n++)
        for (int square = 0; square < 2; square++) {
            const size_t kl = square ? 2 : 1, ld = kl + 1;
            double lam[60], W[60 * 3];
            for (size_t k = 0; k < n; k++) {
                lam[k] = 2.0 - 2.0 * cos((double)(k + 1) * M_PI / (double)(n + 1));
                if (square)
                    lam[k] *= lam[k];
            }
            for (size_t t = 0; t < 3 * n + 2; t++) {
                /* a grid, and just either side of each eigenvalue */
                double sigma;
                if (t < n + 2)
                    sigma = (square ? 16.0 : 4.0) * ((double)t + 0.37) / (double)(n + 1);
                else
                    sigma = lam[(t - n - 2) / 2] + ((t - n) % 2 ? 1e-12 : -1e-12) * (square ? 16.0 : 4.0);
                for (size_t j = 0; j < n; j++) { /* lower band by columns */
                    double *c = W + j * ld;
                    if (square) { /* T^2: 6 (5 at the ends), -4, 1 */
                        c[0] = (j == 0 || j == n - 1) ? 5.0 : 6.0;
                        if (n == 1)
                            c[0] = 4.0;
                        c[1] = -4.0;
                        c[2] = 1.0;
                    } else {
                        c[0] = 2.0;
                        c[1] = -1.0;
                    }
                    c[0] -= sigma;
                }
                size_t want = 0;
                for (size_t k = 0; k < n; k++)
                    want += lam[k] < sigma;
                cases++;
                const size_t got = ft__sym_band_negcount(W, n, kl, NULL);
                if (got != want && bad < 4)
                    printf("    n %zu square %d t %zu sigma %.17g: %zu, want %zu\n", n, square, t, sigma, got, want);
                bad += got != want;
            }
        }
    ftt_check(bad == 0, "band inertia count: %zu of %zu counts wrong", bad, cases);
}

/* A linear congruential generator: the same matrices on every machine. */
static double lcg(unsigned long long *st)
{
    *st = *st * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*st >> 11) / 9007199254740992.0;
}

static void test_lu_band(void)
{
    unsigned long long st = 12345;
    size_t cases = 0, bad = 0;
    for (int real = 0; real < 2; real++)
        for (size_t n = 1; n <= NMAX; n++)
            for (size_t kl = 1; kl < n || (n == 1 && kl == 1); kl++) {
                double complex A[NMAX * NMAX], Ab[NMAX * NMAX], B[NMAX * 5], Bb[NMAX * 5];
                for (size_t j = 0; j < n; j++)
                    for (size_t i = 0; i < n; i++) {
                        double complex a = 0.0;
                        const size_t d = i > j ? i - j : j - i;
                        if (d <= kl && lcg(&st) > 0.15) {
                            const double m = pow(10.0, 6.0 * lcg(&st) - 3.0);
                            a = CMPLX(m * (lcg(&st) - 0.5), real ? 0.0 : m * (lcg(&st) - 0.5));
                        }
                        A[j * n + i] = Ab[j * n + i] = a;
                    }
                for (size_t c = 0; c < 5; c++) {
                    const size_t first = c < 2 ? 0 : c < 4 ? n - 1 - (n > 1) : n / 2;
                    for (size_t i = 0; i < n; i++) {
                        double complex b = 0.0;
                        if (i >= first && (c == 4 ? i == first : i < first + 2))
                            b = c == 4 ? 1.0 : CMPLX(lcg(&st) - 0.5, real ? 0.0 : lcg(&st));
                        B[c * n + i] = Bb[c * n + i] = b;
                    }
                }
                size_t p[NMAX], pb[NMAX], prof[2 * NMAX];
                const int f = ft__zlu_factor(A, n, 1, n, p);
                const int fb = ft__zlu_factor_band(Ab, n, kl, pb, prof);
                cases++;
                if (f != 0 || fb != 0) {
                    bad += f != fb;
                    continue;
                }
                ft__zlu_solve(A, n, 1, n, p, B, 5, 1, n);
                ft__zlu_solve_band(Ab, n, pb, prof, Bb, 5);
                int same = memcmp(p, pb, n * sizeof *p) == 0
                           && memcmp(B, Bb, 5 * n * sizeof *B) == 0;
                for (size_t j = 0; j < n; j++)
                    for (size_t i = 0; i < n; i++) {
                        /* the factor: bit for bit inside the profile, zero outside; a zero
                         * multiplier may differ in the sign of its zeros (the dense LU forms
                         * 0 / u_kk outside the band, which a later swap can move inside;
                         * either solve skips a zero multiplier) */
                        const int inside = i <= j ? j <= prof[i] : i <= prof[n + j];
                        const double complex x = A[j * n + i], y = Ab[j * n + i];
                        const int zero_l = i > j && x == 0.0 && y == 0.0;
                        if (inside && !zero_l ? memcmp(&x, &y, sizeof x) != 0
                                              : (x != 0.0 || y != 0.0))
                            same = 0;
                    }
                if (!same && bad < 4)
                    printf("    band LU differs: n %zu kl %zu real %d\n", n, kl, real);
                bad += !same;
            }
    ftt_check(bad == 0, "band LU bit-identical to the dense LU: %zu of %zu cases differ", bad,
              cases);
}

int main(void)
{
    test_lu_band();
    test_band_inertia();
    test_lu_closed_form();
    test_lu_pivoting();
    test_cholesky();
    return ftt_summary("test_linalg");
}
