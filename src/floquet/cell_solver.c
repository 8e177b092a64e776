/* Floquet waves of one periodic cell: dynamic-stiffness condensation onto the cut and the
 * Bloch quadratic in z = lambda + 1/lambda (docs/theory-bands.md, "Cell solver"). */
#include "floqtrack/floquet.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floquet/floquet_internal.h"
#include "floquet/span.h"
#include "model/model_internal.h"
#include "util/linalg.h"
#include "util/util.h"
#include "util/error.h"

/* Choose the cut: the middle of the largest gap between consecutive fasteners that no
 * two-fastener sleeper spans, so that no support straddles the cell boundary and the cut
 * nodes are free rail sections. */
static int choose_cut(const ft_cell *cell, const double *extra, size_t n_extra, double *x_cut,
                      double *gap_out)
{
    size_t nx = n_extra;
    for (size_t i = 0; i < cell->n_bodies; i++)
        nx += (size_t)cell->bodies[i].n_fasteners;
    double *x = malloc((nx ? nx : 1) * sizeof *x);
    if (!x)
        return -1;
    size_t k = 0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        for (int j = 0; j < cell->bodies[i].n_fasteners; j++)
            x[k++] = cell->bodies[i].x[j];
    for (size_t i = 0; i < n_extra; i++)
        x[k++] = ft__wrap(extra[i], cell->period);
    if (nx == 0) {
        free(x);
        *x_cut = 0.0;
        *gap_out = cell->period;
        return 0;
    }
    qsort(x, nx, sizeof *x, ft__cmp_double);
    const double P = cell->period;
    double best = -1.0;
    for (size_t i = 0; i < nx; i++) {
        const double a = x[i];
        const double gap = (i + 1 < nx) ? x[i + 1] - a : P - a + x[0];
        if (gap <= best)
            continue;
        const double mid = ft__wrap(a + gap / 2.0, P);
        int covered = 0;
        for (size_t b = 0; b < cell->n_bodies && !covered; b++) {
            const ft_support_body *bd = &cell->bodies[b];
            if (bd->n_fasteners < 2)
                continue;
            const double half = fabs(bd->x[1] - bd->x[0]);
            const double half_arc = fmin(half, P - half) / 2.0;
            double dist = fabs(ft__wrap(mid - bd->x_centre + P / 2.0, P) - P / 2.0);
            if (dist < half_arc)
                covered = 1;
        }
        if (!covered) {
            best = gap;
            *x_cut = mid;
            *gap_out = gap;
        }
    }
    free(x);
    return best > 0.0 ? 0 : -1;
}

static size_t find_node(const double *nx, size_t n, double x, double tol)
{
    size_t best = 0;
    double bd = INFINITY;
    for (size_t i = 0; i < n; i++)
        if (fabs(nx[i] - x) < bd) {
            bd = fabs(nx[i] - x);
            best = i;
        }
    return bd <= tol ? best : (size_t)-1;
}

static ft_status fail(ft_floquet *fq, ft_status st, const char *msg)
{
    snprintf(fq->errmsg, sizeof fq->errmsg, "%s", msg);
    return st;
}

/* Subdivisions of a free span of length L at growth rate (1/m): split where the waves grow by
 * more than exp(KL_MAX). In floating point: a huge rate (f_max 1e12, rail.I 1e-300) is a large
 * count to refuse, not an overflowing conversion. */
static double span_divisions(double L, double rate) { return fmax(1.0, ceil(L * rate / KL_MAX)); }

/* The cut and the key positions of the mesh: both cut ends, every distinct fastener position
 * and the requested points (cut coordinates, sorted, *fx of *u, the last the period). *gap: the
 * free gap the cut is in. On failure *msg says why. */
static ft_status key_positions(const ft_cell *cell, const ft_floquet_options *opts,
                               double *x_cut, double *gap, double **fx_out, size_t *u_out,
                               const char **msg)
{
    const double P = cell->period;
    const size_t n_extra = opts ? opts->n_extra_x : 0;
    size_t nx = n_extra;
    for (size_t i = 0; i < cell->n_bodies; i++)
        nx += (size_t)cell->bodies[i].n_fasteners;
    *x_cut = 0.0;
    *gap = P;
    *fx_out = NULL;
    if (opts && opts->force_cut) {
        *x_cut = ft__wrap(opts->cut_x, P);
    } else if (nx > 0
               && choose_cut(cell, n_extra ? opts->extra_x : NULL, n_extra, x_cut, gap) != 0) {
        *msg = "no free rail section to cut the cell at";
        return FT_ERR_INVALID;
    }
    double *fx = malloc((nx + 2) * sizeof *fx);
    if (!fx) {
        *msg = "out of memory";
        return FT_ERR_NOMEM;
    }
    size_t m = 0;
    fx[m++] = 0.0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        for (int j = 0; j < cell->bodies[i].n_fasteners; j++)
            fx[m++] = ft__wrap(cell->bodies[i].x[j] - *x_cut, P);
    for (size_t i = 0; i < n_extra; i++)
        fx[m++] = ft__wrap(opts->extra_x[i] - *x_cut, P);
    qsort(fx + 1, m - 1, sizeof *fx, ft__cmp_double);
    const double tol = 1e-12 * P;
    size_t u = 1;
    for (size_t i = 1; i < m; i++)
        if (fx[i] - fx[u - 1] > tol)
            fx[u++] = fx[i];
    if (u > 1 && (fx[1] <= tol || P - fx[u - 1] <= tol)) {
        free(fx);
        *msg = "the cell cut lies on a fastener";
        return FT_ERR_INVALID;
    }
    fx[u++] = P;
    *fx_out = fx;
    *u_out = u;
    return FT_OK;
}

/* The node count of the mesh on the key positions, in floating point. */
static double node_count(const double *fx, size_t u, double rate)
{
    double total = 1.0;
    for (size_t i = 0; i + 1 < u; i++)
        total += span_divisions(fx[i + 1] - fx[i], rate);
    return total;
}

/* The nodes: the key positions, spans split where their waves grow by more than exp(KL_MAX) at
 * rate (1/m, the fastest growth at f_max); the arrays sized by the node count, which is checked
 * against FT__FLOQUET_MAX_NODES before anything is allocated. *gap: the free gap the cut is in. */
static ft_status make_nodes(ft_floquet *fq, const ft_floquet_options *opts, double rate,
                            double f_max, double *gap)
{
    const ft_cell *cell = &fq->cell;
    const double P = cell->period;
    double *fx;
    size_t u;
    const char *msg = "";
    ft_status st = key_positions(cell, opts, &fq->x_cut, gap, &fx, &u, &msg);
    if (st != FT_OK)
        return fail(fq, st, msg);
    const double total_d = node_count(fx, u, rate);
    if (!(total_d <= FT__FLOQUET_MAX_NODES)) {
        free(fx);
        snprintf(fq->errmsg, sizeof fq->errmsg, "the cell of %.4g m needs %.3g rail nodes for "
                 "%.4g Hz (its waves grow by %.3g per m there): at most %.0e; lower the highest "
                 "frequency or check the rail's section (rail.I, rail.A, rail.mass)", P, total_d,
                 f_max, rate, FT__FLOQUET_MAX_NODES);
        return FT_ERR_INVALID;
    }
    const size_t total = (size_t)total_d;
    fq->n_nodes = total;
    fq->node_x = malloc(total * sizeof *fq->node_x);
    fq->rigid = calloc(total, sizeof *fq->rigid);
    fq->dof = malloc(2 * total * sizeof *fq->dof);
    fq->span_len = malloc(total * sizeof *fq->span_len);
    fq->len = malloc(total * sizeof *fq->len);
    fq->len_mult = malloc(total * sizeof *fq->len_mult);
    fq->body = calloc(cell->n_bodies + 1, sizeof *fq->body);
    if (!fq->node_x || !fq->rigid || !fq->dof || !fq->span_len || !fq->len || !fq->len_mult
        || !fq->body) {
        free(fx);
        return fail(fq, FT_ERR_NOMEM, "out of memory");
    }
    size_t k = 0;
    for (size_t i = 0; i + 1 < u; i++) {
        const double L = fx[i + 1] - fx[i];
        const size_t ns = (size_t)span_divisions(L, rate);
        for (size_t s = 0; s < ns; s++)
            fq->node_x[k++] = fx[i] + L * (double)s / (double)ns;
    }
    fq->node_x[k++] = P;
    free(fx);
    return FT_OK;
}

/* The distinct span lengths (per-frequency span matrices are computed once per length) and
 * the support bodies on their nodes. */
static ft_status place_bodies(ft_floquet *fq)
{
    const double P = fq->cell.period, tol = 1e-12 * P;
    for (size_t i = 0; i + 1 < fq->n_nodes; i++) {
        const double L = fq->node_x[i + 1] - fq->node_x[i];
        size_t j = 0;
        while (j < fq->n_len && fabs(fq->len[j] - L) > 1e-12 * L)
            j++;
        if (j == fq->n_len) {
            fq->len_mult[fq->n_len] = 0;
            fq->len[fq->n_len++] = L;
        }
        fq->len_mult[j]++;
        fq->span_len[i] = j;
    }
    for (size_t i = 0; i < fq->cell.n_bodies; i++) {
        const ft_support_body *b = &fq->cell.bodies[i];
        fq_body *qb = &fq->body[fq->n_body++];
        qb->src = b;
        qb->law = ft__law_of(&fq->laws, i);
        qb->n_f = b->n_fasteners;
        for (int j = 0; j < b->n_fasteners; j++) {
            const double xr = ft__wrap(b->x[j] - fq->x_cut, P);
            qb->node[j] = find_node(fq->node_x, fq->n_nodes, xr, tol * 2.0);
            if (qb->node[j] == (size_t)-1)
                return fail(fq, FT_ERR_INVALID, "internal error: fastener without a node");
            double arm = b->x[j] - b->x_centre;
            arm = ft__wrap(arm + P / 2.0, P) - P / 2.0;
            qb->arm[j] = arm;
            if (b->support.kind == FT_SUPPORT_RIGID)
                fq->rigid[qb->node[j]] = 1;
        }
        qb->pitch = (qb->n_f == 2 && fabs(qb->arm[1] - qb->arm[0]) > tol
                     && b->support.kind != FT_SUPPORT_RIGID && b->support.has_ballast);
    }
    return FT_OK;
}

/* The degrees of freedom (interior, constrained, boundary), the half bandwidth of the interior
 * system, whether the cell is a chain of nodes (see ft__floquet_bloch) and its wave count. */
static void number_dofs(ft_floquet *fq, double rate)
{
    size_t nint = 0;
    for (size_t i = 0; i < fq->n_nodes; i++) {
        for (int c = 0; c < 2; c++) {
            long *d = &fq->dof[2 * i + (size_t)c];
            if (i == 0)
                *d = -10 - c;
            else if (i + 1 == fq->n_nodes)
                *d = -12 - c;
            else if (c == 0 && fq->rigid[i])
                *d = -1;
            else
                *d = (long)nint++;
        }
    }
    fq->n_int = nint;
    /* Half bandwidth: spans couple neighbouring nodes, sleepers their fastener nodes. */
    long kl = 0;
    for (size_t i = 1; i + 2 < fq->n_nodes; i++) {
        long lo = fq->dof[2 * i] >= 0 ? fq->dof[2 * i] : fq->dof[2 * i + 1];
        long hi = fq->dof[2 * i + 3];
        if (hi - lo > kl)
            kl = hi - lo;
    }
    for (size_t i = 0; i < fq->n_body; i++)
        if (fq->body[i].n_f == 2) {
            const long a = fq->dof[2 * fq->body[i].node[0]];
            const long b = fq->dof[2 * fq->body[i].node[1]];
            if (a >= 0 && b >= 0 && labs(a - b) > kl)
                kl = labs(a - b);
        }
    fq->kl = (int)(kl > 1 ? kl : 1);
    fq->chain = 1;
    fq->long_cell = rate * fq->cell.period > 10.0;
    for (size_t i = 0; i < fq->n_nodes; i++)
        if (fq->rigid[i])
            fq->chain = 0;
    for (size_t i = 0; i < fq->n_body; i++)
        if (fq->body[i].n_f == 2 && fq->body[i].node[0] != fq->body[i].node[1]) {
            const size_t a = fq->body[i].node[0], b = fq->body[i].node[1];
            if ((a > b ? a - b : b - a) != 1)
                fq->chain = 0;
        }
    fq->n_waves = 2;
    for (size_t i = 0; i < fq->n_nodes; i++)
        if (fq->rigid[i])
            fq->n_waves = 1;
}

/* The per-frequency work arrays. */
static ft_status alloc_work(ft_floquet *fq)
{
    const size_t nint = fq->n_int;
    const size_t nkii = nint <= DENSE_MAX ? nint * nint : (size_t)(3 * fq->kl + 1) * nint;
    fq->Dlen = malloc(fq->n_len * 16 * sizeof *fq->Dlen);
    fq->Kii = malloc((nkii ? nkii : 1) * sizeof *fq->Kii);
    fq->Kib = malloc((nint ? nint * 4 : 1) * sizeof *fq->Kib);
    fq->ipiv = malloc((nint ? nint : 1) * sizeof *fq->ipiv);
    fq->coup = malloc(4 * fq->n_nodes * sizeof *fq->coup);
    fq->kii_scale = malloc((nint ? nint : 1) * sizeof *fq->kii_scale);
    fq->band_work = malloc((nint ? nint : 1) * (size_t)(fq->kl + 1) * sizeof *fq->band_work);
    fq->xs = fq->long_cell && nint > DENSE_MAX ? malloc(2 * nint * sizeof *fq->xs) : NULL;
    if (!fq->Dlen || !fq->Kii || !fq->Kib || !fq->ipiv || !fq->coup || !fq->kii_scale
        || !fq->band_work || (fq->long_cell && nint > DENSE_MAX && !fq->xs))
        return fail(fq, FT_ERR_NOMEM, "out of memory");
    return FT_OK;
}

/* The K_IB entries (interior row dr, boundary column dc) an assembly can reach: the rows of
 * each column between kib_lo and kib_hi (add_entry's placement; rows outside stay zero). */
static void mark_kib(ft_floquet *fq, long dr, long dc)
{
    if (dr < 0 || dc > -10)
        return;
    const size_t c = (size_t)(-10 - dc), r = (size_t)dr;
    if (r < fq->kib_lo[c])
        fq->kib_lo[c] = r;
    if (r + 1 > fq->kib_hi[c])
        fq->kib_hi[c] = r + 1;
}

/* Where a stiffness entry (dr, dc) goes: in K_II (dense column-major, or LAPACK's band
 * storage), K_IB or K_BB, and for a diagonal entry of K_II the sum its |re| + |im| goes to
 * (*scale, else NULL); NULL where it is dropped: a constrained dof (-1, a rigid support), or a
 * boundary row of an interior column (the transpose of K_IB: the system is symmetric). The
 * one placement rule of add_entry and of the dense assembly's plan (plan_assembly). */
static inline double complex *entry_slot(ft_floquet *fq, long dr, long dc, double **scale)
{
    const size_t n = fq->n_int;
    *scale = NULL;
    if (dr == -1 || dc == -1)
        return NULL;
    if (dr >= 0 && dc >= 0) {
        if (dr == dc)
            *scale = fq->kii_scale + dr;
        if (n <= DENSE_MAX)
            return fq->Kii + (size_t)dc * n + (size_t)dr; /* dense, column-major */
        const long kl = fq->kl, ldab = 3 * kl + 1;
        return fq->Kii + (size_t)dc * (size_t)ldab + (size_t)(2 * kl + dr - dc);
    }
    if (dr >= 0)
        return fq->Kib + (size_t)(-10 - dc) * n + (size_t)dr;
    if (dc < 0)
        return fq->Kbb + 4 * (-10 - dr) + (-10 - dc);
    return NULL;
}

/* The plan of the per-frequency assembly (ft_floquet.beam_c, slots, kib_lo/hi, need_det):
 * everything of it that does not depend on omega. */
static ft_status plan_assembly(ft_floquet *fq)
{
    ft__beam_plan(&fq->beam_c, &fq->cell.rail, fq->cell.continuous ? &fq->cell.foundation : NULL);
    fq->need_det = fq->chain && fq->long_cell;
    for (int c = 0; c < 4; c++) {
        fq->kib_lo[c] = fq->n_int;
        fq->kib_hi[c] = 0;
    }
    for (size_t i = 0; i + 1 < fq->n_nodes; i++)
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++)
                mark_kib(fq, fq->dof[2 * i + (size_t)r], fq->dof[2 * i + (size_t)c]);
    for (size_t i = 0; i < fq->n_body; i++)
        for (int r = 0; r < fq->body[i].n_f; r++)
            for (int c = 0; c < fq->body[i].n_f; c++)
                mark_kib(fq, fq->dof[2 * fq->body[i].node[r]], fq->dof[2 * fq->body[i].node[c]]);
    for (int c = 0; c < 4; c++)
        if (fq->kib_hi[c] < fq->kib_lo[c])
            fq->kib_lo[c] = fq->kib_hi[c] = 0;
    if (fq->n_int > DENSE_MAX)
        return FT_OK;
    const size_t ns = fq->n_nodes - 1;
    fq->slots = malloc((ns ? ns : 1) * 16 * sizeof *fq->slots);
    fq->slot_start = malloc((ns + 1) * sizeof *fq->slot_start);
    if (!fq->slots || !fq->slot_start)
        return fail(fq, FT_ERR_NOMEM, "out of memory");
    size_t m = 0;
    for (size_t i = 0; i < ns; i++) {
        fq->slot_start[i] = m;
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++) {
                fq_slot *sl = &fq->slots[m];
                sl->dst = entry_slot(fq, fq->dof[2 * i + (size_t)r], fq->dof[2 * i + (size_t)c],
                                     &sl->scale);
                sl->k = 4 * r + c;
                m += sl->dst != NULL;
            }
    }
    fq->slot_start[ns] = m;
    return FT_OK;
}

static ft_status floquet_create(ft_floquet **out, const ft_cell *cell,
                                const ft_floquet_options *opts)
{
    *out = NULL;
    ft_floquet *fq = calloc(1, sizeof *fq);
    if (!fq)
        return FT_ERR_NOMEM;
    ft_status st = ft_cell_validate(cell, fq->errmsg, sizeof fq->errmsg);
    if (st != FT_OK) {
        /* keep the message for the caller: return the object in its error state */
        *out = fq;
        return st;
    }
    st = ft_cell_copy(&fq->cell, cell);
    if (st != FT_OK) {
        free(fq);
        return st;
    }
    *out = fq;
    const double f_max = (opts && opts->f_max_hz > 0.0) ? opts->f_max_hz : 1e4;
    ft__beam beam;
    ft__beam_at(&beam, &cell->rail, cell->continuous ? &cell->foundation : NULL,
                2.0 * M_PI * f_max, 0);
    const double rate = ft__beam_max_rate(&beam);
    double gap;
    st = ft__law_table_build(&fq->laws, &fq->cell);
    if (st != FT_OK)
        return fail(fq, st, ft_errmsg());
    st = make_nodes(fq, opts, rate, f_max, &gap);
    if (st == FT_OK)
        st = place_bodies(fq);
    if (st != FT_OK)
        return st;
    number_dofs(fq, rate);
    st = alloc_work(fq);
    if (st == FT_OK)
        st = plan_assembly(fq);
    if (st != FT_OK)
        return st;
    /* A second cut, 0.29 of the free gap away from the first (poles of the two condensed
     * cells interlace), for the frequencies where this one is close to a pole. */
    const size_t n_extra = opts ? opts->n_extra_x : 0;
    if (!(opts && opts->force_cut) && n_extra == 0 && !cell->continuous) {
        ft_floquet_options ao = {.f_max_hz = f_max, .force_cut = 1,
                                 .cut_x = fq->x_cut + 0.29 * gap};
        if (ft_floquet_create(&fq->alt, &fq->cell, &ao) != FT_OK) {
            ft_floquet_destroy(fq->alt);
            fq->alt = NULL;
        }
    }
    return FT_OK;
}

/* What ft_floquet_create allocates and what one condensation costs, from the counts it uses
 * (key_positions, node_count; the interior dofs and band of number_dofs; the arrays of
 * make_nodes and alloc_work; the second cut), computed before any of it is allocated. */
ft_status ft__floquet_estimate(const ft_cell *cell, const ft_floquet_options *opts, size_t n_load,
                               ft__estimate *e)
{
    memset(e, 0, sizeof *e);
    const double f_max = (opts && opts->f_max_hz > 0.0) ? opts->f_max_hz : 1e4;
    ft__beam beam;
    ft__beam_at(&beam, &cell->rail, cell->continuous ? &cell->foundation : NULL,
                2.0 * M_PI * f_max, 0);
    const double rate = ft__beam_max_rate(&beam);
    double x_cut, gap, *fx;
    size_t u;
    const char *msg = "";
    const ft_status st = key_positions(cell, opts, &x_cut, &gap, &fx, &u, &msg);
    if (st != FT_OK)
        return st;
    const double nodes = node_count(fx, u, rate);
    /* the band: neighbouring nodes couple 3 dofs apart, a two-fastener sleeper its fasteners'
       nodes (2 dofs per node between them) */
    double kl = 3.0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        if (cell->bodies[i].n_fasteners == 2) {
            double d = fabs(cell->bodies[i].x[1] - cell->bodies[i].x[0]);
            d = fmin(d, cell->period - d);
            kl = fmax(kl, 2.0 * (span_divisions(d, rate) + (double)u));
        }
    free(fx);
    const double n_int = 2.0 * nodes, cx = (double)sizeof(double complex);
    const double dense = n_int <= DENSE_MAX;
    const double kii = dense ? n_int * n_int : (3.0 * kl + 1.0) * n_int;
    const double per_node = sizeof(double) * 3.0 + sizeof(int) + 2.0 * sizeof(long) + 4.0 * cx;
    const double per_int = 4.0 * cx + sizeof(lapack_int) + sizeof(double);
    double bytes = nodes * per_node + n_int * per_int + kii * cx
                   + n_int * (4.0 + (double)n_load) * cx /* the receptance's solutions */;
    /* complex band LU (8 real operations per multiply-add) and the 4 + n_load solves; the span
       matrices of the distinct lengths (about 400 operations each: hyperbolic functions) */
    const double lu = dense ? 8.0 * n_int * n_int * n_int / 3.0
                            : 8.0 * n_int * kl * (2.0 * kl + 1.0);
    const double solve = 8.0 * n_int * (dense ? n_int : 3.0 * kl + 1.0) * (4.0 + (double)n_load);
    double work = lu + solve + 400.0 * (double)u + 64.0 * nodes;
    const int alt = !(opts && opts->force_cut) && !(opts && opts->n_extra_x) && !cell->continuous;
    if (alt)
        bytes *= 2.0; /* the second cut (floquet_create): built whole, used near the poles */
    e->bytes = bytes;
    e->work = work;
    e->nodes = nodes;
    return FT_OK;
}

size_t ft_floquet_wave_count(const ft_floquet *fq) { return fq->n_waves; }

const double complex *ft_floquet_cut_stiffness(const ft_floquet *fq) { return fq->S; }

double ft_floquet_cut_position(const ft_floquet *fq) { return fq->x_cut; }

/* The one way to fail (status.h): NULL and the message in the thread's channel. */
ft_status ft_floquet_create(ft_floquet **out, const ft_cell *cell, const ft_floquet_options *opts)
{
    ft_floquet *fq = NULL;
    const ft_status st = floquet_create(&fq, cell, opts);
    FT__FINISH_CREATE(out, st, fq, ft_floquet_destroy);
    return st;
}

/* NULL (a plan that could not be made): the thread's last message. */
const char *ft_floquet_errmsg(const ft_floquet *fq) { return fq ? fq->errmsg : ft_errmsg(); }

void ft_floquet_destroy(ft_floquet *fq)
{
    if (!fq)
        return;
    ft_cell_free(&fq->cell);
    ft__law_table_free(&fq->laws);
    FT__FREE_ALL(fq->node_x, fq->rigid, fq->dof, fq->span_len, fq->len, fq->body, fq->Dlen, fq->Kii,
                 fq->Kib, fq->ipiv, fq->coup, fq->kii_scale, fq->band_work, fq->xs, fq->len_mult,
                 fq->sol, fq->load_dof, fq->slots, fq->slot_start);
    ft_floquet_destroy(fq->alt);
    free(fq);
}

/* ---- per-frequency assembly ------------------------------------------------------------ */

/* Add v at a place entry_slot gave (dst NULL: dropped). */
static inline void add_at(double complex *dst, double *scale, double complex v)
{
    if (!dst)
        return;
    if (scale)
        *scale += fabs(creal(v)) + fabs(cimag(v));
    *dst += v;
}

static void add_entry(ft_floquet *fq, long dr, long dc, double complex v)
{
    double *scale;
    double complex *dst = entry_slot(fq, dr, dc, &scale);
    add_at(dst, scale, v);
}

/* Condensed stiffness of one support body on its fasteners' w (2x2, row-major): springs with
 * the undamped flag of ft_spring_stiffness; a hanging sleeper has no ballast under it (k_b and
 * the pitch stiffness zero). -1 at an anti-resonance of the sleeper. */
static int body_stiffness(const fq_body *b, double omega, int undamped, double complex K[4])
{
    const ft_support *s = &b->src->support;
    /* with the support's loss law (constant, or Maxwell with the plan's fit: loss_law.h) */
    const double complex kp = ft__support_spring(s, b->law, FT_SPRING_PAD, omega, undamped);
    const double complex kb =
        s->hanging ? 0.0 : ft__support_spring(s, b->law, FT_SPRING_BALLAST, omega, undamped);
    const double complex kt =
        s->hanging ? 0.0
                   : ft__support_spring(s, b->law, FT_SPRING_BALLAST_PITCH, omega, undamped);
    return ft__body_stiffness(s, kp, kb, kt, omega, b->n_f, b->pitch, b->arm, K);
}

/* A product of many factors kept as mantissa * 2^exponent, so that the determinant of a
 * long supercell neither overflows nor underflows; one clog at the end. */
typedef struct det_acc {
    double complex m;
    long e;
} det_acc;

static inline void det_mul(det_acc *d, double complex x)
{
    d->m *= x;
    const double a = fabs(creal(d->m)) + fabs(cimag(d->m));
    if (a > 0x1p200 || (a < 0x1p-200 && a > 0.0)) {
        int e;
        frexp(a, &e);
        d->m = CMPLX(ldexp(creal(d->m), -e), ldexp(cimag(d->m), -e));
        d->e += e;
    }
}

static inline double complex det_log(const det_acc *d)
{
    return clog(d->m) + (double)d->e * M_LN2;
}

/* The interior system K_II X = B (column-major, n <= DENSE_MAX, half bandwidth kl) by the
 * shared LU (its band form: the bits of the dense one, linalg.h), with, if det is not NULL,
 * its determinant into det, and pivot_ratio = the smallest |pivot| / (sum of |contributions|
 * to its diagonal entry, scale), a measure of the cancellation that makes the matrix nearly
 * singular. -1 if singular. */
static int dense_solve(double complex *A, size_t n, size_t kl, double complex *B, size_t nrhs,
                       det_acc *det, double *scale, double *pivot_ratio)
{
    size_t piv[DENSE_MAX], prof[2 * DENSE_MAX];
    if (ft__zlu_factor_band(A, n, kl, piv, prof) != 0)
        return -1;
    double pmin = INFINITY;
    for (size_t k = 0; k < n; k++) {
        if (piv[k] != k) {
            const double t = scale[k];
            scale[k] = scale[piv[k]];
            scale[piv[k]] = t;
            if (det)
                det->m = -det->m;
        }
        const double complex u = A[k * n + k];
        if (det)
            det_mul(det, u);
        if (scale[k] > 0.0) {
            /* fmin's value (the ratio is >= +0 and ordered), without its library call */
            const double ratio = ft__mag1(u) / scale[k];
            if (ratio < pmin)
                pmin = ratio;
        }
    }
    ft__zlu_solve_band(A, n, piv, prof, B, nrhs);
    *pivot_ratio = pmin;
    return 0;
}

/* S_LR = Bm 2^Be of a long banded cell (docs/theory-bands.md, "Long supercells"): the
 * right-end columns of K_IB solved again with the band LU that zgbsv left in Kii and ipiv
 * (LAPACK's gbtrf storage: U in rows 0 .. 2 kl, the multipliers below). Their right-hand
 * sides are non-zero in the last rows only, so the back substitution above them is
 * homogeneous and can be rescaled freely: the partial solution is scaled by a power of two
 * whenever it falls below 2^-200, and the exponent is kept. Cost: one more pair of triangular
 * solves, O(n kl). */
static void scaled_coupling(ft_floquet *fq)
{
    const size_t n = fq->n_int, kl = (size_t)fq->kl, kv = 2 * kl, ldab = 3 * kl + 1;
    const double complex *AB = fq->Kii;
    double complex *x0 = fq->xs, *x1 = fq->xs + n;
    memcpy(x0, fq->Kib + 2 * n, n * sizeof *x0);
    memcpy(x1, fq->Kib + 3 * n, n * sizeof *x1);
    size_t top = n; /* rows above top are zero */
    for (size_t k = 0; k < n; k++)
        if (x0[k] != 0.0 || x1[k] != 0.0) {
            top = k;
            break;
        }
    /* forward: P and L, as zgbtrs applies them */
    for (size_t j = 0; j + 1 < n; j++) {
        const size_t l = (size_t)fq->ipiv[j] - 1;
        if (l != j) {
            double complex t = x0[l]; x0[l] = x0[j]; x0[j] = t;
            t = x1[l]; x1[l] = x1[j]; x1[j] = t;
            if (j < top && (x0[j] != 0.0 || x1[j] != 0.0))
                top = j;
        }
        if (x0[j] == 0.0 && x1[j] == 0.0)
            continue;
        const size_t lm = n - 1 - j < kl ? n - 1 - j : kl;
        for (size_t i = 1; i <= lm; i++) {
            const double complex m = AB[j * ldab + kv + i];
            x0[j + i] -= m * x0[j];
            x1[j + i] -= m * x1[j];
        }
    }
    /* backward, column by column, rescaled; stored = true value * 2^E */
    long E = 0;
    for (size_t j = n; j-- > 0;) {
        const double complex u = AB[j * ldab + kv];
        x0[j] /= u;
        x1[j] /= u;
        const size_t i0 = j > kv ? j - kv : 0;
        for (size_t i = i0; i < j; i++) {
            const double complex uij = AB[j * ldab + kv + i - j];
            x0[i] -= uij * x0[j];
            x1[i] -= uij * x1[j];
        }
        const size_t lo = top < i0 ? top : i0;
        double m = 0.0;
        for (size_t i = lo; i < j; i++)
            m = fmax(m, fmax(mag1(x0[i]), mag1(x1[i])));
        if (m > 0.0 && (m < 0x1p-200 || m > 0x1p200)) {
            int e;
            frexp(m, &e);
            for (size_t i = lo; i < j; i++) {
                x0[i] = CMPLX(ldexp(creal(x0[i]), -e), ldexp(cimag(x0[i]), -e));
                x1[i] = CMPLX(ldexp(creal(x1[i]), -e), ldexp(cimag(x1[i]), -e));
            }
            E -= e;
        }
    }
    for (int r = 0; r < 2; r++) {
        double complex a0 = 0.0, a1 = 0.0;
        for (size_t k = 0; k < n; k++) {
            a0 += fq->Kib[(size_t)r * n + k] * x0[k];
            a1 += fq->Kib[(size_t)r * n + k] * x1[k];
        }
        fq->Bm[2 * r] = -a0;
        fq->Bm[2 * r + 1] = -a1;
    }
    fq->Be = -E;
}

ft_status ft__floquet_condense(ft_floquet *fq, double omega, int undamped)
{
    const size_t n = fq->n_int;
    const int dense = n <= DENSE_MAX;
    const size_t nkii = dense ? n * n : (size_t)(3 * fq->kl + 1) * n;
    memset(fq->Kii, 0, (nkii ? nkii : 1) * sizeof *fq->Kii);
    memset(fq->Kib, 0, (n ? n * 4 : 1) * sizeof *fq->Kib);
    memset(fq->Kbb, 0, sizeof fq->Kbb);
    if (fq->need_det) /* the coupling blocks serve det(S_LR) of a long chain only */
        memset(fq->coup, 0, 4 * fq->n_nodes * sizeof *fq->coup);
    memset(fq->kii_scale, 0, (n ? n : 1) * sizeof *fq->kii_scale);
    fq->logdet_kii = 0.0;
    fq->s_omega = NAN; /* S is of no frequency until this condensation succeeds */

    ft__beam beam;
    ft__beam_eval(&beam, &fq->beam_c, omega, undamped);
    fq->cond = FT__COND_SWITCH;
    for (size_t j = 0; j < fq->n_len; j++) {
        double c;
        if (ft__span_stiffness(&beam, fq->len[j], fq->Dlen + 16 * j, &c, FT__COND_SWITCH) != 0)
            return fail(fq, FT_ERR_NUMERIC, "span at a clamped-clamped natural frequency");
        if (c < fq->cond) /* fmin: c is min(indicator, FT__COND_SWITCH), never a NaN */
            fq->cond = c;
    }
    for (size_t i = 0; i + 1 < fq->n_nodes; i++) {
        const double complex *D = fq->Dlen + 16 * fq->span_len[i];
        if (dense) {
            /* add_entry's placement, planned (plan_assembly): the same sums in the same order
             * (the entries of one span go to distinct places) */
            const fq_slot *sl = fq->slots + fq->slot_start[i];
            const fq_slot *const end = fq->slots + fq->slot_start[i + 1];
            for (; sl < end; sl++)
                add_at(sl->dst, sl->scale, D[sl->k]);
        } else {
            const long d[4] = {fq->dof[2 * i], fq->dof[2 * i + 1], fq->dof[2 * i + 2],
                               fq->dof[2 * i + 3]};
            for (int r = 0; r < 4; r++)
                for (int c = 0; c < 4; c++)
                    add_entry(fq, d[r], d[c], D[4 * r + c]);
        }
        if (fq->need_det) {
            double complex *cp = fq->coup + 4 * i;
            cp[0] += D[2]; cp[1] += D[3]; cp[2] += D[6]; cp[3] += D[7];
        }
    }
    for (size_t i = 0; i < fq->n_body; i++) {
        const fq_body *b = &fq->body[i];
        if (b->src->support.kind == FT_SUPPORT_RIGID)
            continue;
        double complex K[4];
        if (body_stiffness(b, omega, undamped, K) != 0)
            return fail(fq, FT_ERR_NUMERIC, "support at an anti-resonance (infinite stiffness)");
        for (int r = 0; r < b->n_f; r++)
            for (int c = 0; c < b->n_f; c++)
                add_entry(fq, fq->dof[2 * b->node[r]], fq->dof[2 * b->node[c]], K[2 * r + c]);
        if (fq->need_det && b->n_f == 2 && b->node[0] != b->node[1]) {
            /* w-w coupling of neighbouring fastener nodes, row = the left node */
            const int left = b->node[0] < b->node[1] ? 0 : 1;
            fq->coup[4 * b->node[left]] += K[2 * left + (1 - left)];
        }
    }

    if (undamped && fq->counting)
        ft__floquet_kii_inertia(fq); /* before the factorisation overwrites K_II */
    /* S = Kbb - Kbi Kii^{-1} Kib, with Kbi = Kib^T. */
    memcpy(fq->S, fq->Kbb, sizeof fq->S);
    if (n > 0) {
        const size_t nrhs = 4 + fq->n_load;
        if (fq->sol_cap < n * nrhs) {
            double complex *ns = realloc(fq->sol, n * nrhs * sizeof *ns);
            if (!ns)
                return fail(fq, FT_ERR_NOMEM, "out of memory");
            fq->sol = ns;
            fq->sol_cap = n * nrhs;
        }
        double complex *rhs = fq->sol;
        memcpy(rhs, fq->Kib, 4 * n * sizeof *rhs);
        memset(rhs + 4 * n, 0, fq->n_load * n * sizeof *rhs);
        for (size_t j = 0; j < fq->n_load; j++)
            rhs[(4 + j) * n + (size_t)fq->load_dof[j]] = 1.0;
        int bad;
        det_acc det = {1.0, 0};
        if (dense) {
            double ratio;
            bad = dense_solve(fq->Kii, n, (size_t)fq->kl, rhs, nrhs, fq->need_det ? &det : NULL,
                              fq->kii_scale, &ratio);
            if (!bad)
                fq->cond = fmin(fq->cond, ratio);
        } else {
            const int ldab = 3 * fq->kl + 1;
            bad = LAPACKE_zgbsv(LAPACK_COL_MAJOR, (lapack_int)n, fq->kl, fq->kl, (lapack_int)nrhs,
                                (lapack_complex_double *)fq->Kii, ldab, fq->ipiv,
                                (lapack_complex_double *)rhs, (lapack_int)n) != 0;
            for (size_t i = 0; !bad && i < n; i++) {
                det_mul(&det, fq->Kii[i * (size_t)ldab + (size_t)(2 * fq->kl)]);
                if (fq->ipiv[i] != (lapack_int)i + 1)
                    det.m = -det.m;
            }
        }
        if (!bad && fq->chain && fq->long_cell)
            fq->logdet_kii = det_log(&det);
        if (bad) {
            return fail(fq, FT_ERR_NUMERIC,
                        "the cell clamped at its cut is at a natural frequency (singular)");
        }
        /* The rows of K_IB's column r outside kib_lo .. kib_hi are zero: their terms add an
         * exact zero to the sums (acc is never -0), provided the solution is finite; where it
         * is not, S would not be either. */
        if (ft__any_nonfinite(rhs, 4 * n))
            return fail(fq, FT_ERR_NUMERIC, "non-finite cell stiffness");
        for (int r = 0; r < 4; r++) {
            /* the four sums of row r side by side, each over k in ascending order */
            double complex acc[4] = {0.0, 0.0, 0.0, 0.0};
            const double complex *kr = fq->Kib + (size_t)r * n;
            for (size_t k = fq->kib_lo[r]; k < fq->kib_hi[r]; k++)
                for (int c = 0; c < 4; c++)
                    acc[c] += kr[k] * rhs[(size_t)c * n + k];
            for (int c = 0; c < 4; c++)
                fq->S[4 * r + c] -= acc[c];
        }
    }
    /* The exact S is symmetric (reciprocity); remove the round-off asymmetry. */
    for (int r = 0; r < 4; r++)
        for (int c = r + 1; c < 4; c++) {
            const double complex v = 0.5 * (fq->S[4 * r + c] + fq->S[4 * c + r]);
            fq->S[4 * r + c] = fq->S[4 * c + r] = v;
        }
    if (ft__any_nonfinite(fq->S, 16))
        return fail(fq, FT_ERR_NUMERIC, "non-finite cell stiffness");
    fq->Be = 0;
    fq->Bm[0] = fq->S[2];
    fq->Bm[1] = fq->S[3];
    fq->Bm[2] = fq->S[6];
    fq->Bm[3] = fq->S[7];
    if (fq->long_cell) {
        double bmax = 0.0, smax = 0.0;
        for (int k = 0; k < 4; k++)
            bmax = fmax(bmax, mag1(fq->Bm[k]));
        for (int r = 0; r < 2; r++)
            for (int c = 0; c < 2; c++)
                smax = fmax(smax, fmax(mag1(fq->S[4 * r + c]), mag1(fq->S[4 * (r + 2) + c + 2])));
        if (fq->xs && bmax < 0x1p-600 * smax) {
            /* S_LR within 2^-600 of the cut stiffness: its solutions decayed through the cell
             * towards the range where doubles lose digits (2^-1022); solve again, rescaled */
            scaled_coupling(fq);
        } else if (bmax > 0.0 && bmax < 0x1p-100 * smax) {
            /* accurate but small: a power of two brings it to the scale of S, so that det(S_LR)
             * and the discriminant of the Bloch quadratic do not underflow (exact scaling) */
            int e;
            frexp(bmax / smax, &e);
            for (int k = 0; k < 4; k++)
                fq->Bm[k] = CMPLX(ldexp(creal(fq->Bm[k]), -e), ldexp(cimag(fq->Bm[k]), -e));
            fq->Be = e;
        }
    }
    fq->s_omega = omega;
    fq->s_undamped = undamped;
    return FT_OK;
}

/* The Bloch wave for one root z: lambda with |lambda| <= 1; on the unit circle (undamped
 * passing band) the root whose energy flux points to +x. */
/* The Bloch wave for one root z: lambda with |lambda| <= 1; on the unit circle (undamped
 * passing band) the root whose energy flux points to +x. A root so large that z^2 would
 * overflow is given by its logarithm: then lambda = 1/z to within |z|^-2. */
static void wave_from_z(const ft_floquet *fq, double complex z, double complex logz, int huge,
                        double omega, int undamped, ft_bloch_wave *w)
{
    w->propagating = 0;
    if (huge) {
        w->z = cabs(logz) < 700.0 ? cexp(logz) : INFINITY;
        w->mu = -logz;
        if (cimag(w->mu) <= -M_PI)
            w->mu = CMPLX(creal(w->mu), cimag(w->mu) + 2.0 * M_PI);
        if (undamped) /* z is real: its phase is 0 or pi */
            w->mu = CMPLX(creal(w->mu), fabs(cimag(w->mu)) > M_PI / 2.0 ? M_PI : 0.0);
        return;
    }
    const double complex r = csqrt((z - 2.0) * (z + 2.0));
    const double complex l1 = (z + r) / 2.0, l2 = (z - r) / 2.0;
    const double n1 = creal(l1) * creal(l1) + cimag(l1) * cimag(l1);
    const double n2 = creal(l2) * creal(l2) + cimag(l2) * cimag(l2);
    const double complex big = n1 >= n2 ? l1 : l2;
    double complex lam = 1.0 / big;
    w->z = z;
    if (undamped && cimag(z) == 0.0 && fabs(creal(z)) <= 2.0) {
        w->propagating = 1;
        lam = l1; /* on the unit circle: pick by the power entering at the left cut */
        const double complex *S = fq->S;
        const double complex B[4] = {S[2], S[3], S[6], S[7]};      /* S_LR */
        const double complex Ll[4] = {S[0], S[1], S[4], S[5]};     /* S_LL */
        const double complex Rr[4] = {S[10], S[11], S[14], S[15]}; /* S_RR */
        double complex M[4];
        for (int i = 0; i < 4; i++)
            M[i] = lam * B[i] + Ll[i] + Rr[i];
        M[0] += B[0] / lam; M[1] += B[2] / lam; M[2] += B[1] / lam; M[3] += B[3] / lam;
        double complex u0 = M[1], u1 = -M[0];
        if (mag1(M[2]) + mag1(M[3]) > mag1(M[0]) + mag1(M[1])) {
            u0 = M[3];
            u1 = -M[2];
        }
        const double complex f0 = (Ll[0] + lam * B[0]) * u0 + (Ll[1] + lam * B[1]) * u1;
        const double complex f1 = (Ll[2] + lam * B[2]) * u0 + (Ll[3] + lam * B[3]) * u1;
        /* mean power into the cell at the left cut: (1/2) Re(conj(f) . i omega u) */
        const double power = -0.5 * omega * cimag(conj(f0) * u0 + conj(f1) * u1);
        if (power < 0.0)
            lam = l2;
    }
    if (w->propagating) {
        /* mu = i arg(lambda): the imaginary part of clog, which is atan2 (glibc's clog takes
         * it so), without the real part's log1p of |lambda|^2 - 1 (dropped here) */
        double t = atan2(cimag(lam), creal(lam));
        if (t <= -M_PI) /* a negative zero imaginary part of lambda: keep (-pi, pi] */
            t = M_PI;
        w->mu = CMPLX(0.0, t);
        return;
    }
    w->mu = clog(lam);
    if (cimag(w->mu) <= -M_PI) /* a negative zero imaginary part of lambda: keep (-pi, pi] */
        w->mu = CMPLX(creal(w->mu), M_PI);
}

static int cmp_wave(const void *pa, const void *pb)
{
    const ft_bloch_wave *a = pa, *b = pb;
    const double da = -creal(a->mu), db = -creal(b->mu);
    if (da != db)
        return (da > db) - (da < db);
    return (cimag(a->mu) > cimag(b->mu)) - (cimag(a->mu) < cimag(b->mu));
}

/* The one cut rule (ft__floquet_condense_cut): near a pole of the condensed cell (cond small,
 * where its round-off grows like eps / cond) the other cut is exact to round-off. */
ft_status ft__floquet_condense_cut(ft_floquet *fq, double omega, int undamped, int counting)
{
    fq->counting = counting;
    ft_status st = ft__floquet_condense(fq, omega, undamped);
    fq->counting = 0;
    fq->on_alt = 0;
    if (fq->alt && (st != FT_OK || fq->cond < FT__COND_SWITCH)) {
        fq->alt->counting = counting;
        const ft_status sa = ft__floquet_condense(fq->alt, omega, undamped);
        fq->alt->counting = 0;
        if (sa == FT_OK && (st != FT_OK || fq->alt->cond > fq->cond)) {
            fq->on_alt = 1;
            st = FT_OK;
        }
    }
    return st;
}

ft_floquet *ft__floquet_cut(ft_floquet *fq) { return fq->on_alt ? fq->alt : fq; }

ft_status ft__floquet_cut_status(ft_floquet *fq, ft_status st)
{
    const ft_floquet *cut = ft__floquet_cut(fq);
    if (st != FT_OK && cut != fq)
        snprintf(fq->errmsg, sizeof fq->errmsg, "%s", cut->errmsg);
    return st;
}

static ft_status floquet_solve(ft_floquet *fq, double omega, int undamped, ft_bloch_wave *waves)
{
    if (!(omega > 0.0) || !isfinite(omega))
        return fail(fq, FT_ERR_INVALID, "frequency must be > 0");
    ft_status st = ft__floquet_condense_cut(fq, omega, undamped, 0);
    if (st == FT_OK)
        st = ft__floquet_bloch(ft__floquet_cut(fq), omega, undamped, waves);
    return ft__floquet_cut_status(fq, st);
}

ft_status ft_floquet_solve(ft_floquet *fq, double omega, int undamped, ft_bloch_wave *waves)
{
    return ft__publish(floquet_solve(fq, omega, undamped, waves), fq->errmsg);
}

size_t ft__floquet_node_at(const ft_floquet *fq, double x_cell)
{
    const double xr = ft__wrap(x_cell - fq->x_cut, fq->cell.period);
    size_t k = find_node(fq->node_x, fq->n_nodes, xr, 1e-9 * fq->cell.period);
    if (k == fq->n_nodes - 1)
        k = 0;
    return k;
}

/* log det(S_LR) of a chain from its coupling blocks and K_II (see ft__floquet_bloch); 0 if a
 * coupling block is singular (then *ok = 0). */
double complex ft__floquet_chain_log_det(const ft_floquet *fq, int *ok)
{
    det_acc prod = {1.0, 0};
    *ok = 1;
    for (size_t i = 0; i + 1 < fq->n_nodes; i++) {
        const double complex *cp = fq->coup + 4 * i;
        const double complex det = cp[0] * cp[3] - cp[1] * cp[2];
        if (det == 0.0) {
            *ok = 0;
            return 0.0;
        }
        det_mul(&prod, det);
    }
    return det_log(&prod) - fq->logdet_kii;
}

ft_status ft__floquet_bloch(ft_floquet *fq, double omega, int undamped, ft_bloch_wave *waves)
{
    const double complex *S = fq->S;
    /* det(lambda B + C + B^T / lambda) = a z^2 + b z + c with B = S_LR, C = S_LL + S_RR. A long
     * cell's B may be scaled, B = Bm 2^Be (Be < 0): then the quadratic is solved for
     * w = z 2^Be, whose coefficients a 2^-2Be, b 2^-Be and c are in range, and z = w 2^-Be is
     * kept as its logarithm where it is huge (lambda = 1/z). */
    const int scaled = fq->Be != 0;
    const double complex *Bv = scaled ? fq->Bm : S + 2;
    const double complex b11 = Bv[0], b12 = Bv[1];
    const double complex b21 = scaled ? fq->Bm[2] : S[6], b22 = scaled ? fq->Bm[3] : S[7];
    const double complex c11 = S[0] + S[10], c12 = S[1] + S[11], c22 = S[5] + S[15];
    const double shift = scaled ? (double)fq->Be * M_LN2 : 0.0; /* log of the scale of B */
    double complex qa = b11 * b22 - b12 * b21;
    double complex qb = b11 * c22 + c11 * b22 - c12 * (b12 + b21);
    double complex asym = (b12 - b21) * (b12 - b21);
    if (scaled)
        asym = CMPLX(ldexp(creal(asym), 2 * (int)fq->Be), ldexp(cimag(asym), 2 * (int)fq->Be));
    double complex qc = c11 * c22 - c12 * c12 - asym;
    if (undamped) { /* mathematically real: drop the round-off imaginary parts */
        qa = creal(qa);
        qb = creal(qb);
        qc = creal(qc);
    }
    double complex z[2] = {0.0, 0.0}, logz[2] = {0.0, 0.0};
    int huge[2] = {0, 0};
    size_t nz = fq->n_waves;
    if (nz == 1) {
        /* mono-coupled (rigid support): B has rank one, a = 0 */
        if (qb == 0.0)
            return fail(fq, FT_ERR_NUMERIC, "degenerate Bloch equation");
        z[0] = -qc / qb;
    } else {
        /* For a chain of nodes det(S_LR) = prod det(coupling blocks) / det(K_II) exactly
         * (the rows L+I, columns I+R of the cell matrix form a block lower-triangular
         * matrix). Taken in logarithms this keeps the strongly evanescent wave of a long
         * supercell, whose a = det(S_LR) is far below the round-off of S itself. */
        double complex loga = 0.0;
        int have_log = fq->chain && fq->long_cell && fq->n_int > 0;
        if (have_log)
            loga = ft__floquet_chain_log_det(fq, &have_log) - 2.0 * shift;
        if (have_log)
            qa = creal(loga) > -700.0 ? cexp(loga) : 0.0;
        if (undamped)
            qa = creal(qa);
        const double complex disc = qb * qb - 4.0 * qa * qc;
        double complex r;
        if (undamped && creal(disc) >= 0.0)
            r = sqrt(creal(disc));
        else
            r = csqrt(disc);
        if (creal(conj(qb) * r) < 0.0)
            r = -r;
        const double complex q = -(qb + r) / 2.0;
        if (q == 0.0 || (qa == 0.0 && !have_log))
            return fail(fq, FT_ERR_NUMERIC, "degenerate Bloch equation");
        z[0] = qc / q;
        /* log z[1] = log q - log a serves a huge root only: |q| / |a| < sqrt 2 (|re| + |im|)(q)
         * / (|re| + |im|)(a) < e^17 shows it is not (the logarithms' round-off is ~1e-15) */
        if (have_log || !(ft__mag1(q) < 1.6e7 * ft__mag1(qa))) {
            if (!have_log)
                loga = clog(qa);
            logz[1] = clog(q) - loga;
        }
        if (creal(logz[1]) > 18.0) {
            huge[1] = 1; /* |z| > 6.6e7: lambda = 1/z to 1e-15 */
        } else {
            z[1] = q / qa;
        }
        if (undamped && creal(disc) >= 0.0) {
            z[0] = creal(z[0]);
            z[1] = creal(z[1]);
        }
    }
    for (size_t i = 0; scaled && i < nz; i++) {
        /* z = w 2^-Be: exact while in range, else kept as its logarithm (lambda = 1/z) */
        logz[i] = (huge[i] ? logz[i] : clog(z[i])) - shift;
        huge[i] = creal(logz[i]) > 18.0;
        if (!huge[i])
            z[i] = CMPLX(ldexp(creal(z[i]), -(int)fq->Be), ldexp(cimag(z[i]), -(int)fq->Be));
    }
    for (size_t i = 0; i < nz; i++) {
        if (!huge[i] && (!isfinite(creal(z[i])) || !isfinite(cimag(z[i]))))
            return fail(fq, FT_ERR_NUMERIC, "a Bloch wave is not finite (overflow)");
        if (huge[i] && (!isfinite(creal(logz[i])) || !isfinite(cimag(logz[i]))))
            return fail(fq, FT_ERR_NUMERIC, "a Bloch wave is not finite (overflow)");
        wave_from_z(fq, z[i], logz[i], huge[i], omega, undamped, &waves[i]);
    }
    if (nz == 2 && cmp_wave(&waves[0], &waves[1]) > 0) {
        const ft_bloch_wave t = waves[0];
        waves[0] = waves[1];
        waves[1] = t;
    }
    return FT_OK;
}
