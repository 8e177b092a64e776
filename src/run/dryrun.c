/* The dry run of a case (include/floqtrack/run.h, ft_run_check): every plan ft_run_case would
 * make, made and destroyed without sweeping, so that `floqtrack check` refuses what `run`
 * would refuse as bad input. A plan's message that does not start with a key path is put at
 * its analysis's section. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/moving_periodic.h"
#include "run/run_internal.h"
#include "util/error.h"
#include "util/util.h"

/* msg as "section: msg" unless it starts with a key path (a dotted word and ": "). */
static ft_status at_section(ft_status st, const char *section, const char *msg)
{
    if (st == FT_ERR_NOMEM)
        return ft__fail(st, "out of memory");
    const char *colon = strstr(msg, ": ");
    const size_t n = colon ? (size_t)(colon - msg) : 0;
    /* a key path: words of [a-z0-9_] joined by dots and indices (a file:line:col is not) */
    const int keyed = n > 0 && strspn(msg, "abcdefghijklmnopqrstuvwxyz0123456789_.[]") == n
                      && memchr(msg, '.', n);
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", msg);
    if (keyed)
        return ft__fail(FT_ERR_INVALID, "%s", copy);
    return ft__fail(FT_ERR_INVALID, "%s: %s", section, copy);
}

static ft_status check_bands(const ft_cell *cell, const ft_study *s)
{
    ft_bands_plan *p = NULL;
    const ft_status st = ft_bands_plan_create(&p, cell, &s->bands);
    ft_bands_plan_destroy(p);
    return st == FT_OK ? st : at_section(st, "analyses.bands", ft_errmsg());
}

/* One plan per load, as the analysis makes them (the loads with their responses). */
static ft_status check_receptance(const ft_cell *cell, const ft_study *s)
{
    const ft_study_receptance *r = &s->receptance;
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < r->n_load; i++) {
        const double x = ft_position_x(cell, &r->load_at[i]);
        double xr[FT_STUDY_MAX_RESPONSES];
        const size_t nr = r->n_resp ? r->n_resp : 1;
        for (size_t j = 0; j < nr; j++)
            xr[j] = x + (r->n_resp ? r->response_at[j] : 0.0);
        ft_receptance_plan *p = NULL;
        st = ft_receptance_plan_create_defects(&p, cell, s->defects, s->n_defects, &x, 1, xr, nr,
                                               r->f_max);
        ft_receptance_plan_destroy(p);
    }
    return st == FT_OK ? st : at_section(st, "analyses.receptance", ft_errmsg());
}

/* The periodic track at the lowest and the highest speed (the speeds are checked one by one:
 * the two ends of the grid are the ones that can fail). */
static ft_status check_moving(const ft_cell *cell, const ft_study *s)
{
    if (cell->continuous)
        return FT_OK;
    const double v[2] = {s->moving.speed_min, s->moving.speed_max};
    const ft_moving_periodic_request pr = {.speeds_m_s = v, .n_speeds = 2, .force_n = 1.0};
    char err[512] = "";
    const ft_status st = ft_moving_periodic_check_request(cell, &pr, err, sizeof err);
    return st == FT_OK ? st : at_section(st, "analyses.moving_load.speed", err);
}

/* The time-domain request of a study on its cell, as the runner makes it (run.c), the
 * defects into defs (FT_STUDY_MAX_DEFECTS of them). */
void ft__run_td_request(const ft_study *s, const ft_cell *cell, ft_time_domain_defect *defs,
                        ft_time_domain_request *rq)
{
    const ft_study_time_domain *t = &s->time_domain;
    memset(rq, 0, sizeof *rq);
    rq->speeds = t->speeds;
    rq->vehicle = t->vehicle;
    rq->rail_surface = t->surface;
    rq->track_length = t->track_length;
    rq->dt = t->dt;
    rq->f_max_hz = t->f_max;
    rq->omega_ref = 2.0 * M_PI * t->damping_frequency; /* 0: the module's choice per speed */
    rq->run_in_s = t->run_in;                          /* 0: the start rule per speed */
    ft_time_domain_defects_from_cell(cell, s->defects, s->n_defects, defs);
    rq->defects = defs;
    rq->n_defects = s->n_defects;
}

/* A measured profile read into prof and rq's surface (nothing to read: FT_OK); its errors
 * (FILE:LINE:COL of the profile) in err. */
ft_status ft__run_td_profile(const ft_study_time_domain *t, ft_time_domain_profile *prof,
                             ft_time_domain_request *rq, char *err, size_t errlen)
{
    memset(prof, 0, sizeof *prof);
    if (t->surface.kind != FT_TD_SURFACE_MEASURED || t->surface.profile_x)
        return FT_OK;
    const ft_status st = ft_time_domain_profile_read_csv(t->profile_file, prof, err, errlen);
    if (st != FT_OK)
        return st;
    rq->rail_surface.profile_x = prof->x;
    rq->rail_surface.profile_z = prof->z;
    rq->rail_surface.profile_n = prof->n;
    return FT_OK;
}

/* The plan of the finite track with the measured profile read (its file's errors name it). */
static ft_status check_time_domain(const ft_cell *cell, const ft_study *s)
{
    ft_time_domain_request rq;
    ft_time_domain_defect defs[FT_STUDY_MAX_DEFECTS];
    ft__run_td_request(s, cell, defs, &rq);
    ft_time_domain_profile prof;
    char err[1024] = "";
    ft_status st = ft__run_td_profile(&s->time_domain, &prof, &rq, err, sizeof err);
    if (st != FT_OK)
        return at_section(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID,
                          "analyses.time_domain.rail_surface.file", err);
    ft_time_domain_plan *p = NULL;
    st = ft_time_domain_plan_create(&p, cell, &rq);
    ft_time_domain_plan_destroy(p);
    ft_time_domain_profile_free(&prof);
    return st == FT_OK ? st : at_section(st, "analyses.time_domain", ft_errmsg());
}

ft_status ft_run_check(const ft_study *study)
{
    if (!study)
        return ft__fail(FT_ERR_INVALID, "ft_run_check: no study");
    ft__error_clear();
    if (study->rails == 2)
        return FT_OK; /* the loader made the two-rail plans (src/study/schema_track.c) */
    char err[512] = "";
    ft_cell cell;
    ft_status st = ft_study_build_cell(study, &cell, err, sizeof err);
    if (st != FT_OK)
        return ft__fail(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID, "%s", err);
    if (study->bands_enabled)
        st = check_bands(&cell, study);
    if (st == FT_OK && study->receptance_enabled)
        st = check_receptance(&cell, study);
    if (st == FT_OK && study->moving_enabled)
        st = check_moving(&cell, study);
    if (st == FT_OK && study->time_domain_enabled)
        st = check_time_domain(&cell, study);
    ft_cell_free(&cell);
    return st;
}
