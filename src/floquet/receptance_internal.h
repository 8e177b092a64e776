/* Internals of the receptance plan shared by src/floquet/receptance.c and the localised-mode
 * count of src/floquet/defect_modes.c (not installed). */
#ifndef FT_FLOQUET_RECEPTANCE_INTERNAL_H
#define FT_FLOQUET_RECEPTANCE_INTERNAL_H

#include <complex.h>

#include "floqtrack/receptance.h"
#include "floquet/floquet_internal.h"

struct ft_receptance_plan {
    ft_floquet *reg;        /* the regular cell: Bloch waves, closing impedances, and the
                               load-free cells outside the loaded structure                */
    ft_floquet *seg;        /* the loaded structure: the cell itself, or the defect segment */
    int shared;             /* seg == reg (no defects)                                      */
    double period, x_cut;
    long c_min, n_cells;    /* the segment: cells c_min .. c_min + n_cells - 1              */
    size_t n_load, n_resp;
    int *load_rigid;        /* the load acts on a rigid support: no response               */
    long *resp_cell;        /* 0: inside the loaded structure; k < 0: k-th cell to its left;
                               k > 0: k-th cell to its right                               */
    size_t *resp_node;      /* node in seg (inside) or in reg (outside) where the response's
                               span starts; the response is not a node of the model (a span
                               of a few micrometres would cost accuracy everywhere), it is
                               evaluated from the exact solution inside the span           */
    double *resp_xi;        /* distance from that node, m (0: at the node)                 */
    char errmsg[256];
};


/* The closing impedances of the regular semi-infinite track on both sides, from the Bloch
 * waves of the last condensed regular cell: Z_R = F U^-1, Z_L = G V^-1 (docs/theory-receptance.md).
 * lam: the waves' multipliers per period (decaying to +x); U, V: their cut displacements. */
typedef struct ft__closure {
    double complex lam[2], U[4], V[4], Ui[4], Vi[4], ZL[4], ZR[4];
} ft__closure;

/* Condense the regular cell and (when not shared) the loaded structure at omega; with their
 * `counting` flags set the undamped condensation also counts the negative eigenvalues of K_II. */
ft_status ft__rec_condense(ft_receptance_plan *p, double omega, int undamped);

/* The closure from the regular cell as last condensed (its Bloch waves at omega). */
ft_status ft__rec_closure(ft_receptance_plan *p, double omega, int undamped, ft__closure *cl);

/* The loaded structure closed by the regular track: A = S_seg + diag(Z_L, Z_R), row-major. */
void ft__rec_closed_matrix(const ft_receptance_plan *p, const ft__closure *cl,
                           double complex A[16]);

#endif
