/* The Bloch waves of a two-rail cell: two family lines for a symmetric cell, one two-rail
 * line otherwise (docs/theory-two-rail.md, "The symmetry split"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "track/track_internal.h"
#include "track/track_plan.h"
#include "util/error.h"

int ft__tr_cell_places(const ft_track_cell *cell, ft__tr_types *ts, ft__tr_place **out)
{
    *out = malloc(cell->n_sleepers * sizeof **out);
    if (!*out)
        return -1;
    for (size_t i = 0; i < cell->n_sleepers; i++) {
        const size_t t = ft__tr_types_add(ts, &cell->sleepers[i]);
        if (t == (size_t)-1)
            return -1;
        (*out)[i].type = t;
        (*out)[i].x_seat[0] = cell->sleepers[i].x_seat[0];
        (*out)[i].x_seat[1] = cell->sleepers[i].x_seat[1];
    }
    return 0;
}

int ft__tr_lines_init(ft__tr_line *lines, int split, const ft_track_cell *cell, double x_cut,
                  const ft__tr_place *pl, size_t n_pl, int wrap, const ft__tr_types *ts,
                  const double *extra, size_t n_extra, double f_max_hz, char *err, size_t errlen)
{
    const int n = split ? 2 : 1;
    for (int i = 0; i < n; i++)
        if (ft__tr_line_init(&lines[i], &cell->rail, split ? 1 : 2, split ? (i == 0 ? 1.0 : -1.0) : 0.0,
                         cell->period, x_cut, pl, n_pl, wrap, ts, extra, n_extra, f_max_hz) != 0) {
            snprintf(err, errlen, "%s", lines[i].errmsg);
            return lines[i].nomem ? -2 : -1;
        }
    return 0;
}

ft_status ft__tr_publish(ft_status st, const char *msg, char *err, size_t errlen)
{
    if (st == FT_OK)
        return st;
    ft__publish(st, msg);
    if (err && errlen)
        snprintf(err, errlen, "%s", ft_errmsg());
    return st;
}

static ft_status floquet_create(ft_track_floquet **out, const ft_track_cell *cell,
                                const ft_track_floquet_options *opts, char *err, size_t errlen)
{
    *out = NULL;
    ft_status st = ft_track_cell_validate(cell, err, errlen);
    if (st != FT_OK)
        return st;
    if (opts && !(opts->f_max_hz >= 0.0 && opts->f_max_hz <= 1e9)) {
        snprintf(err, errlen, "f_max_hz must be in [0, 1e9] Hz (0: 10 kHz; got %g)",
                 opts->f_max_hz);
        return FT_ERR_INVALID;
    }
    ft_track_floquet *fq = calloc(1, sizeof *fq);
    ft__tr_place *pl = NULL;
    if (!fq || ft_track_cell_copy(&fq->cell, cell) != FT_OK) {
        free(fq);
        return FT_ERR_NOMEM;
    }
    const double f_max = (opts && opts->f_max_hz > 0.0) ? opts->f_max_hz : 1e4;
    fq->types.f_max_hz = f_max;
    fq->split = !(opts && opts->no_split) && ft_track_cell_symmetric(cell);
    fq->n_lines = fq->split ? 2 : 1;
    double x_cut, gap;
    int rc = 0;
    if (ft__tr_cell_places(&fq->cell, &fq->types, &pl) != 0) {
        st = FT_ERR_NOMEM;
    } else if ((rc = ft__tr_choose_cut(pl, cell->n_sleepers, &fq->types, cell->period, NULL, 0,
                                   &x_cut, &gap)) != 0) {
        snprintf(err, errlen, "%s", rc == -2 ? "out of memory"
                                             : "no rail section free of sleepers to cut the cell at");
        st = rc == -2 ? FT_ERR_NOMEM : FT_ERR_INVALID;
    } else if ((rc = ft__tr_lines_init(fq->line, fq->split, &fq->cell, x_cut, pl, cell->n_sleepers,
                                   1, &fq->types, NULL, 0, f_max, err, errlen)) != 0) {
        st = rc == -2 ? FT_ERR_NOMEM : FT_ERR_INVALID;
    } else {
        /* a second cut, 0.29 of the free gap away (the poles of the two condensed cells
         * interlace), for the frequencies where the first is close to a pole */
        char alt_err[200];
        fq->have_alt = ft__tr_lines_init(fq->alt, fq->split, &fq->cell, x_cut + 0.29 * gap, pl,
                                     cell->n_sleepers, 1, &fq->types, NULL, 0, f_max, alt_err,
                                     sizeof alt_err) == 0;
    }
    free(pl);
    if (st != FT_OK) {
        ft_track_floquet_destroy(fq);
        return st;
    }
    *out = fq;
    return FT_OK;
}

ft_status ft_track_floquet_create(ft_track_floquet **out, const ft_track_cell *cell,
                                  const ft_track_floquet_options *opts, char *err, size_t errlen)
{
    char msg[512] = "";
    return ft__tr_publish(floquet_create(out, cell, opts, msg, sizeof msg), msg, err, errlen);
}

int ft_track_floquet_split(const ft_track_floquet *fq) { return fq->split; }

const char *ft_track_floquet_errmsg(const ft_track_floquet *fq)
{
    return fq ? fq->errmsg : "out of memory";
}

void ft_track_floquet_destroy(ft_track_floquet *fq)
{
    if (!fq)
        return;
    for (int i = 0; i < 2; i++) {
        ft__tr_line_clear(&fq->line[i]);
        ft__tr_line_clear(&fq->alt[i]);
    }
    ft__tr_types_clear(&fq->types);
    ft_track_cell_free(&fq->cell);
    free(fq);
}

int ft__tr_types_eval_msg(ft__tr_types *ts, double omega, int undamped, char *err, size_t errlen)
{
    size_t bad;
    if (ft__tr_types_eval(ts, omega, undamped, &bad) != 0) {
        snprintf(err, errlen, "a sleeper held at its fasteners is at a natural frequency (%s "
                 "sleeper)", ft_sleeper_model_name(ts->t[bad].sl.body.model));
        return -1;
    }
    return 0;
}

/* Condense a line, near a pole the other cut; the waves of the better one. */
int ft__tr_line_waves(ft__tr_line *ln, ft__tr_line *alt, const ft__tr_types *ts, double omega, int undamped,
                  int with_vectors, ft__tr_waves *w, ft__tr_line **used, char *err, size_t errlen)
{
    int rc = ft__tr_line_condense(ln, ts, omega, undamped);
    ft__tr_line *best = ln;
    if (alt && alt->n_nodes && (rc != 0 || ln->cond < 1e-3)) {
        const int ra = ft__tr_line_condense(alt, ts, omega, undamped);
        if (ra == 0 && (rc != 0 || alt->cond > ln->cond)) {
            best = alt;
            rc = 0;
        }
    }
    if (rc == 0)
        rc = ft__tr_bloch(best, omega, undamped, with_vectors, w);
    if (rc != 0)
        snprintf(err, errlen, "%s", best->errmsg);
    if (used)
        *used = best;
    return rc;
}

ft_status ft_track_floquet_solve(ft_track_floquet *fq, double omega, int undamped,
                                 ft_track_wave *waves)
{
    if (!(omega > 0.0) || !isfinite(omega)) {
        snprintf(fq->errmsg, sizeof fq->errmsg, "frequency must be > 0");
        return FT_ERR_INVALID;
    }
    if (ft__tr_types_eval_msg(&fq->types, omega, undamped, fq->errmsg, sizeof fq->errmsg) != 0)
        return FT_ERR_NUMERIC;
    int k = 0;
    for (int i = 0; i < fq->n_lines; i++) {
        ft__tr_waves w;
        if (ft__tr_line_waves(&fq->line[i], fq->have_alt ? &fq->alt[i] : NULL, &fq->types, omega,
                          undamped, 0, &w, NULL, fq->errmsg, sizeof fq->errmsg) != 0)
            return FT_ERR_NUMERIC;
        for (int j = 0; j < w.m; j++, k++) {
            waves[k].mu = ft__tr_mu(w.lam[j], w.propagating[j]);
            waves[k].z = w.z[j];
            waves[k].propagating = w.propagating[j];
            waves[k].family = fq->split ? (i == 0 ? FT_FAMILY_SYMMETRIC : FT_FAMILY_ANTISYMMETRIC)
                                        : FT_FAMILY_MIXED;
        }
    }
    return FT_OK;
}
