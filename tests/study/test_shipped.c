/* tests/study — every study shipped in studies/ loads, and says what its file says.
 *
 * Usage: test_study_shipped STUDIES_DIR. Loads every *.yaml in the folder (a new study that
 * does not load fails here), then checks the values of each known study one by one.
 */
#include <dirent.h>

#include "study_test.h"

static char dir[1024];

static int load(const char *name, ft_study_set *set)
{
    char path[1400];
    ft_diag d;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (ft_study_load(path, NULL, 0, set, &d) != FT_OK) {
        fprintf(stderr, "%s does not load\n", path);
        st_print_diag(&d);
        ftt_count(0);
        return -1;
    }
    CHECK(set->n_cases >= 1);
    CHECK_STR(set->path, path);
    return 0;
}

static void check_uic60(const ft_rail *r, ft_beam_theory beam)
{
    CHECK(r->beam == beam);
    CHECK_NUM(r->E, 2.1e11);
    CHECK_NUM(r->second_moment, 3.055e-5);
    CHECK_NUM(r->mass, 60.0);
    if (beam != FT_BEAM_EULER_BERNOULLI)
        CHECK_NUM(r->A, 7.69e-3);
    if (beam == FT_BEAM_TIMOSHENKO) {
        CHECK_NUM(r->G, 8.1e10);
        CHECK_NUM(r->kappa, 0.4);
    }
}

/* pad 120e6/0.25, sleeper 140 kg, ballast 50e6/1.0: the support of most studies. */
static void check_classic_support(const ft_support *s, double pad)
{
    CHECK(s->kind == FT_SUPPORT_ELASTIC);
    CHECK_NUM(s->pad.stiffness, pad);
    CHECK_NUM(s->pad.loss_factor, 0.25);
    CHECK_NUM(s->pad.damping, 0);
    CHECK(s->has_sleeper);
    CHECK_NUM(s->sleeper_mass, 140);
    CHECK_NUM(s->sleeper_pitch_inertia, 0);
    CHECK(s->has_ballast);
    CHECK_NUM(s->ballast.stiffness, 50e6);
    CHECK_NUM(s->ballast.loss_factor, 1.0);
    CHECK_NUM(s->ballast.damping, 0);
    CHECK_NUM(s->ballast_pitch.stiffness, 0); /* derived by the model */
}

static void check_bands_step(const ft_bands_request *b, double f_min, double f_max, double step)
{
    CHECK_NUM(b->f_min, f_min);
    CHECK_NUM(b->f_max, f_max);
    CHECK_NUM(b->f_step, step);
    CHECK(b->points == 0);
    CHECK(!b->log_spacing);
    CHECK_NUM(b->edge_rel_tol, 1e-12);
    CHECK(b->edge_scan_points == 4000);
}

static void test_classic(void)
{
    ft_study_set set;
    if (load("classic.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    CHECK(set.n_cases == 1 && !set.is_sweep && set.cases[0].n_swept == 0);
    CHECK_STR(s->title, "Classic ballasted track, UIC60 on 0.6 m sleepers");
    check_uic60(&s->rail, FT_BEAM_TIMOSHENKO);
    CHECK_NUM(s->rail.loss_factor, 0.02);
    CHECK(s->has_support && !s->has_foundation);
    check_classic_support(&s->support, 120e6);
    CHECK(s->layout.kind == FT_LAYOUT_CLASSIC);
    CHECK_NUM(s->layout.spacing, 0.6);
    CHECK(s->n_support_types == 0 && s->n_custom == 0 && s->layout.custom == NULL);
    CHECK(s->bands_enabled);
    check_bands_step(&s->bands, 10, 3000, 5);
    ft_study_set_free(&set);
}

static void test_classic_euler(void)
{
    ft_study_set set;
    if (load("classic-euler.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    check_uic60(&s->rail, FT_BEAM_EULER_BERNOULLI);
    CHECK_NUM(s->rail.A, 0);
    check_classic_support(&s->support, 120e6);
    CHECK(s->layout.kind == FT_LAYOUT_CLASSIC);
    CHECK_NUM(s->layout.spacing, 0.6);
    check_bands_step(&s->bands, 10, 3000, 5);
    ft_study_set_free(&set);
}

static void test_biperiodic(void)
{
    ft_study_set set;
    if (load("biperiodic.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    check_uic60(&s->rail, FT_BEAM_TIMOSHENKO);
    check_classic_support(&s->support, 120e6);
    CHECK(s->layout.kind == FT_LAYOUT_BIPERIODIC);
    CHECK_NUM(s->layout.spacings[0], 0.5);
    CHECK_NUM(s->layout.spacings[1], 0.7);
    ft_study_set_free(&set);
}

static void test_vshaped(void)
{
    ft_study_set set;
    if (load("v-shaped.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    CHECK(s->layout.kind == FT_LAYOUT_VSHAPED);
    CHECK_NUM(s->layout.spacing, 0.6);
    CHECK_NUM(s->layout.angle_deg, 10);
    CHECK_NUM(s->layout.gauge, 1.5);
    ft_study_set_free(&set);
}

static void test_double_fastener(void)
{
    ft_study_set set;
    if (load("double-fastener.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    CHECK(s->layout.kind == FT_LAYOUT_DOUBLE_FASTENER);
    CHECK_NUM(s->layout.spacing, 0.65);
    CHECK_NUM(s->layout.fastener_gap, 0.25);
    CHECK_NUM(s->support.pad.stiffness, 200e6);
    CHECK_NUM(s->support.pad.loss_factor, 0.25);
    CHECK_NUM(s->support.sleeper_mass, 200);
    CHECK_NUM(s->support.sleeper_pitch_inertia, 4);
    CHECK_NUM(s->support.ballast.stiffness, 60e6);
    CHECK_NUM(s->support.ballast.loss_factor, 1.0);
    CHECK_NUM(s->support.ballast_pitch.stiffness, 0);
    CHECK_NUM(s->support.ballast_pitch.loss_factor, 1.0);
    ft_study_set_free(&set);
}

static void test_custom(void)
{
    ft_study_set set;
    if (load("custom.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    CHECK(s->layout.kind == FT_LAYOUT_CUSTOM);
    CHECK_NUM(s->layout.period, 1.2);
    CHECK(s->n_support_types == 1);
    if (s->n_support_types == 1) {
        CHECK_STR(s->support_types[0].name, "soft");
        CHECK_NUM(s->support_types[0].support.pad.stiffness, 60e6);
        CHECK_NUM(s->support_types[0].support.sleeper_mass, 140);
        CHECK_NUM(s->support_types[0].support.ballast.stiffness, 50e6);
    }
    CHECK(s->n_custom == 2 && s->layout.n_custom == 2);
    CHECK(s->layout.custom == s->custom_resolved);
    if (s->n_custom == 2) {
        CHECK_NUM(s->custom[0].x, 0.0);
        CHECK_STR(s->custom[0].type, "");
        CHECK_NUM(s->custom[1].x, 0.55);
        CHECK_STR(s->custom[1].type, "soft");
        CHECK_NUM(s->custom_resolved[0].x, 0.0);
        CHECK_NUM(s->custom_resolved[0].support.pad.stiffness, 120e6); /* top-level support */
        CHECK_NUM(s->custom_resolved[1].x, 0.55);
        CHECK_NUM(s->custom_resolved[1].support.pad.stiffness, 60e6);
        CHECK_NUM(s->custom_resolved[1].support.ballast.loss_factor, 1.0);
    }
    ft_study_set_free(&set);
}

static void test_rigid(void)
{
    ft_study_set set;
    if (load("rigid.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    check_uic60(&s->rail, FT_BEAM_EULER_BERNOULLI);
    CHECK_NUM(s->rail.loss_factor, 0);
    CHECK(s->has_support && s->support.kind == FT_SUPPORT_RIGID);
    CHECK(!s->support.has_sleeper && !s->support.has_ballast);
    CHECK_NUM(s->layout.spacing, 0.6);
    check_bands_step(&s->bands, 10, 5000, 5);
    ft_study_set_free(&set);
}

static void test_continuous(void)
{
    ft_study_set set;
    if (load("continuous.yaml", &set))
        return;
    const ft_study *s = &set.cases[0].study;
    check_uic60(&s->rail, FT_BEAM_EULER_BERNOULLI);
    CHECK(!s->has_support && s->has_foundation);
    CHECK_NUM(s->foundation.stiffness, 1e8);
    CHECK_NUM(s->foundation.loss_factor, 0.1);
    CHECK(s->layout.kind == FT_LAYOUT_CONTINUOUS);
    CHECK_NUM(s->layout.period, 1.0);
    ft_study_set_free(&set);
}

static void test_sweep_pads(void)
{
    static const double spacing[3] = {0.55, 0.6, 0.65};
    static const double pad[3] = {60e6, 200e6, 600e6};
    static const char *const pad_text[3] = {"60e6", "200e6", "600e6"};
    ft_study_set set;
    if (load("sweep-pads.yaml", &set))
        return;
    CHECK(set.is_sweep && set.n_cases == 9);
    for (size_t i = 0; i < set.n_cases && i < 9; i++) {
        const ft_study_case *c = &set.cases[i];
        CHECK_NUM(c->study.layout.spacing, spacing[i / 3]);
        CHECK_NUM(c->study.support.pad.stiffness, pad[i % 3]);
        CHECK_NUM(c->study.support.sleeper_mass, 140);
        check_bands_step(&c->study.bands, 10, 3000, 10);
        CHECK(c->n_swept == 2);
        if (c->n_swept == 2) {
            CHECK_STR(c->swept_paths[0], "layout.spacing");
            CHECK_STR(c->swept_paths[1], "support.pad.stiffness");
            CHECK_STR(c->swept_values[1], pad_text[i % 3]);
        }
    }
    CHECK_STR(set.cases[0].swept_values[0], "0.55");
    ft_study_set_free(&set);
}

int main(int argc, char **argv)
{
    DIR *d;
    struct dirent *e;
    int n = 0;

    if (argc != 2) {
        fprintf(stderr, "usage: %s STUDIES_DIR\n", argv[0]);
        return 2;
    }
    snprintf(dir, sizeof dir, "%s", argv[1]);

    d = opendir(dir);
    if (!d) {
        perror(dir);
        return 1;
    }
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        ft_study_set set;
        if (len < 6 || strcmp(e->d_name + len - 5, ".yaml") != 0)
            continue;
        if (load(e->d_name, &set) == 0) {
            st_check_json_roundtrip(&set);
            ft_study_set_free(&set);
        }
        n++;
    }
    closedir(d);
    CHECK(n >= 9);

    test_classic();
    test_classic_euler();
    test_biperiodic();
    test_vshaped();
    test_double_fastener();
    test_custom();
    test_rigid();
    test_continuous();
    test_sweep_pads();
    return ftt_summary("study_shipped");
}
