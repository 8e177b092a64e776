/* The wheelset above the two contacts (docs/theory-two-rail-time-domain.md, "The wheelset"):
 * the axle's bounce z_a and roll theta_a, with a body share its bounce z_b and roll theta_b, on
 * a primary spring and damper per side; integrated by the track's Newmark rule; and the
 * two-wheel Hertz problem of a step.
 *
 * Displacements positive downwards; y across the track from the centre (rail 0 at -y): wheel j
 * moves z_a + y_j theta_a with y_j = -/+ contact_gauge / 2, primary spring j at -/+ spacing / 2
 * stretches (z_a + s_j theta_a) - (z_b + s_j theta_b). */
#include "tracktd/ttd_wheelset.h"

#include <math.h>
#include <string.h>

#include "util/linalg.h"

#define HERTZ_MAX_IT 200
#define HERTZ_TOL 1e-13

void ft__ttd_wheelset_init(ttd_wheelset *ws, const ft_wheelset *w, double gauge, double g,
                           double a0, double a1, double dt)
{
    memset(ws, 0, sizeof *ws);
    const ft_time_domain_vehicle *v = &w->side;
    const double cg = w->contact_gauge > 0.0 ? w->contact_gauge : gauge;
    const double sp = w->primary_spacing > 0.0 ? w->primary_spacing : cg;
    ws->y[0] = -0.5 * cg;
    ws->y[1] = 0.5 * cg;
    ws->body = v->body_mass > 0.0;
    ws->n = ws->body ? 4 : 2;
    ws->dt = dt;
    ws->a0 = a0;
    ws->a1 = a1;
    ws->M[0] = 2.0 * v->wheel_mass;
    ws->M[1] = w->roll_inertia > 0.0 ? w->roll_inertia : 2.0 * v->wheel_mass * 0.25 * cg * cg;
    if (ws->body) {
        ws->M[2] = 2.0 * v->body_mass;
        ws->M[3] = w->body_roll_inertia > 0.0 ? w->body_roll_inertia
                                              : 2.0 * v->body_mass * 0.25 * sp * sp;
        /* two springs at s = -/+ sp / 2 between (z_a, theta_a) and (z_b, theta_b) */
        for (int j = 0; j < 2; j++) {
            const double s = (j ? 0.5 : -0.5) * sp, c[4] = {1.0, s, -1.0, -s};
            for (int a = 0; a < 4; a++)
                for (int b = 0; b < 4; b++) {
                    ws->K[4 * a + b] += v->primary_stiffness * c[a] * c[b];
                    ws->C[4 * a + b] += v->primary_damping * c[a] * c[b];
                }
        }
    }
    for (int a = 0; a < ws->n; a++)
        ws->fg[a] = (a == 0 || a == 2) ? ws->M[a] * g : 0.0;
    const int n = ws->n;
    double Ke[16];
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            Ke[n * a + b] = ws->K[4 * a + b] + a1 * ws->C[4 * a + b] + (a == b ? a0 * ws->M[a] : 0.0);
    /* the inverse, column by column (symmetric positive definite: Cholesky) */
    ft__chol_factor(Ke, (size_t)n);
    for (int c = 0; c < n; c++) {
        double e[4] = {0.0, 0.0, 0.0, 0.0};
        e[c] = 1.0;
        ft__chol_solve(Ke, (size_t)n, e);
        for (int a = 0; a < n; a++)
            ws->Kinv[4 * a + c] = e[a];
    }
    /* the wheels' flexibility: wheel j moves B_j . z, B_j = (1, y_j, 0, 0) */
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            ws->H[2 * i + j] = ws->Kinv[0] + ws->y[j] * ws->Kinv[1] + ws->y[i] * ws->Kinv[4]
                               + ws->y[i] * ws->y[j] * ws->Kinv[5];
}

void ft__ttd_wheelset_rest(ttd_wheelset *ws, const double zw[2], const ft_wheelset *w, double g)
{
    const double cg = ws->y[1] - ws->y[0];
    memset(ws->z, 0, sizeof ws->z);
    memset(ws->v, 0, sizeof ws->v);
    memset(ws->a, 0, sizeof ws->a);
    ws->z[0] = 0.5 * (zw[0] + zw[1]);
    ws->z[1] = (zw[1] - zw[0]) / cg;
    if (ws->body) {
        /* each spring carries its side of the body's weight */
        ws->z[2] = ws->z[0] + w->side.body_mass * g / w->side.primary_stiffness;
        ws->z[3] = ws->z[1];
    }
}

/* z = Kinv rhs */
static void apply_inv(const ttd_wheelset *ws, const double *rhs, double *z)
{
    for (int a = 0; a < ws->n; a++) {
        double acc = 0.0;
        for (int b = 0; b < ws->n; b++)
            acc += ws->Kinv[4 * a + b] * rhs[b];
        z[a] = acc;
    }
}

void ft__ttd_wheelset_predict(const ttd_wheelset *ws, double zA[4], double zw[2])
{
    const int n = ws->n;
    const double a2 = 2.0 * ws->a1;
    double pz[4], qz[4], rhs[4];
    for (int a = 0; a < n; a++) {
        pz[a] = ws->a0 * ws->z[a] + a2 * ws->v[a] + ws->a[a];
        qz[a] = ws->a1 * ws->z[a] + ws->v[a];
    }
    for (int a = 0; a < n; a++) {
        double acc = ws->fg[a] + ws->M[a] * pz[a];
        for (int b = 0; b < n; b++)
            acc += ws->C[4 * a + b] * qz[b];
        rhs[a] = acc;
    }
    apply_inv(ws, rhs, zA);
    for (int j = 0; j < 2; j++)
        zw[j] = zA[0] + ws->y[j] * zA[1];
}

void ft__ttd_wheelset_advance(ttd_wheelset *ws, const double zA[4], const double P[2])
{
    /* the contact forces push the wheels up: generalised force -(P0 + P1), -(y0 P0 + y1 P1) */
    double f[4] = {-(P[0] + P[1]), -(ws->y[0] * P[0] + ws->y[1] * P[1]), 0.0, 0.0}, dz[4];
    apply_inv(ws, f, dz);
    const double a2 = 2.0 * ws->a1;
    for (int a = 0; a < ws->n; a++) {
        const double zn = zA[a] + dz[a];
        const double an = ws->a0 * (zn - ws->z[a]) - a2 * ws->v[a] - ws->a[a];
        ws->v[a] += 0.5 * ws->dt * (ws->a[a] + an);
        ws->a[a] = an;
        ws->z[a] = zn;
    }
}

/* The two-wheel Hertz problem: P_j = C_H (d0_j - (Phi P)_j)^1.5, 0 in tension, Phi symmetric
 * positive definite. Nonlinear Gauss-Seidel, each wheel's scalar problem solved exactly
 * (ft__td_hertz_solve) with the other's force on the right: the problem is the minimum of a
 * strictly convex function over P >= 0, so the sweeps converge (the coupling Phi_01 is small
 * against the diagonal: the wheels couple through the axle's inertia and the sleepers);
 * warm-started from P. Nonzero if it did not converge. */
int ft__ttd_hertz2(const double d0[2], const double Phi[4], double CH, double P[2])
{
    for (int it = 0; it < HERTZ_MAX_IT; it++) {
        const double p0 = ft__td_hertz_solve(d0[0] - Phi[1] * P[1], Phi[0], CH);
        const double p1 = ft__td_hertz_solve(d0[1] - Phi[2] * p0, Phi[3], CH);
        const double change = fmax(fabs(p0 - P[0]), fabs(p1 - P[1]));
        const double scale = fmax(1.0, fmax(p0, p1));
        P[0] = p0;
        P[1] = p1;
        if (change <= HERTZ_TOL * scale)
            return 0;
    }
    return -1;
}
