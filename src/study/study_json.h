/* floqtrack — a study as JSON, for the run record (run.json). Internal to the tree.
 *
 * The object holds the whole study as the loader understood it: every default filled in,
 * keys named exactly as in the study format, so that it reads back as an equivalent study.
 */
#ifndef FT_STUDY_JSON_H
#define FT_STUDY_JSON_H

#include <json-c/json.h>

#include "floqtrack/study.h"

/* A new JSON object (the caller owns it: json_object_put), or NULL when out of memory. */
struct json_object *ft_study_json(const ft_study *study);

#endif
