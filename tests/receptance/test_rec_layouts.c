/* Receptance of the infinite bi-periodic and double-fastener tracks vs the independent long
 * finite model (rtest.c), UIC60 rail, Euler-Bernoulli and Timoshenko, 10 Hz - 5 kHz.
 *
 * The finite models, 2M+1 periods with free rail ends in the middle of a free gap:
 *  - bi-periodic {0.5, 0.7}: supports at j P and j P + 0.5 (P = 1.2 m), the classic chain;
 *  - double-fastener (spacing 0.65, fastener gap g = 0.25, sleeper 140 kg, pitch inertia
 *    4 kg m^2): a rigid sleeper with heave and pitch at j P, its two pads at j P -+ g/2, the
 *    ballast two springs kb/2 (1 + i eta_b) under the fasteners (heave kb, pitch kb g^2/4, the
 *    library's documented default when ballast_pitch is zero);
 *  - the same with an explicit pitch ballast 3e6 N m/rad, eta 0.4 (heave spring and pitch
 *    spring in the finite model);
 *  - the classic track with viscous damping instead of loss factors (pad 2.5e4 N s/m, ballast
 *    6e4 N s/m: K = k + i omega c).
 * Loads on supports, fasteners, the sleeper centre and free mid-gaps; responses at the load, 3
 * periods away and beyond 7 m on both sides. M is chosen from the least attenuated Bloch wave
 * of the band so that the end reflection rho = |lambda_1|^(2 (x_right - max)/P) +
 * |lambda_1|^(2 (min - x_left)/P) is below 1e-12 at every frequency (checked, not assumed:
 * 10 rho <= 1e-7 is required of every comparison), so the two exact models must agree to 1e-6
 * relative (the brief's tolerance); the worst error is printed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define NF 40
#define MAXP 6
#define MAXR 8

typedef struct lcase {
    const char *name;
    ft_layout layout;
    ft_support support;
    int kind; /* 0 bi-periodic, 1 double-fastener, 2 classic */
    int ballast_split;
    size_t n_load;
    double x_load[MAXP];
    size_t n_resp;
    double x_resp[MAXR]; /* offsets from the load */
} lcase;

static void make_bodies(const lcase *c, int M, fm_body *b, size_t *n)
{
    const double P = c->kind == 0 ? c->layout.spacings[0] + c->layout.spacings[1]
                                  : c->layout.spacing;
    *n = 0;
    for (int j = -M; j <= M; j++) {
        if (c->kind == 2) {
            fm_body *q = &b[(*n)++];
            memset(q, 0, sizeof *q);
            q->n_f = 1;
            q->x[0] = j * P;
            q->xc = q->x[0];
            q->s = c->support;
        } else if (c->kind == 0) {
            for (int k = 0; k < 2; k++) {
                fm_body *q = &b[(*n)++];
                memset(q, 0, sizeof *q);
                q->n_f = 1;
                q->x[0] = j * P + (k ? c->layout.spacings[0] : 0.0);
                q->xc = q->x[0];
                q->s = c->support;
            }
        } else {
            fm_body *q = &b[(*n)++];
            memset(q, 0, sizeof *q);
            q->n_f = 2;
            q->xc = j * P;
            q->x[0] = q->xc - c->layout.fastener_gap / 2.0;
            q->x[1] = q->xc + c->layout.fastener_gap / 2.0;
            q->s = c->support;
            q->ballast_split = c->ballast_split;
        }
    }
}

static void run_case(const lcase *c, ft_beam_theory theory)
{
    const ft_rail rail = ftt_uic60(theory);
    ft_cell cell;
    if (rt_build(&cell, &rail, &c->support, NULL, &c->layout) != 0)
        return;
    const double P = cell.period;
    double f[NF], lam1[NF];
    for (int k = 0; k < NF; k++)
        f[k] = ftt_logspace(10.0, 5000.0, k, NF);
    if (rt_lambda1(&cell, f, NF, 0, lam1) != 0) {
        ft_cell_free(&cell);
        return;
    }
    /* the length: 10 rho <= 1e-8 at the least attenuated frequency, for the farthest response */
    double lam_max = 0.0, far = 0.0;
    for (int k = 0; k < NF; k++)
        lam_max = fmax(lam_max, lam1[k]);
    for (size_t i = 0; i < c->n_load; i++)
        for (size_t j = 0; j < c->n_resp; j++)
            far = fmax(far, fabs(c->x_load[i]) + fabs(c->x_resp[j]));
    const int M = (int)ceil(0.5 * (log(2e12) / -log(lam_max) + 2.0 * far / P)) + 2;

    size_t nb = 0;
    fm_body *bodies = malloc((size_t)(2 * (2 * M + 1)) * sizeof *bodies);
    if (!bodies) {
        ftt_fail("oom");
        ft_cell_free(&cell);
        return;
    }
    make_bodies(c, M, bodies, &nb);
    const fm_model fm = {.rail = rail, .use_expm = theory != FT_BEAM_EULER_BERNOULLI,
                         .x_left = -(M + 0.5) * P, .x_right = (M + 0.5) * P, .n_body = nb,
                         .body = bodies};
    /* the finite model's ends must lie in a free gap; for both layouts here the midpoint
     * between periods (j + 1/2) P is free of fasteners by construction */
    rt_worst w;
    rt_worst_init(&w);
    int nq = 0, ntot = 0;
    for (size_t i = 0; i < c->n_load; i++) {
        double xr[MAXR];
        for (size_t j = 0; j < c->n_resp; j++)
            xr[j] = c->x_load[i] + c->x_resp[j];
        double complex lib[NF * MAXR];
        rt_library(&cell, &c->x_load[i], 1, xr, c->n_resp, f, NF, 0, lib);
        for (int k = 0; k < NF; k++) {
            double complex wf[MAXR];
            if (fm_receptance(&fm, 2 * M_PI * f[k], c->x_load[i], xr, c->n_resp, wf) != 0) {
                ftt_fail("%s: finite model at %g Hz", c->name, f[k]);
                continue;
            }
            for (size_t j = 0; j < c->n_resp; j++) {
                const double lo = fmin(c->x_load[i], xr[j]), hi = fmax(c->x_load[i], xr[j]);
                const double rho = pow(lam1[k], 2.0 * (fm.x_right - hi) / P)
                                   + pow(lam1[k], 2.0 * (lo - fm.x_left) / P);
                ntot++;
                if (!(10.0 * rho <= 1e-7))
                    continue;
                nq++;
                rt_worst_update(&w, rt_relerr(lib[k * c->n_resp + j], wf[j]), f[k],
                                "load %.3f resp %+.3f", c->x_load[i], xr[j]);
            }
        }
    }
    char name[160];
    snprintf(name, sizeof name, "%s, %s, N=%d periods (%d/%d qualify)", c->name,
             ft_beam_theory_name(theory), 2 * M + 1, nq, ntot);
    rt_worst_report(&w, name, 1e-6);
    if (nq != ntot)
        ftt_fail("%s: %d of %d comparisons do not qualify (end reflection too strong)", c->name,
                 ntot - nq, ntot);
    free(bodies);
    ft_cell_free(&cell);
}

int main(void)
{
    const ft_support chain = ftt_chain();
    const ft_support df = rt_double_fastener_support();
    ft_support pitched = rt_double_fastener_support();
    pitched.ballast_pitch.stiffness = 3e6;
    pitched.ballast_pitch.loss_factor = 0.4;
    ft_support viscous = chain;
    viscous.pad.loss_factor = 0.0;
    viscous.pad.damping = 2.5e4; /* N s/m */
    viscous.ballast.loss_factor = 0.0;
    viscous.ballast.damping = 6e4;
    const ft_layout dfl = rt_layout(FT_LAYOUT_DOUBLE_FASTENER, 0.65, 0.25);
    /* double fastener: sleeper centre, right fastener, mid-gap between sleepers, left fastener
     * of the next */
    const lcase cases[4] = {
        {.name = "bi-periodic {0.5, 0.7}", .layout = rt_layout(FT_LAYOUT_BIPERIODIC, 0.5, 0.7),
         .support = chain, .kind = 0, .n_load = 4, .x_load = {0.0, 0.5, 0.25, 0.85},
         .n_resp = 7, .x_resp = {0.0, 3.6, -3.6, 0.37, -0.81, 7.3, -7.9}},
        {.name = "double-fastener 0.65/0.25, default pitch", .layout = dfl, .support = df,
         .kind = 1, .ballast_split = 1, .n_load = 4, .x_load = {0.0, 0.125, 0.325, 0.525},
         .n_resp = 7, .x_resp = {0.0, 1.95, -1.95, 0.0625, -0.2, 7.3, -7.9}},
        /* the same with a pitch stiffness of the ballast */
        {.name = "double-fastener 0.65/0.25, pitch 3e6 eta 0.4", .layout = dfl,
         .support = pitched, .kind = 1, .ballast_split = 0,
         .n_load = 4, .x_load = {0.0, 0.125, 0.325, 0.525},
         .n_resp = 7, .x_resp = {0.0, 1.95, -1.95, 0.0625, -0.2, 7.3, -7.9}},
        {.name = "classic 0.6, viscous pad and ballast",
         .layout = rt_layout(FT_LAYOUT_CLASSIC, 0.6, 0.0), .support = viscous, .kind = 2,
         .n_load = 2, .x_load = {0.0, 0.3},
         .n_resp = 7, .x_resp = {0.0, 1.8, -1.8, 0.45, -0.15, 7.2, -6.9}},
    };

    for (int c = 0; c < 4; c++) {
        run_case(&cases[c], FT_BEAM_EULER_BERNOULLI);
        run_case(&cases[c], FT_BEAM_TIMOSHENKO);
    }
    return ftt_summary("test_rec_layouts");
}
