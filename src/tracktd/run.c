/* The systems of one two-rail run (ttd_internal.h): each integrated by the one-rail Newmark
 * state (timedomain/newmark.c); a force on a rail and the deflection of a rail through the
 * families when the track is split; the static start; the sleepers' responses from the state.
 *
 * Families (docs/theory-two-rail-time-domain.md, "Families"): with u0 = u_s + u_a and
 * u1 = u_s - u_a, a force F on rail 0 is F / 2 on the in-phase system and F / 2 on the
 * out-of-phase one (rail 1: F / 2 and -F / 2), each a one-rail system with the sleepers' family
 * matrices. */
#include "tracktd/ttd_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The sign of system k in the deflection of rail j (u_j = sum_k sign u_k). */
static double rail_sign(const ft_track_td_plan *p, int k, int j)
{
    return p->split && k == 1 && j == 1 ? -1.0 : 1.0;
}

/* The share of a force on rail j that system k carries. */
static double load_share(const ft_track_td_plan *p, int k, int j)
{
    return p->split ? 0.5 * rail_sign(p, k, j) : 1.0;
}

void ft__ttd_family_loads(const ft_track_td_plan *p, double c0, double c1, double out[2][2])
{
    for (int k = 0; k < 2; k++)
        for (int r = 0; r < 2; r++)
            out[k][r] = 0.0;
    if (!p->split) {
        out[0][0] = c0;
        out[0][1] = c1;
        return;
    }
    out[0][0] = 0.5 * (c0 + c1);
    out[1][0] = 0.5 * (c0 - c1);
}

ft_status ft__ttd_run_scratch(ttd_run *r, ft_track_td_plan *p, double dt, double wref)
{
    memset(r, 0, sizeof *r);
    r->p = p;
    r->dt = dt;
    r->wref = wref;
    int nmax = 1;
    for (size_t t = 0; t < p->n_types; t++)
        nmax = p->types[t].var[TTD_COUPLED].n > nmax ? p->types[t].var[TTD_COUPLED].n : nmax;
    r->loc = malloc(3 * (size_t)nmax * sizeof *r->loc);
    return r->loc ? FT_OK : ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
}

ft_status ft__ttd_run_init(ttd_run *r, ft_track_td_plan *p, double dt, double wref)
{
    if (ft__ttd_run_scratch(r, p, dt, wref) != FT_OK)
        return FT_ERR_NOMEM;
    for (int k = 0; k < p->n_sys; k++) {
        const ft_status st = ft__td_run_init(&r->R[k], p->sys[k], dt, wref);
        if (st != FT_OK) {
            ft__ttd_fail(p, st, "%s", p->sys[k]->errmsg);
            ft__ttd_run_free(r);
            return st;
        }
        r->n++;
    }
    return FT_OK;
}

void ft__ttd_run_free(ttd_run *r)
{
    for (int k = 0; k < r->n; k++)
        ft__td_run_free(&r->R[k]);
    free(r->loc);
    memset(r, 0, sizeof *r);
}

void ft__ttd_point(const ft_track_td_plan *p, int rail, double x, const ttd_point *hint,
                   int bubble, ttd_point *pt)
{
    pt->rail = rail;
    const int mr = p->split ? 0 : rail;
    for (int k = 0; k < p->n_sys; k++)
        ft__td_shape_at(&p->view[k][mr], x, hint ? hint->ps[k].e : 0, bubble, &pt->ps[k]);
}

double ft__ttd_w(const ttd_run *r, const ttd_point *pt, int rail, double *const *u)
{
    double w = 0.0;
    for (int k = 0; k < r->n; k++)
        w += rail_sign(r->p, k, rail) * ft__td_interp(&pt->ps[k], u[k]);
    return w;
}

void ft__ttd_add_force(ttd_run *r, const ttd_point *pt, int rail, double F)
{
    for (int k = 0; k < r->n; k++)
        ft__td_add_point_force(&r->R[k], &pt->ps[k], load_share(r->p, k, rail) * F);
}

double ft__ttd_flex(ttd_run *r, const ttd_point *pa, int ra, const ttd_point *pb, int rb)
{
    double g = 0.0;
    for (int k = 0; k < r->n; k++) {
        const point_shape *a = &pa->ps[k], *b = &pb->ps[k];
        double gk = 0.0;
        for (int i = 0; i < 4; i++) {
            if (a->dof[i] < 0 || a->N[i] == 0.0)
                continue;
            const td_col *c = ft__td_get_col(&r->R[k], a->dof[i], a->dof);
            for (int j = 0; j < 4; j++)
                if (b->dof[j] >= 0)
                    gk += a->N[i] * b->N[j] * c->x[b->dof[j]];
        }
        g += load_share(r->p, k, ra) * rail_sign(r->p, k, rb) * gk;
    }
    return g;
}

ft_status ft__ttd_start(ttd_run *r, double weight, const ttd_point *pts, const int *rails,
                        const double *F, int n)
{
    static const long none[4] = {-1, -1, -1, -1};
    const point_shape zero = {.dof = none};
    for (int k = 0; k < r->n; k++) {
        ft_time_domain_plan *sp = r->p->sys[k];
        double *f = calloc(sp->n_dof, sizeof *f);
        if (!f)
            return ft__ttd_fail(r->p, FT_ERR_NOMEM, "out of memory");
        for (size_t i = 0; i < sp->n_dof; i++)
            f[i] = weight * sp->f_grav[i];
        for (int j = 0; j < n; j++) {
            const point_shape *ps = &pts[j].ps[k];
            const double a = load_share(r->p, k, rails[j]) * F[j];
            for (int m = 0; m < 4; m++)
                if (ps->dof[m] >= 0)
                    f[ps->dof[m]] += a * ps->N[m];
        }
        const ft_status st = ft__td_start_at_rest(sp, &r->R[k], f, &zero, 0.0);
        free(f);
        if (st != FT_OK)
            return ft__ttd_fail(r->p, st, "%s", sp->errmsg);
    }
    return FT_OK;
}

/* Responses q0 .. q1 - 1 of a placed sleeper: the sum over the systems of the rows of its
 * form times the state (u, v, a) of its local dofs there. */
static void responses(ttd_run *r, const ttd_place *s, int q0, int q1, double *out)
{
    const ft_track_td_plan *p = r->p;
    const ttd_type *t = &p->types[s->type];
    for (int q = q0; q < q1; q++)
        out[q - q0] = 0.0;
    for (int k = 0; k < r->n; k++) {
        const td_run *R = &r->R[k];
        const int form = ft__ttd_form(p, k);
        const int n = t->var[form].n;
        double *u = r->loc, *v = u + n, *a = v + n;
        for (int i = 0; i < n; i++) {
            const long d = ft__ttd_local_dof(p, s, k, i);
            u[i] = R->u[d];
            v[i] = ft__td_velocity(R, d);
            a[i] = R->pp[d] - R->a0 * u[i] - R->a2 * v[i];
        }
        for (int q = q0; q < q1; q++) {
            const double *rw = t->rows[form] + (size_t)q * TTD_ROWS * (size_t)n;
            double acc = 0.0;
            for (int i = 0; i < n; i++)
                acc += rw[i] * u[i] + rw[n + i] * a[i] + (rw[2 * n + i] + rw[3 * n + i] / r->wref) * v[i];
            out[q - q0] += acc;
        }
    }
}

void ft__ttd_sleeper_eval(ttd_run *r, const ttd_place *s, double *out)
{
    responses(r, s, 0, FT_TTD_N_QUANTITIES, out);
}

double ft__ttd_sleeper_ballast(ttd_run *r, const ttd_place *s)
{
    double b;
    responses(r, s, FT_TTD_BALLAST, FT_TTD_BALLAST + 1, &b);
    return b;
}

void ft__ttd_predict(ttd_run *r, int gravity)
{
    for (int k = 0; k < r->n; k++)
        ft__td_predict(&r->R[k], gravity ? r->p->sys[k]->f_grav : NULL);
}

void ft__ttd_advance(ttd_run *r)
{
    for (int k = 0; k < r->n; k++)
        ft__td_advance(&r->R[k]);
}
