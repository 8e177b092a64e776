/* The periodic-track moving load: the request, the plan, execute (docs/theory-moving-periodic.md).
 * A moving (oscillating) load on the periodically supported rail of an ft_cell: harmonic
 * amplitudes of the load-point displacement by an exact wavenumber integral, with the support
 * reactions solved through the Bloch-periodic lattice sums of the free rail. */
#include "moving/periodic_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/floquet.h"
#include "model/model_internal.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/util.h"

ft_status ft__mp_fail(ft_moving_periodic_plan *pl, ft_status st, const char *msg)
{
    if (pl)
        snprintf(pl->errmsg, sizeof pl->errmsg, "%s", msg);
    return ft__fail(st, "%s", msg); /* and the thread's channel */
}

/* the message into err and into the thread's channel (util/error.h) */
#define MP_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

/* 0.9 of the rail's lowest wave speed: the shear wave sqrt(kGA / m), the bar wave sqrt(EA / m). */
static double mp_speed_limit(const ft_rail *r)
{
    ft__rail_props rp;
    ft__rail_props_get(r, &rp);
    double v = INFINITY;
    if (r->beam == FT_BEAM_TIMOSHENKO)
        v = fmin(v, sqrt(rp.kGA / rp.rhoA));
    if (r->beam != FT_BEAM_EULER_BERNOULLI)
        v = fmin(v, sqrt(rp.EA / rp.rhoA));
    return 0.9 * v;
}

ft_status ft_moving_periodic_check_request(const ft_cell *cell,
                                           const ft_moving_periodic_request *rq, char *err,
                                           size_t errlen)
{
    if (err && errlen)
        err[0] = '\0';
    if (!cell || !rq) {
        MP_ERR("moving periodic: cell and request are required");
        return FT_ERR_INVALID;
    }
    ft_status st = ft_cell_validate(cell, err, errlen);
    if (st != FT_OK)
        return st;
    if (!(cell->rail.loss_factor > 0.0)) {
        MP_ERR("moving periodic: the rail loss factor must be > 0 (a moving load on a periodic "
               "track radiates at every speed; waves with nodes at the supports are damped by "
               "the rail only)");
        return FT_ERR_INVALID;
    }
    if (rq->n_speeds == 0 || !rq->speeds_m_s) {
        MP_ERR("moving periodic: at least one speed is needed");
        return FT_ERR_INVALID;
    }
    const double vlim = mp_speed_limit(&cell->rail);
    for (size_t i = 0; i < rq->n_speeds; i++) {
        const double v = rq->speeds_m_s[i];
        if (!(v >= 0.0) || !isfinite(v)) {
            MP_ERR("moving periodic: speed %zu is %g m/s; speeds must be finite and >= 0", i, v);
            return FT_ERR_INVALID;
        }
        if (v >= vlim) {
            MP_ERR("moving periodic: speed %g m/s is not below 0.9 of the rail's lowest wave "
                   "speed (%g m/s)",
                   v, vlim / 0.9);
            return FT_ERR_UNSUPPORTED;
        }
    }
    if (rq->f_hz && rq->n_freq == 0) {
        MP_ERR("moving periodic: f_hz given with n_freq = 0");
        return FT_ERR_INVALID;
    }
    if (rq->f_hz) {
        for (size_t i = 0; i < rq->n_freq; i++)
            if (!(rq->f_hz[i] >= 0.0) || !isfinite(rq->f_hz[i])) {
                MP_ERR("moving periodic: frequency %zu is %g Hz; frequencies must be >= 0", i,
                       rq->f_hz[i]);
                return FT_ERR_INVALID;
            }
    } else if (rq->n_freq > 1) {
        MP_ERR("moving periodic: n_freq = %zu without f_hz", rq->n_freq);
        return FT_ERR_INVALID;
    }
    if (!isfinite(rq->force_n)) {
        MP_ERR("moving periodic: the force must be finite");
        return FT_ERR_INVALID;
    }
    if (rq->n_harmonics > MP_NMAX) {
        MP_ERR("moving periodic: n_harmonics = %zu exceeds %d", rq->n_harmonics, MP_NMAX);
        return FT_ERR_INVALID;
    }
    if (rq->points_per_passage > 65536) {
        MP_ERR("moving periodic: points_per_passage = %zu exceeds 65536",
               rq->points_per_passage);
        return FT_ERR_INVALID;
    }
    if (!isfinite(rq->x_start_m)) {
        MP_ERR("moving periodic: x_start must be finite");
        return FT_ERR_INVALID;
    }
    if (rq->loss_model != FT_MOVING_LOSS_AS_WRITTEN && rq->loss_model != FT_MOVING_LOSS_CAUSAL) {
        MP_ERR("moving periodic: unknown loss model %d", (int)rq->loss_model);
        return FT_ERR_INVALID;
    }
    if (rq->rel_tol != 0.0 && !(rq->rel_tol >= 1e-13 && rq->rel_tol <= 1e-2)) {
        MP_ERR("moving periodic: rel_tol = %g outside [1e-13, 1e-2]", rq->rel_tol);
        return FT_ERR_INVALID;
    }
    if (rq->n_exact > 0 && !rq->x_exact_m) {
        MP_ERR("moving periodic: n_exact > 0 without x_exact_m");
        return FT_ERR_INVALID;
    }
    for (size_t i = 0; i < rq->n_exact; i++)
        if (!isfinite(rq->x_exact_m[i])) {
            MP_ERR("moving periodic: x_exact %zu is not finite", i);
            return FT_ERR_INVALID;
        }
    for (size_t i = 0; rq->x_response_m && i < rq->n_exact; i++) {
        const double xi = rq->x_response_m[i] - rq->x_exact_m[i];
        if (!isfinite(rq->x_response_m[i]) || (xi != 0.0 && !(fabs(xi) >= 5e-3))) {
            MP_ERR("moving periodic: x_response %zu must be finite, at the load or >= 5 mm from "
                   "it", i);
            return FT_ERR_INVALID;
        }
        if (xi != 0.0 && cell->continuous) {
            MP_ERR("moving periodic: the deflection line of a continuous foundation is the "
                   "continuous module's (moving_load.h)");
            return FT_ERR_UNSUPPORTED;
        }
    }
    if (rq->n_exact > 1024) {
        MP_ERR("moving periodic: n_exact = %zu exceeds 1024", rq->n_exact);
        return FT_ERR_INVALID;
    }
    return FT_OK;
}

/* Bodies and fasteners of the cell. */
static ft_status mp_setup_bodies(ft_moving_periodic_plan *pl, const ft_cell *cell)
{
    const double P = cell->period;
    const double tol = 1e-12 * P;
    size_t nf = 0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        nf += (size_t)cell->bodies[i].n_fasteners;
    pl->body = calloc(cell->n_bodies ? cell->n_bodies : 1, sizeof *pl->body);
    pl->X0 = calloc(nf ? nf : 1, sizeof *pl->X0);
    pl->X = calloc(nf ? nf : 1, sizeof *pl->X);
    pl->fbody = calloc(nf ? nf : 1, sizeof *pl->fbody);
    pl->flocal = calloc(nf ? nf : 1, sizeof *pl->flocal);
    pl->Kb = calloc(4 * (cell->n_bodies ? cell->n_bodies : 1), sizeof *pl->Kb);
    if (!pl->body || !pl->X0 || !pl->X || !pl->fbody || !pl->flocal || !pl->Kb)
        return FT_ERR_NOMEM;
    const ft_status st = ft__law_table_build(&pl->laws, cell);
    if (st != FT_OK)
        return st;
    size_t f = 0;
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support_body *sb = &cell->bodies[i];
        mp_body *b = &pl->body[pl->nb];
        b->s = sb->support;
        b->law = ft__law_of(&pl->laws, i);
        b->rigid = sb->support.kind == FT_SUPPORT_RIGID;
        b->nf = 0;
        for (int j = 0; j < sb->n_fasteners; j++) {
            double arm = sb->x[j] - sb->x_centre;
            arm = ft__wrap(arm + P / 2.0, P) - P / 2.0;
            const double x = sb->x_centre + arm;
            if (b->rigid) {
                /* coincident rigid pins constrain the same point once */
                int dup = 0;
                for (size_t g = 0; g < f; g++) {
                    const double d = ft__wrap(pl->X0[g] - x + P / 2.0, P) - P / 2.0;
                    if (pl->body[pl->fbody[g]].rigid && fabs(d) <= tol)
                        dup = 1;
                }
                if (dup)
                    continue;
            }
            b->arm[b->nf] = arm;
            b->f[b->nf] = f;
            pl->X0[f] = x;
            pl->fbody[f] = pl->nb;
            pl->flocal[f] = b->nf;
            b->nf++;
            f++;
        }
        b->pitch = (b->nf == 2 && fabs(b->arm[1] - b->arm[0]) > tol && !b->rigid
                    && b->s.has_ballast);
        if (b->nf > 0)
            pl->nb++;
    }
    pl->nf = f;
    return FT_OK;
}

/* The least attenuation (1/m) of the one-rail cell's waves at w, NAN where the solve fails. */
static double floquet_gamma(ft_floquet *fq, size_t nw, double P, double w)
{
    ft_bloch_wave waves[8];
    if (ft_floquet_solve(fq, w, 0, waves) != FT_OK)
        return NAN;
    double g = INFINITY;
    for (size_t j = 0; j < nw; j++)
        g = fmin(g, -creal(waves[j].mu) / P);
    return g;
}

/* Least Bloch attenuation over a log grid of frequencies (for the panel widths): the one-rail
 * cell's waves, or those of the source's family. */
static void mp_gamma_table(ft_moving_periodic_plan *pl, double w_hi)
{
    pl->n_gam = 0;
    if (pl->continuous)
        return;
    const double w_lo = MP_TWO_PI * 0.5;
    w_hi = fmax(w_hi, 4.0 * w_lo);
    const double f_max = 1.05 * w_hi / MP_TWO_PI;
    ft_floquet *fq = NULL;
    size_t nw = 0;
    if (!pl->has_src) {
        ft_floquet_options fo;
        memset(&fo, 0, sizeof fo);
        fo.f_max_hz = f_max;
        if (ft_floquet_create(&fq, &pl->cell, &fo) != FT_OK) {
            ft_floquet_destroy(fq);
            return;
        }
        nw = ft_floquet_wave_count(fq);
    }
    pl->gam = malloc(MP_N_GAMMA * sizeof *pl->gam);
    if (!pl->gam || nw > 8) {
        ft_floquet_destroy(fq);
        return;
    }
    pl->gam_lw0 = log(w_lo);
    pl->gam_dlw = (log(w_hi) - log(w_lo)) / (double)(MP_N_GAMMA - 1);
    size_t good = 0;
    for (size_t i = 0; i < MP_N_GAMMA; i++) {
        const double w = exp(pl->gam_lw0 + pl->gam_dlw * (double)i);
        const double g = pl->has_src ? pl->src.gamma(pl->src_ctx, w, f_max)
                                     : floquet_gamma(fq, nw, pl->P, w);
        good += !isnan(g);
        pl->gam[i] = g;
    }
    ft_floquet_destroy(fq);
    if (good == 0) {
        free(pl->gam);
        pl->gam = NULL;
        return;
    }
    /* fill failed frequencies from their neighbours */
    for (size_t i = 0; i < MP_N_GAMMA; i++)
        if (isnan(pl->gam[i])) {
            double g = INFINITY;
            for (size_t j = 1; j < MP_N_GAMMA && isinf(g); j++) {
                if (i >= j && !isnan(pl->gam[i - j]))
                    g = pl->gam[i - j];
                if (i + j < MP_N_GAMMA && !isnan(pl->gam[i + j]))
                    g = fmin(g, pl->gam[i + j]);
            }
            pl->gam[i] = g;
        }
    pl->n_gam = MP_N_GAMMA;
}

/* Components whose response lies a whole number j of periods (to 1e-12 P) from that of an
 * earlier one with the same load position: by the Bloch property W(y + j P; k) =
 * e^{-i k j P} W(y; k) (eq. 9.4) they cost one product per wavenumber, not nf lattice sums. */
static ft_status shifted_components(ft_moving_periodic_plan *pl)
{
    pl->xshift_max = 0;
    for (size_t i = 0; i < pl->n_exact; i++) {
        pl->xbase[i] = -1;
        pl->xshift[i] = 0;
        for (size_t b = 0; b < i && pl->xbase[i] < 0; b++) {
            if (pl->xbase[b] >= 0 || pl->x_exact[b] != pl->x_exact[i])
                continue;
            const double q = (pl->x_resp[i] - pl->x_resp[b]) / pl->P, j = nearbyint(q);
            if (j != 0.0 && fabs(q - j) <= 1e-12 && fabs(j) < 1e6) {
                pl->xbase[i] = (long)b;
                pl->xshift[i] = (long)j;
                pl->xshift_max = labs((long)j) > pl->xshift_max ? labs((long)j) : pl->xshift_max;
            }
        }
    }
    pl->zpow = malloc((size_t)(2 * pl->xshift_max + 1) * sizeof *pl->zpow);
    return pl->zpow ? FT_OK : FT_ERR_NOMEM;
}

/* The request's settings (defaults filled) and its arrays, copied. */
static ft_status copy_request(ft_moving_periodic_plan *pl, const ft_moving_periodic_request *rq)
{
    pl->n_speeds = rq->n_speeds;
    pl->n_freq = rq->f_hz ? rq->n_freq : 1;
    pl->N = rq->n_harmonics ? rq->n_harmonics : 16;
    pl->npts = rq->points_per_passage ? rq->points_per_passage
                                      : (4 * pl->N > 64 ? 4 * pl->N : 64);
    pl->F = rq->force_n != 0.0 ? rq->force_n : 1.0;
    pl->x_start = rq->x_start_m;
    pl->causal = rq->loss_model == FT_MOVING_LOSS_CAUSAL;
    pl->rtol = rq->rel_tol > 0.0 ? rq->rel_tol : 1e-8;
    pl->keep_history = rq->keep_history;
    pl->refine = rq->refine_peaks;
    pl->n_exact = rq->n_exact;
    pl->nc = 2 * pl->N + 1 + pl->n_exact;
    pl->speeds = malloc(pl->n_speeds * sizeof *pl->speeds);
    pl->freqs = malloc(pl->n_freq * sizeof *pl->freqs);
    const size_t ne = pl->n_exact ? pl->n_exact : 1;
    pl->x_exact = malloc(ne * sizeof *pl->x_exact);
    pl->x_resp = malloc(ne * sizeof *pl->x_resp);
    pl->wtap = malloc(ne * sizeof *pl->wtap);
    pl->free_tail = malloc(ne);
    pl->xbase = malloc(ne * sizeof *pl->xbase);
    pl->xshift = malloc(ne * sizeof *pl->xshift);
    if (!pl->speeds || !pl->freqs || !pl->x_exact || !pl->x_resp || !pl->wtap || !pl->free_tail
        || !pl->xbase || !pl->xshift)
        return FT_ERR_NOMEM;
    memcpy(pl->speeds, rq->speeds_m_s, pl->n_speeds * sizeof *pl->speeds);
    if (rq->f_hz)
        memcpy(pl->freqs, rq->f_hz, pl->n_freq * sizeof *pl->freqs);
    else
        pl->freqs[0] = 0.0;
    for (size_t i = 0; i < pl->n_exact; i++) {
        pl->x_exact[i] = rq->x_exact_m[i] - pl->x_start;
        pl->x_resp[i] = rq->x_response_m ? rq->x_response_m[i] - pl->x_start : pl->x_exact[i];
        pl->free_tail[i] = pl->x_resp[i] == pl->x_exact[i];
        pl->wtap[i] = 20.0 * MP_TWO_PI / pl->P; /* exact_pairs: the supports' */
    }
    return shifted_components(pl);
}

/* The load positions that lie on fasteners (mod P), and each exact component's taper width
 * w = max(20 (2 pi / P), 100 / d) <= 2e4 1/m (theory note, sections 5 and 9): d is the least
 * distance of its load position (mod P) from a fastener it is not on, and |xi| if xi != 0 (the
 * free rail's term e^{-i k xi} oscillates then). */
static ft_status exact_pairs(ft_moving_periodic_plan *pl)
{
    const double p = MP_TWO_PI / pl->P;
    pl->dmin = 0.5 * pl->P;
    if (!pl->n_exact || !pl->nf)
        return FT_OK;
    pl->pair = malloc(pl->n_exact * pl->nf * sizeof *pl->pair);
    if (!pl->pair)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < pl->n_exact; i++) {
        double di = pl->free_tail[i] ? 0.5 * pl->P : fabs(pl->x_resp[i] - pl->x_exact[i]);
        for (size_t h = 0; h < pl->nf; h++) {
            const double d = pl->x_exact[i] - pl->X[h];
            const double dist = fabs(ft__wrap(d + 0.5 * pl->P, pl->P) - 0.5 * pl->P);
            if (dist <= 1e-9 * pl->P) {
                pl->pair[pl->n_pair].ix = i;
                pl->pair[pl->n_pair].h = h;
                pl->pair[pl->n_pair].base = -1;
                for (size_t q = 0; pl->xbase[i] >= 0 && q < pl->n_pair; q++)
                    if (pl->pair[q].ix == (size_t)pl->xbase[i] && pl->pair[q].h == h)
                        pl->pair[pl->n_pair].base = (long)q;
                pl->n_pair++;
            } else {
                di = fmin(di, dist);
            }
        }
        pl->dmin = fmin(pl->dmin, di);
        pl->wtap[i] = fmin(fmax(20.0 * p, 100.0 / di), 2e4);
    }
    return FT_OK;
}

/* The fixed-size workspace: support matrices, one integrand vector, the two quadrature levels,
 * the exact tails. */
static ft_status alloc_workspace(ft_moving_periodic_plan *pl)
{
    const size_t nf = pl->nf ? pl->nf : 1;
    pl->G = malloc(nf * nf * sizeof *pl->G);
    pl->Q = malloc(nf * nf * sizeof *pl->Q);
    pl->r = malloc(nf * sizeof *pl->r);
    const size_t ncm = pl->nc > pl->n_pair ? pl->nc : pl->n_pair;
    pl->nc_max = ncm;
    pl->outk = malloc(pl->nc * sizeof *pl->outk);
    int bad = 0;
    for (int l = 0; l < 2; l++)
        if (ft__quad_ws_init(&pl->qw[l], ncm) != FT_OK)
            bad = 1;
    pl->xtail = malloc((pl->n_exact + 2 * pl->n_pair + 1) * sizeof *pl->xtail);
    pl->phi_y = malloc(nf * sizeof *pl->phi_y);
    pl->phi_g = malloc((nf + nf * nf) * sizeof *pl->phi_g);
    pl->piv = malloc(nf * sizeof *pl->piv);
    if (bad || !pl->G || !pl->Q || !pl->r || !pl->outk || !pl->xtail || !pl->phi_y
        || !pl->phi_g || !pl->piv)
        return FT_ERR_NOMEM;
    return FT_OK;
}

ft_status ft_moving_periodic_plan_create(ft_moving_periodic_plan **plan, const ft_cell *cell,
                                         const ft_moving_periodic_request *rq)
{
    return ft__mp_plan_create(plan, cell, rq, NULL);
}

ft_status ft__mp_plan_create(ft_moving_periodic_plan **plan, const ft_cell *cell,
                             const ft_moving_periodic_request *rq, const ft__mp_source *src)
{
    if (!plan)
        return ft__fail(FT_ERR_INVALID, "moving load (periodic): no plan pointer");
    *plan = NULL;
    ft__error_clear(); /* the checks below leave their message in the thread's channel */
    ft_status st = ft_moving_periodic_check_request(cell, rq, NULL, 0);
    if (st != FT_OK)
        return st;
    ft_moving_periodic_plan *pl = calloc(1, sizeof *pl);
    if (!pl)
        return ft__fail(FT_ERR_NOMEM, "moving load (periodic): out of memory");
    st = ft_cell_copy(&pl->cell, cell);
    if (st != FT_OK) {
        free(pl);
        return ft__fail_status(st);
    }
    const ft_rail *r = &cell->rail;
    ft__rail_props rp;
    ft__rail_props_get(r, &rp);
    pl->beam = r->beam;
    pl->EI = rp.EI;
    pl->kGA = rp.kGA;
    pl->m = rp.rhoA;
    pl->rhoI = rp.rhoI;
    pl->eta = r->loss_factor;
    pl->P = cell->period;
    pl->continuous = cell->continuous;
    pl->fnd = cell->foundation;
    pl->v_limit = mp_speed_limit(r);
    ft__mp_reference_poles(pl);
    st = copy_request(pl, rq);
    if (st == FT_OK)
        st = mp_setup_bodies(pl, cell);
    if (st == FT_OK) {
        for (size_t f = 0; f < pl->nf; f++)
            pl->X[f] = pl->X0[f] - pl->x_start;
        st = exact_pairs(pl);
    }
    if (st == FT_OK)
        st = alloc_workspace(pl);
    if (st == FT_OK && src) {
        pl->has_src = 1;
        pl->src = *src;
        pl->src_ctx = src->create(src->arg);
        if (!pl->src_ctx)
            st = FT_ERR_NOMEM;
    }
    if (st != FT_OK) {
        ft_moving_periodic_plan_destroy(pl);
        return ft__fail_status(st);
    }
    double w_hi = 0.0;
    for (size_t i = 0; i < pl->n_speeds; i++)
        for (size_t j = 0; j < pl->n_freq; j++) {
            const double V = pl->speeds[i], Om = MP_TWO_PI * pl->freqs[j];
            w_hi = fmax(w_hi, 1.2 * (fabs(Om) + ft__mp_kfine(pl, V, Om) * V));
        }
    mp_gamma_table(pl, w_hi);
    pl->progress = rq->progress;
    pl->progress_user = rq->progress_user;
    /* a plan per further thread, built the same way from the same request: the same numbers */
    pl->n_workers = ft__parallel_workers(pl->n_speeds * pl->n_freq, rq->n_threads);
    if (pl->n_workers > 1) {
        ft_moving_periodic_request one = *rq;
        one.n_threads = 1;
        one.progress = NULL;
        pl->workers = calloc((size_t)pl->n_workers - 1, sizeof *pl->workers);
        st = pl->workers ? FT_OK : ft__fail(FT_ERR_NOMEM, "moving load (periodic): out of memory");
        for (int k = 0; st == FT_OK && k < pl->n_workers - 1; k++)
            st = ft__mp_plan_create(&pl->workers[k], cell, &one, src);
        if (st != FT_OK) {
            ft_moving_periodic_plan_destroy(pl);
            return ft__fail_status(st);
        }
    }
    *plan = pl;
    return FT_OK;
}

const char *ft_moving_periodic_errmsg(const ft_moving_periodic_plan *plan)
{
    return plan ? plan->errmsg : ft_errmsg(); /* no plan: the thread's last message */
}

void ft_moving_periodic_plan_destroy(ft_moving_periodic_plan *pl)
{
    if (!pl)
        return;
    for (int k = 0; pl->workers && k < pl->n_workers - 1; k++)
        ft_moving_periodic_plan_destroy(pl->workers[k]);
    free(pl->workers);
    if (pl->has_src && pl->src_ctx)
        pl->src.destroy(pl->src_ctx);
    ft_cell_free(&pl->cell);
    ft__law_table_free(&pl->laws);
    FT__FREE_ALL(pl->body, pl->X0, pl->X, pl->fbody, pl->flocal, pl->speeds, pl->freqs, pl->x_exact,
                 pl->x_resp, pl->wtap, pl->free_tail, pl->xbase, pl->xshift, pl->zpow, pl->gam,
                 pl->Kb, pl->wN, pl->wDp, pl->wH, pl->wHr, pl->Em, pl->G, pl->Q, pl->TA, pl->ME,
                 pl->cE, pl->r, pl->Ab, pl->outk);
    ft__quad_ws_free(&pl->qw[0]);
    ft__quad_ws_free(&pl->qw[1]);
    FT__FREE_ALL(pl->pair, pl->xtail, pl->phi_y, pl->phi_g, pl->piv, pl->edges);
    free(pl);
}

void ft_moving_periodic_result_free(ft_moving_periodic_result *res)
{
    FT__FREE_AND_ZERO(res, res->points, res->harmonics, res->history, res->exact, res->resonances);
}

/* One (speed, frequency) point of the grid on worker w's plan and harmonics buffer. */
typedef struct grid_sweep {
    ft_moving_periodic_plan *pl;
    ft_moving_periodic_result *res;
    size_t nh;
    double complex *W;  /* per worker: nc */
} grid_sweep;

static int grid_point(void *ctx, size_t p, int w)
{
    grid_sweep *g = ctx;
    const ft_moving_periodic_plan *pl = g->pl;
    ft_moving_periodic_plan *pw = w > 0 ? pl->workers[w - 1] : g->pl;
    ft_moving_periodic_result *res = g->res;
    double complex *W = g->W + (size_t)w * pl->nc;
    const size_t i = p / pl->n_freq, j = p % pl->n_freq;
    ft_moving_periodic_point *pt = &res->points[p];
    const ft_status st = ft__mp_eval(pw, pl->speeds[i], pl->freqs[j], W, pt);
    if (st != FT_OK)
        return (int)st;
    ft__mp_history(pw, W, res->history ? res->history + p * pl->npts : NULL, pt);
    memcpy(res->harmonics + p * g->nh, W, g->nh * sizeof *W);
    if (pl->n_exact)
        memcpy(res->exact + p * pl->n_exact, W + g->nh, pl->n_exact * sizeof *W);
    return 0;
}

static void grid_progress(void *ctx, size_t done, size_t n)
{
    const grid_sweep *g = ctx;
    g->pl->progress(done, n, g->pl->progress_user);
}

ft_status ft_moving_periodic_execute(ft_moving_periodic_plan *pl, ft_moving_periodic_result *res)
{
    if (!pl || !res)
        return FT_ERR_INVALID;
    memset(res, 0, sizeof *res);
    const double t0 = ft__now_seconds();
    const size_t eval0 = pl->n_eval;
    const size_t np = pl->n_speeds * pl->n_freq, nh = 2 * pl->N + 1;
    res->n_speeds = pl->n_speeds;
    res->n_freq = pl->n_freq;
    res->n_harmonics = pl->N;
    res->n_points = pl->npts;
    res->period_m = pl->P;
    res->x_start_m = pl->x_start;
    res->n_exact = pl->n_exact;
    res->points = calloc(np, sizeof *res->points);
    res->harmonics = calloc(np * nh, sizeof *res->harmonics);
    if (pl->keep_history)
        res->history = calloc(np * pl->npts, sizeof *res->history);
    if (pl->n_exact)
        res->exact = calloc(np * pl->n_exact, sizeof *res->exact);
    grid_sweep g = {.pl = pl, .res = res, .nh = nh};
    g.W = malloc((size_t)pl->n_workers * pl->nc * sizeof *g.W);
    if (!res->points || !res->harmonics || (pl->keep_history && !res->history)
        || (pl->n_exact && !res->exact) || !g.W) {
        free(g.W);
        ft_moving_periodic_result_free(res);
        return ft__mp_fail(pl, FT_ERR_NOMEM, "out of memory");
    }
    size_t worker_eval0 = 0, worker_eval1 = 0;
    for (int k = 0; k < pl->n_workers - 1; k++)
        worker_eval0 += pl->workers[k]->n_eval;
    ft__parallel par = {.n = np, .n_threads = pl->n_workers, .body = grid_point, .ctx = &g,
                        .progress = pl->progress ? grid_progress : NULL};
    ft_status st = (ft_status)ft__parallel_for(&par);
    for (int k = 0; k < pl->n_workers - 1; k++)
        worker_eval1 += pl->workers[k]->n_eval;
    pl->n_eval += worker_eval1 - worker_eval0;
    if (st != FT_OK && par.failed_worker > 0)
        memcpy(pl->errmsg, pl->workers[par.failed_worker - 1]->errmsg, sizeof pl->errmsg);
    if (st == FT_OK) {
        st = ft__mp_resonances(pl, res);
        if (st == FT_ERR_NOMEM)
            ft__mp_fail(pl, st, "out of memory");
    }
    free(g.W);
    if (st != FT_OK) {
        char keep[256];
        memcpy(keep, pl->errmsg, sizeof keep);
        ft_moving_periodic_result_free(res);
        memcpy(pl->errmsg, keep, sizeof keep);
        return st;
    }
    res->seconds = ft__now_seconds() - t0;
    res->n_eval = pl->n_eval - eval0;
    return FT_OK;
}
