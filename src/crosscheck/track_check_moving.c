/* Crosscheck (b) of two rails: a constant unit pair (in phase: the symmetric family; out of
 * phase: the antisymmetric family) moving at each speed over the finite two-rail track against
 * the periodic two-rail moving load (track_moving.h, ft_track_moving_pair_eval). As the
 * one-rail (b) (check_moving.c, docs/theory-time-domain.md, "Damping of (b) and (c)"), both
 * domains run on the cell with its support loss factors replaced by the viscous dampers
 * eta k / omega_ref at omega_ref = 2 pi 100 Hz (pads, bed zones, ballast pitch, USP, a crack's
 * springs), which the frequency domain takes exactly as i omega c; the rail (and a beam
 * sleeper's material) keeps its loss factor: the time domain's stiffness-proportional damper at
 * omega_ref, the periodic solver's causal hysteretic form, second order in eta in the
 * quasi-static deflection. Symmetric cells only: the periodic two-rail solver splits into the
 * families (an asymmetric cell has no rows of (b)). */
#include "crosscheck/track_xc.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/track_moving.h"

static void viscous_spring(ft_spring *d, const ft_spring *s, double w)
{
    d->damping = s->damping + s->loss_factor * s->stiffness / w;
    d->loss_factor = 0.0;
}

/* The viscous cell, its finite track and its periodic moving-load plan (both pairs). */
typedef struct tb_ctx {
    ft_track_cell visc;
    ft_track_td_plan *plan;
    ft_track_td_plan_info info;
    ft_track_moving_plan *mp;
    double V[8];
    size_t n;
    const double *kmh;
    double complex *W;          /* 2 (2 N + 1): rail 0's and rail 1's harmonics            */
    double *w;                  /* the time domain's 2 (ns + 1) deflections under the loads */
} tb_ctx;

static ft_status tb_setup(txc_ctx *c, tb_ctx *b)
{
    b->n = ft__xc_speeds(c->req, &b->kmh);
    for (size_t i = 0; i < b->n; i++)
        b->V[i] = b->kmh[i] / 3.6;
    ft_status st = ft_track_cell_copy(&b->visc, c->cell);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck: out of memory");
    ft__txc_map_springs(&b->visc, c->cell, viscous_spring, OMEGA_VISCOUS);
    ft_track_td_request rq;
    ft__txc_td_request(c, &rq);
    st = ft_track_td_plan_create(&b->plan, &b->visc, &rq);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (b): %s", ft_errmsg());
    ft_track_td_plan_info_get(b->plan, &b->info);
    const ft_track_moving_request mq = {
        .load = {.speeds_m_s = b->V, .n_speeds = b->n, .force_n = 1.0,
                 .n_harmonics = B_HARMONICS, .loss_model = FT_MOVING_LOSS_CAUSAL,
                 .rel_tol = 1e-9}};
    st = ft_track_moving_plan_create(&b->mp, &b->visc, &mq);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (b): %s", ft_errmsg());
    b->W = malloc(2 * (2 * B_HARMONICS + 1) * sizeof *b->W);
    return b->W ? FT_OK : ft__fail(FT_ERR_NOMEM, "crosscheck: out of memory");
}

static void tb_free(tb_ctx *b)
{
    ft_track_moving_plan_destroy(b->mp);
    ft_track_td_plan_destroy(b->plan);
    ft_track_cell_free(&b->visc);
    free(b->W);
    free(b->w);
}

/* Re sum_n W_n e^{i 2 pi n s / P}: the periodic solution with the load at cell coordinate s. */
static double comb(const double complex *W, size_t N, double s, double P)
{
    double complex a = 0.0;
    for (size_t h = 0; h < 2 * N + 1; h++)
        a += W[h] * cexp(2.0 * M_PI * I * ((double)h - (double)N) * s / P);
    return creal(a);
}

/* One family at speed i: the time domain's run from the run-in through the result window, each
 * rail's deflection under its load against the periodic solution, step by step over the
 * window; the row (the means of rail 0 over the window, the largest difference of both). */
static ft_status check_speed(txc_ctx *c, tb_ctx *b, int fam, size_t i)
{
    const double P = c->cell->period, dt = b->info.dt_s, V = b->V[i];
    const double w0 = b->info.window_start, w1 = b->info.window_end;
    const double run_in = ft__xc_run_in(P, V), x0 = w0 - run_in;
    if (x0 < b->info.absorbing_length)
        return ft__fail(FT_ERR_INVALID, "crosscheck (b): at %g km/h the run-in of %g m does not "
                        "fit on the track before the result window; lengthen track_length",
                        b->kmh[i], run_in);
    const size_t nh = 2 * B_HARMONICS + 1;
    ft_status st = ft_track_moving_pair_eval(b->mp, V, 0.0, 1.0, fam == 0 ? 1.0 : -1.0, b->W,
                                             b->W + nh);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (b): %s", ft_track_moving_errmsg(b->mp));
    const size_t ns = (size_t)ceil((w1 - x0) / (V * dt));
    free(b->w);
    b->w = malloc(2 * (ns + 1) * sizeof *b->w);
    if (!b->w)
        return ft__fail(FT_ERR_NOMEM, "crosscheck: out of memory");
    const ft_track_td_force_request fq = {.kind = ft__txc_load(fam), .x_force = x0,
                                          .speed_m_s = V, .force_n = 1.0, .n_steps = ns,
                                          .omega_ref = OMEGA_VISCOUS};
    st = ft_track_td_force_run(b->plan, &fq, b->w, NULL);
    if (st != FT_OK)
        return ft__fail(st, "crosscheck (b): %s", ft_track_td_errmsg(b->plan));
    double worst = 0.0, sfd = 0.0, std = 0.0;
    size_t cnt = 0;
    for (size_t k = 0; k <= ns; k++) {
        const double x = x0 + V * dt * (double)k;
        if (x < w0)
            continue;
        const double s = x - P * floor(x / P);
        for (int r = 0; r < 2; r++) {
            const double fd = comb(b->W + (size_t)r * nh, B_HARMONICS, s, P);
            worst = fmax(worst, fabs(b->w[2 * k + (size_t)r] / fd - 1.0));
            if (r == 0) {
                sfd += fd;
                std += b->w[2 * k];
            }
        }
        cnt++;
    }
    st = ft__txc_add_row(c, fam, "b", "load", 0.0, sfd / (double)cnt, std / (double)cnt, worst);
    if (st != FT_OK)
        return st;
    c->r->rows[c->r->n_rows - 1].row.speed_kmh = b->kmh[i];
    c->r->worst_b[fam] = fmax(c->r->worst_b[fam], worst);
    ft__txc_step(c);
    return FT_OK;
}

ft_status ft__txc_check_moving(txc_ctx *c)
{
    tb_ctx b;
    memset(&b, 0, sizeof b);
    ft_status st = tb_setup(c, &b);
    for (int fam = 0; st == FT_OK && fam < 2; fam++)
        for (size_t i = 0; st == FT_OK && i < b.n; i++)
            st = check_speed(c, &b, fam, i);
    tb_free(&b);
    if (st == FT_OK)
        c->r->moving = 1;
    return st;
}
