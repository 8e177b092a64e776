/* The study runner for the two-rail crosscheck (run.h; crosscheck.h, ft_track_crosscheck_run):
 * crosscheck.csv with its family column, the headline figures (the largest difference over the
 * two families, under the one-rail names; crosscheck.b_rel_diff when (b) ran) and the
 * run-record section crosscheck (per family). */
#include <math.h>
#include <string.h>

#include "run/run_internal.h"
#include "util/error.h"
#include "util/parallel.h"

static struct json_object *family_json(const ft_track_crosscheck_result *c, int k)
{
    struct json_object *o = json_object_new_object();
    json_object_object_add(o, "a_largest_amplitude_rel_diff", ft__json_number(c->worst_a[k]));
    json_object_object_add(o, "a_largest_phase_diff_rad", ft__json_number(c->worst_phase_a[k]));
    json_object_object_add(o, "static_rel_diff", ft__json_number(c->worst_static[k]));
    if (c->split)
        json_object_object_add(o, "c_transmission_rel_diff", ft__json_number(c->worst_c[k]));
    json_object_object_add(o, "c_transmission_vs_receptances_rel_diff",
                           ft__json_number(c->worst_c_rec[k]));
    json_object_object_add(o, "d_pinned_pinned_rel_diff", ft__json_number(c->worst_d[k]));
    if (c->moving)
        json_object_object_add(o, "b_moving_load_rel_diff", ft__json_number(c->worst_b[k]));
    return o;
}

static struct json_object *track_xc_json(const ft_track_crosscheck_result *c)
{
    struct json_object *o = json_object_new_object();
    json_object_object_add(o, "rails", json_object_new_int(2));
    json_object_object_add(o, "symmetric", family_json(c, 0));
    json_object_object_add(o, "antisymmetric", family_json(c, 1));
    json_object_object_add(o, "families", json_object_new_string(
                                              c->split ? "split: one family per load pair"
                                                       : "mixed: the cell is not symmetric"));
    json_object_object_add(o, "b_moving_load", json_object_new_string(
                                                   c->moving ? "the periodic two-rail moving "
                                                               "load per family, supports "
                                                               "viscous at 100 Hz"
                                                             : "not run: the track does not "
                                                               "split into its families"));
    json_object_object_add(o, "damping_of_c", json_object_new_string(
                                                  "every loss factor as a viscous damper eta k "
                                                  "/ omega_ref at the pinned-pinned frequency in "
                                                  "both domains"));
    return o;
}

static ft_status track_xc_figures(ft_run *run, const ft_track_crosscheck_result *c)
{
    /* need: 1 a split cell, 2 (b) run */
    const struct { const char *name; const double *v; int need; } f[] = {
        {"crosscheck.a_rel_diff", c->worst_a, 0},
        {"crosscheck.a_phase_rad", c->worst_phase_a, 0},
        {"crosscheck.static_rel_diff", c->worst_static, 0},
        {"crosscheck.b_rel_diff", c->worst_b, 2},
        {"crosscheck.c_rel_diff", c->worst_c, 1},
        {"crosscheck.c_rec_rel_diff", c->worst_c_rec, 0},
        {"crosscheck.d_rel_diff", c->worst_d, 0},
    };
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < sizeof f / sizeof f[0]; i++)
        if (f[i].need == 0 || (f[i].need == 1 && c->split) || (f[i].need == 2 && c->moving))
            st = ft__run_add_figure(run, f[i].name, NULL, fmax(f[i].v[0], f[i].v[1]));
    return st;
}

ft_status ft__run_track_crosscheck(ft_run *run, const ft_track_cell *cell, const ft_study *study,
                                   const ft_run_options *o)
{
    ft_track_crosscheck_result res;
    ft__named_progress pf = {o->progress, o->progress_user, "crosscheck"};
    ft_status st = ft_track_crosscheck_run(cell, &study->crosscheck, &res,
                                           o->progress ? ft__named_progress_forward : NULL, &pf);
    if (st != FT_OK) {
        const ft_status kind = st == FT_ERR_INVALID || st == FT_ERR_NOMEM ? st : FT_ERR_NUMERIC;
        return ft__fail(kind, "%s", ft_errmsg());
    }
    ft_table *t = NULL;
    st = ft_track_crosscheck_table(&res, &t);
    if (st == FT_OK)
        st = ft__run_add_table(run, "crosscheck.csv", t);
    if (st == FT_OK)
        st = track_xc_figures(run, &res);
    if (st == FT_OK)
        json_object_object_add(run->json, "crosscheck", track_xc_json(&res));
    ft_track_crosscheck_result_free(&res);
    return st == FT_OK ? st : ft__fail_status(st);
}
