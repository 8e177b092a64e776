/* floqtrack — the batch layer (include/floqtrack/batch.h), internal interface: study plan
 * (ft_study_plan_open) -> each case through the library's runner (ft_run_case), on --jobs
 * worker threads (and MPI ranks) -> a staged case folder, committed whole as soon as the case
 * is done -> the sweep's or comparison's summary at the end. */
#ifndef FT_BATCH_BATCH_H
#define FT_BATCH_BATCH_H

#include <pthread.h>
#include <stdio.h>

#include "floqtrack/batch.h"
#include "floqtrack/floqtrack.h"
#include "output/output.h"
#include "output/present.h"

/* The default budgets (docs/estimates.md): 4 GiB for a case, whatever the machine (a study
 * checked on a laptop is refused or accepted on a cluster alike; the shipped studies need at
 * most tens of MB); the work of about an hour on one core at the measured rate. */
#define FT__BATCH_DEFAULT_MAX_MEMORY (4.0 * 1024.0 * 1024.0 * 1024.0)
#define FT__OPS_PER_SECOND 2e9
#define FT__BATCH_DEFAULT_MAX_WORK (3600.0 * FT__OPS_PER_SECOND)

/* check.c: check (every case built, estimated and dry-run; a sweep of more than
 * FT_STUDY_PLAN_ALL cases on a sample); run's budget (the same cases estimated and dry-run).
 * 0 or an exit status. */
int ft__batch_check_plan(const ft_batch_options *o, const ft_study_plan *plan);
int ft__batch_budget(const ft_batch_options *o, const ft_study_plan *plan);
/* The memory budget of one case of a sweep just before it runs (cases outside the sample
 * ft__batch_budget walked): 0, or EXIT_USAGE and the message at the key responsible in msg. */
int ft__batch_case_budget(const ft_batch_options *o, const ft_study *s, size_t ci, char *msg,
                          size_t len);

/* A time-domain history streamed to a temporary file while its case runs (write.c). */
typedef struct ft__stream {
    char name[64];
    FILE *file;
    size_t n_cols;   /* values a row (a two-rail history has more than the one-rail five) */
    int ok;
} ft__stream;

/* One case: the runner's results and the streams its histories went to; for a study with an
 * optimise: or fit: key the search's results, and the optimum's study and full results (written
 * to the case's optimum/ folder). */
typedef struct ft__case {
    ft_run *run;
    const ft_study *study;   /* the study the run computed (for its warnings)       */
    size_t n_streams;
    ft__stream streams[FT_STUDY_MAX_HISTORY];
    ft_optimise_result *opt;
    ft_fit_result *fit;
    size_t n_tables;
    ft_table *tables[FT_FIT_N_TABLES];
    const char *table_names[FT_FIT_N_TABLES];
    ft_study_set optimum_set;
    int has_optimum_set;
    ft_run *optimum_run;
} ft__case;

/* The stream callbacks for ft_run_options (user: the ft__case). */
extern const ft_run_stream ft__stream_ops;
void ft__case_free(ft__case *c);

/* A case with an optimise: or fit: key (optimise.c): the search, then the optimum's results.
 * set holds the one case (ft_study_plan_case). Returns 0 or an exit status; the message goes
 * to msg. */
int ft__optimise_case(const ft_batch_options *o, const ft_study_set *set, int tty, ft__case *out,
                      char *msg, size_t msglen);
/* Stage the search's tables, optimum.yaml and its run-record section into the case folder. */
struct json_object;
int ft__stage_search(ft__stage *stage, const ft_study *study, const ft__case *c,
                     struct json_object *run, struct json_object *outputs, char *msg,
                     size_t msglen);
void ft__search_free(ft__case *c);

/* ---- a run of the tool (run.c) ----------------------------------------------------------- */

enum { CASE_PENDING, CASE_DONE, CASE_SKIPPED, CASE_FAILED, CASE_ELSEWHERE };

/* A failed case, for cases.csv and run.json. */
typedef struct ft__case_failure {
    size_t ci;
    char *message;
    size_t n_swept;
    char **paths, **values;
    struct ft__case_failure *next;
} ft__case_failure;

typedef struct ft__batch {
    const ft_batch_options *o;
    ft_study_plan *plan;
    size_t n_cases;
    int is_sweep, is_compare;
    ft__outdir *od;
    char set_hash[FT_OUTDIR_HASH_LEN + 1];
    int rank, n_ranks;            /* MPI; 0 and 1 without                                */
    int tty;                      /* progress lines on stderr                            */
    unsigned char *status;        /* per case: CASE_*                                    */
    ft_run **held;                /* a comparison's runs (its summary needs them all)     */
    ft__case_failure *failures;
    int plots_failed, io_failed, worst; /* worst: the worst exit status of a failed case */
    size_t n_done, n_failed, n_skipped, n_total;
    double t_start, t_load, t_solve;
    FILE *spool;                  /* a sweep's case records (rank 0, may be NULL): sched.c */
    char title[256];              /* the study's title (the summary plot's)              */
    char swept[512];              /* the swept key paths, space-separated                */
} ft__batch;

/* The folder name of case ci: "case-NNN", a variant's name, or "" (the output folder). */
void ft__case_name(const ft__batch *r, size_t ci, char *buf, size_t len);

/* Run every case of r (those of this shard and rank), committing each case folder as it is
 * done; returns 0 or the worst exit status. */
int ft__batch_run_cases(ft__batch *r);

/* ---- one case's folder (write.c) --------------------------------------------------------- */

/* The result of one case on a worker. */
typedef struct ft__case_result {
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
    char *record;         /* a sweep's: the text of its case record (for the spool)      */
    size_t record_len;
    struct ft__case_result *next;
} ft__case_result;

/* Compute case ci and stage its folder: what a worker does. */
void ft__do_case(ft__batch *r, size_t ci, int n_threads, ft_run_progress_fn progress,
                 void *progress_user, ft__case_result *res);

/* Finish a folder whose tables and plots are written (write.c): provenance, plots, timings
 * into run, the report page, then run.json with every file's size and SHA-256. */
/* streamed_cases: a sweep's case list (ft__stage_cases_csv), spliced into run.json's empty
 * "cases" array by ft__stage_summary_json (summary.c); NULL: run is written whole. */
int ft__stage_summary_json(ft__stage *stage, struct json_object *top, FILE *list, char *err,
                           size_t errlen);
int ft__finish_folder(const char *dir, struct json_object *run, FILE *streamed_cases,
                      const ft_batch_options *o,
                      const ft__plot_log *log, const char *title, const char *index_csv,
                      const char *casedir, double t_load, double t_solve, double t0, char *err,
                      size_t errlen);

/* run.json pieces (write.c). */
struct json_object *ft__run_header(const ft_batch_options *o);
struct json_object *ft__timings(double t_load, double t_solve, double t_write);
int ft__stage_json(ft__stage *stage, struct json_object *j, char *err, size_t errlen);
void ft__record_escape(char *dst, size_t cap, const char *s);
void ft__record_unescape(char *s);
void ft__case_result_free(ft__case_result *res);

/* The 64-bit FNV-1a hash of text as 16 hex digits. */
void ft__hash_text(const char *text, size_t len, uint64_t seed, char out[FT_OUTDIR_HASH_LEN + 1]);
uint64_t ft__hash_seed(void);

/* ---- commits and summaries (summary.c) ---------------------------------------------------- */

/* Commit the staged folder of the one case of a study into the output folder (after checking
 * what the folder holds against what this run writes). */
int ft__commit_single(ft__batch *r, ft__case_result *res, char *err, size_t errlen);

/* Will a sweep or comparison write the top-level entry name? (ft__outdir_writes_fn, user: r) */
int ft__writes(const char *name, int is_dir, void *user);

/* cases.csv (streamed from the case records of the folders in dirfd, in case order), run.json
 * and the plots of the summary of a sweep; comparison.csv & co. from the held runs of a
 * comparison. Committed as one set. Returns 0 or an exit status. */
int ft__write_summary(ft__batch *r);

/* Stage cases.csv for cases [0, n) whose status is CASE_DONE / CASE_SKIPPED (a record in
 * spool, sched.c, or in dirfd) or CASE_FAILED (failures); list (may be NULL) receives the run.json entry of each
 * case as text, one at a time (the entries of the "cases" array, indented and separated as in
 * run.json: memory does not grow with the number of cases). */
int ft__stage_cases_csv(ft__stage *stage, int dirfd, size_t n, const unsigned char *status,
                        const ft__case_failure *failures, FILE *spool, FILE *list,
                        int *has_band, char *err, size_t errlen);
void ft__case_failures_free(ft__case_failure *f);

/* ---- shards (merge.c) and MPI (mpi.c) ---------------------------------------------------- */


/* MPI (mpi.c; stubs without the mpi build feature). init: 1 if this process runs under mpirun
 * with more than one rank. Rank 0 hands out case numbers (serve: answer what the other ranks
 * sent: requests, reports of finished cases, goodbyes; all_done: every other rank said
 * goodbye); the others request case numbers (-1: no more) and report each finished case. */
/* This process's rank and the number of ranks (0 and 1 without MPI). */
void ft__mpi_rank(int *rank, int *size);
int ft__mpi_bcast_int(int v);
void ft__mpi_serve(ft__batch *r, size_t (*next)(ft__batch *r, void *u), void *u);
int ft__mpi_all_done(const ft__batch *r);
long ft__mpi_request(ft__batch *r);
void ft__mpi_report(ft__batch *r, const ft__case_result *res);
void ft__mpi_bye(ft__batch *r);
/* Rank 0: record a case another rank finished (sched.c). */
void ft__note_remote(ft__batch *r, ft__case_result *res);

#endif
