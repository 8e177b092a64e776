/* The two-rail analyses and their tables: the band analysis (families, edges, pinned-pinned,
 * the sleepers' modes) and the receptance analysis (receptances on both rails, sleeper
 * responses, the EN 15461 decay rate of a rail-0 load and of each family) on the symmetric rigid
 * track, against the one-rail analyses it contains (the in-phase family: the half-sleeper track;
 * out of phase: the roll mapping; tests/two_rail/test_tr_single.c), and the tables' shapes.
 * Tolerances: receptances and decay rates 1e-10 (two exact computations; the EN 15461 estimator
 * is a ratio of sums of the same squared receptances), table sizes exact. */
#include "trt.h"

static const ft_rail uic60 = FTT_UIC60;

#define NPTS 120

/* the one-rail receptance analysis of a chain, at the EN 15461 mid-span excitation */
static int one_rail(const ft_support *half, ft_receptance_result *r)
{
    const ft_layout L = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&uic60, half, NULL, &L);
    const ft_position at = {FT_POS_SUPPORT, 0.0};
    const ft_receptance_request rq = {.f_min = 20.0, .f_max = 2000.0, .points = NPTS,
                                      .log_spacing = 1, .n_load = 1, .load_at = &at,
                                      .tdr_load_offset = -1.0};
    char err[256] = "";
    const ft_status st = ft_receptance_analyse(&cell, &rq, r, err, sizeof err);
    if (st != FT_OK)
        ftt_fail("one-rail analysis: %s", err);
    ft_cell_free(&cell);
    return st == FT_OK ? 0 : -1;
}

static void receptance(void)
{
    const ft_support half = FTT_CHAIN;
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = trt_rigid(&half);
    /* the antisymmetric family's one-rail chain: roll inertia and stiffness mapped */
    ft_support anti = half;
    double complex m[3];
    ft_sleeper_bed_moments(&tk.sleeper, 1.0, 1, m);
    anti.sleeper_mass = 2.0 * tk.sleeper.mass * TRT_LENGTH * TRT_LENGTH / 12.0 / (TRT_GAUGE * TRT_GAUGE);
    anti.ballast.stiffness = 2.0 * creal(m[2]) / (TRT_GAUGE * TRT_GAUGE);
    const ft_support pad = trt_pad();
    const ft_layout L = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track_cell cell = trt_cell(&uic60, &pad, &L, &tk);
    const ft_track_load loads[2] = {{FT_LOAD_IN_PHASE, 0.0}, {FT_LOAD_RAIL0, 0.3}};
    const double offs[2] = {0.6, -1.8};
    const long sl[2] = {0, 3};
    const ft_track_receptance_request rq = {.f_min = 20.0, .f_max = 2000.0, .points = NPTS,
                                            .log_spacing = 1, .n_load = 2, .loads = loads,
                                            .n_resp = 2, .response_offsets = offs,
                                            .n_sleepers = 2, .sleepers = sl,
                                            .tdr_load_offset = -1.0};
    ft_track_receptance_result r;
    ft_receptance_result rs, ra;
    char err[256] = "";
    if (ft_track_receptance_analyse(&cell, &rq, &r, err, sizeof err) != FT_OK) {
        ftt_fail("two-rail analysis: %s", err);
        return;
    }
    if (one_rail(&half, &rs) != 0 || one_rail(&anti, &ra) != 0)
        return;
    double e_point = 0.0, e_in = 0.0, e_out = 0.0, e_third = 0.0;
    for (size_t k = 0; k < r.n_freq; k++) {
        /* load 0 (in phase, at the seat), response 0 (the load point), rail 0 */
        const double complex a = r.alpha[((k * r.n_load + 0) * r.n_resp + 0) * 2];
        const double complex b = rs.alpha[k * rs.n_load * rs.n_resp];
        e_point = fmax(e_point, cabs(a - b) / cabs(b));
        e_in = fmax(e_in, fabs(r.tdr_db_per_m[3 * k + 1] - rs.tdr_db_per_m[k]) / rs.tdr_db_per_m[k]);
        e_out = fmax(e_out, fabs(r.tdr_db_per_m[3 * k + 2] - ra.tdr_db_per_m[k]) / ra.tdr_db_per_m[k]);
    }
    ftt_check(r.n_third == rs.n_third, "one-third octave bands: %zu (one rail %zu)", r.n_third, rs.n_third);
    for (size_t b = 0; b < r.n_third && b < rs.n_third; b++)
        e_third = fmax(e_third, fabs(r.third_db_per_m[3 * b + 1] - rs.third_db_per_m[b])
                                    / rs.third_db_per_m[b]);
    ftt_within("analysis: in-phase point receptance = one rail", e_point, 1e-10, NULL);
    ftt_within("analysis: EN 15461, in phase = one rail, half-sleeper", e_in, 1e-10, NULL);
    ftt_within("analysis: EN 15461, out of phase = one rail, roll mapped", e_out, 1e-10, NULL);
    ftt_within("analysis: EN 15461 one-third octaves, in phase = one rail", e_third, 1e-10, NULL);
    /* the tables: rows per load x response x rail x frequency, sleepers x quantities */
    ft_table *t[4];
    if (ft_track_receptance_tables(&r, &rq, &t[0], &t[1], &t[2], &t[3]) != FT_OK) {
        ftt_fail("receptance tables");
    } else {
        const size_t want[4] = {2 * 3 * 2 * NPTS, NPTS, r.n_third,
                                2 * 2 * FT_SLEEPER_N_RESPONSES * NPTS};
        for (int i = 0; i < 4; i++) {
            ftt_check(ft_table_rows(t[i]) == want[i], "receptance table %d: %zu rows (want %zu)", i,
                      ft_table_rows(t[i]), want[i]);
            ft_table_destroy(t[i]);
        }
    }
    ft_track_receptance_result_free(&r);
    ft_receptance_result_free(&rs);
    ft_receptance_result_free(&ra);
    ft_track_cell_free(&cell);
}

static void bands(void)
{
    const ft_support pad = trt_pad();
    const ft_layout L = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = trt_beam(FT_BEAM_EULER_BERNOULLI);
    ft_track_cell cell = trt_cell(&uic60, &pad, &L, &tk);
    const ft_bands_request rq = {.f_min = 10.0, .f_max = 3000.0, .f_step = 10.0};
    ft_track_bands_plan *p = NULL;
    ft_track_bands_result r;
    char err[256] = "";
    if (ft_track_bands_plan_create(&p, &cell, &rq, err, sizeof err) != FT_OK
        || ft_track_bands_execute(p, &r) != FT_OK) {
        ftt_fail("bands: %s %s", err, p ? ft_track_bands_errmsg(p) : "");
        ft_track_bands_plan_destroy(p);
        return;
    }
    ftt_check(r.split && r.family[0] == FT_FAMILY_SYMMETRIC && r.family[1] == FT_FAMILY_SYMMETRIC
                  && r.family[2] == FT_FAMILY_ANTISYMMETRIC && r.family[3] == FT_FAMILY_ANTISYMMETRIC,
              "bands: two waves of each family, symmetric first");
    /* the bands of all waves: a frequency passes when either family passes */
    int consistent = 1;
    for (size_t i = 0; i < r.n_bands[0]; i++) {
        const double f = 0.5 * (r.bands[0][i].f_lo_hz + r.bands[0][i].f_hi_hz);
        int pass[3] = {0, 0, 0};
        for (int s = 1; s < 3; s++)
            for (size_t j = 0; j < r.n_bands[s]; j++)
                if (f >= r.bands[s][j].f_lo_hz && f <= r.bands[s][j].f_hi_hz)
                    pass[s] = r.bands[s][j].kind == FT_BAND_PASS;
        consistent = consistent && (r.bands[0][i].kind == FT_BAND_PASS) == (pass[1] || pass[2]);
    }
    ftt_require("bands: all waves pass where a family passes", consistent, NULL);
    /* the pinned-pinned mode of 0.6 m and the sleeper's modes are reported */
    ftt_check(r.n_pinned_pinned >= 1 && fabs(r.pinned_pinned[0].f_hz
                                            - ft_pinned_pinned_hz(&uic60, 0.6, 1)) < 1e-9,
              "bands: pinned-pinned mode 1 at %.1f Hz", r.n_pinned_pinned ? r.pinned_pinned[0].f_hz : 0.0);
    double want[16];
    size_t nw = 0;
    ft_sleeper_modes(&tk.sleeper, 3000.0, 0, want, 16, &nw, err, sizeof err);
    ftt_check(r.n_sleeper_modes == nw && nw > 2, "bands: %zu sleeper modes (%zu)", r.n_sleeper_modes, nw);
    ft_table *t[4];
    if (ft_track_bands_tables(&r, &t[0], &t[1], &t[2], &t[3]) != FT_OK) {
        ftt_fail("bands tables");
    } else {
        const size_t want_rows[4] = {r.n_freq * FT_TRACK_WAVES,
                                     r.n_bands[0] + r.n_bands[1] + r.n_bands[2], r.n_pinned_pinned,
                                     r.n_sleeper_modes};
        for (int i = 0; i < 4; i++) {
            ftt_check(ft_table_rows(t[i]) == want_rows[i], "bands table %d: %zu rows", i,
                      ft_table_rows(t[i]));
            ft_table_destroy(t[i]);
        }
    }
    ft_track_bands_result_free(&r);
    ft_track_bands_plan_destroy(p);
    ft_track_cell_free(&cell);
}

int main(void)
{
    receptance();
    bands();
    return ftt_summary("test_tr_analysis");
}
