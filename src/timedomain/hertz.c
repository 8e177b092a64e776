/* The Hertz constant C_H of the wheel-rail contact P = C_H delta^1.5 from the radii and the
 * elastic constants (docs/theory-time-domain.md, "The moving contact"; K. L. Johnson, Contact
 * Mechanics, 1985, ch. 3 (pressure on an elliptical region) and ch. 4 (Hertz theory)).
 *
 * Geometry. Near the point of first contact the gap between the undeformed wheel and rail is
 * h(x, y) = A x^2 + B y^2, x along the rail, y across it. The wheel axle is perpendicular to the
 * rail, so the principal planes of the two bodies coincide and the principal relative
 * curvatures are the sums
 *     A = (1/2) (1/R_wheel + 1/R_rail_longitudinal)       (rolling direction)
 *     B = (1/2) (1/R_wheel_profile + 1/R_rail_profile)    (transverse),
 * with 1/R = 0 for a radius given as 0 (flat tread, straight rail). Below the axes are named so
 * that A <= B (swapped if needed).
 *
 * Elasticity. Both bodies are elastic half-spaces of the same steel; a pressure p on the
 * surface displaces both (Boussinesq) by u(x, y) = (1 / (pi E*)) iint p(x', y') / s dA',
 * s the distance, with 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 = 2 (1 - nu^2) / E. In the
 * contact the surfaces touch: u(x, y) = delta - A x^2 - B y^2, delta the approach of distant
 * points.
 *
 * Hertz's solution. The pressure p = p0 sqrt(1 - x^2/a^2 - y^2/b^2) on the ellipse with
 * semi-axes a >= b (eccentricity e, e^2 = 1 - b^2/a^2) displaces the surface inside it by the
 * quadratic (Johnson ch. 3; checked by quadrature in tests/timedomain/test_td_hertz.c)
 *     u = (L - M x^2 - N y^2) / E*,     L = p0 b K(e),
 *     M = (p0 b / a^2) (K - E) / e^2,  N = (p0 b / a^2) ((a^2/b^2) E - K) / e^2,
 * K(e), E(e) the complete elliptic integrals of modulus e. So the contact conditions hold with
 *     delta = p0 b K / E*,   A = M / E*,   B = N / E*,
 * and N >= M puts the major axis a along the direction of the smaller curvature. The load is
 * P = iint p = (2/3) pi a b p0.
 *
 * The eccentricity. B/A = N/M depends on e alone. With q = b^2/a^2 = 1 - e^2 (the complementary
 * parameter) the three functions needed have Carlson forms without cancellation:
 *     K = R_F(0, q, 1),   D = (K - E)/e^2 = R_D(0, q, 1) / 3,
 *     Bq = (E - q K)/e^2 = (q/3) R_D(0, 1, q),   so  ((a^2/b^2) E - K)/e^2 = Bq / q
 * (the last since E/q - K = (E - q K)/q; D and Bq tend to pi/4 as e -> 0, where the forms with
 * K(e) and E(e) lose digits), and
 *     rho(q) = B/A = Bq / (q D)
 * falls monotonically from 1 at q = 1 (a circle) to infinity as q -> 0 (e -> 1). rho(q) = B/A
 * is solved by bisection on ln q in [ln 1e-200, 0] to the last bit (about 100 halvings;
 * R_D needs q above ~6e-206, and B/A up to about 4e197 is covered).
 *
 * The constant. p0 b / a^2 = 3 P / (2 pi a^3) (b = a sqrt(q)), so A = 3 P D / (2 pi E* a^3)
 * gives a^3 = 3 P D / (2 pi E* A), and delta = p0 b K / E* = 3 P K / (2 pi E* a). Hence
 * delta = c P^(2/3) with c = (3 K / (2 pi E*)) (2 pi E* A / (3 D))^(1/3), and
 *     C_H = c^(-3/2) = (2 pi E* / 3) sqrt(D / (A K^3)).
 * For a circle (q = 1: K = pi/2, D = pi/4) this is C_H = (4/3) E* sqrt(R), R = 1 / (2 A), the
 * classical delta = (9 P^2 / (16 R E*^2))^(1/3). Within 1e-12 of B/A = 1 (where rounding puts
 * rho(1) a few 1e-16 off 1 and the bracket could fail) the circular formula with the
 * geometric-mean radius R = 1 / (2 sqrt(A B)) is used: it differs from the exact constant by
 * O((B/A - 1)^2), far below the rounding there.
 *
 * GSL's Carlson integrals are called only inside their domains (0 <= q <= 1, q >= 1e-200),
 * so they never raise a GSL error (whose default handler aborts).
 */
#include "floqtrack/time_domain.h"

#include <math.h>
#include <string.h>
#include <stdio.h>

#include <gsl/gsl_mode.h>
#include <gsl/gsl_sf_ellint.h>

#include "util/util.h"
#include "util/error.h"

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

#define HERTZ_Q_MIN 1e-200
#define HERTZ_NEAR_CIRCLE 1e-12

/* The three Carlson forms at q = b^2 / a^2 in (0, 1]. */
static void hertz_functions(double q, double *K, double *D, double *Bq)
{
    *K = gsl_sf_ellint_RF(0.0, q, 1.0, GSL_PREC_DOUBLE);
    *D = gsl_sf_ellint_RD(0.0, q, 1.0, GSL_PREC_DOUBLE) / 3.0;
    *Bq = q / 3.0 * gsl_sf_ellint_RD(0.0, 1.0, q, GSL_PREC_DOUBLE);
}

/* rho(q) = B/A = Bq / (q D). */
static double hertz_ratio(double q)
{
    double K, D, Bq;
    hertz_functions(q, &K, &D, &Bq);
    return Bq / (q * D);
}

/* A radius: finite; > 0, or >= 0 when 0 is allowed (an infinite radius). */
static int radius_ok(double r, int zero_ok)
{
    return isfinite(r) && (r > 0.0 || (zero_ok && r == 0.0));
}

/* The defaults of ft_hertz_geometry, here only (time_domain.h): steel. */
#define HERTZ_E_DEFAULT 2.1e11
#define HERTZ_POISSON_DEFAULT 0.3

void ft_hertz_geometry_defaults(ft_hertz_geometry *g)
{
    memset(g, 0, sizeof *g);
    g->E = HERTZ_E_DEFAULT;
    g->poisson = HERTZ_POISSON_DEFAULT;
}

/* ft__bisect's side of s = ln q: 1 while rho(e^s) exceeds the wanted ratio. */
static int ratio_side(void *ctx, double s)
{
    return hertz_ratio(exp(s)) > *(const double *)ctx;
}

ft_status ft_hertz_constant(const ft_hertz_geometry *g, double *C_H, char *err, size_t errlen)
{
    if (!g || !C_H) {
        SET_ERR("hertz: no geometry or no result");
        return FT_ERR_INVALID;
    }
    if (!radius_ok(g->wheel_radius, 0)) {
        SET_ERR("hertz: wheel_radius must be finite and > 0 (got %g m)", g->wheel_radius);
        return FT_ERR_INVALID;
    }
    if (!radius_ok(g->rail_profile_radius, 0)) {
        SET_ERR("hertz: rail_profile_radius must be finite and > 0 (got %g m)",
                g->rail_profile_radius);
        return FT_ERR_INVALID;
    }
    if (!radius_ok(g->wheel_profile_radius, 1)) {
        SET_ERR("hertz: wheel_profile_radius must be finite and > 0, or 0 for a flat tread "
                "(got %g m)", g->wheel_profile_radius);
        return FT_ERR_INVALID;
    }
    if (!radius_ok(g->rail_radius, 1)) {
        SET_ERR("hertz: rail_radius must be finite and > 0, or 0 for a straight rail "
                "(got %g m)", g->rail_radius);
        return FT_ERR_INVALID;
    }
    if (!(isfinite(g->E) && g->E >= 0.0)) {
        SET_ERR("hertz: E must be finite and > 0, or 0 for 2.1e11 Pa (got %g Pa)", g->E);
        return FT_ERR_INVALID;
    }
    if (!(g->poisson >= 0.0 && g->poisson < 0.5)) {
        SET_ERR("hertz: poisson must be >= 0 and < 0.5, 0 for 0.3 (got %g)", g->poisson);
        return FT_ERR_INVALID;
    }
    const double E = g->E > 0.0 ? g->E : HERTZ_E_DEFAULT;
    const double nu = g->poisson > 0.0 ? g->poisson : HERTZ_POISSON_DEFAULT;
    const double E_star = E / (2.0 * (1.0 - nu * nu));

    double A = 0.5 * (1.0 / g->wheel_radius + (g->rail_radius > 0.0 ? 1.0 / g->rail_radius : 0.0));
    double B = 0.5 * ((g->wheel_profile_radius > 0.0 ? 1.0 / g->wheel_profile_radius : 0.0) +
                      1.0 / g->rail_profile_radius);
    if (A > B) {
        const double t = A;
        A = B;
        B = t;
    }
    if (!(A > 0.0 && isfinite(B))) {
        SET_ERR("hertz: the relative curvatures must be finite and > 0 (got A = %g, B = %g 1/m)",
                A, B);
        return FT_ERR_INVALID;
    }
    const double ratio = B / A;
    if (!isfinite(ratio) || !(ratio <= hertz_ratio(HERTZ_Q_MIN))) {
        SET_ERR("hertz: the contact is too elongated: curvature ratio B/A = %g (at most %g)",
                ratio, hertz_ratio(HERTZ_Q_MIN));
        return FT_ERR_INVALID;
    }

    double value;
    if (ratio - 1.0 <= HERTZ_NEAR_CIRCLE) {
        /* circular (to O((B/A - 1)^2)): the geometric-mean radius */
        const double R = 0.5 / sqrt(A * B);
        value = 4.0 / 3.0 * E_star * sqrt(R);
    } else {
        /* rho(exp(s)) - ratio: > 0 at lo, <= 0 at hi */
        double lo = log(HERTZ_Q_MIN), hi = 0.0;
        double want = ratio;
        ft__bisect(ratio_side, &want, &lo, &hi, 0.0, 4000);
        const double s = 0.5 * (lo + hi);
        double K, D, Bq;
        hertz_functions(exp(s), &K, &D, &Bq);
        value = 2.0 * M_PI * E_star / 3.0 * sqrt(D / (A * K * K * K));
    }
    if (!(isfinite(value) && value > 0.0)) {
        SET_ERR("hertz: no finite Hertz constant for this geometry (got %g N/m^1.5)", value);
        return FT_ERR_NUMERIC;
    }
    *C_H = value;
    return FT_OK;
}
