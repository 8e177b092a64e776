/* One missing sleeper on the classic track (issue 16 item 3) against the independent LONG
 * FINITE MODEL of rtest.c with that support removed.
 *
 * On a classic track (one support per cell) the defect segment of a load above the missing
 * sleeper is one cell without any support: the plan refused it ("the defects remove every
 * support of the segment"); the segment now extends itself with regular cells. The finite
 * model: 2M + 1 supports at j d (d = 0.6 m, j = -M..M) without the one at 0, free rail ends at
 * -+(M + 1/2) d. As in test_rec_finite.c its only difference from the infinite track is the
 * reflection at the free ends, which returns to the response with the extra attenuation
 * rho = |lambda_1|^(2 (x_right - max(x_load, x_resp)) / d) + |lambda_1|^(2 (min - x_left) / d)
 * (lambda_1 the least attenuated Bloch wave per period of the regular track; the defect only
 * scatters the returning wave, |R| <= 2 bounds both): err <= 10 rho + 1e-10 at every frequency
 * (1e-10: round-off of two exact methods), and at M = 1600 (960 m each side) every frequency
 * 10 Hz - 5 kHz has 10 rho < 1e-10 (Timoshenko and Euler-Bernoulli rails). Loads above the
 * missing sleeper (x = 0) and at the middle of the doubled span (0.3 m), responses there and 3
 * and 10 spans away. `floqtrack check` of such a study is in tests/cli/run_studies.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define D_SP 0.6
#define M_HALF 1600
#define NF 40
#define NR 6

static const double x_load[2] = {0.0, 0.3};
static const double x_resp[NR] = {0.0, 0.3, 1.8, -1.8, 6.0, -5.7};

static void compare(ft_beam_theory theory)
{
    const ft_rail rail = ftt_uic60(theory);
    const ft_support chain = ftt_chain();
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = D_SP};
    ft_cell cell = ftt_cell_or_exit(&rail, &chain, NULL, &lay);
    const ft_defect def = {.sleeper = 0, .kind = FT_DEFECT_MISSING};
    CHECK(fabs(ft_sleeper_x(&cell, 0)) < 1e-12);
    ft_floquet *fq = NULL;
    if (ft_floquet_create(&fq, &cell, NULL) != FT_OK) {
        ftt_fail("floquet: %s", ft_errmsg());
        ft_cell_free(&cell);
        return;
    }
    fm_body *bodies = malloc(2 * M_HALF * sizeof *bodies);
    size_t nb = 0;
    for (int j = -M_HALF; j <= M_HALF; j++) {
        if (j == 0)
            continue; /* the missing sleeper */
        fm_body *b = &bodies[nb++];
        memset(b, 0, sizeof *b);
        b->n_f = 1;
        b->x[0] = j * D_SP;
        b->xc = b->x[0];
        b->s = chain;
    }
    const fm_model fm = {.rail = rail, .use_expm = theory != FT_BEAM_EULER_BERNOULLI,
                         .x_left = -(M_HALF + 0.5) * D_SP, .x_right = (M_HALF + 0.5) * D_SP,
                         .n_body = nb, .body = bodies};
    rt_worst w;
    rt_worst_init(&w);
    double worst_bound = 0.0;
    for (int l = 0; l < 2; l++) {
        ft_receptance_plan *p = NULL;
        if (ft_receptance_plan_create_defects(&p, &cell, &def, 1, &x_load[l], 1, x_resp, NR,
                                              5000.0) != FT_OK) {
            ftt_fail("%s: one missing sleeper, load at %g m: %s", ft_beam_theory_name(theory),
                     x_load[l], ft_errmsg());
            continue;
        }
        for (int k = 0; k < NF; k++) {
            const double f = ftt_logspace(10.0, 5000.0, k, NF), om = 2.0 * M_PI * f;
            ft_bloch_wave bw[2];
            double complex a[NR], b[NR];
            if (ft_floquet_solve(fq, om, 0, bw) != FT_OK || ft_receptance_eval(p, om, 0, a) != FT_OK
                || fm_receptance(&fm, om, x_load[l], x_resp, NR, b) != 0) {
                ftt_fail("at %g Hz: %s", f, ft_errmsg());
                continue;
            }
            const double lam1 = exp(creal(bw[0].mu));
            for (int r = 0; r < NR; r++) {
                const double hi = fmax(x_load[l], x_resp[r]), lo = fmin(x_load[l], x_resp[r]);
                const double rho = pow(lam1, 2.0 * (fm.x_right - hi) / D_SP)
                                   + pow(lam1, 2.0 * (lo - fm.x_left) / D_SP);
                const double bound = 10.0 * rho + 1e-10;
                worst_bound = fmax(worst_bound, 10.0 * rho);
                const double e = rt_relerr(a[r], b[r]);
                rt_worst_update(&w, e / bound, f, "load %g, response %g (err %.2e)", x_load[l],
                                x_resp[r], e);
            }
        }
        ft_receptance_plan_destroy(p);
    }
    char name[96];
    snprintf(name, sizeof name, "%s: missing sleeper vs finite track (err / bound)",
             ft_beam_theory_name(theory));
    rt_worst_report(&w, name, 1.0);
    ftt_le("end reflection bound 10 rho at M = 1600", worst_bound, 1e-10);
    free(bodies);
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
}

int main(void)
{
    compare(FT_BEAM_TIMOSHENKO);
    compare(FT_BEAM_EULER_BERNOULLI);
    return ftt_summary("rec_missing");
}
