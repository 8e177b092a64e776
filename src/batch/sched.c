/* floqtrack — the command-line tool: the cases of a study on worker threads (and MPI ranks).
 *
 * Workers take the next case number (dynamic scheduling: cases differ in cost by orders of
 * magnitude), compute the case and stage its folder; the main thread commits the staged folders
 * in batches (every BATCH_SECONDS or BATCH_MAX folders, whichever comes first, and at the end),
 * reports failures and draws the progress line. Between batches it sleeps: its flushes and
 * wake-ups took the CPU from a worker when there are as many workers as cores. Memory does not grow with the
 * number of cases: a case's results are freed once its folder is staged (a comparison's runs
 * are kept: its summary needs them all, and it has at most 64 variants).
 *
 * Under MPI (mpi.c) rank 0 also hands out the case numbers to the other ranks, which stage and
 * commit their own case folders into the shared output folder and report back.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "batch/batch.h"
#include "util/util.h"

/* A batch of finished folders is committed when its first result is BATCH_SECONDS old or it
 * holds BATCH_MAX results. A kill in between loses at most these cases' work (their staging
 * folders are removed by the next open, --resume recomputes them); a committed folder is
 * complete either way. Measured (issue 12): a commit per result cost the main thread about
 * 9 % of a worker's CPU on a 1,000-case sweep of 7 ms cases. */
#define BATCH_SECONDS 0.1
enum { BATCH_MAX = 64 };

/* A committed case's record waiting for the spool. */
typedef struct ft__spooled {
    size_t ci;
    char *text;
    size_t len;
    struct ft__spooled *next;
} ft__spooled;

typedef struct sched {
    ft__batch *r;
    pthread_mutex_t mu;
    pthread_cond_t cv;      /* a result is ready, or a case number                          */
    size_t next;            /* next case number to consider (local dispenser)               */
    int remote;             /* case numbers come from rank 0                                */
    long *queue;            /* remote: case numbers received, not yet taken                 */
    size_t q_head, q_len, q_cap;
    int exhausted;          /* no more case numbers                                        */
    int stop;               /* an I/O failure: start no new case                            */
    int running;            /* workers not yet finished                                     */
    int n_threads;          /* threads of each case's analyses                              */
    ft__case_result *done, **done_tail;
    size_t n_ready;         /* results in done                                              */
    double t_ready;         /* when the first of them arrived                               */
    int unflushed;          /* case folders renamed into OUT since the last flush of OUT    */
    ft__spooled *pending;   /* committed records waiting for an earlier case (spool_batch)  */
    size_t n_pending;
    size_t spool_next;      /* the first case not yet resolved or spooled                   */
    /* progress of the one running analysis of a single case */
    char what[64];
    size_t p_done, p_total;
} sched;

void ft__case_result_free(ft__case_result *res)
{
    free(res->message);
    for (size_t k = 0; k < res->n_swept; k++) {
        free(res->paths ? res->paths[k] : NULL);
        free(res->values ? res->values[k] : NULL);
    }
    free(res->paths);
    free(res->values);
    free(res->report);
    free(res->record);
    ft_run_destroy(res->held);
    memset(res, 0, sizeof *res);
}

/* Is case ci one of this run's (its shard's)? */
static int mine(const ft__batch *r, size_t ci)
{
    return r->o->shard_n == 0 || ci % r->o->shard_n == r->o->shard_k - 1;
}

/* The next case number of the local dispenser, or (size_t)-1. Called with the lock held. */
static size_t dispense(sched *s)
{
    while (!s->stop && s->next < s->r->n_cases && !mine(s->r, s->next))
        s->next++;
    if (s->stop || s->next >= s->r->n_cases)
        return (size_t)-1;
    return s->next++;
}

static size_t dispense_locked(ft__batch *r, void *u)
{
    sched *s = u;
    (void)r;
    pthread_mutex_lock(&s->mu);
    const size_t ci = dispense(s);
    pthread_mutex_unlock(&s->mu);
    return ci;
}

static void progress_cb(const char *what, size_t done, size_t total, void *user)
{
    sched *s = user;
    pthread_mutex_lock(&s->mu);
    snprintf(s->what, sizeof s->what, "%s", what);
    s->p_done = done;
    s->p_total = total;
    pthread_mutex_unlock(&s->mu);
}

/* A worker: take a case number (locally, or from the queue rank 0 fills), do the case, hand
 * the result to the main thread. */
static void *worker(void *arg)
{
    sched *s = arg;
    for (;;) {
        size_t ci;
        pthread_mutex_lock(&s->mu);
        if (s->remote) {
            while (s->q_len == 0 && !s->exhausted && !s->stop)
                pthread_cond_wait(&s->cv, &s->mu);
            ci = s->q_len && !s->stop ? (size_t)s->queue[s->q_head] : (size_t)-1;
            if (s->q_len && !s->stop) {
                s->q_head = (s->q_head + 1) % s->q_cap;
                s->q_len--;
                pthread_cond_broadcast(&s->cv); /* room for another number */
            }
        } else {
            ci = dispense(s);
        }
        pthread_mutex_unlock(&s->mu);
        if (ci == (size_t)-1)
            break;
        ft__case_result *res = malloc(sizeof *res);
        if (!res)
            break;
        const int single = !s->r->is_sweep && !s->r->is_compare;
        ft__do_case(s->r, ci, s->n_threads, single && s->r->tty ? progress_cb : NULL, s, res);
        pthread_mutex_lock(&s->mu);
        res->next = NULL;
        *s->done_tail = res;
        s->done_tail = &res->next;
        if (s->n_ready++ == 0)
            s->t_ready = ft__now_seconds();
        /* the main thread is woken for the first result of a batch (it then sleeps until
         * the batch is due) and for a full one, not for every result */
        if (s->n_ready == 1 || s->n_ready == BATCH_MAX)
            pthread_cond_broadcast(&s->cv);
        pthread_mutex_unlock(&s->mu);
    }
    pthread_mutex_lock(&s->mu);
    s->running--;
    pthread_cond_broadcast(&s->cv);
    pthread_mutex_unlock(&s->mu);
    return NULL;
}

/* ---- the main thread --------------------------------------------------------------------- */

static void clock_text(double s, char *buf, size_t len)
{
    const long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else
        snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

/* The one progress line (stderr, a terminal only). */
static void progress_line(sched *s, int last)
{
    ft__batch *r = s->r;
    if (!r->tty)
        return;
    const double el = ft__now_seconds() - r->t_start;
    char e[32], left[48] = "";
    clock_text(el, e, sizeof e);
    if (r->is_sweep || r->is_compare) {
        const size_t done = r->n_done + r->n_failed + r->n_skipped;
        const size_t computed = r->n_done + r->n_failed;
        if (computed > 0 && done < r->n_total) {
            char l[32];
            clock_text(el / (double)computed * (double)(r->n_total - done), l, sizeof l);
            snprintf(left, sizeof left, ", about %s left", l);
        }
        ft__say(r->o, FT_BATCH_MSG_PROGRESS, "\r%zu/%zu cases done, %zu failed, %s elapsed%s   %s",
                done, r->n_total, r->n_failed, e, left, last ? "\n" : "");
    } else if (el >= 1.0 || last) {
        pthread_mutex_lock(&s->mu);
        if (s->p_total)
            ft__say(r->o, FT_BATCH_MSG_PROGRESS, "\r%s: %zu/%zu, %s elapsed   %s", s->what,
                    s->p_done, s->p_total, e, last ? "\n" : "");
        else if (!last)
            ft__say(r->o, FT_BATCH_MSG_PROGRESS, "\rcomputing, %s elapsed   ", e);
        else if (el >= 1.0)
            ft__say(r->o, FT_BATCH_MSG_PROGRESS, "\rcomputed in %s          \n", e);
        pthread_mutex_unlock(&s->mu);
    }
}

static void note_failure(ft__batch *r, ft__case_result *res)
{
    r->n_failed++;
    r->status[res->ci] = CASE_FAILED;
    if (res->rc == FT_BATCH_IO)
        r->io_failed = 1;
    if (r->worst == 0 || res->rc == FT_BATCH_IO ||
        (res->rc == FT_BATCH_USAGE && r->worst != FT_BATCH_IO))
        r->worst = res->rc;
    if (r->tty)
        ft__say(r->o, FT_BATCH_MSG_PROGRESS, "\n");
    ft_diag d; /* bad input: at its key's FILE:LINE:COL when the message names one */
    char line[2048];
    if (res->rc == FT_BATCH_USAGE && res->message
        && ft_study_plan_key_diag(r->plan, res->ci, res->message, &d)) {
        ft_diag_format(&d, line, sizeof line);
        ft__eprint(r->o, FT_BATCH_MSG_ERROR, "%s\n", line);
    } else {
        ft__eprint(r->o, FT_BATCH_MSG_ERROR, "%s: %s\n", r->o->study,
                   res->message ? res->message : "failed");
    }
    ft__case_failure *f = calloc(1, sizeof *f);
    if (!f)
        return;
    f->ci = res->ci;
    f->message = res->message;
    f->n_swept = res->n_swept;
    f->paths = res->paths;
    f->values = res->values;
    res->message = NULL;
    res->paths = NULL;
    res->values = NULL;
    res->n_swept = 0;
    /* kept in case order: cases.csv and run.json list them so */
    ft__case_failure **p = &r->failures;
    while (*p && (*p)->ci < f->ci)
        p = &(*p)->next;
    f->next = *p;
    *p = f;
}

/* The records of committed cases into the spool, in case order: the summary then reads them
 * in one pass over one file instead of a file of each case folder (measured, issue 12:
 * cases.csv of 10,000 cases took 0.47 s of CPU after the last case, most of it opening and
 * reading the records). A record waits (at most SPOOL_HOLD of them) until every earlier case
 * is resolved, so that the spool stays in case order; one that cannot wait is read from its
 * folder, as is every record once a write to the spool failed. */
enum { SPOOL_HOLD = 256 };

static void spool_batch(sched *s, ft__case_result **batch, size_t n)
{
    ft__batch *r = s->r;
    for (size_t i = 0; r->spool && i < n; i++) {
        ft__case_result *res = batch[i];
        if (res->rc != 0 || !res->record)
            continue;
        ft__spooled *e = malloc(sizeof *e), **p = &s->pending;
        if (!e)
            continue;
        e->ci = res->ci;
        e->text = res->record;
        e->len = res->record_len;
        res->record = NULL;
        while (*p && (*p)->ci < e->ci)
            p = &(*p)->next;
        e->next = *p;
        *p = e;
        if (++s->n_pending > SPOOL_HOLD) { /* the last one waits longest: from its folder */
            for (p = &s->pending; (*p)->next; p = &(*p)->next)
                ;
            free((*p)->text);
            free(*p);
            *p = NULL;
            s->n_pending--;
        }
    }
    while (r->spool && s->spool_next < r->n_cases && r->status[s->spool_next] != CASE_PENDING) {
        ft__spooled *e = s->pending;
        if (e && e->ci == s->spool_next) {
            if (fprintf(r->spool, "%zu %zu\n", e->ci, e->len) < 0 ||
                fwrite(e->text, 1, e->len, r->spool) != e->len) {
                fclose(r->spool);
                r->spool = NULL;
            }
            s->pending = e->next;
            s->n_pending--;
            free(e->text);
            free(e);
        }
        s->spool_next++;
    }
}

/* Commit the batch of staged case folders (flushed by their workers): a rename each. */
static void commit_batch(sched *s, ft__case_result **batch, size_t n)
{
    ft__batch *r = s->r;
    if (n == 0)
        return;
    /* the batch's folders flushed together here, while the workers compute on (a flush each
     * on the workers made them wait for the device: a round trip per file, as long as the
     * computing of a small case); a single case is flushed by commit_top */
    int flushed = 0; /* a syncfs: the previous batch's renames are durable too */
    if (r->is_sweep || r->is_compare) {
        const char **stages = malloc(n * sizeof *stages);
        for (size_t i = 0; stages && i < n; i++)
            stages[i] = batch[i]->stage;
        if (stages)
            flushed = ft__outdir_sync_batch(r->od, stages, n);
        else
            for (size_t i = 0; i < n; i++)
                ft__outdir_sync(r->od, batch[i]->stage);
        free(stages);
    }
    if (s->unflushed && !flushed)
        (void)fsync(ft__outdir_fd(r->od)); /* the renames of the previous batch */
    s->unflushed = 0;
    for (size_t i = 0; i < n; i++) {
        ft__case_result *res = batch[i];
        char err[1024];
        int rc = 0;
        if (r->is_sweep || r->is_compare) {
            if (ft__outdir_commit_dir(r->od, res->stage, res->folder, err, sizeof err) != FT_OK)
                rc = FT_BATCH_IO;
            else
                s->unflushed = 1;
        } else {
            rc = ft__commit_single(r, res, err, sizeof err);
        }
        if (rc != 0) {
            ft__outdir_remove_stage(r->od, res->stage);
            res->rc = rc;
            free(res->message);
            res->message = ft__strdup(err);
            note_failure(r, res);
            pthread_mutex_lock(&s->mu);
            s->stop = 1; /* the output cannot be written: start no new case */
            pthread_mutex_unlock(&s->mu);
        } else {
            r->n_done++;
            r->status[res->ci] = CASE_DONE;
            r->plots_failed |= res->plots_failed;
            if (res->report) {
                if (r->tty)
                    ft__say(r->o, FT_BATCH_MSG_PROGRESS, "\r\033[K");
                ft__say(r->o, FT_BATCH_MSG_REPORT, "%s", res->report);
            }
            if (res->held) {
                r->held[res->ci] = res->held;
                res->held = NULL;
            }
        }
    }
    spool_batch(s, batch, n);
    for (size_t i = 0; i < n; i++) {
        ft__mpi_report(r, batch[i]);
        ft__case_result_free(batch[i]);
        free(batch[i]);
    }
}

/* Take the finished results; failures are reported now, staged folders batched. */
static void collect(sched *s, ft__case_result ***batch, size_t *n, size_t *cap)
{
    ft__case_result *list = s->done;
    s->done = NULL;
    s->done_tail = &s->done;
    s->n_ready = 0;
    pthread_mutex_unlock(&s->mu);
    while (list) {
        ft__case_result *res = list;
        list = list->next;
        if (res->skipped) {
            s->r->n_skipped++;
            s->r->status[res->ci] = CASE_SKIPPED;
            ft__mpi_report(s->r, res);
            ft__case_result_free(res);
            free(res);
        } else if (res->rc != 0) {
            note_failure(s->r, res);
            if (res->rc == FT_BATCH_IO) {
                pthread_mutex_lock(&s->mu);
                s->stop = 1;
                pthread_mutex_unlock(&s->mu);
            }
            ft__mpi_report(s->r, res);
            ft__case_result_free(res);
            free(res);
        } else {
            if (*n == *cap) {
                const size_t nc = *cap ? 2 * *cap : 64;
                ft__case_result **b = realloc(*batch, nc * sizeof *b);
                if (!b) {
                    ft__case_result_free(res);
                    free(res);
                    continue;
                }
                *batch = b;
                *cap = nc;
            }
            (*batch)[(*n)++] = res;
        }
    }
    pthread_mutex_lock(&s->mu);
}

/* Remote rank: keep the queue of case numbers filled from rank 0. */
static void refill(sched *s)
{
    while (s->remote && !s->exhausted && !s->stop && s->q_len < (size_t)s->q_cap) {
        pthread_mutex_unlock(&s->mu);
        const long ci = ft__mpi_request(s->r);
        pthread_mutex_lock(&s->mu);
        if (ci < 0) {
            s->exhausted = 1;
        } else {
            s->queue[(s->q_head + s->q_len) % s->q_cap] = ci;
            s->q_len++;
        }
        pthread_cond_broadcast(&s->cv);
    }
}

static void wait_a_while(sched *s, double seconds)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    const long ns = ts.tv_nsec + (long)(seconds * 1e9);
    ts.tv_sec += ns / 1000000000L;
    ts.tv_nsec = ns % 1000000000L;
    (void)pthread_cond_timedwait(&s->cv, &s->mu, &ts);
}

/* Are the results in s->done to be committed now? (lock held) A single case's or a
 * comparison's are at once (no batch to wait for: one case, or at most 64 costly variants);
 * so is everything once the workers are done or stopped. */
static int batch_due(const sched *s, double now)
{
    return s->done && (!s->r->is_sweep || s->running == 0 || s->stop || s->n_ready >= BATCH_MAX ||
                       now - s->t_ready >= BATCH_SECONDS);
}

/* How long the main thread may sleep: until the pending batch is due, the next progress line
 * (a terminal only) or, on MPI's rank 0, the next look at the other ranks' messages. */
static double sleep_for(const sched *s, double now, double last_line)
{
    double t = 1.0; /* a worker's signal wakes it earlier: the first result, a full batch, exit */
    if (s->done)
        t = BATCH_SECONDS - (now - s->t_ready);
    if (s->r->tty && 0.25 - (now - last_line) < t)
        t = 0.25 - (now - last_line);
    if (s->r->n_ranks > 1 && t > 0.002)
        t = 0.002;
    return t > 1e-4 ? t : 1e-4;
}

static void main_loop(sched *s)
{
    ft__batch *r = s->r;
    ft__case_result **batch = NULL;
    size_t n = 0, cap = 0;
    double last_line = 0.0;
    pthread_mutex_lock(&s->mu);
    for (;;) {
        refill(s);
        if (r->rank == 0 && r->n_ranks > 1) {
            pthread_mutex_unlock(&s->mu);
            ft__mpi_serve(r, dispense_locked, s);
            pthread_mutex_lock(&s->mu);
        }
        const int finished = s->running == 0 && !s->done;
        double now = ft__now_seconds();
        if (batch_due(s, now))
            collect(s, &batch, &n, &cap);
        if (n) {
            pthread_mutex_unlock(&s->mu);
            commit_batch(s, batch, n);
            n = 0;
            pthread_mutex_lock(&s->mu);
            now = ft__now_seconds();
        }
        if (r->tty && now - last_line >= 0.25) {
            pthread_mutex_unlock(&s->mu);
            progress_line(s, 0);
            last_line = now;
            pthread_mutex_lock(&s->mu);
        }
        if (finished && (r->rank != 0 || r->n_ranks == 1 || ft__mpi_all_done(r)))
            break;
        /* sleep only while something can still happen: a worker or (rank 0) another rank */
        if (!batch_due(s, now) && (s->running > 0 || (r->rank == 0 && r->n_ranks > 1)))
            wait_a_while(s, sleep_for(s, now, last_line));
    }
    pthread_mutex_unlock(&s->mu);
    free(batch);
    if (r->rank != 0)
        ft__mpi_bye(r);
    progress_line(s, 1);
}

void ft__note_remote(ft__batch *r, ft__case_result *res)
{
    if (res->skipped) {
        r->n_skipped++;
        r->status[res->ci] = CASE_SKIPPED;
    } else if (res->rc != 0) {
        note_failure(r, res);
    } else {
        r->n_done++;
        r->status[res->ci] = CASE_DONE;
        r->plots_failed |= res->plots_failed;
    }
}

int ft__batch_run_cases(ft__batch *r)
{
    sched s;
    memset(&s, 0, sizeof s);
    s.r = r;
    s.done_tail = &s.done;
    s.remote = r->rank != 0;
    pthread_mutex_init(&s.mu, NULL);
    pthread_cond_init(&s.cv, NULL);
    for (size_t ci = 0; ci < r->n_cases; ci++)
        if (!mine(r, ci))
            r->status[ci] = CASE_ELSEWHERE;
        else
            r->n_total++;
    /* workers: --jobs of them, but no more than there are cases; a single case gets the
     * threads for its analyses instead */
    long jobs = r->o->jobs > 0 ? r->o->jobs : sysconf(_SC_NPROCESSORS_ONLN);
    if (jobs < 1)
        jobs = 1;
    long workers = r->is_sweep || r->is_compare ? jobs : 1;
    if (r->n_ranks == 1 && workers > (long)r->n_total)
        workers = r->n_total > 0 ? (long)r->n_total : 1;
    s.n_threads = (int)(jobs / workers > 0 ? jobs / workers : 1);
    s.q_cap = (size_t)workers;
    s.queue = calloc(s.q_cap, sizeof *s.queue);
    pthread_t *t = calloc((size_t)workers, sizeof *t);
    if (!t || !s.queue) {
        free(t);
        free(s.queue);
        ft__say(r->o, FT_BATCH_MSG_ERROR, "floqtrack: out of memory\n");
        return FT_BATCH_NUMERIC;
    }
    long started = 0;
    for (; started < workers; started++) {
        s.running++;
        if (pthread_create(&t[started], NULL, worker, &s) != 0) {
            s.running--;
            break;
        }
    }
    if (started == 0) {
        free(t);
        free(s.queue);
        ft__say(r->o, FT_BATCH_MSG_ERROR, "floqtrack: cannot start a worker thread\n");
        return FT_BATCH_NUMERIC;
    }
    main_loop(&s);
    for (long i = 0; i < started; i++)
        pthread_join(t[i], NULL);
    while (s.pending) { /* behind a case never run (an I/O failure stopped the sweep) */
        ft__spooled *e = s.pending;
        s.pending = e->next;
        free(e->text);
        free(e);
    }
    free(t);
    free(s.queue);
    pthread_cond_destroy(&s.cv);
    pthread_mutex_destroy(&s.mu);
    return 0;
}
