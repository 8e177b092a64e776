/* tests/run — threads inside one case (issue 12): every analysis with a frequency or speed sweep
 * (bands and their count-based band edges, receptance with and without defects, the
 * continuous moving-load maps, the periodic track under a constant and an oscillating moving
 * load, the time-domain speeds and the settlement's second sweep) run through ft_run_case on
 * 1 and on 3 threads gives the same tables, in the same order, and the same figures, bit for
 * bit: each point of a sweep is independent and written to its own slot
 * (src/util/parallel.h), so no tolerance applies.
 * The shipped studies are cut down by overrides to keep the test short. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "floqtrack/floqtrack.h"
#include "ft_test.h"

static const char *studies;

static ft_run *run_with(const ft_study *study, int threads)
{
    ft_run *run = NULL;
    const ft_run_options opts = {.n_threads = threads};
    if (ft_run_case(&run, study, &opts) != FT_OK) {
        ftt_fail("%d threads: %s", threads, ft_errmsg());
        return NULL;
    }
    return run;
}

static int same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* Every cell of every table and every figure of a equals b's, bit for bit. */
static void compare_runs(const char *name, const ft_run *a, const ft_run *b)
{
    const size_t nt = ft_run_table_count(a);
    int ok = nt == ft_run_table_count(b) && nt > 0;
    size_t cells = 0;
    for (size_t i = 0; ok && i < nt; i++) {
        const char *na, *nb;
        const ft_table *ta = ft_run_table(a, i, &na), *tb = ft_run_table(b, i, &nb);
        ok = strcmp(na, nb) == 0 && (ta == NULL) == (tb == NULL);
        if (!ok || !ta)
            continue;
        ok = ft_table_rows(ta) == ft_table_rows(tb) && ft_table_cols(ta) == ft_table_cols(tb);
        for (size_t c = 0; ok && c < ft_table_cols(ta); c++)
            for (size_t r = 0; ok && r < ft_table_rows(ta); r++, cells++) {
                switch (ft_table_column_type(ta, c)) {
                case FT_COL_DOUBLE:
                    ok = same_double(ft_table_get_double(ta, r, c), ft_table_get_double(tb, r, c));
                    break;
                case FT_COL_INT:
                    ok = ft_table_get_int(ta, r, c) == ft_table_get_int(tb, r, c);
                    break;
                default:
                    ok = strcmp(ft_table_get_text(ta, r, c), ft_table_get_text(tb, r, c)) == 0;
                }
                if (!ok)
                    ftt_fail("%s: %s row %zu column %s differs", name, na, r,
                             ft_table_column_name(ta, c));
            }
    }
    ftt_check(ok, "%s: %zu tables, %zu cells: 3 threads bit-identical to 1", name, nt, cells);
    const size_t nf = ft_run_figure_count(a);
    int fok = nf == ft_run_figure_count(b);
    for (size_t i = 0; fok && i < nf; i++)
        fok = strcmp(ft_run_figure(a, i)->name, ft_run_figure(b, i)->name) == 0
              && same_double(ft_run_figure(a, i)->value, ft_run_figure(b, i)->value);
    ftt_check(fok, "%s: %zu figures bit-identical", name, nf);
}

static void check_study(const char *file, const ft_override *ov, size_t n_ov)
{
    char path[1024];
    ft_diag diag;
    ft_study_set set;
    snprintf(path, sizeof path, "%s/%s", studies, file);
    if (!ftt_require(file, ft_study_load(path, ov, n_ov, &set, &diag) == FT_OK, diag.message))
        return;
    ft_run *one = run_with(&set.cases[0].study, 1);
    ft_run *three = run_with(&set.cases[0].study, 3);
    if (one && three)
        compare_runs(file, one, three);
    ft_run_destroy(one);
    ft_run_destroy(three);
    ft_study_set_free(&set);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_threads STUDIES_DIR\n");
        return 2;
    }
    studies = argv[1];
    /* bands (10,000 points would be the benchmark; 600 here) and receptance */
    const ft_override rec[] = {{"analyses.receptance.points", "120"},
                               {"analyses.bands.f_step", "8.3"}};
    check_study("receptance.yaml", rec, 2);
    const ft_override def[] = {{"analyses.receptance.points", "80"}};
    check_study("defects.yaml", def, 1);
    const ft_override mov[] = {{"analyses.moving_load.speed.points", "9"},
                               {"analyses.moving_load.frequency.points", "13"}};
    check_study("moving-load-track.yaml", mov, 2);
    const ft_override osc[] = {{"analyses.moving_load.speed.points", "5"},
                               {"analyses.moving_load.frequency.points", "3"}};
    check_study("moving-oscillating-track.yaml", osc, 2);
    const ft_override td[] = {{"analyses.time_domain.speeds.max", "120"},
                              {"analyses.time_domain.track_length", "40"}};
    check_study("settlement.yaml", td, 2);
    return ftt_summary("test_threads");
}
