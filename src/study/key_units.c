/* floqtrack — the SI unit of a study key, for the name of its column in cases.csv
 * (`layout.spacing_m`, `support.pad.stiffness_n_per_m`): a swept key's column ends in its
 * unit by the rule of docs/outputs.md (`_m` m, `_n_per_m` N/m, `_hz` Hz, `_pa` Pa, `_kg` kg,
 * ...; a name without a suffix is a pure number, a count or a word). The units are those of
 * docs/study-format.md. A key is matched by its last components (list indices left out), so
 * that `support.pad.stiffness` and `track.pad.stiffness` both end in `pad.stiffness`. Keys
 * whose unit the study chooses (speeds: `unit: kmh | m_s`) and keys whose name already ends
 * in their unit (`angle_deg`, `f_hz`) get no suffix. */
#include <stdio.h>
#include <string.h>

#include "floqtrack/study.h"

typedef struct key_unit {
    const char *tail; /* the key path's last components */
    const char *unit; /* the column suffix              */
} key_unit;

/* The more specific tails first: `foundation.damping` before `damping`. */
static const key_unit units[] = {
    /* the rail */
    {"rail.E", "pa"},
    {"rail.G", "pa"},
    {"rail.I", "m4"},
    {"rail.A", "m2"},
    {"rail.mass", "kg_per_m"},
    /* supports and the continuous foundation */
    {"foundation.stiffness_per_m", "n_per_m2"},
    {"foundation.damping", "n_s_per_m2"},
    {"pad.stiffness", "n_per_m"},
    {"pad.damping", "n_s_per_m"},
    {"ballast.stiffness", "n_per_m"},
    {"ballast.damping", "n_s_per_m"},
    {"ballast.pitch_stiffness", "n_m_per_rad"},
    {"support.sleeper.mass", "kg"},
    {"support.sleeper.pitch_inertia", "kg_m2"},
    /* the layout */
    {"layout.spacing", "m"},
    {"layout.spacings", "m"},
    {"layout.gauge", "m"},
    {"layout.fastener_gap", "m"},
    {"layout.period", "m"},
    {"supports.position", "m"},
    /* the time domain: track, vehicle, contact, rail surface */
    {"time_domain.track_length", "m"},
    {"time_domain.dt", "s"},
    {"time_domain.max_time", "s"},
    {"time_domain.f_max", "hz"},
    {"time_domain.damping_frequency", "hz"},
    {"vehicle.wheel_mass", "kg"},
    {"vehicle.body_mass", "kg"},
    {"vehicle.primary_stiffness", "n_per_m"},
    {"vehicle.primary_damping", "n_s_per_m"},
    {"hertz.wheel_radius", "m"},
    {"hertz.rail_profile_radius", "m"},
    {"hertz.wheel_profile_radius", "m"},
    {"hertz.rail_radius", "m"},
    {"hertz.E", "pa"},
    {"rail_surface.amplitude", "m"},
    {"rail_surface.wavelength", "m"},
    {"rail_surface.start", "m"},
    {"rail_surface.end", "m"},
    {"rail_surface.depth", "m"},
    {"rail_surface.depth2", "m"},
    {"rail_surface.length", "m"},
    {"rail_surface.flank", "m"},
    {"rail_surface.offset", "m"},
    /* frequency grids and loads */
    {"bands.f_min", "hz"},
    {"bands.f_max", "hz"},
    {"bands.f_step", "hz"},
    {"receptance.f_min", "hz"},
    {"receptance.f_max", "hz"},
    {"crosscheck.f_min", "hz"},
    {"crosscheck.f_max", "hz"},
    {"crosscheck.track_length", "m"},
    {"moving_load.F", "n"},
    {"moving_load.F0", "n"},
};

/* path without its list indices ("layout.supports[2].position" -> "layout.supports.position") */
static void strip_indices(const char *path, char *out, size_t len)
{
    size_t n = 0;
    for (const char *p = path; *p && n + 1 < len; p++) {
        if (*p == '[') {
            while (*p && *p != ']')
                p++;
            if (!*p)
                break;
            continue;
        }
        out[n++] = *p;
    }
    out[n] = '\0';
}

/* 1 if path ends in tail at a component boundary */
static int ends_in(const char *path, const char *tail)
{
    const size_t np = strlen(path), nt = strlen(tail);
    return np >= nt && !strcmp(path + np - nt, tail) && (np == nt || path[np - nt - 1] == '.');
}

const char *ft_study_key_unit(const char *path)
{
    char bare[512];
    strip_indices(path ? path : "", bare, sizeof bare);
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (ends_in(bare, units[i].tail))
            return units[i].unit;
    return NULL;
}

size_t ft_study_key_column(const char *path, char *buf, size_t len)
{
    const char *unit = ft_study_key_unit(path);
    const int n = unit ? snprintf(buf, len, "%s_%s", path, unit) : snprintf(buf, len, "%s", path);
    return n < 0 ? 0 : (size_t)n;
}
