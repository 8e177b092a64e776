/* The crosscheck of two rails inside (not installed; crosscheck.h, ft_track_crosscheck_run):
 *   track_crosscheck.c  the run: the finite track, per family static, (a), (d), then (c)
 *   track_impulse.c     (c) the impulse through N cells against the family's Bloch wave and
 *                       the exact transfer receptances
 *   track_check_moving.c (b) the constant pair moving at each speed against the periodic
 *                       two-rail moving load (track_moving.h)
 *   track_xc_tables.c   the table */
#ifndef FT_TRACK_XC_H
#define FT_TRACK_XC_H

#include "crosscheck/crosscheck_internal.h"
#include "floqtrack/track_time_domain.h"

/* (d): frequencies of the receptance scan over 0.6 - 1.6 times the pinned-pinned frequency */
#define TXC_D_SCAN 1000
/* (c): the uniform frequency grid (the two-rail Bloch problem of every frequency is planned
 * afresh with its loss factors, as the one-rail one) */
#define TXC_C_POINTS 200

typedef struct txc_ctx {
    const ft_track_cell *cell;
    const ft_crosscheck_request *req;
    ft_track_crosscheck_result *r;
    size_t cap;
    ft_crosscheck_progress_fn progress;
    void *user;
    size_t done, total;
    double f_min, f_max, f_plan;
    size_t nf;
    double fpp;                 /* pinned-pinned frequency of rail 0's longest span         */
    double xm;                  /* the middle of that span, cell coordinates                 */
    double x0;                  /* start of a cell near the middle of the finite track       */
    double xs[2];               /* a rail-0 seat and the mid-span after it, track coordinates */
    const char *pos_name[2];
    ft_track_td_plan *plan;
    ft_track_td_plan_info info;
} txc_ctx;

ft_track_load_kind ft__txc_load(int family);
/* A row of a family (0 symmetric, 1 antisymmetric); FT_ERR_NOMEM recorded. */
ft_status ft__txc_add_row(txc_ctx *c, int family, const char *check, const char *pos, double f,
                          double fd, double td, double diff);
void ft__txc_step(txc_ctx *c);
/* (c) of a family: its rows into c->r (track_impulse.c). */
ft_status ft__txc_check_impulse(txc_ctx *c, int family);

/* fn(d, s, k) on every spring of the sleepers of dst (a copy of src) with its original in src:
 * the pads, the bed zones, the ballast pitch, the USP, the crack's springs (track_impulse.c). */
void ft__txc_map_springs(ft_track_cell *dst, const ft_track_cell *src,
                         void (*fn)(ft_spring *d, const ft_spring *s, double k), double k);

/* The request of the crosscheck's finite track (the plan of static, (a), (c), (d); (b) builds
 * its own on the viscous cell from it). */
void ft__txc_td_request(const txc_ctx *c, ft_track_td_request *rq);

/* (b) of both families of a symmetric cell: its rows into c->r (track_check_moving.c). */
ft_status ft__txc_check_moving(txc_ctx *c);

#endif
