/* The two-rail receptance analysis: point, cross and transfer receptances on a frequency
 * grid, sleeper responses, the EN 15461 decay rate of a single-rail load and of each family
 * (docs/theory-two-rail.md, "Receptance"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/track.h"
#include "track/track_internal.h"
#include "util/error.h"

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

void ft_track_receptance_result_free(ft_track_receptance_result *r)
{
    if (!r)
        return;
    TR_FREE_ALL(r->f_hz, r->resp_offsets, r->alpha, r->sleeper, r->tdr_db_per_m, r->third_f_hz,
                r->third_db_per_m);
    memset(r, 0, sizeof *r);
}

/* x of the first rail seat of rail 0: where load offsets are measured from. */
static double seat_ref(const ft_track_cell *cell)
{
    return cell->sleepers[0].x_seat[0];
}

double ft_track_position_offset(const ft_track_cell *cell, const ft_position *pos)
{
    if (pos->kind == FT_POS_OFFSET)
        return pos->offset;
    if (pos->kind != FT_POS_MIDSPAN || cell->n_sleepers == 0)
        return 0.0;
    /* mid-span: half-way to the next rail-0 seat along +x */
    double next = INFINITY;
    for (size_t i = 0; i < cell->n_sleepers; i++)
        for (int k = 0; k < 2; k++) {
            const double x = cell->sleepers[i].x_seat[0] + k * cell->period;
            if (x > seat_ref(cell) + 1e-9 * cell->period && x < next)
                next = x;
        }
    return 0.5 * (next - seat_ref(cell));
}

static double abs2(double complex a) { return creal(a) * creal(a) + cimag(a) * cimag(a); }

/* The EN 15461 estimator along rail 0 for a load on rail 0 and the two wheelsets. */
enum { N_TDR_LOADS = 3 };

typedef struct tdr_plan {
    ft_track_receptance_plan *plan;
    size_t n;
    double x[64];
} tdr_plan;

static ft_status tdr_create(tdr_plan *t, const ft_track_cell *cell,
                            const ft_track_receptance_request *req, char *err, size_t errlen)
{
    const double *sp;
    t->n = ft_en15461_positions(&sp);
    const double d = cell->period / (double)cell->n_sleepers;
    const ft_position at = {req->tdr_load_offset < 0.0 ? FT_POS_MIDSPAN : FT_POS_OFFSET,
                            req->tdr_load_offset};
    const double x0 = seat_ref(cell) + ft_track_position_offset(cell, &at);
    ft_track_point pts[64];
    for (size_t i = 0; i < t->n; i++) {
        t->x[i] = x0 + sp[i] * d;
        pts[i] = (ft_track_point){0, t->x[i]};
    }
    const ft_track_load loads[N_TDR_LOADS] = {{FT_LOAD_RAIL0, x0}, {FT_LOAD_IN_PHASE, x0},
                                              {FT_LOAD_OUT_OF_PHASE, x0}};
    char msg[256] = "";
    ft_status st = ft_track_receptance_plan_create(&t->plan, cell, NULL, 0, loads, N_TDR_LOADS,
                                                   pts, t->n, NULL, 0, req->f_max, msg, sizeof msg);
    if (st != FT_OK)
        SET_ERR("decay rate: %s", msg);
    return st;
}

/* Squared magnitudes at frequency f added into acc[load][position]. */
static ft_status tdr_add(tdr_plan *t, double f, double *acc, char *err, size_t errlen)
{
    double complex a[N_TDR_LOADS * 64];
    ft_status st = ft_track_receptance_eval(t->plan, 2.0 * M_PI * f, 0, a, NULL);
    if (st != FT_OK) {
        SET_ERR("decay rate: %s", ft_track_receptance_errmsg(t->plan));
        return st;
    }
    for (size_t i = 0; i < N_TDR_LOADS * t->n; i++)
        acc[i] += abs2(a[i]);
    return FT_OK;
}

static ft_status decay_rates(const ft_track_cell *cell, const ft_track_receptance_request *req,
                             ft_track_receptance_result *r, char *err, size_t errlen)
{
    tdr_plan t;
    memset(&t, 0, sizeof t);
    ft_status st = tdr_create(&t, cell, req, err, errlen);
    r->tdr_db_per_m = malloc(r->n_freq * N_TDR_LOADS * sizeof *r->tdr_db_per_m);
    if (st == FT_OK && !r->tdr_db_per_m)
        st = FT_ERR_NOMEM;
    double acc[N_TDR_LOADS * 64];
    for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
        memset(acc, 0, sizeof acc);
        st = tdr_add(&t, r->f_hz[k], acc, err, errlen);
        for (int l = 0; st == FT_OK && l < N_TDR_LOADS; l++)
            r->tdr_db_per_m[k * N_TDR_LOADS + l] = ft_en15461_decay(t.x, acc + l * t.n, t.n);
    }
    /* one-third octave bands, exact base-10 centres inside [f_min, f_max], |A|^2 averaged over
     * 32 frequencies spread evenly over each band (as the one-rail analysis) */
    const int kmin = (int)ceil(10.0 * log10(req->f_min / 1000.0) + 0.5);
    const int kmax = (int)floor(10.0 * log10(req->f_max / 1000.0) - 0.5);
    const size_t nb = kmax >= kmin ? (size_t)(kmax - kmin + 1) : 0;
    if (st == FT_OK) {
        r->third_f_hz = malloc((nb ? nb : 1) * sizeof *r->third_f_hz);
        r->third_db_per_m = malloc((nb ? nb : 1) * N_TDR_LOADS * sizeof *r->third_db_per_m);
        if (!r->third_f_hz || !r->third_db_per_m)
            st = FT_ERR_NOMEM;
    }
    for (int b = kmin; st == FT_OK && b <= kmax; b++) {
        const double fc = 1000.0 * pow(10.0, b / 10.0);
        const double lo = fc * pow(10.0, -0.05), hi = fc * pow(10.0, 0.05);
        memset(acc, 0, sizeof acc);
        for (int s = 0; st == FT_OK && s < 32; s++)
            st = tdr_add(&t, lo + (hi - lo) * (s + 0.5) / 32.0, acc, err, errlen);
        r->third_f_hz[r->n_third] = fc;
        for (int l = 0; st == FT_OK && l < N_TDR_LOADS; l++)
            r->third_db_per_m[r->n_third * N_TDR_LOADS + (size_t)l] =
                ft_en15461_decay(t.x, acc + l * t.n, t.n);
        r->n_third++;
    }
    ft_track_receptance_plan_destroy(t.plan);
    return st;
}

ft_status ft_track_receptance_analyse(const ft_track_cell *cell,
                                      const ft_track_receptance_request *req,
                                      ft_track_receptance_result *r, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    if (!(req->f_min > 0.0) || !(req->f_max > req->f_min) || req->points < 2
        || req->n_load == 0 || req->n_load > 16) {
        SET_ERR("receptance: need 0 < f_min < f_max, points >= 2 and 1 to 16 loads");
        return FT_ERR_INVALID;
    }
    if (cell->n_sleepers == 0) {
        SET_ERR("receptance: the cell has no sleeper");
        return FT_ERR_INVALID;
    }
    const ft_bands_request grid = {.f_min = req->f_min, .f_max = req->f_max,
                                   .points = req->points, .log_spacing = req->log_spacing};
    ft_status st = ft_bands_grid(&grid, &r->f_hz, &r->n_freq);
    if (st != FT_OK) {
        SET_ERR("receptance: invalid frequency grid");
        return st;
    }
    r->n_load = req->n_load;
    r->n_resp = 1 + req->n_resp;
    r->n_sleepers = req->n_sleepers;
    const size_t nr = r->n_resp;
    r->resp_offsets = calloc(nr, sizeof *r->resp_offsets);
    r->alpha = malloc(r->n_freq * r->n_load * nr * 2 * sizeof *r->alpha);
    const size_t n_sl_all = r->n_freq * r->n_load * r->n_sleepers;
    r->sleeper = malloc((n_sl_all > 0 ? n_sl_all : 1) * FT_SLEEPER_N_RESPONSES * sizeof *r->sleeper);
    ft_track_point *pts = malloc(2 * nr * sizeof *pts);
    ft_track_receptance_plan **plans = calloc(r->n_load, sizeof *plans);
    if (!r->resp_offsets || !r->alpha || !r->sleeper || !pts || !plans) {
        st = FT_ERR_NOMEM;
        goto out;
    }
    for (size_t j = 0; j < req->n_resp; j++)
        r->resp_offsets[1 + j] = req->response_offsets[j];
    /* one plan per load: the responses on both rails at the offsets from it */
    for (size_t i = 0; i < r->n_load && st == FT_OK; i++) {
        ft_track_load ld = req->loads[i];
        ld.x += seat_ref(cell);
        for (size_t j = 0; j < nr; j++)
            for (int rail = 0; rail < 2; rail++)
                pts[2 * j + (size_t)rail] = (ft_track_point){rail, ld.x + r->resp_offsets[j]};
        st = ft_track_receptance_plan_create(&plans[i], cell, req->defects, req->n_defects, &ld,
                                             1, pts, 2 * nr, req->sleepers, req->n_sleepers,
                                             req->f_max, err, errlen);
    }
    for (size_t k = 0; k < r->n_freq && st == FT_OK; k++)
        for (size_t i = 0; i < r->n_load && st == FT_OK; i++) {
            const size_t o = k * r->n_load + i;
            st = ft_track_receptance_eval(plans[i], 2.0 * M_PI * r->f_hz[k], 0,
                                          r->alpha + o * nr * 2,
                                          r->sleeper + o * r->n_sleepers * FT_SLEEPER_N_RESPONSES);
            if (st != FT_OK)
                SET_ERR("%s", ft_track_receptance_errmsg(plans[i]));
        }
    if (st == FT_OK)
        st = decay_rates(cell, req, r, err, errlen);
out:
    for (size_t i = 0; plans && i < r->n_load; i++)
        ft_track_receptance_plan_destroy(plans[i]);
    TR_FREE_ALL(plans, pts);
    if (st != FT_OK)
        ft_track_receptance_result_free(r);
    return st;
}
