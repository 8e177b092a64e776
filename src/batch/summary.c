/* floqtrack — the command-line tool: the commit of a single case's output and the summary of a
 * sweep or comparison.
 *
 * cases.csv is built from the case records (OUT/case-NNN/.floqtrack-case), in two passes over
 * them in case order: the columns (every figure any case has, in catalogue order, exactly as
 * ft_run_summary_tables orders them), then the rows. Memory does not grow with the number of
 * cases, and cases skipped by --resume, computed by other MPI ranks or merged from shards are
 * read the same way. A sweep with failed cases gets a last column, error.
 */
#include <errno.h>
#include <fcntl.h>
#include <json-c/json.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch/batch.h"
#include "run/figcols.h"
#include "study/study_json.h"
#include "util/util.h"

void ft__case_failures_free(ft__case_failure *f)
{
    while (f) {
        ft__case_failure *next = f->next;
        for (size_t k = 0; k < f->n_swept; k++) {
            free(f->paths ? f->paths[k] : NULL);
            free(f->values ? f->values[k] : NULL);
        }
        free(f->paths);
        free(f->values);
        free(f->message);
        free(f);
        f = next;
    }
}

/* ---- what a run writes ------------------------------------------------------------------- */

static int is_summary_file(const ft__batch *r, const char *name)
{
    static const char *const sweep[] = {"cases.csv", "cases.png", "cases.svg", "run.json",
                                        "report.html"};
    static const char *const cmp[] = {"comparison.csv", "comparison_receptance.csv",
                                      "comparison_decay.csv", "comparison_moving.csv",
                                      "comparison_receptance.png", "comparison_receptance.svg",
                                      "comparison_decay.png", "comparison_decay.svg",
                                      "comparison_moving.png", "comparison_moving.svg",
                                      "run.json", "report.html"};
    const char *const *l = r->is_compare ? cmp : sweep;
    const size_t n = r->is_compare ? sizeof cmp / sizeof cmp[0] : sizeof sweep / sizeof sweep[0];
    for (size_t i = 0; i < n; i++)
        if (!strcmp(l[i], name))
            return 1;
    return 0;
}

int ft__writes(const char *name, int is_dir, void *user)
{
    const ft__batch *r = user;
    if (!is_dir)
        return is_summary_file(r, name);
    if (r->is_sweep) {
        char *end;
        if (strncmp(name, "case-", 5) != 0 || name[5] < '0' || name[5] > '9')
            return 0;
        const unsigned long n = strtoul(name + 5, &end, 10);
        char canon[40];
        snprintf(canon, sizeof canon, "case-%03lu", n);
        return *end == '\0' && n >= 1 && n <= r->n_cases && !strcmp(canon, name) &&
               r->status[n - 1] != CASE_ELSEWHERE;
    }
    for (size_t ci = 0; r->is_compare && ci < r->n_cases; ci++) {
        ft_study_set one;
        if (ft_study_plan_case(r->plan, ci, &one, NULL) != FT_OK)
            continue;
        const int same = !strcmp(one.cases[0].name, name);
        ft_study_set_free(&one);
        if (same)
            return 1;
    }
    return 0;
}

/* ---- one case into the output folder itself ---------------------------------------------- */

typedef struct staged_names {
    int stagefd;
} staged_names;

static int writes_staged(const char *name, int is_dir, void *user)
{
    const staged_names *s = user;
    struct stat st;
    (void)is_dir;
    return fstatat(s->stagefd, name, &st, AT_SYMLINK_NOFOLLOW) == 0;
}

int ft__commit_single(ft__batch *r, ft__case_result *res, char *err, size_t errlen)
{
    staged_names s;
    s.stagefd = openat(ft__outdir_state_fd(r->od), res->stage, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
    if (s.stagefd < 0) {
        snprintf(err, errlen, "the staged output of '%s' is gone", ft__outdir_path(r->od));
        return FT_BATCH_IO;
    }
    ft_status st = ft__outdir_check(r->od, r->set_hash, writes_staged, &s, r->o->force, err,
                                   errlen);
    struct stat sb;
    const int has_optimum = fstatat(s.stagefd, "optimum", &sb, AT_SYMLINK_NOFOLLOW) == 0;
    close(s.stagefd);
    if (st != FT_OK)
        return FT_BATCH_IO;
    if (has_optimum) {
        char sub[64];
        snprintf(sub, sizeof sub, "%s/optimum", res->stage);
        /* its files flushed before it is renamed into OUT: commit_top's flush 1 covers only
         * what is still in the staging folder (it no longer flushes the whole file system) */
        ft__outdir_sync(r->od, sub);
        if (ft__outdir_commit_dir(r->od, sub, "optimum", err, errlen) != FT_OK)
            return FT_BATCH_IO;
    }
    return ft__outdir_commit_top(r->od, res->stage, r->set_hash, NULL, 0, err, errlen) == FT_OK
               ? 0
               : FT_BATCH_IO;
}

/* ---- cases.csv from the records ---------------------------------------------------------- */

typedef struct columns {
    ft__figcols fig; /* the figure columns (run/figcols.h) */
    char **paths;    /* the swept key paths, from the first record */
    size_t n_paths;
    int has_band;
    int bad;
} columns;


static int figure_fields(const char *line, size_t *rank, double *key, char *name, char *value)
{
    return sscanf(line, "figure %zu %la %63s %39s", rank, key, name, value) == 4;
}

static int columns_line(const char *line, void *user)
{
    columns *c = user;
    size_t rank;
    double key;
    char name[64], value[40];
    if (!strcmp(line, "file bands.csv"))
        c->has_band = 1;
    if (!strncmp(line, "swept ", 6) && !c->bad) {
        char *p = ft__strdup(line + 6), **np = realloc(c->paths, (c->n_paths + 1) * sizeof *np);
        if (!p || !np) {
            free(p);
            c->paths = np ? np : c->paths;
            c->bad = 1;
            return 0;
        }
        p[strcspn(p, "\t")] = '\0';
        ft__record_unescape(p);
        c->paths = np;
        c->paths[c->n_paths++] = p;
        return 0;
    }
    if (figure_fields(line, &rank, &key, name, value) && ft__figcols_add(&c->fig, name, rank, key))
        c->bad = 1;
    return 0;
}

/* One row of a record: its swept values and its figures' texts by column. */
typedef struct row {
    const columns *cols;
    char **values;    /* n_paths */
    size_t n_values;
    char (*fig)[40];  /* n columns, "" where absent */
} row;

static int row_line(const char *line, void *user)
{
    row *w = user;
    size_t rank;
    double key;
    char name[64], value[40];
    if (!strncmp(line, "swept ", 6)) {
        const char *tab = strchr(line + 6, '\t');
        if (tab && w->n_values < w->cols->n_paths) {
            char *v = ft__strdup(tab + 1);
            if (v)
                ft__record_unescape(v);
            w->values[w->n_values++] = v;
        }
        return 0;
    }
    if (!figure_fields(line, &rank, &key, name, value))
        return 0;
    const size_t i = ft__figcols_find(&w->cols->fig, name);
    if (i < w->cols->fig.n)
        snprintf(w->fig[i], sizeof w->fig[i], "%s", value);
    return 0;
}

/* A pass over the spool of case records (sched.c: "CI LEN\n" and the record's LEN bytes, in
 * increasing case order, not every case): the record of case ci from it when it is there,
 * from the case folder otherwise. */
typedef struct spool_cursor {
    FILE *f;      /* NULL: no (more) spool */
    size_t ci;    /* the case of the entry read next */
    size_t len;
} spool_cursor;

static void spool_head(spool_cursor *c)
{
    if (c->f && fscanf(c->f, "%zu %zu", &c->ci, &c->len) != 2)
        c->f = NULL;
    if (c->f && fgetc(c->f) != '\n')
        c->f = NULL;
}

static void spool_start(spool_cursor *c, FILE *spool)
{
    c->f = spool && fflush(spool) == 0 && fseek(spool, 0, SEEK_SET) == 0 ? spool : NULL;
    spool_head(c);
}

static void folder_of(size_t ci, char *buf, size_t len)
{
    snprintf(buf, len, "case-%03zu", ci + 1);
}

static int case_record(spool_cursor *c, int dirfd, size_t ci, ft__outdir_record_fn fn,
                       void *user)
{
    char folder[40];
    folder_of(ci, folder, sizeof folder);
    while (c->f && c->ci < ci) { /* a case this pass does not list */
        if (fseek(c->f, (long)c->len, SEEK_CUR) != 0)
            c->f = NULL;
        spool_head(c);
    }
    if (!c->f || c->ci != ci)
        return ft__outdir_read_record(dirfd, folder, fn, user);
    char *text = malloc(c->len + 1);
    const int got = text && fread(text, 1, c->len, c->f) == c->len;
    int rc = got ? ft__outdir_parse_record(text, c->len, fn, user) : -1;
    free(text);
    if (!got) { /* unreadable: this record and the rest from the folders */
        c->f = NULL;
        rc = ft__outdir_read_record(dirfd, folder, fn, user);
    }
    spool_head(c);
    return rc;
}

typedef struct cases_ctx {
    int dirfd;
    size_t n;
    const unsigned char *status;
    const ft__case_failure *failures;
    columns cols;
    FILE *list;
    size_t n_listed;
    FILE *spool;
} cases_ctx;

static struct json_object *case_entry(size_t ci, const char *folder, char **paths, char **values,
                                      size_t n)
{
    struct json_object *e = json_object_new_object(), *sw = json_object_new_object();
    json_object_object_add(e, "case", json_object_new_int64((int64_t)ci + 1));
    json_object_object_add(e, "folder", json_object_new_string(folder));
    for (size_t k = 0; k < n; k++)
        json_object_object_add(sw, paths[k], json_object_new_string(values[k] ? values[k] : ""));
    json_object_object_add(e, "swept", sw);
    return e;
}

/* Append entry e (consumed) to the text of run.json's "cases" array: as json-c prints an
 * element of an array that is a member of the top object (PRETTY: each line indented by two
 * levels, elements separated by ",\n"), so that the streamed run.json is byte for byte the one
 * the whole tree would give. */
static void list_entry(FILE *list, size_t *n_listed, struct json_object *e)
{
    const char *text = json_object_to_json_string_ext(
        e, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE);
    if (*n_listed > 0)
        fputs(",\n", list);
    fputs("    ", list);
    for (const char *c = text; *c; c++) {
        fputc(*c, list);
        if (*c == '\n')
            fputs("    ", list);
    }
    ++*n_listed;
    json_object_put(e);
}

static ft_status emit_cases(int fd, const void *ctx, char *err, size_t errlen)
{
    cases_ctx *x = (cases_ctx *)ctx;
    const columns *c = &x->cols;
    FILE *f = fdopen(dup(fd), "w");
    if (!f) {
        snprintf(err, errlen, "cannot write cases.csv");
        return FT_ERR_IO;
    }
    fputs("case", f);
    for (size_t k = 0; k < c->n_paths; k++) { /* a swept key's column ends in its unit */
        char name[256];
        ft_study_key_column(c->paths[k], name, sizeof name);
        fputc(',', f);
        ft__output_csv_field(f, name);
    }
    for (size_t i = 0; i < c->fig.n; i++) {
        fputc(',', f);
        ft__output_csv_field(f, c->fig.c[i].name);
    }
    if (x->failures)
        fputs(",error", f);
    fputc('\n', f);
    row w = {c, calloc(c->n_paths + 1, sizeof(char *)), 0, calloc(c->fig.n + 1, sizeof *w.fig)};
    const ft__case_failure *fl = x->failures;
    spool_cursor sc;
    spool_start(&sc, x->spool);
    for (size_t ci = 0; w.values && w.fig && ci < x->n; ci++) {
        const int st = x->status[ci];
        while (fl && fl->ci < ci)
            fl = fl->next;
        if (st != CASE_DONE && st != CASE_SKIPPED && !(st == CASE_FAILED && fl && fl->ci == ci))
            continue;
        char folder[40];
        folder_of(ci, folder, sizeof folder);
        w.n_values = 0;
        memset(w.fig, 0, (c->fig.n + 1) * sizeof *w.fig);
        const char *error = "";
        if (st == CASE_FAILED) {
            for (size_t k = 0; k < c->n_paths && k < fl->n_swept; k++)
                w.values[w.n_values++] = ft__strdup(fl->values[k]);
            error = fl->message ? fl->message : "failed";
        } else {
            (void)case_record(&sc, x->dirfd, ci, row_line, &w);
        }
        fprintf(f, "%zu", ci + 1);
        for (size_t k = 0; k < c->n_paths; k++) {
            fputc(',', f);
            ft__output_csv_field(f, k < w.n_values && w.values[k] ? w.values[k] : "");
        }
        for (size_t i = 0; i < c->fig.n; i++) {
            fputc(',', f);
            fputs(w.fig[i], f);
        }
        if (x->failures) {
            fputc(',', f);
            ft__output_csv_field(f, error);
        }
        fputc('\n', f);
        if (x->list)
            list_entry(x->list, &x->n_listed, case_entry(ci, folder, c->paths, w.values,
                                                         w.n_values));
        for (size_t k = 0; k < w.n_values; k++)
            free(w.values[k]);
    }
    const int bad = !w.values || !w.fig;
    free(w.values);
    free(w.fig);
    if (fclose(f) != 0 || bad) {
        snprintf(err, errlen, bad ? "out of memory" : "cannot write cases.csv");
        return bad ? FT_ERR_NOMEM : FT_ERR_IO;
    }
    return FT_OK;
}

int ft__stage_cases_csv(ft__stage *stage, int dirfd, size_t n, const unsigned char *status,
                        const ft__case_failure *failures, FILE *spool, FILE *list,
                        int *has_band, char *err, size_t errlen)
{
    cases_ctx x = {dirfd, n, status, failures, {{NULL, 0, 0}, NULL, 0, 0, 0}, list, 0, spool};
    spool_cursor sc;
    spool_start(&sc, spool);
    for (size_t ci = 0; ci < n; ci++) /* pass 1: the columns */
        if (status[ci] == CASE_DONE || status[ci] == CASE_SKIPPED) {
            const size_t had = x.cols.n_paths;
            (void)case_record(&sc, dirfd, ci, columns_line, &x.cols);
            if (had) { /* the swept paths are taken from the first record only */
                for (size_t k = had; k < x.cols.n_paths; k++)
                    free(x.cols.paths[k]);
                x.cols.n_paths = had;
            }
        }
    if (x.cols.n_paths == 0 && failures && failures->n_swept) {
        /* every case failed: the paths from a failure */
        x.cols.paths = calloc(failures->n_swept, sizeof *x.cols.paths);
        for (size_t k = 0; x.cols.paths && k < failures->n_swept; k++)
            x.cols.paths[x.cols.n_paths++] = ft__strdup(failures->paths[k]);
        x.cols.bad |= !x.cols.paths;
    }
    ft__figcols_sort(&x.cols.fig);
    *has_band = x.cols.has_band;
    int rc = 0;
    if (x.cols.bad) {
        snprintf(err, errlen, "out of memory");
        rc = FT_BATCH_NUMERIC;
    } else if (ft__stage_emit(stage, "cases.csv", emit_cases, &x, err, errlen) != FT_OK) {
        rc = FT_BATCH_IO;
    }
    for (size_t k = 0; k < x.cols.n_paths; k++)
        free(x.cols.paths[k]);
    free(x.cols.paths);
    ft__figcols_free(&x.cols.fig);
    return rc;
}

/* ---- the summary --------------------------------------------------------------------------- */

static struct json_object *failures_json(const ft__case_failure *f)
{
    struct json_object *a = json_object_new_array();
    for (; f; f = f->next) {
        struct json_object *e = json_object_new_object(), *sw = json_object_new_object();
        json_object_object_add(e, "case", json_object_new_int64((int64_t)f->ci + 1));
        json_object_object_add(e, "error", json_object_new_string(f->message ? f->message : ""));
        for (size_t k = 0; k < f->n_swept; k++)
            json_object_object_add(sw, f->paths[k], json_object_new_string(f->values[k]));
        json_object_object_add(e, "swept", sw);
        json_object_array_add(a, e);
    }
    return a;
}

/* comparison.csv and its receptance and decay tables, from the held runs. */
static int stage_comparison(ft__batch *r, ft__stage *stage, struct json_object *list, char *err,
                            size_t errlen)
{
    ft_study_set set;
    ft_diag diag;
    if (ft_study_load(r->o->study, r->o->overrides, r->o->n_overrides, &set, &diag) != FT_OK) {
        ft_diag_format(&diag, err, errlen);
        return FT_BATCH_USAGE;
    }
    for (size_t ci = 0; ci < set.n_cases; ci++)
        if (!r->held[ci]) {
            ft_study_set_free(&set);
            return 0; /* a variant failed: no comparison */
        }
    const char *names[3];
    ft_table *t[3];
    size_t n = 0;
    int rc = 0;
    if (ft_run_summary_tables(&set, r->held, &n, names, t) != FT_OK) {
        snprintf(err, errlen, "%s", ft_errmsg());
        rc = FT_BATCH_NUMERIC;
    }
    for (size_t i = 0; i < n; i++) {
        if (rc == 0 && ft__stage_table(stage, names[i], t[i], err, errlen) != FT_OK)
            rc = FT_BATCH_IO;
        ft_table_destroy(t[i]);
    }
    for (size_t ci = 0; ci < set.n_cases; ci++) {
        const ft_study_case *sc = &set.cases[ci];
        struct json_object *e = case_entry(ci, sc->name, sc->swept_paths, sc->swept_values,
                                           sc->n_swept);
        json_object_object_add(e, "variant", json_object_new_string(sc->name));
        json_object_array_add(list, e);
    }
    ft_study_set_free(&set);
    return rc;
}

/* run.json of a sweep: the header tree printed with an empty "cases" array, into which the
 * streamed entries (a temporary file) are spliced. */
typedef struct summary_json {
    const char *text;  /* the tree's text, "cases" empty                        */
    size_t len;
    FILE *list;        /* the entries' text (list_entry), or NULL: none          */
} summary_json;

static ft_status emit_summary_json(int fd, const void *ctx, char *err, size_t errlen)
{
    const summary_json *sj = ctx;
    static const char marker[] = "\n  \"cases\":[\n  ]";
    const char *at = strstr(sj->text, marker);
    FILE *f = fdopen(dup(fd), "w");
    if (!f) {
        snprintf(err, errlen, "cannot write run.json: %s", strerror(errno));
        return FT_ERR_IO;
    }
    long n_list = 0;
    if (at && sj->list && fflush(sj->list) == 0)
        n_list = ftell(sj->list);
    if (!at || n_list <= 0) {
        fwrite(sj->text, 1, sj->len, f);
    } else {
        /* the text up to "[", the entries, then from the array's closing line on */
        const size_t head = (size_t)(at - sj->text) + sizeof marker - 1 - 4;
        fwrite(sj->text, 1, head, f);
        fputc('\n', f);
        rewind(sj->list);
        char buf[8192];
        size_t got;
        while ((got = fread(buf, 1, sizeof buf, sj->list)) > 0)
            fwrite(buf, 1, got, f);
        fwrite(sj->text + head, 1, sj->len - head, f);
    }
    fputc('\n', f);
    /* the reason (a full disk: "No space left on device") with it */
    const int e = fclose(f) != 0 ? errno : sj->list && ferror(sj->list) ? EIO : 0;
    if (e) {
        snprintf(err, errlen, "cannot write run.json: %s", strerror(e));
        return FT_ERR_IO;
    }
    return FT_OK;
}

int ft__stage_summary_json(ft__stage *stage, struct json_object *top, FILE *list, char *err,
                           size_t errlen)
{
    summary_json sj = {.list = list};
    sj.text = json_object_to_json_string_length(
        top, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE, &sj.len);
    if (!sj.text) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    return ft__stage_emit(stage, "run.json", emit_summary_json, &sj, err, errlen) == FT_OK ? 0
                                                                                        : -1;
}

int ft__write_summary(ft__batch *r)
{
    /* write_s of run.json: the whole summary after the last case (cases.csv included) but its
     * commit, the sweep's serial tail (bench/bench_scale.sh prints it) */
    const double t0 = ft__now_seconds();
    char err[2048] = "", stage_name[32];
    if (ft__outdir_stage(r->od, stage_name, sizeof stage_name, err, sizeof err) != FT_OK) {
        ft__eprint(r->o, FT_BATCH_MSG_ERROR, "floqtrack: %s\n", err);
        return FT_BATCH_IO;
    }
    char *dir = ft__outdir_stage_path(r->od, stage_name);
    ft__stage *stage = dir ? ft__stage_create(dir) : NULL;
    struct json_object *top = ft__run_header(r->o), *list = json_object_new_array();
    int rc = stage ? 0 : FT_BATCH_NUMERIC, has_band = 0;
    /* a sweep's case list is streamed through a temporary file, never held */
    FILE *streamed = rc == 0 && r->is_sweep ? tmpfile() : NULL;
    if (rc == 0 && r->is_sweep && !streamed) {
        snprintf(err, sizeof err, "cannot create a temporary file for run.json");
        rc = FT_BATCH_IO;
    }
    if (rc == 0 && r->is_sweep)
        rc = ft__stage_cases_csv(stage, ft__outdir_fd(r->od), r->n_cases, r->status, r->failures,
                                 r->spool, streamed, &has_band, err, sizeof err);
    else if (rc == 0)
        rc = stage_comparison(r, stage, list, err, sizeof err);
    json_object_object_add(top, "cases", list);
    if (r->o->shard_n) {
        char shard[64];
        snprintf(shard, sizeof shard, "%zu/%zu", r->o->shard_k, r->o->shard_n);
        json_object_object_add(top, "shard", json_object_new_string(shard));
    }
    json_object_object_add(top, "failed", failures_json(r->failures));
    json_object_object_add(top, "study_hash", json_object_new_string(r->set_hash));
    json_object_object_add(top, "n_cases", json_object_new_int64((int64_t)r->n_cases));
    if (rc == 0 && ft__stage_commit(stage, err, sizeof err) != FT_OK)
        rc = FT_BATCH_IO;
    ft__plot_log *log = calloc(1, sizeof *log);
    char variants[2048] = "";
    for (size_t ci = 0; r->is_compare && ci < r->n_cases; ci++) {
        ft_study_set one;
        if (r->plan && ft_study_plan_case(r->plan, ci, &one, NULL) == FT_OK) {
            const size_t n = strlen(variants);
            snprintf(variants + n, sizeof variants - n, "%s%s", n ? " " : "", one.cases[0].name);
            ft_study_set_free(&one);
        }
    }
    const ft__plot_ctx x = {.o = r->o, .n_cases = r->n_cases, .summary = 1,
                            .swept = r->is_sweep ? r->swept : "", .title = r->title,
                            .casedir = ft__outdir_path(r->od), .variants = variants};
    if (rc == 0 && !log)
        rc = FT_BATCH_NUMERIC;
    if (rc == 0 && !r->o->no_plot) {
        const int bad = ft__render_summary(dir, &x, has_band, r->is_compare, log);
        r->plots_failed |= bad > 0;
        /* a full disk cut a plot short: an I/O failure of the whole output (the stage is
           removed below, the old summary stays), as a case's plots (write.c) */
        if (bad >= FT__PLOTS_NO_SPACE) {
            snprintf(err, sizeof err, "cannot write the plots into '%s': No space left on device",
                     r->o->outdir);
            rc = FT_BATCH_IO;
        }
    }
    char title[1024];
    ft__plot_title(&x, NULL, title, sizeof title);
    if (rc == 0)
        rc = ft__finish_folder(dir, top, streamed, r->o, log, title,
                               r->is_sweep ? "cases.csv" : "comparison.csv",
                               ft__outdir_path(r->od), r->t_load,
                               r->t_solve, t0, err, sizeof err);
    if (streamed)
        fclose(streamed);
    free(log);
    json_object_put(top);
    ft__stage_destroy(stage);
    free(dir);
    if (rc == 0 && ft__outdir_commit_top(r->od, stage_name, r->set_hash, NULL, 0, err,
                                        sizeof err) != FT_OK)
        rc = FT_BATCH_IO;
    else if (rc != 0)
        ft__outdir_remove_stage(r->od, stage_name);
    if (rc != 0)
        ft__eprint(r->o, FT_BATCH_MSG_ERROR, "floqtrack: %s\n", err);
    return rc;
}
