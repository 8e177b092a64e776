/* Contact in the time domain (docs/theory-time-domain.md, "Contact"): the Hertz wheel-rail
 * contact and the unilateral ballast of hanging sleepers, solved together at every step by
 * nonlinear Gauss-Seidel on their exact flexibilities; the static equilibrium with hanging
 * sleepers by an active set. */
#include "timedomain/td_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/linalg.h"

#define CONTACT_MAX_IT 500
#define CONTACT_TOL 1e-13

/* Hertz: P = C_H delta^1.5 with delta = d0 - phi P, zero in tension. Solves
 * g(delta) = delta + phi C_H delta^1.5 - d0 = 0 by Newton from the right: g is increasing and
 * convex, so the iterates decrease monotonically to the root. */
double ft__td_hertz_solve(double d0, double phi, double CH)
{
    if (!(d0 > 0.0))
        return 0.0;
    const double b = phi * CH;
    double d = fmin(d0, pow(d0 / b, 2.0 / 3.0));
    for (int it = 0; it < 100; it++) {
        const double s = sqrt(d);
        const double g = d + b * d * s - d0;
        const double dn = d - g / (1.0 + 1.5 * b * s);
        if (!(dn > 0.0)) {
            d *= 0.5;
            continue;
        }
        if (fabs(dn - d) <= 1e-15 * d0) {
            d = dn;
            break;
        }
        d = dn;
    }
    return CH * d * sqrt(d);
}

/* Unilateral Kelvin ballast: force F = max(0, s (z - gap) + off) while z > gap, else 0, with
 * z = zA - G F (G > 0). Returns F (the maximal monotone graph is solved exactly). */
static double kelvin_solve(double zA, double G, double s, double off, double gap)
{
    if (!(zA > gap))
        return 0.0;
    const double Fl = (s * (zA - gap) + off) / (1.0 + s * G);
    if (!(Fl > 0.0))
        return 0.0;
    if (zA - G * Fl > gap)
        return Fl;
    return (zA - gap) / G; /* resting at the gap: z = gap */
}

/* The coupled contact problem of one step: the wheel (if d0 is finite) and the hanging
 * sleepers, by nonlinear Gauss-Seidel (each scalar problem exactly; the problem is monotone
 * with a symmetric positive definite flexibility, so the sweeps converge). */
int ft__td_contact_solve(td_run *R, int wheel, double d0, double phi, double CH, double *P)
{
    const size_t m = R->p->n_hang;
    double Pw = 0.0;
    if (m == 0) {
        *P = wheel ? ft__td_hertz_solve(d0, phi, CH) : 0.0;
        return 0;
    }
    double *F = R->hF;
    for (size_t j = 0; j < m; j++)
        F[j] = 0.0;
    for (int it = 0; it < CONTACT_MAX_IT; it++) {
        double change = 0.0, scale = 1.0;
        if (wheel) {
            double dd = d0;
            for (size_t j = 0; j < m; j++)
                dd += R->hcw[j] * F[j];
            const double Pn = ft__td_hertz_solve(dd, phi, CH);
            change = fmax(change, fabs(Pn - Pw));
            scale = fmax(scale, Pn);
            Pw = Pn;
        }
        for (size_t j = 0; j < m; j++) {
            double z = R->hzA[j] + (wheel ? R->hcw[j] * Pw : 0.0);
            for (size_t k = 0; k < m; k++)
                if (k != j)
                    z -= R->hG[j * m + k] * F[k];
            const double Fn = kelvin_solve(z, R->hG[j * m + j], R->hs[j], R->hoff[j],
                                           R->p->hang[j].settlement);
            change = fmax(change, fabs(Fn - F[j]));
            scale = fmax(scale, Fn);
            F[j] = Fn;
        }
        if (change <= CONTACT_TOL * scale) {
            *P = Pw;
            return 0;
        }
    }
    *P = Pw;
    return -1;
}

/* Set the Kelvin parameters of the hanging sleepers for this step (before the update). */
void ft__td_hang_params(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t j = 0; j < p->n_hang; j++) {
        const td_hang *h = &p->hang[j];
        const double c = h->c_visc + h->k_loss / R->wref;
        const double z = ft__td_hang_coord(h, R->u);
        const double zd = ft__td_velocity(R, h->dof)
                          + (h->dof2 >= 0 ? h->arm * ft__td_velocity(R, h->dof2) : 0.0);
        R->hs[j] = h->k + R->a1 * c;
        R->hoff[j] = c * (R->a1 * (h->settlement - z) - zd);
        R->hzA[j] = ft__td_hang_coord(h, R->x);
    }
}

void ft__td_hang_apply(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t j = 0; j < p->n_hang; j++) {
        const double F = R->hF[j];
        if (F == 0.0)
            continue;
        const double *y = R->Y + j * R->n;
        for (size_t i = R->Ylo[j]; i < R->Yhi[j]; i++)
            R->x[i] -= F * y[i];
    }
}

/* The hanging sleepers' ballast contact of a step without a wheel (after hang_params and the
 * known forces): solved and applied to R->x; nonzero if the iteration did not converge. */
int ft__td_ballast_contact(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t j = 0; j < p->n_hang; j++)
        R->hzA[j] = ft__td_hang_coord(&p->hang[j], R->x);
    double Pd;
    if (ft__td_contact_solve(R, 0, 0.0, 0.0, 1.0, &Pd) != 0)
        return -1;
    ft__td_hang_apply(R);
    return 0;
}

/* u = K^-1 rhs with the hanging sleepers' unilateral ballast (active set on the exact static
 * flexibility). rhs is overwritten by u. */
ft_status ft__td_static_solve(ft_time_domain_plan *p, double *rhs, double *work)
{
    ft__td_factor_solve(&p->Kst, rhs, work);
    const size_t m = p->n_hang, n = p->n_dof;
    if (m == 0)
        return FT_OK;
    double *Y = malloc(m * n * sizeof *Y);
    double *G = malloc((3 * m * m + 3 * m) * sizeof *G);
    int *act = calloc(m, sizeof *act);
    if (!Y || !G || !act) {
        free(Y);
        free(G);
        free(act);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    double *A = G + m * m, *b = A + m * m, *F = b + m, *zA = F + m;
    for (size_t j = 0; j < m; j++) {
        double *y = Y + j * n;
        memset(y, 0, n * sizeof *y);
        ft__td_hang_load(&p->hang[j], y, 1.0);
        ft__td_factor_solve(&p->Kst, y, work);
    }
    for (size_t j = 0; j < m; j++) {
        zA[j] = ft__td_hang_coord(&p->hang[j], rhs);
        for (size_t k = 0; k < m; k++)
            G[j * m + k] = ft__td_hang_coord(&p->hang[j], Y + k * n);
        act[j] = zA[j] > p->hang[j].settlement;
    }
    ft_status st = FT_ERR_NUMERIC;
    for (int it = 0; it < 4 * (int)m + 10; it++) {
        /* (1/k + G_AA) F_A = (zA - gap)_A */
        size_t na = 0, idx[256];
        for (size_t j = 0; j < m && na < 256; j++)
            if (act[j])
                idx[na++] = j;
        for (size_t r = 0; r < na; r++) {
            for (size_t c = 0; c < na; c++)
                A[r * na + c] = G[idx[r] * m + idx[c]] + (r == c ? 1.0 / p->hang[idx[r]].k : 0.0);
            b[r] = zA[idx[r]] - p->hang[idx[r]].settlement;
        }
        if (na && ft__chol_factor(A, na) != 0)
            break;
        if (na)
            ft__chol_solve(A, na, b);
        for (size_t j = 0; j < m; j++)
            F[j] = 0.0;
        for (size_t r = 0; r < na; r++)
            F[idx[r]] = b[r];
        int changed = 0;
        for (size_t j = 0; j < m; j++) {
            double z = zA[j];
            for (size_t k = 0; k < m; k++)
                z -= G[j * m + k] * F[k];
            if (act[j] && F[j] < 0.0) {
                act[j] = 0;
                changed = 1;
            } else if (!act[j] && z > p->hang[j].settlement * (1.0 + 1e-12)) {
                act[j] = 1;
                changed = 1;
            }
        }
        if (!changed) {
            st = FT_OK;
            break;
        }
    }
    if (st == FT_OK) {
        for (size_t j = 0; j < m; j++)
            if (F[j] != 0.0)
                for (size_t i = 0; i < n; i++)
                    rhs[i] -= F[j] * Y[j * n + i];
    } else {
        ft__td_fail(p, st, "static equilibrium with hanging sleepers: the active-set iteration failed");
    }
    free(Y);
    free(G);
    free(act);
    return st;
}
