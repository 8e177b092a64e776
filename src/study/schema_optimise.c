/* floqtrack — the study schema: the optimise: and fit: sections (docs/study-format.md,
 * docs/theory-optimise.md) into ft_optimise_spec / ft_fit_spec (optimise.h).
 *
 * A variable is a key path of the study; its bounds are checked here by the schema itself: the
 * study with the key at its lower and at its upper bound must be valid (so a bound outside the
 * key's allowed range, or a key path the study does not have, is refused with the schema's own
 * message before anything runs). Its start is the study's own value at that path. Measured data
 * files are read here, with their own file, line and column in every message.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/optimise.h"
#include "study/schema.h"
#include "util/util.h"

/* What a section needs of the whole study: the tree (starts, bound checks) and its path. */
typedef struct whole {
    const ft__ynode *root;
    ft_study *study;
} whole;

static ft_status scalar_number(ft__vctx *c, const ft__ynode *v, double *out)
{
    return ft__as_number(c, v, out);
}

/* The study's own value at a key path: NaN where the study does not write it (a default). */
static ft_status study_value(ft__vctx *c, const whole *w, const ft__ynode *key, double *out)
{
    const ft__ynode *v = ft__ytree_get(w->root, key->text);
    char got[64];
    *out = NAN;
    if (!v)
        return FT_OK;
    char *end = NULL;
    const double x = v->kind == FT__Y_SCALAR && !(v->flags & FT__YF_QUOTED) ? strtod(v->text, &end)
                                                                             : NAN;
    if (!end || *end || !isfinite(x))
        return ft__node_fail(c, key, "%s is not a number in the study (it is %s): only numeric "
                             "keys can be varied", key->text, ft__describe(v, got, sizeof got));
    *out = x;
    return FT_OK;
}

/* The study with key path at value must be a valid study (the schema's own rules). */
static ft_status check_value(ft__vctx *c, const whole *w, const ft__ynode *at, const char *path,
                             double value, const char *which)
{
    ft__ynode *copy = ft__ynode_copy(w->root, 0);
    char text[40];
    ft__fmt_double(text, sizeof text, value);
    ft__ynode *v = copy ? ft__yscalar_new(text, strlen(text), at->file, at->line, at->column) : NULL;
    if (!copy || !v) {
        ft__ynode_free(copy);
        ft__ynode_free(v);
        return FT_ERR_NOMEM;
    }
    /* the study without its sweep (a case's values are in the tree already); its search keys
     * stay, unread, so that a study without analyses stays valid */
    static const char *const drop[] = {"sweep", "compare"};
    for (size_t i = 0; i < 2; i++) {
        const long k = ft__ymap_find(copy, drop[i]);
        if (k >= 0)
            ft__ynode_free(ft__ymap_take(copy, (size_t)k));
    }
    ft_diag d;
    memset(&d, 0, sizeof d);
    ft_status st = ft__ytree_set(copy, path, v, at->file, at->line, at->column, &d);
    ft_study s;
    if (st == FT_OK
        && (st = ft__study_from_tree_search(copy, c->study_path, NULL, 0, &s, &d)) == FT_OK)
        ft__study_clear(&s);
    ft__ynode_free(copy);
    if (st == FT_ERR_NOMEM)
        return st;
    if (st != FT_OK)
        return ft__node_fail(c, at, "the study with %s = %s (the %s bound) is not valid: %s%s%s",
                             path, text, which, d.path, d.path[0] ? ": " : "", d.message);
    return FT_OK;
}

/* One variable: "path: [lower, upper]" or "path: {min, max, log}". */
static ft_status parse_variable(ft__vctx *c, const whole *w, const ft__ynode *key,
                                const ft__ynode *v, ft_opt_variable *var)
{
    static const ft__key keys[] = {{"min", FT__K_NUMBER, offsetof(ft_opt_variable, lower), 1,
                                    FT__R_ANY, 0, 0, " (the lower bound)", NULL},
                                   {"max", FT__K_NUMBER, offsetof(ft_opt_variable, upper), 1,
                                    FT__R_ANY, 0, 0, " (the upper bound)", NULL},
                                   {"log", FT__K_BOOL, offsetof(ft_opt_variable, log), 0, 0, 0, 0,
                                    NULL, NULL}};
    size_t bad = 0;
    const char *why = NULL;
    char got[64];
    if (ft__ypath_check(key->text, &bad, &why) != 0)
        return ft__node_fail(c, key, "not a key path: %s", why);
    if (key->len >= sizeof var->path)
        return ft__node_fail(c, key, "key path too long");
    memcpy(var->path, key->text, key->len + 1);
    ft_status st;
    if (v->kind == FT__Y_SEQ) {
        if (v->n != 2)
            return ft__node_fail(c, v, "expected [lower, upper] (got %zu values)", v->n);
        if ((st = scalar_number(c, v->items[0], &var->lower)) != FT_OK ||
            (st = scalar_number(c, v->items[1], &var->upper)) != FT_OK)
            return st;
    } else if (v->kind == FT__Y_MAP) {
        if ((st = ft__check_keys(c, v, keys, 3)) != FT_OK ||
            (st = ft__read_keys(c, v, keys, 3, var)) != FT_OK)
            return st;
    } else {
        return ft__node_fail(c, v, "expected [lower, upper] or {min, max, log} (got %s)",
                             ft__describe(v, got, sizeof got));
    }
    if (!(var->lower < var->upper))
        return ft__node_fail(c, v, "the bounds must have lower < upper (got [%g, %g])", var->lower,
                             var->upper);
    if (var->log && !(var->lower > 0.0))
        return ft__node_fail(c, v, "log needs bounds > 0 (got [%g, %g])", var->lower, var->upper);
    if ((st = study_value(c, w, key, &var->start)) != FT_OK)
        return st;
    if (isfinite(var->start) && (var->start < var->lower || var->start > var->upper))
        var->start = NAN; /* outside the bounds: the search starts in the middle */
    if ((st = check_value(c, w, v, var->path, var->lower, "lower")) != FT_OK)
        return st;
    return check_value(c, w, v, var->path, var->upper, "upper");
}

/* A mapping of key paths to bounds. */
static ft_status parse_variables(ft__vctx *c, const whole *w, const ft__ynode *n,
                                 ft_opt_variable *vars, size_t *nv)
{
    ft_status st;
    if ((st = ft__want_map(c, n, " {key.path: [lower, upper], ...}")) != FT_OK)
        return st;
    if (n->n == 0 || n->n > FT_OPT_MAX_VARIABLES)
        return ft__node_fail(c, n, "expected 1 to %d key paths (got %zu)", FT_OPT_MAX_VARIABLES,
                             n->n);
    for (size_t i = 0; i < n->n; i++) {
        const size_t mark = ft__push_key(c, n->keys[i]->text);
        st = parse_variable(c, w, n->keys[i], n->items[i], &vars[i]);
        ft__pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    *nv = n->n;
    return FT_OK;
}

/* The mapping of key paths to bounds under key (variables, parameters) of the section n. */
static ft_status section_variables(ft__vctx *c, const whole *w, const ft__ynode *n,
                                   const char *key, ft_opt_variable *vars, size_t *nv)
{
    const size_t mark = ft__push_key(c, key);
    const ft_status st = parse_variables(c, w, ft__ymap_get(n, key), vars, nv);
    ft__pop(c, mark);
    return st;
}

/* That mapping is missing from the section n. */
static ft_status missing_variables(ft__vctx *c, const ft__ynode *n, const char *key)
{
    return ft__key_fail(c, n, key, "missing required key ({key.path: [lower, upper], ...})");
}

static int variable_index(const ft_opt_variable *vars, size_t nv, const char *path)
{
    for (size_t i = 0; i < nv; i++)
        if (!strcmp(vars[i].path, path))
            return (int)i;
    return -1;
}

/* A linear form {key.path: coefficient, ...} over the variables (and, for a tie, constant). */
static ft_status parse_linear(ft__vctx *c, const ft__ynode *n, const ft_opt_variable *vars,
                              size_t nv, int with_constant, double *constant, size_t *terms,
                              size_t *var, double *coef)
{
    ft_status st;
    char names[512] = "";
    for (size_t i = 0; i < nv; i++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
                 vars[i].path);
    if ((st = ft__want_map(c, n, " {key.path: coefficient, ...}")) != FT_OK)
        return st;
    for (size_t i = 0; i < n->n; i++) {
        const ft__ynode *k = n->keys[i];
        double x;
        const size_t mark = ft__push_key(c, k->text);
        st = scalar_number(c, n->items[i], &x);
        ft__pop(c, mark);
        if (st != FT_OK)
            return st;
        if (with_constant && !strcmp(k->text, "constant")) {
            *constant = x;
            continue;
        }
        const int vi = variable_index(vars, nv, k->text);
        if (vi < 0)
            return ft__node_fail(c, k, "%s is not a variable (expected %s%s)", k->text,
                                 with_constant ? "constant or " : "", names);
        var[*terms] = (size_t)vi;
        coef[*terms] = x;
        ++*terms;
    }
    return FT_OK;
}

static ft_status parse_ties(ft__vctx *c, const whole *w, const ft__ynode *n, ft_optimise_spec *s)
{
    ft_status st;
    if ((st = ft__want_map(c, n, " {key.path: {constant: c, variable.path: coefficient}}")) !=
        FT_OK)
        return st;
    if (n->n > FT_OPT_MAX_TIES)
        return ft__node_fail(c, n, "at most %d tied keys (got %zu)", FT_OPT_MAX_TIES, n->n);
    for (size_t i = 0; i < n->n; i++) {
        ft_opt_tie *t = &s->ties[i];
        const ft__ynode *k = n->keys[i];
        size_t bad;
        const char *why;
        const size_t mark = ft__push_key(c, k->text);
        if (ft__ypath_check(k->text, &bad, &why) != 0)
            st = ft__node_fail(c, k, "not a key path: %s", why);
        else if (variable_index(s->variables, s->n_variables, k->text) >= 0)
            st = ft__node_fail(c, k, "%s is a variable: a key is either searched or tied",
                               k->text);
        else if (k->len >= sizeof t->path)
            st = ft__node_fail(c, k, "key path too long");
        else
            st = parse_linear(c, n->items[i], s->variables, s->n_variables, 1, &t->constant,
                              &t->n_terms, t->var, t->coef);
        double dummy;
        if (st == FT_OK)
            st = study_value(c, w, k, &dummy);
        ft__pop(c, mark);
        if (st != FT_OK)
            return st;
        memcpy(t->path, k->text, k->len + 1);
    }
    s->n_ties = n->n;
    return FT_OK;
}

/* ---- probes ---------------------------------------------------------------------------- */

static const char *const probe_keys[] = {"decay_at", "receptance_at", "decay_rate",
                                         "stop_width_at"};

/* A figure name of the catalogue (a pattern's <f> stands for any text). */
static int is_figure(const char *name)
{
    size_t n;
    const ft_figure_entry *cat = ft_figure_catalogue(&n);
    for (size_t i = 0; i < n; i++) {
        const char *p = cat[i].pattern, *hole = strstr(p, "<f>");
        if (hole ? !strncmp(name, p, (size_t)(hole - p)) && strlen(name) > strlen(p) - 3
                       && !strcmp(name + strlen(name) - strlen(hole + 3), hole + 3)
                 : !strcmp(name, p))
            return 1;
    }
    return 0;
}

static ft_status parse_figure_name(ft__vctx *c, const ft__ynode *v, ft_probe *p)
{
    char got[64];
    if (v->kind != FT__Y_SCALAR || (v->flags & FT__YF_QUOTED) || v->len == 0)
        return ft__node_fail(c, v, "expected a figure name (got %s)",
                             ft__describe(v, got, sizeof got));
    if (!is_figure(v->text) || v->len >= sizeof p->figure)
        return ft__node_fail(c, v, "unknown figure %s (floqtrack figures lists them, e.g. "
                             "bands.pp_stop_width_hz, receptance.pp_peak_m_per_n)", v->text);
    p->kind = FT_PROBE_FIGURE;
    memcpy(p->figure, v->text, v->len + 1);
    return FT_OK;
}

/* {decay_at: {f_hz}}, {receptance_at: {f_hz, at, response_at}}, {decay_rate: {bands: [lo, hi]}},
 * {stop_width_at: {f_hz}}: the probe under key k of map n. */
static ft_status parse_probe_args(ft__vctx *c, int kind, const ft__ynode *v, ft_probe *p)
{
    static const ft__key f_keys[] = {{"f_hz", FT__K_NUMBER, offsetof(ft_probe, f_hz), 1,
                                      FT__R_POS, 0, 0, " (the frequency, Hz)", NULL},
                                     FT__OTHER("at"),
                                     {"response_at", FT__K_NUMBER, offsetof(ft_probe, response_offset),
                                      0, FT__R_ANY, 0, 0, NULL, NULL}};
    static const ft__key band_keys[] = {FT__OTHER("bands")};
    ft_status st;
    p->at.kind = FT_POS_SUPPORT;
    if ((st = ft__want_map(c, v, kind == FT_PROBE_DECAY_RATE ? " {bands: [f_lo, f_hi]}"
                                                              : " {f_hz, ...}")) != FT_OK)
        return st;
    if (kind == FT_PROBE_DECAY_RATE) {
        double b[2];
        size_t nb = 0;
        const ft__number_list bl = {2, 2, 0.0, 1, 1e6, "band centres in Hz", "not a frequency"};
        if ((st = ft__check_keys(c, v, band_keys, 1)) != FT_OK)
            return st;
        if (!ft__ymap_get(v, "bands"))
            return ft__key_fail(c, v, "bands", "missing required key (the lowest and highest "
                                "one-third octave band centres, Hz, e.g. [500, 2000])");
        if ((st = ft__read_number_list(c, v, "bands", &bl, b, &nb)) != FT_OK)
            return st;
        if (!(b[0] <= b[1]))
            return ft__key_fail(c, v, "bands", "expected [lowest, highest] band centre (got "
                                "[%g, %g])", b[0], b[1]);
        p->f_hz = b[0];
        p->f_hi_hz = b[1];
        return FT_OK;
    }
    const size_t nk = kind == FT_PROBE_RECEPTANCE_AT ? 3 : 1;
    if ((st = ft__check_keys(c, v, f_keys, nk)) != FT_OK ||
        (st = ft__read_keys(c, v, f_keys, nk, p)) != FT_OK)
        return st;
    if (kind == FT_PROBE_RECEPTANCE_AT)
        st = ft__section(c, v, "at", ft__parse_position, &p->at, NULL);
    return st;
}

/* A figure: a name, or a one-key mapping holding a probe. */
static ft_status parse_probe(ft__vctx *c, const ft__ynode *v, ft_probe *p)
{
    if (v->kind != FT__Y_MAP)
        return parse_figure_name(c, v, p);
    if (v->n != 1)
        return ft__node_fail(c, v, "expected a figure name or one of {decay_at: ...}, "
                             "{receptance_at: ...}, {decay_rate: ...}, {stop_width_at: ...}");
    for (int k = 0; k < 4; k++)
        if (!strcmp(v->keys[0]->text, probe_keys[k])) {
            p->kind = (ft_probe_kind)(k + 1);
            const size_t mark = ft__push_key(c, probe_keys[k]);
            const ft_status st = parse_probe_args(c, k + 1, v->items[0], p);
            ft__pop(c, mark);
            return st;
        }
    return ft__node_fail(c, v->keys[0], "unknown figure %s (expected a figure name or decay_at, "
                         "receptance_at, decay_rate, stop_width_at)", v->keys[0]->text);
}

/* objective: {minimise: F} | {maximise: F} | {target: F, value: V} */
static ft_status parse_objective(ft__vctx *c, const ft__ynode *n, void *spec)
{
    static const ft__key keys[] = {FT__OTHER("minimise"), FT__OTHER("maximise"),
                                   FT__OTHER("target"), FT__OTHER("value")};
    ft_optimise_spec *s = spec;
    ft_status st;
    if ((st = ft__want_map(c, n, " {minimise: FIGURE} or {maximise: FIGURE}")) != FT_OK ||
        (st = ft__check_keys(c, n, keys, 4)) != FT_OK)
        return st;
    const int has_min = ft__ymap_get(n, "minimise") != NULL,
              has_max = ft__ymap_get(n, "maximise") != NULL,
              has_tgt = ft__ymap_get(n, "target") != NULL;
    if (has_min + has_max + has_tgt != 1)
        return ft__node_fail(c, n, "expected exactly one of minimise, maximise, target");
    const char *key = has_min ? "minimise" : has_max ? "maximise" : "target";
    s->maximise = has_max;
    s->target = has_tgt;
    if ((st = ft__section(c, n, key, (ft__section_fn)parse_probe, &s->objective, NULL)) != FT_OK)
        return st;
    if (has_tgt && !ft__ymap_get(n, "value"))
        return ft__key_fail(c, n, "value", "missing required key (the target value of the "
                            "figure)");
    if (!has_tgt && ft__ymap_get(n, "value"))
        return ft__key_fail(c, n, "value", "value belongs to a target");
    return has_tgt ? ft__num_key(c, n, "value", 1, FT__R_ANY, &s->target_value, NULL, NULL) : FT_OK;
}

static ft_status parse_constraint(ft__vctx *c, const ft__ynode *n, ft_optimise_spec *s,
                                  ft_opt_constraint *con)
{
    static const ft__key keys[] = {FT__OTHER("figure"),        FT__OTHER("decay_at"),
                                   FT__OTHER("receptance_at"), FT__OTHER("decay_rate"),
                                   FT__OTHER("stop_width_at"), FT__OTHER("linear"),
                                   FT__OTHER("max"),           FT__OTHER("min"),
                                   FT__OTHER("equals")};
    ft_status st;
    if ((st = ft__want_map(c, n, " {figure: NAME, max: VALUE}")) != FT_OK ||
        (st = ft__check_keys(c, n, keys, 9)) != FT_OK)
        return st;
    int what = 0, bound = 0;
    for (size_t i = 0; i < 6; i++)
        what += ft__ymap_get(n, keys[i].name) != NULL;
    for (size_t i = 6; i < 9; i++)
        bound += ft__ymap_get(n, keys[i].name) != NULL;
    if (what != 1)
        return ft__node_fail(c, n, "expected exactly one of figure, decay_at, receptance_at, "
                             "decay_rate, stop_width_at, linear");
    if (bound != 1)
        return ft__node_fail(c, n, "expected exactly one of max, min, equals");
    const char *bk = ft__ymap_get(n, "max") ? "max" : ft__ymap_get(n, "min") ? "min" : "equals";
    con->kind = !strcmp(bk, "max") ? FT_CONSTRAINT_MAX
                : !strcmp(bk, "min") ? FT_CONSTRAINT_MIN
                                     : FT_CONSTRAINT_EQUAL;
    if ((st = ft__num_key(c, n, bk, 1, FT__R_ANY, &con->bound, NULL, NULL)) != FT_OK)
        return st;
    if (ft__ymap_get(n, "figure"))
        return ft__section(c, n, "figure", (ft__section_fn)parse_figure_name, &con->probe, NULL);
    if (ft__ymap_get(n, "linear")) {
        size_t terms = 0, var[FT_OPT_MAX_VARIABLES];
        double coef[FT_OPT_MAX_VARIABLES], constant = 0.0;
        const size_t mark = ft__push_key(c, "linear");
        st = parse_linear(c, ft__ymap_get(n, "linear"), s->variables, s->n_variables, 0, &constant,
                          &terms, var, coef);
        ft__pop(c, mark);
        con->linear = 1;
        for (size_t k = 0; k < terms; k++)
            con->coef[var[k]] += coef[k];
        return st;
    }
    /* a probe: the constraint mapping without its bound is the probe's one-key mapping */
    for (int k = 0; k < 4; k++)
        if (ft__ymap_get(n, probe_keys[k])) {
            con->probe.kind = (ft_probe_kind)(k + 1);
            const size_t mark = ft__push_key(c, probe_keys[k]);
            st = parse_probe_args(c, k + 1, ft__ymap_get(n, probe_keys[k]), &con->probe);
            ft__pop(c, mark);
        }
    return st;
}

static ft_status parse_constraints(ft__vctx *c, const ft__ynode *n, ft_optimise_spec *s)
{
    char got[64];
    if (n->kind != FT__Y_SEQ)
        return ft__node_fail(c, n, "expected a list of constraints (got %s)",
                             ft__describe(n, got, sizeof got));
    if (n->n > FT_OPT_MAX_CONSTRAINTS)
        return ft__node_fail(c, n, "at most %d constraints (got %zu)", FT_OPT_MAX_CONSTRAINTS,
                             n->n);
    for (size_t i = 0; i < n->n; i++) {
        const size_t mark = ft__push_index(c, i);
        const ft_status st = parse_constraint(c, n->items[i], s, &s->constraints[i]);
        ft__pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    s->n_constraints = n->n;
    return FT_OK;
}

/* algorithm names: NLopt's derivative-free ones (checked by the library's own rule) */
static ft_status parse_algorithm(ft__vctx *c, const ft__ynode *v, char *out, size_t cap,
                                 int allow_none)
{
    char got[64];
    if (v->kind != FT__Y_SCALAR || v->len == 0 || v->len >= cap)
        return ft__node_fail(c, v, "expected an NLopt algorithm name such as GN_DIRECT_L or "
                             "LN_BOBYQA (got %s)", ft__describe(v, got, sizeof got));
    memcpy(out, v->text, v->len + 1);
    if (allow_none && !strcmp(out, "none"))
        return FT_OK;
    ft_optimise_spec probe;
    memset(&probe, 0, sizeof probe);
    probe.n_variables = 1;
    snprintf(probe.variables[0].path, sizeof probe.variables[0].path, "x");
    probe.variables[0].upper = 1.0;
    memcpy(probe.algorithm, out, v->len + 1);
    if (ft_optimise_check(&probe) != FT_OK)
        return ft__node_fail(c, v, "%s", ft_errmsg() + strlen("optimise: "));
    return FT_OK;
}

static const ft__key search_keys[] = {
    {"max_evaluations", FT__K_COUNT, 0, 0, 0, 1, 10000000, NULL, NULL},
    {"max_time", FT__K_NUMBER, 0, 0, FT__R_POS, 0, 0, NULL, NULL},
    {"xtol_rel", FT__K_NUMBER, 0, 0, FT__R_NONNEG, 0, 0, NULL, NULL},
};

static ft_status search_limits(ft__vctx *c, const ft__ynode *n, size_t *max_eval, double *max_time,
                               double *xtol)
{
    long long me = 0;
    int present = 0;
    ft_status st = ft__int_key(c, n, "max_evaluations", 1, 10000000, &me, &present);
    if (st == FT_OK && present)
        *max_eval = (size_t)me;
    if (st == FT_OK)
        st = ft__num_key(c, n, "max_time", 0, FT__R_POS, max_time, NULL, NULL);
    if (st == FT_OK)
        st = ft__num_key(c, n, "xtol_rel", 0, FT__R_NONNEG, xtol, NULL, NULL);
    return st;
}

ft_status ft__parse_optimise(ft__vctx *c, const ft__ynode *n, void *arg)
{
    static const ft__key keys[] = {FT__OTHER("variables"),  FT__OTHER("tied"),
                                   FT__OTHER("objective"),  FT__OTHER("constraints"),
                                   FT__OTHER("algorithm"),  FT__OTHER("local_algorithm"),
                                   FT__OTHER("max_evaluations"), FT__OTHER("max_time"),
                                   FT__OTHER("xtol_rel"),   FT__OTHER("ftol_rel"),
                                   FT__OTHER("starts")};
    whole *w = arg;
    ft_status st;
    (void)search_keys;
    if ((st = ft__want_map(c, n, " {variables, objective, ...}")) != FT_OK ||
        (st = ft__check_keys(c, n, keys, FT__NKEYS(keys))) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "variables"))
        return missing_variables(c, n, "variables");
    if (!ft__ymap_get(n, "objective"))
        return ft__key_fail(c, n, "objective", "missing required key ({minimise: FIGURE} or "
                            "{maximise: FIGURE})");
    ft_optimise_spec *s = calloc(1, sizeof *s);
    if (!s)
        return FT_ERR_NOMEM;
    w->study->optimise = s;
    st = section_variables(c, w, n, "variables", s->variables, &s->n_variables);
    if (st == FT_OK && ft__ymap_get(n, "tied")) {
        const size_t mark = ft__push_key(c, "tied");
        st = parse_ties(c, w, ft__ymap_get(n, "tied"), s);
        ft__pop(c, mark);
    }
    if (st == FT_OK)
        st = ft__section(c, n, "objective", parse_objective, s, NULL);
    if (st == FT_OK && ft__ymap_get(n, "constraints")) {
        const size_t mark = ft__push_key(c, "constraints");
        st = parse_constraints(c, ft__ymap_get(n, "constraints"), s);
        ft__pop(c, mark);
    }
    if (st == FT_OK && ft__ymap_get(n, "algorithm")) {
        const size_t mark = ft__push_key(c, "algorithm");
        st = parse_algorithm(c, ft__ymap_get(n, "algorithm"), s->algorithm, sizeof s->algorithm, 0);
        ft__pop(c, mark);
    }
    if (st == FT_OK && ft__ymap_get(n, "local_algorithm")) {
        const size_t mark = ft__push_key(c, "local_algorithm");
        st = parse_algorithm(c, ft__ymap_get(n, "local_algorithm"), s->local_algorithm,
                             sizeof s->local_algorithm, 1);
        if (st == FT_OK && strcmp(s->local_algorithm, "none") != 0
            && strncmp(s->local_algorithm, "LN_", 3) != 0)
            st = ft__node_fail(c, ft__ymap_get(n, "local_algorithm"),
                               "a local polish is a local (LN_...) algorithm or none");
        ft__pop(c, mark);
    }
    long long starts = 0;
    int has_starts = 0;
    if (st == FT_OK)
        st = search_limits(c, n, &s->max_evaluations, &s->max_time_s, &s->xtol_rel);
    if (st == FT_OK)
        st = ft__num_key(c, n, "ftol_rel", 0, FT__R_NONNEG, &s->ftol_rel, NULL, NULL);
    if (st == FT_OK)
        st = ft__int_key(c, n, "starts", 1, 1000, &starts, &has_starts);
    if (st == FT_OK && has_starts)
        s->starts = (size_t)starts;
    return st;
}

/* ---- fit -------------------------------------------------------------------------------- */

/* A measured data file (its rows inside [f_min, f_max]): the header says what it holds. */
typedef struct data_file {
    const char *path;        /* resolved */
    const ft__ynode *at;     /* the file key's value, for messages about the file as a whole */
} data_file;

static ft_status data_fail(ft__vctx *c, const char *file, int line, int column, const char *fmt,
                           ...) FT__PRINTF(5, 6);
static ft_status data_fail(ft__vctx *c, const char *file, int line, int column, const char *fmt,
                           ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft__diag_vset(c->diag, file, line, column, c->path, fmt, ap);
    va_end(ap);
    return FT_ERR_STUDY;
}

/* The column layouts a measured file may have. */
enum { DATA_REIM = 0, DATA_ABSPHASE = 1, DATA_DECAY = 2 };
static const char *const layouts[3] = {"f_hz,re_m_per_n,im_m_per_n", "f_hz,abs_m_per_n,phase_deg",
                                       "f_hz,decay_db_per_m"};

/* Read the measured file into m, keeping the rows with f_min <= f <= f_max. */
static ft_status read_measured(ft__vctx *c, const data_file *df, double f_min, double f_max,
                               ft_measured *m)
{
    char why[128], line[4096];
    FILE *f = ft__fopen_data(df->path, FT__DATA_MAX_BYTES, why, sizeof why);
    if (!f)
        return ft__node_fail(c, df->at, "cannot read the measured data %s: %s (a regular CSV file "
                             "of at most %zu MiB)", df->path, why, FT__DATA_MAX_BYTES >> 20);
    ft_status st = FT_OK;
    int layout = -1, lineno = 0;
    size_t cap = 0, total = 0;
    double prev_f = -HUGE_VAL;
    while (st == FT_OK && fgets(line, sizeof line, f)) {
        lineno++;
        size_t len = strlen(line);
        if ((total += len) > FT__DATA_MAX_BYTES || (len == sizeof line - 1 && line[len - 1] != '\n')) {
            st = data_fail(c, df->path, lineno, 1, "line too long or file too large");
            break;
        }
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
            line[--len] = '\0';
        if (lineno == 1) {
            for (int k = 0; k < 3; k++)
                if (!strcmp(line, layouts[k]))
                    layout = k;
            if (layout < 0) {
                char excerpt[64];
                st = data_fail(c, df->path, 1, 1, "expected the columns %s or %s (a receptance) "
                               "or %s (a decay rate) (got %s)", layouts[0], layouts[1],
                               layouts[2], ft__excerpt(excerpt, sizeof excerpt, line, len));
            }
            continue;
        }
        if (len == 0)
            continue;
        const int ncol = layout == DATA_DECAY ? 2 : 3;
        double v[3];
        const char *p = line;
        for (int k = 0; k < ncol && st == FT_OK; k++) {
            char *end;
            v[k] = strtod(p, &end);
            const int sep_ok = k + 1 < ncol ? *end == ',' : *end == '\0';
            if (end == p || !isfinite(v[k])) {
                char excerpt[64];
                const char *e = strchr(p, ',');
                const size_t el = e ? (size_t)(e - p) : strlen(p);
                st = data_fail(c, df->path, lineno, (int)(p - line) + 1,
                               "expected a finite number (got %s)",
                               ft__excerpt(excerpt, sizeof excerpt, p, el));
            } else if (!sep_ok) {
                st = data_fail(c, df->path, lineno, (int)(end - line) + 1,
                               "expected %d comma-separated numbers per row (%s)", ncol,
                               layouts[layout]);
            }
            p = end + 1;
        }
        if (st != FT_OK)
            break;
        if (!(v[0] > 0.0) || !(v[0] > prev_f)) {
            st = data_fail(c, df->path, lineno, 1, "frequencies must be > 0 and increase from row "
                           "to row (got %g after %g)", v[0], prev_f);
            break;
        }
        prev_f = v[0];
        if (layout == DATA_DECAY && !(v[1] > 0.0)) {
            st = data_fail(c, df->path, lineno, (int)(strchr(line, ',') - line) + 2,
                           "a decay rate is > 0 dB/m (got %g)", v[1]);
            break;
        }
        const double complex a = layout == DATA_REIM ? v[1] + I * v[2]
                                 : layout == DATA_ABSPHASE ? v[1] * cexp(I * v[2] * M_PI / 180.0)
                                                           : 0.0;
        if (layout != DATA_DECAY && !(cabs(a) > 0.0)) {
            st = data_fail(c, df->path, lineno, 1, "a receptance of 0 m/N cannot be fitted in log "
                           "magnitude and phase");
            break;
        }
        if (v[0] < f_min || v[0] > f_max)
            continue;
        if (m->n == cap) {
            cap = cap ? 2 * cap : 256;
            double *ff = realloc(m->f_hz, cap * sizeof *ff);
            if (ff)
                m->f_hz = ff;
            void *vv = ff ? realloc(layout == DATA_DECAY ? (void *)m->decay_db_per_m
                                                         : (void *)m->receptance,
                                    cap * (layout == DATA_DECAY ? sizeof(double)
                                                                : sizeof(double complex)))
                          : NULL;
            if (!vv) {
                st = FT_ERR_NOMEM;
                break;
            }
            if (layout == DATA_DECAY)
                m->decay_db_per_m = vv;
            else
                m->receptance = vv;
        }
        m->f_hz[m->n] = v[0];
        if (layout == DATA_DECAY)
            m->decay_db_per_m[m->n] = v[1];
        else
            m->receptance[m->n] = a;
        m->n++;
    }
    if (st == FT_OK && ferror(f))
        st = ft__node_fail(c, df->at, "cannot read the measured data %s", df->path);
    fclose(f);
    if (st == FT_OK && layout < 0)
        st = data_fail(c, df->path, 1, 1, "empty file (expected a header %s, %s or %s and rows)",
                       layouts[0], layouts[1], layouts[2]);
    if (st == FT_OK && m->n == 0)
        st = ft__node_fail(c, df->at, "%s holds no rows between %g and %g Hz", df->path, f_min,
                           f_max);
    m->kind = layout == DATA_DECAY ? FT_MEASURED_DECAY_RATE : FT_MEASURED_RECEPTANCE;
    return st;
}

/* One measured data set: {file, load_at, response_at, f_min, f_max, weight}. */
static ft_status parse_measured_entry(ft__vctx *c, const ft__ynode *n, ft_measured *m)
{
    static const ft__key keys[] = {
        FT__OTHER("file"), FT__OTHER("load_at"),
        {"response_at", FT__K_NUMBER, offsetof(ft_measured, response_offset), 0, FT__R_ANY, 0, 0,
         NULL, NULL},
        FT__OTHER("f_min"), FT__OTHER("f_max"),
        {"weight", FT__K_NUMBER, offsetof(ft_measured, weight), 0, FT__R_POS, 0, 0, NULL, NULL}};
    ft_status st;
    m->load_at.kind = FT_POS_SUPPORT;
    if ((st = ft__want_map(c, n, " {file, load_at, response_at, ...}")) != FT_OK ||
        (st = ft__check_keys(c, n, keys, FT__NKEYS(keys))) != FT_OK ||
        (st = ft__read_keys(c, n, keys, FT__NKEYS(keys), m)) != FT_OK ||
        (st = ft__section(c, n, "load_at", ft__parse_position, &m->load_at, NULL)) != FT_OK)
        return st;
    double f_min = 0.0, f_max = HUGE_VAL;
    if ((st = ft__num_key(c, n, "f_min", 0, FT__R_NONNEG, &f_min, NULL, NULL)) != FT_OK ||
        (st = ft__num_key(c, n, "f_max", 0, FT__R_POS, &f_max, NULL, NULL)) != FT_OK)
        return st;
    if (!(f_min < f_max))
        return ft__key_fail(c, n, "f_max", "must be above f_min (got %g <= %g)", f_max, f_min);
    const ft__ynode *v = ft__ymap_get(n, "file");
    if (!v)
        return ft__key_fail(c, n, "file", "missing required key (a CSV file of measured data)");
    const size_t mark = ft__push_key(c, "file");
    char path[4096];
    if ((st = ft__data_path(c, v, "measured data", path, sizeof path)) == FT_OK) {
        if (v->len >= sizeof m->file) {
            st = ft__node_fail(c, v, "file name too long");
        } else {
            memcpy(m->file, v->text, v->len + 1);
            const data_file df = {path, v};
            st = read_measured(c, &df, f_min, f_max, m);
        }
    }
    ft__pop(c, mark);
    if (st == FT_OK && m->kind == FT_MEASURED_DECAY_RATE
        && (ft__ymap_get(n, "load_at") || ft__ymap_get(n, "response_at")))
        st = ft__node_fail(c, n, "load_at and response_at belong to a receptance: a decay rate is "
                           "measured by EN 15461 from mid-span");
    return st;
}

static void free_measured(ft_fit_spec *f)
{
    for (size_t d = 0; d < FT_FIT_MAX_DATA; d++) {
        free(f->data[d].f_hz);
        free(f->data[d].receptance);
        free(f->data[d].decay_db_per_m);
    }
}

ft_status ft__parse_fit(ft__vctx *c, const ft__ynode *n, void *arg)
{
    static const ft__key keys[] = {FT__OTHER("parameters"), FT__OTHER("measured"),
                                   FT__OTHER("global"),     FT__OTHER("algorithm"),
                                   FT__OTHER("max_evaluations"), FT__OTHER("max_time"),
                                   FT__OTHER("xtol_rel")};
    static const ft__key global_key[] = {{"global", FT__K_BOOL, offsetof(ft_fit_spec, global), 0,
                                          0, 0, 0, NULL, NULL}};
    whole *w = arg;
    ft_status st;
    char got[64];
    if ((st = ft__want_map(c, n, " {parameters, measured, ...}")) != FT_OK ||
        (st = ft__check_keys(c, n, keys, FT__NKEYS(keys))) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "parameters"))
        return missing_variables(c, n, "parameters");
    const ft__ynode *meas = ft__ymap_get(n, "measured");
    if (!meas)
        return ft__key_fail(c, n, "measured", "missing required key (a list of {file, ...})");
    ft_fit_spec *f = calloc(1, sizeof *f);
    if (!f)
        return FT_ERR_NOMEM;
    w->study->fit = f;
    st = section_variables(c, w, n, "parameters", f->parameters, &f->n_parameters);
    size_t mark = ft__push_key(c, "measured");
    if (st == FT_OK && (meas->kind != FT__Y_SEQ || meas->n == 0 || meas->n > FT_FIT_MAX_DATA))
        st = ft__node_fail(c, meas, "expected a list of 1 to %d measured data sets (got %s)",
                           FT_FIT_MAX_DATA, ft__describe(meas, got, sizeof got));
    for (size_t i = 0; st == FT_OK && i < meas->n; i++) {
        const size_t m2 = ft__push_index(c, i);
        st = parse_measured_entry(c, meas->items[i], &f->data[i]);
        f->n_data = i + 1;
        ft__pop(c, m2);
    }
    ft__pop(c, mark);
    if (st == FT_OK)
        st = ft__read_keys(c, n, global_key, 1, f);
    if (st == FT_OK && ft__ymap_get(n, "algorithm")) {
        mark = ft__push_key(c, "algorithm");
        st = parse_algorithm(c, ft__ymap_get(n, "algorithm"), f->algorithm, sizeof f->algorithm, 0);
        if (st == FT_OK && strncmp(f->algorithm, "LN_", 3) != 0)
            st = ft__node_fail(c, ft__ymap_get(n, "algorithm"), "a fit's algorithm is a local "
                               "(LN_...) method (global: true adds a global pre-search)");
        ft__pop(c, mark);
    }
    if (st == FT_OK)
        st = search_limits(c, n, &f->max_evaluations, &f->max_time_s, &f->xtol_rel);
    if (st == FT_OK && ft_fit_check(f) != FT_OK)
        st = ft__node_fail(c, n, "%s", ft_errmsg() + strlen("fit: "));
    return st;
}

void ft__optimise_clear(ft_study *s)
{
    free(s->optimise);
    if (s->fit)
        free_measured(s->fit);
    free(s->fit);
    s->optimise = NULL;
    s->fit = NULL;
}

ft_status ft__parse_search(ft__vctx *c, const ft__ynode *root, ft_study *s)
{
    whole w = {root, s};
    if (ft__ymap_get(root, "optimise") && ft__ymap_get(root, "fit"))
        return ft__key_fail(c, root, "fit", "give optimise or fit, not both");
    ft_status st = ft__section(c, root, "optimise", ft__parse_optimise, &w, NULL);
    if (st == FT_OK)
        st = ft__section(c, root, "fit", ft__parse_fit, &w, NULL);
    return st;
}
