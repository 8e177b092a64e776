/* Sleeper types: a sleeper with its pads condensed onto the rail fasteners it carries, its
 * responses, and its free-free modes on its bed (docs/theory-two-rail.md, "Sleepers"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floquet/span.h"
#include "track/track_internal.h"
#include "util/util.h"

/* The bed modulus of zone z with the under-sleeper pad in series, complex at omega. */
static double complex bed_k(const ft_sleeper *s, size_t z, double omega, int undamped)
{
    if (s->hanging)
        return 0.0;
    const double complex kb = ft_spring_stiffness(&s->bed[z].modulus, omega, undamped);
    if (!s->has_usp)
        return kb;
    const double complex ku = ft_spring_stiffness(&s->usp, omega, undamped);
    return ku * kb / (ku + kb);
}

/* A spring whose K(omega) (ft_spring_stiffness, same undamped flag) is the complex k: the
 * foundation argument of ft__beam_at for a bed modulus that no single spring describes. */
static ft_spring as_spring(double complex k, double omega, int undamped)
{
    const ft_spring s = {creal(k), 0.0, undamped ? 0.0 : cimag(k) / omega};
    return s;
}

void ft__sleeper_section(const ft_sleeper *s, ft_rail *r)
{
    memset(r, 0, sizeof *r);
    r->beam = s->beam;
    r->E = s->E;
    r->second_moment = s->second_moment;
    r->mass = s->mass / s->length;
    r->A = s->A;
    r->G = s->G;
    r->kappa = s->kappa;
    r->loss_factor = s->loss_factor;
}

/* Does the crack split the sleeper (a finite rotational spring or a flexible shear)? */
static int crack_splits(const ft_sleeper *s)
{
    return s->crack.present && (isfinite(s->crack.rotational.stiffness) || s->crack.shear_flexible);
}

/* Zone holding y (the midpoint of a span), or -1. */
static int zone_at(const ft_sleeper *s, double y)
{
    for (size_t z = 0; z < s->n_bed; z++)
        if (y >= s->bed[z].from && y <= s->bed[z].to)
            return (int)z;
    return -1;
}

/* The fastest spatial growth rate of the sleeper's waves at omega over its zones, 1/m. */
static double max_rate(const ft_sleeper *s, const ft_rail *sec, double omega)
{
    ft__beam b;
    ft__beam_at(&b, sec, NULL, omega, 0);
    double r = ft__beam_max_rate(&b);
    for (size_t z = 0; z < s->n_bed; z++) {
        const ft_spring f = as_spring(bed_k(s, z, omega, 0), omega, 0);
        ft__beam_at(&b, sec, &f, omega, 0);
        r = fmax(r, ft__beam_max_rate(&b));
    }
    return r;
}

size_t ft__tr_sleeper_breaks(const ft_sleeper *s, const double *extra, size_t n_extra, double *p)
{
    const double h = 0.5 * s->length, tol = 1e-12 * s->length;
    size_t n = 0;
    p[n++] = -h;
    p[n++] = h;
    for (size_t i = 0; i < n_extra; i++)
        p[n++] = extra[i];
    if (s->crack.present)
        p[n++] = s->crack.position;
    for (size_t z = 0; z < s->n_bed; z++)
        for (int e = 0; e < 2; e++) {
            const double y = e ? s->bed[z].to : s->bed[z].from;
            if (fabs(y) < h - tol)
                p[n++] = y;
        }
    qsort(p, n, sizeof *p, ft__cmp_double);
    size_t u = 1;
    for (size_t i = 1; i < n; i++)
        if (p[i] - p[u - 1] > tol)
            p[u++] = p[i];
    return u;
}

/* Nodes along a beam sleeper: ends, seats, centre, zone edges, crack; spans split where a wave
 * grows by more than exp(TR_KL_MAX) at f_max. */
static int beam_nodes(ft__tr_type *t, double f_max_hz)
{
    const ft_sleeper *s = &t->sl.body;
    double p[TR_MAX_BREAKS];
    const double extra[3] = {0.0, t->sl.y_seat[0], t->sl.y_seat[1]};
    const size_t u = ft__tr_sleeper_breaks(s, extra, 3, p);
    const double rate = max_rate(s, &t->section, 2.0 * M_PI * f_max_hz);
    /* the count in floating point first (a huge rate must not overflow the conversion); the
       loader refuses a mesh beyond the limit with its key (ft_track_mesh_size) */
    double total_d = 1.0;
    for (size_t i = 0; i + 1 < u; i++)
        total_d += fmax(1.0, ceil((p[i + 1] - p[i]) * rate / TR_KL_MAX));
    if (!(total_d <= TR_MAX_SLEEPER_NODES))
        return -1;
    size_t total = 1;
    for (size_t i = 0; i + 1 < u; i++)
        total += (size_t)fmax(1.0, ceil((p[i + 1] - p[i]) * rate / TR_KL_MAX));
    t->n_nodes = total;
    t->n_span = total - 1;
    t->y = malloc(total * sizeof *t->y);
    t->dof = malloc(2 * total * sizeof *t->dof);
    t->span_kind = malloc(total * sizeof *t->span_kind);
    t->kind_len = malloc(total * sizeof *t->kind_len);
    t->kind_zone = malloc(total * sizeof *t->kind_zone);
    if (!t->y || !t->dof || !t->span_kind || !t->kind_len || !t->kind_zone)
        return -1;
    size_t k = 0;
    for (size_t i = 0; i + 1 < u; i++) {
        const size_t ns = (size_t)fmax(1.0, ceil((p[i + 1] - p[i]) * rate / TR_KL_MAX));
        for (size_t j = 0; j < ns; j++)
            t->y[k++] = p[i] + (p[i + 1] - p[i]) * (double)j / (double)ns;
    }
    t->y[k] = p[u - 1];
    return 0;
}

/* Degrees of freedom of a beam sleeper, the span kinds (length, zone) and the special nodes. */
static void beam_dofs(ft__tr_type *t)
{
    const ft_sleeper *s = &t->sl.body;
    long d = 0;
    t->crack_node = (size_t)-1;
    if (crack_splits(s))
        t->crack_node = ft__tr_nearest(t->y, t->n_nodes, s->crack.position);
    for (size_t i = 0; i < t->n_nodes; i++) {
        t->dof[2 * i] = d++;
        t->dof[2 * i + 1] = d++;
        if (i == t->crack_node) {
            t->crack_dof[0] = s->crack.shear_flexible ? d++ : t->dof[2 * i];
            t->crack_dof[1] = isfinite(s->crack.rotational.stiffness) ? d++ : t->dof[2 * i + 1];
        }
    }
    t->pitch_dof = t->n_f == 2 ? d++ : -1;
    t->n_s = (int)d;
    /* span kinds: a length and a bed zone, each computed once a frequency */
    t->n_kind = 0;
    for (size_t i = 0; i < t->n_span; i++) {
        const double L = t->y[i + 1] - t->y[i];
        const int z = zone_at(s, 0.5 * (t->y[i] + t->y[i + 1]));
        size_t j;
        for (j = 0; j < t->n_kind; j++)
            if (t->kind_zone[j] == z && fabs(t->kind_len[j] - L) <= 1e-12 * L)
                break;
        if (j == t->n_kind) {
            t->kind_len[t->n_kind] = L;
            t->kind_zone[t->n_kind++] = z;
        }
        t->span_kind[i] = j;
    }
    for (int r = 0; r < 2; r++)
        t->seat_node[r] = ft__tr_nearest(t->y, t->n_nodes, t->sl.y_seat[r]);
    t->centre_node = ft__tr_nearest(t->y, t->n_nodes, 0.0);
}

int ft__tr_type_init(ft__tr_type *t, const ft_track_sleeper *sl, double f_max_hz)
{
    memset(t, 0, sizeof *t);
    t->sl = *sl;
    t->n_f = sl->n_fasteners;
    t->n_k = 2 * t->n_f;
    t->arm[0] = t->n_f == 2 ? -0.5 * sl->fastener_gap : 0.0;
    t->arm[1] = -t->arm[0];
    t->beam = sl->body.model == FT_SLEEPER_BEAM;
    ft__sleeper_section(&sl->body, &t->section);
    if (t->beam) {
        if (beam_nodes(t, f_max_hz) != 0)
            return -1;
        beam_dofs(t);
    } else {
        t->n_s = t->n_f == 2 ? 3 : 2; /* heave, roll, pitch */
        t->pitch_dof = t->n_f == 2 ? 2 : -1;
    }
    const size_t N = (size_t)(t->n_s + t->n_k);
    t->work = malloc(N * N * sizeof *t->work);
    t->X = malloc((size_t)t->n_s * (size_t)t->n_k * sizeof *t->X);
    t->ipiv = malloc((size_t)t->n_s * sizeof *t->ipiv);
    t->Dk = malloc((t->n_kind ? t->n_kind : 1) * 16 * sizeof *t->Dk);
    return (t->work && t->X && t->ipiv && t->Dk) ? 0 : -1;
}

void ft__tr_type_clear(ft__tr_type *t)
{
    TR_FREE_ALL(t->y, t->dof, t->span_kind, t->kind_len, t->kind_zone, t->work, t->X, t->ipiv,
                t->Dk);
    memset(t, 0, sizeof *t);
}

int ft__tr_type_same(const ft_track_sleeper *a, const ft_track_sleeper *b)
{
    ft_track_sleeper x = *a, y = *b;
    x.x_centre = y.x_centre = 0.0;
    x.x_seat[0] = x.x_seat[1] = y.x_seat[0] = y.x_seat[1] = 0.0;
    /* the seats' offsets along the rail from the centre are part of the type */
    const double ax = a->x_seat[1] - a->x_seat[0], bx = b->x_seat[1] - b->x_seat[0];
    return ax == bx && memcmp(&x, &y, sizeof x) == 0;
}

/* A += k v v^T on the dofs d (column-major, leading dimension N). */
static void add_spring(double complex *A, size_t N, const long *d, const double *v, int n,
                       double complex k)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (d[i] >= 0 && d[j] >= 0)
                A[(size_t)d[j] * N + (size_t)d[i]] += k * v[i] * v[j];
}

/* Spans, crack and bed of a beam sleeper into A; -1 at a clamped-clamped span frequency. */
static int assemble_beam(ft__tr_type *t, double omega, int undamped, double complex *A, size_t N)
{
    const ft_sleeper *s = &t->sl.body;
    ft__beam bz[FT_BED_MAX_ZONES + 1];
    ft__beam_at(&bz[FT_BED_MAX_ZONES], &t->section, NULL, omega, undamped);
    for (size_t z = 0; z < s->n_bed; z++) {
        const ft_spring f = as_spring(t->kz[z], omega, undamped);
        ft__beam_at(&bz[z], &t->section, &f, omega, undamped);
    }
    for (size_t j = 0; j < t->n_kind; j++) {
        const int z = t->kind_zone[j];
        const ft__beam *b = &bz[(z < 0 || s->hanging) ? FT_BED_MAX_ZONES : (size_t)z];
        if (ft__span_stiffness(b, t->kind_len[j], t->Dk + 16 * j, NULL, INFINITY) != 0)
            return -1;
    }
    for (size_t i = 0; i < t->n_span; i++) {
        const double complex *D = t->Dk + 16 * t->span_kind[i];
        long d[4];
        ft__tr_span_dofs(t->dof, i, t->crack_node, t->crack_dof, d);
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                A[(size_t)d[c] * N + (size_t)d[r]] += D[4 * r + c];
    }
    if (t->crack_node != (size_t)-1) {
        const size_t c = t->crack_node;
        static const double v[2] = {1.0, -1.0};
        if (isfinite(s->crack.rotational.stiffness)) {
            const long d[2] = {t->dof[2 * c + 1], t->crack_dof[1]};
            add_spring(A, N, d, v, 2, ft_spring_stiffness(&s->crack.rotational, omega, undamped));
        }
        if (s->crack.shear_flexible) {
            const long d[2] = {t->dof[2 * c], t->crack_dof[0]};
            add_spring(A, N, d, v, 2, ft_spring_stiffness(&s->crack.shear, omega, undamped));
        }
    }
    return 0;
}

/* Heave and roll of a rigid sleeper on its bed: [[m0 - w2 M, m1], [m1, m2 - w2 J]]. */
static void assemble_rigid(ft__tr_type *t, double omega, int undamped, double complex *A, size_t N)
{
    const ft_sleeper *s = &t->sl.body;
    double complex m[3];
    ft_sleeper_bed_moments(s, omega, undamped, m);
    const double w2 = omega * omega;
    A[0] += m[0] - w2 * s->mass;
    A[N] += m[1];
    A[1] += m[1];
    A[N + 1] += m[2] - w2 * s->roll_inertia;
}

int ft__tr_type_eval(ft__tr_type *t, double omega, int undamped)
{
    const ft_sleeper *s = &t->sl.body;
    const size_t ns = (size_t)t->n_s, nk = (size_t)t->n_k, N = ns + nk;
    double complex *A = t->work;
    memset(A, 0, N * N * sizeof *A);
    t->ok = 0;
    for (size_t z = 0; z < s->n_bed; z++)
        t->kz[z] = bed_k(s, z, omega, undamped);
    if (t->beam) {
        if (assemble_beam(t, omega, undamped, A, N) != 0)
            return -1;
    } else {
        assemble_rigid(t, omega, undamped, A, N);
    }
    if (t->pitch_dof >= 0) {
        const size_t p = (size_t)t->pitch_dof;
        const double complex kt = s->hanging ? 0.0
                                             : ft_spring_stiffness(&s->ballast_pitch, omega, undamped);
        A[p * N + p] += kt - omega * omega * s->pitch_inertia;
    }
    /* pads: fastener f of seat r couples its rail dof to the sleeper's deflection there,
     * w_s(y_r) + arm_f theta (beam) or z + y_r phi + arm_f theta (rigid) */
    for (int r = 0; r < 2; r++) {
        const double complex kp = ft_spring_stiffness(&t->sl.pad[r], omega, undamped);
        for (int f = 0; f < t->n_f; f++) {
            const long kept = (long)(ns + (size_t)(r * t->n_f + f));
            if (t->beam) {
                const long d[3] = {kept, t->dof[2 * t->seat_node[r]], t->pitch_dof};
                const double v[3] = {1.0, -1.0, -t->arm[f]};
                add_spring(A, N, d, v, 3, kp);
            } else {
                const long d[4] = {kept, 0, 1, t->pitch_dof};
                const double v[4] = {1.0, -1.0, -t->sl.y_seat[r], -t->arm[f]};
                add_spring(A, N, d, v, 4, kp);
            }
        }
    }
    if (t->cnt_A && undamped) /* the count of the sleeper held at its fasteners (count.c) */
        for (size_t j = 0; j < ns; j++)
            for (size_t i = 0; i < ns; i++)
                t->cnt_A[j * ns + i] = creal(A[j * N + i]);
    /* condense the sleeper: X = A_ss^-1 A_sk (in place in A's kept columns) */
    if (ft__tr_lu(A, ns, N, t->ipiv) != 0)
        return -1;
    ft__tr_lu_solve(A, ns, N, t->ipiv, A + ns * N, nk, N);
    for (size_t c = 0; c < nk; c++)
        memcpy(t->X + c * ns, A + (ns + c) * N, ns * sizeof *A);
    for (size_t i = 0; i < nk; i++)
        for (size_t j = 0; j < nk; j++) {
            double complex acc = A[(ns + j) * N + ns + i];
            for (size_t k = 0; k < ns; k++)
                acc -= A[k * N + ns + i] * t->X[j * ns + k];
            t->K[i * nk + j] = acc;
        }
    for (size_t i = 0; i < nk; i++)
        for (size_t j = i + 1; j < nk; j++)
            t->K[i * nk + j] = t->K[j * nk + i] = 0.5 * (t->K[i * nk + j] + t->K[j * nk + i]);
    for (size_t i = 0; i < nk * nk; i++)
        if (!isfinite(creal(t->K[i])) || !isfinite(cimag(t->K[i])))
            return -1;
    t->ok = 1;
    return 0;
}

/* int_a^b (eta - u) (z + phi u) du: the moment at eta of a load z + phi u over [a, b]. */
static double complex lever(double eta, double a, double b, double complex z, double complex phi)
{
    if (!(b > a))
        return 0.0;
    const double d1 = b - a, d2 = (b * b - a * a) / 2.0, d3 = (b * b * b - a * a * a) / 3.0;
    return z * (eta * d1 - d2) + phi * (eta * d2 - d3);
}

/* Bending moment M = EI psi' at eta of a rigid sleeper from its equilibrium, the beam's
 * M' = -Q - c psi, Q' = -(d w + p) with d = mu omega^2 - k(y) (mass uniform along the
 * sleeper), point loads P_r of the pads at the seats, free ends: M(eta) = int (eta - u)
 * (d w + p) du - c phi (eta + l/2), where c = (J - M l^2 / 12) omega^2 / l spreads the roll
 * inertia beyond the uniform bar's along the sleeper (a Timoshenko beam's rho I). */
static double complex rigid_moment(const ft__tr_type *t, double omega, double complex z,
                                   double complex phi, const double complex P[2], double eta)
{
    const ft_sleeper *s = &t->sl.body;
    const double h = 0.5 * s->length;
    const double dj = s->roll_inertia - s->mass * s->length * s->length / 12.0;
    double complex m = (s->mass / s->length) * omega * omega * lever(eta, -h, eta, z, phi)
                       - dj / s->length * omega * omega * phi * (eta + h);
    for (size_t k = 0; k < s->n_bed; k++)
        m -= t->kz[k] * lever(eta, s->bed[k].from, fmin(s->bed[k].to, eta), z, phi);
    for (int r = 0; r < 2; r++)
        if (t->sl.y_seat[r] < eta)
            m += P[r] * (eta - t->sl.y_seat[r]);
    return m;
}

/* Bending moment at node i of a beam sleeper from the span beside it (sleeper dofs s). */
static double complex beam_moment(const ft__tr_type *t, const double complex *s, size_t i)
{
    const int right = i + 1 < t->n_nodes; /* use the span to the right, the last: the left one */
    const size_t sp = right ? i : i - 1;
    const double complex *D = t->Dk + 16 * t->span_kind[sp];
    long d[4];
    ft__tr_span_dofs(t->dof, sp, t->crack_node, t->crack_dof, d);
    /* end forces f = D u are (-Q, -M) at the left end, (Q, M) at the right end */
    const int row = right ? 1 : 3;
    double complex f = 0.0;
    for (int c = 0; c < 4; c++)
        f += D[4 * row + c] * s[d[c]];
    return right ? -f : f;
}

void ft__tr_type_response(const ft__tr_type *t, double omega, int undamped, const double complex *q,
                      double complex *out)
{
    const size_t ns = (size_t)t->n_s, nk = (size_t)t->n_k;
    double complex s[128];
    double complex *sv = ns <= 128 ? s : malloc(ns * sizeof *sv);
    if (!sv) {
        for (int k = 0; k < FT_SLEEPER_N_RESPONSES; k++)
            out[k] = NAN;
        return;
    }
    for (size_t i = 0; i < ns; i++) {
        double complex acc = 0.0;
        for (size_t j = 0; j < nk; j++)
            acc -= t->X[j * ns + i] * q[j];
        sv[i] = acc;
    }
    const double y0 = t->sl.y_seat[0], y1 = t->sl.y_seat[1];
    out[FT_SLEEPER_PITCH] = t->pitch_dof >= 0 ? sv[t->pitch_dof] : 0.0;
    if (t->beam) {
        out[FT_SLEEPER_W_SEAT0] = sv[t->dof[2 * t->seat_node[0]]];
        out[FT_SLEEPER_W_SEAT1] = sv[t->dof[2 * t->seat_node[1]]];
        out[FT_SLEEPER_W_CENTRE] = sv[t->dof[2 * t->centre_node]];
        out[FT_SLEEPER_M_SEAT0] = beam_moment(t, sv, t->seat_node[0]);
        out[FT_SLEEPER_M_SEAT1] = beam_moment(t, sv, t->seat_node[1]);
        out[FT_SLEEPER_M_CENTRE] = beam_moment(t, sv, t->centre_node);
    } else {
        const double complex z = sv[0], phi = sv[1];
        double complex P[2];
        for (int r = 0; r < 2; r++) {
            const double complex kp = ft_spring_stiffness(&t->sl.pad[r], omega, undamped);
            P[r] = 0.0;
            for (int f = 0; f < t->n_f; f++)
                P[r] += kp * (q[r * t->n_f + f] - z - t->sl.y_seat[r] * phi - t->arm[f] * out[FT_SLEEPER_PITCH]);
        }
        out[FT_SLEEPER_W_SEAT0] = z + y0 * phi;
        out[FT_SLEEPER_W_SEAT1] = z + y1 * phi;
        out[FT_SLEEPER_W_CENTRE] = z;
        out[FT_SLEEPER_M_SEAT0] = rigid_moment(t, omega, z, phi, P, y0);
        out[FT_SLEEPER_M_SEAT1] = rigid_moment(t, omega, z, phi, P, y1);
        out[FT_SLEEPER_M_CENTRE] = rigid_moment(t, omega, z, phi, P, 0.0);
    }
    const double complex w0 = out[FT_SLEEPER_W_SEAT0], w1 = out[FT_SLEEPER_W_SEAT1];
    out[FT_SLEEPER_ROLL] = (w1 - w0) / (y1 - y0);
    out[FT_SLEEPER_HEAVE] = w0 - y0 * out[FT_SLEEPER_ROLL];
    if (sv != s)
        free(sv);
}

/* ---- the list of types ------------------------------------------------------------------ */

size_t ft__tr_types_add(ft__tr_types *ts, const ft_track_sleeper *sl)
{
    for (size_t i = 0; i < ts->n; i++)
        if (ft__tr_type_same(&ts->t[i].sl, sl))
            return i;
    if (ts->n == ts->cap) {
        const size_t cap = ts->cap ? 2 * ts->cap : 4;
        ft__tr_type *nt = realloc(ts->t, cap * sizeof *nt);
        if (!nt)
            return (size_t)-1;
        ts->t = nt;
        ts->cap = cap;
    }
    if (ft__tr_type_init(&ts->t[ts->n], sl, ts->f_max_hz) != 0) {
        ft__tr_type_clear(&ts->t[ts->n]);
        return (size_t)-1;
    }
    return ts->n++;
}

void ft__tr_types_clear(ft__tr_types *ts)
{
    for (size_t i = 0; i < ts->n; i++)
        ft__tr_type_clear(&ts->t[i]);
    free(ts->t);
    ts->t = NULL;
    ts->n = ts->cap = 0;
}

int ft__tr_types_eval(ft__tr_types *ts, double omega, int undamped, size_t *bad)
{
    for (size_t i = 0; i < ts->n; i++)
        if (ft__tr_type_eval(&ts->t[i], omega, undamped) != 0) {
            *bad = i;
            return -1;
        }
    return 0;
}

/* The node counts of a cell's two-rail mesh at f_max_hz, in floating point before anything is
 * built: both rails over the period (as line.c's rail_nodes counts them, each span at most one
 * node more) and the largest beam sleeper (exactly as beam_nodes counts them). */
void ft_track_mesh_size(const ft_track_cell *cell, double f_max_hz, double *rail_nodes,
                        double *sleeper_nodes)
{
    const double omega = 2.0 * M_PI * (f_max_hz > 0.0 ? f_max_hz : 1e4);
    ft__beam b;
    ft__beam_at(&b, &cell->rail, NULL, omega, 0);
    const double rate = ft__beam_max_rate(&b);
    double nf = 0.0;
    *sleeper_nodes = 0.0;
    for (size_t i = 0; i < cell->n_sleepers; i++) {
        const ft_track_sleeper *sl = &cell->sleepers[i];
        nf += 2.0 * (double)sl->n_fasteners;
        if (sl->body.model != FT_SLEEPER_BEAM)
            continue;
        ft_rail sec;
        ft__sleeper_section(&sl->body, &sec);
        double p[TR_MAX_BREAKS];
        const double extra[3] = {0.0, sl->y_seat[0], sl->y_seat[1]};
        const size_t u = ft__tr_sleeper_breaks(&sl->body, extra, 3, p);
        const double rate_s = max_rate(&sl->body, &sec, omega);
        double n = 1.0;
        for (size_t k = 0; k + 1 < u; k++)
            n += fmax(1.0, ceil((p[k + 1] - p[k]) * rate_s / TR_KL_MAX));
        *sleeper_nodes = fmax(*sleeper_nodes, n);
    }
    *rail_nodes = 2.0 * (cell->period * rate / TR_KL_MAX + 2.0) + nf;
}
