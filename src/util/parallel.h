/* The one parallel loop of the library's sweeps (not installed): every frequency or speed of a
 * sweep is independent, so the analyses hand their points to ft__parallel_for, which runs them
 * on a few threads. A plan is shared read-only by the threads; whatever a point writes to (a
 * solver's work arrays, a message) belongs to its worker: `worker` (0 .. n_threads - 1, the
 * caller's thread is 0) indexes the caller's per-worker workspaces. Each point writes its own
 * slots of the result; no reduction depends on the schedule, so the results are bit-identical
 * to one thread's and in the same order. */
#ifndef FT_UTIL_PARALLEL_H
#define FT_UTIL_PARALLEL_H

#include <stddef.h>

/* At most this many threads in one loop (a request for more gets this many). */
#define FT__PARALLEL_MAX_THREADS 64

typedef struct ft__parallel {
    size_t n;          /* points 0 .. n - 1                                                  */
    int n_threads;     /* threads (<= 1: the caller's only; never more than n)                */
    /* Point i on worker `worker`: 0 to go on, anything else stops the loop (a failure). */
    int (*body)(void *ctx, size_t i, int worker);
    void *ctx;
    /* Optional: after each point that succeeded, the number done so far; called one call at a
     * time (under the loop's lock), from any of the threads. */
    void (*progress)(void *ctx, size_t done, size_t n);
    /* Out, after a failure: the lowest failing point, its worker and the body's value. */
    size_t failed;
    int failed_worker;
    int failed_value;
} ft__parallel;

/* The number of workers ft__parallel_for will use for n points on n_threads (>= 1): the size of
 * the per-worker workspaces to allocate. */
int ft__parallel_workers(size_t n, int n_threads);

/* Run body for every point, handing the points out in increasing order, in runs of
 * n / (16 threads) consecutive points or one at a time (dynamic scheduling: the costs of points
 * differ by orders of magnitude). A thread that cannot be
 * started leaves its share to the others. On a failure no new point is started; every point
 * below the lowest failing one has run (runs are handed out in order), so the failure
 * reported is the one a single thread would meet first. Returns 0, or the failing body's
 * value (failed, failed_worker, failed_value set). */
int ft__parallel_for(ft__parallel *p);

/* A named progress callback (the runner's: what, done, total, user) seen as the unnamed one
 * the sweeps call (done, total, ctx = the ft__named_progress): how the analyses forward the
 * progress of a step-counting part under its name. */
typedef struct ft__named_progress {
    void (*fn)(const char *what, size_t done, size_t total, void *user);
    void *user;
    const char *what;
} ft__named_progress;
void ft__named_progress_forward(size_t done, size_t total, void *ctx);

#endif
