/* floqtrack tests/moving — a minimal check harness shared by the moving-load tests.
 *
 * Every check prints one line with the measured error and the tolerance; the program ends with
 * "N passed, N failed" and exits non-zero on any failure. NaN or infinity never passes. */
#ifndef FT_MTEST_H
#define FT_MTEST_H

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/model.h"
#include "floqtrack/moving_load.h"

#undef I
#define MT_I _Complex_I
#define MT_PI 3.14159265358979323846

static int mt_passed, mt_failed;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static inline int mt_check(int ok, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("%s ", ok ? "ok  " : "FAIL");
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    if (ok) {
        mt_passed++;
    } else {
        mt_failed++;
    }
    return ok;
}

/* |got - want| <= rtol |want| + atol; prints the relative error. */
static inline int mt_close(const char *what, double got, double want, double rtol, double atol)
{
    double err = fabs(got - want);
    double rel = want != 0.0 ? err / fabs(want) : err;
    int ok = isfinite(got) && isfinite(want) && err <= rtol * fabs(want) + atol;
    return mt_check(ok, "%s: got %.17g want %.17g (rel err %.3g, rtol %.1g, atol %.1g)", what,
                    got, want, rel, rtol, atol);
}

static inline int mt_close_c(const char *what, double complex got, double complex want, double rtol,
                      double scale)
{
    double err = cabs(got - want);
    double ref = scale > 0.0 ? scale : cabs(want);
    int ok = isfinite(creal(got)) && isfinite(cimag(got)) && err <= rtol * ref;
    return mt_check(ok, "%s: got %.15g%+.15gi want %.15g%+.15gi (rel err %.3g, rtol %.1g)", what,
                    creal(got), cimag(got), creal(want), cimag(want), err / ref, rtol);
}

static inline int mt_summary(void)
{
    printf("%d passed, %d failed\n", mt_passed, mt_failed);
    return mt_failed ? 1 : 0;
}

/* A UIC60-like rail (per rail) and a ballasted-track foundation. */
static inline ft_rail mt_rail(ft_beam_theory beam)
{
    ft_rail r;
    memset(&r, 0, sizeof r);
    r.beam = beam;
    r.E = 2.1e11;
    r.second_moment = 3.055e-5;
    r.mass = 60.21;
    r.A = 7.67e-3;
    r.G = 8.1e10;
    r.kappa = 0.4;
    r.loss_factor = 0.0;
    return r;
}

static inline ft_spring mt_foundation(double loss_factor, double damping)
{
    ft_spring s;
    s.stiffness = 4.0e7;
    s.loss_factor = loss_factor;
    s.damping = damping;
    return s;
}

#endif
