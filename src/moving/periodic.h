/* floqtrack src/moving — internal hooks of the periodic-track moving-load module, for its tests
 * only (docs/theory-moving-periodic.md). Not part of the public API. */
#ifndef FT_MOVING_PERIODIC_INTERNAL_H
#define FT_MOVING_PERIODIC_INTERNAL_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/moving_periodic.h"

/* How the lattice sum G''(delta) is evaluated (see the theory note, section 4). */
enum {
    FT__MP_LATTICE_AUTO = 0,     /* what the integrand uses                                  */
    FT__MP_LATTICE_CLOSED = 1,   /* geometric series of the free-rail Green's function         */
    FT__MP_LATTICE_SPECTRAL = 2, /* reference poles + explicit harmonics                       */
    FT__MP_LATTICE_DIRECT = 3    /* plain harmonic sum over |m| <= n_direct (slow reference)   */
};

/* G''(delta) = (1/P) sum_{m not in E} H(k_m, omega) e^{-i k_m delta} at wavenumber k (1/m) and
 * ground frequency omega (rad/s), with E the harmonic set the integrand uses at (k, omega).
 * Writes *gl; FT_ERR_NUMERIC if the method cannot be used there (closed form at omega = 0). */
ft_status ft__mp_lattice(ft_moving_periodic_plan *plan, double k, double omega, double delta,
                         int method, long n_direct, double complex *gl);

/* The integrand at wavenumber k for speed V and load frequency f: out[n + N] = c_{-n}(k),
 * n = -N..N, then the n_exact exact load-point components. */
ft_status ft__mp_integrand(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz,
                           double k, double complex *out);

/* The free-rail load-point tail: (F/2 pi) Int_{|k| > K} H(k, Omega + k V) dk (nonzero mean
 * component only), as used by ft_moving_periodic_eval; for tests of the tail mapping. */
ft_status ft__mp_tail(ft_moving_periodic_plan *plan, double speed_m_s, double f_hz, double K,
                      double complex *tail);

#endif
