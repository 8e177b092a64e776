/* tests/util — the adaptive Gauss-Kronrod quadrature of src/util/quadrature.h:
 * - the 7/15 constants: K15 integrates x^d on [-1, 1] exactly for d <= 22 and G7 for d <= 13
 *   (to 4e-16); both must fail one degree above (K15 at d = 24: 5.7e-9, G7 at d = 14: 1.9e-4;
 *   asserted > 1e-12, far above round-off), so the check can tell a wrong constant;
 * - one vector integral of three components on [-1, 1] with rtol 1e-12 on the first: the
 *   Lorentzian 1 / (x^2 + eps^2), eps = 1e-3 (2 atan(1 / eps) / eps: adaptivity), e^{5 i x}
 *   (2 sin 5 / 5) and x^2 (2 / 3): each to 1e-11 relative, the error estimate at least the
 *   true error of the main component and within the target;
 * - a decaying exponential over a long range, Int_0^40 e^{-x} = 1 - e^{-40}, to 1e-12;
 * - two nested integrals on two workspaces: Int_0^1 Int_0^1 e^{x y} dy dx = Ein(1)
 *   = 1.3179021514544038 (sum of 1 / (n n!)) to 1e-12;
 * - a panel limit that is reached is reported as not converged; empty panels are skipped;
 *   an integrand's error status is returned. */
#include <math.h>

#include "ft_test.h"
#include "util/quadrature.h"

static double powi(double x, int d)
{
    double r = 1.0;
    for (int i = 0; i < d; i++)
        r *= x;
    return r;
}

static void test_rule(void)
{
    const double *xk, *wk, *wg;
    ft__quad_gk15_rule(&xk, &wk, &wg);
    double worst_k = 0.0, worst_g = 0.0;
    double fail_k = 0.0, fail_g = 0.0;
    for (int d = 0; d <= 24; d++) {
        double K = wk[7] * powi(xk[7], d), G = wg[3] * powi(xk[7], d);
        for (int j = 0; j < 7; j++) {
            const double v = powi(xk[j], d) + powi(-xk[j], d);
            K += wk[j] * v;
            if (j & 1)
                G += wg[j / 2] * v;
        }
        const double exact = d % 2 ? 0.0 : 2.0 / (d + 1);
        if (d <= 22)
            worst_k = fmax(worst_k, fabs(K - exact));
        if (d == 24)
            fail_k = fabs(K - exact);
        if (d <= 13)
            worst_g = fmax(worst_g, fabs(G - exact));
        if (d == 14)
            fail_g = fabs(G - exact);
    }
    ftt_le("K15 exact for x^d, d <= 22", worst_k, 4e-16);
    ftt_le("G7 exact for x^d, d <= 13", worst_g, 4e-16);
    ftt_check(fail_k > 1e-12 && fail_g > 1e-12,
              "one degree more is not integrated exactly (K15 d 24: %.2g, G7 d 14: %.2g)",
              fail_k, fail_g);
}

static ft_status f_three(void *ctx, double x, double complex *out)
{
    const double e = *(const double *)ctx;
    out[0] = 1.0 / (x * x + e * e);
    out[1] = cexp(5.0 * I * x);
    out[2] = x * x;
    return FT_OK;
}

static ft_status f_exp(void *ctx, double x, double complex *out)
{
    (void)ctx;
    out[0] = exp(-x);
    return FT_OK;
}

typedef struct nested {
    double x;           /* the outer abscissa */
    ft__quad_ws *inner; /* the inner integral's workspace */
} nested;

static ft_status f_inner(void *ctx, double y, double complex *out)
{
    out[0] = exp(((const nested *)ctx)->x * y);
    return FT_OK;
}

static ft_status f_outer(void *ctx, double x, double complex *out)
{
    nested *c = ctx;
    c->x = x;
    const double e[2] = {0.0, 1.0};
    const ft__quad_target t = {.rtol = 1e-14};
    ft__quad_out q;
    out[0] = 0.0;
    return ft__quad_adaptive(c->inner, f_inner, c, 1, e, 2, &t, out, &q);
}

static ft_status f_fail(void *ctx, double x, double complex *out)
{
    (void)ctx;
    out[0] = x;
    return x > 0.5 ? FT_ERR_NUMERIC : FT_OK;
}

static void test_adaptive(void)
{
    ft__quad_ws ws, w2;
    if (ft__quad_ws_init(&ws, 3) != FT_OK || ft__quad_ws_init(&w2, 1) != FT_OK) {
        ftt_fail("workspace");
        return;
    }
    const double eps = 1e-3;
    const double edges[4] = {-1.0, 0.0, 0.0, 1.0}; /* the empty middle panel is skipped */
    const ft__quad_target t = {.main = 0, .rtol = 1e-12};
    double complex r[3] = {0.0, 0.0, 0.0};
    ft__quad_out q;
    ft_status st = ft__quad_adaptive(&ws, f_three, (void *)&eps, 3, edges, 4, &t, r, &q);
    const double ex0 = 2.0 * atan(1.0 / eps) / eps;
    ftt_check(st == FT_OK && q.converged, "three components: converged");
    ftt_close("Lorentzian 1 / (x^2 + 1e-6)", creal(r[0]), ex0, 1e-11, 0.0);
    ftt_close_c("e^{5 i x}", r[1], 2.0 * sin(5.0) / 5.0, 1e-11, 1.0);
    ftt_close("x^2", creal(r[2]), 2.0 / 3.0, 1e-11, 0.0);
    ftt_check(q.err >= fabs(creal(r[0]) - ex0) && q.err <= 1e-12 * ex0,
              "error estimate %.3g >= true error %.3g, <= target", q.err,
              fabs(creal(r[0]) - ex0));
    const double e01[2] = {0.0, 1.0}, e40[2] = {0.0, 40.0};
    const ft__quad_target t2 = {.rtol = 1e-13};
    r[0] = 0.0;
    st = ft__quad_adaptive(&ws, f_exp, NULL, 1, e40, 2, &t2, r, &q);
    ftt_close("e^-x on [0, 40]", creal(r[0]), -expm1(-40.0), 1e-12, 0.0);
    nested c = {0.0, &w2};
    const ft__quad_target t3 = {.rtol = 1e-13};
    r[0] = 0.0;
    st = ft__quad_adaptive(&ws, f_outer, &c, 1, e01, 2, &t3, r, &q);
    double ein = 0.0, fact = 1.0;
    for (int n = 1; n < 30; n++) {
        fact *= n;
        ein += 1.0 / (n * fact);
    }
    ftt_check(st == FT_OK, "nested integrals run");
    ftt_close("Int Int e^{x y} = Ein(1) (nested, two workspaces)", creal(r[0]), ein, 1e-12, 0.0);
    const ft__quad_target t4 = {.rtol = 1e-14, .max_intervals = 4};
    r[0] = 0.0;
    st = ft__quad_adaptive(&ws, f_three, (void *)&eps, 3, edges, 4, &t4, r, &q);
    ftt_check(st == FT_OK && !q.converged, "a panel limit of 4 is reported as not converged");
    st = ft__quad_adaptive(&ws, f_fail, NULL, 1, e01, 2, &t2, r, &q);
    ftt_check(st == FT_ERR_NUMERIC, "the integrand's error is returned (%s)",
              ft_status_string(st));
    ft__quad_ws_free(&ws);
    ft__quad_ws_free(&w2);
}

int main(void)
{
    test_rule();
    test_adaptive();
    return ftt_summary("test_quadrature");
}
