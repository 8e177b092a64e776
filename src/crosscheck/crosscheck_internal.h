/* The crosscheck analysis inside (not installed): what its files share.
 *   crosscheck.c      the run: the time-domain plan, (static), (a), (d), then (b) and (c) on
 *                     the cell with viscous support damping; the rows of the result
 *   check_moving.c    (b) the constant moving load against the periodic-track solution
 *   check_impulse.c   (c) the impulse transmission against the Bloch waves, the receptances
 *                     and the stopping bands */
#ifndef FT_CROSSCHECK_INTERNAL_H
#define FT_CROSSCHECK_INTERNAL_H

#include <math.h>
#include <stdio.h>

#include "floqtrack/crosscheck.h"
#include "util/error.h"

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)
#define SET_ERR_C(c, ...) ft__set_err((c)->err, (c)->errlen, __VA_ARGS__)

/* The defaults of ft_crosscheck_request, here only (crosscheck.h). */
#define XC_F_MIN_DEFAULT 20.0
#define XC_F_MAX_DEFAULT 2000.0
#define XC_POINTS_DEFAULT 12
#define XC_TRACK_LENGTH_DEFAULT 120.0
#define XC_N_CELLS_DEFAULT 10
#define XC_SPEEDS_KMH_DEFAULT {100.0, 200.0, 300.0}

/* (b) and (c) run both domains with viscous support damping c = eta k / omega_ref at this
 * omega_ref (the time domain's mapping for a smooth rail). */
#define OMEGA_VISCOUS (2.0 * M_PI * 100.0)
/* (b): the run starts this long (s of travel, at least 4 cells) before the result window: the
 * start transient (free waves from the sudden start) has left or decayed by then */
#define B_RUN_IN_S 0.2
/* (b)'s run-in at V m/s on cells of period P m, as the checks and the estimate take it */
static inline double ft__xc_run_in(double P, double V)
{
    return fmax(4.0 * P, B_RUN_IN_S * V);
}
/* (b)'s run-in on the cell at V m/s (check_moving.c, and the estimate, run/estimate.c):
 * ft__xc_run_in, or 4 relaxation times of the cell's slowest Maxwell branch where longer */
double ft__xc_b_run_in(const ft_cell *cell, double V);
#define B_HARMONICS 32        /* comb harmonics of the periodic-track solution             */
/* (c): cells between the impulse and the first response point (the near field of the
 * evanescent wave, |lambda_2| < e^-2 per cell, is below 1e-3 there), record length (the track
 * with its support damping mapped at the pinned-pinned frequency is lightly damped at low
 * frequencies: after 1 s its ringing is below the accuracy of the transmission, after 0.5 s it
 * still cost 8 % below 70 Hz), frequency grid */
#define C_NEAR_CELLS 4
#define C_RECORD_S 1.0
#define C_POINTS 600
#define C_BAND_POINTS 41
#define C_SINGLE_NP 6.9      /* ln 1000: the second wave is below 1e-3 at the first point  */
#define C_DT_DIVIDE 2        /* (c) steps at half the plan's dt: the Newmark period error
                                (omega dt)^2 / 12 is 0.2 % at f_max                           */

typedef struct xc_ctx {
    const ft_cell *cell;
    ft_cell visc;               /* the cell with viscous support damping */
    const ft_crosscheck_request *req;
    ft_crosscheck_result *r;
    size_t cap;
    char *err;
    size_t errlen;
    double f_min, f_max;
    ft_time_domain_plan *vplan; /* the time-domain track of the viscous cell */
    ft_time_domain_plan_info vinfo;
    double w_visc;              /* omega_ref of the viscous supports, rad/s */
    double xc;                  /* start of a cell near the middle of the track */
    const ft_time_domain_request *rq;
} xc_ctx;

/* Append a row to r (the array grows as needed); -1 when out of memory. */
int ft__xc_add_row(ft_crosscheck_result *r, size_t *cap, const char *check, const char *pos,
                   double f, double fd, double td, double diff);

/* The middle of the cell's longest span between consecutive fasteners (cell coordinates): the
 * antinode of its pinned-pinned mode. */
double ft__xc_longest_span_middle(const ft_cell *cell);

/* The vertex of the parabola through three equally spaced values y[0], y[1], y[2], in steps
 * from the middle one (0 when they lie on a line): (d)'s peak. */
double ft__xc_parabola_vertex(const double y[3]);

/* (c)'s force: a Gaussian pulse exp(-((t - t0) / sigma)^2); its spectrum exp(-(pi f sigma)^2)
 * keeps half its height at f = 0.26 / sigma. */
typedef struct ft__xc_pulse {
    double t0, sigma;
} ft__xc_pulse;
double ft__xc_pulse_force(double t, void *user);

/* |W1| / |W0| of the record w (ns + 1 rows of the two response points, step dt) at f, by a
 * direct Fourier sum (the record holds the whole response: it has decayed by many orders at
 * its end). */
double ft__xc_record_ratio(const double *w, size_t ns, double dt, double f);

/* (b) and (c): their rows into c->r (check_moving.c, check_impulse.c). */
ft_status ft__xc_check_moving(xc_ctx *c);
ft_status ft__xc_check_impulse(xc_ctx *c);

/* The speeds of (b), km/h, into *kmh and their number: the request's (at most 8), or
 * XC_SPEEDS_KMH_DEFAULT when it gives none (one rail, two rails and the estimate). */
size_t ft__xc_speeds(const ft_crosscheck_request *req, const double **kmh);

#endif
