/* Internals of the Floquet cell solver shared with the response analyses (not installed). */
#ifndef FT_FLOQUET_INTERNAL_H
#define FT_FLOQUET_INTERNAL_H

#include <complex.h>
#include <lapacke.h>

#include "floqtrack/floquet.h"
#include "floquet/span.h"
#include "model/loss_law.h"
#include "util/linalg.h"
#include "util/util.h"

/* A span's growth over its length may reach exp(KL_MAX) before it is split: the transfer
 * block inverted in ft__span_stiffness loses about exp(kL) eps of relative accuracy. */
#define KL_MAX 3.0
/* Interior systems up to this size use the inline dense LU; larger ones LAPACK's band LU. */
#define DENSE_MAX 24
/* Below this conditioning of the condensation (ft_floquet.cond) the solvers take the other
 * cut (ft_floquet.alt) where it is better conditioned: floquet_solve, count.c, edges.c. */
#define FT__COND_SWITCH 1e-3
/* The most rail nodes a cell's mesh may have: 1e7 nodes are about 6 GB of work arrays (the
 * classic cell at 3 kHz has 5); checked in floating point before anything is allocated. */
#define FT__FLOQUET_MAX_NODES 1e7

/* What ft_floquet_create allocates and, as work, one condensation at one frequency
 * (ft__estimate: util.h). */
ft_status ft__floquet_estimate(const struct ft_cell *cell, const ft_floquet_options *opts,
                               size_t n_load, ft__estimate *e);

/* One entry of a span's dynamic stiffness in a dense interior system's assembly (the plan's
 * ft_floquet.slots): D[k] is added to *dst (in K_II, K_IB or K_BB) and, for a diagonal entry of
 * K_II, |re| + |im| of it to *scale. */
typedef struct fq_slot {
    double complex *dst;
    double *scale;
    int k;
} fq_slot;

typedef struct fq_body {
    const ft_support_body *src;
    const ft__maxwell_fit *law; /* its Maxwell branches in ft_floquet.laws; NULL: constant */
    int n_f;
    size_t node[2];  /* node index of each fastener */
    double arm[2];   /* lever arm from the sleeper centre, m */
    int pitch;       /* 1: the pitch degree of freedom is active */
} fq_body;

struct ft_floquet {
    ft_cell cell;
    double x_cut;
    size_t n_nodes;         /* including both cut nodes (0 and n_nodes - 1) */
    double *node_x;         /* measured from the cut, 0 .. period           */
    int *rigid;             /* node has w = 0                               */
    long *dof;              /* 2 per node: >= 0 interior index, -1 constrained,
                               -10 - k: boundary dof k (0..3)               */
    size_t *span_len;       /* span i (node i -> i+1): index into len[]     */
    size_t n_len;
    double *len;
    size_t n_body;
    fq_body *body;
    ft__law_table laws;     /* the supports' fitted Maxwell laws (model/loss_law.h)    */
    size_t n_int;
    int kl;                 /* half bandwidth of the interior system        */
    size_t n_waves;
    int long_cell;          /* waves may grow by more than e^10 across the period       */
    int chain;              /* nodes couple only to neighbours, 2 dofs each: det(S_LR) is
                               then a product of coupling determinants (see bloch_roots)  */
    /* work */
    double complex *coup;   /* (n_nodes - 1) x 4: coupling block node i -> node i+1       */
    double complex logdet_kii; /* log det of the interior system, from its LU             */
    double complex *Dlen;   /* n_len x 16 */
    double complex *Kii;    /* dense n_int^2, or band storage (2kl+kl+1) x n_int */
    double complex *Kib;    /* n_int x 4, column-major (n_int rows)          */
    double *kii_scale;      /* n_int: sum of |contributions| to each diagonal entry         */
    lapack_int *ipiv;
    double complex Kbb[16];
    double complex S[16];
    double s_omega;         /* S, Bm, Be, coup and logdet_kii: the condensation at s_omega
                               (NAN: none; ft__floquet_pair_quad reads them there)          */
    int s_undamped;         /* ... and with this undamped flag                              */
    /* receptance: unit loads at interior dofs solved with the cell (K_II^-1 F) */
    size_t n_load;
    long *load_dof;         /* n_load interior dof indices (set by the caller)             */
    double complex *sol;    /* n_int x (4 + n_load), column-major: K_II^-1 [K_IB | F]      */
    size_t sol_cap;
    /* conditioning of the last condensation: the smallest of the span pole indicators and of
     * the interior pivot ratio, and of FT__COND_SWITCH (above it the exact value is never
     * needed, and the spans' is not computed); near 0 at a natural frequency of a span or of
     * the cell clamped at its cut, where S has a pole and round-off grows like eps/cond */
    double cond;
    ft_floquet *alt;        /* the same cell cut elsewhere: used where cond is small        */
    int on_alt;             /* the last ft__floquet_condense_cut chose alt (ft__floquet_cut)  */
    /* Long cells: S_LR = Bm 2^Be. Be = 0 where S_LR as condensed is accurate; in a stopping
     * band of a cell hundreds of metres long it lies below the range of a double (e^-745), and
     * the right-end solutions are then back-substituted with rescaling (scaled_coupling). */
    double complex Bm[4];
    long Be;
    double complex *xs;     /* n_int x 2: the rescaled solutions                              */
    /* The plan of the per-frequency work (what does not depend on omega, made once by
     * ft_floquet_create): the rail's constants of ft__beam_at; for a dense interior system,
     * where the stiffness entries of span i go, slots[slot_start[i] .. slot_start[i + 1])
     * (those add_entry keeps, in its order); the rows k of K_IB's column c that can be
     * non-zero, kib_lo[c] <= k < kib_hi[c]; need_det: det K_II is needed (a long chain) */
    ft__beam_const beam_c;
    fq_slot *slots;
    size_t *slot_start;
    size_t kib_lo[4], kib_hi[4];
    int need_det;
    /* Wittrick-Williams counts (count.c): with counting set, an undamped condensation also
     * counts the negative eigenvalues of K_II (neg_kii) */
    int counting;
    long neg_kii;
    double *band_work;      /* (kl + 1) x n_int: the real lower band of K_II                  */
    long *len_mult;         /* n_len: spans of each distinct length                           */
    char errmsg[256];
};

/* |re| + |im|: a magnitude for pivoting and comparisons, without hypot (util/linalg.h). */
static inline double mag1(double complex z) { return ft__mag1(z); }


/* Assemble and condense the cell at omega (fills S, coupling blocks, determinant and, for
 * n_load > 0, the solutions K_II^-1 [K_IB | F]). */
ft_status ft__floquet_condense(ft_floquet *fq, double omega, int undamped);

/* Condense at omega on the cut the solver uses there (ft_floquet_solve and the counts of
 * ft__floquet_solve_count alike), with counting set as given: this one, or near a pole of it
 * (cond < 1e-3) the other one where that condenses and is better conditioned or this one fails.
 * Returns the status of the cut used; ft__floquet_cut(fq) then says which that is. */
ft_status ft__floquet_condense_cut(ft_floquet *fq, double omega, int undamped, int counting);

/* The cut (fq or fq->alt) whose condensation the last ft__floquet_condense_cut chose. */
ft_floquet *ft__floquet_cut(ft_floquet *fq);

/* st, the status of a solve on ft__floquet_cut(fq); where that failed on the other cut, its
 * message copied into fq's (the caller reports fq's). */
ft_status ft__floquet_cut_status(ft_floquet *fq, ft_status st);

/* Node index of a position in cell coordinates (within 1e-9 period), or (size_t)-1. */
size_t ft__floquet_node_at(const ft_floquet *fq, double x_cell);

/* Solve the Bloch problem on the condensed S of the last condense (no reassembly). */
ft_status ft__floquet_bloch(ft_floquet *fq, double omega, int undamped, ft_bloch_wave *waves);

/* The undamped Bloch quadratic at omega formed in binary128 (cell_quad.c), for the band
 * finder's shallow dips: the scaled discriminant *dhat and *zstar of ft__pair_dhat (edges.h),
 * the two roots z (to double) and *real_pair (1: both real, 0: a conjugate pair), decided in
 * binary128 from the double S of fq's last condensation where that was undamped at this omega
 * (the solve's: s_omega), else of a new undamped one at omega (fq's work is overwritten); dhat
 * to ~4e-23 .. 5e-21. 0 on success; -1 where it does not apply (one wave, a long chain whose
 * det(S_LR) is below the round-off of S) or the cell is singular at omega: the caller keeps
 * doubles. */
int ft__floquet_pair_quad(ft_floquet *fq, double omega, double *dhat, double *zstar,
                          double complex z[2], int *real_pair);

/* log det(S_LR) of a chain from its coupling blocks and the last condensation's K_II (see
 * ft__floquet_bloch); 0 and *ok = 0 if a coupling block is singular. */
double complex ft__floquet_chain_log_det(const ft_floquet *fq, int *ok);

/* ---- counting natural frequencies (count.c; docs/theory-bands.md) ------------------------ */

/* The negative eigenvalues of the real part of the assembled K_II (called by the condensation
 * before it factorises K_II, when counting). */
void ft__floquet_kii_inertia(ft_floquet *fq);

/* J(omega): the natural frequencies below omega of the cell clamped at its cut (w = psi = 0 at
 * both ends), from the last undamped condensation made with counting set: the clamped spans'
 * and sleepers' own modes (J0) plus the negative eigenvalues of K_II (Wittrick and Williams,
 * Q. J. Mech. Appl. Math. 24 (1971) 263-284). */
ft_status ft__floquet_clamped_count(ft_floquet *fq, double omega, long *count);

/* The undamped waves at omega and the Bloch counts: counts[0] (counts[1]) the natural
 * frequencies below omega of the cell with periodic (anti-periodic) ends, u_R = u_L
 * (u_R = -u_L), i.e. the band edges with z = 2 (z = -2) below omega: J + s{S_LL + S_RR +- (S_LR
 * + S_RL)}. The same cut (or the alternate one near a pole) serves waves and counts. */
ft_status ft__floquet_solve_count(ft_floquet *fq, double omega, ft_bloch_wave *waves,
                                  long counts[2]);

/* Every band edge of the undamped cell in (f0, f1) (edges.c): a scan of n_scan intervals,
 * each split where the counts show more than one natural frequency with periodic or
 * anti-periodic ends, edges bisected to rel_tol; *edges (ascending, caller frees) are where the
 * state changes, *first_pass the state at f0. A message "at F Hz: ..." on failure. The scan
 * runs on n_workers threads, fq[k] the solver of worker k (solvers of the same cell, built
 * alike): the edges are bit-identical on any number of them. */
ft_status ft__floquet_band_edges(ft_floquet *const *fq, int n_workers, double f0, double f1,
                                 size_t n_scan, double rel_tol, double **edges, size_t *n_edges,
                                 int *first_pass, char *err, size_t errlen);

/* The number of propagating wave pairs of the undamped cell at f Hz, decided by the counts
 * where round-off could not (edges.c). */
ft_status ft__floquet_n_propagating(ft_floquet *fq, double f, int *np, char *err, size_t errlen);

#endif
