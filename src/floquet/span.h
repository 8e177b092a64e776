/* Exact span solutions of the rail (internal).
 *
 * State y = (w, psi, M, Q) with w' = psi + Q/(kappa G A), psi' = M/EI, M' = -Q - rho I w^2 psi,
 * Q' = -(rho A w^2 - k_f) w (k_f: Winkler foundation per metre, 0 between discrete supports).
 * Euler-Bernoulli drops 1/(kappa G A) and rho I, Rayleigh drops 1/(kappa G A). Across a span
 * y(L) = expm(A L) y(0), evaluated in closed form by the Cayley-Hamilton / Sylvester formula
 * (docs/theory-bands.md): A has eigenvalues +-sqrt(sigma_1), +-sqrt(sigma_2) with
 * sigma^2 + p sigma + q = 0, and expm(A L) = C(A^2) + A S(A^2), C(s) = cosh(sqrt(s) L),
 * S(s) = sinh(sqrt(s) L)/sqrt(s), both entire in s, so no branch choice is needed.
 */
#ifndef FT_FLOQUET_SPAN_H
#define FT_FLOQUET_SPAN_H

#include <complex.h>

#include "floqtrack/model.h"
#include "model/model_internal.h"

/* The coefficients of the state matrix at one frequency. */
typedef struct ft__beam {
    double complex a;  /* 1/(kappa G A), 0 for Euler-Bernoulli and Rayleigh */
    double complex b;  /* 1/EI                                              */
    double complex c;  /* rho I omega^2, 0 for Euler-Bernoulli              */
    double complex d;  /* rho A omega^2 - k_f                               */
    double complex sigma[2]; /* roots of sigma^2 + p sigma + q = 0          */
} ft__beam;

/* Fill the coefficients for a rail at angular frequency omega; foundation (N/m^2) may be
 * NULL. undamped != 0 ignores every loss factor and damping. */
void ft__beam_at(ft__beam *beam, const ft_rail *rail, const ft_spring *foundation,
                 double omega, int undamped);

/* What ft__beam_at computes that does not depend on omega (the section's properties, 1/EI and
 * 1/kGA with and without the loss factor), made once by a plan; ft__beam_eval then gives at
 * omega the same bits as ft__beam_at (ft__beam_at is the two in turn). The rail and the
 * foundation are referred to, not copied: they must outlive bc. */
typedef struct ft__beam_const {
    const ft_rail *rail;
    const ft_spring *foundation; /* NULL: none                                  */
    double rhoA, rhoI;           /* kg/m, kg m (rhoI 0 for Euler-Bernoulli)       */
    double complex b[2], a[2];   /* [0] damped, [1] undamped: 1/EI, 1/(kappa G A) */
} ft__beam_const;

void ft__beam_plan(ft__beam_const *bc, const ft_rail *rail, const ft_spring *foundation);
void ft__beam_eval(ft__beam *beam, const ft__beam_const *bc, double omega, int undamped);

/* The largest |sqrt(sigma)|: the fastest spatial growth rate of any wave, 1/m. */
double ft__beam_max_rate(const ft__beam *beam);

/* Transfer matrix expm(A L), row-major 4x4. */
void ft__span_transfer(const ft__beam *beam, double L, double complex T[16]);

/* Dynamic stiffness of a span, dofs (w_L, psi_L, w_R, psi_R), row-major 4x4, forces
 * (Q-like, M-like) conjugate to (w, psi) applied to the span's ends. Returns 0, or -1 when
 * the span is at a clamped-clamped natural frequency (singular transfer block). If cond is
 * not NULL it receives |det T12| / (|T12_11 T12_22| + |T12_12 T12_21|): near 0 close to such
 * a frequency, where D has a pole and loses about eps/cond of relative accuracy. With floor
 * finite, *cond = min(that indicator, floor): a solver that only compares the indicator with
 * floor is spared its moduli where a bound shows it above; floor = INFINITY gives the
 * indicator itself (the exact path, no bound taken). D does not depend on floor. */
int ft__span_stiffness(const ft__beam *beam, double L, double complex D[16], double *cond,
                       double floor);

/* The number of natural frequencies below omega of a span of length L clamped at both ends
 * (w = psi = 0), for the undamped beam at omega (a Wittrick-Williams count, docs/theory-bands.md
 * "Counting natural frequencies"): the span is halved until a Rayleigh-quotient lower bound of
 * the fundamental of the pieces exceeds omega (no mode: count 0), then J(L) = 2 J(L/2) +
 * s{D_RR(L/2) + D_LL(L/2)}, s{} the number of negative eigenvalues of the stiffness of the
 * joint. Returns 0, or -1 when a piece is at one of its own clamped-clamped frequencies. */
int ft__span_clamped_count(const ft__beam *beam, const ft__rail_props *rp, double L,
                           double omega, long *count);

/* The number of negative eigenvalues of the real symmetric 2x2 [[p, q], [q, r]]. */
int ft__sym2_neg(double p, double q, double r);

/* Invert a 2x2 (row-major); returns -1 if it is singular or its determinant not finite. */
int ft__inv2(const double complex M[4], double complex R[4]);

#endif
