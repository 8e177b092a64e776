/* tests/moving — Euler-Bernoulli rail on a Winkler foundation: closed forms coded here.
 *
 * - the parametric boundary (V0(khat), Omega(khat)) is a double root of
 *   P = khat^4 + 1 - (Omega + sqrt(2) V0 khat)^2: |P|, |dP/dk| <= 1e-12 of the size of their
 *   terms (round-off of a handful of operations on O(1..khat^6) numbers);
 * - the traced boundary at a speed (root finding) equals the parametric curve inverted here by
 *   bisection: 1e-12 relative (both sides are at round-off; the bisection is run to 1e-15);
 * - critical speed (4 c EI / m^2)^(1/4) and cut-on sqrt(c/m): 1e-12 relative (the library's
 *   values come from a root finder; a stationary value is second-order insensitive to it);
 * - the dimensionless map of (V, f) to (V0, Omega): 1e-14 (a few roundings);
 * - region labels at points well inside each of the three regions of the quarter plane.
 */
#include <float.h>
#include <stdlib.h>

#include "mtest.h"

static double eb_P(double k, double V0, double Om)
{
    double y = Om + sqrt(2.0) * V0 * k;
    return k * k * k * k + 1.0 - y * y;
}

static double eb_Pk(double k, double V0, double Om)
{
    double s = sqrt(2.0) * V0;
    return 4.0 * k * k * k - 2.0 * s * (Om + s * k);
}

/* The boundary Omega >= 0 at V0: q solves sqrt(2) q^3 / sqrt(1 + q^4) = V0 (increasing in q);
 * q < 1: Omega = (1 - q^4)/sqrt(1 + q^4); q > 1: the mirrored curve (q^4 - 1)/sqrt(1 + q^4). */
static double eb_boundary_omega(double V0)
{
    double lo = 0.0, hi = 1.0;
    while (sqrt(2.0) * hi * hi * hi / sqrt(1.0 + hi * hi * hi * hi) < V0) {
        hi *= 2.0;
    }
    for (int it = 0; it < 400 && hi - lo > 1e-16 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        double v = sqrt(2.0) * mid * mid * mid / sqrt(1.0 + mid * mid * mid * mid);
        if (v < V0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    double q = 0.5 * (lo + hi);
    double q4 = q * q * q * q;
    return fabs(1.0 - q4) / sqrt(1.0 + q4);
}

int main(void)
{
    ft_rail rail = ftt_uic60e1(FT_BEAM_EULER_BERNOULLI);
    ft_spring fnd = ftt_winkler(0.0, 0.0);
    double EI = rail.E * rail.second_moment, m = rail.mass, c = fnd.stiffness;
    double Vcr = pow(4.0 * c * EI / (m * m), 0.25);
    double omega_c = sqrt(c / m);

    /* 1. parametric form is a double root */
    double worst_P = 0.0, worst_Pk = 0.0;
    for (int i = -2000; i <= 2000; i++) {
        double k = 10.0 * i / 2000.0;
        double V0, Om;
        ft_moving_eb_boundary_point(k, &V0, &Om);
        double s = sqrt(2.0) * V0, y = Om + s * k;
        double scale = k * k * k * k + 1.0 + y * y;
        double scale_k = 4.0 * fabs(k * k * k) + 2.0 * s * (fabs(Om) + s * fabs(k)) + 1.0;
        worst_P = fmax(worst_P, fabs(eb_P(k, V0, Om)) / scale);
        worst_Pk = fmax(worst_Pk, fabs(eb_Pk(k, V0, Om)) / scale_k);
    }
    ftt_check(worst_P <= 1e-12, "EB parametric boundary: max |P| / scale = %.3g (tol 1e-12)",
              worst_P);
    ftt_check(worst_Pk <= 1e-12, "EB parametric boundary: max |dP/dk| / scale = %.3g (tol 1e-12)",
              worst_Pk);
    {
        double V0, Om;
        ft_moving_eb_boundary_point(0.0, &V0, &Om);
        ftt_check(V0 == 0.0 && Om == 1.0,
                  "EB parametric at khat = 0 is the cut-on (0, 1): (%g, %g)", V0, Om);
        ft_moving_eb_boundary_point(1.0, &V0, &Om);
        ftt_close("EB parametric at khat = 1: V0", V0, 1.0, 1e-15, 0.0);
        ftt_close("EB parametric at khat = 1: Omega", Om, 0.0, 0.0, 1e-16);
    }

    /* 2. traced boundary at speeds vs the parametric curve */
    double worst_b = 0.0;
    int count_ok = 1;
    for (int i = 1; i <= 60; i++) {
        double V0 = 0.05 * i;
        if (fabs(V0 - 1.0) < 1e-9) {
            continue;
        }
        ft_moving_boundary_point pts[8];
        size_t n = 0;
        ft_status st = ft_moving_continuous_boundary_at_speed(&rail, &fnd, V0 * Vcr, pts, 8, &n);
        if (st != FT_OK || n != 1) {
            count_ok = 0;
            printf("     V0 = %g: status %d, %zu boundary points\n", V0, (int)st, n);
            continue;
        }
        double want = eb_boundary_omega(V0);
        worst_b = fmax(worst_b, fabs(pts[0].Omega - want) / fmax(want, 1e-300));
        double f_want = want * omega_c / (2.0 * FTT_PI);
        worst_b = fmax(worst_b, fabs(pts[0].f_hz - f_want) / f_want);
        worst_b = fmax(worst_b, fabs(pts[0].V0 - V0) / V0);
    }
    ftt_check(count_ok, "EB: exactly one boundary frequency per speed (V0 != 1)");
    ftt_check(worst_b <= 1e-12, "EB traced boundary vs parametric: max rel err %.3g (tol 1e-12)",
              worst_b);

    /* 3. critical speed and cut-on */
    ft_moving_critical_speed cs[8];
    size_t ncs = 0;
    ft_status st = ft_moving_continuous_critical_speeds(&rail, &fnd, cs, 8, &ncs);
    ftt_check(st == FT_OK && ncs == 1 && cs[0].kind == FT_MOVING_CRITICAL_LOWER_MIN,
              "EB: one critical speed, kind %s", ncs ? ft_moving_critical_kind_name(cs[0].kind)
                                                      : "none");
    if (ncs >= 1) {
        ftt_close("EB critical speed (4 c EI/m^2)^(1/4), m/s", cs[0].speed_m_s, Vcr, 1e-12, 0.0);
        ftt_close("EB critical speed V0", cs[0].V0, 1.0, 1e-12, 0.0);
        ftt_close("EB critical speed: resonant khat", cs[0].khat, 1.0, 1e-7, 0.0);
    }
    ft_moving_cut_on co[8];
    size_t nco = 0;
    st = ft_moving_continuous_cut_on(&rail, &fnd, co, 8, &nco);
    ftt_check(st == FT_OK && nco == 1 && co[0].kind == FT_MOVING_CUT_ON_FOUNDATION,
              "EB: one cut-on frequency (%zu)", nco);
    if (nco >= 1) {
        ftt_close("EB cut-on sqrt(c/m)/(2 pi), Hz", co[0].f_hz, omega_c / (2.0 * FTT_PI), 1e-12,
                  0.0);
        ftt_close("EB cut-on Omega", co[0].Omega, 1.0, 1e-12, 0.0);
    }
    ft_moving_scales sc;
    st = ft_moving_continuous_scales(&rail, &fnd, &sc);
    ftt_check(st == FT_OK, "scales");
    ftt_close("scale V_cr", sc.speed_m_s, Vcr, 1e-14, 0.0);
    ftt_close("scale length (EI/c)^(1/4)", sc.length_m, pow(EI / c, 0.25), 1e-14, 0.0);
    ftt_close("scale omega sqrt(c/m)", sc.omega_rad_s, omega_c, 1e-14, 0.0);
    double beta0 = pow(c / (4.0 * EI), 0.25);
    ftt_close("static deflection 1/(8 EI beta^3)", sc.static_deflection_m_per_n,
              1.0 / (8.0 * EI * beta0 * beta0 * beta0), 1e-14, 0.0);

    /* 4. region labels and the dimensionless map */
    struct {
        double V0, Om;
        int region;
    } cases[] = {
        {0.0, 0.0, 0},   {0.5, 0.1, 0},   {0.9, 0.05, 0},  {0.5, 2.0, 11}, {0.0, 1.5, 11},
        {2.0, 0.5, 22},  {1.2, 0.1, 22},  {2.0, 2.5, 11},  {3.0, 3.0, 22}, {3.0, 6.0, 11},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ft_moving_region_point p;
        double V = cases[i].V0 * Vcr, f = cases[i].Om * omega_c / (2.0 * FTT_PI);
        st = ft_moving_continuous_classify(&rail, &fnd, V, f, &p);
        ftt_check(st == FT_OK && p.region == cases[i].region &&
                     p.n_propagating == p.n_ahead + p.n_behind,
                  "EB region at V0 = %.2f, Omega = %.2f: %s (want %s), %d propagating",
                  cases[i].V0, cases[i].Om, ft_moving_region_name(p.region),
                  ft_moving_region_name(cases[i].region), p.n_propagating);
        if (i == 3) {
            ftt_close("classify V0", p.V0, cases[i].V0, 1e-14, 0.0);
            ftt_close("classify Omega", p.Omega, cases[i].Om, 1e-14, 0.0);
        }
    }
    /* the EB roots at V = 0 are the fourth roots of Omega^2 - 1 (in khat) */
    {
        double complex k[4];
        size_t n = 0;
        double Om = 1.7;
        st = ft_moving_continuous_roots(&rail, &fnd, 0.0, Om * omega_c / (2.0 * FTT_PI), 1, k, &n);
        double kr = pow(Om * Om - 1.0, 0.25) / sc.length_m;
        ftt_check(st == FT_OK && n == 4 && cimag(k[0]) == 0.0 && cimag(k[1]) == 0.0,
                  "EB roots at V = 0 above cut-on: two real");
        ftt_close("EB real root -k", creal(k[0]), -kr, 1e-13, 0.0);
        ftt_close("EB real root +k", creal(k[1]), kr, 1e-13, 0.0);
        ftt_close("EB imaginary root", fabs(cimag(k[2])), kr, 1e-13, 0.0);
    }
    ftt_check(strcmp(ft_moving_region_name(13), "A1B3") == 0 &&
                 strcmp(ft_moving_region_name(-1), "invalid") == 0 &&
                 strcmp(ft_moving_region_name(5), "invalid") == 0,
              "region names");
    return ftt_summary("test_moving_eb");
}
