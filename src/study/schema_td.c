/* floqtrack — the study schema: the time-domain analysis (speeds, vehicle and its Hertz
 * contact, rail surface, settlement). Every section is a key table (schema.h) plus the rules a
 * table cannot say; the Hertz geometry's defaults are the library's
 * (ft_hertz_geometry_defaults).
 */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "study/schema.h"
#include "util/util.h"

FT__WORDS(ft_td_speed_unit, ft_td_speed_unit);
FT__WORDS(ft_td_surface_kind, ft_td_surface_kind);

/* ---- speeds --------------------------------------------------------------------------------- */

#define SPEEDS(field) offsetof(ft_time_domain_speeds, field)
static const ft__key speed_keys[] = {
    {"min", FT__K_NUMBER, SPEEDS(min), 1, FT__R_NONNEG, 0, 0, " (lowest speed)", NULL},
    {"max", FT__K_NUMBER, SPEEDS(max), 0, FT__R_NONNEG, 0, 0, NULL, NULL},
    {"step", FT__K_NUMBER, SPEEDS(step), 0, FT__R_POS, 0, 0, NULL, NULL},
    FT__OTHER("unit"),
};

/* min, min + step, ... max: one speed without max; a step for more; at most 10000 speeds. */
static ft_status parse_speeds(ft__vctx *c, const ft__ynode *v, void *speeds)
{
    ft_time_domain_speeds *sp = speeds;
    int unit = FT_TD_SPEED_M_S;
    ft_status st;
    if ((st = ft__want_map(c, v, " {min, max, step, unit}")) != FT_OK ||
        (st = ft__check_keys(c, v, speed_keys, FT__NKEYS(speed_keys))) != FT_OK)
        return st;
    st = ft__word_key(c, v, "unit", "speed unit", &ft_td_speed_unit_words, &unit);
    sp->unit = (ft_td_speed_unit)unit;
    if (st != FT_OK || (st = ft__read_keys(c, v, speed_keys, 3, sp)) != FT_OK)
        return st;
    const int has_max = ft__ymap_get(v, "max") != NULL, has_step = ft__ymap_get(v, "step") != NULL;
    if (!has_max)
        sp->max = sp->min;
    if (sp->max < sp->min)
        return ft__key_fail(c, v, "max", "must be >= min (got %g < %g)", sp->max, sp->min);
    if (sp->max > sp->min && !has_step)
        return ft__key_fail(c, v, "step", "missing required key (speed step, same unit)");
    if (has_step && (sp->max - sp->min) / sp->step > 10000)
        return ft__key_fail(c, v, "step", "too small: more than 10000 speeds");
    if (!has_step)
        sp->step = 1.0; /* one speed: the step is not used */
    return FT_OK;
}

/* ---- vehicle -------------------------------------------------------------------------------- */

#define HERTZ(field) offsetof(ft_hertz_geometry, field)
static const ft__key hertz_keys[] = {
    {"wheel_radius", FT__K_NUMBER, HERTZ(wheel_radius), 1, FT__R_POS, 0, 0,
     " (rolling radius of the wheel, m)", "m"},
    {"rail_profile_radius", FT__K_NUMBER, HERTZ(rail_profile_radius), 1, FT__R_POS, 0, 0,
     " (transverse radius of the rail head, m)", "m"},
    {"wheel_profile_radius", FT__K_NUMBER, HERTZ(wheel_profile_radius), 0, FT__R_NONNEG, 0, 0,
     NULL, "m"},
    {"rail_radius", FT__K_NUMBER, HERTZ(rail_radius), 0, FT__R_NONNEG, 0, 0, NULL, "m"},
    {"E", FT__K_NUMBER, HERTZ(E), 0, FT__R_POS, 0, 0, NULL, "pa"},
    {"poisson", FT__K_NUMBER, HERTZ(poisson), 0, FT__R_ANY, 0, 0, NULL, NULL},
};

/* vehicle.hertz: the geometry of the wheel-rail contact; C_H = ft_hertz_constant of it (a
 * failure there is reported at the hertz key). Each value is checked at its own key first. */
static ft_status parse_hertz(ft__vctx *c, const ft__ynode *n, void *time_domain)
{
    ft_study_time_domain *td = time_domain;
    ft_hertz_geometry *g = &td->hertz;
    char msg[256] = "";
    ft_status st;
    ft_hertz_geometry_defaults(g);
    if ((st = ft__want_map(c, n, " {wheel_radius, rail_profile_radius, ...}")) != FT_OK ||
        (st = ft__check_keys(c, n, hertz_keys, FT__NKEYS(hertz_keys))) != FT_OK ||
        (st = ft__read_keys(c, n, hertz_keys, FT__NKEYS(hertz_keys), g)) != FT_OK)
        return st;
    if (ft__ymap_get(n, "poisson") && !(g->poisson > 0.0 && g->poisson < 0.5))
        return ft__key_fail(c, n, "poisson", "must be > 0 and < 0.5 (got %g)", g->poisson);
    if (ft_hertz_constant(g, &td->vehicle.hertz_constant, msg, sizeof msg) != FT_OK) {
        /* "hertz: what" from the library: the path names the key already */
        const char *what = strncmp(msg, "hertz: ", 7) == 0 ? msg + 7 : msg;
        return ft__node_fail(c, n, "%s", what);
    }
    td->has_hertz = 1;
    return FT_OK;
}

#define VEHICLE(field) offsetof(ft_time_domain_vehicle, field)
static const ft__key vehicle_keys[] = {
    {"wheel_mass", FT__K_NUMBER, VEHICLE(wheel_mass), 1, FT__R_POS, 0, 0, " (kg)", "kg"},
    {"body_mass", FT__K_NUMBER, VEHICLE(body_mass), 0, FT__R_NONNEG, 0, 0, NULL, "kg"},
    /* required with a body: read by parse_vehicle's own rule */
    {"primary_stiffness", FT__K_OTHER, VEHICLE(primary_stiffness), 0, FT__R_POS, 0, 0,
     " (N/m, carries the body)", "n_per_m"},
    {"primary_damping", FT__K_NUMBER, VEHICLE(primary_damping), 0, FT__R_NONNEG, 0, 0, NULL,
     "n_s_per_m"},
    {"hertz_constant", FT__K_NUMBER, VEHICLE(hertz_constant), 1, FT__R_POS, 0, 0,
     " (C_H of F = C_H delta^1.5, N/m^1.5)", NULL},
    FT__OTHER("hertz"),
};
enum { V_WHEEL, V_BODY, V_PRIMARY_K, V_PRIMARY_C, V_HERTZ_CONSTANT, V_HERTZ };

static ft_status parse_vehicle(ft__vctx *c, const ft__ynode *v, void *time_domain)
{
    ft_study_time_domain *td = time_domain;
    ft_time_domain_vehicle *vh = &td->vehicle;
    const ft__key *kp = &vehicle_keys[V_PRIMARY_K];
    ft_status st;
    if ((st = ft__want_map(c, v, " {wheel_mass, ...}")) != FT_OK ||
        (st = ft__check_keys(c, v, vehicle_keys, FT__NKEYS(vehicle_keys))) != FT_OK ||
        (st = ft__read_keys(c, v, vehicle_keys, 2, vh)) != FT_OK ||
        (st = ft__num_key(c, v, kp->name, vh->body_mass > 0.0, kp->rule, &vh->primary_stiffness,
                          NULL, kp->doc)) != FT_OK ||
        (st = ft__read_keys(c, v, vehicle_keys + V_PRIMARY_C, 1, vh)) != FT_OK)
        return st;
    /* exactly one of hertz_constant and hertz */
    const int has_hertz = ft__ymap_get(v, "hertz") != NULL;
    const int has_constant = ft__ymap_get(v, "hertz_constant") != NULL;
    if (has_hertz && has_constant)
        return ft__either(c, v, "hertz_constant", "hertz", 1);
    if (!has_hertz && !has_constant)
        return ft__key_fail(c, v, "hertz_constant",
                            "missing required key (give hertz_constant, C_H of F = C_H "
                            "delta^1.5 in N/m^1.5, or hertz: {wheel_radius, "
                            "rail_profile_radius, ...} to compute it)");
    if (has_constant)
        return ft__read_keys(c, v, vehicle_keys + V_HERTZ_CONSTANT, 1, vh);
    return ft__section(c, v, "hertz", parse_hertz, td, NULL);
}

/* ---- rail surface --------------------------------------------------------------------------- */

#define SURFACE(field) offsetof(ft_time_domain_surface, field)
static const ft__key all_surface_keys[] = {
    FT__OTHER("kind"),
    {"amplitude", FT__K_NUMBER, SURFACE(amplitude), 1, FT__R_POS, 0, 0,
     " (semi-amplitude of the corrugation, m)", "m"},
    {"wavelength", FT__K_NUMBER, SURFACE(wavelength), 1, FT__R_POS, 0, 0, " (wavelength, m)", "m"},
    {"depth", FT__K_NUMBER, SURFACE(amplitude), 1, FT__R_POS, 0, 0,
     " (depth of the irregularity, m)", "m"},
    {"length", FT__K_NUMBER, SURFACE(wavelength), 1, FT__R_POS, 0, 0,
     " (length of the irregularity, m)", "m"},
    {"start", FT__K_NUMBER, SURFACE(start), 0, FT__R_NONNEG, 0, 0, NULL, "m"},
    {"end", FT__K_NUMBER, SURFACE(end), 0, FT__R_NONNEG, 0, 0, NULL, "m"},
    {"depth2", FT__K_NUMBER, SURFACE(depth2), 0, FT__R_NONNEG, 0, 0, NULL, "m"},
    {"flank", FT__K_NUMBER, SURFACE(flank), 0, FT__R_NONNEG, 0, 0, NULL, "m"},
    FT__OTHER("file"),
    {"offset", FT__K_NUMBER, SURFACE(profile_offset), 0, FT__R_ANY, 0, 0, NULL, "m"},
};
enum { S_KIND, S_AMPLITUDE, S_WAVELENGTH, S_DEPTH, S_LENGTH, S_START, S_END, S_DEPTH2, S_FLANK,
       S_FILE, S_OFFSET, S_N };

/* The keys of each kind (indices into all_surface_keys, -1 ends), in the order they are read. */
static const int surface_keys[][S_N + 1] = {
    [FT_TD_SURFACE_SMOOTH] = {S_KIND, -1},
    [FT_TD_SURFACE_CORRUGATION] = {S_KIND, S_AMPLITUDE, S_WAVELENGTH, S_START, S_END, -1},
    [FT_TD_SURFACE_UNIMODAL] = {S_KIND, S_DEPTH, S_LENGTH, S_START, -1},
    [FT_TD_SURFACE_BIMODAL] = {S_KIND, S_DEPTH, S_LENGTH, S_START, S_DEPTH2, S_FLANK, -1},
    [FT_TD_SURFACE_MEASURED] = {S_KIND, S_FILE, S_OFFSET, -1},
};

/* Where one rail surface goes: the surface and its profile file's path. */
typedef struct surface_dst {
    ft_time_domain_surface *sf;
    char *file;
    size_t len;
} surface_dst;

/* A measured profile: a regular data file (docs/study-format.md), resolved against the study
 * file's folder. */
static ft_status parse_profile_file(ft__vctx *c, const ft__ynode *v, void *dst)
{
    const surface_dst *d = dst;
    char why[128];
    ft_status st = ft__data_path(c, v, "profile", d->file, d->len);
    if (st != FT_OK)
        return st;
    FILE *f = ft__fopen_data(d->file, FT__DATA_MAX_BYTES, why, sizeof why);
    if (!f)
        return ft__node_fail(
            c, v,
            "cannot read the profile %s: %s; a profile is a regular file of at most "
            "%zu MiB",
            d->file, why, FT__DATA_MAX_BYTES >> 20);
    fclose(f);
    return FT_OK;
}

static ft_status parse_one_surface(ft__vctx *c, const ft__ynode *n, surface_dst *d)
{
    ft_time_domain_surface *sf = d->sf;
    ft__key keys[S_N];
    int kind = 0;
    ft_status st;
    if ((st = ft__want_map(c, n, " {kind, ...}")) != FT_OK)
        return st;
    if ((st = ft__need_word(c, n, "kind", "rail surface", &ft_td_surface_kind_words, 0, &kind)) !=
        FT_OK)
        return st;
    const size_t nk = ft__select_keys(all_surface_keys, surface_keys[kind], keys);
    if ((st = ft__check_keys(c, n, keys, nk)) != FT_OK)
        return st;
    sf->kind = (ft_td_surface_kind)kind;
    if (sf->kind == FT_TD_SURFACE_MEASURED) {
        if (!ft__ymap_get(n, "file"))
            return ft__key_fail(c, n, "file",
                                "missing required key (a CSV file with columns x_m,z_m)");
        if ((st = ft__section(c, n, "file", parse_profile_file, d, NULL)) != FT_OK)
            return st;
    }
    return ft__read_keys(c, n, keys, nk, sf);
}

/* rail_surface: one surface for every rail, or (two rails) a list of two, rail 0's and rail
 * 1's (the one-rail check refuses the list: schema_track.c). */
static ft_status parse_surface(ft__vctx *c, const ft__ynode *n, void *time_domain)
{
    ft_study_time_domain *td = time_domain;
    surface_dst d[2] = {{&td->surface, td->profile_file, sizeof td->profile_file},
                        {&td->surface_rail1, td->profile_file_rail1,
                         sizeof td->profile_file_rail1}};
    if (n->kind != FT__Y_SEQ)
        return parse_one_surface(c, n, &d[0]);
    if (n->n != 2)
        return ft__node_fail(c, n, "a list of two rail surfaces, rail 0's and rail 1's (got %zu "
                             "items), or one surface for both rails", n->n);
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < 2; i++) {
        const size_t mark = ft__push_index(c, i);
        st = parse_one_surface(c, n->items[i], &d[i]);
        ft__pop(c, mark);
    }
    td->surface_per_rail = st == FT_OK;
    return st;
}

/* ---- time domain ---------------------------------------------------------------------------- */

#define TD(field) offsetof(ft_study_time_domain, field)
static const ft__key td_keys[] = {
    FT__OTHER("speeds"),
    FT__OTHER("vehicle"),
    FT__OTHER("rail_surface"),
    /* optional: absent, the one-rail time domain chooses it per speed from the track's decay */
    {"track_length", FT__K_NUMBER, TD(track_length), 0, FT__R_POS, 0, 0,
     " (length of the finite track, m)", "m"},
    {"dt", FT__K_NUMBER, TD(dt), 0, FT__R_NONNEG, 0, 0, NULL, "s"},
    {"f_max", FT__K_NUMBER, TD(f_max), 0, FT__R_NONNEG, 0, 0, NULL, "hz"},
    {"damping_frequency", FT__K_NUMBER, TD(damping_frequency), 0, FT__R_POS, 0, 0, NULL, "hz"},
    /* optional: absent, each speed's run-in from the start rule (damped or not) */
    {"run_in", FT__K_NUMBER, TD(run_in), 0, FT__R_POS, 0, 0, " (s of travel before the window)",
     "s"},
    FT__OTHER("history"),
    FT__OTHER("settlement"),
};

static const ft__key settle_keys[] = {
    {"cycles", FT__K_NUMBER, TD(settlement_cycles), 1, FT__R_POS, 0, 0,
     " (number of load cycles N of Hettler's law, >= 1)", NULL},
    {"speed", FT__K_NUMBER, TD(settlement_speed), 1, FT__R_NONNEG, 0, 0,
     " (speed of the settling run, unit of speeds)", NULL},
};

static ft_status parse_settlement(ft__vctx *c, const ft__ynode *v, void *time_domain)
{
    ft_study_time_domain *td = time_domain;
    ft_status st;
    if ((st = ft__want_map(c, v, " {cycles, speed}")) != FT_OK ||
        (st = ft__check_keys(c, v, settle_keys, FT__NKEYS(settle_keys))) != FT_OK ||
        (st = ft__read_keys(c, v, settle_keys, 1, td)) != FT_OK)
        return st;
    if (td->settlement_cycles < 1.0)
        return ft__key_fail(c, v, "cycles", "must be >= 1 (got %g)", td->settlement_cycles);
    if ((st = ft__read_keys(c, v, settle_keys + 1, 1, td)) != FT_OK)
        return st;
    if (td->settlement_speed < td->speeds.min || td->settlement_speed > td->speeds.max)
        return ft__key_fail(c, v, "speed", "not a speed of the sweep (%g to %g)", td->speeds.min,
                            td->speeds.max);
    td->settlement = 1;
    return FT_OK;
}

ft_status ft__parse_time_domain(ft__vctx *c, const ft__ynode *n, void *time_domain)
{
    ft_study_time_domain *td = time_domain;
    char in_sweep[96];
    ft_status st;
    memset(td, 0, sizeof *td);
    if ((st = ft__want_map(c, n, " {speeds, vehicle, rail_surface, track_length}")) != FT_OK ||
        (st = ft__check_keys(c, n, td_keys, FT__NKEYS(td_keys))) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "speeds"))
        return ft__key_fail(c, n, "speeds", "missing required key ({min, max, step, unit})");
    if ((st = ft__section(c, n, "speeds", parse_speeds, &td->speeds, NULL)) != FT_OK)
        return st;
    if (!ft__ymap_get(n, "vehicle"))
        return ft__key_fail(c, n, "vehicle",
                            "missing required key ({wheel_mass, body_mass, primary_stiffness, "
                            "primary_damping, hertz_constant or hertz})");
    td->surface.kind = td->surface_rail1.kind = FT_TD_SURFACE_SMOOTH;
    if ((st = ft__section(c, n, "vehicle", parse_vehicle, td, NULL)) != FT_OK ||
        (st = ft__section(c, n, "rail_surface", parse_surface, td, NULL)) != FT_OK ||
        (st = ft__read_keys(c, n, td_keys, FT__NKEYS(td_keys), td)) != FT_OK)
        return st;
    snprintf(in_sweep, sizeof in_sweep, "not a speed of the sweep (%g to %g)", td->speeds.min,
             td->speeds.max);
    const ft__number_list hs = {0, FT_STUDY_MAX_HISTORY, td->speeds.min, 0, td->speeds.max,
                                "speeds", in_sweep};
    if ((st = ft__read_number_list(c, n, "history", &hs, td->history, &td->n_history)) != FT_OK)
        return st;
    return ft__section(c, n, "settlement", parse_settlement, td, NULL);
}

/* The keys of this file with units (ft_study_key_unit). */
const ft__key_section ft__td_unit_sections[FT__TD_UNIT_SECTIONS] = {
    {"time_domain", td_keys, FT__NKEYS(td_keys)},
    {"vehicle", vehicle_keys, FT__NKEYS(vehicle_keys)},
    {"hertz", hertz_keys, FT__NKEYS(hertz_keys)},
    {"rail_surface", all_surface_keys, FT__NKEYS(all_surface_keys)},
};
