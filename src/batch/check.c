/* floqtrack check, and the resource budget of check and run (docs/estimates.md): every case is
 * built, estimated (ft_run_estimate) and dry-run (ft_run_check), by check and by run before
 * it opens its output; a case beyond the memory budget, or a study beyond the work budget, is
 * refused as bad input at the key responsible. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch/batch.h"

static double budget_memory(const ft_batch_options *o)
{
    return o->max_memory > 0.0 ? o->max_memory : FT__BATCH_DEFAULT_MAX_MEMORY;
}

static double budget_work(const ft_batch_options *o)
{
    return o->max_work > 0.0 ? o->max_work : FT__BATCH_DEFAULT_MAX_WORK;
}

/* 19.4 GiB, 512 MiB, 3.1 KiB (the units of --max-memory) */
static void human_bytes(double b, char *buf, size_t len)
{
    static const char *const unit[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
    int u = 0;
    while (b >= 1024.0 && u < 5) {
        b /= 1024.0;
        u++;
    }
    snprintf(buf, len, "%.3g %s", b, unit[u]);
}

/* The message of a refused case at its key: "FILE:LINE:COL: key.path: what". */
static int refuse(const ft_batch_options *o, const ft_study_plan *plan, size_t ci,
                  const char *msg)
{
    ft_diag d;
    char line[2048];
    ft_study_plan_key_diag(plan, ci, msg, &d);
    ft_diag_format(&d, line, sizeof line);
    ft__say(o, FT_BATCH_MSG_ERROR, "%s", line);
    return FT_BATCH_USAGE;
}

/* The threads each case's analyses get (sched.c: --jobs workers, no more than the cases, share
 * the jobs; a single case gets them all): each thread holds its own solver. */
static int case_threads(const ft_batch_options *o, size_t n_cases)
{
    long jobs = o->jobs > 0 ? o->jobs : sysconf(_SC_NPROCESSORS_ONLN);
    jobs = jobs < 1 ? 1 : jobs;
    const long workers = n_cases > 1 ? (jobs < (long)n_cases ? jobs : (long)n_cases) : 1;
    return (int)(jobs / workers);
}

/* The estimate of case ci against the memory budget (printed by check); *work receives its
 * work. */
static int estimate_case(const ft_batch_options *o, const ft_study_plan *plan, size_t ci,
                         const ft_study *s, int print, double *work)
{
    ft_estimate e;
    char msg[1024], mem[32], lim[32];
    if (ft_run_estimate_threads(s, case_threads(o, ft_study_plan_count(plan)), &e) != FT_OK)
        return refuse(o, plan, ci, ft_errmsg());
    *work = e.work_ops;
    for (size_t i = 0; print && i < e.n_items; i++) {
        human_bytes(e.items[i].memory_bytes, mem, sizeof mem);
        ft__say(o, FT_BATCH_MSG_INFO, "  %-12s memory %-9s work %.2g operations (%s; %s)\n",
                e.items[i].analysis, mem, e.items[i].work_ops, e.items[i].memory_key,
                e.items[i].work_key);
    }
    human_bytes(e.memory_bytes, mem, sizeof mem);
    if (print)
        ft__say(o, FT_BATCH_MSG_INFO,
                "  estimate     memory %-9s work %.2g operations, about %.2g s on one core\n", mem,
                e.work_ops, e.work_ops / FT__OPS_PER_SECOND);
    if (e.memory_bytes > budget_memory(o)) {
        human_bytes(budget_memory(o), lim, sizeof lim);
        snprintf(msg, sizeof msg, "%s: case %zu needs about %s of memory, more than the budget "
                 "of %s (lower this key, or raise the budget with --max-memory SIZE)",
                 e.memory_key, ci + 1, mem, lim);
        return refuse(o, plan, ci, msg);
    }
    return 0;
}

/* The whole study's work against the work budget; worst: the case of the most work. */
static int check_work(const ft_batch_options *o, const ft_study_plan *plan, size_t worst,
                      size_t walked, double total, int print)
{
    const size_t n = ft_study_plan_count(plan);
    if (print && n > 1 && walked == n)
        ft__say(o, FT_BATCH_MSG_INFO,
                "total: work %.2g operations in %zu cases, about %.2g s on one core\n", total, n,
                total / FT__OPS_PER_SECOND);
    if (total <= budget_work(o))
        return 0;
    ft_study_set one;
    ft_diag d;
    if (ft_study_plan_case(plan, worst, &one, &d) != FT_OK)
        return FT_BATCH_USAGE;
    ft_estimate e;
    char msg[1024];
    const ft_status st = ft_run_estimate(&one.cases[0].study, &e);
    ft_study_set_free(&one);
    if (st != FT_OK)
        return refuse(o, plan, worst, ft_errmsg());
    char part[64] = "";
    if (walked < n)
        snprintf(part, sizeof part, " (its first %zu of %zu cases)", walked, n);
    snprintf(msg, sizeof msg, "%s: the study needs about %.2g operations%s, about %.2g s on one "
             "core, more than the budget of %.2g (lower this key%s, or raise the budget with "
             "--max-work N)", e.work_key, total, part, total / FT__OPS_PER_SECOND, budget_work(o),
             n > 1 ? " or use fewer cases" : "");
    return refuse(o, plan, worst, msg);
}

/* What check prints of a case's cell. */
static int describe(const ft_batch_options *o, const ft_study_plan *plan, size_t ci,
                    const ft_study *s)
{
    char err[512];
    if (s->rails == 2) {
        ft_track_cell cell;
        if (ft_study_build_track_cell(s, &cell, err, sizeof err) != FT_OK)
            return refuse(o, plan, ci, err);
        if (!o->quiet)
            ft__say(o, FT_BATCH_MSG_INFO,
                    "two rails, gauge %.6g m, %s layout, period %.6g m, %zu %s sleeper%s (%s)\n",
                    cell.gauge, ft_layout_kind_name(s->layout.kind), cell.period, cell.n_sleepers,
                    ft_sleeper_model_name(s->track.sleeper.model), cell.n_sleepers == 1 ? "" : "s",
                    ft_track_cell_symmetric(&cell) ? "symmetric: in-phase and out-of-phase "
                                                     "families"
                                                   : "asymmetric: the waves do not split");
        ft_track_cell_free(&cell);
        return 0;
    }
    ft_cell cell;
    if (ft_study_build_cell(s, &cell, err, sizeof err) != FT_OK)
        return refuse(o, plan, ci, err);
    if (!o->quiet)
        ft__say(o, FT_BATCH_MSG_INFO, "%s layout, period %.6g m, %zu support bod%s\n",
               ft_layout_kind_name(s->layout.kind), cell.period, cell.n_bodies,
               cell.n_bodies == 1 ? "y" : "ies");
    ft_cell_free(&cell);
    return 0;
}

/* check (print), or run's budget and dry run before anything is written (a case's bad input
 * is refused at its key, as check refuses it). */
static int walk(const ft_batch_options *o, const ft_study_plan *plan, int check)
{
    const int print = check && !o->quiet;
    const size_t n = ft_study_plan_count(plan);
    double total = 0.0, worst_work = -1.0;
    size_t worst = 0, walked = 0;
    int rc = 0;
    /* the walk stops where the work so far is beyond the budget: the study is refused then */
    for (size_t ci = 0; rc == 0 && ci < n && total <= budget_work(o); ci++) {
        ft_study_set one;
        ft_diag d;
        char line[2048];
        if (ft_study_plan_case(plan, ci, &one, &d) != FT_OK) {
            ft_diag_format(&d, line, sizeof line);
            ft__say(o, FT_BATCH_MSG_ERROR, "%s", line);
            return FT_BATCH_USAGE;
        }
        const ft_study *s = &one.cases[0].study;
        if (print && one.is_compare)
            ft__say(o, FT_BATCH_MSG_INFO, "variant %s: ", one.cases[0].name);
        else if (print)
            ft__say(o, FT_BATCH_MSG_INFO, "case %zu: %s: ", ci + 1, s->title);
        double work = 0.0;
        if (check)
            rc = describe(o, plan, ci, s);
        if (rc == 0)
            rc = estimate_case(o, plan, ci, s, print, &work);
        if (rc == 0 && ft_run_check(s) != FT_OK)
            rc = refuse(o, plan, ci, ft_errmsg());
        ft_study_set_free(&one);
        walked++;
        total += work;
        if (work > worst_work) {
            worst_work = work;
            worst = ci;
        }
    }
    if (rc == 0)
        rc = check_work(o, plan, worst, walked, total, print);
    return rc;
}

int ft__batch_check_plan(const ft_batch_options *o, const ft_study_plan *plan)
{
    const int rc = walk(o, plan, 1);
    if (rc == 0 && !o->quiet)
        ft__say(o, FT_BATCH_MSG_INFO, "%s: ok\n", o->study);
    return rc;
}

int ft__batch_budget(const ft_batch_options *o, const ft_study_plan *plan)
{
    return walk(o, plan, 0);
}
