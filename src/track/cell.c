/* The two-rail cell: layouts reduced to sleepers in one period, their rail seats, checks of
 * the geometry (docs/theory-two-rail.md, "The model"). */
#include "floqtrack/track.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "track/track_internal.h"
#include "util/util.h"
#include "util/error.h"

/* the message into err and into the thread's channel (util/error.h) */
#define SET_ERR(...) ft__set_err(err, errlen, __VA_ARGS__)

#define DEFAULT_GAUGE 1.5

/* The name of entry k of a table of n names, or "unknown". */
static const char *name_of(const char *const *names, size_t n, int k)
{
    return k >= 0 && (size_t)k < n ? names[k] : "unknown";
}

const char *ft_sleeper_model_name(ft_sleeper_model model)
{
    static const char *const names[] = {"rigid", "beam"};
    return name_of(names, sizeof names / sizeof names[0], (int)model);
}

const char *ft_wave_family_name(ft_wave_family family)
{
    static const char *const names[] = {"mixed", "symmetric", "antisymmetric"};
    return name_of(names, sizeof names / sizeof names[0], (int)family);
}

const char *ft_track_load_kind_name(ft_track_load_kind kind)
{
    static const char *const names[] = {"rail0", "rail1", "in-phase", "out-of-phase"};
    return name_of(names, sizeof names / sizeof names[0], (int)kind);
}

void ft_track_defaults(ft_track *track)
{
    memset(track, 0, sizeof *track);
    track->gauge = DEFAULT_GAUGE;
}

static int pos(double v) { return v > 0.0 && isfinite(v); }

/* A spring with stiffness > 0 (>= 0 if zero_ok), loss factor and damping >= 0, all finite. */
static int spring_ok(const ft_spring *s, int zero_ok)
{
    const int k = zero_ok ? (s->stiffness >= 0.0 && isfinite(s->stiffness)) : pos(s->stiffness);
    return k && s->loss_factor >= 0.0 && isfinite(s->loss_factor) && s->damping >= 0.0
           && isfinite(s->damping);
}

ft_status ft_sleeper_from_half(const ft_support *half, double length, ft_sleeper *out,
                               char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (!half || half->kind != FT_SUPPORT_ELASTIC || !half->has_sleeper || !half->has_ballast) {
        SET_ERR("support: a half-sleeper on ballast is needed to make a two-rail sleeper");
        return FT_ERR_INVALID;
    }
    if (!pos(length)) {
        SET_ERR("track.sleeper.length: must be > 0 (got %g)", length);
        return FT_ERR_INVALID;
    }
    out->model = FT_SLEEPER_RIGID;
    out->length = length;
    out->mass = 2.0 * half->sleeper_mass;
    out->pitch_inertia = 2.0 * half->sleeper_pitch_inertia;
    out->n_bed = 1;
    out->bed[0].from = -0.5 * length;
    out->bed[0].to = 0.5 * length;
    /* per metre: the whole ballast 2 kb spread evenly over the length */
    out->bed[0].modulus.stiffness = 2.0 * half->ballast.stiffness / length;
    out->bed[0].modulus.loss_factor = half->ballast.loss_factor;
    out->bed[0].modulus.damping = 2.0 * half->ballast.damping / length;
    out->ballast_pitch.stiffness = 2.0 * half->ballast_pitch.stiffness;
    out->ballast_pitch.loss_factor = half->ballast_pitch.loss_factor;
    out->ballast_pitch.damping = 2.0 * half->ballast_pitch.damping;
    out->hanging = half->hanging;
    return FT_OK;
}

/* The bed modulus of a zone with the under-sleeper pad in series: k_u k_b / (k_u + k_b). */
static double complex zone_modulus(const ft_sleeper *s, size_t z, double omega, int undamped)
{
    const double complex kb = ft_spring_stiffness(&s->bed[z].modulus, omega, undamped);
    if (!s->has_usp)
        return kb;
    const double complex ku = ft_spring_stiffness(&s->usp, omega, undamped);
    return (ku + kb) == 0.0 ? 0.0 : ku * kb / (ku + kb);
}

void ft_sleeper_bed_moments(const ft_sleeper *s, double omega, int undamped,
                            double complex mom[3])
{
    mom[0] = mom[1] = mom[2] = 0.0;
    if (s->hanging)
        return;
    for (size_t z = 0; z < s->n_bed; z++) {
        const double a = s->bed[z].from, b = s->bed[z].to;
        const double complex k = zone_modulus(s, z, omega, undamped);
        mom[0] += k * (b - a);
        mom[1] += k * (b * b - a * a) / 2.0;
        mom[2] += k * (b * b * b - a * a * a) / 3.0;
    }
}

/* Checks of one sleeper; prefix is its key path ("track.sleeper", "track.custom[2]"). */
static ft_status check_sleeper(const ft_sleeper *s, const char *prefix, char *err, size_t errlen)
{
    if (s->model != FT_SLEEPER_RIGID && s->model != FT_SLEEPER_BEAM) {
        SET_ERR("%s.model: unknown sleeper model %d (expected rigid or beam)", prefix, (int)s->model);
        return FT_ERR_INVALID;
    }
    if (!pos(s->length)) {
        SET_ERR("%s.length: must be > 0 (got %g)", prefix, s->length);
        return FT_ERR_INVALID;
    }
    if (!pos(s->mass)) {
        SET_ERR("%s.mass: must be > 0 (got %g)", prefix, s->mass);
        return FT_ERR_INVALID;
    }
    if (!(s->roll_inertia >= 0.0 && isfinite(s->roll_inertia))
        || !(s->pitch_inertia >= 0.0 && isfinite(s->pitch_inertia))) {
        SET_ERR("%s: roll_inertia and pitch_inertia must be >= 0", prefix);
        return FT_ERR_INVALID;
    }
    if (s->model == FT_SLEEPER_BEAM) {
        if (!pos(s->E) || !pos(s->second_moment)) {
            SET_ERR("%s: a beam sleeper needs E > 0 and I > 0", prefix);
            return FT_ERR_INVALID;
        }
        if (s->beam != FT_BEAM_EULER_BERNOULLI && !pos(s->A)) {
            SET_ERR("%s.A: must be > 0 for a %s sleeper", prefix, ft_beam_theory_name(s->beam));
            return FT_ERR_INVALID;
        }
        if (s->beam == FT_BEAM_TIMOSHENKO && (!pos(s->G) || !pos(s->kappa))) {
            SET_ERR("%s: G and kappa must be > 0 for a timoshenko sleeper", prefix);
            return FT_ERR_INVALID;
        }
        if (!(s->loss_factor >= 0.0 && isfinite(s->loss_factor))) {
            SET_ERR("%s.loss_factor: must be >= 0", prefix);
            return FT_ERR_INVALID;
        }
    }
    const double h = 0.5 * s->length, tol = 1e-12 * s->length;
    if (s->n_bed < 1 || s->n_bed > FT_BED_MAX_ZONES) {
        SET_ERR("%s.ballast: 1 to %d zones expected (got %zu)", prefix, FT_BED_MAX_ZONES, s->n_bed);
        return FT_ERR_INVALID;
    }
    for (size_t z = 0; z < s->n_bed; z++) {
        const ft_bed_zone *b = &s->bed[z];
        if (!(b->from >= -h - tol && b->to <= h + tol && b->from < b->to)) {
            SET_ERR("%s.ballast.zones[%zu]: [%g, %g] m must lie on the sleeper, from < to "
                    "(expected within [-%g, %g])", prefix, z, b->from, b->to, h, h);
            return FT_ERR_INVALID;
        }
        if (!spring_ok(&b->modulus, 0)) {
            SET_ERR("%s.ballast.zones[%zu].stiffness_per_m: must be > 0, loss factor and damping "
                    ">= 0", prefix, z);
            return FT_ERR_INVALID;
        }
        for (size_t o = 0; o < z; o++)
            if (b->from < s->bed[o].to - tol && s->bed[o].from < b->to - tol) {
                SET_ERR("%s.ballast.zones[%zu]: overlaps zone %zu", prefix, z, o);
                return FT_ERR_INVALID;
            }
    }
    if (s->has_usp && !spring_ok(&s->usp, 0)) {
        SET_ERR("%s.usp.stiffness_per_m: must be > 0, loss factor and damping >= 0", prefix);
        return FT_ERR_INVALID;
    }
    if (!spring_ok(&s->ballast_pitch, 1)) {
        SET_ERR("%s.ballast.pitch_stiffness: must be >= 0", prefix);
        return FT_ERR_INVALID;
    }
    const ft_crack *c = &s->crack;
    if (c->present) {
        if (s->model != FT_SLEEPER_BEAM) {
            SET_ERR("%s.crack: a crack needs a beam sleeper (model: beam)", prefix);
            return FT_ERR_INVALID;
        }
        if (!(fabs(c->position) < h - tol)) {
            SET_ERR("%s.crack.position: %g m is outside the sleeper (expected |y| < %g)", prefix,
                    c->position, h);
            return FT_ERR_INVALID;
        }
        if (!(c->rotational.stiffness >= 0.0) || !(c->rotational.loss_factor >= 0.0)
            || !isfinite(c->rotational.loss_factor) || !(c->rotational.damping >= 0.0)
            || !isfinite(c->rotational.damping)) {
            SET_ERR("%s.crack.rotational_stiffness: must be >= 0 (0: a hinge; intact: no crack)",
                    prefix);
            return FT_ERR_INVALID;
        }
        if (c->shear_flexible && !spring_ok(&c->shear, 1)) {
            SET_ERR("%s.crack.shear_stiffness: must be >= 0 and finite", prefix);
            return FT_ERR_INVALID;
        }
    }
    return FT_OK;
}

/* Rail-seat positions along a sleeper, and checks that they fit it and miss its crack. */
static ft_status place_seats(ft_track_sleeper *t, double gauge, double offset, const char *prefix,
                             char *err, size_t errlen)
{
    const double c = cos(t->angle_deg * M_PI / 180.0);
    const double h = 0.5 * t->body.length;
    for (int r = 0; r < 2; r++) {
        t->y_seat[r] = offset + (r == 0 ? -0.5 : 0.5) * gauge / c;
        if (!(fabs(t->y_seat[r]) < h)) {
            if (offset == 0.0)
                SET_ERR("track.gauge: %g m does not fit the sleeper (rail seats at -/+%g m along "
                        "it, beyond its ends at -/+%g m; expected gauge < length cos(angle) = %g)",
                        gauge, 0.5 * gauge / c, h, t->body.length * c);
            else
                SET_ERR("track.offset: the rail seat of rail %d at y = %g m lies beyond the "
                        "sleeper's ends (expected |y| < %g)", r, t->y_seat[r], h);
            return FT_ERR_INVALID;
        }
        if (t->body.crack.present
            && fabs(t->y_seat[r] - t->body.crack.position) <= 1e-9 * t->body.length) {
            SET_ERR("%s.crack.position: on the rail seat of rail %d (expected a crack beside the "
                    "seat)", prefix, r);
            return FT_ERR_INVALID;
        }
    }
    return FT_OK;
}

/* The sleeper's bed made explicit (n_bed 0: one zone over the whole length). */
static void normalise_bed(ft_sleeper *s)
{
    if (s->n_bed == 0) {
        s->n_bed = 1;
        s->bed[0].from = -0.5 * s->length;
        s->bed[0].to = 0.5 * s->length;
    }
    if (s->roll_inertia == 0.0)
        s->roll_inertia = s->mass * s->length * s->length / 12.0;
}

static int cmp_sleeper(const void *pa, const void *pb)
{
    const ft_track_sleeper *a = pa, *b = pb;
    return (a->x_centre > b->x_centre) - (a->x_centre < b->x_centre);
}

/* The first rule a rail breaks, as a table of conditions and messages. */
static ft_status check_rail(const ft_rail *r, char *err, size_t errlen)
{
    const struct {
        int broken;
        const char *msg;
    } rules[] = {
        {!pos(r->E) || !pos(r->second_moment) || !pos(r->mass), "rail: E, I and mass must be > 0"},
        {r->beam != FT_BEAM_EULER_BERNOULLI && !pos(r->A),
         "rail.A: must be > 0 for a rayleigh or timoshenko rail"},
        {r->beam == FT_BEAM_TIMOSHENKO && (!pos(r->G) || !pos(r->kappa)),
         "rail: G and kappa must be > 0 for a timoshenko rail"},
        {!(r->loss_factor >= 0.0) || !isfinite(r->loss_factor), "rail.loss_factor: must be >= 0"},
    };
    for (size_t i = 0; i < sizeof rules / sizeof rules[0]; i++)
        if (rules[i].broken) {
            SET_ERR("%s", rules[i].msg);
            return FT_ERR_INVALID;
        }
    return FT_OK;
}

/* The pad of a rail seat from a one-rail support: elastic, without the one-rail sleeper. */
static ft_status seat_pad(const ft_support *s, const char *path, ft_spring *pad, char *err,
                          size_t errlen)
{
    if (s->kind != FT_SUPPORT_ELASTIC) {
        SET_ERR("%s: a rigid support has no rail seat (a two-rail track needs pads on sleepers)",
                path);
        return FT_ERR_INVALID;
    }
    if (s->has_sleeper || s->has_ballast) {
        SET_ERR("%s.%s: the sleeper and its ballast of a two-rail track are track.sleeper "
                "(support.sleeper and support.ballast belong to one-rail studies)", path,
                s->has_sleeper ? "sleeper" : "ballast");
        return FT_ERR_INVALID;
    }
    if (!spring_ok(&s->pad, 0)) {
        SET_ERR("%s.pad: stiffness must be > 0, loss factor and damping >= 0", path);
        return FT_ERR_INVALID;
    }
    *pad = s->pad;
    return FT_OK;
}

/* One sleeper of a layout at x_c with the given angle, fasteners per seat and pad. */
static ft_status put_sleeper(ft_track_cell *cell, const ft_sleeper *body, const char *prefix,
                             const ft_spring *pad, double x_c, double angle, int n_f, double gap,
                             double gauge, double offset, char *err, size_t errlen)
{
    ft_track_sleeper *t = &cell->sleepers[cell->n_sleepers++];
    memset(t, 0, sizeof *t);
    t->body = *body;
    normalise_bed(&t->body);
    ft_status st = check_sleeper(&t->body, prefix, err, errlen);
    if (st != FT_OK)
        return st;
    t->x_centre = x_c;
    t->angle_deg = angle;
    t->n_fasteners = n_f;
    t->fastener_gap = n_f == 2 ? gap : 0.0;
    t->pad[0] = t->pad[1] = *pad;
    const double shift = 0.5 * gauge * tan(angle * M_PI / 180.0);
    t->x_seat[0] = x_c - shift;
    t->x_seat[1] = x_c + shift;
    if (n_f == 2 && t->body.ballast_pitch.stiffness == 0.0 && t->body.ballast_pitch.damping == 0.0) {
        /* no pitch stiffness given: the bed as springs under the fasteners, K_b gap^2 / 4, with
         * K_b the bed's heave stiffness (as the one-rail model's k_b gap^2 / 4) */
        double k = 0.0, c = 0.0;
        for (size_t z = 0; z < t->body.n_bed; z++) {
            const double w = t->body.bed[z].to - t->body.bed[z].from;
            k += t->body.bed[z].modulus.stiffness * w;
            c += t->body.bed[z].modulus.damping * w;
        }
        t->body.ballast_pitch.stiffness = k * gap * gap / 4.0;
        t->body.ballast_pitch.loss_factor = t->body.bed[0].modulus.loss_factor;
        t->body.ballast_pitch.damping = c * gap * gap / 4.0;
    }
    return place_seats(t, gauge, offset, prefix, err, errlen);
}

/* Sleepers of each layout kind (cell->sleepers allocated for n). */
static ft_status lay_out(ft_track_cell *cell, const ft_layout *layout, const ft_track *track,
                         const ft_spring *pad, double gauge, char *err, size_t errlen)
{
    const double off = track->offset;
    const ft_sleeper *sl = &track->sleeper;
    switch (layout->kind) {
    case FT_LAYOUT_CLASSIC:
        return put_sleeper(cell, sl, "track.sleeper", pad, 0.0, 0.0, 1, 0.0, gauge, off, err,
                           errlen);
    case FT_LAYOUT_BIPERIODIC: {
        ft_status st = put_sleeper(cell, sl, "track.sleeper", pad, 0.0, 0.0, 1, 0.0, gauge, off,
                                   err, errlen);
        return st != FT_OK ? st : put_sleeper(cell, sl, "track.sleeper", pad,
                                              layout->spacings[0], 0.0, 1, 0.0, gauge, off, err,
                                              errlen);
    }
    case FT_LAYOUT_VSHAPED: {
        const double a = layout->angle_deg;
        if (!(fabs(a) < 60.0)) {
            SET_ERR("layout.angle_deg: must be in (-60, 60) (got %g)", a);
            return FT_ERR_INVALID;
        }
        if (layout->gauge != 0.0 && fabs(layout->gauge - gauge) > 1e-12 * gauge) {
            SET_ERR("layout.gauge: %g m differs from track.gauge %g m (a two-rail v-shaped "
                    "layout takes the track gauge)", layout->gauge, gauge);
            return FT_ERR_INVALID;
        }
        if (!(gauge * fabs(tan(a * M_PI / 180.0)) < layout->spacing)) {
            SET_ERR("layout.angle_deg: %g degrees skews the sleepers past each other (expected "
                    "gauge tan(angle) < spacing)", a);
            return FT_ERR_INVALID;
        }
        ft_status st = put_sleeper(cell, sl, "track.sleeper", pad, 0.0, a, 1, 0.0, gauge, off,
                                   err, errlen);
        return st != FT_OK ? st : put_sleeper(cell, sl, "track.sleeper", pad, layout->spacing, -a,
                                              1, 0.0, gauge, off, err, errlen);
    }
    case FT_LAYOUT_DOUBLE_FASTENER:
        if (!pos(layout->fastener_gap) || !(layout->fastener_gap < layout->spacing)) {
            SET_ERR("layout.fastener_gap: must be > 0 and < spacing (got %g)", layout->fastener_gap);
            return FT_ERR_INVALID;
        }
        return put_sleeper(cell, sl, "track.sleeper", pad, 0.0, 0.0, 2, layout->fastener_gap,
                           gauge, off, err, errlen);
    case FT_LAYOUT_CUSTOM:
        if (track->n_custom != 0 && track->n_custom != layout->n_custom) {
            SET_ERR("track.custom: %zu sleepers for %zu custom supports (expected one each)",
                    track->n_custom, layout->n_custom);
            return FT_ERR_INVALID;
        }
        for (size_t i = 0; i < layout->n_custom; i++) {
            char path[64], pre[64];
            snprintf(path, sizeof path, "layout.supports[%zu].support", i);
            ft_spring p;
            ft_status st = seat_pad(&layout->custom[i].support, path, &p, err, errlen);
            if (st != FT_OK)
                return st;
            snprintf(pre, sizeof pre, track->n_custom ? "track.custom[%zu]" : "track.sleeper", i);
            st = put_sleeper(cell, track->n_custom ? &track->custom[i] : sl, pre, &p,
                             layout->custom[i].x, 0.0, 1, 0.0, gauge, off, err, errlen);
            if (st != FT_OK)
                return st;
        }
        return FT_OK;
    default:
        break;
    }
    SET_ERR("layout.kind: %s has no sleepers (expected classic, bi-periodic, v-shaped, "
            "double-fastener or custom with two rails)", ft_layout_kind_name(layout->kind));
    return FT_ERR_INVALID;
}

ft_status ft_track_cell_build(ft_track_cell *cell, const ft_rail *rail, const ft_support *support,
                              const ft_layout *layout, const ft_track *track, char *err,
                              size_t errlen)
{
    memset(cell, 0, sizeof *cell);
    if (!rail || !layout || !track) {
        SET_ERR("ft_track_cell_build: rail, layout and track are required");
        return FT_ERR_INVALID;
    }
    ft_status st = check_rail(rail, err, errlen);
    if (st != FT_OK)
        return st;
    cell->rail = *rail;
    const double gauge = track->gauge == 0.0 ? DEFAULT_GAUGE : track->gauge;
    if (!pos(gauge) || !isfinite(track->offset)) {
        SET_ERR("track.gauge: must be > 0 (got %g)", track->gauge);
        return FT_ERR_INVALID;
    }
    cell->gauge = gauge;
    size_t n = 0;
    switch (layout->kind) {
    case FT_LAYOUT_CLASSIC: case FT_LAYOUT_DOUBLE_FASTENER:
        n = 1; cell->period = layout->spacing; break;
    case FT_LAYOUT_BIPERIODIC:
        n = 2; cell->period = layout->spacings[0] + layout->spacings[1];
        if (!pos(layout->spacings[0]) || !pos(layout->spacings[1])) {
            SET_ERR("layout.spacings: both must be > 0");
            return FT_ERR_INVALID;
        }
        break;
    case FT_LAYOUT_VSHAPED: n = 2; cell->period = 2.0 * layout->spacing; break;
    case FT_LAYOUT_CUSTOM: n = layout->n_custom; cell->period = layout->period; break;
    default:
        n = 0; cell->period = 1.0; break;
    }
    if (!pos(cell->period)) {
        SET_ERR("layout: the period must be > 0 (got %g)", cell->period);
        return FT_ERR_INVALID;
    }
    ft_spring pad = {0};
    if (layout->kind != FT_LAYOUT_CUSTOM && layout->kind != FT_LAYOUT_CONTINUOUS) {
        if (!support) {
            SET_ERR("support: missing (the pad of the rail seats)");
            return FT_ERR_INVALID;
        }
        st = seat_pad(support, "support", &pad, err, errlen);
        if (st != FT_OK)
            return st;
    }
    if (n > 0) {
        cell->sleepers = calloc(n, sizeof *cell->sleepers);
        if (!cell->sleepers)
            return FT_ERR_NOMEM;
    } else if (layout->kind == FT_LAYOUT_CUSTOM) {
        SET_ERR("layout.supports: at least one support is needed");
        return FT_ERR_INVALID;
    }
    st = lay_out(cell, layout, track, &pad, gauge, err, errlen);
    if (st == FT_OK) {
        for (size_t i = 0; i < cell->n_sleepers; i++) {
            ft_track_sleeper *t = &cell->sleepers[i];
            t->x_centre = ft__wrap(t->x_centre, cell->period);
            for (int r = 0; r < 2; r++)
                t->x_seat[r] = ft__wrap(t->x_seat[r], cell->period);
        }
        qsort(cell->sleepers, cell->n_sleepers, sizeof *cell->sleepers, cmp_sleeper);
        st = ft_track_cell_validate(cell, err, errlen);
    }
    if (st != FT_OK)
        ft_track_cell_free(cell);
    return st;
}

ft_status ft_track_cell_copy(ft_track_cell *dst, const ft_track_cell *src)
{
    const size_t bytes = src->n_sleepers * sizeof *src->sleepers;
    ft_track_sleeper *sl = bytes ? malloc(bytes) : NULL;
    *dst = *src;
    dst->sleepers = sl;
    if (bytes && !sl) {
        dst->n_sleepers = 0;
        return FT_ERR_NOMEM;
    }
    if (bytes)
        memcpy(sl, src->sleepers, bytes);
    return FT_OK;
}

void ft_track_cell_free(ft_track_cell *cell)
{
    if (cell) {
        free(cell->sleepers);
        cell->sleepers = NULL;
        cell->n_sleepers = 0;
    }
}

/* Signed distance from the sleeper centre to a rail position, the nearest periodic image. */
static double arm_of(double x, double x_c, double period)
{
    return ft__wrap(x - x_c + 0.5 * period, period) - 0.5 * period;
}

ft_status ft_track_cell_validate(const ft_track_cell *cell, char *err, size_t errlen)
{
    ft_status st = check_rail(&cell->rail, err, errlen);
    if (st == FT_OK && (!pos(cell->period) || !pos(cell->gauge) || cell->n_sleepers == 0)) {
        SET_ERR("the cell needs a period and a gauge > 0 and a sleeper (period %g, gauge %g, "
                "%zu sleepers)", cell->period, cell->gauge, cell->n_sleepers);
        st = FT_ERR_INVALID;
    }
    for (size_t i = 0; st == FT_OK && i < cell->n_sleepers; i++) {
        const ft_track_sleeper *t = &cell->sleepers[i];
        char pre[48];
        snprintf(pre, sizeof pre, "sleeper %zu", i);
        st = check_sleeper(&t->body, pre, err, errlen);
        if (st != FT_OK)
            return st;
        if (t->n_fasteners < 1 || t->n_fasteners > 2
            || (t->n_fasteners == 2 && !(t->fastener_gap > 0.0 && t->fastener_gap < cell->period))) {
            SET_ERR("sleeper %zu: 1 or 2 fasteners a seat, a gap in (0, period)", i);
            return FT_ERR_INVALID;
        }
        if (t->n_fasteners == 2 && t->angle_deg != 0.0) {
            SET_ERR("sleeper %zu: two fasteners a seat need a sleeper across the track (angle 0)",
                    i);
            return FT_ERR_INVALID;
        }
        const double h = 0.5 * t->body.length;
        for (int r = 0; r < 2; r++) {
            if (!spring_ok(&t->pad[r], 1)) {
                SET_ERR("sleeper %zu: pad of rail %d: stiffness >= 0, loss factor and damping >= 0",
                        i, r);
                return FT_ERR_INVALID;
            }
            if (!(t->x_seat[r] >= 0.0 && t->x_seat[r] < cell->period)) {
                SET_ERR("sleeper %zu: rail seat %d at %g m outside the period [0, %g)", i, r,
                        t->x_seat[r], cell->period);
                return FT_ERR_INVALID;
            }
            if (!(fabs(t->y_seat[r]) < h)) {
                SET_ERR("sleeper %zu: the rail seat of rail %d at y = %g m lies beyond the "
                        "sleeper's ends (expected |y| < %g)", i, r, t->y_seat[r], h);
                return FT_ERR_INVALID;
            }
        }
        if (!(t->y_seat[0] < t->y_seat[1])) {
            SET_ERR("sleeper %zu: rail 0 must sit at the smaller y along the sleeper", i);
            return FT_ERR_INVALID;
        }
        /* the sleeper's extent along the rails (both seats, both fasteners) stays well inside
         * the period: a cell cut can then pass beside it */
        double lo = INFINITY, hi = -INFINITY;
        for (int r = 0; r < 2; r++)
            for (int f = 0; f < t->n_fasteners; f++) {
                const double a = arm_of(t->x_seat[r], t->x_centre, cell->period)
                                 + (t->n_fasteners == 2 ? (f ? 0.5 : -0.5) * t->fastener_gap : 0.0);
                lo = fmin(lo, a);
                hi = fmax(hi, a);
            }
        if (!(hi - lo < 0.5 * cell->period)) {
            SET_ERR("sleeper %zu: its fasteners span %g m along the track, more than half the "
                    "period", i, hi - lo);
            return FT_ERR_INVALID;
        }
    }
    return st;
}

static int same_spring(const ft_spring *a, const ft_spring *b)
{
    return a->stiffness == b->stiffness && a->loss_factor == b->loss_factor
           && a->damping == b->damping;
}

/* The bed is its own mirror image: every zone has a partner -to..-from with the same modulus. */
static int bed_symmetric(const ft_sleeper *s)
{
    const double tol = 1e-12 * s->length;
    for (size_t z = 0; z < s->n_bed; z++) {
        int found = 0;
        for (size_t o = 0; o < s->n_bed && !found; o++)
            found = fabs(s->bed[o].from + s->bed[z].to) <= tol
                    && fabs(s->bed[o].to + s->bed[z].from) <= tol
                    && same_spring(&s->bed[o].modulus, &s->bed[z].modulus);
        if (!found)
            return 0;
    }
    return 1;
}

int ft_track_cell_symmetric(const ft_track_cell *cell)
{
    for (size_t i = 0; i < cell->n_sleepers; i++) {
        const ft_track_sleeper *t = &cell->sleepers[i];
        const double tol = 1e-12 * t->body.length;
        if (t->x_seat[0] != t->x_seat[1] || !same_spring(&t->pad[0], &t->pad[1])
            || fabs(t->y_seat[0] + t->y_seat[1]) > tol || !bed_symmetric(&t->body))
            return 0;
        /* a crack off the centre breaks the symmetry unless its joint is intact */
        const ft_crack *c = &t->body.crack;
        if (c->present && fabs(c->position) > tol
            && (isfinite(c->rotational.stiffness) || c->shear_flexible))
            return 0;
    }
    return 1;
}

size_t ft_track_cell_span_lengths(const ft_track_cell *cell, double *spans, size_t max)
{
    const size_t nmax = 2 * cell->n_sleepers;
    double *x = malloc((nmax ? nmax : 1) * sizeof *x);
    double *all = malloc((nmax ? 2 * nmax : 1) * sizeof *all);
    size_t out = 0;
    if (!x || !all) {
        free(x);
        free(all);
        return 0;
    }
    size_t na = 0;
    const double P = cell->period;
    for (int r = 0; r < 2; r++) {
        size_t k = 0;
        for (size_t i = 0; i < cell->n_sleepers; i++) {
            const ft_track_sleeper *t = &cell->sleepers[i];
            for (int f = 0; f < t->n_fasteners; f++)
                x[k++] = ft__wrap(t->x_seat[r] + (t->n_fasteners == 2 ? (f ? 0.5 : -0.5)
                                                  * t->fastener_gap : 0.0), P);
        }
        qsort(x, k, sizeof *x, ft__cmp_double);
        for (size_t i = 0; i < k; i++)
            all[na++] = (i + 1 < k) ? x[i + 1] - x[i] : P - x[i] + x[0];
    }
    qsort(all, na, sizeof *all, ft__cmp_double);
    /* distinct lengths (to 1e-9 relative; a zero gap is two fasteners at one place) */
    for (size_t i = 0; i < na && out < max; i++)
        if (all[i] > 1e-12 * P && (out == 0 || all[i] - spans[out - 1] > 1e-9 * all[i]))
            spans[out++] = all[i];
    TR_FREE_ALL(x, all);
    return out;
}

double ft_track_sleeper_x(const ft_track_cell *cell, long sleeper)
{
    if (cell->n_sleepers == 0)
        return NAN;
    /* sleeper = k n + b with 0 <= b < n: the b-th sleeper of the k-th cell */
    const double n = (double)cell->n_sleepers;
    const double k = floor((double)sleeper / n);
    const size_t b = (size_t)((double)sleeper - k * n);
    return cell->sleepers[b].x_centre + k * cell->period;
}
