/* floqtrack — time-domain analysis of a finite track built from the periodic cell: a wheel
 * under a primary suspension rolling at constant speed over a rail surface (corrugation, local
 * irregularities, a measured profile) through nonlinear Hertz contact, with optional sleeper
 * defects; and a stationary harmonic force and a static load for cross-checks of the
 * frequency-domain receptance (docs/theory-time-domain.md).
 *
 * Model: the cell is repeated to cover track_length; the rail is cut into beam finite elements
 * of the cell's beam theory (Euler-Bernoulli and Rayleigh: Hermite cubic; Timoshenko: the
 * interdependent-interpolation element, exact in statics), supports exactly as the frequency
 * domain models them (pad per fastener, sleeper heave and, for two-fastener sleepers, pitch;
 * rigid supports as eliminated deflections; a continuous layout as a Winkler foundation with
 * consistent element matrices). Loss factors become viscous dampers c = eta k / omega_ref. The
 * equations are integrated by Newmark's average-acceleration rule; the effective matrix is
 * factored once per run by CHOLMOD and the moving contact is added by superposition.
 *
 * Plan / execute: ft_time_domain_plan_create builds the mesh and the matrices (everything that
 * does not depend on the speed); ft_time_domain_run integrates one speed. Runs on one plan may
 * execute concurrently from several threads (the plan is read-only during a run);
 * ft_time_domain_run_all does that for every speed of the request.
 *
 * Units: SI everywhere. Coordinates x along the track from its start (0 .. n_cells * period;
 * track coordinate x lies at cell coordinate x mod period). Displacements are positive
 * downwards (in the direction of the wheel load) and measured from the unloaded, weightless
 * track; contact forces are positive in compression. Rail surface heights are positive
 * upwards (a dip is negative). Conventions of the frequency domain: docs/theory-bands.md.
 */
#ifndef FLOQTRACK_TIME_DOMAIN_H
#define FLOQTRACK_TIME_DOMAIN_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* ---- request ------------------------------------------------------------------------------ */

typedef enum ft_td_speed_unit {
    FT_TD_SPEED_M_S = 0,
    FT_TD_SPEED_KM_H = 1
} ft_td_speed_unit;
/* "m/s", "km/h"; the rule of model.h's names. */
const char *ft_td_speed_unit_name(ft_td_speed_unit unit);
ft_status ft_td_speed_unit_from_name(const char *name, ft_td_speed_unit *unit);

/* Speeds min, min + step, ... up to max (inclusive within 1e-9 step), in `unit`. min == max
 * gives one speed (step is then ignored). YAML: speeds {min, max, step, unit}. */
typedef struct ft_time_domain_speeds {
    double min;
    double max;
    double step;
    ft_td_speed_unit unit;
} ft_time_domain_speeds;

/* The number of speeds (0 when the range is invalid) and speed i in m/s. */
size_t ft_time_domain_speed_count(const ft_time_domain_speeds *speeds);
double ft_time_domain_speed_m_s(const ft_time_domain_speeds *speeds, size_t i);

/* The vehicle on one rail: YAML vehicle {wheel_mass, body_mass, primary_stiffness,
 * primary_damping, hertz_constant}. body_mass 0: the wheel alone (primary ignored). */
typedef struct ft_time_domain_vehicle {
    double wheel_mass;          /* kg, unsprung mass on this rail                      */
    double body_mass;           /* kg, sprung mass carried by the primary suspension    */
    double primary_stiffness;   /* N/m                                                  */
    double primary_damping;     /* N s/m                                                */
    double hertz_constant;      /* C_H in F = C_H delta^1.5, N/m^1.5                   */
} ft_time_domain_vehicle;

/* The wheel-rail geometry and steel from which ft_hertz_constant computes C_H (YAML vehicle
 * hertz {wheel_radius, rail_profile_radius, wheel_profile_radius, rail_radius, E, poisson}).
 * Radii of convex surfaces; the wheel axle is perpendicular to the rail. */
typedef struct ft_hertz_geometry {
    double wheel_radius;          /* m, rolling radius (> 0)                                 */
    double wheel_profile_radius;  /* m, transverse radius of the wheel tread; 0: flat/conical */
    double rail_profile_radius;   /* m, transverse radius of the rail head (> 0)            */
    double rail_radius;           /* m, longitudinal radius of the rail; 0: straight        */
    double E;                     /* Pa, Young's modulus of wheel and rail; 0: 2.1e11       */
    double poisson;               /* -, 0: 0.3                                               */
} ft_hertz_geometry;

/* C_H of the exact Hertz theory of the elliptical contact (src/timedomain/hertz.c, Johnson
 * 1985): principal relative curvatures A = (1/R_wheel + 1/R_rail) / 2 along the rail and
 * B = (1/R_wheel_profile + 1/R_rail_profile) / 2 across it, 1/E* = 2 (1 - nu^2) / E, the
 * eccentricity from B/A through the complete elliptic integrals; for A = B,
 * C_H = (4/3) E* sqrt(1 / (2 A)). FT_ERR_INVALID with a message for a radius that is not
 * finite and > 0 (wheel_radius, rail_profile_radius) or >= 0 (the others), E < 0 or not
 * finite, poisson outside [0, 0.5), or a contact too elongated (B/A above ~4e197). */
ft_status ft_hertz_constant(const ft_hertz_geometry *g, double *C_H, char *err, size_t errlen);

/* A geometry with the defaults filled in (E 2.1e11 Pa, poisson 0.3, the radii 0). */
void ft_hertz_geometry_defaults(ft_hertz_geometry *g);

typedef enum ft_td_surface_kind {
    FT_TD_SURFACE_SMOOTH = 0,
    FT_TD_SURFACE_CORRUGATION = 1, /* a sin(2 pi (x - start) / wavelength) on [start, end]   */
    FT_TD_SURFACE_UNIMODAL = 2,    /* seed 001 eq. 1: (a1/2)(cos(2 pi s / L) - 1), 0 <= s <= L */
    FT_TD_SURFACE_BIMODAL = 3,     /* seed 001 eq. 2 (two troughs of depth a1, hump to -a2)   */
    FT_TD_SURFACE_MEASURED = 4     /* samples (x, z), linear between them, held at the ends   */
} ft_td_surface_kind;
/* "smooth", "corrugation", "unimodal", "bimodal", "measured"; the rule of model.h's names. */
const char *ft_td_surface_kind_name(ft_td_surface_kind kind);
ft_status ft_td_surface_kind_from_name(const char *name, ft_td_surface_kind *kind);

/* The rail surface height r(x) (m, positive up). YAML rail_surface {kind, amplitude,
 * wavelength, ...}. */
typedef struct ft_time_domain_surface {
    ft_td_surface_kind kind;
    double amplitude;   /* corrugation: semi-amplitude a; unimodal, bimodal: depth a1 (> 0) */
    double wavelength;  /* corrugation: wavelength; unimodal, bimodal: length L            */
    double start;       /* m: where the corrugation or the irregularity starts             */
    double end;         /* corrugation: where it ends; end <= start: to the end of track   */
    double depth2;      /* bimodal: a2, the depth at the middle hump; 0: a1 / 3            */
    double flank;       /* bimodal: lambda, the length of each outer flank; 0: L / 4       */
    const double *profile_x; /* measured: n sample positions (m, strictly increasing)      */
    const double *profile_z; /* measured: heights (m)                                      */
    size_t profile_n;
    double profile_offset;   /* measured: track coordinate of profile x = 0                */
} ft_time_domain_surface;

/* r(x). For a surface that ft_time_domain_surface_check accepts. */
double ft_time_domain_surface_height(const ft_time_domain_surface *surface, double x);

/* FT_OK or FT_ERR_INVALID with a message. */
ft_status ft_time_domain_surface_check(const ft_time_domain_surface *surface, char *err,
                                       size_t errlen);

/* A measured profile read from CSV: rows "x_m,z_m" (an optional header line, '#' comments and
 * blank lines allowed), x strictly increasing, at least two rows. FT_ERR_IO for a missing file,
 * FT_ERR_INVALID for a bad row (the message names the file and the line). Free with
 * ft_time_domain_profile_free. */
typedef struct ft_time_domain_profile {
    size_t n;
    double *x;
    double *z;
} ft_time_domain_profile;

ft_status ft_time_domain_profile_read_csv(const char *path, ft_time_domain_profile *profile,
                                          char *err, size_t errlen);
void ft_time_domain_profile_free(ft_time_domain_profile *profile);

typedef enum ft_td_defect_kind {
    FT_TD_DEFECT_HANGING = 0,   /* ballast settled by `settlement`: a gap, no tension (seed 001
                                   eqs. 4-5); a two-fastener sleeper rests on two unilateral
                                   springs at its ends (docs/theory-time-domain.md)        */
    FT_TD_DEFECT_FRACTURED = 1, /* pad and ballast stiffness and damping scaled by factors  */
    FT_TD_DEFECT_MISSING = 2    /* the support is removed                                   */
} ft_td_defect_kind;
/* The names of ft_defect_kind ("hanging", "fractured", "missing"): the same defects. */
const char *ft_td_defect_kind_name(ft_td_defect_kind kind);
ft_status ft_td_defect_kind_from_name(const char *name, ft_td_defect_kind *kind);

/* A defect of the support whose centre lies nearest to x (within half a period). */
typedef struct ft_time_domain_defect {
    ft_td_defect_kind kind;
    double x;               /* m, track coordinate                                        */
    double settlement;      /* hanging: uneven ballast settlement Delta u_N, m (> 0)      */
    double pad_factor;      /* fractured: factor on the pad (0 < f; 0 means 1)            */
    double ballast_factor;  /* fractured: factor on the ballast (0 < f; 0 means 1)        */
} ft_time_domain_defect;

/* One row of a run's history (history CSV: t_s,x_m,contact_n,w_rail_m,w_wheel_m). */
typedef struct ft_time_domain_history_row {
    double t_s;        /* time since the start of the run                          */
    double x_m;        /* wheel position                                           */
    double contact_n;  /* Hertz contact force, >= 0                                */
    double w_rail_m;   /* rail deflection under the wheel (static correction incl.) */
    double w_wheel_m;  /* wheel displacement                                       */
} ft_time_domain_history_row;

/* Return 0 to go on; anything else stops the run with FT_ERR_IO. */
typedef int (*ft_time_domain_history_fn)(const ft_time_domain_history_row *row, void *user);

typedef struct ft_time_domain_request {
    ft_time_domain_speeds speeds;
    ft_time_domain_vehicle vehicle;
    ft_time_domain_surface rail_surface;
    double track_length;       /* m, rounded up to whole cells; 0: from the track's decay,   */
                               /* per speed (docs/theory-time-domain.md; one rail only)      */
    double dt;                 /* s; 0: auto (1 / (20 f_max))                                */
    double f_max_hz;           /* highest frequency of interest (mesh and step); 0: auto      */
    double omega_ref;          /* rad/s of the loss-factor mapping; 0: auto (per speed)       */
    double window_start;       /* m, wheel positions of the result window;                   */
    double window_end;         /*    window_end <= window_start: auto (3 bays at the centre)  */
    double run_in;             /* m travelled before the window; 0: auto                     */
    double run_in_s;           /* s of travel before the window (at least two periods), every */
                               /* speed undamped; 0: auto; run_in (m) takes precedence        */
    int no_absorbing;          /* 1: no absorbing end layers                                 */
    double absorbing_length;   /* m of each end layer; 0: auto                               */
    double absorbing_damping;  /* N s/m^2 at the rail ends; 0: auto                          */
    size_t history_stride;     /* history every n-th step of the window; 0 or 1: every step   */
    const ft_time_domain_defect *defects;
    size_t n_defects;
    double gravity;            /* m/s^2; 0: 9.81                                             */
    int elements_per_wavelength; /* bending wavelength at f_max per element; 0: 8            */
    int no_static_correction;  /* diagnostics only: 1 drops the in-element static correction */
} ft_time_domain_request;

/* ---- results ------------------------------------------------------------------------------ */

/* One speed (contact_vs_speed.csv: speed_kmh,f_min_n,f_max_n,f_mean_n,f_static_n,contact_lost). */
typedef struct ft_time_domain_summary {
    double speed_m_s;
    double speed_kmh;
    double f_min_n;         /* over the window                                  */
    double f_max_n;
    double f_mean_n;        /* time average over the window                     */
    double f_static_n;      /* (wheel_mass + body_mass) g                       */
    int contact_lost;       /* 1: the contact force was zero at some step        */
    size_t steps_lost;      /* steps of the window without contact               */
    size_t steps_window;    /* steps in the window                               */
    size_t steps_total;     /* steps of the run                                  */
    double dt_s;
    double omega_ref;       /* rad/s used for the loss factors                   */
    double track_length_m;  /* m, the track of the run (the request's, or with   */
                            /* track_length 0 the speed's own, from the decay)    */
    double run_in_m;        /* m travelled before the window (the request's run_in */
                            /* or the auto one)                                  */
    double start_omega_ref; /* rad/s of the damped start of an auto run-in, 0:   */
                            /* none (docs/theory-time-domain.md)                 */
    char start_rule[192];   /* why the start is damped or not ("damped",          */
                            /* "undamped: ...", "requested run_in"; run.json)     */
    double run_in_track_m;  /* m, the short track the run-in ran on before the   */
                            /* run moved to its own, 0: none (theory-time-domain) */
    size_t run_in_track_steps; /* the steps of the run on it (of steps_total)     */
} ft_time_domain_summary;

/* What the plan built (for reports and the command line). */
typedef struct ft_time_domain_plan_info {
    double track_length;    /* m, whole cells                                    */
    size_t n_cells;
    size_t n_supports;      /* support bodies on the track (missing ones removed) */
    size_t n_elements;
    size_t n_dofs;
    double element_max;     /* m, longest rail element                           */
    double f_max_hz;        /* highest frequency of interest                     */
    double dt_s;            /* time step of the moving runs                      */
    double absorbing_length;/* m (0: none)                                       */
    double window_start;    /* m                                                 */
    double window_end;
} ft_time_domain_plan_info;

typedef struct ft_time_domain_plan ft_time_domain_plan;

/* Build the finite track and check the request. On failure the plan (if allocated) carries
 * the message: read it with ft_time_domain_errmsg, then destroy it. The plan copies the cell,
 * the defects and the measured profile. */
ft_status ft_time_domain_plan_create(ft_time_domain_plan **plan, const ft_cell *cell,
                                     const ft_time_domain_request *request);

void ft_time_domain_plan_info_get(const ft_time_domain_plan *plan,
                                  ft_time_domain_plan_info *info);

/* One run at speed_m_s >= 0: static equilibrium at the start position, then the wheel rolls to
 * the end of the window. history (may be NULL) receives the rows of the window. */
ft_status ft_time_domain_run(ft_time_domain_plan *plan, double speed_m_s,
                             ft_time_domain_summary *summary, ft_time_domain_history_fn history,
                             void *user);

/* ---- ballast settlement and hanging sleepers (docs/theory-time-domain.md, "Settlement") ---- */

/* ft_time_domain_run at speed_m_s (no history) that also records, for every support body of the
 * track (ft_time_domain_plan_info.n_supports of them, missing ones removed, sorted along the
 * track), the largest compressive sleeper-ballast force over the whole run, N: the ballast
 * spring force k z + c z' with, under loss_law maxwell, the forces of its branches
 * (src/timedomain/maxwell.c; hanging sleepers: their unilateral ballast force) in the static start
 * state and after every step, dead weight of rail and sleepers included. Supports without a
 * ballast spring (rigid, pad on a rigid base, ft_support.hanging) get 0. Sleepers the wheel
 * never passes keep roughly their dead-weight force. max_ballast_force_n is required;
 * x_support_m (may be NULL) receives the support centres (m). A two-fastener sleeper reports its
 * heave ballast force. */
ft_status ft_time_domain_run_ballast(ft_time_domain_plan *plan, double speed_m_s,
                                     ft_time_domain_summary *summary,
                                     double *max_ballast_force_n, double *x_support_m);

/* Hettler's settlement law (seed 001 eq. 3): u_N = s F_b^1.6 (1 + c ln N), u in mm, F_b in kN,
 * here with forces in N and settlements in m: settlement_m[i] = 1e-3 s (max(F_i, 0) / 1000)^1.6
 * (1 + c ln n_cycles). s_mm_per_kn16 0: 9.5e-4 mm/kN^1.6; c 0: 0.43 (Hettler's values). Needs
 * finite n_cycles >= 1, finite s >= 0 and c >= 0, finite forces; FT_ERR_INVALID otherwise.
 * Tensile (negative) forces settle nothing. settlement_m may alias force_n. */
ft_status ft_time_domain_hettler(const double *force_n, size_t n, double n_cycles,
                                 double s_mm_per_kn16, double c, double *settlement_m);

/* Hanging-sleeper defects from settlements: the uneven settlement of support i is its settlement
 * minus the smaller settlement of its two neighbours (one neighbour at the ends of the array),
 * Delta_i = u_i - min(u_{i-1}, u_{i+1}); every support with Delta_i > threshold_m (0: 1e-6 m)
 * becomes defects[k] = {FT_TD_DEFECT_HANGING, x_m[i], Delta_i}. x_m strictly increasing,
 * settlements finite; defects holds n entries; *n_defects receives the count. Pass the arrays
 * of ft_time_domain_run_ballast. */
ft_status ft_time_domain_hanging_defects(const double *x_m, const double *settlement_m, size_t n,
                                         double threshold_m, ft_time_domain_defect *defects,
                                         size_t *n_defects);

/* Every speed of the request on n_threads threads (0: 1); summaries[i] for speed i (the array
 * holds ft_time_domain_speed_count entries). Stops at the first failure. */
ft_status ft_time_domain_run_all(ft_time_domain_plan *plan, int n_threads,
                                 ft_time_domain_summary *summaries);

/* Progress of a sweep: `done` of `total` speeds finished. Called once per finished speed, one
 * call at a time (under the sweep's lock, from whichever thread finished it). */
typedef void (*ft_time_domain_progress_fn)(size_t done, size_t total, void *user);

/* ft_time_domain_run_all with a progress callback (may be NULL). */
ft_status ft_time_domain_run_all_progress(ft_time_domain_plan *plan, int n_threads,
                                          ft_time_domain_summary *summaries,
                                          ft_time_domain_progress_fn progress, void *user);

/* ---- cross-checks of the frequency domain ------------------------------------------------- */

/* A stationary force amplitude_n sin(2 pi f t) at x_force, switched on smoothly, integrated
 * until the response at x_response repeats from one window of periods to the next within
 * `tolerance`; no vehicle, no gravity. */
typedef struct ft_time_domain_harmonic {
    double x_force;         /* m                                                          */
    double x_response;      /* m                                                          */
    double f_hz;            /* > 0 and <= the plan's f_max                                */
    double amplitude_n;     /* N; 0: 1                                                    */
    int steps_per_period;   /* dt = 1 / (f steps_per_period); 0: 64                       */
    double omega_ref;       /* rad/s; 0: 2 pi f (the viscous mapping is then exact at f)   */
    double tolerance;       /* steady state: relative change between windows; 0: 1e-4      */
    double max_time_s;      /* give up after this time; 0: max(2 s, 400 periods)           */
} ft_time_domain_harmonic;

typedef struct ft_time_domain_harmonic_result {
    ft_complex receptance; /* W / F, m/N, exp(+i omega t): w = Re(W e^{i omega t})   */
    double amplitude_m;        /* |W|                                                   */
    double phase_rad;          /* arg(receptance)                                       */
    double change;             /* relative change between the last two windows          */
    int converged;             /* change <= tolerance                                   */
    size_t n_steps;
    double dt_s;
} ft_time_domain_harmonic_result;

ft_status ft_time_domain_harmonic_run(ft_time_domain_plan *plan,
                                      const ft_time_domain_harmonic *harmonic,
                                      ft_time_domain_harmonic_result *result);

/* A prescribed force, fixed or moving at constant speed, on the weightless track (no vehicle,
 * no gravity): cross-check (b), a constant load moving at V, and (c), an impulse. The run
 * starts at rest in static equilibrium under the force of t = 0 and integrates n_steps steps
 * of dt; the force acts at x_force + speed t. */
typedef double (*ft_time_domain_force_fn)(double t_s, void *user);

typedef struct ft_time_domain_force_request {
    double x_force;             /* m, position of the force at t = 0                         */
    double speed_m_s;           /* >= 0; the force may cross at most half an element per step */
    ft_time_domain_force_fn force; /* F(t), N; NULL: the constant force_n                     */
    void *user;
    double force_n;             /* the constant force, N; 0: 1                               */
    const double *x_response;   /* n_response fixed positions (m) where w is recorded         */
    size_t n_response;
    double dt_s;                /* 0: the plan's step; at most 1 / (8 f_max)                  */
    size_t n_steps;             /* >= 1                                                      */
    double omega_ref;           /* rad/s of the loss-factor mapping; 0: 2 pi 100 Hz           */
} ft_time_domain_force_request;

/* w_load (may be NULL, n_steps + 1 values): the rail deflection under the force at t = k dt,
 * k = 0 .. n_steps (static correction included); w_response (may be NULL, (n_steps + 1) x
 * n_response, row k = time k dt): the deflections at the fixed positions. Every position the
 * force passes must lie on the track. */
ft_status ft_time_domain_force_run(ft_time_domain_plan *plan,
                                   const ft_time_domain_force_request *request, double *w_load,
                                   double *w_response);

/* Static deflection at x_response (m) of the weightless track under force_n at x_force. */
ft_status ft_time_domain_static_deflection(ft_time_domain_plan *plan, double x_force,
                                           double force_n, double x_response, double *w_m);

/* The text of the plan's last error ("out of memory" for a NULL plan). */
const char *ft_time_domain_errmsg(const ft_time_domain_plan *plan);

void ft_time_domain_plan_destroy(ft_time_domain_plan *plan);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
