/* Receptance of the infinite two-rail track with local defects (docs/theory-two-rail.md,
 * "Receptance"): the loaded structure (the cells holding loads, defects and the sleepers
 * asked for, both rails) closed on both sides by the impedances of the regular
 * semi-infinite track, from its families when the track is symmetric. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "track/track_plan.h"

struct ft_track_receptance_plan {
    ft_track_cell cell;
    ft__tr_types types;
    int split;                  /* the regular track by its two families                     */
    int n_reg;
    ft__tr_line reg[2];             /* the regular cell: families, or both rails                  */
    ft__tr_line seg;                /* the loaded structure, both rails                          */
    double period, x_cut;
    long c_min, n_cells;
    size_t n_load, n_resp, n_sl;
    ft_track_point *resp;
    long *resp_cell;            /* 0 inside the loaded structure, k < 0 (> 0): the k-th
                                   regular cell to its left (right)                          */
    double *resp_rel;           /* from the start of the structure (inside) or of its cell   */
    size_t *sl_body;            /* the loaded structure's body of each sleeper asked for      */
    double complex *work;       /* (n_load) x 8 cut displacements                            */
    char errmsg[256];
};

static ft_status plan_fail(ft_track_receptance_plan *p, ft_status st, const char *msg)
{
    snprintf(p->errmsg, sizeof p->errmsg, "receptance: %s", msg);
    return st;
}

/* Lever arm of a rail seat from its sleeper's centre along the track (nearest image). */
static double seat_arm(const ft_track_cell *cell, const ft_track_sleeper *t, int r)
{
    const double P = cell->period;
    return ft__wrap(t->x_seat[r] - t->x_centre + 0.5 * P, P) - 0.5 * P;
}

ft_status ft__tr_apply_defects(ft_track_sleeper *t, long j, const ft_track_defect *defs,
                           size_t n_def, int *used, int *missing, char *msg, size_t len)
{
    *missing = 0;
    for (size_t d = 0; d < n_def; d++) {
        const ft_track_defect *df = &defs[d];
        if (df->sleeper != j)
            continue;
        used[d] = 1;
        ft_sleeper *s = &t->body;
        const double f = df->stiffness_factor;
        if (df->seat >= 0) {
            const int r = df->seat;
            if (df->kind == FT_DEFECT_MISSING) {
                t->pad[r].stiffness = t->pad[r].damping = 0.0;
            } else if (df->kind == FT_DEFECT_FRACTURED) {
                t->pad[r].stiffness *= f;
                t->pad[r].damping *= f;
            } else { /* hanging: the bed under this half of the sleeper is lost */
                size_t m = 0;
                for (size_t z = 0; z < s->n_bed; z++) {
                    ft_bed_zone b = s->bed[z];
                    if (t->y_seat[r] < 0.0)
                        b.from = fmax(b.from, 0.0);
                    else
                        b.to = fmin(b.to, 0.0);
                    if (b.to > b.from)
                        s->bed[m++] = b;
                }
                s->n_bed = m;
                if (m == 0) {
                    s->n_bed = 1; /* no contact left: the whole sleeper hangs */
                    s->hanging = 1;
                }
            }
            continue;
        }
        if (df->kind == FT_DEFECT_MISSING) {
            *missing = 1;
        } else if (df->kind == FT_DEFECT_HANGING) {
            s->hanging = 1;
        } else if (df->crack.present) {
            if (s->model != FT_SLEEPER_BEAM) {
                snprintf(msg, len, "defects[%zu].crack: sleeper %ld is rigid (a crack needs a beam "
                         "sleeper)", d, j);
                return FT_ERR_INVALID;
            }
            s->crack = df->crack;
            const double h = 0.5 * s->length;
            if (!(fabs(df->crack.position) < h)) {
                snprintf(msg, len, "defects[%zu].crack.position: %g m is outside the sleeper "
                         "(expected |y| < %g)", d, df->crack.position, h);
                return FT_ERR_INVALID;
            }
            for (int r = 0; r < 2; r++)
                if (fabs(t->y_seat[r] - df->crack.position) <= 1e-9 * s->length) {
                    snprintf(msg, len, "defects[%zu].crack.position: on the rail seat of rail %d "
                             "(expected a crack beside the seat)", d, r);
                    return FT_ERR_INVALID;
                }
        } else {
            for (int r = 0; r < 2; r++) {
                t->pad[r].stiffness *= f;
                t->pad[r].damping *= f;
            }
            for (size_t z = 0; z < s->n_bed; z++) {
                s->bed[z].modulus.stiffness *= f;
                s->bed[z].modulus.damping *= f;
            }
            s->usp.stiffness *= f;
            s->usp.damping *= f;
            s->ballast_pitch.stiffness *= f;
            s->ballast_pitch.damping *= f;
        }
    }
    return FT_OK;
}

ft_status ft__tr_check_defects(const ft_track_cell *cell, const ft_track_defect *d, size_t n,
                           char *msg, size_t len)
{
    for (size_t i = 0; i < n; i++) {
        if (labs(d[i].sleeper) > 100000) {
            snprintf(msg, len, "defects[%zu].sleeper: more than 100000 sleepers away", i);
            return FT_ERR_INVALID;
        }
        if (d[i].seat < -1 || d[i].seat > 1) {
            snprintf(msg, len, "defects[%zu].seat: %d (expected rail 0 or 1, or the sleeper)", i,
                     d[i].seat);
            return FT_ERR_INVALID;
        }
        if (d[i].kind == FT_DEFECT_FRACTURED && !d[i].crack.present
            && !(d[i].stiffness_factor > 0.0 && d[i].stiffness_factor <= 1.0)) {
            snprintf(msg, len, "defects[%zu].stiffness_factor: must be in (0, 1]", i);
            return FT_ERR_INVALID;
        }
        if (d[i].crack.present && d[i].seat >= 0) {
            snprintf(msg, len, "defects[%zu].crack: a crack belongs to the sleeper, not a seat", i);
            return FT_ERR_INVALID;
        }
        for (size_t e = 0; e < i; e++)
            if (d[e].sleeper == d[i].sleeper && (d[e].seat == d[i].seat || d[e].seat < 0
                                                 || d[i].seat < 0)) {
                snprintf(msg, len, "defects[%zu]: a second defect on sleeper %ld", i, d[i].sleeper);
                return FT_ERR_INVALID;
            }
    }
    (void)cell;
    return FT_OK;
}

/* The cell of the regular track that holds x (cells start at x_cut + c P). */
static long cell_of(double x, double x_cut, double P) { return (long)floor((x - x_cut) / P); }

/* The sleepers of cells c_min .. c_min + n - 1, defects applied, as placements of the loaded
 * structure; the sleeper index of each (for the responses asked for). */
static ft_status segment_places(ft_track_receptance_plan *p, const ft_track_defect *defs,
                                size_t n_def, ft__tr_place **pl, long **idx, size_t *n_pl)
{
    const ft_track_cell *cell = &p->cell;
    const long nb = (long)cell->n_sleepers;
    const double P = cell->period;
    const size_t cap = (size_t)(p->n_cells + 2) * (size_t)nb;
    *pl = malloc(cap * sizeof **pl);
    *idx = malloc(cap * sizeof **idx);
    int *used = calloc(n_def ? n_def : 1, sizeof *used);
    *n_pl = 0;
    if (!*pl || !*idx || !used) {
        free(used);
        return plan_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    ft_status st = FT_OK;
    for (long c = p->c_min - 1; c <= p->c_min + p->n_cells && st == FT_OK; c++)
        for (long b = 0; b < nb && st == FT_OK; b++) {
            const long j = c * nb + b;
            ft_track_sleeper t = cell->sleepers[b];
            const double xc = t.x_centre + (double)c * P;
            const double x0 = xc + seat_arm(cell, &t, 0);
            if (cell_of(x0, p->x_cut, P) - p->c_min < 0
                || cell_of(x0, p->x_cut, P) - p->c_min >= p->n_cells)
                continue;
            int missing = 0;
            char msg[200] = "";
            st = ft__tr_apply_defects(&t, j, defs, n_def, used, &missing, msg, sizeof msg);
            if (st != FT_OK) {
                snprintf(p->errmsg, sizeof p->errmsg, "%s", msg); /* a key path first */
                break;
            }
            if (missing)
                continue;
            const size_t ty = ft__tr_types_add(&p->types, &t);
            if (ty == (size_t)-1) {
                st = plan_fail(p, FT_ERR_NOMEM, "out of memory");
                break;
            }
            ft__tr_place *q = &(*pl)[*n_pl];
            q->type = ty;
            for (int r = 0; r < 2; r++)
                q->x_seat[r] = xc + seat_arm(cell, &t, r);
            (*idx)[(*n_pl)++] = j;
        }
    for (size_t d = 0; st == FT_OK && d < n_def; d++)
        if (!used[d])
            st = plan_fail(p, FT_ERR_INVALID, "internal error: a defect outside the structure");
    free(used);
    return st;
}

/* The loaded structure's cells, its sleepers and its line. */
static ft_status make_segment(ft_track_receptance_plan *p, const ft_track_defect *defs,
                              size_t n_def, const ft_track_load *loads, const long *sl,
                              double f_max)
{
    const double P = p->period;
    long lo = LONG_MAX, hi = LONG_MIN;
    for (size_t i = 0; i < p->n_load; i++) {
        const long c = cell_of(loads[i].x, p->x_cut, P);
        lo = c < lo ? c : lo;
        hi = c > hi ? c : hi;
    }
    for (size_t i = 0; i < n_def + p->n_sl; i++) {
        const long j = i < n_def ? defs[i].sleeper : sl[i - n_def];
        const long nb = (long)p->cell.n_sleepers;
        long b = j % nb;
        if (b < 0)
            b += nb;
        const double x0 = ft_track_sleeper_x(&p->cell, j) + seat_arm(&p->cell, &p->cell.sleepers[b], 0);
        const long c = cell_of(x0, p->x_cut, P);
        lo = c < lo ? c : lo;
        hi = c > hi ? c : hi;
    }
    if (hi - lo + 1 > 2000)
        return plan_fail(p, FT_ERR_INVALID, "the loads, defects and sleepers span more than 2000 cells");
    p->c_min = lo;
    p->n_cells = hi - lo + 1;
    ft__tr_place *pl = NULL;
    long *idx = NULL;
    size_t n_pl = 0;
    ft_status st = segment_places(p, defs, n_def, &pl, &idx, &n_pl);
    const double x0 = p->x_cut + (double)p->c_min * P;
    double *extra = malloc((p->n_load ? p->n_load : 1) * sizeof *extra);
    if (st == FT_OK && !extra)
        st = plan_fail(p, FT_ERR_NOMEM, "out of memory");
    if (st == FT_OK && n_pl == 0)
        st = plan_fail(p, FT_ERR_INVALID, "the defects remove every sleeper of the structure");
    for (size_t i = 0; st == FT_OK && i < p->n_load; i++)
        extra[i] = loads[i].x - x0;
    if (st == FT_OK) {
        /* the structure's line: its own period is n_cells P, placed without wrapping */
        ft_rail rail = p->cell.rail;
        if (ft__tr_line_init(&p->seg, &rail, 2, 0.0, P * (double)p->n_cells, x0, pl, n_pl, 0,
                         &p->types, extra, p->n_load, f_max) != 0
            || ft__tr_line_set_loads(&p->seg, loads, p->n_load, x0) != 0)
            st = plan_fail(p, p->seg.nomem ? FT_ERR_NOMEM : FT_ERR_INVALID, p->seg.errmsg);
    }
    for (size_t s = 0; st == FT_OK && s < p->n_sl; s++) {
        size_t k = 0;
        while (k < n_pl && idx[k] != sl[s])
            k++;
        if (k == n_pl) {
            snprintf(p->errmsg, sizeof p->errmsg, "sleepers[%zu]: sleeper %ld is missing (a "
                     "defect removes it)", s, sl[s]);
            st = FT_ERR_INVALID;
        }
        p->sl_body[s] = k; /* line bodies are in the order of the placements */
    }
    free(extra);
    free(pl);
    free(idx);
    return st;
}

/* The arguments' sense, before anything is built: FT_OK or FT_ERR_INVALID with msg. */
static ft_status check_arguments(const ft_track_cell *cell, const ft_track_defect *defects,
                                 size_t n_def, const ft_track_load *loads, size_t n_load,
                                 const ft_track_point *resp, size_t n_resp, size_t n_sl,
                                 char *msg, size_t len)
{
    if (n_load == 0 || (n_resp == 0 && n_sl == 0)) {
        snprintf(msg, len, "receptance: no load, or nothing to respond");
        return FT_ERR_INVALID;
    }
    if (n_load > 8) {
        snprintf(msg, len, "receptance: at most 8 loads in one plan");
        return FT_ERR_INVALID;
    }
    for (size_t i = 0; i < n_load + n_resp; i++) {
        const double x = i < n_load ? loads[i].x : resp[i - n_load].x;
        const int bad_rail = i >= n_load && resp[i - n_load].rail != 0 && resp[i - n_load].rail != 1;
        const int bad_kind = i < n_load && (loads[i].kind < FT_LOAD_RAIL0
                                            || loads[i].kind > FT_LOAD_OUT_OF_PHASE);
        if (!isfinite(x) || fabs(x) > 1e6 * cell->period || bad_rail || bad_kind) {
            snprintf(msg, len, "receptance: %s %zu: a position not finite or too far, no such rail "
                     "or load kind", i < n_load ? "load" : "response", i < n_load ? i : i - n_load);
            return FT_ERR_INVALID;
        }
    }
    return ft__tr_check_defects(cell, defects, n_def, msg, len);
}

/* Everything of a plan after its allocation; messages in p->errmsg. */
static ft_status plan_build(ft_track_receptance_plan *p, const ft_track_cell *cell,
                            const ft_track_defect *defects, size_t n_def,
                            const ft_track_load *loads, size_t n_load, const ft_track_point *resp,
                            size_t n_resp, const long *sleepers, size_t n_sl, double f_max_hz)
{
    if (ft_track_cell_copy(&p->cell, cell) != FT_OK)
        return plan_fail(p, FT_ERR_NOMEM, "out of memory");
    const double P = cell->period;
    p->period = P;
    p->n_load = n_load;
    p->n_resp = n_resp;
    p->n_sl = n_sl;
    p->types.f_max_hz = f_max_hz;
    p->resp = malloc((n_resp ? n_resp : 1) * sizeof *p->resp);
    p->resp_cell = malloc((n_resp ? n_resp : 1) * sizeof *p->resp_cell);
    p->resp_rel = malloc((n_resp ? n_resp : 1) * sizeof *p->resp_rel);
    p->sl_body = malloc((n_sl ? n_sl : 1) * sizeof *p->sl_body);
    p->work = malloc(8 * n_load * sizeof *p->work);
    double *extra = malloc((n_load + n_resp) * sizeof *extra);
    ft__tr_place *pl = NULL;
    if (!p->resp || !p->resp_cell || !p->resp_rel || !p->sl_body || !p->work || !extra
        || ft__tr_cell_places(&p->cell, &p->types, &pl) != 0) {
        free(extra);
        free(pl);
        return plan_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    memcpy(p->resp, resp, n_resp * sizeof *resp);
    /* the cut: a rail section free of sleepers, away from the loads and responses */
    for (size_t i = 0; i < n_load + n_resp; i++)
        extra[i] = i < n_load ? loads[i].x : resp[i - n_load].x;
    double gap;
    const int no_cut = ft__tr_choose_cut(pl, cell->n_sleepers, &p->types, P, extra, n_load + n_resp,
                                     &p->x_cut, &gap);
    free(extra);
    p->split = ft_track_cell_symmetric(cell);
    p->n_reg = p->split ? 2 : 1;
    char err[200];
    const int rc = no_cut ? -1 : ft__tr_lines_init(p->reg, p->split, &p->cell, p->x_cut, pl,
                                               cell->n_sleepers, 1, &p->types, NULL, 0, f_max_hz,
                                               err, sizeof err);
    free(pl);
    if (no_cut == -2 || rc == -2)
        return plan_fail(p, FT_ERR_NOMEM, "out of memory");
    if (rc != 0)
        return plan_fail(p, FT_ERR_INVALID,
                         no_cut ? "no rail section free of sleepers to cut the cell at" : err);
    const ft_status st = make_segment(p, defects, n_def, loads, sleepers, f_max_hz);
    if (st != FT_OK)
        return st;
    for (size_t j = 0; j < n_resp; j++) {
        const long c = cell_of(resp[j].x, p->x_cut, P) - p->c_min;
        const int inside = c >= 0 && c < p->n_cells;
        p->resp_cell[j] = inside ? 0 : (c < 0 ? c : c - (p->n_cells - 1));
        p->resp_rel[j] = inside ? resp[j].x - (p->x_cut + (double)p->c_min * P)
                                : ft__wrap(resp[j].x - p->x_cut, P);
    }
    return FT_OK;
}

static ft_status plan_create(ft_track_receptance_plan **out, const ft_track_cell *cell,
                             const ft_track_defect *defects, size_t n_def,
                             const ft_track_load *loads, size_t n_load, const ft_track_point *resp,
                             size_t n_resp, const long *sleepers, size_t n_sl, double f_max_hz,
                             char *err, size_t errlen)
{
    *out = NULL;
    char msg[200];
    ft_status st = ft_track_cell_validate(cell, err, errlen);
    if (st != FT_OK)
        return st;
    st = check_arguments(cell, defects, n_def, loads, n_load, resp, n_resp, n_sl, msg, sizeof msg);
    if (st != FT_OK) {
        snprintf(err, errlen, "%s", msg);
        return st;
    }
    ft_track_receptance_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    st = plan_build(p, cell, defects, n_def, loads, n_load, resp, n_resp, sleepers, n_sl, f_max_hz);
    if (st == FT_OK) {
        *out = p;
        return FT_OK;
    }
    snprintf(err, errlen, "%s", p->errmsg);
    ft_track_receptance_plan_destroy(p);
    return st;
}

ft_status ft_track_receptance_plan_create(ft_track_receptance_plan **out,
                                          const ft_track_cell *cell,
                                          const ft_track_defect *defects, size_t n_def,
                                          const ft_track_load *loads, size_t n_load,
                                          const ft_track_point *resp, size_t n_resp,
                                          const long *sleepers, size_t n_sl, double f_max_hz,
                                          char *err, size_t errlen)
{
    char msg[512] = "";
    const ft_status st = plan_create(out, cell, defects, n_def, loads, n_load, resp, n_resp,
                                     sleepers, n_sl, f_max_hz, msg, sizeof msg);
    return ft__tr_publish(st, msg, err, errlen);
}

void ft_track_receptance_plan_destroy(ft_track_receptance_plan *p)
{
    if (!p)
        return;
    for (int i = 0; i < 2; i++)
        ft__tr_line_clear(&p->reg[i]);
    ft__tr_line_clear(&p->seg);
    ft__tr_types_clear(&p->types);
    ft_track_cell_free(&p->cell);
    TR_FREE_ALL(p->resp, p->resp_cell, p->resp_rel, p->sl_body, p->work, p);
}

/* ---- evaluation --------------------------------------------------------------------------- */

/* lambda^k, k >= 0 */
static double complex powk(double complex lam, long k)
{
    if (k == 0)
        return 1.0;
    return lam == 0.0 ? 0.0 : cexp((double)k * clog(lam));
}

/* Rail coordinates (w0, psi0, w1, psi1) from the symmetric and antisymmetric family parts,
 * u0 = us + ua, u1 = us - ua, and back: us = (u0 + u1) / 2, ua = (u0 - u1) / 2. */
static void to_families(const double complex *u, double complex *us, double complex *ua)
{
    for (int k = 0; k < 2; k++) {
        us[k] = 0.5 * (u[k] + u[2 + k]);
        ua[k] = 0.5 * (u[k] - u[2 + k]);
    }
}

/* The impedances of the regular semi-infinite track on both sides, rail coordinates:
 * split, Z = (1/2) [[Zs + Za, Zs - Za], [Zs - Za, Zs + Za]] (2 x 2 blocks). */
static void rail_impedance(const ft_track_receptance_plan *p, const ft__tr_waves *w, int right,
                           double complex Z[16])
{
    if (!p->split) {
        memcpy(Z, right ? w[0].ZR : w[0].ZL, 16 * sizeof *Z);
        return;
    }
    const double complex *Zs = right ? w[0].ZR : w[0].ZL, *Za = right ? w[1].ZR : w[1].ZL;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            const double complex s = 0.5 * (Zs[2 * i + j] + Za[2 * i + j]);
            const double complex d = 0.5 * (Zs[2 * i + j] - Za[2 * i + j]);
            Z[4 * i + j] = Z[4 * (2 + i) + 2 + j] = s;
            Z[4 * i + 2 + j] = Z[4 * (2 + i) + j] = d;
        }
}

/* w at a response outside the loaded structure: the waves leaving it through its end ub
 * (rail coordinates) carried k cells (k > 0 to the right, k < 0 to the left). */
static double complex outside_w(const ft_track_receptance_plan *p, const ft__tr_waves *w,
                                const double complex *ub, long k, int rail, double x_rel,
                                double omega, int undamped)
{
    double complex parts[2][2];
    const int nf = p->split ? 2 : 1;
    if (p->split)
        to_families(ub, parts[0], parts[1]);
    double complex total = 0.0;
    for (int f = 0; f < nf; f++) {
        const ft__tr_waves *wv = &w[f];
        const int m = wv->m;
        const double complex *u = p->split ? parts[f] : ub;
        const double complex *Wm = k > 0 ? wv->U : wv->V, *Wi = k > 0 ? wv->Ui : wv->Vi;
        const long kk = k > 0 ? k : -k;
        double complex a[4], near[4], far[4], cut[8];
        for (int i = 0; i < m; i++) {
            a[i] = 0.0;
            for (int j = 0; j < m; j++)
                a[i] += Wi[i * m + j] * u[j];
        }
        for (int i = 0; i < m; i++) {
            near[i] = far[i] = 0.0;
            for (int j = 0; j < m; j++) {
                const double complex e = powk(wv->lam[j], kk - 1) * a[j];
                near[i] += Wm[i * m + j] * e;
                far[i] += Wm[i * m + j] * e * wv->lam[j];
            }
        }
        /* to the right the near end is the cell's left cut; to the left its right cut */
        for (int i = 0; i < m; i++) {
            cut[i] = k > 0 ? near[i] : far[i];
            cut[m + i] = k > 0 ? far[i] : near[i];
        }
        const double complex wf = ft__tr_line_w_at(&p->reg[f], p->split ? 0 : rail, x_rel, cut, -1,
                                               omega, undamped);
        total += (p->split && rail == 1 && f == 1) ? -wf : wf;
    }
    return total;
}

ft_status ft_track_receptance_eval(ft_track_receptance_plan *p, double omega, int undamped,
                                   double complex *alpha, double complex *sleeper)
{
    char err[200];
    if (ft__tr_types_eval_msg(&p->types, omega, undamped, err, sizeof err) != 0)
        return plan_fail(p, FT_ERR_NUMERIC, err);
    ft__tr_waves w[2];
    for (int f = 0; f < p->n_reg; f++)
        if (ft__tr_line_waves(&p->reg[f], NULL, &p->types, omega, undamped, 1, &w[f], NULL, err,
                          sizeof err) != 0)
            return plan_fail(p, FT_ERR_NUMERIC, err);
    ft__tr_line *sg = &p->seg;
    if (ft__tr_line_condense(sg, &p->types, omega, undamped) != 0)
        return plan_fail(p, FT_ERR_NUMERIC, sg->errmsg);
    /* (S + diag(Z_L, Z_R)) u_B = -K_BI K_II^-1 F for every load */
    double complex A[64], ZL[16], ZR[16];
    rail_impedance(p, w, 0, ZL);
    rail_impedance(p, w, 1, ZR);
    memcpy(A, sg->S, sizeof A);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            A[8 * i + j] += ZL[4 * i + j];
            A[8 * (4 + i) + 4 + j] += ZR[4 * i + j];
        }
    const size_t n = sg->n_int, nl = p->n_load;
    double complex *uB = p->work; /* row-major 8 x n_load */
    for (int r = 0; r < 8; r++)
        for (size_t l = 0; l < nl; l++) {
            double complex acc = 0.0;
            for (size_t k = 0; k < n; k++)
                acc += sg->Kib[(size_t)r * n + k] * sg->sol[(8 + l) * n + k];
            uB[(size_t)r * nl + l] = -acc;
        }
    if (ft__tr_solve(8, A, uB, (int)nl) != 0)
        return plan_fail(p, FT_ERR_NUMERIC, "singular closed system");
    for (size_t l = 0; l < nl; l++) {
        double complex u[8];
        for (int r = 0; r < 8; r++)
            u[r] = uB[(size_t)r * nl + l];
        for (size_t j = 0; j < p->n_resp && alpha; j++) {
            const long k = p->resp_cell[j];
            const int rail = p->resp[j].rail;
            alpha[l * p->n_resp + j] =
                k == 0 ? ft__tr_line_w_at(sg, rail, p->resp_rel[j], u, (long)l, omega, undamped)
                       : outside_w(p, w, k > 0 ? u + 4 : u, k, rail, p->resp_rel[j], omega,
                                   undamped);
        }
        for (size_t s = 0; s < p->n_sl && sleeper; s++) {
            const ft__tr_lbody *b = &sg->body[p->sl_body[s]];
            double complex q[4];
            for (int k = 0; k < b->n_k; k++) {
                double complex un[2];
                ft__tr_line_node_u(sg, b->node[k], u, (long)l, un);
                q[k] = un[0];
            }
            ft__tr_type_response(&p->types.t[b->type], omega, undamped, q,
                             sleeper + (l * p->n_sl + s) * FT_SLEEPER_N_RESPONSES);
        }
    }
    return FT_OK;
}

const char *ft_track_receptance_errmsg(const ft_track_receptance_plan *p)
{
    return p ? p->errmsg : "out of memory";
}
