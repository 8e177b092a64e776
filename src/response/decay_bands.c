/* The EN 15461 track decay rate in one-third octave bands (receptance.h: ft_en15461_bands). */
#include <math.h>
#include <stdlib.h>

#include "floqtrack/receptance.h"
#include "util/error.h"

ft_status ft_en15461_bands(const ft_cell *cell, double tdr_load_offset, const double *fc,
                           size_t n, double f_max_hz, double *db_per_m)
{
    const double *spacings;
    const size_t np = ft_en15461_positions(&spacings);
    double x[64], acc[64];
    double complex alpha[64];
    double f_top = 0.0;
    for (size_t b = 0; b < n; b++) {
        if (!(fc[b] > 0.0) || !isfinite(fc[b]))
            return ft__fail(FT_ERR_INVALID, "decay rate: band centre %g Hz is not a positive "
                            "frequency", fc[b]);
        f_top = fmax(f_top, fc[b] * pow(10.0, 0.05));
    }
    if (np > 64)
        return ft__fail(FT_ERR_INVALID, "decay rate: too many measurement positions");
    /* the positions in sleeper spacings (period / bodies) from the excitation point */
    const double d = cell->continuous || cell->n_bodies == 0 ? cell->period
                                                             : cell->period / (double)cell->n_bodies;
    const ft_position mid = {FT_POS_MIDSPAN, 0.0}, off = {FT_POS_OFFSET, tdr_load_offset};
    const double x0 = ft_position_x(cell, tdr_load_offset < 0.0 ? &mid : &off);
    for (size_t i = 0; i < np; i++)
        x[i] = x0 + spacings[i] * d;
    ft_receptance_plan *plan = NULL;
    ft_status st = ft_receptance_plan_create(&plan, cell, &x0, 1, x, np,
                                             f_max_hz > 0.0 ? f_max_hz : f_top);
    if (st != FT_OK) {
        ft__fail(st, "decay rate: %s", ft_receptance_errmsg(plan));
        ft_receptance_plan_destroy(plan);
        return st;
    }
    /* the band value averages |A_n|^2 over 32 frequencies evenly spread in the band (the
     * energy average a band filter gives a flat-spectrum excitation) */
    enum { NSUB = 32 };
    for (size_t b = 0; b < n && st == FT_OK; b++) {
        const double lo = fc[b] * pow(10.0, -0.05), hi = fc[b] * pow(10.0, 0.05);
        for (size_t i = 0; i < np; i++)
            acc[i] = 0.0;
        for (int s = 0; s < NSUB && st == FT_OK; s++) {
            const double f = lo + (hi - lo) * (s + 0.5) / NSUB;
            st = ft_receptance_eval(plan, 2.0 * M_PI * f, 0, alpha);
            for (size_t i = 0; st == FT_OK && i < np; i++)
                acc[i] += creal(alpha[i]) * creal(alpha[i]) + cimag(alpha[i]) * cimag(alpha[i]);
        }
        if (st == FT_OK)
            db_per_m[b] = ft_en15461_decay(x, acc, np);
        else
            ft__fail(st, "decay rate: %s", ft_receptance_errmsg(plan));
    }
    ft_receptance_plan_destroy(plan);
    return st;
}
