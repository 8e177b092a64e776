/* The equivalent continuous foundation of a cell (model.h: ft_cell_equivalent_foundation). */
#include "floqtrack/model.h"

int ft_cell_equivalent_foundation(const ft_cell *cell, ft_spring *foundation)
{
    if (cell->continuous) {
        *foundation = cell->foundation;
        return 0;
    }
    /* the static dynamic stiffness of every elastic support, per metre of track; its phase at
     * omega -> 0 (1e-9 rad/s) gives the loss factor */
    double complex k = 0.0;
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support *s = &cell->bodies[i].support;
        if (s->kind == FT_SUPPORT_RIGID)
            continue;
        k += (double)cell->bodies[i].n_fasteners * ft_support_point_stiffness(s, 1e-9);
    }
    k /= cell->period;
    const ft_spring f = {creal(k), creal(k) > 0.0 ? cimag(k) / creal(k) : 0.0, 0.0};
    *foundation = f;
    return 1;
}
