/* The parallel loop of the sweeps (parallel.h): POSIX threads, a shared counter handing out
 * runs of consecutive points. */
#include "util/parallel.h"

#include <pthread.h>
#include <stdatomic.h>

typedef struct loop {
    ft__parallel *p;
    atomic_size_t next;     /* the next point to hand out                                     */
    atomic_size_t stop_at;  /* the lowest failing point so far (n: none)                      */
    pthread_mutex_t lock;   /* the failure record and the progress calls                      */
    size_t done;
    size_t chunk;           /* consecutive points handed out at once                          */
    int lock_ok;
} loop;

typedef struct worker_arg {
    loop *l;
    int worker;
} worker_arg;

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
    if (l->lock_ok)
        pthread_mutex_lock(&l->lock);
    if (i < atomic_load(&l->stop_at)) {
        atomic_store(&l->stop_at, i);
        l->p->failed = i;
        l->p->failed_worker = worker;
        l->p->failed_value = value;
    }
    if (l->lock_ok)
        pthread_mutex_unlock(&l->lock);
}

static void run_worker(loop *l, int worker)
{
    ft__parallel *p = l->p;
    for (;;) {
        const size_t i0 = atomic_fetch_add(&l->next, l->chunk);
        for (size_t i = i0; i < i0 + l->chunk; i++) {
            /* past the end, or past a failure: a single thread would not have got here */
            if (i >= p->n || i > atomic_load(&l->stop_at))
                return;
            const int v = p->body(p->ctx, i, worker);
            if (v != 0) {
                record_failure(l, i, worker, v);
                return;
            }
            if (p->progress && l->lock_ok) {
                pthread_mutex_lock(&l->lock);
                p->progress(p->ctx, ++l->done, p->n);
                pthread_mutex_unlock(&l->lock);
            }
        }
    }
}

static void *thread_main(void *arg)
{
    worker_arg *a = arg;
    run_worker(a->l, a->worker);
    return NULL;
}

int ft__parallel_for(ft__parallel *p)
{
    p->failed = p->n;
    p->failed_worker = 0;
    p->failed_value = 0;
    loop l;
    l.p = p;
    atomic_init(&l.next, 0);
    atomic_init(&l.stop_at, p->n);
    l.done = 0;
    int nt = ft__parallel_workers(p->n, p->n_threads);
    /* Many cheap points (a 10,000-frequency sweep, ~1 us each) go out in runs of consecutive
     * points, some 16 runs per thread, so that the threads neither queue on the counter nor
     * share the cache lines of the results they write; a few costly points (20 speeds of a
     * time-domain sweep, differing 3x in cost) go out one by one. */
    l.chunk = p->n / ((size_t)nt * 16);
    if (l.chunk < 1)
        l.chunk = 1;
    /* without a lock (it cannot be made) the points run on the caller's thread alone */
    l.lock_ok = pthread_mutex_init(&l.lock, NULL) == 0;
    if (!l.lock_ok)
        nt = 1;
    pthread_t th[FT__PARALLEL_MAX_THREADS];
    worker_arg args[FT__PARALLEL_MAX_THREADS];
    int started = 0;
    for (int w = 1; w < nt; w++) {
        args[started].l = &l;
        args[started].worker = w;
        if (pthread_create(&th[started], NULL, thread_main, &args[started]) != 0)
            break;
        started++;
    }
    run_worker(&l, 0);
    for (int k = 0; k < started; k++)
        pthread_join(th[k], NULL);
    if (l.lock_ok)
        pthread_mutex_destroy(&l.lock);
    return p->failed < p->n ? p->failed_value : 0;
}

void ft__named_progress_forward(size_t done, size_t total, void *ctx)
{
    const ft__named_progress *p = ctx;
    p->fn(p->what, done, total, p->user);
}
