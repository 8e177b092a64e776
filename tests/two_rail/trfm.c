/* tests/two_rail — the independent long finite two-rail model (trfm.h). */
#include "trfm.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the exact Euler-Bernoulli element -------------------------------------------------- */

/* g_j(L) = sum_n b4^n L^(4n+j) / (4n+j)!, j = 0..3 (entire in b4 = beta^4). */
static void krylov(double complex b4, double L, double complex g[4])
{
    for (int j = 0; j < 4; j++) {
        double complex term = 1.0;
        for (int k = 1; k <= j; k++)
            term *= L / k;
        double complex sum = term;
        for (int n = 1; n < 60; n++) {
            /* term_n = term_(n-1) b4 L^4 / ((4n+j-3)(4n+j-2)(4n+j-1)(4n+j)) */
            const double d = (double)(4 * n + j - 3) * (4 * n + j - 2) * (4 * n + j - 1) * (4 * n + j);
            term *= b4 * L * L * L * L / d;
            sum += term;
            if (cabs(term) < 1e-18 * cabs(sum))
                break;
        }
        g[j] = sum;
    }
}

/* Dynamic stiffness on (w0, w0', wL, wL') of EI* w'''' = q w (q = mu omega^2 - k). */
static int element(double complex EI, double complex q, double L, double complex K[16])
{
    const double complex b4 = q / EI;
    double complex g[4], T[4][4];
    krylov(b4, L, g);
    /* d^i/dx^i of the solution with unit initial derivative j: g_(j-i), or b4 g_(j-i+4) */
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            T[i][j] = j >= i ? g[j - i] : b4 * g[j - i + 4];
    /* rows of H: the end displacements, of G: the end forces, both per unit initial state */
    double complex H[16], G[16];
    memset(H, 0, sizeof H);
    memset(G, 0, sizeof G);
    for (int j = 0; j < 4; j++) {
        H[0 * 4 + j] = j == 0;
        H[1 * 4 + j] = j == 1;
        H[2 * 4 + j] = T[0][j];
        H[3 * 4 + j] = T[1][j];
        G[0 * 4 + j] = EI * (j == 3);
        G[1 * 4 + j] = -EI * (j == 2);
        G[2 * 4 + j] = -EI * T[3][j];
        G[3 * 4 + j] = EI * T[2][j];
    }
    /* K = G H^-1: solve H^T K^T = G^T (column-major H^T is row-major H) */
    double complex A[16], B[16];
    lapack_int ipiv[4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            A[j * 4 + i] = H[j * 4 + i]; /* column-major of H^T: (H^T)(i, j) = H(j, i) */
            B[j * 4 + i] = G[j * 4 + i]; /* column j of G^T = row j of G */
        }
    if (LAPACKE_zgesv(LAPACK_COL_MAJOR, 4, 4, (lapack_complex_double *)A, 4, ipiv,
                      (lapack_complex_double *)B, 4) != 0)
        return -1;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            K[i * 4 + j] = B[i * 4 + j]; /* column i of K^T = row i of K */
    return 0;
}

static double complex spring(const ft_spring *s, double omega)
{
    return s->stiffness * (1.0 + I * s->loss_factor) + I * omega * s->damping;
}

/* bed modulus of zone z with the under-sleeper pad in series */
static double complex zone_k(const ft_sleeper *b, size_t z, double omega)
{
    if (b->hanging)
        return 0.0;
    const double complex kb = spring(&b->bed[z].modulus, omega);
    if (!b->has_usp)
        return kb;
    const double complex ku = spring(&b->usp, omega);
    return ku * kb / (ku + kb);
}

static double complex bed_at(const ft_sleeper *b, double y, double omega)
{
    for (size_t z = 0; z < b->n_bed; z++)
        if (y >= b->bed[z].from && y <= b->bed[z].to)
            return zone_k(b, z, omega);
    return 0.0;
}

/* ---- assembly ----------------------------------------------------------------------------- */

/* The assembled matrix in LAPACK band storage (entry (r, c) at row 2 kl + r - c of column c,
 * 3 kl + 1 rows). The assembly runs twice: first without storage (ab NULL), to find the half
 * bandwidth kl, then into the band. */
typedef struct tl {
    double complex *ab;
    size_t kl;
} tl;

static void put(tl *l, size_t r, size_t c, double complex v)
{
    const size_t d = r > c ? r - c : c - r;
    if (!l->ab)
        l->kl = d > l->kl ? d : l->kl;
    else
        l->ab[c * (3 * l->kl + 1) + (2 * l->kl + r) - c] += v;
}

/* k (sum a_i u_i)^2 / 2 on the dofs d with coefficients a */
static void put_spring(tl *l, const size_t *d, const double *a, int n, double complex k)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            put(l, d[i], d[j], k * a[i] * a[j]);
}

typedef struct snodes {     /* a beam sleeper's nodes and dofs                             */
    size_t n;
    double y[256];
    size_t dof[256][2];
    size_t crack;           /* node index or (size_t)-1                                    */
    size_t crack_dof[2];
    size_t pitch;           /* dof or (size_t)-1                                           */
    size_t n_dof;
} snodes;

static int cmp_d(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Nodes of a beam sleeper with |beta| L <= 2 on every element; dofs from base. */
static void sleeper_nodes(const fm2_sleeper *s, double omega, size_t base, snodes *sn)
{
    const ft_sleeper *b = &s->body;
    const double h = 0.5 * b->length;
    double p[32];
    int n = 0;
    p[n++] = -h;
    p[n++] = h;
    p[n++] = 0.0;
    p[n++] = s->y_seat[0];
    p[n++] = s->y_seat[1];
    if (b->crack.present)
        p[n++] = b->crack.position;
    for (size_t z = 0; z < b->n_bed; z++) {
        p[n++] = fmax(b->bed[z].from, -h);
        p[n++] = fmin(b->bed[z].to, h);
    }
    qsort(p, (size_t)n, sizeof *p, cmp_d);
    const double mu = b->mass / b->length, EI = b->E * b->second_moment;
    double qmax = mu * omega * omega;
    for (size_t z = 0; z < b->n_bed; z++)
        qmax = fmax(qmax, cabs(mu * omega * omega - zone_k(b, z, omega)));
    const double beta = pow(qmax / EI, 0.25);
    sn->n = 0;
    for (int i = 0; i < n; i++) {
        if (sn->n > 0 && p[i] - sn->y[sn->n - 1] <= 1e-12)
            continue;
        if (sn->n > 0) {
            const double a = sn->y[sn->n - 1], L = p[i] - a;
            const int ns = (int)ceil(beta * L / 2.0);
            for (int k = 1; k < ns && sn->n < 255; k++)
                sn->y[sn->n++] = a + L * k / ns;
        }
        if (sn->n < 256)
            sn->y[sn->n++] = p[i];
    }
    size_t d = base;
    sn->crack = (size_t)-1;
    for (size_t i = 0; i < sn->n; i++) {
        sn->dof[i][0] = d++;
        sn->dof[i][1] = d++;
        /* a crack node: a second (w, psi) on its right where the joint is not rigid */
        if (b->crack.present && fabs(sn->y[i] - b->crack.position) <= 1e-12
            && (isfinite(b->crack.rotational.stiffness) || b->crack.shear_flexible)) {
            sn->crack = i;
            sn->crack_dof[0] = b->crack.shear_flexible ? d++ : sn->dof[i][0];
            sn->crack_dof[1] = isfinite(b->crack.rotational.stiffness) ? d++ : sn->dof[i][1];
        }
    }
    sn->pitch = s->n_f == 2 ? d++ : (size_t)-1;
    sn->n_dof = d - base;
}

/* The node at y (y a breakpoint of the sleeper: seats, centre): bisection of the sorted
 * positions. */
static size_t node_near(const snodes *sn, double y)
{
    size_t lo = 0, hi = sn->n - 1;
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        if (sn->y[mid] <= y)
            lo = mid;
        else
            hi = mid;
    }
    return y - sn->y[lo] <= sn->y[hi] - y ? lo : hi;
}

/* Elements, crack springs, pitch of a beam sleeper. */
static int assemble_beam(tl *l, const fm2_sleeper *s, const snodes *sn, double omega)
{
    const ft_sleeper *b = &s->body;
    const double complex EI = b->E * b->second_moment * (1.0 + I * b->loss_factor);
    const double mu = b->mass / b->length;
    for (size_t i = 0; i + 1 < sn->n; i++) {
        const double L = sn->y[i + 1] - sn->y[i];
        const double complex q = mu * omega * omega - bed_at(b, sn->y[i] + 0.5 * L, omega);
        double complex K[16];
        if (element(EI, q, L, K) != 0)
            return -1;
        size_t d[4] = {sn->dof[i][0], sn->dof[i][1], sn->dof[i + 1][0], sn->dof[i + 1][1]};
        if (i == sn->crack) {
            d[0] = sn->crack_dof[0];
            d[1] = sn->crack_dof[1];
        }
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                put(l, d[r], d[c], K[4 * r + c]);
    }
    if (sn->crack != (size_t)-1) {
        const size_t c = sn->crack;
        const double a[2] = {1.0, -1.0};
        if (isfinite(b->crack.rotational.stiffness)) {
            const size_t d[2] = {sn->dof[c][1], sn->crack_dof[1]};
            put_spring(l, d, a, 2, spring(&b->crack.rotational, omega));
        }
        if (b->crack.shear_flexible) {
            const size_t d[2] = {sn->dof[c][0], sn->crack_dof[0]};
            put_spring(l, d, a, 2, spring(&b->crack.shear, omega));
        }
    }
    if (sn->pitch != (size_t)-1)
        put(l, sn->pitch, sn->pitch,
            (b->hanging ? 0.0 : spring(&b->ballast_pitch, omega)) - omega * omega * b->pitch_inertia);
    return 0;
}

/* A rigid sleeper: heave z, roll phi (w = z + y phi), pitch theta; bed integrals here. */
static void assemble_rigid(tl *l, const fm2_sleeper *s, size_t base, double omega)
{
    const ft_sleeper *b = &s->body;
    double complex k0 = 0.0, k1 = 0.0, k2 = 0.0;
    for (size_t z = 0; z < b->n_bed; z++) {
        const double y0 = b->bed[z].from, y1 = b->bed[z].to;
        const double complex k = zone_k(b, z, omega);
        k0 += k * (y1 - y0);
        k1 += k * (y1 * y1 - y0 * y0) / 2.0;
        k2 += k * (y1 * y1 * y1 - y0 * y0 * y0) / 3.0;
    }
    const double w2 = omega * omega;
    put(l, base, base, k0 - w2 * b->mass);
    put(l, base, base + 1, k1);
    put(l, base + 1, base, k1);
    put(l, base + 1, base + 1, k2 - w2 * b->roll_inertia);
    if (s->n_f == 2)
        put(l, base + 2, base + 2,
            (b->hanging ? 0.0 : spring(&b->ballast_pitch, omega)) - w2 * b->pitch_inertia);
}

typedef struct rnode {
    int rail;
    double x;
    size_t dof;
} rnode;

static size_t rail_dof(const rnode *rn, size_t n, int rail, double x)
{
    for (size_t i = 0; i < n; i++)
        if (rn[i].rail == rail && fabs(rn[i].x - x) <= 1e-9)
            return rn[i].dof;
    return (size_t)-1;
}

/* Rail node positions of one rail: ends, fasteners, loads, points; |beta| L <= 2. */
static size_t rail_nodes(const fm2_model *m, int rail, double omega, const fm2_load *loads,
                         size_t n_load, const ft_track_point *pts, size_t n_pt, double **out)
{
    size_t cap = 2 + n_load + n_pt + 2 * m->n;
    double *p = malloc(cap * sizeof *p);
    if (!p)
        return 0;
    size_t n = 0;
    p[n++] = m->x_left;
    p[n++] = m->x_right;
    for (size_t i = 0; i < m->n; i++)
        for (int f = 0; f < m->sl[i].n_f; f++)
            p[n++] = m->sl[i].x_seat[rail] + (m->sl[i].n_f == 2 ? (f ? 0.5 : -0.5) * m->sl[i].gap : 0.0);
    for (size_t i = 0; i < n_load; i++)
        p[n++] = loads[i].x;
    for (size_t i = 0; i < n_pt; i++)
        if (pts[i].rail == rail)
            p[n++] = pts[i].x;
    qsort(p, n, sizeof *p, cmp_d);
    const double beta = pow(m->rail.mass * omega * omega / (m->rail.E * m->rail.second_moment), 0.25);
    size_t total = 1;
    for (size_t i = 1; i < n; i++)
        if (p[i] - p[i - 1] > 1e-9)
            total += (size_t)ceil(beta * (p[i] - p[i - 1]) / 2.0);
    double *x = malloc(total * sizeof *x);
    if (!x) {
        free(p);
        return 0;
    }
    size_t k = 0;
    x[k++] = p[0];
    for (size_t i = 1; i < n; i++) {
        if (p[i] - x[k - 1] <= 1e-9)
            continue;
        const double a = x[k - 1], L = p[i] - a;
        const size_t ns = (size_t)ceil(beta * L / 2.0);
        for (size_t j = 1; j < ns; j++)
            x[k++] = a + L * (double)j / (double)ns;
        x[k++] = p[i];
    }
    free(p);
    *out = x;
    return k;
}

/* The pads of a sleeper: fastener f of seat r between its rail node and the sleeper. */
static int assemble_pads(tl *l, const fm2_sleeper *s, const snodes *sn, size_t base,
                         const rnode *rn, size_t n_rn, double omega)
{
    for (int r = 0; r < 2; r++) {
        const double complex kp = spring(&s->pad[r], omega);
        if (kp == 0.0)
            continue;
        for (int f = 0; f < s->n_f; f++) {
            const double arm = s->n_f == 2 ? (f ? 0.5 : -0.5) * s->gap : 0.0;
            const size_t rd = rail_dof(rn, n_rn, r, s->x_seat[r] + arm);
            if (rd == (size_t)-1)
                return -1;
            if (s->body.model == FT_SLEEPER_BEAM) {
                const size_t d[3] = {rd, sn->dof[node_near(sn, s->y_seat[r])][0], sn->pitch};
                const double a[3] = {1.0, -1.0, -arm};
                put_spring(l, d, a, s->n_f == 2 ? 3 : 2, kp);
            } else {
                const size_t d[4] = {rd, base, base + 1, base + 2};
                const double a[4] = {1.0, -1.0, -s->y_seat[r], -arm};
                put_spring(l, d, a, s->n_f == 2 ? 4 : 3, kp);
            }
        }
    }
    return 0;
}

/* Bending moment M = EI w'' at node i of a beam sleeper: the element to its right (the last
 * node: to its left) carries the state whose end displacements the solution gives; its initial
 * state follows from w(0), w'(0), w(L), w'(L) through the Krylov functions, and at the right
 * end w'' is the third row of the transfer. */
static double complex moment(const fm2_sleeper *s, const snodes *sn, const double complex *x,
                             size_t i, double omega)
{
    const ft_sleeper *b = &s->body;
    const int at_left = i + 1 < sn->n;
    const size_t e = at_left ? i : i - 1;
    const double L = sn->y[e + 1] - sn->y[e];
    const double complex EI = b->E * b->second_moment * (1.0 + I * b->loss_factor);
    const double complex b4 =
        (b->mass / b->length * omega * omega - bed_at(b, sn->y[e] + 0.5 * L, omega)) / EI;
    double complex g[4];
    krylov(b4, L, g);
    const size_t wl = e == sn->crack ? sn->crack_dof[0] : sn->dof[e][0];
    const size_t pl = e == sn->crack ? sn->crack_dof[1] : sn->dof[e][1];
    /* w(L) = w0 g0 + w0' g1 + w0'' g2 + w0''' g3, w'(L) = w0 b4 g3 + w0' g0 + w0'' g1 +
     * w0''' g2: two equations for w0'', w0''' */
    const double complex w0 = x[wl], t0 = x[pl], wL = x[sn->dof[e + 1][0]], tL = x[sn->dof[e + 1][1]];
    const double complex r1 = wL - w0 * g[0] - t0 * g[1], r2 = tL - w0 * b4 * g[3] - t0 * g[0];
    const double complex det = g[2] * g[2] - g[3] * g[1];
    const double complex w2 = (r1 * g[2] - r2 * g[3]) / det, w3 = (r2 * g[2] - r1 * g[1]) / det;
    if (at_left)
        return EI * w2;
    /* w''(L) = w0 b4 g2 + w0' b4 g3 + w0'' g0 + w0''' g1 */
    return EI * (w0 * b4 * g[2] + t0 * b4 * g[3] + w2 * g[0] + w3 * g[1]);
}

/* Rails, sleepers and pads into l. 0, or -1 (an element failed, a fastener without a node). */
static int assemble_all(tl *l, const fm2_model *m, double omega, double *const *rx,
                        const size_t *nr, const rnode *rn, size_t n_rn, const snodes *sn,
                        const size_t *sbase)
{
    const double complex EIr = m->rail.E * m->rail.second_moment * (1.0 + I * m->rail.loss_factor);
    for (int r = 0, k0 = 0; r < 2; k0 += (int)nr[r], r++)
        for (size_t i = 0; i + 1 < nr[r]; i++) {
            double complex K[16];
            if (element(EIr, m->rail.mass * omega * omega, rx[r][i + 1] - rx[r][i], K) != 0)
                return -1;
            const size_t a = rn[(size_t)k0 + i].dof, b = rn[(size_t)k0 + i + 1].dof;
            const size_t d[4] = {a, a + 1, b, b + 1};
            for (int p = 0; p < 4; p++)
                for (int q = 0; q < 4; q++)
                    put(l, d[p], d[q], K[4 * p + q]);
        }
    for (size_t i = 0; i < m->n; i++) {
        const fm2_sleeper *s = &m->sl[i];
        if (s->body.model == FT_SLEEPER_BEAM) {
            if (assemble_beam(l, s, &sn[i], omega) != 0)
                return -1;
        } else {
            assemble_rigid(l, s, sbase[i], omega);
        }
        if (assemble_pads(l, s, &sn[i], sbase[i], rn, n_rn, omega) != 0) {
            printf("fm2_solve: a fastener without a rail node\n");
            return -1;
        }
    }
    return 0;
}

int fm2_solve(const fm2_model *m, double omega, const fm2_load *loads, size_t n_load,
              const ft_track_point *pts, size_t n_pt, double complex *w, size_t sl_index,
              double complex *out)
{
    int rc = -1;
    double *rx[2] = {NULL, NULL};
    size_t nr[2];
    for (int r = 0; r < 2; r++)
        nr[r] = rail_nodes(m, r, omega, loads, n_load, pts, n_pt, &rx[r]);
    const size_t n_rn = nr[0] + nr[1];
    rnode *rn = malloc(n_rn * sizeof *rn);
    snodes *sn = malloc((m->n ? m->n : 1) * sizeof *sn);
    size_t *sbase = malloc((m->n ? m->n : 1) * sizeof *sbase);
    tl l = {NULL, 1};
    double complex *ab = NULL, *rhs = NULL;
    lapack_int *ipiv = NULL;
    if (!rx[0] || !rx[1] || !rn || !sn || !sbase)
        goto done;
    for (int r = 0, k = 0; r < 2; r++)
        for (size_t i = 0; i < nr[r]; i++, k++)
            rn[k] = (rnode){r, rx[r][i], 0};
    /* dofs in the order of position along the track (a narrow band): the three sorted lists
     * (rail 0 nodes, rail 1 nodes, sleepers by their mid-seat x, as given) merged */
    size_t ndof = 0, at[3] = {0, 0, 0};
    const size_t len[3] = {nr[0], nr[1], m->n};
    while (at[0] < len[0] || at[1] < len[1] || at[2] < len[2]) {
        int next = -1;
        double xn = INFINITY;
        for (int q = 0; q < 3; q++) {
            if (at[q] == len[q])
                continue;
            const double xq = q < 2 ? rx[q][at[q]]
                                    : 0.5 * (m->sl[at[2]].x_seat[0] + m->sl[at[2]].x_seat[1]);
            if (xq < xn) {
                xn = xq;
                next = q;
            }
        }
        if (next < 2) {
            rn[(next ? nr[0] : 0) + at[next]++].dof = ndof;
            ndof += 2;
            continue;
        }
        const size_t i = at[2]++;
        const fm2_sleeper *s = &m->sl[i];
        sbase[i] = ndof;
        if (s->body.model == FT_SLEEPER_BEAM) {
            sleeper_nodes(s, omega, ndof, &sn[i]);
            ndof += sn[i].n_dof;
        } else {
            ndof += s->n_f == 2 ? 3 : 2;
        }
    }
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            ab = l.ab = calloc((3 * l.kl + 1) * ndof, sizeof *l.ab);
            rhs = calloc(ndof * n_load, sizeof *rhs);
            ipiv = malloc(ndof * sizeof *ipiv);
            if (!l.ab || !rhs || !ipiv)
                goto done;
        }
        if (assemble_all(&l, m, omega, rx, nr, rn, n_rn, sn, sbase) != 0)
            goto done;
    }
    const size_t kl = l.kl, ldab = 3 * kl + 1;
    static const double val[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
    for (size_t q = 0; q < n_load; q++)
        for (int r = 0; r < 2; r++)
            if (val[loads[q].kind][r] != 0.0)
                rhs[q * ndof + rail_dof(rn, n_rn, r, loads[q].x)] = val[loads[q].kind][r];
    if (LAPACKE_zgbsv(LAPACK_COL_MAJOR, (lapack_int)ndof, (lapack_int)kl, (lapack_int)kl,
                      (lapack_int)n_load, (lapack_complex_double *)ab, (lapack_int)ldab, ipiv,
                      (lapack_complex_double *)rhs, (lapack_int)ndof) != 0) {
        printf("fm2_solve: zgbsv failed\n");
        goto done;
    }
    for (size_t q = 0; q < n_load; q++) {
        const double complex *x = rhs + q * ndof;
        for (size_t j = 0; j < n_pt; j++)
            w[q * n_pt + j] = x[rail_dof(rn, n_rn, pts[j].rail, pts[j].x)];
        if (sl_index < m->n && out) {
            const fm2_sleeper *s = &m->sl[sl_index];
            double complex *o = out + q * 6;
            if (s->body.model == FT_SLEEPER_BEAM) {
                const snodes *t = &sn[sl_index];
                const size_t nd[3] = {node_near(t, s->y_seat[0]), node_near(t, s->y_seat[1]),
                                      node_near(t, 0.0)};
                for (int k = 0; k < 3; k++) {
                    o[k] = x[t->dof[nd[k]][0]];
                    o[3 + k] = moment(s, t, x, nd[k], omega);
                }
            } else {
                const size_t b = sbase[sl_index];
                o[0] = x[b] + s->y_seat[0] * x[b + 1];
                o[1] = x[b] + s->y_seat[1] * x[b + 1];
                o[2] = x[b];
                o[3] = o[4] = o[5] = 0.0;
            }
        }
    }
    rc = 0;
done:
    free(rx[0]);
    free(rx[1]);
    free(rn);
    free(sn);
    free(sbase);
    free(ab);
    free(rhs);
    free(ipiv);
    return rc;
}
