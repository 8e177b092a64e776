/* floqtrack — the command-line tool.
 *
 *   floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]
 *   floqtrack check STUDY [--set key.path=value]...
 *
 * Data flow: study file -> cases -> cell -> analyses -> result tables -> staged files ->
 * commit -> plots. Everything is computed before the first file is created, so a study or
 * numerical error leaves nothing behind. Exit status: 0 success, 1 numerical or I/O failure,
 * 2 usage or study-file error.
 */
#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "floqtrack/floqtrack.h"
#include "output/output.h"
#include "study/study_json.h"
#include "util/util.h"

enum { EXIT_NUMERIC = 1, EXIT_USAGE = 2 };

typedef struct cli_options {
    const char *command;
    const char *study;
    const char *outdir;
    ft_override *overrides;
    size_t n_overrides;
    int no_plot;
    int quiet;
} cli_options;

typedef struct case_result {
    ft_bands_result bands;
    int has_bands;
    ft_receptance_result rec;
    int has_rec;
    ft_moving_continuous_result mov;
    int has_mov;
    int mov_equivalent;            /* 1: discrete supports smeared into a foundation    */
    ft_spring mov_foundation;
    size_t n_const;
    double *const_speed, *const_w; /* constant load F0: |w| under the load against speed */
    size_t n_profile;              /* profiles around the load: 3 speeds x PROFILE_N       */
    double *prof_speed, *prof_xi;
    double complex *prof_w;
    ft_layout_metrics metrics;     /* compare: headline figures of the variant          */
    int has_metrics;
    ft_time_domain_summary *td;    /* time domain: one summary per speed                */
    size_t n_td;
    size_t n_hist;
    FILE *hist[FT_STUDY_MAX_HISTORY]; /* history rows, streamed to temporary files       */
    char hist_name[FT_STUDY_MAX_HISTORY][64];
    ft_crosscheck_result cross;
    int has_cross;
    size_t n_sup;                  /* settlement: supports of the finite track          */
    double *sup_x, *sup_force, *sup_settle, *sup_gap;
    ft_time_domain_summary *td2;   /* the sweep again over the settled track            */
    ft_moving_periodic_result per; /* moving constant load on the periodic track          */
    int has_per;
    ft_moving_periodic_result osc; /* moving oscillating load F at every f > 0 of the grid */
    int has_osc;
} case_result;

static void usage(FILE *f)
{
    fputs("usage: floqtrack run STUDY -o OUTDIR [--set key.path=value]... [--no-plot] [--quiet]\n"
          "       floqtrack check STUDY [--set key.path=value]...\n"
          "       floqtrack --version\n"
          "\n"
          "run    computes every analysis of the study and writes its tables (CSV), run.json\n"
          "       and plots into OUTDIR (a sweep writes OUTDIR/case-NNN/ and OUTDIR/cases.csv)\n"
          "check  validates the study and prints what it describes, writes nothing\n"
          "\n"
          "--set key.path=value  override a study key (value in YAML), e.g. --set layout.spacing=0.65\n"
          "--no-plot             do not render plots (batch runs)\n"
          "--quiet               print nothing but errors\n"
          "exit status: 0 ok, 1 numerical or I/O failure, 2 usage or study-file error\n",
          f);
}

static int parse_args(int argc, char **argv, cli_options *o)
{
    memset(o, 0, sizeof *o);
    if (argc < 2) {
        usage(stderr);
        return -1;
    }
    o->command = argv[1];
    o->overrides = calloc((size_t)argc, sizeof *o->overrides);
    if (!o->overrides)
        return -1;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (++i >= argc) {
                fprintf(stderr, "floqtrack: %s needs a folder\n", a);
                return -1;
            }
            o->outdir = argv[i];
        } else if (!strcmp(a, "--set")) {
            if (++i >= argc || !strchr(argv[i], '=')) {
                fprintf(stderr, "floqtrack: --set needs key.path=value\n");
                return -1;
            }
            char *eq = strchr(argv[i], '=');
            *eq = '\0';
            o->overrides[o->n_overrides].path = argv[i];
            o->overrides[o->n_overrides].value = eq + 1;
            o->n_overrides++;
        } else if (!strcmp(a, "--no-plot")) {
            o->no_plot = 1;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            o->quiet = 1;
        } else if (a[0] == '-') {
            fprintf(stderr, "floqtrack: unknown option %s\n", a);
            return -1;
        } else if (!o->study) {
            o->study = a;
        } else {
            fprintf(stderr, "floqtrack: unexpected argument %s\n", a);
            return -1;
        }
    }
    if (!o->study) {
        fprintf(stderr, "floqtrack: %s needs a study file\n", o->command);
        return -1;
    }
    if (!strcmp(o->command, "run") && !o->outdir) {
        fprintf(stderr, "floqtrack: run needs an output folder (-o OUTDIR)\n");
        return -1;
    }
    return 0;
}

/* ---- analyses ------------------------------------------------------------------------- */

/* The foundation of the continuous moving-load analysis: the layout's own for a continuous
 * layout, else the supports smeared over the period (static dynamic stiffness per metre, its
 * loss factor from the phase of K at omega -> 0). */
static ft_spring moving_foundation(const ft_cell *cell, int *equivalent)
{
    *equivalent = !cell->continuous;
    if (cell->continuous)
        return cell->foundation;
    double complex k = 0.0;
    for (size_t i = 0; i < cell->n_bodies; i++) {
        const ft_support *s = &cell->bodies[i].support;
        if (s->kind == FT_SUPPORT_RIGID)
            continue;
        k += (double)cell->bodies[i].n_fasteners * ft_support_point_stiffness(s, 1e-9);
    }
    k /= cell->period;
    ft_spring f = {creal(k), creal(k) > 0.0 ? cimag(k) / creal(k) : 0.0, 0.0};
    return f;
}

/* One error line: "FILE: [case 3: | variant soft: ]message". */
static void report(const char *file, const char *label, const char *msg)
{
    if (label)
        fprintf(stderr, "%s: %s: %s\n", file, label, msg);
    else
        fprintf(stderr, "%s: %s\n", file, msg);
}

/* One periodic-track moving-load solve of the whole (V, f) grid of pr into *out. Every point
 * must have converged: a point whose quadrature missed its tolerance is an error, never a
 * table row. Returns 0 or an exit status (the message is printed, prefixed by what). */
static int periodic_solve(const char *file, const char *label, const ft_cell *cell,
                          const ft_moving_periodic_request *pr, const char *what,
                          ft_moving_periodic_result *out)
{
    char err[512], msg[768];
    ft_moving_periodic_plan *pp = NULL;
    ft_status st = ft_moving_periodic_check_request(cell, pr, err, sizeof err);
    if (st != FT_OK) {
        snprintf(msg, sizeof msg, "%s: %s", what, err);
        report(file, label, msg);
        return EXIT_USAGE;
    }
    st = ft_moving_periodic_plan_create(&pp, cell, pr);
    if (st == FT_OK)
        st = ft_moving_periodic_execute(pp, out);
    if (st != FT_OK) {
        snprintf(msg, sizeof msg, "%s: %s", what,
                 pp ? ft_moving_periodic_errmsg(pp) : ft_status_string(st));
        report(file, label, msg);
        ft_moving_periodic_plan_destroy(pp);
        return st == FT_ERR_INVALID ? EXIT_USAGE : EXIT_NUMERIC;
    }
    ft_moving_periodic_plan_destroy(pp);
    for (size_t i = 0; i < out->n_speeds * out->n_freq; i++) {
        const ft_moving_periodic_point *q = &out->points[i];
        if (!q->converged) {
            snprintf(msg, sizeof msg, "%s: the quadrature did not converge at %g m/s, %g Hz "
                     "(estimated error %.3g of |w|)", what, q->speed_m_s, q->f_hz,
                     q->quad_error_m / cabs(q->mean_m));
            report(file, label, msg);
            return EXIT_NUMERIC;
        }
    }
    return 0;
}

static int run_moving(const char *file, const char *label, const ft_cell *cell,
                      const ft_study_moving *m, case_result *res)
{
    char err[512];
    res->mov_foundation = moving_foundation(cell, &res->mov_equivalent);
    if (!(res->mov_foundation.stiffness > 0.0)) {
        report(file, label, "moving_load: the track has no elastic support to smear "
                                      "into a foundation (rigid supports)");
        return EXIT_USAGE;
    }
    ft_moving_request rq = {.speed_min_m_s = m->speed_min, .speed_max_m_s = m->speed_max,
                            .n_speeds = m->speed_points, .f_min_hz = m->f_min,
                            .f_max_hz = m->f_max, .n_freq = m->f_points, .force_n = m->F};
    const int damped = res->mov_foundation.loss_factor > 0.0 || res->mov_foundation.damping > 0.0
                       || cell->rail.loss_factor > 0.0;
    rq.outputs = FT_MOVING_OUT_REGIONS | FT_MOVING_OUT_BOUNDARIES | FT_MOVING_OUT_CRITICAL
                 | (damped ? FT_MOVING_OUT_RESPONSE : 0u);
    ft_moving_continuous_plan *plan = NULL;
    ft_status st = ft_moving_continuous_plan_create(&plan, &cell->rail, &res->mov_foundation, &rq);
    if (st == FT_ERR_INVALID) {
        ft_moving_continuous_check_request(&cell->rail, &res->mov_foundation, &rq, err, sizeof err);
        char msg[600];
        snprintf(msg, sizeof msg, "moving_load: %s", err);
        report(file, label, msg);
        return EXIT_USAGE;
    }
    if (st == FT_OK)
        st = ft_moving_continuous_execute(plan, &res->mov);
    if (st != FT_OK) {
        char msg[600];
        snprintf(msg, sizeof msg, "moving_load: %s",
                 plan ? ft_moving_continuous_errmsg(plan) : ft_status_string(st));
        report(file, label, msg);
        ft_moving_continuous_plan_destroy(plan);
        return st == FT_ERR_NOMEM || st == FT_ERR_NUMERIC ? EXIT_NUMERIC : EXIT_USAGE;
    }
    ft_moving_continuous_plan_destroy(plan);
    res->has_mov = 1;
    if (damped) {
        /* the deflection profile around the load under F0 (or F at the lowest frequency) at
         * the lowest, middle and highest speed, 20 m either side */
        enum { PROFILE_N = 401 };
        const double vs[3] = {m->speed_min, 0.5 * (m->speed_min + m->speed_max), m->speed_max};
        const double force = m->F0 > 0.0 ? m->F0 : m->F;
        const double f0 = m->F0 > 0.0 ? 0.0 : m->f_min;
        res->prof_speed = malloc(3 * PROFILE_N * sizeof *res->prof_speed);
        res->prof_xi = malloc(3 * PROFILE_N * sizeof *res->prof_xi);
        res->prof_w = malloc(3 * PROFILE_N * sizeof *res->prof_w);
        if (!res->prof_speed || !res->prof_xi || !res->prof_w)
            return EXIT_NUMERIC;
        for (int k = 0; k < 3; k++) {
            double *xi = res->prof_xi + k * PROFILE_N;
            for (int j = 0; j < PROFILE_N; j++) {
                xi[j] = -20.0 + 40.0 * j / (PROFILE_N - 1);
                res->prof_speed[k * PROFILE_N + j] = vs[k];
            }
            st = ft_moving_continuous_response(&cell->rail, &res->mov_foundation, vs[k], f0, force,
                                               xi, PROFILE_N, res->prof_w + k * PROFILE_N);
            if (st != FT_OK) {
                snprintf(err, sizeof err, "moving_load: profile at %g m/s: %s", vs[k],
                         ft_status_string(st));
                report(file, label, err);
                return EXIT_NUMERIC;
            }
        }
        res->n_profile = 3 * PROFILE_N;
    }
    if (res->mov_equivalent) {
        /* The periodic track itself under the constant load F0 (or 1 N): the displacement
         * under the load over a sleeper passage, against speed, and its resonances; then, with
         * periodic_oscillating, under the oscillating load F (or 1 N) at every frequency f > 0
         * of the grid (f = 0 is the constant load again, scaled: periodic_response.csv). */
        double *v = malloc(m->speed_points * sizeof *v);
        double *f = malloc(m->f_points * sizeof *f);
        if (!v || !f) {
            free(v);
            free(f);
            return EXIT_NUMERIC;
        }
        for (size_t i = 0; i < m->speed_points; i++)
            v[i] = m->speed_points > 1 ? m->speed_min + (m->speed_max - m->speed_min) * (double)i
                                                            / (double)(m->speed_points - 1)
                                       : m->speed_min;
        size_t nf = 0;
        for (size_t i = 0; i < m->f_points; i++) {
            const double fi = m->f_points == 1 ? m->f_min
                              : i + 1 == m->f_points
                                  ? m->f_max
                                  : m->f_min + (m->f_max - m->f_min) * (double)i
                                                   / (double)(m->f_points - 1);
            if (fi > 0.0 && m->periodic_oscillating)
                f[nf++] = fi;
        }
        ft_moving_periodic_request pr = {.speeds_m_s = v, .n_speeds = m->speed_points,
                                         .force_n = m->F0 > 0.0 ? m->F0 : 1.0};
        int rc = periodic_solve(file, label, cell, &pr, "moving_load (periodic track)",
                                &res->per);
        res->has_per = rc == 0;
        if (rc == 0 && nf > 0) {
            pr.f_hz = f;
            pr.n_freq = nf;
            pr.force_n = m->F > 0.0 ? m->F : 1.0;
            rc = periodic_solve(file, label, cell, &pr,
                                "moving_load (periodic track, oscillating load)", &res->osc);
            res->has_osc = rc == 0;
        }
        free(v);
        free(f);
        if (rc != 0)
            return rc;
    }
    if (m->F0 > 0.0 && damped) {
        res->n_const = m->speed_points;
        res->const_speed = malloc(res->n_const * sizeof *res->const_speed);
        res->const_w = malloc(res->n_const * sizeof *res->const_w);
        if (!res->const_speed || !res->const_w)
            return EXIT_NUMERIC;
        for (size_t i = 0; i < res->n_const; i++) {
            const double v = res->n_const > 1 ? m->speed_min + (m->speed_max - m->speed_min)
                                                               * (double)i / (double)(res->n_const - 1)
                                              : m->speed_min;
            const double xi = 0.0;
            double complex w;
            st = ft_moving_continuous_response(&cell->rail, &res->mov_foundation, v, 0.0, m->F0,
                                               &xi, 1, &w);
            if (st != FT_OK) {
                snprintf(err, sizeof err, "moving_load: constant load at %g m/s: %s", v,
                         ft_status_string(st));
                report(file, label, err);
                return EXIT_NUMERIC;
            }
            res->const_speed[i] = v;
            res->const_w[i] = cabs(w);
        }
    }
    return 0;
}

/* History rows go straight to a temporary file: a long run is never held in memory. */
static int history_row(const ft_time_domain_history_row *row, void *user)
{
    char line[5 * FT_FMT_DOUBLE_MAX + 8];
    const double v[5] = {row->t_s, row->x_m, row->contact_n, row->w_rail_m, row->w_wheel_m};
    size_t n = 0;
    for (int i = 0; i < 5; i++) {
        n += ft_fmt_double17(v[i], line + n);
        line[n++] = i < 4 ? ',' : '\n';
    }
    return fwrite(line, 1, n, (FILE *)user) == n ? 0 : -1;
}

/* A progress line on a terminal (stderr) for the time-domain sweeps; off with --quiet or when
 * stderr is not a terminal. */
static int progress_on;

static void td_progress(size_t done, size_t total, void *user)
{
    const char *what = user;
    char bar[31];
    const size_t w = 30, k = total ? done * w / total : w;
    for (size_t i = 0; i < w; i++)
        bar[i] = i < k ? '#' : '.';
    bar[w] = '\0';
    fprintf(stderr, "\r%s: [%s] %zu/%zu speeds%s", what, bar, done, total,
            done == total ? "\n" : "");
    fflush(stderr);
}

/* Hettler: the peak sleeper-ballast forces of a run at the settling speed give each sleeper's
 * settlement after N cycles; the uneven part becomes hanging-sleeper gaps (the sleepers the
 * wheel passes inside the result window, where every sleeper saw the full load), and the sweep
 * runs again over the settled track. */
static int settle_and_rerun(const char *file, const char *label, const ft_cell *cell,
                            const ft_study_time_domain *t, const ft_time_domain_request *rq0,
                            ft_time_domain_plan *plan, case_result *res)
{
    char err[1024];
    ft_time_domain_plan_info info;
    ft_time_domain_plan_info_get(plan, &info);
    const size_t n = info.n_supports;
    const double k = t->speeds.unit == FT_TD_SPEED_KM_H ? 1.0 / 3.6 : 1.0;
    res->sup_x = calloc(n ? n : 1, sizeof *res->sup_x);
    res->sup_force = calloc(n ? n : 1, sizeof *res->sup_force);
    res->sup_settle = calloc(n ? n : 1, sizeof *res->sup_settle);
    res->sup_gap = calloc(n ? n : 1, sizeof *res->sup_gap);
    ft_time_domain_defect *defs = calloc(n + rq0->n_defects + 1, sizeof *defs);
    if (!res->sup_x || !res->sup_force || !res->sup_settle || !res->sup_gap || !defs) {
        free(defs);
        return EXIT_NUMERIC;
    }
    res->n_sup = n;
    ft_time_domain_summary sum;
    ft_status st = ft_time_domain_run_ballast(plan, t->settlement_speed * k, &sum, res->sup_force,
                                              res->sup_x);
    if (st == FT_OK)
        st = ft_time_domain_hettler(res->sup_force, n, t->settlement_cycles, 0.0, 0.0,
                                    res->sup_settle);
    size_t i0 = 0, i1 = 0, nd = 0;
    while (i0 < n && res->sup_x[i0] < info.window_start)
        i0++;
    i1 = i0;
    while (i1 < n && res->sup_x[i1] <= info.window_end)
        i1++;
    if (st == FT_OK && i1 > i0)
        st = ft_time_domain_hanging_defects(res->sup_x + i0, res->sup_settle + i0, i1 - i0, 0.0,
                                            defs, &nd);
    if (st != FT_OK) {
        snprintf(err, sizeof err, "time_domain settlement: %s", ft_time_domain_errmsg(plan));
        report(file, label, err);
        free(defs);
        return st == FT_ERR_INVALID ? EXIT_USAGE : EXIT_NUMERIC;
    }
    for (size_t d = 0; d < nd; d++)
        for (size_t i = i0; i < i1; i++)
            if (res->sup_x[i] == defs[d].x)
                res->sup_gap[i] = defs[d].settlement;
    for (size_t d = 0; d < rq0->n_defects; d++)
        defs[nd++] = rq0->defects[d];
    ft_time_domain_request rq = *rq0;
    rq.defects = defs;
    rq.n_defects = nd;
    ft_time_domain_plan *p2 = NULL;
    st = ft_time_domain_plan_create(&p2, cell, &rq);
    if (st == FT_OK) {
        res->td2 = calloc(res->n_td, sizeof *res->td2);
        st = res->td2 ? ft_time_domain_run_all_progress(p2, 2, res->td2,
                                                        progress_on ? td_progress : NULL,
                                                        (void *)"time domain, settled track")
                      : FT_ERR_NOMEM;
    }
    int rc = 0;
    if (st != FT_OK) {
        snprintf(err, sizeof err, "time_domain over the settled track: %s",
                 p2 ? ft_time_domain_errmsg(p2) : ft_status_string(st));
        report(file, label, err);
        rc = st == FT_ERR_INVALID || st == FT_ERR_UNSUPPORTED ? EXIT_USAGE : EXIT_NUMERIC;
    }
    ft_time_domain_plan_destroy(p2);
    free(defs);
    return rc;
}

static int run_time_domain(const char *file, const char *label, const ft_cell *cell,
                           const ft_study *study, case_result *res)
{
    const ft_study_time_domain *t = &study->time_domain;
    char err[1024];
    ft_time_domain_request rq;
    memset(&rq, 0, sizeof rq);
    rq.speeds = t->speeds;
    rq.vehicle = t->vehicle;
    rq.rail_surface = t->surface;
    rq.track_length = t->track_length;
    rq.dt = t->dt;
    rq.f_max_hz = t->f_max;
    rq.omega_ref = 2.0 * M_PI * t->damping_frequency; /* 0: the module's choice per speed */
    ft_time_domain_profile prof = {0, NULL, NULL};
    ft_time_domain_defect defs[FT_STUDY_MAX_DEFECTS];
    for (size_t i = 0; i < study->n_defects; i++) {
        const ft_defect *d = &study->defects[i];
        memset(&defs[i], 0, sizeof defs[i]);
        defs[i].x = ft_sleeper_x(cell, d->sleeper);
        defs[i].kind = d->kind == FT_DEFECT_HANGING   ? FT_TD_DEFECT_HANGING
                       : d->kind == FT_DEFECT_MISSING ? FT_TD_DEFECT_MISSING
                                                      : FT_TD_DEFECT_FRACTURED;
        defs[i].settlement = d->gap;
        defs[i].pad_factor = defs[i].ballast_factor = d->stiffness_factor;
    }
    rq.defects = defs;
    rq.n_defects = study->n_defects;
    if (t->surface.kind == FT_TD_SURFACE_MEASURED) {
        if (ft_time_domain_profile_read_csv(t->profile_file, &prof, err, sizeof err) != FT_OK) {
            report(file, label, err);
            return EXIT_USAGE;
        }
        rq.rail_surface.profile_x = prof.x;
        rq.rail_surface.profile_z = prof.z;
        rq.rail_surface.profile_n = prof.n;
    }
    ft_time_domain_plan *plan = NULL;
    ft_status st = ft_time_domain_plan_create(&plan, cell, &rq);
    int rc = 0;
    if (st != FT_OK) {
        snprintf(err, sizeof err, "time_domain: %s",
                 plan ? ft_time_domain_errmsg(plan) : ft_status_string(st));
        report(file, label, err);
        rc = st == FT_ERR_NOMEM || st == FT_ERR_NUMERIC ? EXIT_NUMERIC : EXIT_USAGE;
        goto out;
    }
    res->n_td = ft_time_domain_speed_count(&t->speeds);
    res->td = calloc(res->n_td, sizeof *res->td);
    if (!res->td) {
        rc = EXIT_NUMERIC;
        goto out;
    }
    st = ft_time_domain_run_all_progress(plan, 2, res->td, progress_on ? td_progress : NULL,
                                         (void *)"time domain");
    for (size_t h = 0; st == FT_OK && h < t->n_history; h++) {
        const double k = t->speeds.unit == FT_TD_SPEED_KM_H ? 1.0 / 3.6 : 1.0;
        ft_time_domain_summary sum;
        FILE *f = tmpfile();
        if (!f) {
            st = FT_ERR_IO;
            break;
        }
        res->hist[res->n_hist] = f;
        snprintf(res->hist_name[res->n_hist], sizeof res->hist_name[0], "history_%g", t->history[h]);
        res->n_hist++;
        fputs("t_s,x_m,contact_n,w_rail_m,w_wheel_m\n", f);
        st = ft_time_domain_run(plan, t->history[h] * k, &sum, history_row, f);
        if (st == FT_OK && (fflush(f) != 0 || ferror(f)))
            st = FT_ERR_IO;
    }
    if (st != FT_OK) {
        snprintf(err, sizeof err, "time_domain: %s", ft_time_domain_errmsg(plan));
        report(file, label, err);
        rc = st == FT_ERR_INVALID ? EXIT_USAGE : EXIT_NUMERIC;
    }
    if (rc == 0 && t->settlement)
        rc = settle_and_rerun(file, label, cell, t, &rq, plan, res);
out:
    ft_time_domain_plan_destroy(plan);
    ft_time_domain_profile_free(&prof);
    return rc;
}

static int run_case(const char *file, const char *label, const ft_study *study,
                    int want_metrics, case_result *res)
{
    char err[512];
    ft_cell cell;
    ft_status st = ft_study_build_cell(study, &cell, err, sizeof err);
    if (st != FT_OK) {
        report(file, label, err);
        return st == FT_ERR_NOMEM ? EXIT_NUMERIC : EXIT_USAGE;
    }
    int rc = 0;
    if (study->bands_enabled) {
        ft_bands_plan *plan = NULL;
        st = ft_bands_plan_create(&plan, &cell, &study->bands);
        if (st == FT_OK)
            st = ft_bands_execute(plan, &res->bands);
        if (st != FT_OK) {
            report(file, label, plan ? ft_bands_errmsg(plan) : ft_status_string(st));
            rc = st == FT_ERR_INVALID ? EXIT_USAGE : EXIT_NUMERIC;
        } else {
            res->has_bands = 1;
        }
        ft_bands_plan_destroy(plan);
    }
    if (rc == 0 && study->receptance_enabled) {
        const ft_study_receptance *sr = &study->receptance;
        ft_receptance_request rq = {
            .f_min = sr->f_min, .f_max = sr->f_max, .points = sr->points,
            .log_spacing = sr->log_spacing, .n_load = sr->n_load, .load_at = sr->load_at,
            .n_resp = sr->n_resp, .response_offsets = sr->response_at,
            .tdr_load_offset = sr->tdr_load_at.kind == FT_POS_MIDSPAN ? -1.0
                               : sr->tdr_load_at.kind == FT_POS_SUPPORT ? 0.0
                                                                        : sr->tdr_load_at.offset,
            .n_defects = study->n_defects, .defects = study->defects};
        char msg[512];
        st = ft_receptance_analyse(&cell, &rq, &res->rec, msg, sizeof msg);
        if (st != FT_OK) {
            report(file, label, msg);
            rc = st == FT_ERR_INVALID ? EXIT_USAGE : EXIT_NUMERIC;
        } else {
            res->has_rec = 1;
        }
    }
    if (rc == 0 && study->moving_enabled)
        rc = run_moving(file, label, &cell, &study->moving, res);
    if (rc == 0 && study->time_domain_enabled)
        rc = run_time_domain(file, label, &cell, study, res);
    if (rc == 0 && study->crosscheck_enabled) {
        st = ft_crosscheck_run(&cell, &study->crosscheck, &res->cross, err, sizeof err);
        if (st != FT_OK) {
            report(file, label, err);
            rc = st == FT_ERR_INVALID ? EXIT_USAGE : EXIT_NUMERIC;
        } else {
            res->has_cross = 1;
        }
    }
    if (rc == 0 && want_metrics) {
        st = ft_layout_metrics_compute(&cell, &res->metrics, err, sizeof err);
        if (st != FT_OK) {
            report(file, label, err);
            rc = st == FT_ERR_INVALID ? EXIT_USAGE : EXIT_NUMERIC;
        } else {
            res->has_metrics = 1;
        }
    }
    ft_cell_free(&cell);
    return rc;
}

/* ---- writing -------------------------------------------------------------------------- */

static struct json_object *jdouble(double v) { return json_object_new_double(v); }

static struct json_object *bands_summary(const ft_bands_result *r)
{
    struct json_object *o = json_object_new_object();
    struct json_object *bands = json_object_new_array();
    for (size_t i = 0; i < r->n_bands; i++) {
        struct json_object *b = json_object_new_object();
        json_object_object_add(b, "kind",
                               json_object_new_string(r->bands[i].kind == FT_BAND_PASS ? "pass" : "stop"));
        json_object_object_add(b, "f_lo_hz", jdouble(r->bands[i].f_lo_hz));
        json_object_object_add(b, "f_hi_hz", jdouble(r->bands[i].f_hi_hz));
        json_object_object_add(b, "n_propagating", json_object_new_int(r->bands[i].n_propagating));
        json_object_array_add(bands, b);
    }
    json_object_object_add(o, "period_m", jdouble(r->period_m));
    json_object_object_add(o, "n_frequencies", json_object_new_int64((int64_t)r->n_freq));
    json_object_object_add(o, "n_waves", json_object_new_int64((int64_t)r->n_waves));
    json_object_object_add(o, "bands", bands);
    json_object_object_add(o, "solve_s", jdouble(r->solve_seconds));
    json_object_object_add(o, "edges_s", jdouble(r->edges_seconds));
    return o;
}

static int stage_json(ft_stage *stage, const char *name, struct json_object *j)
{
    char err[512];
    size_t len = 0;
    const char *text = json_object_to_json_string_length(
        j, JSON_C_TO_STRING_PRETTY | JSON_C_TO_STRING_NOSLASHESCAPE, &len);
    char *copy = malloc(len + 2);
    if (!copy)
        return -1;
    memcpy(copy, text, len);
    copy[len] = '\n';
    ft_status st = ft_stage_text(stage, name, copy, len + 1, err, sizeof err);
    free(copy);
    if (st != FT_OK) {
        fprintf(stderr, "floqtrack: %s\n", err);
        return -1;
    }
    return 0;
}

/* km/h for tables, without the round-off of the m/s round trip (1e-9 km/h). */
static double kmh(double v_m_s) { return nearbyint(3.6 * v_m_s * 1e9) / 1e9; }

/* The columns of one result table. */
typedef struct table_spec {
    size_t n_cols;
    const char *const *names;
    const ft_column_type *types;
} table_spec;

/* Create n tables from their column specs; on failure none is left. */
static ft_status create_tables(ft_table **t, const table_spec *spec, size_t n)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < n; i++)
        t[i] = NULL;
    for (size_t i = 0; i < n && st == FT_OK; i++)
        st = ft_table_create(&t[i], spec[i].n_cols, spec[i].names, spec[i].types);
    if (st != FT_OK)
        for (size_t i = 0; i < n; i++) {
            ft_table_destroy(t[i]);
            t[i] = NULL;
        }
    return st;
}

/* receptance.csv, decay_rate.csv, tdr_third_octave.csv and resonances.csv */
static ft_status receptance_tables(const ft_receptance_result *r, const ft_study_receptance *sr,
                                   ft_table *t[5])
{
    static const char *const mn[] = {"mode", "f_hz"};
    static const ft_column_type mt[] = {FT_COL_INT, FT_COL_DOUBLE};
    static const char *const rn[] = {"f_hz", "load_at", "response_at", "re_m_per_n",
                                     "im_m_per_n", "abs_m_per_n", "phase_deg"};
    static const ft_column_type rt[] = {FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const dn[] = {"f_hz", "decay_db_per_m", "wave_decay_db_per_m"};
    static const ft_column_type dt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const tn[] = {"f_hz", "decay_db_per_m"};
    static const ft_column_type tt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const sn[] = {"name", "f_hz", "abs_m_per_n", "position"};
    static const ft_column_type stt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_TEXT};
    const table_spec spec[5] = {{7, rn, rt}, {3, dn, dt}, {2, tn, tt}, {4, sn, stt}, {2, mn, mt}};
    ft_status st = create_tables(t, spec, 5);
    for (size_t k = 0; st == FT_OK && k < r->n_defect_modes; k++) {
        const double dv[] = {0, r->defect_modes_hz[k]};
        const long iv[] = {(long)k + 1, 0};
        st = ft_table_add_row(t[4], dv, iv, NULL);
    }
    /* response labels: the load's own label, or the position from the support in metres */
    char (*labels)[32] = calloc(r->n_load * r->n_resp, sizeof *labels);
    if (!labels)
        st = FT_ERR_NOMEM;
    for (size_t i = 0; st == FT_OK && i < r->n_load; i++)
        for (size_t j = 0; j < r->n_resp; j++) {
            if (j == 0) {
                snprintf(labels[i * r->n_resp], sizeof labels[0], "%s", r->load_labels[i]);
                continue;
            }
            const double base = sr->load_at[i].kind == FT_POS_OFFSET ? sr->load_at[i].offset : 0.0;
            ft_position p = {FT_POS_OFFSET, base + r->resp_offsets[j]};
            if (sr->load_at[i].kind == FT_POS_MIDSPAN)
                p.offset = NAN; /* resolved below against the cell */
            if (isnan(p.offset))
                snprintf(labels[i * r->n_resp + j], sizeof labels[0], "midspan%+.10g",
                         r->resp_offsets[j]);
            else
                ft_position_label(&p, labels[i * r->n_resp + j], sizeof labels[0]);
        }
    /* one block of rows per (load, response) pair, frequencies ascending */
    for (size_t i = 0; st == FT_OK && i < r->n_load; i++)
        for (size_t j = 0; st == FT_OK && j < r->n_resp; j++)
            for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
                const double complex a = r->alpha[(k * r->n_load + i) * r->n_resp + j];
                const double dv[] = {r->f_hz[k], 0, 0, creal(a), cimag(a), cabs(a),
                                     atan2(cimag(a), creal(a)) * 180.0 / M_PI};
                const char *const sv[] = {NULL, r->load_labels[i], labels[i * r->n_resp + j],
                                          NULL, NULL, NULL, NULL};
                st = ft_table_add_row(t[0], dv, NULL, sv);
            }
    for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
        const double dv[] = {r->f_hz[k], r->tdr_db_per_m[k], r->wave_decay_db_per_m[k]};
        st = ft_table_add_row(t[1], dv, NULL, NULL);
    }
    for (size_t k = 0; st == FT_OK && k < r->n_third; k++) {
        const double dv[] = {r->third_f_hz[k], r->third_db_per_m[k]};
        st = ft_table_add_row(t[2], dv, NULL, NULL);
    }
    for (size_t k = 0; st == FT_OK && k < r->n_resonances; k++) {
        const ft_resonance *x = &r->resonances[k];
        const double dv[] = {0, x->f_hz, x->abs_m_per_n, 0};
        const char *const sv[] = {x->name, NULL, NULL, x->position};
        st = ft_table_add_row(t[3], dv, NULL, sv);
    }
    free(labels);
    return st;
}

/* regions.csv, boundaries.csv, critical_speeds.csv, moving_response.csv, constant_load.csv */
static ft_status moving_tables(const case_result *res, ft_table *t[5])
{
    const ft_moving_continuous_result *r = &res->mov;
    static const char *const gn[] = {"speed_m_s", "f_hz", "V0", "Omega", "region",
                                     "n_propagating", "region_code"};
    static const ft_column_type gt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_TEXT, FT_COL_INT, FT_COL_INT};
    static const char *const bn[] = {"curve", "V0", "Omega", "speed_m_s", "f_hz"};
    static const ft_column_type bt[] = {FT_COL_INT, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};
    static const char *const cn[] = {"kind", "speed_m_s", "V0", "speed_kmh"};
    static const ft_column_type ct[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const rn[] = {"speed_m_s", "f_hz", "abs_w_under_load_m", "phase_deg"};
    static const ft_column_type rt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    static const char *const kn[] = {"speed_m_s", "speed_kmh", "abs_w_under_load_m"};
    static const ft_column_type kt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    const table_spec spec[5] = {{7, gn, gt}, {5, bn, bt}, {4, cn, ct}, {4, rn, rt}, {3, kn, kt}};
    ft_status st = create_tables(t, spec, 5);
    for (size_t i = 0; st == FT_OK && i < r->n_regions; i++) {
        const ft_moving_region_point *p = &r->regions[i];
        const double dv[] = {p->speed_m_s, p->f_hz, p->V0, p->Omega, 0, 0, 0};
        const long iv[] = {0, 0, 0, 0, 0, p->n_propagating, p->region};
        const char *const sv[] = {NULL, NULL, NULL, NULL, ft_moving_region_name(p->region), NULL,
                                  NULL};
        st = ft_table_add_row(t[0], dv, iv, sv);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_boundary; i++) {
        const ft_moving_boundary_point *p = &r->boundary[i];
        const double dv[] = {0, p->V0, p->Omega, p->speed_m_s, p->f_hz};
        const long iv[] = {p->curve, 0, 0, 0, 0};
        st = ft_table_add_row(t[1], dv, iv, NULL);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_critical; i++) {
        const ft_moving_critical_speed *p = &r->critical[i];
        const double dv[] = {0, p->speed_m_s, p->V0, kmh(p->speed_m_s)};
        const char *const sv[] = {ft_moving_critical_kind_name(p->kind), NULL, NULL, NULL};
        st = ft_table_add_row(t[2], dv, NULL, sv);
    }
    for (size_t i = 0; st == FT_OK && i < r->n_response; i++) {
        const ft_moving_response_point *p = &r->response[i];
        const double dv[] = {p->speed_m_s, p->f_hz, p->abs_w_under_load_m, p->phase_deg};
        st = ft_table_add_row(t[3], dv, NULL, NULL);
    }
    for (size_t i = 0; st == FT_OK && i < res->n_const; i++) {
        const double dv[] = {res->const_speed[i], kmh(res->const_speed[i]), res->const_w[i]};
        st = ft_table_add_row(t[4], dv, NULL, NULL);
    }
    return st;
}

/* Copy a history stream into a staged file. */
static ft_status emit_stream(int fd, const void *ctx, char *err, size_t errlen)
{
    FILE *f = (FILE *)ctx;
    char buf[65536];
    size_t n;
    rewind(f);
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        if (ft_output_write_all(fd, buf, n) != 0) {
            snprintf(err, errlen, "cannot write a history file");
            return FT_ERR_IO;
        }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

static ft_status time_domain_table(const ft_time_domain_summary *td, size_t n_td,
                                   const ft_time_domain_speeds *sp, ft_table **t)
{
    static const char *const n[] = {"speed_kmh", "f_min_n", "f_max_n", "f_mean_n", "f_static_n",
                                    "contact_lost"};
    static const ft_column_type ty[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_INT};
    ft_status st = ft_table_create(t, 6, n, ty);
    for (size_t i = 0; st == FT_OK && i < n_td; i++) {
        const ft_time_domain_summary *s = &td[i];
        /* the speed as the study wrote it, not converted back and forth */
        const double kmh = sp->unit == FT_TD_SPEED_KM_H ? sp->min + (double)i * sp->step
                                                        : s->speed_kmh;
        const double dv[] = {kmh, s->f_min_n, s->f_max_n, s->f_mean_n, s->f_static_n, 0};
        const long iv[] = {0, 0, 0, 0, 0, s->contact_lost};
        st = ft_table_add_row(*t, dv, iv, NULL);
    }
    return st;
}

/* Stage the tables that are wanted (want[i]) under names[i], list them in outputs, then
 * destroy all n tables. Returns 0 or an exit status (the message is printed). */
static int stage_tables(ft_stage *stage, ft_table **t, const char *const *names,
                        const int *want, size_t n, struct json_object *outputs, ft_status st,
                        const char *what)
{
    char err[1024] = "";
    if (st != FT_OK)
        snprintf(err, sizeof err, "%s tables: %s", what, ft_status_string(st));
    for (size_t i = 0; i < n && st == FT_OK; i++) {
        if (!want[i])
            continue;
        st = ft_stage_table(stage, names[i], t[i], err, sizeof err);
        if (st == FT_OK)
            json_object_array_add(outputs, json_object_new_string(names[i]));
    }
    for (size_t i = 0; i < n; i++)
        ft_table_destroy(t[i]);
    if (st != FT_OK) {
        fprintf(stderr, "floqtrack: %s\n", err);
        return EXIT_NUMERIC;
    }
    return 0;
}

/* Stage the result files of one case into dir; returns 0 or an exit status. */
static int stage_case(ft_stage *stage, const case_result *res, const ft_study *study,
                      struct json_object *run)
{
    char err[512];
    struct json_object *outputs = json_object_new_array();
    json_object_object_add(run, "outputs", outputs);
    if (res->has_bands) {
        ft_table *tb, *te, *tp;
        ft_status st = ft_bands_tables(&res->bands, &tb, &te, &tp);
        if (st != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", ft_status_string(st));
            return EXIT_NUMERIC;
        }
        const struct { const char *name; ft_table *t; } files[] = {
            {"bands.csv", tb}, {"band_edges.csv", te}, {"pinned_pinned.csv", tp}};
        for (size_t i = 0; i < 3 && st == FT_OK; i++) {
            st = ft_stage_table(stage, files[i].name, files[i].t, err, sizeof err);
            if (st == FT_OK)
                json_object_array_add(outputs, json_object_new_string(files[i].name));
        }
        ft_table_destroy(tb);
        ft_table_destroy(te);
        ft_table_destroy(tp);
        if (st != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            return EXIT_NUMERIC;
        }
        json_object_object_add(run, "bands", bands_summary(&res->bands));
    }
    if (res->has_rec) {
        ft_table *t[5] = {NULL, NULL, NULL, NULL, NULL};
        static const char *const names[5] = {"receptance.csv", "decay_rate.csv",
                                             "tdr_third_octave.csv", "resonances.csv",
                                             "defect_modes.csv"};
        const int want[5] = {1, 1, 1, 1, study->n_defects > 0};
        ft_status st = receptance_tables(&res->rec, &study->receptance, t);
        if (stage_tables(stage, t, names, want, 5, outputs, st, "receptance") != 0)
            return EXIT_NUMERIC;
    }
    if (res->has_mov) {
        ft_table *t[5] = {NULL, NULL, NULL, NULL, NULL};
        static const char *const names[5] = {"regions.csv", "boundaries.csv",
                                             "critical_speeds.csv", "moving_response.csv",
                                             "constant_load.csv"};
        const int want[5] = {1, 1, 1, res->mov.n_response > 0, res->n_const > 0};
        ft_status st = moving_tables(res, t);
        if (stage_tables(stage, t, names, want, 5, outputs, st, "moving-load") != 0)
            return EXIT_NUMERIC;
        if (res->n_profile > 0) {
            static const char *const fn[] = {"speed_m_s", "speed_kmh", "xi_m", "re_w_m",
                                             "im_w_m", "abs_w_m"};
            static const ft_column_type ftp[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                                 FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
            ft_table *pf = NULL;
            st = ft_table_create(&pf, 6, fn, ftp);
            for (size_t i = 0; st == FT_OK && i < res->n_profile; i++) {
                const double complex w = res->prof_w[i];
                const double dv[] = {res->prof_speed[i], kmh(res->prof_speed[i]), res->prof_xi[i],
                                     creal(w), cimag(w), cabs(w)};
                st = ft_table_add_row(pf, dv, NULL, NULL);
            }
            if (st == FT_OK)
                st = ft_stage_table(stage, "moving_profile.csv", pf, err, sizeof err);
            ft_table_destroy(pf);
            if (st != FT_OK) {
                fprintf(stderr, "floqtrack: %s\n", err[0] ? err : ft_status_string(st));
                return EXIT_NUMERIC;
            }
            json_object_array_add(outputs, json_object_new_string("moving_profile.csv"));
        }
        if (res->has_per) {
            static const char *const pn[] = {"speed_m_s", "speed_kmh", "mean_abs_w_m",
                                             "max_abs_w_m", "min_abs_w_m", "modulation",
                                             "x_max_m", "phase_deg"};
            static const ft_column_type pt[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                                FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                                FT_COL_DOUBLE, FT_COL_DOUBLE};
            static const char *const qn[] = {"kind", "speed_m_s", "speed_kmh", "order",
                                             "track_f_hz", "abs_max_w_m"};
            static const ft_column_type qt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                                FT_COL_INT, FT_COL_DOUBLE, FT_COL_DOUBLE};
            ft_table *pt2[2];
            const table_spec spec[2] = {{8, pn, pt}, {6, qn, qt}};
            st = create_tables(pt2, spec, 2);
            for (size_t i = 0; st == FT_OK && i < res->per.n_speeds * res->per.n_freq; i++) {
                const ft_moving_periodic_point *q = &res->per.points[i];
                if (!q->converged) {
                    snprintf(err, sizeof err, "moving_load (periodic track): the quadrature did "
                             "not converge at %g m/s", q->speed_m_s);
                    st = FT_ERR_NUMERIC;
                    break;
                }
                const double dv[] = {q->speed_m_s, kmh(q->speed_m_s), q->mean_abs_m,
                                     q->abs_max_m, q->abs_min_m, q->modulation, q->x_max_m,
                                     q->phase_deg};
                st = ft_table_add_row(pt2[0], dv, NULL, NULL);
            }
            for (size_t i = 0; st == FT_OK && i < res->per.n_resonances; i++) {
                const ft_moving_periodic_resonance *q = &res->per.resonances[i];
                const double dv[] = {0, q->speed_m_s, kmh(q->speed_m_s), 0, q->track_f_hz,
                                     q->abs_max_m};
                const long iv[] = {0, 0, 0, q->order, 0, 0};
                const char *const sv[] = {ft_moving_periodic_resonance_kind_name(q->kind),
                                          NULL, NULL, NULL, NULL, NULL};
                st = ft_table_add_row(pt2[1], dv, iv, sv);
            }
            if (st == FT_OK)
                st = ft_stage_table(stage, "periodic_response.csv", pt2[0], err, sizeof err);
            if (st == FT_OK)
                st = ft_stage_table(stage, "periodic_resonances.csv", pt2[1], err, sizeof err);
            for (int i = 0; i < 2; i++)
                ft_table_destroy(pt2[i]);
            if (st != FT_OK) {
                fprintf(stderr, "floqtrack: %s\n", err[0] ? err : ft_status_string(st));
                return EXIT_NUMERIC;
            }
            json_object_array_add(outputs, json_object_new_string("periodic_response.csv"));
            json_object_array_add(outputs, json_object_new_string("periodic_resonances.csv"));
        }
        if (res->has_osc) {
            static const char *const on[] = {"speed_m_s", "speed_kmh", "f_hz", "mean_abs_w_m",
                                             "max_abs_w_m", "min_abs_w_m", "modulation",
                                             "phase_deg"};
            static const ft_column_type ot[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                                FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                                FT_COL_DOUBLE, FT_COL_DOUBLE};
            ft_table *to = NULL;
            err[0] = '\0';
            st = ft_table_create(&to, 8, on, ot);
            /* speed-major, as the library orders the grid: point (i_speed, i_freq) */
            for (size_t i = 0; st == FT_OK && i < res->osc.n_speeds * res->osc.n_freq; i++) {
                const ft_moving_periodic_point *q = &res->osc.points[i];
                if (!q->converged) { /* refused by periodic_solve already; never written */
                    snprintf(err, sizeof err, "moving_load (periodic track, oscillating load): "
                             "the quadrature did not converge at %g m/s, %g Hz", q->speed_m_s,
                             q->f_hz);
                    st = FT_ERR_NUMERIC;
                    break;
                }
                const double dv[] = {q->speed_m_s, kmh(q->speed_m_s), q->f_hz, q->mean_abs_m,
                                     q->abs_max_m, q->abs_min_m, q->modulation, q->phase_deg};
                st = ft_table_add_row(to, dv, NULL, NULL);
            }
            if (st == FT_OK)
                st = ft_stage_table(stage, "periodic_oscillating.csv", to, err, sizeof err);
            ft_table_destroy(to);
            if (st != FT_OK) {
                fprintf(stderr, "floqtrack: %s\n", err[0] ? err : ft_status_string(st));
                return EXIT_NUMERIC;
            }
            json_object_array_add(outputs, json_object_new_string("periodic_oscillating.csv"));
        }
        struct json_object *mj = json_object_new_object();
        const ft_moving_scales *sc = &res->mov.scales;
        json_object_object_add(mj, "foundation_stiffness_per_m",
                               json_object_new_double(res->mov_foundation.stiffness));
        json_object_object_add(mj, "foundation_loss_factor",
                               json_object_new_double(res->mov_foundation.loss_factor));
        json_object_object_add(mj, "foundation",
                               json_object_new_string(res->mov_equivalent
                                   ? "equivalent: the supports smeared over the period"
                                   : "continuous layout"));
        json_object_object_add(mj, "critical_speed_eb_m_s", json_object_new_double(sc->speed_m_s));
        json_object_object_add(mj, "cut_on_hz", json_object_new_double(sc->omega_rad_s / (2 * M_PI)));
        if (res->has_osc) {
            const ft_moving_periodic_result *o = &res->osc;
            struct json_object *oj = json_object_new_object();
            json_object_object_add(oj, "force_n", jdouble(study->moving.F > 0.0 ? study->moving.F
                                                                               : 1.0));
            json_object_object_add(oj, "speeds", json_object_new_int64((int64_t)o->n_speeds));
            json_object_object_add(oj, "frequencies", json_object_new_int64((int64_t)o->n_freq));
            json_object_object_add(oj, "f_zero", json_object_new_string(
                "not repeated: the constant load of periodic_response.csv"));
            json_object_object_add(oj, "integrand_evaluations",
                                   json_object_new_int64((int64_t)o->n_eval));
            json_object_object_add(oj, "solve_s", jdouble(o->seconds));
            json_object_object_add(mj, "periodic_oscillating", oj);
        }
        if (res->mov.n_response == 0)
            json_object_object_add(mj, "response", json_object_new_string(
                "not computed: the undamped steady state is not unique past the critical speed"));
        json_object_object_add(run, "moving_load", mj);
    }
    if (res->has_cross) {
        static const char *const n[] = {"check", "position", "f_hz", "speed_kmh",
                                        "frequency_domain", "time_domain", "rel_diff"};
        static const ft_column_type ty[] = {FT_COL_TEXT, FT_COL_TEXT, FT_COL_DOUBLE,
                                            FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                            FT_COL_DOUBLE};
        ft_table *t = NULL;
        ft_status st = ft_table_create(&t, 7, n, ty);
        for (size_t i = 0; st == FT_OK && i < res->cross.n_rows; i++) {
            const ft_crosscheck_row *x = &res->cross.rows[i];
            const double dv[] = {0, 0, x->f_hz, x->speed_kmh, x->frequency_domain, x->time_domain,
                                 x->rel_diff};
            const char *const sv[] = {x->check, x->position, NULL, NULL, NULL, NULL, NULL};
            st = ft_table_add_row(t, dv, NULL, sv);
        }
        if (st == FT_OK)
            st = ft_stage_table(stage, "crosscheck.csv", t, err, sizeof err);
        else
            snprintf(err, sizeof err, "crosscheck table: %s", ft_status_string(st));
        ft_table_destroy(t);
        if (st != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            return EXIT_NUMERIC;
        }
        json_object_array_add(outputs, json_object_new_string("crosscheck.csv"));
        struct json_object *cj = json_object_new_object();
        json_object_object_add(cj, "a_largest_amplitude_rel_diff", jdouble(res->cross.worst_a));
        json_object_object_add(cj, "a_largest_phase_diff_rad", jdouble(res->cross.worst_phase_a));
        json_object_object_add(cj, "static_rel_diff", jdouble(res->cross.worst_static));
        json_object_object_add(cj, "b_moving_load_rel_diff", jdouble(res->cross.worst_b));
        json_object_object_add(cj, "c_transmission_rel_diff", jdouble(res->cross.worst_c));
        json_object_object_add(cj, "c_transmission_db_diff", jdouble(res->cross.worst_c_db));
        json_object_object_add(cj, "c_transmission_vs_receptances_rel_diff",
                               jdouble(res->cross.worst_c_rec));
        json_object_object_add(cj, "c_stopping_bands", json_object_new_int64((int64_t)res->cross.c_bands));
        json_object_object_add(cj, "c_stopping_band_peaks_inside",
                               json_object_new_int64((int64_t)res->cross.c_bands_inside));
        json_object_object_add(cj, "d_pinned_pinned_rel_diff", jdouble(res->cross.worst_d));
        json_object_object_add(cj, "damping_of_b_and_c",
                               json_object_new_string("support loss factors as viscous dampers "
                                                      "eta k / omega_ref in both domains: (b) at "
                                                      "100 Hz, (c) at the pinned-pinned frequency"));
        json_object_object_add(run, "crosscheck", cj);
    }
    if (res->td) {
        ft_table *t = NULL;
        ft_status st = time_domain_table(res->td, res->n_td, &study->time_domain.speeds, &t);
        if (st == FT_OK)
            st = ft_stage_table(stage, "contact_vs_speed.csv", t, err, sizeof err);
        else
            snprintf(err, sizeof err, "time-domain table: %s", ft_status_string(st));
        ft_table_destroy(t);
        if (st == FT_OK)
            json_object_array_add(outputs, json_object_new_string("contact_vs_speed.csv"));
        if (st == FT_OK && res->td2) {
            t = NULL;
            st = time_domain_table(res->td2, res->n_td, &study->time_domain.speeds, &t);
            if (st == FT_OK)
                st = ft_stage_table(stage, "contact_vs_speed_settled.csv", t, err, sizeof err);
            ft_table_destroy(t);
            static const char *const sn[] = {"x_m", "max_ballast_force_n", "settlement_m",
                                             "gap_m"};
            static const ft_column_type stp[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE,
                                                 FT_COL_DOUBLE};
            t = NULL;
            if (st == FT_OK)
                st = ft_table_create(&t, 4, sn, stp);
            for (size_t i = 0; st == FT_OK && i < res->n_sup; i++) {
                const double dv[] = {res->sup_x[i], res->sup_force[i], res->sup_settle[i],
                                     res->sup_gap[i]};
                st = ft_table_add_row(t, dv, NULL, NULL);
            }
            if (st == FT_OK)
                st = ft_stage_table(stage, "settlement.csv", t, err, sizeof err);
            ft_table_destroy(t);
            if (st == FT_OK) {
                json_object_array_add(outputs,
                                      json_object_new_string("contact_vs_speed_settled.csv"));
                json_object_array_add(outputs, json_object_new_string("settlement.csv"));
            }
        }
        for (size_t h = 0; st == FT_OK && h < res->n_hist; h++) {
            char name[80];
            snprintf(name, sizeof name, "%s.csv", res->hist_name[h]);
            st = ft_stage_emit(stage, name, emit_stream, res->hist[h], err, sizeof err);
            if (st == FT_OK)
                json_object_array_add(outputs, json_object_new_string(name));
        }
        if (st != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            return EXIT_NUMERIC;
        }
        struct json_object *tj = json_object_new_array();
        for (size_t i = 0; i < res->n_td; i++) {
            struct json_object *e = json_object_new_object();
            json_object_object_add(e, "speed_m_s", jdouble(res->td[i].speed_m_s));
            json_object_object_add(e, "dt_s", jdouble(res->td[i].dt_s));
            json_object_object_add(e, "steps", json_object_new_int64((int64_t)res->td[i].steps_total));
            json_object_object_add(e, "omega_ref_rad_s", jdouble(res->td[i].omega_ref));
            json_object_array_add(tj, e);
        }
        json_object_object_add(run, "time_domain", tj);
        /* the Hertz constant the runs used (computed from the radii when vehicle.hertz gave
         * them: ft_hertz_constant) */
        struct json_object *cj = json_object_new_object();
        json_object_object_add(cj, "hertz_constant_n_per_m1_5",
                               jdouble(study->time_domain.vehicle.hertz_constant));
        json_object_object_add(cj, "from", json_object_new_string(
                                               study->time_domain.has_hertz
                                                   ? "vehicle.hertz (radii and elastic constants)"
                                                   : "vehicle.hertz_constant"));
        json_object_object_add(run, "time_domain_contact", cj);
    }
    json_object_array_add(outputs, json_object_new_string("run.json"));
    return 0;
}

static struct json_object *run_header(const cli_options *o)
{
    struct json_object *run = json_object_new_object();
    json_object_object_add(run, "floqtrack_version", json_object_new_string(ft_version()));
    json_object_object_add(run, "study_file", json_object_new_string(o->study));
    struct json_object *ov = json_object_new_array();
    for (size_t i = 0; i < o->n_overrides; i++) {
        struct json_object *e = json_object_new_object();
        json_object_object_add(e, "path", json_object_new_string(o->overrides[i].path));
        json_object_object_add(e, "value", json_object_new_string(o->overrides[i].value));
        json_object_array_add(ov, e);
    }
    json_object_object_add(run, "overrides", ov);
    return run;
}

/* A number for a text column: empty where it does not exist (NaN). */
static const char *num_text(double v, char *buf)
{
    if (!isfinite(v))
        return "";
    buf[ft_fmt_double17(v, buf)] = '\0';
    return buf;
}

static ft_table *cases_table(const ft_study_set *set, const case_result *res)
{
    const size_t ns = set->cases[0].n_swept;
    const size_t nc = 1 + ns + 4;
    const char **names = calloc(nc, sizeof *names);
    ft_column_type *types = calloc(nc, sizeof *types);
    if (!names || !types) {
        free(names);
        free(types);
        return NULL;
    }
    names[0] = "case";
    types[0] = FT_COL_INT;
    for (size_t k = 0; k < ns; k++) {
        names[1 + k] = set->cases[0].swept_paths[k];
        types[1 + k] = FT_COL_TEXT;
    }
    /* headline figures: text columns, empty where the case does not have the figure */
    const char *tail[] = {"cut_on_hz", "stop1_lo_hz", "stop1_hi_hz", "pp1_hz"};
    for (size_t k = 0; k < 4; k++) {
        names[1 + ns + k] = tail[k];
        types[1 + ns + k] = FT_COL_TEXT;
    }
    ft_table *t = NULL;
    if (ft_table_create(&t, nc, names, types) != FT_OK)
        t = NULL;
    double *dv = calloc(nc, sizeof *dv);
    long *iv = calloc(nc, sizeof *iv);
    const char **sv = calloc(nc, sizeof *sv);
    for (size_t c = 0; t && dv && iv && sv && c < set->n_cases; c++) {
        const ft_bands_result *b = &res[c].bands;
        iv[0] = (long)c + 1;
        for (size_t k = 0; k < ns; k++)
            sv[1 + k] = set->cases[c].swept_values[k];
        double cut_on = NAN, lo = NAN, hi = NAN, pp = NAN;
        for (size_t i = 0; i < b->n_bands; i++)
            if (b->bands[i].kind == FT_BAND_PASS) {
                cut_on = b->bands[i].f_lo_hz;
                break;
            }
        const ft_band *s1 = ft_bands_first_stop(b);
        if (s1) {
            lo = s1->f_lo_hz;
            hi = s1->f_hi_hz;
        }
        for (size_t i = 0; i < b->n_pinned_pinned; i++)
            if (b->pinned_pinned[i].mode == 1 && !(b->pinned_pinned[i].f_hz >= pp))
                pp = b->pinned_pinned[i].f_hz;
        char nb[4][32];
        sv[1 + ns] = num_text(cut_on, nb[0]);
        sv[2 + ns] = num_text(lo, nb[1]);
        sv[3 + ns] = num_text(hi, nb[2]);
        sv[4 + ns] = num_text(pp, nb[3]);
        if (ft_table_add_row(t, dv, iv, sv) != FT_OK) {
            ft_table_destroy(t);
            t = NULL;
        }
    }
    free(dv);
    free(iv);
    free(sv);
    free(names);
    free(types);
    return t;
}

/* comparison.csv, comparison_receptance.csv and comparison_decay.csv of a compare study. */
static int stage_comparison(ft_stage *stage, const ft_study_set *set, const case_result *res)
{
    static const char *const cn[] = {"variant", "changes", "pp1_hz", "pp_peak_hz",
                                     "pp_ratio_midspan_to_support", "peak_receptance_m_per_n",
                                     "peak_f_hz", "stop1_lo_hz", "stop1_hi_hz", "stop1_width_hz",
                                     "decay_250hz_db_per_m", "decay_500hz_db_per_m",
                                     "decay_1000hz_db_per_m", "decay_2000hz_db_per_m"};
    ft_column_type ct[14];
    for (int i = 0; i < 14; i++)
        ct[i] = FT_COL_TEXT;
    static const char *const rn[] = {"variant", "f_hz", "load_at", "abs_m_per_n"};
    static const ft_column_type rt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_TEXT, FT_COL_DOUBLE};
    static const char *const dn[] = {"variant", "f_hz", "decay_db_per_m"};
    static const ft_column_type dt[] = {FT_COL_TEXT, FT_COL_DOUBLE, FT_COL_DOUBLE};
    ft_table *tt[3];
    char err[512] = "";
    const table_spec spec[3] = {{14, cn, ct}, {4, rn, rt}, {3, dn, dt}};
    ft_status st = create_tables(tt, spec, 3);
    ft_table *tc = tt[0], *tr = tt[1], *td = tt[2];
    for (size_t c = 0; st == FT_OK && c < set->n_cases; c++) {
        const ft_layout_metrics *m = &res[c].metrics;
        const ft_study_case *sc = &set->cases[c];
        char changes[1024] = "", nb[12][32];
        size_t used = 0;
        for (size_t k = 0; k < sc->n_swept && used < sizeof changes; k++)
            used += (size_t)snprintf(changes + used, sizeof changes - used, "%s%s=%s",
                                     k ? "; " : "", sc->swept_paths[k], sc->swept_values[k]);
        const double v[12] = {m->pp1_hz, m->pp_peak_hz, m->pp_ratio, m->peak_receptance_m_per_n,
                              m->peak_f_hz, m->stop1_lo_hz, m->stop1_hi_hz, m->stop1_width_hz,
                              m->decay_db_per_m[0], m->decay_db_per_m[1], m->decay_db_per_m[2],
                              m->decay_db_per_m[3]};
        const char *sv[14] = {sc->name, changes};
        for (int i = 0; i < 12; i++)
            sv[2 + i] = num_text(v[i], nb[i]);
        st = ft_table_add_row(tc, NULL, NULL, sv);
        const ft_receptance_result *r = &m->rec;
        for (size_t l = 0; st == FT_OK && l < r->n_load; l++)
            for (size_t k = 0; st == FT_OK && k < r->n_freq; k++) {
                const double dv[] = {0, r->f_hz[k], 0,
                                     cabs(r->alpha[(k * r->n_load + l) * r->n_resp])};
                const char *const s2[] = {sc->name, NULL, r->load_labels[l], NULL};
                st = ft_table_add_row(tr, dv, NULL, s2);
            }
        for (size_t k = 0; st == FT_OK && k < r->n_third; k++) {
            const double dv[] = {0, r->third_f_hz[k], r->third_db_per_m[k]};
            const char *const s3[] = {sc->name, NULL, NULL};
            st = ft_table_add_row(td, dv, NULL, s3);
        }
    }
    if (st == FT_OK)
        st = ft_stage_table(stage, "comparison.csv", tc, err, sizeof err);
    if (st == FT_OK)
        st = ft_stage_table(stage, "comparison_receptance.csv", tr, err, sizeof err);
    if (st == FT_OK)
        st = ft_stage_table(stage, "comparison_decay.csv", td, err, sizeof err);
    ft_table_destroy(tc);
    ft_table_destroy(tr);
    ft_table_destroy(td);
    if (st != FT_OK) {
        fprintf(stderr, "floqtrack: comparison: %s\n", err[0] ? err : ft_status_string(st));
        return -1;
    }
    return 0;
}

static void print_summary(const char *dir, const ft_study *study, const case_result *res)
{
    printf("%s: %s\n", dir, study->title);
    if (res->has_cross)
        printf("  crosscheck, largest differences: (a) amplitude %.3g %%, phase %.3g rad; "
               "static %.3g %%; (b) moving load %.3g %%; (c) transmission %.3g %% (%.3g dB; "
               "%.3g %% against the receptances), %zu of %zu stopping-band peaks inside the band "
               "edges; (d) pinned-pinned peak %.3g %%\n",
               100 * res->cross.worst_a, res->cross.worst_phase_a, 100 * res->cross.worst_static,
               100 * res->cross.worst_b, 100 * res->cross.worst_c, res->cross.worst_c_db,
               100 * res->cross.worst_c_rec, res->cross.c_bands_inside, res->cross.c_bands,
               100 * res->cross.worst_d);
    if (res->has_osc)
        printf("  periodic track, oscillating load: %zu speeds x %zu frequencies in %.1f s\n",
               res->osc.n_speeds, res->osc.n_freq, res->osc.seconds);
    if (res->has_rec)
        for (size_t i = 0; i < res->rec.n_resonances; i++)
            printf("  resonance %-20s %9.3f Hz  |alpha| %.4g m/N  (%s)\n",
                   res->rec.resonances[i].name, res->rec.resonances[i].f_hz,
                   res->rec.resonances[i].abs_m_per_n, res->rec.resonances[i].position);
    if (!res->has_bands)
        return;
    const ft_bands_result *b = &res->bands;
    printf("  %zu frequencies x %zu waves, solved in %.1f ms; band edges in %.1f ms\n", b->n_freq,
           b->n_waves, 1e3 * b->solve_seconds, 1e3 * b->edges_seconds);
    for (size_t i = 0; i < b->n_bands; i++)
        printf("  %s band %9.3f - %9.3f Hz\n", b->bands[i].kind == FT_BAND_PASS ? "pass" : "stop",
               b->bands[i].f_lo_hz, b->bands[i].f_hi_hz);
    for (size_t i = 0; i < b->n_pinned_pinned; i++)
        printf("  pinned-pinned: span %.4g m, mode %d: %.3f Hz\n", b->pinned_pinned[i].span_m,
               b->pinned_pinned[i].mode, b->pinned_pinned[i].f_hz);
}

/* The plots of one case folder, drawn from its written tables. */
static ft_status render_case(const char *dir, const char *title, const case_result *r,
                             char *err, size_t errlen)
{
    const struct { int want; const char *script, *base; } plots[] = {
        {r->has_bands, "dispersion.gp", "dispersion"},
        {r->has_rec, "receptance.gp", "receptance"},
        {r->has_rec, "decay_rate.gp", "decay_rate"},
        {r->has_mov, "regions.gp", "regions"},
        {r->has_mov && r->mov.n_response > 0, "moving_response.gp", "moving_response"},
        {r->td != NULL, "contact_vs_speed.gp", "contact_vs_speed"},
        {r->has_cross, "crosscheck.gp", "crosscheck"},
        {r->has_per, "periodic_response.gp", "periodic_response"},
        {r->has_osc, "periodic_oscillating.gp", "periodic_oscillating"},
        {r->n_profile > 0, "moving_profile.gp", "moving_profile"},
    };
    /* a plot that fails is reported and the others are still drawn; without gnuplot there
     * is one message (FT_ERR_UNSUPPORTED) */
    ft_status first = FT_OK;
    for (size_t i = 0; i < sizeof plots / sizeof plots[0]; i++) {
        if (!plots[i].want)
            continue;
        ft_status st = ft_plot_render(plots[i].script, dir, title, plots[i].base, err, errlen);
        if (st == FT_ERR_UNSUPPORTED)
            return st;
        if (st != FT_OK) {
            fprintf(stderr, "floqtrack: warning: no plot: %s\n", err);
            first = first == FT_OK ? st : first;
        }
    }
    /* time histories: the script reads the table its title names */
    for (size_t h = 0; h < r->n_hist; h++) {
        ft_status st = ft_plot_render("history.gp", dir, r->hist_name[h], r->hist_name[h], err,
                                      errlen);
        if (st == FT_ERR_UNSUPPORTED)
            return st;
        if (st != FT_OK) {
            fprintf(stderr, "floqtrack: warning: no plot: %s\n", err);
            first = first == FT_OK ? st : first;
        }
    }
    if (first != FT_OK)
        snprintf(err, errlen, "some plots of %s were not drawn (see above)", dir);
    return first;
}

static int write_all(const cli_options *o, const ft_study_set *set, case_result *res,
                     double t_load, double t_solve)
{
    char err[1024];
    const double t0 = ft__now_seconds();
    const size_t n = set->n_cases;
    char **dirs = calloc(n, sizeof *dirs);
    ft_stage **stages = calloc(n + 1, sizeof *stages);
    struct json_object **runs = calloc(n, sizeof *runs);
    int rc = 0;
    if (!dirs || !stages || !runs) {
        rc = EXIT_NUMERIC;
        goto out;
    }
    if (ft_output_mkdirs(o->outdir, err, sizeof err) != FT_OK) {
        fprintf(stderr, "floqtrack: %s\n", err);
        rc = EXIT_NUMERIC;
        goto out;
    }
    for (size_t c = 0; c < n && rc == 0; c++) {
        const size_t len = strlen(o->outdir) + 32;
        dirs[c] = malloc(len + 64);
        if (!dirs[c]) {
            rc = EXIT_NUMERIC;
            break;
        }
        if (set->is_compare)
            snprintf(dirs[c], len + 64, "%s/%s", o->outdir, set->cases[c].name);
        else if (set->is_sweep)
            snprintf(dirs[c], len, "%s/case-%03zu", o->outdir, c + 1);
        else
            snprintf(dirs[c], len, "%s", o->outdir);
        if (ft_output_mkdirs(dirs[c], err, sizeof err) != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            rc = EXIT_NUMERIC;
            break;
        }
        stages[c] = ft_stage_create(dirs[c]);
        runs[c] = run_header(o);
        if (!stages[c] || !runs[c]) {
            rc = EXIT_NUMERIC;
            break;
        }
        if (set->is_sweep || set->is_compare) {
            json_object_object_add(runs[c], "case", json_object_new_int64((int64_t)c + 1));
            if (set->is_compare)
                json_object_object_add(runs[c], "variant", json_object_new_string(set->cases[c].name));
            struct json_object *sw = json_object_new_object();
            for (size_t k = 0; k < set->cases[c].n_swept; k++)
                json_object_object_add(sw, set->cases[c].swept_paths[k],
                                       json_object_new_string(set->cases[c].swept_values[k]));
            json_object_object_add(runs[c], "swept", sw);
        }
        json_object_object_add(runs[c], "study", ft_study_json(&set->cases[c].study));
        rc = stage_case(stages[c], &res[c], &set->cases[c].study, runs[c]);
        if (rc == 0) {
            struct json_object *tm = json_object_new_object();
            json_object_object_add(tm, "load_s", jdouble(t_load));
            json_object_object_add(tm, "analyses_s", jdouble(t_solve));
            json_object_object_add(tm, "write_s", jdouble(ft__now_seconds() - t0));
            json_object_object_add(runs[c], "timings", tm);
            if (stage_json(stages[c], "run.json", runs[c]) != 0)
                rc = EXIT_NUMERIC;
        }
    }
    if (rc == 0 && (set->is_sweep || set->is_compare)) {
        stages[n] = ft_stage_create(o->outdir);
        ft_table *t = set->is_compare ? NULL : cases_table(set, res);
        struct json_object *top = run_header(o);
        if (!stages[n] || (!t && !set->is_compare) || !top) {
            rc = EXIT_NUMERIC;
        } else if (set->is_compare && stage_comparison(stages[n], set, res) != 0) {
            rc = EXIT_NUMERIC;
        } else if (!set->is_compare
                   && ft_stage_table(stages[n], "cases.csv", t, err, sizeof err) != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            rc = EXIT_NUMERIC;
        } else {
            struct json_object *cases = json_object_new_array();
            for (size_t c = 0; c < n; c++) {
                struct json_object *e = json_object_new_object();
                json_object_object_add(e, "case", json_object_new_int64((int64_t)c + 1));
                if (set->is_compare)
                    json_object_object_add(e, "variant", json_object_new_string(set->cases[c].name));
                json_object_object_add(e, "folder", json_object_new_string(dirs[c]));
                struct json_object *sw = json_object_new_object();
                for (size_t k = 0; k < set->cases[c].n_swept; k++)
                    json_object_object_add(sw, set->cases[c].swept_paths[k],
                                           json_object_new_string(set->cases[c].swept_values[k]));
                json_object_object_add(e, "swept", sw);
                json_object_array_add(cases, e);
            }
            json_object_object_add(top, "cases", cases);
            struct json_object *tm = json_object_new_object();
            json_object_object_add(tm, "load_s", jdouble(t_load));
            json_object_object_add(tm, "analyses_s", jdouble(t_solve));
            json_object_object_add(top, "timings", tm);
            if (stage_json(stages[n], "run.json", top) != 0)
                rc = EXIT_NUMERIC;
        }
        ft_table_destroy(t);
        json_object_put(top);
    }
    /* Commit only when every file of every case is staged. */
    for (size_t c = 0; c <= n && rc == 0; c++)
        if (stages[c] && ft_stage_commit(stages[c], err, sizeof err) != FT_OK) {
            fprintf(stderr, "floqtrack: %s\n", err);
            rc = EXIT_NUMERIC;
        }
    if (rc == 0 && !o->no_plot) {
        for (size_t c = 0; c < n; c++) {
            const ft_status ps = render_case(dirs[c], set->cases[c].study.title, &res[c], err,
                                             sizeof err);
            if (ps != FT_OK)
                fprintf(stderr, "floqtrack: warning: no plot: %s\n", err);
            if (ps == FT_ERR_UNSUPPORTED)
                break; /* no gnuplot: said once */
        }
        if (set->is_sweep && ft_plot_render("cases.gp", o->outdir, set->cases[0].study.title,
                                            "cases", err, sizeof err) != FT_OK)
            fprintf(stderr, "floqtrack: warning: no sweep plot: %s\n", err);
        if (set->is_compare
            && (ft_plot_render("comparison_receptance.gp", o->outdir, set->cases[0].study.title,
                               "comparison_receptance", err, sizeof err) != FT_OK
                || ft_plot_render("comparison_decay.gp", o->outdir, set->cases[0].study.title,
                                  "comparison_decay", err, sizeof err) != FT_OK))
            fprintf(stderr, "floqtrack: warning: no comparison plot: %s\n", err);
    }
    if (rc == 0 && !o->quiet)
        for (size_t c = 0; c < n; c++)
            print_summary(dirs[c], &set->cases[c].study, &res[c]);
out:
    for (size_t c = 0; c <= n; c++) {
        if (stages)
            ft_stage_destroy(stages[c]);
        if (c < n && runs && runs[c])
            json_object_put(runs[c]);
        if (c < n && dirs)
            free(dirs[c]);
    }
    free(dirs);
    free(stages);
    free(runs);
    return rc;
}

static int command_run(const cli_options *o, int write)
{
    const double t0 = ft__now_seconds();
    ft_study_set set;
    ft_diag diag;
    ft_status st = ft_study_load(o->study, o->overrides, o->n_overrides, &set, &diag);
    if (st != FT_OK) {
        char line[2048];
        if (st == FT_ERR_STUDY || st == FT_ERR_IO) {
            ft_diag_format(&diag, line, sizeof line);
        } else {
            snprintf(line, sizeof line, "%s: %s", o->study, ft_status_string(st));
        }
        fprintf(stderr, "%s\n", line);
        return st == FT_ERR_NOMEM ? EXIT_NUMERIC : EXIT_USAGE;
    }
    const double t_load = ft__now_seconds() - t0;
    int rc = 0;
    if (!write) {
        for (size_t c = 0; c < set.n_cases && rc == 0; c++) {
            char err[512];
            ft_cell cell;
            if (ft_study_build_cell(&set.cases[c].study, &cell, err, sizeof err) != FT_OK) {
                fprintf(stderr, "%s: %s\n", o->study, err);
                rc = EXIT_USAGE;
                break;
            }
            if (!o->quiet && set.is_compare)
                printf("variant %s: %s layout, period %.6g m, %zu support bodies\n",
                       set.cases[c].name,
                       ft_layout_kind_name(set.cases[c].study.layout.kind), cell.period,
                       cell.n_bodies);
            else if (!o->quiet)
                printf("case %zu: %s: %s layout, period %.6g m, %zu support bodies\n", c + 1,
                       set.cases[c].study.title,
                       ft_layout_kind_name(set.cases[c].study.layout.kind), cell.period,
                       cell.n_bodies);
            ft_cell_free(&cell);
        }
        if (rc == 0 && !o->quiet)
            printf("%s: ok\n", o->study);
        ft_study_set_free(&set);
        return rc;
    }
    case_result *res = calloc(set.n_cases, sizeof *res);
    if (!res) {
        ft_study_set_free(&set);
        return EXIT_NUMERIC;
    }
    const double t1 = ft__now_seconds();
    for (size_t c = 0; c < set.n_cases && rc == 0; c++) {
        char label[96];
        if (set.is_compare)
            snprintf(label, sizeof label, "variant %s", set.cases[c].name);
        else
            snprintf(label, sizeof label, "case %zu", c + 1);
        rc = run_case(o->study, set.is_sweep || set.is_compare ? label : NULL,
                      &set.cases[c].study, set.is_compare, &res[c]);
    }
    const double t_solve = ft__now_seconds() - t1;
    if (rc == 0)
        rc = write_all(o, &set, res, t_load, t_solve);
    for (size_t c = 0; c < set.n_cases; c++) {
        ft_bands_result_free(&res[c].bands);
        ft_receptance_result_free(&res[c].rec);
        ft_moving_continuous_result_free(&res[c].mov);
        free(res[c].const_speed);
        free(res[c].const_w);
        free(res[c].prof_speed);
        free(res[c].prof_xi);
        free(res[c].prof_w);
        ft_layout_metrics_free(&res[c].metrics);
        free(res[c].td);
        free(res[c].td2);
        free(res[c].sup_x);
        free(res[c].sup_force);
        free(res[c].sup_settle);
        free(res[c].sup_gap);
        ft_crosscheck_result_free(&res[c].cross);
        ft_moving_periodic_result_free(&res[c].per);
        ft_moving_periodic_result_free(&res[c].osc);
        for (size_t h = 0; h < res[c].n_hist; h++)
            fclose(res[c].hist[h]);
    }
    free(res);
    ft_study_set_free(&set);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version"))) {
        printf("floqtrack %s\n", ft_version());
        return 0;
    }
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help"))) {
        usage(stdout);
        return 0;
    }
    cli_options o;
    int rc;
    if (parse_args(argc, argv, &o) != 0) {
        rc = EXIT_USAGE;
    } else if (!strcmp(o.command, "run")) {
        progress_on = !o.quiet && isatty(STDERR_FILENO);
        rc = command_run(&o, 1);
    } else if (!strcmp(o.command, "check")) {
        rc = command_run(&o, 0);
    } else {
        fprintf(stderr, "floqtrack: unknown command '%s' (expected run or check)\n", o.command);
        usage(stderr);
        rc = EXIT_USAGE;
    }
    free(o.overrides);
    return rc;
}
