/* tests/receptance — shared helpers of the receptance checks.
 *
 * Two parts:
 *  - reporting (failure counter, relative errors, worst-error trackers) and the standard
 *    UIC60 track of the checks;
 *  - an independent LONG FINITE MODEL of the track (fm_*): the rail in exact span dynamic
 *    stiffness elements (Euler-Bernoulli in closed form, or any beam theory from a matrix
 *    exponential of the state matrix), every sleeper as its own degree(s) of freedom, free rail
 *    ends, solved as one banded complex system (LAPACKE_zgbsv). It uses no library code: only
 *    the plain data structs ft_rail / ft_support of the public header carry the parameters.
 */
#ifndef FT_RTEST_H
#define FT_RTEST_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/receptance.h"

#if defined(__GNUC__)
#define RT_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define RT_PRINTF(a, b)
#endif

extern int rt_failures;

/* Print "FAIL ..." and count it. */
void rt_fail(const char *fmt, ...) RT_PRINTF(1, 2);

/* |got - want| / |want| (|want| = 0: |got|). */
double rt_relerr(double complex got, double complex want);

/* Worst error of one comparison, with where it occurred. */
typedef struct rt_worst {
    double err;
    double f_hz;
    char where[128];
} rt_worst;

void rt_worst_init(rt_worst *w);
void rt_worst_update(rt_worst *w, double err, double f_hz, const char *fmt, ...) RT_PRINTF(4, 5);
/* Print "name: worst err at f Hz (where)" and fail when err > tol. */
void rt_worst_report(const rt_worst *w, const char *name, double tol);

/* log-spaced point i of n in [a, b] */
double rt_logspace(double a, double b, int i, int n);

/* The standard track of the checks: UIC60 (E 2.1e11, I 3.055e-5, 60 kg/m, A 7.69e-3,
 * G 8.1e10, kappa 0.4, loss 0.02); pad 120e6 N/m eta 0.25, sleeper 140 kg, ballast 50e6 N/m
 * eta 1.0. */
ft_rail rt_uic60(ft_beam_theory beam);
ft_support rt_chain(void);

/* ft_cell_build with a printed failure; 0 on success. */
int rt_build(ft_cell *cell, const ft_rail *rail, const ft_support *support,
             const ft_spring *foundation, const ft_layout *layout);

/* Library receptances for n_f frequencies: out[(k * n_load + i) * n_resp + j]. 0 on success
 * (failures are printed and counted). */
int rt_library(const ft_cell *cell, const double *x_load, size_t n_load, const double *x_resp,
               size_t n_resp, const double *f_hz, size_t n_f, int undamped, double complex *out);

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

#endif
