/* floqtrack — ft_study_load: read, override, expand the sweep, validate every case.
 *
 * Order matters and is part of the contract: overrides are applied to the document first (so
 * --set can also change the sweep), then the sweep is taken out and each case is a copy of
 * the document with that case's values set at their key paths, validated as a whole. A value
 * in a sweep list therefore gets exactly the checks the same value would get in place.
 */
#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_internal.h"
#include "util/util.h"

#define MAX_FILE_BYTES (16u * 1024u * 1024u)
#define MAX_CASES 100000u

static const char set_label[] = "--set";

static ft_status read_file(const char *path, char **text, size_t *len, ft_diag *diag)
{
    FILE *fp = fopen(path, "rb");
    char *buf = NULL;
    size_t used = 0, cap = 0;

    *text = NULL;
    *len = 0;
    if (!fp) {
        ft__diag_set(diag, path, 0, 0, "", "cannot read the study file: %s", strerror(errno));
        return FT_ERR_IO;
    }
    for (;;) {
        if (used == cap) {
            size_t ncap = cap ? 2 * cap : 8192;
            char *nbuf;
            if (ncap > MAX_FILE_BYTES + 1)
                ncap = MAX_FILE_BYTES + 1;
            if (used == ncap) {
                free(buf);
                fclose(fp);
                ft__diag_set(diag, path, 0, 0, "", "study file too large (more than %u bytes)",
                             MAX_FILE_BYTES);
                return FT_ERR_IO;
            }
            nbuf = realloc(buf, ncap);
            if (!nbuf) {
                free(buf);
                fclose(fp);
                ft__diag_set(diag, path, 0, 0, "", "out of memory");
                return FT_ERR_NOMEM;
            }
            buf = nbuf;
            cap = ncap;
        }
        size_t got = fread(buf + used, 1, cap - used, fp);
        used += got;
        if (got == 0) {
            if (ferror(fp)) {
                int e = errno;
                free(buf);
                fclose(fp);
                ft__diag_set(diag, path, 0, 0, "", "cannot read the study file: %s",
                             strerror(e ? e : EIO));
                return FT_ERR_IO;
            }
            break;
        }
    }
    fclose(fp);
    *text = buf;
    *len = used;
    return FT_OK;
}

/* --set sweep.KEY.PATH=[...]: the keys of a sweep are themselves key paths, so everything
 * after "sweep." is one key of the sweep mapping, not a path into it. Takes ownership of
 * value. */
static ft_status set_sweep_entry(ft__ynode *root, const char *key, ft__ynode *value, ft_diag *diag)
{
    long si = ft__ymap_find(root, "sweep"), ki;
    ft__ynode *sweep, *knode;

    if (si < 0) {
        ft__ynode *skey = ft__yscalar_new("sweep", 5, set_label, 1, 1);
        sweep = ft__ynode_new(FT__Y_MAP, set_label, 1, 1);
        if (!skey || !sweep || ft__ynode_append(root, skey, sweep) != 0) {
            ft__ynode_free(skey);
            ft__ynode_free(sweep);
            ft__ynode_free(value);
            return FT_ERR_NOMEM;
        }
    } else {
        sweep = root->items[si];
    }
    if (sweep->kind != FT__Y_MAP) {
        ft__diag_set(diag, set_label, 1, 1, "sweep",
                     "sweep is not a mapping (there is no key %s below it)", key);
        ft__ynode_free(value);
        return FT_ERR_STUDY;
    }
    if ((ki = ft__ymap_find(sweep, key)) >= 0) {
        ft__ynode_free(sweep->items[ki]);
        sweep->items[ki] = value;
        return FT_OK;
    }
    knode = ft__yscalar_new(key, strlen(key), set_label, 1, 7);
    if (!knode || ft__ynode_append(sweep, knode, value) != 0) {
        ft__ynode_free(knode);
        ft__ynode_free(value);
        return FT_ERR_NOMEM;
    }
    return FT_OK;
}

/* One --set: parse the value as YAML placed after "path=" on line 1, graft it in. */
static ft_status apply_override(ft__ynode *root, const ft_override *ov, ft_diag *diag)
{
    size_t plen = strlen(ov->path), bad;
    const char *why;
    ft__ynode *value = NULL;
    ft_status st;

    if (ft__ypath_check(ov->path, &bad, &why) != 0) {
        ft__diag_set(diag, set_label, 1, (int)bad + 1, ov->path, "%s", why);
        return FT_ERR_STUDY;
    }
    st = ft__yaml_parse(ov->value, strlen(ov->value), set_label, (int)plen + 1, &value, diag);
    if (st == FT_ERR_STUDY) {
        /* A syntax error inside the value is about this override's key. libfyaml places an
         * error at the end of the input on the line after it; the command line has one line,
         * so point just past the value instead. */
        snprintf(diag->path, sizeof diag->path, "%s", ov->path);
        if (diag->line > 1 && !strchr(ov->value, '\n')) {
            diag->line = 1;
            diag->column = (int)(plen + 1 + strlen(ov->value) + 1);
        }
        return st;
    }
    if (st != FT_OK)
        return st;
    if (!value) {
        ft__diag_set(diag, set_label, 1, (int)plen + 2, ov->path,
                     "missing value (expected --set %s=VALUE)", ov->path);
        return FT_ERR_STUDY;
    }
    if (strncmp(ov->path, "sweep.", 6) == 0 && ov->path[6])
        return set_sweep_entry(root, ov->path + 6, value, diag);
    return ft__ytree_set(root, ov->path, value, set_label, 1, 1, diag);
}

typedef struct swept {
    const ft__ynode *key; /* the key path as written, with its position */
    const ft__ynode *list;
} swept;

static void free_case(ft_study_case *c)
{
    ft__study_clear(&c->study);
    for (size_t j = 0; j < c->n_swept; j++) {
        if (c->swept_paths)
            free(c->swept_paths[j]);
        if (c->swept_values)
            free(c->swept_values[j]);
    }
    free(c->swept_paths);
    free(c->swept_values);
    memset(c, 0, sizeof *c);
}

void ft_study_set_free(ft_study_set *set)
{
    if (!set)
        return;
    for (size_t i = 0; i < set->n_cases; i++)
        free_case(&set->cases[i]);
    free(set->cases);
    free(set->path);
    memset(set, 0, sizeof *set);
}

/* Read the sweep mapping: its key paths and lists, zip, and the number of cases. */
static ft_status read_sweep(const ft__ynode *sw, swept **out, size_t *n_out, int *zip,
                            size_t *n_cases, ft_diag *diag)
{
    swept *entries;
    size_t n = 0;
    char path[300];

    *out = NULL;
    *n_out = 0;
    *zip = 0;
    if (sw->kind != FT__Y_MAP) {
        ft__diag_set(diag, sw->file, sw->line, sw->column, "sweep",
                     "expected a mapping of key paths to lists of values, e.g. "
                     "{layout.spacing: [0.55, 0.6]}");
        return FT_ERR_STUDY;
    }
    entries = calloc(sw->n ? sw->n : 1, sizeof *entries);
    if (!entries)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < sw->n; i++) {
        const ft__ynode *k = sw->keys[i], *v = sw->items[i];
        size_t bad;
        const char *why;
        snprintf(path, sizeof path, "sweep.%s", k->text);
        if (strcmp(k->text, "zip") == 0) {
            if (v->kind == FT__Y_SCALAR && !(v->flags & FT__YF_QUOTED) &&
                (strcmp(v->text, "true") == 0 || strcmp(v->text, "True") == 0 ||
                 strcmp(v->text, "TRUE") == 0)) {
                *zip = 1;
            } else if (v->kind == FT__Y_SCALAR && !(v->flags & FT__YF_QUOTED) &&
                       (strcmp(v->text, "false") == 0 || strcmp(v->text, "False") == 0 ||
                        strcmp(v->text, "FALSE") == 0)) {
                *zip = 0;
            } else {
                ft__diag_set(diag, v->file, v->line, v->column, path,
                             "expected true or false (zip: true pairs the lists instead of "
                             "taking every combination)");
                free(entries);
                return FT_ERR_STUDY;
            }
            continue;
        }
        if (ft__ypath_check(k->text, &bad, &why) != 0) {
            ft__diag_set(diag, k->file, k->line, k->column + (int)bad, path, "%s", why);
            free(entries);
            return FT_ERR_STUDY;
        }
        if (strcmp(k->text, "sweep") == 0 || strncmp(k->text, "sweep.", 6) == 0 ||
            strncmp(k->text, "sweep[", 6) == 0) {
            ft__diag_set(diag, k->file, k->line, k->column, path,
                         "a sweep cannot change the sweep itself");
            free(entries);
            return FT_ERR_STUDY;
        }
        if (v->kind != FT__Y_SEQ || v->n == 0) {
            ft__diag_set(diag, v->file, v->line, v->column, path,
                         "expected a non-empty list of values (got %s)",
                         v->kind == FT__Y_SEQ   ? "an empty list"
                         : v->kind == FT__Y_MAP ? "a mapping"
                                                : "a single value; write [value] for one case");
            free(entries);
            return FT_ERR_STUDY;
        }
        entries[n].key = k;
        entries[n].list = v;
        n++;
    }
    if (n == 0) {
        ft__diag_set(diag, sw->file, sw->line, sw->column, "sweep",
                     "expected at least one key path to sweep, e.g. "
                     "{layout.spacing: [0.55, 0.6]}");
        free(entries);
        return FT_ERR_STUDY;
    }
    if (*zip) {
        for (size_t j = 1; j < n; j++)
            if (entries[j].list->n != entries[0].list->n) {
                const ft__ynode *l = entries[j].list;
                snprintf(path, sizeof path, "sweep.%s", entries[j].key->text);
                ft__diag_set(diag, l->file, l->line, l->column, path,
                             "zip: true needs lists of equal length (%s has %zu values, this "
                             "list has %zu)",
                             entries[0].key->text, entries[0].list->n, l->n);
                free(entries);
                return FT_ERR_STUDY;
            }
        *n_cases = entries[0].list->n;
    } else {
        size_t total = 1;
        for (size_t j = 0; j < n; j++) {
            if (entries[j].list->n > MAX_CASES / total) {
                ft__diag_set(diag, sw->file, sw->line, sw->column, "sweep",
                             "too many cases (more than %u)", MAX_CASES);
                free(entries);
                return FT_ERR_STUDY;
            }
            total *= entries[j].list->n;
        }
        *n_cases = total;
    }
    if (*n_cases > MAX_CASES) {
        ft__diag_set(diag, sw->file, sw->line, sw->column, "sweep", "too many cases (more than %u)",
                     MAX_CASES);
        free(entries);
        return FT_ERR_STUDY;
    }
    *out = entries;
    *n_out = n;
    return FT_OK;
}

/* Index of the value of entry j in case ci: the first entry varies slowest. */
static size_t value_index(const swept *e, size_t n, size_t j, size_t ci, int zip)
{
    size_t stride = 1;
    if (zip)
        return ci;
    for (size_t k = j + 1; k < n; k++)
        stride *= e[k].list->n;
    return (ci / stride) % e[j].list->n;
}

/* A case: a copy of the document with values[j] grafted at the key path keys[j] (as written,
 * with their positions), validated. note (or NULL) is appended to a validation error; the
 * paths and the values' text are recorded in the case. */
static ft_status graft_case(const ft__ynode *root, const char *path, int search,
                            const ft__ynode *const *keys,
                            const ft__ynode *const *values, size_t n, const char *note,
                            ft_study_case *out, ft_diag *diag)
{
    ft__ynode *doc = ft__ynode_copy(root, 0);
    ft_status st = FT_OK;

    memset(out, 0, sizeof *out);
    if (!doc)
        return FT_ERR_NOMEM;
    if (n > 0) {
        out->swept_paths = calloc(n, sizeof *out->swept_paths);
        out->swept_values = calloc(n, sizeof *out->swept_values);
        if (!out->swept_paths || !out->swept_values) {
            st = FT_ERR_NOMEM;
            goto done;
        }
    }
    for (size_t j = 0; j < n; j++) {
        ft__ynode *value = ft__ynode_copy(values[j], FT__YF_SWEPT);
        out->swept_paths[j] = ft__strdup(keys[j]->text);
        out->swept_values[j] = ft__ynode_text(values[j]);
        out->n_swept = j + 1;
        if (!value || !out->swept_paths[j] || !out->swept_values[j]) {
            ft__ynode_free(value);
            st = FT_ERR_NOMEM;
            goto done;
        }
        /* Keys the path creates sit where the path is written. */
        st = ft__ytree_set(doc, keys[j]->text, value, keys[j]->file, keys[j]->line,
                           keys[j]->column + ((keys[j]->flags & FT__YF_QUOTED) ? 1 : 0), diag);
        if (st != FT_OK)
            goto done;
    }
    st = ft__study_from_tree_search(doc, path, note, search, &out->study, diag);
done:
    ft__ynode_free(doc);
    if (st != FT_OK) {
        if (st == FT_ERR_NOMEM)
            ft__diag_set(diag, path, 0, 0, "", "out of memory");
        free_case(out);
    }
    return st;
}

/* Build sweep case ci. Case 1 is validated without naming it: an error there is most likely
 * in the document itself. A later case fails only through its values. */
static ft_status build_case(const ft__ynode *root, const char *path, int search, const swept *e,
                            size_t n,
                            size_t ci, size_t n_cases, int zip, ft_study_case *out, ft_diag *diag)
{
    const ft__ynode **keys = calloc(n ? n : 1, sizeof *keys);
    const ft__ynode **values = calloc(n ? n : 1, sizeof *values);
    char note[512];
    size_t used = (size_t)snprintf(note, sizeof note, " (in sweep case %zu of %zu:", ci + 1,
                                   n_cases);
    ft_status st = FT_OK;
    if (!keys || !values) {
        st = FT_ERR_NOMEM;
        goto out;
    }
    for (size_t j = 0; j < n; j++) {
        keys[j] = e[j].key;
        values[j] = e[j].list->items[value_index(e, n, j, ci, zip)];
        char *text = ft__ynode_text(values[j]);
        if (!text) {
            st = FT_ERR_NOMEM;
            goto out;
        }
        if (used < sizeof note)
            used += (size_t)snprintf(note + used, sizeof note - used, "%s %s = %s", j ? "," : "",
                                     keys[j]->text, text);
        free(text);
    }
    if (used < sizeof note)
        snprintf(note + used, sizeof note - used, ")");
    st = graft_case(root, path, search, keys, values, n, ci > 0 ? note : NULL, out, diag);
out:
    if (st == FT_ERR_NOMEM)
        ft__diag_set(diag, path, 0, 0, "", "out of memory");
    free(keys);
    free(values);
    return st;
}

/* A compare variant name: a folder name. */
static int good_name(const ft__ynode *n)
{
    if (n->kind != FT__Y_SCALAR || n->len == 0 || n->len > 63)
        return 0;
    if (n->text[0] == '.')
        return 0;
    for (size_t i = 0; i < n->len; i++) {
        const char ch = n->text[i];
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '-' || ch == '_' || ch == '.'))
            return 0;
    }
    return 1;
}

/* Check the compare list: 1 to 64 mappings, each with a unique, folder-safe name. */
static ft_status read_compare(const ft__ynode *cmp, ft_diag *diag)
{
    if (cmp->kind != FT__Y_SEQ || cmp->n == 0 || cmp->n > 64) {
        ft__diag_set(diag, cmp->file, cmp->line, cmp->column, "compare",
                     "expected a list of 1 to 64 variants, e.g. - {name: soft-pads, "
                     "support.pad.stiffness: 60e6}");
        return FT_ERR_STUDY;
    }
    for (size_t i = 0; i < cmp->n; i++) {
        const ft__ynode *v = cmp->items[i], *name;
        char where[64];
        snprintf(where, sizeof where, "compare[%zu]", i);
        if (v->kind != FT__Y_MAP) {
            ft__diag_set(diag, v->file, v->line, v->column, where,
                         "expected a mapping {name, key.path: value, ...}");
            return FT_ERR_STUDY;
        }
        if (!(name = ft__ymap_get(v, "name"))) {
            ft__diag_set(diag, v->file, v->line, v->column, where,
                         "missing required key name (the variant's output folder)");
            return FT_ERR_STUDY;
        }
        snprintf(where, sizeof where, "compare[%zu].name", i);
        if (!good_name(name)) {
            ft__diag_set(diag, name->file, name->line, name->column, where,
                         "expected a folder name: letters, digits, '-', '_', '.' (at most 63)");
            return FT_ERR_STUDY;
        }
        for (size_t j = 0; j < i; j++) {
            const ft__ynode *other = ft__ymap_get(cmp->items[j], "name");
            if (other->len == name->len && memcmp(other->text, name->text, name->len) == 0) {
                ft__diag_set(diag, name->file, name->line, name->column, where,
                             "two variants are named %s", name->text);
                return FT_ERR_STUDY;
            }
        }
    }
    return FT_OK;
}

/* Build compare variant vi: the variant's keys (all but name) grafted into the document. */
static ft_status build_variant(const ft__ynode *root, const char *path, int search,
                               const ft__ynode *var,
                               size_t vi, ft_study_case *out, ft_diag *diag)
{
    const ft__ynode **keys = calloc(var->n, sizeof *keys);
    const ft__ynode **values = calloc(var->n, sizeof *values);
    const ft__ynode *name = ft__ymap_get(var, "name");
    char note[160];
    size_t k = 0;
    ft_status st = FT_ERR_NOMEM;
    if (keys && values) {
        for (size_t i = 0; i < var->n; i++)
            if (strcmp(var->keys[i]->text, "name") != 0) {
                keys[k] = var->keys[i];
                values[k++] = var->items[i];
            }
        snprintf(note, sizeof note, " (in compare variant %s)", name->text);
        st = graft_case(root, path, search, keys, values, k, vi > 0 ? note : NULL, out, diag);
        if (st == FT_OK) {
            memcpy(out->name, name->text, name->len);
            out->name[name->len] = '\0';
        }
    } else {
        ft__diag_set(diag, path, 0, 0, "", "out of memory");
    }
    free(keys);
    free(values);
    return st;
}

/* A study document ready to be cut into cases: the tree after the overrides, with the sweep
 * or compare list taken out (ft_study_plan, study.h). */
struct ft_study_plan {
    char *path;
    ft__ynode *root, *sweep, *compare;
    swept *entries;
    size_t n_entries, n_cases;
    int zip, is_sweep, is_compare;
    int no_search; /* one case of a search: optimise and fit taken as given, not read */
};

static void plan_clear(ft_study_plan *p)
{
    free(p->entries);
    ft__ynode_free(p->compare);
    ft__ynode_free(p->sweep);
    ft__ynode_free(p->root);
    free(p->path);
    memset(p, 0, sizeof *p);
}

/* Read the file, apply the overrides, take out and check the sweep or compare list. */
static ft_status prepare(const char *path, const ft_override *overrides, size_t n_overrides,
                         int one_case, ft_study_plan *p, ft_diag *diag)
{
    char *text = NULL;
    size_t len = 0;
    long si;
    ft_status st;

    memset(p, 0, sizeof *p);
    p->n_cases = 1;
    if ((st = read_file(path, &text, &len, diag)) != FT_OK)
        return st;
    st = ft__yaml_parse(text, len, path, 0, &p->root, diag);
    free(text);
    if (st != FT_OK)
        return st;
    ft__ynode *root = p->root;
    if (!root || (root->kind == FT__Y_SCALAR && root->len == 0 && !(root->flags & FT__YF_QUOTED))) {
        ft__diag_set(diag, path, 1, 1, "",
                     "empty study (expected a mapping with rail, support, layout and analyses)");
        return FT_ERR_STUDY;
    }
    if (root->kind != FT__Y_MAP) {
        ft__diag_set(diag, path, 1, 1, "",
                     "expected a mapping at the top level (rail, support, layout, analyses)");
        return FT_ERR_STUDY;
    }
    for (size_t i = 0; i < n_overrides; i++)
        if ((st = apply_override(root, &overrides[i], diag)) != FT_OK)
            return st;
    if (one_case) {
        /* the study as one case: what would make more of it is left out, and its search keys
         * are taken as given without being read (a study that only searches needs no
         * analyses, and a point of the search must not read the measured data again) */
        static const char *const drop[] = {"sweep", "compare"};
        for (size_t i = 0; i < 2; i++)
            if ((si = ft__ymap_find(root, drop[i])) >= 0)
                ft__ynode_free(ft__ymap_take(root, (size_t)si));
        p->no_search = 1;
    }

    if ((si = ft__ymap_find(root, "compare")) >= 0) {
        if (ft__ymap_find(root, "sweep") >= 0) {
            const ft__ynode *k = root->keys[ft__ymap_find(root, "sweep")];
            ft__diag_set(diag, k->file, k->line, k->column, "sweep",
                         "give sweep or compare, not both");
            return FT_ERR_STUDY;
        }
        p->compare = ft__ymap_take(root, (size_t)si);
        if ((st = read_compare(p->compare, diag)) != FT_OK)
            return st;
        p->is_compare = 1;
        p->n_cases = p->compare->n;
    }
    if ((si = ft__ymap_find(root, "sweep")) >= 0) {
        p->sweep = ft__ymap_take(root, (size_t)si);
        p->is_sweep = 1;
        if ((st = read_sweep(p->sweep, &p->entries, &p->n_entries, &p->zip, &p->n_cases, diag))
            != FT_OK)
            return st;
    }
    p->path = ft__strdup(path);
    return p->path ? FT_OK : FT_ERR_NOMEM;
}

static ft_status build_one(const ft_study_plan *p, size_t ci, ft_study_case *out, ft_diag *diag)
{
    if (p->compare)
        return build_variant(p->root, p->path, !p->no_search, p->compare->items[ci], ci, out,
                             diag);
    return build_case(p->root, p->path, !p->no_search, p->entries, p->n_entries, ci, p->n_cases,
                      p->zip, out, diag);
}

static ft_status load(const char *path, const ft_override *overrides, size_t n_overrides,
                      int one_case, ft_study_set *set, ft_diag *diag)
{
    ft_study_plan p;
    ft_status st = prepare(path, overrides, n_overrides, one_case, &p, diag);
    if (st == FT_OK) {
        set->is_sweep = p.is_sweep;
        set->is_compare = p.is_compare;
        set->path = ft__strdup(path);
        set->cases = calloc(p.n_cases, sizeof *set->cases);
        if (!set->path || !set->cases)
            st = FT_ERR_NOMEM;
    }
    for (size_t ci = 0; st == FT_OK && ci < p.n_cases; ci++) {
        st = build_one(&p, ci, &set->cases[ci], diag);
        if (st == FT_OK)
            set->n_cases = ci + 1;
    }
    plan_clear(&p);
    if (st == FT_ERR_NOMEM)
        ft__diag_set(diag, path, 0, 0, "", "out of memory");
    return st;
}

/* The arguments of ft_study_load and ft_study_plan_open (out: the output pointer is given):
 * FT_OK, or FT_ERR_INVALID with the message in diag. */
static ft_status check_load_args(ft_diag *diag, int out, const char *function, const char *path,
                                 const ft_override *overrides, size_t n_overrides)
{
    if (!path || !out || (n_overrides && !overrides)) {
        ft__diag_set(diag, path ? path : "", 0, 0, "", "invalid argument to %s", function);
        return FT_ERR_INVALID;
    }
    for (size_t i = 0; i < n_overrides; i++)
        if (!overrides[i].path || !overrides[i].value) {
            ft__diag_set(diag, set_label, 0, 0, "", "override %zu has no path or no value", i);
            return FT_ERR_INVALID;
        }
    return FT_OK;
}

static ft_status load_locale(const char *path, const ft_override *overrides, size_t n_overrides,
                             int one_case, ft_study_set *set, ft_diag *diag)
{
    ft_diag scratch;
    ft_status st;
    locale_t c_locale, old_locale = (locale_t)0;

    if (!diag)
        diag = &scratch;
    memset(diag, 0, sizeof *diag);
    if (set)
        memset(set, 0, sizeof *set);
    st = check_load_args(diag, set != NULL, "ft_study_load", path, overrides, n_overrides);
    if (st != FT_OK)
        return st;

    /* Numbers in a study are always read with a '.' decimal point, whatever locale the
     * program runs under: switch this thread to the C locale for the duration of the load. */
    c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (c_locale)
        old_locale = uselocale(c_locale);

    st = load(path, overrides, n_overrides, one_case, set, diag);

    if (c_locale) {
        uselocale(old_locale);
        freelocale(c_locale);
    }
    if (st != FT_OK)
        ft_study_set_free(set);
    return st;
}

ft_status ft_study_load(const char *path, const ft_override *overrides, size_t n_overrides,
                        ft_study_set *set, ft_diag *diag)
{
    return load_locale(path, overrides, n_overrides, 0, set, diag);
}

ft_status ft_study_load_case(const char *path, const ft_override *overrides, size_t n_overrides,
                             ft_study_set *set, ft_diag *diag)
{
    return load_locale(path, overrides, n_overrides, 1, set, diag);
}

/* ---- plans: the cases built one at a time (study.h) ---------------------------------------- */

/* Run f in the C numeric locale (see load_locale). */
static locale_t c_numeric_begin(locale_t *old)
{
    locale_t c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    *old = c ? uselocale(c) : (locale_t)0;
    return c;
}

static void c_numeric_end(locale_t c, locale_t old)
{
    if (c) {
        uselocale(old);
        freelocale(c);
    }
}

/* Is case ci one of the sample (study.h, ft_study_plan_sampled): every case of a small study,
 * of a zip sweep or a comparison (one case per value written); of a larger product sweep, the
 * cases with at most one key away from its first value, and the last case. */
static int sampled(const ft_study_plan *p, size_t ci)
{
    if (p->n_cases <= FT_STUDY_PLAN_ALL || !p->is_sweep || p->zip || ci + 1 == p->n_cases)
        return 1;
    size_t away = 0;
    for (size_t j = 0; j < p->n_entries && away < 2; j++)
        away += value_index(p->entries, p->n_entries, j, ci, 0) != 0;
    return away < 2;
}

/* The sampled case after ci: the next case that changes one key's value from the first (the
 * last key's values, then every stride of the others), without walking the cases between. */
static size_t next_sampled(const ft_study_plan *p, size_t ci)
{
    if (sampled(p, ci + 1) || ci + 1 >= p->n_cases)
        return ci + 1;
    size_t best = p->n_cases - 1, stride = 1;
    for (size_t j = p->n_entries; j-- > 0; stride *= p->entries[j].list->n) {
        /* the cases of key j alone: i * stride, i = 1 .. n_j - 1 */
        const size_t i = ci / stride + 1;
        if (i < p->entries[j].list->n && i * stride > ci && i * stride < best)
            best = i * stride;
    }
    return best;
}

int ft_study_plan_sampled(const ft_study_plan *plan, size_t ci)
{
    return plan && ci < plan->n_cases && sampled(plan, ci);
}

size_t ft_study_plan_axes(const ft_study_plan *plan, size_t *lengths, size_t cap)
{
    if (!plan || !plan->is_sweep || plan->zip)
        return 0;
    for (size_t j = 0; lengths && j < plan->n_entries && j < cap; j++)
        lengths[j] = plan->entries[j].list->n;
    return plan->n_entries;
}

size_t ft_study_plan_next_sampled(const ft_study_plan *plan, size_t ci)
{
    return plan && ci < plan->n_cases ? next_sampled(plan, ci) : (size_t)-1;
}

size_t ft_study_plan_swept_text(const ft_study_plan *plan, size_t ci, size_t k, char *path,
                                size_t path_len, char *value, size_t value_len)
{
    if (!plan || !plan->is_sweep || ci >= plan->n_cases)
        return 0;
    if (k < plan->n_entries) {
        const swept *e = &plan->entries[k];
        char *text = ft__ynode_text(e->list->items[value_index(plan->entries, plan->n_entries, k,
                                                               ci, plan->zip)]);
        snprintf(path, path_len, "%s", e->key->text);
        snprintf(value, value_len, "%s", text ? text : "");
        free(text);
    }
    return plan->n_entries;
}

ft_status ft_study_plan_open(const char *path, const ft_override *overrides, size_t n_overrides,
                             ft_study_plan **plan, ft_diag *diag)
{
    ft_diag scratch;
    if (!diag)
        diag = &scratch;
    memset(diag, 0, sizeof *diag);
    if (plan)
        *plan = NULL;
    ft_status st = check_load_args(diag, plan != NULL, "ft_study_plan_open", path, overrides,
                                   n_overrides);
    if (st != FT_OK)
        return st;
    ft_study_plan *p = calloc(1, sizeof *p);
    if (!p) {
        ft__diag_set(diag, path, 0, 0, "", "out of memory");
        return FT_ERR_NOMEM;
    }
    locale_t old, c = c_numeric_begin(&old);
    st = prepare(path, overrides, n_overrides, 0, p, diag);
    /* the sample is validated now, as ft_study_load validates every case, and let go; the
     * other cases are validated when they are built (ft_study_plan_case) */
    for (size_t ci = 0; st == FT_OK && ci < p->n_cases; ci = next_sampled(p, ci)) {
        ft_study_case one;
        st = build_one(p, ci, &one, diag);
        if (st == FT_OK)
            free_case(&one);
    }
    c_numeric_end(c, old);
    if (st != FT_OK) {
        if (st == FT_ERR_NOMEM)
            ft__diag_set(diag, path, 0, 0, "", "out of memory");
        plan_clear(p);
        free(p);
        return st;
    }
    *plan = p;
    return FT_OK;
}

size_t ft_study_plan_count(const ft_study_plan *plan) { return plan ? plan->n_cases : 0; }
int ft_study_plan_is_sweep(const ft_study_plan *plan) { return plan && plan->is_sweep; }
int ft_study_plan_is_compare(const ft_study_plan *plan) { return plan && plan->is_compare; }

ft_status ft_study_plan_case(const ft_study_plan *plan, size_t ci, ft_study_set *one,
                             ft_diag *diag)
{
    ft_diag scratch;
    if (!diag)
        diag = &scratch;
    memset(diag, 0, sizeof *diag);
    if (one)
        memset(one, 0, sizeof *one);
    if (!plan || !one || ci >= plan->n_cases) {
        ft__diag_set(diag, plan ? plan->path : "", 0, 0, "", "invalid argument to "
                     "ft_study_plan_case");
        return FT_ERR_INVALID;
    }
    one->is_sweep = plan->is_sweep;
    one->is_compare = plan->is_compare;
    one->path = ft__strdup(plan->path);
    one->cases = calloc(1, sizeof *one->cases);
    ft_status st = one->path && one->cases ? FT_OK : FT_ERR_NOMEM;
    if (st == FT_OK) {
        locale_t old, c = c_numeric_begin(&old);
        st = build_one(plan, ci, &one->cases[0], diag);
        c_numeric_end(c, old);
        one->n_cases = st == FT_OK;
    }
    if (st != FT_OK)
        ft_study_set_free(one);
    return st;
}

void ft_study_plan_free(ft_study_plan *plan)
{
    if (!plan)
        return;
    plan_clear(plan);
    free(plan);
}

/* The node a key path names in case ci: a swept or compared value at or above the path (as
 * written in the sweep: or compare: list), else the path in the document, else its nearest
 * parent there (a key left to its default). NULL when nothing of it is written. */
static const ft__ynode *case_node(const ft_study_plan *p, size_t ci, const char *path)
{
    const ft__ynode *var = p->compare && ci < p->compare->n ? p->compare->items[ci] : NULL;
    const size_t nk = var ? var->n : p->n_entries;
    for (size_t j = 0; j < nk; j++) {
        const ft__ynode *key = var ? var->keys[j] : p->entries[j].key;
        const size_t kl = key->len;
        if (strncmp(path, key->text, kl) != 0 || (path[kl] && path[kl] != '.' && path[kl] != '['))
            continue;
        const ft__ynode *value = var ? var->items[j]
                                     : p->entries[j].list->items[value_index(
                                           p->entries, p->n_entries, j, ci, p->zip)];
        const ft__ynode *below = path[kl] ? ft__ytree_get(value, path + kl + (path[kl] == '.'))
                                          : NULL;
        return below ? below : value;
    }
    char at[256];
    snprintf(at, sizeof at, "%s", path);
    while (at[0]) {
        const ft__ynode *node = ft__ytree_get(p->root, at);
        if (node)
            return node;
        char *cut = strrchr(at, '.'), *br = strrchr(at, '[');
        cut = br > cut ? br : cut;
        *(cut ? cut : at) = '\0';
    }
    return NULL;
}

int ft_study_plan_key_diag(const ft_study_plan *plan, size_t ci, const char *message,
                           ft_diag *diag)
{
    memset(diag, 0, sizeof *diag);
    if (!plan || !message)
        return 0;
    /* "key.path: what is wrong": a key path has no spaces */
    const char *colon = strstr(message, ": ");
    const size_t plen = colon ? (size_t)(colon - message) : 0;
    int found = 0;
    if (colon && plen > 0 && plen < sizeof diag->path && !memchr(message, ' ', plen)) {
        char path[sizeof diag->path];
        memcpy(path, message, plen);
        path[plen] = '\0';
        const ft__ynode *node = case_node(plan, ci, path);
        if (node) {
            ft__diag_set(diag, node->file, node->line, node->column, path, "%s", colon + 2);
            found = 1;
        }
    }
    if (!found)
        ft__diag_set(diag, plan->path, 0, 0, "", "%s", message);
    return found;
}
