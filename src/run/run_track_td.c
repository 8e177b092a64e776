/* The study runner for two rails in the time domain (run.h; docs/theory-two-rail-time-domain.md):
 * a study with track: {rails: 2} and analyses.time_domain runs the wheelset over the finite
 * two-rail track (ft_track_td_analyse): the tables contact_vs_speed.csv (two rows a speed, one
 * per wheel) and sleeper_vs_speed.csv (the observed sleepers: those with a defect, else the
 * one at the window's centre), the histories history_<speed>.csv (streamed or held), and the
 * run-record section time_domain. Both rails carry the study's rail_surface, or each its own
 * (rail_surface: [rail 0's, rail 1's]). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run/run_internal.h"
#include "util/error.h"

static int track_history_row(size_t index, const ft_track_td_history_row *row, void *user)
{
    ft__histories *h = user;
    ft_track_td_history_values(row, h->values);
    return ft__histories_row(h, index);
}

/* The column names of a history (one block of n x 64 bytes), then the tables or streams
 * (history.c). */
static ft_status track_histories_open(ft__histories *h, const ft_study_time_domain *t,
                                      const long *observe, size_t n_observe)
{
    const size_t n_cols = ft_track_td_history_n_columns(n_observe);
    char *text = malloc(n_cols * 64);
    const char **cols = malloc(n_cols * sizeof *cols);
    ft_status st = text && cols ? FT_OK : ft__fail(FT_ERR_NOMEM, "out of memory");
    for (size_t c = 0; st == FT_OK && c < n_cols; c++) {
        ft_track_td_history_column_name(observe, n_observe, c, text + 64 * c, 64);
        cols[c] = text + 64 * c;
    }
    if (st == FT_OK)
        st = ft__histories_open(h, t, n_cols, cols);
    free(text);
    free(cols);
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

/* The measured profiles of the rails (read by the CLI from their files: the study holds the
 * paths) into prof[] and rq's surfaces; both rails share one profile unless each has its
 * own. */
static ft_status read_profiles(const ft_study_time_domain *t, ft_track_td_request *rq,
                               ft_time_domain_profile prof[2])
{
    const char *file[2] = {t->profile_file, t->surface_per_rail ? t->profile_file_rail1
                                                                : t->profile_file};
    for (int r = 0; r < 2; r++) {
        ft_time_domain_surface *sf = &rq->surface[r];
        if (sf->kind != FT_TD_SURFACE_MEASURED || sf->profile_x)
            continue;
        const ft_time_domain_profile *use = &prof[0];
        if (r == 0 || t->surface_per_rail) {
            char err[1024];
            if (ft_time_domain_profile_read_csv(file[r], &prof[r], err, sizeof err) != FT_OK) {
                ft_time_domain_profile_free(&prof[0]);
                return ft__fail(FT_ERR_INVALID, "%s", err);
            }
            use = &prof[r];
        }
        sf->profile_x = use->x;
        sf->profile_z = use->z;
        sf->profile_n = use->n;
    }
    return FT_OK;
}

/* The two-rail time domain's run request of the study (the estimate builds it too). */
void ft__run_track_td_request(const ft_study *study, ft_track_td_request *rq)
{
    const ft_study_time_domain *t = &study->time_domain;
    memset(rq, 0, sizeof *rq);
    rq->speeds = t->speeds;
    rq->wheelset.side = t->vehicle;
    rq->surface[0] = t->surface;
    rq->surface[1] = t->surface_per_rail ? t->surface_rail1 : t->surface;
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
    if (t->run_in > 0.0) /* the two-rail module has no such request (tracktd/moving.c) */
        return ft__fail(FT_ERR_INVALID, "time_domain.run_in: one rail only (two rails run "
                        "max(2 periods, 0.3 s x V) before the window)");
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
    ft_time_domain_profile prof[2] = {{0, NULL, NULL}, {0, NULL, NULL}};
    ft_status st = read_profiles(t, &rq.run, prof);
    if (st != FT_OK)
        return st;
    /* the observed sleepers name the history's columns: the plan knows them */
    ft_track_td_plan *plan = NULL;
    st = ft_track_td_plan_create(&plan, cell, &rq.run);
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
    ft__histories h = {.stream = o->stream};
    if (st == FT_OK)
        st = track_histories_open(&h, t, observe, info.n_observe);
    free(observe);
    rq.history = track_history_row;
    rq.history_user = &h;
    ft_track_td_analysis res = {0};
    if (st == FT_OK)
        st = ft_track_td_analyse(cell, &rq, &res);
    ft_time_domain_profile_free(&prof[0]);
    ft_time_domain_profile_free(&prof[1]);
    ft_table *tt[FT_TRACK_TD_N_TABLES] = {NULL, NULL};
    if (st == FT_OK)
        st = ft_track_td_analysis_tables(&res, tt);
    for (int i = 0; i < FT_TRACK_TD_N_TABLES; i++) {
        if (st == FT_OK && tt[i])
            st = ft__run_add_table(run, ft_track_td_table_name(i), tt[i]);
        else
            ft_table_destroy(tt[i]);
    }
    const ft_status hs = ft__histories_close(&h, run, st == FT_OK);
    st = st == FT_OK ? hs : st;
    if (st == FT_OK)
        json_object_object_add(run->json, "time_domain", track_td_json(&res));
    ft_track_td_analysis_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}
