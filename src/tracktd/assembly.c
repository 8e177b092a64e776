/* The matrices of the systems of the finite two-rail track (docs/theory-two-rail-time-
 * domain.md, "The finite track"): each rail's elements, absorbing layers and weight by the
 * one-rail assembly (timedomain/assembly.c, through a view of the rail), every sleeper's
 * super-element in the system's form scattered onto its dofs, then the one-rail pattern,
 * diagonal storage and static factor. */
#include "tracktd/ttd_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "timedomain/td_mesh.h"

/* The views of system k's rails (ttd_internal.h). Gravity pulls only on the in-phase family
 * (a symmetric load) and on a coupled system. */
static void make_views(ft_track_td_plan *p, int k)
{
    const int form = ft__ttd_form(p, k);
    for (int r = 0; r < p->n_rails; r++) {
        ft_time_domain_plan *v = &p->view[k][r];
        memset(v, 0, sizeof *v);
        v->beam = p->beam;
        v->eta_rail = p->eta_rail;
        v->g = form == TTD_ANTI ? 0.0 : p->g;
        v->length = p->length;
        v->n_nodes = p->n_nodes[r];
        v->node_x = p->node_x[r];
        v->n_elem = p->n_elem[r];
        v->elem = p->rail[k][r].elem;
        v->n_shapes = p->n_shapes;
        v->shapes = p->shapes;
        v->element_max = p->element_max;
        v->abs_len = p->abs_len;
        v->abs_damp = p->abs_damp;
        v->f_grav = p->sys[k]->f_grav;
        v->n_dof = p->sys[k]->n_dof;
    }
}

/* Every placed sleeper's super-element (the form of system k) and its weight. Nonzero when out
 * of memory. */
static int add_sleepers(ft_track_td_plan *p, int k, td_triplets *T)
{
    const int form = ft__ttd_form(p, k);
    ft_time_domain_plan *sp = p->sys[k];
    long map[512];
    int err = 0;
    for (size_t i = 0; i < p->n_place && !err; i++) {
        const ttd_place *s = &p->place[i];
        const ttd_var *v = &p->types[s->type].var[form];
        long *d = v->n <= 512 ? map : malloc((size_t)v->n * sizeof *d);
        if (!d)
            return -1;
        for (int a = 0; a < v->n; a++)
            d[a] = ft__ttd_local_dof(p, s, k, a);
        for (int a = 0; a < v->n && !err; a++) {
            sp->f_grav[d[a]] += p->view[k][0].g * v->m[a];
            for (int b = 0; b < v->n && !err; b++) {
                const size_t q = (size_t)a * (size_t)v->n + (size_t)b;
                if (v->K[q] != 0.0 || v->M[q] != 0.0 || v->Cv[q] != 0.0 || v->Ce[q] != 0.0)
                    err = ft__td_triplets_add(T, d[a], d[b], v->K[q], v->M[q], v->Cv[q], v->Ce[q]);
            }
        }
        if (d != map)
            free(d);
    }
    return err;
}

ft_status ft__ttd_assemble(ft_track_td_plan *p)
{
    for (int k = 0; k < p->n_sys; k++) {
        ft_time_domain_plan *sp = p->sys[k];
        sp->f_grav = calloc(sp->n_dof, sizeof *sp->f_grav);
        if (!sp->f_grav)
            return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        make_views(p, k);
        td_triplets T;
        memset(&T, 0, sizeof T);
        int err = 0;
        for (int r = 0; r < p->n_rails && !err; r++)
            err = ft__td_assemble_rail(&p->view[k][r], &T);
        if (!err)
            err = add_sleepers(p, k, &T);
        ft_status st = err ? FT_ERR_NOMEM : ft__td_assemble_finish(sp, &T);
        ft__td_triplets_free(&T);
        if (st != FT_OK)
            return ft__ttd_fail(p, st, "%s", err ? "out of memory" : sp->errmsg);
    }
    return FT_OK;
}
