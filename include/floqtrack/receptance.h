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

#include <stddef.h>

#include "floqtrack/model.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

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
                             ft_complex *alpha);

/* ---- local defects ---------------------------------------------------------------------- */

typedef enum ft_defect_kind {
    FT_DEFECT_HANGING = 0,   /* the sleeper has lost its ballast contact (a gap under it)    */
    FT_DEFECT_FRACTURED = 1, /* pad and ballast stiffness (and damping) times a factor       */
    FT_DEFECT_MISSING = 2    /* the support is gone                                          */
} ft_defect_kind;
/* "hanging", "fractured", "missing"; the rule of model.h's names. */
const char *ft_defect_kind_name(ft_defect_kind kind);
ft_status ft_defect_kind_from_name(const char *name, ft_defect_kind *kind);

typedef struct ft_defect {
    long sleeper;            /* 0: the cell's first support body; counted along +x (any sign) */
    ft_defect_kind kind;
    double gap;              /* hanging: m, > 0 (in the frequency domain the gap stays open)  */
    double stiffness_factor; /* fractured: (0, 1]                                             */
} ft_defect;

/* Absolute position (cell coordinates, m) of a sleeper's centre. */
double ft_sleeper_x(const ft_cell *cell, long sleeper);

/* As ft_receptance_plan_create, for the infinite periodic track with local defects: the cells
 * that hold the defects and the loads form a segment, closed on both sides by the exact
 * dynamic stiffness of the regular semi-infinite track. Positions are absolute (not moved by
 * whole periods). n_defects = 0 gives the regular track. */
ft_status ft_receptance_plan_create_defects(ft_receptance_plan **plan, const ft_cell *cell,
                                            const ft_defect *defects, size_t n_defects,
                                            const double *x_load, size_t n_load,
                                            const double *x_resp, size_t n_resp,
                                            double f_max_hz);

/* Localised (defect) modes: frequencies in [f_lo, f_hi] where the undamped infinite track with
 * its defects has a free vibration that decays away from them (inside stopping bands), ascending.
 * Counted, not scanned (docs/theory-bands.md, "Counting the defect modes in a stopping band"):
 * none is missed, however close to another or to a band edge, as long as it is localised within
 * 2e5 cells (its least attenuated wave decays by at least 5e-6 per period; a mode closer to a
 * band edge than that is not reported); each refined to 1e-13 relative; a multiple mode is
 * repeated. Modes at a band edge or in a passing band are not localised and are not reported.
 * n_scan (>= 2) is the number of intervals of the band-edge scan of the regular track, which
 * sets the cost only (the edges are counted too). *n is the number of modes found; the first
 * min(*n, max) are written (call again with a larger array if *n > max). A count that falls
 * inside a stopping band (impossible in exact arithmetic) is FT_ERR_NUMERIC. Needs a plan made
 * with at least one defect. */
ft_status ft_receptance_defect_modes(ft_receptance_plan *plan, double f_lo, double f_hi,
                                     size_t n_scan, double *f_hz, size_t max, size_t *n);

const char *ft_receptance_errmsg(const ft_receptance_plan *plan);
void ft_receptance_plan_destroy(ft_receptance_plan *plan);

/* ---- the receptance analysis: grid, positions, decay rate, resonances ------------------- */

typedef enum ft_position_kind {
    FT_POS_SUPPORT = 0,  /* above the first fastener of the cell                          */
    FT_POS_MIDSPAN = 1,  /* half-way from the first fastener to the next one along +x      */
    FT_POS_OFFSET = 2    /* `offset` metres from the first fastener                         */
} ft_position_kind;
/* "support", "midspan", "offset"; the rule of model.h's names. */
const char *ft_position_kind_name(ft_position_kind kind);
ft_status ft_position_kind_from_name(const char *name, ft_position_kind *kind);

typedef struct ft_position {
    ft_position_kind kind;
    double offset;       /* m, for FT_POS_OFFSET */
} ft_position;

/* Position of a load point in cell coordinates (m). */
double ft_position_x(const ft_cell *cell, const ft_position *pos);

/* Label of a position for tables: "support", "midspan" or the offset ("0.15"). */
void ft_position_label(const ft_position *pos, char *buf, size_t len);

typedef struct ft_receptance_request {
    double f_min, f_max;      /* Hz, 0 < f_min < f_max                                     */
    size_t points;            /* >= 2                                                       */
    int log_spacing;          /* 1: logarithmic (default in study files), 0: linear         */
    size_t n_load;
    const ft_position *load_at;
    size_t n_resp;            /* responses, as offsets from the load point (m); 0: point only */
    const double *response_offsets;
    double tdr_load_offset;   /* EN 15461 excitation point, m from a support; < 0: mid-span  */
    size_t n_defects;         /* local defects (the decay rate stays that of the regular track) */
    const struct ft_defect *defects;
    int n_threads;            /* threads of the frequency sweeps; 0: 1 (the results do not
                                 depend on it, bit for bit)                                 */
} ft_receptance_request;

typedef struct ft_resonance {
    char name[64];            /* full-track, rail-on-pad, pinned-pinned-peak, pinned-pinned-dip, peak */
    double f_hz;
    double abs_m_per_n;
    char position[32];        /* label of the load (= response) position                    */
} ft_resonance;

typedef struct ft_receptance_result {
    size_t n_freq, n_load, n_resp;     /* n_resp includes the point response (offset 0)   */
    double *f_hz;
    ft_complex *alpha;             /* [f][load][resp]                                  */
    double *resp_offsets;              /* n_resp, m                                        */
    char (*load_labels)[32];
    double *tdr_db_per_m;              /* EN 15461 estimator at each frequency              */
    double *wave_decay_db_per_m;       /* least attenuated Bloch wave, per frequency        */
    size_t n_third;
    double *third_f_hz, *third_db_per_m; /* one-third octave bands (exact base-10 centres) */
    size_t n_resonances;
    ft_resonance *resonances;
    size_t n_defect_modes;             /* localised modes of the defects (undamped), Hz     */
    double *defect_modes_hz;
} ft_receptance_result;

/* The EN 15461 measurement positions, in sleeper spacings (29 values). */
size_t ft_en15461_positions(const double **spacings);

/* EN 15461 estimator: DR = 4.343 / sum_n (|A_n|^2/|A_0|^2) dx_n, dB/m, for squared magnitudes
 * a2[n] at positions x[n] (m, increasing, x[0] the excitation point); dx_n is the length of
 * rail position n stands for (half-way to its neighbours). */
double ft_en15461_decay(const double *x, const double *a2, size_t n);

/* The EN 15461 decay rate (dB/m) in the one-third octave bands of centres fc[0..n) (Hz):
 * |A_n|^2 at the 29 positions averaged over 32 frequencies evenly spread in each band
 * [fc 10^-0.05, fc 10^0.05], the excitation tdr_load_offset from a support (m; < 0: mid-span),
 * the regular track; f_max_hz the highest frequency the receptance plan serves (0: the top
 * band's upper edge). The message of a failure is in ft_errmsg(). */
ft_status ft_en15461_bands(const ft_cell *cell, double tdr_load_offset, const double *fc,
                           size_t n, double f_max_hz, double *db_per_m);

ft_status ft_receptance_analyse(const ft_cell *cell, const ft_receptance_request *req,
                                ft_receptance_result *result, char *err, size_t errlen);
void ft_receptance_result_free(ft_receptance_result *result);

/* The analysis's result tables, in output order; ft_receptance_table_name gives each file name:
 * receptance.csv (f_hz,load_at,response_at,re_m_per_n,im_m_per_n,abs_m_per_n,phase_deg: one
 * block per load and response, frequencies ascending), decay_rate.csv
 * (f_hz,decay_db_per_m,wave_decay_db_per_m), tdr_third_octave.csv (f_hz,decay_db_per_m),
 * resonances.csv (name,f_hz,abs_m_per_n,position), defect_modes.csv (mode,f_hz; NULL unless the
 * request has defects). The request is the one the result was computed from (it labels the
 * responses). The caller destroys the tables; on failure all are NULL. */
enum {
    FT_RECEPTANCE_TABLE_RECEPTANCE = 0,
    FT_RECEPTANCE_TABLE_DECAY_RATE = 1,
    FT_RECEPTANCE_TABLE_THIRD_OCTAVE = 2,
    FT_RECEPTANCE_TABLE_RESONANCES = 3,
    FT_RECEPTANCE_TABLE_DEFECT_MODES = 4,
    FT_RECEPTANCE_N_TABLES = 5
};
const char *ft_receptance_table_name(int table);
ft_status ft_receptance_tables(const ft_receptance_result *result,
                               const ft_receptance_request *request,
                               ft_table *tables[FT_RECEPTANCE_N_TABLES]);

/* ---- layout comparison ------------------------------------------------------------------ */

/* Headline figures of one track for a side-by-side comparison of layouts and support chains.
 * NaN where a figure does not exist (no spans on a continuous foundation, no stopping band). */
typedef struct ft_layout_metrics {
    double pp1_hz;                  /* pinned-pinned mode 1 of the longest span               */
    double pp_peak_hz;              /* the mid-span point-receptance peak near it             */
    double pp_ratio;                /* |alpha_midspan| / |alpha_support| at pp_peak_hz        */
    double peak_receptance_m_per_n; /* largest point receptance (support or mid-span)         */
    double peak_f_hz;
    double stop1_lo_hz, stop1_hi_hz; /* first stopping band that reaches above pp1_hz         */
    double stop1_width_hz;
    double decay_db_per_m[4];       /* EN 15461, one-third octave bands 250, 500, 1000, 2000 Hz */
    ft_receptance_result rec;       /* the point receptances and decay rates behind them      */
} ft_layout_metrics;

/* Compute the metrics on 10 Hz - 5 kHz (400 frequencies, log; band edges on the undamped model). */
ft_status ft_layout_metrics_compute(const ft_cell *cell, ft_layout_metrics *metrics, char *err,
                                    size_t errlen);
void ft_layout_metrics_free(ft_layout_metrics *metrics);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
