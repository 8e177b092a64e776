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
 * Exit statuses: ft_batch_outcome (include/floqtrack/batch.h) and the usage text.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "floqtrack/floqtrack.h"
#include "ft_config.h"

/* The command line: the batch options, and what the tool keeps of its own. */
typedef struct cli_args {
    const char *command;
    const char *data_root;    /* --data-root DIR: data files inside DIR only */
    ft_override *overrides;   /* o.overrides, owned                          */
    const char **inputs;      /* o.inputs (merge), owned                     */
    ft_batch_options o;
} cli_args;

/* What the library says: errors, warnings and the progress line on stderr, a case's figures
 * and check's description on stdout. */
static void cli_message(ft_batch_message_kind kind, const char *text, void *user)
{
    (void)user;
    FILE *f = kind == FT_BATCH_MSG_REPORT || kind == FT_BATCH_MSG_INFO ? stdout : stderr;
    fputs(text, f);
    if (kind == FT_BATCH_MSG_ERROR || kind == FT_BATCH_MSG_WARNING)
        fputc('\n', f);
    fflush(f);
}

/* The tool's own error lines, escaped as the library's are (ft_batch_error). */
static const ft_batch_options cli_say = {.message = cli_message};
#define eprint(...) ft_batch_error(&cli_say, __VA_ARGS__)

/* The options run and check share: the budgets and the data root. */
#define HELP_INPUT_OPTIONS                                                                         \
    "  --max-memory SIZE       refuse a case estimated to need more memory (bytes, or with K, "    \
    "M,\n"                                                                                         \
    "                          G, T: KiB ... TiB); default 4G\n"                                   \
    "  --max-work N            refuse a study estimated to need more work (floating-point\n"       \
    "                          operations, ~2e9 a second on one core); default 7.2e12 (an hour)\n" \
    "  --data-root DIR         refuse data files (profiles, measured data) outside DIR, links\n"   \
    "                          resolved (studies from untrusted sources); data file names are\n"   \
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

/* A size: a number of bytes with an optional binary suffix K, M, G, T (KiB ... TiB; "4G",
 * "512M", "1e9"). */
static int parse_size(const char *s, double *bytes)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || !(v > 0.0) || !isfinite(v))
        return 0;
    static const char suffix[] = "KMGT";
    const char *k = *end ? strchr(suffix, *end) : NULL;
    if (k && *end) {
        v *= pow(1024.0, (double)(k - suffix + 1));
        end++;
        if (*end == 'i' && end[1] == 'B')
            end += 2;
        else if (*end == 'B')
            end++;
    }
    if (*end != '\0')
        return 0;
    *bytes = v;
    return 1;
}

/* A work budget: floating-point operations, > 0. */
static int parse_work(const char *s, double *ops)
{
    char *end;
    errno = 0;
    const double v = strtod(s, &end);
    if (errno || end == s || *end != '\0' || !(v > 0.0) || !isfinite(v))
        return 0;
    *ops = v;
    return 1;
}

static int parse_shard(const char *s, ft_batch_options *o)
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

static int parse_args(int argc, char **argv, cli_args *c)
{
    memset(c, 0, sizeof *c);
    ft_batch_options *o = &c->o;
    ft_batch_options_defaults(o);
    o->message = cli_message;
    c->command = argv[1];
    o->argc = argc;
    o->argv = argv;
    c->overrides = calloc((size_t)argc, sizeof *c->overrides);
    c->inputs = calloc((size_t)argc, sizeof *c->inputs);
    o->overrides = c->overrides;
    o->inputs = c->inputs;
    if (!c->overrides || !c->inputs)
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
            c->overrides[o->n_overrides].path = path;
            c->overrides[o->n_overrides].value = eq + 1;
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
            if (++i >= argc || !(mem ? parse_size(argv[i], &o->max_memory)
                                     : parse_work(argv[i], &o->max_work))) {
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
            c->data_root = argv[i];
        } else if (!strcmp(a, "--resume")) {
            o->resume = 1;
        } else if (!strcmp(a, "--force")) {
            o->force = 1;
        } else if (!strcmp(a, "--no-plot")) {
            o->no_plot = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            o->quiet = 1;
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout, c->command);
            return 1;
        } else if (a[0] == '-') {
            eprint("floqtrack: unknown option %s (floqtrack %s --help lists them)\n", a,
                       c->command);
            return -1;
        } else if (!strcmp(c->command, "merge")) {
            c->inputs[o->n_inputs++] = a;
        } else if (!o->study) {
            o->study = a;
        } else {
            eprint("floqtrack: unexpected argument %s\n", a);
            return -1;
        }
    }
    if (!strcmp(c->command, "merge")) {
        if (!o->outdir || o->n_inputs == 0) {
            fprintf(stderr, "floqtrack: merge needs -o OUTDIR and the shards' folders\n");
            return -1;
        }
        return 0;
    }
    if (!o->study) {
        fprintf(stderr, "floqtrack: %s needs a study file\n", c->command);
        return -1;
    }
    if (!strcmp(c->command, "run") && !o->outdir) {
        fprintf(stderr, "floqtrack: run needs an output folder (-o OUTDIR)\n");
        return -1;
    }
    return 0;
}

/* --data-root DIR that cannot be resolved. */
static int data_root_error(const char *msg)
{
    eprint("floqtrack: --data-root: %s", msg);
    return FT_BATCH_USAGE;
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

#if FT_HAVE_MPI && !defined(FT_BATCH_MPI)
/* Under a launcher (mpirun: OpenMPI's, or a PMI/PMIx one), hand the process over to
 * floqtrack-mpi, installed beside this program: only it links MPI, so a serial run loads
 * none of it. Returns (and the run goes on as one process) if it cannot be started. */
static void exec_mpi(char **argv)
{
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK"))
        return;
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 16);
    if (n <= 0)
        return;
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    if (!slash)
        return;
    strcpy(slash + 1, "floqtrack-mpi");
    execv(self, argv);
    fprintf(stderr, "floqtrack: under mpirun but cannot start %s (%s): one process\n", self,
            strerror(errno));
}
#endif

int main(int argc, char **argv)
{
#if defined(__GLIBC__)
    /* A run's arrays of 0.1-1 MB (a sweep's results, the edge scan's points, a table, the CSV
     * buffer) are taken from the heap and their memory reused when freed, instead of each
     * being a mapping of its own that is unmapped when freed and faulted in page by page
     * again for the next one (glibc: from 128 kB): the 10,000-frequency bands run had 941
     * page faults, 678 with these (bench/single-run.md, h47). Memory above 4 MB is still
     * mapped alone, and a heap keeps at most 16 MB free. */
    mallopt(M_MMAP_THRESHOLD, 4 << 20);
    mallopt(M_TRIM_THRESHOLD, 16 << 20);
#endif
#if FT_HAVE_MPI && !defined(FT_BATCH_MPI)
    exec_mpi(argv);
#endif
    int rank = 0, n_ranks = 1;
    ft_batch_mpi_init(&argc, &argv, &rank, &n_ranks);
    int rc = FT_BATCH_USAGE;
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
        eprint("floqtrack: unknown command '%s' (expected run, merge, check, figures "
                   "or help)\n", argv[1]);
        usage(stderr, NULL);
    } else {
        cli_args c;
        const int pa = parse_args(argc, argv, &c);
        c.o.progress = isatty(STDERR_FILENO);
        if (pa > 0)
            rc = 0;
        else if (pa != 0)
            rc = FT_BATCH_USAGE;
        else if (!strcmp(c.command, "merge"))
            rc = ft_batch_merge(&c.o);
        else if (c.data_root && ft_study_set_data_root(c.data_root) != FT_OK)
            rc = data_root_error(ft_errmsg());
        else if (!strcmp(c.command, "check"))
            rc = ft_batch_check(&c.o);
        else
            rc = ft_batch_run(&c.o);
        for (size_t k = 0; c.overrides && k < c.o.n_overrides; k++)
            free((char *)c.overrides[k].path);
        free(c.overrides);
        free(c.inputs);
    }
    ft_batch_mpi_finalize(&rc);
    return rc;
}
