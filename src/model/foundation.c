/* The equivalent continuous foundation of a cell (model.h: ft_cell_equivalent_foundation). */
#include "floqtrack/model.h"
#include "model/loss_law.h"
#include "model/model_internal.h"

#include <math.h>

int ft_cell_equivalent_foundation(const ft_cell *cell, ft_spring *foundation)
{
    if (cell->continuous) {
        *foundation = cell->foundation;
        return 0;
    }
    /* the static dynamic stiffness of every elastic support, per metre of track; its phase at
     * omega -> 0 (1e-9 rad/s) gives the loss factor */
    double complex k = 0.0;
    ft__maxwell_fit fit;
    const ft_support *fitted = NULL; /* the support the last Maxwell fit is of */
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support *s = &cell->bodies[i].support;
        if (s->kind == FT_SUPPORT_RIGID)
            continue;
        /* a Maxwell law fitted once for the bodies that share it (a fit that fails: NAN) */
        if (s->loss_law == FT_LOSS_MAXWELL && !(fitted && ft__maxwell_same_law(s, fitted)))
            fitted = ft__maxwell_fit_support(s, &fit, NULL, 0) == FT_OK ? s : NULL;
        const double complex ks = s->loss_law != FT_LOSS_MAXWELL
                                      ? ft__support_point_stiffness(s, NULL, 1e-9)
                                      : (fitted ? ft__support_point_stiffness(s, &fit, 1e-9) : NAN);
        k += (double)cell->bodies[i].n_fasteners * ks;
    }
    k /= cell->period;
    const ft_spring f = {creal(k), creal(k) > 0.0 ? cimag(k) / creal(k) : 0.0, 0.0};
    *foundation = f;
    return 1;
}
