/* The time domain's sleeper-ballast force under the causal Maxwell law (src/timedomain/
 * maxwell.c, ft__td_ballast_force; the force ft_time_domain_run_ballast records and the
 * settlement tables are made of) against the frequency-domain force k*(omega) z at a harmonic
 * steady state.
 *
 * A stationary force A sin(omega t) on the rail above a sleeper near the middle of a 30 m
 * Maxwell track (UIC60 on the standard chain, pad 0.25 / ballast 1, 12 branches over
 * 10-2000 Hz), integrated to its steady state (ft__td_harmonic_loop, windows of 8 periods
 * agreeing within 1e-9). The Fourier coefficients of the sleeper's heave z(t) and of the
 * ballast force F(t) over the same window give F / z, which must be the frequency-domain
 * ballast stiffness k*(omega~) = k (1 + sum_j x_j i omega~ tau_j / (1 + i omega~ tau_j)) at the
 * scheme's warped frequency omega~ = (2 / dt) tan(omega dt / 2): the trapezoidal branch
 * recursion f^{n+1} = a f^n + b (d^{n+1} - d^n) has exactly that transfer function (maxwell.c),
 * so the agreement is to the steady state's convergence (measured 1e-11 .. 3e-9 at 40, 120 and
 * 400 Hz; tolerance 1e-6). The force without the branches, k z (what the output wrote before),
 * is 6.1, 10.6 and 19.4 times too small there (|k*| / k): the test fails on it. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "model/loss_law.h"
#include "tdtest.h"
#include "timedomain/td_run.h"

typedef struct ctx {
    td_run *R;
    point_shape pf;
    const td_sup *sp;
    int force; /* response: 1 the ballast force, 0 the sleeper heave */
} ctx;

/* force.c's force_step: the predictor with the branches' history, the force, the update. */
static int step(void *c, double F)
{
    ctx *x = c;
    ft__td_predict(x->R, ft__td_mx_force(x->R, NULL));
    ft__td_add_point_force(x->R, &x->pf, F);
    ft__td_advance(x->R);
    if (x->R->mxf)
        ft__td_mx_update(x->R);
    return 0;
}

static double response(void *c, double F)
{
    (void)F;
    const ctx *x = c;
    return x->force ? ft__td_ballast_force(x->R, x->sp, 0) : x->R->u[x->sp->dof];
}

/* The steady-state amplitude (per unit force) of the ballast force or of z at f. */
static double complex harmonic(ft_time_domain_plan *p, const td_sup *sp, double xf, double f,
                               int force)
{
    td_harmonic_loop h;
    if (ft__td_harmonic_setup(p, f, 64, 1.0, 0.0, 1e-9, 4.0, &h) != FT_OK)
        return NAN;
    td_run R;
    if (ft__td_run_init(&R, p, 1.0 / f / h.spp, h.wref) != FT_OK)
        return NAN;
    ctx c = {.R = &R, .sp = sp, .force = force};
    ft__td_shape_at(p, xf, 0, 1, &c.pf);
    h.step = step;
    h.response = response;
    h.ctx = &c;
    ft_time_domain_harmonic_result res;
    const ft_status st = ft__td_harmonic_loop(&h, &res);
    ft__td_run_free(&R);
    if (st != FT_OK || !res.converged) {
        ftt_fail("harmonic loop at %g Hz: status %d, change %.2e", f, (int)st, res.change);
        return NAN;
    }
    return res.receptance;
}

int main(void)
{
    const ft_rail rail = FTT_UIC60;
    ft_support s = FTT_CHAIN;
    s.loss_law = FT_LOSS_MAXWELL;
    s.maxwell_terms = 12;
    s.maxwell_band_hz[0] = 10.0;
    s.maxwell_band_hz[1] = 2000.0;
    ft_layout lay;
    ft_layout_defaults(&lay, FT_LAYOUT_CLASSIC);
    lay.spacing = 0.6;
    ft_cell cell = ftt_cell_or_exit(&rail, &s, NULL, &lay);
    const ft_time_domain_vehicle wheel = FTT_WHEEL;
    const ft_time_domain_request rq = {.speeds = {0.0, 0.0, 0.0, FT_TD_SPEED_M_S},
                                       .vehicle = wheel, .track_length = 30.0,
                                       .f_max_hz = 1000.0};
    ft_time_domain_plan *p = tdt_plan(&cell, &rq);
    ft__maxwell_fit fit;
    char err[256] = "";
    if (!p || ft__maxwell_fit_support(&s, &fit, err, sizeof err) != FT_OK) {
        ftt_fail("plan or fit: %s", err);
        return ftt_summary("test_td_maxwell_force");
    }
    /* the support nearest the middle of the track, the force above it */
    const td_sup *sp = NULL;
    for (size_t i = 0; i < p->n_supports; i++)
        if (p->sup[i].dof >= 0 && (!sp || fabs(p->sup[i].x - 15.0) < fabs(sp->x - 15.0)))
            sp = &p->sup[i];
    ftt_require("the support's ballast carries its Maxwell branches", sp && sp->mx >= 0, NULL);
    static const double fs[] = {40.0, 120.0, 400.0};
    for (size_t k = 0; sp && sp->mx >= 0 && k < sizeof fs / sizeof fs[0]; k++) {
        const double f = fs[k], dt = 1.0 / f / 64.0;
        const double complex Fb = harmonic(p, sp, sp->x, f, 1), Z = harmonic(p, sp, sp->x, f, 0);
        const double ww = 2.0 / dt * tan(2.0 * FTT_PI * f * dt / 2.0);
        const double complex kfd = ft__support_spring(&s, &fit, FT_SPRING_BALLAST, ww, 0);
        const double complex ktd = Fb / Z;
        char name[96], det[128];
        snprintf(name, sizeof name, "maxwell ballast force F / z at %3.0f Hz = k*(omega~)", f);
        snprintf(det, sizeof det, "|k*| / k = %.2f; without the branches (k z) off by %.2f",
                 cabs(kfd) / s.ballast.stiffness, cabs(s.ballast.stiffness / kfd - 1.0));
        ftt_within(name, cabs(ktd - kfd) / cabs(kfd), 1e-6, det);
    }
    ft_time_domain_plan_destroy(p);
    ft_cell_free(&cell);
    return ftt_summary("test_td_maxwell_force");
}
