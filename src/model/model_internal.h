/* Internals of the model shared with the analyses (not installed). */
#ifndef FT_MODEL_INTERNAL_H
#define FT_MODEL_INTERNAL_H

#include <complex.h>

#include "floqtrack/model.h"

/* The rail's section properties as the beam theories use them (docs/theory-bands.md): what
 * every analysis derives from ft_rail, in one place. */
typedef struct ft__rail_props {
    double EI;      /* bending stiffness E I, N m^2                                           */
    double kGA;     /* shear stiffness kappa G A, N; 0 unless Timoshenko (rigid in shear)      */
    double EA;      /* axial stiffness E A, N (the bar wave); 0 for Euler-Bernoulli            */
    double rhoA;    /* mass per metre, kg/m                                                   */
    double rhoI;    /* rotary inertia per metre rho I = (mass / A) I, kg m; 0 for
                       Euler-Bernoulli                                                         */
} ft__rail_props;

void ft__rail_props_get(const ft_rail *rail, ft__rail_props *props);

/* x reduced to [0, period): a position along the rail within its cell. */
double ft__wrap(double x, double period);

/* The dynamic stiffness a (non-rigid) support body presents to the rail at its n_f fasteners,
 * its sleeper condensed exactly (docs/theory-bands.md, "Supports"): K, 2x2 row-major on
 * (w_0, w_1); for one fastener only K[0] is meaningful. The spring stiffnesses are the caller's
 * (complex, with whatever damping and sign convention it uses): kp of each pad, kb of the
 * ballast in heave, kt in pitch; the masses come from s (Ms = sleeper_mass, J =
 * sleeper_pitch_inertia, both 0 without a sleeper). With pad i coupling w_i to the sleeper's
 * heave z and pitch theta through z + a_i theta (a_i = arm[i], the lever arm from its centre):
 *
 *   no ballast (pads to ground):  K_ij = kp delta_ij
 *   heave only (pitch == 0):      K_ij = kp delta_ij - kp^2 / Kzz,
 *                                 Kzz = kb + n_f kp - omega^2 Ms
 *   heave and pitch (n_f == 2):   K_ij = kp delta_ij - v_i^T A^-1 v_j,  v_i = -kp (1, a_i),
 *                                 A = [Kzz Kzt; Kzt Ktt],  Kzt = kp (a_0 + a_1),
 *                                 Ktt = kt + kp (a_0^2 + a_1^2) - omega^2 J
 *
 * (the last is kp delta_ij - kp^2 (Ktt - Kzt (a_i + a_j) + Kzz a_i a_j) / det A). Returns -1,
 * K unusable, where Kzz or det A is zero (the sleeper at an anti-resonance), else 0. */
int ft__body_stiffness(const ft_support *s, double complex kp, double complex kb,
                       double complex kt, double omega, int n_f, int pitch, const double arm[2],
                       double complex K[4]);

/* ft_support_point_stiffness with the support's fitted Maxwell law (NULL: the constant law;
 * loss_law.h). */
struct ft__maxwell_fit;
double complex ft__support_point_stiffness(const ft_support *s, const struct ft__maxwell_fit *fit,
                                           double omega);

#endif
