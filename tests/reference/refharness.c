/* tests/reference — glue between the references and the library's public API. */
#include "refharness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

ft_rail ref_ft_rail(const ref_beam *b)
{
    const ft_beam_theory beam = b->theory == REF_EB          ? FT_BEAM_EULER_BERNOULLI
                                : b->theory == REF_RAYLEIGH ? FT_BEAM_RAYLEIGH
                                                            : FT_BEAM_TIMOSHENKO;
    return (ft_rail){.beam = beam, .E = b->E, .second_moment = b->Iy, .mass = b->mass,
                     .A = b->A, .G = b->G, .kappa = b->kappa, .loss_factor = b->eta};
}

ft_support ref_ft_classic_support(void)
{
    ft_support s = ftt_chain();
    s.sleeper_pitch_inertia = 5.0;
    s.ballast_pitch.stiffness = 1e6;
    s.ballast_pitch.loss_factor = 1.0;
    return s;
}

ft_support ref_ft_pad_support(double kp, double eta, double c)
{
    return (ft_support){.kind = FT_SUPPORT_ELASTIC,
                        .pad = {.stiffness = kp, .loss_factor = eta, .damping = c}};
}

ft_support ref_ft_rigid_support(void)
{
    return (ft_support){.kind = FT_SUPPORT_RIGID};
}

cplx ref_ft_K(const ft_support *s, double omega, int undamped)
{
    if (s->kind == FT_SUPPORT_RIGID)
        return INFINITY;
    cplx kp = ref_spring(s->pad.stiffness, s->pad.loss_factor, s->pad.damping, omega, undamped);
    if (!s->has_sleeper)
        return kp;
    cplx kb = ref_spring(s->ballast.stiffness, s->ballast.loss_factor, s->ballast.damping, omega,
                         undamped);
    return ref_chain(kp, s->sleeper_mass, kb, omega, 1);
}

int ref_ft_build(ft_cell *cell, const ft_rail *rail, const ft_support *support,
                 const ft_spring *foundation, const ft_layout *layout)
{
    char err[256] = "";
    memset(cell, 0, sizeof *cell);
    ft_status st = ft_cell_build(cell, rail, support, foundation, layout, err, sizeof err);
    if (st != FT_OK) {
        printf("     ft_cell_build(%s) failed: %d %s\n", ft_layout_kind_name(layout->kind),
               (int)st, err);
        return -1;
    }
    return 0;
}

ft_layout ref_ft_classic_layout(double spacing)
{
    return (ft_layout){.kind = FT_LAYOUT_CLASSIC, .spacing = spacing};
}

int ref_ft_classic_cell(ft_cell *cell, const ref_beam *b, const ft_support *support,
                        double spacing)
{
    const ft_rail rail = ref_ft_rail(b);
    const ft_layout lay = ref_ft_classic_layout(spacing);
    return ref_ft_build(cell, &rail, support, NULL, &lay);
}

int ref_ft_sweep_solve(ft_floquet *fq, int i, int n, int undamped, double *f, double *omega,
                       ft_bloch_wave w[2])
{
    *f = ftt_logspace(10.0, 5000.0, i, n);
    *omega = 2 * REF_PI * *f;
    return ft_floquet_solve(fq, *omega, undamped, w) == FT_OK;
}

ref_sweep ref_sweep_start(ft_floquet *fq, int n, int undamped)
{
    return (ref_sweep){.fq = fq, .n = n, .undamped = undamped, .i = -1};
}

int ref_sweep_next(ref_sweep *s)
{
    while (++s->i < s->n) {
        if (ref_ft_sweep_solve(s->fq, s->i, s->n, s->undamped, &s->f, &s->omega, s->w))
            return 1;
        s->n_fail++;
    }
    return 0;
}

int ref_ft_hand_cell(ft_cell *cell, const ft_rail *rail, double period, size_t n,
                     const double *x, const ft_support *sup)
{
    memset(cell, 0, sizeof *cell);
    cell->rail = *rail;
    cell->period = period;
    cell->n_bodies = n;
    cell->bodies = calloc(n, sizeof *cell->bodies);
    if (!cell->bodies)
        return -1;
    for (size_t j = 0; j < n; j++) {
        cell->bodies[j].support = sup[j];
        cell->bodies[j].n_fasteners = 1;
        cell->bodies[j].x[0] = x[j];
        cell->bodies[j].x[1] = x[j];
        cell->bodies[j].x_centre = x[j];
    }
    char err[256] = "";
    if (ft_cell_validate(cell, err, sizeof err) != FT_OK) {
        printf("     hand-built cell invalid: %s\n", err);
        return -1;
    }
    return 0;
}

ft_floquet_options ref_ft_opts(double f_max_hz)
{
    return (ft_floquet_options){.f_max_hz = f_max_hz};
}

ft_bands_request ref_ft_bands_req(double f_min, double f_max, size_t points)
{
    return (ft_bands_request){.f_min = f_min, .f_max = f_max, .points = points, .log_spacing = 1};
}

size_t ref_ft_solve_once(const ft_cell *cell, double omega, int undamped, ft_bloch_wave w[2])
{
    ft_floquet *fq = NULL;
    ft_floquet_options opt = ref_ft_opts(0.0);
    if (ft_floquet_create(&fq, cell, &opt) != FT_OK) {
        printf("     ft_floquet_create failed: %s\n", fq ? ft_floquet_errmsg(fq) : "(null)");
        ft_floquet_destroy(fq);
        return 0;
    }
    size_t n = ft_floquet_wave_count(fq);
    if (ft_floquet_solve(fq, omega, undamped, w) != FT_OK) {
        printf("     ft_floquet_solve failed at %g rad/s: %s\n", omega, ft_floquet_errmsg(fq));
        n = 0;
    }
    ft_floquet_destroy(fq);
    return n;
}

static int cmp_body(const void *a, const void *b)
{
    double xa = *(const double *)a, xb = *(const double *)b;
    return (xa > xb) - (xa < xb);
}

int ref_ft_tm_z(const ft_cell *cell, const ref_beam *b, double omega, int undamped, cplx z[2])
{
    size_t n = cell->n_bodies;
    if (n > 64)
        return -1;
    struct { double x; cplx K; } pts[64];
    for (size_t j = 0; j < n; j++) {
        if (cell->bodies[j].n_fasteners != 1)
            return -1;
        pts[j].x = cell->bodies[j].x[0];
        pts[j].K = ref_ft_K(&cell->bodies[j].support, omega, undamped);
    }
    qsort(pts, n, sizeof pts[0], cmp_body);
    double x[64];
    cplx K[64];
    for (size_t j = 0; j < n; j++) {
        x[j] = pts[j].x;
        K[j] = pts[j].K;
    }
    ref_tm tm;
    ref_tm_init(&tm, b, undamped, omega, cell->period / (n ? (double)n : 1.0), 0.0);
    ref_m4 T;
    ref_tm_cell(&tm, cell->period, n, x, K, &T);
    return ref_tm_z(&T, z, NULL);
}

double ref_match(const cplx *got, const cplx *want, size_t n, double floor_, int *swapped)
{
    double e0 = 0.0;
    for (size_t j = 0; j < n; j++)
        e0 = fmax(e0, ref_relerr_floor(got[j], want[j], floor_));
    if (swapped)
        *swapped = 0;
    if (n == 2) {
        double e1 = fmax(ref_relerr_floor(got[0], want[1], floor_),
                         ref_relerr_floor(got[1], want[0], floor_));
        if (e1 < e0) {
            if (swapped)
                *swapped = 1;
            return e1;
        }
    }
    return e0;
}

double ref_db_per_m(cplx mu, double period)
{
    return -20.0 / log(10.0) * creal(mu) / period;
}

static const char *wave_invalid(const ft_bloch_wave *w)
{
    if (!isfinite(creal(w->mu)) || !isfinite(cimag(w->mu)))
        return "mu not finite";
    if (creal(w->mu) > 1e-12)
        return "Re mu > 0";
    if (!(cimag(w->mu) > -REF_PI && cimag(w->mu) <= REF_PI + 1e-15))
        return "Im mu outside (-pi, pi]";
    cplx z = 2.0 * ccosh(w->mu);
    if (ref_relerr_floor(w->z, z, 1.0) > 1e-9)
        return "z != 2 cosh mu";
    return NULL;
}

static int invalid_printed;

const char *ref_ft_wave_invalid(const ft_bloch_wave *w)
{
    const char *why = wave_invalid(w);
    if (why && invalid_printed < 6) {
        invalid_printed++;
        printf("     invalid wave: mu = %.17g %+.17g i, z = %.6g %+.6g i: %s\n", creal(w->mu),
               cimag(w->mu), creal(w->z), cimag(w->z), why);
    }
    return why;
}
