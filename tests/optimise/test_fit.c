/* tests/optimise — calibration (ft_fit) against synthetic measurements computed by floqtrack
 * itself with known parameters.
 *
 *  1. Without noise the five parameters of the support chain (pad and ballast stiffness and
 *     loss factors, sleeper mass) come back from a point receptance above a support at 150
 *     frequencies (30 Hz - 2 kHz), started 20-60 % away: to 1e-6 relative (the residual is exact
 *     to ~1e-13, the fit's tolerance 1e-10 in normalised coordinates).
 *  2. With 1 % complex noise (A (1 + 0.01 (g1 + i g2)), g Gaussian, fixed seeds) the parameters
 *     come back within their reported standard errors as they should: over 24 noise seeds the
 *     z-scores (estimate - truth) / standard error of the five parameters have mean within
 *     3 / sqrt(120) of 0 and a mean square inside the 0.1 %-99.9 % range of chi^2(120) / 120
 *     (0.63 ... 1.47): a test of the Jacobian standard errors, not only of the estimates.
 *  3. A decay rate fit: the pad stiffness from EN 15461 decay rates in the one-third octave
 *     bands 250 Hz - 2 kHz, noise-free: 1e-6.
 *  4. Bad specs: too few residuals, a derivative-based algorithm.
 * Usage: test_fit STUDIES_DIR
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static char study[1024];

static const char *const paths[5] = {"support.pad.stiffness", "support.ballast.stiffness",
                                     "support.pad.loss_factor", "support.ballast.loss_factor",
                                     "support.sleeper.mass"};
static const double truth[5] = {120e6, 50e6, 0.25, 1.0, 140.0}; /* classic.yaml's own values */
static const double start[5] = {180e6, 35e6, 0.15, 0.6, 190.0};

enum { NF = 150 };

/* The point receptance above a support at the true parameters (the study as it is). */
static int synthetic(double *f, double complex *a)
{
    ft_study_set set;
    ft_diag diag;
    if (ft_study_load(study, NULL, 0, &set, &diag) != FT_OK)
        return -1;
    ft_cell cell;
    char err[256];
    int rc = ft_study_build_cell(&set.cases[0].study, &cell, err, sizeof err) == FT_OK ? 0 : -1;
    ft_receptance_plan *plan = NULL;
    const ft_position at = {FT_POS_SUPPORT, 0.0};
    const double x = rc == 0 ? ft_position_x(&cell, &at) : 0.0;
    if (rc == 0 && ft_receptance_plan_create(&plan, &cell, &x, 1, &x, 1, 2000.0) != FT_OK)
        rc = -1;
    for (int k = 0; rc == 0 && k < NF; k++) {
        f[k] = 30.0 * pow(2000.0 / 30.0, (double)k / (NF - 1));
        rc = ft_receptance_eval(plan, 2.0 * FTT_PI * f[k], 0, &a[k]) == FT_OK ? 0 : -1;
    }
    ft_receptance_plan_destroy(plan);
    if (rc == 0 || plan)
        ft_cell_free(&cell);
    ft_study_set_free(&set);
    return rc;
}

static void spec_init(ft_fit_spec *s, double *f, double complex *a)
{
    memset(s, 0, sizeof *s);
    s->n_parameters = 5;
    for (int i = 0; i < 5; i++) {
        ft_opt_variable *v = &s->parameters[i];
        snprintf(v->path, sizeof v->path, "%s", paths[i]);
        v->lower = truth[i] / 4.0;
        v->upper = truth[i] * 4.0;
        v->log = 1;
        v->start = start[i];
    }
    s->n_data = 1;
    ft_measured *m = &s->data[0];
    snprintf(m->file, sizeof m->file, "synthetic");
    m->kind = FT_MEASURED_RECEPTANCE;
    m->n = NF;
    m->f_hz = f;
    m->receptance = a;
    m->load_at.kind = FT_POS_SUPPORT;
}

/* xorshift64* (ftt_uniform) and Box-Muller: reproducible Gaussian noise. */
static uint64_t rng_state;
static double gauss(void)
{
    return sqrt(-2.0 * log(ftt_uniform(&rng_state))) * cos(2.0 * FTT_PI * ftt_uniform(&rng_state));
}

static void noise_free(const double *f, const double complex *a0)
{
    double complex a[NF];
    memcpy(a, a0, sizeof a);
    ft_study_file_source file = {study, NULL, 0};
    const ft_study_source src = ft_study_source_file(&file);
    ft_fit_spec s;
    spec_init(&s, (double *)f, a);
    ft_fit_result r;
    const double t0 = ftt_now();
    if (!ftt_require("noise-free: fit", ft_fit(&s, &src, NULL, NULL, &r) == FT_OK, ft_errmsg()))
        return;
    const double t = ftt_now() - t0;
    for (int i = 0; i < 5; i++) {
        char what[96];
        snprintf(what, sizeof what, "noise-free: %s", paths[i]);
        ftt_close(what, r.x[i], truth[i], 1e-6, 0.0);
    }
    ftt_check(r.n_evaluations <= 2000 && r.stop == FT_OPT_CONVERGED,
              "noise-free: %zu evaluations, %s, %.2f s, SSR %.3g", r.n_evaluations,
              ft_opt_stop_name(r.stop), t, r.ssr);
    ft_table *t4[FT_FIT_N_TABLES];
    ftt_check(ft_fit_tables(&s, &r, t4) == FT_OK
                  && ft_table_rows(t4[FT_FIT_TABLE_PARAMETERS]) == 5
                  && ft_table_rows(t4[FT_FIT_TABLE_RESIDUALS]) == 2 * NF
                  && ft_table_rows(t4[FT_FIT_TABLE_HISTORY]) == r.n_evaluations,
              "noise-free: the fit tables (5 parameters, 2 x %d residual rows, the history)", NF);
    for (int i = 0; i < FT_FIT_N_TABLES; i++)
        ft_table_destroy(t4[i]);
    ft_fit_result_free(&r);
}

static void noisy(const double *f, const double complex *a0)
{
    enum { SEEDS = 24 };
    ft_study_file_source file = {study, NULL, 0};
    const ft_study_source src = ft_study_source_file(&file);
    double sum = 0.0, sum2 = 0.0, worst = 0.0;
    int n = 0, ok = 1;
    for (int seed = 1; seed <= SEEDS && ok; seed++) {
        rng_state = 0x9e3779b97f4a7c15ull * (uint64_t)seed;
        double complex a[NF];
        for (int k = 0; k < NF; k++)
            a[k] = a0[k] * (1.0 + 0.01 * (gauss() + I * gauss()));
        ft_fit_spec s;
        spec_init(&s, (double *)f, a);
        ft_fit_result r;
        ok = ft_fit(&s, &src, NULL, NULL, &r) == FT_OK;
        for (int i = 0; ok && i < 5; i++) {
            const double z = (r.x[i] - truth[i]) / r.std_error[i];
            ok = isfinite(z);
            sum += z;
            sum2 += z * z;
            worst = fmax(worst, fabs(z));
            n++;
        }
        if (ok)
            ftt_expect(r.sigma > 0.008 && r.sigma < 0.012,
                       "noisy: seed %d: the residual standard deviation %.4g is the noise's 0.01",
                       seed, r.sigma);
        if (ok && seed == 1)
            printf("     seed 1: pad %.6g +- %.3g N/m, ballast %.6g +- %.3g N/m, mass %.5g +- "
                   "%.3g kg, sigma %.4g\n",
                   r.x[0], r.std_error[0], r.x[1], r.std_error[1], r.x[4], r.std_error[4],
                   r.sigma);
        ft_fit_result_free(&r);
    }
    if (!ftt_require("noisy: every fit converged with finite standard errors", ok, ft_errmsg()))
        return;
    const double mean = sum / n, ms = sum2 / n;
    ftt_check(fabs(mean) < 3.0 / sqrt((double)n) && ms > 0.63 && ms < 1.47,
              "noisy: %d z-scores: mean %.3f (|.| < %.3f), mean square %.3f (0.63 ... 1.47), "
              "largest |z| %.2f", n, mean, 3.0 / sqrt((double)n), ms, worst);
}

static void decay_rate(void)
{
    /* the true decay rates, then a fit of the pad stiffness alone */
    ft_study_set set;
    ft_diag diag;
    ft_cell cell;
    char err[256];
    double fc[10], dr[10];
    for (int k = 0; k < 10; k++)
        fc[k] = 1000.0 * pow(10.0, (k - 6) / 10.0); /* 251 Hz ... 1995 Hz */
    if (!ftt_require("decay: load", ft_study_load(study, NULL, 0, &set, &diag) == FT_OK,
                     diag.message))
        return;
    const int built = ft_study_build_cell(&set.cases[0].study, &cell, err, sizeof err) == FT_OK;
    const int ok = built && ft_en15461_bands(&cell, -1.0, fc, 10, 0.0, dr) == FT_OK;
    if (built)
        ft_cell_free(&cell);
    ft_study_set_free(&set);
    if (!ftt_require("decay: synthetic decay rates", ok, ft_errmsg()))
        return;
    ft_fit_spec s;
    memset(&s, 0, sizeof s);
    s.n_parameters = 1;
    snprintf(s.parameters[0].path, sizeof s.parameters[0].path, "support.pad.stiffness");
    s.parameters[0].lower = 30e6;
    s.parameters[0].upper = 500e6;
    s.parameters[0].log = 1;
    s.parameters[0].start = 300e6;
    s.n_data = 1;
    s.data[0].kind = FT_MEASURED_DECAY_RATE;
    snprintf(s.data[0].file, sizeof s.data[0].file, "synthetic decay");
    s.data[0].n = 10;
    s.data[0].f_hz = fc;
    s.data[0].decay_db_per_m = dr;
    ft_study_file_source file = {study, NULL, 0};
    const ft_study_source src = ft_study_source_file(&file);
    ft_fit_result r;
    if (ftt_require("decay: fit", ft_fit(&s, &src, NULL, NULL, &r) == FT_OK, ft_errmsg())) {
        ftt_close("decay: the pad stiffness from the decay rates", r.x[0], 120e6, 1e-6, 0.0);
        ft_fit_result_free(&r);
    }
}

static void bad_specs(double *f, double complex *a)
{
    ft_fit_spec s;
    spec_init(&s, f, a);
    s.data[0].n = 2;
    ftt_check(ft_fit_check(&s) == FT_ERR_INVALID && strstr(ft_errmsg(), "cannot determine"),
              "bad spec: 4 residuals for 5 parameters: %s", ft_errmsg());
    spec_init(&s, f, a);
    snprintf(s.algorithm, sizeof s.algorithm, "LD_LBFGS");
    ftt_check(ft_fit_check(&s) == FT_ERR_INVALID, "bad spec: a gradient method: %s",
              ft_errmsg());
    spec_init(&s, f, a);
    s.parameters[1] = s.parameters[0];
    ftt_check(ft_fit_check(&s) == FT_ERR_INVALID && strstr(ft_errmsg(), "twice"),
              "bad spec: a parameter named twice: %s", ft_errmsg());
}

int main(int argc, char **argv)
{
    if (ftt_studies_arg(argc, argv, "classic.yaml", study, sizeof study))
        return 2;
    double f[NF];
    double complex a[NF];
    if (!ftt_require("synthetic measurement", synthetic(f, a) == 0, NULL))
        return ftt_summary("test_fit");
    noise_free(f, a);
    noisy(f, a);
    decay_rate();
    bad_specs(f, a);
    return ftt_summary("test_fit");
}
