/* tests/reference — independent reference implementations (no floqtrack code is used here).
 *
 * Everything in refmath.c is re-derived for this suite from the beam equations; it does not
 * include or call the library, so it can also be checked on its own (test_ref_self.c).
 *
 * Conventions, the same as the library's: time dependence exp(+i omega t); a loss factor eta
 * multiplies a stiffness by (1 + i eta) (for the rail: E and G); rail density rho = mass / A;
 * a Bloch wave has lambda = exp(mu) per period, decaying towards +x when Re mu < 0;
 * z = lambda + 1/lambda = 2 cosh mu.
 *
 * Note on the name I: <complex.h> defines the macro I (the imaginary unit). This suite never
 * uses it (the second moment of area is a plain identifier, ref_beam.Iy / ft_rail.second_moment)
 * and writes the imaginary unit as REF_J; I is undefined here so that a stray use fails.
 */
#ifndef FT_REFMATH_H
#define FT_REFMATH_H

#include <complex.h>
#undef I

#include <stddef.h>

#define REF_J (CMPLX(0.0, 1.0))
#define REF_PI 3.14159265358979323846

typedef double complex cplx;

/* ---- 4x4 complex matrices (row-major) ------------------------------------------------- */
typedef struct ref_m4 { cplx a[4][4]; } ref_m4;

void ref_m4_identity(ref_m4 *m);
void ref_m4_mul(ref_m4 *c, const ref_m4 *a, const ref_m4 *b); /* c = a b (c may alias) */
double ref_m4_norm1(const ref_m4 *m);
/* expm by scaling and squaring of a Taylor series (Higham, "Functions of Matrices", 2008,
 * ch. 10: scale so that ||A/2^s||_1 <= 1/4, sum the series to round-off, square s times). */
void ref_m4_expm(ref_m4 *e, const ref_m4 *a);
cplx ref_m4_det(const ref_m4 *m);
/* Eigenvalues by LAPACKE_zgeev (balancing included). Returns 0 on success. */
int ref_m4_eig(const ref_m4 *m, cplx ev[4]);

/* ---- beam ------------------------------------------------------------------------------ */
typedef enum ref_theory { REF_EB = 0, REF_RAYLEIGH = 1, REF_TIMOSHENKO = 2 } ref_theory;

typedef struct ref_beam {
    ref_theory theory;
    double E, Iy, mass, A, G, kappa, eta;
} ref_beam;

/* UIC60 as given in the brief: E 2.1e11, I 3.055e-5, mass 60, A 7.69e-3, G 8.1e10,
 * kappa 0.4, loss 0.02. */
ref_beam ref_uic60(ref_theory theory);

/* Complex EI, kappa G A and the inertias of a beam (undamped: eta = 0). */
void ref_beam_props(const ref_beam *b, int undamped, cplx *EI, cplx *kGA, double *rhoA,
                    double *rhoI);

/* The state y = (w, psi, M, Q) obeys y' = A y with (Timoshenko, exp(+i w t)):
 *   w'   = psi + Q/(kappa G A)          (Q = kappa G A (w' - psi))
 *   psi' = M/(E I)                      (M = E I psi')
 *   M'   = -rho I omega^2 psi - Q       (rotary balance  rho I psi_tt = M' + Q)
 *   Q'   = -(rho A omega^2 - c) w       (heave balance   rho A w_tt = Q' - c w)
 * c is a Winkler foundation per metre (0 for a free span). Rayleigh drops 1/(kappa G A),
 * Euler-Bernoulli also rho I. A point spring K at x0 (force -K w(x0) on the rail) makes the
 * jump Q(x0+) = Q(x0-) + K w(x0).
 * All matrices are formed in the scaled state yhat = (w, psi/s, M/(E0 I s^2), Q/(E0 I s^3))
 * with a real scale wavenumber s (any s > 0 gives the same eigenvalues; a good s balances the
 * matrix for expm and zgeev). */
typedef struct ref_tm {
    const ref_beam *beam;
    int undamped;
    double omega;
    double s;        /* scale wavenumber, 1/m */
    cplx foundation; /* Winkler c, N/m^2      */
} ref_tm;

void ref_tm_init(ref_tm *tm, const ref_beam *b, int undamped, double omega, double length_scale,
                 cplx foundation);
void ref_tm_generator(const ref_tm *tm, ref_m4 *A);            /* scaled A            */
void ref_tm_span(const ref_tm *tm, double L, ref_m4 *T);       /* scaled expm(A L)    */
void ref_tm_support(const ref_tm *tm, cplx K, ref_m4 *S);      /* scaled jump matrix  */

/* A periodic cell for the transfer-matrix reference: n point springs K[j] at x[j] (sorted,
 * 0 <= x < period). T = E(period - x_n) S_n ... E(x_2 - x_1) S_1 E(x_1). */
void ref_tm_cell(const ref_tm *tm, double period, size_t n, const double *x, const cplx *K,
                 ref_m4 *T);

/* From a reciprocal 4x4 transfer matrix: pair the eigenvalues as (lambda, 1/lambda) (the
 * pairing of the four that minimises sum |lambda_i lambda_j - 1|) and return z = lambda_i +
 * lambda_j of the two pairs, least attenuated (smallest |log|lambda||) first. *pair_res (if
 * not NULL) gets max |lambda_i lambda_j - 1| of the chosen pairing. Returns 0 on success. */
int ref_tm_z(const ref_m4 *T, cplx z[2], double *pair_res);

/* Same z from the characteristic polynomial: for det T = 1 and a palindromic polynomial
 * lambda^4 - a lambda^3 + b lambda^2 - a lambda + 1, z^2 - a z + (b - 2) = 0 with a = tr T,
 * b = sum of principal 2x2 minors. A second route used by the self-check. */
void ref_tm_z_charpoly(const ref_m4 *T, cplx z[2]);

/* The condensed 4x4 dynamic stiffness of a cell from its transfer matrix in UNSCALED units,
 * dofs (w_L, psi_L, w_R, psi_R), external nodal forces (F_L, C_L, F_R, C_R) = (-Q_L, -M_L,
 * Q_R, M_R). Row-major into D[16]. Returns 0 on success. */
int ref_tm_cut_stiffness(const ref_tm *tm, const ref_m4 *T_scaled, cplx D[16]);

/* ---- closed forms ---------------------------------------------------------------------- */
/* Mead (1970, 1975): EB beam on rigid simple supports at spacing d:
 * cosh mu = (sin kd cosh kd - sinh kd cos kd)/(sin kd - sinh kd), k^4 = m omega^2 / EI. */
cplx ref_mead_rigid_cosh(cplx EI, double m, double omega, double d);

/* EB beam on point springs K at spacing d: 4 EI k^3 / K = sinh kd/(cosh kd - c) -
 * sin kd/(cos kd - c), c = cosh mu. Returns both u = c - 1 (the quadratic solved in u for
 * accuracy at small kd), larger |c| second. */
void ref_eb_elastic_u(cplx EI, double m, double omega, double d, cplx K, cplx u[2]);

/* mu with Re mu <= 0 and Im mu in (-pi, pi] from u = cosh mu - 1 (accurate near mu = 0 and,
 * via c + 1, near mu = i pi). For Re mu = 0 the sign of Im mu is NOT chosen (see
 * ref_energy_sign). */
cplx ref_mu_from_u(cplx u);
cplx ref_mu_from_z(cplx z);

/* Wrap the imaginary part of mu into (-pi, pi]. */
cplx ref_wrap(cplx mu);

/* n-th positive root of cos l cosh l = 1 (4.730040744862704, ...), to ~1 ulp. */
double ref_clamped_root(int n);

/* Pinned-pinned angular frequency of mode n of a span L, undamped beam (exact for each
 * theory; the Timoshenko lower root in omega^2 of
 * rhoA rhoI w^4 - (kGA rhoI k^2 + rhoA EI k^2 + rhoA kGA) w^2 + kGA EI k^4 = 0, k = n pi/L). */
double ref_pp_omega(const ref_beam *b, double L, int n);

/* Continuous beam on a Winkler foundation c (complex, per metre): the two wavenumbers gamma
 * (w ~ exp(gamma x)) with Re gamma <= 0, less attenuated first. EB: EI gamma^4 = rhoA w^2 - c;
 * Rayleigh / Timoshenko: kGA EI g^4 + (kGA rhoI w^2 + s EI) g^2 + s (rhoI w^2 - kGA) = 0,
 * s = rhoA w^2 - c (Rayleigh: the kGA -> infinity limit). */
void ref_winkler_gamma(const ref_beam *b, int undamped, double omega, cplx c, cplx g[2]);

/* A spring K = k (1 + i eta) + i omega c. */
cplx ref_spring(double k, double eta, double c, double omega, int undamped);
/* pad [-> sleeper -> ballast]: K = kp (kb - w^2 Ms)/(kp + kb - w^2 Ms). */
cplx ref_chain(cplx kp, double Ms, cplx kb, double omega, int has_sleeper);

/* Stable roots of a x^2 + b x + c = 0 (complex), |r0| <= |r1|. */
void ref_quadratic(cplx a, cplx b, cplx c, cplx r[2]);

/* ---- checks ---------------------------------------------------------------------------- */
double ref_relerr(cplx got, cplx want);               /* |got - want| / |want|          */
double ref_relerr_floor(cplx got, cplx want, double floor_); /* / max(|want|, floor)    */
/* Distance of two mu modulo 2 pi i, relative to max(|want|, floor). */
double ref_mu_err(cplx got, cplx want, double floor_);

/* The checks themselves (ftt_within, ftt_require, ftt_summary) are those of
 * tests/common/ft_test.h. */

/* Track the worst error of a sweep. */
typedef struct ref_worst {
    double err;
    double at;   /* frequency or parameter where it occurred */
    int wave;
} ref_worst;
#define REF_WORST_INIT {0.0, 0.0, -1} /* what ref_worst_init sets */
void ref_worst_init(ref_worst *w);
void ref_worst_add(ref_worst *w, double err, double at, int wave);

#endif
