/* floqtrack check, and the resource budget of check and run (docs/estimates.md): every case of
 * a study of up to FT_STUDY_PLAN_ALL cases (a sample of a larger sweep, walk_sample) is built,
 * estimated (ft_run_estimate) and dry-run (ft_run_check), by check and by run before it opens
 * its output; a case beyond the memory budget, or a study beyond the work budget, is refused
 * as bad input at the key responsible. */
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

/* Is case ci's estimate beyond the memory budget? msg then says so, at the key responsible. */
static int over_memory(const ft_batch_options *o, const ft_estimate *e, size_t ci, char *msg,
                       size_t len)
{
    char mem[32], lim[32];
    if (e->memory_bytes <= budget_memory(o))
        return 0;
    human_bytes(e->memory_bytes, mem, sizeof mem);
    human_bytes(budget_memory(o), lim, sizeof lim);
    snprintf(msg, len, "%s: case %zu needs about %s of memory, more than the budget of %s "
             "(lower this key, or raise the budget with --max-memory SIZE)", e->memory_key,
             ci + 1, mem, lim);
    return 1;
}

/* The estimate of case ci against the memory budget (printed by check); *work receives its
 * work. */
static int estimate_case(const ft_batch_options *o, const ft_study_plan *plan, size_t ci,
                         const ft_study *s, int print, double *work)
{
    ft_estimate e;
    char msg[1024], mem[32];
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
    if (over_memory(o, &e, ci, msg, sizeof msg))
        return refuse(o, plan, ci, msg);
    return 0;
}

int ft__batch_case_budget(const ft_batch_options *o, const ft_study *s, size_t ci, char *msg, size_t len)
{
    ft_estimate e;
    if (ft_run_estimate(s, &e) != FT_OK) {
        snprintf(msg, len, "%s", ft_errmsg());
        return FT_BATCH_USAGE;
    }
    return over_memory(o, &e, ci, msg, len) ? FT_BATCH_USAGE : 0;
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

/* One case of the walk: built, described (check), estimated, dry-run; *work its work. */
static int walk_case(const ft_batch_options *o, const ft_study_plan *plan, size_t ci, int check,
                     int print, double *work)
{
    ft_study_set one;
    ft_diag d;
    char line[2048];
    *work = 0.0;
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
    int rc = check ? describe(o, plan, ci, s) : 0;
    if (rc == 0)
        rc = estimate_case(o, plan, ci, s, print, work);
    if (rc == 0 && ft_run_check(s) != FT_OK)
        rc = refuse(o, plan, ci, ft_errmsg());
    ft_study_set_free(&one);
    return rc;
}

/* A product sweep beyond FT_STUDY_PLAN_ALL cases: only the sample of ft_study_plan_open (every
 * value of each key once, with the other keys at their first values; the last case) and the
 * most expensive case are walked, so that the cost does not grow with the product. The work
 * of the whole sweep is taken as separable: each key scales the work of the first case by a
 * factor of its own (the work of an analysis is a product of counts: frequencies, degrees of
 * freedom, speeds), and the most expensive case has each key at its costliest value. Every
 * case is validated again, and its memory estimated, just before it runs (ft__do_case). */
static int walk_sample(const ft_batch_options *o, const ft_study_plan *plan, int check, int print,
                       size_t n_axes)
{
    const size_t n = ft_study_plan_count(plan);
    size_t *len = calloc(n_axes, sizeof *len), *best = calloc(n_axes, sizeof *best);
    double *sum = calloc(n_axes, sizeof *sum), *top = calloc(n_axes, sizeof *top);
    double w0 = 0.0, w_max = 0.0, w;
    size_t walked = 0, worst = 0, stride = 1;
    int rc = len && best && sum && top ? 0 : FT_BATCH_NUMERIC;
    if (rc == 0)
        (void)ft_study_plan_axes(plan, len, n_axes);
    for (size_t ci = 0; rc == 0 && ci < n; ci = ft_study_plan_next_sampled(plan, ci)) {
        rc = walk_case(o, plan, ci, check, print, &w);
        walked++;
        w_max = w > w_max ? w : w_max;
        size_t away = 0, n_away = 0, idx = 0;
        stride = 1;
        for (size_t j = n_axes; j-- > 0; stride *= len[j])
            if (ci / stride % len[j] != 0) {
                away = j;
                idx = ci / stride % len[j];
                n_away++;
            }
        if (n_away == 0)
            w0 = w;
        else if (n_away == 1 && (sum[away] += w, w > top[away])) {
            top[away] = w;
            best[away] = idx;
        }
    }
    stride = 1;
    for (size_t j = n_axes; rc == 0 && j-- > 0; stride *= len[j])
        worst += top[j] > w0 ? best[j] * stride : 0;
    if (rc == 0 && !ft_study_plan_sampled(plan, worst)) {
        rc = walk_case(o, plan, worst, check, print, &w);
        walked++;
        w_max = w > w_max ? w : w_max;
    }
    double total = w0;
    for (size_t j = 0; j < n_axes; j++)
        total *= w0 > 0.0 ? (w0 + sum[j]) / w0 : 1.0;
    if (!(w0 > 0.0))
        total = (double)n * w_max;
    free(len);
    free(best);
    free(sum);
    free(top);
    if (rc == 0 && print)
        ft__say(o, FT_BATCH_MSG_INFO, "validated %zu of %zu cases up front (every value of each swept key, the last "
                "case, the most expensive); the others are validated just before they run\n"
                "total: work about %.2g operations in %zu cases (each swept key scaling the "
                "work by a factor of its own), about %.2g s on one core\n",
                walked, n, total, n, total / FT__OPS_PER_SECOND);
    return rc == 0 ? check_work(o, plan, worst, n, total, 0) : rc;
}

/* check (print), or run's budget and dry run before anything is written (a case's bad input
 * is refused at its key, as check refuses it). */
static int walk(const ft_batch_options *o, const ft_study_plan *plan, int check)
{
    const int print = check && !o->quiet;
    const size_t n = ft_study_plan_count(plan);
    const size_t n_axes = ft_study_plan_axes(plan, NULL, 0);
    if (n > FT_STUDY_PLAN_ALL && n_axes > 0)
        return walk_sample(o, plan, check, print, n_axes);
    double total = 0.0, worst_work = -1.0;
    size_t worst = 0, walked = 0;
    int rc = 0;
    /* the walk stops where the work so far is beyond the budget: the study is refused then */
    for (size_t ci = 0; rc == 0 && ci < n && total <= budget_work(o); ci++) {
        double work = 0.0;
        rc = walk_case(o, plan, ci, check, print, &work);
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
