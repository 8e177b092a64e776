/* floqtrack src/moving — the periodic-track moving load inside (docs/theory-moving-periodic.md):
 * the plan and what its files share. Not installed.
 *
 *   periodic_green.c      the free rail and the supports at one ground frequency omega: the
 *                         rail's H(k) = N / D, its wavenumbers and Green's function, the
 *                         reference poles of the low-frequency regime, the support bodies'
 *                         dynamic stiffness; the scales that set the panels (Bloch
 *                         attenuation, free-rail wavenumbers)
 *   periodic_lattice.c    the lattice sums G''(delta) at one wavenumber (theory note, section 4)
 *   periodic_integrand.c  the integrand at one wavenumber: support reactions, harmonic system,
 *                         comb components and exact load-point values (section 5); Phi~ of the
 *                         exact positions on fasteners
 *   periodic_eval.c       one (V, f) point: panels, central integral, tails, exact tails
 *                         (section 6), a(t) and its statistics
 *   periodic_plan.c       request checks, plan, execute
 *   periodic_resonances.c speed peaks, pinned-pinned speeds, the continuous critical speed
 * The quadrature itself is src/util/quadrature.h; the dense solves src/util/linalg.h. */
#ifndef FT_MOVING_PERIODIC_PRIVATE_H
#define FT_MOVING_PERIODIC_PRIVATE_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/moving_periodic.h"
#include "model/loss_law.h"
#include "moving/periodic.h"
#include "output/output.h"
#include "util/quadrature.h"

#define MP_PI 3.14159265358979323846
#define MP_TWO_PI (2.0 * MP_PI)

/* Lattice sums (theory note, section 4). */
#define MP_J 4                  /* reference poles rho_j = (1 + j) / P, j = 1..MP_J          */
#define MP_THETA 3.0            /* |beta| P below which the accelerated harmonic sum is used  */
#define MP_KC_FACTOR 16.0       /* explicit harmonics up to |k_m| = 16 max(|beta|, rho_J)     */
#define MP_W_CAP 1000000        /* most harmonics summed explicitly at one wavenumber        */

/* Quadrature (theory note, section 6). */
#define MP_NMAX 64              /* most harmonics per side                                   */
#define MP_PANEL_FACTOR 8.0     /* panel width <= 8 x the least Bloch attenuation (1/m)      */
#define MP_MAX_INTERVALS 200000 /* adaptive subdivisions per integral                        */
#define MP_MAX_PANELS 40000     /* initial panels per integral                               */
#define MP_N_GAMMA 240          /* frequencies of the Bloch attenuation table                */
#define MP_TAIL_ROUNDS 16       /* doublings of the truncation wavenumber K                  */

typedef struct mp_body {
    ft_support s;
    const ft__maxwell_fit *law; /* its Maxwell branches in the plan's laws; NULL: constant */
    int rigid;
    int nf;
    size_t f[2];       /* fastener indices                                    */
    double arm[2];     /* lever arms from the sleeper centre, m              */
    int pitch;         /* the pitch degree of freedom is active             */
} mp_body;

/* Where the support bodies' dynamic stiffness comes from when it is not the one-rail cell's own
 * chains: a family of the symmetric two-rail track (src/moving/track_moving.c), whose sleepers
 * are condensed onto the fasteners of one rail by the two-rail model. The plan keeps the cell's
 * geometry (fasteners, spans, rail) and calls the source for everything the chains gave: K_b at
 * each ground frequency, the static K_b of the continuous critical speed, and the least Bloch
 * attenuation of the panels. Each plan (and each worker) owns its own context. */
typedef struct ft__mp_source {
    const void *arg;                       /* read by create only                             */
    void *(*create)(const void *arg);      /* NULL: out of memory                             */
    void (*destroy)(void *ctx);
    /* 2x2 (or K[0]) of every body into Kb (4 per body) at omega, the loss factor signed by
       sg (theory note, section 7; sg = 0: undamped springs); -1 if a body is singular */
    int (*stiffness)(void *ctx, double omega, double sg, double complex *Kb, size_t nb);
    /* the least attenuation (1/m) of the track's Bloch waves of this family at omega > 0, the
       track meshed up to f_max_hz; NAN where it fails */
    double (*gamma)(void *ctx, double omega, double f_max_hz);
} ft__mp_source;

/* Everything that depends on the ground frequency omega only. */
typedef struct mp_freq {
    double omega;
    double complex n1, n0, a2, a1, a0; /* H = (n1 x + n0) / (a2 x^2 + a1 x + a0), x = k^2     */
    double complex cf;                 /* continuous foundation, N/m^2                         */
    int spectral;                      /* 1: reference poles + explicit harmonics              */
    int nroot;
    double complex beta[2];            /* free-rail wavenumbers, Im < 0                         */
    double complex amp[2];             /* G(x) = sum amp_i e^{-i beta_i |x|}                     */
    double complex alpha[MP_J];        /* reference H_ref = sum alpha_j / (x + rho_j^2)        */
    double bmax;                       /* max |beta_i|                                         */
    double kc;                         /* explicit harmonics up to |k_m| = kc (spectral)       */
} mp_freq;

/* The harmonic windows at one wavenumber k. */
typedef struct mp_kdat {
    double k;
    double complex z;                  /* e^{i k P}                                            */
    long e_lo, e_hi;                   /* E: [e_lo, e_hi] and m = 0                              */
    long w_lo, w_hi;                   /* stored harmonics (E window and explicit window)       */
    int zero_slot;                     /* m = 0 lies outside [w_lo, w_hi]: stored at nw          */
    size_t nw, nE;
    double complex Eroot[MP_J];        /* e^{-i beta P} of the roots or reference poles         */
} mp_kdat;

/* An exact load-point position that lies on a fastener (modulo P). */
typedef struct mp_pair {
    size_t ix;   /* exact position    */
    size_t h;    /* fastener          */
    long base;   /* -1, or the pair of the component xbase[ix] with the same fastener      */
} mp_pair;

/* One (V, f) point of the integrand. */
typedef struct mp_point {
    double V;
    double Om;
    double K_taper;    /* exact components are multiplied by chi beyond |k| = K_taper ... */
    double w_taper;    /* ... over the width w_taper (0: no taper)                          */
} mp_point;

struct ft_moving_periodic_plan {
    ft_cell cell;
    ft_beam_theory beam;
    double EI, kGA, m, rhoI, eta;
    double P;
    int continuous;
    ft_spring fnd;
    size_t nb;
    mp_body *body;
    ft__law_table laws;  /* the supports' fitted Maxwell laws (model/loss_law.h)             */
    size_t nf;
    double *X0;          /* fastener positions (bodies unwrapped), cell coordinates          */
    double *X;           /* X0 - x_start: coordinates of the load's frame at t = 0           */
    size_t *fbody;       /* body of each fastener                                            */
    int *flocal;         /* 0 or 1: which fastener of its body                                 */

    /* request */
    size_t n_speeds, n_freq;
    double *speeds, *freqs;
    double F;
    size_t N, npts, n_exact;
    double *x_exact;     /* load positions, relative to x_start                              */
    double *x_resp;      /* response positions, relative to x_start (x_exact: under the load) */
    double *wtap;        /* taper width of each exact component, 1/m                         */
    unsigned char *free_tail; /* 1: xi = 0, the free rail's tail is not oscillating            */
    long *xbase;         /* -1, or the earlier component with the same load position whose
                            response position lies xshift[i] periods away (eq. 9.4)          */
    long *xshift;
    long xshift_max;     /* max |xshift|                                                      */
    double complex *zpow; /* e^{-i k j P}, j = -xshift_max .. xshift_max (one wavenumber)      */
    double x_start;
    int causal;
    double rtol;
    int keep_history, refine;
    double v_limit;

    /* reference poles */
    double rho[MP_J];
    double vinv[MP_J][MP_J];

    /* Bloch attenuation table: gamma(omega) in 1/m on a log grid */
    size_t n_gam;
    double gam_lw0, gam_dlw;
    double *gam;

    /* workspace */
    double complex *Kb;  /* 4 per body */
    size_t cap_w, cap_E;
    double complex *wN, *wDp, *wH, *wHr; /* per stored harmonic */
    long *Em;
    double complex *G, *Q, *TA, *ME, *cE, *r, *Ab;
    double complex *outk;  /* one integrand vector */
    /* quadrature */
    size_t nc;
    size_t nc_max;       /* largest component count of any integral                         */
    ft__quad_ws qw[2];   /* outer and inner integrals                                        */
    /* exact components on fasteners */
    size_t n_pair;
    mp_pair *pair;
    double dmin;         /* least distance (mod P) of an exact position from a fastener it is
                            not on, m                                                          */
    double complex *xtail, *phi_y, *phi_g;
    size_t *piv;         /* max(nf, cap_E): the row interchanges of the LU factors           */
    double *edges;
    size_t edge_cap;
    size_t n_eval;
    /* the threads of the grid: plans built the same way (whose workspaces they use), worker
     * k > 0 on workers[k - 1]; worker 0 on this plan */
    int n_workers;
    struct ft_moving_periodic_plan **workers;
    /* the support bodies' source (has_src; the one-rail chains otherwise) and its context */
    int has_src;
    ft__mp_source src;
    void *src_ctx;
    void (*progress)(size_t done, size_t total, void *user);
    void *progress_user;
    char errmsg[256];
};

/* The plan of ft_moving_periodic_plan_create with the support bodies' stiffness from src (NULL:
 * the cell's chains; the cell then gives only the rail and the fastener geometry). */
ft_status ft__mp_plan_create(ft_moving_periodic_plan **plan, const ft_cell *cell,
                             const ft_moving_periodic_request *request, const ft__mp_source *src);

/* Record msg as the plan's last error (pl may be NULL); returns st. (periodic_plan.c) */
ft_status ft__mp_fail(ft_moving_periodic_plan *pl, ft_status st, const char *msg);

/* ---- periodic_green.c ------------------------------------------------------------------- */

/* The 2x2 (or 1x1 in K[0]) dynamic stiffness of a support body at its fasteners, springs with
 * the loss factor signed by sg; -1 if singular. */
int ft__mp_body_stiffness(const mp_body *b, double omega, double sg, double complex K[4]);
/* Every elastic body's stiffness into Kb (4 per body), from the source or the chains; -1 if a
 * body is singular. */
int ft__mp_bodies_stiffness(ft_moving_periodic_plan *pl, double omega, double sg,
                            double complex *Kb);
/* Coefficients of H(x) = N(x) / Dp(x), x = k^2, at ground frequency omega (and the continuous
 * foundation's stiffness). */
void ft__mp_coeffs(const ft_moving_periodic_plan *pl, double omega, mp_freq *fr);
/* The reference H_ref of the spectral regime and its explicit-harmonic limit kc. */
void ft__mp_reference(const ft_moving_periodic_plan *pl, mp_freq *fr);
/* Everything at omega: coefficients, roots, regime, the support bodies' stiffness (in
 * pl->Kb); -1 if a support body is singular. */
int ft__mp_freq_setup(ft_moving_periodic_plan *pl, double omega, mp_freq *fr);
/* The free rail (or the continuous track) at the load's own harmonic: the tail integrand. */
double complex ft__mp_htail(const ft_moving_periodic_plan *pl, const mp_point *pt, double k);
/* Least attenuation (1/m) of the track's Bloch waves at |omega|. */
double ft__mp_gamma(const ft_moving_periodic_plan *pl, double omega);
/* The central wavenumber range that needs fine panels. */
double ft__mp_kfine(ft_moving_periodic_plan *pl, double V, double Om);
/* The reference poles rho_j and the inverse of their Vandermonde matrix (plan time). */
void ft__mp_reference_poles(ft_moving_periodic_plan *pl);

/* ---- periodic_lattice.c ----------------------------------------------------------------- */

static inline int ft__mp_inE(const mp_kdat *kd, long m)
{
    return m == 0 || (m >= kd->e_lo && m <= kd->e_hi);
}

/* Index of harmonic m in the stored arrays, or -1. */
static inline long ft__mp_slot(const mp_kdat *kd, long m)
{
    if (m >= kd->w_lo && m <= kd->w_hi)
        return m - kd->w_lo;
    if (m == 0 && kd->zero_slot)
        return (long)kd->nw;
    return -1;
}

/* Set up the harmonic windows at k and fill N, Dp, H (and H_ref) of the stored harmonics. */
ft_status ft__mp_kdat_setup(ft_moving_periodic_plan *pl, const mp_freq *fr, double k,
                            mp_kdat *kd);
/* G''(delta) for any delta (the lattice sum without the harmonics of E). */
double complex ft__mp_gl(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                         const mp_kdat *kd, double delta);
/* G(delta) with every harmonic (E included). */
double complex ft__mp_glfull(const ft_moving_periodic_plan *pl, const mp_freq *fr,
                             const mp_kdat *kd, double delta);

/* ---- periodic_integrand.c --------------------------------------------------------------- */

/* The C-infinity taper: 1 for u <= 0, 0 for u >= 1. */
double ft__mp_chi(double u);
/* out[n + N] = c_{-n}(k), n = -N..N; out[2N + 1 + i] = e^{i k x_i} W(x_i; k) (exact). */
ft_status ft__mp_integrand_at(ft_moving_periodic_plan *pl, const mp_point *pt, double k,
                              double complex *out);
/* Phi~ of every (exact position, fastener) pair at wavenumber q and frequency omega. */
ft_status ft__mp_phi(ft_moving_periodic_plan *pl, double omega, double q, double complex *phi);

/* ---- periodic_eval.c -------------------------------------------------------------------- */

/* sum_n W_n into W[nc] (times F / 2 pi) and the point's quadrature statistics. */
ft_status ft__mp_eval(ft_moving_periodic_plan *pl, double V, double f_hz, double complex *W,
                      ft_moving_periodic_point *info);
/* a(t_j) from the harmonics (hist may be NULL); statistics into info (may be NULL). */
void ft__mp_history(const ft_moving_periodic_plan *pl, const double complex *W,
                    double complex *hist, ft_moving_periodic_point *info);

/* ---- analysis.c -------------------------------------------------------------------------- */

/* The grids of the command line's periodic-track runs (docs/study-format.md, moving_load): n_v
 * speeds from v_min to v_max, and with oscillating the frequencies > 0 of the n_f-point grid
 * f_min .. f_max (*nf of them); *v and *f malloc'd (the caller frees both). */
ft_status ft__mp_grids(double v_min, double v_max, size_t n_v, double f_min, double f_max,
                       size_t n_f, int oscillating, double **v, double **f, size_t *nf);

/* ---- moving_tables.c --------------------------------------------------------------------- */

enum { FT__MP_TABLE_RESPONSE = 0, FT__MP_TABLE_RESONANCES = 1, FT__MP_TABLE_OSCILLATING = 2 };
/* The columns of periodic_response.csv, periodic_resonances.csv, periodic_oscillating.csv;
 * with_pair: the two-rail tables, "pair" first (names, types: 9 entries). */
ft_table_columns ft__mp_table_columns(int table, int with_pair, const char **names,
                                      ft_column_type *types);
/* Their rows from one result (oscillating: the f > 0 grid into resp); res may be NULL; pair:
 * the first column's text (two rails) or NULL. */
ft_status ft__mp_table_rows(const ft_moving_periodic_result *r, const char *pair, int oscillating,
                            ft_table *resp, ft_table *res);

/* ---- periodic_resonances.c -------------------------------------------------------------- */

/* Speed peaks, pinned-pinned speeds and the continuous critical speed into res. */
ft_status ft__mp_resonances(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res);

#endif
