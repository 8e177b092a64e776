/* tests/receptance — shared helpers of the receptance checks.
 *
 * Two parts:
 *  - reporting (relative errors, worst-error trackers) on the checks of tests/common/ft_test.h,
 *    and the library glue (rt_build, rt_library); header-only, so that every failure is
 *    counted in the test program's own translation unit (ft_test.h's counters are static);
 *  - an independent LONG FINITE MODEL of the track (fm_*): the rail in exact span dynamic
 *    stiffness elements (Euler-Bernoulli in closed form, or any beam theory from a matrix
 *    exponential of the state matrix), every sleeper as its own degree(s) of freedom, free rail
 *    ends, solved as one banded complex system (LAPACKE_zgbsv). It uses no library code: only
 *    the plain data structs ft_rail / ft_support of the public header carry the parameters.
 */
#ifndef FT_RTEST_H
#define FT_RTEST_H

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/receptance.h"
#include "ft_test.h"

/* ---- reporting: the checks of tests/common/ft_test.h, and ------------------------------- */

/* |got - want| / |want| (|want| = 0: |got|). */
static inline double rt_relerr(double complex got, double complex want)
{
    const double d = cabs(got - want), s = cabs(want);
    if (!isfinite(d))
        return INFINITY;
    return s > 0.0 ? d / s : d;
}

/* Worst error of one comparison, with where it occurred. */
typedef struct rt_worst {
    double err;
    double f_hz;
    char where[128];
} rt_worst;

static inline void rt_worst_init(rt_worst *w)
{
    w->err = 0.0;
    w->f_hz = 0.0;
    w->where[0] = '\0';
}

FTT_PRINTF(4, 5)
static inline void rt_worst_update(rt_worst *w, double err, double f_hz, const char *fmt, ...)
{
    if (isnan(err))
        err = INFINITY;
    if (w->where[0] != '\0' && err <= w->err)
        return;
    w->err = err;
    w->f_hz = f_hz;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->where, sizeof w->where, fmt, ap);
    va_end(ap);
}

/* Print "name: worst err at f Hz (where)" and fail when err > tol. */
static inline void rt_worst_report(const rt_worst *w, const char *name, double tol)
{
    ftt_check(w->err <= tol, "%-58s worst %.3e at %8.2f Hz (%s), tol %.0e", name, w->err,
              w->f_hz, w->where, tol);
}

/* The standard track of the checks is ftt_uic60 / ftt_chain (tests/common/ft_test.h). */

/* The layouts of the case tables: classic, bi-periodic {s0, s1}, double-fastener (spacing,
 * gap between the two fasteners of a sleeper); every other field zero. */
static inline ft_layout rt_layout(ft_layout_kind kind, double spacing, double second)
{
    ft_layout l;
    memset(&l, 0, sizeof l);
    l.kind = kind;
    if (kind == FT_LAYOUT_BIPERIODIC) {
        l.spacings[0] = spacing;
        l.spacings[1] = second;
    } else {
        l.spacing = spacing;
        l.fastener_gap = second;
    }
    return l;
}

/* The support of the double-fastener cases: the standard chain with a sleeper pitch inertia
 * (kg m^2), so that the two fasteners of a sleeper are coupled through its rotation. */
static inline ft_support rt_double_fastener_support(void)
{
    ft_support s = ftt_chain();
    s.sleeper_pitch_inertia = 4.0;
    return s;
}

/* ft_cell_build with a printed failure; 0 on success. */
static inline int rt_build(ft_cell *cell, const ft_rail *rail, const ft_support *support,
                           const ft_spring *foundation, const ft_layout *layout)
{
    char err[256] = "";
    if (ft_cell_build(cell, rail, support, foundation, layout, err, sizeof err) != FT_OK) {
        ftt_fail("ft_cell_build (%s): %s", ft_layout_kind_name(layout->kind), err);
        return -1;
    }
    return 0;
}

/* The cell of the standard rail (ftt_uic60 of theory) on support and layout (rt_build). */
static inline int rt_uic60_cell(ft_cell *cell, ft_beam_theory theory, const ft_support *support,
                                const ft_layout *layout)
{
    const ft_rail rail = ftt_uic60(theory);
    return rt_build(cell, &rail, support, NULL, layout);
}

/* |lambda_1| = exp(Re mu) per period of the least attenuated wave at f_hz[0..n-1]. Returns -1
 * (lam all NaN) if the Floquet solver cannot be created, else 0; failures are printed and
 * counted, and a frequency where the solve fails gives NaN. */
static inline int rt_lambda1(const ft_cell *cell, const double *f_hz, int n, int undamped,
                             double *lam)
{
    ft_floquet *fq = NULL;
    const ft_floquet_options fo = {.f_max_hz = 5000.0};
    if (ft_floquet_create(&fq, cell, &fo) != FT_OK) {
        ftt_fail("ft_floquet_create: %s", ft_floquet_errmsg(fq));
        ft_floquet_destroy(fq);
        for (int k = 0; k < n; k++)
            lam[k] = NAN;
        return -1;
    }
    for (int k = 0; k < n; k++) {
        ft_bloch_wave wv[2];
        if (ft_floquet_solve(fq, 2.0 * M_PI * f_hz[k], undamped, wv) != FT_OK) {
            ftt_fail("ft_floquet_solve at %g Hz", f_hz[k]);
            lam[k] = NAN;
        } else {
            lam[k] = exp(creal(wv[0].mu));
        }
    }
    ft_floquet_destroy(fq);
    return 0;
}

/* Library receptances for n_f frequencies: out[(k * n_load + i) * n_resp + j]. 0 on success
 * (failures are printed and counted). */
static inline int rt_library(const ft_cell *cell, const double *x_load, size_t n_load,
                             const double *x_resp, size_t n_resp, const double *f_hz, size_t n_f,
                             int undamped, double complex *out)
{
    double fmax = 0.0;
    for (size_t k = 0; k < n_f; k++)
        fmax = fmax < f_hz[k] ? f_hz[k] : fmax;
    ft_receptance_plan *plan = NULL;
    ft_status st = ft_receptance_plan_create(&plan, cell, x_load, n_load, x_resp, n_resp, fmax);
    if (st != FT_OK) {
        ftt_fail("ft_receptance_plan_create: %s", ft_receptance_errmsg(plan));
        ft_receptance_plan_destroy(plan);
        return -1;
    }
    int rc = 0;
    for (size_t k = 0; k < n_f; k++) {
        st = ft_receptance_eval(plan, 2.0 * M_PI * f_hz[k], undamped, out + k * n_load * n_resp);
        if (st != FT_OK) {
            ftt_fail("ft_receptance_eval at %g Hz: %s", f_hz[k], ft_receptance_errmsg(plan));
            rc = -1;
            for (size_t j = 0; j < n_load * n_resp; j++)
                out[k * n_load * n_resp + j] = NAN;
        }
    }
    ft_receptance_plan_destroy(plan);
    return rc;
}

/* ---- the independent finite model ------------------------------------------------------ */

/* K = k (1 + i eta) + i omega c */
double complex fm_spring(const ft_spring *s, double omega);

/* Span dynamic stiffness, 4x4 row-major on (w_0, psi_0, w_L, psi_L), entries = the end force
 * and moment (conjugate to w and psi) needed to hold the span in that displacement state.
 * fm_span_eb: Euler-Bernoulli in closed form (cos kL cosh kL). fm_span_expm: from the
 * transfer matrix expm(A L) of the state y = (w, psi, M, Q), by scaling and squaring; the beam
 * theory of `rail` decides which terms of A are present. undamped: loss factor ignored. */
void fm_span_eb(const ft_rail *rail, double omega, double L, int undamped, double complex K[16]);
int fm_span_expm(const ft_rail *rail, double omega, double L, int undamped, double complex K[16]);
/* The transfer matrix itself (row-major 4x4), y(L) = T y(0). */
void fm_transfer_expm(const ft_rail *rail, double omega, double L, int undamped,
                      double complex T[16]);

/* One support body of the finite model. */
typedef struct fm_body {
    int n_f;            /* 1 or 2 fasteners                                          */
    double x[2];        /* fastener positions on the rail, m (global)                */
    double xc;          /* sleeper centre, m (lever arms of a two-fastener sleeper)  */
    ft_support s;       /* chain parameters; FT_SUPPORT_RIGID: w = 0 at the fastener(s) */
    int ballast_split;  /* two fasteners: the ballast is two springs kb/2 under the fasteners
                           (heave kb, pitch kb g^2/4); else heave kb and pitch s.ballast_pitch */
} fm_body;

typedef struct fm_model {
    ft_rail rail;
    int use_expm;          /* 1: spans from fm_span_expm; 0: fm_span_eb (Euler-Bernoulli only) */
    double x_left, x_right; /* free rail ends, m                                           */
    size_t n_body;
    const fm_body *body;
} fm_model;

/* Unit vertical force at x_load, deflections at x_resp (all within [x_left, x_right]).
 * Returns 0 on success. */
int fm_receptance(const fm_model *m, double omega, double x_load, const double *x_resp,
                  size_t n_resp, double complex *w);

/* The natural frequencies below omega of the undamped finite model (Wittrick-Williams): the rail
 * cut into pieces no longer than h_max (each checked to have no clamped-clamped mode below
 * omega, so J0 = 0), the negative eigenvalues of the assembled real dynamic stiffness by
 * L D L^T of its band; rail ends free, or clamped (w = psi = 0). Returns 0, or -1. */
int fm_count(const fm_model *m, double omega, int clamped_ends, double h_max, long *count);
/* The longest piece l0 / 2^k whose clamped-clamped fundamental is above omega by fm_count's
 * bound. */
double fm_piece_max(const ft_rail *rail, double omega, double l0);

#endif
