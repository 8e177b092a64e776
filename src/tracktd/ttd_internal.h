/* Internals of the two-rail time domain (not installed; docs/theory-two-rail-time-domain.md).
 *
 *   sleeper_fe.c  a sleeper type as a super-element: its matrices on the rail dofs of its
 *                 fasteners and its own dofs (rigid body or beam elements, bed, under-sleeper
 *                 pad, crack, pitch), the rows of its responses, its mirror image and the two
 *                 family projections of a symmetric sleeper
 *   mesh.c        the finite track: the sleepers placed (defects applied), the rail nodes, the
 *                 systems' degrees of freedom, elements and orderings
 *   assembly.c    the matrices of each system on the one-rail time domain's sparse storage
 *   plan.c        request checks, the plan, its queries
 *   wheelset.c    the wheelset above the two contacts, the two-wheel Hertz problem
 *   run.c         the systems of one run: the state, forces at a point of a rail, the rail
 *                 deflection there, the sleeper responses
 *   moving.c      the moving wheelset: one speed, every speed on threads
 *   force.c       prescribed forces: fixed or moving, harmonic, static
 *   analysis.c    the study-level analysis and its tables
 *
 * A system is one linear finite track of the one-rail time domain's kind (timedomain/
 * td_internal.h's ft_time_domain_plan with only its matrices, orderings and factor filled in):
 * both rails (coupled), or one rail standing for a family of a symmetric track. The Newmark
 * runs of src/timedomain/newmark.c integrate each system. */
#ifndef FT_TTD_INTERNAL_H
#define FT_TTD_INTERNAL_H

#include <pthread.h>
#include <stddef.h>

#include "floqtrack/track_time_domain.h"
#include "timedomain/td_internal.h"
#include "timedomain/td_run.h"

/* The three forms of a sleeper: both rails, the symmetric family (rails in phase), the
 * antisymmetric family (out of phase). */
enum { TTD_COUPLED = 0, TTD_SYM = 1, TTD_ANTI = 2 };

/* A super-element: n local dofs, the first nk the rail deflections at its fasteners (coupled:
 * rail 0's nf fasteners, then rail 1's; a family: rail 0's), the others its own; dense n x n
 * row-major matrices: stiffness, mass, viscous damping, loss stiffness (eta k); the mass that
 * gravity pulls on each dof (kg: the weight is g times it). */
typedef struct ttd_var {
    int n, nk;
    double *K, *M, *Cv, *Ce;
    double *m;
} ttd_var;

/* A response of the coupled super-element is linear in its state: q = rK u + rM a + (rCv +
 * rCe / omega_ref) v, four rows of n. */
enum { TTD_ROW_K = 0, TTD_ROW_M, TTD_ROW_CV, TTD_ROW_CE, TTD_ROWS };

typedef struct ttd_type {
    ft_track_sleeper sl;        /* the sleeper with its defects (x fields not used)          */
    int nf;                     /* fasteners per seat                                         */
    int cracked;                /* the crack splits it (rotational or shear spring)           */
    ttd_var var[3];             /* TTD_COUPLED, and for a symmetric sleeper the families      */
    int symmetric;
    /* the responses in each form: FT_TTD_N_QUANTITIES x TTD_ROWS x var[form].n; a family's
     * are the coupled rows projected on its basis (the coupled state is T_sym q_sym +
     * T_anti q_anti), so a response is the sum over the systems of row . state */
    double *rows[3];
} ttd_type;

/* Build a type for a sleeper (a copy with its defects) up to f_max_hz (beam element size
 * lambda_b(f_max) / n_per_wavelength of its own section). 0, -1 out of memory. */
int ft__ttd_type_build(ttd_type *t, const ft_track_sleeper *sl, double f_max_hz,
                       int n_per_wavelength);
void ft__ttd_type_free(ttd_type *t);

/* One sleeper on the finite track. */
typedef struct ttd_place {
    long index;                 /* its number (ft_track_defect.sleeper)                       */
    size_t type;
    double xc;                  /* track coordinate of its centre                             */
    double xf[2][2];            /* the fasteners along the track, [rail][fastener]            */
    size_t node[2][2];          /* their rail nodes                                           */
    long dof0[2];               /* its first own dof in each system                            */
} ttd_place;

/* The rail dofs and elements of one rail in one system. */
typedef struct ttd_rail {
    long *dw, *dp;              /* per node: w and psi                                        */
    td_elem *elem;              /* n_elem[rail]; shape: index into the plan's shapes          */
} ttd_rail;

struct ft_track_td_plan {
    ft_track_cell cell;
    ft_track_td_request req;    /* copy; defects, observe and profiles point into the plan    */
    ft_track_defect *defects;
    long *observe_req;
    double *profile[2];
    td_beam beam;
    double eta_rail, g;

    double length;
    size_t n_cells;
    double f_max, dt, h_max;
    double abs_len, abs_damp;
    double win0, win1;
    double x_sep;               /* a section of both rails that no sleeper straddles          */

    /* the rails: rail 0 (and rail 1 when coupled) meshed */
    int n_rails;
    size_t n_nodes[2], n_elem[2];
    double *node_x[2];
    size_t n_shapes;
    td_shape *shapes;
    double element_max;

    size_t n_types;
    ttd_type *types;
    size_t n_place;
    ttd_place *place;

    int split, n_sys;
    ft_time_domain_plan *sys[2];
    ttd_rail rail[2][2];        /* [system][rail]                                             */
    /* [system][rail]: a rail of a system seen as a one-rail plan (its nodes, elements, shapes,
     * beam, layers, gravity; the system's f_grav), for the one-rail time domain's element
     * search, shape functions and rail assembly; owns nothing */
    ft_time_domain_plan view[2][2];

    size_t n_obs, *obs;         /* observed sleepers (indices into place)                     */
    size_t n_win, *win;         /* sleepers centred in the window                              */

    pthread_mutex_t lock;
    int lock_ok;
    char errmsg[256];
};

/* Record an error (thread-safe), in the plan and the thread's channel; returns st. */
ft_status ft__ttd_fail(ft_track_td_plan *p, ft_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* mesh.c: the finite track up to the systems' dofs, elements and orderings. */
ft_status ft__ttd_mesh(ft_track_td_plan *p);
/* assembly.c: every system's matrices, gravity and static factor. */
ft_status ft__ttd_assemble(ft_track_td_plan *p);

/* The global dof of local dof i of a placed sleeper in system k (form TTD_COUPLED, or the
 * family of system k when split). */
long ft__ttd_local_dof(const ft_track_td_plan *p, const ttd_place *s, int k, int i);
/* The form (TTD_*) of system k. */
static inline int ft__ttd_form(const ft_track_td_plan *p, int k)
{
    return p->split ? (k == 0 ? TTD_SYM : TTD_ANTI) : TTD_COUPLED;
}

/* A moving run at V (m/s) fits the plan: at most half an element per step, its start (the
 * run-in before the window, the one-rail rule) outside the absorbing layer; *x0 the start.
 * FT_OK or FT_ERR_INVALID recorded (moving.c). */
ft_status ft__ttd_start_x(ft_track_td_plan *p, double V, double *x0);

/* ---- runs (run.c) --------------------------------------------------------------------------- */

/* A point of a rail in every system: the element's shape functions, dofs and static correction
 * (the rail's own; split: rail 0's for both rails). */
typedef struct ttd_point {
    int rail;
    point_shape ps[2];          /* per system                                                 */
} ttd_point;

/* The systems of one run. */
typedef struct ttd_run {
    ft_track_td_plan *p;
    int n;
    td_run R[2];
    double dt, wref;
    double *loc;                /* scratch: 3 x the largest super-element                     */
} ttd_run;

ft_status ft__ttd_run_init(ttd_run *r, ft_track_td_plan *p, double dt, double wref);
/* Only r's plan, step, omega_ref and scratch (no systems yet); FT_OK or FT_ERR_NOMEM recorded. */
ft_status ft__ttd_run_scratch(ttd_run *r, ft_track_td_plan *p, double dt, double wref);
void ft__ttd_run_free(ttd_run *r);
/* The point at x on a rail (hint: the previous point's, may be NULL). */
void ft__ttd_point(const ft_track_td_plan *p, int rail, double x, const ttd_point *hint,
                   int bubble, ttd_point *pt);
/* Per-system amplitudes of forces (c0 on rail 0, c1 on rail 1) at one x: coupled one system
 * with both; split: the symmetric family (c0 + c1) / 2, the antisymmetric (c0 - c1) / 2. */
void ft__ttd_family_loads(const ft_track_td_plan *p, double c0, double c1, double out[2][2]);
/* Rail deflection of rail `rail` at the point pt in the state vectors u[k] (no static
 * correction). */
double ft__ttd_w(const ttd_run *r, const ttd_point *pt, int rail, double *const *u);
/* Add the response (K_eff^-1) of the force F on rail `rail` at pt to every system's x. */
void ft__ttd_add_force(ttd_run *r, const ttd_point *pt, int rail, double F);
/* The flexibility G[rail_a][rail_b] of K_eff between the rail points pa (of rail_a) and pb: the
 * predictor's response at pb per unit force at pa (no static correction); from the cached
 * unit-load responses. */
double ft__ttd_flex(ttd_run *r, const ttd_point *pa, int ra, const ttd_point *pb, int rb);
/* Static equilibrium under f_grav times `weight` (0 or 1) and point forces F[j] on rail
 * rails[j] at pts[j]; the run's state at rest there. */
ft_status ft__ttd_start(ttd_run *r, double weight, const ttd_point *pts, const int *rails,
                        const double *F, int n);
/* The FT_TTD_N_QUANTITIES responses of a placed sleeper in the current state. */
void ft__ttd_sleeper_eval(ttd_run *r, const ttd_place *s, double *out);
/* Only its ballast force. */
double ft__ttd_sleeper_ballast(ttd_run *r, const ttd_place *s);
/* Every system: predict (x = K_eff^-1 (gravity weight + M p + C q)). */
void ft__ttd_predict(ttd_run *r, int gravity);
/* Every system: advance with the new displacements x. */
void ft__ttd_advance(ttd_run *r);

#endif
