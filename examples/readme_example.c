#include <floqtrack/floqtrack.h>
#include <stdio.h>

int main(void)
{
    ft_study_set set;
    ft_diag diag;
    if (ft_study_load("studies/classic.yaml", NULL, 0, &set, &diag) != FT_OK)
        return 1;
    ft_run *run;
    if (ft_run_case(&run, &set.cases[0].study, NULL) != FT_OK) {
        fprintf(stderr, "%s\n", ft_errmsg());         /* the one error channel */
        return 1;
    }
    const ft_figure *f = ft_run_find_figure(run, "bands.cut_on_hz");
    printf("%s = %g %s\n", f->name, f->value, f->unit);
    const ft_table *edges = ft_run_find_table(run, "band_edges.csv");
    printf("%zu bands\n", ft_table_rows(edges));
    ft_run_destroy(run);
    ft_study_set_free(&set);
    return 0;
}
