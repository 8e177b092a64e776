/* Prescribed forces on the finite track (docs/theory-time-domain.md, "Cross-checks"): a force
 * history, fixed or moving; the stationary harmonic force to its steady state; the static
 * load. */
#include "timedomain/td_run.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MIN_SPP_HARMONIC 16   /* harmonic runs: at least 16 steps per period */

/* The static correction between the force point and a response point (nonzero only when both
 * lie in the same element). */
static double bubble_between(const ft_time_domain_plan *p, const point_shape *pf,
                             const point_shape *pr)
{
    if (pf->e != pr->e)
        return 0.0;
    return ft__td_bubble(&p->beam, p->shapes[p->elem[pf->e].shape].L, pf->xi, pr->xi);
}

/* One step under the force F at the point pf: the predictor, the force, the hanging
 * sleepers' contact, the update. Nonzero if the contact iteration did not converge. */
static int force_step(td_run *R, const point_shape *pf, double F)
{
    const int hang = R->p->n_hang > 0;
    ft__td_predict(R, ft__td_mx_force(R, NULL)); /* NULL without Maxwell springs */
    if (hang)
        ft__td_hang_params(R);
    ft__td_add_point_force(R, pf, F);
    if (hang && ft__td_ballast_contact(R) != 0)
        return -1;
    ft__td_advance(R);
    if (R->mxf)
        ft__td_mx_update(R);
    return 0;
}

static ft_status force_run(ft_time_domain_plan *p, const ft_time_domain_force_request *fq,
                           double *w_load, double *w_resp)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!fq)
        return ft__td_fail(p, FT_ERR_INVALID, "force run: the request is required");
    const double V = fq->speed_m_s;
    const double dt = fq->dt_s > 0.0 ? fq->dt_s : p->dt;
    const size_t ns = fq->n_steps, nr = fq->n_response;
    if (!(V >= 0.0) || !isfinite(V) || !isfinite(fq->dt_s) || fq->dt_s < 0.0)
        return ft__td_fail(p, FT_ERR_INVALID, "force run: need speed >= 0 and dt >= 0");
    if (ns == 0 || (nr && !fq->x_response))
        return ft__td_fail(p, FT_ERR_INVALID, "force run: need n_steps >= 1 and the response "
                                              "positions");
    if (dt > 1.0 / (MIN_STEPS_PER_PERIOD * p->f_max))
        return ft__td_fail(p, FT_ERR_INVALID, "force run: dt = %g s is too large for f_max = %g Hz "
                           "(at most %g s)", dt, p->f_max, 1.0 / (MIN_STEPS_PER_PERIOD * p->f_max));
    if (V * dt > 0.5 * p->element_max)
        return ft__td_fail(p, FT_ERR_INVALID, "force run: the force would cross half an element "
                           "(%g m) per step", p->element_max);
    const double x_end = fq->x_force + V * dt * (double)ns;
    if (!(fq->x_force >= 0.0) || !(x_end <= p->length))
        return ft__td_fail(p, FT_ERR_INVALID, "force run: the force travels over [%g, %g] m, "
                           "outside the track [0, %g] m", fq->x_force, x_end, p->length);
    for (size_t j = 0; j < nr; j++)
        if (!(fq->x_response[j] >= 0.0 && fq->x_response[j] <= p->length))
            return ft__td_fail(p, FT_ERR_INVALID, "force run: response position %g m is not on the "
                               "track [0, %g] m", fq->x_response[j], p->length);
    const double F0 = fq->force_n != 0.0 ? fq->force_n : 1.0;
    const double wref = fq->omega_ref > 0.0 ? fq->omega_ref : 2.0 * M_PI * 100.0;
    point_shape *pr = nr ? malloc(nr * sizeof *pr) : NULL;
    if (nr && !pr)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    td_run R;
    ft_status st = ft__td_run_init(&R, p, dt, wref);
    if (st != FT_OK) {
        free(pr);
        return st;
    }
    for (size_t j = 0; j < nr; j++)
        ft__td_shape_at(p, fq->x_response[j], 0, 0, &pr[j]);
    point_shape pf;
    ft__td_shape_at(p, fq->x_force, 0, 1, &pf);
    /* the start: at rest under the force of t = 0 (static equilibrium) */
    double F = fq->force ? fq->force(0.0, fq->user) : F0;
    st = ft__td_start_at_rest(p, &R, NULL, &pf, F);
    for (size_t s = 0; s <= ns && st == FT_OK; s++) {
        if (s > 0) {
            const double t1 = (double)s * dt;
            ft__td_shape_at(p, fq->x_force + V * t1, pf.e, 1, &pf);
            F = fq->force ? fq->force(t1, fq->user) : F0;
            if (!isfinite(F)) {
                st = ft__td_fail(p, FT_ERR_INVALID, "force run: the force is not finite at t = %g s",
                                 t1);
                break;
            }
            if (force_step(&R, &pf, F) != 0) {
                st = ft__td_fail(p, FT_ERR_NUMERIC, "force run: the ballast contact iteration did "
                                 "not converge at t = %g s", t1);
                break;
            }
        }
        if (w_load)
            w_load[s] = ft__td_interp(&pf, R.u) + pf.bubble * F;
        for (size_t j = 0; w_resp && j < nr; j++)
            w_resp[s * nr + j] = ft__td_interp(&pr[j], R.u) + bubble_between(p, &pf, &pr[j]) * F;
    }
    ft__td_run_free(&R);
    free(pr);
    return st;
}

ft_status ft_time_domain_force_run(ft_time_domain_plan *p, const ft_time_domain_force_request *fq,
                                   double *w_load, double *w_response)
{
    fpu_state fs;
    ft__td_fpu_enter(&fs);
    const ft_status st = force_run(p, fq, w_load, w_response);
    ft__td_fpu_leave(&fs);
    return st;
}

/* ---- stationary harmonic force ------------------------------------------------------------ */

ft_status ft__td_harmonic_loop(const td_harmonic_loop *h, ft_time_domain_harmonic_result *res)
{
    const int spp = h->spp;
    const double T = 1.0 / h->f, dt = T / spp, A = h->A;
    const int n_ramp = 8;                 /* periods of the smooth switch-on */
    const int n_meas = 8;                 /* periods per measuring window   */
    double *cs = malloc(2 * (size_t)spp * sizeof *cs);
    if (!cs)
        return FT_ERR_NOMEM;
    for (int k = 0; k < spp; k++) {
        cs[2 * k] = cos(2.0 * M_PI * k / spp);
        cs[2 * k + 1] = sin(2.0 * M_PI * k / spp);
    }
    const size_t win = (size_t)n_meas * (size_t)spp;
    const size_t nmax = (size_t)ceil(h->tmax / dt);
    double complex Wprev = 0.0, Wcur = 0.0, acc = 0.0;
    int have_prev = 0, conv = 0;
    double change = INFINITY;
    ft_status st = FT_OK;
    size_t s = 0;
    for (; s < nmax; s++) {
        const size_t n1 = s + 1;
        const double t1 = (double)n1 * dt;
        const double ramp = t1 < n_ramp * T ? 0.5 * (1.0 - cos(M_PI * t1 / (n_ramp * T))) : 1.0;
        const int ph = (int)(n1 % (size_t)spp);
        const double F = A * ramp * cs[2 * ph + 1];
        if (h->step(h->ctx, F) != 0) {
            st = FT_ERR_NUMERIC;
            break;
        }
        const double wr = h->response(h->ctx, F);
        if (n1 > (size_t)n_ramp * (size_t)spp) {
            acc += wr * (cs[2 * ph] - I * cs[2 * ph + 1]);
            const size_t k = n1 - (size_t)n_ramp * (size_t)spp;
            if (k % win == 0) {
                Wcur = 2.0 * acc / (double)win;
                acc = 0.0;
                if (have_prev) {
                    change = cabs(Wcur - Wprev) / fmax(cabs(Wcur), 1e-300);
                    if (change <= h->tol) {
                        conv = 1;
                        s++;
                        break;
                    }
                }
                Wprev = Wcur;
                have_prev = 1;
            }
        }
    }
    free(cs);
    if (st != FT_OK)
        return st;
    /* F(t) = A sin(w t) = Re(-i A e^{iwt}) */
    res->receptance = Wcur / (-I * A);
    res->amplitude_m = cabs(res->receptance);
    res->phase_rad = carg(res->receptance);
    res->change = change;
    res->converged = conv;
    res->n_steps = s;
    res->dt_s = dt;
    return FT_OK;
}

/* The one-rail harmonic run's step and response (a force at pf, the deflection at pr). */
typedef struct harmonic_ctx {
    td_run *R;
    const point_shape *pf, *pr;
    double Grf;
} harmonic_ctx;

static int harmonic_step(void *ctx, double F)
{
    const harmonic_ctx *c = ctx;
    return force_step(c->R, c->pf, F);
}

static double harmonic_response(void *ctx, double F)
{
    const harmonic_ctx *c = ctx;
    return ft__td_interp(c->pr, c->R->u) + c->Grf * F;
}

static ft_status harmonic_run(ft_time_domain_plan *p, const ft_time_domain_harmonic *hq,
                              ft_time_domain_harmonic_result *res)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!hq || !res)
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: request and result are required");
    memset(res, 0, sizeof *res);
    const double f = hq->f_hz;
    if (!(f > 0.0) || !isfinite(f) || f > p->f_max * (1.0 + 1e-12))
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: f = %g Hz must be in (0, f_max = %g Hz]", f,
                       p->f_max);
    if (!(hq->x_force >= 0.0 && hq->x_force <= p->length)
        || !(hq->x_response >= 0.0 && hq->x_response <= p->length))
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: positions must lie on the track [0, %g] m",
                       p->length);
    td_harmonic_loop h;
    const ft_status chk = ft__td_harmonic_setup(p, hq->f_hz, hq->steps_per_period,
                                                hq->amplitude_n, hq->omega_ref, hq->tolerance,
                                                hq->max_time_s, &h);
    if (chk != FT_OK)
        return chk;
    td_run R;
    ft_status st = ft__td_run_init(&R, p, 1.0 / f / h.spp, h.wref);
    if (st != FT_OK)
        return st;
    point_shape pf, pr;
    ft__td_shape_at(p, hq->x_force, 0, 1, &pf);
    ft__td_shape_at(p, hq->x_response, 0, 0, &pr);
    harmonic_ctx c = {&R, &pf, &pr, bubble_between(p, &pf, &pr)};
    h.step = harmonic_step;
    h.response = harmonic_response;
    h.ctx = &c;
    st = ft__td_harmonic_loop(&h, res);
    ft__td_run_free(&R);
    if (st == FT_ERR_NOMEM)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    if (st != FT_OK)
        return ft__td_fail(p, FT_ERR_NUMERIC, "harmonic: the ballast contact iteration did not "
                           "converge");
    return FT_OK;
}

ft_status ft__td_harmonic_setup(ft_time_domain_plan *p, double f, int steps_per_period,
                                double amplitude, double omega_ref, double tolerance,
                                double max_time, td_harmonic_loop *h)
{
    memset(h, 0, sizeof *h);
    h->f = f;
    h->spp = steps_per_period > 0 ? steps_per_period : 64;
    if (h->spp < MIN_SPP_HARMONIC)
        return ft__td_fail(p, FT_ERR_INVALID, "harmonic: steps_per_period must be >= %d",
                       MIN_SPP_HARMONIC);
    const double w = 2.0 * M_PI * f;
    h->A = amplitude > 0.0 ? amplitude : 1.0;
    h->wref = omega_ref > 0.0 ? omega_ref : w;
    h->tol = tolerance > 0.0 ? tolerance : 1e-4;
    h->tmax = max_time > 0.0 ? max_time : fmax(2.0, 400.0 * (1.0 / f));
    return FT_OK;
}

ft_status ft_time_domain_harmonic_run(ft_time_domain_plan *p, const ft_time_domain_harmonic *hq,
                                      ft_time_domain_harmonic_result *res)
{
    fpu_state fs;
    ft__td_fpu_enter(&fs);
    const ft_status st = harmonic_run(p, hq, res);
    ft__td_fpu_leave(&fs);
    return st;
}

/* ---- static load --------------------------------------------------------------------------- */

ft_status ft_time_domain_static_deflection(ft_time_domain_plan *p, double xf, double F,
                                           double xr, double *w)
{
    if (!p)
        return FT_ERR_INVALID;
    if (!w)
        return ft__td_fail(p, FT_ERR_INVALID, "static: the result pointer is required");
    *w = 0.0;
    if (!(xf >= 0.0 && xf <= p->length) || !(xr >= 0.0 && xr <= p->length) || !isfinite(F))
        return ft__td_fail(p, FT_ERR_INVALID, "static: positions must lie on the track [0, %g] m",
                       p->length);
    double *u = calloc(p->n_dof + p->Kst.work_len, sizeof *u);
    if (!u)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    point_shape pf, pr;
    ft__td_shape_at(p, xf, 0, 1, &pf);
    ft__td_shape_at(p, xr, 0, 0, &pr);
    for (int k = 0; k < 4; k++)
        if (pf.dof[k] >= 0)
            u[pf.dof[k]] += F * pf.N[k];
    ft_status st = ft__td_static_solve(p, u, u + p->n_dof);
    if (st == FT_OK) {
        const double Grf = bubble_between(p, &pf, &pr);
        *w = ft__td_interp(&pr, u) + Grf * F;
    }
    free(u);
    return st;
}
