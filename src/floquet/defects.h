/* floqtrack — internal: the checks of local defects against the cell they sit in, shared by the
 * receptance plans (src/floquet/receptance.c) and the study's cell (src/study/cell.c), so that
 * `floqtrack check` refuses what `run` would. */
#ifndef FT_FLOQUET_DEFECTS_H
#define FT_FLOQUET_DEFECTS_H

#include <stddef.h>

#include "floqtrack/receptance.h"

/* FT_OK, or FT_ERR_INVALID with "sleeper N: why" in err when a defect does not fit its sleeper's
 * support (a rigid support cannot hang or fracture; only a sleeper on ballast can hang) or the
 * cell has no sleepers. Any number of missing sleepers fits: the defect segment extends itself
 * with regular cells until a support is left. */
ft_status ft__defects_check(const ft_cell *cell, const ft_defect *defects, size_t n_def,
                            char *err, size_t errlen);

#endif
