/* tests/run — two-rail studies end to end (issue 14): study file -> ft_study_load -> ft_run_case.
 *
 *  1. Wiring: a two-rail study with every kind of key (a beam sleeper on two bed zones with an
 *     under-sleeper pad, a sleeper type on a custom support, defects on a sleeper and on a rail
 *     seat, a crack, loads of every kind at a support, mid-span and an offset, sleeper
 *     responses) gives through the loader and the runner exactly the numbers of the library
 *     called directly with the same structs filled by hand (same functions, same inputs: the
 *     tables must agree bit for bit).
 *  2. The symmetric rigid two-rail track in phase is the one-rail track with the half-sleeper
 *     (docs/theory-two-rail.md, "The symmetry split"; tests/two_rail/test_tr_single.c checks the
 *     library to 1e-13): the two studies' in-phase headline figures and tables agree to 1e-10.
 *     Exception, with its reason: a refined resonance frequency is where |alpha| is flat,
 *     |alpha| ~ a (1 - c (df/f)^2), so two computations of |alpha| that differ by round-off
 *     eps ~ 1e-15 place it apart by up to sqrt(eps / c) relative; c is about 1e-2 for the
 *     heavily damped full-track peak (1.6e-7 observed), so these figures are compared to 1e-6
 *     (their magnitudes, flat there, to 1e-10).
 *  3. Resonances named by their physics (issue 16 item 5 for two rails): the in-phase and
 *     out-of-phase peaks above a support are named by the closed-form estimates of their
 *     family's chain (heave: M / 2, k_heave / 2 per seat; roll: J / (2 a^2), k_roll / (2 a^2)),
 *     each figure within 15 % of its estimate, computed here. A slab-type track (a rigid
 *     sleeper on a bed 1000 times stiffer than its soft pads) has no full-track resonance: its
 *     first peak, at sqrt(k_p / (m P)) / 2 pi = 127 Hz, is the rail on its pads (main named it
 *     full-track, by its order).
 *  4. Beam sleepers' own modes (issue 16 item 5): above a beam sleeper, an in-phase peak at which
 *     the sleeper's seat moves with the rail (more than half the rail's |w|) is named
 *     sleeper-mode-<n>, n the nearest of the sleeper's modes alone on its bed. On a uniform bed
 *     k an Euler-Bernoulli free-free sleeper has the closed form omega_n^2 = (EI beta_n^4 + k) /
 *     (rho A), beta_n L = 4.7300, 7.8532, 10.9956, 14.1372 (the two rigid modes, heave and
 *     roll, both at k / (rho A)): ft_sleeper_modes against it, modes 1-6, to 1e-9 (measured
 *     3.4e-10); then the track (pads 100, 50 and 25 MN/m): the wheelset moves the symmetric modes only, so the peaks named are modes 3 (the
 *     first bending mode) and 5 (the third), never an antisymmetric one. Mode 3 has its nodes
 *     3 cm from the seats (the pads' first-order shift 2 k_p phi(a)^2 / M is 0.4 %): within
 *     0.5 % of the closed form. Mode 5 is stiffened by the pads, to first order
 *     Delta(omega^2) = 2 k_p phi_5(a)^2 / M (phi normalised to mean square 1; phi_5(a)^2 =
 *     1.731): its shift over the closed form halves with k_p (measured 35.0, 17.2, 8.7 Hz: ratios
 *     2.03, 1.98; checked 2 +- 0.1) and is 1 to 2 first-order shifts (measured 1.43: the pad acts
 *     through the rail, whose mass in series stiffens it above the rail-on-pad resonance). The
 *     peak near the pinned-pinned frequency, where the pads isolate the sleeper (seat / rail
 *     0.01 - 0.04), stays a plain peak.
 */
#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static char dir[512];

static const char rail_yaml[] = "rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, "
                                "A: 7.69e-3, G: 8.1e10, kappa: 0.4, loss_factor: 0.02}\n";

/* Write text to dir/name and load it (one case expected). */
static int load_text(const char *name, const char *text, ft_study_set *set)
{
    char path[700];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0)
        return ftt_check(0, "%s: cannot write %s", name, path);
    ft_diag d;
    char line[2048] = "";
    const ft_status st = ft_study_load(path, NULL, 0, set, &d);
    if (st != FT_OK)
        ft_diag_format(&d, line, sizeof line);
    remove(path);
    return ftt_check(st == FT_OK, "%s loads%s%s", name, st == FT_OK ? "" : ": ", line);
}

static ft_run *run_case(const ft_study *s, const char *what)
{
    ft_run *run = NULL;
    if (ft_run_case(&run, s, NULL) != FT_OK) {
        ftt_check(0, "%s runs: %s", what, ft_errmsg());
        return NULL;
    }
    return run;
}

/* Every number of table a (the runner's) equals the one of table b (made directly): bit for
 * bit (rtol 0) or to rtol. */
static void same_table(const char *what, const ft_table *a, const ft_table *b, double rtol)
{
    int ok = a && b && ft_table_rows(a) == ft_table_rows(b) && ft_table_cols(a) == ft_table_cols(b)
             && ft_table_rows(a) > 0;
    double worst = 0.0;
    for (size_t c = 0; ok && c < ft_table_cols(a); c++)
        for (size_t r = 0; ok && r < ft_table_rows(a); r++) {
            const ft_column_type t = ft_table_column_type(a, c);
            if (t == FT_COL_TEXT)
                ok = !strcmp(ft_table_get_text(a, r, c), ft_table_get_text(b, r, c));
            else if (t == FT_COL_INT)
                ok = ft_table_get_int(a, r, c) == ft_table_get_int(b, r, c);
            else {
                const double x = ft_table_get_double(a, r, c), y = ft_table_get_double(b, r, c);
                const double e = x == y ? 0.0 : fabs(x - y) / fmax(fabs(y), 1e-300);
                worst = fmax(worst, e);
                ok = e <= rtol;
            }
        }
    ftt_check(ok, "%s: %zu rows the same (largest relative difference %.3g, rtol %.1g)", what,
              a ? ft_table_rows(a) : 0, worst, rtol);
}

/* ---- 1. the loader and the runner against the library called directly -------------------- */

static const char wiring_yaml[] =
    "track:\n"
    "  rails: 2\n"
    "  gauge: 1.5\n"
    "  offset: 0.02\n"
    "  sleeper:\n"
    "    model: beam\n"
    "    length: 2.6\n"
    "    mass: 320\n"
    "    beam: timoshenko\n"
    "    E: 33e9\n"
    "    I: 1.4e-4\n"
    "    A: 0.04904\n"
    "    G: 13.75e9\n"
    "    kappa: 0.8333\n"
    "    loss_factor: 0.01\n"
    "    usp: {stiffness_per_m: 9e7, loss_factor: 0.1}\n"
    "    ballast:\n"
    "      zones:\n"
    "        - {from: -1.3, to: -0.5, stiffness_per_m: 6e7, loss_factor: 1.0}\n"
    "        - {from: -0.5, to: 1.3, stiffness_per_m: 3e7, damping: 2e4}\n"
    "  sleeper_types:\n"
    "    light: {model: rigid, length: 2.4, mass: 200, roll_inertia: 80,\n"
    "            ballast: {stiffness_per_m: 4e7, loss_factor: 0.8}}\n"
    "support: {pad: {stiffness: 120e6, loss_factor: 0.25}}\n"
    "support_types: {soft: {pad: {stiffness: 60e6, loss_factor: 0.3}}}\n"
    "layout:\n"
    "  kind: custom\n"
    "  period: 1.2\n"
    "  supports: [{x: 0.0}, {x: 0.55, support: soft, sleeper: light}]\n"
    "defects:\n"
    "  - {sleeper: 2, kind: fractured, crack: {position: -0.3, rotational_stiffness: 2e6,\n"
    "     shear_stiffness: 0}}\n"
    "  - {sleeper: 1, seat: 1, kind: fractured, stiffness_factor: 0.5}\n"
    "analyses:\n"
    "  bands: {f_min: 20, f_max: 1500, f_step: 10}\n"
    "  receptance:\n"
    "    f_min: 20\n"
    "    f_max: 1500\n"
    "    points: 40\n"
    "    loads: [{kind: rail1, at: support}, {kind: in-phase, at: midspan},\n"
    "            {kind: out-of-phase, at: 0.8}, {kind: rail0}]\n"
    "    response_at: [0.3, 2.4]\n"
    "    sleepers: [2, 1]\n"
    "    tdr_load_at: support\n";

/* The same track as plain structs. */
static void wiring_direct(ft_track_cell *cell, ft_track_defect defects[2], ft_track *track,
                          ft_sleeper *custom, ft_custom_support cs[2])
{
    const ft_rail rail = {.beam = FT_BEAM_TIMOSHENKO, .E = 2.1e11, .second_moment = 3.055e-5,
                          .mass = 60.0, .A = 7.69e-3, .G = 8.1e10, .kappa = 0.4,
                          .loss_factor = 0.02};
    ft_sleeper beam = {.model = FT_SLEEPER_BEAM, .length = 2.6, .mass = 320, .beam =
                       FT_BEAM_TIMOSHENKO, .E = 33e9, .second_moment = 1.4e-4, .A = 0.04904,
                       .G = 13.75e9, .kappa = 0.8333, .loss_factor = 0.01, .n_bed = 2,
                       .has_usp = 1, .usp = {9e7, 0.1, 0.0}};
    beam.bed[0] = (ft_bed_zone){-1.3, -0.5, {6e7, 1.0, 0.0}};
    beam.bed[1] = (ft_bed_zone){-0.5, 1.3, {3e7, 0.0, 2e4}};
    ft_sleeper light = {.model = FT_SLEEPER_RIGID, .length = 2.4, .mass = 200,
                        .roll_inertia = 80, .n_bed = 0};
    light.bed[0].modulus = (ft_spring){4e7, 0.8, 0.0};
    custom[0] = beam;
    custom[1] = light;
    *track = (ft_track){.gauge = 1.5, .offset = 0.02, .sleeper = beam, .n_custom = 2,
                        .custom = custom};
    const ft_support pad = {.kind = FT_SUPPORT_ELASTIC, .pad = {120e6, 0.25, 0.0}};
    cs[0] = (ft_custom_support){0.0, pad};
    cs[1] = (ft_custom_support){0.55, {.kind = FT_SUPPORT_ELASTIC, .pad = {60e6, 0.3, 0.0}}};
    const ft_layout layout = {.kind = FT_LAYOUT_CUSTOM, .period = 1.2, .n_custom = 2,
                              .custom = cs};
    char err[256] = "";
    if (ft_track_cell_build(cell, &rail, &pad, &layout, track, err, sizeof err) != FT_OK)
        ftt_check(0, "the direct cell builds: %s", err);
    defects[0] = (ft_track_defect){.sleeper = 2, .seat = -1, .kind = FT_DEFECT_FRACTURED,
                                   .crack = {.present = 1, .position = -0.3,
                                             .rotational = {2e6, 0.0, 0.0}, .shear_flexible = 1,
                                             .shear = {0.0, 0.0, 0.0}}};
    defects[1] = (ft_track_defect){.sleeper = 1, .seat = 1, .kind = FT_DEFECT_FRACTURED,
                                   .stiffness_factor = 0.5};
}

static void wiring(void)
{
    ft_study_set set;
    char text[4096];
    snprintf(text, sizeof text, "%s%s", rail_yaml, wiring_yaml);
    if (!load_text("wiring.yaml", text, &set))
        return;
    ft_run *run = run_case(&set.cases[0].study, "wiring.yaml");
    ft_track_cell cell;
    ft_track_defect defects[2];
    ft_track track;
    ft_sleeper custom[2];
    ft_custom_support cs[2];
    wiring_direct(&cell, defects, &track, custom, cs);
    /* bands */
    const ft_bands_request br = {.f_min = 20, .f_max = 1500, .f_step = 10,
                                 .edge_rel_tol = 1e-12, .edge_scan_points = 4000};
    ft_track_bands_plan *bp = NULL;
    ft_track_bands_result b;
    char err[512] = "";
    ft_table *bt[4] = {NULL, NULL, NULL, NULL}, *rt[4] = {NULL, NULL, NULL, NULL};
    int ok = ft_track_bands_plan_create(&bp, &cell, &br, err, sizeof err) == FT_OK
             && ft_track_bands_execute(bp, &b) == FT_OK
             && ft_track_bands_tables(&b, &bt[0], &bt[1], &bt[2], &bt[3]) == FT_OK;
    ftt_check(ok, "the direct bands run%s%s", ok ? "" : ": ", err);
    /* receptance: loads measured from the first seat of rail 0 */
    const ft_position mid = {FT_POS_MIDSPAN, 0.0};
    const ft_track_load loads[4] = {{FT_LOAD_RAIL1, 0.0},
                                    {FT_LOAD_IN_PHASE, ft_track_position_offset(&cell, &mid)},
                                    {FT_LOAD_OUT_OF_PHASE, 0.8}, {FT_LOAD_RAIL0, 0.0}};
    const double resp[2] = {0.3, 2.4};
    const long sl[2] = {2, 1};
    const ft_track_receptance_request rq = {.f_min = 20, .f_max = 1500, .points = 40,
                                            .log_spacing = 1, .n_load = 4, .loads = loads,
                                            .n_resp = 2, .response_offsets = resp,
                                            .n_sleepers = 2, .sleepers = sl,
                                            .tdr_load_offset = 0.0, .n_defects = 2,
                                            .defects = defects};
    ft_track_receptance_result r;
    const int rok = ft_track_receptance_analyse(&cell, &rq, &r, err, sizeof err) == FT_OK
                    && ft_track_receptance_tables(&r, &rq, &rt[0], &rt[1], &rt[2], &rt[3]) == FT_OK;
    ftt_check(rok, "the direct receptance runs%s%s", rok ? "" : ": ", err);
    static const char *const bn[4] = {"bands.csv", "band_edges.csv", "pinned_pinned.csv",
                                      "sleeper_modes.csv"};
    static const char *const rn[4] = {"receptance.csv", "decay_rate.csv", "tdr_third_octave.csv",
                                      "sleeper_response.csv"};
    for (int i = 0; run && ok && i < 4; i++)
        same_table(bn[i], ft_run_find_table(run, bn[i]), bt[i], 0.0);
    for (int i = 0; run && rok && i < 4; i++)
        same_table(rn[i], ft_run_find_table(run, rn[i]), rt[i], 0.0);
    /* the figures are those of the tables */
    const ft_figure *pp = run ? ft_run_find_figure(run, "track.pinned_pinned_hz") : NULL;
    double spans[8];
    const size_t ns = ft_track_cell_span_lengths(&cell, spans, 8);
    ftt_check(pp && ns > 0 && pp->value == ft_pinned_pinned_hz(&cell.rail, spans[ns - 1], 1),
              "track.pinned_pinned_hz: the longest span of either rail (%.6g Hz)",
              pp ? pp->value : NAN);
    const ft_figure *m1 = run ? ft_run_find_figure(run, "track.sleeper_mode1_hz") : NULL;
    double modes[3];
    size_t nm = 0;
    ft_sleeper_modes(&cell.sleepers[0].body, 5000.0, 0, modes, 3, &nm, err, sizeof err);
    ftt_check(m1 && nm > 0 && m1->value == modes[0],
              "track.sleeper_mode1_hz: the first sleeper's lowest mode on its bed (%.6g Hz)",
              m1 ? m1->value : NAN);
    for (int i = 0; i < 4; i++) {
        ft_table_destroy(bt[i]);
        ft_table_destroy(rt[i]);
    }
    if (ok)
        ft_track_bands_result_free(&b);
    ft_track_bands_plan_destroy(bp);
    if (rok)
        ft_track_receptance_result_free(&r);
    ft_track_cell_free(&cell);
    ft_run_destroy(run);
    ft_study_set_free(&set);
}

/* ---- 2. the symmetric rigid two-rail track in phase = the one-rail half-sleeper track -------- */

static const char analyses_yaml[] = "  bands: {f_min: 10, f_max: 3000, f_step: 5}\n"
                                    "  receptance:\n"
                                    "    f_min: 10\n"
                                    "    f_max: 3000\n"
                                    "    points: 300\n";

/* One figure of each run, compared to rtol (both present, or both absent). */
static void same_figure(const ft_run *two, const ft_run *one, const char *name, double rtol)
{
    const ft_figure *a = ft_run_find_figure(two, name), *b = ft_run_find_figure(one, name);
    if (!a || !b) {
        ftt_check(!a && !b, "%s: %s in both runs", name, a || b ? "not" : "absent");
        return;
    }
    ftt_close(name, a->value, b->value, rtol, 0.0);
}

/* Rows of the two-rail receptance.csv (in-phase load k, rail 0) against the one-rail table's
 * rows (load k): |alpha| and its real and imaginary parts. */
static void same_receptance(const ft_table *two, const ft_table *one, size_t n_resp)
{
    size_t c_rail = 0, c_re2 = 0, c_im2 = 0, c_re1 = 0, c_im1 = 0;
    ft_table_find_column(two, "response_rail", &c_rail);
    ft_table_find_column(two, "re_m_per_n", &c_re2);
    ft_table_find_column(two, "im_m_per_n", &c_im2);
    ft_table_find_column(one, "re_m_per_n", &c_re1);
    ft_table_find_column(one, "im_m_per_n", &c_im1);
    /* blocks: one-rail (load, response), two-rail (load, response, rail) */
    const size_t nf = ft_table_rows(one) / (2 * n_resp);
    double worst = 0.0;
    int ok = nf > 0 && ft_table_rows(two) == 2 * ft_table_rows(one);
    for (size_t blk = 0; ok && blk < 2 * n_resp; blk++)
        for (size_t k = 0; k < nf; k++) {
            const size_t r1 = blk * nf + k, r2 = 2 * blk * nf + k; /* rail 0 block */
            ok &= ft_table_get_int(two, r2, c_rail) == 0;
            const double complex a = ft_table_get_double(two, r2, c_re2)
                                     + I * ft_table_get_double(two, r2, c_im2);
            const double complex b = ft_table_get_double(one, r1, c_re1)
                                     + I * ft_table_get_double(one, r1, c_im1);
            worst = fmax(worst, cabs(a - b) / cabs(b));
        }
    ftt_check(ok && worst <= 1e-10, "receptance.csv: in-phase wheelset on rail 0 = one rail, "
              "point and transfer, %zu frequencies (largest relative difference %.3g, rtol 1e-10)",
              nf, worst);
}

/* decay_rate.csv / tdr_third_octave.csv: the in-phase column against the one-rail decay. */
static void same_decay(const char *name, const ft_table *two, const ft_table *one)
{
    size_t c2 = 0, c1 = 0;
    ft_table_find_column(two, "in_phase_db_per_m", &c2);
    ft_table_find_column(one, "decay_db_per_m", &c1);
    double worst = 0.0;
    int ok = ft_table_rows(two) == ft_table_rows(one) && ft_table_rows(one) > 0;
    for (size_t k = 0; ok && k < ft_table_rows(one); k++) {
        const double a = ft_table_get_double(two, k, c2), b = ft_table_get_double(one, k, c1);
        ok &= ft_table_get_double(two, k, 0) == ft_table_get_double(one, k, 0);
        worst = fmax(worst, fabs(a - b) / fabs(b));
    }
    ftt_check(ok && worst <= 1e-10, "%s: in-phase wheelset = one rail (largest relative "
              "difference %.3g, rtol 1e-10)", name, worst);
}

static void half_sleeper(void)
{
    char one_yaml[2048], two_yaml[2048];
    snprintf(one_yaml, sizeof one_yaml,
             "%ssupport:\n  pad: {stiffness: 120e6, loss_factor: 0.25}\n  sleeper: {mass: 140}\n"
             "  ballast: {stiffness: 50e6, loss_factor: 1.0}\nlayout: {kind: classic, spacing: "
             "0.6}\nanalyses:\n%s    load_at: [support, midspan]\n    response_at: [0.6]\n",
             rail_yaml, analyses_yaml);
    /* the rigid sleeper of two half-sleepers (ft_sleeper_from_half): 280 kg over 2.6 m, the
     * ballast 2 x 50 MN/m as 2 x 50e6 / 2.6 N/m^2 (the double written exactly), the roll
     * inertia of the uniform bar (the default) */
    snprintf(two_yaml, sizeof two_yaml,
             "%strack:\n  rails: 2\n  sleeper: {model: rigid, length: 2.6, mass: 280,\n"
             "            ballast: {stiffness_per_m: 38461538.461538464, loss_factor: 1.0}}\n"
             "support: {pad: {stiffness: 120e6, loss_factor: 0.25}}\nlayout: {kind: classic, "
             "spacing: 0.6}\nanalyses:\n%s    loads: [{kind: in-phase, at: support}, "
             "{kind: in-phase, at: midspan}]\n    response_at: [0.6]\n",
             rail_yaml, analyses_yaml);
    ft_study_set one, two;
    if (!load_text("one-rail.yaml", one_yaml, &one))
        return;
    if (!load_text("two-rail.yaml", two_yaml, &two)) {
        ft_study_set_free(&one);
        return;
    }
    ftt_check(two.cases[0].study.track.sleeper.bed[0].modulus.stiffness == 2.0 * 50e6 / 2.6,
              "the written bed modulus is the double 2 x 50e6 / 2.6");
    ft_run *r1 = run_case(&one.cases[0].study, "one rail");
    ft_run *r2 = run_case(&two.cases[0].study, "two rails");
    if (r1 && r2) {
        static const char *const exact[] = {
            "track.period_m", "track.pinned_pinned_hz", "track.mass_per_m", "bands.cut_on_hz",
            "bands.stop1_lo_hz", "bands.stop1_hi_hz", "bands.stop1_width_hz",
            "bands.pp_stop_lo_hz", "bands.pp_stop_hi_hz", "bands.pp_stop_width_hz",
            "receptance.peak_m_per_n", "receptance.full_track_m_per_n",
            "receptance.rail_on_pad_m_per_n", "receptance.pp_peak_m_per_n",
            "receptance.pp_dip_m_per_n", "tdr.band_12p5_db_per_m", "tdr.band_100_db_per_m",
            "tdr.band_1000_db_per_m", "tdr.band_2500_db_per_m"};
        for (size_t i = 0; i < sizeof exact / sizeof exact[0]; i++)
            same_figure(r2, r1, exact[i], 1e-10);
        /* refined extrema: located to sqrt(eps) only (see the top of the file) */
        static const char *const flat[] = {"receptance.peak_f_hz", "receptance.full_track_hz",
                                           "receptance.rail_on_pad_hz", "receptance.pp_peak_hz",
                                           "receptance.pp_dip_hz"};
        for (size_t i = 0; i < sizeof flat / sizeof flat[0]; i++)
            same_figure(r2, r1, flat[i], 1e-6);
        size_t n_tdr1 = 0, n_tdr2 = 0;
        for (size_t i = 0; i < ft_run_figure_count(r1); i++)
            if (!strncmp(ft_run_figure(r1, i)->name, "tdr.band_", 9)) {
                n_tdr1++;
                const ft_figure *f = ft_run_find_figure(r2, ft_run_figure(r1, i)->name);
                n_tdr2 += f && fabs(f->value - ft_run_figure(r1, i)->value)
                                   <= 1e-10 * fabs(ft_run_figure(r1, i)->value);
            }
        ftt_check(n_tdr1 == 24 && n_tdr2 == n_tdr1, "tdr.band_*: %zu of %zu one-third octave "
                  "bands (12.5 Hz - 2.5 kHz) the same to 1e-10", n_tdr2, n_tdr1);
        same_receptance(ft_run_find_table(r2, "receptance.csv"),
                        ft_run_find_table(r1, "receptance.csv"), 2);
        same_decay("decay_rate.csv", ft_run_find_table(r2, "decay_rate.csv"),
                   ft_run_find_table(r1, "decay_rate.csv"));
        same_decay("tdr_third_octave.csv", ft_run_find_table(r2, "tdr_third_octave.csv"),
                   ft_run_find_table(r1, "tdr_third_octave.csv"));
    }
    ft_run_destroy(r1);
    ft_run_destroy(r2);
    ft_study_set_free(&one);
    ft_study_set_free(&two);
}

/* ---- 3. resonances named by their physics -------------------------------------------------- */

/* The lower and upper roots of the chain m_r, k_p, m_s, k_b (per fastener), Hz. */
static void chain2(double mr, double kp, double ms, double kb, double f[2])
{
    const double a = mr * ms, b = mr * (kp + kb) + ms * kp, c = kp * kb;
    const double d = sqrt(b * b - 4.0 * a * c);
    f[0] = sqrt((b - d) / (2.0 * a)) / (2.0 * FTT_PI);
    f[1] = sqrt((b + d) / (2.0 * a)) / (2.0 * FTT_PI);
}

static void near(const ft_run *r, const char *name, double want, double rtol)
{
    const ft_figure *f = ft_run_find_figure(r, name);
    ftt_check(f && fabs(f->value / want - 1.0) <= rtol, "%s = %.4g Hz, the chain's %.4g Hz "
              "(rtol %.2g)", name, f ? f->value : NAN, want, rtol);
}

static void named_resonances(void)
{
    char yaml[2048];
    /* the ballasted track: 280 kg over 2.6 m on 2 x 50 MN/m; pads 120 MN/m every 0.6 m */
    snprintf(yaml, sizeof yaml,
             "%strack:\n  rails: 2\n  sleeper: {model: rigid, length: 2.6, mass: 280,\n"
             "            ballast: {stiffness_per_m: 38461538.461538464, loss_factor: 1.0}}\n"
             "support: {pad: {stiffness: 120e6, loss_factor: 0.25}}\nlayout: {kind: classic, "
             "spacing: 0.6}\nanalyses:\n%s    loads: [{kind: in-phase, at: support}, "
             "{kind: out-of-phase, at: support}]\n",
             rail_yaml, analyses_yaml);
    ft_study_set set;
    if (load_text("ballasted.yaml", yaml, &set)) {
        ft_run *r = run_case(&set.cases[0].study, "ballasted two-rail track");
        if (r) {
            /* heave: 140 kg and 50 MN/m per seat; roll of the uniform bar on its uniform bed:
             * J = M L^2 / 12, k_roll = k L^2 / 12 over a = 0.75 m */
            const double mr = 60.0 * 0.6, L = 2.6, a = 0.75;
            double fs[2], fa[2];
            chain2(mr, 120e6, 140.0, 50e6, fs);
            chain2(mr, 120e6, 280.0 * L * L / 12.0 / (2.0 * a * a),
                   100e6 * L * L / 12.0 / (2.0 * a * a), fa);
            near(r, "receptance.full_track_hz", fs[0], 0.15);
            near(r, "receptance.rail_on_pad_hz", fs[1], 0.15);
            near(r, "receptance.out_of_phase_full_track_hz", fa[0], 0.15);
            near(r, "receptance.out_of_phase_rail_on_pad_hz", fa[1], 0.15);
        }
        ft_run_destroy(r);
        ft_study_set_free(&set);
    }
    /* the slab-type track: soft pads (25 MN/m every 0.65 m) on a rigid sleeper whose bed is
     * 1000 times stiffer (2 x 25 GN/m) */
    snprintf(yaml, sizeof yaml,
             "%strack:\n  rails: 2\n  sleeper: {model: rigid, length: 2.6, mass: 280,\n"
             "            ballast: {stiffness_per_m: 19230769230.769230, loss_factor: 0.1}}\n"
             "support: {pad: {stiffness: 25e6, loss_factor: 0.2}}\nlayout: {kind: classic, "
             "spacing: 0.65}\nanalyses:\n%s    loads: [{kind: in-phase, at: support}]\n",
             rail_yaml, analyses_yaml);
    if (load_text("slab.yaml", yaml, &set)) {
        ft_run *r = run_case(&set.cases[0].study, "slab-type two-rail track");
        if (r) {
            ftt_check(!ft_run_find_figure(r, "receptance.full_track_hz"),
                      "slab-type track: no full-track resonance named");
            near(r, "receptance.rail_on_pad_hz", sqrt(25e6 / (60.0 * 0.65)) / (2.0 * FTT_PI),
                 0.15);
        }
        ft_run_destroy(r);
        ft_study_set_free(&set);
    }
}

/* ---- 4. beam sleepers' own modes ----------------------------------------------------------- */

/* The free-free mode shape (mean square 1 over the length) at xi = x / L, by a midpoint sum. */
static double free_free_phi(double bl, double xi)
{
    const double sg = (cosh(bl) - cos(bl)) / (sinh(bl) - sin(bl));
    double ms = 0.0, at = 0.0;
    enum { N = 20000 };
    for (int i = 0; i <= N; i++) {
        const double z = i < N ? bl * (i + 0.5) / N : bl * xi;
        const double v = cosh(z) + cos(z) - sg * (sinh(z) + sin(z));
        if (i < N)
            ms += v * v / N;
        else
            at = v;
    }
    return at / sqrt(ms);
}

/* The frequencies of the in-phase resonances named name in run.json (at most max), count. */
static size_t named_f(const ft_run *r, const char *name, double *f, size_t max, size_t *n_other)
{
    struct json_object *j = json_tokener_parse(ft_run_json(r)), *rec, *list;
    size_t n = 0;
    *n_other = 0;
    if (j && json_object_object_get_ex(j, "receptance", &rec)
        && json_object_object_get_ex(rec, "resonances", &list))
        for (size_t i = 0; i < json_object_array_length(list); i++) {
            struct json_object *e = json_object_array_get_idx(list, i), *nm, *fh;
            if (!json_object_object_get_ex(e, "name", &nm)
                || !json_object_object_get_ex(e, "f_hz", &fh))
                continue;
            const char *s = json_object_get_string(nm);
            if (!strcmp(s, name) && n < max)
                f[n++] = json_object_get_double(fh);
            else if (!strncmp(s, "sleeper-mode-", 13) && strcmp(s, name))
                (*n_other)++;
        }
    json_object_put(j);
    return n;
}

static void sleeper_modes_named(void)
{
    const double L = 2.6, M = 320.0, EI = 33e9 * 1.4e-4, k = 4.5e7, rA = M / L, a = 0.55;
    const double bl[4] = {4.730040744862704, 7.853204624095838, 10.995607838001671,
                          14.137165491257464};
    double fc[6]; /* modes 1 .. 6, Hz; beta_n L: the roots of cosh x cos x = 1 */
    fc[0] = fc[1] = sqrt(k / rA) / (2.0 * FTT_PI);
    for (int i = 0; i < 4; i++)
        fc[2 + i] = sqrt((EI * pow(bl[i] / L, 4.0) + k) / rA) / (2.0 * FTT_PI);
    static const char sleeper[] =
        "  sleeper: {model: beam, length: 2.6, mass: 320, beam: euler-bernoulli, E: 33e9,\n"
        "            I: 1.4e-4, loss_factor: 0.01,\n"
        "            ballast: {stiffness_per_m: 4.5e7, loss_factor: 0.1}}\n";
    const double kp[3] = {100e6, 50e6, 25e6};
    double shift[3] = {NAN, NAN, NAN};
    for (int c = 0; c < 3; c++) {
        char yaml[2048], what[64];
        snprintf(yaml, sizeof yaml,
                 "%strack:\n  rails: 2\n  gauge: 1.5\n%ssupport: {pad: {stiffness: %g, "
                 "loss_factor: 0.1}}\nlayout: {kind: classic, spacing: 0.6}\nanalyses:\n"
                 "  receptance:\n    f_min: 50\n    f_max: 2500\n    points: 800\n"
                 "    loads: [{kind: in-phase, at: support}]\n",
                 rail_yaml, sleeper, kp[c]);
        snprintf(what, sizeof what, "beam sleeper, pads %g MN/m", kp[c] / 1e6);
        ft_study_set set;
        if (!load_text("beam-sleeper.yaml", yaml, &set))
            continue;
        if (c == 0) {
            const ft_track_cell *cell = NULL;
            ft_track_cell tc;
            char err[512];
            if (ft_study_build_track_cell(&set.cases[0].study, &tc, err, sizeof err) == FT_OK)
                cell = &tc;
            double f[8];
            size_t n = 0;
            const int ok = cell && ft_sleeper_modes(&cell->sleepers[0].body, 1000.0, 0, f, 8, &n,
                                                    err, sizeof err) == FT_OK;
            ftt_check(ok && n == 6, "the sleeper alone has 6 modes below 1 kHz (%zu)", n);
            double worst = 0.0;
            for (size_t i = 0; i < n && i < 6; i++)
                worst = fmax(worst, fabs(f[i] / fc[i] - 1.0));
            ftt_le("ft_sleeper_modes against the closed form, modes 1-6, relative", worst, 1e-9);
            if (cell)
                ft_track_cell_free(&tc);
        }
        ft_run *r = run_case(&set.cases[0].study, what);
        if (r) {
            double f3[4], f5[4];
            size_t other3, other5;
            const size_t n3 = named_f(r, "sleeper-mode-3", f3, 4, &other3);
            const size_t n5 = named_f(r, "sleeper-mode-5", f5, 4, &other5);
            /* at 25 MN/m mode 3 merges with the rail-on-pad resonance (154 Hz): not named */
            if (c < 2)
                ftt_check(n3 == 1 && fabs(f3[0] / fc[2] - 1.0) <= 5e-3,
                          "%s: one sleeper-mode-3, at %.5g Hz, the closed form's %.5g Hz "
                          "(rtol 5e-3)", what, n3 ? f3[0] : NAN, fc[2]);
            ftt_check(n5 == 1 && other5 == (size_t)(c < 2 ? 1 : 0),
                      "%s: one sleeper-mode-5 and no other mode named but mode 3 (%zu, %zu)",
                      what, n5, other5);
            const double phi2 = pow(free_free_phi(bl[2], a / L), 2.0);
            const double w5 = 2.0 * FTT_PI * fc[4];
            const double first = sqrt(w5 * w5 + 2.0 * kp[c] * phi2 / M) / (2.0 * FTT_PI) - fc[4];
            if (n5 == 1) {
                shift[c] = f5[0] - fc[4];
                ftt_check(shift[c] >= first && shift[c] <= 2.0 * first,
                          "%s: sleeper-mode-5 at %.5g Hz, %.3g Hz over the closed form %.5g Hz: "
                          "1 to 2 first-order pad shifts (%.3g Hz)", what, f5[0], shift[c],
                          fc[4], first);
            }
        }
        ft_run_destroy(r);
        ft_study_set_free(&set);
    }
    for (int c = 0; c < 2; c++)
        ftt_check(fabs(shift[c] / shift[c + 1] - 2.0) <= 0.1,
                  "sleeper-mode-5's shift halves with the pads (%g -> %g MN/m: ratio %.4g)",
                  kp[c] / 1e6, kp[c + 1] / 1e6, shift[c] / shift[c + 1]);
}

int main(void)
{
    if (ftt_tmpdir(dir, sizeof dir, "ft-two-rail") != 0)
        return 1;
    wiring();
    half_sleeper();
    named_resonances();
    sleeper_modes_named();
    rmdir(dir);
    return ftt_summary("run_two_rail");
}
