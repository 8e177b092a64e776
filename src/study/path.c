/* floqtrack — key paths ("layout.supports[1].x") and setting a value at one.
 *
 * One mechanism serves both --set overrides and sweep cases, so that a swept key behaves
 * exactly like the same key given with --set.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_internal.h"

typedef struct seg {
    const char *s; /* name text (not NUL-terminated), or the digits of an index */
    size_t len;
    size_t off;  /* byte offset in the path, for the column of a diagnostic */
    int bracket; /* written as [n]: an index only                           */
    int numeric; /* all digits: an index in a list, a key in a mapping      */
    size_t index;
} seg;

#define MAX_INDEX 100000000u

static int parse_path(const char *path, seg *segs, size_t *n_segs, size_t *bad, const char **why)
{
    size_t i = 0, n = 0, len = strlen(path);

    if (len == 0) {
        *bad = 0;
        *why = "empty key path";
        return -1;
    }
    while (i < len) {
        seg scratch;
        seg *sg = segs ? &segs[n] : &scratch; /* NULL segs: check the syntax only */
        /* The same limit as the nesting of a study: every part of a path can create a level
         * (ft__ytree_set), and deeper trees are refused everywhere else. */
        if (n == FT__YAML_MAX_DEPTH) {
            *bad = i;
            *why = "key path too deep (at most " FT__STR(FT__YAML_MAX_DEPTH) " parts)";
            return -1;
        }
        memset(sg, 0, sizeof *sg);
        sg->off = i;
        if (path[i] == '[') {
            if (n == 0) {
                *bad = i;
                *why = "a key path starts with a key, not an index";
                return -1;
            }
            sg->bracket = 1;
            i++;
            sg->s = path + i;
            while (i < len && path[i] >= '0' && path[i] <= '9')
                i++;
            sg->len = (size_t)(path + i - sg->s);
            if (sg->len == 0 || i >= len || path[i] != ']') {
                *bad = i;
                *why = "bad list index (expected [N] with N a non-negative integer)";
                return -1;
            }
            i++;
        } else {
            sg->s = path + i;
            while (i < len && path[i] != '.' && path[i] != '[' && path[i] != ']')
                i++;
            sg->len = (size_t)(path + i - sg->s);
            if (sg->len == 0) {
                *bad = i;
                *why = "empty key in key path";
                return -1;
            }
        }
        sg->numeric = 1;
        for (size_t k = 0; k < sg->len; k++)
            if (sg->s[k] < '0' || sg->s[k] > '9')
                sg->numeric = 0;
        if (sg->numeric) {
            size_t v = 0;
            for (size_t k = 0; k < sg->len && v <= MAX_INDEX; k++)
                v = v * 10 + (size_t)(sg->s[k] - '0');
            sg->index = v;
        }
        n++;
        if (i < len) {
            if (path[i] == '.') {
                i++;
                if (i == len) {
                    *bad = i;
                    *why = "empty key in key path";
                    return -1;
                }
            } else if (path[i] != '[') {
                *bad = i;
                *why = "unexpected ']' in key path";
                return -1;
            }
        }
    }
    *n_segs = n;
    return 0;
}

int ft__ypath_check(const char *path, size_t *bad_offset, const char **why)
{
    size_t n;
    return parse_path(path, NULL, &n, bad_offset, why);
}

ft_status ft__ytree_set(ft__ynode *root, const char *path, ft__ynode *value, const char *file,
                        int line, int column, ft_diag *diag)
{
    size_t n = 0, bad = 0;
    const char *why = NULL;
    ft__ynode *node = root;
    ft_status st = FT_OK;
    seg *segs = malloc((strlen(path) + 1) * sizeof *segs);

    if (!segs) {
        ft__ynode_free(value);
        return FT_ERR_NOMEM;
    }
    if (parse_path(path, segs, &n, &bad, &why) != 0) {
        ft__diag_set(diag, file, line, column + (int)bad, path, "%s", why);
        st = FT_ERR_STUDY;
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        const seg *sg = &segs[i];
        int last = i + 1 == n;
        int col = column + (int)sg->off;
        /* The part of the path before this segment, to name the node in a message. */
        int prefix = (int)(sg->off > 0 ? sg->off - (sg->bracket ? 0 : 1) : 0);

        if (node->kind == FT__Y_SCALAR) {
            ft__diag_set(diag, file, line, col, path,
                         "%.*s is a scalar (there is no key %.*s below it)", prefix, path,
                         (int)sg->len, sg->s);
            st = FT_ERR_STUDY;
            goto done;
        }
        long k = -1; /* the existing child at this segment, or -1: append one */
        if (node->kind == FT__Y_MAP) {
            if (sg->bracket) {
                ft__diag_set(diag, file, line, col, path,
                             "%.*s is a mapping, not a list (use .key instead of [%.*s])", prefix,
                             path, (int)sg->len, sg->s);
                st = FT_ERR_STUDY;
                goto done;
            }
            for (size_t j = 0; j < node->n; j++)
                if (node->keys[j]->len == sg->len &&
                    memcmp(node->keys[j]->text, sg->s, sg->len) == 0) {
                    k = (long)j;
                    break;
                }
        } else {
            /* A sequence: the segment is an index, either [n] or a bare number. */
            if (!sg->numeric) {
                ft__diag_set(diag, file, line, col, path,
                             "%.*s is a list (expected an index such as [0], not %.*s)", prefix,
                             path, (int)sg->len, sg->s);
                st = FT_ERR_STUDY;
                goto done;
            }
            if (sg->index > node->n) {
                ft__diag_set(diag, file, line, col, path,
                             "index %.*s out of range (%.*s has %zu element%s; an index equal "
                             "to the length appends)",
                             (int)sg->len, sg->s, prefix, path, node->n,
                             node->n == 1 ? "" : "s");
                st = FT_ERR_STUDY;
                goto done;
            }
            if (sg->index < node->n)
                k = (long)sg->index;
        }
        if (k >= 0 && last) {
            ft__ynode_free(node->items[k]);
            node->items[k] = value;
            value = NULL;
            goto done;
        }
        if (k >= 0) {
            node = node->items[k];
            continue;
        }
        /* A missing key (or the index one past the end) is created, as if it had been written
         * at this segment: the value at the last segment, else a mapping to descend into. */
        const int keyed = node->kind == FT__Y_MAP;
        ft__ynode *key = keyed ? ft__yscalar_new(sg->s, sg->len, file, line, col) : NULL;
        ft__ynode *child = last ? value : ft__ynode_new(FT__Y_MAP, file, line, col);
        if ((keyed && !key) || !child || ft__ynode_append(node, key, child) != 0) {
            ft__ynode_free(key);
            if (child != value)
                ft__ynode_free(child);
            st = FT_ERR_NOMEM;
            goto done;
        }
        if (last) {
            value = NULL;
            goto done;
        }
        node = child;
    }
done:
    ft__ynode_free(value);
    free(segs);
    if (st == FT_ERR_NOMEM)
        ft__diag_set(diag, file, 0, 0, "", "out of memory");
    return st;
}

const ft__ynode *ft__ytree_get(const ft__ynode *root, const char *path)
{
    size_t n = 0, bad = 0;
    const char *why = NULL;
    seg *segs = malloc((strlen(path) + 1) * sizeof *segs);
    const ft__ynode *node = root;
    if (!segs || parse_path(path, segs, &n, &bad, &why) != 0) {
        free(segs);
        return NULL;
    }
    for (size_t i = 0; node && i < n; i++) {
        const seg *sg = &segs[i];
        const ft__ynode *next = NULL;
        if (node->kind == FT__Y_MAP && !sg->bracket) {
            for (size_t j = 0; j < node->n && !next; j++)
                if (node->keys[j]->len == sg->len && !memcmp(node->keys[j]->text, sg->s, sg->len))
                    next = node->items[j];
        } else if (node->kind == FT__Y_SEQ && sg->numeric && sg->index < node->n) {
            next = node->items[sg->index];
        }
        node = next;
    }
    free(segs);
    return node;
}
