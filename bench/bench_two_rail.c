/* Benchmark of the two-rail solvers (issue 14): the classic two-rail cell (UIC60 Timoshenko
 * rails, 0.6 m) over 10,000 frequencies, 10 Hz - 3 kHz, on rigid sleepers (target < 100 ms)
 * and on Timoshenko beam sleepers (target < 300 ms): the Bloch waves of every family (the band
 * sweep) and the point receptance with a cross receptance and the loaded sleeper's responses;
 * and, for scale, the V-shaped cell (the general eight-wave solver) and a 50-sleeper supercell.
 * Times are the process CPU time (the machine is shared: wall time follows the load of other
 * jobs), the best of 5 runs.
 * Run: build/bench/bench_two_rail (not a timed test; the figures go into the closing notes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trt.h"

static const ft_rail uic60 = FTT_UIC60;

/* the standard two-rail track of the checks (tests/two_rail/trt.h) */
static ft_track_cell cell_of(const ft_layout *L, const ft_sleeper *s)
{
    const ft_support pad = trt_pad();
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = *s;
    return trt_cell(&uic60, &pad, L, &tk);
}

/* A sweep to time: one of the two solvers at frequency i of n. */
typedef struct job {
    ft_track_floquet *fq;
    ft_track_receptance_plan *rp;
} job;

static int run_one(job *j, size_t i, size_t n)
{
    const double t = (double)i / (double)(n - 1);
    if (j->fq) {
        ft_track_wave w[FT_TRACK_WAVES];
        return ft_track_floquet_solve(j->fq, 2.0 * M_PI * (10.0 + 2990.0 * t), 0, w) != FT_OK;
    }
    double complex a[2], s[FT_SLEEPER_N_RESPONSES];
    return ft_track_receptance_eval(j->rp, 2.0 * M_PI * 10.0 * pow(300.0, t), 0, a, s) != FT_OK;
}

/* The best of 5 CPU timings of n frequencies, ms. */
static double best_ms(job *j, size_t n)
{
    double best = INFINITY;
    for (int r = 0; r < 5; r++) {
        const double t0 = ftt_cpu_now();
        for (size_t i = 0; i < n; i++)
            if (run_one(j, i, n) != 0) {
                fprintf(stderr, "bench: %s\n", j->fq ? ft_track_floquet_errmsg(j->fq)
                                                     : ft_track_receptance_errmsg(j->rp));
                exit(1);
            }
        best = fmin(best, 1e3 * (ftt_cpu_now() - t0));
    }
    return best;
}

/* the band sweep: every wave of every family, 10 Hz - 3 kHz */
static double bands_ms(const ft_track_cell *cell, size_t n)
{
    job j = {NULL, NULL};
    const ft_track_floquet_options o = {.f_max_hz = 3000.0};
    char err[256] = "";
    if (ft_track_floquet_create(&j.fq, cell, &o, err, sizeof err) != FT_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
    const double ms = best_ms(&j, n);
    ft_track_floquet_destroy(j.fq);
    return ms;
}

/* a load on rail 0 above sleeper 0: point and cross receptance, the sleeper's responses,
 * 10 Hz - 3 kHz log-spaced */
static double receptance_ms(const ft_track_cell *cell, size_t n)
{
    const double x = cell->sleepers[0].x_seat[0];
    const ft_track_load load = {FT_LOAD_RAIL0, x};
    const ft_track_point pts[2] = {{0, x}, {1, x}};
    const long sl = 0;
    job j = {NULL, NULL};
    char err[256] = "";
    if (ft_track_receptance_plan_create(&j.rp, cell, NULL, 0, &load, 1, pts, 2, &sl, 1, 3000.0, err,
                                        sizeof err) != FT_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
    const double ms = best_ms(&j, n);
    ft_track_receptance_plan_destroy(j.rp);
    return ms;
}

int main(void)
{
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_layout vshaped = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 10.0};
    const ft_support half = FTT_CHAIN;
    const ft_sleeper rigid = trt_rigid(&half), beam = trt_beam(FT_BEAM_TIMOSHENKO);
    ft_track_cell cr = cell_of(&classic, &rigid), cb = cell_of(&classic, &beam);
    ft_track_cell cv = cell_of(&vshaped, &beam);
    enum { NS = 50 };
    ft_custom_support cs[NS];
    for (int i = 0; i < NS; i++) {
        memset(&cs[i], 0, sizeof cs[i]);
        cs[i].x = 0.6 * i;
        cs[i].support.kind = FT_SUPPORT_ELASTIC;
        cs[i].support.pad = (ft_spring){120e6, 0.25, 0.0};
    }
    const ft_layout custom = {.kind = FT_LAYOUT_CUSTOM, .period = 0.6 * NS, .n_custom = NS,
                              .custom = cs};
    ft_track_cell cc = cell_of(&custom, &beam);
    (void)bands_ms(&cr, 2000); /* warm-up */
    const struct {
        const char *name;
        const ft_track_cell *cell;
        int receptance;
        size_t n;
        double target_ms;
    } runs[] = {
        {"classic, rigid sleepers, bands", &cr, 0, 10000, 100.0},
        {"classic, beam sleepers, bands", &cb, 0, 10000, 300.0},
        {"classic, rigid sleepers, receptance", &cr, 1, 10000, 100.0},
        {"classic, beam sleepers, receptance", &cb, 1, 10000, 300.0},
        {"v-shaped 10 deg, beam sleepers, bands", &cv, 0, 10000, 0.0},
        {"50-sleeper supercell, beam sleepers, bands", &cc, 0, 1000, 0.0},
    };
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        const double ms = runs[i].receptance ? receptance_ms(runs[i].cell, runs[i].n)
                                             : bands_ms(runs[i].cell, runs[i].n);
        printf("two-rail %-44s %6zu frequencies: %8.2f ms CPU", runs[i].name, runs[i].n, ms);
        if (runs[i].target_ms > 0.0)
            printf(" (target < %g ms)", runs[i].target_ms);
        printf("\n");
    }
    ft_track_cell_free(&cr);
    ft_track_cell_free(&cb);
    ft_track_cell_free(&cv);
    ft_track_cell_free(&cc);
    return 0;
}
