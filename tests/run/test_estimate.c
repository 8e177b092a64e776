/* tests/run — the estimates of ft_run_estimate against what ft_run_case measurably uses.
 *
 * Each study runs in a child process of its own (a fresh peak): the child loads it, estimates
 * it, runs it and reports its peak resident set (getrusage ru_maxrss) and its user time. The
 * studies are chosen so that the analysis, not the process's ~8 MB base, holds most of the
 * memory (Floquet meshes of 4e3 - 1e4 nodes, a 600 m finite track, a defect segment); the
 * two-rail study is small (its estimate near the base), a check of the two-rail formulas' scale.
 *
 * Tolerances, and why:
 *  - memory: estimated / measured peak within [1/1.6, 2.5]. The estimate counts the arrays the
 *    plans and results allocate, not the allocator's slack, the pages of the libraries or the
 *    stack; measured when the estimate was written: 0.9 - 1.8 on these studies. A budget built
 *    on it must not be off by more than a small factor either way.
 *  - work: the estimated seconds on one core (ft_estimate.work_ops at the rate the CLI states,
 *    2e9 operations a second) against the measured user time within a factor of 8 either way:
 *    a timing depends on the machine (measured 0.5 - 3.5 on the development machine); the
 *    budget is about an hour, so a factor of a few is what is promised.
 * Usage: test_estimate STUDIES_DIR
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

#define OPS_PER_SECOND 2e9 /* src/batch/batch.h, FT__OPS_PER_SECOND */

typedef struct measured {
    int ok;
    double est_bytes, est_work, rss_bytes, user_s;
    char msg[1024];
} measured;

static void child(const char *path, const ft_override *ov, size_t n_ov, int n_threads, int fd)
{
    measured m;
    memset(&m, 0, sizeof m);
    ft_study_set set;
    ft_diag diag;
    ft_estimate e;
    ft_run *run = NULL;
    /* every thread of a sweep holds its own solver: the estimate of the same thread count */
    const ft_run_options opts = {.n_threads = n_threads};
    if (ft_study_load(path, ov, n_ov, &set, &diag) != FT_OK) {
        snprintf(m.msg, sizeof m.msg, "load: %s", diag.message);
    } else if (ft_run_estimate_threads(&set.cases[0].study, n_threads, &e) != FT_OK) {
        snprintf(m.msg, sizeof m.msg, "estimate: %s", ft_errmsg());
    } else if (ft_run_case(&run, &set.cases[0].study, &opts) != FT_OK) {
        snprintf(m.msg, sizeof m.msg, "run: %s", ft_errmsg());
    } else {
        struct rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        m.ok = 1;
        m.est_bytes = e.memory_bytes;
        m.est_work = e.work_ops;
        m.rss_bytes = 1024.0 * (double)ru.ru_maxrss;
        m.user_s = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec;
    }
    ft_run_destroy(run);
    if (write(fd, &m, sizeof m) != (ssize_t)sizeof m)
        _exit(3);
    _exit(0);
}

static void check_threads(const char *dir, const char *name, const ft_override *ov, size_t n_ov,
                          int n_threads)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int fds[2];
    if (pipe(fds) != 0) {
        ftt_fail("%s: pipe", name);
        return;
    }
    const pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        child(path, ov, n_ov, n_threads, fds[1]);
    }
    close(fds[1]);
    measured m;
    memset(&m, 0, sizeof m);
    const ssize_t got = read(fds[0], &m, sizeof m);
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!ftt_check(got == (ssize_t)sizeof m && m.ok, "%s (%s%s) on %d threads: ran (%s)", name,
                   n_ov ? ov[0].path : "", n_ov > 1 ? ", ..." : "", n_threads, m.msg))
        return;
    const double rm = m.est_bytes / m.rss_bytes;
    const double est_s = m.est_work / OPS_PER_SECOND;
    const double rw = est_s / (m.user_s > 0.01 ? m.user_s : 0.01);
    printf("%-16s %d thread%s memory: estimated %.3g MB, peak %.3g MB (%.2f); time: estimated "
           "%.3g s, user %.3g s (%.2f)\n", name, n_threads ? n_threads : 2, n_threads == 1 ? ": " : "s:",
           m.est_bytes / 1e6, m.rss_bytes / 1e6, rm, est_s, m.user_s, rw);
#ifdef __SANITIZE_ADDRESS__
    /* AddressSanitizer's shadow memory, redzones and quarantine, and its slower code, are not
       what the estimate describes: the studies still run (leaks, UB), the ratios are shown */
    (void)rm;
    (void)rw;
#else
    ftt_check(rm >= 1.0 / 1.6 && rm <= 2.5, "%s on %d threads: estimated / measured memory "
              "%.3g in [0.625, 2.5]", name, n_threads, rm);
    ftt_check(rw >= 1.0 / 8.0 && rw <= 8.0, "%s on %d threads: estimated / measured time %.3g "
              "in [1/8, 8]", name, n_threads, rw);
#endif
}

/* On one thread and on the default (0: two; the same work, shared by the threads); both: 0
 * where the second thread has nothing of its own to hold (one speed, two rails). */
static void check_study(const char *dir, const char *name, const ft_override *ov, size_t n_ov,
                        int both)
{
    if (both)
        check_threads(dir, name, ov, n_ov, 1);
    check_threads(dir, name, ov, n_ov, 0);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_estimate STUDIES_DIR\n");
        return 2;
    }
    const char *dir = argv[1];
    /* each study made small by its overrides; both: also on two threads */
    static const struct {
        const char *study;
        int both;
        size_t n_ov;
        ft_override ov[3];
    } runs[] = {
        /* bands: a mesh of ~8e3 nodes (2e7 Hz), the scan of the edges; the range is narrow (10
         * kHz: 4 s of user time, 100 kHz took 22 s) because the edge search finds every band
         * (issue 16): from 10 Hz to 2e7 Hz that is hundreds of pinned-pinned bands, each
         * bisected on the 8e3-node mesh (minutes), which the estimate's fixed number of edges
         * does not describe */
        {"classic.yaml", 1, 1,
         {{"analyses.bands", "{f_min: 1.999e7, f_max: 2e7, points: 2, edge_scan_points: 400}"}}},
        /* receptance: two loads' plans and the decay at 1e6 Hz */
        {"receptance.yaml", 1, 3,
         {{"analyses.bands", "{f_min: 10, f_max: 30, points: 2}"},
          {"analyses.receptance.f_max", "1e6"},
          {"analyses.receptance.points", "50"}}},
        /* defects: the segment of the defect sleepers and the localised modes' scan */
        {"defects.yaml", 1, 2,
         {{"analyses.receptance.f_max", "1e5"}, {"analyses.receptance.points", "20"}}},
        /* the time domain: a 600 m finite track, one speed */
        {"corrugation.yaml", 0, 3,
         {{"analyses.time_domain.track_length", "600"},
          {"analyses.time_domain.speeds", "{min: 100, max: 100, step: 10, unit: km/h}"},
          {"analyses.time_domain.history", "[]"}}},
        /* two speeds: each of the two threads a run of its own (its factor) on the shared plan */
        {"corrugation.yaml", 1, 3,
         {{"analyses.time_domain.track_length", "600"},
          {"analyses.time_domain.speeds", "{min: 100, max: 110, step: 10, unit: km/h}"},
          {"analyses.time_domain.history", "[]"}}},
        /* two rails on beam sleepers (the first variant): the rails' and the sleeper's meshes */
        {"under-sleeper-pads.yaml", 0, 0, {{NULL, NULL}}},
        /* the two-rail time domain: a 120 m track of beam sleepers (the intact case), one speed */
        {"fractured-sleeper-wheelset.yaml", 0, 1, {{"analyses.time_domain.track_length", "120"}}},
        /* the one-rail crosscheck: the harmonic runs of (a) and (d), the speeds of (b), (c) */
        {"crosscheck.yaml", 0, 2,
         {{"analyses.crosscheck.points", "2"}, {"analyses.crosscheck.track_length", "80"}}},
        /* the two-rail crosscheck: the finite track's static, harmonic and impulse runs per
         * family (2 frequencies of (a), an 80 m track: about 13 s of user time) */
        {"crosscheck-two-rail.yaml", 0, 2,
         {{"analyses.crosscheck.points", "2"}, {"analyses.crosscheck.track_length", "80"}}},
        /* the moving pairs on beam sleepers: the sleepers' condensation at every evaluation */
        {"two-rail-moving.yaml", 0, 2,
         {{"analyses.moving_load.speed.points", "2"},
          {"analyses.moving_load.frequency.points", "2"}}},
        /* the periodic track's deflection lines (3 speeds x 402 points), the sweep small */
        {"moving-load-track.yaml", 0, 2,
         {{"analyses.moving_load.speed.points", "2"},
          {"analyses.moving_load.frequency.points", "2"}}},
    };
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++)
        check_study(dir, runs[i].study, runs[i].n_ov ? runs[i].ov : NULL, runs[i].n_ov,
                    runs[i].both);
    return ftt_summary("estimate");
}
