/* tests/run — the study runner (ft_run_case): shipped studies through the library alone, their
 * headline figures against closed forms and independent routes, the figures against the tables
 * they summarise, the summary tables of a sweep, and the one way to fail.
 *
 * Golden values and their sources:
 *  - bands.pp_stop_lo_hz of the classic Timoshenko track is a band edge found by bisection of
 *    the Bloch problem (1e-12); the pinned-pinned frequency from the exact Timoshenko frequency
 *    equation is an independent route to the same number: 1e-10;
 *  - moving.critical_speed_m_s of an Euler-Bernoulli rail on a Winkler foundation:
 *    (4 c EI / m^2)^(1/4) (Mathews 1958); moving.cut_on_hz: sqrt(c / m) / 2 pi (closed forms);
 *  - time_domain.f_static_n = (wheel + body mass) g, g = 9.81 (exact in binary: one product);
 *  - settlement.max_m from Hettler's law u = 1e-3 s (F / 1 kN)^1.6 (1 + c ln N), s = 9.5e-4,
 *    c = 0.43 (seed 001 eq. 3), evaluated in this file from the peak ballast forces of
 *    settlement.csv: 1e-14;
 *  - receptance.peak_m_per_n is at least every point-receptance magnitude of receptance.csv, and
 *    tdr.band_1000_db_per_m equals the 1000 Hz row of tdr_third_octave.csv exactly.
 * Usage: test_runner STUDIES_DIR
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const char *studies;

/* Load STUDIES/name (with overrides) and run its case `c`; NULL (a failed check) on error. */
static void check_catalogue(const ft_run *run, const char *what);

/* Case c of the study file name (with the overrides ov) run by the library, its figures
 * checked against the catalogue (check_catalogue(run, what)); NULL when it failed. */
static ft_run *run_study(const char *name, const ft_override *ov, size_t n_ov, size_t c,
                         ft_study_set *set, const char *what)
{
    char path[1024];
    ft_diag diag;
    snprintf(path, sizeof path, "%s/%s", studies, name);
    if (!ftt_require(name, ft_study_load(path, ov, n_ov, set, &diag) == FT_OK, diag.message))
        return NULL;
    ft_run *run = NULL;
    const ft_run_options opts = {.layout_metrics = set->is_compare};
    if (!ftt_require(name, ft_run_case(&run, &set->cases[c].study, &opts) == FT_OK, ft_errmsg()))
        return NULL;
    check_catalogue(run, what);
    return run;
}

static void run_done(ft_run *run, ft_study_set *set)
{
    ft_run_destroy(run);
    ft_study_set_free(set);
}

static double figure(const ft_run *run, const char *name)
{
    const ft_figure *f = ft_run_find_figure(run, name);
    if (!f)
        ftt_check(0, "figure %s is present", name);
    return f ? f->value : NAN;
}

/* Every figure's name fits a catalogue pattern and carries that entry's unit. */
static void check_catalogue(const ft_run *run, const char *what)
{
    size_t n;
    const ft_figure_entry *cat = ft_figure_catalogue(&n);
    int ok = 1;
    for (size_t i = 0; i < ft_run_figure_count(run); i++) {
        const ft_figure *f = ft_run_figure(run, i);
        int found = 0;
        for (size_t k = 0; k < n && !found; k++) {
            /* a pattern's hole: <f> (a band centre), <n> (a count) */
            const char *p = cat[k].pattern, *hole = strchr(p, '<');
            const char *after = hole ? strchr(hole, '>') + 1 : NULL;
            const size_t pre = hole ? (size_t)(hole - p) : strlen(p);
            found = hole ? !strncmp(f->name, p, pre)
                               && strlen(f->name) > pre + strlen(after)
                               && !strcmp(f->name + strlen(f->name) - strlen(after), after)
                         : !strcmp(f->name, p);
            found = found && !strcmp(f->unit, cat[k].unit) && isfinite(f->value);
        }
        if (!found)
            ok = ftt_expect(0, "%s: figure %s (%s) is not in the catalogue", what, f->name,
                            f->unit);
    }
    ftt_require("every figure is a catalogue entry with its unit, finite", ok, what);
}

static void classic(void)
{
    ft_study_set set;
    ft_run *run = run_study("classic.yaml", NULL, 0, 0, &set, "classic.yaml");
    if (!run)
        return;
    const ft_rail *rail = &set.cases[0].study.rail;
    const double pp = ft_pinned_pinned_hz(rail, 0.6, 1);
    ftt_close("classic: bands.pp_stop_lo_hz = Timoshenko pinned-pinned frequency",
              figure(run, "bands.pp_stop_lo_hz"), pp, 1e-10, 0.0);
    ftt_close("classic: track.pinned_pinned_hz", figure(run, "track.pinned_pinned_hz"), pp,
              1e-15, 0.0);
    ftt_close("classic: track.period_m", figure(run, "track.period_m"), 0.6, 0.0, 0.0);
    /* the figures of the bands analysis are rows of band_edges.csv */
    const ft_table *e = ft_run_find_table(run, "band_edges.csv");
    ftt_require("classic: band_edges.csv is a table of the run", e != NULL, NULL);
    int cut_on = 0, stop1 = 0;
    for (size_t i = 1; e && i < ft_table_rows(e); i++) {
        const char *k = ft_table_get_text(e, i, 1), *prev = ft_table_get_text(e, i - 1, 1);
        if (!cut_on && !strcmp(k, "pass") && !strcmp(prev, "stop"))
            cut_on = ftt_close("classic: bands.cut_on_hz is the first pass band's lower edge",
                               figure(run, "bands.cut_on_hz"), ft_table_get_double(e, i, 2), 0,
                               0);
        if (!stop1 && !strcmp(k, "stop") && !strcmp(prev, "pass")) {
            stop1 = ftt_close("classic: bands.stop1_lo_hz", figure(run, "bands.stop1_lo_hz"),
                              ft_table_get_double(e, i, 2), 0, 0);
            ftt_close("classic: bands.stop1_hi_hz", figure(run, "bands.stop1_hi_hz"),
                      ft_table_get_double(e, i, 3), 0, 0);
        }
    }
    ftt_require("classic: cut-on and first stopping band found in band_edges.csv",
                cut_on && stop1, NULL);
    ftt_require("classic: no receptance figure without the receptance analysis",
                !ft_run_find_figure(run, "receptance.peak_m_per_n"), NULL);
    const char *json = ft_run_json(run);
    ftt_require("classic: run record holds the bands and the figures",
                json && strstr(json, "\"bands\"") && strstr(json, "\"figures\""), NULL);
    run_done(run, &set);
}

/* Two rails (issue 14): the figures of a shipped two-rail study are catalogue entries; the
 * out-of-phase family has its own; sleeper responses give the moment figure. (The two-rail
 * figures against the one-rail ones and the library: tests/run/test_run_two_rail.c.) */
static void two_rail(void)
{
    const ft_override ov[] = {{"analyses.receptance.points", "60"},
                              {"analyses.receptance.loads",
                               "[{kind: in-phase, at: support}, "
                               "{kind: out-of-phase, at: support}]"}};
    ft_study_set set;
    ft_run *run = run_study("fractured-sleeper.yaml", ov, 2, 2, &set,
                            "fractured-sleeper.yaml, crack at l/4");
    if (!run)
        return;
    static const char *const named[] = {"track.sleeper_mode1_hz", "bands.cut_on_hz",
                                        "bands.out_of_phase_cut_on_hz",
                                        "receptance.full_track_hz",
                                        "receptance.out_of_phase_full_track_hz",
                                        "receptance.sleeper_moment_peak_nm_per_n",
                                        "tdr.out_of_phase_band_1000_db_per_m"};
    for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
        ftt_check(ft_run_find_figure(run, named[i]) != NULL, "two rails: %s", named[i]);
    run_done(run, &set);
}

static void receptance(void)
{
    ft_study_set set;
    ft_run *run = run_study("receptance.yaml", NULL, 0, 0, &set, "receptance.yaml");
    if (!run)
        return;
    const ft_table *r = ft_run_find_table(run, "receptance.csv");
    const double peak = figure(run, "receptance.peak_m_per_n");
    double largest = 0.0;
    size_t col_abs = 0, col_resp = 0, col_load = 0;
    ft_table_find_column(r, "abs_m_per_n", &col_abs);
    ft_table_find_column(r, "response_at", &col_resp);
    ft_table_find_column(r, "load_at", &col_load);
    for (size_t i = 0; i < ft_table_rows(r); i++)
        if (!strcmp(ft_table_get_text(r, i, col_resp), ft_table_get_text(r, i, col_load)))
            largest = fmax(largest, ft_table_get_double(r, i, col_abs));
    ftt_check(largest > 0.0 && peak >= largest && peak < 1.5 * largest,
              "receptance: peak %.6g m/N >= every point receptance of the grid (%.6g m/N), "
              "refined by at most 50 %%", peak, largest);
    const ft_table *t = ft_run_find_table(run, "tdr_third_octave.csv");
    int found = 0;
    for (size_t i = 0; t && i < ft_table_rows(t); i++)
        if (fabs(ft_table_get_double(t, i, 0) - 1000.0) < 1e-9)
            found = ftt_close("receptance: tdr.band_1000_db_per_m is its table row",
                              figure(run, "tdr.band_1000_db_per_m"), ft_table_get_double(t, i, 1),
                              0, 0);
    ftt_require("receptance: the 1000 Hz band is in tdr_third_octave.csv", found, NULL);
    /* 10 Hz - 5 kHz holds the bands 12.5 ... 4000 Hz: names by IEC 61260 nominal centres */
    static const char *const named[] = {"tdr.band_12p5_db_per_m", "tdr.band_31p5_db_per_m",
                                        "tdr.band_63_db_per_m", "tdr.band_1250_db_per_m",
                                        "tdr.band_4000_db_per_m"};
    int all = 1;
    for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
        all &= ft_run_find_figure(run, named[i]) != NULL;
    size_t n_tdr = 0;
    for (size_t i = 0; i < ft_run_figure_count(run); i++)
        n_tdr += !strncmp(ft_run_figure(run, i)->name, "tdr.band_", 9);
    ftt_check(all && t && n_tdr == ft_table_rows(t) && n_tdr == 26,
              "receptance: one tdr.band figure per row of tdr_third_octave.csv (%zu; 26 bands "
              "12.5 Hz - 4 kHz), named by nominal centre (12p5, 31p5, 63, 1250, 4000)", n_tdr);
    run_done(run, &set);
}

static void moving_eb(void)
{
    /* the Mathews problem on an Euler-Bernoulli rail: closed-form critical speed and cut-on */
    const ft_override ov[] = {{"rail.beam", "euler-bernoulli"},
                              {"analyses.moving_load.speed.points", "5"},
                              {"analyses.moving_load.frequency.points", "5"}};
    ft_study_set set;
    ft_run *run =
        run_study("moving-load.yaml", ov, 3, 0, &set, "moving-load.yaml, Euler-Bernoulli");
    if (!run)
        return;
    const ft_study *s = &set.cases[0].study;
    const double c = s->foundation.stiffness, EI = s->rail.E * s->rail.second_moment,
                 m = s->rail.mass;
    ftt_close("moving: critical speed (4 c EI / m^2)^(1/4)",
              figure(run, "moving.critical_speed_m_s"), pow(4.0 * c * EI / (m * m), 0.25), 1e-13,
              0.0);
    ftt_close("moving: cut-on sqrt(c / m) / 2 pi", figure(run, "moving.cut_on_hz"),
              sqrt(c / m) / (2.0 * FTT_PI), 1e-14, 0.0);
    ftt_close("moving: foundation of a continuous layout is its own",
              figure(run, "moving.foundation_n_per_m2"), c, 0.0, 0.0);
    run_done(run, &set);
}

static void settlement(void)
{
    ft_study_set set;
    ft_run *run = run_study("settlement.yaml", NULL, 0, 0, &set, "settlement.yaml");
    if (!run)
        return;
    const ft_time_domain_vehicle *v = &set.cases[0].study.time_domain.vehicle;
    ftt_close("time domain: f_static = (wheel + body) g", figure(run, "time_domain.f_static_n"),
              (v->wheel_mass + v->body_mass) * 9.81, 1e-15, 0.0);
    const ft_table *t = ft_run_find_table(run, "settlement.csv");
    double u_max = 0.0;
    const double cycles = set.cases[0].study.time_domain.settlement_cycles;
    for (size_t i = 0; t && i < ft_table_rows(t); i++) {
        const double f = fmax(ft_table_get_double(t, i, 1), 0.0);
        u_max = fmax(u_max, 1e-3 * 9.5e-4 * pow(f / 1000.0, 1.6) * (1.0 + 0.43 * log(cycles)));
    }
    ftt_close("settlement: settlement.max_m = Hettler's law on the peak ballast forces",
              figure(run, "settlement.max_m"), u_max, 1e-14, 0.0);
    ftt_require("settlement: the settled sweep and its table exist",
                ft_run_find_figure(run, "settlement.f_max_n")
                    && ft_run_find_table(run, "contact_vs_speed_settled.csv"),
                NULL);
    ftt_require("settlement: held histories (no stream) are tables: none requested",
                ft_run_find_table(run, "history_100.csv") == NULL, NULL);
    run_done(run, &set);
}

static void sweep(void)
{
    ft_study_set set;
    char path[1024];
    ft_diag diag;
    snprintf(path, sizeof path, "%s/sweep-pads.yaml", studies);
    if (!ftt_require("sweep: load", ft_study_load(path, NULL, 0, &set, &diag) == FT_OK,
                     diag.message))
        return;
    ft_run *runs[16] = {NULL};
    int ok = set.n_cases <= 16;
    for (size_t c = 0; ok && c < set.n_cases; c++)
        ok = ft_run_case(&runs[c], &set.cases[c].study, NULL) == FT_OK;
    ftt_require("sweep: every case runs", ok, ft_errmsg());
    const char *names[3];
    ft_table *t[3];
    size_t n = 0;
    ok = ok && ft_run_summary_tables(&set, runs, &n, names, t) == FT_OK && n == 1
         && !strcmp(names[0], "cases.csv");
    ftt_require("sweep: one summary table, cases.csv", ok, ft_errmsg());
    /* every cell of cases.csv is its case's figure, as %.17g text (exact) */
    int cells = 0, match = 1;
    for (size_t c = 0; ok && c < set.n_cases; c++)
        for (size_t i = 0; i < ft_run_figure_count(runs[c]); i++) {
            const ft_figure *f = ft_run_figure(runs[c], i);
            size_t col;
            if (ft_table_find_column(t[0], f->name, &col) != FT_OK) {
                match = 0;
                continue;
            }
            match &= strtod(ft_table_get_text(t[0], c, col), NULL) == f->value;
            cells++;
        }
    ftt_check(ok && match && cells > 0, "sweep: cases.csv holds every case's %d figures exactly",
              cells);
    for (size_t i = 0; i < n; i++)
        ft_table_destroy(t[i]);
    for (size_t c = 0; c < set.n_cases && c < 16; c++)
        ft_run_destroy(runs[c]);
    ft_study_set_free(&set);
}

static void failure(void)
{
    /* a moving load on rigid supports: refused as the study's fault, nothing handed back */
    const ft_override ov[] = {{"support", "rigid"},
                              {"analyses", "{moving_load: {speed: {min: 10, max: 20, points: 2}}}"}};
    ft_study_set set;
    char path[1024];
    ft_diag diag;
    snprintf(path, sizeof path, "%s/classic.yaml", studies);
    if (!ftt_require("failure: load", ft_study_load(path, ov, 2, &set, &diag) == FT_OK,
                     diag.message))
        return;
    ft_run *run = (ft_run *)&set; /* must be overwritten with NULL */
    const ft_status st = ft_run_case(&run, &set.cases[0].study, NULL);
    ftt_check(st == FT_ERR_INVALID && run == NULL && strstr(ft_errmsg(), "rigid"),
              "failure: rigid supports under a moving load: status %d, run %s, \"%s\"", (int)st,
              run ? "set" : "NULL", ft_errmsg());
    ft_study_set_free(&set);
    ftt_check(ft_run_case(NULL, NULL, NULL) == FT_ERR_INVALID, "failure: no run pointer");
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_runner STUDIES_DIR\n");
        return 2;
    }
    studies = argv[1];
    classic();
    receptance();
    two_rail();
    moving_eb();
    settlement();
    sweep();
    failure();
    return ftt_summary("test_runner");
}
