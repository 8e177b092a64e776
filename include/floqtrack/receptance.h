/* floqtrack — receptance of the infinite periodic track under a stationary harmonic load.
 *
 * Exact for the infinite structure: the loaded cell (with nodes at the load and response
 * points) is closed on both sides by the dynamic stiffness of the semi-infinite periodic track,
 * built from the Bloch waves that decay away from the load (docs/theory-receptance.md).
 * Responses in other cells follow by propagating those waves. Plan once (nodes, dofs), then
 * evaluate at any number of frequencies.
 */
#ifndef FLOQTRACK_RECEPTANCE_H
#define FLOQTRACK_RECEPTANCE_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ft_receptance_plan ft_receptance_plan;

/* Positions are in the cell's coordinates (m); any real value: a response position outside
 * [0, period) lies in another cell, a load position is moved into the cell by whole periods
 * (the track is periodic) together with the responses. f_max_hz: the highest frequency to be
 * evaluated (span subdivision). */
ft_status ft_receptance_plan_create(ft_receptance_plan **plan, const ft_cell *cell,
                                    const double *x_load, size_t n_load, const double *x_resp,
                                    size_t n_resp, double f_max_hz);

/* Receptances at angular frequency omega: alpha[i * n_resp + j] = w(x_resp[j]) / F(x_load[i]),
 * m/N, complex (exp(+i omega t)). undamped != 0 drops every loss factor (the undamped infinite
 * track still radiates: waves are chosen by their energy flux). */
ft_status ft_receptance_eval(ft_receptance_plan *plan, double omega, int undamped,
                             double complex *alpha);

const char *ft_receptance_errmsg(const ft_receptance_plan *plan);
void ft_receptance_plan_destroy(ft_receptance_plan *plan);

#ifdef __cplusplus
}
#endif

#endif
