/* The moving wheel on the finite track (docs/theory-time-domain.md): one speed (the contact
 * force over the result window, the history, the peak ballast forces), and every speed of the
 * request on threads. */
#include "timedomain/td_run.h"
#include "util/error.h"
#include "util/parallel.h"

#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The compressive sleeper-ballast force of every support in the current state (u, v and, for
 * the hanging sleepers, the forces of the last contact solve; at_rest: the static state, no
 * velocity, hanging ballast k (z - gap)+), kept if larger than fb[i]. */
static void ballast_peak(const td_run *R, int at_rest, double *fb)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t i = 0; i < p->n_supports; i++) {
        const td_sup *sp = &p->sup[i];
        if (sp->dof < 0)
            continue;
        double F;
        if (sp->hang >= 0) {
            /* the unilateral spring(s) of a hanging sleeper */
            F = 0.0;
            const long hs[2] = {sp->hang, sp->hang2};
            for (int t = 0; t < 2; t++) {
                if (hs[t] < 0)
                    continue;
                const td_hang *h = &p->hang[hs[t]];
                F += at_rest ? h->k * fmax(0.0, ft__td_hang_coord(h, R->u) - h->settlement)
                             : R->hF[hs[t]];
            }
        }
        else
            F = ft__td_ballast_force(R, sp, at_rest);
        if (F > fb[i])
            fb[i] = F;
    }
}

ft_status ft__td_check_speed(ft_time_domain_plan *p, double V, double *x0)
{
    if (!(V >= 0.0) || !isfinite(V))
        return ft__td_fail(p, FT_ERR_INVALID, "time domain run: speed must be >= 0 (got %g m/s)", V);
    if (V * p->dt > 0.5 * p->element_max)
        return ft__td_fail(p, FT_ERR_INVALID, "speed %g m/s: the wheel would cross half an element "
                       "(%g m) per step (dt %g s)", V, p->element_max, p->dt);
    const ft_time_domain_request *rq = &p->req;
    const double run_in = ft__td_run_in(p, rq, V);
    *x0 = V > 0.0 ? p->win0 - run_in : p->win0;
    /* the steps in floating point before any run: a slow wheel over a long way with a small dt
     * must be refused, not started */
    const double steps = V > 0.0 ? (p->win1 - *x0) / (V * p->dt) : 0.0;
    if (!(steps <= 1e9))
        return ft__td_fail(p, FT_ERR_INVALID, "speed %g m/s (%g km/h): %.3g time steps of %g s to "
                           "cross %g m: at most 1e9; raise the speed, shorten the run or raise dt",
                           V, 3.6 * V, steps, p->dt, p->win1 - *x0);
    if (*x0 < p->abs_len || *x0 < 0.0)
        return ft__td_fail(p, FT_ERR_INVALID, "speed %g m/s (%g km/h): the run starts %g m before "
                       "the result window, at x = %g m, inside the absorbing layer [0, %g] m; "
                       "lengthen track_length (by %g m at least) or shorten run_in", V, 3.6 * V,
                       run_in, *x0, p->abs_len, p->abs_len - *x0);
    return FT_OK;
}

/* One step of the moving wheel over the shape functions ps (unit-load responses col, rail
 * surface height rough under the wheel): the predictor, the contact force *P (solved with the
 * hanging sleepers), the update of the track and of the vehicle. Nonzero if the contact
 * iteration did not converge. */
static int wheel_step(td_run *R, const point_shape *ps, const td_col *const col[4],
                      vehicle_state *vs, double rough, double CH, double *P)
{
    const ft_time_domain_plan *p = R->p;
    ft__td_predict(R, ft__td_mx_force(R, p->f_grav)); /* f_grav without Maxwell springs */
    double zA[2], h;
    ft__td_vehicle_predict(vs, R, zA, &h);
    const double wcA = ft__td_interp(ps, R->x);
    double ge = 0.0;
    for (int k = 0; k < 4; k++)
        for (int l = 0; l < 4; l++)
            if (col[k] && ps->dof[l] >= 0)
                ge += ps->N[k] * ps->N[l] * col[k]->x[ps->dof[l]];
    const double d0 = zA[0] - wcA + rough;
    const double phi = h + ge + ps->bubble;
    if (p->n_hang) {
        ft__td_hang_params(R);
        for (size_t j = 0; j < p->n_hang; j++) {
            double c = 0.0;
            for (int k = 0; k < 4; k++)
                if (ps->dof[k] >= 0)
                    c += ps->N[k] * R->Y[j * R->n + (size_t)ps->dof[k]];
            R->hcw[j] = c;
        }
    }
    if (ft__td_contact_solve(R, 1, d0, phi, CH, P) != 0)
        return -1;
    if (*P != 0.0)
        for (int k = 0; k < 4; k++)
            if (col[k]) {
                const double f = *P * ps->N[k];
                const double *cx = col[k]->x;
                for (size_t i = col[k]->lo; i < col[k]->hi; i++)
                    R->x[i] += f * cx[i];
            }
    if (p->n_hang)
        ft__td_hang_apply(R);
    ft__td_advance(R);
    if (R->mxf)
        ft__td_mx_update(R);
    ft__td_vehicle_advance(vs, R, zA, *P);
    return 0;
}

/* The track of its own that a run at V uses when the plan's length came from the decay
 * (autolength.c): *own NULL when the plan's track is the one (the speed needs it all; a
 * requested window; defects, whose positions belong to the plan's track). The own track is the
 * plan's shortened by whole cells, so that with x_shift (a whole number of periods: the windows
 * start on supports of the same cell position) its supports and rail surface are those of the
 * plan under the wheel; it keeps the plan's f_max and dt. */
static ft_status own_track(ft_time_domain_plan *p, double V, ft_time_domain_plan **own)
{
    *own = NULL;
    if (!p->auto_length || !p->auto_window || p->req.n_defects)
        return FT_OK;
    ft_time_domain_request rq = p->req;
    rq.track_length = ft__td_auto_length(p, &p->req, V);
    if (!(rq.track_length < p->length - 0.5 * p->cell.period))
        return FT_OK;
    rq.speeds = (ft_time_domain_speeds){.min = V, .max = V, .step = 0.0, .unit = FT_TD_SPEED_M_S};
    rq.f_max_hz = p->f_max;
    rq.dt = p->dt;
    ft_time_domain_plan *c = NULL;
    const ft_status st = ft_time_domain_plan_create(&c, &p->cell, &rq);
    if (st != FT_OK)
        return ft__td_fail(p, st, "speed %g m/s, its own %g m track: %s", V, rq.track_length,
                           ft_errmsg());
    c->x_shift = p->win0 - c->win0;
    c->prerun_ok = 1;
    *own = c;
    return FT_OK;
}

/* The damped start of an auto run-in (docs/theory-time-domain.md, "The damped start"): the
 * run starts at rest, and the start rings the wheel on the track (its P2-like mode), which the
 * loss factors mapped at the run's omega_ref (the corrugation frequency, up to 1.1 kHz) damp
 * only lightly. Mapped at w0 = 2 pi TD_START_HZ instead (heavier damping near the mode) the
 * ring dies within the first part of the run-in; the mapping then returns to the run's w1 in
 * geometric stages, slowly against the mode's period so that the forced response follows the
 * damping without ringing again (one sudden switch rang ten times more: 1.3 kN at 180 km/h).
 * The state (u, p, q) does not depend on the damping (newmark.c, ft__td_run_set_damping). */
typedef struct damped_start {
    double w0, w1; /* rad/s: the start's mapping and the run's */
    double t0, t1; /* s: w0 up to t0, the stages between t0 and t1 */
    int n, done;   /* stages (0: no damped start), stages applied */
} damped_start;

static void damped_start_init(damped_start *d, const ft_time_domain_plan *p, double V,
                              double wref, double run_in)
{
    memset(d, 0, sizeof *d);
    d->w0 = d->w1 = wref;
    /* a requested run-in runs as requested; a mapping at or below w0 damps the start already */
    if (!ft__td_start_damped(p, &p->req, V))
        return;
    d->w0 = 2.0 * M_PI * TD_START_HZ;
    d->t0 = TD_START_HEAVY * run_in / V;
    d->t1 = TD_START_END * run_in / V;
    d->n = TD_START_STAGES;
}

/* The mapping of the stage the run reaches at time t, applied if it is a new one. */
static ft_status damped_start_step(damped_start *d, td_run *R, ft_time_domain_plan *p,
                                   double t, int *changed)
{
    *changed = 0;
    if (d->done >= d->n || !(t > d->t0))
        return FT_OK;
    int k = 1 + (int)floor((t - d->t0) / (d->t1 - d->t0) * (double)d->n);
    k = k > d->n ? d->n : k;
    if (k <= d->done)
        return FT_OK;
    d->done = k;
    *changed = 1;
    /* the last stage is the run's own mapping exactly */
    const double w = k == d->n ? d->w1 : d->w0 * pow(d->w1 / d->w0, (double)k / (double)d->n);
    return ft__td_run_set_damping(R, p, w);
}

/* The wheel's steps on one track: the state of a moving run between steps, so that the run
 * can move from the short track of its run-in to its own (prerun.c). */
typedef struct wheel_loop {
    ft_time_domain_plan *p;     /* the track the steps run on */
    td_run *R;
    vehicle_state *vs;
    damped_start *ds;
    double V, x0, xs, CH, t_win;
    int bub;
    const ft_time_domain_surface *surf;
    size_t shint, e_prev;
    point_shape ps;
    const td_col *col[4];
    double *fb;
    ft_time_domain_history_fn history;
    void *user;
    size_t stride;
    /* over the window */
    double fmin_, fmax_, fsum;
    size_t nwin, nlost;
} wheel_loop;

/* Steps [s0, s1) of the run (time (s + 1) dt, the wheel at x0 + V t on L->p). */
static ft_status wheel_steps(wheel_loop *L, size_t s0, size_t s1)
{
    ft_time_domain_plan *p = L->p;
    const double dt = p->dt, V = L->V, x0 = L->x0, xs = L->xs;
    ft_status st = FT_OK;
    for (size_t s = s0; s < s1 && st == FT_OK; s++) {
        const double t1 = (double)(s + 1) * dt;
        const double x1 = x0 + V * t1;
        int refactored;
        if ((st = damped_start_step(L->ds, L->R, p, t1, &refactored)) != FT_OK)
            break;
        ft__td_shape_at(p, x1, L->ps.e, L->bub, &L->ps);
        if (L->ps.e != L->e_prev || refactored) {
            for (int k = 0; k < 4; k++)
                L->col[k] = L->ps.dof[k] >= 0 ? ft__td_get_col(L->R, L->ps.dof[k], L->ps.dof) : NULL;
            L->e_prev = L->ps.e;
        }
        double P;
        const double rough = ft__td_surface_height(L->surf, x1 + xs, &L->shint);
        if (wheel_step(L->R, &L->ps, L->col, L->vs, rough, L->CH, &P) != 0) {
            st = ft__td_fail(p, FT_ERR_NUMERIC, "speed %g m/s, t = %g s: the contact iteration did "
                         "not converge", V, t1);
            break;
        }
        if (L->fb)
            ballast_peak(L->R, 0, L->fb);
        const int in_win = V > 0.0 ? (x1 >= p->win0 - 1e-12) : (t1 >= L->t_win);
        if (in_win) {
            L->fmin_ = fmin(L->fmin_, P);
            L->fmax_ = fmax(L->fmax_, P);
            L->fsum += P;
            if (P == 0.0)
                L->nlost++;
            if (L->history && L->nwin % L->stride == 0) {
                ft_time_domain_history_row row = {t1, x1 + xs, P,
                                                  ft__td_interp(&L->ps, L->R->u)
                                                      + L->ps.bubble * P,
                                                  L->vs->z[0]};
                if (L->history(&row, L->user) != 0)
                    st = ft__td_fail(p, FT_ERR_IO, "speed %g m/s: the history callback failed", V);
            }
            L->nwin++;
        }
    }
    return st;
}

/* L->R at rest on L->p with the wheel at x: the static equilibrium under gravity and the
 * static wheel load P0 (the wheel's shape at x in L->ps); the vehicle is not touched. */
static ft_status track_at_rest(wheel_loop *L, double x, double P0)
{
    ft_time_domain_plan *p = L->p;
    ft__td_shape_at(p, x, 0, L->bub, &L->ps);
    return ft__td_start_at_rest(p, L->R, p->f_grav, &L->ps, P0);
}

/* The run starts at rest on L->p at x (track_at_rest), the wheel and body above it. */
static ft_status wheel_start(wheel_loop *L, double x, double P0)
{
    ft_time_domain_plan *p = L->p;
    const ft_status st = track_at_rest(L, x, P0);
    if (st != FT_OK)
        return st;
    const double wc0 = ft__td_interp(&L->ps, L->R->u) + L->ps.bubble * P0;
    const double zw0 = wc0 - ft__td_surface_height(L->surf, x + L->xs, &L->shint)
                       + pow(P0 / L->CH, 2.0 / 3.0);
    ft__td_vehicle_init(L->vs, &p->req.vehicle, L->R, p->g, zw0);
    L->e_prev = (size_t)-1;
    return FT_OK;
}

/* A run whose run-in runs on the short track pr->c (prerun.c): its first pr->steps steps
 * there, then the state moved onto the run's own track L->p (R factored there at the run's own
 * mapping wref: the damped start's schedule has ended on the short track) and the rest of the
 * nsteps on it. R is freed before the return. */
static ft_status prerun(wheel_loop *L, const td_prerun *pr, double P0, double wref,
                        size_t nsteps, td_run *R)
{
    ft_time_domain_plan *p = L->p, *c = pr->c;
    const double x0 = L->x0;
    td_run Rc;
    ft_status st = ft__td_run_init(&Rc, c, p->dt, L->ds->w0);
    if (st != FT_OK)
        return ft__td_fail(p, st, "%s", c->errmsg);
    L->p = c;
    L->R = &Rc;
    L->x0 = x0 - pr->shift;
    L->xs = c->x_shift;
    st = wheel_start(L, L->x0, P0);
    if (st == FT_OK)
        st = wheel_steps(L, 0, pr->steps);
    if (st == FT_OK && L->ds->done < L->ds->n)
        st = ft__td_fail(c, FT_ERR_NUMERIC, "speed %g m/s: the damped start's schedule has not "
                         "ended on the short track", L->V);
    /* where the last step left the wheel (c's coordinates) */
    const double xt = L->x0 + L->V * ((double)pr->steps * p->dt);
    const size_t nc = Rc.n;
    double *X = NULL;
    if (st == FT_OK && !(X = malloc(3 * nc * sizeof *X)))
        st = ft__td_fail(c, FT_ERR_NOMEM, "out of memory");
    if (st == FT_OK) {
        memcpy(X, Rc.u, nc * sizeof *X);
        memcpy(X + nc, Rc.pp, nc * sizeof *X);
        memcpy(X + 2 * nc, Rc.qq, nc * sizeof *X);
        /* the short track's static equilibrium under the wheel at xt, into Rc */
        st = track_at_rest(L, xt, P0);
    }
    if (st != FT_OK) {
        free(X);
        ft__td_run_free(&Rc);
        return ft__td_fail(p, st, "%s", c->errmsg);
    }
    L->p = p;
    L->R = R;
    L->x0 = x0;
    L->xs = p->x_shift;
    /* the columns of R cached by the element the wheel is on (wheel_steps) were Rc's */
    L->e_prev = (size_t)-1;
    st = ft__td_run_init(R, p, p->dt, wref);
    const int have_R = st == FT_OK; /* a failed init frees its own */
    /* the own track's static equilibrium under the wheel, plus the short track's motion about
     * its own; the vehicle goes on as the short track left it */
    if (st == FT_OK)
        st = track_at_rest(L, xt + pr->shift, P0);
    if (st == FT_OK) {
        const double *const Xs[3] = {X, X + nc, X + 2 * nc};
        ft__td_prerun_move(pr, Xs, &Rc, R);
    }
    free(X);
    ft__td_run_free(&Rc);
    if (st == FT_OK)
        st = wheel_steps(L, pr->steps, nsteps);
    if (have_R)
        ft__td_run_free(R);
    return st;
}

static ft_status moving_run(ft_time_domain_plan *p, double V, ft_time_domain_summary *sum,
                            ft_time_domain_history_fn history, void *user, double *fb)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!sum)
        return ft__td_fail(p, FT_ERR_INVALID, "time domain run: summary is required");
    memset(sum, 0, sizeof *sum);
    double x0;
    ft_status st = ft__td_check_speed(p, V, &x0);
    if (st != FT_OK)
        return st;
    if (!fb) { /* the peak ballast forces are the plan's supports': on the plan's track */
        ft_time_domain_plan *own = NULL;
        if ((st = own_track(p, V, &own)) != FT_OK)
            return st;
        if (own) {
            st = moving_run(own, V, sum, history, user, NULL);
            if (st != FT_OK)
                ft__td_fail(p, st, "%s", own->errmsg);
            ft_time_domain_plan_destroy(own);
            return st;
        }
    }
    const ft_time_domain_request *rq = &p->req;
    const ft_time_domain_vehicle *veh = &rq->vehicle;
    const double g = p->g;
    const double P0 = (veh->wheel_mass + veh->body_mass) * g;
    const double wref = rq->omega_ref > 0.0 ? rq->omega_ref : ft__td_auto_omega_ref(p, V);
    const double dt = p->dt;
    size_t nsteps;
    double t_win = 0.0;
    if (V > 0.0) {
        nsteps = (size_t)ceil((p->win1 - x0) / (V * dt) - 1e-9);
    } else {
        t_win = 0.05;
        nsteps = (size_t)ceil(0.1 / dt);
    }
    damped_start ds;
    damped_start_init(&ds, p, V, wref, V > 0.0 ? p->win0 - x0 : 0.0);
    vehicle_state vs;
    wheel_loop L = {.p = p, .vs = &vs, .ds = &ds, .V = V, .x0 = x0, .xs = p->x_shift,
                    .CH = veh->hertz_constant, .t_win = t_win, .bub = !rq->no_static_correction,
                    .surf = &rq->rail_surface, .fb = fb, .history = history, .user = user,
                    .stride = rq->history_stride > 1 ? rq->history_stride : 1,
                    .fmin_ = INFINITY, .fmax_ = -INFINITY};
    td_prerun pre = {0};
    if ((st = ft__td_prerun_create(&pre, p, V, x0, ds.n ? ds.t1 : 0.0, fb != NULL)) != FT_OK)
        return st;
    td_run R;
    const double pre_len = pre.c ? pre.c->length : 0.0;
    const size_t pre_steps = pre.c ? pre.steps : 0;
    if (pre.c) {
        st = prerun(&L, &pre, P0, wref, nsteps, &R);
        ft__td_prerun_free(&pre);
    } else {
        L.R = &R;
        if ((st = ft__td_run_init(&R, p, dt, ds.w0)) != FT_OK)
            return st;
        st = wheel_start(&L, x0, P0);
        if (st == FT_OK && fb) {
            memset(fb, 0, p->n_supports * sizeof *fb);
            ballast_peak(&R, 1, fb);
        }
        if (st == FT_OK)
            st = wheel_steps(&L, 0, nsteps);
        ft__td_run_free(&R);
    }
    if (st != FT_OK)
        return st;
    sum->speed_m_s = V;
    sum->speed_kmh = 3.6 * V;
    sum->f_min_n = L.nwin ? L.fmin_ : 0.0;
    sum->f_max_n = L.nwin ? L.fmax_ : 0.0;
    sum->f_mean_n = L.nwin ? L.fsum / (double)L.nwin : 0.0;
    sum->f_static_n = P0;
    sum->contact_lost = L.nlost > 0;
    sum->steps_lost = L.nlost;
    sum->steps_window = L.nwin;
    sum->steps_total = nsteps;
    sum->dt_s = dt;
    sum->omega_ref = wref;
    sum->track_length_m = p->length;
    sum->run_in_m = V > 0.0 ? p->win0 - x0 : 0.0;
    sum->start_omega_ref = ds.n ? ds.w0 : 0.0;
    sum->run_in_track_m = pre_len;
    sum->run_in_track_steps = pre_steps;
    int damped;
    snprintf(sum->start_rule, sizeof sum->start_rule, "%s", ft__td_start_rule(p, rq, V, &damped));
    return FT_OK;
}

ft_status ft_time_domain_run(ft_time_domain_plan *p, double V, ft_time_domain_summary *sum,
                             ft_time_domain_history_fn history, void *user)
{
    fpu_state fs;
    ft__td_fpu_enter(&fs);
    const ft_status st = moving_run(p, V, sum, history, user, NULL);
    ft__td_fpu_leave(&fs);
    return st;
}

ft_status ft_time_domain_run_ballast(ft_time_domain_plan *p, double V, ft_time_domain_summary *sum,
                                     double *max_ballast_force_n, double *x_support_m)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!max_ballast_force_n)
        return ft__td_fail(p, FT_ERR_INVALID, "run_ballast: max_ballast_force_n is required");
    memset(max_ballast_force_n, 0, p->n_supports * sizeof *max_ballast_force_n);
    if (x_support_m)
        for (size_t i = 0; i < p->n_supports; i++)
            x_support_m[i] = p->sup[i].x;
    fpu_state fs;
    ft__td_fpu_enter(&fs);
    const ft_status st = moving_run(p, V, sum, NULL, NULL, max_ballast_force_n);
    ft__td_fpu_leave(&fs);
    return st;
}

/* ---- every speed, on threads ------------------------------------------------------------- */

/* The speeds are independent runs on the shared plan (ft_time_domain_run takes its work
 * arrays from the plan's pool), one point each of the parallel loop. */
typedef struct sweep_ctx {
    ft_time_domain_plan *p;
    ft_time_domain_summary *out;
    ft_time_domain_progress_fn progress;
    void *user;
} sweep_ctx;

static int sweep_speed(void *ctx, size_t i, int worker)
{
    (void)worker;
    sweep_ctx *c = ctx;
    const double V = ft_time_domain_speed_m_s(&c->p->req.speeds, i);
    return (int)ft_time_domain_run(c->p, V, &c->out[i], NULL, NULL);
}

static void sweep_progress(void *ctx, size_t done, size_t n)
{
    const sweep_ctx *c = ctx;
    c->progress(done, n, c->user);
}

ft_status ft_time_domain_run_all(ft_time_domain_plan *p, int n_threads,
                                 ft_time_domain_summary *out)
{
    return ft_time_domain_run_all_progress(p, n_threads, out, NULL, NULL);
}

ft_status ft_time_domain_run_all_progress(ft_time_domain_plan *p, int n_threads,
                                          ft_time_domain_summary *out,
                                          ft_time_domain_progress_fn progress, void *user)
{
    if (!p || !out)
        return p ? ft__td_fail(p, FT_ERR_INVALID, "run_all: summaries are required") : FT_ERR_INVALID;
    sweep_ctx c = {.p = p, .out = out, .progress = progress, .user = user};
    ft__parallel par = {.n = ft_time_domain_speed_count(&p->req.speeds), .n_threads = n_threads,
                        .body = sweep_speed, .ctx = &c,
                        .progress = progress ? sweep_progress : NULL};
    const ft_status st = (ft_status)ft__parallel_for(&par);
    /* a worker's failure: its message (the plan's) into the caller's channel */
    return ft__publish(st, p->errmsg);
}
