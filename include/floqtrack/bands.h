/* floqtrack — the band analysis: dispersion diagram, passing/stopping bands, band edges and
 * pinned-pinned frequencies of a periodic cell.
 *
 * Plan, then execute: ft_bands_plan_create builds the frequency grid and the Floquet plan once;
 * ft_bands_execute sweeps the frequencies and locates band edges on the undamped model by
 * bracketing on a scan grid and bisection to the requested relative tolerance.
 */
#ifndef FLOQTRACK_BANDS_H
#define FLOQTRACK_BANDS_H

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

typedef struct ft_bands_request {
    double f_min;            /* Hz, > 0                                                      */
    double f_max;            /* Hz, > f_min                                                  */
    double f_step;           /* Hz; 0: use points                                            */
    size_t points;           /* number of frequencies when f_step is 0                       */
    int log_spacing;         /* with points: logarithmic spacing                             */
    double edge_rel_tol;     /* relative accuracy of band edges; 0: 1e-12                    */
    size_t edge_scan_points; /* scan grid that brackets band edges; 0: 4000                  */
    int n_threads;           /* threads of the frequency sweeps; 0: 1 (the results do not
                                depend on it, bit for bit)                                   */
} ft_bands_request;

/* A request with every default filled in (edge_rel_tol 1e-12, edge_scan_points 4000) and the
 * grid left empty: the caller sets f_min, f_max and f_step or points. */
void ft_bands_request_defaults(ft_bands_request *request);

typedef enum ft_band_kind { FT_BAND_STOP = 0, FT_BAND_PASS = 1 } ft_band_kind;
/* "stop", "pass" (the kind column of band_edges.csv); the rule of model.h's names. */
const char *ft_band_kind_name(ft_band_kind kind);
ft_status ft_band_kind_from_name(const char *name, ft_band_kind *kind);

typedef struct ft_band {
    ft_band_kind kind;
    double f_lo_hz;
    double f_hi_hz;
    int n_propagating;       /* number of propagating wave pairs inside the band (0, 1, 2) */
} ft_band;

typedef struct ft_pinned_pinned {
    double span_m;
    int mode;
    double f_hz;
} ft_pinned_pinned;

/* Results, owned by the caller, freed by ft_bands_result_free. */
typedef struct ft_bands_result {
    double period_m;
    size_t n_freq;
    size_t n_waves;          /* waves per frequency                                          */
    double *f_hz;            /* n_freq                                                       */
    ft_complex *mu;      /* n_freq * n_waves, row-major, least attenuated wave first      */
    double *decay_db_per_m;  /* n_freq * n_waves: -20 log10(e) Re(mu) / period               */
    size_t n_bands;
    ft_band *bands;          /* consecutive bands covering [f_min, f_max]                    */
    size_t n_pinned_pinned;
    ft_pinned_pinned *pinned_pinned;
    double solve_seconds;    /* wall time of the frequency sweep                             */
    double edges_seconds;    /* wall time of the band-edge search                            */
} ft_bands_result;

typedef struct ft_bands_plan ft_bands_plan;

ft_status ft_bands_plan_create(ft_bands_plan **plan, const ft_cell *cell,
                               const ft_bands_request *request);
ft_status ft_bands_execute(ft_bands_plan *plan, ft_bands_result *result);
const char *ft_bands_errmsg(const ft_bands_plan *plan);
void ft_bands_plan_destroy(ft_bands_plan *plan);
void ft_bands_result_free(ft_bands_result *result);

/* Result tables for the writers: bands.csv (f_hz,wave,mu_re,mu_im,decay_db_per_m),
 * band_edges.csv (band,kind,f_lo_hz,f_hi_hz) and pinned_pinned.csv (span_m,mode,f_hz).
 * The caller destroys the three tables. */
ft_status ft_bands_tables(const ft_bands_result *result, ft_table **bands, ft_table **edges,
                          ft_table **pinned_pinned);

/* The first stopping band that lies above a passing band (NULL if none): the headline
 * figure of a sweep. */
const ft_band *ft_bands_first_stop(const ft_bands_result *result);

/* The frequency grid a request describes (n written to *n; caller frees). */
ft_status ft_bands_grid(const ft_bands_request *request, double **f_hz, size_t *n);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
