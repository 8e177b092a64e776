/* Bad input to the two-rail model gets the clear error of every other key (issue 14, last
 * check): FT_ERR_INVALID and one message "key.path: what is wrong (what was expected)" naming the
 * study key of docs/theory-two-rail.md ("Study keys"), the exact text checked; the
 * cell is left empty. Plans refuse bad defects, loads and responses the same way, *plan NULL. */
#include "trt.h"

static const ft_rail uic60 = FTT_UIC60;

typedef struct bad {
    const char *what;
    const char *message;      /* the whole message */
} bad;

/* Build with the given pieces; the status must be FT_ERR_INVALID and the message exact. */
static void expect(const bad *b, const ft_support *pad, const ft_layout *layout,
                   const ft_track *track)
{
    ft_track_cell c;
    char err[512] = "";
    const ft_status st = ft_track_cell_build(&c, &uic60, pad, layout, track, err, sizeof err);
    const int ok = st == FT_ERR_INVALID && strcmp(err, b->message) == 0 && c.sleepers == NULL
                   && c.n_sleepers == 0;
    ftt_check(ok, "%s: \"%s\"%s", b->what, err, ok ? "" : " (expected that message)");
    if (!ok)
        printf("     expected: \"%s\"\n", b->message);
    if (st == FT_OK)
        ft_track_cell_free(&c);
}

static ft_track standard(void)
{
    ft_track t = {.gauge = TRT_GAUGE};
    t.sleeper = trt_beam(FT_BEAM_TIMOSHENKO);
    return t;
}

static void cell_errors(void)
{
    const ft_support pad = trt_pad();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track t;

    t = standard();
    t.sleeper.crack = (ft_crack){.present = 1, .position = 1.5};
    expect(&(bad){"crack outside the sleeper",
                  "track.sleeper.crack.position: 1.5 m is outside the sleeper (expected |y| < 1.3)"},
           &pad, &classic, &t);

    t = standard();
    t.sleeper.crack = (ft_crack){.present = 1, .position = 0.75};
    expect(&(bad){"crack on a rail seat", "track.sleeper.crack.position: on the rail seat of rail 1 "
                  "(expected a crack beside the seat)"}, &pad, &classic, &t);

    t = standard();
    t.sleeper.model = FT_SLEEPER_RIGID;
    t.sleeper.crack = (ft_crack){.present = 1, .position = 0.2};
    expect(&(bad){"crack in a rigid sleeper",
                  "track.sleeper.crack: a crack needs a beam sleeper (model: beam)"}, &pad, &classic, &t);

    t = standard();
    t.offset = 0.6;
    expect(&(bad){"rail seat beyond the sleeper's end", "track.offset: the rail seat of rail 1 at "
                  "y = 1.35 m lies beyond the sleeper's ends (expected |y| < 1.3)"}, &pad, &classic, &t);

    t = standard();
    t.gauge = 2.7;
    expect(&(bad){"gauge that does not fit the sleeper", "track.gauge: 2.7 m does not fit the "
                  "sleeper (rail seats at -/+1.35 m along it, beyond its ends at -/+1.3 m; "
                  "expected gauge < length cos(angle) = 2.6)"}, &pad, &classic, &t);

    t = standard();
    t.sleeper.length = 1.55;
    t.sleeper.bed[0].from = -0.775;
    t.sleeper.bed[0].to = 0.775;
    const ft_layout v20 = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 20.0};
    expect(&(bad){"skewed sleepers that no longer fit", "track.gauge: 1.5 m does not fit the sleeper "
                  "(rail seats at -/+0.798133 m along it, beyond its ends at -/+0.775 m; expected "
                  "gauge < length cos(angle) = 1.45652)"}, &pad, &v20, &t);
    t = standard();
    const ft_layout vs = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 30.0};
    expect(&(bad){"v-shaped sleepers past each other", "layout.angle_deg: 30 degrees skews the "
                  "sleepers past each other (expected gauge tan(angle) < spacing)"}, &pad, &vs, &t);

    t = standard();
    const ft_layout vg = {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6, .angle_deg = 10.0, .gauge = 1.435};
    expect(&(bad){"v-shaped gauge against the track gauge", "layout.gauge: 1.435 m differs from "
                  "track.gauge 1.5 m (a two-rail v-shaped layout takes the track gauge)"}, &pad, &vg, &t);

    t = standard();
    t.sleeper.n_bed = 2;
    t.sleeper.bed[1] = t.sleeper.bed[0];
    t.sleeper.bed[0].to = 0.2;
    expect(&(bad){"overlapping bed zones", "track.sleeper.ballast.zones[1]: overlaps zone 0"}, &pad,
           &classic, &t);
    t.sleeper.bed[1].from = 0.2;
    t.sleeper.bed[1].to = 1.4;
    expect(&(bad){"bed zone beyond the sleeper", "track.sleeper.ballast.zones[1]: [0.2, 1.4] m must "
                  "lie on the sleeper, from < to (expected within [-1.3, 1.3])"}, &pad, &classic, &t);

    t = standard();
    t.sleeper.bed[0].modulus.stiffness = -1.0;
    expect(&(bad){"negative bed modulus", "track.sleeper.ballast.zones[0].stiffness_per_m: must be > 0, "
                  "loss factor and damping >= 0"}, &pad, &classic, &t);

    t = standard();
    t.sleeper.A = 0.0;
    expect(&(bad){"Timoshenko sleeper without A",
                  "track.sleeper.A: must be > 0 for a timoshenko sleeper"}, &pad, &classic, &t);

    t = standard();
    ft_support one_rail = FTT_CHAIN;
    expect(&(bad){"one-rail sleeper in a two-rail track", "support.sleeper: the sleeper and its "
                  "ballast of a two-rail track are track.sleeper (support.sleeper and "
                  "support.ballast belong to one-rail studies)"}, &one_rail, &classic, &t);

    const ft_support rigid = {.kind = FT_SUPPORT_RIGID};
    expect(&(bad){"rigid support", "support: a rigid support has no rail seat (a two-rail track "
                  "needs pads on sleepers)"}, &rigid, &classic, &t);

    const ft_layout cont = {.kind = FT_LAYOUT_CONTINUOUS};
    expect(&(bad){"continuous layout", "layout.kind: continuous has no sleepers (expected classic, "
                  "bi-periodic, v-shaped, double-fastener or custom with two rails)"}, &pad, &cont, &t);

    ft_custom_support cs[2] = {{0.0, trt_pad()}, {0.6, trt_pad()}};
    const ft_layout custom = {.kind = FT_LAYOUT_CUSTOM, .period = 1.2, .n_custom = 2, .custom = cs};
    const ft_sleeper one = trt_beam(FT_BEAM_EULER_BERNOULLI);
    t.n_custom = 1;
    t.custom = &one;
    expect(&(bad){"custom sleepers against custom supports", "track.custom: 1 sleepers for 2 custom "
                  "supports (expected one each)"}, &pad, &custom, &t);
}

/* Plans: status FT_ERR_INVALID, *plan NULL, the message exact. */
static void plan_errors(void)
{
    const ft_support pad = trt_pad();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track t = standard();
    t.sleeper.model = FT_SLEEPER_RIGID;
    ft_track_cell cell = trt_cell(&uic60, &pad, &classic, &t);
    const ft_track_load load = {FT_LOAD_RAIL0, 0.1};
    const ft_track_point pt = {0, 0.1};
    const struct {
        const char *what;
        ft_track_defect d;
        const char *message;
    } cases[] = {
        {"crack in a rigid sleeper (defect)",
         {.sleeper = 2, .seat = -1, .kind = FT_DEFECT_FRACTURED, .crack = {.present = 1, .position = 0.3}},
         "defects[0].crack: sleeper 2 is rigid (a crack needs a beam sleeper)"},
        {"seat out of range", {.sleeper = 0, .seat = 2, .kind = FT_DEFECT_MISSING},
         "defects[0].seat: 2 (expected rail 0 or 1, or the sleeper)"},
        {"fractured without factor", {.sleeper = 1, .seat = -1, .kind = FT_DEFECT_FRACTURED},
         "defects[0].stiffness_factor: must be in (0, 1]"},
        {"crack at a seat", {.sleeper = 1, .seat = 0, .kind = FT_DEFECT_FRACTURED,
                             .crack = {.present = 1, .position = 0.3}},
         "defects[0].crack: a crack belongs to the sleeper, not a seat"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ft_track_receptance_plan *p = (ft_track_receptance_plan *)&cell; /* must become NULL */
        char err[256] = "";
        const ft_status st = ft_track_receptance_plan_create(&p, &cell, &cases[i].d, 1, &load, 1,
                                                             &pt, 1, NULL, 0, 3000.0, err, sizeof err);
        const int ok = st == FT_ERR_INVALID && p == NULL && strcmp(err, cases[i].message) == 0;
        ftt_check(ok, "%s: \"%s\"", cases[i].what, err);
        if (!ok)
            printf("     expected: \"%s\"\n", cases[i].message);
        if (st == FT_OK)
            ft_track_receptance_plan_destroy(p);
    }
    ft_track_cell_free(&cell);
}

int main(void)
{
    cell_errors();
    plan_errors();
    return ftt_summary("test_tr_bad");
}
