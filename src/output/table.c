/* floqtrack — result tables and their CSV form.
 *
 * Cells are stored row-major as a union per cell; text cells own a copy of their string.
 * CSV: a header line of column names, then one line per row, fields separated by ',', lines
 * ended by '\n'. Doubles are written as "%.17g" (via ft__fmt_double17, byte-identical and
 * faster), integers as "%ld", text verbatim unless it contains ',', '"', '\n' or '\r', in
 * which case it is enclosed in double quotes with inner quotes doubled (RFC 4180).
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/table.h"
#include "output/output.h"
#include "util/util.h"
#include "util/error.h"

typedef union ft_cell_value {
    double d;
    long i;
    char *s;
} ft_cell_value;

struct ft_table {
    size_t n_cols;
    char **names;
    ft_column_type *types;
    size_t n_rows;
    size_t cap_rows;
    ft_cell_value *cells; /* n_rows * n_cols, row-major */
};

ft_status ft_table_create(ft_table **table, size_t n_cols, const char *const *names,
                          const ft_column_type *types)
{
    if (!table)
        return ft__fail(FT_ERR_INVALID, "table: no table pointer");
    *table = NULL;
    if (n_cols == 0 || !names || !types || n_cols > SIZE_MAX / sizeof(ft_cell_value))
        return ft__fail(FT_ERR_INVALID, "table: needs 1 or more columns with names and types");
    for (size_t c = 0; c < n_cols; ++c) {
        if (!names[c] || names[c][0] == '\0')
            return ft__fail(FT_ERR_INVALID, "table: column %zu has no name", c + 1);
        if (types[c] != FT_COL_DOUBLE && types[c] != FT_COL_INT && types[c] != FT_COL_TEXT)
            return ft__fail(FT_ERR_INVALID, "table: column %s has an unknown type", names[c]);
        for (size_t j = 0; j < c; ++j)
            if (strcmp(names[j], names[c]) == 0)
                return ft__fail(FT_ERR_INVALID, "table: column %s is named twice", names[c]);
    }
    ft_table *t = calloc(1, sizeof *t);
    if (!t)
        return ft__fail(FT_ERR_NOMEM, "table: out of memory");
    t->names = calloc(n_cols, sizeof *t->names);
    t->types = malloc(n_cols * sizeof *t->types);
    if (!t->names || !t->types) {
        free(t->names);
        free(t->types);
        free(t);
        return ft__fail(FT_ERR_NOMEM, "table: out of memory");
    }
    t->n_cols = n_cols;
    for (size_t c = 0; c < n_cols; ++c) {
        t->types[c] = types[c];
        t->names[c] = ft__strdup(names[c]);
        if (!t->names[c]) {
            ft_table_destroy(t);
            return ft__fail(FT_ERR_NOMEM, "table: out of memory");
        }
    }
    *table = t;
    return FT_OK;
}

ft_status ft__table_reserve(ft_table *table, size_t n_rows)
{
    if (!table)
        return FT_ERR_INVALID;
    if (n_rows <= table->cap_rows)
        return FT_OK;
    const size_t nc = table->n_cols;
    if (n_rows > SIZE_MAX / (nc * sizeof(ft_cell_value)))
        return FT_ERR_NOMEM;
    ft_cell_value *cells = realloc(table->cells, n_rows * nc * sizeof *cells);
    if (!cells)
        return FT_ERR_NOMEM;
    table->cells = cells;
    table->cap_rows = n_rows;
    return FT_OK;
}

ft_status ft_table_add_row(ft_table *table, const double *dvals, const long *ivals,
                           const char *const *svals)
{
    if (!table)
        return FT_ERR_INVALID;
    size_t nc = table->n_cols;
    for (size_t c = 0; c < nc; ++c) {
        switch (table->types[c]) {
        case FT_COL_DOUBLE:
            if (!dvals)
                return FT_ERR_INVALID;
            break;
        case FT_COL_INT:
            if (!ivals)
                return FT_ERR_INVALID;
            break;
        case FT_COL_TEXT:
            if (!svals || !svals[c])
                return FT_ERR_INVALID;
            break;
        }
    }
    if (table->n_rows == table->cap_rows) {
        size_t cap = table->cap_rows ? table->cap_rows * 2 : 64;
        if (cap < table->cap_rows || ft__table_reserve(table, cap) != FT_OK)
            return FT_ERR_NOMEM;
    }
    ft_cell_value *row = table->cells + table->n_rows * nc;
    for (size_t c = 0; c < nc; ++c) {
        switch (table->types[c]) {
        case FT_COL_DOUBLE:
            row[c].d = dvals[c];
            break;
        case FT_COL_INT:
            row[c].i = ivals[c];
            break;
        case FT_COL_TEXT:
            row[c].s = ft__strdup(svals[c]);
            if (!row[c].s) {
                for (size_t j = 0; j < c; ++j)
                    if (table->types[j] == FT_COL_TEXT)
                        free(row[j].s);
                return FT_ERR_NOMEM;
            }
            break;
        }
    }
    table->n_rows++;
    return FT_OK;
}

size_t ft_table_rows(const ft_table *table)
{
    return table ? table->n_rows : 0;
}

size_t ft_table_cols(const ft_table *table)
{
    return table ? table->n_cols : 0;
}

const char *ft_table_column_name(const ft_table *table, size_t col)
{
    if (!table || col >= table->n_cols)
        return NULL;
    return table->names[col];
}

ft_column_type ft_table_column_type(const ft_table *table, size_t col)
{
    if (!table || col >= table->n_cols)
        return FT_COL_DOUBLE;
    return table->types[col];
}

ft_status ft_table_find_column(const ft_table *table, const char *name, size_t *col)
{
    if (!table || !name)
        return FT_ERR_INVALID;
    for (size_t c = 0; c < table->n_cols; ++c) {
        if (strcmp(table->names[c], name) == 0) {
            if (col)
                *col = c;
            return FT_OK;
        }
    }
    return FT_ERR_INVALID;
}

static const ft_cell_value *cell_at(const ft_table *table, size_t row, size_t col,
                                    ft_column_type type)
{
    if (!table || row >= table->n_rows || col >= table->n_cols || table->types[col] != type)
        return NULL;
    return &table->cells[row * table->n_cols + col];
}

double ft_table_get_double(const ft_table *table, size_t row, size_t col)
{
    const ft_cell_value *v = cell_at(table, row, col, FT_COL_DOUBLE);
    return v ? v->d : NAN;
}

long ft_table_get_int(const ft_table *table, size_t row, size_t col)
{
    const ft_cell_value *v = cell_at(table, row, col, FT_COL_INT);
    return v ? v->i : 0;
}

const char *ft_table_get_text(const ft_table *table, size_t row, size_t col)
{
    const ft_cell_value *v = cell_at(table, row, col, FT_COL_TEXT);
    return v ? v->s : NULL;
}

void ft_table_destroy(ft_table *table)
{
    if (!table)
        return;
    if (table->cells) {
        for (size_t c = 0; c < table->n_cols; ++c) {
            if (table->types[c] != FT_COL_TEXT)
                continue;
            for (size_t r = 0; r < table->n_rows; ++r)
                free(table->cells[r * table->n_cols + c].s);
        }
    }
    if (table->names)
        for (size_t c = 0; c < table->n_cols; ++c)
            free(table->names[c]);
    free(table->names);
    free(table->types);
    free(table->cells);
    free(table);
}

/* ---- CSV ------------------------------------------------------------------------------ */

ft_status ft__table_check_finite(const ft_table *table, char *err, size_t errlen)
{
    if (!table) {
        ft__output_seterr(err, errlen, "no table");
        return FT_ERR_INVALID;
    }
    size_t nc = table->n_cols;
    for (size_t r = 0; r < table->n_rows; ++r) {
        const ft_cell_value *row = table->cells + r * nc;
        for (size_t c = 0; c < nc; ++c) {
            if (table->types[c] == FT_COL_DOUBLE && !isfinite(row[c].d)) {
                ft__output_seterr(err, errlen,
                                 "column '%s', row %zu of %zu: value %s is not finite; "
                                 "table not written",
                                 table->names[c], r + 1, table->n_rows,
                                 isnan(row[c].d) ? "nan" : (row[c].d > 0 ? "inf" : "-inf"));
                return FT_ERR_NUMERIC;
            }
        }
    }
    return FT_OK;
}

enum { CSV_BUF_SIZE = 1 << 18 };

typedef struct csv_writer {
    int fd;
    char *buf;
    size_t len;
    int error; /* errno of the first failed write, 0 if none */
} csv_writer;

static void csv_flush(csv_writer *w)
{
    if (w->error == 0 && w->len > 0)
        w->error = ft__output_write_all(w->fd, w->buf, w->len);
    w->len = 0;
}

/* Make room for n more bytes (n <= CSV_BUF_SIZE). */
static char *csv_reserve(csv_writer *w, size_t n)
{
    if (CSV_BUF_SIZE - w->len < n)
        csv_flush(w);
    return w->buf + w->len;
}

static void csv_put(csv_writer *w, const char *s, size_t n)
{
    while (n > 0) {
        size_t room = CSV_BUF_SIZE - w->len;
        if (room == 0) {
            csv_flush(w);
            room = CSV_BUF_SIZE;
        }
        size_t k = n < room ? n : room;
        memcpy(w->buf + w->len, s, k);
        w->len += k;
        s += k;
        n -= k;
    }
}

static void csv_putc(csv_writer *w, char ch)
{
    *csv_reserve(w, 1) = ch;
    w->len++;
}

static void csv_text(csv_writer *w, const char *s)
{
    size_t n = strlen(s);
    if (strpbrk(s, ",\"\n\r") == NULL) {
        csv_put(w, s, n);
        return;
    }
    csv_putc(w, '"');
    const char *p = s;
    const char *q;
    while ((q = strchr(p, '"')) != NULL) {
        csv_put(w, p, (size_t)(q - p) + 1);
        csv_putc(w, '"');
        p = q + 1;
    }
    csv_put(w, p, strlen(p));
    csv_putc(w, '"');
}

ft_status ft__table_emit_csv(int fd, const void *ctx, char *err, size_t errlen)
{
    const ft_table *table = ctx;
    csv_writer w = {fd, malloc(CSV_BUF_SIZE), 0, 0};
    if (!w.buf) {
        ft__output_seterr(err, errlen, "out of memory");
        return FT_ERR_NOMEM;
    }
    size_t nc = table->n_cols;
    for (size_t c = 0; c < nc; ++c) {
        if (c > 0)
            csv_putc(&w, ',');
        csv_text(&w, table->names[c]);
    }
    csv_putc(&w, '\n');
    for (size_t r = 0; r < table->n_rows && w.error == 0; ++r) {
        const ft_cell_value *row = table->cells + r * nc;
        for (size_t c = 0; c < nc; ++c) {
            if (c > 0)
                csv_putc(&w, ',');
            switch (table->types[c]) {
            case FT_COL_DOUBLE: {
                char *p = csv_reserve(&w, FT_FMT_DOUBLE_MAX);
                w.len += ft__fmt_double17(row[c].d, p);
                break;
            }
            case FT_COL_INT: {
                char *p = csv_reserve(&w, 24);
                w.len += ft__fmt_long(row[c].i, p);
                break;
            }
            case FT_COL_TEXT:
                csv_text(&w, row[c].s);
                break;
            }
        }
        csv_putc(&w, '\n');
    }
    csv_flush(&w);
    free(w.buf);
    if (w.error != 0) {
        char msg[128];
        ft__output_seterr(err, errlen, "write failed: %s",
                         strerror_r(w.error, msg, sizeof msg) == 0 ? msg : "unknown error");
        return FT_ERR_IO;
    }
    return FT_OK;
}

ft_status ft_table_write_csv(const ft_table *table, const char *path, char *err, size_t errlen)
{
    if (!table || !path || path[0] == '\0') {
        ft__output_seterr(err, errlen, "ft_table_write_csv: no table or no path");
        return FT_ERR_INVALID;
    }
    char msg[512];
    ft_status st = ft__table_check_finite(table, msg, sizeof msg);
    if (st != FT_OK) {
        ft__output_seterr(err, errlen, "%s: %s", path, msg);
        return st;
    }
    char *tmp = NULL;
    st = ft__output_write_temp(path, ft__table_emit_csv, table, &tmp, err, errlen);
    if (st != FT_OK)
        return st;
    st = ft__output_rename_into_place(tmp, path, err, errlen);
    free(tmp);
    return st;
}

ft_status ft__tables_create(ft_table **t, const ft_table_columns *spec, size_t n)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < n; i++)
        t[i] = NULL;
    for (size_t i = 0; i < n && st == FT_OK; i++)
        st = ft_table_create(&t[i], spec[i].n_cols, spec[i].names, spec[i].types);
    if (st != FT_OK)
        ft__tables_destroy(t, n);
    return st;
}

void ft__tables_destroy(ft_table **t, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        ft_table_destroy(t[i]);
        t[i] = NULL;
    }
}

void ft__output_csv_field(FILE *f, const char *s)
{
    if (strpbrk(s, ",\"\n\r") == NULL) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}
