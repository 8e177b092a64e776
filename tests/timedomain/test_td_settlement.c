/* Ballast settlement: the peak sleeper-ballast force of a moving run, Hettler's settlement law
 * (seed 001 eq. 3) and the hanging sleepers it leaves (docs/theory-time-domain.md,
 * "Settlement"). Each check states its tolerance and why. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "tdtest.h"

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;
static const ft_time_domain_vehicle vehicle = FTT_WHEEL;

/* 1. Hettler's law against its closed form, written out here in its own units (mm, kN):
 *    the function converts N -> kN and mm -> m, so agreement is to round-off (1e-12). */
static void hettler_law(void)
{
    const double F[4] = {5e3, 20e3, 47.5e3, 120e3};
    const double N[3] = {1.0, 1e3, 2.5e6};
    double u[4];
    double worst = 0.0;
    for (int j = 0; j < 3; j++) {
        if (ft_time_domain_hettler(F, 4, N[j], 0.0, 0.0, u) != FT_OK) {
            ftt_check(0, "hettler accepts the defaults");
            return;
        }
        for (int i = 0; i < 4; i++) {
            const double want_mm = 9.5e-4 * pow(F[i] / 1000.0, 1.6) * (1.0 + 0.43 * log(N[j]));
            worst = fmax(worst, fabs(u[i] / (want_mm * 1e-3) - 1.0));
        }
    }
    ftt_rel_report("hettler = closed form (defaults s, c), worst rel. error", 1.0 + worst, 1.0,
                   1e-12);
    /* explicit parameters equal the defaults; other parameters scale as the law says */
    double a[1], b[1];
    ft_time_domain_hettler(&F[1], 1, 1e5, 0.0, 0.0, a);
    ft_time_domain_hettler(&F[1], 1, 1e5, 9.5e-4, 0.43, b);
    ftt_rel_report("hettler: explicit s = 9.5e-4, c = 0.43 = defaults", b[0], a[0], 1e-15);
    ft_time_domain_hettler(&F[1], 1, 1e5, 1.9e-3, 0.2, b);
    ftt_rel_report("hettler: s = 1.9e-3, c = 0.2 closed form", b[0],
                   1e-3 * 1.9e-3 * pow(20.0, 1.6) * (1.0 + 0.2 * log(1e5)), 1e-12);
    /* one cycle: u_1 = s F^1.6 (the first-cycle settlement) */
    ft_time_domain_hettler(&F[2], 1, 1.0, 0.0, 0.0, a);
    ftt_rel_report("hettler: N = 1 gives s F^1.6", a[0], 1e-3 * 9.5e-4 * pow(47.5, 1.6), 1e-12);

    /* monotonic in N and in F */
    int mono = 1;
    double prev = -1.0;
    for (double n = 1.0; n <= 1e8; n *= 3.0) {
        ft_time_domain_hettler(&F[1], 1, n, 0.0, 0.0, a);
        mono &= a[0] > prev;
        prev = a[0];
    }
    ftt_check(mono, "hettler: settlement strictly increasing in N");
    mono = 1;
    prev = 0.0;
    for (double f = 1e3; f <= 2e5; f *= 1.5) {
        ft_time_domain_hettler(&f, 1, 1e6, 0.0, 0.0, a);
        mono &= a[0] > prev;
        prev = a[0];
    }
    ftt_check(mono, "hettler: settlement strictly increasing in F");
    const double zero_f[2] = {0.0, -3e3};
    ft_time_domain_hettler(zero_f, 2, 1e6, 0.0, 0.0, u);
    ftt_check(u[0] == 0.0 && u[1] == 0.0, "hettler: no force or tension settles nothing");
    ftt_check(ft_time_domain_hettler(F, 1, 0.5, 0.0, 0.0, u) == FT_ERR_INVALID,
              "hettler: N < 1 rejected");
    ftt_check(ft_time_domain_hettler(F, 1, 10.0, -1.0, 0.0, u) == FT_ERR_INVALID,
              "hettler: negative s rejected");
}

/* 2. the uneven settlement on a hand-made array (exact arithmetic on the chosen numbers) */
static void uneven(void)
{
    const double x[6] = {0.0, 0.6, 1.2, 1.8, 2.4, 3.0};
    const double u[6] = {1e-3, 1e-3, 1.5e-3, 1.2e-3, 1.1e-3, 1.1e-3 + 5e-7};
    ft_time_domain_defect d[6];
    size_t nd = 99;
    const ft_status st = ft_time_domain_hanging_defects(x, u, 6, 0.0, d, &nd);
    /* sleeper 2: 1.5 - min(1.0, 1.2) = 0.5 mm; sleeper 3: 1.2 - min(1.5, 1.1) = 0.1 mm;
     * sleeper 5: 5e-7 m, below the default threshold 1e-6 m; the others are below a neighbour */
    ftt_check(st == FT_OK && nd == 2 && d[0].kind == FT_TD_DEFECT_HANGING && d[0].x == 1.2
                  && d[1].x == 1.8, "uneven settlement: two hanging sleepers at 1.2 and 1.8 m");
    if (st == FT_OK && nd == 2) {
        ftt_rel_report("uneven settlement of the sleeper at 1.2 m", d[0].settlement, 0.5e-3, 1e-12);
        ftt_rel_report("uneven settlement of the sleeper at 1.8 m", d[1].settlement, 0.1e-3, 1e-11);
    }
    const double xbad[3] = {0.0, 0.6, 0.6};
    ftt_check(ft_time_domain_hanging_defects(xbad, u, 3, 0.0, d, &nd) == FT_ERR_INVALID,
              "uneven settlement: non-increasing x rejected");
}

typedef struct ballast_run {
    size_t n;
    double *x, *f;
    ft_time_domain_summary s;
} ballast_run;

static int run_track(const ft_cell *cell, const ft_time_domain_defect *def, size_t nd, double V,
                     ballast_run *out)
{
    memset(out, 0, sizeof *out);
    ft_time_domain_request rq = {.speeds = {V, V, 0, FT_TD_SPEED_M_S}, .vehicle = vehicle,
                                 .track_length = 30.0, .window_start = 13.2,
                                 .window_end = 16.8, .defects = def, .n_defects = nd};
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    if (!p)
        return -1;
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(p, &info);
    out->n = info.n_supports;
    out->x = malloc(out->n * sizeof *out->x);
    out->f = malloc(out->n * sizeof *out->f);
    int rc = 0;
    if (!out->x || !out->f
        || ft_time_domain_run_ballast(p, V, &out->s, out->f, out->x) != FT_OK) {
        ftt_fail("run at %g m/s: %s", V, ft_time_domain_errmsg(p));
        rc = -1;
    }
    ft_time_domain_plan_destroy(p);
    return rc;
}

static void run_free(ballast_run *r)
{
    free(r->x);
    free(r->f);
    memset(r, 0, sizeof *r);
}

static size_t nearest(const ballast_run *r, double x)
{
    size_t b = 0;
    for (size_t i = 1; i < r->n; i++)
        if (fabs(r->x[i] - x) < fabs(r->x[b] - x))
            b = i;
    return b;
}

/* 3. moving runs at 100 km/h on a smooth rail. */
static void moving(const ft_cell *cell)
{
    const double V = 100.0 / 3.6, xs = 15.0;
    ballast_run r0, r1, r2;
    if (run_track(cell, NULL, 0, V, &r0) != 0) {
        run_free(&r0);
        return;
    }
    const double P0 = r0.s.f_static_n;
    const size_t i0 = nearest(&r0, xs);
    /* (a) the run leaves run_ballast's result equal to ft_time_domain_run's summary: the peak
     *     recording is read-only */
    {
        ft_time_domain_request rq = {.speeds = {V, V, 0, FT_TD_SPEED_M_S}, .vehicle = vehicle,
                                     .track_length = 30.0, .window_start = 13.2,
                                     .window_end = 16.8};
        ft_time_domain_plan *p = NULL;
        ft_time_domain_summary s;
        int same = ft_time_domain_plan_create(&p, cell, &rq) == FT_OK
                   && ft_time_domain_run(p, V, &s, NULL, NULL) == FT_OK
                   && memcmp(&s, &r0.s, sizeof s) == 0;
        ftt_check(same, "run_ballast summary = ft_time_domain_run summary (bit for bit)");
        ft_time_domain_plan_destroy(p);
    }
    /* (b) static sense: a sleeper the wheel passes carries part of the wheel load plus the dead
     *     weight (beam on elastic supports: about half the load on the sleeper under the wheel
     *     for this track); a sleeper far from the wheel path only its dead weight, the rail's
     *     span (0.6 m x 60 kg/m) and its own 140 kg, to within the rail's load spreading */
    const double dead = (0.6 * 60.0 + 140.0) * 9.81;
    printf("peak ballast force at %.2f m: %.1f kN (wheel load %.1f kN); at %.2f m: %.3f kN "
           "(dead weight %.3f kN)\n", r0.x[i0], 1e-3 * r0.f[i0], 1e-3 * P0, r0.x[1],
           1e-3 * r0.f[1], 1e-3 * dead);
    ftt_check(r0.f[i0] > 0.25 * P0 + dead && r0.f[i0] < 0.7 * P0 + dead,
              "peak ballast force under the wheel path in (0.25, 0.7) P0 + dead weight");
    ftt_rel_report("sleeper at the track's start carries its dead weight (5 %: the end span)",
                   r0.f[1], dead, 5e-2);

    /* (c) a softer ballast under one sleeper (ballast_factor 0.5): it carries less, its
     *     neighbours more (the rail redistributes the load to the stiffer supports). Hettler's
     *     law depends on the force alone, so the softened sleeper settles less and its
     *     neighbours more: a soft spot grows into a pair of hanging neighbours. */
    const ft_time_domain_defect soft = {.kind = FT_TD_DEFECT_FRACTURED, .x = xs,
                                        .ballast_factor = 0.5};
    if (run_track(cell, &soft, 1, V, &r1) != 0) {
        run_free(&r0);
        run_free(&r1);
        return;
    }
    printf("peak ballast force, intact -> soft: sleeper %.1f -> %.1f kN, neighbours %.1f, %.1f "
           "-> %.1f, %.1f kN\n", 1e-3 * r0.f[i0], 1e-3 * r1.f[i0], 1e-3 * r0.f[i0 - 1],
           1e-3 * r0.f[i0 + 1], 1e-3 * r1.f[i0 - 1], 1e-3 * r1.f[i0 + 1]);
    ftt_check(r1.f[i0] < r0.f[i0],
              "soft ballast: the sleeper carries less than on the intact track");
    ftt_check(r1.f[i0 - 1] > r0.f[i0 - 1] && r1.f[i0 + 1] > r0.f[i0 + 1],
              "soft ballast: both neighbours carry more than on the intact track");

    /* (d) settlement after 1e6 axle passes and the hanging sleepers it leaves. Only the
     *     sleepers the wheel passes in full (the window [13.2, 16.8] m; the run starts 1.4 m
     *     before it) are compared: outside, the peak force falls off to the dead weight, and the
     *     neighbour rule would read that artificial settlement ramp as hanging sleepers */
    const double Ncyc = 1e6;
    double *u = malloc(r1.n * sizeof *u);
    ft_time_domain_defect *def = malloc((r1.n + 1) * sizeof *def);
    size_t nd = 0, a = 0, b = 0;
    while (a < r1.n && r1.x[a] < 13.2 - 1e-9)
        a++;
    b = a;
    while (b < r1.n && r1.x[b] < 16.8 + 1e-9)
        b++;
    if (!u || !def || b - a < 5 || ft_time_domain_hettler(r1.f, r1.n, Ncyc, 0.0, 0.0, u) != FT_OK
        || ft_time_domain_hanging_defects(r1.x + a, u + a, b - a, 0.0, def, &nd) != FT_OK) {
        ftt_check(0, "settlement and defects computed");
        free(u);
        free(def);
        run_free(&r0);
        run_free(&r1);
        return;
    }
    printf("settlement after %.0e cycles: soft sleeper %.3f mm, neighbours %.3f, %.3f mm; %zu "
           "hanging sleepers\n", Ncyc, 1e3 * u[i0], 1e3 * u[i0 - 1], 1e3 * u[i0 + 1], nd);
    ftt_check(u[i0] < u[i0 - 1] && u[i0] < u[i0 + 1],
              "soft ballast: the soft sleeper settles less than its neighbours");
    int nb_hang = 0;
    for (size_t k = 0; k < nd; k++) {
        printf("  hanging at x = %6.2f m, gap %.4f mm\n", def[k].x, 1e3 * def[k].settlement);
        if (fabs(def[k].x - r1.x[i0 - 1]) < 1e-9 || fabs(def[k].x - r1.x[i0 + 1]) < 1e-9)
            nb_hang++;
    }
    ftt_check(nb_hang == 2, "both neighbours of the soft sleeper hang");

    /* (e) the second run over the settled track (the soft sleeper and the gaps): the gaps make
     *     the support stiffness along the rail more uneven (the wheel drops into the unsupported
     *     span and is thrown back where the ballast takes up again), so the contact force's
     *     excursion f_max - f_min over the window grows, at the same speed */
    def[nd++] = soft;
    if (run_track(cell, def, nd, V, &r2) == 0) {
        const double e1 = r1.s.f_max_n - r1.s.f_min_n, e2 = r2.s.f_max_n - r2.s.f_min_n;
        printf("contact force excursion at %.0f km/h: intact %.3f kN, soft %.3f kN, settled "
               "%.3f kN (f %.1f .. %.1f kN)\n", 3.6 * V, 1e-3 * (r0.s.f_max_n - r0.s.f_min_n),
               1e-3 * e1, 1e-3 * e2, 1e-3 * r2.s.f_min_n, 1e-3 * r2.s.f_max_n);
        ftt_check(e2 > e1, "settled track: larger contact-force excursion than before settlement");
    }
    free(u);
    free(def);
    run_free(&r0);
    run_free(&r1);
    run_free(&r2);
}

int main(void)
{
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    hettler_law();
    uneven();
    ft_cell cell = ftt_cell_or_exit(&uic60, &chain, NULL, &classic);
    moving(&cell);
    ft_cell_free(&cell);
    return ftt_summary("test_td_settlement");
}
