/* Line systems: one rail (a family of a symmetric track) or both rails of a cell or defect
 * segment, the sleepers condensed by their types, every interior dof condensed onto the cut
 * (docs/theory-two-rail.md, "Cell condensation"). */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floquet/span.h"
#include "model/model_internal.h"
#include "track/count.h"
#include "track/track_internal.h"
#include "util/util.h"

#define LINE_FAIL(ln, ...) (snprintf((ln)->errmsg, sizeof (ln)->errmsg, __VA_ARGS__), -1)
/* out of memory: the caller reports FT_ERR_NOMEM (ln->nomem) */
#define LINE_NOMEM(ln) ((ln)->nomem = 1, LINE_FAIL(ln, "out of memory"))

/* Position of fastener f of seat r of a placed sleeper, absolute. */
static double fastener_x(const ft__tr_place *p, const ft__tr_type *t, int r, int f)
{
    return p->x_seat[r] + t->arm[f];
}

/* The occupied range of a sleeper along the track: [centre + lo, centre + hi] with centre the
 * seat of rail 0 (ranges of wrapped seats are taken about it). */
static void extent(const ft__tr_place *p, const ft__tr_type *t, double period, double *c, double *lo,
                   double *hi)
{
    *c = p->x_seat[0];
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int r = 0; r < 2; r++)
        for (int f = 0; f < t->n_f; f++) {
            const double a = ft__wrap(fastener_x(p, t, r, f) - *c + 0.5 * period, period)
                             - 0.5 * period;
            *lo = fmin(*lo, a);
            *hi = fmax(*hi, a);
        }
}

int ft__tr_choose_cut(const ft__tr_place *pl, size_t n_pl, const ft__tr_types *ts, double period,
                  const double *extra, size_t n_extra, double *x_cut, double *gap)
{
    size_t nx = n_extra;
    for (size_t i = 0; i < n_pl; i++)
        nx += 2 * (size_t)ts->t[pl[i].type].n_f;
    double *x = malloc((nx ? nx : 1) * sizeof *x);
    if (!x)
        return -2;
    size_t k = 0;
    for (size_t i = 0; i < n_pl; i++) {
        const ft__tr_type *t = &ts->t[pl[i].type];
        for (int r = 0; r < 2; r++)
            for (int f = 0; f < t->n_f; f++)
                x[k++] = ft__wrap(fastener_x(&pl[i], t, r, f), period);
    }
    for (size_t i = 0; i < n_extra; i++)
        x[k++] = ft__wrap(extra[i], period);
    qsort(x, nx, sizeof *x, ft__cmp_double);
    double best = -1.0;
    for (size_t i = 0; i < nx; i++) {
        const double g = (i + 1 < nx) ? x[i + 1] - x[i] : period - x[i] + x[0];
        if (g <= best || g <= 1e-12 * period)
            continue;
        const double mid = ft__wrap(x[i] + 0.5 * g, period);
        int inside = 0;
        for (size_t j = 0; j < n_pl && !inside; j++) {
            double c, lo, hi;
            extent(&pl[j], &ts->t[pl[j].type], period, &c, &lo, &hi);
            const double d = ft__wrap(mid - c + 0.5 * period, period) - 0.5 * period;
            inside = d > lo && d < hi;
        }
        if (!inside) {
            best = g;
            *x_cut = mid;
            *gap = g;
        }
    }
    free(x);
    return best > 0.0 ? 0 : -1;
}

/* Position of a sleeper's fastener relative to the cut: periodic lines take the sleeper's own
 * image in [x_cut, x_cut + P) (its range unsplit), segments the position itself. */
static double rel_x(const ft__tr_place *p, const ft__tr_type *t, int r, int f, double x_cut, double P,
                    int wrap)
{
    if (!wrap)
        return fastener_x(p, t, r, f) - x_cut;
    double c, lo, hi;
    extent(p, t, P, &c, &lo, &hi);
    const double base = ft__wrap(c + lo - x_cut, P) - lo; /* the sleeper's c, from the cut */
    const double a = ft__wrap(fastener_x(p, t, r, f) - c + 0.5 * P, P) - 0.5 * P;
    return base + a;
}

size_t ft__tr_line_node_at(const ft__tr_line *ln, int rail, double x_rel)
{
    const double tol = 1e-9 * ln->period;
    size_t best = (size_t)-1;
    double bd = INFINITY;
    for (size_t i = 0; i < ln->n_nodes; i++)
        if (ln->node_rail[i] == rail && fabs(ln->node_x[i] - x_rel) < bd) {
            bd = fabs(ln->node_x[i] - x_rel);
            best = i;
        }
    return bd <= tol ? best : (size_t)-1;
}

/* The node positions of one rail, from the cut, sorted: both cut ends, its fasteners, the
 * extra points, spans split by growth; n returned (0 on failure, message in ln). */
static size_t rail_nodes(ft__tr_line *ln, int r, const ft__tr_place *pl, size_t n_pl, int wrap,
                         const ft__tr_types *ts, const double *extra, size_t n_extra, double rate,
                         double **out)
{
    const double P = ln->period, tol = 1e-12 * P;
    size_t cap = 2 + n_extra;
    for (size_t i = 0; i < n_pl; i++)
        cap += (size_t)ts->t[pl[i].type].n_f;
    double *px = malloc(cap * sizeof *px);
    if (!px) {
        (void)LINE_NOMEM(ln);
        return 0;
    }
    size_t m = 0;
    px[m++] = 0.0;
    px[m++] = P;
    for (size_t i = 0; i < n_pl; i++) {
        const ft__tr_type *t = &ts->t[pl[i].type];
        for (int f = 0; f < t->n_f; f++) {
            const double x = rel_x(&pl[i], t, r, f, ln->x_cut, P, wrap);
            if (!(x > tol && x < P - tol)) {
                free(px);
                (void)LINE_FAIL(ln, "a fastener at %g m lies on or outside the line's cut",
                                x + ln->x_cut);
                return 0;
            }
            px[m++] = x;
        }
    }
    for (size_t i = 0; i < n_extra; i++)
        if (extra[i] > tol && extra[i] < P - tol)
            px[m++] = extra[i];
    qsort(px, m, sizeof *px, ft__cmp_double);
    size_t u = 1;
    for (size_t i = 1; i < m; i++)
        if (px[i] - px[u - 1] > tol)
            px[u++] = px[i];
    /* the count in floating point first: a huge rate (f_max 1e12, rail.I 1e-300) is refused,
       not an overflowing conversion */
    double total_d = 1.0;
    for (size_t i = 0; i + 1 < u; i++)
        total_d += fmax(1.0, ceil((px[i + 1] - px[i]) * rate / TR_KL_MAX));
    if (!(total_d <= TR_MAX_RAIL_NODES)) {
        free(px);
        (void)LINE_FAIL(ln, "the rail needs %.3g nodes at the highest frequency: at most "
                        "%.0e; lower f_max or check rail.I, rail.A, rail.mass", total_d,
                        TR_MAX_RAIL_NODES);
        return 0;
    }
    size_t total = 1;
    for (size_t i = 0; i + 1 < u; i++)
        total += (size_t)fmax(1.0, ceil((px[i + 1] - px[i]) * rate / TR_KL_MAX));
    double *x = malloc(total * sizeof *x);
    if (!x) {
        free(px);
        (void)LINE_NOMEM(ln);
        return 0;
    }
    size_t k = 0;
    for (size_t i = 0; i + 1 < u; i++) {
        const size_t ns = (size_t)fmax(1.0, ceil((px[i + 1] - px[i]) * rate / TR_KL_MAX));
        for (size_t s = 0; s < ns; s++)
            x[k++] = px[i] + (px[i + 1] - px[i]) * (double)s / (double)ns;
    }
    x[k++] = P;
    free(px);
    *out = x;
    return k;
}

/* Nodes of every rail, merged in x order (rail 0 first at equal x). */
static int make_nodes(ft__tr_line *ln, const ft__tr_place *pl, size_t n_pl, int wrap, const ft__tr_types *ts,
                      const double *extra, size_t n_extra, double f_max_hz)
{
    ft__beam beam;
    ft__beam_at(&beam, &ln->rail, NULL, 2.0 * M_PI * f_max_hz, 0);
    const double rate = ft__beam_max_rate(&beam);
    ln->long_cell = rate * ln->period > 10.0;
    double *x[2] = {NULL, NULL};
    size_t n[2] = {0, 0};
    for (int r = 0; r < ln->n_r; r++) {
        n[r] = rail_nodes(ln, r, pl, n_pl, wrap, ts, extra, n_extra, rate, &x[r]);
        if (!x[r]) {
            free(x[0]);
            return -1;
        }
    }
    ln->n_nodes = n[0] + n[1];
    ln->node_x = malloc(ln->n_nodes * sizeof *ln->node_x);
    ln->node_rail = malloc(ln->n_nodes * sizeof *ln->node_rail);
    if (!ln->node_x || !ln->node_rail) {
        free(x[0]);
        free(x[1]);
        return LINE_NOMEM(ln);
    }
    for (size_t k = 0, i0 = 0, i1 = 0; k < ln->n_nodes; k++) {
        const int take1 = i0 == n[0] || (i1 < n[1] && x[1][i1] < x[0][i0]);
        ln->node_rail[k] = take1;
        ln->node_x[k] = take1 ? x[1][i1++] : x[0][i0++];
    }
    free(x[0]);
    free(x[1]);
    return 0;
}

/* Dofs (interior in x order; the cut nodes' dofs are the boundary), spans, bandwidth. */
static int make_dofs(ft__tr_line *ln)
{
    const size_t n = ln->n_nodes;
    const int nr = ln->n_r;
    ln->n_b = 4 * nr;
    ln->dof = malloc(2 * n * sizeof *ln->dof);
    ln->span_a = malloc(n * sizeof *ln->span_a);
    ln->span_b = malloc(n * sizeof *ln->span_b);
    ln->span_len = malloc(n * sizeof *ln->span_len);
    ln->len = malloc(n * sizeof *ln->len);
    if (!ln->dof || !ln->span_a || !ln->span_b || !ln->span_len || !ln->len)
        return LINE_NOMEM(ln);
    long nint = 0;
    for (size_t i = 0; i < n; i++) {
        const int r = ln->node_rail[i];
        for (int c = 0; c < 2; c++) {
            long *d = &ln->dof[2 * i + (size_t)c];
            if (ln->node_x[i] == 0.0)
                *d = -10 - (2 * r + c);
            else if (ln->node_x[i] == ln->period)
                *d = -10 - (2 * nr + 2 * r + c);
            else
                *d = nint++;
        }
    }
    ln->n_int = (size_t)nint;
    size_t last[2] = {(size_t)-1, (size_t)-1};
    ln->n_span = 0;
    for (size_t i = 0; i < n; i++) {
        const int r = ln->node_rail[i];
        if (last[r] != (size_t)-1) {
            const size_t s = ln->n_span++;
            ln->span_a[s] = last[r];
            ln->span_b[s] = i;
            ln->span_len[s] = ft__tr_index_of(ln->len, &ln->n_len, ln->node_x[i] - ln->node_x[last[r]]);
        }
        last[r] = i;
    }
    return 0;
}

/* The half bandwidth of the interior system and whether it is a chain of nodes. */
static void bandwidth(ft__tr_line *ln)
{
    long kl = 1;
    for (size_t s = 0; s < ln->n_span; s++) {
        long lo = LONG_MAX, hi = -1;
        const size_t nd[2] = {ln->span_a[s], ln->span_b[s]};
        for (int a = 0; a < 2; a++)
            for (int c = 0; c < 2; c++) {
                const long d = ln->dof[2 * nd[a] + (size_t)c];
                if (d >= 0) {
                    lo = d < lo ? d : lo;
                    hi = d > hi ? d : hi;
                }
            }
        if (hi >= 0 && hi - lo > kl)
            kl = hi - lo;
    }
    ln->chain = ln->n_r == 1;
    for (size_t b = 0; b < ln->n_body; b++) {
        const ft__tr_lbody *bd = &ln->body[b];
        for (int i = 0; i < bd->n_k; i++)
            for (int j = 0; j < bd->n_k; j++) {
                const long a = ln->dof[2 * bd->node[i]], c = ln->dof[2 * bd->node[j]];
                if (a >= 0 && c >= 0 && labs(a - c) > kl)
                    kl = labs(a - c);
                const size_t na = bd->node[i], nb = bd->node[j];
                if ((na > nb ? na - nb : nb - na) > 1)
                    ln->chain = 0;
            }
    }
    ln->kl = (int)kl;
}

int ft__tr_line_init(ft__tr_line *ln, const ft_rail *rail, int n_r, double sign, double period,
                 double x_cut, const ft__tr_place *pl, size_t n_pl, int wrap, const ft__tr_types *ts,
                 const double *extra_x, size_t n_extra, double f_max_hz)
{
    memset(ln, 0, sizeof *ln);
    ln->n_r = n_r;
    ln->sign = sign;
    ln->rail = *rail;
    ln->period = period;
    ln->x_cut = x_cut;
    ln->cond = 1.0;
    if (make_nodes(ln, pl, n_pl, wrap, ts, extra_x, n_extra, f_max_hz) != 0 || make_dofs(ln) != 0)
        return -1;
    ln->body = calloc(n_pl ? n_pl : 1, sizeof *ln->body);
    if (!ln->body)
        return LINE_NOMEM(ln);
    for (size_t i = 0; i < n_pl; i++) {
        const ft__tr_type *t = &ts->t[pl[i].type];
        ft__tr_lbody *b = &ln->body[ln->n_body++];
        b->type = pl[i].type;
        b->sleeper = i;
        b->n_k = n_r * t->n_f;
        for (int r = 0; r < n_r; r++)
            for (int f = 0; f < t->n_f; f++) {
                const double x = rel_x(&pl[i], t, r, f, x_cut, period, wrap);
                const size_t nd = ft__tr_line_node_at(ln, r, x);
                if (nd == (size_t)-1)
                    return LINE_FAIL(ln, "internal error: a fastener without a node");
                b->node[r * t->n_f + f] = nd;
            }
    }
    bandwidth(ln);
    const size_t n = ln->n_int, nb = (size_t)ln->n_b;
    const size_t nkii = n <= TR_DENSE_MAX ? n * n : (size_t)(3 * ln->kl + 1) * n;
    ln->Dlen = malloc(ln->n_len * 16 * sizeof *ln->Dlen);
    ln->Kii = malloc((nkii ? nkii : 1) * sizeof *ln->Kii);
    ln->Kib = malloc((n ? n * nb : 1) * sizeof *ln->Kib);
    ln->scale = malloc((n ? n : 1) * sizeof *ln->scale);
    ln->sol = malloc((n ? n * nb : 1) * sizeof *ln->sol);
    ln->ipiv = malloc((n ? n : 1) * sizeof *ln->ipiv);
    ln->coup = malloc(4 * ln->n_nodes * sizeof *ln->coup);
    if (!ln->Dlen || !ln->Kii || !ln->Kib || !ln->scale || !ln->sol || !ln->ipiv || !ln->coup)
        return LINE_NOMEM(ln);
    return 0;
}

void ft__tr_line_clear(ft__tr_line *ln)
{
    TR_FREE_ALL(ln->node_x, ln->node_rail, ln->dof, ln->span_a, ln->span_b, ln->span_len,
                ln->len, ln->body, ln->load, ln->Dlen, ln->Kii, ln->Kib, ln->scale, ln->sol,
                ln->coup, ln->ipiv);
    memset(ln, 0, sizeof *ln);
}

size_t ft__tr_index_of(double *x, size_t *n, double v)
{
    for (size_t j = 0; j < *n; j++)
        if (fabs(x[j] - v) <= 1e-12 * fabs(v))
            return j;
    x[*n] = v;
    return (*n)++;
}

int ft__tr_line_set_loads(ft__tr_line *ln, const ft_track_load *loads, size_t n, double shift)
{
    free(ln->load);
    ln->load = calloc(n ? n : 1, sizeof *ln->load);
    double complex *ns = realloc(ln->sol, (ln->n_int ? ln->n_int : 1) * ((size_t)ln->n_b + n)
                                              * sizeof *ns);
    if (ns)
        ln->sol = ns; /* moved even when the load columns failed: freed once, by the clear */
    if (!ln->load || !ns)
        return LINE_NOMEM(ln);
    ln->n_load = n;
    for (size_t i = 0; i < n; i++) {
        ft__tr_lload *l = &ln->load[i];
        static const double val[4][2] = {{1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}, {1.0, -1.0}};
        const int k = (int)loads[i].kind;
        for (int r = 0; r < ln->n_r; r++) {
            if (val[k][r] == 0.0)
                continue;
            const size_t nd = ft__tr_line_node_at(ln, r, loads[i].x - shift);
            if (nd == (size_t)-1 || ln->dof[2 * nd] < 0)
                return LINE_FAIL(ln, "internal error: a load without an interior node");
            l->node[l->n] = nd;
            l->value[l->n++] = val[k][r];
        }
    }
    return 0;
}

/* ---- per-frequency assembly ------------------------------------------------------------ */

static void add(ft__tr_line *ln, long r, long c, double complex v)
{
    const size_t n = ln->n_int;
    if (r >= 0 && c >= 0) {
        if (r == c)
            ln->scale[r] += ft__tr_mag(v);
        if (n <= TR_DENSE_MAX)
            ln->Kii[(size_t)c * n + (size_t)r] += v;
        else
            ln->Kii[(size_t)c * (size_t)(3 * ln->kl + 1) + (size_t)(2 * ln->kl + r - c)] += v;
    } else if (r >= 0) {
        ln->Kib[(size_t)(-10 - c) * n + (size_t)r] += v;
    } else if (c < 0) {
        ln->Kbb[(-10 - r) * ln->n_b + (-10 - c)] += v;
    }
}

/* Spans of every rail and the sleepers; -1 at a clamped-clamped span frequency. */
static int assemble(ft__tr_line *ln, const ft__tr_types *ts, double omega, int undamped)
{
    ft__beam beam;
    ft__beam_at(&beam, &ln->rail, NULL, omega, undamped);
    for (size_t j = 0; j < ln->n_len; j++) {
        double c;
        if (ft__span_stiffness(&beam, ln->len[j], ln->Dlen + 16 * j, &c, INFINITY) != 0)
            return LINE_FAIL(ln, "a rail span at a clamped-clamped natural frequency");
        ln->cond = fmin(ln->cond, c);
    }
    for (size_t s = 0; s < ln->n_span; s++) {
        const double complex *D = ln->Dlen + 16 * ln->span_len[s];
        const size_t a = ln->span_a[s], b = ln->span_b[s];
        const long d[4] = {ln->dof[2 * a], ln->dof[2 * a + 1], ln->dof[2 * b], ln->dof[2 * b + 1]};
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                add(ln, d[r], d[c], D[4 * r + c]);
        if (ln->chain) {
            double complex *cp = ln->coup + 4 * a;
            cp[0] += D[2]; cp[1] += D[3]; cp[2] += D[6]; cp[3] += D[7];
        }
    }
    for (size_t i = 0; i < ln->n_body; i++) {
        const ft__tr_lbody *b = &ln->body[i];
        const ft__tr_type *t = &ts->t[b->type];
        const int nk = t->n_k, nf = t->n_f;
        for (int r = 0; r < b->n_k; r++)
            for (int c = 0; c < b->n_k; c++) {
                /* a family line: rail 0's block plus sign times the coupling to rail 1 */
                double complex v = t->K[r * nk + c];
                if (ln->n_r == 1)
                    v += ln->sign * t->K[r * nk + nf + c];
                add(ln, ln->dof[2 * b->node[r]], ln->dof[2 * b->node[c]], v);
                if (ln->chain && b->node[c] == b->node[r] + 1)
                    ln->coup[4 * b->node[r]] += v;
            }
    }
    return 0;
}

/* det of the LU's U (with the row swaps) as mantissa * 2^exponent, returned as a log. */
static double complex lu_logdet(const double complex *diag, size_t stride, const lapack_int *ipiv,
                                size_t n)
{
    double complex m = 1.0;
    long e = 0;
    for (size_t i = 0; i < n; i++) {
        m *= diag[i * stride];
        if (ipiv[i] != (lapack_int)i + 1)
            m = -m;
        int k;
        frexp(ft__tr_mag(m), &k);
        if (k > 200 || k < -200) {
            m = CMPLX(ldexp(creal(m), -k), ldexp(cimag(m), -k));
            e += k;
        }
    }
    return clog(m) + (double)e * M_LN2;
}

/* Smallest |pivot| / (sum of |contributions| to its row's diagonal entry). */
static double pivot_ratio(const ft__tr_line *ln, const double complex *diag, size_t stride)
{
    double pmin = INFINITY;
    size_t n = ln->n_int;
    size_t perm_stack[64];
    size_t *perm = n <= 64 ? perm_stack : malloc(n * sizeof *perm);
    if (!perm)
        return 1.0;
    for (size_t i = 0; i < n; i++)
        perm[i] = i;
    for (size_t k = 0; k < n; k++) {
        const size_t p = (size_t)ln->ipiv[k] - 1;
        const size_t t = perm[k];
        perm[k] = perm[p];
        perm[p] = t;
        const double s = ln->scale[perm[k]];
        if (s > 0.0)
            pmin = fmin(pmin, ft__tr_mag(diag[k * stride]) / s);
    }
    if (perm != perm_stack)
        free(perm);
    return pmin;
}

int ft__tr_line_condense(ft__tr_line *ln, const ft__tr_types *ts, double omega, int undamped)
{
    const size_t n = ln->n_int, nb = (size_t)ln->n_b;
    const size_t nkii = n <= TR_DENSE_MAX ? n * n : (size_t)(3 * ln->kl + 1) * n;
    memset(ln->Kii, 0, (nkii ? nkii : 1) * sizeof *ln->Kii);
    memset(ln->Kib, 0, (n ? n * nb : 1) * sizeof *ln->Kib);
    memset(ln->Kbb, 0, sizeof ln->Kbb);
    memset(ln->scale, 0, (n ? n : 1) * sizeof *ln->scale);
    memset(ln->coup, 0, 4 * ln->n_nodes * sizeof *ln->coup);
    ln->logdet = 0.0;
    ln->cond = 1.0;
    if (assemble(ln, ts, omega, undamped) != 0)
        return -1;
    ln->neg_kii = (ln->cnt_w && undamped) ? ft__tr_line_kii_negcount(ln) : 0;
    memset(ln->S, 0, sizeof ln->S);
    for (size_t r = 0; r < nb; r++)
        for (size_t c = 0; c < nb; c++)
            ln->S[r * nb + c] = ln->Kbb[r * nb + c];
    if (n > 0) {
        const size_t nrhs = nb + ln->n_load;
        double complex *rhs = ln->sol;
        memcpy(rhs, ln->Kib, n * nb * sizeof *rhs);
        memset(rhs + n * nb, 0, n * ln->n_load * sizeof *rhs);
        for (size_t l = 0; l < ln->n_load; l++)
            for (int k = 0; k < ln->load[l].n; k++)
                rhs[(nb + l) * n + (size_t)ln->dof[2 * ln->load[l].node[k]]] = ln->load[l].value[k];
        lapack_int info;
        const double complex *diag;
        size_t stride;
        if (n <= TR_DENSE_MAX) {
            info = ft__tr_lu(ln->Kii, n, n, ln->ipiv);
            if (info == 0)
                ft__tr_lu_solve(ln->Kii, n, n, ln->ipiv, rhs, nrhs, n);
            diag = ln->Kii;
            stride = n + 1;
        } else {
            const int ldab = 3 * ln->kl + 1;
            info = LAPACKE_zgbsv_work(LAPACK_COL_MAJOR, (lapack_int)n, ln->kl, ln->kl,
                                      (lapack_int)nrhs, (lapack_complex_double *)ln->Kii, ldab,
                                      ln->ipiv, (lapack_complex_double *)rhs, (lapack_int)n);
            diag = ln->Kii + 2 * ln->kl;
            stride = (size_t)ldab;
        }
        if (info != 0)
            return LINE_FAIL(ln, "the cell held at its cut is at a natural frequency (singular)");
        ln->cond = fmin(ln->cond, pivot_ratio(ln, diag, stride));
        if (ln->chain && ln->long_cell)
            ln->logdet = lu_logdet(diag, stride, ln->ipiv, n);
        for (size_t r = 0; r < nb; r++)
            for (size_t c = 0; c < nb; c++) {
                double complex acc = 0.0;
                for (size_t k = 0; k < n; k++)
                    acc += ln->Kib[r * n + k] * rhs[c * n + k];
                ln->S[r * nb + c] -= acc;
            }
    }
    for (size_t r = 0; r < nb; r++)
        for (size_t c = r + 1; c < nb; c++)
            ln->S[r * nb + c] = ln->S[c * nb + r] = 0.5 * (ln->S[r * nb + c] + ln->S[c * nb + r]);
    for (size_t i = 0; i < nb * nb; i++)
        if (!isfinite(creal(ln->S[i])) || !isfinite(cimag(ln->S[i])))
            return LINE_FAIL(ln, "non-finite cell stiffness");
    return 0;
}

void ft__tr_line_node_u(const ft__tr_line *ln, size_t node, const double complex *uB, long load,
                    double complex u[2])
{
    const size_t n = ln->n_int, nb = (size_t)ln->n_b;
    for (int k = 0; k < 2; k++) {
        const long d = ln->dof[2 * node + (size_t)k];
        if (d < 0) {
            u[k] = uB[-10 - d];
            continue;
        }
        double complex v = load >= 0 ? ln->sol[(nb + (size_t)load) * n + (size_t)d] : 0.0;
        for (size_t c = 0; c < nb; c++)
            v -= ln->sol[c * n + (size_t)d] * uB[c];
        u[k] = v;
    }
}

double complex ft__tr_line_w_at(const ft__tr_line *ln, int rail, double x_rel, const double complex *uB,
                            long load, double omega, int undamped)
{
    const double tol = 1e-9 * ln->period;
    size_t a = (size_t)-1, b = (size_t)-1;
    for (size_t s = 0; s < ln->n_span; s++) {
        const size_t na = ln->span_a[s], nbn = ln->span_b[s];
        if (ln->node_rail[na] == rail && ln->node_x[na] <= x_rel + tol
            && ln->node_x[nbn] >= x_rel - tol) {
            a = na;
            b = nbn;
            break;
        }
    }
    if (a == (size_t)-1)
        return NAN;
    double complex uL[2], uR[2];
    ft__tr_line_node_u(ln, a, uB, load, uL);
    const double xi = x_rel - ln->node_x[a];
    if (fabs(xi) <= tol)
        return uL[0];
    ft__tr_line_node_u(ln, b, uB, load, uR);
    if (fabs(ln->node_x[b] - x_rel) <= tol)
        return uR[0];
    /* the state at the span's start from both ends' displacements, then expm(A xi) */
    ft__beam beam;
    ft__beam_at(&beam, &ln->rail, NULL, omega, undamped);
    double complex T[16], Tx[16];
    ft__span_transfer(&beam, ln->node_x[b] - ln->node_x[a], T);
    ft__span_transfer(&beam, xi, Tx);
    const double complex det = T[2] * T[7] - T[3] * T[6];
    const double complex e0 = uR[0] - T[0] * uL[0] - T[1] * uL[1];
    const double complex e1 = uR[1] - T[4] * uL[0] - T[5] * uL[1];
    const double complex m = (T[7] * e0 - T[3] * e1) / det;
    const double complex q = (T[2] * e1 - T[6] * e0) / det;
    return Tx[0] * uL[0] + Tx[1] * uL[1] + Tx[2] * m + Tx[3] * q;
}
