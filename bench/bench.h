/* Helpers shared by the benchmarks. */
#ifndef FT_BENCH_H
#define FT_BENCH_H

#include <stdlib.h>
#include <unistd.h>

#include "ft_test.h"

/* OpenBLAS (linked for LAPACK elsewhere in the library) starts spinning worker threads that
 * compete for the two cores; the time-domain module does not use BLAS. Without
 * OPENBLAS_NUM_THREADS the process starts itself again with one thread. */
static inline void bench_one_blas_thread(char **argv)
{
    if (!getenv("OPENBLAS_NUM_THREADS")) {
        setenv("OPENBLAS_NUM_THREADS", "1", 1);
        execv("/proc/self/exe", argv);
    }
}

/* The time-domain benchmarks' rail: UIC60, Timoshenko, undamped. */
static inline ft_rail bench_undamped_uic60(void)
{
    ft_rail r = ftt_uic60(FT_BEAM_TIMOSHENKO);
    r.loss_factor = 0.0;
    return r;
}

#endif
