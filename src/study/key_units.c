/* floqtrack — the SI unit of a study key, for the name of its column in cases.csv
 * (`layout.spacing_m`, `support.pad.stiffness_n_per_m`): a swept key's column ends in its
 * unit by the rule of docs/outputs.md (`_m` m, `_n_per_m` N/m, `_hz` Hz, `_pa` Pa, `_kg` kg,
 * ...; a name without a suffix is a pure number, a count or a word). The units are those of
 * docs/study-format.md and are stated once, in the schema's key descriptors (ft__key.unit):
 * this file only finds a key's descriptor. A key is matched by the last components of the
 * mapping that holds it (list indices left out), so that `support.pad.stiffness` and
 * `support_types.soft.pad.stiffness` are both a pad's stiffness. Keys whose unit the study
 * chooses (speeds: `unit: kmh | m_s`) and keys whose name already ends in their unit
 * (`angle_deg`, `f_hz`) have none. */
#include <stdio.h>
#include <string.h>

#include "floqtrack/study.h"
#include "study/schema.h"

/* Every schema file's tables of keys with units. */
static const struct {
    const ft__key_section *list;
    size_t n;
} sections[] = {{ft__model_unit_sections, FT__MODEL_UNIT_SECTIONS},
                {ft__td_unit_sections, FT__TD_UNIT_SECTIONS},
                {ft__analyses_unit_sections, FT__ANALYSES_UNIT_SECTIONS}};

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
    /* the mapping's path and the key: "layout.spacing" -> "layout", "spacing" */
    char *dot = strrchr(bare, '.');
    if (!dot)
        return NULL;
    *dot = '\0';
    const char *key = dot + 1;
    for (size_t f = 0; f < sizeof sections / sizeof sections[0]; f++)
        for (const ft__key_section *s = sections[f].list; s < sections[f].list + sections[f].n;
             s++) {
            if (!ends_in(bare, s->tail))
                continue;
            for (size_t i = 0; i < s->n; i++)
                if (s->keys[i].unit && !strcmp(s->keys[i].name, key))
                    return s->keys[i].unit;
        }
    return NULL;
}

size_t ft_study_key_column(const char *path, char *buf, size_t len)
{
    const char *unit = ft_study_key_unit(path);
    const int n = unit ? snprintf(buf, len, "%s_%s", path, unit) : snprintf(buf, len, "%s", path);
    return n < 0 ? 0 : (size_t)n;
}
