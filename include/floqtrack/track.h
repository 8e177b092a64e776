/* floqtrack — the whole track cross-section: two rails on sleepers that are rigid bodies or
 * beams, in the frequency domain (docs/theory-two-rail.md).
 *
 * Data flow: a study fills the plain structs of the one-rail model (ft_rail for both rails,
 * ft_support for the pad of a rail seat, ft_layout for where the sleepers are) plus ft_track
 * (gauge, the sleeper model, ft_sleeper); ft_track_cell_build turns them into one periodic
 * two-rail cell. Every two-rail analysis reads an ft_track_cell and nothing else.
 *
 * Geometry. x runs along the track; y across it, along a sleeper, from the sleeper's centre.
 * Rail 0 is the rail at negative y, rail 1 the one at positive y. A sleeper meets rail r at its
 * rail seat: at y_r = -/+ (gauge/2) / cos(angle) - offset along the sleeper, and at
 * x = x_centre -/+ (gauge/2) tan(angle) along the track (angle: the skew of a V-shaped
 * sleeper, 0 otherwise). w is the vertical displacement, the same sign on rails and sleepers;
 * psi the rotation of a beam section (Timoshenko) or w' (Euler-Bernoulli).
 *
 * Conventions as in model.h: exp(+i omega t), loss factors as complex stiffnesses, SI units.
 * Every stiffness of the two-rail model is of the whole sleeper (not per rail), except the
 * pads, which are per fastener as in the one-rail model.
 */
#ifndef FLOQTRACK_TRACK_H
#define FLOQTRACK_TRACK_H

#include <stddef.h>

#include "floqtrack/bands.h"
#include "floqtrack/model.h"
#include "floqtrack/receptance.h"
#include "floqtrack/status.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

/* ---- the sleeper -------------------------------------------------------------------------- */

typedef enum ft_sleeper_model {
    FT_SLEEPER_RIGID = 0,   /* a rigid body: heave, roll (and pitch with two fasteners a seat) */
    FT_SLEEPER_BEAM = 1     /* a free-free beam along y (and a rigid pitch with two fasteners) */
} ft_sleeper_model;

#define FT_BED_MAX_ZONES 8

/* A zone of the ballast bed along the sleeper: a Winkler modulus per metre of sleeper (N/m^2:
 * N/m of deflection per metre of sleeper; a bedding modulus in N/m^3 times the sleeper's
 * width), on from <= y <= to (m from the sleeper's centre). Zones do not overlap; where there
 * is no zone the sleeper has no ballast contact. */
typedef struct ft_bed_zone {
    double from, to;
    ft_spring modulus;
} ft_bed_zone;

/* A crack through a beam sleeper at `position` (m from its centre): the two parts are joined by
 * a rotational spring on the jump of the section rotation (N m/rad; stiffness 0: a hinge;
 * INFINITY: the intact sleeper) and, if shear_flexible, a shear spring on the jump of w (N/m);
 * else w is continuous. */
typedef struct ft_crack {
    int present;
    double position;
    ft_spring rotational;
    int shear_flexible;
    ft_spring shear;
} ft_crack;

typedef struct ft_sleeper {
    ft_sleeper_model model;
    double length;          /* m, along the sleeper, > 0                                       */
    double mass;            /* kg, the whole sleeper, > 0 (a beam: uniform, mass / length per m) */
    double roll_inertia;    /* rigid: kg m^2 about its centre, axis along the track;
                               0: a uniform bar, mass length^2 / 12                            */
    double pitch_inertia;   /* kg m^2 about its own axis (two fasteners a seat only), >= 0     */
    /* beam sleepers: the section, uniform (A, G, kappa as the beam theory needs them) */
    ft_beam_theory beam;
    double E, second_moment, A, G, kappa, loss_factor;
    /* the ballast under it */
    size_t n_bed;           /* 0: one zone over the whole length with bed[0].modulus          */
    ft_bed_zone bed[FT_BED_MAX_ZONES];
    ft_spring ballast_pitch; /* N m/rad, pitch (two fasteners a seat); stiffness 0: the bed's
                               heave stiffness times fastener_gap^2 / 4 (as in the one-rail
                               model), with its loss factor and scaled damping                  */
    int has_usp;            /* an under-sleeper pad between the sleeper and the bed:          */
    ft_spring usp;          /* N/m^2 per metre of sleeper, in series with the bed everywhere   */
    ft_crack crack;         /* beam sleepers only                                              */
    int hanging;            /* no ballast contact at all (a defect; bed and USP ignored)       */
} ft_sleeper;

/* The two-rail part of a study. Rails, pads and the layout come from the one-rail structs. */
typedef struct ft_track {
    double gauge;           /* m, distance between the two rail seats across the track; 0: 1.5 */
    double offset;          /* m, the track's centre line is `offset` along +y from the
                               sleepers' centres (an asymmetric sleeper placement); default 0  */
    ft_sleeper sleeper;     /* every sleeper of the layout, unless `custom` names one          */
    size_t n_custom;        /* custom layout: 0, or one sleeper per custom support, in order   */
    const ft_sleeper *custom;
} ft_track;

/* The defaults of ft_track, here only: gauge 1.5 m, the track centred on its sleepers (offset
 * 0), the sleeper zeroed (to be filled in). */
void ft_track_defaults(ft_track *track);

/* The rigid sleeper that a one-rail half-sleeper chain stands for: mass 2 Ms, the ballast 2 kb
 * as one bed zone over `length`, the pitch inertia 2 J and the ballast pitch 2 k_pitch; roll
 * inertia and roll stiffness those of a uniform bar on a uniform bed. `half` must have a
 * sleeper on ballast. */
ft_status ft_sleeper_from_half(const ft_support *half, double length, ft_sleeper *out,
                               char *err, size_t errlen);

/* Heave, coupling and roll stiffness of a sleeper's bed (with its USP in series): the integrals
 * of k(y), k(y) y and k(y) y^2 over the zones, complex at omega (undamped: real). */
void ft_sleeper_bed_moments(const ft_sleeper *sleeper, double omega, int undamped,
                            ft_complex moments[3]);

/* Free vibration of the sleeper alone on its bed (no rails, no pads), undamped: the natural
 * frequencies in (0, f_max_hz], ascending, each bisected to 1e-12 relative on the count of
 * natural frequencies below a frequency (Wittrick-Williams: none missed; n_scan is no longer
 * used and kept for compatibility). A rigid sleeper has its heave and roll modes (and pitch with
 * pitch inertia and stiffness); a beam sleeper its two rigid-body-like modes and its bending
 * modes. At most max written; *n the number found. */
ft_status ft_sleeper_modes(const ft_sleeper *sleeper, double f_max_hz, size_t n_scan,
                           double *f_hz, size_t max, size_t *n, char *err, size_t errlen);

const char *ft_sleeper_model_name(ft_sleeper_model model);

/* ---- the two-rail cell -------------------------------------------------------------------- */

/* One sleeper of the cell and how the rails meet it. */
typedef struct ft_track_sleeper {
    ft_sleeper body;
    double x_centre;        /* m: where its axis crosses the track centre line, in [0, period) */
    double angle_deg;       /* skew from the perpendicular (V-shaped: +angle and -angle)      */
    int n_fasteners;        /* per rail seat: 1, or 2 (double-fastener)                        */
    double fastener_gap;    /* m along the rail between the two fasteners of a seat            */
    ft_spring pad[2];       /* per fastener, rail 0 and rail 1 (stiffness 0: no fastening)     */
    double x_seat[2];       /* m, the rail position of the seat (its centre), rail 0 and 1,
                               in [0, period)                                                  */
    double y_seat[2];       /* m along the sleeper from its centre, rail 0 and rail 1          */
} ft_track_sleeper;

typedef struct ft_track_cell {
    ft_rail rail;           /* both rails                                                      */
    double gauge;           /* m                                                               */
    double period;          /* m: mu is given per period                                       */
    size_t n_sleepers;
    ft_track_sleeper *sleepers; /* owned; sorted by x_centre                                    */
} ft_track_cell;

/* Build the periodic two-rail cell of a layout: classic, bi-periodic, v-shaped (the track
 * gauge and layout->angle_deg; layout->gauge must be 0 or the track gauge), double-fastener
 * or custom (layout->custom[i].support.pad is the pad of support i). `support` gives the pad of
 * every other layout: it must be elastic, without the one-rail sleeper and ballast (the
 * sleeper is track->sleeper). On error: FT_ERR_INVALID, a message "key.path: what is wrong
 * (what was expected)" naming the study key (docs/theory-two-rail.md, "Study keys"), *cell
 * empty. */
ft_status ft_track_cell_build(ft_track_cell *cell, const ft_rail *rail, const ft_support *support,
                              const ft_layout *layout, const ft_track *track, char *err,
                              size_t errlen);

/* The sizes of the cell's two-rail mesh at f_max_hz (0: 10 kHz), in floating point, before
 * anything is built: the nodes of both rails over the period and of its largest beam sleeper
 * (the plans refuse more than 1e7 and 2000). */
void ft_track_mesh_size(const ft_track_cell *cell, double f_max_hz, double *rail_nodes,
                        double *sleeper_nodes);

ft_status ft_track_cell_copy(ft_track_cell *dst, const ft_track_cell *src);
void ft_track_cell_free(ft_track_cell *cell);

/* Physical sense and geometry of a cell (built or by hand): FT_OK or FT_ERR_INVALID with a
 * message as for ft_track_cell_build. */
ft_status ft_track_cell_validate(const ft_track_cell *cell, char *err, size_t errlen);

/* 1 when the cell is mirror-symmetric about the track centre line (both seats of every
 * sleeper at the same x, equal pads, seats at -/+ y, a symmetric bed, no crack off the
 * centre): then the waves split exactly into a symmetric (in-phase) and an antisymmetric
 * (out-of-phase) family. */
int ft_track_cell_symmetric(const ft_track_cell *cell);

/* Distinct distances between consecutive fasteners of either rail (sorted; the count
 * returned, at most max written): the spans of the pinned-pinned modes. */
size_t ft_track_cell_span_lengths(const ft_track_cell *cell, double *spans, size_t max);

/* ---- Bloch waves of the two-rail cell ---------------------------------------------------- */

typedef enum ft_wave_family {
    FT_FAMILY_MIXED = 0,         /* an asymmetric track: the waves do not split             */
    FT_FAMILY_SYMMETRIC = 1,     /* rails in phase                                          */
    FT_FAMILY_ANTISYMMETRIC = 2  /* rails out of phase                                      */
} ft_wave_family;

typedef struct ft_track_wave {
    ft_complex mu;           /* per period, Re mu <= 0 (decays towards +x)              */
    ft_complex z;            /* lambda + 1/lambda                                       */
    int propagating;             /* undamped passing wave                                   */
    ft_wave_family family;
} ft_track_wave;

#define FT_TRACK_WAVES 4         /* wave pairs of a two-rail cell                           */

typedef struct ft_track_floquet ft_track_floquet;

typedef struct ft_track_floquet_options {
    double f_max_hz;             /* highest frequency to serve (span subdivision); 0: 10 kHz */
    int no_split;                /* 1: solve the two rails together even for a symmetric cell
                                    (the general eight-wave solver; for checks)              */
} ft_track_floquet_options;

/* Plan the Bloch problem of a cell: the cut, nodes, the sleepers' own models. On failure:
 * the status, *fq = NULL, a message of at most errlen bytes in err (if not NULL). The messages
 * of later calls: ft_track_floquet_errmsg. */
ft_status ft_track_floquet_create(ft_track_floquet **fq, const ft_track_cell *cell,
                                  const ft_track_floquet_options *opts, char *err, size_t errlen);

/* The FT_TRACK_WAVES waves at omega (rad/s): for a symmetric cell (and without no_split) the
 * symmetric family first, each family least attenuated first; else least attenuated first. */
ft_status ft_track_floquet_solve(ft_track_floquet *fq, double omega, int undamped,
                                 ft_track_wave *waves);

/* 1 when the plan splits the waves into the two families. */
int ft_track_floquet_split(const ft_track_floquet *fq);
const char *ft_track_floquet_errmsg(const ft_track_floquet *fq);
void ft_track_floquet_destroy(ft_track_floquet *fq);

const char *ft_wave_family_name(ft_wave_family family);

/* ---- bands -------------------------------------------------------------------------------- */

typedef struct ft_sleeper_mode {
    size_t sleeper;              /* index of the cell's sleeper (the first of equal ones)  */
    int mode;                    /* 1, 2, ... ascending                                    */
    double f_hz;
} ft_sleeper_mode;

typedef struct ft_track_bands_result {
    double period_m;
    int split;                   /* the waves come in two families                         */
    size_t n_freq;
    size_t n_waves;              /* FT_TRACK_WAVES                                         */
    double *f_hz;                /* n_freq                                                 */
    ft_complex *mu;          /* n_freq * n_waves                                       */
    double *decay_db_per_m;      /* n_freq * n_waves                                       */
    ft_wave_family *family;      /* n_waves: the family of wave k (the same at every f)    */
    /* passing and stopping bands of the undamped track: [0] all waves; split: [1] the
       symmetric family, [2] the antisymmetric family (n_bands[1..2] = 0 otherwise) */
    size_t n_bands[3];
    ft_band *bands[3];
    size_t n_pinned_pinned;
    ft_pinned_pinned *pinned_pinned;
    size_t n_sleeper_modes;      /* the sleepers' free-free modes on their beds, to f_max  */
    ft_sleeper_mode *sleeper_modes;
    double solve_seconds, edges_seconds;
} ft_track_bands_result;

void ft_track_bands_result_free(ft_track_bands_result *result);

typedef struct ft_track_bands_plan ft_track_bands_plan;

/* Plan the sweep (the grid, the Bloch problem). On failure: the status, *plan = NULL, the
 * message in err (as ft_track_floquet_create). */
ft_status ft_track_bands_plan_create(ft_track_bands_plan **plan, const ft_track_cell *cell,
                                     const ft_bands_request *request, char *err, size_t errlen);
/* The damped sweep of every wave, the bands of the undamped track (all waves and each
 * family), pinned-pinned frequencies and the sleepers' modes. */
ft_status ft_track_bands_execute(ft_track_bands_plan *plan, ft_track_bands_result *result);

/* bands.csv (f_hz,wave,family,mu_re,mu_im,decay_db_per_m), band_edges.csv
 * (family,band,kind,f_lo_hz,f_hi_hz; family "all", "symmetric", "antisymmetric"),
 * pinned_pinned.csv (span_m,mode,f_hz) and sleeper_modes.csv (sleeper,mode,f_hz). The caller
 * destroys the four tables. */
ft_status ft_track_bands_tables(const ft_track_bands_result *result, ft_table **bands,
                                ft_table **edges, ft_table **pinned_pinned,
                                ft_table **sleeper_modes);

/* The message of the last failure of ft_track_bands_execute. */
const char *ft_track_bands_errmsg(const ft_track_bands_plan *plan);
void ft_track_bands_plan_destroy(ft_track_bands_plan *plan);

/* ---- receptance --------------------------------------------------------------------------- */

typedef enum ft_track_load_kind {
    FT_LOAD_RAIL0 = 0,           /* a unit force on rail 0                                  */
    FT_LOAD_RAIL1 = 1,           /* a unit force on rail 1                                  */
    FT_LOAD_IN_PHASE = 2,        /* a wheelset: a unit force on each rail, in phase         */
    FT_LOAD_OUT_OF_PHASE = 3     /* +1 on rail 0, -1 on rail 1                              */
} ft_track_load_kind;

typedef struct ft_track_load {
    ft_track_load_kind kind;
    double x;                    /* m along the track (cell coordinates; both rails at x)  */
} ft_track_load;

typedef struct ft_track_point {
    int rail;                    /* 0 or 1                                                  */
    double x;                    /* m                                                       */
} ft_track_point;

/* A local defect of a sleeper (seat < 0) or of one rail seat (seat 0 or 1):
 *  - hanging: the sleeper: no ballast contact; a seat: the bed under that half of the sleeper
 *    (from its centre to that end) is lost;
 *  - missing: the sleeper is gone; a seat: its fastening is gone (no pad);
 *  - fractured: the sleeper: with crack.present a beam sleeper cracked at crack.position with
 *    crack's joint, else pads, bed, USP and ballast pitch stiffness (and damping) times
 *    stiffness_factor (the one-rail meaning); a seat: its pad times stiffness_factor. */
typedef struct ft_track_defect {
    long sleeper;                /* 0: the cell's first sleeper; counted along +x          */
    int seat;                    /* -1: the sleeper; 0, 1: the rail seat on that rail      */
    ft_defect_kind kind;
    double stiffness_factor;     /* fractured without crack: (0, 1]                         */
    ft_crack crack;              /* fractured beam sleeper                                  */
} ft_track_defect;

/* Sleeper responses per unit load: deflections at the two rail seats and the centre, the
 * rigid-body part (heave: the chord through the seats at the centre, roll: its slope, rad),
 * pitch, and the bending moment (N m, M = EI psi') at the seats and the centre. */
enum {
    FT_SLEEPER_W_SEAT0 = 0, FT_SLEEPER_W_SEAT1, FT_SLEEPER_W_CENTRE, FT_SLEEPER_HEAVE,
    FT_SLEEPER_ROLL, FT_SLEEPER_PITCH, FT_SLEEPER_M_SEAT0, FT_SLEEPER_M_SEAT1,
    FT_SLEEPER_M_CENTRE, FT_SLEEPER_N_RESPONSES
};

typedef struct ft_track_receptance_plan ft_track_receptance_plan;

/* Receptances of the infinite two-rail track with local defects (n_defects may be 0): up to 8
 * loads and the rail responses at absolute positions (cell coordinates, m), responses of the
 * listed sleepers (indices as ft_track_defect.sleeper). f_max_hz: the highest frequency (span
 * subdivision). On failure: the status, *plan = NULL, the message in err. */
ft_status ft_track_receptance_plan_create(ft_track_receptance_plan **plan,
                                          const ft_track_cell *cell,
                                          const ft_track_defect *defects, size_t n_defects,
                                          const ft_track_load *loads, size_t n_load,
                                          const ft_track_point *resp, size_t n_resp,
                                          const long *sleepers, size_t n_sleepers,
                                          double f_max_hz, char *err, size_t errlen);

/* At omega: alpha[i * n_resp + j] = w(resp j) / F(load i) (m/N); sleeper (may be NULL):
 * sleeper[(i * n_sleepers + s) * FT_SLEEPER_N_RESPONSES + q]. */
ft_status ft_track_receptance_eval(ft_track_receptance_plan *plan, double omega, int undamped,
                                   ft_complex *alpha, ft_complex *sleeper);

const char *ft_track_receptance_errmsg(const ft_track_receptance_plan *plan);
void ft_track_receptance_plan_destroy(ft_track_receptance_plan *plan);

/* Absolute x of a sleeper's centre (cell coordinates). */
double ft_track_sleeper_x(const ft_track_cell *cell, long sleeper);

/* ---- the receptance analysis -------------------------------------------------------------- */

typedef struct ft_track_receptance_request {
    double f_min, f_max;         /* Hz                                                      */
    size_t points;               /* >= 2                                                    */
    int log_spacing;
    size_t n_load;               /* loads at offsets from the first rail seat of rail 0      */
    const ft_track_load *loads;  /* (x: m from that seat)                                   */
    size_t n_resp;               /* responses: offsets from the load along the track, m,    */
    const double *response_offsets; /* each on both rails (0 is always included first)      */
    size_t n_sleepers;           /* sleeper responses, indices as ft_track_defect.sleeper   */
    const long *sleepers;
    double tdr_load_offset;      /* EN 15461 excitation, m from the first seat; < 0: mid-span */
    size_t n_defects;
    const ft_track_defect *defects;
} ft_track_receptance_request;

typedef struct ft_track_receptance_result {
    size_t n_freq, n_load, n_resp, n_sleepers;
    double *f_hz;
    double *resp_offsets;        /* n_resp (0 first)                                        */
    ft_complex *alpha;       /* [f][load][resp][rail]                                   */
    ft_complex *sleeper;     /* [f][load][sleeper][FT_SLEEPER_N_RESPONSES]              */
    /* EN 15461 decay rate along rail 0, [f][3]: a load on rail 0, an in-phase and an
       out-of-phase wheelset (the symmetric and antisymmetric family of a symmetric track) */
    double *tdr_db_per_m;
    size_t n_third;
    double *third_f_hz, *third_db_per_m; /* [band][3]                                       */
} ft_track_receptance_result;

/* A position as the analysis measures loads (m from the first rail seat of rail 0, along the
 * track): support 0, an offset itself, midspan half-way to the next seat of rail 0. */
double ft_track_position_offset(const ft_track_cell *cell, const ft_position *pos);

ft_status ft_track_receptance_analyse(const ft_track_cell *cell,
                                      const ft_track_receptance_request *req,
                                      ft_track_receptance_result *result, char *err,
                                      size_t errlen);
void ft_track_receptance_result_free(ft_track_receptance_result *result);

/* receptance.csv (f_hz,load,load_x_m,response_rail,response_offset_m,re_m_per_n,im_m_per_n,
 * abs_m_per_n,phase_deg), decay_rate.csv (f_hz,rail0_db_per_m,in_phase_db_per_m,
 * out_of_phase_db_per_m), tdr_third_octave.csv (same columns) and sleeper_response.csv
 * (f_hz,load,sleeper,quantity,re,im,abs). The caller destroys the tables. */
ft_status ft_track_receptance_tables(const ft_track_receptance_result *result,
                                     const ft_track_receptance_request *req, ft_table **rec,
                                     ft_table **decay, ft_table **third, ft_table **sleeper);

const char *ft_track_load_kind_name(ft_track_load_kind kind);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
