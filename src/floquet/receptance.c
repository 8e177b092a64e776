/* Receptance of the infinite periodic track (docs/theory-receptance.md). */
#include "floqtrack/receptance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floquet/floquet_internal.h"

struct ft_receptance_plan {
    ft_floquet *fq;
    size_t n_load, n_resp;
    size_t *load_node;      /* node of each load (in the cell)                     */
    int *load_rigid;        /* the load acts on a rigid support: no response      */
    long *resp_cell;        /* n_load x n_resp: cell index of the response         */
    size_t *resp_node;      /* n_load x n_resp: node of the response in that cell  */
    char errmsg[256];
};

static double floor_div(double x, double p) { return floor(x / p); }

ft_status ft_receptance_plan_create(ft_receptance_plan **out, const ft_cell *cell,
                                    const double *x_load, size_t n_load, const double *x_resp,
                                    size_t n_resp, double f_max_hz)
{
    *out = NULL;
    ft_receptance_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    *out = p;
    if (n_load == 0 || n_resp == 0) {
        snprintf(p->errmsg, sizeof p->errmsg, "receptance: no load or no response position");
        return FT_ERR_INVALID;
    }
    const double P = cell->period;
    double *extra = malloc((n_load + n_load * n_resp) * sizeof *extra);
    p->load_node = malloc(n_load * sizeof *p->load_node);
    p->load_rigid = calloc(n_load, sizeof *p->load_rigid);
    p->resp_cell = malloc(n_load * n_resp * sizeof *p->resp_cell);
    p->resp_node = malloc(n_load * n_resp * sizeof *p->resp_node);
    if (!extra || !p->load_node || !p->load_rigid || !p->resp_cell || !p->resp_node) {
        free(extra);
        return FT_ERR_NOMEM;
    }
    size_t ne = 0;
    for (size_t i = 0; i < n_load; i++) {
        if (!isfinite(x_load[i])) {
            free(extra);
            snprintf(p->errmsg, sizeof p->errmsg, "receptance: load position is not finite");
            return FT_ERR_INVALID;
        }
        const double shift = P * floor_div(x_load[i], P);
        extra[ne++] = x_load[i] - shift;
        for (size_t j = 0; j < n_resp; j++) {
            if (!isfinite(x_resp[j]) || fabs(x_resp[j]) > 1e6 * P) {
                free(extra);
                snprintf(p->errmsg, sizeof p->errmsg,
                         "receptance: response position %g m is not finite or too far", x_resp[j]);
                return FT_ERR_INVALID;
            }
            extra[ne++] = x_resp[j] - shift; /* wrapped by the Floquet plan */
        }
    }
    ft_floquet_options fo = {.f_max_hz = f_max_hz, .extra_x = extra, .n_extra_x = ne};
    ft_status st = ft_floquet_create(&p->fq, cell, &fo);
    if (st != FT_OK) {
        snprintf(p->errmsg, sizeof p->errmsg, "%s", ft_floquet_errmsg(p->fq));
        free(extra);
        return st;
    }
    ft_floquet *fq = p->fq;
    const double xc = fq->x_cut;
    fq->load_dof = malloc(n_load * sizeof *fq->load_dof);
    if (!fq->load_dof) {
        free(extra);
        return FT_ERR_NOMEM;
    }
    size_t nl = 0;
    for (size_t i = 0; i < n_load; i++) {
        const double xl = extra[i * (1 + n_resp)];
        const size_t node = ft__floquet_node_at(fq, xl);
        const long cell_of_load = (long)floor_div(xl - xc, P);
        p->load_node[i] = node;
        if (node == (size_t)-1 || node == 0) {
            free(extra);
            snprintf(p->errmsg, sizeof p->errmsg, "receptance: internal error (load node)");
            return FT_ERR_INVALID;
        }
        if (fq->rigid[node]) {
            p->load_rigid[i] = 1;
        } else {
            fq->load_dof[nl++] = fq->dof[2 * node];
        }
        for (size_t j = 0; j < n_resp; j++) {
            const double xr = extra[i * (1 + n_resp) + 1 + j];
            p->resp_cell[i * n_resp + j] = (long)floor_div(xr - xc, P) - cell_of_load;
            p->resp_node[i * n_resp + j] = ft__floquet_node_at(fq, xr);
        }
    }
    fq->n_load = nl;
    p->n_load = n_load;
    p->n_resp = n_resp;
    free(extra);
    return FT_OK;
}

const char *ft_receptance_errmsg(const ft_receptance_plan *p) { return p ? p->errmsg : "out of memory"; }

void ft_receptance_plan_destroy(ft_receptance_plan *p)
{
    if (!p)
        return;
    ft_floquet_destroy(p->fq);
    free(p->load_node);
    free(p->load_rigid);
    free(p->resp_cell);
    free(p->resp_node);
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

static int inv2(const double complex M[4], double complex R[4])
{
    const double complex det = M[0] * M[3] - M[1] * M[2];
    if (det == 0.0)
        return -1;
    R[0] = M[3] / det;
    R[1] = -M[1] / det;
    R[2] = -M[2] / det;
    R[3] = M[0] / det;
    return 0;
}

/* Solve the 4x4 system A x = b (row-major A), partial pivoting. */
static int solve4(double complex A[16], double complex b[4])
{
    for (int k = 0; k < 4; k++) {
        int p = k;
        for (int i = k + 1; i < 4; i++)
            if (cabs(A[4 * i + k]) > cabs(A[4 * p + k]))
                p = i;
        if (A[4 * p + k] == 0.0)
            return -1;
        if (p != k) {
            for (int j = 0; j < 4; j++) {
                double complex t = A[4 * k + j]; A[4 * k + j] = A[4 * p + j]; A[4 * p + j] = t;
            }
            double complex t = b[k]; b[k] = b[p]; b[p] = t;
        }
        for (int i = k + 1; i < 4; i++) {
            const double complex l = A[4 * i + k] / A[4 * k + k];
            for (int j = k; j < 4; j++)
                A[4 * i + j] -= l * A[4 * k + j];
            b[i] -= l * b[k];
        }
    }
    for (int i = 3; i >= 0; i--) {
        double complex acc = b[i];
        for (int j = i + 1; j < 4; j++)
            acc -= A[4 * i + j] * b[j];
        b[i] = acc / A[4 * i + i];
    }
    return 0;
}

/* w at node `node` of a cell with boundary displacements uB (w_L, psi_L, w_R, psi_R) and, for
 * the loaded cell, the particular solution column `load_col` (or -1). */
static double complex node_w(const ft_floquet *fq, size_t node, const double complex uB[4],
                             long load_col)
{
    if (node == 0)
        return uB[0];
    if (fq->rigid[node])
        return 0.0;
    const size_t n = fq->n_int;
    const long d = fq->dof[2 * node];
    double complex w = load_col >= 0 ? fq->sol[(size_t)(4 + load_col) * n + (size_t)d] : 0.0;
    for (int c = 0; c < 4; c++)
        w -= fq->sol[(size_t)c * n + (size_t)d] * uB[c];
    return w;
}

ft_status ft_receptance_eval(ft_receptance_plan *p, double omega, int undamped,
                             double complex *alpha)
{
    ft_floquet *fq = p->fq;
    ft_status st = ft__floquet_condense(fq, omega, undamped);
    ft_bloch_wave waves[2];
    if (st == FT_OK)
        st = ft__floquet_bloch(fq, omega, undamped, waves);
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
    double complex lam[2], U[4], F[4], V[4], G[4];
    for (int j = 0; j < 2; j++) {
        double complex u[2], v[2];
        if (j < (int)ft_floquet_wave_count(fq)) {
            lam[j] = cexp(waves[j].mu);
            double complex M[4], Mt[4];
            for (int i = 0; i < 4; i++) {
                M[i] = lam[j] * B[i] + Sll[i] + Srr[i] + Bt[i] / lam[j];
            }
            Mt[0] = M[0]; Mt[1] = M[2]; Mt[2] = M[1]; Mt[3] = M[3];
            null2(M, u);
            null2(Mt, v);
        } else {
            lam[j] = 0.0;
            null2(Bt, u); /* B^T u = 0 */
            null2(B, v);  /* B v = 0   */
        }
        /* forces at the left end (right structure) and at the right end (left structure) */
        const double complex f0 = (Sll[0] + lam[j] * B[0]) * u[0] + (Sll[1] + lam[j] * B[1]) * u[1];
        const double complex f1 = (Sll[2] + lam[j] * B[2]) * u[0] + (Sll[3] + lam[j] * B[3]) * u[1];
        const double complex g0 = (lam[j] * Bt[0] + Srr[0]) * v[0] + (lam[j] * Bt[1] + Srr[1]) * v[1];
        const double complex g1 = (lam[j] * Bt[2] + Srr[2]) * v[0] + (lam[j] * Bt[3] + Srr[3]) * v[1];
        U[j] = u[0]; U[2 + j] = u[1];
        F[j] = f0; F[2 + j] = f1;
        V[j] = v[0]; V[2 + j] = v[1];
        G[j] = g0; G[2 + j] = g1;
    }
    double complex Ui[4], Vi[4], ZR[4], ZL[4];
    if (inv2(U, Ui) != 0 || inv2(V, Vi) != 0) {
        snprintf(p->errmsg, sizeof p->errmsg, "receptance at %.9g Hz: degenerate Bloch waves",
                 omega / (2 * M_PI));
        return FT_ERR_NUMERIC;
    }
    for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++) {
            ZR[2 * r + c] = F[2 * r] * Ui[c] + F[2 * r + 1] * Ui[2 + c];
            ZL[2 * r + c] = G[2 * r] * Vi[c] + G[2 * r + 1] * Vi[2 + c];
        }
    const size_t n = fq->n_int;
    size_t col = 0;
    for (size_t i = 0; i < p->n_load; i++) {
        if (p->load_rigid[i]) {
            for (size_t j = 0; j < p->n_resp; j++)
                alpha[i * p->n_resp + j] = 0.0;
            continue;
        }
        /* condensed load on the cut, g = -K_BI K_II^-1 F, and the closed cell */
        double complex uB[4], A[16];
        for (int r = 0; r < 4; r++) {
            double complex acc = 0.0;
            for (size_t k = 0; k < n; k++)
                acc += fq->Kib[(size_t)r * n + k] * fq->sol[(4 + col) * n + k];
            uB[r] = -acc;
        }
        memcpy(A, S, sizeof A);
        for (int r = 0; r < 2; r++)
            for (int c = 0; c < 2; c++) {
                A[4 * r + c] += ZL[2 * r + c];
                A[4 * (r + 2) + c + 2] += ZR[2 * r + c];
            }
        if (solve4(A, uB) != 0) {
            snprintf(p->errmsg, sizeof p->errmsg, "receptance at %.9g Hz: singular system",
                     omega / (2 * M_PI));
            return FT_ERR_NUMERIC;
        }
        /* wave amplitudes leaving the loaded cell */
        const double complex a0 = Ui[0] * uB[2] + Ui[1] * uB[3];
        const double complex a1 = Ui[2] * uB[2] + Ui[3] * uB[3];
        const double complex b0 = Vi[0] * uB[0] + Vi[1] * uB[1];
        const double complex b1 = Vi[2] * uB[0] + Vi[3] * uB[1];
        for (size_t j = 0; j < p->n_resp; j++) {
            const long m = p->resp_cell[i * p->n_resp + j];
            const size_t node = p->resp_node[i * p->n_resp + j];
            double complex w;
            if (m == 0) {
                w = node_w(fq, node, uB, (long)col);
            } else {
                double complex ub[4];
                const long k = m > 0 ? m : -m;
                const double complex e0 = ipow(lam[0], k - 1), e1 = ipow(lam[1], k - 1);
                if (m > 0) { /* left end: U L^(m-1) a, right end: U L^m a */
                    const double complex c0 = e0 * a0, c1 = e1 * a1;
                    ub[0] = U[0] * c0 + U[1] * c1;
                    ub[1] = U[2] * c0 + U[3] * c1;
                    ub[2] = U[0] * c0 * lam[0] + U[1] * c1 * lam[1];
                    ub[3] = U[2] * c0 * lam[0] + U[3] * c1 * lam[1];
                } else { /* right end: V L^(|m|-1) b, left end: V L^|m| b */
                    const double complex c0 = e0 * b0, c1 = e1 * b1;
                    ub[2] = V[0] * c0 + V[1] * c1;
                    ub[3] = V[2] * c0 + V[3] * c1;
                    ub[0] = V[0] * c0 * lam[0] + V[1] * c1 * lam[1];
                    ub[1] = V[2] * c0 * lam[0] + V[3] * c1 * lam[1];
                }
                w = node_w(fq, node, ub, -1);
            }
            alpha[i * p->n_resp + j] = w;
        }
        col++;
    }
    return FT_OK;
}
