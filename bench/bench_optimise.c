/* Benchmark of design optimisation and calibration (targets, one core):
 *  1. a 5-parameter receptance fit (pad and ballast stiffness and loss factors, sleeper mass) on
 *     150 frequencies of a synthetic point receptance of the classic track: < 2 s;
 *  2. a 2-variable layout optimisation (the bi-periodic spacings) with 200 evaluations of a band
 *     figure (the width of the stopping band at the pinned-pinned frequency): < 2 s.
 * Every evaluation loads the study file again with the values as overrides (what a user's
 * --set would do) and runs only the analysis the figure needs.
 * Run: build/bench/bench_optimise STUDIES_DIR (not a timed test). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

enum { NF = 150 };

static int fit_bench(const char *study)
{
    static const char *const paths[5] = {"support.pad.stiffness", "support.ballast.stiffness",
                                         "support.pad.loss_factor", "support.ballast.loss_factor",
                                         "support.sleeper.mass"};
    static const double truth[5] = {120e6, 50e6, 0.25, 1.0, 140.0};
    static const double start[5] = {180e6, 35e6, 0.15, 0.6, 190.0};
    ft_study_set set;
    ft_diag diag;
    ft_cell cell;
    char err[256];
    if (ft_study_load(study, NULL, 0, &set, &diag) != FT_OK
        || ft_study_build_cell(&set.cases[0].study, &cell, err, sizeof err) != FT_OK)
        return 1;
    double f[NF];
    double complex a[NF];
    const ft_position at = {FT_POS_SUPPORT, 0.0};
    const double x = ft_position_x(&cell, &at);
    ft_receptance_plan *plan = NULL;
    if (ft_receptance_plan_create(&plan, &cell, &x, 1, &x, 1, 2000.0) != FT_OK)
        return 1;
    for (int k = 0; k < NF; k++) {
        f[k] = 30.0 * pow(2000.0 / 30.0, (double)k / (NF - 1));
        if (ft_receptance_eval(plan, 2.0 * M_PI * f[k], 0, &a[k]) != FT_OK)
            return 1;
    }
    ft_receptance_plan_destroy(plan);
    ft_cell_free(&cell);
    ft_study_set_free(&set);
    ft_fit_spec s;
    memset(&s, 0, sizeof s);
    s.n_parameters = 5;
    for (int i = 0; i < 5; i++) {
        snprintf(s.parameters[i].path, sizeof s.parameters[i].path, "%s", paths[i]);
        s.parameters[i].lower = truth[i] / 4.0;
        s.parameters[i].upper = 4.0 * truth[i];
        s.parameters[i].log = 1;
        s.parameters[i].start = start[i];
    }
    s.n_data = 1;
    s.data[0] = (ft_measured){.kind = FT_MEASURED_RECEPTANCE, .n = NF, .f_hz = f, .receptance = a,
                              .load_at = at};
    ft_study_file_source file = {study, NULL, 0};
    const ft_study_source src = ft_study_source_file(&file);
    double best = INFINITY, worst_err = 0.0;
    size_t evals = 0;
    for (int rep = 0; rep < 3; rep++) {
        ft_fit_result r;
        const double t0 = ftt_cpu_now();
        if (ft_fit(&s, &src, NULL, NULL, &r) != FT_OK) {
            fprintf(stderr, "bench: %s\n", ft_errmsg());
            return 1;
        }
        best = fmin(best, ftt_cpu_now() - t0);
        evals = r.n_evaluations;
        for (int i = 0; i < 5; i++)
            worst_err = fmax(worst_err, fabs(r.x[i] / truth[i] - 1.0));
        ft_fit_result_free(&r);
    }
    printf("5-parameter receptance fit, %d frequencies: %.3f s CPU (%zu evaluations; largest "
           "relative error of the parameters %.1e)  target < 2 s\n", NF, best, evals, worst_err);
    return 0;
}

static int layout_bench(const char *study)
{
    /* the bands of 500 Hz - 2 kHz only: the figure needs the band edges, not a sweep */
    const ft_override base[] = {{"analyses", "{bands: {f_min: 500, f_max: 2000, points: 2}}"}};
    ft_study_file_source file = {study, base, 1};
    const ft_study_source src = ft_study_source_file(&file);
    ft_optimise_spec s;
    memset(&s, 0, sizeof s);
    s.n_variables = 2;
    for (int i = 0; i < 2; i++) {
        snprintf(s.variables[i].path, sizeof s.variables[i].path, "layout.spacings[%d]", i);
        s.variables[i].lower = 0.45;
        s.variables[i].upper = 0.75;
        s.variables[i].start = NAN;
    }
    s.objective.kind = FT_PROBE_FIGURE;
    snprintf(s.objective.figure, sizeof s.objective.figure, "bands.pp_stop_width_hz");
    s.maximise = 1;
    s.max_evaluations = 200;
    s.xtol_rel = 1e-15; /* all 200 evaluations: the figure of the benchmark */
    double best = INFINITY;
    ft_optimise_result r;
    for (int rep = 0; rep < 3; rep++) {
        const double t0 = ftt_cpu_now();
        if (ft_optimise(&s, &src, NULL, NULL, &r) != FT_OK) {
            fprintf(stderr, "bench: %s\n", ft_errmsg());
            return 1;
        }
        best = fmin(best, ftt_cpu_now() - t0);
        if (rep < 2)
            ft_optimise_result_free(&r);
    }
    printf("2-variable layout optimisation, %zu evaluations of bands.pp_stop_width_hz: %.3f s CPU, "
           "%.2f ms per evaluation, %.2f s for 200 (%s, stop %s; widest band %.4g Hz at spacings "
           "%.4f, %.4f m)  target < 2 s for 200\n",
           r.n_evaluations, best, 1e3 * best / (double)r.n_evaluations,
           200.0 * best / (double)r.n_evaluations, r.algorithms, ft_opt_stop_name(r.stop),
           r.objective, r.x[0], r.x[1]);
    ft_optimise_result_free(&r);
    return 0;
}

int main(int argc, char **argv)
{
    char path[1024];
    const char *dir = argc > 1 ? argv[1] : "studies";
    snprintf(path, sizeof path, "%s/classic.yaml", dir);
    if (fit_bench(path) != 0)
        return 1;
    snprintf(path, sizeof path, "%s/biperiodic.yaml", dir);
    return layout_bench(path);
}
