/* The time-domain plan (docs/theory-time-domain.md): the checks of the request, the absorbing
 * layers and the result window, the finite track (mesh.c, assembly.c), the plan's queries;
 * the ballast settlement helpers. */
#include "timedomain/td_mesh.h"

#include "model/model_internal.h"
#include "util/util.h"
#include "util/error.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

ft_status ft__td_fail(ft_time_domain_plan *p, ft_status st, const char *fmt, ...)
{
    if (!p)
        return st;
    va_list ap;
    va_start(ap, fmt);
    st = ft__vfail_into(p->errmsg, sizeof p->errmsg, p->lock_ok ? &p->lock : NULL, st, fmt, ap);
    va_end(ap);
    return st;
}

const char *ft_time_domain_errmsg(const ft_time_domain_plan *p)
{
    return p ? p->errmsg : ft_errmsg(); /* no plan: the thread's last message */
}

size_t ft_time_domain_speed_count(const ft_time_domain_speeds *s)
{
    if (!s || !isfinite(s->min) || !isfinite(s->max) || s->min < 0.0 || s->max < s->min)
        return 0;
    if (s->max == s->min)
        return 1;
    if (!(s->step > 0.0) || !isfinite(s->step))
        return 0;
    const double n = floor((s->max - s->min) / s->step + 1e-9);
    if (n > 1e7)
        return 0;
    return (size_t)n + 1;
}

double ft_time_domain_speed_m_s(const ft_time_domain_speeds *s, size_t i)
{
    const double v = s->min + (s->max > s->min ? (double)i * s->step : 0.0);
    return s->unit == FT_TD_SPEED_KM_H ? v / 3.6 : v;
}

size_t ft__td_find_element(const ft_time_domain_plan *p, double x, size_t hint, double *xi)
{
    size_t e = hint < p->n_elem ? hint : 0;
    const double *nx = p->node_x;
    if (x < nx[e] || x > nx[e + 1]) {
        if (x <= nx[0]) {
            e = 0;
        } else if (x >= nx[p->n_nodes - 1]) {
            e = p->n_elem - 1;
        } else if (x > nx[e + 1] && e + 2 < p->n_nodes && x <= nx[e + 2]) {
            e++;
        } else {
            e = ft__td_bracket(nx, p->n_nodes, x);
        }
    }
    const double L = nx[e + 1] - nx[e];
    double t = (x - nx[e]) / L;
    if (t < 0.0)
        t = 0.0;
    if (t > 1.0)
        t = 1.0;
    *xi = t;
    return e;
}

ft_status ft__td_check_request(ft_time_domain_plan *p, const ft_time_domain_request *r)
{
    const ft_time_domain_vehicle *v = &r->vehicle;
    if (!(v->wheel_mass > 0.0) || !isfinite(v->wheel_mass))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: wheel_mass must be > 0 (got %g kg)",
                       v->wheel_mass);
    if (!(v->body_mass >= 0.0) || !isfinite(v->body_mass))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: body_mass must be >= 0 (got %g kg)",
                       v->body_mass);
    if (v->body_mass > 0.0 && (!(v->primary_stiffness > 0.0) || !isfinite(v->primary_stiffness)))
        return ft__td_fail(p, FT_ERR_INVALID,
                       "vehicle: primary_stiffness must be > 0 to carry a body (got %g N/m)",
                       v->primary_stiffness);
    if (!(v->primary_damping >= 0.0) || !isfinite(v->primary_damping))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: primary_damping must be >= 0 (got %g N s/m)",
                       v->primary_damping);
    if (!(v->hertz_constant > 0.0) || !isfinite(v->hertz_constant))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: hertz_constant must be > 0 (got %g N/m^1.5)",
                       v->hertz_constant);
    char err[200];
    if (ft_time_domain_surface_check(&r->rail_surface, err, sizeof err) != FT_OK)
        return ft__td_fail(p, FT_ERR_INVALID, "%s", err);
    if (r->track_length == 0.0) /* a one-rail plan has chosen it by now (plan_create) */
        return ft__td_fail(p, FT_ERR_INVALID, "track_length is required with two rails (one rail "
                           "chooses it from the track's decay)");
    if (!(r->track_length > 0.0) || !isfinite(r->track_length))
        return ft__td_fail(p, FT_ERR_INVALID, "track_length must be > 0 (got %g m)", r->track_length);
    if (ft_time_domain_speed_count(&r->speeds) == 0)
        return ft__td_fail(p, FT_ERR_INVALID,
                       "speeds: need 0 <= min <= max and step > 0 when max > min (got %g, %g, %g)",
                       r->speeds.min, r->speeds.max, r->speeds.step);
    const double nonneg[] = {r->dt, r->f_max_hz, r->omega_ref, r->run_in, r->run_in_s,
                             r->absorbing_length, r->absorbing_damping, r->gravity};
    const char *names[] = {"dt", "f_max_hz", "omega_ref", "run_in", "run_in_s",
                           "absorbing_length", "absorbing_damping", "gravity"};
    for (size_t i = 0; i < sizeof nonneg / sizeof *nonneg; i++)
        if (!(nonneg[i] >= 0.0) || !isfinite(nonneg[i]))
            return ft__td_fail(p, FT_ERR_INVALID, "%s must be >= 0 (got %g)", names[i], nonneg[i]);
    if (!isfinite(r->window_start) || !isfinite(r->window_end))
        return ft__td_fail(p, FT_ERR_INVALID, "window_start and window_end must be finite");
    if (r->elements_per_wavelength != 0 && r->elements_per_wavelength < 4)
        return ft__td_fail(p, FT_ERR_INVALID, "elements_per_wavelength must be >= 4 (got %d)",
                       r->elements_per_wavelength);
    if (r->n_defects && !r->defects)
        return ft__td_fail(p, FT_ERR_INVALID, "defects: n_defects > 0 but no array");
    return FT_OK;
}

/* The finite track: mesh, then matrices and the static factor (td_mesh.h). */
static ft_status build(ft_time_domain_plan *p)
{
    td_mesh m;
    ft_status st = ft__td_mesh_build(p, &m);
    if (st == FT_OK)
        st = ft__td_assemble(p, &m);
    ft__td_mesh_free(&m);
    return st;
}

static ft_status plan_create(ft_time_domain_plan **out, const ft_cell *cell,
                             const ft_time_domain_request *rq)
{
    *out = NULL;
    ft_time_domain_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    *out = p;
    p->lock_ok = pthread_mutex_init(&p->lock, NULL) == 0;
    if (!cell || !rq)
        return ft__td_fail(p, FT_ERR_INVALID, "time domain: cell and request are required");
    ft_status st = ft_cell_validate(cell, p->errmsg, sizeof p->errmsg);
    if (st != FT_OK)
        return st;
    /* track_length 0: chosen from the decay below, once the rest of the request is checked */
    ft_time_domain_request chk = *rq;
    if (chk.track_length == 0.0)
        chk.track_length = cell->period;
    st = ft__td_check_request(p, &chk);
    if (st != FT_OK)
        return st;
    st = ft_cell_copy(&p->cell, cell);
    if (st != FT_OK)
        return ft__td_fail(p, st, "out of memory");
    p->req = *rq;
    ft__td_start_mode(p, &p->cell, rq);
    if (rq->track_length == 0.0) {
        p->auto_length = p->prerun_ok = 1;
        st = ft__td_auto_track_length(p, &p->cell, rq, &p->req.track_length);
        if (st != FT_OK)
            return st;
    }
    p->req.defects = NULL;
    if (rq->n_defects) {
        p->defects = malloc(rq->n_defects * sizeof *p->defects);
        if (!p->defects)
            return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        memcpy(p->defects, rq->defects, rq->n_defects * sizeof *p->defects);
        p->req.defects = p->defects;
    }
    if (rq->rail_surface.kind == FT_TD_SURFACE_MEASURED) {
        const size_t n = rq->rail_surface.profile_n;
        p->profile = malloc(2 * n * sizeof *p->profile);
        if (!p->profile)
            return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        memcpy(p->profile, rq->rail_surface.profile_x, n * sizeof *p->profile);
        memcpy(p->profile + n, rq->rail_surface.profile_z, n * sizeof *p->profile);
        p->req.rail_surface.profile_x = p->profile;
        p->req.rail_surface.profile_z = p->profile + n;
    }
    const ft_rail *r = &cell->rail;
    ft__td_beam_of(r, &p->beam);
    p->eta_rail = r->loss_factor;
    p->g = rq->gravity > 0.0 ? rq->gravity : 9.81;

    /* absorbing layers and window (before the mesh: the layers enter the damping matrix) */
    const double P = cell->period;
    const double Lt = (double)(size_t)ceil(p->req.track_length / P - 1e-9) * P;
    const td_ends e = {&p->abs_len, &p->abs_damp, &p->win0, &p->win1, &p->auto_window};
    char err[256];
    st = ft__td_ends(&p->req, Lt, P, cell->continuous ? 0.0 : cell->bodies[0].x[0], &e, err, sizeof err);
    if (st != FT_OK)
        return ft__td_fail(p, st, "%s", err);
    st = build(p);
    /* every speed of the request must fit the track before anything runs */
    const size_t nsp = ft_time_domain_speed_count(&rq->speeds);
    for (size_t i = 0; st == FT_OK && i < nsp; i++) {
        double x0;
        st = ft__td_check_speed(p, ft_time_domain_speed_m_s(&rq->speeds, i), &x0);
    }
    return st;
}

/* The one way to fail (status.h): NULL and the message in the thread's channel. */
ft_status ft_time_domain_plan_create(ft_time_domain_plan **out, const ft_cell *cell,
                                     const ft_time_domain_request *request)
{
    ft_time_domain_plan *p = NULL;
    ft__error_clear();
    const ft_status st = plan_create(&p, cell, request);
    if (st != FT_OK) {
        ft__publish(st, p && p->errmsg[0] ? p->errmsg : ft_errmsg());
        ft_time_domain_plan_destroy(p);
        p = NULL;
    }
    *out = p;
    return st;
}

void ft_time_domain_plan_info_get(const ft_time_domain_plan *p, ft_time_domain_plan_info *info)
{
    memset(info, 0, sizeof *info);
    if (!p)
        return;
    info->track_length = p->length;
    info->n_cells = p->n_cells;
    info->n_supports = p->n_supports;
    info->n_elements = p->n_elem;
    info->n_dofs = p->n_dof;
    info->element_max = p->element_max;
    info->f_max_hz = p->f_max;
    info->dt_s = p->dt;
    info->absorbing_length = p->abs_len;
    info->window_start = p->win0;
    info->window_end = p->win1;
}

void ft_time_domain_plan_destroy(ft_time_domain_plan *p)
{
    if (!p)
        return;
    ft_cell_free(&p->cell);
    ft__law_table_free(&p->laws);
    FT__FREE_ALL(p->defects, p->profile, p->node_x, p->elem, p->shapes, p->hang, p->sup, p->mx);
    ft__td_pattern_free(&p->pat);
    FT__FREE_ALL(p->K, p->M, p->Cv, p->Ce, p->f_grav);
    ft__td_factor_free(&p->Kst);
    free(p->ord.perm);
    free(p->ord.seg);
    ft__td_dia_free(&p->dia);
    free(p->Md);
    free(p->decay_db);
    if (p->lock_ok)
        pthread_mutex_destroy(&p->lock);
    free(p);
}

/* ---- ballast settlement (docs/theory-time-domain.md, "Settlement") ------------------------- */

#define HETTLER_S 9.5e-4        /* mm / kN^1.6, seed 001 eq. 3 */
#define HETTLER_C 0.43
#define HANGING_THRESHOLD 1e-6  /* m */

ft_status ft_time_domain_hettler(const double *force_n, size_t n, double n_cycles,
                                 double s_mm_per_kn16, double c, double *settlement_m)
{
    if ((n && (!force_n || !settlement_m)) || !isfinite(n_cycles) || !(n_cycles >= 1.0)
        || !isfinite(s_mm_per_kn16) || !(s_mm_per_kn16 >= 0.0) || !isfinite(c) || !(c >= 0.0))
        return FT_ERR_INVALID;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(force_n[i]))
            return FT_ERR_INVALID;
    const double s = s_mm_per_kn16 > 0.0 ? s_mm_per_kn16 : HETTLER_S;
    const double cc = c > 0.0 ? c : HETTLER_C;
    const double growth = 1.0 + cc * log(n_cycles);
    for (size_t i = 0; i < n; i++) {
        const double f_kn = fmax(force_n[i], 0.0) * 1e-3;
        settlement_m[i] = 1e-3 * s * pow(f_kn, 1.6) * growth;
    }
    return FT_OK;
}

ft_status ft_time_domain_hanging_defects(const double *x_m, const double *settlement_m, size_t n,
                                         double threshold_m, ft_time_domain_defect *defects,
                                         size_t *n_defects)
{
    if (!n_defects)
        return FT_ERR_INVALID;
    *n_defects = 0;
    if (n && (!x_m || !settlement_m || !defects))
        return FT_ERR_INVALID;
    if (!isfinite(threshold_m) || !(threshold_m >= 0.0))
        return FT_ERR_INVALID;
    const double thr = threshold_m > 0.0 ? threshold_m : HANGING_THRESHOLD;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x_m[i]) || !isfinite(settlement_m[i]) || (i && !(x_m[i] > x_m[i - 1])))
            return FT_ERR_INVALID;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        double lo = INFINITY;
        if (i > 0)
            lo = settlement_m[i - 1];
        if (i + 1 < n)
            lo = fmin(lo, settlement_m[i + 1]);
        if (!isfinite(lo))
            continue; /* a single support: nothing to hang from */
        const double d = settlement_m[i] - lo;
        if (d > thr) {
            memset(&defects[k], 0, sizeof defects[k]);
            defects[k].kind = FT_TD_DEFECT_HANGING;
            defects[k].x = x_m[i];
            defects[k].settlement = d;
            k++;
        }
    }
    *n_defects = k;
    return FT_OK;
}
