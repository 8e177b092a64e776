/* Bloch waves of a line system and the impedances of the semi-infinite track
 * (docs/theory-two-rail.md, "Bloch waves"): with B = S_LR, C = S_LL + S_RR the waves solve
 * (lambda^2 B + lambda C + B^T) u = 0. One rail (a family): a quadratic in z = lambda +
 * 1/lambda; two rails: the eigenvalues of a linearisation (LAPACK zggev). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "track/track_internal.h"

/* ---- null vectors ------------------------------------------------------------------------ */

/* A null vector of a (numerically) singular n x n matrix (n <= 4, row-major) by elimination
 * with complete pivoting: the last pivot is the one that vanishes. The pivoting permutes the
 * index lists r (rows) and c (columns), not the entries. Scaled to max |v_i| = 1. */
static void null_vector(int n, const double complex *M, double complex *v)
{
    double complex a[16];
    int r[4] = {0, 1, 2, 3}, c[4] = {0, 1, 2, 3};
    memcpy(a, M, (size_t)(n * n) * sizeof *a);
    int rank = n - 1;
    for (int k = 0; k < n - 1 && rank == n - 1; k++) {
        int bi = k, bj = k;
        for (int i = k; i < n; i++)
            for (int j = k; j < n; j++)
                if (ft__tr_mag(a[r[i] * n + c[j]]) > ft__tr_mag(a[r[bi] * n + c[bj]])) {
                    bi = i;
                    bj = j;
                }
        const int ti = r[k], tj = c[k];
        r[k] = r[bi];
        r[bi] = ti;
        c[k] = c[bj];
        c[bj] = tj;
        const double complex piv = a[r[k] * n + c[k]];
        if (piv == 0.0) {
            rank = k; /* the rest is zero: a null space of more dimensions */
            break;
        }
        for (int i = k + 1; i < n; i++) {
            const double complex l = a[r[i] * n + c[k]] / piv;
            for (int j = k; j < n; j++)
                a[r[i] * n + c[j]] -= l * a[r[k] * n + c[j]];
        }
    }
    /* y_rank = 1, y beyond rank = 0, back substitution above */
    double complex y[4] = {0.0, 0.0, 0.0, 0.0};
    y[rank] = 1.0;
    for (int i = rank - 1; i >= 0; i--) {
        double complex acc = 0.0;
        for (int j = i + 1; j <= rank; j++)
            acc -= a[r[i] * n + c[j]] * y[j];
        y[i] = acc / a[r[i] * n + c[i]];
    }
    double big = 0.0;
    for (int i = 0; i < n; i++)
        big = fmax(big, ft__tr_mag(y[i]));
    for (int i = 0; i < n; i++)
        v[c[i]] = y[i] / big;
}

/* ---- blocks of the condensed line ---------------------------------------------------- */

typedef struct blocks {
    int m;
    double complex B[16], C[16], Sll[16], Srr[16];
} blocks;

static void get_blocks(const ft__tr_line *ln, blocks *k)
{
    const int m = ln->n_b / 2, nb = ln->n_b;
    k->m = m;
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            k->Sll[i * m + j] = ln->S[i * nb + j];
            k->Srr[i * m + j] = ln->S[(m + i) * nb + m + j];
            k->B[i * m + j] = ln->S[i * nb + m + j];
            k->C[i * m + j] = k->Sll[i * m + j] + k->Srr[i * m + j];
        }
}

/* The wave's cut vector u (lambda^2 B + lambda C + B^T) u = 0 and, transposed, v. */
static void wave_vectors(const blocks *k, double complex lam, double complex *u, double complex *v)
{
    const int m = k->m;
    double complex Q[16], Qt[16];
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            Q[i * m + j] = lam * lam * k->B[i * m + j] + lam * k->C[i * m + j] + k->B[j * m + i];
            Qt[j * m + i] = Q[i * m + j];
        }
    null_vector(m, Q, u);
    if (v)
        null_vector(m, Qt, v);
}

/* Mean power entering the cell at its left cut, (1/2) Re(conj(f) . i omega u), for the wave
 * lambda, u: f = (S_LL + lambda S_LR) u. Positive: the wave carries energy towards +x. */
static double flux(const blocks *k, double complex lam, const double complex *u, double omega)
{
    double p = 0.0;
    for (int i = 0; i < k->m; i++) {
        double complex f = 0.0;
        for (int j = 0; j < k->m; j++)
            f += (k->Sll[i * k->m + j] + lam * k->B[i * k->m + j]) * u[j];
        p += cimag(conj(f) * u[i]);
    }
    return -0.5 * omega * p;
}

/* ---- one rail: the quadratic in z ---------------------------------------------------- */

/* log det S_LR of a chain: prod det(coupling blocks) / det K_II (the rows L + I and columns
 * I + R of the cell matrix form a block triangular matrix whose diagonal blocks are the
 * couplings of consecutive nodes). Keeps the strongly evanescent wave of a long line. */
static int chain_logdet(const ft__tr_line *ln, double complex *loga)
{
    double complex m = 1.0;
    long e = 0;
    for (size_t i = 0; i + 1 < ln->n_nodes; i++) {
        const double complex *c = ln->coup + 4 * i;
        const double complex d = c[0] * c[3] - c[1] * c[2];
        if (d == 0.0)
            return -1;
        m *= d;
        int k;
        frexp(ft__tr_mag(m), &k);
        m = CMPLX(ldexp(creal(m), -k), ldexp(cimag(m), -k));
        e += k;
    }
    *loga = clog(m) + (double)e * M_LN2 - ln->logdet;
    return 0;
}

/* z roots of det(B) z^2 + b z + c = 0 (docs/theory-bands.md); logz[i] set where |z| is too
 * large for z itself (then lambda = 1/z). */
static int z_roots(const ft__tr_line *ln, const blocks *k, int undamped, double complex z[2],
                   double complex logz[2], int huge[2])
{
    const double complex *B = k->B, *C = k->C;
    double complex qa = B[0] * B[3] - B[1] * B[2];
    double complex qb = B[0] * C[3] + B[3] * C[0] - C[1] * (B[1] + B[2]);
    double complex qc = C[0] * C[3] - C[1] * C[1] - (B[1] - B[2]) * (B[1] - B[2]);
    double complex loga = 0.0;
    const int have_log = ln->chain && ln->long_cell && ln->n_int > 0 && chain_logdet(ln, &loga) == 0;
    if (have_log)
        qa = creal(loga) > -700.0 ? cexp(loga) : 0.0;
    else if (qa != 0.0)
        loga = clog(qa);
    if (undamped) {
        qa = creal(qa);
        qb = creal(qb);
        qc = creal(qc);
    }
    const double complex disc = qb * qb - 4.0 * qa * qc;
    double complex r = (undamped && creal(disc) >= 0.0) ? sqrt(creal(disc)) : csqrt(disc);
    if (creal(conj(qb) * r) < 0.0)
        r = -r;
    const double complex q = -0.5 * (qb + r);
    if (q == 0.0 || (qa == 0.0 && !have_log))
        return -1;
    z[0] = qc / q;
    huge[0] = huge[1] = 0;
    logz[0] = 0.0;
    logz[1] = clog(q) - loga;
    if (creal(logz[1]) > 18.0) /* |z| > 6.6e7: lambda = 1/z to 1e-15 */
        huge[1] = 1;
    else
        z[1] = q / qa;
    if (undamped && creal(disc) >= 0.0) {
        z[0] = creal(z[0]);
        z[1] = creal(z[1]);
    }
    return 0;
}

/* lambda of the wave decaying towards +x for a root z (a propagating one by its flux). */
static double complex lam_of_z(const blocks *k, double complex z, double complex logz, int huge,
                               double omega, int undamped, int *propagating)
{
    *propagating = 0;
    if (huge)
        return creal(logz) < 700.0 ? cexp(-logz) : 0.0;
    const double complex r = csqrt((z - 2.0) * (z + 2.0));
    const double complex l1 = 0.5 * (z + r), l2 = 0.5 * (z - r);
    if (undamped && cimag(z) == 0.0 && fabs(creal(z)) <= 2.0) {
        *propagating = 1;
        double complex u[4];
        wave_vectors(k, l1, u, NULL);
        return flux(k, l1, u, omega) >= 0.0 ? l1 : l2;
    }
    return ft__tr_mag(l1) >= ft__tr_mag(l2) ? 1.0 / l1 : 1.0 / l2;
}

/* ---- two rails: the eigenvalues of the linearised pencil ------------------------------ */

/* A decaying wave of two rails: multiplier, cut vectors u (Q(lam) u = 0) and v
 * (Q(lam)^T v = 0), Q = lam^2 B + lam C + B^T. */
typedef struct gwave {
    double complex lam, u[4], v[4];
    int prop;
} gwave;

/* One correction lam -= (v^T Q u) / (v^T Q' u), Q' = 2 lam B + C, with the wave's own vectors:
 * it converges to that wave's multiplier even beside another one (two families nearly
 * degenerate). */
static void correct(const blocks *k, gwave *g)
{
    const int m = k->m;
    double complex num = 0.0, den = 0.0;
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            const double complex q = g->lam * g->lam * k->B[i * m + j] + g->lam * k->C[i * m + j]
                                     + k->B[j * m + i];
            const double complex d = 2.0 * g->lam * k->B[i * m + j] + k->C[i * m + j];
            num += g->v[i] * q * g->u[j];
            den += g->v[i] * d * g->u[j];
        }
    if (den != 0.0 && isfinite(creal(num / den)) && isfinite(cimag(num / den)))
        g->lam -= num / den;
}

/* One step of inverse iteration on the wave's vectors: Q(lam) u' = u, Q(lam)^T v' = v (Q
 * nearly singular: the step pulls u and v onto its null vectors), scaled to max 1. */
static void refine_vectors(const blocks *k, gwave *g)
{
    const int m = k->m;
    double complex Q[16], Qt[16], u[4], v[4];
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            Q[i * m + j] = g->lam * g->lam * k->B[i * m + j] + g->lam * k->C[i * m + j]
                           + k->B[j * m + i];
            Qt[j * m + i] = Q[i * m + j];
        }
    memcpy(u, g->u, sizeof u);
    memcpy(v, g->v, sizeof v);
    if (ft__tr_solve(m, Q, u, 1) != 0 || ft__tr_solve(m, Qt, v, 1) != 0)
        return; /* exactly singular: the vectors are null vectors already */
    double nu = 0.0, nv = 0.0;
    for (int i = 0; i < m; i++) {
        nu = fmax(nu, ft__tr_mag(u[i]));
        nv = fmax(nv, ft__tr_mag(v[i]));
    }
    if (!(nu > 0.0 && nv > 0.0 && isfinite(nu) && isfinite(nv)))
        return;
    for (int i = 0; i < m; i++) {
        g->u[i] = u[i] / nu;
        g->v[i] = v[i] / nv;
    }
}

/* The m = 4 waves decaying towards +x: the eigenpairs of the linearisation
 * [[0, s I], [-B^T, -C]] x = lam [[s I, 0], [0, B]] x, x = (u, lam u), left eigenvectors
 * (., v) (s: the size of C, so that every block is of one size; the cut dofs scaled so that
 * the w and psi blocks of C are too), then one correction each; the ones on the unit circle
 * (undamped) chosen by their flux. */
static int pencil_waves(const blocks *k, double omega, int undamped, gwave *out)
{
    enum { M = 4, N = 8 };
    double complex A[N * N], E[N * N], al[N], be[N], VL[N * N], VR[N * N];
    double sc[M], size = 0.0;
    for (int i = 0; i < M; i += 2) {
        const double w = ft__tr_mag(k->C[i * M + i]), p = ft__tr_mag(k->C[(i + 1) * M + i + 1]);
        sc[i] = 1.0;
        sc[i + 1] = (w > 0.0 && p > 0.0) ? sqrt(w / p) : 1.0;
        size = fmax(size, w);
    }
    if (!(size > 0.0))
        size = 1.0;
    memset(A, 0, sizeof A);
    memset(E, 0, sizeof E);
    for (int i = 0; i < M; i++) {
        A[(M + i) * N + i] = size; /* column-major: A(i, M + i) = s */
        E[i * N + i] = size;
        for (int j = 0; j < M; j++) {
            const double f = sc[i] * sc[j];
            A[j * N + M + i] = -f * k->B[j * M + i]; /* A(M + i, j) = -B^T(i, j) */
            A[(M + j) * N + M + i] = -f * k->C[i * M + j];
            E[(M + j) * N + M + i] = f * k->B[i * M + j];
        }
    }
    if (LAPACKE_zggev(LAPACK_COL_MAJOR, 'V', 'V', N, (lapack_complex_double *)A, N,
                      (lapack_complex_double *)E, N, (lapack_complex_double *)al,
                      (lapack_complex_double *)be, (lapack_complex_double *)VL, N,
                      (lapack_complex_double *)VR, N) != 0)
        return -1;
    gwave g[N];
    double mod[N];
    int circle[N];
    for (int i = 0; i < N; i++) {
        g[i].lam = be[i] != 0.0 ? al[i] / be[i] : INFINITY;
        for (int j = 0; j < M; j++) {
            g[i].u[j] = sc[j] * VR[i * N + j];
            g[i].v[j] = sc[j] * conj(VL[i * N + M + j]);
        }
        if (isfinite(creal(g[i].lam)) && isfinite(cimag(g[i].lam)) && g[i].lam != 0.0) {
            correct(k, &g[i]);
            refine_vectors(k, &g[i]);
            correct(k, &g[i]);
        }
        mod[i] = cabs(g[i].lam);
        circle[i] = 0;
        if (undamped && isfinite(mod[i]) && mod[i] > 0.0) {
            const double complex z = g[i].lam + 1.0 / g[i].lam;
            circle[i] = fabs(cimag(z)) <= 1e-9 * (1.0 + cabs(z)) && fabs(creal(z)) <= 2.0;
        }
    }
    int n = 0;
    for (int i = 0; i < N && n <= M; i++) {
        if (circle[i] ? flux(k, g[i].lam, g[i].u, omega) < 0.0 : !(mod[i] < 1.0))
            continue;
        if (n < M) {
            out[n] = g[i];
            out[n].prop = circle[i];
        }
        n++;
    }
    if (n != M) { /* round-off on the unit circle: the four smallest |lambda| */
        int used[N] = {0};
        for (int j = 0; j < M; j++) {
            int best = -1;
            for (int i = 0; i < N; i++)
                if (!used[i] && (best < 0 || mod[i] < mod[best]))
                    best = i;
            used[best] = 1;
            out[j] = g[best];
            out[j].prop = circle[best];
        }
    }
    for (int j = 0; j < M; j++)
        if (out[j].prop) /* on the unit circle exactly */
            out[j].lam /= cabs(out[j].lam);
    return 0;
}

/* ---- the waves of a line ------------------------------------------------------------- */

double complex ft__tr_mu(double complex lam, int propagating)
{
    double complex mu = lam != 0.0 ? clog(lam) : CMPLX(-INFINITY, 0.0);
    if (cimag(mu) <= -M_PI)
        mu = CMPLX(creal(mu), M_PI);
    return propagating ? CMPLX(0.0, cimag(mu)) : mu;
}

int ft__tr_bloch(ft__tr_line *ln, double omega, int undamped, int with_vectors, ft__tr_waves *w)
{
    blocks k;
    get_blocks(ln, &k);
    const int m = k.m;
    w->m = m;
    gwave g[4];
    if (m == 2) {
        double complex z[2], logz[2];
        int huge[2];
        if (z_roots(ln, &k, undamped, z, logz, huge) != 0) {
            snprintf(ln->errmsg, sizeof ln->errmsg, "degenerate Bloch equation");
            return -1;
        }
        for (int i = 0; i < 2; i++) {
            if (!huge[i] && !(isfinite(creal(z[i])) && isfinite(cimag(z[i])))) {
                snprintf(ln->errmsg, sizeof ln->errmsg, "a Bloch wave is not finite (overflow)");
                return -1;
            }
            g[i].lam = lam_of_z(&k, z[i], logz[i], huge[i], omega, undamped, &g[i].prop);
            w->z[i] = huge[i] ? (creal(logz[i]) < 700.0 ? cexp(logz[i]) : INFINITY) : z[i];
            if (with_vectors)
                wave_vectors(&k, g[i].lam, g[i].u, g[i].v);
        }
    } else {
        if (pencil_waves(&k, omega, undamped, g) != 0) {
            snprintf(ln->errmsg, sizeof ln->errmsg, "the Bloch eigenproblem failed");
            return -1;
        }
        for (int i = 0; i < m; i++)
            w->z[i] = g[i].lam != 0.0 ? g[i].lam + 1.0 / g[i].lam : INFINITY;
    }
    /* least attenuated first; equal attenuations within round-off (a complex pair of the
     * undamped track) by ascending Im mu, so that the order does not follow round-off */
    for (int i = 1; i < m; i++)
        for (int j = i; j > 0; j--) {
            const double a = cabs(g[j - 1].lam), b = cabs(g[j].lam);
            const int tie = fabs(a - b) <= 1e-12 * fmax(a, b);
            if ((!tie && b > a)
                || (tie && cimag(ft__tr_mu(g[j].lam, 0)) < cimag(ft__tr_mu(g[j - 1].lam, 0)))) {
                const gwave t = g[j];
                g[j] = g[j - 1];
                g[j - 1] = t;
                const double complex zt = w->z[j];
                w->z[j] = w->z[j - 1];
                w->z[j - 1] = zt;
            }
        }
    for (int j = 0; j < m; j++) {
        w->lam[j] = g[j].lam;
        w->propagating[j] = g[j].prop;
    }
    if (!with_vectors)
        return 0;
    double complex F[16], G[16];
    for (int j = 0; j < m; j++) {
        const double complex l = g[j].lam;
        for (int i = 0; i < m; i++) {
            double complex f = 0.0, gg = 0.0;
            for (int c = 0; c < m; c++) {
                f += (k.Sll[i * m + c] + l * k.B[i * m + c]) * g[j].u[c];
                gg += (l * k.B[c * m + i] + k.Srr[i * m + c]) * g[j].v[c];
            }
            F[i * m + j] = f;
            G[i * m + j] = gg;
            w->U[i * m + j] = g[j].u[i];
            w->V[i * m + j] = g[j].v[i];
        }
    }
    if (ft__tr_inverse(m, w->U, w->Ui) != 0 || ft__tr_inverse(m, w->V, w->Vi) != 0) {
        snprintf(ln->errmsg, sizeof ln->errmsg, "degenerate Bloch waves");
        return -1;
    }
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            double complex zr = 0.0, zl = 0.0;
            for (int c = 0; c < m; c++) {
                zr += F[i * m + c] * w->Ui[c * m + j];
                zl += G[i * m + c] * w->Vi[c * m + j];
            }
            w->ZR[i * m + j] = zr;
            w->ZL[i * m + j] = zl;
        }
    return 0;
}
