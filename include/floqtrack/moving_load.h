/* floqtrack — moving and moving-oscillating loads on a rail on a continuous visco-elastic
 * (Winkler) foundation: the Mathews problem for Euler-Bernoulli, Rayleigh and Timoshenko rails
 * (docs/theory-moving.md).
 *
 * A load F e^{i omega t} moves at constant speed V >= 0 along the rail. In the moving frame
 * xi = x - V t every wave is W e^{i (omega t - k xi)}; its frequency seen from the ground is
 * omega + k V. For each (V, omega) the undamped dispersion polynomial P(k) = 0 (a quartic in k
 * for all three beam theories) gives four roots; the real ones are propagating waves and each
 * one radiates ahead of the load (group velocity in the ground frame > V) or behind it.
 *
 * Dimensionless variables (Bogacz, Krzyzynski and Popp 1989; seed paper 002 eq. 2.4):
 *   Omega = omega sqrt(m / c),  V0 = V (m^2 / (4 c EI))^(1/4),  khat = k (EI / c)^(1/4),
 * so that the Euler-Bernoulli relation reads khat^4 + 1 = (Omega + sqrt(2) V0 khat)^2.
 *
 * Region labels: region = 10 n_ahead + n_behind (ft_moving_region_name gives "A1B1" etc.).
 * Region 0 ("A0B0") is the non-radiating region below the first resonance curve.
 *
 * Two ways in: a plan for whole (V, f) grids (ft_moving_continuous_plan_create / _execute /
 * _destroy), and single-point functions (roots, classification, boundary frequencies at one
 * speed, critical speeds, cut-on frequencies, response profile) used by the plan and the tests.
 *
 * Units: SI everywhere (speeds m/s, frequencies Hz in f_hz fields, angular frequencies rad/s,
 * displacements m, forces N); dimensionless quantities are named V0, Omega, khat.
 * Conventions: time dependence exp(+i omega t); a loss factor eta turns a stiffness k into
 * k (1 + i eta sgn omega_ground) under a moving load by default, k (1 + i eta) with
 * FT_MOVING_LOSS_AS_WRITTEN (ft_moving_loss_model below; the rail's multiplies E and G); rail
 * density rho = mass / A.
 */
#ifndef FLOQTRACK_MOVING_LOAD_H
#define FLOQTRACK_MOVING_LOAD_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/status.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* ---------------------------------------------------------------------------------------------
 * Scales and dimensionless parameters of a rail on a Winkler foundation
 * ------------------------------------------------------------------------------------------- */

typedef struct ft_moving_scales {
    double length_m;          /* L = (EI / c)^(1/4): khat = k L, xi_hat = xi / L              */
    double speed_m_s;         /* V_cr = (4 c EI / m^2)^(1/4): V0 = V / V_cr                   */
    double omega_rad_s;       /* sqrt(c / m): Omega = omega / omega_rad_s (the cut-on)        */
    double rotary;            /* epsilon = I / (A L^2) (Rayleigh, Timoshenko; 0 for EB)       */
    double shear;             /* gamma = sqrt(c EI) / (kappa G A) (Timoshenko; 0 otherwise)   */
    double V_G;               /* sqrt(kappa G A^2 / (I c)) = 1/sqrt(epsilon gamma); Timoshenko
                                 only (0 otherwise); equals the second cut-on in Omega        */
    double damping;           /* h_hat = h / sqrt(c m), h the viscous foundation damping      */
    double shear_wave_m_s;    /* sqrt(kappa G A / m) (Timoshenko; 0 otherwise)                */
    double bar_wave_m_s;      /* sqrt(E / rho) = sqrt(E A / m) (Rayleigh, Timoshenko; else 0) */
    double static_deflection_m_per_n; /* EB static load-point receptance 1 / (8 EI beta^3),
                                 beta = (c / (4 EI))^(1/4); reference for all theories        */
} ft_moving_scales;

/* How a loss factor eta enters a stiffness k under a moving load (docs/theory-moving.md,
 * "Damping models and causality"). A wave e^{i(omega t - k xi)} of the moving frame has the
 * ground-frame frequency omega + k V, which is negative for k < -omega / V: the causal
 * hysteretic form k (1 + i eta sgn(omega + k V)) damps every wave (and leaves the stiffness
 * real at zero frequency), the form as written, k (1 + i eta), drives the waves of negative
 * ground frequency and makes the static stiffness complex; it is kept for comparison with the
 * literature. Viscous damping (i omega_ground h) is causal in both. */
typedef enum ft_moving_loss_model {
    FT_MOVING_LOSS_CAUSAL = 0,    /* k (1 + i eta sgn omega_ground): the default             */
    FT_MOVING_LOSS_AS_WRITTEN = 1 /* k (1 + i eta) at every frequency                         */
} ft_moving_loss_model;

/* "causal", "as-written" (the study key loss_model); from_name: FT_ERR_INVALID if unknown. */
const char *ft_moving_loss_model_name(ft_moving_loss_model model);
ft_status ft_moving_loss_model_from_name(const char *name, ft_moving_loss_model *model);

/* Check rail and foundation (stiffness > 0, loss factor >= 0, damping >= 0; E, I, mass > 0;
 * A > 0 for Rayleigh and Timoshenko; G, kappa > 0 for Timoshenko). Returns FT_OK or
 * FT_ERR_INVALID with a message of at most errlen bytes in err (if not NULL). */
ft_status ft_moving_continuous_check(const ft_rail *rail, const ft_spring *foundation,
                                     char *err, size_t errlen);

/* Fill *scales (written). FT_ERR_INVALID for a model ft_moving_continuous_check refuses. */
ft_status ft_moving_continuous_scales(const ft_rail *rail, const ft_spring *foundation,
                                      ft_moving_scales *scales);

/* ---------------------------------------------------------------------------------------------
 * Regions of the (V, omega) plane
 * ------------------------------------------------------------------------------------------- */

/* Region code from the numbers of propagating waves radiating ahead of and behind the load. */
#define FT_MOVING_REGION(n_ahead, n_behind) (10 * (n_ahead) + (n_behind))

/* One point of the region map; the first six fields are the columns of regions.csv
 * (speed_m_s, f_hz, V0, Omega, region, n_propagating). */
typedef struct ft_moving_region_point {
    double speed_m_s;
    double f_hz;
    double V0;
    double Omega;
    int region;          /* FT_MOVING_REGION(n_ahead, n_behind)                           */
    int n_propagating;   /* real roots of the undamped dispersion polynomial              */
    int n_ahead;         /* of which radiate ahead of the load (group velocity > V)       */
    int n_behind;        /* and behind it (group velocity < V)                            */
} ft_moving_region_point;

/* "A<n_ahead>B<n_behind>", e.g. "A1B1"; "invalid" for a code that is not a region. Static. */
const char *ft_moving_region_name(int region);

/* Classify one point (V >= 0 m/s, f >= 0 Hz) on the undamped model. Writes *point. */
ft_status ft_moving_continuous_classify(const ft_rail *rail, const ft_spring *foundation,
                                        double speed_m_s, double f_hz,
                                        ft_moving_region_point *point);

/* All roots k (1/m) of the dispersion polynomial at (V, f): undamped != 0 drops every loss
 * factor and damping. Writes *n (3 or 4; 3 only when V equals a shear or bar wave speed and the
 * leading coefficient vanishes) roots into k_per_m[4], real roots first (ascending), then the
 * others by ascending real part. Undamped real roots have an imaginary part of exactly 0. */
ft_status ft_moving_continuous_roots(const ft_rail *rail, const ft_spring *foundation,
                                     double speed_m_s, double f_hz, int undamped,
                                     ft_complex k_per_m[4], size_t *n);

/* ---------------------------------------------------------------------------------------------
 * Region boundaries (double roots), critical speeds, cut-on frequencies
 * ------------------------------------------------------------------------------------------- */

typedef enum ft_moving_curve_kind {
    FT_MOVING_CURVE_DOUBLE_ROOT = 0, /* two real roots merge: group velocity = load speed     */
    /* V = shear or bar wave speed, where a root passes infinity: no longer emitted (it stays
     * real there, the count of real roots does not change: docs/theory-moving.md section 5);
     * the value is kept so that existing code compiles */
    FT_MOVING_CURVE_DEGREE_DROP = 1
} ft_moving_curve_kind;

/* One point on a boundary; the first five fields are the columns of boundaries.csv
 * (curve, V0, Omega, speed_m_s, f_hz). */
typedef struct ft_moving_boundary_point {
    int curve;           /* id of its polyline (index into ft_moving_continuous_result.curves) */
    double V0;
    double Omega;
    double speed_m_s;
    double f_hz;
    double khat;         /* the double root k L (signed); 0 on degree-drop lines           */
    int branch;          /* ground-frame dispersion branch: 1 lower, 2 upper (Timoshenko)   */
} ft_moving_boundary_point;

/* A boundary polyline: points [first, first + count) of the result's boundary array, ordered
 * by the double root |khat| (by Omega on degree-drop lines). */
typedef struct ft_moving_curve {
    int curve;
    ft_moving_curve_kind kind;
    int branch;          /* 1 lower, 2 upper; 0 for degree-drop lines                      */
    double khat_lo;      /* range of |khat| the curve spans (double-root curves)           */
    double khat_hi;
    size_t first;
    size_t count;
} ft_moving_curve;

/* The closed parametric form of the Euler-Bernoulli boundaries, parameter = the double root
 * khat (any real): V0 = sqrt(2) |khat|^3 / sqrt(1 + khat^4),
 * Omega = sgn(khat) (1 - khat^4) / sqrt(1 + khat^4) (sgn(0) = +1). The quarter plane
 * Omega >= 0 is covered by khat in [0, 1] (from the cut-on (0, 1) to the critical speed (1, 0))
 * and khat <= -1 (from (1, 0) upwards, Omega ~ V0^2 / 2). */
void ft_moving_eb_boundary_point(double khat, double *V0, double *Omega);

/* Every boundary frequency f >= 0 at one speed V >= 0 (double roots of the undamped
 * polynomial, found by root finding on P = dP/dk = 0 to 1e-10 relative and better). Writes at
 * most max points (ascending in f; curve ids are -1) and the total number found in *n; returns
 * FT_OK, or FT_ERR_NUMERIC if more than max were found. */
ft_status ft_moving_continuous_boundary_at_speed(const ft_rail *rail,
                                                 const ft_spring *foundation, double speed_m_s,
                                                 ft_moving_boundary_point *points, size_t max,
                                                 size_t *n);

typedef enum ft_moving_critical_kind {
    FT_MOVING_CRITICAL_LOWER_MIN = 0, /* minimum phase velocity of the lower branch: the
                                         classic critical speed (EB: (4 c EI / m^2)^(1/4))   */
    FT_MOVING_CRITICAL_LOWER_MAX = 1, /* a local maximum of the lower branch's phase velocity */
    FT_MOVING_CRITICAL_UPPER_MIN = 2, /* Timoshenko upper (shear) branch, minimum             */
    FT_MOVING_CRITICAL_UPPER_MAX = 3,
    FT_MOVING_CRITICAL_SHEAR_WAVE = 4, /* sqrt(kappa G A / m): a root pair leaves via infinity */
    FT_MOVING_CRITICAL_BAR_WAVE = 5    /* sqrt(E / rho)                                       */
} ft_moving_critical_kind;

/* A critical speed: a speed at which a constant load (omega = 0) meets a double root. The
 * first three fields are the columns of critical_speeds.csv (kind, speed_m_s, V0). */
typedef struct ft_moving_critical_speed {
    ft_moving_critical_kind kind;
    double speed_m_s;
    double V0;
    double khat;         /* the double root (wavenumber of the resonant wave); 0 for wave speeds */
} ft_moving_critical_speed;

/* "lower_min_phase", "lower_max_phase", "upper_min_phase", "upper_max_phase", "shear_wave",
 * "bar_wave" (static); the rule of model.h's names (NULL outside the enum). */
const char *ft_moving_critical_kind_name(ft_moving_critical_kind kind);
ft_status ft_moving_critical_kind_from_name(const char *name, ft_moving_critical_kind *kind);

/* All critical speeds, ascending. Writes at most max and the total count in *n; FT_ERR_NUMERIC
 * if more than max exist. */
ft_status ft_moving_continuous_critical_speeds(const ft_rail *rail,
                                               const ft_spring *foundation,
                                               ft_moving_critical_speed *speeds, size_t max,
                                               size_t *n);

typedef enum ft_moving_cut_on_kind {
    FT_MOVING_CUT_ON_FOUNDATION = 0, /* k = 0, rail mass on the foundation: sqrt(c / m)        */
    FT_MOVING_CUT_ON_SHEAR = 1,      /* k = 0, Timoshenko rotary/shear: sqrt(kappa G A / rho I) */
    FT_MOVING_CUT_ON_STATIONARY = 2  /* a stationary point of a branch at k != 0 (rare)         */
} ft_moving_cut_on_kind;

/* A cut-on frequency: a double root at V = 0. */
typedef struct ft_moving_cut_on {
    ft_moving_cut_on_kind kind;
    int branch;          /* 1 lower, 2 upper                                              */
    double f_hz;
    double Omega;
    double khat;
} ft_moving_cut_on;

/* "foundation", "shear", "stationary"; the rule of model.h's names. */
const char *ft_moving_cut_on_kind_name(ft_moving_cut_on_kind kind);
ft_status ft_moving_cut_on_kind_from_name(const char *name, ft_moving_cut_on_kind *kind);

/* All cut-on frequencies, ascending; same conventions as ft_moving_continuous_critical_speeds. */
ft_status ft_moving_continuous_cut_on(const ft_rail *rail, const ft_spring *foundation,
                                      ft_moving_cut_on *cut_on, size_t max, size_t *n);

/* ---------------------------------------------------------------------------------------------
 * Steady-state response to F e^{i omega t} moving at V
 * ------------------------------------------------------------------------------------------- */

/* w(xi) = (1/2 pi) Int F N(k) e^{-i k xi} / D(k) dk at the moving coordinates xi_m[n] (read),
 * xi = x - V t (positive ahead of the load), with the causal loss model: by residues where the
 * ground frequency omega + k V keeps its sign over the poles' half-planes (V = 0, or no loss
 * factor), else by the half-line integrals of docs/theory-moving.md section 6 (exponential
 * integrals of the partial fractions on k > -omega/V and k < -omega/V). Writes the complex
 * amplitudes w_m[n] (m; the displacement is Re(w e^{i omega t})). The undamped model is
 * accepted only where no root is real (region A0B0); elsewhere FT_ERR_INVALID: a radiating
 * steady state needs damping. force_n: amplitude F in N. */
ft_status ft_moving_continuous_response(const ft_rail *rail, const ft_spring *foundation,
                                        double speed_m_s, double f_hz, double force_n,
                                        const double *xi_m, size_t n, ft_complex *w_m);

/* The same with the loss model given (FT_MOVING_LOSS_AS_WRITTEN: residues of the polynomial
 * with k (1 + i eta) everywhere). */
ft_status ft_moving_continuous_response_loss(const ft_rail *rail, const ft_spring *foundation,
                                             ft_moving_loss_model loss, double speed_m_s,
                                             double f_hz, double force_n, const double *xi_m,
                                             size_t n, ft_complex *w_m);

/* One point of the response map; the first four fields are the columns of
 * moving_response.csv (speed_m_s, f_hz, abs_w_under_load_m, phase_deg). */
typedef struct ft_moving_response_point {
    double speed_m_s;
    double f_hz;
    double abs_w_under_load_m;  /* |w(0)| for the request's force amplitude                */
    double phase_deg;           /* arg w(0) - arg F in degrees, (-180, 180]: negative = lag */
    ft_complex w_m;         /* w(0)                                                     */
} ft_moving_response_point;

/* ---------------------------------------------------------------------------------------------
 * Plan / execute over a (V, f) grid
 * ------------------------------------------------------------------------------------------- */

enum {
    FT_MOVING_OUT_REGIONS = 1,
    FT_MOVING_OUT_BOUNDARIES = 2,
    FT_MOVING_OUT_CRITICAL = 4,   /* critical speeds and cut-on frequencies                   */
    FT_MOVING_OUT_RESPONSE = 8    /* damped load-point response map (needs damping)           */
};

/* The grid. Speeds: the list speeds_m_s[n_speeds] if speeds_m_s is not NULL, else n_speeds
 * points evenly spaced from speed_min_m_s to speed_max_m_s (n_speeds = 1: speed_min_m_s).
 * Frequencies: the same rule with f_hz, n_freq, f_min_hz, f_max_hz. All values >= 0. */
typedef struct ft_moving_request {
    const double *speeds_m_s;
    size_t n_speeds;
    double speed_min_m_s;
    double speed_max_m_s;
    const double *f_hz;
    size_t n_freq;
    double f_min_hz;
    double f_max_hz;
    unsigned outputs;        /* FT_MOVING_OUT_* flags; 0: regions, boundaries and critical    */
    size_t boundary_points;  /* speeds sampled per boundary curve over the grid's speed range
                                (curves are refined where they turn); 0: 201                   */
    double force_n;          /* load amplitude F of the response map, N; 0: 1 N                */
    int n_threads;           /* threads of the (speed, frequency) maps; 0: 1 (the results do
                                not depend on it, bit for bit)                                 */
    ft_moving_loss_model loss_model; /* of the response map; 0: FT_MOVING_LOSS_CAUSAL          */
} ft_moving_request;

/* A request with the defaults filled in (regions, boundaries and critical speeds; 201 points
 * per boundary; a 1 N load) and an empty grid. */
void ft_moving_request_defaults(ft_moving_request *request);

/* Results, owned by the caller, freed by ft_moving_continuous_result_free. Grid maps are
 * speed-major: point (i_speed, i_freq) is at i_speed * n_freq + i_freq. Arrays of outputs not
 * requested are NULL with count 0. */
typedef struct ft_moving_continuous_result {
    ft_beam_theory beam;
    ft_moving_scales scales;
    size_t n_speeds;
    size_t n_freq;
    size_t n_regions;                    /* n_speeds * n_freq or 0                       */
    ft_moving_region_point *regions;
    size_t n_curves;
    ft_moving_curve *curves;
    size_t n_boundary;
    ft_moving_boundary_point *boundary;  /* all curves' points, curve by curve            */
    size_t n_critical;
    ft_moving_critical_speed *critical;  /* ascending                                    */
    size_t n_cut_on;
    ft_moving_cut_on *cut_on;            /* ascending                                    */
    size_t n_response;                   /* n_speeds * n_freq or 0                       */
    ft_moving_response_point *response;
    double regions_seconds;              /* wall times of the parts of execute           */
    double boundaries_seconds;
    double response_seconds;
} ft_moving_continuous_result;

typedef struct ft_moving_continuous_plan ft_moving_continuous_plan;

/* Check a request against a model: sizes, finiteness, non-negative speeds and frequencies, and
 * damping when a response map is asked for. FT_OK or FT_ERR_INVALID with a message. */
ft_status ft_moving_continuous_check_request(const ft_rail *rail, const ft_spring *foundation,
                                             const ft_moving_request *request, char *err,
                                             size_t errlen);

/* Build the plan: copies rail, foundation and the grid (the caller's arrays are not kept),
 * analyses the ground-frame dispersion branches once. On success *plan is a new plan; on
 * failure *plan is NULL and the status says why (FT_ERR_INVALID: run
 * ft_moving_continuous_check_request for the message; FT_ERR_NOMEM; FT_ERR_NUMERIC). */
ft_status ft_moving_continuous_plan_create(ft_moving_continuous_plan **plan,
                                           const ft_rail *rail, const ft_spring *foundation,
                                           const ft_moving_request *request);

/* Compute the requested outputs into *result (written; on failure it is left empty). */
ft_status ft_moving_continuous_execute(ft_moving_continuous_plan *plan,
                                       ft_moving_continuous_result *result);

/* Detailed text of the plan's last error ("" if none). */
const char *ft_moving_continuous_errmsg(const ft_moving_continuous_plan *plan);

void ft_moving_continuous_plan_destroy(ft_moving_continuous_plan *plan);
void ft_moving_continuous_result_free(ft_moving_continuous_result *result);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
