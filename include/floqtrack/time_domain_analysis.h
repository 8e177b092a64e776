/* floqtrack — the time-domain analysis of a study: the contact force against speed, time
 * histories at chosen speeds, and ballast settlement with the sweep again over the settled
 * track (docs/theory-time-domain.md).
 *
 * ft_time_domain_analyse builds the plan of the request, runs every speed (on n_threads
 * threads), then the history runs, and with settlement: a run at the settling speed records
 * each sleeper's peak ballast force, Hettler's law gives its settlement after n cycles, the
 * uneven part becomes hanging-sleeper gaps (of the sleepers the wheel passes inside the result
 * window, where every sleeper saw the full load) and the sweep runs again over the settled
 * track.
 */
#ifndef FLOQTRACK_TIME_DOMAIN_ANALYSIS_H
#define FLOQTRACK_TIME_DOMAIN_ANALYSIS_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/receptance.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"
#include "floqtrack/time_domain.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* The history rows of history run `index` (0-based, in request order). Return 0 to go on;
 * anything else stops the analysis with FT_ERR_IO. */
typedef int (*ft_time_domain_history_sink)(size_t index, const ft_time_domain_history_row *row,
                                           void *user);

/* Progress of a speed sweep: `what` ("time domain", "time domain, settled track"), done of total
 * speeds. One call at a time. */
typedef void (*ft_time_domain_sweep_progress)(const char *what, size_t done, size_t total,
                                              void *user);

typedef struct ft_time_domain_analysis_request {
    ft_time_domain_request run;    /* the plan: speeds, vehicle, surface, mesh, defects       */
    size_t n_history;
    const double *history_speeds;  /* in the unit of run.speeds: one history run each          */
    ft_time_domain_history_sink history;  /* receives the history rows (may be NULL: none)     */
    void *history_user;
    int settlement;                /* 1: settle the ballast (Hettler) and run the sweep again */
    double settlement_cycles;      /* N, load cycles                                           */
    double settlement_speed;       /* in the unit of run.speeds                                */
    int n_threads;                 /* threads of the speed sweeps; 0: 2                        */
    ft_time_domain_sweep_progress progress; /* may be NULL                                     */
    void *progress_user;
} ft_time_domain_analysis_request;

/* Results, owned by the caller, freed by ft_time_domain_analysis_free. */
typedef struct ft_time_domain_analysis {
    ft_time_domain_speeds speeds;         /* the request's speeds (for the table's speed column) */
    size_t n_speeds;
    ft_time_domain_summary *summary;      /* n_speeds                                        */
    ft_time_domain_summary *settled;      /* n_speeds over the settled track; NULL without     */
    size_t n_supports;                    /* settlement: the supports of the finite track      */
    double *support_x_m, *max_ballast_force_n, *settlement_m, *gap_m;
    ft_time_domain_plan_info plan;        /* what the plan built                               */
} ft_time_domain_analysis;

/* The study's defects (receptance.h: ft_defect, by sleeper number) as time-domain defects at the
 * sleepers' track positions: out[i] for defects[i]. */
void ft_time_domain_defects_from_cell(const ft_cell *cell, const ft_defect *defects, size_t n,
                                      ft_time_domain_defect *out);

/* Run the analysis. FT_ERR_INVALID / FT_ERR_UNSUPPORTED for a request the track cannot run,
 * FT_ERR_NUMERIC, FT_ERR_NOMEM, FT_ERR_IO (a history sink refused a row); the message is in
 * ft_errmsg(). On failure *result is left empty. */
ft_status ft_time_domain_analyse(const ft_cell *cell,
                                 const ft_time_domain_analysis_request *request,
                                 ft_time_domain_analysis *result);
void ft_time_domain_analysis_free(ft_time_domain_analysis *result);

/* The history table's columns: t_s,x_m,contact_n,w_rail_m,w_wheel_m. */
enum { FT_TIME_DOMAIN_HISTORY_COLUMNS = 5 };
const char *ft_time_domain_history_column(int column);

/* The analysis's result tables, in output order; ft_time_domain_table_name gives each file
 * name. contact_vs_speed.csv (speed_kmh,f_min_n,f_max_n,f_mean_n,f_static_n,contact_lost; the
 * speed as the study wrote it), contact_vs_speed_settled.csv (the same over the settled track)
 * and settlement.csv (x_m,max_ballast_force_n,settlement_m,gap_m), both NULL without
 * settlement. The caller destroys the tables; on failure all are NULL. */
enum {
    FT_TIME_DOMAIN_TABLE_CONTACT = 0,
    FT_TIME_DOMAIN_TABLE_CONTACT_SETTLED = 1,
    FT_TIME_DOMAIN_TABLE_SETTLEMENT = 2,
    FT_TIME_DOMAIN_N_TABLES = 3
};
const char *ft_time_domain_table_name(int table);
ft_status ft_time_domain_analysis_tables(const ft_time_domain_analysis *result,
                                         ft_table *tables[FT_TIME_DOMAIN_N_TABLES]);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
