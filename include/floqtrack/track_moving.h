/* floqtrack — a pair of loads moving on the infinite periodic two-rail track (both rails on
 * rigid or beam sleepers; docs/theory-moving-periodic.md, section 13).
 *
 * A wheelset: loads P_0 e^{i Omega t} on rail 0 and P_1 e^{i Omega t} on rail 1, both at the
 * same x_start + V t along the track. On a track that is its own mirror image about its centre
 * line (ft_track_cell_symmetric) the two-rail problem splits exactly into the in-phase family
 * (u_0 = u_1) and the out-of-phase family (u_0 = -u_1), each the rail of a one-rail periodic
 * problem whose support bodies are the sleepers condensed onto the fasteners of one rail and
 * reduced to the family (K_00 + K_01, K_00 - K_01; docs/theory-two-rail.md, "The symmetry
 * split"). Each family is solved by the periodic moving-load solver of moving_periodic.h with
 * those bodies (the same lattice sums, integrand and quadrature, the same outputs); the general
 * pair is their superposition, w_0 = s a_s + d a_a, w_1 = s a_s - d a_a with s = (P_0 + P_1)/2,
 * d = (P_0 - P_1)/2 (ft_track_moving_pair_eval).
 *
 * Conventions, accuracy and limits as in moving_periodic.h (causal hysteretic damping by
 * default). Asymmetric tracks (V-shaped sleepers, seats or cracks off the centre) do not split
 * and are refused (FT_ERR_UNSUPPORTED). Plan once, execute or evaluate points; a plan is not
 * thread-safe. The library never prints.
 */
#ifndef FLOQTRACK_TRACK_MOVING_H
#define FLOQTRACK_TRACK_MOVING_H

#include <stddef.h>

#include "floqtrack/moving_periodic.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"
#include "floqtrack/track.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* The pairs of a request (bits of ft_track_moving_request.pairs). */
enum {
    FT_TRACK_MOVING_IN_PHASE = 1,      /* P_0 = P_1 = F: the symmetric family                  */
    FT_TRACK_MOVING_OUT_OF_PHASE = 2   /* P_0 = F, P_1 = -F: the antisymmetric family          */
};

/* The request: the one-rail request for each family (force_n is F, the amplitude of each
 * load; every other field as there, read at plan creation), and the pairs to plan
 * (0: both). */
typedef struct ft_track_moving_request {
    ft_moving_periodic_request load;
    int pairs;
} ft_track_moving_request;

/* Results, freed by ft_track_moving_result_free: pair[0] the in-phase pair, pair[1] the
 * out-of-phase pair (each present when has[i]), as the one-rail result of the load-point
 * displacement of rail 0 under its load (rail 1 under its load: the same for the in-phase pair,
 * minus it for the out-of-phase pair); resonances per pair (the continuous critical speed of
 * the family's static support stiffness). */
typedef struct ft_track_moving_result {
    int has[2];
    ft_moving_periodic_result pair[2];
    double seconds;                   /* wall time of execute                                 */
} ft_track_moving_result;

typedef struct ft_track_moving_plan ft_track_moving_plan;

/* Check a request against a two-rail cell: FT_OK, FT_ERR_INVALID or FT_ERR_UNSUPPORTED (an
 * asymmetric track) with a message of at most errlen bytes in err (if not NULL). */
ft_status ft_track_moving_check_request(const ft_track_cell *cell,
                                        const ft_track_moving_request *request, char *err,
                                        size_t errlen);

/* Build the plan (per planned pair: the sleepers' condensation, the fastener geometry, the
 * Bloch attenuation of the quadrature panels, the threads' plans). On failure *plan is NULL and
 * ft_errmsg() says why. */
ft_status ft_track_moving_plan_create(ft_track_moving_plan **plan, const ft_track_cell *cell,
                                      const ft_track_moving_request *request);

/* Every planned pair over the (V, f) grid into *result (left empty on failure). */
ft_status ft_track_moving_execute(ft_track_moving_plan *plan, ft_track_moving_result *result);

/* One point of one pair (FT_TRACK_MOVING_IN_PHASE or FT_TRACK_MOVING_OUT_OF_PHASE, planned),
 * rail 0 under its load, arguments as ft_moving_periodic_eval. */
ft_status ft_track_moving_eval(ft_track_moving_plan *plan, int pair, double speed_m_s,
                               double f_hz, ft_complex *harmonics, ft_complex *history,
                               ft_complex *exact, ft_moving_periodic_point *point);

/* The general pair: loads p0_n on rail 0 and p1_n on rail 1 (N) at one (V, f); the 2 N + 1
 * harmonics of the displacement of rail 0 under its load into w0, of rail 1 under its load
 * into w1 (either may be NULL). Needs the families the pair excites planned (both unless
 * p0 = p1 or p0 = -p1). A family's point whose quadrature did not reach rel_tol is an error
 * (FT_ERR_NUMERIC, the message in ft_track_moving_errmsg). */
ft_status ft_track_moving_pair_eval(ft_track_moving_plan *plan, double speed_m_s, double f_hz,
                                    double p0_n, double p1_n, ft_complex *w0, ft_complex *w1);

/* The tables of the command line (docs/outputs.md, "(two rails)"): periodic_response.csv and
 * periodic_resonances.csv of the constant load (constant), periodic_oscillating.csv of the
 * oscillating load (oscillating, may be NULL: *osc is then NULL), the one-rail tables' columns
 * after a first column pair ("in_phase", "out_of_phase"); the displacement of rail 0 under its
 * load. A point that did not converge is an error (FT_ERR_NUMERIC), never a row. The caller
 * destroys the tables. */
ft_status ft_track_moving_tables(const ft_track_moving_result *constant,
                                 const ft_track_moving_result *oscillating, ft_table **response,
                                 ft_table **resonances, ft_table **osc);

/* "in_phase", "out_of_phase" (the pair column) for FT_TRACK_MOVING_IN_PHASE / _OUT_OF_PHASE;
 * NULL otherwise. */
const char *ft_track_moving_pair_name(int pair);

/* The plan's number of harmonics per side, N. */
size_t ft_track_moving_harmonics(const ft_track_moving_plan *plan);

/* Detailed text of the plan's last error ("" if none). */
const char *ft_track_moving_errmsg(const ft_track_moving_plan *plan);

void ft_track_moving_plan_destroy(ft_track_moving_plan *plan);
void ft_track_moving_result_free(ft_track_moving_result *result);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
