/* tests/run — the one way to fail (include/floqtrack/status.h) for every create / plan
 * function of the library:
 *  - bad input: the call returns an error status, *out is NULL (it was set to garbage before),
 *    and ft_errmsg() holds a message that names what is wrong;
 *  - out of memory at every allocation: the library's malloc, calloc and realloc are wrapped at
 *    link time (-Wl,--wrap) so that allocation k fails, for k = 1, 2, ... until the call gets
 *    through; every call then returns FT_OK (with a usable object) or an error with *out NULL
 *    and a message, and leaves nothing allocated (under -Db_sanitize=address the leak checker
 *    turns a leak on an error path into a failure);
 *  - the whole runner, ft_run_case, on one small case of a few shipped studies (bands,
 *    receptance, moving load, time domain, two rails): out of memory at every one of its first
 *    200 allocations and then at allocations 15 % apart up to its last, each a clean status
 *    with a one-line message and no run (nothing the caller could write half).
 * Usage: test_failure STUDIES_DIR
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "ft_nomem.h"
#include "ft_test.h"

static ft_cell cell; /* the standard classic track */

/* One create call: returns its status, the object in *obj (destroyed by the caller). */
typedef ft_status (*create_fn)(void **obj, int bad);
typedef void (*destroy_fn)(void *obj);

static ft_status floquet(void **o, int bad)
{
    ft_cell c = cell;
    ft_rail r = cell.rail;
    r.E = bad ? -1.0 : r.E;
    c.rail = r;
    return ft_floquet_create((ft_floquet **)o, &c, NULL);
}
static void floquet_free(void *o) { ft_floquet_destroy(o); }

static ft_status bands(void **o, int bad)
{
    const ft_bands_request rq = {.f_min = bad ? 100.0 : 10.0, .f_max = 50.0 + 950.0 * !bad,
                                 .points = 20};
    return ft_bands_plan_create((ft_bands_plan **)o, &cell, &rq);
}
static void bands_free(void *o) { ft_bands_plan_destroy(o); }
/* with two threads: a solver per thread */
static ft_status bands_threads(void **o, int bad)
{
    const ft_bands_request rq = {.f_min = bad ? 100.0 : 10.0, .f_max = 50.0 + 950.0 * !bad,
                                 .points = 20, .n_threads = 2};
    return ft_bands_plan_create((ft_bands_plan **)o, &cell, &rq);
}

static ft_status receptance(void **o, int bad)
{
    const double x = 0.1, xr[2] = {0.1, 0.4};
    return ft_receptance_plan_create((ft_receptance_plan **)o, &cell, &x, bad ? 0 : 1, xr, 2,
                                     2000.0);
}
static void receptance_free(void *o) { ft_receptance_plan_destroy(o); }

static ft_status defects(void **o, int bad)
{
    const ft_defect d = {.sleeper = 0, .kind = FT_DEFECT_FRACTURED,
                         .stiffness_factor = bad ? 5.0 : 0.5};
    const double x = 0.3;
    return ft_receptance_plan_create_defects((ft_receptance_plan **)o, &cell, &d, 1, &x, 1, &x, 1,
                                             2000.0);
}

static ft_status moving_continuous(void **o, int bad)
{
    const ft_spring fnd = {1e8, 0.2, 0.0};
    const ft_moving_request rq = {.n_speeds = bad ? 0 : 5, .speed_min_m_s = 10,
                                  .speed_max_m_s = 100, .n_freq = 3, .f_min_hz = 0,
                                  .f_max_hz = 100};
    return ft_moving_continuous_plan_create((ft_moving_continuous_plan **)o, &cell.rail, &fnd, &rq);
}
static void moving_continuous_free(void *o) { ft_moving_continuous_plan_destroy(o); }

static ft_status moving_periodic(void **o, int bad)
{
    const double v[2] = {20.0, bad ? -5.0 : 40.0};
    const ft_moving_periodic_request rq = {.speeds_m_s = v, .n_speeds = 2, .force_n = 1.0};
    return ft_moving_periodic_plan_create((ft_moving_periodic_plan **)o, &cell, &rq);
}
static void moving_periodic_free(void *o) { ft_moving_periodic_plan_destroy(o); }
/* with two threads: a plan per thread */
static ft_status periodic_threads(void **o, int bad)
{
    const double v[2] = {20.0, bad ? -5.0 : 40.0};
    const ft_moving_periodic_request rq = {.speeds_m_s = v, .n_speeds = 2, .force_n = 1.0,
                                           .n_threads = 2};
    return ft_moving_periodic_plan_create((ft_moving_periodic_plan **)o, &cell, &rq);
}

static ft_status time_domain(void **o, int bad)
{
    ft_time_domain_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds = (ft_time_domain_speeds){100.0, 100.0, 10.0, FT_TD_SPEED_KM_H};
    rq.vehicle = (ft_time_domain_vehicle)FTT_WHEEL;
    rq.track_length = bad ? -30.0 : 30.0;
    return ft_time_domain_plan_create((ft_time_domain_plan **)o, &cell, &rq);
}
static void time_domain_free(void *o) { ft_time_domain_plan_destroy(o); }

static ft_track_cell track_cell; /* two rails: the standard pads on rigid sleepers */
static ft_track_cell beam_cell;  /* and on concrete beam sleepers on under-sleeper pads */

static ft_status track_td(void **o, int bad)
{
    ft_track_td_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds = (ft_time_domain_speeds){100.0, 100.0, 10.0, FT_TD_SPEED_KM_H};
    rq.wheelset.side = (ft_time_domain_vehicle)FTT_WHEEL;
    rq.track_length = bad ? -30.0 : 30.0;
    const ft_track_defect d = {.sleeper = 20, .seat = 1, .kind = FT_DEFECT_FRACTURED,
                               .stiffness_factor = 0.5};
    rq.defects = &d;
    rq.n_defects = 1;
    return ft_track_td_plan_create((ft_track_td_plan **)o, &track_cell, &rq);
}
static void track_td_free(void *o) { ft_track_td_plan_destroy(o); }

static ft_status track_td_beam(void **o, int bad)
{
    ft_track_td_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds = (ft_time_domain_speeds){100.0, 100.0, 10.0, FT_TD_SPEED_KM_H};
    rq.wheelset.side = (ft_time_domain_vehicle)FTT_WHEEL;
    rq.track_length = 30.0;
    rq.f_max_hz = bad ? -1.0 : 1000.0;
    const ft_track_defect d = {.sleeper = 20, .seat = -1, .kind = FT_DEFECT_FRACTURED,
                               .crack = {.present = 1, .position = 0.4,
                                         .rotational = {1e6, 0.0, 0.0}}};
    rq.defects = &d;
    rq.n_defects = 1;
    return ft_track_td_plan_create((ft_track_td_plan **)o, &beam_cell, &rq);
}

/* The two-rail Bloch problem, bands and receptance: their message also in err, the same as the
 * thread's channel's. */
static ft_status same_message(const char *name, ft_status st, const char *err)
{
    ftt_check(st == FT_OK || strcmp(err, ft_errmsg()) == 0, "%s: err \"%s\" is the thread's "
              "message \"%s\"", name, err, ft_errmsg());
    return st;
}

static ft_status track_floquet(void **o, int bad)
{
    char err[256];
    const ft_track_floquet_options fo = {.f_max_hz = bad ? -1.0 : 2000.0};
    return same_message("ft_track_floquet_create",
                        ft_track_floquet_create((ft_track_floquet **)o, &beam_cell, &fo, err,
                                                sizeof err), err);
}
static void track_floquet_free(void *o) { ft_track_floquet_destroy(o); }

static ft_status track_bands(void **o, int bad)
{
    char err[256];
    const ft_bands_request rq = {.f_min = bad ? 100.0 : 10.0, .f_max = 50.0 + 950.0 * !bad,
                                 .points = 20};
    return same_message("ft_track_bands_plan_create",
                        ft_track_bands_plan_create((ft_track_bands_plan **)o, &beam_cell, &rq,
                                                   err, sizeof err), err);
}
static void track_bands_free(void *o) { ft_track_bands_plan_destroy(o); }

static ft_status track_receptance(void **o, int bad)
{
    char err[256];
    const ft_track_defect d = {.sleeper = 0, .seat = 0, .kind = FT_DEFECT_FRACTURED,
                               .stiffness_factor = bad ? 5.0 : 0.5};
    const ft_track_load ld = {FT_LOAD_IN_PHASE, 0.3};
    const ft_track_point rp[2] = {{0, 0.3}, {1, 0.3}};
    const long sl = 0;
    const ft_status st = ft_track_receptance_plan_create((ft_track_receptance_plan **)o,
                                                         &beam_cell, &d, 1, &ld, 1, rp, 2, &sl, 1,
                                                         2000.0, err, sizeof err);
    return same_message("ft_track_receptance_plan_create", st, err);
}
static void track_receptance_free(void *o) { ft_track_receptance_plan_destroy(o); }
/* the pairs of a moving wheelset on two rails (track_moving.h): rigid and beam sleepers, two
   threads (a plan per thread and pair, each with its sleeper types) */
static ft_status track_moving_on(void **o, int bad, const ft_track_cell *c, int threads)
{
    const double v[2] = {20.0, bad ? -5.0 : 40.0};
    const ft_track_moving_request rq = {
        .load = {.speeds_m_s = v, .n_speeds = 2, .force_n = 1.0, .n_threads = threads}};
    return ft_track_moving_plan_create((ft_track_moving_plan **)o, c, &rq);
}
static ft_status track_moving(void **o, int bad) { return track_moving_on(o, bad, &track_cell, 1); }
static ft_status track_moving_beam(void **o, int bad)
{
    return track_moving_on(o, bad, &beam_cell, 2);
}
static void track_moving_free(void *o) { ft_track_moving_plan_destroy(o); }

static ft_status table(void **o, int bad)
{
    const char *const names[2] = {"f_hz", bad ? "f_hz" : "abs_m_per_n"};
    const ft_column_type types[2] = {FT_COL_DOUBLE, FT_COL_DOUBLE};
    return ft_table_create((ft_table **)o, 2, names, types);
}
static void table_free(void *o) { ft_table_destroy(o); }

static const struct {
    const char *name;
    create_fn create;
    destroy_fn destroy;
    const char *bad_message; /* a word the bad input's message holds */
} calls[] = {
    {"ft_floquet_create", floquet, floquet_free, "E"},
    {"ft_bands_plan_create", bands, bands_free, "grid"},
    {"ft_bands_plan_create (2 threads)", bands_threads, bands_free, "grid"},
    {"ft_receptance_plan_create", receptance, receptance_free, "load"},
    {"ft_receptance_plan_create_defects", defects, receptance_free, "factor"},
    {"ft_moving_continuous_plan_create", moving_continuous, moving_continuous_free, "speed"},
    {"ft_moving_periodic_plan_create", moving_periodic, moving_periodic_free, "speed"},
    {"ft_moving_periodic_plan_create (2 threads)", periodic_threads, moving_periodic_free, "speed"},
    {"ft_time_domain_plan_create", time_domain, time_domain_free, "track_length"},
    {"ft_track_td_plan_create", track_td, track_td_free, "track_length"},
    {"ft_track_td_plan_create (beam sleepers)", track_td_beam, track_td_free, "f_max"},
    {"ft_track_floquet_create", track_floquet, track_floquet_free, "f_max"},
    {"ft_track_bands_plan_create", track_bands, track_bands_free, "grid"},
    {"ft_track_receptance_plan_create", track_receptance, track_receptance_free, "factor"},
    {"ft_track_moving_plan_create", track_moving, track_moving_free, "speed"},
    {"ft_track_moving_plan_create (beam, 2 threads)", track_moving_beam, track_moving_free, "speed"},
    {"ft_table_create", table, table_free, "column"},
};

static void *garbage(void) { return (void *)(size_t)0x1; }

/* ft_run_case on the first case of dir/name (with its overrides) on one thread (the countdown
 * is not thread-safe): with allocation k failing for k = 0 .. 199, then k += k / 7 + 1, until
 * a run gets through without a failed allocation. */
static void run_case_failures(const char *dir, const char *name, const ft_override *ov,
                              size_t n_ov)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    ft_study_set set;
    ft_diag diag;
    if (!ftt_check(ft_study_load(path, ov, n_ov, &set, &diag) == FT_OK, "%s: loaded (%s)", name,
                   diag.message))
        return;
    const ft_run_options opts = {.n_threads = 1};
    int ok = 1;
    long k, tried = 0;
    for (k = 0; k < 10000000; k = k < 200 ? k + 1 : k + k / 7 + 1) {
        failed = 0;
        countdown = k;
        ft_run *run = (ft_run *)garbage();
        const ft_status st = ft_run_case(&run, &set.cases[0].study, &opts);
        countdown = -1;
        tried++;
        if (st == FT_OK) {
            ok &= run != NULL;
            ft_run_destroy(run);
            if (!failed)
                break; /* through without a failed allocation: past the last one */
            continue;
        }
        const char *msg = ft_errmsg();
        if (run != NULL || !msg[0] || strchr(msg, '\n')) {
            ok = 0;
            printf("FAIL ft_run_case %s: allocation %ld failed: status %d, run %s, \"%s\"\n",
                   name, k, (int)st, run ? "left" : "NULL", msg);
            if (run && run != garbage())
                ft_run_destroy(run);
        }
    }
    ftt_check(ok, "ft_run_case %s: out of memory at %ld allocations up to %ld: a status, a "
              "one-line message and no run, or a usable run", name, tried, k);
    ft_study_set_free(&set);
}

static void run_cases(const char *dir)
{
    /* each study made small by its overrides */
    static const struct {
        const char *study;
        size_t n_ov;
        ft_override ov[3];
    } runs[] = {
        {"classic.yaml", 1,
         {{"analyses.bands", "{f_min: 10, f_max: 400, points: 6, edge_scan_points: 100}"}}},
        {"receptance.yaml", 3,
         {{"analyses.bands", "{f_min: 10, f_max: 100, points: 3}"},
          {"analyses.receptance.f_max", "300"},
          {"analyses.receptance.points", "6"}}},
        {"moving-load.yaml", 2,
         {{"analyses.moving_load.speed.points", "3"},
          {"analyses.moving_load.frequency.points", "2"}}},
        {"corrugation.yaml", 3,
         {{"analyses.time_domain.track_length", "30"},
          {"analyses.time_domain.speeds", "{min: 100, max: 100, step: 10, unit: km/h}"},
          {"analyses.time_domain.history", "[100]"}}},
        {"under-sleeper-pads.yaml", 3,
         {{"analyses.bands", "{f_min: 10, f_max: 300, points: 4}"},
          {"analyses.receptance.f_max", "300"},
          {"analyses.receptance.points", "4"}}},
    };
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++)
        run_case_failures(dir, runs[i].study, runs[i].ov, runs[i].n_ov);
}

int main(int argc, char **argv)
{
    const ft_rail rail = FTT_UIC60;
    const ft_support sup = FTT_CHAIN;
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    if (ft_cell_build(&cell, &rail, &sup, NULL, &lay, NULL, 0) != FT_OK)
        return 2;
    const ft_support pad = {.kind = FT_SUPPORT_ELASTIC, .pad = sup.pad};
    ft_track tk = {.gauge = 1.5};
    if (ft_sleeper_from_half(&sup, 2.6, &tk.sleeper, NULL, 0) != FT_OK
        || ft_track_cell_build(&track_cell, &rail, &pad, &lay, &tk, NULL, 0) != FT_OK)
        return 2;
    ft_track tb = {.gauge = 1.5};
    tb.sleeper = (ft_sleeper){.model = FT_SLEEPER_BEAM, .beam = FT_BEAM_TIMOSHENKO, .length = 2.6,
                              .mass = 320.0, .E = 33e9, .second_moment = 1.4e-4, .A = 0.04904,
                              .G = 33e9 / 2.4, .kappa = 5.0 / 6.0, .loss_factor = 0.01,
                              .has_usp = 1, .usp = {60e6 / 2.6, 0.2, 0.0}, .n_bed = 1,
                              .bed = {{-1.3, 1.3, {100e6 / 2.6, 1.0, 0.0}}}};
    if (ft_track_cell_build(&beam_cell, &rail, &pad, &lay, &tb, NULL, 0) != FT_OK)
        return 2;
    for (size_t i = 0; i < sizeof calls / sizeof calls[0]; i++) {
        /* bad input */
        void *o = garbage();
        const ft_status st = calls[i].create(&o, 1);
        ftt_check(st != FT_OK && o == NULL && ft_errmsg()[0] && strstr(ft_errmsg(),
                  calls[i].bad_message),
                  "%s, bad input: status %d, object %s, \"%s\"", calls[i].name, (int)st,
                  o ? "left" : "NULL", ft_errmsg());
        if (st == FT_OK)
            calls[i].destroy(o);
        /* out of memory at allocation k = 0, 1, ... */
        int ok = 1;
        long k;
        for (k = 0; k < 100000; k++) {
            failed = 0;
            countdown = k;
            o = garbage();
            const ft_status s2 = calls[i].create(&o, 0);
            countdown = -1;
            if (s2 == FT_OK) {
                ok &= o != NULL;
                calls[i].destroy(o);
                if (!failed)
                    break; /* through without a failed allocation: every one was tried */
                continue;
            }
            if (!(o == NULL && ft_errmsg()[0])) {
                ok = 0;
                printf("FAIL %s: allocation %ld failed: status %d, object %s, \"%s\"\n",
                       calls[i].name, k, (int)s2, o ? "left" : "NULL", ft_errmsg());
                if (o && o != garbage())
                    calls[i].destroy(o);
            }
        }
        ftt_check(ok, "%s: out of memory at each of its %ld allocations: NULL and a message, or "
                  "a usable object", calls[i].name, k);
    }
    if (argc > 1)
        run_cases(argv[1]);
    ft_cell_free(&cell);
    ft_track_cell_free(&track_cell);
    ft_track_cell_free(&beam_cell);
    return ftt_summary("test_failure");
}
