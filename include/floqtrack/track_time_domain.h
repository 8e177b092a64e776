/* floqtrack — two rails in the time domain: a wheelset rolling over the finite two-rail track
 * built from the two-rail cell (docs/theory-two-rail-time-domain.md).
 *
 * Model. The cell (track.h) is repeated to cover track_length. Both rails are beam finite
 * elements of the cell's beam theory (the elements of the one-rail time domain, time_domain.h);
 * every sleeper is a super-element on the rail nodes of its fasteners: a rigid body (heave, roll
 * and, with two fasteners a seat, pitch) or a beam of finite elements along its length (its own
 * beam theory, the crack as a rotational and optionally a shear spring, a rigid pitch), on its
 * bed zones as consistent Winkler springs; an under-sleeper pad in series with the bed adds the
 * displacements of the pad-ballast interface (massless degrees of freedom), which makes the
 * series combination exact. Pads per fastener as in the frequency domain. Loss factors become
 * viscous dampers c = eta k / omega_ref, the ends absorbing layers, the integration Newmark's
 * average acceleration with one CHOLMOD factorisation per run, as in the one-rail time domain.
 * A track that is its own mirror image about its centre line (ft_track_cell_symmetric, and
 * defects that keep it so) is solved as its two families: two one-rail systems, the rails in
 * phase and out of phase, exactly (no_split solves both rails together).
 *
 * The wheelset: two wheels on a rigid axle (bounce and roll), a primary spring and damper per
 * side to the share of the body it carries (bounce and roll), Hertz contact on each wheel with
 * loss of contact, a rail surface per rail. Both wheels are at the same x (the axle square to
 * the track).
 *
 * Coordinates and units as in time_domain.h: SI, x from the start of the finite track (track
 * coordinate x is cell coordinate x), displacements positive downwards from the unloaded
 * weightless track, contact forces positive in compression, rail surface heights positive up.
 * Sleepers are numbered as ft_track_defect.sleeper: sleeper j of the finite track is the one
 * ft_track_sleeper_x(cell, j) places (0: the first sleeper of the first cell).
 */
#ifndef FLOQTRACK_TRACK_TIME_DOMAIN_H
#define FLOQTRACK_TRACK_TIME_DOMAIN_H

#include <stddef.h>

#include "floqtrack/status.h"
#include "floqtrack/table.h"
#include "floqtrack/time_domain.h"
#include "floqtrack/track.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* ---- the wheelset ------------------------------------------------------------------------- */

/* A wheelset: `side` is one side of it as the one-rail vehicle (time_domain.h): wheel_mass (kg
 * per wheel: the axle and both wheels weigh 2 wheel_mass), body_mass (kg of the body share per
 * side; 0: no body, the primary suspension ignored), primary_stiffness and primary_damping (per
 * side), hertz_constant (each wheel). YAML: the one-rail vehicle keys and these. */
typedef struct ft_wheelset {
    ft_time_domain_vehicle side;
    double roll_inertia;      /* kg m^2 of the wheelset about its centre; 0: 2 wheel_mass
                                 (contact_gauge / 2)^2 (the wheels' masses at the contacts)     */
    double body_roll_inertia; /* kg m^2 of the body share; 0: 2 body_mass (primary_spacing/2)^2 */
    double primary_spacing;   /* m between the two primary springs; 0: contact_gauge           */
    double contact_gauge;     /* m between the two contact points; 0: the track gauge           */
} ft_wheelset;

/* ---- the sleeper responses ---------------------------------------------------------------- */

/* Responses of a sleeper in the time domain: the nine of track.h (FT_SLEEPER_W_SEAT0 ..
 * FT_SLEEPER_M_CENTRE, in m, rad and N m), then the ballast force (the bed's reaction, N,
 * positive in compression: the force the sleeper puts on the ballast, through its
 * under-sleeper pad if it has one), the bending moment at the crack (N m; 0 without one) and
 * the crack's opening, the jump of the section rotation across it (rad, right minus left). */
enum {
    FT_TTD_BALLAST = FT_SLEEPER_N_RESPONSES,
    FT_TTD_M_CRACK,
    FT_TTD_CRACK_ROTATION,
    FT_TTD_N_QUANTITIES
};
/* "w_seat0_m", "w_seat1_m", "w_centre_m", "heave_m", "roll_rad", "pitch_rad",
 * "moment_seat0_nm", "moment_seat1_nm", "moment_centre_nm", "ballast_force_n",
 * "moment_crack_nm", "crack_rotation_rad"; NULL outside. */
const char *ft_track_td_quantity_name(int quantity);

/* ---- the request -------------------------------------------------------------------------- */

typedef struct ft_track_td_request {
    ft_time_domain_speeds speeds;
    ft_wheelset wheelset;
    ft_time_domain_surface surface[2]; /* the surface of rail 0 and of rail 1                */
    double track_length;       /* m, rounded up to whole cells                               */
    double dt;                 /* s; 0: auto (1 / (20 f_max))                                */
    double f_max_hz;           /* highest frequency of interest (mesh and step); 0: auto      */
    double omega_ref;          /* rad/s of the loss-factor mapping; 0: auto (per speed)       */
    double window_start;       /* m, wheelset positions of the result window;                */
    double window_end;         /*    window_end <= window_start: auto (3 periods at the centre) */
    double run_in;             /* m travelled before the window; 0: auto                     */
    int no_absorbing;          /* 1: no absorbing end layers                                 */
    double absorbing_length;   /* m of each end layer; 0: auto                               */
    double absorbing_damping;  /* N s/m^2 at the rail ends; 0: auto                          */
    size_t history_stride;     /* history every n-th step of the window; 0 or 1: every step   */
    const ft_track_defect *defects; /* by sleeper number (see above), as in the frequency domain */
    size_t n_defects;
    const long *observe;       /* sleepers whose responses are recorded; NULL: each defect's  */
    size_t n_observe;          /* sleeper, or without defects the one nearest the window's
                                  centre                                                       */
    double gravity;            /* m/s^2; 0: 9.81                                             */
    int elements_per_wavelength; /* rail and beam sleepers; 0: 8                              */
    int no_static_correction;  /* diagnostics only                                            */
    int no_split;              /* 1: both rails in one system even on a symmetric track       */
} ft_track_td_request;

/* ---- results ------------------------------------------------------------------------------ */

typedef struct ft_track_td_wheel {
    double f_min_n, f_max_n, f_mean_n; /* contact force over the window                       */
    int contact_lost;                  /* the force was zero at some step of the window        */
    size_t steps_lost;
    double w_rail_min_m, w_rail_max_m; /* rail deflection under the wheel over the window      */
} ft_track_td_wheel;

/* One speed (contact_vs_speed.csv: two rows, one per wheel). */
typedef struct ft_track_td_summary {
    double speed_m_s, speed_kmh;
    double f_static_n;          /* the static load of each wheel                             */
    ft_track_td_wheel wheel[2];
    double roll_max_rad;        /* largest |roll| of the wheelset over the window            */
    double ballast_max_n;       /* largest ballast force of the sleepers centred in the window
                                   over the run (dead weight included)                        */
    size_t steps_window, steps_total;
    double dt_s, omega_ref;
} ft_track_td_summary;

typedef struct ft_track_td_plan_info {
    double track_length;
    size_t n_cells;
    size_t n_sleepers;          /* on the track (missing ones removed)                         */
    int split;                  /* 1: solved as its two families                               */
    size_t n_elements;          /* rail elements, both rails                                   */
    size_t n_dofs;              /* all systems                                                 */
    double element_max;         /* m, longest rail element                                    */
    double f_max_hz, dt_s;
    double absorbing_length;
    double window_start, window_end;
    size_t n_observe;           /* the sleepers whose responses are recorded                   */
} ft_track_td_plan_info;

/* One row of a history (history_<speed>.csv). sleeper: the FT_TTD_N_QUANTITIES responses of
 * each observed sleeper at this step (n_observe x FT_TTD_N_QUANTITIES). */
typedef struct ft_track_td_history_row {
    double t_s, x_m;
    double contact_n[2];
    double w_rail_m[2];         /* rail deflection under each wheel                          */
    double axle_z_m, axle_roll_rad;
    size_t n_observe;
    const double *sleeper;
} ft_track_td_history_row;

/* Return 0 to go on; anything else stops the run with FT_ERR_IO. */
typedef int (*ft_track_td_history_fn)(const ft_track_td_history_row *row, void *user);

typedef struct ft_track_td_plan ft_track_td_plan;

/* Build the finite track and check the request (every speed must fit it). On failure: the
 * status, *plan = NULL, the message in ft_errmsg(). The plan copies the cell, the defects, the
 * observed sleepers and the measured profiles. */
ft_status ft_track_td_plan_create(ft_track_td_plan **plan, const ft_track_cell *cell,
                                  const ft_track_td_request *request);

void ft_track_td_plan_info_get(const ft_track_td_plan *plan, ft_track_td_plan_info *info);

/* The observed sleepers (n_observe of them): their numbers and centres (m); either may be
 * NULL. */
void ft_track_td_observed(const ft_track_td_plan *plan, long *sleeper, double *x_m);

/* One run at speed_m_s >= 0: static equilibrium at the start, then the wheelset rolls to the
 * end of the window. sleeper_min / sleeper_max (may be NULL): n_observe x FT_TTD_N_QUANTITIES,
 * the extremes over the window. history (may be NULL) receives the rows of the window. Runs on
 * one plan may execute concurrently from several threads. */
ft_status ft_track_td_run(ft_track_td_plan *plan, double speed_m_s, ft_track_td_summary *summary,
                          double *sleeper_min, double *sleeper_max,
                          ft_track_td_history_fn history, void *user);

/* Progress of a sweep: `done` of `total` speeds finished (one call at a time). */
typedef void (*ft_track_td_progress_fn)(size_t done, size_t total, void *user);

/* Every speed of the request on n_threads threads (0: 1): summaries[i] and the sleeper extremes
 * (may be NULL; n_speeds x n_observe x FT_TTD_N_QUANTITIES) of speed i. Stops at the first
 * failure. */
ft_status ft_track_td_run_all(ft_track_td_plan *plan, int n_threads,
                              ft_track_td_summary *summaries, double *sleeper_min,
                              double *sleeper_max, ft_track_td_progress_fn progress, void *user);

/* ---- prescribed forces (the cross-checks) ------------------------------------------------- */

/* A force F(t) of a load kind (track.h: on rail 0, rail 1, or a pair in or out of phase, F on
 * each rail) at x_force + speed t on the weightless track (no wheelset, no gravity); the run
 * starts at rest in static equilibrium under the force of t = 0 and integrates n_steps steps
 * of dt. */
typedef struct ft_track_td_force_request {
    ft_track_load_kind kind;
    double x_force;             /* m at t = 0                                                 */
    double speed_m_s;           /* >= 0; at most half an element per step                    */
    ft_time_domain_force_fn force; /* F(t), N; NULL: the constant force_n                      */
    void *user;
    double force_n;             /* N; 0: 1                                                    */
    const ft_track_point *response; /* n_response fixed points (rail, x in m)                 */
    size_t n_response;
    double dt_s;                /* 0: the plan's step; at most 1 / (8 f_max)                  */
    size_t n_steps;             /* >= 1                                                       */
    double omega_ref;           /* rad/s; 0: 2 pi 100 Hz                                      */
} ft_track_td_force_request;

/* w_load (may be NULL, 2 (n_steps + 1) values, [k][rail]): each rail's deflection under the
 * force at t = k dt (static correction included); w_response (may be NULL, (n_steps + 1) x
 * n_response): the deflections at the fixed points. */
ft_status ft_track_td_force_run(ft_track_td_plan *plan, const ft_track_td_force_request *request,
                                double *w_load, double *w_response);

/* A stationary harmonic force amplitude_n sin(2 pi f t) of a load kind at x_force (each rail
 * of a pair), switched on smoothly, until the response at `response` repeats from one window of
 * periods to the next within tolerance. The fields and defaults of ft_time_domain_harmonic. */
typedef struct ft_track_td_harmonic {
    ft_track_load_kind kind;
    double x_force;
    ft_track_point response;
    double f_hz, amplitude_n;
    int steps_per_period;
    double omega_ref, tolerance, max_time_s;
} ft_track_td_harmonic;

ft_status ft_track_td_harmonic_run(ft_track_td_plan *plan, const ft_track_td_harmonic *harmonic,
                                   ft_time_domain_harmonic_result *result);

/* Static deflections of the weightless track under force_n of a load kind at x_force: w at the
 * n_response points (may be 0), and the FT_TTD_N_QUANTITIES responses of the n_sleeper listed
 * sleepers (numbers as above; sleeper_out may be NULL when n_sleeper is 0). */
ft_status ft_track_td_static(ft_track_td_plan *plan, ft_track_load_kind kind, double x_force,
                             double force_n, const ft_track_point *response, size_t n_response,
                             double *w, const long *sleepers, size_t n_sleeper,
                             double *sleeper_out);

/* The text of the plan's last error ("out of memory" or the thread's message for NULL). */
const char *ft_track_td_errmsg(const ft_track_td_plan *plan);
void ft_track_td_plan_destroy(ft_track_td_plan *plan);

/* ---- the analysis ------------------------------------------------------------------------- */

/* The rows of history run `index` (0-based). Return 0 to go on; anything else stops the
 * analysis with FT_ERR_IO. */
typedef int (*ft_track_td_history_sink)(size_t index, const ft_track_td_history_row *row,
                                        void *user);

typedef struct ft_track_td_analysis_request {
    ft_track_td_request run;
    size_t n_history;
    const double *history_speeds;  /* in the unit of run.speeds                               */
    ft_track_td_history_sink history;
    void *history_user;
    int n_threads;                 /* 0: 2                                                    */
    ft_track_td_progress_fn progress;
    void *progress_user;
} ft_track_td_analysis_request;

typedef struct ft_track_td_analysis {
    ft_time_domain_speeds speeds;
    size_t n_speeds;
    ft_track_td_summary *summary;  /* n_speeds                                                */
    size_t n_observe;
    long *observe;                 /* n_observe sleeper numbers                               */
    double *observe_x_m;
    double *sleeper_min, *sleeper_max; /* n_speeds x n_observe x FT_TTD_N_QUANTITIES          */
    ft_track_td_plan_info plan;
} ft_track_td_analysis;

/* Run the sweep and the histories. On failure *result is left empty and the message is in
 * ft_errmsg(). */
ft_status ft_track_td_analyse(const ft_track_cell *cell, const ft_track_td_analysis_request *rq,
                              ft_track_td_analysis *result);
void ft_track_td_analysis_free(ft_track_td_analysis *result);

/* The history table (history_<speed>.csv): t_s,x_m,contact0_n,contact1_n,w_rail0_m,w_rail1_m,
 * axle_z_m,axle_roll_rad, then for each observed sleeper j (its number) the
 * FT_TTD_N_QUANTITIES columns s<j>_<quantity name>. The number of columns, the name of column
 * col (into buf, len bytes), and a row's values (n_columns of them). */
size_t ft_track_td_history_n_columns(size_t n_observe);
void ft_track_td_history_column_name(const long *observe, size_t n_observe, size_t col,
                                     char *buf, size_t len);
void ft_track_td_history_values(const ft_track_td_history_row *row, double *values);

/* contact_vs_speed.csv (speed_kmh,wheel,f_min_n,f_max_n,f_mean_n,f_static_n,contact_lost,
 * w_rail_min_m,w_rail_max_m: two rows a speed) and sleeper_vs_speed.csv (speed_kmh,sleeper,
 * x_m,quantity,min,max: every observed sleeper, every quantity). The caller destroys both. */
enum {
    FT_TRACK_TD_TABLE_CONTACT = 0,
    FT_TRACK_TD_TABLE_SLEEPER = 1,
    FT_TRACK_TD_N_TABLES = 2
};
const char *ft_track_td_table_name(int table);
ft_status ft_track_td_analysis_tables(const ft_track_td_analysis *result,
                                      ft_table *tables[FT_TRACK_TD_N_TABLES]);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
