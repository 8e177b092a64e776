/* floqtrack — the study runner, internal interface (include/floqtrack/run.h). */
#ifndef FT_RUN_RUN_INTERNAL_H
#define FT_RUN_RUN_INTERNAL_H

#include <json-c/json.h>

#include "floqtrack/floqtrack.h"

typedef struct ft_run_entry {
    char name[80];
    ft_table *table;             /* NULL: a streamed history */
} ft_run_entry;

struct ft_run {
    size_t n_tables, cap_tables;
    ft_run_entry *tables;
    size_t n_figures, cap_figures;
    ft_figure *figures;
    double *figure_keys;         /* order within a catalogue pattern (band frequency)  */
    struct json_object *json;    /* the analyses' run-record sections                */
    char *json_text;             /* its text, made on first request                  */
    int has_metrics;
    ft_layout_metrics metrics;   /* with ft_run_options.layout_metrics              */
};

/* Append a table (taken over: destroyed with the run, also on failure). */
ft_status ft__run_add_table(ft_run *run, const char *name, ft_table *table);

/* Append a figure named name (unit and meaning from the catalogue entry pattern); a value that
 * is not finite is not a figure and is left out. */
ft_status ft__run_add_figure(ft_run *run, const char *pattern, const char *name, double value);
/* The same for one of several figures of a pattern, ordered by key (e.g. the band frequency). */
ft_status ft__run_add_keyed_figure(ft_run *run, const char *pattern, const char *name, double key,
                                   double value);

/* The catalogue rank of a figure (its entry's index) and its key. */
size_t ft__figure_rank(const ft_figure *figure);

/* Put the figures in catalogue order (stable within a pattern). */
void ft__run_sort_figures(ft_run *run);

/* The figures of each analysis (figures.c). */
ft_status ft__figures_track(ft_run *run, const ft_cell *cell);
ft_status ft__figures_bands(ft_run *run, const ft_cell *cell, const ft_bands_result *bands);
ft_status ft__figures_receptance(ft_run *run, const ft_receptance_result *rec);
ft_status ft__figures_layout(ft_run *run, const ft_layout_metrics *metrics);
ft_status ft__figures_moving(ft_run *run, const ft_moving_analysis *moving);
/* Two rails: the pairs' figures (oscillating may be NULL). */
ft_status ft__figures_track_moving(ft_run *run, const ft_track_moving_result *constant,
                                   const ft_track_moving_result *oscillating);
ft_status ft__figures_time_domain(ft_run *run, const ft_time_domain_analysis *td);
ft_status ft__figures_crosscheck(ft_run *run, const ft_crosscheck_result *cross);

/* The band figures of one family of waves (the one-rail track, or a family of two rails):
 * names[] of the cut-on, the first stopping band (lo, hi, width) and the stopping band at the
 * pinned-pinned frequency pp (lo, hi, width). */
ft_status ft__figures_band_family(ft_run *run, const ft_band *bands, size_t n, double pp,
                                  const char *const names[7]);
/* A one-third octave band's centre as a figure name has it: 250, 1000, 31p5. */
void ft__band_label(double fc, char *buf, size_t len);

/* Two rails (run_track.c): the bands and the receptance of the two-rail cell, their tables,
 * figures and run-record sections. */
ft_status ft__run_track(ft_run *run, const ft_study *study, const ft_run_options *o);
/* The two-rail crosscheck (run_track_xc.c): crosscheck.csv per family, figures, record. */
ft_status ft__run_track_crosscheck(ft_run *run, const ft_track_cell *cell, const ft_study *study,
                                   const ft_run_options *o);
/* Two rails in the time domain (run_track_td.c): the wheelset's sweep and histories. */
ft_status ft__run_track_td(ft_run *run, const ft_track_cell *cell, const ft_study *study,
                           const ft_run_options *o);
/* The history files of a time-domain run (history.c): history_<speed>.csv for each of the
 * study's history speeds, streamed (stream set) or held as tables. Set stream, open with the
 * column names (copied), fill values (n_cols) and call row for each row of history index;
 * close streams (ok: the run succeeded) and hands the tables to the run or destroys them,
 * whatever open left (also after its failure). */
typedef struct ft__histories {
    const ft_run_stream *stream;
    size_t n, n_cols;
    char names[FT_STUDY_MAX_HISTORY][64];
    void *handle[FT_STUDY_MAX_HISTORY];     /* streamed */
    ft_table *table[FT_STUDY_MAX_HISTORY];  /* held     */
    double *values;                         /* the row  */
} ft__histories;
ft_status ft__histories_open(ft__histories *h, const ft_study_time_domain *t, size_t n_cols,
                             const char *const *cols);
int ft__histories_row(ft__histories *h, size_t index);
ft_status ft__histories_close(ft__histories *h, ft_run *run, int ok);

/* The time-domain request of a study on its cell (defs: FT_STUDY_MAX_DEFECTS) and its
 * measured profile read into prof (dryrun.c; run.c, estimate.c use them too). */
void ft__run_td_request(const ft_study *study, const ft_cell *cell, ft_time_domain_defect *defs,
                        ft_time_domain_request *rq);
ft_status ft__run_td_profile(const ft_study_time_domain *t, ft_time_domain_profile *prof,
                             ft_time_domain_request *rq, char *err, size_t errlen);
/* The estimate of a two-rail case on n_threads threads (estimate_track.c). */
ft_status ft__run_track_estimate(const ft_study *study, int n_threads, ft_estimate *estimate);
/* The two-rail time domain's run request of the study (both rails carry its rail_surface). */
void ft__run_track_td_request(const ft_study *study, ft_track_td_request *rq);

/* The run-record sections of each analysis (run_json.c). */
struct json_object *ft__json_bands(const ft_bands_result *bands);
struct json_object *ft__json_receptance(const ft_receptance_result *rec);
struct json_object *ft__json_moving(const ft_moving_analysis *moving,
                                    const ft_moving_analysis_request *request);
struct json_object *ft__json_crosscheck(const ft_crosscheck_result *cross);
struct json_object *ft__json_time_domain(const ft_time_domain_analysis *td);
struct json_object *ft__json_contact(const ft_study_time_domain *td);
struct json_object *ft__json_figures(const ft_run *run);
/* A double as its shortest exact text (0.6, not 0.59999999999999998). */
struct json_object *ft__json_number(double v);

#endif
