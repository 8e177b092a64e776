/* floqtrack — the command-line tool: history streams, staging and committing the output folders,
 * run.json. Nothing is renamed into place until every file of every case is staged. */
#include <json-c/json.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "output/output.h"
#include "study/study_json.h"
#include "util/util.h"

/* ---- time-domain histories: rows go straight to a temporary file ---------------------------- */

static void *stream_open(void *user, const char *name, size_t n_cols, const char *const *cols)
{
    cli_case *c = user;
    if (c->n_streams == FT_STUDY_MAX_HISTORY)
        return NULL;
    cli_stream *s = &c->streams[c->n_streams];
    snprintf(s->name, sizeof s->name, "%s", name);
    s->file = tmpfile();
    if (!s->file)
        return NULL;
    c->n_streams++;
    for (size_t i = 0; i < n_cols; i++)
        fprintf(s->file, "%s%c", cols[i], i + 1 < n_cols ? ',' : '\n');
    return s;
}

static int stream_row(void *handle, const double *v)
{
    cli_stream *s = handle;
    char line[FT_TIME_DOMAIN_HISTORY_COLUMNS * FT_FMT_DOUBLE_MAX + 8];
    size_t n = 0;
    for (int i = 0; i < FT_TIME_DOMAIN_HISTORY_COLUMNS; i++) {
        n += ft_fmt_double17(v[i], line + n);
        line[n++] = i + 1 < FT_TIME_DOMAIN_HISTORY_COLUMNS ? ',' : '\n';
    }
    return fwrite(line, 1, n, s->file) == n ? 0 : -1;
}

static void stream_close(void *handle, int ok)
{
    cli_stream *s = handle;
    s->ok = ok && fflush(s->file) == 0 && !ferror(s->file);
}

const ft_run_stream cli_stream_ops = {stream_open, stream_row, stream_close, NULL};

void cli_case_free(cli_case *c)
{
    ft_run_destroy(c->run);
    for (size_t i = 0; i < c->n_streams; i++)
        fclose(c->streams[i].file);
    cli_search_free(c);
    memset(c, 0, sizeof *c);
}

static ft_status emit_stream(int fd, const void *ctx, char *err, size_t errlen)
{
    FILE *f = (FILE *)ctx;
    char buf[65536];
    size_t n;
    rewind(f);
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        if (ft_output_write_all(fd, buf, n) != 0) {
            snprintf(err, errlen, "cannot write a history file");
            return FT_ERR_IO;
        }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* ---- run.json ------------------------------------------------------------------------------- */

static struct json_object *run_header(const cli_options *o)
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

static struct json_object *timings(double t_load, double t_solve, double t_write)
{
    struct json_object *tm = json_object_new_object();
    json_object_object_add(tm, "load_s", json_object_new_double(t_load));
    json_object_object_add(tm, "analyses_s", json_object_new_double(t_solve));
    if (t_write >= 0.0)
        json_object_object_add(tm, "write_s", json_object_new_double(t_write));
    return tm;
}

static int stage_json(ft_stage *stage, struct json_object *j)
{
    char err[512];
    size_t len = 0;
    const char *text = json_object_to_json_string_length(
        j, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE, &len);
    char *copy = malloc(len + 2);
    if (!copy)
        return -1;
    memcpy(copy, text, len);
    copy[len] = '\n';
    const ft_status st = ft_stage_text(stage, "run.json", copy, len + 1, err, sizeof err);
    free(copy);
    if (st != FT_OK)
        fprintf(stderr, "floqtrack: %s\n", err);
    return st == FT_OK ? 0 : -1;
}

/* ---- staging -------------------------------------------------------------------------------- */

/* Stage one case's tables (and history streams) and its run.json into stage. */
static int stage_case(ft_stage *stage, const cli_case *c, struct json_object *run)
{
    char err[1024];
    struct json_object *outputs = json_object_new_array();
    json_object_object_add(run, "outputs", outputs);
    for (size_t i = 0; i < ft_run_table_count(c->run); i++) {
        const char *name;
        const ft_table *t = ft_run_table(c->run, i, &name);
        ft_status st = FT_ERR_IO;
        snprintf(err, sizeof err, "%s: no stream", name);
        if (t) {
            st = ft_stage_table(stage, name, t, err, sizeof err);
        } else {
            for (size_t k = 0; k < c->n_streams; k++)
                if (!strcmp(c->streams[k].name, name) && c->streams[k].ok)
                    st = ft_stage_emit(stage, name, emit_stream, c->streams[k].file, err,
                                       sizeof err);
        }
        if (st != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            return EXIT_NUMERIC;
        }
        json_object_array_add(outputs, json_object_new_string(name));
    }
    json_object_array_add(outputs, json_object_new_string("run.json"));
    /* the analyses' own sections of the run record */
    struct json_object *sections = json_tokener_parse(ft_run_json(c->run));
    if (!sections)
        return EXIT_NUMERIC;
    json_object_object_foreach(sections, key, val)
        json_object_object_add(run, key, json_object_get(val));
    json_object_put(sections);
    return 0;
}

/* The sweep or comparison summary into stage. */
static int stage_summary(ft_stage *stage, const cli_options *o, const ft_study_set *set,
                         const cli_case *cases, char **dirs, double t_load, double t_solve)
{
    char err[1024];
    ft_run **runs = calloc(set->n_cases, sizeof *runs);
    if (!runs)
        return EXIT_NUMERIC;
    for (size_t c = 0; c < set->n_cases; c++) /* a search's case: the optimum */
        runs[c] = cases[c].optimum_run ? cases[c].optimum_run : cases[c].run;
    const char *names[3];
    ft_table *t[3];
    size_t n = 0;
    ft_status st = ft_run_summary_tables(set, runs, &n, names, t);
    free(runs);
    if (st != FT_OK) {
        fprintf(stderr, "floqtrack: %s\n", ft_errmsg());
        return EXIT_NUMERIC;
    }
    for (size_t i = 0; i < n; i++) {
        if (st == FT_OK && (st = ft_stage_table(stage, names[i], t[i], err, sizeof err)) != FT_OK)
            fprintf(stderr, "floqtrack: %s\n", err);
        ft_table_destroy(t[i]);
    }
    struct json_object *top = run_header(o);
    struct json_object *list = json_object_new_array();
    for (size_t c = 0; c < set->n_cases; c++) {
        struct json_object *e = json_object_new_object();
        json_object_object_add(e, "case", json_object_new_int64((int64_t)c + 1));
        if (set->is_compare)
            json_object_object_add(e, "variant", json_object_new_string(set->cases[c].name));
        json_object_object_add(e, "folder", json_object_new_string(dirs[c]));
        json_object_object_add(e, "swept", swept(&set->cases[c]));
        json_object_array_add(list, e);
    }
    json_object_object_add(top, "cases", list);
    json_object_object_add(top, "timings", timings(t_load, t_solve, -1.0));
    const int rc = st == FT_OK && stage_json(stage, top) == 0 ? 0 : EXIT_NUMERIC;
    json_object_put(top);
    return rc;
}

/* The folder of case c: OUTDIR, OUTDIR/case-NNN or OUTDIR/<variant>. */
static char *case_dir(const cli_options *o, const ft_study_set *set, size_t c)
{
    const size_t len = strlen(o->outdir) + sizeof set->cases[c].name + 16;
    char *d = malloc(len);
    if (d && set->is_compare)
        snprintf(d, len, "%s/%s", o->outdir, set->cases[c].name);
    else if (d && set->is_sweep)
        snprintf(d, len, "%s/case-%03zu", o->outdir, c + 1);
    else if (d)
        snprintf(d, len, "%s", o->outdir);
    return d;
}

/* A case's run.json: the header, the case's place in a sweep, the study as understood. */
static struct json_object *case_json(const cli_options *o, const ft_study_set *set, size_t c,
                                     const ft_study *study)
{
    struct json_object *run = run_header(o);
    if (set->is_sweep || set->is_compare) {
        json_object_object_add(run, "case", json_object_new_int64((int64_t)c + 1));
        if (set->is_compare)
            json_object_object_add(run, "variant", json_object_new_string(set->cases[c].name));
        json_object_object_add(run, "swept", swept(&set->cases[c]));
    }
    json_object_object_add(run, "study", ft_study_json(study));
    return run;
}

/* Stage into dir (created) the tables and run.json of one run, or with search != NULL the
 * search's outputs of that case. */
static int stage_folder(const char *dir, ft_stage **stage, const cli_options *o,
                        const ft_study_set *set, size_t c, const cli_case *cc, int search,
                        double t_load, double t_solve, double t0)
{
    char err[1024];
    if (ft_output_mkdirs(dir, err, sizeof err) != FT_OK || !(*stage = ft_stage_create(dir))) {
        fprintf(stderr, "floqtrack: %s\n", err);
        return EXIT_NUMERIC;
    }
    const ft_study *study = search || !cc->optimum_run ? &set->cases[c].study
                                                       : &cc->optimum_set.cases[0].study;
    struct json_object *run = case_json(o, set, c, study);
    int rc;
    if (search) {
        struct json_object *outputs = json_object_new_array();
        json_object_object_add(run, "outputs", outputs);
        rc = cli_stage_search(*stage, study, cc, run, outputs);
        json_object_array_add(outputs, json_object_new_string("run.json"));
    } else {
        /* the run's own folder: the case's run, or a search's optimum (no streams) */
        cli_case view = {.run = cc->optimum_run ? cc->optimum_run : cc->run,
                         .n_streams = cc->optimum_run ? 0 : cc->n_streams};
        memcpy(view.streams, cc->streams, sizeof view.streams);
        rc = stage_case(*stage, &view, run);
    }
    if (rc == 0) {
        json_object_object_add(run, "timings", timings(t_load, t_solve, ft__now_seconds() - t0));
        rc = stage_json(*stage, run) == 0 ? 0 : EXIT_NUMERIC;
    }
    json_object_put(run);
    return rc;
}

/* The optimum folder of a search case. */
static char *optimum_dir(const char *dir)
{
    const size_t len = strlen(dir) + sizeof "/optimum";
    char *d = malloc(len);
    if (d)
        snprintf(d, len, "%s/optimum", dir);
    return d;
}

static int stage_all(const cli_options *o, const ft_study_set *set, const cli_case *cases,
                     char **dirs, ft_stage **stages, double t_load, double t_solve)
{
    char err[1024];
    const double t0 = ft__now_seconds();
    const size_t n = set->n_cases;
    if (ft_output_mkdirs(o->outdir, err, sizeof err) != FT_OK) {
        fprintf(stderr, "floqtrack: %s\n", err);
        return EXIT_NUMERIC;
    }
    for (size_t c = 0; c < n; c++) {
        if (!(dirs[c] = case_dir(o, set, c))) {
            fprintf(stderr, "floqtrack: out of memory\n");
            return EXIT_NUMERIC;
        }
        const int search = cases[c].optimum_run != NULL;
        int rc = stage_folder(dirs[c], &stages[c], o, set, c, &cases[c], search, t_load, t_solve,
                              t0);
        if (rc == 0 && search) {
            if (!(dirs[n + 1 + c] = optimum_dir(dirs[c])))
                return EXIT_NUMERIC;
            rc = stage_folder(dirs[n + 1 + c], &stages[n + 1 + c], o, set, c, &cases[c], 0,
                              t_load, t_solve, t0);
        }
        if (rc != 0)
            return rc;
    }
    if (!set->is_sweep && !set->is_compare)
        return 0;
    if (!(stages[n] = ft_stage_create(o->outdir)))
        return EXIT_NUMERIC;
    return stage_summary(stages[n], o, set, cases, dirs, t_load, t_solve);
}

int cli_write_all(const cli_options *o, const ft_study_set *set, cli_case *cases, double t_load,
                  double t_solve)
{
    char err[1024];
    const size_t n = set->n_cases, ns = 2 * n + 1;
    /* stages and folders: [c] the cases, [n] the summary, [n + 1 + c] a search's optimum */
    char **dirs = calloc(ns, sizeof *dirs);
    ft_stage **stages = calloc(ns, sizeof *stages);
    int rc = dirs && stages ? stage_all(o, set, cases, dirs, stages, t_load, t_solve)
                            : EXIT_NUMERIC;
    /* commit only when every file of every case is staged */
    for (size_t c = 0; c < ns && rc == 0; c++)
        if (stages[c] && ft_stage_commit(stages[c], err, sizeof err) != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            rc = EXIT_NUMERIC;
        }
    if (rc == 0 && !o->no_plot) {
        for (size_t c = 0; c < n; c++) {
            if (cases[c].optimum_run) {
                cli_render_search(dirs[c], &set->cases[c].study, &cases[c]);
                cli_render_case(dirs[n + 1 + c], set->cases[c].study.title,
                                cases[c].optimum_run);
            } else {
                cli_render_case(dirs[c], set->cases[c].study.title, cases[c].run);
            }
        }
        cli_render_summary(o->outdir, set);
    }
    for (size_t c = 0; rc == 0 && !o->quiet && c < n; c++)
        cli_print_case(dirs[c], &set->cases[c].study, &cases[c]);
    for (size_t c = 0; c < ns; c++) {
        if (stages)
            ft_stage_destroy(stages[c]);
        if (dirs)
            free(dirs[c]);
    }
    free(dirs);
    free(stages);
    return rc;
}
