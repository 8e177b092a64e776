/* What an optimisation evaluates (optimise.h: ft_probe): a headline figure of the runner, or a
 * figure at a parameter computed directly on the track of the point. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "optimise/opt_internal.h"
#include "util/error.h"

void ft_probe_name(const ft_probe *p, char *buf, size_t len)
{
    switch (p->kind) {
    case FT_PROBE_FIGURE:
        snprintf(buf, len, "%s", p->figure);
        return;
    case FT_PROBE_DECAY_AT:
        snprintf(buf, len, "decay_at_%ghz_db_per_m", p->f_hz);
        return;
    case FT_PROBE_RECEPTANCE_AT: {
        char at[32];
        ft_position_label(&p->at, at, sizeof at);
        if (p->response_offset != 0.0)
            snprintf(buf, len, "receptance_at_%ghz_%s%+gm_m_per_n", p->f_hz, at, p->response_offset);
        else
            snprintf(buf, len, "receptance_at_%ghz_%s_m_per_n", p->f_hz, at);
        return;
    }
    case FT_PROBE_DECAY_RATE:
        snprintf(buf, len, "decay_rate_%g_%ghz_db_per_m", p->f_hz, p->f_hi_hz);
        return;
    case FT_PROBE_STOP_WIDTH_AT:
        snprintf(buf, len, "stop_width_at_%ghz_hz", p->f_hz);
        return;
    }
    snprintf(buf, len, "?");
}

const char *ft_probe_unit(const ft_probe *p)
{
    switch (p->kind) {
    case FT_PROBE_FIGURE: {
        size_t n;
        const ft_figure_entry *cat = ft_figure_catalogue(&n);
        for (size_t i = 0; i < n; i++) {
            const char *hole = strstr(cat[i].pattern, "<f>");
            const size_t pre = hole ? (size_t)(hole - cat[i].pattern) : strlen(cat[i].pattern);
            if (hole ? !strncmp(p->figure, cat[i].pattern, pre)
                     : !strcmp(p->figure, cat[i].pattern))
                return cat[i].unit;
        }
        return "";
    }
    case FT_PROBE_DECAY_AT:
    case FT_PROBE_DECAY_RATE: return "dB/m";
    case FT_PROBE_RECEPTANCE_AT: return "m/N";
    case FT_PROBE_STOP_WIDTH_AT: return "Hz";
    }
    return "";
}

ft_status ft__point_load(ft__point *p, const ft_study_source *src, const ft_override *ov,
                         size_t n)
{
    memset(p, 0, sizeof *p);
    ft_diag diag;
    memset(&diag, 0, sizeof diag);
    const ft_status st = src->study(src->user, ov, n, &p->set, &diag);
    if (st != FT_OK) {
        char line[1536];
        ft_diag_format(&diag, line, sizeof line);
        return ft__fail(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID, "%s", line);
    }
    p->has_set = 1;
    if (p->set.n_cases != 1) {
        ft__point_free(p);
        return ft__fail(FT_ERR_INVALID, "the study source gave %zu cases (one expected)",
                        p->set.n_cases);
    }
    return FT_OK;
}

void ft__point_free(ft__point *p)
{
    ft_run_destroy(p->run);
    if (p->has_cell)
        ft_cell_free(&p->cell);
    if (p->has_set)
        ft_study_set_free(&p->set);
    memset(p, 0, sizeof *p);
}

ft_status ft__point_cell(ft__point *p, const ft_cell **cell)
{
    if (!p->has_cell) {
        char err[512];
        const ft_status st = ft_study_build_cell(&p->set.cases[0].study, &p->cell, err, sizeof err);
        if (st != FT_OK)
            return ft__fail(st == FT_ERR_NOMEM ? st : FT_ERR_INVALID, "%s", err);
        p->has_cell = 1;
    }
    *cell = &p->cell;
    return FT_OK;
}

/* The analysis of the catalogue entry a figure belongs to (NULL: unknown figure). */
static const char *figure_analysis(const char *figure)
{
    size_t n;
    const ft_figure_entry *cat = ft_figure_catalogue(&n);
    for (size_t i = 0; i < n; i++) {
        const char *hole = strstr(cat[i].pattern, "<f>");
        if (hole ? !strncmp(figure, cat[i].pattern, (size_t)(hole - cat[i].pattern))
                       && strlen(figure) > strlen(hole + 3)
                       && !strcmp(figure + strlen(figure) - strlen(hole + 3), hole + 3)
                 : !strcmp(figure, cat[i].pattern))
            return cat[i].analysis;
    }
    return NULL;
}

/* A headline figure: the runner on the point's study with only the analysis the figure comes
 * from (the others cannot change it and may cost much more). */
static ft_status figure_value(ft__point *p, const char *figure, double *value)
{
    const char *analysis = figure_analysis(figure);
    if (!analysis)
        return ft__fail(FT_ERR_INVALID, "unknown figure %s (floqtrack figures lists them)", figure);
    if (!p->run) {
        ft_study s = p->set.cases[0].study; /* a shallow copy: the runner only reads it */
        s.bands_enabled &= !strcmp(analysis, "bands");
        s.receptance_enabled &= !strcmp(analysis, "receptance");
        s.moving_enabled &= !strcmp(analysis, "moving_load");
        s.time_domain_enabled &= !strcmp(analysis, "time_domain");
        s.crosscheck_enabled &= !strcmp(analysis, "crosscheck");
        const ft_run_options o = {.layout_metrics = !strcmp(analysis, "layout")};
        const ft_status st = ft_run_case(&p->run, &s, &o);
        if (st != FT_OK)
            return st;
    }
    const ft_figure *f = ft_run_find_figure(p->run, figure);
    *value = f ? f->value : NAN;
    return FT_OK;
}

static ft_status decay_at(const ft_cell *cell, double f_hz, double *value)
{
    ft_floquet *fq = NULL;
    const ft_floquet_options o = {.f_max_hz = f_hz};
    ft_bloch_wave waves[2];
    ft_status st = ft_floquet_create(&fq, cell, &o);
    if (st == FT_OK)
        st = ft_floquet_solve(fq, 2.0 * M_PI * f_hz, 0, waves);
    if (st != FT_OK)
        ft__fail(st, "decay at %g Hz: %s", f_hz, ft_floquet_errmsg(fq));
    else
        *value = -20.0 / log(10.0) * creal(waves[0].mu) / cell->period;
    ft_floquet_destroy(fq);
    return st;
}

static ft_status receptance_at(const ft__point *p, const ft_cell *cell, const ft_probe *pr,
                               double *value)
{
    const ft_study *s = &p->set.cases[0].study;
    const double xl = ft_position_x(cell, &pr->at), xr = xl + pr->response_offset;
    ft_receptance_plan *plan = NULL;
    double complex a;
    ft_status st = ft_receptance_plan_create_defects(&plan, cell, s->defects, s->n_defects, &xl, 1,
                                                     &xr, 1, pr->f_hz);
    if (st == FT_OK)
        st = ft_receptance_eval(plan, 2.0 * M_PI * pr->f_hz, 0, &a);
    if (st != FT_OK)
        ft__fail(st, "receptance at %g Hz: %s", pr->f_hz,
                 ft_receptance_errmsg(plan));
    else
        *value = cabs(a);
    ft_receptance_plan_destroy(plan);
    return st;
}

/* The mean EN 15461 decay rate over the one-third octave bands whose centres 1000 10^(k/10) Hz
 * lie from f_lo to f_hi (the centres named by their nominal values: 500 stands for 501.2 Hz). */
static ft_status decay_rate_bands(const ft_cell *cell, double f_lo, double f_hi, double *value)
{
    const long k0 = lround(10.0 * log10(f_lo / 1000.0)), k1 = lround(10.0 * log10(f_hi / 1000.0));
    double fc[64], dr[64];
    size_t n = 0;
    for (long k = k0; k <= k1 && n < 64; k++)
        fc[n++] = 1000.0 * pow(10.0, (double)k / 10.0);
    if (n == 0)
        return ft__fail(FT_ERR_INVALID, "decay rate: no one-third octave band from %g to %g Hz",
                        f_lo, f_hi);
    const ft_status st = ft_en15461_bands(cell, -1.0, fc, n, 0.0, dr);
    if (st != FT_OK)
        return st;
    double sum = 0.0;
    for (size_t i = 0; i < n; i++)
        sum += dr[i];
    *value = sum / (double)n;
    return FT_OK;
}

/* The width of the stopping band that holds f (0 in a passing band): the band edges of the
 * undamped model around f, the search range widened until the band closes inside it (the band
 * below the cut-on frequency starts at 0 Hz: its lower edge is taken as 0 once the range reaches
 * below f / 100). */
static ft_status stop_width_at(const ft_cell *cell, double f, double *value)
{
    for (double w = 1.25; w < 1e3; w *= 2.0) {
        const ft_bands_request rq = {.f_min = f / w, .f_max = f * w, .points = 2};
        ft_bands_plan *plan = NULL;
        ft_bands_result res;
        ft_status st = ft_bands_plan_create(&plan, cell, &rq);
        if (st == FT_OK)
            st = ft_bands_execute(plan, &res);
        if (st != FT_OK) {
            ft__fail(st, "stopping band at %g Hz: %s", f,
                     ft_bands_errmsg(plan));
            ft_bands_plan_destroy(plan);
            return st;
        }
        ft_bands_plan_destroy(plan);
        int closed = 1;
        *value = 0.0;
        for (size_t i = 0; i < res.n_bands; i++)
            if (res.bands[i].f_lo_hz <= f && f <= res.bands[i].f_hi_hz) {
                if (res.bands[i].kind == FT_BAND_STOP) {
                    const double lo = i > 0 ? res.bands[i].f_lo_hz : 0.0;
                    *value = res.bands[i].f_hi_hz - lo;
                    closed = (i > 0 || w > 100.0) && i + 1 < res.n_bands;
                }
                break;
            }
        ft_bands_result_free(&res);
        if (closed)
            return FT_OK;
    }
    return ft__fail(FT_ERR_NUMERIC, "stopping band at %g Hz: it reaches beyond %g Hz", f, 1e3 * f);
}

ft_status ft__probe_eval(ft__point *p, const ft_probe *pr, double *value)
{
    *value = NAN;
    if (pr->kind == FT_PROBE_FIGURE)
        return figure_value(p, pr->figure, value);
    const ft_cell *cell;
    ft_status st = ft__point_cell(p, &cell);
    if (st != FT_OK)
        return st;
    switch (pr->kind) {
    case FT_PROBE_DECAY_AT: return decay_at(cell, pr->f_hz, value);
    case FT_PROBE_RECEPTANCE_AT: return receptance_at(p, cell, pr, value);
    case FT_PROBE_DECAY_RATE: return decay_rate_bands(cell, pr->f_hz, pr->f_hi_hz, value);
    case FT_PROBE_STOP_WIDTH_AT: return stop_width_at(cell, pr->f_hz, value);
    case FT_PROBE_FIGURE: break;
    }
    return ft__fail(FT_ERR_INVALID, "unknown probe kind %d", (int)pr->kind);
}
