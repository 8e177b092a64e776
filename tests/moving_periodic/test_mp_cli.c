/* tests/moving_periodic — the command line's periodic_oscillating.csv: the periodic track under
 * a moving oscillating load F e^{i 2 pi f t} at every (speed, frequency > 0) of a study's
 * analyses.moving_load grid.
 *
 * Usage: test_mp_cli FLOQTRACK. Writes a small study (the classic UIC60 track on 0.6 m, speeds
 * 0.1, 40.1 and 80.1 m/s, frequencies 0, 300 and 600 Hz, F = 10 kN), runs `floqtrack run` on
 * it (with its plots when gnuplot is on the PATH: periodic_oscillating.png and .svg must be
 * drawn) and checks:
 *
 * (a) the table: its header, one row per (speed, f > 0) in speed-major order, f = 0 left out
 *     (that is the constant load of periodic_response.csv), speed_kmh = 3.6 speed_m_s to the
 *     1e-9 km/h the CLI rounds to, and run.json listing the file;
 * (b) every row against the library called directly: the cell from the same study file
 *     (ft_study_load, ft_study_build_cell), a plan with the same request (speeds, f > 0, F,
 *     every other field at its default) and ft_moving_periodic_eval at the row's (V, f). Same
 *     plan settings, same arithmetic: the CSV holds 17 significant digits (round trip), so the
 *     tolerance is 1e-12 relative (phase 1e-9 degrees), i.e. anything above round-off means
 *     the CLI passed a different speed, frequency, force or column;
 * (c) physics at V = 0.1 m/s: the load crosses a sleeper bay in 6 s, so the track responds
 *     quasi-statically to each position and mean_abs_w_m, max_abs_w_m and min_abs_w_m approach
 *     F times the mean, largest and smallest stationary point receptance |alpha(x, f)|
 *     (ft_receptance_eval) over the 64 load positions x_j = j P / 64 the library samples.
 *     Two things separate them: the O(V) deviation above a support of a Timoshenko rail
 *     (theory-moving-periodic.md section 8: 7.4e-4 V relative at 300 Hz, ~7e-5 here), and the
 *     synthesis of a(t) from the 2 N + 1 = 33 harmonics of the comb, which decay like n^-2
 *     (the shear kink of the receptance above a support): a(t) there is off by ~2 N |W_N|, the
 *     table's extremes with it (the smallest |w| is the one above the support). Measured:
 *     mean 1.4e-5 / 1.2e-5 (300 / 600 Hz), max (mid-span) 6.2e-5 / 5.1e-5, min (above the
 *     support) 2.3e-3 / 1.9e-3 = 31 / 32 times the truncation indicator |W_N| / |W_0|, halving
 *     with each doubling of N (checked outside the test: 1.1e-3 at N = 32, 5.4e-4 at N = 64,
 *     while the library's exact load-point amplitude above the support is 5e-5 off, the O(V)
 *     term). Tolerances: 1e-4 on the mean; 4 N |W_N| / |W_0| + 1e-4 on the extremes.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "floqtrack/moving_periodic.h"
#include "floqtrack/receptance.h"
#include "floqtrack/study.h"
#include "mptest.h"

enum { NV = 3, NF = 2, NCOL = 8, NPOS = 64 };

static const char *const STUDY =
    "title: periodic track under a moving oscillating load (test_mp_cli)\n"
    "rail:\n"
    "  beam: timoshenko\n"
    "  E: 2.1e11\n"
    "  I: 3.055e-5\n"
    "  mass: 60.0\n"
    "  A: 7.69e-3\n"
    "  G: 8.1e10\n"
    "  kappa: 0.4\n"
    "  loss_factor: 0.02\n"
    "support:\n"
    "  pad:     {stiffness: 120e6, loss_factor: 0.25}\n"
    "  sleeper: {mass: 140}\n"
    "  ballast: {stiffness: 50e6, loss_factor: 1.0}\n"
    "layout: {kind: classic, spacing: 0.6}\n"
    "analyses:\n"
    "  moving_load:\n"
    "    speed:     {min: 0.1, max: 80.1, points: 3, unit: m/s}\n"
    "    frequency: {min: 0, max: 600, points: 3}\n"
    "    periodic_oscillating: true\n"
    "    F0: 100e3\n"
    "    F: 10e3\n";

static const char *const HEADER =
    "speed_m_s,speed_kmh,f_hz,mean_abs_w_m,max_abs_w_m,min_abs_w_m,modulation,phase_deg";

static int write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    const int ok = fputs(text, f) >= 0;
    return fclose(f) == 0 && ok ? 0 : -1;
}

/* Reads the table: returns the number of rows (at most max), -1 on a malformed file. */
static int read_table(const char *path, double rows[][NCOL], int max, int *header_ok)
{
    char line[2048];
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    int n = 0;
    *header_ok = 0;
    if (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = '\0';
        *header_ok = strcmp(line, HEADER) == 0;
    }
    while (fgets(line, sizeof line, f)) {
        if (n == max) {
            n = -1;
            break;
        }
        char *p = line;
        for (int k = 0; k < NCOL; k++) {
            char *end;
            rows[n][k] = strtod(p, &end);
            if (end == p || (k < NCOL - 1 ? *end != ',' : (*end != '\n' && *end != '\0'))) {
                fclose(f);
                return -1;
            }
            p = end + 1;
        }
        n++;
    }
    fclose(f);
    return n;
}

static double rel(double got, double want)
{
    return fabs(got - want) / fabs(want);
}

static double complex receptance(const ft_cell *c, double x, double f_hz)
{
    ft_receptance_plan *rp = NULL;
    double complex a = NAN;
    if (ft_receptance_plan_create(&rp, c, &x, 1, &x, 1, 2000.0) != FT_OK
        || ft_receptance_eval(rp, 2.0 * FTT_PI * f_hz, 0, &a) != FT_OK) {
        fprintf(stderr, "receptance at x = %g m, %g Hz failed\n", x, f_hz);
        exit(2);
    }
    ft_receptance_plan_destroy(rp);
    return a;
}

static char dir[] = "/tmp/ft-mp-cli-XXXXXX";

static void remove_dir(void)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_mp_cli FLOQTRACK\n");
        return 2;
    }
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 2;
    }
    atexit(remove_dir);
    char study[256], out[256], csv[320], cmd[2048];
    snprintf(study, sizeof study, "%s/oscillating.yaml", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(csv, sizeof csv, "%s/periodic_oscillating.csv", out);
    if (write_file(study, STUDY) != 0) {
        perror(study);
        return 2;
    }
    /* with plots when gnuplot is there: periodic_oscillating.gp is drawn from the table */
    const int plots = system("command -v gnuplot >/dev/null 2>&1") == 0;
    snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --quiet%s", argv[1], study, out,
             plots ? "" : " --no-plot");
    const int status = system(cmd);
    ftt_check(status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0,
              "floqtrack run exits 0 (status %d)", status);
    if (plots) {
        static const char *const ext[2] = {"png", "svg"};
        for (int i = 0; i < 2; i++) {
            char path[320];
            snprintf(path, sizeof path, "%s/periodic_oscillating.%s", out, ext[i]);
            FILE *fp = fopen(path, "rb");
            long size = -1;
            if (fp && fseek(fp, 0, SEEK_END) == 0)
                size = ftell(fp);
            if (fp)
                fclose(fp);
            ftt_check(size > 1000, "plot %s drawn (%ld bytes)", path, size);
        }
    } else {
        printf("skip plots: gnuplot not found\n");
    }

    /* (a) the table */
    double rows[16][NCOL];
    int header_ok = 0;
    const int n = read_table(csv, rows, 16, &header_ok);
    ftt_check(header_ok, "periodic_oscillating.csv header is %s", HEADER);
    ftt_check(n == NV * NF, "%d rows: %d speeds x %d frequencies > 0 (f = 0 left out)", n, NV,
              NF);
    if (n != NV * NF) {
        ftt_summary("test_mp_cli");
        return 1;
    }
    const double V[NV] = {0.1, 40.1, 80.1}, f[NF] = {300.0, 600.0}, F = 10e3;
    double worst_grid = 0.0, worst_kmh = 0.0;
    for (int r = 0; r < n; r++) {
        worst_grid = fmax(worst_grid, fmax(rel(rows[r][0], V[r / NF]), rel(rows[r][2], f[r % NF])));
        worst_kmh = fmax(worst_kmh, fabs(rows[r][1] - 3.6 * rows[r][0]));
    }
    ftt_le("speeds and frequencies of the rows (speed-major), relative", worst_grid, 1e-15);
    ftt_le("speed_kmh - 3.6 speed_m_s, km/h", worst_kmh, 1e-9);
    {
        char runjson[320], buf[65536];
        snprintf(runjson, sizeof runjson, "%s/run.json", out);
        FILE *fj = fopen(runjson, "r");
        size_t len = fj ? fread(buf, 1, sizeof buf - 1, fj) : 0;
        if (fj)
            fclose(fj);
        buf[len] = '\0';
        ftt_check(strstr(buf, "\"periodic_oscillating.csv\"") != NULL
                      && strstr(buf, "\"periodic_oscillating\"") != NULL,
                  "run.json lists periodic_oscillating.csv and its summary");
    }

    /* (b) against the library, same study file, same request */
    ft_study_set set;
    ft_diag diag;
    if (ft_study_load(study, NULL, 0, &set, &diag) != FT_OK) {
        fprintf(stderr, "%s does not load: %s\n", study, diag.message);
        return 2;
    }
    ft_cell cell;
    char err[512];
    if (ft_study_build_cell(&set.cases[0].study, &cell, err, sizeof err) != FT_OK) {
        fprintf(stderr, "cell: %s\n", err);
        return 2;
    }
    ft_moving_periodic_request rq = mpt_request(V, NV, f, NF);
    rq.force_n = F;
    rq.loss_model = (ft_moving_loss_model)set.cases[0].study.moving.loss_model; /* as the CLI */
    ft_moving_periodic_plan *plan = NULL;
    if (ft_moving_periodic_plan_create(&plan, &cell, &rq) != FT_OK) {
        ft_moving_periodic_check_request(&cell, &rq, err, sizeof err);
        fprintf(stderr, "plan: %s\n", err);
        return 2;
    }
    double worst_b = 0.0, worst_phase = 0.0, trunc[NV * NF];
    for (int r = 0; r < n; r++) {
        ft_moving_periodic_point pt;
        if (ft_moving_periodic_eval(plan, rows[r][0], rows[r][2], NULL, NULL, NULL, &pt)
            != FT_OK) {
            fprintf(stderr, "eval: %s\n", ft_moving_periodic_errmsg(plan));
            return 2;
        }
        ftt_check(pt.converged, "library point %g m/s, %g Hz converged", pt.speed_m_s, pt.f_hz);
        const double e = fmax(fmax(rel(rows[r][3], pt.mean_abs_m), rel(rows[r][4], pt.abs_max_m)),
                              fmax(rel(rows[r][5], pt.abs_min_m), rel(rows[r][6], pt.modulation)));
        worst_b = fmax(worst_b, e);
        trunc[r] = pt.truncation;
        worst_phase = fmax(worst_phase, fabs(rows[r][7] - pt.phase_deg));
    }
    ftt_le("CLI against ft_moving_periodic_eval: mean, max, min |w|, modulation, relative",
           worst_b, 1e-12);
    ftt_le("CLI against ft_moving_periodic_eval: phase, degrees", worst_phase, 1e-9);

    /* (c) V = 0.1 m/s: the stationary receptance over the load positions */
    for (int k = 0; k < NF; k++) {
        const double *row = rows[k]; /* speed 0.1 m/s, frequency f[k] */
        double sum = 0.0, amax = 0.0, amin = INFINITY;
        for (int j = 0; j < NPOS; j++) {
            const double a = F * cabs(receptance(&cell, cell.period * j / NPOS, f[k]));
            sum += a;
            amax = fmax(amax, a);
            amin = fmin(amin, a);
        }
        const double mean = sum / NPOS;
        const double tol = 4.0 * 16 * trunc[k] + 1e-4; /* N = 16 harmonics, the default */
        char what[160];
        snprintf(what, sizeof what, "V 0.1 m/s, %g Hz: mean_abs_w_m %.6e m vs F mean|alpha| "
                 "%.6e m, relative", f[k], row[3], mean);
        ftt_le(what, rel(row[3], mean), 1e-4);
        snprintf(what, sizeof what, "V 0.1 m/s, %g Hz: max_abs_w_m %.6e m vs F max|alpha| "
                 "%.6e m, relative", f[k], row[4], amax);
        ftt_le(what, rel(row[4], amax), tol);
        snprintf(what, sizeof what, "V 0.1 m/s, %g Hz: min_abs_w_m %.6e m vs F min|alpha| "
                 "%.6e m, relative", f[k], row[5], amin);
        ftt_le(what, rel(row[5], amin), tol);
    }

    ft_moving_periodic_plan_destroy(plan);
    ft_cell_free(&cell);
    ft_study_set_free(&set);
    return ftt_summary("test_mp_cli");
}
