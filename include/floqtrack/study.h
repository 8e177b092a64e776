/* floqtrack — study files: YAML in, plain structs (SI units) out.
 *
 * ft_study_load parses a study file strictly (unknown keys, missing keys, wrong types and
 * unphysical values are errors), applies command-line overrides, fills defaults and expands a
 * `sweep:` into cases. On error it fills one diagnostic that names file, line, column and key
 * path; ft_diag_format renders it as "FILE:LINE:COL: key.path: what is wrong (expected ...)".
 * See docs/study-format.md for every key.
 */
#ifndef FLOQTRACK_STUDY_H
#define FLOQTRACK_STUDY_H

#include <stddef.h>

#include "floqtrack/bands.h"
#include "floqtrack/crosscheck.h"
#include "floqtrack/model.h"
#include "floqtrack/receptance.h"
#include "floqtrack/time_domain.h"
#include "floqtrack/track.h"
#include "floqtrack/status.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

typedef struct ft_diag {
    char file[512];     /* study file, or "--set" for a command-line override */
    int line;           /* 1-based; 0 when unknown                            */
    int column;         /* 1-based; 0 when unknown                            */
    char path[256];     /* key path, e.g. "support.pad.stiffness"             */
    char message[768];  /* what is wrong (what was expected)                  */
} ft_diag;

/* Render a diagnostic as one line (no newline). Returns the length snprintf would write. */
int ft_diag_format(const ft_diag *diag, char *buf, size_t len);

/* A command-line override `--set path=value`; value is YAML text (scalar or flow node). */
typedef struct ft_override {
    const char *path;
    const char *value;
} ft_override;

typedef struct ft_named_support {
    char name[64];
    ft_support support;
} ft_named_support;

/* One custom-layout support as written in the study (type names kept for run.json). */
typedef struct ft_study_custom_support {
    double x;
    char type[64];       /* "" for the top-level support                                   */
    char sleeper[64];    /* two rails: a track.sleeper_types name, "" for track.sleeper     */
} ft_study_custom_support;

/* A named sleeper of track.sleeper_types (two rails: a custom support may name one). */
typedef struct ft_named_sleeper {
    char name[64];
    ft_sleeper sleeper;
} ft_named_sleeper;

/* A load of a two-rail receptance (analyses.receptance.loads[i]): on one rail or a wheelset, at
 * a position measured from the first rail seat of rail 0 (support: there; midspan: half-way to
 * the next seat of rail 0; an offset in m). */
typedef struct ft_study_track_load {
    ft_track_load_kind kind;
    ft_position at;
} ft_study_track_load;

#define FT_STUDY_MAX_LOADS 16
#define FT_STUDY_MAX_RESPONSES 64
#define FT_STUDY_MAX_DEFECTS 32
#define FT_STUDY_MAX_SLEEPERS 16

/* analyses.receptance as written (the CLI builds an ft_receptance_request from it). */
typedef struct ft_study_receptance {
    double f_min, f_max;           /* Hz                                              */
    size_t points;                 /* default 500                                     */
    int log_spacing;               /* default 1 (log)                                 */
    size_t n_load;
    ft_position load_at[FT_STUDY_MAX_LOADS];        /* default [support, midspan]     */
    size_t n_resp;
    double response_at[FT_STUDY_MAX_RESPONSES];     /* offsets from the load, m       */
    ft_position tdr_load_at;       /* EN 15461 excitation point, default midspan      */
    /* two rails (load_at is not used): the loads, default rail0, in-phase and out-of-phase
       above a support, and the sleepers whose responses are reported (default none) */
    size_t n_track_loads;
    ft_study_track_load track_loads[FT_STUDY_MAX_LOADS];
    size_t n_sleepers;
    long sleepers[FT_STUDY_MAX_SLEEPERS];
} ft_study_receptance;

/* analyses.moving_load (speeds converted to m/s). */
typedef struct ft_study_moving {
    double speed_min, speed_max;   /* m/s                                             */
    size_t speed_points;
    int speed_kmh;                 /* the unit the study used (for run.json)           */
    double f_min, f_max;           /* Hz of the oscillating part                       */
    size_t f_points;
    double F0;                     /* N, constant part                                 */
    double F;                      /* N, amplitude of the oscillating part             */
    int dimensionless;             /* plots in V0, Omega (default 1)                   */
    int periodic_oscillating;      /* discrete layouts: also the periodic track under the
                                      oscillating load at every (speed, f > 0) (default 0) */
    int loss_model;                /* ft_moving_loss_model: loss_model: causal (default) |
                                      as-written                                          */
    int pairs;                     /* two rails: the pairs of loads (track_moving.h bits),
                                      pair: in-phase | out-of-phase | both (default); 0 for
                                      one rail                                             */
} ft_study_moving;

/* With periodic_oscillating, the periodic track is solved under the oscillating load at every
 * (speed, frequency > 0) of the grid: at most this many points. */
#define FT_STUDY_MAX_PERIODIC_POINTS 2000

#define FT_STUDY_MAX_HISTORY 16

/* analyses.time_domain as written. */
typedef struct ft_study_time_domain {
    ft_time_domain_speeds speeds;      /* in the unit written                           */
    ft_time_domain_vehicle vehicle;    /* hertz_constant as written, or from hertz        */
    int has_hertz;                     /* 1: vehicle.hertz given as geometry, hertz_constant
                                          = ft_hertz_constant(&hertz)                     */
    ft_hertz_geometry hertz;           /* that geometry, E and poisson filled in           */
    ft_time_domain_surface surface;    /* measured profiles: the samples are read by the
                                          CLI from profile_file (surface.profile_* unset) */
    char profile_file[1024];           /* resolved against the study file's folder       */
    int surface_per_rail;              /* rail_surface: [rail 0's, rail 1's] (two rails): rail
                                          0 takes surface, rail 1 surface_rail1; 0: both
                                          rails take surface                              */
    ft_time_domain_surface surface_rail1;
    char profile_file_rail1[1024];
    double track_length;               /* m                                              */
    double dt;                         /* s, 0: chosen from the contact and mesh         */
    double f_max;                      /* Hz, 0: chosen from the contact and speeds      */
    double damping_frequency;          /* Hz where loss factors become viscous dampers
                                          eta k / (2 pi f); 0: per speed, the excitation
                                          frequency V / wavelength (else 100 Hz)          */
    double run_in;                     /* s of travel before the window, undamped (one
                                          rail); 0: the module's start rule per speed     */
    size_t n_history;
    double history[FT_STUDY_MAX_HISTORY]; /* speeds (unit of speeds) with a history file */
    int settlement;                    /* 1: settle the ballast (Hettler) and run again   */
    double settlement_cycles;          /* N, load cycles                                  */
    double settlement_speed;           /* speed (unit of speeds) of the settling run      */
} ft_study_time_domain;

struct ft_optimise_spec; /* optimise.h */
struct ft_fit_spec;

typedef struct ft_study {
    char title[256];
    ft_rail rail;
    int has_support;             /* 0 for a continuous layout                    */
    ft_support support;          /* top-level support (or rigid)                 */
    int has_foundation;
    ft_spring foundation;        /* continuous layout: N/m^2                     */
    ft_layout layout;            /* layout.custom points into custom_resolved    */
    size_t n_support_types;
    ft_named_support *support_types;
    size_t n_custom;
    ft_study_custom_support *custom;       /* as written                        */
    ft_custom_support *custom_resolved;    /* with the support chain filled in  */
    int bands_enabled;
    ft_bands_request bands;
    int receptance_enabled;
    ft_study_receptance receptance;
    int moving_enabled;
    ft_study_moving moving;
    int time_domain_enabled;
    ft_study_time_domain time_domain;
    int crosscheck_enabled;
    ft_crosscheck_request crosscheck;   /* its vehicle: time_domain's, if given      */
    size_t n_defects;                      /* local defects (top-level key defects)  */
    ft_defect defects[FT_STUDY_MAX_DEFECTS];
    struct ft_optimise_spec *optimise;     /* optimise: (NULL without); owned            */
    struct ft_fit_spec *fit;               /* fit: (NULL without); owned with its data   */
    /* The track cross-section (docs/theory-two-rail.md): rails 2 makes a two-rail study, whose
     * support is the pad of a rail seat and whose sleepers are track.sleeper; any other value
     * (1 from the loader, 0 in a struct filled by hand) the one-rail study of every key above. */
    int rails;
    ft_track track;                        /* rails 2: gauge, offset, sleeper; track.custom
                                              points into custom_sleepers                   */
    size_t n_sleeper_types;
    ft_named_sleeper *sleeper_types;
    ft_sleeper *custom_sleepers;           /* custom layout naming sleeper types: one per
                                              support (NULL otherwise)                      */
    ft_track_defect track_defects[FT_STUDY_MAX_DEFECTS]; /* rails 2: defects[i] with its seat
                                              and crack (n_defects of them)                 */
} ft_study;

/* One case of a study: the study itself, and for a sweep the key paths and values that make
 * this case (values as YAML text, as written). */
typedef struct ft_study_case {
    ft_study study;
    char name[64];       /* compare: the variant's name (its output folder); else ""    */
    size_t n_swept;
    char **swept_paths;
    char **swept_values;
} ft_study_case;

typedef struct ft_study_set {
    char *path;          /* the study file                         */
    int is_sweep;        /* 1 when the file had a sweep: key       */
    int is_compare;      /* 1 when the file had a compare: key     */
    size_t n_cases;
    ft_study_case *cases;
} ft_study_set;

/* Load, validate and expand a study file. overrides may be NULL when n_overrides is 0.
 * Returns FT_OK, FT_ERR_STUDY (diag filled), FT_ERR_IO (diag filled) or FT_ERR_NOMEM. */
ft_status ft_study_load(const char *path, const ft_override *overrides, size_t n_overrides,
                        ft_study_set *set, ft_diag *diag);

void ft_study_set_free(ft_study_set *set);

/* As ft_study_load, for one case of the study: its sweep, compare, optimise and fit keys are
 * left out after the overrides are applied (the optimiser loads each point of a search so, with
 * a sweep case's values among the overrides). */
ft_status ft_study_load_case(const char *path, const ft_override *overrides, size_t n_overrides,
                             ft_study_set *set, ft_diag *diag);

/* A study cut into cases one at a time, for studies too large to hold (a sweep of 100,000 cases
 * holds about 4 kB per case as an ft_study_set): ft_study_plan_open reads the file, applies the
 * overrides and validates a sample of the cases exactly as ft_study_load validates every case
 * (the same diagnostics), but keeps only the document; ft_study_plan_case builds case ci
 * (0-based) again, validated, into a set of one case (is_sweep / is_compare as the whole
 * study's; free it with ft_study_set_free). Cases may be built from several threads at once.
 *
 * The sample (ft_study_plan_sampled): every case of a study of at most FT_STUDY_PLAN_ALL cases,
 * of a zip sweep and of a comparison; of a larger product sweep, every case in which at most
 * one swept key is away from its first value (so every value of every key is validated once)
 * and the last case: sum(n_k) - n_keys + 2 cases at most, whatever the product. A case outside
 * the sample can still be refused (a combination of values the study's rules forbid) when it
 * is built. ft_study_plan_axes gives the number of swept keys of a product sweep (0 for any
 * other study) and, up to cap, their numbers of values in order: case ci has the value
 * (ci / (n_{k+1} * ... * n_last)) % n_k of key k (the first key varies slowest).
 * ft_study_plan_next_sampled: the sampled case after ci (n_cases when there is none). */
#define FT_STUDY_PLAN_ALL 64
typedef struct ft_study_plan ft_study_plan;
ft_status ft_study_plan_open(const char *path, const ft_override *overrides, size_t n_overrides,
                             ft_study_plan **plan, ft_diag *diag);
size_t ft_study_plan_count(const ft_study_plan *plan);
int ft_study_plan_is_sweep(const ft_study_plan *plan);
int ft_study_plan_is_compare(const ft_study_plan *plan);
ft_status ft_study_plan_case(const ft_study_plan *plan, size_t ci, ft_study_set *one,
                             ft_diag *diag);
void ft_study_plan_free(ft_study_plan *plan);
int ft_study_plan_sampled(const ft_study_plan *plan, size_t ci);
size_t ft_study_plan_next_sampled(const ft_study_plan *plan, size_t ci);
size_t ft_study_plan_axes(const ft_study_plan *plan, size_t *lengths, size_t cap);
/* The key path and the value (as written) of swept key k of sweep case ci, without building
 * the case (a case refused as it is built is still reported with its values); returns the
 * number of swept keys (0 for a study that is not a sweep). */
size_t ft_study_plan_swept_text(const ft_study_plan *plan, size_t ci, size_t k, char *path,
                                size_t path_len, char *value, size_t value_len);

/* A library message about case ci that starts with its key path ("analyses.bands.f_max: what
 * is wrong", as ft_errmsg() gives them) as a diagnostic at that key: the swept or compared
 * value when the path lies under one, else the key in the study file, else its nearest parent
 * written there (a key left to its default). Returns 1 when a position was found; else 0 and
 * the whole message, at the study file without a position. */
int ft_study_plan_key_diag(const ft_study_plan *plan, size_t ci, const char *message,
                           ft_diag *diag);

/* Data files a study names (time_domain.rail_surface.file, fit.measured[].file) are resolved
 * against the folder of the study file (an absolute name is taken as it is). For studies from
 * untrusted sources, ft_study_set_data_root(dir) makes every later load in this process refuse a
 * data file that is not inside dir once every symbolic link is resolved (the message names the
 * key; the file is not opened); the checked path, without links, is the one kept and read.
 * NULL lifts the limit. A setting of the program: set it before loading, not while loads run on
 * other threads. FT_OK, or FT_ERR_IO when dir cannot be resolved (ft_errmsg() says why). */
ft_status ft_study_set_data_root(const char *dir);

/* Build the periodic cell a study describes (wraps ft_cell_build). A two-rail study has no
 * one-rail cell: FT_ERR_INVALID. */
ft_status ft_study_build_cell(const ft_study *study, ft_cell *cell, char *err, size_t errlen);

/* Build the two-rail cell of a study with rails 2 (wraps ft_track_cell_build; the loader has
 * built it once already, so a loaded study builds). */
ft_status ft_study_build_track_cell(const ft_study *study, ft_track_cell *cell, char *err,
                                    size_t errlen);

/* The SI unit of a study key as a column suffix (docs/outputs.md: "m", "n_per_m", "hz", "pa",
 * ...), or NULL for a pure number, a word, a key whose unit the study chooses (speeds) or one
 * whose name ends in its unit already. ft_study_key_column writes the key's column name in
 * cases.csv into buf ("layout.spacing_m"; the path itself where there is no unit) and returns
 * its length (snprintf's: buf holds it if it is < len). */
const char *ft_study_key_unit(const char *path);
size_t ft_study_key_column(const char *path, char *buf, size_t len);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
