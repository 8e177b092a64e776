/* floqtrack tests/moving_periodic — check harness and track builders shared by the tests of
 * the periodic-track moving-load module.
 *
 * Every check prints one line with the measured error and its tolerance; a program ends with
 * "N passed, N failed" and exits non-zero on any failure. NaN or infinity never passes. */
#ifndef FT_MPTEST_H
#define FT_MPTEST_H

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/model.h"
#include "floqtrack/moving_periodic.h"

#define MP_T_PI 3.14159265358979323846

static int mpt_passed, mpt_failed;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static inline int mpt_check(int ok, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("%s ", ok ? "ok  " : "FAIL");
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    if (ok)
        mpt_passed++;
    else
        mpt_failed++;
    return ok;
}

/* |got - want| <= rtol * scale (scale = |want| if scale <= 0). */
static inline int mpt_close_c(const char *what, double complex got, double complex want,
                              double rtol, double scale)
{
    const double ref = scale > 0.0 ? scale : cabs(want);
    const double err = cabs(got - want);
    const int ok = isfinite(creal(got)) && isfinite(cimag(got)) && isfinite(ref)
                   && err <= rtol * ref;
    return mpt_check(ok, "%s: got %.12e%+.12ei want %.12e%+.12ei (rel err %.3g, tol %.1g)",
                     what, creal(got), cimag(got), creal(want), cimag(want), err / ref, rtol);
}

static inline int mpt_le(const char *what, double got, double limit)
{
    return mpt_check(isfinite(got) && got <= limit, "%s: %.4g <= %.4g", what, got, limit);
}

static inline int mpt_summary(void)
{
    printf("%d passed, %d failed\n", mpt_passed, mpt_failed);
    return mpt_failed ? 1 : 0;
}

/* The classic UIC60 track of the brief (per rail): Timoshenko rail E 2.1e11, I 3.055e-5,
 * 60 kg/m, A 7.69e-3, G 8.1e10, kappa 0.4, loss 0.02; pad 120 MN/m eta 0.25; sleeper 140 kg;
 * ballast 50 MN/m eta 1.0. */
static inline ft_rail mpt_rail(ft_beam_theory beam)
{
    ft_rail r;
    memset(&r, 0, sizeof r);
    r.beam = beam;
    r.E = 2.1e11;
    r.second_moment = 3.055e-5;
    r.mass = 60.0;
    r.A = 7.69e-3;
    r.G = 8.1e10;
    r.kappa = 0.4;
    r.loss_factor = 0.02;
    return r;
}

static inline ft_support mpt_support(void)
{
    ft_support s;
    memset(&s, 0, sizeof s);
    s.kind = FT_SUPPORT_ELASTIC;
    s.pad.stiffness = 120e6;
    s.pad.loss_factor = 0.25;
    s.has_sleeper = 1;
    s.sleeper_mass = 140.0;
    s.sleeper_pitch_inertia = 5.0;
    s.has_ballast = 1;
    s.ballast.stiffness = 50e6;
    s.ballast.loss_factor = 1.0;
    return s;
}

static inline ft_cell mpt_cell(ft_beam_theory beam, const ft_support *s, ft_layout_kind kind)
{
    ft_rail r = mpt_rail(beam);
    ft_layout L;
    memset(&L, 0, sizeof L);
    L.kind = kind;
    L.spacing = 0.6;
    L.spacings[0] = 0.5;
    L.spacings[1] = 0.7;
    L.angle_deg = 10.0;
    L.gauge = 1.5;
    L.fastener_gap = 0.2;
    ft_cell c;
    char err[256];
    if (ft_cell_build(&c, &r, s, NULL, &L, err, sizeof err) != FT_OK) {
        fprintf(stderr, "cell: %s\n", err);
        exit(2);
    }
    return c;
}

static inline ft_moving_periodic_request mpt_request(const double *V, size_t nV, const double *f,
                                                     size_t nf)
{
    ft_moving_periodic_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds_m_s = V;
    rq.n_speeds = nV;
    rq.f_hz = f;
    rq.n_freq = nf;
    return rq;
}

/* Create a plan or stop the program with the reason. */
static inline ft_moving_periodic_plan *mpt_plan(const ft_cell *c,
                                                const ft_moving_periodic_request *rq)
{
    ft_moving_periodic_plan *p = NULL;
    ft_status st = ft_moving_periodic_plan_create(&p, c, rq);
    if (st != FT_OK) {
        char err[256];
        ft_moving_periodic_check_request(c, rq, err, sizeof err);
        fprintf(stderr, "plan failed (%d): %s\n", (int)st, err);
        exit(2);
    }
    return p;
}

/* One point; stops the program on failure. */
static inline void mpt_eval(ft_moving_periodic_plan *p, double V, double f, double complex *W,
                            double complex *hist, double complex *ex,
                            ft_moving_periodic_point *pt)
{
    ft_status st = ft_moving_periodic_eval(p, V, f, W, hist, ex, pt);
    if (st != FT_OK) {
        fprintf(stderr, "eval V %g f %g failed (%d): %s\n", V, f, (int)st,
                ft_moving_periodic_errmsg(p));
        exit(2);
    }
}

#endif
