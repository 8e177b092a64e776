/* floqtrack — the moving-load analysis of a track: the continuous (Mathews) maps and, on a
 * discrete layout, the periodic track itself (docs/theory-moving.md,
 * docs/theory-moving-periodic.md).
 *
 * ft_moving_analyse runs what a study's moving_load section asks for:
 *   - the region, boundary and critical-speed maps of the rail on a continuous foundation: the
 *     layout's own for a continuous layout, else the supports smeared over the period
 *     (ft_cell_equivalent_foundation); with damping also the load-point response map, the
 *     deflection profile around the load at the lowest, middle and highest speed (a discrete
 *     layout's from the periodic track, with the load above a support and at mid-span), and
 *     the constant load F0 against speed;
 *   - on a discrete layout, the periodic track under the moving constant load F0 (or 1 N) at
 *     every speed, and with periodic_oscillating under the oscillating load F (or 1 N) at every
 *     (speed, f > 0) of the grid (moving_periodic.h). Every point must converge: a point whose
 *     quadrature missed its tolerance fails the analysis (FT_ERR_NUMERIC), it is never a row.
 */
#ifndef FLOQTRACK_MOVING_ANALYSIS_H
#define FLOQTRACK_MOVING_ANALYSIS_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/moving_load.h"
#include "floqtrack/moving_periodic.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* With periodic_oscillating, at most this many (speed, frequency > 0) points. */
#define FT_MOVING_MAX_PERIODIC_POINTS 2000

/* The (V, f) grid and the loads, as a study's moving_load section gives them. Speeds and
 * frequencies are evenly spaced from min to max (one point: min; the last frequency is max
 * exactly). */
typedef struct ft_moving_analysis_request {
    double speed_min_m_s, speed_max_m_s;
    size_t speed_points;
    double f_min_hz, f_max_hz;       /* of the oscillating part                              */
    size_t f_points;
    double force_constant_n;         /* F0, constant part (0: none)                          */
    double force_n;                  /* F, amplitude of the oscillating part (0: none)       */
    ft_moving_loss_model loss_model; /* how loss factors act: 0 causal (moving_load.h)      */
    int periodic_oscillating;        /* discrete layouts: the periodic track under F at every
                                        (speed, f > 0)                                       */
    int n_threads;                   /* threads of the maps; 0: 1 (bit-identical results)    */
    /* optional: the progress of the periodic track's grids (the long part), as in
       ft_moving_periodic_request */
    void (*progress)(size_t done, size_t total, void *user);
    void *progress_user;
} ft_moving_analysis_request;

/* Results, owned by the caller, freed by ft_moving_analysis_free. Arrays not computed are NULL
 * with count 0. */
typedef struct ft_moving_analysis {
    int equivalent;                  /* 1: discrete supports smeared into a foundation       */
    int law_not_smeared;             /* 1: the supports carry loss_law maxwell, which a
                                        Winkler foundation (one ft_spring) cannot: the
                                        continuous module's damped outputs (the response map,
                                        the constant load against speed) are not computed;
                                        the periodic track carries the law                    */
    ft_spring foundation;            /* N/m^2, the foundation of the continuous maps         */
    ft_moving_continuous_result continuous;
    size_t n_profile;                /* 3 speeds x points around the load (damped track)     */
    double *profile_speed_m_s, *profile_xi_m;
    ft_complex *profile_w_m;
    int *profile_load_at;            /* discrete layouts (the periodic track's deflection line,
                                        docs/theory-moving-periodic.md section 9): the instant
                                        of each row, 0 the load above the first support, 1 at
                                        mid-span; NULL on a continuous layout (its foundation's
                                        line)                                                 */
    size_t n_constant;               /* the constant load F0 against speed (damped track)    */
    double *constant_speed_m_s, *constant_abs_w_m;
    int has_periodic;                /* the periodic track under F0 (or 1 N)                 */
    double periodic_force_n;
    ft_moving_periodic_result periodic;
    int has_oscillating;             /* the periodic track under F (or 1 N) at every f > 0   */
    double oscillating_force_n;
    ft_moving_periodic_result oscillating;
} ft_moving_analysis;

/* Run the analysis on cell. FT_ERR_INVALID for a request the track cannot answer (rigid
 * supports, a grid too large, an undamped rail on a periodic track), FT_ERR_NUMERIC for a
 * solver failure or a quadrature that did not converge, FT_ERR_NOMEM; the message is in
 * ft_errmsg(). On failure *result is left empty. */
ft_status ft_moving_analyse(const ft_cell *cell, const ft_moving_analysis_request *request,
                            ft_moving_analysis *result);
void ft_moving_analysis_free(ft_moving_analysis *result);

/* The analysis's result tables, in output order; ft_moving_table_name gives each file name.
 * NULL entries were not computed. regions.csv
 * (speed_m_s,f_hz,V0,Omega,region,n_propagating,region_code), boundaries.csv
 * (curve,V0,Omega,speed_m_s,f_hz), critical_speeds.csv (kind,speed_m_s,V0,speed_kmh),
 * moving_response.csv (speed_m_s,f_hz,abs_w_under_load_m,phase_deg), constant_load.csv
 * (speed_m_s,speed_kmh,abs_w_under_load_m), moving_profile.csv
 * (speed_m_s,speed_kmh,xi_m,re_w_m,im_w_m,abs_w_m; a discrete layout's with load_at, support
 * or midspan, after speed_kmh), periodic_response.csv
 * (speed_m_s,speed_kmh,mean_abs_w_m,max_abs_w_m,min_abs_w_m,modulation,x_max_m,phase_deg),
 * periodic_resonances.csv (kind,speed_m_s,speed_kmh,order,track_f_hz,abs_max_w_m),
 * periodic_oscillating.csv (speed_m_s,speed_kmh,f_hz,mean_abs_w_m,max_abs_w_m,min_abs_w_m,
 * modulation,phase_deg; speed-major). The caller destroys the tables; on failure all are NULL. */
enum {
    FT_MOVING_TABLE_REGIONS = 0,
    FT_MOVING_TABLE_BOUNDARIES = 1,
    FT_MOVING_TABLE_CRITICAL = 2,
    FT_MOVING_TABLE_RESPONSE = 3,
    FT_MOVING_TABLE_CONSTANT = 4,
    FT_MOVING_TABLE_PROFILE = 5,
    FT_MOVING_TABLE_PERIODIC = 6,
    FT_MOVING_TABLE_PERIODIC_RESONANCES = 7,
    FT_MOVING_TABLE_OSCILLATING = 8,
    FT_MOVING_N_TABLES = 9
};
const char *ft_moving_table_name(int table);
/* Why table (FT_MOVING_TABLE_*) of result, analysed with request, was asked for and not
 * computed: a sentence (static storage), or NULL when it was computed or not asked for (the
 * constant load without F0, the periodic tables of a continuous layout, the oscillating grid
 * without periodic_oscillating). Two reasons: a support carries loss_law maxwell
 * (law_not_smeared: the response map and the constant load of the smeared foundation), or the
 * track is undamped (the response map, the constant load and the deflection lines). */
const char *ft_moving_table_skipped(const ft_moving_analysis *result,
                                    const ft_moving_analysis_request *request, int table);
ft_status ft_moving_analysis_tables(const ft_moving_analysis *result,
                                    ft_table *tables[FT_MOVING_N_TABLES]);

/* Speed in km/h for tables, without the round-off of the m/s round trip: 3.6 V rounded to
 * 1e-9 km/h. */
double ft_speed_kmh(double speed_m_s);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
