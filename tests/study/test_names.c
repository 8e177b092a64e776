/* tests/study — the library's enum names and request defaults, which the study loader uses
 * instead of spelling them itself: every name reads back as its value, NULL outside the enum,
 * any other word refused; a loaded study holds exactly the library's defaults.
 */
#include "floqtrack/moving_load.h"
#include "floqtrack/moving_periodic.h"
#include "study_test.h"

/* name(v) for v = 0 .. n-1 reads back as v through from_name; NULL outside; other words and
 * NULL are refused with the value untouched. */
#define CHECK_NAMES(type, fn, n)                                                                   \
    do {                                                                                           \
        type v_ = (type)0;                                                                         \
        for (int i_ = 0; i_ < (n); i_++) {                                                         \
            const char *name_ = fn##_name((type)i_);                                               \
            CHECK(name_ != NULL && fn##_from_name(name_, &v_) == FT_OK && (int)v_ == i_);          \
        }                                                                                          \
        CHECK(fn##_name((type)(n)) == NULL && fn##_name((type)-1) == NULL);                        \
        v_ = (type)1;                                                                              \
        CHECK(fn##_from_name("no-such-word", &v_) == FT_ERR_INVALID && (int)v_ == 1);              \
        CHECK(fn##_from_name(NULL, &v_) == FT_ERR_INVALID && (int)v_ == 1);                        \
        CHECK(fn##_from_name(fn##_name((type)0), NULL) == FT_ERR_INVALID);                         \
    } while (0)

static void test_names(void)
{
    /* every public enum with names, and its number of values */
#define EACH_ENUM(X)                                                                               \
    X(ft_beam_theory, 3) X(ft_support_kind, 2) X(ft_layout_kind, 6) X(ft_band_kind, 2)             \
    X(ft_defect_kind, 3) X(ft_position_kind, 3) X(ft_td_speed_unit, 2) X(ft_td_surface_kind, 5)    \
    X(ft_td_defect_kind, 3) X(ft_moving_critical_kind, 6) X(ft_moving_cut_on_kind, 3)              \
    X(ft_moving_periodic_resonance_kind, 3)
#define CHECK_ENUM(type, n) CHECK_NAMES(type, type, n);
    EACH_ENUM(CHECK_ENUM)
    /* the words of the study format and of the tables */
    CHECK_STR(ft_beam_theory_name(FT_BEAM_TIMOSHENKO), "timoshenko");
    CHECK_STR(ft_support_kind_name(FT_SUPPORT_RIGID), "rigid");
    CHECK_STR(ft_layout_kind_name(FT_LAYOUT_DOUBLE_FASTENER), "double-fastener");
    CHECK_STR(ft_band_kind_name(FT_BAND_PASS), "pass");
    CHECK_STR(ft_td_speed_unit_name(FT_TD_SPEED_KM_H), "km/h");
    CHECK_STR(ft_td_defect_kind_name(FT_TD_DEFECT_MISSING), "missing");
    CHECK_STR(ft_moving_periodic_resonance_kind_name(FT_MP_RES_PINNED_PINNED), "pinned_pinned");
    /* the time-domain defects are the frequency domain's, word for word */
    for (int i = 0; i < 3; i++)
        CHECK_STR(ft_td_defect_kind_name((ft_td_defect_kind)i),
                  ft_defect_kind_name((ft_defect_kind)i));
}

static const char study[] =
    "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}\n"
    "support: {pad: {stiffness: 120e6}, sleeper: {mass: 140}, ballast: {stiffness: 50e6}}\n"
    "layout: {kind: v-shaped, spacing: 0.6, angle_deg: 5}\n"
    "analyses:\n"
    "  bands: {f_min: 10, f_max: 3000, f_step: 5}\n"
    "  crosscheck: {}\n"
    "  moving_load: {speed: {min: 10, points: 1}}\n"
    "  time_domain:\n"
    "    speeds: {min: 40}\n"
    "    vehicle: {wheel_mass: 586, hertz: {wheel_radius: 0.46, rail_profile_radius: 0.3}}\n"
    "    track_length: 60\n";

static void test_defaults(void)
{
    char dir[512], path[1024];
    ft_study_set set;
    ft_diag d;
    st_mkdtemp(dir, sizeof dir, "ft-names");
    snprintf(path, sizeof path, "%s/defaults.yaml", dir);
    FILE *fp = fopen(path, "w");
    if (!fp || fputs(study, fp) < 0 || fclose(fp) != 0) {
        perror(path);
        exit(1);
    }
    if (ft_study_load(path, NULL, 0, &set, &d) != FT_OK) {
        st_print_diag(&d);
        ftt_count(0);
    } else {
        const ft_study *s = &set.cases[0].study;
        ft_bands_request b;
        ft_crosscheck_request x;
        ft_hertz_geometry g;
        ft_layout l;
        ft_bands_request_defaults(&b);
        CHECK_NUM(b.edge_rel_tol, 1e-12);
        CHECK(b.edge_scan_points == 4000);
        CHECK_NUM(s->bands.edge_rel_tol, b.edge_rel_tol);
        CHECK(s->bands.edge_scan_points == b.edge_scan_points);
        ft_crosscheck_request_defaults(&x);
        CHECK_NUM(x.f_min, 20.0);
        CHECK_NUM(x.f_max, 2000.0);
        CHECK(x.points == 12 && x.n_cells == 10 && x.n_speeds == 3);
        CHECK_NUM(x.track_length, 120.0);
        CHECK_NUM(x.speeds_kmh[2], 300.0);
        CHECK_NUM(s->crosscheck.f_min, x.f_min);
        CHECK_NUM(s->crosscheck.f_max, x.f_max);
        CHECK_NUM(s->crosscheck.track_length, x.track_length);
        CHECK(s->crosscheck.points == x.points && s->crosscheck.n_cells == x.n_cells);
        CHECK(s->crosscheck.n_speeds == x.n_speeds);
        for (size_t i = 0; i < x.n_speeds; i++)
            CHECK_NUM(s->crosscheck.speeds_kmh[i], x.speeds_kmh[i]);
        ft_hertz_geometry_defaults(&g);
        CHECK_NUM(g.E, 2.1e11);
        CHECK_NUM(g.poisson, 0.3);
        CHECK_NUM(s->time_domain.hertz.E, g.E);
        CHECK_NUM(s->time_domain.hertz.poisson, g.poisson);
        /* the library's "0: the default" and the defaults function are one value */
        double c_default, c_zero;
        g.wheel_radius = 0.46;
        g.rail_profile_radius = 0.3;
        CHECK(ft_hertz_constant(&g, &c_default, NULL, 0) == FT_OK);
        g.E = 0.0;
        g.poisson = 0.0;
        CHECK(ft_hertz_constant(&g, &c_zero, NULL, 0) == FT_OK);
        CHECK_NUM(c_zero, c_default);
        CHECK_NUM(s->time_domain.vehicle.hertz_constant, c_default);
        ft_layout_defaults(&l, FT_LAYOUT_VSHAPED);
        CHECK(l.kind == FT_LAYOUT_VSHAPED);
        CHECK_NUM(l.gauge, 1.5);
        CHECK_NUM(s->layout.gauge, l.gauge);
        ft_moving_request mq;
        ft_moving_request_defaults(&mq);
        CHECK_NUM(mq.force_n, 1.0);
        CHECK(mq.boundary_points == 201 && mq.outputs != 0);
        CHECK_NUM(s->moving.F, mq.force_n);
        ft_layout_defaults(&l, FT_LAYOUT_CONTINUOUS);
        CHECK_NUM(l.period, 1.0);
        ft_study_set_free(&set);
    }
    remove(path);
    rmdir(dir);
}

int main(void)
{
    test_names();
    test_defaults();
    return ftt_summary("study_names");
}
