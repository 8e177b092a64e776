/* floqtrack — a whole study into an output folder: every case through the runner (run.h), its
 * tables, plots, report page and run.json staged in a temporary folder and committed whole when
 * the case is done; a sweep's cases.csv, a comparison's comparison.csv and their summary pages;
 * --resume, --force and shards; MPI ranks when the library is built with MPI.
 *
 *     ft_batch_options o;
 *     ft_batch_options_defaults(&o);
 *     o.study = "studies/classic.yaml";
 *     o.outdir = "out/classic";
 *     const int outcome = ft_batch_run(&o);     (0: everything written; see ft_batch_outcome)
 *
 * This is what `floqtrack run`, `check` and `merge` do; the tool only parses its arguments.
 * The library prints nothing and never exits: what a run has to say (errors, warnings, a
 * case's headline figures, the progress line, check's description of each case) goes to the
 * caller's message function, one message a call; without one it is dropped.
 */
#ifndef FLOQTRACK_BATCH_H
#define FLOQTRACK_BATCH_H

#include <stddef.h>

#include "floqtrack/status.h"
#include "floqtrack/study.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* What a batch run ended with (the command-line tool's exit statuses): 0 everything written;
 * a numerical failure (of the one case, or of every case of a sweep); bad input (usage or study
 * file), nothing written; the results written but some plots failed; the output could not be
 * written (an I/O error, a folder refused or locked); some cases of a sweep failed, the others
 * are written. A batch has partial outcomes, so it returns one of these rather than an
 * ft_status; the message of a failure went to the message function. */
typedef enum ft_batch_outcome { /* 0 to 5, in this order */
    FT_BATCH_OK, FT_BATCH_NUMERIC, FT_BATCH_USAGE, FT_BATCH_PLOTS, FT_BATCH_IO, FT_BATCH_CASES
} ft_batch_outcome;

/* The kinds of message a batch run hands to its caller. ERROR and WARNING are one line each,
 * escaped (no control characters: safe to print), without the newline. REPORT is a case's
 * headline figures, several lines each ending in a newline (the tool prints them on stdout).
 * PROGRESS is the progress line as a terminal shows it (it starts with a carriage return;
 * sent only where progress is set). INFO is what check says of a study, a line each, with
 * its newline. */
typedef enum ft_batch_message_kind {
    FT_BATCH_MSG_ERROR, FT_BATCH_MSG_WARNING, FT_BATCH_MSG_REPORT, FT_BATCH_MSG_PROGRESS,
    FT_BATCH_MSG_INFO
} ft_batch_message_kind;

/* Called from the thread that calls ft_batch_run (never from a worker thread). */
typedef void (*ft_batch_message_fn)(ft_batch_message_kind kind, const char *text, void *user);

typedef struct ft_batch_options {
    const char *study;          /* the study file                                          */
    const char *outdir;         /* the output folder (run; merge: the merged folder)       */
    const ft_override *overrides; /* --set key.path=value, applied in order                */
    size_t n_overrides;
    int no_plot;                /* no plots                                                */
    int quiet;                  /* no reports, no progress, no description (check)         */
    int progress;               /* send the progress line (a terminal)                     */
    int jobs;                   /* worker threads (0: the number of online CPUs)           */
    int resume;                 /* skip the complete case folders of an unchanged study    */
    int force;                  /* remove floqtrack's own stale files first                */
    size_t shard_k, shard_n;    /* cases K, K+N, ... (1-based); 0/0: all                   */
    const char *const *inputs;  /* merge: the shard folders                                */
    size_t n_inputs;
    int argc;                   /* the command line as given (for run.json; may be 0)      */
    char *const *argv;
    double max_memory;          /* bytes a case may need; 0: the default (4 GiB)           */
    double max_work;            /* operations the study may need; 0: the default (7.2e12)  */
    ft_batch_message_fn message; /* may be NULL: messages dropped                          */
    void *user;                 /* handed to message                                       */
} ft_batch_options;

/* An error line of the caller's own (a command-line tool's usage errors) to o->message, escaped
 * as the library's messages are: one line whatever it quotes (control characters and bytes that
 * are not UTF-8 written as \n, \t, \xHH, ...; a trailing newline in fmt is the line's end).
 * Nothing without o or o->message. */
void ft_batch_error(const ft_batch_options *o, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Everything 0 / NULL: all cases, the default budgets, every online CPU, plots drawn. */
void ft_batch_options_defaults(ft_batch_options *o);

/* Load o->study (with o->overrides), check it against the budgets (every case estimated and
 * dry-run), and write every case of it into o->outdir. Returns an ft_batch_outcome. Under
 * MPI (after ft_batch_mpi_init), every rank calls it: rank 0 hands out the cases. */
int ft_batch_run(const ft_batch_options *o);

/* floqtrack check: load o->study, build every case's plans (not run them), estimate their
 * memory and work against the budgets; describe each case (INFO messages) unless o->quiet.
 * Writes nothing. Returns 0 or FT_BATCH_USAGE (FT_BATCH_NUMERIC: out of memory). */
int ft_batch_check(const ft_batch_options *o);

/* floqtrack merge: move the case folders of the shard folders o->inputs of one sweep into
 * o->outdir (same file system) and write the sweep's summary. */
int ft_batch_merge(const ft_batch_options *o);

/* MPI (in floqtrack-mpi, which compiles src/batch/mpi.c on MPI; in the library itself these
 * do nothing and a run has one rank, so that it links no MPI): init
 * starts MPI when the process runs under a launcher (mpirun) and returns 1 if there are more
 * ranks than one (*rank, *size set); finalize ends it (*rc: the outcome of every rank, the
 * worst). */
int ft_batch_mpi_init(int *argc, char ***argv, int *rank, int *size);
void ft_batch_mpi_finalize(int *rc);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
