/* The pieces the estimates of one rail (estimate.c) and of two rails (estimate_track.c) share:
 * the items, their factors and key paths, the threads, the totals. */
#ifndef FT_RUN_ESTIMATE_INTERNAL_H
#define FT_RUN_ESTIMATE_INTERNAL_H

#include "floqtrack/floqtrack.h"

/* A table cell: a double in its column, and the growth slack of the table's rows. */
#define TABLE_CELL_BYTES 16.0
/* The band edges the bands' bisection is counted for (the shipped studies have 3 to 14 bands
 * below 3 kHz). */
#define BANDS_EDGES 16.0

/* One factor of an estimate: how many times its reference a key makes it. */
typedef struct ft__est_factor {
    const char *key;
    double ratio;
} ft__est_factor;

/* The threads a sweep of n points runs on (ft__parallel_workers, in floating point). */
double ft__est_workers(double n, int n_threads);
/* The factors of a Floquet mesh at f_max: the frequency (its key fkey), the rail, the cell. */
void ft__est_mesh_factors(const ft_cell *cell, double f_max, const char *fkey,
                          ft__est_factor f[3]);
/* A new item of analysis `analysis` (e has room: FT_ESTIMATE_MAX_ITEMS). */
ft_estimate_item *ft__est_add_item(ft_estimate *e, const char *analysis);
/* The keys of the largest factor of the memory (the first n_mem) and of the work (n_work). */
void ft__est_set_keys(ft_estimate_item *it, const ft__est_factor *f, size_t n_mem,
                      size_t n_work);
/* The frequencies of a bands grid (ft_bands_grid's count, in floating point). */
double ft__est_bands_grid_count(const ft_bands_request *r);
/* The periodic moving load's memory and work (estimate.c, estimate_moving). */
void ft__est_moving_cost(double nv, double nfr, double points, double nf, double nw,
                         double eval_extra, double *bytes, double *work);
/* The case's totals and its largest items' keys. */
void ft__est_totals(ft_estimate *e);
/* An analysis whose plan would refuse the request: its message, at its section. */
ft_status ft__est_refused(ft_status st, const char *section);

#endif
