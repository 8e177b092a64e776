/* tests/moving — the plan / execute API: region map, boundary polylines, critical speeds and the
 * response map over a grid; request validation; consistency of the region labels.
 *
 * Checks (exact unless stated):
 * - along every speed of the grid the label changes between two neighbouring frequencies only
 *   if a boundary frequency lies between them, and never changes without one (the labels are
 *   consistent with the double-root curves), for EB, Timoshenko and the V_G = 0.5 Timoshenko
 *   case of the seed paper;
 * - "ahead" / "behind" agree with the limiting-absorption rule: with a small viscous damping
 *   (h / sqrt(c m) = 1e-6) each real root moves off the axis, into Im k < 0 if it radiates
 *   ahead (it must decay for xi > 0) and into Im k > 0 if behind; the cases include waves of
 *   negative ground-frame frequency (anomalous Doppler, V above the shear-wave speed);
 * - boundary polylines: contiguous ids, and every point a double root (|P|, |dP/dk| <= 1e-10
 *   in the dimensionless EB form);
 * - the plan's critical speeds, cut-ons and response map equal the single-point functions
 *   (1e-15 relative: the same arithmetic);
 * - requests that break a rule are refused with a message.
 */
#include <float.h>
#include <stdlib.h>

#include "mtest.h"

static void check_map_consistency(const char *name, const ft_rail *r, const ft_spring *f,
                                  double v_max, double f_max, size_t nv, size_t nf)
{
    ft_moving_request rq;
    memset(&rq, 0, sizeof rq);
    rq.n_speeds = nv;
    rq.speed_min_m_s = 0.0;
    rq.speed_max_m_s = v_max;
    rq.n_freq = nf;
    rq.f_min_hz = 0.0;
    rq.f_max_hz = f_max;
    rq.outputs = FT_MOVING_OUT_REGIONS;
    ft_moving_continuous_plan *plan = NULL;
    ft_status st = ft_moving_continuous_plan_create(&plan, r, f, &rq);
    ft_moving_continuous_result res;
    memset(&res, 0, sizeof res);
    if (st == FT_OK) {
        st = ft_moving_continuous_execute(plan, &res);
    }
    if (!ftt_check(st == FT_OK && res.n_regions == nv * nf, "%s: region map %zu x %zu", name, nv,
                   nf)) {
        ft_moving_continuous_plan_destroy(plan);
        return;
    }
    size_t changes = 0, bad = 0, crossings = 0;
    int seen[50] = {0};
    for (size_t i = 0; i < nv; i++) {
        double V = res.regions[i * nf].speed_m_s;
        ft_moving_boundary_point bp[32];
        size_t nb = 0;
        ft_moving_continuous_boundary_at_speed(r, f, V, bp, 32, &nb);
        for (size_t j = 0; j < nf; j++) {
            const ft_moving_region_point *p = &res.regions[i * nf + j];
            if (p->region >= 0 && p->region < 50) {
                seen[p->region] = 1;
            }
            if (j + 1 == nf) {
                continue;
            }
            const ft_moving_region_point *q = &res.regions[i * nf + j + 1];
            size_t between = 0;
            for (size_t b = 0; b < nb; b++) {
                if (bp[b].f_hz > p->f_hz && bp[b].f_hz < q->f_hz) {
                    between++;
                }
            }
            int changed = p->region != q->region;
            changes += (size_t)changed;
            crossings += between;
            if ((changed && between == 0) || (!changed && between == 1)) {
                bad++;
                if (bad <= 5) {
                    printf("     %s: V = %g m/s, f %g -> %g Hz: %s -> %s with %zu boundaries "
                           "between\n", name, V, p->f_hz, q->f_hz, ft_moving_region_name(p->region),
                           ft_moving_region_name(q->region), between);
                }
            }
        }
    }
    printf("     %s regions seen:", name);
    for (int k = 0; k < 50; k++) {
        if (seen[k]) {
            printf(" %s", ft_moving_region_name(k));
        }
    }
    printf(" (%.3f s for the map)\n", res.regions_seconds);
    ftt_check(bad == 0, "%s: %zu label changes, %zu boundary crossings, %zu inconsistent", name,
              changes, crossings, bad);
    ft_moving_continuous_result_free(&res);
    ft_moving_continuous_plan_destroy(plan);
}

static void check_damping_migration(const char *name, const ft_rail *r0, double c, double V,
                                    double f_hz)
{
    ft_rail r = *r0;
    /* viscous damping h (omega + k V) acts on the ground-frame frequency with the right sign
     * at every k; a constant loss factor does not where omega + k V < 0 (docs, section 6) */
    ft_spring und = ftt_winkler(0.0, 0.0);
    und.stiffness = c;
    ft_spring dmp = und;
    dmp.damping = 1e-6 * sqrt(und.stiffness * r.mass);
    double complex ku[4], kd[4];
    size_t nu = 0, nd = 0;
    ft_moving_continuous_roots(&r, &und, V, f_hz, 1, ku, &nu);
    ft_moving_continuous_roots(&r, &dmp, V, f_hz, 0, kd, &nd);
    ft_moving_region_point pt;
    ft_moving_continuous_classify(&r, &und, V, f_hz, &pt);
    int ahead = 0, behind = 0, ok = nu == nd;
    for (size_t i = 0; i < nu && ok; i++) {
        if (cimag(ku[i]) != 0.0) {
            continue;
        }
        size_t best = 0;
        for (size_t j = 1; j < nd; j++) {
            if (cabs(kd[j] - ku[i]) < cabs(kd[best] - ku[i])) {
                best = j;
            }
        }
        if (cimag(kd[best]) < 0.0) {
            ahead++;
        } else {
            behind++;
        }
    }
    ftt_check(ok && ahead == pt.n_ahead && behind == pt.n_behind,
              "%s V = %.0f m/s f = %.0f Hz: %s; with damping %d roots go to Im k < 0 (ahead), "
              "%d to Im k > 0 (behind)", name, V, f_hz, ft_moving_region_name(pt.region), ahead,
              behind);
}

int main(void)
{
    ft_rail eb = ftt_uic60e1(FT_BEAM_EULER_BERNOULLI);
    ft_rail tm = ftt_uic60e1(FT_BEAM_TIMOSHENKO);
    ft_spring fnd = ftt_winkler(0.0, 0.0);
    ft_moving_scales sc;
    ft_moving_continuous_scales(&eb, &fnd, &sc);
    double fc = sc.omega_rad_s / (2.0 * FTT_PI);

    /* 1. region labels consistent with the boundaries */
    check_map_consistency("EB", &eb, &fnd, 2.5 * sc.speed_m_s, 6.0 * fc, 60, 200);
    check_map_consistency("Timoshenko", &tm, &fnd, 3500.0, 6000.0, 60, 300);
    ft_spring fg = fnd;
    fg.stiffness = tm.kappa * tm.G * tm.A * tm.A / (tm.second_moment * 0.25); /* V_G = 0.5 */
    ft_moving_scales sg;
    ft_moving_continuous_scales(&tm, &fg, &sg);
    check_map_consistency("Timoshenko V_G = 0.5", &tm, &fg, 4.0 * sg.speed_m_s,
                          3.0 * sg.omega_rad_s / (2.0 * FTT_PI), 80, 300);

    /* 2. ahead / behind vs limiting absorption */
    check_damping_migration("EB", &eb, fnd.stiffness, 0.0, 2.0 * fc);
    check_damping_migration("EB", &eb, fnd.stiffness, 0.5 * sc.speed_m_s, 2.0 * fc);
    check_damping_migration("EB", &eb, fnd.stiffness, 1.5 * sc.speed_m_s, 0.3 * fc);
    check_damping_migration("EB", &eb, fnd.stiffness, 2.0 * sc.speed_m_s, 4.0 * fc);
    check_damping_migration("Timoshenko", &tm, fnd.stiffness, 300.0, 1000.0);
    check_damping_migration("Timoshenko", &tm, fnd.stiffness, 1000.0, 100.0);
    check_damping_migration("Timoshenko", &tm, fnd.stiffness, 2500.0, 300.0);
    check_damping_migration("Timoshenko", &tm, fnd.stiffness, 300.0, 5300.0);
    check_damping_migration("Timoshenko", &tm, fnd.stiffness, 2500.0, 2000.0);
    check_damping_migration("Timoshenko", &tm, fnd.stiffness, 4000.0, 50.0);
    for (int i = 0; i < 4; i++) {
        /* the V_G = 0.5 case across its plane */
        const double v0[4] = {0.2, 0.6, 1.0, 1.5}, om[5] = {0.2, 0.45, 0.8, 1.5, 2.5};
        for (int j = 0; j < 5; j++) {
            check_damping_migration("Timoshenko V_G = 0.5", &tm, fg.stiffness,
                                    v0[i] * sg.speed_m_s,
                                    om[j] * sg.omega_rad_s / (2.0 * FTT_PI));
        }
    }

    /* 3. the full plan: boundaries, critical speeds, response */
    {
        ft_spring fd = ftt_winkler(0.1, 1.0e4);
        const double speeds[] = {0.0, 100.0, 400.0, 800.0, 1200.0};
        ft_moving_request rq;
        memset(&rq, 0, sizeof rq);
        rq.speeds_m_s = speeds;
        rq.n_speeds = 5;
        rq.n_freq = 31;
        rq.f_min_hz = 0.0;
        rq.f_max_hz = 600.0;
        rq.outputs = FT_MOVING_OUT_REGIONS | FT_MOVING_OUT_BOUNDARIES | FT_MOVING_OUT_CRITICAL |
                     FT_MOVING_OUT_RESPONSE;
        rq.boundary_points = 50;
        rq.force_n = 2.0e4;
        ft_moving_continuous_plan *plan = NULL;
        ft_status st = ft_moving_continuous_plan_create(&plan, &eb, &fd, &rq);
        ft_moving_continuous_result res;
        st = st == FT_OK ? ft_moving_continuous_execute(plan, &res) : st;
        ftt_check(st == FT_OK, "EB plan with all outputs: status %d", (int)st);
        if (st == FT_OK) {
            ftt_check(res.n_regions == 155 && res.n_response == 155
                          && res.regions[31].speed_m_s == 100.0 && res.regions[31].f_hz == 0.0
                          && res.regions[32].f_hz == 20.0,
                      "grid is speed-major, list speeds kept, range frequencies evenly spaced");
            int contiguous = res.n_curves > 0;
            size_t next = 0;
            double worst = 0.0;
            for (size_t c = 0; c < res.n_curves; c++) {
                const ft_moving_curve *cv = &res.curves[c];
                contiguous &= cv->curve == (int)c && cv->first == next && cv->count > 0;
                next = cv->first + cv->count;
                for (size_t i = cv->first; i < next; i++) {
                    const ft_moving_boundary_point *p = &res.boundary[i];
                    contiguous &= p->curve == (int)c;
                    double k = p->khat, s = sqrt(2.0) * p->V0, y = p->Omega + s * k;
                    double P = k * k * k * k + 1.0 - y * y, Pk = 4.0 * k * k * k - 2.0 * s * y;
                    worst = fmax(worst, fabs(P) / (k * k * k * k + 1.0 + y * y));
                    worst = fmax(worst, fabs(Pk) / (4.0 * fabs(k * k * k) + 2.0 * s * fabs(y) + 1.0));
                }
            }
            contiguous &= next == res.n_boundary;
            ftt_check(contiguous, "%zu boundary curves, %zu points, ids contiguous", res.n_curves,
                      res.n_boundary);
            ftt_check(worst <= 1e-10, "every polyline point is a double root: max residual %.3g "
                      "(tol 1e-10)", worst);
            ft_moving_critical_speed cs[4];
            size_t n = 0;
            ft_moving_continuous_critical_speeds(&eb, &fd, cs, 4, &n);
            ftt_check(res.n_critical == n && n == 1 && res.critical[0].speed_m_s == cs[0].speed_m_s,
                      "plan critical speeds = direct (%zu)", res.n_critical);
            ftt_check(res.n_cut_on == 1 && res.cut_on[0].Omega == 1.0, "plan cut-on = 1");
            double worst_r = 0.0;
            for (size_t i = 0; i < res.n_response; i += 7) {
                const ft_moving_response_point *p = &res.response[i];
                double xi0 = 0.0;
                double complex w;
                ft_moving_continuous_response(&eb, &fd, p->speed_m_s, p->f_hz, 2.0e4, &xi0, 1, &w);
                worst_r = fmax(worst_r, cabs(w - p->w_m) / cabs(w));
                worst_r = fmax(worst_r, fabs(cabs(w) - p->abs_w_under_load_m) / cabs(w));
                double ph = carg(w) * 180.0 / FTT_PI;
                worst_r = fmax(worst_r, fabs(ph - p->phase_deg) / 180.0);
            }
            ftt_check(worst_r <= 1e-15, "response map = single-point response (max rel diff %.3g)",
                      worst_r);
            const ft_moving_response_point *p0 = &res.response[0];
            ftt_check(p0->phase_deg <= 0.0 && p0->phase_deg > -90.0,
                      "static-load phase with damping is a small lag: %.3f deg", p0->phase_deg);
            ft_moving_continuous_result_free(&res);
            ftt_check(res.regions == NULL && res.n_regions == 0, "result_free clears the result");
        }
        ft_moving_continuous_plan_destroy(plan);
    }

    /* 4. request validation */
    {
        char err[256];
        ft_moving_request rq = {.n_speeds = 10, .speed_max_m_s = 100.0, .n_freq = 10,
                                .f_max_hz = 100.0};
        ft_status st = ft_moving_continuous_check_request(&eb, &fnd, &rq, err, sizeof err);
        ftt_check(st == FT_OK, "a good request passes");
        struct {
            const char *what;
            ft_moving_request rq;
            ft_rail rail;
            ft_spring fnd;
        } bad[9];
        for (int i = 0; i < 9; i++) {
            bad[i].rq = rq;
            bad[i].rail = eb;
            bad[i].fnd = fnd;
        }
        bad[0].what = "no speeds";
        bad[0].rq.n_speeds = 0;
        bad[1].what = "negative speed";
        bad[1].rq.speed_min_m_s = -1.0;
        bad[2].what = "f_max < f_min";
        bad[2].rq.f_min_hz = 200.0;
        bad[3].what = "unknown output flag";
        bad[3].rq.outputs = 64;
        bad[4].what = "response without damping";
        bad[4].rq.outputs = FT_MOVING_OUT_RESPONSE;
        bad[5].what = "one boundary point";
        bad[5].rq.boundary_points = 1;
        bad[6].what = "zero foundation stiffness";
        bad[6].fnd.stiffness = 0.0;
        bad[7].what = "Timoshenko without G";
        bad[7].rail = tm;
        bad[7].rail.G = 0.0;
        bad[8].what = "NaN force";
        bad[8].rq.force_n = NAN;
        for (int i = 0; i < 9; i++) {
            err[0] = '\0';
            st = ft_moving_continuous_check_request(&bad[i].rail, &bad[i].fnd, &bad[i].rq, err,
                                                    sizeof err);
            ft_moving_continuous_plan *plan = (ft_moving_continuous_plan *)&err;
            ft_status st2 = ft_moving_continuous_plan_create(&plan, &bad[i].rail, &bad[i].fnd,
                                                             &bad[i].rq);
            ftt_check(st == FT_ERR_INVALID && err[0] != '\0' && st2 == FT_ERR_INVALID && !plan,
                      "refused: %s: \"%s\"", bad[i].what, err);
        }
        ft_moving_continuous_plan *plan = NULL;
        ftt_check(ft_moving_continuous_plan_create(&plan, &eb, &fnd, NULL) == FT_ERR_INVALID &&
                     ft_moving_continuous_plan_create(NULL, &eb, &fnd, &rq) == FT_ERR_INVALID,
                  "NULL request / plan pointer refused");
        ft_moving_continuous_plan_destroy(NULL);
        ft_moving_continuous_result_free(NULL);
        ft_moving_region_point pt;
        ftt_check(ft_moving_continuous_classify(&eb, &fnd, -1.0, 10.0, &pt) == FT_ERR_INVALID &&
                     ft_moving_continuous_classify(&eb, &fnd, 1.0, NAN, &pt) == FT_ERR_INVALID,
                  "single-point functions refuse negative or NaN (V, f)");
        /* a default request: regions, boundaries and critical speeds */
        rq.outputs = 0;
        ft_moving_continuous_result res;
        st = ft_moving_continuous_plan_create(&plan, &eb, &fnd, &rq);
        st = st == FT_OK ? ft_moving_continuous_execute(plan, &res) : st;
        ftt_check(st == FT_OK && res.n_regions == 100 && res.n_curves >= 1 && res.n_critical == 1 &&
                     res.n_response == 0 && res.response == NULL &&
                     strcmp(ft_moving_continuous_errmsg(plan), "") == 0,
                  "default outputs: regions, boundaries, critical speeds, no response");
        if (st == FT_OK) {
            ft_moving_continuous_result_free(&res);
        }
        ft_moving_continuous_plan_destroy(plan);
    }
    return ftt_summary("test_moving_plan");
}
