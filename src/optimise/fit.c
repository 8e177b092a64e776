/* Calibration: fit the parameters of a track model to measured receptances and decay rates
 * (optimise.h: ft_fit; docs/theory-optimise.md).
 *
 * Residuals: for a receptance, w (ln|A_model| - ln|A_measured|) and w arg(A_model / A_measured)
 * per frequency (log magnitude and phase: dimensionless and of the same size for a relative
 * error of the data, whatever the 1e-10 m/N scale of a receptance); for a decay rate,
 * w ln(DR_model / DR_measured) per band. The sum of their squares is minimised by a bounded
 * NLopt method in the normalised coordinates of the parameters, from the study's values. At the
 * optimum the Jacobian J of the residuals (central differences) gives the covariance
 * s^2 (J^T J)^-1 of the free parameters, s^2 = SSR / (m - p): standard errors and correlations
 * that are meaningful when the model can explain the data and the residuals are independent
 * with equal variance (the theory note says when they are not). */
#include <lapacke.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "optimise/opt_internal.h"
#include "util/error.h"
#include "util/util.h"

typedef struct fit_ctx {
    const ft_fit_spec *spec;
    const ft_study_source *src;
    ft_fit_result *res;
    size_t m;                   /* residuals                                              */
    double *r;                  /* m, work                                                */
    size_t cap;
    ft_status error;
    nlopt_opt opt;
    ft_opt_progress_fn progress;
    void *progress_user;
    double best;
} fit_ctx;

static size_t residual_count(const ft_fit_spec *s)
{
    size_t m = 0;
    for (size_t d = 0; d < s->n_data; d++)
        m += s->data[d].kind == FT_MEASURED_RECEPTANCE ? 2 * s->data[d].n : s->data[d].n;
    return m;
}

/* The model's values for data set d at the point p: complex receptances, or decay rates (as
 * the real part). */
static ft_status model_values(ft__point *p, const ft_measured *d, double complex *out)
{
    const ft_cell *cell;
    ft_status st = ft__point_cell(p, &cell);
    if (st != FT_OK)
        return st;
    if (d->kind == FT_MEASURED_DECAY_RATE) {
        double *dr = malloc(d->n * sizeof *dr);
        if (!dr)
            return ft__fail(FT_ERR_NOMEM, "fit: out of memory");
        st = ft_en15461_bands(cell, -1.0, d->f_hz, d->n, 0.0, dr);
        for (size_t k = 0; st == FT_OK && k < d->n; k++)
            out[k] = dr[k];
        free(dr);
        return st;
    }
    const ft_study *s = &p->set.cases[0].study;
    const double xl = ft_position_x(cell, &d->load_at), xr = xl + d->response_offset;
    ft_receptance_plan *plan = NULL;
    st = ft_receptance_plan_create_defects(&plan, cell, s->defects, s->n_defects, &xl, 1, &xr, 1,
                                           d->f_hz[d->n - 1]);
    for (size_t k = 0; st == FT_OK && k < d->n; k++)
        st = ft_receptance_eval(plan, 2.0 * M_PI * d->f_hz[k], 0, &out[k]);
    if (st != FT_OK)
        ft__fail(st, "fit: %s: %s", d->file, ft_receptance_errmsg(plan));
    ft_receptance_plan_destroy(plan);
    return st;
}

/* The residuals at physical parameter values x into r (m values); fitted (may be NULL)
 * receives the model's values per data set. */
static ft_status residuals(fit_ctx *c, const double *x, double *r, double complex **fitted)
{
    const ft_fit_spec *s = c->spec;
    ft_override ov[FT_OPT_MAX_VARIABLES];
    char values[FT_OPT_MAX_VARIABLES][40];
    ft__key_values(s->parameters, s->n_parameters, NULL, 0, x, ov, values);
    ft__point p;
    ft_status st = ft__point_load(&p, c->src, ov, s->n_parameters);
    size_t j = 0;
    for (size_t d = 0; st == FT_OK && d < s->n_data; d++) {
        const ft_measured *m = &s->data[d];
        double complex *v = fitted ? fitted[d] : malloc(m->n * sizeof *v);
        if (!v) {
            st = ft__fail(FT_ERR_NOMEM, "fit: out of memory");
            break;
        }
        st = model_values(&p, m, v);
        const double w = m->weight > 0.0 ? m->weight : 1.0;
        for (size_t k = 0; st == FT_OK && k < m->n; k++) {
            if (m->kind == FT_MEASURED_RECEPTANCE) {
                r[j++] = w * (log(cabs(v[k])) - log(cabs(m->receptance[k])));
                r[j++] = w * carg(v[k] / m->receptance[k]);
            } else {
                r[j++] = w * log(creal(v[k]) / m->decay_db_per_m[k]);
            }
        }
        if (!fitted)
            free(v);
    }
    ft__point_free(&p);
    for (size_t i = 0; st == FT_OK && i < j; i++)
        if (!isfinite(r[i]))
            st = ft__fail(FT_ERR_NUMERIC, "fit: a residual is not finite (a model value of 0 or "
                          "infinity)");
    return st;
}

static double ssr_fn(unsigned n, const double *u, double *grad, void *data)
{
    (void)grad;
    fit_ctx *c = data;
    ft_fit_result *res = c->res;
    double x[FT_OPT_MAX_VARIABLES];
    for (unsigned i = 0; i < n; i++)
        x[i] = ft__var_value(&c->spec->parameters[i], u[i]);
    if (residuals(c, x, c->r, NULL) != FT_OK) {
        if (c->error == FT_OK) {
            char msg[1024];
            snprintf(msg, sizeof msg, "%s", ft_errmsg());
            c->error = ft__fail(FT_ERR_NUMERIC, "fit: evaluation %zu: %s", res->n_evaluations + 1,
                                msg);
        }
        nlopt_force_stop(c->opt);
        return HUGE_VAL;
    }
    double ssr = 0.0;
    for (size_t i = 0; i < c->m; i++)
        ssr += c->r[i] * c->r[i];
    if (res->n_evaluations == c->cap) {
        const size_t cap = c->cap ? 2 * c->cap : 256;
        double *hx = realloc(res->history_x, cap * n * sizeof *hx);
        if (hx)
            res->history_x = hx;
        double *hs = hx ? realloc(res->history_ssr, cap * sizeof *hs) : NULL;
        if (!hs) {
            c->error = ft__fail(FT_ERR_NOMEM, "fit: out of memory");
            nlopt_force_stop(c->opt);
            return HUGE_VAL;
        }
        res->history_ssr = hs;
        c->cap = cap;
    }
    memcpy(res->history_x + res->n_evaluations * n, x, n * sizeof *x);
    res->history_ssr[res->n_evaluations++] = ssr;
    if (ssr < c->best) {
        c->best = ssr;
        memcpy(res->x, x, n * sizeof *x);
    }
    if (c->progress)
        c->progress(res->n_evaluations, c->best, c->progress_user);
    return ssr;
}

static nlopt_result fit_phase(fit_ctx *c, nlopt_algorithm alg, double *u, size_t max_eval,
                              double t_end)
{
    const unsigned n = (unsigned)c->spec->n_parameters;
    nlopt_opt opt = nlopt_create(alg, n);
    if (!opt) {
        c->error = ft__fail(FT_ERR_NOMEM, "fit: out of memory");
        return NLOPT_OUT_OF_MEMORY;
    }
    c->opt = opt;
    nlopt_set_lower_bounds1(opt, 0.0);
    nlopt_set_upper_bounds1(opt, 1.0);
    nlopt_set_min_objective(opt, ssr_fn, c);
    nlopt_set_maxeval(opt, (int)max_eval);
    nlopt_set_xtol_rel(opt, c->spec->xtol_rel > 0.0 ? c->spec->xtol_rel : 1e-10);
    nlopt_set_initial_step1(opt, 0.05);
    if (t_end > 0.0)
        nlopt_set_maxtime(opt, fmax(1e-3, t_end - ft__now_seconds()));
    double f;
    const nlopt_result r = nlopt_optimize(opt, u, &f);
    nlopt_destroy(opt);
    c->opt = NULL;
    return r;
}

/* Standard errors and correlations of the free parameters (not at a bound) from the Jacobian
 * of the residuals at the optimum, by central differences in the normalised coordinates. */
static ft_status statistics(fit_ctx *c)
{
    const ft_fit_spec *s = c->spec;
    ft_fit_result *res = c->res;
    const size_t n = s->n_parameters, m = c->m;
    size_t free_idx[FT_OPT_MAX_VARIABLES], q = 0;
    double u0[FT_OPT_MAX_VARIABLES];
    for (size_t i = 0; i < n; i++) {
        u0[i] = ft__var_unit(&s->parameters[i], res->x[i]);
        res->at_bound[i] = u0[i] < 1e-6 || u0[i] > 1.0 - 1e-6;
        res->std_error[i] = NAN;
        if (!res->at_bound[i])
            free_idx[q++] = i;
    }
    res->correlation = malloc(n * n * sizeof *res->correlation);
    double *J = malloc((m * (q ? q : 1) + 2 * m) * sizeof *J);
    double A[FT_OPT_MAX_VARIABLES * FT_OPT_MAX_VARIABLES];
    if (!res->correlation || !J) {
        free(J);
        return ft__fail(FT_ERR_NOMEM, "fit: out of memory");
    }
    for (size_t i = 0; i < n * n; i++)
        res->correlation[i] = NAN;
    res->sigma = m > q ? sqrt(res->ssr / (double)(m - q)) : NAN;
    double *rp = J + m * q, *rm = rp + m;
    ft_status st = FT_OK;
    const double h = 1e-5; /* ~ eps^(1/3) of residuals exact to ~1e-14 */
    for (size_t a = 0; st == FT_OK && a < q; a++) {
        const size_t i = free_idx[a];
        double x[FT_OPT_MAX_VARIABLES];
        memcpy(x, res->x, n * sizeof *x);
        const double up = fmin(1.0, u0[i] + h), um = fmax(0.0, u0[i] - h);
        x[i] = ft__var_value(&s->parameters[i], up);
        st = residuals(c, x, rp, NULL);
        x[i] = ft__var_value(&s->parameters[i], um);
        if (st == FT_OK)
            st = residuals(c, x, rm, NULL);
        for (size_t k = 0; st == FT_OK && k < m; k++)
            J[a * m + k] = (rp[k] - rm[k]) / (up - um);
    }
    lapack_int info = 1;
    if (st == FT_OK && q > 0 && m > q) {
        for (size_t a = 0; a < q; a++)
            for (size_t b = 0; b < q; b++) {
                double sum = 0.0;
                for (size_t k = 0; k < m; k++)
                    sum += J[a * m + k] * J[b * m + k];
                A[a * q + b] = sum;
            }
        /* (J^T J)^-1 by Cholesky: a singular J^T J (a parameter the data do not determine)
         * leaves the errors NaN */
        info = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', (lapack_int)q, A, (lapack_int)q);
        if (info == 0)
            info = LAPACKE_dpotri(LAPACK_ROW_MAJOR, 'U', (lapack_int)q, A, (lapack_int)q);
    }
    if (st == FT_OK && info == 0) {
        const double s2 = res->sigma * res->sigma;
        for (size_t a = 0; a < q; a++) {
            const size_t i = free_idx[a];
            const double va = A[a * q + a] * s2;
            res->std_error[i] = sqrt(va) * fabs(ft__var_slope(&s->parameters[i], u0[i]));
            for (size_t b = 0; b < q; b++) {
                const double ab = a <= b ? A[a * q + b] : A[b * q + a];
                res->correlation[i * n + free_idx[b]] = ab / sqrt(A[a * q + a] * A[b * q + b]);
            }
        }
    }
    free(J);
    return st;
}

ft_status ft_fit_check(const ft_fit_spec *s)
{
    ft__error_clear();
    ft_status st = ft__check_variables(s->parameters, s->n_parameters, "fit");
    if (st != FT_OK)
        return st;
    if (s->n_data == 0 || s->n_data > FT_FIT_MAX_DATA)
        return ft__fail(FT_ERR_INVALID, "fit: between 1 and %d measured data sets (got %zu)",
                        FT_FIT_MAX_DATA, s->n_data);
    for (size_t d = 0; d < s->n_data; d++) {
        const ft_measured *m = &s->data[d];
        if (m->n == 0 || !m->f_hz)
            return ft__fail(FT_ERR_INVALID, "fit: %s holds no data", m->file);
        for (size_t k = 0; k < m->n; k++)
            if (!(m->f_hz[k] > 0.0) || (k > 0 && !(m->f_hz[k] > m->f_hz[k - 1])))
                return ft__fail(FT_ERR_INVALID, "fit: %s: frequencies must be > 0 and increase "
                                "(row %zu)", m->file, k + 1);
    }
    if (residual_count(s) <= s->n_parameters)
        return ft__fail(FT_ERR_INVALID, "fit: %zu residuals cannot determine %zu parameters",
                        residual_count(s), s->n_parameters);
    int alg;
    if (s->algorithm[0] && (st = ft__nlopt_algorithm(s->algorithm, "fit", &alg)) != FT_OK)
        return st;
    if (s->algorithm[0] && strncmp(s->algorithm, "LN_", 3) != 0)
        return ft__fail(FT_ERR_INVALID, "fit: algorithm %s is not a local (LN_...) method (set "
                        "global: true for a global pre-search)", s->algorithm);
    return FT_OK;
}

void ft_fit_result_free(ft_fit_result *r)
{
    if (!r)
        return;
    FT__FREE_ALL(r->correlation, r->history_x, r->history_ssr);
    for (size_t d = 0; d < FT_FIT_MAX_DATA; d++)
        free(r->fitted[d]);
    free(r->optimum);
    free(r->values);
    memset(r, 0, sizeof *r);
}

/* The optimum's key values, its residuals and fitted values, and the statistics. */
static ft_status fit_finish(fit_ctx *c)
{
    const ft_fit_spec *s = c->spec;
    ft_fit_result *r = c->res;
    for (size_t d = 0; d < s->n_data; d++) {
        r->n_points[d] = s->data[d].n;
        if (!(r->fitted[d] = malloc(s->data[d].n * sizeof *r->fitted[d])))
            return ft__fail(FT_ERR_NOMEM, "fit: out of memory");
    }
    ft_status st = residuals(c, r->x, c->r, r->fitted);
    r->ssr = 0.0;
    for (size_t i = 0; st == FT_OK && i < c->m; i++)
        r->ssr += c->r[i] * c->r[i];
    if (st == FT_OK)
        st = statistics(c);
    r->optimum = calloc(s->n_parameters, sizeof *r->optimum);
    r->values = calloc(s->n_parameters, sizeof *r->values);
    if (st == FT_OK && (!r->optimum || !r->values))
        st = ft__fail(FT_ERR_NOMEM, "fit: out of memory");
    if (st == FT_OK) {
        ft__key_values(s->parameters, s->n_parameters, NULL, 0, r->x, r->optimum, r->values);
        r->n_optimum = s->n_parameters;
    }
    return st;
}

ft_status ft_fit(const ft_fit_spec *s, const ft_study_source *src, ft_opt_progress_fn progress,
                 void *progress_user, ft_fit_result *r)
{
    memset(r, 0, sizeof *r);
    ft_status st = ft_fit_check(s);
    if (st != FT_OK)
        return st;
    const double t0 = ft__now_seconds();
    const double t_end = s->max_time_s > 0.0 ? t0 + s->max_time_s : 0.0;
    fit_ctx c = {.spec = s, .src = src, .res = r, .m = residual_count(s), .progress = progress,
                 .progress_user = progress_user, .best = HUGE_VAL};
    r->n_parameters = s->n_parameters;
    r->n_residuals = c.m;
    c.r = malloc(c.m * sizeof *c.r);
    if (!c.r)
        return ft__fail(FT_ERR_NOMEM, "fit: out of memory");
    const size_t n = s->n_parameters, total = s->max_evaluations ? s->max_evaluations : 2000;
    double u[FT_OPT_MAX_VARIABLES];
    for (size_t i = 0; i < n; i++) {
        const ft_opt_variable *v = &s->parameters[i];
        u[i] = isfinite(v->start) ? ft__var_unit(v, v->start) : 0.5;
    }
    nlopt_result last = NLOPT_SUCCESS;
    if (s->global) {
        last = fit_phase(&c, NLOPT_GN_DIRECT_L, u, total / 3, t_end);
        for (size_t i = 0; i < n; i++)
            u[i] = ft__var_unit(&s->parameters[i], r->x[i]);
    }
    const nlopt_algorithm local = s->algorithm[0] ? nlopt_algorithm_from_string(s->algorithm)
                                  : n < 2        ? NLOPT_LN_SBPLX
                                                 : NLOPT_LN_BOBYQA;
    if (c.error == FT_OK && last != NLOPT_MAXTIME_REACHED && r->n_evaluations < total)
        last = fit_phase(&c, local, u, total - r->n_evaluations, t_end);
    r->stop = ft__stop_of(last);
    if (c.error != FT_OK)
        st = c.error;
    else if (last < 0 && last != NLOPT_ROUNDOFF_LIMITED)
        st = ft__fail(FT_ERR_NUMERIC, "fit: NLopt failed (%s)", nlopt_result_to_string(last));
    else
        st = fit_finish(&c);
    r->seconds = ft__now_seconds() - t0;
    free(c.r);
    if (st != FT_OK)
        ft_fit_result_free(r);
    return st;
}
