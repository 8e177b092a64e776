/* floqtrack — the study schema's core: key paths, messages, scalars and key tables (schema.h).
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

#include "study/schema.h"

static const char *const grid_spacing_names[] = {"linear", "log"};

const char *ft__grid_spacing_name(int log_spacing)
{
    return log_spacing == 0 || log_spacing == 1 ? grid_spacing_names[log_spacing] : NULL;
}

/* ---- key path of the node being checked ---------------------------------------------------- */

/* Account for n bytes snprintf wanted to append (truncated at the end of the buffer). */
static size_t advance(ft__vctx *c, size_t mark, int n)
{
    if (n > 0)
        c->plen += (size_t)n < sizeof c->path - c->plen ? (size_t)n : sizeof c->path - c->plen - 1;
    return mark;
}

size_t ft__push_key(ft__vctx *c, const char *key)
{
    return advance(c, c->plen,
                   snprintf(c->path + c->plen, sizeof c->path - c->plen, "%s%s",
                            c->plen ? "." : "", key));
}

size_t ft__push_index(ft__vctx *c, size_t i)
{
    return advance(c, c->plen,
                   snprintf(c->path + c->plen, sizeof c->path - c->plen, "[%zu]", i));
}

void ft__pop(ft__vctx *c, size_t mark)
{
    c->plen = mark;
    c->path[mark] = '\0';
}

/* ---- messages ----------------------------------------------------------------------------- */

static ft_status vfail(ft__vctx *c, const ft__ynode *at, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));
static ft_status vfail(ft__vctx *c, const ft__ynode *at, const char *fmt, va_list ap)
{
    char msg[768];
    vsnprintf(msg, sizeof msg, fmt, ap);
    ft__diag_set(c->diag, at->file, at->line, at->column, c->path, "%s%s", msg,
                 (c->note && !(at->flags & FT__YF_SWEPT)) ? c->note : "");
    return FT_ERR_STUDY;
}

ft_status ft__node_fail(ft__vctx *c, const ft__ynode *at, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft_status st = vfail(c, at, fmt, ap);
    va_end(ap);
    return st;
}

ft_status ft__key_fail(ft__vctx *c, const ft__ynode *map, const char *key, const char *fmt, ...)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    size_t mark = ft__push_key(c, key);
    va_list ap;
    va_start(ap, fmt);
    ft_status st = vfail(c, v ? v : map, fmt, ap);
    va_end(ap);
    ft__pop(c, mark);
    return st;
}

const char *ft__describe(const ft__ynode *n, char *buf, size_t len)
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

const char *ft__join_words(const ft__words *w, const char *last, char *buf, size_t len)
{
    size_t used = 0;
    const char *word;
    buf[0] = '\0';
    for (int i = 0; (word = w->name(i)) != NULL; i++) {
        const char *sep = i == 0 ? "" : w->name(i + 1) ? ", " : last;
        int n = snprintf(buf + used, len - used, "%s%s", sep, word);
        if (n < 0 || (size_t)n >= len - used)
            break;
        used += (size_t)n;
    }
    return buf;
}

const ft__ynode *ft__key_node(const ft__ynode *map, const char *key)
{
    long i = ft__ymap_find(map, key);
    return i < 0 ? NULL : map->keys[i];
}

ft_status ft__either(ft__vctx *c, const ft__ynode *map, const char *a, const char *b,
                     int at_value)
{
    const char *later = ft__ymap_find(map, a) > ft__ymap_find(map, b) ? a : b;
    const ft__ynode *at = at_value ? ft__ymap_get(map, later) : ft__key_node(map, later);
    size_t mark = ft__push_key(c, later);
    ft_status st = ft__node_fail(c, at, "give either %s or %s, not both", a, b);
    ft__pop(c, mark);
    return st;
}

/* ---- scalars ------------------------------------------------------------------------------ */

/* The common refusals of a number and an integer: not a scalar, quoted, empty. */
static ft_status plain_scalar(ft__vctx *c, const ft__ynode *n, const char *what)
{
    char got[64];
    if (n->kind != FT__Y_SCALAR)
        return ft__node_fail(c, n, "expected %s (got %s)", what, ft__describe(n, got, sizeof got));
    if (n->flags & FT__YF_QUOTED)
        return ft__node_fail(c, n, "expected %s, not a quoted string (got %s)", what,
                             ft__describe(n, got, sizeof got));
    if (n->len == 0)
        return ft__node_fail(c, n, "expected %s (got nothing)", what);
    return FT_OK;
}

ft_status ft__as_number(ft__vctx *c, const ft__ynode *n, double *out)
{
    char got[64];
    char *end;
    ft_status st = plain_scalar(c, n, "a number");
    if (st != FT_OK)
        return st;
    errno = 0;
    double v = strtod(n->text, &end);
    if (end == n->text || end != n->text + n->len)
        return ft__node_fail(c, n, "expected a number (got %s)", ft__describe(n, got, sizeof got));
    if (errno == ERANGE)
        return ft__node_fail(c, n, "number out of range (got %s)",
                             ft__describe(n, got, sizeof got));
    if (!isfinite(v))
        return ft__node_fail(c, n, "expected a finite number (got %s)",
                             ft__describe(n, got, sizeof got));
    *out = v;
    return FT_OK;
}

ft_status ft__as_integer(ft__vctx *c, const ft__ynode *n, long long *out)
{
    char got[64];
    size_t i = 0;
    int digits = 1;
    ft_status st = plain_scalar(c, n, "an integer");
    if (st != FT_OK)
        return st;
    if (n->text[0] == '+' || n->text[0] == '-')
        i = 1;
    if (i == n->len)
        digits = 0;
    for (; i < n->len; i++)
        if (n->text[i] < '0' || n->text[i] > '9')
            digits = 0;
    if (!digits)
        return ft__node_fail(c, n, "expected an integer (got %s)",
                             ft__describe(n, got, sizeof got));
    errno = 0;
    long long v = strtoll(n->text, NULL, 10);
    if (errno == ERANGE)
        return ft__node_fail(c, n, "number out of range (got %s)",
                             ft__describe(n, got, sizeof got));
    *out = v;
    return FT_OK;
}

ft_status ft__as_word(ft__vctx *c, const ft__ynode *n, const char *what, const ft__words *w,
                      int *value)
{
    char got[64], list[256];
    if (n->kind != FT__Y_SCALAR)
        return ft__node_fail(c, n, "expected one of: %s (got %s)",
                             ft__join_words(w, ", ", list, sizeof list),
                             ft__describe(n, got, sizeof got));
    /* a word with a NUL inside (a quoted "\0") is no word */
    if (strlen(n->text) != n->len || w->parse(n->text, value) != 0)
        return ft__node_fail(c, n, "unknown %s %s (expected one of: %s)", what,
                             ft__describe(n, got, sizeof got),
                             ft__join_words(w, ", ", list, sizeof list));
    return FT_OK;
}

ft_status ft__check_rule(ft__vctx *c, const ft__ynode *n, int rule, double v)
{
    char got[32];
    const int bad = (rule == FT__R_POS && !(v > 0)) || (rule == FT__R_NONNEG && !(v >= 0));
    if (!bad)
        return FT_OK; /* the shortest text of v is worth its cost only in a message */
    ft__fmt_double(got, sizeof got, v);
    return ft__node_fail(c, n, "must be %s 0 (got %s)", rule == FT__R_POS ? ">" : ">=", got);
}

/* ---- keys --------------------------------------------------------------------------------- */

ft_status ft__want_map(ft__vctx *c, const ft__ynode *n, const char *what)
{
    char got[64];
    if (n->kind != FT__Y_MAP)
        return ft__node_fail(c, n, "expected a mapping%s (got %s)", what ? what : "",
                             ft__describe(n, got, sizeof got));
    return FT_OK;
}

int ft__key_index(const ft__key *table, size_t n, const ft__ynode *key)
{
    for (size_t j = 0; j < n; j++)
        if (strlen(table[j].name) == key->len && memcmp(table[j].name, key->text, key->len) == 0)
            return (int)j;
    return -1;
}

size_t ft__select_keys(const ft__key *all, const int *idx, ft__key *out)
{
    size_t n = 0;
    for (; *idx >= 0; idx++)
        out[n++] = all[*idx];
    return n;
}

const char *ft__join_keys(const ft__key *table, size_t n, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t j = 0; j < n; j++) {
        int w = snprintf(buf + used, len - used, "%s%s", j ? ", " : "", table[j].name);
        if (w < 0 || (size_t)w >= len - used)
            break;
        used += (size_t)w;
    }
    return buf;
}

ft_status ft__check_keys(ft__vctx *c, const ft__ynode *map, const ft__key *table, size_t n)
{
    for (size_t i = 0; i < map->n; i++) {
        const ft__ynode *k = map->keys[i];
        if (ft__key_index(table, n, k) >= 0)
            continue;
        char list[512];
        size_t mark = ft__push_key(c, k->text);
        ft_status st = ft__node_fail(c, k, "unknown key (expected one of: %s)",
                                     ft__join_keys(table, n, list, sizeof list));
        ft__pop(c, mark);
        return st;
    }
    return FT_OK;
}

ft_status ft__num_key(ft__vctx *c, const ft__ynode *map, const char *key, int required, int rule,
                      double *out, int *present, const char *hint)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    ft_status st;
    if (present)
        *present = v != NULL;
    if (!v && !required)
        return FT_OK;
    size_t mark = ft__push_key(c, key);
    if (!v)
        st = ft__node_fail(c, map, "missing required key%s", hint ? hint : "");
    else if ((st = ft__as_number(c, v, out)) == FT_OK)
        st = ft__check_rule(c, v, rule, *out);
    ft__pop(c, mark);
    return st;
}

ft_status ft__int_key(ft__vctx *c, const ft__ynode *map, const char *key, long long min,
                      long long max, long long *out, int *present)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    *present = v != NULL;
    if (!v)
        return FT_OK;
    size_t mark = ft__push_key(c, key);
    ft_status st = ft__as_integer(c, v, out);
    if (st == FT_OK && *out < min)
        st = ft__node_fail(c, v, "must be >= %lld (got %lld)", min, *out);
    if (st == FT_OK && *out > max)
        st = ft__node_fail(c, v, "must be <= %lld (got %lld)", max, *out);
    ft__pop(c, mark);
    return st;
}

ft_status ft__word_key(ft__vctx *c, const ft__ynode *map, const char *key, const char *what,
                       const ft__words *w, int *value)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    if (!v)
        return FT_OK;
    size_t mark = ft__push_key(c, key);
    ft_status st = ft__as_word(c, v, what, w, value);
    ft__pop(c, mark);
    return st;
}

ft_status ft__need_word(ft__vctx *c, const ft__ynode *map, const char *key, const char *what,
                        const ft__words *w, int one_of, int *value)
{
    char list[256];
    if (!ft__ymap_get(map, key))
        return ft__key_fail(c, map, key, "missing required key (%s%s)",
                            one_of ? "expected one of: " : "",
                            ft__join_words(w, one_of ? ", " : " or ", list, sizeof list));
    return ft__word_key(c, map, key, what, w, value);
}

static const char *bool_word(int v)
{
    static const char *const words[] = {"false", "true"};
    return v == 0 || v == 1 ? words[v] : NULL;
}

static int bool_parse(const char *word, int *v)
{
    for (int i = 0; i < 2; i++)
        if (strcmp(word, bool_word(i)) == 0) {
            *v = i;
            return 0;
        }
    return -1;
}

static const ft__words booleans = {bool_word, bool_parse};

ft_status ft__read_keys(ft__vctx *c, const ft__ynode *map, const ft__key *table, size_t n,
                        void *base)
{
    char *b = base;
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < n; i++) {
        const ft__key *k = &table[i];
        long long v = 0;
        int has = 0;
        switch (k->type) {
        case FT__K_NUMBER:
            st = ft__num_key(c, map, k->name, k->required, k->rule, (double *)(b + k->offset),
                             NULL, k->doc);
            break;
        case FT__K_COUNT:
            st = ft__int_key(c, map, k->name, k->min, k->max, &v, &has);
            if (st == FT_OK && !has && k->required)
                st = ft__key_fail(c, map, k->name, "missing required key%s",
                                  k->doc ? k->doc : "");
            if (st == FT_OK && has)
                *(size_t *)(b + k->offset) = (size_t)v;
            break;
        case FT__K_BOOL:
            st = ft__word_key(c, map, k->name, "value", &booleans, (int *)(b + k->offset));
            break;
        case FT__K_OTHER:
            break;
        }
    }
    return st;
}

ft_status ft__read_number_list(ft__vctx *c, const ft__ynode *map, const char *key,
                               const ft__number_list *sp, double *out, size_t *n)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    if (!v)
        return FT_OK;
    size_t mark = ft__push_key(c, key);
    ft_status st = FT_OK;
    if (v->kind != FT__Y_SEQ || v->n < sp->min_n || v->n > sp->max_n) {
        char got[64], count[48];
        if (sp->min_n > 0)
            snprintf(count, sizeof count, "%zu to %zu", sp->min_n, sp->max_n);
        else
            snprintf(count, sizeof count, "at most %zu", sp->max_n);
        st = ft__node_fail(c, v, "expected a list of %s %s (got %s)", count, sp->items,
                           ft__describe(v, got, sizeof got));
    }
    for (size_t i = 0; st == FT_OK && i < v->n; i++) {
        size_t m2 = ft__push_index(c, i);
        st = ft__as_number(c, v->items[i], &out[i]);
        const int low = sp->lo_open ? !(out[i] > sp->lo) : !(out[i] >= sp->lo);
        if (st == FT_OK && (low || !(out[i] <= sp->hi)))
            st = ft__node_fail(c, v->items[i], "%s (got %g)", sp->out_of_range, out[i]);
        ft__pop(c, m2);
    }
    if (st == FT_OK)
        *n = v->n;
    ft__pop(c, mark);
    return st;
}

ft_status ft__read_needed(ft__vctx *c, const ft__ynode *map, const ft__key *keys, size_t n,
                          const int *needed, const char *who, void *base)
{
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < n; i++) {
        char hint[160];
        snprintf(hint, sizeof hint, " (a %s needs %s, %s)", who, keys[i].name, keys[i].doc);
        st = ft__num_key(c, map, keys[i].name, needed[i], keys[i].rule,
                         (double *)((char *)base + keys[i].offset), NULL, hint);
    }
    return st;
}

ft_status ft__parse_named(ft__vctx *c, const ft__ynode *n, const ft__named *spec, void **items,
                          size_t *count)
{
    char what[64];
    ft_status st;
    snprintf(what, sizeof what, " of names to %ss", spec->what);
    if ((st = ft__want_map(c, n, what)) != FT_OK || n->n == 0)
        return st;
    char *a = calloc(n->n, spec->size);
    if (!a)
        return FT_ERR_NOMEM;
    *items = a;
    for (size_t i = 0; i < n->n; i++) {
        const ft__ynode *k = n->keys[i];
        char *item = a + i * spec->size; /* its name first: char[FT__NAME_CAP] */
        size_t mark = ft__push_key(c, k->text);
        if (k->len == 0 || k->len >= FT__NAME_CAP || memchr(k->text, '\0', k->len))
            st = ft__node_fail(c, k, "a %s type name has 1 to %d characters (got %zu)", spec->what,
                               FT__NAME_CAP - 1, k->len);
        else {
            memcpy(item, k->text, k->len + 1);
            st = spec->parse(c, n->items[i], item + spec->value_offset);
        }
        ft__pop(c, mark);
        if (st != FT_OK)
            return st;
        (*count)++;
    }
    return FT_OK;
}

ft_status ft__find_named(ft__vctx *c, const ft__ynode *name, const void *items, size_t size,
                         size_t n, const char *what, const char *section, size_t *k)
{
    char got[64], list[400];
    if (name->kind != FT__Y_SCALAR)
        return ft__node_fail(c, name, "expected the name of a %s entry (got %s)", section,
                             ft__describe(name, got, sizeof got));
    const char *base = items; /* each item its name first: char[FT__NAME_CAP] */
    for (*k = 0; *k < n; (*k)++) {
        const char *item = base + *k * size;
        if (strlen(item) == name->len && memcmp(item, name->text, name->len) == 0)
            return FT_OK;
    }
    if (n == 0)
        return ft__node_fail(c, name, "unknown %s type %s (the study defines no %s)", what,
                             ft__describe(name, got, sizeof got), section);
    size_t used = 0;
    list[0] = '\0';
    for (size_t j = 0; j < n; j++) {
        int w = snprintf(list + used, sizeof list - used, "%s%s", j ? ", " : "", base + j * size);
        if (w < 0 || (size_t)w >= sizeof list - used)
            break;
        used += (size_t)w;
    }
    return ft__node_fail(c, name, "unknown %s type %s (expected one of: %s)", what,
                         ft__describe(name, got, sizeof got), list);
}

ft_status ft__section(ft__vctx *c, const ft__ynode *map, const char *key, ft__section_fn fn,
                      void *arg, int *present)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    if (present)
        *present = v != NULL;
    if (!v)
        return FT_OK;
    size_t mark = ft__push_key(c, key);
    ft_status st = fn(c, v, arg);
    ft__pop(c, mark);
    return st;
}
