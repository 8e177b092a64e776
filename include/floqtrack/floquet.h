/* floqtrack — Floquet (Bloch) waves of one periodic cell at one frequency.
 *
 * The cell is cut at a rail section free of supports; the rail between nodes is represented
 * by its exact span dynamic stiffness (Euler-Bernoulli, Rayleigh or Timoshenko, no
 * discretisation error), supports by their condensed dynamic stiffness. All interior degrees
 * of freedom are condensed onto the cut (w, psi at both ends), which stays well conditioned for
 * long supercells where transfer-matrix products overflow. The Bloch condition
 * u_R = lambda u_L, f_R = -lambda f_L then gives a palindromic quadratic eigenproblem whose
 * determinant is a quadratic in z = lambda + 1/lambda = 2 cosh mu (docs/theory-bands.md).
 *
 * ft_floquet_create does everything that does not depend on frequency (node layout, degrees of
 * freedom, span subdivision); ft_floquet_solve is the per-frequency step.
 */
#ifndef FLOQTRACK_FLOQUET_H
#define FLOQTRACK_FLOQUET_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/status.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

typedef struct ft_floquet ft_floquet;

typedef struct ft_floquet_options {
    double f_max_hz;   /* highest frequency the plan must serve (span subdivision); 0: 10 kHz */
    int force_cut;     /* 1: cut the cell at cut_x instead of the middle of its largest free gap */
    double cut_x;      /* m, a rail section free of fasteners (no support may straddle it)  */
    const double *extra_x; /* positions (cell coordinates, m) that must be nodes of the model: */
    size_t n_extra_x;      /* load and response points of the receptance analysis            */
} ft_floquet_options;

/* One Bloch wave decaying (or, undamped, carrying energy) towards +x. */
typedef struct ft_bloch_wave {
    ft_complex mu;      /* propagation constant per period: lambda = exp(mu), Re mu <= 0 */
    ft_complex z;       /* lambda + 1/lambda = 2 cosh mu                                 */
    int propagating;        /* |lambda| = 1 within round-off (undamped passing band)         */
} ft_bloch_wave;

ft_status ft_floquet_create(ft_floquet **fq, const ft_cell *cell, const ft_floquet_options *opts);

/* The number of Bloch wave pairs the cell carries: 2, or 1 when a rigid support makes the
 * cell mono-coupled. */
size_t ft_floquet_wave_count(const ft_floquet *fq);

/* Solve at angular frequency omega (rad/s). undamped != 0 sets every loss factor and damping
 * to zero. Writes ft_floquet_wave_count() waves, least attenuated first. */
ft_status ft_floquet_solve(ft_floquet *fq, double omega, int undamped, ft_bloch_wave *waves);

/* The condensed 4x4 dynamic stiffness of the cell at the cut, dofs (w_L, psi_L, w_R, psi_R),
 * row-major, at the last solved frequency (for tests and for the receptance module). */
const ft_complex *ft_floquet_cut_stiffness(const ft_floquet *fq);

/* Position of the cut, m, in the cell's coordinates: the cell [x_cut, x_cut + period). */
double ft_floquet_cut_position(const ft_floquet *fq);

const char *ft_floquet_errmsg(const ft_floquet *fq);
void ft_floquet_destroy(ft_floquet *fq);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
