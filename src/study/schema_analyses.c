/* floqtrack — the study schema: the frequency-domain analyses (bands, receptance, moving load,
 * crosscheck) and the analyses mapping. Every section is a key table (schema.h) plus the
 * rules a table cannot say; defaults come from the library (ft_bands_request_defaults,
 * ft_crosscheck_request_defaults) or, for the study's own structs, from their defaults
 * function below.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/moving_load.h"
#include "study/schema.h"

FT__WORDS(ft_td_speed_unit, ft_td_speed_unit);
FT__WORDS(ft_moving_loss_model, ft_moving_loss_model);

static const char *grid_spacing_word(int v)
{
    return ft__grid_spacing_name(v);
}

static int grid_spacing_parse(const char *word, int *v)
{
    for (int i = 0; ft__grid_spacing_name(i); i++)
        if (strcmp(word, ft__grid_spacing_name(i)) == 0) {
            *v = i;
            return 0;
        }
    return -1;
}

static const ft__words grid_spacings = {grid_spacing_word, grid_spacing_parse};

/* The positions a study names by a word: support and midspan (an offset is a number). */
static const char *position_word(int v)
{
    return v == FT_POS_SUPPORT || v == FT_POS_MIDSPAN ? ft_position_kind_name((ft_position_kind)v)
                                                      : NULL;
}

static int position_parse(const char *word, int *v)
{
    ft_position_kind k;
    if (ft_position_kind_from_name(word, &k) != FT_OK || k == FT_POS_OFFSET)
        return -1;
    *v = (int)k;
    return 0;
}

static const ft__words position_words = {position_word, position_parse};

/* f_max > f_min, reported at f_max. */
static ft_status f_max_rule(ft__vctx *c, const ft__ynode *n, double f_min, double f_max)
{
    char num[32], num2[32];
    if (f_max > f_min)
        return FT_OK;
    ft__fmt_double(num, sizeof num, f_min);
    ft__fmt_double(num2, sizeof num2, f_max);
    return ft__key_fail(c, n, "f_max", "must be > f_min = %s (got %s)", num, num2);
}

/* The head of a frequency grid's mapping: its keys, f_min and f_max (the first two keys of
 * its table), f_max > f_min. */
static ft_status grid_head(ft__vctx *c, const ft__ynode *n, const char *what,
                           const ft__key *keys, size_t nk, void *base, const double *f_min,
                           const double *f_max)
{
    ft_status st;
    if ((st = ft__want_map(c, n, what)) != FT_OK ||
        (st = ft__check_keys(c, n, keys, nk)) != FT_OK ||
        (st = ft__read_keys(c, n, keys, 2, base)) != FT_OK)
        return st;
    return f_max_rule(c, n, *f_min, *f_max);
}

/* ---- bands ---------------------------------------------------------------------------------- */

#define BANDS(field) offsetof(ft_bands_request, field)
/* f_min > 0 and f_max of a frequency grid in struct S */
#define F_RANGE_KEYS(S)                                                                            \
    {"f_min", FT__K_NUMBER, offsetof(S, f_min), 1, FT__R_POS, 0, 0, " (lowest frequency, Hz)",     \
     "hz"},                                                                                        \
    {"f_max", FT__K_NUMBER, offsetof(S, f_max), 1, FT__R_ANY, 0, 0, " (highest frequency, Hz)",    \
     "hz"}

static const ft__key bands_keys[] = {
    F_RANGE_KEYS(ft_bands_request),
    {"f_step", FT__K_NUMBER, BANDS(f_step), 0, FT__R_POS, 0, 0, NULL, "hz"},
    {"points", FT__K_COUNT, BANDS(points), 0, 0, 2, FT__MAX_GRID_POINTS, NULL, NULL},
    FT__OTHER("spacing"),
    {"edge_tolerance", FT__K_NUMBER, BANDS(edge_rel_tol), 0, FT__R_POS, 0, 0, NULL, NULL},
    {"edge_scan_points", FT__K_COUNT, BANDS(edge_scan_points), 0, 0, 100, FT__MAX_GRID_POINTS,
     NULL, NULL},
};

/* The grid: exactly one of f_step and points, at most FT__MAX_GRID_POINTS frequencies, a
 * spacing only with points. */
static ft_status bands_grid_rules(ft__vctx *c, const ft__ynode *n, ft_bands_request *b)
{
    const int has_step = ft__ymap_get(n, "f_step") != NULL;
    const int has_points = ft__ymap_get(n, "points") != NULL;
    const ft__ynode *v;
    char num[32];
    if (has_step && has_points)
        return ft__either(c, n, "f_step", "points", 0);
    if (!has_step && !has_points)
        return ft__key_fail(c, n, "f_step",
                            "missing required key (give f_step, Hz, or points, the number of "
                            "frequencies)");
    if (has_step) {
        double count = floor((b->f_max - b->f_min) / b->f_step) + 1;
        if (count > FT__MAX_GRID_POINTS) {
            ft__fmt_double(num, sizeof num, count);
            return ft__key_fail(c, n, "f_step",
                                "too small: %s frequencies (at most %d; use a larger f_step)",
                                num, FT__MAX_GRID_POINTS);
        }
    }
    if ((v = ft__ymap_get(n, "spacing")) && !has_points) {
        size_t mark = ft__push_key(c, "spacing");
        ft_status st =
            ft__node_fail(c, v, "spacing goes with points (a grid given by f_step is linear)");
        ft__pop(c, mark);
        return st;
    }
    return ft__word_key(c, n, "spacing", "grid spacing", &grid_spacings, &b->log_spacing);
}

static ft_status parse_bands(ft__vctx *c, const ft__ynode *n, void *request)
{
    ft_bands_request *b = request;
    char num[32];
    ft_status st;

    ft_bands_request_defaults(b);
    if ((st = grid_head(c, n, " {f_min, f_max, f_step}", bands_keys, FT__NKEYS(bands_keys), b,
                        &b->f_min, &b->f_max)) != FT_OK ||
        (st = ft__read_keys(c, n, bands_keys + 2, 2, b)) != FT_OK ||
        (st = bands_grid_rules(c, n, b)) != FT_OK ||
        (st = ft__read_keys(c, n, bands_keys + 5, 1, b)) != FT_OK)
        return st;
    if (b->edge_rel_tol >= 1e-3) {
        ft__fmt_double(num, sizeof num, b->edge_rel_tol);
        return ft__key_fail(c, n, "edge_tolerance",
                            "must be < 0.001 (got %s; a relative tolerance on band edges)", num);
    }
    return ft__read_keys(c, n, bands_keys + 6, 1, b);
}

/* ---- receptance ----------------------------------------------------------------------------- */

/* The defaults of analyses.receptance (docs/study-format.md). */
static void receptance_defaults(ft_study_receptance *r)
{
    memset(r, 0, sizeof *r);
    r->points = 500;
    r->log_spacing = 1;
    r->n_load = 2;
    r->load_at[0].kind = FT_POS_SUPPORT;
    r->load_at[1].kind = FT_POS_MIDSPAN;
    r->tdr_load_at.kind = FT_POS_MIDSPAN;
}

#define RECEPTANCE(field) offsetof(ft_study_receptance, field)
static const ft__key receptance_keys[] = {
    F_RANGE_KEYS(ft_study_receptance),
    {"points", FT__K_COUNT, RECEPTANCE(points), 0, 0, 2, FT__MAX_GRID_POINTS, NULL, NULL},
    FT__OTHER("spacing"),
    FT__OTHER("load_at"),
    FT__OTHER("response_at"),
    FT__OTHER("tdr_load_at"),
    FT__OTHER("loads"), /* two rails (schema_track.c) */
    FT__OTHER("sleepers"),
};

/* A load position: the word support or midspan, or a number (m from a support). */
ft_status ft__parse_position(ft__vctx *c, const ft__ynode *v, void *position)
{
    ft_position *p = position;
    char words[64];
    int kind = 0;
    if (v->kind == FT__Y_SCALAR && !(v->flags & FT__YF_QUOTED) && v->len > 0 &&
        ((v->text[0] >= '0' && v->text[0] <= '9') || v->text[0] == '-' || v->text[0] == '+' ||
         v->text[0] == '.')) {
        p->kind = FT_POS_OFFSET;
        ft_status st = ft__as_number(c, v, &p->offset);
        if (st == FT_OK && fabs(p->offset) > 1000.0)
            st = ft__node_fail(c, v, "must be within 1000 m of a support (got %g)", p->offset);
        return st;
    }
    if (ft__as_word(c, v, "position", &position_words, &kind) != FT_OK)
        return ft__node_fail(c, v, "expected %s or a distance from a support in m",
                             ft__join_words(&position_words, ", ", words, sizeof words));
    p->kind = (ft_position_kind)kind;
    p->offset = 0.0;
    return FT_OK;
}

static ft_status parse_load_at(ft__vctx *c, const ft__ynode *v, void *receptance)
{
    ft_study_receptance *r = receptance;
    ft_status st = FT_OK;
    if (v->kind != FT__Y_SEQ) {
        r->n_load = 1;
        return ft__parse_position(c, v, &r->load_at[0]);
    }
    if (v->n == 0 || v->n > FT_STUDY_MAX_LOADS)
        st = ft__node_fail(c, v, "expected a list of 1 to %d positions (got %zu)",
                           FT_STUDY_MAX_LOADS, v->n);
    r->n_load = v->n;
    for (size_t i = 0; st == FT_OK && i < v->n; i++) {
        size_t m2 = ft__push_index(c, i);
        st = ft__parse_position(c, v->items[i], &r->load_at[i]);
        ft__pop(c, m2);
    }
    return st;
}

static ft_status parse_response_at(ft__vctx *c, const ft__ynode *v, void *receptance)
{
    ft_study_receptance *r = receptance;
    ft_status st = FT_OK;
    if (v->kind != FT__Y_SEQ || v->n > FT_STUDY_MAX_RESPONSES) {
        char got[64];
        st =
            ft__node_fail(c, v, "expected a list of at most %d distances from the load, m (got %s)",
                          FT_STUDY_MAX_RESPONSES, ft__describe(v, got, sizeof got));
    }
    for (size_t i = 0; st == FT_OK && i < v->n; i++) {
        size_t m2 = ft__push_index(c, i);
        st = ft__as_number(c, v->items[i], &r->response_at[i]);
        if (st == FT_OK && fabs(r->response_at[i]) > 1000.0)
            st = ft__node_fail(c, v->items[i],
                               "response position outside the model (at most 1000 m from the load, "
                               "got %g)",
                               r->response_at[i]);
        ft__pop(c, m2);
    }
    r->n_resp = v->kind == FT__Y_SEQ ? v->n : 0;
    return st;
}

static ft_status parse_receptance(ft__vctx *c, const ft__ynode *n, void *receptance)
{
    ft_study_receptance *r = receptance;
    ft_status st;

    receptance_defaults(r);
    if ((st = grid_head(c, n, " {f_min, f_max, points, load_at}", receptance_keys,
                        FT__NKEYS(receptance_keys), r, &r->f_min, &r->f_max)) != FT_OK ||
        (st = ft__read_keys(c, n, receptance_keys + 2, 1, r)) != FT_OK ||
        (st = ft__word_key(c, n, "spacing", "grid spacing", &grid_spacings, &r->log_spacing)) !=
            FT_OK ||
        (st = ft__section(c, n, "load_at", parse_load_at, r, NULL)) != FT_OK ||
        (st = ft__section(c, n, "response_at", parse_response_at, r, NULL)) != FT_OK)
        return st;
    return ft__section(c, n, "tdr_load_at", ft__parse_position, &r->tdr_load_at, NULL);
}

/* ---- moving load ---------------------------------------------------------------------------- */

/* The defaults of analyses.moving_load (docs/study-format.md): the library's load amplitude
 * (ft_moving_request_defaults), no constant part, a constant load only (one frequency, 0),
 * plots in V0, Omega. */
static void moving_defaults(ft_study_moving *m)
{
    ft_moving_request rq;
    ft_moving_request_defaults(&rq);
    memset(m, 0, sizeof *m);
    m->f_points = 1;
    m->F = rq.force_n;
    m->dimensionless = 1;
}

#define MOVING(field) offsetof(ft_study_moving, field)
static const ft__key moving_keys[] = {
    FT__OTHER("speed"),
    FT__OTHER("frequency"),
    {"F0", FT__K_NUMBER, MOVING(F0), 0, FT__R_NONNEG, 0, 0, NULL, "n"},
    {"F", FT__K_NUMBER, MOVING(F), 0, FT__R_NONNEG, 0, 0, NULL, "n"},
    {"dimensionless", FT__K_BOOL, MOVING(dimensionless), 0, 0, 0, 0, NULL, NULL},
    {"periodic_oscillating", FT__K_BOOL, MOVING(periodic_oscillating), 0, 0, 0, 0, NULL, NULL},
    FT__OTHER("loss_model"),
    FT__OTHER("pair"), /* two rails (schema_track.c) */
};

/* A grid {min, max, points} (speed: also unit). */
typedef struct range {
    double min, max;
    size_t points;
    const char *unit; /* hint of a missing min: " (speed, km/h)" */
    double scale;     /* to SI                                   */
} range;

#define RANGE(field) offsetof(range, field)
static const ft__key range_keys[] = {
    {"min", FT__K_OTHER, RANGE(min), 1, FT__R_ANY, 0, 0, NULL, NULL},
    {"max", FT__K_NUMBER, RANGE(max), 0, FT__R_ANY, 0, 0, NULL, NULL},
    {"points", FT__K_COUNT, RANGE(points), 1, 0, 1, 100000, " (number of grid points, >= 1)", NULL},
    FT__OTHER("unit"), /* speed only */
};

/* min >= 0, max >= min (> min when points > 1), points >= 1; nk: the keys of this grid. */
static ft_status parse_range(ft__vctx *c, const ft__ynode *n, range *g, size_t nk)
{
    char num[32], num2[32];
    ft_status st;
    if ((st = ft__want_map(c, n, " {min, max, points}")) != FT_OK ||
        (st = ft__check_keys(c, n, range_keys, nk)) != FT_OK ||
        (st = ft__num_key(c, n, "min", 1, FT__R_ANY, &g->min, NULL, g->unit)) != FT_OK ||
        (st = ft__read_keys(c, n, range_keys + 1, 2, g)) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "max")) {
        if (g->points > 1)
            return ft__key_fail(c, n, "max", "missing required key (points > 1 needs a max)");
        g->max = g->min;
    }
    if (g->min < 0.0 || g->max < g->min || (g->points > 1 && !(g->max > g->min))) {
        ft__fmt_double(num, sizeof num, g->min);
        ft__fmt_double(num2, sizeof num2, g->max);
    }
    if (g->min < 0.0 && g->max > 0.0)
        return ft__key_fail(c, n, "min",
                            "the range [%s, %s] crosses zero (give one direction: min >= 0)", num,
                            num2);
    if (g->min < 0.0)
        return ft__key_fail(c, n, "min", "must be >= 0 (got %s)", num);
    if (g->max < g->min || (g->points > 1 && !(g->max > g->min)))
        return ft__key_fail(c, n, "max", "must be > min = %s (got %s)", num, num2);
    g->min *= g->scale;
    g->max *= g->scale;
    return FT_OK;
}

static ft_status parse_speed(ft__vctx *c, const ft__ynode *v, void *moving)
{
    ft_study_moving *m = moving;
    int unit = FT_TD_SPEED_M_S;
    ft_status st = FT_OK;
    if (v->kind == FT__Y_MAP)
        st = ft__word_key(c, v, "unit", "speed unit", &ft_td_speed_unit_words, &unit);
    m->speed_kmh = unit == FT_TD_SPEED_KM_H;
    range g = {0, 0, 0, m->speed_kmh ? " (speed, km/h)" : " (speed, m/s)",
               m->speed_kmh ? 1.0 / 3.6 : 1.0};
    if (st == FT_OK)
        st = parse_range(c, v, &g, 4);
    m->speed_min = g.min;
    m->speed_max = g.max;
    m->speed_points = g.points;
    return st;
}

static ft_status parse_frequency(ft__vctx *c, const ft__ynode *v, void *moving)
{
    ft_study_moving *m = moving;
    range g = {0, 0, 0, " (frequency of the oscillating part, Hz)", 1.0};
    ft_status st = parse_range(c, v, &g, 3);
    m->f_min = g.min;
    m->f_max = g.max;
    m->f_points = g.points;
    return st;
}

/* With periodic_oscillating, a discrete layout is also solved as a periodic track under the
 * oscillating load at every (speed, frequency > 0) of the grid, serially, 20-40 ms a point
 * (docs/study-format.md): more than FT_STUDY_MAX_PERIODIC_POINTS points are refused rather
 * than left to run for minutes. n is the moving_load mapping. */
static ft_status check_periodic_oscillating(ft__vctx *c, const ft__ynode *n,
                                            const ft_study_moving *m)
{
    const size_t nf = m->f_max > 0.0 ? (m->f_min > 0.0 ? m->f_points : m->f_points - 1) : 0;
    const ft__ynode *fr = ft__ymap_get(n, "frequency");
    if (!m->periodic_oscillating || !fr || nf == 0 ||
        m->speed_points * nf <= FT_STUDY_MAX_PERIODIC_POINTS)
        return FT_OK;
    size_t mark = ft__push_key(c, "frequency");
    ft_status st = ft__key_fail(c, fr, "points",
                                "too many points for the periodic track under the oscillating "
                                "load: %zu speeds x %zu frequencies > 0 = %zu (speed, frequency) "
                                "points, at most %d (each takes 20-40 ms; use fewer speed or "
                                "frequency points)",
                                m->speed_points, nf, m->speed_points * nf,
                                FT_STUDY_MAX_PERIODIC_POINTS);
    ft__pop(c, mark);
    return st;
}

static ft_status parse_moving(ft__vctx *c, const ft__ynode *n, void *study)
{
    ft_study *s = study;
    ft_study_moving *m = &s->moving;
    ft_status st;
    moving_defaults(m);
    if ((st = ft__want_map(c, n, " {speed, frequency, F0, F}")) != FT_OK ||
        (st = ft__check_keys(c, n, moving_keys, FT__NKEYS(moving_keys))) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "speed"))
        return ft__key_fail(c, n, "speed", "missing required key ({min, max, points, unit})");
    if ((st = ft__section(c, n, "speed", parse_speed, m, NULL)) != FT_OK ||
        (st = ft__section(c, n, "frequency", parse_frequency, m, NULL)) != FT_OK ||
        (st = ft__read_keys(c, n, moving_keys, FT__NKEYS(moving_keys), m)) != FT_OK ||
        (st = ft__word_key(c, n, "loss_model", "loss model", &ft_moving_loss_model_words,
                           &m->loss_model)) != FT_OK)
        return st;
    return s->layout.kind != FT_LAYOUT_CONTINUOUS ? check_periodic_oscillating(c, n, m) : FT_OK;
}

/* ---- crosscheck ----------------------------------------------------------------------------- */

#define CROSS(field) offsetof(ft_crosscheck_request, field)
static const ft__key crosscheck_keys[] = {
    {"f_min", FT__K_NUMBER, CROSS(f_min), 0, FT__R_POS, 0, 0, NULL, "hz"},
    {"f_max", FT__K_NUMBER, CROSS(f_max), 0, FT__R_POS, 0, 0, NULL, "hz"},
    {"points", FT__K_COUNT, CROSS(points), 0, 0, 2, 200, NULL, NULL},
    {"track_length", FT__K_NUMBER, CROSS(track_length), 0, FT__R_POS, 0, 0, NULL, "m"},
    FT__OTHER("speeds"),
    {"n_cells", FT__K_COUNT, CROSS(n_cells), 0, 0, 1, 200, NULL, NULL},
};

static ft_status parse_crosscheck(ft__vctx *c, const ft__ynode *v, void *study)
{
    ft_study *s = study;
    ft_crosscheck_request *x = &s->crosscheck;
    ft_status st;
    const ft__number_list speeds = {1, sizeof x->speeds_kmh / sizeof x->speeds_kmh[0], 0.0, 1,
                                    1000.0, "speeds in km/h",
                                    "expected a speed in km/h, 0 < V <= 1000"};
    ft_crosscheck_request_defaults(x);
    if ((st = grid_head(c, v, " {f_min, f_max, points, track_length, speeds, n_cells}",
                        crosscheck_keys, FT__NKEYS(crosscheck_keys), x, &x->f_min, &x->f_max)) !=
            FT_OK ||
        (st = ft__read_keys(c, v, crosscheck_keys + 2, 4, x)) != FT_OK ||
        (st = ft__read_number_list(c, v, "speeds", &speeds, x->speeds_kmh, &x->n_speeds)) != FT_OK)
        return st;
    if (s->layout.kind == FT_LAYOUT_CONTINUOUS)
        return ft__node_fail(c, v,
                             "the crosscheck needs discrete supports (not a continuous layout)");
    /* its vehicle: the time domain's, if the study has one */
    if (s->time_domain_enabled)
        x->vehicle = s->time_domain.vehicle;
    return FT_OK;
}

/* ---- analyses ------------------------------------------------------------------------------- */

static const ft__key analysis_keys[] = {FT__OTHER("bands"), FT__OTHER("receptance"),
                                        FT__OTHER("moving_load"), FT__OTHER("time_domain"),
                                        FT__OTHER("crosscheck")};

ft_status ft__parse_analyses(ft__vctx *c, const ft__ynode *n, void *study)
{
    ft_study *s = study;
    char list[128];
    ft_status st;

    if ((st = ft__want_map(c, n, " of analyses, e.g. {bands: {f_min, f_max, f_step}}")) != FT_OK)
        return st;
    ft__join_keys(analysis_keys, FT__NKEYS(analysis_keys), list, sizeof list);
    for (size_t i = 0; i < n->n; i++) {
        const ft__ynode *k = n->keys[i];
        if (ft__key_index(analysis_keys, FT__NKEYS(analysis_keys), k) < 0) {
            size_t mark = ft__push_key(c, k->text);
            st = ft__node_fail(c, k, "unknown analysis (expected one of: %s)", list);
            ft__pop(c, mark);
            return st;
        }
    }
    if (n->n == 0)
        return ft__node_fail(c, n, "expected at least one analysis (expected one of: %s)", list);
    /* the crosscheck takes the time domain's vehicle: it comes last */
    if ((st = ft__section(c, n, "bands", parse_bands, &s->bands, &s->bands_enabled)) != FT_OK ||
        (st = ft__section(c, n, "receptance", parse_receptance, &s->receptance,
                          &s->receptance_enabled)) != FT_OK ||
        (st = ft__section(c, n, "moving_load", parse_moving, s, &s->moving_enabled)) != FT_OK ||
        (st = ft__section(c, n, "time_domain", ft__parse_time_domain, &s->time_domain,
                          &s->time_domain_enabled)) != FT_OK)
        return st;
    return ft__section(c, n, "crosscheck", parse_crosscheck, s, &s->crosscheck_enabled);
}

/* The keys of this file with units (ft_study_key_unit). */
const ft__key_section ft__analyses_unit_sections[FT__ANALYSES_UNIT_SECTIONS] = {
    {"bands", bands_keys, FT__NKEYS(bands_keys)},
    {"receptance", receptance_keys, FT__NKEYS(receptance_keys)},
    {"crosscheck", crosscheck_keys, FT__NKEYS(crosscheck_keys)},
    {"moving_load", moving_keys, FT__NKEYS(moving_keys)},
};
