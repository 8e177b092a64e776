/* floqtrack — the command-line tool: one case on a worker. The case is built from the plan,
 * computed, and its folder (tables, history streams, run.json, plots, case record) written
 * into a private staging folder of the output folder, which the scheduler (sched.c) then
 * commits whole. */
#include <dirent.h>
#include <fcntl.h>
#include <json-c/json.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "batch/batch.h"
#include "output/output.h"
#include "study/study_json.h"
#include "util/util.h"

/* ---- time-domain histories: rows go straight to a temporary file ---------------------------- */

static void *stream_open(void *user, const char *name, size_t n_cols, const char *const *cols)
{
    ft__case *c = user;
    if (c->n_streams == FT_STUDY_MAX_HISTORY)
        return NULL;
    ft__stream *s = &c->streams[c->n_streams];
    snprintf(s->name, sizeof s->name, "%s", name);
    s->file = tmpfile();
    if (!s->file)
        return NULL;
    c->n_streams++;
    s->n_cols = n_cols;
    for (size_t i = 0; i < n_cols; i++)
        fprintf(s->file, "%s%c", cols[i], i + 1 < n_cols ? ',' : '\n');
    return s;
}

static int stream_row(void *handle, const double *v)
{
    ft__stream *s = handle;
    char line[FT_FMT_DOUBLE_MAX + 2];
    for (size_t i = 0; i < s->n_cols; i++) {
        size_t n = ft__fmt_double17(v[i], line);
        line[n++] = i + 1 < s->n_cols ? ',' : '\n';
        if (fwrite(line, 1, n, s->file) != n)
            return -1;
    }
    return 0;
}

static void stream_close(void *handle, int ok)
{
    ft__stream *s = handle;
    s->ok = ok && fflush(s->file) == 0 && !ferror(s->file);
}

const ft_run_stream ft__stream_ops = {stream_open, stream_row, stream_close, NULL};

void ft__case_free(ft__case *c)
{
    ft_run_destroy(c->run);
    for (size_t i = 0; i < c->n_streams; i++)
        fclose(c->streams[i].file);
    ft__search_free(c);
    memset(c, 0, sizeof *c);
}

static ft_status emit_stream(int fd, const void *ctx, char *err, size_t errlen)
{
    FILE *f = (FILE *)ctx;
    char buf[65536];
    size_t n;
    rewind(f);
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        if (ft__output_write_all(fd, buf, n) != 0) {
            snprintf(err, errlen, "cannot write a history file");
            return FT_ERR_IO;
        }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* ---- run.json ------------------------------------------------------------------------------- */

struct json_object *ft__run_header(const ft_batch_options *o)
{
    struct json_object *run = json_object_new_object();
    json_object_object_add(run, "floqtrack_version", json_object_new_string(ft_version()));
    json_object_object_add(run, "study_file", json_object_new_string(o->study));
    struct json_object *ov = json_object_new_array();
    for (size_t i = 0; i < o->n_overrides; i++) {
        struct json_object *e = json_object_new_object();
        json_object_object_add(e, "path", json_object_new_string(o->overrides[i].path));
        json_object_object_add(e, "value", json_object_new_string(o->overrides[i].value));
        json_object_array_add(ov, e);
    }
    json_object_object_add(run, "overrides", ov);
    return run;
}

static struct json_object *swept(const ft_study_case *sc)
{
    struct json_object *sw = json_object_new_object();
    for (size_t k = 0; k < sc->n_swept; k++)
        json_object_object_add(sw, sc->swept_paths[k], json_object_new_string(sc->swept_values[k]));
    return sw;
}

/* A time in seconds to the microsecond (its 17 digits are noise). */
static struct json_object *seconds(double s)
{
    char text[32];
    snprintf(text, sizeof text, "%.6f", s);
    return json_object_new_double_s(strtod(text, NULL), text);
}

struct json_object *ft__timings(double t_load, double t_solve, double t_write)
{
    struct json_object *tm = json_object_new_object();
    json_object_object_add(tm, "load_s", seconds(t_load));
    json_object_object_add(tm, "analyses_s", seconds(t_solve));
    if (t_write >= 0.0)
        json_object_object_add(tm, "write_s", seconds(t_write));
    return tm;
}

int ft__stage_json(ft__stage *stage, struct json_object *j, char *err, size_t errlen)
{
    size_t len = 0;
    const char *text = json_object_to_json_string_length(
        j, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE, &len);
    char *copy = malloc(len + 2);
    if (!copy)
        return -1;
    memcpy(copy, text, len);
    copy[len] = '\n';
    const ft_status st = ft__stage_text(stage, "run.json", copy, len + 1, err, errlen);
    free(copy);
    return st == FT_OK ? 0 : -1;
}

/* ---- staging -------------------------------------------------------------------------------- */

/* Stage one case's tables (and history streams) and its run.json into stage. */
static int stage_case(ft__stage *stage, const ft__case *c, struct json_object *run, char *err,
                      size_t errlen)
{
    struct json_object *outputs = json_object_new_array();
    json_object_object_add(run, "outputs", outputs);
    for (size_t i = 0; i < ft_run_table_count(c->run); i++) {
        const char *name;
        const ft_table *t = ft_run_table(c->run, i, &name);
        ft_status st = FT_ERR_IO;
        snprintf(err, errlen, "%s: no stream", name);
        if (t) {
            st = ft__stage_table(stage, name, t, err, errlen);
        } else {
            for (size_t k = 0; k < c->n_streams; k++)
                if (!strcmp(c->streams[k].name, name) && c->streams[k].ok)
                    st = ft__stage_emit(stage, name, emit_stream, c->streams[k].file, err, errlen);
        }
        if (st != FT_OK)
            return st == FT_ERR_NUMERIC ? FT_BATCH_NUMERIC : FT_BATCH_IO;
        json_object_array_add(outputs, json_object_new_string(name));
    }
    json_object_array_add(outputs, json_object_new_string("run.json"));
    /* the analyses' own sections of the run record */
    struct json_object *sections = json_tokener_parse(ft_run_json(c->run));
    if (!sections) {
        snprintf(err, errlen, "out of memory");
        return FT_BATCH_NUMERIC;
    }
    json_object_object_foreach(sections, key, val)
        json_object_object_add(run, key, json_object_get(val));
    json_object_put(sections);
    /* what the results must not be taken for (also printed on stderr) */
    char warn[FT__MAX_WARNINGS][FT__WARNING_LEN];
    const size_t n_warn = ft__case_warnings(c->study, c->run, warn, FT__MAX_WARNINGS);
    struct json_object *wj = json_object_new_array();
    for (size_t i = 0; i < n_warn; i++)
        json_object_array_add(wj, json_object_new_string(warn[i]));
    json_object_object_add(run, "warnings", wj);
    return 0;
}

/* A case's run.json: the header, the case's place in a sweep, the study as understood. */
static struct json_object *case_json(const ft__batch *r, size_t ci, const ft_study_case *sc,
                                     const ft_study *study)
{
    struct json_object *run = ft__run_header(r->o);
    if (r->is_sweep || r->is_compare) {
        json_object_object_add(run, "case", json_object_new_int64((int64_t)ci + 1));
        if (r->is_compare)
            json_object_object_add(run, "variant", json_object_new_string(sc->name));
        json_object_object_add(run, "swept", swept(sc));
    }
    json_object_object_add(run, "study", ft_study_json(study));
    return run;
}

/* Stage into dir the tables of one run, or with search != 0 the search's outputs of that
 * case, and commit them within dir (a private folder: no fsync); *json receives the run
 * record so far (finished by finish_folder once the plots are drawn). */
static int stage_folder(const char *dir, const ft__batch *r, size_t ci, const ft_study_set *one,
                        const ft__case *cc, int search, struct json_object **json, char *err,
                        size_t errlen)
{
    ft__stage *stage = ft__stage_create(dir);
    if (!stage) {
        snprintf(err, errlen, "out of memory");
        return FT_BATCH_NUMERIC;
    }
    const ft_study *study = search || !cc->optimum_run ? &one->cases[0].study
                                                       : &cc->optimum_set.cases[0].study;
    struct json_object *run = case_json(r, ci, &one->cases[0], study);
    int rc;
    if (search) {
        struct json_object *outputs = json_object_new_array();
        json_object_object_add(run, "outputs", outputs);
        rc = ft__stage_search(stage, study, cc, run, outputs, err, errlen);
        json_object_array_add(outputs, json_object_new_string("run.json"));
    } else {
        /* the run's own folder: the case's run, or a search's optimum (no streams) */
        ft__case view = {.run = cc->optimum_run ? cc->optimum_run : cc->run,
                         .n_streams = cc->optimum_run ? 0 : cc->n_streams, .study = study};
        memcpy(view.streams, cc->streams, sizeof view.streams);
        rc = stage_case(stage, &view, run, err, errlen);
    }
    if (rc == 0 && ft__stage_commit(stage, err, errlen) != FT_OK)
        rc = FT_BATCH_IO;
    ft__stage_destroy(stage);
    if (rc != 0)
        json_object_put(run);
    *json = rc == 0 ? run : NULL;
    return rc;
}

/* The plots of a folder, as run.json records them. */
static struct json_object *plots_json(const ft__plot_log *log, int no_plot)
{
    struct json_object *p = json_object_new_object(), *d = json_object_new_array(),
                       *f = json_object_new_array();
    for (size_t i = 0; i < log->n_drawn; i++)
        json_object_array_add(d, json_object_new_string(log->drawn[i]));
    for (size_t i = 0; i < log->n_failed; i++)
        json_object_array_add(f, json_object_new_string(log->failed[i]));
    json_object_object_add(p, "status", json_object_new_string(
        no_plot ? "not asked (--no-plot)" : log->missing ? "gnuplot not found"
                                          : log->n_failed ? "some failed" : "ok"));
    json_object_object_add(p, "drawn", d);
    json_object_object_add(p, "failed", f);
    return p;
}

/* Finish a folder whose tables and plots are written: the provenance, the plots, the report
 * page, then run.json listing every file (the page included) with its size and SHA-256. */
int ft__finish_folder(const char *dir, struct json_object *run, FILE *streamed_cases,
                      const ft_batch_options *o,
                      const ft__plot_log *log, const char *title, const char *index_csv,
                      const char *casedir, double t_load, double t_solve, double t0, char *err,
                      size_t errlen)
{
    json_object_object_add(run, "provenance", ft__provenance(o, !o->no_plot));
    json_object_object_add(run, "plots", plots_json(log, o->no_plot));
    json_object_object_add(run, "timings", ft__timings(t_load, t_solve, ft__now_seconds() - t0));
    int rc = ft__write_report_html(dir, run, title, index_csv, casedir, err, errlen) == 0
                 ? 0
                 : FT_BATCH_IO;
    if (rc == 0) {
        json_object_object_add(run, "files", ft__files_json(dir));
        ft__stage *stage = ft__stage_create(dir);
        const int staged = streamed_cases
                               ? ft__stage_summary_json(stage, run, streamed_cases, err, errlen)
                               : stage ? ft__stage_json(stage, run, err, errlen) : -1;
        rc = stage && staged == 0 &&
                     ft__stage_commit(stage, err, errlen) == FT_OK
                 ? 0
                 : FT_BATCH_IO;
        ft__stage_destroy(stage);
    }
    return rc;
}

/* ---- the case record ------------------------------------------------------------------------- */

/* Append text to a growing buffer; -1 when out of memory. */
typedef struct textbuf {
    char *s;
    size_t len, cap;
    int bad;
} textbuf;

static void put(textbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void put(textbuf *b, const char *fmt, ...)
{
    va_list ap;
    for (int pass = 0; pass < 2 && !b->bad; pass++) {
        va_start(ap, fmt);
        const int n = vsnprintf(b->s ? b->s + b->len : NULL, b->s ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->bad = 1;
        } else if (b->s && (size_t)n < b->cap - b->len) {
            b->len += (size_t)n;
            return;
        } else {
            const size_t cap = 2 * b->cap + (size_t)n + 256;
            char *p = realloc(b->s, cap);
            if (!p)
                b->bad = 1;
            b->s = p ? p : b->s;
            b->cap = p ? cap : b->cap;
        }
    }
}

/* A record field: tab, newline and backslash escaped (the record is one field per line). */
void ft__record_escape(char *dst, size_t cap, const char *s)
{
    size_t n = 0;
    for (; *s && n + 3 < cap; s++) {
        if (*s == '\t' || *s == '\n' || *s == '\\') {
            dst[n++] = '\\';
            dst[n++] = *s == '\t' ? 't' : *s == '\n' ? 'n' : '\\';
        } else {
            dst[n++] = *s;
        }
    }
    dst[n] = '\0';
}

void ft__record_unescape(char *s)
{
    char *w = s;
    for (const char *p = s; *p; p++) {
        if (*p == '\\' && p[1]) {
            p++;
            *w++ = *p == 't' ? '\t' : *p == 'n' ? '\n' : *p;
        } else {
            *w++ = *p;
        }
    }
    *w = '\0';
}

/* The files of folder fd, recursively, as "file REL" lines. */
static void list_files(int fd, const char *rel, textbuf *b)
{
    const int dfd = dup(fd);
    DIR *d = dfd >= 0 ? fdopendir(dfd) : NULL;
    if (d)
        rewinddir(d);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char path[512];
        snprintf(path, sizeof path, "%s%s%.300s", rel, rel[0] ? "/" : "", e->d_name);
        struct stat st;
        if (fstatat(fd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0)
            continue;
        if (S_ISDIR(st.st_mode)) {
            int sub = openat(fd, e->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
            if (sub >= 0) {
                list_files(sub, path, b);
                close(sub);
            }
        } else {
            put(b, "file %s\n", path);
        }
    }
    if (d)
        closedir(d);
}

/* Write dir/.floqtrack-case: the study's hash, the case, its swept values, every file of the
 * folder and the headline figures (for cases.csv, exactly as they will be written). keep (may
 * be NULL) receives the record's text: a sweep's summary reads it from the scheduler's spool
 * instead of the folder (sched.c). */
static int write_record(const char *dir, const char *hash, size_t ci, const ft_study_case *sc,
                        const ft_run *run, char **keep, size_t *keep_len, char *err,
                        size_t errlen)
{
    textbuf b = {NULL, 0, 0, 0};
    put(&b, "floqtrack-case 1\nhash %s\ncase %zu\nname %s\n", hash, ci + 1, sc->name);
    for (size_t k = 0; k < sc->n_swept; k++) {
        char p[1024], v[4096];
        ft__record_escape(p, sizeof p, sc->swept_paths[k]);
        ft__record_escape(v, sizeof v, sc->swept_values[k]);
        put(&b, "swept %s\t%s\n", p, v);
    }
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
    if (fd >= 0) {
        list_files(fd, "", &b);
        close(fd);
    }
    for (size_t i = 0; run && i < ft_run_figure_count(run); i++) {
        const ft_figure *f = ft_run_figure(run, i);
        size_t rank;
        double key;
        char v[FT_FMT_DOUBLE_MAX + 1];
        ft_run_figure_order(run, i, &rank, &key);
        v[ft__fmt_double17(f->value, v)] = '\0';
        put(&b, "figure %zu %a %s %s\n", rank, key, f->name, v);
    }
    int rc = 0;
    char path[1200];
    snprintf(path, sizeof path, "%s/" FT_OUTDIR_RECORD, dir);
    if (b.bad) {
        snprintf(err, errlen, "out of memory");
        rc = FT_BATCH_NUMERIC;
    } else if (ft__output_write_text_atomic(path, b.s, b.len, err, errlen) != FT_OK) {
        rc = FT_BATCH_IO;
    }
    if (rc == 0 && keep) {
        *keep = b.s;
        *keep_len = b.len;
    } else {
        free(b.s);
    }
    return rc;
}

/* ---- one case ---------------------------------------------------------------------------- */

uint64_t ft__hash_seed(void)
{
    /* the version is part of every hash: another floqtrack may compute other results */
    uint64_t h = 1469598103934665603ull;
    for (const char *p = ft_version(); *p; p++)
        h = (h ^ (unsigned char)*p) * 1099511628211ull;
    return h;
}

void ft__hash_text(const char *text, size_t len, uint64_t h, char out[FT_OUTDIR_HASH_LEN + 1])
{
    for (size_t i = 0; i < len; i++)
        h = (h ^ (unsigned char)text[i]) * 1099511628211ull; /* FNV-1a, 64 bits */
    snprintf(out, FT_OUTDIR_HASH_LEN + 1, "%016llx", (unsigned long long)h);
}

static void study_hash(const ft_study *study, char out[FT_OUTDIR_HASH_LEN + 1])
{
    struct json_object *j = ft_study_json(study);
    size_t len = 0;
    const char *t = json_object_to_json_string_length(j, JSON_C_TO_STRING_PLAIN, &len);
    ft__hash_text(t ? t : "", t ? len : 0, ft__hash_seed(), out);
    json_object_put(j);
}

static int hash_line(const char *line, void *user)
{
    if (!strncmp(line, "hash ", 5))
        snprintf(user, FT_OUTDIR_HASH_LEN + 1, "%s", line + 5);
    return 0;
}

void ft__case_name(const ft__batch *r, size_t ci, char *buf, size_t len)
{
    if (r->is_sweep)
        snprintf(buf, len, "case-%03zu", ci + 1);
    else if (!r->is_compare)
        snprintf(buf, len, "%s", "");
    /* a variant's name is filled in by ft__do_case from the study */
}

/* A new string p a s b (NULL out of memory). */
static char *dup_cat(const char *p, const char *a, const char *s, const char *b)
{
    const size_t n[4] = {strlen(p), strlen(a), strlen(s), strlen(b)};
    char *out = malloc(n[0] + n[1] + n[2] + n[3] + 1);
    if (out) {
        memcpy(out, p, n[0]);
        memcpy(out + n[0], a, n[1]);
        memcpy(out + n[0] + n[1], s, n[2]);
        memcpy(out + n[0] + n[1] + n[2], b, n[3] + 1);
    }
    return out;
}

/* Input trouble is the user's (2), a stream refused is I/O (4), the rest numerical (1). */
static int exit_status(ft_status st)
{
    return st == FT_ERR_INVALID || st == FT_ERR_UNSUPPORTED || st == FT_ERR_STUDY ? FT_BATCH_USAGE
           : st == FT_ERR_IO                                                     ? FT_BATCH_IO
                                                                                 : FT_BATCH_NUMERIC;
}

static int compute(ft__batch *r, const ft_study_set *one, ft__case *c, int n_threads,
                   ft_run_progress_fn progress, void *pu, char *msg, size_t msglen)
{
    const ft_study *study = &one->cases[0].study;
    if (study->optimise || study->fit)
        return ft__optimise_case(r->o, one, r->tty && !r->is_sweep, c, msg, msglen);
    ft_run_stream stream = ft__stream_ops;
    stream.user = c;
    const ft_run_options opts = {.n_threads = n_threads, .layout_metrics = r->is_compare,
                                 .stream = &stream, .progress = progress,
                                 .progress_user = pu};
    const ft_status st = ft_run_case(&c->run, study, &opts);
    if (st != FT_OK) {
        snprintf(msg, msglen, "%s", ft_errmsg());
        return exit_status(st);
    }
    return 0;
}

/* Stage the folder of a computed case (and its optimum/), with plots, report page, run.json
 * and the record. */
static int stage_all(ft__batch *r, size_t ci, const ft_study_set *one, const ft__case *c,
                     const char *hash, double t_solve, ft__case_result *res, char *msg,
                     size_t msglen)
{
    const double t0 = ft__now_seconds();
    if (ft__outdir_stage(r->od, res->stage, sizeof res->stage, msg, msglen) != FT_OK)
        return FT_BATCH_IO;
    char *dir = ft__outdir_stage_path(r->od, res->stage);
    char *opt = dir ? dup_cat("", dir, "/optimum", "") : NULL;
    if (!dir || !opt) {
        free(dir);
        snprintf(msg, msglen, "out of memory");
        return FT_BATCH_NUMERIC;
    }
    const ft_study_case *sc = &one->cases[0];
    const int search = c->optimum_run != NULL;
    struct json_object *jmain = NULL, *jopt = NULL;
    int rc = stage_folder(dir, r, ci, one, c, search, &jmain, msg, msglen);
    if (rc == 0 && search) {
        if (mkdir(opt, 0755) != 0) {
            snprintf(msg, msglen, "cannot create '%s'", opt);
            rc = FT_BATCH_IO;
        } else {
            rc = stage_folder(opt, r, ci, one, c, 0, &jopt, msg, msglen);
        }
    }
    ft__plot_log *logs = calloc(2, sizeof *logs);
    if (!logs && rc == 0) {
        snprintf(msg, msglen, "out of memory");
        rc = FT_BATCH_NUMERIC;
    }
    const ft__plot_ctx x = {.study = &sc->study, .sc = sc, .o = r->o, .ci = ci,
                            .n_cases = r->n_cases};
    if (rc == 0 && !r->o->no_plot) {
        int bad = 0;
        if (search) {
            const ft__plot_ctx xo = {.study = &c->optimum_set.cases[0].study, .sc = sc,
                                     .o = r->o, .ci = ci, .n_cases = r->n_cases};
            bad += ft__render_search(dir, &x, c->opt, c->fit, &logs[0]);
            bad += ft__render_case(opt, &xo, c->optimum_run, &logs[1]);
        } else {
            bad += ft__render_case(dir, &x, c->run, &logs[0]);
        }
        res->plots_failed = bad > 0;
        if (bad >= FT__PLOTS_NO_SPACE) {
            snprintf(msg, msglen, "cannot write the plots into '%s': No space left on device",
                     r->o->outdir);
            rc = FT_BATCH_IO;
        }
    }
    char title[1024];
    ft__plot_title(&x, NULL, title, sizeof title);
    if (rc == 0 && search)
        rc = ft__finish_folder(opt, jopt, NULL, r->o, &logs[1], title, NULL, NULL, r->t_load,
                               t_solve, t0, msg, msglen);
    if (rc == 0)
        rc = ft__finish_folder(dir, jmain, NULL, r->o, &logs[0], title, NULL, NULL, r->t_load,
                               t_solve, t0, msg, msglen);
    json_object_put(jmain);
    json_object_put(jopt);
    free(logs);
    const ft_run *run = search ? c->optimum_run : c->run;
    if (rc == 0 && (r->is_sweep || r->is_compare))
        rc = write_record(dir, hash, ci, sc, run, r->spool ? &res->record : NULL,
                          &res->record_len, msg, msglen);
    else if (rc == 0 && search) /* the one case's optimum/ is a folder of its own */
        rc = write_record(opt, hash, ci, sc, run, NULL, NULL, msg, msglen);
    free(opt);
    free(dir);
    return rc;
}

/* The message of sweep case ci refused as it was built, and its swept values into res. */
static char *failed_sweep_case(const ft__batch *r, size_t ci, const char *msg, ft__case_result *res)
{
    char name[80], path[256], value[256];
    ft__case_name(r, ci, name, sizeof name);
    const size_t n = ft_study_plan_swept_text(r->plan, ci, 0, path, sizeof path, value,
                                              sizeof value);
    res->paths = calloc(n ? n : 1, sizeof *res->paths);
    res->values = calloc(n ? n : 1, sizeof *res->values);
    for (size_t k = 0; res->paths && res->values && k < n; k++) {
        (void)ft_study_plan_swept_text(r->plan, ci, k, path, sizeof path, value, sizeof value);
        res->paths[k] = ft__strdup(path);
        res->values[k] = ft__strdup(value);
        res->n_swept = k + 1;
    }
    return dup_cat("case ", name + 5, ": ", msg);
}

void ft__do_case(ft__batch *r, size_t ci, int n_threads, ft_run_progress_fn progress,
                 void *progress_user, ft__case_result *res)
{
    char msg[2048] = "";
    memset(res, 0, sizeof *res);
    res->ci = ci;
    ft_study_set one;
    ft_diag diag;
    if (ft_study_plan_case(r->plan, ci, &one, &diag) != FT_OK) {
        /* a case outside the sample validated up front, refused now: a failed case */
        ft_diag_format(&diag, msg, sizeof msg);
        res->rc = FT_BATCH_USAGE;
        res->message = r->is_sweep ? failed_sweep_case(r, ci, msg, res) : ft__strdup(msg);
        return;
    }
    const ft_study_case *sc = &one.cases[0];
    char hash[FT_OUTDIR_HASH_LEN + 1], name[80], old[FT_OUTDIR_HASH_LEN + 1] = "";
    study_hash(&sc->study, hash);
    ft__case_name(r, ci, name, sizeof name);
    if (r->is_compare)
        snprintf(name, sizeof name, "%s", sc->name);
    snprintf(res->folder, sizeof res->folder, "%s", name);
    if (r->o->resume && r->is_sweep &&
        ft__outdir_read_record(ft__outdir_fd(r->od), name, hash_line, old) == 0 &&
        !strcmp(old, hash)) {
        res->skipped = 1;
        ft_study_set_free(&one);
        return;
    }
    ft__case c;
    memset(&c, 0, sizeof c);
    const double t0 = ft__now_seconds();
    /* a case outside the sample that check and run validated up front: its memory budget now
     * (its study was validated as it was built; its plans are made by the run) */
    if (!ft_study_plan_sampled(r->plan, ci))
        res->rc = ft__batch_case_budget(r->o, &sc->study, ci, msg, sizeof msg);
    if (res->rc == 0)
        res->rc = compute(r, &one, &c, n_threads, progress, progress_user, msg, sizeof msg);
    const double t_solve = ft__now_seconds() - t0;
    if (res->rc == 0)
        res->rc = stage_all(r, ci, &one, &c, hash, t_solve, res, msg, sizeof msg);
    if (res->rc != 0) {
        if (res->stage[0])
            ft__outdir_remove_stage(r->od, res->stage);
        res->stage[0] = '\0';
        if (r->is_sweep)
            res->message = dup_cat("case ", name + 5, ": ", msg);
        else if (r->is_compare)
            res->message = dup_cat("variant ", name, ": ", msg);
        else
            res->message = ft__strdup(msg);
        res->paths = calloc(sc->n_swept ? sc->n_swept : 1, sizeof *res->paths);
        res->values = calloc(sc->n_swept ? sc->n_swept : 1, sizeof *res->values);
        for (size_t k = 0; res->paths && res->values && k < sc->n_swept; k++) {
            res->paths[k] = ft__strdup(sc->swept_paths[k]);
            res->values[k] = ft__strdup(sc->swept_values[k]);
            res->n_swept = k + 1;
        }
    } else if (!r->o->quiet) {
        char warn[FT__MAX_WARNINGS][FT__WARNING_LEN];
        const ft_study *ws = c.optimum_run ? &c.optimum_set.cases[0].study : &sc->study;
        const size_t n_warn = ft__case_warnings(ws, c.optimum_run ? c.optimum_run : c.run, warn,
                                                FT__MAX_WARNINGS);
        for (size_t i = 0; i < n_warn; i++)
            ft__eprint(r->o, FT_BATCH_MSG_WARNING, "floqtrack: warning: %s%s%s\n", name,
                       name[0] ? ": " : "", warn[i]);
        /* the headline figures, printed by the scheduler when the folder is committed */
        char *text = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&text, &len);
        if (f) {
            char *where = name[0] ? dup_cat("", ft__outdir_path(r->od), "/", name)
                                  : ft__strdup(ft__outdir_path(r->od));
            ft__print_case(f, where ? where : name, &sc->study, c.run, c.opt, c.fit,
                           c.optimum_run);
            free(where);
            fclose(f);
            res->report = text;
        }
    }
    if (res->rc == 0 && r->is_compare) {
        res->held = c.optimum_run ? c.optimum_run : c.run;
        if (c.optimum_run)
            c.optimum_run = NULL;
        else
            c.run = NULL;
    }
    ft__case_free(&c);
    ft_study_set_free(&one);
}
