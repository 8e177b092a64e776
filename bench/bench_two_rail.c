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

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const ft_rail uic60 = FTT_UIC60;

static ft_sleeper rigid_sleeper(void)
{
    const ft_support half = FTT_CHAIN;
    ft_sleeper s;
    if (ft_sleeper_from_half(&half, 2.6, &s, NULL, 0) != FT_OK)
        exit(1);
    return s;
}

/* the beam sleeper of tests/two_rail/trt.h, Timoshenko */
static ft_sleeper beam_sleeper(void)
{
    ft_sleeper s;
    memset(&s, 0, sizeof s);
    s.model = FT_SLEEPER_BEAM;
    s.beam = FT_BEAM_TIMOSHENKO;
    s.length = 2.6;
    s.mass = 320.0;
    s.E = 33e9;
    s.second_moment = 1.4e-4;
    s.A = 0.04904;
    s.G = 33e9 / 2.4;
    s.kappa = 5.0 / 6.0;
    s.loss_factor = 0.01;
    s.n_bed = 1;
    s.bed[0] = (ft_bed_zone){-1.3, 1.3, {100e6 / 2.6, 1.0, 0.0}};
    return s;
}

static ft_track_cell cell_of(const ft_layout *L, const ft_sleeper *s)
{
    ft_support pad = {0};
    pad.kind = FT_SUPPORT_ELASTIC;
    pad.pad = (ft_spring){120e6, 0.25, 0.0};
    ft_track tk = {.gauge = 1.5};
    tk.sleeper = *s;
    ft_track_cell c;
    char err[256];
    if (ft_track_cell_build(&c, &uic60, &pad, L, &tk, err, sizeof err) != FT_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
    return c;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the best of 5 CPU timings of n frequencies */
static double bands_ms(const ft_track_cell *cell, size_t n)
{
    ft_track_floquet *fq = NULL;
    const ft_track_floquet_options o = {.f_max_hz = 3000.0};
    if (ft_track_floquet_create(&fq, cell, &o) != FT_OK) {
        fprintf(stderr, "bench: %s\n", ft_track_floquet_errmsg(fq));
        exit(1);
    }
    double t[5];
    for (int r = 0; r < 5; r++) {
        const double t0 = ftt_cpu_now();
        ft_track_wave w[FT_TRACK_WAVES];
        for (size_t i = 0; i < n; i++)
            if (ft_track_floquet_solve(fq, 2.0 * M_PI * (10.0 + 2990.0 * (double)i / (double)(n - 1)),
                                       0, w) != FT_OK) {
                fprintf(stderr, "bench: %s\n", ft_track_floquet_errmsg(fq));
                exit(1);
            }
        t[r] = 1e3 * (ftt_cpu_now() - t0);
    }
    ft_track_floquet_destroy(fq);
    qsort(t, 5, sizeof *t, cmp);
    return t[0];
}

static double receptance_ms(const ft_track_cell *cell, size_t n)
{
    const double x = cell->sleepers[0].x_seat[0];
    const ft_track_load load = {FT_LOAD_RAIL0, x};
    const ft_track_point pts[2] = {{0, x}, {1, x}};
    const long sl = 0;
    ft_track_receptance_plan *p = NULL;
    if (ft_track_receptance_plan_create(&p, cell, NULL, 0, &load, 1, pts, 2, &sl, 1, 3000.0) != FT_OK) {
        fprintf(stderr, "bench: %s\n", ft_track_receptance_errmsg(p));
        exit(1);
    }
    double t[5];
    for (int r = 0; r < 5; r++) {
        const double t0 = ftt_cpu_now();
        double complex a[2], s[FT_SLEEPER_N_RESPONSES];
        for (size_t i = 0; i < n; i++)
            if (ft_track_receptance_eval(p, 2.0 * M_PI * 10.0 * pow(300.0, (double)i / (double)(n - 1)),
                                         0, a, s) != FT_OK) {
                fprintf(stderr, "bench: %s\n", ft_track_receptance_errmsg(p));
                exit(1);
            }
        t[r] = 1e3 * (ftt_cpu_now() - t0);
    }
    ft_track_receptance_plan_destroy(p);
    qsort(t, 5, sizeof *t, cmp);
    return t[0];
}

int main(void)
{
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_layout vshaped = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 10.0};
    const ft_sleeper rigid = rigid_sleeper(), beam = beam_sleeper();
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
    printf("two-rail classic, rigid sleepers, bands   10000 frequencies: %8.2f ms (target < 100 ms)\n",
           bands_ms(&cr, 10000));
    printf("two-rail classic, beam sleepers,  bands   10000 frequencies: %8.2f ms (target < 300 ms)\n",
           bands_ms(&cb, 10000));
    printf("two-rail classic, rigid sleepers, receptance 10000 freq.:    %8.2f ms (target < 100 ms)\n",
           receptance_ms(&cr, 10000));
    printf("two-rail classic, beam sleepers,  receptance 10000 freq.:    %8.2f ms (target < 300 ms)\n",
           receptance_ms(&cb, 10000));
    printf("two-rail v-shaped 10 deg, beam sleepers, bands 10000 freq.:  %8.2f ms\n",
           bands_ms(&cv, 10000));
    printf("two-rail 50-sleeper supercell, beam sleepers, bands 1000:    %8.2f ms\n",
           bands_ms(&cc, 1000));
    ft_track_cell_free(&cr);
    ft_track_cell_free(&cb);
    ft_track_cell_free(&cv);
    ft_track_cell_free(&cc);
    return 0;
}
