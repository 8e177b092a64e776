/* tests/output — rendering plots/dispersion.gp and plots/cases.gp through ft__plot_render on
 * tiny hand-made tables; exits 77 (skipped) when gnuplot is not on PATH. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/table.h"
#include "ft_config.h"
#include "output/output.h"
#include "testutil.h"

#define FT_TEST_PI 3.14159265358979323846

/* Write bands.csv (n_waves waves) and band_edges.csv into dir. */
static void write_inputs(const char *dir, int n_waves)
{
    const char *const bn[] = {"f_hz", "wave", "mu_re", "mu_im", "decay_db_per_m"};
    const ft_column_type bt[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                 FT_COL_DOUBLE};
    ft_table *b = NULL;
    CHECK(ft_table_create(&b, 5, bn, bt) == FT_OK);
    const double period = 0.6, db = 20.0 / log(10.0);
    for (int i = 0; i <= 60; ++i) {
        double f = 20.0 + 25.0 * i;
        /* wave 1: evanescent below 200 Hz, stopping band 900..1100 Hz */
        double re1, im1;
        if (f < 200.0) {
            re1 = -1.0 * sqrt(1.0 - f / 200.0) - 0.01;
            im1 = 0.0;
        } else if (f < 900.0) {
            re1 = -0.01;
            im1 = FT_TEST_PI * (f - 200.0) / 700.0;
        } else if (f < 1100.0) {
            re1 = -0.01 - 0.3 * sin(FT_TEST_PI * (f - 900.0) / 200.0);
            im1 = FT_TEST_PI;
        } else {
            re1 = -0.012;
            im1 = FT_TEST_PI * (1.0 - 0.5 * (f - 1100.0) / 400.0);
        }
        double re2 = -2.0 - 0.001 * f, im2 = -0.2 - 0.0008 * f;
        double res[2] = {re1, re2}, ims[2] = {im1, im2};
        for (int w = 0; w < n_waves; ++w) {
            double dv[5] = {f, 0, res[w], ims[w], db * fabs(res[w]) / period};
            long iv[5] = {0, w + 1, 0, 0, 0};
            CHECK(ft_table_add_row(b, dv, iv, NULL) == FT_OK);
        }
    }
    const char *const en[] = {"band", "kind", "f_lo_hz", "f_hi_hz"};
    const ft_column_type et[] = {FT_COL_INT, FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE};
    ft_table *e = NULL;
    CHECK(ft_table_create(&e, 4, en, et) == FT_OK);
    const double edges[4][2] = {{20, 200}, {200, 900}, {900, 1100}, {1100, 1520}};
    for (int i = 0; i < 4; ++i) {
        double dv[4] = {0, 0, edges[i][0], edges[i][1]};
        long iv[4] = {i + 1, 0, 0, 0};
        const char *sv[4] = {NULL, i % 2 == 0 ? "stop" : "pass", NULL, NULL};
        CHECK(ft_table_add_row(e, dv, iv, sv) == FT_OK);
    }
    char path[4096], err[512];
    CHECK_MSG(ft_table_write_csv(b, tu_path(path, sizeof path, dir, "bands.csv"), err,
                                 sizeof err) == FT_OK,
              err);
    CHECK_MSG(ft_table_write_csv(e, tu_path(path, sizeof path, dir, "band_edges.csv"), err,
                                 sizeof err) == FT_OK,
              err);
    ft_table_destroy(b);
    ft_table_destroy(e);
}

static void check_images(const char *dir, const char *base)
{
    char path[4096], name[256];
    size_t len = 0;
    snprintf(name, sizeof name, "%s.png", base);
    tu_path(path, sizeof path, dir, name);
    char *png = tu_read_file(path, &len);
    CHECK_MSG(png && len > 1000 && memcmp(png, "\x89PNG\r\n\x1a\n", 8) == 0, path);
    free(png);
    snprintf(name, sizeof name, "%s.svg", base);
    tu_path(path, sizeof path, dir, name);
    char *svg = tu_read_file(path, &len);
    CHECK_MSG(svg && len > 1000 && strstr(svg, "<svg") && strstr(svg, "</svg>"), path);
    free(svg);
}

static int gnuplot_on_path(void)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char *copy = malloc(strlen(path) + 1);
    strcpy(copy, path);
    int found = 0;
    char *save = NULL;
    for (char *d = strtok_r(copy, ":", &save); d && !found; d = strtok_r(NULL, ":", &save)) {
        char p[4096];
        tu_path(p, sizeof p, d, "gnuplot");
        found = access(p, X_OK) == 0;
    }
    free(copy);
    return found;
}

int main(void)
{
    umask(022);
    char err[1024] = "", path[4096], list[2048];
    char script[4096];

    /* scripts folder */
    setenv("FLOQTRACK_PLOTS_DIR", "/some/where", 1);
    CHECK(strcmp(ft__plot_scripts_dir(), "/some/where") == 0);
    unsetenv("FLOQTRACK_PLOTS_DIR");
    CHECK(strcmp(ft__plot_scripts_dir(), FT_SOURCE_PLOTS_DIR) == 0);
    snprintf(script, sizeof script, "%s/dispersion.gp", ft__plot_scripts_dir());

    char dir[4096];
    tu_mkdtemp(dir, sizeof dir, "plot");
    write_inputs(dir, 2);

    /* bad arguments and a missing script */
    CHECK(ft__plot_render(NULL, dir, NULL, "x", err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__plot_render(script, dir, NULL, "a/b", err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__plot_render("no-such-script.gp", dir, NULL, "x", err, sizeof err) ==
          FT_ERR_INVALID);
    CHECK_MSG(strstr(err, "no-such-script.gp") != NULL, err);

    /* gnuplot absent: FT_ERR_UNSUPPORTED, nothing written */
    const char *saved = getenv("PATH");
    char *saved_path = saved ? strcpy(malloc(strlen(saved) + 1), saved) : NULL;
    setenv("PATH", "/nonexistent-floqtrack-test", 1);
    CHECK(ft__plot_render(script, dir, "t", "dispersion", err, sizeof err) == FT_ERR_UNSUPPORTED);
    CHECK_MSG(strstr(err, "gnuplot") != NULL, err);
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 2, list);
    if (saved_path)
        setenv("PATH", saved_path, 1);
    else
        unsetenv("PATH");
    free(saved_path);

    if (!gnuplot_on_path()) {
        printf("gnuplot not on PATH: skipping the rendering checks\n");
        tu_rmtree(dir);
        return ftt_failed ? 1 : 77;
    }

    /* two waves; a title that would break out of any naive quoting */
    const char *title = "Classic track \"A\" it's; system('touch PWNED') `touch PWNED2` _x^2 {y}";
    CHECK_MSG(ft__plot_render(script, dir, title, "dispersion", err, sizeof err) == FT_OK, err);
    check_images(dir, "dispersion");
    CHECK(!tu_exists("PWNED") && !tu_exists("PWNED2"));
    CHECK(!tu_exists(tu_path(path, sizeof path, dir, "PWNED")));
    tu_path(path, sizeof path, dir, "dispersion.svg");
    char *svg = tu_read_file(path, NULL);
    CHECK_MSG(svg && strstr(svg, "Classic track") && strstr(svg, "_x^2 {y}"), "title in svg");
    free(svg);
    /* exactly the inputs and the two images: no temporaries left */
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 4, list);

    /* rendering again replaces the images; by script name (found in the scripts folder) */
    CHECK_MSG(ft__plot_render("dispersion.gp", dir, NULL, "dispersion", err, sizeof err) == FT_OK,
              err);
    check_images(dir, "dispersion");
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 4, list);
    tu_rmtree(dir);

    /* one wave only */
    tu_mkdtemp(dir, sizeof dir, "plot one 'wave\"");
    write_inputs(dir, 1);
    CHECK_MSG(ft__plot_render(script, dir, "one wave", "dispersion", err, sizeof err) == FT_OK,
              err);
    check_images(dir, "dispersion");
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 4, list);

    /* a failing script: FT_ERR_IO with gnuplot's message, no image, no temporary */
    char bad[4096];
    tu_path(bad, sizeof bad, dir, "bad.gp");
    CHECK(tu_write_file(bad, "set terminal pngcairo\nset output outfile\nplot undefined_fn(x)\n") ==
          0);
    CHECK(ft__plot_render(bad, dir, NULL, "bad", err, sizeof err) == FT_ERR_IO);
    printf("gnuplot failure reported as: %s\n", err);
    CHECK_MSG(strstr(err, "undefined_fn") != NULL || strstr(err, "undefined") != NULL, err);
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 5, list); /* + bad.gp */
    /* a script that succeeds without drawing anything */
    CHECK(tu_write_file(bad, "x = 1\n") == 0);
    CHECK(ft__plot_render(bad, dir, NULL, "bad", err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "no image") != NULL, err);
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 5, list);
    tu_rmtree(dir);

    /* sweep summary */
    tu_mkdtemp(dir, sizeof dir, "cases");
    tu_path(path, sizeof path, dir, "cases.csv");
    CHECK(tu_write_file(path, "case,support.pad.stiffness_n_per_m,bands.cut_on_hz,"
                              "bands.stop1_lo_hz,bands.stop1_hi_hz,track.pinned_pinned_hz\n"
                              "1,1e8,180,850,1020,1000\n"
                              "2,2e8,220,900,1080,1000\n"
                              "3,5e8,300,0,0,1000\n") == 0);
    CHECK_MSG(ft__plot_render("cases.gp", dir, "pad sweep", "cases", err, sizeof err) == FT_OK,
              err);
    check_images(dir, "cases");
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 3, list);
    tu_rmtree(dir);

    return ftt_summary("test_plot");
}
