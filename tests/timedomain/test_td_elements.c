/* Unit checks of the time-domain module's pieces:
 * - the beam element: Euler-Bernoulli stiffness equals the Hermite closed form and the
 *   Timoshenko stiffness the closed form with phi = 12 EI / (kappa G A L^2) (1e-12: the same
 *   numbers by another route); shape functions interpolate the end values exactly; the
 *   consistent mass integrates the rail mass exactly (sum of the w-w block = rhoA L, 1e-14);
 * - the static correction: the Euler-Bernoulli clamped-clamped deflection under the load,
 *   a^3 b^3 / (3 EI L^3), and the Timoshenko one plus the shear part a b / (kGA L) for a = b
 *   (1e-12);
 * - the rail surface shapes of seed 001 eqs. 1-2: depths, zero ends, continuity of value and
 *   slope at the joints (values within 1e-9 a1 across a 1e-7 m step; one-sided slopes within
 *   1e-4 a1 / L, the finite-difference bias of the curvature; a kink would be ~ a1 pi / l);
 * - the measured-profile reader: missing file (FT_ERR_IO), a bad row and a non-increasing x
 *   named with the line number, a good file with header and comments;
 * - request checks: a time step above 1 / (8 f_max) is refused with a clear message, speeds
 *   ranges expand as documented. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/time_domain.h"
#include "timedomain/td_internal.h"
#include "ft_test.h"

static void elements(void)
{
    const double EI = 6.4155e6, kGA = 0.4 * 8.1e10 * 7.69e-3, L = 0.15;
    const td_beam eb = {EI, 0.0, 60.0, 0.0}, tb = {EI, kGA, 60.0, 60.0 / 7.69e-3 * 3.055e-5};
    const td_beam *bs[2] = {&eb, &tb};
    for (int t = 0; t < 2; t++) {
        td_shape s;
        ft__td_shape_init(&s, bs[t], L);
        double K[16], M[16];
        ft__td_element_matrices(&s, bs[t], K, M);
        const double phi = t ? 12.0 * EI / (kGA * L * L) : 0.0;
        const double c = EI / ((1.0 + phi) * L * L * L);
        const double ref[16] = {12, 6 * L, -12, 6 * L,
                                6 * L, (4 + phi) * L * L, -6 * L, (2 - phi) * L * L,
                                -12, -6 * L, 12, -6 * L,
                                6 * L, (2 - phi) * L * L, -6 * L, (4 + phi) * L * L};
        for (int i = 0; i < 16; i++) {
            const double scale = c * 12.0;
            ftt_expect(fabs(K[i] - c * ref[i]) <= 1e-12 * scale,
                       "%s stiffness entry %d: %.15g vs %.15g", t ? "timoshenko" : "eb", i, K[i],
                       c * ref[i]);
        }
        double Nw[4], Np[4];
        ft__td_shape_eval(&s, 0.0, Nw, Np);
        ftt_expect(fabs(Nw[0] - 1) < 1e-14 && fabs(Nw[1]) < 1e-14 && fabs(Nw[2]) < 1e-14
                       && fabs(Nw[3]) < 1e-14 && fabs(Np[1] - 1) < 1e-13 && fabs(Np[0]) < 1e-12 / L
                       && fabs(Np[3]) < 1e-13, "shape at xi = 0");
        ft__td_shape_eval(&s, 1.0, Nw, Np);
        ftt_expect(fabs(Nw[2] - 1) < 1e-14 && fabs(Nw[0]) < 1e-14 && fabs(Np[3] - 1) < 1e-13
                       && fabs(Np[1]) < 1e-13, "shape at xi = 1");
        const double mw = M[0] + M[2] + M[8] + M[10];
        ftt_rel("consistent mass: total rail mass", mw, 60.0 * L, 1e-14);
        /* static correction at midspan */
        const double fb = ft__td_bubble(bs[t], L, 0.5, 0.5);
        const double want = L * L * L / (192.0 * EI) + (t ? L / (4.0 * kGA) : 0.0);
        ftt_rel(t ? "timoshenko bubble at midspan" : "eb bubble at midspan", fb, want, 1e-12);
        const double a = 0.3 * L, b = L - a;
        if (!t)
            ftt_rel("eb bubble at 0.3 L", ft__td_bubble(&eb, L, 0.3, 0.3),
                    a * a * a * b * b * b / (3.0 * EI * L * L * L), 1e-12);
        /* reciprocity of the Green's function */
        ftt_rel("bubble reciprocity", ft__td_bubble(bs[t], L, 0.2, 0.7),
                ft__td_bubble(bs[t], L, 0.7, 0.2), 1e-12);
        ftt_expect(ft__td_bubble(bs[t], L, 0.0, 0.0) == 0.0
                       && ft__td_bubble(bs[t], L, 1.0, 1.0) == 0.0, "bubble vanishes at the nodes");
    }
}

static void surfaces(void)
{
    const double a1 = 0.5e-3, L = 1.0;
    ft_time_domain_surface u = {.kind = FT_TD_SURFACE_UNIMODAL, .amplitude = a1,
                                .wavelength = L, .start = 2.0};
    ft_time_domain_surface b = {.kind = FT_TD_SURFACE_BIMODAL, .amplitude = a1, .wavelength = L,
                                .start = 2.0};
    ftt_rel("unimodal depth at L/2", ft_time_domain_surface_height(&u, 2.5), -a1, 1e-14);
    ftt_expect(fabs(ft_time_domain_surface_height(&u, 2.0)) < 1e-18
                   && fabs(ft_time_domain_surface_height(&u, 3.0)) < 1e-18
                   && ft_time_domain_surface_height(&u, 1.9) == 0.0,
               "unimodal zero at both ends and outside");
    ftt_rel("bimodal depth at the flanks (L/4)", ft_time_domain_surface_height(&b, 2.25), -a1,
            1e-14);
    ftt_rel("bimodal depth at the flanks (3L/4)", ft_time_domain_surface_height(&b, 2.75), -a1,
            1e-14);
    ftt_rel("bimodal hump at L/2 = -a2 = -a1/3", ft_time_domain_surface_height(&b, 2.5), -a1 / 3.0,
            1e-14);
    ftt_expect(fabs(ft_time_domain_surface_height(&b, 2.0)) < 1e-18
                   && fabs(ft_time_domain_surface_height(&b, 3.0)) < 1e-18,
               "bimodal zero at both ends");
    /* C1 at the joints and at the ends: value and slope from both sides */
    const double joints[4] = {2.0, 2.25, 2.75, 3.0}, h = 1e-7;
    for (int k = 0; k < 4; k++) {
        const double x = joints[k];
        const double l2 = ft_time_domain_surface_height(&b, x - 2 * h);
        const double l1 = ft_time_domain_surface_height(&b, x - h);
        const double r1 = ft_time_domain_surface_height(&b, x + h);
        const double r2 = ft_time_domain_surface_height(&b, x + 2 * h);
        const double sl = (l1 - l2) / h, sr = (r2 - r1) / h;
        ftt_expect(fabs(r1 - l1) < 1e-9 * a1 && fabs(sl - sr) < 1e-4 * a1 / L,
                   "bimodal not C1 at %g m (jump %g, slopes %g %g)", x, r1 - l1, sl, sr);
    }
    ft_time_domain_surface c = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = 1e-5,
                                .wavelength = 0.05, .start = 1.0, .end = 2.0};
    ftt_rel("corrugation quarter wave", ft_time_domain_surface_height(&c, 1.0125), 1e-5, 1e-12);
    ftt_expect(ft_time_domain_surface_height(&c, 0.99) == 0.0
                   && ft_time_domain_surface_height(&c, 2.01) == 0.0,
               "corrugation off outside [start, end]");
    char err[256];
    ft_time_domain_surface bad = {.kind = FT_TD_SURFACE_CORRUGATION, .amplitude = 1e-5};
    ftt_expect(ft_time_domain_surface_check(&bad, err, sizeof err) == FT_ERR_INVALID
                   && strstr(err, "wavelength"), "corrugation without wavelength refused");
}

static void csv(void)
{
    char err[256];
    ft_time_domain_profile p;
    ft_status st = ft_time_domain_profile_read_csv("/nonexistent/dir/profile.csv", &p, err,
                                                   sizeof err);
    ftt_expect(st == FT_ERR_IO && strstr(err, "/nonexistent/dir/profile.csv"),
               "missing file: FT_ERR_IO naming the file");
    const char *path = "td_profile_test.csv";
    FILE *f = fopen(path, "w");
    if (!f) {
        ftt_fail("cannot write %s", path);
        return;
    }
    fputs("x_m,z_m\n# a comment\n0.0,0.0\n0.1, 1e-5\n\n0.2,2e-5\n", f);
    fclose(f);
    st = ft_time_domain_profile_read_csv(path, &p, err, sizeof err);
    ftt_expect(st == FT_OK && p.n == 3 && p.z[2] == 2e-5, "good profile read");
    if (st == FT_OK) {
        ft_time_domain_surface s = {.kind = FT_TD_SURFACE_MEASURED, .profile_x = p.x,
                                    .profile_z = p.z, .profile_n = p.n, .profile_offset = 10.0};
        ftt_expect(ft_time_domain_surface_check(&s, err, sizeof err) == FT_OK,
                   "measured surface checked");
        ftt_rel("measured: linear between samples", ft_time_domain_surface_height(&s, 10.15),
                1.5e-5, 1e-12);
        ftt_rel("measured: held beyond the last sample", ft_time_domain_surface_height(&s, 20.0),
                2e-5, 0.0);
    }
    ft_time_domain_profile_free(&p);
    f = fopen(path, "w");
    fputs("x_m,z_m\n0.0,0.0\n0.1,abc\n", f);
    fclose(f);
    st = ft_time_domain_profile_read_csv(path, &p, err, sizeof err);
    ftt_expect(st == FT_ERR_INVALID && strstr(err, ":3:"), "bad row: FT_ERR_INVALID with line 3");
    printf("bad row message: %s\n", err);
    f = fopen(path, "w");
    fputs("0.0,0.0\n0.2,0.0\n0.1,0.0\n", f);
    fclose(f);
    st = ft_time_domain_profile_read_csv(path, &p, err, sizeof err);
    ftt_expect(st == FT_ERR_INVALID && strstr(err, ":3:"),
               "non-increasing x: FT_ERR_INVALID with line 3");
    printf("non-increasing message: %s\n", err);
    remove(path);
}

static void requests(void)
{
    ft_rail r = FTT_UIC60;
    r.loss_factor = 0.0; /* these request checks use the undamped rail */
    const ft_support s = FTT_CHAIN;
    const ft_layout l = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell;
    if (!ftt_cell_or_fail(&cell, &r, &s, NULL, &l, "cell"))
        return;
    ft_time_domain_request rq = {.speeds = {10, 200, 10, FT_TD_SPEED_KM_H},
                                 .vehicle = FTT_WHEEL,
                                 .track_length = 30.0, .f_max_hz = 2000.0, .dt = 1e-4};
    ft_time_domain_plan *p = NULL;
    ft_status st = ft_time_domain_plan_create(&p, &cell, &rq);
    printf("large dt message: %s\n", ft_time_domain_errmsg(p));
    ftt_expect(st == FT_ERR_INVALID && strstr(ft_time_domain_errmsg(p), "too large"),
               "dt above 1/(8 f_max) refused");
    ft_time_domain_plan_destroy(p);
    rq.dt = 0.0;
    rq.track_length = 6.0;
    st = ft_time_domain_plan_create(&p, &cell, &rq);
    printf("short track message: %s\n", ft_time_domain_errmsg(p));
    ftt_expect(st == FT_ERR_INVALID && strstr(ft_time_domain_errmsg(p), "track_length"),
               "a track too short for the run-in of the fastest speed refused by the plan");
    ft_time_domain_plan_destroy(p);
    /* a plan for a slow sweep on that track: a faster single run is refused at run time */
    rq.speeds = (ft_time_domain_speeds){10, 10, 0, FT_TD_SPEED_KM_H};
    rq.track_length = 8.0;
    st = ft_time_domain_plan_create(&p, &cell, &rq);
    ft_time_domain_summary sum;
    if (st == FT_OK)
        st = ft_time_domain_run(p, 400.0 / 3.6, &sum, NULL, NULL);
    ftt_expect(st == FT_ERR_INVALID && strstr(ft_time_domain_errmsg(p), "track_length"),
               "a run faster than the plan's sweep on a short track refused");
    ft_time_domain_plan_destroy(p);
    rq.speeds = (ft_time_domain_speeds){10, 200, 10, FT_TD_SPEED_KM_H};
    rq.track_length = 30.0;
    rq.vehicle.hertz_constant = 0.0;
    st = ft_time_domain_plan_create(&p, &cell, &rq);
    ftt_expect(st == FT_ERR_INVALID && strstr(ft_time_domain_errmsg(p), "hertz_constant"),
               "hertz_constant 0 refused");
    ft_time_domain_plan_destroy(p);
    rq.vehicle.hertz_constant = 9.3e10;
    const ft_time_domain_defect far = {.kind = FT_TD_DEFECT_MISSING, .x = 100.0};
    rq.defects = &far;
    rq.n_defects = 1;
    st = ft_time_domain_plan_create(&p, &cell, &rq);
    ftt_expect(st == FT_ERR_INVALID, "a defect off the track refused");
    ft_time_domain_plan_destroy(p);
    ft_cell_free(&cell);

    const ft_time_domain_speeds sp = {10, 200, 10, FT_TD_SPEED_KM_H};
    ftt_expect(ft_time_domain_speed_count(&sp) == 20, "10..200 km/h by 10: 20 speeds");
    ftt_rel("speed 19 in m/s", ft_time_domain_speed_m_s(&sp, 19), 200.0 / 3.6, 1e-15);
    const ft_time_domain_speeds one = {50, 50, 0, FT_TD_SPEED_M_S};
    ftt_expect(ft_time_domain_speed_count(&one) == 1, "min = max: one speed");
    const ft_time_domain_speeds bad = {50, 40, 1, FT_TD_SPEED_M_S};
    ftt_expect(ft_time_domain_speed_count(&bad) == 0, "max < min: no speed");
}

int main(void)
{
    elements();
    surfaces();
    csv();
    requests();
    return ftt_summary("element, surface, profile and request checks");
}
