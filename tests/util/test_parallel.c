/* tests/util — the parallel loop of the sweeps (src/util/parallel.h), on 1 to 8 threads:
 * - every point runs exactly once and writes its own slot: the results equal one thread's,
 *   bit for bit (a point's value is a long, order-sensitive recurrence of its index);
 * - the workers a loop uses never exceed ft__parallel_workers, and the worker index is in range;
 * - progress counts 1 .. n, one call at a time;
 * - a failure: the lowest failing point is reported (with its value and worker), whatever the
 *   schedule; every point below it has run; none was run twice;
 * - no points, and more threads than points. */
#include <stdatomic.h>
#include <string.h>

#include "ft_test.h"
#include "util/parallel.h"

#define N 2000

typedef struct ctx {
    double out[N];
    atomic_int runs[N];
    int worker_of[N];
    int n_workers;
    size_t fail_a, fail_b;   /* points that fail (N: none) */
    size_t last_done;
    int progress_ok;
} ctx;

/* A point's value: a recurrence whose result depends on the order of its operations. */
static double point_value(size_t i)
{
    double x = 1.0 + (double)i * 1e-3;
    for (int k = 0; k < 20 + (int)(i % 7) * 30; k++)
        x = x * 0.999 + sin(x) * 1e-3;
    return x;
}

static int body(void *c_, size_t i, int worker)
{
    ctx *c = c_;
    atomic_fetch_add(&c->runs[i], 1);
    c->worker_of[i] = worker;
    if (i == c->fail_a || i == c->fail_b)
        return 10 + (int)(i % 5);
    c->out[i] = point_value(i);
    return 0;
}

static void progress(void *c_, size_t done, size_t n)
{
    ctx *c = c_;
    if (done != c->last_done + 1 || n != N)
        c->progress_ok = 0;
    c->last_done = done;
}

static ctx *run(int threads, size_t fail_a, size_t fail_b, int with_progress, int *rv,
                ft__parallel *p)
{
    ctx *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    for (size_t i = 0; i < N; i++)
        atomic_init(&c->runs[i], 0);
    c->fail_a = fail_a;
    c->fail_b = fail_b;
    c->progress_ok = 1;
    c->n_workers = ft__parallel_workers(N, threads);
    memset(p, 0, sizeof *p);
    p->n = N;
    p->n_threads = threads;
    p->body = body;
    p->ctx = c;
    p->progress = with_progress ? progress : NULL;
    *rv = ft__parallel_for(p);
    return c;
}

static void test_identical(void)
{
    double ref[N];
    for (size_t i = 0; i < N; i++)
        ref[i] = point_value(i);
    for (int threads = 1; threads <= 8; threads++) {
        ft__parallel p;
        int rv;
        ctx *c = run(threads, N, N, 1, &rv, &p);
        if (!c) {
            ftt_fail("out of memory");
            return;
        }
        int once = 1, same = 1, workers_ok = 1;
        for (size_t i = 0; i < N; i++) {
            once &= atomic_load(&c->runs[i]) == 1;
            same &= memcmp(&c->out[i], &ref[i], sizeof ref[i]) == 0;
            workers_ok &= c->worker_of[i] >= 0 && c->worker_of[i] < c->n_workers;
        }
        ftt_check(rv == 0 && p.failed == N, "%d threads: no failure reported", threads);
        ftt_check(once, "%d threads: every point ran once", threads);
        ftt_check(same, "%d threads: results bit-identical to one thread's", threads);
        ftt_check(workers_ok && c->n_workers == (threads < 1 ? 1 : threads),
                  "%d threads: worker indices within the %d workers", threads, c->n_workers);
        ftt_check(c->progress_ok && c->last_done == N, "%d threads: progress 1 .. %d in order",
                  threads, N);
        free(c);
    }
}

static void test_failure(void)
{
    for (int threads = 1; threads <= 8; threads++)
        for (int rep = 0; rep < 20; rep++) {
            ft__parallel p;
            int rv;
            ctx *c = run(threads, 1203, 377, rep % 2, &rv, &p);
            if (!c) {
                ftt_fail("out of memory");
                return;
            }
            int below = 1, twice = 0;
            for (size_t i = 0; i < N; i++) {
                twice |= atomic_load(&c->runs[i]) > 1;
                if (i < 377)
                    below &= atomic_load(&c->runs[i]) == 1;
            }
            CHECK(rv == 10 + 377 % 5 && p.failed == 377 && p.failed_value == rv);
            CHECK(p.failed_worker == c->worker_of[377]);
            CHECK(below && !twice);
            if (rep == 0)
                ftt_check(rv == 12 && p.failed == 377 && below && !twice,
                          "%d threads: the lowest failing point (377, value 12), every point "
                          "below it run once", threads);
            free(c);
        }
}

static int count_body(void *c, size_t i, int worker)
{
    (void)worker;
    atomic_fetch_add((atomic_int *)c + i, 1);
    return 0;
}

static void test_edges(void)
{
    atomic_int hits[3];
    for (int i = 0; i < 3; i++)
        atomic_init(&hits[i], 0);
    ft__parallel p = {.n = 0, .n_threads = 4, .body = count_body, .ctx = hits};
    ftt_check(ft__parallel_for(&p) == 0 && atomic_load(&hits[0]) == 0, "no points: nothing run");
    p.n = 3;
    p.n_threads = 16;
    ftt_check(ft__parallel_workers(3, 16) == 3, "16 threads for 3 points: 3 workers");
    ftt_check(ft__parallel_workers(10, 0) == 1 && ft__parallel_workers(100, 1000) == 64,
              "0 threads: 1 worker; 1000: at most 64");
    const int rv = ft__parallel_for(&p);
    ftt_check(rv == 0 && atomic_load(&hits[0]) == 1 && atomic_load(&hits[1]) == 1
                  && atomic_load(&hits[2]) == 1,
              "3 points on 16 threads: each once");
}

int main(void)
{
    test_identical();
    test_failure();
    test_edges();
    return ftt_summary("test_parallel");
}
