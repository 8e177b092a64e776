/* What a case needs (include/floqtrack/run.h, ft_run_estimate): each analysis's memory and work,
 * estimated from the study before anything is allocated, from the size formulas of the code
 * that allocates (the Floquet mesh: ft__floquet_estimate; the finite track: ft__td_estimate;
 * the grids, tables and result arrays below), and the key path responsible for the largest
 * factor of each. docs/estimates.md states the formulas and how they were measured. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "crosscheck/crosscheck_internal.h"
#include "floquet/floquet_internal.h"
#include "floquet/span.h"
#include "run/estimate_internal.h"
#include "run/run_internal.h"
#include "timedomain/td_mesh.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/util.h"

/* The frequency the factors are measured from (the shipped studies' f_max) and the rail they
 * are measured against (UIC60, the shipped studies' rail). */
#define REF_F_HZ 3000.0
static const ft_rail uic60 = {FT_BEAM_TIMOSHENKO, 2.1e11, 3.055e-5, 60.0, 7.69e-3, 8.1e10, 0.4,
                              0.0};

static double rate_at(const ft_rail *rail, const ft_cell *cell, double f_hz)
{
    ft__beam beam;
    ft__beam_at(&beam, rail, cell->continuous ? &cell->foundation : NULL, 2.0 * M_PI * f_hz, 1);
    return ft__beam_max_rate(&beam);
}

/* The rail key furthest from UIC60 (a rail property enters the growth rate through its
 * fourth or square root: the one furthest off is the one to look at). */
static const char *rail_key(const ft_rail *r)
{
    const double v[6] = {r->E / uic60.E, r->second_moment / uic60.second_moment,
                         r->mass / uic60.mass, r->A / uic60.A, r->G / uic60.G,
                         r->kappa / uic60.kappa};
    static const char *const keys[6] = {"rail.E", "rail.I", "rail.mass", "rail.A", "rail.G",
                                        "rail.kappa"};
    const int n = r->beam == FT_BEAM_TIMOSHENKO ? 6 : r->beam == FT_BEAM_RAYLEIGH ? 4 : 3;
    int best = 1;
    double worst = -1.0;
    for (int i = 0; i < n; i++) {
        const double d = v[i] > 0.0 && isfinite(v[i]) ? fabs(log(v[i])) : INFINITY;
        if (d > worst) {
            worst = d;
            best = i;
        }
    }
    return keys[best];
}

/* The threads a sweep of n points runs on (ft__parallel_workers, in floating point). */
double ft__est_workers(double n, int n_threads)
{
    const double nt = fmin((double)n_threads, (double)FT__PARALLEL_MAX_THREADS);
    return fmax(1.0, fmin(nt, n));
}

static const char *largest(const ft__est_factor *f, size_t n)
{
    size_t best = 0;
    for (size_t i = 1; i < n; i++)
        if (!(f[i].ratio <= f[best].ratio))
            best = i;
    return f[best].key;
}

/* The factors of a Floquet mesh at f_max: the frequency (its key fkey), the rail, the cell. */
void ft__est_mesh_factors(const ft_cell *cell, double f_max, const char *fkey,
                          ft__est_factor f[3])
{
    const double r = rate_at(&cell->rail, cell, f_max), r_ref = rate_at(&cell->rail, cell,
                                                                         REF_F_HZ);
    const double r_uic = rate_at(&uic60, cell, REF_F_HZ);
    f[0] = (ft__est_factor){fkey, r / r_ref};
    f[1] = (ft__est_factor){rail_key(&cell->rail), r_ref / r_uic};
    f[2] = (ft__est_factor){"layout", fmax(cell->period / 0.6, (double)cell->n_bodies)};
}

ft_estimate_item *ft__est_add_item(ft_estimate *e, const char *analysis)
{
    ft_estimate_item *it = &e->items[e->n_items++];
    memset(it, 0, sizeof *it);
    snprintf(it->analysis, sizeof it->analysis, "%s", analysis);
    return it;
}

void ft__est_set_keys(ft_estimate_item *it, const ft__est_factor *f, size_t n_mem,
                      size_t n_work)
{
    snprintf(it->memory_key, sizeof it->memory_key, "%s", largest(f, n_mem));
    snprintf(it->work_key, sizeof it->work_key, "%s", largest(f, n_work));
}

/* The frequencies of a bands grid (ft_bands_grid's count, in floating point). */
double ft__est_bands_grid_count(const ft_bands_request *r)
{
    if (r->f_step > 0.0)
        return floor((r->f_max - r->f_min) / r->f_step + 1e-9) + 1.0;
    return (double)r->points;
}

/* Bands: the plan's Floquet object; one condensation a grid frequency, a scan point and a
 * bisection step (about 45 to 1e-12 per edge; BANDS_EDGES edges: the shipped studies have 3
 * to 14 bands below 3 kHz); the result arrays (f, mu
 * and decay of 2 waves) and the three tables. */
static ft_status estimate_bands(const ft_study *s, const ft_cell *cell, int n_threads,
                               ft_estimate *e)
{
    const ft_bands_request *r = &s->bands;
    const ft_floquet_options fo = {.f_max_hz = r->f_max};
    ft__estimate fq;
    ft_status st = ft__floquet_estimate(cell, &fo, 0, &fq);
    if (st != FT_OK)
        return st;
    const double n = ft__est_bands_grid_count(r);
    const double scan = r->edge_scan_points ? (double)r->edge_scan_points : 4000.0;
    /* a Floquet object per thread (floquet/bands.c: the grid or the scan, the longer) */
    const double nw = ft__est_workers(fmax(n, scan + 1.0), n_threads);
    ft_estimate_item *it = ft__est_add_item(e, "bands");
    it->memory_bytes = nw * fq.bytes + n * (8.0 + 2.0 * 24.0) + n * 2.0 * 6.0 * TABLE_CELL_BYTES;
    it->work_ops = (n + scan + 45.0 * BANDS_EDGES) * (fq.work + 2000.0);
    ft__est_factor f[4];
    ft__est_mesh_factors(cell, r->f_max, "analyses.bands.f_max", f);
    f[3] = (ft__est_factor){r->f_step > 0.0 ? "analyses.bands.f_step" : "analyses.bands.points",
                    n / 600.0};
    ft__est_set_keys(it, f, 3, 4);
    return FT_OK;
}

/* Receptance: a plan per load (its Floquet object with the load and response points, and the
 * defect segment of the cells from the first defect to the last), the decay's Floquet object;
 * the frequency grid of every load and response point (the EN 15461 positions, 29, at each
 * frequency), the resonance refinements (about 60 evaluations a resonance, 16 a load), the
 * localised modes' scan. */
static ft_status estimate_receptance(const ft_study *s, const ft_cell *cell, int n_threads,
                                     ft_estimate *e)
{
    const ft_study_receptance *r = &s->receptance;
    const double n_load = (double)(r->n_load ? r->n_load : 2);
    const double n_resp = (double)(r->n_resp ? r->n_resp : 1);
    /* the first load a node of the mesh (each plan has its own load) */
    const double x_load = r->n_load ? ft_position_x(cell, &r->load_at[0]) : 0.0;
    const ft_floquet_options fo = {.f_max_hz = r->f_max, .extra_x = &x_load, .n_extra_x = 1};
    ft__estimate fq, fd;
    ft_status st = ft__floquet_estimate(cell, &fo, 1, &fq);
    const ft_floquet_options fdo = {.f_max_hz = r->f_max};
    if (st == FT_OK)
        st = ft__floquet_estimate(cell, &fdo, 0, &fd);
    if (st != FT_OK)
        return st;
    double seg = 1.0; /* cells of the defect segment */
    if (s->n_defects) {
        long lo = s->defects[0].sleeper, hi = lo;
        for (size_t d = 1; d < s->n_defects; d++) {
            lo = s->defects[d].sleeper < lo ? s->defects[d].sleeper : lo;
            hi = s->defects[d].sleeper > hi ? s->defects[d].sleeper : hi;
        }
        seg = fmin(2000.0, (double)(hi - lo) / (double)(cell->n_bodies ? cell->n_bodies : 1)
                               + 2.0);
    }
    const double n = (double)r->points;
    /* the plans of every load, and the decay's, once per thread (response/analysis.c) */
    const double nw = ft__est_workers(n, n_threads);
    ft_estimate_item *it = ft__est_add_item(e, "receptance");
    it->memory_bytes = nw * (n_load * (1.0 + seg) * fq.bytes + fd.bytes)
                       + n * n_load * n_resp * 16.0
                       + n * (n_load * n_resp + 2.0) * 6.0 * TABLE_CELL_BYTES;
    /* with defects, the localised modes: max(4 n, 4000) evaluations of the whole structure
       (response/analysis.c), the segment and its regular neighbours */
    const double scan = s->n_defects ? fmax(4.0 * n, 4000.0) * (seg + 2.0) : 0.0;
    it->work_ops = (n * n_load * seg + n * 29.0 + 60.0 * 16.0 * n_load * seg + scan)
                   * (fq.work + 2000.0);
    ft__est_factor f[5];
    ft__est_mesh_factors(cell, r->f_max, "analyses.receptance.f_max", f);
    f[3] = (ft__est_factor){"analyses.receptance.points", n / 500.0};
    f[4] = (ft__est_factor){"defects", seg};
    const ft__est_factor fm[4] = {f[0], f[1], f[2], f[4]};
    snprintf(it->memory_key, sizeof it->memory_key, "%s", largest(fm, 4));
    snprintf(it->work_key, sizeof it->work_key, "%s", largest(f, 5));
    return FT_OK;
}

/* Moving loads: the continuous maps (speed x frequency points, a few hundred operations each),
 * the profiles; on a discrete layout the periodic track at every speed (and with
 * periodic_oscillating every (speed, f > 0)): about 2000 integrand evaluations a point, each
 * an LU of the fasteners' n_f x n_f lattice matrix and the sums over 2 x 16 + 1 harmonics,
 * plus eval_extra operations (two rails: the sleepers' condensation). points: the periodic
 * points, 0 on a continuous foundation. */
void ft__est_moving_cost(double nv, double nfr, double points, double nf, double nw,
                         double eval_extra, double *bytes, double *work)
{
    *bytes = nv * nfr * 8.0 * TABLE_CELL_BYTES + nw * (3.0 * 2000.0 * 32.0 + 4.0 * nf * nf * 16.0)
             + points * 33.0 * 8.0 * TABLE_CELL_BYTES;
    const double eval = 8.0 * nf * nf * nf / 3.0 + 33.0 * 200.0 * nf * nf + 2000.0 + eval_extra;
    *work = nv * nfr * 400.0 + points * 2000.0 * eval;
}

static void estimate_moving(const ft_study *s, const ft_cell *cell, int n_threads,
                            ft_estimate *e)
{
    const ft_study_moving *m = &s->moving;
    double nf = 0.0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        nf += (double)cell->bodies[i].n_fasteners;
    const double nv = (double)m->speed_points, nfr = (double)m->f_points;
    const double points = cell->continuous ? 0.0
                          : nv * (1.0 + (m->periodic_oscillating ? nfr : 0.0));
    /* the periodic plan once per thread (moving/periodic_plan.c) */
    const double nw = points > 0.0 ? ft__est_workers(points, n_threads) : 1.0;
    ft_estimate_item *it = ft__est_add_item(e, "moving_load");
    ft__est_moving_cost(nv, nfr, points, nf, nw, 0.0, &it->memory_bytes, &it->work_ops);
    double prof_bytes = 0.0, prof_work = 0.0;
    if (!cell->continuous) {
        /* the deflection lines (moving/analysis.c, periodic_profiles): 3 speeds, the load at a
           support and at mid-span, |xi| <= 10 m every P / round(P / 0.1 m); each exact point
           a component of every integrand evaluation (2000 a speed, each point its sums over
           the 33 harmonics), the quadrature holding every evaluation's 2 x 16 + 1 + n_exact
           components (measured: moving-load-track.yaml, 8.8 s and 20 MB peak against 0.3 s
           and 8.4 MiB estimated without them) */
        const double P = cell->period, h = P / fmax(1.0, nearbyint(P / 0.1));
        const double n_exact = 2.0 * (2.0 * floor(10.0 / h + 1e-9) + 1.0);
        const double nwp = ft__est_workers(3.0, n_threads);
        prof_bytes = nwp * 2000.0 * (33.0 + n_exact) * 16.0;
        prof_work = 3.0 * 2000.0
                    * (8.0 * nf * nf * nf / 3.0 + 33.0 * 200.0 * nf * (nf + n_exact) + 2000.0);
    }
    const ft__est_factor f[3] = {{"analyses.moving_load.speed.points", nv / 50.0},
                                 {"analyses.moving_load.frequency.points", nfr / 10.0},
                                 {"layout", nf}};
    ft__est_set_keys(it, f, 3, 3);
    /* the deflection lines' size is the discrete layout's (no key of the analysis sets it) */
    if (prof_bytes > it->memory_bytes)
        snprintf(it->memory_key, sizeof it->memory_key, "layout");
    if (prof_work > it->work_ops)
        snprintf(it->work_key, sizeof it->work_key, "layout");
    it->memory_bytes += prof_bytes;
    it->work_ops += prof_work;
}

/* Time domain: the plan; a run per speed (again for the settling run and the speeds after
 * it), the history rows of the history speeds. */
static ft_status estimate_time_domain(const ft_study *s, const ft_cell *cell, int n_threads,
                                      ft_estimate *e)
{
    const ft_study_time_domain *t = &s->time_domain;
    ft_time_domain_request rq;
    ft_time_domain_defect defs[FT_STUDY_MAX_DEFECTS];
    ft__run_td_request(s, cell, defs, &rq);
    ft__estimate td;
    ft_status st = ft__td_estimate(cell, &rq, &td);
    if (st != FT_OK)
        return st;
    const double nsp = (double)ft_time_domain_speed_count(&t->speeds);
    /* a speed's run state (its factor, vectors) once per thread on the shared plan
       (timedomain/moving.c); the analysis's default is 2 threads (timedomain/analysis.c) */
    const double nw = ft__est_workers(nsp, n_threads);
    ft_estimate_item *it = ft__est_add_item(e, "time_domain");
    const double steps_per_speed = nsp > 0.0 ? td.steps / nsp : 0.0;
    it->memory_bytes = td.bytes + (nw - 1.0) * td.run_bytes
                       + (double)t->n_history * steps_per_speed * 5.0 * TABLE_CELL_BYTES;
    it->work_ops = td.work * (t->settlement ? 2.0 : 1.0);
    const double nodes_ref = 1200.0;
    const ft__est_factor f[3] = {{"analyses.time_domain.track_length", td.nodes / nodes_ref},
                         {t->f_max > 0.0 ? "analyses.time_domain.f_max" : "analyses.time_domain",
                          steps_per_speed / 1e4},
                         {"analyses.time_domain.speeds", nsp}};
    ft__est_set_keys(it, f, 1, 3);
    return FT_OK;
}

/* Crosscheck: the time domain on its track for (a) points + (d) 5 harmonic runs of about 40
 * periods of 20 Hz each, (b) one run per speed and (c) one impulse run of 0.5 s; the frequency
 * domain beside it is small. The track is crosscheck.c's: its mesh at max(f_max, 1.1 times
 * the larger of the pinned-pinned frequency and the receptance peak near it, which lies within
 * a few per cent of it; 1.2 fpp bounds that) with 20 elements a bending wavelength (the
 * default 8 and the wheel's f_max made the estimate 0.85 of the measured peak), twice: the
 * plan of (a), (c), (d) and the viscous plan of (b) beside it. */
static ft_status estimate_crosscheck(const ft_study *s, const ft_cell *cell, ft_estimate *e)
{
    const ft_crosscheck_request *c = &s->crosscheck;
    ft_time_domain_request rq;
    memset(&rq, 0, sizeof rq);
    rq.track_length = c->track_length > 0.0 ? c->track_length : 120.0;
    const double span = ft_cell_longest_span(cell);
    const double fpp = !cell->continuous && span > 0.0 ? ft_pinned_pinned_hz(&cell->rail, span, 1)
                                                       : 1000.0;
    rq.f_max_hz = fmax(c->f_max > 0.0 ? c->f_max : 2000.0, 1.2 * fpp);
    rq.elements_per_wavelength = 20;
    rq.vehicle = c->vehicle;
    if (!(rq.vehicle.wheel_mass > 0.0)) {
        rq.vehicle.wheel_mass = 586.0;
        rq.vehicle.hertz_constant = 9.3e10; /* the default wheel (crosscheck.c) */
    }
    rq.speeds = (ft_time_domain_speeds){0.0, 0.0, 1.0, FT_TD_SPEED_M_S}; /* one 0.1 s run */
    ft__estimate td;
    ft_status st = ft__td_estimate(cell, &rq, &td);
    if (st != FT_OK)
        return st;
    /* td: one 0.1 s run on this plan, td.steps steps of dt = 0.1 s / td.steps at td.work /
       td.steps operations each (its plan's assembly, 2 % of that, counted in). Each check's
       steps (src/crosscheck):
       - (a) two harmonic runs per point, (d) five at the pinned-pinned peak: 64 steps a period
         (ft__td_harmonic_setup), 8 periods of switch-on, then 8-period windows until two agree
         to 1e-4; measured on the standard track: 24 - 32 periods for (a) (up to 64 at 1.3 - 2
         kHz), 2048 steps taken for each, and 128 - 144 periods for the lightly damped peak;
       - (b) one force run per speed over its run-in (ft__xc_b_run_in: max(4 P, B_RUN_IN_S V),
         or 4 relaxation times of a Maxwell law's slowest branch where longer) and the result
         window, three periods as ft__td_estimate takes it, at the plan's dt (check_moving.c);
       - (c) C_RECORD_S recorded at the plan's dt / C_DT_DIVIDE (check_impulse.c).
       That is derived, not fitted: tests/run/test_estimate.c shows it against the measured time. */
    const double dt = 0.1 / fmax(td.steps, 1.0), op_step = td.work / fmax(td.steps, 1.0);
    const double n_points = (double)(c->points ? c->points : XC_POINTS_DEFAULT);
    double steps = 2.0 * n_points * 2048.0 + 5.0 * 144.0 * 64.0
                   + C_RECORD_S * C_DT_DIVIDE / dt;
    const double *kmh = NULL;
    const size_t n_sp = ft__xc_speeds(c, &kmh);
    for (size_t i = 0; i < n_sp; i++) {
        const double V = kmh[i] / 3.6, P = cell->period;
        steps += V > 0.0 ? (ft__xc_b_run_in(cell, V) + 3.0 * P) / (V * dt) : 0.0;
    }
    ft_estimate_item *it = ft__est_add_item(e, "crosscheck");
    it->memory_bytes = 2.0 * td.bytes;
    it->work_ops = op_step * steps;
    snprintf(it->memory_key, sizeof it->memory_key, "analyses.crosscheck.track_length");
    const int points_lead = 2.0 * n_points * 2048.0 > C_RECORD_S * C_DT_DIVIDE / dt;
    snprintf(it->work_key, sizeof it->work_key, "%s",
             points_lead ? "analyses.crosscheck.points" : "analyses.crosscheck.track_length");
    return FT_OK;
}

void ft__est_totals(ft_estimate *e)
{
    e->memory_bytes = FT_ESTIMATE_BASE_BYTES;
    e->work_ops = 0.0;
    double worst_m = -1.0, worst_w = -1.0;
    for (size_t i = 0; i < e->n_items; i++) {
        const ft_estimate_item *it = &e->items[i];
        e->memory_bytes += it->memory_bytes;
        e->work_ops += it->work_ops;
        if (it->memory_bytes > worst_m) {
            worst_m = it->memory_bytes;
            snprintf(e->memory_key, sizeof e->memory_key, "%s", it->memory_key);
        }
        if (it->work_ops > worst_w) {
            worst_w = it->work_ops;
            snprintf(e->work_key, sizeof e->work_key, "%s", it->work_key);
        }
    }
}

/* An analysis whose plan would refuse the request: its message, at its section. */
ft_status ft__est_refused(ft_status st, const char *section)
{
    if (st == FT_ERR_NOMEM)
        return ft__fail(st, "out of memory");
    return ft__fail(FT_ERR_INVALID, "%s: %s", section, ft_errmsg());
}

ft_status ft_run_estimate(const ft_study *study, ft_estimate *e)
{
    return ft_run_estimate_threads(study, 0, e);
}

ft_status ft_run_estimate_threads(const ft_study *study, int n_threads, ft_estimate *e)
{
    if (!e)
        return ft__fail(FT_ERR_INVALID, "ft_run_estimate: no estimate");
    if (n_threads <= 0)
        n_threads = 2; /* ft_run_case's default (run.c) */
    memset(e, 0, sizeof *e);
    if (!study)
        return ft__fail(FT_ERR_INVALID, "ft_run_estimate: no study");
    ft__error_clear();
    if (study->rails == 2)
        return ft__run_track_estimate(study, n_threads, e);
    ft_cell cell;
    char err[512] = "";
    ft_status st = ft_study_build_cell(study, &cell, err, sizeof err);
    if (st != FT_OK)
        return ft__fail(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID, "%s", err);
    if (study->bands_enabled && (st = estimate_bands(study, &cell, n_threads, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.bands");
    if (st == FT_OK && study->receptance_enabled
        && (st = estimate_receptance(study, &cell, n_threads, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.receptance");
    if (st == FT_OK && study->moving_enabled)
        estimate_moving(study, &cell, n_threads, e);
    if (st == FT_OK && study->time_domain_enabled
        && (st = estimate_time_domain(study, &cell, n_threads, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.time_domain");
    if (st == FT_OK && study->crosscheck_enabled
        && (st = estimate_crosscheck(study, &cell, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.crosscheck");
    ft_cell_free(&cell);
    if (st == FT_OK)
        ft__est_totals(e);
    return st;
}
