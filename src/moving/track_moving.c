/* A pair of loads moving on the periodic two-rail track (include/floqtrack/track_moving.h,
 * docs/theory-moving-periodic.md section 13). A symmetric track splits exactly into the in-phase
 * and the out-of-phase family (docs/theory-two-rail.md, "The symmetry split"); each family is the
 * periodic moving-load problem of one rail (src/moving/periodic_*.c), its support bodies the
 * two-rail sleepers condensed onto their fasteners (src/track/sleeper.c) and reduced to the
 * family, K_00 + K_01 or K_00 - K_01, through the plan's body source (ft__mp_source). */
#include "floqtrack/track_moving.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "moving/periodic_internal.h"
#include "track/track_internal.h"
#include "util/error.h"
#include "util/util.h"

struct ft_track_moving_plan {
    int has[2];
    ft_moving_periodic_plan *fam[2]; /* [0] in phase, [1] out of phase */
    size_t N;
    char errmsg[256];
};

/* ---- the body source of one family ------------------------------------------------------- */

typedef struct tm_arg {
    const ft_track_cell *cell;
    double sign;                     /* +1 in phase, -1 out of phase                           */
} tm_arg;

/* Beam sleepers are meshed per frequency band: band b serves f <= TM_F0 2^b (spans split where
 * a wave grows by more than e^3 there). The span solutions are exact, so the band changes K by
 * round-off only, and K is a function of omega alone (whatever was evaluated before: the
 * results do not depend on the threads). */
#define TM_F0 125.0
#define TM_BANDS 24

typedef struct tm_ctx {
    ft_track_cell cell;
    double sign;
    ft__tr_types ts[TM_BANDS];
    size_t *type;                    /* the type of each sleeper (= each body of the plan): the
                                        same index in every band                               */
    ft_track_floquet *fq;            /* the family's waves (the panels' attenuation), lazily  */
    double last_w, last_sg;          /* the last evaluation (V = 0: every point at one omega) */
    size_t nb;
    double complex *last_K;          /* 4 per body                                            */
} tm_ctx;

static void tm_destroy(void *vc)
{
    tm_ctx *c = vc;
    if (!c)
        return;
    for (int b = 0; b < TM_BANDS; b++)
        ft__tr_types_clear(&c->ts[b]);
    ft_track_floquet_destroy(c->fq);
    ft_track_cell_free(&c->cell);
    free(c->type);
    free(c->last_K);
    free(c);
}

/* The sleeper types of band b (built on first use). 0, or -1 out of memory. */
static int tm_types(tm_ctx *c, int b)
{
    ft__tr_types *ts = &c->ts[b];
    if (ts->n > 0)
        return 0;
    ts->f_max_hz = TM_F0 * ldexp(1.0, b);
    for (size_t i = 0; i < c->cell.n_sleepers; i++) {
        c->type[i] = ft__tr_types_add(ts, &c->cell.sleepers[i]);
        if (c->type[i] == (size_t)-1) {
            ft__tr_types_clear(ts);
            return -1;
        }
    }
    return 0;
}

static void *tm_create(const void *varg)
{
    const tm_arg *a = varg;
    tm_ctx *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->sign = a->sign;
    c->nb = a->cell->n_sleepers;
    c->last_w = NAN;
    c->type = malloc((c->nb ? c->nb : 1) * sizeof *c->type);
    c->last_K = malloc(4 * (c->nb ? c->nb : 1) * sizeof *c->last_K);
    if (!c->type || !c->last_K || ft_track_cell_copy(&c->cell, a->cell) != FT_OK
        || tm_types(c, 0) != 0) {
        tm_destroy(c);
        return NULL;
    }
    return c;
}

/* K_b of the family at omega. The two-rail springs are k (1 + i eta) + i omega c; the plan's
 * loss factor is signed by sg (theory note, section 7): sg = -1 (the causal model below
 * omega = 0) is the complex conjugate of the condensation at |omega| (masses and omega^2 are
 * real), sg = 0 the undamped springs. */
static int tm_stiffness(void *vc, double omega, double sg, double complex *Kb, size_t nb)
{
    tm_ctx *c = vc;
    if (omega == c->last_w && sg == c->last_sg && nb == c->nb) {
        memcpy(Kb, c->last_K, 4 * nb * sizeof *Kb);
        return 0;
    }
    const double w = sg < 0.0 ? -omega : omega;
    int b = 0;
    while (b < TM_BANDS - 1 && fabs(w) > 2.0 * MP_PI * TM_F0 * ldexp(1.0, b))
        b++;
    size_t bad;
    if (tm_types(c, b) != 0 || ft__tr_types_eval(&c->ts[b], w, sg == 0.0, &bad) != 0)
        return -1;
    for (size_t i = 0; i < nb; i++) {
        const ft__tr_type *t = &c->ts[b].t[c->type[i]];
        const int nf = t->n_f, nk = t->n_k;
        for (int p = 0; p < nf; p++)
            for (int q = 0; q < nf; q++) {
                const double complex k = t->K[p * nk + q] + c->sign * t->K[p * nk + nf + q];
                Kb[4 * i + (size_t)(2 * p + q)] = sg < 0.0 ? conj(k) : k;
            }
    }
    if (nb == c->nb) {
        memcpy(c->last_K, Kb, 4 * nb * sizeof *Kb);
        c->last_w = omega;
        c->last_sg = sg;
    }
    return 0;
}

static double tm_gamma(void *vc, double omega, double f_max_hz)
{
    tm_ctx *c = vc;
    if (!c->fq) {
        const ft_track_floquet_options o = {.f_max_hz = f_max_hz};
        if (ft_track_floquet_create(&c->fq, &c->cell, &o, NULL, 0) != FT_OK)
            return NAN;
    }
    ft_track_wave waves[FT_TRACK_WAVES];
    if (ft_track_floquet_solve(c->fq, omega, 0, waves) != FT_OK)
        return NAN;
    const ft_wave_family want = c->sign > 0.0 ? FT_FAMILY_SYMMETRIC : FT_FAMILY_ANTISYMMETRIC;
    double g = INFINITY;
    for (int j = 0; j < FT_TRACK_WAVES; j++)
        if (waves[j].family == want)
            g = fmin(g, -creal(waves[j].mu) / c->cell.period);
    return isinf(g) ? NAN : g;
}

/* ---- the one-rail geometry of a family --------------------------------------------------- */

/* The one-rail cell the family plan reads its rail and fastener geometry from: one body per
 * sleeper at rail 0's fasteners. Its chains (the half sleeper: the pad, M / 2, K_zz / 2) only
 * pass the cell's checks: the body source replaces them. */
static ft_status family_cell(const ft_track_cell *tc, ft_cell *cell)
{
    memset(cell, 0, sizeof *cell);
    cell->rail = tc->rail;
    cell->period = tc->period;
    cell->n_bodies = tc->n_sleepers;
    cell->bodies = calloc(tc->n_sleepers ? tc->n_sleepers : 1, sizeof *cell->bodies);
    if (!cell->bodies)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < tc->n_sleepers; i++) {
        const ft_track_sleeper *sl = &tc->sleepers[i];
        ft_support_body *b = &cell->bodies[i];
        double complex mom[3];
        ft_sleeper_bed_moments(&sl->body, 0.0, 1, mom);
        b->support.kind = FT_SUPPORT_ELASTIC;
        b->support.pad = sl->pad[0];
        b->support.has_sleeper = 1;
        b->support.sleeper_mass = 0.5 * sl->body.mass;
        b->support.sleeper_pitch_inertia = 0.5 * sl->body.pitch_inertia;
        b->support.has_ballast = 1;
        b->support.ballast.stiffness = creal(mom[0]) > 0.0 ? 0.5 * creal(mom[0]) : 1.0;
        b->support.ballast_pitch.stiffness = b->support.ballast.stiffness;
        b->n_fasteners = sl->n_fasteners;
        b->x_centre = sl->x_seat[0];
        for (int j = 0; j < sl->n_fasteners; j++) {
            const double arm = sl->n_fasteners == 2 ? (j == 0 ? -0.5 : 0.5) * sl->fastener_gap
                                                    : 0.0;
            b->x[j] = ft__wrap(sl->x_seat[0] + arm, tc->period);
        }
    }
    return FT_OK;
}

/* ---- the plan ------------------------------------------------------------------------------ */

#define TM_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

ft_status ft_track_moving_check_request(const ft_track_cell *cell,
                                        const ft_track_moving_request *rq, char *err,
                                        size_t errlen)
{
    if (err && errlen)
        err[0] = '\0';
    if (!cell || !rq) {
        TM_ERR("moving load (two rails): cell and request are required");
        return FT_ERR_INVALID;
    }
    ft_status st = ft_track_cell_validate(cell, err, errlen);
    if (st != FT_OK)
        return st;
    if (rq->pairs & ~(FT_TRACK_MOVING_IN_PHASE | FT_TRACK_MOVING_OUT_OF_PHASE)) {
        TM_ERR("moving load (two rails): unknown pairs %d", rq->pairs);
        return FT_ERR_INVALID;
    }
    if (!ft_track_cell_symmetric(cell)) {
        TM_ERR("moving load (two rails): the track is not its own mirror image about its centre "
               "line (V-shaped sleepers, seats, pads, bed or a crack off the centre); only "
               "symmetric tracks, whose in-phase and out-of-phase families split, are "
               "supported");
        return FT_ERR_UNSUPPORTED;
    }
    if (cell->n_sleepers == 0) {
        TM_ERR("moving load (two rails): the cell has no sleepers");
        return FT_ERR_INVALID;
    }
    ft_cell one;
    st = family_cell(cell, &one);
    if (st == FT_OK)
        st = ft_moving_periodic_check_request(&one, &rq->load, err, errlen);
    else
        TM_ERR("moving load (two rails): out of memory");
    ft_cell_free(&one);
    return st;
}

ft_status ft_track_moving_plan_create(ft_track_moving_plan **plan, const ft_track_cell *cell,
                                      const ft_track_moving_request *rq)
{
    if (!plan)
        return ft__fail(FT_ERR_INVALID, "moving load (two rails): no plan pointer");
    *plan = NULL;
    ft__error_clear();
    char msg[256];
    ft_status st = ft_track_moving_check_request(cell, rq, msg, sizeof msg);
    if (st != FT_OK)
        return ft__fail(st, "%s", msg);
    ft_track_moving_plan *p = calloc(1, sizeof *p);
    ft_cell one;
    memset(&one, 0, sizeof one);
    if (!p || family_cell(cell, &one) != FT_OK) {
        free(p);
        ft_cell_free(&one);
        return ft__fail(FT_ERR_NOMEM, "moving load (two rails): out of memory");
    }
    const int pairs = rq->pairs ? rq->pairs : FT_TRACK_MOVING_IN_PHASE | FT_TRACK_MOVING_OUT_OF_PHASE;
    for (int i = 0; i < 2 && st == FT_OK; i++) {
        if (!(pairs & (1 << i)))
            continue;
        const tm_arg arg = {cell, i == 0 ? 1.0 : -1.0};
        const ft__mp_source src = {.arg = &arg, .create = tm_create, .destroy = tm_destroy,
                                   .stiffness = tm_stiffness, .gamma = tm_gamma};
        st = ft__mp_plan_create(&p->fam[i], &one, &rq->load, &src);
        p->has[i] = st == FT_OK;
    }
    ft_cell_free(&one);
    if (st != FT_OK) {
        ft_track_moving_plan_destroy(p);
        return ft__fail_status(st);
    }
    p->N = rq->load.n_harmonics ? rq->load.n_harmonics : 16;
    *plan = p;
    return FT_OK;
}

/* The planned family of a pair bit, or NULL (with the plan's message). */
static ft_moving_periodic_plan *family_of(ft_track_moving_plan *p, int pair)
{
    const int i = pair == FT_TRACK_MOVING_IN_PHASE ? 0 : pair == FT_TRACK_MOVING_OUT_OF_PHASE ? 1 : -1;
    if (i < 0 || !p->has[i]) {
        snprintf(p->errmsg, sizeof p->errmsg, "moving load (two rails): pair %d not planned",
                 pair);
        ft__fail(FT_ERR_INVALID, "%s", p->errmsg);
        return NULL;
    }
    return p->fam[i];
}

/* Keep a family's failure message as the plan's. */
static ft_status family_status(ft_track_moving_plan *p, int i, ft_status st)
{
    if (st != FT_OK)
        snprintf(p->errmsg, sizeof p->errmsg, "%s %s",
                 i == 0 ? "in-phase pair:" : "out-of-phase pair:",
                 ft_moving_periodic_errmsg(p->fam[i]));
    return st;
}

ft_status ft_track_moving_execute(ft_track_moving_plan *p, ft_track_moving_result *res)
{
    if (!p || !res)
        return FT_ERR_INVALID;
    memset(res, 0, sizeof *res);
    const double t0 = ft__now_seconds();
    p->errmsg[0] = '\0';
    for (int i = 0; i < 2; i++) {
        if (!p->has[i])
            continue;
        const ft_status st = family_status(p, i, ft_moving_periodic_execute(p->fam[i],
                                                                            &res->pair[i]));
        if (st != FT_OK) {
            ft_track_moving_result_free(res);
            return st;
        }
        res->has[i] = 1;
    }
    res->seconds = ft__now_seconds() - t0;
    return FT_OK;
}

ft_status ft_track_moving_eval(ft_track_moving_plan *p, int pair, double speed_m_s, double f_hz,
                               ft_complex *harmonics, ft_complex *history, ft_complex *exact,
                               ft_moving_periodic_point *point)
{
    if (!p)
        return FT_ERR_INVALID;
    ft_moving_periodic_plan *fp = family_of(p, pair);
    if (!fp)
        return FT_ERR_INVALID;
    return family_status(p, pair == FT_TRACK_MOVING_IN_PHASE ? 0 : 1,
                         ft_moving_periodic_eval(fp, speed_m_s, f_hz, harmonics, history, exact,
                                                 point));
}

ft_status ft_track_moving_pair_eval(ft_track_moving_plan *p, double speed_m_s, double f_hz,
                                    double p0_n, double p1_n, ft_complex *w0, ft_complex *w1)
{
    if (!p || !isfinite(p0_n) || !isfinite(p1_n))
        return FT_ERR_INVALID;
    const size_t nh = 2 * p->N + 1;
    const double amp[2] = {0.5 * (p0_n + p1_n), 0.5 * (p0_n - p1_n)};
    double complex *W = malloc(2 * nh * sizeof *W);
    if (!W)
        return ft__fail(FT_ERR_NOMEM, "moving load (two rails): out of memory");
    ft_status st = FT_OK;
    for (int i = 0; i < 2 && st == FT_OK; i++) {
        for (size_t n = 0; n < nh; n++)
            W[i * nh + n] = 0.0;
        if (amp[i] == 0.0)
            continue;
        ft_moving_periodic_point pt;
        st = ft_track_moving_eval(p, 1 << i, speed_m_s, f_hz, W + i * nh, NULL, NULL, &pt);
        /* a point whose quadrature missed rel_tol is an error here, as in the tables */
        if (st == FT_OK && !pt.converged) {
            snprintf(p->errmsg, sizeof p->errmsg, "moving load (two rails): the %s pair did not "
                     "converge at %g m/s, %g Hz", i == 0 ? "in-phase" : "out-of-phase",
                     speed_m_s, f_hz);
            st = ft__fail(FT_ERR_NUMERIC, "%s", p->errmsg);
        }
        if (st == FT_OK)
            for (size_t n = 0; n < nh; n++)
                W[i * nh + n] *= amp[i] / p->fam[i]->F;
    }
    for (size_t n = 0; st == FT_OK && n < nh; n++) {
        if (w0)
            w0[n] = W[n] + W[nh + n];
        if (w1)
            w1[n] = W[n] - W[nh + n];
    }
    free(W);
    return st;
}

const char *ft_track_moving_pair_name(int pair)
{
    return pair == FT_TRACK_MOVING_IN_PHASE       ? "in_phase"
           : pair == FT_TRACK_MOVING_OUT_OF_PHASE ? "out_of_phase"
                                                   : NULL;
}

ft_status ft_track_moving_tables(const ft_track_moving_result *constant,
                                 const ft_track_moving_result *oscillating, ft_table **response,
                                 ft_table **resonances, ft_table **osc)
{
    ft_table *t[3] = {NULL, NULL, NULL};
    const char *names[3][9];
    ft_column_type types[3][9];
    ft_table_columns spec[3];
    for (int i = 0; i < 3; i++)
        spec[i] = ft__mp_table_columns(i, 1, names[i], types[i]);
    *response = *resonances = *osc = NULL;
    if (!constant)
        return ft__fail(FT_ERR_INVALID, "moving load (two rails): no result");
    ft_status st = ft__tables_create(t, spec, oscillating ? 3 : 2);
    for (int i = 0; i < 2 && st == FT_OK; i++) {
        const char *pair = ft_track_moving_pair_name(1 << i);
        if (constant->has[i])
            st = ft__mp_table_rows(&constant->pair[i], pair, 0, t[FT__MP_TABLE_RESPONSE],
                                   t[FT__MP_TABLE_RESONANCES]);
        if (st == FT_OK && oscillating && oscillating->has[i])
            st = ft__mp_table_rows(&oscillating->pair[i], pair, 1, t[FT__MP_TABLE_OSCILLATING],
                                   NULL);
    }
    if (st != FT_OK) {
        ft__tables_destroy(t, 3);
        return ft__fail_status(st);
    }
    *response = t[FT__MP_TABLE_RESPONSE];
    *resonances = t[FT__MP_TABLE_RESONANCES];
    *osc = t[FT__MP_TABLE_OSCILLATING];
    return FT_OK;
}

size_t ft_track_moving_harmonics(const ft_track_moving_plan *p) { return p ? p->N : 0; }

const char *ft_track_moving_errmsg(const ft_track_moving_plan *p)
{
    return p ? p->errmsg : ft_errmsg();
}

void ft_track_moving_plan_destroy(ft_track_moving_plan *p)
{
    if (!p)
        return;
    for (int i = 0; i < 2; i++)
        ft_moving_periodic_plan_destroy(p->fam[i]);
    free(p);
}

void ft_track_moving_result_free(ft_track_moving_result *res)
{
    if (!res)
        return;
    for (int i = 0; i < 2; i++)
        ft_moving_periodic_result_free(&res->pair[i]);
    memset(res, 0, sizeof *res);
}
