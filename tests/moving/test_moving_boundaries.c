/* tests/moving — every point of boundaries.csv is a true change of the number of real
 * wavenumbers (issue 16 item 4). For Euler-Bernoulli, Rayleigh and Timoshenko rails on a
 * Winkler foundation, over a grid of speeds from 0 to 1.5 times the bar-wave speed (above the
 * shear and bar speeds, where the Timoshenko map showed a vertical line at the shear-wave
 * speed from Omega = 0 to the top of the grid although the count changes across it only in a
 * sliver Omega ~ C sqrt|V - V_s| near Omega = 0, itself a double-root curve) and 0 - 5 kHz:
 * at each boundary point the counts (ft_moving_continuous_classify, the region map's own
 * classification) just either side differ, in frequency (f -+ 1e-6 of the grid's top) or in
 * speed (V -+ 1e-6 of it) for a point where the curve runs steeply. The step is far above the
 * boundary's accuracy (1e-12) and below the distance between curves except where two curves
 * meet; a point within 1e-4 of the grid's range from another curve's point is not judged. */
#include <stdlib.h>

#include "mtest.h"

static int count_at(const ft_rail *r, const ft_spring *f, double v, double fz)
{
    ft_moving_region_point p;
    if (v < 0.0 || fz < 0.0 || ft_moving_continuous_classify(r, f, v, fz, &p) != FT_OK)
        return -1;
    return p.n_propagating;
}

static void check_theory(const char *name, ft_beam_theory beam)
{
    const ft_rail r = ftt_uic60(beam);
    const ft_spring fnd = ftt_winkler(0.0, 0.0);
    const double v_max = 1.5 * sqrt(r.E * r.A / r.mass), f_max = 5000.0;
    ft_moving_request rq;
    ft_moving_request_defaults(&rq);
    rq.speed_min_m_s = 0.0;
    rq.speed_max_m_s = v_max;
    rq.n_speeds = 60;
    rq.f_min_hz = 0.0;
    rq.f_max_hz = f_max;
    rq.n_freq = 40;
    rq.outputs = FT_MOVING_OUT_BOUNDARIES;
    ft_moving_continuous_plan *p = NULL;
    ft_moving_continuous_result res;
    if (ft_moving_continuous_plan_create(&p, &r, &fnd, &rq) != FT_OK
        || ft_moving_continuous_execute(p, &res) != FT_OK) {
        ftt_fail("%s: %s", name, ft_moving_continuous_errmsg(p));
        ft_moving_continuous_plan_destroy(p);
        return;
    }
    size_t bad = 0, judged = 0;
    const double df = 1e-6 * f_max, dv = 1e-6 * v_max;
    for (size_t i = 0; i < res.n_boundary; i++) {
        const ft_moving_boundary_point *b = &res.boundary[i];
        int near_other = 0;
        for (size_t j = 0; j < res.n_boundary && !near_other; j++)
            near_other = res.boundary[j].curve != b->curve
                         && fabs(res.boundary[j].f_hz - b->f_hz) < 1e-4 * f_max
                         && fabs(res.boundary[j].speed_m_s - b->speed_m_s) < 1e-4 * v_max;
        if (near_other || b->f_hz < df || b->speed_m_s < dv)
            continue;
        judged++;
        const int lo = count_at(&r, &fnd, b->speed_m_s, b->f_hz - df);
        const int hi = count_at(&r, &fnd, b->speed_m_s, b->f_hz + df);
        const int left = count_at(&r, &fnd, b->speed_m_s - dv, b->f_hz);
        const int right = count_at(&r, &fnd, b->speed_m_s + dv, b->f_hz);
        if (lo < 0 || hi < 0 || left < 0 || right < 0 || (lo == hi && left == right)) {
            if (bad < 5)
                printf("    %s: curve %d at V = %.6g m/s, f = %.6g Hz: counts %d | %d (f), %d | %d (V)\n",
                       name, b->curve, b->speed_m_s, b->f_hz, lo, hi, left, right);
            bad++;
        }
    }
    char what[96];
    snprintf(what, sizeof what, "%s: %zu boundary points judged, all a change of count", name,
             judged);
    ftt_require(what, bad == 0 && judged > 0, "counts either side differ");
    ft_moving_continuous_result_free(&res);
    ft_moving_continuous_plan_destroy(p);
}

int main(void)
{
    check_theory("Euler-Bernoulli", FT_BEAM_EULER_BERNOULLI);
    check_theory("Rayleigh", FT_BEAM_RAYLEIGH);
    check_theory("Timoshenko", FT_BEAM_TIMOSHENKO);
    return ftt_summary("moving_boundaries");
}
