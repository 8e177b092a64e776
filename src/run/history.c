/* The history files of a time-domain run (run_internal.h; run.c for one rail, run_track_td.c
 * for two): history_<speed>.csv for each of the study's history speeds, streamed row by row
 * through ft_run_options.stream or held as tables the run takes over. One sink for both, so
 * that the files' names, the streams' life cycle and the failure rules are the same. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run/run_internal.h"
#include "util/error.h"

ft_status ft__histories_open(ft__histories *h, const ft_study_time_domain *t, size_t n_cols,
                             const char *const *cols)
{
    h->n_cols = n_cols;
    h->values = malloc(n_cols * sizeof *h->values);
    ft_column_type *types = malloc(n_cols * sizeof *types);
    ft_status st = h->values && types ? FT_OK : ft__fail(FT_ERR_NOMEM, "out of memory");
    for (size_t c = 0; st == FT_OK && c < n_cols; c++)
        types[c] = FT_COL_DOUBLE;
    for (h->n = 0; st == FT_OK && h->n < t->n_history; h->n++) {
        snprintf(h->names[h->n], sizeof h->names[0], "history_%g.csv", t->history[h->n]);
        if (h->stream) {
            h->handle[h->n] = h->stream->open(h->stream->user, h->names[h->n], n_cols, cols);
            if (!h->handle[h->n])
                st = ft__fail(FT_ERR_IO, "time_domain: cannot open the stream of %s",
                              h->names[h->n]);
        } else if (ft_table_create(&h->table[h->n], n_cols, cols, types) != FT_OK) {
            st = ft__fail(FT_ERR_NOMEM, "out of memory");
        }
    }
    free(types);
    return st;
}

int ft__histories_row(ft__histories *h, size_t index)
{
    if (h->stream)
        return h->stream->row(h->handle[index], h->values);
    return ft_table_add_row(h->table[index], h->values, NULL, NULL) == FT_OK ? 0 : -1;
}

ft_status ft__histories_close(ft__histories *h, ft_run *run, int ok)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < h->n; i++) {
        if (h->stream && h->handle[i])
            h->stream->close(h->handle[i], ok);
        if (ok && st == FT_OK)
            st = ft__run_add_table(run, h->names[i], h->table[i]); /* NULL when streamed */
        else
            ft_table_destroy(h->table[i]);
    }
    free(h->values);
    h->values = NULL;
    return st;
}
