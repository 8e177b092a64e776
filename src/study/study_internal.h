/* floqtrack — internals of the study loader (not installed).
 *
 * The loader works in three steps: libfyaml's event parser builds a small tree of our own
 * (ft__ynode) in which every node keeps its file, line and column; overrides and sweep values
 * are grafted into copies of that tree; the schema walk turns one tree into one ft_study.
 * We keep our own tree rather than libfyaml's document because libfyaml 0.7 does not expose
 * node positions, and every diagnostic must point at a line and column.
 */
#ifndef FT_STUDY_INTERNAL_H
#define FT_STUDY_INTERNAL_H

#include <stdarg.h>
#include <stddef.h>

#include "floqtrack/study.h"

enum { FT__Y_SCALAR = 0, FT__Y_SEQ = 1, FT__Y_MAP = 2 };

#define FT__YF_QUOTED 1u /* scalar written quoted or as a block scalar: never a number */
#define FT__YF_SWEPT 2u  /* node was grafted from a sweep list                        */

/* Nesting limit of a study tree, checked while parsing and when aliases are expanded, so that
 * the recursive copy and free below stay shallow. */
#define FT__YAML_MAX_DEPTH 64
#define FT__STR(x) FT__STR_(x)
#define FT__STR_(x) #x
/* Node limit (aliases included), so that a few lines of aliases cannot expand without bound. */
#define FT__YAML_MAX_NODES 1000000
/* Pairs in one mapping (support_types, sweep are the only open-ended ones). */
#define FT__YAML_MAX_KEYS 10000

typedef struct ft__ynode {
    int kind;
    unsigned flags;
    const char *file; /* diagnostic label: the study path or "--set"; outlives the tree */
    int line;         /* 1-based                                                      */
    int column;       /* 1-based                                                      */
    char *text;       /* scalars: the value, NUL-terminated                           */
    size_t len;       /* scalars: length of text                                      */
    size_t n;         /* sequences: items; mappings: pairs                            */
    size_t cap;
    struct ft__ynode **keys;  /* mappings: key scalars, parallel to items              */
    struct ft__ynode **items; /* sequence items, or mapping values                     */
    struct ft__ynode *link;   /* ft__ynode_free's list of nodes still to free          */
} ft__ynode;

/* Parse YAML text into a tree. file labels every node; col_shift is added to the columns of
 * line 1 (an override value sits after "path=" on the command line). *root is NULL when the
 * text holds no document. On a syntax error fills diag (FT_ERR_STUDY). */
ft_status ft__yaml_parse(const char *text, size_t len, const char *file, int col_shift,
                         ft__ynode **root, ft_diag *diag);

ft__ynode *ft__ynode_new(int kind, const char *file, int line, int column);
ft__ynode *ft__yscalar_new(const char *text, size_t len, const char *file, int line, int column);
void ft__ynode_free(ft__ynode *node);
/* Deep copy; add_flags are or-ed into every copied node. NULL when out of memory. */
ft__ynode *ft__ynode_copy(const ft__ynode *node, unsigned add_flags);
/* Append a pair (mappings, key != NULL) or an item (sequences). Takes ownership of key and
 * value only on success; returns -1 when out of memory. */
int ft__ynode_append(ft__ynode *parent, ft__ynode *key, ft__ynode *value);
/* Index of key in a mapping, or -1. */
long ft__ymap_find(const ft__ynode *map, const char *key);
const ft__ynode *ft__ymap_get(const ft__ynode *map, const char *key);
/* Remove pair i from a mapping and hand back its value (the key is freed). */
ft__ynode *ft__ymap_take(ft__ynode *map, size_t i);
/* The node as compact YAML flow text ("0.55", "[0.5, 0.7]", "{stiffness: 1e8}"), scalars as
 * written, quoted ones re-quoted. malloc'ed; NULL when out of memory. */
char *ft__ynode_text(const ft__ynode *node);

/* Set the node at a key path ("layout.supports[1].x" or "layout.supports.1.x") to value,
 * creating missing mapping keys. Created keys are placed at (file, line, column + offset of
 * the path segment), so that a bad key later points at it. Takes ownership of value in every
 * case. Errors (a path through a scalar, a bad index) fill diag with path as given. */
ft_status ft__ytree_set(ft__ynode *root, const char *path, ft__ynode *value, const char *file,
                        int line, int column, ft_diag *diag);
/* The node at a key path, or NULL when there is none (or the path is not one). */
const ft__ynode *ft__ytree_get(const ft__ynode *root, const char *path);
/* Syntax check of a key path alone; on error *bad_offset is the offending byte. */
int ft__ypath_check(const char *path, size_t *bad_offset, const char **why);

/* Turn one tree into a study. study_path gives the default title. note (may be NULL) is
 * appended to messages about nodes that were not grafted from a sweep, to name the case. */
ft_status ft__study_from_tree(const ft__ynode *root, const char *study_path, const char *note,
                              ft_study *study, ft_diag *diag);
/* The same; search 0 takes the optimise: and fit: sections as given without reading them. */
ft_status ft__study_from_tree_search(const ft__ynode *root, const char *study_path,
                                     const char *note, int search, ft_study *study,
                                     ft_diag *diag);
void ft__study_clear(ft_study *study);

/* Diagnostics. */
void ft__diag_set(ft_diag *diag, const char *file, int line, int column, const char *path,
                  const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;
void ft__diag_vset(ft_diag *diag, const char *file, int line, int column, const char *path,
                   const char *fmt, va_list ap)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 0)))
#endif
    ;

/* Shortest text that reads back as the same double ("0.55", "-1.2e+08"); buf >= 32 bytes. */
void ft__fmt_double(char *buf, size_t len, double value);

#endif
