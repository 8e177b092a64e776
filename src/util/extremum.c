/* One-dimensional extremum refinement: Brent's method and the final parabola
 * (src/util/extremum.h). */
#include "util/extremum.h"

#include <float.h>
#include <math.h>

#define DEFAULT_MAX_EVAL 200
#define POLISH_ROUNDS 8     /* spacing adjustments of the curvature measurement              */
#define POLISH_LEVELS 10    /* spacings of the Richardson table                              */
#define POLISH_ORDER 3      /* powers of h^2 it removes                                       */

/* The search minimises g = -sign f. */
typedef struct search {
    ft__fn1 f;
    void *ctx;
    double sign;
    double noise;
    size_t n_eval, max_eval;
} search;

static ft_status eval(search *s, double x, double *g)
{
    double fx = NAN;
    const ft_status st = s->f(s->ctx, x, &fx);
    s->n_eval++;
    *g = -s->sign * fx;
    return st;
}

/* Brent's state: the bracket [a, b], the best point x, the second best w, the previous w v, the
 * last step d and the one before e. */
typedef struct brent {
    double a, b, x, w, v, gx, gw, gv, d, e;
} brent;

/* The next abscissa: the vertex of the parabola through x, w, v where it lies inside the bracket
 * and moves less than half the step before last, else a golden-section step into the larger
 * part of the bracket; never closer than tol to x (or, for the parabola, to the ends). */
static double brent_step(brent *B, double tol)
{
    const double cgold = 0.5 * (3.0 - sqrt(5.0));
    const double m = 0.5 * (B->a + B->b), t2 = 2.0 * tol;
    int golden = 1;
    if (fabs(B->e) > tol) {
        double r = (B->x - B->w) * (B->gx - B->gv);
        double q = (B->x - B->v) * (B->gx - B->gw);
        double p = (B->x - B->v) * q - (B->x - B->w) * r;
        q = 2.0 * (q - r);
        if (q > 0.0)
            p = -p;
        else
            q = -q;
        const double e_old = B->e;
        B->e = B->d;
        if (fabs(p) < fabs(0.5 * q * e_old) && p > q * (B->a - B->x) && p < q * (B->b - B->x)) {
            B->d = p / q;
            const double u = B->x + B->d;
            if (u - B->a < t2 || B->b - u < t2)
                B->d = B->x < m ? tol : -tol;
            golden = 0;
        }
    }
    if (golden) {
        B->e = (B->x < m ? B->b : B->a) - B->x;
        B->d = cgold * B->e;
    }
    return fabs(B->d) >= tol ? B->x + B->d : B->x + (B->d > 0.0 ? tol : -tol);
}

/* The bracket and the three best points after the value gu at u. */
static void brent_update(brent *B, double u, double gu)
{
    if (gu <= B->gx) {
        if (u < B->x)
            B->b = B->x;
        else
            B->a = B->x;
        B->v = B->w;
        B->gv = B->gw;
        B->w = B->x;
        B->gw = B->gx;
        B->x = u;
        B->gx = gu;
        return;
    }
    if (u < B->x)
        B->a = u;
    else
        B->b = u;
    if (gu <= B->gw || B->w == B->x) {
        B->v = B->w;
        B->gv = B->gw;
        B->w = u;
        B->gw = gu;
    } else if (gu <= B->gv || B->v == B->x || B->v == B->w) {
        B->v = u;
        B->gv = gu;
    }
}

/* Until the bracket is within 2 tol of x (tol = rtol |x| + atol) or the evaluations run out. */
static ft_status brent_run(search *s, brent *B, double rtol, double atol, int *converged)
{
    *converged = 0;
    for (;;) {
        const double m = 0.5 * (B->a + B->b), tol = rtol * fabs(B->x) + atol;
        if (fabs(B->x - m) <= 2.0 * tol - 0.5 * (B->b - B->a)) {
            *converged = 1;
            return FT_OK;
        }
        if (s->n_eval >= s->max_eval)
            return FT_OK;
        const double u = brent_step(B, tol);
        double gu;
        const ft_status st = eval(s, u, &gu);
        if (st != FT_OK)
            return st;
        brent_update(B, u, gu);
    }
}

/* g at x - h and x + h. */
static ft_status eval_pair(search *s, double x, double h, double *gm, double *gp)
{
    const ft_status st = eval(s, x - h, gm);
    return st == FT_OK ? eval(s, x + h, gp) : st;
}

/* The vertex of the parabola through (-h, gm), (0, g0), (h, gp), relative to the middle. */
static double vertex(double gm, double g0, double gp, double h)
{
    return 0.5 * h * (gm - gp) / (gp + gm - 2.0 * g0);
}

/* l = sqrt(|g / g''|) at the best point x (value gx) in [lo, hi], from the second difference at
 * a spacing where the curvature stands out of the noise ef (widened from 1 % of the bracket up
 * to hmax as needed); 0 where none does. */
static ft_status curvature_length(search *s, double x, double gx, double ef, double lo,
                                  double hi, double hmax, double *ell)
{
    *ell = 0.0;
    double h = fmin(0.01 * (hi - lo), hmax);
    for (int it = 0; it < POLISH_ROUNDS && s->n_eval + 2 <= s->max_eval; it++) {
        double gm, gp;
        const ft_status st = eval_pair(s, x, h, &gm, &gp);
        if (st != FT_OK)
            return st;
        const double den = gp + gm - 2.0 * gx;
        if (den > 8.0 * ef) {
            *ell = h * sqrt(fabs(gx) / den);
            if (h <= 2.0 * *ell) /* the spacing lies inside the peak: the estimate holds */
                return FT_OK;
            h = 0.5 * *ell;     /* a peak narrower than the spacing: measure again inside it */
            continue;
        }
        if (h >= hmax)
            return FT_OK;
        h = fmin(30.0 * h, hmax);
    }
    return FT_OK;
}

/* The vertex offset from x by Richardson extrapolation of the three-point vertices v(h) over
 * the spacings h_k = h_0 / 2^k (v(h) = v* + c_1 h^2 + c_2 h^4 + ...: each column of the table
 * removes one power of h^2), started at h_0 = 4 l e^(1/5) (the optimum of one extrapolation
 * step when the function's higher derivatives scale with l) and halved while the change
 * between levels exceeds the noise of the vertex (~ h ef / (g(x+h) + g(x-h) - 2 g(x))), so
 * that a peak whose asymmetry lives on a shorter length than l is followed down. *v = the
 * extrapolation of least estimated error (NaN if none), |*v| <= h_0. */
static ft_status richardson(search *s, double x, double gx, double ef, double ell, double hmax,
                            double *v)
{
    double T[POLISH_LEVELS][POLISH_ORDER + 1];
    const double h0 = fmin(hmax, 4.0 * ell * pow(s->noise, 0.2));
    double h = h0, best_err = INFINITY;
    *v = NAN;
    for (int k = 0; k < POLISH_LEVELS && s->n_eval + 3 <= s->max_eval; k++, h *= 0.5) {
        double gm, gp;
        const ft_status st = eval_pair(s, x, h, &gm, &gp);
        if (st != FT_OK)
            return st;
        const double den = gp + gm - 2.0 * gx;
        if (!(den > 8.0 * ef))
            break; /* the curvature is lost in the noise: smaller spacings only get worse */
        T[k][0] = vertex(gm, gx, gp, h);
        const int jmax = k < POLISH_ORDER ? k : POLISH_ORDER;
        double f4 = 4.0;
        for (int j = 1; j <= jmax; j++, f4 *= 4.0)
            T[k][j] = T[k][j - 1] + (T[k][j - 1] - T[k - 1][j - 1]) / (f4 - 1.0);
        const double noise = 2.0 * h * ef / den; /* the extrapolation doubles it at most */
        const double change = k > 0 ? fabs(T[k][jmax] - T[k - 1][jmax > 0 ? jmax - 1 : 0])
                                    : INFINITY;
        if (change + noise < best_err && fabs(T[k][jmax]) <= h0) {
            best_err = change + noise;
            *v = T[k][jmax];
        }
        if (change <= noise)
            break;
    }
    return FT_OK;
}

/* The final parabola of the header around the best point *x (value *gx) inside [lo, hi]: the
 * Richardson-extrapolated vertex replaces *x. Nothing changes where the values have no noise
 * to speak of (f* = 0), where Brent's comparisons already resolve rtol, where no curvature
 * stands out of the noise at any spacing the bracket allows, or where the new point is worse
 * beyond the noise (not this extremum's parabola). */
static ft_status polish(search *s, double lo, double hi, double rtol, double *x, double *gx,
                        int *used)
{
    *used = 0;
    const double e = s->noise, ef = e * fabs(*gx);
    const double hmax = 0.5 * fmin(*x - lo, hi - *x); /* x +- h stays in the bracket */
    if (!(ef > 0.0) || !(hmax > 0.0))
        return FT_OK;
    double ell;
    ft_status st = curvature_length(s, *x, *gx, ef, lo, hi, hmax, &ell);
    if (st != FT_OK || !(ell > 0.0))
        return st;
    if (ell * sqrt(2.0 * e) <= 0.5 * rtol * fabs(*x))
        return FT_OK; /* the comparisons resolved the extremum: Brent's x stands */
    double v;
    st = richardson(s, *x, *gx, ef, ell, hmax, &v);
    if (st != FT_OK || isnan(v))
        return st;
    double gv;
    st = eval(s, *x + v, &gv);
    if (st != FT_OK || gv > *gx + 8.0 * ef)
        return st;
    *x += v;
    *gx = gv;
    *used = 1;
    return FT_OK;
}

ft_status ft__extremum(ft__fn1 f, void *ctx, double a, double b, double x0, double f0,
                       const ft__extremum_opts *o, ft__extremum_result *res)
{
    search s = {f, ctx, o->sign < 0 ? -1.0 : 1.0, o->noise > 0.0 ? o->noise : 4.0 * DBL_EPSILON,
                0, o->max_eval ? o->max_eval : DEFAULT_MAX_EVAL};
    res->x = NAN;
    res->fx = NAN;
    res->n_eval = 0;
    res->converged = 0;
    res->polished = 0;
    if (!(a < b))
        return FT_ERR_INVALID;
    const double rtol = fmax(o->rel_tol, 4.0 * DBL_EPSILON);
    brent B = {.a = a, .b = b, .x = x0};
    if (!(x0 > a && x0 < b)) {
        B.x = a + 0.5 * (3.0 - sqrt(5.0)) * (b - a);
        f0 = NAN;
    }
    ft_status st = FT_OK;
    if (isnan(f0))
        st = eval(&s, B.x, &B.gx);
    else
        B.gx = -s.sign * f0;
    B.w = B.v = B.x;
    B.gw = B.gv = B.gx;
    int conv = 0, used = 0;
    if (st == FT_OK)
        st = brent_run(&s, &B, rtol, DBL_EPSILON * (b - a), &conv);
    double x = B.x, gx = B.gx;
    if (st == FT_OK)
        st = polish(&s, a, b, rtol, &x, &gx, &used);
    res->x = x;
    res->fx = -s.sign * gx;
    res->n_eval = s.n_eval;
    res->converged = conv;
    res->polished = used;
    return st;
}
