/* tests/optimise — design optimisation (ft_optimise) against known optima.
 *
 *  1. A closed form: the classic Euler-Bernoulli spacing whose pinned-pinned frequency is
 *     1000 Hz, L = sqrt(pi / (2 f) sqrt(EI / m)) (the simply supported span's first mode), as
 *     a design target (minimise (f_pp - 1000)^2): to 1e-8 within 200 evaluations.
 *  2. The same optimum as a constrained problem: the shortest spacing whose pinned-pinned
 *     frequency is at most 1000 Hz (COBYLA, the constraint active at the optimum): 1e-7.
 *  3. An interior maximum a local search misses: the decay of the least attenuated wave at
 *     1000 Hz falls from 0.53 dB/m at a 0.4 m spacing to 0.33 dB/m at 0.7 m, then peaks at
 *     0.80 dB/m near 0.732 m, where the pinned-pinned stopping band passes 1000 Hz, and falls
 *     again; a local search (Sbplx) from the study's 0.45 m climbs to the bound at 0.4 m,
 *     DIRECT-L + polish finds the peak. Reference: a dense scan of 4000 spacings refined by
 *     golden-section search in this file (an independent route to the maximum): 1e-6 in the
 *     decay, 1e-5 m in the spacing.
 *  4. A linear constraint and a tie: bi-periodic spacings, maximise the period s0 + s1 subject
 *     to the linear constraint s0 + s1 <= 1.2: the optimum lies on the constraint (1.2 m, 1e-7);
 *     a tie s1 = 1.2 - s0 with the longest span's pinned-pinned frequency maximised: equal spans
 *     0.6 m (1e-6 m), the tied key written exactly.
 *  5. A stop at max_evaluations keeps the best point so far and says so.
 * Usage: test_optimise STUDIES_DIR
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static char classic_eb[1024], biperiodic[1024];

static ft_opt_variable var(const char *path, double lo, double hi, int log, double start)
{
    ft_opt_variable v;
    memset(&v, 0, sizeof v);
    snprintf(v.path, sizeof v.path, "%s", path);
    v.lower = lo;
    v.upper = hi;
    v.log = log;
    v.start = start;
    return v;
}

static ft_probe figure(const char *name)
{
    ft_probe p;
    memset(&p, 0, sizeof p);
    p.kind = FT_PROBE_FIGURE;
    snprintf(p.figure, sizeof p.figure, "%s", name);
    return p;
}

/* A search of the classic study's layout.spacing in [0.4, 0.9] m from start for the figure
 * objective, at most max_evaluations, xtol_rel 1e-12. */
static ft_optimise_spec spacing_spec(double start, const char *objective, size_t max_evaluations)
{
    ft_optimise_spec s;
    memset(&s, 0, sizeof s);
    s.n_variables = 1;
    s.variables[0] = var("layout.spacing", 0.4, 0.9, 0, start);
    if (objective)
        s.objective = figure(objective);
    s.max_evaluations = max_evaluations;
    s.xtol_rel = 1e-12;
    return s;
}

/* ft_optimise of spec s on the study file path, a check named what: 1 when it ran. */
static int optimise(const char *what, const ft_optimise_spec *s, const char *path,
                    ft_optimise_result *r)
{
    ft_study_file_source file = {path, NULL, 0};
    const ft_study_source src = ft_study_source_file(&file);
    return ftt_require(what, ft_optimise(s, &src, NULL, NULL, r) == FT_OK, ft_errmsg());
}

/* The Euler-Bernoulli span with f_pp = f: f = (pi / (2 L^2)) sqrt(EI / m). */
static double pp_spacing(double f)
{
    const double EI = 2.1e11 * 3.055e-5, m = 60.0;
    return sqrt(FTT_PI / (2.0 * f) * sqrt(EI / m));
}

static void closed_form(void)
{
    ft_optimise_spec s = spacing_spec(0.6, "track.pinned_pinned_hz", 200);
    s.target = 1;
    s.target_value = 1000.0;
    ft_optimise_result r;
    if (!optimise("closed form: optimise", &s, classic_eb, &r))
        return;
    ftt_close("closed form: spacing with f_pp = 1000 Hz (target)", r.x[0], pp_spacing(1000.0),
              1e-8, 0.0);
    ftt_check(r.n_evaluations <= 200, "closed form: %zu evaluations (<= 200), %s, stop %s",
              r.n_evaluations, r.algorithms, ft_opt_stop_name(r.stop));
    ftt_check(r.n_optimum == 1 && !strcmp(r.optimum[0].path, "layout.spacing")
                  && strtod(r.optimum[0].value, NULL) == r.x[0],
              "closed form: the optimum as a key value (%s = %s, exact text)",
              r.n_optimum ? r.optimum[0].path : "?", r.n_optimum ? r.optimum[0].value : "?");
    ft_table *t = NULL;
    ftt_check(ft_optimise_history_table(&s, &r, &t) == FT_OK && ft_table_rows(t) == r.n_evaluations,
              "closed form: optimise_history.csv has a row per evaluation");
    ft_table_destroy(t);
    ft_optimise_result_free(&r);
}

static void constrained(void)
{
    ft_optimise_spec s = spacing_spec(0.8, "track.period_m", 300);
    s.n_constraints = 1;
    s.constraints[0].probe = figure("track.pinned_pinned_hz");
    s.constraints[0].kind = FT_CONSTRAINT_MAX;
    s.constraints[0].bound = 1000.0;
    ft_optimise_result r;
    if (!optimise("constrained: optimise", &s, classic_eb, &r))
        return;
    ftt_close("constrained: shortest spacing with f_pp <= 1000 Hz (COBYLA)", r.x[0],
              pp_spacing(1000.0), 1e-7, 0.0);
    ftt_check(strstr(r.algorithms, "COBYLA") != NULL && r.n_evaluations <= 300,
              "constrained: %s in %zu evaluations (<= 300)", r.algorithms, r.n_evaluations);
    ft_optimise_result_free(&r);
}

/* decay at 1000 Hz against the spacing, for the reference scan */
static double decay_1000(double spacing)
{
    char value[40];
    snprintf(value, sizeof value, "%.17g", spacing);
    const ft_override ov = {"layout.spacing", value};
    ft_study_set set;
    ft_diag diag;
    double d = NAN;
    ft_cell cell;
    char err[256];
    if (ft_study_load(classic_eb, &ov, 1, &set, &diag) != FT_OK)
        return NAN;
    if (ft_study_build_cell(&set.cases[0].study, &cell, err, sizeof err) == FT_OK) {
        ft_floquet *fq = NULL;
        const ft_floquet_options o = {.f_max_hz = 1000.0};
        ft_bloch_wave w[2];
        if (ft_floquet_create(&fq, &cell, &o) == FT_OK
            && ft_floquet_solve(fq, 2.0 * FTT_PI * 1000.0, 0, w) == FT_OK)
            d = -20.0 / log(10.0) * creal(w[0].mu) / cell.period;
        ft_floquet_destroy(fq);
        ft_cell_free(&cell);
    }
    ft_study_set_free(&set);
    return d;
}

static void global(void)
{
    /* the reference: a scan of 4000 spacings, then golden-section search around the best */
    double lo = 0.4, hi = 0.9, best = -1.0, xb = lo;
    enum { NSCAN = 4000 };
    for (int i = 0; i <= NSCAN; i++) {
        const double x = lo + (hi - lo) * i / NSCAN, d = decay_1000(x);
        if (d > best) {
            best = d;
            xb = x;
        }
    }
    double a = xb - (hi - lo) / NSCAN, b = xb + (hi - lo) / NSCAN;
    const double g = (sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 80; it++) {
        const double c1 = b - g * (b - a), c2 = a + g * (b - a);
        if (decay_1000(c1) > decay_1000(c2))
            b = c2;
        else
            a = c1;
    }
    const double x_ref = 0.5 * (a + b), d_ref = decay_1000(x_ref);
    ft_optimise_spec s = spacing_spec(0.45, NULL, 300);
    s.objective.kind = FT_PROBE_DECAY_AT;
    s.objective.f_hz = 1000.0;
    s.maximise = 1;
    ft_optimise_result r, rl;
    if (!optimise("global: optimise", &s, classic_eb, &r))
        return;
    ftt_close("global: the largest decay at 1000 Hz (DIRECT-L + polish vs scan)", r.objective,
              d_ref, 1e-6, 0.0);
    ftt_close("global: its spacing", r.x[0], x_ref, 0.0, 1e-5);
    snprintf(s.algorithm, sizeof s.algorithm, "LN_SBPLX");
    if (optimise("global: local search only", &s, classic_eb, &rl))
        ftt_check(rl.objective < 0.7 * d_ref && rl.x[0] < 0.41,
                  "global: a local search from 0.45 m ends at the bound (%.4g m, %.4g dB/m) "
                  "against %.4g dB/m at %.6f m", rl.x[0], rl.objective, d_ref, x_ref);
    ft_optimise_result_free(&r);
    ft_optimise_result_free(&rl);
}

static void linear_and_tie(void)
{
    ft_optimise_spec s;
    memset(&s, 0, sizeof s);
    s.n_variables = 2;
    s.variables[0] = var("layout.spacings[0]", 0.4, 0.8, 0, 0.5);
    s.variables[1] = var("layout.spacings[1]", 0.5, 0.8, 0, 0.6);
    s.objective = figure("track.period_m");
    s.n_constraints = 1;
    s.constraints[0].linear = 1;
    s.constraints[0].coef[0] = s.constraints[0].coef[1] = 1.0;
    s.constraints[0].kind = FT_CONSTRAINT_MAX;
    s.constraints[0].bound = 1.2;
    s.maximise = 1;
    s.max_evaluations = 400;
    s.xtol_rel = 1e-12;
    ft_optimise_result r;
    if (optimise("linear: optimise", &s, biperiodic, &r)) {
        ftt_close("linear: the period at the optimum is the constraint's 1.2 m", r.objective, 1.2,
                  1e-7, 0.0);
        ftt_check(r.x[0] + r.x[1] <= 1.2 * (1.0 + 1e-6), "linear: s0 + s1 = %.12g <= 1.2",
                  r.x[0] + r.x[1]);
        ft_optimise_result_free(&r);
    }
    /* a tie: s1 = 1.2 - s0, maximise the pinned-pinned frequency of the longer span: at
     * s0 = s1 = 0.6 (the shortest longest span) */
    memset(&s, 0, sizeof s);
    s.n_variables = 1;
    s.variables[0] = var("layout.spacings[0]", 0.45, 0.75, 0, 0.5);
    s.n_ties = 1;
    snprintf(s.ties[0].path, sizeof s.ties[0].path, "layout.spacings[1]");
    s.ties[0].constant = 1.2;
    s.ties[0].n_terms = 1;
    s.ties[0].var[0] = 0;
    s.ties[0].coef[0] = -1.0;
    s.objective = figure("track.pinned_pinned_hz");
    s.maximise = 1;
    s.max_evaluations = 200;
    s.xtol_rel = 1e-12;
    if (optimise("tie: optimise", &s, biperiodic, &r)) {
        ftt_close("tie: equal spans maximise the longest span's f_pp", r.x[0], 0.6, 0.0, 1e-6);
        int period_ok = 1;
        for (size_t e = 0; e < r.n_evaluations; e++)
            period_ok &= r.history[e].objective > 0.0;
        ftt_check(r.n_optimum == 2 && !strcmp(r.optimum[1].path, "layout.spacings[1]")
                      && fabs(strtod(r.optimum[1].value, NULL) + r.x[0] - 1.2) < 1e-15
                      && period_ok,
                  "tie: layout.spacings[1] = 1.2 - layout.spacings[0] at the optimum (%s)",
                  r.n_optimum == 2 ? r.optimum[1].value : "?");
        ft_optimise_result_free(&r);
    }
}

static void budget(void)
{
    ft_optimise_spec s = spacing_spec(0.6, "track.pinned_pinned_hz", 12);
    s.xtol_rel = 0.0; /* the budget alone stops it */
    s.target = 1;
    s.target_value = 1000.0;
    ft_optimise_result r;
    if (!optimise("budget: optimise", &s, classic_eb, &r))
        return;
    double best = HUGE_VAL;
    for (size_t e = 0; e < r.n_evaluations; e++)
        best = fmin(best, fabs(r.history[e].objective - 1000.0));
    ftt_check(r.stop == FT_OPT_MAX_EVALUATIONS && r.n_evaluations == 12
                  && fabs(r.objective - 1000.0) == best,
              "budget: stopped at 12 evaluations (%s) with the best point so far (%.6g Hz)",
              ft_opt_stop_name(r.stop), r.objective);
    ft_optimise_result_free(&r);
}

static void bad_specs(void)
{
    ft_optimise_spec s;
    memset(&s, 0, sizeof s);
    s.n_variables = 1;
    s.variables[0] = var("layout.spacing", 0.9, 0.4, 0, NAN);
    ftt_check(ft_optimise_check(&s) == FT_ERR_INVALID && strstr(ft_errmsg(), "lower < upper"),
              "bad spec: bounds out of order: %s", ft_errmsg());
    s.variables[0] = var("support.pad.stiffness", 0.0, 1e9, 1, NAN);
    ftt_check(ft_optimise_check(&s) == FT_ERR_INVALID && strstr(ft_errmsg(), "log"),
              "bad spec: log with a zero bound: %s", ft_errmsg());
    s.variables[0] = var("layout.spacing", 0.4, 0.9, 0, NAN);
    snprintf(s.algorithm, sizeof s.algorithm, "LD_MMA");
    ftt_check(ft_optimise_check(&s) == FT_ERR_INVALID && strstr(ft_errmsg(), "LD_MMA"),
              "bad spec: a gradient algorithm: %s", ft_errmsg());
    snprintf(s.algorithm, sizeof s.algorithm, "GN_NONSENSE");
    ftt_check(ft_optimise_check(&s) == FT_ERR_INVALID && strstr(ft_errmsg(), "unknown"),
              "bad spec: an unknown algorithm: %s", ft_errmsg());
    /* an unknown figure fails at the first evaluation, with its name */
    s.algorithm[0] = '\0';
    s.objective = figure("bands.nonsense_hz");
    ft_study_file_source file = {classic_eb, NULL, 0};
    const ft_study_source src = ft_study_source_file(&file);
    ft_optimise_result r;
    ftt_check(ft_optimise(&s, &src, NULL, NULL, &r) == FT_ERR_INVALID
                  && strstr(ft_errmsg(), "bands.nonsense_hz") && r.history == NULL,
              "bad spec: an unknown figure: %s", ft_errmsg());
}

int main(int argc, char **argv)
{
    if (ftt_studies_arg(argc, argv, "classic-euler.yaml", classic_eb, sizeof classic_eb)
        || ftt_studies_arg(argc, argv, "biperiodic.yaml", biperiodic, sizeof biperiodic))
        return 2;
    closed_form();
    constrained();
    global();
    linear_and_tie();
    budget();
    bad_specs();
    return ftt_summary("test_optimise");
}
