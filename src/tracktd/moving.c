/* The moving wheelset on the finite two-rail track (docs/theory-two-rail-time-domain.md,
 * "The moving wheelset"): one speed (the contact forces over the window, the rails under the
 * wheels, the observed sleepers, the history, the ballast forces), and every speed on threads.
 *
 * Each step: every system's predictor; the wheelset's; the two contacts' flexibility
 * Phi = H (the wheelset) + G (the track: K_eff^-1 between the two wheels' points, through the
 * families when split) + the in-element static corrections; the two-wheel Hertz problem; the
 * forces applied by superposition; the updates. The one-rail scheme (theory-time-domain.md,
 * "The moving contact") with a 2 x 2 contact flexibility. */
#include "tracktd/ttd_wheelset.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/error.h"
#include "util/parallel.h"

/* The auto run-in: 0.3 s of travel (the one-rail rule: the start's transient of the wheel on
 * the track below 1 % of the peak forces), at least two periods. */
#define RUN_IN_S 0.3

ft_status ft__ttd_start_x(ft_track_td_plan *p, double V, double *x0)
{
    if (!(V >= 0.0) || !isfinite(V))
        return ft__ttd_fail(p, FT_ERR_INVALID, "time domain run: speed must be >= 0 (got %g m/s)",
                            V);
    if (V * p->dt > 0.5 * p->element_max)
        return ft__ttd_fail(p, FT_ERR_INVALID, "speed %g m/s: the wheelset would cross half an "
                            "element (%g m) per step (dt %g s)", V, p->element_max, p->dt);
    const double run_in = p->req.run_in > 0.0 ? p->req.run_in
                                               : fmax(2.0 * p->cell.period, RUN_IN_S * V);
    *x0 = V > 0.0 ? p->win0 - run_in : p->win0;
    /* the steps in floating point before any run (the one-rail rule) */
    const double steps = V > 0.0 ? (p->win1 - *x0) / (V * p->dt) : 0.0;
    if (!(steps <= 1e9))
        return ft__ttd_fail(p, FT_ERR_INVALID, "speed %g m/s (%g km/h): %.3g time steps of %g s "
                            "to cross %g m: at most 1e9; raise the speed, shorten the run or raise "
                            "dt", V, 3.6 * V, steps, p->dt, p->win1 - *x0);
    if (*x0 < p->abs_len || *x0 < 0.0)
        return ft__ttd_fail(p, FT_ERR_INVALID, "speed %g m/s (%g km/h): the run starts %g m before "
                            "the result window, at x = %g m, inside the absorbing layer [0, %g] m; "
                            "lengthen track_length (by %g m at least) or shorten run_in", V,
                            3.6 * V, run_in, *x0, p->abs_len, p->abs_len - *x0);
    return FT_OK;
}

/* The loss-factor mapping of a moving run: the excitation of a periodic surface of either rail
 * (the higher), else 100 Hz, within 20 Hz .. f_max (the one-rail rule). */
static double auto_omega_ref(const ft_track_td_plan *p, double V)
{
    double f = 0.0;
    for (int r = 0; r < 2; r++) {
        const ft_time_domain_surface *s = &p->req.surface[r];
        if (s->kind == FT_TD_SURFACE_CORRUGATION || s->kind == FT_TD_SURFACE_UNIMODAL
            || s->kind == FT_TD_SURFACE_BIMODAL)
            f = fmax(f, V / s->wavelength);
    }
    if (!(f > 0.0))
        f = 100.0;
    return 2.0 * M_PI * fmin(fmax(f, 20.0), p->f_max);
}

/* What a run accumulates over its window. */
typedef struct run_acc {
    double fmin[2], fmax[2], fsum[2], wmin[2], wmax[2];
    size_t lost[2], n;
    double roll;
    double *smin, *smax;        /* n_obs x FT_TTD_N_QUANTITIES (may be NULL)                  */
    double ballast;
} run_acc;

/* One wheelset step at x (points pt): the contact forces P (warm start) and the updates. */
static int wheelset_step(ttd_run *r, ttd_wheelset *ws, const ttd_point pt[2],
                         const double rough[2], double CH, double P[2])
{
    ft__ttd_predict(r, 1);
    double zA[4], zw[2];
    ft__ttd_wheelset_predict(ws, zA, zw);
    double *x[2] = {r->R[0].x, r->R[1].x};
    double d0[2];
    for (int j = 0; j < 2; j++)
        d0[j] = zw[j] - ft__ttd_w(r, &pt[j], j, x) + rough[j];
    const double g01 = ft__ttd_flex(r, &pt[0], 0, &pt[1], 1);
    const double Phi[4] = {ws->H[0] + ft__ttd_flex(r, &pt[0], 0, &pt[0], 0) + pt[0].ps[0].bubble,
                           ws->H[1] + g01, ws->H[2] + g01,
                           ws->H[3] + ft__ttd_flex(r, &pt[1], 1, &pt[1], 1) + pt[1].ps[0].bubble};
    if (ft__ttd_hertz2(d0, Phi, CH, P) != 0)
        return -1;
    for (int j = 0; j < 2; j++)
        ft__ttd_add_force(r, &pt[j], j, P[j]);
    ft__ttd_advance(r);
    ft__ttd_wheelset_advance(ws, zA, P);
    return 0;
}

/* The window's statistics and the history row of a step. */
static int record(ttd_run *r, const ttd_wheelset *ws, const ttd_point pt[2], const double P[2],
                  double t, double x, run_acc *a, double *sl, ft_track_td_history_fn history,
                  void *user, int emit)
{
    const ft_track_td_plan *p = r->p;
    double *u[2] = {r->R[0].u, r->R[1].u};
    ft_track_td_history_row row = {.t_s = t, .x_m = x, .axle_z_m = ws->z[0],
                                   .axle_roll_rad = ws->z[1], .n_observe = p->n_obs,
                                   .sleeper = sl};
    for (int j = 0; j < 2; j++) {
        const double w = ft__ttd_w(r, &pt[j], j, u) + pt[j].ps[0].bubble * P[j];
        row.contact_n[j] = P[j];
        row.w_rail_m[j] = w;
        a->fmin[j] = fmin(a->fmin[j], P[j]);
        a->fmax[j] = fmax(a->fmax[j], P[j]);
        a->fsum[j] += P[j];
        a->wmin[j] = fmin(a->wmin[j], w);
        a->wmax[j] = fmax(a->wmax[j], w);
        a->lost[j] += P[j] == 0.0;
    }
    a->roll = fmax(a->roll, fabs(ws->z[1]));
    a->n++;
    if (a->smin || history)
        for (size_t o = 0; o < p->n_obs; o++) {
            double *q = sl + o * FT_TTD_N_QUANTITIES;
            ft__ttd_sleeper_eval(r, &p->place[p->obs[o]], q);
            for (int k = 0; a->smin && k < FT_TTD_N_QUANTITIES; k++) {
                a->smin[o * FT_TTD_N_QUANTITIES + k] = fmin(a->smin[o * FT_TTD_N_QUANTITIES + k], q[k]);
                a->smax[o * FT_TTD_N_QUANTITIES + k] = fmax(a->smax[o * FT_TTD_N_QUANTITIES + k], q[k]);
            }
        }
    return history && emit ? history(&row, user) : 0;
}

static void ballast_peak(ttd_run *r, run_acc *a)
{
    const ft_track_td_plan *p = r->p;
    for (size_t i = 0; i < p->n_win; i++)
        a->ballast = fmax(a->ballast, ft__ttd_sleeper_ballast(r, &p->place[p->win[i]]));
}

static void summarise(const ft_track_td_plan *p, double V, double Q, size_t nsteps,
                      double wref, const run_acc *a, ft_track_td_summary *sum)
{
    sum->speed_m_s = V;
    sum->speed_kmh = 3.6 * V;
    sum->f_static_n = Q;
    for (int j = 0; j < 2; j++) {
        ft_track_td_wheel *w = &sum->wheel[j];
        w->f_min_n = a->n ? a->fmin[j] : 0.0;
        w->f_max_n = a->n ? a->fmax[j] : 0.0;
        w->f_mean_n = a->n ? a->fsum[j] / (double)a->n : 0.0;
        w->contact_lost = a->lost[j] > 0;
        w->steps_lost = a->lost[j];
        w->w_rail_min_m = a->n ? a->wmin[j] : 0.0;
        w->w_rail_max_m = a->n ? a->wmax[j] : 0.0;
    }
    sum->roll_max_rad = a->roll;
    sum->ballast_max_n = a->ballast;
    sum->steps_window = a->n;
    sum->steps_total = nsteps;
    sum->dt_s = p->dt;
    sum->omega_ref = wref;
}

/* The start: the static equilibrium under gravity and the wheels' static loads Q at x0, the
 * wheels resting on their Hertz springs. */
static ft_status start(ttd_run *r, ttd_wheelset *ws, ttd_point pt[2], double x0, double Q,
                       size_t hint[2])
{
    ft_track_td_plan *p = r->p;
    const int bub = !p->req.no_static_correction, rails[2] = {0, 1};
    for (int j = 0; j < 2; j++)
        ft__ttd_point(p, j, x0, NULL, bub, &pt[j]);
    const double F[2] = {Q, Q};
    ft_status st = ft__ttd_start(r, 1.0, pt, rails, F, 2);
    if (st != FT_OK)
        return st;
    double *u[2] = {r->R[0].u, r->R[1].u}, zw[2];
    const double CH = p->req.wheelset.side.hertz_constant;
    for (int j = 0; j < 2; j++)
        zw[j] = ft__ttd_w(r, &pt[j], j, u) + pt[j].ps[0].bubble * Q
                - ft__td_surface_height(&p->req.surface[j], x0, &hint[j]) + pow(Q / CH, 2.0 / 3.0);
    ft__ttd_wheelset_rest(ws, zw, &p->req.wheelset, p->g);
    return FT_OK;
}

static ft_status moving_run(ft_track_td_plan *p, double V, ft_track_td_summary *sum,
                            double *smin, double *smax, ft_track_td_history_fn history, void *user)
{
    memset(sum, 0, sizeof *sum);
    double x0;
    ft_status st = ft__ttd_start_x(p, V, &x0);
    if (st != FT_OK)
        return st;
    const ft_track_td_request *rq = &p->req;
    const ft_time_domain_vehicle *side = &rq->wheelset.side;
    const double Q = (side->wheel_mass + side->body_mass) * p->g, CH = side->hertz_constant;
    const double wref = rq->omega_ref > 0.0 ? rq->omega_ref : auto_omega_ref(p, V);
    const double dt = p->dt;
    const size_t nsteps = V > 0.0 ? (size_t)ceil((p->win1 - x0) / (V * dt) - 1e-9)
                                  : (size_t)ceil(0.1 / dt);
    const double t_win = V > 0.0 ? 0.0 : 0.05;
    ttd_run r;
    st = ft__ttd_run_init(&r, p, dt, wref);
    if (st != FT_OK)
        return st;
    double *sl = calloc(p->n_obs * FT_TTD_N_QUANTITIES + 1, sizeof *sl);
    if (!sl) {
        ft__ttd_run_free(&r);
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    ttd_wheelset ws;
    ft__ttd_wheelset_init(&ws, &rq->wheelset, p->cell.gauge, p->g, r.R[0].a0, r.R[0].a1, dt);
    ttd_point pt[2];
    size_t hint[2] = {0, 0};
    st = start(&r, &ws, pt, x0, Q, hint);
    run_acc a = {.fmin = {INFINITY, INFINITY}, .fmax = {-INFINITY, -INFINITY},
                 .wmin = {INFINITY, INFINITY}, .wmax = {-INFINITY, -INFINITY}, .smin = smin,
                 .smax = smax};
    for (size_t i = 0; smin && i < p->n_obs * FT_TTD_N_QUANTITIES; i++) {
        smin[i] = INFINITY;
        smax[i] = -INFINITY;
    }
    if (st == FT_OK)
        ballast_peak(&r, &a);
    const size_t stride = rq->history_stride > 1 ? rq->history_stride : 1;
    double P[2] = {Q, Q};
    for (size_t s = 0; s < nsteps && st == FT_OK; s++) {
        const double t1 = (double)(s + 1) * dt, x1 = x0 + V * t1;
        for (int j = 0; j < 2; j++)
            ft__ttd_point(p, j, x1, &pt[j], !rq->no_static_correction, &pt[j]);
        const double rough[2] = {ft__td_surface_height(&rq->surface[0], x1, &hint[0]),
                                 ft__td_surface_height(&rq->surface[1], x1, &hint[1])};
        if (wheelset_step(&r, &ws, pt, rough, CH, P) != 0) {
            st = ft__ttd_fail(p, FT_ERR_NUMERIC, "speed %g m/s, t = %g s: the contact iteration "
                              "did not converge", V, t1);
            break;
        }
        ballast_peak(&r, &a);
        const int in_win = V > 0.0 ? (x1 >= p->win0 - 1e-12) : (t1 >= t_win);
        if (in_win && record(&r, &ws, pt, P, t1, x1, &a, sl, history, user, a.n % stride == 0))
            st = ft__ttd_fail(p, FT_ERR_IO, "speed %g m/s: the history callback failed", V);
    }
    free(sl);
    ft__ttd_run_free(&r);
    if (st == FT_OK)
        summarise(p, V, Q, nsteps, wref, &a, sum);
    return st;
}

ft_status ft_track_td_run(ft_track_td_plan *p, double V, ft_track_td_summary *sum,
                          double *smin, double *smax, ft_track_td_history_fn history, void *user)
{
    if (!p || !sum)
        return p ? ft__ttd_fail(p, FT_ERR_INVALID, "time domain run: summary is required")
                 : ft__fail(FT_ERR_INVALID, "time domain run: no plan");
    fpu_state fs;
    ft__td_fpu_enter(&fs);
    const ft_status st = moving_run(p, V, sum, smin, smax, history, user);
    ft__td_fpu_leave(&fs);
    return st;
}

/* ---- every speed, on threads ------------------------------------------------------------- */

/* The speeds are independent runs on the shared plan, one point each of the library's parallel
 * loop (util/parallel.h): every speed writes its own slots, so the results are bit-identical
 * on any number of threads. */
typedef struct sweep_ctx {
    ft_track_td_plan *p;
    ft_track_td_summary *out;
    double *smin, *smax;
    ft_track_td_progress_fn progress;
    void *user;
} sweep_ctx;

static int sweep_speed(void *ctx, size_t i, int worker)
{
    (void)worker;
    const sweep_ctx *c = ctx;
    const size_t ns = c->p->n_obs * FT_TTD_N_QUANTITIES;
    const double V = ft_time_domain_speed_m_s(&c->p->req.speeds, i);
    return (int)ft_track_td_run(c->p, V, &c->out[i], c->smin ? c->smin + i * ns : NULL,
                                c->smax ? c->smax + i * ns : NULL, NULL, NULL);
}

static void sweep_progress(void *ctx, size_t done, size_t n)
{
    const sweep_ctx *c = ctx;
    c->progress(done, n, c->user);
}

ft_status ft_track_td_run_all(ft_track_td_plan *p, int n_threads, ft_track_td_summary *out,
                              double *smin, double *smax, ft_track_td_progress_fn progress,
                              void *user)
{
    if (!p || !out || (!smin) != (!smax))
        return p ? ft__ttd_fail(p, FT_ERR_INVALID, "run_all: summaries (and both or neither of "
                                "the sleeper extremes) are required")
                 : ft__fail(FT_ERR_INVALID, "run_all: no plan");
    sweep_ctx c = {.p = p, .out = out, .smin = smin, .smax = smax, .progress = progress,
                   .user = user};
    ft__parallel par = {.n = ft_time_domain_speed_count(&p->req.speeds), .n_threads = n_threads,
                        .body = sweep_speed, .ctx = &c,
                        .progress = progress ? sweep_progress : NULL};
    const ft_status st = (ft_status)ft__parallel_for(&par);
    /* a worker's failure: its message (the plan's) into the caller's channel */
    return ft__publish(st, p->errmsg);
}
