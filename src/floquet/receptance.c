/* Receptance of the infinite periodic track (docs/theory-receptance.md). */
#include "floqtrack/receptance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <limits.h>
#include <string.h>

#include "floquet/defects.h"
#include "floquet/floquet_internal.h"
#include "floquet/receptance_internal.h"
#include "floquet/span.h"
#include "model/model_internal.h"
#include "util/linalg.h"
#include "util/util.h"
#include "util/error.h"

static const char *const defect_kind_names[] = {"hanging", "fractured", "missing"};
FT__ENUM_NAMES(ft_defect_kind, ft_defect_kind, defect_kind_names)


static double floor_div(double x, double p) { return floor(x / p); }


double ft_sleeper_x(const ft_cell *cell, long sleeper)
{
    if (cell->n_bodies == 0)
        return NAN;
    const long nb = (long)cell->n_bodies;
    long b = sleeper % nb;
    if (b < 0)
        b += nb;
    const long k = (sleeper - b) / nb;
    return cell->bodies[b].x_centre + (double)k * cell->period;
}

/* Why a support cannot take a defect of this kind (NULL: it can). */
static const char *defect_misfit(const ft_support *s, ft_defect_kind kind)
{
    if (kind == FT_DEFECT_MISSING)
        return NULL;
    if (s->kind == FT_SUPPORT_RIGID)
        return kind == FT_DEFECT_HANGING ? "a rigid support cannot be hanging"
                                         : "a rigid support cannot be fractured";
    if (kind == FT_DEFECT_HANGING && (!s->has_sleeper || !s->has_ballast))
        return "only a sleeper on ballast can hang";
    return NULL;
}

ft_status ft__defects_check(const ft_cell *cell, const ft_defect *defects, size_t n_def,
                            char *err, size_t errlen)
{
    if (n_def > 0 && (cell->continuous || cell->n_bodies == 0)) {
        snprintf(err, errlen, "a continuous foundation has no sleepers to be defective");
        return FT_ERR_INVALID;
    }
    for (size_t d = 0; d < n_def; d++) {
        const long nb = (long)cell->n_bodies;
        const long b = ((defects[d].sleeper % nb) + nb) % nb;
        const char *misfit = defect_misfit(&cell->bodies[b].support, defects[d].kind);
        if (misfit) {
            snprintf(err, errlen, "sleeper %ld: %s", defects[d].sleeper, misfit);
            return FT_ERR_INVALID;
        }
    }
    return FT_OK;
}

/* The defect segment: cells c_min .. c_min + n - 1 of the regular track (segment coordinates
 * xi = x - c_min P, the ring cut at x_cut), with the defects applied. */
static ft_status build_segment(const ft_cell *cell, double x_cut, long c_min, long n,
                               const ft_defect *defects, size_t n_def, ft_cell *seg, char *err,
                               size_t errlen)
{
    const double P = cell->period;
    memset(seg, 0, sizeof *seg);
    seg->rail = cell->rail;
    seg->period = P * (double)n;
    seg->bodies = calloc(cell->n_bodies * (size_t)n, sizeof *seg->bodies);
    int *used = calloc(n_def ? n_def : 1, sizeof *used);
    if (!seg->bodies || !used) {
        free(used);
        ft_cell_free(seg);
        return FT_ERR_NOMEM;
    }
    for (long c = c_min; c < c_min + n; c++)
        for (size_t b = 0; b < cell->n_bodies; b++) {
            const ft_support_body *src = &cell->bodies[b];
            const long k = c + (src->x_centre >= x_cut ? 0 : 1);
            const double X = src->x_centre + (double)k * P;
            ft_support_body body = *src;
            int missing = 0;
            for (size_t d = 0; d < n_def; d++) {
                if (fabs(ft_sleeper_x(cell, defects[d].sleeper) - X) > 1e-9 * P)
                    continue;
                used[d] = 1;
                ft_support *s = &body.support;
                const char *misfit = defect_misfit(s, defects[d].kind);
                if (misfit) {
                    snprintf(err, errlen, "sleeper %ld: %s", defects[d].sleeper, misfit);
                    free(used);
                    ft_cell_free(seg);
                    return FT_ERR_INVALID;
                }
                if (defects[d].kind == FT_DEFECT_MISSING) {
                    missing = 1;
                } else if (defects[d].kind == FT_DEFECT_HANGING) {
                    s->hanging = 1;
                } else {
                    const double f = defects[d].stiffness_factor;
                    s->pad.stiffness *= f;
                    s->pad.damping *= f;
                    s->ballast.stiffness *= f;
                    s->ballast.damping *= f;
                    s->ballast_pitch.stiffness *= f;
                    s->ballast_pitch.damping *= f;
                }
            }
            if (missing)
                continue;
            const double shift = (double)(k - c_min) * P;
            for (int j = 0; j < body.n_fasteners; j++)
                body.x[j] = ft__wrap(src->x[j] + shift, seg->period);
            body.x_centre = ft__wrap(src->x_centre + shift, seg->period);
            seg->bodies[seg->n_bodies++] = body;
        }
    for (size_t d = 0; d < n_def; d++)
        if (!used[d]) {
            snprintf(err, errlen, "sleeper %ld: internal error (not in the segment)",
                     defects[d].sleeper);
            free(used);
            ft_cell_free(seg);
            return FT_ERR_INVALID;
        }
    free(used);
    if (seg->n_bodies == 0) {
        snprintf(err, errlen, "the defects remove every support of the segment");
        ft_cell_free(seg);
        return FT_ERR_INVALID;
    }
    return FT_OK;
}

/* The span of fq holding position x (cell coordinates): its first node and the distance from
 * it (0 when x is a node, within 1e-9 of the model's period). */
static void locate(const ft_floquet *fq, double x, size_t *node, double *xi)
{
    const double P = fq->cell.period;
    const double xr = ft__wrap(x - fq->x_cut, P);
    size_t i = 0;
    while (i + 2 < fq->n_nodes && fq->node_x[i + 1] <= xr)
        i++;
    double d = xr - fq->node_x[i];
    if (fabs(d) <= 1e-9 * P) {
        d = 0.0;
    } else if (fabs(fq->node_x[i + 1] - xr) <= 1e-9 * P) {
        if (i + 2 < fq->n_nodes) {
            i++;
            d = 0.0;
        } else {
            d = fq->node_x[i + 1] - fq->node_x[i]; /* the right cut: end of the last span */
        }
    }
    *node = i;
    *xi = d;
}

static ft_status plan_fail(ft_receptance_plan *p, ft_status st, const char *msg)
{
    snprintf(p->errmsg, sizeof p->errmsg, "receptance: %s", msg);
    return st;
}

/* The positions and defects of a request: finite, within 1e6 periods; defects on distinct
 * sleepers within 100000 sleepers, a fracture factor in (0, 1]. */
static ft_status check_request(ft_receptance_plan *p, const ft_cell *cell,
                               const ft_defect *defects, size_t n_def, const double *x_load,
                               size_t n_load, const double *x_resp, size_t n_resp)
{
    const double P = cell->period;
    if (n_load == 0 || n_resp == 0)
        return plan_fail(p, FT_ERR_INVALID, "no load or no response position");
    for (size_t i = 0; i < n_load; i++)
        if (!isfinite(x_load[i]) || fabs(x_load[i]) > 1e6 * P)
            return plan_fail(p, FT_ERR_INVALID, "a load position is not finite or too far");
    for (size_t j = 0; j < n_resp; j++)
        if (!isfinite(x_resp[j]) || fabs(x_resp[j]) > 1e6 * P)
            return plan_fail(p, FT_ERR_INVALID, "a response position is not finite or too far");
    if (n_def > 0 && cell->continuous)
        return plan_fail(p, FT_ERR_INVALID, "a continuous foundation has no sleepers to be defective");
    for (size_t d = 0; d < n_def; d++) {
        if (labs(defects[d].sleeper) > 100000)
            return plan_fail(p, FT_ERR_INVALID, "a defective sleeper is more than 100000 sleepers away");
        if (defects[d].kind == FT_DEFECT_FRACTURED
            && !(defects[d].stiffness_factor > 0.0 && defects[d].stiffness_factor <= 1.0))
            return plan_fail(p, FT_ERR_INVALID, "stiffness_factor must be in (0, 1]");
        for (size_t e = 0; e < d; e++)
            if (defects[e].sleeper == defects[d].sleeper)
                return plan_fail(p, FT_ERR_INVALID, "two defects on one sleeper");
    }
    return FT_OK;
}

/* The loaded structure with defects: the regular cell (cut at xc) and the segment of the
 * cells from the first to the last that holds a defect or a load, the loads its nodes. */
static ft_status build_defect_segment(ft_receptance_plan *p, const ft_cell *cell,
                                      const ft_defect *defects, size_t n_def,
                                      const double *x_load, size_t n_load, double f_max_hz,
                                      double *extra)
{
    const double P = cell->period, xc = p->x_cut;
    long c_lo = LONG_MAX, c_hi = LONG_MIN;
    for (size_t d = 0; d < n_def; d++) {
        const long c = (long)floor_div(ft_sleeper_x(cell, defects[d].sleeper) - xc, P);
        c_lo = c < c_lo ? c : c_lo;
        c_hi = c > c_hi ? c : c_hi;
    }
    for (size_t i = 0; i < n_load; i++) {
        const long c = (long)floor_div(x_load[i] - xc, P);
        c_lo = c < c_lo ? c : c_lo;
        c_hi = c > c_hi ? c : c_hi;
    }
    /* the missing sleepers may take every support of those cells (one sleeper per cell):
     * the segment then extends itself with regular cells until a support is left */
    size_t n_missing = 0;
    for (size_t d = 0; d < n_def; d++)
        n_missing += defects[d].kind == FT_DEFECT_MISSING;
    while (cell->n_bodies > 0 && (size_t)(c_hi - c_lo + 1) * cell->n_bodies <= n_missing)
        c_hi++;
    p->c_min = c_lo;
    p->n_cells = c_hi - c_lo + 1;
    if (p->n_cells > 2000)
        return plan_fail(p, FT_ERR_INVALID, "the loads and defects span more than 2000 cells");
    const ft_floquet_options fo = {.f_max_hz = f_max_hz, .force_cut = 1, .cut_x = xc};
    ft_status st = ft_floquet_create(&p->reg, cell, &fo);
    ft_cell segcell;
    char msg[200] = "";
    if (st == FT_OK)
        st = build_segment(cell, xc, p->c_min, p->n_cells, defects, n_def, &segcell, msg,
                           sizeof msg);
    if (st == FT_OK) {
        /* segment coordinates: xi = x - c_min P */
        const double off = (double)p->c_min * P;
        for (size_t i = 0; i < n_load; i++)
            extra[i] = x_load[i] - off;
        ft_floquet_options so = {.f_max_hz = f_max_hz, .force_cut = 1, .cut_x = xc,
                                 .extra_x = extra, .n_extra_x = n_load};
        st = ft_floquet_create(&p->seg, &segcell, &so);
        if (st != FT_OK)
            snprintf(msg, sizeof msg, "%s", ft_floquet_errmsg(p->seg));
        ft_cell_free(&segcell);
    } else if (!msg[0]) {
        snprintf(msg, sizeof msg, "%s", ft_floquet_errmsg(p->reg));
    }
    return st == FT_OK ? FT_OK : plan_fail(p, st, msg);
}

/* The load dofs of the loaded structure and, for each load, where each response lies: in the
 * loaded structure or in the k-th regular cell beside it, its span and the distance into it. */
static ft_status locate_points(ft_receptance_plan *p, size_t n_def, const double *x_load,
                               size_t n_load, const double *x_resp, size_t n_resp)
{
    ft_floquet *seg = p->seg;
    const double P = p->period, xc = p->x_cut;
    seg->load_dof = malloc(n_load * sizeof *seg->load_dof);
    if (!seg->load_dof)
        return FT_ERR_NOMEM;
    size_t nl = 0;
    const double off = (double)p->c_min * P;
    for (size_t i = 0; i < n_load; i++) {
        const double shift = n_def == 0 ? P * floor_div(x_load[i] - xc, P) : off;
        const size_t node = ft__floquet_node_at(seg, x_load[i] - shift);
        if (node == (size_t)-1 || node == 0)
            return plan_fail(p, FT_ERR_INVALID, "internal error (load node)");
        if (seg->rigid[node])
            p->load_rigid[i] = 1;
        else
            seg->load_dof[nl++] = seg->dof[2 * node];
        const double base = n_def == 0 ? shift : 0.0;
        for (size_t j = 0; j < n_resp; j++) {
            const double xr = x_resp[j] - base;
            const long c = (long)floor_div(xr - xc, P) - (n_def == 0 ? 0 : p->c_min);
            size_t node_r;
            double xi;
            long cell_r;
            if (c >= 0 && c < p->n_cells) {
                cell_r = 0;
                locate(seg, xr - (n_def == 0 ? 0.0 : off), &node_r, &xi);
            } else {
                cell_r = c < 0 ? c : c - (p->n_cells - 1);
                locate(p->reg, xr, &node_r, &xi);
            }
            p->resp_cell[i * n_resp + j] = cell_r;
            p->resp_node[i * n_resp + j] = node_r;
            p->resp_xi[i * n_resp + j] = xi;
        }
    }
    seg->n_load = nl;
    return FT_OK;
}

static ft_status plan_create(ft_receptance_plan **out, const ft_cell *cell,
                             const ft_defect *defects, size_t n_def, const double *x_load,
                             size_t n_load, const double *x_resp, size_t n_resp, double f_max_hz)
{
    *out = NULL;
    ft_receptance_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    *out = p;
    const double P = cell->period;
    p->period = P;
    ft_status st = check_request(p, cell, defects, n_def, x_load, n_load, x_resp, n_resp);
    if (st != FT_OK)
        return st;
    const size_t ne = n_load + n_load * n_resp;
    double *extra = malloc(ne * sizeof *extra);
    p->load_rigid = calloc(n_load, sizeof *p->load_rigid);
    p->resp_cell = malloc(n_load * n_resp * sizeof *p->resp_cell);
    p->resp_node = malloc(n_load * n_resp * sizeof *p->resp_node);
    p->resp_xi = malloc(n_load * n_resp * sizeof *p->resp_xi);
    if (!extra || !p->load_rigid || !p->resp_cell || !p->resp_node || !p->resp_xi) {
        free(extra);
        return FT_ERR_NOMEM;
    }
    /* The cut: a free rail section of the regular cell away from every load and response
     * point (all taken modulo the period). */
    for (size_t i = 0; i < n_load; i++)
        extra[i] = x_load[i];
    for (size_t j = 0; j < n_load * n_resp; j++)
        extra[n_load + j] = x_resp[j % n_resp];
    ft_floquet *tmp = NULL;
    ft_floquet_options fo = {.f_max_hz = f_max_hz, .extra_x = extra, .n_extra_x = ne};
    st = ft_floquet_create(&tmp, cell, &fo);
    if (st != FT_OK) {
        plan_fail(p, st, ft_floquet_errmsg(tmp));
        ft_floquet_destroy(tmp);
        free(extra);
        return st;
    }
    p->x_cut = ft_floquet_cut_position(tmp);
    ft_floquet_destroy(tmp);
    if (n_def == 0) {
        /* Each load is moved into cell 0 by whole periods, its responses with it. The loads
         * are nodes of the model; the responses are not. */
        for (size_t i = 0; i < n_load; i++)
            extra[i] = x_load[i] - P * floor_div(x_load[i] - p->x_cut, P);
        fo.n_extra_x = n_load;
        fo.force_cut = 1;
        fo.cut_x = p->x_cut;
        st = ft_floquet_create(&p->reg, cell, &fo);
        p->seg = p->reg;
        p->shared = 1;
        p->c_min = 0;
        p->n_cells = 1;
        if (st != FT_OK)
            plan_fail(p, st, ft_floquet_errmsg(p->reg));
    } else {
        st = build_defect_segment(p, cell, defects, n_def, x_load, n_load, f_max_hz, extra);
    }
    free(extra);
    if (st != FT_OK)
        return st;
    st = locate_points(p, n_def, x_load, n_load, x_resp, n_resp);
    if (st != FT_OK)
        return st;
    p->n_load = n_load;
    p->n_resp = n_resp;
    return FT_OK;
}

/* The one way to fail (status.h): NULL and the message in the thread's channel. */
ft_status ft_receptance_plan_create_defects(ft_receptance_plan **out, const ft_cell *cell,
                                            const ft_defect *defects, size_t n_def,
                                            const double *x_load, size_t n_load,
                                            const double *x_resp, size_t n_resp,
                                            double f_max_hz)
{
    ft_receptance_plan *p = NULL;
    const ft_status st = plan_create(&p, cell, defects, n_def, x_load, n_load, x_resp, n_resp,
                                     f_max_hz);
    FT__FINISH_CREATE(out, st, p, ft_receptance_plan_destroy);
    return st;
}

ft_status ft_receptance_plan_create(ft_receptance_plan **plan, const ft_cell *cell,
                                    const double *x_load, size_t n_load, const double *x_resp,
                                    size_t n_resp, double f_max_hz)
{
    return ft_receptance_plan_create_defects(plan, cell, NULL, 0, x_load, n_load, x_resp,
                                             n_resp, f_max_hz);
}

/* NULL (a plan that could not be made): the thread's last message. */
const char *ft_receptance_errmsg(const ft_receptance_plan *p) { return p ? p->errmsg : ft_errmsg(); }

void ft_receptance_plan_destroy(ft_receptance_plan *p)
{
    if (!p)
        return;
    if (!p->shared)
        ft_floquet_destroy(p->seg);
    ft_floquet_destroy(p->reg);
    FT__FREE_ALL(p->load_rigid, p->resp_cell, p->resp_node, p->resp_xi);
    free(p);
}

/* A null vector of a (numerically) singular 2x2 matrix N (row-major). */
static void null2(const double complex N[4], double complex v[2])
{
    const double r0 = cabs(N[0]) + cabs(N[1]), r1 = cabs(N[2]) + cabs(N[3]);
    if (r0 >= r1) {
        v[0] = N[1];
        v[1] = -N[0];
    } else {
        v[0] = N[3];
        v[1] = -N[2];
    }
    if (v[0] == 0.0 && v[1] == 0.0) {
        v[0] = 1.0;
        v[1] = 0.0;
    }
}

/* z^k for an integer k >= 0 by squaring (cpow(0, 0) would be NaN). */
static double complex ipow(double complex z, long k)
{
    double complex r = 1.0;
    while (k > 0) {
        if (k & 1)
            r *= z;
        z *= z;
        k >>= 1;
    }
    return r;
}


/* The closed 4x4 system (row-major A, overwritten) by the shared LU: its determinant into *det
 * (if not NULL) and, if b is not NULL, the solution of A x = b into b. Returns -1 for a
 * singular A (then *det = 0). */
static int lu4(double complex A[16], double complex *b, double complex *det)
{
    size_t piv[4];
    if (ft__zlu_factor(A, 4, 4, 1, piv) != 0) {
        if (det)
            *det = 0.0;
        return -1;
    }
    if (det) {
        double complex d = 1.0;
        for (int k = 0; k < 4; k++) {
            if (piv[k] != (size_t)k)
                d = -d;
            d *= A[4 * k + k];
        }
        *det = d;
    }
    if (b)
        ft__zlu_solve(A, 4, 4, 1, piv, b, 1, 1, 1);
    return 0;
}

/* (w, psi) at node `node` of a cell with cut displacements uB (w_L, psi_L, w_R, psi_R) and,
 * for the loaded structure, the particular solution column `load_col` (or -1). */
static void node_u(const ft_floquet *fq, size_t node, const double complex uB[4], long load_col,
                   double complex u[2])
{
    if (node == 0 || node + 1 == fq->n_nodes) {
        const int o = node == 0 ? 0 : 2;
        u[0] = uB[o];
        u[1] = uB[o + 1];
        return;
    }
    const size_t n = fq->n_int;
    for (int k = 0; k < 2; k++) {
        const long d = fq->dof[2 * node + (size_t)k];
        if (d < 0) { /* w of a rigid support */
            u[k] = 0.0;
            continue;
        }
        double complex v = load_col >= 0 ? fq->sol[(size_t)(4 + load_col) * n + (size_t)d] : 0.0;
        for (int c = 0; c < 4; c++)
            v -= fq->sol[(size_t)c * n + (size_t)d] * uB[c];
        u[k] = v;
    }
}

/* w at distance xi inside the span that starts at `node`: the state at the node follows from
 * the displacements of both span ends (s_L = T12^-1 (u_R - T11 u_L)), then w(xi) is the first
 * row of expm(A xi) applied to it: exact, whatever xi. */
static double complex span_w(const ft_floquet *fq, const ft__beam *beam, size_t node, double xi,
                             const double complex uB[4], long load_col)
{
    double complex uL[2], uR[2];
    node_u(fq, node, uB, load_col, uL);
    if (xi == 0.0)
        return uL[0];
    node_u(fq, node + 1, uB, load_col, uR);
    const double L = fq->node_x[node + 1] - fq->node_x[node];
    double complex T[16], Tx[16];
    ft__span_transfer(beam, L, T);
    ft__span_transfer(beam, xi, Tx);
    const double complex T12[4] = {T[2], T[3], T[6], T[7]};
    const double complex det = T12[0] * T12[3] - T12[1] * T12[2];
    const double complex r0 = uR[0] - T[0] * uL[0] - T[1] * uL[1];
    const double complex r1 = uR[1] - T[4] * uL[0] - T[5] * uL[1];
    const double complex M = (T12[3] * r0 - T12[1] * r1) / det;
    const double complex Q = (-T12[2] * r0 + T12[0] * r1) / det;
    return Tx[0] * uL[0] + Tx[1] * uL[1] + Tx[2] * M + Tx[3] * Q;
}


ft_status ft__rec_closure(ft_receptance_plan *p, double omega, int undamped, ft__closure *cl)
{
    ft_floquet *fq = p->reg;
    ft_bloch_wave waves[2];
    ft_status st = ft__floquet_bloch(fq, omega, undamped, waves);
    if (st != FT_OK) {
        snprintf(p->errmsg, sizeof p->errmsg, "receptance at %.9g Hz: %s", omega / (2 * M_PI),
                 ft_floquet_errmsg(fq));
        return st;
    }
    const double complex *S = fq->S;
    const double complex B[4] = {S[2], S[3], S[6], S[7]};
    const double complex Bt[4] = {S[2], S[6], S[3], S[7]};
    const double complex Sll[4] = {S[0], S[1], S[4], S[5]};
    const double complex Srr[4] = {S[10], S[11], S[14], S[15]};
    /* Waves decaying to +x (lambda_j) and to -x (1/lambda_j); a mono-coupled cell has a
     * second wave pair with lambda = 0 (it does not pass the rigid support). */
    double complex F[4], G[4];
    for (int j = 0; j < 2; j++) {
        double complex u[2], v[2];
        if (j < (int)ft_floquet_wave_count(fq)) {
            cl->lam[j] = cexp(waves[j].mu);
            double complex M[4], Mt[4];
            for (int i = 0; i < 4; i++)
                M[i] = cl->lam[j] * B[i] + Sll[i] + Srr[i] + Bt[i] / cl->lam[j];
            Mt[0] = M[0]; Mt[1] = M[2]; Mt[2] = M[1]; Mt[3] = M[3];
            null2(M, u);
            null2(Mt, v);
        } else {
            cl->lam[j] = 0.0;
            null2(Bt, u); /* B^T u = 0 */
            null2(B, v);  /* B v = 0   */
        }
        const double complex l = cl->lam[j];
        /* forces at the left end (right structure) and at the right end (left structure) */
        F[j] = (Sll[0] + l * B[0]) * u[0] + (Sll[1] + l * B[1]) * u[1];
        F[2 + j] = (Sll[2] + l * B[2]) * u[0] + (Sll[3] + l * B[3]) * u[1];
        G[j] = (l * Bt[0] + Srr[0]) * v[0] + (l * Bt[1] + Srr[1]) * v[1];
        G[2 + j] = (l * Bt[2] + Srr[2]) * v[0] + (l * Bt[3] + Srr[3]) * v[1];
        cl->U[j] = u[0]; cl->U[2 + j] = u[1];
        cl->V[j] = v[0]; cl->V[2 + j] = v[1];
    }
    if (ft__inv2(cl->U, cl->Ui) != 0 || ft__inv2(cl->V, cl->Vi) != 0) {
        snprintf(p->errmsg, sizeof p->errmsg, "receptance at %.9g Hz: degenerate Bloch waves",
                 omega / (2 * M_PI));
        return FT_ERR_NUMERIC;
    }
    for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++) {
            cl->ZR[2 * r + c] = F[2 * r] * cl->Ui[c] + F[2 * r + 1] * cl->Ui[2 + c];
            cl->ZL[2 * r + c] = G[2 * r] * cl->Vi[c] + G[2 * r + 1] * cl->Vi[2 + c];
        }
    return FT_OK;
}

ft_status ft__rec_condense(ft_receptance_plan *p, double omega, int undamped)
{
    ft_status st = ft__floquet_condense(p->reg, omega, undamped);
    if (st == FT_OK && !p->shared)
        st = ft__floquet_condense(p->seg, omega, undamped);
    if (st != FT_OK)
        snprintf(p->errmsg, sizeof p->errmsg, "receptance at %.9g Hz: %s", omega / (2 * M_PI),
                 ft_floquet_errmsg(st == FT_OK || p->shared ? p->reg : p->seg));
    return st;
}

void ft__rec_closed_matrix(const ft_receptance_plan *p, const ft__closure *cl,
                           double complex A[16])
{
    memcpy(A, p->seg->S, 16 * sizeof *A);
    for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++) {
            A[4 * r + c] += cl->ZL[2 * r + c];
            A[4 * (r + 2) + c + 2] += cl->ZR[2 * r + c];
        }
}

static ft_status receptance_eval(ft_receptance_plan *p, double omega, int undamped,
                                 double complex *alpha)
{
    ft__closure cl;
    ft_status st = ft__rec_condense(p, omega, undamped);
    if (st == FT_OK)
        st = ft__rec_closure(p, omega, undamped, &cl);
    if (st != FT_OK)
        return st;
    const ft_floquet *seg = p->seg;
    const size_t n = seg->n_int;
    size_t col = 0;
    ft__beam beam;
    ft__beam_at(&beam, &seg->cell.rail, seg->cell.continuous ? &seg->cell.foundation : NULL,
                omega, undamped);
    for (size_t i = 0; i < p->n_load; i++) {
        if (p->load_rigid[i]) {
            for (size_t j = 0; j < p->n_resp; j++)
                alpha[i * p->n_resp + j] = 0.0;
            continue;
        }
        /* condensed load on the cut, g = -K_BI K_II^-1 F, and the closed structure */
        double complex uB[4], A[16];
        for (int r = 0; r < 4; r++) {
            double complex acc = 0.0;
            for (size_t k = 0; k < n; k++)
                acc += seg->Kib[(size_t)r * n + k] * seg->sol[(4 + col) * n + k];
            uB[r] = -acc;
        }
        ft__rec_closed_matrix(p, &cl, A);
        if (lu4(A, uB, NULL) != 0) {
            snprintf(p->errmsg, sizeof p->errmsg, "receptance at %.9g Hz: singular system",
                     omega / (2 * M_PI));
            return FT_ERR_NUMERIC;
        }
        /* wave amplitudes leaving the loaded structure */
        const double complex a0 = cl.Ui[0] * uB[2] + cl.Ui[1] * uB[3];
        const double complex a1 = cl.Ui[2] * uB[2] + cl.Ui[3] * uB[3];
        const double complex b0 = cl.Vi[0] * uB[0] + cl.Vi[1] * uB[1];
        const double complex b1 = cl.Vi[2] * uB[0] + cl.Vi[3] * uB[1];
        for (size_t j = 0; j < p->n_resp; j++) {
            const long m = p->resp_cell[i * p->n_resp + j];
            const size_t node = p->resp_node[i * p->n_resp + j];
            const double xi = p->resp_xi[i * p->n_resp + j];
            double complex w;
            if (m == 0) {
                w = span_w(seg, &beam, node, xi, uB, (long)col);
            } else {
                double complex ub[4];
                const long k = m > 0 ? m : -m;
                const double complex e0 = ipow(cl.lam[0], k - 1), e1 = ipow(cl.lam[1], k - 1);
                const double complex *U = cl.U, *V = cl.V;
                if (m > 0) { /* left end: U L^(m-1) a, right end: U L^m a */
                    const double complex c0 = e0 * a0, c1 = e1 * a1;
                    ub[0] = U[0] * c0 + U[1] * c1;
                    ub[1] = U[2] * c0 + U[3] * c1;
                    ub[2] = U[0] * c0 * cl.lam[0] + U[1] * c1 * cl.lam[1];
                    ub[3] = U[2] * c0 * cl.lam[0] + U[3] * c1 * cl.lam[1];
                } else { /* right end: V L^(|m|-1) b, left end: V L^|m| b */
                    const double complex c0 = e0 * b0, c1 = e1 * b1;
                    ub[2] = V[0] * c0 + V[1] * c1;
                    ub[3] = V[2] * c0 + V[3] * c1;
                    ub[0] = V[0] * c0 * cl.lam[0] + V[1] * c1 * cl.lam[1];
                    ub[1] = V[2] * c0 * cl.lam[0] + V[3] * c1 * cl.lam[1];
                }
                w = span_w(p->reg, &beam, node, xi, ub, -1);
            }
            alpha[i * p->n_resp + j] = w;
        }
        col++;
    }
    return FT_OK;
}

ft_status ft_receptance_eval(ft_receptance_plan *p, double omega, int undamped,
                             double complex *alpha)
{
    return ft__publish(receptance_eval(p, omega, undamped, alpha), p->errmsg);
}
