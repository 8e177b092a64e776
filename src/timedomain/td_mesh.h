/* The finite track of a time-domain plan, built in two steps (not installed;
 * docs/theory-time-domain.md, "The finite track"):
 *
 *   mesh.c      the frequency range, element size and time step; the support bodies of every
 *               cell on the track (the defects applied); the nodes; the degrees of freedom and
 *               their segmented ordering; the elements
 *   assembly.c  the matrices K, M, C (viscous), E (loss stiffness) on one pattern, gravity,
 *               the support records and hanging-sleeper springs, and the static factor */
#ifndef FT_TD_MESH_H
#define FT_TD_MESH_H

#include "timedomain/td_internal.h"
#include "util/util.h"

/* A support body placed on the track. */
/* The body refers to its cell's support (kind, flags, loss law with its fitted branches, read
 * only) instead of copying it: a copy of ft_support per body made a 1.1e6 m track's bodies
 * ~1 GB. Its springs are per body, as a fractured-sleeper defect scales them. */
typedef struct tbody {
    const ft_support *s;        /* the cell's support: p->cell.bodies[i].support          */
    ft_spring pad, ballast, ballast_pitch; /* the support's springs, the defects applied */
    int nf;
    double X[2];        /* fastener positions on the track, m */
    double arm[2];      /* lever arms from the sleeper centre, m */
    double xc;          /* sleeper centre */
    int pitch, hanging, missing;
    double settlement;
    size_t node[2];     /* the fasteners' nodes */
} tbody;

/* What the mesh hands to the assembly. */
typedef struct td_mesh {
    tbody *tb;          /* nb bodies on the track, the defects applied */
    size_t nb;
    long *dw, *dp;      /* per node: the w and psi dofs (-1: w of a rigid support); one block */
    long *dz, *dth;     /* per body: the sleeper heave and pitch dofs (-1: none); one block */
} td_mesh;

/* Wavenumber (1/m) of the lower bending branch of a beam without foundation at omega: the
 * shortest wavelength at that frequency (mesh.c; also the two-rail sleepers' element size). */
double ft__td_bending_wavenumber(const td_beam *b, double omega);

/* The highest frequency of interest of a rail model is far below 1 MHz: a plan asking for more
 * (a wheel of 1e-100 kg, a Hertz constant of 1e70) is refused before its mesh. */
#define FT__TD_MAX_F_MAX_HZ 1e6

/* The automatic highest frequency of interest (docs/theory-time-domain.md, "Frequencies"):
 * 1.5 times the pinned-pinned frequency f_pp, 3 times the wheel on its Hertz spring under its
 * static load, 1.5 times the top speed over the surface's shortest wavelength. */
double ft__td_auto_f_max(const ft_time_domain_vehicle *veh, double g,
                         const ft_time_domain_speeds *speeds, double lambda_min, double f_pp);

/* What follows from the highest frequency of interest f_max, one rule for the one- and two-rail
 * time domains (docs/theory-time-domain.md, "Frequencies", "Ends"): f_max is refused above
 * FT__TD_MAX_F_MAX_HZ (auto_f: it came from ft__td_auto_f_max, whose inputs the message names;
 * n_surfaces: 1 or 2, for that message); layers of abs_len > 0 without a damping get
 * 2 rhoA omega_a, omega_a = 2 pi 0.75 f_max; *h_max is the bending wavelength at f_max over the
 * request's elements per wavelength (default 8); *dt the request's, at most
 * 1 / (MIN_STEPS_PER_PERIOD f_max), else 1 / (20 f_max). FT_OK or FT_ERR_INVALID with the
 * message in err. */
ft_status ft__td_steps(double f_max, int auto_f, int n_surfaces, const td_beam *b,
                       const ft_time_domain_request *rq, double abs_len, double *abs_damp,
                       double *h_max, double *dt, char *err, size_t errlen);

/* The absorbing layers and the result window of a finite track [0, L] of period P, one rule for
 * the one- and two-rail time domains (docs/theory-time-domain.md, "Ends"): layers of the
 * request's length (default min(10 m, 0.15 L)) unless no_absorbing, both fitting on the track;
 * the request's window, else three periods from the support x_first of a cell near the middle
 * (*auto_window 1); the window at least one period inside the layers. FT_OK or FT_ERR_INVALID
 * with the message in err. The results go where e points (a plan's fields). */
typedef struct td_ends {
    double *abs_len, *abs_damp; /* the layers' length (0: none), m, and damping (0: default) */
    double *win0, *win1;        /* the result window, m */
    int *auto_window;           /* may be NULL */
} td_ends;
ft_status ft__td_ends(const ft_time_domain_request *rq, double L, double P, double x_first,
                      const td_ends *e, char *err, size_t errlen);

/* The most nodes of a rail, checked in floating point before anything is allocated: 2e6 nodes
 * need about 3 GB of matrices and factor (the default 120 m track has 1,200). */
#define FT__TD_MAX_NODES 2e6

/* Nodes from key points (n of them, sorted and merged within tol in place, the last set to
 * end): every interval split into equal elements of at most h_max; *node_x malloc'd; *count
 * the number of nodes (in floating point). FT_OK, FT_ERR_INVALID (more than FT__TD_MAX_NODES,
 * nothing allocated) or FT_ERR_NOMEM. */
ft_status ft__td_nodes_from_keys(double *key, size_t n, double tol, double end, double h_max,
                                 double **node_x, size_t *n_nodes, double *count);

/* Everything up to the elements (the plan's f_max, dt, length, nodes, elements, dofs,
 * ordering); FT_OK or the error recorded in the plan. The mesh is freed by ft__td_mesh_free
 * whatever the outcome. */
ft_status ft__td_mesh_build(ft_time_domain_plan *p, td_mesh *m);
void ft__td_mesh_free(td_mesh *m);

/* The matrices, gravity, supports and the static factor of the plan. */
ft_status ft__td_assemble(ft_time_domain_plan *p, const td_mesh *m);

/* The rail elements of p (n_elem, elem, shapes, beam, eta_rail; the absorbing layers of
 * abs_len, abs_damp over length; cell.continuous's foundation) into T and their weight
 * (g rhoA) into f_grav. Nonzero when out of memory. */
int ft__td_assemble_rail(ft_time_domain_plan *p, td_triplets *T);
/* The pattern and values of T (n_dof), the diagonal storage of M and the static factor of p;
 * FT_OK or the error recorded. */
ft_status ft__td_assemble_finish(ft_time_domain_plan *p, const td_triplets *T);

/* The request's checks common to every time-domain plan (vehicle, surface, lengths, steps,
 * window, defects array); FT_OK or FT_ERR_INVALID recorded in p. */
ft_status ft__td_check_request(ft_time_domain_plan *p, const ft_time_domain_request *r);

/* The plan's size and one run at every speed of rq, estimated before anything is allocated
 * (ft__estimate: util.h); FT_ERR_INVALID for what the plan would refuse. */
ft_status ft__td_estimate(const ft_cell *cell, const ft_time_domain_request *rq,
                          ft__estimate *e);

#endif
