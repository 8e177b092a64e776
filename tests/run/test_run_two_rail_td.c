/* tests/run — two rails under moving loads (issue 15), study file -> ft_study_load ->
 * ft_run_case: a rail surface per rail in the two-rail time domain
 * (analyses.time_domain.rail_surface is one surface for both rails or a list of two, rail 0's
 * and rail 1's), and the headline figures of the two-rail moving load.
 *
 *  1. The same surface twice ([S, S]) gives the tables of the one surface S bit for bit
 *     (contact_vs_speed.csv, sleeper_vs_speed.csv, the history): the same request reaches the
 *     library. The symmetric pair excites no roll: the axle's and the observed sleeper's roll
 *     are 0 (<= 1e-12 rad, the bound of test_ttd_single; the split solver gives the
 *     out-of-phase family no force at all).
 *  2. An antisymmetric pair (rail 1's corrugation starts half a wavelength later: r_1 = -r_0
 *     where both are corrugated, which covers the whole run) excites the roll family alone at
 *     first order. Against the smooth rails' run (the sleeper-passing response, the same in
 *     both: damping_frequency fixed, else the corrugated run maps its loss factors at V / its
 *     wavelength and the smooth one at 100 Hz), the out-of-phase part of the contact-force deviations, (dP_0 - dP_1) / 2, is of
 *     first order in the amplitude a; the in-phase part (dP_0 + dP_1) / 2 and the observed
 *     sleeper's heave deviation are not zero to round-off but of second order: the track is
 *     linear, the Hertz contact P = C_H d^1.5 is not, and opposite approaches +-delta load the
 *     in-phase family with (3/8) (delta / d_s)^2 P_s. The mirror symmetry of the track (rails
 *     swapped = surfaces negated) makes the in-phase part even in a, the out-of-phase part
 *     odd: runs at a = 1 um and a / 2 give ratios 4 and 2, to O(r^2) (r, the out-of-phase
 *     force amplitude over the static load, is 0.038: r^2 = 1.5e-3; tolerance 1 %, against a
 *     first-order leak into the in-phase family, which would give 2; measured 4e-5 and 2e-4).
 *     The in-phase part also stays below r^2 / 2 of P_s (the bound of test_ttd_single; the
 *     quasi-static estimate is r^2 / 6).
 *  3. The moving load's figures (docs/figures.md): periodic.* of the in-phase pair and
 *     periodic.out_of_phase_* of the other are the largest |w| of their rows of
 *     periodic_response.csv / periodic_oscillating.csv, its speed and the largest modulation,
 *     bit for bit; moving.critical_speed_m_s and moving.out_of_phase_critical_speed_m_s the
 *     continuous rows of periodic_resonances.csv.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static char dir[512];

static const char track_yaml[] =
    "rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, A: 7.69e-3, G: 8.1e10,\n"
    "       kappa: 0.4, loss_factor: 0.02}\n"
    "track:\n"
    "  rails: 2\n"
    "  gauge: 1.5\n"
    "  sleeper: {model: rigid, length: 2.6, mass: 280,\n"
    "            ballast: {stiffness_per_m: 38.46e6, loss_factor: 1.0}}\n"
    "support: {pad: {stiffness: 120e6, loss_factor: 0.25}}\n"
    "layout: {kind: classic, spacing: 0.6}\n"
    "analyses:\n"
    "  time_domain:\n"
    "    speeds: {min: 100, unit: km/h}\n"
    "    vehicle: {wheel_mass: 586, hertz_constant: 9.3e10}\n"
    "    track_length: 30\n"
    "    f_max: 1500\n"
    "    damping_frequency: 100\n"
    "    history: [100]\n";

#define CORR(a, start) "{kind: corrugation, amplitude: " a ", wavelength: 0.1, start: " start "}"

/* The study of track_yaml with the rail_surface line surface, run; NULL on failure. */
static ft_run *run_text(const char *name, const char *text);

static ft_run *run_surface(const char *name, const char *surface)
{
    char text[4096];
    snprintf(text, sizeof text, "%s    rail_surface: %s\n", track_yaml, surface);
    return run_text(name, text);
}

/* The study text, run; NULL on failure. */
static ft_run *run_text(const char *name, const char *text)
{
    char path[700];
    snprintf(path, sizeof path, "%s/%s.yaml", dir, name);
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
        ftt_check(0, "%s: cannot write %s", name, path);
        return NULL;
    }
    ft_study_set set;
    ft_diag d;
    char line[2048] = "";
    ft_status st = ft_study_load(path, NULL, 0, &set, &d);
    remove(path);
    if (st != FT_OK) {
        ft_diag_format(&d, line, sizeof line);
        ftt_check(0, "%s loads: %s", name, line);
        return NULL;
    }
    ft_run *run = NULL;
    st = ft_run_case(&run, &set.cases[0].study, NULL);
    ft_study_set_free(&set);
    if (st != FT_OK) {
        ftt_check(0, "%s runs: %s", name, ft_errmsg());
        return NULL;
    }
    return run;
}

/* Tables a and b bit for bit. */
static void same_table(const char *what, const ft_table *a, const ft_table *b)
{
    int ok = a && b && ft_table_rows(a) == ft_table_rows(b) && ft_table_cols(a) == ft_table_cols(b)
             && ft_table_rows(a) > 0;
    for (size_t c = 0; ok && c < ft_table_cols(a); c++)
        for (size_t r = 0; ok && r < ft_table_rows(a); r++) {
            if (ft_table_column_type(a, c) == FT_COL_TEXT)
                ok = !strcmp(ft_table_get_text(a, r, c), ft_table_get_text(b, r, c));
            else if (ft_table_column_type(a, c) == FT_COL_INT)
                ok = ft_table_get_int(a, r, c) == ft_table_get_int(b, r, c);
            else
                ok = !memcmp(&(double){ft_table_get_double(a, r, c)},
                             &(double){ft_table_get_double(b, r, c)}, sizeof(double));
        }
    ftt_check(ok, "%s: %zu rows bit for bit", what, a ? ft_table_rows(a) : 0);
}

/* The column of t named prefix...suffix (the first; prefix "s": an observed sleeper's,
 * s<number>_...), or -1. */
static long column(const ft_table *t, const char *prefix, const char *suffix)
{
    for (size_t c = 0; t && c < ft_table_cols(t); c++) {
        const char *n = ft_table_column_name(t, c);
        const size_t ln = strlen(n), ls = strlen(suffix), lp = strlen(prefix);
        if (ln >= ls + lp && !strncmp(n, prefix, lp) && !strcmp(n + ln - ls, suffix)
            && (strcmp(prefix, "s") || (n[1] >= '0' && n[1] <= '9')))
            return (long)c;
    }
    return -1;
}

static double col_max_abs(const ft_table *t, long c)
{
    double m = 0.0;
    for (size_t r = 0; c >= 0 && r < ft_table_rows(t); r++)
        m = fmax(m, fabs(ft_table_get_double(t, r, (size_t)c)));
    return m;
}

static const char *const tables[] = {"contact_vs_speed.csv", "sleeper_vs_speed.csv",
                                     "history_100.csv"};

/* 1. [S, S] = S; no roll. */
static void identical(void)
{
    ft_run *one = run_surface("one", CORR("5e-6", "0"));
    ft_run *two = run_surface("two", "[" CORR("5e-6", "0") ", " CORR("5e-6", "0") "]");
    for (size_t i = 0; one && two && i < 3; i++)
        same_table(tables[i], ft_run_find_table(two, tables[i]),
                   ft_run_find_table(one, tables[i]));
    const ft_table *h = two ? ft_run_find_table(two, tables[2]) : NULL;
    if (h) {
        const long ca = column(h, "", "axle_roll_rad"), cs = column(h, "s", "_roll_rad");
        ftt_require("history columns", ca >= 0 && cs >= 0 && cs != ca, "axle and sleeper roll");
        ftt_le("symmetric pair: no axle roll", col_max_abs(h, ca), 1e-12);
        ftt_le("symmetric pair: no sleeper roll", col_max_abs(h, cs), 1e-12);
    }
    ft_run_destroy(one);
    ft_run_destroy(two);
}

/* The largest out-of-phase and in-phase parts of the contact-force deviations of run ha from
 * the smooth run hs, and of the observed sleeper's heave deviation; the largest axle and
 * sleeper roll of ha. 0 if the columns are missing. */
static int deviations(const ft_table *ha, const ft_table *hs, double out[5])
{
    const long c0 = column(ha, "", "contact0_n"), c1 = column(ha, "", "contact1_n");
    const long ch = column(ha, "s", "_heave_m"), cr = column(ha, "s", "_roll_rad");
    const long ca = column(ha, "", "axle_roll_rad");
    if (!ha || !hs || ft_table_rows(ha) != ft_table_rows(hs) || c0 < 0 || c1 < 0 || ch < 0
        || cr < 0 || ca < 0)
        return ftt_check(0, "the histories and their columns");
    memset(out, 0, 5 * sizeof *out);
    for (size_t r = 0; r < ft_table_rows(ha); r++) {
        double d[3];
        const long cc[3] = {c0, c1, ch};
        for (int k = 0; k < 3; k++)
            d[k] = ft_table_get_double(ha, r, (size_t)cc[k])
                   - ft_table_get_double(hs, r, (size_t)cc[k]);
        out[0] = fmax(out[0], 0.5 * fabs(d[0] - d[1]));
        out[1] = fmax(out[1], 0.5 * fabs(d[0] + d[1]));
        out[2] = fmax(out[2], fabs(d[2]));
    }
    out[3] = col_max_abs(ha, ca);
    out[4] = col_max_abs(ha, cr);
    return 1;
}

/* 2. The antisymmetric pair at a and a / 2 against the smooth rails. */
static void antisymmetric(void)
{
    ft_run *sm = run_surface("smooth", "{kind: smooth}");
    ft_run *an[2] = {run_surface("anti", "[" CORR("1e-6", "0") ", " CORR("1e-6", "0.05") "]"),
                     run_surface("anti2", "[" CORR("0.5e-6", "0") ", " CORR("0.5e-6", "0.05")
                                 "]")};
    const ft_table *hs = sm ? ft_run_find_table(sm, tables[2]) : NULL;
    double v[2][5];
    int ok = 1;
    for (int i = 0; i < 2; i++)
        ok &= an[i] && deviations(ft_run_find_table(an[i], tables[2]), hs, v[i]);
    if (ok) {
        const double P0 = 586.0 * 9.81;
        for (int i = 0; i < 2; i++)
            printf("     a = %g um: r = %.4g, in-phase part %.3g P_s, heave deviation %.3g m, "
                   "axle roll %.3g rad, sleeper roll %.3g rad\n", i ? 0.5 : 1.0, v[i][0] / P0,
                   v[i][1] / P0, v[i][2], v[i][3], v[i][4]);
        ftt_require("antisymmetric pair: the roll family moves",
                    v[0][0] / P0 > 1e-3 && v[0][3] > 0.0 && v[0][4] > 0.0,
                    "out-of-phase forces and roll");
        ftt_within("out-of-phase forces of first order (ratio a : a/2 = 2)",
                   fabs(v[0][0] / v[1][0] / 2.0 - 1.0), 0.01, "rel.");
        ftt_within("in-phase forces of second order (ratio 4)", fabs(v[0][1] / v[1][1] / 4.0 - 1.0),
                   0.01, "rel.");
        ftt_within("sleeper heave deviation of second order (ratio 4)",
                   fabs(v[0][2] / v[1][2] / 4.0 - 1.0), 0.01, "rel.");
        const double r = v[0][0] / P0;
        ftt_le("in-phase forces / P_s below r^2 / 2", v[0][1] / P0, 0.5 * r * r);
    }
    ft_run_destroy(sm);
    ft_run_destroy(an[0]);
    ft_run_destroy(an[1]);
}

/* The largest value of column col over the rows of t whose pair is pair (and the value of
 * column at in that row). */
static double pair_max(const ft_table *t, const char *pair, const char *col, const char *at,
                       double *at_value)
{
    const long c = column(t, "", col), a = at ? column(t, "", at) : -1, p = column(t, "", "pair");
    double m = -1.0;
    for (size_t r = 0; c >= 0 && p >= 0 && r < ft_table_rows(t); r++)
        if (!strcmp(ft_table_get_text(t, r, (size_t)p), pair)
            && ft_table_get_double(t, r, (size_t)c) > m) {
            m = ft_table_get_double(t, r, (size_t)c);
            if (a >= 0)
                *at_value = ft_table_get_double(t, r, (size_t)a);
        }
    return m;
}

/* 3. The moving load's figures against its tables. */
static void moving_figures(void)
{
    char text[4096];
    const char *cut = strstr(track_yaml, "  time_domain:");
    snprintf(text, sizeof text, "%.*s  moving_load:\n"
             "    speed: {min: 50, max: 300, points: 3, unit: km/h}\n"
             "    frequency: {min: 0, max: 400, points: 2}\n"
             "    periodic_oscillating: true\n", (int)(cut - track_yaml), track_yaml);
    ft_run *run = run_text("moving", text);
    if (!run)
        return;
    const ft_table *rs = ft_run_find_table(run, "periodic_response.csv");
    const ft_table *os = ft_run_find_table(run, "periodic_oscillating.csv");
    const ft_table *rz = ft_run_find_table(run, "periodic_resonances.csv");
    static const char *const pair[2] = {"in_phase", "out_of_phase"};
    static const char *const pre[2] = {"", "out_of_phase_"};
    for (int k = 0; k < 2; k++) {
        char n[5][96];
        snprintf(n[0], sizeof n[0], "periodic.%smax_w_m", pre[k]);
        snprintf(n[1], sizeof n[1], "periodic.%smax_w_speed_m_s", pre[k]);
        snprintf(n[2], sizeof n[2], "periodic.%smax_modulation", pre[k]);
        snprintf(n[3], sizeof n[3], "periodic.%soscillating_max_w_m", pre[k]);
        snprintf(n[4], sizeof n[4], "moving.%scritical_speed_m_s", pre[k]);
        double speed = 0.0, crit = 0.0;
        const double wmax = pair_max(rs, pair[k], "max_abs_w_m", "speed_m_s", &speed);
        const double want[4] = {wmax, speed, pair_max(rs, pair[k], "modulation", NULL, NULL),
                                pair_max(os, pair[k], "max_abs_w_m", NULL, NULL)};
        for (int i = 0; i < 4; i++) {
            const ft_figure *f = ft_run_find_figure(run, n[i]);
            ftt_check(f && f->value == want[i] && want[i] > 0.0, "%s = %.6g, the table's", n[i],
                      want[i]);
        }
        const long ck = column(rz, "", "kind"), cp = column(rz, "", "pair");
        const long cv = column(rz, "", "speed_m_s");
        for (size_t r = 0; rz && ck >= 0 && cp >= 0 && cv >= 0 && r < ft_table_rows(rz); r++)
            if (!strcmp(ft_table_get_text(rz, r, (size_t)ck), "continuous")
                && !strcmp(ft_table_get_text(rz, r, (size_t)cp), pair[k]))
                crit = ft_table_get_double(rz, r, (size_t)cv);
        const ft_figure *f = ft_run_find_figure(run, n[4]);
        ftt_check(f && f->value == crit && crit > 0.0, "%s = %.6g, the continuous resonance's",
                  n[4], crit);
    }
    ft_run_destroy(run);
}

int main(void)
{
    if (ftt_tmpdir(dir, sizeof dir, "ft-two-rail-td") != 0)
        return 1;
    identical();
    antisymmetric();
    moving_figures();
    rmdir(dir);
    return ftt_summary("run_two_rail_td");
}
