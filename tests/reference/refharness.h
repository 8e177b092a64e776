/* tests/reference — glue between the references (refmath.h) and the library's public API.
 *
 * Only public headers are used; cells are built either with ft_cell_build or by filling ft_cell
 * by hand. The support stiffness used by the references is computed here from the ft_support
 * fields with the formula of the brief, not with the library's ft_support_point_stiffness. */
#ifndef FT_REFHARNESS_H
#define FT_REFHARNESS_H

#include "refmath.h"

#include "floqtrack/bands.h"
#include "floqtrack/floquet.h"
#include "floqtrack/model.h"
#include "ft_test.h"

ft_rail ref_ft_rail(const ref_beam *b);

/* The classic UIC60 chain of the brief, ftt_chain (pad 120e6 N/m eta 0.25, sleeper 140 kg,
 * ballast 50e6 N/m eta 1.0), with a sleeper pitch inertia of 5 kg m^2 and a ballast pitch
 * stiffness of 1e6 N m/rad eta 1.0. */
ft_support ref_ft_classic_support(void);
ft_support ref_ft_pad_support(double kp, double eta, double c);
ft_support ref_ft_rigid_support(void);

/* K(omega) of a single-fastener chain, from the fields (reference formula). */
cplx ref_ft_K(const ft_support *s, double omega, int undamped);

/* ft_cell_build with a printed error; returns 0 on success. */
int ref_ft_build(ft_cell *cell, const ft_rail *rail, const ft_support *support,
                 const ft_spring *foundation, const ft_layout *layout);
ft_layout ref_ft_classic_layout(double spacing);
/* The classic cell of beam b on support at the given spacing (ref_ft_build); 0 on success. */
int ref_ft_classic_cell(ft_cell *cell, const ref_beam *b, const ft_support *support,
                        double spacing);

/* A cell filled by hand: n single-fastener bodies at x[j] with chains sup[j]. */
int ref_ft_hand_cell(ft_cell *cell, const ft_rail *rail, double period, size_t n,
                     const double *x, const ft_support *sup);

/* Options with f_max_hz set and everything else zero. */
ft_floquet_options ref_ft_opts(double f_max_hz);

/* A log-spaced band request, default edge tolerance (1e-12) and scan grid. */
ft_bands_request ref_ft_bands_req(double f_min, double f_max, size_t points);

/* Point i of the n log-spaced frequencies of a sweep from 10 Hz to 5 kHz: *f, *omega and the
 * library's waves w; 1 when the solve succeeded. */
int ref_ft_sweep_solve(ft_floquet *fq, int i, int n, int undamped, double *f, double *omega,
                       ft_bloch_wave w[2]);

/* The same sweep as a loop: while (ref_sweep_next(&s)) visits each frequency whose solve
 * succeeded (s.f, s.omega, s.w) and counts the others in s.n_fail. */
typedef struct ref_sweep {
    ft_floquet *fq;
    int n, undamped, i, n_fail;
    double f, omega;
    ft_bloch_wave w[2];
} ref_sweep;
ref_sweep ref_sweep_start(ft_floquet *fq, int n, int undamped);
int ref_sweep_next(ref_sweep *s);

/* One-shot Floquet solve; returns the wave count, or 0 on error (printed). */
size_t ref_ft_solve_once(const ft_cell *cell, double omega, int undamped, ft_bloch_wave w[2]);

/* The reference transfer-matrix waves z[2] of any single-fastener ft_cell (reads the cell's
 * bodies, computes each K with ref_ft_K). Returns 0 on success. */
int ref_ft_tm_z(const ft_cell *cell, const ref_beam *b, double omega, int undamped, cplx z[2]);

/* Smallest over the pairings of got[] with want[] (n = 1 or 2) of the largest error
 * ref_relerr_floor(got, want, floor); *swapped (if not NULL) tells the pairing. */
double ref_match(const cplx *got, const cplx *want, size_t n, double floor_, int *swapped);

/* Decay in dB/m of mu per period. */
double ref_db_per_m(cplx mu, double period);

/* Validity of a library wave: Re mu <= tiny, Im mu in (-pi, pi], z = 2 cosh mu. Returns a
 * description of the first violation or NULL. */
const char *ref_ft_wave_invalid(const ft_bloch_wave *w);

#endif
