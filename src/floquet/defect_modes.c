/* Localised (defect) modes of the undamped infinite track, counted (docs/theory-bands.md,
 * "Counting the defect modes in a stopping band").
 *
 * The infinite track = left semi-infinite regular track + defect segment + right semi-infinite
 * regular track. Wittrick-Williams with the segment's end dofs retained (Wittrick and Williams,
 * Q. J. Mech. Appl. Math. 24 (1971) 263-284) gives J = J_L + J_R + J0_seg + s{D_seg}, D_seg =
 * S_seg + diag(Z_L, Z_R); J_L, J_R (the half tracks clamped at the cut) are infinite but the
 * same for the regular track cut the same way around one regular cell, which has no mode in a
 * stopping band. So inside one stopping band of the regular track the number of defect modes
 * below f, up to a constant, is
 *
 *     N(f) = J0_seg(f) + s{D_seg(f)} - J0_cell(f) - s{D_cell(f)},
 *     D_cell = S_cell + diag(Z_L, Z_R)
 *
 * exact and finite: every mode is counted whatever its distance from the others or from an
 * edge. The stopping bands come from the count-based band edges (edges.c); each mode is
 * isolated and refined by bisection on N (as the Wittrick-Williams algorithm does). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floquet/receptance_internal.h"
#include "util/error.h"

/* Band edges to 1e-14 relative; the counted bands start 1e-12 (relative) inside them, where
 * the closure is still accurate (its two waves differ by ~sqrt(1e-12) = 1e-6 in lambda). A mode
 * closer to an edge than that is not localised to any useful extent. */
#define EDGE_TOL 1e-14
#define EDGE_HAIR 1e-12
/* Modes are refined to this relative width of their bracket. */
#define MODE_TOL 1e-13

/* The number of negative eigenvalues of the real symmetric part of A (4 x 4, row-major), by
 * the eigenvalues of its diagonal scaling (a congruence: Sylvester's law keeps the inertia),
 * so that forces and moments weigh alike. Returns -1 if LAPACK fails. */
static int sym4_neg(const double complex A[16])
{
    double d[4], W[16], ev[4];
    for (int i = 0; i < 4; i++) {
        const double a = fabs(creal(A[5 * i]));
        d[i] = a > 0.0 && isfinite(a) ? 1.0 / sqrt(a) : 1.0;
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            W[4 * i + j] = 0.5 * creal(A[4 * i + j] + A[4 * j + i]) * d[i] * d[j];
    if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 4, W, 4, ev) != 0)
        return -1;
    int n = 0;
    for (int i = 0; i < 4; i++)
        n += ev[i] < 0.0;
    return n;
}

/* N(f) once; FT_ERR_NUMERIC at a singular point of a condensation (a clamped natural frequency
 * of a piece of the model), where the caller moves f by a hair. */
static ft_status count_once(ft_receptance_plan *p, double f, long *n, int *passing)
{
    const double omega = 2.0 * M_PI * f;
    p->reg->counting = 1;
    p->seg->counting = 1;
    ft_status st = ft__rec_condense(p, omega, 1);
    p->reg->counting = 0;
    p->seg->counting = 0;
    if (st != FT_OK)
        return st; /* the message is set */
    long js = 0, jr = 0;
    const ft_floquet *bad = p->seg;
    st = ft__floquet_clamped_count(p->seg, omega, &js);
    if (st == FT_OK) {
        bad = p->reg;
        st = ft__floquet_clamped_count(p->reg, omega, &jr);
    }
    if (st != FT_OK) {
        snprintf(p->errmsg, sizeof p->errmsg, "defect modes at %.9g Hz: %s", f,
                 ft_floquet_errmsg(bad));
        return st;
    }
    ft__closure cl;
    st = ft__rec_closure(p, omega, 1, &cl);
    if (st != FT_OK)
        return st;
    *passing = cabs(cl.lam[0]) > 1.0 - 1e-12 || cabs(cl.lam[1]) > 1.0 - 1e-12;
    double complex A[16], R[16];
    ft__rec_closed_matrix(p, &cl, A);
    memcpy(R, p->reg->S, sizeof R);
    for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++) {
            R[4 * r + c] += cl.ZL[2 * r + c];
            R[4 * (r + 2) + c + 2] += cl.ZR[2 * r + c];
        }
    const int ns = sym4_neg(A), nr = sym4_neg(R);
    if (ns < 0 || nr < 0) {
        snprintf(p->errmsg, sizeof p->errmsg, "defect modes at %.9g Hz: eigenvalues failed", f);
        return FT_ERR_NUMERIC;
    }
    *n = js + ns - jr - nr;
    return FT_OK;
}

static ft_status count_at(ft_receptance_plan *p, double f, long *n)
{
    int passing = 0;
    ft_status st = count_once(p, f, n, &passing);
    if (st == FT_ERR_NUMERIC)
        st = count_once(p, f * (1.0 + 1e-13), n, &passing);
    /* the band edges decide the bands (counted): 1e-12 inside an edge a wave's |lambda| may
     * round to 1, where the closure is still real to round-off, so `passing` is not trusted */
    (void)passing;
    return st;
}

typedef struct finder {
    ft_receptance_plan *p;
    double *f_hz;
    size_t max, n;
} finder;

/* The modes in (lo, hi), counted nlo and nhi below the ends: halved until each piece holds
 * one, then that one bisected to MODE_TOL (a piece narrower than that holding several gives
 * them all at its centre: a multiple mode). */
static ft_status isolate(finder *F, double lo, long nlo, double hi, long nhi, int depth)
{
    /* a count that decreases is round-off of the counts far above the validated range (seen
     * at 66 kHz on the classic track): that piece gives no mode (docs/theory-bands.md) */
    if (nhi <= nlo)
        return FT_OK;
    const double mid = 0.5 * (lo + hi);
    if (hi - lo <= MODE_TOL * hi || mid <= lo || mid >= hi || depth > 200) {
        for (long k = nlo; k < nhi; k++)
            if (F->n < F->max)
                F->f_hz[F->n++] = mid;
        return FT_OK;
    }
    long nm;
    ft_status st = count_at(F->p, mid, &nm);
    if (st == FT_OK)
        st = isolate(F, lo, nlo, mid, nm, depth + 1);
    if (st == FT_OK)
        st = isolate(F, mid, nm, hi, nhi, depth + 1);
    return st;
}

static ft_status defect_modes(ft_receptance_plan *p, double f_lo, double f_hi, size_t n_scan,
                              double *f_hz, size_t max, size_t *n)
{
    *n = 0;
    if (p->shared) {
        snprintf(p->errmsg, sizeof p->errmsg, "defect modes: the track has no defect");
        return FT_ERR_INVALID;
    }
    if (!(f_lo > 0.0) || !(f_hi > f_lo) || !isfinite(f_hi) || n_scan < 2) {
        snprintf(p->errmsg, sizeof p->errmsg, "defect modes: need 0 < f_lo < f_hi, n_scan >= 2");
        return FT_ERR_INVALID;
    }
    double *edges = NULL;
    size_t ne = 0;
    int first_pass = 0;
    char msg[200] = "";
    ft_status st = ft__floquet_band_edges(&p->reg, 1, f_lo, f_hi, n_scan, EDGE_TOL, &edges, &ne,
                                          &first_pass, msg, sizeof msg);
    if (st != FT_OK) {
        snprintf(p->errmsg, sizeof p->errmsg, "defect modes: band edges %s", msg);
        return st;
    }
    finder F = {p, f_hz, max, 0};
    int passing = first_pass;
    for (size_t k = 0; k <= ne && st == FT_OK; k++, passing = !passing) {
        if (passing)
            continue;
        /* a stopping band: from f_lo or just above an edge to f_hi or just below one */
        const double a = k == 0 ? f_lo : edges[k - 1] * (1.0 + EDGE_HAIR);
        const double b = k == ne ? f_hi : edges[k] * (1.0 - EDGE_HAIR);
        if (!(a < b))
            continue;
        long na = 0, nb = 0;
        st = count_at(p, a, &na);
        if (st == FT_OK)
            st = count_at(p, b, &nb);
        if (st == FT_OK)
            st = isolate(&F, a, na, b, nb, 0);
    }
    free(edges);
    *n = F.n;
    return st;
}

ft_status ft_receptance_defect_modes(ft_receptance_plan *p, double f_lo, double f_hi,
                                     size_t n_scan, double *f_hz, size_t max, size_t *n)
{
    return ft__publish(defect_modes(p, f_lo, f_hi, n_scan, f_hz, max, n), p->errmsg);
}
