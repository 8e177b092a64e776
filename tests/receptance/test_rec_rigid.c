/* Rigid supports (FT_SUPPORT_RIGID: w = 0, rotation free) vs the independent long finite model
 * (rtest.c, w = 0 imposed at the support nodes). A rigid support makes the cell mono-coupled:
 * the library then carries one Bloch wave pair and a second pair with lambda = 0
 * (docs/theory-receptance.md), a separate code path.
 *
 * Cases: all supports rigid (spacing 0.6 m); a custom supercell (period 1.8 m) with one rigid
 * and two elastic (standard chain) supports. UIC60, Euler-Bernoulli and Timoshenko, rail loss
 * 0.02 (the only damping of the all-rigid track), 10 Hz - 5 kHz. Loads at mid-span and off
 * mid-span, responses at the load, 3 and 10 periods away, and ON rigid supports (must be 0).
 * The finite model is made long enough (from the least attenuated Bloch wave) that the end
 * reflection is below 1e-12, so the two exact models must agree to 1e-6 of the envelope
 * |alpha_point| |lambda_1|^(distance / P) (the brief's standard for this comparison); a load on
 * a rigid support gives zero response. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define NF 40
#define MAXR 10

typedef struct kcase {
    const char *name;
    double period;
    size_t n_sup;
    double x[3];
    int rigid[3];
    size_t n_load;
    double x_load[3];
    size_t n_resp;
    double resp[MAXR]; /* offsets from the load */
    double zero_at[2]; /* responses on rigid supports (absolute positions) */
} kcase;

static void run(const kcase *c, ft_beam_theory theory)
{
    const ft_rail rail = ftt_uic60(theory);
    ft_support rig;
    memset(&rig, 0, sizeof rig);
    rig.kind = FT_SUPPORT_RIGID;
    const ft_support el = ftt_chain();
    ft_custom_support cs[3];
    for (size_t j = 0; j < c->n_sup; j++) {
        cs[j].x = c->x[j];
        cs[j].support = c->rigid[j] ? rig : el;
    }
    const ft_layout lay = {.kind = FT_LAYOUT_CUSTOM, .period = c->period, .n_custom = c->n_sup,
                           .custom = cs};
    ft_cell cell;
    if (rt_build(&cell, &rail, NULL, NULL, &lay) != 0)
        return;
    const double P = c->period;
    double f[NF], lam1[NF];
    for (int k = 0; k < NF; k++)
        f[k] = ftt_logspace(10.0, 5000.0, k, NF);
    ft_floquet *fq = NULL;
    const ft_floquet_options fo = {.f_max_hz = 5000.0};
    if (ft_floquet_create(&fq, &cell, &fo) != FT_OK) {
        ftt_fail("%s: ft_floquet_create: %s", c->name, ft_floquet_errmsg(fq));
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
        return;
    }
    if (ft_floquet_wave_count(fq) != 1)
        ftt_fail("%s: a rigid support should make the cell mono-coupled (wave count %zu)", c->name,
                 ft_floquet_wave_count(fq));
    for (int k = 0; k < NF; k++) {
        ft_bloch_wave wv[2];
        if (ft_floquet_solve(fq, 2 * M_PI * f[k], 0, wv) != FT_OK)
            ftt_fail("%s: ft_floquet_solve at %g Hz", c->name, f[k]);
        lam1[k] = exp(creal(wv[0].mu));
    }
    ft_floquet_destroy(fq);
    double lam_max = 0.0, far = 0.0;
    for (int k = 0; k < NF; k++)
        lam_max = fmax(lam_max, lam1[k]);
    for (size_t j = 0; j < c->n_resp; j++)
        far = fmax(far, fabs(c->resp[j]) + P);
    const int M = (int)ceil(0.5 * (log(2e12) / -log(lam_max) + 2.0 * far / P)) + 2;
    fm_body *bodies = malloc((size_t)(2 * M + 1) * c->n_sup * sizeof *bodies);
    if (!bodies) {
        ftt_fail("oom");
        ft_cell_free(&cell);
        return;
    }
    size_t nb = 0;
    for (int i = -M; i <= M; i++)
        for (size_t j = 0; j < c->n_sup; j++) {
            fm_body *b = &bodies[nb++];
            memset(b, 0, sizeof *b);
            b->n_f = 1;
            b->x[0] = i * P + c->x[j];
            b->xc = b->x[0];
            b->s = c->rigid[j] ? rig : el;
        }
    /* free ends half a period outside the outermost cells, in a free gap for these layouts */
    const fm_model fm = {.rail = rail, .use_expm = theory != FT_BEAM_EULER_BERNOULLI,
                         .x_left = -M * P - 0.5 * (P / (double)c->n_sup),
                         .x_right = (M + 1) * P - 0.5 * (P / (double)c->n_sup), .n_body = nb,
                         .body = bodies};
    rt_worst w;
    rt_worst_init(&w);
    int nonzero = 0;
    for (size_t i = 0; i < c->n_load; i++) {
        double xr[MAXR + 2];
        const size_t nr = c->n_resp + 2;
        for (size_t j = 0; j < c->n_resp; j++)
            xr[j] = c->x_load[i] + c->resp[j];
        xr[c->n_resp] = c->zero_at[0];
        xr[c->n_resp + 1] = c->zero_at[1];
        double complex lib[NF * (MAXR + 2)], wf[MAXR + 2];
        rt_library(&cell, &c->x_load[i], 1, xr, nr, f, NF, 0, lib);
        for (int k = 0; k < NF; k++) {
            if (fm_receptance(&fm, 2 * M_PI * f[k], c->x_load[i], xr, nr, wf) != 0) {
                ftt_fail("%s: finite model at %g Hz", c->name, f[k]);
                continue;
            }
            const double a0 = cabs(lib[k * nr]);
            for (size_t j = 0; j < c->n_resp; j++)
                rt_worst_update(&w, cabs(lib[k * nr + j] - wf[j])
                                        / (a0 * pow(lam1[k], fabs(c->resp[j]) / P)),
                                f[k], "load %.2f resp %+.2f", c->x_load[i], xr[j]);
            for (size_t j = c->n_resp; j < nr; j++)
                if (lib[k * nr + j] != 0.0 || wf[j] != 0.0)
                    nonzero++;
        }
    }
    char name[160];
    snprintf(name, sizeof name, "%s, %s, N=%d periods", c->name, ft_beam_theory_name(theory),
             2 * M + 1);
    rt_worst_report(&w, name, 1e-6);
    if (nonzero)
        ftt_fail("%s: %d responses on rigid supports are not zero", c->name, nonzero);
    /* a load on a rigid support: no response anywhere */
    {
        const double xl = c->zero_at[0];
        const double xr[2] = {xl + 0.3 * P, xl - 2.3 * P};
        double complex a[NF * 2];
        rt_library(&cell, &xl, 1, xr, 2, f, NF, 0, a);
        for (int k = 0; k < NF * 2; k++)
            if (a[k] != 0.0) {
                ftt_fail("%s: load on a rigid support gives a response", c->name);
                break;
            }
    }
    free(bodies);
    ft_cell_free(&cell);
}

int main(void)
{
    const kcase cases[2] = {
        {.name = "all rigid, 0.6 m", .period = 0.6, .n_sup = 1, .rigid = {1},
         .n_load = 2, .x_load = {0.3, 0.17},
         .n_resp = 5, .resp = {0.0, 1.8, -1.8, 6.0, -6.0}, .zero_at = {1.2, -3.0}},
        {.name = "custom 1.8 m: rigid + 2 elastic", .period = 1.8,
         .n_sup = 3, .x = {0.0, 0.6, 1.2}, .rigid = {1},
         .n_load = 3, .x_load = {0.3, 0.6, 1.45},
         .n_resp = 5, .resp = {0.0, 5.4, -5.4, 18.0, -18.0}, .zero_at = {3.6, -5.4}},
    };

    for (int c = 0; c < 2; c++) {
        run(&cases[c], FT_BEAM_EULER_BERNOULLI);
        run(&cases[c], FT_BEAM_TIMOSHENKO);
    }
    return ftt_summary("test_rec_rigid");
}
