/* tests/moving_periodic — a moving-load table asked for and not computed is said, with its
 * reason, in run.json's moving_load entry ("skipped": [{table, reason}]) and in the printed
 * summary (issue 16, the Maxwell law's loose end).
 *
 * Usage: test_mp_skipped FLOQTRACK. Runs `floqtrack run` on three small studies of the
 * moving-load analysis (two speeds, three frequencies, F0 = 100 kN) and checks:
 *
 * (a) the classic track with loss_law: maxwell: moving_response.csv and constant_load.csv are
 *     absent (the smeared foundation cannot carry the law: law_not_smeared), run.json names both
 *     under moving_load.skipped with a reason naming the Maxwell law, the printed summary says
 *     "<table> not written: <reason>" for both, and the periodic track's periodic_response.csv
 *     (which carries the law) and moving_profile.csv are written;
 * (b) the same track with the constant law: both tables written, no "skipped" key;
 * (c) a continuous layout with an undamped rail and foundation: moving_response.csv,
 *     constant_load.csv and moving_profile.csv skipped, each with the undamped reason.
 */
#include <json-c/json.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ft_test.h"

/* the classic track: its support's loss law is put between the two parts */
static const char *const DISCRETE_HEAD =
    "title: a moving load on the classic track (test_mp_skipped)\n"
    "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60.0, loss_factor: 0.02}\n"
    "support:\n"
    "  pad:     {stiffness: 120e6, loss_factor: 0.25}\n"
    "  sleeper: {mass: 140}\n"
    "  ballast: {stiffness: 50e6, loss_factor: 1.0}\n";
static const char *const DISCRETE_TAIL =
    "layout: {kind: classic, spacing: 0.6}\n"
    "analyses:\n"
    "  moving_load:\n"
    "    speed:     {min: 10, max: 80, points: 2, unit: m/s}\n"
    "    frequency: {min: 0, max: 600, points: 3}\n"
    "    F0: 100e3\n";

static const char *const CONTINUOUS =
    "title: a moving load on an undamped Winkler track (test_mp_skipped)\n"
    "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60.0}\n"
    "foundation: {stiffness_per_m: 1e8}\n"
    "layout: {kind: continuous, period: 1.0}\n"
    "analyses:\n"
    "  moving_load:\n"
    "    speed:     {min: 10, max: 80, points: 2, unit: m/s}\n"
    "    frequency: {min: 0, max: 600, points: 3}\n"
    "    F0: 100e3\n";

static char dir[512];

/* the three studies' folders and files, at exit */
static void remove_all(void)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
}

static int exists(const char *out, const char *name)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/%s", out, name);
    return access(path, F_OK) == 0;
}

/* Runs the study text in a folder of its own; the printed summary into log (NUL-terminated),
 * run.json parsed (NULL if it is not there). */
static struct json_object *run_study(const char *exe, const char *name, const char *text,
                                     char *out, size_t outlen, char *log, size_t loglen)
{
    char study[700], cmd[4096], logpath[700];
    snprintf(study, sizeof study, "%s/%s.yaml", dir, name);
    snprintf(out, outlen, "%s/%s", dir, name);
    snprintf(logpath, sizeof logpath, "%s/%s.log", dir, name);
    FILE *f = fopen(study, "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
        perror(study);
        exit(2);
    }
    snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' --no-plot > '%s'", exe, study, out,
             logpath);
    const int status = system(cmd);
    ftt_check(status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0,
              "%s: floqtrack run exits 0 (status %d)", name, status);
    f = fopen(logpath, "r");
    const size_t n = f ? fread(log, 1, loglen - 1, f) : 0;
    if (f)
        fclose(f);
    log[n] = '\0';
    char runjson[1100];
    snprintf(runjson, sizeof runjson, "%s/run.json", out);
    return json_object_from_file(runjson);
}

/* The reason run.json's moving_load.skipped gives for table, NULL if it is not listed; *n the
 * number of entries. */
static const char *skipped(struct json_object *run, const char *table, size_t *n)
{
    struct json_object *m, *sk;
    *n = 0;
    if (!run || !json_object_object_get_ex(run, "moving_load", &m)
        || !json_object_object_get_ex(m, "skipped", &sk))
        return NULL;
    *n = json_object_array_length(sk);
    for (size_t i = 0; i < *n; i++) {
        struct json_object *e = json_object_array_get_idx(sk, i), *t, *r;
        if (json_object_object_get_ex(e, "table", &t)
            && json_object_object_get_ex(e, "reason", &r)
            && strcmp(json_object_get_string(t), table) == 0)
            return json_object_get_string(r);
    }
    return NULL;
}

/* The table is absent, listed with a reason containing word, and printed with it. */
static void check_skipped(const char *name, const char *out, struct json_object *run,
                          const char *log, const char *table, const char *word)
{
    size_t n;
    const char *why = skipped(run, table, &n);
    ftt_check(!exists(out, table), "%s: %s not written", name, table);
    ftt_check(why && strstr(why, word), "%s: run.json moving_load.skipped names %s with a "
              "reason naming '%s' (%s)", name, table, word, why ? why : "not listed");
    char line[1024];
    snprintf(line, sizeof line, "  %s not written: %s\n", table, why ? why : "");
    ftt_check(why && strstr(log, line), "%s: the summary prints '%s not written: ...'", name,
              table);
}

int main(int argc, char **argv)
{
    if (argc != 2 || ftt_tmpdir(dir, sizeof dir, "ft-mp-skipped") != 0) {
        fprintf(stderr, "usage: test_mp_skipped FLOQTRACK (and a writable TMPDIR)\n");
        return 2;
    }
    atexit(remove_all);
    char text[2048], out[700], log[16384];
    size_t n;

    /* (a) the Maxwell law */
    snprintf(text, sizeof text, "%s%s%s", DISCRETE_HEAD,
             "  loss_law: maxwell\n  maxwell_terms: 8\n", DISCRETE_TAIL);
    struct json_object *run = run_study(argv[1], "maxwell", text, out, sizeof out, log,
                                        sizeof log);
    check_skipped("maxwell", out, run, log, "moving_response.csv", "loss_law maxwell");
    check_skipped("maxwell", out, run, log, "constant_load.csv", "loss_law maxwell");
    skipped(run, "", &n);
    ftt_check(n == 2, "maxwell: two tables skipped (%zu)", n);
    ftt_check(exists(out, "periodic_response.csv") && exists(out, "moving_profile.csv"),
              "maxwell: the periodic track's periodic_response.csv and moving_profile.csv "
              "written");
    json_object_put(run);

    /* (b) the constant law: nothing skipped */
    snprintf(text, sizeof text, "%s%s", DISCRETE_HEAD, DISCRETE_TAIL);
    run = run_study(argv[1], "constant", text, out, sizeof out, log, sizeof log);
    struct json_object *m, *sk;
    ftt_check(run && json_object_object_get_ex(run, "moving_load", &m)
                  && !json_object_object_get_ex(m, "skipped", &sk),
              "constant law: run.json has a moving_load entry without 'skipped'");
    ftt_check(exists(out, "moving_response.csv") && exists(out, "constant_load.csv")
                  && !strstr(log, "not written"),
              "constant law: moving_response.csv and constant_load.csv written, none said "
              "missing");
    json_object_put(run);

    /* (c) an undamped continuous track */
    run = run_study(argv[1], "undamped", CONTINUOUS, out, sizeof out, log, sizeof log);
    check_skipped("undamped", out, run, log, "moving_response.csv", "undamped");
    check_skipped("undamped", out, run, log, "constant_load.csv", "undamped");
    check_skipped("undamped", out, run, log, "moving_profile.csv", "undamped");
    skipped(run, "", &n);
    ftt_check(n == 3, "undamped: three tables skipped (%zu)", n);
    json_object_put(run);
    return ftt_summary("test_mp_skipped");
}
