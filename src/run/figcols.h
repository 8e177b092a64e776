/* The figure columns of cases.csv and comparison.csv (run/summary.c; not installed): the union
 * of the cases' figure names in catalogue order (by rank, then by key within a pattern, e.g.
 * the one-third octave bands by frequency). One rule whether the figures come from the runs in
 * memory (ft_run_summary_tables) or from the case records of a sweep on disk (batch/summary.c). */
#ifndef FT_RUN_FIGCOLS_H
#define FT_RUN_FIGCOLS_H

#include <stddef.h>

typedef struct ft__figcol {
    char name[64];  /* as ft_figure.name */
    size_t rank;    /* the catalogue entry's rank (ft__figure_rank) */
    double key;     /* the order within the entry's pattern */
} ft__figcol;

typedef struct ft__figcols {
    ft__figcol *c;
    size_t n, cap;
} ft__figcols;

/* Add a column unless one of that name is there; nonzero when out of memory. */
int ft__figcols_add(ft__figcols *s, const char *name, size_t rank, double key);
/* The columns in catalogue order. */
void ft__figcols_sort(ft__figcols *s);
/* The index of the column called name, or s->n. */
size_t ft__figcols_find(const ft__figcols *s, const char *name);
void ft__figcols_free(ft__figcols *s);

#endif
