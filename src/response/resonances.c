/* The resonances of a point receptance (response_internal.h): grid extrema, refined. */
#include <math.h>

#include "response/response_internal.h"

/* Golden-section refinement of an extremum of |alpha| bracketed by the grid points [a, b]
 * around the grid's best point f0 (sign +1: maximum, -1: minimum) to a relative 1e-10. (The
 * golden section does not use f0; a search that starts from the best point can.) */
static int refine(const ft__point_curve *pc, double a, double f0, double b, int sign,
                  double *f_best, double *v_best)
{
    (void)f0;
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a), fc, fd;
    if (pc->eval(c, pc->user, &fc) || pc->eval(d, pc->user, &fd))
        return -1;
    for (int it = 0; it < 200 && (b - a) > 1e-10 * b; it++) {
        if (sign * fc > sign * fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            if (pc->eval(c, pc->user, &fc))
                return -1;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            if (pc->eval(d, pc->user, &fd))
                return -1;
        }
    }
    *f_best = 0.5 * (a + b);
    return pc->eval(*f_best, pc->user, v_best);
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
