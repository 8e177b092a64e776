/* The two-rail crosscheck (crosscheck.h, ft_track_crosscheck_run) per family, the 2 %:
 * static, (a) amplitude, (c) the impulse transmission against the exact transfer receptances
 * and the family's Bloch wave, (d) the pinned-pinned peak. Two symmetric tracks (rigid and
 * concrete beam sleepers: solved as their families) and an asymmetric one (V-shaped beam
 * sleepers: both rails in one system, (c) against the receptances only).
 *
 * Tolerances and why: static 1e-3 (rails, pads and rigid sleepers are exact in statics, beam
 * sleepers within 1e-5, test_ttd_freq); (a) 2 % (Newmark's period error at 64 steps a period
 * 8e-4, the mesh dispersion at 20 elements a wavelength 0.3 %, the absorbing ends); phase
 * 0.05 rad; (c) 2 % where the transmission is above 0.1 (the one-rail crosscheck's measure:
 * below it the response at the far point is a small difference); (d) 2 %. The checks run on the
 * default 120 m track (on 60 m the end reflections cost 2.9 % of (c) near the pinned-pinned
 * frequency, where the decay is lowest), f_max 1500 Hz, N = 6; 6 frequencies of (a) on the
 * rigid sleepers, 3 on the beam sleepers (their CPU time is three times the rigid ones'); the light variant
 * (FT_TEST_LIGHT=1, the sanitizers) the rigid sleepers at 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "floqtrack/floqtrack.h"
#include "../two_rail/trt.h"

static const ft_rail uic60 = FTT_UIC60;

static void check(const char *name, const ft_track_cell *cell, size_t points)
{
    ft_crosscheck_request rq;
    ft_crosscheck_request_defaults(&rq);
    rq.points = points;
    rq.f_max = 1500.0;
    rq.n_cells = 6;
    ft_track_crosscheck_result r;
    if (ft_track_crosscheck_run(cell, &rq, &r, NULL, NULL) != FT_OK) {
        ftt_fail("%s: %s", name, ft_errmsg());
        return;
    }
    if (getenv("TTD_XC_ROWS"))
        for (size_t i = 0; i < r.n_rows; i++)
            printf("%s,%s,%s,%g,%.6g,%.6g,%.3g\n", r.rows[i].row.check, r.rows[i].family,
                   r.rows[i].row.position, r.rows[i].row.f_hz, r.rows[i].row.frequency_domain,
                   r.rows[i].row.time_domain, r.rows[i].row.rel_diff);
    static const char *const fam[2] = {"symmetric", "antisymmetric"};
    for (int k = 0; k < 2; k++) {
        char n[128];
        snprintf(n, sizeof n, "%s %s: static", name, fam[k]);
        ftt_within(n, r.worst_static[k], 1e-3, "rel.");
        snprintf(n, sizeof n, "%s %s: (a) amplitude", name, fam[k]);
        ftt_within(n, r.worst_a[k], 0.02, "rel.");
        snprintf(n, sizeof n, "%s %s: (a) phase", name, fam[k]);
        ftt_within(n, r.worst_phase_a[k], 0.05, "rad");
        snprintf(n, sizeof n, "%s %s: (c) against the receptances", name, fam[k]);
        ftt_within(n, r.worst_c_rec[k], 0.02, "rel., where >= 1e-3");
        if (r.split) {
            snprintf(n, sizeof n, "%s %s: (c) against the Bloch wave", name, fam[k]);
            ftt_within(n, r.worst_c[k], 0.02, "rel., where >= 0.1");
        }
        snprintf(n, sizeof n, "%s %s: (d) pinned-pinned peak", name, fam[k]);
        ftt_within(n, r.worst_d[k], 0.02, "rel.");
    }
    ft_table *t = NULL;
    ftt_expect(ft_track_crosscheck_table(&r, &t) == FT_OK && ft_table_rows(t) == r.n_rows,
               "%s: the table has every row", name);
    ft_table_destroy(t);
    ft_track_crosscheck_result_free(&r);
}

int main(void)
{
    const ft_support chain = FTT_CHAIN, pad = trt_pad();
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_track rigid = {.gauge = TRT_GAUGE}, beam = {.gauge = TRT_GAUGE};
    rigid.sleeper = trt_rigid(&chain);
    beam.sleeper = trt_beam(FT_BEAM_TIMOSHENKO);
    ft_track_cell c = trt_cell(&uic60, &pad, &classic, &rigid);
    /* the light variant (the sanitizers): the rigid sleepers at 2 frequencies of (a) */
    check("rigid", &c, ftt_light() ? 2 : 6);
    ft_track_cell_free(&c);
    if (ftt_light())
        return ftt_summary("test_ttd_crosscheck");
    c = trt_cell(&uic60, &pad, &classic, &beam);
    check("beam", &c, 3);
    ft_track_cell_free(&c);
    return ftt_summary("test_ttd_crosscheck");
}
