/* floqtrack — what users see of a folder and of a run, internal interface (not installed): the
 * plot list and titles (plots.c, describe.c), report.html (html.c), run.json's provenance
 * (provenance.c), the headline figures and warnings as text (report.c), the messages to the
 * caller's message function (message.c). It reads the public types only (the study, its runs,
 * the batch options), nothing of the batch layer's internals: the batch layer includes this
 * header, never the other way round (study -> model -> analysis -> tables -> writers). */
#ifndef FT_OUTPUT_PRESENT_H
#define FT_OUTPUT_PRESENT_H

#include <stdio.h>

#include "floqtrack/batch.h"
#include "floqtrack/floqtrack.h"
#include "output/output.h"

#if defined(__GNUC__)
#define FT__BATCH_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define FT__BATCH_PRINTF(a, b)
#endif

/* A message to the caller's message function (message.c; nothing without one): say as it is
 * (an error or a warning loses its trailing newline); eprint one line escaped so that it is
 * one line and safe to print whatever it quotes (a trailing newline in fmt is the line's
 * end; ft_batch_error is its public face). Calls are serialised: workers may say things. */
void ft__say(const ft_batch_options *o, ft_batch_message_kind kind, const char *fmt, ...)
    FT__BATCH_PRINTF(3, 4);
void ft__eprint(const ft_batch_options *o, ft_batch_message_kind kind, const char *fmt, ...)
    FT__BATCH_PRINTF(3, 4);

/* What a plot title says: the resolved study of the case, what makes the case (swept values,
 * a variant's name, --set overrides), its place among n_cases (0 or 1: a single case). A
 * summary (summary = 1) says how many cases and which keys it sweeps. */
typedef struct ft__plot_ctx {
    const ft_study *study;
    const ft_study_case *sc;  /* may be NULL */
    const ft_batch_options *o;     /* may be NULL */
    size_t ci, n_cases;
    int summary;
    const char *swept;        /* a summary: the swept key paths, space-separated */
    const char *title;        /* the title where study is NULL (a merged summary) */
    const char *casedir;      /* a comparison: the folder of the variants' folders */
    const char *variants;     /* their names, space-separated                      */
} ft__plot_ctx;

/* Which plots were drawn and which failed (base names), for run.json and the report page. */
enum { FT__MAX_PLOTS = 64 };
typedef struct ft__plot_log {
    size_t n_drawn, n_failed;
    char drawn[FT__MAX_PLOTS][80];
    char failed[FT__MAX_PLOTS][80];
    int missing;              /* gnuplot was not found                              */
} ft__plot_log;

/* The track in words ("timoshenko rail 60 kg/m, sleepers 0.6 m apart, pad 120 MN/m ..."), the
 * case in words ("case 3 of 9: layout.spacing = 0.65"), and a plot title: the study's title and
 * what, then a line of the case and the track. */
void ft__describe_track(const ft_study *s, char *buf, size_t len);
void ft__describe_case(const ft__plot_ctx *x, char *buf, size_t len);
void ft__plot_title(const ft__plot_ctx *x, const char *what, char *buf, size_t len);

/* The plots of a staged folder: one per table that has a script. Returns the number of plots
 * that failed (their message is printed); gnuplot missing is a warning, said once. log may be
 * NULL. A plot that a full disk cut short adds FT__PLOTS_NO_SPACE instead (nothing printed: the
 * case then fails as an I/O error, exit 4, and its old output stays). */
#define FT__PLOTS_NO_SPACE (1 << 20)
int ft__render_case(const char *dir, const ft__plot_ctx *x, const ft_run *run, ft__plot_log *log);
/* The plots of a search (opt or fit: the one it was). */
int ft__render_search(const char *dir, const ft__plot_ctx *x, const ft_optimise_result *opt,
                      const ft_fit_result *fit, ft__plot_log *log);
int ft__render_summary(const char *dir, const ft__plot_ctx *x, int has_band, int is_compare,
                       ft__plot_log *log);

/* The warnings of a case: results that are physically doubtful (e.g. a moving constant load on
 * a track with loss factors), one line each, at most max; returns their number. */
enum { FT__WARNING_LEN = 640, FT__MAX_WARNINGS = 4 };
size_t ft__case_warnings(const ft_study *study, const ft_run *run, char (*w)[FT__WARNING_LEN],
                         size_t max);

/* The headline figures of one case: its run's, or after a search (opt or fit) the optimum and
 * the optimum's run's. */
void ft__print_case(FILE *f, const char *dir, const ft_study *study, const ft_run *run,
                    const ft_optimise_result *opt, const ft_fit_result *fit,
                    const ft_run *optimum_run);

struct json_object;

/* run.json's provenance: revision, version, date, command line, host, libraries and (plots
 * != 0) gnuplot (provenance.c). */
struct json_object *ft__provenance(const ft_batch_options *o, int plots);
/* Every file of folder dir (recursively, in name order; not its run.json): path relative to
 * dir, size, sha256. */
struct json_object *ft__files_json(const char *dir);

/* The report page dir/report.html (html.c): one self-contained page of the folder's run
 * record (run, the record as it will be written less its files list), its plots (SVG inline),
 * table previews and links; a summary's page indexes its cases (rows of index_csv, each linked
 * to its case folder's report.html where casedir, the final output folder, has it). Returns 0
 * or -1 (message in err). */
int ft__write_report_html(const char *dir, struct json_object *run, const char *title,
                          const char *index_csv, const char *casedir, char *err, size_t errlen);

#endif
