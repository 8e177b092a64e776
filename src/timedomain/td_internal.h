/* Internals of the time-domain module (not installed). See docs/theory-time-domain.md. */
#ifndef FT_TD_INTERNAL_H
#define FT_TD_INTERNAL_H

#include <pthread.h>
#include <stddef.h>

#include "floqtrack/time_domain.h"
#include "model/loss_law.h"

/* The per-step kernels are also compiled for x86-64-v3 (AVX2, FMA) and picked at load time
 * where the processor has it (GCC function multi-versioning); elsewhere the plain build. Not
 * under ThreadSanitizer, whose runtime is not ready when the ifunc resolvers run. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) \
    && !defined(__SANITIZE_THREAD__)
#define TD_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define TD_KERNEL
#endif
/* The kernels' declarations: internal, also from the shared library (an ifunc is exported
 * unless its declaration says otherwise). The clones compute the same bits as the plain build:
 * the project compiles with -ffp-contract=off, so x86-64-v3's FMA never fuses a product and a
 * sum, and no option lets the vectoriser reorder a sum. */
#if defined(__GNUC__)
#define TD_INTERNAL __attribute__((visibility("hidden")))
#else
#define TD_INTERNAL
#endif

/* Every run refuses dt > 1 / (MIN_STEPS_PER_PERIOD f_max): the plan's requested step and the
 * step of a prescribed-force run alike. */
#define MIN_STEPS_PER_PERIOD 8
/* The auto run-in (moving.c; the estimate in mesh.c): the wheel starts in static
 * equilibrium, and the start excites the wheel on the track (its P2-like mode, ~50-100 Hz,
 * decays with a time constant of ~45 ms on the standard track): after 0.3 s its trace in the
 * peak forces is below 0.5 % (after 0.05 s it was 10 % at 100 km/h). The two-rail module's
 * run-in (tracktd/moving.c) is this one. */
#define RUN_IN_S 0.3
/* One rail's auto run-in (TD_RUN_IN_S of travel, at least two periods) starts damped
 * (moving.c, "The damped start" in docs/theory-time-domain.md): the loss factors mapped at
 * TD_START_HZ up to TD_START_HEAVY of the run-in, then TD_START_STAGES geometric steps to the
 * run's own mapping, reached at TD_START_END of the run-in. On studies/corrugation.yaml the
 * P2-like mode of the start, lightly damped under the mapping at the corrugation frequency
 * (time constant ~0.1 s at 180 km/h), is gone in 0.15 s closer to a 2.4 s run-in than 0.3 s
 * of the undamped start came. */
#define TD_RUN_IN_S 0.15
#define TD_START_HZ 50.0
#define TD_START_HEAVY 0.25
#define TD_START_END 0.65
#define TD_START_STAGES 20


/* The factor from the unit of a list of speeds to m/s (the analyses' settling and history
 * speeds are in the sweep's unit). */
static inline double ft__td_unit_m_s(const ft_time_domain_speeds *s)
{
    return s->unit == FT_TD_SPEED_KM_H ? 1.0 / 3.6 : 1.0;
}

/* ---- beam elements (element.c) -------------------------------------------------------------
 * A two-node element of length L, dofs (w1, psi1, w2, psi2). Its shape functions are the exact
 * homogeneous static solutions of the beam theory: w cubic, psi quadratic, linked through the
 * shear strain gamma = w' - psi = Q / (kappa G A). phi = 12 EI / (kappa G A L^2) (0 for
 * Euler-Bernoulli and Rayleigh, which gives the Hermite cubics). */
typedef struct td_beam {
    double EI;      /* bending stiffness, N m^2                       */
    double kGA;     /* shear stiffness, N (0: rigid in shear)        */
    double rhoA;    /* mass per metre, kg/m                           */
    double rhoI;    /* rotary inertia per metre, kg m (0: none)       */
} td_beam;

/* The element section of a rail (or of a beam sleeper as ft__sleeper_section gives it): the
 * four properties of ft__rail_props_get that the elements use. */
void ft__td_beam_of(const ft_rail *rail, td_beam *b);

typedef struct td_shape {
    double L;
    double phi;
    double c[16];   /* w(xi) = sum_k xi^k sum_j c[4k + j] u_j, xi = x / L, u = (w1, psi1, w2, psi2) */
} td_shape;

void ft__td_shape_init(td_shape *s, const td_beam *b, double L);
/* Deflection and rotation shape functions at xi in [0, 1]. */
void ft__td_shape_eval(const td_shape *s, double xi, double Nw[4], double Npsi[4]);
/* Element stiffness and consistent mass (row-major 4x4). */
void ft__td_element_matrices(const td_shape *s, const td_beam *b, double K[16], double M[16]);
/* int_0^L f(x) Nw^T Nw dx with f(x) = f0 + f1 x + f2 x^2 (foundation, dampers); and
 * int_0^L Nw dx. */
void ft__td_element_winkler(const td_shape *s, double f0, double f1, double f2, double Kf[16]);
void ft__td_element_load(const td_shape *s, double q[4]);
/* Clamped-clamped static Green's function of an element: deflection at xi_r of the element with
 * both ends fixed under a unit force at xi_f (the static correction of a load inside an
 * element; exact for all three theories). */
double ft__td_bubble(const td_beam *b, double L, double xi_f, double xi_r);

/* ---- sparse matrices and the Cholesky factor (sparse.c) ---------------------------------- */

/* Symmetric matrices on one pattern, full storage in compressed rows (= columns). */
typedef struct td_pattern {
    size_t n;
    size_t nnz;
    size_t *rp;     /* n + 1 */
    int *ci;        /* nnz, sorted within a row */
    size_t *diag;   /* n: position of (i, i)   */
} td_pattern;

typedef struct td_triplets {
    size_t n, cap;
    int *r, *c;
    double *v;      /* 4 values per entry: K, M, C (viscous), E (loss stiffness eta k) */
} td_triplets;

int ft__td_triplets_add(td_triplets *t, long r, long c, double k, double m, double cv, double ce);
void ft__td_triplets_free(td_triplets *t);
/* Build the pattern and the four value arrays (each nnz long, allocated). */
int ft__td_pattern_build(td_pattern *p, size_t n, const td_triplets *t, double *vals[4]);
void ft__td_pattern_free(td_pattern *p);

/* The ordering handed to CHOLMOD: the dofs are numbered along the track (banded); the track is
 * cut into n_seg segments at separator nodes, each segment's interior dofs in natural order,
 * the separators last. Eliminating the segments is then independent, and the triangular solves
 * interleave the segments so that their dependency chains overlap in the processor. */
typedef struct td_ordering {
    size_t n;
    int *perm;          /* perm[k] = original dof at position k */
    size_t n_seg;
    size_t *seg;        /* n_seg + 1 boundaries in permuted positions; seg[n_seg] = n_int */
} td_ordering;

/* L L^T = P A P^T by CHOLMOD (simplicial, the given ordering), copied into band storage per
 * segment (the interior of a segment is banded in natural order) plus dense separator slots,
 * so that the solves are allocation-free, thread-safe and interleave the segments. */
typedef struct td_factor {
    size_t n, n_seg, n_int, maxlen;
    size_t bw;          /* half bandwidth of the segment interiors                     */
    size_t nsx;         /* separator slots per segment                                 */
    const int *perm;    /* borrowed from the ordering */
    const size_t *seg;
    double *band;       /* n_int x (bw + 1): [0] = 1 / L_jj, [d] = L(j + d, j)            */
    double *sepv;       /* n_int x nsx: L(separator row of slot t, j)                  */
    int *sepr;          /* n_seg x nsx: separator row (local) of each slot (0 if unused)  */
    size_t *slo, *shi;  /* n_seg x nsx: columns [slo, shi) where a slot is nonzero        */
    int *Sp, *Si;       /* the separator block [n_int, n): CSC, local rows, diagonal first */
    double *Sx, *Sdinv;
    size_t work_len;    /* doubles of work a solve needs */
    size_t n_runs;      /* the permutation as runs of consecutive dofs: */
    size_t *runs;       /* (position, dof, length) triples                               */
} td_factor;

/* Factor A given by its full pattern and values; returns FT_OK, FT_ERR_NUMERIC (not positive
 * definite) or FT_ERR_NOMEM. The ordering must outlive the factor. */
ft_status ft__td_factor_build(td_factor *f, const td_pattern *p, const double *vals,
                          const td_ordering *ord);
/* x = A^-1 b in place; work holds f->work_len doubles. */
TD_INTERNAL void ft__td_factor_solve(const td_factor *f, double *x, double *work);
void ft__td_factor_free(td_factor *f);

/* Diagonal storage of the mass and damping matrices for the per-step product M p + C q
 * (vectorisable); entries beyond the stored band are kept in compressed rows. */
typedef struct td_dia {
    size_t n;
    int bw;             /* diagonals -bw..bw */
    size_t nx;          /* entries outside the band */
    int *xr, *xc;
    size_t *xq;         /* their positions in the pattern */
} td_dia;

int ft__td_dia_build(td_dia *d, const td_pattern *p);
/* The diagonals of a matrix on the pattern: (2 bw + 1) x n, zero outside; NULL on failure. */
double *ft__td_dia_values(const td_dia *d, const td_pattern *p, const double *vals);
void ft__td_dia_free(td_dia *d);

/* ---- rail surface (surface.c) --------------------------------------------------------------- */
/* r(x) with a search hint for measured profiles (monotone queries are O(1)). */
double ft__td_surface_height(const ft_time_domain_surface *s, double x, size_t *hint);
/* The shortest wavelength the surface contains (m), INFINITY for a smooth rail. */
double ft__td_surface_shortest_wavelength(const ft_time_domain_surface *s);

/* ---- the plan (plan.c, mesh.c, assembly.c) ----------------------------------------------- */

typedef struct td_elem {
    double x0;          /* left node position */
    long dof[4];        /* global dofs (w1, psi1, w2, psi2); -1: eliminated (rigid support) */
    size_t shape;       /* index into plan->shapes */
} td_elem;

/* A hanging sleeper: its ballast spring (heave) acts only in compression beyond the gap. */
/* A two-fastener sleeper hangs on two such springs, k_b / 2 each at the lever arms +-e with
 * e = sqrt(k_pitch / k_b): in full contact they are exactly its heave and pitch springs (the
 * pitch damping is the heave damping scaled by e^2, as in the model). The spring's compression
 * is s = u[dof] + arm u[dof2]. */
typedef struct td_hang {
    long dof;           /* sleeper heave dof */
    long dof2;          /* sleeper pitch dof, -1: none (single-fastener sleeper) */
    double arm;         /* m, lever arm of the spring on the pitch dof (0 without)    */
    double k;           /* ballast stiffness, N/m */
    double c_visc;      /* ballast damping, N s/m */
    double k_loss;      /* eta k (mapped to eta k / omega_ref) */
    double settlement;  /* m */
    double x;           /* sleeper centre */
} td_hang;

/* A support body of the track (not missing), sorted along the track: where its sleeper-ballast
 * force is read during a run (ft_time_domain_run_ballast). */
typedef struct td_sup {
    double x;           /* centre */
    long dof;           /* sleeper heave dof; -1: no ballast spring (rigid, pad only, cell-hanging) */
    long hang;          /* index into plan->hang, -1: a linear ballast spring */
    long hang2;         /* the second spring of a hanging two-fastener sleeper, -1: none */
    double k;           /* ballast stiffness, N/m */
    double c_visc;      /* ballast damping, N s/m */
    double k_loss;      /* eta k (mapped to eta k / omega_ref) */
    long mx;            /* its ballast's Maxwell branches: index into plan->mx, -1: none */
} td_sup;

/* A spring with a Maxwell loss law (maxwell.c): its coordinate d = sum_r cf_r u[dof_r]
 * (dof -1: none) and its branches k_j (N/m), tau_j (s). */
typedef struct td_mx {
    long dof[3];
    double cf[3];
    int nt;
    double k[FT_MAXWELL_MAX_TERMS], tau[FT_MAXWELL_MAX_TERMS];
} td_mx;

struct ft_time_domain_plan {
    ft_cell cell;
    ft_time_domain_request req;     /* copy; defects and profile point into the plan */
    ft_time_domain_defect *defects;
    double *profile;                /* 2 n: x then z */
    td_beam beam;
    double eta_rail;
    double g;

    double length;
    size_t n_cells, n_supports;
    size_t n_nodes;
    double *node_x;
    size_t n_elem;
    td_elem *elem;
    size_t n_shapes;
    td_shape *shapes;
    double element_max;
    size_t n_dof;

    size_t n_hang;
    td_hang *hang;
    td_sup *sup;                    /* n_supports, sorted by x */
    size_t n_mx, cap_mx;            /* the springs with a Maxwell loss law (maxwell.c) */
    td_mx *mx;
    ft__law_table laws;             /* the cell's fitted Maxwell laws (model/loss_law.h) */

    td_pattern pat;
    td_ordering ord;
    td_dia dia;
    double *Md;                     /* M in diagonal storage: (2 bw + 1) x n */
    double *K, *M, *Cv, *Ce;        /* nnz each */
    double *f_grav;                 /* n_dof */
    td_factor Kst;                  /* static stiffness */

    double f_max, dt;               /* moving runs */
    double abs_len, abs_damp;
    double win0, win1;              /* result window (auto or requested) */
    int auto_window;

    /* track_length 0 in the request: the length chosen from the decay (autolength.c) */
    int auto_length;
    size_t n_decay;
    double decay_df;                /* Hz between the samples of decay_db               */
    double *decay_db;               /* n_decay: least decay (dB/m) up to (k + 1) decay_df */
    /* the start rule (start.c): the wheel's mode on the track above a support and at
     * mid-span, its decay rate with the dashpots alone and the loss factors' share of it with
     * them mapped at the mode; start_why: why no speed starts damped (NULL: per speed) */
    double start_hz[2];             /* Hz, 0: unknown                                    */
    double start_sv[2], start_se[2]; /* 1/s                                              */
    const char *start_why;
    char start_err[192];
    int prerun_ok;                  /* a track from the decay or a speed's own: its run-in
                                       may run on a short track (prerun.c)               */
    double x_shift;                 /* a speed's own track: its x + x_shift is the track
                                       coordinate of the plan it was made for (moving.c) */

    pthread_mutex_t lock;
    int lock_ok;
    char errmsg[256];
};

/* Record an error (thread-safe) and return st. */
ft_status ft__td_fail(ft_time_domain_plan *p, ft_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The interval of a strictly increasing array x[0 .. n-1] (n >= 2) that holds v, by bisection:
 * the lo with x[lo] <= v < x[lo + 1] (0 for v < x[1], n - 2 for v >= x[n - 2]). */
static inline size_t ft__td_bracket(const double *x, size_t n, double v)
{
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        const size_t mid = lo + (hi - lo) / 2;
        if (x[mid] <= v)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* The compression coordinate of a hanging-sleeper spring in a state vector v. */
static inline double ft__td_hang_coord(const td_hang *h, const double *v)
{
    return v[h->dof] + (h->dof2 >= 0 ? h->arm * v[h->dof2] : 0.0);
}

/* The unit load of a hanging-sleeper spring added to y (its generalised force direction). */
static inline void ft__td_hang_load(const td_hang *h, double *y, double f)
{
    y[h->dof] += f;
    if (h->dof2 >= 0)
        y[h->dof2] += f * h->arm;
}

/* A moving run at V (m/s) fits the plan: the wheel crosses at most half an element per step
 * and starts (run-in before the result window) outside the absorbing layer; *x0 receives the
 * start. FT_OK or FT_ERR_INVALID with the message recorded (moving.c). */
ft_status ft__td_check_speed(ft_time_domain_plan *p, double V, double *x0);

/* ---- the track length from the decay (autolength.c) --------------------------------------- */

/* The decay table of p (the least attenuated Bloch wave of cell up to the highest frequency
 * any speed of rq excites); FT_OK or the error recorded in p. */
ft_status ft__td_auto_decay(ft_time_domain_plan *p, const ft_cell *cell,
                            const ft_time_domain_request *rq);
/* The track a moving run at V needs (whole cells of p->cell, from p's decay table). */
double ft__td_auto_length(const ft_time_domain_plan *p, const ft_time_domain_request *rq,
                          double V);
/* The wheel's mode on the track and its decay rates (p->start_*; start_hz left 0 and
 * start_why set when the receptance fails or with a requested run-in). */
void ft__td_start_mode(ft_time_domain_plan *p, const ft_cell *cell, const ft_time_domain_request *rq);
/* Whether a moving run at V starts damped with the short run-in (moving.c) into *damped,
 * and why (a static string or the plan's; summary.start_rule). */
const char *ft__td_start_rule(const ft_time_domain_plan *p, const ft_time_domain_request *rq,
                              double V, int *damped);
/* 1 if a moving run at V starts damped with the short run-in (moving.c): the auto run-in, no
 * harmonic of the sleeper passing near the wheel's mode on the track, and a ring no larger
 * than the undamped RUN_IN_S would leave. */
int ft__td_start_damped(const ft_time_domain_plan *p, const ft_time_domain_request *rq, double V);
/* The run-in before the window at V (m): the request's, or the auto one. */
double ft__td_run_in(const ft_time_domain_plan *p, const ft_time_domain_request *rq, double V);
/* The decay table and the longest track of every speed of rq into *L. */
ft_status ft__td_auto_track_length(ft_time_domain_plan *p, const ft_cell *cell,
                                   const ft_time_domain_request *rq, double *L);

/* ---- the run-in on a short track (prerun.c) ------------------------------------------------
 * The run-in on a short track (docs/theory-time-domain.md, "The run-in on a short track").
 * ft__td_prerun_geometry: where a run from x0 over run_in (m) at V, its damped start's schedule
 * ending at t_sched s, on an own track of L_own m (period P, step dt) runs its first *steps steps
 * on a track of *L_short m whose coordinates are the own track's less *shift (whole periods): 1,
 * else 0 (no short track). Arithmetic only: the estimate (mesh.c) uses it too.
 * ft__td_prerun_applies: 1 if a run at V of a plan of rq on cell may run its run-in on a short
 * track, 0 if it keeps its whole run-in on its own track: the rule of ft__td_prerun_create, which
 * the estimate (mesh.c) applies too. decay_track: the plan's track is from the decay or a speed's
 * own (plan.prerun_ok); ballast_peaks: the run records the peak ballast forces of the plan's
 * supports (ft_time_domain_run_ballast), which live on the plan's track. Not the geometry
 * (ft__td_prerun_geometry) nor whether the two meshes match (ft__td_prerun_create). */
int ft__td_prerun_applies(const ft_cell *cell, const ft_time_domain_request *rq,
                          int decay_track, int ballast_peaks, double V);
int ft__td_prerun_geometry(double P, double x0, double run_in, double V, double dt,
                           double t_sched, double L_own, double *shift, double *L_short,
                           size_t *steps);

/* ---- the Maxwell loss law (maxwell.c) --------------------------------------------------- */

/* Record the branches of the spring `which` of support s (a body's support in p->cell; k its
 * stiffness, on the coordinate sum cf_r u[dof_r]) if its law is Maxwell, with the fit of
 * p->laws. Nonzero when out of memory. */
int ft__td_mx_add(ft_time_domain_plan *p, const ft_support *s, int which, const long dof[3],
                  const double cf[3], double k);

/* The element containing x (the last one for x = length) and the local coordinate. */
size_t ft__td_find_element(const ft_time_domain_plan *p, double x, size_t hint, double *xi);

#endif
