/* tests/two_rail — shared helpers of the two-rail checks (header-only: the checks of
 * tests/common/ft_test.h count in the test program's own translation unit).
 *
 * The standard two-rail track of the checks: both rails FTT_UIC60; the pad of FTT_CHAIN
 * (120e6 N/m, eta 0.25) at every fastener; gauge 1.5 m; the sleeper either the rigid body that
 * FTT_CHAIN's half-sleeper stands for (ft_sleeper_from_half: 280 kg, 2.6 m, the ballast
 * 2 x 50e6 N/m, eta 1.0, as a uniform bed), or the concrete monoblock beam below.
 */
#ifndef FT_TRT_H
#define FT_TRT_H

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

#define TRT_GAUGE 1.5
#define TRT_LENGTH 2.6

/* The pad of a rail seat as a one-rail support without sleeper and ballast. */
static inline ft_support trt_pad(void)
{
    const ft_support c = FTT_CHAIN;
    ft_support s = {0};
    s.kind = FT_SUPPORT_ELASTIC;
    s.pad = c.pad;
    return s;
}

/* The rigid sleeper of a half-sleeper chain (or exit). */
static inline ft_sleeper trt_rigid(const ft_support *half)
{
    ft_sleeper s;
    char err[256];
    if (ft_sleeper_from_half(half, TRT_LENGTH, &s, err, sizeof err) != FT_OK) {
        fprintf(stderr, "ft_sleeper_from_half: %s\n", err);
        exit(2);
    }
    return s;
}

/* A concrete monoblock sleeper as a beam (docs/theory-two-rail.md, "Parameters"): 2.6 m,
 * 320 kg, E 33 GPa (seed 003, Table 1), A 0.04904 m^2 (320 kg at 2510 kg/m^3 over 2.6 m),
 * I 1.4e-4 m^4 (a B70-type section between its rail seat and centre), G = E / 2.4 (Poisson
 * 0.2), kappa 5/6, loss factor 0.01; the ballast of FTT_CHAIN (2 x 50e6 N/m, eta 1.0) spread
 * evenly over the length. */
static inline ft_sleeper trt_beam(ft_beam_theory theory)
{
    const ft_sleeper s = {.model = FT_SLEEPER_BEAM, .beam = theory, .length = TRT_LENGTH,
                          .mass = 320.0, .E = 33e9, .second_moment = 1.4e-4, .A = 0.04904,
                          .G = 33e9 / 2.4, .kappa = 5.0 / 6.0, .loss_factor = 0.01, .n_bed = 1,
                          .bed = {{-0.5 * TRT_LENGTH, 0.5 * TRT_LENGTH,
                                   {100e6 / TRT_LENGTH, 1.0, 0.0}}}};
    return s;
}

/* The one-rail chain of the antisymmetric family of a rigid sleeper (closed form): the roll
 * inertia and the roll stiffness mapped to each rail, m_a = 2 J / g^2, k_a = 2 K_roll / g^2. */
static inline ft_support trt_anti_half(const ft_support *half, const ft_sleeper *s, double gauge)
{
    ft_support a = *half;
    double complex m[3];
    ft_sleeper_bed_moments(s, 1.0, 1, m);
    const double map = 2.0 / (gauge * gauge);
    a.sleeper_mass = map * s->mass * s->length * s->length / 12.0;
    a.ballast.stiffness = map * creal(m[2]);
    a.ballast.damping = map * half->ballast.damping * 2.0 * s->length * s->length / 12.0;
    return a;
}

/* ft_track_cell_build, or stop the test (exit status 2) with the reason. */
static inline ft_track_cell trt_cell(const ft_rail *rail, const ft_support *pad,
                                     const ft_layout *layout, const ft_track *track)
{
    ft_track_cell c;
    char err[256] = "";
    const ft_status st = ft_track_cell_build(&c, rail, pad, layout, track, err, sizeof err);
    if (st == FT_OK)
        return c;
    fprintf(stderr, "ft_track_cell_build (%s): %s (%s)\n", ft_layout_kind_name(layout->kind), err,
            ft_status_string(st));
    exit(2);
}

/* A time-domain request of a wheelset (FTT_WHEEL on each rail) standing still (one speed, 0):
 * a track of track_length m meshed up to f_max_hz with 20 elements per wavelength (the
 * crosscheck's: dispersion near 0.3 %). */
static inline ft_track_td_request trt_standing_request(double track_length, double f_max_hz)
{
    ft_track_td_request r = {0};
    r.speeds = (ft_time_domain_speeds){.min = 0.0, .max = 0.0, .step = 1.0,
                                       .unit = FT_TD_SPEED_M_S};
    const ft_time_domain_vehicle side = FTT_WHEEL;
    r.wheelset.side = side;
    r.track_length = track_length;
    r.f_max_hz = f_max_hz;
    r.elements_per_wavelength = 20;
    return r;
}

/* |a - b| / max(|b|, floor) */
static inline double trt_rel(double complex a, double complex b, double floor)
{
    return cabs(a - b) / fmax(cabs(b), floor);
}

#endif
