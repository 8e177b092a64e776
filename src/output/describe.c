/* floqtrack — the command-line tool: a case said in words, for plot titles and the report page.
 *
 * A title says what was computed, from the resolved study (so that --set and sweep cases are
 * seen): the study's own title, then the track as it was modelled and what makes this case. */
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "output/present.h"

/* Append to buf (always terminated; silently cut when full). */
static void add(char *buf, size_t len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void add(char *buf, size_t len, const char *fmt, ...)
{
    const size_t n = strlen(buf);
    if (n + 1 >= len)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + n, len - n, fmt, ap);
    va_end(ap);
}

/* A stiffness in MN/m (kN/m below 1 MN/m), with its loss factor when it has one. */
static void add_spring(char *buf, size_t len, const char *what, const ft_spring *s,
                       const char *unit_mega, double scale)
{
    add(buf, len, ", %s %.4g %s", what, s->stiffness / scale, unit_mega);
    if (s->loss_factor > 0.0)
        add(buf, len, " (loss factor %.3g)", s->loss_factor);
    else if (s->damping > 0.0)
        add(buf, len, " (damping %.4g kN s/m)", s->damping / 1e3);
}

static void describe_support(char *buf, size_t len, const ft_support *s)
{
    if (s->kind == FT_SUPPORT_RIGID) {
        add(buf, len, ", rigid supports");
        return;
    }
    add_spring(buf, len, "pad", &s->pad, "MN/m", 1e6);
    if (s->has_sleeper)
        add(buf, len, ", sleeper %.4g kg", s->sleeper_mass);
    if (s->has_ballast)
        add_spring(buf, len, s->has_sleeper ? "ballast" : "under the pad", &s->ballast, "MN/m",
                   1e6);
}

void ft__describe_track(const ft_study *s, char *buf, size_t len)
{
    if (!len)
        return;
    buf[0] = '\0';
    add(buf, len, "%s rail %.4g kg/m", ft_beam_theory_name(s->rail.beam), s->rail.mass);
    const ft_layout *l = &s->layout;
    switch (l->kind) {
    case FT_LAYOUT_BIPERIODIC:
        add(buf, len, ", bi-periodic sleepers %.4g m + %.4g m", l->spacings[0], l->spacings[1]);
        break;
    case FT_LAYOUT_VSHAPED:
        add(buf, len, ", V-shaped sleepers %.4g m apart at %.3g deg", l->spacing, l->angle_deg);
        break;
    case FT_LAYOUT_DOUBLE_FASTENER:
        add(buf, len, ", double fasteners %.4g m apart (gap %.4g m)", l->spacing,
            l->fastener_gap);
        break;
    case FT_LAYOUT_CUSTOM:
        add(buf, len, ", %zu supports per %.4g m cell", l->n_custom, l->period);
        break;
    case FT_LAYOUT_CONTINUOUS:
        add(buf, len, ", continuous foundation %.4g MN/m^2", s->foundation.stiffness / 1e6);
        if (s->foundation.loss_factor > 0.0)
            add(buf, len, " (loss factor %.3g)", s->foundation.loss_factor);
        break;
    default:
        add(buf, len, ", sleepers %.4g m apart", l->spacing);
        break;
    }
    if (s->has_support)
        describe_support(buf, len, &s->support);
    if (s->n_defects)
        add(buf, len, ", %zu local defect%s", s->n_defects, s->n_defects == 1 ? "" : "s");
}

void ft__describe_case(const ft__plot_ctx *x, char *buf, size_t len)
{
    if (!len)
        return;
    buf[0] = '\0';
    const ft_study_case *sc = x->sc;
    if (x->summary) {
        if (x->swept && x->swept[0])
            add(buf, len, "%zu cases over %s", x->n_cases, x->swept);
        else
            add(buf, len, "%zu variants", x->n_cases);
        sc = NULL;
    } else if (sc && sc->name[0])
        add(buf, len, "variant %s", sc->name);
    else if (x->n_cases > 1)
        add(buf, len, "case %zu of %zu", x->ci + 1, x->n_cases);
    for (size_t k = 0; sc && k < sc->n_swept; k++)
        add(buf, len, "%s%s = %s", k == 0 ? (buf[0] ? ": " : "") : ", ", sc->swept_paths[k],
            sc->swept_values[k]);
    for (size_t k = 0; x->o && k < x->o->n_overrides; k++)
        add(buf, len, "%s--set %s=%s", buf[0] ? ", " : "", x->o->overrides[k].path,
            x->o->overrides[k].value);
}

/* Break text into lines of at most width characters, at the last ", " or " - " that fits,
 * else at the last space. */
static void wrap(char *text, size_t width)
{
    size_t start = 0;
    for (;;) {
        const size_t n = strlen(text + start);
        if (n <= width)
            return;
        size_t cut = 0, space = 0;
        for (size_t i = start + 1; i < start + width; i++) {
            if ((text[i] == ',' && text[i + 1] == ' ') || (text[i] == ' ' && text[i + 1] == '-'))
                cut = text[i] == ',' ? i + 1 : i; /* keep the comma; the space becomes the break */
            if (text[i] == ' ')
                space = i;
        }
        if (!cut)
            cut = space;
        if (!cut)
            return;
        text[cut] = '\n';
        start = cut + 1;
    }
}

void ft__plot_title(const ft__plot_ctx *x, const char *what, char *buf, size_t len)
{
    char track[512] = "", which[512];
    if (!x->summary && x->study) /* the track of a summary differs from case to case */
        ft__describe_track(x->study, track, sizeof track);
    ft__describe_case(x, which, sizeof which);
    snprintf(buf, len, "%s%s%s\n%s%s%s",
             x->study   ? x->study->title
             : x->title ? x->title
                        : "",
             what && what[0] ? ": " : "", what ? what : "", which,
             which[0] && track[0] ? " - " : "", track);
    /* each line on its own (the first one ends at the first newline) */
    char *nl = strchr(buf, '\n');
    if (nl)
        *nl = '\0';
    wrap(buf, 110);
    if (nl) {
        *nl = '\n';
        wrap(nl + 1, 115);
    }
}
