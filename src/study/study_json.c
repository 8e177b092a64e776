/* floqtrack — a study as JSON (see study_json.h).
 *
 * The JSON mirrors the study format key for key, so run.json is itself a valid study (JSON is
 * YAML flow syntax). Where the format offers a choice the loaded study no longer remembers,
 * the equivalent form is written: damping only when it is set, otherwise loss_factor;
 * f_step, or points with their spacing. Rail keys a beam theory does not use are written only
 * when they were given (they are > 0 then).
 */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "study/study_json.h"
#include "study/schema.h"

/* A double written as its shortest exact text, so that 0.6 reads 0.6 in run.json. */
static struct json_object *num_json(double v)
{
    char buf[40];
    ft__fmt_double(buf, sizeof buf, v);
    return json_object_new_double_s(v, buf);
}

/* Add child under key; takes ownership of child either way. */
static int put_obj(struct json_object *obj, const char *key, struct json_object *child)
{
    if (!child)
        return -1;
    if (json_object_object_add(obj, key, child) != 0) {
        json_object_put(child);
        return -1;
    }
    return 0;
}

static int put_num(struct json_object *obj, const char *key, double v)
{
    return put_obj(obj, key, num_json(v));
}

/* A list of n doubles under key, each as put_num writes it. */
static int put_nums(struct json_object *obj, const char *key, const double *v, size_t n)
{
    struct json_object *arr = json_object_new_array();
    int bad = !arr;
    for (size_t i = 0; !bad && i < n; i++) {
        struct json_object *num = num_json(v[i]);
        if (!num || json_object_array_add(arr, num) != 0) {
            json_object_put(num);
            bad = 1;
        }
    }
    if (bad) {
        json_object_put(arr);
        return -1;
    }
    return put_obj(obj, key, arr);
}

static int put_int(struct json_object *obj, const char *key, long long v)
{
    return put_obj(obj, key, json_object_new_int64(v));
}

static int put_str(struct json_object *obj, const char *key, const char *s)
{
    return put_obj(obj, key, json_object_new_string(s));
}

/* o when everything went in, else NULL (o freed): the end of every builder below. */
static struct json_object *finish(struct json_object *o, int bad)
{
    if (bad) {
        json_object_put(o);
        return NULL;
    }
    return o;
}

static struct json_object *spring_json(const ft_spring *sp, const char *stiff_key,
                                       const double *pitch)
{
    struct json_object *o = json_object_new_object();
    if (!o)
        return NULL;
    int bad = put_num(o, stiff_key, sp->stiffness);
    if (sp->damping > 0 && sp->loss_factor == 0)
        bad |= put_num(o, "damping", sp->damping);
    else
        bad |= put_num(o, "loss_factor", sp->loss_factor);
    if (pitch)
        bad |= put_num(o, "pitch_stiffness", *pitch);
    return finish(o, bad);
}

static struct json_object *support_json(const ft_support *s)
{
    struct json_object *o, *sleeper;
    int bad;
    if (s->kind == FT_SUPPORT_RIGID)
        return json_object_new_string(ft_support_kind_name(s->kind));
    o = json_object_new_object();
    if (!o)
        return NULL;
    bad = put_obj(o, "pad", spring_json(&s->pad, "stiffness", NULL));
    if (!bad && s->has_sleeper) {
        sleeper = json_object_new_object();
        bad = put_obj(o, "sleeper", sleeper);
        if (!bad)
            bad = put_num(sleeper, "mass", s->sleeper_mass) |
                  put_num(sleeper, "pitch_inertia", s->sleeper_pitch_inertia);
    }
    if (!bad && s->has_ballast)
        bad = put_obj(o, "ballast",
                      spring_json(&s->ballast, "stiffness", &s->ballast_pitch.stiffness));
    return finish(o, bad);
}

static struct json_object *rail_json(const ft_rail *r)
{
    struct json_object *o = json_object_new_object();
    if (!o)
        return NULL;
    int bad = put_str(o, "beam", ft_beam_theory_name(r->beam));
    bad |= put_num(o, "E", r->E) | put_num(o, "I", r->second_moment) | put_num(o, "mass", r->mass);
    if (r->A > 0 || r->beam != FT_BEAM_EULER_BERNOULLI)
        bad |= put_num(o, "A", r->A);
    if (r->G > 0 || r->beam == FT_BEAM_TIMOSHENKO)
        bad |= put_num(o, "G", r->G);
    if (r->kappa > 0 || r->beam == FT_BEAM_TIMOSHENKO)
        bad |= put_num(o, "kappa", r->kappa);
    bad |= put_num(o, "loss_factor", r->loss_factor);
    return finish(o, bad);
}

/* ---- two rails (docs/study-format.md, "Two rails") ------------------------------------------ */

static struct json_object *crack_json(const ft_crack *k)
{
    struct json_object *o = json_object_new_object();
    if (!o)
        return NULL;
    int bad = put_num(o, "position", k->position);
    /* the library's infinite joint is the word intact (YAML numbers are finite) */
    if (isinf(k->rotational.stiffness))
        bad |= put_str(o, "rotational_stiffness", "intact");
    else
        bad |= put_num(o, "rotational_stiffness", k->rotational.stiffness);
    bad |= put_num(o, "rotational_loss_factor", k->rotational.loss_factor);
    if (k->shear_flexible)
        bad |= put_num(o, "shear_stiffness", k->shear.stiffness);
    else
        bad |= put_str(o, "shear_stiffness", "rigid");
    return finish(o, bad);
}

/* The bed: one modulus (n_bed 0) or its zones, and a pitch stiffness that was given. */
static struct json_object *bed_json(const ft_sleeper *sl)
{
    struct json_object *o, *zones;
    int bad = 0;
    if (sl->n_bed == 0) {
        o = spring_json(&sl->bed[0].modulus, "stiffness_per_m", NULL);
    } else {
        o = json_object_new_object();
        zones = json_object_new_array();
        bad = !o || put_obj(o, "zones", zones);
        for (size_t z = 0; !bad && z < sl->n_bed; z++) {
            struct json_object *e = spring_json(&sl->bed[z].modulus, "stiffness_per_m", NULL);
            bad = !e || put_num(e, "from", sl->bed[z].from) || put_num(e, "to", sl->bed[z].to);
            if (bad || json_object_array_add(zones, e) != 0) {
                json_object_put(e);
                bad = 1;
            }
        }
    }
    if (!bad && o && sl->ballast_pitch.stiffness > 0)
        bad = put_num(o, "pitch_stiffness", sl->ballast_pitch.stiffness);
    return finish(o, bad);
}

static struct json_object *sleeper_json(const ft_sleeper *sl)
{
    struct json_object *o = json_object_new_object();
    if (!o)
        return NULL;
    const int beam = sl->model == FT_SLEEPER_BEAM;
    int bad = put_str(o, "model", ft_sleeper_model_name(sl->model));
    bad |= put_num(o, "length", sl->length) | put_num(o, "mass", sl->mass);
    bad |= put_num(o, "roll_inertia", sl->roll_inertia);
    bad |= put_num(o, "pitch_inertia", sl->pitch_inertia);
    /* the section: what a beam needs, and what a rigid sleeper was given */
    if (beam || sl->E > 0 || sl->second_moment > 0 || sl->A > 0)
        bad |= put_str(o, "beam", ft_beam_theory_name(sl->beam));
    const struct {
        const char *key;
        double v;
    } section[] = {{"E", sl->E}, {"I", sl->second_moment}, {"A", sl->A}, {"G", sl->G},
                   {"kappa", sl->kappa}};
    for (size_t i = 0; i < sizeof section / sizeof section[0]; i++)
        if (section[i].v > 0)
            bad |= put_num(o, section[i].key, section[i].v);
    bad |= put_num(o, "loss_factor", sl->loss_factor);
    bad |= put_obj(o, "ballast", bed_json(sl));
    if (sl->has_usp)
        bad |= put_obj(o, "usp", spring_json(&sl->usp, "stiffness_per_m", NULL));
    if (sl->crack.present)
        bad |= put_obj(o, "crack", crack_json(&sl->crack));
    return finish(o, bad);
}

static struct json_object *track_json(const ft_study *s)
{
    struct json_object *o = json_object_new_object();
    if (!o)
        return NULL;
    int bad = put_int(o, "rails", 2);
    bad |= put_num(o, "gauge", s->track.gauge) | put_num(o, "offset", s->track.offset);
    bad |= put_obj(o, "sleeper", sleeper_json(&s->track.sleeper));
    if (!bad && s->n_sleeper_types > 0) {
        struct json_object *types = json_object_new_object();
        bad |= put_obj(o, "sleeper_types", types);
        for (size_t i = 0; !bad && i < s->n_sleeper_types; i++)
            bad |= put_obj(types, s->sleeper_types[i].name,
                           sleeper_json(&s->sleeper_types[i].sleeper));
    }
    return finish(o, bad);
}

static struct json_object *layout_json(const ft_study *s)
{
    const ft_layout *l = &s->layout;
    struct json_object *o = json_object_new_object(), *arr;
    int bad;
    if (!o)
        return NULL;
    bad = put_str(o, "kind", ft_layout_kind_name(l->kind));
    switch (l->kind) {
    case FT_LAYOUT_CLASSIC:
        bad |= put_num(o, "spacing", l->spacing);
        break;
    case FT_LAYOUT_BIPERIODIC:
        bad |= put_nums(o, "spacings", l->spacings, 2);
        break;
    case FT_LAYOUT_VSHAPED:
        bad |= put_num(o, "spacing", l->spacing) | put_num(o, "angle_deg", l->angle_deg) |
               put_num(o, "gauge", l->gauge);
        break;
    case FT_LAYOUT_DOUBLE_FASTENER:
        bad |= put_num(o, "spacing", l->spacing) | put_num(o, "fastener_gap", l->fastener_gap);
        break;
    case FT_LAYOUT_CUSTOM:
        bad |= put_num(o, "period", l->period);
        arr = json_object_new_array();
        bad |= put_obj(o, "supports", arr);
        for (size_t i = 0; !bad && i < s->n_custom; i++) {
            struct json_object *e = json_object_new_object();
            if (!e || json_object_array_add(arr, e) != 0) {
                json_object_put(e);
                bad = 1;
                break;
            }
            bad |= put_num(e, "x", s->custom[i].x);
            if (s->custom[i].type[0])
                bad |= put_str(e, "support", s->custom[i].type);
            if (s->custom[i].sleeper[0])
                bad |= put_str(e, "sleeper", s->custom[i].sleeper);
        }
        break;
    case FT_LAYOUT_CONTINUOUS:
        bad |= put_num(o, "period", l->period);
        break;
    }
    return finish(o, bad);
}

static struct json_object *bands_json(const ft_bands_request *b)
{
    struct json_object *o = json_object_new_object();
    if (!o)
        return NULL;
    int bad = put_num(o, "f_min", b->f_min) | put_num(o, "f_max", b->f_max);
    if (b->f_step > 0) {
        bad |= put_num(o, "f_step", b->f_step);
    } else {
        bad |= put_int(o, "points", (long long)b->points);
        bad |= put_str(o, "spacing", ft__grid_spacing_name(b->log_spacing));
    }
    /* the loader filled in the library's defaults (ft_bands_request_defaults) */
    bad |= put_num(o, "edge_tolerance", b->edge_rel_tol);
    bad |= put_int(o, "edge_scan_points", (long long)b->edge_scan_points);
    return finish(o, bad);
}

static struct json_object *position_json(const ft_position *p)
{
    char label[32];
    if (p->kind == FT_POS_OFFSET)
        return json_object_new_double(p->offset);
    ft_position_label(p, label, sizeof label);
    return json_object_new_string(label);
}

/* Two rails: the loads {kind, at} and the sleepers to report. */
static int track_loads_json(struct json_object *o, const ft_study_receptance *r)
{
    struct json_object *loads = json_object_new_array(), *sl = json_object_new_array();
    int bad = put_obj(o, "loads", loads) | put_obj(o, "sleepers", sl);
    for (size_t i = 0; !bad && i < r->n_track_loads; i++) {
        struct json_object *e = json_object_new_object();
        bad = !e || json_object_array_add(loads, e) != 0;
        if (bad)
            json_object_put(e);
        else
            bad = put_str(e, "kind", ft_track_load_kind_name(r->track_loads[i].kind))
                  | put_obj(e, "at", position_json(&r->track_loads[i].at));
    }
    for (size_t i = 0; !bad && i < r->n_sleepers; i++) {
        struct json_object *k = json_object_new_int64(r->sleepers[i]);
        bad = !k || json_object_array_add(sl, k) != 0;
        if (bad)
            json_object_put(k);
    }
    return bad;
}

static struct json_object *receptance_json(const ft_study_receptance *r, int rails)
{
    struct json_object *o = json_object_new_object(), *loads;
    int bad;
    if (!o)
        return NULL;
    bad = put_num(o, "f_min", r->f_min) | put_num(o, "f_max", r->f_max);
    bad |= put_int(o, "points", (long long)r->points);
    bad |= put_str(o, "spacing", ft__grid_spacing_name(r->log_spacing));
    if (rails == 2) {
        bad |= track_loads_json(o, r);
    } else {
        loads = json_object_new_array();
        bad |= put_obj(o, "load_at", loads);
        for (size_t i = 0; !bad && i < r->n_load; i++)
            bad |= json_object_array_add(loads, position_json(&r->load_at[i])) != 0;
    }
    bad |= put_nums(o, "response_at", r->response_at, r->n_resp);
    bad |= put_obj(o, "tdr_load_at", position_json(&r->tdr_load_at));
    return finish(o, bad);
}

static struct json_object *moving_json(const ft_study_moving *m)
{
    struct json_object *o = json_object_new_object(), *sp = json_object_new_object(),
                       *fr = json_object_new_object();
    const double k = m->speed_kmh ? 3.6 : 1.0;
    int bad = !o || !sp || !fr;
    if (!bad) {
        bad |= put_num(sp, "min", m->speed_min * k) | put_num(sp, "max", m->speed_max * k);
        bad |= put_int(sp, "points", (long long)m->speed_points);
        bad |= put_str(sp, "unit",
                       ft_td_speed_unit_name(m->speed_kmh ? FT_TD_SPEED_KM_H : FT_TD_SPEED_M_S));
        bad |= put_num(fr, "min", m->f_min) | put_num(fr, "max", m->f_max);
        bad |= put_int(fr, "points", (long long)m->f_points);
        bad |= put_obj(o, "speed", sp);
        sp = NULL;
        bad |= put_obj(o, "frequency", fr);
        fr = NULL;
        bad |= put_num(o, "F0", m->F0) | put_num(o, "F", m->F);
        bad |= put_obj(o, "dimensionless", json_object_new_boolean(m->dimensionless));
        bad |= put_obj(o, "periodic_oscillating",
                       json_object_new_boolean(m->periodic_oscillating));
        if (m->pairs) /* two rails */
            bad |= put_str(o, "pair", m->pairs == 3 ? "both" : m->pairs == 1 ? "in-phase"
                                                                          : "out-of-phase");
    }
    json_object_put(sp);
    json_object_put(fr);
    return finish(o, bad);
}

/* One rail surface as written (file: its profile's path). */
static int surface_json(struct json_object *sf, const ft_time_domain_surface *u, const char *file)
{
    int bad = put_str(sf, "kind", ft_td_surface_kind_name(u->kind));
    if (u->kind == FT_TD_SURFACE_CORRUGATION)
        bad |= put_num(sf, "amplitude", u->amplitude) | put_num(sf, "wavelength", u->wavelength)
               | put_num(sf, "start", u->start) | put_num(sf, "end", u->end);
    if (u->kind == FT_TD_SURFACE_UNIMODAL || u->kind == FT_TD_SURFACE_BIMODAL)
        bad |= put_num(sf, "depth", u->amplitude) | put_num(sf, "length", u->wavelength)
               | put_num(sf, "start", u->start);
    if (u->kind == FT_TD_SURFACE_BIMODAL)
        bad |= put_num(sf, "depth2", u->depth2) | put_num(sf, "flank", u->flank);
    if (u->kind == FT_TD_SURFACE_MEASURED)
        bad |= put_str(sf, "file", file) | put_num(sf, "offset", u->profile_offset);
    return bad;
}

/* rail_surface: one map, or the list of rail 0's and rail 1's. */
static struct json_object *surfaces_json(const ft_study_time_domain *t)
{
    if (!t->surface_per_rail) {
        struct json_object *sf = json_object_new_object();
        if (sf && surface_json(sf, &t->surface, t->profile_file)) {
            json_object_put(sf);
            sf = NULL;
        }
        return sf;
    }
    struct json_object *a = json_object_new_array();
    const ft_time_domain_surface *u[2] = {&t->surface, &t->surface_rail1};
    const char *file[2] = {t->profile_file, t->profile_file_rail1};
    int bad = !a;
    for (int r = 0; !bad && r < 2; r++) {
        struct json_object *sf = json_object_new_object();
        bad = !sf || surface_json(sf, u[r], file[r]) || json_object_array_add(a, sf) != 0;
        if (bad)
            json_object_put(sf);
    }
    if (bad) {
        json_object_put(a);
        a = NULL;
    }
    return a;
}

static struct json_object *time_domain_json(const ft_study_time_domain *t)
{
    struct json_object *o = json_object_new_object(), *sp = json_object_new_object(),
                       *vh = json_object_new_object(), *sf = surfaces_json(t);
    int bad = !o || !sp || !vh || !sf;
    if (!bad) {
        bad |= put_num(sp, "min", t->speeds.min) | put_num(sp, "max", t->speeds.max);
        bad |= put_num(sp, "step", t->speeds.step);
        bad |= put_str(sp, "unit", ft_td_speed_unit_name(t->speeds.unit));
        bad |= put_num(vh, "wheel_mass", t->vehicle.wheel_mass);
        bad |= put_num(vh, "body_mass", t->vehicle.body_mass);
        bad |= put_num(vh, "primary_stiffness", t->vehicle.primary_stiffness);
        bad |= put_num(vh, "primary_damping", t->vehicle.primary_damping);
        if (t->has_hertz) {
            /* the geometry as given (E and poisson filled in); C_H follows from it */
            const ft_hertz_geometry *g = &t->hertz;
            struct json_object *hz = json_object_new_object();
            bad |= put_obj(vh, "hertz", hz);
            if (!bad)
                bad |= put_num(hz, "wheel_radius", g->wheel_radius)
                       | put_num(hz, "rail_profile_radius", g->rail_profile_radius)
                       | put_num(hz, "wheel_profile_radius", g->wheel_profile_radius)
                       | put_num(hz, "rail_radius", g->rail_radius) | put_num(hz, "E", g->E)
                       | put_num(hz, "poisson", g->poisson);
        } else {
            bad |= put_num(vh, "hertz_constant", t->vehicle.hertz_constant);
        }
        bad |= put_obj(o, "speeds", sp);
        sp = NULL;
        bad |= put_obj(o, "vehicle", vh);
        vh = NULL;
        bad |= put_obj(o, "rail_surface", sf);
        sf = NULL;
        if (t->track_length > 0.0) /* absent: chosen from the decay */
            bad |= put_num(o, "track_length", t->track_length);
        bad |= put_num(o, "dt", t->dt) | put_num(o, "f_max", t->f_max);
        if (t->damping_frequency > 0.0)
            bad |= put_num(o, "damping_frequency", t->damping_frequency);
        if (t->run_in > 0.0)
            bad |= put_num(o, "run_in", t->run_in);
        bad |= put_nums(o, "history", t->history, t->n_history);
        if (t->settlement) {
            struct json_object *se = json_object_new_object();
            bad |= put_obj(o, "settlement", se);
            if (!bad)
                bad |= put_num(se, "cycles", t->settlement_cycles)
                       | put_num(se, "speed", t->settlement_speed);
        }
    }
    json_object_put(sp);
    json_object_put(vh);
    json_object_put(sf);
    return finish(o, bad);
}

static struct json_object *build(const ft_study *s)
{
    struct json_object *o = json_object_new_object(), *analyses;
    int bad;
    if (!o)
        return NULL;
    bad = put_str(o, "title", s->title);
    bad |= put_obj(o, "rail", rail_json(&s->rail));
    if (s->rails == 2)
        bad |= put_obj(o, "track", track_json(s));
    if (s->has_support)
        bad |= put_obj(o, "support", support_json(&s->support));
    if (s->n_support_types > 0) {
        struct json_object *types = json_object_new_object();
        bad |= put_obj(o, "support_types", types);
        for (size_t i = 0; !bad && i < s->n_support_types; i++)
            bad |= put_obj(types, s->support_types[i].name,
                           support_json(&s->support_types[i].support));
    }
    if (s->has_foundation)
        bad |= put_obj(o, "foundation", spring_json(&s->foundation, "stiffness_per_m", NULL));
    bad |= put_obj(o, "layout", layout_json(s));
    analyses = json_object_new_object();
    bad |= put_obj(o, "analyses", analyses);
    if (!bad && s->bands_enabled)
        bad |= put_obj(analyses, "bands", bands_json(&s->bands));
    if (!bad && s->receptance_enabled)
        bad |= put_obj(analyses, "receptance", receptance_json(&s->receptance, s->rails));
    if (!bad && s->n_defects > 0) {
        struct json_object *arr = json_object_new_array();
        bad |= put_obj(o, "defects", arr);
        for (size_t i = 0; !bad && i < s->n_defects; i++) {
            const ft_defect *d = &s->defects[i];
            const ft_track_defect *td = &s->track_defects[i];
            const int crack = s->rails == 2 && td->crack.present;
            struct json_object *e = json_object_new_object();
            bad |= put_int(e, "sleeper", d->sleeper) |
                   put_str(e, "kind", ft_defect_kind_name(d->kind));
            if (s->rails == 2 && td->seat >= 0)
                bad |= put_int(e, "seat", td->seat);
            if (d->kind == FT_DEFECT_HANGING)
                bad |= put_num(e, "gap", d->gap);
            if (d->kind == FT_DEFECT_FRACTURED && !crack)
                bad |= put_num(e, "stiffness_factor", d->stiffness_factor);
            if (crack)
                bad |= put_obj(e, "crack", crack_json(&td->crack));
            bad |= json_object_array_add(arr, e) != 0;
        }
    }
    if (!bad && s->crosscheck_enabled) {
        struct json_object *x = json_object_new_object();
        bad |= put_obj(analyses, "crosscheck", x);
        if (!bad)
            bad |= put_num(x, "f_min", s->crosscheck.f_min) |
                   put_num(x, "f_max", s->crosscheck.f_max) |
                   put_int(x, "points", (long long)s->crosscheck.points) |
                   put_num(x, "track_length", s->crosscheck.track_length) |
                   put_int(x, "n_cells", (long long)s->crosscheck.n_cells);
        if (!bad && s->rails != 2) /* two rails have no moving check (b) */
            bad |= put_nums(x, "speeds", s->crosscheck.speeds_kmh, s->crosscheck.n_speeds);
    }
    if (!bad && s->time_domain_enabled)
        bad |= put_obj(analyses, "time_domain", time_domain_json(&s->time_domain));
    if (!bad && s->moving_enabled)
        bad |= put_obj(analyses, "moving_load", moving_json(&s->moving));
    return finish(o, bad);
}

struct json_object *ft_study_json(const ft_study *study)
{
    struct json_object *o;
    locale_t c_locale, old_locale = (locale_t)0;
    if (!study)
        return NULL;
    /* Numbers are formatted here with snprintf: always with a '.' decimal point. */
    c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (c_locale)
        old_locale = uselocale(c_locale);
    o = build(study);
    if (c_locale) {
        uselocale(old_locale);
        freelocale(c_locale);
    }
    return o;
}
