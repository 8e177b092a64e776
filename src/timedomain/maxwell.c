/* The Maxwell loss law of the supports in the time domain (docs/theory-time-domain.md, "The
 * causal loss law"): every spring of a support with loss_law maxwell carries, besides its
 * static stiffness k (in K), N branches, each a spring k_j = x_j k in series with a dashpot
 * k_j tau_j, acting on the spring's coordinate d = sum_r cf_r u[dof_r]. Its force obeys
 * f' + f / tau = k_j d'; the trapezoidal rule, the rule of Newmark's average acceleration,
 *
 *   f^{n+1} = a f^n + b (d^{n+1} - d^n),  a = (1 - h) / (1 + h),  b = k_j / (1 + h),
 *   h = dt / (2 tau),
 *
 * adds b to the effective stiffness (cf cf^T on the spring's dofs) and the history force
 * -(a f^n - b d^n) cf to the right-hand side. The step's transfer function is then the
 * continuous one at the warped frequency (2 / dt) tan(omega dt / 2), the same warping as the
 * rest of the scheme: the harmonic steady state is the frequency domain's at that frequency.
 * Only the runs of a plan with such springs pay for it (n_mx > 0). */
#include "timedomain/td_run.h"
#include "util/util.h"

#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* The fit of a support of the plan's cell: s is bodies[i].support, its body's first member. */
static const ft__maxwell_fit *fit_of(const ft_time_domain_plan *p, const ft_support *s)
{
    const ft_support_body *b =
        (const ft_support_body *)(const void *)((const char *)s - offsetof(ft_support_body, support));
    return ft__law_of(&p->laws, (size_t)(b - p->cell.bodies));
}

int ft__td_mx_add(ft_time_domain_plan *p, const ft_support *s, int which, const long dof[3],
                  const double cf[3], double k)
{
    if (s->loss_law != FT_LOSS_MAXWELL)
        return 0;
    const ft__maxwell_fit *fit = fit_of(p, s);
    if (!fit)
        return -1; /* not reached: ft__td_assemble fitted every Maxwell law of the cell */
    const double *x = fit->x[which == FT_SPRING_PAD ? 0 : 1];
    td_mx *grown = ft__reserve_one(p->mx, p->n_mx, &p->cap_mx, sizeof *p->mx, 16);
    if (!grown)
        return -1;
    p->mx = grown;
    td_mx *m = &p->mx[p->n_mx++];
    memset(m, 0, sizeof *m);
    for (int r = 0; r < 3; r++) {
        m->dof[r] = dof[r];
        m->cf[r] = dof[r] >= 0 ? cf[r] : 0.0;
    }
    m->nt = fit->n;
    for (int j = 0; j < m->nt; j++) {
        m->k[j] = x[j] * k;
        m->tau[j] = fit->tau[j];
    }
    return 0;
}

/* The position of (r, c) in the pattern, or nnz if absent. */
static size_t find_entry(const td_pattern *pat, long r, long c)
{
    size_t lo = pat->rp[r], hi = pat->rp[r + 1];
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (pat->ci[mid] < c)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < pat->rp[r + 1] && pat->ci[lo] == c ? lo : pat->nnz;
}

static double mx_coord(const td_mx *m, const double *u)
{
    double d = 0.0;
    for (int r = 0; r < 3; r++)
        if (m->dof[r] >= 0)
            d += m->cf[r] * u[m->dof[r]];
    return d;
}

int ft__td_mx_run_init(td_run *R, double *Ke)
{
    const ft_time_domain_plan *p = R->p;
    if (p->n_mx == 0)
        return 0;
    if (!R->mxf) { /* the first call of the run (a damping switch calls it again) */
        R->mxf = calloc(p->n_mx * FT_MAXWELL_MAX_TERMS, sizeof *R->mxf);
        R->mxa = calloc(2 * p->n_mx * FT_MAXWELL_MAX_TERMS, sizeof *R->mxa);
        R->mxd = calloc(p->n_mx, sizeof *R->mxd);
        R->mxrhs = calloc(R->n, sizeof *R->mxrhs);
    }
    if (!R->mxf || !R->mxa || !R->mxd || !R->mxrhs)
        return -1;
    R->mxb = R->mxa + p->n_mx * FT_MAXWELL_MAX_TERMS;
    for (size_t i = 0; i < p->n_mx; i++) {
        const td_mx *m = &p->mx[i];
        double bsum = 0.0;
        for (int j = 0; j < m->nt; j++) {
            const double h = R->dt / (2.0 * m->tau[j]);
            R->mxa[i * FT_MAXWELL_MAX_TERMS + (size_t)j] = (1.0 - h) / (1.0 + h);
            R->mxb[i * FT_MAXWELL_MAX_TERMS + (size_t)j] = m->k[j] / (1.0 + h);
            bsum += m->k[j] / (1.0 + h);
        }
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                if (m->dof[r] < 0 || m->dof[c] < 0)
                    continue;
                const size_t q = find_entry(&p->pat, m->dof[r], m->dof[c]);
                if (q == p->pat.nnz)
                    return -1; /* the spring's own entries are in the pattern */
                Ke[q] += bsum * m->cf[r] * m->cf[c];
            }
    }
    return 0;
}

void ft__td_mx_start(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t i = 0; i < p->n_mx; i++) {
        R->mxd[i] = mx_coord(&p->mx[i], R->u);
        for (int j = 0; j < FT_MAXWELL_MAX_TERMS; j++)
            R->mxf[i * FT_MAXWELL_MAX_TERMS + (size_t)j] = 0.0; /* relaxed at rest */
    }
}

const double *ft__td_mx_force(td_run *R, const double *f)
{
    const ft_time_domain_plan *p = R->p;
    if (p->n_mx == 0)
        return f;
    double *y = R->mxrhs;
    if (f)
        memcpy(y, f, R->n * sizeof *y);
    else
        memset(y, 0, R->n * sizeof *y);
    for (size_t i = 0; i < p->n_mx; i++) {
        const td_mx *m = &p->mx[i];
        const double *a = R->mxa + i * FT_MAXWELL_MAX_TERMS, *b = R->mxb + i * FT_MAXWELL_MAX_TERMS;
        const double *fb = R->mxf + i * FT_MAXWELL_MAX_TERMS;
        double hist = 0.0;
        for (int j = 0; j < m->nt; j++)
            hist += a[j] * fb[j] - b[j] * R->mxd[i];
        for (int r = 0; r < 3; r++)
            if (m->dof[r] >= 0)
                y[m->dof[r]] -= hist * m->cf[r];
    }
    return y;
}

void ft__td_mx_update(td_run *R)
{
    const ft_time_domain_plan *p = R->p;
    for (size_t i = 0; i < p->n_mx; i++) {
        const td_mx *m = &p->mx[i];
        const double d1 = mx_coord(m, R->u), dd = d1 - R->mxd[i];
        const double *a = R->mxa + i * FT_MAXWELL_MAX_TERMS, *b = R->mxb + i * FT_MAXWELL_MAX_TERMS;
        double *fb = R->mxf + i * FT_MAXWELL_MAX_TERMS;
        for (int j = 0; j < m->nt; j++)
            fb[j] = a[j] * fb[j] + b[j] * dd;
        R->mxd[i] = d1;
    }
}

double ft__td_ballast_force(const td_run *R, const td_sup *sp, int at_rest)
{
    const double z = R->u[sp->dof];
    if (at_rest)
        return sp->k * z;
    double F = sp->k * z + (sp->c_visc + sp->k_loss / R->wref) * ft__td_velocity(R, sp->dof);
    if (sp->mx >= 0 && R->mxf) {
        /* the branches carry the law's loss (and its stiffening): a force of k z + c z' alone
         * would leave out all of it (sp->k_loss is 0 under a Maxwell law) */
        const td_mx *m = &R->p->mx[sp->mx];
        const double *fb = R->mxf + (size_t)sp->mx * FT_MAXWELL_MAX_TERMS;
        for (int j = 0; j < m->nt; j++)
            F += fb[j];
    }
    return F;
}

void ft__td_mx_run_free(td_run *R)
{
    free(R->mxf);
    free(R->mxa);
    free(R->mxd);
    free(R->mxrhs);
    R->mxf = R->mxa = R->mxb = R->mxd = R->mxrhs = NULL;
}
