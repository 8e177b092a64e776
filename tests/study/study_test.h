/* tests/study — helpers shared by the study tests (header-only); the checks (CHECK,
 * ftt_summary) are those of tests/common/ft_test.h. */
#ifndef FT_TESTS_STUDY_TEST_H
#define FT_TESTS_STUDY_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "floqtrack/study.h"
#include "ft_test.h"
#include "study/study_json.h"

/* Doubles read from a study are compared exactly: "0.6" must give the double 0.6. */
#define CHECK_NUM(got, want)                                                                       \
    do {                                                                                           \
        double g_ = (got), w_ = (want);                                                            \
        if (g_ != w_) {                                                                            \
            fprintf(stderr, "%s:%d: %s is %.17g, expected %.17g\n", __FILE__, __LINE__, #got, g_,  \
                    w_);                                                                           \
            ftt_count(0);                                                                          \
        } else {                                                                                   \
            ftt_count(1);                                                                          \
        }                                                                                          \
    } while (0)

#define CHECK_STR(got, want)                                                                       \
    do {                                                                                           \
        const char *g_ = (got), *w_ = (want);                                                      \
        if (!g_ || strcmp(g_, w_) != 0) {                                                          \
            fprintf(stderr, "%s:%d: %s is \"%s\", expected \"%s\"\n", __FILE__, __LINE__, #got,    \
                    g_ ? g_ : "(null)", w_);                                                       \
            ftt_count(0);                                                                          \
        } else {                                                                                   \
            ftt_count(1);                                                                          \
        }                                                                                          \
    } while (0)

/* A new temporary folder $TMPDIR/NAME-XXXXXX (or under /tmp); exits when it cannot be made. */
static inline void st_mkdtemp(char *dir, size_t len, const char *name)
{
    const char *base = getenv("TMPDIR");
    if (!base || !base[0])
        base = "/tmp";
    snprintf(dir, len, "%s/%s-XXXXXX", base, name);
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        exit(1);
    }
}

/* Remove the files names (NULL-terminated) of the temporary folder dir, then the folder. */
static inline void st_remove_all(const char *dir, const char *const *names)
{
    char path[1024];
    for (size_t i = 0; names[i]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        remove(path);
    }
    rmdir(dir);
}

/* Print a failed load so that a broken test says why. */
static inline void st_print_diag(const ft_diag *d)
{
    char buf[2048];
    ft_diag_format(d, buf, sizeof buf);
    fprintf(stderr, "  diagnostic: %s\n", buf);
}

/* Field-by-field comparison of two studies (structs may differ in padding). */
static inline int st_same_spring(const ft_spring *a, const ft_spring *b)
{
    return a->stiffness == b->stiffness && a->loss_factor == b->loss_factor &&
           a->damping == b->damping;
}

static inline int st_same_support(const ft_support *a, const ft_support *b)
{
    if (a->kind != b->kind)
        return 0;
    if (a->kind == FT_SUPPORT_RIGID)
        return 1;
    return st_same_spring(&a->pad, &b->pad) && a->has_sleeper == b->has_sleeper &&
           a->sleeper_mass == b->sleeper_mass &&
           a->sleeper_pitch_inertia == b->sleeper_pitch_inertia &&
           a->has_ballast == b->has_ballast && st_same_spring(&a->ballast, &b->ballast) &&
           st_same_spring(&a->ballast_pitch, &b->ballast_pitch);
}

static inline int st_same_crack(const ft_crack *a, const ft_crack *b)
{
    return a->present == b->present && a->position == b->position &&
           st_same_spring(&a->rotational, &b->rotational) &&
           a->shear_flexible == b->shear_flexible && st_same_spring(&a->shear, &b->shear);
}

static inline int st_same_sleeper(const ft_sleeper *a, const ft_sleeper *b)
{
    if (a->model != b->model || a->length != b->length || a->mass != b->mass ||
        a->roll_inertia != b->roll_inertia || a->pitch_inertia != b->pitch_inertia ||
        a->E != b->E || a->second_moment != b->second_moment || a->A != b->A || a->G != b->G ||
        a->kappa != b->kappa || a->loss_factor != b->loss_factor || a->n_bed != b->n_bed ||
        !st_same_spring(&a->ballast_pitch, &b->ballast_pitch) || a->has_usp != b->has_usp ||
        (a->has_usp && !st_same_spring(&a->usp, &b->usp)) || !st_same_crack(&a->crack, &b->crack) ||
        a->hanging != b->hanging)
        return 0;
    if (a->model == FT_SLEEPER_BEAM && a->beam != b->beam)
        return 0;
    for (size_t z = 0; z < (a->n_bed ? a->n_bed : 1); z++)
        if ((a->n_bed && (a->bed[z].from != b->bed[z].from || a->bed[z].to != b->bed[z].to)) ||
            !st_same_spring(&a->bed[z].modulus, &b->bed[z].modulus))
            return 0;
    return 1;
}

/* The two-rail parts of two studies (docs/study-format.md, "Two rails"). */
static inline int st_same_two_rail(const ft_study *a, const ft_study *b)
{
    if ((a->rails == 2) != (b->rails == 2))
        return 0;
    if (a->rails != 2)
        return 1;
    const ft_study_receptance *p = &a->receptance, *q = &b->receptance;
    if (a->track.gauge != b->track.gauge || a->track.offset != b->track.offset ||
        !st_same_sleeper(&a->track.sleeper, &b->track.sleeper) ||
        a->track.n_custom != b->track.n_custom || a->n_sleeper_types != b->n_sleeper_types ||
        a->n_defects != b->n_defects || p->n_track_loads != q->n_track_loads ||
        p->n_sleepers != q->n_sleepers)
        return 0;
    for (size_t i = 0; i < a->track.n_custom; i++)
        if (!st_same_sleeper(&a->track.custom[i], &b->track.custom[i]) ||
            strcmp(a->custom[i].sleeper, b->custom[i].sleeper) != 0)
            return 0;
    for (size_t i = 0; i < a->n_sleeper_types; i++)
        if (strcmp(a->sleeper_types[i].name, b->sleeper_types[i].name) != 0 ||
            !st_same_sleeper(&a->sleeper_types[i].sleeper, &b->sleeper_types[i].sleeper))
            return 0;
    for (size_t i = 0; i < a->n_defects; i++) {
        const ft_track_defect *d = &a->track_defects[i], *e = &b->track_defects[i];
        if (d->sleeper != e->sleeper || d->seat != e->seat || d->kind != e->kind ||
            (!d->crack.present && d->stiffness_factor != e->stiffness_factor) ||
            !st_same_crack(&d->crack, &e->crack))
            return 0;
    }
    for (size_t i = 0; i < p->n_track_loads; i++)
        if (p->track_loads[i].kind != q->track_loads[i].kind ||
            p->track_loads[i].at.kind != q->track_loads[i].at.kind ||
            p->track_loads[i].at.offset != q->track_loads[i].at.offset)
            return 0;
    for (size_t i = 0; i < p->n_sleepers; i++)
        if (p->sleepers[i] != q->sleepers[i])
            return 0;
    return 1;
}

static inline int st_same_study(const ft_study *a, const ft_study *b)
{
    if (!st_same_two_rail(a, b))
        return 0;
    const ft_rail *r = &a->rail, *q = &b->rail;
    const ft_layout *l = &a->layout, *m = &b->layout;
    const ft_bands_request *x = &a->bands, *y = &b->bands;
    if (strcmp(a->title, b->title) != 0 || r->beam != q->beam || r->E != q->E ||
        r->second_moment != q->second_moment || r->mass != q->mass || r->A != q->A ||
        r->G != q->G || r->kappa != q->kappa || r->loss_factor != q->loss_factor)
        return 0;
    if (a->has_support != b->has_support ||
        (a->has_support && !st_same_support(&a->support, &b->support)))
        return 0;
    if (a->has_foundation != b->has_foundation ||
        (a->has_foundation && !st_same_spring(&a->foundation, &b->foundation)))
        return 0;
    if (l->kind != m->kind || l->spacing != m->spacing || l->spacings[0] != m->spacings[0] ||
        l->spacings[1] != m->spacings[1] || l->angle_deg != m->angle_deg || l->gauge != m->gauge ||
        l->fastener_gap != m->fastener_gap || l->period != m->period || l->n_custom != m->n_custom)
        return 0;
    if (a->n_support_types != b->n_support_types || a->n_custom != b->n_custom)
        return 0;
    for (size_t i = 0; i < a->n_support_types; i++)
        if (strcmp(a->support_types[i].name, b->support_types[i].name) != 0 ||
            !st_same_support(&a->support_types[i].support, &b->support_types[i].support))
            return 0;
    for (size_t i = 0; i < a->n_custom; i++)
        if (a->custom[i].x != b->custom[i].x || strcmp(a->custom[i].type, b->custom[i].type) ||
            a->custom_resolved[i].x != b->custom_resolved[i].x ||
            !st_same_support(&a->custom_resolved[i].support, &b->custom_resolved[i].support))
            return 0;
    return a->bands_enabled == b->bands_enabled && x->f_min == y->f_min && x->f_max == y->f_max &&
           x->f_step == y->f_step && x->points == y->points && x->log_spacing == y->log_spacing &&
           x->edge_rel_tol == y->edge_rel_tol && x->edge_scan_points == y->edge_scan_points;
}

/* run.json is meant to read back as the same study: JSON is YAML flow syntax. Write the
 * JSON of every case next to the build and load it again. */
static inline void st_check_json_roundtrip(const ft_study_set *set)
{
    for (size_t i = 0; i < set->n_cases; i++) {
        const ft_study *s = &set->cases[i].study;
        struct json_object *j = ft_study_json(s);
        char path[1400];
        ft_study_set again;
        ft_diag d;
        FILE *fp;
        CHECK(j != NULL);
        if (!j)
            continue;
        snprintf(path, sizeof path, "roundtrip-%d.json", (int)getpid());
        fp = fopen(path, "w");
        CHECK(fp != NULL);
        if (fp) {
            fputs(json_object_to_json_string_ext(j, JSON_C_TO_STRING_PRETTY), fp);
            fclose(fp);
            if (ft_study_load(path, NULL, 0, &again, &d) != FT_OK) {
                fprintf(stderr, "the JSON of %s case %zu does not load back:\n%s\n", set->path, i,
                        json_object_to_json_string_ext(j, JSON_C_TO_STRING_PRETTY));
                st_print_diag(&d);
                ftt_count(0);
            } else {
                CHECK(again.n_cases == 1 && !again.is_sweep);
                CHECK(st_same_study(s, &again.cases[0].study));
                ft_study_set_free(&again);
            }
            remove(path);
        }
        json_object_put(j);
    }
}

#endif
