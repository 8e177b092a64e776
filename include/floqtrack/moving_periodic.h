/* floqtrack — a moving (and moving-oscillating) load on the periodically supported rail of any
 * ft_cell (docs/theory-moving-periodic.md).
 *
 * A load F e^{i Omega t} moves at constant speed V >= 0 along the rail; at t = 0 it is at the
 * cell coordinate x_start, at time t at x_start + V t. The steady state is periodic in the
 * moving frame, u(x + P, t + P/V) = e^{i Omega P/V} u(x, t) (Belotserkovskiy 1996), so the
 * displacement under the load is
 *
 *     w_load(t) = Re( a(t) e^{i Omega t} ),   a(t) = sum_n W_n e^{i 2 pi n V t / P},
 *
 * a comb at the frequencies f + n V / P (Hz), modulated at the passing frequency V / P of the
 * cell (P the cell period; for a classic track the sleeper-passing frequency). The module
 * computes the complex amplitudes W_n exactly: the rail is Fourier transformed along x; each
 * wavenumber k of the load is a travelling wave at the ground-frame frequency
 * omega = Omega + k V; the support reactions form a Bloch-periodic array of point forces solved
 * with the lattice (Bloch-periodic) Green's function of the free rail (closed-form geometric
 * series, or an accelerated harmonic sum at low frequency), and W_n is an integral over k
 * evaluated by adaptive Gauss-Kronrod quadrature with a stated tolerance. Euler-Bernoulli,
 * Rayleigh and Timoshenko rails; any layout (any number of support bodies with one or two
 * fasteners, rigid supports, a continuous foundation). The comb of a Timoshenko rail decays
 * like n^-2 (Euler-Bernoulli n^-4); a(t) at chosen load positions without truncating the comb
 * is available as "exact" values (x_exact_m).
 *
 * Conventions: SI units (speeds m/s, frequencies Hz in f_hz fields, displacements m, forces
 * N); time dependence exp(+i omega t); a loss factor eta turns k into k (1 + i eta sgn omega),
 * omega the ground frequency (FT_MOVING_LOSS_CAUSAL, the default: the hysteretic model that
 * keeps the response to a real load real), or into k (1 + i eta) (FT_MOVING_LOSS_AS_WRITTEN,
 * for comparison with the literature); the rail's multiplies E and G; viscous dampers are
 * i omega c in both (ft_moving_loss_model, moving_load.h).
 *
 * Plan once (ft_moving_periodic_plan_create), execute for the whole (V, f) grid, or evaluate
 * single points (ft_moving_periodic_eval). A plan is not thread-safe: use one per thread. The
 * library never prints.
 */
#ifndef FLOQTRACK_MOVING_PERIODIC_H
#define FLOQTRACK_MOVING_PERIODIC_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/moving_load.h" /* ft_moving_loss_model */
#include "floqtrack/status.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* The request. Arrays are read at plan creation and not kept. Zero fields take the defaults
 * given in brackets. */
typedef struct ft_moving_periodic_request {
    const double *speeds_m_s;   /* n_speeds >= 1 speeds, 0 <= V < 0.9 of the lowest wave speed
                                   of the rail (shear wave sqrt(kGA/m), bar wave sqrt(E/rho))  */
    size_t n_speeds;
    const double *f_hz;         /* n_freq load frequencies Omega / 2 pi, Hz, >= 0; NULL: {0}   */
    size_t n_freq;
    double force_n;             /* load amplitude F, N [1]                                     */
    size_t n_harmonics;         /* N: the harmonics -N..N of the comb are computed [16]; <= 64 */
    size_t points_per_passage;  /* samples of a(t) over one passage P / V [max(64, 4 N)]       */
    double x_start_m;           /* load position at t = 0, cell coordinates, m [0]             */
    ft_moving_loss_model loss_model; /* [FT_MOVING_LOSS_CAUSAL] (moving_load.h)                 */
    double rel_tol;             /* quadrature tolerance: the estimated absolute error of every
                                   W_n is <= rel_tol |W_0| [1e-8]; 1e-13 <= rel_tol <= 1e-2     */
    int keep_history;           /* 1: store the sampled a(t) in the result                     */
    const double *x_exact_m;    /* n_exact load positions (cell coordinates, m) where a is also
                                   computed without truncating the comb: the exact load-point
                                   amplitude when the load is there (costs one lattice sum per
                                   fastener and position per integrand evaluation) [none]       */
    size_t n_exact;
    const double *x_response_m; /* NULL, or n_exact response positions (cell coordinates, m):
                                   exact[i] is then the displacement at x_response_m[i] at the
                                   instant the load is at x_exact_m[i] (the deflection line,
                                   xi = x_response - x_exact; section 9 of the theory note;
                                   discrete layouts only, |xi| = 0 or >= 5 mm) [NULL]          */
    int refine_peaks;           /* 1: refine the speed peaks by golden-section search to 1e-5
                                   relative in V (costs ~25 evaluations per peak); 0: parabolic
                                   interpolation on the grid                                    */
    int n_threads;              /* threads of the (speed, frequency) grid; 0: 1 (the results do
                                   not depend on it, bit for bit)                               */
    /* optional: after each grid point, the points done of the grid's; one call at a time,
       possibly from a worker thread */
    void (*progress)(size_t done, size_t total, void *user);
    void *progress_user;
} ft_moving_periodic_request;

/* One (V, f) point. The first fields are the columns of a response table. */
typedef struct ft_moving_periodic_point {
    double speed_m_s;
    double f_hz;
    double passing_hz;          /* V / P                                                      */
    double abs_mean_m;          /* |W_0|: modulus of the mean of a(t) over one passage        */
    double mean_abs_m;          /* the mean of |a(t)| over the samples of one passage          */
    double abs_max_m;           /* max |a(t)| over the samples                                 */
    double abs_min_m;           /* min |a(t)| over the samples                                 */
    double x_max_m;             /* load position (cell coordinates, in [x_start, x_start + P))
                                   of the maximum and of the minimum                            */
    double x_min_m;
    double modulation;          /* (abs_max - abs_min) / abs_mean                               */
    double phase_deg;           /* arg W_0 - arg F, degrees, (-180, 180]                        */
    ft_complex mean_m;      /* W_0 (for the request's force)                                */
    double quad_error_m;        /* estimated absolute quadrature error (max over harmonics)     */
    double truncation;          /* max(|W_N|, |W_-N|) / |W_0|: size of the last harmonics kept */
    size_t n_eval;              /* integrand evaluations                                       */
    int converged;              /* 1: the quadrature met rel_tol; 0: its error estimate did not */
} ft_moving_periodic_point;

typedef enum ft_moving_periodic_resonance_kind {
    FT_MP_RES_SPEED_PEAK = 0,     /* a local maximum of abs_max_m over the speed grid (per f)  */
    FT_MP_RES_PINNED_PINNED = 1,  /* the comb f + n V / P meets the pinned-pinned frequency of
                                     a span: V = P |f_pp - f| / n                               */
    FT_MP_RES_CONTINUOUS = 2      /* the critical speed of the equivalent continuous track (the
                                     static support stiffness smeared over the period, rail
                                     only; moving_load.h), for orientation                     */
} ft_moving_periodic_resonance_kind;
/* "speed_peak", "pinned_pinned", "continuous" (the kind column of periodic_resonances.csv);
 * the rule of model.h's names. */
const char *ft_moving_periodic_resonance_kind_name(ft_moving_periodic_resonance_kind kind);
ft_status ft_moving_periodic_resonance_kind_from_name(const char *name,
                                                      ft_moving_periodic_resonance_kind *kind);

typedef struct ft_moving_periodic_resonance {
    ft_moving_periodic_resonance_kind kind;
    double speed_m_s;
    double f_hz;                /* load frequency the entry belongs to                          */
    int order;                  /* n of the comb harmonic (pinned-pinned); 0 otherwise          */
    double track_f_hz;          /* pinned-pinned frequency; 0 otherwise                         */
    double span_m;              /* span of that pinned-pinned mode; 0 otherwise                 */
    double abs_max_m;           /* speed peaks: abs_max_m at the peak; 0 otherwise              */
    int refined;                /* speed peaks: 1 golden section, 0 parabolic                   */
} ft_moving_periodic_resonance;

/* Results, owned by the caller, freed by ft_moving_periodic_result_free. Point (i_speed,
 * i_freq) is at p = i_speed * n_freq + i_freq; its harmonic n (frequency f + n V / P) is
 * harmonics[p * (2 N + 1) + n + N] (m, for the request's force); its samples are
 * history[p * n_points + j] = a(t_j), t_j = j P / (V n_points), load at x_start + j P / n_points
 * (NULL unless keep_history); exact[p * n_exact + i] is the exact amplitude with the load at
 * x_exact_m[i], under the load or at x_response_m[i] (NULL unless n_exact > 0). */
typedef struct ft_moving_periodic_result {
    size_t n_speeds, n_freq;
    size_t n_harmonics;         /* N                                                          */
    size_t n_points;            /* samples per passage                                        */
    double period_m;
    double x_start_m;
    ft_moving_periodic_point *points;
    ft_complex *harmonics;
    ft_complex *history;
    size_t n_exact;
    ft_complex *exact;
    size_t n_resonances;
    ft_moving_periodic_resonance *resonances; /* speed peaks, pinned-pinned speeds inside the
                                                 grid's speed range, the continuous critical
                                                 speed; sorted by f then speed              */
    double seconds;             /* wall time of execute                                        */
    size_t n_eval;              /* integrand evaluations in total                              */
} ft_moving_periodic_result;

typedef struct ft_moving_periodic_plan ft_moving_periodic_plan;

/* Check a request against a cell (sizes, finite values, speeds, the rail loss factor, which
 * must be > 0: at any speed a load on a periodic track radiates, and Bloch waves with nodes at
 * the supports are damped by the rail alone). FT_OK or FT_ERR_INVALID / FT_ERR_UNSUPPORTED
 * with a message of at most errlen bytes in err (if not NULL). */
ft_status ft_moving_periodic_check_request(const ft_cell *cell,
                                           const ft_moving_periodic_request *request, char *err,
                                           size_t errlen);

/* Build the plan: copies the cell and the request, prepares the support bodies, the lattice
 * sums and the quadrature panels. On success *plan is a new plan; on failure *plan is NULL
 * (FT_ERR_INVALID / FT_ERR_UNSUPPORTED: ft_moving_periodic_check_request gives the message;
 * FT_ERR_NOMEM). */
ft_status ft_moving_periodic_plan_create(ft_moving_periodic_plan **plan, const ft_cell *cell,
                                         const ft_moving_periodic_request *request);

/* The whole grid into *result (written; left empty on failure). A point whose quadrature did
 * not reach rel_tol is returned with converged = 0 (execute still returns FT_OK). */
ft_status ft_moving_periodic_execute(ft_moving_periodic_plan *plan,
                                     ft_moving_periodic_result *result);

/* One point at any speed (0 <= V, below the limit of the request) and load frequency f >= 0
 * Hz, with the plan's settings. harmonics (may be NULL): 2 N + 1 values written, index n + N;
 * history (may be NULL): points_per_passage samples written; exact (may be NULL): n_exact
 * values written; point (may be NULL) written. May grow the plan's workspace
 * (FT_ERR_NOMEM). */
ft_status ft_moving_periodic_eval(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz,
                                  ft_complex *harmonics, ft_complex *history,
                                  ft_complex *exact, ft_moving_periodic_point *point);

/* The speeds V = P |f_pp - f| / n, n = 1 .. max_order, of every distinct span's first
 * pinned-pinned frequency f_pp that lie in [v_min, v_max]; writes at most max entries
 * (ascending speed) and the total count in *n. FT_ERR_NUMERIC if more than max exist. */
ft_status ft_moving_periodic_pinned_pinned_speeds(const ft_cell *cell, double f_hz,
                                                  double v_min, double v_max, int max_order,
                                                  ft_moving_periodic_resonance *out, size_t max,
                                                  size_t *n);

/* Detailed text of the plan's last error ("" if none). */
const char *ft_moving_periodic_errmsg(const ft_moving_periodic_plan *plan);

void ft_moving_periodic_plan_destroy(ft_moving_periodic_plan *plan);
void ft_moving_periodic_result_free(ft_moving_periodic_result *result);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
