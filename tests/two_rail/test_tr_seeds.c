/* The seed papers' findings on the two-rail model: what the three shipped studies
 * studies/fractured-sleeper.yaml, v-shaped-vs-classic.yaml and under-sleeper-pads.yaml
 * compute, with the same parameters (docs/theory-two-rail.md,
 * "The seed papers"). The numbers are printed for the discussion in the docs; the checks are
 * only what must hold whatever the numbers (Rayleigh's monotony: a structure made softer
 * somewhere is more compliant under a static load, so a crack or an under-sleeper pad in series
 * can only raise the static deflection; 1e-6 of margin for the inertia left at 0.1 Hz):
 *  (1) seed 000: a fractured sleeper (two beams: no moment, no shear across the crack) at three
 *      crack positions along it: the centre, l/4 and l/3 from the centre (0.65 m inside the rail
 *      seat at 0.75 m, 0.867 m outside it); the rail deflection under a wheelset above it and
 *      the receptances 10 Hz - 2 kHz, against the intact sleeper;
 *  (2) seed 002: classic against V-shaped sleepers (10 degrees), the same sleepers and pads:
 *      the quasi-static deflection under a wheelset at every position along the layout's period
 *      (its largest value and its variation), two rails and, for contrast, one rail;
 *  (3) seed 003: a sleeper on a bed of 0.1 N/mm^3 under its centre and 0.2 under its ends, with
 *      no under-sleeper pad and with pads of 0.15 and 0.3 N/mm^3: the static deflection of rail
 *      and sleeper under a wheelset and the full-track resonance. */
#include "trt.h"

static const ft_rail uic60 = FTT_UIC60;

/* |w| on rail `rail` at x for a load kind at x, at f (undamped when f < 1 Hz: the static
 * limit), with defects. */
static double w_at(const ft_track_cell *cell, const ft_track_defect *d, size_t nd,
                   ft_track_load_kind kind, double x, int rail, double f)
{
    const ft_track_load load = {kind, x};
    const ft_track_point pt = {rail, x};
    ft_track_receptance_plan *p = NULL;
    char err[256] = "";
    double complex a = NAN;
    if (ft_track_receptance_plan_create(&p, cell, d, nd, &load, 1, &pt, 1, NULL, 0, 3000.0, err,
                                        sizeof err) != FT_OK
        || ft_track_receptance_eval(p, 2.0 * FTT_PI * f, f < 1.0, &a, NULL) != FT_OK)
        ftt_fail("receptance: %s %s", err, p ? ft_track_receptance_errmsg(p) : "");
    ft_track_receptance_plan_destroy(p);
    return cabs(a);
}

static ft_track_cell cell_of(const ft_layout *L, const ft_sleeper *s, const ft_support *pad)
{
    ft_track t = {.gauge = TRT_GAUGE};
    t.sleeper = *s;
    return trt_cell(&uic60, pad, L, &t);
}

/* ---- (1) seed 000 ------------------------------------------------------------------------- */

static void fractured(void)
{
    const ft_sleeper beam = trt_beam(FT_BEAM_TIMOSHENKO);
    const ft_support pad = trt_pad();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track_cell cell = cell_of(&classic, &beam, &pad);
    const double xs = cell.sleepers[0].x_seat[1]; /* the cracked sleeper's seats */
    const double pos[3] = {0.0, TRT_LENGTH / 4.0, TRT_LENGTH / 3.0};
    const char *name[3] = {"centre", "l/4 = 0.65 m", "l/3 = 0.867 m"};
    const double w0 = w_at(&cell, NULL, 0, FT_LOAD_IN_PHASE, xs, 1, 0.1);
    printf("     seed 000: intact sleeper: static wheelset deflection %.4g m/N\n", w0);
    for (int k = 0; k < 3; k++) {
        const ft_track_defect d = {.sleeper = 0, .seat = -1, .kind = FT_DEFECT_FRACTURED,
                                   .crack = {.present = 1, .position = pos[k],
                                             .rotational = {0.0, 0.0, 0.0}, .shear_flexible = 1}};
        const double w = w_at(&cell, &d, 1, FT_LOAD_IN_PHASE, xs, 1, 0.1);
        double worst = 0.0, fw = 0.0;
        for (int i = 0; i < 60; i++) {
            const double f = ftt_logspace(10.0, 2000.0, i, 60);
            const double r = w_at(&cell, &d, 1, FT_LOAD_RAIL1, xs, 1, f)
                             / w_at(&cell, NULL, 0, FT_LOAD_RAIL1, xs, 1, f);
            if (fabs(r - 1.0) > fabs(worst)) {
                worst = r - 1.0;
                fw = f;
            }
        }
        printf("     seed 000: crack at the %-14s static wheelset deflection %.4g m/N (%+.1f %%), "
               "rail-1 point receptance at most %+.1f %% (%.0f Hz)\n", name[k], w,
               100.0 * (w / w0 - 1.0), 100.0 * worst, fw);
        char what[96];
        snprintf(what, sizeof what, "crack at the %s: static deflection >= intact", name[k]);
        ftt_require(what, w >= w0 * (1.0 - 1e-6), NULL);
    }
    ft_track_cell_free(&cell);
}

/* ---- (2) seed 002 ------------------------------------------------------------------------- */

/* largest and smallest quasi-static deflection of rail `rail` under a wheelset at NP positions
 * over one period */
static void bowl(const ft_track_cell *cell, int rail, double *wmax, double *wmin)
{
    enum { NP = 48 };
    *wmax = 0.0;
    *wmin = INFINITY;
    for (int i = 0; i < NP; i++) {
        const double x = cell->period * (i + 0.5) / NP;
        const double w = w_at(cell, NULL, 0, FT_LOAD_IN_PHASE, x, rail, 0.1);
        *wmax = fmax(*wmax, w);
        *wmin = fmin(*wmin, w);
    }
}

/* the same on one rail (the one-rail model: the half-sleeper under the rail) */
static void bowl_one(const ft_cell *cell, double *wmax, double *wmin)
{
    enum { NP = 48 };
    *wmax = 0.0;
    *wmin = INFINITY;
    for (int i = 0; i < NP; i++) {
        const double x = cell->period * (i + 0.5) / NP;
        ft_receptance_plan *p = NULL;
        double complex a = NAN;
        if (ft_receptance_plan_create(&p, cell, &x, 1, &x, 1, 3000.0) != FT_OK
            || ft_receptance_eval(p, 2.0 * FTT_PI * 0.1, 1, &a) != FT_OK)
            ftt_fail("one-rail receptance: %s", ft_receptance_errmsg(p));
        ft_receptance_plan_destroy(p);
        *wmax = fmax(*wmax, cabs(a));
        *wmin = fmin(*wmin, cabs(a));
    }
}

static void v_shaped(void)
{
    const ft_support pad = trt_pad();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_layout vs = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 10.0,
                          .gauge = TRT_GAUGE};
    for (int model = 0; model < 2; model++) {
        const ft_sleeper s = model ? trt_beam(FT_BEAM_TIMOSHENKO) : trt_rigid(&(ft_support)FTT_CHAIN);
        ft_track_cell c = cell_of(&classic, &s, &pad), v = cell_of(&vs, &s, &pad);
        double cmax, cmin, vmax[2], vmin[2];
        bowl(&c, 0, &cmax, &cmin);
        bowl(&v, 0, &vmax[0], &vmin[0]);
        bowl(&v, 1, &vmax[1], &vmin[1]);
        printf("     seed 002 (%s sleepers, two rails): classic max %.4g m/N (variation %.1f %%), "
               "v-shaped max %.4g / %.4g m/N on rails 0 / 1 (variation %.1f %%): classic is "
               "%+.1f %% against v-shaped\n", model ? "beam" : "rigid", cmax,
               100.0 * (cmax - cmin) / cmax, vmax[0], vmax[1], 100.0 * (vmax[0] - vmin[0]) / vmax[0],
               100.0 * (cmax / vmax[0] - 1.0));
        ft_track_cell_free(&c);
        ft_track_cell_free(&v);
    }
    const ft_support half = FTT_CHAIN;
    const ft_cell one_c = ftt_cell_or_exit(&uic60, &half, NULL, &classic);
    const ft_cell one_v = ftt_cell_or_exit(&uic60, &half, NULL, &vs);
    double cmax, cmin, vmax, vmin;
    bowl_one(&one_c, &cmax, &cmin);
    bowl_one(&one_v, &vmax, &vmin);
    printf("     seed 002 (one rail, half-sleepers): classic max %.4g m/N (variation %.1f %%), "
           "v-shaped max %.4g m/N (variation %.1f %%): classic is %+.1f %% against v-shaped\n",
           cmax, 100.0 * (cmax - cmin) / cmax, vmax, 100.0 * (vmax - vmin) / vmax,
           100.0 * (cmax / vmax - 1.0));
    ft_cell a = one_c, b = one_v;
    ft_cell_free(&a);
    ft_cell_free(&b);
}

/* ---- (3) seed 003 ------------------------------------------------------------------------- */

/* The seed 003 sleeper: a bedding modulus of 0.1 N/mm^3 under the centre (|y| < 0.5 m) and 0.2
 * under the ends, times a 0.3 m wide sleeper base; an under-sleeper pad of modulus k_usp (N/mm^3;
 * 0: none) in series. */
static ft_sleeper seed003(double k_usp)
{
    ft_sleeper s = trt_beam(FT_BEAM_TIMOSHENKO);
    s.n_bed = 3;
    s.bed[0] = (ft_bed_zone){-1.3, -0.5, {0.2e9 * 0.3, 1.0, 0.0}};
    s.bed[1] = (ft_bed_zone){-0.5, 0.5, {0.1e9 * 0.3, 1.0, 0.0}};
    s.bed[2] = (ft_bed_zone){0.5, 1.3, {0.2e9 * 0.3, 1.0, 0.0}};
    s.has_usp = k_usp > 0.0;
    s.usp = (ft_spring){k_usp * 1e9 * 0.3, 0.1, 0.0};
    return s;
}

static void usp(void)
{
    ft_support pad = trt_pad();
    pad.pad.stiffness = 200e6; /* seed 003: 200 kN/mm */
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const double kusp[3] = {0.0, 0.3, 0.15};
    double w[3];
    for (int k = 0; k < 3; k++) {
        const ft_sleeper s = seed003(kusp[k]);
        ft_track_cell c = cell_of(&classic, &s, &pad);
        const double x = c.sleepers[0].x_seat[0];
        w[k] = w_at(&c, NULL, 0, FT_LOAD_IN_PHASE, x, 0, 0.1);
        /* the full-track resonance: the largest in-phase point receptance below 300 Hz */
        double fpk = 0.0, apk = 0.0;
        for (int i = 0; i < 200; i++) {
            const double f = ftt_logspace(20.0, 300.0, i, 200);
            const double a = w_at(&c, NULL, 0, FT_LOAD_IN_PHASE, x, 0, f);
            if (a > apk) {
                apk = a;
                fpk = f;
            }
        }
        printf("     seed 003: usp %-4s N/mm^3: static wheelset deflection %.4g m/N (%+.1f %%), "
               "full-track resonance %.0f Hz\n", k ? (k == 1 ? "0.3" : "0.15") : "none", w[k],
               100.0 * (w[k] / w[0] - 1.0), fpk);
        ft_track_cell_free(&c);
    }
    ftt_require("seed 003: a pad in series raises the static deflection, the softer the more",
                w[1] >= w[0] * (1.0 - 1e-6) && w[2] >= w[1] * (1.0 - 1e-6), NULL);
}

int main(void)
{
    fractured();
    v_shaped();
    usp();
    return ftt_summary("test_tr_seeds");
}
