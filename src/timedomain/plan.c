/* The finite track of the time-domain module: mesh, degrees of freedom, matrices, static
 * factor, and the checks of the request (docs/theory-time-domain.md). */
#include "timedomain/td_internal.h"

#include "model/model_internal.h"
#include "util/util.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_TIME_STEPS_PER_PERIOD 20   /* auto dt = 1 / (20 f_max)               */
#define ELEMENTS_PER_WAVELENGTH 8    /* default h <= lambda_bending(f_max) / 8  */

ft_status ft__td_fail(ft_time_domain_plan *p, ft_status st, const char *fmt, ...)
{
    if (!p)
        return st;
    char buf[sizeof p->errmsg];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (p->lock_ok)
        pthread_mutex_lock(&p->lock);
    memcpy(p->errmsg, buf, sizeof buf);
    if (p->lock_ok)
        pthread_mutex_unlock(&p->lock);
    return st;
}

const char *ft_time_domain_errmsg(const ft_time_domain_plan *p)
{
    return p ? p->errmsg : "out of memory";
}

size_t ft_time_domain_speed_count(const ft_time_domain_speeds *s)
{
    if (!s || !isfinite(s->min) || !isfinite(s->max) || s->min < 0.0 || s->max < s->min)
        return 0;
    if (s->max == s->min)
        return 1;
    if (!(s->step > 0.0) || !isfinite(s->step))
        return 0;
    const double n = floor((s->max - s->min) / s->step + 1e-9);
    if (n > 1e7)
        return 0;
    return (size_t)n + 1;
}

double ft_time_domain_speed_m_s(const ft_time_domain_speeds *s, size_t i)
{
    const double v = s->min + (s->max > s->min ? (double)i * s->step : 0.0);
    return s->unit == FT_TD_SPEED_KM_H ? v / 3.6 : v;
}

size_t ft__td_find_element(const ft_time_domain_plan *p, double x, size_t hint, double *xi)
{
    size_t e = hint < p->n_elem ? hint : 0;
    const double *nx = p->node_x;
    if (x < nx[e] || x > nx[e + 1]) {
        if (x <= nx[0]) {
            e = 0;
        } else if (x >= nx[p->n_nodes - 1]) {
            e = p->n_elem - 1;
        } else if (x > nx[e + 1] && e + 2 < p->n_nodes && x <= nx[e + 2]) {
            e++;
        } else {
            e = ft__td_bracket(nx, p->n_nodes, x);
        }
    }
    const double L = nx[e + 1] - nx[e];
    double t = (x - nx[e]) / L;
    if (t < 0.0)
        t = 0.0;
    if (t > 1.0)
        t = 1.0;
    *xi = t;
    return e;
}

/* Wavenumber (1/m) of the lower bending branch at omega, no foundation (the shortest
 * wavelength at that frequency): k^2 = (p + sqrt(p^2 - 4 q)) / 2 with p = a d + b c,
 * q = b d (a c - 1) (docs/theory-bands.md). */
static double bending_wavenumber(const td_beam *b, double omega)
{
    const double a = b->kGA > 0.0 ? 1.0 / b->kGA : 0.0, bb = 1.0 / b->EI;
    const double c = b->rhoI * omega * omega, d = b->rhoA * omega * omega;
    const double pp = a * d + bb * c, q = bb * d * (a * c - 1.0);
    const double disc = pp * pp - 4.0 * q;
    return sqrt(0.5 * (pp + sqrt(disc > 0.0 ? disc : 0.0)));
}

typedef struct tbody {
    ft_support s;
    int nf;
    double X[2];
    double arm[2];
    double xc;
    int pitch, hanging, missing;
    double settlement;
    size_t node[2];
} tbody;

static int cmp_sup(const void *a, const void *b)
{
    const double x = ((const td_sup *)a)->x, y = ((const td_sup *)b)->x;
    return (x > y) - (x < y);
}

static size_t nearest_node(const double *nx, size_t n, double x)
{
    const size_t lo = ft__td_bracket(nx, n, x), hi = lo + 1;
    return fabs(nx[hi] - x) < fabs(nx[lo] - x) ? hi : lo;
}

static ft_status check_request(ft_time_domain_plan *p, const ft_time_domain_request *r)
{
    const ft_time_domain_vehicle *v = &r->vehicle;
    if (!(v->wheel_mass > 0.0) || !isfinite(v->wheel_mass))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: wheel_mass must be > 0 (got %g kg)",
                       v->wheel_mass);
    if (!(v->body_mass >= 0.0) || !isfinite(v->body_mass))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: body_mass must be >= 0 (got %g kg)",
                       v->body_mass);
    if (v->body_mass > 0.0 && (!(v->primary_stiffness > 0.0) || !isfinite(v->primary_stiffness)))
        return ft__td_fail(p, FT_ERR_INVALID,
                       "vehicle: primary_stiffness must be > 0 to carry a body (got %g N/m)",
                       v->primary_stiffness);
    if (!(v->primary_damping >= 0.0) || !isfinite(v->primary_damping))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: primary_damping must be >= 0 (got %g N s/m)",
                       v->primary_damping);
    if (!(v->hertz_constant > 0.0) || !isfinite(v->hertz_constant))
        return ft__td_fail(p, FT_ERR_INVALID, "vehicle: hertz_constant must be > 0 (got %g N/m^1.5)",
                       v->hertz_constant);
    char err[200];
    if (ft_time_domain_surface_check(&r->rail_surface, err, sizeof err) != FT_OK)
        return ft__td_fail(p, FT_ERR_INVALID, "%s", err);
    if (!(r->track_length > 0.0) || !isfinite(r->track_length))
        return ft__td_fail(p, FT_ERR_INVALID, "track_length must be > 0 (got %g m)", r->track_length);
    if (ft_time_domain_speed_count(&r->speeds) == 0)
        return ft__td_fail(p, FT_ERR_INVALID,
                       "speeds: need 0 <= min <= max and step > 0 when max > min (got %g, %g, %g)",
                       r->speeds.min, r->speeds.max, r->speeds.step);
    const double nonneg[] = {r->dt, r->f_max_hz, r->omega_ref, r->run_in, r->absorbing_length,
                             r->absorbing_damping, r->gravity};
    const char *names[] = {"dt", "f_max_hz", "omega_ref", "run_in", "absorbing_length",
                           "absorbing_damping", "gravity"};
    for (size_t i = 0; i < sizeof nonneg / sizeof *nonneg; i++)
        if (!(nonneg[i] >= 0.0) || !isfinite(nonneg[i]))
            return ft__td_fail(p, FT_ERR_INVALID, "%s must be >= 0 (got %g)", names[i], nonneg[i]);
    if (!isfinite(r->window_start) || !isfinite(r->window_end))
        return ft__td_fail(p, FT_ERR_INVALID, "window_start and window_end must be finite");
    if (r->elements_per_wavelength != 0 && r->elements_per_wavelength < 4)
        return ft__td_fail(p, FT_ERR_INVALID, "elements_per_wavelength must be >= 4 (got %d)",
                       r->elements_per_wavelength);
    if (r->n_defects && !r->defects)
        return ft__td_fail(p, FT_ERR_INVALID, "defects: n_defects > 0 but no array");
    return FT_OK;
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
        if (b->s.kind == FT_SUPPORT_RIGID)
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
            b->s.pad.stiffness *= fp;
            b->s.pad.damping *= fp;
            b->s.ballast.stiffness *= fb;
            b->s.ballast.damping *= fb;
            b->s.ballast_pitch.stiffness *= fb;
            b->s.ballast_pitch.damping *= fb;
            break;
        }
        case FT_TD_DEFECT_HANGING:
            if (!b->s.has_ballast || !b->s.has_sleeper)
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

static ft_status build(ft_time_domain_plan *p)
{
    const ft_cell *cell = &p->cell;
    const ft_time_domain_request *rq = &p->req;
    const double P = cell->period;
    const double tol = 1e-9 * P;

    /* ---- frequencies, element size, time step */
    const ft_time_domain_vehicle *veh = &rq->vehicle;
    const double P0 = (veh->wheel_mass + veh->body_mass) * p->g;
    const double kH = 1.5 * pow(veh->hertz_constant, 2.0 / 3.0) * cbrt(P0);
    const double fH = sqrt(kH / veh->wheel_mass) / (2.0 * M_PI);
    double vmax = 0.0;
    const size_t nsp = ft_time_domain_speed_count(&rq->speeds);
    for (size_t i = 0; i < nsp; i++)
        vmax = fmax(vmax, ft_time_domain_speed_m_s(&rq->speeds, i));
    const double lam = ft__td_surface_shortest_wavelength(&rq->rail_surface);
    const double f_exc = isfinite(lam) ? vmax / lam : 0.0;
    double f_pp = 1000.0;
    if (!cell->continuous) {
        double spans[64];
        const size_t ns = ft_cell_span_lengths(cell, spans, 64);
        if (ns > 0)
            f_pp = ft_pinned_pinned_hz(&cell->rail, spans[ns - 1], 1);
    }
    p->f_max = rq->f_max_hz > 0.0 ? rq->f_max_hz : fmax(fmax(1.5 * f_pp, 3.0 * fH), 1.5 * f_exc);
    if (p->abs_len > 0.0 && !(p->abs_damp > 0.0))
        p->abs_damp = 2.0 * p->beam.rhoA * 2.0 * M_PI * 0.75 * p->f_max;
    const int nlam = rq->elements_per_wavelength ? rq->elements_per_wavelength
                                                 : ELEMENTS_PER_WAVELENGTH;
    const double kmax = bending_wavenumber(&p->beam, 2.0 * M_PI * p->f_max);
    const double h_max = 2.0 * M_PI / (kmax * (double)nlam);
    const double dt_limit = 1.0 / (MIN_STEPS_PER_PERIOD * p->f_max);
    if (rq->dt > 0.0) {
        if (rq->dt > dt_limit)
            return ft__td_fail(p, FT_ERR_INVALID, "dt = %g s is too large: the highest frequency of "
                           "interest %.6g Hz needs dt <= %.4g s (%d steps per period; auto uses "
                           "%d)", rq->dt, p->f_max, dt_limit, MIN_STEPS_PER_PERIOD,
                           N_TIME_STEPS_PER_PERIOD);
        p->dt = rq->dt;
    } else {
        p->dt = 1.0 / (N_TIME_STEPS_PER_PERIOD * p->f_max);
    }

    /* ---- bodies on the track */
    p->n_cells = (size_t)ceil(rq->track_length / P - 1e-9);
    if (p->n_cells < 1)
        p->n_cells = 1;
    if (p->n_cells > 2000000)
        return ft__td_fail(p, FT_ERR_INVALID, "track_length %g m: too many cells", rq->track_length);
    p->length = (double)p->n_cells * P;
    const double Lt = p->length;
    size_t nb = 0;
    tbody *tb = NULL;
    if (!cell->continuous) {
        tb = calloc(p->n_cells * cell->n_bodies, sizeof *tb);
        if (!tb)
            return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        for (size_t c = 0; c < p->n_cells; c++)
            for (size_t i = 0; i < cell->n_bodies; i++) {
                const ft_support_body *sb = &cell->bodies[i];
                tbody b;
                memset(&b, 0, sizeof b);
                b.s = sb->support;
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
                           && b.s.kind != FT_SUPPORT_RIGID && b.s.has_ballast);
                tb[nb++] = b;
            }
        ft_status st = apply_defects(p, tb, nb);
        if (st != FT_OK) {
            free(tb);
            return st;
        }
    } else if (rq->n_defects) {
        return ft__td_fail(p, FT_ERR_INVALID, "defects need discrete supports (the layout is "
                       "continuous)");
    }

    /* ---- nodes */
    size_t nk = 4;
    for (size_t i = 0; i < nb; i++)
        nk += (size_t)tb[i].nf;
    double *key = malloc(nk * sizeof *key);
    if (!key) {
        free(tb);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    size_t m = 0;
    key[m++] = 0.0;
    key[m++] = Lt;
    if (p->abs_len > 0.0) {
        key[m++] = p->abs_len;
        key[m++] = Lt - p->abs_len;
    }
    for (size_t i = 0; i < nb; i++)
        for (int j = 0; j < tb[i].nf; j++)
            key[m++] = tb[i].X[j];
    qsort(key, m, sizeof *key, ft__cmp_double);
    size_t u = 1;
    for (size_t i = 1; i < m; i++)
        if (key[i] - key[u - 1] > tol)
            key[u++] = key[i];
    key[u - 1] = Lt;
    size_t nn = 1;
    for (size_t i = 0; i + 1 < u; i++)
        nn += (size_t)fmax(1.0, ceil((key[i + 1] - key[i]) / h_max - 1e-9));
    p->n_nodes = nn;
    p->n_elem = nn - 1;
    p->node_x = malloc(nn * sizeof *p->node_x);
    p->elem = calloc(p->n_elem, sizeof *p->elem);
    p->shapes = malloc(p->n_elem * sizeof *p->shapes);
    if (!p->node_x || !p->elem || !p->shapes) {
        free(key);
        free(tb);
        return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
    }
    size_t k = 0;
    for (size_t i = 0; i + 1 < u; i++) {
        const double L = key[i + 1] - key[i];
        const size_t ne = (size_t)fmax(1.0, ceil(L / h_max - 1e-9));
        for (size_t s = 0; s < ne; s++)
            p->node_x[k++] = key[i] + L * (double)s / (double)ne;
    }
    p->node_x[k++] = Lt;
    free(key);

    /* ---- degrees of freedom */
    int *rigid = calloc(nn, sizeof *rigid);
    long *dw = malloc(nn * sizeof *dw), *dp = malloc(nn * sizeof *dp);
    long *dz = malloc((nb ? nb : 1) * sizeof *dz), *dth = malloc((nb ? nb : 1) * sizeof *dth);
    size_t *last = malloc((nb ? nb : 1) * sizeof *last);
    size_t *order = malloc((nb ? nb : 1) * sizeof *order);
    td_triplets T;
    memset(&T, 0, sizeof T);
    ft_status st = FT_OK;
    if (!rigid || !dw || !dp || !dz || !dth || !last || !order) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (size_t i = 0; i < nb; i++) {
        last[i] = 0;
        for (int j = 0; j < tb[i].nf; j++) {
            tb[i].node[j] = nearest_node(p->node_x, nn, tb[i].X[j]);
            if (tb[i].node[j] > last[i])
                last[i] = tb[i].node[j];
            if (tb[i].s.kind == FT_SUPPORT_RIGID)
                rigid[tb[i].node[j]] = 1;
        }
        order[i] = i;
        dz[i] = dth[i] = -1;
    }
    /* bodies by their last node (insertion sort: nearly sorted already) */
    for (size_t a = 1; a < nb; a++) {
        const size_t v = order[a];
        size_t b = a;
        while (b > 0 && last[order[b - 1]] > last[v]) {
            order[b] = order[b - 1];
            b--;
        }
        order[b] = v;
    }
    size_t nd = 0, ob = 0;
    p->n_supports = 0;
    for (size_t i = 0; i < nn; i++) {
        dw[i] = rigid[i] ? -1 : (long)nd++;
        dp[i] = (long)nd++;
        while (ob < nb && last[order[ob]] == i) {
            tbody *b = &tb[order[ob]];
            if (!b->missing && b->s.kind != FT_SUPPORT_RIGID && b->s.has_ballast) {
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
    if (make_ordering(p, tb, nb, dw, dp) != 0) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }

    /* ---- elements and their shapes */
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
        el->dof[0] = dw[e];
        el->dof[1] = dp[e];
        el->dof[2] = dw[e + 1];
        el->dof[3] = dp[e + 1];
        p->element_max = fmax(p->element_max, L);
    }

    /* ---- assembly */
    p->f_grav = calloc(nd, sizeof *p->f_grav);
    if (!p->f_grav) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    const double L_abs = p->abs_len, c_abs = p->abs_damp;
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
            /* c(x) = c_abs s^2 / L_abs^2, s the depth into the layer; the layer boundaries
             * are mesh nodes, so an element lies wholly inside or outside a layer */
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
                terr |= ft__td_triplets_add(&T, el->dof[i], el->dof[j], kk, Me[4 * i + j], cv, ce);
            }
        }
    }
    size_t nh = 0;
    for (size_t i = 0; i < nb; i++)
        if (tb[i].hanging && !tb[i].missing && !tb[i].s.hanging)
            nh += tb[i].pitch ? 2 : 1;
    p->hang = calloc(nh ? nh : 1, sizeof *p->hang);
    if (!p->hang) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    p->sup = calloc(p->n_supports ? p->n_supports : 1, sizeof *p->sup);
    if (!p->sup) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    size_t ns = 0;
    for (size_t i = 0; i < nb; i++) {
        const tbody *b = &tb[i];
        const ft_support *s = &b->s;
        if (b->missing)
            continue;
        td_sup *sp = &p->sup[ns++];
        sp->x = b->xc;
        sp->dof = -1;
        sp->hang = -1;
        sp->hang2 = -1;
        if (s->kind == FT_SUPPORT_RIGID)
            continue;
        if (s->has_ballast && !s->hanging) {
            sp->dof = dz[i];
            sp->k = s->ballast.stiffness;
            sp->c_visc = s->ballast.damping;
            sp->k_loss = s->ballast.loss_factor * s->ballast.stiffness;
            if (b->hanging) {
                sp->hang = (long)p->n_hang; /* the entries added below */
                sp->hang2 = b->pitch ? (long)p->n_hang + 1 : -1;
            }
        }
        const double kp = s->pad.stiffness, cp = s->pad.damping;
        const double ep = s->pad.loss_factor * kp;
        if (!s->has_ballast) {
            for (int j = 0; j < b->nf; j++)
                terr |= add_spring(&T, dw[b->node[j]], -2, kp, cp, ep);
            continue;
        }
        const long z = dz[i], th = dth[i];
        for (int j = 0; j < b->nf; j++) {
            const long w = dw[b->node[j]];
            const double a = b->pitch ? b->arm[j] : 0.0;
            /* pad: (1/2) kp (w - z - a theta)^2 */
            const long dofs[3] = {w, z, th};
            const double cf[3] = {1.0, -1.0, -a};
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    if (dofs[r] < 0 || dofs[c] < 0)
                        continue;
                    const double f = cf[r] * cf[c];
                    terr |= ft__td_triplets_add(&T, dofs[r], dofs[c], f * kp, 0.0, f * cp, f * ep);
                }
        }
        const double ms = s->has_sleeper ? s->sleeper_mass : 0.0;
        terr |= ft__td_triplets_add(&T, z, z, 0.0, ms, 0.0, 0.0);
        p->f_grav[z] += ms * p->g;
        if (s->hanging) {
            /* a hanging sleeper of the cell (ft_support.hanging): no ballast at all, as in the
             * frequency domain (body_stiffness sets k_b and the pitch stiffness to zero) */
        } else if (b->hanging) {
            /* one unilateral spring, or two at +-e for a sleeper with pitch (td_internal.h) */
            const int two = b->pitch;
            const double kb = s->ballast.stiffness;
            const double e = two && kb > 0.0 ? sqrt(s->ballast_pitch.stiffness / kb) : 0.0;
            for (int j = 0; j < (two ? 2 : 1); j++) {
                td_hang *h = &p->hang[p->n_hang++];
                h->dof = z;
                h->dof2 = two ? th : -1;
                h->arm = two ? (j == 0 ? -e : e) : 0.0;
                h->k = two ? 0.5 * kb : kb;
                h->c_visc = (two ? 0.5 : 1.0) * s->ballast.damping;
                h->k_loss = s->ballast.loss_factor * h->k;
                h->settlement = b->settlement;
                h->x = b->xc;
            }
        } else {
            terr |= add_spring(&T, z, -2, s->ballast.stiffness, s->ballast.damping,
                               s->ballast.loss_factor * s->ballast.stiffness);
        }
        if (b->pitch) {
            const double J = s->has_sleeper ? s->sleeper_pitch_inertia : 0.0;
            terr |= ft__td_triplets_add(&T, th, th, 0.0, J, 0.0, 0.0);
            if (!s->hanging && !b->hanging)
                terr |= add_spring(&T, th, -2, s->ballast_pitch.stiffness,
                                   s->ballast_pitch.damping,
                                   s->ballast_pitch.loss_factor * s->ballast_pitch.stiffness);
        }
    }
    qsort(p->sup, ns, sizeof *p->sup, cmp_sup);
    if (terr) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    double *vals[4];
    if (ft__td_pattern_build(&p->pat, nd, &T, vals) != 0) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    p->K = vals[0];
    p->M = vals[1];
    p->Cv = vals[2];
    p->Ce = vals[3];
    if (ft__td_dia_build(&p->dia, &p->pat) != 0 || !(p->Md = ft__td_dia_values(&p->dia, &p->pat, p->M))) {
        st = ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        goto out;
    }
    st = ft__td_factor_build(&p->Kst, &p->pat, p->K, &p->ord);
    if (st == FT_ERR_NUMERIC)
        ft__td_fail(p, st, "the static stiffness of the finite track is not positive definite (a "
                "part of the track without support?)");
    else if (st != FT_OK)
        ft__td_fail(p, st, "out of memory");
out:
    ft__td_triplets_free(&T);
    free(rigid);
    free(dw);
    free(dp);
    free(dz);
    free(dth);
    free(last);
    free(order);
    free(tb);
    return st;
}

ft_status ft_time_domain_plan_create(ft_time_domain_plan **out, const ft_cell *cell,
                                     const ft_time_domain_request *rq)
{
    *out = NULL;
    ft_time_domain_plan *p = calloc(1, sizeof *p);
    if (!p)
        return FT_ERR_NOMEM;
    *out = p;
    p->lock_ok = pthread_mutex_init(&p->lock, NULL) == 0;
    if (!cell || !rq)
        return ft__td_fail(p, FT_ERR_INVALID, "time domain: cell and request are required");
    ft_status st = ft_cell_validate(cell, p->errmsg, sizeof p->errmsg);
    if (st != FT_OK)
        return st;
    st = check_request(p, rq);
    if (st != FT_OK)
        return st;
    st = ft_cell_copy(&p->cell, cell);
    if (st != FT_OK)
        return ft__td_fail(p, st, "out of memory");
    p->req = *rq;
    p->req.defects = NULL;
    if (rq->n_defects) {
        p->defects = malloc(rq->n_defects * sizeof *p->defects);
        if (!p->defects)
            return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        memcpy(p->defects, rq->defects, rq->n_defects * sizeof *p->defects);
        p->req.defects = p->defects;
    }
    if (rq->rail_surface.kind == FT_TD_SURFACE_MEASURED) {
        const size_t n = rq->rail_surface.profile_n;
        p->profile = malloc(2 * n * sizeof *p->profile);
        if (!p->profile)
            return ft__td_fail(p, FT_ERR_NOMEM, "out of memory");
        memcpy(p->profile, rq->rail_surface.profile_x, n * sizeof *p->profile);
        memcpy(p->profile + n, rq->rail_surface.profile_z, n * sizeof *p->profile);
        p->req.rail_surface.profile_x = p->profile;
        p->req.rail_surface.profile_z = p->profile + n;
    }
    const ft_rail *r = &cell->rail;
    p->beam.EI = r->E * r->second_moment;
    p->beam.kGA = r->beam == FT_BEAM_TIMOSHENKO ? r->kappa * r->G * r->A : 0.0;
    p->beam.rhoA = r->mass;
    p->beam.rhoI = r->beam == FT_BEAM_EULER_BERNOULLI ? 0.0 : r->mass / r->A * r->second_moment;
    p->eta_rail = r->loss_factor;
    p->g = rq->gravity > 0.0 ? rq->gravity : 9.81;

    /* absorbing layers and window (before the mesh: the layers enter the damping matrix) */
    const double P = cell->period;
    const double Lt = (double)(size_t)ceil(rq->track_length / P - 1e-9) * P;
    if (!rq->no_absorbing) {
        p->abs_len = rq->absorbing_length > 0.0 ? rq->absorbing_length : fmin(10.0, 0.15 * Lt);
        /* 2 rhoA omega_a, omega_a = 2 pi 0.75 f_max (docs: "Ends"; set once f_max is known) */
        p->abs_damp = rq->absorbing_damping;
        if (2.0 * p->abs_len >= Lt)
            return ft__td_fail(p, FT_ERR_INVALID, "absorbing_length %g m: two layers do not fit on "
                           "the %g m track", p->abs_len, Lt);
    }
    if (rq->window_end > rq->window_start) {
        p->win0 = rq->window_start;
        p->win1 = rq->window_end;
    } else {
        double x_first = 0.0;
        if (!cell->continuous)
            x_first = cell->bodies[0].x[0];
        const double W = 3.0 * P;
        p->win0 = P * floor((0.5 * Lt - 0.5 * W) / P) + x_first;
        p->win1 = p->win0 + W;
        p->auto_window = 1;
    }
    const double margin = P;
    if (p->win0 < p->abs_len + margin || p->win1 > Lt - p->abs_len - margin)
        return ft__td_fail(p, FT_ERR_INVALID, "the result window [%g, %g] m must lie at least one "
                       "period away from the absorbing layers (track %g m, layers %g m)",
                       p->win0, p->win1, Lt, p->abs_len);
    st = build(p);
    /* every speed of the request must fit the track before anything runs */
    const size_t nsp = ft_time_domain_speed_count(&rq->speeds);
    for (size_t i = 0; st == FT_OK && i < nsp; i++) {
        double x0;
        st = ft__td_check_speed(p, ft_time_domain_speed_m_s(&rq->speeds, i), &x0);
    }
    return st;
}

void ft_time_domain_plan_info_get(const ft_time_domain_plan *p, ft_time_domain_plan_info *info)
{
    memset(info, 0, sizeof *info);
    if (!p)
        return;
    info->track_length = p->length;
    info->n_cells = p->n_cells;
    info->n_supports = p->n_supports;
    info->n_elements = p->n_elem;
    info->n_dofs = p->n_dof;
    info->element_max = p->element_max;
    info->f_max_hz = p->f_max;
    info->dt_s = p->dt;
    info->absorbing_length = p->abs_len;
    info->window_start = p->win0;
    info->window_end = p->win1;
}

void ft_time_domain_plan_destroy(ft_time_domain_plan *p)
{
    if (!p)
        return;
    ft_cell_free(&p->cell);
    free(p->defects);
    free(p->profile);
    free(p->node_x);
    free(p->elem);
    free(p->shapes);
    free(p->hang);
    free(p->sup);
    ft__td_pattern_free(&p->pat);
    free(p->K);
    free(p->M);
    free(p->Cv);
    free(p->Ce);
    free(p->f_grav);
    ft__td_factor_free(&p->Kst);
    free(p->ord.perm);
    free(p->ord.seg);
    ft__td_dia_free(&p->dia);
    free(p->Md);
    if (p->lock_ok)
        pthread_mutex_destroy(&p->lock);
    free(p);
}

/* ---- ballast settlement (docs/theory-time-domain.md, "Settlement") ------------------------- */

#define HETTLER_S 9.5e-4        /* mm / kN^1.6, seed 001 eq. 3 */
#define HETTLER_C 0.43
#define HANGING_THRESHOLD 1e-6  /* m */

ft_status ft_time_domain_hettler(const double *force_n, size_t n, double n_cycles,
                                 double s_mm_per_kn16, double c, double *settlement_m)
{
    if ((n && (!force_n || !settlement_m)) || !isfinite(n_cycles) || !(n_cycles >= 1.0)
        || !isfinite(s_mm_per_kn16) || !(s_mm_per_kn16 >= 0.0) || !isfinite(c) || !(c >= 0.0))
        return FT_ERR_INVALID;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(force_n[i]))
            return FT_ERR_INVALID;
    const double s = s_mm_per_kn16 > 0.0 ? s_mm_per_kn16 : HETTLER_S;
    const double cc = c > 0.0 ? c : HETTLER_C;
    const double growth = 1.0 + cc * log(n_cycles);
    for (size_t i = 0; i < n; i++) {
        const double f_kn = fmax(force_n[i], 0.0) * 1e-3;
        settlement_m[i] = 1e-3 * s * pow(f_kn, 1.6) * growth;
    }
    return FT_OK;
}

ft_status ft_time_domain_hanging_defects(const double *x_m, const double *settlement_m, size_t n,
                                         double threshold_m, ft_time_domain_defect *defects,
                                         size_t *n_defects)
{
    if (!n_defects)
        return FT_ERR_INVALID;
    *n_defects = 0;
    if (n && (!x_m || !settlement_m || !defects))
        return FT_ERR_INVALID;
    if (!isfinite(threshold_m) || !(threshold_m >= 0.0))
        return FT_ERR_INVALID;
    const double thr = threshold_m > 0.0 ? threshold_m : HANGING_THRESHOLD;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x_m[i]) || !isfinite(settlement_m[i]) || (i && !(x_m[i] > x_m[i - 1])))
            return FT_ERR_INVALID;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        double lo = INFINITY;
        if (i > 0)
            lo = settlement_m[i - 1];
        if (i + 1 < n)
            lo = fmin(lo, settlement_m[i + 1]);
        if (!isfinite(lo))
            continue; /* a single support: nothing to hang from */
        const double d = settlement_m[i] - lo;
        if (d > thr) {
            memset(&defects[k], 0, sizeof defects[k]);
            defects[k].kind = FT_TD_DEFECT_HANGING;
            defects[k].x = x_m[i];
            defects[k].settlement = d;
            k++;
        }
    }
    *n_defects = k;
    return FT_OK;
}
