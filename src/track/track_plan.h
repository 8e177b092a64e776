/* The plans of the two-rail analyses and the helpers they share (not installed). */
#ifndef FT_TRACK_PLAN_H
#define FT_TRACK_PLAN_H

#include "track/track_internal.h"

struct ft_track_floquet {
    ft_track_cell cell;
    ft__tr_types types;
    int split;                 /* two family lines (symmetric cell) or one two-rail line    */
    int n_lines;
    ft__tr_line line[2];
    ft__tr_line alt[2];            /* the same cut 0.29 of the free gap away (near poles)        */
    int have_alt;
    char errmsg[256];
};

/* The end of a public create of the two-rail track (the one way to fail, status.h): on failure
 * msg (or, empty, the status's text) becomes the thread's message and is copied into err
 * (errlen bytes; err may be NULL). st unchanged. */
ft_status ft__tr_publish(ft_status st, const char *msg, char *err, size_t errlen);

/* The types of a cell's sleepers and their placements (*out malloc'd; -1 out of memory). */
int ft__tr_cell_places(const ft_track_cell *cell, ft__tr_types *ts, ft__tr_place **out);

/* The line(s) of a cell cut at x_cut: two family lines (split) or one two-rail line. */
int ft__tr_lines_init(ft__tr_line *lines, int split, const ft_track_cell *cell, double x_cut,
                  const ft__tr_place *pl, size_t n_pl, int wrap, const ft__tr_types *ts,
                  const double *extra, size_t n_extra, double f_max_hz, char *err, size_t errlen);

/* Evaluate every type at omega; -1 with a message. */
int ft__tr_types_eval_msg(ft__tr_types *ts, double omega, int undamped, char *err, size_t errlen);

/* Condense a line (near a pole: alt, if not NULL and planned) and solve its waves; *used (if
 * not NULL) is the line whose condensation the waves belong to. */
int ft__tr_line_waves(ft__tr_line *ln, ft__tr_line *alt, const ft__tr_types *ts, double omega, int undamped,
                  int with_vectors, ft__tr_waves *w, ft__tr_line **used, char *err, size_t errlen);

#endif
