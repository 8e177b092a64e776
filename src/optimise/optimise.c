/* Design optimisation with NLopt (optimise.h: ft_optimise): a global search over the bounds,
 * then local searches from the study's values and quasi-random starts; the best feasible point
 * of all is the optimum (docs/theory-optimise.md). */
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "optimise/opt_internal.h"
#include "util/error.h"
#include "util/util.h"

typedef struct opt_ctx {
    const ft_optimise_spec *spec;
    const ft_study_source *src;
    ft_optimise_result *res;
    size_t cap;
    size_t phase;
    int global;                    /* the running phase is a global search                  */
    ft_status error;               /* the first failure of an evaluation                    */
    nlopt_opt opt;                 /* the running optimiser (to stop it)                    */
    double u[FT_OPT_MAX_VARIABLES]; /* the last evaluated point (normalised) and its values  */
    int cached;
    ft_opt_progress_fn progress;
    void *progress_user;
} opt_ctx;

/* The objective as minimised: negated for maximise, squared distance for a target. */
static double minimised(const ft_optimise_spec *s, double v)
{
    return s->target ? (v - s->target_value) * (v - s->target_value) : s->maximise ? -v : v;
}

static double constraint_violation(const ft_opt_constraint *c, double v)
{
    return c->kind == FT_CONSTRAINT_MAX ? v - c->bound : c->kind == FT_CONSTRAINT_MIN ? c->bound - v
                                                                                       : v - c->bound;
}

static int satisfied(const ft_opt_constraint *c, double v)
{
    /* the tolerance NLopt is given (1e-8) and, for equalities, what COBYLA reaches (1e-6) */
    const double g = constraint_violation(c, v), scale = fmax(1.0, fabs(c->bound));
    return isfinite(v) && (c->kind == FT_CONSTRAINT_EQUAL ? fabs(g) <= 1e-6 * scale
                                                          : g <= 1e-8 * scale);
}

static int record(opt_ctx *c, const ft_opt_evaluation *e)
{
    ft_optimise_result *r = c->res;
    ft_opt_evaluation *h = ft__reserve_one(r->history, r->n_evaluations, &c->cap, sizeof *h, 64);
    if (!h)
        return -1;
    r->history = h;
    r->history[r->n_evaluations++] = *e;
    return 0;
}

/* The best feasible evaluation so far (its index, or n_evaluations if none). */
static size_t best_index(const ft_optimise_result *r, const ft_optimise_spec *s)
{
    size_t best = r->n_evaluations;
    for (size_t i = 0; i < r->n_evaluations; i++) {
        const ft_opt_evaluation *e = &r->history[i];
        if (e->feasible && isfinite(e->objective)
            && (best == r->n_evaluations
                || minimised(s, e->objective) < minimised(s, r->history[best].objective)))
            best = i;
    }
    return best;
}

/* Evaluate the point u (normalised) once; later calls at the same u use the record. */
static const ft_opt_evaluation *evaluate(opt_ctx *c, const double *u)
{
    const ft_optimise_spec *s = c->spec;
    const size_t n = s->n_variables;
    if (c->cached && !memcmp(c->u, u, n * sizeof *u))
        return &c->res->history[c->res->n_evaluations - 1];
    ft_opt_evaluation e;
    memset(&e, 0, sizeof e);
    e.phase = c->phase;
    for (size_t i = 0; i < n; i++)
        e.x[i] = ft__var_value(&s->variables[i], u[i]);
    ft_override ov[FT_OPT_MAX_VARIABLES + FT_OPT_MAX_TIES];
    char values[FT_OPT_MAX_VARIABLES + FT_OPT_MAX_TIES][40];
    ft__key_values(s->variables, n, s->ties, s->n_ties, e.x, ov, values);
    ft__point p;
    ft_status st = ft__point_load(&p, c->src, ov, n + s->n_ties);
    if (st == FT_OK)
        st = ft__probe_eval(&p, &s->objective, &e.objective);
    e.feasible = st == FT_OK && isfinite(e.objective);
    for (size_t k = 0; st == FT_OK && k < s->n_constraints; k++) {
        const ft_opt_constraint *con = &s->constraints[k];
        if (con->linear) {
            e.constraint[k] = 0.0;
            for (size_t i = 0; i < n; i++)
                e.constraint[k] += con->coef[i] * e.x[i];
        } else {
            st = ft__probe_eval(&p, &con->probe, &e.constraint[k]);
        }
        e.feasible &= satisfied(con, e.constraint[k]);
    }
    ft__point_free(&p);
    if (st != FT_OK && c->error == FT_OK) {
        char msg[1024];
        snprintf(msg, sizeof msg, "%s", ft_errmsg());
        c->error = ft__fail(st, "optimise: evaluation %zu: %s", c->res->n_evaluations + 1, msg);
    }
    if (st != FT_OK || record(c, &e) != 0) {
        if (c->error == FT_OK)
            c->error = ft__fail(FT_ERR_NOMEM, "optimise: out of memory");
        nlopt_force_stop(c->opt);
        c->cached = 0;
        return NULL;
    }
    memcpy(c->u, u, n * sizeof *u);
    c->cached = 1;
    if (c->progress) {
        const size_t b = best_index(c->res, s);
        c->progress(c->res->n_evaluations,
                    b < c->res->n_evaluations ? c->res->history[b].objective : NAN,
                    c->progress_user);
    }
    return &c->res->history[c->res->n_evaluations - 1];
}

static double objective_fn(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    opt_ctx *c = data;
    const ft_opt_evaluation *e = evaluate(c, u);
    if (!e)
        return HUGE_VAL;
    if (isfinite(e->objective))
        return minimised(c->spec, e->objective);
    /* the figure does not exist here (no stopping band, ...): the worst a global search can
     * see; a local method gets a finite value above everything seen, to stay away */
    if (c->global)
        return HUGE_VAL;
    double worst = 0.0;
    for (size_t i = 0; i < c->res->n_evaluations; i++)
        if (isfinite(c->res->history[i].objective))
            worst = fmax(worst, fabs(minimised(c->spec, c->res->history[i].objective)));
    return 10.0 * (1.0 + worst);
}

typedef struct con_data {
    opt_ctx *ctx;
    size_t k;
} con_data;

static double constraint_fn(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    const con_data *d = data;
    const ft_opt_evaluation *e = evaluate(d->ctx, u);
    if (!e || !isfinite(e->constraint[d->k]))
        return 1.0; /* violated */
    return constraint_violation(&d->ctx->spec->constraints[d->k], e->constraint[d->k]);
}

/* One NLopt run of algorithm alg from u (in place) with at most max_eval evaluations. */
static nlopt_result run_phase(opt_ctx *c, int alg, double *u, size_t max_eval, double t_end)
{
    const ft_optimise_spec *s = c->spec;
    const unsigned n = (unsigned)s->n_variables;
    nlopt_opt opt = nlopt_create((nlopt_algorithm)alg, n);
    if (!opt) {
        c->error = ft__fail(FT_ERR_NOMEM, "optimise: out of memory");
        return NLOPT_OUT_OF_MEMORY;
    }
    c->opt = opt;
    c->global = strncmp(nlopt_algorithm_to_string((nlopt_algorithm)alg), "GN_", 3) == 0;
    con_data cd[FT_OPT_MAX_CONSTRAINTS];
    nlopt_set_lower_bounds1(opt, 0.0);
    nlopt_set_upper_bounds1(opt, 1.0);
    nlopt_set_min_objective(opt, objective_fn, c);
    nlopt_result r = NLOPT_SUCCESS;
    for (size_t k = 0; k < s->n_constraints && r > 0; k++) {
        cd[k] = (con_data){c, k};
        const double tol = 1e-8 * fmax(1.0, fabs(s->constraints[k].bound));
        r = s->constraints[k].kind == FT_CONSTRAINT_EQUAL
                ? nlopt_add_equality_constraint(opt, constraint_fn, &cd[k], tol)
                : nlopt_add_inequality_constraint(opt, constraint_fn, &cd[k], tol);
    }
    if (r < 0) {
        c->error = ft__fail(FT_ERR_INVALID, "optimise: %s does not take %s constraints",
                            nlopt_algorithm_to_string((nlopt_algorithm)alg),
                            s->constraints[0].kind == FT_CONSTRAINT_EQUAL ? "equality"
                                                                          : "inequality");
        nlopt_destroy(opt);
        return r;
    }
    nlopt_set_maxeval(opt, (int)max_eval);
    nlopt_set_xtol_rel(opt, s->xtol_rel > 0.0 ? s->xtol_rel : 1e-8);
    if (s->ftol_rel > 0.0) /* off by default: a flat objective must not end a search early */
        nlopt_set_ftol_rel(opt, s->ftol_rel);
    if (t_end > 0.0)
        nlopt_set_maxtime(opt, fmax(1e-3, t_end - ft__now_seconds()));
    nlopt_set_initial_step1(opt, 0.1);
    double f;
    r = nlopt_optimize(opt, u, &f);
    nlopt_destroy(opt);
    c->opt = NULL;
    c->cached = 0;
    return r;
}

ft_opt_stop ft__stop_of(int nlopt_status)
{
    const nlopt_result r = (nlopt_result)nlopt_status;
    return r == NLOPT_MAXEVAL_REACHED ? FT_OPT_MAX_EVALUATIONS
           : r == NLOPT_MAXTIME_REACHED ? FT_OPT_MAX_TIME
                                        : FT_OPT_CONVERGED;
}

const char *ft_opt_stop_name(ft_opt_stop stop)
{
    switch (stop) {
    case FT_OPT_CONVERGED: return "converged";
    case FT_OPT_MAX_EVALUATIONS: return "max_evaluations";
    case FT_OPT_MAX_TIME: return "max_time";
    }
    return "?";
}

ft_status ft_optimise_check(const ft_optimise_spec *s)
{
    ft__error_clear();
    ft_status st = ft__check_variables(s->variables, s->n_variables, "optimise");
    if (st != FT_OK)
        return st;
    if (s->n_ties > FT_OPT_MAX_TIES || s->n_constraints > FT_OPT_MAX_CONSTRAINTS)
        return ft__fail(FT_ERR_INVALID, "optimise: at most %d ties and %d constraints",
                        FT_OPT_MAX_TIES, FT_OPT_MAX_CONSTRAINTS);
    for (size_t t = 0; t < s->n_ties; t++)
        for (size_t k = 0; k < s->ties[t].n_terms; k++)
            if (s->ties[t].var[k] >= s->n_variables)
                return ft__fail(FT_ERR_INVALID, "optimise: tie %s names a variable that is not "
                                "one", s->ties[t].path);
    int alg;
    if (s->algorithm[0] && (st = ft__nlopt_algorithm(s->algorithm, "optimise", &alg)) != FT_OK)
        return st;
    if (s->local_algorithm[0] && strcmp(s->local_algorithm, "none") != 0
        && (st = ft__nlopt_algorithm(s->local_algorithm, "optimise", &alg)) != FT_OK)
        return st;
    if (s->local_algorithm[0] && strcmp(s->local_algorithm, "none") != 0
        && strncmp(s->local_algorithm, "LN_", 3) != 0)
        return ft__fail(FT_ERR_INVALID, "optimise: local_algorithm %s is not a local (LN_...) "
                        "algorithm", s->local_algorithm);
    return FT_OK;
}

void ft_optimise_result_free(ft_optimise_result *r)
{
    FT__FREE_AND_ZERO(r, r->history, r->optimum, r->values);
}

/* The algorithms the spec asks for, with the defaults: without constraints a global DIRECT-L
 * search then a BOBYQA polish (Sbplx for one variable: BOBYQA needs two), with constraints
 * COBYLA. */
static void algorithms(const ft_optimise_spec *s, int *global, int *local)
{
    const int constrained = s->n_constraints > 0;
    const char *loc = s->local_algorithm[0] ? s->local_algorithm
                      : constrained         ? "LN_COBYLA"
                      : s->n_variables < 2  ? "LN_SBPLX"
                                            : "LN_BOBYQA";
    *global = *local = -1;
    if (!s->algorithm[0]) {
        if (!constrained)
            *global = (int)NLOPT_GN_DIRECT_L;
    } else if (!strncmp(s->algorithm, "GN_", 3)) {
        *global = (int)nlopt_algorithm_from_string(s->algorithm);
    } else {
        loc = s->algorithm;
    }
    if (strcmp(loc, "none") != 0)
        *local = (int)nlopt_algorithm_from_string(loc);
}

static ft_status finish(const ft_optimise_spec *s, ft_optimise_result *r)
{
    r->best = best_index(r, s);
    if (r->best == r->n_evaluations)
        return ft__fail(FT_ERR_NUMERIC, "optimise: no feasible point in %zu evaluations (the "
                        "objective does not exist or a constraint is violated everywhere tried)",
                        r->n_evaluations);
    memcpy(r->x, r->history[r->best].x, sizeof r->x);
    r->objective = r->history[r->best].objective;
    const size_t nk = s->n_variables + s->n_ties;
    r->optimum = calloc(nk, sizeof *r->optimum);
    r->values = calloc(nk, sizeof *r->values);
    if (!r->optimum || !r->values)
        return ft__fail(FT_ERR_NOMEM, "optimise: out of memory");
    ft__key_values(s->variables, s->n_variables, s->ties, s->n_ties, r->x, r->optimum, r->values);
    r->n_optimum = nk;
    return FT_OK;
}

ft_status ft_optimise(const ft_optimise_spec *s, const ft_study_source *src,
                      ft_opt_progress_fn progress, void *progress_user, ft_optimise_result *r)
{
    memset(r, 0, sizeof *r);
    ft_status st = ft_optimise_check(s);
    if (st != FT_OK)
        return st;
    const double t0 = ft__now_seconds();
    const double t_end = s->max_time_s > 0.0 ? t0 + s->max_time_s : 0.0;
    r->n_variables = s->n_variables;
    r->n_constraints = s->n_constraints;
    opt_ctx c = {.spec = s, .src = src, .res = r, .progress = progress,
                 .progress_user = progress_user};
    int global, local;
    algorithms(s, &global, &local);
    const size_t total = s->max_evaluations ? s->max_evaluations : 200;
    const size_t starts = s->starts ? s->starts : 1;
    const size_t n = s->n_variables;
    snprintf(r->algorithms, sizeof r->algorithms, "%s%s%s",
             global >= 0 ? nlopt_algorithm_to_string((nlopt_algorithm)global) : "",
             global >= 0 && local >= 0 ? " + " : "",
             local >= 0 ? nlopt_algorithm_to_string((nlopt_algorithm)local) : "");
    nlopt_result last = NLOPT_SUCCESS;
    double u[FT_OPT_MAX_VARIABLES];
    if (global >= 0) {
        for (size_t i = 0; i < n; i++)
            u[i] = 0.5;
        last = run_phase(&c, global, u, local >= 0 ? total / 2 : total, t_end);
    }
    for (size_t k = 0; k < starts && local >= 0 && c.error == FT_OK && last != NLOPT_MAXTIME_REACHED;
         k++) {
        const size_t used = r->n_evaluations;
        if (used >= total)
            break;
        const size_t budget = (total - used) / (starts - k);
        const size_t b = best_index(r, s);
        for (size_t i = 0; i < n; i++) {
            const ft_opt_variable *v = &s->variables[i];
            /* after a global search the first local search polishes its best point */
            u[i] = k == 0 && b < r->n_evaluations ? ft__var_unit(v, r->history[b].x[i])
                   : k == 0 && isfinite(v->start) ? ft__var_unit(v, v->start)
                   : k == 0                       ? 0.5
                                                  : ft__halton(k, i);
        }
        c.phase = k + 1;
        last = run_phase(&c, local, u, budget, t_end);
    }
    r->stop = ft__stop_of(last);
    r->seconds = ft__now_seconds() - t0;
    if (c.error != FT_OK)
        st = c.error;
    else if (last < 0 && last != NLOPT_ROUNDOFF_LIMITED && last != NLOPT_FORCED_STOP)
        st = ft__fail(FT_ERR_NUMERIC, "optimise: NLopt failed (%s)", nlopt_result_to_string(last));
    else
        st = finish(s, r);
    if (st != FT_OK)
        ft_optimise_result_free(r);
    return st;
}
