/* floqtrack — the track model: rail, support chains, layouts and the periodic cell.
 *
 * Data flow: a study fills ft_rail, ft_support and ft_layout (plain structs, SI units); then
 * ft_cell_build turns the layout into one periodic cell (a supercell with any number of support
 * bodies). Every analysis reads an ft_cell and nothing else of the study.
 *
 * Conventions (see docs/theory-bands.md): time dependence exp(+i omega t); a loss factor eta
 * turns a stiffness k into k (1 + i eta) at every frequency (for the rail it multiplies E and G);
 * a viscous damping c turns it into k + i omega c; the rail density is mass / A.
 */
#ifndef FLOQTRACK_MODEL_H
#define FLOQTRACK_MODEL_H

#include <stddef.h>

#include "floqtrack/status.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

typedef enum ft_beam_theory {
    FT_BEAM_EULER_BERNOULLI = 0,
    FT_BEAM_RAYLEIGH = 1,
    FT_BEAM_TIMOSHENKO = 2
} ft_beam_theory;

/* The rail, per rail (not per track). A, G, kappa are read only where the beam theory needs
 * them (A: Rayleigh and Timoshenko; G, kappa: Timoshenko). */
typedef struct ft_rail {
    ft_beam_theory beam;
    double E;           /* Young's modulus, Pa                      */
    double second_moment; /* I, second moment of area, m^4 (named so: <complex.h> owns I) */
    double mass;        /* mass per unit length, kg/m               */
    double A;           /* cross-section area, m^2                  */
    double G;           /* shear modulus, Pa                        */
    double kappa;       /* shear coefficient, -                     */
    double loss_factor; /* multiplies E and G as (1 + i eta)        */
} ft_rail;

/* A visco-elastic element: K(omega) = stiffness (1 + i loss_factor) + i omega damping. */
typedef struct ft_spring {
    double stiffness;   /* N/m (N m/rad for rotational, N/m^2 for a foundation) */
    double loss_factor; /* -                                                    */
    double damping;     /* N s/m (N m s/rad, N s/m^2)                           */
} ft_spring;

/* How the loss factors of a support's pad and ballast act (docs/theory-bands.md, "The causal
 * loss law"). */
typedef enum ft_loss_law {
    FT_LOSS_CONSTANT = 0, /* k (1 + i eta) at every frequency (the moving-load modules sign it
                             by the ground frequency: ft_moving_loss_model)               */
    FT_LOSS_MAXWELL = 1   /* a generalised Maxwell solid, causal in every analysis:
                             k*(omega) = k (1 + sum_j x_j i omega tau_j / (1 + i omega tau_j)),
                             its loss factor ~ eta over maxwell_band_hz, k*(0) = k        */
} ft_loss_law;

/* Most branches of a Maxwell law (ft_support.maxwell_terms). */
#define FT_MAXWELL_MAX_TERMS 24
/* The defaults of a Maxwell law where the study does not give them. */
#define FT_MAXWELL_TERMS_DEFAULT 12
#define FT_MAXWELL_BAND_LO_DEFAULT 1.0
#define FT_MAXWELL_BAND_HI_DEFAULT 2000.0

typedef enum ft_support_kind {
    FT_SUPPORT_ELASTIC = 0, /* pad [-> sleeper mass -> ballast] -> ground */
    FT_SUPPORT_RIGID = 1    /* rigid simple support: w = 0, rotation free */
} ft_support_kind;

/* One support chain. The pad is per fastener. A sleeper needs a ballast under it; a chain
 * without sleeper and ballast is a pad to ground. Pitch quantities are used by sleepers with
 * more than one fastener (double-fastener layout) only. */
typedef struct ft_support {
    ft_support_kind kind;
    ft_spring pad;              /* per fastener                                  */
    int has_sleeper;            /* 0: pad to ground (or pad in series with ballast) */
    double sleeper_mass;        /* kg, the share of the sleeper carried by this rail */
    double sleeper_pitch_inertia; /* kg m^2, about the sleeper centre (double-fastener) */
    int has_ballast;
    int hanging;                /* the sleeper has lost contact with its ballast (a hanging
                                   sleeper, frequency domain): it hangs on its pads alone  */
    ft_spring ballast;          /* heave, N/m                                     */
    ft_spring ballast_pitch;    /* pitch, N m/rad (double-fastener)               */
    /* The loss law of the pad and the ballast (heave and pitch), each with its own loss
     * factor; FT_LOSS_CONSTANT (0) unless set. Of a Maxwell law the user gives the band and
     * the number of branches only: each analysis fits the branches once, when its plan is
     * made (one fit per distinct law of the cell), and keeps them to itself. */
    ft_loss_law loss_law;
    int maxwell_terms;          /* N, 1 .. FT_MAXWELL_MAX_TERMS                        */
    double maxwell_band_hz[2];  /* [f_lo, f_hi]: the branches' relaxation frequencies  */
} ft_support;

const char *ft_loss_law_name(ft_loss_law law);
ft_status ft_loss_law_from_name(const char *name, ft_loss_law *law);

/* Check that the Maxwell law of a support can be fitted as the analyses fit it: relaxation
 * frequencies log-uniform over the band widened by half a decade at each end, weights >= 0 by
 * least squares on the loss factor at 8 N + 1 log-spaced frequencies of the band, the static
 * stiffness of each spring its `stiffness` (docs/theory-bands.md, "The causal loss law").
 * FT_OK for the constant law; FT_ERR_INVALID (message in err) for a band or count out of
 * range, a negative loss factor or a fit that fails. */
ft_status ft_support_loss_law_check(const ft_support *support, char *err, size_t errlen);

/* Dynamic stiffness of a single-fastener support chain seen by the rail (N/m):
 * K = kp (kb - omega^2 Ms) / (kp + kb - omega^2 Ms), with the support's loss law (a Maxwell
 * law is fitted at each call: NAN if it cannot be). Rigid supports return INFINITY. */
ft_complex ft_support_point_stiffness(const ft_support *support, double omega);

/* K(omega) of one spring, with or without damping. */
ft_complex ft_spring_stiffness(const ft_spring *spring, double omega, int undamped);

typedef enum ft_layout_kind {
    FT_LAYOUT_CLASSIC = 0,
    FT_LAYOUT_BIPERIODIC = 1,
    FT_LAYOUT_VSHAPED = 2,
    FT_LAYOUT_DOUBLE_FASTENER = 3,
    FT_LAYOUT_CUSTOM = 4,
    FT_LAYOUT_CONTINUOUS = 5
} ft_layout_kind;

/* One support of a custom layout: position in the cell and the support chain to use. */
typedef struct ft_custom_support {
    double x;              /* m, 0 <= x < period                         */
    ft_support support;    /* resolved chain (default or a named type)   */
} ft_custom_support;

typedef struct ft_layout {
    ft_layout_kind kind;
    double spacing;        /* classic, v-shaped (mean sleeper spacing), double-fastener  */
    double spacings[2];    /* bi-periodic                                                 */
    double angle_deg;      /* v-shaped: skew of each sleeper from the perpendicular       */
    double gauge;          /* v-shaped: lateral distance between the rails' fastenings, m */
    double fastener_gap;   /* double-fastener: distance between the two fasteners, m      */
    double period;         /* custom; continuous: reference length for mu (default 1 m)   */
    size_t n_custom;
    ft_custom_support *custom; /* custom supports (not owned by the layout) */
} ft_layout;

/* A layout of the given kind with its defaults filled in (v-shaped: gauge 1.5 m; continuous:
 * period 1 m) and every other field 0. */
void ft_layout_defaults(ft_layout *layout, ft_layout_kind kind);

/* One support body of the periodic cell: a sleeper (or a pad to ground, or a rigid pin)
 * attached to the rail at one or two fastener positions. */
typedef struct ft_support_body {
    ft_support support;
    int n_fasteners;       /* 1 or 2                                   */
    double x[2];           /* fastener positions in the cell, m        */
    double x_centre;       /* sleeper centre (pitch lever arms), m     */
} ft_support_body;

/* The one model every analysis reads. Built by ft_cell_build; freed by ft_cell_free. */
typedef struct ft_cell {
    ft_rail rail;
    double period;             /* m: mu is given per period                       */
    int continuous;            /* 1: Winkler foundation, no discrete supports      */
    ft_spring foundation;      /* N/m^2: continuous foundation stiffness per metre */
    size_t n_bodies;
    ft_support_body *bodies;   /* owned; sorted by x_centre; fasteners in [0, period) */
} ft_cell;

/* Build the periodic cell of a layout. `support` is the chain used where a layout does not
 * name one; `foundation` is read for FT_LAYOUT_CONTINUOUS only. On error, writes a message of
 * at most errlen bytes into err (if not NULL) and leaves *cell empty. */
ft_status ft_cell_build(ft_cell *cell, const ft_rail *rail, const ft_support *support,
                        const ft_spring *foundation, const ft_layout *layout,
                        char *err, size_t errlen);

/* A deep copy of a cell built by hand or by ft_cell_build (for variants and tests). */
ft_status ft_cell_copy(ft_cell *dst, const ft_cell *src);

void ft_cell_free(ft_cell *cell);

/* Check a cell for physical sense (positive stiffnesses, masses, spacings; fasteners inside
 * the period). Returns FT_OK or FT_ERR_INVALID with a message. */
ft_status ft_cell_validate(const ft_cell *cell, char *err, size_t errlen);

/* The distinct distances between consecutive rail fasteners (including the one across the
 * cell boundary), sorted ascending. Returns their number (at most max_spans written). */
size_t ft_cell_span_lengths(const ft_cell *cell, double *spans, size_t max_spans);

/* The longest distance between consecutive rail fasteners (m); 0 without spans (a continuous
 * foundation). Unlike ft_cell_span_lengths it needs no buffer: a supercell of any number of
 * distinct spans gives its longest. */
double ft_cell_longest_span(const ft_cell *cell);

/* The continuous foundation (N/m^2) a cell stands for: its own for a continuous layout
 * (returns 0), else the supports smeared over the period (returns 1): the static dynamic
 * stiffness of every elastic support chain per metre of track, with the loss factor of its
 * phase at omega -> 0; rigid supports are left out (a track of rigid supports has stiffness 0
 * here). For the Mathews maps of a discrete layout (moving_analysis.h). */
int ft_cell_equivalent_foundation(const ft_cell *cell, ft_spring *foundation);

/* Pinned-pinned frequency (Hz) of mode n of a span of length L simply supported at both ends,
 * undamped rail: Euler-Bernoulli f = n^2 pi/(2 L^2) sqrt(EI/m); Rayleigh and Timoshenko from
 * their exact frequency equations with k = n pi / L (lower, bending root). */
double ft_pinned_pinned_hz(const ft_rail *rail, double span, int n);

/* Names of the enums, as the study format spells them ("timoshenko", "rigid", "v-shaped"):
 * ft_<enum>_name gives the name of a value, or NULL for a value outside the enum;
 * ft_<enum>_from_name gives the value of a name: FT_OK, or FT_ERR_INVALID (value untouched)
 * for any other text. Every public enum with names follows this rule. */
const char *ft_beam_theory_name(ft_beam_theory beam);
ft_status ft_beam_theory_from_name(const char *name, ft_beam_theory *beam);
const char *ft_support_kind_name(ft_support_kind kind);
ft_status ft_support_kind_from_name(const char *name, ft_support_kind *kind);
const char *ft_layout_kind_name(ft_layout_kind kind);
ft_status ft_layout_kind_from_name(const char *name, ft_layout_kind *kind);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
