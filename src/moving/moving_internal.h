/* floqtrack — internals of the moving-load module (not installed).
 *
 * Everything is computed in the dimensionless variables of docs/theory-moving.md:
 * khat = k L, Omega = omega / omega_ref, s = sqrt(2) V0 = V / (L omega_ref), so that the
 * moving-frame dispersion polynomial is
 *   P(k) = beta k^2 (alpha k^2 - eps Y^2) + (f + i h Y - Y^2) (alpha gam k^2 + beta - eps gam Y^2),
 *   Y = Omega + s k  (the ground-frame frequency),
 * and the transformed displacement is W(k) = (F / (c L)) N(k) / P(k) with
 * N = alpha gam k^2 + beta - eps gam Y^2. EB: eps = gam = 0, Rayleigh: gam = 0 (beta = 1 for
 * both). alpha = beta = 1 + i eta_rail (Timoshenko), f = 1 + i eta_foundation, h = h / sqrt(cm).
 */
#ifndef FT_MOVING_INTERNAL_H
#define FT_MOVING_INTERNAL_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/moving_load.h"
#include "floqtrack/status.h"

/* complex.h's I clashes with ft_rail.I: use FT__MV_I for the imaginary unit. */
#undef I
#define FT__MV_I _Complex_I

#define FT__MV_PI 3.14159265358979323846
#define FT__MV_SQRT2 1.41421356237309504880

/* The model in dimensionless form. */
typedef struct ft__mv_model {
    ft_beam_theory beam;
    ft_moving_scales sc;
    double eps;              /* rotary inertia parameter                                    */
    double gam;              /* shear flexibility parameter                                 */
    double hhat;             /* viscous foundation damping                                  */
    double complex alpha;    /* 1 + i eta_rail (bending stiffness factor)                   */
    double complex beta;     /* 1 + i eta_rail for Timoshenko (shear stiffness), else 1     */
    double complex fnd;      /* 1 + i eta_foundation                                        */
    int damped;              /* any loss factor or damping > 0                              */
    double eta_r, eta_f;     /* the loss factors (rail, foundation)                         */
    ft_moving_loss_model loss; /* how they act (causal by default, ft__mv_model_init)       */
    double c;                /* foundation stiffness, N/m^2                                 */
    double s_unit;           /* m/s per unit of s: L omega_ref                              */
} ft__mv_model;

ft_status ft__mv_model_init(ft__mv_model *model, const ft_rail *rail, const ft_spring *foundation,
                           char *err, size_t errlen);

/* Dimensionless P (5 coefficients, ascending powers of khat) and N (3 coefficients). */
void ft__mv_poly(const ft__mv_model *model, double Omega, double s, int undamped,
                double complex P[5], double complex N[3]);

/* P and N with the loss factors multiplied by sg (+1: k (1 + i eta), -1: k (1 - i eta), 0: no
 * loss factor; the viscous damping h is kept in all three). */
void ft__mv_poly_signed(const ft__mv_model *model, double Omega, double s, int sg,
                        double complex P[5], double complex N[3]);

/* Undamped ground-frame relation G(k, Y) and its partial derivatives (real). */
typedef struct ft__mv_gderiv {
    double G, Gk, GY, Gkk, GkY, GYY;
} ft__mv_gderiv;
void ft__mv_g(const ft__mv_model *model, double k, double Y, ft__mv_gderiv *d);

/* Effective degree of a polynomial (trailing tiny leading coefficients dropped). */
int ft__mv_degree(const double complex *a, int deg);

/* Roots of a real polynomial a[0..deg] (deg <= 4): companion matrix eigenvalues (LAPACK
 * dhseqr) polished by Newton. Real roots have imaginary part exactly 0 and come first,
 * ascending. Returns the number of roots (the effective degree), -1 on failure. */
int ft__mv_roots_real(const double *a, int deg, double complex *roots);

/* Roots of a complex polynomial (zhseqr + Newton). Returns the number of roots or -1. */
int ft__mv_roots_complex(const double complex *a, int deg, double complex *roots);

double complex ft__mv_horner(const double complex *a, int deg, double complex x,
                            double complex *deriv);

/* Classify the undamped point (Omega, s). */
ft_status ft__mv_classify(const ft__mv_model *model, double Omega, double s,
                         ft_moving_region_point *pt);

/* Dimensionless response what(xihat) (w = F / (c L) what). undamped: use the undamped
 * polynomial (allowed only without real roots). */
ft_status ft__mv_response(const ft__mv_model *model, double Omega, double s, int undamped,
                         const double *xihat, size_t n, double complex *what);

/* The residue sum of N/P e^{-ik xi} over the poles of one half-plane (xi >= 0: lower), what[i]
 * (dimensionless, no 1/(c L)); real: P has real coefficients (undamped). FT_ERR_INVALID if a
 * root is on the real axis. */
ft_status ft__mv_residues(const double complex P[5], const double complex N[3], int real,
                          const double *xihat, size_t n, double complex *what);

/* The causal response (docs/theory-moving.md section 6) at s > 0: the half-line integrals of
 * N+/P+ on k > k0 = -Omega/s (ground frequency > 0) and of N-/P- on k < k0, P+- the polynomials
 * with the loss factors signed +-1. */
ft_status ft__mv_response_causal(const ft__mv_model *model, double Omega, double s,
                                 const double *xihat, size_t n, double complex *what);

/* e^z E1(z) = Int_0^inf e^{-t} / (t + z) dt, |arg z| < pi (principal branch of E1). */
double complex ft__mv_expint_scaled(double complex z);

/* Bracketing root finder of my own (bisection safeguarded Illinois regula falsi).
 * Requires fa * fb <= 0. */
typedef double (*ft__mv_fun)(double x, void *ctx);
double ft__mv_root_bracket(ft__mv_fun f, void *ctx, double a, double b, double fa, double fb,
                          double rel_tol);


/* ---------------------------------------------------------------------------------------------
 * Ground-frame branches: Y = W_b(q), q >= 0, b = 1 (lower), 2 (upper, Timoshenko).
 * ------------------------------------------------------------------------------------------- */

/* W_b(q) and W_b'(q). */
void ft__mv_branch(const ft__mv_model *model, int branch, double q, double *W, double *Wq);

enum { FT__MV_BREAK_START = 0, FT__MV_BREAK_VEXT = 1, FT__MV_BREAK_OMEGA0 = 2,
       FT__MV_BREAK_SLOPE0 = 3, FT__MV_BREAK_END = 4 };

#define FT__MV_MAX_BREAKS 64

typedef struct ft__mv_break {
    double q;
    int type;            /* FT__MV_BREAK_*                                                   */
    int dir;             /* OMEGA0: +1 if W - qW' goes from + to - (phase velocity minimum) */
} ft__mv_break;

typedef struct ft__mv_branches {
    int n_branches;
    size_t n_breaks[2];
    ft__mv_break breaks[2][FT__MV_MAX_BREAKS];
} ft__mv_branches;

/* Find the special points of each branch on q in [0, q_max] (q_max <= 0: default). */
ft_status ft__mv_branches_analyse(const ft__mv_model *model, double q_max, ft__mv_branches *br);

/* Boundary points (s, Omega >= 0) at speed s: writes at most max, returns the count found
 * through *n. Point fields V0/Omega/khat/branch filled, dimensional fields too; curve = the
 * segment index (branch-major numbering) so that the plan can group them. */
ft_status ft__mv_boundary_at_s(const ft__mv_model *model, const ft__mv_branches *br, double s,
                              ft_moving_boundary_point *pts, size_t max, size_t *n);

/* The segment numbering used by ft__mv_boundary_at_s. */
size_t ft__mv_segment_count(const ft__mv_branches *br);
/* Point on segment seg at speed s; returns 0 if s is outside the segment's speed range. */
int ft__mv_segment_point(const ft__mv_model *model, const ft__mv_branches *br, size_t seg,
                        double s, ft_moving_boundary_point *pt);
/* Speed range [s_lo, s_hi] and |khat| range of segment seg; branch in *branch. */
void ft__mv_segment_range(const ft__mv_model *model, const ft__mv_branches *br, size_t seg,
                         double *s_lo, double *s_hi, double *q_lo, double *q_hi, int *branch);

size_t ft__mv_critical_speeds(const ft__mv_model *model, const ft__mv_branches *br,
                             ft_moving_critical_speed *out, size_t max);
size_t ft__mv_cut_on(const ft__mv_model *model, const ft__mv_branches *br,
                    ft_moving_cut_on *out, size_t max);

/* Fill the dimensional fields of a boundary point from V0, Omega. */
void ft__mv_boundary_fill(const ft__mv_model *model, ft_moving_boundary_point *pt);

#endif
