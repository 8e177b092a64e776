/* The study runner (include/floqtrack/run.h): one case of a study in, its tables, figures and
 * run-record sections out. Each analysis is a library call of its own module; the runner only
 * turns the study's sections into their requests and collects what they return. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run/run_internal.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/util.h"

/* ---- the run object ----------------------------------------------------------------------- */

ft_status ft__run_add_table(ft_run *run, const char *name, ft_table *table)
{
    if (run->n_tables == run->cap_tables) {
        const size_t cap = run->cap_tables ? 2 * run->cap_tables : 16;
        ft_run_entry *t = realloc(run->tables, cap * sizeof *t);
        if (!t) {
            ft_table_destroy(table);
            return ft__fail(FT_ERR_NOMEM, "out of memory");
        }
        run->tables = t;
        run->cap_tables = cap;
    }
    ft_run_entry *e = &run->tables[run->n_tables++];
    snprintf(e->name, sizeof e->name, "%s", name);
    e->table = table;
    return FT_OK;
}

void ft_run_destroy(ft_run *run)
{
    if (!run)
        return;
    for (size_t i = 0; i < run->n_tables; i++)
        ft_table_destroy(run->tables[i].table);
    free(run->tables);
    free(run->figures);
    free(run->figure_keys);
    json_object_put(run->json);
    free(run->json_text);
    if (run->has_metrics)
        ft_layout_metrics_free(&run->metrics);
    free(run);
}

size_t ft_run_table_count(const ft_run *run) { return run ? run->n_tables : 0; }

const ft_table *ft_run_table(const ft_run *run, size_t i, const char **name)
{
    if (!run || i >= run->n_tables) {
        if (name)
            *name = NULL;
        return NULL;
    }
    if (name)
        *name = run->tables[i].name;
    return run->tables[i].table;
}

const ft_table *ft_run_find_table(const ft_run *run, const char *name)
{
    for (size_t i = 0; run && i < run->n_tables; i++)
        if (!strcmp(run->tables[i].name, name))
            return run->tables[i].table;
    return NULL;
}

size_t ft_run_figure_count(const ft_run *run) { return run ? run->n_figures : 0; }

const ft_figure *ft_run_figure(const ft_run *run, size_t i)
{
    return run && i < run->n_figures ? &run->figures[i] : NULL;
}

const ft_figure *ft_run_find_figure(const ft_run *run, const char *name)
{
    for (size_t i = 0; run && i < run->n_figures; i++)
        if (!strcmp(run->figures[i].name, name))
            return &run->figures[i];
    return NULL;
}

const char *ft_run_json(const ft_run *run)
{
    if (!run)
        return NULL;
    if (!run->json_text) {
        const char *text = json_object_to_json_string_ext(
            run->json, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE);
        ((ft_run *)run)->json_text = text ? ft__strdup(text) : NULL;
    }
    return run->json_text;
}

/* Add n tables of an analysis (taken over), skipping the NULL ones (not computed). */
static ft_status add_tables(ft_run *run, ft_table **t, size_t n, const char *(*name)(int))
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < n; i++) {
        if (st == FT_OK && t[i])
            st = ft__run_add_table(run, name((int)i), t[i]);
        else
            ft_table_destroy(t[i]);
        t[i] = NULL;
    }
    return st;
}

/* A failed analysis: input trouble stays what it is, everything else is numerical (out of
 * memory and a refused stream keep their codes). */
static ft_status analysis_status(ft_status st)
{
    return st == FT_ERR_INVALID || st == FT_ERR_UNSUPPORTED || st == FT_ERR_NOMEM
                   || st == FT_ERR_IO
               ? st
               : FT_ERR_NUMERIC;
}

/* ---- the analyses --------------------------------------------------------------------------- */

static const char *bands_table_name(int i)
{
    static const char *const names[3] = {"bands.csv", "band_edges.csv", "pinned_pinned.csv"};
    return names[i];
}

static ft_status run_bands(ft_run *run, const ft_cell *cell, const ft_study *study,
                           const ft_run_options *o)
{
    ft_bands_plan *plan = NULL;
    ft_bands_result res;
    memset(&res, 0, sizeof res);
    ft_bands_request rq = study->bands;
    rq.n_threads = o->n_threads;
    ft_status st = ft_bands_plan_create(&plan, cell, &rq);
    if (st == FT_OK)
        st = ft_bands_execute(plan, &res);
    if (st != FT_OK) {
        ft__fail(st == FT_ERR_INVALID ? st : analysis_status(st), "%s",
                 ft_bands_errmsg(plan));
        ft_bands_plan_destroy(plan);
        return st == FT_ERR_INVALID ? st : analysis_status(st);
    }
    ft_bands_plan_destroy(plan);
    ft_table *t[3];
    st = ft_bands_tables(&res, &t[0], &t[1], &t[2]);
    if (st == FT_OK)
        st = add_tables(run, t, 3, bands_table_name);
    if (st == FT_OK)
        st = ft__figures_bands(run, cell, &res);
    if (st == FT_OK)
        json_object_object_add(run->json, "bands", ft__json_bands(&res));
    ft_bands_result_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}

static ft_status run_receptance(ft_run *run, const ft_cell *cell, const ft_study *study,
                                const ft_run_options *o)
{
    const ft_study_receptance *sr = &study->receptance;
    const ft_receptance_request rq = {
        .f_min = sr->f_min, .f_max = sr->f_max, .points = sr->points,
        .log_spacing = sr->log_spacing, .n_load = sr->n_load, .load_at = sr->load_at,
        .n_resp = sr->n_resp, .response_offsets = sr->response_at,
        .tdr_load_offset = sr->tdr_load_at.kind == FT_POS_MIDSPAN   ? -1.0
                           : sr->tdr_load_at.kind == FT_POS_SUPPORT ? 0.0
                                                                    : sr->tdr_load_at.offset,
        .n_defects = study->n_defects, .defects = study->defects, .n_threads = o->n_threads};
    char msg[512] = "";
    ft_receptance_result res;
    ft_status st = ft_receptance_analyse(cell, &rq, &res, msg, sizeof msg);
    if (st != FT_OK)
        return ft__fail(st == FT_ERR_INVALID ? st : analysis_status(st), "%s", msg);
    ft_table *t[FT_RECEPTANCE_N_TABLES];
    st = ft_receptance_tables(&res, &rq, t);
    if (st == FT_OK)
        st = add_tables(run, t, FT_RECEPTANCE_N_TABLES, ft_receptance_table_name);
    if (st == FT_OK)
        st = ft__figures_receptance(run, &res);
    if (st == FT_OK)
        json_object_object_add(run->json, "receptance", ft__json_receptance(&res));
    ft_receptance_result_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}

static ft_status run_moving(ft_run *run, const ft_cell *cell, const ft_study *study,
                            const ft_run_options *o)
{
    const ft_study_moving *m = &study->moving;
    ft__named_progress pf = {o->progress, o->progress_user, "moving load (periodic track)"};
    const ft_moving_analysis_request rq = {
        .speed_min_m_s = m->speed_min, .speed_max_m_s = m->speed_max,
        .speed_points = m->speed_points, .f_min_hz = m->f_min, .f_max_hz = m->f_max,
        .f_points = m->f_points, .force_constant_n = m->F0, .force_n = m->F,
        .periodic_oscillating = m->periodic_oscillating, .n_threads = o->n_threads,
        .progress = o->progress ? ft__named_progress_forward : NULL, .progress_user = &pf,
        .loss_model = (ft_moving_loss_model)m->loss_model};
    ft_moving_analysis res;
    ft_status st = ft_moving_analyse(cell, &rq, &res);
    if (st != FT_OK)
        return st;
    ft_table *t[FT_MOVING_N_TABLES];
    st = ft_moving_analysis_tables(&res, t);
    if (st == FT_OK)
        st = add_tables(run, t, FT_MOVING_N_TABLES, ft_moving_table_name);
    if (st == FT_OK)
        st = ft__figures_moving(run, &res);
    if (st == FT_OK)
        json_object_object_add(run->json, "moving_load", ft__json_moving(&res, &rq));
    ft_moving_analysis_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}

/* ---- time-domain histories: streamed, or held as tables ------------------------------------- */

static int history_row(size_t index, const ft_time_domain_history_row *row, void *user)
{
    ft__histories *h = user;
    const double v[FT_TIME_DOMAIN_HISTORY_COLUMNS] = {row->t_s, row->x_m, row->contact_n,
                                                      row->w_rail_m, row->w_wheel_m};
    memcpy(h->values, v, sizeof v);
    return ft__histories_row(h, index);
}

static ft_status histories_open(ft__histories *h, const ft_study_time_domain *t)
{
    const char *cols[FT_TIME_DOMAIN_HISTORY_COLUMNS];
    for (int c = 0; c < FT_TIME_DOMAIN_HISTORY_COLUMNS; c++)
        cols[c] = ft_time_domain_history_column(c);
    return ft__histories_open(h, t, FT_TIME_DOMAIN_HISTORY_COLUMNS, cols);
}

static ft_status run_time_domain(ft_run *run, const ft_cell *cell, const ft_study *study,
                                 const ft_run_options *o)
{
    const ft_study_time_domain *t = &study->time_domain;
    ft_time_domain_analysis_request rq;
    memset(&rq, 0, sizeof rq);
    ft_time_domain_defect defs[FT_STUDY_MAX_DEFECTS];
    ft__run_td_request(study, cell, defs, &rq.run);
    rq.n_history = t->n_history;
    rq.history_speeds = t->history;
    rq.settlement = t->settlement;
    rq.settlement_cycles = t->settlement_cycles;
    rq.settlement_speed = t->settlement_speed;
    rq.n_threads = o->n_threads;
    rq.progress = o->progress;
    rq.progress_user = o->progress_user;
    /* TODO(issue 9): the loader reads the measured profile into the study (no I/O here). */
    ft_time_domain_profile prof;
    char err[1024] = "";
    if (ft__run_td_profile(t, &prof, &rq.run, err, sizeof err) != FT_OK)
        return ft__fail(FT_ERR_INVALID, "%s", err);
    ft__histories h = {.stream = o->stream};
    ft_status st = histories_open(&h, t);
    rq.history = history_row;
    rq.history_user = &h;
    ft_time_domain_analysis res = {0};
    if (st == FT_OK)
        st = ft_time_domain_analyse(cell, &rq, &res);
    ft_time_domain_profile_free(&prof);
    if (st != FT_OK) {
        ft__histories_close(&h, run, 0);
        return st;
    }
    ft_table *tt[FT_TIME_DOMAIN_N_TABLES];
    st = ft_time_domain_analysis_tables(&res, tt);
    if (st == FT_OK)
        st = add_tables(run, tt, FT_TIME_DOMAIN_N_TABLES, ft_time_domain_table_name);
    const ft_status hs = ft__histories_close(&h, run, st == FT_OK);
    st = st == FT_OK ? hs : st;
    if (st == FT_OK)
        st = ft__figures_time_domain(run, &res);
    if (st == FT_OK) {
        json_object_object_add(run->json, "time_domain", ft__json_time_domain(&res));
        json_object_object_add(run->json, "time_domain_contact", ft__json_contact(t));
    }
    ft_time_domain_analysis_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}

static ft_status run_crosscheck(ft_run *run, const ft_cell *cell, const ft_study *study,
                                const ft_run_options *o)
{
    char err[1024] = "";
    ft_crosscheck_result res;
    memset(&res, 0, sizeof res);
    ft__named_progress pf = {o->progress, o->progress_user, "crosscheck"};
    ft_status st = ft_crosscheck_run_progress(cell, &study->crosscheck, &res, err, sizeof err,
                                              o->progress ? ft__named_progress_forward : NULL,
                                              &pf);
    if (st != FT_OK)
        return ft__fail(st == FT_ERR_INVALID ? st : analysis_status(st), "%s", err);
    ft_table *t = NULL;
    st = ft_crosscheck_table(&res, &t);
    if (st == FT_OK)
        st = ft__run_add_table(run, "crosscheck.csv", t);
    if (st == FT_OK)
        st = ft__figures_crosscheck(run, &res);
    if (st == FT_OK)
        json_object_object_add(run->json, "crosscheck", ft__json_crosscheck(&res));
    ft_crosscheck_result_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}

static ft_status run_metrics(ft_run *run, const ft_cell *cell)
{
    char err[1024] = "";
    ft_status st = ft_layout_metrics_compute(cell, &run->metrics, err, sizeof err);
    if (st != FT_OK) {
        ft_layout_metrics_free(&run->metrics);
        return ft__fail(st == FT_ERR_INVALID ? st : analysis_status(st), "%s", err);
    }
    run->has_metrics = 1;
    return ft__figures_layout(run, &run->metrics);
}

/* One rail: every analysis on the study's cell. */
static ft_status run_one_rail(ft_run *run, const ft_study *study, const ft_run_options *o)
{
    char err[512] = "";
    ft_cell cell;
    ft_status st = ft_study_build_cell(study, &cell, err, sizeof err);
    if (st != FT_OK)
        return ft__fail(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID, "%s", err);
    st = ft__figures_track(run, &cell);
    if (st == FT_OK && study->bands_enabled)
        st = run_bands(run, &cell, study, o);
    if (st == FT_OK && study->receptance_enabled)
        st = run_receptance(run, &cell, study, o);
    if (st == FT_OK && study->moving_enabled)
        st = run_moving(run, &cell, study, o);
    if (st == FT_OK && study->time_domain_enabled)
        st = run_time_domain(run, &cell, study, o);
    if (st == FT_OK && study->crosscheck_enabled)
        st = run_crosscheck(run, &cell, study, o);
    if (st == FT_OK && o->layout_metrics)
        st = run_metrics(run, &cell);
    ft_cell_free(&cell);
    return st;
}

ft_status ft_run_case(ft_run **out, const ft_study *study, const ft_run_options *options)
{
    if (!out)
        return ft__fail(FT_ERR_INVALID, "ft_run_case: no result pointer");
    *out = NULL;
    if (!study)
        return ft__fail(FT_ERR_INVALID, "ft_run_case: no study");
    ft__error_clear();
    ft_run_options o;
    memset(&o, 0, sizeof o);
    if (options)
        o = *options;
    if (o.n_threads <= 0)
        o.n_threads = 2;
    ft_run *run = calloc(1, sizeof *run);
    if (!run || !(run->json = json_object_new_object())) {
        free(run);
        return ft__fail(FT_ERR_NOMEM, "out of memory");
    }
    /* two rails: the bands and the receptance of the track cross-section (run_track.c; the
     * layout metrics of a comparison are one-rail figures) */
    ft_status st = study->rails == 2 ? ft__run_track(run, study, &o) : run_one_rail(run, study, &o);
    if (st == FT_OK) {
        ft__run_sort_figures(run);
        json_object_object_add(run->json, "figures", ft__json_figures(run));
    }
    if (st != FT_OK) {
        ft_run_destroy(run);
        return ft__fail_status(st);
    }
    *out = run;
    return FT_OK;
}
