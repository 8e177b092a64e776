/* A sleeper type of the two-rail time domain as a super-element (docs/theory-two-rail-time-
 * domain.md, "Sleepers"): the matrices on the rail deflections at its fasteners and its own
 * dofs, as the frequency domain's sleeper (src/track/sleeper.c) models it with the dofs kept:
 *
 *  - rigid: heave z, roll phi (deflection z + y phi), with two fasteners a seat the pitch theta;
 *    the bed's zones as the integrals of k, k y, k y^2;
 *  - beam: the one-rail time domain's elements (its own beam theory) along the sleeper, nodes at
 *    the ends, seats, centre, crack and zone edges, spans split to lambda_b(f_max) / N; the bed
 *    as consistent Winkler matrices; the crack a rotational (and optionally a shear) spring
 *    between the two sides of its node; a rigid pitch theta;
 *  - an under-sleeper pad in series with the bed: the interface between pad and ballast gets its
 *    own massless displacement field v, in each zone on the sleeper's own interpolation (rigid:
 *    linear in y; beam: the element's shape functions, one chain per zone, discontinuous at the
 *    zone edges), energy (1/2) int k_u (w - v)^2 + k_b v^2: the pointwise series combination of
 *    the frequency domain, exact in statics and for every motion the interpolation holds;
 *  - pads: fastener f of seat r couples its rail deflection to the sleeper's there, w(y_r) +
 *    arm_f theta.
 *
 * Then the responses as rows over the state, the mirror image y -> -y of the dofs and, for a
 * sleeper that is its own mirror image, the projections onto the two families. */
#include "tracktd/ttd_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "timedomain/td_mesh.h"
#include "track/track_internal.h"

#define MIRROR_TOL 1e-10 /* relative: matrices equal under the mirror (element lengths differ
                            in their last bits) */

/* The coupled super-element while it is built: matrices, mirror map, response rows. */
typedef struct fe_b {
    int n, nk, nf;
    double *K, *M, *Cv, *Ce, *m;   /* n x n row-major (m: n)                                  */
    int *mir;                      /* mirror partner of each dof, -1: none                    */
    signed char *sgn;              /* its sign                                                 */
    double *rows;                  /* FT_TTD_N_QUANTITIES x TTD_ROWS x n                       */
} fe_b;

static double *row_of(fe_b *b, int q, int part) { return b->rows + ((size_t)q * TTD_ROWS + (size_t)part) * (size_t)b->n; }

/* s v v^T on the local dofs d (m of them, -1 skipped) into K, Cv, Ce from a spring (scale times
 * its stiffness, damping, loss stiffness). */
static void add_spring(fe_b *b, const int *d, const double *v, int m, const ft_spring *s,
                       double scale)
{
    const double k = scale * s->stiffness, c = scale * s->damping;
    const double e = scale * s->loss_factor * s->stiffness;
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            if (d[i] < 0 || d[j] < 0)
                continue;
            const size_t q = (size_t)d[i] * (size_t)b->n + (size_t)d[j];
            const double f = v[i] * v[j];
            b->K[q] += k * f;
            b->Cv[q] += c * f;
            b->Ce[q] += e * f;
        }
}

/* A (na x nb, row-major) scaled by a spring into K, Cv, Ce at rows da, columns db. */
static void add_block(fe_b *b, const int *da, int na, const int *db, int nb, const double *A,
                      const ft_spring *s, double scale)
{
    const double k = scale * s->stiffness, c = scale * s->damping;
    const double e = scale * s->loss_factor * s->stiffness;
    for (int i = 0; i < na; i++)
        for (int j = 0; j < nb; j++) {
            const size_t q = (size_t)da[i] * (size_t)b->n + (size_t)db[j];
            const double a = A[i * nb + j];
            b->K[q] += k * a;
            b->Cv[q] += c * a;
            b->Ce[q] += e * a;
        }
}

/* A bed layer on the sleeper's deflection w (basis dofs dw, Gram integrals Aww), with an
 * under-sleeper pad usp (NULL: none) on the interface dofs dv (Avv, cross Awv): energy
 * (1/2) int k_u (w - v)^2 + k_b v^2, or (1/2) int k_b w^2. */
static void add_layer(fe_b *b, const int *dw, const int *dv, int n, const double *Aww,
                      const double *Awv, const double *Avv, const ft_spring *bed,
                      const ft_spring *usp)
{
    if (!usp) {
        add_block(b, dw, n, dw, n, Aww, bed, 1.0);
        return;
    }
    double Avw[16];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            Avw[i * n + j] = Awv[j * n + i];
    add_block(b, dw, n, dw, n, Aww, usp, 1.0);
    add_block(b, dw, n, dv, n, Awv, usp, -1.0);
    add_block(b, dv, n, dw, n, Avw, usp, -1.0);
    add_block(b, dv, n, dv, n, Avv, usp, 1.0);
    add_block(b, dv, n, dv, n, Avv, bed, 1.0);
}

/* The ballast force rows of a layer: int k_b (w or v) over the basis' integrals iw. */
static void ballast_rows(fe_b *b, const int *d, int n, const double *iw, const ft_spring *bed)
{
    for (int i = 0; i < n; i++) {
        row_of(b, FT_TTD_BALLAST, TTD_ROW_K)[d[i]] += bed->stiffness * iw[i];
        row_of(b, FT_TTD_BALLAST, TTD_ROW_CV)[d[i]] += bed->damping * iw[i];
        row_of(b, FT_TTD_BALLAST, TTD_ROW_CE)[d[i]] += bed->loss_factor * bed->stiffness * iw[i];
    }
}

/* The pads: fastener f of seat r (kept dof r nf + f) to the sleeper's deflection at the seat,
 * the dofs ds with coefficients cs (ns of them), plus arm_f theta. */
static void add_pads(fe_b *b, const ttd_type *t, int r, const int *ds, const double *cs, int ns,
                     int theta)
{
    for (int f = 0; f < t->nf; f++) {
        int d[5] = {r * t->nf + f, -1, -1, -1, -1};
        double v[5] = {1.0, 0.0, 0.0, 0.0, 0.0};
        for (int i = 0; i < ns; i++) {
            d[1 + i] = ds[i];
            v[1 + i] = -cs[i];
        }
        if (theta >= 0) {
            d[1 + ns] = theta;
            v[1 + ns] = -(t->nf == 2 ? (f ? 0.5 : -0.5) * t->sl.fastener_gap : 0.0);
        }
        add_spring(b, d, v, 2 + ns, &t->sl.pad[r], 1.0);
    }
}

static void set_mirror(fe_b *b, int i, int j, int s)
{
    b->mir[i] = j;
    b->mir[j] = i;
    b->sgn[i] = b->sgn[j] = (signed char)s;
}

/* The mirror partner zone of zone z (from = -to, to = -from, the same modulus), or -1. */
static int mirror_zone(const ft_sleeper *s, size_t z)
{
    const double tol = 1e-12 * s->length;
    for (size_t o = 0; o < s->n_bed; o++)
        if (fabs(s->bed[o].from + s->bed[z].to) <= tol && fabs(s->bed[o].to + s->bed[z].from) <= tol
            && memcmp(&s->bed[o].modulus, &s->bed[z].modulus, sizeof(ft_spring)) == 0)
            return (int)o;
    return -1;
}

static int has_bed(const ft_sleeper *s) { return !s->hanging && s->n_bed > 0; }
static int with_usp(const ft_sleeper *s) { return has_bed(s) && s->has_usp; }

/* ---- rigid sleepers ----------------------------------------------------------------------- */

/* 2-point Gauss over [a, b]: exact for the products of two linear functions. */
static void gauss2(double a, double b, double y[2], double *w)
{
    const double c = 0.5 * (a + b), h = 0.5 * (b - a), g = h / sqrt(3.0);
    y[0] = c - g;
    y[1] = c + g;
    *w = h;
}

/* int_a^b (eta - u) (c0 + c1 u) du as the coefficients of c0 and c1 (eta > a; b clipped to eta). */
static void lever(double eta, double a, double b, double *k0, double *k1)
{
    b = fmin(b, eta);
    *k0 = *k1 = 0.0;
    if (!(b > a))
        return;
    const double d1 = b - a, d2 = (b * b - a * a) / 2.0, d3 = (b * b * b - a * a * a) / 3.0;
    *k0 = eta * d1 - d2;
    *k1 = eta * d2 - d3;
}

/* Rows of a part for a force density c0 + c1 u acting on the dofs (i0: c0 = coef0 x, i1: c1 =
 * coef1 x), times s, at the moment eta: M -= s int (eta - u) (...) du. */
static void moment_density(double *row, double eta, double a, double b, int i0, int i1,
                           double s, double yc)
{
    double k0, k1;
    lever(eta, a, b, &k0, &k1);
    /* the density in the dofs: i0 carries 1, i1 carries u - yc */
    row[i0] -= s * k0;
    row[i1] -= s * (k1 - yc * k0);
}

/* The bending moment of a rigid sleeper at eta from its equilibrium (src/track/sleeper.c,
 * rigid_moment, in the time domain): M(eta) = sum over the seats left of eta of P_r (eta - y_r)
 * - int_{-h}^{eta} (eta - u) (mu w'' + bed force density) du + (J - M l^2 / 12) / l (eta + h)
 * phi'', P_r the pad forces on the sleeper. */
static void rigid_moment_rows(fe_b *b, const ttd_type *t, int q, double eta, int th,
                              const int *usp0)
{
    const ft_sleeper *s = &t->sl.body;
    const double h = 0.5 * s->length, mu = s->mass / s->length;
    const double dj = s->roll_inertia - s->mass * s->length * s->length / 12.0;
    const int z = b->nk, ph = b->nk + 1;
    double *rK = row_of(b, q, TTD_ROW_K), *rM = row_of(b, q, TTD_ROW_M);
    double *rC = row_of(b, q, TTD_ROW_CV), *rE = row_of(b, q, TTD_ROW_CE);
    moment_density(rM, eta, -h, h, z, ph, mu, 0.0);
    rM[ph] += dj / s->length * (eta + h);
    for (int r = 0; r < 2; r++) {
        const double y = t->sl.y_seat[r];
        if (!(y < eta))
            continue;
        const ft_spring *pd = &t->sl.pad[r];
        for (int f = 0; f < t->nf; f++) {
            const double arm = t->nf == 2 ? (f ? 0.5 : -0.5) * t->sl.fastener_gap : 0.0;
            const int d[4] = {r * t->nf + f, z, ph, th};
            const double v[4] = {1.0, -1.0, -y, -arm};
            for (int i = 0; i < 4; i++) {
                if (d[i] < 0)
                    continue;
                rK[d[i]] += pd->stiffness * v[i] * (eta - y);
                rC[d[i]] += pd->damping * v[i] * (eta - y);
                rE[d[i]] += pd->loss_factor * pd->stiffness * v[i] * (eta - y);
            }
        }
    }
    if (!has_bed(s))
        return;
    for (size_t k = 0; k < s->n_bed; k++) {
        const ft_bed_zone *bz = &s->bed[k];
        const ft_spring *sp = with_usp(s) ? &s->usp : &bz->modulus;
        const double part[3] = {sp->stiffness, sp->damping, sp->loss_factor * sp->stiffness};
        double *rr[3] = {rK, rC, rE};
        for (int m = 0; m < 3; m++) {
            moment_density(rr[m], eta, bz->from, bz->to, z, ph, part[m], 0.0);
            if (usp0) /* the pad pulls back with -k_u v */
                moment_density(rr[m], eta, bz->from, bz->to, usp0[k], usp0[k] + 1, -part[m],
                               0.5 * (bz->from + bz->to));
        }
    }
}

static int rigid_count(const ttd_type *t)
{
    const int n = 2 * t->nf + 2 + (t->nf == 2 ? 1 : 0);
    return n + (with_usp(&t->sl.body) ? 2 * (int)t->sl.body.n_bed : 0);
}

static void rigid_build(fe_b *b, const ttd_type *t)
{
    const ft_sleeper *s = &t->sl.body;
    const int z = b->nk, ph = z + 1, th = t->nf == 2 ? z + 2 : -1;
    int usp0[FT_BED_MAX_ZONES];
    const int u0 = z + 2 + (th >= 0);
    b->M[(size_t)z * (size_t)b->n + (size_t)z] = s->mass;
    b->M[(size_t)ph * (size_t)b->n + (size_t)ph] = s->roll_inertia;
    b->m[z] = s->mass;
    if (th >= 0) {
        b->M[(size_t)th * (size_t)b->n + (size_t)th] = s->pitch_inertia;
        if (!s->hanging) {
            const int d[1] = {th};
            const double v[1] = {1.0};
            add_spring(b, d, v, 1, &s->ballast_pitch, 1.0);
        }
    }
    if (has_bed(s))
        for (size_t k = 0; k < s->n_bed; k++) {
            const ft_bed_zone *bz = &s->bed[k];
            double y[2], w;
            gauss2(bz->from, bz->to, y, &w);
            const double yc = 0.5 * (bz->from + bz->to);
            double Aww[4] = {0}, Awv[4] = {0}, Avv[4] = {0}, iw[2] = {0}, iv[2] = {0};
            for (int g = 0; g < 2; g++) {
                const double aw[2] = {1.0, y[g]}, av[2] = {1.0, y[g] - yc};
                for (int i = 0; i < 2; i++) {
                    iw[i] += w * aw[i];
                    iv[i] += w * av[i];
                    for (int j = 0; j < 2; j++) {
                        Aww[2 * i + j] += w * aw[i] * aw[j];
                        Awv[2 * i + j] += w * aw[i] * av[j];
                        Avv[2 * i + j] += w * av[i] * av[j];
                    }
                }
            }
            const int dw[2] = {z, ph};
            usp0[k] = u0 + 2 * (int)k;
            const int dv[2] = {usp0[k], usp0[k] + 1};
            add_layer(b, dw, dv, 2, Aww, Awv, Avv, &bz->modulus, with_usp(s) ? &s->usp : NULL);
            ballast_rows(b, with_usp(s) ? dv : dw, 2, with_usp(s) ? iv : iw, &bz->modulus);
            if (with_usp(s)) {
                const int mz = mirror_zone(s, k);
                if (mz >= 0 && mz >= (int)k) {
                    set_mirror(b, usp0[k], u0 + 2 * mz, 1);
                    set_mirror(b, usp0[k] + 1, u0 + 2 * mz + 1, -1);
                }
            }
        }
    for (int r = 0; r < 2; r++) {
        const int ds[2] = {z, ph};
        const double cs[2] = {1.0, t->sl.y_seat[r]};
        add_pads(b, t, r, ds, cs, 2, th);
        row_of(b, FT_SLEEPER_W_SEAT0 + r, TTD_ROW_K)[z] = 1.0;
        row_of(b, FT_SLEEPER_W_SEAT0 + r, TTD_ROW_K)[ph] = t->sl.y_seat[r];
    }
    row_of(b, FT_SLEEPER_W_CENTRE, TTD_ROW_K)[z] = 1.0;
    if (th >= 0)
        row_of(b, FT_SLEEPER_PITCH, TTD_ROW_K)[th] = 1.0;
    const double eta[3] = {t->sl.y_seat[0], t->sl.y_seat[1], 0.0};
    for (int k = 0; k < 3; k++)
        rigid_moment_rows(b, t, FT_SLEEPER_M_SEAT0 + k, eta[k], th, with_usp(s) ? usp0 : NULL);
    set_mirror(b, z, z, 1);
    set_mirror(b, ph, ph, -1);
    if (th >= 0)
        set_mirror(b, th, th, 1);
}

/* ---- beam sleepers ------------------------------------------------------------------------ */

typedef struct beam_mesh {
    size_t nn, ne;
    double *y;                  /* nn node positions                                          */
    int *dw, *dp;               /* nn: w and psi (left side at the crack)                     */
    int *sh;                    /* nn x n_bed: the interface's w dof of a zone at a node, -1  */
    int *ez;                    /* ne: the bed zone of element e, -1                          */
    size_t crack;               /* crack node, (size_t)-1                                     */
    int cw, cp;                 /* w and psi of the crack's right side (may be the left's)    */
    size_t seat[2], centre;
    int theta;
    int n;                      /* local dofs                                                 */
} beam_mesh;

static void beam_mesh_free(beam_mesh *m)
{
    free(m->y);
    free(m->dw);
    free(m->sh);
    free(m->ez);
    memset(m, 0, sizeof *m);
}

static int crack_splits(const ft_sleeper *s)
{
    return s->crack.present && (isfinite(s->crack.rotational.stiffness) || s->crack.shear_flexible);
}

/* The dofs of element e: (w, psi) of its left node (the crack's right side when it starts
 * there) and of its right node. */
static void elem_dofs(const beam_mesh *m, size_t e, int d[4])
{
    const int c = e == m->crack;
    d[0] = c ? m->cw : m->dw[e];
    d[1] = c ? m->cp : m->dp[e];
    d[2] = m->dw[e + 1];
    d[3] = m->dp[e + 1];
}

/* The interface dofs of element e (zone z), w and psi at both nodes. */
static void elem_shadow(const beam_mesh *m, size_t nz, size_t e, int z, int d[4])
{
    const int a = m->sh[e * nz + (size_t)z], c = m->sh[(e + 1) * nz + (size_t)z];
    d[0] = a;
    d[1] = a + 1;
    d[2] = c;
    d[3] = c + 1;
}

/* Nodes (ends, seats, centre, crack, zone edges; intervals in equal elements of at most h) and
 * the local dofs: per node w, psi, the crack's right side, the interface of each zone the node
 * borders; the pitch last. 0, -1 out of memory. */
static int beam_mesh_build(beam_mesh *m, const ttd_type *t, double h)
{
    const ft_sleeper *s = &t->sl.body;
    memset(m, 0, sizeof *m);
    m->crack = (size_t)-1;
    double p[TR_MAX_BREAKS];
    const double extra[3] = {0.0, t->sl.y_seat[0], t->sl.y_seat[1]};
    const size_t u = ft__tr_sleeper_breaks(s, extra, 3, p);
    size_t nn = 1;
    for (size_t i = 0; i + 1 < u; i++)
        nn += (size_t)fmax(1.0, ceil((p[i + 1] - p[i]) / h - 1e-9));
    const size_t nz = s->n_bed ? s->n_bed : 1;
    m->nn = nn;
    m->ne = nn - 1;
    m->y = malloc(nn * sizeof *m->y);
    m->dw = malloc(2 * nn * sizeof *m->dw);
    m->sh = malloc(nn * nz * sizeof *m->sh);
    m->ez = malloc(nn * sizeof *m->ez);
    if (!m->y || !m->dw || !m->sh || !m->ez)
        return -1;
    m->dp = m->dw + nn;
    size_t k = 0;
    for (size_t i = 0; i + 1 < u; i++) {
        const size_t ne = (size_t)fmax(1.0, ceil((p[i + 1] - p[i]) / h - 1e-9));
        for (size_t j = 0; j < ne; j++)
            m->y[k++] = p[i] + (p[i + 1] - p[i]) * (double)j / (double)ne;
    }
    m->y[k] = p[u - 1];
    for (size_t e = 0; e < m->ne; e++) {
        const double ym = 0.5 * (m->y[e] + m->y[e + 1]);
        m->ez[e] = -1;
        if (has_bed(s))
            for (size_t z = 0; z < s->n_bed; z++)
                if (ym >= s->bed[z].from && ym <= s->bed[z].to)
                    m->ez[e] = (int)z;
    }
    if (crack_splits(s))
        m->crack = ft__tr_nearest(m->y, nn, s->crack.position);
    int d = 2 * t->nf;
    for (size_t i = 0; i < nn; i++) {
        m->dw[i] = d++;
        m->dp[i] = d++;
        if (i == m->crack) {
            m->cw = s->crack.shear_flexible ? d++ : m->dw[i];
            m->cp = isfinite(s->crack.rotational.stiffness) ? d++ : m->dp[i];
        }
        for (size_t z = 0; z < nz; z++) {
            const int border = with_usp(s)
                               && ((i > 0 && m->ez[i - 1] == (int)z)
                                   || (i + 1 < nn && m->ez[i] == (int)z));
            m->sh[i * nz + z] = border ? d : -1;
            d += border ? 2 : 0;
        }
    }
    m->theta = t->nf == 2 ? d++ : -1;
    m->n = d;
    for (int r = 0; r < 2; r++)
        m->seat[r] = ft__tr_nearest(m->y, nn, t->sl.y_seat[r]);
    m->centre = ft__tr_nearest(m->y, nn, 0.0);
    return 0;
}

static void beam_section(const ft_sleeper *s, td_beam *bm)
{
    ft_rail r;
    ft__sleeper_section(s, &r);
    ft__td_beam_of(&r, bm);
}

/* The rows of the bending moment at a node from the end forces of the element beside it (the
 * one to the right; the last node: the left one): left end M = -f[1], right end M = f[3] with
 * f the element's nodal forces, everything assembled on it. */
static void beam_moment_rows(fe_b *b, const ttd_type *t, const beam_mesh *m, const td_beam *bm,
                             int q, size_t node, int left_side)
{
    const ft_sleeper *s = &t->sl.body;
    const size_t nz = s->n_bed ? s->n_bed : 1;
    const int right = !left_side && node + 1 < m->nn;
    const size_t e = right ? node : node - 1;
    const int row = right ? 1 : 3;
    const double sg = right ? -1.0 : 1.0;
    td_shape sh;
    ft__td_shape_init(&sh, bm, m->y[e + 1] - m->y[e]);
    double Ke[16], Me[16], W[16];
    ft__td_element_matrices(&sh, bm, Ke, Me);
    ft__td_element_winkler(&sh, 1.0, 0.0, 0.0, W);
    int d[4], v[4];
    elem_dofs(m, e, d);
    double *rK = row_of(b, q, TTD_ROW_K), *rM = row_of(b, q, TTD_ROW_M);
    double *rC = row_of(b, q, TTD_ROW_CV), *rE = row_of(b, q, TTD_ROW_CE);
    for (int c = 0; c < 4; c++) {
        rK[d[c]] += sg * Ke[4 * row + c];
        rM[d[c]] += sg * Me[4 * row + c];
        rE[d[c]] += sg * s->loss_factor * Ke[4 * row + c];
    }
    const int z = m->ez[e];
    if (z < 0)
        return;
    const ft_spring *sp = with_usp(s) ? &s->usp : &s->bed[z].modulus;
    if (with_usp(s))
        elem_shadow(m, nz, e, z, v);
    for (int c = 0; c < 4; c++) {
        const double wv = sg * W[4 * row + c];
        rK[d[c]] += sp->stiffness * wv;
        rC[d[c]] += sp->damping * wv;
        rE[d[c]] += sp->loss_factor * sp->stiffness * wv;
        if (with_usp(s)) {
            rK[v[c]] -= sp->stiffness * wv;
            rC[v[c]] -= sp->damping * wv;
            rE[v[c]] -= sp->loss_factor * sp->stiffness * wv;
        }
    }
}

/* Elements, bed layers, crack, pitch, pads, weight, response rows and mirror map. */
static void beam_build(fe_b *b, const ttd_type *t, const beam_mesh *m)
{
    const ft_sleeper *s = &t->sl.body;
    const size_t nz = s->n_bed ? s->n_bed : 1;
    const size_t n = (size_t)b->n;
    td_beam bm;
    beam_section(s, &bm);
    for (size_t e = 0; e < m->ne; e++) {
        td_shape sh;
        ft__td_shape_init(&sh, &bm, m->y[e + 1] - m->y[e]);
        double Ke[16], Me[16], W[16], qe[4];
        ft__td_element_matrices(&sh, &bm, Ke, Me);
        ft__td_element_winkler(&sh, 1.0, 0.0, 0.0, W);
        ft__td_element_load(&sh, qe);
        int d[4];
        elem_dofs(m, e, d);
        for (int i = 0; i < 4; i++) {
            b->m[d[i]] += bm.rhoA * qe[i];
            for (int j = 0; j < 4; j++) {
                const size_t q = (size_t)d[i] * n + (size_t)d[j];
                b->K[q] += Ke[4 * i + j];
                b->M[q] += Me[4 * i + j];
                b->Ce[q] += s->loss_factor * Ke[4 * i + j];
            }
        }
        const int z = m->ez[e];
        if (z < 0)
            continue;
        int v[4];
        elem_shadow(m, nz, e, z, v);
        add_layer(b, d, v, 4, W, W, W, &s->bed[z].modulus, with_usp(s) ? &s->usp : NULL);
        ballast_rows(b, with_usp(s) ? v : d, 4, qe, &s->bed[z].modulus);
    }
    if (m->crack != (size_t)-1) {
        const size_t c = m->crack;
        static const double v[2] = {1.0, -1.0};
        if (m->cp != m->dp[c]) {
            const int d[2] = {m->dp[c], m->cp};
            add_spring(b, d, v, 2, &s->crack.rotational, 1.0);
        }
        if (m->cw != m->dw[c]) {
            const int d[2] = {m->dw[c], m->cw};
            add_spring(b, d, v, 2, &s->crack.shear, 1.0);
        }
        row_of(b, FT_TTD_CRACK_ROTATION, TTD_ROW_K)[m->cp] += 1.0;
        row_of(b, FT_TTD_CRACK_ROTATION, TTD_ROW_K)[m->dp[c]] -= 1.0;
        if (m->cp != m->dp[c]) {
            /* the moment the joint carries, k_theta (psi_right - psi_left) (and its loss and
             * damping on the rates): exact, 0 at a hinge; the element's end force would add
             * the fixed-end moment of its own weight, q h^2 / 12 (about 1 N m) */
            const ft_spring *k = &s->crack.rotational;
            const int q[TTD_ROWS] = {TTD_ROW_K, TTD_ROW_M, TTD_ROW_CV, TTD_ROW_CE};
            const double a[TTD_ROWS] = {k->stiffness, 0.0, k->damping,
                                        k->loss_factor * k->stiffness};
            for (int r = 0; r < TTD_ROWS; r++) {
                row_of(b, FT_TTD_M_CRACK, q[r])[m->cp] += a[r];
                row_of(b, FT_TTD_M_CRACK, q[r])[m->dp[c]] -= a[r];
            }
        } else {
            beam_moment_rows(b, t, m, &bm, FT_TTD_M_CRACK, c, 1);
        }
    }
    if (m->theta >= 0) {
        b->M[(size_t)m->theta * n + (size_t)m->theta] = s->pitch_inertia;
        if (!s->hanging) {
            const int d[1] = {m->theta};
            const double v[1] = {1.0};
            add_spring(b, d, v, 1, &s->ballast_pitch, 1.0);
        }
        row_of(b, FT_SLEEPER_PITCH, TTD_ROW_K)[m->theta] = 1.0;
    }
    for (int r = 0; r < 2; r++) {
        const int ds[1] = {m->dw[m->seat[r]]};
        const double cs[1] = {1.0};
        add_pads(b, t, r, ds, cs, 1, m->theta);
        row_of(b, FT_SLEEPER_W_SEAT0 + r, TTD_ROW_K)[ds[0]] = 1.0;
        beam_moment_rows(b, t, m, &bm, FT_SLEEPER_M_SEAT0 + r, m->seat[r], 0);
    }
    row_of(b, FT_SLEEPER_W_CENTRE, TTD_ROW_K)[m->dw[m->centre]] = 1.0;
    beam_moment_rows(b, t, m, &bm, FT_SLEEPER_M_CENTRE, m->centre, 0);
    /* the mirror: node i <-> the node at -y_i; w even, psi odd; the crack's sides swap */
    const double tol = 1e-9 * s->length;
    for (size_t i = 0; i < m->nn; i++) {
        const size_t j = ft__tr_nearest(m->y, m->nn, -m->y[i]);
        if (fabs(m->y[j] + m->y[i]) > tol || j < i)
            continue;
        if (i == m->crack) {
            set_mirror(b, m->dw[i], m->cw, 1);
            set_mirror(b, m->dp[i], m->cp, -1);
        } else {
            set_mirror(b, m->dw[i], m->dw[j], 1);
            set_mirror(b, m->dp[i], m->dp[j], -1);
        }
        for (size_t z = 0; z < nz && with_usp(s); z++) {
            const int mz = mirror_zone(s, z);
            if (mz < 0 || m->sh[i * nz + z] < 0 || m->sh[j * nz + (size_t)mz] < 0)
                continue;
            set_mirror(b, m->sh[i * nz + z], m->sh[j * nz + (size_t)mz], 1);
            set_mirror(b, m->sh[i * nz + z] + 1, m->sh[j * nz + (size_t)mz] + 1, -1);
        }
    }
    if (m->theta >= 0)
        set_mirror(b, m->theta, m->theta, 1);
}

/* ---- the type ----------------------------------------------------------------------------- */

static int var_alloc(ttd_var *v, int n, int nk)
{
    v->n = n;
    v->nk = nk;
    const size_t nn = (size_t)n * (size_t)n;
    v->K = calloc(4 * nn + (size_t)n, sizeof *v->K);
    if (!v->K)
        return -1;
    v->M = v->K + nn;
    v->Cv = v->M + nn;
    v->Ce = v->Cv + nn;
    v->m = v->Ce + nn;
    return 0;
}

/* Is every matrix its own mirror image (R A R = A, R the signed permutation)? */
static int mirror_holds(const fe_b *b)
{
    const int n = b->n;
    for (int i = 0; i < n; i++)
        if (b->mir[i] < 0)
            return 0;
    const double *A[4] = {b->K, b->M, b->Cv, b->Ce};
    for (int a = 0; a < 4; a++) {
        double mx = 0.0;
        for (size_t q = 0; q < (size_t)n * (size_t)n; q++)
            mx = fmax(mx, fabs(A[a][q]));
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                const double x = A[a][(size_t)i * (size_t)n + (size_t)j];
                const double y = b->sgn[i] * b->sgn[j]
                                 * A[a][(size_t)b->mir[i] * (size_t)n + (size_t)b->mir[j]];
                if (fabs(x - y) > MIRROR_TOL * mx)
                    return 0;
            }
    }
    /* the gravity masses relative to the largest: a beam's rotation dofs carry round-off
     * (the consistent load's moments of neighbouring elements cancel) */
    double mmax = 1e-300;
    for (int i = 0; i < n; i++)
        mmax = fmax(mmax, fabs(b->m[i]));
    for (int i = 0; i < n; i++)
        if (fabs(b->m[i] - b->sgn[i] * b->m[b->mir[i]]) > MIRROR_TOL * mmax)
            return 0;
    return 1;
}

/* The family f (+1 in phase, -1 out of phase): its basis T (n x cols, row-major: a pair of
 * mirror dofs, or a dof that is its own image with the family's sign), its matrices
 * T^T A T / 2 (the rails' pairs of columns carry both rails: dividing by 2 leaves one rail's
 * share, as the frequency domain's family lines) and its response rows T^T row. */
static int family(ttd_type *t, const fe_b *b, int f, int slot)
{
    const int n = b->n;
    int cols = 0;
    int *pick = malloc((size_t)n * sizeof *pick);
    if (!pick)
        return -1;
    for (int i = 0; i < n; i++) {
        const int j = b->mir[i];
        if (j > i || (j == i && b->sgn[i] == f))
            pick[cols++] = i;
    }
    double *T = calloc((size_t)n * (size_t)cols, sizeof *T);
    ttd_var *v = &t->var[slot];
    if (!T || var_alloc(v, cols, b->nf) != 0) {
        free(pick);
        free(T);
        return -1;
    }
    for (int c = 0; c < cols; c++) {
        const int i = pick[c], j = b->mir[i];
        T[(size_t)i * (size_t)cols + (size_t)c] = 1.0;
        if (j != i)
            T[(size_t)j * (size_t)cols + (size_t)c] = (double)(f * b->sgn[i]);
    }
    free(pick);
    const double *A[4] = {b->K, b->M, b->Cv, b->Ce};
    double *B[4] = {v->K, v->M, v->Cv, v->Ce};
    for (int a = 0; a < 4; a++)
        for (int r = 0; r < cols; r++)
            for (int c = 0; c < cols; c++) {
                double acc = 0.0;
                for (int i = 0; i < n; i++) {
                    const double ti = T[(size_t)i * (size_t)cols + (size_t)r];
                    if (ti == 0.0)
                        continue;
                    for (int j = 0; j < n; j++)
                        acc += ti * A[a][(size_t)i * (size_t)n + (size_t)j]
                               * T[(size_t)j * (size_t)cols + (size_t)c];
                }
                B[a][(size_t)r * (size_t)cols + (size_t)c] = 0.5 * acc;
            }
    for (int c = 0; c < cols; c++) {
        double acc = 0.0;
        for (int i = 0; i < n; i++)
            acc += T[(size_t)i * (size_t)cols + (size_t)c] * b->m[i];
        v->m[c] = 0.5 * acc;
    }
    /* the responses: row . (T q) = (T^T row) . q */
    const size_t nr = (size_t)FT_TTD_N_QUANTITIES * TTD_ROWS;
    t->rows[slot] = calloc(nr * (size_t)cols, sizeof *t->rows[slot]);
    if (!t->rows[slot]) {
        free(T);
        return -1;
    }
    for (size_t q = 0; q < nr; q++)
        for (int c = 0; c < cols; c++) {
            double acc = 0.0;
            for (int i = 0; i < n; i++)
                acc += b->rows[q * (size_t)n + (size_t)i] * T[(size_t)i * (size_t)cols + (size_t)c];
            t->rows[slot][q * (size_t)cols + (size_t)c] = acc;
        }
    free(T);
    return 0;
}

/* Heave and roll from the seat deflections (as the frequency domain): roll = (w1 - w0) /
 * (y1 - y0), heave = w0 - y0 roll. */
static void rigid_body_rows(fe_b *b, const ttd_type *t)
{
    const double y0 = t->sl.y_seat[0], y1 = t->sl.y_seat[1];
    for (int part = 0; part < TTD_ROWS; part++) {
        const double *w0 = row_of(b, FT_SLEEPER_W_SEAT0, part);
        const double *w1 = row_of(b, FT_SLEEPER_W_SEAT1, part);
        double *ro = row_of(b, FT_SLEEPER_ROLL, part), *he = row_of(b, FT_SLEEPER_HEAVE, part);
        for (int i = 0; i < b->n; i++) {
            ro[i] = (w1[i] - w0[i]) / (y1 - y0);
            he[i] = w0[i] - y0 * ro[i];
        }
    }
}

int ft__ttd_type_build(ttd_type *t, const ft_track_sleeper *sl, double f_max_hz,
                       int n_per_wavelength)
{
    memset(t, 0, sizeof *t);
    t->sl = *sl;
    t->nf = sl->n_fasteners;
    const ft_sleeper *s = &sl->body;
    const int beam = s->model == FT_SLEEPER_BEAM;
    t->cracked = beam && crack_splits(s);
    beam_mesh bmesh;
    memset(&bmesh, 0, sizeof bmesh);
    int n;
    if (beam) {
        td_beam bm;
        beam_section(s, &bm);
        const double k = ft__td_bending_wavenumber(&bm, 2.0 * M_PI * f_max_hz);
        if (beam_mesh_build(&bmesh, t, 2.0 * M_PI / (k * (double)n_per_wavelength)) != 0) {
            beam_mesh_free(&bmesh);
            return -1;
        }
        n = bmesh.n;
    } else {
        n = rigid_count(t);
    }
    fe_b b = {.n = n, .nk = 2 * t->nf, .nf = t->nf};
    const size_t nn = (size_t)n * (size_t)n;
    b.mir = malloc((size_t)n * sizeof *b.mir);
    b.sgn = calloc((size_t)n, sizeof *b.sgn);
    t->rows[TTD_COUPLED] = calloc((size_t)FT_TTD_N_QUANTITIES * TTD_ROWS * (size_t)n,
                                  sizeof *t->rows[TTD_COUPLED]);
    int err = !b.mir || !b.sgn || !t->rows[TTD_COUPLED]
              || var_alloc(&t->var[TTD_COUPLED], n, 2 * t->nf) != 0;
    if (!err) {
        ttd_var *v = &t->var[TTD_COUPLED];
        b.K = v->K;
        b.M = v->M;
        b.Cv = v->Cv;
        b.Ce = v->Ce;
        b.m = v->m;
        b.rows = t->rows[TTD_COUPLED];
        for (int i = 0; i < n; i++)
            b.mir[i] = -1;
        for (int f = 0; f < t->nf; f++)
            set_mirror(&b, f, t->nf + f, 1);
        if (beam)
            beam_build(&b, t, &bmesh);
        else
            rigid_build(&b, t);
        rigid_body_rows(&b, t);
        (void)nn;
        t->symmetric = mirror_holds(&b);
        if (t->symmetric)
            err = family(t, &b, 1, TTD_SYM) != 0 || family(t, &b, -1, TTD_ANTI) != 0;
    }
    beam_mesh_free(&bmesh);
    free(b.mir);
    free(b.sgn);
    return err ? -1 : 0;
}

void ft__ttd_type_free(ttd_type *t)
{
    for (int v = 0; v < 3; v++) {
        free(t->var[v].K);
        free(t->rows[v]);
    }
    memset(t, 0, sizeof *t);
}
