/* The finite two-rail track (docs/theory-two-rail-time-domain.md, "The finite track"): the
 * sleepers of every cell placed on it with their defects, their types (super-elements), the
 * family split, a section that no sleeper straddles, the rail nodes, and for each system its
 * degrees of freedom, elements and ordering. */
#include "tracktd/ttd_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "timedomain/td_mesh.h"
#include "track/track_internal.h"
#include "util/util.h"

/* Sleepers with at most this many own dofs keep the band ordering (the rails' chain through
 * them); beams have many more and become segments of their own (see make_ordering). */
#define BAND_OWN_MAX 12

/* The type of a sleeper: an existing one, or a new one built (index, or (size_t)-1 out of
 * memory). */
static size_t type_of(ft_track_td_plan *p, const ft_track_sleeper *t, size_t *cap)
{
    for (size_t i = 0; i < p->n_types; i++)
        if (ft__tr_type_same(&p->types[i].sl, t))
            return i;
    ttd_type *nt = ft__reserve_one(p->types, p->n_types, cap, sizeof *nt, 4);
    if (!nt)
        return (size_t)-1;
    p->types = nt;
    const int nper = p->req.elements_per_wavelength ? p->req.elements_per_wavelength : 8;
    if (ft__ttd_type_build(&p->types[p->n_types], t, p->f_max, nper) != 0) {
        ft__ttd_type_free(&p->types[p->n_types]);
        return (size_t)-1;
    }
    return p->n_types++;
}

/* The fasteners of cell sleeper t of cell c on the track: seat r at the centre plus its arm
 * (the nearest image, as the cell solver wraps it), fastener f at -/+ gap / 2 about it. 1 when
 * they all lie on the track. */
static int fasteners_of(const ft_track_td_plan *p, const ft_track_sleeper *t, size_t c,
                        ttd_place *s)
{
    const double P = p->cell.period, tol = 1e-9 * P;
    s->xc = (double)c * P + t->x_centre;
    int inside = 1;
    for (int r = 0; r < 2; r++) {
        const double arm = ft__wrap(t->x_seat[r] - t->x_centre + 0.5 * P, P) - 0.5 * P;
        for (int f = 0; f < t->n_fasteners; f++) {
            double x = s->xc + arm + (t->n_fasteners == 2 ? (f ? 0.5 : -0.5) * t->fastener_gap : 0.0);
            if (x < -tol || x > p->length + tol)
                inside = 0;
            s->xf[r][f] = fmin(fmax(x, 0.0), p->length);
        }
    }
    return inside;
}

/* Every sleeper of every cell on the track, the defects applied (a missing one is left out). */
static ft_status place_sleepers(ft_track_td_plan *p)
{
    const ft_track_cell *cell = &p->cell;
    const size_t ns = cell->n_sleepers, nd = p->req.n_defects;
    p->place = calloc(p->n_cells * ns, sizeof *p->place);
    int *used = calloc(nd ? nd : 1, sizeof *used);
    size_t cap = 0;
    ft_status st = p->place && used ? FT_OK : ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    for (size_t c = 0; st == FT_OK && c < p->n_cells; c++)
        for (size_t i = 0; st == FT_OK && i < ns; i++) {
            ft_track_sleeper t = cell->sleepers[i];
            const long j = (long)(c * ns + i);
            int missing = 0;
            char msg[200] = "";
            st = ft__tr_apply_defects(&t, j, p->defects, nd, used, &missing, msg, sizeof msg);
            if (st != FT_OK) {
                st = ft__ttd_fail(p, st, "%s", msg);
                break;
            }
            ttd_place *s = &p->place[p->n_place];
            memset(s, 0, sizeof *s);
            if (missing || !fasteners_of(p, &t, c, s))
                continue;
            if (t.body.n_bed == 0) {
                t.body.n_bed = 1;
                t.body.bed[0].from = -0.5 * t.body.length;
                t.body.bed[0].to = 0.5 * t.body.length;
            }
            s->index = j;
            s->type = type_of(p, &t, &cap);
            if (s->type == (size_t)-1)
                st = ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
            else
                p->n_place++;
        }
    for (size_t d = 0; st == FT_OK && d < nd; d++)
        if (!used[d])
            st = ft__ttd_fail(p, FT_ERR_INVALID, "defects[%zu].sleeper: sleeper %ld is not on the "
                              "finite track (sleepers 0 to %zu)", d, p->defects[d].sleeper,
                              p->n_cells * ns - 1);
    if (st == FT_OK && p->n_place == 0)
        st = ft__ttd_fail(p, FT_ERR_INVALID, "time domain: no sleeper on the finite track");
    free(used);
    return st;
}

/* The split into families: every sleeper its own mirror image with both seats at one x. */
static void decide_split(ft_track_td_plan *p)
{
    p->split = !p->req.no_split;
    for (size_t i = 0; p->split && i < p->n_place; i++) {
        const ttd_place *s = &p->place[i];
        const int nf = p->types[s->type].nf;
        for (int f = 0; f < nf; f++)
            if (fabs(s->xf[0][f] - s->xf[1][f]) > 1e-12 * p->cell.period)
                p->split = 0;
        if (!p->types[s->type].symmetric)
            p->split = 0;
    }
    p->n_sys = p->split ? 2 : 1;
    p->n_rails = p->split ? 1 : 2;
}

/* x_sep: in the free gap between the sleepers' occupied ranges (both rails) nearest to the
 * track's middle: the separator of the orderings and a node of every rail. Of the gap the node
 * nearest its middle that the gap's own subdivision into elements of at most h_max has anyway
 * (the one-rail rule), so that the separator adds no node where the gap's ends are nodes of a
 * rail (both rails' fasteners at the same x: the mesh is the one-rail plan's, and a symmetric
 * track's families are the one-rail track exactly); the gap's middle when it is one element. */
static void choose_separator(ft_track_td_plan *p)
{
    double best = INFINITY;
    p->x_sep = 0.5 * p->length;
    double hi_prev = -INFINITY;
    for (size_t i = 0; i < p->n_place; i++) {
        const ttd_place *s = &p->place[i];
        const int nf = p->types[s->type].nf;
        double lo = INFINITY, hi = -INFINITY;
        for (int r = 0; r < 2; r++)
            for (int f = 0; f < nf; f++) {
                lo = fmin(lo, s->xf[r][f]);
                hi = fmax(hi, s->xf[r][f]);
            }
        if (lo > hi_prev && isfinite(hi_prev)) {
            const double gap = lo - hi_prev;
            const double ne = fmax(1.0, ceil(gap / p->h_max - 1e-9));
            const double x = ne >= 2.0 ? hi_prev + gap * floor(0.5 * ne) / ne
                                       : 0.5 * (lo + hi_prev);
            if (fabs(x - 0.5 * p->length) < best) {
                best = fabs(x - 0.5 * p->length);
                p->x_sep = x;
            }
        }
        hi_prev = fmax(hi_prev, hi);
    }
}

/* The nodes of each meshed rail: the ends, the layers' inner ends, the separator, its
 * fasteners; intervals split into elements of at most h_max (the one-rail rule). */
static ft_status rail_nodes(ft_track_td_plan *p)
{
    const double tol = 1e-9 * p->cell.period, L = p->length;
    for (int r = 0; r < p->n_rails; r++) {
        double *key = malloc((5 + 2 * p->n_place) * sizeof *key);
        if (!key)
            return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        size_t n = 0;
        key[n++] = 0.0;
        key[n++] = L;
        key[n++] = p->x_sep;
        if (p->abs_len > 0.0) {
            key[n++] = p->abs_len;
            key[n++] = L - p->abs_len;
        }
        for (size_t i = 0; i < p->n_place; i++)
            for (int f = 0; f < p->types[p->place[i].type].nf; f++)
                key[n++] = p->place[i].xf[r][f];
        double nn_d = 0.0;
        const ft_status st = ft__td_nodes_from_keys(key, n, tol, L, p->h_max, &p->node_x[r],
                                                   &p->n_nodes[r], &nn_d);
        free(key);
        if (st == FT_ERR_INVALID)
            return ft__ttd_fail(p, st, "the finite track would need %.3g nodes a rail (%.6g m of "
                                "track_length at elements of %.3g m for %.4g Hz): at most %.0e; "
                                "shorten track_length or lower f_max", nn_d, L, p->h_max,
                                p->f_max, FT__TD_MAX_NODES);
        if (st != FT_OK)
            return ft__ttd_fail(p, st, "out of memory");
        p->n_elem[r] = p->n_nodes[r] - 1;
    }
    for (size_t i = 0; i < p->n_place; i++)
        for (int r = 0; r < 2; r++)
            for (int f = 0; f < p->types[p->place[i].type].nf; f++) {
                const int mr = r < p->n_rails ? r : 0;
                const double *x = p->node_x[mr];
                const size_t lo = ft__td_bracket(x, p->n_nodes[mr], p->place[i].xf[r][f]);
                p->place[i].node[r][f] = fabs(x[lo + 1] - p->place[i].xf[r][f])
                                                 < fabs(x[lo] - p->place[i].xf[r][f])
                                             ? lo + 1
                                             : lo;
            }
    /* one shape per distinct element length, over the meshed rails */
    size_t ne = 0;
    for (int r = 0; r < p->n_rails; r++)
        ne += p->n_elem[r];
    p->shapes = malloc(ne * sizeof *p->shapes);
    if (!p->shapes)
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    return FT_OK;
}

/* A merged node of a system: rail and node index, in x order (rail 0 first on ties). */
typedef struct mnode {
    int rail;
    size_t node;
} mnode;

static size_t merged_nodes(const ft_track_td_plan *p, mnode *mn)
{
    size_t a = 0, b = 0, k = 0;
    const size_t na = p->n_nodes[0], nb = p->n_rails == 2 ? p->n_nodes[1] : 0;
    while (a < na || b < nb) {
        const int take_b = b < nb && (a >= na || p->node_x[1][b] < p->node_x[0][a]);
        mn[k].rail = take_b;
        mn[k].node = take_b ? b++ : a++;
        k++;
    }
    return k;
}

static int sort_last(const void *x, const void *y)
{
    const size_t *a = x, *b = y;
    const int c = (a[0] > b[0]) - (a[0] < b[0]);
    return c ? c : (a[1] > b[1]) - (a[1] < b[1]);
}

/* Own dofs of a placed sleeper in a system of form f. */
static int own_dofs(const ft_track_td_plan *p, const ttd_place *s, int form)
{
    const ttd_var *v = &p->types[s->type].var[form];
    return v->n - v->nk;
}

/* The ordering of system k: with few own dofs per sleeper (rigid ones), the natural order cut
 * in two segments at the separator's nodes (the one-rail ordering); with many (beams), every
 * sleeper's own dofs a segment of their own (banded: its element chain), the rails' dofs the
 * separator block. Segments couple only through separators, as td_factor needs. */
static ft_status make_ordering(ft_track_td_plan *p, int k, const mnode *mn, size_t nm)
{
    ft_time_domain_plan *sp = p->sys[k];
    td_ordering *o = &sp->ord;
    const size_t nd = sp->n_dof;
    const int form = ft__ttd_form(p, k);
    int own_max = 0;
    for (size_t i = 0; i < p->n_place; i++) {
        const int n = own_dofs(p, &p->place[i], form);
        own_max = n > own_max ? n : own_max;
    }
    const int band = own_max <= BAND_OWN_MAX;
    o->n = nd;
    o->perm = malloc(nd * sizeof *o->perm);
    char *sep = calloc(nd, 1);
    o->seg = malloc(((band ? 2 : p->n_place) + 1) * sizeof *o->seg);
    if (!o->perm || !sep || !o->seg) {
        free(sep);
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    size_t m = 0, ns = 0;
    o->seg[0] = 0;
    if (band) {
        /* two segments (as the one-rail ordering: the triangular sweeps run two chains) */
        for (size_t i = 0; nm >= 32 && i < nm; i++)
            if (fabs(p->node_x[mn[i].rail][mn[i].node] - p->x_sep) <= 1e-9 * p->cell.period) {
                const ttd_rail *rl = &p->rail[k][mn[i].rail];
                sep[rl->dw[mn[i].node]] = sep[rl->dp[mn[i].node]] = 1;
            }
        int seen = 0;
        for (size_t d = 0; d < nd; d++) {
            if (sep[d] && !seen) {
                o->seg[++ns] = m;
                seen = 1;
            }
            if (!sep[d])
                o->perm[m++] = (int)d;
        }
    } else {
        for (size_t d = 0; d < nd; d++)
            sep[d] = 1;
        for (size_t i = 0; i < p->n_place; i++) {
            const int n = own_dofs(p, &p->place[i], form);
            for (int j = 0; j < n; j++) {
                const long d = p->place[i].dof0[k] + j;
                o->perm[m++] = (int)d;
                sep[d] = 0;
            }
            if (n > 0 && i + 1 < p->n_place)
                o->seg[++ns] = m;
        }
    }
    o->n_seg = ns + 1;
    o->seg[o->n_seg] = m;
    for (size_t d = 0; d < nd; d++)
        if (sep[d])
            o->perm[m++] = (int)d;
    free(sep);
    return FT_OK;
}

/* The dofs of system k: along the merged nodes w and psi, each sleeper's own dofs after the
 * last node of its fasteners; the elements of each rail; the ordering. */
static ft_status number_system(ft_track_td_plan *p, int k)
{
    const int form = ft__ttd_form(p, k);
    const size_t nm_max = p->n_nodes[0] + (p->n_rails == 2 ? p->n_nodes[1] : 0);
    mnode *mn = malloc(nm_max * sizeof *mn);
    long *pos = malloc(2 * nm_max * sizeof *pos);
    size_t *last = malloc(2 * p->n_place * sizeof *last);
    if (!mn || !pos || !last) {
        free(mn);
        free(pos);
        free(last);
        return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    const size_t nm = merged_nodes(p, mn);
    /* the merged position of every (rail, node) */
    for (size_t i = 0; i < nm; i++)
        pos[(size_t)mn[i].rail * nm_max + mn[i].node] = (long)i;
    for (size_t i = 0; i < p->n_place; i++) {
        const ttd_place *s = &p->place[i];
        size_t l = 0;
        for (int r = 0; r < p->n_rails; r++)
            for (int f = 0; f < p->types[s->type].nf; f++)
                l = (size_t)fmax((double)l, (double)pos[(size_t)r * nm_max + s->node[r][f]]);
        last[2 * i] = l;
        last[2 * i + 1] = i;
    }
    qsort(last, p->n_place, 2 * sizeof *last, sort_last);
    ft_status st = FT_OK;
    for (int r = 0; r < p->n_rails && st == FT_OK; r++) {
        ttd_rail *rl = &p->rail[k][r];
        rl->dw = malloc(2 * p->n_nodes[r] * sizeof *rl->dw);
        rl->elem = calloc(p->n_elem[r], sizeof *rl->elem);
        if (!rl->dw || !rl->elem)
            st = ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        else
            rl->dp = rl->dw + p->n_nodes[r];
    }
    long nd = 0;
    size_t ob = 0;
    for (size_t i = 0; st == FT_OK && i < nm; i++) {
        ttd_rail *rl = &p->rail[k][mn[i].rail];
        rl->dw[mn[i].node] = nd++;
        rl->dp[mn[i].node] = nd++;
        while (ob < p->n_place && last[2 * ob] == i) {
            ttd_place *s = &p->place[last[2 * ob + 1]];
            s->dof0[k] = nd;
            nd += own_dofs(p, s, form);
            ob++;
        }
    }
    p->sys[k]->n_dof = (size_t)nd;
    for (int r = 0; r < p->n_rails && st == FT_OK; r++)
        for (size_t e = 0; e < p->n_elem[r]; e++) {
            const ttd_rail *rl = &p->rail[k][r];
            td_elem *el = &rl->elem[e];
            el->x0 = p->node_x[r][e];
            el->dof[0] = rl->dw[e];
            el->dof[1] = rl->dp[e];
            el->dof[2] = rl->dw[e + 1];
            el->dof[3] = rl->dp[e + 1];
        }
    if (st == FT_OK)
        st = make_ordering(p, k, mn, nm);
    free(mn);
    free(pos);
    free(last);
    return st;
}

/* The element shapes: one per distinct length over the meshed rails (the systems share them). */
static void make_shapes(ft_track_td_plan *p)
{
    p->n_shapes = 0;
    p->element_max = 0.0;
    for (int r = 0; r < p->n_rails; r++)
        for (size_t e = 0; e < p->n_elem[r]; e++) {
            const double L = p->node_x[r][e + 1] - p->node_x[r][e];
            size_t s = 0;
            while (s < p->n_shapes && fabs(p->shapes[s].L - L) > 1e-12 * L)
                s++;
            if (s == p->n_shapes)
                ft__td_shape_init(&p->shapes[p->n_shapes++], &p->beam, L);
            for (int k = 0; k < p->n_sys; k++)
                p->rail[k][r].elem[e].shape = s;
            p->element_max = fmax(p->element_max, L);
        }
}

long ft__ttd_local_dof(const ft_track_td_plan *p, const ttd_place *s, int k, int i)
{
    const ttd_type *t = &p->types[s->type];
    const ttd_var *v = &t->var[ft__ttd_form(p, k)];
    if (i >= v->nk)
        return s->dof0[k] + (i - v->nk);
    const int r = i / t->nf, f = i % t->nf;
    return p->rail[k][r].dw[s->node[r][f]];
}

ft_status ft__ttd_mesh(ft_track_td_plan *p)
{
    ft_status st = place_sleepers(p);
    if (st != FT_OK)
        return st;
    decide_split(p);
    choose_separator(p);
    st = rail_nodes(p);
    for (int k = 0; st == FT_OK && k < p->n_sys; k++) {
        p->sys[k] = calloc(1, sizeof *p->sys[k]);
        if (!p->sys[k])
            return ft__ttd_fail(p, FT_ERR_NOMEM, "out of memory");
        p->sys[k]->lock_ok = pthread_mutex_init(&p->sys[k]->lock, NULL) == 0;
        st = number_system(p, k);
    }
    if (st == FT_OK)
        make_shapes(p);
    return st;
}
