/* Internals of the time-domain runs (not installed; docs/theory-time-domain.md, "Integration"
 * and "Contact"):
 *
 *   newmark.c  the state of one run: K + a0 M + a1 C factored once, the Newmark average
 *              acceleration step (predict, advance), cached unit-load responses, the shape
 *              functions under a point, the start at rest
 *   contact.c  Hertz contact and the unilateral ballast of hanging sleepers: the coupled
 *              contact problem of a step, and the static equilibrium (active set)
 *   vehicle.c  the wheel (and body) above the contact
 *   moving.c   the moving wheel: one speed, every speed on threads
 *   force.c    prescribed forces: a fixed or moving force history, the stationary harmonic
 *              force, the static load */
#ifndef FT_TD_RUN_H
#define FT_TD_RUN_H

#include "timedomain/td_internal.h"

#define N_COLS 8              /* cached unit-load responses (element dofs under the wheel) */

typedef struct td_col {
    long dof;
    double *x;
    size_t lo, hi;
    unsigned long stamp;
} td_col;

typedef struct td_run {
    const ft_time_domain_plan *p;
    size_t n;
    double dt, a0, a1, a2, wref;
    double *C;              /* Cv + Ce / wref */
    double *Cd;             /* C in diagonal storage */
    td_factor F;
    double *mem;            /* the state vectors below, one allocation */
    double *u, *pp, *qq, *x, *zero, *work;
    td_col cols[N_COLS];
    unsigned long clock;
    double *Y;              /* n_hang columns K_eff^-1 e_j */
    size_t *Ylo, *Yhi;
    /* per-step contact data of the hanging sleepers */
    double *hG, *hzA, *hcw, *hs, *hoff, *hF;
    /* the Maxwell branches (maxwell.c; NULL without): forces f, the recursion's a and b per
     * branch, the springs' coordinates d^n, the right-hand side with the history forces */
    double *mxf, *mxa, *mxb, *mxd, *mxrhs;
} td_run;

/* Shape functions of the element under x, with the dofs. */
typedef struct point_shape {
    size_t e;
    double xi;
    double N[4];
    const long *dof;
    double bubble;
} point_shape;

/* The processor's denormal mode, saved by ft__td_fpu_enter (newmark.c). */
typedef struct fpu_state {
    unsigned int csr;
} fpu_state;

/* ---- newmark.c --------------------------------------------------------------------------- */

/* Flush-to-zero and denormals-are-zero on for this thread (see newmark.c), and back. */
void ft__td_fpu_enter(fpu_state *s);
void ft__td_fpu_leave(const fpu_state *s);

/* Factor K + a0 M + a1 C for the step dt and the loss-factor mapping omega_ref = wref. */
ft_status ft__td_run_init(td_run *R, ft_time_domain_plan *p, double dt, double wref);
void ft__td_run_free(td_run *R);
/* Switch the damping mapping to wref: C, the factor and what depends on it (state kept). */
ft_status ft__td_run_set_damping(td_run *R, ft_time_domain_plan *p, double wref);
/* The unit-load response K_eff^-1 e_dof, cached (the dofs in keep stay cached). */
const td_col *ft__td_get_col(td_run *R, long dof, const long keep[4]);
/* x = K_eff^-1 (f + M p + C q), f may be NULL. */
TD_INTERNAL void ft__td_predict(td_run *R, const double *f);
/* The Newmark update with the new displacements R->x. */
TD_INTERNAL void ft__td_advance(td_run *R);

/* The velocity of dof i in the current state. */
static inline double ft__td_velocity(const td_run *R, long i)
{
    return R->qq[i] - R->a1 * R->u[i];
}

/* The shape functions at x (search from the element hint; bubble: the static correction). */
void ft__td_shape_at(const ft_time_domain_plan *p, double x, size_t hint, int bubble,
                     point_shape *ps);
/* The rail deflection at the point of ps in the state vector u. */
double ft__td_interp(const point_shape *ps, const double *u);
/* Add the response to the force F at the point ps to R->x. */
void ft__td_add_point_force(td_run *R, const point_shape *ps, double F);
/* At rest in the static equilibrium under the loads f (NULL: none) and the point force F at
 * ps. */
ft_status ft__td_start_at_rest(ft_time_domain_plan *p, td_run *R, const double *f,
                               const point_shape *ps, double F);

/* ---- maxwell.c --------------------------------------------------------------------------- */

/* The branches' stiffness added to the effective matrix Ke (on the plan's pattern) and their
 * state allocated; nonzero when out of memory. Nothing without Maxwell springs. */
int ft__td_mx_run_init(td_run *R, double *Ke);
/* At rest: the branches relaxed, the coordinates of R->u. */
void ft__td_mx_start(td_run *R);
/* The step's right-hand side: f (may be NULL) plus the branches' history forces; f itself
 * without Maxwell springs. */
const double *ft__td_mx_force(td_run *R, const double *f);
/* After the update (the new displacements in R->u): the branch forces of the step. */
void ft__td_mx_update(td_run *R);
/* The sleeper-ballast force of a support with a linear ballast spring (sp->dof >= 0, not
 * hanging) in the current state: k z + (c + eta k / omega_ref) z' and, with a Maxwell law, the
 * forces of its branches (at_rest: the static state, k z, the branches relaxed). */
double ft__td_ballast_force(const td_run *R, const td_sup *sp, int at_rest);
void ft__td_mx_run_free(td_run *R);

/* ---- vehicle.c --------------------------------------------------------------------------- */

typedef struct vehicle_state {
    int two;                /* with a body */
    double z[2], vz[2], az[2];
    double Ke[4], Kinv[4];  /* effective 2x2 and its inverse */
    double Mv[2], kv, cv, g;
} vehicle_state;

/* The default omega_ref of a moving run at V: the excitation frequency of a periodic rail
 * surface, else 100 Hz (within 20 Hz .. f_max). */
double ft__td_auto_omega_ref(const ft_time_domain_plan *p, double V);
/* At rest at the wheel displacement zw0 (the body on its statically loaded suspension). */
void ft__td_vehicle_init(vehicle_state *vs, const ft_time_domain_vehicle *veh, const td_run *R,
                         double g, double zw0);
/* Predictor: displacements without contact force zA, and h = the wheel's flexibility. */
void ft__td_vehicle_predict(const vehicle_state *vs, const td_run *R, double zA[2], double *h);
/* The Newmark update under the contact force P. */
void ft__td_vehicle_advance(vehicle_state *vs, const td_run *R, const double zA[2], double P);

/* ---- contact.c --------------------------------------------------------------------------- */

/* Hertz: the force P = C_H delta^1.5 with delta = d0 - phi P (0 when d0 <= 0), solved
 * exactly. */
double ft__td_hertz_solve(double d0, double phi, double CH);

/* The coupled contact problem of one step: the wheel (wheel != 0; Hertz with the approach d0,
 * flexibility phi, constant CH) and the hanging sleepers; P the wheel force. Nonzero if the
 * iteration did not converge. */
int ft__td_contact_solve(td_run *R, int wheel, double d0, double phi, double CH, double *P);
/* The Kelvin parameters of the hanging sleepers for this step (before the update). */
void ft__td_hang_params(td_run *R);
/* The hanging sleepers' forces of the last contact solve applied to R->x. */
void ft__td_hang_apply(td_run *R);
/* The hanging sleepers' contact of a step without a wheel, solved and applied to R->x. */
int ft__td_ballast_contact(td_run *R);
/* u = K^-1 rhs with the hanging sleepers' unilateral ballast; rhs is overwritten by u. */
ft_status ft__td_static_solve(ft_time_domain_plan *p, double *rhs, double *work);

/* ---- force.c ---------------------------------------------------------------------------- */

/* The steady state of a stationary harmonic force A sin(2 pi f t), switched on smoothly over 8
 * periods, spp steps a period: the response's Fourier coefficient over windows of 8 periods
 * until two windows agree within tol, at most tmax seconds (docs/theory-time-domain.md,
 * "Cross-checks"). step: one step under the force F (nonzero: failed); response: the response
 * after it. */
typedef struct td_harmonic_loop {
    double f, A, tol, tmax, wref;
    int spp;
    int (*step)(void *ctx, double F);
    double (*response)(void *ctx, double F);
    void *ctx;
} td_harmonic_loop;

/* The loop's parameters with their defaults (steps 64 a period, at least 16, amplitude 1 N,
 * omega_ref = 2 pi f, tolerance 1e-4, max(2 s, 400 periods)); FT_ERR_INVALID recorded in p. */
ft_status ft__td_harmonic_setup(ft_time_domain_plan *p, double f, int steps_per_period,
                                double amplitude, double omega_ref, double tolerance,
                                double max_time, td_harmonic_loop *h);
/* Run it into res: FT_OK, FT_ERR_NOMEM, or FT_ERR_NUMERIC when a step failed. */
ft_status ft__td_harmonic_loop(const td_harmonic_loop *h, ft_time_domain_harmonic_result *res);

/* ---- prerun.c ---------------------------------------------------------------------------- */
typedef struct td_prerun {
    ft_time_domain_plan *c;  /* the short track; NULL: none */
    double shift;            /* m: the run's track coordinate is c's plus shift */
    size_t steps;            /* the run's first steps run on c */
    size_t n_map;            /* c's dofs between its layers, their dofs on the run's track and */
    long *from, *to;         /* the weights of the moved state (one allocation)               */
    double *w;
} td_prerun;
/* The short track of a moving run at V from x0 on p (its damped start's schedule ending at
 * t_sched s; ballast_peaks: the run records the peak ballast forces), pr->c NULL where none is
 * used (where ft__td_prerun_applies says no: V = 0, a requested run-in or window, defects,
 * hanging sleepers, Maxwell springs, no layers, the peak ballast forces; a short own track;
 * meshes that do not match); FT_OK or FT_ERR_NOMEM recorded in p. */
ft_status ft__td_prerun_create(td_prerun *pr, ft_time_domain_plan *p, double V, double x0,
                               double t_sched, int ballast_peaks);
void ft__td_prerun_free(td_prerun *pr);
/* The state X (u, p, q) of the short track's run moved onto Rp, which holds the run's track
 * in static equilibrium under the wheel; Sc holds the short track's static equilibrium under
 * the wheel at the same place: Rp += w (X - Sc) over the mapped dofs. */
void ft__td_prerun_move(const td_prerun *pr, const double *const X[3], const td_run *Sc,
                        td_run *Rp);
#endif
