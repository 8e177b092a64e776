/* What a two-rail case needs (run.h, ft_run_estimate_threads; docs/estimates.md, "Two
 * rails"): each analysis's memory and work from the study before anything is allocated, each
 * in its own function: the bands and the receptance (a rail meshed as one rail, four times;
 * the beam sleepers condensed densely at every frequency), the moving pairs (the periodic
 * moving load of one rail per family, ft__est_moving_cost, and the sleepers' condensation at
 * every harmonic), the time domain and the crosscheck (the finite two-rail track's size from
 * ft__ttd_estimate, the plan's own rules). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "floquet/floquet_internal.h"
#include "run/estimate_internal.h"
#include "run/run_internal.h"
#include "tracktd/ttd_estimate.h"
#include "util/error.h"

/* A beam sleeper of sn nodes (ft_track_mesh_size): its dofs are condensed densely at every
 * frequency, a type at a time: memory (2 sn)^2 complex entries, work the LU of that matrix. */
static void sleeper_cost(double sn, double *bytes, double *work)
{
    const double n = 2.0 * sn;
    *bytes = n * n * 16.0;
    *work = 8.0 * n * n * n / 3.0;
}

/* Bands: a rail of the track cell's period meshed as one rail at f_max, four times (two rails,
 * each sleeper a beam between them: about twice the dofs, a band twice as wide), each beam
 * sleeper condensed densely at every frequency. */
static ft_status track_bands(const ft_study *s, const ft_track_cell *tc, const ft_cell *cell,
                             ft_estimate *e)
{
    double rail_n, sl_b = 0.0, sl_w = 0.0;
    ft_track_mesh_size(tc, s->bands.f_max, &rail_n, &sl_b);
    sleeper_cost(sl_b, &sl_b, &sl_w);
    ft__estimate fq;
    const ft_floquet_options fo = {.f_max_hz = s->bands.f_max};
    const ft_status st = ft__floquet_estimate(cell, &fo, 0, &fq);
    if (st != FT_OK)
        return st;
    const double n = ft__est_bands_grid_count(&s->bands);
    ft_estimate_item *it = ft__est_add_item(e, "bands");
    it->memory_bytes = 4.0 * fq.bytes + sl_b + n * 8.0 * 6.0 * TABLE_CELL_BYTES;
    it->work_ops = (n + 4000.0 + 45.0 * BANDS_EDGES) * (4.0 * fq.work + sl_w + 8000.0);
    ft__est_factor f[4];
    ft__est_mesh_factors(cell, s->bands.f_max, "analyses.bands.f_max", f);
    f[3] = (ft__est_factor){s->bands.f_step > 0.0 ? "analyses.bands.f_step"
                                                  : "analyses.bands.points", n / 600.0};
    ft__est_set_keys(it, f, 3, 4);
    return FT_OK;
}

/* Receptance: as the bands, a plan per load. */
static ft_status track_receptance(const ft_study *s, const ft_track_cell *tc,
                                  const ft_cell *cell, ft_estimate *e)
{
    const ft_study_receptance *r = &s->receptance;
    double rail_n, sl_b = 0.0, sl_w = 0.0;
    ft_track_mesh_size(tc, r->f_max, &rail_n, &sl_b);
    sleeper_cost(sl_b, &sl_b, &sl_w);
    ft__estimate fq;
    const ft_floquet_options fo = {.f_max_hz = r->f_max};
    const ft_status st = ft__floquet_estimate(cell, &fo, 1, &fq);
    if (st != FT_OK)
        return st;
    const double nl = (double)(r->n_track_loads ? r->n_track_loads : 3), n = (double)r->points;
    ft_estimate_item *it = ft__est_add_item(e, "receptance");
    it->memory_bytes = 4.0 * nl * fq.bytes + sl_b + n * nl * 8.0 * 6.0 * TABLE_CELL_BYTES;
    it->work_ops = (n * nl + 29.0 * n + 60.0 * 16.0 * nl) * (4.0 * fq.work + sl_w + 8000.0);
    ft__est_factor f[4];
    ft__est_mesh_factors(cell, r->f_max, "analyses.receptance.f_max", f);
    f[3] = (ft__est_factor){"analyses.receptance.points", n / 500.0};
    ft__est_set_keys(it, f, 3, 4);
    return FT_OK;
}

/* The moving pairs (moving/track_moving.c): per family the periodic moving load of rail 0,
 * its bodies the sleepers with their fasteners on rail 0, at every speed (and with
 * periodic_oscillating every (speed, f > 0)); each integrand evaluation condenses every
 * sleeper once (its frequency's mesh: beam sleepers meshed up to the highest harmonic,
 * 16 V_max / P + f_max; measured: two-rail-moving.yaml, 3.45 s of user time against 5.2 s
 * estimated, the condensations 90 % of it). */
static void track_moving(const ft_study *s, const ft_track_cell *tc, int n_threads,
                         ft_estimate *e)
{
    const ft_study_moving *m = &s->moving;
    double nf = 0.0;
    for (size_t i = 0; i < tc->n_sleepers; i++)
        nf += (double)tc->sleepers[i].n_fasteners;
    const int pairs = m->pairs ? m->pairs : 3;
    const double fam = (double)((pairs & 1) + ((pairs >> 1) & 1));
    const double nv = (double)m->speed_points, nfr = (double)m->f_points;
    const double points = nv * (1.0 + (m->periodic_oscillating ? nfr : 0.0));
    const double f_top = 16.0 * m->speed_max / tc->period + m->f_max;
    double rail_n, sn = 0.0, sl_bytes, sl_work;
    ft_track_mesh_size(tc, f_top, &rail_n, &sn);
    sleeper_cost(sn, &sl_bytes, &sl_work);
    const double nw = ft__est_workers(points, n_threads);
    double bytes, work;
    ft__est_moving_cost(nv, nfr, points, nf, nw, (double)tc->n_sleepers * sl_work, &bytes, &work);
    ft_estimate_item *it = ft__est_add_item(e, "moving_load");
    it->memory_bytes = fam * (bytes + nw * sl_bytes);
    it->work_ops = fam * work;
    const ft__est_factor f[4] = {{"analyses.moving_load.speed.points", nv / 50.0},
                                 {"analyses.moving_load.frequency.points", nfr / 10.0},
                                 {"layout", nf},
                                 /* the condensation over the rest of an evaluation */
                                 {"track.sleeper", (double)tc->n_sleepers * sl_work
                                                       / (33.0 * 200.0 * nf * nf + 2000.0)}};
    ft__est_set_keys(it, f, 4, 4);
}

/* The two-rail time domain (tracktd/, ft__ttd_estimate): the plan and a run at every speed, a
 * run's state once more per further thread, the history rows held (a measured profile not yet
 * read: its wavelengths do not count, the dry run reads and checks it). */
static ft_status track_td(const ft_study *s, const ft_track_cell *tc, int n_threads,
                          ft_estimate *e)
{
    const ft_study_time_domain *t = &s->time_domain;
    ft_track_td_request rq;
    ft__run_track_td_request(s, &rq);
    for (int r = 0; r < 2; r++)
        if (rq.surface[r].kind == FT_TD_SURFACE_MEASURED && !rq.surface[r].profile_x)
            rq.surface[r].kind = FT_TD_SURFACE_SMOOTH;
    ft__estimate td;
    const ft_status st = ft__ttd_estimate(tc, &rq, &td);
    if (st != FT_OK)
        return st;
    const double nsp = (double)ft_time_domain_speed_count(&t->speeds);
    const double nw = ft__est_workers(nsp, n_threads);
    const double steps_per_speed = nsp > 0.0 ? td.steps / nsp : 0.0;
    const double n_obs = (double)(s->n_defects ? s->n_defects : 1);
    const double n_cols = (double)ft_track_td_history_n_columns((size_t)n_obs);
    ft_estimate_item *it = ft__est_add_item(e, "time_domain");
    it->memory_bytes = td.bytes + (nw - 1.0) * td.run_bytes
                       + (double)t->n_history * steps_per_speed * n_cols * TABLE_CELL_BYTES;
    it->work_ops = td.work;
    /* the reference: a 120 m track of 2 x 1,200 rail nodes (the one rail's, twice) */
    const ft__est_factor f[3] = {{"analyses.time_domain.track_length", td.nodes / 2400.0},
                                 {t->f_max > 0.0 ? "analyses.time_domain.f_max"
                                                 : "analyses.time_domain", steps_per_speed / 1e4},
                                 {"analyses.time_domain.speeds", nsp}};
    ft__est_set_keys(it, f, 1, 3);
    return FT_OK;
}

/* The crosscheck's runs of the plan (crosscheck/track_crosscheck.c, track_impulse.c), per
 * family: a static run (the plan's 0.1 s run at rest), (a) two harmonic runs a frequency and
 * (d) five around the peak, each about TXC_HARMONIC_STEPS steps (64 a period, some 25 periods
 * to the steady state: measured 0.22 s of user time a run on crosscheck-two-rail.yaml, 11.5e3
 * dofs), (c) one impulse of C_RECORD_S = 1 s at half the plan's step (20 of the 0.1 s run). */
#define TXC_HARMONIC_STEPS 1600.0
#define TXC_IMPULSE_RUNS_01 20.0

/* The two-rail crosscheck: the finite track at max(f_max, 1.2 f_pinned-pinned) with 20
 * elements a wavelength, at rest (its 0.1 s run: ft__ttd_estimate), the frequency domain
 * beside it small (rigid sleepers) or the sleepers' condensation at (d)'s 1000 scan
 * frequencies. */
static ft_status track_crosscheck(const ft_study *s, const ft_track_cell *tc, ft_estimate *e)
{
    const ft_crosscheck_request *c = &s->crosscheck;
    double spans[64], span = tc->period;
    const size_t ns = ft_track_cell_span_lengths(tc, spans, 64);
    if (ns > 0)
        span = spans[ns - 1];
    const double fpp = ft_pinned_pinned_hz(&tc->rail, span, 1);
    ft_track_td_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds = (ft_time_domain_speeds){0.0, 0.0, 1.0, FT_TD_SPEED_M_S};
    rq.wheelset.side = c->vehicle;
    if (!(rq.wheelset.side.wheel_mass > 0.0)) {
        rq.wheelset.side.wheel_mass = 586.0;
        rq.wheelset.side.hertz_constant = 9.3e10; /* the default wheel (track_crosscheck.c) */
    }
    rq.track_length = c->track_length > 0.0 ? c->track_length : 120.0;
    rq.f_max_hz = fmax(c->f_max > 0.0 ? c->f_max : 2000.0, 1.2 * fpp);
    rq.elements_per_wavelength = 20;
    ft__estimate td;
    const ft_status st = ft__ttd_estimate(tc, &rq, &td);
    if (st != FT_OK)
        return st;
    const double nf = (double)(c->points ? c->points : 12);
    double rail_n, sn = 0.0, sl_bytes, sl_work;
    ft_track_mesh_size(tc, 1.6 * fpp, &rail_n, &sn);
    sleeper_cost(sn, &sl_bytes, &sl_work);
    ft_estimate_item *it = ft__est_add_item(e, "crosscheck");
    it->memory_bytes = td.bytes + td.run_bytes + sl_bytes;
    const double step_work = td.steps > 0.0 ? td.work / td.steps : 0.0;
    it->work_ops = 2.0 * (td.work * (1.0 + TXC_IMPULSE_RUNS_01)
                          + (2.0 * nf + 5.0) * TXC_HARMONIC_STEPS * step_work
                          + 1000.0 * (double)tc->n_sleepers * sl_work);
    snprintf(it->memory_key, sizeof it->memory_key, "analyses.crosscheck.track_length");
    snprintf(it->work_key, sizeof it->work_key, "%s",
             nf > 6.0 ? "analyses.crosscheck.points" : "analyses.crosscheck.track_length");
    return FT_OK;
}

ft_status ft__run_track_estimate(const ft_study *s, int n_threads, ft_estimate *e)
{
    ft_track_cell tc;
    char err[512] = "";
    ft_status st = ft_study_build_track_cell(s, &tc, err, sizeof err);
    if (st != FT_OK)
        return ft__fail(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID, "%s", err);
    ft_cell cell;
    memset(&cell, 0, sizeof cell);
    cell.rail = s->rail;
    cell.period = tc.period;
    if (s->bands_enabled && (st = track_bands(s, &tc, &cell, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.bands");
    if (st == FT_OK && s->receptance_enabled
        && (st = track_receptance(s, &tc, &cell, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.receptance");
    if (st == FT_OK && s->moving_enabled)
        track_moving(s, &tc, n_threads, e);
    if (st == FT_OK && s->time_domain_enabled && (st = track_td(s, &tc, n_threads, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.time_domain");
    if (st == FT_OK && s->crosscheck_enabled && (st = track_crosscheck(s, &tc, e)) != FT_OK)
        st = ft__est_refused(st, "analyses.crosscheck");
    ft_track_cell_free(&tc);
    if (st == FT_OK)
        ft__est_totals(e);
    return st;
}
