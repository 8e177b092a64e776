/* Exact span solutions of the rail: see span.h and docs/theory-bands.md. */
#include "floquet/span.h"

#include <math.h>

#include "model/model_internal.h"
#include "util/linalg.h"

static double complex spring_k(const ft_spring *s, double omega, int undamped)
{
    if (undamped)
        return s->stiffness;
    return s->stiffness * (1.0 + I * s->loss_factor) + I * omega * s->damping;
}

void ft__beam_plan(ft__beam_const *bc, const ft_rail *rail, const ft_spring *foundation)
{
    ft__rail_props rp;
    ft__rail_props_get(rail, &rp);
    bc->rail = rail;
    bc->foundation = foundation;
    bc->rhoI = rail->beam != FT_BEAM_EULER_BERNOULLI ? rp.rhoI : 0.0;
    bc->rhoA = rp.rhoA;
    for (int u = 0; u < 2; u++) {
        const double eta = u ? 0.0 : rail->loss_factor;
        const double complex EI = rp.EI * (1.0 + I * eta);
        bc->b[u] = 1.0 / EI;
        bc->a[u] = 0.0;
        if (rail->beam == FT_BEAM_TIMOSHENKO) {
            const double complex kGA = rp.kGA * (1.0 + I * eta);
            bc->a[u] = 1.0 / kGA;
        }
    }
}

void ft__beam_eval(ft__beam *beam, const ft__beam_const *bc, double omega, int undamped)
{
    const int u = undamped ? 1 : 0;
    const double w2 = omega * omega;
    beam->b = bc->b[u];
    beam->a = bc->a[u];
    beam->c = 0.0;
    if (bc->rail->beam != FT_BEAM_EULER_BERNOULLI)
        beam->c = bc->rhoI * w2; /* rho I omega^2 */
    beam->d = bc->rhoA * w2;
    if (bc->foundation)
        beam->d -= spring_k(bc->foundation, omega, undamped);

    /* Characteristic polynomial of A: s^4 + p s^2 + q with p = a d + b c, q = det A =
     * b d (a c - 1). Solve sigma^2 + p sigma + q = 0 without cancellation. */
    const double complex p = beam->a * beam->d + beam->b * beam->c;
    const double complex q = beam->b * beam->d * (beam->a * beam->c - 1.0);
    double complex r = csqrt(p * p - 4.0 * q);
    if (creal(conj(p) * r) < 0.0)
        r = -r;
    const double complex big = -(p + r) / 2.0;
    beam->sigma[0] = big;
    beam->sigma[1] = (big != 0.0) ? q / big : 0.0;
}

void ft__beam_at(ft__beam *beam, const ft_rail *rail, const ft_spring *foundation,
                 double omega, int undamped)
{
    ft__beam_const bc;
    ft__beam_plan(&bc, rail, foundation);
    ft__beam_eval(beam, &bc, omega, undamped);
}

double ft__beam_max_rate(const ft__beam *beam)
{
    const double r0 = sqrt(cabs(beam->sigma[0]));
    const double r1 = sqrt(cabs(beam->sigma[1]));
    return r0 > r1 ? r0 : r1;
}

/* cosh and sinh of a complex argument from one exp and one sincos (the library's ccosh and
 * csinh would each evaluate both); sinh of a small real part via expm1 keeps full accuracy. */
static void cosh_sinh(double complex z, double complex *ch, double complex *sh)
{
    const double x = creal(z), y = cimag(z);
    const double em = expm1(x);
    const double ex = em + 1.0;
    const double shx = em * (em + 2.0) / (2.0 * ex);
    const double chx = 0.5 * (ex + 1.0 / ex);
    const double cy = cos(y), sy = sin(y);
    *ch = CMPLX(chx * cy, shx * sy);
    *sh = CMPLX(shx * cy, chx * sy);
}

/* C(s) = cosh(sqrt(s) L) and S(s) = sinh(sqrt(s) L)/sqrt(s); series near s = 0 where the
 * quotient would lose digits (|s L^2| < 1e-4: the truncation error is below 1e-16). */
static void cs_functions(double complex s, double L, double complex *C, double complex *S)
{
    const double complex x = s * L * L;
    if (fabs(creal(x)) + fabs(cimag(x)) < 1e-4) {
        *C = 1.0 + x / 2.0 + x * x / 24.0 + x * x * x / 720.0;
        *S = L * (1.0 + x / 6.0 + x * x / 120.0 + x * x * x / 5040.0);
        return;
    }
    const double complex r = csqrt(s);
    double complex sh;
    cosh_sinh(r * L, C, &sh);
    *S = sh / r;
}

void ft__span_transfer(const ft__beam *beam, double L, double complex T[16])
{
    const double complex s1 = beam->sigma[0], s2 = beam->sigma[1];
    double complex C1, S1, C2, S2;
    cs_functions(s1, L, &C1, &S1);
    cs_functions(s2, L, &C2, &S2);

    /* Sylvester interpolation of C and S at the two roots. When the roots (nearly) coincide
     * the divided difference becomes the derivative; that happens only at omega -> 0. */
    double complex c2, t2;
    const double complex ds = s1 - s2;
    const double m1 = fabs(creal(s1)) + fabs(cimag(s1)), m2 = fabs(creal(s2)) + fabs(cimag(s2));
    if (fabs(creal(ds)) + fabs(cimag(ds)) > 1e-8 * (m1 + m2) && ds != 0.0) {
        c2 = (C1 - C2) / ds;
        t2 = (S1 - S2) / ds;
    } else {
        /* d/ds cosh(sqrt(s)L) = L S(s)/2; d/ds S(s) = (L C(s) - S(s)) / (2 s) */
        c2 = L * S1 / 2.0;
        t2 = (s1 != 0.0) ? (L * C1 - S1) / (2.0 * s1) : L * L * L / 6.0; /* S = L + s L^3/6 + ... */
    }
    const double complex c0 = C1 - c2 * s1;
    const double complex t0 = S1 - t2 * s1;

    /* T = c0 I + t0 A + c2 A^2 + t2 A^3 with A, A^2 and A^3 written out:
     * A   = [0 1 0 a; 0 0 b 0; 0 -c 0 -1; -d 0 0 0]
     * A^2 = [-ad 0 b 0; 0 -bc 0 -b; d 0 -bc 0; 0 -d 0 -ad]
     * A^3 = [0 -(ad+bc) 0 -(a^2 d+b); bd 0 -b^2 c 0; 0 d+bc^2 0 ad+bc; ad^2 0 -bd 0] */
    const double complex a = beam->a, b = beam->b, c = beam->c, d = beam->d;
    const double complex ad = a * d, bc = b * c;
    T[0] = c0 - c2 * ad;
    T[1] = t0 - t2 * (ad + bc);
    T[2] = c2 * b;
    T[3] = t0 * a - t2 * (a * ad + b);
    T[4] = t2 * b * d;
    T[5] = c0 - c2 * bc;
    T[6] = t0 * b - t2 * b * bc;
    T[7] = -c2 * b;
    T[8] = c2 * d;
    T[9] = -t0 * c + t2 * (d + bc * c);
    T[10] = c0 - c2 * bc;
    T[11] = -t0 + t2 * (ad + bc);
    T[12] = -t0 * d + t2 * ad * d;
    T[13] = -c2 * d;
    T[14] = -t2 * b * d;
    T[15] = c0 - c2 * ad;
}

int ft__inv2(const double complex M[4], double complex R[4])
{
    const double complex det = M[0] * M[3] - M[1] * M[2];
    if (det == 0.0 || !isfinite(creal(det)) || !isfinite(cimag(det)))
        return -1;
    R[0] = M[3] / det;
    R[1] = -M[1] / det;
    R[2] = -M[2] / det;
    R[3] = M[0] / det;
    return 0;
}

static void mul2(const double complex X[4], const double complex Y[4], double complex Z[4])
{
    Z[0] = X[0] * Y[0] + X[1] * Y[2];
    Z[1] = X[0] * Y[1] + X[1] * Y[3];
    Z[2] = X[2] * Y[0] + X[3] * Y[2];
    Z[3] = X[2] * Y[1] + X[3] * Y[3];
}

/* The pole indicator of ft__span_stiffness, |det T12| / (|T12_11 T12_22| + |T12_12 T12_21|);
 * with floor < INFINITY, min(indicator, floor), the three moduli (hypot) taken only where a
 * bound does not already show the indicator above floor: |z| lies between |re| + |im| and
 * that over sqrt 2, so (|re| + |im|)(det) > 1.5 floor ((|re| + |im|)(T12_11 T12_22) +
 * (|re| + |im|)(T12_12 T12_21)) puts it above floor by a margin (1.5 / sqrt 2 = 1.06) far
 * beyond the round-off of either side. */
static double pole_indicator(const double complex T12[4], double floor)
{
    const double complex p0 = T12[0] * T12[3], p1 = T12[1] * T12[2];
    if (floor < INFINITY) {
        const double m = ft__mag1(p0) + ft__mag1(p1), md = ft__mag1(p0 - p1);
        if (md > 1.5 * floor * m && m < INFINITY)
            return floor;
    }
    const double terms = cabs(p0) + cabs(p1);
    const double c = terms > 0.0 ? cabs(p0 - p1) / terms : 0.0;
    return floor < INFINITY ? fmin(c, floor) : c;
}

int ft__span_stiffness(const ft__beam *beam, double L, double complex D[16], double *cond,
                       double floor)
{
    double complex T[16];
    ft__span_transfer(beam, L, T);
    /* Blocks of T for u = (w, psi) and s = (M, Q): u_R = T11 u_L + T12 s_L,
     * s_R = T21 u_L + T22 s_L. */
    const double complex T11[4] = {T[0], T[1], T[4], T[5]};
    const double complex T12[4] = {T[2], T[3], T[6], T[7]};
    const double complex T21[4] = {T[8], T[9], T[12], T[13]};
    const double complex T22[4] = {T[10], T[11], T[14], T[15]};
    double complex X[4];
    if (cond)
        *cond = pole_indicator(T12, floor);
    if (ft__inv2(T12, X) != 0)
        return -1;
    /* s_L = X (u_R - T11 u_L); s_R = (T21 - T22 X T11) u_L + T22 X u_R. The end forces
     * conjugate to (w, psi) are (Q, M): f_L = -P s_L, f_R = P s_R, P swapping the two
     * components (virtual work [Q dw + M dpsi] from 0 to L). */
    double complex XT11[4], T22X[4], T22XT11[4];
    mul2(X, T11, XT11);
    mul2(T22, X, T22X);
    mul2(T22X, T11, T22XT11);
    const double complex LL[4] = {XT11[0], XT11[1], XT11[2], XT11[3]};
    const double complex LR[4] = {-X[0], -X[1], -X[2], -X[3]};
    const double complex RL[4] = {T21[0] - T22XT11[0], T21[1] - T22XT11[1],
                                  T21[2] - T22XT11[2], T21[3] - T22XT11[3]};
    const double complex RR[4] = {T22X[0], T22X[1], T22X[2], T22X[3]};
    /* Apply P (swap rows 0 and 1 of each 2x2 block) and place the blocks. */
    const double complex *blk[2][2] = {{LL, LR}, {RL, RR}};
    for (int bi = 0; bi < 2; bi++)
        for (int bj = 0; bj < 2; bj++)
            for (int r = 0; r < 2; r++)
                for (int c = 0; c < 2; c++)
                    D[4 * (2 * bi + r) + 2 * bj + c] = blk[bi][bj][2 * (1 - r) + c];
    return ft__any_nonfinite(D, 16) ? -1 : 0;
}

int ft__sym2_neg(double p, double q, double r)
{
    const double det = p * r - q * q;
    if (det < 0.0)
        return 1;
    if (det > 0.0)
        return p < 0.0 ? 2 : 0; /* p and r have the same sign */
    return (p + r < 0.0) ? 1 : 0; /* singular: one eigenvalue p + r, the other 0 (not negative) */
}

/* A lower bound of omega^2 of the fundamental of a span l clamped at both ends, from its
 * Rayleigh quotient U / T with U = int (EI psi'^2 + kGA gamma^2 [+ k_f w^2]), T = int (m w^2 +
 * rhoI psi^2), gamma = w' - psi: with w and psi zero at both ends, int f^2 <= (l/pi)^2 int f'^2
 * (Wirtinger) and int w'^2 <= 2 int gamma^2 + 2 int psi^2 give T <= A int gamma^2 + B int psi'^2,
 * A = 2 m (l/pi)^2, B = 2 m (l/pi)^4 + rhoI (l/pi)^2, so omega^2 >= min(kGA / A, EI / B). Rigid
 * in shear (gamma = 0, psi = w'): T <= (m (l/pi)^4 + rhoI (l/pi)^2) int psi'^2. A foundation
 * only adds to U. */
static double clamped_bound(const ft__rail_props *rp, double l)
{
    const double p = l / M_PI, p2 = p * p;
    if (rp->kGA > 0.0)
        return fmin(rp->kGA / (2.0 * rp->rhoA * p2), rp->EI / (2.0 * rp->rhoA * p2 * p2
                                                              + rp->rhoI * p2));
    return rp->EI / (rp->rhoA * p2 * p2 + rp->rhoI * p2);
}

int ft__span_clamped_count(const ft__beam *beam, const ft__rail_props *rp, double L,
                           double omega, long *count)
{
    int depth = 0;
    const double w2 = omega * omega;
    while (depth < 60 && !(clamped_bound(rp, ldexp(L, -depth)) > w2))
        depth++;
    long J = 0;
    for (int k = depth - 1; k >= 0; k--) {
        double complex D[16];
        if (ft__span_stiffness(beam, ldexp(L, -(k + 1)), D, NULL, INFINITY) != 0)
            return -1;
        J = 2 * J + ft__sym2_neg(creal(D[10] + D[0]), creal(D[11] + D[1]), creal(D[15] + D[5]));
    }
    *count = J;
    return 0;
}
