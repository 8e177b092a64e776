/* tests/study — ft_study_load on small studies written for the test: defaults, --set
 * overrides, sweeps (product order, zip), anchors, file errors and ft_diag_format.
 */
#include <errno.h>
#include <sys/stat.h>

#include "study_test.h"

static char tmpdir[512];

/* A study file under the test's temporary folder; returns its path (one of a few static
 * buffers, so that a test can hold several paths at once). */
static const char *write_study(const char *name, const char *text)
{
    static char paths[16][1024];
    static int next = 0;
    char *path = paths[next++ % 16];
    FILE *fp;
    snprintf(path, 1024, "%s/%s", tmpdir, name);
    fp = fopen(path, "w");
    if (!fp) {
        perror(path);
        exit(1);
    }
    fputs(text, fp);
    fclose(fp);
    return path;
}

#define RAIL_EB "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}\n"
#define BANDS "analyses: {bands: {f_min: 10, f_max: 3000, f_step: 5}}\n"
#define CLASSIC                                                                                    \
    RAIL_EB "support:\n"                                                                           \
            "  pad: {stiffness: 120e6, loss_factor: 0.25}\n"                                       \
            "  sleeper: {mass: 140}\n"                                                             \
            "  ballast: {stiffness: 50e6, loss_factor: 1.0}\n"                                     \
            "layout: {kind: classic, spacing: 0.6}\n" BANDS

static ft_status load(const char *path, const ft_override *ov, size_t n, ft_study_set *set,
                      ft_diag *d)
{
    ft_status st = ft_study_load(path, ov, n, set, d);
    return st;
}

/* Load that must succeed. */
static int load_ok(const char *path, const ft_override *ov, size_t n, ft_study_set *set)
{
    ft_diag d;
    if (load(path, ov, n, set, &d) != FT_OK) {
        fprintf(stderr, "%s should load\n", path);
        st_print_diag(&d);
        ftt_count(0);
        return -1;
    }
    return 0;
}

/* Load that must fail with a diagnostic at file:line:col and key path. */
static void load_fails(const char *path, const ft_override *ov, size_t n, const char *file,
                       int line, int col, const char *keypath, const char *substring)
{
    ft_study_set set;
    ft_diag d;
    int before = ftt_failed;
    ft_status st = load(path, ov, n, &set, &d);
    CHECK(st == FT_ERR_STUDY);
    CHECK(set.n_cases == 0 && set.cases == NULL);
    CHECK_STR(d.file, file);
    CHECK(d.line == line);
    CHECK(d.column == col);
    CHECK_STR(d.path, keypath);
    CHECK(strstr(d.message, substring) != NULL);
    if (ftt_failed != before) {
        fprintf(stderr, "  expected %s:%d:%d: %s: ...%s...\n", file, line, col, keypath, substring);
        st_print_diag(&d);
    }
    ft_study_set_free(&set);
}

static void test_defaults(void)
{
    ft_study_set set;
    const char *path = write_study("minimal.study.yaml", RAIL_EB
                                   "support: {pad: {stiffness: 1e8}}\n"
                                   "layout: {kind: classic, spacing: 0.6}\n"
                                   "analyses: {bands: {f_min: 1, f_max: 1000, points: 100}}\n");
    if (load_ok(path, NULL, 0, &set))
        return;
    const ft_study *s = &set.cases[0].study;
    CHECK(set.n_cases == 1 && !set.is_sweep);
    CHECK(set.cases[0].n_swept == 0 && set.cases[0].swept_paths == NULL);
    CHECK_STR(s->title, "minimal.study"); /* the base name without its extension */
    CHECK_NUM(s->rail.loss_factor, 0);
    CHECK_NUM(s->rail.A, 0);
    CHECK(s->support.kind == FT_SUPPORT_ELASTIC);
    CHECK_NUM(s->support.pad.loss_factor, 0);
    CHECK_NUM(s->support.pad.damping, 0);
    CHECK(!s->support.has_sleeper && !s->support.has_ballast);
    CHECK(s->bands_enabled);
    CHECK_NUM(s->bands.f_step, 0);
    CHECK(s->bands.points == 100);
    CHECK(!s->bands.log_spacing);
    CHECK_NUM(s->bands.edge_rel_tol, 1e-12);
    CHECK(s->bands.edge_scan_points == 4000);
    ft_study_set_free(&set);

    /* v-shaped gauge defaults to 1.5 m; log spacing and the edge settings are read. */
    path = write_study("vshaped.yaml",
                       RAIL_EB "support: {pad: {stiffness: 1e8}}\n"
                               "layout: {kind: v-shaped, spacing: 0.6, angle_deg: 0}\n"
                               "analyses: {bands: {f_min: 1, f_max: 1000, points: 50,\n"
                               "  spacing: log, edge_tolerance: 1e-9, edge_scan_points: 100}}\n");
    if (load_ok(path, NULL, 0, &set) == 0) {
        s = &set.cases[0].study;
        CHECK_STR(s->title, "vshaped");
        CHECK_NUM(s->layout.gauge, 1.5);
        CHECK_NUM(s->layout.angle_deg, 0);
        CHECK(s->bands.log_spacing && s->bands.points == 50);
        CHECK_NUM(s->bands.edge_rel_tol, 1e-9);
        CHECK(s->bands.edge_scan_points == 100);
        ft_study_set_free(&set);
    }

    /* Continuous: period defaults to 1 m; damping instead of a loss factor. */
    path = write_study("winkler.yaml", RAIL_EB "foundation: {stiffness_per_m: 1e8, damping: 3e4}\n"
                                               "layout: {kind: continuous}\n" BANDS);
    if (load_ok(path, NULL, 0, &set) == 0) {
        s = &set.cases[0].study;
        CHECK(!s->has_support && s->has_foundation);
        CHECK_NUM(s->layout.period, 1.0);
        CHECK_NUM(s->foundation.stiffness, 1e8);
        CHECK_NUM(s->foundation.loss_factor, 0);
        CHECK_NUM(s->foundation.damping, 3e4);
        st_check_json_roundtrip(&set);
        ft_study_set_free(&set);
    }

    /* Pad in series with a ballast (no sleeper); pitch stiffness with scaled damping; keys a
     * beam theory does not use are kept. */
    path = write_study("series.yaml",
                       "rail: {beam: rayleigh, E: 2.1e11, I: 3.055e-5, mass: 60, A: 7.69e-3,\n"
                       "       G: 8e10, loss_factor: 0.01}\n"
                       "support:\n"
                       "  pad: {stiffness: 120e6, damping: 1e4}\n"
                       "  ballast: {stiffness: 50e6, damping: 2e4, pitch_stiffness: 1e6}\n"
                       "layout: {kind: double-fastener, spacing: 0.65, fastener_gap: 0}\n" BANDS);
    if (load_ok(path, NULL, 0, &set) == 0) {
        s = &set.cases[0].study;
        CHECK(s->rail.beam == FT_BEAM_RAYLEIGH);
        CHECK_NUM(s->rail.A, 7.69e-3);
        CHECK_NUM(s->rail.G, 8e10);
        CHECK_NUM(s->rail.loss_factor, 0.01);
        CHECK(!s->support.has_sleeper && s->support.has_ballast);
        CHECK_NUM(s->support.pad.damping, 1e4);
        CHECK_NUM(s->support.ballast.damping, 2e4);
        CHECK_NUM(s->support.ballast_pitch.stiffness, 1e6);
        CHECK_NUM(s->support.ballast_pitch.damping, 2e4 * 1e6 / 50e6);
        CHECK_NUM(s->support.ballast_pitch.loss_factor, 0);
        CHECK_NUM(s->layout.fastener_gap, 0);
        st_check_json_roundtrip(&set);
        ft_study_set_free(&set);
    }

    /* A title is taken as written; numbers in any strtod form. */
    path = write_study("titled.yaml",
                       "title: 'Track: \"A\"'\n"
                       "rail: {beam: euler-bernoulli, E: +2.1E11, I: .3055e-4, mass: 6e1}\n"
                       "support: rigid\nlayout: {kind: classic, spacing: 0.6}\n" BANDS);
    if (load_ok(path, NULL, 0, &set) == 0) {
        s = &set.cases[0].study;
        CHECK_STR(s->title, "Track: \"A\"");
        CHECK_NUM(s->rail.E, 2.1e11);
        CHECK_NUM(s->rail.second_moment, 3.055e-5);
        CHECK_NUM(s->rail.mass, 60);
        ft_study_set_free(&set);
    }
}

static void test_anchors(void)
{
    ft_study_set set;
    const char *path =
        write_study("anchors.yaml", RAIL_EB
                    "support: &stiff\n"
                    "  pad: {stiffness: 120e6, loss_factor: 0.25}\n"
                    "  sleeper: {mass: 140}\n"
                    "  ballast: &ballast {stiffness: 50e6, loss_factor: 1.0}\n"
                    "support_types:\n"
                    "  same: *stiff\n"
                    "  soft: {pad: {stiffness: 60e6}, sleeper: {mass: 140}, ballast: *ballast}\n"
                    "  pin: rigid\n"
                    "layout:\n"
                    "  kind: custom\n"
                    "  period: 1.2\n"
                    "  supports: [{x: 0.6, support: soft}, {x: 0, support: same}, {x: 1, support: "
                    "pin}]\n" BANDS);
    if (load_ok(path, NULL, 0, &set))
        return;
    const ft_study *s = &set.cases[0].study;
    CHECK(s->n_support_types == 3 && s->n_custom == 3);
    if (s->n_support_types == 3 && s->n_custom == 3) {
        CHECK(st_same_support(&s->support_types[0].support, &s->support));
        CHECK_NUM(s->support_types[1].support.ballast.stiffness, 50e6);
        /* Custom supports stay in the order written. */
        CHECK_NUM(s->custom[0].x, 0.6);
        CHECK_STR(s->custom[0].type, "soft");
        CHECK_NUM(s->custom_resolved[0].support.pad.stiffness, 60e6);
        CHECK_NUM(s->custom[1].x, 0);
        CHECK_STR(s->custom[1].type, "same");
        CHECK_NUM(s->custom_resolved[1].support.pad.stiffness, 120e6);
        CHECK(s->custom_resolved[2].support.kind == FT_SUPPORT_RIGID);
    }
    st_check_json_roundtrip(&set);
    ft_study_set_free(&set);
}

static void test_overrides(void)
{
    ft_study_set set;
    const char *path = write_study("base.yaml", CLASSIC);

    { /* A scalar, a created key, a key created two levels deep. */
        const ft_override ov[] = {{"rail.E", "2e11"},
                                  {"rail.loss_factor", "0.05"},
                                  {"support.sleeper.pitch_inertia", "3.5"},
                                  {"support_types.soft.pad.stiffness", "6e7"}};
        if (load_ok(path, ov, 4, &set) == 0) {
            const ft_study *s = &set.cases[0].study;
            CHECK_NUM(s->rail.E, 2e11);
            CHECK_NUM(s->rail.loss_factor, 0.05);
            CHECK_NUM(s->support.sleeper_pitch_inertia, 3.5);
            CHECK_NUM(s->support.sleeper_mass, 140);
            CHECK(s->n_support_types == 1);
            if (s->n_support_types == 1) {
                CHECK_STR(s->support_types[0].name, "soft");
                CHECK_NUM(s->support_types[0].support.pad.stiffness, 6e7);
            }
            ft_study_set_free(&set);
        }
    }
    { /* support=rigid, and a whole layout as a flow mapping with a flow list. */
        const ft_override ov[] = {{"support", "rigid"},
                                  {"layout", "{kind: bi-periodic, spacings: [0.5, 0.7]}"}};
        if (load_ok(path, ov, 2, &set) == 0) {
            const ft_study *s = &set.cases[0].study;
            CHECK(s->support.kind == FT_SUPPORT_RIGID);
            CHECK(s->layout.kind == FT_LAYOUT_BIPERIODIC);
            CHECK_NUM(s->layout.spacings[0], 0.5);
            CHECK_NUM(s->layout.spacings[1], 0.7);
            ft_study_set_free(&set);
        }
    }
    { /* A flow list replacing a list; later overrides win. */
        const ft_override ov[] = {{"layout.kind", "bi-periodic"},
                                  {"layout", "{kind: bi-periodic, spacings: [0.4, 0.4]}"},
                                  {"layout.spacings", "[0.55, 0.65]"}};
        if (load_ok(path, ov, 3, &set) == 0) {
            CHECK_NUM(set.cases[0].study.layout.spacings[0], 0.55);
            CHECK_NUM(set.cases[0].study.layout.spacings[1], 0.65);
            ft_study_set_free(&set);
        }
    }
    { /* List elements as [i] or .i, and appending at the end of a list. */
        const char *cpath =
            write_study("custom.yaml",
                        RAIL_EB "support: {pad: {stiffness: 1e8}}\n"
                                "support_types: {soft: {pad: {stiffness: 5e7}}}\n"
                                "layout: {kind: custom, period: 1.2,\n"
                                "         supports: [{x: 0}, {x: 0.55, support: soft}]}\n" BANDS);
        const ft_override ov[] = {{"layout.supports[1].x", "0.5"},
                                  {"layout.supports.0.support", "soft"},
                                  {"layout.supports[2]", "{x: 0.9}"}};
        if (load_ok(cpath, ov, 3, &set) == 0) {
            const ft_study *s = &set.cases[0].study;
            CHECK(s->n_custom == 3);
            if (s->n_custom == 3) {
                CHECK_STR(s->custom[0].type, "soft");
                CHECK_NUM(s->custom[1].x, 0.5);
                CHECK_NUM(s->custom[2].x, 0.9);
                CHECK_STR(s->custom[2].type, "");
                CHECK_NUM(s->custom_resolved[2].support.pad.stiffness, 1e8);
            }
            ft_study_set_free(&set);
        }
        const ft_override bad_index[] = {{"layout.supports[3].x", "0.5"}};
        load_fails(cpath, bad_index, 1, "--set", 1, 16, "layout.supports[3].x", "out of range");
        const ft_override key_on_list[] = {{"layout.supports.x", "0.5"}};
        load_fails(cpath, key_on_list, 1, "--set", 1, 17, "layout.supports.x", "is a list");
    }

    /* Errors: a bad value points into "path=value" on line 1 of "--set", at column col. */
    static const struct {
        ft_override ov;
        int col;
        const char *key, *message;
    } bad[] = {
        {{"support.pad.stiffness", "-5"}, 23, "support.pad.stiffness", "must be > 0 (got -5)"},
        {{"layout.spacing", "abc"}, 16, "layout.spacing", "expected a number"},
        /* an element of a flow value */
        {{"layout", "{kind: bi-periodic, spacings: [0.5, -0.7]}"}, 44, "layout.spacings[1]",
         "must be > 0"},
        /* a syntax error in the value */
        {{"layout.spacing", "[0.5"}, 20, "layout.spacing", "closing bracket"},
        {{"rail.E.x", "1"}, 8, "rail.E.x", "rail.E is a scalar"},
        /* a created key the schema does not know is reported where the path names it */
        {{"rail.youngs", "1"}, 6, "rail.youngs", "unknown key"},
        {{"rail..E", "1"}, 6, "rail..E", "empty key"},
        {{"rail.E", ""}, 8, "rail.E", "missing value"},
        /* a quoted number stays a string, on the command line too */
        {{"rail.E", "'2e11'"}, 8, "rail.E", "quoted"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        load_fails(path, &bad[i].ov, 1, "--set", 1, bad[i].col, bad[i].key, bad[i].message);
    { /* Overrides come before the sweep, so they can change it. */
        const char *spath =
            write_study("sweep.yaml", CLASSIC "sweep: {layout.spacing: [0.5, 0.6]}\n");
        const ft_override ov[] = {{"sweep.layout.spacing", "[0.7, 0.8, 0.9]"},
                                  {"layout.spacing", "0.1"}};
        if (load_ok(spath, ov, 2, &set) == 0) {
            CHECK(set.is_sweep && set.n_cases == 3);
            if (set.n_cases == 3) {
                CHECK_NUM(set.cases[0].study.layout.spacing, 0.7);
                CHECK_NUM(set.cases[2].study.layout.spacing, 0.9);
                CHECK_STR(set.cases[2].swept_values[0], "0.9");
            }
            ft_study_set_free(&set);
        }
        /* A file without a sweep gets one from the command line. */
        const ft_override add[] = {{"sweep.rail.loss_factor", "[0, 0.1]"}};
        if (load_ok(path, add, 1, &set) == 0) {
            CHECK(set.is_sweep && set.n_cases == 2);
            if (set.n_cases == 2) {
                CHECK_STR(set.cases[1].swept_paths[0], "rail.loss_factor");
                CHECK_NUM(set.cases[1].study.rail.loss_factor, 0.1);
            }
            ft_study_set_free(&set);
        }
        const ft_override bad[] = {{"sweep.rail.loss_factor", "[0, -0.1]"}};
        load_fails(path, bad, 1, "--set", 1, 28, "rail.loss_factor", "must be >= 0");
    }
}

static void test_sweeps(void)
{
    ft_study_set set;
    const char *path = write_study("product.yaml", CLASSIC "sweep:\n"
                                                           "  support.pad.stiffness: [60e6, 2e8]\n"
                                                           "  layout.spacing: [0.5, 0.6, 0.7]\n"
                                                           "  rail.loss_factor: [0, 0.02]\n"
                                                           "  title: ['a', \"b: c\"]\n");
    /* 2 x 3 x 2 x 2 cases, the first key varying slowest. */
    if (load_ok(path, NULL, 0, &set) == 0) {
        static const double pad[2] = {60e6, 2e8}, sp[3] = {0.5, 0.6, 0.7}, eta[2] = {0, 0.02};
        CHECK(set.is_sweep && set.n_cases == 24);
        for (size_t i = 0; i < set.n_cases && i < 24; i++) {
            const ft_study_case *c = &set.cases[i];
            CHECK_NUM(c->study.support.pad.stiffness, pad[i / 12]);
            CHECK_NUM(c->study.layout.spacing, sp[(i / 4) % 3]);
            CHECK_NUM(c->study.rail.loss_factor, eta[(i / 2) % 2]);
            CHECK_STR(c->study.title, i % 2 ? "b: c" : "a");
            CHECK(c->n_swept == 4);
            CHECK_STR(c->swept_paths[0], "support.pad.stiffness");
            CHECK_STR(c->swept_paths[3], "title");
            CHECK_STR(c->swept_values[0], i < 12 ? "60e6" : "2e8");
            CHECK_STR(c->swept_values[3], i % 2 ? "\"b: c\"" : "\"a\"");
        }
        ft_study_set_free(&set);
    }

    path = write_study("zip.yaml", CLASSIC "sweep:\n"
                                           "  zip: true\n"
                                           "  layout.spacing: [0.5, 0.6, 0.7]\n"
                                           "  support.pad.stiffness: [1e8, 2e8, 3e8]\n");
    if (load_ok(path, NULL, 0, &set) == 0) {
        CHECK(set.is_sweep && set.n_cases == 3);
        static const double sp[3] = {0.5, 0.6, 0.7}, pad[3] = {1e8, 2e8, 3e8};
        for (size_t i = 0; i < set.n_cases && i < 3; i++) {
            CHECK_NUM(set.cases[i].study.layout.spacing, sp[i]);
            CHECK_NUM(set.cases[i].study.support.pad.stiffness, pad[i]);
        }
        ft_study_set_free(&set);
    }

    /* zip: false is the product; one list of one value is still a sweep. */
    path = write_study("nozip.yaml", CLASSIC "sweep: {zip: false, layout.spacing: [0.5]}\n");
    if (load_ok(path, NULL, 0, &set) == 0) {
        CHECK(set.is_sweep && set.n_cases == 1 && set.cases[0].n_swept == 1);
        CHECK_NUM(set.cases[0].study.layout.spacing, 0.5);
        ft_study_set_free(&set);
    }

    /* Whole mappings and lists as swept values; their text is compact flow YAML. */
    path = write_study("layouts.yaml", CLASSIC "sweep:\n"
                                               "  layout:\n"
                                               "    - {kind: classic, spacing: 0.6}\n"
                                               "    - kind: bi-periodic\n"
                                               "      spacings: [0.5, 0.7]\n"
                                               "  support:\n"
                                               "    - rigid\n");
    if (load_ok(path, NULL, 0, &set) == 0) {
        CHECK(set.n_cases == 2);
        if (set.n_cases == 2) {
            CHECK(set.cases[1].study.layout.kind == FT_LAYOUT_BIPERIODIC);
            CHECK_STR(set.cases[0].swept_values[0], "{kind: classic, spacing: 0.6}");
            CHECK_STR(set.cases[1].swept_values[0], "{kind: bi-periodic, spacings: [0.5, 0.7]}");
            CHECK_STR(set.cases[1].swept_values[1], "rigid");
            CHECK(set.cases[1].study.support.kind == FT_SUPPORT_RIGID);
        }
        ft_study_set_free(&set);
    }

    /* A sweep may set a key the document does not have. */
    path = write_study("create.yaml", CLASSIC "sweep: {support.sleeper.pitch_inertia: [1, 2]}\n");
    if (load_ok(path, NULL, 0, &set) == 0) {
        CHECK(set.n_cases == 2);
        if (set.n_cases == 2)
            CHECK_NUM(set.cases[1].study.support.sleeper_pitch_inertia, 2);
        ft_study_set_free(&set);
    }

    /* Too many combinations is refused up front. */
    path = write_study(
        "huge.yaml",
        CLASSIC "sweep:\n"
                "  rail.E: [1e11, 2e11, 3e11, 4e11, 5e11, 6e11, 7e11, 8e11, 9e11, 1e12]\n"
                "  rail.mass: [50, 51, 52, 53, 54, 55, 56, 57, 58, 59]\n"
                "  layout.spacing: [0.5, 0.51, 0.52, 0.53, 0.54, 0.55, 0.56, 0.57, 0.58, 0.59]\n"
                "  support.pad.stiffness: [1e8, 2e8, 3e8, 4e8, 5e8, 6e8, 7e8, 8e8, 9e8, 1e9]\n"
                "  support.sleeper.mass: [100, 110]\n"
                "  rail.loss_factor: [0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09]\n");
    load_fails(path, NULL, 0, path, 9, 3, "sweep", "too many cases");
}

static void test_files(void)
{
    ft_study_set set;
    ft_diag d;
    char buf[1024], want[1024];
    ft_status st;

    snprintf(buf, sizeof buf, "%s/no-such-study.yaml", tmpdir);
    st = ft_study_load(buf, NULL, 0, &set, &d);
    CHECK(st == FT_ERR_IO);
    CHECK_STR(d.file, buf);
    CHECK(d.line == 0 && d.column == 0 && d.path[0] == '\0');
    CHECK(strstr(d.message, strerror(ENOENT)) != NULL);
    CHECK(set.n_cases == 0 && set.cases == NULL && set.path == NULL);
    ft_diag_format(&d, want, sizeof want);
    CHECK(strncmp(want, buf, strlen(buf)) == 0 && strncmp(want + strlen(buf), ": ", 2) == 0);

    /* A folder is not a study. */
    st = ft_study_load(tmpdir, NULL, 0, &set, &d);
    CHECK(st == FT_ERR_IO);
}

static void test_empty_names(void)
{
    const char *path = write_study("comments.yaml", "# nothing here\n\n");
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", path);
    load_fails(copy, NULL, 0, copy, 1, 1, "", "empty study");
    path = write_study("scalar.yaml", "just words\n");
    snprintf(copy, sizeof copy, "%s", path);
    load_fails(copy, NULL, 0, copy, 1, 1, "", "expected a mapping at the top level");
}

static void test_format(void)
{
    ft_diag d;
    char buf[2048];
    int n;

    memset(&d, 0, sizeof d);
    snprintf(d.file, sizeof d.file, "studies/bad.yaml");
    d.line = 7;
    d.column = 17;
    snprintf(d.path, sizeof d.path, "support.pad.stiffness");
    snprintf(d.message, sizeof d.message, "must be > 0 (got -1.2e+08)");
    n = ft_diag_format(&d, buf, sizeof buf);
    CHECK_STR(buf, "studies/bad.yaml:7:17: support.pad.stiffness: must be > 0 (got -1.2e+08)");
    CHECK(n == (int)strlen(buf));

    d.path[0] = '\0';
    ft_diag_format(&d, buf, sizeof buf);
    CHECK_STR(buf, "studies/bad.yaml:7:17: must be > 0 (got -1.2e+08)");

    d.line = 0;
    d.column = 0;
    ft_diag_format(&d, buf, sizeof buf);
    CHECK_STR(buf, "studies/bad.yaml: must be > 0 (got -1.2e+08)");

    snprintf(d.path, sizeof d.path, "rail");
    ft_diag_format(&d, buf, sizeof buf);
    CHECK_STR(buf, "studies/bad.yaml: rail: must be > 0 (got -1.2e+08)");

    /* Truncation behaves like snprintf: the full length comes back. */
    n = ft_diag_format(&d, buf, 10);
    CHECK(n == (int)strlen("studies/bad.yaml: rail: must be > 0 (got -1.2e+08)"));
    CHECK(strlen(buf) == 9);
    CHECK(ft_diag_format(&d, NULL, 0) == n);
}

static void test_api(void)
{
    ft_study_set set;
    ft_diag d;
    const char *path = write_study("api.yaml", CLASSIC);
    const ft_override ov = {"rail.E", NULL};

    CHECK(ft_study_load(NULL, NULL, 0, &set, &d) == FT_ERR_INVALID);
    CHECK(ft_study_load(path, NULL, 1, &set, &d) == FT_ERR_INVALID);
    CHECK(ft_study_load(path, &ov, 1, &set, &d) == FT_ERR_INVALID);
    /* diag may be NULL; a set may be freed twice. */
    CHECK(ft_study_load(path, NULL, 0, &set, NULL) == FT_OK);
    ft_study_set_free(&set);
    ft_study_set_free(&set);
    ft_study_set_free(NULL);

    /* The JSON of a study names the keys of the format. */
    if (load_ok(path, NULL, 0, &set) == 0) {
        struct json_object *j = ft_study_json(&set.cases[0].study), *o = NULL, *p = NULL;
        CHECK(j != NULL);
        if (j) {
            CHECK(json_object_object_get_ex(j, "title", &o) &&
                  strcmp(json_object_get_string(o), "api") == 0);
            CHECK(json_object_object_get_ex(j, "layout", &o) &&
                  json_object_object_get_ex(o, "spacing", &p) && json_object_get_double(p) == 0.6);
            CHECK(strcmp(json_object_to_json_string(p), "0.6") == 0);
            CHECK(json_object_object_get_ex(j, "analyses", &o) &&
                  json_object_object_get_ex(o, "bands", &o) &&
                  json_object_object_get_ex(o, "edge_scan_points", &p) &&
                  json_object_get_int(p) == 4000);
            CHECK(!json_object_object_get_ex(j, "foundation", &o));
            json_object_put(j);
        }
        ft_study_set_free(&set);
    }
    CHECK(ft_study_json(NULL) == NULL);
}

static void cleanup(void)
{
    static const char *const names[] = {
        "minimal.study.yaml", "vshaped.yaml", "winkler.yaml", "series.yaml", "titled.yaml",
        "anchors.yaml",       "base.yaml",    "custom.yaml",  "sweep.yaml",  "product.yaml",
        "zip.yaml",           "nozip.yaml",   "layouts.yaml", "create.yaml", "huge.yaml",
        "comments.yaml",      "scalar.yaml",  "api.yaml",     NULL};
    st_remove_all(tmpdir, names);
}

int main(void)
{
    st_mkdtemp(tmpdir, sizeof tmpdir, "ft-study");
    test_format();
    test_defaults();
    test_anchors();
    test_overrides();
    test_sweeps();
    test_files();
    test_empty_names();
    test_api();
    cleanup();
    return ftt_summary("study_load");
}
