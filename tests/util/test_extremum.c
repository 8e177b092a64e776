/* tests/util — the extremum refinement (src/util/extremum.h) on functions whose extremum is
 * known in closed form, to 1e-10 relative in the abscissa:
 * - the resonance peak of a one-degree-of-freedom oscillator, |H(f)| = 1 / |k - m w^2 + i c w|,
 *   w = 2 pi f, at f_peak = f_n sqrt(1 - 2 zeta^2) (the minimum of |k - m w^2 + i c w|^2 over
 *   w^2), damping ratios 1e-3 .. 0.4; and the minimum of the dynamic stiffness |k - m w^2 +
 *   i c w| at the same frequency. The bracket is the best point of a 101-point grid over
 *   0.5 .. 1.5 f_n and its neighbours, as the receptance analysis hands it over;
 * - x e^{-x} (maximum at 1: asymmetric, f''' != 0, so the bias of a plain three-point parabola
 *   is present), cosh(x - sqrt 2) (minimum 1 at sqrt 2: flat, noise-limited), (x - pi)^2 (1 + x)
 *   (minimum 0 at pi: no noise floor, Brent's comparisons alone resolve it);
 * - two Lorentzian peaks 0.3 apart, 1 / ((x - 1)^2 + 0.01) + 0.5 / ((x - 1.3)^2 + 0.01): the
 *   first is skewed by the second on a length shorter than its own width (the three-point
 *   parabola's bias is not the one l predicts); the reference is the root of the analytic
 *   derivative by bisection (well conditioned: f'' != 0 there), 1e-10;
 * - a function with a stated relative noise of 1e-9 (a Gaussian peak of width s times
 *   1 + 1e-9 u(x), u a deterministic pseudo-random sequence in [-1, 1]): the abscissa to
 *   within 50 l e^(4/5) = 3e-6 s, l = s the peak's own length (the error the header states; a
 *   comparison search would be limited to l sqrt(2 e) = 4.5e-5 s);
 * - an error status of the function stops the search and is returned.
 * The 1e-10 bound is the target of the callers (resonance frequencies); golden-section search
 * reached only 4.9e-10 at zeta = 0.1 and 2.2e-8 on x e^{-x} (flat tops: comparisons of values
 * cannot resolve an extremum closer than l sqrt(2 eps)). */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ft_test.h"
#include "util/extremum.h"

typedef struct sdof {
    double m, k, c;
    int stiffness; /* 1: |k - m w^2 + i c w| instead of its inverse */
} sdof;

static ft_status f_sdof(void *ctx, double f, double *v)
{
    const sdof *s = ctx;
    const double w = 2.0 * FTT_PI * f;
    const double d = cabs(s->k - s->m * w * w + I * s->c * w);
    *v = s->stiffness ? d : 1.0 / d;
    return FT_OK;
}

/* The closed-form test functions, f(x) by name. */
typedef struct closed {
    double (*f)(double x);
} closed;

static double xexp(double x) { return x * exp(-x); }
static double cosh_shifted(double x) { return cosh(x - sqrt(2.0)); }
static double square_cubic(double x) { return (x - FTT_PI) * (x - FTT_PI) * (1.0 + x); }
static double two_peaks(double x)
{
    return 1.0 / ((x - 1.0) * (x - 1.0) + 0.01) + 0.5 / ((x - 1.3) * (x - 1.3) + 0.01);
}

static ft_status f_closed(void *ctx, double x, double *v)
{
    *v = ((const closed *)ctx)->f(x);
    return FT_OK;
}

static double two_peaks_slope(double x)
{
    const double a = (x - 1.0) * (x - 1.0) + 0.01, b = (x - 1.3) * (x - 1.3) + 0.01;
    return -2.0 * (x - 1.0) / (a * a) - (x - 1.3) / (b * b);
}

/* A Gaussian peak at 3 of width 0.01, with a deterministic relative noise of 1e-9. */
static ft_status f_noisy(void *ctx, double x, double *v)
{
    (void)ctx;
    uint64_t h;
    memcpy(&h, &x, sizeof h);
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    const double u = (double)(h >> 11) / 9007199254740992.0 * 2.0 - 1.0;
    const double d = (x - 3.0) / 0.01;
    *v = exp(-0.5 * d * d) * (1.0 + 1e-9 * u);
    return FT_OK;
}

static ft_status f_fails(void *ctx, double x, double *v)
{
    int *calls = ctx;
    *v = -(x - 1.0) * (x - 1.0);
    return ++*calls >= 3 ? FT_ERR_NUMERIC : FT_OK;
}

/* The best point of an n-point grid over [lo, hi] and its neighbours, then the refinement. */
static double refine_on_grid(ft__fn1 f, void *ctx, double lo, double hi, int n, int sign,
                             double noise, ft__extremum_result *r)
{
    int best = 1;
    double vb = 0.0;
    for (int i = 1; i + 1 < n; i++) {
        double v;
        f(ctx, lo + (hi - lo) * i / (n - 1), &v);
        if (i == 1 || sign * v > sign * vb) {
            vb = v;
            best = i;
        }
    }
    const double h = (hi - lo) / (n - 1), x0 = lo + h * best;
    const ft__extremum_opts o = {.sign = sign, .rel_tol = 1e-10, .noise = noise};
    if (ft__extremum(f, ctx, x0 - h, x0 + h, x0, vb, &o, r) != FT_OK)
        return NAN;
    return r->x;
}

static void test_sdof(void)
{
    const double zetas[] = {1e-3, 0.01, 0.05, 0.1, 0.2, 0.4};
    const double fn = 100.0, m = 1.0, k = m * pow(2.0 * FTT_PI * fn, 2.0);
    for (size_t i = 0; i < sizeof zetas / sizeof *zetas; i++) {
        const double z = zetas[i];
        const double fpk = fn * sqrt(1.0 - 2.0 * z * z);
        for (int stiff = 0; stiff < 2; stiff++) {
            sdof s = {m, k, 2.0 * z * m * 2.0 * FTT_PI * fn, stiff};
            ft__extremum_result r;
            const double x = refine_on_grid(f_sdof, &s, 0.5 * fn, 1.5 * fn, 101,
                                            stiff ? -1 : 1, 0.0, &r);
            char what[96];
            snprintf(what, sizeof what, "SDOF zeta %g: %s at f_n sqrt(1 - 2 zeta^2) (%zu evals)",
                     z, stiff ? "|k - m w^2 + i c w| minimum" : "|H| peak", r.n_eval);
            ftt_close(what, x, fpk, 1e-10, 0.0);
        }
    }
}

static void test_closed_forms(void)
{
    ft__extremum_result r;
    closed c = {xexp};
    double x = refine_on_grid(f_closed, &c, 0.0, 3.0, 31, 1, 0.0, &r);
    ftt_close("x e^-x: maximum at 1", x, 1.0, 1e-10, 0.0);
    ftt_close("x e^-x: f at the maximum 1/e", r.fx, exp(-1.0), 1e-15, 0.0);
    c.f = cosh_shifted;
    x = refine_on_grid(f_closed, &c, 0.0, 3.0, 31, -1, 0.0, &r);
    ftt_close("cosh(x - sqrt 2): minimum at sqrt 2", x, sqrt(2.0), 1e-10, 0.0);
    c.f = square_cubic;
    x = refine_on_grid(f_closed, &c, 0.0, 5.0, 21, -1, 0.0, &r);
    ftt_close("(x - pi)^2 (1 + x): minimum 0 at pi", x, FTT_PI, 1e-10, 0.0);
    ftt_check(!r.polished, "(x - pi)^2 (1 + x): no noise floor, Brent alone (%zu evals)",
              r.n_eval);
    double lo = 0.95, hi = 1.1; /* f' > 0 at lo, < 0 at hi */
    for (int i = 0; i < 200 && hi - lo > 1e-16; i++) {
        const double m = 0.5 * (lo + hi);
        if (two_peaks_slope(m) > 0.0)
            lo = m;
        else
            hi = m;
    }
    c.f = two_peaks;
    x = refine_on_grid(f_closed, &c, 0.5, 1.2, 36, 1, 0.0, &r);
    ftt_close("two Lorentzians: the skewed first peak (root of f')", x, 0.5 * (lo + hi), 1e-10,
              0.0);
    x = refine_on_grid(f_noisy, NULL, 2.9, 3.1, 41, 1, 1e-9, &r);
    ftt_close("Gaussian peak with 1e-9 noise: within 50 l e^(4/5) (l = 0.01)", x, 3.0,
              50.0 * 0.01 * pow(1e-9, 0.8) / 3.0, 0.0);
    int calls = 0;
    const ft__extremum_opts o = {.sign = 1, .rel_tol = 1e-10};
    const ft_status st = ft__extremum(f_fails, &calls, 0.0, 2.0, 0.9, NAN, &o, &r);
    ftt_check(st == FT_ERR_NUMERIC && calls == 3, "a failing function stops the search (%s)",
              ft_status_string(st));
}

int main(void)
{
    test_sdof();
    test_closed_forms();
    return ftt_summary("test_extremum");
}
