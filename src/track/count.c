/* Counting the natural frequencies of the two-rail cell (docs/theory-two-rail.md, "Band edges
 * by count"; Wittrick and Williams, Q. J. Mech. Appl. Math. 24 (1971) 263-284).
 *
 * A line (one family of a symmetric track, or both rails) is assembled from members whose
 * exact dynamic stiffness is known: rail spans, and sleepers condensed onto their fasteners.
 * Its natural frequencies below omega closed periodically (u_R = u_L) or anti-periodically
 * (u_R = -u_L) number J = J0 + s{K_II} + s{S_LL + S_RR +- (S_LR + S_RL)}, the inertia of the
 * interior system and of the closed cut matrix (a Schur complement keeps the count: Haynsworth
 * 1968), J0 the natural frequencies of the members with every node the assembly sees clamped:
 *  - each rail span clamped at both ends (ft__span_clamped_count);
 *  - each sleeper with its rail seats' fasteners clamped: by the same rule inside it,
 *    J0 = sum of its beam elements clamped at both ends on their bed (none for a rigid body:
 *    springs and masses have no modes of their own) + s{A_ss}, A_ss its own dofs' dynamic
 *    stiffness with the pads to the clamped fasteners.
 * A family line of a symmetric track sees only the sleeper's motions of its symmetry (its
 * condensed K_00 +- K_01 is the Schur complement of that half of A_ss: the reflection y -> -y
 * commutes with A_ss). So s{A_ss} is taken on the reflection's symmetric or antisymmetric
 * subspace (Sylvester: the inertia of P^T A P for any basis P of it), and each beam element has
 * its mirror image (the mesh is symmetric, a node at the centre): half of the elements' clamped
 * modes are of each symmetry, those of the elements on one side. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floquet/edges.h"
#include "floquet/span.h"
#include "model/model_internal.h"
#include "track/count.h"
#include "util/linalg.h"

/* The reflection basis of one family of a type: basis vector k = c[2k] e_{d[2k]} + c[2k+1]
 * e_{d[2k+1]} (d = -1: no second term). */
typedef struct fam_basis {
    size_t m;
    long *d;
    double *c;
} fam_basis;

typedef struct type_count {
    fam_basis fam[2];           /* symmetric, antisymmetric (split cells only)              */
    double *B;                  /* n_s^2: the projected matrix                              */
    lapack_int *ipiv;
    double *work;
    lapack_int lwork;
} type_count;

struct ft__tr_counter {
    ft_track_floquet *fq;
    size_t n_types;
    type_count *tc;
    double *lw[4];              /* the band work of line[0..1], alt[0..1]                   */
    long *len_count;            /* a clamped count per span length (the longest list)        */
};

long ft__tr_sym_negcount(double *K, size_t n, lapack_int *ipiv, double *work, lapack_int lwork)
{
    if (n == 0)
        return 0;
    if (LAPACKE_dsytrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, K, (lapack_int)n, ipiv, work,
                            lwork) < 0)
        return -1;
    /* 1 x 1 blocks by sign; a 2 x 2 block has one negative eigenvalue when its determinant is
     * negative, two when it is positive with a negative trace */
    long neg = 0;
    for (size_t k = 0; k < n; k++) {
        if (ipiv[k] > 0) {
            neg += K[k * n + k] < 0.0;
            continue;
        }
        const double a = K[k * n + k], b = K[k * n + k + 1], c = K[(k + 1) * n + k + 1];
        const double det = a * c - b * b;
        neg += det < 0.0 ? 1 : (a + c < 0.0 ? 2 : 0);
        k++;
    }
    return neg;
}

long ft__tr_line_kii_negcount(const ft__tr_line *ln)
{
    const size_t n = ln->n_int, kl = (size_t)ln->kl, ld = kl + 1;
    double *W = ln->cnt_w;
    for (size_t j = 0; j < n; j++)
        for (size_t i = j; i < n && i <= j + kl; i++) {
            const double complex v = n <= TR_DENSE_MAX ? ln->Kii[j * n + i]
                                                       : ln->Kii[j * (3 * kl + 1) + 2 * kl + i - j];
            W[j * ld + i - j] = creal(v);
        }
    return (long)ft__sym_band_negcount(W, n, kl, ln->scale);
}

/* The mirror of sleeper dof d under y -> -y and the sign it takes (w even, psi odd): -1 when
 * the mesh has no mirror node. */
static long mirror_dof(const ft__tr_type *t, long d, int *sign)
{
    *sign = 1;
    if (!t->beam || d == t->pitch_dof) { /* rigid: heave, roll (odd), pitch */
        *sign = !t->beam && d == 1 ? -1 : 1;
        return d;
    }
    const double tol = 1e-9 * t->sl.body.length;
    for (size_t i = 0; i < t->n_nodes; i++)
        for (int k = 0; k < 2; k++) {
            const int crack_side = i == t->crack_node && t->crack_dof[k] == d
                                   && t->dof[2 * i + (size_t)k] != d;
            if (t->dof[2 * i + (size_t)k] != d && !crack_side)
                continue;
            *sign = k ? -1 : 1;
            if (i == t->crack_node) /* at the centre: the two faces of the crack swap */
                return crack_side ? t->dof[2 * i + (size_t)k] : t->crack_dof[k];
            for (size_t j = 0; j < t->n_nodes; j++)
                if (fabs(t->y[j] + t->y[i]) <= tol)
                    return t->dof[2 * j + (size_t)k];
            return -1;
        }
    return -1;
}

/* The bases of both families of a type: each orbit {d, R d} of the reflection gives one
 * vector e_d + f sigma_d e_Rd to family f = +1 or -1 (a fixed dof: to the family of its sign). */
static ft_status type_bases(const ft__tr_type *t, type_count *tc)
{
    const size_t ns = (size_t)t->n_s;
    for (int f = 0; f < 2; f++) {
        tc->fam[f].d = malloc(2 * (ns ? ns : 1) * sizeof *tc->fam[f].d);
        tc->fam[f].c = malloc(2 * (ns ? ns : 1) * sizeof *tc->fam[f].c);
        if (!tc->fam[f].d || !tc->fam[f].c)
            return FT_ERR_NOMEM;
    }
    for (long d = 0; d < (long)ns; d++) {
        int sg;
        const long r = mirror_dof(t, d, &sg);
        if (r < 0)
            return FT_ERR_INVALID;
        if (r < d)
            continue;
        for (int f = 0; f < 2; f++) {
            const double fs = f ? -1.0 : 1.0;
            fam_basis *b = &tc->fam[f];
            if (r == d && sg * fs < 0.0)
                continue;
            b->d[2 * b->m] = d;
            b->c[2 * b->m] = 1.0;
            b->d[2 * b->m + 1] = r == d ? -1 : r;
            b->c[2 * b->m + 1] = fs * sg;
            b->m++;
        }
    }
    return tc->fam[0].m + tc->fam[1].m == ns ? FT_OK : FT_ERR_INVALID;
}

static ft_status counter_alloc(ft__tr_counter *c, char *err, size_t errlen)
{
    ft_track_floquet *fq = c->fq;
    size_t max_len = 1;
    ft__tr_line *ls[4] = {&fq->line[0], &fq->line[1], &fq->alt[0], &fq->alt[1]};
    for (int i = 0; i < 4; i++) {
        if (!ls[i]->n_nodes)
            continue;
        c->lw[i] = malloc((ls[i]->n_int ? ls[i]->n_int : 1) * ((size_t)ls[i]->kl + 1)
                          * sizeof *c->lw[i]);
        if (!c->lw[i])
            return FT_ERR_NOMEM;
        ls[i]->cnt_w = c->lw[i];
        max_len = ls[i]->n_len > max_len ? ls[i]->n_len : max_len;
    }
    c->len_count = malloc(max_len * sizeof *c->len_count);
    c->tc = calloc(fq->types.n ? fq->types.n : 1, sizeof *c->tc);
    if (!c->len_count || !c->tc)
        return FT_ERR_NOMEM;
    c->n_types = fq->types.n;
    for (size_t k = 0; k < fq->types.n; k++) {
        ft__tr_type *t = &fq->types.t[k];
        type_count *tc = &c->tc[k];
        const size_t ns = (size_t)t->n_s;
        tc->lwork = (lapack_int)(64 * ns);
        tc->B = malloc(ns * ns * sizeof *tc->B);
        tc->ipiv = malloc(ns * sizeof *tc->ipiv);
        tc->work = malloc((size_t)tc->lwork * sizeof *tc->work);
        t->cnt_A = malloc(ns * ns * sizeof *t->cnt_A);
        if (!tc->B || !tc->ipiv || !tc->work || !t->cnt_A)
            return FT_ERR_NOMEM;
        if (fq->split) {
            const ft_status st = type_bases(t, tc);
            if (st == FT_ERR_INVALID)
                snprintf(err, errlen, "bands: the mesh of a beam sleeper of a symmetric cell is "
                         "not symmetric (internal error)");
            if (st != FT_OK)
                return st;
        }
    }
    return FT_OK;
}

void ft__tr_counter_destroy(ft__tr_counter *c)
{
    if (!c)
        return;
    for (size_t k = 0; k < c->n_types; k++) {
        type_count *tc = &c->tc[k];
        TR_FREE_ALL(tc->fam[0].d, tc->fam[0].c, tc->fam[1].d, tc->fam[1].c, tc->B, tc->ipiv,
                    tc->work, c->fq->types.t[k].cnt_A);
        c->fq->types.t[k].cnt_A = NULL;
    }
    ft__tr_line *ls[4] = {&c->fq->line[0], &c->fq->line[1], &c->fq->alt[0], &c->fq->alt[1]};
    for (int i = 0; i < 4; i++)
        if (ls[i]->cnt_w == c->lw[i])
            ls[i]->cnt_w = NULL;
    TR_FREE_ALL(c->lw[0], c->lw[1], c->lw[2], c->lw[3], c->len_count, c->tc, c);
}

ft_status ft__tr_counter_create(ft__tr_counter **out, ft_track_floquet *fq, char *err,
                                size_t errlen)
{
    *out = NULL;
    ft__tr_counter *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, errlen, "bands: out of memory");
        return FT_ERR_NOMEM;
    }
    c->fq = fq;
    const ft_status st = counter_alloc(c, err, errlen);
    if (st != FT_OK) {
        if (st == FT_ERR_NOMEM)
            snprintf(err, errlen, "bands: out of memory");
        ft__tr_counter_destroy(c);
        return st;
    }
    *out = c;
    return FT_OK;
}

/* The natural frequencies below omega of a sleeper type held at its fasteners, of family f
 * (0 symmetric, 1 antisymmetric, -1 all), from its last undamped evaluation. */
static long type_count_at(type_count *tc, const ft__tr_type *t, int f, double omega)
{
    long J = 0;
    if (t->beam) {
        ft__rail_props rp;
        ft__rail_props_get(&t->section, &rp);
        const ft_sleeper *s = &t->sl.body;
        for (size_t i = 0; i < t->n_span; i++) {
            /* one of each mirror pair for a family: the elements left of the centre */
            if (f >= 0 && t->y[i] + t->y[i + 1] > 0.0)
                continue;
            const int z = t->kind_zone[t->span_kind[i]];
            const ft_spring bed = {(z < 0 || s->hanging) ? 0.0 : creal(t->kz[z]), 0.0, 0.0};
            ft__beam b;
            ft__beam_at(&b, &t->section, &bed, omega, 1);
            long c;
            if (ft__span_clamped_count(&b, &rp, t->kind_len[t->span_kind[i]], omega, &c) != 0)
                return -1;
            J += c;
        }
    }
    const size_t ns = (size_t)t->n_s;
    size_t m = ns;
    if (f < 0) {
        memcpy(tc->B, t->cnt_A, ns * ns * sizeof *tc->B);
    } else {
        /* B = P^T A P, P's columns two-term */
        const fam_basis *fb = &tc->fam[f];
        m = fb->m;
        for (size_t a = 0; a < m; a++)
            for (size_t b = a; b < m; b++) {
                double v = 0.0;
                for (int p = 0; p < 2; p++)
                    for (int q = 0; q < 2; q++) {
                        const long i = fb->d[2 * a + (size_t)p], j = fb->d[2 * b + (size_t)q];
                        if (i >= 0 && j >= 0)
                            v += fb->c[2 * a + (size_t)p] * fb->c[2 * b + (size_t)q]
                                 * t->cnt_A[(size_t)j * ns + (size_t)i];
                    }
                tc->B[a * m + b] = tc->B[b * m + a] = v;
            }
    }
    const long neg = ft__tr_sym_negcount(tc->B, m, tc->ipiv, tc->work, tc->lwork);
    return neg < 0 ? -1 : J + neg;
}

/* The clamped counts of a line's rail spans. */
static int rail_count(ft__tr_counter *c, const ft__tr_line *ln, double omega, long *J)
{
    ft__beam beam;
    ft__beam_at(&beam, &ln->rail, NULL, omega, 1);
    ft__rail_props rp;
    ft__rail_props_get(&ln->rail, &rp);
    for (size_t j = 0; j < ln->n_len; j++)
        if (ft__span_clamped_count(&beam, &rp, ln->len[j], omega, &c->len_count[j]) != 0)
            return -1;
    for (size_t s = 0; s < ln->n_span; s++)
        *J += c->len_count[ln->span_len[s]];
    return 0;
}

/* The inertia of the closed cut matrix S_LL + S_RR + sign (S_LR + S_RL), real part. */
static long closed_neg(const ft__tr_line *ln, double sign)
{
    const size_t nb = (size_t)ln->n_b, h = nb / 2;
    double C[16], work[64];
    lapack_int ipiv[4];
    for (size_t i = 0; i < h; i++)
        for (size_t j = 0; j < h; j++)
            C[j * h + i] = creal(ln->S[i * nb + j] + ln->S[(h + i) * nb + h + j]
                                 + sign * (ln->S[i * nb + h + j] + ln->S[(h + i) * nb + j]));
    return ft__tr_sym_negcount(C, h, ipiv, work, 64);
}

ft_status ft__tr_count_line(ft__tr_counter *c, int i, double omega, ft__tr_waves *w,
                            long counts[2])
{
    ft_track_floquet *fq = c->fq;
    if (ft__tr_types_eval_msg(&fq->types, omega, 1, fq->errmsg, sizeof fq->errmsg) != 0)
        return FT_ERR_NUMERIC;
    ft__tr_line *used = NULL;
    if (ft__tr_line_waves(&fq->line[i], fq->have_alt ? &fq->alt[i] : NULL, &fq->types, omega, 1,
                          0, w, &used, fq->errmsg, sizeof fq->errmsg) != 0)
        return FT_ERR_NUMERIC;
    long J = used->neg_kii;
    int bad = rail_count(c, used, omega, &J) != 0;
    const int fam = fq->split ? i : -1;
    for (size_t k = 0; k < fq->types.n && !bad; k++) {
        const long tk = type_count_at(&c->tc[k], &fq->types.t[k], fam, omega);
        bad = tk < 0;
        for (size_t b = 0; b < used->n_body && !bad; b++)
            J += used->body[b].type == k ? tk : 0;
    }
    const long cp = bad ? -1 : closed_neg(used, 1.0), ca = bad ? -1 : closed_neg(used, -1.0);
    if (bad || cp < 0 || ca < 0) {
        snprintf(fq->errmsg, sizeof fq->errmsg, "a member of the cell at a clamped natural "
                 "frequency (count)");
        return FT_ERR_NUMERIC;
    }
    counts[0] = J + cp;
    counts[1] = J + ca;
    return FT_OK;
}

/* ---- band edges ------------------------------------------------------------------------- */

typedef struct edge_ctx {
    ft__tr_counter *c;
    int line;
    char *err;
    size_t errlen;
} edge_ctx;

/* The propagating wave pairs, the counts deciding where round-off could not: N0 - Npi is a sum
 * of +-1 over the propagating waves (each changes N_theta once as theta runs from 0 to pi), so
 * their number has its parity and is at least |N0 - Npi|; a parity that disagrees with the
 * roots is the wave closest to |z| = 2 misjudged (as edges.c for one rail). */
static int robust_np(const ft__tr_waves *w, const long n[2])
{
    const long d = labs(n[0] - n[1]);
    int np = 0, k_m = 0;
    double m_min = INFINITY;
    for (int k = 0; k < w->m; k++) {
        np += w->propagating[k];
        const double mk = isfinite(cabs(w->z[k])) ? fabs(cabs(w->z[k]) - 2.0) : INFINITY;
        if (mk < m_min) {
            m_min = mk;
            k_m = k;
        }
    }
    if ((np - d) % 2 != 0)
        np += w->propagating[k_m] ? -1 : 1;
    return np < d ? (int)d : np;
}

static ft_status edge_eval(void *ctx, double f, ft__edge_pt *p)
{
    edge_ctx *e = ctx;
    ft__tr_waves w;
    ft_status st = ft__tr_count_line(e->c, e->line, 2.0 * M_PI * f, &w, p->n);
    if (st == FT_ERR_NUMERIC)
        st = ft__tr_count_line(e->c, e->line, 2.0 * M_PI * f * (1.0 + 1e-13), &w, p->n);
    if (st != FT_OK) {
        snprintf(e->err, e->errlen, "at %.9g Hz: %s", f, e->c->fq->errmsg);
        return st;
    }
    p->f = f;
    p->np = robust_np(&w, p->n);
    p->dhat = FT__DHAT_NONE;
    p->zstar = 0.0;
    if (w.m == 2) {
        if (isfinite(cabs(w.z[0])) && isfinite(cabs(w.z[1])))
            p->dhat = ft__pair_dhat(w.z[0], w.z[1], &p->zstar);
        return FT_OK;
    }
    /* both rails: the closest two roots that may meet or have just met: both propagating,
     * or a conjugate pair near the real axis inside (-2, 2) (a pair that has left it there:
     * Re q^2 < 0, continuous through the meeting) */
    for (int a = 0; a < w.m; a++)
        for (int b = a + 1; b < w.m; b++) {
            const double complex za = w.z[a], zb = w.z[b];
            const int pair = (w.propagating[a] && w.propagating[b])
                             || (cimag(za) != 0.0 && fabs(cimag(za)) <= 0.5
                                 && fabs(creal(za)) < 2.0
                                 && cabs(za - conj(zb)) <= 1e-6 * (cabs(za) + cabs(zb)));
            double zs = 0.0;
            const double d = pair && isfinite(cabs(za)) && isfinite(cabs(zb))
                                 ? ft__pair_dhat(za, zb, &zs) : INFINITY;
            if (d < p->dhat) {
                p->dhat = d;
                p->zstar = zs;
            }
        }
    return FT_OK;
}

ft_status ft__tr_count_edges(ft__tr_counter *c, int i, double f0, double f1, size_t n_scan,
                             double rel_tol, double **edges, size_t *n_edges, int *first_pass,
                             char *err, size_t errlen)
{
    edge_ctx e = {c, i, err, errlen};
    /* a line of both rails: a complex gap may share a scan interval with a count change */
    return ft__edges_find(edge_eval, &e, f0, f1, n_scan, rel_tol, c->fq->split ? 1 : 2, edges,
                          n_edges, first_pass);
}

ft_status ft__tr_count_np(ft__tr_counter *c, int i, double f, int *np, char *err, size_t errlen)
{
    edge_ctx e = {c, i, err, errlen};
    ft__edge_pt p;
    const ft_status st = edge_eval(&e, f, &p);
    *np = st == FT_OK ? p.np : 0;
    return st;
}
