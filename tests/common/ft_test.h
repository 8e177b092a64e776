/* tests/common — the check/report helpers and the standard track shared by the tests and the
 * benchmarks (header-only; meson adds tests/common to the include path: #include "ft_test.h").
 *
 * Checks. Every check counts as passed or failed; ftt_summary() prints "NAME: N passed,
 * N failed" and returns the exit status (1 on any failure). No comparison passes on a NaN.
 * The reporting checks print one line each, "ok   ..." or "FAIL ...": ftt_check, ftt_close,
 * ftt_close_c, ftt_le, ftt_within, ftt_require, ftt_rel_report, ftt_fail (always a failure).
 * The quiet ones, meant for loops, print only a failure: ftt_rel, ftt_expect, CHECK(cond).
 * The counters are static: they belong to the translation unit that includes this header. Call
 * the checks from the test program's own file (or from static functions of the headers it
 * includes), never from a separately compiled helper library, whose counts would be lost.
 *
 * The standard track of the checks (per rail):
 *  - FTT_UIC60 / ftt_uic60(beam): UIC60 rail, E 2.1e11 Pa, I 3.055e-5 m^4, 60 kg/m,
 *    A 7.69e-3 m^2, G 8.1e10 Pa, kappa 0.4, loss factor 0.02 (Timoshenko for FTT_UIC60);
 *  - FTT_CHAIN / ftt_chain(): pad 120e6 N/m eta 0.25, sleeper 140 kg, ballast 50e6 N/m
 *    eta 1.0 (no pitch inertia, no ballast pitch stiffness, no viscous damping);
 *  - ftt_uic60e1(beam), ftt_winkler(eta, c): the continuous-foundation track of the moving-load
 *    checks: the 60E1 catalogue section (60.21 kg/m, A 7.67e-3 m^2, otherwise as FTT_UIC60 but
 *    undamped) on a 40 MN/m^2 Winkler foundation;
 *  - FTT_WHEEL: the wheel of the time-domain checks.
 * A test that needs other values copies the constant and changes the fields it needs, in sight.
 */
#ifndef FT_TEST_H
#define FT_TEST_H

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "floqtrack/model.h"

#if defined(__GNUC__)
#define FTT_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define FTT_PRINTF(a, b)
#endif

#define FTT_PI 3.14159265358979323846

/* 1 when the test is to run its lighter variant (environment FT_TEST_LIGHT=1: meson sets it in
 * a build with the sanitizers, README "Tests"): fewer frequencies, speeds or cases, never another
 * bound, and every code path of the full test. */
static inline int ftt_light(void)
{
    const char *e = getenv("FT_TEST_LIGHT");
    return e && e[0] == '1' && e[1] == '\0';
}

/* ---- counting and reporting ------------------------------------------------------------ */

static int ftt_passed, ftt_failed;

/* Count one check; returns ok. */
static inline int ftt_count(int ok)
{
    if (ok)
        ftt_passed++;
    else
        ftt_failed++;
    return ok;
}

static inline int ftt_vcheck(int ok, const char *fmt, va_list ap)
    __attribute__((format(printf, 2, 0)));
static inline int ftt_vcheck(int ok, const char *fmt, va_list ap)
{
    printf("%s ", ok ? "ok  " : "FAIL");
    vprintf(fmt, ap);
    printf("\n");
    fflush(stdout);
    return ftt_count(ok);
}

/* Print "ok   <message>" or "FAIL <message>" and count it; returns ok. */
FTT_PRINTF(2, 3) static inline int ftt_check(int ok, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ftt_vcheck(ok, fmt, ap);
    va_end(ap);
    return ok;
}

/* The same, quiet: prints "FAIL <message>" only on failure (for checks inside loops). */
FTT_PRINTF(2, 3) static inline int ftt_expect(int ok, const char *fmt, ...)
{
    if (ok)
        return ftt_count(1);
    va_list ap;
    va_start(ap, fmt);
    ftt_vcheck(0, fmt, ap);
    va_end(ap);
    return 0;
}

/* Print "FAIL <message>" and count a failure. */
FTT_PRINTF(1, 2) static inline void ftt_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ftt_vcheck(0, fmt, ap);
    va_end(ap);
}

/* Print "NAME: N passed, N failed"; returns the exit status (0 only if nothing failed). */
static inline int ftt_summary(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, ftt_passed, ftt_failed);
    fflush(stdout);
    return ftt_failed ? 1 : 0;
}

/* A test run as PROG STUDIES_DIR: path = STUDIES_DIR/file; 0, or 2 (the exit status) after
 * the usage line on stderr. */
static inline int ftt_studies_arg(int argc, char **argv, const char *file, char *path, size_t len)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s STUDIES_DIR\n", argv[0]);
        return 2;
    }
    snprintf(path, len, "%s/%s", argv[1], file);
    return 0;
}

/* A quiet boolean check: prints "FILE:LINE: check failed: COND" to stderr on failure. */
#define CHECK(cond)                                                                               \
    do {                                                                                          \
        if (!(cond)) {                                                                            \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);              \
            ftt_count(0);                                                                         \
        } else {                                                                                  \
            ftt_count(1);                                                                         \
        }                                                                                         \
    } while (0)

/* ---- comparisons ------------------------------------------------------------------------ */

/* |got - want| <= rtol |want| + atol; prints the relative error. */
static inline int ftt_close(const char *what, double got, double want, double rtol, double atol)
{
    const double err = fabs(got - want);
    const double rel = want != 0.0 ? err / fabs(want) : err;
    const int ok = isfinite(got) && isfinite(want) && err <= rtol * fabs(want) + atol;
    return ftt_check(ok, "%s: got %.17g want %.17g (rel err %.3g, rtol %.1g, atol %.1g)", what,
                     got, want, rel, rtol, atol);
}

/* |got - want| <= rtol * scale (scale = |want| if scale <= 0). */
static inline int ftt_close_c(const char *what, double complex got, double complex want,
                              double rtol, double scale)
{
    const double ref = scale > 0.0 ? scale : cabs(want);
    const double err = cabs(got - want);
    const int ok = isfinite(creal(got)) && isfinite(cimag(got)) && isfinite(ref)
                   && err <= rtol * ref;
    return ftt_check(ok, "%s: got %.15g%+.15gi want %.15g%+.15gi (rel err %.3g, rtol %.1g)",
                     what, creal(got), cimag(got), creal(want), cimag(want), err / ref, rtol);
}

/* got <= limit. */
static inline int ftt_le(const char *what, double got, double limit)
{
    return ftt_check(isfinite(got) && got <= limit, "%s: %.4g <= %.4g", what, got, limit);
}

/* The worst error of a sweep against its tolerance (NaN fails); detail may be NULL. */
static inline int ftt_within(const char *name, double worst, double tol, const char *detail)
{
    return ftt_check(worst <= tol, "%-58s worst %.3e  tol %.1e  %s", name, worst, tol,
                     detail ? detail : "");
}

/* A named boolean check; detail may be NULL. */
static inline int ftt_require(const char *name, int ok, const char *detail)
{
    return ftt_check(ok, "%-58s %s", name, detail ? detail : "");
}

/* Relative error |got - want| / max(|want|, 1e-300) <= tol, quiet: prints only a failure. */
static inline int ftt_rel(const char *what, double got, double want, double tol)
{
    const double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(err <= tol)) {
        printf("FAIL %s: got %.15g want %.15g (rel %.2e > %.1e)\n", what, got, want, err, tol);
        fflush(stdout);
    }
    return ftt_count(err <= tol);
}

/* The same relative check, printed whether it passes or not. */
static inline int ftt_rel_report(const char *what, double got, double want, double tol)
{
    const double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    return ftt_check(err <= tol, "%-58s got %.9e want %.9e rel %.2e (tol %.0e)", what, got,
                     want, err, tol);
}

/* C = A B for 4 x 4 complex matrices in row order; C may be A or B. */
static inline void ftt_mat4_mul(const double complex *A, const double complex *B,
                                double complex *C)
{
    double complex R[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double complex acc = 0.0;
            for (int k = 0; k < 4; k++)
                acc += A[4 * i + k] * B[4 * k + j];
            R[4 * i + j] = acc;
        }
    for (int i = 0; i < 16; i++)
        C[i] = R[i];
}

/* A new folder $TMPDIR/NAME-XXXXXX (/tmp where TMPDIR is unset or empty) into dir (len
 * bytes); 0, or -1 with the reason on stderr. */
static inline int ftt_tmpdir(char *dir, size_t len, const char *name)
{
    const char *base = getenv("TMPDIR");
    snprintf(dir, len, "%s/%s-XXXXXX", base && base[0] ? base : "/tmp", name);
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return -1;
    }
    return 0;
}

/* A uniform number in (0, 1) from the xorshift64* generator (Vigna 2016) of state *s (not
 * 0): reproducible noise for the tests. */
static inline double ftt_uniform(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return ((double)((*s * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
}

/* ---- grids and clocks -------------------------------------------------------------------- */

/* Point i of n log-spaced in [a, b] (n < 2: a). */
static inline double ftt_logspace(double a, double b, int i, int n)
{
    if (n < 2)
        return a;
    return a * pow(b / a, (double)i / (double)(n - 1));
}

/* Seconds on the monotonic clock and of process CPU time (benchmarks). */
static inline double ftt_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double ftt_cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the standard track ------------------------------------------------------------------ */

/* Initialisers, usable for static constants: static const ft_rail uic60 = FTT_UIC60; */
#define FTT_UIC60                                                                                 \
    {                                                                                             \
        .beam = FT_BEAM_TIMOSHENKO, .E = 2.1e11, .second_moment = 3.055e-5, .mass = 60.0,         \
        .A = 7.69e-3, .G = 8.1e10, .kappa = 0.4, .loss_factor = 0.02                              \
    }
#define FTT_CHAIN                                                                                 \
    {                                                                                             \
        .kind = FT_SUPPORT_ELASTIC, .pad = {120e6, 0.25, 0.0}, .has_sleeper = 1,                  \
        .sleeper_mass = 140.0, .has_ballast = 1, .ballast = {50e6, 1.0, 0.0}                      \
    }

/* The wheel of the time-domain checks (an ft_time_domain_vehicle): wheel 586 kg, its share of
 * the body 7414 kg on a primary suspension of 0.88e6 N/m and 4e3 N s/m, Hertz constant
 * 9.3e10 N/m^1.5. */
#define FTT_WHEEL {586.0, 7414.0, 0.88e6, 4e3, 9.3e10}

static inline ft_rail ftt_uic60(ft_beam_theory beam)
{
    ft_rail r = FTT_UIC60;
    r.beam = beam;
    return r;
}

static inline ft_support ftt_chain(void)
{
    const ft_support s = FTT_CHAIN;
    return s;
}

static inline ft_rail ftt_uic60e1(ft_beam_theory beam)
{
    ft_rail r = FTT_UIC60;
    r.beam = beam;
    r.mass = 60.21;
    r.A = 7.67e-3;
    r.loss_factor = 0.0;
    return r;
}

static inline ft_spring ftt_winkler(double loss_factor, double damping)
{
    const ft_spring s = {4.0e7, loss_factor, damping};
    return s;
}

/* ft_cell_build into *c; 1, or 0 with the failure "what: reason" counted (ftt_fail). */
static inline int ftt_cell_or_fail(ft_cell *c, const ft_rail *rail, const ft_support *support,
                                   const ft_spring *foundation, const ft_layout *layout,
                                   const char *what)
{
    char err[256] = "";
    if (ft_cell_build(c, rail, support, foundation, layout, err, sizeof err) != FT_OK) {
        ftt_fail("%s: %s", what, err);
        return 0;
    }
    return 1;
}

/* ft_cell_build, or stop the program (exit status 2) with the reason. */
static inline ft_cell ftt_cell_or_exit(const ft_rail *rail, const ft_support *support,
                                       const ft_spring *foundation, const ft_layout *layout)
{
    ft_cell c;
    char err[256] = "";
    if (ft_cell_build(&c, rail, support, foundation, layout, err, sizeof err) != FT_OK) {
        fprintf(stderr, "ft_cell_build (%s): %s\n", ft_layout_kind_name(layout->kind), err);
        exit(2);
    }
    return c;
}

#endif
