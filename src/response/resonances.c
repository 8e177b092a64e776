/* The resonances of a point receptance (response_internal.h): grid extrema, refined. */
#include <math.h>

#include "response/response_internal.h"
#include "util/extremum.h"

/* The rounding noise of |alpha|: the second differences of |alpha| at 1e-9 relative spacing
 * on the standard track (78, 326, 1086, 2932 Hz) are 0.7 - 4e-14 rms, a noise of 0.3 - 1.6e-14
 * per value; the refinement is told 2e-14. */
#define RECEPTANCE_NOISE 2e-14

static ft_status curve_abs(void *ctx, double f, double *out)
{
    const ft__point_curve *pc = ctx;
    return pc->eval(f, pc->user, out) == 0 ? FT_OK : FT_ERR_NUMERIC;
}

/* The extremum of |alpha| bracketed by the grid points [a, b] around the grid's best point f0
 * (sign +1: maximum, -1: minimum), to 1e-10 relative: Brent's method and the final parabola
 * (util/extremum.h). */
static int refine(const ft__point_curve *pc, double a, double f0, double b, int sign,
                  double *f_best, double *v_best)
{
    const ft__extremum_opts o = {.sign = sign, .rel_tol = 1e-10, .noise = RECEPTANCE_NOISE};
    ft__extremum_result r;
    if (ft__extremum(curve_abs, (void *)pc, a, b, f0, NAN, &o, &r) != FT_OK)
        return -1;
    *f_best = r.x;
    *v_best = r.fx;
    return 0;
}

int ft__point_resonances(const ft__point_curve *pc, ft_position_kind kind, double fpp,
                         ft__resonance_push push, void *user)
{
    int n_peaks = 0;
    for (size_t i = 1; i + 1 < pc->n_freq; i++) {
        const double a0 = pc->grid(i - 1, pc->user);
        const double a1 = pc->grid(i, pc->user);
        const double a2 = pc->grid(i + 1, pc->user);
        const int is_max = a1 > a0 && a1 >= a2, is_min = a1 < a0 && a1 <= a2;
        if (!is_max && !is_min)
            continue;
        const int near_pp = fpp > 0.0 && fabs(pc->f_hz[i] - fpp) < 0.15 * fpp;
        const char *name = NULL;
        if (is_max) {
            if (near_pp && kind == FT_POS_MIDSPAN)
                name = "pinned-pinned-peak";
            else if (kind == FT_POS_SUPPORT && n_peaks == 0)
                name = "full-track";
            else if (kind == FT_POS_SUPPORT && n_peaks == 1)
                name = "rail-on-pad";
            else
                name = "peak";
            n_peaks++;
        } else if (near_pp && kind == FT_POS_SUPPORT) {
            name = "pinned-pinned-dip";
        } else {
            continue;
        }
        double f, v;
        if (refine(pc, pc->f_hz[i - 1], pc->f_hz[i], pc->f_hz[i + 1], is_max ? 1 : -1, &f,
                   &v) != 0)
            return -1;
        if (push(name, f, v, user) != 0)
            return -2;
    }
    return 0;
}
