/* tests/output — speed of ft_table_write_csv on a 20,000-row x 5-column bands table
 * (f_hz, wave, mu_re, mu_im, decay_db_per_m), including fsync and rename; for comparison the
 * same rows through fprintf("%.17g") into a 1 MiB stdio buffer (no fsync). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <unistd.h>

#include "floqtrack/table.h"
#include "output/output.h"
#include "testutil.h"

static double now_ms(void)
{
    return 1e3 * ftt_now();
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    const char *where = argc > 1 ? argv[1] : ".";
    const int reps = 15;
    const char *const names[] = {"f_hz", "wave", "mu_re", "mu_im", "decay_db_per_m"};
    const ft_column_type types[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                    FT_COL_DOUBLE};
    ft_table *t = NULL;
    if (ft_table_create(&t, 5, names, types) != FT_OK)
        return 1;
    for (int i = 0; i < 10000; ++i) {
        double f = 1.0 + 0.3 * i;
        for (int w = 1; w <= 2; ++w) {
            double re = -0.01 * w - 1e-3 * sin(f / 37.0), im = fmod(f / 900.0 * w, FTT_PI);
            double dv[5] = {f, 0, re, im, 20.0 / log(10.0) * fabs(re) / 0.6};
            long iv[5] = {0, w, 0, 0, 0};
            if (ft_table_add_row(t, dv, iv, NULL) != FT_OK)
                return 1;
        }
    }
    char dir[4096], path[4096], err[512];
    snprintf(dir, sizeof dir, "%s/ft-bench-XXXXXX", where);
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    tu_path(path, sizeof path, dir, "bands.csv");

    double ours[15], theirs[15], fmt_only[15];
    int devnull = open("/dev/null", O_WRONLY);
    for (int r = 0; r < reps; ++r) {
        double t0 = now_ms();
        if (ft_table_write_csv(t, path, err, sizeof err) != FT_OK) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        ours[r] = now_ms() - t0;

        t0 = now_ms();
        if (ft__table_emit_csv(devnull, t, err, sizeof err) != FT_OK)
            return 1;
        fmt_only[r] = now_ms() - t0;

        static char buf[1 << 20];
        t0 = now_ms();
        FILE *f = fopen(path, "w");
        setvbuf(f, buf, _IOFBF, sizeof buf);
        fputs("f_hz,wave,mu_re,mu_im,decay_db_per_m\n", f);
        for (size_t i = 0; i < ft_table_rows(t); ++i)
            fprintf(f, "%.17g,%ld,%.17g,%.17g,%.17g\n", ft_table_get_double(t, i, 0),
                    ft_table_get_int(t, i, 1), ft_table_get_double(t, i, 2),
                    ft_table_get_double(t, i, 3), ft_table_get_double(t, i, 4));
        fclose(f);
        theirs[r] = now_ms() - t0;
    }
    qsort(ours, reps, sizeof ours[0], cmp_double);
    qsort(theirs, reps, sizeof theirs[0], cmp_double);
    qsort(fmt_only, reps, sizeof fmt_only[0], cmp_double);
    close(devnull);
    printf("20000 x 5 table in %s\n", where);
    printf("  ft_table_write_csv (with fsync + rename): min %.2f ms, median %.2f ms, max %.2f ms\n",
           ours[0], ours[reps / 2], ours[reps - 1]);
    printf("  of which formatting (CSV to /dev/null): min %.2f ms, median %.2f ms\n", fmt_only[0],
           fmt_only[reps / 2]);
    printf("  fprintf %%.17g, 1 MiB buffer (no fsync): min %.2f ms, median %.2f ms\n", theirs[0],
           theirs[reps / 2]);
    ft_table_destroy(t);
    tu_rmtree(dir);
    return ours[reps / 2] < 15.0 ? 0 : 1;
}
