/* Sparse assembly and the CHOLMOD factor of the time-domain module. */
#include "timedomain/td_internal.h"

#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int ft__td_triplets_add(td_triplets *t, long r, long c, double k, double m, double cv, double ce)
{
    if (r < 0 || c < 0)
        return 0; /* eliminated dof */
    if (t->n == t->cap) {
        const size_t cap = t->cap ? 2 * t->cap : 1024;
        int *nr = realloc(t->r, cap * sizeof *nr);
        if (!nr)
            return -1;
        t->r = nr;
        int *nc = realloc(t->c, cap * sizeof *nc);
        if (!nc)
            return -1;
        t->c = nc;
        double *nv = realloc(t->v, 4 * cap * sizeof *nv);
        if (!nv)
            return -1;
        t->v = nv;
        t->cap = cap;
    }
    t->r[t->n] = (int)r;
    t->c[t->n] = (int)c;
    double *v = t->v + 4 * t->n;
    v[0] = k;
    v[1] = m;
    v[2] = cv;
    v[3] = ce;
    t->n++;
    return 0;
}

void ft__td_triplets_free(td_triplets *t)
{
    free(t->r);
    free(t->c);
    free(t->v);
    memset(t, 0, sizeof *t);
}

void ft__td_pattern_free(td_pattern *p)
{
    free(p->rp);
    free(p->ci);
    free(p->diag);
    memset(p, 0, sizeof *p);
}

/* Rows by counting sort, columns sorted by insertion within each (short) row, duplicates
 * summed. Every diagonal entry is present (added if missing). */
int ft__td_pattern_build(td_pattern *p, size_t n, const td_triplets *t, double *vals[4])
{
    memset(p, 0, sizeof *p);
    for (int k = 0; k < 4; k++)
        vals[k] = NULL;
    p->n = n;
    size_t *cnt = calloc(n + 1, sizeof *cnt);
    size_t *order = malloc((t->n + n + 1) * sizeof *order);
    if (!cnt || !order) {
        free(cnt);
        free(order);
        return -1;
    }
    for (size_t e = 0; e < t->n; e++)
        cnt[t->r[e] + 1]++;
    for (size_t i = 0; i < n; i++)
        cnt[i + 1] += cnt[i];
    /* cnt[i] is now the start of row i among the triplets */
    size_t *pos = malloc((n + 1) * sizeof *pos);
    if (!pos) {
        free(cnt);
        free(order);
        return -1;
    }
    memcpy(pos, cnt, (n + 1) * sizeof *pos);
    for (size_t e = 0; e < t->n; e++)
        order[pos[t->r[e]]++] = e;
    free(pos);
    /* merged rows */
    p->rp = malloc((n + 1) * sizeof *p->rp);
    p->diag = malloc((n ? n : 1) * sizeof *p->diag);
    int *ci = malloc((t->n + n + 1) * sizeof *ci);
    double *v[4];
    for (int k = 0; k < 4; k++)
        v[k] = calloc(t->n + n + 1, sizeof **v);
    if (!p->rp || !p->diag || !ci || !v[0] || !v[1] || !v[2] || !v[3]) {
        free(cnt);
        free(order);
        free(ci);
        for (int k = 0; k < 4; k++)
            free(v[k]);
        ft__td_pattern_free(p);
        return -1;
    }
    size_t nnz = 0;
    for (size_t i = 0; i < n; i++) {
        p->rp[i] = nnz;
        const size_t row0 = nnz;
        /* the diagonal first, so that every row has it */
        ci[nnz] = (int)i;
        for (int k = 0; k < 4; k++)
            v[k][nnz] = 0.0;
        nnz++;
        for (size_t q = cnt[i]; q < cnt[i + 1]; q++) {
            const size_t e = order[q];
            const int c = t->c[e];
            size_t at = row0;
            while (at < nnz && ci[at] != c)
                at++;
            if (at == nnz) {
                ci[nnz] = c;
                for (int k = 0; k < 4; k++)
                    v[k][nnz] = 0.0;
                nnz++;
            }
            for (int k = 0; k < 4; k++)
                v[k][at] += t->v[4 * e + (size_t)k];
        }
        /* insertion sort of the row by column */
        for (size_t a = row0 + 1; a < nnz; a++) {
            const int c = ci[a];
            double tv[4];
            for (int k = 0; k < 4; k++)
                tv[k] = v[k][a];
            size_t b = a;
            while (b > row0 && ci[b - 1] > c) {
                ci[b] = ci[b - 1];
                for (int k = 0; k < 4; k++)
                    v[k][b] = v[k][b - 1];
                b--;
            }
            ci[b] = c;
            for (int k = 0; k < 4; k++)
                v[k][b] = tv[k];
        }
        for (size_t a = row0; a < nnz; a++)
            if (ci[a] == (int)i)
                p->diag[i] = a;
    }
    p->rp[n] = nnz;
    p->nnz = nnz;
    p->ci = ci;
    for (int k = 0; k < 4; k++)
        vals[k] = v[k];
    free(cnt);
    free(order);
    return 0;
}

void ft__td_factor_free(td_factor *f)
{
    free(f->band);
    free(f->sepv);
    free(f->sepr);
    free(f->slo);
    free(f->shi);
    free(f->Sp);
    free(f->Si);
    free(f->Sx);
    free(f->Sdinv);
    free(f->runs);
    memset(f, 0, sizeof *f);
}

/* Copy CHOLMOD's columns into the band and separator storage. */
static ft_status to_band(td_factor *f, const int *Lp, const int *Li, const int *Lnz,
                         const double *Lx)
{
    const size_t n = f->n, ni = f->n_int, S = f->n_seg, ns = n - ni;
    /* bandwidth, separator rows per segment */
    size_t bw = 1, nsx = 0;
    int *mark = malloc((ns ? ns : 1) * sizeof *mark);
    if (!mark)
        return FT_ERR_NOMEM;
    f->maxlen = 0;
    for (size_t s = 0; s < S; s++) {
        const size_t a = f->seg[s], b = f->seg[s + 1];
        if (b - a > f->maxlen)
            f->maxlen = b - a;
        for (size_t r = 0; r < ns; r++)
            mark[r] = 0;
        size_t cnt = 0;
        for (size_t j = a; j < b; j++)
            for (int q = Lp[j]; q < Lp[j] + Lnz[j]; q++) {
                const size_t i = (size_t)Li[q];
                if (i < ni) {
                    if (i < j || i >= b) {
                        free(mark);
                        return FT_ERR_NUMERIC; /* segments not independent */
                    }
                    if (i - j > bw)
                        bw = i - j;
                } else if (!mark[i - ni]) {
                    mark[i - ni] = 1;
                    cnt++;
                }
            }
        if (cnt > nsx)
            nsx = cnt;
    }
    if (bw < 4)
        bw = 4; /* padded with zeros: the two-chain kernel handles bandwidths up to 4 */
    f->bw = bw;
    f->nsx = nsx;
    f->band = calloc((ni ? ni : 1) * (bw + 1), sizeof *f->band);
    f->sepv = calloc(ni * nsx > 0 ? ni * nsx : 1, sizeof *f->sepv);
    f->sepr = calloc(S * nsx > 0 ? S * nsx : 1, sizeof *f->sepr);
    if (!f->band || !f->sepv || !f->sepr) {
        free(mark);
        return FT_ERR_NOMEM;
    }
    for (size_t s = 0; s < S; s++) {
        const size_t a = f->seg[s], b = f->seg[s + 1];
        for (size_t r = 0; r < ns; r++)
            mark[r] = -1;
        int used = 0;
        for (size_t j = a; j < b; j++)
            for (int q = Lp[j]; q < Lp[j] + Lnz[j]; q++) {
                const size_t i = (size_t)Li[q];
                if (i == j) {
                    if (!(Lx[q] > 0.0)) {
                        free(mark);
                        return FT_ERR_NUMERIC;
                    }
                    f->band[j * (bw + 1)] = 1.0 / Lx[q];
                } else if (i < ni) {
                    f->band[j * (bw + 1) + (i - j)] = Lx[q];
                } else {
                    int t = mark[i - ni];
                    if (t < 0) {
                        t = used++;
                        mark[i - ni] = t;
                        f->sepr[s * nsx + (size_t)t] = (int)(i - ni);
                    }
                    /* fill that has decayed below 1e-200 (of entries of order 1e0..1e8) is
                     * dropped: it is negligible, and denormal products are very slow */
                    f->sepv[j * nsx + (size_t)t] = fabs(Lx[q]) > 1e-200 ? Lx[q] : 0.0;
                }
            }
    }
    free(mark);
    /* the columns where each slot is nonzero */
    f->slo = malloc((S * nsx > 0 ? S * nsx : 1) * sizeof *f->slo);
    f->shi = malloc((S * nsx > 0 ? S * nsx : 1) * sizeof *f->shi);
    if (!f->slo || !f->shi)
        return FT_ERR_NOMEM;
    for (size_t s = 0; s < S; s++)
        for (size_t t = 0; t < nsx; t++) {
            size_t lo = f->seg[s + 1], hi = f->seg[s];
            for (size_t j = f->seg[s]; j < f->seg[s + 1]; j++)
                if (f->sepv[j * nsx + t] != 0.0) {
                    if (j < lo)
                        lo = j;
                    hi = j + 1;
                }
            if (hi <= lo)
                lo = hi = f->seg[s];
            f->slo[s * nsx + t] = lo;
            f->shi[s * nsx + t] = hi;
        }
    /* the separator block */
    size_t nz = 0;
    for (size_t j = ni; j < n; j++)
        nz += (size_t)Lnz[j];
    f->Sp = malloc((ns + 1) * sizeof *f->Sp);
    f->Si = malloc((nz ? nz : 1) * sizeof *f->Si);
    f->Sx = malloc((nz ? nz : 1) * sizeof *f->Sx);
    f->Sdinv = malloc((ns ? ns : 1) * sizeof *f->Sdinv);
    if (!f->Sp || !f->Si || !f->Sx || !f->Sdinv)
        return FT_ERR_NOMEM;
    size_t k = 0;
    for (size_t j = ni; j < n; j++) {
        f->Sp[j - ni] = (int)k;
        for (int q = Lp[j]; q < Lp[j] + Lnz[j]; q++) {
            f->Si[k] = Li[q] - (int)ni;
            f->Sx[k] = Lx[q];
            k++;
        }
        if (f->Si[f->Sp[j - ni]] != (int)(j - ni) || !(f->Sx[f->Sp[j - ni]] > 0.0))
            return FT_ERR_NUMERIC;
        f->Sdinv[j - ni] = 1.0 / f->Sx[f->Sp[j - ni]];
    }
    f->Sp[ns] = (int)k;
    f->work_len = n + 8;
    /* the permutation as runs of consecutive dofs (a few: the segments are natural ranges) */
    size_t nr = 0;
    for (size_t k = 0; k < n; k++)
        if (k == 0 || f->perm[k] != f->perm[k - 1] + 1)
            nr++;
    f->runs = malloc(3 * (nr ? nr : 1) * sizeof *f->runs);
    if (!f->runs)
        return FT_ERR_NOMEM;
    f->n_runs = 0;
    for (size_t k = 0; k < n; k++) {
        if (k == 0 || f->perm[k] != f->perm[k - 1] + 1) {
            size_t *r = f->runs + 3 * f->n_runs++;
            r[0] = k;
            r[1] = (size_t)f->perm[k];
            r[2] = 0;
        }
        f->runs[3 * (f->n_runs - 1) + 2]++;
    }
    return FT_OK;
}

ft_status ft__td_factor_build(td_factor *f, const td_pattern *p, const double *vals,
                          const td_ordering *ord)
{
    memset(f, 0, sizeof *f);
    const size_t n = p->n;
    cholmod_common cm;
    if (!cholmod_start(&cm))
        return FT_ERR_NOMEM;
    cm.print = 0;
    cm.error_handler = NULL;
    cm.nmethods = 1;
    cm.method[0].ordering = CHOLMOD_GIVEN;
    cm.postorder = 0;
    cm.supernodal = CHOLMOD_SIMPLICIAL;
    cm.final_ll = 1;
    cm.final_pack = 1;
    cm.final_monotonic = 1;
    ft_status st = FT_OK;
    /* lower triangle (stype -1), columns = rows of the symmetric full pattern */
    size_t nnz_low = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t q = p->rp[i]; q < p->rp[i + 1]; q++)
            if ((size_t)p->ci[q] >= i)
                nnz_low++;
    cholmod_sparse *A = cholmod_allocate_sparse(n, n, nnz_low, 1, 1, -1, CHOLMOD_REAL, &cm);
    cholmod_factor *L = NULL;
    if (!A) {
        st = FT_ERR_NOMEM;
        goto done;
    }
    {
        int *Ap = A->p, *Ai = A->i;
        double *Ax = A->x;
        size_t k = 0;
        for (size_t j = 0; j < n; j++) {
            Ap[j] = (int)k;
            for (size_t q = p->rp[j]; q < p->rp[j + 1]; q++)
                if ((size_t)p->ci[q] >= j) {
                    Ai[k] = p->ci[q];
                    Ax[k] = vals[q];
                    k++;
                }
        }
        Ap[n] = (int)k;
    }
    L = cholmod_analyze_p(A, ord->perm, NULL, 0, &cm);
    if (!L) {
        st = cm.status == CHOLMOD_OUT_OF_MEMORY ? FT_ERR_NOMEM : FT_ERR_NUMERIC;
        goto done;
    }
    if (!cholmod_factorize(A, L, &cm) || cm.status == CHOLMOD_NOT_POSDEF || L->minor < n) {
        st = cm.status == CHOLMOD_OUT_OF_MEMORY ? FT_ERR_NOMEM : FT_ERR_NUMERIC;
        goto done;
    }
    if (L->is_super || !L->is_ll) {
        if (!cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, L, &cm)) {
            st = FT_ERR_NUMERIC;
            goto done;
        }
    }
    {
        const int *Perm = L->Perm;
        for (size_t j = 0; j < n; j++)
            if (Perm[j] != ord->perm[j]) {
                st = FT_ERR_NUMERIC; /* CHOLMOD did not keep the given ordering */
                goto done;
            }
        f->n = n;
        f->perm = ord->perm;
        f->n_seg = ord->n_seg;
        f->seg = ord->seg;
        f->n_int = ord->seg[ord->n_seg];
        st = to_band(f, L->p, L->i, L->nz, L->x);
    }
done:
    if (L)
        cholmod_free_factor(&L, &cm);
    if (A)
        cholmod_free_sparse(&A, &cm);
    cholmod_finish(&cm);
    if (st != FT_OK)
        ft__td_factor_free(f);
    return st;
}

/* Band sweeps of one segment [a, a + len) (generic bandwidth). */
/* One segment's band sweeps for any half bandwidth, row by row as dot products of finished
 * values: the terms of the older values first (three partial sums, off the critical path), the
 * value finished by the previous row last, so that the rows' dependency chain carries one
 * fused multiply-add and one multiply per row (the column form paid bw updates and a
 * store-to-load forwarding of vector stores on every row). */
static void band_fwd1(const double *band, size_t bw, double *y, size_t a, size_t len)
{
    const size_t w1 = bw + 1, end = a + len;
    for (size_t j = a; j < end; j++) {
        const size_t dm = j - a < bw ? j - a : bw;
        double s0 = y[j], s1 = 0.0, s2 = 0.0;
        size_t d = 2;
        for (; d + 2 <= dm; d += 3) {
            s0 -= band[(j - d) * w1 + d] * y[j - d];
            s1 -= band[(j - d - 1) * w1 + d + 1] * y[j - d - 1];
            s2 -= band[(j - d - 2) * w1 + d + 2] * y[j - d - 2];
        }
        for (; d <= dm; d++)
            s0 -= band[(j - d) * w1 + d] * y[j - d];
        double t = s0 + (s1 + s2);
        if (dm >= 1)
            t -= band[(j - 1) * w1 + 1] * y[j - 1];
        y[j] = t * band[j * w1];
    }
}
static void band_bwd1(const double *band, size_t bw, double *y, size_t a, size_t len)
{
    const size_t w1 = bw + 1, end = a + len;
    for (size_t j = end; j-- > a;) {
        const double *Lb = band + j * w1;
        const size_t dm = j + bw < end ? bw : end - 1 - j;
        double s0 = y[j], s1 = 0.0, s2 = 0.0;
        size_t d = 2;
        for (; d + 2 <= dm; d += 3) {
            s0 -= Lb[d] * y[j + d];
            s1 -= Lb[d + 1] * y[j + d + 1];
            s2 -= Lb[d + 2] * y[j + d + 2];
        }
        for (; d <= dm; d++)
            s0 -= Lb[d] * y[j + d];
        double t = s0 + (s1 + s2);
        if (dm >= 1)
            t -= Lb[1] * y[j + 1];
        y[j] = t * Lb[0];
    }
}

static void band_fwd2(const double *band, double *y, size_t ja, size_t la, size_t jb, size_t lb)
{
    const size_t len = la < lb ? la : lb;
    double a0 = y[ja], a1 = y[ja + 1], a2 = y[ja + 2], a3 = y[ja + 3];
    double b0 = y[jb], b1 = y[jb + 1], b2 = y[jb + 2], b3 = y[jb + 3];
    size_t k = 0;
    for (; k < len; k++) {
        const double *La = band + (ja + k) * 5, *Lb = band + (jb + k) * 5;
        const double ya = a0 * La[0], yb = b0 * Lb[0];
        y[ja + k] = ya;
        y[jb + k] = yb;
        a0 = a1 - La[1] * ya;
        b0 = b1 - Lb[1] * yb;
        a1 = a2 - La[2] * ya;
        b1 = b2 - Lb[2] * yb;
        a2 = a3 - La[3] * ya;
        b2 = b3 - Lb[3] * yb;
        a3 = (k + 4 < la ? y[ja + k + 4] : 0.0) - La[4] * ya;
        b3 = (k + 4 < lb ? y[jb + k + 4] : 0.0) - Lb[4] * yb;
    }
    /* write the pending window back and finish the longer segment */
    const double wa[4] = {a0, a1, a2, a3}, wb[4] = {b0, b1, b2, b3};
    for (size_t d = 0; d < 4; d++) {
        if (k + d < la)
            y[ja + k + d] = wa[d];
        if (k + d < lb)
            y[jb + k + d] = wb[d];
    }
    if (la > k)
        band_fwd1(band, 4, y, ja + k, la - k);
    if (lb > k)
        band_fwd1(band, 4, y, jb + k, lb - k);
}

static void band_bwd2(const double *band, double *y, size_t ja, size_t la, size_t jb,
                      size_t lb)
{
    const size_t len = la < lb ? la : lb;
    /* the tails beyond the common length first */
    if (la > len)
        band_bwd1(band, 4, y, ja + len, la - len);
    if (lb > len)
        band_bwd1(band, 4, y, jb + len, lb - len);
    double a1 = len < la ? y[ja + len] : 0.0, a2 = len + 1 < la ? y[ja + len + 1] : 0.0;
    double a3 = len + 2 < la ? y[ja + len + 2] : 0.0, a4 = len + 3 < la ? y[ja + len + 3] : 0.0;
    double b1 = len < lb ? y[jb + len] : 0.0, b2 = len + 1 < lb ? y[jb + len + 1] : 0.0;
    double b3 = len + 2 < lb ? y[jb + len + 2] : 0.0, b4 = len + 3 < lb ? y[jb + len + 3] : 0.0;
    for (size_t k = len; k-- > 0;) {
        const size_t ia = ja + k, ib = jb + k;
        const double *La = band + ia * 5, *Lb = band + ib * 5;
        const double sa = y[ia] - La[4] * a4 - La[3] * a3 - La[2] * a2;
        const double sb = y[ib] - Lb[4] * b4 - Lb[3] * b3 - Lb[2] * b2;
        const double xa = (sa - La[1] * a1) * La[0];
        const double xb = (sb - Lb[1] * b1) * Lb[0];
        y[ia] = xa;
        y[ib] = xb;
        a4 = a3;
        a3 = a2;
        a2 = a1;
        a1 = xa;
        b4 = b3;
        b3 = b2;
        b2 = b1;
        b1 = xb;
    }
}

/* The band sweeps of the segment interiors, forward (L) or backward (L^T), two segments at a
 * time (the bandwidth-4 kernels interleave their dependency chains). */
static inline void band_sweeps(const td_factor *f, double *y, int forward)
{
    const size_t S = f->n_seg, bw = f->bw, *seg = f->seg;
    const double *band = f->band;
    for (size_t s = 0; s < S; s += 2) {
        const size_t la = seg[s + 1] - seg[s];
        const size_t lb = s + 1 < S ? seg[s + 2] - seg[s + 1] : 0;
        if (bw == 4 && lb >= 4 && la >= 4) {
            if (forward)
                band_fwd2(band, y, seg[s], la, seg[s + 1], lb);
            else
                band_bwd2(band, y, seg[s], la, seg[s + 1], lb);
            continue;
        }
        for (int k = 0; k < (lb ? 2 : 1); k++) {
            const size_t a = seg[s + (size_t)k], len = k ? lb : la;
            if (forward)
                band_fwd1(band, bw, y, a, len);
            else
                band_bwd1(band, bw, y, a, len);
        }
    }
}

TD_KERNEL void ft__td_factor_solve(const td_factor *f, double *x, double *work)
{
    const size_t n = f->n, ni = f->n_int, S = f->n_seg, nsx = f->nsx;
    const double *sepv = f->sepv;
    const int *sepr = f->sepr;
    double *y = work, *ys = work + ni;
    for (size_t r = 0; r < f->n_runs; r++) {
        const size_t *q = f->runs + 3 * r;
        memcpy(y + q[0], x + q[1], q[2] * sizeof *y);
    }
    for (size_t k = n; k < n + 8; k++)
        y[k] = 0.0;
    band_sweeps(f, y, 1);
    /* separator right-hand sides: ys -= sum_j L(sep, j) y_j, over the columns where the fill
     * has not decayed */
    for (size_t s = 0; s < S; s++)
        for (size_t t = 0; t < nsx; t++) {
            double a0 = 0.0, a1 = 0.0;
            const size_t lo = f->slo[s * nsx + t], hi = f->shi[s * nsx + t];
            size_t j = lo;
            for (; j + 1 < hi; j += 2) {
                a0 += sepv[j * nsx + t] * y[j];
                a1 += sepv[(j + 1) * nsx + t] * y[j + 1];
            }
            if (j < hi)
                a0 += sepv[j * nsx + t] * y[j];
            ys[sepr[s * nsx + t]] -= a0 + a1;
        }
    /* the separator block */
    const size_t ns = n - ni;
    const int *Sp = f->Sp, *Si = f->Si;
    const double *Sx = f->Sx, *Sd = f->Sdinv;
    for (size_t j = 0; j < ns; j++) {
        const double yj = ys[j] * Sd[j];
        ys[j] = yj;
        for (int q = Sp[j] + 1; q < Sp[j + 1]; q++)
            ys[Si[q]] -= Sx[q] * yj;
    }
    for (size_t j = ns; j-- > 0;) {
        double a = ys[j];
        for (int q = Sp[j] + 1; q < Sp[j + 1]; q++)
            a -= Sx[q] * ys[Si[q]];
        ys[j] = a * Sd[j];
    }
    /* separator terms of the backward sweep, applied to the right-hand side where the fill
     * has not decayed */
    for (size_t s = 0; s < S; s++)
        for (size_t t = 0; t < nsx; t++) {
            const double yt = ys[sepr[s * nsx + t]];
            for (size_t j = f->slo[s * nsx + t]; j < f->shi[s * nsx + t]; j++)
                y[j] -= sepv[j * nsx + t] * yt;
        }
    band_sweeps(f, y, 0);
    for (size_t r = 0; r < f->n_runs; r++) {
        const size_t *q = f->runs + 3 * r;
        memcpy(x + q[1], y + q[0], q[2] * sizeof *y);
    }
}

/* ---- diagonal storage ------------------------------------------------------------------- */

#define DIA_MAX 12 /* widest band kept in diagonal storage */

int ft__td_dia_build(td_dia *d, const td_pattern *p)
{
    memset(d, 0, sizeof *d);
    d->n = p->n;
    int bw = 0;
    for (size_t i = 0; i < p->n; i++)
        for (size_t q = p->rp[i]; q < p->rp[i + 1]; q++) {
            const int off = abs(p->ci[q] - (int)i);
            if (off > bw)
                bw = off;
        }
    d->bw = bw > DIA_MAX ? 6 : bw;
    for (size_t i = 0; i < p->n; i++)
        for (size_t q = p->rp[i]; q < p->rp[i + 1]; q++)
            if (abs(p->ci[q] - (int)i) > d->bw)
                d->nx++;
    if (d->nx) {
        d->xr = malloc(d->nx * sizeof *d->xr);
        d->xc = malloc(d->nx * sizeof *d->xc);
        d->xq = malloc(d->nx * sizeof *d->xq);
        if (!d->xr || !d->xc || !d->xq) {
            ft__td_dia_free(d);
            return -1;
        }
        size_t k = 0;
        for (size_t i = 0; i < p->n; i++)
            for (size_t q = p->rp[i]; q < p->rp[i + 1]; q++)
                if (abs(p->ci[q] - (int)i) > d->bw) {
                    d->xr[k] = (int)i;
                    d->xc[k] = p->ci[q];
                    d->xq[k] = q;
                    k++;
                }
    }
    return 0;
}

double *ft__td_dia_values(const td_dia *d, const td_pattern *p, const double *vals)
{
    const size_t n = d->n, nd = 2 * (size_t)d->bw + 1;
    double *D = calloc((n ? n : 1) * nd, sizeof *D);
    if (!D)
        return NULL;
    for (size_t i = 0; i < n; i++)
        for (size_t q = p->rp[i]; q < p->rp[i + 1]; q++) {
            const int off = p->ci[q] - (int)i;
            if (abs(off) <= d->bw)
                D[(size_t)(off + d->bw) * n + i] = vals[q];
        }
    return D;
}

void ft__td_dia_free(td_dia *d)
{
    free(d->xr);
    free(d->xc);
    free(d->xq);
    memset(d, 0, sizeof *d);
}
