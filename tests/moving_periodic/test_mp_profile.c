/* tests/moving_periodic — the deflection line of the periodic track under a moving load
 * (x_response_m; docs/theory-moving-periodic.md, section 9): w(xi) at xi = x - V t from the
 * load, at the instant the load is above a support and at mid-span.
 *
 * (1) xi = 0 against the load-point amplitude of a plan without response positions (x_exact
 *     only): the same formula on two code paths (the profile plan's quadrature is driven by its
 *     other components and tapers them differently). Both at rel_tol 1e-12: tolerance 2e-11 of
 *     |W_0| (each value carries at most rel_tol |W_0| of estimated error; the GK estimate is
 *     pessimistic). Timoshenko classic track, causal damping, 160 km/h, f = 0 and 300 Hz.
 * (2) V = 0, f = 0: the static deflection line against the receptance module (Richardson
 *     extrapolation (4 a(0.1 Hz) - a(0.2 Hz)) / 3 of ft_receptance_eval, error O(f^4), as in
 *     test_mp_vzero), load above a support and at mid-span, |xi| <= 3 m: 1e-8 of the
 *     load-point value (quadrature asked for 1e-10; the lattice sums are good to ~1e-11).
 * (3) A nearly continuous track (pads to ground, K = c d, c = 2e8 N/m^2, loss 0.25; Euler-
 *     Bernoulli rail) against the continuous module's profile ft_moving_continuous_response_loss
 *     at 50 m/s (causal damping): the largest difference over |xi| <= 4 m, relative to the
 *     load-point value, must fall with d with order >= 3.5 between d = 0.15 and 0.075 m (the
 *     load point's order is 4 for Euler-Bernoulli rails: test_mp_continuous) and be below 1e-4
 *     at d = 0.075 m.
 * (4) The time domain (src/timedomain, the crosscheck's set-up: a 120 m track of the classic
 *     cell, 20 elements per bending wavelength, the loss factors of pad and ballast as viscous
 *     dampers at 100 Hz) under a unit constant force moving at 100 and 200 km/h, the rail
 *     deflection at fixed points recorded at the step the load stands above a support and at
 *     mid-span, against this profile of the same viscous cell: 1 % of the load-point deflection
 *     over |xi| <= 3 m. The crosscheck's load-point check (b) reaches ~0.1 %; the profile adds
 *     the rail's own loss factor (hysteretic here, a viscous damper at 100 Hz there, a few
 *     1e-3 of the deflection) and the element's interpolation between nodes (~1e-3).
 * Light variant (FT_TEST_LIGHT=1, sanitizers): (1) at 0 Hz only, (3) the two finest spacings,
 * (4) at 100 km/h only; the same bounds.
 */
#include "mptest.h"

#include "floqtrack/moving_load.h"
#include "floqtrack/receptance.h"
#include "floqtrack/time_domain.h"

enum { NXI = 13 };

/* xi = -3 .. 3 m in 0.5 m steps */
static double xi_of(int j) { return -3.0 + 0.5 * j; }

/* A plan whose exact components are the profile at NXI offsets for each of the n_load load
 * positions xl (index il * NXI + j). */
static ft_moving_periodic_plan *profile_plan(const ft_cell *c, ft_moving_periodic_request rq,
                                             const double *xl, size_t n_load, double *xe,
                                             double *xr)
{
    for (size_t il = 0; il < n_load; il++)
        for (int j = 0; j < NXI; j++) {
            xe[il * NXI + (size_t)j] = xl[il];
            xr[il * NXI + (size_t)j] = xl[il] + xi_of(j);
        }
    rq.x_exact_m = xe;
    rq.x_response_m = xr;
    rq.n_exact = n_load * NXI;
    return mpt_plan(c, &rq);
}

static void eval_checked(ft_moving_periodic_plan *p, double V, double f, double complex *ex)
{
    ft_moving_periodic_point pt;
    mpt_eval(p, V, f, NULL, NULL, ex, &pt);
    ftt_check(pt.converged, "quadrature converged at V %g f %g (%zu evaluations)", V, f, pt.n_eval);
}

/* (1) */
static void test_xi_zero(void)
{
    ft_support s = mpt_support();
    ft_cell c = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_CLASSIC);
    const double V = 160.0 / 3.6, fs[2] = {0.0, 300.0};
    const double xl[2] = {0.0, 0.3};
    ft_moving_periodic_request rq = mpt_request(&V, 1, fs, 2);
    rq.loss_model = FT_MOVING_LOSS_CAUSAL;
    rq.rel_tol = 1e-12;
    double xe[2 * NXI], xr[2 * NXI];
    ft_moving_periodic_plan *pp = profile_plan(&c, rq, xl, 2, xe, xr);
    rq.x_exact_m = xl;
    rq.n_exact = 2;
    ft_moving_periodic_plan *pl = mpt_plan(&c, &rq);
    for (int k = 0; k < (ftt_light() ? 1 : 2); k++) {
        double complex prof[2 * NXI], lp[2];
        eval_checked(pp, V, fs[k], prof);
        eval_checked(pl, V, fs[k], lp);
        for (int il = 0; il < 2; il++) {
            char what[96];
            snprintf(what, sizeof what, "(1) xi = 0, load at %.1f m, %g Hz", xl[il], fs[k]);
            ftt_close_c(what, prof[il * NXI + NXI / 2], lp[il], 2e-11, 0.0);
        }
    }
    ft_moving_periodic_plan_destroy(pp);
    ft_moving_periodic_plan_destroy(pl);
    ft_cell_free(&c);
}

static double complex receptance(const ft_cell *c, double xl, double xr, double f_hz)
{
    ft_receptance_plan *rp = NULL;
    double complex a;
    if (ft_receptance_plan_create(&rp, c, &xl, 1, &xr, 1, 2000.0) != FT_OK
        || ft_receptance_eval(rp, 2.0 * FTT_PI * f_hz, 0, &a) != FT_OK) {
        fprintf(stderr, "receptance failed\n");
        exit(2);
    }
    ft_receptance_plan_destroy(rp);
    return a;
}

/* (2) */
static void test_static_line(void)
{
    ft_support s = mpt_support();
    ft_cell c = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_CLASSIC);
    const double V = 0.0, f = 0.0, xl[2] = {0.0, 0.3};
    ft_moving_periodic_request rq = mpt_request(&V, 1, &f, 1);
    rq.rel_tol = 1e-10;
    double xe[2 * NXI], xr[2 * NXI];
    ft_moving_periodic_plan *pp = profile_plan(&c, rq, xl, 2, xe, xr);
    double complex prof[2 * NXI];
    eval_checked(pp, V, f, prof);
    double worst = 0.0;
    for (int il = 0; il < 2; il++) {
        const double complex w0 = prof[il * NXI + NXI / 2];
        for (int j = 0; j < NXI; j++) {
            const double x = xl[il], y = xl[il] + xi_of(j);
            const double complex ref = (4.0 * receptance(&c, x, y, 0.1)
                                        - receptance(&c, x, y, 0.2)) / 3.0;
            worst = fmax(worst, cabs(prof[il * NXI + j] - ref) / cabs(w0));
        }
    }
    ftt_within("(2) V = 0: the static deflection line vs the receptance", worst, 1e-8,
               "support and mid-span, |xi| <= 3 m");
    ft_moving_periodic_plan_destroy(pp);
    ft_cell_free(&c);
}

static ft_cell pad_cell(double d)
{
    /* pads straight to the ground: no sleeper, no ballast */
    const ft_rail r = ftt_uic60(FT_BEAM_EULER_BERNOULLI);
    const ft_support s = {.kind = FT_SUPPORT_ELASTIC, .pad = {2e8 * d, 0.25, 0.0}};
    ft_layout L = mpt_layout(FT_LAYOUT_CLASSIC, 0.0, 0.0);
    L.spacing = d;
    return ftt_cell_or_exit(&r, &s, NULL, &L);
}

/* (3) */
static void test_continuous_limit(void)
{
    const double V = 50.0, f = 0.0, ds[3] = {0.3, 0.15, 0.075};
    ft_rail r = ftt_uic60(FT_BEAM_EULER_BERNOULLI);
    const ft_spring fnd = {2e8, 0.25, 0.0};
    double xi[NXI];
    for (int j = 0; j < NXI; j++)
        xi[j] = 4.0 / 3.0 * xi_of(j);
    double complex ref[NXI];
    if (ft_moving_continuous_response_loss(&r, &fnd, FT_MOVING_LOSS_CAUSAL, V, f, 1.0, xi, NXI,
                                           ref) != FT_OK) {
        fprintf(stderr, "continuous response failed\n");
        exit(2);
    }
    double err[3] = {INFINITY, INFINITY, INFINITY};
    for (int id = ftt_light() ? 1 : 0; id < 3; id++) {
        ft_cell c = pad_cell(ds[id]);
        ft_moving_periodic_request rq = mpt_request(&V, 1, &f, 1);
        rq.loss_model = FT_MOVING_LOSS_CAUSAL;
        rq.rel_tol = 1e-11;
        double xe[NXI], xr[NXI];
        for (int j = 0; j < NXI; j++) {
            xe[j] = 0.0;
            xr[j] = xi[j];
        }
        rq.x_exact_m = xe;
        rq.x_response_m = xr;
        rq.n_exact = NXI;
        ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
        double complex w[NXI];
        eval_checked(p, V, f, w);
        err[id] = 0.0;
        for (int j = 0; j < NXI; j++)
            err[id] = fmax(err[id], cabs(w[j] - ref[j]) / cabs(ref[NXI / 2]));
        printf("(3) d = %.3f m: largest difference from the continuous profile %.3e\n", ds[id],
               err[id]);
        ft_moving_periodic_plan_destroy(p);
        ft_cell_free(&c);
    }
    const double order = log(err[1] / err[2]) / log(2.0);
    printf("(3) observed orders %.2f, %.2f\n", log(err[0] / err[1]) / log(2.0), order);
    ftt_check(err[2] < err[1] && (ftt_light() || err[1] < err[0]) && order >= 3.5,
              "(3) the profile converges to the continuous one with order %.2f >= 3.5", order);
    ftt_le("(3) difference at d = 0.075 m", err[2], 1e-4);
}

static void viscous(ft_spring *s, double w)
{
    s->damping += s->loss_factor * s->stiffness / w;
    s->loss_factor = 0.0;
}

/* (4) */
static void test_time_domain(void)
{
    ft_support s = ftt_chain();
    viscous(&s.pad, 2.0 * FTT_PI * 100.0);
    viscous(&s.ballast, 2.0 * FTT_PI * 100.0);
    ft_rail r = ftt_uic60(FT_BEAM_TIMOSHENKO);
    ft_layout L;
    memset(&L, 0, sizeof L);
    L.kind = FT_LAYOUT_CLASSIC;
    L.spacing = 0.6;
    ft_cell c = ftt_cell_or_exit(&r, &s, NULL, &L);
    const double P = c.period;
    ft_time_domain_request tq;
    memset(&tq, 0, sizeof tq);
    tq.vehicle = (ft_time_domain_vehicle)FTT_WHEEL;
    tq.track_length = 120.0;
    tq.f_max_hz = 2000.0;
    tq.elements_per_wavelength = 20;
    ft_time_domain_plan *tp = NULL;
    if (ft_time_domain_plan_create(&tp, &c, &tq) != FT_OK) {
        fprintf(stderr, "time-domain plan: %s\n", ft_time_domain_errmsg(tp));
        exit(2);
    }
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(tp, &info);
    const double kmh[2] = {100.0, 200.0}, xl[2] = {0.0, 0.5 * P};
    const double xc = P * floor(0.5 * info.track_length / P); /* a support near the middle */
    for (int iv = 0; iv < (ftt_light() ? 1 : 2); iv++) {
        const double V = kmh[iv] / 3.6, f = 0.0;
        ft_moving_periodic_request rq = mpt_request(&V, 1, &f, 1);
        rq.loss_model = FT_MOVING_LOSS_CAUSAL;
        rq.rel_tol = 1e-9;
        double xe[2 * NXI], xr[2 * NXI];
        ft_moving_periodic_plan *pp = profile_plan(&c, rq, xl, 2, xe, xr);
        double complex prof[2 * NXI];
        eval_checked(pp, V, f, prof);
        ft_moving_periodic_plan_destroy(pp);
        /* the load reaches xc at step k1 and xc + P/2 at step k2: dt = P / (2 V n) */
        const double run_in = fmax(4.0 * P, 0.2 * V);
        const size_t n_half = (size_t)ceil(0.5 * P / (V * info.dt_s));
        const double dt = 0.5 * P / (V * (double)n_half);
        const size_t k1 = (size_t)ceil(run_in / (V * dt));
        const size_t k2 = k1 + n_half;
        double xrs[2 * NXI];
        for (int il = 0; il < 2; il++)
            for (int j = 0; j < NXI; j++)
                xrs[il * NXI + j] = xc + xl[il] + xi_of(j);
        double *wr = malloc((k2 + 1) * 2 * NXI * sizeof *wr);
        const ft_time_domain_force_request fq = {.x_force = xc - V * dt * (double)k1,
                                                 .speed_m_s = V, .force_n = 1.0,
                                                 .x_response = xrs, .n_response = 2 * NXI,
                                                 .dt_s = dt, .n_steps = k2,
                                                 .omega_ref = 2.0 * FTT_PI * 100.0};
        if (!wr || ft_time_domain_force_run(tp, &fq, NULL, wr) != FT_OK) {
            fprintf(stderr, "time-domain run: %s\n", ft_time_domain_errmsg(tp));
            exit(2);
        }
        double worst = 0.0;
        for (int il = 0; il < 2; il++) {
            const size_t k = il == 0 ? k1 : k2;
            const double w0 = creal(prof[il * NXI + NXI / 2]);
            for (int j = 0; j < NXI; j++) {
                const double td = wr[k * 2 * NXI + (size_t)(il * NXI + j)];
                const double e = fabs(td - creal(prof[il * NXI + j])) / fabs(w0);
                worst = fmax(worst, e);
                if (j % 3 == 0)
                    printf("(4) %g km/h load at %.1f m, xi %+.1f m: time domain %.6e, periodic "
                           "%.6e%+.1ei (%.2e)\n", kmh[iv], xl[il], xi_of(j), td,
                           creal(prof[il * NXI + j]), cimag(prof[il * NXI + j]), e);
            }
        }
        char what[96];
        snprintf(what, sizeof what, "(4) %g km/h: the profile vs the time domain", kmh[iv]);
        ftt_within(what, worst, 1e-2, "support and mid-span, |xi| <= 3 m, of w(0)");
        free(wr);
    }
    ft_time_domain_plan_destroy(tp);
    ft_cell_free(&c);
}

int main(void)
{
    test_xi_zero();
    test_static_line();
    test_continuous_limit();
    test_time_domain();
    return ftt_summary("test_mp_profile");
}
