/* floqtrack — the study schema: one YAML tree in, one validated ft_study out.
 *
 * The walk is strict on purpose: a key the schema does not know, a value of the wrong type or
 * an unphysical number is an error with its line, column and key path, never a silent
 * default. Keys are checked against the allowed list of their mapping first, so that a typo
 * is reported as a typo rather than as the missing key it was meant to be.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_internal.h"
#include "util/util.h"

#define FT__PI 3.14159265358979323846
#define MAX_GRID_POINTS 10000000.0

typedef struct vctx {
    ft_diag *diag;
    const char *note; /* names the sweep case in messages about nodes it did not change */
    const char *study_path; /* the study file: files it names are relative to its folder */
    char path[256];
    size_t plen;
} vctx;

enum { R_ANY = 0, R_POS = 1, R_NONNEG = 2 };

/* ---- key path of the node being checked --------------------------------------------------- */

static size_t push_key(vctx *c, const char *key)
{
    size_t mark = c->plen;
    int n = snprintf(c->path + c->plen, sizeof c->path - c->plen, "%s%s", c->plen ? "." : "", key);
    if (n > 0)
        c->plen += (size_t)n < sizeof c->path - c->plen ? (size_t)n : sizeof c->path - c->plen - 1;
    return mark;
}

static size_t push_index(vctx *c, size_t i)
{
    size_t mark = c->plen;
    int n = snprintf(c->path + c->plen, sizeof c->path - c->plen, "[%zu]", i);
    if (n > 0)
        c->plen += (size_t)n < sizeof c->path - c->plen ? (size_t)n : sizeof c->path - c->plen - 1;
    return mark;
}

static void pop(vctx *c, size_t mark)
{
    c->plen = mark;
    c->path[mark] = '\0';
}

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static ft_status
fail(vctx *c, const ft__ynode *at, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    ft__diag_set(c->diag, at->file, at->line, at->column, c->path, "%s%s", msg,
                 (c->note && !(at->flags & FT__YF_SWEPT)) ? c->note : "");
    return FT_ERR_STUDY;
}

/* What a node is, for "(got ...)": a quoted excerpt of a scalar, or its kind. */
static const char *describe(const ft__ynode *n, char *buf, size_t len)
{
    if (n->kind == FT__Y_MAP)
        return "a mapping";
    if (n->kind == FT__Y_SEQ)
        return "a list";
    if (n->len == 0 && !(n->flags & FT__YF_QUOTED))
        return "nothing";
    if (n->len > 40)
        snprintf(buf, len, "\"%.37s...\"", n->text);
    else
        snprintf(buf, len, "\"%s\"", n->text);
    return buf;
}

/* "a, b, c" for "(expected one of: ...)". */
static const char *join(const char *const *words, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; words[i]; i++) {
        int n = snprintf(buf + used, len - used, "%s%s", i ? ", " : "", words[i]);
        if (n < 0 || (size_t)n >= len - used)
            break;
        used += (size_t)n;
    }
    return buf;
}

static int in_list(const char *const *words, const char *s, size_t len)
{
    for (size_t i = 0; words[i]; i++)
        if (strlen(words[i]) == len && memcmp(words[i], s, len) == 0)
            return (int)i;
    return -1;
}

static const ft__ynode *key_node(const ft__ynode *map, const char *key)
{
    long i = ft__ymap_find(map, key);
    return i < 0 ? NULL : map->keys[i];
}

/* ---- scalars ------------------------------------------------------------------------------ */

static ft_status as_number(vctx *c, const ft__ynode *n, double *out)
{
    char got[64];
    char *end;
    double v;

    if (n->kind != FT__Y_SCALAR)
        return fail(c, n, "expected a number (got %s)", describe(n, got, sizeof got));
    if (n->flags & FT__YF_QUOTED)
        return fail(c, n, "expected a number, not a quoted string (got %s)",
                    describe(n, got, sizeof got));
    if (n->len == 0)
        return fail(c, n, "expected a number (got nothing)");
    errno = 0;
    v = strtod(n->text, &end);
    if (end == n->text || end != n->text + n->len)
        return fail(c, n, "expected a number (got %s)", describe(n, got, sizeof got));
    if (errno == ERANGE)
        return fail(c, n, "number out of range (got %s)", describe(n, got, sizeof got));
    if (!isfinite(v))
        return fail(c, n, "expected a finite number (got %s)", describe(n, got, sizeof got));
    *out = v;
    return FT_OK;
}

static ft_status as_integer(vctx *c, const ft__ynode *n, long long *out)
{
    char got[64];
    char *end;
    long long v;
    size_t i = 0;
    int digits = 1;

    if (n->kind != FT__Y_SCALAR)
        return fail(c, n, "expected an integer (got %s)", describe(n, got, sizeof got));
    if (n->flags & FT__YF_QUOTED)
        return fail(c, n, "expected an integer, not a quoted string (got %s)",
                    describe(n, got, sizeof got));
    if (n->len == 0)
        return fail(c, n, "expected an integer (got nothing)");
    if (n->text[0] == '+' || n->text[0] == '-')
        i = 1;
    if (i == n->len)
        digits = 0;
    for (; i < n->len; i++)
        if (n->text[i] < '0' || n->text[i] > '9')
            digits = 0;
    if (!digits)
        return fail(c, n, "expected an integer (got %s)", describe(n, got, sizeof got));
    errno = 0;
    v = strtoll(n->text, &end, 10);
    if (errno == ERANGE)
        return fail(c, n, "number out of range (got %s)", describe(n, got, sizeof got));
    *out = v;
    return FT_OK;
}

/* A word from a fixed list (beam theory, layout kind...); any scalar style. */
static ft_status as_word(vctx *c, const ft__ynode *n, const char *what, const char *const *choices,
                         int *idx)
{
    char got[64], list[256];
    int found;
    if (n->kind != FT__Y_SCALAR)
        return fail(c, n, "expected one of: %s (got %s)", join(choices, list, sizeof list),
                    describe(n, got, sizeof got));
    found = in_list(choices, n->text, n->len);
    if (found < 0)
        return fail(c, n, "unknown %s %s (expected one of: %s)", what, describe(n, got, sizeof got),
                    join(choices, list, sizeof list));
    *idx = found;
    return FT_OK;
}

static ft_status check_rule(vctx *c, const ft__ynode *n, int rule, double v)
{
    char got[32];
    ft__fmt_double(got, sizeof got, v);
    if (rule == R_POS && !(v > 0))
        return fail(c, n, "must be > 0 (got %s)", got);
    if (rule == R_NONNEG && !(v >= 0))
        return fail(c, n, "must be >= 0 (got %s)", got);
    return FT_OK;
}

/* A number under key in map. Absent: FT_OK with *present = 0, or a missing-key error at the
 * mapping (the path names the missing key) when required. */
static ft_status num_key(vctx *c, const ft__ynode *map, const char *key, int required, int rule,
                         double *out, int *present, const char *hint)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    size_t mark;
    ft_status st;

    if (present)
        *present = v != NULL;
    if (!v && !required)
        return FT_OK;
    mark = push_key(c, key);
    if (!v)
        st = fail(c, map, "missing required key%s", hint ? hint : "");
    else if ((st = as_number(c, v, out)) == FT_OK)
        st = check_rule(c, v, rule, *out);
    pop(c, mark);
    return st;
}

static ft_status int_key(vctx *c, const ft__ynode *map, const char *key, long long min,
                         long long max, long long *out, int *present)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    size_t mark;
    ft_status st;

    *present = v != NULL;
    if (!v)
        return FT_OK;
    mark = push_key(c, key);
    st = as_integer(c, v, out);
    if (st == FT_OK && *out < min)
        st = fail(c, v, "must be >= %lld (got %lld)", min, *out);
    if (st == FT_OK && *out > max)
        st = fail(c, v, "must be <= %lld (got %lld)", max, *out);
    pop(c, mark);
    return st;
}

/* An error about the value under key (or the mapping, when the key is absent). */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static ft_status
key_fail(vctx *c, const ft__ynode *map, const char *key, const char *fmt, ...)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    char msg[768];
    va_list ap;
    size_t mark = push_key(c, key);
    ft_status st;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    st = fail(c, v ? v : map, "%s", msg);
    pop(c, mark);
    return st;
}

static ft_status want_map(vctx *c, const ft__ynode *n, const char *what)
{
    char got[64];
    if (n->kind != FT__Y_MAP)
        return fail(c, n, "expected a mapping%s (got %s)", what ? what : "",
                    describe(n, got, sizeof got));
    return FT_OK;
}

static ft_status check_keys(vctx *c, const ft__ynode *map, const char *const *allowed)
{
    char list[512];
    for (size_t i = 0; i < map->n; i++) {
        const ft__ynode *k = map->keys[i];
        if (in_list(allowed, k->text, k->len) < 0) {
            size_t mark = push_key(c, k->text);
            ft_status st =
                fail(c, k, "unknown key (expected one of: %s)", join(allowed, list, sizeof list));
            pop(c, mark);
            return st;
        }
    }
    return FT_OK;
}

/* ---- rail ---------------------------------------------------------------------------------- */

static const char *const beam_names[] = {"euler-bernoulli", "rayleigh", "timoshenko", NULL};
static const char *const rail_keys[] = {"beam", "E",     "I",           "mass", "A",
                                        "G",    "kappa", "loss_factor", NULL};

const char *ft__beam_name(ft_beam_theory beam)
{
    return (unsigned)beam < 3u ? beam_names[beam] : "unknown";
}

static ft_status parse_rail(vctx *c, const ft__ynode *n, ft_rail *r)
{
    const ft__ynode *v;
    char hint[128], list[128];
    int idx = 0, need_a, need_gk;
    ft_status st;

    memset(r, 0, sizeof *r);
    if ((st = want_map(c, n, NULL)) != FT_OK || (st = check_keys(c, n, rail_keys)) != FT_OK)
        return st;
    if (!(v = ft__ymap_get(n, "beam"))) {
        snprintf(hint, sizeof hint, " (expected one of: %s)", join(beam_names, list, sizeof list));
        return key_fail(c, n, "beam", "missing required key%s", hint);
    }
    size_t mark = push_key(c, "beam");
    st = as_word(c, v, "beam theory", beam_names, &idx);
    pop(c, mark);
    if (st != FT_OK)
        return st;
    r->beam = (ft_beam_theory)idx;
    need_a = r->beam != FT_BEAM_EULER_BERNOULLI;
    need_gk = r->beam == FT_BEAM_TIMOSHENKO;

    if ((st = num_key(c, n, "E", 1, R_POS, &r->E, NULL, " (Young's modulus, Pa)")) != FT_OK ||
        (st = num_key(c, n, "I", 1, R_POS, &r->second_moment, NULL,
                      " (second moment of area, m^4)")) != FT_OK ||
        (st = num_key(c, n, "mass", 1, R_POS, &r->mass, NULL, " (mass per metre, kg/m)")) != FT_OK)
        return st;
    snprintf(hint, sizeof hint, " (a %s beam needs A, the cross-section area in m^2)",
             beam_names[idx]);
    if ((st = num_key(c, n, "A", need_a, R_POS, &r->A, NULL, hint)) != FT_OK)
        return st;
    snprintf(hint, sizeof hint, " (a timoshenko beam needs G, the shear modulus in Pa)");
    if ((st = num_key(c, n, "G", need_gk, R_POS, &r->G, NULL, hint)) != FT_OK)
        return st;
    snprintf(hint, sizeof hint, " (a timoshenko beam needs kappa, the shear coefficient)");
    if ((st = num_key(c, n, "kappa", need_gk, R_POS, &r->kappa, NULL, hint)) != FT_OK)
        return st;
    return num_key(c, n, "loss_factor", 0, R_NONNEG, &r->loss_factor, NULL, NULL);
}

/* ---- springs and supports ------------------------------------------------------------------- */

/* A spring {stiffness, loss_factor | damping}; stiff_key is "stiffness_per_m" for a
 * foundation. With pitch != NULL the ballast's pitch_stiffness is read too (*pitch = -1 when
 * absent). */
static ft_status parse_spring(vctx *c, const ft__ynode *n, const char *stiff_key, const char *unit,
                              ft_spring *sp, double *pitch)
{
    const char *keys[] = {stiff_key, "loss_factor", "damping", pitch ? "pitch_stiffness" : NULL,
                          NULL};
    char hint[96];
    int has_loss, has_damp, has_pitch;
    ft_status st;

    memset(sp, 0, sizeof *sp);
    if ((st = want_map(c, n, NULL)) != FT_OK || (st = check_keys(c, n, keys)) != FT_OK)
        return st;
    snprintf(hint, sizeof hint, " (a number > 0, %s)", unit);
    if ((st = num_key(c, n, stiff_key, 1, R_POS, &sp->stiffness, NULL, hint)) != FT_OK ||
        (st = num_key(c, n, "loss_factor", 0, R_NONNEG, &sp->loss_factor, &has_loss, NULL)) !=
            FT_OK ||
        (st = num_key(c, n, "damping", 0, R_NONNEG, &sp->damping, &has_damp, NULL)) != FT_OK)
        return st;
    if (has_loss && has_damp) {
        /* Report at whichever of the two was written second. */
        long il = ft__ymap_find(n, "loss_factor"), id = ft__ymap_find(n, "damping");
        const char *later = il > id ? "loss_factor" : "damping";
        size_t mark = push_key(c, later);
        st = fail(c, key_node(n, later), "give either loss_factor or damping, not both");
        pop(c, mark);
        return st;
    }
    if (pitch) {
        *pitch = -1;
        if ((st = num_key(c, n, "pitch_stiffness", 0, R_NONNEG, pitch, &has_pitch, NULL)) != FT_OK)
            return st;
    }
    return FT_OK;
}

static const char *const support_keys[] = {"pad", "sleeper", "ballast", NULL};
static const char *const sleeper_keys[] = {"mass", "pitch_inertia", NULL};

static ft_status parse_support(vctx *c, const ft__ynode *n, ft_support *s)
{
    const ft__ynode *v;
    char got[64];
    double pitch = -1;
    size_t mark;
    ft_status st;

    memset(s, 0, sizeof *s);
    if (n->kind == FT__Y_SCALAR && n->len == 5 && memcmp(n->text, "rigid", 5) == 0) {
        s->kind = FT_SUPPORT_RIGID;
        return FT_OK;
    }
    if (n->kind != FT__Y_MAP)
        return fail(c, n, "expected a mapping {pad, sleeper, ballast} or the word rigid (got %s)",
                    describe(n, got, sizeof got));
    if ((st = check_keys(c, n, support_keys)) != FT_OK)
        return st;
    s->kind = FT_SUPPORT_ELASTIC;

    if (!(v = ft__ymap_get(n, "pad")))
        return key_fail(c, n, "pad",
                        "missing required key (every support has a pad: "
                        "{stiffness, loss_factor})");
    mark = push_key(c, "pad");
    st = parse_spring(c, v, "stiffness", "N/m per fastener", &s->pad, NULL);
    pop(c, mark);
    if (st != FT_OK)
        return st;

    if ((v = ft__ymap_get(n, "sleeper"))) {
        mark = push_key(c, "sleeper");
        if ((st = want_map(c, v, " {mass, pitch_inertia}")) == FT_OK &&
            (st = check_keys(c, v, sleeper_keys)) == FT_OK &&
            (st = num_key(c, v, "mass", 1, R_POS, &s->sleeper_mass, NULL,
                          " (kg, the share of the sleeper carried by one rail)")) == FT_OK)
            st = num_key(c, v, "pitch_inertia", 0, R_NONNEG, &s->sleeper_pitch_inertia, NULL, NULL);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->has_sleeper = 1;
    }

    if ((v = ft__ymap_get(n, "ballast"))) {
        mark = push_key(c, "ballast");
        st = parse_spring(c, v, "stiffness", "N/m", &s->ballast, &pitch);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->has_ballast = 1;
        /* Pitch shares the heave spring's loss; its damping scales like its stiffness. An
         * absent pitch_stiffness stays 0: the model derives it from the fastener gap. */
        s->ballast_pitch.loss_factor = s->ballast.loss_factor;
        if (pitch >= 0) {
            s->ballast_pitch.stiffness = pitch;
            s->ballast_pitch.damping = s->ballast.damping * pitch / s->ballast.stiffness;
        }
    }
    if (s->has_sleeper && !s->has_ballast)
        return key_fail(c, n, "ballast", "a sleeper needs a ballast under it (missing key)");
    return FT_OK;
}

/* ---- layout -------------------------------------------------------------------------------- */

static const char *const layout_names[] = {"classic", "bi-periodic", "v-shaped", "double-fastener",
                                           "custom",  "continuous",  NULL};
static const char *const keys_classic[] = {"kind", "spacing", NULL};
static const char *const keys_biperiodic[] = {"kind", "spacings", NULL};
static const char *const keys_vshaped[] = {"kind", "spacing", "angle_deg", "gauge", NULL};
static const char *const keys_double[] = {"kind", "spacing", "fastener_gap", NULL};
static const char *const keys_custom[] = {"kind", "period", "supports", NULL};
static const char *const keys_continuous[] = {"kind", "period", NULL};
static const char *const *const layout_keys[] = {keys_classic, keys_biperiodic, keys_vshaped,
                                                 keys_double,  keys_custom,     keys_continuous};
static const char *const keys_any_layout[] = {"kind",      "spacing",  "spacings",
                                              "angle_deg", "gauge",    "fastener_gap",
                                              "period",    "supports", NULL};
const char *ft__layout_name(ft_layout_kind kind)
{
    return (unsigned)kind < 6u ? layout_names[kind] : "unknown";
}

static const char *const custom_entry_keys[] = {"x", "support", NULL};

typedef struct xpos {
    double x;
    size_t i;
} xpos;

static int cmp_xpos(const void *a, const void *b)
{
    const xpos *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return p->i < q->i ? -1 : p->i > q->i;
}

static ft_status parse_custom(vctx *c, const ft__ynode *layout, ft_study *st_out)
{
    const ft__ynode *list = ft__ymap_get(layout, "supports");
    ft_layout *lay = &st_out->layout;
    char got[64], num[32], num2[32];
    size_t mark;
    ft_status st = FT_OK;

    if (!list)
        return key_fail(c, layout, "supports",
                        "missing required key (a custom layout lists its supports: "
                        "[{x: 0.0}, {x: 0.55, support: soft}])");
    mark = push_key(c, "supports");
    if (list->kind != FT__Y_SEQ || list->n == 0) {
        st = fail(c, list, "expected a non-empty list of supports {x, support} (got %s)",
                  list->kind == FT__Y_SEQ ? "an empty list" : describe(list, got, sizeof got));
        pop(c, mark);
        return st;
    }
    st_out->custom = calloc(list->n, sizeof *st_out->custom);
    st_out->custom_resolved = calloc(list->n, sizeof *st_out->custom_resolved);
    if (!st_out->custom || !st_out->custom_resolved) {
        pop(c, mark);
        return FT_ERR_NOMEM;
    }
    st_out->n_custom = list->n;
    for (size_t i = 0; i < list->n && st == FT_OK; i++) {
        const ft__ynode *e = list->items[i], *name;
        ft_study_custom_support *cs = &st_out->custom[i];
        ft_custom_support *cr = &st_out->custom_resolved[i];
        size_t m2 = push_index(c, i);
        if ((st = want_map(c, e, " {x, support}")) == FT_OK &&
            (st = check_keys(c, e, custom_entry_keys)) == FT_OK &&
            (st = num_key(c, e, "x", 1, R_ANY, &cs->x, NULL, " (position in the cell, m)")) ==
                FT_OK) {
            ft__fmt_double(num, sizeof num, cs->x);
            ft__fmt_double(num2, sizeof num2, lay->period);
            if (cs->x < 0)
                st = key_fail(c, e, "x", "must be >= 0 (got %s)", num);
            else if (cs->x >= lay->period)
                st = key_fail(c, e, "x", "must be < period = %s (got %s)", num2, num);
        }
        if (st == FT_OK) {
            cr->x = cs->x;
            cr->support = st_out->support;
            if ((name = ft__ymap_get(e, "support"))) {
                size_t m3 = push_key(c, "support");
                size_t k;
                if (name->kind != FT__Y_SCALAR) {
                    st = fail(c, name, "expected the name of a support_types entry (got %s)",
                              describe(name, got, sizeof got));
                } else {
                    for (k = 0; k < st_out->n_support_types; k++)
                        if (strlen(st_out->support_types[k].name) == name->len &&
                            memcmp(st_out->support_types[k].name, name->text, name->len) == 0)
                            break;
                    if (k < st_out->n_support_types) {
                        cr->support = st_out->support_types[k].support;
                        memcpy(cs->type, st_out->support_types[k].name, sizeof cs->type);
                    } else if (st_out->n_support_types == 0) {
                        st = fail(c, name,
                                  "unknown support type %s (the study defines no "
                                  "support_types)",
                                  describe(name, got, sizeof got));
                    } else {
                        char list_names[400];
                        size_t used = 0;
                        list_names[0] = '\0';
                        for (k = 0; k < st_out->n_support_types; k++) {
                            int w = snprintf(list_names + used, sizeof list_names - used, "%s%s",
                                             k ? ", " : "", st_out->support_types[k].name);
                            if (w < 0 || (size_t)w >= sizeof list_names - used)
                                break;
                            used += (size_t)w;
                        }
                        st = fail(c, name, "unknown support type %s (expected one of: %s)",
                                  describe(name, got, sizeof got), list_names);
                    }
                }
                pop(c, m3);
            }
        }
        pop(c, m2);
    }
    if (st == FT_OK) {
        /* Sorting makes the coincidence check O(n log n) for long hand-made layouts. */
        xpos *xs = malloc(list->n * sizeof *xs);
        if (!xs) {
            pop(c, mark);
            return FT_ERR_NOMEM;
        }
        for (size_t i = 0; i < list->n; i++) {
            xs[i].x = st_out->custom[i].x;
            xs[i].i = i;
        }
        qsort(xs, list->n, sizeof *xs, cmp_xpos);
        for (size_t i = 1; i < list->n && st == FT_OK; i++)
            if (xs[i].x == xs[i - 1].x) {
                size_t m2 = push_index(c, xs[i].i);
                ft__fmt_double(num, sizeof num, xs[i].x);
                st = key_fail(c, list->items[xs[i].i], "x",
                              "two supports at x = %s (supports[%zu] is there already)", num,
                              xs[i - 1].i);
                pop(c, m2);
            }
        free(xs);
    }
    pop(c, mark);
    if (st == FT_OK) {
        lay->n_custom = st_out->n_custom;
        lay->custom = st_out->custom_resolved;
    }
    return st;
}

static ft_status parse_layout(vctx *c, const ft__ynode *n, ft_study *s)
{
    ft_layout *lay = &s->layout;
    const ft__ynode *v;
    char list[256], hint[300], num[32], num2[32];
    int idx = 0;
    size_t mark;
    ft_status st;

    memset(lay, 0, sizeof *lay);
    if ((st = want_map(c, n, NULL)) != FT_OK)
        return st;
    if (!(v = ft__ymap_get(n, "kind"))) {
        snprintf(hint, sizeof hint, " (expected one of: %s)",
                 join(layout_names, list, sizeof list));
        return key_fail(c, n, "kind", "missing required key%s", hint);
    }
    mark = push_key(c, "kind");
    st = as_word(c, v, "layout kind", layout_names, &idx);
    pop(c, mark);
    if (st != FT_OK)
        return st;
    lay->kind = (ft_layout_kind)idx;

    for (size_t i = 0; i < n->n; i++) {
        const ft__ynode *k = n->keys[i];
        if (in_list(layout_keys[idx], k->text, k->len) < 0) {
            /* A key of another kind of layout is most likely a kind that was changed. */
            if (in_list(keys_any_layout, k->text, k->len) >= 0)
                snprintf(hint, sizeof hint, "key not used by a %s layout", layout_names[idx]);
            else
                snprintf(hint, sizeof hint, "unknown key");
            mark = push_key(c, k->text);
            st = fail(c, k, "%s (expected one of: %s)", hint,
                      join(layout_keys[idx], list, sizeof list));
            pop(c, mark);
            return st;
        }
    }

    switch (lay->kind) {
    case FT_LAYOUT_CLASSIC:
        return num_key(c, n, "spacing", 1, R_POS, &lay->spacing, NULL, " (sleeper spacing, m)");
    case FT_LAYOUT_BIPERIODIC: {
        char got[64];
        if (!(v = ft__ymap_get(n, "spacings")))
            return key_fail(c, n, "spacings",
                            "missing required key (two alternating spacings, m: [0.5, 0.7])");
        mark = push_key(c, "spacings");
        if (v->kind != FT__Y_SEQ || v->n != 2) {
            char what[64];
            if (v->kind == FT__Y_SEQ)
                snprintf(what, sizeof what, "a list of %zu", v->n);
            st = fail(c, v, "expected a list of 2 numbers (got %s)",
                      v->kind == FT__Y_SEQ ? what : describe(v, got, sizeof got));
        }
        for (size_t i = 0; st == FT_OK && i < 2; i++) {
            size_t m2 = push_index(c, i);
            if ((st = as_number(c, v->items[i], &lay->spacings[i])) == FT_OK)
                st = check_rule(c, v->items[i], R_POS, lay->spacings[i]);
            pop(c, m2);
        }
        pop(c, mark);
        return st;
    }
    case FT_LAYOUT_VSHAPED: {
        double offset;
        if ((st = num_key(c, n, "spacing", 1, R_POS, &lay->spacing, NULL,
                          " (mean sleeper spacing, m)")) != FT_OK ||
            (st = num_key(c, n, "angle_deg", 1, R_NONNEG, &lay->angle_deg, NULL,
                          " (skew of each sleeper, degrees)")) != FT_OK)
            return st;
        if (lay->angle_deg >= 90) {
            ft__fmt_double(num, sizeof num, lay->angle_deg);
            return key_fail(c, n, "angle_deg", "must be < 90 (got %s)", num);
        }
        lay->gauge = 1.5;
        if ((st = num_key(c, n, "gauge", 0, R_POS, &lay->gauge, NULL, NULL)) != FT_OK)
            return st;
        offset = lay->gauge * tan(lay->angle_deg * FT__PI / 180.0);
        if (!(lay->spacing - offset > 0)) {
            snprintf(num, sizeof num, "%.4g", lay->spacing - offset);
            return key_fail(c, n, "angle_deg",
                            "too large for this spacing and gauge: the short spacing, spacing "
                            "- gauge tan(angle_deg) = %s m, must be > 0",
                            num);
        }
        return FT_OK;
    }
    case FT_LAYOUT_DOUBLE_FASTENER:
        if ((st = num_key(c, n, "spacing", 1, R_POS, &lay->spacing, NULL,
                          " (sleeper spacing, m)")) != FT_OK ||
            (st = num_key(c, n, "fastener_gap", 1, R_NONNEG, &lay->fastener_gap, NULL,
                          " (distance between the two fasteners of a sleeper, m)")) != FT_OK)
            return st;
        if (lay->fastener_gap >= lay->spacing) {
            ft__fmt_double(num, sizeof num, lay->fastener_gap);
            ft__fmt_double(num2, sizeof num2, lay->spacing);
            return key_fail(c, n, "fastener_gap", "must be < spacing = %s (got %s)", num2, num);
        }
        return FT_OK;
    case FT_LAYOUT_CUSTOM:
        if ((st = num_key(c, n, "period", 1, R_POS, &lay->period, NULL,
                          " (length of the repeating cell, m)")) != FT_OK)
            return st;
        return parse_custom(c, n, s);
    case FT_LAYOUT_CONTINUOUS:
        lay->period = 1.0;
        return num_key(c, n, "period", 0, R_POS, &lay->period, NULL, NULL);
    }
    return FT_OK;
}

/* Which top-level keys go with which kind of layout: support for discrete layouts, foundation
 * for the continuous one. Checked before the layout itself, at the top-level keys. An invalid
 * kind is left to parse_layout to report. */
static ft_status check_top_keys_for_kind(vctx *c, const ft__ynode *root, const ft__ynode *n,
                                         const ft_study *s)
{
    const ft__ynode *v = n->kind == FT__Y_MAP ? ft__ymap_get(n, "kind") : NULL;
    char hint[300];
    size_t mark;
    ft_status st;
    int idx;

    if (!v || v->kind != FT__Y_SCALAR || (idx = in_list(layout_names, v->text, v->len)) < 0)
        return FT_OK;
    if (idx == FT_LAYOUT_CONTINUOUS) {
        if (s->has_support) {
            mark = push_key(c, "support");
            st = fail(c, key_node(root, "support"),
                      "a continuous layout has no discrete supports (remove support; the "
                      "foundation carries the rail)");
            pop(c, mark);
            return st;
        }
        if (!s->has_foundation)
            return key_fail(c, root, "foundation",
                            "missing required key (a continuous layout needs a foundation "
                            "{stiffness_per_m, loss_factor})");
        return FT_OK;
    }
    if (s->has_foundation) {
        mark = push_key(c, "foundation");
        st = fail(c, key_node(root, "foundation"),
                  "foundation is used by a continuous layout only (this layout is %s)",
                  layout_names[idx]);
        pop(c, mark);
        return st;
    }
    if (!s->has_support) {
        snprintf(hint, sizeof hint,
                 "missing required key (a %s layout needs a support: a mapping {pad, sleeper, "
                 "ballast} or rigid)",
                 layout_names[idx]);
        return key_fail(c, root, "support", "%s", hint);
    }
    return FT_OK;
}

/* ---- analyses ------------------------------------------------------------------------------- */

static const char *const analysis_names[] = {"bands",       "receptance", "moving_load",
                                             "time_domain", "crosscheck", NULL};
static const char *const crosscheck_keys[] = {"f_min", "f_max", "points", "track_length",
                                               "speeds", "n_cells", NULL};
static const char *const bands_keys[] = {"f_min",   "f_max",          "f_step",           "points",
                                         "spacing", "edge_tolerance", "edge_scan_points", NULL};
static const char *const grid_spacings[] = {"linear", "log", NULL};

static ft_status parse_bands(vctx *c, const ft__ynode *n, ft_bands_request *b)
{
    const ft__ynode *v;
    char num[32], num2[32];
    int has_step, has_points, has_tol;
    long long points = 0, scan = 0;
    ft_status st;

    memset(b, 0, sizeof *b);
    if ((st = want_map(c, n, " {f_min, f_max, f_step}")) != FT_OK ||
        (st = check_keys(c, n, bands_keys)) != FT_OK)
        return st;
    if ((st = num_key(c, n, "f_min", 1, R_POS, &b->f_min, NULL, " (lowest frequency, Hz)")) !=
            FT_OK ||
        (st = num_key(c, n, "f_max", 1, R_ANY, &b->f_max, NULL, " (highest frequency, Hz)")) !=
            FT_OK)
        return st;
    if (!(b->f_max > b->f_min)) {
        ft__fmt_double(num, sizeof num, b->f_min);
        ft__fmt_double(num2, sizeof num2, b->f_max);
        return key_fail(c, n, "f_max", "must be > f_min = %s (got %s)", num, num2);
    }
    if ((st = num_key(c, n, "f_step", 0, R_POS, &b->f_step, &has_step, NULL)) != FT_OK ||
        (st = int_key(c, n, "points", 2, (long long)MAX_GRID_POINTS, &points, &has_points)) !=
            FT_OK)
        return st;
    if (has_step && has_points) {
        long is = ft__ymap_find(n, "f_step"), ip = ft__ymap_find(n, "points");
        const char *later = is > ip ? "f_step" : "points";
        size_t mark = push_key(c, later);
        st = fail(c, key_node(n, later), "give either f_step or points, not both");
        pop(c, mark);
        return st;
    }
    if (!has_step && !has_points)
        return key_fail(c, n, "f_step",
                        "missing required key (give f_step, Hz, or points, the number of "
                        "frequencies)");
    if (has_step) {
        double count = floor((b->f_max - b->f_min) / b->f_step) + 1;
        if (count > MAX_GRID_POINTS) {
            ft__fmt_double(num, sizeof num, count);
            return key_fail(c, n, "f_step",
                            "too small: %s frequencies (at most 10000000; use a larger f_step)",
                            num);
        }
    }
    b->points = has_points ? (size_t)points : 0;
    if ((v = ft__ymap_get(n, "spacing"))) {
        int idx = 0;
        size_t mark = push_key(c, "spacing");
        if (!has_points)
            st = fail(c, v, "spacing goes with points (a grid given by f_step is linear)");
        else
            st = as_word(c, v, "grid spacing", grid_spacings, &idx);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        b->log_spacing = idx == 1;
    }
    b->edge_rel_tol = 1e-12;
    if ((st = num_key(c, n, "edge_tolerance", 0, R_POS, &b->edge_rel_tol, &has_tol, NULL)) != FT_OK)
        return st;
    if (b->edge_rel_tol >= 1e-3) {
        ft__fmt_double(num, sizeof num, b->edge_rel_tol);
        return key_fail(c, n, "edge_tolerance",
                        "must be < 0.001 (got %s; a relative tolerance on band edges)", num);
    }
    if ((st = int_key(c, n, "edge_scan_points", 100, (long long)MAX_GRID_POINTS, &scan,
                      &has_points)) != FT_OK)
        return st;
    b->edge_scan_points = has_points ? (size_t)scan : 4000;
    return FT_OK;
}

static const char *const receptance_keys[] = {"f_min",   "f_max",       "points",      "spacing",
                                              "load_at", "response_at", "tdr_load_at", NULL};
static const char *const position_words[] = {"support", "midspan", NULL};

/* A load position: the word support or midspan, or a number (m from a support). */
static ft_status parse_position(vctx *c, const ft__ynode *v, ft_position *p)
{
    if (v->kind == FT__Y_SCALAR && !(v->flags & FT__YF_QUOTED) && v->len > 0
        && ((v->text[0] >= '0' && v->text[0] <= '9') || v->text[0] == '-' || v->text[0] == '+'
            || v->text[0] == '.')) {
        p->kind = FT_POS_OFFSET;
        ft_status st = as_number(c, v, &p->offset);
        if (st == FT_OK && fabs(p->offset) > 1000.0)
            st = fail(c, v, "must be within 1000 m of a support (got %g)", p->offset);
        return st;
    }
    int idx = 0;
    ft_status st = as_word(c, v, "position", position_words, &idx);
    if (st != FT_OK)
        return fail(c, v, "expected support, midspan or a distance from a support in m");
    p->kind = idx == 0 ? FT_POS_SUPPORT : FT_POS_MIDSPAN;
    p->offset = 0.0;
    return FT_OK;
}

static ft_status parse_receptance(vctx *c, const ft__ynode *n, ft_study_receptance *r)
{
    const ft__ynode *v;
    char num[32], num2[32];
    int has_points;
    long long points = 0;
    ft_status st;

    memset(r, 0, sizeof *r);
    if ((st = want_map(c, n, " {f_min, f_max, points, load_at}")) != FT_OK ||
        (st = check_keys(c, n, receptance_keys)) != FT_OK)
        return st;
    if ((st = num_key(c, n, "f_min", 1, R_POS, &r->f_min, NULL, " (lowest frequency, Hz)")) !=
            FT_OK ||
        (st = num_key(c, n, "f_max", 1, R_ANY, &r->f_max, NULL, " (highest frequency, Hz)")) !=
            FT_OK)
        return st;
    if (!(r->f_max > r->f_min)) {
        ft__fmt_double(num, sizeof num, r->f_min);
        ft__fmt_double(num2, sizeof num2, r->f_max);
        return key_fail(c, n, "f_max", "must be > f_min = %s (got %s)", num, num2);
    }
    if ((st = int_key(c, n, "points", 2, (long long)MAX_GRID_POINTS, &points, &has_points)) != FT_OK)
        return st;
    r->points = has_points ? (size_t)points : 500;
    r->log_spacing = 1;
    if ((v = ft__ymap_get(n, "spacing"))) {
        int idx = 0;
        size_t mark = push_key(c, "spacing");
        st = as_word(c, v, "grid spacing", grid_spacings, &idx);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        r->log_spacing = idx == 1;
    }
    r->n_load = 2;
    r->load_at[0].kind = FT_POS_SUPPORT;
    r->load_at[1].kind = FT_POS_MIDSPAN;
    if ((v = ft__ymap_get(n, "load_at"))) {
        size_t mark = push_key(c, "load_at");
        if (v->kind == FT__Y_SEQ) {
            if (v->n == 0 || v->n > FT_STUDY_MAX_LOADS)
                st = fail(c, v, "expected a list of 1 to %d positions (got %zu)",
                          FT_STUDY_MAX_LOADS, v->n);
            r->n_load = v->n;
            for (size_t i = 0; st == FT_OK && i < v->n; i++) {
                size_t m2 = push_index(c, i);
                st = parse_position(c, v->items[i], &r->load_at[i]);
                pop(c, m2);
            }
        } else {
            r->n_load = 1;
            st = parse_position(c, v, &r->load_at[0]);
        }
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    if ((v = ft__ymap_get(n, "response_at"))) {
        size_t mark = push_key(c, "response_at");
        if (v->kind != FT__Y_SEQ || v->n > FT_STUDY_MAX_RESPONSES) {
            char got[64];
            st = fail(c, v, "expected a list of at most %d distances from the load, m (got %s)",
                      FT_STUDY_MAX_RESPONSES, describe(v, got, sizeof got));
        }
        for (size_t i = 0; st == FT_OK && i < v->n; i++) {
            size_t m2 = push_index(c, i);
            st = as_number(c, v->items[i], &r->response_at[i]);
            if (st == FT_OK && fabs(r->response_at[i]) > 1000.0)
                st = fail(c, v->items[i],
                          "response position outside the model (at most 1000 m from the load, "
                          "got %g)", r->response_at[i]);
            pop(c, m2);
        }
        r->n_resp = v->kind == FT__Y_SEQ ? v->n : 0;
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    r->tdr_load_at.kind = FT_POS_MIDSPAN;
    if ((v = ft__ymap_get(n, "tdr_load_at"))) {
        size_t mark = push_key(c, "tdr_load_at");
        st = parse_position(c, v, &r->tdr_load_at);
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

static const char *const moving_keys[] = {"speed", "frequency", "F0", "F", "dimensionless",
                                          "periodic_oscillating", NULL};
static const char *const speed_keys[] = {"min", "max", "points", "unit", NULL};
static const char *const freq_keys[] = {"min", "max", "points", NULL};
static const char *const speed_units[] = {"m/s", "km/h", NULL};
static const char *const booleans[] = {"false", "true", NULL};

/* An optional list of numbers at `key` of a mapping: min_n to max_n items, each in [lo, hi]
 * (lo excluded when lo_open). *n is left as it is when the key is absent. Messages: "expected
 * a list of [min_n to] max_n <items> (got ...)" and, per item, "<out_of_range> (got v)". */
typedef struct number_list_spec {
    size_t min_n, max_n;
    double lo;
    int lo_open;
    double hi;
    const char *items;          /* "speeds"                                        */
    const char *out_of_range;   /* "not a speed of the sweep (10 to 200)"          */
} number_list_spec;

static ft_status number_list(vctx *c, const ft__ynode *map, const char *key,
                             const number_list_spec *sp, double *out, size_t *n)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    if (!v)
        return FT_OK;
    size_t mark = push_key(c, key);
    ft_status st = FT_OK;
    if (v->kind != FT__Y_SEQ || v->n < sp->min_n || v->n > sp->max_n) {
        char got[64], count[48];
        if (sp->min_n > 0)
            snprintf(count, sizeof count, "%zu to %zu", sp->min_n, sp->max_n);
        else
            snprintf(count, sizeof count, "at most %zu", sp->max_n);
        st = fail(c, v, "expected a list of %s %s (got %s)", count, sp->items,
                  describe(v, got, sizeof got));
    }
    for (size_t i = 0; st == FT_OK && i < v->n; i++) {
        size_t m2 = push_index(c, i);
        st = as_number(c, v->items[i], &out[i]);
        const int low = sp->lo_open ? !(out[i] > sp->lo) : !(out[i] >= sp->lo);
        if (st == FT_OK && (low || !(out[i] <= sp->hi)))
            st = fail(c, v->items[i], "%s (got %g)", sp->out_of_range, out[i]);
        pop(c, m2);
    }
    if (st == FT_OK)
        *n = v->n;
    pop(c, mark);
    return st;
}

/* An optional `true` / `false` key of a mapping: *out is left as it is when the key is absent. */
static ft_status bool_key(vctx *c, const ft__ynode *map, const char *key, int *out)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    if (!v)
        return FT_OK;
    int idx = *out;
    size_t mark = push_key(c, key);
    const ft_status st = as_word(c, v, "value", booleans, &idx);
    pop(c, mark);
    if (st == FT_OK)
        *out = idx;
    return st;
}

/* {min, max, points}: min >= 0, max >= min (> min when points > 1), points >= 1. */
static ft_status parse_range(vctx *c, const ft__ynode *n, const char *const *keys, double scale,
                             const char *unit, double *lo, double *hi, size_t *points)
{
    char num[32], num2[32];
    long long p = 0;
    int has_p, has_max;
    ft_status st;
    if ((st = want_map(c, n, " {min, max, points}")) != FT_OK || (st = check_keys(c, n, keys)) != FT_OK)
        return st;
    if ((st = num_key(c, n, "min", 1, R_ANY, lo, NULL, unit)) != FT_OK)
        return st;
    if ((st = num_key(c, n, "max", 0, R_ANY, hi, &has_max, unit)) != FT_OK)
        return st;
    if ((st = int_key(c, n, "points", 1, 100000, &p, &has_p)) != FT_OK)
        return st;
    if (!has_p)
        return key_fail(c, n, "points", "missing required key (number of grid points, >= 1)");
    *points = (size_t)p;
    if (!has_max) {
        if (p > 1)
            return key_fail(c, n, "max", "missing required key (points > 1 needs a max)");
        *hi = *lo;
    }
    if (*lo < 0.0 && *hi > 0.0) {
        ft__fmt_double(num, sizeof num, *lo);
        ft__fmt_double(num2, sizeof num2, *hi);
        return key_fail(c, n, "min", "the range [%s, %s] crosses zero (give one direction: "
                        "min >= 0)", num, num2);
    }
    if (*lo < 0.0) {
        ft__fmt_double(num, sizeof num, *lo);
        return key_fail(c, n, "min", "must be >= 0 (got %s)", num);
    }
    if (*hi < *lo || (p > 1 && !(*hi > *lo))) {
        ft__fmt_double(num, sizeof num, *lo);
        ft__fmt_double(num2, sizeof num2, *hi);
        return key_fail(c, n, "max", "must be > min = %s (got %s)", num, num2);
    }
    *lo *= scale;
    *hi *= scale;
    return FT_OK;
}

/* With periodic_oscillating, a discrete layout is also solved as a periodic track under the
 * oscillating load at every (speed, frequency > 0) of the grid, serially, 20-40 ms a point
 * (docs/study-format.md):
 * more than FT_STUDY_MAX_PERIODIC_POINTS points are refused rather than left to run for
 * minutes. n is the moving_load mapping. */
static ft_status check_periodic_oscillating(vctx *c, const ft__ynode *n, const ft_study_moving *m)
{
    const size_t nf = m->f_max > 0.0 ? (m->f_min > 0.0 ? m->f_points : m->f_points - 1) : 0;
    const ft__ynode *fr = ft__ymap_get(n, "frequency");
    if (!m->periodic_oscillating || !fr || nf == 0
        || m->speed_points * nf <= FT_STUDY_MAX_PERIODIC_POINTS)
        return FT_OK;
    size_t mark = push_key(c, "frequency");
    ft_status st = key_fail(c, fr, "points",
                            "too many points for the periodic track under the oscillating load: "
                            "%zu speeds x %zu frequencies > 0 = %zu (speed, frequency) points, "
                            "at most %d (each takes 20-40 ms; use fewer speed or frequency "
                            "points)",
                            m->speed_points, nf, m->speed_points * nf,
                            FT_STUDY_MAX_PERIODIC_POINTS);
    pop(c, mark);
    return st;
}

static ft_status parse_moving(vctx *c, const ft__ynode *n, ft_study_moving *m)
{
    const ft__ynode *v;
    ft_status st;
    int has;
    memset(m, 0, sizeof *m);
    if ((st = want_map(c, n, " {speed, frequency, F0, F}")) != FT_OK ||
        (st = check_keys(c, n, moving_keys)) != FT_OK)
        return st;
    if (!(v = ft__ymap_get(n, "speed")))
        return key_fail(c, n, "speed", "missing required key ({min, max, points, unit})");
    {
        size_t mark = push_key(c, "speed");
        int unit = 0;
        const ft__ynode *u = v->kind == FT__Y_MAP ? ft__ymap_get(v, "unit") : NULL;
        if (u) {
            size_t m2 = push_key(c, "unit");
            st = as_word(c, u, "speed unit", speed_units, &unit);
            pop(c, m2);
        }
        if (st == FT_OK)
            st = parse_range(c, v, speed_keys, unit == 1 ? 1.0 / 3.6 : 1.0,
                             unit == 1 ? " (speed, km/h)" : " (speed, m/s)", &m->speed_min,
                             &m->speed_max, &m->speed_points);
        m->speed_kmh = unit == 1;
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    if ((v = ft__ymap_get(n, "frequency"))) {
        size_t mark = push_key(c, "frequency");
        st = parse_range(c, v, freq_keys, 1.0, " (frequency of the oscillating part, Hz)",
                         &m->f_min, &m->f_max, &m->f_points);
        pop(c, mark);
        if (st != FT_OK)
            return st;
    } else {
        m->f_points = 1; /* a constant load only */
    }
    if ((st = num_key(c, n, "F0", 0, R_NONNEG, &m->F0, &has, NULL)) != FT_OK)
        return st;
    if (!has)
        m->F0 = 0.0;
    if ((st = num_key(c, n, "F", 0, R_NONNEG, &m->F, &has, NULL)) != FT_OK)
        return st;
    if (!has)
        m->F = 1.0;
    m->dimensionless = 1;
    if ((st = bool_key(c, n, "dimensionless", &m->dimensionless)) != FT_OK)
        return st;
    return bool_key(c, n, "periodic_oscillating", &m->periodic_oscillating);
}

static const char *const td_keys[] = {"speeds", "vehicle", "rail_surface", "track_length", "dt",
                                      "f_max", "damping_frequency", "history", "settlement",
                                      NULL};
static const char *const settle_keys[] = {"cycles", "speed", NULL};
static const char *const td_speed_keys[] = {"min", "max", "step", "unit", NULL};
static const char *const td_vehicle_keys[] = {"wheel_mass", "body_mass", "primary_stiffness",
                                              "primary_damping", "hertz_constant", "hertz",
                                              NULL};
static const char *const td_hertz_keys[] = {"wheel_radius", "rail_profile_radius",
                                            "wheel_profile_radius", "rail_radius", "E", "poisson",
                                            NULL};
static const char *const surface_kinds[] = {"smooth", "corrugation", "unimodal", "bimodal",
                                            "measured", NULL};
static const char *const surface_keys[5][8] = {
    {"kind", NULL},
    {"kind", "amplitude", "wavelength", "start", "end", NULL},
    {"kind", "depth", "length", "start", NULL},
    {"kind", "depth", "length", "start", "depth2", "flank", NULL},
    {"kind", "file", "offset", NULL}};

static ft_status parse_surface(vctx *c, const ft__ynode *n, const char *study_path,
                               ft_study_time_domain *td)
{
    ft_time_domain_surface *sf = &td->surface;
    const ft__ynode *v;
    int idx = 0, has;
    ft_status st;
    if ((st = want_map(c, n, " {kind, ...}")) != FT_OK)
        return st;
    if (!(v = ft__ymap_get(n, "kind")))
        return key_fail(c, n, "kind", "missing required key (smooth, corrugation, unimodal, "
                                      "bimodal or measured)");
    {
        size_t mark = push_key(c, "kind");
        st = as_word(c, v, "rail surface", surface_kinds, &idx);
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    if ((st = check_keys(c, n, surface_keys[idx])) != FT_OK)
        return st;
    sf->kind = (ft_td_surface_kind)idx;
    switch (sf->kind) {
    case FT_TD_SURFACE_SMOOTH:
        return FT_OK;
    case FT_TD_SURFACE_CORRUGATION:
        if ((st = num_key(c, n, "amplitude", 1, R_POS, &sf->amplitude, NULL,
                          " (semi-amplitude of the corrugation, m)")) != FT_OK ||
            (st = num_key(c, n, "wavelength", 1, R_POS, &sf->wavelength, NULL,
                          " (wavelength, m)")) != FT_OK ||
            (st = num_key(c, n, "start", 0, R_NONNEG, &sf->start, NULL, NULL)) != FT_OK ||
            (st = num_key(c, n, "end", 0, R_NONNEG, &sf->end, NULL, NULL)) != FT_OK)
            return st;
        return FT_OK;
    case FT_TD_SURFACE_UNIMODAL:
    case FT_TD_SURFACE_BIMODAL:
        if ((st = num_key(c, n, "depth", 1, R_POS, &sf->amplitude, NULL,
                          " (depth of the irregularity, m)")) != FT_OK ||
            (st = num_key(c, n, "length", 1, R_POS, &sf->wavelength, NULL,
                          " (length of the irregularity, m)")) != FT_OK ||
            (st = num_key(c, n, "start", 0, R_NONNEG, &sf->start, NULL, NULL)) != FT_OK)
            return st;
        if (sf->kind == FT_TD_SURFACE_BIMODAL &&
            ((st = num_key(c, n, "depth2", 0, R_NONNEG, &sf->depth2, NULL, NULL)) != FT_OK ||
             (st = num_key(c, n, "flank", 0, R_NONNEG, &sf->flank, NULL, NULL)) != FT_OK))
            return st;
        return FT_OK;
    case FT_TD_SURFACE_MEASURED: {
        if (!(v = ft__ymap_get(n, "file")))
            return key_fail(c, n, "file", "missing required key (a CSV file with columns x_m,z_m)");
        size_t mark = push_key(c, "file");
        if (v->kind != FT__Y_SCALAR || v->len == 0) {
            char got[64];
            st = fail(c, v, "expected a file name (got %s)", describe(v, got, sizeof got));
        } else if (ft__escape(NULL, 0, v->text, v->len) != v->len) {
            st = fail(c, v, "a file name holds no control characters");
        } else {
            /* relative to the study file's folder */
            const char *slash = strrchr(study_path, '/');
            int dir = slash && v->text[0] != '/' ? (int)(slash - study_path) + 1 : 0;
            if ((size_t)dir + v->len >= sizeof td->profile_file)
                st = fail(c, v, "file name too long");
            else
                snprintf(td->profile_file, sizeof td->profile_file, "%.*s%s", dir, study_path,
                         v->text);
            char why[128];
            FILE *f = st == FT_OK ? ft__fopen_data(td->profile_file, FT__DATA_MAX_BYTES, why,
                                                   sizeof why)
                                  : NULL;
            if (st == FT_OK && !f)
                st = fail(c, v, "cannot read the profile %s: %s; a profile is a regular file of "
                          "at most %zu MiB", td->profile_file, why, FT__DATA_MAX_BYTES >> 20);
            if (f)
                fclose(f);
        }
        pop(c, mark);
        if (st == FT_OK)
            st = num_key(c, n, "offset", 0, R_ANY, &sf->profile_offset, &has, NULL);
        return st;
    }
    }
    return FT_OK;
}

/* vehicle.hertz {wheel_radius, rail_profile_radius, wheel_profile_radius, rail_radius, E,
 * poisson}: the geometry of the wheel-rail contact; C_H = ft_hertz_constant of it (a failure
 * there is reported at the hertz key). Each value is checked at its own key first. */
static ft_status parse_hertz(vctx *c, const ft__ynode *n, ft_study_time_domain *td)
{
    ft_hertz_geometry *g = &td->hertz;
    ft_status st;
    int has_E, has_nu;
    memset(g, 0, sizeof *g);
    if ((st = want_map(c, n, " {wheel_radius, rail_profile_radius, ...}")) != FT_OK ||
        (st = check_keys(c, n, td_hertz_keys)) != FT_OK ||
        (st = num_key(c, n, "wheel_radius", 1, R_POS, &g->wheel_radius, NULL,
                      " (rolling radius of the wheel, m)")) != FT_OK ||
        (st = num_key(c, n, "rail_profile_radius", 1, R_POS, &g->rail_profile_radius, NULL,
                      " (transverse radius of the rail head, m)")) != FT_OK ||
        (st = num_key(c, n, "wheel_profile_radius", 0, R_NONNEG, &g->wheel_profile_radius, NULL,
                      NULL)) != FT_OK ||
        (st = num_key(c, n, "rail_radius", 0, R_NONNEG, &g->rail_radius, NULL, NULL)) != FT_OK ||
        (st = num_key(c, n, "E", 0, R_POS, &g->E, &has_E, NULL)) != FT_OK ||
        (st = num_key(c, n, "poisson", 0, R_ANY, &g->poisson, &has_nu, NULL)) != FT_OK)
        return st;
    if (has_nu && !(g->poisson > 0.0 && g->poisson < 0.5))
        return key_fail(c, n, "poisson", "must be > 0 and < 0.5 (got %g)", g->poisson);
    if (!has_E)
        g->E = 2.1e11;
    if (!has_nu)
        g->poisson = 0.3;
    char msg[256] = "";
    if (ft_hertz_constant(g, &td->vehicle.hertz_constant, msg, sizeof msg) != FT_OK) {
        /* "hertz: what" from the library: the path names the key already */
        const char *what = strncmp(msg, "hertz: ", 7) == 0 ? msg + 7 : msg;
        return fail(c, n, "%s", what);
    }
    td->has_hertz = 1;
    return FT_OK;
}

static ft_status parse_time_domain(vctx *c, const ft__ynode *n, const char *study_path,
                                   ft_study_time_domain *td)
{
    const ft__ynode *v;
    ft_status st;
    int has;
    memset(td, 0, sizeof *td);
    if ((st = want_map(c, n, " {speeds, vehicle, rail_surface, track_length}")) != FT_OK ||
        (st = check_keys(c, n, td_keys)) != FT_OK)
        return st;
    if (!(v = ft__ymap_get(n, "speeds")))
        return key_fail(c, n, "speeds", "missing required key ({min, max, step, unit})");
    {
        size_t mark = push_key(c, "speeds");
        ft_time_domain_speeds *sp = &td->speeds;
        int unit = 0, has_max, has_step;
        if ((st = want_map(c, v, " {min, max, step, unit}")) == FT_OK)
            st = check_keys(c, v, td_speed_keys);
        const ft__ynode *u = st == FT_OK ? ft__ymap_get(v, "unit") : NULL;
        if (u) {
            size_t m2 = push_key(c, "unit");
            st = as_word(c, u, "speed unit", speed_units, &unit);
            pop(c, m2);
        }
        sp->unit = unit == 1 ? FT_TD_SPEED_KM_H : FT_TD_SPEED_M_S;
        if (st == FT_OK)
            st = num_key(c, v, "min", 1, R_NONNEG, &sp->min, NULL, " (lowest speed)");
        if (st == FT_OK)
            st = num_key(c, v, "max", 0, R_NONNEG, &sp->max, &has_max, NULL);
        if (st == FT_OK)
            st = num_key(c, v, "step", 0, R_POS, &sp->step, &has_step, NULL);
        if (st == FT_OK && !has_max)
            sp->max = sp->min;
        if (st == FT_OK && sp->max < sp->min)
            st = key_fail(c, v, "max", "must be >= min (got %g < %g)", sp->max, sp->min);
        if (st == FT_OK && sp->max > sp->min && !has_step)
            st = key_fail(c, v, "step", "missing required key (speed step, same unit)");
        if (st == FT_OK && has_step && (sp->max - sp->min) / sp->step > 10000)
            st = key_fail(c, v, "step", "too small: more than 10000 speeds");
        if (st == FT_OK && !has_step)
            sp->step = 1.0;
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    if (!(v = ft__ymap_get(n, "vehicle")))
        return key_fail(c, n, "vehicle", "missing required key ({wheel_mass, body_mass, "
                                         "primary_stiffness, primary_damping, hertz_constant "
                                         "or hertz})");
    {
        size_t mark = push_key(c, "vehicle");
        ft_time_domain_vehicle *vh = &td->vehicle;
        if ((st = want_map(c, v, " {wheel_mass, ...}")) == FT_OK)
            st = check_keys(c, v, td_vehicle_keys);
        if (st == FT_OK)
            st = num_key(c, v, "wheel_mass", 1, R_POS, &vh->wheel_mass, NULL, " (kg)");
        if (st == FT_OK)
            st = num_key(c, v, "body_mass", 0, R_NONNEG, &vh->body_mass, NULL, NULL);
        if (st == FT_OK)
            st = num_key(c, v, "primary_stiffness", vh->body_mass > 0.0, R_POS,
                         &vh->primary_stiffness, NULL, " (N/m, carries the body)");
        if (st == FT_OK)
            st = num_key(c, v, "primary_damping", 0, R_NONNEG, &vh->primary_damping, NULL, NULL);
        /* exactly one of hertz_constant and hertz */
        const ft__ynode *hz = st == FT_OK ? ft__ymap_get(v, "hertz") : NULL;
        const int has_constant = st == FT_OK && ft__ymap_get(v, "hertz_constant") != NULL;
        if (st == FT_OK && hz && has_constant) {
            /* Report at whichever of the two was written second. */
            long ic = ft__ymap_find(v, "hertz_constant"), ih = ft__ymap_find(v, "hertz");
            const char *later = ic > ih ? "hertz_constant" : "hertz";
            st = key_fail(c, v, later, "give either hertz_constant or hertz, not both");
        } else if (st == FT_OK && !hz && !has_constant) {
            st = key_fail(c, v, "hertz_constant",
                          "missing required key (give hertz_constant, C_H of F = C_H "
                          "delta^1.5 in N/m^1.5, or hertz: {wheel_radius, "
                          "rail_profile_radius, ...} to compute it)");
        } else if (st == FT_OK && has_constant) {
            st = num_key(c, v, "hertz_constant", 1, R_POS, &vh->hertz_constant, NULL,
                         " (C_H of F = C_H delta^1.5, N/m^1.5)");
        } else if (st == FT_OK) {
            size_t m2 = push_key(c, "hertz");
            st = parse_hertz(c, hz, td);
            pop(c, m2);
        }
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    td->surface.kind = FT_TD_SURFACE_SMOOTH;
    if ((v = ft__ymap_get(n, "rail_surface"))) {
        size_t mark = push_key(c, "rail_surface");
        st = parse_surface(c, v, study_path, td);
        pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    if ((st = num_key(c, n, "track_length", 1, R_POS, &td->track_length, NULL,
                      " (length of the finite track, m)")) != FT_OK ||
        (st = num_key(c, n, "dt", 0, R_NONNEG, &td->dt, &has, NULL)) != FT_OK ||
        (st = num_key(c, n, "f_max", 0, R_NONNEG, &td->f_max, &has, NULL)) != FT_OK ||
        (st = num_key(c, n, "damping_frequency", 0, R_POS, &td->damping_frequency, &has,
                      " (Hz where loss factors become viscous dampers)")) != FT_OK)
        return st;
    {
        char in_sweep[96];
        snprintf(in_sweep, sizeof in_sweep, "not a speed of the sweep (%g to %g)", td->speeds.min,
                 td->speeds.max);
        const number_list_spec hs = {0, FT_STUDY_MAX_HISTORY, td->speeds.min, 0, td->speeds.max,
                                     "speeds", in_sweep};
        if ((st = number_list(c, n, "history", &hs, td->history, &td->n_history)) != FT_OK)
            return st;
    }
    if ((v = ft__ymap_get(n, "settlement"))) {
        size_t mark = push_key(c, "settlement");
        if ((st = want_map(c, v, " {cycles, speed}")) == FT_OK)
            st = check_keys(c, v, settle_keys);
        if (st == FT_OK)
            st = num_key(c, v, "cycles", 1, R_POS, &td->settlement_cycles, NULL,
                         " (number of load cycles N of Hettler's law, >= 1)");
        if (st == FT_OK && td->settlement_cycles < 1.0)
            st = key_fail(c, v, "cycles", "must be >= 1 (got %g)", td->settlement_cycles);
        if (st == FT_OK)
            st = num_key(c, v, "speed", 1, R_NONNEG, &td->settlement_speed, NULL,
                         " (speed of the settling run, unit of speeds)");
        if (st == FT_OK && (td->settlement_speed < td->speeds.min ||
                            td->settlement_speed > td->speeds.max))
            st = key_fail(c, v, "speed", "not a speed of the sweep (%g to %g)", td->speeds.min,
                          td->speeds.max);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        td->settlement = 1;
    }
    return FT_OK;
}

static ft_status parse_analyses(vctx *c, const ft__ynode *n, ft_study *s)
{
    char list[64];
    const ft__ynode *v;
    ft_status st;

    if ((st = want_map(c, n, " of analyses, e.g. {bands: {f_min, f_max, f_step}}")) != FT_OK)
        return st;
    for (size_t i = 0; i < n->n; i++) {
        const ft__ynode *k = n->keys[i];
        if (in_list(analysis_names, k->text, k->len) < 0) {
            size_t mark = push_key(c, k->text);
            st = fail(c, k, "unknown analysis (expected one of: %s)",
                      join(analysis_names, list, sizeof list));
            pop(c, mark);
            return st;
        }
    }
    if (n->n == 0)
        return fail(c, n, "expected at least one analysis (expected one of: %s)",
                    join(analysis_names, list, sizeof list));
    if ((v = ft__ymap_get(n, "bands"))) {
        size_t mark = push_key(c, "bands");
        st = parse_bands(c, v, &s->bands);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->bands_enabled = 1;
    }
    if ((v = ft__ymap_get(n, "receptance"))) {
        size_t mark = push_key(c, "receptance");
        st = parse_receptance(c, v, &s->receptance);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->receptance_enabled = 1;
    }
    if ((v = ft__ymap_get(n, "moving_load"))) {
        size_t mark = push_key(c, "moving_load");
        st = parse_moving(c, v, &s->moving);
        if (st == FT_OK && s->layout.kind != FT_LAYOUT_CONTINUOUS)
            st = check_periodic_oscillating(c, v, &s->moving);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->moving_enabled = 1;
    }
    if ((v = ft__ymap_get(n, "time_domain"))) {
        size_t mark = push_key(c, "time_domain");
        st = parse_time_domain(c, v, c->study_path ? c->study_path : "", &s->time_domain);
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->time_domain_enabled = 1;
    }
    if ((v = ft__ymap_get(n, "crosscheck"))) {
        size_t mark = push_key(c, "crosscheck");
        ft_crosscheck_request *x = &s->crosscheck;
        long long pts = 0;
        int has = 0;
        memset(x, 0, sizeof *x);
        x->f_min = 20.0;
        x->f_max = 2000.0;
        x->points = 12;
        x->track_length = 120.0;
        x->n_cells = 10;
        x->n_speeds = 3;
        x->speeds_kmh[0] = 100.0;
        x->speeds_kmh[1] = 200.0;
        x->speeds_kmh[2] = 300.0;
        if ((st = want_map(c, v, " {f_min, f_max, points, track_length, speeds, n_cells}")) == FT_OK)
            st = check_keys(c, v, crosscheck_keys);
        if (st == FT_OK)
            st = num_key(c, v, "f_min", 0, R_POS, &x->f_min, NULL, NULL);
        if (st == FT_OK)
            st = num_key(c, v, "f_max", 0, R_POS, &x->f_max, NULL, NULL);
        if (st == FT_OK && !(x->f_max > x->f_min))
            st = key_fail(c, v, "f_max", "must be > f_min = %g (got %g)", x->f_min, x->f_max);
        if (st == FT_OK)
            st = int_key(c, v, "points", 2, 200, &pts, &has);
        if (st == FT_OK && has)
            x->points = (size_t)pts;
        if (st == FT_OK)
            st = num_key(c, v, "track_length", 0, R_POS, &x->track_length, NULL, NULL);
        if (st == FT_OK)
            st = int_key(c, v, "n_cells", 1, 200, &pts, &has);
        if (st == FT_OK && has)
            x->n_cells = (size_t)pts;
        const number_list_spec cs = {1, sizeof x->speeds_kmh / sizeof x->speeds_kmh[0], 0.0, 1,
                                     1000.0, "speeds in km/h",
                                     "expected a speed in km/h, 0 < V <= 1000"};
        if (st == FT_OK)
            st = number_list(c, v, "speeds", &cs, x->speeds_kmh, &x->n_speeds);
        if (st == FT_OK && s->layout.kind == FT_LAYOUT_CONTINUOUS)
            st = fail(c, v, "the crosscheck needs discrete supports (not a continuous layout)");
        if (st == FT_OK && s->time_domain_enabled)
            x->vehicle = s->time_domain.vehicle;
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->crosscheck_enabled = 1;
    }
    return FT_OK;
}

/* ---- the whole study ------------------------------------------------------------------------ */

static const char *const top_keys[] = {
    "title", "rail", "support", "support_types", "foundation", "layout", "defects", "analyses",
    "sweep", NULL};
static const char *const defect_keys[] = {"sleeper", "kind", "gap", "stiffness_factor", NULL};
static const char *const defect_kinds[] = {"hanging", "fractured", "missing", NULL};

static ft_status parse_defects(vctx *c, const ft__ynode *n, ft_study *s)
{
    char got[64];
    ft_status st = FT_OK;
    if (n->kind != FT__Y_SEQ || n->n > FT_STUDY_MAX_DEFECTS)
        return fail(c, n, "expected a list of at most %d defects {sleeper, kind, ...} (got %s)",
                    FT_STUDY_MAX_DEFECTS, describe(n, got, sizeof got));
    if (s->layout.kind == FT_LAYOUT_CONTINUOUS && n->n > 0)
        return fail(c, n, "a continuous foundation has no sleepers to be defective");
    for (size_t i = 0; i < n->n && st == FT_OK; i++) {
        const ft__ynode *e = n->items[i], *v;
        ft_defect *d = &s->defects[i];
        long long sl = 0;
        int has;
        size_t mark = push_index(c, i);
        memset(d, 0, sizeof *d);
        if ((st = want_map(c, e, " {sleeper, kind, gap | stiffness_factor}")) != FT_OK ||
            (st = check_keys(c, e, defect_keys)) != FT_OK ||
            (st = int_key(c, e, "sleeper", -100000, 100000, &sl, &has)) != FT_OK) {
            pop(c, mark);
            break;
        }
        if (!has) {
            st = key_fail(c, e, "sleeper", "missing required key (index of the sleeper: 0 is the "
                                           "first support of the cell, counted along the rail)");
            pop(c, mark);
            break;
        }
        d->sleeper = (long)sl;
        for (size_t k = 0; k < i; k++)
            if (s->defects[k].sleeper == d->sleeper) {
                st = key_fail(c, e, "sleeper", "sleeper %ld already has a defect", d->sleeper);
                break;
            }
        if (st == FT_OK && !(v = ft__ymap_get(e, "kind")))
            st = key_fail(c, e, "kind", "missing required key (hanging, fractured or missing)");
        if (st == FT_OK) {
            int idx = 0;
            size_t m2 = push_key(c, "kind");
            st = as_word(c, v, "defect kind", defect_kinds, &idx);
            pop(c, m2);
            d->kind = (ft_defect_kind)idx;
        }
        if (st == FT_OK && d->kind == FT_DEFECT_HANGING)
            st = num_key(c, e, "gap", 1, R_POS, &d->gap, NULL, " (the gap under the sleeper, m)");
        else if (st == FT_OK && ft__ymap_get(e, "gap"))
            st = key_fail(c, e, "gap", "only a hanging sleeper has a gap");
        if (st == FT_OK && d->kind == FT_DEFECT_FRACTURED) {
            st = num_key(c, e, "stiffness_factor", 1, R_POS, &d->stiffness_factor, NULL,
                         " (what remains of the pad and ballast stiffness, 0 < factor <= 1)");
            if (st == FT_OK && d->stiffness_factor > 1.0)
                st = key_fail(c, e, "stiffness_factor", "must be <= 1 (got %g)",
                              d->stiffness_factor);
        } else if (st == FT_OK && ft__ymap_get(e, "stiffness_factor")) {
            st = key_fail(c, e, "stiffness_factor", "only a fractured sleeper has a stiffness_factor");
        }
        pop(c, mark);
    }
    if (st == FT_OK)
        s->n_defects = n->n;
    return st;
}


static void default_title(const char *path, char *title, size_t cap)
{
    const char *base = strrchr(path, '/');
    const char *dot;
    size_t len;
    base = base ? base + 1 : path;
    dot = strrchr(base, '.');
    len = (dot && dot != base) ? (size_t)(dot - base) : strlen(base);
    if (len >= cap)
        len = cap - 1;
    memcpy(title, base, len);
    title[len] = '\0';
}

void ft__study_clear(ft_study *study)
{
    if (!study)
        return;
    free(study->support_types);
    free(study->custom);
    free(study->custom_resolved);
    memset(study, 0, sizeof *study);
}

static ft_status parse_support_types(vctx *c, const ft__ynode *n, ft_study *s)
{
    ft_status st;
    if ((st = want_map(c, n, " of names to supports")) != FT_OK)
        return st;
    if (n->n == 0)
        return FT_OK;
    s->support_types = calloc(n->n, sizeof *s->support_types);
    if (!s->support_types)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < n->n; i++) {
        const ft__ynode *k = n->keys[i];
        ft_named_support *ns = &s->support_types[i];
        size_t mark = push_key(c, k->text);
        if (k->len == 0 || k->len >= sizeof ns->name || memchr(k->text, '\0', k->len))
            st = fail(c, k, "a support type name has 1 to %zu characters (got %zu)",
                      sizeof ns->name - 1, k->len);
        else {
            memcpy(ns->name, k->text, k->len + 1);
            st = parse_support(c, n->items[i], &ns->support);
        }
        pop(c, mark);
        if (st != FT_OK)
            return st;
        s->n_support_types++;
    }
    return FT_OK;
}

ft_status ft__study_from_tree(const ft__ynode *root, const char *study_path, const char *note,
                              ft_study *s, ft_diag *diag)
{
    vctx ctx;
    vctx *c = &ctx;
    const ft__ynode *v;
    char got[64];
    size_t mark;
    ft_status st;

    memset(s, 0, sizeof *s);
    memset(&ctx, 0, sizeof ctx);
    ctx.diag = diag;
    ctx.note = note;
    ctx.study_path = study_path;

    if ((st = check_keys(c, root, top_keys)) != FT_OK)
        goto out;

    default_title(study_path, s->title, sizeof s->title);
    if ((v = ft__ymap_get(root, "title"))) {
        mark = push_key(c, "title");
        if (v->kind != FT__Y_SCALAR || (v->len == 0 && !(v->flags & FT__YF_QUOTED)))
            st = fail(c, v, "expected a string (got %s)", describe(v, got, sizeof got));
        else if (ft__escape(NULL, 0, v->text, v->len) != v->len)
            st = fail(c, v, "a title is one line of text (no control characters)");
        else if (v->len >= sizeof s->title)
            st = fail(c, v, "too long (at most %zu bytes, got %zu)", sizeof s->title - 1, v->len);
        else
            memcpy(s->title, v->text, v->len + 1);
        pop(c, mark);
        if (st != FT_OK)
            goto out;
    }

    if (!(v = ft__ymap_get(root, "rail"))) {
        st = key_fail(c, root, "rail", "missing required key (the rail: {beam, E, I, mass, ...})");
        goto out;
    }
    mark = push_key(c, "rail");
    st = parse_rail(c, v, &s->rail);
    pop(c, mark);
    if (st != FT_OK)
        goto out;

    if ((v = ft__ymap_get(root, "support"))) {
        mark = push_key(c, "support");
        st = parse_support(c, v, &s->support);
        pop(c, mark);
        if (st != FT_OK)
            goto out;
        s->has_support = 1;
    }

    if ((v = ft__ymap_get(root, "support_types"))) {
        mark = push_key(c, "support_types");
        st = parse_support_types(c, v, s);
        pop(c, mark);
        if (st != FT_OK)
            goto out;
    }

    if ((v = ft__ymap_get(root, "foundation"))) {
        mark = push_key(c, "foundation");
        st =
            parse_spring(c, v, "stiffness_per_m", "N/m^2, per metre of rail", &s->foundation, NULL);
        pop(c, mark);
        if (st != FT_OK)
            goto out;
        s->has_foundation = 1;
    }

    if (!(v = ft__ymap_get(root, "layout"))) {
        st = key_fail(c, root, "layout", "missing required key (the layout: {kind, ...})");
        goto out;
    }
    if ((st = check_top_keys_for_kind(c, root, v, s)) != FT_OK)
        goto out;
    mark = push_key(c, "layout");
    st = parse_layout(c, v, s);
    pop(c, mark);
    if (st != FT_OK)
        goto out;

    if ((v = ft__ymap_get(root, "defects"))) {
        mark = push_key(c, "defects");
        st = parse_defects(c, v, s);
        pop(c, mark);
        if (st != FT_OK)
            goto out;
    }

    if (!(v = ft__ymap_get(root, "analyses"))) {
        st = key_fail(c, root, "analyses",
                      "missing required key (what to compute, e.g. {bands: {f_min, f_max, "
                      "f_step}})");
        goto out;
    }
    mark = push_key(c, "analyses");
    st = parse_analyses(c, v, s);
    pop(c, mark);

out:
    if (st != FT_OK) {
        if (st == FT_ERR_NOMEM)
            ft__diag_set(diag, root->file, 0, 0, "", "out of memory");
        ft__study_clear(s);
    }
    return st;
}
