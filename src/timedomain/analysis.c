/* The time-domain analysis of a study (time_domain_analysis.h): the speed sweep, the history
 * runs and the settlement of the ballast with the sweep again over the settled track. */
#include <stdlib.h>
#include <string.h>

#include "floqtrack/time_domain_analysis.h"
#include "timedomain/td_internal.h"
#include "util/error.h"
#include "util/util.h"
#include "util/parallel.h"

void ft_time_domain_defects_from_cell(const ft_cell *cell, const ft_defect *defects, size_t n,
                                      ft_time_domain_defect *out)
{
    for (size_t i = 0; i < n; i++) {
        const ft_defect *d = &defects[i];
        memset(&out[i], 0, sizeof out[i]);
        out[i].x = ft_sleeper_x(cell, d->sleeper);
        out[i].kind = d->kind == FT_DEFECT_HANGING   ? FT_TD_DEFECT_HANGING
                      : d->kind == FT_DEFECT_MISSING ? FT_TD_DEFECT_MISSING
                                                     : FT_TD_DEFECT_FRACTURED;
        out[i].settlement = d->gap;
        out[i].pad_factor = out[i].ballast_factor = d->stiffness_factor;
    }
}

void ft_time_domain_analysis_free(ft_time_domain_analysis *a)
{
    if (!a)
        return;
    FT__FREE_ALL(a->summary, a->settled, a->support_x_m, a->max_ballast_force_n, a->settlement_m,
                 a->gap_m);
    memset(a, 0, sizeof *a);
}

/* A failure of a plan's run: the plan's message under `what`. Input trouble keeps its status,
 * anything else is numerical (as the plan reports it). */
static ft_status plan_failure(ft_status st, const ft_time_domain_plan *plan, const char *what)
{
    ft__fail(st, "%s: %s", what, ft_time_domain_errmsg(plan));
    return st;
}

/* One sweep, its progress forwarded with its name. */
static ft_status sweep(ft_time_domain_plan *plan, const ft_time_domain_analysis_request *rq,
                       const char *what, ft_time_domain_summary *out)
{
    ft__named_progress p = {rq->progress, rq->progress_user, what};
    return ft_time_domain_run_all_progress(plan, rq->n_threads > 0 ? rq->n_threads : 2, out,
                                           rq->progress ? ft__named_progress_forward : NULL, &p);
}

/* History rows of run `index`, forwarded to the request's sink. */
typedef struct history_forward {
    const ft_time_domain_analysis_request *rq;
    size_t index;
} history_forward;

static int forward_row(const ft_time_domain_history_row *row, void *user)
{
    const history_forward *h = user;
    return h->rq->history(h->index, row, h->rq->history_user);
}

/* Hettler: the peak sleeper-ballast forces of a run at the settling speed give each sleeper's
 * settlement after N cycles; the uneven part becomes hanging-sleeper gaps (the sleepers the
 * wheel passes inside the result window, where every sleeper saw the full load), and the sweep
 * runs again over the settled track. */
static ft_status settle_and_rerun(const ft_cell *cell, const ft_time_domain_analysis_request *rq,
                                  ft_time_domain_plan *plan, ft_time_domain_analysis *a)
{
    const size_t n = a->plan.n_supports;
    a->support_x_m = calloc(n ? n : 1, sizeof *a->support_x_m);
    a->max_ballast_force_n = calloc(n ? n : 1, sizeof *a->max_ballast_force_n);
    a->settlement_m = calloc(n ? n : 1, sizeof *a->settlement_m);
    a->gap_m = calloc(n ? n : 1, sizeof *a->gap_m);
    ft_time_domain_defect *defs = calloc(n + rq->run.n_defects + 1, sizeof *defs);
    if (!a->support_x_m || !a->max_ballast_force_n || !a->settlement_m || !a->gap_m || !defs) {
        free(defs);
        return ft__fail(FT_ERR_NOMEM, "time_domain settlement: out of memory");
    }
    a->n_supports = n;
    ft_time_domain_summary sum;
    const double V = rq->settlement_speed * ft__td_unit_m_s(&rq->run.speeds);
    ft_status st = ft_time_domain_run_ballast(plan, V, &sum, a->max_ballast_force_n,
                                              a->support_x_m);
    if (st == FT_OK)
        st = ft_time_domain_hettler(a->max_ballast_force_n, n, rq->settlement_cycles, 0.0, 0.0,
                                    a->settlement_m);
    size_t i0 = 0, i1 = 0, nd = 0;
    while (i0 < n && a->support_x_m[i0] < a->plan.window_start)
        i0++;
    i1 = i0;
    while (i1 < n && a->support_x_m[i1] <= a->plan.window_end)
        i1++;
    if (st == FT_OK && i1 > i0)
        st = ft_time_domain_hanging_defects(a->support_x_m + i0, a->settlement_m + i0, i1 - i0,
                                            0.0, defs, &nd);
    if (st != FT_OK) {
        free(defs);
        return plan_failure(st == FT_ERR_INVALID ? st : FT_ERR_NUMERIC, plan,
                            "time_domain settlement");
    }
    for (size_t d = 0; d < nd; d++)
        for (size_t i = i0; i < i1; i++)
            if (a->support_x_m[i] == defs[d].x)
                a->gap_m[i] = defs[d].settlement;
    for (size_t d = 0; d < rq->run.n_defects; d++)
        defs[nd++] = rq->run.defects[d];
    ft_time_domain_request settled = rq->run;
    settled.defects = defs;
    settled.n_defects = nd;
    ft_time_domain_plan *p2 = NULL;
    st = ft_time_domain_plan_create(&p2, cell, &settled);
    if (st == FT_OK) {
        a->settled = calloc(a->n_speeds, sizeof *a->settled);
        st = a->settled ? sweep(p2, rq, "time domain, settled track", a->settled) : FT_ERR_NOMEM;
    }
    if (st != FT_OK)
        plan_failure(st == FT_ERR_INVALID || st == FT_ERR_UNSUPPORTED ? st : FT_ERR_NUMERIC, p2,
                     "time_domain over the settled track");
    ft_time_domain_plan_destroy(p2);
    free(defs);
    return st == FT_OK || st == FT_ERR_INVALID || st == FT_ERR_UNSUPPORTED ? st : FT_ERR_NUMERIC;
}

ft_status ft_time_domain_analyse(const ft_cell *cell, const ft_time_domain_analysis_request *rq,
                                 ft_time_domain_analysis *a)
{
    memset(a, 0, sizeof *a);
    ft__error_clear();
    a->speeds = rq->run.speeds;
    ft_time_domain_plan *plan = NULL;
    ft_status st = ft_time_domain_plan_create(&plan, cell, &rq->run);
    if (st != FT_OK) {
        plan_failure(st, plan, "time_domain");
        ft_time_domain_plan_destroy(plan);
        return st == FT_ERR_NOMEM || st == FT_ERR_NUMERIC ? st : FT_ERR_INVALID;
    }
    ft_time_domain_plan_info_get(plan, &a->plan);
    a->n_speeds = ft_time_domain_speed_count(&rq->run.speeds);
    a->summary = calloc(a->n_speeds ? a->n_speeds : 1, sizeof *a->summary);
    st = a->summary ? sweep(plan, rq, "time domain", a->summary) : FT_ERR_NOMEM;
    for (size_t h = 0; st == FT_OK && h < rq->n_history; h++) {
        ft_time_domain_summary sum;
        history_forward fw = {rq, h};
        const double V = rq->history_speeds[h] * ft__td_unit_m_s(&rq->run.speeds);
        st = ft_time_domain_run(plan, V, &sum, rq->history ? forward_row : NULL, &fw);
    }
    if (st != FT_OK)
        plan_failure(st, plan, "time_domain");
    if (st != FT_OK && st != FT_ERR_INVALID && st != FT_ERR_IO)
        st = st == FT_ERR_NOMEM ? st : FT_ERR_NUMERIC;
    if (st == FT_OK && rq->settlement)
        st = settle_and_rerun(cell, rq, plan, a);
    ft_time_domain_plan_destroy(plan);
    if (st != FT_OK)
        ft_time_domain_analysis_free(a);
    return st;
}
