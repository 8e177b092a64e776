/* floqtrack example: run a study through the library alone and write its tables.
 *
 *   cc run_study.c $(pkg-config --cflags --libs floqtrack) -o run_study
 *   ./run_study studies/classic.yaml out/classic
 *
 * Loads the study (sweeps and comparisons expand into cases), runs every case with ft_run_case
 * and writes each result table as OUTDIR/<case>/<table>.csv (a single case straight into
 * OUTDIR; a sweep into case-NNN/, a comparison into its variants' names), and the sweep's or
 * comparison's summary tables into OUTDIR; a case with an optimise: or fit: key runs the search
 * (ft_optimise, ft_fit), writes its tables and the optimum's results into <case>/optimum/.
 * Uses the public API only. The folders must exist
 * or be creatable with mkdir(2) one level deep. Exit status: 0 ok, 1 failure.
 */
#include <floqtrack/floqtrack.h>

#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

static int write_tables(const ft_run *run, const char *dir)
{
    char path[4096], err[512];
    for (size_t i = 0; i < ft_run_table_count(run); i++) {
        const char *name;
        const ft_table *t = ft_run_table(run, i, &name);
        if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path) {
            fprintf(stderr, "run_study: %s/%s: path too long\n", dir, name);
            return 1;
        }
        if (ft_table_write_csv(t, path, err, sizeof err) != FT_OK) {
            fprintf(stderr, "run_study: %s\n", err);
            return 1;
        }
    }
    return 0;
}

/* A case with an optimise: or fit: key: the search's tables into dir, the optimum's results
 * into dir/optimum (as the command-line tool writes them). *run receives the optimum's run. */
static int search_case(const char *study, const ft_study_case *sc, const char *dir, ft_run **run)
{
    /* the study loaded again at each point, with the case's swept values */
    ft_override base[64];
    for (size_t k = 0; k < sc->n_swept && k < 64; k++)
        base[k] = (ft_override){sc->swept_paths[k], sc->swept_values[k]};
    ft_study_file_source file = {study, base, sc->n_swept < 64 ? sc->n_swept : 64};
    const ft_study_source src = ft_study_source_file(&file);
    ft_optimise_result opt;
    ft_fit_result fit;
    ft_table *t[FT_FIT_N_TABLES] = {NULL};
    const char *names[FT_FIT_N_TABLES] = {"optimise_history.csv"};
    size_t n = 0;
    const ft_override *optimum = NULL;
    size_t n_optimum = 0;
    ft_status st;
    if (sc->study.optimise) {
        st = ft_optimise(sc->study.optimise, &src, NULL, NULL, &opt);
        if (st == FT_OK && (st = ft_optimise_history_table(sc->study.optimise, &opt, &t[0])) == FT_OK)
            n = 1;
        optimum = opt.optimum;
        n_optimum = opt.n_optimum;
    } else {
        st = ft_fit(sc->study.fit, &src, NULL, NULL, &fit);
        if (st == FT_OK && (st = ft_fit_tables(sc->study.fit, &fit, t)) == FT_OK)
            n = FT_FIT_N_TABLES;
        for (int i = 0; i < FT_FIT_N_TABLES; i++)
            names[i] = ft_fit_table_name(i);
        optimum = fit.optimum;
        n_optimum = fit.n_optimum;
    }
    int rc = st == FT_OK ? 0 : 1;
    if (rc)
        fprintf(stderr, "run_study: %s\n", ft_errmsg());
    for (size_t i = 0; i < n; i++) {
        char path[4096], err[512];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (rc == 0 && ft_table_write_csv(t[i], path, err, sizeof err) != FT_OK) {
            fprintf(stderr, "run_study: %s\n", err);
            rc = 1;
        }
        ft_table_destroy(t[i]);
    }
    ft_study_set at;
    ft_diag diag;
    if (rc == 0 && src.study(src.user, optimum, n_optimum, &at, &diag) != FT_OK) {
        fprintf(stderr, "run_study: the optimum: %s\n", diag.message);
        rc = 1;
    } else if (rc == 0) {
        char sub[2100];
        snprintf(sub, sizeof sub, "%s/optimum", dir);
        mkdir(sub, 0777);
        if (ft_run_case(run, &at.cases[0].study, NULL) != FT_OK) {
            fprintf(stderr, "run_study: the optimum: %s\n", ft_errmsg());
            rc = 1;
        } else {
            rc = write_tables(*run, sub);
        }
        ft_study_set_free(&at);
    }
    if (sc->study.optimise && st == FT_OK)
        ft_optimise_result_free(&opt);
    if (sc->study.fit && st == FT_OK)
        ft_fit_result_free(&fit);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: run_study STUDY OUTDIR\n");
        return 1;
    }
    ft_study_set set;
    ft_diag diag;
    if (ft_study_load(argv[1], NULL, 0, &set, &diag) != FT_OK) {
        char line[2048];
        ft_diag_format(&diag, line, sizeof line);
        fprintf(stderr, "%s\n", line);
        return 1;
    }
    mkdir(argv[2], 0777);
    ft_run **runs = calloc(set.n_cases, sizeof *runs);
    int rc = runs ? 0 : 1;
    for (size_t c = 0; rc == 0 && c < set.n_cases; c++) {
        char dir[2048];
        if (set.is_compare)
            snprintf(dir, sizeof dir, "%s/%s", argv[2], set.cases[c].name);
        else if (set.is_sweep)
            snprintf(dir, sizeof dir, "%s/case-%03zu", argv[2], c + 1);
        else
            snprintf(dir, sizeof dir, "%s", argv[2]);
        mkdir(dir, 0777);
        if (set.cases[c].study.optimise || set.cases[c].study.fit) {
            rc = search_case(argv[1], &set.cases[c], dir, &runs[c]);
            continue;
        }
        /* histories are held as tables (no stream); comparisons need the layout metrics */
        const ft_run_options opts = {.layout_metrics = set.is_compare};
        if (ft_run_case(&runs[c], &set.cases[c].study, &opts) != FT_OK) {
            fprintf(stderr, "run_study: case %zu: %s\n", c + 1, ft_errmsg());
            rc = 1;
            break;
        }
        rc = write_tables(runs[c], dir);
    }
    if (rc == 0) {
        const char *names[3];
        ft_table *tables[3];
        size_t n = 0;
        if (ft_run_summary_tables(&set, runs, &n, names, tables) != FT_OK) {
            fprintf(stderr, "run_study: %s\n", ft_errmsg());
            rc = 1;
        }
        for (size_t i = 0; i < n; i++) {
            char path[4096], err[512];
            snprintf(path, sizeof path, "%s/%s", argv[2], names[i]);
            if (rc == 0 && ft_table_write_csv(tables[i], path, err, sizeof err) != FT_OK) {
                fprintf(stderr, "run_study: %s\n", err);
                rc = 1;
            }
            ft_table_destroy(tables[i]);
        }
    }
    for (size_t c = 0; runs && c < set.n_cases; c++)
        ft_run_destroy(runs[c]);
    free(runs);
    ft_study_set_free(&set);
    return rc;
}
