/* The mesh of the finite track (td_mesh.h; docs/theory-time-domain.md, "The finite track"):
 * frequency range, element size and time step; the support bodies on the track; nodes, degrees
 * of freedom and their ordering; elements. */
#include "timedomain/td_mesh.h"

#include "model/model_internal.h"
#include "util/util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_TIME_STEPS_PER_PERIOD 20   /* auto dt = 1 / (20 f_max)               */
#define ELEMENTS_PER_WAVELENGTH 8    /* default h <= lambda_bending(f_max) / 8  */

/* Wavenumber (1/m) of the lower bending branch at omega, no foundation (the shortest
 * wavelength at that frequency): k^2 = (p + sqrt(p^2 - 4 q)) / 2 with p = a d + b c,
 * q = b d (a c - 1) (docs/theory-bands.md). */
double ft__td_bending_wavenumber(const td_beam *b, double omega)
{
    const double a = b->kGA > 0.0 ? 1.0 / b->kGA : 0.0, bb = 1.0 / b->EI;
    const double c = b->rhoI * omega * omega, d = b->rhoA * omega * omega;
    const double pp = a * d + bb * c, q = bb * d * (a * c - 1.0);
    const double disc = pp * pp - 4.0 * q;
    return sqrt(0.5 * (pp + sqrt(disc > 0.0 ? disc : 0.0)));
}

static size_t nearest_node(const double *nx, size_t n, double x)
{
    const size_t lo = ft__td_bracket(nx, n, x), hi = lo + 1;
    return fabs(nx[hi] - x) < fabs(nx[lo] - x) ? hi : lo;
}

/* The highest frequency of interest (the pinned-pinned frequency, the wheel on the Hertz
 * spring, the rail surface's shortest wavelength at the top speed), the absorbing layers'
 * damping, the largest element h_max and the time step. */
static ft_status time_step(ft_time_domain_plan *p, double *h_max)
{
    const ft_cell *cell = &p->cell;
    const ft_time_domain_request *rq = &p->req;
    double f_pp = 1000.0;
    if (!cell->continuous && ft_cell_longest_span(cell) > 0.0)
        f_pp = ft_pinned_pinned_hz(&cell->rail, ft_cell_longest_span(cell), 1);
    p->f_max = rq->f_max_hz > 0.0 ? rq->f_max_hz
                                  : ft__td_auto_f_max(&rq->vehicle, p->g, &rq->speeds,
                                                      ft__td_surface_shortest_wavelength(
                                                          &rq->rail_surface), f_pp);
    char err[256];
    const ft_status st = ft__td_steps(p->f_max, !(rq->f_max_hz > 0.0), 1, &p->beam, rq, p->abs_len,
                                      &p->abs_damp, h_max, &p->dt, err, sizeof err);
    return st == FT_OK ? FT_OK : ft__td_fail(p, st, "%s", err);
}

ft_status ft__td_steps(double f_max, int auto_f, int n_surfaces, const td_beam *b,
                       const ft_time_domain_request *rq, double abs_len, double *abs_damp,
                       double *h_max, double *dt, char *err, size_t errlen)
{
    if (!(f_max <= FT__TD_MAX_F_MAX_HZ)) {
        snprintf(err, errlen, "the highest frequency of interest is %.3g Hz (%s%s): at most %.0e "
                 "Hz; %s", f_max, auto_f ? "from the wheel on its Hertz spring, the pinned-pinned "
                 "frequency and the " : "f_max", !auto_f ? "" : n_surfaces > 1
                 ? "surfaces' wavelengths" : "surface's wavelengths", FT__TD_MAX_F_MAX_HZ,
                 auto_f ? "check vehicle.wheel_mass and the Hertz constant, or set f_max"
                 : "lower f_max");
        return FT_ERR_INVALID;
    }
    if (abs_len > 0.0 && !(*abs_damp > 0.0))
        *abs_damp = 2.0 * b->rhoA * 2.0 * M_PI * 0.75 * f_max;
    const int nlam = rq->elements_per_wavelength ? rq->elements_per_wavelength
                                                 : ELEMENTS_PER_WAVELENGTH;
    const double kmax = ft__td_bending_wavenumber(b, 2.0 * M_PI * f_max);
    *h_max = 2.0 * M_PI / (kmax * (double)nlam);
    const double dt_limit = 1.0 / (MIN_STEPS_PER_PERIOD * f_max);
    if (rq->dt > dt_limit) {
        snprintf(err, errlen, "dt = %g s is too large: the highest frequency of interest %.6g Hz "
                 "needs dt <= %.4g s (%d steps per period; auto uses %d)", rq->dt, f_max, dt_limit,
                 MIN_STEPS_PER_PERIOD, N_TIME_STEPS_PER_PERIOD);
        return FT_ERR_INVALID;
    }
    *dt = rq->dt > 0.0 ? rq->dt : 1.0 / (N_TIME_STEPS_PER_PERIOD * f_max);
    return FT_OK;
}

ft_status ft__td_ends(const ft_time_domain_request *rq, double L, double P, double x_first,
                      const td_ends *e, char *err, size_t errlen)
{
    double len = 0.0, damp = 0.0, w0, w1;
    if (!rq->no_absorbing) {
        len = rq->absorbing_length > 0.0 ? rq->absorbing_length : fmin(10.0, 0.15 * L);
        damp = rq->absorbing_damping; /* 0: the default, set once f_max is known */
        if (2.0 * len >= L) {
            snprintf(err, errlen, "absorbing_length %g m: two layers do not fit on the %g m track",
                     len, L);
            return FT_ERR_INVALID;
        }
    }
    const int automatic = !(rq->window_end > rq->window_start);
    if (!automatic) {
        w0 = rq->window_start;
        w1 = rq->window_end;
    } else {
        const double W = 3.0 * P;
        w0 = P * floor((0.5 * L - 0.5 * W) / P) + x_first;
        w1 = w0 + W;
    }
    *e->abs_len = len;
    *e->abs_damp = damp;
    *e->win0 = w0;
    *e->win1 = w1;
    if (e->auto_window)
        *e->auto_window = automatic;
    if (w0 < len + P || w1 > L - len - P) {
        snprintf(err, errlen, "the result window [%g, %g] m must lie at least one period away "
                 "from the absorbing layers (track %g m, layers %g m)", w0, w1, L, len);
        return FT_ERR_INVALID;
    }
    return FT_OK;
}

/* A fractured sleeper's spring: stiffness and viscous damping scaled alike, its loss factor
 * (a ratio) kept. */
static void scale_spring(ft_spring *s, double f)
{
    s->stiffness *= f;
    s->damping *= f;
}

static ft_status apply_defects(ft_time_domain_plan *p, tbody *tb, size_t nb)
{
    const double P = p->cell.period;
    for (size_t d = 0; d < p->req.n_defects; d++) {
        const ft_time_domain_defect *df = &p->defects[d];
        if (!isfinite(df->x))
            return ft__td_fail(p, FT_ERR_INVALID, "defect %zu: x is not finite", d + 1);
        size_t best = (size_t)-1;
        double bd = INFINITY;
        for (size_t i = 0; i < nb; i++)
            if (fabs(tb[i].xc - df->x) < bd) {
                bd = fabs(tb[i].xc - df->x);
                best = i;
            }
        if (best == (size_t)-1 || bd > 0.5 * P)
            return ft__td_fail(p, FT_ERR_INVALID, "defect %zu: no support within half a period of "
                           "x = %g m", d + 1, df->x);
        tbody *b = &tb[best];
        if (b->s->kind == FT_SUPPORT_RIGID)
            return ft__td_fail(p, FT_ERR_INVALID, "defect %zu at x = %g m: the support is rigid",
                           d + 1, df->x);
        switch (df->kind) {
        case FT_TD_DEFECT_MISSING:
            b->missing = 1;
            break;
        case FT_TD_DEFECT_FRACTURED: {
            const double fp = df->pad_factor == 0.0 ? 1.0 : df->pad_factor;
            const double fb = df->ballast_factor == 0.0 ? 1.0 : df->ballast_factor;
            if (!(fp > 0.0) || !(fb > 0.0) || !isfinite(fp) || !isfinite(fb))
                return ft__td_fail(p, FT_ERR_INVALID, "defect %zu (fractured): pad_factor and "
                               "ballast_factor must be > 0 (got %g, %g)", d + 1, fp, fb);
            scale_spring(&b->pad, fp);
            scale_spring(&b->ballast, fb);
            scale_spring(&b->ballast_pitch, fb);
            break;
        }
        case FT_TD_DEFECT_HANGING:
            if (!b->s->has_ballast || !b->s->has_sleeper)
                return ft__td_fail(p, FT_ERR_INVALID, "defect %zu (hanging) at x = %g m: the support "
                               "has no sleeper on ballast", d + 1, df->x);
            if (!(df->settlement > 0.0) || !isfinite(df->settlement))
                return ft__td_fail(p, FT_ERR_INVALID, "defect %zu (hanging): settlement must be > 0 "
                               "(got %g m)", d + 1, df->settlement);
            b->hanging = 1;
            b->settlement = df->settlement;
            break;
        default:
            return ft__td_fail(p, FT_ERR_INVALID, "defect %zu: unknown kind %d", d + 1,
                           (int)df->kind);
        }
    }
    return FT_OK;
}

/* The support bodies of every cell whose fasteners lie on the track, the defects applied. */
static ft_status place_bodies(ft_time_domain_plan *p, td_mesh *m)
{
    const ft_cell *cell = &p->cell;
    const ft_time_domain_request *rq = &p->req;
    const double P = cell->period;
    const double tol = 1e-9 * P;
    p->n_cells = (size_t)ceil(rq->track_length / P - 1e-9);
    if (p->n_cells < 1)
        p->n_cells = 1;
    if (p->n_cells > 2000000)
        return ft__td_fail(p, FT_ERR_INVALID, "track_length %g m: too many cells", rq->track_length);
    p->length = (double)p->n_cells * P;
    const double Lt = p->length;
    if (cell->continuous) {
        if (rq->n_defects)
            return ft__td_fail(p, FT_ERR_INVALID, "defects need discrete supports (the layout is "
                           "continuous)");
        return FT_OK;
    }
    m->tb = calloc(p->n_cells * cell->n_bodies, sizeof *m->tb);
    if (!m->tb)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    for (size_t c = 0; c < p->n_cells; c++)
        for (size_t i = 0; i < cell->n_bodies; i++) {
            const ft_support_body *sb = &cell->bodies[i];
            tbody b;
            memset(&b, 0, sizeof b);
            b.s = &sb->support;
            b.pad = sb->support.pad;
            b.ballast = sb->support.ballast;
            b.ballast_pitch = sb->support.ballast_pitch;
            b.nf = sb->n_fasteners;
            b.xc = (double)c * P + sb->x_centre;
            int inside = 1;
            for (int j = 0; j < b.nf; j++) {
                b.arm[j] = ft__wrap(sb->x[j] - sb->x_centre + P / 2.0, P) - P / 2.0;
                b.X[j] = b.xc + b.arm[j];
                if (b.X[j] < -tol || b.X[j] > Lt + tol)
                    inside = 0;
                b.X[j] = fmin(fmax(b.X[j], 0.0), Lt);
            }
            if (!inside)
                continue;
            b.pitch = (b.nf == 2 && fabs(b.arm[1] - b.arm[0]) > tol
                       && b.s->kind != FT_SUPPORT_RIGID && b.s->has_ballast);
            m->tb[m->nb++] = b;
        }
    return apply_defects(p, m->tb, m->nb);
}

double ft__td_auto_f_max(const ft_time_domain_vehicle *veh, double g,
                         const ft_time_domain_speeds *speeds, double lambda_min, double f_pp)
{
    const double P0 = (veh->wheel_mass + veh->body_mass) * g;
    const double kH = 1.5 * pow(veh->hertz_constant, 2.0 / 3.0) * cbrt(P0);
    const double fH = sqrt(kH / veh->wheel_mass) / (2.0 * M_PI);
    double vmax = 0.0;
    const size_t nsp = ft_time_domain_speed_count(speeds);
    for (size_t i = 0; i < nsp; i++)
        vmax = fmax(vmax, ft_time_domain_speed_m_s(speeds, i));
    const double f_exc = isfinite(lambda_min) ? vmax / lambda_min : 0.0;
    return fmax(fmax(1.5 * f_pp, 3.0 * fH), 1.5 * f_exc);
}

ft_status ft__td_nodes_from_keys(double *key, size_t n, double tol, double end, double h_max,
                                 double **node_x, size_t *n_nodes, double *count)
{
    qsort(key, n, sizeof *key, ft__cmp_double);
    size_t u = 1;
    for (size_t i = 1; i < n; i++)
        if (key[i] - key[u - 1] > tol)
            key[u++] = key[i];
    key[u - 1] = end;
    /* the count in floating point first: nothing is allocated for a mesh beyond the limit */
    double nn_d = 1.0;
    for (size_t i = 0; i + 1 < u; i++)
        nn_d += fmax(1.0, ceil((key[i + 1] - key[i]) / h_max - 1e-9));
    *count = nn_d;
    if (!(nn_d <= FT__TD_MAX_NODES))
        return FT_ERR_INVALID;
    size_t nn = 1;
    for (size_t i = 0; i + 1 < u; i++)
        nn += (size_t)fmax(1.0, ceil((key[i + 1] - key[i]) / h_max - 1e-9));
    double *x = malloc(nn * sizeof *x);
    if (!x)
        return FT_ERR_NOMEM;
    size_t k = 0;
    for (size_t i = 0; i + 1 < u; i++) {
        const double L = key[i + 1] - key[i];
        const size_t ne = (size_t)fmax(1.0, ceil(L / h_max - 1e-9));
        for (size_t s = 0; s < ne; s++)
            x[k++] = key[i] + L * (double)s / (double)ne;
    }
    x[k++] = end;
    *node_x = x;
    *n_nodes = nn;
    return FT_OK;
}

/* The nodes: the track ends, the absorbing layers' inner ends and every fastener, spans
 * subdivided into elements of at most h_max. */
static ft_status make_nodes(ft_time_domain_plan *p, const td_mesh *m, double h_max)
{
    const double tol = 1e-9 * p->cell.period, Lt = p->length;
    size_t nk = 4;
    for (size_t i = 0; i < m->nb; i++)
        nk += (size_t)m->tb[i].nf;
    double *key = malloc(nk * sizeof *key);
    if (!key)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    size_t n = 0;
    key[n++] = 0.0;
    key[n++] = Lt;
    if (p->abs_len > 0.0) {
        key[n++] = p->abs_len;
        key[n++] = Lt - p->abs_len;
    }
    for (size_t i = 0; i < m->nb; i++)
        for (int j = 0; j < m->tb[i].nf; j++)
            key[n++] = m->tb[i].X[j];
    double nn_d = 0.0;
    const ft_status st = ft__td_nodes_from_keys(key, n, tol, Lt, h_max, &p->node_x, &p->n_nodes,
                                                &nn_d);
    free(key);
    if (st == FT_ERR_INVALID)
        return ft__td_fail(p, FT_ERR_INVALID, "the finite track would need %.3g nodes (%.6g m of "
                           "track_length at elements of %.3g m for %.4g Hz): at most %.0e; shorten "
                           "track_length or lower f_max", nn_d, Lt, h_max, p->f_max,
                           FT__TD_MAX_NODES);
    if (st != FT_OK)
        return ft__td_fail(p, st, "out of memory");
    p->n_elem = p->n_nodes - 1;
    p->elem = calloc(p->n_elem, sizeof *p->elem);
    p->shapes = malloc(p->n_elem * sizeof *p->shapes);
    if (!p->elem || !p->shapes)
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    return FT_OK;
}

/* The segmented ordering of the dofs (td_internal.h, td_ordering): the separator is a rail node
 * near the middle of the track that no two-fastener sleeper couples across. */
static int make_ordering(ft_time_domain_plan *p, const tbody *tb, size_t nb, const long *dw,
                         const long *dp)
{
    const size_t nn = p->n_nodes, nd = p->n_dof;
    td_ordering *o = &p->ord;
    o->n = nd;
    o->perm = malloc((nd ? nd : 1) * sizeof *o->perm);
    int *blocked = calloc(nn, sizeof *blocked);
    int *is_sep_dof = calloc(nd ? nd : 1, sizeof *is_sep_dof);
    /* two segments: the triangular sweeps run the two dependency chains side by side (more
     * segments add separator work without adding parallel chains to the kernel) */
    const size_t S = nn >= 32 ? 2 : 1;
    o->seg = malloc((S + 1) * sizeof *o->seg);
    if (!o->perm || !blocked || !is_sep_dof || !o->seg) {
        free(blocked);
        free(is_sep_dof);
        return -1;
    }
    for (size_t i = 0; i < nb; i++)
        if (tb[i].nf == 2 && tb[i].node[0] != tb[i].node[1]) {
            size_t a = tb[i].node[0], b = tb[i].node[1];
            if (a > b) {
                const size_t t = a;
                a = b;
                b = t;
            }
            for (size_t k = a + 1; k <= b; k++)
                blocked[k] = 1;
        }
    size_t sep[2], nsep = 0;
    for (size_t s = 1; s < S; s++) {
        const size_t t = s * nn / S;
        size_t c = (size_t)-1;
        for (size_t d = 0; d < nn / (2 * S) && c == (size_t)-1; d++) {
            if (t + d < nn - 1 && !blocked[t + d])
                c = t + d;
            else if (t > d && t - d > 0 && !blocked[t - d])
                c = t - d;
        }
        if (c != (size_t)-1 && (nsep == 0 || c > sep[nsep - 1] + 1))
            sep[nsep++] = c;
    }
    for (size_t k = 0; k < nsep; k++) {
        if (dw[sep[k]] >= 0)
            is_sep_dof[dw[sep[k]]] = 1;
        is_sep_dof[dp[sep[k]]] = 1;
    }
    /* segments: the dofs between consecutive separators, in natural order */
    size_t m = 0, s = 0;
    o->seg[0] = 0;
    size_t next_sep = 0;
    for (size_t d = 0; d < nd; d++) {
        if (is_sep_dof[d]) {
            /* the first dof of a separator closes the current segment */
            if (next_sep < nsep && (long)d == (dw[sep[next_sep]] >= 0 ? dw[sep[next_sep]]
                                                                       : dp[sep[next_sep]])) {
                o->seg[++s] = m;
                next_sep++;
            }
            continue;
        }
        o->perm[m++] = (int)d;
    }
    o->n_seg = s + 1;
    o->seg[o->n_seg] = m;
    for (size_t d = 0; d < nd; d++)
        if (is_sep_dof[d])
            o->perm[m++] = (int)d;
    free(blocked);
    free(is_sep_dof);
    return 0;
}

/* ft__sort_stable's order of body indices: by the last node. */
static int last_node_before(const void *a, const void *b, void *ctx)
{
    const size_t *last = ctx;
    return last[*(const size_t *)a] < last[*(const size_t *)b];
}

/* The degrees of freedom along the track: per node w (unless on a rigid support) and psi, the
 * sleeper heave and pitch of a body after its last node; then the segmented ordering. */
static ft_status number_dofs(ft_time_domain_plan *p, td_mesh *m)
{
    const size_t nn = p->n_nodes, nb = m->nb;
    tbody *tb = m->tb;
    int *rigid = calloc(nn, sizeof *rigid);
    m->dw = malloc(2 * nn * sizeof *m->dw);
    m->dz = malloc(2 * (nb ? nb : 1) * sizeof *m->dz);
    size_t *last = malloc(2 * (nb ? nb : 1) * sizeof *last);
    ft_status st = FT_OK;
    if (!rigid || !m->dw || !m->dz || !last) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    m->dp = m->dw + nn;
    m->dth = m->dz + (nb ? nb : 1);
    size_t *order = last + (nb ? nb : 1);
    long *dw = m->dw, *dp = m->dp, *dz = m->dz, *dth = m->dth;
    for (size_t i = 0; i < nb; i++) {
        last[i] = 0;
        for (int j = 0; j < tb[i].nf; j++) {
            tb[i].node[j] = nearest_node(p->node_x, nn, tb[i].X[j]);
            if (tb[i].node[j] > last[i])
                last[i] = tb[i].node[j];
            if (tb[i].s->kind == FT_SUPPORT_RIGID)
                rigid[tb[i].node[j]] = 1;
        }
        order[i] = i;
        dz[i] = dth[i] = -1;
    }
    /* bodies by their last node (nearly sorted already) */
    ft__sort_stable(order, nb, sizeof *order, last_node_before, last);
    size_t nd = 0, ob = 0;
    p->n_supports = 0;
    for (size_t i = 0; i < nn; i++) {
        dw[i] = rigid[i] ? -1 : (long)nd++;
        dp[i] = (long)nd++;
        while (ob < nb && last[order[ob]] == i) {
            tbody *b = &tb[order[ob]];
            if (!b->missing && b->s->kind != FT_SUPPORT_RIGID && b->s->has_ballast) {
                dz[order[ob]] = (long)nd++;
                if (b->pitch)
                    dth[order[ob]] = (long)nd++;
            }
            ob++;
        }
    }
    p->n_dof = nd;
    for (size_t i = 0; i < nb; i++)
        if (!tb[i].missing)
            p->n_supports++;
    if (make_ordering(p, tb, nb, dw, dp) != 0)
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
out:
    free(rigid);
    free(last);
    return st;
}

/* The elements between consecutive nodes and their shapes (one per distinct length). */
static void make_elements(ft_time_domain_plan *p, const td_mesh *m)
{
    p->n_shapes = 0;
    p->element_max = 0.0;
    for (size_t e = 0; e < p->n_elem; e++) {
        const double L = p->node_x[e + 1] - p->node_x[e];
        size_t s = 0;
        while (s < p->n_shapes && fabs(p->shapes[s].L - L) > 1e-12 * L)
            s++;
        if (s == p->n_shapes)
            ft__td_shape_init(&p->shapes[p->n_shapes++], &p->beam, L);
        td_elem *el = &p->elem[e];
        el->x0 = p->node_x[e];
        el->shape = s;
        el->dof[0] = m->dw[e];
        el->dof[1] = m->dp[e];
        el->dof[2] = m->dw[e + 1];
        el->dof[3] = m->dp[e + 1];
        p->element_max = fmax(p->element_max, L);
    }
}

ft_status ft__td_mesh_build(ft_time_domain_plan *p, td_mesh *m)
{
    memset(m, 0, sizeof *m);
    double h_max = 0.0;
    ft_status st = time_step(p, &h_max);
    if (st == FT_OK)
        st = place_bodies(p, m);
    if (st == FT_OK)
        st = make_nodes(p, m, h_max);
    if (st == FT_OK)
        st = number_dofs(p, m);
    if (st == FT_OK)
        make_elements(p, m);
    return st;
}

void ft__td_mesh_free(td_mesh *m)
{
    free(m->tb);
    free(m->dw); /* and dp */
    free(m->dz); /* and dth */
    memset(m, 0, sizeof *m);
}

/* What a plan of the request on cell holds (bytes: its matrices and static factor, about
 * TD_BYTES_PER_DOF a dof, measured on the band-stored factor of the segmented ordering) and
 * what one run at each speed of the request costs (work: the plan's assembly and factor, then
 * TD_OPS_PER_DOF_STEP a dof and time step, measured), from
 * time_step's f_max, element size and dt and make_nodes' count (bounded above: a gap of length
 * L has at most 1 + L / h elements), before anything is allocated. FT_ERR_INVALID with the
 * plan's message (in the thread's channel) for what the plan would refuse there. */
#define TD_BYTES_PER_DOF 800.0
/* of which a run's own state (newmark.c, ft__td_run_init: its damping values, factor, vectors
 * and cached columns), held once per thread of a sweep of speeds: measured */
#define TD_RUN_BYTES_PER_DOF 400.0
#define TD_OPS_PER_DOF_STEP 24.0
#define TD_OPS_PER_DOF_PLAN 2000.0
ft_status ft__td_estimate(const ft_cell *cell, const ft_time_domain_request *rq,
                          ft__estimate *e)
{
    memset(e, 0, sizeof *e);
    ft_time_domain_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    p->cell = *cell; /* shallow: read only, never freed here */
    p->req = *rq;
    ft__td_beam_of(&cell->rail, &p->beam);
    p->g = rq->gravity > 0.0 ? rq->gravity : 9.81;
    double h_max = 0.0;
    ft_status st = time_step(p, &h_max);
    /* the start rule of the plan (start.c): which speeds start damped with the shorter run-in;
     * before the track length, which depends on the run-in, as in plan_create */
    if (st == FT_OK)
        ft__td_start_mode(p, cell, rq);
    double length = rq->track_length;
    if (st == FT_OK && length == 0.0) /* chosen from the decay, as the plan will */
        st = ft__td_auto_track_length(p, cell, rq, &length);
    if (st == FT_OK) {
        const double P = cell->period;
        const double n_cells = fmax(1.0, ceil(length / P - 1e-9));
        double nf = 0.0;
        for (size_t i = 0; i < cell->n_bodies; i++)
            nf += (double)cell->bodies[i].n_fasteners;
        const double Lt = n_cells * P, keys = 4.0 + n_cells * nf;
        e->nodes = 1.0 + keys + Lt / h_max;
        /* w and psi a node, heave and pitch a support body */
        const double dofs = 2.0 * e->nodes + 2.0 * n_cells * (double)cell->n_bodies;
        e->bytes = TD_BYTES_PER_DOF * dofs;
        /* a run on a track of its own (moving.c) holds that plan too: at most the plan's size */
        e->run_bytes = (TD_RUN_BYTES_PER_DOF + (rq->track_length == 0.0 ? TD_BYTES_PER_DOF : 0.0))
                       * dofs;
        double steps = 0.0, dof_steps = 0.0;
        const double win = rq->window_end > rq->window_start ? rq->window_end - rq->window_start
                                                             : 3.0 * P;
        const size_t nsp = ft_time_domain_speed_count(&rq->speeds);
        const double x_first = cell->continuous || !cell->n_bodies ? 0.0 : cell->bodies[0].x[0];
        for (size_t i = 0; i < nsp; i++) {
            const double V = ft_time_domain_speed_m_s(&rq->speeds, i);
            /* the run's own run-in (ft__td_run_in: damped and short, or undamped) and window
             * (three periods, or the requested one) */
            const double run_in = ft__td_run_in(p, rq, V);
            const double s = V > 0.0 ? (win + run_in) / (V * p->dt) : 0.1 / p->dt;
            /* the dofs of the speed's own track, in proportion to its length */
            const double L_own = rq->track_length == 0.0 ? fmin(Lt, ft__td_auto_length(p, rq, V))
                                                         : Lt;
            steps += s;
            /* the run-in on a short track (prerun.c), where the plan will use one: its steps
             * on that track's dofs */
            double shift = 0.0, L_short = 0.0; /* the own track only, unless set below */
            size_t s_short = 0;
            /* the rule of the run (prerun.c): a plan from the decay (no track_length), a
             * sweep's run (no peak ballast forces: the settling run is the caller's, run/
             * estimate.c) */
            if (ft__td_prerun_applies(cell, rq, rq->track_length == 0.0, 0, V)) {
                const double w0 = P * floor((0.5 * L_own - 1.5 * P) / P) + x_first;
                const double t_sched = ft__td_start_damped(p, rq, V) ? TD_START_END * run_in / V
                                                                     : 0.0;
                (void)ft__td_prerun_geometry(P, w0 - run_in, run_in, V, p->dt, t_sched, L_own,
                                             &shift, &L_short, &s_short);
            }
            e->run_in_track_steps += (double)s_short;
            dof_steps += (s - (double)s_short) * dofs * (L_own / Lt)
                         + (double)s_short * dofs * (L_short / Lt);
        }
        e->work = TD_OPS_PER_DOF_STEP * dof_steps + TD_OPS_PER_DOF_PLAN * dofs;
        e->steps = steps;
    }
    free(p->decay_db);
    free(p);
    return st;
}
