/* The undamped Bloch quadratic of a one-rail cell condensed in binary128 (GCC's __float128,
 * libquadmath), for the band finder's shallow dips of the discriminant (edges.c, refine_dip;
 * docs/theory-bands.md, "Passing and stopping bands, band edges").
 *
 * Why: where the two roots z of the quadratic meet inside (-2, 2) and become a complex pair
 * over a stopping band of relative width w, their scaled discriminant dips to about -C w^2
 * (C ~ 40 on the classic cell). In doubles dhat carries a round-off of about 1e-13 (some
 * 100 .. 500 ulp of the quadratic's coefficients, from the condensation), so bands narrower
 * than 3.6e-8 .. 2.7e-7 of f were lost under it; a band of 1e-9 needs dhat resolved to ~1e-18 ..
 * 1e-17. A long double (64-bit mantissa, eps 5.4e-20, the same ~500 ulp: ~3e-17) would not
 * resolve the shallower of the two; binary128 (eps 9.6e-35, ~1e-31 after the same growth)
 * does, with 13 decades to spare. (Measured: the double round-off is that of the quadratic
 * formed from S in doubles, not the condensation's: the double S with the quadratic in
 * binary128 gives dhat to ~1e-21; docs/theory-bands.md.)
 *
 * What: every piece that sets the quadratic's coefficients, in binary128 from the plan's double
 * inputs (the rail's properties, the supports' stiffnesses and masses, the mesh, and omega as
 * the double path has it): the beam's exponents, each span's transfer matrix expm(A L) and
 * dynamic stiffness, the supports' condensed stiffness, the assembly onto the mesh's degrees of
 * freedom, the dense LU of K_II with partial pivoting, the Schur complement S and the quadratic
 * of ft__floquet_bloch. It is undamped (everything real) and runs where that path is plain: two
 * waves, a dense interior system (n_int <= DENSE_MAX) and real exponents sigma (always, without a foundation: p^2 - 4q = (ad - bc)^2 + 4bd > 0).
 * A long cell's rescaling of S_LR
 * is not needed: binary128 reaches 1e+-4932, and where a pair meets inside (-2, 2) both roots
 * are of order one (the classic cell is "long" above ~6 kHz; its round-off here is ~1e-32,
 * docs/theory-bands.md). Elsewhere it declines and the finder keeps its double rule. The ordinary sweep never calls it,
 * so its results stay bit-identical. */
#include <math.h>
#include <string.h>

#include "floquet/floquet_internal.h"
#include "model/model_internal.h"

__extension__ typedef __float128 qr;

#if defined(__has_include) && __has_include(<quadmath.h>)
#include <quadmath.h>
#else
/* clang (the fuzz build) links GCC's libquadmath but does not see its header */
qr sqrtq(qr x);
qr fabsq(qr x);
qr coshq(qr x);
qr sinhq(qr x);
qr cosq(qr x);
qr sinq(qr x);
qr expq(qr x);
#endif

/* C(s) = cosh(sqrt(s) L) and S(s) = sinh(sqrt(s) L) / sqrt(s) for real s (cos and sin of
 * sqrt(-s) L below zero); their Taylor series where |s L^2| < 1e-8 (truncation < 1e-42). */
static void cs_q(qr s, qr L, qr *C, qr *S)
{
    const qr x = s * L * L;
    if (fabsq(x) < 1e-8) {
        *C = 1 + x / 2 * (1 + x / 12 * (1 + x / 30 * (1 + x / 56)));
        *S = L * (1 + x / 6 * (1 + x / 20 * (1 + x / 42 * (1 + x / 72))));
        return;
    }
    const qr r = sqrtq(fabsq(s)), t = r * L;
    *C = s > 0 ? coshq(t) : cosq(t);
    *S = (s > 0 ? sinhq(t) : sinq(t)) / r;
}

/* 4x4 row-major product Z = X Y. */
static void mul4(const qr *X, const qr *Y, qr *Z)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            qr acc = 0;
            for (int k = 0; k < 4; k++)
                acc += X[4 * i + k] * Y[4 * k + j];
            Z[4 * i + j] = acc;
        }
}

/* The state matrix A of span.h for the undamped beam at omega, and its exponents sigma (the
 * roots of sigma^2 + p sigma + q, p = a d + b c, q = b d (a c - 1)); -1 if they are complex. */
static int beam_q(const ft_floquet *fq, qr omega, qr A[16], qr sigma[2])
{
    ft__rail_props rp;
    ft__rail_props_get(&fq->cell.rail, &rp);
    const qr w2 = omega * omega;
    const qr a = fq->cell.rail.beam == FT_BEAM_TIMOSHENKO ? 1 / (qr)rp.kGA : 0;
    const qr b = 1 / (qr)rp.EI;
    const qr c = fq->cell.rail.beam != FT_BEAM_EULER_BERNOULLI ? (qr)rp.rhoI * w2 : 0;
    qr d = (qr)rp.rhoA * w2;
    if (fq->cell.continuous)
        d -= (qr)fq->cell.foundation.stiffness;
    memset(A, 0, 16 * sizeof *A);
    A[1] = 1;
    A[3] = a;
    A[6] = b;
    A[9] = -c;
    A[11] = -1;
    A[12] = -d;
    const qr p = a * d + b * c, q = b * d * (a * c - 1), disc = p * p - 4 * q;
    if (!(disc >= 0))
        return -1;
    const qr r = p >= 0 ? sqrtq(disc) : -sqrtq(disc), big = -(p + r) / 2;
    sigma[0] = big;
    sigma[1] = big != 0 ? q / big : 0;
    return 0;
}

/* The dynamic stiffness of a span of length L (span.h's dofs and signs): T = expm(A L) =
 * c0 I + t0 A + c2 A^2 + t2 A^3, the Sylvester interpolation of C and S at the two exponents
 * (their derivatives where the exponents meet, omega -> 0 only), then with u = (w, psi),
 * s = (M, Q): s_L = X (u_R - T11 u_L), X = T12^-1, s_R = T21 u_L + T22 s_L, and the end forces
 * (Q, M) = -P s_L, P s_R. -1 at a clamped-clamped natural frequency (T12 singular). */
static int span_q(const qr A[16], const qr sigma[2], qr L, qr D[16])
{
    qr C1, S1, C2, S2, c2, t2;
    cs_q(sigma[0], L, &C1, &S1);
    cs_q(sigma[1], L, &C2, &S2);
    const qr ds = sigma[0] - sigma[1];
    if (fabsq(ds) > 1e-16 * (fabsq(sigma[0]) + fabsq(sigma[1]))) {
        c2 = (C1 - C2) / ds;
        t2 = (S1 - S2) / ds;
    } else {
        c2 = L * S1 / 2;
        t2 = sigma[0] != 0 ? (L * C1 - S1) / (2 * sigma[0]) : L * L * L / 6;
    }
    const qr coef[4] = {C1 - c2 * sigma[0], S1 - t2 * sigma[0], c2, t2};
    qr P[16], T[16] = {0}, Q[16];
    for (int i = 0; i < 16; i++)
        P[i] = (i % 5 == 0); /* A^0 */
    for (int k = 0; k < 4; k++) {
        for (int i = 0; i < 16; i++)
            T[i] += coef[k] * P[i];
        mul4(P, A, Q);
        memcpy(P, Q, sizeof Q);
    }
    /* the 2x2 blocks of T: u_R = T11 u_L + T12 s_L, s_R = T21 u_L + T22 s_L */
    qr blk[2][2][4];
    for (int bi = 0; bi < 2; bi++)
        for (int bj = 0; bj < 2; bj++)
            for (int r = 0; r < 2; r++)
                for (int c = 0; c < 2; c++)
                    blk[bi][bj][2 * r + c] = T[4 * (2 * bi + r) + 2 * bj + c];
    const qr *T12 = blk[0][1];
    const qr det = T12[0] * T12[3] - T12[1] * T12[2];
    if (det == 0)
        return -1;
    const qr X[4] = {T12[3] / det, -T12[1] / det, -T12[2] / det, T12[0] / det};
    /* the end forces per unit end displacements, G[end][from]: rows (M, Q) before P */
    qr G[2][2][4];
    for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++) {
            qr xt = 0, t2x = 0, t2xt = 0;
            for (int k = 0; k < 2; k++) {
                xt += X[2 * r + k] * blk[0][0][2 * k + c];
                t2x += blk[1][1][2 * r + k] * X[2 * k + c];
            }
            for (int k = 0; k < 2; k++)
                for (int m = 0; m < 2; m++)
                    t2xt += blk[1][1][2 * r + k] * X[2 * k + m] * blk[0][0][2 * m + c];
            G[0][0][2 * r + c] = xt;
            G[0][1][2 * r + c] = -X[2 * r + c];
            G[1][0][2 * r + c] = blk[1][0][2 * r + c] - t2xt;
            G[1][1][2 * r + c] = t2x;
        }
    for (int e = 0; e < 2; e++)
        for (int g = 0; g < 2; g++)
            for (int r = 0; r < 2; r++)
                for (int c = 0; c < 2; c++)
                    D[4 * (2 * e + r) + 2 * g + c] = G[e][g][2 * (1 - r) + c];
    return 0;
}

/* The undamped support body on its fasteners' w, K[2 * i + j] (model_internal.h's closed
 * forms): kp delta_ij - kp^2 / Kzz in heave only, kp delta_ij - kp^2 (Ktt - Kzt (a_i + a_j) +
 * Kzz a_i a_j) / (Kzz Ktt - Kzt^2) with pitch. -1 at an anti-resonance of the sleeper. */
static int body_q(const fq_body *b, qr omega, qr K[4])
{
    const ft_support *s = &b->src->support;
    const qr kp = s->pad.stiffness, w2 = omega * omega;
    K[0] = K[3] = kp;
    K[1] = K[2] = 0;
    if (!s->has_ballast)
        return 0;
    const qr kb = s->hanging ? 0 : (qr)s->ballast.stiffness;
    const qr ms = s->has_sleeper ? (qr)s->sleeper_mass : 0;
    const qr Kzz = kb + b->n_f * kp - w2 * ms;
    qr Kzt = 0, Ktt = 1, den = Kzz;
    if (b->pitch) {
        const qr kt = s->hanging ? 0 : (qr)s->ballast_pitch.stiffness;
        const qr J = s->has_sleeper ? (qr)s->sleeper_pitch_inertia : 0;
        Kzt = kp * ((qr)b->arm[0] + (qr)b->arm[1]);
        Ktt = kt + kp * ((qr)b->arm[0] * b->arm[0] + (qr)b->arm[1] * b->arm[1]) - w2 * J;
        den = Kzz * Ktt - Kzt * Kzt;
    }
    if (den == 0)
        return -1;
    for (int i = 0; i < b->n_f; i++)
        for (int j = 0; j < b->n_f; j++) {
            const qr ai = b->pitch ? (qr)b->arm[i] : 0, aj = b->pitch ? (qr)b->arm[j] : 0;
            K[2 * i + j] -= kp * kp * (Ktt - Kzt * (ai + aj) + Kzz * ai * aj) / den;
        }
    return 0;
}

/* The assembled system: K_II (n x n, row-major), K_IB (n x 4), K_BB (4 x 4). */
typedef struct qsys {
    size_t n;
    qr Kii[DENSE_MAX * DENSE_MAX], Kib[DENSE_MAX * 4], Kbb[16];
} qsys;

static void add_q(qsys *q, long dr, long dc, qr v)
{
    if (dr == -1 || dc == -1)
        return; /* constrained */
    if (dr >= 0 && dc >= 0)
        q->Kii[(size_t)dr * q->n + (size_t)dc] += v;
    else if (dr >= 0 && dc < 0)
        q->Kib[(size_t)dr * 4 + (size_t)(-10 - dc)] += v;
    else if (dr < 0 && dc < 0)
        q->Kbb[4 * (-10 - dr) + (-10 - dc)] += v;
}

static int assemble_q(const ft_floquet *fq, qr omega, qsys *q)
{
    qr A[16], sigma[2], D[16];
    if (beam_q(fq, omega, A, sigma) != 0)
        return -1;
    memset(q, 0, sizeof *q);
    q->n = fq->n_int;
    for (size_t i = 0; i + 1 < fq->n_nodes; i++) {
        if (span_q(A, sigma, (qr)fq->len[fq->span_len[i]], D) != 0)
            return -1;
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                add_q(q, fq->dof[2 * i + (size_t)r], fq->dof[2 * i + (size_t)c], D[4 * r + c]);
    }
    for (size_t i = 0; i < fq->n_body; i++) {
        const fq_body *b = &fq->body[i];
        qr K[4];
        if (b->src->support.kind == FT_SUPPORT_RIGID)
            continue;
        if (body_q(b, omega, K) != 0)
            return -1;
        for (int r = 0; r < b->n_f; r++)
            for (int c = 0; c < b->n_f; c++)
                add_q(q, fq->dof[2 * b->node[r]], fq->dof[2 * b->node[c]], K[2 * r + c]);
    }
    return 0;
}

/* S = K_BB - K_BI K_II^-1 K_IB (K_BI = K_IB^T) by Gaussian elimination with partial pivoting
 * on [K_II | K_IB] (a copy: K_BI needs the rows unpermuted), symmetrised as the double path
 * does; -1 if K_II is singular. */
static int condense_q(qsys *q, qr S[16])
{
    const size_t n = q->n;
    qr W[DENSE_MAX * 4], X[DENSE_MAX * 4];
    memcpy(W, q->Kib, n * 4 * sizeof *W);
    for (size_t k = 0; k < n; k++) {
        size_t p = k;
        for (size_t i = k + 1; i < n; i++)
            if (fabsq(q->Kii[i * n + k]) > fabsq(q->Kii[p * n + k]))
                p = i;
        if (q->Kii[p * n + k] == 0)
            return -1;
        for (size_t j = 0; p != k && j < n + 4; j++) {
            qr *u = j < n ? &q->Kii[k * n + j] : &W[k * 4 + j - n];
            qr *v = j < n ? &q->Kii[p * n + j] : &W[p * 4 + j - n];
            const qr t = *u;
            *u = *v;
            *v = t;
        }
        for (size_t i = k + 1; i < n; i++) {
            const qr m = q->Kii[i * n + k] / q->Kii[k * n + k];
            for (size_t j = k; j < n; j++)
                q->Kii[i * n + j] -= m * q->Kii[k * n + j];
            for (size_t j = 0; j < 4; j++)
                W[i * 4 + j] -= m * W[k * 4 + j];
        }
    }
    for (size_t i = n; i-- > 0;)
        for (size_t j = 0; j < 4; j++) {
            qr acc = W[i * 4 + j];
            for (size_t k = i + 1; k < n; k++)
                acc -= q->Kii[i * n + k] * X[k * 4 + j];
            X[i * 4 + j] = acc / q->Kii[i * n + i];
        }
    for (size_t r = 0; r < 4; r++)
        for (size_t c = 0; c < 4; c++) {
            qr acc = q->Kbb[4 * r + c];
            for (size_t k = 0; k < n; k++)
                acc -= q->Kib[k * 4 + r] * X[k * 4 + c];
            S[4 * r + c] = acc;
        }
    for (int r = 0; r < 4; r++)
        for (int c = r + 1; c < 4; c++)
            S[4 * r + c] = S[4 * c + r] = (S[4 * r + c] + S[4 * c + r]) / 2;
    return 0;
}

/* dhat, zstar, the roots and real_pair of the undamped quadratic of S (B = S_LR scaled by
 * 2^be exactly, C = S_LL + S_RR), all in binary128. -1 if degenerate. */
static int pair_of_S(const qr S[16], qr bs, double *dhat, double *zstar, double complex z[2],
                     int *real_pair)
{
    /* det(lambda B + C + B^T / lambda) = qa z^2 + qb z + qc, B = S_LR, C = S_LL + S_RR */
    const qr b11 = S[2] * bs, b12 = S[3] * bs, b21 = S[6] * bs, b22 = S[7] * bs;
    const qr c11 = S[0] + S[10], c12 = S[1] + S[11], c22 = S[5] + S[15];
    const qr qa = b11 * b22 - b12 * b21;
    const qr qb = b11 * c22 + c11 * b22 - c12 * (b12 + b21);
    const qr qc = c11 * c22 - c12 * c12 - (b12 - b21) * (b12 - b21);
    const qr disc = qb * qb - 4 * qa * qc;
    if (qa == 0 || !isfinite((double)disc))
        return -1;
    /* dhat = Re (z1 - z2)^2 / (4 + |z1|^2 + |z2|^2) with (z1 - z2)^2 = disc / qa^2 and
     * |z1|^2 + |z2|^2 = (qb^2 + |disc|) / (2 qa^2), real roots or a conjugate pair alike */
    *dhat = (double)(disc / (4 * qa * qa + (qb * qb + fabsq(disc)) / 2));
    *zstar = (double)(-qb / (2 * qa));
    *real_pair = disc >= 0;
    if (disc >= 0) {
        const qr r = qb >= 0 ? sqrtq(disc) : -sqrtq(disc), h = -(qb + r) / 2;
        if (h == 0)
            return -1;
        z[0] = (double)(qc / h);
        z[1] = (double)(h / qa);
    } else {
        const double re = (double)(-qb / (2 * qa)), im = (double)(sqrtq(-disc) / (2 * fabsq(qa)));
        z[0] = CMPLX(re, im);
        z[1] = CMPLX(re, -im);
    }
    return 0;
}

/* The fallback of a banded interior system (n_int > DENSE_MAX: a supercell of several
 * supports, too large for the dense binary128 LU): the double S of the regular undamped
 * condensation (ft__floquet_condense, banded LU), its real parts (the undamped S is real
 * but for round-off) taken exactly into binary128, and the quadratic, its discriminant and
 * dhat formed there. The double round-off of dhat comes from forming the quadratic from S in
 * doubles (cancellation in c11 c22 - c12^2 and in qb^2 - 4 qa qc), not from S: a round-off
 * dS of S is the S of a slightly different cell, whose dip moves by ~dS in f and whose depth
 * -C w^2 by ~2 C w dS only (measured, docs/theory-bands.md: dhat to ~1e-20 here against
 * ~1e-13 in doubles). A long cell's S_LR = Bm 2^Be is taken with its exact scale (binary128
 * reaches 2^+-16382; declined beyond |Be| > 4000, where det(S_LR) ~ 2^(2 Be) would leave
 * its range: the waves there are far from meeting inside (-2, 2)). Where ft__floquet_bloch
 * takes det(S_LR) of a long chain from its coupling determinants instead (the strongly
 * evanescent wave, whose det(S_LR) is below the round-off of S), the determinant of the
 * double S_LR is meaningless: declined unless the two agree to 1e-6 (they do where a pair
 * meets inside (-2, 2), both roots of order one). One wave (a rigid support): declined. */
static int pair_from_double_S(ft_floquet *fq, double omega, double *dhat, double *zstar,
                              double complex z[2], int *real_pair)
{
    /* the solve's own S where its last condensation was undamped at this very omega (the
     * band finder's: it solves, then asks here at the same omega); else condensed again */
    if (!(fq->s_omega == omega && fq->s_undamped) && ft__floquet_condense(fq, omega, 1) != FT_OK)
        return -1;
    const long be = fq->Be;
    if (be < -4000 || be > 4000)
        return -1;
    qr S[16], bs = 1;
    for (int i = 0; i < 16; i++)
        S[i] = creal(fq->S[i]);
    if (be != 0) {
        for (int r = 0; r < 2; r++)
            for (int c = 0; c < 2; c++)
                S[4 * r + c + 2] = creal(fq->Bm[2 * r + c]);
        for (long k = 0; k < -be; k++)
            bs /= 2;
        for (long k = 0; k < be; k++)
            bs *= 2;
    }
    if (fq->chain && fq->long_cell && fq->n_int > 0) {
        int ok;
        const double complex loga = ft__floquet_chain_log_det(fq, &ok);
        const qr det = (S[2] * S[7] - S[3] * S[6]) * bs * bs;
        if (!ok || det == 0 || fabs(log(fabs((double)(det / expq((qr)creal(loga)))))) > 1e-6)
            return -1;
    }
    return pair_of_S(S, bs, dhat, zstar, z, real_pair) == 0 ? 1 : -1;
}

int ft__floquet_pair_quad(ft_floquet *fq, double omega, double *dhat, double *zstar,
                          double complex z[2], int *real_pair)
{
    if (fq->n_waves != 2)
        return -1;
    if (fq->n_int > DENSE_MAX)
        return pair_from_double_S(fq, omega, dhat, zstar, z, real_pair);
    qsys q;
    qr S[16];
    if (assemble_q(fq, omega, &q) != 0 || condense_q(&q, S) != 0)
        return -1;
    return pair_of_S(S, 1, dhat, zstar, z, real_pair);
}
