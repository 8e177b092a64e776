/* Invariances of the infinite-track receptance (UIC60, standard chain; Euler-Bernoulli and
 * Timoshenko; damped and undamped; 10 Hz - 5 kHz):
 *
 * (a) the cell cut: the plan cuts the cell in the middle of the largest free gap between the
 *     fasteners and the requested points, so extra ("steering") response points move the cut.
 *     The receptances of the common points must not change. The cuts are confirmed to differ
 *     (ft_floquet_create with the same points reports them): classic 0.6 (cut at 0.45 vs 0.15),
 *     bi-periodic {0.5, 0.7} (cut in the long span vs in the short span), double-fastener
 *     0.65/0.25 (cut on either side of the load in the free gap);
 * (b) shifting load and responses together by whole periods, n = -37, -5, -1, 1, 2, 5, 37, 1000,
 *     for a load in a free gap and a load on a fastener (n P then lands on the cell boundary
 *     up to round-off: 3 x 0.6 = 1.7999999999999998);
 * (c) the origin of the cell: the same track as a custom layout with every support shifted by
 *     s = 0.17 m, load and responses shifted by s;
 * (d) the undamped receptance (waves chosen by their energy flux) is the limit of vanishing
 *     damping: every loss factor multiplied by 1e-9.
 *
 * Error scale for (a)-(c): the envelope |alpha(x_load -> x_load)| |lambda_1|^(|x_r - x_l|/P)
 * of the field at that distance (lambda_1: least attenuated Bloch wave per period P; a
 * transfer receptance itself can pass near a zero). Tolerance 1e-9: the two numbers are the
 * same exact quantity computed through different cuts / cells / position round-off (nP is
 * rounded to ~1e-13 m at n = 1000, a relative change k dx ~ 1e-12); the requested points are
 * kept >= 5 cm apart modulo the period. (d): 1e-6 of the envelope: the first-order change is
 * 1e-9 eta times the sensitivity of alpha to the loss factors (eta <= 1), ~10 away from band
 * edges and growing like 1/(relative distance to a band edge) near one (square-root
 * singularities of the undamped receptance): 1e-6 lets the grid pass within ~1e-3 of an edge,
 * while a wave chosen with the wrong energy flux is an O(1) error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtest.h"

#define NF 50
#define MAXP 16

typedef struct icase {
    const char *name;
    ft_layout layout;
    ft_support support;
    double x_load;
    double x_load_sup; /* a second load, on a fastener, for (b) */
    size_t n_resp;
    double resp[MAXP];
    size_t n_sa, n_sb;
    double sa[MAXP], sb[MAXP]; /* steering points of plans A and B */
} icase;

static double freq[NF];

/* The cut the plan will use for these points (the plan passes the load and the responses,
 * moved by the same whole periods, to the Floquet plan). */
static double cut_of(const ft_cell *cell, const double *pts, size_t n)
{
    ft_floquet *fq = NULL;
    const ft_floquet_options fo = {.f_max_hz = 5000.0, .extra_x = pts, .n_extra_x = n};
    double x = NAN;
    if (ft_floquet_create(&fq, cell, &fo) == FT_OK)
        x = ft_floquet_cut_position(fq);
    ft_floquet_destroy(fq);
    return x;
}

/* alpha for one load and the responses resp[] followed by the extras[] */
static int alpha_of(const ft_cell *cell, double xl, const double *resp, size_t nr,
                    const double *extra, size_t ne, int undamped, double complex *out)
{
    double xr[2 * MAXP] = {0};
    for (size_t j = 0; j < nr; j++)
        xr[j] = resp[j];
    for (size_t j = 0; j < ne; j++)
        xr[nr + j] = extra[j];
    double complex *a = malloc(NF * (nr + ne) * sizeof *a);
    if (!a)
        return -1;
    const int rc = rt_library(cell, &xl, 1, xr, nr + ne, freq, NF, undamped, a);
    for (int k = 0; k < NF; k++)
        for (size_t j = 0; j < nr; j++)
            out[k * nr + j] = a[k * (nr + ne) + j];
    free(a);
    return rc;
}

static double env_err(double complex got, double complex want, double complex point,
                      double lam, double dist_periods)
{
    return cabs(got - want) / (cabs(point) * pow(lam, dist_periods));
}

/* The worst env_err of got against ref over the grid and the responses of c (distances from the
 * load in periods P), reported under name against tol. */
static void report_env(const icase *c, const double complex *got, const double complex *ref,
                       const double *lam, double P, const char *name, double tol)
{
    const size_t nr = c->n_resp;
    rt_worst w;
    rt_worst_init(&w);
    for (int k = 0; k < NF; k++)
        for (size_t j = 0; j < nr; j++)
            rt_worst_update(&w, env_err(got[k * nr + j], ref[k * nr + j], ref[k * nr], lam[k],
                                        fabs(c->resp[j] - c->x_load) / P),
                            freq[k], "resp %+.3f", c->resp[j]);
    rt_worst_report(&w, name, tol);
}

static void run_case(const icase *c, ft_beam_theory theory, int undamped)
{
    const ft_rail rail = ftt_uic60(theory);
    ft_cell cell;
    if (rt_build(&cell, &rail, &c->support, NULL, &c->layout) != 0)
        return;
    const double P = cell.period;
    double lam[NF];
    if (rt_lambda1(&cell, freq, NF, undamped, lam) != 0) {
        ft_cell_free(&cell);
        return;
    }
    const size_t nr = c->n_resp;
    double complex ref[NF * MAXP], got[NF * MAXP];
    char tag[96];
    snprintf(tag, sizeof tag, "%s, %s, %s", c->name, ft_beam_theory_name(theory),
             undamped ? "undamped" : "damped");

    /* (a) cut */
    {
        double pa[2 * MAXP + 1], pb[2 * MAXP + 1];
        size_t na = 0, nb = 0;
        pa[na++] = c->x_load;
        pb[nb++] = c->x_load;
        for (size_t j = 0; j < nr; j++)
            pa[na++] = pb[nb++] = c->resp[j];
        for (size_t j = 0; j < c->n_sa; j++)
            pa[na++] = c->sa[j];
        for (size_t j = 0; j < c->n_sb; j++)
            pb[nb++] = c->sb[j];
        const double cut_a = cut_of(&cell, pa, na), cut_b = cut_of(&cell, pb, nb);
        if (!(fabs(cut_a - cut_b) > 1e-3))
            ftt_fail("%s: the steering points do not move the cut (%g, %g): test premise", tag,
                     cut_a, cut_b);
        alpha_of(&cell, c->x_load, c->resp, nr, c->sa, c->n_sa, undamped, ref);
        alpha_of(&cell, c->x_load, c->resp, nr, c->sb, c->n_sb, undamped, got);
        char name[200];
        snprintf(name, sizeof name, "(a) cut %.3f vs %.3f: %s", cut_a, cut_b, tag);
        report_env(c, got, ref, lam, P, name, 1e-9);
    }
    /* (b) whole periods */
    {
        alpha_of(&cell, c->x_load, c->resp, nr, NULL, 0, undamped, ref);
        const int ns[] = {-37, -5, -1, 1, 2, 5, 37, 1000};
        rt_worst w;
        rt_worst_init(&w);
        for (int which = 0; which < 2; which++) {
            /* the mid-gap load, then a load on a fastener (responses moved with it) */
            const double x0 = which ? c->x_load_sup : c->x_load;
            double r0[MAXP];
            for (size_t j = 0; j < nr; j++)
                r0[j] = c->resp[j] + (x0 - c->x_load);
            double complex base[NF * MAXP];
            alpha_of(&cell, x0, r0, nr, NULL, 0, undamped, base);
            for (size_t s = 0; s < sizeof ns / sizeof ns[0]; s++) {
                double rs[MAXP];
                for (size_t j = 0; j < nr; j++)
                    rs[j] = r0[j] + ns[s] * P;
                alpha_of(&cell, x0 + ns[s] * P, rs, nr, NULL, 0, undamped, got);
                for (int k = 0; k < NF; k++)
                    for (size_t j = 0; j < nr; j++)
                        rt_worst_update(&w, env_err(got[k * nr + j], base[k * nr + j], base[k * nr],
                                                    lam[k], fabs(r0[j] - x0) / P),
                                        freq[k], "load %.3f, n = %d, resp %+.3f", x0, ns[s], r0[j]);
            }
        }
        char name[200];
        snprintf(name, sizeof name, "(b) shift by n periods: %s", tag);
        rt_worst_report(&w, name, 1e-9);
    }
    /* (c) origin: the same track as a custom layout shifted by s (single-fastener layouts) */
    if (c->layout.kind == FT_LAYOUT_CLASSIC || c->layout.kind == FT_LAYOUT_BIPERIODIC) {
        const double s = 0.17;
        ft_custom_support cs[2];
        size_t n = 0;
        cs[n].x = s;
        cs[n++].support = c->support;
        if (c->layout.kind == FT_LAYOUT_BIPERIODIC) {
            cs[n].x = s + c->layout.spacings[0];
            cs[n++].support = c->support;
        }
        const ft_layout cl = {.kind = FT_LAYOUT_CUSTOM, .period = P, .n_custom = n, .custom = cs};
        ft_cell cc;
        if (rt_build(&cc, &rail, NULL, NULL, &cl) == 0) {
            double rs[MAXP];
            for (size_t j = 0; j < nr; j++)
                rs[j] = c->resp[j] + s;
            alpha_of(&cc, c->x_load + s, rs, nr, NULL, 0, undamped, got);
            char name[200];
            snprintf(name, sizeof name, "(c) origin shifted by %.2f m: %s", s, tag);
            report_env(c, got, ref, lam, P, name, 1e-9);
            ft_cell_free(&cc);
        }
    }
    /* (d) vanishing damping */
    if (undamped) {
        ft_rail r2 = rail;
        r2.loss_factor *= 1e-9;
        ft_support s2 = c->support;
        s2.pad.loss_factor *= 1e-9;
        s2.ballast.loss_factor *= 1e-9;
        s2.ballast_pitch.loss_factor *= 1e-9;
        ft_cell c2;
        if (rt_build(&c2, &r2, &s2, NULL, &c->layout) == 0) {
            alpha_of(&c2, c->x_load, c->resp, nr, NULL, 0, 0, got);
            char name[200];
            snprintf(name, sizeof name, "(d) undamped = limit of loss x 1e-9: %s, %s", c->name,
                     ft_beam_theory_name(theory));
            report_env(c, got, ref, lam, P, name, 1e-6);
            ft_cell_free(&c2);
        }
    }
    ft_cell_free(&cell);
}

int main(void)
{
    for (int k = 0; k < NF; k++)
        freq[k] = ftt_logspace(10.0, 5000.0, k, NF);
    const ft_support chain = ftt_chain();
    const ft_support df = rt_double_fastener_support();
    const icase cases[3] = {
        {.name = "classic 0.6", .layout = rt_layout(FT_LAYOUT_CLASSIC, 0.6, 0.0),
         .support = chain, .x_load = 0.3, .x_load_sup = 0.0,
         .n_resp = 5, .resp = {0.3, 0.3 + 1.8, 0.3 - 3.6, 0.3 + 6.0, 0.0 - 1.2},
         .n_sa = 1, .sa = {0.1 + 1.2},  /* nodes 0, 0.1, 0.3: cut 0.45 */
         .n_sb = 1, .sb = {0.5 - 0.6}}, /* nodes 0, 0.3, 0.5: cut 0.15 */
        /* plan A: the cut in the middle of the long span (0.85); plan B: the long span filled
         * with points, the cut moves into the short span */
        {.name = "bi-periodic {0.5, 0.7}", .layout = rt_layout(FT_LAYOUT_BIPERIODIC, 0.5, 0.7),
         .support = chain, .x_load = 0.25, .x_load_sup = 0.5,
         .n_resp = 5, .resp = {0.25, 0.25 + 2.4, 0.25 - 3.6, 0.25 + 7.2, 0.5 - 1.2},
         .n_sa = 0, .n_sb = 4, .sb = {0.65 + 1.2, 0.8, 0.95 - 2.4, 1.1}},
        /* plan A: the free gap 0.125 .. 0.525 split by the load, cut at 0.225; plan B: 0.125,
         * 0.2, 0.325, 0.525, cut at 0.425 */
        {.name = "double-fastener 0.65/0.25",
         .layout = rt_layout(FT_LAYOUT_DOUBLE_FASTENER, 0.65, 0.25), .support = df,
         .x_load = 0.325, .x_load_sup = 0.125,
         .n_resp = 5, .resp = {0.325, 0.325 + 1.3, 0.325 - 1.95, 0.325 + 5.2, 0.0 - 0.65},
         .n_sa = 0, .n_sb = 1, .sb = {0.2 + 0.65}},
    };

    for (int c = 0; c < 3; c++)
        for (int t = 0; t < 2; t++)
            for (int u = 0; u < 2; u++)
                run_case(&cases[c], t ? FT_BEAM_TIMOSHENKO : FT_BEAM_EULER_BERNOULLI, u);
    return ftt_summary("test_rec_invariance");
}
