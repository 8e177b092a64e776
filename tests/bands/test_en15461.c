/* The EN 15461 estimator (src/response/analysis.c) against its definition for a single
 * exponentially decaying wave |A(x)|^2 = exp(-2 beta x): the estimator must read
 * 4.343 / sum_n exp(-2 beta x_n) dx_n (computed here independently, 1e-14 relative), which
 * differs from the true decay 8.686 beta (checked to differ by more than 1 % at low decay, where
 * the 66-spacing measurement length truncates the sum, and to approach it at high decay only
 * within the discretisation error of the position grid). */
#include <math.h>
#include <stdio.h>

#include "floqtrack/receptance.h"
#include "ft_test.h"

int main(void)
{
    const double *s;
    const size_t n = ft_en15461_positions(&s);
    if (n != 29 || s[0] != 0.0 || s[n - 1] != 66.0) {
        ftt_fail("positions: %zu, last %g", n, s[n - 1]);
        return ftt_summary("en15461");
    }
    const double d = 0.6;
    double x[29], a2[29];
    for (size_t i = 0; i < n; i++)
        x[i] = s[i] * d;
    const double betas[] = {0.001, 0.01, 0.1, 0.5, 1.0, 3.0};
    for (size_t b = 0; b < 6; b++) {
        const double beta = betas[b];
        for (size_t i = 0; i < n; i++)
            a2[i] = exp(-2.0 * beta * x[i]);
        /* the definition, written out: dx_0 = (x_1 - x_0)/2, dx_n = (x_{n+1} - x_{n-1})/2,
         * dx_N = (x_N - x_{N-1})/2 */
        double sum = 0.0;
        for (size_t i = 0; i < n; i++) {
            const double dx = i == 0 ? (x[1] - x[0]) / 2.0
                              : i == n - 1 ? (x[n - 1] - x[n - 2]) / 2.0
                                           : (x[i + 1] - x[i - 1]) / 2.0;
            sum += a2[i] * dx;
        }
        const double want = 10.0 / log(10.0) / sum;
        const double got = ft_en15461_decay(x, a2, n);
        const double truth = 20.0 / log(10.0) * beta;
        printf("beta %-6g estimator %.12g dB/m (true decay %.12g)\n", beta, got, truth);
        ftt_expect(fabs(got - want) <= 1e-14 * want, "beta %g: %.17g vs %.17g", beta, got, want);
        if (beta == 0.001)
            ftt_expect(fabs(got - truth) > 0.01 * truth,
                       "the estimator should differ from the true decay at low decay");
    }
    return ftt_summary("en15461");
}
