/* The Hertz constant from the wheel-rail geometry (ft_hertz_constant, src/timedomain/hertz.c;
 * docs/theory-time-domain.md, "The moving contact"). Each check states its tolerance and why.
 *
 * (a) The circular limit A = B against C_H = (4/3) E* sqrt(R), R = 1/(2A): 1e-14 relative (the
 *     library takes the circular branch there; a few roundings of the same arithmetic). Just
 *     beyond the circular branch (B/A - 1 = 2e-12 ... 1e-8) the root-solving branch must meet
 *     the circle of the geometric-mean radius 1/(2 sqrt(AB)) to 1e-14 too: the two differ by
 *     O((B/A - 1)^2) (about (B/A - 1)^2 / 48, printed for 1e-3 and 1e-2), below 1e-17 there,
 *     so this tests the bracketing root finder next to q = b^2/a^2 = 1.
 * (b) An independent second method for B/A = 1.5, 3, 10, 100 (wheel radius 0.46 m, flat tread,
 *     straight rail, rail head radius 0.46 / (B/A) m, so A = 1/(2 0.46) and B = (B/A) A):
 *     the eccentricity solved here from the classical ratio
 *       B/A = ((1/(1 - e^2)) E(e) - K(e)) / (K(e) - E(e))
 *     with GSL's gsl_sf_ellint_Kcomp/Ecomp and gsl_root_fsolver_brent (the library uses
 *     Carlson's R_F, R_D in q = 1 - e^2 and bisection), a load P = 100 kN gives a, b, p0 by the
 *     classical formulas. For that pressure p0 sqrt(1 - x^2/a^2 - y^2/b^2) the surface
 *     displacement of the two half-spaces, u(x, y) = (1/(pi E*)) iint p / s dA (Boussinesq),
 *     is integrated numerically in polar coordinates (rho, phi) around the field point (dA / s =
 *     d rho d phi: no singularity); along each ray p = p0 sqrt(alpha (rho_max - rho)
 *     (rho - rho_min)), integrated by gsl_integration_qaws with the weight (rho_max - rho)^(1/2),
 *     then over phi by gsl_integration_qag (61-point rule), both to 1e-12 relative.
 *     Checks, all at 1e-10 relative: u(0,0) = delta = p0 b K / E*; (u(0,0) - u(x,0)) / x^2 = A
 *     and (u(0,0) - u(0,y)) / y^2 = B at x = 0.3, 0.6, 0.9 a and y = 0.3, 0.6, 0.9 b (the
 *     quadratic inside the contact that Hertz's solution rests on). The bound: the quadratures
 *     are asked for 1e-12, the differences at x = 0.3 a lose up to a factor 1 / 0.09 of it
 *     (u(0,0) - u(x,0) is about 0.09 u(0,0) there), so 1e-11; 1e-10 leaves room for a GSL
 *     that meets its tolerance only just (this one reaches 1e-15 .. 6e-14). The root solve
 *     fixes e only to 1e-15 and 1 - e^2 to ~1e-13 at B/A = 100, but that only picks the
 *     pressure: a, b, p0 are then given, and A, B are those of the geometry. Then
 *     ft_hertz_constant's C_H must give P = C_H u(0,0)^1.5 (1e-10: 1.5 times the error of
 *     u(0,0)). The closed-form C_H of this method, P / delta^1.5 with delta from Kcomp, must
 *     equal the library's to 1e-12 (two implementations of the same formulas; 1 - e^2 from e
 *     near 1 costs ~1e-13 at B/A = 100).
 *     Swapping the two directions (wheel radius <-> rail head radius) gives the same C_H (1e-15),
 *     and curvatures add (a crowned tread, a curved rail) as the theory says (1e-15).
 * (c) The standard wheel-rail case: wheel 0.46 m, flat tread, UIC60 rail head 0.3 m, steel
 *     (E 2.1e11 Pa, nu 0.3): C_H printed, against the project's default 9.3e10 N/m^1.5 (within
 *     5 %, the default is for a similar geometry) and Greenwood's approximation (J. Tribol. 107
 *     (1985) 501: the circular formula with the equivalent radius sqrt(R' R''), here
 *     1/(2 sqrt(AB))) as a plausibility band of 2 % (it is off by ~0.4 % at B/A = 1.53), not as
 *     a reference. Long, thin contacts (B/A = 1e3, 1e6) give finite constants that fall with B/A.
 * (d) Bad input: each refused with FT_ERR_INVALID and a message naming the field; C_H untouched.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_ellint.h>

#include "floqtrack/time_domain.h"
#include "ft_test.h"

#define STEEL_E 2.1e11
#define STEEL_NU 0.3

static double e_star(double E, double nu)
{
    return E / (2.0 * (1.0 - nu * nu));
}

static double hertz_or_nan(const ft_hertz_geometry *g)
{
    char err[256] = "";
    double C = NAN;
    if (ft_hertz_constant(g, &C, err, sizeof err) != FT_OK) {
        ftt_fail("ft_hertz_constant: %s", err);
        return NAN;
    }
    return C;
}

/* ---- (a) the circular limit ---------------------------------------------------------------- */

static void circular(void)
{
    /* A = B by equal radii in both directions (also split over both bodies) */
    const struct {
        ft_hertz_geometry g;
        double R;
        const char *what;
    } cases[] = {
        {{.wheel_radius = 0.3, .rail_profile_radius = 0.3}, 0.3, "wheel 0.3 m, rail head 0.3 m"},
        {{.wheel_radius = 0.46, .rail_profile_radius = 0.46, .E = 2.0e11, .poisson = 0.28}, 0.46,
         "wheel 0.46 m, rail head 0.46 m, E 2e11, nu 0.28"},
        {{.wheel_radius = 0.5, .wheel_profile_radius = 1.0, .rail_profile_radius = 1.0,
          .rail_radius = 0.0}, 0.5, "wheel 0.5 m, crowned 1 m tread on a 1 m head"},
        {{.wheel_radius = 0.5, .rail_radius = 0.5, .rail_profile_radius = 0.25}, 0.25,
         "wheel 0.5 m on a 0.5 m roller, head 0.25 m"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const ft_hertz_geometry *g = &cases[i].g;
        const double Es = e_star(g->E > 0 ? g->E : STEEL_E, g->poisson > 0 ? g->poisson : STEEL_NU);
        char what[160];
        snprintf(what, sizeof what, "(a) circle, %s", cases[i].what);
        ftt_rel_report(what, hertz_or_nan(g), 4.0 / 3.0 * Es * sqrt(cases[i].R), 1e-14);
    }

    /* just outside the circular branch: the root solver meets the geometric-mean circle */
    const double eps[] = {2e-12, 1e-10, 1e-8};
    const double Es = e_star(STEEL_E, STEEL_NU);
    for (size_t i = 0; i < sizeof eps / sizeof eps[0]; i++) {
        const ft_hertz_geometry g = {.wheel_radius = 0.3,
                                     .rail_profile_radius = 0.3 / (1.0 + eps[i])};
        const double A = 0.5 / g.wheel_radius, B = 0.5 / g.rail_profile_radius;
        char what[160];
        snprintf(what, sizeof what, "(a) B/A - 1 = %.0e: the circle of 1/(2 sqrt(AB))", eps[i]);
        ftt_rel_report(what, hertz_or_nan(&g), 4.0 / 3.0 * Es * sqrt(0.5 / sqrt(A * B)), 1e-14);
    }
    for (int i = 0; i < 2; i++) {
        const double d = i ? 1e-2 : 1e-3;
        const ft_hertz_geometry g = {.wheel_radius = 0.3, .rail_profile_radius = 0.3 / (1.0 + d)};
        const double A = 0.5 / g.wheel_radius, B = 0.5 / g.rail_profile_radius;
        const double rel = hertz_or_nan(&g) / (4.0 / 3.0 * Es * sqrt(0.5 / sqrt(A * B))) - 1.0;
        printf("info (a) B/A - 1 = %.0e: C_H / circle(1/(2 sqrt(AB))) - 1 = %.4e = %.5f (B/A - 1)^2"
               " (1/48 = %.5f)\n", d, rel, rel / (d * d), 1.0 / 48.0);
    }
}

/* ---- (b) the Boussinesq integral of the Hertz pressure ------------------------------------ */

typedef struct hz_pressure {
    double a, b, p0;
    double x0, y0;            /* field point                  */
    double alpha, rho_min;    /* of the current ray           */
    gsl_integration_workspace *w_in, *w_out;
    gsl_integration_qaws_table *table;
    int status;               /* any GSL failure              */
} hz_pressure;

/* The smooth factor of p along the ray:
 * p = p0 sqrt(alpha (rho - rho_min)) (rho_max - rho)^(1/2). */
static double ray_smooth(double rho, void *user)
{
    const hz_pressure *h = user;
    const double t = h->alpha * (rho - h->rho_min);
    return h->p0 * sqrt(t > 0.0 ? t : 0.0);
}

/* Inner integral: int_0^rho_max p(x0 + rho cos phi, y0 + rho sin phi) d rho. */
static double ray_integral(double phi, void *user)
{
    hz_pressure *h = user;
    const double c = cos(phi), s = sin(phi);
    const double al = c * c / (h->a * h->a) + s * s / (h->b * h->b);
    const double be = h->x0 * c / (h->a * h->a) + h->y0 * s / (h->b * h->b);
    const double ga = h->x0 * h->x0 / (h->a * h->a) + h->y0 * h->y0 / (h->b * h->b) - 1.0;
    /* al rho^2 + 2 be rho + ga = 0: rho_max > 0 > rho_min (the field point is inside) */
    const double disc = sqrt(be * be - al * ga);
    const double rho_max = be > 0.0 ? -ga / (be + disc) : (disc - be) / al;
    const double rho_min = be > 0.0 ? -(be + disc) / al : ga / (disc - be);
    h->alpha = al;
    h->rho_min = rho_min;
    gsl_function f = {ray_smooth, h};
    double r = 0.0, abserr = 0.0;
    int st = gsl_integration_qaws(&f, 0.0, rho_max, h->table, 0.0, 1e-12, 1000, h->w_in, &r,
                                  &abserr);
    if (st)
        h->status = st;
    return r;
}

/* u(x0, y0) = (1 / (pi E*)) int_0^{2 pi} int_0^{rho_max} p d rho d phi. */
static double displacement(hz_pressure *h, double x0, double y0, double Es)
{
    h->x0 = x0;
    h->y0 = y0;
    gsl_function f = {ray_integral, h};
    double r = 0.0, abserr = 0.0;
    int st = gsl_integration_qag(&f, 0.0, 2.0 * M_PI, 0.0, 1e-12, 2000, GSL_INTEG_GAUSS61,
                                 h->w_out, &r, &abserr);
    if (st)
        h->status = st;
    return r / (M_PI * Es);
}

/* B/A - target as a function of the modulus e (classical K(e), E(e) form). */
static double ratio_minus(double e, void *user)
{
    const double target = *(const double *)user;
    const double K = gsl_sf_ellint_Kcomp(e, GSL_PREC_DOUBLE);
    const double E = gsl_sf_ellint_Ecomp(e, GSL_PREC_DOUBLE);
    const double q = (1.0 - e) * (1.0 + e);
    return (E / q - K) / (K - E) - target;
}

static double solve_e(double target)
{
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_function f = {ratio_minus, &target};
    double lo = 0.01, hi = 1.0 - 1e-9, e = NAN;
    if (!s || gsl_root_fsolver_set(s, &f, lo, hi) != GSL_SUCCESS) {
        gsl_root_fsolver_free(s);
        return NAN;
    }
    for (int it = 0; it < 200; it++) {
        if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS)
            break;
        e = gsl_root_fsolver_root(s);
        lo = gsl_root_fsolver_x_lower(s);
        hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 0.0, 1e-15) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(s);
    return e;
}

static void boussinesq(void)
{
    const double ratios[] = {1.5, 3.0, 10.0, 100.0};
    const double Es = e_star(STEEL_E, STEEL_NU), P = 1e5, Rw = 0.46;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    hz_pressure h = {0};
    h.w_in = gsl_integration_workspace_alloc(1000);
    h.w_out = gsl_integration_workspace_alloc(2000);
    h.table = gsl_integration_qaws_table_alloc(0.0, 0.5, 0, 0);
    if (!h.w_in || !h.w_out || !h.table) {
        ftt_fail("(b) GSL workspaces");
        goto done;
    }
    for (size_t k = 0; k < sizeof ratios / sizeof ratios[0]; k++) {
        const ft_hertz_geometry g = {.wheel_radius = Rw, .rail_profile_radius = Rw / ratios[k]};
        const double A = 0.5 / g.wheel_radius, B = 0.5 / g.rail_profile_radius;
        double target = B / A;
        const double e = solve_e(target);
        const double K = gsl_sf_ellint_Kcomp(e, GSL_PREC_DOUBLE);
        const double E = gsl_sf_ellint_Ecomp(e, GSL_PREC_DOUBLE);
        const double q = (1.0 - e) * (1.0 + e);
        /* a^3 = 3 P (K - E) / (2 pi E* A e^2), b = a sqrt(1 - e^2), P = (2/3) pi a b p0 */
        const double a = cbrt(3.0 * P * (K - E) / (2.0 * M_PI * Es * A * e * e));
        const double b = a * sqrt(q);
        const double p0 = 3.0 * P / (2.0 * M_PI * a * b);
        const double delta = p0 * b * K / Es;
        char what[160];
        printf("info (b) B/A = %g: e = %.15f, a = %.6e m, b = %.6e m, p0 = %.6e Pa, "
               "delta = %.6e m\n",
               target, e, a, b, p0, delta);
        if (!isfinite(e) || !isfinite(a)) {
            ftt_fail("(b) B/A = %g: no eccentricity", target);
            continue;
        }
        h.a = a;
        h.b = b;
        h.p0 = p0;
        h.status = 0;
        const double u0 = displacement(&h, 0.0, 0.0, Es);
        snprintf(what, sizeof what, "(b) B/A = %g: u(0,0) by quadrature = p0 b K / E*", target);
        ftt_rel_report(what, u0, delta, 1e-10);
        double worst_A = 0.0, worst_B = 0.0;
        for (int i = 1; i <= 3; i++) {
            const double x = 0.3 * i * a, y = 0.3 * i * b;
            const double Aq = (u0 - displacement(&h, x, 0.0, Es)) / (x * x);
            const double Bq = (u0 - displacement(&h, 0.0, y, Es)) / (y * y);
            worst_A = fmax(worst_A, fabs(Aq / A - 1.0));
            worst_B = fmax(worst_B, fabs(Bq / B - 1.0));
            if (!isfinite(Aq) || !isfinite(Bq))
                worst_A = NAN;
        }
        snprintf(what, sizeof what, "(b) B/A = %g: (u(0,0) - u(x,0)) / x^2 = A, x = .3 .6 .9 a",
                 target);
        ftt_within(what, worst_A, 1e-10, NULL);
        snprintf(what, sizeof what, "(b) B/A = %g: (u(0,0) - u(0,y)) / y^2 = B, y = .3 .6 .9 b",
                 target);
        ftt_within(what, worst_B, 1e-10, NULL);
        snprintf(what, sizeof what, "(b) B/A = %g: every quadrature converged (GSL status 0)",
                 target);
        ftt_require(what, h.status == 0, NULL);
        const double C = hertz_or_nan(&g);
        snprintf(what, sizeof what, "(b) B/A = %g: C_H u(0,0)^1.5 = P = (2/3) pi a b p0", target);
        ftt_rel_report(what, C * pow(u0, 1.5), 2.0 / 3.0 * M_PI * a * b * p0, 1e-10);
        snprintf(what, sizeof what, "(b) B/A = %g: C_H = P / delta^1.5 (Kcomp, Ecomp)", target);
        ftt_rel_report(what, C, P / pow(delta, 1.5), 1e-12);
    }

    /* the two directions swapped; curvatures adding */
    {
        const ft_hertz_geometry g1 = {.wheel_radius = 0.46, .rail_profile_radius = 0.3};
        const ft_hertz_geometry g2 = {.wheel_radius = 0.3, .rail_profile_radius = 0.46};
        ftt_rel_report("(b) directions swapped: same C_H", hertz_or_nan(&g2), hertz_or_nan(&g1),
                       1e-15);
        /* 1/0.5 + 1/0.3 = 1/0.1875 across; 1/0.46 + 1/0.92 = 1/(0.92/3) along */
        const ft_hertz_geometry g3 = {.wheel_radius = 0.46, .rail_radius = 0.92,
                                      .wheel_profile_radius = 0.5, .rail_profile_radius = 0.3};
        const ft_hertz_geometry g4 = {.wheel_radius = 0.92 / 3.0, .rail_profile_radius = 0.1875};
        ftt_rel_report("(b) crowned tread and curved rail: curvatures add", hertz_or_nan(&g3),
                       hertz_or_nan(&g4), 1e-15);
    }
done:
    gsl_integration_qaws_table_free(h.table);
    gsl_integration_workspace_free(h.w_in);
    gsl_integration_workspace_free(h.w_out);
    gsl_set_error_handler(old);
}

/* ---- (c) the standard wheel on UIC60 ------------------------------------------------------- */

static void typical(void)
{
    const ft_hertz_geometry g = {.wheel_radius = 0.46, .rail_profile_radius = 0.3};
    const double C = hertz_or_nan(&g);
    const double A = 0.5 / 0.46, B = 0.5 / 0.3, Es = e_star(STEEL_E, STEEL_NU);
    const double greenwood = 4.0 / 3.0 * Es * sqrt(0.5 / sqrt(A * B));
    printf("info (c) wheel 0.46 m, flat tread, rail head 0.3 m, steel: C_H = %.6e N/m^1.5 "
           "(B/A = %.4f; Greenwood sqrt(R'R''): %.6e, %+.2f %%; default 9.3e10: %+.2f %%)\n",
           C, B / A, greenwood, 100.0 * (greenwood / C - 1.0), 100.0 * (9.3e10 / C - 1.0));
    ftt_check(C > 9e10 && C < 1e11, "(c) C_H = %.4e N/m^1.5 of the order of 1e11", C);
    ftt_rel_report("(c) against the project's default 9.3e10 (5 %)", 9.3e10, C, 0.05);
    ftt_rel_report("(c) against Greenwood's approximation (2 %)", greenwood, C, 0.02);

    /* elongated contacts: finite, falling with B/A */
    double last = C;
    const double ratios[] = {1e3, 1e6};
    for (int i = 0; i < 2; i++) {
        const ft_hertz_geometry gi = {.wheel_radius = 0.46,
                                      .rail_profile_radius = 0.46 / ratios[i]};
        const double Ci = hertz_or_nan(&gi);
        ftt_check(isfinite(Ci) && Ci > 0.0 && Ci < last, "(c) B/A = %.0e: C_H = %.4e N/m^1.5, "
                  "below the rounder contact's", ratios[i], Ci);
        last = Ci;
    }
}

/* ---- (d) bad input ------------------------------------------------------------------------- */

static void bad_input(void)
{
    const ft_hertz_geometry ok = {.wheel_radius = 0.46, .rail_profile_radius = 0.3};
    const struct {
        size_t offset;
        double value;
        const char *word; /* the message names it */
    } bad[] = {
        {offsetof(ft_hertz_geometry, wheel_radius), 0.0, "wheel_radius"},
        {offsetof(ft_hertz_geometry, wheel_radius), -0.46, "wheel_radius"},
        {offsetof(ft_hertz_geometry, wheel_radius), NAN, "wheel_radius"},
        {offsetof(ft_hertz_geometry, wheel_radius), INFINITY, "wheel_radius"},
        {offsetof(ft_hertz_geometry, rail_profile_radius), 0.0, "rail_profile_radius"},
        {offsetof(ft_hertz_geometry, rail_profile_radius), -0.3, "rail_profile_radius"},
        {offsetof(ft_hertz_geometry, rail_profile_radius), INFINITY, "rail_profile_radius"},
        {offsetof(ft_hertz_geometry, wheel_profile_radius), -0.5, "wheel_profile_radius"},
        {offsetof(ft_hertz_geometry, wheel_profile_radius), NAN, "wheel_profile_radius"},
        {offsetof(ft_hertz_geometry, rail_radius), -1.0, "rail_radius"},
        {offsetof(ft_hertz_geometry, rail_radius), INFINITY, "rail_radius"},
        {offsetof(ft_hertz_geometry, E), -2.1e11, "E must"},
        {offsetof(ft_hertz_geometry, E), INFINITY, "E must"},
        {offsetof(ft_hertz_geometry, E), NAN, "E must"},
        {offsetof(ft_hertz_geometry, poisson), -0.1, "poisson"},
        {offsetof(ft_hertz_geometry, poisson), 0.5, "poisson"},
        {offsetof(ft_hertz_geometry, poisson), NAN, "poisson"},
        {offsetof(ft_hertz_geometry, wheel_radius), 1e300, "too elongated"}, /* B/A = inf */
    };
    int all = 1;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ft_hertz_geometry g = ok;
        memcpy((char *)&g + bad[i].offset, &bad[i].value, sizeof(double));
        if (i + 1 == sizeof bad / sizeof bad[0])
            g.rail_profile_radius = 1e-10;
        char err[256] = "";
        double C = 42.0;
        const ft_status st = ft_hertz_constant(&g, &C, err, sizeof err);
        const int good = st == FT_ERR_INVALID && C == 42.0 && strstr(err, bad[i].word) != NULL;
        all &= ftt_expect(good, "(d) %s = %g refused (status %d, C_H %g): %s", bad[i].word,
                          bad[i].value, (int)st, C, err);
        if (i == 0 || i + 1 == sizeof bad / sizeof bad[0])
            printf("info (d) message: %s\n", err);
    }
    ftt_require("(d) bad radii, E, poisson, an endless contact: FT_ERR_INVALID, message", all,
                NULL);
    double C = 42.0;
    ftt_require("(d) no geometry, no result, no message buffer",
                ft_hertz_constant(NULL, &C, NULL, 0) == FT_ERR_INVALID && C == 42.0 &&
                    ft_hertz_constant(&ok, NULL, NULL, 0) == FT_ERR_INVALID, NULL);
    char err[8] = "";
    ft_hertz_geometry g = ok;
    g.poisson = 0.6;
    ftt_require("(d) a short message buffer is truncated, terminated",
                ft_hertz_constant(&g, &C, err, sizeof err) == FT_ERR_INVALID &&
                    strlen(err) == sizeof err - 1, NULL);
    g = ok;
    g.E = 0.0;
    g.poisson = 0.0;
    const double C0 = hertz_or_nan(&g);
    g.E = STEEL_E;
    g.poisson = STEEL_NU;
    ftt_require("(d) E 0 and poisson 0 mean 2.1e11 Pa and 0.3", C0 == hertz_or_nan(&g), NULL);
}

int main(void)
{
    circular();
    boussinesq();
    typical();
    bad_input();
    return ftt_summary("test_td_hertz");
}
