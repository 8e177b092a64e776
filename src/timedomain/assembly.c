/* The matrices of the finite track (td_mesh.h; docs/theory-time-domain.md, "The finite
 * track"): the rail elements (with the absorbing layers' damping and a continuous
 * foundation), the support bodies' pads, sleepers and ballast (or the unilateral springs of a
 * hanging sleeper), gravity; the pattern, the diagonal storage of M and the static factor. */
#include "timedomain/td_mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_sup(const void *a, const void *b)
{
    const double x = ((const td_sup *)a)->x, y = ((const td_sup *)b)->x;
    return (x > y) - (x < y);
}

/* Spring between dof a and dof b (b = -2: ground) with stiffness k, damping cv, loss eta k. */
static int add_spring(td_triplets *t, long a, long b, double k, double cv, double ce)
{
    int e = 0;
    e |= ft__td_triplets_add(t, a, a, k, 0.0, cv, ce);
    if (b != -2) {
        e |= ft__td_triplets_add(t, b, b, k, 0.0, cv, ce);
        e |= ft__td_triplets_add(t, a, b, -k, 0.0, -cv, -ce);
        e |= ft__td_triplets_add(t, b, a, -k, 0.0, -cv, -ce);
    }
    return e;
}

/* The rail elements: stiffness (loss stiffness eta K), consistent mass, the absorbing layers'
 * damping c(x) = c_abs s^2 / L_abs^2 (s the depth into the layer), a continuous foundation;
 * the rail's weight into f_grav. Nonzero when out of memory. */
int ft__td_assemble_rail(ft_time_domain_plan *p, td_triplets *T)
{
    const ft_cell *cell = &p->cell;
    const double L_abs = p->abs_len, c_abs = p->abs_damp, Lt = p->length;
    int terr = 0;
    for (size_t e = 0; e < p->n_elem; e++) {
        const td_elem *el = &p->elem[e];
        const td_shape *sh = &p->shapes[el->shape];
        double Ke[16], Me[16], Ca[16], Kf[16], q[4];
        ft__td_element_matrices(sh, &p->beam, Ke, Me);
        ft__td_element_load(sh, q);
        memset(Ca, 0, sizeof Ca);
        memset(Kf, 0, sizeof Kf);
        if (L_abs > 0.0) {
            /* the layer boundaries are mesh nodes, so an element lies wholly inside or outside
             * a layer */
            const double x0 = el->x0, xm = el->x0 + 0.5 * sh->L, cc = c_abs / (L_abs * L_abs);
            if (xm < L_abs) { /* s = L_abs - x0 - x */
                const double s0 = L_abs - x0;
                ft__td_element_winkler(sh, cc * s0 * s0, -2.0 * cc * s0, cc, Ca);
            } else if (xm > Lt - L_abs) { /* s = x0 + x - (Lt - L_abs) */
                const double s0 = x0 - (Lt - L_abs);
                ft__td_element_winkler(sh, cc * s0 * s0, 2.0 * cc * s0, cc, Ca);
            }
        }
        if (cell->continuous)
            ft__td_element_winkler(sh, 1.0, 0.0, 0.0, Kf);
        const ft_spring *fd = &cell->foundation;
        for (int i = 0; i < 4; i++) {
            if (el->dof[i] >= 0)
                p->f_grav[el->dof[i]] += p->beam.rhoA * p->g * q[i];
            for (int j = 0; j < 4; j++) {
                double kk = Ke[4 * i + j], cv = Ca[4 * i + j], ce = p->eta_rail * Ke[4 * i + j];
                if (cell->continuous) {
                    kk += fd->stiffness * Kf[4 * i + j];
                    cv += fd->damping * Kf[4 * i + j];
                    ce += fd->loss_factor * fd->stiffness * Kf[4 * i + j];
                }
                terr |= ft__td_triplets_add(T, el->dof[i], el->dof[j], kk, Me[4 * i + j], cv, ce);
            }
        }
    }
    return terr;
}

/* The ballast of a hanging sleeper (a defect): one unilateral spring, or two at +-e for a
 * sleeper with pitch (td_internal.h), appended to p->hang. */
static void hanging_springs(ft_time_domain_plan *p, const tbody *b, long z, long th)
{
    const int two = b->pitch;
    const double kb = b->ballast.stiffness;
    const double e = two && kb > 0.0 ? sqrt(b->ballast_pitch.stiffness / kb) : 0.0;
    for (int j = 0; j < (two ? 2 : 1); j++) {
        td_hang *h = &p->hang[p->n_hang++];
        h->dof = z;
        h->dof2 = two ? th : -1;
        h->arm = two ? (j == 0 ? -e : e) : 0.0;
        h->k = two ? 0.5 * kb : kb;
        h->c_visc = (two ? 0.5 : 1.0) * b->ballast.damping;
        h->k_loss = b->ballast.loss_factor * h->k;
        h->settlement = b->settlement;
        h->x = b->xc;
    }
}

/* One support body (not missing) of the mesh: its record sp (where its ballast force is read),
 * its pads, sleeper and ballast. Nonzero when out of memory. */
static int assemble_body(ft_time_domain_plan *p, const td_mesh *m, size_t i, td_sup *sp,
                         td_triplets *T)
{
    const tbody *b = &m->tb[i];
    const ft_support *s = b->s;
    sp->x = b->xc;
    sp->dof = -1;
    sp->hang = -1;
    sp->hang2 = -1;
    sp->mx = -1;
    if (s->kind == FT_SUPPORT_RIGID)
        return 0;
    /* a Maxwell law carries the loss factors in its branches (maxwell.c), not in E */
    const double lawf = s->loss_law == FT_LOSS_MAXWELL ? 0.0 : 1.0;
    if (s->has_ballast && !s->hanging) {
        sp->dof = m->dz[i];
        sp->k = b->ballast.stiffness;
        sp->c_visc = b->ballast.damping;
        sp->k_loss = lawf * b->ballast.loss_factor * b->ballast.stiffness;
        if (b->hanging) {
            sp->hang = (long)p->n_hang; /* the entries hanging_springs adds */
            sp->hang2 = b->pitch ? (long)p->n_hang + 1 : -1;
        }
    }
    int terr = 0;
    const double kp = b->pad.stiffness, cp = b->pad.damping;
    const double ep = lawf * b->pad.loss_factor * kp;
    if (!s->has_ballast) {
        for (int j = 0; j < b->nf; j++) {
            const long dof[3] = {m->dw[b->node[j]], -1, -1};
            const double cf[3] = {1.0, 0.0, 0.0};
            terr |= add_spring(T, dof[0], -2, kp, cp, ep);
            terr |= ft__td_mx_add(p, s, FT_SPRING_PAD, dof, cf, kp);
        }
        return terr;
    }
    const long z = m->dz[i], th = m->dth[i];
    for (int j = 0; j < b->nf; j++) {
        const long w = m->dw[b->node[j]];
        const double a = b->pitch ? b->arm[j] : 0.0;
        /* pad: (1/2) kp (w - z - a theta)^2 */
        const long dofs[3] = {w, z, th};
        const double cf[3] = {1.0, -1.0, -a};
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                if (dofs[r] < 0 || dofs[c] < 0)
                    continue;
                const double f = cf[r] * cf[c];
                terr |= ft__td_triplets_add(T, dofs[r], dofs[c], f * kp, 0.0, f * cp, f * ep);
            }
        terr |= ft__td_mx_add(p, s, FT_SPRING_PAD, dofs, cf, kp);
    }
    const double ms = s->has_sleeper ? s->sleeper_mass : 0.0;
    terr |= ft__td_triplets_add(T, z, z, 0.0, ms, 0.0, 0.0);
    p->f_grav[z] += ms * p->g;
    if (s->hanging) {
        /* a hanging sleeper of the cell (ft_support.hanging): no ballast at all, as in the
         * frequency domain (body_stiffness sets k_b and the pitch stiffness to zero) */
    } else if (b->hanging) {
        hanging_springs(p, b, z, th);
    } else {
        terr |= add_spring(T, z, -2, b->ballast.stiffness, b->ballast.damping,
                           lawf * b->ballast.loss_factor * b->ballast.stiffness);
        const long dof[3] = {z, -1, -1};
        const double cf[3] = {1.0, 0.0, 0.0};
        terr |= ft__td_mx_add(p, s, FT_SPRING_BALLAST, dof, cf, b->ballast.stiffness);
        if (s->loss_law == FT_LOSS_MAXWELL) /* the branches of its ballast force */
            sp->mx = (long)p->n_mx - 1;
    }
    if (b->pitch) {
        const double J = s->has_sleeper ? s->sleeper_pitch_inertia : 0.0;
        terr |= ft__td_triplets_add(T, th, th, 0.0, J, 0.0, 0.0);
        if (!s->hanging && !b->hanging) {
            const long dof[3] = {th, -1, -1};
            const double cf[3] = {1.0, 0.0, 0.0};
            terr |= add_spring(T, th, -2, b->ballast_pitch.stiffness, b->ballast_pitch.damping,
                               lawf * b->ballast_pitch.loss_factor * b->ballast_pitch.stiffness);
            terr |= ft__td_mx_add(p, s, FT_SPRING_BALLAST_PITCH, dof, cf,
                                  b->ballast_pitch.stiffness);
        }
    }
    return terr;
}

/* The support bodies: the hanging-sleeper springs and the support records (sorted by x). */
static int assemble_supports(ft_time_domain_plan *p, const td_mesh *m, td_triplets *T)
{
    size_t nh = 0;
    for (size_t i = 0; i < m->nb; i++)
        if (m->tb[i].hanging && !m->tb[i].missing && !m->tb[i].s->hanging)
            nh += m->tb[i].pitch ? 2 : 1;
    p->hang = calloc(nh ? nh : 1, sizeof *p->hang);
    p->sup = calloc(p->n_supports ? p->n_supports : 1, sizeof *p->sup);
    if (!p->hang || !p->sup)
        return -1;
    int terr = 0;
    size_t ns = 0;
    p->n_mx = 0;
    for (size_t i = 0; i < m->nb; i++)
        if (!m->tb[i].missing)
            terr |= assemble_body(p, m, i, &p->sup[ns++], T);
    qsort(p->sup, ns, sizeof *p->sup, cmp_sup);
    return terr;
}

ft_status ft__td_assemble_finish(ft_time_domain_plan *p, const td_triplets *T)
{
    ft_status st = FT_ERR_NOMEM;
    double *vals[4];
    if (ft__td_pattern_build(&p->pat, p->n_dof, T, vals) != 0)
        goto out;
    p->K = vals[0];
    p->M = vals[1];
    p->Cv = vals[2];
    p->Ce = vals[3];
    if (ft__td_dia_build(&p->dia, &p->pat) != 0
        || !(p->Md = ft__td_dia_values(&p->dia, &p->pat, p->M)))
        goto out;
    st = ft__td_factor_build(&p->Kst, &p->pat, p->K, &p->ord);
out:
    if (st == FT_ERR_NUMERIC)
        ft__td_fail(p, st, "the static stiffness of the finite track is not positive definite (a "
                "part of the track without support?)");
    else if (st != FT_OK)
        ft__td_fail(p, st, "out of memory");
    return st;
}

ft_status ft__td_assemble(ft_time_domain_plan *p, const td_mesh *m)
{
    td_triplets T;
    memset(&T, 0, sizeof T);
    p->f_grav = calloc(p->n_dof, sizeof *p->f_grav);
    ft_status st;
    for (size_t i = 0; i < m->nb; i++)
        if (m->tb[i].hanging && !m->tb[i].missing && m->tb[i].s->loss_law == FT_LOSS_MAXWELL)
            return ft__td_fail(p, FT_ERR_INVALID, "a hanging-sleeper defect on a support with "
                               "loss_law maxwell is not supported (its unilateral ballast has no "
                               "branches); use the constant law");
    /* the supports' Maxwell branches, fitted once for the plan (maxwell.c reads them) */
    st = ft__law_table_build(&p->laws, &p->cell);
    if (st != FT_OK)
        return ft__td_fail(p, st, "%s", ft_errmsg());
    if (!p->f_grav || ft__td_assemble_rail(p, &T) || assemble_supports(p, m, &T))
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    else
        st = ft__td_assemble_finish(p, &T);
    ft__td_triplets_free(&T);
    return st;
}
