/* A pair of loads moving on the periodic two-rail track (include/floqtrack/track_moving.h)
 * against independent references:
 *
 *  (1) rigid sleepers, symmetric track: the in-phase pair is the one-rail periodic moving load
 *      on the half-sleeper track, the out-of-phase pair the one-rail moving load on the track
 *      with the roll inertia and stiffness mapped to the rail (m_a = 2 J / g^2,
 *      k_a = 2 K_roll / g^2; tests/two_rail/test_tr_single.c). The families split exactly
 *      and both codes integrate the same integrand with the same panels (the panels' Bloch
 *      attenuation comes from the two-rail solver here and the one-rail solver there, equal to
 *      ~1e-13), so every harmonic agrees to round-off amplified by the quadrature: tolerance
 *      1e-10 of |W_0| (the issue's); classic and double-fastener layouts (the latter in phase
 *      only: its out-of-phase family has no pitch, which no one-rail chain has), V = 0, 40 and
 *      110 m/s, f = 0 and 300 Hz.
 *  (2) beam sleepers (no one-rail equivalent), V = 0: the exact load-point amplitude of the
 *      moving-load solver (x_exact) against the
 *      two-rail stationary receptance (ft_track_receptance_eval, an independent code: cell
 *      condensation and Bloch closure) at 50 and 300 Hz, the load above a sleeper and at
 *      mid-span, both pairs: tolerance 1e-8 (the quadrature's rel_tol is 1e-9 here; the
 *      one-rail test_mp_vzero measures <= 2.4e-11 with the same solver).
 *  (3) superposition: a load on rail 0 alone = (in phase + out of phase) / 2 on rail 0 and
 *      (in phase - out of phase) / 2 on rail 1, to round-off (1e-14 of |W_0|).
 *  (4) a V-shaped track (not symmetric) is refused with FT_ERR_UNSUPPORTED.
 */
#include "trt.h"

static const ft_rail uic60 = FTT_UIC60;


#define NS 3
#define NFQ 2
#define NH 8
static const double speeds[NS] = {0.0, 40.0, 110.0};
static const double freqs[NFQ] = {0.0, 300.0};

static ft_moving_periodic_request request(double x_start, double rel_tol)
{
    const ft_moving_periodic_request rq = {.speeds_m_s = speeds, .n_speeds = NS, .f_hz = freqs,
                                           .n_freq = NFQ, .force_n = 1e5, .n_harmonics = NH,
                                           .x_start_m = x_start, .rel_tol = rel_tol};
    return rq;
}

/* max over the grid and the harmonics of |W_two - W_one| / |W_one,0| */
static double compare_results(const ft_moving_periodic_result *two,
                              const ft_moving_periodic_result *one)
{
    double worst = 0.0;
    const size_t nh = 2 * NH + 1;
    for (size_t p = 0; p < NS * NFQ; p++) {
        const double s = cabs(one->harmonics[p * nh + NH]);
        for (size_t n = 0; n < nh; n++) {
            const double e = cabs(two->harmonics[p * nh + n] - one->harmonics[p * nh + n]) / s;
            if (!(e <= worst))
                worst = e;
        }
        if (!two->points[p].converged || !one->points[p].converged)
            worst = INFINITY;
    }
    return worst;
}

static void one_rail(const ft_cell *cell, const ft_moving_periodic_request *rq,
                     ft_moving_periodic_result *res)
{
    ft_moving_periodic_plan *p = NULL;
    if (ft_moving_periodic_plan_create(&p, cell, rq) != FT_OK
        || ft_moving_periodic_execute(p, res) != FT_OK) {
        ftt_fail("one-rail moving load: %s", ft_moving_periodic_errmsg(p));
        exit(1);
    }
    ft_moving_periodic_plan_destroy(p);
}

static void two_rail(const ft_track_cell *cell, const ft_moving_periodic_request *rq,
                     ft_track_moving_result *res)
{
    ft_track_moving_plan *p = NULL;
    const ft_track_moving_request tr = {.load = *rq};
    if (ft_track_moving_plan_create(&p, cell, &tr) != FT_OK
        || ft_track_moving_execute(p, res) != FT_OK) {
        ftt_fail("two-rail moving load: %s", p ? ft_track_moving_errmsg(p) : ft_errmsg());
        exit(1);
    }
    ft_track_moving_plan_destroy(p);
}

/* (1) rigid sleepers: both families against their one-rail chains. */
static void rigid_case(const char *name, const ft_layout *layout, const ft_support *half,
                       int anti_chain)
{
    const ft_cell one = ftt_cell_or_exit(&uic60, half, NULL, layout);
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = trt_rigid(half);
    const ft_support anti = trt_anti_half(half, &tk.sleeper, TRT_GAUGE);
    const ft_cell roll = ftt_cell_or_exit(&uic60, &anti, NULL, layout);
    ft_support pad = trt_pad();
    pad.pad = half->pad;
    ft_track_cell two = trt_cell(&uic60, &pad, layout, &tk);
    const ft_moving_periodic_request rq = request(one.bodies[0].x[0], 1e-8);
    ft_moving_periodic_result rs, ra;
    ft_track_moving_result rt;
    one_rail(&one, &rq, &rs);
    one_rail(&roll, &rq, &ra);
    two_rail(&two, &rq, &rt);
    char what[128];
    snprintf(what, sizeof what, "%s, rigid sleepers: in-phase pair = one rail, half-sleeper", name);
    ftt_within(what, compare_results(&rt.pair[0], &rs), 1e-10, "of |W_0|, every harmonic");
    if (anti_chain) {
        snprintf(what, sizeof what, "%s, rigid sleepers: out-of-phase pair = one rail, roll "
                 "mapped", name);
        ftt_within(what, compare_results(&rt.pair[1], &ra), 1e-10, "of |W_0|, every harmonic");
    }
    /* the resonances (speed peaks, pinned-pinned speeds, the continuous critical speed of the
       family's static support stiffness) */
    double rw = 0.0;
    ftt_check(rt.pair[0].n_resonances == rs.n_resonances, "%s: resonances %zu / %zu", name,
              rt.pair[0].n_resonances, rs.n_resonances);
    for (size_t i = 0; i < rs.n_resonances && i < rt.pair[0].n_resonances; i++)
        rw = fmax(rw, fabs(rt.pair[0].resonances[i].speed_m_s - rs.resonances[i].speed_m_s)
                          / rs.resonances[i].speed_m_s);
    snprintf(what, sizeof what, "%s: in-phase resonance speeds = one rail", name);
    ftt_within(what, rw, 1e-9, "relative");
    ft_moving_periodic_result_free(&rs);
    ft_moving_periodic_result_free(&ra);
    ft_track_moving_result_free(&rt);
    ft_cell_free((ft_cell *)&one);
    ft_cell_free((ft_cell *)&roll);
    ft_track_cell_free(&two);
}

/* (2) and (3): beam sleepers at V = 0 against the stationary two-rail receptance. */
static void beam_vzero(void)
{
    const ft_layout layout = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = trt_beam(FT_BEAM_TIMOSHENKO);
    const ft_support pad = trt_pad();
    ft_track_cell two = trt_cell(&uic60, &pad, &layout, &tk);
    const double xs = two.sleepers[0].x_seat[0];
    const double f[2] = {50.0, 300.0};
    double worst[2] = {0.0, 0.0}, sup = 0.0;
    for (int at = 0; at < 2; at++) {
        const double x = xs + (at ? 0.5 * two.period : 0.0);
        const double v0 = 0.0;
        /* the displacement under a load at rest is the exact load-point amplitude at x
           (x_exact: the comb sum_n W_n without truncation; W_0 is its mean over a passage) */
        ft_moving_periodic_request rq = {.speeds_m_s = &v0, .n_speeds = 1, .f_hz = f,
                                         .n_freq = 2, .force_n = 1.0, .n_harmonics = NH,
                                         .x_start_m = xs, .rel_tol = 1e-9, .x_exact_m = &x,
                                         .n_exact = 1};
        ft_track_moving_request tr = {.load = rq};
        ft_track_moving_plan *p = NULL;
        if (ft_track_moving_plan_create(&p, &two, &tr) != FT_OK) {
            ftt_fail("beam sleepers: plan: %s", ft_errmsg());
            exit(1);
        }
        const ft_track_load loads[2] = {{FT_LOAD_IN_PHASE, x}, {FT_LOAD_OUT_OF_PHASE, x}};
        const ft_track_point resp[2] = {{0, x}, {1, x}};
        ft_track_receptance_plan *rp = NULL;
        char err[256] = "";
        if (ft_track_receptance_plan_create(&rp, &two, NULL, 0, loads, 2, resp, 2, NULL, 0,
                                            1000.0, err, sizeof err) != FT_OK) {
            ftt_fail("receptance plan: %s", err);
            exit(1);
        }
        for (int j = 0; j < 2; j++) {
            double complex alpha[4], W[2][2 * NH + 1], w0[2 * NH + 1], w1[2 * NH + 1], ex;
            if (ft_track_receptance_eval(rp, 2.0 * M_PI * f[j], 0, alpha, NULL) != FT_OK) {
                ftt_fail("receptance eval: %s", ft_track_receptance_errmsg(rp));
                exit(1);
            }
            for (int pr = 0; pr < 2; pr++) {
                ft_moving_periodic_point pt;
                if (ft_track_moving_eval(p, 1 << pr, 0.0, f[j], W[pr], NULL, &ex, &pt) != FT_OK) {
                    ftt_fail("eval: %s", ft_track_moving_errmsg(p));
                    exit(1);
                }
                /* rail 0 under the pair pr: alpha[pr * 2 + 0] */
                worst[pr] = fmax(worst[pr], trt_rel(ex, alpha[2 * pr], 1e-300));
                printf("  beam sleepers, %s, %s, %g Hz: |w| %.9e m/N, receptance %.9e, "
                       "rel. diff %.2e\n", pr ? "out of phase" : "in phase",
                       at ? "mid-span" : "above a sleeper", f[j], cabs(ex),
                       cabs(alpha[2 * pr]), trt_rel(ex, alpha[2 * pr], 1e-300));
            }
            /* a load on rail 0 alone */
            if (ft_track_moving_pair_eval(p, 0.0, f[j], 1.0, 0.0, w0, w1) != FT_OK) {
                ftt_fail("pair eval: %s", ft_track_moving_errmsg(p));
                exit(1);
            }
            for (int n = 0; n < 2 * NH + 1; n++) {
                sup = fmax(sup, cabs(w0[n] - 0.5 * (W[0][n] + W[1][n])) / cabs(W[0][NH]));
                sup = fmax(sup, cabs(w1[n] - 0.5 * (W[0][n] - W[1][n])) / cabs(W[0][NH]));
            }
        }
        ft_track_receptance_plan_destroy(rp);
        ft_track_moving_plan_destroy(p);
    }
    ftt_within("beam sleepers, V = 0: in-phase pair = two-rail receptance", worst[0], 1e-8,
               "relative, 50 and 300 Hz, above a sleeper and mid-span");
    ftt_within("beam sleepers, V = 0: out-of-phase pair = two-rail receptance", worst[1], 1e-8,
               "relative");
    ftt_within("a load on rail 0 = (in phase +/- out of phase) / 2", sup, 1e-14, "of |W_0|");
    ft_track_cell_free(&two);
}

/* (4) an asymmetric track is refused. */
static void refuse_vshaped(void)
{
    const ft_layout layout = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 5.0};
    ft_support half = FTT_CHAIN;
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = trt_rigid(&half);
    const ft_support pad = trt_pad();
    ft_track_cell two = trt_cell(&uic60, &pad, &layout, &tk);
    const double v = 30.0;
    const ft_track_moving_request tr = {.load = {.speeds_m_s = &v, .n_speeds = 1}};
    ft_track_moving_plan *p = (ft_track_moving_plan *)&tr; /* must be set to NULL */
    const ft_status st = ft_track_moving_plan_create(&p, &two, &tr);
    ftt_check(st == FT_ERR_UNSUPPORTED && p == NULL && strstr(ft_errmsg(), "mirror"),
              "V-shaped sleepers refused: %s (%s)", ft_status_string(st), ft_errmsg());
    ft_track_cell_free(&two);
}

int main(void)
{
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_support half = FTT_CHAIN;
    rigid_case("classic", &classic, &half, 1);
    if (!ftt_light()) {
        const ft_layout df = {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65,
                              .fastener_gap = 0.25};
        ft_support h2 = FTT_CHAIN;
        h2.sleeper_mass = 200.0;
        h2.sleeper_pitch_inertia = 4.0;
        /* the out-of-phase family of a double-fastener sleeper has no pitch (pitch is
           in phase on both seats): no one-rail chain stands for it (test_tr_single.c) */
        rigid_case("double-fastener", &df, &h2, 0);
    }
    beam_vzero();
    refuse_vshaped();
    return ftt_summary("tr_moving");
}
