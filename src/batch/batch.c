/* floqtrack — a study into an output folder (include/floqtrack/batch.h): the study loaded,
 * checked against the budgets, its output folder opened (locked, cleaned up, checked against
 * what this run writes), its cases run (sched.c) and its summary written (summary.c). */
#include <stdlib.h>
#include <string.h>

#include "batch/batch.h"
#include "util/util.h"

void ft_batch_options_defaults(ft_batch_options *o) { memset(o, 0, sizeof *o); }

/* The hash of the study as given (file and overrides): what the top-level files were written
 * for. Each case folder has its own, of its resolved study. */
static void set_hash(const ft_batch_options *o, char out[FT_OUTDIR_HASH_LEN + 1])
{
    uint64_t h = ft__hash_seed();
    FILE *f = fopen(o->study, "rb");
    char buf[65536], hex[FT_OUTDIR_HASH_LEN + 1];
    size_t n;
    while (f && (n = fread(buf, 1, sizeof buf, f)) > 0) {
        ft__hash_text(buf, n, h, hex);
        h = strtoull(hex, NULL, 16);
    }
    if (f)
        fclose(f);
    for (size_t i = 0; i < o->n_overrides; i++) {
        ft__hash_text(o->overrides[i].path, strlen(o->overrides[i].path) + 1, h, hex);
        h = strtoull(hex, NULL, 16);
        ft__hash_text(o->overrides[i].value, strlen(o->overrides[i].value) + 1, h, hex);
        h = strtoull(hex, NULL, 16);
    }
    ft__hash_text("", 0, h, out);
}

/* The exit status of a run from what happened to its cases. */
static int run_status(const ft__batch *r, int summary_rc)
{
    if (r->io_failed)
        return FT_BATCH_IO;
    if (r->n_failed) {
        const int single = !r->is_sweep && !r->is_compare;
        if (single || r->n_failed == r->n_total)
            return r->worst ? r->worst : FT_BATCH_NUMERIC;
        return FT_BATCH_CASES;
    }
    if (summary_rc)
        return summary_rc;
    return r->plots_failed ? FT_BATCH_PLOTS : 0;
}

/* Rank 0 opens (locks, cleans up, checks) the folder; then the other ranks may use it. */
static int open_output(ft__batch *r)
{
    const ft_batch_options *o = r->o;
    char err[2048];
    int rc = 0;
    if (o->shard_n && !r->is_sweep) {
        ft__say(o, FT_BATCH_MSG_ERROR, "floqtrack: --shard needs a study with a sweep: key\n");
        rc = FT_BATCH_USAGE;
    }
    if (rc == 0 && r->rank == 0 && ft__outdir_open(&r->od, o->outdir, 1, err, sizeof err) != FT_OK)
        rc = FT_BATCH_IO;
    if (rc == 0 && r->rank == 0 && (r->is_sweep || r->is_compare)) {
        for (size_t ci = 0; ci < r->n_cases; ci++) /* ft__writes reads the shard */
            if (o->shard_n && ci % o->shard_n != o->shard_k - 1)
                r->status[ci] = CASE_ELSEWHERE;
        if (ft__outdir_check(r->od, r->set_hash, ft__writes, r, o->force, err, sizeof err)
            != FT_OK)
            rc = FT_BATCH_IO;
        memset(r->status, 0, r->n_cases);
    }
    if (rc == FT_BATCH_IO && r->rank == 0)
        ft__eprint(o, FT_BATCH_MSG_ERROR, "floqtrack: %s\n", err);
    if (r->n_ranks > 1)
        rc = ft__mpi_bcast_int(rc);
    if (rc == 0 && r->rank != 0 &&
        ft__outdir_open(&r->od, o->outdir, 0, err, sizeof err) != FT_OK) {
        ft__eprint(o, FT_BATCH_MSG_ERROR, "floqtrack: rank %d: %s\n", r->rank, err);
        rc = FT_BATCH_IO;
    }
    return rc;
}

static int command_run(const ft_batch_options *o, ft_study_plan *plan, double t_load, int rank,
                       int n_ranks)
{
    ft__batch r;
    memset(&r, 0, sizeof r);
    r.o = o;
    r.plan = plan;
    r.n_cases = ft_study_plan_count(plan);
    r.is_sweep = ft_study_plan_is_sweep(plan);
    r.is_compare = ft_study_plan_is_compare(plan);
    r.rank = rank;
    r.n_ranks = n_ranks;
    r.tty = rank == 0 && !o->quiet && o->progress;
    r.t_start = ft__now_seconds();
    r.t_load = t_load;
    set_hash(o, r.set_hash);
    ft_study_set first;
    if (r.n_cases && ft_study_plan_case(plan, 0, &first, NULL) == FT_OK) {
        snprintf(r.title, sizeof r.title, "%s", first.cases[0].study.title);
        for (size_t k = 0; k < first.cases[0].n_swept; k++) {
            const size_t n = strlen(r.swept);
            snprintf(r.swept + n, sizeof r.swept - n, "%s%s", k ? " " : "",
                     first.cases[0].swept_paths[k]);
        }
        ft_study_set_free(&first);
    }
    r.status = calloc(r.n_cases ? r.n_cases : 1, 1);
    /* a comparison's runs are held for its summary (at most 64); a sweep holds none */
    r.held = calloc(r.is_compare ? r.n_cases : 1, sizeof *r.held);
    /* the records of the cases computed here, for the summary (sched.c); without: read from
     * the folders */
    r.spool = rank == 0 && r.is_sweep ? tmpfile() : NULL;
    int rc = r.status && r.held ? open_output(&r) : FT_BATCH_NUMERIC;
    ft__output_set_batched_sync(1);
    if (rc == 0)
        rc = ft__batch_run_cases(&r);
    r.t_solve = ft__now_seconds() - r.t_start;
    int summary_rc = 0;
    if (rc == 0 && rank == 0 && (r.is_sweep || r.is_compare) && !r.io_failed &&
        r.n_done + r.n_skipped + r.n_failed > 0)
        summary_rc = ft__write_summary(&r);
    if (rc == 0 && rank == 0)
        rc = run_status(&r, summary_rc);
    if (rank == 0 && !o->quiet && (r.is_sweep || r.is_compare) && (r.n_failed || r.n_skipped))
        ft__say(o, FT_BATCH_MSG_WARNING,
                "floqtrack: %zu of %zu cases done, %zu kept from an earlier run, %zu "
                "failed\n",
                r.n_done, r.n_total, r.n_skipped, r.n_failed);
    ft__outdir_close(r.od, rc != 0 && rc != FT_BATCH_PLOTS && rc != FT_BATCH_CASES);
    for (size_t ci = 0; r.held && r.is_compare && ci < r.n_cases; ci++)
        ft_run_destroy(r.held[ci]);
    ft__case_failures_free(r.failures);
    if (r.spool)
        fclose(r.spool);
    free(r.held);
    free(r.status);
    return rc;
}

static int report_load_error(const ft_batch_options *o, ft_status st, const ft_diag *diag)
{
    char line[2048];
    if (st == FT_ERR_STUDY || st == FT_ERR_IO)
        ft_diag_format(diag, line, sizeof line);
    else
        snprintf(line, sizeof line, "%s: %s", o->study, ft_status_string(st));
    ft__eprint(o, FT_BATCH_MSG_ERROR, "%s\n", line);
    return st == FT_ERR_NOMEM ? FT_BATCH_NUMERIC : FT_BATCH_USAGE;
}

/* Load the study; NULL (the message said, by rank 0 or by every rank: say) on failure. */
static ft_study_plan *load(const ft_batch_options *o, int say, int *rc)
{
    ft_diag diag;
    ft_study_plan *plan;
    const ft_status st = ft_study_plan_open(o->study, o->overrides, o->n_overrides, &plan, &diag);
    if (st == FT_OK)
        return plan;
    *rc = say ? report_load_error(o, st, &diag) : FT_BATCH_USAGE;
    return NULL;
}

int ft_batch_run(const ft_batch_options *o)
{
    const double t0 = ft__now_seconds();
    int rank, n_ranks, rc = 0;
    ft__mpi_rank(&rank, &n_ranks);
    ft_study_plan *plan = load(o, rank == 0, &rc);
    if (!plan)
        return rc;
    rc = rank == 0 ? ft__batch_budget(o, plan) : 0; /* rank 0 says why */
    if (n_ranks > 1)
        rc = ft__mpi_bcast_int(rc);
    if (rc == 0)
        rc = command_run(o, plan, ft__now_seconds() - t0, rank, n_ranks);
    ft_study_plan_free(plan);
    return rc;
}

int ft_batch_check(const ft_batch_options *o)
{
    int rc = 0;
    ft_study_plan *plan = load(o, 1, &rc);
    if (!plan)
        return rc;
    rc = ft__batch_check_plan(o, plan);
    ft_study_plan_free(plan);
    return rc;
}
