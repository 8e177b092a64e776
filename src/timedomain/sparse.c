/* Sparse assembly and the CHOLMOD factor of the time-domain module. */
#include "timedomain/td_internal.h"

#include <cholmod.h>
#include <stdlib.h>
#include <string.h>

int td_triplets_add(td_triplets *t, long r, long c, double k, double m, double cv, double ce)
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

void td_triplets_free(td_triplets *t)
{
    free(t->r);
    free(t->c);
    free(t->v);
    memset(t, 0, sizeof *t);
}

void td_pattern_free(td_pattern *p)
{
    free(p->rp);
    free(p->ci);
    free(p->diag);
    memset(p, 0, sizeof *p);
}

/* Rows by counting sort, columns sorted by insertion within each (short) row, duplicates
 * summed. Every diagonal entry is present (added if missing). */
int td_pattern_build(td_pattern *p, size_t n, const td_triplets *t, double *vals[4])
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
        td_pattern_free(p);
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

void td_factor_free(td_factor *f)
{
    free(f->Lp);
    free(f->Li);
    free(f->Lx);
    free(f->dinv);
    free(f->perm);
    memset(f, 0, sizeof *f);
}

ft_status td_factor_build(td_factor *f, const td_pattern *p, const double *vals)
{
    memset(f, 0, sizeof *f);
    const size_t n = p->n;
    cholmod_common cm;
    if (!cholmod_start(&cm))
        return FT_ERR_NOMEM;
    cm.print = 0;
    cm.error_handler = NULL;
    cm.nmethods = 1;
    cm.method[0].ordering = CHOLMOD_NATURAL; /* the dofs are numbered along the track: banded */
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
    L = cholmod_analyze(A, &cm);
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
        const int *Lp = L->p, *Li = L->i, *Lnz = L->nz, *Perm = L->Perm;
        const double *Lx = L->x;
        size_t nz = 0;
        for (size_t j = 0; j < n; j++)
            nz += (size_t)Lnz[j];
        f->n = n;
        f->Lp = malloc((n + 1) * sizeof *f->Lp);
        f->Li = malloc((nz ? nz : 1) * sizeof *f->Li);
        f->Lx = malloc((nz ? nz : 1) * sizeof *f->Lx);
        f->dinv = malloc((n ? n : 1) * sizeof *f->dinv);
        if (!f->Lp || !f->Li || !f->Lx || !f->dinv) {
            st = FT_ERR_NOMEM;
            goto done;
        }
        size_t k = 0;
        for (size_t j = 0; j < n; j++) {
            f->Lp[j] = (int)k;
            for (int q = Lp[j]; q < Lp[j] + Lnz[j]; q++) {
                f->Li[k] = Li[q];
                f->Lx[k] = Lx[q];
                k++;
            }
            /* the diagonal is the first entry of each column */
            if (f->Li[f->Lp[j]] != (int)j || !(f->Lx[f->Lp[j]] > 0.0)) {
                st = FT_ERR_NUMERIC;
                goto done;
            }
            f->dinv[j] = 1.0 / f->Lx[f->Lp[j]];
        }
        f->Lp[n] = (int)k;
        int identity = 1;
        if (Perm)
            for (size_t j = 0; j < n; j++)
                if (Perm[j] != (int)j)
                    identity = 0;
        if (!identity) {
            f->perm = malloc(n * sizeof *f->perm);
            if (!f->perm) {
                st = FT_ERR_NOMEM;
                goto done;
            }
            memcpy(f->perm, Perm, n * sizeof *f->perm);
        }
    }
done:
    if (L)
        cholmod_free_factor(&L, &cm);
    if (A)
        cholmod_free_sparse(&A, &cm);
    cholmod_finish(&cm);
    if (st != FT_OK)
        td_factor_free(f);
    return st;
}

void td_factor_solve(const td_factor *f, double *x, double *work)
{
    const size_t n = f->n;
    const int *Lp = f->Lp, *Li = f->Li;
    const double *Lx = f->Lx, *dinv = f->dinv;
    double *y = x;
    if (f->perm) {
        for (size_t k = 0; k < n; k++)
            work[k] = x[f->perm[k]];
        y = work;
    }
    /* L y = b */
    for (size_t j = 0; j < n; j++) {
        const double yj = y[j] * dinv[j];
        y[j] = yj;
        for (int q = Lp[j] + 1; q < Lp[j + 1]; q++)
            y[Li[q]] -= Lx[q] * yj;
    }
    /* L^T x = y */
    for (size_t j = n; j-- > 0;) {
        double acc = y[j];
        for (int q = Lp[j] + 1; q < Lp[j + 1]; q++)
            acc -= Lx[q] * y[Li[q]];
        y[j] = acc * dinv[j];
    }
    if (f->perm)
        for (size_t k = 0; k < n; k++)
            x[f->perm[k]] = work[k];
}
