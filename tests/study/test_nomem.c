/* tests/study — out of memory anywhere inside ft_study_load.
 *
 * The library's own malloc, calloc and realloc are wrapped at link time (-Wl,--wrap) so that
 * allocation number k fails, for k = 1, 2, ... until a load gets through. Every load must
 * return FT_OK or FT_ERR_NOMEM and leave nothing allocated; under -Db_sanitize=address the
 * leak checker turns any leak on these error paths into a failure.
 */
#include <stddef.h>

#include "ft_nomem.h"
#include "study/study_json.h"
#include "study_test.h"

static const char study[] =
    "title: nomem\n"
    "rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60, A: 7.69e-3, G: 8.1e10,\n"
    "       kappa: 0.4}\n"
    "support: &s\n"
    "  pad: {stiffness: 120e6, loss_factor: 0.25}\n"
    "  sleeper: {mass: 140}\n"
    "  ballast: {stiffness: 50e6, loss_factor: 1.0}\n"
    "support_types: {soft: *s, rigid_one: rigid}\n"
    "layout:\n"
    "  kind: custom\n"
    "  period: 1.2\n"
    "  supports: [{x: 0}, {x: 0.55, support: soft}, {x: 0.9, support: rigid_one}]\n"
    "analyses: {bands: {f_min: 10, f_max: 3000, f_step: 5}}\n"
    "sweep:\n"
    "  support.pad.stiffness: [60e6, 200e6]\n"
    "  layout.supports[1].x: [0.5, 0.6]\n";

/* Two rails (the loader builds the two-rail cell, each sleeper type and the runner's plans):
 * every allocation of those fails in turn too. */
static const char two_rail_study[] =
    "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}\n"
    "track:\n"
    "  rails: 2\n"
    "  sleeper: {model: beam, length: 2.6, mass: 320, beam: euler-bernoulli, E: 33e9,\n"
    "            I: 1.4e-4, ballast: {zones: [{from: -1.3, to: 0, stiffness_per_m: 4e7},\n"
    "                                         {from: 0, to: 1.3, stiffness_per_m: 3e7}]}}\n"
    "  sleeper_types: {light: {model: rigid, length: 2.4, mass: 200,\n"
    "                          ballast: {stiffness_per_m: 4e7}}}\n"
    "support: {pad: {stiffness: 120e6, loss_factor: 0.25}}\n"
    "layout:\n"
    "  kind: custom\n"
    "  period: 1.2\n"
    "  supports: [{x: 0}, {x: 0.6, sleeper: light}]\n"
    "defects: [{sleeper: 2, kind: fractured, crack: {position: 0.3}},\n"
    "          {sleeper: 1, seat: 0, kind: missing}]\n"
    "analyses:\n"
    "  bands: {f_min: 10, f_max: 1000, f_step: 10}\n"
    "  receptance: {f_min: 10, f_max: 1000, points: 20, sleepers: [0, 2],\n"
    "               loads: [{kind: rail1, at: midspan}, {kind: in-phase}]}\n"
    "compare: [{name: a}, {name: b, track.sleeper.usp: {stiffness_per_m: 9e7}}]\n";

/* A study that loads: every failed allocation gives FT_ERR_NOMEM (or is survived), the last
 * round FT_OK with n_cases cases and its JSON; returns the number of rounds. */
static long run_good(const char *path, const ft_override *ov, size_t n_ov, size_t n_cases)
{
    long k;
    for (k = 0; k < 100000; k++) {
        ft_study_set set;
        ft_diag d;
        ft_status st;
        struct json_object *j = NULL;
        countdown = k;
        failed = 0;
        st = ft_study_load(path, ov, n_ov, &set, &d);
        if (st == FT_OK && set.n_cases > 0)
            j = ft_study_json(&set.cases[0].study);
        countdown = -1;
        if (failed) {
            CHECK(st == FT_ERR_NOMEM || st == FT_OK);
            if (st == FT_ERR_NOMEM)
                CHECK(set.n_cases == 0 && set.cases == NULL && set.path == NULL);
            if (st != FT_ERR_NOMEM && st != FT_OK)
                st_print_diag(&d);
        } else {
            /* No allocation failed: the load went through; this is the last round. */
            CHECK(st == FT_OK);
            CHECK(set.n_cases == n_cases);
            CHECK(j != NULL);
        }
        if (j)
            json_object_put(j);
        ft_study_set_free(&set);
        if (!failed)
            break;
    }
    return k;
}

/* The same study with an error that only the last sweep case shows. */
static const char bad_study[] =
    "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}\n"
    "support: {pad: {stiffness: 1e8}, sleeper: {mass: 140}, ballast: {stiffness: 5e7}}\n"
    "layout: {kind: v-shaped, spacing: 0.6, angle_deg: 10}\n"
    "analyses: {bands: {f_min: 10, f_max: 3000, f_step: 5}}\n"
    "sweep: {layout.spacing: [0.6, 0.5, 0.2]}\n";

static void run_bad(const char *path)
{
    long k;
    for (k = 0; k < 100000; k++) {
        ft_study_set set;
        ft_diag d;
        ft_status st;
        countdown = k;
        failed = 0;
        st = ft_study_load(path, NULL, 0, &set, &d);
        countdown = -1;
        CHECK(st == (failed ? FT_ERR_NOMEM : FT_ERR_STUDY) || (failed && st == FT_ERR_STUDY));
        CHECK(set.n_cases == 0 && set.cases == NULL && set.path == NULL);
        ft_study_set_free(&set);
        if (!failed)
            break;
    }
    CHECK(k > 10);
}

/* The text of a study into path: 0, or -1 (said on stderr). */
static int write_study(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    const int bad = !fp || fputs(text, fp) < 0;
    if ((fp && fclose(fp) != 0) || bad) {
        perror(path);
        return -1;
    }
    return 0;
}

int main(void)
{
    char path[512];
    const char *base = getenv("TMPDIR");
    const ft_override ov[] = {{"rail.loss_factor", "0.02"},
                              {"support_types.extra", "{pad: {stiffness: 1e8}}"},
                              {"sweep.layout.period", "[1.2, 1.3]"}};
    long k;

    snprintf(path, sizeof path, "%s/ft-study-nomem-%d.yaml", base && base[0] ? base : "/tmp",
             (int)getpid());
    if (write_study(path, study) != 0)
        return 1;
    k = run_good(path, ov, 3, 8);
    remove(path);

    if (write_study(path, two_rail_study) != 0)
        return 1;
    const long k2 = run_good(path, NULL, 0, 2);
    remove(path);
    printf("two rails: failed each of the first %ld allocations in turn\n", k2);
    CHECK(k2 > 100);

    if (write_study(path, bad_study) != 0)
        return 1;
    run_bad(path);
    remove(path);
    printf("failed each of the first %ld allocations in turn\n", k);
    CHECK(k > 10);
    return ftt_summary("study_nomem");
}
