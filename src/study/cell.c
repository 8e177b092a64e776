/* floqtrack — the periodic cell of a study.
 *
 * Kept in its own file so that a program using only ft_study_load (the study unit tests) does
 * not pull in the model code when it links the static library.
 */
#include <stdio.h>

#include "floqtrack/study.h"

ft_status ft_study_build_cell(const ft_study *study, ft_cell *cell, char *err, size_t errlen)
{
    if (!study || !cell) {
        if (err && errlen)
            err[0] = '\0';
        return FT_ERR_INVALID;
    }
    if (study->rails == 2) {
        if (err && errlen)
            snprintf(err, errlen, "track.rails: a two-rail study has no one-rail cell "
                     "(ft_study_build_track_cell builds its track)");
        return FT_ERR_INVALID;
    }
    return ft_cell_build(cell, &study->rail, &study->support, &study->foundation, &study->layout,
                         err, errlen);
}

ft_status ft_study_build_track_cell(const ft_study *study, ft_track_cell *cell, char *err,
                                    size_t errlen)
{
    if (!study || !cell || study->rails != 2) {
        if (err && errlen)
            snprintf(err, errlen, "track.rails: not a two-rail study (expected track: {rails: 2})");
        return FT_ERR_INVALID;
    }
    return ft_track_cell_build(cell, &study->rail, &study->support, &study->layout, &study->track,
                               err, errlen);
}
