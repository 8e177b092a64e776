/* floqtrack — the command-line tool, internal interface. The tool only dispatches: arguments ->
 * study (ft_study_load) -> each case through the library's runner (ft_run_case) -> staged files
 * -> commit -> plots. */
#ifndef FT_CLI_CLI_H
#define FT_CLI_CLI_H

#include <stdio.h>

#include "floqtrack/floqtrack.h"
#include "output/output.h"

enum { EXIT_NUMERIC = 1, EXIT_USAGE = 2 };

typedef struct cli_options {
    const char *command;
    const char *study;
    const char *outdir;
    ft_override *overrides;
    size_t n_overrides;
    int no_plot;
    int quiet;
} cli_options;

/* A time-domain history streamed to a temporary file while its case runs (write.c). */
typedef struct cli_stream {
    char name[64];
    FILE *file;
    int ok;
} cli_stream;

/* One case: the runner's results and the streams its histories went to; for a study with an
 * optimise: or fit: key the search's results, and the optimum's study and full results (written
 * to the case's optimum/ folder). */
typedef struct cli_case {
    ft_run *run;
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
 * Returns 0 or an exit status (the message is printed). */
int cli_optimise_case(const cli_options *o, const ft_study_set *set, size_t c, cli_case *out);
/* Stage the search's tables, optimum.yaml and its run-record section into the case folder. */
struct json_object;
int cli_stage_search(ft_stage *stage, const ft_study *study, const cli_case *c,
                     struct json_object *run, struct json_object *outputs);
void cli_search_free(cli_case *c);

/* Stage and commit every case folder and the sweep or comparison summary, then draw the plots
 * and print the headline figures. Returns 0 or an exit status (the message is printed). */
int cli_write_all(const cli_options *o, const ft_study_set *set, cli_case *cases, double t_load,
                  double t_solve);

/* The plots of a committed folder (report.c): one per table that has a script. */
void cli_render_case(const char *dir, const char *title, const ft_run *run);
void cli_render_search(const char *dir, const ft_study *study, const cli_case *c);
void cli_render_summary(const char *dir, const ft_study_set *set);

/* The headline figures of one case on stdout (report.c). */
void cli_print_case(const char *dir, const ft_study *study, const cli_case *c);

#endif
