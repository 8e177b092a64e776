/* The two-rail time domain against the one-rail time domain it must contain (issue 15, first
 * check; docs/theory-two-rail-time-domain.md, "Checks").
 *
 * A symmetric track on rigid sleepers under a wheelset with the same surface on both rails is
 * the in-phase family only: each wheel is the one-rail wheel (wheel mass, body share, primary
 * suspension per side) on the one-rail track with the half-sleeper the rigid sleeper was made
 * from (docs/theory-two-rail.md, "The symmetry split"). The two-rail plan meshes each rail as
 * the one-rail plan does (the same key points, one more: the section x_sep that no sleeper
 * straddles), so both integrate the same equations up to that node; the tolerance 1e-6 of the
 * contact force is the round-off of CHOLMOD's two orderings amplified by the Hertz stiffness
 * plus the effect of the extra node (a rail element split in two: exact for the static
 * correction, a change of the discretisation error far below the step's O(dt^2)).
 *
 * Then: the same wheelset solved with both rails in one system (no_split) equals the split
 * solution (the split is exact: 1e-8, round-off of two factorisations); an antisymmetric
 * surface (corrugation +a on rail 0, -a on rail 1) excites the roll family only: in the split
 * solution the in-phase system is at rest to round-off in the linear limit, i.e. the axle's
 * bounce and the mean of the two contact forces stay at their static values to second order
 * in a / delta0 (the Hertz nonlinearity), while the roll is first order.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "../two_rail/trt.h"
#include "util/util.h" /* ft__reserve_one */

static const ft_rail uic60 = FTT_UIC60;
static const ft_time_domain_vehicle side = FTT_WHEEL;

typedef struct rec {
    size_t n, cap;
    double *t, *c0, *c1, *z, *roll;
} rec;
/* the five series of a rec, grown and freed together */
#define REC_COLS(h) {&(h)->t, &(h)->c0, &(h)->c1, &(h)->z, &(h)->roll}

static int record(const ft_track_td_history_row *row, void *user)
{
    rec *h = user;
    if (h->n == h->cap) {
        h->cap = h->cap ? 2 * h->cap : 4096;
        double **cols[5] = REC_COLS(h);
        for (int k = 0; k < 5; k++) {
            double *nc = realloc(*cols[k], h->cap * sizeof **cols[k]);
            if (!nc)
                return 1;
            *cols[k] = nc;
        }
    }
    h->t[h->n] = row->t_s;
    h->c0[h->n] = row->contact_n[0];
    h->c1[h->n] = row->contact_n[1];
    h->z[h->n] = row->axle_z_m;
    h->roll[h->n] = row->axle_roll_rad;
    h->n++;
    return 0;
}

static void rec_free(rec *h)
{
    double **cols[5] = REC_COLS(h);
    for (int k = 0; k < 5; k++)
        free(*cols[k]);
    memset(h, 0, sizeof *h);
}

typedef struct rec1 {
    size_t n, cap;
    double *c;
} rec1;

static int record1(const ft_time_domain_history_row *row, void *user)
{
    rec1 *h = user;
    double *nc = ft__reserve_one(h->c, h->n, &h->cap, sizeof *nc, 4096);
    if (!nc)
        return 1;
    h->c = nc;
    h->c[h->n++] = row->contact_n;
    return 0;
}

static ft_time_domain_surface corrugation(double a)
{
    const ft_time_domain_surface s = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = a,
                                      .wavelength = 0.05};
    return s;
}

static ft_track_td_request two_rail_request(double a0, double a1)
{
    ft_track_td_request r = {0};
    r.speeds = (ft_time_domain_speeds){.min = 30.0, .max = 30.0, .step = 1.0,
                                       .unit = FT_TD_SPEED_M_S};
    r.wheelset.side = side;
    r.surface[0] = corrugation(a0);
    r.surface[1] = corrugation(fabs(a1));
    if (a1 < 0.0) /* -a sin(2 pi x / lambda) = a sin(2 pi (x - lambda / 2) / lambda) */
        r.surface[1].start = 0.5 * r.surface[1].wavelength;
    r.track_length = 36.0;
    r.f_max_hz = 1500.0;
    r.omega_ref = 2.0 * M_PI * 600.0;
    return r;
}

static ft_track_td_plan *plan_or_fail(const ft_track_cell *cell, const ft_track_td_request *r)
{
    ft_track_td_plan *p = NULL;
    if (ft_track_td_plan_create(&p, cell, r) != FT_OK) {
        ftt_fail("two-rail plan: %s", ft_errmsg());
        return NULL;
    }
    return p;
}

/* Runs plan p (NULL: not built) for 30 m, recording the history into h; 1 and the plan's
 * info where it ran. */
static int run_recorded(ft_track_td_plan *p, ft_track_td_summary *s, rec *h,
                        ft_track_td_plan_info *info)
{
    if (!p || ft_track_td_run(p, 30.0, s, NULL, NULL, record, h) != FT_OK)
        return 0;
    ft_track_td_plan_info_get(p, info);
    return 1;
}

/* The largest |a - b| over the common rows, relative to scale. */
static double worst_diff(const double *a, const double *b, size_t n, double scale)
{
    double w = 0.0;
    for (size_t i = 0; i < n; i++)
        w = fmax(w, fabs(a[i] - b[i]) / scale);
    return w;
}

/* The speed sweep on the library's parallel loop: one thread and two give the same bits
 * (every speed writes its own results; the bodies share the plan read-only). */
static void threads(const ft_track_cell *two)
{
    ft_track_td_request r = two_rail_request(1e-5, 1e-5);
    r.speeds = (ft_time_domain_speeds){.min = 20.0, .max = 30.0, .step = 10.0,
                                       .unit = FT_TD_SPEED_M_S};
    ft_track_td_plan *p = plan_or_fail(two, &r);
    enum { NS = 2 };
    ft_track_td_summary s[2][NS];
    double lo[2][NS * FT_TTD_N_QUANTITIES], hi[2][NS * FT_TTD_N_QUANTITIES];
    ft_track_td_plan_info info;
    if (!p)
        return;
    ft_track_td_plan_info_get(p, &info);
    int ok = info.n_observe == 1;
    for (int k = 0; ok && k < 2; k++)
        ok = ft_track_td_run_all(p, k + 1, s[k], lo[k], hi[k], NULL, NULL) == FT_OK;
    ftt_require("sweep on 1 and 2 threads", ok, ft_errmsg());
    for (int i = 0; ok && i < NS; i++) {
        int same = s[0][i].roll_max_rad == s[1][i].roll_max_rad
                   && s[0][i].ballast_max_n == s[1][i].ballast_max_n;
        for (int j = 0; j < 2; j++) {
            const ft_track_td_wheel *a = &s[0][i].wheel[j], *b = &s[1][i].wheel[j];
            same = same && a->f_min_n == b->f_min_n && a->f_max_n == b->f_max_n
                   && a->f_mean_n == b->f_mean_n && a->w_rail_min_m == b->w_rail_min_m
                   && a->w_rail_max_m == b->w_rail_max_m && a->steps_lost == b->steps_lost;
        }
        ftt_expect(same, "speed %d: the summaries of 1 and 2 threads are bit-identical", i);
    }
    if (ok)
        ftt_expect(!memcmp(lo[0], lo[1], sizeof lo[0]) && !memcmp(hi[0], hi[1], sizeof hi[0]),
                   "the sleeper extremes of 1 and 2 threads are bit-identical");
    ft_track_td_plan_destroy(p);
}

int main(void)
{
    const ft_support chain = FTT_CHAIN;
    const ft_layout layout = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const ft_cell one = ftt_cell_or_exit(&uic60, &chain, NULL, &layout);
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = trt_rigid(&chain);
    const ft_support pad = trt_pad();
    ft_track_cell two = trt_cell(&uic60, &pad, &layout, &tk);
    ftt_require("symmetric cell", ft_track_cell_symmetric(&two), "ft_track_cell_symmetric");

    /* the one-rail reference */
    const double a = 20e-6;
    ft_time_domain_request r1 = {0};
    const ft_track_td_request r2 = two_rail_request(a, a);
    r1.speeds = r2.speeds;
    r1.vehicle = side;
    r1.rail_surface = corrugation(a);
    r1.track_length = r2.track_length;
    r1.f_max_hz = r2.f_max_hz;
    r1.omega_ref = r2.omega_ref;
    ft_time_domain_plan *p1 = NULL;
    ft_time_domain_summary s1;
    rec1 h1 = {0};
    if (ft_time_domain_plan_create(&p1, &one, &r1) != FT_OK
        || ft_time_domain_run(p1, 30.0, &s1, record1, &h1) != FT_OK) {
        ftt_fail("one-rail: %s", ft_time_domain_errmsg(p1));
        return ftt_summary("test_ttd_single");
    }
    ft_time_domain_plan_info i1;
    ft_time_domain_plan_info_get(p1, &i1);

    ft_track_td_plan *p2 = plan_or_fail(&two, &r2);
    ft_track_td_summary s2;
    rec h2 = {0};
    ft_track_td_plan_info i2;
    if (run_recorded(p2, &s2, &h2, &i2)) {
        printf("# one rail: %zu elements (max %.6g m), %zu dofs, L %.6g, abs %.6g, window %.6g..%.6g\n",
               i1.n_elements, i1.element_max, i1.n_dofs, i1.track_length, i1.absorbing_length,
               i1.window_start, i1.window_end);
        printf("# two rails: %zu elements (max %.6g m), %zu dofs, L %.6g, abs %.6g, window %.6g..%.6g\n",
               i2.n_elements, i2.element_max, i2.n_dofs, i2.track_length, i2.absorbing_length,
               i2.window_start, i2.window_end);
        ftt_require("split", i2.split == 1, "a symmetric track is solved as its families");
        ftt_require("same step", fabs(i2.dt_s - i1.dt_s) <= 1e-15 * i1.dt_s, "dt");
        ftt_require("same window", h2.n == h1.n, "history rows");
        const double P0 = s1.f_static_n;
        ftt_rel("static load", s2.f_static_n, P0, 1e-12);
        for (int w = 0; w < 2; w++) {
            char name[64];
            snprintf(name, sizeof name, "wheel %d: force history = one rail", w);
            const size_t n = h1.n < h2.n ? h1.n : h2.n;
            ftt_within(name, worst_diff(w ? h2.c1 : h2.c0, h1.c, n, P0), 1e-6, "rel. to P0");
            snprintf(name, sizeof name, "wheel %d: max force = one rail", w);
            ftt_rel(name, s2.wheel[w].f_max_n, s1.f_max_n, 1e-6);
            snprintf(name, sizeof name, "wheel %d: min force = one rail", w);
            ftt_rel(name, s2.wheel[w].f_min_n, s1.f_min_n, 1e-6);
        }
        ftt_le("symmetric: no roll", s2.roll_max_rad, 1e-12);
        printf("# one rail: P %.6g .. %.6g N; two rails: %.6g .. %.6g / %.6g .. %.6g N\n",
               s1.f_min_n, s1.f_max_n, s2.wheel[0].f_min_n, s2.wheel[0].f_max_n,
               s2.wheel[1].f_min_n, s2.wheel[1].f_max_n);
    } else {
        ftt_fail("two-rail run: %s", ft_track_td_errmsg(p2));
    }

    /* both rails in one system */
    ft_track_td_request rc = r2;
    rc.no_split = 1;
    ft_track_td_plan *pc = plan_or_fail(&two, &rc);
    ft_track_td_summary sc;
    rec hc = {0};
    ft_track_td_plan_info ic;
    if (run_recorded(pc, &sc, &hc, &ic)) {
        ftt_require("no_split", ic.split == 0, "one coupled system");
        const size_t n = hc.n < h2.n ? hc.n : h2.n;
        ftt_within("coupled = split, wheel 0", worst_diff(hc.c0, h2.c0, n, s2.f_static_n), 1e-8,
                   "rel. to P0");
        ftt_within("coupled = split, wheel 1", worst_diff(hc.c1, h2.c1, n, s2.f_static_n), 1e-8,
                   "rel. to P0");
    } else {
        ftt_fail("coupled run: %s", ft_track_td_errmsg(pc));
    }

    /* antisymmetric surface: the roll family only. The in-phase part of the forces, less that
     * of the smooth rails (the sleeper-passing excitation both share), is second order. */
    const double b = 2e-6;
    ft_track_td_request ra = two_rail_request(b, -b), r0 = two_rail_request(0.0, 0.0);
    r0.surface[0].kind = r0.surface[1].kind = FT_TD_SURFACE_SMOOTH;
    ft_track_td_plan *pa = plan_or_fail(&two, &ra), *p0 = plan_or_fail(&two, &r0);
    ft_track_td_summary sa, s0;
    rec ha = {0}, h0 = {0};
    if (pa && p0 && ft_track_td_run(pa, 30.0, &sa, NULL, NULL, record, &ha) == FT_OK
        && ft_track_td_run(p0, 30.0, &s0, NULL, NULL, record, &h0) == FT_OK && ha.n == h0.n
        && ha.n > 0) {
        const double P0 = sa.f_static_n;
        double dmean = 0.0, ddiff = 0.0, dz = 0.0, roll = 0.0, roll0 = 0.0;
        for (size_t i = 0; i < ha.n; i++) {
            dmean = fmax(dmean, fabs(0.5 * (ha.c0[i] + ha.c1[i]) - h0.c0[i]));
            ddiff = fmax(ddiff, fabs(0.5 * (ha.c0[i] - ha.c1[i])));
            dz = fmax(dz, fabs(ha.z[i] - h0.z[i]));
            roll = fmax(roll, fabs(ha.roll[i]));
            roll0 = fmax(roll0, fabs(h0.roll[i]) + fabs(h0.c0[i] - h0.c1[i]));
        }
        printf("# antisymmetric: |P0 - P1|/2 up to %.4g N, in-phase part %.4g N, roll %.4g rad, "
               "bounce %.4g m\n", ddiff, dmean, roll, dz);
        ftt_le("smooth: no roll", roll0, 0.0);
        ftt_require("antisymmetric: the roll family moves", ddiff > 1e-3 * P0 && roll > 0.0,
                    "first order in b");
        /* second order: with P / P0 = (1 + e)^1.5 = 1 + 1.5 e + 0.375 e^2 at each wheel
         * (e = +-1.5^-1 dP / P0 the relative approach), the in-phase part is 0.375 e^2 =
         * r^2 / 6 with r = dP / P0, less what the track gives back; bound r^2 / 2 */
        const double r = ddiff / P0;
        ftt_le("antisymmetric: in-phase part second order", dmean / P0, 0.5 * r * r);
    } else {
        ftt_fail("antisymmetric run: %s / %s", ft_track_td_errmsg(pa), ft_track_td_errmsg(p0));
    }

    ft_track_td_plan_destroy(pa);
    ft_track_td_plan_destroy(p0);
    rec_free(&h0);
    threads(&two);
    ft_track_td_plan_destroy(pc);
    ft_track_td_plan_destroy(p2);
    ft_time_domain_plan_destroy(p1);
    rec_free(&h2);
    rec_free(&hc);
    rec_free(&ha);
    free(h1.c);
    ft_cell one_c = one;
    ft_cell_free(&one_c);
    ft_track_cell_free(&two);
    return ftt_summary("test_ttd_single");
}
