/* Prescribed forces on the finite two-rail track (docs/theory-two-rail-time-domain.md,
 * "Cross-checks"): a force history of a load kind, fixed or moving; the stationary harmonic
 * force to its steady state (the one-rail loop, timedomain/force.c); the static load with the
 * sleepers' responses. No wheelset, no gravity. */
#include "tracktd/ttd_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/error.h"

/* The force on each rail per unit load of a kind (track.h). */
static void kind_amplitudes(ft_track_load_kind kind, double c[2])
{
    c[0] = kind == FT_LOAD_RAIL1 ? 0.0 : 1.0;
    c[1] = kind == FT_LOAD_RAIL0 ? 0.0 : (kind == FT_LOAD_OUT_OF_PHASE ? -1.0 : 1.0);
}

/* A load kind at x: its points on both rails. */
typedef struct ttd_load {
    double c[2];
    ttd_point pt[2];
} ttd_load;

static void load_at(const ft_track_td_plan *p, ttd_load *l, double x, int moved)
{
    for (int j = 0; j < 2; j++)
        ft__ttd_point(p, j, x, moved ? &l->pt[j] : NULL, 1, &l->pt[j]);
}

/* The load F of the kind applied to the predictor x of every system. */
static void apply_load(ttd_run *r, const ttd_load *l, double F)
{
    for (int j = 0; j < 2; j++)
        if (l->c[j] != 0.0)
            ft__ttd_add_force(r, &l->pt[j], j, l->c[j] * F);
}

/* The static correction between the load's point on a rail and a response point there (both
 * in one element of that rail). */
static double bubble_at(const ft_track_td_plan *p, const ttd_load *l, const ttd_point *pr, int rail)
{
    const point_shape *a = &l->pt[rail].ps[0], *b = &pr->ps[0];
    if (l->c[rail] == 0.0 || a->e != b->e)
        return 0.0;
    const ft_time_domain_plan *v = &p->view[0][p->split ? 0 : rail];
    return l->c[rail] * ft__td_bubble(&p->beam, v->shapes[v->elem[a->e].shape].L, a->xi, b->xi);
}

/* The deflection of rail j at the point pr in the current state, static correction of the
 * load F included. */
static double w_at(const ttd_run *r, const ttd_load *l, const ttd_point *pr, int j, double F)
{
    double *u[2] = {r->R[0].u, r->R[1].u};
    return ft__ttd_w(r, pr, j, u) + bubble_at(r->p, l, pr, j) * F;
}

/* One step under the load F: predictor, the load, update. */
static void load_step(ttd_run *r, const ttd_load *l, double F)
{
    ft__ttd_predict(r, 0);
    apply_load(r, l, F);
    ft__ttd_advance(r);
}

static ft_status force_checks(ft_track_td_plan *p, const ft_track_td_force_request *fq, double dt)
{
    const double V = fq->speed_m_s;
    if (!(V >= 0.0) || !isfinite(V) || !isfinite(fq->dt_s) || fq->dt_s < 0.0 || fq->n_steps == 0
        || (fq->n_response && !fq->response) || (unsigned)fq->kind > FT_LOAD_OUT_OF_PHASE)
        return ft__ttd_fail(p, FT_ERR_INVALID, "force run: need a load kind, speed >= 0, dt >= 0, "
                            "n_steps >= 1 and the response points");
    if (dt > 1.0 / (MIN_STEPS_PER_PERIOD * p->f_max))
        return ft__ttd_fail(p, FT_ERR_INVALID, "force run: dt = %g s is too large for f_max = %g "
                            "Hz (at most %g s)", dt, p->f_max,
                            1.0 / (MIN_STEPS_PER_PERIOD * p->f_max));
    if (V * dt > 0.5 * p->element_max)
        return ft__ttd_fail(p, FT_ERR_INVALID, "force run: the force would cross half an element "
                            "(%g m) per step", p->element_max);
    const double x_end = fq->x_force + V * dt * (double)fq->n_steps;
    if (!(fq->x_force >= 0.0) || !(x_end <= p->length))
        return ft__ttd_fail(p, FT_ERR_INVALID, "force run: the force travels over [%g, %g] m, "
                            "outside the track [0, %g] m", fq->x_force, x_end, p->length);
    for (size_t j = 0; j < fq->n_response; j++)
        if (!(fq->response[j].x >= 0.0 && fq->response[j].x <= p->length)
            || (fq->response[j].rail != 0 && fq->response[j].rail != 1))
            return ft__ttd_fail(p, FT_ERR_INVALID, "force run: response %zu is not a point of a "
                                "rail on the track [0, %g] m", j, p->length);
    return FT_OK;
}

/* The records of step s: each rail under the force, the fixed points. */
static void force_record(const ttd_run *r, const ttd_load *l, const ttd_point *pr,
                         const ft_track_td_force_request *fq, double F, size_t s, double *w_load,
                         double *w_resp)
{
    for (int j = 0; w_load && j < 2; j++)
        w_load[2 * s + (size_t)j] = w_at(r, l, &l->pt[j], j, F);
    for (size_t i = 0; w_resp && i < fq->n_response; i++)
        w_resp[s * fq->n_response + i] = w_at(r, l, &pr[i], fq->response[i].rail, F);
}

static ft_status force_run(ft_track_td_plan *p, const ft_track_td_force_request *fq,
                           double *w_load, double *w_resp)
{
    const double dt = fq->dt_s > 0.0 ? fq->dt_s : p->dt;
    ft_status st = force_checks(p, fq, dt);
    if (st != FT_OK)
        return st;
    const size_t nr = fq->n_response;
    ttd_point *pr = malloc((nr ? nr : 1) * sizeof *pr);
    if (!pr)
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    ttd_run r;
    st = ft__ttd_run_init(&r, p, dt, fq->omega_ref > 0.0 ? fq->omega_ref : 2.0 * M_PI * 100.0);
    if (st != FT_OK) {
        free(pr);
        return st;
    }
    for (size_t i = 0; i < nr; i++)
        ft__ttd_point(p, fq->response[i].rail, fq->response[i].x, NULL, 0, &pr[i]);
    ttd_load l;
    kind_amplitudes(fq->kind, l.c);
    load_at(p, &l, fq->x_force, 0);
    const double F0 = fq->force_n != 0.0 ? fq->force_n : 1.0;
    double F = fq->force ? fq->force(0.0, fq->user) : F0;
    const int rails[2] = {0, 1};
    const double Fs[2] = {l.c[0] * F, l.c[1] * F};
    st = ft__ttd_start(&r, 0.0, l.pt, rails, Fs, 2);
    if (st == FT_OK)
        force_record(&r, &l, pr, fq, F, 0, w_load, w_resp);
    for (size_t s = 1; s <= fq->n_steps && st == FT_OK; s++) {
        const double t1 = (double)s * dt;
        load_at(p, &l, fq->x_force + fq->speed_m_s * t1, 1);
        F = fq->force ? fq->force(t1, fq->user) : F0;
        if (!isfinite(F)) {
            st = ft__ttd_fail(p, FT_ERR_INVALID, "force run: the force is not finite at t = %g s",
                              t1);
            break;
        }
        load_step(&r, &l, F);
        force_record(&r, &l, pr, fq, F, s, w_load, w_resp);
    }
    ft__ttd_run_free(&r);
    free(pr);
    return st;
}

ft_status ft_track_td_force_run(ft_track_td_plan *p, const ft_track_td_force_request *fq,
                                double *w_load, double *w_response)
{
    if (!p || !fq)
        return p ? ft__ttd_fail(p, FT_ERR_INVALID, "force run: the request is required")
                 : ft__fail(FT_ERR_INVALID, "force run: no plan");
    fpu_state fs;
    ft__td_fpu_enter(&fs);
    const ft_status st = force_run(p, fq, w_load, w_response);
    ft__td_fpu_leave(&fs);
    return st;
}

/* ---- stationary harmonic force ------------------------------------------------------------ */

typedef struct harmonic_ctx {
    ttd_run *r;
    const ttd_load *l;
    const ttd_point *pr;
    int rail;
} harmonic_ctx;

static int harmonic_step(void *ctx, double F)
{
    const harmonic_ctx *c = ctx;
    load_step(c->r, c->l, F);
    return 0;
}

static double harmonic_response(void *ctx, double F)
{
    const harmonic_ctx *c = ctx;
    return w_at(c->r, c->l, c->pr, c->rail, F);
}

static ft_status harmonic_run(ft_track_td_plan *p, const ft_track_td_harmonic *hq,
                              ft_time_domain_harmonic_result *res)
{
    memset(res, 0, sizeof *res);
    const double f = hq->f_hz;
    if (!(f > 0.0) || !isfinite(f) || f > p->f_max * (1.0 + 1e-12))
        return ft__ttd_fail(p, FT_ERR_INVALID, "harmonic: f = %g Hz must be in (0, f_max = %g Hz]",
                            f, p->f_max);
    if (!(hq->x_force >= 0.0 && hq->x_force <= p->length)
        || !(hq->response.x >= 0.0 && hq->response.x <= p->length)
        || (hq->response.rail != 0 && hq->response.rail != 1)
        || (unsigned)hq->kind > FT_LOAD_OUT_OF_PHASE)
        return ft__ttd_fail(p, FT_ERR_INVALID, "harmonic: a load kind and points of a rail on the "
                            "track [0, %g] m are needed", p->length);
    td_harmonic_loop h;
    ft_status st = ft__td_harmonic_setup(p->sys[0], f, hq->steps_per_period, hq->amplitude_n,
                                         hq->omega_ref, hq->tolerance, hq->max_time_s, &h);
    if (st != FT_OK)
        return ft__ttd_fail(p, st, "%s", p->sys[0]->errmsg);
    ttd_run r;
    st = ft__ttd_run_init(&r, p, 1.0 / f / h.spp, h.wref);
    if (st != FT_OK)
        return st;
    ttd_load l;
    kind_amplitudes(hq->kind, l.c);
    load_at(p, &l, hq->x_force, 0);
    ttd_point pr;
    ft__ttd_point(p, hq->response.rail, hq->response.x, NULL, 0, &pr);
    harmonic_ctx c = {&r, &l, &pr, hq->response.rail};
    h.step = harmonic_step;
    h.response = harmonic_response;
    h.ctx = &c;
    st = ft__td_harmonic_loop(&h, res);
    ft__ttd_run_free(&r);
    return st == FT_OK ? FT_OK : ft__ttd_fail(p, st, "harmonic: out of memory");
}

ft_status ft_track_td_harmonic_run(ft_track_td_plan *p, const ft_track_td_harmonic *hq,
                                   ft_time_domain_harmonic_result *res)
{
    if (!p || !hq || !res)
        return p ? ft__ttd_fail(p, FT_ERR_INVALID, "harmonic: request and result are required")
                 : ft__fail(FT_ERR_INVALID, "harmonic: no plan");
    fpu_state fs;
    ft__td_fpu_enter(&fs);
    const ft_status st = harmonic_run(p, hq, res);
    ft__td_fpu_leave(&fs);
    return st;
}

/* ---- static load -------------------------------------------------------------------------- */

/* The static state as a run's state: the static factor of each system, the load's forces. */
static ft_status static_state(ft_track_td_plan *p, ttd_run *r, const ttd_load *l, double F)
{
    if (ft__ttd_run_scratch(r, p, 0.0, 1.0) != FT_OK)
        return FT_ERR_NOMEM;
    for (int k = 0; k < p->n_sys; k++) {
        td_run *R = &r->R[k];
        const ft_time_domain_plan *sp = p->sys[k];
        R->p = sp;
        R->n = sp->n_dof;
        R->mem = calloc(3 * sp->n_dof + sp->Kst.work_len, sizeof *R->mem);
        r->n++;
        if (!R->mem)
            return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        R->u = R->mem;
        R->pp = R->u + sp->n_dof; /* at rest: p = a0 u, q = a1 u with a0 = a1 = 0 */
        R->qq = R->pp + sp->n_dof;
        double fl[2][2];
        ft__ttd_family_loads(p, l->c[0] * F, l->c[1] * F, fl);
        const point_shape *ps = &l->pt[0].ps[k];
        for (int m = 0; m < 4; m++)
            if (ps->dof[m] >= 0)
                R->u[ps->dof[m]] += fl[k][0] * ps->N[m];
        if (!p->split) {
            ps = &l->pt[1].ps[k];
            for (int m = 0; m < 4; m++)
                if (ps->dof[m] >= 0)
                    R->u[ps->dof[m]] += fl[k][1] * ps->N[m];
        }
        ft__td_factor_solve(&sp->Kst, R->u, R->qq + sp->n_dof);
    }
    return FT_OK;
}

static void static_free(ttd_run *r)
{
    for (int k = 0; k < r->n; k++)
        free(r->R[k].mem);
    free(r->loc);
}

ft_status ft_track_td_static(ft_track_td_plan *p, ft_track_load_kind kind, double x_force,
                             double force_n, const ft_track_point *resp, size_t n_resp, double *w,
                             const long *sleepers, size_t n_sl, double *sl_out)
{
    if (!p)
        return ft__fail(FT_ERR_INVALID, "static: no plan");
    if ((unsigned)kind > FT_LOAD_OUT_OF_PHASE || !(x_force >= 0.0 && x_force <= p->length)
        || !isfinite(force_n) || (n_resp && (!resp || !w)) || (n_sl && (!sleepers || !sl_out)))
        return ft__ttd_fail(p, FT_ERR_INVALID, "static: a load kind on the track [0, %g] m and the "
                            "output arrays are needed", p->length);
    ttd_load l;
    kind_amplitudes(kind, l.c);
    load_at(p, &l, x_force, 0);
    ttd_run r;
    ft_status st = static_state(p, &r, &l, force_n);
    for (size_t i = 0; st == FT_OK && i < n_resp; i++) {
        if (!(resp[i].x >= 0.0 && resp[i].x <= p->length) || (resp[i].rail != 0 && resp[i].rail != 1)) {
            st = ft__ttd_fail(p, FT_ERR_INVALID, "static: response %zu is not a point of a rail on "
                              "the track", i);
            break;
        }
        ttd_point pr;
        ft__ttd_point(p, resp[i].rail, resp[i].x, NULL, 0, &pr);
        w[i] = w_at(&r, &l, &pr, resp[i].rail, force_n);
    }
    for (size_t i = 0; st == FT_OK && i < n_sl; i++) {
        size_t k = 0;
        while (k < p->n_place && p->place[k].index != sleepers[i])
            k++;
        if (k == p->n_place) {
            st = ft__ttd_fail(p, FT_ERR_INVALID, "static: sleeper %ld is not on the finite track",
                              sleepers[i]);
            break;
        }
        ft__ttd_sleeper_eval(&r, &p->place[k], sl_out + i * FT_TTD_N_QUANTITIES);
    }
    static_free(&r);
    return st;
}
