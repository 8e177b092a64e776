/* floqtrack — result tables: named, unit-suffixed columns, written as CSV atomically.
 *
 * The writer knows nothing of the physics: an analysis fills a table, the output stage writes
 * it. Columns are double, integer or text; numbers are written with 17 significant digits so
 * that a reader gets back the exact double.
 */
#ifndef FLOQTRACK_TABLE_H
#define FLOQTRACK_TABLE_H

#include <stddef.h>

#include "floqtrack/status.h"

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

typedef enum ft_column_type { FT_COL_DOUBLE = 0, FT_COL_INT = 1, FT_COL_TEXT = 2 } ft_column_type;

typedef struct ft_table ft_table;

/* Create a table whose columns are given as "name:type" pairs, e.g. ft_table_create(&t, 3,
 * names, types). */
ft_status ft_table_create(ft_table **table, size_t n_cols, const char *const *names,
                          const ft_column_type *types);
/* Append one row; values[i] is read as double, long or const char * per column type. */
ft_status ft_table_add_row(ft_table *table, const double *dvals, const long *ivals,
                           const char *const *svals);
size_t ft_table_rows(const ft_table *table);
size_t ft_table_cols(const ft_table *table);
const char *ft_table_column_name(const ft_table *table, size_t col);
double ft_table_get_double(const ft_table *table, size_t row, size_t col);
/* Typed access. Out-of-range indices or a column of another type give NaN (get_double), 0
 * (get_int) or NULL (get_text, column_name); column_type gives FT_COL_DOUBLE for a bad col. */
ft_column_type ft_table_column_type(const ft_table *table, size_t col);
long ft_table_get_int(const ft_table *table, size_t row, size_t col);
const char *ft_table_get_text(const ft_table *table, size_t row, size_t col);
/* Index of the column called name: FT_OK and *col, or FT_ERR_INVALID if there is none. */
ft_status ft_table_find_column(const ft_table *table, const char *name, size_t *col);
/* Write the table as CSV to path via a temporary file in the same folder and rename(2).
 * Non-finite doubles are refused (FT_ERR_NUMERIC): numerical trouble is never written out. */
ft_status ft_table_write_csv(const ft_table *table, const char *path, char *err, size_t errlen);
void ft_table_destroy(ft_table *table);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
