/* floqtrack — the steady state of a moving load with the causal hysteretic loss model
 * k (1 + i eta sgn omega_ground) on a continuous foundation (docs/theory-moving.md, section 6,
 * "Causal loss factors: half-line integrals").
 *
 * The ground frequency of the wave e^{-ik xi} is Y = Omega + s k: positive for k > k0 = -Omega/s,
 * negative below. The transform is N+/P+ on k > k0 and N-/P- on k < k0 (P+- with the loss
 * factors signed +-1), so w = (1/2 pi) [Int_k0^inf N+/P+ e^{-ik xi} dk + Int_-inf^k0 N-/P-
 * e^{-ik xi} dk]. Each rational function is split into partial fractions sum_j r_j / (k - k_j)
 * (simple roots, deg N < deg P, so sum_j r_j = 0), and each fraction is integrated over its half
 * line in closed form:
 *   I+_j(xi) = Int_k0^inf e^{-ik xi} / (k - k_j) dk, c = k_j - k0,
 *     xi > 0: e^{-i k0 xi} g(-i c xi) - 2 pi i e^{-i k_j xi} [Re c > 0, Im c < 0],
 *     xi < 0: e^{-i k0 xi} g(i c |xi|) + 2 pi i e^{-i k_j xi} [Re c > 0, Im c > 0],
 *     xi = 0: -Log(k0 - k_j) (the log of the upper limit cancels in the sum: sum r_j = 0),
 * with g(z) = e^z E1(z) = Int_0^inf e^{-t} / (t + z) dt (the contour turned from the real half
 * line onto the imaginary one where e^{-ik xi} decays; the bracket is the residue of a pole the
 * turn sweeps over); and
 *   I-_j = full_j - I+_j, full_j = -2 pi i e^{-i k_j xi} [Im k_j < 0] (xi > 0),
 *   +2 pi i e^{-i k_j xi} [Im k_j > 0] (xi < 0), i pi sgn(Im k_j) (xi = 0).
 */
#include <float.h>
#include <math.h>

#include "moving_internal.h"

#define EULER_GAMMA 0.57721566490153286061

/* E1(z) = -gamma - Log z - sum_{n >= 1} (-z)^n / (n n!) (Abramowitz & Stegun 5.1.11). */
static double complex expint_series(double complex z)
{
    double complex term = 1.0, sum = 0.0;
    for (int k = 1; k < 2000; k++) {
        term *= -z / (double)k;
        double complex add = term / (double)k;
        sum += add;
        if (cabs(add) <= 0.25 * DBL_EPSILON * cabs(sum)) {
            break;
        }
    }
    return -EULER_GAMMA - clog(z) - sum;
}

/* e^z E1(z) by the continued fraction 1/(z + 1 - 1^2/(z + 3 - 2^2/(z + 5 - ...))) (A&S 5.1.22,
 * its even contraction), modified Lentz; converges off the negative real axis. */
static double complex expint_fraction(double complex z)
{
    const double tiny = 1e-300;
    double complex b = z + 1.0, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 20000; i++) {
        double an = -(double)i * (double)i;
        b += 2.0;
        d = an * d + b;
        if (cabs(d) < tiny) {
            d = tiny;
        }
        c = b + an / c;
        if (cabs(c) < tiny) {
            c = tiny;
        }
        d = 1.0 / d;
        double complex del = c * d;
        h *= del;
        if (cabs(del - 1.0) <= DBL_EPSILON) {
            break;
        }
    }
    return h;
}

double complex ft__mv_expint_scaled(double complex z)
{
    double az = cabs(z);
    /* the series near 0 and along the negative real axis (there its terms have one sign and
     * E1 ~ e^{-z}/z is as large as they are: no cancellation), the fraction elsewhere */
    if (az <= 2.0 || (creal(z) < 0.0 && fabs(cimag(z)) <= 2.0 && az <= 600.0)) {
        return cexp(z) * expint_series(z);
    }
    return expint_fraction(z);
}

/* One half line: adds (1/2 pi) sum_j r_j I_j(xi) to acc[i], I = I+ (upper != 0: k > k0) or
 * I- (k < k0), for the partial fractions of N/P. */
static ft_status half_line(const double complex P[5], const double complex N[3], double k0,
                           int upper, const double *xihat, size_t n, double complex *acc)
{
    double complex roots[4], r[4];
    int nr = ft__mv_roots_complex(P, 4, roots);
    if (nr < 2) {
        return FT_ERR_NUMERIC;
    }
    int deg = ft__mv_degree(P, 4);
    for (int j = 0; j < nr; j++) {
        double complex dP;
        ft__mv_horner(P, deg, roots[j], &dP);
        double im = cimag(roots[j]);
        if (im == 0.0 || fabs(im) <= 1e-13 * (1.0 + cabs(roots[j])) || dP == 0.0) {
            return FT_ERR_INVALID;
        }
        r[j] = (N[0] + roots[j] * (N[1] + roots[j] * N[2])) / dP;
    }
    const double twopi = 2.0 * FT__MV_PI;
    for (size_t i = 0; i < n; i++) {
        double x = xihat[i];
        double complex sum = 0.0;
        for (int j = 0; j < nr; j++) {
            double complex kj = roots[j], c = kj - k0, ip, full;
            double imk = cimag(kj);
            if (x == 0.0) {
                ip = -clog(-c);
                full = FT__MV_I * FT__MV_PI * (imk > 0.0 ? 1.0 : -1.0);
            } else {
                double complex ek = cexp(-FT__MV_I * kj * x);
                double complex e0 = cexp(-FT__MV_I * k0 * x);
                if (x > 0.0) {
                    ip = e0 * ft__mv_expint_scaled(-FT__MV_I * c * x);
                    if (creal(c) > 0.0 && cimag(c) < 0.0) {
                        ip -= FT__MV_I * twopi * ek;
                    }
                    full = imk < 0.0 ? -FT__MV_I * twopi * ek : 0.0;
                } else {
                    ip = e0 * ft__mv_expint_scaled(FT__MV_I * c * (-x));
                    if (creal(c) > 0.0 && cimag(c) > 0.0) {
                        ip += FT__MV_I * twopi * ek;
                    }
                    full = imk > 0.0 ? FT__MV_I * twopi * ek : 0.0;
                }
            }
            sum += r[j] * (upper ? ip : full - ip);
        }
        acc[i] += sum / twopi;
    }
    return FT_OK;
}

ft_status ft__mv_response_causal(const ft__mv_model *model, double Omega, double s,
                                 const double *xihat, size_t n, double complex *what)
{
    double complex P[5], N[3];
    double k0 = -Omega / s;
    for (size_t i = 0; i < n; i++) {
        what[i] = 0.0;
    }
    ft__mv_poly_signed(model, Omega, s, 1, P, N);
    ft_status st = half_line(P, N, k0, 1, xihat, n, what);
    if (st != FT_OK) {
        return st;
    }
    ft__mv_poly_signed(model, Omega, s, -1, P, N);
    return half_line(P, N, k0, 0, xihat, n, what);
}
