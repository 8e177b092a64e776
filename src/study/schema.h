/* floqtrack — the study schema's shared machinery (internal to src/study).
 *
 * The schema is split by section: schema_core.c (this header: key paths, messages, scalars,
 * key tables), schema_model.c (rail, support, layout, defects), schema_analyses.c (bands,
 * receptance, moving load, crosscheck), schema_td.c (time domain) and schema.c (the whole
 * study). Each section is a table of key descriptors (ft__key) read by ft__read_keys, plus the
 * few rules a table cannot say (which keys a kind of layout takes, "either A or B", ranges that
 * depend on another key). Defaults are never spelled here: a section's struct is filled by its
 * library defaults function (ft_bands_request_defaults, ft_layout_defaults, ...) or the study
 * struct's own defaults function before its table is read, and a key that is absent leaves
 * the default in place.
 */
#ifndef FT_STUDY_SCHEMA_H
#define FT_STUDY_SCHEMA_H

#include <stddef.h>

#include "study/study_internal.h"

/* Largest frequency grid (bands, receptance). */
#define FT__MAX_GRID_POINTS 10000000

typedef struct ft__vctx {
    ft_diag *diag;
    const char *note;       /* names the sweep case in messages about nodes it did not change */
    const char *study_path; /* the study file: files it names are relative to its folder     */
    char path[256];
    size_t plen;
    int no_search;          /* the optimise: and fit: sections are taken as given, not read
                               (a search checking its own bounds)                            */
} ft__vctx;

/* Rules for numbers. */
enum { FT__R_ANY = 0, FT__R_POS = 1, FT__R_NONNEG = 2 };

/* What a key holds. FT__K_OTHER: a key the section reads by its own rules (it is listed so
 * that the section's keys are one table, in the documented order). */
typedef enum ft__ktype {
    FT__K_NUMBER = 0, /* double, checked by rule                 */
    FT__K_COUNT = 1,  /* size_t, an integer in [min, max]        */
    FT__K_BOOL = 2,   /* int 0/1, the words false and true       */
    FT__K_OTHER = 3
} ft__ktype;

/* One key of a mapping: name, type, where it goes (offsetof in the section's struct), whether
 * it must be given, its allowed range, what it is with its unit (" (Young's modulus, Pa)",
 * shown when a required key is missing) and its SI unit as the suffix of its column in
 * cases.csv (docs/outputs.md: "pa", "n_per_m", ...; NULL for a pure number, a count, a word,
 * a speed, whose unit the study chooses, or a key whose name ends in its unit, angle_deg).
 * The unit is stated here only: ft_study_key_unit reads it from the sections' tables
 * (the ft__key_section lists below, key_units.c). */
typedef struct ft__key {
    const char *name;
    ft__ktype type;
    size_t offset;
    int required;
    int rule;               /* FT__K_NUMBER: FT__R_*          */
    long long min, max;     /* FT__K_COUNT: the allowed range */
    const char *doc;
    const char *unit;
} ft__key;

/* A key the section reads by its own rules. */
#define FT__OTHER(name) {name, FT__K_OTHER, 0, 0, 0, 0, 0, NULL, NULL}
/* ... that has a unit (a list of lengths). */
#define FT__OTHER_UNIT(name, unit) {name, FT__K_OTHER, 0, 0, 0, 0, 0, NULL, unit}

#define FT__NKEYS(table) (sizeof(table) / sizeof((table)[0]))

/* A table of keys with units, named by the last components of the path of the mapping that
 * holds it ("pad": support.pad and support_types.<name>.pad; "support.sleeper"): the tables
 * ft_study_key_unit looks a swept key up in. Each schema file lists its own. */
typedef struct ft__key_section {
    const char *tail;
    const ft__key *keys;
    size_t n;
} ft__key_section;
enum { FT__MODEL_UNIT_SECTIONS = 6, FT__ANALYSES_UNIT_SECTIONS = 4, FT__TD_UNIT_SECTIONS = 4 };
extern const ft__key_section ft__model_unit_sections[FT__MODEL_UNIT_SECTIONS];
extern const ft__key_section ft__analyses_unit_sections[FT__ANALYSES_UNIT_SECTIONS];
extern const ft__key_section ft__td_unit_sections[FT__TD_UNIT_SECTIONS];

/* A set of words (the names of an enum): name(v) for v = 0, 1, ... until NULL lists them,
 * parse gives the value of a word (-1: not one of them). Made from a public enum's
 * ft_<enum>_name / ft_<enum>_from_name pair by FT__WORDS. */
typedef struct ft__words {
    const char *(*name)(int value);
    int (*parse)(const char *word, int *value);
} ft__words;

#define FT__WORDS(type, fn)                                                                        \
    static const char *fn##_word(int value) { return fn##_name((type)value); }                     \
    static int fn##_parse(const char *word, int *value)                                            \
    {                                                                                              \
        type v;                                                                                    \
        if (fn##_from_name(word, &v) != FT_OK)                                                     \
            return -1;                                                                             \
        *value = (int)v;                                                                           \
        return 0;                                                                                  \
    }                                                                                              \
    static const ft__words fn##_words = {fn##_word, fn##_parse}

/* The words of a grid's spacing (log_spacing 0, 1): bands and receptance, and run.json. */
const char *ft__grid_spacing_name(int log_spacing);

/* ---- key path of the node being checked ---- */
size_t ft__push_key(ft__vctx *c, const char *key);
size_t ft__push_index(ft__vctx *c, size_t i);
void ft__pop(ft__vctx *c, size_t mark);

/* ---- messages ---- */
#if defined(__GNUC__)
#define FT__PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define FT__PRINTF(a, b)
#endif
/* An error at node at, with the current key path. */
ft_status ft__node_fail(ft__vctx *c, const ft__ynode *at, const char *fmt, ...) FT__PRINTF(3, 4);
/* An error about the value under key (or the mapping, when the key is absent). */
ft_status ft__key_fail(ft__vctx *c, const ft__ynode *map, const char *key, const char *fmt, ...)
    FT__PRINTF(4, 5);
/* A data file named by the scalar v (what: "profile", "measured data"): resolved against the
 * study file's folder into out, refused outside the data root (data_path.c). */
ft_status ft__data_path(ft__vctx *c, const ft__ynode *v, const char *what, char *out,
                        size_t outlen);
/* What a node is, for "(got ...)": a quoted excerpt of a scalar, or its kind. */
const char *ft__describe(const ft__ynode *n, char *buf, size_t len);
/* "a, b, c": the words of a set, for "(expected one of: ...)"; last separates the last two
 * (", " or " or "). */
const char *ft__join_words(const ft__words *w, const char *last, char *buf, size_t len);
const ft__ynode *ft__key_node(const ft__ynode *map, const char *key);
/* An error at whichever of keys a and b was written second (at its key, or at its value):
 * "give either a or b, not both". */
ft_status ft__either(ft__vctx *c, const ft__ynode *map, const char *a, const char *b,
                     int at_value);

/* ---- scalars ---- */
ft_status ft__as_number(ft__vctx *c, const ft__ynode *n, double *out);
ft_status ft__as_integer(ft__vctx *c, const ft__ynode *n, long long *out);
/* One of a set of words; what names it in "unknown <what> ...". */
ft_status ft__as_word(ft__vctx *c, const ft__ynode *n, const char *what, const ft__words *w,
                      int *value);
ft_status ft__check_rule(ft__vctx *c, const ft__ynode *n, int rule, double v);

/* ---- keys ---- */
ft_status ft__want_map(ft__vctx *c, const ft__ynode *n, const char *what);
/* Index of key in table, or -1; the names of table as "a, b, c". */
int ft__key_index(const ft__key *table, size_t n, const ft__ynode *key);
const char *ft__join_keys(const ft__key *table, size_t n, char *buf, size_t len);
/* The entries idx[0], idx[1], ... (until -1) of all, copied to out; returns their number. */
size_t ft__select_keys(const ft__key *all, const int *idx, ft__key *out);
/* Every key of map must be a name of table ("unknown key (expected one of: ...)"). */
ft_status ft__check_keys(ft__vctx *c, const ft__ynode *map, const ft__key *table, size_t n);
/* Read the n keys of table from map into base, in table order (FT__K_OTHER entries are
 * skipped). An absent optional key leaves its field as it is. */
ft_status ft__read_keys(ft__vctx *c, const ft__ynode *map, const ft__key *table, size_t n,
                        void *base);
/* One number under key (required: a missing-key error with hint). *present may be NULL. */
ft_status ft__num_key(ft__vctx *c, const ft__ynode *map, const char *key, int required, int rule,
                      double *out, int *present, const char *hint);
ft_status ft__int_key(ft__vctx *c, const ft__ynode *map, const char *key, long long min,
                      long long max, long long *out, int *present);
/* A word under key (absent: *value stays). */
ft_status ft__word_key(ft__vctx *c, const ft__ynode *map, const char *key, const char *what,
                       const ft__words *w, int *value);
/* A required word under key: missing, "missing required key (expected one of: a, b, c)" (or,
 * with one_of 0, "(a, b or c)"). */
ft_status ft__need_word(ft__vctx *c, const ft__ynode *map, const char *key, const char *what,
                        const ft__words *w, int one_of, int *value);

/* An optional list of numbers at `key` of a mapping: min_n to max_n items, each in [lo, hi]
 * (lo excluded when lo_open). *n is left as it is when the key is absent. Messages: "expected
 * a list of [min_n to] max_n <items> (got ...)" and, per item, "<out_of_range> (got v)". */
typedef struct ft__number_list {
    size_t min_n, max_n;
    double lo;
    int lo_open;
    double hi;
    const char *items;        /* "speeds"                                        */
    const char *out_of_range; /* "not a speed of the sweep (10 to 200)"          */
} ft__number_list;
ft_status ft__read_number_list(ft__vctx *c, const ft__ynode *map, const char *key,
                               const ft__number_list *sp, double *out, size_t *n);

/* Read the node under key of map with fn(c, node, arg), the key pushed on the path; absent:
 * FT_OK and *present = 0. */
typedef ft_status (*ft__section_fn)(ft__vctx *c, const ft__ynode *n, void *arg);
ft_status ft__section(ft__vctx *c, const ft__ynode *map, const char *key, ft__section_fn fn,
                      void *arg, int *present);

/* The numbers keys[0 .. n) (FT__K_OTHER entries with offset, rule and doc) of a section whose
 * other keys say which are required (needed[i]: a beam theory's A, G, kappa), the hint of a
 * missing one " (a <who> needs <key>, <doc>)". */
ft_status ft__read_needed(ft__vctx *c, const ft__ynode *map, const ft__key *keys, size_t n,
                          const int *needed, const char *who, void *base);

/* A mapping of names to items (support_types, track.sleeper_types): an array of items of
 * `size` bytes, each its name (char[FT__NAME_CAP], 1 to 63 characters) first and the value read
 * by parse at value_offset. *items is calloc'ed (owned by the caller also on failure), *count
 * counts the items read. */
#define FT__NAME_CAP 64
typedef struct ft__named {
    const char *what;           /* "support", "sleeper": in messages                        */
    size_t size, value_offset;
    ft__section_fn parse;
} ft__named;
ft_status ft__parse_named(ft__vctx *c, const ft__ynode *n, const ft__named *spec, void **items,
                          size_t *count);
/* The item named by the scalar `name` among the n items (of size bytes, each its name first)
 * of such a mapping: its index in *k; else a failure at name: not a name, no such items in
 * the study (section: "support_types"), or an unknown `what` ("support") type with the list
 * of the names. */
ft_status ft__find_named(ft__vctx *c, const ft__ynode *name, const void *items, size_t size,
                         size_t n, const char *what, const char *section, size_t *k);
/* The section function's body for such a mapping: the items of `type` (its member `name`
 * first, its value the member `field`, read by parse) into *out, their count into *count;
 * returns the status. */
#define FT__RETURN_NAMED(c, n, what, type, field, parse, out, count)                              \
    do {                                                                                          \
        _Static_assert(offsetof(type, name) == 0 && sizeof(((type *)0)->name) == FT__NAME_CAP,    \
                       "a named " what " starts with its name");                                  \
        static const ft__named spec_ = {what, sizeof(type), offsetof(type, field), parse};        \
        void *items_ = NULL;                                                                      \
        const ft_status st_ = ft__parse_named((c), (n), &spec_, &items_, (count));                \
        *(out) = items_;                                                                          \
        return st_;                                                                               \
    } while (0)

/* ---- the sections ---- */
ft_status ft__parse_rail(ft__vctx *c, const ft__ynode *n, void *rail);
ft_status ft__parse_support(ft__vctx *c, const ft__ynode *n, void *support);
ft_status ft__parse_support_types(ft__vctx *c, const ft__ynode *n, void *study);
ft_status ft__parse_foundation(ft__vctx *c, const ft__ynode *n, void *spring);
ft_status ft__check_top_keys_for_kind(ft__vctx *c, const ft__ynode *root, const ft__ynode *n,
                                      const ft_study *s);
ft_status ft__parse_layout(ft__vctx *c, const ft__ynode *n, void *study);
ft_status ft__parse_defects(ft__vctx *c, const ft__ynode *n, void *study);
ft_status ft__parse_analyses(ft__vctx *c, const ft__ynode *n, void *study);
ft_status ft__parse_time_domain(ft__vctx *c, const ft__ynode *n, void *time_domain);
/* A load position: support, midspan or a number (m from a support). */
ft_status ft__parse_position(ft__vctx *c, const ft__ynode *v, void *position);
/* optimise: and fit: (schema_optimise.c); root: the whole study (starts, bound checks). */
ft_status ft__parse_optimise(ft__vctx *c, const ft__ynode *n, void *whole);
ft_status ft__parse_fit(ft__vctx *c, const ft__ynode *n, void *whole);
ft_status ft__parse_search(ft__vctx *c, const ft__ynode *root, ft_study *study);
void ft__optimise_clear(ft_study *study);
/* track: (schema_track.c): read before the support, so that the sections know the number of
 * rails; finished after the analyses (the two-rail keys of the other sections, the library's
 * checks of the two-rail cell and its plans at the study's keys). */
ft_status ft__parse_track(ft__vctx *c, const ft__ynode *root, ft_study *study);
ft_status ft__track_finish(ft__vctx *c, const ft__ynode *root, ft_study *study);
/* A crack {position, rotational_stiffness, rotational_loss_factor, shear_stiffness}. */
ft_status ft__parse_crack(ft__vctx *c, const ft__ynode *n, void *crack);
void ft__track_clear(ft_study *study);

#endif
