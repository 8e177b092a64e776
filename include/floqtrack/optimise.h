/* floqtrack — design and calibration: optimise a track for a figure, and fit a track model to a
 * measured receptance or decay rate (NLopt; docs/theory-optimise.md).
 *
 * Both change keys of a study, named by their key paths exactly as `--set` takes them
 * ("support.pad.stiffness", "layout.spacings[0]"), and evaluate the study through the library:
 * a headline figure of the runner (run.h), or a figure at a parameter computed directly on the
 * track (a probe: the decay of the least attenuated wave at a frequency, a receptance magnitude
 * at a frequency and position, the EN 15461 decay rate over a range of one-third octave bands,
 * the width of the stopping band around a frequency). A study at given key values comes from a
 * study source (ft_study_source): usually the study file loaded again with the values as
 * overrides, so that every value is validated exactly as the user's own `--set` would be.
 *
 * Variables are searched in normalised coordinates u in [0, 1] (lower + u (upper - lower), or
 * geometrically between the bounds with `log`), so that stiffnesses of 1e8 N/m and spacings of
 * 0.6 m weigh alike in the search.
 */
#ifndef FLOQTRACK_OPTIMISE_H
#define FLOQTRACK_OPTIMISE_H

#include <stddef.h>

#include "floqtrack/receptance.h"
#include "floqtrack/run.h"
#include "floqtrack/status.h"
#include "floqtrack/study.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

#define FT_OPT_MAX_VARIABLES 16
#define FT_OPT_MAX_CONSTRAINTS 16
#define FT_OPT_MAX_TIES 16
#define FT_FIT_MAX_DATA 8

/* ---- what is evaluated -------------------------------------------------------------------- */

typedef enum ft_probe_kind {
    FT_PROBE_FIGURE = 0,        /* a headline figure of the runner, by name (docs/figures.md)    */
    FT_PROBE_DECAY_AT = 1,      /* decay of the least attenuated Bloch wave at f_hz, dB/m        */
    FT_PROBE_RECEPTANCE_AT = 2, /* |receptance| at f_hz for a load at `at`, response
                                   response_offset from it, m/N                                   */
    FT_PROBE_DECAY_RATE = 3,    /* EN 15461 decay rate, mean over the one-third octave bands with
                                   centres from f_hz to f_hi_hz (load at mid-span), dB/m           */
    FT_PROBE_STOP_WIDTH_AT = 4  /* width of the stopping band that holds f_hz (undamped), Hz;
                                   0 where f_hz lies in a passing band                            */
} ft_probe_kind;

typedef struct ft_probe {
    ft_probe_kind kind;
    char figure[64];            /* FT_PROBE_FIGURE                                               */
    double f_hz;
    double f_hi_hz;             /* FT_PROBE_DECAY_RATE: the highest band centre                   */
    ft_position at;             /* FT_PROBE_RECEPTANCE_AT: the load position                     */
    double response_offset;     /* m from the load (0: the point receptance)                     */
} ft_probe;

/* The probe's name in tables ("bands.pp_stop_width_hz", "decay_at_1000hz", ...); its unit. */
void ft_probe_name(const ft_probe *probe, char *buf, size_t len);
const char *ft_probe_unit(const ft_probe *probe);

/* ---- variables ---------------------------------------------------------------------------- */

typedef struct ft_opt_variable {
    char path[256];             /* study key path, as --set takes it                             */
    double lower, upper;        /* bounds, lower < upper (both > 0 with log)                     */
    int log;                    /* 1: searched geometrically (stiffnesses, masses)               */
    double start;               /* the study's own value (the loader fills it in); NaN: the
                                   middle of the bounds                                           */
} ft_opt_variable;

/* A dependent key: value = constant + sum_k coef[k] * variable[var[k]], set with the variables
 * (e.g. layout.spacings[1] = 1.2 - layout.spacings[0] keeps a mean spacing exactly). */
typedef struct ft_opt_tie {
    char path[256];
    double constant;
    size_t n_terms;
    size_t var[FT_OPT_MAX_VARIABLES];
    double coef[FT_OPT_MAX_VARIABLES];
} ft_opt_tie;

typedef enum ft_constraint_kind {
    FT_CONSTRAINT_MAX = 0,      /* value <= bound                                                 */
    FT_CONSTRAINT_MIN = 1,      /* value >= bound                                                 */
    FT_CONSTRAINT_EQUAL = 2     /* value == bound (within the algorithm's tolerance)              */
} ft_constraint_kind;

/* A constraint on a probe, or (linear = 1) on sum_k coef[k] * variable k. */
typedef struct ft_opt_constraint {
    int linear;
    ft_probe probe;
    double coef[FT_OPT_MAX_VARIABLES];
    ft_constraint_kind kind;
    double bound;
} ft_opt_constraint;

/* Where the studies come from: study(user, overrides, n, set) fills *set with the study at these
 * key values (one case; the caller frees it with ft_study_set_free) or returns an error status
 * with the message in diag. ft_study_source_file is the usual one. */
typedef struct ft_study_source {
    ft_status (*study)(void *user, const ft_override *overrides, size_t n, ft_study_set *set,
                       ft_diag *diag);
    void *user;
} ft_study_source;

/* The study file loaded again with base overrides (the command line's and a sweep case's) and
 * then the key values; its sweep, compare, optimise and fit keys are ignored (the source stands
 * for one case). The strings must outlive the source. */
typedef struct ft_study_file_source {
    const char *path;
    const ft_override *base;
    size_t n_base;
} ft_study_file_source;
ft_study_source ft_study_source_file(ft_study_file_source *file);

/* Progress: evaluation number, the best objective so far (or SSR), one call at a time. */
typedef void (*ft_opt_progress_fn)(size_t evaluation, double best, void *user);

/* ---- optimisation ------------------------------------------------------------------------- */

typedef struct ft_optimise_spec {
    size_t n_variables;
    ft_opt_variable variables[FT_OPT_MAX_VARIABLES];
    size_t n_ties;
    ft_opt_tie ties[FT_OPT_MAX_TIES];
    int maximise;               /* 0: minimise the objective                                      */
    int target;                 /* 1: minimise (objective - target_value)^2 (a design target)     */
    double target_value;
    ft_probe objective;
    size_t n_constraints;
    ft_opt_constraint constraints[FT_OPT_MAX_CONSTRAINTS];
    char algorithm[32];         /* NLopt name ("GN_DIRECT_L", "LN_BOBYQA", ...); "": the default:
                                   GN_DIRECT_L then LN_BOBYQA, or LN_COBYLA with constraints      */
    char local_algorithm[32];   /* the local polish after a global algorithm; "": LN_BOBYQA
                                   (LN_COBYLA with constraints); "none": no polish               */
    size_t max_evaluations;     /* in all; 0: 200                                                 */
    double xtol_rel;            /* 0: 1e-8 (in normalised coordinates)                            */
    double ftol_rel;            /* 0: off (a flat stretch must not end the search)               */
    size_t starts;              /* local searches from the study's values and starts - 1 points of
                                   a Halton sequence; 0: 1                                        */
    double max_time_s;          /* 0: no limit                                                    */
} ft_optimise_spec;

/* Check a spec (sizes, bounds, names, algorithms); FT_ERR_INVALID with the message in
 * ft_errmsg(). */
ft_status ft_optimise_check(const ft_optimise_spec *spec);

typedef enum ft_opt_stop {
    FT_OPT_CONVERGED = 0,       /* the tolerances were met                                        */
    FT_OPT_MAX_EVALUATIONS = 1, /* stopped at max_evaluations: the best point so far              */
    FT_OPT_MAX_TIME = 2         /* stopped at max_time_s: the best point so far                   */
} ft_opt_stop;

const char *ft_opt_stop_name(ft_opt_stop stop);

typedef struct ft_opt_evaluation {
    size_t phase;               /* 0 global, 1.. the local searches                               */
    double x[FT_OPT_MAX_VARIABLES];
    double objective;           /* as the spec names it (not negated); NaN: not defined here      */
    double constraint[FT_OPT_MAX_CONSTRAINTS]; /* the constrained values                          */
    int feasible;
} ft_opt_evaluation;

typedef struct ft_optimise_result {
    size_t n_variables, n_constraints;
    size_t n_evaluations;
    ft_opt_evaluation *history;  /* n_evaluations                                             */
    size_t best;                 /* index of the best feasible evaluation                         */
    double x[FT_OPT_MAX_VARIABLES]; /* the optimum                                               */
    double objective;
    ft_opt_stop stop;
    char algorithms[80];         /* e.g. "GN_DIRECT_L + LN_BOBYQA"                               */
    double seconds;
    ft_override *optimum;        /* the optimum as key values (variables, then ties)             */
    size_t n_optimum;
    char (*values)[40];          /* their texts (optimum[i].value points here)                    */
} ft_optimise_result;

ft_status ft_optimise(const ft_optimise_spec *spec, const ft_study_source *source,
                      ft_opt_progress_fn progress, void *progress_user,
                      ft_optimise_result *result);
void ft_optimise_result_free(ft_optimise_result *result);

/* optimise_history.csv: evaluation, phase (0 global, 1.. the local searches), the variables (by
 * key path), objective, best_objective (the best feasible so far), the constrained values
 * (constraintK_<name>), feasible (1/0); undefined values empty. */
ft_status ft_optimise_history_table(const ft_optimise_spec *spec,
                                    const ft_optimise_result *result, ft_table **table);

/* ---- calibration -------------------------------------------------------------------------- */

typedef enum ft_measured_kind {
    FT_MEASURED_RECEPTANCE = 0, /* f_hz and complex receptance (m/N)                              */
    FT_MEASURED_DECAY_RATE = 1  /* f_hz (one-third octave centres) and decay_db_per_m             */
} ft_measured_kind;

/* One measured data set, read and checked by the study loader. */
typedef struct ft_measured {
    ft_measured_kind kind;
    char file[1024];            /* as written in the study (messages, tables)                    */
    size_t n;
    double *f_hz;               /* n, strictly increasing, > 0                                    */
    ft_complex *receptance; /* receptance: n values, m/N                                      */
    double *decay_db_per_m;     /* decay rate: n values, > 0                                      */
    ft_position load_at;        /* receptance: the load (default support)                         */
    double response_offset;     /* m from the load (0: point receptance)                          */
    double weight;              /* of its residuals; 0: 1                                         */
} ft_measured;

typedef struct ft_fit_spec {
    size_t n_parameters;
    ft_opt_variable parameters[FT_OPT_MAX_VARIABLES];
    size_t n_data;
    ft_measured data[FT_FIT_MAX_DATA];
    int global;                 /* 1: a global pre-search (GN_DIRECT_L) before the local fit     */
    char algorithm[32];         /* the local method; "": LN_BOBYQA                                */
    size_t max_evaluations;     /* 0: 2000                                                        */
    double xtol_rel;            /* 0: 1e-10                                                       */
    double max_time_s;          /* 0: no limit                                                    */
} ft_fit_spec;

ft_status ft_fit_check(const ft_fit_spec *spec);

typedef struct ft_fit_result {
    size_t n_parameters;
    double x[FT_OPT_MAX_VARIABLES];         /* fitted values                                      */
    double std_error[FT_OPT_MAX_VARIABLES]; /* NaN where not determined (singular or at a bound)  */
    int at_bound[FT_OPT_MAX_VARIABLES];
    double *correlation;                    /* n_parameters^2, row-major; NaN where undetermined  */
    size_t n_residuals;
    double ssr;                             /* sum of squared (weighted) residuals                */
    double sigma;                           /* residual standard deviation sqrt(ssr / (m - p))    */
    size_t n_evaluations;
    double *history_x;                      /* n_evaluations x n_parameters                       */
    double *history_ssr;                    /* n_evaluations                                      */
    ft_opt_stop stop;
    double seconds;
    /* per data set d, the points of its residual table: measured and fitted values */
    size_t n_points[FT_FIT_MAX_DATA];
    ft_complex *fitted[FT_FIT_MAX_DATA]; /* receptance: complex; decay: real part             */
    ft_override *optimum;
    size_t n_optimum;
    char (*values)[40];
} ft_fit_result;

ft_status ft_fit(const ft_fit_spec *spec, const ft_study_source *source,
                 ft_opt_progress_fn progress, void *progress_user, ft_fit_result *result);
void ft_fit_result_free(ft_fit_result *result);

/* fit_parameters.csv (parameter,value,std_error,lower,upper,at_bound), fit_correlation.csv
 * (parameter, then one column per parameter), fit_residuals.csv (set,data,f_hz,quantity,
 * measured,fitted,residual: a receptance as its abs_m_per_n rows then its phase_deg rows, a
 * decay rate as
 * decay_db_per_m rows; residual the weighted residual of the fit: ln ratio or radians) and
 * fit_history.csv (evaluation, the parameters, ssr). */
enum {
    FT_FIT_TABLE_PARAMETERS = 0,
    FT_FIT_TABLE_CORRELATION = 1,
    FT_FIT_TABLE_RESIDUALS = 2,
    FT_FIT_TABLE_HISTORY = 3,
    FT_FIT_N_TABLES = 4
};
const char *ft_fit_table_name(int table);
ft_status ft_fit_tables(const ft_fit_spec *spec, const ft_fit_result *result,
                        ft_table *tables[FT_FIT_N_TABLES]);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
