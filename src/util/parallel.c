/* The parallel loop of the sweeps (parallel.h): POSIX threads, a shared counter handing out
 * runs of consecutive points. */
#include "util/parallel.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>

/* A loop's state, on the heap: a worker thread that starts after the loop has ended (on a busy
 * machine a new thread waited 0.3-4 ms for a core, h47) still reads it, finds no point left
 * and ends, and the caller does not wait for it. The caller waits only for the workers that
 * are inside the loop (`active`: counted before a worker takes points, so a worker the
 * caller did not wait for can only take points past the end or past a failure, and then runs
 * none and touches neither the caller's ft__parallel nor its points). The last holder frees
 * it. */
typedef struct loop loop;

typedef struct worker_arg {
    loop *l;
    int worker;
} worker_arg;

struct loop {
    ft__parallel *p;        /* the caller's: read only by active workers                       */
    size_t n;               /* p->n                                                            */
    atomic_size_t next;     /* the next point to hand out                                     */
    atomic_size_t stop_at;  /* the lowest failing point so far (n: none)                      */
    atomic_int active;      /* workers between taking points and giving the loop up           */
    atomic_int refs;        /* the caller and each started thread                             */
    pthread_mutex_t lock;   /* the failure record, the progress calls, the end of the loop    */
    pthread_cond_t idle;    /* active reached 0                                               */
    size_t done;
    size_t chunk;           /* consecutive points handed out at once                          */
    worker_arg args[FT__PARALLEL_MAX_THREADS];
};

int ft__parallel_workers(size_t n, int n_threads)
{
    int nt = n_threads > 1 ? n_threads : 1;
    if (nt > FT__PARALLEL_MAX_THREADS)
        nt = FT__PARALLEL_MAX_THREADS;
    if ((size_t)nt > n)
        nt = n > 0 ? (int)n : 1;
    return nt;
}

/* Record the failure of point i, kept if it is the lowest so far. */
static void record_failure(loop *l, size_t i, int worker, int value)
{
    pthread_mutex_lock(&l->lock);
    if (i < atomic_load(&l->stop_at)) {
        atomic_store(&l->stop_at, i);
        l->p->failed = i;
        l->p->failed_worker = worker;
        l->p->failed_value = value;
    }
    pthread_mutex_unlock(&l->lock);
}

static void run_points(loop *l, int worker)
{
    for (;;) {
        const size_t i0 = atomic_fetch_add(&l->next, l->chunk);
        for (size_t i = i0; i < i0 + l->chunk; i++) {
            /* past the end, or past a failure: a single thread would not have got here */
            if (i >= l->n || i > atomic_load(&l->stop_at))
                return;
            ft__parallel *p = l->p;
            const int v = p->body(p->ctx, i, worker);
            if (v != 0) {
                record_failure(l, i, worker, v);
                return;
            }
            if (p->progress) {
                pthread_mutex_lock(&l->lock);
                p->progress(p->ctx, ++l->done, p->n);
                pthread_mutex_unlock(&l->lock);
            }
        }
    }
}

/* A worker's part: active while it takes and runs points. */
static void run_worker(loop *l, int worker)
{
    atomic_fetch_add(&l->active, 1);
    run_points(l, worker);
    if (atomic_fetch_sub(&l->active, 1) == 1) {
        pthread_mutex_lock(&l->lock);
        pthread_cond_broadcast(&l->idle);
        pthread_mutex_unlock(&l->lock);
    }
}

static void release(loop *l)
{
    if (atomic_fetch_sub(&l->refs, 1) != 1)
        return;
    pthread_cond_destroy(&l->idle);
    pthread_mutex_destroy(&l->lock);
    free(l);
}

static void *thread_main(void *arg)
{
    worker_arg *a = arg;
    loop *l = a->l;
    run_worker(l, a->worker);
    release(l);
    return NULL;
}

/* The points on the caller's thread alone (no loop state could be made). */
static int run_alone(ft__parallel *p)
{
    for (size_t i = 0; i < p->n; i++) {
        const int v = p->body(p->ctx, i, 0);
        if (v != 0) {
            p->failed = i;
            p->failed_value = v;
            return v;
        }
        if (p->progress)
            p->progress(p->ctx, i + 1, p->n);
    }
    return 0;
}

int ft__parallel_for(ft__parallel *p)
{
    p->failed = p->n;
    p->failed_worker = 0;
    p->failed_value = 0;
    loop *l = calloc(1, sizeof *l);
    /* without a lock (it cannot be made) the points run on the caller's thread alone */
    if (!l || pthread_mutex_init(&l->lock, NULL) != 0) {
        free(l);
        return run_alone(p);
    }
    if (pthread_cond_init(&l->idle, NULL) != 0) {
        pthread_mutex_destroy(&l->lock);
        free(l);
        return run_alone(p);
    }
    l->p = p;
    l->n = p->n;
    atomic_init(&l->next, 0);
    atomic_init(&l->stop_at, p->n);
    atomic_init(&l->active, 0);
    atomic_init(&l->refs, 1);
    int nt = ft__parallel_workers(p->n, p->n_threads);
    /* Many cheap points (a 10,000-frequency sweep, ~1 us each) go out in runs of consecutive
     * points, some 16 runs per thread, so that the threads neither queue on the counter nor
     * share the cache lines of the results they write; a few costly points (20 speeds of a
     * time-domain sweep, differing 3x in cost) go out one by one. */
    l->chunk = p->n / ((size_t)nt * 16);
    if (l->chunk < 1)
        l->chunk = 1;
    pthread_attr_t attr;
    const int attr_ok = nt > 1 && pthread_attr_init(&attr) == 0;
    if (attr_ok)
        (void)pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
    for (int w = 1; attr_ok && w < nt && atomic_load(&l->next) < l->n; w++) {
        l->args[w] = (worker_arg){l, w};
        atomic_fetch_add(&l->refs, 1);
        pthread_t th;
        if (pthread_create(&th, &attr, thread_main, &l->args[w]) != 0) {
            atomic_fetch_sub(&l->refs, 1);
            break;
        }
    }
    if (attr_ok)
        pthread_attr_destroy(&attr);
    run_worker(l, 0);
    /* every point is handed out (or the loop stopped): wait for those still running one */
    pthread_mutex_lock(&l->lock);
    while (atomic_load(&l->active) > 0)
        pthread_cond_wait(&l->idle, &l->lock);
    pthread_mutex_unlock(&l->lock);
    const int rv = p->failed < p->n ? p->failed_value : 0;
    release(l);
    return rv;
}

void ft__named_progress_forward(size_t done, size_t total, void *ctx)
{
    const ft__named_progress *p = ctx;
    p->fn(p->what, done, total, p->user);
}
