/* Beam finite elements of the rail (docs/theory-time-domain.md, "Rail elements").
 *
 * One family covers the three beam theories. The shape functions are the homogeneous static
 * solutions of the Timoshenko beam: with xi = x / L and Q constant,
 *   w = c0 + c1 xi + c2 xi^2 + c3 xi^3,   L psi = c1 + 2 c2 xi + 3 c3 xi^2 + (phi / 2) c3,
 * phi = 12 EI / (kappa G A L^2), the shear strain gamma = w' - psi = -(phi / 2) c3 / L. The four
 * coefficients follow from the end values (w1, psi1, w2, psi2) in closed form:
 *   c3 = (2 w1 + L psi1 - 2 w2 + L psi2) / (1 + phi),   c0 = w1,
 *   c1 = L psi1 - (phi / 2) c3,   c2 = w2 - w1 - L psi1 + (phi / 2 - 1) c3.
 * phi = 0 gives the Hermite cubics (Euler-Bernoulli, Rayleigh). Because the interpolation solves
 * the static equations exactly (the interdependent-interpolation element), the stiffness is the
 * exact static stiffness and a point load applied through the shape functions gives exact nodal
 * displacements; the deflection under the load adds the clamped-clamped Green's function
 * (ft__td_bubble). The mass matrix is consistent: int rhoA Nw^T Nw + rhoI Npsi^T Npsi. */
#include "timedomain/td_internal.h"

#include <math.h>
#include <string.h>

#include "model/model_internal.h"

/* Gauss-Legendre points and weights on [0, 1]. */
static const double G4x[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                              0.9305681557970263};
static const double G4w[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                              0.1739274225687269};
static const double G5x[5] = {0.0469100770306680, 0.2307653449471585, 0.5,
                              0.7692346550528415, 0.9530899229693320};
static const double G5w[5] = {0.1184634425280945, 0.2393143352496832, 0.2844444444444444,
                              0.2393143352496832, 0.1184634425280945};

void ft__td_beam_of(const ft_rail *rail, td_beam *b)
{
    ft__rail_props rp;
    ft__rail_props_get(rail, &rp);
    b->EI = rp.EI;
    b->kGA = rp.kGA;
    b->rhoA = rp.rhoA;
    b->rhoI = rp.rhoI;
}

void ft__td_shape_init(td_shape *s, const td_beam *b, double L)
{
    s->L = L;
    s->phi = b->kGA > 0.0 ? 12.0 * b->EI / (b->kGA * L * L) : 0.0;
    const double phi = s->phi, d = 1.0 / (1.0 + phi);
    double *c = s->c;
    /* rows k = 0..3 (powers of xi), columns j = dofs */
    const double c3[4] = {2.0 * d, L * d, -2.0 * d, L * d};
    const double c0[4] = {1.0, 0.0, 0.0, 0.0};
    double c1[4], c2[4];
    for (int j = 0; j < 4; j++) {
        c1[j] = (j == 1 ? L : 0.0) - 0.5 * phi * c3[j];
        c2[j] = (j == 0 ? -1.0 : j == 1 ? -L : j == 2 ? 1.0 : 0.0) + (0.5 * phi - 1.0) * c3[j];
    }
    memcpy(c + 0, c0, sizeof c0);
    memcpy(c + 4, c1, sizeof c1);
    memcpy(c + 8, c2, sizeof c2);
    memcpy(c + 12, c3, sizeof c3);
}

void ft__td_shape_eval(const td_shape *s, double xi, double Nw[4], double Npsi[4])
{
    const double *c = s->c;
    const double x2 = xi * xi, x3 = x2 * xi;
    for (int j = 0; j < 4; j++) {
        Nw[j] = c[j] + c[4 + j] * xi + c[8 + j] * x2 + c[12 + j] * x3;
        if (Npsi)
            Npsi[j] = (c[4 + j] + 2.0 * c[8 + j] * xi + 3.0 * c[12 + j] * x2
                       + 0.5 * s->phi * c[12 + j]) / s->L;
    }
}

void ft__td_element_matrices(const td_shape *s, const td_beam *b, double K[16], double M[16])
{
    const double L = s->L, phi = s->phi;
    const double *c2 = s->c + 8, *c3 = s->c + 12;
    const double kb = b->EI / (L * L * L);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            K[4 * i + j] = kb * (4.0 * c2[i] * c2[j] + 6.0 * (c2[i] * c3[j] + c3[i] * c2[j])
                                 + (12.0 + 3.0 * phi) * c3[i] * c3[j]);
    memset(M, 0, 16 * sizeof *M);
    for (int g = 0; g < 4; g++) {
        double Nw[4], Np[4];
        ft__td_shape_eval(s, G4x[g], Nw, Np);
        const double wg = G4w[g] * L;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                M[4 * i + j] += wg * (b->rhoA * Nw[i] * Nw[j] + b->rhoI * Np[i] * Np[j]);
    }
}

void ft__td_element_winkler(const td_shape *s, double f0, double f1, double f2, double Kf[16])
{
    memset(Kf, 0, 16 * sizeof *Kf);
    const double L = s->L;
    for (int g = 0; g < 5; g++) {
        double Nw[4];
        ft__td_shape_eval(s, G5x[g], Nw, NULL);
        const double x = G5x[g] * L;
        const double wg = G5w[g] * L * (f0 + f1 * x + f2 * x * x);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                Kf[4 * i + j] += wg * Nw[i] * Nw[j];
    }
}

void ft__td_element_load(const td_shape *s, double q[4])
{
    memset(q, 0, 4 * sizeof *q);
    for (int g = 0; g < 4; g++) {
        double Nw[4];
        ft__td_shape_eval(s, G4x[g], Nw, NULL);
        for (int j = 0; j < 4; j++)
            q[j] += G4w[g] * s->L * Nw[j];
    }
}

/* End blocks of the exact static stiffness of a segment of length a (phi from a):
 * right end (w2, psi2) and left end (w1, psi1), row-major 2x2. */
static void end_blocks(const td_beam *b, double a, double R[4], double Lb[4])
{
    const double phi = b->kGA > 0.0 ? 12.0 * b->EI / (b->kGA * a * a) : 0.0;
    const double k = b->EI / ((1.0 + phi) * a * a * a);
    R[0] = 12.0 * k;
    R[1] = R[2] = -6.0 * a * k;
    R[3] = (4.0 + phi) * a * a * k;
    Lb[0] = 12.0 * k;
    Lb[1] = Lb[2] = 6.0 * a * k;
    Lb[3] = (4.0 + phi) * a * a * k;
}

double ft__td_bubble(const td_beam *b, double L, double xi_f, double xi_r)
{
    const double a = xi_f * L, c = L - a;
    if (!(a > 1e-9 * L) || !(c > 1e-9 * L))
        return 0.0;
    double R[4], Lb[4], R2[4], L2[4];
    end_blocks(b, a, R, Lb);
    end_blocks(b, c, R2, L2);
    /* node at the load: right end of [0, a] and left end of [a, L] */
    const double S0 = R[0] + L2[0], S1 = R[1] + L2[1], S3 = R[3] + L2[3];
    const double det = S0 * S3 - S1 * S1;
    const double wa = S3 / det, pa = -S1 / det; /* S^-1 (1, 0) */
    if (fabs(xi_r - xi_f) <= 1e-12)
        return wa;
    const double xr = xi_r * L;
    if (xr <= 0.0 || xr >= L)
        return 0.0;
    td_shape sh;
    double Nw[4];
    if (xr < a) {
        ft__td_shape_init(&sh, b, a);
        ft__td_shape_eval(&sh, xr / a, Nw, NULL);
        return Nw[2] * wa + Nw[3] * pa;
    }
    ft__td_shape_init(&sh, b, c);
    ft__td_shape_eval(&sh, (xr - a) / c, Nw, NULL);
    return Nw[0] * wa + Nw[1] * pa;
}
