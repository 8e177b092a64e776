/* tests/moving — Rayleigh and Timoshenko rails on a Winkler foundation.
 *
 * References coded here in SI units (not the library's dimensionless form):
 *   D(k) = kGA k^2 (EI k^2 - rho I W^2) + (c - m W^2)(EI k^2 + kGA - rho I W^2), W = omega + k V
 * (Rayleigh: D / kGA with kGA -> infinity: EI k^4 - rho I k^2 W^2 + c - m W^2).
 *
 * Checks and tolerances:
 * - boundary points found by root finding are double roots of D: |D| and |k dD/dk| <= 1e-10 of
 *   the sum of the magnitudes of D's terms (the brief's 1e-10 relative; the root finders run to
 *   round-off, so the measured values are ~1e-15), and the number of real roots changes by two
 *   across each boundary (f (1 -+ 1e-7)); by four at V = 0 off k = 0 (the mirror pair);
 * - cut-on frequencies sqrt(c/m) and sqrt(kGA / rho I), wave speeds sqrt(kGA/m), sqrt(E/rho):
 *   1e-12 relative (closed forms, one root finder at most);
 * - the Timoshenko critical speed equals the minimum over k of the phase velocity of the lower
 *   ground-frame branch, minimised here by golden section: 1e-9 relative (golden section gives
 *   k to sqrt(eps) and the minimum value to ~eps; 1e-9 leaves room);
 * - Timoshenko and Rayleigh tend to Euler-Bernoulli as A -> lambda A (kGA -> infinity, rho I =
 *   m I / A -> 0 at fixed EI and m): the error of critical speed, boundary frequencies and the
 *   damped load-point response is O(1/lambda); the test asserts an observed order within
 *   [0.8, 1.2] per decade of lambda and an error below 1e-5 at lambda = 1e6.
 */
#include <float.h>
#include <stdlib.h>

#include "mtest.h"

typedef struct dual {
    double v, d;
} dual;

static dual dn(double v, double d)
{
    dual r = {v, d};
    return r;
}
static dual dadd(dual a, dual b) { return dn(a.v + b.v, a.d + b.d); }
static dual dsub(dual a, dual b) { return dn(a.v - b.v, a.d - b.d); }
static dual dmul(dual a, dual b) { return dn(a.v * b.v, a.v * b.d + a.d * b.v); }
static dual dsc(double s, dual a) { return dn(s * a.v, s * a.d); }

/* D(k) and dD/dk at fixed omega, V; *scale = sum of |terms|. */
static dual D_si(const ft_rail *r, const ft_spring *f, double omega, double V, double k,
                 double *scale)
{
    double EI = r->E * r->second_moment, m = r->mass, c = f->stiffness;
    double rhoI = r->beam == FT_BEAM_EULER_BERNOULLI ? 0.0 : m / r->A * r->second_moment;
    dual K = dn(k, 1.0);
    dual W = dn(omega + k * V, V);
    dual K2 = dmul(K, K), W2 = dmul(W, W);
    dual fd = dsub(dn(c, 0.0), dsc(m, W2));
    double Wv = omega + k * V;
    if (r->beam != FT_BEAM_TIMOSHENKO) {
        *scale = EI * k * k * k * k + rhoI * k * k * Wv * Wv + c + m * Wv * Wv;
        return dadd(dsub(dsc(EI, dmul(K2, K2)), dsc(rhoI, dmul(K2, W2))), fd);
    }
    double kGA = r->kappa * r->G * r->A;
    dual S = dadd(dadd(dsc(EI, K2), dn(kGA, 0.0)), dsc(-rhoI, W2));
    dual T = dsc(kGA, dmul(K2, dsub(dsc(EI, K2), dsc(rhoI, W2))));
    *scale = kGA * k * k * (EI * k * k + rhoI * Wv * Wv) +
             (c + m * Wv * Wv) * (EI * k * k + kGA + rhoI * Wv * Wv);
    return dadd(T, dmul(fd, S));
}

/* Lower ground-frame branch omega_1(k) from the quadratic in omega^2 of D(k, omega) = 0. */
static double omega_lower(const ft_rail *r, const ft_spring *f, double k)
{
    double EI = r->E * r->second_moment, m = r->mass, c = f->stiffness;
    double rhoI = m / r->A * r->second_moment, kGA = r->kappa * r->G * r->A;
    /* D = m rhoI X^2 - (kGA rhoI k^2 + m EI k^2 + m kGA + c rhoI) X
     *     + kGA EI k^4 + c EI k^2 + c kGA,  X = omega^2 */
    double a = m * rhoI;
    double b = kGA * rhoI * k * k + m * EI * k * k + m * kGA + c * rhoI;
    double c0 = kGA * EI * k * k * k * k + c * EI * k * k + c * kGA;
    double X = 2.0 * c0 / (b + sqrt(b * b - 4.0 * a * c0));
    return sqrt(X);
}

static double timoshenko_vcr(const ft_rail *r, const ft_spring *f, double k_guess)
{
    double a = 0.5 * k_guess, b = 2.0 * k_guess;
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = omega_lower(r, f, x1) / x1, f2 = omega_lower(r, f, x2) / x2;
    for (int it = 0; it < 200 && b - a > 1e-14 * b; it++) {
        if (f1 < f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = omega_lower(r, f, x1) / x1;
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = omega_lower(r, f, x2) / x2;
        }
    }
    double k = 0.5 * (a + b);
    return omega_lower(r, f, k) / k;
}

static void check_boundaries(const char *name, const ft_rail *r, const ft_spring *f,
                             const double *speeds, size_t ns)
{
    ft_moving_scales sc;
    ft_moving_continuous_scales(r, f, &sc);
    double worst = 0.0, worst_k = 0.0;
    size_t npts = 0, nflip = 0, ntested = 0;
    for (size_t i = 0; i < ns; i++) {
        ft_moving_boundary_point p[16];
        size_t n = 0;
        ft_status st = ft_moving_continuous_boundary_at_speed(r, f, speeds[i], p, 16, &n);
        if (st != FT_OK) {
            ftt_check(0, "%s: boundary at %g m/s: status %d", name, speeds[i], (int)st);
            continue;
        }
        for (size_t j = 0; j < n; j++) {
            double k = p[j].khat / sc.length_m, scale;
            dual D = D_si(r, f, 2.0 * FTT_PI * p[j].f_hz, p[j].speed_m_s, k, &scale);
            worst = fmax(worst, fabs(D.v) / scale);
            worst_k = fmax(worst_k, fabs(D.d * k) / scale);
            npts++;
            if (p[j].Omega > 1e-3 && p[j].khat != 0.0) {
                ft_moving_region_point lo, hi;
                ft_moving_continuous_classify(r, f, speeds[i], p[j].f_hz * (1.0 - 1e-7), &lo);
                ft_moving_continuous_classify(r, f, speeds[i], p[j].f_hz * (1.0 + 1e-7), &hi);
                ntested++;
                /* at V = 0, P is even in k: a double root at khat != 0 has its mirror at
                 * -khat, so two pairs merge at once */
                int want = (speeds[i] == 0.0) ? 4 : 2;
                if (abs(lo.n_propagating - hi.n_propagating) == want) {
                    nflip++;
                } else {
                    printf("     %s V = %g f = %.9g: %s -> %s\n", name, speeds[i], p[j].f_hz,
                           ft_moving_region_name(lo.region), ft_moving_region_name(hi.region));
                }
            }
        }
    }
    ftt_check(npts > 0 && worst <= 1e-10, "%s: %zu boundary points, max |D| / scale = %.3g "
              "(tol 1e-10)", name, npts, worst);
    ftt_check(npts > 0 && worst_k <= 1e-10, "%s: max |k dD/dk| / scale = %.3g (tol 1e-10)", name,
              worst_k);
    ftt_check(nflip == ntested, "%s: real-root count changes by 2 across %zu of %zu boundaries",
              name, nflip, ntested);
}

/* Observed order of convergence to EB as A -> lambda A. */
typedef struct conv {
    const char *what;
    double err[6];
} conv;

static void report_convergence(const conv *c, const double *lambda, int n)
{
    int ok = 1;
    printf("     %s: ", c->what);
    for (int i = 0; i < n; i++) {
        printf(" %.2e", c->err[i]);
    }
    printf("\n");
    for (int i = 1; i < n; i++) {
        double order = log(c->err[i - 1] / c->err[i]) / log(lambda[i] / lambda[i - 1]);
        if (!(order >= 0.8 && order <= 1.2)) {
            ok = 0;
        }
    }
    ftt_check(ok && c->err[n - 1] < 1e-5, "%s -> EB: first order in 1/lambda, error %.2e at "
              "lambda = %.0e (tol 1e-5)", c->what, c->err[n - 1], lambda[n - 1]);
}

int main(void)
{
    ft_spring fnd = ftt_winkler(0.0, 0.0);
    ft_rail ry = ftt_uic60e1(FT_BEAM_RAYLEIGH);
    ft_rail tm = ftt_uic60e1(FT_BEAM_TIMOSHENKO);
    double m = tm.mass, c = fnd.stiffness;
    double rhoI = m / tm.A * tm.second_moment, kGA = tm.kappa * tm.G * tm.A;

    /* 1. cut-on frequencies and wave speeds */
    ft_moving_cut_on co[8];
    size_t nco = 0;
    ft_moving_continuous_cut_on(&tm, &fnd, co, 8, &nco);
    int have_f = 0, have_s = 0;
    for (size_t i = 0; i < nco; i++) {
        if (co[i].kind == FT_MOVING_CUT_ON_FOUNDATION) {
            have_f = ftt_close("Timoshenko cut-on sqrt(c/m)/(2 pi)", co[i].f_hz,
                               sqrt(c / m) / (2.0 * FTT_PI), 1e-12, 0.0);
        } else if (co[i].kind == FT_MOVING_CUT_ON_SHEAR) {
            have_s = ftt_close("Timoshenko second cut-on sqrt(kGA/rho I)/(2 pi)", co[i].f_hz,
                               sqrt(kGA / rhoI) / (2.0 * FTT_PI), 1e-12, 0.0);
            ft_moving_scales sc;
            ft_moving_continuous_scales(&tm, &fnd, &sc);
            ftt_close("second cut-on Omega = V_G = sqrt(kGA A / (I c))", co[i].Omega,
                      sqrt(kGA * tm.A / (tm.second_moment * c)), 1e-12, 0.0);
            ftt_close("scales V_G", sc.V_G, sqrt(kGA * tm.A / (tm.second_moment * c)), 1e-14, 0.0);
        }
    }
    ftt_check(have_f && have_s, "Timoshenko: foundation and shear cut-on found (%zu cut-ons)",
              nco);
    ft_moving_continuous_cut_on(&ry, &fnd, co, 8, &nco);
    for (size_t i = 0; i < nco; i++) {
        if (co[i].kind == FT_MOVING_CUT_ON_FOUNDATION) {
            ftt_close("Rayleigh cut-on sqrt(c/m)/(2 pi)", co[i].f_hz, sqrt(c / m) / (2.0 * FTT_PI),
                      1e-12, 0.0);
        } else if (co[i].kind == FT_MOVING_CUT_ON_STATIONARY) {
            /* rotary inertia bends the branch down near k = 0: minimum of
             * (u^2 + 1)/(1 + eps u) at eps u^2 + 2 u - eps = 0, u = khat^2 */
            ft_moving_scales sc;
            ft_moving_continuous_scales(&ry, &fnd, &sc);
            double e = sc.rotary, u = e / (1.0 + sqrt(1.0 + e * e));
            ftt_close("Rayleigh dispersion minimum below cut-on (Omega)", co[i].Omega,
                      sqrt((u * u + 1.0) / (1.0 + e * u)), 1e-12, 0.0);
        }
    }
    {
        ft_moving_critical_speed cs[8];
        size_t n = 0;
        ft_moving_continuous_critical_speeds(&tm, &fnd, cs, 8, &n);
        int seen = 0;
        for (size_t i = 0; i < n; i++) {
            if (cs[i].kind == FT_MOVING_CRITICAL_SHEAR_WAVE) {
                seen |= 1;
                ftt_close("shear wave speed sqrt(kGA/m)", cs[i].speed_m_s, sqrt(kGA / m), 1e-12,
                          0.0);
            } else if (cs[i].kind == FT_MOVING_CRITICAL_BAR_WAVE) {
                seen |= 2;
                ftt_close("bar wave speed sqrt(E/rho)", cs[i].speed_m_s, sqrt(tm.E * tm.A / m),
                          1e-12, 0.0);
            } else if (cs[i].kind == FT_MOVING_CRITICAL_LOWER_MIN) {
                seen |= 4;
                double want = timoshenko_vcr(&tm, &fnd, 1.0 / pow(tm.E * tm.second_moment / c, 0.25));
                ftt_close("Timoshenko critical speed = min phase velocity (golden section here)",
                          cs[i].speed_m_s, want, 1e-9, 0.0);
            }
            printf("     Timoshenko critical speed %s: %.6f m/s (V0 = %.6f)\n",
                   ft_moving_critical_kind_name(cs[i].kind), cs[i].speed_m_s, cs[i].V0);
        }
        ftt_check(seen == 7, "Timoshenko critical speeds: lower minimum, shear and bar wave");
    }

    /* 2. boundaries are double roots */
    const double speeds[] = {0.0, 50.0, 120.0, 250.0, 400.0, 600.0, 700.0, 720.0, 800.0,
                             1000.0, 1500.0, 2000.0, 2100.0, 2500.0, 4000.0};
    size_t ns = sizeof speeds / sizeof speeds[0];
    check_boundaries("Rayleigh", &ry, &fnd, speeds, ns);
    check_boundaries("Timoshenko", &tm, &fnd, speeds, ns);
    /* the seed paper's Fig. 2 case V_G = 0.5: the shear cut-on below the foundation cut-on */
    {
        ft_rail t2 = tm;
        ft_spring f2 = fnd;
        f2.stiffness = kGA * tm.A / (tm.second_moment * 0.25);
        ft_moving_scales sc;
        ft_moving_continuous_scales(&t2, &f2, &sc);
        ftt_close("V_G = 0.5 variant", sc.V_G, 0.5, 1e-12, 0.0);
        double sp[40];
        for (int i = 0; i < 40; i++) {
            sp[i] = sc.speed_m_s * 0.1 * (i + 0.5);
        }
        check_boundaries("Timoshenko V_G = 0.5", &t2, &f2, sp, 40);
    }

    /* 3. convergence to Euler-Bernoulli */
    {
        const double lambda[] = {1e1, 1e2, 1e3, 1e4, 1e5, 1e6};
        const int nl = 6;
        ft_rail eb = ftt_uic60e1(FT_BEAM_EULER_BERNOULLI);
        ft_spring fd = ftt_winkler(0.2, 0.0);
        ft_moving_scales sc;
        ft_moving_continuous_scales(&eb, &fnd, &sc);
        double Vcr = sc.speed_m_s;
        double xi0 = 0.0;
        double complex w_eb;
        ft_moving_continuous_response(&eb, &fd, 0.6 * Vcr, 200.0, 1.0, &xi0, 1, &w_eb);
        ft_moving_boundary_point b_eb[2][8];
        size_t nb_eb[2];
        ft_moving_continuous_boundary_at_speed(&eb, &fnd, 0.5 * Vcr, b_eb[0], 8, &nb_eb[0]);
        ft_moving_continuous_boundary_at_speed(&eb, &fnd, 1.5 * Vcr, b_eb[1], 8, &nb_eb[1]);
        for (int theory = 0; theory < 2; theory++) {
            conv cv[4] = {{"critical speed", {0}}, {"boundary f at V0 = 0.5", {0}},
                          {"boundary f at V0 = 1.5", {0}}, {"damped w(0) at 0.6 V_cr, 200 Hz", {0}}};
            const char *tn = theory == 0 ? "Rayleigh" : "Timoshenko";
            for (int i = 0; i < nl; i++) {
                ft_rail r = ftt_uic60e1(theory == 0 ? FT_BEAM_RAYLEIGH : FT_BEAM_TIMOSHENKO);
                r.A *= lambda[i];
                ft_moving_critical_speed cs[8];
                size_t n = 0;
                ft_moving_continuous_critical_speeds(&r, &fnd, cs, 8, &n);
                cv[0].err[i] = INFINITY;
                for (size_t j = 0; j < n; j++) {
                    if (cs[j].kind == FT_MOVING_CRITICAL_LOWER_MIN) {
                        cv[0].err[i] = fabs(cs[j].speed_m_s - Vcr) / Vcr;
                    }
                }
                for (int q = 0; q < 2; q++) {
                    ft_moving_boundary_point b[8];
                    size_t nb = 0;
                    ft_moving_continuous_boundary_at_speed(&r, &fnd, (q ? 1.5 : 0.5) * Vcr, b, 8,
                                                           &nb);
                    /* the lower branch's boundary: the one nearest the EB value */
                    double best = INFINITY;
                    for (size_t j = 0; j < nb; j++) {
                        best = fmin(best, fabs(b[j].f_hz - b_eb[q][0].f_hz) / b_eb[q][0].f_hz);
                    }
                    cv[1 + q].err[i] = best;
                }
                double complex w;
                ft_moving_continuous_response(&r, &fd, 0.6 * Vcr, 200.0, 1.0, &xi0, 1, &w);
                cv[3].err[i] = cabs(w - w_eb) / cabs(w_eb);
            }
            printf("     %s, lambda = 1e1 .. 1e6:\n", tn);
            for (int j = 0; j < 4; j++) {
                char what[96];
                snprintf(what, sizeof what, "%s %s", tn, cv[j].what);
                cv[j].what = what;
                report_convergence(&cv[j], lambda, nl);
            }
        }
    }
    return ftt_summary("test_moving_timoshenko");
}
