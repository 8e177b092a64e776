/* The moving wheel: Hertz contact, static correction, linear small-roughness limit, loss of
 * contact, defects, threads. Each check states its tolerance and why. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "floqtrack/receptance.h"
#include "floqtrack/time_domain.h"
#include "tdtest.h"
#include "util/util.h" /* ft__reserve_one */

static const ft_rail uic60 = FTT_UIC60;
static const ft_support chain = FTT_CHAIN;
static const ft_time_domain_vehicle vehicle = FTT_WHEEL;

/* history recorder */
typedef struct rec {
    size_t n, cap;
    ft_time_domain_history_row *r;
} rec;

static int record(const ft_time_domain_history_row *row, void *user)
{
    rec *h = user;
    ft_time_domain_history_row *nr = ft__reserve_one(h->r, h->n, &h->cap, sizeof *nr, 4096);
    if (!nr)
        return 1;
    h->r = nr;
    h->r[h->n++] = *row;
    return 0;
}

static int run_or_fail(ft_time_domain_plan *p, double V, ft_time_domain_summary *s, rec *h)
{
    if (ft_time_domain_run(p, V, s, h ? record : NULL, h) != FT_OK) {
        ftt_fail("run at %g m/s: %s", V, ft_time_domain_errmsg(p));
        return -1;
    }
    return 0;
}

/* Least-squares fit y = c + a cos(w t) + b sin(w t) over rows [i0, i1): complex amplitude
 * A = a - i b (y = Re(A e^{iwt})). */
static double complex fit_harmonic(const double *t, const double *y, size_t i0, size_t i1,
                                   double w)
{
    double S[3][3] = {{0}}, r[3] = {0};
    for (size_t i = i0; i < i1; i++) {
        const double f[3] = {1.0, cos(w * t[i]), sin(w * t[i])};
        for (int a = 0; a < 3; a++) {
            r[a] += f[a] * y[i];
            for (int b = 0; b < 3; b++)
                S[a][b] += f[a] * f[b];
        }
    }
    /* 3x3 Gauss */
    for (int k = 0; k < 3; k++)
        for (int i = k + 1; i < 3; i++) {
            const double l = S[i][k] / S[k][k];
            for (int j = k; j < 3; j++)
                S[i][j] -= l * S[k][j];
            r[i] -= l * r[k];
        }
    double x[3];
    for (int i = 2; i >= 0; i--) {
        double s = r[i];
        for (int j = i + 1; j < 3; j++)
            s -= S[i][j] * x[j];
        x[i] = s / S[i][i];
    }
    return x[1] - I * x[2];
}

/* 1. wheel at rest on a smooth rail: the static equilibrium is an exact equilibrium of the
 *    discrete equations: the force stays P0 to round-off (1e-8: the effective and the static
 *    solves differ by cond * eps in displacement, 1.5x that in force). */
static void at_rest(const ft_cell *cell)
{
    ft_time_domain_request rq = {.speeds = {0, 0, 0, FT_TD_SPEED_M_S}, .vehicle = vehicle,
                                 .track_length = 30.0};
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    if (!p)
        return;
    ft_time_domain_summary s;
    if (run_or_fail(p, 0.0, &s, NULL) == 0) {
        ftt_rel_report("at rest: min contact force = static load", s.f_min_n, s.f_static_n, 1e-8);
        ftt_rel_report("at rest: max contact force = static load", s.f_max_n, s.f_static_n, 1e-8);
    }
    ft_time_domain_plan_destroy(p);
}

/* 2. wheel alone on a rigid rail (stiff Euler-Bernoulli rail on rigid supports 5 cm apart,
 *    compliance 1e-4 of the contact's): after a short dip it rings at sqrt(k_H / M) / 2 pi,
 *    k_H = 1.5 C_H^(2/3) P0^(1/3). Tolerance 0.3 %: rail compliance 0.01 %, nonlinearity at
 *    3 % of the static penetration O(1e-4), Newmark period error at 170 steps per period
 *    0.01 %, zero-crossing timing over 10 periods 0.1 %. */
static void rigid_rail(void)
{
    const ft_rail eb = {.beam = FT_BEAM_EULER_BERNOULLI, .E = 2.1e11, .second_moment = 3.055e-5,
                        .mass = 60.0};
    const ft_support pin = {.kind = FT_SUPPORT_RIGID};
    const ft_layout lay = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.05};
    ft_cell cell;
    if (!ftt_cell_or_fail(&cell, &eb, &pin, NULL, &lay, "rigid cell"))
        return;
    const double xd = 3.0;
    ft_time_domain_request rq = {
        .speeds = {5.0, 5.0, 0, FT_TD_SPEED_M_S},
        .vehicle = {586.0, 0.0, 0.0, 0.0, 9.3e10},
        .rail_surface = {.kind = FT_TD_SURFACE_UNIMODAL, .amplitude = 0.5e-6, .wavelength = 0.005,
                         .start = xd},
        .track_length = 6.0, .f_max_hz = 2000.0, .no_absorbing = 1,
        .window_start = xd + 0.01, .window_end = xd + 0.26, .run_in = 0.05};
    ft_time_domain_plan *p = tdt_plan(&cell, &rq);
    rec h = {0};
    ft_time_domain_summary s;
    if (p && run_or_fail(p, 5.0, &s, &h) == 0 && h.n > 10) {
        const double P0 = s.f_static_n;
        const double kH = 1.5 * pow(9.3e10, 2.0 / 3.0) * cbrt(P0);
        const double fH = sqrt(kH / 586.0) / (2.0 * M_PI);
        /* upward zero crossings of F - P0, interpolated */
        double t_first = -1.0, t_last = -1.0;
        int nc = 0;
        for (size_t i = 1; i < h.n; i++) {
            const double a = h.r[i - 1].contact_n - P0, b = h.r[i].contact_n - P0;
            if (a < 0.0 && b >= 0.0) {
                const double tc = h.r[i - 1].t_s + (h.r[i].t_s - h.r[i - 1].t_s) * a / (a - b);
                if (t_first < 0.0)
                    t_first = tc;
                t_last = tc;
                nc++;
            }
        }
        if (nc >= 3)
            ftt_rel_report("rigid rail: ringing frequency = sqrt(k_H/M)/2pi (Hz)",
                           (nc - 1) / (t_last - t_first), fH, 3e-3);
        else
            ftt_check(0, "rigid rail: the wheel rings after the dip");
    }
    free(h.r);
    ft_time_domain_plan_destroy(p);
    ft_cell_free(&cell);
}

/* Amplitude of harmonic k of the sleeper-passing frequency in a force history over whole bays. */
static double harmonic_amp(const rec *h, double V, double P, int k)
{
    double complex acc = 0.0;
    for (size_t i = 0; i < h->n; i++)
        acc += h->r[i].contact_n * cexp(-I * 2.0 * M_PI * k * h->r[i].x_m / P);
    (void)V;
    return 2.0 * cabs(acc) / (double)h->n;
}

/* 3. smooth rail at constant speed (30 m/s): the mean force equals the static load (0.1 %:
 *    the window holds whole bays; the mean dynamic force of a linear track vanishes, Hertz
 *    adds O((dF/P0)^2)); the mesh is periodic with the bay, so a spurious ripple at the
 *    element-passing frequency lands on harmonic n_e of the sleeper-passing frequency. With
 *    the static correction this harmonic agrees with a mesh twice as fine within 2 % of the
 *    sleeper-passing modulation (peak to peak); without it, the coarse mesh is far off. */
static void smooth_rail(const ft_cell *cell)
{
    double amp[3] = {0, 0, 0}, pp[3] = {0, 0, 0};
    int ne[3] = {0, 0, 0};
    const int nlam[3] = {8, 16, 8};
    const int nosc[3] = {0, 0, 1};
    for (int c = 0; c < 3; c++) {
        ft_time_domain_request rq = {.speeds = {30.0, 30.0, 0, FT_TD_SPEED_M_S},
                                     .vehicle = vehicle, .track_length = 30.0,
                                     .elements_per_wavelength = nlam[c],
                                     .no_static_correction = nosc[c], .run_in = 3.0};
        ft_time_domain_plan *p = tdt_plan(cell, &rq);
        if (!p)
            return;
        ft_time_domain_plan_info info;
        ft_time_domain_plan_info_get(p, &info);
        ne[c] = (int)lround(cell->period / info.element_max);
        rec h = {0};
        ft_time_domain_summary s;
        if (run_or_fail(p, 30.0, &s, &h) == 0) {
            if (c == 0)
                ftt_rel_report("smooth rail: mean contact force = static load", s.f_mean_n,
                               s.f_static_n, 1e-3);
            amp[c] = harmonic_amp(&h, 30.0, cell->period, ne[0]);
            pp[c] = s.f_max_n - s.f_min_n;
        }
        free(h.r);
        ft_time_domain_plan_destroy(p);
    }
    printf("smooth rail: sleeper-passing modulation %.1f N p-p; harmonic %d (element passing of "
           "the coarse mesh): %.3f N (coarse), %.3f N (fine), %.3f N (coarse, no correction)\n",
           pp[0], ne[0], amp[0], amp[1], amp[2]);
    ftt_check(fabs(amp[0] - amp[1]) <= 0.02 * pp[1],
              "smooth rail: element-passing harmonic matches the fine mesh (2 %% of p-p)");
    ftt_check(fabs(amp[2] - amp[1]) >= 5.0 * fabs(amp[0] - amp[1]),
              "smooth rail: without the static correction the ripple is 5x larger");
}

/* 4. small roughness: the dynamic contact force (rough run minus smooth run) at f = V / lambda
 *    equals r / (alpha_wheel + alpha_rail + alpha_contact) with alpha_rail from
 *    ft_receptance_eval at the wheel's position (above a sleeper, midspan). V = 1 m/s keeps the
 *    wheel within 2 cm over the fitting window of 8 periods and within a few cm while the
 *    rail's waves (0.5-2 dB/m) decay: quasi-stationary (the error of this assumption grows
 *    with V: above a sleeper at 250 Hz 1 % at 0.5 m/s, 4 % at 2 m/s). 64 steps per period
 *    (Newmark frequency error 0.08 %: the sum of receptances nearly cancels near 900 Hz, so a
 *    coarser step shows there). Tolerance 3 %: the moving source (~2 %), Timoshenko dispersion
 *    at 8 elements per wavelength (<= 0.7 % below 1 kHz), static-correction inertia
 *    (f / f_bubble)^2 < 0.5 %. A 60 m track: above 500 Hz the rail's waves decay by only
 *    0.5 dB/m, and on a 30 m track the reflections still reach 2-3 %. Phase within 0.1 rad. */
static void small_roughness(const ft_cell *cell)
{
    const double V = 1.0, a = 1e-7;
    const double fs[3] = {250.0, 500.0, 900.0};
    const double P = cell->period;
    for (int k = 0; k < 3; k++) {
        const double f = fs[k], lam = V / f, w = 2.0 * M_PI * f;
        const double ws = 30.0; /* a sleeper at 30 m, midspan at 30.3 m */
        ft_time_domain_request rq = {.speeds = {V, V, 0, FT_TD_SPEED_M_S}, .vehicle = vehicle,
                                     .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION,
                                                      .amplitude = a, .wavelength = lam},
                                     .track_length = 60.0, .dt = 1.0 / (64.0 * f),
                                     .window_start = ws - 0.03,
                                     .window_end = ws + 0.5 * P + 0.03, .run_in = 0.1};
        ft_time_domain_request rs = rq;
        rs.rail_surface.kind = FT_TD_SURFACE_SMOOTH;
        rs.f_max_hz = 0.0;
        ft_time_domain_plan *pr = tdt_plan(cell, &rq), *ps = NULL;
        if (pr) { /* the same mesh and step for the smooth run */
            ft_time_domain_plan_info info;
            ft_time_domain_plan_info_get(pr, &info);
            rs.f_max_hz = info.f_max_hz;
            ps = tdt_plan(cell, &rs);
        }
        rec hr = {0}, hs = {0};
        ft_time_domain_summary s;
        if (pr && ps && run_or_fail(pr, V, &s, &hr) == 0 && run_or_fail(ps, V, &s, &hs) == 0
            && hr.n == hs.n) {
            double *t = malloc(hr.n * sizeof *t), *y = malloc(hr.n * sizeof *y);
            for (size_t i = 0; i < hr.n; i++) {
                t[i] = hr.r[i].t_s;
                y[i] = hr.r[i].contact_n - hs.r[i].contact_n;
            }
            const double xpos[2] = {ws, ws + 0.5 * P};
            const char *nm[2] = {"above sleeper", "midspan"};
            const double xc[2] = {0.0, 0.5 * P};
            ft_receptance_plan *rp = NULL;
            double complex ar[4];
            if (ft_receptance_plan_create(&rp, cell, xc, 2, xc, 2, 3000.0) != FT_OK
                || ft_receptance_eval(rp, w, 0, ar) != FT_OK) {
                ftt_fail("receptance");
            } else {
                const double complex ks = 0.88e6 + I * w * 4e3;
                const double complex det = (ks - w * w * 586.0) * (ks - w * w * 7414.0) - ks * ks;
                const double complex aw = (ks - w * w * 7414.0) / det;
                const double kH = 1.5 * pow(9.3e10, 2.0 / 3.0) * cbrt(s.f_static_n);
                for (int j = 0; j < 2; j++) {
                    const double half = 4.0 / f * V; /* +- 4 periods of travel */
                    size_t i0 = 0, i1 = 0;
                    for (size_t i = 0; i < hr.n; i++) {
                        if (hr.r[i].x_m < xpos[j] - half)
                            i0 = i + 1;
                        if (hr.r[i].x_m <= xpos[j] + half)
                            i1 = i + 1;
                    }
                    /* roughness phasor: a sin(2 pi x / lam), x = x0 + V t */
                    const double x0 = hr.r[0].x_m - V * hr.r[0].t_s;
                    const double complex rr = a * cexp(I * (2.0 * M_PI * x0 / lam - M_PI / 2.0));
                    const double complex Fl = rr / (aw + ar[3 * j] + 1.0 / kH);
                    const double complex Ft = fit_harmonic(t, y, i0, i1, w);
                    char what[100];
                    snprintf(what, sizeof what, "small roughness %5.0f Hz %s: |F|", f, nm[j]);
                    ftt_rel_report(what, cabs(Ft), cabs(Fl), 0.03);
                    const double dph = fabs(carg(Ft / Fl));
                    ftt_expect(dph <= 0.1, "phase %.3f rad", dph);
                }
            }
            ft_receptance_plan_destroy(rp);
            free(t);
            free(y);
        }
        free(hr.r);
        free(hs.r);
        ft_time_domain_plan_destroy(pr);
        ft_time_domain_plan_destroy(ps);
    }
}

/* 5. large roughness (a = 0.2 mm, 50 mm, 100 km/h: the linear dynamic force, about
 *    a / |sum alpha| ~ 100 kN, exceeds the static load): contact is lost and regained; the
 *    complementarity holds at every step: P >= 0; P = 0 with penetration <= 0; P = C_H
 *    delta^1.5 otherwise (1e-9: the Newton tolerance). */
static void loss_of_contact(const ft_cell *cell)
{
    const double V = 100.0 / 3.6;
    ft_time_domain_request rq = {.speeds = {V, V, 0, FT_TD_SPEED_M_S}, .vehicle = vehicle,
                                 .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION,
                                                  .amplitude = 2e-4, .wavelength = 0.05},
                                 .track_length = 30.0};
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    rec h = {0};
    ft_time_domain_summary s;
    if (p && run_or_fail(p, V, &s, &h) == 0) {
        printf("large roughness: f_min %.1f N, f_max %.1f N (%.2f P0), %zu of %zu steps without "
               "contact\n", s.f_min_n, s.f_max_n, s.f_max_n / s.f_static_n, s.steps_lost,
               s.steps_window);
        ftt_check(s.contact_lost == 1 && s.f_min_n == 0.0, "large roughness: contact lost");
        ftt_check(s.steps_lost < s.steps_window, "large roughness: contact regained");
        int ok = 1;
        double worst = 0.0;
        for (size_t i = 0; i < h.n; i++) {
            const ft_time_domain_history_row *r = &h.r[i];
            const double d = r->w_wheel_m - r->w_rail_m
                             + ft_time_domain_surface_height(&rq.rail_surface, r->x_m);
            if (r->contact_n < 0.0)
                ok = 0;
            else if (r->contact_n == 0.0) {
                if (d > 1e-15)
                    ok = 0;
            } else {
                const double e = fabs(r->contact_n - 9.3e10 * pow(fmax(d, 0.0), 1.5))
                                 / r->contact_n;
                worst = fmax(worst, e);
            }
        }
        printf("large roughness: largest Hertz residual %.2e\n", worst);
        ftt_check(ok && worst < 1e-9, "large roughness: complementarity at every step");
    }
    free(h.r);
    ft_time_domain_plan_destroy(p);

    rq.rail_surface.amplitude = 1e-7;
    p = tdt_plan(cell, &rq);
    if (p && run_or_fail(p, V, &s, NULL) == 0)
        ftt_check(s.contact_lost == 0, "small roughness: contact kept");
    ft_time_domain_plan_destroy(p);
}

/* 6. defects. Static checks: a hanging sleeper whose gap never closes carries nothing, like a
 *    missing one (1e-9); with a gap of 1e-9 m under a 100 kN load (deflection ~1 mm) it is
 *    nearly intact (1e-4); a fractured sleeper with factors 1 is intact (exactly). Moving: a
 *    wheel over three hanging sleepers (settlement 1 mm) deflects the rail more. */
static double static_w(const ft_cell *cell, const ft_time_domain_defect *d, size_t nd,
                       double F)
{
    ft_time_domain_request rq = {.speeds = {0, 0, 0, FT_TD_SPEED_M_S}, .vehicle = vehicle,
                                 .track_length = 30.0, .defects = d, .n_defects = nd};
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    double w = NAN;
    if (p && ft_time_domain_static_deflection(p, 15.0, F, 15.0, &w) != FT_OK)
        ftt_fail("static: %s", ft_time_domain_errmsg(p));
    ft_time_domain_plan_destroy(p);
    return w;
}

static void defects(const ft_cell *cell)
{
    const double F = 1e5;
    const double w0 = static_w(cell, NULL, 0, F);
    const ft_time_domain_defect hang_big = {.kind = FT_TD_DEFECT_HANGING, .x = 15.0,
                                            .settlement = 1.0};
    const ft_time_domain_defect hang_tiny = {.kind = FT_TD_DEFECT_HANGING, .x = 15.0,
                                             .settlement = 1e-9};
    const ft_time_domain_defect missing = {.kind = FT_TD_DEFECT_MISSING, .x = 15.0};
    const ft_time_domain_defect frac1 = {.kind = FT_TD_DEFECT_FRACTURED, .x = 15.0,
                                         .pad_factor = 1.0, .ballast_factor = 1.0};
    const ft_time_domain_defect frac = {.kind = FT_TD_DEFECT_FRACTURED, .x = 15.0,
                                        .pad_factor = 0.5, .ballast_factor = 0.3};
    ftt_rel_report("hanging (open gap) = missing sleeper, static", static_w(cell, &hang_big, 1, F),
                   static_w(cell, &missing, 1, F), 1e-9);
    ftt_rel_report("hanging (gap 1e-9 m) ~ intact, static", static_w(cell, &hang_tiny, 1, F), w0,
                   1e-4);
    ftt_rel_report("fractured with factors 1 = intact, static", static_w(cell, &frac1, 1, F), w0,
                   0.0);
    const double wf = static_w(cell, &frac, 1, F), wm = static_w(cell, &missing, 1, F);
    ftt_check(w0 < wf && wf < wm, "intact < fractured < missing, static");

    /* moving */
    const ft_time_domain_defect three[3] = {
        {.kind = FT_TD_DEFECT_HANGING, .x = 14.4, .settlement = 1e-3},
        {.kind = FT_TD_DEFECT_HANGING, .x = 15.0, .settlement = 1e-3},
        {.kind = FT_TD_DEFECT_HANGING, .x = 15.6, .settlement = 1e-3}};
    const double V = 250.0 / 3.6;
    double wmax[2] = {0, 0}, fmax_[2] = {0, 0};
    for (int c = 0; c < 2; c++) {
        ft_time_domain_request rq = {.speeds = {V, V, 0, FT_TD_SPEED_M_S}, .vehicle = vehicle,
                                     /* a short run-in (the comparison is relative, and
                                      * the 30 m track has no room for the default 0.3 s) */
                                     .run_in = 3.5,
                                     .track_length = 30.0, .window_start = 13.8,
                                     .window_end = 16.2, .defects = c ? three : NULL,
                                     .n_defects = c ? 3 : 0};
        ft_time_domain_plan *p = tdt_plan(cell, &rq);
        rec h = {0};
        ft_time_domain_summary s;
        if (p && run_or_fail(p, V, &s, &h) == 0) {
            for (size_t i = 0; i < h.n; i++)
                wmax[c] = fmax(wmax[c], h.r[i].w_rail_m);
            fmax_[c] = s.f_max_n;
        }
        free(h.r);
        ft_time_domain_plan_destroy(p);
    }
    printf("hanging sleepers at 250 km/h: max rail deflection %.3f mm (intact %.3f mm), max "
           "contact force %.1f kN (intact %.1f kN)\n", 1e3 * wmax[1], 1e3 * wmax[0],
           1e-3 * fmax_[1], 1e-3 * fmax_[0]);
    ftt_check(wmax[1] > 1.5 * wmax[0],
              "three hanging sleepers: the rail deflects at least 1.5x more");
}

/* 7. run_all on two threads gives the sequential results bit for bit. */
static void threads(const ft_cell *cell)
{
    ft_time_domain_request rq = {.speeds = {40, 120, 40, FT_TD_SPEED_KM_H}, .vehicle = vehicle,
                                 .rail_surface = {.kind = FT_TD_SURFACE_CORRUGATION,
                                                  .amplitude = 1e-5, .wavelength = 0.05},
                                 .track_length = 30.0,
                                 .run_in = 2.0}; /* short: only the threading is tested */
    ft_time_domain_plan *p = tdt_plan(cell, &rq);
    if (!p)
        return;
    ft_time_domain_summary all[3], one;
    int same = ft_time_domain_run_all(p, 2, all) == FT_OK;
    for (size_t i = 0; i < 3 && same; i++) {
        if (run_or_fail(p, ft_time_domain_speed_m_s(&rq.speeds, i), &one, NULL) != 0)
            same = 0;
        else
            same = memcmp(&one, &all[i], sizeof one) == 0;
    }
    ftt_check(same, "run_all on 2 threads = sequential runs");
    ft_time_domain_plan_destroy(p);
}

int main(void)
{
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    ft_cell cell = ftt_cell_or_exit(&uic60, &chain, NULL, &classic);
    at_rest(&cell);
    rigid_rail();
    smooth_rail(&cell);
    small_roughness(&cell);
    loss_of_contact(&cell);
    defects(&cell);
    threads(&cell);
    ft_cell_free(&cell);
    return ftt_summary("test_td_contact");
}
