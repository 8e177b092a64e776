/* tests/reference — independent reference implementations; see refmath.h.
 *
 * Written for this suite from the beam equations; no code of the library is used. */
#include "refmath.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

/* ---- 4x4 matrices ---------------------------------------------------------------------- */

void ref_m4_identity(ref_m4 *m)
{
    memset(m, 0, sizeof *m);
    for (int i = 0; i < 4; i++)
        m->a[i][i] = 1.0;
}

void ref_m4_mul(ref_m4 *c, const ref_m4 *a, const ref_m4 *b)
{
    ref_m4 r;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            cplx s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a->a[i][k] * b->a[k][j];
            r.a[i][j] = s;
        }
    *c = r;
}

double ref_m4_norm1(const ref_m4 *m)
{
    double best = 0.0;
    for (int j = 0; j < 4; j++) {
        double s = 0.0;
        for (int i = 0; i < 4; i++)
            s += cabs(m->a[i][j]);
        if (s > best)
            best = s;
    }
    return best;
}

void ref_m4_expm(ref_m4 *e, const ref_m4 *a)
{
    double nrm = ref_m4_norm1(a);
    int s = 0;
    while (nrm > 0.25 && s < 1000) {
        nrm *= 0.5;
        s++;
    }
    double scale = ldexp(1.0, -s);
    ref_m4 b, term, sum;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            b.a[i][j] = a->a[i][j] * scale;
    ref_m4_identity(&sum);
    ref_m4_identity(&term);
    /* ||B|| <= 1/4: the k-th term is below 4^-k / k!, < 1e-30 at k = 22. */
    for (int k = 1; k <= 22; k++) {
        ref_m4_mul(&term, &term, &b);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                term.a[i][j] /= (double)k;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                sum.a[i][j] += term.a[i][j];
    }
    for (int k = 0; k < s; k++)
        ref_m4_mul(&sum, &sum, &sum);
    *e = sum;
}

cplx ref_m4_det(const ref_m4 *m)
{
    /* Laplace expansion by 2x2 minors of the first two rows. */
    cplx det = 0.0;
    static const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (int p = 0; p < 6; p++) {
        int c0 = pairs[p][0], c1 = pairs[p][1];
        int d0 = -1, d1 = -1;
        for (int c = 0; c < 4; c++)
            if (c != c0 && c != c1) {
                if (d0 < 0)
                    d0 = c;
                else
                    d1 = c;
            }
        cplx top = m->a[0][c0] * m->a[1][c1] - m->a[0][c1] * m->a[1][c0];
        cplx bot = m->a[2][d0] * m->a[3][d1] - m->a[2][d1] * m->a[3][d0];
        /* sign of the permutation (c0 c1 d0 d1) */
        int perm[4] = {c0, c1, d0, d1};
        int inv = 0;
        for (int i = 0; i < 4; i++)
            for (int j = i + 1; j < 4; j++)
                if (perm[i] > perm[j])
                    inv++;
        det += (inv % 2 ? -1.0 : 1.0) * top * bot;
    }
    return det;
}

int ref_m4_eig(const ref_m4 *m, cplx ev[4])
{
    lapack_complex_double a[16], w[4], dummy[1];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            a[4 * i + j] = m->a[i][j];
    lapack_int info = LAPACKE_zgeev(LAPACK_ROW_MAJOR, 'N', 'N', 4, a, 4, w, dummy, 1, dummy, 1);
    for (int i = 0; i < 4; i++)
        ev[i] = w[i];
    return info == 0 ? 0 : -1;
}

/* ---- beam ------------------------------------------------------------------------------ */

ref_beam ref_uic60(ref_theory theory)
{
    ref_beam b = {theory, 2.1e11, 3.055e-5, 60.0, 7.69e-3, 8.1e10, 0.4, 0.02};
    return b;
}

void ref_beam_props(const ref_beam *b, int undamped, cplx *EI, cplx *kGA, double *rhoA,
                    double *rhoI)
{
    double eta = undamped ? 0.0 : b->eta;
    cplx f = CMPLX(1.0, eta);
    if (EI)
        *EI = b->E * b->Iy * f;
    if (kGA)
        *kGA = b->kappa * b->G * b->A * f;
    if (rhoA)
        *rhoA = b->mass;
    if (rhoI)
        *rhoI = b->mass / b->A * b->Iy; /* rho = mass / A */
}

void ref_tm_init(ref_tm *tm, const ref_beam *b, int undamped, double omega, double length_scale,
                 cplx foundation)
{
    tm->beam = b;
    tm->undamped = undamped;
    tm->omega = omega;
    tm->foundation = foundation;
    double k = pow(b->mass * omega * omega / (b->E * b->Iy), 0.25);
    tm->s = k + 1.0 / length_scale;
}

void ref_tm_generator(const ref_tm *tm, ref_m4 *A)
{
    const ref_beam *b = tm->beam;
    cplx EI, kGA;
    double rhoA, rhoI;
    ref_beam_props(b, tm->undamped, &EI, &kGA, &rhoA, &rhoI);
    double EI0 = b->E * b->Iy, s = tm->s, w2 = tm->omega * tm->omega;
    memset(A, 0, sizeof *A);
    A->a[0][1] = s;
    if (b->theory == REF_TIMOSHENKO)
        A->a[0][3] = EI0 * s * s * s / kGA;
    A->a[1][2] = s * EI0 / EI;
    if (b->theory != REF_EB)
        A->a[2][1] = -rhoI * w2 / (EI0 * s);
    A->a[2][3] = -s;
    A->a[3][0] = -(rhoA * w2 - tm->foundation) / (EI0 * s * s * s);
}

void ref_tm_span(const ref_tm *tm, double L, ref_m4 *T)
{
    ref_m4 A;
    ref_tm_generator(tm, &A);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            A.a[i][j] *= L;
    ref_m4_expm(T, &A);
}

void ref_tm_support(const ref_tm *tm, cplx K, ref_m4 *S)
{
    double EI0 = tm->beam->E * tm->beam->Iy, s = tm->s;
    ref_m4_identity(S);
    S->a[3][0] = K / (EI0 * s * s * s);
}

void ref_tm_cell(const ref_tm *tm, double period, size_t n, const double *x, const cplx *K,
                 ref_m4 *T)
{
    ref_m4 E, S;
    double pos = 0.0;
    ref_m4_identity(T);
    for (size_t j = 0; j < n; j++) {
        if (x[j] > pos) {
            ref_tm_span(tm, x[j] - pos, &E);
            ref_m4_mul(T, &E, T);
        }
        ref_tm_support(tm, K[j], &S);
        ref_m4_mul(T, &S, T);
        pos = x[j];
    }
    ref_tm_span(tm, period - pos, &E);
    ref_m4_mul(T, &E, T);
}

/* out = {a, b}, or {b, a} where swap. */
static void store_pair(cplx a, cplx b, int swap, cplx out[2])
{
    out[0] = swap ? b : a;
    out[1] = swap ? a : b;
}

static double attenuation_of_z(cplx z)
{
    return fabs(creal(ref_mu_from_z(z)));
}

int ref_tm_z(const ref_m4 *T, cplx z[2], double *pair_res)
{
    cplx ev[4];
    if (ref_m4_eig(T, ev) != 0)
        return -1;
    static const int pairings[3][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}};
    int best = -1;
    double best_res = INFINITY, best_max = INFINITY;
    for (int p = 0; p < 3; p++) {
        const int *q = pairings[p];
        double r1 = cabs(ev[q[0]] * ev[q[1]] - 1.0), r2 = cabs(ev[q[2]] * ev[q[3]] - 1.0);
        if (r1 + r2 < best_res) {
            best_res = r1 + r2;
            best_max = fmax(r1, r2);
            best = p;
        }
    }
    const int *q = pairings[best];
    cplx za = ev[q[0]] + ev[q[1]], zb = ev[q[2]] + ev[q[3]];
    store_pair(za, zb, attenuation_of_z(zb) < attenuation_of_z(za), z);
    if (pair_res)
        *pair_res = best_max;
    return 0;
}

void ref_tm_z_charpoly(const ref_m4 *T, cplx z[2])
{
    cplx a = 0.0, b = 0.0;
    for (int i = 0; i < 4; i++)
        a += T->a[i][i];
    for (int i = 0; i < 4; i++)
        for (int j = i + 1; j < 4; j++)
            b += T->a[i][i] * T->a[j][j] - T->a[i][j] * T->a[j][i];
    cplx r[2];
    ref_quadratic(1.0, -a, b - 2.0, r);
    if (attenuation_of_z(r[1]) < attenuation_of_z(r[0])) {
        cplx t = r[0];
        r[0] = r[1];
        r[1] = t;
    }
    z[0] = r[0];
    z[1] = r[1];
}

static int inv2(cplx m[2][2], cplx r[2][2])
{
    cplx det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if (det == 0.0)
        return -1;
    r[0][0] = m[1][1] / det;
    r[0][1] = -m[0][1] / det;
    r[1][0] = -m[1][0] / det;
    r[1][1] = m[0][0] / det;
    return 0;
}

static void mul2(cplx a[2][2], cplx b[2][2], cplx c[2][2])
{
    cplx r[2][2];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
    memcpy(c, r, sizeof r);
}

int ref_tm_cut_stiffness(const ref_tm *tm, const ref_m4 *Ts, cplx D[16])
{
    double EI0 = tm->beam->E * tm->beam->Iy, s = tm->s;
    double dsc[4] = {1.0, 1.0 / s, 1.0 / (EI0 * s * s), 1.0 / (EI0 * s * s * s)};
    cplx T[4][4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            T[i][j] = Ts->a[i][j] * dsc[j] / dsc[i]; /* T = Dsc^-1 Ts Dsc */
    cplx T11[2][2], T12[2][2], T21[2][2], T22[2][2];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            T11[i][j] = T[i][j];
            T12[i][j] = T[i][j + 2];
            T21[i][j] = T[i + 2][j];
            T22[i][j] = T[i + 2][j + 2];
        }
    cplx T12i[2][2], X[2][2], Y[2][2];
    if (inv2(T12, T12i) != 0)
        return -1;
    /* s = (M, Q); the forces conjugate to (w, psi) are P s = (Q, M). */
    cplx DLL[2][2], DLR[2][2], DRL[2][2], DRR[2][2];
    mul2(T12i, T11, X);                          /* T12^-1 T11             */
    mul2(T22, X, Y);                             /* T22 T12^-1 T11         */
    cplx Z[2][2];
    mul2(T22, T12i, Z);                          /* T22 T12^-1             */
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            int pi = 1 - i; /* P swaps rows */
            DLL[i][j] = X[pi][j];
            DLR[i][j] = -T12i[pi][j];
            DRL[i][j] = T21[pi][j] - Y[pi][j];
            DRR[i][j] = Z[pi][j];
        }
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            D[4 * i + j] = DLL[i][j];
            D[4 * i + j + 2] = DLR[i][j];
            D[4 * (i + 2) + j] = DRL[i][j];
            D[4 * (i + 2) + j + 2] = DRR[i][j];
        }
    return 0;
}

/* ---- closed forms ---------------------------------------------------------------------- */

/* 2 (x^n/n! + x^(n+4)/(n+4)! + ...) from its first term x^n/n!, x4 = x^4: summed until a
 * term is below 1e-18 of the sum. */
static cplx twice_series(cplx x4, cplx term, int n)
{
    cplx sum = 0.0;
    for (; n < 80; n += 4) {
        sum += term;
        if (cabs(term) < 1e-18 * cabs(sum))
            break;
        term *= x4 / ((double)(n + 1) * (n + 2) * (n + 3) * (n + 4));
    }
    return 2.0 * sum;
}

/* sinh x - sin x = 2 (x^3/3! + x^7/7! + ...), accurate also for small |x|. */
static cplx sinh_minus_sin(cplx x)
{
    if (cabs(x) > 1.0)
        return csinh(x) - csin(x);
    const cplx x4 = x * x * x * x;
    return twice_series(x4, x * x * x / 6.0, 3);
}

/* cosh x + cos x - 2 = 2 (x^4/4! + x^8/8! + ...). */
static cplx cosh_plus_cos_minus_2(cplx x)
{
    if (cabs(x) > 1.0)
        return 2.0 * csinh(0.5 * x) * csinh(0.5 * x) - 2.0 * csin(0.5 * x) * csin(0.5 * x);
    const cplx x4 = x * x * x * x;
    return twice_series(x4, x4 / 24.0, 4);
}

cplx ref_mead_rigid_cosh(cplx EI, double m, double omega, double d)
{
    cplx k = cpow(m * omega * omega / EI, 0.25);
    cplx x = k * d;
    cplx num = csin(x) * ccosh(x) - csinh(x) * ccos(x);
    cplx den = -sinh_minus_sin(x);
    return num / den;
}

void ref_eb_elastic_u(cplx EI, double m, double omega, double d, cplx K, cplx u[2])
{
    cplx k = cpow(m * omega * omega / EI, 0.25);
    cplx x = k * d;
    cplx beta = 4.0 * EI * k * k * k / K;
    cplx sh2 = csinh(0.5 * x), sn2 = csin(0.5 * x);
    cplx a1 = 2.0 * sh2 * sh2;   /* cosh x - 1 */
    cplx a2 = -2.0 * sn2 * sn2;  /* cos x - 1  */
    cplx s1 = csinh(x), s2 = csin(x);
    /* beta (a1 - u)(a2 - u) = s1 (a2 - u) - s2 (a1 - u) */
    cplx qa = beta;
    cplx qb = -(beta * cosh_plus_cos_minus_2(x) - sinh_minus_sin(x));
    cplx qc = beta * a1 * a2 - s1 * a2 + s2 * a1;
    cplx r[2];
    ref_quadratic(qa, qb, qc, r);
    if (cabs(1.0 + r[1]) < cabs(1.0 + r[0])) {
        cplx t = r[0];
        r[0] = r[1];
        r[1] = t;
    }
    u[0] = r[0];
    u[1] = r[1];
}

cplx ref_wrap(cplx mu)
{
    double im = cimag(mu);
    while (im > REF_PI)
        im -= 2.0 * REF_PI;
    while (im <= -REF_PI)
        im += 2.0 * REF_PI;
    return CMPLX(creal(mu), im);
}

cplx ref_mu_from_u(cplx u)
{
    cplx c = 1.0 + u, mu;
    if (creal(c) >= 0.0) {
        mu = 2.0 * casinh(csqrt(0.5 * u));            /* cosh mu - 1 = 2 sinh^2(mu/2) */
    } else {
        cplx w = u + 2.0;                              /* c + 1                         */
        mu = REF_PI * REF_J + 2.0 * casinh(csqrt(-0.5 * w)); /* cosh(i pi + nu) = -cosh nu */
    }
    if (creal(mu) > 0.0)
        mu = -mu;
    return ref_wrap(mu);
}

cplx ref_mu_from_z(cplx z)
{
    return ref_mu_from_u(0.5 * z - 1.0);
}

static double clamped_f(double l)
{
    return cos(l) - 1.0 / cosh(l);
}

double ref_clamped_root(int n)
{
    double lo = n * REF_PI, hi = (n + 1) * REF_PI;
    double flo = clamped_f(lo);
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        double fm = clamped_f(mid);
        if (fm == 0.0)
            return mid;
        if ((fm < 0.0) == (flo < 0.0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    /* lo, hi adjacent doubles: return the one with the smaller residual */
    return fabs(clamped_f(lo)) <= fabs(clamped_f(hi)) ? lo : hi;
}

double ref_pp_omega(const ref_beam *b, double L, int n)
{
    double EI = b->E * b->Iy, rhoA = b->mass, rhoI = b->mass / b->A * b->Iy;
    double kGA = b->kappa * b->G * b->A;
    double k = n * REF_PI / L, k2 = k * k;
    switch (b->theory) {
    case REF_EB:
        return k2 * sqrt(EI / rhoA);
    case REF_RAYLEIGH:
        return sqrt(EI * k2 * k2 / (rhoA + rhoI * k2));
    case REF_TIMOSHENKO:
    default: {
        double qa = rhoA * rhoI;
        double qb = kGA * rhoI * k2 + rhoA * EI * k2 + rhoA * kGA;
        double qc = kGA * EI * k2 * k2;
        double x = 2.0 * qc / (qb + sqrt(qb * qb - 4.0 * qa * qc)); /* lower root, no cancel */
        return sqrt(x);
    }
    }
}

void ref_winkler_gamma(const ref_beam *b, int undamped, double omega, cplx c, cplx g[2])
{
    cplx EI, kGA;
    double rhoA, rhoI;
    ref_beam_props(b, undamped, &EI, &kGA, &rhoA, &rhoI);
    double w2 = omega * omega;
    cplx s = rhoA * w2 - c;
    cplx g2[2];
    if (b->theory == REF_EB) {
        cplx r = csqrt(s / EI);
        g2[0] = r;
        g2[1] = -r;
    } else if (b->theory == REF_RAYLEIGH) {
        ref_quadratic(EI, rhoI * w2, -s, g2);
    } else {
        ref_quadratic(kGA * EI, kGA * rhoI * w2 + s * EI, s * (rhoI * w2 - kGA), g2);
    }
    for (int j = 0; j < 2; j++) {
        cplx gj = csqrt(g2[j]);
        if (fabs(creal(gj)) <= 1e-14 * cabs(gj))
            gj = CMPLX(0.0, -fabs(cimag(gj))); /* propagating: e^{i(wt - kx)}, see header */
        else if (creal(gj) > 0.0)
            gj = -gj;
        g[j] = gj;
    }
    if (fabs(creal(g[1])) < fabs(creal(g[0]))) {
        cplx t = g[0];
        g[0] = g[1];
        g[1] = t;
    }
}

cplx ref_spring(double k, double eta, double c, double omega, int undamped)
{
    if (undamped)
        return k;
    return k * CMPLX(1.0, eta) + REF_J * omega * c;
}

cplx ref_chain(cplx kp, double Ms, cplx kb, double omega, int has_sleeper)
{
    if (!has_sleeper)
        return kp;
    cplx kbm = kb - omega * omega * Ms;
    return kp * kbm / (kp + kbm);
}

void ref_quadratic(cplx a, cplx b, cplx c, cplx r[2])
{
    cplx disc = csqrt(b * b - 4.0 * a * c);
    /* choose the sign that avoids cancellation in b + sign * disc */
    if (creal(conj(b) * disc) < 0.0)
        disc = -disc;
    cplx q = -0.5 * (b + disc);
    cplx r0, r1;
    if (q == 0.0) {
        r0 = r1 = 0.0;
    } else {
        r0 = c / q;
        r1 = (a == 0.0) ? INFINITY : q / a;
    }
    store_pair(r0, r1, cabs(r1) < cabs(r0), r);
}

/* ---- checks ---------------------------------------------------------------------------- */

double ref_relerr(cplx got, cplx want)
{
    return cabs(got - want) / cabs(want);
}

double ref_relerr_floor(cplx got, cplx want, double floor_)
{
    return cabs(got - want) / fmax(cabs(want), floor_);
}

double ref_mu_err(cplx got, cplx want, double floor_)
{
    cplx d = ref_wrap(got - want);
    return cabs(d) / fmax(cabs(want), floor_);
}

void ref_worst_init(ref_worst *w)
{
    w->err = 0.0;
    w->at = 0.0;
    w->wave = -1;
}

void ref_worst_add(ref_worst *w, double err, double at, int wave)
{
    if (!(err <= w->err)) { /* NaN always recorded */
        if (isnan(w->err))
            return;
        w->err = err;
        w->at = at;
        w->wave = wave;
    }
}
