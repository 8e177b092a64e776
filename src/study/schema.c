/* floqtrack — the study schema: one YAML tree in, one validated ft_study out.
 *
 * The top level; the sections are in schema_model.c, schema_analyses.c and schema_td.c, their
 * shared machinery (key tables, messages, scalars) in schema_core.c (see schema.h).
 */
#include <stdlib.h>
#include <string.h>

#include "study/schema.h"
#include "util/util.h"

static const ft__key top_keys[] = {
    FT__OTHER("title"),      FT__OTHER("rail"),   FT__OTHER("track"),  FT__OTHER("support"),
    FT__OTHER("support_types"), FT__OTHER("foundation"), FT__OTHER("layout"),
    FT__OTHER("defects"),    FT__OTHER("analyses"), FT__OTHER("sweep"),
    FT__OTHER("optimise"),   FT__OTHER("fit")};

/* The file name without folder and extension. */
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

static ft_status parse_title(ft__vctx *c, const ft__ynode *v, void *study)
{
    ft_study *s = study;
    char got[64];
    if (v->kind != FT__Y_SCALAR || (v->len == 0 && !(v->flags & FT__YF_QUOTED)))
        return ft__node_fail(c, v, "expected a string (got %s)", ft__describe(v, got, sizeof got));
    if (ft__escape(NULL, 0, v->text, v->len) != v->len)
        return ft__node_fail(c, v, "a title is one line of text (no control characters)");
    if (v->len >= sizeof s->title)
        return ft__node_fail(c, v, "too long (at most %zu bytes, got %zu)", sizeof s->title - 1,
                             v->len);
    memcpy(s->title, v->text, v->len + 1);
    return FT_OK;
}

void ft__study_clear(ft_study *study)
{
    if (!study)
        return;
    free(study->support_types);
    free(study->custom);
    free(study->custom_resolved);
    ft__optimise_clear(study);
    ft__track_clear(study);
    memset(study, 0, sizeof *study);
}

/* A required top-level key, with what it holds. */
static ft_status need(ft__vctx *c, const ft__ynode *root, const char *key, const char *what)
{
    return ft__ymap_get(root, key) ? FT_OK
                                   : ft__key_fail(c, root, key, "missing required key (%s)", what);
}

static ft_status walk(ft__vctx *c, const ft__ynode *root, ft_study *s)
{
    ft_status st;
    if ((st = ft__check_keys(c, root, top_keys, FT__NKEYS(top_keys))) != FT_OK ||
        (st = ft__section(c, root, "title", parse_title, s, NULL)) != FT_OK ||
        (st = need(c, root, "rail", "the rail: {beam, E, I, mass, ...}")) != FT_OK ||
        (st = ft__section(c, root, "rail", ft__parse_rail, &s->rail, NULL)) != FT_OK ||
        (st = ft__parse_track(c, root, s)) != FT_OK ||
        (st = ft__section(c, root, "support", ft__parse_support, &s->support, &s->has_support)) !=
            FT_OK ||
        (st = ft__section(c, root, "support_types", ft__parse_support_types, s, NULL)) != FT_OK ||
        (st = ft__section(c, root, "foundation", ft__parse_foundation, &s->foundation,
                          &s->has_foundation)) != FT_OK ||
        (st = need(c, root, "layout", "the layout: {kind, ...}")) != FT_OK ||
        (st = ft__check_top_keys_for_kind(c, root, ft__ymap_get(root, "layout"), s)) != FT_OK ||
        (st = ft__section(c, root, "layout", ft__parse_layout, s, NULL)) != FT_OK ||
        (st = ft__section(c, root, "defects", ft__parse_defects, s, NULL)) != FT_OK)
        return st;
    /* an optimisation or a fit needs no analysis of its own: the figures it names say what it
     * computes (its optimum's folder then holds the analyses the study asks for, if any) */
    const int search = ft__ymap_get(root, "optimise") || ft__ymap_get(root, "fit");
    if (!search && (st = need(c, root, "analyses",
                              "what to compute, e.g. {bands: {f_min, f_max, f_step}}")) != FT_OK)
        return st;
    if ((st = ft__section(c, root, "analyses", ft__parse_analyses, s, NULL)) != FT_OK ||
        (st = ft__track_finish(c, root, s)) != FT_OK)
        return st;
    return c->no_search ? FT_OK : ft__parse_search(c, root, s);
}

ft_status ft__study_from_tree(const ft__ynode *root, const char *study_path, const char *note,
                              ft_study *s, ft_diag *diag)
{
    return ft__study_from_tree_search(root, study_path, note, 1, s, diag);
}

ft_status ft__study_from_tree_search(const ft__ynode *root, const char *study_path,
                                     const char *note, int search, ft_study *s, ft_diag *diag)
{
    ft__vctx ctx;
    memset(s, 0, sizeof *s);
    memset(&ctx, 0, sizeof ctx);
    ctx.no_search = !search;
    ctx.diag = diag;
    ctx.note = note;
    ctx.study_path = study_path;
    default_title(study_path, s->title, sizeof s->title);
    ft_status st = walk(&ctx, root, s);
    if (st != FT_OK) {
        if (st == FT_ERR_NOMEM)
            ft__diag_set(diag, root->file, 0, 0, "", "out of memory");
        ft__study_clear(s);
    }
    return st;
}
