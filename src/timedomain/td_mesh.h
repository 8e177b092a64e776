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
typedef struct tbody {
    ft_support s;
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
