/* Complex stopping bands of a supercell of two supports (issue 16, item 1; docs/theory-bands.md,
 * "Passing and stopping bands, band edges"): the classic Timoshenko cell of 0.6 m taken twice
 * (a custom cell of 1.2 m, identical supports at 0.3 and 0.9 m), its pads scaled by s as in
 * test_band_finding's part 4. Its Bloch factor is the classic one squared, so its bands are the
 * classic cell's: the complex stopping bands where the classic cell's two folded waves cross
 * (near 5608.56 and 7723.89 Hz) open with width c s + O(s^2), the same c as the classic cell's.
 * Its interior system has more than DENSE_MAX (24) unknowns at these frequencies, so the dense
 * binary128 condensation declines: the shallow dips are judged on the double S with the
 * quadratic formed in binary128 (cell_quad.c; dhat to ~1e-20, against ~1e-13 in doubles, which
 * lost these bands below s = 1e-4 and 1e-3: 3.6e-8 and 2.7e-7 of f). Checked: found at the
 * default scan for s = 1e-2 .. 3e-6, down to about 1e-9 of f, width / s the same to 1 %, and
 * width / s that of the classic cell at s = 1e-2 to 1 % (the classic cell's own, the dense
 * binary128 path); no band near 9727.54 Hz, where the two waves pass close by without meeting
 * (dhat's minimum is 2.7e-7 s^2 > 0: 2.4e-18 at s = 3e-6, within 1e4 round-offs of this path). */
#include <math.h>
#include <stdio.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;

static int build(double s, int twice, ft_cell *cell)
{
    ft_support c = chain;
    c.pad.stiffness *= s;
    ft_custom_support sp[2] = {{.x = 0.3, .support = c}, {.x = 0.9, .support = c}};
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_layout super = {.kind = FT_LAYOUT_CUSTOM, .period = 1.2, .n_custom = 2, .custom = sp};
    return ft_cell_build(cell, &uic60, &c, NULL, twice ? &super : &classic, NULL, 0) == FT_OK
               ? 0
               : -1;
}

static int bands_of(const ft_cell *cell, ft_bands_result *r)
{
    ft_bands_request rq;
    ft_bands_request_defaults(&rq);
    rq.f_min = 5000.0;
    rq.f_max = 10000.0;
    rq.points = 2;
    ft_bands_plan *p = NULL;
    if (ft_bands_plan_create(&p, cell, &rq) != FT_OK) {
        ftt_fail("bands plan: %s", ft_errmsg());
        return -1;
    }
    const int ok = ft_bands_execute(p, r) == FT_OK;
    if (!ok)
        ftt_fail("bands: %s", ft_bands_errmsg(p));
    ft_bands_plan_destroy(p);
    return ok ? 0 : -1;
}

/* The stopping band within 1 Hz of fc in r, NULL if none. */
static const ft_band *stop_near(const ft_bands_result *r, double fc)
{
    const ft_band *b = NULL;
    for (size_t k = 0; k < r->n_bands; k++)
        if (r->bands[k].kind == FT_BAND_STOP && fabs(r->bands[k].f_lo_hz - fc) < 1.0)
            b = &r->bands[k];
    return b;
}

int main(void)
{
    enum { NS = 5 };
    const double sv[NS] = {1e-2, 1e-3, 1e-4, 1e-5, 3e-6};
    const double fc[2] = {5608.5566, 7723.8869}, f_pass = 9727.535;
    double ratio0[2] = {0}, narrowest[2] = {1.0, 1.0};
    for (int e = -1; e < NS; e++) {
        const double s = sv[e < 0 ? 0 : e];
        ft_cell cell;
        ft_bands_result r;
        if (build(s, e >= 0, &cell) != 0 || bands_of(&cell, &r) != 0) {
            ftt_fail("s = %g: cell or bands", s);
            return ftt_summary("band_quad_supercell");
        }
        if (!ftt_require("close pass", stop_near(&r, f_pass) == NULL, "no band invented"))
            printf("    s = %g: a stopping band near %g Hz\n", s, f_pass);
        for (int g = 0; g < 2; g++) {
            const ft_band *b = stop_near(&r, fc[g]);
            if (!ftt_require("complex band", b != NULL, "found at the default scan")) {
                printf("    s = %g%s: no stopping band near %g Hz\n", s, e < 0 ? " (classic)" : "",
                       fc[g]);
                continue;
            }
            const double w = b->f_hi_hz - b->f_lo_hz, mid = 0.5 * (b->f_lo_hz + b->f_hi_hz);
            printf("  s = %g%s: band %.12f - %.12f Hz, width %.3g of f\n", s,
                   e < 0 ? " (classic)" : "", b->f_lo_hz, b->f_hi_hz, w / mid);
            if (e < 0) {
                ratio0[g] = w / s;
                continue;
            }
            narrowest[g] = fmin(narrowest[g], w / mid);
            ftt_rel("supercell band width / s against the classic cell's", w / s, ratio0[g], 1e-2);
        }
        ft_bands_result_free(&r);
        ft_cell_free(&cell);
    }
    for (int g = 0; g < 2; g++) {
        printf("  supercell band near %g Hz: found down to a width of %.2g of f\n", fc[g],
               narrowest[g]);
        ftt_le("narrowest complex band found (relative width)", narrowest[g], 1.2e-9);
    }
    return ftt_summary("band_quad_supercell");
}
