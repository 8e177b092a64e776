/* The receptance analysis: point and transfer receptances on a frequency grid, the EN 15461
 * track decay rate, the least attenuated wave's decay and the track's resonances
 * (docs/theory-receptance.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floquet.h"
#include "floqtrack/receptance.h"
#include "response/response_internal.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/util.h"

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

/* EN 15461 positions in sleeper spacings (physics.md; 29 positions). */
static const double en15461[] = {0.0,  0.25, 0.5,  0.75, 1.0,  1.25, 1.5,  1.75, 2.0,  2.25,
                                 2.5,  3.0,  3.5,  4.0,  5.0,  6.0,  7.0,  8.0,  10.0, 12.0,
                                 16.0, 20.0, 24.0, 30.0, 36.0, 42.0, 48.0, 54.0, 66.0};
#define N_EN15461 (sizeof en15461 / sizeof en15461[0])

size_t ft_en15461_positions(const double **spacings)
{
    *spacings = en15461;
    return N_EN15461;
}

double ft_en15461_decay(const double *x, const double *a2, size_t n)
{
    if (n < 2 || !(a2[0] > 0.0))
        return NAN;
    double sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double left = i > 0 ? 0.5 * (x[i] - x[i - 1]) : 0.0;
        const double right = i + 1 < n ? 0.5 * (x[i + 1] - x[i]) : 0.0;
        sum += a2[i] / a2[0] * (left + right);
    }
    return 10.0 / log(10.0) / sum; /* 4.343 = 10 log10(e) */
}

/* Fastener positions of the cell, sorted (n returned; caller frees). */
static size_t fasteners(const ft_cell *cell, double **xs)
{
    size_t n = 0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        n += (size_t)cell->bodies[i].n_fasteners;
    *xs = malloc((n ? n : 1) * sizeof **xs);
    if (!*xs)
        return 0;
    size_t k = 0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        for (int j = 0; j < cell->bodies[i].n_fasteners; j++)
            (*xs)[k++] = cell->bodies[i].x[j];
    qsort(*xs, n, sizeof **xs, ft__cmp_double);
    return n;
}

double ft_position_x(const ft_cell *cell, const ft_position *pos)
{
    double *xs = NULL;
    const size_t n = cell->continuous ? 0 : fasteners(cell, &xs);
    const double x0 = n ? xs[0] : 0.0;
    double x = x0;
    if (pos->kind == FT_POS_MIDSPAN) {
        const double next = n > 1 ? xs[1] : x0 + cell->period;
        x = 0.5 * (x0 + next);
    } else if (pos->kind == FT_POS_OFFSET) {
        x = x0 + pos->offset;
    }
    free(xs);
    return x;
}

static const char *const position_kind_names[] = {"support", "midspan", "offset"};
FT__ENUM_NAMES(ft_position_kind, ft_position_kind, position_kind_names)

void ft_position_label(const ft_position *pos, char *buf, size_t len)
{
    if (pos->kind == FT_POS_OFFSET)
        snprintf(buf, len, "%.10g", pos->offset);
    else
        snprintf(buf, len, "%s", ft_position_kind_name(pos->kind));
}

void ft_receptance_result_free(ft_receptance_result *r)
{
    if (!r)
        return;
    FT__FREE_ALL(r->f_hz, r->alpha, r->resp_offsets, r->load_labels, r->tdr_db_per_m,
                 r->wave_decay_db_per_m, r->third_f_hz, r->third_db_per_m, r->resonances,
                 r->defect_modes_hz);
    memset(r, 0, sizeof *r);
}

/* One load's point receptance for the resonance search (response_internal.h): the grid of
 * the result and the plan whose responses are the load points themselves. */
typedef struct point_curve {
    const ft_receptance_result *r;
    ft_receptance_plan *plan;
    size_t load;
    double complex *work;
    size_t *cap;
    const char *label;
    ft_receptance_result *out;
} point_curve;

static double curve_grid(size_t k, void *user)
{
    const point_curve *p = user;
    return cabs(p->r->alpha[(k * p->r->n_load + p->load) * p->r->n_resp]);
}

static int curve_eval(double f, void *user, double *abs)
{
    point_curve *p = user;
    if (ft_receptance_eval(p->plan, 2.0 * M_PI * f, 0, p->work) != FT_OK)
        return -1;
    *abs = cabs(p->work[p->load * p->r->n_load + p->load]);
    return 0;
}

static int push_res(const char *name, double f, double v, void *user)
{
    point_curve *p = user;
    ft_receptance_result *r = p->out;
    if (r->n_resonances == *p->cap) {
        const size_t nc = *p->cap ? 2 * *p->cap : 8;
        ft_resonance *n = realloc(r->resonances, nc * sizeof *n);
        if (!n)
            return -1;
        r->resonances = n;
        *p->cap = nc;
    }
    ft_resonance *x = &r->resonances[r->n_resonances++];
    snprintf(x->name, sizeof x->name, "%s", name);
    snprintf(x->position, sizeof x->position, "%s", p->label);
    x->f_hz = f;
    x->abs_m_per_n = v;
    return 0;
}

static ft_status resonances(const ft_cell *cell, const ft_receptance_request *req,
                            ft_receptance_plan *plan, ft_receptance_result *r, char *err,
                            size_t errlen)
{
    size_t cap = 0;
    double complex *work = malloc(r->n_load * r->n_load * sizeof *work);
    if (!work)
        return FT_ERR_NOMEM;
    const double longest = ft_cell_longest_span(cell);
    const double fpp = longest > 0.0 ? ft_pinned_pinned_hz(&cell->rail, longest, 1) : 0.0;
    ft_status st = FT_OK;
    for (size_t l = 0; l < r->n_load && st == FT_OK; l++) {
        point_curve p = {r, plan, l, work, &cap, r->load_labels[l], r};
        ft__point_curve pc = {r->n_freq, r->f_hz, curve_grid, curve_eval, &p, {0.0, 0.0}, 1};
        ft__chain_resonances(cell, pc.f_est);
        const int rc = ft__point_resonances(&pc, req->load_at[l].kind, fpp, push_res, &p);
        if (rc == -1) {
            SET_ERR("receptance: %s", ft_receptance_errmsg(plan));
            st = FT_ERR_NUMERIC;
        } else if (rc != 0) {
            st = FT_ERR_NOMEM;
        }
    }
    free(work);
    return st;
}

/* The decay rates at one frequency of the grid, on worker w's plan and solver. */
typedef struct decay_sweep {
    const ft_cell *cell;
    ft_receptance_result *r;
    const double *x;            /* the EN 15461 positions                       */
    int nw;
    ft_receptance_plan **plan;  /* per worker */
    ft_floquet **fq;            /* per worker */
    double complex *alpha;      /* per worker: N_EN15461                        */
} decay_sweep;

static int decay_point(void *ctx, size_t k, int w)
{
    decay_sweep *ds = ctx;
    ft_receptance_result *r = ds->r;
    double complex *alpha = ds->alpha + (size_t)w * N_EN15461;
    const double om = 2.0 * M_PI * r->f_hz[k];
    ft_bloch_wave waves[2];
    ft_status st = ft_receptance_eval(ds->plan[w], om, 0, alpha);
    if (st == FT_OK)
        st = ft_floquet_solve(ds->fq[w], om, 0, waves);
    if (st != FT_OK)
        return (int)st;
    double a2[N_EN15461];
    for (size_t i = 0; i < N_EN15461; i++)
        a2[i] = creal(alpha[i]) * creal(alpha[i]) + cimag(alpha[i]) * cimag(alpha[i]);
    r->tdr_db_per_m[k] = ft_en15461_decay(ds->x, a2, N_EN15461);
    r->wave_decay_db_per_m[k] = -20.0 / log(10.0) * creal(waves[0].mu) / ds->cell->period;
    return 0;
}

static ft_status decay_rates(const ft_cell *cell, const ft_receptance_request *req,
                             ft_receptance_result *r, char *err, size_t errlen)
{
    const double d = cell->continuous || cell->n_bodies == 0 ? cell->period
                                                             : cell->period / (double)cell->n_bodies;
    ft_position mid = {FT_POS_MIDSPAN, 0.0};
    ft_position off = {FT_POS_OFFSET, req->tdr_load_offset};
    const double x0 = ft_position_x(cell, req->tdr_load_offset < 0.0 ? &mid : &off);
    double x[N_EN15461];
    for (size_t i = 0; i < N_EN15461; i++)
        x[i] = x0 + en15461[i] * d;
    const int nw = ft__parallel_workers(r->n_freq, req->n_threads);
    decay_sweep ds = {.cell = cell, .r = r, .x = x, .nw = nw};
    ft_status st = FT_ERR_NOMEM;
    ds.plan = calloc((size_t)nw, sizeof *ds.plan);
    ds.fq = calloc((size_t)nw, sizeof *ds.fq);
    ds.alpha = malloc((size_t)nw * N_EN15461 * sizeof *ds.alpha);
    if (!ds.plan || !ds.fq || !ds.alpha)
        goto out;
    /* a plan and a solver per thread, each built the same way: the same numbers */
    const ft_floquet_options fo = {.f_max_hz = req->f_max};
    for (int w = 0; w < nw; w++) {
        st = ft_receptance_plan_create(&ds.plan[w], cell, &x0, 1, x, N_EN15461, req->f_max);
        if (st == FT_OK)
            st = ft_floquet_create(&ds.fq[w], cell, &fo);
        if (st != FT_OK) {
            SET_ERR("decay rate: %s", ft_receptance_errmsg(ds.plan[w]));
            goto out;
        }
    }
    r->tdr_db_per_m = malloc(r->n_freq * sizeof *r->tdr_db_per_m);
    r->wave_decay_db_per_m = malloc(r->n_freq * sizeof *r->wave_decay_db_per_m);
    if (!r->tdr_db_per_m || !r->wave_decay_db_per_m) {
        st = FT_ERR_NOMEM;
        goto out;
    }
    ft__parallel par = {.n = r->n_freq, .n_threads = nw, .body = decay_point, .ctx = &ds};
    st = (ft_status)ft__parallel_for(&par);
    if (st != FT_OK) {
        SET_ERR("decay rate: %s", ft_receptance_errmsg(ds.plan[par.failed_worker]));
        goto out;
    }
    /* One-third octave bands with exact base-10 centres 1000 * 10^(k/10) that lie inside
     * [f_min, f_max]; the band value averages |A_n|^2 over 32 frequencies evenly spread in
     * the band (the energy average a band filter gives a flat-spectrum excitation). */
    {
        const int kmin = (int)ceil(10.0 * log10(req->f_min / 1000.0) + 0.5);
        const int kmax = (int)floor(10.0 * log10(req->f_max / 1000.0) - 0.5);
        const size_t nb = kmax >= kmin ? (size_t)(kmax - kmin + 1) : 0;
        r->third_f_hz = malloc((nb ? nb : 1) * sizeof *r->third_f_hz);
        r->third_db_per_m = malloc((nb ? nb : 1) * sizeof *r->third_db_per_m);
        if (!r->third_f_hz || !r->third_db_per_m) {
            st = FT_ERR_NOMEM;
            goto out;
        }
        for (int k = kmin; k <= kmax; k++)
            r->third_f_hz[r->n_third++] = 1000.0 * pow(10.0, k / 10.0);
        st = ft_en15461_bands(cell, req->tdr_load_offset, r->third_f_hz, r->n_third, req->f_max,
                              r->third_db_per_m);
        if (st != FT_OK)
            SET_ERR("%s", ft_errmsg());
    }
out:
    for (int w = 0; ds.plan && w < nw; w++)
        ft_receptance_plan_destroy(ds.plan[w]);
    for (int w = 0; ds.fq && w < nw; w++)
        ft_floquet_destroy(ds.fq[w]);
    free(ds.plan);
    free(ds.fq);
    free(ds.alpha);
    return st;
}

/* Every load's receptances at one frequency of the grid, on worker w's plans. */
typedef struct load_sweep {
    ft_receptance_result *r;
    ft_receptance_plan **plans;                  /* worker w, load i: w n_load + i */
    size_t failed_load[FT__PARALLEL_MAX_THREADS];
} load_sweep;

static int load_point(void *ctx, size_t k, int w)
{
    load_sweep *ls = ctx;
    ft_receptance_result *r = ls->r;
    for (size_t i = 0; i < r->n_load; i++) {
        const ft_status st = ft_receptance_eval(ls->plans[(size_t)w * r->n_load + i],
                                                2.0 * M_PI * r->f_hz[k], 0,
                                                r->alpha + (k * r->n_load + i) * r->n_resp);
        if (st != FT_OK) {
            ls->failed_load[w] = i;
            return (int)st;
        }
    }
    return 0;
}

ft_status ft_receptance_analyse(const ft_cell *cell, const ft_receptance_request *req,
                                ft_receptance_result *r, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    if (!(req->f_min > 0.0) || !(req->f_max > req->f_min) || req->points < 2 || req->n_load == 0) {
        SET_ERR("receptance: need 0 < f_min < f_max, points >= 2 and a load position");
        return FT_ERR_INVALID;
    }
    r->n_freq = req->points;
    r->n_load = req->n_load;
    r->n_resp = 1 + req->n_resp;
    r->f_hz = malloc(r->n_freq * sizeof *r->f_hz);
    r->alpha = malloc(r->n_freq * r->n_load * r->n_resp * sizeof *r->alpha);
    r->resp_offsets = calloc(r->n_resp, sizeof *r->resp_offsets);
    r->load_labels = calloc(r->n_load, sizeof *r->load_labels);
    double *xl = malloc(r->n_load * sizeof *xl);
    double *xr = malloc(r->n_load * r->n_resp * sizeof *xr);
    /* one plan per load and thread, each built the same way: the same numbers */
    const int nw = ft__parallel_workers(r->n_freq, req->n_threads);
    ft_receptance_plan **plans = calloc((size_t)nw * r->n_load, sizeof *plans);
    ft_status st = FT_OK;
    if (!r->f_hz || !r->alpha || !r->resp_offsets || !r->load_labels || !xl || !xr || !plans) {
        st = FT_ERR_NOMEM;
        goto out;
    }
    for (size_t k = 0; k < r->n_freq; k++) {
        const double t = (double)k / (double)(r->n_freq - 1);
        r->f_hz[k] = req->log_spacing ? req->f_min * pow(req->f_max / req->f_min, t)
                                      : req->f_min + (req->f_max - req->f_min) * t;
    }
    r->f_hz[r->n_freq - 1] = req->f_max;
    for (size_t j = 0; j < req->n_resp; j++)
        r->resp_offsets[1 + j] = req->response_offsets[j];
    /* One plan per load: its responses are the load point and the offsets from it. */
    for (size_t i = 0; i < r->n_load; i++) {
        xl[i] = ft_position_x(cell, &req->load_at[i]);
        ft_position_label(&req->load_at[i], r->load_labels[i], sizeof r->load_labels[i]);
        for (size_t j = 0; j < r->n_resp; j++)
            xr[i * r->n_resp + j] = xl[i] + r->resp_offsets[j];
    }
    for (size_t wi = 0; wi < (size_t)nw * r->n_load; wi++) {
        const size_t i = wi % r->n_load;
        st = ft_receptance_plan_create_defects(&plans[wi], cell, req->defects, req->n_defects,
                                               &xl[i], 1, &xr[i * r->n_resp], r->n_resp,
                                               req->f_max);
        if (st != FT_OK) {
            SET_ERR("%s", ft_receptance_errmsg(plans[wi]));
            goto out;
        }
    }
    {
        load_sweep ls = {.r = r, .plans = plans};
        ft__parallel par = {.n = r->n_freq, .n_threads = nw, .body = load_point, .ctx = &ls};
        st = (ft_status)ft__parallel_for(&par);
        if (st != FT_OK) {
            SET_ERR("%s", ft_receptance_errmsg(plans[(size_t)par.failed_worker * r->n_load
                                                     + ls.failed_load[par.failed_worker]]));
            goto out;
        }
    }
    st = decay_rates(cell, req, r, err, errlen);
    if (st != FT_OK)
        goto out;
    {
        /* Resonances are searched on the point receptances: a plan whose responses are the
         * load points themselves (response column 0 of every load). */
        ft_receptance_plan *pp = NULL;
        st = ft_receptance_plan_create_defects(&pp, cell, req->defects, req->n_defects, xl,
                                               r->n_load, xl, r->n_load, req->f_max);
        if (st == FT_OK)
            st = resonances(cell, req, pp, r, err, errlen);
        else
            SET_ERR("%s", ft_receptance_errmsg(pp));
        if (st == FT_OK && req->n_defects > 0) {
            /* localised modes, counted in each stopping band (n_scan: the band-edge scan) */
            const size_t n_scan = r->n_freq * 4 > 4000 ? r->n_freq * 4 : 4000;
            /* the count says how many there are: a second call if 64 did not hold them */
            for (size_t cap = 64; st == FT_OK;) {
                double *buf = realloc(r->defect_modes_hz, cap * sizeof *buf);
                if (!buf) {
                    st = FT_ERR_NOMEM;
                    break;
                }
                r->defect_modes_hz = buf;
                st = ft_receptance_defect_modes(pp, req->f_min, req->f_max, n_scan,
                                                r->defect_modes_hz, cap, &r->n_defect_modes);
                if (st != FT_OK || r->n_defect_modes <= cap)
                    break;
                cap = r->n_defect_modes;
            }
            if (st != FT_OK && st != FT_ERR_NOMEM)
                SET_ERR("%s", ft_receptance_errmsg(pp));
        }
        ft_receptance_plan_destroy(pp);
    }
out:
    if (plans)
        for (size_t i = 0; i < (size_t)nw * r->n_load; i++)
            ft_receptance_plan_destroy(plans[i]);
    free(plans);
    free(xl);
    free(xr);
    if (st != FT_OK)
        ft_receptance_result_free(r);
    return st;
}
