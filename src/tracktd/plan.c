/* The two-rail time-domain plan (docs/theory-two-rail-time-domain.md): the request's checks
 * (the one-rail ones, then the wheelset's and the second surface's), the frequency range, mesh
 * size and time step, the absorbing layers and the window, the finite track (mesh.c,
 * assembly.c), the observed sleepers, the plan's queries. */
#include "tracktd/ttd_internal.h"
#include "tracktd/ttd_estimate.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "timedomain/td_mesh.h"
#include "track/track_internal.h"
#include "util/error.h"

ft_status ft__ttd_fail(ft_track_td_plan *p, ft_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (p)
        st = ft__vfail_into(p->errmsg, sizeof p->errmsg, p->lock_ok ? &p->lock : NULL, st, fmt, ap);
    else
        st = ft__vfail(st, fmt, ap);
    va_end(ap);
    return st;
}

const char *ft_track_td_errmsg(const ft_track_td_plan *p)
{
    return p ? p->errmsg : ft_errmsg();
}

const char *ft_track_td_quantity_name(int q)
{
    static const char *const names[FT_TTD_N_QUANTITIES] = {
        "w_seat0_m", "w_seat1_m", "w_centre_m", "heave_m", "roll_rad", "pitch_rad",
        "moment_seat0_nm", "moment_seat1_nm", "moment_centre_nm", "ballast_force_n",
        "moment_crack_nm", "crack_rotation_rad"};
    return q >= 0 && q < FT_TTD_N_QUANTITIES ? names[q] : NULL;
}

/* The one-rail request a two-rail request checks as (one side of the wheelset, rail 0's
 * surface). */
static void one_rail_request(const ft_track_td_request *r, ft_time_domain_request *o)
{
    memset(o, 0, sizeof *o);
    o->speeds = r->speeds;
    o->vehicle = r->wheelset.side;
    o->rail_surface = r->surface[0];
    o->track_length = r->track_length;
    o->dt = r->dt;
    o->f_max_hz = r->f_max_hz;
    o->omega_ref = r->omega_ref;
    o->window_start = r->window_start;
    o->window_end = r->window_end;
    o->run_in = r->run_in;
    o->no_absorbing = r->no_absorbing;
    o->absorbing_length = r->absorbing_length;
    o->absorbing_damping = r->absorbing_damping;
    o->gravity = r->gravity;
    o->elements_per_wavelength = r->elements_per_wavelength;
}

static ft_status check_request(ft_track_td_plan *p, const ft_track_td_request *r)
{
    ft_time_domain_request o;
    one_rail_request(r, &o);
    ft_time_domain_plan *tmp = calloc(1, sizeof *tmp);
    if (!tmp)
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    ft_status st = ft__td_check_request(tmp, &o);
    if (st != FT_OK)
        ft__ttd_fail(p, st, "%s", tmp->errmsg);
    free(tmp);
    if (st != FT_OK)
        return st;
    char err[200];
    if (ft_time_domain_surface_check(&r->surface[1], err, sizeof err) != FT_OK)
        return ft__ttd_fail(p, FT_ERR_INVALID, "rail_surface[1]: %s", err);
    const ft_wheelset *w = &r->wheelset;
    const double nonneg[] = {w->roll_inertia, w->body_roll_inertia, w->primary_spacing,
                             w->contact_gauge};
    const char *names[] = {"roll_inertia", "body_roll_inertia", "primary_spacing",
                           "contact_gauge"};
    for (size_t i = 0; i < sizeof nonneg / sizeof *nonneg; i++)
        if (!(nonneg[i] >= 0.0) || !isfinite(nonneg[i]))
            return ft__ttd_fail(p, FT_ERR_INVALID, "vehicle.%s: must be >= 0 (got %g)", names[i],
                                nonneg[i]);
    if ((r->n_defects && !r->defects) || (r->n_observe && !r->observe))
        return ft__ttd_fail(p, FT_ERR_INVALID, "time domain: n_defects or n_observe > 0 without "
                            "the array");
    if (r->n_observe > 64)
        return ft__ttd_fail(p, FT_ERR_INVALID, "time domain: at most 64 observed sleepers (got "
                            "%zu)", r->n_observe);
    char msg[200] = "";
    st = ft__tr_check_defects(&p->cell, r->defects, r->n_defects, msg, sizeof msg);
    return st == FT_OK ? FT_OK : ft__ttd_fail(p, st, "%s", msg);
}

/* Copies of what the plan keeps: the cell, the defects, the observed sleepers, the profiles. */
static ft_status keep_copies(ft_track_td_plan *p, const ft_track_cell *cell,
                             const ft_track_td_request *rq)
{
    if (ft_track_cell_copy(&p->cell, cell) != FT_OK)
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    p->req = *rq;
    p->req.defects = NULL;
    p->req.observe = NULL;
    if (rq->n_defects) {
        p->defects = malloc(rq->n_defects * sizeof *p->defects);
        if (!p->defects)
            return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        memcpy(p->defects, rq->defects, rq->n_defects * sizeof *p->defects);
        p->req.defects = p->defects;
    }
    if (rq->n_observe) {
        p->observe_req = malloc(rq->n_observe * sizeof *p->observe_req);
        if (!p->observe_req)
            return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        memcpy(p->observe_req, rq->observe, rq->n_observe * sizeof *p->observe_req);
        p->req.observe = p->observe_req;
    }
    for (int r = 0; r < 2; r++) {
        const ft_time_domain_surface *s = &rq->surface[r];
        if (s->kind != FT_TD_SURFACE_MEASURED)
            continue;
        p->profile[r] = malloc(2 * s->profile_n * sizeof *p->profile[r]);
        if (!p->profile[r])
            return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        memcpy(p->profile[r], s->profile_x, s->profile_n * sizeof *p->profile[r]);
        memcpy(p->profile[r] + s->profile_n, s->profile_z, s->profile_n * sizeof *p->profile[r]);
        p->req.surface[r].profile_x = p->profile[r];
        p->req.surface[r].profile_z = p->profile[r] + s->profile_n;
    }
    return FT_OK;
}

/* The highest frequency of interest (the longest span's pinned-pinned frequency, the wheel on
 * its Hertz spring, the shortest wavelength of either surface at the top speed), the layers'
 * damping, the rail's element size and the time step: the one-rail rules. */
static ft_status time_step(ft_track_td_plan *p)
{
    const ft_track_td_request *rq = &p->req;
    const double lam = fmin(ft__td_surface_shortest_wavelength(&rq->surface[0]),
                            ft__td_surface_shortest_wavelength(&rq->surface[1]));
    double spans[64], f_pp = 1000.0;
    const size_t ns = ft_track_cell_span_lengths(&p->cell, spans, 64);
    if (ns > 0)
        f_pp = ft_pinned_pinned_hz(&p->cell.rail, spans[ns - 1], 1);
    p->f_max = rq->f_max_hz > 0.0 ? rq->f_max_hz
                                  : ft__td_auto_f_max(&rq->wheelset.side, p->g, &rq->speeds, lam,
                                                      f_pp);
    ft_time_domain_request o;
    one_rail_request(rq, &o);
    char err[256];
    const ft_status st = ft__td_steps(p->f_max, !(rq->f_max_hz > 0.0), 2, &p->beam, &o, p->abs_len,
                                      &p->abs_damp, &p->h_max, &p->dt, err, sizeof err);
    return st == FT_OK ? FT_OK : ft__ttd_fail(p, st, "%s", err);
}

/* The layers and the window (3 periods from a sleeper near the middle by default), at least a
 * period inside the layers. */
static ft_status layers_and_window(ft_track_td_plan *p)
{
    const ft_track_td_request *rq = &p->req;
    const double P = p->cell.period;
    p->n_cells = (size_t)ceil(rq->track_length / P - 1e-9);
    if (p->n_cells < 1)
        p->n_cells = 1;
    if (p->n_cells > 2000000)
        return ft__ttd_fail(p, FT_ERR_INVALID, "track_length %g m: too many cells",
                            rq->track_length);
    const double L = (double)p->n_cells * P;
    p->length = L;
    ft_time_domain_request o;
    one_rail_request(rq, &o);
    const td_ends e = {&p->abs_len, &p->abs_damp, &p->win0, &p->win1, NULL};
    char err[256];
    const ft_status st = ft__td_ends(&o, L, P, p->cell.sleepers[0].x_centre, &e, err, sizeof err);
    return st == FT_OK ? FT_OK : ft__ttd_fail(p, st, "%s", err);
}

/* The observed sleepers (the request's, else each defect's, else the one nearest the window's
 * centre) and the sleepers centred in the window. */
static ft_status observe(ft_track_td_plan *p)
{
    const ft_track_td_request *rq = &p->req;
    size_t want = rq->n_observe ? rq->n_observe : rq->n_defects;
    p->obs = malloc((want ? want : 1) * sizeof *p->obs);
    p->win = malloc(p->n_place * sizeof *p->win);
    if (!p->obs || !p->win)
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < want; k++) {
        const long j = rq->n_observe ? rq->observe[k] : rq->defects[k].sleeper;
        size_t i = 0;
        while (i < p->n_place && p->place[i].index != j)
            i++;
        if (i == p->n_place) {
            if (!rq->n_observe)
                continue; /* a missing sleeper has no responses */
            return ft__ttd_fail(p, FT_ERR_INVALID, "observe[%zu]: sleeper %ld is not on the finite "
                                "track (missing, or outside sleepers 0 to %zu)", k, j,
                                p->n_cells * p->cell.n_sleepers - 1);
        }
        size_t o = 0;
        while (o < p->n_obs && p->obs[o] != i)
            o++;
        if (o == p->n_obs)
            p->obs[p->n_obs++] = i;
    }
    const double xm = 0.5 * (p->win0 + p->win1);
    if (p->n_obs == 0) {
        size_t best = 0;
        for (size_t i = 1; i < p->n_place; i++)
            if (fabs(p->place[i].xc - xm) < fabs(p->place[best].xc - xm))
                best = i;
        p->obs[p->n_obs++] = best;
    }
    for (size_t i = 0; i < p->n_place; i++)
        if (p->place[i].xc >= p->win0 && p->place[i].xc <= p->win1)
            p->win[p->n_win++] = i;
    return FT_OK;
}

/* The run-in of a speed and its start (ttd_internal.h: the one-rail rule). */
static ft_status check_speeds(ft_track_td_plan *p)
{
    const size_t nsp = ft_time_domain_speed_count(&p->req.speeds);
    for (size_t i = 0; i < nsp; i++) {
        double x0;
        const ft_status st = ft__ttd_start_x(p, ft_time_domain_speed_m_s(&p->req.speeds, i), &x0);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

static ft_status plan_create(ft_track_td_plan *p, const ft_track_cell *cell,
                             const ft_track_td_request *rq)
{
    p->lock_ok = pthread_mutex_init(&p->lock, NULL) == 0;
    if (!cell || !rq)
        return ft__ttd_fail(p, FT_ERR_INVALID, "time domain: cell and request are required");
    char err[256] = "";
    ft_status st = ft_track_cell_validate(cell, err, sizeof err);
    if (st != FT_OK)
        return ft__ttd_fail(p, st, "%s", err);
    if (cell->n_sleepers == 0)
        return ft__ttd_fail(p, FT_ERR_INVALID, "time domain: the cell has no sleeper");
    st = keep_copies(p, cell, rq);
    if (st == FT_OK)
        st = check_request(p, rq);
    if (st != FT_OK)
        return st;
    ft__td_beam_of(&cell->rail, &p->beam);
    p->eta_rail = cell->rail.loss_factor;
    p->g = rq->gravity > 0.0 ? rq->gravity : 9.81;
    st = layers_and_window(p);
    if (st == FT_OK)
        st = time_step(p);
    if (st == FT_OK)
        st = ft__ttd_mesh(p);
    if (st == FT_OK)
        st = ft__ttd_assemble(p);
    if (st == FT_OK)
        st = observe(p);
    if (st == FT_OK)
        st = check_speeds(p);
    return st;
}

ft_status ft_track_td_plan_create(ft_track_td_plan **out, const ft_track_cell *cell,
                                  const ft_track_td_request *rq)
{
    *out = NULL;
    ft__error_clear();
    ft_track_td_plan *p = calloc(1, sizeof *p);
    if (!p)
        return ft__fail(FT_ERR_NOMEM, "out of memory");
    const ft_status st = plan_create(p, cell, rq);
    if (st != FT_OK) {
        ft__publish(st, p->errmsg);
        ft_track_td_plan_destroy(p);
        return st;
    }
    *out = p;
    return FT_OK;
}

void ft_track_td_plan_info_get(const ft_track_td_plan *p, ft_track_td_plan_info *info)
{
    memset(info, 0, sizeof *info);
    if (!p)
        return;
    info->track_length = p->length;
    info->n_cells = p->n_cells;
    info->n_sleepers = p->n_place;
    info->split = p->split;
    for (int r = 0; r < p->n_rails; r++)
        info->n_elements += p->n_elem[r] * (p->split ? 2 : 1);
    for (int k = 0; k < p->n_sys; k++)
        info->n_dofs += p->sys[k]->n_dof;
    info->element_max = p->element_max;
    info->f_max_hz = p->f_max;
    info->dt_s = p->dt;
    info->absorbing_length = p->abs_len;
    info->window_start = p->win0;
    info->window_end = p->win1;
    info->n_observe = p->n_obs;
}

void ft_track_td_observed(const ft_track_td_plan *p, long *sleeper, double *x_m)
{
    for (size_t o = 0; p && o < p->n_obs; o++) {
        if (sleeper)
            sleeper[o] = p->place[p->obs[o]].index;
        if (x_m)
            x_m[o] = p->place[p->obs[o]].xc;
    }
}

void ft_track_td_plan_destroy(ft_track_td_plan *p)
{
    if (!p)
        return;
    ft_track_cell_free(&p->cell);
    FT__FREE_ALL(p->defects, p->observe_req, p->profile[0], p->profile[1]);
    for (int r = 0; r < 2; r++)
        free(p->node_x[r]);
    free(p->shapes);
    for (size_t i = 0; i < p->n_types; i++)
        ft__ttd_type_free(&p->types[i]);
    free(p->types);
    free(p->place);
    for (int k = 0; k < 2; k++) {
        ft_time_domain_plan_destroy(p->sys[k]);
        for (int r = 0; r < 2; r++) {
            free(p->rail[k][r].dw); /* and dp */
            free(p->rail[k][r].elem);
        }
    }
    free(p->obs);
    free(p->win);
    if (p->lock_ok)
        pthread_mutex_destroy(&p->lock);
    free(p);
}

/* ---- the estimate (ft__ttd_estimate, ttd_estimate.h) ------------------------------------- */

/* Bytes a degree of freedom of the finite two-rail track (its systems' band-stored matrices
 * and static factor, the rails' arrays) and what a further thread's run holds again, and the
 * operations a dof and time step: the one-rail figures (timedomain/mesh.c), measured again on
 * the two-rail plans (tests/run/test_estimate.c, docs/estimates.md). */
#define TTD_BYTES_PER_DOF 800.0
#define TTD_RUN_BYTES_PER_DOF 400.0
#define TTD_OPS_PER_DOF_STEP 24.0
#define TTD_OPS_PER_DOF_PLAN 2000.0

/* The own dofs of the cell's sleepers (their super-elements built as the plan builds them,
 * default bed and all: a type is small, its size bounded by FT__TD_MAX_F_MAX_HZ), -1 out of
 * memory. */
static double own_dofs_per_cell(const ft_track_td_plan *p, double *nf)
{
    double own = 0.0;
    *nf = 0.0;
    const int nper = p->req.elements_per_wavelength ? p->req.elements_per_wavelength : 8;
    for (size_t i = 0; i < p->cell.n_sleepers; i++) {
        ft_track_sleeper t = p->cell.sleepers[i];
        if (t.body.n_bed == 0) {
            t.body.n_bed = 1;
            t.body.bed[0].from = -0.5 * t.body.length;
            t.body.bed[0].to = 0.5 * t.body.length;
        }
        ttd_type ty;
        if (ft__ttd_type_build(&ty, &t, p->f_max, nper) != 0) {
            ft__ttd_type_free(&ty);
            return -1.0;
        }
        own += (double)(ty.var[TTD_COUPLED].n - ty.var[TTD_COUPLED].nk);
        *nf += (double)t.n_fasteners;
        ft__ttd_type_free(&ty);
    }
    return own;
}

/* The sizes the plan would have, in floating point (ft__ttd_mesh: each rail's nodes over the
 * track at h_max plus its key points, 2 dofs a node; the sleepers' own dofs), and a run at
 * every speed (ft__ttd_start_x's steps). */
static ft_status estimate_sizes(ft_track_td_plan *p, ft__estimate *e)
{
    double nf = 0.0;
    const double own = own_dofs_per_cell(p, &nf);
    if (own < 0.0)
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    const double nc = (double)p->n_cells, P = p->cell.period;
    e->nodes = 2.0 * (1.0 + 5.0 + nc * nf + p->length / p->h_max);
    const double dofs = 2.0 * e->nodes + nc * own;
    e->bytes = TTD_BYTES_PER_DOF * dofs;
    e->run_bytes = TTD_RUN_BYTES_PER_DOF * dofs;
    double steps = 0.0;
    const size_t nsp = ft_time_domain_speed_count(&p->req.speeds);
    for (size_t i = 0; i < nsp; i++) {
        const double V = ft_time_domain_speed_m_s(&p->req.speeds, i);
        const double run_in = p->req.run_in > 0.0 ? p->req.run_in : fmax(2.0 * P, 0.3 * V);
        steps += V > 0.0 ? (p->win1 - p->win0 + run_in) / (V * p->dt) : 0.1 / p->dt;
    }
    e->steps = steps;
    e->work = TTD_OPS_PER_DOF_STEP * dofs * steps + TTD_OPS_PER_DOF_PLAN * dofs;
    return FT_OK;
}

ft_status ft__ttd_estimate(const ft_track_cell *cell, const ft_track_td_request *rq,
                           ft__estimate *e)
{
    memset(e, 0, sizeof *e);
    if (!cell || !rq || cell->n_sleepers == 0)
        return ft__fail(FT_ERR_INVALID, "time domain: a cell with sleepers and a request are "
                        "required");
    ft_track_td_plan *p = calloc(1, sizeof *p);
    if (!p)
        return ft__fail(FT_ERR_NOMEM, "out of memory");
    p->cell = *cell; /* shallow: read only, never freed here */
    p->req = *rq;
    ft__td_beam_of(&cell->rail, &p->beam);
    p->g = rq->gravity > 0.0 ? rq->gravity : 9.81;
    ft_status st = check_request(p, rq);
    if (st == FT_OK)
        st = layers_and_window(p);
    if (st == FT_OK)
        st = time_step(p);
    if (st == FT_OK)
        st = estimate_sizes(p, e);
    free(p);
    return st;
}
