#include <floqtrack/floqtrack.h>
#include <stdio.h>

int main(int argc, char **argv)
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
    /* the whole study into a folder, as `floqtrack run STUDY -o OUTDIR --no-plot` writes it */
    ft_batch_options o;
    ft_batch_options_defaults(&o);
    o.study = "studies/classic.yaml";
    o.outdir = argc > 1 ? argv[1] : "out/classic";
    o.no_plot = 1;
    const int outcome = ft_batch_run(&o);                /* 0: everything written */
    printf("%s: %s\n", o.outdir, outcome == FT_BATCH_OK ? "written" : "failed");
    return outcome;
}
