/* floqtrack — the study schema: the track model (rail, springs, supports, layout, defects).
 * Every section is a key table (schema.h) plus the rules a table cannot say.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/schema.h"

#define FT__PI 3.14159265358979323846

FT__WORDS(ft_beam_theory, ft_beam_theory);
FT__WORDS(ft_layout_kind, ft_layout_kind);
FT__WORDS(ft_defect_kind, ft_defect_kind);

/* ---- rail ---------------------------------------------------------------------------------- */

#define RAIL(field) offsetof(ft_rail, field)
static const ft__key rail_keys[] = {
    FT__OTHER("beam"),
    {"E", FT__K_NUMBER, RAIL(E), 1, FT__R_POS, 0, 0, " (Young's modulus, Pa)", "pa"},
    {"I", FT__K_NUMBER, RAIL(second_moment), 1, FT__R_POS, 0, 0, " (second moment of area, m^4)",
     "m4"},
    {"mass", FT__K_NUMBER, RAIL(mass), 1, FT__R_POS, 0, 0, " (mass per metre, kg/m)", "kg_per_m"},
    /* required by the beam theory: read by parse_rail's own rule */
    {"A", FT__K_OTHER, RAIL(A), 0, FT__R_POS, 0, 0, "the cross-section area in m^2", "m2"},
    {"G", FT__K_OTHER, RAIL(G), 0, FT__R_POS, 0, 0, "the shear modulus in Pa", "pa"},
    {"kappa", FT__K_OTHER, RAIL(kappa), 0, FT__R_POS, 0, 0, "the shear coefficient", NULL},
    {"loss_factor", FT__K_NUMBER, RAIL(loss_factor), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
};

ft_status ft__parse_rail(ft__vctx *c, const ft__ynode *n, void *arg)
{
    ft_rail *r = arg;
    char who[64];
    int beam = 0;
    ft_status st;

    memset(r, 0, sizeof *r);
    if ((st = ft__want_map(c, n, NULL)) != FT_OK ||
        (st = ft__check_keys(c, n, rail_keys, FT__NKEYS(rail_keys))) != FT_OK)
        return st;
    if ((st = ft__need_word(c, n, "beam", "beam theory", &ft_beam_theory_words, 1, &beam)) !=
        FT_OK)
        return st;
    r->beam = (ft_beam_theory)beam;
    if ((st = ft__read_keys(c, n, rail_keys, 4, r)) != FT_OK)
        return st;
    /* A for Rayleigh and Timoshenko, G and kappa for Timoshenko (model.h) */
    const int needed[3] = {r->beam != FT_BEAM_EULER_BERNOULLI, r->beam == FT_BEAM_TIMOSHENKO,
                           r->beam == FT_BEAM_TIMOSHENKO};
    snprintf(who, sizeof who, "%s beam", ft_beam_theory_name(r->beam));
    if ((st = ft__read_needed(c, n, rail_keys + 4, 3, needed, who, r)) != FT_OK)
        return st;
    return ft__read_keys(c, n, rail_keys + 7, 1, r);
}

/* ---- springs and supports ------------------------------------------------------------------- */

#define SPRING(field) offsetof(ft_spring, field)
/* pad, ballast and foundation; the ballast's pitch_stiffness is read by parse_ballast */
static const ft__key pad_keys[] = {
    {"stiffness", FT__K_NUMBER, SPRING(stiffness), 1, FT__R_POS, 0, 0,
     " (a number > 0, N/m per fastener)", "n_per_m"},
    {"loss_factor", FT__K_NUMBER, SPRING(loss_factor), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    {"damping", FT__K_NUMBER, SPRING(damping), 0, FT__R_NONNEG, 0, 0, NULL, "n_s_per_m"},
};
static const ft__key ballast_keys[] = {
    {"stiffness", FT__K_NUMBER, SPRING(stiffness), 1, FT__R_POS, 0, 0, " (a number > 0, N/m)",
     "n_per_m"},
    {"loss_factor", FT__K_NUMBER, SPRING(loss_factor), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    {"damping", FT__K_NUMBER, SPRING(damping), 0, FT__R_NONNEG, 0, 0, NULL, "n_s_per_m"},
    {"pitch_stiffness", FT__K_OTHER, 0, 0, FT__R_NONNEG, 0, 0, NULL, "n_m_per_rad"},
};
static const ft__key foundation_keys[] = {
    {"stiffness_per_m", FT__K_NUMBER, SPRING(stiffness), 1, FT__R_POS, 0, 0,
     " (a number > 0, N/m^2, per metre of rail)", "n_per_m2"},
    {"loss_factor", FT__K_NUMBER, SPRING(loss_factor), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    {"damping", FT__K_NUMBER, SPRING(damping), 0, FT__R_NONNEG, 0, 0, NULL, "n_s_per_m2"},
};

/* A spring {stiffness, loss_factor | damping} of the given table. */
static ft_status parse_spring(ft__vctx *c, const ft__ynode *n, const ft__key *keys, size_t nk,
                              ft_spring *sp)
{
    ft_status st;
    memset(sp, 0, sizeof *sp);
    if ((st = ft__want_map(c, n, NULL)) != FT_OK ||
        (st = ft__check_keys(c, n, keys, nk)) != FT_OK ||
        (st = ft__read_keys(c, n, keys, nk, sp)) != FT_OK)
        return st;
    if (ft__ymap_get(n, "loss_factor") && ft__ymap_get(n, "damping"))
        return ft__either(c, n, "loss_factor", "damping", 0);
    return FT_OK;
}

ft_status ft__parse_foundation(ft__vctx *c, const ft__ynode *n, void *spring)
{
    return parse_spring(c, n, foundation_keys, FT__NKEYS(foundation_keys), spring);
}

static ft_status parse_pad(ft__vctx *c, const ft__ynode *n, void *support)
{
    ft_support *s = support;
    return parse_spring(c, n, pad_keys, FT__NKEYS(pad_keys), &s->pad);
}

#define SUPPORT(field) offsetof(ft_support, field)
static const ft__key sleeper_keys[] = {
    {"mass", FT__K_NUMBER, SUPPORT(sleeper_mass), 1, FT__R_POS, 0, 0,
     " (kg, the share of the sleeper carried by one rail)", "kg"},
    {"pitch_inertia", FT__K_NUMBER, SUPPORT(sleeper_pitch_inertia), 0, FT__R_NONNEG, 0, 0, NULL,
     "kg_m2"},
};

static ft_status parse_sleeper(ft__vctx *c, const ft__ynode *n, void *support)
{
    ft_status st;
    if ((st = ft__want_map(c, n, " {mass, pitch_inertia}")) != FT_OK ||
        (st = ft__check_keys(c, n, sleeper_keys, FT__NKEYS(sleeper_keys))) != FT_OK)
        return st;
    return ft__read_keys(c, n, sleeper_keys, FT__NKEYS(sleeper_keys), support);
}

static ft_status parse_ballast(ft__vctx *c, const ft__ynode *n, void *support)
{
    ft_support *s = support;
    double pitch = -1;
    int has_pitch;
    ft_status st = parse_spring(c, n, ballast_keys, FT__NKEYS(ballast_keys), &s->ballast);
    if (st == FT_OK)
        st = ft__num_key(c, n, "pitch_stiffness", 0, FT__R_NONNEG, &pitch, &has_pitch, NULL);
    if (st != FT_OK)
        return st;
    /* Pitch shares the heave spring's loss; its damping scales like its stiffness. An absent
     * pitch_stiffness stays 0: the model derives it from the fastener gap. */
    s->ballast_pitch.loss_factor = s->ballast.loss_factor;
    if (has_pitch) {
        s->ballast_pitch.stiffness = pitch;
        s->ballast_pitch.damping = s->ballast.damping * pitch / s->ballast.stiffness;
    }
    return FT_OK;
}

static const ft__key support_keys[] = {FT__OTHER("pad"), FT__OTHER("sleeper"),
                                       FT__OTHER("ballast"), FT__OTHER("loss_law"),
                                       FT__OTHER("maxwell_band_hz"),
                                       FT__OTHER("maxwell_terms")};
FT__WORDS(ft_loss_law, ft_loss_law);

/* The support's loss law (docs/study-format.md, "Supports"): loss_law (constant | maxwell),
 * maxwell_band_hz [f_lo, f_hi] and maxwell_terms; the Maxwell branches are fitted here once to
 * refuse a law that cannot be fitted at its key (the analyses fit them again for their plans). */
static ft_status parse_loss_law(ft__vctx *c, const ft__ynode *n, ft_support *s)
{
    int law = FT_LOSS_CONSTANT;
    ft_status st = ft__word_key(c, n, "loss_law", "loss law", &ft_loss_law_words, &law);
    if (st != FT_OK)
        return st;
    s->loss_law = (ft_loss_law)law;
    const int has_band = ft__ymap_get(n, "maxwell_band_hz") != NULL;
    const int has_terms = ft__ymap_get(n, "maxwell_terms") != NULL;
    if (s->loss_law != FT_LOSS_MAXWELL) {
        if (has_band || has_terms)
            return ft__key_fail(c, n, has_band ? "maxwell_band_hz" : "maxwell_terms",
                                "needs loss_law: maxwell");
        return FT_OK;
    }
    static const ft__number_list band = {2, 2, 0.0, 1, 1e9, "frequencies (Hz)",
                                         "not a frequency > 0"};
    double b[2] = {FT_MAXWELL_BAND_LO_DEFAULT, FT_MAXWELL_BAND_HI_DEFAULT};
    size_t nb = 0;
    long long terms = FT_MAXWELL_TERMS_DEFAULT;
    int has_n = 0;
    if ((st = ft__read_number_list(c, n, "maxwell_band_hz", &band, b, &nb)) != FT_OK ||
        (st = ft__int_key(c, n, "maxwell_terms", 1, FT_MAXWELL_MAX_TERMS, &terms, &has_n)) != FT_OK)
        return st;
    s->maxwell_band_hz[0] = b[0];
    s->maxwell_band_hz[1] = b[1];
    s->maxwell_terms = (int)terms;
    char err[256] = "";
    if (ft_support_loss_law_check(s, err, sizeof err) != FT_OK)
        return ft__key_fail(c, n, has_band ? "maxwell_band_hz" : "loss_law", "%s", err);
    return FT_OK;
}

ft_status ft__parse_support(ft__vctx *c, const ft__ynode *n, void *arg)
{
    ft_support *s = arg;
    char got[64];
    ft_status st;

    memset(s, 0, sizeof *s);
    if (n->kind == FT__Y_SCALAR && strlen(n->text) == n->len &&
        strcmp(n->text, ft_support_kind_name(FT_SUPPORT_RIGID)) == 0) {
        s->kind = FT_SUPPORT_RIGID;
        return FT_OK;
    }
    if (n->kind != FT__Y_MAP)
        return ft__node_fail(
            c, n, "expected a mapping {pad, sleeper, ballast} or the word %s (got %s)",
            ft_support_kind_name(FT_SUPPORT_RIGID), ft__describe(n, got, sizeof got));
    if ((st = ft__check_keys(c, n, support_keys, FT__NKEYS(support_keys))) != FT_OK)
        return st;
    s->kind = FT_SUPPORT_ELASTIC;
    if (!ft__ymap_get(n, "pad"))
        return ft__key_fail(c, n, "pad",
                            "missing required key (every support has a pad: "
                            "{stiffness, loss_factor})");
    if ((st = ft__section(c, n, "pad", parse_pad, s, NULL)) != FT_OK ||
        (st = ft__section(c, n, "sleeper", parse_sleeper, s, &s->has_sleeper)) != FT_OK ||
        (st = ft__section(c, n, "ballast", parse_ballast, s, &s->has_ballast)) != FT_OK)
        return st;
    if (s->has_sleeper && !s->has_ballast)
        return ft__key_fail(c, n, "ballast", "a sleeper needs a ballast under it (missing key)");
    return parse_loss_law(c, n, s);
}

ft_status ft__parse_support_types(ft__vctx *c, const ft__ynode *n, void *arg)
{
    ft_study *s = arg;
    FT__RETURN_NAMED(c, n, "support", ft_named_support, support, ft__parse_support,
                     &s->support_types, &s->n_support_types);
}

/* ---- layout -------------------------------------------------------------------------------- */

#define LAYOUT(field) offsetof(ft_layout, field)
/* Every key of every kind of layout, in the documented order; layout_keys says which kinds
 * take which. */
static const ft__key all_layout_keys[] = {
    FT__OTHER("kind"),
    {"spacing", FT__K_NUMBER, LAYOUT(spacing), 1, FT__R_POS, 0, 0, " (sleeper spacing, m)", "m"},
    FT__OTHER_UNIT("spacings", "m"),
    {"angle_deg", FT__K_NUMBER, LAYOUT(angle_deg), 1, FT__R_NONNEG, 0, 0,
     " (skew of each sleeper, degrees)", NULL},
    {"gauge", FT__K_NUMBER, LAYOUT(gauge), 0, FT__R_POS, 0, 0, NULL, "m"},
    {"fastener_gap", FT__K_NUMBER, LAYOUT(fastener_gap), 1, FT__R_NONNEG, 0, 0,
     " (distance between the two fasteners of a sleeper, m)", "m"},
    {"period", FT__K_NUMBER, LAYOUT(period), 1, FT__R_POS, 0, 0,
     " (length of the repeating cell, m)", "m"},
    FT__OTHER("supports"),
};
enum { L_KIND, L_SPACING, L_SPACINGS, L_ANGLE, L_GAUGE, L_GAP, L_PERIOD, L_SUPPORTS, L_N };

/* The keys of each kind (indices into all_layout_keys, -1 ends), in the order they are read. */
static const int layout_keys[][L_N + 1] = {
    [FT_LAYOUT_CLASSIC] = {L_KIND, L_SPACING, -1},
    [FT_LAYOUT_BIPERIODIC] = {L_KIND, L_SPACINGS, -1},
    [FT_LAYOUT_VSHAPED] = {L_KIND, L_SPACING, L_ANGLE, L_GAUGE, -1},
    [FT_LAYOUT_DOUBLE_FASTENER] = {L_KIND, L_SPACING, L_GAP, -1},
    [FT_LAYOUT_CUSTOM] = {L_KIND, L_PERIOD, L_SUPPORTS, -1},
    [FT_LAYOUT_CONTINUOUS] = {L_KIND, L_PERIOD, -1},
};

/* What the spacing of each kind is (only the missing-key hint differs). */
static const char *const spacing_doc[] = {
    [FT_LAYOUT_CLASSIC] = " (sleeper spacing, m)",
    [FT_LAYOUT_VSHAPED] = " (mean sleeper spacing, m)",
    [FT_LAYOUT_DOUBLE_FASTENER] = " (sleeper spacing, m)",
};

/* The keys of a layout of this kind, as the kind reads them. */
static size_t kind_keys(ft_layout_kind kind, ft__key *keys)
{
    const size_t nk = ft__select_keys(all_layout_keys, layout_keys[kind], keys);
    for (size_t i = 0; i < nk; i++) {
        if (strcmp(keys[i].name, "spacing") == 0)
            keys[i].doc = spacing_doc[kind];
        if (kind == FT_LAYOUT_CONTINUOUS && strcmp(keys[i].name, "period") == 0) {
            keys[i].required = 0; /* the reference length of mu: ft_layout_defaults */
            keys[i].doc = NULL;
        }
    }
    return nk;
}

/* Every key must be one of the kind's keys. A key of another kind of layout is most likely a
 * kind that was changed. */
static ft_status check_layout_keys(ft__vctx *c, const ft__ynode *n, ft_layout_kind kind,
                                   const ft__key *keys, size_t nk)
{
    for (size_t i = 0; i < n->n; i++) {
        const ft__ynode *k = n->keys[i];
        char list[256], hint[96];
        if (ft__key_index(keys, nk, k) >= 0)
            continue;
        if (ft__key_index(all_layout_keys, L_N, k) >= 0)
            snprintf(hint, sizeof hint, "key not used by a %s layout", ft_layout_kind_name(kind));
        else
            snprintf(hint, sizeof hint, "unknown key");
        size_t mark = ft__push_key(c, k->text);
        ft_status st = ft__node_fail(c, k, "%s (expected one of: %s)", hint,
                                     ft__join_keys(keys, nk, list, sizeof list));
        ft__pop(c, mark);
        return st;
    }
    return FT_OK;
}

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

/* The chain of a custom support named by its support key: a support_types entry. */
static ft_status custom_type(ft__vctx *c, const ft__ynode *name, const ft_study *s,
                             ft_study_custom_support *cs, ft_custom_support *cr)
{
    size_t k;
    const ft_status st = ft__find_named(c, name, s->support_types, sizeof *s->support_types,
                                        s->n_support_types, "support", "support_types", &k);
    if (st != FT_OK)
        return st;
    cr->support = s->support_types[k].support;
    memcpy(cs->type, s->support_types[k].name, sizeof cs->type);
    return FT_OK;
}

static const ft__key custom_entry_keys[] = {
    {"x", FT__K_NUMBER, offsetof(ft_study_custom_support, x), 1, FT__R_ANY, 0, 0,
     " (position in the cell, m)", NULL},
    FT__OTHER("support"),
    FT__OTHER("sleeper"), /* two rails: a track.sleeper_types name (schema_track.c) */
};

/* supports[i] of a custom layout: {x, support}, 0 <= x < period. */
static ft_status custom_entry(ft__vctx *c, const ft__ynode *e, ft_study *s, size_t i)
{
    ft_study_custom_support *cs = &s->custom[i];
    ft_custom_support *cr = &s->custom_resolved[i];
    const ft__ynode *name;
    char num[32], num2[32];
    ft_status st;
    if ((st = ft__want_map(c, e, " {x, support}")) != FT_OK ||
        (st = ft__check_keys(c, e, custom_entry_keys, FT__NKEYS(custom_entry_keys))) != FT_OK ||
        (st = ft__read_keys(c, e, custom_entry_keys, 1, cs)) != FT_OK)
        return st;
    ft__fmt_double(num, sizeof num, cs->x);
    ft__fmt_double(num2, sizeof num2, s->layout.period);
    if (cs->x < 0)
        return ft__key_fail(c, e, "x", "must be >= 0 (got %s)", num);
    if (cs->x >= s->layout.period)
        return ft__key_fail(c, e, "x", "must be < period = %s (got %s)", num2, num);
    cr->x = cs->x;
    cr->support = s->support;
    if (!(name = ft__ymap_get(e, "support")))
        return FT_OK;
    size_t mark = ft__push_key(c, "support");
    st = custom_type(c, name, s, cs, cr);
    ft__pop(c, mark);
    return st;
}

/* Two supports at one x: sorting makes the check O(n log n) for long hand-made layouts. */
static ft_status custom_coincident(ft__vctx *c, const ft__ynode *list, const ft_study *s)
{
    char num[32];
    ft_status st = FT_OK;
    xpos *xs = malloc(list->n * sizeof *xs);
    if (!xs)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < list->n; i++) {
        xs[i].x = s->custom[i].x;
        xs[i].i = i;
    }
    qsort(xs, list->n, sizeof *xs, cmp_xpos);
    for (size_t i = 1; i < list->n && st == FT_OK; i++)
        if (xs[i].x == xs[i - 1].x) {
            size_t m2 = ft__push_index(c, xs[i].i);
            ft__fmt_double(num, sizeof num, xs[i].x);
            st = ft__key_fail(c, list->items[xs[i].i], "x",
                              "two supports at x = %s (supports[%zu] is there already)", num,
                              xs[i - 1].i);
            ft__pop(c, m2);
        }
    free(xs);
    return st;
}

static ft_status parse_custom(ft__vctx *c, const ft__ynode *list, void *study)
{
    ft_study *s = study;
    char got[64];
    ft_status st = FT_OK;
    if (list->kind != FT__Y_SEQ || list->n == 0)
        return ft__node_fail(c, list, "expected a non-empty list of supports {x, support} (got %s)",
                             list->kind == FT__Y_SEQ ? "an empty list"
                                                     : ft__describe(list, got, sizeof got));
    s->custom = calloc(list->n, sizeof *s->custom);
    s->custom_resolved = calloc(list->n, sizeof *s->custom_resolved);
    if (!s->custom || !s->custom_resolved)
        return FT_ERR_NOMEM;
    s->n_custom = list->n;
    for (size_t i = 0; i < list->n && st == FT_OK; i++) {
        size_t mark = ft__push_index(c, i);
        st = custom_entry(c, list->items[i], s, i);
        ft__pop(c, mark);
    }
    if (st == FT_OK)
        st = custom_coincident(c, list, s);
    if (st == FT_OK) {
        s->layout.n_custom = s->n_custom;
        s->layout.custom = s->custom_resolved;
    }
    return st;
}

static ft_status parse_spacings(ft__vctx *c, const ft__ynode *v, void *layout)
{
    ft_layout *lay = layout;
    char got[64], what[64];
    ft_status st = FT_OK;
    if (v->kind != FT__Y_SEQ || v->n != 2) {
        if (v->kind == FT__Y_SEQ)
            snprintf(what, sizeof what, "a list of %zu", v->n);
        st = ft__node_fail(c, v, "expected a list of 2 numbers (got %s)",
                           v->kind == FT__Y_SEQ ? what : ft__describe(v, got, sizeof got));
    }
    for (size_t i = 0; st == FT_OK && i < 2; i++) {
        size_t m2 = ft__push_index(c, i);
        if ((st = ft__as_number(c, v->items[i], &lay->spacings[i])) == FT_OK)
            st = ft__check_rule(c, v->items[i], FT__R_POS, lay->spacings[i]);
        ft__pop(c, m2);
    }
    return st;
}

/* The rules of each kind that its keys cannot say alone. */
static ft_status layout_rules(ft__vctx *c, const ft__ynode *n, ft_study *s)
{
    ft_layout *lay = &s->layout;
    char num[32], num2[32];
    switch (lay->kind) {
    case FT_LAYOUT_BIPERIODIC:
        if (!ft__ymap_get(n, "spacings"))
            return ft__key_fail(c, n, "spacings",
                                "missing required key (two alternating spacings, m: [0.5, 0.7])");
        return ft__section(c, n, "spacings", parse_spacings, lay, NULL);
    case FT_LAYOUT_VSHAPED: {
        if (s->rails == 2)
            return FT_OK; /* the library checks the skew with the track's gauge */
        const double offset = lay->gauge * tan(lay->angle_deg * FT__PI / 180.0);
        if (!(lay->spacing - offset > 0)) {
            snprintf(num, sizeof num, "%.4g", lay->spacing - offset);
            return ft__key_fail(c, n, "angle_deg",
                                "too large for this spacing and gauge: the short spacing, "
                                "spacing - gauge tan(angle_deg) = %s m, must be > 0",
                                num);
        }
        return FT_OK;
    }
    case FT_LAYOUT_DOUBLE_FASTENER:
        if (lay->fastener_gap >= lay->spacing) {
            ft__fmt_double(num, sizeof num, lay->fastener_gap);
            ft__fmt_double(num2, sizeof num2, lay->spacing);
            return ft__key_fail(c, n, "fastener_gap", "must be < spacing = %s (got %s)", num2,
                                num);
        }
        return FT_OK;
    case FT_LAYOUT_CUSTOM:
        if (!ft__ymap_get(n, "supports"))
            return ft__key_fail(c, n, "supports",
                                "missing required key (a custom layout lists its supports: "
                                "[{x: 0.0}, {x: 0.55, support: soft}])");
        return ft__section(c, n, "supports", parse_custom, s, NULL);
    default:
        return FT_OK;
    }
}

ft_status ft__parse_layout(ft__vctx *c, const ft__ynode *n, void *study)
{
    ft_study *s = study;
    ft_layout *lay = &s->layout;
    ft__key keys[L_N];
    char num[32];
    int kind = 0;
    size_t nk;
    ft_status st;

    memset(lay, 0, sizeof *lay);
    if ((st = ft__want_map(c, n, NULL)) != FT_OK)
        return st;
    if ((st = ft__need_word(c, n, "kind", "layout kind", &ft_layout_kind_words, 1, &kind)) !=
        FT_OK)
        return st;
    ft_layout_defaults(lay, (ft_layout_kind)kind);
    nk = kind_keys(lay->kind, keys);
    if ((st = check_layout_keys(c, n, lay->kind, keys, nk)) != FT_OK)
        return st;
    if (lay->kind == FT_LAYOUT_VSHAPED) {
        /* the angle is checked before the gauge is read */
        if ((st = ft__read_keys(c, n, keys, 3, lay)) != FT_OK)
            return st;
        if (lay->angle_deg >= 90) {
            ft__fmt_double(num, sizeof num, lay->angle_deg);
            return ft__key_fail(c, n, "angle_deg", "must be < 90 (got %s)", num);
        }
    }
    if ((st = ft__read_keys(c, n, keys, nk, lay)) != FT_OK)
        return st;
    return layout_rules(c, n, s);
}

/* Which top-level keys go with which kind of layout: support for discrete layouts, foundation
 * for the continuous one. Checked before the layout itself, at the top-level keys. An invalid
 * kind is left to ft__parse_layout to report. */
ft_status ft__check_top_keys_for_kind(ft__vctx *c, const ft__ynode *root, const ft__ynode *n,
                                      const ft_study *s)
{
    const ft__ynode *v = n->kind == FT__Y_MAP ? ft__ymap_get(n, "kind") : NULL;
    ft_layout_kind kind;
    size_t mark;
    ft_status st;

    if (!v || v->kind != FT__Y_SCALAR || strlen(v->text) != v->len ||
        ft_layout_kind_from_name(v->text, &kind) != FT_OK)
        return FT_OK;
    if (kind == FT_LAYOUT_CONTINUOUS) {
        if (s->has_support) {
            mark = ft__push_key(c, "support");
            st = ft__node_fail(c, ft__key_node(root, "support"),
                               "a continuous layout has no discrete supports (remove support; the "
                               "foundation carries the rail)");
            ft__pop(c, mark);
            return st;
        }
        if (!s->has_foundation)
            return ft__key_fail(c, root, "foundation",
                                "missing required key (a continuous layout needs a foundation "
                                "{stiffness_per_m, loss_factor})");
        return FT_OK;
    }
    if (s->has_foundation) {
        mark = ft__push_key(c, "foundation");
        st = ft__node_fail(c, ft__key_node(root, "foundation"),
                           "foundation is used by a continuous layout only (this layout is %s)",
                           ft_layout_kind_name(kind));
        ft__pop(c, mark);
        return st;
    }
    if (!s->has_support)
        return ft__key_fail(c, root, "support",
                            "missing required key (a %s layout needs a support: a mapping {pad, "
                            "sleeper, ballast} or %s)",
                            ft_layout_kind_name(kind), ft_support_kind_name(FT_SUPPORT_RIGID));
    return FT_OK;
}

/* ---- defects ------------------------------------------------------------------------------- */

#define DEFECT(field) offsetof(ft_defect, field)
static const ft__key defect_keys[] = {
    {"sleeper", FT__K_OTHER, 0, 1, 0, -100000, 100000, NULL, NULL},
    FT__OTHER("kind"),
    {"gap", FT__K_NUMBER, DEFECT(gap), 1, FT__R_POS, 0, 0, " (the gap under the sleeper, m)", NULL},
    {"stiffness_factor", FT__K_NUMBER, DEFECT(stiffness_factor), 1, FT__R_POS, 0, 0,
     " (what remains of the pad and ballast stiffness, 0 < factor <= 1)", NULL},
    FT__OTHER("seat"), /* two rails (schema_track.c) */
    FT__OTHER("crack"),
};
enum { D_SLEEPER, D_KIND, D_GAP, D_FACTOR };

/* Which key goes with which kind of defect. */
static ft_status defect_rules(ft__vctx *c, const ft__ynode *e, ft_defect *d)
{
    ft_status st = FT_OK;
    if (d->kind == FT_DEFECT_HANGING)
        st = ft__read_keys(c, e, defect_keys + D_GAP, 1, d);
    else if (ft__ymap_get(e, "gap"))
        st = ft__key_fail(c, e, "gap", "only a %s sleeper has a gap",
                          ft_defect_kind_name(FT_DEFECT_HANGING));
    /* a crack (two rails) says what is left of the sleeper by its joint */
    if (st == FT_OK && d->kind == FT_DEFECT_FRACTURED && !ft__ymap_get(e, "crack")) {
        st = ft__read_keys(c, e, defect_keys + D_FACTOR, 1, d);
        if (st == FT_OK && d->stiffness_factor > 1.0)
            st = ft__key_fail(c, e, "stiffness_factor", "must be <= 1 (got %g)",
                              d->stiffness_factor);
    } else if (st == FT_OK && d->kind != FT_DEFECT_FRACTURED
               && ft__ymap_get(e, "stiffness_factor")) {
        st = ft__key_fail(c, e, "stiffness_factor", "only a %s sleeper has a stiffness_factor",
                          ft_defect_kind_name(FT_DEFECT_FRACTURED));
    }
    return st;
}

static ft_status parse_defect(ft__vctx *c, const ft__ynode *e, ft_study *s, size_t i)
{
    ft_defect *d = &s->defects[i];
    long long sl = 0;
    int has, kind = 0;
    ft_status st;
    memset(d, 0, sizeof *d);
    if ((st = ft__want_map(c, e, " {sleeper, kind, gap | stiffness_factor}")) != FT_OK ||
        (st = ft__check_keys(c, e, defect_keys, FT__NKEYS(defect_keys))) != FT_OK ||
        (st = ft__int_key(c, e, "sleeper", defect_keys[D_SLEEPER].min, defect_keys[D_SLEEPER].max,
                          &sl, &has)) != FT_OK)
        return st;
    if (!has)
        return ft__key_fail(c, e, "sleeper",
                            "missing required key (index of the sleeper: 0 is the first support "
                            "of the cell, counted along the rail)");
    d->sleeper = (long)sl;
    /* two rails: each rail seat may have its own defect (the library checks them) */
    for (size_t k = 0; k < i && s->rails != 2; k++)
        if (s->defects[k].sleeper == d->sleeper)
            return ft__key_fail(c, e, "sleeper", "sleeper %ld already has a defect", d->sleeper);
    if ((st = ft__need_word(c, e, "kind", "defect kind", &ft_defect_kind_words, 0, &kind)) !=
        FT_OK)
        return st;
    d->kind = (ft_defect_kind)kind;
    return defect_rules(c, e, d);
}

ft_status ft__parse_defects(ft__vctx *c, const ft__ynode *n, void *study)
{
    ft_study *s = study;
    char got[64];
    ft_status st = FT_OK;
    if (n->kind != FT__Y_SEQ || n->n > FT_STUDY_MAX_DEFECTS)
        return ft__node_fail(c, n,
                             "expected a list of at most %d defects {sleeper, kind, ...} (got %s)",
                             FT_STUDY_MAX_DEFECTS, ft__describe(n, got, sizeof got));
    if (s->layout.kind == FT_LAYOUT_CONTINUOUS && n->n > 0)
        return ft__node_fail(c, n, "a continuous foundation has no sleepers to be defective");
    for (size_t i = 0; i < n->n && st == FT_OK; i++) {
        size_t mark = ft__push_index(c, i);
        st = parse_defect(c, n->items[i], s, i);
        ft__pop(c, mark);
    }
    if (st == FT_OK)
        s->n_defects = n->n;
    return st;
}

/* The keys of this file with units (ft_study_key_unit): matched by the last components of a
 * swept key's path, so that support.pad and support_types.<name>.pad are both a pad. */
const ft__key_section ft__model_unit_sections[FT__MODEL_UNIT_SECTIONS] = {
    {"rail", rail_keys, FT__NKEYS(rail_keys)},
    {"foundation", foundation_keys, FT__NKEYS(foundation_keys)},
    {"pad", pad_keys, FT__NKEYS(pad_keys)},
    {"ballast", ballast_keys, FT__NKEYS(ballast_keys)},
    {"support.sleeper", sleeper_keys, FT__NKEYS(sleeper_keys)},
    {"layout", all_layout_keys, FT__NKEYS(all_layout_keys)},
};
