/* floqtrack — ground-frame dispersion branches of a rail on a Winkler foundation and what
 * follows from them for a moving load: region boundaries (double roots of the moving-frame
 * polynomial), critical speeds and cut-on frequencies (docs/theory-moving.md, section 4).
 *
 * A double root k of P(k) = G(k, Omega + s k) at speed s means G = 0 and dG/dk + s dG/dY = 0:
 * the point (k, Y) lies on a ground-frame branch Y = W(q), q = |k|, and the load speed equals
 * the branch's group velocity, s = |W'(q)|, with Omega = |W(q) - q W'(q)|. Each branch is cut
 * into segments on which |W'| is monotone and W - q W' keeps its sign; on a segment the double
 * root at a given speed is found by bracketed root finding on |W'(q)| - s and then polished by
 * Newton's method on the pair P = 0, dP/dk = 0 of the moving-frame polynomial itself.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "floqtrack/moving_periodic.h"
#include "moving_internal.h"
#include "util/extremum.h"
#include "util/util.h"

void ft__mv_branch(const ft__mv_model *model, int branch, double q, double *W, double *Wq)
{
    /* eps gam X^2 - b X + c0 = 0, X = Y^2, with the discriminant written as a sum of squares:
     * b^2 - 4 eps gam c0 = (1 - eps gam + (gam - eps) q^2)^2 + 4 eps q^2. */
    double e = model->eps, g = model->gam;
    double u = q * q;
    double b = 1.0 + e * g + (e + g) * u;
    double c0 = 1.0 + g * u + u * u;
    double t = 1.0 - e * g + (g - e) * u;
    double sd = sqrt(t * t + 4.0 * e * u);
    double bq = 2.0 * (e + g) * q;
    double c0q = 2.0 * g * q + 4.0 * q * u;
    double X, Xq;
    if (branch == 1) {
        X = 2.0 * c0 / (b + sd);
        Xq = (c0q - bq * X) / sd;
    } else {
        X = (b + sd) / (2.0 * e * g);
        Xq = (bq * X - c0q) / sd;
    }
    *W = sqrt(X);
    *Wq = Xq / (2.0 * *W);
}

typedef struct branch_ctx {
    const ft__mv_model *model;
    int branch;
    double s;
} branch_ctx;

static double f_slope(double q, void *ctx)
{
    branch_ctx *c = ctx;
    double W, Wq;
    ft__mv_branch(c->model, c->branch, q, &W, &Wq);
    return Wq;
}

/* f_slope for the extremum search (util/extremum.h): W'(q), which cannot fail. */
static ft_status slope_value(void *ctx, double q, double *v)
{
    *v = f_slope(q, ctx);
    return FT_OK;
}

static double f_intercept(double q, void *ctx)
{
    branch_ctx *c = ctx;
    double W, Wq;
    ft__mv_branch(c->model, c->branch, q, &W, &Wq);
    return W - q * Wq;
}

static double f_speed_gap(double q, void *ctx)
{
    branch_ctx *c = ctx;
    double W, Wq;
    ft__mv_branch(c->model, c->branch, q, &W, &Wq);
    return fabs(Wq) - c->s;
}

/* The orders of the sorted lists (ft__sort_stable): by q, by Omega, by speed. */
static int break_before(const void *a, const void *b, void *ctx)
{
    (void)ctx;
    return ((const ft__mv_break *)a)->q < ((const ft__mv_break *)b)->q;
}

static int point_before(const void *a, const void *b, void *ctx)
{
    (void)ctx;
    return ((const ft_moving_boundary_point *)a)->Omega
           < ((const ft_moving_boundary_point *)b)->Omega;
}

static int critical_before(const void *a, const void *b, void *ctx)
{
    (void)ctx;
    return ((const ft_moving_critical_speed *)a)->speed_m_s
           < ((const ft_moving_critical_speed *)b)->speed_m_s;
}

static int cut_on_before(const void *a, const void *b, void *ctx)
{
    (void)ctx;
    return ((const ft_moving_cut_on *)a)->Omega < ((const ft_moving_cut_on *)b)->Omega;
}

static int add_break(ft__mv_branches *br, int b, double q, int type, int dir)
{
    if (br->n_breaks[b] >= FT__MV_MAX_BREAKS) {
        return -1;
    }
    ft__mv_break *k = &br->breaks[b][br->n_breaks[b]++];
    k->q = q;
    k->type = type;
    k->dir = dir;
    return 0;
}

ft_status ft__mv_branches_analyse(const ft__mv_model *model, double q_max, ft__mv_branches *br)
{
    memset(br, 0, sizeof *br);
    br->n_branches = model->gam > 0.0 ? 2 : 1;
    if (!(q_max > 0.0)) {
        double scale = 1.0;
        if (model->eps > 0.0) {
            scale = fmax(scale, 1.0 / sqrt(model->eps));
        }
        if (model->gam > 0.0) {
            scale = fmax(scale, 1.0 / sqrt(model->gam));
        }
        q_max = 1e3 * scale;
    }
    const double q_lo = 1e-4;
    const int n_grid = 4000;
    const double ratio = log(q_max / q_lo) / (n_grid - 1);
    for (int b = 0; b < br->n_branches; b++) {
        branch_ctx ctx = {model, b + 1, 0.0};
        if (add_break(br, b, 0.0, FT__MV_BREAK_START, 0) != 0) {
            return FT_ERR_NUMERIC;
        }
        double qp = 0.0, qpp = 0.0, sp = 0.0, spp = 0.0, op = 0.0;
        for (int i = 0; i < n_grid; i++) {
            double q = q_lo * exp(ratio * i);
            if (i == n_grid - 1) {
                q = q_max;
            }
            double W, Wq;
            ft__mv_branch(model, b + 1, q, &W, &Wq);
            double om = W - q * Wq;
            if (!isfinite(W) || !isfinite(Wq)) {
                return FT_ERR_NUMERIC;
            }
            if (i > 0) {
                if ((om > 0.0) != (op > 0.0)) {
                    double qr = ft__mv_root_bracket(f_intercept, &ctx, qp, q, op, om,
                                                   4.0 * DBL_EPSILON);
                    if (add_break(br, b, qr, FT__MV_BREAK_OMEGA0, op > 0.0 ? 1 : -1) != 0) {
                        return FT_ERR_NUMERIC;
                    }
                }
                if ((Wq > 0.0) != (sp > 0.0)) {
                    double qr = ft__mv_root_bracket(f_slope, &ctx, qp, q, sp, Wq,
                                                   4.0 * DBL_EPSILON);
                    if (add_break(br, b, qr, FT__MV_BREAK_SLOPE0, 0) != 0) {
                        return FT_ERR_NUMERIC;
                    }
                }
            }
            if (i > 1) {
                double d1 = sp - spp, d2 = Wq - sp;
                double tol = 1e-12 * fabs(sp);
                if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && fabs(d1) > tol &&
                    fabs(d2) > tol) {
                    const ft__extremum_opts eo = {.sign = d1 > 0.0 ? 1 : -1, .rel_tol = 1e-12};
                    ft__extremum_result er;
                    ft__extremum(slope_value, &ctx, qpp, q, qp, sp, &eo, &er);
                    const double qe = er.x;
                    if (add_break(br, b, qe, FT__MV_BREAK_VEXT, d1 > 0.0 ? 1 : -1) != 0) {
                        return FT_ERR_NUMERIC;
                    }
                }
            }
            qpp = qp;
            spp = sp;
            qp = q;
            sp = Wq;
            op = om;
        }
        if (add_break(br, b, q_max, FT__MV_BREAK_END, 0) != 0) {
            return FT_ERR_NUMERIC;
        }
        ft__sort_stable(br->breaks[b], br->n_breaks[b], sizeof br->breaks[b][0], break_before,
                        NULL);
    }
    return FT_OK;
}

size_t ft__mv_segment_count(const ft__mv_branches *br)
{
    size_t n = 0;
    for (int b = 0; b < br->n_branches; b++) {
        n += br->n_breaks[b] - 1;
    }
    return n;
}

/* Segment seg, counted over all branches: its branch b (from 0), its ends qa, qb and the speeds
 * sa = |W'(qa)|, sb = |W'(qb)| there. -1 if there is no such segment. */
static int segment_ends(const ft__mv_model *model, const ft__mv_branches *br, size_t seg, int *b,
                        double *qa, double *qb, double *sa, double *sb)
{
    for (int bb = 0; bb < br->n_branches; bb++) {
        size_t n = br->n_breaks[bb] - 1;
        if (seg < n) {
            double W;
            *b = bb;
            *qa = br->breaks[bb][seg].q;
            *qb = br->breaks[bb][seg + 1].q;
            ft__mv_branch(model, bb + 1, *qa, &W, sa);
            ft__mv_branch(model, bb + 1, *qb, &W, sb);
            *sa = fabs(*sa);
            *sb = fabs(*sb);
            return 0;
        }
        seg -= n;
    }
    return -1;
}

void ft__mv_segment_range(const ft__mv_model *model, const ft__mv_branches *br, size_t seg,
                         double *s_lo, double *s_hi, double *q_lo, double *q_hi, int *branch)
{
    int b = 0;
    double qa, qb, sa, sb;
    if (segment_ends(model, br, seg, &b, &qa, &qb, &sa, &sb) != 0) {
        *s_lo = *s_hi = *q_lo = *q_hi = 0.0;
        *branch = 0;
        return;
    }
    *s_lo = fmin(sa, sb);
    *s_hi = fmax(sa, sb);
    *q_lo = qa;
    *q_hi = qb;
    *branch = b + 1;
}

void ft__mv_boundary_fill(const ft__mv_model *model, ft_moving_boundary_point *pt)
{
    pt->speed_m_s = pt->V0 * FT__MV_SQRT2 * model->s_unit;
    pt->f_hz = pt->Omega * model->sc.omega_rad_s / (2.0 * FT__MV_PI);
}

/* Newton on F1 = P(k, Omega) = G(k, Omega + s k), F2 = dP/dk = G_k + s G_Y at fixed s. */
static void polish_double_root(const ft__mv_model *model, double s, double *k, double *Omega)
{
    double kk = *k, om = *Omega;
    ft__mv_gderiv d;
    ft__mv_g(model, kk, om + s * kk, &d);
    double Y = om + s * kk;
    double sc1 = 1.0 + kk * kk * kk * kk + Y * Y * (1.0 + kk * kk);
    double sc2 = 1.0 + fabs(kk * kk * kk) + fabs(s * Y) * (1.0 + kk * kk);
    double r = fabs(d.G) / sc1 + fabs(d.Gk + s * d.GY) / sc2;
    for (int it = 0; it < 4 && r > 0.0; it++) {
        double F1 = d.G, F2 = d.Gk + s * d.GY;
        double J11 = F2, J12 = d.GY;
        double J21 = d.Gkk + 2.0 * s * d.GkY + s * s * d.GYY;
        double J22 = d.GkY + s * d.GYY;
        double det = J11 * J22 - J12 * J21;
        if (det == 0.0 || !isfinite(det)) {
            break;
        }
        double dk = (F1 * J22 - J12 * F2) / det;
        double dom = (J11 * F2 - J21 * F1) / det;
        double kn = kk - dk, omn = om - dom;
        if (omn < 0.0) {
            break;
        }
        ft__mv_gderiv dn;
        ft__mv_g(model, kn, omn + s * kn, &dn);
        double rn = fabs(dn.G) / sc1 + fabs(dn.Gk + s * dn.GY) / sc2;
        if (!(rn < r)) {
            break;
        }
        kk = kn;
        om = omn;
        d = dn;
        r = rn;
    }
    *k = kk;
    *Omega = om;
}

int ft__mv_segment_point(const ft__mv_model *model, const ft__mv_branches *br, size_t seg,
                        double s, ft_moving_boundary_point *pt)
{
    int b = 0;
    double qa, qb, sa, sb;
    if (segment_ends(model, br, seg, &b, &qa, &qb, &sa, &sb) != 0) {
        return 0;
    }
    if (s < fmin(sa, sb) || s > fmax(sa, sb)) {
        return 0;
    }
    double q;
    if (s == sa) {
        q = qa;
    } else if (s == sb) {
        q = qb;
    } else {
        branch_ctx ctx = {model, b + 1, s};
        q = ft__mv_root_bracket(f_speed_gap, &ctx, qa, qb, sa - s, sb - s, 4.0 * DBL_EPSILON);
    }
    double W, Wq;
    ft__mv_branch(model, b + 1, q, &W, &Wq);
    double om = W - q * Wq;
    double k = ((Wq >= 0.0) == (om >= 0.0)) ? q : -q;
    double Omega = fabs(om);
    if (q > 0.0) {
        polish_double_root(model, s, &k, &Omega);
    }
    memset(pt, 0, sizeof *pt);
    pt->curve = (int)seg;
    pt->V0 = s / FT__MV_SQRT2;
    pt->Omega = Omega;
    pt->khat = k;
    pt->branch = b + 1;
    ft__mv_boundary_fill(model, pt);
    return 1;
}

ft_status ft__mv_boundary_at_s(const ft__mv_model *model, const ft__mv_branches *br, double s,
                              ft_moving_boundary_point *pts, size_t max, size_t *n)
{
    ft_moving_boundary_point found[2 * FT__MV_MAX_BREAKS];
    size_t nf = 0;
    size_t nseg = ft__mv_segment_count(br);
    for (size_t seg = 0; seg < nseg; seg++) {
        ft_moving_boundary_point p;
        if (!ft__mv_segment_point(model, br, seg, s, &p)) {
            continue;
        }
        int dup = 0;
        for (size_t i = 0; i < nf; i++) {
            if (found[i].branch == p.branch &&
                fabs(found[i].Omega - p.Omega) <= 1e-10 * (1.0 + p.Omega)) {
                dup = 1;
                break;
            }
        }
        if (!dup && nf < 2 * FT__MV_MAX_BREAKS) {
            found[nf++] = p;
        }
    }
    ft__sort_stable(found, nf, sizeof *found, point_before, NULL);
    for (size_t i = 0; i < nf && i < max; i++) {
        pts[i] = found[i];
    }
    *n = nf;
    return nf > max ? FT_ERR_NUMERIC : FT_OK;
}

size_t ft__mv_critical_speeds(const ft__mv_model *model, const ft__mv_branches *br,
                             ft_moving_critical_speed *out, size_t max)
{
    ft_moving_critical_speed all[2 * FT__MV_MAX_BREAKS + 2];
    size_t n = 0;
    for (int b = 0; b < br->n_branches; b++) {
        for (size_t i = 0; i < br->n_breaks[b]; i++) {
            const ft__mv_break *k = &br->breaks[b][i];
            if (k->type != FT__MV_BREAK_OMEGA0) {
                continue;
            }
            double W, Wq;
            ft__mv_branch(model, b + 1, k->q, &W, &Wq);
            ft_moving_critical_speed *c = &all[n++];
            /* at Omega = 0 the double root speed is the stationary phase velocity W / q */
            double s = W / k->q;
            c->V0 = s / FT__MV_SQRT2;
            c->speed_m_s = s * model->s_unit;
            c->khat = k->q;
            if (b == 0) {
                c->kind = k->dir > 0 ? FT_MOVING_CRITICAL_LOWER_MIN : FT_MOVING_CRITICAL_LOWER_MAX;
            } else {
                c->kind = k->dir > 0 ? FT_MOVING_CRITICAL_UPPER_MIN : FT_MOVING_CRITICAL_UPPER_MAX;
            }
        }
    }
    /* the wave speeds where a root pair leaves via infinity: 1 / sqrt(eps), 1 / sqrt(gam) */
    const struct {
        double e;
        ft_moving_critical_kind kind;
    } waves[2] = {{model->eps, FT_MOVING_CRITICAL_BAR_WAVE},
                  {model->gam, FT_MOVING_CRITICAL_SHEAR_WAVE}};
    for (int w = 0; w < 2; w++)
        if (waves[w].e > 0.0) {
            ft_moving_critical_speed *c = &all[n++];
            const double s = 1.0 / sqrt(waves[w].e);
            c->kind = waves[w].kind;
            c->V0 = s / FT__MV_SQRT2;
            c->speed_m_s = s * model->s_unit;
            c->khat = 0.0;
        }
    ft__sort_stable(all, n, sizeof *all, critical_before, NULL);
    for (size_t i = 0; i < n && i < max; i++) {
        out[i] = all[i];
    }
    return n;
}

size_t ft__mv_cut_on(const ft__mv_model *model, const ft__mv_branches *br, ft_moving_cut_on *out,
                    size_t max)
{
    ft_moving_cut_on all[2 * FT__MV_MAX_BREAKS];
    size_t n = 0;
    for (int b = 0; b < br->n_branches; b++) {
        for (size_t i = 0; i < br->n_breaks[b]; i++) {
            const ft__mv_break *k = &br->breaks[b][i];
            if (k->type != FT__MV_BREAK_START && k->type != FT__MV_BREAK_SLOPE0) {
                continue;
            }
            double W, Wq;
            ft__mv_branch(model, b + 1, k->q, &W, &Wq);
            ft_moving_cut_on *c = &all[n++];
            c->branch = b + 1;
            c->Omega = W;
            c->khat = k->q;
            c->f_hz = W * model->sc.omega_rad_s / (2.0 * FT__MV_PI);
            if (k->type == FT__MV_BREAK_SLOPE0) {
                c->kind = FT_MOVING_CUT_ON_STATIONARY;
            } else if (model->gam > 0.0) {
                double X = W * W, Xs = 1.0 / (model->eps * model->gam);
                c->kind = fabs(X - 1.0) <= fabs(X - Xs) ? FT_MOVING_CUT_ON_FOUNDATION
                                                        : FT_MOVING_CUT_ON_SHEAR;
            } else {
                c->kind = FT_MOVING_CUT_ON_FOUNDATION;
            }
        }
    }
    ft__sort_stable(all, n, sizeof *all, cut_on_before, NULL);
    for (size_t i = 0; i < n && i < max; i++) {
        out[i] = all[i];
    }
    return n;
}

/* ---------------------------------------------------------------------------------------------
 * Public single-point functions
 * ------------------------------------------------------------------------------------------- */

void ft_moving_eb_boundary_point(double khat, double *V0, double *Omega)
{
    double k4 = khat * khat * khat * khat;
    double r = sqrt(1.0 + k4);
    double sg = khat < 0.0 ? -1.0 : 1.0;
    if (V0) {
        *V0 = FT__MV_SQRT2 * fabs(khat * khat * khat) / r;
    }
    if (Omega) {
        *Omega = sg * (1.0 - k4) / r;
    }
}

/* The model of a rail on a foundation and its undamped ground-frame branches: the common
 * start of the single-point queries below. */
typedef struct undamped {
    ft__mv_model model;
    ft__mv_branches br;
} undamped;

static ft_status undamped_branches(const ft_rail *rail, const ft_spring *foundation,
                                   undamped *u)
{
    ft_status st = ft__mv_model_init(&u->model, rail, foundation, NULL, 0);
    if (st == FT_OK)
        st = ft__mv_branches_analyse(&u->model, 0.0, &u->br);
    return st;
}

ft_status ft_moving_continuous_boundary_at_speed(const ft_rail *rail,
                                                 const ft_spring *foundation, double speed_m_s,
                                                 ft_moving_boundary_point *points, size_t max,
                                                 size_t *n)
{
    if (!n || (max > 0 && !points) || !isfinite(speed_m_s) || speed_m_s < 0.0) {
        return FT_ERR_INVALID;
    }
    undamped u;
    ft_status st = undamped_branches(rail, foundation, &u);
    if (st != FT_OK) {
        return st;
    }
    st = ft__mv_boundary_at_s(&u.model, &u.br, speed_m_s / u.model.s_unit, points, max, n);
    for (size_t i = 0; i < *n && i < max; i++) {
        points[i].curve = -1;
    }
    return st;
}

/* The critical speeds (critical != 0, out an ft_moving_critical_speed array) or the cut-on
 * frequencies (out an ft_moving_cut_on array) of a rail on a foundation: at most max written,
 * the count in *n, FT_ERR_NUMERIC if there are more. */
static ft_status continuous_list(const ft_rail *rail, const ft_spring *foundation, int critical,
                                 void *out, size_t max, size_t *n)
{
    if (!n || (max > 0 && !out)) {
        return FT_ERR_INVALID;
    }
    undamped u;
    const ft_status st = undamped_branches(rail, foundation, &u);
    if (st != FT_OK) {
        return st;
    }
    *n = critical ? ft__mv_critical_speeds(&u.model, &u.br, out, max)
                  : ft__mv_cut_on(&u.model, &u.br, out, max);
    return *n > max ? FT_ERR_NUMERIC : FT_OK;
}

ft_status ft_moving_continuous_critical_speeds(const ft_rail *rail,
                                               const ft_spring *foundation,
                                               ft_moving_critical_speed *speeds, size_t max,
                                               size_t *n)
{
    return continuous_list(rail, foundation, 1, speeds, max, n);
}

ft_status ft_moving_continuous_cut_on(const ft_rail *rail, const ft_spring *foundation,
                                      ft_moving_cut_on *cut_on, size_t max, size_t *n)
{
    return continuous_list(rail, foundation, 0, cut_on, max, n);
}

static const char *const critical_names[] = {
    "lower_min_phase", "lower_max_phase", "upper_min_phase", "upper_max_phase",
    "shear_wave", "bar_wave"};
FT__ENUM_NAMES(ft_moving_critical_kind, ft_moving_critical_kind, critical_names)

static const char *const cut_on_names[] = {"foundation", "shear", "stationary"};
FT__ENUM_NAMES(ft_moving_cut_on_kind, ft_moving_cut_on_kind, cut_on_names)

/* The kind column of periodic_resonances.csv (moving_periodic.h). */
static const char *const periodic_resonance_names[] = {"speed_peak", "pinned_pinned",
                                                       "continuous"};
FT__ENUM_NAMES(ft_moving_periodic_resonance_kind, ft_moving_periodic_resonance_kind,
               periodic_resonance_names)
