/* What each analysis reports beyond its tables, as run-record (run.json) sections. */
#include <math.h>

#include "run/run_internal.h"
#include "study/study_internal.h"

struct json_object *ft__json_number(double v)
{
    if (!isfinite(v))
        return NULL; /* JSON has no NaN: null */
    char buf[40];
    ft__fmt_double(buf, sizeof buf, v);
    return json_object_new_double_s(v, buf);
}

static void put(struct json_object *o, const char *key, double v)
{
    json_object_object_add(o, key, ft__json_number(v));
}

static void put_int(struct json_object *o, const char *key, size_t v)
{
    json_object_object_add(o, key, json_object_new_int64((int64_t)v));
}

static void put_str(struct json_object *o, const char *key, const char *v)
{
    json_object_object_add(o, key, json_object_new_string(v));
}

struct json_object *ft__json_bands(const ft_bands_result *r)
{
    struct json_object *o = json_object_new_object();
    struct json_object *bands = json_object_new_array();
    for (size_t i = 0; i < r->n_bands; i++) {
        struct json_object *b = json_object_new_object();
        put_str(b, "kind", ft_band_kind_name(r->bands[i].kind));
        put(b, "f_lo_hz", r->bands[i].f_lo_hz);
        put(b, "f_hi_hz", r->bands[i].f_hi_hz);
        put_int(b, "n_propagating", (size_t)r->bands[i].n_propagating);
        json_object_array_add(bands, b);
    }
    put(o, "period_m", r->period_m);
    put_int(o, "n_frequencies", r->n_freq);
    put_int(o, "n_waves", r->n_waves);
    json_object_object_add(o, "bands", bands);
    put(o, "solve_s", r->solve_seconds);
    put(o, "edges_s", r->edges_seconds);
    return o;
}

struct json_object *ft__json_receptance(const ft_receptance_result *r)
{
    struct json_object *o = json_object_new_object();
    put_int(o, "n_frequencies", r->n_freq);
    struct json_object *loads = json_object_new_array();
    for (size_t i = 0; i < r->n_load; i++)
        json_object_array_add(loads, json_object_new_string(r->load_labels[i]));
    json_object_object_add(o, "load_at", loads);
    struct json_object *resp = json_object_new_array();
    for (size_t j = 0; j < r->n_resp; j++)
        json_object_array_add(resp, ft__json_number(r->resp_offsets[j]));
    json_object_object_add(o, "response_offsets_m", resp);
    struct json_object *res = json_object_new_array();
    for (size_t k = 0; k < r->n_resonances; k++) {
        struct json_object *e = json_object_new_object();
        put_str(e, "name", r->resonances[k].name);
        put(e, "f_hz", r->resonances[k].f_hz);
        put(e, "abs_m_per_n", r->resonances[k].abs_m_per_n);
        put_str(e, "position", r->resonances[k].position);
        json_object_array_add(res, e);
    }
    json_object_object_add(o, "resonances", res);
    put_int(o, "third_octave_bands", r->n_third);
    if (r->defect_modes_hz)
        put_int(o, "defect_modes", r->n_defect_modes);
    return o;
}

struct json_object *ft__json_moving(const ft_moving_analysis *a,
                                    const ft_moving_analysis_request *rq)
{
    struct json_object *mj = json_object_new_object();
    const ft_moving_scales *sc = &a->continuous.scales;
    put(mj, "foundation_stiffness_per_m", a->foundation.stiffness);
    put(mj, "foundation_loss_factor", a->foundation.loss_factor);
    put_str(mj, "foundation", a->equivalent ? "equivalent: the supports smeared over the period"
                                            : "continuous layout");
    put(mj, "critical_speed_eb_m_s", sc->speed_m_s);
    put(mj, "cut_on_hz", sc->omega_rad_s / (2 * M_PI));
    if (a->has_periodic)
        put(mj, "periodic_force_n", a->periodic_force_n);
    if (a->has_oscillating) {
        const ft_moving_periodic_result *o = &a->oscillating;
        struct json_object *oj = json_object_new_object();
        put(oj, "force_n", a->oscillating_force_n);
        put_int(oj, "speeds", o->n_speeds);
        put_int(oj, "frequencies", o->n_freq);
        put_str(oj, "f_zero", "not repeated: the constant load of periodic_response.csv");
        put_int(oj, "integrand_evaluations", o->n_eval);
        put(oj, "solve_s", o->seconds);
        json_object_object_add(mj, "periodic_oscillating", oj);
    }
    /* the tables asked for and not computed, each with its reason (also in the printed
     * summary: ft__print_case) */
    struct json_object *sk = NULL;
    for (int i = 0; i < FT_MOVING_N_TABLES; i++) {
        const char *why = ft_moving_table_skipped(a, rq, i);
        if (!why)
            continue;
        struct json_object *e = json_object_new_object();
        put_str(e, "table", ft_moving_table_name(i));
        put_str(e, "reason", why);
        if (!sk)
            sk = json_object_new_array();
        json_object_array_add(sk, e);
    }
    if (sk)
        json_object_object_add(mj, "skipped", sk);
    return mj;
}

struct json_object *ft__json_crosscheck(const ft_crosscheck_result *c)
{
    struct json_object *cj = json_object_new_object();
    put(cj, "a_largest_amplitude_rel_diff", c->worst_a);
    put(cj, "a_largest_phase_diff_rad", c->worst_phase_a);
    put(cj, "static_rel_diff", c->worst_static);
    put(cj, "b_moving_load_rel_diff", c->worst_b);
    put(cj, "c_transmission_rel_diff", c->worst_c);
    put(cj, "c_transmission_db_diff", c->worst_c_db);
    put(cj, "c_transmission_vs_receptances_rel_diff", c->worst_c_rec);
    put_int(cj, "c_stopping_bands", c->c_bands);
    put_int(cj, "c_stopping_band_peaks_inside", c->c_bands_inside);
    put(cj, "d_pinned_pinned_rel_diff", c->worst_d);
    put_str(cj, "damping_of_b_and_c",
            "support loss factors as viscous dampers eta k / omega_ref in both domains: (b) at "
            "100 Hz, (c) at the pinned-pinned frequency");
    return cj;
}

struct json_object *ft__json_time_domain(const ft_time_domain_analysis *a)
{
    struct json_object *tj = json_object_new_array();
    for (size_t i = 0; i < a->n_speeds; i++) {
        struct json_object *e = json_object_new_object();
        put(e, "speed_m_s", a->summary[i].speed_m_s);
        put(e, "dt_s", a->summary[i].dt_s);
        put_int(e, "steps", a->summary[i].steps_total);
        put(e, "omega_ref_rad_s", a->summary[i].omega_ref);
        put(e, "track_length_m", a->summary[i].track_length_m);
        put(e, "run_in_m", a->summary[i].run_in_m);
        put(e, "start_omega_ref_rad_s", a->summary[i].start_omega_ref);
        put_str(e, "start", a->summary[i].start_rule);
        put(e, "run_in_track_m", a->summary[i].run_in_track_m);
        put_int(e, "run_in_track_steps", a->summary[i].run_in_track_steps);
        json_object_array_add(tj, e);
    }
    return tj;
}

/* The Hertz constant the runs used (computed from the radii when vehicle.hertz gave them:
 * ft_hertz_constant). */
struct json_object *ft__json_contact(const ft_study_time_domain *td)
{
    struct json_object *cj = json_object_new_object();
    put(cj, "hertz_constant_n_per_m1_5", td->vehicle.hertz_constant);
    put_str(cj, "from", td->has_hertz ? "vehicle.hertz (radii and elastic constants)"
                                      : "vehicle.hertz_constant");
    return cj;
}

struct json_object *ft__json_figures(const ft_run *run)
{
    struct json_object *arr = json_object_new_array();
    for (size_t i = 0; i < run->n_figures; i++) {
        struct json_object *e = json_object_new_object();
        put_str(e, "name", run->figures[i].name);
        put_str(e, "unit", run->figures[i].unit);
        put(e, "value", run->figures[i].value);
        json_object_array_add(arr, e);
    }
    return arr;
}
