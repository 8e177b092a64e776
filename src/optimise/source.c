/* The usual study source of an optimisation or a fit: the study file loaded again with the key
 * values as overrides (optimise.h: ft_study_source_file). */
#include <stdlib.h>
#include <string.h>

#include "floqtrack/optimise.h"

static ft_status file_study(void *user, const ft_override *ov, size_t n, ft_study_set *set,
                            ft_diag *diag)
{
    const ft_study_file_source *f = user;
    ft_override *all = malloc((f->n_base + n + 1) * sizeof *all);
    if (!all)
        return FT_ERR_NOMEM;
    if (f->n_base)
        memcpy(all, f->base, f->n_base * sizeof *all);
    if (n)
        memcpy(all + f->n_base, ov, n * sizeof *all);
    const ft_status st = ft_study_load_case(f->path, all, f->n_base + n, set, diag);
    free(all);
    return st;
}

ft_study_source ft_study_source_file(ft_study_file_source *file)
{
    const ft_study_source s = {file_study, file};
    return s;
}
