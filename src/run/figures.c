/* The headline figures: the catalogue (one name, one unit, one meaning each) and the figures
 * each analysis contributes (run.h; docs/figures.md lists the catalogue). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run/run_internal.h"
#include "util/error.h"

/* The order of this table is the order of the figures in every table built from them. */
static const ft_figure_entry catalogue[] = {
    {"track.period_m", "m", "track",
     "length of the periodic cell (the period of the layout)"},
    {"track.pinned_pinned_hz", "Hz", "track",
     "first pinned-pinned frequency of the longest span (undamped rail, closed form)"},
    {"track.mass_per_m", "kg/m", "track",
     "rail mass per metre plus the sleeper mass per metre of one rail (sleeper shares / period; two rails: half of every sleeper)"},
    {"track.sleeper_mode<n>_hz", "Hz", "track",
     "two rails: natural frequency n (1, 2, 3) of the cell's first sleeper alone on its bed (free-free, without rails and pads, undamped; up to 5 kHz)"},
    {"bands.cut_on_hz", "Hz", "bands",
     "lower edge of the lowest passing band, where a stopping band lies below it in the range (undamped model)"},
    {"bands.stop1_lo_hz", "Hz", "bands",
     "lower edge of the first stopping band above a passing band (undamped model)"},
    {"bands.stop1_hi_hz", "Hz", "bands",
     "upper edge of that band, where it closes inside the range"},
    {"bands.stop1_width_hz", "Hz", "bands",
     "width of that band, where it closes inside the range"},
    {"bands.pp_stop_lo_hz", "Hz", "bands",
     "lower edge of the first stopping band whose upper edge lies above track.pinned_pinned_hz (the band at the pinned-pinned frequency) and inside the range"},
    {"bands.pp_stop_hi_hz", "Hz", "bands",
     "upper edge of that band"},
    {"bands.pp_stop_width_hz", "Hz", "bands",
     "width of that band"},
    {"bands.out_of_phase_cut_on_hz", "Hz", "bands",
     "two rails, a symmetric track: bands.cut_on_hz of the out-of-phase (antisymmetric) family (the bands.* figures above are of the in-phase family)"},
    {"bands.out_of_phase_stop1_lo_hz", "Hz", "bands",
     "bands.stop1_lo_hz of the out-of-phase family"},
    {"bands.out_of_phase_stop1_hi_hz", "Hz", "bands",
     "bands.stop1_hi_hz of the out-of-phase family"},
    {"bands.out_of_phase_stop1_width_hz", "Hz", "bands",
     "bands.stop1_width_hz of the out-of-phase family"},
    {"bands.out_of_phase_pp_stop_lo_hz", "Hz", "bands",
     "bands.pp_stop_lo_hz of the out-of-phase family"},
    {"bands.out_of_phase_pp_stop_hi_hz", "Hz", "bands",
     "bands.pp_stop_hi_hz of the out-of-phase family"},
    {"bands.out_of_phase_pp_stop_width_hz", "Hz", "bands",
     "bands.pp_stop_width_hz of the out-of-phase family"},
    {"receptance.peak_m_per_n", "m/N", "receptance",
     "largest point-receptance magnitude over the load positions (grid and refined peaks)"},
    {"receptance.peak_f_hz", "Hz", "receptance",
     "frequency of that peak"},
    {"receptance.full_track_hz", "Hz", "receptance",
     "full-track resonance: the first peak of the point receptance above a support"},
    {"receptance.full_track_m_per_n", "m/N", "receptance",
     "its receptance magnitude"},
    {"receptance.rail_on_pad_hz", "Hz", "receptance",
     "rail-on-pad resonance: the second peak of the point receptance above a support"},
    {"receptance.rail_on_pad_m_per_n", "m/N", "receptance",
     "its receptance magnitude"},
    {"receptance.pp_peak_hz", "Hz", "receptance",
     "pinned-pinned peak: the mid-span point-receptance maximum within 15 % of track.pinned_pinned_hz"},
    {"receptance.pp_peak_m_per_n", "m/N", "receptance",
     "its receptance magnitude"},
    {"receptance.pp_dip_hz", "Hz", "receptance",
     "pinned-pinned dip: the point-receptance minimum above a support within 15 % of track.pinned_pinned_hz"},
    {"receptance.pp_dip_m_per_n", "m/N", "receptance",
     "its receptance magnitude"},
    {"receptance.out_of_phase_full_track_hz", "Hz", "receptance",
     "two rails: receptance.full_track_hz of the out-of-phase wheelset (the resonance figures above are of the in-phase wheelset, point receptance on rail 0)"},
    {"receptance.out_of_phase_full_track_m_per_n", "m/N", "receptance",
     "the magnitude of that out-of-phase full-track"},
    {"receptance.out_of_phase_rail_on_pad_hz", "Hz", "receptance",
     "receptance.rail_on_pad_hz of the out-of-phase wheelset"},
    {"receptance.out_of_phase_rail_on_pad_m_per_n", "m/N", "receptance",
     "the magnitude of that out-of-phase rail-on-pad"},
    {"receptance.out_of_phase_pp_peak_hz", "Hz", "receptance",
     "receptance.pp_peak_hz of the out-of-phase wheelset"},
    {"receptance.out_of_phase_pp_peak_m_per_n", "m/N", "receptance",
     "the magnitude of that out-of-phase pinned-pinned peak"},
    {"receptance.out_of_phase_pp_dip_hz", "Hz", "receptance",
     "receptance.pp_dip_hz of the out-of-phase wheelset"},
    {"receptance.out_of_phase_pp_dip_m_per_n", "m/N", "receptance",
     "the magnitude of that out-of-phase pinned-pinned dip"},
    {"receptance.sleeper_moment_peak_nm_per_n", "N m/N", "receptance",
     "two rails: largest bending moment per unit load at the rail seats and the centre of the sleepers of analyses.receptance.sleepers, over the loads and frequencies"},
    {"receptance.sleeper_moment_peak_f_hz", "Hz", "receptance",
     "frequency of that moment"},
    {"receptance.defect_modes", "1", "receptance",
     "number of localised modes of the defects in the range (undamped)"},
    {"receptance.defect_mode1_hz", "Hz", "receptance",
     "frequency of the lowest of them"},
    {"tdr.band_<f>_db_per_m", "dB/m", "receptance",
     "EN 15461 track decay rate in the one-third octave band of nominal centre <f> Hz (31p5 for 31.5 Hz), for every band inside the receptance range (two rails: the in-phase wheelset, along rail 0)"},
    {"tdr.out_of_phase_band_<f>_db_per_m", "dB/m", "receptance",
     "two rails: the same for the out-of-phase wheelset"},
    {"layout.pp_peak_hz", "Hz", "layout",
     "comparison metrics (fixed range 10 Hz - 5 kHz, 400 log-spaced frequencies): the mid-span point-receptance peak near track.pinned_pinned_hz"},
    {"layout.pp_ratio", "1", "layout",
     "|receptance at mid-span| / |receptance above a support| at layout.pp_peak_hz"},
    {"layout.peak_m_per_n", "m/N", "layout",
     "largest point receptance above a support or at mid-span, 10 Hz - 5 kHz"},
    {"layout.peak_f_hz", "Hz", "layout",
     "frequency of that peak"},
    {"layout.pp_stop_lo_hz", "Hz", "layout",
     "lower edge of the stopping band at the pinned-pinned frequency (as bands.pp_stop_lo_hz, over 10 Hz - 5 kHz)"},
    {"layout.pp_stop_hi_hz", "Hz", "layout",
     "upper edge of that band"},
    {"layout.pp_stop_width_hz", "Hz", "layout",
     "width of that band"},
    {"layout.tdr_band_<f>_db_per_m", "dB/m", "layout",
     "EN 15461 decay rate in the one-third octave bands of 250, 500, 1000 and 2000 Hz"},
    {"moving.foundation_n_per_m2", "N/m^2", "moving_load",
     "stiffness of the continuous foundation of the Mathews maps (the layout's own, or the supports smeared over the period)"},
    {"moving.critical_speed_m_s", "m/s", "moving_load",
     "classic critical speed of a constant load on that foundation: the minimum phase velocity of the lower branch"},
    {"moving.cut_on_hz", "Hz", "moving_load",
     "cut-on frequency of that foundation, sqrt(c/m)/2 pi"},
    {"moving.constant_load_max_w_m", "m", "moving_load",
     "largest |w| under the constant load F0 over the speeds (continuous foundation, damped)"},
    {"moving.constant_load_max_speed_m_s", "m/s", "moving_load",
     "speed of that largest |w|"},
    {"periodic.max_w_m", "m", "moving_load",
     "periodic track: largest |w| under the moving constant load (F0, or 1 N) over a sleeper passage and over the speeds"},
    {"periodic.max_w_speed_m_s", "m/s", "moving_load",
     "speed of that largest |w|"},
    {"periodic.max_modulation", "1", "moving_load",
     "largest modulation (max - min) / mean of |w| over a sleeper passage, over the speeds"},
    {"periodic.oscillating_max_w_m", "m", "moving_load",
     "periodic track: largest |w| under the moving oscillating load (F, or 1 N) over the grid"},
    {"periodic.out_of_phase_max_w_m", "m", "moving_load",
     "two rails: periodic.max_w_m of the out-of-phase pair (the periodic.* figures above are of the in-phase pair, rail 0 under its load)"},
    {"periodic.out_of_phase_max_w_speed_m_s", "m/s", "moving_load",
     "two rails: speed of that largest |w|"},
    {"periodic.out_of_phase_max_modulation", "1", "moving_load",
     "two rails: periodic.max_modulation of the out-of-phase pair"},
    {"periodic.out_of_phase_oscillating_max_w_m", "m", "moving_load",
     "two rails: periodic.oscillating_max_w_m of the out-of-phase pair"},
    {"moving.out_of_phase_critical_speed_m_s", "m/s", "moving_load",
     "two rails: critical speed of the out-of-phase family's equivalent continuous track (its supports' static stiffness smeared over the period; moving.critical_speed_m_s: the in-phase family's)"},
    {"time_domain.f_max_n", "N", "time_domain",
     "largest wheel-rail contact force over the result window, over the speeds"},
    {"time_domain.f_max_speed_kmh", "km/h", "time_domain",
     "speed of that largest force"},
    {"time_domain.f_min_n", "N", "time_domain",
     "smallest contact force over the result window, over the speeds (0: contact lost)"},
    {"time_domain.f_min_speed_kmh", "km/h", "time_domain",
     "speed of that smallest force"},
    {"time_domain.f_static_n", "N", "time_domain",
     "static wheel load (wheel and body mass) g"},
    {"time_domain.dynamic_ratio", "1", "time_domain",
     "time_domain.f_max_n / time_domain.f_static_n"},
    {"time_domain.contact_lost_speeds", "1", "time_domain",
     "number of speeds at which the wheel lost contact"},
    {"settlement.max_m", "m", "time_domain",
     "largest ballast settlement (Hettler) of a sleeper"},
    {"settlement.max_gap_m", "m", "time_domain",
     "largest hanging-sleeper gap the uneven settlement leaves"},
    {"settlement.f_max_n", "N", "time_domain",
     "largest contact force over the speeds on the settled track"},
    {"crosscheck.a_rel_diff", "1", "crosscheck",
     "(a) largest relative difference of the harmonic receptance amplitude"},
    {"crosscheck.a_phase_rad", "rad", "crosscheck",
     "(a) largest phase difference"},
    {"crosscheck.static_rel_diff", "1", "crosscheck",
     "static deflection, relative difference"},
    {"crosscheck.b_rel_diff", "1", "crosscheck",
     "(b) moving constant load against the periodic-track solution, largest relative difference"},
    {"crosscheck.c_rel_diff", "1", "crosscheck",
     "(c) transmission through N cells against exp(-N Re mu), largest relative difference"},
    {"crosscheck.c_db", "dB", "crosscheck",
     "(c) the same in decibels"},
    {"crosscheck.c_rec_rel_diff", "1", "crosscheck",
     "(c) transmission against the exact transfer receptances, largest relative difference"},
    {"crosscheck.c_bands", "1", "crosscheck",
     "(c) stopping bands with a damped loss peak"},
    {"crosscheck.c_bands_inside", "1", "crosscheck",
     "(c) of those, the bands whose time-domain peak loss lies inside the band edges"},
    {"crosscheck.d_rel_diff", "1", "crosscheck",
     "(d) pinned-pinned peak frequency, largest relative difference"},
};
enum { N_CATALOGUE = sizeof catalogue / sizeof catalogue[0] };

const ft_figure_entry *ft_figure_catalogue(size_t *n)
{
    *n = N_CATALOGUE;
    return catalogue;
}

static const ft_figure_entry *entry_of(const char *pattern)
{
    for (size_t i = 0; i < N_CATALOGUE; i++)
        if (!strcmp(catalogue[i].pattern, pattern))
            return &catalogue[i];
    return NULL;
}

ft_status ft__run_add_figure(ft_run *run, const char *pattern, const char *name, double value)
{
    return ft__run_add_keyed_figure(run, pattern, name, 0.0, value);
}

ft_status ft__run_add_keyed_figure(ft_run *run, const char *pattern, const char *name, double key,
                                   double value)
{
    if (!isfinite(value))
        return FT_OK;
    const ft_figure_entry *e = entry_of(pattern);
    if (!e || strlen(name ? name : pattern) >= sizeof run->figures[0].name)
        return ft__fail(FT_ERR_INVALID, "internal error: figure %s is not in the catalogue",
                        pattern);
    if (run->n_figures == run->cap_figures) {
        const size_t cap = run->cap_figures ? 2 * run->cap_figures : 32;
        ft_figure *f = realloc(run->figures, cap * sizeof *f);
        if (f)
            run->figures = f;
        double *k = f ? realloc(run->figure_keys, cap * sizeof *k) : NULL;
        if (!k)
            return ft__fail(FT_ERR_NOMEM, "out of memory");
        run->figure_keys = k;
        run->cap_figures = cap;
    }
    run->figure_keys[run->n_figures] = key;
    ft_figure *f = &run->figures[run->n_figures++];
    snprintf(f->name, sizeof f->name, "%s", name ? name : pattern);
    f->unit = e->unit;
    f->meaning = e->meaning;
    f->value = value;
    return FT_OK;
}

size_t ft__figure_rank(const ft_figure *f)
{
    for (size_t i = 0; i < N_CATALOGUE; i++)
        if (f->meaning == catalogue[i].meaning)
            return i;
    return N_CATALOGUE;
}

void ft__run_sort_figures(ft_run *run)
{
    /* insertion sort by (catalogue rank, key): a few dozen figures */
    for (size_t i = 1; i < run->n_figures; i++) {
        const ft_figure f = run->figures[i];
        const double key = run->figure_keys[i];
        const size_t r = ft__figure_rank(&f);
        size_t j = i;
        while (j > 0) {
            const size_t rj = ft__figure_rank(&run->figures[j - 1]);
            if (rj < r || (rj == r && run->figure_keys[j - 1] <= key))
                break;
            run->figures[j] = run->figures[j - 1];
            run->figure_keys[j] = run->figure_keys[j - 1];
            j--;
        }
        run->figures[j] = f;
        run->figure_keys[j] = key;
    }
}

/* The nominal centre of a one-third octave band (IEC 61260 preferred numbers) as it appears in
 * a figure name: 250, 1000, 31p5, 12p5. */
void ft__band_label(double fc, char *buf, size_t len)
{
    static const double mantissa[10] = {1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0};
    const long k = lround(10.0 * log10(fc)); /* fc = 10^(k/10) Hz exactly, k may be negative */
    const long d = k >= 0 ? k / 10 : -((-k + 9) / 10);
    const double nominal = mantissa[k - 10 * d] * pow(10.0, (double)d);
    char num[32];
    snprintf(num, sizeof num, "%g", nominal);
    for (char *p = num; *p; p++)
        if (*p == '.')
            *p = 'p';
    snprintf(buf, len, "%s", num);
}

/* A list of figures with their values, added in order until one fails. */
typedef struct {
    const char *name;
    double v;
} named_value;

static ft_status add_figures(ft_run *run, const named_value *f, size_t n)
{
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < n; i++)
        st = ft__run_add_figure(run, f[i].name, NULL, f[i].v);
    return st;
}

/* The first pinned-pinned frequency of the longest span (NaN without spans). */
static double pinned_pinned_hz(const ft_cell *cell)
{
    const double longest = ft_cell_longest_span(cell);
    return longest > 0.0 ? ft_pinned_pinned_hz(&cell->rail, longest, 1) : NAN;
}

ft_status ft__figures_track(ft_run *run, const ft_cell *cell)
{
    ft_status st = ft__run_add_figure(run, "track.period_m", NULL, cell->period);
    if (st == FT_OK)
        st = ft__run_add_figure(run, "track.pinned_pinned_hz", NULL, pinned_pinned_hz(cell));
    double sleepers = 0.0;
    for (size_t i = 0; i < cell->n_bodies; i++)
        if (cell->bodies[i].support.kind == FT_SUPPORT_ELASTIC
            && cell->bodies[i].support.has_sleeper)
            sleepers += cell->bodies[i].support.sleeper_mass;
    if (st == FT_OK)
        st = ft__run_add_figure(run, "track.mass_per_m", NULL,
                                cell->rail.mass + sleepers / cell->period);
    return st;
}

/* The figures of one stopping band: lo always, hi and width where the band closes inside the
 * range (it is not the last band). */
static ft_status stop_band(ft_run *run, const ft_band *b, size_t n, size_t i, const char *lo,
                           const char *hi, const char *width)
{
    ft_status st = ft__run_add_figure(run, lo, NULL, b[i].f_lo_hz);
    if (st == FT_OK && i + 1 < n)
        st = ft__run_add_figure(run, hi, NULL, b[i].f_hi_hz);
    if (st == FT_OK && i + 1 < n)
        st = ft__run_add_figure(run, width, NULL, b[i].f_hi_hz - b[i].f_lo_hz);
    return st;
}

ft_status ft__figures_band_family(ft_run *run, const ft_band *b, size_t n, double pp,
                                  const char *const names[7])
{
    ft_status st = FT_OK;
    for (size_t i = 1; i < n; i++)
        if (b[i].kind == FT_BAND_PASS && b[i - 1].kind == FT_BAND_STOP) {
            st = ft__run_add_figure(run, names[0], NULL, b[i].f_lo_hz);
            break;
        }
    for (size_t i = 1; st == FT_OK && i < n; i++)
        if (b[i].kind == FT_BAND_STOP && b[i - 1].kind == FT_BAND_PASS) {
            st = stop_band(run, b, n, i, names[1], names[2], names[3]);
            break;
        }
    for (size_t i = 0; st == FT_OK && isfinite(pp) && i + 1 < n; i++)
        if (b[i].kind == FT_BAND_STOP && b[i].f_hi_hz > pp * (1.0 - 1e-9)) {
            st = stop_band(run, b, n, i, names[4], names[5], names[6]);
            break;
        }
    return st;
}

ft_status ft__figures_bands(ft_run *run, const ft_cell *cell, const ft_bands_result *b)
{
    static const char *const names[7] = {
        "bands.cut_on_hz",      "bands.stop1_lo_hz",   "bands.stop1_hi_hz",
        "bands.stop1_width_hz", "bands.pp_stop_lo_hz", "bands.pp_stop_hi_hz",
        "bands.pp_stop_width_hz"};
    return ft__figures_band_family(run, b->bands, b->n_bands, pinned_pinned_hz(cell), names);
}

/* The first resonance called name: its frequency and magnitude. */
static ft_status resonance(ft_run *run, const ft_receptance_result *r, const char *name,
                           const char *f_fig, const char *a_fig)
{
    for (size_t i = 0; i < r->n_resonances; i++)
        if (!strcmp(r->resonances[i].name, name)) {
            ft_status st = ft__run_add_figure(run, f_fig, NULL, r->resonances[i].f_hz);
            return st == FT_OK ? ft__run_add_figure(run, a_fig, NULL, r->resonances[i].abs_m_per_n)
                               : st;
        }
    return FT_OK;
}

ft_status ft__figures_receptance(ft_run *run, const ft_receptance_result *r)
{
    /* the largest point receptance: the grid and the refined peaks (not the dips) */
    double peak = 0.0, f_peak = NAN;
    for (size_t k = 0; k < r->n_freq; k++)
        for (size_t l = 0; l < r->n_load; l++) {
            const double a = cabs(r->alpha[(k * r->n_load + l) * r->n_resp]);
            if (a > peak) {
                peak = a;
                f_peak = r->f_hz[k];
            }
        }
    for (size_t i = 0; i < r->n_resonances; i++)
        if (strcmp(r->resonances[i].name, "pinned-pinned-dip") != 0
            && r->resonances[i].abs_m_per_n > peak) {
            peak = r->resonances[i].abs_m_per_n;
            f_peak = r->resonances[i].f_hz;
        }
    ft_status st = FT_OK;
    if (isfinite(f_peak)) {
        st = ft__run_add_figure(run, "receptance.peak_m_per_n", NULL, peak);
        if (st == FT_OK)
            st = ft__run_add_figure(run, "receptance.peak_f_hz", NULL, f_peak);
    }
    static const char *const res[4][3] = {
        {"full-track", "receptance.full_track_hz", "receptance.full_track_m_per_n"},
        {"rail-on-pad", "receptance.rail_on_pad_hz", "receptance.rail_on_pad_m_per_n"},
        {"pinned-pinned-peak", "receptance.pp_peak_hz", "receptance.pp_peak_m_per_n"},
        {"pinned-pinned-dip", "receptance.pp_dip_hz", "receptance.pp_dip_m_per_n"}};
    for (int i = 0; st == FT_OK && i < 4; i++)
        st = resonance(run, r, res[i][0], res[i][1], res[i][2]);
    if (st == FT_OK && r->defect_modes_hz)
        st = ft__run_add_figure(run, "receptance.defect_modes", NULL, (double)r->n_defect_modes);
    if (st == FT_OK && r->n_defect_modes > 0)
        st = ft__run_add_figure(run, "receptance.defect_mode1_hz", NULL, r->defect_modes_hz[0]);
    for (size_t k = 0; st == FT_OK && k < r->n_third; k++) {
        char label[32], name[64];
        ft__band_label(r->third_f_hz[k], label, sizeof label);
        snprintf(name, sizeof name, "tdr.band_%s_db_per_m", label);
        st = ft__run_add_keyed_figure(run, "tdr.band_<f>_db_per_m", name, r->third_f_hz[k],
                                      r->third_db_per_m[k]);
    }
    return st;
}

ft_status ft__figures_layout(ft_run *run, const ft_layout_metrics *m)
{
    /* every metric is a double of ft_layout_metrics: one static table of offsets */
    static const struct {
        const char *name;
        size_t offset;
    } f[] = {
        {"layout.pp_peak_hz", offsetof(ft_layout_metrics, pp_peak_hz)},
        {"layout.pp_ratio", offsetof(ft_layout_metrics, pp_ratio)},
        {"layout.peak_m_per_n", offsetof(ft_layout_metrics, peak_receptance_m_per_n)},
        {"layout.peak_f_hz", offsetof(ft_layout_metrics, peak_f_hz)},
        {"layout.pp_stop_lo_hz", offsetof(ft_layout_metrics, stop1_lo_hz)},
        {"layout.pp_stop_hi_hz", offsetof(ft_layout_metrics, stop1_hi_hz)},
        {"layout.pp_stop_width_hz", offsetof(ft_layout_metrics, stop1_width_hz)},
    };
    ft_status st = FT_OK;
    for (size_t i = 0; st == FT_OK && i < sizeof f / sizeof f[0]; i++) {
        double v;
        memcpy(&v, (const char *)m + f[i].offset, sizeof v);
        st = ft__run_add_figure(run, f[i].name, NULL, v);
    }
    static const char *const bands[4] = {"250", "500", "1000", "2000"};
    for (int b = 0; st == FT_OK && b < 4; b++) {
        char name[64];
        snprintf(name, sizeof name, "layout.tdr_band_%s_db_per_m", bands[b]);
        st = ft__run_add_keyed_figure(run, "layout.tdr_band_<f>_db_per_m", name, (double)b,
                                      m->decay_db_per_m[b]);
    }
    return st;
}

/* The periodic track's figures of a constant-load result: the largest |w| over the grid, its
 * speed, the largest modulation (names[0..2]). */
static ft_status periodic_figures(ft_run *run, const ft_moving_periodic_result *r,
                                  const char *const names[3])
{
    const ft_moving_periodic_point *p = r->points;
    const size_t n = r->n_speeds * r->n_freq;
    if (n == 0)
        return FT_OK;
    size_t imax = 0, imod = 0;
    for (size_t i = 1; i < n; i++) {
        imax = p[i].abs_max_m > p[imax].abs_max_m ? i : imax;
        imod = p[i].modulation > p[imod].modulation ? i : imod;
    }
    ft_status st = ft__run_add_figure(run, names[0], NULL, p[imax].abs_max_m);
    if (st == FT_OK)
        st = ft__run_add_figure(run, names[1], NULL, p[imax].speed_m_s);
    return st == FT_OK ? ft__run_add_figure(run, names[2], NULL, p[imod].modulation) : st;
}

/* The largest |w| of an oscillating-load result over its grid. */
static ft_status oscillating_figure(ft_run *run, const ft_moving_periodic_result *r,
                                    const char *name)
{
    double w = 0.0;
    for (size_t i = 0; i < r->n_speeds * r->n_freq; i++)
        w = fmax(w, r->points[i].abs_max_m);
    return ft__run_add_figure(run, name, NULL, w);
}

ft_status ft__figures_moving(ft_run *run, const ft_moving_analysis *a)
{
    const ft_moving_continuous_result *c = &a->continuous;
    ft_status st = ft__run_add_figure(run, "moving.foundation_n_per_m2", NULL,
                                      a->foundation.stiffness);
    for (size_t i = 0; st == FT_OK && i < c->n_critical; i++)
        if (c->critical[i].kind == FT_MOVING_CRITICAL_LOWER_MIN) {
            st = ft__run_add_figure(run, "moving.critical_speed_m_s", NULL,
                                    c->critical[i].speed_m_s);
            break;
        }
    if (st == FT_OK)
        st = ft__run_add_figure(run, "moving.cut_on_hz", NULL,
                                c->scales.omega_rad_s / (2.0 * M_PI));
    size_t best = 0;
    for (size_t i = 1; i < a->n_constant; i++)
        if (a->constant_abs_w_m[i] > a->constant_abs_w_m[best])
            best = i;
    if (st == FT_OK && a->n_constant > 0) {
        st = ft__run_add_figure(run, "moving.constant_load_max_w_m", NULL,
                                a->constant_abs_w_m[best]);
        if (st == FT_OK)
            st = ft__run_add_figure(run, "moving.constant_load_max_speed_m_s", NULL,
                                    a->constant_speed_m_s[best]);
    }
    static const char *const one_rail[4] = {"periodic.max_w_m", "periodic.max_w_speed_m_s",
                                            "periodic.max_modulation",
                                            "periodic.oscillating_max_w_m"};
    if (st == FT_OK && a->has_periodic)
        st = periodic_figures(run, &a->periodic, one_rail);
    if (st == FT_OK && a->has_oscillating)
        st = oscillating_figure(run, &a->oscillating, one_rail[3]);
    return st;
}

/* Two rails (docs/figures.md, "Two rails"): the one-rail periodic figures of each pair, the
 * in-phase pair under the one-rail names, the out-of-phase one under out_of_phase names; the
 * critical speed of each family's equivalent continuous track (its resonance of that kind). */
ft_status ft__figures_track_moving(ft_run *run, const ft_track_moving_result *constant,
                                   const ft_track_moving_result *oscillating)
{
    static const char *const names[2][5] = {
        {"periodic.max_w_m", "periodic.max_w_speed_m_s", "periodic.max_modulation",
         "periodic.oscillating_max_w_m", "moving.critical_speed_m_s"},
        {"periodic.out_of_phase_max_w_m", "periodic.out_of_phase_max_w_speed_m_s",
         "periodic.out_of_phase_max_modulation", "periodic.out_of_phase_oscillating_max_w_m",
         "moving.out_of_phase_critical_speed_m_s"}};
    ft_status st = FT_OK;
    for (int k = 0; st == FT_OK && k < 2; k++) {
        if (!constant->has[k])
            continue;
        const ft_moving_periodic_result *r = &constant->pair[k];
        st = periodic_figures(run, r, names[k]);
        for (size_t i = 0; st == FT_OK && i < r->n_resonances; i++)
            if (r->resonances[i].kind == FT_MP_RES_CONTINUOUS) {
                st = ft__run_add_figure(run, names[k][4], NULL, r->resonances[i].speed_m_s);
                break;
            }
        if (st == FT_OK && oscillating && oscillating->has[k])
            st = oscillating_figure(run, &oscillating->pair[k], names[k][3]);
    }
    return st;
}

ft_status ft__figures_time_domain(ft_run *run, const ft_time_domain_analysis *a)
{
    if (a->n_speeds == 0)
        return FT_OK;
    const ft_time_domain_summary *s = a->summary;
    size_t imax = 0, imin = 0, lost = 0;
    for (size_t i = 0; i < a->n_speeds; i++) {
        imax = s[i].f_max_n > s[imax].f_max_n ? i : imax;
        imin = s[i].f_min_n < s[imin].f_min_n ? i : imin;
        lost += s[i].contact_lost != 0;
    }
    const named_value f[] = {
        {"time_domain.f_max_n", s[imax].f_max_n},
        {"time_domain.f_max_speed_kmh", s[imax].speed_kmh},
        {"time_domain.f_min_n", s[imin].f_min_n},
        {"time_domain.f_min_speed_kmh", s[imin].speed_kmh},
        {"time_domain.f_static_n", s[0].f_static_n},
        {"time_domain.dynamic_ratio", s[imax].f_max_n / s[0].f_static_n},
        {"time_domain.contact_lost_speeds", (double)lost},
    };
    ft_status st = add_figures(run, f, sizeof f / sizeof f[0]);
    if (st != FT_OK || !a->settled)
        return st;
    double settle = 0.0, gap = 0.0, f_settled = 0.0;
    for (size_t i = 0; i < a->n_supports; i++) {
        settle = fmax(settle, a->settlement_m[i]);
        gap = fmax(gap, a->gap_m[i]);
    }
    for (size_t i = 0; i < a->n_speeds; i++)
        f_settled = fmax(f_settled, a->settled[i].f_max_n);
    st = ft__run_add_figure(run, "settlement.max_m", NULL, settle);
    if (st == FT_OK)
        st = ft__run_add_figure(run, "settlement.max_gap_m", NULL, gap);
    if (st == FT_OK)
        st = ft__run_add_figure(run, "settlement.f_max_n", NULL, f_settled);
    return st;
}

ft_status ft__figures_crosscheck(ft_run *run, const ft_crosscheck_result *c)
{
    const named_value f[] = {
        {"crosscheck.a_rel_diff", c->worst_a},
        {"crosscheck.a_phase_rad", c->worst_phase_a},
        {"crosscheck.static_rel_diff", c->worst_static},
        {"crosscheck.b_rel_diff", c->worst_b},
        {"crosscheck.c_rel_diff", c->worst_c},
        {"crosscheck.c_db", c->worst_c_db},
        {"crosscheck.c_rec_rel_diff", c->worst_c_rec},
        {"crosscheck.c_bands", (double)c->c_bands},
        {"crosscheck.c_bands_inside", (double)c->c_bands_inside},
        {"crosscheck.d_rel_diff", c->worst_d},
    };
    return add_figures(run, f, sizeof f / sizeof f[0]);
}
