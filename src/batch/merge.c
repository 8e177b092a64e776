/* floqtrack — the command-line tool: merge the output folders of the shards of one sweep
 * (`floqtrack run STUDY -o OUT_K --shard K/N`, e.g. the tasks of a Slurm job array) into one:
 * every shard's case folders are moved into OUTDIR (rename(2): the shards must be on its file
 * system) and the sweep's summary is written from the case records, byte for byte what one
 * serial run writes. The shards must be 1/N .. N/N of the same study (its hash).
 */
#include <json-c/json.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "batch/batch.h"
#include "util/util.h"

static const char *jstr(struct json_object *o, const char *key)
{
    struct json_object *v;
    return json_object_object_get_ex(o, key, &v) ? json_object_get_string(v) : NULL;
}

/* The failures a shard's run.json lists, into r (in case order). */
static void read_failures(ft__batch *r, struct json_object *top)
{
    struct json_object *failed;
    if (!json_object_object_get_ex(top, "failed", &failed))
        return;
    for (size_t i = 0; i < json_object_array_length(failed); i++) {
        struct json_object *e = json_object_array_get_idx(failed, i), *v, *sw;
        if (!json_object_object_get_ex(e, "case", &v))
            continue;
        const int64_t c = json_object_get_int64(v);
        if (c < 1 || (size_t)c > r->n_cases)
            continue;
        ft__case_failure *f = calloc(1, sizeof *f);
        if (!f)
            return;
        f->ci = (size_t)c - 1;
        f->message = ft__strdup(jstr(e, "error") ? jstr(e, "error") : "failed");
        if (json_object_object_get_ex(e, "swept", &sw)) {
            const size_t n = (size_t)json_object_object_length(sw);
            f->paths = calloc(n ? n : 1, sizeof *f->paths);
            f->values = calloc(n ? n : 1, sizeof *f->values);
            json_object_object_foreach(sw, key, val) if (f->paths && f->values)
            {
                f->paths[f->n_swept] = ft__strdup(key);
                f->values[f->n_swept++] = ft__strdup(json_object_get_string(val));
            }
        }
        r->status[f->ci] = CASE_FAILED;
        r->n_failed++;
        ft__case_failure **p = &r->failures;
        while (*p && (*p)->ci < f->ci)
            p = &(*p)->next;
        f->next = *p;
        *p = f;
    }
}

/* Move the case folders of one shard into OUTDIR. */
static int move_cases(ft__batch *r, const char *shard, struct json_object *top, char *err,
                      size_t errlen)
{
    struct json_object *cases;
    if (!json_object_object_get_ex(top, "cases", &cases))
        return 0;
    for (size_t i = 0; i < json_object_array_length(cases); i++) {
        struct json_object *e = json_object_array_get_idx(cases, i), *v;
        if (!json_object_object_get_ex(e, "case", &v))
            continue;
        const int64_t c = json_object_get_int64(v);
        if (c < 1 || (size_t)c > r->n_cases || r->status[c - 1] == CASE_FAILED)
            continue;
        char from[2048], name[40];
        snprintf(name, sizeof name, "case-%03lld", (long long)c);
        snprintf(from, sizeof from, "%s/%s", shard, name);
        struct stat st;
        if (lstat(from, &st) == 0 && S_ISDIR(st.st_mode)) {
            char stage[32];
            /* through a staging folder: a merge again replaces the case folder whole */
            if (ft__outdir_stage(r->od, stage, sizeof stage, err, errlen) != FT_OK)
                return FT_BATCH_IO;
            char *sp = ft__outdir_stage_path(r->od, stage);
            const int moved = sp && rmdir(sp) == 0 && rename(from, sp) == 0;
            free(sp);
            if (!moved || ft__outdir_commit_dir(r->od, stage, name, err, errlen) != FT_OK) {
                if (!moved)
                    snprintf(err, errlen, "cannot move '%.900s' into '%.900s' (the shards must be on "
                             "its file system)", from, r->o->outdir);
                return FT_BATCH_IO;
            }
        } else if (ft__outdir_read_record(ft__outdir_fd(r->od), name, NULL, NULL) != 0) {
            snprintf(err, errlen, "'%.900s' is missing (and not in '%.900s' from an earlier merge)",
                     from, r->o->outdir);
            return FT_BATCH_IO;
        }
        r->status[c - 1] = CASE_DONE;
        r->n_done++;
    }
    return 0;
}

/* Read the run.json of every shard; check they are the shards 1..N of one study. */
static int read_shards(const ft_batch_options *o, struct json_object **tops, size_t *n_cases,
                       char *hash, char *err, size_t errlen)
{
    size_t n_shards = 0;
    unsigned char *seen = NULL;
    for (size_t i = 0; i < o->n_inputs; i++) {
        char path[2048];
        snprintf(path, sizeof path, "%s/run.json", o->inputs[i]);
        tops[i] = json_object_from_file(path);
        const char *sh = tops[i] ? jstr(tops[i], "shard") : NULL;
        const char *h = tops[i] ? jstr(tops[i], "study_hash") : NULL;
        struct json_object *nc;
        size_t k = 0, n = 0;
        if (!sh || !h || sscanf(sh, "%zu/%zu", &k, &n) != 2 ||
            !json_object_object_get_ex(tops[i], "n_cases", &nc)) {
            snprintf(err, errlen, "'%.900s' is not the output of a sweep run with --shard", path);
            free(seen);
            return FT_BATCH_USAGE;
        }
        if (i == 0) {
            n_shards = n;
            *n_cases = (size_t)json_object_get_int64(nc);
            snprintf(hash, FT_OUTDIR_HASH_LEN + 1, "%s", h);
            seen = calloc(n + 1, 1);
        }
        if (!seen || n != n_shards || strcmp(h, hash) != 0 || k < 1 || k > n || seen[k]) {
            snprintf(err, errlen, "'%s': shard %s is not one of the other shards' sweep "
                     "(another study, another N, or given twice)", o->inputs[i], sh);
            free(seen);
            return FT_BATCH_USAGE;
        }
        seen[k] = 1;
    }
    free(seen);
    if (o->n_inputs != n_shards) {
        snprintf(err, errlen, "%zu shards given, the sweep has %zu", o->n_inputs, n_shards);
        return FT_BATCH_USAGE;
    }
    return 0;
}

/* The study's title and swept keys, from a case's run.json (for the summary plot). */
static void title_from(const ft_batch_options *o, struct json_object *top, char *title, size_t len,
                       char *swept, size_t swept_len)
{
    struct json_object *cases, *study;
    if (!json_object_object_get_ex(top, "cases", &cases) || !json_object_array_length(cases))
        return;
    const char *folder = jstr(json_object_array_get_idx(cases, 0), "folder");
    char path[2048];
    snprintf(path, sizeof path, "%s/%s/run.json", o->outdir, folder ? folder : "");
    struct json_object *run = json_object_from_file(path);
    if (run && json_object_object_get_ex(run, "study", &study) && jstr(study, "title"))
        snprintf(title, len, "%s", jstr(study, "title"));
    struct json_object *sw;
    if (run && json_object_object_get_ex(run, "swept", &sw) && json_object_is_type(sw, json_type_object)) {
        json_object_object_foreach(sw, key, val) {
            (void)val;
            const size_t n = strlen(swept);
            snprintf(swept + n, swept_len - n, "%s%s", n ? " " : "", key);
        }
    }
    json_object_put(run);
}

int ft_batch_merge(const ft_batch_options *o)
{
    char err[2048] = "";
    struct json_object **tops = calloc(o->n_inputs, sizeof *tops);
    ft_batch_options mo = *o;
    ft__batch r;
    memset(&r, 0, sizeof r);
    r.o = &mo;
    r.is_sweep = 1;
    r.n_ranks = 1;
    r.t_start = ft__now_seconds();
    int rc = tops ? read_shards(o, tops, &r.n_cases, r.set_hash, err, sizeof err) : FT_BATCH_NUMERIC;
    if (rc == 0) {
        /* the run record's header: the study file and overrides the shards ran */
        mo.study = jstr(tops[0], "study_file") ? jstr(tops[0], "study_file") : "";
        mo.overrides = NULL;
        mo.n_overrides = 0;
        mo.shard_n = 0;
        r.status = calloc(r.n_cases ? r.n_cases : 1, 1);
        if (!r.status)
            rc = FT_BATCH_NUMERIC;
    }
    if (rc == 0 && ft__outdir_open(&r.od, o->outdir, 1, err, sizeof err) != FT_OK)
        rc = FT_BATCH_IO;
    if (rc == 0 && ft__outdir_check(r.od, r.set_hash, ft__writes, &r, o->force, err, sizeof err)
        != FT_OK)
        rc = FT_BATCH_IO;
    ft__output_set_batched_sync(1);
    for (size_t i = 0; rc == 0 && i < o->n_inputs; i++)
        read_failures(&r, tops[i]);
    for (size_t i = 0; rc == 0 && i < o->n_inputs; i++)
        rc = move_cases(&r, o->inputs[i], tops[i], err, sizeof err);
    r.n_total = r.n_cases;
    if (rc == 0) {
        title_from(o, tops[0], r.title, sizeof r.title, r.swept, sizeof r.swept);
        (void)fsync(ft__outdir_fd(r.od));
        rc = ft__write_summary(&r);
        err[0] = '\0';
    }
    if (rc == 0 && r.n_done + r.n_failed < r.n_cases) {
        snprintf(err, sizeof err, "%zu of %zu cases are in no shard's output (run them "
                 "again with --resume)", r.n_cases - r.n_done - r.n_failed, r.n_cases);
        rc = FT_BATCH_CASES;
    } else if (rc == 0 && r.n_failed) {
        rc = FT_BATCH_CASES;
    } else if (rc == 0 && r.plots_failed) {
        rc = FT_BATCH_PLOTS;
    }
    if (err[0])
        ft__eprint("floqtrack: merge: %s\n", err);
    ft__outdir_close(r.od, rc != 0 && rc != FT_BATCH_CASES && rc != FT_BATCH_PLOTS);
    for (size_t i = 0; tops && i < o->n_inputs; i++)
        json_object_put(tops[i]);
    free(tops);
    ft__case_failures_free(r.failures);
    free(r.status);
    return rc;
}
