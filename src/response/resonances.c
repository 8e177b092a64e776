/* The resonances of a point receptance (response_internal.h): grid extrema, refined. */
#include <math.h>
#include <stdint.h>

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

void ft__chain_resonances(const ft_cell *cell, double f[2])
{
    f[0] = f[1] = 0.0;
    if (cell->continuous) {
        f[0] = sqrt(cell->foundation.stiffness / cell->rail.mass) / (2.0 * M_PI);
        return;
    }
    double n = 0.0, kp = 0.0, ms = 0.0, kb = 0.0;
    int sleeper = 0, ballast = 0;
    for (size_t b = 0; b < cell->n_bodies; b++) {
        const ft_support *s = &cell->bodies[b].support;
        if (s->kind == FT_SUPPORT_RIGID)
            return;
        const double nf = (double)cell->bodies[b].n_fasteners;
        n += nf;
        kp += nf * s->pad.stiffness;
        ms += s->has_sleeper ? s->sleeper_mass : 0.0;
        kb += s->has_ballast && !s->hanging ? s->ballast.stiffness : 0.0;
        sleeper |= s->has_sleeper;
        ballast |= s->has_ballast;
    }
    if (n == 0.0)
        return;
    kp /= n; /* per fastener */
    ms /= n;
    kb /= n;
    const double mr = cell->rail.mass * cell->period / n, w = 2.0 * M_PI;
    if (!ballast) {
        f[1] = sqrt(kp / mr) / w;
    } else if (!sleeper) {
        f[0] = sqrt(kp * kb / (kp + kb) / mr) / w;
    } else {
        ft__chain2_resonances(mr, kp, ms, kb, f);
    }
}

void ft__chain2_resonances(double mr, double kp, double ms, double kb, double f[2])
{
    const double w = 2.0 * M_PI;
    const double a = mr * ms, bq = mr * (kp + kb) + ms * kp, c = kp * kb;
    const double r = sqrt(bq * bq - 4.0 * a * c), x2 = (bq + r) / (2.0 * a);
    f[0] = sqrt(c / (a * x2)) / w; /* x1 = c / (a x2): no cancellation */
    f[1] = sqrt(x2) / w;
}

/* The grid maximum nearest to f_est in log frequency, within a factor 1.6 (SIZE_MAX: none). */
static size_t nearest_peak(const ft__point_curve *pc, double f_est)
{
    size_t best = SIZE_MAX;
    double dist = log(1.6);
    for (size_t i = 1; f_est > 0.0 && i + 1 < pc->n_freq; i++) {
        const double a0 = pc->grid(i - 1, pc->user), a1 = pc->grid(i, pc->user);
        const double a2 = pc->grid(i + 1, pc->user);
        const double d = fabs(log(pc->f_hz[i] / f_est));
        if (a1 > a0 && a1 >= a2 && d < dist) {
            dist = d;
            best = i;
        }
    }
    return best;
}

int ft__point_resonances(const ft__point_curve *pc, ft_position_kind kind, double fpp,
                         ft__resonance_push push, void *user)
{
    int n_peaks = 0;
    /* by the chain's closed-form estimates: a peak is named by the mode it is nearest to, and
     * a mode the chain does not have is not named (a slab's pads to the ground: no full-track
     * resonance) */
    size_t named[2] = {SIZE_MAX, SIZE_MAX};
    if (pc->have_estimates && kind == FT_POS_SUPPORT) {
        named[0] = nearest_peak(pc, pc->f_est[0]);
        named[1] = nearest_peak(pc, pc->f_est[1]);
        if (named[0] == named[1] && named[0] != SIZE_MAX) { /* one peak: the closer estimate */
            const double f = pc->f_hz[named[0]];
            named[fabs(log(f / pc->f_est[0])) <= fabs(log(f / pc->f_est[1])) ? 1 : 0] = SIZE_MAX;
        }
    }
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
            else if (pc->have_estimates)
                name = i == named[0] ? "full-track" : i == named[1] ? "rail-on-pad" : "peak";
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
