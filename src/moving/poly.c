/* floqtrack — small numerical kernels of the moving-load module: roots of polynomials of degree
 * <= 4 (companion-matrix eigenvalues by LAPACK's Hessenberg QR, then Newton polishing), a
 * bracketing scalar root finder (extrema: src/util/extremum.h). */
#include <float.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "moving_internal.h"
#include "util/util.h"

#define FT__MV_MAXDEG 4

int ft__mv_degree(const double complex *a, int deg)
{
    double scale = 0.0;
    for (int i = 0; i <= deg; i++) {
        scale = fmax(scale, cabs(a[i]));
    }
    while (deg > 0 && cabs(a[deg]) <= 1e-14 * scale) {
        deg--;
    }
    return deg;
}

double complex ft__mv_horner(const double complex *a, int deg, double complex x,
                            double complex *deriv)
{
    double complex p = a[deg];
    double complex dp = 0.0;
    for (int i = deg - 1; i >= 0; i--) {
        dp = dp * x + p;
        p = p * x + a[i];
    }
    if (deriv) {
        *deriv = dp;
    }
    return p;
}

static double horner_real(const double *a, int deg, double x, double *deriv)
{
    double p = a[deg];
    double dp = 0.0;
    for (int i = deg - 1; i >= 0; i--) {
        dp = dp * x + p;
        p = p * x + a[i];
    }
    *deriv = dp;
    return p;
}

/* Scale factor rho for the change of variable x = rho y that balances the companion matrix:
 * the geometric mean of the root moduli, clamped. */
static double balance_scale(double a0, double an, int deg)
{
    if (a0 == 0.0 || an == 0.0) {
        return 1.0;
    }
    double rho = pow(a0 / an, 1.0 / deg);
    if (!isfinite(rho) || rho < 1e-8 || rho > 1e8) {
        return 1.0;
    }
    return rho;
}

static double polish_real(const double *a, int deg, double x)
{
    double dp;
    double p = horner_real(a, deg, x, &dp);
    for (int it = 0; it < 8 && p != 0.0; it++) {
        if (dp == 0.0) {
            break;
        }
        double dx = p / dp;
        double xn = x - dx;
        double dpn;
        double pn = horner_real(a, deg, xn, &dpn);
        if (!(fabs(pn) < fabs(p))) {
            break;
        }
        x = xn;
        p = pn;
        dp = dpn;
        if (fabs(dx) <= 4.0 * DBL_EPSILON * fabs(x)) {
            break;
        }
    }
    return x;
}

static double complex polish_complex(const double complex *a, int deg, double complex x)
{
    double complex dp;
    double complex p = ft__mv_horner(a, deg, x, &dp);
    for (int it = 0; it < 8 && p != 0.0; it++) {
        if (dp == 0.0) {
            break;
        }
        double complex dx = p / dp;
        double complex xn = x - dx;
        double complex dpn;
        double complex pn = ft__mv_horner(a, deg, xn, &dpn);
        if (!(cabs(pn) < cabs(p))) {
            break;
        }
        x = xn;
        p = pn;
        dp = dpn;
        if (cabs(dx) <= 4.0 * DBL_EPSILON * cabs(x)) {
            break;
        }
    }
    return x;
}

/* Order: real roots (imaginary part exactly 0) ascending, then the rest by real part, then
 * imaginary part. Insertion sort: n <= 4. */
static int root_before(double complex x, double complex y)
{
    int rx = cimag(x) == 0.0;
    int ry = cimag(y) == 0.0;
    if (rx != ry) {
        return rx;
    }
    if (creal(x) != creal(y)) {
        return creal(x) < creal(y);
    }
    return cimag(x) < cimag(y);
}

static int root_order(const void *a, const void *b, void *ctx)
{
    (void)ctx;
    return root_before(*(const double complex *)a, *(const double complex *)b);
}

static void sort_roots(double complex *r, int n)
{
    ft__sort_stable(r, (size_t)n, sizeof *r, root_order, NULL);
}

int ft__mv_roots_real(const double *a_in, int deg, double complex *roots)
{
    double complex ac[FT__MV_MAXDEG + 1];
    for (int i = 0; i <= deg; i++) {
        ac[i] = a_in[i];
    }
    deg = ft__mv_degree(ac, deg);
    if (deg <= 0) {
        return deg == 0 ? 0 : -1;
    }
    double a[FT__MV_MAXDEG + 1];
    memcpy(a, a_in, sizeof(double) * (size_t)(deg + 1));
    if (deg == 1) {
        roots[0] = -a[0] / a[1];
        return 1;
    }
    double rho = balance_scale(a[0], a[deg], deg);
    /* Monic polynomial in y = x / rho: y^n + sum c_i y^i, c_i = a_i rho^i / (a_n rho^n). */
    double cfs[FT__MV_MAXDEG];
    double rn = pow(rho, deg);
    double ri = 1.0;
    for (int i = 0; i < deg; i++) {
        cfs[i] = a[i] * ri / (a[deg] * rn);
        ri *= rho;
    }
    double h[FT__MV_MAXDEG * FT__MV_MAXDEG];
    memset(h, 0, sizeof h);
    int n = deg;
    for (int j = 0; j < n; j++) {
        h[0 + j * n] = -cfs[n - 1 - j];
    }
    for (int i = 1; i < n; i++) {
        h[i + (i - 1) * n] = 1.0;
    }
    double wr[FT__MV_MAXDEG], wi[FT__MV_MAXDEG], z[1] = {0.0}, work[4 * FT__MV_MAXDEG];
    lapack_int info = LAPACKE_dhseqr_work(LAPACK_COL_MAJOR, 'E', 'N', n, 1, n, h, n, wr, wi,
                                          z, 1, work, 4 * FT__MV_MAXDEG);
    if (info != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        if (wi[i] == 0.0) {
            roots[i] = polish_real(a, deg, rho * wr[i]);
        } else if (wi[i] > 0.0 && i + 1 < n) {
            double complex x = polish_complex(ac, deg, rho * (wr[i] + FT__MV_I * wi[i]));
            if (cimag(x) == 0.0) {
                x = CMPLX(creal(x), rho * wi[i] * DBL_EPSILON); /* keep the pair complex */
            }
            roots[i] = CMPLX(creal(x), fabs(cimag(x)));
            roots[i + 1] = conj(roots[i]);
            i++;
        } else {
            /* wi < 0 first: LAPACK returns pairs with wi > 0 first; be safe anyway. */
            double complex x = polish_complex(ac, deg, rho * (wr[i] + FT__MV_I * wi[i]));
            roots[i] = x;
        }
    }
    sort_roots(roots, n);
    return n;
}

int ft__mv_roots_complex(const double complex *a_in, int deg, double complex *roots)
{
    deg = ft__mv_degree(a_in, deg);
    if (deg <= 0) {
        return deg == 0 ? 0 : -1;
    }
    if (deg == 1) {
        roots[0] = -a_in[0] / a_in[1];
        return 1;
    }
    double rho = balance_scale(cabs(a_in[0]), cabs(a_in[deg]), deg);
    double complex cfs[FT__MV_MAXDEG];
    double complex an = a_in[deg] * pow(rho, deg);
    double ri = 1.0;
    for (int i = 0; i < deg; i++) {
        cfs[i] = a_in[i] * ri / an;
        ri *= rho;
    }
    int n = deg;
    double complex h[FT__MV_MAXDEG * FT__MV_MAXDEG];
    for (int i = 0; i < n * n; i++) {
        h[i] = 0.0;
    }
    for (int j = 0; j < n; j++) {
        h[0 + j * n] = -cfs[n - 1 - j];
    }
    for (int i = 1; i < n; i++) {
        h[i + (i - 1) * n] = 1.0;
    }
    double complex w[FT__MV_MAXDEG], z[1] = {0.0}, work[4 * FT__MV_MAXDEG];
    lapack_int info = LAPACKE_zhseqr_work(LAPACK_COL_MAJOR, 'E', 'N', n, 1, n, h, n, w, z, 1,
                                          work, 4 * FT__MV_MAXDEG);
    if (info != 0) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        roots[i] = polish_complex(a_in, deg, rho * w[i]);
    }
    sort_roots(roots, n);
    return n;
}

double ft__mv_root_bracket(ft__mv_fun f, void *ctx, double a, double b, double fa, double fb,
                          double rel_tol)
{
    if (fa == 0.0) {
        return a;
    }
    if (fb == 0.0) {
        return b;
    }
    /* Illinois regula falsi on a bracket; a step that fails to halve the bracket twice in a
     * row is followed by a bisection. ga, gb are the (possibly halved) values used for the
     * secant, fa, fb the true ones. */
    double ga = fa, gb = fb;
    int kept = 0;        /* +1: a was kept last time, -1: b was kept                        */
    int slow = 0;
    for (int it = 0; it < 300; it++) {
        double width = fabs(b - a);
        if (width <= rel_tol * fmax(fabs(a), fabs(b)) || width <= DBL_MIN) {
            break;
        }
        double x;
        if (slow >= 2) {
            x = 0.5 * (a + b);
            slow = 0;
        } else {
            x = (a * gb - b * ga) / (gb - ga);
            if (!(x > fmin(a, b) && x < fmax(a, b))) {
                x = 0.5 * (a + b);
            }
        }
        double fx = f(x, ctx);
        if (fx == 0.0 || !isfinite(fx)) {
            return x;
        }
        if ((fx > 0.0) == (fb > 0.0)) {
            b = x;
            fb = fx;
            gb = fx;
            if (kept == 1) {
                ga *= 0.5;
            }
            kept = 1;
        } else {
            a = x;
            fa = fx;
            ga = fx;
            if (kept == -1) {
                gb *= 0.5;
            }
            kept = -1;
        }
        if (fabs(b - a) > 0.5 * width) {
            slow++;
        } else {
            slow = 0;
        }
    }
    return fabs(fa) < fabs(fb) ? a : b;
}
