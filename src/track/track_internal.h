/* Internals of the two-rail model and its solvers (not installed); docs/theory-two-rail.md.
 *
 * Three layers:
 *  - a sleeper type (sleeper.c): one distinct sleeper with its pads, condensed at each
 *    frequency onto the rail fasteners it carries (2 or 4 dofs): ft__tr_type;
 *  - a line system (line.c): one periodic cell (or defect segment) of one rail (a symmetric
 *    or antisymmetric family of a symmetric track) or of both rails, its sleepers condensed
 *    by their types, every interior dof condensed onto the cut: S, 4 n_r square: ft__tr_line;
 *  - the Bloch waves of a line (bloch.c): the palindromic quadratic in z = lambda + 1/lambda
 *    for one rail, a generalised eigenproblem for two rails, and the closing impedances of
 *    the semi-infinite track (ft__tr_waves).
 */
#ifndef FT_TRACK_INTERNAL_H
#define FT_TRACK_INTERNAL_H

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "floqtrack/track.h"
#include "util/util.h"

/* Largest growth exp(TR_KL_MAX) of a wave across one span before it is split (as the one-rail
 * solver: the span stiffness loses about exp(kL) eps of relative accuracy). */
#define TR_KL_MAX 3.0
/* The most nodes of both rails' mesh of a cell (as the one-rail FT__FLOQUET_MAX_NODES) and of
 * one beam sleeper (its dofs are condensed densely: 2000 nodes hold 256 MB of work array). */
#define TR_MAX_RAIL_NODES 1e7
#define TR_MAX_SLEEPER_NODES 2000.0
/* Interior systems up to this size: dense LU; larger: LAPACK's band LU. */
#define TR_DENSE_MAX 24
/* Cut coordinates per side of a line: (w, psi) per rail. */
#define TR_MAX_B 8

/* free() each of the owned blocks listed (util.h) */
#define TR_FREE_ALL FT__FREE_ALL

/* |re| + |im| */
static inline double ft__tr_mag(double complex z) { return fabs(creal(z)) + fabs(cimag(z)); }

/* ---- sleeper types ------------------------------------------------------------------------ */

typedef struct ft__tr_type {
    ft_track_sleeper sl;        /* its x fields are not used                                */
    int n_f;                    /* fasteners per seat                                       */
    int n_k;                    /* kept (fastener) dofs: 2 n_f, rail 0's first              */
    int n_s;                    /* the sleeper's own dofs                                   */
    int beam;                   /* 1: beam model, 0: rigid body                             */
    double arm[2];              /* fastener lever arms along the rail (-gap/2, +gap/2)      */
    ft_rail section;            /* beam: the section as a beam (mass per metre)             */
    /* beam: nodes along the sleeper */
    size_t n_nodes;
    double *y;                  /* node positions, ascending                                */
    long *dof;                  /* 2 per node (w, psi); a cracked node's right side below  */
    size_t n_span;              /* n_nodes - 1                                              */
    size_t *span_kind;          /* span i (node i -> i + 1) -> kind                         */
    size_t n_kind;
    double *kind_len;
    int *kind_zone;             /* bed zone of a kind, -1: no bed                           */
    size_t crack_node;          /* (size_t)-1: none                                         */
    long crack_dof[2];          /* w and psi of the right side of the crack                 */
    size_t seat_node[2], centre_node;
    long pitch_dof;             /* -1: none                                                 */
    long seat_dof[2];           /* rigid: dofs z, phi in seat order (see sleeper.c)          */
    /* per frequency */
    int ok;                     /* K valid at the last frequency                            */
    double complex K[16];       /* n_k x n_k, row-major: the sleeper seen by the fasteners  */
    double complex *work;       /* (n_s + n_k)^2, column-major                              */
    double complex *X;          /* n_s x n_k column-major: K_ss^-1 K_sk                     */
    double complex *Dk;         /* n_kind x 16 span stiffnesses                             */
    double complex kz[FT_BED_MAX_ZONES]; /* bed modulus (with USP) of each zone            */
    lapack_int *ipiv;
    double *cnt_A;              /* counting (count.c): Re A_ss of the last undamped eval    */
} ft__tr_type;

/* The node of y[0..n) nearest to v (the first of equals): a sleeper's crack, seats and centre
 * on its node chain, in the frequency and the time domain alike. */
static inline size_t ft__tr_nearest(const double *y, size_t n, double v)
{
    size_t k = 0;
    for (size_t i = 1; i < n; i++)
        if (fabs(y[i] - v) < fabs(y[k] - v))
            k = i;
    return k;
}

/* A beam sleeper's section as a rail (E, I, mass per metre, A, G, kappa, loss factor; its beam
 * theory), so that ft__rail_props_get and the beam code of the rail serve the sleeper too. */
void ft__sleeper_section(const ft_sleeper *s, ft_rail *r);

/* The breakpoints along a sleeper, sorted and distinct: its ends, the crack, the edges of its
 * bed zones and n_extra more; at most TR_MAX_BREAKS (p's size). */
#define TR_MAX_BREAKS (8 + 2 * FT_BED_MAX_ZONES)
size_t ft__tr_sleeper_breaks(const ft_sleeper *s, const double *extra, size_t n_extra, double *p);

/* The dofs (w_L, psi_L, w_R, psi_R) of span i of a sleeper's node chain (2 dofs per node),
 * the span right of a cracked node starting from the crack's right-hand dofs. */
static inline void ft__tr_span_dofs(const long *dof, size_t i, size_t crack_node,
                                const long crack_dof[2], long d[4])
{
    const int cracked = i == crack_node;
    d[0] = cracked ? crack_dof[0] : dof[2 * i];
    d[1] = cracked ? crack_dof[1] : dof[2 * i + 1];
    d[2] = dof[2 * i + 2];
    d[3] = dof[2 * i + 3];
}

/* Index of the value v in the list x (n of them) within a relative 1e-12, appended if new. */
size_t ft__tr_index_of(double *x, size_t *n, double v);

/* Plan a type for a sleeper (x fields ignored) up to f_max_hz. 0, or -1 out of memory. */
int ft__tr_type_init(ft__tr_type *t, const ft_track_sleeper *sl, double f_max_hz);
void ft__tr_type_clear(ft__tr_type *t);
/* 1 when two sleepers have the same type (all but their positions). */
int ft__tr_type_same(const ft_track_sleeper *a, const ft_track_sleeper *b);
/* Condense at omega; 0, or -1 at a natural frequency of the sleeper held at its fasteners. */
int ft__tr_type_eval(ft__tr_type *t, double omega, int undamped);
/* The responses (FT_SLEEPER_*) for fastener displacements q (n_k) at the last evaluated
 * frequency. */
void ft__tr_type_response(const ft__tr_type *t, double omega, int undamped, const double complex *q,
                      double complex *out);

/* A list of the distinct types of some set of sleepers. */
typedef struct ft__tr_types {
    size_t n, cap;
    ft__tr_type *t;
    double f_max_hz;
} ft__tr_types;

/* Index of the type of sl in the list (added if new); (size_t)-1 out of memory. */
size_t ft__tr_types_add(ft__tr_types *ts, const ft_track_sleeper *sl);
void ft__tr_types_clear(ft__tr_types *ts);
/* Evaluate every type; 0 or -1 (index of the failing type in *bad). */
int ft__tr_types_eval(ft__tr_types *ts, double omega, int undamped, size_t *bad);

/* The defects (receptance.c; docs/theory-two-rail.md, "Receptance"): their checks (one message
 * "defects[i]...: what is wrong" each), and those naming sleeper j applied to a copy of it
 * (used[d] set for each; *missing when the sleeper is gone). FT_OK or FT_ERR_INVALID. */
ft_status ft__tr_check_defects(const ft_track_cell *cell, const ft_track_defect *d, size_t n,
                           char *msg, size_t len);
ft_status ft__tr_apply_defects(ft_track_sleeper *t, long j, const ft_track_defect *defs,
                           size_t n_def, int *used, int *missing, char *msg, size_t len);

/* ---- line systems ------------------------------------------------------------------------- */

/* A sleeper in a line: its type and the line node of each fastener it carries. */
typedef struct ft__tr_lbody {
    size_t type;
    size_t sleeper;             /* index in the line's sleeper list (responses)              */
    int n_k;                    /* fasteners on this line: n_f (family) or 2 n_f            */
    size_t node[4];
    int missing[2];             /* (not used: a missing sleeper is not in the line)          */
} ft__tr_lbody;

/* A load column of a line: a unit force on one or both rails at one position. */
typedef struct ft__tr_lload {
    size_t node[2];
    double value[2];            /* rail 0, rail 1 (a family line: value[0] only)            */
    int n;                      /* 1 or 2 nodes                                             */
} ft__tr_lload;

typedef struct ft__tr_line {
    int n_r;                    /* rails on the line: 1 (a family) or 2                     */
    double sign;                /* family: +1 symmetric, -1 antisymmetric; 0: two rails     */
    ft_rail rail;
    double period, x_cut;       /* the line is [x_cut, x_cut + period) of the track         */
    size_t n_nodes;
    double *node_x;             /* from the cut, 0 .. period                                */
    int *node_rail;
    long *dof;                  /* 2 per node: >= 0 interior; -10 - k: cut dof k            */
    size_t n_span;
    size_t *span_a, *span_b;    /* span s: node a -> node b of one rail (a left of b)       */
    size_t *span_len;
    size_t n_len;
    double *len;
    size_t n_body;
    ft__tr_lbody *body;
    size_t n_int;               /* interior dofs                                            */
    int n_b;                    /* cut dofs: 4 n_r                                          */
    int kl;                     /* half bandwidth of the interior system                    */
    int chain;                  /* n_r = 1 and nodes couple only to their neighbours        */
    int long_cell;              /* waves may grow by more than e^10 across the line         */
    size_t n_load;
    ft__tr_lload *load;
    /* work */
    double complex *Dlen;       /* n_len x 16                                               */
    double complex *Kii;        /* dense n_int^2 or band (3 kl + 1) n_int, column-major     */
    double complex *Kib;        /* n_int x n_b, column-major                                */
    double *scale;              /* n_int: |contributions| to each diagonal entry            */
    double complex *sol;        /* n_int x (n_b + n_load): K_II^-1 [K_IB | F]                */
    double complex *coup;       /* chain: (n_nodes - 1) x 4 node i -> i + 1 coupling blocks  */
    lapack_int *ipiv;
    double complex Kbb[TR_MAX_B * TR_MAX_B];
    double complex S[TR_MAX_B * TR_MAX_B]; /* n_b x n_b, row-major                          */
    double complex logdet;      /* chain and long cell: log det K_II                        */
    double cond;                /* near 0 close to a pole of S (as in the one-rail solver)   */
    char errmsg[200];
    int nomem;                  /* the failure was out of memory (errmsg says so)            */
    double *cnt_w;              /* counting (count.c): band work of s{Re K_II}, or NULL      */
    long neg_kii;               /* s{Re K_II} of the last undamped condensation (counting)   */
} ft__tr_line;

/* One sleeper placed on a line: its type, and where its fasteners are (absolute x of the seat
 * centres on rails 0 and 1; the fasteners at -/+ gap/2 about them). */
typedef struct ft__tr_place {
    size_t type;
    double x_seat[2];
} ft__tr_place;

/* Create a line over [x_cut, x_cut + period): n_r rails (sign for a family), sleepers placed
 * at absolute positions (moved into the line by whole periods only when wrap != 0: a periodic
 * cell), extra node positions on rail 0 (family) or on both rails (loads). 0 on success; -1
 * with errmsg. */
int ft__tr_line_init(ft__tr_line *ln, const ft_rail *rail, int n_r, double sign, double period,
                 double x_cut, const ft__tr_place *pl, size_t n_pl, int wrap, const ft__tr_types *ts,
                 const double *extra_x, size_t n_extra, double f_max_hz);
void ft__tr_line_clear(ft__tr_line *ln);
/* Add load columns (before the first condensation): nodes at their x must exist. */
int ft__tr_line_set_loads(ft__tr_line *ln, const ft_track_load *loads, size_t n, double shift);
/* Node of a rail at a position (from the cut), or (size_t)-1. */
size_t ft__tr_line_node_at(const ft__tr_line *ln, int rail, double x_rel);
/* Assemble and condense at omega (the types evaluated before). 0, or -1 with errmsg. */
int ft__tr_line_condense(ft__tr_line *ln, const ft__tr_types *ts, double omega, int undamped);
/* (w, psi) of a node given the cut displacements uB (n_b) and a load column (or -1). */
void ft__tr_line_node_u(const ft__tr_line *ln, size_t node, const double complex *uB, long load,
                    double complex u[2]);
/* w at x_rel (from the cut) on a rail, exact inside its span. */
double complex ft__tr_line_w_at(const ft__tr_line *ln, int rail, double x_rel, const double complex *uB,
                            long load, double omega, int undamped);

/* Choose a cut for sleepers placed in a periodic cell: the middle of the largest gap between
 * the sleepers' occupied x ranges (both rails, every fastener) and extra points; the gap in
 * *gap. 0, -1 when no rail section is free, -2 out of memory. */
int ft__tr_choose_cut(const ft__tr_place *pl, size_t n_pl, const ft__tr_types *ts, double period,
                  const double *extra, size_t n_extra, double *x_cut, double *gap);

/* ---- Bloch waves -------------------------------------------------------------------------- */

typedef struct ft__tr_waves {
    int m;                      /* wave pairs = cut dofs per side (2 n_r)                    */
    double complex lam[4];      /* decaying towards +x, |lam| <= 1                           */
    double complex z[4];
    int propagating[4];
    double complex U[16];       /* m x m row-major: column j = cut displacements of wave j   */
    double complex V[16];       /* the same for the waves decaying towards -x (1/lam)       */
    double complex Ui[16], Vi[16];
    double complex ZL[16], ZR[16]; /* impedances of the semi-infinite track, m x m           */
} ft__tr_waves;

/* The waves of the last condensed line; with_vectors: also U, V and the impedances. 0, or -1
 * with ln->errmsg. */
int ft__tr_bloch(ft__tr_line *ln, double omega, int undamped, int with_vectors, ft__tr_waves *w);

/* mu = log lambda, Im mu in (-pi, pi]; a propagating wave has Re mu = 0. */
double complex ft__tr_mu(double complex lam, int propagating);

/* Small dense LU (dense.c): LU with partial pivoting in place (column-major, leading dimension
 * lda; piv 1-based as LAPACK's; 0, or -1 on a zero or non-finite pivot), and the solve of
 * nrhs columns with it. */
int ft__tr_lu(double complex *A, size_t n, size_t lda, lapack_int *piv);
void ft__tr_lu_solve(const double complex *restrict A, size_t n, size_t lda,
                 const lapack_int *restrict piv, double complex *restrict B, size_t nrhs,
                 size_t ldb);
/* Row-major helpers, n <= 8: solve A X = B for nrhs <= 8 columns in place (A destroyed; 0 or
 * -1 singular); the inverse. */
int ft__tr_solve(int n, double complex *A, double complex *B, int nrhs);
int ft__tr_inverse(int n, const double complex *A, double complex *Ai);

#endif
