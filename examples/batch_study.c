/* floqtrack example: a whole study into an output folder through the library alone, as
 * `floqtrack run STUDY -o OUTDIR --no-plot` writes it (tables, run.json, report.html, a sweep's
 * case folders and cases.csv, a comparison's comparison.csv).
 *
 *   cc batch_study.c $(pkg-config --cflags --libs floqtrack) -o batch_study
 *   ./batch_study studies/sweep-pads.yaml out/sweep
 *
 * Uses the public API only (floqtrack/batch.h). Errors and warnings go to stderr, the cases'
 * headline figures to stdout. Exit status: ft_batch_run's outcome (0: everything written).
 */
#include <floqtrack/floqtrack.h>

#include <stdio.h>

static void say(ft_batch_message_kind kind, const char *text, void *user)
{
    (void)user;
    if (kind == FT_BATCH_MSG_REPORT || kind == FT_BATCH_MSG_INFO)
        fputs(text, stdout);
    else if (kind != FT_BATCH_MSG_PROGRESS)
        fprintf(stderr, "%s\n", text);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: batch_study STUDY OUTDIR\n");
        return 2;
    }
    ft_batch_options o;
    ft_batch_options_defaults(&o);
    o.study = argv[1];
    o.outdir = argv[2];
    o.no_plot = 1;
    o.message = say;
    return ft_batch_run(&o);
}
