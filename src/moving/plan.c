/* floqtrack — plan / execute for moving loads on a continuous foundation: region map,
 * boundary polylines, critical speeds, cut-on frequencies and the damped response map over a
 * (V, f) grid. */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "moving_internal.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/util.h"

#define KNOWN_OUTPUTS                                                                          \
    (FT_MOVING_OUT_REGIONS | FT_MOVING_OUT_BOUNDARIES | FT_MOVING_OUT_CRITICAL |               \
     FT_MOVING_OUT_RESPONSE)
#define DEFAULT_BOUNDARY_POINTS 201
#define DEFAULT_FORCE_N 1.0 /* the load amplitude of the response map (moving_load.h) */
#define DEFAULT_OUTPUTS (FT_MOVING_OUT_REGIONS | FT_MOVING_OUT_BOUNDARIES | FT_MOVING_OUT_CRITICAL)
#define MAX_REFINE_DEPTH 16

struct ft_moving_continuous_plan {
    ft__mv_model model;
    ft__mv_branches br;
    size_t n_speeds;
    size_t n_freq;
    double *speeds;          /* m/s                                                        */
    double *freqs;           /* Hz                                                         */
    unsigned outputs;
    size_t boundary_points;
    double force_n;
    int n_threads;           /* of the maps (their rows: the speeds)                       */
    char err[256];
};

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
/* The message into err and into the thread's channel (util/error.h). */
static ft_status set_err(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft__vfail(FT_ERR_INVALID, fmt, ap);
    va_end(ap);
    if (err && errlen > 0)
        snprintf(err, errlen, "%s", ft_errmsg());
    return FT_ERR_INVALID;
}

static ft_status check_axis(const char *what, const char *unit, const double *list, size_t n,
                            double lo, double hi, char *err, size_t errlen)
{
    if (n == 0) {
        return set_err(err, errlen, "moving load: the grid needs at least one %s", what);
    }
    if (list) {
        for (size_t i = 0; i < n; i++) {
            if (!isfinite(list[i]) || list[i] < 0.0) {
                return set_err(err, errlen, "moving load: %s %zu must be finite and >= 0 %s, "
                               "got %.6g", what, i, unit, list[i]);
            }
        }
        return FT_OK;
    }
    if (!isfinite(lo) || lo < 0.0) {
        return set_err(err, errlen, "moving load: minimum %s must be finite and >= 0 %s, got "
                       "%.6g", what, unit, lo);
    }
    if (n > 1 && (!isfinite(hi) || hi < lo)) {
        return set_err(err, errlen, "moving load: maximum %s must be finite and >= the minimum "
                       "(%.6g %s), got %.6g", what, lo, unit, hi);
    }
    return FT_OK;
}

ft_status ft_moving_continuous_check_request(const ft_rail *rail, const ft_spring *foundation,
                                             const ft_moving_request *request, char *err,
                                             size_t errlen)
{
    ft__mv_model model;
    ft_status st = ft__mv_model_init(&model, rail, foundation, err, errlen);
    if (st != FT_OK) {
        return st;
    }
    if (!request) {
        return set_err(err, errlen, "moving load: request must not be NULL");
    }
    st = check_axis("speed", "m/s", request->speeds_m_s, request->n_speeds,
                    request->speed_min_m_s, request->speed_max_m_s, err, errlen);
    if (st != FT_OK) {
        return st;
    }
    st = check_axis("frequency", "Hz", request->f_hz, request->n_freq, request->f_min_hz,
                    request->f_max_hz, err, errlen);
    if (st != FT_OK) {
        return st;
    }
    if (request->n_speeds > SIZE_MAX / 2 / request->n_freq / sizeof(ft_moving_region_point)) {
        return set_err(err, errlen, "moving load: grid of %zu x %zu points is too large",
                       request->n_speeds, request->n_freq);
    }
    if (request->outputs & ~(unsigned)KNOWN_OUTPUTS) {
        return set_err(err, errlen, "moving load: unknown output flags 0x%x",
                       request->outputs & ~(unsigned)KNOWN_OUTPUTS);
    }
    if (request->boundary_points == 1 || request->boundary_points > 1000000) {
        return set_err(err, errlen, "moving load: boundary points per curve must be 0 "
                       "(default) or between 2 and 1000000, got %zu", request->boundary_points);
    }
    if (!isfinite(request->force_n)) {
        return set_err(err, errlen, "moving load: force amplitude must be finite, got %.6g",
                       request->force_n);
    }
    if (request->loss_model != FT_MOVING_LOSS_CAUSAL &&
        request->loss_model != FT_MOVING_LOSS_AS_WRITTEN) {
        return set_err(err, errlen, "moving load: unknown loss model %d",
                       (int)request->loss_model);
    }
    if ((request->outputs & FT_MOVING_OUT_RESPONSE) && !model.damped) {
        return set_err(err, errlen, "moving load: a response map needs damping (a foundation "
                       "loss factor or viscous damping, or a rail loss factor > 0): undamped, "
                       "the steady state above the first resonance curve is unbounded");
    }
    return FT_OK;
}

static double *expand_axis(const double *list, size_t n, double lo, double hi)
{
    double *v = malloc(n * sizeof *v);
    if (!v) {
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        if (list) {
            v[i] = list[i];
        } else if (n == 1) {
            v[i] = lo;
        } else {
            v[i] = i + 1 == n ? hi : lo + (hi - lo) * (double)i / (double)(n - 1);
        }
    }
    return v;
}

ft_status ft_moving_continuous_plan_create(ft_moving_continuous_plan **plan,
                                           const ft_rail *rail, const ft_spring *foundation,
                                           const ft_moving_request *request)
{
    if (!plan) {
        return ft__fail(FT_ERR_INVALID, "moving load: no plan pointer");
    }
    *plan = NULL;
    ft__error_clear(); /* the checks below leave their message in the thread's channel */
    ft_status st = ft_moving_continuous_check_request(rail, foundation, request, NULL, 0);
    if (st != FT_OK) {
        return st;
    }
    ft_moving_continuous_plan *p = calloc(1, sizeof *p);
    if (!p) {
        return ft__fail(FT_ERR_NOMEM, "moving load: out of memory");
    }
    st = ft__mv_model_init(&p->model, rail, foundation, NULL, 0);
    if (st != FT_OK) {
        goto fail;
    }
    p->model.loss = request->loss_model;
    p->n_speeds = request->n_speeds;
    p->n_freq = request->n_freq;
    p->speeds = expand_axis(request->speeds_m_s, request->n_speeds, request->speed_min_m_s,
                            request->speed_max_m_s);
    p->freqs = expand_axis(request->f_hz, request->n_freq, request->f_min_hz,
                           request->f_max_hz);
    if (!p->speeds || !p->freqs) {
        st = FT_ERR_NOMEM;
        goto fail;
    }
    p->outputs = request->outputs ? request->outputs : DEFAULT_OUTPUTS;
    p->boundary_points = request->boundary_points ? request->boundary_points
                                                  : DEFAULT_BOUNDARY_POINTS;
    p->force_n = request->force_n != 0.0 ? request->force_n : DEFAULT_FORCE_N;
    p->n_threads = request->n_threads;
    st = ft__mv_branches_analyse(&p->model, 0.0, &p->br);
    if (st != FT_OK) {
        goto fail;
    }
    *plan = p;
    return FT_OK;
fail:
    ft_moving_continuous_plan_destroy(p);
    return ft__fail_status(st);
}

void ft_moving_request_defaults(ft_moving_request *request)
{
    memset(request, 0, sizeof *request);
    request->outputs = DEFAULT_OUTPUTS;
    request->boundary_points = DEFAULT_BOUNDARY_POINTS;
    request->force_n = DEFAULT_FORCE_N;
}

const char *ft_moving_continuous_errmsg(const ft_moving_continuous_plan *plan)
{
    return plan ? plan->err : ft_errmsg(); /* no plan: the thread's last message */
}

void ft_moving_continuous_plan_destroy(ft_moving_continuous_plan *plan)
{
    if (!plan) {
        return;
    }
    free(plan->speeds);
    free(plan->freqs);
    free(plan);
}

void ft_moving_continuous_result_free(ft_moving_continuous_result *result)
{
    if (!result) {
        return;
    }
    FT__FREE_ALL(result->regions, result->curves, result->boundary, result->critical,
                 result->cut_on, result->response);
    memset(result, 0, sizeof *result);
}

/* ---------------------------------------------------------------------------------------------
 * Boundary polylines
 * ------------------------------------------------------------------------------------------- */

typedef struct point_list {
    ft_moving_boundary_point *p;
    size_t n, cap;
} point_list;

static int list_push(point_list *l, const ft_moving_boundary_point *pt)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 256;
        ft_moving_boundary_point *np = realloc(l->p, cap * sizeof *np);
        if (!np) {
            return -1;
        }
        l->p = np;
        l->cap = cap;
    }
    l->p[l->n++] = *pt;
    return 0;
}

typedef struct trace_ctx {
    const ft_moving_continuous_plan *plan;
    size_t seg;
    double dOmega_max;   /* refine where consecutive points are further apart in Omega    */
    double ds_min;       /* ... unless they are this close in s                           */
    point_list *out;
} trace_ctx;

/* Emit the points strictly between (sa, pa) and (sb, pb), refined where Omega moves fast,
 * then pb. */
static int trace_between(trace_ctx *t, double sa, const ft_moving_boundary_point *pa, double sb,
                         const ft_moving_boundary_point *pb, int depth)
{
    if (depth < MAX_REFINE_DEPTH && fabs(pb->Omega - pa->Omega) > t->dOmega_max &&
        fabs(sb - sa) > t->ds_min) {
        double sm = 0.5 * (sa + sb);
        ft_moving_boundary_point pm;
        if (ft__mv_segment_point(&t->plan->model, &t->plan->br, t->seg, sm, &pm)) {
            if (trace_between(t, sa, pa, sm, &pm, depth + 1) != 0) {
                return -1;
            }
            return trace_between(t, sm, &pm, sb, pb, depth + 1);
        }
    }
    return list_push(t->out, pb);
}

static ft_status build_boundaries(const ft_moving_continuous_plan *plan,
                                  ft_moving_continuous_result *res)
{
    const ft__mv_model *m = &plan->model;
    double smin = INFINITY, smax = -INFINITY, omax = -INFINITY;
    for (size_t i = 0; i < plan->n_speeds; i++) {
        smin = fmin(smin, plan->speeds[i] / m->s_unit);
        smax = fmax(smax, plan->speeds[i] / m->s_unit);
    }
    for (size_t j = 0; j < plan->n_freq; j++) {
        double om = 2.0 * FT__MV_PI * plan->freqs[j] / m->sc.omega_rad_s;
        omax = fmax(omax, om);
    }
    size_t nseg = ft__mv_segment_count(&plan->br);
    point_list pts = {NULL, 0, 0};
    ft_moving_curve *curves = calloc(nseg + 1, sizeof *curves);
    size_t nc = 0;
    if (!curves) {
        return FT_ERR_NOMEM;
    }
    size_t np = plan->boundary_points;
    trace_ctx t = {plan, 0, 2.0 * fmax(omax, 1.0) / (double)(np - 1), 0.0, &pts};
    for (size_t seg = 0; seg < nseg; seg++) {
        double s_lo, s_hi, q_lo, q_hi;
        int branch;
        ft__mv_segment_range(m, &plan->br, seg, &s_lo, &s_hi, &q_lo, &q_hi, &branch);
        double a = fmax(s_lo, smin), b = fmin(s_hi, smax);
        if (!(a <= b)) {
            continue;
        }
        /* walk from the q_lo end of the segment to its q_hi end */
        double W, sq;
        ft__mv_branch(m, branch, q_lo, &W, &sq);
        int ascending = fabs(fabs(sq) - s_lo) <= fabs(fabs(sq) - s_hi);
        double s0 = ascending ? a : b, s1 = ascending ? b : a;
        size_t first = pts.n;
        t.seg = seg;
        t.ds_min = 1e-12 * fmax(fabs(s1), 1.0);
        ft_moving_boundary_point prev;
        double sprev = s0;
        size_t nsamp = a == b ? 1 : np;
        for (size_t i = 0; i < nsamp; i++) {
            double s = (i + 1 == nsamp) ? s1 : s0 + (s1 - s0) * (double)i / (double)(np - 1);
            ft_moving_boundary_point pt;
            if (!ft__mv_segment_point(m, &plan->br, seg, s, &pt)) {
                continue;
            }
            int rc = (pts.n == first) ? list_push(&pts, &pt)
                                      : trace_between(&t, sprev, &prev, s, &pt, 0);
            if (rc != 0) {
                free(pts.p);
                free(curves);
                return FT_ERR_NOMEM;
            }
            prev = pt;
            sprev = s;
        }
        if (pts.n == first) {
            continue;
        }
        ft_moving_curve *c = &curves[nc];
        c->curve = (int)nc;
        c->kind = FT_MOVING_CURVE_DOUBLE_ROOT;
        c->branch = branch;
        c->khat_lo = fabs(pts.p[first].khat);
        c->khat_hi = fabs(pts.p[pts.n - 1].khat);
        c->first = first;
        c->count = pts.n - first;
        for (size_t i = first; i < pts.n; i++) {
            pts.p[i].curve = (int)nc;
        }
        nc++;
    }
    /* No vertical lines at the bar- and shear-wave speeds, where the leading coefficient
     * vanishes: there one root passes through infinity and stays real (the k^3 coefficient,
     * 2 Omega s (2 eps gam s^2 - eps - gam), is nonzero for Omega > 0), so the count of real
     * wavenumbers does not change across them; the double-root curve that runs close to the
     * line at low Omega is traced above (q -> infinity on its branch, docs/theory-moving.md
     * section 5). */
    res->curves = curves;
    res->n_curves = nc;
    res->boundary = pts.p;
    res->n_boundary = pts.n;
    return FT_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Execute
 * ------------------------------------------------------------------------------------------- */

/* The maps, one speed (a row of the grid) per point of the parallel loop: the model is shared
 * read-only, each row writes its own points; a failure keeps its frequency for the message. */
typedef struct map_sweep {
    const ft_moving_continuous_plan *plan;
    ft_moving_continuous_result *result;
    size_t failed_freq[FT__PARALLEL_MAX_THREADS];
} map_sweep;

static int region_row(void *ctx, size_t i, int worker)
{
    map_sweep *ms = ctx;
    const ft_moving_continuous_plan *plan = ms->plan;
    const ft__mv_model *m = &plan->model;
    const double s = plan->speeds[i] / m->s_unit;
    for (size_t j = 0; j < plan->n_freq; j++) {
        ft_moving_region_point *pt = &ms->result->regions[i * plan->n_freq + j];
        const double Omega = 2.0 * FT__MV_PI * plan->freqs[j] / m->sc.omega_rad_s;
        const ft_status st = ft__mv_classify(m, Omega, s, pt);
        if (st != FT_OK) {
            ms->failed_freq[worker] = j;
            return (int)st;
        }
        pt->speed_m_s = plan->speeds[i];
        pt->f_hz = plan->freqs[j];
    }
    return 0;
}

static int response_row(void *ctx, size_t i, int worker)
{
    map_sweep *ms = ctx;
    const ft_moving_continuous_plan *plan = ms->plan;
    const ft__mv_model *m = &plan->model;
    const double scale = plan->force_n / (m->c * m->sc.length_m);
    const double xi0 = 0.0;
    const double s = plan->speeds[i] / m->s_unit;
    for (size_t j = 0; j < plan->n_freq; j++) {
        ft_moving_response_point *pt = &ms->result->response[i * plan->n_freq + j];
        const double Omega = 2.0 * FT__MV_PI * plan->freqs[j] / m->sc.omega_rad_s;
        double complex wh;
        const ft_status st = ft__mv_response(m, Omega, s, 0, &xi0, 1, &wh);
        if (st != FT_OK) {
            ms->failed_freq[worker] = j;
            return (int)st;
        }
        const double complex w = scale * wh;
        pt->speed_m_s = plan->speeds[i];
        pt->f_hz = plan->freqs[j];
        pt->w_m = w;
        pt->abs_w_under_load_m = cabs(w);
        /* w / F = what / (c L): the phase of what is the phase relative to the load */
        pt->phase_deg = carg(wh) * 180.0 / FT__MV_PI;
    }
    return 0;
}

/* One map: body for every speed on the plan's threads; a failure names the first failing
 * (speed, frequency) in plan->err: "moving load: <failed> failed at V, f<why>". */
static ft_status map_rows(ft_moving_continuous_plan *plan, ft_moving_continuous_result *result,
                          int (*body)(void *ctx, size_t i, int worker), const char *failed,
                          const char *why)
{
    map_sweep ms = {.plan = plan, .result = result};
    ft__parallel par = {.n = plan->n_speeds, .n_threads = plan->n_threads, .body = body,
                        .ctx = &ms};
    const ft_status st = (ft_status)ft__parallel_for(&par);
    if (st != FT_OK)
        set_err(plan->err, sizeof plan->err, "moving load: %s failed at V = %.6g m/s, "
                "f = %.6g Hz%s", failed, plan->speeds[par.failed],
                plan->freqs[ms.failed_freq[par.failed_worker]], why);
    return st;
}

ft_status ft_moving_continuous_execute(ft_moving_continuous_plan *plan,
                                       ft_moving_continuous_result *result)
{
    if (!result) {
        if (plan) {
            set_err(plan->err, sizeof plan->err, "moving load: result must not be NULL");
        }
        return FT_ERR_INVALID;
    }
    memset(result, 0, sizeof *result);
    if (!plan) {
        return ft__fail(FT_ERR_INVALID, "moving load: no plan");
    }
    plan->err[0] = '\0';
    const ft__mv_model *m = &plan->model;
    ft_status st = FT_OK;
    result->beam = m->beam;
    result->scales = m->sc;
    result->n_speeds = plan->n_speeds;
    result->n_freq = plan->n_freq;
    size_t ngrid = plan->n_speeds * plan->n_freq;

    if (plan->outputs & FT_MOVING_OUT_REGIONS) {
        double t0 = ft__now_seconds();
        result->regions = malloc(ngrid * sizeof *result->regions);
        if (!result->regions) {
            st = FT_ERR_NOMEM;
            set_err(plan->err, sizeof plan->err, "moving load: out of memory (region map)");
            goto fail;
        }
        result->n_regions = ngrid;
        st = map_rows(plan, result, region_row, "root finding", "");
        if (st != FT_OK)
            goto fail;
        result->regions_seconds = ft__now_seconds() - t0;
    }

    if (plan->outputs & (FT_MOVING_OUT_BOUNDARIES | FT_MOVING_OUT_CRITICAL)) {
        double t0 = ft__now_seconds();
        if (plan->outputs & FT_MOVING_OUT_BOUNDARIES) {
            st = build_boundaries(plan, result);
            if (st != FT_OK) {
                set_err(plan->err, sizeof plan->err, "moving load: out of memory (boundaries)");
                goto fail;
            }
        }
        if (plan->outputs & FT_MOVING_OUT_CRITICAL) {
            size_t nmax = 2 * FT__MV_MAX_BREAKS + 2;
            result->critical = calloc(nmax, sizeof *result->critical);
            result->cut_on = calloc(nmax, sizeof *result->cut_on);
            if (!result->critical || !result->cut_on) {
                st = FT_ERR_NOMEM;
                set_err(plan->err, sizeof plan->err, "moving load: out of memory (critical "
                        "speeds)");
                goto fail;
            }
            result->n_critical = ft__mv_critical_speeds(m, &plan->br, result->critical, nmax);
            result->n_cut_on = ft__mv_cut_on(m, &plan->br, result->cut_on, nmax);
        }
        result->boundaries_seconds = ft__now_seconds() - t0;
    }

    if (plan->outputs & FT_MOVING_OUT_RESPONSE) {
        double t0 = ft__now_seconds();
        result->response = malloc(ngrid * sizeof *result->response);
        if (!result->response) {
            st = FT_ERR_NOMEM;
            set_err(plan->err, sizeof plan->err, "moving load: out of memory (response map)");
            goto fail;
        }
        result->n_response = ngrid;
        st = map_rows(plan, result, response_row, "response",
                      " (a root on the real axis: too little damping)");
        if (st != FT_OK)
            goto fail;
        result->response_seconds = ft__now_seconds() - t0;
    }
    return FT_OK;
fail:
    ft_moving_continuous_result_free(result);
    return ft__publish(st, plan->err);
}
