/* floqtrack — the command-line tool.
 *
 *   floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]
 *   floqtrack check STUDY [--set key.path=value]...
 *   floqtrack figures
 *
 * Every case is computed by the library's runner before the first file is created, so a study or
 * numerical error leaves nothing behind. Exit status: 0 success, 1 numerical or I/O failure, 2
 * usage or study-file error.
 */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "util/util.h"

static void usage(FILE *f)
{
    fputs("usage: floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]\n"
          "       floqtrack check STUDY [--set key.path=value]...\n"
          "       floqtrack figures\n"
          "       floqtrack --version\n"
          "\n"
          "run      computes every analysis of the study and writes its tables (CSV), run.json\n"
          "         and plots into OUTDIR (a sweep writes OUTDIR/case-NNN/ and OUTDIR/cases.csv)\n"
          "check    validates the study and prints what it describes, writes nothing\n"
          "figures  lists every headline figure (name, unit, analysis, meaning) as a Markdown table\n"
          "\n"
          "--set key.path=value  override a study key (value in YAML), e.g. --set layout.spacing=0.65\n"
          "--no-plot             do not render plots (batch runs)\n"
          "--quiet               print nothing but errors\n"
          "exit status: 0 ok, 1 numerical or I/O failure, 2 usage or study-file error\n",
          f);
}

static int parse_args(int argc, char **argv, cli_options *o)
{
    memset(o, 0, sizeof *o);
    o->command = argv[1];
    o->overrides = calloc((size_t)argc, sizeof *o->overrides);
    if (!o->overrides)
        return -1;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (++i >= argc) {
                fprintf(stderr, "floqtrack: %s needs a folder\n", a);
                return -1;
            }
            o->outdir = argv[i];
        } else if (!strcmp(a, "--set")) {
            if (++i >= argc || !strchr(argv[i], '=')) {
                fprintf(stderr, "floqtrack: --set needs key.path=value\n");
                return -1;
            }
            char *eq = strchr(argv[i], '=');
            *eq = '\0';
            o->overrides[o->n_overrides].path = argv[i];
            o->overrides[o->n_overrides].value = eq + 1;
            o->n_overrides++;
        } else if (!strcmp(a, "--no-plot")) {
            o->no_plot = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            o->quiet = 1;
        } else if (a[0] == '-') {
            fprintf(stderr, "floqtrack: unknown option %s\n", a);
            return -1;
        } else if (!o->study) {
            o->study = a;
        } else {
            fprintf(stderr, "floqtrack: unexpected argument %s\n", a);
            return -1;
        }
    }
    if (!o->study) {
        fprintf(stderr, "floqtrack: %s needs a study file\n", o->command);
        return -1;
    }
    if (!strcmp(o->command, "run") && !o->outdir) {
        fprintf(stderr, "floqtrack: run needs an output folder (-o OUTDIR)\n");
        return -1;
    }
    return 0;
}

/* Input trouble is the user's (2), everything else numerical or I/O (1). */
static int exit_status(ft_status st)
{
    return st == FT_ERR_INVALID || st == FT_ERR_UNSUPPORTED || st == FT_ERR_STUDY ? EXIT_USAGE
                                                                                 : EXIT_NUMERIC;
}

/* A progress line on a terminal (stderr) for the long analyses; off with --quiet or when stderr
 * is not a terminal. */
static void progress(const char *what, size_t done, size_t total, void *user)
{
    (void)user;
    char bar[31];
    const size_t w = 30, k = total ? done * w / total : w;
    for (size_t i = 0; i < w; i++)
        bar[i] = i < k ? '#' : '.';
    bar[w] = '\0';
    fprintf(stderr, "\r%s: [%s] %zu/%zu speeds%s", what, bar, done, total,
            done == total ? "\n" : "");
    fflush(stderr);
}

/* What the cell of a two-rail case is (the loader built it once; a loaded study builds). */
static int check_track(const cli_options *o, const ft_study *s)
{
    char err[512];
    ft_track_cell cell;
    if (ft_study_build_track_cell(s, &cell, err, sizeof err) != FT_OK) {
        fprintf(stderr, "%s: %s\n", o->study, err);
        return EXIT_USAGE;
    }
    if (!o->quiet)
        printf("two rails, gauge %.6g m, %s layout, period %.6g m, %zu %s sleeper%s (%s)\n",
               cell.gauge, ft_layout_kind_name(s->layout.kind), cell.period, cell.n_sleepers,
               ft_sleeper_model_name(s->track.sleeper.model), cell.n_sleepers == 1 ? "" : "s",
               ft_track_cell_symmetric(&cell) ? "symmetric: in-phase and out-of-phase families"
                                              : "asymmetric: the waves do not split");
    ft_track_cell_free(&cell);
    return 0;
}

static int command_check(const cli_options *o, const ft_study_set *set)
{
    for (size_t c = 0; c < set->n_cases; c++) {
        char err[512];
        ft_cell cell;
        const ft_study *s = &set->cases[c].study;
        if (!o->quiet && set->is_compare)
            printf("variant %s: ", set->cases[c].name);
        else if (!o->quiet)
            printf("case %zu: %s: ", c + 1, s->title);
        if (s->rails == 2) {
            const int rc = check_track(o, s);
            if (rc != 0)
                return rc;
            continue;
        }
        if (ft_study_build_cell(s, &cell, err, sizeof err) != FT_OK) {
            fprintf(stderr, "%s: %s\n", o->study, err);
            return EXIT_USAGE;
        }
        if (!o->quiet)
            printf("%s layout, period %.6g m, %zu support bod%s\n",
                   ft_layout_kind_name(s->layout.kind), cell.period, cell.n_bodies,
                   cell.n_bodies == 1 ? "y" : "ies");
        ft_cell_free(&cell);
    }
    if (!o->quiet)
        printf("%s: ok\n", o->study);
    return 0;
}

static int command_run(const cli_options *o, const ft_study_set *set, double t_load)
{
    cli_case *cases = calloc(set->n_cases ? set->n_cases : 1, sizeof *cases);
    if (!cases)
        return EXIT_NUMERIC;
    int rc = 0;
    const double t1 = ft__now_seconds();
    for (size_t c = 0; c < set->n_cases && rc == 0; c++) {
        ft_run_stream stream = cli_stream_ops;
        stream.user = &cases[c];
        const ft_run_options opts = {
            .layout_metrics = set->is_compare, .stream = &stream,
            .progress = !o->quiet && isatty(STDERR_FILENO) ? progress : NULL};
        const ft_study *study = &set->cases[c].study;
        if (study->optimise || study->fit) {
            rc = cli_optimise_case(o, set, c, &cases[c]);
            continue;
        }
        const ft_status st = ft_run_case(&cases[c].run, study, &opts);
        if (st != FT_OK) {
            if (set->is_compare)
                fprintf(stderr, "%s: variant %s: %s\n", o->study, set->cases[c].name, ft_errmsg());
            else if (set->is_sweep)
                fprintf(stderr, "%s: case %zu: %s\n", o->study, c + 1, ft_errmsg());
            else
                fprintf(stderr, "%s: %s\n", o->study, ft_errmsg());
            rc = exit_status(st);
        }
    }
    if (rc == 0)
        rc = cli_write_all(o, set, cases, t_load, ft__now_seconds() - t1);
    for (size_t c = 0; c < set->n_cases; c++)
        cli_case_free(&cases[c]);
    free(cases);
    return rc;
}

static int command_figures(void)
{
    size_t n;
    const ft_figure_entry *e = ft_figure_catalogue(&n);
    /* a Markdown table: docs/figures.md holds exactly this (tests/cli/figures_doc.sh) */
    printf("| figure | unit | analysis | meaning |\n| --- | --- | --- | --- |\n");
    for (size_t i = 0; i < n; i++)
        printf("| `%s` | %s | %s | %s |\n", e[i].pattern, e[i].unit, e[i].analysis, e[i].meaning);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version")) {
        printf("floqtrack %s\n", ft_version());
        return 0;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "figures"))
        return command_figures();
    if (strcmp(argv[1], "run") != 0 && strcmp(argv[1], "check") != 0) {
        fprintf(stderr, "floqtrack: unknown command '%s' (expected run, check or figures)\n",
                argv[1]);
        usage(stderr);
        return EXIT_USAGE;
    }
    cli_options o;
    if (parse_args(argc, argv, &o) != 0) {
        free(o.overrides);
        return EXIT_USAGE;
    }
    const double t0 = ft__now_seconds();
    ft_study_set set;
    ft_diag diag;
    const ft_status st = ft_study_load(o.study, o.overrides, o.n_overrides, &set, &diag);
    int rc;
    if (st != FT_OK) {
        char line[2048];
        if (st == FT_ERR_STUDY || st == FT_ERR_IO)
            ft_diag_format(&diag, line, sizeof line);
        else
            snprintf(line, sizeof line, "%s: %s", o.study, ft_status_string(st));
        fprintf(stderr, "%s\n", line);
        rc = st == FT_ERR_NOMEM ? EXIT_NUMERIC : EXIT_USAGE;
    } else {
        rc = !strcmp(o.command, "check") ? command_check(&o, &set)
                                         : command_run(&o, &set, ft__now_seconds() - t0);
        ft_study_set_free(&set);
    }
    free(o.overrides);
    return rc;
}
