/* floqtrack — the crosscheck analysis: the time-domain model checked against the exact
 * frequency domain on the same cell (docs/theory-time-domain.md, "The crosscheck analysis").
 * It runs the other analyses (receptance, bands, Bloch waves, the periodic-track moving load,
 * the time domain) and compares them; it is not part of any of them. */
#ifndef FLOQTRACK_CROSSCHECK_H
#define FLOQTRACK_CROSSCHECK_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"
#include "floqtrack/time_domain.h"
#include "floqtrack/track.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* The time domain against the frequency domain on the same cell (docs/theory-time-domain.md,
 * "Cross-checks"):
 * (a) the steady-state amplitude and phase of a stationary harmonic force against the exact
 *     receptance of the infinite track, above a support and at mid-span;
 * (static) the static deflection against the receptance at 0.01 Hz (undamped);
 * (b) a constant force moving at each speed: the deflection under it, load position by load
 *     position over the result window, against the periodic-track moving-load solution
 *     (moving_periodic.h);
 * (c) an impulse in the middle of the longest span: the spectrum transmitted through n_cells
 *     cells (|W(x + N P)| / |W(x)|, both points past the near field) against exp(-N Re mu) of
 *     the least attenuated Bloch wave (compared where that wave alone carries the response:
 *     the second decays faster by > ln 1000 over the 4 cells before the first point), and the
 *     frequency of the largest transmission loss near every stopping band of the band solver
 *     (undamped edges) against that band;
 * (d) the frequency of the response peak in the middle of the longest span (five harmonic runs
 *     1.5 % apart and a parabola) against the frequency domain's: the local maximum of the exact
 *     receptance there nearest to the span's pinned-pinned frequency ("peak") and the band
 *     solver's stopping-band edge nearest to that maximum ("band-edge"; on a single-spacing
 *     track the pinned-pinned frequency itself). worst_d is the larger of the two.
 * (b) and (c) run both domains on the cell with its support loss factors replaced by the
 * viscous dampers c = eta k / omega_ref (omega_ref = 2 pi 100 Hz, the time domain's mapping):
 * a loss factor is not a time-domain model, and at omega -> 0 it makes the quasi-static moving
 * load differ by tens of percent. The rail keeps its loss factor; in (c) the frequency domain
 * gives it the time domain's stiffness-proportional form, eta omega / omega_ref. */
typedef struct ft_crosscheck_request {
    double f_min, f_max;     /* Hz of checks (a) and (c); 0: 20 and 2000                    */
    size_t points;           /* log-spaced frequencies of (a); 0: 12                         */
    double track_length;     /* m; 0: 120 (near the pinned-pinned frequency the decay is only
                                ~0.5 dB/m: on 60 m the end reflections cost 3 %)           */
    ft_time_domain_vehicle vehicle; /* the plan's vehicle (not moving here); 0: a 586 kg wheel */
    double speeds_kmh[8];    /* speeds of (b), km/h; n_speeds 0: 100, 200 and 300 km/h       */
    size_t n_speeds;
    size_t n_cells;          /* N of (c); 0: 10                                              */
} ft_crosscheck_request;

/* A request with the defaults filled in: 20 - 2000 Hz, 12 points, 120 m, 10 cells, 100, 200
 * and 300 km/h, the vehicle left 0 (the 586 kg wheel). */
void ft_crosscheck_request_defaults(ft_crosscheck_request *request);

typedef struct ft_crosscheck_row {
    char check[8];           /* "a", "a-phase", "static", "b", "c", "c-rec", "c-band", "d"    */
    char position[16];       /* a: support, midspan; b: load; c: transmission, two-waves (not
                                compared); c-band: inside, outside (the TD's peak against the
                                undamped edges), smeared (no damped peak near the band); d:
                                peak, band-edge; f_hz is the span's pinned-pinned frequency   */
    double f_hz;             /* a, d: frequency; c: frequency; c-band: the TD's peak loss      */
    double speed_kmh;        /* b: the speed; 0 otherwise                                      */
    double frequency_domain; /* |alpha| (m/N), phase (rad), deflection (m/N), transmission
                                (-), f (Hz); c-band: the lower band edge (Hz)                 */
    double time_domain;      /* the same from the time domain; c-band: the upper band edge    */
    double rel_diff;         /* |td / fd - 1|; phases: the difference in rad; b: the largest
                                over the window; c-band: 0 inside the band, else the distance
                                to the nearer edge over the band width                        */
} ft_crosscheck_row;

typedef struct ft_crosscheck_result {
    size_t n_rows;
    ft_crosscheck_row *rows;
    double worst_a, worst_phase_a, worst_static, worst_b, worst_d;
    double worst_c;          /* largest |td / fd - 1| of the transmission where fd >= 0.1     */
    double worst_c_db;       /* largest |20 log10(td / fd)| where fd >= 1e-3 (60 dB)          */
    double worst_c_rec;      /* largest |td / fd - 1| of the transmission against the ratio of
                                the exact transfer receptances (both waves, every frequency),
                                where that ratio is >= 1e-3                                 */
    size_t c_bands;          /* stopping bands with a damped loss peak (not "smeared")       */
    size_t c_bands_inside;   /* of those, the bands whose TD peak loss lies inside the edges   */
} ft_crosscheck_result;

ft_status ft_crosscheck_run(const ft_cell *cell, const ft_crosscheck_request *request,
                            ft_crosscheck_result *result, char *err, size_t errlen);
/* As ft_crosscheck_run, reporting its progress (the checks take 15-35 s): done of total steps
 * (the static check, each frequency of (a), each run of (d), (b), (c)), after each step, on the
 * caller's thread. progress may be NULL. */
typedef void (*ft_crosscheck_progress_fn)(size_t done, size_t total, void *user);
ft_status ft_crosscheck_run_progress(const ft_cell *cell, const ft_crosscheck_request *request,
                                     ft_crosscheck_result *result, char *err, size_t errlen,
                                     ft_crosscheck_progress_fn progress, void *user);
void ft_crosscheck_result_free(ft_crosscheck_result *result);

/* crosscheck.csv (check,position,f_hz,speed_kmh,frequency_domain,time_domain,rel_diff), one row
 * per ft_crosscheck_row. The caller destroys the table; on failure *table is NULL. */
ft_status ft_crosscheck_table(const ft_crosscheck_result *result, ft_table **table);

/* ---- two rails ------------------------------------------------------------------------------ */

/* The same checks on a two-rail cell (track.h), per family: the time domain on the finite
 * two-rail track (track_time_domain.h) against the two-rail frequency domain, for each of the
 * two wheelset loads: an in-phase pair (the symmetric family of a symmetric track) and an
 * out-of-phase pair (the antisymmetric family), responses on rail 0:
 * (static) and (a) at a rail-0 seat and mid-span, as for one rail, against the receptance of
 * that pair; (d) the peak in the middle of rail 0's longest span against the receptance's peak
 * and the family's nearest stopping-band edge; (c) an impulse pair in the middle of that span,
 * the transmission through n_cells cells against exp(-N Re mu) of the family's least
 * attenuated Bloch wave (split cells only: on an asymmetric cell the families mix and only the
 * receptance ratio "c-rec" is compared) and against the ratio of the exact transfer
 * receptances. (c) maps every loss factor to the viscous damper eta k / omega_ref of the time
 * domain (omega_ref: 2 pi times the pinned-pinned frequency), the frequency domain then takes
 * the loss factors eta omega / omega_ref. (b) on a symmetric cell: the pair of constant unit
 * forces moving at each speed, each rail's deflection under its load over the result window
 * against the periodic two-rail moving load of the family (track_moving.h,
 * ft_track_moving_pair_eval), both domains with the support loss factors as viscous dampers at
 * 2 pi 100 Hz as for one rail; an asymmetric cell does not split and has no rows of (b)
 * (moving 0). */
typedef struct ft_track_crosscheck_row {
    char family[16];         /* "symmetric" (in-phase pair), "antisymmetric" (out of phase)   */
    ft_crosscheck_row row;   /* as for one rail                                               */
} ft_track_crosscheck_row;

typedef struct ft_track_crosscheck_result {
    size_t n_rows;
    ft_track_crosscheck_row *rows;
    int split;               /* the cell is symmetric: the loads excite one family each       */
    int moving;              /* (b) ran (a symmetric cell)                                     */
    /* per family (0 symmetric, 1 antisymmetric): the largest differences, as for one rail;
       worst_b over both rails and every speed */
    double worst_a[2], worst_phase_a[2], worst_static[2], worst_c[2], worst_c_rec[2],
        worst_d[2], worst_b[2];
} ft_track_crosscheck_result;

/* On failure: the status, *result empty, the message in ft_errmsg(). progress as above (steps:
 * per family the static check, each frequency of (a), each run of (d), (c); then per family
 * each speed of (b)). */
ft_status ft_track_crosscheck_run(const ft_track_cell *cell,
                                  const ft_crosscheck_request *request,
                                  ft_track_crosscheck_result *result,
                                  ft_crosscheck_progress_fn progress, void *user);
void ft_track_crosscheck_result_free(ft_track_crosscheck_result *result);

/* crosscheck.csv of two rails (check,family,position,f_hz,speed_kmh,frequency_domain,
 * time_domain,rel_diff). The caller destroys the table; on failure *table is NULL. */
ft_status ft_track_crosscheck_table(const ft_track_crosscheck_result *result, ft_table **table);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
