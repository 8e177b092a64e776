/* The damped start of the auto run-in (docs/theory-time-domain.md, "The damped start"), the
 * standard UIC60 track under the wheel of seed 001 over the 0.010 mm, 50 mm corrugation of
 * studies/corrugation.yaml at 180 km/h, where the start's ring (the wheel on the track, its
 * P2-like mode) lasts longest: the loss factors are mapped at the corrugation frequency, 1 kHz.
 * One 150 m track for every run, so that only the start differs:
 *  1. the auto run-in is TD_RUN_IN_S (0.15 s of travel) and starts damped at 50 Hz (run.json's
 *     run_in_m and start_omega_ref_rad_s);
 *  2. a requested run-in runs as requested, undamped: 0.3 s of travel (the former auto run-in;
 *     requested in metres, run_in, and in seconds of travel, run_in_s: the same run bit for
 *     bit) and the reference, 1.2 s (0.6 s moved the forces by 2.7e-3 of the force range of the
 *     corrugation sweep, 1.2 s by 3e-4 more, 2.4 s by 1.4e-4 more);
 *  3. the damped 0.15 s is closer to the reference than the undamped 0.3 s in f_min, f_max and
 *     f_mean, and within 1e-3 of the reference's force range (f_max - f_min) of it: the issue's
 *     accuracy; without the damped start 0.15 s missed by 4e-3 (undamped 0.3 s: 2.9e-3);
 *  4. the rule (start.c): the damped start shortens the run-in only where remapping the loss
 *     factors damps the wheel's mode on the track more than the undamped 0.3 s would. On a 50 m
 *     track at 180 km/h: the standard track starts damped; the same track with its support loss
 *     factors turned into the dashpots eta k / omega_m they are at the mode (52 Hz), which no
 *     mapping changes, keeps the undamped 0.3 s (the mode decays at ~110 1/s whatever the
 *     mapping: 0.3 s leave exp(-33) of the ring), and so does the undamped track (nothing
 *     decays: the damped start would leave all of the ring);
 *  5. the work estimate (ft__td_estimate, what `floqtrack estimate` and check add up) counts
 *     the steps each speed runs, its own run-in included: 100 km/h undamped (0.3 s), 180 km/h
 *     damped (0.15 s), on the 50 m track, equal to the runs' steps_total but for the rounding
 *     of each run up to a whole step (so within one step a speed); before, the estimate took
 *     0.3 s for every speed: 4000 steps too many at 180 km/h;
 *  6. the run-in on a short track (prerun.c): on the track from the decay (no track_length)
 *     120 km/h (undamped, near the sleeper passing's resonance) and 180 km/h (damped) run most
 *     of their run-in on 23 and 20 m tracks and move to their own 106-119 m: f_min, f_max and
 *     f_mean agree with the same runs on a requested track of their own length (the whole
 *     run-in there) within 1e-3 of the force range f_max - f_min (the accuracy; the
 *     corrugation sweep's error against its 2.4 s reference is 2.6e-3 of its range; measured
 *     here 3.0e-5 / 1.2e-5), with the same steps in all; the estimate (ft__td_estimate) counts
 *     the steps they run on the short track exactly, and none for 120 km/h over a hanging
 *     sleeper in the window (a defect: the run keeps its whole run-in on its own track); the
 *     peak ballast forces' run (run_ballast) runs on the plan's track throughout. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "timedomain/td_mesh.h"
#include "tdtest.h"

static int run(ft_time_domain_plan *p, double V, ft_time_domain_summary *s, const char *what)
{
    if (!p || ft_time_domain_run(p, V, s, NULL, NULL) != FT_OK) {
        ftt_fail("%s: %s", what, p ? ft_time_domain_errmsg(p) : ft_errmsg());
        return -1;
    }
    printf("%-22s run-in %6.2f m, start %7.2f rad/s, %6zu steps: f_min %.3f  f_max %.3f  "
           "f_mean %.3f N\n", what, s->run_in_m, s->start_omega_ref, s->steps_total, s->f_min_n,
           s->f_max_n, s->f_mean_n);
    return 0;
}

/* 180 km/h over the corrugation on an L m track, the corrugation sweep's mesh and step. */
static ft_time_domain_request request(double L)
{
    const ft_time_domain_request rq = {
        .speeds = {180.0, 180.0, 0.0, FT_TD_SPEED_KM_H},
        .vehicle = FTT_WHEEL,
        .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = 1e-5, .wavelength = 0.05},
        .track_length = L,
        .f_max_hz = 1666.6666666666667};
    return rq;
}

/* Part 4: the start rule of the cell at 180 km/h on a 50 m track: damped or not, its run-in. */
static void rule(const ft_cell *cell, int damped, const char *why, const char *what)
{
    const double V = 180.0 / 3.6;
    const ft_time_domain_request rq = request(50.0);
    ft_time_domain_summary s;
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    if (run(p, V, &s, what) == 0) {
        printf("%-22s start: %s\n", what, s.start_rule);
        const double t = damped ? 0.15 : 0.3;
        ftt_check(fabs(s.run_in_m - t * V) < 1e-9 && (s.start_omega_ref > 0.0) == damped
                      && strcmp(s.start_rule, why) == 0,
                  "%s: run-in %g m (%g s expected), start at %g rad/s, \"%s\"", what, s.run_in_m, t,
                  s.start_omega_ref, s.start_rule);
    }
    ft_time_domain_plan_destroy(p);
}

static void rules(const ft_cell *std)
{
    rule(std, 1, "damped", "standard track");
    ft_cell c;
    if (ft_cell_copy(&c, std) != FT_OK) {
        ftt_fail("cell copy: %s", ft_errmsg());
        return;
    }
    const double wm = 2.0 * M_PI * 52.0;
    for (size_t i = 0; i < c.n_bodies; i++) {
        ft_spring *sp[2] = {&c.bodies[i].support.pad, &c.bodies[i].support.ballast};
        for (int k = 0; k < 2; k++) {
            sp[k]->damping = sp[k]->loss_factor * sp[k]->stiffness / wm;
            sp[k]->loss_factor = 0.0;
        }
    }
    rule(&c, 0, "undamped: the undamped start leaves less than 1 % of the ring", "dashpots");
    c.rail.loss_factor = 0.0;
    for (size_t i = 0; i < c.n_bodies; i++)
        c.bodies[i].support.pad.damping = c.bodies[i].support.ballast.damping = 0.0;
    rule(&c, 0, "undamped: the damped start would leave more than 1 % of the ring",
         "undamped track");
    ft_cell_free(&c);
}

/* Part 5: the estimate's steps against the runs' at a damped and an undamped speed. */
static void estimate(const ft_cell *cell)
{
    ft_time_domain_request rq = request(50.0);
    rq.speeds = (ft_time_domain_speeds){100.0, 180.0, 80.0, FT_TD_SPEED_KM_H};
    ft__estimate e;
    if (ft__td_estimate(cell, &rq, &e) != FT_OK) {
        ftt_fail("estimate: %s", ft_errmsg());
        return;
    }
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    ft_time_domain_summary s[2];
    if (run(p, 100.0 / 3.6, &s[0], "estimate, 100 km/h") == 0
        && run(p, 180.0 / 3.6, &s[1], "estimate, 180 km/h") == 0) {
        const double ran = (double)(s[0].steps_total + s[1].steps_total);
        printf("estimate: %.1f steps, the runs %.0f (%s; %s)\n", e.steps, ran, s[0].start_rule,
               s[1].start_rule);
        ftt_check(s[0].start_omega_ref == 0.0 && s[1].start_omega_ref > 0.0,
                  "100 km/h starts undamped, 180 km/h damped");
        ftt_check(e.steps <= ran && e.steps > ran - 2.0, "estimate %.2f steps against %.0f run",
                  e.steps, ran);
    }
    ft_time_domain_plan_destroy(p);
}

/* Part 6 (the estimate): ft__td_estimate's steps of rq, those on a short track too, against
 * what the runs took (ran, ran_short): the same rule (ft__td_prerun_applies) and geometry, so
 * the short track's steps agree exactly and the total within the rounding of each run up to a
 * whole step (part 5). */
static void estimate_short(const ft_cell *cell, const ft_time_domain_request *rq, double ran,
                           double ran_short, const char *what)
{
    ft__estimate e;
    if (ft__td_estimate(cell, rq, &e) != FT_OK) {
        ftt_fail("%s: estimate: %s", what, ft_errmsg());
        return;
    }
    printf("%s: estimate %.1f steps, %.0f on a short track; the runs %.0f, %.0f\n", what, e.steps,
           e.run_in_track_steps, ran, ran_short);
    ftt_check(e.run_in_track_steps == ran_short && e.steps <= ran && e.steps > ran - 2.0,
              "%s: the estimate's %.0f steps on a short track (of %.2f) as the runs' %.0f (of "
              "%.0f)", what, e.run_in_track_steps, e.steps, ran_short, ran);
}

/* Part 6: the run-in on a short track against the whole run-in on the run's own track. */
static void short_track(const ft_cell *cell)
{
    ft_time_domain_request rq = request(0.0);
    rq.speeds = (ft_time_domain_speeds){120.0, 180.0, 60.0, FT_TD_SPEED_KM_H};
    ft_time_domain_plan *pa = tdt_plan(cell, &rq);
    const double v[2] = {120.0, 180.0};
    double ran = 0.0, ran_short = 0.0;
    int ran_all = pa != NULL;
    for (int i = 0; i < 2 && pa; i++) {
        ft_time_domain_summary sa, sb;
        char what[64];
        snprintf(what, sizeof what, "%g km/h, short run-in", v[i]);
        if (run(pa, v[i] / 3.6, &sa, what) != 0) {
            ran_all = 0;
            continue;
        }
        ran += (double)sa.steps_total;
        ran_short += (double)sa.run_in_track_steps;
        ft_time_domain_request rb = rq;
        rb.speeds = (ft_time_domain_speeds){v[i], v[i], 0.0, FT_TD_SPEED_KM_H};
        rb.track_length = sa.track_length_m;
        ft_time_domain_plan *pb = tdt_plan(cell, &rb);
        snprintf(what, sizeof what, "%g km/h, own track", v[i]);
        if (pb && run(pb, v[i] / 3.6, &sb, what) == 0) {
            printf("%g km/h: run-in on %.1f m for %zu of %zu steps, own track %.1f m\n", v[i],
                   sa.run_in_track_m, sa.run_in_track_steps, sa.steps_total, sa.track_length_m);
            ftt_check(sa.run_in_track_m > 0.0 && sa.run_in_track_m < 0.7 * sa.track_length_m
                          && sa.run_in_track_steps > sa.steps_total / 2 && sb.run_in_track_m == 0.0
                          && sa.steps_total == sb.steps_total && sa.run_in_m == sb.run_in_m
                          && sa.start_omega_ref == sb.start_omega_ref,
                      "%g km/h: the run-in on the short track (%g m, %zu steps), the same run-in "
                      "and %zu steps as on the own track", v[i], sa.run_in_track_m,
                      sa.run_in_track_steps, sb.steps_total);
            const double range = sb.f_max_n - sb.f_min_n;
            const double e[3] = {sa.f_min_n - sb.f_min_n, sa.f_max_n - sb.f_max_n,
                                 sa.f_mean_n - sb.f_mean_n};
            const char *name[3] = {"f_min", "f_max", "f_mean"};
            for (int k = 0; k < 3; k++) {
                printf("%g km/h %-6s short run-in against the own track: %.2e of the range "
                       "(%.0f N)\n", v[i], name[k], fabs(e[k]) / range, range);
                ftt_check(fabs(e[k]) < 1e-3 * range, "%g km/h %s: within 1e-3 of the range "
                          "(%.2e)", v[i], name[k], fabs(e[k]) / range);
            }
        }
        ft_time_domain_plan_destroy(pb);
    }
    if (ran_all)
        estimate_short(cell, &rq, ran, ran_short, "120, 180 km/h from the decay");
    /* a hanging sleeper (a defect, on the plan's track) in the window of the same track: the
     * run keeps its whole run-in on it, and the estimate counts no short track */
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(pa, &info);
    const double P = cell->period;
    const ft_time_domain_defect hang = {
        .kind = FT_TD_DEFECT_HANGING, .settlement = 1e-3,
        .x = P * (floor(info.window_start / P) + 1.0) + cell->bodies[0].x_centre};
    ft_time_domain_request rh = rq;
    rh.speeds = (ft_time_domain_speeds){120.0, 120.0, 0.0, FT_TD_SPEED_KM_H};
    rh.defects = &hang;
    rh.n_defects = 1;
    ft_time_domain_plan *ph = pa ? tdt_plan(cell, &rh) : NULL;
    ft_time_domain_summary sh;
    if (ph && run(ph, 120.0 / 3.6, &sh, "120 km/h, hanging sleeper") == 0) {
        ftt_check(sh.run_in_track_m == 0.0 && sh.run_in_track_steps == 0,
                  "a hanging sleeper: the whole run-in on the plan's track (%g m, %zu steps)",
                  sh.run_in_track_m, sh.run_in_track_steps);
        estimate_short(cell, &rh, (double)sh.steps_total, 0.0, "120 km/h, hanging sleeper");
    }
    ft_time_domain_plan_destroy(ph);
    /* the peak ballast forces of the plan's supports (ft_time_domain_run_ballast, the settling
     * run): the whole run on the plan's track, no short track (and no own track) */
    double fb[1024];
    ft_time_domain_summary sf;
    if (pa && info.n_supports <= sizeof fb / sizeof fb[0]) {
        if (ft_time_domain_run_ballast(pa, 120.0 / 3.6, &sf, fb, NULL) != FT_OK)
            ftt_fail("run_ballast: %s", ft_time_domain_errmsg(pa));
        else
            ftt_check(sf.run_in_track_m == 0.0 && sf.run_in_track_steps == 0
                          && sf.track_length_m == info.track_length,
                      "the peak ballast forces at 120 km/h: the whole run on the plan's %g m "
                      "track (%g m, %zu steps on a short track; %g m)", info.track_length,
                      sf.run_in_track_m, sf.run_in_track_steps, sf.track_length_m);
    } else if (pa) {
        ftt_fail("%zu supports: more than the test's %zu", info.n_supports,
                 sizeof fb / sizeof fb[0]);
    }
    ft_time_domain_plan_destroy(pa);
}

int main(void)
{
    ft_cell cell = tdt_standard_cell();
    const double V = 180.0 / 3.6;
    ft_time_domain_request rq = request(150.0);
    ft_time_domain_summary sa, so, sr;
    ft_time_domain_plan *pa = tdt_plan(&cell, &rq);
    rq.run_in = 0.3 * V;
    ft_time_domain_plan *po = tdt_plan(&cell, &rq);
    rq.run_in = 1.2 * V;
    ft_time_domain_plan *pr = tdt_plan(&cell, &rq);
    rq.run_in = 0.0;
    rq.run_in_s = 0.3;
    ft_time_domain_plan *ps = tdt_plan(&cell, &rq);
    if (run(pa, V, &sa, "auto (damped 0.15 s)") == 0 && run(po, V, &so, "requested 0.3 s")
        == 0 && run(pr, V, &sr, "requested 1.2 s (ref)") == 0) {
        ft_time_domain_summary ss;
        if (run(ps, V, &ss, "requested 0.3 s (s)") == 0)
            ftt_check(ss.run_in_m == so.run_in_m && ss.steps_total == so.steps_total
                          && ss.f_min_n == so.f_min_n && ss.f_max_n == so.f_max_n
                          && ss.f_mean_n == so.f_mean_n && ss.start_omega_ref == 0.0
                          && strcmp(ss.start_rule, "requested run_in") == 0,
                      "run_in_s 0.3 s = run_in %g m, bit for bit, undamped (\"%s\")",
                      so.run_in_m, ss.start_rule);
        ftt_check(fabs(sa.run_in_m - 0.15 * V) < 1e-9 && fabs(sa.start_omega_ref - 2.0 * M_PI * 50.0)
                      < 1e-9, "auto run-in %g m (0.15 s), damped start at %g rad/s (50 Hz)",
                  sa.run_in_m, sa.start_omega_ref);
        ftt_check(so.run_in_m == 0.3 * V && so.start_omega_ref == 0.0 && sr.run_in_m == 1.2 * V
                      && sr.start_omega_ref == 0.0,
                  "requested run-ins as requested (%g, %g m), undamped", so.run_in_m, sr.run_in_m);
        const double range = sr.f_max_n - sr.f_min_n;
        const double ea[3] = {sa.f_min_n - sr.f_min_n, sa.f_max_n - sr.f_max_n,
                              sa.f_mean_n - sr.f_mean_n};
        const double eo[3] = {so.f_min_n - sr.f_min_n, so.f_max_n - sr.f_max_n,
                              so.f_mean_n - sr.f_mean_n};
        const char *name[3] = {"f_min", "f_max", "f_mean"};
        for (int k = 0; k < 3; k++) {
            printf("%-6s against 1.2 s: damped 0.15 s %.2e, undamped 0.3 s %.2e of the range "
                   "(%.0f N)\n", name[k], fabs(ea[k]) / range, fabs(eo[k]) / range, range);
            ftt_check(fabs(ea[k]) <= fabs(eo[k]), "%s: damped 0.15 s (%.1f N) at least as close "
                      "to 1.2 s as undamped 0.3 s (%.1f N)", name[k], ea[k], eo[k]);
            ftt_check(fabs(ea[k]) < 1e-3 * range, "%s: damped 0.15 s within 1e-3 of the range "
                      "of 1.2 s (%.2e)", name[k], fabs(ea[k]) / range);
        }
    }
    ft_time_domain_plan_destroy(pa);
    ft_time_domain_plan_destroy(po);
    ft_time_domain_plan_destroy(pr);
    ft_time_domain_plan_destroy(ps);
    rules(&cell);
    estimate(&cell);
    short_track(&cell);
    ft_cell_free(&cell);
    return ftt_summary("test_td_start");
}
