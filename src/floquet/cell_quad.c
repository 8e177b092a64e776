/* The undamped Bloch quadratic of a one-rail cell formed in binary128 (GCC's __float128,
 * libquadmath) from the double cut stiffness S, for the band finder's shallow dips of the
 * discriminant (edges.c, refine_dip; docs/theory-bands.md, "Passing and stopping bands, band
 * edges").
 *
 * Why: where the two roots z of the quadratic meet inside (-2, 2) and become a complex pair
 * over a stopping band of relative width w, their scaled discriminant dips to about -C w^2
 * (C ~ 40 on the classic cell). In doubles dhat carries a round-off of about 1e-13, so bands
 * narrower than 3.6e-8 .. 2.7e-7 of f were lost under it; a band of 1e-9 needs dhat resolved to
 * ~1e-18 .. 1e-17. That round-off is not the condensation's: it comes from forming the
 * quadratic's coefficients and discriminant from S in doubles (cancellation in c11 c22 - c12^2
 * and in qb^2 - 4 qa qc, where the cut stiffness carries the evanescent wave's growth). A
 * round-off dS of S is the S of a slightly different cell, whose dip moves by ~dS in f and whose
 * depth -C w^2 by ~2 C w dS only; so the double S with the quadratic formed in binary128 gives
 * dhat to ~4e-23 .. 5e-21 (measured: the second differences of dhat over consecutive doubles of
 * omega, docs/theory-bands.md), four decades under the 1e-17 a band of 1e-9 needs. (A full
 * binary128 condensation, ~1e-29, served cells of up to 24 interior unknowns until the
 * measurement showed that the quadratic alone finds the same bands: docs/theory-bands.md.)
 *
 * What: the real parts of the S of the double solve's own undamped condensation at omega (the
 * undamped S is real but for round-off) taken exactly into binary128, and the quadratic, its
 * discriminant and dhat formed there. The ordinary sweep never calls it, so its results stay
 * bit-identical. */
#include <math.h>

#include "floquet/floquet_internal.h"

__extension__ typedef __float128 qr;

#if defined(__has_include) && __has_include(<quadmath.h>)
#include <quadmath.h>
#else
/* clang (the fuzz build) links GCC's libquadmath but does not see its header */
qr sqrtq(qr x);
qr fabsq(qr x);
qr expq(qr x);
#endif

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

/* The double S of the undamped condensation at omega (the solve's own, or made again), its
 * real parts taken exactly into binary128, and the quadratic of pair_of_S. A long cell's
 * S_LR = Bm 2^Be is taken with its exact scale (binary128 reaches 2^+-16382; declined beyond
 * |Be| > 4000, where det(S_LR) ~ 2^(2 Be) would leave its range: the waves there are far from
 * meeting inside (-2, 2)). Where ft__floquet_bloch
 * takes det(S_LR) of a long chain from its coupling determinants instead (the strongly
 * evanescent wave, whose det(S_LR) is below the round-off of S), the determinant of the
 * double S_LR is meaningless: declined unless the two agree to 1e-6 (they do where a pair
 * meets inside (-2, 2), both roots of order one). One wave (a rigid support): declined. */
int ft__floquet_pair_quad(ft_floquet *fq, double omega, double *dhat, double *zstar,
                          double complex z[2], int *real_pair)
{
    if (fq->n_waves != 2)
        return -1;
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
    return pair_of_S(S, bs, dhat, zstar, z, real_pair);
}

