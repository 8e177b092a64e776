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

/* Band edges to 1e-14 relative (above the rail's shear cut-off they hold to ~1e-12 only: two
 * scans of 7726.4-7728.5 Hz on the classic track differ by 1e-12 at the upper edge). Each end
 * of a stopping band is counted at the first of the points 1e-12, 2e-12, 4e-12, ... (relative)
 * in from its edge where the least attenuated wave of the regular track decays by DECAY_MIN
 * nepers per period. Nearer an edge the closure is ill-conditioned (its two waves coalesce)
 * and the edge's last digits may put a point in the passing band, where the count is wrong
 * (seen as a count that falls by one across a band, and a mode found or lost with the range);
 * a mode there is localised over more than 1/DECAY_MIN = 2e5 cells (120 km on 0.6 m), which
 * no finite track holds and any damping removes, and is not reported (docs/theory-bands.md).
 * The decay grows with the distance from the edge, so every reported mode decays by more. */
#define EDGE_TOL 1e-14
#define EDGE_HAIR 1e-12
#define DECAY_MIN 5e-6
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

/* N(f) once, and the decay per period of the least attenuated wave of the regular track
 * (-ln max|lambda|: 0 in a passing band); FT_ERR_NUMERIC at a singular point of a condensation
 * (a clamped natural frequency of a piece of the model), where the caller moves f by a hair. */
static ft_status count_once(ft_receptance_plan *p, double f, long *n, double *decay)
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
    const double lam_max = fmax(cabs(cl.lam[0]), cabs(cl.lam[1]));
    *decay = lam_max < 1.0 ? -log(lam_max) : 0.0;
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

static ft_status count_at(ft_receptance_plan *p, double f, long *n, double *decay)
{
    ft_status st = count_once(p, f, n, decay);
    if (st == FT_ERR_NUMERIC)
        st = count_once(p, f * (1.0 + 1e-13), n, decay);
    return st;
}

typedef struct finder {
    ft_receptance_plan *p;
    double *f_hz;
    size_t max, n; /* n counts every mode; the first max are written */
} finder;

/* The modes in (lo, hi), counted nlo and nhi below the ends: halved until each piece holds
 * one, then that one bisected to MODE_TOL (a piece narrower than that holding several gives
 * them all at its centre: a multiple mode). A count that falls is numerical trouble: the count
 * is exact arithmetic's non-decreasing spectral shift inside a stopping band. */
static ft_status isolate(finder *F, double lo, long nlo, double hi, long nhi, int depth)
{
    if (nhi < nlo) {
        snprintf(F->p->errmsg, sizeof F->p->errmsg,
                 "defect modes: the mode count falls from %ld to %ld between %.12g and %.12g Hz "
                 "inside a stopping band (numerical trouble: the count cannot decrease there)",
                 nlo, nhi, lo, hi);
        return FT_ERR_NUMERIC;
    }
    if (nhi == nlo)
        return FT_OK;
    const double mid = 0.5 * (lo + hi);
    if (hi - lo <= MODE_TOL * hi || mid <= lo || mid >= hi || depth > 200) {
        for (long k = nlo; k < nhi; k++, F->n++)
            if (F->n < F->max)
                F->f_hz[F->n] = mid;
        return FT_OK;
    }
    long nm;
    double decay;
    ft_status st = count_at(F->p, mid, &nm, &decay);
    if (st == FT_OK)
        st = isolate(F, lo, nlo, mid, nm, depth + 1);
    if (st == FT_OK)
        st = isolate(F, mid, nm, hi, nhi, depth + 1);
    return st;
}

/* One end of the counted part of a stopping band: from `start` (dir = +1 the band's lower end,
 * -1 its upper; `exact` when start is an end of the range, not an edge, and may itself be
 * counted) inwards until the least attenuated wave decays by DECAY_MIN per period, not beyond
 * `stop` (the band's middle). *f = NAN if there is no such point before `stop`. */
static ft_status band_end(ft_receptance_plan *p, double start, double dir, int exact,
                          double stop, double *f, long *n)
{
    for (double h = exact ? 0.0 : EDGE_HAIR;; h = h > 0.0 ? 2.0 * h : EDGE_HAIR) {
        double decay = 0.0;
        *f = start * (1.0 + dir * h);
        if (dir * (*f - stop) >= 0.0) {
            *f = NAN;
            return FT_OK;
        }
        const ft_status st = count_at(p, *f, n, &decay);
        if (st != FT_OK || decay >= DECAY_MIN)
            return st;
    }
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
        /* a stopping band: from f_lo or an edge to f_hi or the next edge */
        const double lo = k == 0 ? f_lo : edges[k - 1];
        const double hi = k == ne ? f_hi : edges[k];
        const double mid = 0.5 * (lo + hi);
        double a = lo, b = hi;
        long na = 0, nb = 0;
        st = band_end(p, lo, +1.0, k == 0, mid, &a, &na);
        if (st == FT_OK)
            st = band_end(p, hi, -1.0, k == ne, mid, &b, &nb);
        if (st == FT_OK && a < b)
            st = isolate(&F, a, na, b, nb, 0);
    }
    free(edges);
    *n = st == FT_OK ? F.n : 0;
    return st;
}

ft_status ft_receptance_defect_modes(ft_receptance_plan *p, double f_lo, double f_hi,
                                     size_t n_scan, double *f_hz, size_t max, size_t *n)
{
    return ft__publish(defect_modes(p, f_lo, f_hi, n_scan, f_hz, max, n), p->errmsg);
}
