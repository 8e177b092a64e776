/* The moving-load analysis of a track (moving_analysis.h): the continuous maps on the layout's
 * (or the equivalent) foundation, the deflection profiles, the constant load against speed and,
 * on a discrete layout, the periodic track under the constant and the oscillating load. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/moving_analysis.h"
#include "moving/periodic_internal.h"
#include "floqtrack/receptance.h"
#include "util/error.h"
#include "util/util.h"

/* Points of each deflection profile around the load, 20 m either side (continuous layouts);
 * a discrete layout's, from the periodic track, 10 m either side about every 0.1 m (every
 * point is a wavenumber integral of its own). */
enum { PROFILE_N = 401 };
#define PERIODIC_PROFILE_HALF_M 10.0
#define PERIODIC_PROFILE_STEP_M 0.1

/* Speed i of n evenly spaced from lo to hi (n = 1: lo). */
static double grid_speed(double lo, double hi, size_t n, size_t i)
{
    return n > 1 ? lo + (hi - lo) * (double)i / (double)(n - 1) : lo;
}

void ft_moving_analysis_free(ft_moving_analysis *a)
{
    if (!a)
        return;
    ft_moving_continuous_result_free(&a->continuous);
    FT__FREE_ALL(a->profile_speed_m_s, a->profile_xi_m, a->profile_w_m, a->profile_load_at,
                 a->constant_speed_m_s, a->constant_abs_w_m);
    ft_moving_periodic_result_free(&a->periodic);
    ft_moving_periodic_result_free(&a->oscillating);
    memset(a, 0, sizeof *a);
}

/* One periodic-track solve of the whole (V, f) grid of pr into *out; every point must have
 * converged. what prefixes the message. */
static ft_status periodic_solve(const ft_cell *cell, const ft_moving_periodic_request *pr,
                                const char *what, ft_moving_periodic_result *out)
{
    char err[512];
    ft_moving_periodic_plan *pp = NULL;
    ft_status st = ft_moving_periodic_check_request(cell, pr, err, sizeof err);
    if (st != FT_OK)
        return ft__fail(st, "%s: %s", what, err);
    st = ft_moving_periodic_plan_create(&pp, cell, pr);
    if (st == FT_OK)
        st = ft_moving_periodic_execute(pp, out);
    if (st != FT_OK) {
        ft__fail(st, "%s: %s", what, ft_moving_periodic_errmsg(pp));
        ft_moving_periodic_plan_destroy(pp);
        /* the plan's own refusals are the request's fault; anything else is numerical */
        return st == FT_ERR_INVALID ? FT_ERR_INVALID : st == FT_ERR_NOMEM ? st : FT_ERR_NUMERIC;
    }
    ft_moving_periodic_plan_destroy(pp);
    for (size_t i = 0; i < out->n_speeds * out->n_freq; i++) {
        const ft_moving_periodic_point *q = &out->points[i];
        if (!q->converged)
            return ft__fail(FT_ERR_NUMERIC, "%s: the quadrature did not converge at %g m/s, %g Hz "
                            "(estimated error %.3g of |w|)", what, q->speed_m_s, q->f_hz,
                            q->quad_error_m / cabs(q->mean_m));
    }
    return FT_OK;
}

/* The continuous maps: regions, boundaries, critical speeds and (damped) the response map. */
static ft_status continuous_maps(const ft_cell *cell, const ft_moving_analysis_request *m,
                                 int damped, ft_moving_analysis *a)
{
    char err[512];
    ft_moving_request rq = {.speed_min_m_s = m->speed_min_m_s, .speed_max_m_s = m->speed_max_m_s,
                            .n_speeds = m->speed_points, .f_min_hz = m->f_min_hz,
                            .f_max_hz = m->f_max_hz, .n_freq = m->f_points,
                            .force_n = m->force_n, .n_threads = m->n_threads,
                            .loss_model = m->loss_model};
    rq.outputs = FT_MOVING_OUT_REGIONS | FT_MOVING_OUT_BOUNDARIES | FT_MOVING_OUT_CRITICAL
                 | (damped ? FT_MOVING_OUT_RESPONSE : 0u);
    ft_moving_continuous_plan *plan = NULL;
    ft_status st = ft_moving_continuous_plan_create(&plan, &cell->rail, &a->foundation, &rq);
    if (st == FT_ERR_INVALID) {
        ft_moving_continuous_check_request(&cell->rail, &a->foundation, &rq, err, sizeof err);
        return ft__fail(FT_ERR_INVALID, "moving_load: %s", err);
    }
    if (st == FT_OK)
        st = ft_moving_continuous_execute(plan, &a->continuous);
    if (st != FT_OK) {
        ft__fail(st, "moving_load: %s",
                 ft_moving_continuous_errmsg(plan));
        ft_moving_continuous_plan_destroy(plan);
        return st == FT_ERR_NOMEM || st == FT_ERR_NUMERIC ? st : FT_ERR_INVALID;
    }
    ft_moving_continuous_plan_destroy(plan);
    return FT_OK;
}

/* A discrete layout's deflection lines from the periodic track (docs/theory-moving-periodic.md,
 * section 9) at the speeds vs, under force at f0: the load above the first support and at
 * mid-span, xi = j h, |xi| <= 10 m, with h = P / n ~ 0.1 m so that the offsets of a period
 * repeat (eq. 9.4: the other periods cost one product); one plan for all offsets and speeds.
 * Rows speed-major, then the two instants, then xi. */
static ft_status periodic_profiles(const ft_cell *cell, const ft_moving_analysis_request *m,
                                   const double vs[3], double f0, double force,
                                   ft_moving_analysis *a)
{
    const ft_position at[2] = {{FT_POS_SUPPORT, 0.0}, {FT_POS_MIDSPAN, 0.0}};
    const double P = cell->period, h = P / fmax(1.0, nearbyint(P / PERIODIC_PROFILE_STEP_M));
    const size_t J = (size_t)floor(PERIODIC_PROFILE_HALF_M / h + 1e-9), nx = 2 * J + 1;
    const size_t ne = 2 * nx, n = 3 * ne;
    double *xl = malloc(ne * sizeof *xl), *xr = malloc(ne * sizeof *xr);
    a->profile_speed_m_s = malloc(n * sizeof *a->profile_speed_m_s);
    a->profile_xi_m = malloc(n * sizeof *a->profile_xi_m);
    a->profile_w_m = malloc(n * sizeof *a->profile_w_m);
    a->profile_load_at = malloc(n * sizeof *a->profile_load_at);
    ft_status st = FT_OK;
    if (!xl || !xr || !a->profile_speed_m_s || !a->profile_xi_m || !a->profile_w_m
        || !a->profile_load_at)
        st = ft__fail(FT_ERR_NOMEM, "moving_load: out of memory");
    for (size_t i = 0; st == FT_OK && i < ne; i++) {
        xl[i] = ft_position_x(cell, &at[i / nx]);
        xr[i] = xl[i] + h * ((double)(i % nx) - (double)J);
    }
    ft_moving_periodic_result r;
    memset(&r, 0, sizeof r);
    if (st == FT_OK) {
        const ft_moving_periodic_request pr = {.speeds_m_s = vs, .n_speeds = 3, .f_hz = &f0,
                                               .n_freq = 1, .force_n = force, .x_exact_m = xl,
                                               .x_response_m = xr, .n_exact = ne,
                                               .n_threads = m->n_threads,
                                               .loss_model = m->loss_model};
        st = periodic_solve(cell, &pr, "moving_load (deflection line of the periodic track)",
                            &r);
    }
    for (size_t i = 0; st == FT_OK && i < n; i++) {
        a->profile_speed_m_s[i] = vs[i / ne];
        a->profile_xi_m[i] = xr[i % ne] - xl[i % ne];
        a->profile_load_at[i] = (int)((i % ne) / nx);
        a->profile_w_m[i] = r.exact[i];
    }
    if (st == FT_OK)
        a->n_profile = n;
    ft_moving_periodic_result_free(&r);
    free(xl);
    free(xr);
    return st;
}

/* The deflection profile around the load under F0 (or F at the lowest frequency) at the
 * lowest, middle and highest speed, 20 m either side: on the continuous foundation, or a
 * discrete layout's from the periodic track. */
static ft_status profiles(const ft_cell *cell, const ft_moving_analysis_request *m,
                          ft_moving_analysis *a)
{
    const double vs[3] = {m->speed_min_m_s, 0.5 * (m->speed_min_m_s + m->speed_max_m_s),
                          m->speed_max_m_s};
    const double force = m->force_constant_n > 0.0 ? m->force_constant_n : m->force_n;
    const double f0 = m->force_constant_n > 0.0 ? 0.0 : m->f_min_hz;
    if (a->equivalent)
        return periodic_profiles(cell, m, vs, f0, force, a);
    a->profile_speed_m_s = malloc(3 * PROFILE_N * sizeof *a->profile_speed_m_s);
    a->profile_xi_m = malloc(3 * PROFILE_N * sizeof *a->profile_xi_m);
    a->profile_w_m = malloc(3 * PROFILE_N * sizeof *a->profile_w_m);
    if (!a->profile_speed_m_s || !a->profile_xi_m || !a->profile_w_m)
        return ft__fail(FT_ERR_NOMEM, "moving_load: out of memory");
    for (int k = 0; k < 3; k++) {
        double *xi = a->profile_xi_m + k * PROFILE_N;
        for (int j = 0; j < PROFILE_N; j++) {
            xi[j] = -20.0 + 40.0 * j / (PROFILE_N - 1);
            a->profile_speed_m_s[k * PROFILE_N + j] = vs[k];
        }
        const ft_status st = ft_moving_continuous_response_loss(
            &cell->rail, &a->foundation, m->loss_model, vs[k], f0, force, xi, PROFILE_N,
            a->profile_w_m + k * PROFILE_N);
        if (st != FT_OK)
            return ft__fail(FT_ERR_NUMERIC, "moving_load: profile at %g m/s: %s", vs[k],
                            ft_status_string(st));
    }
    a->n_profile = 3 * PROFILE_N;
    return FT_OK;
}

/* The grids of the periodic-track runs (periodic_internal.h). */
ft_status ft__mp_grids(double v_min, double v_max, size_t n_v, double f_min, double f_max,
                       size_t n_f, int oscillating, double **v, double **f, size_t *nf)
{
    *v = malloc((n_v ? n_v : 1) * sizeof **v);
    *f = malloc((n_f ? n_f : 1) * sizeof **f);
    *nf = 0;
    if (!*v || !*f) {
        free(*v);
        free(*f);
        *v = *f = NULL;
        return ft__fail(FT_ERR_NOMEM, "moving_load: out of memory");
    }
    for (size_t i = 0; i < n_v; i++)
        (*v)[i] = grid_speed(v_min, v_max, n_v, i);
    for (size_t i = 0; i < n_f; i++) {
        const double fi = n_f == 1 ? f_min
                          : i + 1 == n_f ? f_max
                                         : f_min + (f_max - f_min) * (double)i / (double)(n_f - 1);
        if (fi > 0.0 && oscillating)
            (*f)[(*nf)++] = fi;
    }
    return FT_OK;
}

/* The periodic track itself under the constant load F0 (or 1 N): the displacement under the
 * load over a sleeper passage, against speed, and its resonances; then, with
 * periodic_oscillating, under the oscillating load F (or 1 N) at every frequency f > 0 of the
 * grid (f = 0 is the constant load again, scaled). */
static ft_status periodic_track(const ft_cell *cell, const ft_moving_analysis_request *m,
                                ft_moving_analysis *a)
{
    double *v, *f;
    size_t nf;
    ft_status st0 = ft__mp_grids(m->speed_min_m_s, m->speed_max_m_s, m->speed_points, m->f_min_hz,
                                 m->f_max_hz, m->f_points, m->periodic_oscillating, &v, &f, &nf);
    if (st0 != FT_OK)
        return st0;
    a->periodic_force_n = m->force_constant_n > 0.0 ? m->force_constant_n : 1.0;
    ft_moving_periodic_request pr = {.speeds_m_s = v, .n_speeds = m->speed_points,
                                     .force_n = a->periodic_force_n,
                                     .n_threads = m->n_threads, .progress = m->progress,
                                     .progress_user = m->progress_user, .loss_model = m->loss_model};
    ft_status st = periodic_solve(cell, &pr, "moving_load (periodic track)", &a->periodic);
    a->has_periodic = st == FT_OK;
    if (st == FT_OK && nf > 0) {
        pr.f_hz = f;
        pr.n_freq = nf;
        a->oscillating_force_n = pr.force_n = m->force_n > 0.0 ? m->force_n : 1.0;
        st = periodic_solve(cell, &pr, "moving_load (periodic track, oscillating load)",
                            &a->oscillating);
        a->has_oscillating = st == FT_OK;
    }
    free(v);
    free(f);
    return st;
}

/* |w| under the constant load F0 against speed (damped track). */
static ft_status constant_load(const ft_cell *cell, const ft_moving_analysis_request *m,
                               ft_moving_analysis *a)
{
    const size_t n = m->speed_points;
    a->constant_speed_m_s = malloc((n ? n : 1) * sizeof *a->constant_speed_m_s);
    a->constant_abs_w_m = malloc((n ? n : 1) * sizeof *a->constant_abs_w_m);
    if (!a->constant_speed_m_s || !a->constant_abs_w_m)
        return ft__fail(FT_ERR_NOMEM, "moving_load: out of memory");
    for (size_t i = 0; i < n; i++) {
        const double v = grid_speed(m->speed_min_m_s, m->speed_max_m_s, n, i);
        const double xi = 0.0;
        double complex w;
        const ft_status st = ft_moving_continuous_response_loss(
            &cell->rail, &a->foundation, m->loss_model, v, 0.0, m->force_constant_n, &xi, 1, &w);
        if (st != FT_OK)
            return ft__fail(FT_ERR_NUMERIC, "moving_load: constant load at %g m/s: %s", v,
                            ft_status_string(st));
        a->constant_speed_m_s[i] = v;
        a->constant_abs_w_m[i] = cabs(w);
    }
    a->n_constant = n;
    return FT_OK;
}

ft_status ft_moving_analyse(const ft_cell *cell, const ft_moving_analysis_request *m,
                            ft_moving_analysis *a)
{
    memset(a, 0, sizeof *a);
    ft__error_clear();
    a->equivalent = ft_cell_equivalent_foundation(cell, &a->foundation);
    if (!(a->foundation.stiffness > 0.0))
        return ft__fail(FT_ERR_INVALID, "moving_load: the track has no elastic support to smear "
                                        "into a foundation (rigid supports)");
    /* a Maxwell law smeared into the foundation would keep its static stiffness only (its
     * phase at omega -> 0 is 0): the continuous module's damped results would be those of an
     * undamped foundation, silently, so they are not computed (law_not_smeared); its undamped
     * maps (k*(0) = k) and the periodic track, which carries the law, are */
    a->law_not_smeared = ft__cell_has_maxwell(cell);
    const int damped = a->foundation.loss_factor > 0.0 || a->foundation.damping > 0.0
                       || cell->rail.loss_factor > 0.0;
    const int smeared = damped && !a->law_not_smeared; /* the foundation's damping is right */
    ft_status st = continuous_maps(cell, m, smeared, a);
    if (st == FT_OK && damped)
        st = profiles(cell, m, a); /* a discrete layout's from the periodic track */
    if (st == FT_OK && a->equivalent)
        st = periodic_track(cell, m, a);
    if (st == FT_OK && m->force_constant_n > 0.0 && smeared)
        st = constant_load(cell, m, a);
    if (st != FT_OK)
        ft_moving_analysis_free(a);
    return st;
}
