/* floqtrack — the study schema: the track cross-section (track: {rails: 2, ...}, the sleepers,
 * the two-rail keys of layouts, defects and the receptance; docs/theory-two-rail.md, "Study
 * keys", docs/study-format.md, "Two rails").
 *
 * Keys are read by their tables (schema.h) as every other section. What the keys cannot say
 * alone (a seat beyond the sleeper's ends, a crack on a seat, bed zones that overlap, a sleeper
 * a defect removes) the library checks when it builds the two-rail cell and its plans: the
 * loader builds them once here, so that `check` refuses what `run` would, and turns each library
 * message, which starts with its key path, into a diagnostic at that key's line and column.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/track.h"
#include "floqtrack/track_moving.h"
#include "study/schema.h"

FT__WORDS(ft_beam_theory, ft_beam_theory);

/* The words of an enum whose library names run 0 .. n - 1 (the name of any other value is not
 * one of them). */
static int enum_parse(const char *(*name)(int), const char *word, int *value)
{
    for (int v = 0; name(v); v++)
        if (strcmp(word, name(v)) == 0) {
            *value = v;
            return 0;
        }
    return -1;
}

static const char *model_word(int v)
{
    return v == FT_SLEEPER_RIGID || v == FT_SLEEPER_BEAM ? ft_sleeper_model_name(v) : NULL;
}
static int model_parse(const char *word, int *v) { return enum_parse(model_word, word, v); }
static const ft__words sleeper_models = {model_word, model_parse};

static const char *load_word(int v)
{
    return v >= FT_LOAD_RAIL0 && v <= FT_LOAD_OUT_OF_PHASE ? ft_track_load_kind_name(v) : NULL;
}
static int load_parse(const char *word, int *v) { return enum_parse(load_word, word, v); }
static const ft__words load_kinds = {load_word, load_parse};

/* The two-rail model's refusal of its keys in a one-rail study. */
static const char two_rail_key[] = "a key of the two-rail model (expected track: {rails: 2})";

/* ---- per-metre springs: an under-sleeper pad, a bed zone ------------------------------------ */

#define ZONE(field) offsetof(ft_bed_zone, field)
#define MODULUS(field) (offsetof(ft_bed_zone, modulus) + offsetof(ft_spring, field))
static const ft__key zone_keys[] = {
    {"from", FT__K_NUMBER, ZONE(from), 1, FT__R_ANY, 0, 0, " (m from the sleeper's centre)", NULL},
    {"to", FT__K_NUMBER, ZONE(to), 1, FT__R_ANY, 0, 0, " (m from the sleeper's centre)", NULL},
    {"stiffness_per_m", FT__K_NUMBER, MODULUS(stiffness), 1, FT__R_POS, 0, 0,
     " (a number > 0, N/m^2 per metre of sleeper)", NULL},
    {"loss_factor", FT__K_NUMBER, MODULUS(loss_factor), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    {"damping", FT__K_NUMBER, MODULUS(damping), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
};
enum { Z_SPRING = 2, Z_N = 5 };

/* A mapping of the keys[0 .. nk) into the zone z ({stiffness_per_m, loss_factor | damping} and,
 * for a zone, from and to). */
static ft_status per_metre(ft__vctx *c, const ft__ynode *n, const ft__key *keys, size_t nk,
                           ft_bed_zone *z)
{
    ft_status st;
    if ((st = ft__want_map(c, n, NULL)) != FT_OK || (st = ft__check_keys(c, n, keys, nk)) != FT_OK
        || (st = ft__read_keys(c, n, keys, nk, z)) != FT_OK)
        return st;
    if (ft__ymap_get(n, "loss_factor") && ft__ymap_get(n, "damping"))
        return ft__either(c, n, "loss_factor", "damping", 0);
    return FT_OK;
}

static ft_status parse_usp(ft__vctx *c, const ft__ynode *n, void *sleeper)
{
    ft_sleeper *s = sleeper;
    ft_bed_zone z;
    memset(&z, 0, sizeof z);
    ft_status st = per_metre(c, n, zone_keys + Z_SPRING, Z_N - Z_SPRING, &z);
    s->usp = z.modulus;
    s->has_usp = st == FT_OK;
    return st;
}

static ft_status parse_zones(ft__vctx *c, const ft__ynode *v, void *sleeper)
{
    ft_sleeper *s = sleeper;
    char got[64];
    if (v->kind == FT__Y_SEQ && (v->n < 1 || v->n > FT_BED_MAX_ZONES))
        return ft__node_fail(c, v, "1 to %d zones expected (got %zu)", FT_BED_MAX_ZONES, v->n);
    if (v->kind != FT__Y_SEQ)
        return ft__node_fail(c, v, "expected a list of 1 to %d zones {from, to, stiffness_per_m} "
                             "(got %s)", FT_BED_MAX_ZONES, ft__describe(v, got, sizeof got));
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < v->n; i++) {
        size_t mark = ft__push_index(c, i);
        memset(&s->bed[i], 0, sizeof s->bed[i]);
        st = per_metre(c, v->items[i], zone_keys, Z_N, &s->bed[i]);
        ft__pop(c, mark);
    }
    s->n_bed = v->n;
    return st;
}

/* The bed: one modulus over the whole length (n_bed 0, the library's form of it) or zones,
 * and the pitch stiffness. */
static ft_status parse_bed(ft__vctx *c, const ft__ynode *n, void *sleeper)
{
    static const ft__key keys[] = {FT__OTHER("stiffness_per_m"), FT__OTHER("loss_factor"),
                                   FT__OTHER("damping"),         FT__OTHER("zones"),
                                   FT__OTHER("pitch_stiffness")};
    ft_sleeper *s = sleeper;
    ft_status st;
    if ((st = ft__want_map(c, n, " {stiffness_per_m, loss_factor} or {zones: [...]}")) != FT_OK
        || (st = ft__check_keys(c, n, keys, FT__NKEYS(keys))) != FT_OK)
        return st;
    const int has_k = ft__ymap_get(n, "stiffness_per_m") != NULL;
    const int has_z = ft__ymap_get(n, "zones") != NULL;
    if (has_k && has_z) {
        const char *later = ft__ymap_find(n, "zones") > ft__ymap_find(n, "stiffness_per_m")
                                ? "zones" : "stiffness_per_m";
        return ft__node_fail(c, ft__key_node(n, later), "stiffness_per_m or zones, not both");
    }
    if (!has_k && !has_z)
        return ft__key_fail(c, n, "stiffness_per_m", "missing required key (the bed modulus, "
                            "N/m^2 per metre of sleeper; or zones: [{from, to, "
                            "stiffness_per_m}])");
    if (has_z) {
        for (int i = 1; i < 3; i++)
            if (ft__ymap_get(n, keys[i].name))
                return ft__key_fail(c, n, keys[i].name, "goes with stiffness_per_m (each zone "
                                    "has its own)");
        st = ft__section(c, n, "zones", parse_zones, s, NULL);
    } else {
        /* one zone over the whole length, whatever the sleeper's length */
        static const ft__key one[] = {{"stiffness_per_m", FT__K_NUMBER, MODULUS(stiffness), 1,
                                       FT__R_POS, 0, 0, NULL, NULL},
                                      {"loss_factor", FT__K_NUMBER, MODULUS(loss_factor), 0,
                                       FT__R_NONNEG, 0, 0, NULL, NULL},
                                      {"damping", FT__K_NUMBER, MODULUS(damping), 0,
                                       FT__R_NONNEG, 0, 0, NULL, NULL}};
        s->n_bed = 0;
        memset(&s->bed[0], 0, sizeof s->bed[0]);
        st = ft__read_keys(c, n, one, FT__NKEYS(one), &s->bed[0]);
        if (st == FT_OK && ft__ymap_get(n, "loss_factor") && ft__ymap_get(n, "damping"))
            st = ft__either(c, n, "loss_factor", "damping", 0);
    }
    double pitch = 0.0;
    int has_pitch = 0;
    if (st == FT_OK)
        st = ft__num_key(c, n, "pitch_stiffness", 0, FT__R_NONNEG, &pitch, &has_pitch, NULL);
    if (st != FT_OK || !has_pitch)
        return st;
    /* as the one-rail ballast: the pitch shares the bed's loss factor (of its first zone) and
     * its damping scales like its stiffness */
    double k = 0.0, d = 0.0;
    for (size_t z = 0; z < (s->n_bed ? s->n_bed : 1); z++) {
        const double w = s->n_bed ? s->bed[z].to - s->bed[z].from : 1.0;
        k += s->bed[z].modulus.stiffness * w;
        d += s->bed[z].modulus.damping * w;
    }
    s->ballast_pitch.stiffness = pitch;
    s->ballast_pitch.loss_factor = s->bed[0].modulus.loss_factor;
    s->ballast_pitch.damping = k > 0.0 ? d * pitch / k : 0.0;
    return FT_OK;
}

/* ---- crack ---------------------------------------------------------------------------------- */

/* A number, or one of two words standing for the values w0 (word0) and w1 (word1). */
static ft_status number_or_word(ft__vctx *c, const ft__ynode *map, const char *key,
                                const char *word0, double w0, const char *word1, double w1,
                                const char *range, double *out)
{
    const ft__ynode *v = ft__ymap_get(map, key);
    if (!v)
        return FT_OK;
    size_t mark = ft__push_key(c, key);
    ft_status st = FT_OK;
    if (v->kind == FT__Y_SCALAR && strlen(v->text) == v->len && word0 && !strcmp(v->text, word0))
        *out = w0;
    else if (v->kind == FT__Y_SCALAR && strlen(v->text) == v->len && word1
             && !strcmp(v->text, word1))
        *out = w1;
    else if (v->kind != FT__Y_SCALAR || (v->flags & FT__YF_QUOTED) || v->len == 0
             || ft__as_number(c, v, out) != FT_OK) {
        char got[64];
        st = ft__node_fail(c, v, "expected a number >= 0, %s%s%s (got %s)", word0,
                           word1 ? " or " : "", word1 ? word1 : "",
                           ft__describe(v, got, sizeof got));
    } else if (!(*out >= 0.0)) {
        st = ft__node_fail(c, v, "must be >= 0 (%s)", range);
    }
    ft__pop(c, mark);
    return st;
}

ft_status ft__parse_crack(ft__vctx *c, const ft__ynode *n, void *crack)
{
    static const ft__key keys[] = {
        {"position", FT__K_NUMBER, offsetof(ft_crack, position), 1, FT__R_ANY, 0, 0,
         " (m from the sleeper's centre)", NULL},
        FT__OTHER("rotational_stiffness"),
        {"rotational_loss_factor", FT__K_NUMBER,
         offsetof(ft_crack, rotational) + offsetof(ft_spring, loss_factor), 0, FT__R_NONNEG, 0,
         0, NULL, NULL},
        FT__OTHER("shear_stiffness"),
    };
    ft_crack *k = crack;
    ft_status st;
    memset(k, 0, sizeof *k);
    if ((st = ft__want_map(c, n, " {position, rotational_stiffness, shear_stiffness}")) != FT_OK
        || (st = ft__check_keys(c, n, keys, FT__NKEYS(keys))) != FT_OK
        || (st = ft__read_keys(c, n, keys, FT__NKEYS(keys), k)) != FT_OK)
        return st;
    k->present = 1;
    /* a hinge unless given; intact is the library's infinite joint (YAML numbers are finite) */
    st = number_or_word(c, n, "rotational_stiffness", "hinge", 0.0, "intact", INFINITY,
                        "0: a hinge; intact: no crack", &k->rotational.stiffness);
    double shear = -1.0;
    if (st == FT_OK)
        st = number_or_word(c, n, "shear_stiffness", "rigid", -1.0, NULL, 0.0,
                            "0: no shear across the crack; rigid: w continuous", &shear);
    k->shear_flexible = shear >= 0.0;
    k->shear.stiffness = k->shear_flexible ? shear : 0.0;
    return st;
}

/* ---- sleeper -------------------------------------------------------------------------------- */

#define SLEEPER(field) offsetof(ft_sleeper, field)
static const ft__key sleeper_keys[] = {
    FT__OTHER("model"),
    {"length", FT__K_NUMBER, SLEEPER(length), 1, FT__R_POS, 0, 0, " (along the sleeper, m)", NULL},
    {"mass", FT__K_NUMBER, SLEEPER(mass), 1, FT__R_POS, 0, 0, " (the whole sleeper, kg)", NULL},
    {"roll_inertia", FT__K_NUMBER, SLEEPER(roll_inertia), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    {"pitch_inertia", FT__K_NUMBER, SLEEPER(pitch_inertia), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    FT__OTHER("beam"),
    /* the section: which a beam sleeper needs depends on its theory (read by parse_sleeper) */
    {"E", FT__K_OTHER, SLEEPER(E), 0, FT__R_POS, 0, 0, "Young's modulus in Pa", NULL},
    {"I", FT__K_OTHER, SLEEPER(second_moment), 0, FT__R_POS, 0, 0, "the second moment in m^4",
     NULL},
    {"A", FT__K_OTHER, SLEEPER(A), 0, FT__R_POS, 0, 0, "the cross-section area in m^2", NULL},
    {"G", FT__K_OTHER, SLEEPER(G), 0, FT__R_POS, 0, 0, "the shear modulus in Pa", NULL},
    {"kappa", FT__K_OTHER, SLEEPER(kappa), 0, FT__R_POS, 0, 0, "the shear coefficient", NULL},
    {"loss_factor", FT__K_NUMBER, SLEEPER(loss_factor), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    FT__OTHER("ballast"),
    FT__OTHER("usp"),
    FT__OTHER("crack"),
};
enum { S_SECTION = 6, S_LOSS = 11 };

static ft_status parse_sleeper(ft__vctx *c, const ft__ynode *n, void *sleeper)
{
    ft_sleeper *s = sleeper;
    int model = 0, beam = FT_BEAM_EULER_BERNOULLI;
    ft_status st;
    memset(s, 0, sizeof *s);
    if ((st = ft__want_map(c, n, " {model, length, mass, ballast, ...}")) != FT_OK
        || (st = ft__check_keys(c, n, sleeper_keys, FT__NKEYS(sleeper_keys))) != FT_OK
        || (st = ft__need_word(c, n, "model", "sleeper model", &sleeper_models, 1, &model))
               != FT_OK)
        return st;
    s->model = (ft_sleeper_model)model;
    const int is_beam = s->model == FT_SLEEPER_BEAM;
    if ((st = ft__read_keys(c, n, sleeper_keys, 5, s)) != FT_OK)
        return st;
    if (is_beam)
        st = ft__need_word(c, n, "beam", "beam theory", &ft_beam_theory_words, 1, &beam);
    else
        st = ft__word_key(c, n, "beam", "beam theory", &ft_beam_theory_words, &beam);
    if (st != FT_OK)
        return st;
    s->beam = (ft_beam_theory)beam;
    /* E and I for every beam sleeper, A for Rayleigh and Timoshenko, G and kappa for Timoshenko
     * (a rigid sleeper's are checked and kept, so that --set ...model=beam needs nothing else) */
    const int needed[5] = {is_beam, is_beam, is_beam && s->beam != FT_BEAM_EULER_BERNOULLI,
                           is_beam && s->beam == FT_BEAM_TIMOSHENKO,
                           is_beam && s->beam == FT_BEAM_TIMOSHENKO};
    char who[64];
    snprintf(who, sizeof who, "%s beam sleeper", ft_beam_theory_name(s->beam));
    if ((st = ft__read_needed(c, n, sleeper_keys + S_SECTION, 5, needed, who, s)) != FT_OK
        || (st = ft__read_keys(c, n, sleeper_keys + S_LOSS, 1, s)) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "ballast"))
        return ft__key_fail(c, n, "ballast", "missing required key (the bed under the sleeper: "
                            "{stiffness_per_m, loss_factor} or {zones: [...]})");
    if ((st = ft__section(c, n, "ballast", parse_bed, s, NULL)) != FT_OK
        || (st = ft__section(c, n, "usp", parse_usp, s, NULL)) != FT_OK)
        return st;
    return ft__section(c, n, "crack", ft__parse_crack, &s->crack, NULL);
}

static ft_status parse_sleeper_types(ft__vctx *c, const ft__ynode *n, void *study)
{
    ft_study *s = study;
    FT__RETURN_NAMED(c, n, "sleeper", ft_named_sleeper, sleeper, parse_sleeper, &s->sleeper_types,
                     &s->n_sleeper_types);
}

/* ---- track ---------------------------------------------------------------------------------- */

static const ft__key track_keys[] = {
    FT__OTHER("rails"),
    {"gauge", FT__K_NUMBER, offsetof(ft_track, gauge), 0, FT__R_POS, 0, 0, NULL, NULL},
    {"offset", FT__K_NUMBER, offsetof(ft_track, offset), 0, FT__R_ANY, 0, 0, NULL, NULL},
    FT__OTHER("sleeper"),
    FT__OTHER("sleeper_types"),
};

/* The first of keys (NULL-terminated) that map holds, at its key: refused with msg. */
static ft_status refuse_keys(ft__vctx *c, const ft__ynode *map, const char *const *keys,
                             const char *msg)
{
    for (size_t i = 0; map && map->kind == FT__Y_MAP && keys[i]; i++)
        if (ft__ymap_get(map, keys[i])) {
            size_t mark = ft__push_key(c, keys[i]);
            ft_status st = ft__node_fail(c, ft__key_node(map, keys[i]), "%s", msg);
            ft__pop(c, mark);
            return st;
        }
    return FT_OK;
}

/* A two-rail study's supports are pads: the one-rail sleeper and ballast belong to track.sleeper
 * (the library's message), and there are no sleepers on a continuous foundation. */
static ft_status two_rail_model_keys(ft__vctx *c, const ft__ynode *root)
{
    static const char *const chain[] = {"sleeper", "ballast", NULL};
    static const char msg[] = "the sleeper and its ballast of a two-rail track are track.sleeper "
                              "(support.sleeper and support.ballast belong to one-rail studies)";
    size_t mark = ft__push_key(c, "support");
    ft_status st = refuse_keys(c, ft__ymap_get(root, "support"), chain, msg);
    ft__pop(c, mark);
    const ft__ynode *types = ft__ymap_get(root, "support_types");
    for (size_t i = 0; st == FT_OK && types && types->kind == FT__Y_MAP && i < types->n; i++) {
        mark = ft__push_key(c, "support_types");
        ft__push_key(c, types->keys[i]->text);
        st = refuse_keys(c, types->items[i], chain, msg);
        ft__pop(c, mark);
    }
    const ft__ynode *lay = ft__ymap_get(root, "layout");
    const ft__ynode *kind = lay && lay->kind == FT__Y_MAP ? ft__ymap_get(lay, "kind") : NULL;
    if (st == FT_OK && kind && kind->kind == FT__Y_SCALAR
        && !strcmp(kind->text, ft_layout_kind_name(FT_LAYOUT_CONTINUOUS))) {
        mark = ft__push_key(c, "layout");
        ft__push_key(c, "kind");
        st = ft__node_fail(c, kind, "continuous has no sleepers (expected classic, bi-periodic, "
                           "v-shaped, double-fastener or custom with two rails)");
        ft__pop(c, mark);
    }
    return st;
}

static ft_status parse_track(ft__vctx *c, const ft__ynode *n, void *study)
{
    ft_study *s = study;
    ft_status st;
    long long rails = 1;
    if ((st = ft__want_map(c, n, " {rails: 2, gauge, sleeper}")) != FT_OK
        || (st = ft__check_keys(c, n, track_keys, FT__NKEYS(track_keys))) != FT_OK)
        return st;
    const ft__ynode *r = ft__ymap_get(n, "rails");
    if (r) {
        size_t mark = ft__push_key(c, "rails");
        st = ft__as_integer(c, r, &rails);
        if (st == FT_OK && rails != 1 && rails != 2)
            st = ft__node_fail(c, r, "must be 1 or 2 (got %lld)", rails);
        ft__pop(c, mark);
        if (st != FT_OK)
            return st;
    }
    s->rails = (int)rails;
    if (s->rails == 1) {
        static const char *const others[] = {"gauge", "offset", "sleeper", "sleeper_types", NULL};
        return refuse_keys(c, n, others, two_rail_key);
    }
    if ((st = ft__read_keys(c, n, track_keys, FT__NKEYS(track_keys), &s->track)) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "sleeper"))
        return ft__key_fail(c, n, "sleeper", "missing required key (the sleeper of a two-rail "
                            "track: {model, length, mass, ballast, ...})");
    if ((st = ft__section(c, n, "sleeper", parse_sleeper, &s->track.sleeper, NULL)) != FT_OK)
        return st;
    return ft__section(c, n, "sleeper_types", parse_sleeper_types, s, NULL);
}

static ft_status not_yet(ft__vctx *c, const ft__ynode *root);

ft_status ft__parse_track(ft__vctx *c, const ft__ynode *root, ft_study *s)
{
    s->rails = 1;
    ft_track_defaults(&s->track);
    ft_status st = ft__section(c, root, "track", parse_track, s, NULL);
    if (st == FT_OK && s->rails == 2)
        st = two_rail_model_keys(c, root);
    /* refused before their sections are read: their own rules would speak first */
    return st == FT_OK && s->rails == 2 ? not_yet(c, root) : st;
}

void ft__track_clear(ft_study *s)
{
    free(s->sleeper_types);
    free(s->custom_sleepers);
    s->sleeper_types = NULL;
    s->custom_sleepers = NULL;
}

/* ---- the two-rail keys of the other sections ------------------------------------------------ */

/* The items of the list under key of a mapping (NULL when there is none). */
static const ft__ynode *list_at(const ft__ynode *map, const char *key)
{
    const ft__ynode *v = map && map->kind == FT__Y_MAP ? ft__ymap_get(map, key) : NULL;
    return v && v->kind == FT__Y_SEQ ? v : NULL;
}

/* In a one-rail study the two-rail keys of the layout, the defects and the receptance are
 * refused (their sections accept them, so that they are not typos). */
static ft_status one_rail_keys(ft__vctx *c, const ft__ynode *root)
{
    static const char *const custom[] = {"sleeper", NULL};
    static const char *const defect[] = {"seat", "crack", NULL};
    static const char *const receptance[] = {"loads", "sleepers", NULL};
    const struct {
        const char *section, *list;
        const char *const *keys;
    } where[] = {{"layout", "supports", custom}, {NULL, "defects", defect}};
    ft_status st = FT_OK;
    for (size_t w = 0; st == FT_OK && w < 2; w++) {
        const ft__ynode *sec = where[w].section ? ft__ymap_get(root, where[w].section) : root;
        const ft__ynode *list = list_at(sec, where[w].list);
        for (size_t i = 0; st == FT_OK && list && i < list->n; i++) {
            size_t mark = where[w].section ? ft__push_key(c, where[w].section) : c->plen;
            ft__push_key(c, where[w].list);
            ft__push_index(c, i);
            st = refuse_keys(c, list->items[i], where[w].keys, two_rail_key);
            ft__pop(c, mark);
        }
    }
    static const char *const moving[] = {"pair", NULL};
    const ft__ynode *an = ft__ymap_get(root, "analyses");
    const ft__ynode *td = an && an->kind == FT__Y_MAP ? ft__ymap_get(an, "time_domain") : NULL;
    const ft__ynode *sf = td && td->kind == FT__Y_MAP ? ft__ymap_get(td, "rail_surface") : NULL;
    if (st == FT_OK && sf && sf->kind == FT__Y_SEQ) {
        const size_t m = ft__push_key(c, "analyses");
        ft__push_key(c, "time_domain");
        ft__push_key(c, "rail_surface");
        st = ft__node_fail(c, sf, "a list (one surface per rail) needs two rails (track: "
                           "{rails: 2})");
        ft__pop(c, m);
    }
    const struct {
        const char *name;
        const char *const *keys;
    } sec[2] = {{"receptance", receptance}, {"moving_load", moving}};
    for (size_t i = 0; st == FT_OK && i < 2; i++) {
        const ft__ynode *n = an && an->kind == FT__Y_MAP ? ft__ymap_get(an, sec[i].name) : NULL;
        if (!n)
            continue;
        size_t mark = ft__push_key(c, "analyses");
        ft__push_key(c, sec[i].name);
        st = refuse_keys(c, n, sec[i].keys, two_rail_key);
        ft__pop(c, mark);
    }
    return st;
}

/* The name under supports[i].sleeper of a custom layout: a track.sleeper_types entry. */
static ft_status sleeper_type(ft__vctx *c, const ft__ynode *name, const ft_study *s, size_t *k)
{
    return ft__find_named(c, name, s->sleeper_types, sizeof *s->sleeper_types, s->n_sleeper_types,
                          "sleeper", "track.sleeper_types", k);
}

/* A custom layout whose supports name sleeper types: one sleeper per support (track.sleeper
 * where none is named), as track.custom. */
static ft_status custom_sleepers(ft__vctx *c, const ft__ynode *root, ft_study *s)
{
    const ft__ynode *list = list_at(ft__ymap_get(root, "layout"), "supports");
    size_t named = 0;
    if (s->layout.kind != FT_LAYOUT_CUSTOM || !list || list->n != s->n_custom)
        return FT_OK;
    for (size_t i = 0; i < list->n; i++) {
        const ft__ynode *name = ft__ymap_get(list->items[i], "sleeper");
        size_t k = 0;
        if (!name)
            continue;
        size_t mark = ft__push_key(c, "layout");
        ft__push_key(c, "supports");
        ft__push_index(c, i);
        ft__push_key(c, "sleeper");
        ft_status st = sleeper_type(c, name, s, &k);
        ft__pop(c, mark);
        if (st != FT_OK)
            return st;
        memcpy(s->custom[i].sleeper, s->sleeper_types[k].name, sizeof s->custom[i].sleeper);
        named++;
    }
    if (named == 0)
        return FT_OK;
    s->custom_sleepers = calloc(s->n_custom, sizeof *s->custom_sleepers);
    if (!s->custom_sleepers)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < s->n_custom; i++) {
        s->custom_sleepers[i] = s->track.sleeper;
        for (size_t k = 0; k < s->n_sleeper_types; k++)
            if (!strcmp(s->custom[i].sleeper, s->sleeper_types[k].name))
                s->custom_sleepers[i] = s->sleeper_types[k].sleeper;
    }
    s->track.n_custom = s->n_custom;
    s->track.custom = s->custom_sleepers;
    return FT_OK;
}

/* defects[i] of a two-rail study: the loader's defect (sleeper, kind, factor) with its seat
 * and crack. */
static ft_status track_defect(ft__vctx *c, const ft__ynode *e, ft_study *s, size_t i)
{
    ft_track_defect *d = &s->track_defects[i];
    const ft_defect *one = &s->defects[i];
    memset(d, 0, sizeof *d);
    d->sleeper = one->sleeper;
    d->kind = one->kind;
    d->stiffness_factor = one->stiffness_factor;
    d->seat = -1;
    const ft__ynode *seat = ft__ymap_get(e, "seat");
    ft_status st = FT_OK;
    if (seat) {
        long long v = 0;
        size_t mark = ft__push_key(c, "seat");
        st = ft__as_integer(c, seat, &v);
        if (st == FT_OK && v != 0 && v != 1)
            st = ft__node_fail(c, seat, "%lld (expected rail 0 or 1, the rail of the seat; "
                               "without seat the defect is the sleeper's)", v);
        ft__pop(c, mark);
        d->seat = (int)v;
    }
    if (st == FT_OK)
        st = ft__section(c, e, "crack", ft__parse_crack, &d->crack, NULL);
    if (st == FT_OK && d->crack.present && d->kind != FT_DEFECT_FRACTURED)
        st = ft__key_fail(c, e, "crack", "only a %s sleeper has a crack",
                          ft_defect_kind_name(FT_DEFECT_FRACTURED));
    if (st == FT_OK && d->crack.present && ft__ymap_get(e, "stiffness_factor"))
        st = ft__key_fail(c, e, "stiffness_factor", "a cracked sleeper has no stiffness_factor "
                          "(its crack's joint says what is left of it)");
    return st;
}

static ft_status track_defects(ft__vctx *c, const ft__ynode *root, ft_study *s)
{
    const ft__ynode *list = list_at(root, "defects");
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && list && i < s->n_defects; i++) {
        size_t mark = ft__push_key(c, "defects");
        ft__push_index(c, i);
        st = track_defect(c, list->items[i], s, i);
        ft__pop(c, mark);
    }
    return st;
}

/* analyses.receptance.loads[i]: {kind, at}, at defaulting to support. */
static ft_status track_load(ft__vctx *c, const ft__ynode *e, ft_study_track_load *l)
{
    static const ft__key keys[] = {FT__OTHER("kind"), FT__OTHER("at")};
    int kind = 0;
    ft_status st;
    l->at = (ft_position){FT_POS_SUPPORT, 0.0};
    if ((st = ft__want_map(c, e, " {kind, at}")) != FT_OK
        || (st = ft__check_keys(c, e, keys, FT__NKEYS(keys))) != FT_OK
        || (st = ft__need_word(c, e, "kind", "load kind", &load_kinds, 1, &kind)) != FT_OK)
        return st;
    l->kind = (ft_track_load_kind)kind;
    return ft__section(c, e, "at", ft__parse_position, &l->at, NULL);
}

static ft_status parse_track_loads(ft__vctx *c, const ft__ynode *v, void *receptance)
{
    ft_study_receptance *r = receptance;
    char got[64];
    if (v->kind != FT__Y_SEQ || v->n == 0 || v->n > FT_STUDY_MAX_LOADS)
        return ft__node_fail(c, v, "expected a list of 1 to %d loads {kind, at} (got %s)",
                             FT_STUDY_MAX_LOADS, v->kind == FT__Y_SEQ && v->n == 0
                                                     ? "an empty list"
                                                     : ft__describe(v, got, sizeof got));
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < v->n; i++) {
        size_t mark = ft__push_index(c, i);
        st = track_load(c, v->items[i], &r->track_loads[i]);
        ft__pop(c, mark);
    }
    r->n_track_loads = v->n;
    return st;
}

static ft_status parse_sleepers(ft__vctx *c, const ft__ynode *v, void *receptance)
{
    ft_study_receptance *r = receptance;
    char got[64];
    if (v->kind != FT__Y_SEQ || v->n > FT_STUDY_MAX_SLEEPERS)
        return ft__node_fail(c, v, "expected a list of at most %d sleeper indices (got %s)",
                             FT_STUDY_MAX_SLEEPERS, ft__describe(v, got, sizeof got));
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < v->n; i++) {
        long long k = 0;
        size_t mark = ft__push_index(c, i);
        st = ft__as_integer(c, v->items[i], &k);
        if (st == FT_OK && (k < -100000 || k > 100000))
            st = ft__node_fail(c, v->items[i], "more than 100000 sleepers away (got %lld)", k);
        r->sleepers[i] = (long)k;
        ft__pop(c, mark);
    }
    r->n_sleepers = v->n;
    return st;
}

/* The receptance of two rails: loads (default a load on rail 0, the in-phase and the
 * out-of-phase wheelset, above a support) instead of load_at, and the sleepers to report. */
static ft_status track_receptance(ft__vctx *c, const ft__ynode *root, ft_study *s)
{
    const ft__ynode *an = ft__ymap_get(root, "analyses");
    const ft__ynode *rec = an ? ft__ymap_get(an, "receptance") : NULL;
    ft_study_receptance *r = &s->receptance;
    if (!s->receptance_enabled || !rec)
        return FT_OK;
    static const ft_track_load_kind defaults[3] = {FT_LOAD_RAIL0, FT_LOAD_IN_PHASE,
                                                    FT_LOAD_OUT_OF_PHASE};
    r->n_track_loads = 3;
    for (size_t i = 0; i < 3; i++)
        r->track_loads[i] = (ft_study_track_load){defaults[i], {FT_POS_SUPPORT, 0.0}};
    static const char *const load_at[] = {"load_at", NULL};
    size_t mark = ft__push_key(c, "analyses");
    ft__push_key(c, "receptance");
    ft_status st = refuse_keys(c, rec, load_at, "a one-rail key (the loads of a two-rail "
                               "receptance are loads: [{kind, at}])");
    if (st == FT_OK)
        st = ft__section(c, rec, "loads", parse_track_loads, r, NULL);
    if (st == FT_OK)
        st = ft__section(c, rec, "sleepers", parse_sleepers, r, NULL);
    ft__pop(c, mark);
    return st;
}

/* The analyses and searches two rails do not have yet (the optimiser's probes are
 * one-rail). */
static ft_status not_yet(ft__vctx *c, const ft__ynode *root)
{
    static const char msg[] = "not available for two-rail tracks yet";
    static const char *const analyses[] = {NULL};
    static const char *const searches[] = {"optimise", "fit", NULL};
    static const char *const td[] = {"settlement", NULL};
    const ft__ynode *an = ft__ymap_get(root, "analyses");
    size_t mark = ft__push_key(c, "analyses");
    ft_status st = refuse_keys(c, an, analyses, msg);
    const ft__ynode *tdn = an && an->kind == FT__Y_MAP ? ft__ymap_get(an, "time_domain") : NULL;
    if (st == FT_OK && tdn) {
        const size_t m2 = ft__push_key(c, "time_domain");
        st = refuse_keys(c, tdn, td, msg);
        ft__pop(c, m2);
    }
    ft__pop(c, mark);
    return st == FT_OK ? refuse_keys(c, root, searches, msg) : st;
}

/* ---- the library's checks, at the study's keys ---------------------------------------------- */

/* A library message "key.path: what is wrong" as a diagnostic at the node of that key path
 * (or of the nearest of its parents the study has: a key left to its default). A message about
 * the sleeper of a custom support (track.custom[i]) names its sleeper type; from/to (may be
 * NULL) replace a leading path; one without a key path goes to fallback. */
static ft_status library_fail(ft__vctx *c, const ft__ynode *root, const ft_study *s,
                              const char *msg, const char *from, const char *to,
                              const char *fallback)
{
    char path[256];
    const char *colon = strstr(msg, ": ");
    size_t plen = colon ? (size_t)(colon - msg) : 0;
    const char *text = colon ? colon + 2 : msg;
    size_t i = 0;
    if (!colon || plen == 0 || plen >= 200 || memchr(msg, ' ', plen)) {
        snprintf(path, sizeof path, "%s", fallback);
        text = msg;
    } else if (from && !strncmp(msg, from, strlen(from))) {
        snprintf(path, sizeof path, "%s%.*s", to, (int)(plen - strlen(from)), msg + strlen(from));
    } else if (sscanf(msg, "track.custom[%zu]", &i) == 1 && i < s->n_custom) {
        const char *rest = strchr(msg, ']') + 1;
        const int nrest = (int)(plen - (size_t)(rest - msg));
        if (s->custom[i].sleeper[0])
            snprintf(path, sizeof path, "track.sleeper_types.%s%.*s", s->custom[i].sleeper, nrest,
                     rest);
        else
            snprintf(path, sizeof path, "track.sleeper%.*s", nrest, rest);
    } else if (!strncmp(msg, "sleepers[", 9) || !strncmp(msg, "receptance: ", 12)) {
        snprintf(path, sizeof path, "analyses.receptance%s%.*s", msg[0] == 's' ? "." : "",
                 msg[0] == 's' ? (int)plen : 0, msg);
    } else {
        snprintf(path, sizeof path, "%.*s", (int)plen, msg);
    }
    /* the node: the path itself, else its nearest parent in the tree */
    char at[256];
    const ft__ynode *node = NULL;
    snprintf(at, sizeof at, "%s", path);
    while (!node && at[0]) {
        node = ft__ytree_get(root, at);
        char *cut = strrchr(at, '.'), *br = strrchr(at, '[');
        cut = br > cut ? br : cut;
        if (!node)
            *(cut ? cut : at) = '\0';
    }
    size_t mark = ft__push_key(c, path);
    ft_status st = ft__node_fail(c, node ? node : root, "%s", text);
    ft__pop(c, mark);
    return st;
}

/* Each sleeper type against the track, whether a custom support names it or not: built alone
 * on a classic layout, its messages named by its key path (a gauge that does not fit it is its
 * fault, not the gauge's). */
static ft_status sleeper_types_fit(ft__vctx *c, const ft__ynode *root, const ft_study *s)
{
    const ft_layout probe = {.kind = FT_LAYOUT_CLASSIC, .spacing = 1.0};
    const ft_support pad = {.kind = FT_SUPPORT_ELASTIC, .pad = {1.0, 0.0, 0.0}};
    for (size_t k = 0; k < s->n_sleeper_types; k++) {
        ft_track t = s->track;
        t.sleeper = s->sleeper_types[k].sleeper;
        t.n_custom = 0;
        t.custom = NULL;
        ft_track_cell cell;
        char err[512] = "", to[128];
        const ft_status st = ft_track_cell_build(&cell, &s->rail, &pad, &probe, &t, err,
                                                 sizeof err);
        if (st == FT_OK) {
            ft_track_cell_free(&cell);
            continue;
        }
        if (st == FT_ERR_NOMEM)
            return st;
        snprintf(to, sizeof to, "track.sleeper_types.%s", s->sleeper_types[k].name);
        if (strncmp(err, "track.sleeper", 13) != 0) {
            char msg[700];
            snprintf(msg, sizeof msg, "%s: does not fit the track (%s)", to, err);
            return library_fail(c, root, s, msg, NULL, NULL, to);
        }
        return library_fail(c, root, s, err, "track.sleeper", to, to);
    }
    return FT_OK;
}

/* The plans the runner makes (the Bloch problem of the bands; the receptance's loaded
 * structure with its defects and sleepers, one per load as the analysis makes them). */
/* The mesh an analysis of highest frequency f_max (its key fkey) would build, refused beyond
 * the plans' limits before any of it is allocated (the message at fkey: the frequency is what
 * makes a mesh of a sound track large). */
static ft_status mesh_fits(ft__vctx *c, const ft__ynode *root, const ft_study *s,
                           const ft_track_cell *cell, double f_max, const char *fkey)
{
    double rail, sleeper, rail_ref, sleeper_ref;
    ft_track_mesh_size(cell, f_max, &rail, &sleeper);
    /* at 3 kHz a sound rail needs a few nodes a metre, a sound sleeper a few dozen: far more
       there, and the section is what to look at */
    ft_track_mesh_size(cell, 3000.0, &rail_ref, &sleeper_ref);
    const char *rkey = rail_ref > 1e4 * cell->period ? "rail" : fkey;
    const char *skey = sleeper_ref > 500.0 ? "track.sleeper" : fkey;
    char msg[512];
    if (!(rail <= 1e7))
        snprintf(msg, sizeof msg, "%s: the rails' mesh would need %.3g nodes at %.4g Hz: at most "
                 "1e7 (lower %s, or check the rail's section: rail.I, rail.A, rail.mass)", rkey,
                 rail, f_max, fkey);
    else if (!(sleeper <= 2000.0))
        snprintf(msg, sizeof msg, "%s: a beam sleeper's mesh would need %.3g nodes at %.4g Hz: "
                 "at most 2000 (lower %s, or check the sleeper's section)", skey, sleeper, f_max,
                 fkey);
    else
        return FT_OK;
    return library_fail(c, root, s, msg, NULL, NULL, fkey);
}

static ft_status plans(ft__vctx *c, const ft__ynode *root, const ft_study *s,
                       const ft_track_cell *cell)
{
    char err[512] = "";
    ft_status st = FT_OK;
    if (s->bands_enabled
        && (st = mesh_fits(c, root, s, cell, s->bands.f_max, "analyses.bands.f_max")) != FT_OK)
        return st;
    if (s->receptance_enabled
        && (st = mesh_fits(c, root, s, cell, s->receptance.f_max, "analyses.receptance.f_max"))
               != FT_OK)
        return st;
    if (s->bands_enabled) {
        ft_track_floquet *fq = NULL;
        const ft_track_floquet_options fo = {.f_max_hz = s->bands.f_max};
        st = ft_track_floquet_create(&fq, cell, &fo, err, sizeof err);
        ft_track_floquet_destroy(fq);
        if (st != FT_OK)
            return st == FT_ERR_NOMEM ? st : library_fail(c, root, s, err, NULL, NULL, "layout");
    }
    if (!s->receptance_enabled && s->n_defects == 0)
        return FT_OK;
    const ft_study_receptance *r = &s->receptance;
    const ft_study_track_load one = {FT_LOAD_RAIL0, {FT_POS_SUPPORT, 0.0}};
    const size_t n_load = s->receptance_enabled ? r->n_track_loads : 1;
    const double f_max = s->receptance_enabled ? r->f_max : 1000.0;
    for (size_t i = 0; st == FT_OK && i < n_load; i++) {
        const ft_study_track_load *l = s->receptance_enabled ? &r->track_loads[i] : &one;
        const double x = cell->sleepers[0].x_seat[0] + ft_track_position_offset(cell, &l->at);
        const ft_track_load load = {l->kind, x};
        const ft_track_point pt = {0, x};
        ft_track_receptance_plan *p = NULL;
        st = ft_track_receptance_plan_create(&p, cell, s->track_defects, s->n_defects, &load, 1,
                                             &pt, 1, r->sleepers,
                                             s->receptance_enabled ? r->n_sleepers : 0, f_max, err,
                                             sizeof err);
        ft_track_receptance_plan_destroy(p);
    }
    if (st == FT_OK || st == FT_ERR_NOMEM)
        return st;
    return library_fail(c, root, s, err, NULL, NULL,
                        s->receptance_enabled ? "analyses.receptance" : "defects");
}

/* analyses.moving_load.pair: in-phase, out-of-phase, both (the bits 1, 2, 3 of track_moving.h) */
static const char *pair_word(int v)
{
    static const char *const w[] = {"in-phase", "out-of-phase", "both"};
    return v >= 0 && v < 3 ? w[v] : NULL;
}

static int pair_parse(const char *word, int *v)
{
    for (int i = 0; pair_word(i); i++)
        if (!strcmp(word, pair_word(i))) {
            *v = i;
            return 0;
        }
    return -1;
}

static const ft__words pair_words = {pair_word, pair_parse};

/* The moving load on two rails: the pairs, and the library's checks of the request (a
 * symmetric track, the speeds) at analyses.moving_load. */
static ft_status track_moving(ft__vctx *c, const ft__ynode *root, ft_study *s,
                              const ft_track_cell *cell)
{
    const ft__ynode *an = ft__ymap_get(root, "analyses");
    const ft__ynode *mv = an ? ft__ymap_get(an, "moving_load") : NULL;
    if (!s->moving_enabled || !mv)
        return FT_OK;
    int w = 2;
    size_t mark = ft__push_key(c, "analyses");
    ft__push_key(c, "moving_load");
    ft_status st = ft__word_key(c, mv, "pair", "pair", &pair_words, &w);
    ft__pop(c, mark);
    if (st != FT_OK)
        return st;
    s->moving.pairs = w + 1;
    const double v[2] = {s->moving.speed_min, s->moving.speed_max};
    const ft_track_moving_request rq = {.load = {.speeds_m_s = v, .n_speeds = 2},
                                        .pairs = s->moving.pairs};
    char err[512] = "";
    st = ft_track_moving_check_request(cell, &rq, err, sizeof err);
    if (st == FT_OK || st == FT_ERR_NOMEM)
        return st;
    mark = ft__push_key(c, "analyses");
    ft__push_key(c, "moving_load");
    st = ft__node_fail(c, mv, "%s", err);
    ft__pop(c, mark);
    return st;
}

/* The crosscheck's (b) on two rails is the periodic two-rail moving load's, which splits a
 * symmetric track only: on another the speeds are refused (the other checks run). */
static ft_status crosscheck_speeds(ft__vctx *c, const ft__ynode *root, const ft_track_cell *cell)
{
    const ft__ynode *an = ft__ymap_get(root, "analyses");
    const ft__ynode *xn = an && an->kind == FT__Y_MAP ? ft__ymap_get(an, "crosscheck") : NULL;
    const ft__ynode *sp = xn && xn->kind == FT__Y_MAP ? ft__ymap_get(xn, "speeds") : NULL;
    if (!sp || ft_track_cell_symmetric(cell))
        return FT_OK;
    const size_t mark = ft__push_key(c, "analyses");
    ft__push_key(c, "crosscheck");
    ft__push_key(c, "speeds");
    const ft_status st = ft__node_fail(c, sp, "the moving constant load (b) needs a track that "
                                       "is its own mirror image about its centre line (the "
                                       "periodic two-rail moving load splits into its families)");
    ft__pop(c, mark);
    return st;
}

ft_status ft__track_finish(ft__vctx *c, const ft__ynode *root, ft_study *s)
{
    if (s->rails != 2)
        return one_rail_keys(c, root);
    ft_status st;
    if ((st = custom_sleepers(c, root, s)) != FT_OK || (st = track_defects(c, root, s)) != FT_OK
        || (st = track_receptance(c, root, s)) != FT_OK)
        return st;
    /* a v-shaped layout of two rails takes the track's gauge unless it says one */
    const ft__ynode *lay = ft__ymap_get(root, "layout");
    if (s->layout.kind == FT_LAYOUT_VSHAPED && !ft__ymap_get(lay, "gauge"))
        s->layout.gauge = s->track.gauge;
    if ((st = sleeper_types_fit(c, root, s)) != FT_OK)
        return st;
    ft_track_cell cell;
    char err[512] = "";
    st = ft_study_build_track_cell(s, &cell, err, sizeof err);
    if (st != FT_OK)
        return st == FT_ERR_NOMEM ? st : library_fail(c, root, s, err, NULL, NULL, "layout");
    st = plans(c, root, s, &cell);
    if (st == FT_OK)
        st = track_moving(c, root, s, &cell);
    if (st == FT_OK && s->crosscheck_enabled)
        st = crosscheck_speeds(c, root, &cell);
    ft_track_cell_free(&cell);
    return st;
}
