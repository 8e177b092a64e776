/* floqtrack — the command-line tool: a case with an optimise: or fit: key. The library searches
 * (ft_optimise, ft_fit), the runner computes the optimum's full results; this file only wires
 * them to the case folder: the search's tables and optimum.yaml in the case folder, the
 * optimum's results in its optimum/ subfolder. */
#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch/batch.h"
#include "output/output.h"
#include "study/study_json.h"

/* A progress line on a terminal: evaluations and the best value so far. */
static void progress(size_t evaluation, double best, void *user)
{
    if (evaluation % 10 != 0)
        return;
    fprintf(stderr, "\r%s: evaluation %zu, best %.8g   ", (const char *)user, evaluation, best);
    fflush(stderr);
}

/* The overrides of case c: the command line's, then the case's swept values. */
static ft_override *case_overrides(const ft_batch_options *o, const ft_study_case *sc, size_t *n)
{
    ft_override *ov = calloc(o->n_overrides + sc->n_swept + 1, sizeof *ov);
    if (!ov)
        return NULL;
    memcpy(ov, o->overrides, o->n_overrides * sizeof *ov);
    for (size_t k = 0; k < sc->n_swept; k++) {
        ov[o->n_overrides + k].path = sc->swept_paths[k];
        ov[o->n_overrides + k].value = sc->swept_values[k];
    }
    *n = o->n_overrides + sc->n_swept;
    return ov;
}

int ft__optimise_case(const ft_batch_options *o, const ft_study_set *set, int tty, ft__case *out,
                      char *msg, size_t msglen)
{
    const ft_study *study = &set->cases[0].study;
    size_t n_base;
    ft_override *base = case_overrides(o, &set->cases[0], &n_base);
    if (!base) {
        snprintf(msg, msglen, "out of memory");
        return FT_BATCH_NUMERIC;
    }
    ft_study_file_source file = {o->study, base, n_base};
    const ft_study_source src = ft_study_source_file(&file);
    ft_status st;
    const ft_override *optimum;
    size_t n_optimum;
    if (study->optimise) {
        out->opt = calloc(1, sizeof *out->opt);
        st = out->opt ? ft_optimise(study->optimise, &src, tty ? progress : NULL,
                                    (void *)"optimise", out->opt)
                      : FT_ERR_NOMEM;
        if (st == FT_OK)
            st = ft_optimise_history_table(study->optimise, out->opt, &out->tables[0]);
        out->table_names[0] = "optimise_history.csv";
        out->n_tables = st == FT_OK;
        optimum = out->opt ? out->opt->optimum : NULL;
        n_optimum = out->opt ? out->opt->n_optimum : 0;
    } else {
        out->fit = calloc(1, sizeof *out->fit);
        st = out->fit ? ft_fit(study->fit, &src, tty ? progress : NULL, (void *)"fit", out->fit)
                      : FT_ERR_NOMEM;
        if (st == FT_OK)
            st = ft_fit_tables(study->fit, out->fit, out->tables);
        for (int i = 0; st == FT_OK && i < FT_FIT_N_TABLES; i++)
            out->table_names[i] = ft_fit_table_name(i);
        out->n_tables = st == FT_OK ? FT_FIT_N_TABLES : 0;
        optimum = out->fit ? out->fit->optimum : NULL;
        n_optimum = out->fit ? out->fit->n_optimum : 0;
    }
    if (tty)
        fputc('\n', stderr);
    /* the study at the optimum, and its full results */
    if (st == FT_OK) {
        ft_diag diag;
        st = src.study(src.user, optimum, n_optimum, &out->optimum_set, &diag);
        out->has_optimum_set = st == FT_OK;
        if (st != FT_OK)
            snprintf(msg, msglen, "the optimum: %s", diag.message);
    }
    if (st == FT_OK) {
        ft_study *s = &out->optimum_set.cases[0].study;
        const ft_run_options ro = {.layout_metrics = set->is_compare};
        st = ft_run_case(&out->optimum_run, s, &ro);
    }
    free(base);
    if (st != FT_OK) {
        if (!msg[0])
            snprintf(msg, msglen, "%s", ft_errmsg());
        return st == FT_ERR_INVALID || st == FT_ERR_UNSUPPORTED ? FT_BATCH_USAGE : FT_BATCH_NUMERIC;
    }
    return 0;
}

static struct json_object *keys_json(const ft_override *ov, size_t n)
{
    struct json_object *o = json_object_new_object();
    for (size_t i = 0; i < n; i++)
        json_object_object_add(o, ov[i].path, json_object_new_double_s(strtod(ov[i].value, NULL),
                                                                       ov[i].value));
    return o;
}

/* The run-record section of the search. */
static struct json_object *search_json(const ft_study *study, const ft__case *c)
{
    struct json_object *j = json_object_new_object();
    if (c->opt) {
        char name[96];
        ft_probe_name(&study->optimise->objective, name, sizeof name);
        json_object_object_add(j, "objective", json_object_new_string(name));
        json_object_object_add(j, "unit", json_object_new_string(ft_probe_unit(&study->optimise->objective)));
        json_object_object_add(j, "sense", json_object_new_string(
            study->optimise->target ? "target" : study->optimise->maximise ? "maximise" : "minimise"));
        json_object_object_add(j, "value", json_object_new_double(c->opt->objective));
        json_object_object_add(j, "optimum", keys_json(c->opt->optimum, c->opt->n_optimum));
        json_object_object_add(j, "algorithms", json_object_new_string(c->opt->algorithms));
        json_object_object_add(j, "evaluations", json_object_new_int64((int64_t)c->opt->n_evaluations));
        json_object_object_add(j, "stopped_by", json_object_new_string(ft_opt_stop_name(c->opt->stop)));
        json_object_object_add(j, "seconds", json_object_new_double(c->opt->seconds));
    } else {
        json_object_object_add(j, "ssr", json_object_new_double(c->fit->ssr));
        json_object_object_add(j, "residual_sigma", isfinite(c->fit->sigma)
                                   ? json_object_new_double(c->fit->sigma) : NULL);
        json_object_object_add(j, "residuals", json_object_new_int64((int64_t)c->fit->n_residuals));
        json_object_object_add(j, "optimum", keys_json(c->fit->optimum, c->fit->n_optimum));
        json_object_object_add(j, "evaluations", json_object_new_int64((int64_t)c->fit->n_evaluations));
        json_object_object_add(j, "stopped_by", json_object_new_string(ft_opt_stop_name(c->fit->stop)));
        json_object_object_add(j, "seconds", json_object_new_double(c->fit->seconds));
        json_object_object_add(j, "standard_errors", json_object_new_string(
            "s^2 (J^T J)^-1 of the free parameters at the optimum (docs/theory-optimise.md); "
            "empty for a parameter at a bound or one the data do not determine"));
    }
    return j;
}

int ft__stage_search(ft__stage *stage, const ft_study *study, const ft__case *c,
                     struct json_object *run, struct json_object *outputs, char *err,
                     size_t errlen)
{
    for (size_t i = 0; i < c->n_tables; i++) {
        if (ft__stage_table(stage, c->table_names[i], c->tables[i], err, errlen) != FT_OK)
            return FT_BATCH_IO;
        json_object_array_add(outputs, json_object_new_string(c->table_names[i]));
    }
    /* optimum.yaml: the study at the optimum, as JSON (YAML flow syntax): runnable as it is */
    struct json_object *yaml = ft_study_json(&c->optimum_set.cases[0].study);
    size_t len = 0;
    const char *text = json_object_to_json_string_length(
        yaml, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE, &len);
    char *copy = malloc(len + 96);
    int rc = copy ? 0 : FT_BATCH_NUMERIC;
    if (copy) {
        const int h = snprintf(copy, 96, "# the study at the optimum (floqtrack %s)\n", ft_version());
        memcpy(copy + h, text, len);
        copy[h + len] = '\n';
        if (ft__stage_text(stage, "optimum.yaml", copy, (size_t)h + len + 1, err, errlen)
            != FT_OK)
            rc = FT_BATCH_IO;
        json_object_array_add(outputs, json_object_new_string("optimum.yaml"));
    }
    free(copy);
    json_object_put(yaml);
    json_object_object_add(run, c->opt ? "optimise" : "fit", search_json(study, c));
    return rc;
}

void ft__search_free(ft__case *c)
{
    for (size_t i = 0; i < c->n_tables; i++)
        ft_table_destroy(c->tables[i]);
    if (c->opt)
        ft_optimise_result_free(c->opt);
    if (c->fit)
        ft_fit_result_free(c->fit);
    free(c->opt);
    free(c->fit);
    ft_run_destroy(c->optimum_run);
    if (c->has_optimum_set)
        ft_study_set_free(&c->optimum_set);
}
