/* The two-rail receptances of the infinite track against an independent LONG FINITE MODEL
 * (trfm.c: both rails and every sleeper as exact Euler-Bernoulli beam elements, written in the
 * test folder; issue 14, third check), and reciprocity.
 *
 * The finite model holds 2M + 1 = 401 sleepers (0.6 m: 240 m of track) with free rail ends at
 * mid-span beyond the last sleepers. It differs from the infinite track only by the waves
 * reflected at the free ends: a wave leaving the load comes back with the attenuation of the
 * round trip, exp(-2 beta D), beta the decay per metre of the least attenuated Bloch wave (from
 * ft_track_floquet_solve) and D >= 115 m the distance from the loads and responses to the
 * nearer end. The rails carry a loss factor 0.2 in these cases, so that exp(-2 beta D) is below
 * 1e-8 at every frequency of 20 Hz - 2 kHz (checked and printed per frequency: a frequency
 * where it is not is skipped, and at most 10 % may be); then the two models must agree to 1e-6
 * of the point receptance (the tolerance; the remaining difference is the reflection,
 * 1e-8, and the round-off of a 15,000-dof banded solve). One case with the standard rail loss
 * factor 0.02 on 801 sleepers is compared at the frequencies where its reflection is below
 * 1e-8 (the low-frequency and high-frequency ends of the range; printed).
 * Cases: classic track on beam sleepers (the family split), V-shaped sleepers at 10 degrees
 * (the general eight-wave solver), defects that break the symmetry (a hinge crack off the
 * centre, a missing fastening, a voided sleeper end, a missing sleeper, a fractured one),
 * rigid double-fastener sleepers (pitch), an under-sleeper pad on a two-zone bed, sleepers laid
 * 0.2 m off the track's centre line (asymmetric seats: the general solver). Loads on one
 * rail and wheelsets in and out of phase; responses on both rails near and far; the sleeper's
 * seat and centre deflections and bending moments.
 * The loads are kept 5 cm or more from every fastener: a load is a node of the model, and a
 * rail span of a few millimetres beside it costs (P / span)^3 eps of accuracy in both models.
 * Reciprocity: a load on rail 0 at x1 seen on rail 1 at x2 equals a load on rail 1 at x2 seen
 * on rail 0 at x1 (asymmetric tracks, the library alone: two routes through the waves decaying
 * to either side; 1e-9 as the one-rail reciprocity check, tests/receptance: a few 1e-13 per
 * solve and per cell of wave propagation, the two-rail eigen-solution (1e-12), amplified near
 * the poles of the regular cell's condensation, which the closure does not avoid by a second
 * cut). */
#include "trfm.h"
#include "trt.h"

#define NFQ 12
#define MAXS 1700

static ft_rail rail_eb(double eta)
{
    ft_rail r = ftt_uic60(FT_BEAM_EULER_BERNOULLI);
    r.loss_factor = eta;
    return r;
}

typedef struct fcase {
    const char *name;
    ft_layout layout;
    ft_sleeper sleeper;
    double rail_eta;
    int n_half;                  /* sleepers each side of sleeper 0                         */
    size_t n_def;
    ft_track_defect def[6];
    int check_all;               /* every frequency must qualify                            */
    double offset;               /* the track centre line from the sleepers' centres, m     */
} fcase;

/* The finite model's sleepers: the layout repeated, the defects applied (own code). */
static size_t fm_sleepers(const fcase *c, fm2_sleeper *out)
{
    const double g = TRT_GAUGE;
    const ft_spring pad = trt_pad().pad;
    size_t n = 0;
    for (int j = -c->n_half; j <= c->n_half; j++) {
        fm2_sleeper s;
        memset(&s, 0, sizeof s);
        s.body = c->sleeper;
        s.n_f = 1;
        s.pad[0] = s.pad[1] = pad;
        double xc = 0.6 * j, a = 0.0;
        if (c->layout.kind == FT_LAYOUT_VSHAPED)
            a = (j % 2 == 0 ? 1.0 : -1.0) * c->layout.angle_deg * FTT_PI / 180.0;
        if (c->layout.kind == FT_LAYOUT_DOUBLE_FASTENER) {
            xc = c->layout.spacing * j;
            s.n_f = 2;
            s.gap = c->layout.fastener_gap;
            /* ballast pitch: the bed as springs under the fasteners, K_b gap^2 / 4 */
            double kb = 0.0, cb = 0.0;
            for (size_t z = 0; z < s.body.n_bed; z++) {
                kb += s.body.bed[z].modulus.stiffness * (s.body.bed[z].to - s.body.bed[z].from);
                cb += s.body.bed[z].modulus.damping * (s.body.bed[z].to - s.body.bed[z].from);
            }
            s.body.ballast_pitch = (ft_spring){kb * s.gap * s.gap / 4.0,
                                               s.body.bed[0].modulus.loss_factor,
                                               cb * s.gap * s.gap / 4.0};
        }
        for (int r = 0; r < 2; r++) {
            s.x_seat[r] = xc + (r ? 0.5 : -0.5) * g * tan(a);
            s.y_seat[r] = c->offset + (r ? 0.5 : -0.5) * g / cos(a);
        }
        if (s.body.roll_inertia == 0.0)
            s.body.roll_inertia = s.body.mass * s.body.length * s.body.length / 12.0;
        int missing = 0;
        for (size_t d = 0; d < c->n_def; d++) {
            const ft_track_defect *df = &c->def[d];
            if (df->sleeper != j)
                continue;
            if (df->seat >= 0 && df->kind == FT_DEFECT_MISSING) {
                s.pad[df->seat].stiffness = 0.0;
            } else if (df->seat >= 0 && df->kind == FT_DEFECT_HANGING) {
                /* the bed under the seat's half of the sleeper is gone */
                for (size_t z = 0; z < s.body.n_bed; z++) {
                    if (s.y_seat[df->seat] < 0.0)
                        s.body.bed[z].from = fmax(s.body.bed[z].from, 0.0);
                    else
                        s.body.bed[z].to = fmin(s.body.bed[z].to, 0.0);
                }
            } else if (df->kind == FT_DEFECT_MISSING) {
                missing = 1;
            } else if (df->kind == FT_DEFECT_HANGING) {
                s.body.hanging = 1;
            } else if (df->crack.present) {
                s.body.crack = df->crack;
            } else {
                const double f = df->stiffness_factor;
                for (int r = 0; r < 2; r++) {
                    s.pad[r].stiffness *= f;
                    s.pad[r].damping *= f;
                }
                for (size_t z = 0; z < s.body.n_bed; z++) {
                    s.body.bed[z].modulus.stiffness *= f;
                    s.body.bed[z].modulus.damping *= f;
                }
                s.body.usp.stiffness *= f;
                s.body.ballast_pitch.stiffness *= f;
                s.body.ballast_pitch.damping *= f;
            }
        }
        if (!missing && n < MAXS)
            out[n++] = s;
    }
    return n;
}

/* 1 where the round trip to the nearer free end attenuates by 1e-8 or more. */
static int qualifies(ft_track_floquet *fq, double omega, double period, double D, double *att)
{
    ft_track_wave w[FT_TRACK_WAVES];
    if (ft_track_floquet_solve(fq, omega, 0, w) != FT_OK)
        return 0;
    double beta = INFINITY;
    for (int k = 0; k < FT_TRACK_WAVES; k++)
        beta = fmin(beta, -creal(w[k].mu) / period);
    *att = exp(-2.0 * beta * D);
    return *att <= 1e-8;
}

static void run_case(const fcase *c)
{
    static fm2_sleeper sl[MAXS];
    const ft_rail rail = rail_eb(c->rail_eta);
    const ft_support pad = trt_pad();
    ft_track tk = {.gauge = TRT_GAUGE, .offset = c->offset};
    tk.sleeper = c->sleeper;
    const ft_track_cell cell = trt_cell(&rail, &pad, &c->layout, &tk);
    const size_t nsl = fm_sleepers(c, sl);
    const double step = c->layout.kind == FT_LAYOUT_DOUBLE_FASTENER ? c->layout.spacing : 0.6;
    const fm2_model m = {rail, -(c->n_half + 0.5) * step, (c->n_half + 0.5) * step, nsl, sl};
    const ft_track_load loads[4] = {{FT_LOAD_RAIL0, 0.0}, {FT_LOAD_RAIL1, 1.2 + 0.3 * (c->layout.kind == FT_LAYOUT_DOUBLE_FASTENER)},
                                    {FT_LOAD_IN_PHASE, -1.8 + 0.23}, {FT_LOAD_OUT_OF_PHASE, 0.3}};
    const fm2_load fl[4] = {{0, loads[0].x}, {1, loads[1].x}, {2, loads[2].x}, {3, loads[3].x}};
    const double off[] = {0.0, 0.45, -1.8, 6.6, -9.15};
    enum { NOFF = sizeof off / sizeof off[0], NL = 4 };
    /* the sleeper whose responses are compared: sleeper 0 of the library, its index in sl */
    size_t s0 = 0;
    while (s0 < nsl && fabs(0.5 * (sl[s0].x_seat[0] + sl[s0].x_seat[1])) > 1e-9)
        s0++;
    const long lib_s0 = 0;
    double worst = 0.0, worst_sl = 0.0;
    int n_ok = 0, n_skip = 0;
    ft_track_floquet *fq = NULL;
    const ft_track_floquet_options fo = {.f_max_hz = 2000.0};
    char err[256] = "";
    if (ft_track_floquet_create(&fq, &cell, &fo, err, sizeof err) != FT_OK) {
        ftt_fail("%s: %s", c->name, err);
        return;
    }
    for (int l = 0; l < NL; l++) {
        ft_track_point pts[2 * NOFF];
        for (int j = 0; j < NOFF; j++)
            for (int r = 0; r < 2; r++)
                pts[2 * j + r] = (ft_track_point){r, loads[l].x + off[j]};
        ft_track_receptance_plan *p = NULL;
        if (ft_track_receptance_plan_create(&p, &cell, c->def, c->n_def, &loads[l], 1, pts,
                                            2 * NOFF, &lib_s0, 1, 2000.0, err, sizeof err) != FT_OK) {
            ftt_fail("%s: plan: %s", c->name, err);
            continue;
        }
        /* FT_TEST_LIGHT (sanitizer builds): 4 of the frequencies, the same span */
        const int nfq = ftt_light() ? 4 : NFQ;
        for (int i = 0; i < nfq; i++) {
            const double f = ftt_logspace(20.0, 2000.0, i, nfq), w = 2.0 * FTT_PI * f;
            double att = INFINITY;
            if (!qualifies(fq, w, cell.period, 0.5 * (m.x_right - m.x_left) - 12.0, &att)) {
                if (l == 0)
                    printf("     %s: %7.1f Hz skipped (end reflection %.1e)\n", c->name, f, att);
                n_skip += l == 0;
                continue;
            }
            n_ok += l == 0;
            double complex a[2 * NOFF], fmw[2 * NOFF], sv[FT_SLEEPER_N_RESPONSES], fs[6];
            if (ft_track_receptance_eval(p, w, 0, a, sv) != FT_OK
                || fm2_solve(&m, w, &fl[l], 1, pts, 2 * NOFF, fmw, s0, fs) != 0) {
                ftt_fail("%s: solve at %g Hz: %s", c->name, f, ft_track_receptance_errmsg(p));
                worst = INFINITY;
                continue;
            }
            const double scale = fmax(cabs(fmw[0]), cabs(fmw[1]));
            double wf = 0.0;
            for (int j = 0; j < 2 * NOFF; j++)
                wf = fmax(wf, cabs(a[j] - fmw[j]) / scale);
            if (getenv("TRFM_VERBOSE"))
                printf("     %s: load %d %7.1f Hz: %.3e (reflection %.1e)\n", c->name, l, f, wf, att);
            worst = fmax(worst, wf);
            const double complex lib[6] = {sv[FT_SLEEPER_W_SEAT0], sv[FT_SLEEPER_W_SEAT1],
                                           sv[FT_SLEEPER_W_CENTRE], sv[FT_SLEEPER_M_SEAT0],
                                           sv[FT_SLEEPER_M_SEAT1], sv[FT_SLEEPER_M_CENTRE]};
            double ws = 0.0, ms = 0.0;
            for (int k = 0; k < 3; k++) {
                ws = fmax(ws, cabs(fs[k]));
                ms = fmax(ms, cabs(fs[3 + k]));
            }
            for (int k = 0; k < 6; k++)
                if (c->sleeper.model == FT_SLEEPER_BEAM || k < 3)
                    worst_sl = fmax(worst_sl, cabs(lib[k] - fs[k]) / (k < 3 ? ws : ms));
        }
        ft_track_receptance_plan_destroy(p);
    }
    ft_track_floquet_destroy(fq);
    char name[96], d[96];
    snprintf(d, sizeof d, "%d of %d frequencies, rel. to point", n_ok, n_ok + n_skip);
    snprintf(name, sizeof name, "%s: rails = finite model", c->name);
    ftt_within(name, worst, 1e-6, d);
    snprintf(name, sizeof name, "%s: sleeper 0 = finite model", c->name);
    ftt_within(name, worst_sl, 1e-6, "seat/centre w and M");
    if (c->check_all)
        ftt_require(c->name, n_skip * 10 <= n_ok + n_skip, "at most 10 % of frequencies skipped");
    ft_track_cell cc = cell;
    ft_track_cell_free(&cc);
}

/* alpha(rail 0 at x1 -> rail 1 at x2) = alpha(rail 1 at x2 -> rail 0 at x1) */
static void reciprocity(const fcase *c)
{
    const ft_rail rail = rail_eb(0.02);
    const ft_support pad = trt_pad();
    ft_track tk = {.gauge = TRT_GAUGE};
    tk.sleeper = c->sleeper;
    ft_track_cell cell = trt_cell(&rail, &pad, &c->layout, &tk);
    const double x1[] = {0.0, 0.21, -0.7}, x2[] = {0.95, -2.4, 7.3};
    double worst = 0.0;
    for (int k = 0; k < 3; k++) {
        const ft_track_load la = {FT_LOAD_RAIL0, x1[k]}, lb = {FT_LOAD_RAIL1, x2[k]};
        const ft_track_point pa = {1, x2[k]}, pb = {0, x1[k]};
        ft_track_receptance_plan *p1 = NULL, *p2 = NULL;
        char err[256] = "";
        if (ft_track_receptance_plan_create(&p1, &cell, c->def, c->n_def, &la, 1, &pa, 1, NULL,
                                            0, 3000.0, err, sizeof err) != FT_OK
            || ft_track_receptance_plan_create(&p2, &cell, c->def, c->n_def, &lb, 1, &pb, 1, NULL,
                                               0, 3000.0, err, sizeof err) != FT_OK) {
            ftt_fail("%s: plans: %s", c->name, err);
            worst = INFINITY;
        }
        for (int i = 0; p1 && p2 && i < 40; i++) {
            const double w = 2.0 * FTT_PI * ftt_logspace(10.0, 3000.0, i, 40);
            double complex a, b;
            if (ft_track_receptance_eval(p1, w, 0, &a, NULL) != FT_OK
                || ft_track_receptance_eval(p2, w, 0, &b, NULL) != FT_OK) {
                worst = INFINITY;
                break;
            }
            if (getenv("TRFM_VERBOSE") && cabs(a - b) / cabs(a) > 1e-11)
                printf("     reciprocity %s: pair %d at %.1f Hz: %.3e\n", c->name, k,
                       w / (2.0 * FTT_PI), cabs(a - b) / cabs(a));
            worst = fmax(worst, cabs(a - b) / cabs(a));
        }
        ft_track_receptance_plan_destroy(p1);
        ft_track_receptance_plan_destroy(p2);
    }
    char name[96];
    snprintf(name, sizeof name, "%s: cross receptances reciprocal", c->name);
    ftt_within(name, worst, 1e-9, "10 Hz - 3 kHz");
    ft_track_cell_free(&cell);
}

int main(void)
{
    const ft_sleeper beam = trt_beam(FT_BEAM_EULER_BERNOULLI);
    ft_support half = FTT_CHAIN;
    half.sleeper_mass = 200.0;
    half.sleeper_pitch_inertia = 4.0;
    const ft_sleeper rigid = trt_rigid(&half);
    ft_sleeper usp = beam;
    /* seed 003: bedding modulus 0.1 N/mm^3 under the centre, 0.2 under the ends, an
     * under-sleeper pad of 0.15 N/mm^3, times a 0.3 m wide sleeper */
    usp.n_bed = 3;
    usp.bed[0] = (ft_bed_zone){-1.3, -0.5, {6e7, 1.0, 0.0}};
    usp.bed[1] = (ft_bed_zone){-0.5, 0.5, {3e7, 1.0, 0.0}};
    usp.bed[2] = (ft_bed_zone){0.5, 1.3, {6e7, 1.0, 0.0}};
    usp.has_usp = 1;
    usp.usp = (ft_spring){4.5e7, 0.1, 0.0};
    const ft_crack hinge = {.present = 1, .position = 0.4, .rotational = {0.0, 0.0, 0.0}};
    const ft_layout classic = {.kind = FT_LAYOUT_CLASSIC, .spacing = 0.6};
    const fcase cases[] = {
        {"classic, beam sleepers", classic, beam, 0.2, 200, 0, {{0}}, 1, 0.0},
        {"v-shaped 10 deg, beam sleepers", {.kind = FT_LAYOUT_VSHAPED, .spacing = 0.6,
                                            .angle_deg = 10.0}, beam, 0.2, 200, 0, {{0}}, 1, 0.0},
        {"classic, asymmetric defects", classic, beam, 0.2, 200, 5,
         {{.sleeper = 0, .seat = -1, .kind = FT_DEFECT_FRACTURED, .crack = hinge},
          {.sleeper = 2, .seat = 1, .kind = FT_DEFECT_MISSING},
          {.sleeper = -3, .seat = 0, .kind = FT_DEFECT_HANGING},
          {.sleeper = 4, .seat = -1, .kind = FT_DEFECT_MISSING},
          {.sleeper = -1, .seat = -1, .kind = FT_DEFECT_FRACTURED, .stiffness_factor = 0.5}}, 1, 0.0},
        {"double-fastener, rigid sleepers", {.kind = FT_LAYOUT_DOUBLE_FASTENER, .spacing = 0.65,
                                             .fastener_gap = 0.25}, rigid, 0.2, 200, 0, {{0}}, 1, 0.0},
        {"usp on a two-zone bed", classic, usp, 0.2, 200, 0, {{0}}, 1, 0.0},
        {"sleepers 0.2 m off the centre line", classic, beam, 0.2, 200, 0, {{0}}, 1, 0.2},
        {"classic, rail loss 0.02", classic, beam, 0.02, 400, 0, {{0}}, 0, 0.0},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        run_case(&cases[k]);
    reciprocity(&cases[1]);
    reciprocity(&cases[2]);
    return ftt_summary("test_tr_finite");
}
