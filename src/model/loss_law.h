/* The fitted Maxwell loss laws of a cell's supports (loss_law.c; docs/theory-bands.md, "The
 * causal loss law"): internal. The public ft_support carries the law, its band and its number
 * of branches only; the branches (relaxation times and weights) are fitted when an analysis
 * makes its plan, into a table per cell that the plan owns: the cell solver (ft_floquet), the
 * periodic moving load and the time domain each read their own. The fit is deterministic, so
 * every plan of the same cell gets the same branches, bit for bit. */
#ifndef FT_MODEL_LOSS_LAW_H
#define FT_MODEL_LOSS_LAW_H

#include <complex.h>
#include <stddef.h>

#include "floqtrack/model.h"

/* The springs of a support chain. */
typedef enum ft_support_spring {
    FT_SPRING_PAD = 0,
    FT_SPRING_BALLAST = 1,
    FT_SPRING_BALLAST_PITCH = 2
} ft_support_spring;

/* The branches of one support's Maxwell law: k*(omega) = k (1 + sum_j x_j i omega tau_j /
 * (1 + i omega tau_j)) for each spring, x of the pad [0] and of the ballast [1] (its pitch
 * spring shares the ballast's loss factor and so its weights). */
typedef struct ft__maxwell_fit {
    int n;                                   /* branches, 1 .. FT_MAXWELL_MAX_TERMS       */
    double tau[FT_MAXWELL_MAX_TERMS];        /* relaxation times tau_j, s                 */
    double x[2][FT_MAXWELL_MAX_TERMS];       /* branch stiffnesses k_j / k, >= 0          */
} ft__maxwell_fit;

/* Fit the branches of a support with loss_law FT_LOSS_MAXWELL. FT_ERR_INVALID with a message
 * in err for a band or count out of range, a negative loss factor or a failed fit. */
ft_status ft__maxwell_fit_support(const ft_support *s, ft__maxwell_fit *fit, char *err,
                                  size_t errlen);

/* Two supports' Maxwell laws fit to the same branches (the same band, count and loss
 * factors). */
int ft__maxwell_same_law(const ft_support *a, const ft_support *b);

/* The longest relaxation time of a support's Maxwell law (s; 0 for the constant law), from
 * its band and count alone (the relaxation times do not depend on the fit's weights). */
double ft__maxwell_longest_tau(const ft_support *s);

/* K(omega) of one spring of support s: with its Maxwell branches if fit is not NULL (the
 * support's law is Maxwell), else k (1 + i eta) + i omega c; undamped: the stiffness k, the
 * static stiffness of either law. */
double complex ft__support_spring(const ft_support *s, const ft__maxwell_fit *fit,
                                  ft_support_spring which, double omega, int undamped);

/* A support of the cell carries the Maxwell law: what the plans without a Maxwell branch of
 * their own (the continuous moving load's smeared foundation, the time domain's damped start)
 * ask before they trust a loss factor alone. */
int ft__cell_has_maxwell(const ft_cell *cell);

/* The fits of a cell's supports: one per distinct law (supports of the same band, count and
 * loss factors share it), and for each body the index of its fit. Nothing is allocated for a
 * cell without a Maxwell law. */
typedef struct ft__law_table {
    size_t n_fits;
    ft__maxwell_fit *fits;
    size_t *of_body;           /* n_bodies entries, SIZE_MAX for the constant law; NULL: none */
} ft__law_table;

/* Fit the laws of every body of the cell. FT_ERR_NOMEM or FT_ERR_INVALID (the body and the
 * reason left by ft__fail), t empty. */
ft_status ft__law_table_build(ft__law_table *t, const ft_cell *cell);
/* The fit of body i, NULL for the constant law. */
const ft__maxwell_fit *ft__law_of(const ft__law_table *t, size_t body);
void ft__law_table_free(ft__law_table *t);

#endif
