/* The two-rail periodic moving-load solver (track_moving.h, frequency domain, infinite track)
 * against the finite two-rail track of the time domain (track_time_domain.h, an independent
 * model: finite elements, Newmark integration, absorbing ends) driven by the same prescribed
 * pair of forces: the issue-15 crosscheck (c) per family, on beam sleepers, which have no
 * one-rail equivalent.
 *
 * Damping: the time domain turns loss factors into viscous dampers c = eta k / omega_ref. Both
 * domains get the same viscous supports (pads, bed, pitch: c = eta k / omega_ref, loss factor
 * 0, at omega_ref = 2 pi 100 Hz, as the one-rail crosscheck (b)); the beam sleeper's material
 * loss is set to 0 in both; only the rail keeps its loss factor 0.02, hysteretic in the
 * frequency domain (which needs it > 0) and viscous at omega_ref in the time domain.
 *
 * Checks: the rail-0 deflection under its load over a window of two sleeper bays after a run-in
 * (max(4 P, 0.2 s V): the static start's transient dies with the ballast's damping), against
 * w = Re(e^{i Omega t} sum_n W_n e^{i 2 pi n s / P}) (N = 32: the Timoshenko comb's truncation
 * ~2 N |W_N| is below 1e-4 of |W_0|), s the load's cell coordinate. A constant load of each
 * pair at 20 and 50 m/s, an oscillating load (100 Hz) of each pair at 30 m/s. Tolerance 2 % of
 * the largest deflection (the issue's): what limits the agreement is the time domain's
 * discretisation (20 elements a bending wavelength at f_max 600 Hz: the mesh dispersion ~0.3 %;
 * Newmark's period error (omega dt)^2 / 12; the absorbing ends' reflections) and the rail's
 * damping model; measured values are printed.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "../two_rail/trt.h"

#define NH 32
#define W_REF (2.0 * M_PI * 100.0)

static const ft_rail uic60 = FTT_UIC60;

static void viscous(ft_spring *s)
{
    s->damping += s->loss_factor * s->stiffness / W_REF;
    s->loss_factor = 0.0;
}

/* The beam-sleeper track with viscous supports at W_REF and a lossless sleeper beam. */
static ft_track_cell viscous_cell(void)
{
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track beam = {.gauge = TRT_GAUGE};
    beam.sleeper = trt_beam(FT_BEAM_TIMOSHENKO);
    beam.sleeper.loss_factor = 0.0;
    for (size_t z = 0; z < FT_BED_MAX_ZONES; z++)
        viscous(&beam.sleeper.bed[z].modulus);
    viscous(&beam.sleeper.ballast_pitch);
    ft_support pad = trt_pad();
    viscous(&pad.pad);
    return trt_cell(&uic60, &pad, &classic, &beam);
}

typedef struct osc {
    double omega, t0;
} osc;

/* F(t) = cos(Omega (t + t0)): the time domain's t = 0 is the frequency domain's t0 */
static double force_cos(double t, void *user)
{
    const osc *o = user;
    return cos(o->omega * (t + o->t0));
}

/* One (pair, V, f) run: the worst difference relative to the largest deflection. */
static double run_case(ft_track_td_plan *td, ft_track_moving_plan *fd, const ft_track_cell *c,
                       int pair, double V, double f, double dt, double x_mid)
{
    const double P = c->period;
    double complex W[2 * NH + 1];
    ft_moving_periodic_point pt;
    if (ft_track_moving_eval(fd, pair, V, f, W, NULL, NULL, &pt) != FT_OK || !pt.converged) {
        ftt_fail("frequency domain at %g m/s, %g Hz: %s", V, f, ft_track_moving_errmsg(fd));
        return INFINITY;
    }
    const double run_in = fmax(4.0 * P, 0.2 * V), window = 2.0 * P;
    const double x0 = x_mid - run_in - 0.5 * window;
    const size_t ns = (size_t)ceil((run_in + window) / (V * dt));
    double *w = malloc(2 * (ns + 1) * sizeof *w);
    if (!w)
        exit(1);
    osc o = {2.0 * M_PI * f, x0 / V};
    const ft_track_td_force_request rq = {
        .kind = pair == FT_TRACK_MOVING_IN_PHASE ? FT_LOAD_IN_PHASE : FT_LOAD_OUT_OF_PHASE,
        .x_force = x0, .speed_m_s = V, .force = f > 0.0 ? force_cos : NULL, .user = &o,
        .force_n = 1.0, .dt_s = dt, .n_steps = ns, .omega_ref = W_REF};
    if (ft_track_td_force_run(td, &rq, w, NULL) != FT_OK) {
        ftt_fail("time domain at %g m/s: %s", V, ft_track_td_errmsg(td));
        free(w);
        return INFINITY;
    }
    double worst = 0.0, scale = 0.0;
    for (size_t k = 0; k <= ns; k++) {
        const double x = x0 + V * dt * (double)k;
        if (x < x0 + run_in)
            continue;
        const double s = x - P * floor(x / P);
        double complex a = 0.0;
        for (int n = -NH; n <= NH; n++)
            a += W[n + NH] * cexp(2.0 * M_PI * I * (double)n * s / P);
        const double wf = creal(a * cexp(I * (2.0 * M_PI * f * x / V)));
        worst = fmax(worst, fabs(w[2 * k] - wf));
        scale = fmax(scale, fabs(wf));
    }
    free(w);
    return worst / scale;
}

int main(void)
{
    ft_track_cell cell = viscous_cell();
    ft_track_td_request r = trt_standing_request(30.0, 600.0);
    ft_track_td_plan *td = NULL;
    if (ft_track_td_plan_create(&td, &cell, &r) != FT_OK) {
        ftt_fail("time-domain plan: %s", ft_errmsg());
        return 1;
    }
    ft_track_td_plan_info info;
    ft_track_td_plan_info_get(td, &info);
    const double speeds[3] = {20.0, 50.0, 30.0}, fr[2] = {0.0, 100.0};
    const ft_moving_periodic_request mq = {.speeds_m_s = speeds, .n_speeds = 3, .f_hz = fr,
                                           .n_freq = 2, .force_n = 1.0, .n_harmonics = NH,
                                           .rel_tol = 1e-9};
    const ft_track_moving_request tq = {.load = mq};
    ft_track_moving_plan *fd = NULL;
    if (ft_track_moving_plan_create(&fd, &cell, &tq) != FT_OK) {
        ftt_fail("moving-load plan: %s", ft_errmsg());
        return 1;
    }
    const double x_mid = 0.5 * info.track_length;
    struct {
        double V, f;
    } runs[3] = {{20.0, 0.0}, {50.0, 0.0}, {30.0, 100.0}};
    for (int pr = 0; pr < 2; pr++)
        for (int i = 0; i < 3; i++) {
            if (ftt_light() && i == 1)
                continue;
            const int pair = pr == 0 ? FT_TRACK_MOVING_IN_PHASE : FT_TRACK_MOVING_OUT_OF_PHASE;
            const double e = run_case(td, fd, &cell, pair, runs[i].V, runs[i].f, info.dt_s,
                                      x_mid);
            char name[128];
            snprintf(name, sizeof name, "beam sleepers, %s pair, %s load, %g m/s: time domain",
                     pr == 0 ? "in-phase" : "out-of-phase",
                     runs[i].f > 0.0 ? "100 Hz oscillating" : "constant", runs[i].V);
            ftt_within(name, e, 0.02, "of the largest deflection, rail 0 under its load");
        }
    ft_track_moving_plan_destroy(fd);
    ft_track_td_plan_destroy(td);
    ft_track_cell_free(&cell);
    return ftt_summary("ttd_moving");
}
