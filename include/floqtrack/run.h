/* floqtrack — the study runner: one case of a loaded study in, its result tables and headline
 * figures out.
 *
 *     ft_study_set set;                 (ft_study_load: parse, validate, expand sweeps)
 *     ft_run *run;
 *     if (ft_run_case(&run, &set.cases[0].study, NULL) != FT_OK)
 *         fprintf(stderr, "%s\n", ft_errmsg());
 *     const ft_figure *f = ft_run_find_figure(run, "bands.cut_on_hz");
 *     const ft_table *t = ft_run_find_table(run, "band_edges.csv");
 *     ft_run_destroy(run);
 *
 * ft_run_case builds the study's cell and runs every analysis the study names (bands,
 * receptance, moving_load, time_domain, crosscheck; and for the variants of a comparison the
 * layout metrics), in that order. It does no file I/O (a measured rail profile is read by the
 * study loader), prints nothing and never exits: everything it computes is in the ft_run.
 *
 * Tables are named by their CSV file name ("bands.csv"); each analysis defines its own (see
 * bands.h, receptance.h, moving_analysis.h, time_domain_analysis.h). Figures are named numbers
 * with a unit and one meaning everywhere ("bands.cut_on_hz"); docs/figures.md lists them all,
 * and ft_figure_catalogue gives the same list to programs. A figure that does not exist for a
 * case (no stopping band in the range, a continuous foundation without spans) is absent, never
 * NaN.
 *
 * Everything a client drives studies with is built on this call: the command-line tool, the
 * optimiser and the calibration, sweeps on many cores and machines.
 */
#ifndef FLOQTRACK_RUN_H
#define FLOQTRACK_RUN_H

#include <stddef.h>

#include "floqtrack/status.h"
#include "floqtrack/study.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* A headline figure. name: dotted, lower case, ending in its unit where it has one
 * ("receptance.peak_m_per_n"); unit: SI symbol ("Hz", "m/N", "dB/m", "m/s", "km/h", "N", "m",
 * "rad"; "1" for a pure number or a count); meaning: one line. */
typedef struct ft_figure {
    char name[64];
    const char *unit;
    const char *meaning;
    double value;
} ft_figure;

/* The catalogue of every figure the runner can produce: name patterns ("tdr.band_<f>_db_per_m"
 * stands for one figure per one-third octave band, <f> its nominal centre frequency in Hz),
 * units, meanings and the analysis that produces them. */
typedef struct ft_figure_entry {
    const char *pattern;
    const char *unit;
    const char *analysis;   /* "track", "bands", "receptance", "layout", "moving_load", ...   */
    const char *meaning;
} ft_figure_entry;

/* The catalogue, in the order figures appear in tables; *n receives its length. */
const ft_figure_entry *ft_figure_catalogue(size_t *n);

/* The history rows of a time-domain history run, streamed instead of held: open is called once
 * per history table with its file name and columns and returns a handle (NULL: failure), row
 * once per row (0: go on; anything else stops the run with FT_ERR_IO), close once per opened
 * handle, after the last row or when the run stops (ok = 0 then). */
typedef struct ft_run_stream {
    void *(*open)(void *user, const char *name, size_t n_cols, const char *const *columns);
    int (*row)(void *handle, const double *values);
    void (*close)(void *handle, int ok);
    void *user;
} ft_run_stream;

/* Progress of a long analysis: `what` ("time domain", ...), done of total steps. Called one
 * call at a time, possibly from a worker thread. */
typedef void (*ft_run_progress_fn)(const char *what, size_t done, size_t total, void *user);

typedef struct ft_run_options {
    int n_threads;               /* threads of every analysis's frequency and speed sweeps
                                    (bit-identical results whatever their number); 0: 2      */
    int layout_metrics;          /* 1: also the layout metrics (the figures layout.*, and the
                                    comparison tables of ft_run_summary_tables)               */
    const ft_run_stream *stream; /* time-domain histories: NULL holds them as tables          */
    ft_run_progress_fn progress; /* may be NULL                                               */
    void *progress_user;
} ft_run_options;

typedef struct ft_run ft_run;

/* Run one case. options may be NULL (defaults). On success *run holds the results; on failure
 * *run is NULL, the status says what kind of failure it is (FT_ERR_INVALID or
 * FT_ERR_UNSUPPORTED: the study asks for something the track cannot answer; FT_ERR_NUMERIC: a
 * solver failed; FT_ERR_NOMEM; FT_ERR_IO: a history stream refused a row) and ft_errmsg() says
 * what failed. */
ft_status ft_run_case(ft_run **run, const ft_study *study, const ft_run_options *options);
void ft_run_destroy(ft_run *run);

/* The result tables, in output order. name receives the file name ("bands.csv"). A streamed
 * history is listed with a NULL table (its rows went to the stream). */
size_t ft_run_table_count(const ft_run *run);
const ft_table *ft_run_table(const ft_run *run, size_t i, const char **name);
const ft_table *ft_run_find_table(const ft_run *run, const char *name);

/* The headline figures, in catalogue order. */
size_t ft_run_figure_count(const ft_run *run);
const ft_figure *ft_run_figure(const ft_run *run, size_t i);
const ft_figure *ft_run_find_figure(const ft_run *run, const char *name);

/* Where figure i goes among the columns of a summary table (cases.csv orders them so): its
 * catalogue rank and its key within a pattern (e.g. the band frequency). For programs that
 * build such tables themselves, case by case (the command-line tool's streamed sweeps). */
void ft_run_figure_order(const ft_run *run, size_t i, size_t *rank, double *key);

/* What the analyses report beyond their tables, for the run record: a JSON object text with a
 * member per analysis ("bands", "receptance", "moving_load", "crosscheck", "time_domain",
 * "time_domain_contact") and "figures" (name, unit, value). Owned by the run. */
const char *ft_run_json(const ft_run *run);

/* The tables of a whole sweep or comparison, built from its cases' figures: for a sweep
 * cases.csv (case, the swept key paths, then every figure any case has, empty where a case
 * does not have it); for a comparison comparison.csv (variant, changes, then the figures) and,
 * from the layout metrics, comparison_receptance.csv (variant,f_hz,load_at,abs_m_per_n) and
 * comparison_decay.csv (variant,f_hz,decay_db_per_m). runs[i] belongs to set->cases[i]. names
 * and tables receive at most 3 entries; *n their number. The caller destroys the tables. */
ft_status ft_run_summary_tables(const ft_study_set *set, ft_run *const *runs, size_t *n,
                                const char **names, ft_table **tables);

/* What one analysis of a case needs, estimated from the study before anything is allocated
 * (docs/estimates.md): the memory its plans, results and tables hold, its work in
 * floating-point operations, and the key paths responsible for the largest factor of each
 * (e.g. "analyses.receptance.f_max", "rail.I", "layout"). */
typedef struct ft_estimate_item {
    char analysis[32];        /* "bands", "receptance", "moving_load", "time_domain", ...    */
    double memory_bytes;
    double work_ops;
    char memory_key[128];
    char work_key[128];
} ft_estimate_item;

#define FT_ESTIMATE_MAX_ITEMS 8
/* What the process holds besides the analyses (libraries, the study): measured, about 8 MB. */
#define FT_ESTIMATE_BASE_BYTES 8e6

/* A case's estimate: its analyses, the memory of all of them together (the tables of one stay
 * while the next runs) and the base, their total work, and the keys of the largest item. */
typedef struct ft_estimate {
    size_t n_items;
    ft_estimate_item items[FT_ESTIMATE_MAX_ITEMS];
    double memory_bytes;
    double work_ops;
    char memory_key[128];
    char work_key[128];
} ft_estimate;

/* Estimate the case study (no allocation beyond its cell): FT_OK, or FT_ERR_INVALID when a
 * plan of it would be refused (its message, starting with the key path, in ft_errmsg()), or
 * FT_ERR_NOMEM. */
ft_status ft_run_estimate(const ft_study *study, ft_estimate *estimate);
/* The same for a case run with ft_run_options.n_threads = n_threads (0: the default, 2): each
 * thread of a sweep holds its own solver (a Floquet object, the receptance's plans, the
 * periodic moving-load plan, a time-domain run's factor). ft_run_estimate is this with 0. */
ft_status ft_run_estimate_threads(const ft_study *study, int n_threads, ft_estimate *estimate);

/* The dry run of a case: every plan ft_run_case would make (bands, the receptance's per load,
 * the periodic moving load's request, the time domain's finite track with its measured
 * profile read), made and destroyed without sweeping. FT_OK, or what ft_run_case would fail
 * with as bad input (FT_ERR_INVALID / FT_ERR_UNSUPPORTED; ft_errmsg() starts with the key path,
 * the analysis's section when the plan names none) or FT_ERR_NOMEM. Make the estimate first:
 * the plans allocate what it estimates. */
ft_status ft_run_check(const ft_study *study);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
