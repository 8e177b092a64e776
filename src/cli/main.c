/* floqtrack — the command-line tool.
 *
 *   floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]
 *                 [--jobs N] [--resume] [--force] [--shard K/N] [--data-root DIR]
 *   floqtrack merge -o OUTDIR SHARD_OUTDIR...
 *   floqtrack check STUDY [--set key.path=value]... [--data-root DIR]
 *   floqtrack figures
 *
 * Exit statuses: see cli.h and the usage text.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "util/util.h"

static void usage(FILE *f)
{
    fputs("usage: floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]\n"
          "                     [--jobs N] [--resume] [--force] [--shard K/N]\n"
          "                     [--data-root DIR]\n"
          "       floqtrack merge -o OUTDIR SHARD_OUTDIR...\n"
          "       floqtrack check STUDY [--set key.path=value]... [--data-root DIR]\n"
          "       floqtrack figures\n"
          "       floqtrack --version\n"
          "\n"
          "run      computes every analysis of the study and writes its tables (CSV), run.json\n"
          "         and plots into OUTDIR (a sweep writes OUTDIR/case-NNN/ and OUTDIR/cases.csv)\n"
          "merge    joins the output folders of the shards of one sweep into OUTDIR\n"
          "check    validates the study and prints what it describes, writes nothing\n"
          "figures  lists every headline figure (name, unit, analysis, meaning) as a Markdown table\n"
          "\n"
          "--set key.path=value  override a study key (value in YAML), e.g. --set layout.spacing=0.65\n"
          "--no-plot             do not render plots (batch runs)\n"
          "--quiet               print nothing but errors\n"
          "--jobs N              cases (or a single case's analyses) on N threads; default: every\n"
          "                      online CPU; under mpirun, per rank (default 1)\n"
          "--resume              continue a killed or failed sweep: keep the case folders that are\n"
          "                      complete and whose study is unchanged\n"
          "--force               write into a folder that holds stale results (floqtrack's own\n"
          "                      files no longer wanted are removed) or other files (kept)\n"
          "--shard K/N           run cases K, K+N, K+2N, ... only (for job arrays; then merge)\n"
          "--data-root DIR       refuse data files (profiles, measured data) outside DIR, links\n"
          "                      resolved (studies from untrusted sources); data file names are\n"
          "                      relative to the study file's folder\n"
          "exit status: 0 ok; 1 numerical failure; 2 usage or study-file error (nothing written);\n"
          "             3 results written but some plots failed; 4 the output could not be\n"
          "             written (I/O error, folder refused or locked); 5 some cases of a sweep\n"
          "             failed, the others are written\n",
          f);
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

static int parse_args(int argc, char **argv, cli_options *o)
{
    memset(o, 0, sizeof *o);
    o->command = argv[1];
    o->overrides = calloc((size_t)argc, sizeof *o->overrides);
    o->inputs = calloc((size_t)argc, sizeof *o->inputs);
    if (!o->overrides || !o->inputs)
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
        } else if (!strcmp(a, "--jobs") || !strcmp(a, "-j")) {
            long v;
            if (++i >= argc || !parse_count(argv[i], &v)) {
                fprintf(stderr, "floqtrack: %s needs a number of threads (1 or more)\n", a);
                return -1;
            }
            o->jobs = (int)v;
        } else if (!strcmp(a, "--shard")) {
            if (++i >= argc || !parse_shard(argv[i], o)) {
                fprintf(stderr, "floqtrack: --shard needs K/N with 1 <= K <= N, e.g. 2/8\n");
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
        } else if (a[0] == '-') {
            cli_eprint("floqtrack: unknown option %s\n", a);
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

/* What the cell of a two-rail case is (the loader built it once; a loaded study builds). */
static int check_track(const cli_options *o, const ft_study *s)
{
    char err[512];
    ft_track_cell cell;
    if (ft_study_build_track_cell(s, &cell, err, sizeof err) != FT_OK) {
        cli_eprint("%s: %s\n", o->study, err);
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
            cli_eprint("%s: %s\n", o->study, err);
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
    if (rc == 0 && r->rank == 0 && ft_outdir_open(&r->od, o->outdir, 1, err, sizeof err) != FT_OK)
        rc = EXIT_IO;
    if (rc == 0 && r->rank == 0 && (r->is_sweep || r->is_compare)) {
        for (size_t ci = 0; ci < r->n_cases; ci++) /* cli_writes reads the shard */
            if (o->shard_n && ci % o->shard_n != o->shard_k - 1)
                r->status[ci] = CASE_ELSEWHERE;
        if (ft_outdir_check(r->od, r->set_hash, cli_writes, r, o->force, err, sizeof err)
            != FT_OK)
            rc = EXIT_IO;
        memset(r->status, 0, r->n_cases);
    }
    if (rc == EXIT_IO && r->rank == 0)
        cli_eprint("floqtrack: %s\n", err);
    if (r->n_ranks > 1)
        rc = cli_mpi_bcast_int(rc);
    if (rc == 0 && r->rank != 0 && ft_outdir_open(&r->od, o->outdir, 0, err, sizeof err) != FT_OK) {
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
        ft_study_set_free(&first);
    }
    r.status = calloc(r.n_cases ? r.n_cases : 1, 1);
    r.held = calloc(r.n_cases ? r.n_cases : 1, sizeof *r.held);
    int rc = r.status && r.held ? open_output(&r) : EXIT_NUMERIC;
    ft_output_set_batched_sync(1);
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
    ft_outdir_close(r.od, rc != 0 && rc != EXIT_PLOTS && rc != EXIT_CASES);
    for (size_t ci = 0; r.held && ci < r.n_cases; ci++)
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
    if (!strcmp(o->command, "check")) {
        ft_study_set set;
        const ft_status st = ft_study_load(o->study, o->overrides, o->n_overrides, &set, &diag);
        if (st != FT_OK)
            return report_load_error(o, st, &diag);
        rc = command_check(o, &set);
        ft_study_set_free(&set);
        return rc;
    }
    ft_study_plan *plan;
    const ft_status st = ft_study_plan_open(o->study, o->overrides, o->n_overrides, &plan, &diag);
    if (st != FT_OK)
        return rank == 0 ? report_load_error(o, st, &diag) : EXIT_USAGE;
    rc = command_run(o, plan, ft__now_seconds() - t0, rank, n_ranks);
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
        usage(stderr);
    } else if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version")) {
        printf("floqtrack %s\n", ft_version());
        rc = 0;
    } else if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        rc = 0;
    } else if (!strcmp(argv[1], "figures")) {
        rc = command_figures();
    } else if (strcmp(argv[1], "run") != 0 && strcmp(argv[1], "check") != 0 &&
               strcmp(argv[1], "merge") != 0) {
        cli_eprint("floqtrack: unknown command '%s' (expected run, merge, check or "
                   "figures)\n", argv[1]);
        usage(stderr);
    } else {
        cli_options o;
        if (parse_args(argc, argv, &o) != 0)
            rc = EXIT_USAGE;
        else if (!strcmp(o.command, "merge"))
            rc = cli_merge(&o);
        else if (o.data_root && ft_study_set_data_root(o.data_root) != FT_OK)
            rc = cli_data_root_error(ft_errmsg());
        else
            rc = load_and_run(&o, rank, n_ranks);
        free(o.overrides);
        free(o.inputs);
    }
    cli_mpi_finalize(&rc);
    return rc;
}
