/* The study runner for two rails in the time domain (run.h; docs/theory-two-rail-time-domain.md):
 * a study with track: {rails: 2} and analyses.time_domain runs the wheelset over the finite
 * two-rail track (ft_track_td_analyse): the tables contact_vs_speed.csv (two rows a speed, one
 * per wheel) and sleeper_vs_speed.csv (the observed sleepers: those with a defect, else the
 * one at the window's centre), the histories history_<speed>.csv (streamed or held), and the
 * run-record section time_domain. Both rails carry the study's rail_surface. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run/run_internal.h"
#include "util/error.h"

/* The histories of the run: their tables (held) or stream handles, and the row buffer. */
typedef struct track_histories {
    const ft_run_stream *stream;
    size_t n, n_cols;
    char names[FT_STUDY_MAX_HISTORY][64];
    void *handle[FT_STUDY_MAX_HISTORY];
    ft_table *table[FT_STUDY_MAX_HISTORY];
    double *values;
} track_histories;

static int track_history_row(size_t index, const ft_track_td_history_row *row, void *user)
{
    track_histories *h = user;
    ft_track_td_history_values(row, h->values);
    if (h->stream)
        return h->stream->row(h->handle[index], h->values);
    return ft_table_add_row(h->table[index], h->values, NULL, NULL) == FT_OK ? 0 : -1;
}

/* The column names of a history (one block of n x 64 bytes) and the tables or streams. */
static ft_status track_histories_open(track_histories *h, const ft_study_time_domain *t,
                                      const long *observe, size_t n_observe)
{
    h->n_cols = ft_track_td_history_n_columns(n_observe);
    char *text = malloc(h->n_cols * 64);
    const char **cols = malloc(h->n_cols * sizeof *cols);
    ft_column_type *types = malloc(h->n_cols * sizeof *types);
    h->values = malloc(h->n_cols * sizeof *h->values);
    ft_status st = text && cols && types && h->values ? FT_OK : ft__fail(FT_ERR_NOMEM,
                                                                        "out of memory");
    for (size_t c = 0; st == FT_OK && c < h->n_cols; c++) {
        ft_track_td_history_column_name(observe, n_observe, c, text + 64 * c, 64);
        cols[c] = text + 64 * c;
        types[c] = FT_COL_DOUBLE;
    }
    for (h->n = 0; st == FT_OK && h->n < t->n_history; h->n++) {
        snprintf(h->names[h->n], sizeof h->names[0], "history_%g.csv", t->history[h->n]);
        if (h->stream) {
            h->handle[h->n] = h->stream->open(h->stream->user, h->names[h->n], h->n_cols, cols);
            if (!h->handle[h->n])
                st = ft__fail(FT_ERR_IO, "time_domain: cannot open the stream of %s",
                              h->names[h->n]);
        } else if (ft_table_create(&h->table[h->n], h->n_cols, cols, types) != FT_OK) {
            st = ft__fail(FT_ERR_NOMEM, "out of memory");
        }
    }
    free(text);
    free(cols);
    free(types);
    return st;
}

/* Close the streams (ok: the run succeeded), hand the tables to the run or destroy them. */
static ft_status track_histories_close(track_histories *h, ft_run *run, int ok)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < h->n; i++) {
        if (h->stream && h->handle[i])
            h->stream->close(h->handle[i], ok);
        if (ok && st == FT_OK)
            st = ft__run_add_table(run, h->names[i], h->table[i]);
        else
            ft_table_destroy(h->table[i]);
    }
    free(h->values);
    h->values = NULL;
    return st;
}

typedef struct progress_forward {
    const ft_run_options *o;
} progress_forward;

static void forward_progress(size_t done, size_t total, void *user)
{
    const progress_forward *f = user;
    f->o->progress("time domain", done, total, f->o->progress_user);
}

static struct json_object *track_td_json(const ft_track_td_analysis *a)
{
    struct json_object *o = json_object_new_object();
    const ft_track_td_plan_info *p = &a->plan;
    json_object_object_add(o, "rails", json_object_new_int(2));
    json_object_object_add(o, "families", json_object_new_string(
                                              p->split ? "symmetric and antisymmetric"
                                                       : "both rails in one system"));
    json_object_object_add(o, "track_length_m", ft__json_number(p->track_length));
    json_object_object_add(o, "n_sleepers", json_object_new_int64((int64_t)p->n_sleepers));
    json_object_object_add(o, "n_dofs", json_object_new_int64((int64_t)p->n_dofs));
    json_object_object_add(o, "element_max_m", ft__json_number(p->element_max));
    json_object_object_add(o, "f_max_hz", ft__json_number(p->f_max_hz));
    json_object_object_add(o, "dt_s", ft__json_number(p->dt_s));
    json_object_object_add(o, "window_m", json_object_new_array());
    json_object_array_add(json_object_object_get(o, "window_m"), ft__json_number(p->window_start));
    json_object_array_add(json_object_object_get(o, "window_m"), ft__json_number(p->window_end));
    struct json_object *obs = json_object_new_array();
    for (size_t i = 0; i < a->n_observe; i++)
        json_object_array_add(obs, json_object_new_int64(a->observe[i]));
    json_object_object_add(o, "observed_sleepers", obs);
    return o;
}

void ft__run_track_td_request(const ft_study *study, ft_track_td_request *rq)
{
    const ft_study_time_domain *t = &study->time_domain;
    memset(rq, 0, sizeof *rq);
    rq->speeds = t->speeds;
    rq->wheelset.side = t->vehicle;
    rq->surface[0] = rq->surface[1] = t->surface;
    rq->track_length = t->track_length;
    rq->dt = t->dt;
    rq->f_max_hz = t->f_max;
    rq->omega_ref = 2.0 * M_PI * t->damping_frequency; /* 0: the module's choice per speed */
    rq->defects = study->track_defects;
    rq->n_defects = study->n_defects;
}

ft_status ft__run_track_td(ft_run *run, const ft_track_cell *cell, const ft_study *study,
                           const ft_run_options *o)
{
    const ft_study_time_domain *t = &study->time_domain;
    ft_track_td_analysis_request rq;
    memset(&rq, 0, sizeof rq);
    ft__run_track_td_request(study, &rq.run);
    rq.n_history = t->n_history;
    rq.history_speeds = t->history;
    rq.n_threads = o->n_threads;
    progress_forward pf = {o};
    if (o->progress) {
        rq.progress = forward_progress;
        rq.progress_user = &pf;
    }
    ft_time_domain_profile prof = {0, NULL, NULL};
    if (t->surface.kind == FT_TD_SURFACE_MEASURED && !t->surface.profile_x) {
        char err[1024];
        if (ft_time_domain_profile_read_csv(t->profile_file, &prof, err, sizeof err) != FT_OK)
            return ft__fail(FT_ERR_INVALID, "%s", err);
        for (int r = 0; r < 2; r++) {
            rq.run.surface[r].profile_x = prof.x;
            rq.run.surface[r].profile_z = prof.z;
            rq.run.surface[r].profile_n = prof.n;
        }
    }
    /* the observed sleepers name the history's columns: the plan knows them */
    ft_track_td_plan *plan = NULL;
    ft_status st = ft_track_td_plan_create(&plan, cell, &rq.run);
    ft_track_td_plan_info info;
    long *observe = NULL;
    if (st == FT_OK) {
        ft_track_td_plan_info_get(plan, &info);
        observe = calloc(info.n_observe + 1, sizeof *observe);
        if (observe)
            ft_track_td_observed(plan, observe, NULL);
        else
            st = ft__fail(FT_ERR_NOMEM, "out of memory");
    } else {
        st = ft__fail(st, "time_domain: %s", ft_errmsg());
    }
    ft_track_td_plan_destroy(plan);
    track_histories h;
    memset(&h, 0, sizeof h);
    h.stream = o->stream;
    if (st == FT_OK)
        st = track_histories_open(&h, t, observe, info.n_observe);
    free(observe);
    rq.history = track_history_row;
    rq.history_user = &h;
    ft_track_td_analysis res;
    memset(&res, 0, sizeof res);
    if (st == FT_OK)
        st = ft_track_td_analyse(cell, &rq, &res);
    ft_time_domain_profile_free(&prof);
    ft_table *tt[FT_TRACK_TD_N_TABLES] = {NULL, NULL};
    if (st == FT_OK)
        st = ft_track_td_analysis_tables(&res, tt);
    for (int i = 0; i < FT_TRACK_TD_N_TABLES; i++) {
        if (st == FT_OK && tt[i])
            st = ft__run_add_table(run, ft_track_td_table_name(i), tt[i]);
        else
            ft_table_destroy(tt[i]);
    }
    const ft_status hs = track_histories_close(&h, run, st == FT_OK);
    st = st == FT_OK ? hs : st;
    if (st == FT_OK)
        json_object_object_add(run->json, "time_domain", track_td_json(&res));
    ft_track_td_analysis_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}
