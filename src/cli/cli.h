/* floqtrack — the command-line tool, internal interface. The tool only dispatches: arguments ->
 * study plan (ft_study_plan_open) -> each case through the library's runner (ft_run_case), on
 * --jobs worker threads (and MPI ranks) -> a staged case folder, committed whole as soon as the
 * case is done -> the sweep's or comparison's summary at the end. */
#ifndef FT_CLI_CLI_H
#define FT_CLI_CLI_H

#include <pthread.h>
#include <stdio.h>

#include "floqtrack/floqtrack.h"
#include "output/output.h"

/* Exit statuses (usage text, README): 0 everything written; 1 numerical failure (of the one
 * case, or of every case of a sweep); 2 usage or study-file error, nothing written; 3 the
 * results are written but some plots failed; 4 the output could not be written (I/O error,
 * a folder refused or locked); 5 some cases of a sweep failed, the others are written. */
enum { EXIT_NUMERIC = 1, EXIT_USAGE = 2, EXIT_PLOTS = 3, EXIT_IO = 4, EXIT_CASES = 5 };

#if defined(__GNUC__)
#define FT__CLI_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define FT__CLI_PRINTF(a, b)
#endif

typedef struct cli_options {
    const char *command;
    const char *study;
    const char *outdir;
    ft_override *overrides;
    size_t n_overrides;
    int no_plot;
    int quiet;
    int jobs;             /* worker threads (0: the number of online CPUs)           */
    int resume;           /* skip the complete case folders of an unchanged study    */
    int force;            /* remove floqtrack's own stale files first                */
    const char *data_root; /* --data-root DIR: data files inside DIR only          */
    size_t shard_k, shard_n; /* --shard K/N: cases K, K+N, ... (1-based); 0/0: all    */
    const char **inputs;  /* merge: the shard folders                                */
    size_t n_inputs;
    int argc;             /* the command line as given (for run.json)                */
    char **argv;
    double max_memory;    /* --max-memory: bytes a case may need; 0: the default     */
    double max_work;      /* --max-work: operations the study may need; 0: default   */
} cli_options;

/* The default budgets (docs/estimates.md): 4 GiB for a case, whatever the machine (a study
 * checked on a laptop is refused or accepted on a cluster alike; the shipped studies need at
 * most tens of MB); the work of about an hour on one core at the measured rate. */
#define CLI_DEFAULT_MAX_MEMORY (4.0 * 1024.0 * 1024.0 * 1024.0)
#define CLI_OPS_PER_SECOND 2e9
#define CLI_DEFAULT_MAX_WORK (3600.0 * CLI_OPS_PER_SECOND)

/* check.c: --max-memory SIZE and --max-work N; check (every case built, estimated and
 * dry-run); run's budget (every case estimated and dry-run). 0 or an exit status. */
int cli_parse_size(const char *s, double *bytes);
int cli_parse_work(const char *s, double *ops);
int cli_check(const cli_options *o, const ft_study_plan *plan);
int cli_budget(const cli_options *o, const ft_study_plan *plan);
/* The memory budget of one case of a sweep just before it runs (cases outside the sample
 * cli_budget walked): 0, or EXIT_USAGE and the message at the key responsible in msg. */
int cli_case_budget(const cli_options *o, const ft_study *s, size_t ci, char *msg, size_t len);

/* Print one error line on stderr, escaped so that it is one line and safe to print whatever
 * it quotes (message.c); a trailing newline in fmt is the line's end. */
void cli_eprint(const char *fmt, ...) FT__CLI_PRINTF(1, 2);

typedef struct cli_plot_log cli_plot_log;

/* A time-domain history streamed to a temporary file while its case runs (write.c). */
typedef struct cli_stream {
    char name[64];
    FILE *file;
    size_t n_cols;   /* values a row (a two-rail history has more than the one-rail five) */
    int ok;
} cli_stream;

/* One case: the runner's results and the streams its histories went to; for a study with an
 * optimise: or fit: key the search's results, and the optimum's study and full results (written
 * to the case's optimum/ folder). */
typedef struct cli_case {
    ft_run *run;
    const ft_study *study;   /* the study the run computed (for its warnings)       */
    size_t n_streams;
    cli_stream streams[FT_STUDY_MAX_HISTORY];
    ft_optimise_result *opt;
    ft_fit_result *fit;
    size_t n_tables;
    ft_table *tables[FT_FIT_N_TABLES];
    const char *table_names[FT_FIT_N_TABLES];
    ft_study_set optimum_set;
    int has_optimum_set;
    ft_run *optimum_run;
} cli_case;

/* The stream callbacks for ft_run_options (user: the cli_case). */
extern const ft_run_stream cli_stream_ops;
void cli_case_free(cli_case *c);

/* A case with an optimise: or fit: key (optimise.c): the search, then the optimum's results.
 * set holds the one case (ft_study_plan_case). Returns 0 or an exit status; the message goes
 * to msg. */
int cli_optimise_case(const cli_options *o, const ft_study_set *set, int tty, cli_case *out,
                      char *msg, size_t msglen);
/* Stage the search's tables, optimum.yaml and its run-record section into the case folder. */
struct json_object;
int cli_stage_search(ft__stage *stage, const ft_study *study, const cli_case *c,
                     struct json_object *run, struct json_object *outputs, char *msg,
                     size_t msglen);
void cli_search_free(cli_case *c);

/* ---- a run of the tool (run.c) ----------------------------------------------------------- */

enum { CASE_PENDING, CASE_DONE, CASE_SKIPPED, CASE_FAILED, CASE_ELSEWHERE };

/* A failed case, for cases.csv and run.json. */
typedef struct cli_failure {
    size_t ci;
    char *message;
    size_t n_swept;
    char **paths, **values;
    struct cli_failure *next;
} cli_failure;

typedef struct cli_run {
    const cli_options *o;
    ft_study_plan *plan;
    size_t n_cases;
    int is_sweep, is_compare;
    ft__outdir *od;
    char set_hash[FT_OUTDIR_HASH_LEN + 1];
    int rank, n_ranks;            /* MPI; 0 and 1 without                                */
    int tty;                      /* progress lines on stderr                            */
    unsigned char *status;        /* per case: CASE_*                                    */
    ft_run **held;                /* a comparison's runs (its summary needs them all)     */
    cli_failure *failures;
    int plots_failed, io_failed, worst; /* worst: the worst exit status of a failed case */
    size_t n_done, n_failed, n_skipped, n_total;
    double t_start, t_load, t_solve;
    char title[256];              /* the study's title (the summary plot's)              */
    char swept[512];              /* the swept key paths, space-separated                */
} cli_run;

/* The folder name of case ci: "case-NNN", a variant's name, or "" (the output folder). */
void cli_case_name(const cli_run *r, size_t ci, char *buf, size_t len);

/* Run every case of r (those of this shard and rank), committing each case folder as it is
 * done; returns 0 or the worst exit status. */
int cli_run_cases(cli_run *r);

/* ---- one case's folder (write.c) --------------------------------------------------------- */

/* The result of one case on a worker. */
typedef struct cli_result {
    size_t ci;
    int rc;               /* 0 or an exit status                                        */
    int skipped;          /* --resume: the folder is complete and the study unchanged   */
    int plots_failed;
    char stage[32];       /* the staging folder in .floqtrack ("" if none)              */
    char folder[80];      /* the case's folder name ("" : the output folder itself)     */
    char *message;        /* what failed                                                */
    size_t n_swept;       /* a failed case's swept keys and values (for cases.csv)      */
    char **paths, **values;
    ft_run *held;         /* a comparison variant's run, kept for the summary           */
    char *report;         /* the headline figures, printed when the folder is committed */
    struct cli_result *next;
} cli_result;

/* Compute case ci and stage its folder: what a worker does. */
void cli_do_case(cli_run *r, size_t ci, int n_threads, ft_run_progress_fn progress,
                 void *progress_user, cli_result *res);

/* run.json's provenance: revision, version, date, command line, host, libraries and (plots
 * != 0) gnuplot (provenance.c). */
struct json_object *cli_provenance(const cli_options *o, int plots);
/* Every file of folder dir (recursively, in name order; not its run.json): path relative to
 * dir, size, sha256. */
struct json_object *cli_files_json(const char *dir);

/* The report page dir/report.html (html.c): one self-contained page of the folder's run
 * record (run, the record as it will be written less its files list), its plots (SVG inline),
 * table previews and links; a summary's page indexes its cases (rows of index_csv, each linked
 * to its case folder's report.html where casedir, the final output folder, has it). Returns 0
 * or -1 (message in err). */
int cli_write_report_html(const char *dir, struct json_object *run, const char *title,
                          const char *index_csv, const char *casedir, char *err, size_t errlen);

/* Finish a folder whose tables and plots are written (write.c): provenance, plots, timings
 * into run, the report page, then run.json with every file's size and SHA-256. */
/* streamed_cases: a sweep's case list (cli_stage_cases_csv), spliced into run.json's empty
 * "cases" array by cli_stage_summary_json (summary.c); NULL: run is written whole. */
int cli_stage_summary_json(ft__stage *stage, struct json_object *top, FILE *list, char *err,
                           size_t errlen);
int cli_finish_folder(const char *dir, struct json_object *run, FILE *streamed_cases,
                      const cli_options *o,
                      const cli_plot_log *log, const char *title, const char *index_csv,
                      const char *casedir, double t_load, double t_solve, double t0, char *err,
                      size_t errlen);

/* run.json pieces (write.c). */
struct json_object *cli_run_header(const cli_options *o);
struct json_object *cli_timings(double t_load, double t_solve, double t_write);
int cli_stage_json(ft__stage *stage, struct json_object *j, char *err, size_t errlen);
void cli_record_escape(char *dst, size_t cap, const char *s);
void cli_record_unescape(char *s);
void cli_result_free(cli_result *res);

/* The 64-bit FNV-1a hash of text as 16 hex digits. */
void cli_hash_text(const char *text, size_t len, uint64_t seed, char out[FT_OUTDIR_HASH_LEN + 1]);
uint64_t cli_hash_seed(void);

/* ---- commits and summaries (summary.c) ---------------------------------------------------- */

/* Commit the staged folder of the one case of a study into the output folder (after checking
 * what the folder holds against what this run writes). */
int cli_commit_single(cli_run *r, cli_result *res, char *err, size_t errlen);

/* Will a sweep or comparison write the top-level entry name? (ft__outdir_writes_fn, user: r) */
int cli_writes(const char *name, int is_dir, void *user);

/* cases.csv (streamed from the case records of the folders in dirfd, in case order), run.json
 * and the plots of the summary of a sweep; comparison.csv & co. from the held runs of a
 * comparison. Committed as one set. Returns 0 or an exit status. */
int cli_write_summary(cli_run *r);

/* Stage cases.csv for cases [0, n) whose status is CASE_DONE / CASE_SKIPPED (a record in
 * dirfd) or CASE_FAILED (failures); list (may be NULL) receives the run.json entry of each
 * case as text, one at a time (the entries of the "cases" array, indented and separated as in
 * run.json: memory does not grow with the number of cases). */
int cli_stage_cases_csv(ft__stage *stage, int dirfd, size_t n, const unsigned char *status,
                        const cli_failure *failures, FILE *list, int *has_band, char *err,
                        size_t errlen);
void cli_failures_free(cli_failure *f);

/* ---- plots and the terminal (plots.c, describe.c, report.c) ------------------------------ */

/* What a plot title says: the resolved study of the case, what makes the case (swept values,
 * a variant's name, --set overrides), its place among n_cases (0 or 1: a single case). A
 * summary (summary = 1) says how many cases and which keys it sweeps. */
typedef struct cli_plot_ctx {
    const ft_study *study;
    const ft_study_case *sc;  /* may be NULL */
    const cli_options *o;     /* may be NULL */
    size_t ci, n_cases;
    int summary;
    const char *swept;        /* a summary: the swept key paths, space-separated */
    const char *title;        /* the title where study is NULL (a merged summary) */
    const char *casedir;      /* a comparison: the folder of the variants' folders */
    const char *variants;     /* their names, space-separated                      */
} cli_plot_ctx;

/* Which plots were drawn and which failed (base names), for run.json and the report page. */
enum { CLI_MAX_PLOTS = 64 };
struct cli_plot_log {
    size_t n_drawn, n_failed;
    char drawn[CLI_MAX_PLOTS][80];
    char failed[CLI_MAX_PLOTS][80];
    int missing;              /* gnuplot was not found                              */
};

/* The track in words ("timoshenko rail 60 kg/m, sleepers 0.6 m apart, pad 120 MN/m ..."), the
 * case in words ("case 3 of 9: layout.spacing = 0.65"), and a plot title: the study's title and
 * what, then a line of the case and the track. */
void cli_describe_track(const ft_study *s, char *buf, size_t len);
void cli_describe_case(const cli_plot_ctx *x, char *buf, size_t len);
void cli_plot_title(const cli_plot_ctx *x, const char *what, char *buf, size_t len);

/* The plots of a staged folder: one per table that has a script. Returns the number of plots
 * that failed (their message is printed); gnuplot missing is a warning, said once. log may be
 * NULL. A plot that a full disk cut short adds CLI_PLOTS_NO_SPACE instead (nothing printed: the
 * case then fails as an I/O error, exit 4, and its old output stays). */
#define CLI_PLOTS_NO_SPACE (1 << 20)
int cli_render_case(const char *dir, const cli_plot_ctx *x, const ft_run *run, cli_plot_log *log);
int cli_render_search(const char *dir, const cli_plot_ctx *x, const cli_case *c,
                      cli_plot_log *log);
int cli_render_summary(const char *dir, const cli_plot_ctx *x, int has_band, int is_compare,
                       cli_plot_log *log);

/* The warnings of a case: results that are physically doubtful (e.g. a moving constant load on
 * a track with loss factors), one line each, at most max; returns their number. */
enum { CLI_WARNING_LEN = 640, CLI_MAX_WARNINGS = 4 };
size_t cli_case_warnings(const ft_study *study, const ft_run *run, char (*w)[CLI_WARNING_LEN],
                         size_t max);

/* The headline figures of one case. */
void cli_print_case(FILE *f, const char *dir, const ft_study *study, const cli_case *c);

/* ---- shards (merge.c) and MPI (mpi.c) ---------------------------------------------------- */

int cli_merge(const cli_options *o);

/* MPI (mpi.c; stubs without the mpi build feature). init: 1 if this process runs under mpirun
 * with more than one rank. Rank 0 hands out case numbers (serve: answer what the other ranks
 * sent: requests, reports of finished cases, goodbyes; all_done: every other rank said
 * goodbye); the others request case numbers (-1: no more) and report each finished case. */
int cli_mpi_init(int *argc, char ***argv, int *rank, int *size);
void cli_mpi_finalize(int *rc);
int cli_mpi_bcast_int(int v);
void cli_mpi_serve(cli_run *r, size_t (*next)(cli_run *r, void *u), void *u);
int cli_mpi_all_done(const cli_run *r);
long cli_mpi_request(cli_run *r);
void cli_mpi_report(cli_run *r, const cli_result *res);
void cli_mpi_bye(cli_run *r);
/* Rank 0: record a case another rank finished (sched.c). */
void cli_note_remote(cli_run *r, cli_result *res);

#endif
