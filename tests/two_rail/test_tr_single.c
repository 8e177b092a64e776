/* The two-rail track against the one-rail model it must contain (issue 14, first check).
 *
 * A symmetric two-rail track on rigid sleepers splits exactly into two families
 * (docs/theory-two-rail.md, "The symmetry split"):
 *  - in phase (w0 = w1), each rail carries the half-sleeper: mass M/2 on half the bed, pitch
 *    inertia and stiffness halved: the one-rail chain the sleeper was made from;
 *  - out of phase (w0 = -w1), the sleeper rolls: w at a seat is (g/2) phi, so each rail carries
 *    the roll inertia and roll stiffness mapped to it, m_a = 2 J / g^2, k_a = 2 K_roll / g^2
 *    (closed form; J = M l^2 / 12, K_roll = K_b l^2 / 12 for the uniform bar on its uniform bed).
 * Both are one-rail chains, so the one-rail solver (src/floquet) is the reference: bands
 * (every wave of the family, every frequency, damped and undamped), band edges, receptances
 * (point and transfer, in the loaded cell and far away on both sides, with and without
 * defects). The tolerance 1e-10 is the issue's: two exact solutions of one problem by two codes
 * differ by round-off amplified near the poles of the condensed cells (the one-rail solver
 * switches to a second cut there; both codes do, at different cuts). A load on one rail is
 * half in-phase plus half out-of-phase: w0 = (a_s + a_a)/2, w1 = (a_s - a_a)/2, to round-off.
 */
#include "trt.h"

#define NF 400

static const ft_rail uic60 = FTT_UIC60;


static double freq(int i) { return ftt_logspace(5.0, 5000.0, i, NF); }

/* mu of the one-rail cell and of one family of the two-rail cell, NF frequencies. */
static double compare_mu(const ft_cell *one, const ft_track_cell *two, int family, int undamped)
{
    ft_floquet *fq = NULL;
    ft_track_floquet *tq = NULL;
    const ft_floquet_options o = {.f_max_hz = 5000.0};
    const ft_track_floquet_options to = {.f_max_hz = 5000.0};
    char err[256] = "";
    if (ft_floquet_create(&fq, one, &o) != FT_OK
        || ft_track_floquet_create(&tq, two, &to, err, sizeof err) != FT_OK
        || !ft_track_floquet_split(tq)) {
        ftt_fail("floquet create: %s / %s", ft_floquet_errmsg(fq), err);
        ft_floquet_destroy(fq);
        ft_track_floquet_destroy(tq);
        return INFINITY;
    }
    double worst = 0.0;
    const size_t nw = ft_floquet_wave_count(fq);
    for (int i = 0; i < NF; i++) {
        const double w = 2.0 * M_PI * freq(i);
        ft_bloch_wave a[2];
        ft_track_wave b[FT_TRACK_WAVES];
        if (ft_floquet_solve(fq, w, undamped, a) != FT_OK
            || ft_track_floquet_solve(tq, w, undamped, b) != FT_OK) {
            worst = INFINITY;
            continue;
        }
        /* the waves as a set: a complex pair of equal attenuation has no order */
        const ft_track_wave *t = &b[2 * family];
        const int swap = nw == 2 && trt_rel(t[0].mu, a[1].mu, 1.0) + trt_rel(t[1].mu, a[0].mu, 1.0)
                                        < trt_rel(t[0].mu, a[0].mu, 1.0) + trt_rel(t[1].mu, a[1].mu, 1.0);
        for (size_t k = 0; k < nw; k++) {
            const ft_track_wave *tk = &t[swap ? 1 - k : k];
            const double e = trt_rel(tk->mu, a[k].mu, 1.0);
            if (!(e <= worst))
                worst = e;
            ftt_expect(tk->propagating == a[k].propagating && (int)tk->family == family + 1,
                       "%.1f Hz wave %zu: propagating %d/%d, family %d", freq(i), k,
                       tk->propagating, a[k].propagating, (int)tk->family);
        }
    }
    ft_floquet_destroy(fq);
    ft_track_floquet_destroy(tq);
    return worst;
}

/* The band edges of one family against the one-rail bands. */
static double compare_edges(const ft_cell *one, const ft_track_cell *two, int family)
{
    /* the default scan (4000 points, a step of 0.75 Hz): both solvers find every band by
     * their counts (issue 16 item 1), the five-support custom cell's stopping band of 0.69 Hz
     * at 88 Hz among them, below the step */
    const ft_bands_request rq = {.f_min = 10.0, .f_max = 3000.0, .f_step = 10.0};
    ft_bands_plan *bp = NULL;
    ft_track_bands_plan *tp = NULL;
    ft_bands_result br;
    ft_track_bands_result tr;
    if (ft_bands_plan_create(&bp, one, &rq) != FT_OK || ft_bands_execute(bp, &br) != FT_OK) {
        ftt_fail("one-rail bands: %s", ft_bands_errmsg(bp));
        ft_bands_plan_destroy(bp);
        return INFINITY;
    }
    char err[256] = "";
    if (ft_track_bands_plan_create(&tp, two, &rq, err, sizeof err) != FT_OK
        || ft_track_bands_execute(tp, &tr) != FT_OK) {
        ftt_fail("two-rail bands: %s %s", err, ft_track_bands_errmsg(tp));
        ft_bands_plan_destroy(bp);
        ft_bands_result_free(&br);
        ft_track_bands_plan_destroy(tp);
        return INFINITY;
    }
    double worst = 0.0;
    const size_t s = (size_t)family + 1;
    if (tr.n_bands[s] != br.n_bands) {
        ftt_fail("family %d: %zu bands, one-rail %zu", family, tr.n_bands[s], br.n_bands);
        worst = INFINITY;
    }
    for (size_t i = 0; i < br.n_bands && i < tr.n_bands[s]; i++) {
        const ft_band *a = &br.bands[i], *b = &tr.bands[s][i];
        worst = fmax(worst, fabs(a->f_lo_hz - b->f_lo_hz) / a->f_lo_hz);
        worst = fmax(worst, fabs(a->f_hi_hz - b->f_hi_hz) / a->f_hi_hz);
        if (a->kind != b->kind)
            worst = INFINITY;
    }
    ft_bands_result_free(&br);
    ft_track_bands_result_free(&tr);
    ft_bands_plan_destroy(bp);
    ft_track_bands_plan_destroy(tp);
    return worst;
}

typedef struct rcase {
    const char *name;
    ft_layout layout;
    ft_support half;
    int anti;                  /* the antisymmetric family is a one-rail chain too */
} rcase;

/* Receptances: loads at x_load[i] (absolute), responses at the offsets; the in-phase wheelset
 * against the one-rail half-sleeper track, out-of-phase against the roll mapping, a rail-0
 * load against both. defects apply to both models. */
static void compare_receptance(const rcase *c, const ft_cell *one, const ft_cell *one_a,
                               const ft_track_cell *two, const ft_defect *def, size_t n_def)
{
    const double xl[] = {0.0, 0.3, 0.13, 1.9};
    const double off[] = {0.0, 0.17, -0.6, 1.8, -3.05, 9.0, -12.3};
    enum { NL = sizeof xl / sizeof xl[0], NO = sizeof off / sizeof off[0] };
    double worst[4] = {0.0, 0.0, 0.0, 0.0};
    ft_track_defect td[8];
    for (size_t d = 0; d < n_def; d++)
        td[d] = (ft_track_defect){.sleeper = def[d].sleeper, .seat = -1, .kind = def[d].kind,
                                  .stiffness_factor = def[d].stiffness_factor};
    for (int l = 0; l < NL; l++) {
        double xr[NO];
        ft_track_point pts[2 * NO];
        for (int j = 0; j < NO; j++) {
            xr[j] = xl[l] + off[j];
            pts[2 * j] = (ft_track_point){0, xr[j]};
            pts[2 * j + 1] = (ft_track_point){1, xr[j]};
        }
        const ft_track_load loads[3] = {{FT_LOAD_IN_PHASE, xl[l]}, {FT_LOAD_OUT_OF_PHASE, xl[l]},
                                        {FT_LOAD_RAIL0, xl[l]}};
        ft_receptance_plan *ps = NULL, *pa = NULL;
        ft_track_receptance_plan *pt = NULL;
        char err[256] = "";
        ft_status st = ft_receptance_plan_create_defects(&ps, one, def, n_def, &xl[l], 1, xr, NO, 5000.0);
        if (st == FT_OK && c->anti)
            st = ft_receptance_plan_create_defects(&pa, one_a, def, n_def, &xl[l], 1, xr, NO, 5000.0);
        if (st == FT_OK)
            st = ft_track_receptance_plan_create(&pt, two, td, n_def, loads, 3, pts, 2 * NO, NULL,
                                                 0, 5000.0, err, sizeof err);
        if (st != FT_OK) {
            ftt_fail("%s: plans: %s | %s", c->name, ft_receptance_errmsg(ps), err);
            worst[0] = INFINITY;
        }
        for (int i = 0; st == FT_OK && i < NF; i += 3) {
            const double w = 2.0 * M_PI * freq(i);
            double complex as[NO], aa[NO], at[3 * 2 * NO];
            st = ft_receptance_eval(ps, w, 0, as);
            if (st == FT_OK && c->anti)
                st = ft_receptance_eval(pa, w, 0, aa);
            if (st == FT_OK)
                st = ft_track_receptance_eval(pt, w, 0, at, NULL);
            if (st != FT_OK) {
                ftt_fail("%s: eval at %g Hz: %s", c->name, freq(i), ft_track_receptance_errmsg(pt));
                worst[0] = INFINITY;
                break;
            }
            /* errors relative to the point receptance: far responses are tiny */
            const double scale = cabs(as[0]);
            for (int j = 0; j < NO; j++) {
                const double complex *in = at, *out = at + 2 * NO, *r0 = at + 4 * NO;
                worst[0] = fmax(worst[0], cabs(in[2 * j] - as[j]) / scale);
                worst[0] = fmax(worst[0], cabs(in[2 * j + 1] - as[j]) / scale);
                if (c->anti) {
                    worst[1] = fmax(worst[1], cabs(out[2 * j] - aa[j]) / cabs(aa[0]));
                    worst[1] = fmax(worst[1], cabs(out[2 * j + 1] + aa[j]) / cabs(aa[0]));
                }
                worst[2] = fmax(worst[2], cabs(r0[2 * j] - 0.5 * (in[2 * j] + out[2 * j])) / scale);
                worst[3] = fmax(worst[3], cabs(r0[2 * j + 1] - 0.5 * (in[2 * j] - out[2 * j])) / scale);
            }
        }
        ft_receptance_plan_destroy(ps);
        ft_receptance_plan_destroy(pa);
        ft_track_receptance_plan_destroy(pt);
    }
    char name[96];
    snprintf(name, sizeof name, "%s%s: in phase = one rail, half-sleeper", c->name,
             n_def ? " + defects" : "");
    ftt_within(name, worst[0], 1e-10, "rel. to point receptance");
    if (c->anti) {
        snprintf(name, sizeof name, "%s%s: out of phase = one rail, roll mapped", c->name,
                 n_def ? " + defects" : "");
        ftt_within(name, worst[1], 1e-10, "rel. to point receptance");
    }
    snprintf(name, sizeof name, "%s%s: rail-0 load = (s + a) / 2, cross (s - a) / 2", c->name,
             n_def ? " + defects" : "");
    ftt_within(name, fmax(worst[2], worst[3]), 1e-12, "round-off of a sum");
}

int main(void)
{
    ft_support df = FTT_CHAIN;
    df.sleeper_mass = 200.0;
    df.sleeper_pitch_inertia = 4.0;
    enum { NC = 5 };
    ft_custom_support cs[NC];
    const double cx[NC] = {0.0, 0.55, 1.25, 1.8, 2.5};
    for (int i = 0; i < NC; i++) {
        cs[i].x = cx[i];
        cs[i].support = ftt_chain();
        if (i == 2)
            cs[i].support.pad.stiffness = 60e6;
    }
    const rcase cases[] = {
        {"classic", {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6}, FTT_CHAIN, 1},
        {"bi-periodic", {.kind = FT_LAYOUT_BIPERIODIC, .spacings = {0.5, 0.7}}, FTT_CHAIN, 1},
        {"double-fastener", {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65,
                             .fastener_gap = 0.25}, df, 0},
        {"custom", {.kind = FT_LAYOUT_CUSTOM, .period = 3.0, .n_custom = NC, .custom = cs},
         FTT_CHAIN, 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const rcase *c = &cases[k];
        const ft_cell one = ftt_cell_or_exit(&uic60, &c->half, NULL, &c->layout);
        ft_track tk = {.gauge = TRT_GAUGE};
        tk.sleeper = trt_rigid(&c->half);
        const ft_support anti = trt_anti_half(&c->half, &tk.sleeper, TRT_GAUGE);
        /* the custom layout: the two-rail pads come from the custom supports */
        ft_custom_support ca[NC], cp[NC];
        ft_layout la = c->layout, lp = c->layout;
        if (c->layout.kind == FT_LAYOUT_CUSTOM) {
            for (int i = 0; i < NC; i++) {
                ca[i] = cs[i];
                ca[i].support = trt_anti_half(&cs[i].support, &tk.sleeper, TRT_GAUGE);
                cp[i] = cs[i];
                cp[i].support = trt_pad();
                cp[i].support.pad = cs[i].support.pad;
            }
            la.custom = ca;
            lp.custom = cp;
        }
        const ft_cell one_a = ftt_cell_or_exit(&uic60, &anti, NULL, &la);
        const ft_support pad = trt_pad();
        const ft_track_cell two = trt_cell(&uic60, &pad, &lp, &tk);
        ftt_require(c->name, ft_track_cell_symmetric(&two), "symmetric cell");
        char name[96];
        for (int und = 0; und < 2; und++) {
            snprintf(name, sizeof name, "%s: symmetric family mu = one rail%s", c->name,
                     und ? " (undamped)" : "");
            ftt_within(name, compare_mu(&one, &two, 0, und), 1e-10, "5 Hz - 5 kHz");
            if (c->anti) {
                snprintf(name, sizeof name, "%s: antisymmetric family mu = roll mapped%s",
                         c->name, und ? " (undamped)" : "");
                ftt_within(name, compare_mu(&one_a, &two, 1, und), 1e-10, "5 Hz - 5 kHz");
            }
        }
        snprintf(name, sizeof name, "%s: symmetric band edges = one rail", c->name);
        ftt_within(name, compare_edges(&one, &two, 0), 1e-12, "relative");
        if (c->anti) {
            snprintf(name, sizeof name, "%s: antisymmetric band edges = roll mapped", c->name);
            ftt_within(name, compare_edges(&one_a, &two, 1), 1e-12, "relative");
        }
        compare_receptance(c, &one, &one_a, &two, NULL, 0);
        if (c->layout.kind == FT_LAYOUT_CLASSIC) {
            const ft_defect def[3] = {{.sleeper = 0, .kind = FT_DEFECT_HANGING, .gap = 1e-3},
                                      {.sleeper = 3, .kind = FT_DEFECT_FRACTURED,
                                       .stiffness_factor = 0.3},
                                      {.sleeper = 7, .kind = FT_DEFECT_MISSING}};
            compare_receptance(c, &one, &one_a, &two, def, 3);
        }
        ft_cell one_c = one, one_ac = one_a;
        ft_cell_free(&one_c);
        ft_cell_free(&one_ac);
        ft_track_cell two_c = two;
        ft_track_cell_free(&two_c);
    }
    return ftt_summary("test_tr_single");
}
