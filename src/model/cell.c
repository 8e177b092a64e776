/* The periodic cell: layouts reduced to support bodies in one period. */
#include "floqtrack/model.h"
#include "model/loss_law.h"
#include "model/model_internal.h"
#include "util/util.h"
#include "util/error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

double complex ft_spring_stiffness(const ft_spring *spring, double omega, int undamped)
{
    if (undamped)
        return spring->stiffness;
    return spring->stiffness * (1.0 + I * spring->loss_factor) + I * omega * spring->damping;
}

double complex ft__support_point_stiffness(const ft_support *s, const ft__maxwell_fit *fit,
                                           double omega)
{
    if (s->kind == FT_SUPPORT_RIGID)
        return INFINITY;
    const double complex kp = ft__support_spring(s, fit, FT_SPRING_PAD, omega, 0);
    if (!s->has_ballast)
        return kp;
    const double complex kb =
        s->hanging ? 0.0 : ft__support_spring(s, fit, FT_SPRING_BALLAST, omega, 0);
    const double ms = s->has_sleeper ? s->sleeper_mass : 0.0;
    const double complex lower = kb - omega * omega * ms;
    if (lower == 0.0 && kp == 0.0)
        return 0.0;
    return kp * lower / (kp + lower);
}

double complex ft_support_point_stiffness(const ft_support *s, double omega)
{
    ft__maxwell_fit fit;
    if (s->kind != FT_SUPPORT_RIGID && s->loss_law == FT_LOSS_MAXWELL
        && ft__maxwell_fit_support(s, &fit, NULL, 0) != FT_OK)
        return NAN;
    return ft__support_point_stiffness(s, s->loss_law == FT_LOSS_MAXWELL ? &fit : NULL, omega);
}

int ft__body_stiffness(const ft_support *s, double complex kp, double complex kb,
                       double complex kt, double omega, int n_f, int pitch, const double arm[2],
                       double complex K[4])
{
    K[0] = kp; K[1] = 0.0; K[2] = 0.0; K[3] = kp;
    if (!s->has_ballast)
        return 0;
    const double w2 = omega * omega;
    const double ms = s->has_sleeper ? s->sleeper_mass : 0.0;
    /* Sleeper dofs (z, theta); pad i couples w_i to z + arm_i theta. */
    const double complex Kzz = kb + (double)n_f * kp - w2 * ms;
    double complex V[2][2] = {{-kp, 0.0}, {-kp, 0.0}}; /* V[i][j]: rail i, sleeper dof j */
    if (!pitch) {
        if (Kzz == 0.0)
            return -1;
        for (int i = 0; i < n_f; i++)
            for (int j = 0; j < n_f; j++)
                K[2 * i + j] -= V[i][0] * V[j][0] / Kzz;
        return 0;
    }
    const double a0 = arm[0], a1 = arm[1];
    const double J = s->has_sleeper ? s->sleeper_pitch_inertia : 0.0;
    const double complex Kzt = kp * (a0 + a1);
    const double complex Ktt = kt + kp * (a0 * a0 + a1 * a1) - w2 * J;
    V[0][1] = -kp * a0;
    V[1][1] = -kp * a1;
    const double complex det = Kzz * Ktt - Kzt * Kzt;
    if (det == 0.0)
        return -1;
    const double complex inv[2][2] = {{Ktt / det, -Kzt / det}, {-Kzt / det, Kzz / det}};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double complex acc = 0.0;
            for (int p = 0; p < 2; p++)
                for (int q = 0; q < 2; q++)
                    acc += V[i][p] * inv[p][q] * V[j][q];
            K[2 * i + j] -= acc;
        }
    return 0;
}

/* The words of the study format (docs/study-format.md), in enum order. */
static const char *const beam_names[] = {"euler-bernoulli", "rayleigh", "timoshenko"};
static const char *const support_kind_names[] = {"elastic", "rigid"};
static const char *const loss_law_names[] = {"constant", "maxwell"};
static const char *const layout_names[] = {"classic",         "bi-periodic", "v-shaped",
                                           "double-fastener", "custom",      "continuous"};
FT__ENUM_NAMES(ft_beam_theory, ft_beam_theory, beam_names)
FT__ENUM_NAMES(ft_support_kind, ft_support_kind, support_kind_names)
FT__ENUM_NAMES(ft_loss_law, ft_loss_law, loss_law_names)
FT__ENUM_NAMES(ft_layout_kind, ft_layout_kind, layout_names)

/* The defaults of ft_layout, here only (model.h): a standard-gauge track (1.5 m between the
 * rails' fastenings) and a 1 m reference period for a continuous foundation. */
#define LAYOUT_GAUGE_DEFAULT 1.5
#define LAYOUT_PERIOD_DEFAULT 1.0

void ft_layout_defaults(ft_layout *layout, ft_layout_kind kind)
{
    memset(layout, 0, sizeof *layout);
    layout->kind = kind;
    if (kind == FT_LAYOUT_VSHAPED)
        layout->gauge = LAYOUT_GAUGE_DEFAULT;
    if (kind == FT_LAYOUT_CONTINUOUS)
        layout->period = LAYOUT_PERIOD_DEFAULT;
}

static int cmp_body(const void *pa, const void *pb)
{
    const ft_support_body *a = pa, *b = pb;
    return (a->x_centre > b->x_centre) - (a->x_centre < b->x_centre);
}

void ft__rail_props_get(const ft_rail *rail, ft__rail_props *props)
{
    props->EI = rail->E * rail->second_moment;
    props->rhoA = rail->mass;
    props->kGA = rail->beam == FT_BEAM_TIMOSHENKO ? rail->kappa * rail->G * rail->A : 0.0;
    props->EA = rail->beam != FT_BEAM_EULER_BERNOULLI ? rail->E * rail->A : 0.0;
    props->rhoI = rail->beam != FT_BEAM_EULER_BERNOULLI ? rail->mass / rail->A * rail->second_moment
                                                        : 0.0;
}

double ft__wrap(double x, double period)
{
    double r = fmod(x, period);
    if (r < 0.0)
        r += period;
    if (r >= period)
        r = 0.0;
    return r;
}

/* Add a body with one fastener at x, or two at x_c -/+ gap/2. */
static void put_body(ft_cell *cell, const ft_support *s, double x_c, double gap, int two)
{
    ft_support_body *b = &cell->bodies[cell->n_bodies++];
    memset(b, 0, sizeof *b);
    b->support = *s;
    b->x_centre = x_c;
    if (two) {
        b->n_fasteners = 2;
        b->x[0] = x_c - gap / 2.0;
        b->x[1] = x_c + gap / 2.0;
        /* A pitch stiffness of zero means: the ballast acts as two springs under the
         * fasteners, k_pitch = k_b gap^2 / 4 (docs/study-format.md). */
        if (s->has_ballast && s->ballast_pitch.stiffness == 0.0 && s->ballast_pitch.damping == 0.0) {
            b->support.ballast_pitch.stiffness = s->ballast.stiffness * gap * gap / 4.0;
            b->support.ballast_pitch.loss_factor = s->ballast.loss_factor;
            b->support.ballast_pitch.damping = s->ballast.damping * gap * gap / 4.0;
        }
    } else {
        b->n_fasteners = 1;
        b->x[0] = x_c;
    }
}

ft_status ft_cell_build(ft_cell *cell, const ft_rail *rail, const ft_support *support,
                        const ft_spring *foundation, const ft_layout *layout,
                        char *err, size_t errlen)
{
    memset(cell, 0, sizeof *cell);
    if (!rail || !layout) {
        SET_ERR("ft_cell_build: rail and layout are required");
        return FT_ERR_INVALID;
    }
    cell->rail = *rail;
    size_t n = 0;
    switch (layout->kind) {
    case FT_LAYOUT_CLASSIC: n = 1; cell->period = layout->spacing; break;
    case FT_LAYOUT_BIPERIODIC:
        n = 2; cell->period = layout->spacings[0] + layout->spacings[1]; break;
    case FT_LAYOUT_VSHAPED: n = 2; cell->period = 2.0 * layout->spacing; break;
    case FT_LAYOUT_DOUBLE_FASTENER: n = 1; cell->period = layout->spacing; break;
    case FT_LAYOUT_CUSTOM: n = layout->n_custom; cell->period = layout->period; break;
    case FT_LAYOUT_CONTINUOUS:
        n = 0; cell->period = layout->period > 0.0 ? layout->period : LAYOUT_PERIOD_DEFAULT; break;
    default:
        SET_ERR("unknown layout kind %d", (int)layout->kind);
        return FT_ERR_INVALID;
    }
    if (!(cell->period > 0.0) || !isfinite(cell->period)) {
        SET_ERR("layout: the period must be > 0 (got %g)", cell->period);
        return FT_ERR_INVALID;
    }
    if (layout->kind == FT_LAYOUT_CONTINUOUS) {
        if (!foundation) {
            SET_ERR("a continuous layout needs a foundation");
            return FT_ERR_INVALID;
        }
        cell->continuous = 1;
        cell->foundation = *foundation;
        return ft_cell_validate(cell, err, errlen);
    }
    if (n == 0) {
        SET_ERR("layout: at least one support is needed");
        return FT_ERR_INVALID;
    }
    if (layout->kind != FT_LAYOUT_CUSTOM && !support) {
        SET_ERR("layout %s needs a support", ft_layout_kind_name(layout->kind));
        return FT_ERR_INVALID;
    }
    cell->bodies = calloc(n, sizeof *cell->bodies);
    if (!cell->bodies)
        return FT_ERR_NOMEM;

    switch (layout->kind) {
    case FT_LAYOUT_CLASSIC:
        put_body(cell, support, 0.0, 0.0, 0);
        break;
    case FT_LAYOUT_BIPERIODIC:
        put_body(cell, support, 0.0, 0.0, 0);
        put_body(cell, support, layout->spacings[0], 0.0, 0);
        break;
    case FT_LAYOUT_VSHAPED: {
        /* Sleepers skewed alternately by +-angle: on one rail the crossings sit at
         * +-(gauge/2) tan(angle) from the sleeper centres, so the rail sees the spacings
         * s - gauge tan(angle) and s + gauge tan(angle). */
        const double shift = 0.5 * layout->gauge * tan(layout->angle_deg * M_PI / 180.0);
        put_body(cell, support, shift, 0.0, 0);
        put_body(cell, support, layout->spacing - shift, 0.0, 0);
        break;
    }
    case FT_LAYOUT_DOUBLE_FASTENER:
        put_body(cell, support, 0.0, layout->fastener_gap, 1);
        break;
    case FT_LAYOUT_CUSTOM:
        for (size_t i = 0; i < n; i++)
            put_body(cell, &layout->custom[i].support, layout->custom[i].x, 0.0, 0);
        break;
    default:
        break;
    }
    for (size_t i = 0; i < cell->n_bodies; i++) {
        ft_support_body *b = &cell->bodies[i];
        for (int k = 0; k < b->n_fasteners; k++)
            b->x[k] = ft__wrap(b->x[k], cell->period);
        b->x_centre = ft__wrap(b->x_centre, cell->period);
    }
    qsort(cell->bodies, cell->n_bodies, sizeof *cell->bodies, cmp_body);
    ft_status st = ft_cell_validate(cell, err, errlen);
    if (st != FT_OK)
        ft_cell_free(cell);
    return st;
}

ft_status ft_cell_copy(ft_cell *dst, const ft_cell *src)
{
    *dst = *src;
    dst->bodies = NULL;
    if (src->n_bodies) {
        dst->bodies = malloc(src->n_bodies * sizeof *dst->bodies);
        if (!dst->bodies) {
            dst->n_bodies = 0;
            return FT_ERR_NOMEM;
        }
        memcpy(dst->bodies, src->bodies, src->n_bodies * sizeof *dst->bodies);
    }
    return FT_OK;
}

void ft_cell_free(ft_cell *cell)
{
    if (!cell)
        return;
    free(cell->bodies);
    cell->bodies = NULL;
    cell->n_bodies = 0;
}

static int spring_ok(const ft_spring *s)
{
    return s->stiffness > 0.0 && isfinite(s->stiffness) && s->loss_factor >= 0.0
           && isfinite(s->loss_factor) && s->damping >= 0.0 && isfinite(s->damping);
}

static int pos(double v) { return v > 0.0 && isfinite(v); }

/* The support's loss law is usable: the constant law, or a Maxwell law with 1 ..
 * FT_MAXWELL_MAX_TERMS branches over a band 0 < f_lo < f_hi (its fit is made, and checked, by
 * the plans that read it: loss_law.h). */
static int law_ok(const ft_support *s)
{
    if (s->loss_law == FT_LOSS_CONSTANT)
        return 1;
    return s->loss_law == FT_LOSS_MAXWELL && s->maxwell_terms >= 1
           && s->maxwell_terms <= FT_MAXWELL_MAX_TERMS && pos(s->maxwell_band_hz[0])
           && isfinite(s->maxwell_band_hz[1]) && s->maxwell_band_hz[1] > s->maxwell_band_hz[0];
}

ft_status ft_cell_validate(const ft_cell *cell, char *err, size_t errlen)
{
    const ft_rail *r = &cell->rail;
    if (!pos(r->E) || !pos(r->second_moment) || !pos(r->mass)) {
        SET_ERR("rail: E, I and mass must be > 0");
        return FT_ERR_INVALID;
    }
    if (r->beam != FT_BEAM_EULER_BERNOULLI && !pos(r->A)) {
        SET_ERR("rail: A must be > 0 for a %s beam", ft_beam_theory_name(r->beam));
        return FT_ERR_INVALID;
    }
    if (r->beam == FT_BEAM_TIMOSHENKO && (!pos(r->G) || !pos(r->kappa))) {
        SET_ERR("rail: G and kappa must be > 0 for a timoshenko beam");
        return FT_ERR_INVALID;
    }
    if (!(r->loss_factor >= 0.0) || !isfinite(r->loss_factor)) {
        SET_ERR("rail: loss_factor must be >= 0");
        return FT_ERR_INVALID;
    }
    if (!pos(cell->period)) {
        SET_ERR("the period must be > 0");
        return FT_ERR_INVALID;
    }
    if (cell->continuous) {
        if (!spring_ok(&cell->foundation)) {
            SET_ERR("foundation: stiffness_per_m must be > 0 and damping >= 0");
            return FT_ERR_INVALID;
        }
        return FT_OK;
    }
    if (cell->n_bodies == 0) {
        SET_ERR("the cell has no support");
        return FT_ERR_INVALID;
    }
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support_body *b = &cell->bodies[i];
        const ft_support *s = &b->support;
        if (b->n_fasteners < 1 || b->n_fasteners > 2) {
            SET_ERR("support %zu: 1 or 2 fasteners expected", i);
            return FT_ERR_INVALID;
        }
        for (int k = 0; k < b->n_fasteners; k++)
            if (!(b->x[k] >= 0.0 && b->x[k] < cell->period)) {
                SET_ERR("support %zu: fastener at %g m outside the period [0, %g)", i, b->x[k],
                        cell->period);
                return FT_ERR_INVALID;
            }
        if (s->kind == FT_SUPPORT_RIGID)
            continue;
        if (!spring_ok(&s->pad)) {
            SET_ERR("support %zu: pad stiffness must be > 0, loss factor and damping >= 0", i);
            return FT_ERR_INVALID;
        }
        if (s->has_sleeper && !s->has_ballast) {
            SET_ERR("support %zu: a sleeper needs a ballast under it", i);
            return FT_ERR_INVALID;
        }
        if (s->has_sleeper && (!pos(s->sleeper_mass) || !(s->sleeper_pitch_inertia >= 0.0))) {
            SET_ERR("support %zu: sleeper mass must be > 0 and pitch inertia >= 0", i);
            return FT_ERR_INVALID;
        }
        if (s->hanging && !(s->has_sleeper && s->has_ballast)) {
            SET_ERR("support %zu: only a sleeper on ballast can hang", i);
            return FT_ERR_INVALID;
        }
        if (s->has_ballast && !spring_ok(&s->ballast)) {
            SET_ERR("support %zu: ballast stiffness must be > 0, loss factor and damping >= 0", i);
            return FT_ERR_INVALID;
        }
        if (!law_ok(s)) {
            SET_ERR("support %zu: the loss law is not usable (a Maxwell law needs 1 .. %d terms "
                    "and a band 0 < f_lo < f_hi)", i, FT_MAXWELL_MAX_TERMS);
            return FT_ERR_INVALID;
        }
        if (s->has_ballast && (!(s->ballast_pitch.stiffness >= 0.0)
                               || !(s->ballast_pitch.damping >= 0.0))) {
            SET_ERR("support %zu: ballast pitch stiffness must be >= 0", i);
            return FT_ERR_INVALID;
        }
    }
    return FT_OK;
}

/* The fasteners of all the bodies of the cell. */
static size_t fastener_count(const ft_cell *cell)
{
    size_t n = 0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        n += (size_t)cell->bodies[i].n_fasteners;
    return n;
}

size_t ft_cell_span_lengths(const ft_cell *cell, double *spans, size_t max_spans)
{
    if (cell->continuous || cell->n_bodies == 0)
        return 0;
    const size_t nx = fastener_count(cell);
    double *x = malloc(nx * sizeof *x);
    double *gaps = malloc(nx * sizeof *gaps);
    if (!x || !gaps) {
        free(x);
        free(gaps);
        return 0;
    }
    size_t k = 0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        for (int j = 0; j < cell->bodies[i].n_fasteners; j++)
            x[k++] = cell->bodies[i].x[j];
    qsort(x, nx, sizeof *x, ft__cmp_double);
    const double tol = 1e-12 * cell->period;
    /* merge fasteners at the same position (a double-fastener sleeper with zero gap) */
    size_t m = 0;
    for (size_t i = 0; i < nx; i++)
        if (m == 0 || x[i] - x[m - 1] > tol)
            x[m++] = x[i];
    for (size_t i = 0; i < m; i++)
        gaps[i] = (i + 1 < m) ? x[i + 1] - x[i] : cell->period - x[i] + x[0];
    qsort(gaps, m, sizeof *gaps, ft__cmp_double);
    size_t out = 0;
    for (size_t i = 0; i < m; i++) {
        if (out > 0 && gaps[i] - spans[out - 1] <= 1e-9 * gaps[i])
            continue;
        if (out == max_spans)
            break;
        spans[out++] = gaps[i];
    }
    free(x);
    free(gaps);
    return out;
}

double ft_cell_longest_span(const ft_cell *cell)
{
    if (cell->continuous || cell->n_bodies == 0)
        return 0.0;
    const size_t nx = fastener_count(cell) + 1;
    double *spans = malloc(nx * sizeof *spans);
    /* every distinct span fits: there are at most as many as fasteners */
    const size_t ns = spans ? ft_cell_span_lengths(cell, spans, nx) : 0;
    const double longest = ns ? spans[ns - 1] : 0.0;
    free(spans);
    return longest;
}

double ft_pinned_pinned_hz(const ft_rail *rail, double span, int n)
{
    const double k = n * M_PI / span;
    ft__rail_props rp;
    ft__rail_props_get(rail, &rp);
    const double EI = rp.EI, m = rp.rhoA, rhoI = rp.rhoI, kGA = rp.kGA;
    double w2;
    switch (rail->beam) {
    case FT_BEAM_EULER_BERNOULLI:
        w2 = EI * k * k * k * k / m;
        break;
    case FT_BEAM_RAYLEIGH: {
        /* EI k^4 = (rho A + rho I k^2) omega^2 */
        w2 = EI * k * k * k * k / (m + rhoI * k * k);
        break;
    }
    default: {
        /* rhoA rhoI w^4 - (kGA rhoI k^2 + rhoA EI k^2 + rhoA kGA) w^2 + kGA EI k^4 = 0,
         * lower root taken in the cancellation-free form 2 c / (b + sqrt(b^2 - 4 a c)). */
        const double a = m * rhoI;
        const double b = kGA * rhoI * k * k + m * EI * k * k + m * kGA;
        const double c = kGA * EI * k * k * k * k;
        w2 = 2.0 * c / (b + sqrt(b * b - 4.0 * a * c));
        break;
    }
    }
    return sqrt(w2) / (2.0 * M_PI);
}
