/* The finite two-rail track of the time domain against the two-rail frequency domain (the
 * infinite periodic track, src/track; issue 15, the crosscheck's (a) and (b) per family):
 *
 *  (a) static: the weightless finite track under a unit load of each kind (rail 0, in phase,
 *      out of phase) at mid-span, the rail deflections at the load and 1.3 m away on both rails
 *      and the nine responses of the nearest sleeper, against the receptance at 1e-3 rad/s
 *      undamped (inertia 1e-12 of the stiffness). Rails, pads and rigid sleepers are exact in
 *      statics (the in-element static correction); beam sleepers are finite elements of at most
 *      lambda_b(f_max) / 20, whose static error is well below 1e-3; the finite track's ends
 *      (track_length 36 m, 18 m from the load, the static decay length about 1 m) leave
 *      nothing. Tolerance 1e-3 of the point deflection (the largest response of each kind).
 *  (b) harmonic: the stationary force amplitude sin(2 pi f t) of each kind to its steady state
 *      (the one-rail loop: 64 steps a period, windows of 8 periods agreeing within 1e-4), the
 *      point receptance against the frequency domain at the same frequency with the loss
 *      factors mapped at omega_ref = omega (then c = eta k / omega is the complex stiffness
 *      exactly): the 2 % (Newmark's period error (omega dt)^2 / 12 = 8e-4 at 64 steps,
 *      the mesh's dispersion at 20 elements a bending wavelength, 0.3 % as in the one-rail
 *      crosscheck (at the default 8 it is 2.6 % at 900 Hz on the rigid sleepers, the one-rail
 *      model itself), and the absorbing ends' reflection).
 * Cases: rigid sleepers (symmetric: solved as its families), concrete beam sleepers
 * (Timoshenko; symmetric: the families of a beam), V-shaped beam sleepers (not symmetric: both
 * rails in one system), beam sleepers on under-sleeper pads with one cracked off its centre.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "../two_rail/trt.h"

static const ft_rail uic60 = FTT_UIC60;

enum { NPT = 4 };

typedef struct tcase {
    const char *name;
    ft_track_cell cell;
    ft_track_defect def[2];
    size_t n_def;
} tcase;

static const ft_track_load_kind kinds[3] = {FT_LOAD_RAIL0, FT_LOAD_IN_PHASE,
                                            FT_LOAD_OUT_OF_PHASE};

/* The mid-span nearest to the track's middle (after the sleeper nearest 18 m) and that sleeper. */
static double load_x(const ft_track_cell *c, long *sleeper)
{
    long j = 0;
    while (ft_track_sleeper_x(c, j + 1) < 18.0)
        j++;
    *sleeper = j;
    return 0.5 * (ft_track_sleeper_x(c, j) + ft_track_sleeper_x(c, j + 1));
}

static ft_track_td_plan *make_plan(const tcase *c)
{
    ft_track_td_request r = trt_standing_request(36.0, 1500.0);
    r.defects = c->def;
    r.n_defects = c->n_def;
    ft_track_td_plan *p = NULL;
    if (ft_track_td_plan_create(&p, &c->cell, &r) != FT_OK) {
        ftt_fail("%s: plan: %s", c->name, ft_errmsg());
        return NULL;
    }
    return p;
}

static ft_track_receptance_plan *fd_plan(const tcase *c, const ft_track_load *loads,
                                         const ft_track_point *pts, const long *sl)
{
    ft_track_receptance_plan *q = NULL;
    char err[256] = "";
    if (ft_track_receptance_plan_create(&q, &c->cell, c->def, c->n_def, loads, 3, pts, NPT, sl,
                                        1, 1500.0, err, sizeof err) != FT_OK) {
        ftt_fail("%s: receptance plan: %s", c->name, err);
        return NULL;
    }
    return q;
}

static void check_case(const tcase *c, const double *freqs, size_t nf)
{
    ft_track_td_plan *p = make_plan(c);
    long sl;
    const double x = load_x(&c->cell, &sl);
    const ft_track_point pts[NPT] = {{0, x}, {1, x}, {0, x + 1.3}, {1, x + 1.3}};
    ft_track_load loads[3];
    for (int k = 0; k < 3; k++)
        loads[k] = (ft_track_load){kinds[k], x};
    ft_track_receptance_plan *q = fd_plan(c, loads, pts, &sl);
    if (!p || !q) {
        ft_track_td_plan_destroy(p);
        ft_track_receptance_plan_destroy(q);
        return;
    }
    ft_track_td_plan_info info;
    ft_track_td_plan_info_get(p, &info);
    printf("# %s: %s, %zu dofs, %zu rail elements\n", c->name,
           info.split ? "split into its families" : "both rails coupled", info.n_dofs,
           info.n_elements);
    /* (a) static */
    double complex a0[3 * NPT], s0[3 * FT_SLEEPER_N_RESPONSES];
    if (ft_track_receptance_eval(q, 1e-3, 1, a0, s0) != FT_OK)
        ftt_fail("%s: receptance: %s", c->name, ft_track_receptance_errmsg(q));
    for (int k = 0; k < 3; k++) {
        double w[NPT], so[FT_TTD_N_QUANTITIES];
        if (ft_track_td_static(p, kinds[k], x, 1.0, pts, NPT, w, &sl, 1, so) != FT_OK) {
            ftt_fail("%s: static: %s", c->name, ft_track_td_errmsg(p));
            continue;
        }
        const double scale = fmax(fabs(creal(a0[k * NPT])), fabs(creal(a0[k * NPT + 1])));
        double worst = 0.0, worst_s = 0.0;
        for (int j = 0; j < NPT; j++)
            worst = fmax(worst, fabs(w[j] - creal(a0[k * NPT + j])) / scale);
        /* sleeper deflections relative to the rail's; roll by the half gauge; moments by
         * the largest moment */
        double mscale = 1e-300;
        for (int i = FT_SLEEPER_M_SEAT0; i <= FT_SLEEPER_M_CENTRE; i++)
            mscale = fmax(mscale, cabs(s0[k * FT_SLEEPER_N_RESPONSES + i]));
        for (int i = 0; i < FT_SLEEPER_N_RESPONSES; i++) {
            const double ref = creal(s0[k * FT_SLEEPER_N_RESPONSES + i]);
            const double sc = i >= FT_SLEEPER_M_SEAT0 ? mscale
                              : (i == FT_SLEEPER_ROLL || i == FT_SLEEPER_PITCH) ? scale / 0.75
                                                                                 : scale;
            worst_s = fmax(worst_s, fabs(so[i] - ref) / sc);
        }
        char name[128];
        snprintf(name, sizeof name, "%s: (a) static %s, rails", c->name,
                 ft_track_load_kind_name(kinds[k]));
        ftt_within(name, worst, 1e-3, "rel. to the point deflection");
        snprintf(name, sizeof name, "%s: (a) static %s, sleeper %ld", c->name,
                 ft_track_load_kind_name(kinds[k]), sl);
        ftt_within(name, worst_s, 1e-3, "rel. to its scale");
    }
    /* (b) harmonic, the point receptance of each kind on rail 0 */
    for (int k = 0; k < 3; k++) {
        if (info.split && kinds[k] == FT_LOAD_RAIL0)
            continue; /* the sum of the two families: nothing new */
        double worst = 0.0, fworst = 0.0;
        for (size_t i = 0; i < nf; i++) {
            const double w = 2.0 * M_PI * freqs[i];
            double complex a[3 * NPT];
            const ft_track_td_harmonic h = {.kind = kinds[k], .x_force = x, .response = pts[0],
                                            .f_hz = freqs[i], .omega_ref = w};
            ft_time_domain_harmonic_result hr;
            if (ft_track_receptance_eval(q, w, 0, a, NULL) != FT_OK
                || ft_track_td_harmonic_run(p, &h, &hr) != FT_OK) {
                ftt_fail("%s: harmonic at %g Hz: %s", c->name, freqs[i], ft_track_td_errmsg(p));
                continue;
            }
            const double e = cabs(hr.receptance - a[k * NPT]) / cabs(a[k * NPT]);
            if (e > worst) {
                worst = e;
                fworst = freqs[i];
            }
            ftt_expect(hr.converged, "%s: harmonic at %g Hz converged", c->name, freqs[i]);
        }
        char name[128], detail[64];
        snprintf(name, sizeof name, "%s: (b) harmonic %s", c->name,
                 ft_track_load_kind_name(kinds[k]));
        snprintf(detail, sizeof detail, "worst at %g Hz", fworst);
        ftt_within(name, worst, 0.02, detail);
    }
    ft_track_td_plan_destroy(p);
    ft_track_receptance_plan_destroy(q);
}

int main(void)
{
    const ft_support chain = FTT_CHAIN, pad = trt_pad();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_layout vshaped = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 10.0};
    ft_track rigid = {.gauge = TRT_GAUGE}, beam = {.gauge = TRT_GAUGE};
    rigid.sleeper = trt_rigid(&chain);
    beam.sleeper = trt_beam(FT_BEAM_TIMOSHENKO);
    ft_track usp = beam;
    usp.sleeper.has_usp = 1;
    usp.sleeper.usp = (ft_spring){60e6 / TRT_LENGTH, 0.2, 0.0};
    tcase cases[4] = {
        {.name = "rigid", .cell = trt_cell(&uic60, &pad, &classic, &rigid)},
        {.name = "beam", .cell = trt_cell(&uic60, &pad, &classic, &beam)},
        {.name = "v-shaped beam", .cell = trt_cell(&uic60, &pad, &vshaped, &beam)},
        {.name = "beam on USP, cracked", .cell = trt_cell(&uic60, &pad, &classic, &usp)},
    };
    long sl;
    load_x(&cases[3].cell, &sl);
    cases[3].def[0] = (ft_track_defect){.sleeper = sl, .seat = -1, .kind = FT_DEFECT_FRACTURED,
                                        .crack = {.present = 1, .position = 0.35,
                                                  .rotational = {2e6, 0.05, 0.0}}};
    cases[3].n_def = 1;
    const double freqs[] = {60.0, 300.0, 900.0};
    for (int k = 0; k < 4; k++) {
        check_case(&cases[k], freqs, sizeof freqs / sizeof freqs[0]);
        ft_track_cell_free(&cases[k].cell);
    }
    return ftt_summary("test_ttd_freq");
}
