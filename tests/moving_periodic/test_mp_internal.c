/* tests/moving_periodic — the module's building blocks and its API contract.
 *
 * - Lattice sums G''(delta) = (1/P) sum_{m not in E} H(k_m) e^{-i k_m delta}: the automatic
 *   choice against the plain harmonic sum (2 x 10^4 harmonics: its truncation error is
 *   ~1/(3 EI (2 pi 2e4 / P)^3) ~ 1e-23 m/N, negligible) for an Euler-Bernoulli rail over
 *   omega = 0 .. 3e4 rad/s, k in [-30, 30] 1/m, delta in (-P, P): 1e-10 of |G''(0)| (measured
 *   1.3e-11; the closed form loses digits next to a near-resonant harmonic, ~1/eta_rail). For
 *   Rayleigh and Timoshenko rails the plain sum converges too slowly (1/k^2) to serve; there the
 *   two independent evaluations (closed-form geometric series, reference poles + explicit
 *   harmonics) are compared where both apply (omega >= 1500 rad/s): 1e-9 (measured 2.8e-10).
 * - The tail (F / 2 pi) Int_{|k| > K} H(k, Omega + k V) dk against GSL qagiu: 1e-10.
 * - Request validation: every invalid field is refused with FT_ERR_INVALID (or
 *   FT_ERR_UNSUPPORTED for a speed above 0.9 of the rail's lowest wave speed) and a message;
 *   plan_create refuses the same requests and leaves *plan NULL.
 * - execute and eval agree bit for bit; the result layout (speed-major points, harmonics,
 *   histories, exact values) is as documented.
 * - Resonances (and the names of their kinds): the pinned-pinned speeds V = P |f_pp - f| / n in the grid's range, ascending,
 *   with the sign of the comb order; a speed peak found by execute over 100..800 m/s, refined
 *   by Brent's method inside its bracket and not below the grid maximum.
 */
#include "mptest.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "moving/periodic.h"

static void test_lattice(void)
{
    const ft_support s = mpt_support();
    for (int b = 0; b < 3; b++) {
        ft_cell c = mpt_cell((ft_beam_theory)b, &s, FT_LAYOUT_CLASSIC);
        const double V = 10.0;
        ft_moving_periodic_request rq = mpt_request(&V, 1, NULL, 0);
        ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
        const double P = 0.6;
        double worst = 0.0;
        int n = 0;
        for (double w = 0.0; w < 3e4; w = w == 0.0 ? 1e-3 : w * 2.3)
            for (double k = -30.0; k <= 30.0; k += 4.37)
                for (double d = -0.9 * P; d < 0.95 * P; d += 0.43 * P) {
                    double complex g0, g1, gz;
                    if (b == 0) {
                        ft__mp_lattice(p, k, w, d, FT__MP_LATTICE_AUTO, 0, &g0);
                        ft__mp_lattice(p, k, w, d, FT__MP_LATTICE_DIRECT, 20000, &g1);
                        ft__mp_lattice(p, k, w, 0.0, FT__MP_LATTICE_DIRECT, 20000, &gz);
                    } else {
                        if (w < 1500.0)
                            continue;
                        if (ft__mp_lattice(p, k, w, d, FT__MP_LATTICE_CLOSED, 0, &g0) != FT_OK)
                            continue;
                        ft__mp_lattice(p, k, w, d, FT__MP_LATTICE_SPECTRAL, 0, &g1);
                        ft__mp_lattice(p, k, w, 0.0, FT__MP_LATTICE_AUTO, 0, &gz);
                    }
                    worst = fmax(worst, cabs(g0 - g1) / cabs(gz));
                    n++;
                }
        if (b == 0)
            ftt_le("euler-bernoulli lattice sums, automatic vs plain harmonic sum", worst, 1e-10);
        else
            ftt_le(b == 1 ? "rayleigh lattice sums, closed form vs reference poles"
                          : "timoshenko lattice sums, closed form vs reference poles",
                   worst, 1e-9);
        ftt_check(n > 100, "  (%d sample points)", n);
        ft_moving_periodic_plan_destroy(p);
        ft_cell_free(&c);
    }
}

typedef struct tailp {
    ft_rail r;
    double V, Om;
    int part, side;
} tailp;

static double tail_f(double k, void *pp)
{
    const tailp *t = pp;
    k = t->side ? -k : k;
    const double w = t->Om + k * t->V;
    const double complex ec = 1.0 + I * t->r.loss_factor;
    const double complex EI = t->r.E * t->r.second_moment * ec;
    const double complex kGA = t->r.kappa * t->r.G * t->r.A * ec;
    const double rhoI = t->r.mass / t->r.A * t->r.second_moment;
    const double complex S = EI * k * k + kGA - rhoI * w * w;
    const double complex D = kGA * k * k * (EI * k * k - rhoI * w * w) - t->r.mass * w * w * S;
    const double complex h = S / D;
    return t->part ? cimag(h) : creal(h);
}

static void test_tail(void)
{
    const ft_support s = mpt_support();
    ft_cell c = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_CLASSIC);
    const double V = 80.0, f = 25.0, K = 250.0;
    ft_moving_periodic_request rq = mpt_request(&V, 1, &f, 1);
    ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
    double complex t;
    ft__mp_tail(p, V, f, K, &t);
    gsl_set_error_handler_off();
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(5000);
    tailp tp = {c.rail, V, 2.0 * FTT_PI * f, 0, 0};
    double complex ref = 0.0;
    for (int side = 0; side < 2; side++)
        for (int part = 0; part < 2; part++) {
            tp.side = side;
            tp.part = part;
            gsl_function F = {tail_f, &tp};
            double r, e;
            gsl_integration_qagiu(&F, K, 0.0, 1e-13, 5000, ws, &r, &e);
            ref += part ? I * r : r;
        }
    gsl_integration_workspace_free(ws);
    ftt_close_c("free-rail tail beyond |k| = 250 1/m vs GSL qagiu", t, ref / (2.0 * FTT_PI),
                1e-10, 0.0);
    ft_moving_periodic_plan_destroy(p);
    ft_cell_free(&c);
}

static void expect_refusal(const ft_cell *c, const ft_moving_periodic_request *rq,
                           ft_status want, const char *what)
{
    char err[256];
    const ft_status st = ft_moving_periodic_check_request(c, rq, err, sizeof err);
    ft_moving_periodic_plan *p = (ft_moving_periodic_plan *)&err; /* must be reset to NULL */
    const ft_status st2 = ft_moving_periodic_plan_create(&p, c, rq);
    ftt_check(st == want && st2 == want && p == NULL && err[0] != '\0',
              "refused: %s (status %d, plan %s): \"%s\"", what, (int)st,
              p == NULL ? "NULL" : "set", err);
    ft_moving_periodic_plan_destroy(p);
}

static void test_validation(void)
{
    const ft_support s = mpt_support();
    ft_cell c = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_CLASSIC);
    const double V[2] = {10.0, 50.0}, f[1] = {0.0};
    ft_moving_periodic_request ok = mpt_request(V, 2, f, 1);
    char err[256];
    ftt_check(ft_moving_periodic_check_request(&c, &ok, err, sizeof err) == FT_OK,
              "a valid request passes");
    ft_moving_periodic_request rq = ok;
    rq.n_speeds = 0;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "no speeds");
    const double bad_v[1] = {-1.0}, nan_v[1] = {NAN}, fast[1] = {1900.0};
    rq = ok;
    rq.speeds_m_s = bad_v;
    rq.n_speeds = 1;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "negative speed");
    rq.speeds_m_s = nan_v;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "NaN speed");
    rq.speeds_m_s = fast;
    expect_refusal(&c, &rq, FT_ERR_UNSUPPORTED, "speed above 0.9 of the shear-wave speed");
    const double bad_f[1] = {-5.0};
    rq = ok;
    rq.f_hz = bad_f;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "negative frequency");
    rq = ok;
    rq.n_harmonics = 65;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "too many harmonics");
    rq = ok;
    rq.rel_tol = 1e-15;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "rel_tol below 1e-13");
    rq = ok;
    rq.loss_model = (ft_moving_loss_model)7;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "unknown loss model");
    rq = ok;
    rq.n_exact = 2;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "n_exact without positions");
    rq = ok;
    rq.x_start_m = INFINITY;
    expect_refusal(&c, &rq, FT_ERR_INVALID, "infinite start position");
    ft_cell c0;
    ft_cell_copy(&c0, &c);
    c0.rail.loss_factor = 0.0;
    expect_refusal(&c0, &ok, FT_ERR_INVALID, "undamped rail");
    ft_cell_free(&c0);
    ft_cell_copy(&c0, &c);
    c0.bodies[0].support.pad.stiffness = -1.0;
    expect_refusal(&c0, &ok, FT_ERR_INVALID, "invalid cell");
    ft_cell_free(&c0);
    /* eval outside the limits */
    ft_moving_periodic_plan *p = mpt_plan(&c, &ok);
    ftt_check(ft_moving_periodic_eval(p, 5000.0, 0.0, NULL, NULL, NULL, NULL)
                      == FT_ERR_UNSUPPORTED
                  && ft_moving_periodic_errmsg(p)[0] != '\0',
              "eval above the speed limit: FT_ERR_UNSUPPORTED (\"%s\")",
              ft_moving_periodic_errmsg(p));
    ftt_check(ft_moving_periodic_eval(p, 10.0, -1.0, NULL, NULL, NULL, NULL) == FT_ERR_INVALID,
              "eval at a negative frequency: FT_ERR_INVALID");
    ft_moving_periodic_plan_destroy(p);
    ft_moving_periodic_plan_destroy(NULL);
    ft_moving_periodic_result_free(NULL);
    ft_cell_free(&c);
}

static void test_execute(void)
{
    const ft_support s = mpt_support();
    ft_cell c = mpt_cell(FT_BEAM_EULER_BERNOULLI, &s, FT_LAYOUT_BIPERIODIC);
    const double V[2] = {70.0, 20.0}, f[2] = {0.0, 35.0}, xe[2] = {0.1, 0.9};
    ft_moving_periodic_request rq = mpt_request(V, 2, f, 2);
    rq.n_harmonics = 6;
    rq.points_per_passage = 40;
    rq.keep_history = 1;
    rq.x_exact_m = xe;
    rq.n_exact = 2;
    rq.x_start_m = 0.05;
    rq.force_n = 2e4;
    ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
    ft_moving_periodic_result res;
    ftt_check(ft_moving_periodic_execute(p, &res) == FT_OK, "execute");
    ftt_check(res.n_speeds == 2 && res.n_freq == 2 && res.n_harmonics == 6 && res.n_points == 40
                  && res.n_exact == 2 && fabs(res.period_m - 1.2) < 1e-15
                  && res.x_start_m == 0.05,
              "result sizes and settings");
    int same = 1;
    for (size_t i = 0; i < 2; i++)
        for (size_t j = 0; j < 2; j++) {
            const size_t q = i * 2 + j;
            double complex W[13], h[40], ex[2];
            ft_moving_periodic_point pt;
            mpt_eval(p, V[i], f[j], W, h, ex, &pt);
            const ft_moving_periodic_point *r = &res.points[q];
            if (r->speed_m_s != V[i] || r->f_hz != f[j] || r->abs_max_m != pt.abs_max_m
                || r->mean_m != pt.mean_m || !r->converged
                || memcmp(res.harmonics + q * 13, W, sizeof W) != 0
                || memcmp(res.history + q * 40, h, sizeof h) != 0
                || memcmp(res.exact + q * 2, ex, sizeof ex) != 0)
                same = 0;
            /* statistics consistent with the history */
            double mx = 0.0;
            for (int k = 0; k < 40; k++)
                mx = fmax(mx, cabs(h[k]));
            if (mx != pt.abs_max_m || pt.abs_min_m > pt.mean_abs_m || pt.mean_abs_m > mx
                || !(pt.x_max_m >= 0.05 && pt.x_max_m < 1.25)
                || fabs(pt.passing_hz - V[i] / 1.2) > 1e-12)
                same = 0;
        }
    ftt_check(same, "execute = eval bit for bit; speed-major layout; statistics consistent");
    ft_moving_periodic_result_free(&res);
    ft_moving_periodic_plan_destroy(p);
    ft_cell_free(&c);
}

static void test_resonances(void)
{
    const ft_support s = mpt_support();
    ft_cell c = mpt_cell(FT_BEAM_TIMOSHENKO, &s, FT_LAYOUT_CLASSIC);
    const double fpp = ft_pinned_pinned_hz(&c.rail, 0.6, 1);
    ft_moving_periodic_resonance r[64];
    size_t n;
    ft_moving_periodic_pinned_pinned_speeds(&c, 0.0, 40.0, 130.0, 64, r, 64, &n);
    int ok = n > 0;
    for (size_t i = 0; i < n; i++) {
        const double want = 0.6 * fpp / r[i].order;
        if (fabs(r[i].speed_m_s - want) > 1e-12 * want || r[i].speed_m_s < 40.0
            || r[i].speed_m_s > 130.0 || (i > 0 && r[i].speed_m_s < r[i - 1].speed_m_s))
            ok = 0;
    }
    /* orders 5..16: 0.6 fpp / 16 = 40.2, / 5 = 128.6 */
    ftt_check(ok && n == 12,
              "pinned-pinned speeds V = P f_pp / n in [40, 130] m/s: %zu (n = 5..16), "
              "ascending, f_pp = %.2f Hz", n, fpp);
    ft_moving_periodic_pinned_pinned_speeds(&c, 1500.0, 10.0, 1000.0, 64, r, 64, &n);
    ftt_check(n > 0 && r[0].order < 0,
              "above f_pp the comb meets it with negative orders (first order %d)", n ? r[0].order : 0);
    size_t n2 = 0;
    const ft_status st2 = ft_moving_periodic_pinned_pinned_speeds(&c, 0.0, 1.0, 1000.0, 64, r,
                                                                  3, &n2);
    ftt_check(st2 == FT_ERR_NUMERIC && n2 == 64,
              "more speeds than room: FT_ERR_NUMERIC with the count (%zu of 64)", n2);

    double V[15];
    for (int i = 0; i < 15; i++)
        V[i] = 100.0 + 50.0 * i;
    ft_moving_periodic_request rq = mpt_request(V, 15, NULL, 0);
    rq.n_harmonics = 8;
    rq.refine_peaks = 1;
    ft_moving_periodic_plan *p = mpt_plan(&c, &rq);
    ft_moving_periodic_result res;
    ftt_check(ft_moving_periodic_execute(p, &res) == FT_OK, "execute over 100..800 m/s");
    size_t npk = 0, npp = 0, ncont = 0;
    double gmax = 0.0;
    for (int i = 0; i < 15; i++)
        gmax = fmax(gmax, res.points[i].abs_max_m);
    for (size_t i = 0; i < res.n_resonances; i++) {
        const ft_moving_periodic_resonance *e = &res.resonances[i];
        if (e->kind == FT_MP_RES_SPEED_PEAK) {
            npk++;
            ftt_check(e->refined && e->speed_m_s > 250.0 && e->speed_m_s < 400.0
                          && e->abs_max_m >= gmax,
                      "speed peak at %.2f m/s (refined), max |a| %.5e >= grid max %.5e",
                      e->speed_m_s, e->abs_max_m, gmax);
        } else if (e->kind == FT_MP_RES_PINNED_PINNED) {
            npp++;
        } else {
            ncont++;
        }
    }
    ftt_check(npk == 1 && npp == 6 && ncont == 1,
              "resonance list: %zu speed peak, %zu pinned-pinned speeds (orders 1..6 in range), "
              "%zu continuous critical speed", npk, npp, ncont);
    ftt_check(!strcmp(ft_moving_periodic_resonance_kind_name(FT_MP_RES_SPEED_PEAK), "speed_peak")
                  && !strcmp(ft_moving_periodic_resonance_kind_name(FT_MP_RES_PINNED_PINNED),
                             "pinned_pinned")
                  && !strcmp(ft_moving_periodic_resonance_kind_name(FT_MP_RES_CONTINUOUS),
                             "continuous")
                  && !ft_moving_periodic_resonance_kind_name(
                         (ft_moving_periodic_resonance_kind)3),
              "resonance kind names (the table's kind column)");
    ft_moving_periodic_result_free(&res);
    ft_moving_periodic_plan_destroy(p);
    ft_cell_free(&c);
}

int main(void)
{
    test_lattice();
    test_tail();
    test_validation();
    test_execute();
    test_resonances();
    return ftt_summary("test_mp_internal");
}
