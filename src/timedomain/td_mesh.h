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

/* Everything up to the elements (the plan's f_max, dt, length, nodes, elements, dofs,
 * ordering); FT_OK or the error recorded in the plan. The mesh is freed by ft__td_mesh_free
 * whatever the outcome. */
ft_status ft__td_mesh_build(ft_time_domain_plan *p, td_mesh *m);
void ft__td_mesh_free(td_mesh *m);

/* The matrices, gravity, supports and the static factor of the plan. */
ft_status ft__td_assemble(ft_time_domain_plan *p, const td_mesh *m);

/* The plan's size and one run at every speed of rq, estimated before anything is allocated
 * (ft__estimate: util.h); FT_ERR_INVALID for what the plan would refuse. */
ft_status ft__td_estimate(const ft_cell *cell, const ft_time_domain_request *rq,
                          ft__estimate *e);

#endif
