/* tests/moving — every point of the plan's boundary polylines (boundaries.csv) is a true change
 * of the number of real wavenumbers (issue 16, item 4).
 *
 * The count is independent of the code under test: the SI-unit moving-frame polynomial
 *   D(k) = kGA k^2 (EI k^2 - rho I W^2) + (c - m W^2)(EI k^2 + kGA - rho I W^2),  W = omega + kV
 * (Rayleigh: EI k^4 - rho I k^2 W^2 + c - m W^2, EB: rho I = 0) is expanded here in powers of
 * k L (L = (EI/c)^{1/4}, so that the coefficients are of comparable size), and its real roots are
 * the real eigenvalues of the companion matrix, from LAPACKE_dgeev (general real matrix, with
 * balancing): an eigenvalue of a real matrix from a 1 x 1 block of the real Schur form has an
 * imaginary part of exactly zero, a complex pair has |Im| of the size of the split.
 *
 * Check: at each boundary point (V, f) of maps over the whole grid (EB, Rayleigh, Timoshenko,
 * speeds up to 1.3 times the bar-wave speed, above the shear-wave and the bar-wave speed), the
 * counts at f (1 -+ d) differ, or the counts at V (1 -+ d) differ (a curve that runs along one
 * axis is crossed along the other; at Omega = 0 only the speed direction crosses the curve, as
 * the count is even in Omega). d = 1e-7: the points are double roots to ~1e-15, so a step of
 * 1e-7 is far outside their error and a double root splits by ~sqrt(1e-7) ~ 3e-4 relative, far
 * above the eigenvalues' round-off (~1e-12); it is also far below the spacing of distinct curves
 * except at their crossings, which the sampled polylines meet only by chance (none here).
 */
#include <lapacke.h>
#include <stdlib.h>

#include "mtest.h"

/* Polynomial product c = a * b (ascending coefficients). */
static void pmul(const double *a, int na, const double *b, int nb, double *c)
{
    for (int i = 0; i < na + nb - 1; i++) {
        c[i] = 0.0;
    }
    for (int i = 0; i < na; i++) {
        for (int j = 0; j < nb; j++) {
            c[i + j] += a[i] * b[j];
        }
    }
}

/* The roots x = k L of D(k) at (omega, V): eigenvalues wr + i wi of the companion matrix of D.
 * Returns their number (the degree of D), -1 if dgeev fails. */
static int companion_roots(const ft_rail *r, const ft_spring *f, double omega, double V,
                           double wr[4], double wi[4])
{
    double EI = r->E * r->second_moment, m = r->mass, c = f->stiffness;
    double rhoI = r->beam == FT_BEAM_EULER_BERNOULLI ? 0.0 : m / r->A * r->second_moment;
    double L = pow(EI / c, 0.25);
    /* in x = k L: k = x / L, W = omega + (V / L) x */
    double W[2] = {omega, V / L}, W2[3];
    pmul(W, 2, W, 2, W2);
    double K2[3] = {0.0, 0.0, 1.0 / (L * L)};
    double K4[5] = {0.0, 0.0, 0.0, 0.0, 1.0 / (L * L * L * L)};
    double fd[3] = {c - m * W2[0], -m * W2[1], -m * W2[2]};
    double K2W2[5], d[5] = {0};
    pmul(K2, 3, W2, 3, K2W2);
    if (r->beam != FT_BEAM_TIMOSHENKO) {
        for (int i = 0; i < 5; i++) {
            d[i] = EI * K4[i] - rhoI * K2W2[i] + (i < 3 ? fd[i] : 0.0);
        }
    } else {
        double kGA = r->kappa * r->G * r->A;
        double S[3] = {kGA - rhoI * W2[0], -rhoI * W2[1], EI * K2[2] - rhoI * W2[2]};
        double fS[5];
        pmul(fd, 3, S, 3, fS);
        for (int i = 0; i < 5; i++) {
            d[i] = kGA * (EI * K4[i] - rhoI * K2W2[i]) + fS[i];
        }
    }
    double scale = 0.0;
    for (int i = 0; i < 5; i++) {
        scale = fmax(scale, fabs(d[i]));
    }
    int deg = 4;
    while (deg > 0 && fabs(d[deg]) <= 1e-300 * scale) {
        deg--;
    }
    if (deg == 0) {
        return 0;
    }
    double a[16] = {0};
    /* companion matrix (row-major): first row -d[deg-1-j] / d[deg], ones below the diagonal */
    for (int j = 0; j < deg; j++) {
        a[j] = -d[deg - 1 - j] / d[deg];
    }
    for (int i = 1; i < deg; i++) {
        a[i * deg + (i - 1)] = 1.0;
    }
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', deg, a, deg, wr, wi, NULL, 1,
                                    NULL, 1);
    return info != 0 ? -1 : deg;
}

/* Number of real roots k of D(k) at (omega, V). */
static int real_root_count(const ft_rail *r, const ft_spring *f, double omega, double V)
{
    double wr[4], wi[4];
    int deg = companion_roots(r, f, omega, V, wr, wi);
    int n = 0;
    for (int i = 0; i < deg; i++) {
        n += wi[i] == 0.0;
    }
    return deg < 0 ? -1 : n;
}

/* Whether D has a triple root at (omega, V): three roots within 0.2 of their size
 * of each other. A triple root is a cusp of the boundary, where two double-root curves end
 * together (the swallowtail of the moving-frame dispersion relation): every neighbourhood of
 * it meets both counts, but the wedge between the two curves is ~h^{3/2} wide at a distance h
 * from the tip, so the steps along the axes miss it. A perturbation e of the polynomial splits
 * a triple root by ~e^{1/3}: at the cusp of the V ~ 0 sliver (Omega = 1 - 1.2e-5) the constant
 * term c - m omega^2 is 1e-5 of its parts, so the point's ~1e-11 relative error in f becomes
 * ~1e-6 of that term and the split ~1e-2 (measured 0.1 between the farthest two of the three);
 * elsewhere the cusps split by ~1e-5. The fourth root is then at several times the cluster's
 * size (3x at the sliver, where the roots sum to ~0), and a double root that is no cusp has its
 * other roots at O(1) relative distance. */
static int triple_root(const ft_rail *r, const ft_spring *f, double omega, double V)
{
    double wr[4], wi[4];
    int deg = companion_roots(r, f, omega, V, wr, wi);
    for (int i = 0; i < deg; i++) {
        int near = 0;
        double size = hypot(wr[i], wi[i]);
        for (int j = 0; j < deg; j++) {
            near += hypot(wr[j] - wr[i], wi[j] - wi[i]) <= 0.2 * size;
        }
        if (near >= 3) {
            return 1;
        }
    }
    return 0;
}

static void check_map(const char *name, const ft_rail *r, const ft_spring *f, double v_max,
                      double f_max)
{
    ft_moving_request rq;
    ft_moving_request_defaults(&rq);
    rq.n_speeds = 60;
    rq.speed_max_m_s = v_max;
    rq.n_freq = 60;
    rq.f_max_hz = f_max;
    rq.outputs = FT_MOVING_OUT_BOUNDARIES;
    ft_moving_continuous_plan *plan = NULL;
    ft_moving_continuous_result res;
    memset(&res, 0, sizeof res);
    ft_status st = ft_moving_continuous_plan_create(&plan, r, f, &rq);
    if (st == FT_OK) {
        st = ft_moving_continuous_execute(plan, &res);
    }
    if (!ftt_check(st == FT_OK && res.n_boundary > 0, "%s: boundaries (status %d, %zu points)",
                   name, (int)st, res.n_boundary)) {
        ft_moving_continuous_plan_destroy(plan);
        return;
    }
    const double d = 1e-7;
    size_t bad = 0, cusps = 0;
    for (size_t i = 0; i < res.n_boundary; i++) {
        const ft_moving_boundary_point *p = &res.boundary[i];
        double V = p->speed_m_s, om = 2.0 * FTT_PI * p->f_hz;
        int f_lo = real_root_count(r, f, om * (1.0 - d), V);
        int f_hi = real_root_count(r, f, om * (1.0 + d), V);
        int v_lo = real_root_count(r, f, om, V * (1.0 - d));
        int v_hi = real_root_count(r, f, om, V * (1.0 + d));
        int crossed = f_lo >= 0 && v_lo >= 0 && (f_lo != f_hi || v_lo != v_hi);
        if (!crossed && triple_root(r, f, om, V)) {
            cusps++;
            continue;
        }
        if (!crossed) {
            if (bad < 8) {
                printf("     %s: curve %d point V = %.9g m/s, f = %.9g Hz: counts f-/f+ %d/%d, "
                       "V-/V+ %d/%d\n", name, p->curve, V, p->f_hz, f_lo, f_hi, v_lo, v_hi);
            }
            bad++;
        }
    }
    ftt_check(bad == 0, "%s: %zu of %zu boundary points change the real-root count, %zu are "
              "cusps (triple roots; grid to %g m/s, %g Hz)", name, res.n_boundary - bad - cusps,
              res.n_boundary, cusps, v_max, f_max);
    ft_moving_continuous_result_free(&res);
    ft_moving_continuous_plan_destroy(plan);
}

int main(void)
{
    ft_spring fnd = ftt_winkler(0.0, 0.0);
    ft_rail eb = ftt_uic60e1(FT_BEAM_EULER_BERNOULLI);
    ft_rail ra = ftt_uic60e1(FT_BEAM_RAYLEIGH);
    ft_rail ti = ftt_uic60e1(FT_BEAM_TIMOSHENKO);
    ft_moving_scales sc;
    ft_moving_continuous_scales(&ti, &fnd, &sc);
    double v_top = 1.3 * sc.bar_wave_m_s;
    printf("     shear-wave speed %.6g m/s, bar-wave speed %.6g m/s, grid to %.6g m/s\n",
           sc.shear_wave_m_s, sc.bar_wave_m_s, v_top);
    check_map("EB", &eb, &fnd, v_top, 2000.0);
    check_map("Rayleigh", &ra, &fnd, v_top, 2000.0);
    check_map("Timoshenko", &ti, &fnd, v_top, 2000.0);
    /* a grid to above the second (shear) cut-on */
    check_map("Timoshenko, to 8 kHz", &ti, &fnd, v_top, 8000.0);
    /* the V_G = 0.5 case of the seed paper's Fig. 2 (a stiff foundation) */
    ft_spring stiff = ftt_winkler(0.0, 0.0);
    stiff.stiffness = ti.kappa * ti.G * ti.A * ti.A / (ti.second_moment * 0.25);
    ft_moving_scales sc2;
    ft_moving_continuous_scales(&ti, &stiff, &sc2);
    check_map("Timoshenko V_G = 0.5", &ti, &stiff, v_top,
              2.0 * sc2.omega_rad_s * sc2.V_G / (2.0 * FTT_PI));
    return ftt_summary("test_moving_boundary_counts");
}
