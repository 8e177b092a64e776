/* floqtrack example: a synthetic hammer-test measurement for calibration studies.
 *
 *   synthetic_measurement STUDY F_MIN F_MAX N NOISE SEED [--set key=value]... > data.csv
 *
 * Computes the point receptance above a support of the study's track (its cell, the infinite
 * track) at N log-spaced frequencies F_MIN..F_MAX and writes f_hz,re_m_per_n,im_m_per_n with
 * complex noise: A (1 + NOISE (g1 + i g2)), g1, g2 Gaussian (xorshift64* and Box-Muller from
 * SEED: the same file every time). studies/data/README.md says how its files were made. */
#include <floqtrack/floqtrack.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t state;

static double uniform(void)
{
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return ((double)((state * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(void)
{
    return sqrt(-2.0 * log(uniform())) * cos(2.0 * M_PI * uniform());
}

int main(int argc, char **argv)
{
    if (argc < 7) {
        fprintf(stderr, "usage: synthetic_measurement STUDY F_MIN F_MAX N NOISE SEED "
                        "[--set key=value]...\n");
        return 1;
    }
    const double f0 = atof(argv[2]), f1 = atof(argv[3]), noise = atof(argv[5]);
    const int n = atoi(argv[4]);
    state = 0x9e3779b97f4a7c15ull * (uint64_t)strtoull(argv[6], NULL, 10);
    ft_override ov[32];
    size_t n_ov = 0;
    for (int i = 7; i + 1 < argc && n_ov < 32; i += 2) {
        char *eq = strchr(argv[i + 1], '=');
        if (strcmp(argv[i], "--set") != 0 || !eq)
            return 1;
        *eq = '\0';
        ov[n_ov].path = argv[i + 1];
        ov[n_ov++].value = eq + 1;
    }
    ft_study_set set;
    ft_diag diag;
    if (ft_study_load(argv[1], ov, n_ov, &set, &diag) != FT_OK) {
        char line[2048];
        ft_diag_format(&diag, line, sizeof line);
        fprintf(stderr, "%s\n", line);
        return 1;
    }
    ft_cell cell;
    char err[512];
    if (ft_study_build_cell(&set.cases[0].study, &cell, err, sizeof err) != FT_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    const ft_position at = {FT_POS_SUPPORT, 0.0};
    const double x = ft_position_x(&cell, &at);
    ft_receptance_plan *plan = NULL;
    if (ft_receptance_plan_create(&plan, &cell, &x, 1, &x, 1, f1) != FT_OK) {
        fprintf(stderr, "%s\n", ft_receptance_errmsg(plan));
        return 1;
    }
    printf("f_hz,re_m_per_n,im_m_per_n\n");
    for (int k = 0; k < n; k++) {
        const double f = f0 * pow(f1 / f0, (double)k / (n - 1));
        double complex a;
        if (ft_receptance_eval(plan, 2.0 * M_PI * f, 0, &a) != FT_OK)
            return 1;
        const double g1 = gauss(), g2 = gauss();
        a *= 1.0 + noise * (g1 + I * g2);
        printf("%.10g,%.10g,%.10g\n", f, creal(a), cimag(a));
    }
    ft_receptance_plan_destroy(plan);
    ft_cell_free(&cell);
    ft_study_set_free(&set);
    return 0;
}
