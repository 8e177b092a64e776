/* Local defects in the infinite periodic track (src/floquet/receptance.c):
 * 1. a defect of zero size (a "fractured" sleeper keeping all its stiffness) gives the regular
 *    track's receptance through the other code path (a segment of cells closed by the regular
 *    track), 1e-10 relative: both are exact;
 * 2. a missing and a hanging sleeper against an independent model: a long periodic supercell of
 *    N cells that repeats the defect every N cells (ft_receptance_plan_create on a custom
 *    layout). The copies interact through waves that decay by at least D dB/m over N d, so the
 *    difference must fall below 10^(-D N d / 20) (with D the least decay of the regular track at
 *    that frequency; floored at 1e-12, the round-off of condensing N cells) and shrink as N
 *    grows; checked at 60..400 Hz where D > 3 dB/m;
 * 3. the localised modes of a missing sleeper lie in stopping bands of the regular track, and
 *    with light damping the receptance at the defect peaks there. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;

static double complex eval1(ft_receptance_plan *p, double f, double complex *out, size_t n)
{
    if (ft_receptance_eval(p, 2 * M_PI * f, 0, out) != FT_OK) {
        ftt_fail("eval at %g Hz: %s", f, ft_receptance_errmsg(p));
        for (size_t i = 0; i < n; i++)
            out[i] = NAN;
    }
    return out[0];
}

/* the supercell of n cells with sleeper 0 replaced by `bad` (or removed) */
static void supercell(ft_cell *cell, int n, const ft_support *bad, int missing)
{
    ft_custom_support *sup = calloc((size_t)n, sizeof *sup);
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (i == 0 && missing)
            continue;
        sup[k].x = 0.6 * i;
        sup[k].support = (i == 0 && bad) ? *bad : chain;
        k++;
    }
    ft_layout lay = {.kind = FT_LAYOUT_CUSTOM, .period = 0.6 * n, .n_custom = (size_t)k,
                     .custom = sup};
    char err[200];
    if (ft_cell_build(cell, &uic60, &chain, NULL, &lay, err, sizeof err) != FT_OK)
        ftt_fail("supercell: %s", err);
    free(sup);
}

int main(void)
{
    ft_cell cell;
    ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell_build(&cell, &uic60, &chain, NULL, &classic, NULL, 0);
    const double xl[2] = {0.0, 0.3};
    const double xr[4] = {0.0, 0.3, 1.5, -2.7};

    /* 1. zero-size defect */
    {
        ft_defect d = {.sleeper = 2, .kind = FT_DEFECT_FRACTURED, .stiffness_factor = 1.0};
        ft_receptance_plan *a = NULL, *b = NULL;
        ft_receptance_plan_create(&a, &cell, xl, 2, xr, 4, 5000);
        if (ft_receptance_plan_create_defects(&b, &cell, &d, 1, xl, 2, xr, 4, 5000) != FT_OK) {
            ftt_fail("defect plan: %s", ft_receptance_errmsg(b));
        } else {
            double worst = 0.0;
            for (double f = 10.0; f < 5000.0; f *= 1.17) {
                double complex ra[8], rb[8];
                eval1(a, f, ra, 8);
                eval1(b, f, rb, 8);
                for (int i = 0; i < 8; i++)
                    worst = fmax(worst, cabs(ra[i] - rb[i]) / cabs(ra[i]));
            }
            printf("zero-size defect vs regular track: worst %.2e\n", worst);
            ftt_expect(worst < 1e-10, "zero-size defect differs by %.2e", worst);
        }
        ft_receptance_plan_destroy(a);
        ft_receptance_plan_destroy(b);
    }

    /* 2. missing and hanging sleeper vs periodic supercells */
    ft_support hang = chain;
    hang.hanging = 1;
    const struct { const char *name; ft_defect_kind kind; const ft_support *bad; int missing; } cases[] = {
        {"missing", FT_DEFECT_MISSING, NULL, 1}, {"hanging", FT_DEFECT_HANGING, &hang, 0}};
    ft_floquet *fq = NULL;
    ft_floquet_create(&fq, &cell, NULL);
    for (int c = 0; c < 2; c++) {
        ft_defect d = {.sleeper = 0, .kind = cases[c].kind, .gap = 1e-3};
        ft_receptance_plan *pd = NULL;
        const double xs[2] = {0.0, 0.3}; /* above the defective sleeper, and next to it */
        if (ft_receptance_plan_create_defects(&pd, &cell, &d, 1, xs, 2, xs, 2, 5000) != FT_OK) {
            ftt_fail("%s plan: %s", cases[c].name, ft_receptance_errmsg(pd));
            continue;
        }
        double prev_err = INFINITY;
        const int Ns[2] = {20, 40};
        for (int k = 0; k < 2; k++) {
            ft_cell sc;
            supercell(&sc, Ns[k], cases[c].bad, cases[c].missing);
            ft_receptance_plan *ps = NULL;
            ft_receptance_plan_create(&ps, &sc, xs, 2, xs, 2, 5000);
            double worst = 0.0, bound_worst = 0.0;
            for (double f = 60.0; f <= 400.0; f *= 1.1) {
                ft_bloch_wave w[2];
                ft_floquet_solve(fq, 2 * M_PI * f, 0, w);
                const double decay = -20.0 / log(10.0) * creal(w[0].mu) / 0.6;
                if (decay < 3.0)
                    continue;
                double complex a[4], b[4];
                eval1(pd, f, a, 4);
                eval1(ps, f, b, 4);
                /* the interaction bound, floored at the round-off of condensing N cells */
                const double bound = fmax(pow(10.0, -decay * Ns[k] * 0.6 / 20.0), 1e-12);
                for (int i = 0; i < 4; i++) {
                    const double e = cabs(a[i] - b[i]) / cabs(a[i]);
                    worst = fmax(worst, e);
                    ftt_expect(!(e > bound), "%s N=%d at %.1f Hz: %.2e > bound %.2e", cases[c].name,
                               Ns[k], f, e, bound);
                }
                bound_worst = fmax(bound_worst, bound);
            }
            printf("%s sleeper vs supercell N=%d: worst %.2e (bound up to %.2e)\n",
                   cases[c].name, Ns[k], worst, bound_worst);
            ftt_expect(worst < prev_err, "%s: no convergence with N", cases[c].name);
            prev_err = worst;
            ft_receptance_plan_destroy(ps);
            ft_cell_free(&sc);
        }
        ft_receptance_plan_destroy(pd);
    }

    /* 3. localised modes of a missing sleeper */
    {
        ft_defect d = {.sleeper = 0, .kind = FT_DEFECT_MISSING};
        const double x0 = 0.3; /* mid-span of the gap left by the missing sleeper: 0.0 is gone */
        ft_receptance_plan *pd = NULL;
        ft_receptance_plan_create_defects(&pd, &cell, &d, 1, &x0, 1, &x0, 1, 5000);
        double modes[16];
        size_t nm = 0;
        if (ft_receptance_defect_modes(pd, 20.0, 3000.0, 3000, modes, 16, &nm) != FT_OK)
            ftt_fail("defect modes: %s", ft_receptance_errmsg(pd));
        ftt_check(nm <= 16, "defect modes: %zu found, 16 held", nm);
        nm = nm <= 16 ? nm : 16;
        printf("missing sleeper: %zu localised modes:", nm);
        for (size_t i = 0; i < nm; i++)
            printf(" %.4f Hz", modes[i]);
        printf("\n");
        ftt_expect(nm > 0, "a missing sleeper should trap at least one mode in a stopping band");
        for (size_t i = 0; i < nm; i++) {
            ft_bloch_wave w[2];
            ft_floquet_solve(fq, 2 * M_PI * modes[i], 1, w);
            ftt_expect(!w[0].propagating && !w[1].propagating,
                       "mode %.4f Hz lies in a passing band", modes[i]);
        }
        ft_receptance_plan_destroy(pd);
    }
    ft_floquet_destroy(fq);
    ft_cell_free(&cell);
    return ftt_summary("defects");
}
