/* Variables of an optimisation or a fit: normalised coordinates, the key values a point sets,
 * quasi-random starts, checks of variables and of NLopt algorithm names. */
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <string.h>

#include "optimise/opt_internal.h"
#include "study/study_internal.h"
#include "util/error.h"

double ft__var_value(const ft_opt_variable *v, double u)
{
    if (u <= 0.0)
        return v->lower;
    if (u >= 1.0)
        return v->upper;
    return v->log ? v->lower * pow(v->upper / v->lower, u) : v->lower + u * (v->upper - v->lower);
}

double ft__var_unit(const ft_opt_variable *v, double x)
{
    const double u = v->log ? log(x / v->lower) / log(v->upper / v->lower)
                            : (x - v->lower) / (v->upper - v->lower);
    return u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
}

double ft__var_slope(const ft_opt_variable *v, double u)
{
    return v->log ? ft__var_value(v, u) * log(v->upper / v->lower) : v->upper - v->lower;
}

void ft__key_values(const ft_opt_variable *vars, size_t n_vars, const ft_opt_tie *ties,
                    size_t n_ties, const double *x, ft_override *ov, char (*values)[40])
{
    for (size_t i = 0; i < n_vars; i++) {
        ft__fmt_double(values[i], sizeof values[i], x[i]);
        ov[i].path = vars[i].path;
        ov[i].value = values[i];
    }
    for (size_t t = 0; t < n_ties; t++) {
        double v = ties[t].constant;
        for (size_t k = 0; k < ties[t].n_terms; k++)
            v += ties[t].coef[k] * x[ties[t].var[k]];
        ft__fmt_double(values[n_vars + t], sizeof values[0], v);
        ov[n_vars + t].path = ties[t].path;
        ov[n_vars + t].value = values[n_vars + t];
    }
}

double ft__halton(size_t i, size_t d)
{
    static const unsigned primes[16] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
    const double b = primes[d % 16];
    double f = 1.0, r = 0.0;
    for (size_t k = i; k > 0; k /= (size_t)b) {
        f /= b;
        r += f * (double)(k % (size_t)b);
    }
    return r;
}

ft_status ft__check_variables(const ft_opt_variable *v, size_t n, const char *what)
{
    if (n == 0 || n > FT_OPT_MAX_VARIABLES)
        return ft__fail(FT_ERR_INVALID, "%s: between 1 and %d variables (got %zu)", what,
                        FT_OPT_MAX_VARIABLES, n);
    for (size_t i = 0; i < n; i++) {
        if (!v[i].path[0])
            return ft__fail(FT_ERR_INVALID, "%s: variable %zu has no key path", what, i + 1);
        for (size_t j = 0; j < i; j++)
            if (!strcmp(v[i].path, v[j].path))
                return ft__fail(FT_ERR_INVALID, "%s: %s is named twice", what, v[i].path);
        if (!isfinite(v[i].lower) || !isfinite(v[i].upper) || !(v[i].lower < v[i].upper))
            return ft__fail(FT_ERR_INVALID, "%s: %s: the bounds must be finite with lower < upper "
                            "(got [%g, %g])", what, v[i].path, v[i].lower, v[i].upper);
        if (v[i].log && !(v[i].lower > 0.0))
            return ft__fail(FT_ERR_INVALID, "%s: %s: log needs bounds > 0 (got [%g, %g])", what,
                            v[i].path, v[i].lower, v[i].upper);
    }
    return FT_OK;
}

ft_status ft__nlopt_algorithm(const char *name, const char *what, int *alg)
{
    const int a = (int)nlopt_algorithm_from_string(name);
    if (a < 0 || a >= NLOPT_NUM_ALGORITHMS)
        return ft__fail(FT_ERR_INVALID, "%s: unknown NLopt algorithm %s (e.g. GN_DIRECT_L, "
                        "GN_ISRES, LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD)", what, name);
    /* derivative-based methods need gradients this module does not compute; meta-algorithms
     * (AUGLAG, G_MLSL) need a subsidiary one: only the plain derivative-free ones are taken */
    if (strncmp(name, "GN_", 3) != 0 && strncmp(name, "LN_", 3) != 0)
        return ft__fail(FT_ERR_INVALID, "%s: not a derivative-free global (GN_...) or local "
                        "(LN_...) NLopt algorithm: %s", what, name);
    *alg = a;
    return FT_OK;
}
