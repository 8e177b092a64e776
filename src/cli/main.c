/* floqtrack — the command-line tool.
 *
 *   floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]
 *                 [--jobs N] [--resume] [--force] [--shard K/N]
 *                 [--max-memory SIZE] [--max-work N] [--data-root DIR]
 *   floqtrack merge -o OUTDIR SHARD_OUTDIR...
 *   floqtrack check STUDY [--set key.path=value]... [--max-memory SIZE] [--max-work N]
 *                   [--data-root DIR]
 *   floqtrack figures
 *   floqtrack help [COMMAND], floqtrack COMMAND --help
 *
 * Exit statuses: see cli.h and the usage text.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "util/util.h"

/* The options run and check share: the budgets and the data root. */
#define HELP_INPUT_OPTIONS \
    "  --max-memory SIZE       refuse a case estimated to need more memory (bytes, or with K, M,\n" \
    "                          G, T: KiB ... TiB); default 4G\n" \
    "  --max-work N            refuse a study estimated to need more work (floating-point\n" \
    "                          operations, ~2e9 a second on one core); default 7.2e12 (an hour)\n" \
    "  --data-root DIR         refuse data files (profiles, measured data) outside DIR, links\n" \
    "                          resolved (studies from untrusted sources); data file names are\n" \
    "                          relative to the study file's folder\n"

static const char overview[] =
    "usage: floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]\n"
    "                     [--jobs N] [--resume] [--force] [--shard K/N]\n"
    "                     [--max-memory SIZE] [--max-work N] [--data-root DIR]\n"
    "       floqtrack merge -o OUTDIR SHARD_OUTDIR...\n"
    "       floqtrack check STUDY [--set key.path=value]... [--max-memory SIZE] [--max-work N]\n"
    "                       [--data-root DIR]\n"
    "       floqtrack figures\n"
    "       floqtrack --version | -V\n"
    "       floqtrack help [COMMAND] | COMMAND --help\n"
    "\n"
    "run      computes every analysis of the study and writes its tables (CSV), run.json, plots\n"
    "         and report.html into OUTDIR (a sweep writes OUTDIR/case-NNN/ and OUTDIR/cases.csv)\n"
    "merge    joins the output folders of the shards of one sweep into OUTDIR\n"
    "check    validates the study (every case's plans made, not run; a sweep of more than\n"
    "         64 cases on a sample) and prints what it describes and each case's estimated\n"
    "         memory and work, writes nothing\n"
    "figures  lists every headline figure (name, unit, analysis, meaning) as a Markdown table\n"
    "\n"
    "exit status: 0 ok; 1 numerical failure; 2 usage or study-file error (nothing written);\n"
    "             3 results written but some plots failed; 4 the output could not be\n"
    "             written (I/O error, folder refused or locked); 5 some cases of a sweep\n"
    "             failed, the others are written\n"
    "The study format: docs/study-format.md; every output table: docs/outputs.md; man floqtrack.\n";

static const char help_run[] =
    "usage: floqtrack run STUDY -o OUTDIR [options]\n"
    "\n"
    "Computes every analysis the study names and writes OUTDIR: the tables (CSV), run.json (the\n"
    "study as understood, the headline figures, provenance, every file with its SHA-256), the\n"
    "plots (PNG and SVG) and report.html (one self-contained page). A sweep writes a folder per\n"
    "case (case-NNN/) and cases.csv; a comparison a folder per variant and comparison.csv.\n"
    "\n"
    "options:\n"
    "  -o, --output OUTDIR     the output folder (created; its results are replaced whole)\n"
    "  --set key.path=value    override a study key (value in YAML); may be repeated\n"
    "  --no-plot               no plots (batch runs; report.html then has the tables only)\n"
    "  -q, --quiet             print nothing but errors\n"
    "  -j, --jobs N            cases (or a single case's analyses) on N threads; default: every\n"
    "                          online CPU; under mpirun, per rank (default 1)\n"
    "  --resume                continue a killed or failed sweep: keep the case folders that are\n"
    "                          complete and whose study is unchanged\n"
    "  --force                 write into a folder that holds stale results (floqtrack's own\n"
    "                          files no longer wanted are removed) or other files (kept)\n"
    "  --shard K/N             run cases K, K+N, K+2N, ... only (for job arrays; then merge)\n"
    HELP_INPUT_OPTIONS
    "\n"
    "examples:\n"
    "  floqtrack run studies/classic.yaml -o out/classic\n"
    "  floqtrack run studies/classic.yaml -o out/wide --set layout.spacing=0.65\n"
    "  floqtrack run studies/sweep-pads.yaml -o out/sweep --jobs 2 --no-plot\n"
    "\n"
    "exit status: 0 ok; 1 numerical failure; 2 usage or study-file error (nothing written);\n"
    "             3 results written but some plots failed (run.json lists them); 4 the output\n"
    "             could not be written; 5 some cases of a sweep failed, the others are written\n";

static const char help_check[] =
    "usage: floqtrack check STUDY [--set key.path=value]... [-q] [--max-memory SIZE]\n"
    "                       [--max-work N] [--data-root DIR]\n"
    "\n"
    "Validates the study (every key, type, unit range; every case's plans made as run makes\n"
    "them, not run) and prints, per case, its layout, period, number of support bodies and\n"
    "estimated memory and work; writes nothing. A bad study, or one beyond the budget, gets one\n"
    "line FILE:LINE:COL: key.path: what is wrong (what was expected) and exit status 2.\n"
    "A sweep of more than 64 cases is validated on a sample (every value of each swept key, the\n"
    "last and the most expensive case); run validates every other case just before it runs, and\n"
    "a case refused then is a failed case (docs/study-format.md, sweep).\n"
    "\n"
    "options:\n"
    HELP_INPUT_OPTIONS
    "\n"
    "examples:\n"
    "  floqtrack check studies/receptance.yaml\n"
    "  floqtrack check studies/classic.yaml --set support=rigid\n";

static const char help_merge[] =
    "usage: floqtrack merge -o OUTDIR SHARD_OUTDIR...\n"
    "\n"
    "Moves the case folders of the shards of one sweep (floqtrack run ... --shard K/N) into\n"
    "OUTDIR (same file system) and writes the sweep's summary (cases.csv, run.json, plots).\n"
    "\n"
    "example:\n"
    "  floqtrack merge -o out/big out/shard-*\n";

static const char help_figures[] =
    "usage: floqtrack figures\n"
    "\n"
    "Prints every headline figure a run can report (name, unit, analysis, meaning) as a Markdown\n"
    "table: docs/figures.md holds exactly this.\n";

/* The help of a command, or the overview (NULL or an unknown command). */
static void usage(FILE *f, const char *command)
{
    const char *text = overview;
    if (command && !strcmp(command, "run"))
        text = help_run;
    else if (command && !strcmp(command, "check"))
        text = help_check;
    else if (command && !strcmp(command, "merge"))
        text = help_merge;
    else if (command && !strcmp(command, "figures"))
        text = help_figures;
    fputs(text, f);
}

/* --jobs N, --shard K/N */
static int parse_count(const char *s, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(s, &end, 10);
    return errno == 0 && end != s && *end == '\0' && *v >= 1 && *v <= 100000;
}

static int parse_shard(const char *s, cli_options *o)
{
    long k, n;
    char a[32], b[32];
    const char *slash = strchr(s, '/');
    if (!slash || (size_t)(slash - s) >= sizeof a || strlen(slash + 1) >= sizeof b)
        return 0;
    memcpy(a, s, (size_t)(slash - s));
    a[slash - s] = '\0';
    snprintf(b, sizeof b, "%s", slash + 1);
    if (!parse_count(a, &k) || !parse_count(b, &n) || k > n)
        return 0;
    o->shard_k = (size_t)k;
    o->shard_n = (size_t)n;
    return 1;
}

/* An option that takes a value, given as "--opt value" or "--opt=value" (or "-o value"):
 * 1 and *value if argv[*i] is that option (*i moved past its value), 0 if it is not, -1 if
 * its value is missing. */
static int option_value(int argc, char **argv, int *i, const char *lng, const char *shrt,
                        const char **value)
{
    const char *a = argv[*i];
    const size_t n = strlen(lng);
    if (!strncmp(a, lng, n) && a[n] == '=') {
        *value = a + n + 1;
        return 1;
    }
    if (strcmp(a, lng) != 0 && (!shrt || strcmp(a, shrt) != 0))
        return 0;
    if (*i + 1 >= argc)
        return -1;
    *value = argv[++*i];
    return 1;
}

static int parse_args(int argc, char **argv, cli_options *o)
{
    memset(o, 0, sizeof *o);
    o->command = argv[1];
    o->argc = argc;
    o->argv = argv;
    o->overrides = calloc((size_t)argc, sizeof *o->overrides);
    o->inputs = calloc((size_t)argc, sizeof *o->inputs);
    if (!o->overrides || !o->inputs)
        return -1;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        int k;
        if ((k = option_value(argc, argv, &i, "--output", "-o", &v)) != 0) {
            if (k < 0) {
                fprintf(stderr, "floqtrack: %s needs a folder\n", a);
                return -1;
            }
            o->outdir = v;
        } else if ((k = option_value(argc, argv, &i, "--set", NULL, &v)) != 0) {
            const char *eq = k > 0 ? strchr(v, '=') : NULL;
            if (!eq || eq == v) {
                fprintf(stderr, "floqtrack: --set needs key.path=value\n");
                return -1;
            }
            /* the key path is copied: the command line stays as given (run.json) */
            char *path = malloc((size_t)(eq - v) + 1);
            if (!path)
                return -1;
            memcpy(path, v, (size_t)(eq - v));
            path[eq - v] = '\0';
            o->overrides[o->n_overrides].path = path;
            o->overrides[o->n_overrides].value = eq + 1;
            o->n_overrides++;
        } else if ((k = option_value(argc, argv, &i, "--jobs", "-j", &v)) != 0) {
            long n;
            if (k < 0 || !parse_count(v, &n)) {
                fprintf(stderr, "floqtrack: %s needs a number of threads (1 or more)\n", a);
                return -1;
            }
            o->jobs = (int)n;
        } else if ((k = option_value(argc, argv, &i, "--shard", NULL, &v)) != 0) {
            if (k < 0 || !parse_shard(v, o)) {
                fprintf(stderr, "floqtrack: --shard needs K/N with 1 <= K <= N, e.g. 2/8\n");
                return -1;
            }
        } else if (!strcmp(a, "--max-memory") || !strcmp(a, "--max-work")) {
            const int mem = a[6] == 'm';
            if (++i >= argc || !(mem ? cli_parse_size(argv[i], &o->max_memory)
                                     : cli_parse_work(argv[i], &o->max_work))) {
                fprintf(stderr, "floqtrack: %s needs %s\n", a,
                        mem ? "a size > 0 (bytes, or with K, M, G, T), e.g. 8G"
                            : "a number of operations > 0, e.g. 1e13");
                return -1;
            }
        } else if (!strcmp(a, "--data-root")) {
            if (++i >= argc) {
                fprintf(stderr, "floqtrack: --data-root needs a folder\n");
                return -1;
            }
            o->data_root = argv[i];
        } else if (!strcmp(a, "--resume")) {
            o->resume = 1;
        } else if (!strcmp(a, "--force")) {
            o->force = 1;
        } else if (!strcmp(a, "--no-plot")) {
            o->no_plot = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            o->quiet = 1;
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout, o->command);
            return 1;
        } else if (a[0] == '-') {
            cli_eprint("floqtrack: unknown option %s (floqtrack %s --help lists them)\n", a,
                       o->command);
            return -1;
        } else if (!strcmp(o->command, "merge")) {
            o->inputs[o->n_inputs++] = a;
        } else if (!o->study) {
            o->study = a;
        } else {
            cli_eprint("floqtrack: unexpected argument %s\n", a);
            return -1;
        }
    }
    if (!strcmp(o->command, "merge")) {
        if (!o->outdir || o->n_inputs == 0) {
            fprintf(stderr, "floqtrack: merge needs -o OUTDIR and the shards' folders\n");
            return -1;
        }
        return 0;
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

/* The hash of the study as given (file and overrides): what the top-level files were written
 * for. Each case folder has its own, of its resolved study. */
static void set_hash(const cli_options *o, char out[FT_OUTDIR_HASH_LEN + 1])
{
    uint64_t h = cli_hash_seed();
    FILE *f = fopen(o->study, "rb");
    char buf[65536], hex[FT_OUTDIR_HASH_LEN + 1];
    size_t n;
    while (f && (n = fread(buf, 1, sizeof buf, f)) > 0) {
        cli_hash_text(buf, n, h, hex);
        h = strtoull(hex, NULL, 16);
    }
    if (f)
        fclose(f);
    for (size_t i = 0; i < o->n_overrides; i++) {
        cli_hash_text(o->overrides[i].path, strlen(o->overrides[i].path) + 1, h, hex);
        h = strtoull(hex, NULL, 16);
        cli_hash_text(o->overrides[i].value, strlen(o->overrides[i].value) + 1, h, hex);
        h = strtoull(hex, NULL, 16);
    }
    cli_hash_text("", 0, h, out);
}

/* The exit status of a run from what happened to its cases. */
static int run_status(const cli_run *r, int summary_rc)
{
    if (r->io_failed)
        return EXIT_IO;
    if (r->n_failed) {
        const int single = !r->is_sweep && !r->is_compare;
        if (single || r->n_failed == r->n_total)
            return r->worst ? r->worst : EXIT_NUMERIC;
        return EXIT_CASES;
    }
    if (summary_rc)
        return summary_rc;
    return r->plots_failed ? EXIT_PLOTS : 0;
}

/* Rank 0 opens (locks, cleans up, checks) the folder; then the other ranks may use it. */
static int open_output(cli_run *r)
{
    const cli_options *o = r->o;
    char err[2048];
    int rc = 0;
    if (o->shard_n && !r->is_sweep) {
        fprintf(stderr, "floqtrack: --shard needs a study with a sweep: key\n");
        rc = EXIT_USAGE;
    }
    if (rc == 0 && r->rank == 0 && ft__outdir_open(&r->od, o->outdir, 1, err, sizeof err) != FT_OK)
        rc = EXIT_IO;
    if (rc == 0 && r->rank == 0 && (r->is_sweep || r->is_compare)) {
        for (size_t ci = 0; ci < r->n_cases; ci++) /* cli_writes reads the shard */
            if (o->shard_n && ci % o->shard_n != o->shard_k - 1)
                r->status[ci] = CASE_ELSEWHERE;
        if (ft__outdir_check(r->od, r->set_hash, cli_writes, r, o->force, err, sizeof err)
            != FT_OK)
            rc = EXIT_IO;
        memset(r->status, 0, r->n_cases);
    }
    if (rc == EXIT_IO && r->rank == 0)
        cli_eprint("floqtrack: %s\n", err);
    if (r->n_ranks > 1)
        rc = cli_mpi_bcast_int(rc);
    if (rc == 0 && r->rank != 0 && ft__outdir_open(&r->od, o->outdir, 0, err, sizeof err) != FT_OK) {
        cli_eprint("floqtrack: rank %d: %s\n", r->rank, err);
        rc = EXIT_IO;
    }
    return rc;
}

static int command_run(const cli_options *o, ft_study_plan *plan, double t_load, int rank,
                       int n_ranks)
{
    cli_run r;
    memset(&r, 0, sizeof r);
    r.o = o;
    r.plan = plan;
    r.n_cases = ft_study_plan_count(plan);
    r.is_sweep = ft_study_plan_is_sweep(plan);
    r.is_compare = ft_study_plan_is_compare(plan);
    r.rank = rank;
    r.n_ranks = n_ranks;
    r.tty = rank == 0 && !o->quiet && isatty(STDERR_FILENO);
    r.t_start = ft__now_seconds();
    r.t_load = t_load;
    set_hash(o, r.set_hash);
    ft_study_set first;
    if (r.n_cases && ft_study_plan_case(plan, 0, &first, NULL) == FT_OK) {
        snprintf(r.title, sizeof r.title, "%s", first.cases[0].study.title);
        for (size_t k = 0; k < first.cases[0].n_swept; k++) {
            const size_t n = strlen(r.swept);
            snprintf(r.swept + n, sizeof r.swept - n, "%s%s", k ? " " : "",
                     first.cases[0].swept_paths[k]);
        }
        ft_study_set_free(&first);
    }
    r.status = calloc(r.n_cases ? r.n_cases : 1, 1);
    /* a comparison's runs are held for its summary (at most 64); a sweep holds none */
    r.held = calloc(r.is_compare ? r.n_cases : 1, sizeof *r.held);
    int rc = r.status && r.held ? open_output(&r) : EXIT_NUMERIC;
    ft__output_set_batched_sync(1);
    if (rc == 0)
        rc = cli_run_cases(&r);
    r.t_solve = ft__now_seconds() - r.t_start;
    int summary_rc = 0;
    if (rc == 0 && rank == 0 && (r.is_sweep || r.is_compare) && !r.io_failed &&
        r.n_done + r.n_skipped + r.n_failed > 0)
        summary_rc = cli_write_summary(&r);
    if (rc == 0 && rank == 0)
        rc = run_status(&r, summary_rc);
    if (rank == 0 && !o->quiet && (r.is_sweep || r.is_compare) && (r.n_failed || r.n_skipped))
        fprintf(stderr, "floqtrack: %zu of %zu cases done, %zu kept from an earlier run, %zu "
                "failed\n", r.n_done, r.n_total, r.n_skipped, r.n_failed);
    ft__outdir_close(r.od, rc != 0 && rc != EXIT_PLOTS && rc != EXIT_CASES);
    for (size_t ci = 0; r.held && r.is_compare && ci < r.n_cases; ci++)
        ft_run_destroy(r.held[ci]);
    cli_failures_free(r.failures);
    free(r.held);
    free(r.status);
    return rc;
}

static int report_load_error(const cli_options *o, ft_status st, const ft_diag *diag)
{
    char line[2048];
    if (st == FT_ERR_STUDY || st == FT_ERR_IO)
        ft_diag_format(diag, line, sizeof line);
    else
        snprintf(line, sizeof line, "%s: %s", o->study, ft_status_string(st));
    cli_eprint("%s\n", line);
    return st == FT_ERR_NOMEM ? EXIT_NUMERIC : EXIT_USAGE;
}

/* --data-root DIR that cannot be resolved. */
static int cli_data_root_error(const char *msg)
{
    cli_eprint("floqtrack: --data-root: %s", msg);
    return EXIT_USAGE;
}

static int load_and_run(const cli_options *o, int rank, int n_ranks)
{
    const double t0 = ft__now_seconds();
    ft_diag diag;
    int rc;
    ft_study_plan *plan;
    const ft_status st = ft_study_plan_open(o->study, o->overrides, o->n_overrides, &plan, &diag);
    if (st != FT_OK)
        return rank == 0 || !strcmp(o->command, "check") ? report_load_error(o, st, &diag)
                                                         : EXIT_USAGE;
    if (!strcmp(o->command, "check")) {
        rc = cli_check(o, plan);
    } else {
        rc = rank == 0 ? cli_budget(o, plan) : 0; /* rank 0 says why */
        if (n_ranks > 1)
            rc = cli_mpi_bcast_int(rc);
        if (rc == 0)
            rc = command_run(o, plan, ft__now_seconds() - t0, rank, n_ranks);
    }
    ft_study_plan_free(plan);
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
    int rank = 0, n_ranks = 1;
    cli_mpi_init(&argc, &argv, &rank, &n_ranks);
    int rc = EXIT_USAGE;
    if (argc < 2) {
        usage(stderr, NULL);
    } else if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V") ||
               !strcmp(argv[1], "version")) {
        printf("floqtrack %s\n", ft_version());
        rc = 0;
    } else if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout, argc > 2 ? argv[2] : NULL);
        rc = 0;
    } else if (!strcmp(argv[1], "figures")) {
        if (argc > 2 && (!strcmp(argv[2], "--help") || !strcmp(argv[2], "-h"))) {
            usage(stdout, "figures");
            rc = 0;
        } else if (argc > 2) {
            fprintf(stderr, "floqtrack: figures takes no arguments\n");
        } else {
            rc = command_figures();
        }
    } else if (strcmp(argv[1], "run") != 0 && strcmp(argv[1], "check") != 0 &&
               strcmp(argv[1], "merge") != 0) {
        cli_eprint("floqtrack: unknown command '%s' (expected run, merge, check, figures "
                   "or help)\n", argv[1]);
        usage(stderr, NULL);
    } else {
        cli_options o;
        const int pa = parse_args(argc, argv, &o);
        if (pa > 0)
            rc = 0;
        else if (pa != 0)
            rc = EXIT_USAGE;
        else if (!strcmp(o.command, "merge"))
            rc = cli_merge(&o);
        else if (o.data_root && ft_study_set_data_root(o.data_root) != FT_OK)
            rc = cli_data_root_error(ft_errmsg());
        else
            rc = load_and_run(&o, rank, n_ranks);
        for (size_t k = 0; o.overrides && k < o.n_overrides; k++)
            free((char *)o.overrides[k].path);
        free(o.overrides);
        free(o.inputs);
    }
    cli_mpi_finalize(&rc);
    return rc;
}
