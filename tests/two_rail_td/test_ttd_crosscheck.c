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
 * below it the response at the far point is a small difference); (d) 2 %; (b) 0.5 % at every
 * speed and on both rails (the one-rail (b)'s tolerance, test_crosscheck.c: the time domain's
 * quasi-static error is the mesh's and the step's, ~0.1 % at 300 km/h). On the rigid sleepers,
 * whose symmetric family is exactly the one-rail half-sleeper track (same mesh, same step),
 * the symmetric (b) rows equal the one-rail crosscheck's (b) on that track to round-off: the
 * means of both domains within 1e-10 relative and the largest difference within 1e-10 (the
 * same mesh and step, the family's system the one-rail system up to the factor 1/2 of the
 * split, the periodic solvers the same body stiffness up to the sums of the condensation:
 * measured 4e-16, 2e-14 and 3e-13). The checks run on the
 * default 120 m track (on 60 m the end reflections cost 2.9 % of (c) near the pinned-pinned
 * frequency, where the decay is lowest), f_max 1500 Hz, N = 6; 6 frequencies of (a) on the
 * rigid sleepers, 3 on the beam sleepers (their CPU time is three times the rigid ones'); the light variant
 * (FT_TEST_LIGHT=1, the sanitizers) the rigid sleepers at 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "../two_rail/trt.h"

static const ft_rail uic60 = FTT_UIC60;

static ft_crosscheck_request request(size_t points, size_t n_speeds)
{
    ft_crosscheck_request rq;
    ft_crosscheck_request_defaults(&rq);
    rq.points = points;
    rq.f_max = 1500.0;
    rq.n_cells = 6;
    rq.n_speeds = n_speeds;
    return rq;
}

/* The symmetric (b) rows of r against the one-rail crosscheck's (b) on the half-sleeper
 * track one (the same request). */
static void check_half_sleeper(const ft_track_crosscheck_result *r, const ft_cell *one,
                               const ft_crosscheck_request *rq)
{
    /* (a)'s points do not enter (b) (the plan's f_max is f_max's): the fewest */
    ft_crosscheck_request q = *rq;
    q.points = 2;
    ft_crosscheck_result r1;
    if (ft_crosscheck_run(one, &q, &r1, NULL, 0) != FT_OK) {
        ftt_fail("one-rail crosscheck: %s", ft_errmsg());
        return;
    }
    size_t n = 0;
    double dfd = 0.0, dtd = 0.0, ddiff = 0.0;
    for (size_t i = 0; i < r1.n_rows; i++) {
        const ft_crosscheck_row *a = &r1.rows[i];
        if (strcmp(a->check, "b"))
            continue;
        for (size_t j = 0; j < r->n_rows; j++) {
            const ft_crosscheck_row *b = &r->rows[j].row;
            if (strcmp(b->check, "b") || strcmp(r->rows[j].family, "symmetric")
                || b->speed_kmh != a->speed_kmh)
                continue;
            dfd = fmax(dfd, fabs(b->frequency_domain / a->frequency_domain - 1.0));
            dtd = fmax(dtd, fabs(b->time_domain / a->time_domain - 1.0));
            ddiff = fmax(ddiff, fabs(b->rel_diff - a->rel_diff));
            n++;
        }
    }
    ftt_expect(n == rq->n_speeds, "(b): one symmetric row per speed of the one-rail (b) (%zu)",
               n);
    ftt_within("symmetric (b) = one-rail (b): frequency domain", dfd, 1e-10, "rel.");
    ftt_within("symmetric (b) = one-rail (b): time domain", dtd, 1e-10, "rel.");
    ftt_within("symmetric (b) = one-rail (b): largest difference", ddiff, 1e-10, "abs.");
    ft_crosscheck_result_free(&r1);
}

static void check(const char *name, const ft_track_cell *cell, const ft_crosscheck_request *rq,
                  const ft_cell *one)
{
    ft_track_crosscheck_result r;
    if (ft_track_crosscheck_run(cell, rq, &r, NULL, NULL) != FT_OK) {
        ftt_fail("%s: %s", name, ft_errmsg());
        return;
    }
    if (getenv("TTD_XC_ROWS"))
        for (size_t i = 0; i < r.n_rows; i++)
            printf("%s,%s,%s,%g,%.6g,%.6g,%.3g\n", r.rows[i].row.check, r.rows[i].family,
                   r.rows[i].row.position, r.rows[i].row.f_hz, r.rows[i].row.frequency_domain,
                   r.rows[i].row.time_domain, r.rows[i].row.rel_diff);
    static const char *const fam[2] = {"symmetric", "antisymmetric"};
    /* each family's worst differences and their tolerances; the comparison with the Bloch wave
     * only where the families are solved apart */
    const struct {
        const char *what;
        const double *worst;
        double tol;
        const char *detail;
        int split_only;
    } lim[] = {
        {"static", r.worst_static, 1e-3, "rel.", 0},
        {"(a) amplitude", r.worst_a, 0.02, "rel.", 0},
        {"(a) phase", r.worst_phase_a, 0.05, "rad", 0},
        {"(c) against the receptances", r.worst_c_rec, 0.02, "rel., where >= 1e-3", 0},
        {"(c) against the Bloch wave", r.worst_c, 0.02, "rel., where >= 0.1", 1},
        {"(d) pinned-pinned peak", r.worst_d, 0.02, "rel.", 0},
        {"(b) moving constant load", r.worst_b, 0.005, "rel., both rails, every speed", 0},
    };
    for (int k = 0; k < 2; k++)
        for (size_t j = 0; j < sizeof lim / sizeof lim[0]; j++) {
            if (lim[j].split_only && !r.split)
                continue;
            char n[128];
            snprintf(n, sizeof n, "%s %s: %s", name, fam[k], lim[j].what);
            ftt_within(n, lim[j].worst[k], lim[j].tol, lim[j].detail);
        }
    size_t nb = 0;
    for (size_t i = 0; i < r.n_rows; i++)
        nb += !strcmp(r.rows[i].row.check, "b");
    ftt_expect(r.moving && nb == 2 * rq->n_speeds, "%s: (b) has a row per family and speed (%zu)",
               name, nb);
    if (one)
        check_half_sleeper(&r, one, rq);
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
    const ft_cell one = ftt_cell_or_exit(&uic60, &chain, NULL, &classic);
    /* the light variant (the sanitizers): the rigid sleepers at 2 frequencies of (a), (b) at
     * 2 speeds (100, 200 km/h) and without the one-rail run */
    ft_crosscheck_request rq = request(ftt_light() ? 2 : 6, ftt_light() ? 2 : 3);
    check("rigid", &c, &rq, ftt_light() ? NULL : &one);
    ft_track_cell_free(&c);
    ft_cell one_c = one;
    ft_cell_free(&one_c);
    if (ftt_light())
        return ftt_summary("test_ttd_crosscheck");
    /* the beam sleepers: (b) at 300 km/h only (the rigid ones cover the speeds) */
    rq = request(3, 1);
    rq.speeds_kmh[0] = 300.0;
    c = trt_cell(&uic60, &pad, &classic, &beam);
    check("beam", &c, &rq, NULL);
    ft_track_cell_free(&c);
    return ftt_summary("test_ttd_crosscheck");
}
