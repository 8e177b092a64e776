/* floqtrack — YAML text to a position-keeping tree, with libfyaml's event parser.
 *
 * Every node records where it was written, because every study diagnostic names a line and a
 * column. Duplicate keys, tags, non-scalar keys and unknown aliases are refused here, while
 * the key path that leads to them is still at hand on the builder's stack.
 */
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libfyaml.h>

#include "study/study_internal.h"
#include "util/util.h"

/* ---- tree primitives -------------------------------------------------------------------- */

ft__ynode *ft__ynode_new(int kind, const char *file, int line, int column)
{
    ft__ynode *node = calloc(1, sizeof *node);
    if (!node)
        return NULL;
    node->kind = kind;
    node->file = file;
    node->line = line;
    node->column = column;
    return node;
}

ft__ynode *ft__yscalar_new(const char *text, size_t len, const char *file, int line, int column)
{
    ft__ynode *node = ft__ynode_new(FT__Y_SCALAR, file, line, column);
    if (!node)
        return NULL;
    node->text = malloc(len + 1);
    if (!node->text) {
        free(node);
        return NULL;
    }
    if (len)
        memcpy(node->text, text, len);
    node->text[len] = '\0';
    node->len = len;
    return node;
}

/* Iterative, so that no tree (however it was built) can overflow the stack: the nodes still
 * to free are chained through their `link` field, which nothing else uses. */
void ft__ynode_free(ft__ynode *node)
{
    ft__ynode *todo = node;
    if (node)
        node->link = NULL;
    while (todo) {
        ft__ynode *n = todo;
        todo = n->link;
        for (size_t i = 0; i < n->n; i++) {
            ft__ynode *child[2] = {n->keys ? n->keys[i] : NULL, n->items[i]};
            for (int k = 0; k < 2; k++)
                if (child[k]) {
                    child[k]->link = todo;
                    todo = child[k];
                }
        }
        free(n->keys);
        free(n->items);
        free(n->text);
        free(n);
    }
}

int ft__ynode_append(ft__ynode *parent, ft__ynode *key, ft__ynode *value)
{
    if (parent->n == parent->cap) {
        size_t cap = parent->cap ? 2 * parent->cap : 4;
        ft__ynode **items = realloc(parent->items, cap * sizeof *items);
        if (!items)
            return -1;
        parent->items = items;
        if (parent->kind == FT__Y_MAP) {
            ft__ynode **keys = realloc(parent->keys, cap * sizeof *keys);
            if (!keys)
                return -1;
            parent->keys = keys;
        }
        parent->cap = cap;
    }
    if (parent->kind == FT__Y_MAP)
        parent->keys[parent->n] = key;
    parent->items[parent->n] = value;
    parent->n++;
    return 0;
}

static ft__ynode *copy_rec(const ft__ynode *node, unsigned add_flags)
{
    ft__ynode *copy;
    if (node->kind == FT__Y_SCALAR)
        copy = ft__yscalar_new(node->text, node->len, node->file, node->line, node->column);
    else
        copy = ft__ynode_new(node->kind, node->file, node->line, node->column);
    if (!copy)
        return NULL;
    copy->flags = node->flags | add_flags;
    for (size_t i = 0; i < node->n; i++) {
        ft__ynode *key = NULL, *value;
        if (node->kind == FT__Y_MAP && !(key = copy_rec(node->keys[i], add_flags)))
            goto fail;
        value = copy_rec(node->items[i], add_flags);
        if (!value || ft__ynode_append(copy, key, value) != 0) {
            ft__ynode_free(key);
            ft__ynode_free(value);
            goto fail;
        }
    }
    return copy;
fail:
    ft__ynode_free(copy);
    return NULL;
}

ft__ynode *ft__ynode_copy(const ft__ynode *node, unsigned add_flags)
{
    return node ? copy_rec(node, add_flags) : NULL;
}

long ft__ymap_find(const ft__ynode *map, const char *key)
{
    size_t len = strlen(key);
    if (!map || map->kind != FT__Y_MAP)
        return -1;
    for (size_t i = 0; i < map->n; i++)
        if (map->keys[i]->len == len && memcmp(map->keys[i]->text, key, len) == 0)
            return (long)i;
    return -1;
}

const ft__ynode *ft__ymap_get(const ft__ynode *map, const char *key)
{
    long i = ft__ymap_find(map, key);
    return i < 0 ? NULL : map->items[i];
}

ft__ynode *ft__ymap_take(ft__ynode *map, size_t i)
{
    ft__ynode *value = map->items[i];
    ft__ynode_free(map->keys[i]);
    memmove(map->keys + i, map->keys + i + 1, (map->n - i - 1) * sizeof *map->keys);
    memmove(map->items + i, map->items + i + 1, (map->n - i - 1) * sizeof *map->items);
    map->n--;
    return value;
}

/* ---- flow text -------------------------------------------------------------------------- */

typedef struct sbuf {
    char *s;
    size_t len, cap;
    int failed;
} sbuf;

static void sb_put(sbuf *b, const char *s, size_t len)
{
    if (b->failed)
        return;
    if (b->len + len + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 32;
        while (cap < b->len + len + 1)
            cap *= 2;
        char *s2 = realloc(b->s, cap);
        if (!s2) {
            b->failed = 1;
            return;
        }
        b->s = s2;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, len);
    b->len += len;
    b->s[b->len] = '\0';
}

static void sb_str(sbuf *b, const char *s)
{
    sb_put(b, s, strlen(s));
}

static void text_rec(sbuf *b, const ft__ynode *node)
{
    if (node->kind == FT__Y_SCALAR) {
        if (!(node->flags & FT__YF_QUOTED)) {
            sb_put(b, node->text, node->len);
            return;
        }
        /* Re-quote so the text still reads back as the same string. */
        sb_str(b, "\"");
        for (size_t i = 0; i < node->len; i++) {
            unsigned char ch = (unsigned char)node->text[i];
            char esc[8];
            if (ch == '"' || ch == '\\') {
                esc[0] = '\\';
                esc[1] = (char)ch;
                sb_put(b, esc, 2);
            } else if (ch < 0x20) {
                snprintf(esc, sizeof esc, "\\x%02x", ch);
                sb_str(b, esc);
            } else {
                sb_put(b, (const char *)&node->text[i], 1);
            }
        }
        sb_str(b, "\"");
        return;
    }
    sb_str(b, node->kind == FT__Y_SEQ ? "[" : "{");
    for (size_t i = 0; i < node->n; i++) {
        if (i)
            sb_str(b, ", ");
        if (node->kind == FT__Y_MAP) {
            text_rec(b, node->keys[i]);
            sb_str(b, ": ");
        }
        text_rec(b, node->items[i]);
    }
    sb_str(b, node->kind == FT__Y_SEQ ? "]" : "}");
}

char *ft__ynode_text(const ft__ynode *node)
{
    sbuf b = {0};
    text_rec(&b, node);
    if (!b.failed && !b.s)
        sb_str(&b, "");
    if (b.failed) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

/* ---- parser ----------------------------------------------------------------------------- */

typedef struct frame {
    ft__ynode *node;
    ft__ynode *pending_key; /* mappings: key read, value not yet */
    char *anchor;           /* anchor to register when the collection ends */
} frame;

typedef struct anchor {
    char *name;
    const ft__ynode *node; /* owned by the tree being built */
} anchor;

typedef struct builder {
    const char *file;
    int col_shift;
    ft_diag *diag;
    frame stack[FT__YAML_MAX_DEPTH + 1];
    int depth;
    ft__ynode *root;
    int n_docs;
    anchor *anchors;
    size_t n_anchors, cap_anchors;
    size_t n_nodes;
    int last_line, last_col; /* last position seen, for events that carry none */
} builder;

static size_t count_nodes(const ft__ynode *node)
{
    size_t n = 1;
    for (size_t i = 0; i < node->n; i++)
        n += (node->keys ? count_nodes(node->keys[i]) : 0) + count_nodes(node->items[i]);
    return n;
}

static int tree_depth(const ft__ynode *node)
{
    int d = 0;
    for (size_t i = 0; i < node->n; i++) {
        int di = tree_depth(node->items[i]);
        if (di > d)
            d = di;
    }
    return node->kind == FT__Y_SCALAR ? 0 : d + 1;
}

/* The key path of the position the builder is at; extra (may be NULL) is appended as one
 * more key. */
static void stack_path(const builder *b, const ft__ynode *extra, char *out, size_t len)
{
    size_t used = 0;
    out[0] = '\0';
    for (int i = 0; i < b->depth; i++) {
        const frame *f = &b->stack[i];
        char seg[300];
        seg[0] = '\0';
        if (f->node->kind == FT__Y_MAP) {
            const ft__ynode *key = NULL;
            if (i < b->depth - 1)
                key = f->node->keys[f->node->n - 1];
            else if (f->pending_key)
                key = f->pending_key;
            if (key)
                snprintf(seg, sizeof seg, "%s%.*s", used ? "." : "",
                         (int)(key->len > 256 ? 256 : key->len), key->text);
        } else if (i < b->depth - 1) {
            snprintf(seg, sizeof seg, "[%zu]", f->node->n - 1);
        }
        if (used + strlen(seg) < len) {
            memcpy(out + used, seg, strlen(seg) + 1);
            used += strlen(seg);
        }
    }
    if (extra && used + extra->len + 2 < len)
        snprintf(out + used, len - used, "%s%s", used ? "." : "", extra->text);
}

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static ft_status
build_error(builder *b, const ft__ynode *extra, int line, int col, const char *fmt, ...)
{
    char path[256];
    va_list ap;
    stack_path(b, extra, path, sizeof path);
    va_start(ap, fmt);
    ft__diag_vset(b->diag, b->file, line, col, path, fmt, ap);
    va_end(ap);
    return FT_ERR_STUDY;
}

static void mark_pos(builder *b, const struct fy_mark *mark, int *line, int *col)
{
    if (mark) {
        *line = mark->line + 1;
        *col = mark->column + 1 + (mark->line == 0 ? b->col_shift : 0);
        b->last_line = *line;
        b->last_col = *col;
    } else {
        *line = b->last_line;
        *col = b->last_col;
    }
}

/* Hang a finished node (or a collection just started) into its parent; takes ownership. */
static ft_status attach(builder *b, ft__ynode *node)
{
    if (b->depth == 0) {
        b->root = node;
        return FT_OK;
    }
    frame *f = &b->stack[b->depth - 1];
    if (f->node->kind == FT__Y_SEQ) {
        if (ft__ynode_append(f->node, NULL, node) != 0) {
            ft__ynode_free(node);
            return FT_ERR_NOMEM;
        }
        return FT_OK;
    }
    if (!f->pending_key) {
        ft_status st;
        if (node->kind != FT__Y_SCALAR) {
            st = build_error(b, NULL, node->line, node->column,
                             "a key must be a scalar (not a list or a mapping)");
            ft__ynode_free(node);
            return st;
        }
        /* The duplicate check below is linear per key; no study needs more keys than this in
         * one mapping. */
        if (f->node->n >= FT__YAML_MAX_KEYS) {
            st = build_error(b, NULL, node->line, node->column,
                             "too many keys in one mapping (at most %d)", FT__YAML_MAX_KEYS);
            ft__ynode_free(node);
            return st;
        }
        for (size_t i = 0; i < f->node->n; i++) {
            const ft__ynode *k = f->node->keys[i];
            if (k->len == node->len && memcmp(k->text, node->text, k->len) == 0) {
                char first[64];
                snprintf(first, sizeof first, "%d:%d", k->line, k->column);
                st = build_error(b, node, node->line, node->column,
                                 "duplicate key (first given at %s)", first);
                ft__ynode_free(node);
                return st;
            }
        }
        f->pending_key = node;
        return FT_OK;
    }
    if (ft__ynode_append(f->node, f->pending_key, node) != 0) {
        ft__ynode_free(node);
        return FT_ERR_NOMEM;
    }
    f->pending_key = NULL;
    return FT_OK;
}

static ft_status add_anchor(builder *b, char *name, const ft__ynode *node)
{
    if (b->n_anchors == b->cap_anchors) {
        size_t cap = b->cap_anchors ? 2 * b->cap_anchors : 8;
        anchor *a = realloc(b->anchors, cap * sizeof *a);
        if (!a) {
            free(name);
            return FT_ERR_NOMEM;
        }
        b->anchors = a;
        b->cap_anchors = cap;
    }
    b->anchors[b->n_anchors].name = name;
    b->anchors[b->n_anchors].node = node;
    b->n_anchors++;
    return FT_OK;
}

static char *token_dup(struct fy_token *tok)
{
    size_t len = 0;
    const char *text = tok ? fy_token_get_text(tok, &len) : NULL;
    char *s = malloc(len + 1);
    if (!s)
        return NULL;
    if (text && len)
        memcpy(s, text, len);
    s[len] = '\0';
    return s;
}

static ft_status count_budget(builder *b, size_t n, int line, int col)
{
    b->n_nodes += n;
    if (b->n_nodes > FT__YAML_MAX_NODES)
        return build_error(b, NULL, line, col, "document too large (more than %d nodes)",
                           FT__YAML_MAX_NODES);
    return FT_OK;
}

static ft_status on_event(builder *b, struct fy_event *ev)
{
    int line, col;
    ft_status st;
    struct fy_token *tag = NULL, *anchor_tok = NULL;

    mark_pos(b, fy_event_start_mark(ev), &line, &col);
    switch (ev->type) {
    case FYET_DOCUMENT_START:
        if (++b->n_docs > 1)
            return build_error(b, NULL, line, col,
                               "a study file holds one yaml document (remove the second)");
        return FT_OK;
    case FYET_SCALAR:
        tag = ev->scalar.tag;
        anchor_tok = ev->scalar.anchor;
        break;
    case FYET_SEQUENCE_START:
        tag = ev->sequence_start.tag;
        anchor_tok = ev->sequence_start.anchor;
        break;
    case FYET_MAPPING_START:
        tag = ev->mapping_start.tag;
        anchor_tok = ev->mapping_start.anchor;
        break;
    case FYET_SEQUENCE_END:
    case FYET_MAPPING_END: {
        frame *f = &b->stack[b->depth - 1];
        ft__ynode *node = f->node;
        char *name = f->anchor;
        f->anchor = NULL;
        b->depth--;
        /* The node was attached when it started; only its anchor is left to register. */
        return name ? add_anchor(b, name, node) : FT_OK;
    }
    case FYET_ALIAS: {
        char *name = token_dup(ev->alias.anchor);
        /* libfyaml marks the anchor name; point at the '*' that starts the alias. */
        if (col > 1)
            col--;
        const ft__ynode *target = NULL;
        ft__ynode *copy;
        if (!name)
            return FT_ERR_NOMEM;
        for (size_t i = b->n_anchors; i-- > 0;)
            if (strcmp(b->anchors[i].name, name) == 0) {
                target = b->anchors[i].node;
                break;
            }
        if (!target) {
            st = build_error(b, NULL, line, col,
                             "unknown alias *%s (no anchor of that name before it)", name);
            free(name);
            return st;
        }
        free(name);
        if (b->depth + tree_depth(target) > FT__YAML_MAX_DEPTH)
            return build_error(b, NULL, line, col, "nesting too deep (at most %d levels)",
                               FT__YAML_MAX_DEPTH);
        if ((st = count_budget(b, count_nodes(target), line, col)) != FT_OK)
            return st;
        copy = ft__ynode_copy(target, 0);
        if (!copy)
            return FT_ERR_NOMEM;
        return attach(b, copy);
    }
    default:
        return FT_OK;
    }

    if (tag) {
        int tl = line, tc = col;
        mark_pos(b, fy_token_start_mark(tag), &tl, &tc);
        return build_error(b, NULL, tl, tc, "tags are not supported (remove the tag)");
    }
    if ((st = count_budget(b, 1, line, col)) != FT_OK)
        return st;

    ft__ynode *node;
    if (ev->type == FYET_SCALAR) {
        size_t len = 0;
        const char *text = fy_token_get_text(ev->scalar.value, &len);
        enum fy_scalar_style style = fy_token_scalar_style(ev->scalar.value);
        /* libfyaml marks the text inside the quotes; point at the opening quote. */
        if ((style == FYSS_SINGLE_QUOTED || style == FYSS_DOUBLE_QUOTED) && col > 1)
            col--;
        node = ft__yscalar_new(text ? text : "", text ? len : 0, b->file, line, col);
        if (!node)
            return FT_ERR_NOMEM;
        if (style != FYSS_PLAIN)
            node->flags |= FT__YF_QUOTED;
    } else {
        if (b->depth >= FT__YAML_MAX_DEPTH)
            return build_error(b, NULL, line, col, "nesting too deep (at most %d levels)",
                               FT__YAML_MAX_DEPTH);
        node = ft__ynode_new(ev->type == FYET_SEQUENCE_START ? FT__Y_SEQ : FT__Y_MAP, b->file, line,
                             col);
        if (!node)
            return FT_ERR_NOMEM;
    }
    char *name = NULL;
    if (anchor_tok && !(name = token_dup(anchor_tok))) {
        ft__ynode_free(node);
        return FT_ERR_NOMEM;
    }
    if ((st = attach(b, node)) != FT_OK) {
        free(name);
        return st;
    }
    if (ev->type == FYET_SCALAR)
        return name ? add_anchor(b, name, node) : FT_OK;
    frame *f = &b->stack[b->depth++];
    f->node = node;
    f->pending_key = NULL;
    f->anchor = name;
    return FT_OK;
}

static void quiet_output(struct fy_diag *diag, void *user, const char *buf, size_t len)
{
    /* The library never prints: libfyaml's messages are collected, not written. */
    (void)diag;
    (void)user;
    (void)buf;
    (void)len;
}

/* Report the first error libfyaml collected, at the deepest key path the builder knows. */
static ft_status syntax_error(builder *b, struct fy_diag *fdiag)
{
    void *iter = NULL;
    struct fy_diag_error *err;
    while ((err = fy_diag_errors_iterate(fdiag, &iter)) != NULL) {
        if (err->type < FYET_ERROR)
            continue;
        int line = err->line > 0 ? err->line : b->last_line;
        int col = err->column > 0 ? err->column + (err->line == 1 ? b->col_shift : 0) : b->last_col;
        return build_error(b, NULL, line, col, "%s", err->msg ? err->msg : "yaml syntax error");
    }
    return build_error(b, NULL, b->last_line, b->last_col, "%s", "yaml syntax error");
}

/* The text must be UTF-8 without NUL bytes and without YAML directives before libfyaml sees
 * it: libfyaml 0.7 loops forever on a directive line holding invalid UTF-8, and it stops at a
 * NUL, ignoring whatever follows. Columns count characters, as libfyaml's do. */
static ft_status check_text(const char *text, size_t len, const char *file, int col_shift,
                            ft_diag *diag)
{
    const unsigned char *s = (const unsigned char *)text;
    int line = 1, col = 1;
    size_t i = 0;
    if (len >= 3 && s[0] == 0xEF && s[1] == 0xBB && s[2] == 0xBF)
        i = 3; /* a byte order mark is not a character of line 1 */
    while (i < len) {
        const int c = col + (line == 1 ? col_shift : 0);
        const size_t n = ft__utf8_length(s + i, len - i);
        if (s[i] == '%' && col == 1) {
            ft__diag_set(diag, file, line, c, "",
                         "a line starting with %% is a yaml directive, which a study cannot "
                         "hold (remove the line, or quote a value that starts with %%)");
            return FT_ERR_STUDY;
        }
        if (s[i] == '\0') {
            ft__diag_set(diag, file, line, c, "",
                         "a NUL byte in the text (a study is UTF-8 text without NUL bytes)");
            return FT_ERR_STUDY;
        }
        if (n == 0) {
            ft__diag_set(diag, file, line, c, "",
                         "invalid UTF-8 (byte 0x%02x; a study is UTF-8 text)", s[i]);
            return FT_ERR_STUDY;
        }
        if (s[i] == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
        i += n;
    }
    return FT_OK;
}

ft_status ft__yaml_parse(const char *text, size_t len, const char *file, int col_shift,
                         ft__ynode **root, ft_diag *diag)
{
    struct fy_diag_cfg dcfg;
    struct fy_parse_cfg pcfg;
    struct fy_diag *fdiag;
    struct fy_parser *parser;
    builder b;
    ft_status st = FT_OK;

    *root = NULL;
    if ((st = check_text(text, len, file, col_shift, diag)) != FT_OK)
        return st;
    memset(&b, 0, sizeof b);
    b.file = file;
    b.col_shift = col_shift;
    b.diag = diag;
    b.last_line = 1;
    b.last_col = 1 + col_shift;

    fy_diag_cfg_default(&dcfg);
    dcfg.fp = NULL;
    dcfg.output_fn = quiet_output;
    dcfg.colorize = false;
    fdiag = fy_diag_create(&dcfg);
    if (!fdiag)
        return FT_ERR_NOMEM;
    fy_diag_set_collect_errors(fdiag, true);

    memset(&pcfg, 0, sizeof pcfg);
    /* YAML 1.2 and never JSON mode by file name: one set of rules for every study. */
    pcfg.flags =
        (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2 | FYPCF_JSON_NONE);
    pcfg.diag = fdiag;
    parser = fy_parser_create(&pcfg);
    if (!parser) {
        fy_diag_destroy(fdiag);
        return FT_ERR_NOMEM;
    }
    if (fy_parser_set_string(parser, text, len) != 0) {
        st = FT_ERR_NOMEM;
        goto done;
    }
    for (;;) {
        struct fy_event *ev = fy_parser_parse(parser);
        if (!ev) {
            if (fy_parser_get_stream_error(parser))
                st = syntax_error(&b, fdiag);
            break;
        }
        st = on_event(&b, ev);
        fy_parser_event_free(parser, ev);
        if (st != FT_OK)
            break;
    }
done:
    fy_parser_destroy(parser);
    fy_diag_destroy(fdiag);
    for (int i = 0; i < b.depth; i++) {
        ft__ynode_free(b.stack[i].pending_key);
        free(b.stack[i].anchor);
    }
    for (size_t i = 0; i < b.n_anchors; i++)
        free(b.anchors[i].name);
    free(b.anchors);
    if (st != FT_OK) {
        /* Every started node hangs below the root, so freeing the root frees them all. */
        ft__ynode_free(b.root);
        if (st == FT_ERR_NOMEM)
            ft__diag_set(diag, file, 0, 0, "", "out of memory");
        return st;
    }
    *root = b.root;
    return FT_OK;
}
