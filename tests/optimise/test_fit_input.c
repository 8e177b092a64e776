/* tests/optimise — bad measured data files of a fit: each is refused by the loader with the data
 * file's own name, line and column, the study's key path (fit.measured[0].file) and a message
 * that says what was expected; a good file loads with its rows inside [f_min, f_max].
 * Usage: test_fit_input (writes its files into a temporary folder). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static char dir[256];

static void write_file(const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        exit(2);
    fputs(text, f);
    fclose(f);
}

/* A fit study naming data.csv, with extra keys for the measured entry. */
static void write_study(const char *entry_extra)
{
    char text[2048];
    snprintf(text, sizeof text,
             "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}\n"
             "support:\n"
             "  pad: {stiffness: 120e6, loss_factor: 0.25}\n"
             "  sleeper: {mass: 140}\n"
             "  ballast: {stiffness: 50e6, loss_factor: 1.0}\n"
             "layout: {kind: classic, spacing: 0.6}\n"
             "fit:\n"
             "  parameters: {support.pad.stiffness: [1e8, 2e8]}\n"
             "  measured:\n"
             "    - {file: data.csv%s}\n",
             entry_extra);
    write_file("study.yaml", text);
}

/* The data file holds text; the load must fail at (line, column) of it with the substring. */
static void expect_bad(const char *what, const char *text, int line, int column,
                       const char *substring)
{
    char study[512], data[512];
    snprintf(study, sizeof study, "%s/study.yaml", dir);
    snprintf(data, sizeof data, "%s/data.csv", dir);
    write_study("");
    write_file("data.csv", text);
    ft_study_set set;
    ft_diag d;
    const ft_status st = ft_study_load(study, NULL, 0, &set, &d);
    char line_text[2048];
    ft_diag_format(&d, line_text, sizeof line_text);
    ftt_check(st == FT_ERR_STUDY && !strcmp(d.file, data) && d.line == line && d.column == column
                  && !strcmp(d.path, "fit.measured[0].file") && strstr(d.message, substring),
              "%s: %s", what, line_text);
    if (st == FT_OK)
        ft_study_set_free(&set);
}

int main(void)
{
    snprintf(dir, sizeof dir, "%s/ft-fit-input-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(dir))
        return 2;
    expect_bad("empty file", "", 1, 1, "empty file");
    expect_bad("wrong columns", "f_hz,abs,phase\n100,1e-9,-45\n", 1, 1,
               "expected the columns f_hz,re_m_per_n,im_m_per_n");
    expect_bad("not a number", "f_hz,re_m_per_n,im_m_per_n\n100,1e-9,-1e-9\n200,abc,-1e-9\n", 3,
               5, "expected a finite number (got \"abc\")");
    expect_bad("non-finite", "f_hz,decay_db_per_m\n100,inf\n", 2, 5, "expected a finite number");
    expect_bad("too few columns", "f_hz,re_m_per_n,im_m_per_n\n100,1e-9\n", 2, 9,
               "expected 3 comma-separated numbers per row");
    expect_bad("unsorted", "f_hz,abs_m_per_n,phase_deg\n100,1e-9,-45\n90,1e-9,-45\n", 3, 1,
               "frequencies must be > 0 and increase");
    expect_bad("negative decay", "f_hz,decay_db_per_m\n250,1.5\n315,-2\n", 3, 5,
               "a decay rate is > 0 dB/m");
    expect_bad("zero receptance", "f_hz,abs_m_per_n,phase_deg\n100,0,-45\n", 2, 1,
               "a receptance of 0 m/N");

    /* a good file, rows outside [f_min, f_max] left out; magnitude and phase taken exactly */
    char study[512];
    snprintf(study, sizeof study, "%s/study.yaml", dir);
    write_study(", f_min: 150, f_max: 350");
    write_file("data.csv", "f_hz,abs_m_per_n,phase_deg\n100,1e-9,-45\n200,2e-9,-90\n"
                           "300,4e-9,180\n400,1e-9,0\n");
    ft_study_set set;
    ft_diag d;
    if (ftt_require("good file loads", ft_study_load(study, NULL, 0, &set, &d) == FT_OK,
                    d.message)) {
        const ft_measured *m = &set.cases[0].study.fit->data[0];
        ftt_check(m->kind == FT_MEASURED_RECEPTANCE && m->n == 2 && m->f_hz[0] == 200.0
                      && m->f_hz[1] == 300.0 && fabs(cabs(m->receptance[0]) - 2e-9) < 1e-24
                      && fabs(carg(m->receptance[0]) + FTT_PI / 2) < 1e-15
                      && fabs(fabs(carg(m->receptance[1])) - FTT_PI) < 1e-15,
                  "good file: 2 rows in [150, 350] Hz, magnitude and phase exact");
        ft_study_set_free(&set);
    }
    /* a range that leaves nothing is an error at the file key */
    write_study(", f_min: 1000");
    ftt_check(ft_study_load(study, NULL, 0, &set, &d) == FT_ERR_STUDY
                  && strstr(d.message, "holds no rows"),
              "no rows in range: %s", d.message);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        return 2;
    return ftt_summary("test_fit_input");
}
