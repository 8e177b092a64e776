/* floqtrack — the periodic cell of a study.
 *
 * Kept in its own file so that a program using only ft_study_load (the study unit tests) does
 * not pull in the model code when it links the static library.
 */
#include "floqtrack/study.h"

ft_status ft_study_build_cell(const ft_study *study, ft_cell *cell, char *err, size_t errlen)
{
    if (!study || !cell) {
        if (err && errlen)
            err[0] = '\0';
        return FT_ERR_INVALID;
    }
    return ft_cell_build(cell, &study->rail, &study->support, &study->foundation, &study->layout,
                         err, errlen);
}
