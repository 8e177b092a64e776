/* The study runner for two rails (run.h; docs/theory-two-rail.md): the bands and the receptance
 * of a study with track: {rails: 2} on its two-rail cell (ft_track_bands_*,
 * ft_track_receptance_analyse), their tables (the library's writers), headline figures
 * (docs/figures.md, "Two rails") and run-record sections. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "moving/periodic_internal.h"
#include "response/response_internal.h"
#include "run/run_internal.h"
#include "util/error.h"

/* The highest sleeper mode reported as a figure, and how many. */
#define SLEEPER_MODE_F_MAX 5000.0
#define SLEEPER_MODE_FIGURES 3

static ft_status add_named(ft_run *run, const char *const *names, ft_table **t, size_t n)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < n; i++) {
        if (st == FT_OK && t[i])
            st = ft__run_add_table(run, names[i], t[i]);
        else
            ft_table_destroy(t[i]);
    }
    return st;
}

/* A failed plan or analysis: input trouble stays what it is, everything else is numerical. */
static ft_status failed(ft_status st, const char *what, const char *msg)
{
    const ft_status kind = st == FT_ERR_INVALID || st == FT_ERR_NOMEM ? st : FT_ERR_NUMERIC;
    return ft__fail(kind, "%s%s", what, msg);
}

/* ---- the track ------------------------------------------------------------------------------ */

/* The first pinned-pinned frequency of the longest span of either rail. */
static double pinned_pinned_hz(const ft_track_cell *cell)
{
    const size_t max = 4 * cell->n_sleepers + 1;
    double *spans = malloc(max * sizeof *spans);
    const size_t ns = spans ? ft_track_cell_span_lengths(cell, spans, max) : 0;
    const double f = ns > 0 && ns <= max ? ft_pinned_pinned_hz(&cell->rail, spans[ns - 1], 1) : NAN;
    free(spans);
    return f;
}

static ft_status track_figures(ft_run *run, const ft_track_cell *cell)
{
    double sleepers = 0.0;
    for (size_t i = 0; i < cell->n_sleepers; i++)
        sleepers += cell->sleepers[i].body.mass;
    /* per rail, as the one-rail model's: each rail carries half of every sleeper */
    ft_status st = ft__run_add_figure(run, "track.period_m", NULL, cell->period);
    if (st == FT_OK)
        st = ft__run_add_figure(run, "track.pinned_pinned_hz", NULL, pinned_pinned_hz(cell));
    if (st == FT_OK)
        st = ft__run_add_figure(run, "track.mass_per_m", NULL,
                                cell->rail.mass + 0.5 * sleepers / cell->period);
    double f[SLEEPER_MODE_FIGURES];
    size_t n = 0;
    char err[256] = "";
    const ft_status ms = ft_sleeper_modes(&cell->sleepers[0].body, SLEEPER_MODE_F_MAX, 0, f,
                                          SLEEPER_MODE_FIGURES, &n, err, sizeof err);
    if (st == FT_OK && ms != FT_OK)
        st = failed(ms, "sleeper modes: ", err);
    for (size_t k = 0; st == FT_OK && k < n && k < SLEEPER_MODE_FIGURES; k++) {
        char name[64];
        snprintf(name, sizeof name, "track.sleeper_mode%zu_hz", k + 1);
        st = ft__run_add_keyed_figure(run, "track.sleeper_mode<n>_hz", name, (double)k, f[k]);
    }
    return st;
}

/* ---- bands ---------------------------------------------------------------------------------- */

static const char *const in_phase_bands[7] = {
    "bands.cut_on_hz",    "bands.stop1_lo_hz",    "bands.stop1_hi_hz",     "bands.stop1_width_hz",
    "bands.pp_stop_lo_hz", "bands.pp_stop_hi_hz", "bands.pp_stop_width_hz"};
static const char *const out_of_phase_bands[7] = {
    "bands.out_of_phase_cut_on_hz",    "bands.out_of_phase_stop1_lo_hz",
    "bands.out_of_phase_stop1_hi_hz",  "bands.out_of_phase_stop1_width_hz",
    "bands.out_of_phase_pp_stop_lo_hz", "bands.out_of_phase_pp_stop_hi_hz",
    "bands.out_of_phase_pp_stop_width_hz"};

static struct json_object *bands_json(const ft_track_bands_result *r)
{
    static const char *const family[3] = {"all", "symmetric", "antisymmetric"};
    struct json_object *o = json_object_new_object();
    struct json_object *bands = json_object_new_array();
    for (int s = 0; s < 3; s++)
        for (size_t i = 0; i < r->n_bands[s]; i++) {
            const ft_band *b = &r->bands[s][i];
            struct json_object *e = json_object_new_object();
            json_object_object_add(e, "family", json_object_new_string(family[s]));
            json_object_object_add(e, "kind", json_object_new_string(b->kind == FT_BAND_PASS
                                                                         ? "pass" : "stop"));
            json_object_object_add(e, "f_lo_hz", ft__json_number(b->f_lo_hz));
            json_object_object_add(e, "f_hi_hz", ft__json_number(b->f_hi_hz));
            json_object_object_add(e, "n_propagating", json_object_new_int(b->n_propagating));
            json_object_array_add(bands, e);
        }
    json_object_object_add(o, "period_m", ft__json_number(r->period_m));
    json_object_object_add(o, "n_frequencies", json_object_new_int64((int64_t)r->n_freq));
    json_object_object_add(o, "n_waves", json_object_new_int64((int64_t)r->n_waves));
    json_object_object_add(o, "families", json_object_new_string(
                                              r->split ? "symmetric and antisymmetric"
                                                       : "mixed: the track does not split"));
    json_object_object_add(o, "bands", bands);
    json_object_object_add(o, "solve_s", ft__json_number(r->solve_seconds));
    json_object_object_add(o, "edges_s", ft__json_number(r->edges_seconds));
    return o;
}

static ft_status track_bands(ft_run *run, const ft_track_cell *cell, const ft_study *study)
{
    static const char *const names[4] = {"bands.csv", "band_edges.csv", "pinned_pinned.csv",
                                         "sleeper_modes.csv"};
    ft_track_bands_plan *plan = NULL;
    ft_track_bands_result res;
    char err[512] = "";
    memset(&res, 0, sizeof res);
    ft_status st = ft_track_bands_plan_create(&plan, cell, &study->bands, err, sizeof err);
    if (st != FT_OK)
        return failed(st, "bands: ", err);
    st = ft_track_bands_execute(plan, &res);
    if (st != FT_OK) {
        st = failed(st, "bands: ", ft_track_bands_errmsg(plan));
        ft_track_bands_plan_destroy(plan);
        return st;
    }
    ft_track_bands_plan_destroy(plan);
    ft_table *t[4];
    st = ft_track_bands_tables(&res, &t[0], &t[1], &t[2], &t[3]);
    if (st == FT_OK)
        st = add_named(run, names, t, 4);
    /* the in-phase family keeps the one-rail figures' names; a track that does not split has
     * all its waves in them */
    const double pp = pinned_pinned_hz(cell);
    const int fam = res.split ? 1 : 0;
    if (st == FT_OK)
        st = ft__figures_band_family(run, res.bands[fam], res.n_bands[fam], pp, in_phase_bands);
    if (st == FT_OK && res.split)
        st = ft__figures_band_family(run, res.bands[2], res.n_bands[2], pp, out_of_phase_bands);
    if (st == FT_OK)
        json_object_object_add(run->json, "bands", bands_json(&res));
    ft_track_bands_result_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}

/* ---- receptance: resonances of the point receptances ---------------------------------------- */

/* The resonance figures of a family of loads: full-track, rail-on-pad, pinned-pinned peak and
 * dip (frequency, magnitude). */
typedef struct resonance_names {
    const char *name[4][2];
} resonance_names;

static const char *const resonance_kinds[4] = {"full-track", "rail-on-pad",
                                               "pinned-pinned-peak", "pinned-pinned-dip"};
static const resonance_names in_phase_res = {{
    {"receptance.full_track_hz", "receptance.full_track_m_per_n"},
    {"receptance.rail_on_pad_hz", "receptance.rail_on_pad_m_per_n"},
    {"receptance.pp_peak_hz", "receptance.pp_peak_m_per_n"},
    {"receptance.pp_dip_hz", "receptance.pp_dip_m_per_n"}}};
static const resonance_names out_of_phase_res = {{
    {"receptance.out_of_phase_full_track_hz", "receptance.out_of_phase_full_track_m_per_n"},
    {"receptance.out_of_phase_rail_on_pad_hz", "receptance.out_of_phase_rail_on_pad_m_per_n"},
    {"receptance.out_of_phase_pp_peak_hz", "receptance.out_of_phase_pp_peak_m_per_n"},
    {"receptance.out_of_phase_pp_dip_hz", "receptance.out_of_phase_pp_dip_m_per_n"}}};

/* The sleeper-alone modes a peak may be named after (a beam sleeper's first 64 reach far past
 * any receptance grid: the 62nd bending mode of a 2.6 m concrete sleeper, beta L ~ 62.5 pi, is
 * near 175 kHz). */
#define SLEEPER_MODES_MAX 64
/* A peak is the sleeper's own mode when the sleeper's seat moves with the rail: |w_seat| more
 * than half the rail's |w| (the rail rides on a sleeper resonance; at a rail resonance the pads
 * isolate the sleeper: measured 0.01 - 0.05 on the beam-sleeper tracks against 0.74 - 2.5 at
 * the sleeper's modes, docs/theory-two-rail.md, "Resonances by their physics"). */
#define SLEEPER_WITH_RAIL 0.5

/* One load's point receptance (response on the loaded rail; rail 0 for a wheelset) and what
 * its resonances give: the figures of its family (the first load of a family names them), the
 * peak over every load, the run-record list. */
typedef struct point_search {
    const ft_track_receptance_result *r;
    size_t load;
    int rail;
    ft_track_receptance_plan *plan;
    const resonance_names *names; /* NULL: a load on one rail (its peaks only)              */
    int *done;                    /* [4] the family's figures already given                 */
    ft_run *run;
    double peak, f_peak;
    struct json_object *list;
    const char *label;
    /* a family's load above a beam sleeper: its other peaks named by the sleeper's motion */
    const ft_sleeper *sleeper;    /* the sleeper under the load (sleeper 0), or NULL         */
    ft_track_receptance_plan *splan; /* with its response, made at the first peak to name: the
                                        resonances' own plan is left as it was, so that their
                                        refinement keeps its digits                           */
    ft_track_load sload;
    size_t n_modes;               /* its modes alone on its bed (ft_sleeper_modes), to f_max    */
    double modes[SLEEPER_MODES_MAX];
    const ft_track_cell *cell;
    double f_max;
    ft_status sst;                /* why naming failed (sleeper_peak), with its message:      */
    char serr[256];               /* reported as is, not as the curve's failure               */
} point_search;

static double grid_abs(size_t k, void *user)
{
    const point_search *p = user;
    const ft_track_receptance_result *r = p->r;
    return cabs(r->alpha[((k * r->n_load + p->load) * r->n_resp) * 2 + (size_t)p->rail]);
}

static int eval_abs(double f, void *user, double *abs)
{
    point_search *p = user;
    double complex a;
    if (ft_track_receptance_eval(p->plan, 2.0 * M_PI * f, 0, &a, NULL) != FT_OK)
        return -1;
    *abs = cabs(a);
    return 0;
}

/* A family's "peak" above a beam sleeper at which the sleeper's seat moves with the rail
 * (SLEEPER_WITH_RAIL) is the sleeper's mode: named sleeper-mode-<n>, n the nearest (in log
 * frequency) of the sleeper's modes alone on its bed, sleeper_modes.csv's numbering; the pads
 * stiffen them (docs/theory-two-rail.md). 0: name kept, 1: renamed into buf, -1: failure. */
static int sleeper_peak(point_search *p, double f, char *buf, size_t len)
{
    double complex a, sl[FT_SLEEPER_N_RESPONSES];
    const long s0 = 0;
    const ft_track_point pt = {p->rail, p->sload.x};
    if (!p->splan
        && (p->sst = ft_track_receptance_plan_create(&p->splan, p->cell, NULL, 0, &p->sload, 1,
                                                     &pt, 1, &s0, 1, p->f_max, p->serr,
                                                     sizeof p->serr)) != FT_OK)
        return -1;
    if ((p->sst = ft_track_receptance_eval(p->splan, 2.0 * M_PI * f, 0, &a, sl)) != FT_OK) {
        snprintf(p->serr, sizeof p->serr, "%s", ft_track_receptance_errmsg(p->splan));
        return -1;
    }
    if (!(cabs(sl[FT_SLEEPER_W_SEAT0]) > SLEEPER_WITH_RAIL * cabs(a)) || p->n_modes == 0)
        return 0;
    size_t best = 0;
    for (size_t i = 1; i < p->n_modes; i++)
        if (fabs(log(f / p->modes[i])) < fabs(log(f / p->modes[best])))
            best = i;
    snprintf(buf, len, "sleeper-mode-%zu", best + 1);
    return 1;
}

static int push_resonance(const char *name, double f, double v, void *user)
{
    point_search *p = user;
    char buf[40];
    if (p->sleeper && !strcmp(name, "peak")) {
        const int rc = sleeper_peak(p, f, buf, sizeof buf);
        if (rc < 0)
            return -1;
        if (rc)
            name = buf;
    }
    if (strcmp(name, "pinned-pinned-dip") != 0 && v > p->peak) {
        p->peak = v;
        p->f_peak = f;
    }
    struct json_object *e = json_object_new_object();
    json_object_object_add(e, "load", json_object_new_string(p->label));
    json_object_object_add(e, "name", json_object_new_string(name));
    json_object_object_add(e, "f_hz", ft__json_number(f));
    json_object_object_add(e, "abs_m_per_n", ft__json_number(v));
    json_object_array_add(p->list, e);
    for (int i = 0; p->names && i < 4; i++)
        if (!strcmp(name, resonance_kinds[i]) && !p->done[i]) {
            p->done[i] = 1;
            if (ft__run_add_figure(p->run, p->names->name[i][0], NULL, f) != FT_OK
                || ft__run_add_figure(p->run, p->names->name[i][1], NULL, v) != FT_OK)
                return -1;
        }
    return 0;
}

/* The closed-form estimates of a family's support chain (docs/theory-two-rail.md, "Resonances
 * by their physics"): per fastener of one rail, the rail's mass over the period, the mean pad,
 * the sleeper's share and its bed's; the symmetric family (in phase) moves the sleeper in heave
 * (M / 2 and k_heave / 2 per seat), the antisymmetric one in roll (J / (2 a^2) and
 * k_roll / (2 a^2) per seat, a the seat's distance from the centre: a roll phi moves the seat
 * by a phi). The modes are named by their shape: in the lower one the sleeper moves with the
 * rail by kp / (kp + kb - omega^2 ms); when that is below 1/2 (a bed much stiffer than the pads:
 * a slab) the lower mode is the rail on its pads, and the chain has no full-track resonance. */
static void family_estimates(const ft_track_cell *cell, int anti, double f[2])
{
    double nf = 0.0, kp = 0.0, ms = 0.0, kb = 0.0;
    for (size_t i = 0; i < cell->n_sleepers; i++) {
        const ft_track_sleeper *t = &cell->sleepers[i];
        const ft_sleeper *s = &t->body;
        double complex m[3];
        ft_sleeper_bed_moments(s, 1.0, 1, m);
        const double a = 0.5 * fabs(t->y_seat[1] - t->y_seat[0]);
        const double J = s->roll_inertia > 0.0 ? s->roll_inertia
                                                : s->mass * s->length * s->length / 12.0;
        const double n = (double)t->n_fasteners;
        nf += n;
        kp += n * 0.5 * (t->pad[0].stiffness + t->pad[1].stiffness);
        ms += anti ? J / (2.0 * a * a) : 0.5 * s->mass;
        kb += s->hanging ? 0.0 : anti ? creal(m[2]) / (2.0 * a * a) : 0.5 * creal(m[0]);
    }
    f[0] = f[1] = 0.0;
    if (!(nf > 0.0 && kp > 0.0 && ms > 0.0 && kb > 0.0))
        return;
    kp /= nf;
    ms /= nf;
    kb /= nf;
    ft__chain2_resonances(cell->rail.mass * cell->period / nf, kp, ms, kb, f);
    const double w1 = 2.0 * M_PI * f[0];
    if (kp / (kp + kb - w1 * w1 * ms) < 0.5) {
        f[1] = f[0];
        f[0] = 0.0;
    }
}

/* The resonances of every load's point receptance, the peak over all of them. */
static ft_status resonances(ft_run *run, const ft_track_cell *cell, const ft_study *study,
                            const ft_track_receptance_request *rq,
                            const ft_track_receptance_result *r, struct json_object *list)
{
    int done[2][4] = {{0}};
    double peak = 0.0, f_peak = NAN;
    const double fpp = pinned_pinned_hz(cell);
    ft_status st = FT_OK;
    for (size_t l = 0; st == FT_OK && l < r->n_load; l++) {
        const ft_track_load_kind kind = rq->loads[l].kind;
        const double x = cell->sleepers[0].x_seat[0] + rq->loads[l].x;
        point_search p = {r, l, kind == FT_LOAD_RAIL1, NULL, NULL, NULL, run, peak, f_peak, list,
                          ft_track_load_kind_name(kind), NULL, NULL, {0}, 0, {0}, NULL, 0.0,
                          FT_OK, ""};
        if (kind == FT_LOAD_IN_PHASE || kind == FT_LOAD_OUT_OF_PHASE) {
            p.names = kind == FT_LOAD_IN_PHASE ? &in_phase_res : &out_of_phase_res;
            p.done = done[kind == FT_LOAD_OUT_OF_PHASE];
        }
        for (size_t k = 0; k < r->n_freq; k++)
            if (grid_abs(k, &p) > p.peak) {
                p.peak = grid_abs(k, &p);
                p.f_peak = r->f_hz[k];
            }
        char err[512] = "";
        const ft_track_load load = {kind, x};
        const ft_track_point pt = {p.rail, x};
        /* a family's load above a beam sleeper (sleeper 0, whose seat x is): its response;
         * not with defects, which may change or remove that sleeper */
        if (p.names && rq->n_defects == 0
            && study->receptance.track_loads[l].at.kind == FT_POS_SUPPORT
            && rq->loads[l].x == 0.0 && cell->sleepers[0].body.model == FT_SLEEPER_BEAM) {
            p.sleeper = &cell->sleepers[0].body;
            p.cell = cell;
            p.f_max = rq->f_max;
            p.sload = load;
            st = ft_sleeper_modes(p.sleeper, rq->f_max, 0, p.modes, SLEEPER_MODES_MAX,
                                  &p.n_modes, err, sizeof err);
            if (st != FT_OK)
                return failed(st, "", err);
        }
        st = ft_track_receptance_plan_create(&p.plan, cell, rq->defects, rq->n_defects, &load, 1,
                                             &pt, 1, NULL, 0, rq->f_max, err, sizeof err);
        if (st != FT_OK)
            return failed(st, "", err);
        /* a family's load: its peaks named by its chain's estimates */
        ft__point_curve pc = {r->n_freq, r->f_hz, grid_abs, eval_abs, &p, {0.0, 0.0}, 0};
        if (p.names) {
            family_estimates(cell, kind == FT_LOAD_OUT_OF_PHASE, pc.f_est);
            pc.have_estimates = 1;
        }
        const int rc = ft__point_resonances(&pc, study->receptance.track_loads[l].at.kind, fpp,
                                            push_resonance, &p);
        if (p.sst != FT_OK) /* naming a peak by the sleeper's motion failed */
            st = failed(p.sst, "naming a peak by the sleeper's motion: ", p.serr);
        else if (rc == -1)
            st = failed(FT_ERR_NUMERIC, "", ft_track_receptance_errmsg(p.plan));
        else if (rc != 0)
            st = ft__fail_status(FT_ERR_NOMEM);
        ft_track_receptance_plan_destroy(p.plan);
        ft_track_receptance_plan_destroy(p.splan);
        peak = p.peak;
        f_peak = p.f_peak;
    }
    if (st == FT_OK && isfinite(f_peak)) {
        st = ft__run_add_figure(run, "receptance.peak_m_per_n", NULL, peak);
        if (st == FT_OK)
            st = ft__run_add_figure(run, "receptance.peak_f_hz", NULL, f_peak);
    }
    return st;
}

/* ---- receptance: the other figures ---------------------------------------------------------- */

/* The largest bending moment per unit load at the seats and the centre of the sleepers asked
 * for, over the loads and frequencies. */
static ft_status moment_figures(ft_run *run, const ft_track_receptance_result *r)
{
    static const int q[3] = {FT_SLEEPER_M_SEAT0, FT_SLEEPER_M_SEAT1, FT_SLEEPER_M_CENTRE};
    double peak = 0.0, f_peak = NAN;
    for (size_t k = 0; k < r->n_freq; k++)
        for (size_t i = 0; i < r->n_load * r->n_sleepers; i++)
            for (int j = 0; j < 3; j++) {
                const double a = cabs(r->sleeper[((k * r->n_load * r->n_sleepers) + i)
                                                 * FT_SLEEPER_N_RESPONSES + (size_t)q[j]]);
                if (a > peak) {
                    peak = a;
                    f_peak = r->f_hz[k];
                }
            }
    if (!isfinite(f_peak))
        return FT_OK;
    ft_status st = ft__run_add_figure(run, "receptance.sleeper_moment_peak_nm_per_n", NULL, peak);
    return st == FT_OK ? ft__run_add_figure(run, "receptance.sleeper_moment_peak_f_hz", NULL,
                                            f_peak)
                       : st;
}

/* EN 15461 per one-third octave band: the in-phase wheelset (the one-rail figures' meaning)
 * and the out-of-phase one. */
static ft_status decay_figures(ft_run *run, const ft_track_receptance_result *r)
{
    ft_status st = FT_OK;
    for (size_t k = 0; st == FT_OK && k < r->n_third; k++) {
        char label[32], name[64];
        ft__band_label(r->third_f_hz[k], label, sizeof label);
        snprintf(name, sizeof name, "tdr.band_%s_db_per_m", label);
        st = ft__run_add_keyed_figure(run, "tdr.band_<f>_db_per_m", name, r->third_f_hz[k],
                                      r->third_db_per_m[3 * k + 1]);
        snprintf(name, sizeof name, "tdr.out_of_phase_band_%s_db_per_m", label);
        if (st == FT_OK)
            st = ft__run_add_keyed_figure(run, "tdr.out_of_phase_band_<f>_db_per_m", name,
                                          r->third_f_hz[k], r->third_db_per_m[3 * k + 2]);
    }
    return st;
}

static struct json_object *receptance_json(const ft_track_receptance_request *rq,
                                           const ft_track_receptance_result *r,
                                           struct json_object *resonances)
{
    struct json_object *o = json_object_new_object();
    json_object_object_add(o, "n_frequencies", json_object_new_int64((int64_t)r->n_freq));
    struct json_object *loads = json_object_new_array();
    for (size_t i = 0; i < r->n_load; i++) {
        struct json_object *e = json_object_new_object();
        json_object_object_add(e, "kind",
                               json_object_new_string(ft_track_load_kind_name(rq->loads[i].kind)));
        json_object_object_add(e, "x_m", ft__json_number(rq->loads[i].x));
        json_object_array_add(loads, e);
    }
    json_object_object_add(o, "loads", loads);
    json_object_object_add(o, "load_x_from",
                           json_object_new_string("the first rail seat of rail 0"));
    struct json_object *resp = json_object_new_array();
    for (size_t j = 0; j < r->n_resp; j++)
        json_object_array_add(resp, ft__json_number(r->resp_offsets[j]));
    json_object_object_add(o, "response_offsets_m", resp);
    json_object_object_add(o, "resonances", resonances);
    json_object_object_add(o, "third_octave_bands", json_object_new_int64((int64_t)r->n_third));
    return o;
}

static ft_status track_receptance(ft_run *run, const ft_track_cell *cell, const ft_study *study)
{
    static const char *const names[4] = {"receptance.csv", "decay_rate.csv",
                                         "tdr_third_octave.csv", "sleeper_response.csv"};
    const ft_study_receptance *sr = &study->receptance;
    ft_track_load loads[FT_STUDY_MAX_LOADS];
    for (size_t i = 0; i < sr->n_track_loads; i++)
        loads[i] = (ft_track_load){sr->track_loads[i].kind,
                                   ft_track_position_offset(cell, &sr->track_loads[i].at)};
    const ft_track_receptance_request rq = {
        .f_min = sr->f_min, .f_max = sr->f_max, .points = sr->points,
        .log_spacing = sr->log_spacing, .n_load = sr->n_track_loads, .loads = loads,
        .n_resp = sr->n_resp, .response_offsets = sr->response_at,
        .n_sleepers = sr->n_sleepers, .sleepers = sr->sleepers,
        .tdr_load_offset = sr->tdr_load_at.kind == FT_POS_MIDSPAN   ? -1.0
                           : sr->tdr_load_at.kind == FT_POS_SUPPORT ? 0.0
                                                                    : sr->tdr_load_at.offset,
        .n_defects = study->n_defects, .defects = study->track_defects};
    char err[512] = "";
    ft_track_receptance_result res;
    ft_status st = ft_track_receptance_analyse(cell, &rq, &res, err, sizeof err);
    if (st != FT_OK)
        return failed(st, "", err);
    ft_table *t[4];
    st = ft_track_receptance_tables(&res, &rq, &t[0], &t[1], &t[2], &t[3]);
    if (st == FT_OK && res.n_sleepers == 0) {
        ft_table_destroy(t[3]); /* no sleeper asked for: no table */
        t[3] = NULL;
    }
    if (st == FT_OK)
        st = add_named(run, names, t, 4);
    struct json_object *list = json_object_new_array();
    if (st == FT_OK)
        st = resonances(run, cell, study, &rq, &res, list);
    if (st == FT_OK)
        st = moment_figures(run, &res);
    if (st == FT_OK)
        st = decay_figures(run, &res);
    if (st == FT_OK)
        json_object_object_add(run->json, "receptance", receptance_json(&rq, &res, list));
    else
        json_object_put(list);
    ft_track_receptance_result_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}

/* ---- moving load: the pairs on the periodic track ------------------------------------------- */

/* One sweep of the pairs: the constant load (f NULL) or the oscillating load at the f > 0 of
 * the grid. */
static ft_status pair_sweep(const ft_track_cell *cell, const ft_study *study,
                            const ft_run_options *o, const double *v, const double *f, size_t nf,
                            ft_track_moving_result *res)
{
    const ft_study_moving *m = &study->moving;
    const double force = f ? m->F : m->F0;
    const ft_track_moving_request rq = {
        .load = {.speeds_m_s = v, .n_speeds = m->speed_points, .f_hz = f, .n_freq = nf,
                 .force_n = force > 0.0 ? force : 1.0, .n_threads = o->n_threads,
                 .loss_model = (ft_moving_loss_model)m->loss_model},
        .pairs = m->pairs};
    ft_track_moving_plan *p = NULL;
    ft_status st = ft_track_moving_plan_create(&p, cell, &rq);
    if (st != FT_OK)
        return failed(st, "moving_load: ", ft_errmsg());
    st = ft_track_moving_execute(p, res);
    if (st != FT_OK)
        st = failed(st, "moving_load: ", ft_track_moving_errmsg(p));
    ft_track_moving_plan_destroy(p);
    return st;
}

/* The in-phase and out-of-phase pairs under the constant load F0 (or 1 N) against speed and,
 * with periodic_oscillating, under the oscillating load F (or 1 N) at every f > 0 of the grid
 * (docs/theory-moving-periodic.md, section 13). */
static ft_status track_moving(ft_run *run, const ft_track_cell *cell, const ft_study *study,
                              const ft_run_options *o)
{
    static const char *const names[3] = {"periodic_response.csv", "periodic_resonances.csv",
                                         "periodic_oscillating.csv"};
    const ft_study_moving *m = &study->moving;
    double *v, *f;
    size_t nf;
    ft_status st = ft__mp_grids(m->speed_min, m->speed_max, m->speed_points, m->f_min, m->f_max,
                                m->f_points, m->periodic_oscillating, &v, &f, &nf);
    if (st != FT_OK)
        return st;
    ft_track_moving_result rc, ro;
    memset(&rc, 0, sizeof rc);
    memset(&ro, 0, sizeof ro);
    st = pair_sweep(cell, study, o, v, NULL, 0, &rc);
    if (st == FT_OK && nf > 0)
        st = pair_sweep(cell, study, o, v, f, nf, &ro);
    ft_table *t[3] = {NULL, NULL, NULL};
    if (st == FT_OK)
        st = ft_track_moving_tables(&rc, nf > 0 ? &ro : NULL, &t[0], &t[1], &t[2]);
    if (st == FT_OK)
        st = add_named(run, names, t, 3);
    if (st == FT_OK)
        st = ft__figures_track_moving(run, &rc, nf > 0 ? &ro : NULL);
    free(v);
    free(f);
    ft_track_moving_result_free(&rc);
    ft_track_moving_result_free(&ro);
    return st == FT_OK ? st : ft__fail_status(st);
}

ft_status ft__run_track(ft_run *run, const ft_study *study, const ft_run_options *o)
{
    ft_track_cell cell;
    char err[512] = "";
    ft_status st = ft_study_build_track_cell(study, &cell, err, sizeof err);
    if (st != FT_OK)
        return ft__fail(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID, "%s", err);
    st = track_figures(run, &cell);
    if (st == FT_OK && study->bands_enabled)
        st = track_bands(run, &cell, study);
    if (st == FT_OK && study->receptance_enabled)
        st = track_receptance(run, &cell, study);
    if (st == FT_OK && study->moving_enabled)
        st = track_moving(run, &cell, study, o);
    if (st == FT_OK && study->time_domain_enabled)
        st = ft__run_track_td(run, &cell, study, o);
    if (st == FT_OK && study->crosscheck_enabled)
        st = ft__run_track_crosscheck(run, &cell, study, o);
    ft_track_cell_free(&cell);
    return st;
}
