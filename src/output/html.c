/* floqtrack — the command-line tool: report.html, one self-contained page per output folder.
 *
 * The page is made from what the folder holds once its tables and plots are written, and from
 * the run record about to be written (run.json less its file list): the study as understood,
 * the headline figures with units and meanings, every plot (its SVG inline as a data: URI, so
 * the page needs no other file and no network), a preview of every table with a link to its
 * CSV, the provenance, and for a sweep or comparison the index of its cases, each linked to the
 * case's own page. Nothing is fetched: no script, no style sheet, no font from elsewhere.
 * tests/cli/report_page.sh opens it in headless Chromium. */
#define _GNU_SOURCE /* fopencookie: the page's FILE writes through the atomic writer */
#include <dirent.h>
#include <errno.h>
#include <json-c/json.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output/output.h"
#include "output/present.h"

enum { PREVIEW_ROWS = 6, INDEX_ROWS = 2000, MAX_FILES = 512, PREVIEW_BLOCK = 1 << 16 };

static void esc(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

/* A link target: every byte outside the safe set percent-encoded. */
static void href(FILE *f, const char *s)
{
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
            strchr("-_./~", c))
            fputc(c, f);
        else
            fprintf(f, "%%%02X", c);
    }
}

static void base64(FILE *f, const unsigned char *p, size_t n)
{
    static const char a[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        const unsigned v = (unsigned)p[i] << 16 | (i + 1 < n ? (unsigned)p[i + 1] << 8 : 0) |
                           (i + 2 < n ? p[i + 2] : 0);
        fputc(a[v >> 18 & 63], f);
        fputc(a[v >> 12 & 63], f);
        fputc(i + 1 < n ? a[v >> 6 & 63] : '=', f);
        fputc(i + 2 < n ? a[v & 63] : '=', f);
    }
}

/* The whole of a (small) file, NUL-terminated; NULL if it cannot be read. */
static char *slurp(const char *dir, const char *name, size_t *len)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *s = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n + 65536 + 1 > cap) {
            cap = 2 * cap + 65536 + 1;
            char *g = realloc(s, cap);
            if (!g) {
                free(s);
                fclose(f);
                return NULL;
            }
            s = g;
        }
        const size_t r = fread(s + n, 1, 65536, f);
        n += r;
        if (r == 0)
            break;
    }
    fclose(f);
    s[n] = '\0';
    if (len)
        *len = n;
    return s;
}

static int exists(const char *dir, const char *name)
{
    char path[2048];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return stat(path, &st) == 0;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The plain files of dir (not hidden), sorted; *n their number. */
static char **files_of(const char *dir, size_t *n)
{
    DIR *d = opendir(dir);
    char **names = calloc(MAX_FILES, sizeof *names);
    *n = 0;
    struct dirent *e;
    while (d && names && *n < MAX_FILES && (e = readdir(d)) != NULL) {
        struct stat st;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (e->d_name[0] != '.' && lstat(path, &st) == 0 && S_ISREG(st.st_mode) &&
            (names[*n] = strdup(e->d_name)) != NULL)
            (*n)++;
    }
    if (d)
        closedir(d);
    if (names)
        qsort(names, *n, sizeof *names, by_name);
    return names;
}

static int ends_with(const char *s, const char *suffix)
{
    const size_t a = strlen(s), b = strlen(suffix);
    return a >= b && !strcmp(s + a - b, suffix);
}

/* ---- CSV previews -------------------------------------------------------------------------- */

/* The next field of a CSV line (RFC 4180 quotes) into out; returns the position after it. */
static const char *csv_field(const char *p, char *out, size_t len)
{
    size_t n = 0;
    if (*p == '"') {
        for (p++; *p && !(*p == '"' && p[1] != '"'); p++) {
            if (*p == '"')
                p++;
            if (n + 1 < len)
                out[n++] = *p;
        }
        if (*p == '"')
            p++;
    }
    for (; *p && *p != ',' && *p != '\n' && *p != '\r'; p++)
        if (n + 1 < len)
            out[n++] = *p;
    out[n] = '\0';
    return *p == ',' ? p + 1 : p;
}

/* A cell's text: a long number shown to 6 significant digits (the CSV keeps all 17; the full
 * value is the cell's tooltip), anything else as it is. */
static void cell_text(FILE *f, const char *field)
{
    char *end;
    const double v = strtod(field, &end);
    if (end != field && *end == '\0' && strlen(field) > 8 && strspn(field, "0123456789+-.eE") ==
        strlen(field)) {
        fputs("<span title=\"", f);
        esc(f, field);
        fprintf(f, "\">%.6g</span>", v);
    } else {
        esc(f, field);
    }
}

/* One CSV line as a table row; the first cell linked to link (if not NULL). */
static void csv_row(FILE *f, const char *line, const char *cell, const char *link)
{
    char field[512];
    fputs("<tr>", f);
    int first = 1;
    for (const char *p = line; *p && *p != '\n' && *p != '\r'; first = 0) {
        p = csv_field(p, field, sizeof field);
        fprintf(f, "<%s>", cell);
        if (first && link) {
            fputs("<a href=\"", f);
            href(f, link);
            fputs("\">", f);
            esc(f, field);
            fputs("</a>", f);
        } else {
            cell_text(f, field);
        }
        fprintf(f, "</%s>", cell);
    }
    fputs("</tr>\n", f);
}

/* A table's first rows and its size, read as a stream (a time history may be large) in
 * blocks whose lines are counted with memchr: a 10,000-frequency bands.csv (1.5 MB) took 1.4 ms
 * line by line with getline, a fifth of that in blocks (issue 12). The first PREVIEW_ROWS + 1
 * lines are kept whole, whatever their length. A file the atomic writer wrote (every table of
 * a run) has its lines counted already (ft__output_known_lines) and its size in its stat: only
 * the blocks that hold its first lines are read (one, for bands.csv). */
static void table_preview(FILE *f, const char *dir, const char *name)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *in = fopen(path, "rb");
    if (!in)
        return;
    struct stat st;
    uint64_t known_lines = 0;
    const int known = fstat(fileno(in), &st) == 0 && S_ISREG(st.st_mode) &&
                      ft__output_known_lines(path, &st, &known_lines);
    char *head[PREVIEW_ROWS + 1] = {NULL};
    size_t n_lines = 0, bytes = 0;
    char *buf = malloc(PREVIEW_BLOCK);
    char *part = NULL; /* the head line being read, across blocks */
    size_t part_len = 0;
    int partial = 0;   /* the last block did not end a line */
    int lost = 0;      /* the head line being read could not be kept */
    size_t got;
    while (buf && !(known && n_lines > PREVIEW_ROWS)
           && (got = fread(buf, 1, PREVIEW_BLOCK, in)) > 0) {
        bytes += got;
        for (const char *p = buf, *end = buf + got; p < end;) {
            const char *nl = memchr(p, '\n', (size_t)(end - p));
            const char *stop = nl ? nl + 1 : end;
            if (n_lines <= PREVIEW_ROWS && !lost) {
                char *grown = realloc(part, part_len + (size_t)(stop - p) + 1);
                if (grown) {
                    memcpy(grown + part_len, p, (size_t)(stop - p));
                    part_len += (size_t)(stop - p);
                    grown[part_len] = '\0';
                } else { /* out of memory: the row is not shown (as a failed strdup) */
                    free(part);
                    lost = 1;
                }
                part = grown;
            }
            partial = !nl;
            if (nl) {
                if (n_lines <= PREVIEW_ROWS)
                    head[n_lines] = part;
                part = NULL;
                part_len = 0;
                lost = 0;
                n_lines++;
            }
            p = stop;
        }
    }
    if (partial) { /* a last line without its newline is a line (as getline reads it) */
        if (n_lines <= PREVIEW_ROWS)
            head[n_lines] = part;
        else
            free(part);
        part = NULL;
        n_lines++;
    }
    free(part);
    free(buf);
    fclose(in);
    if (known) { /* the head is complete (its last line ended, or the file did) */
        n_lines = (size_t)known_lines;
        bytes = (size_t)st.st_size;
    }
    const size_t rows = n_lines ? n_lines - 1 : 0;
    fputs("<section class=\"table\"><h3><a href=\"", f);
    href(f, name);
    fputs("\">", f);
    esc(f, name);
    fprintf(f, "</a></h3><p>%zu row%s, %zu bytes%s</p>\n<div class=\"scroll\"><table>\n", rows,
            rows == 1 ? "" : "s", bytes, rows > PREVIEW_ROWS ? "; the first rows" : "");
    for (size_t i = 0; i <= PREVIEW_ROWS && i < n_lines; i++)
        if (head[i])
            csv_row(f, head[i], i == 0 ? "th" : "td", NULL);
    for (size_t i = 0; i <= PREVIEW_ROWS; i++)
        free(head[i]);
    fputs("</table></div></section>\n", f);
}

/* The index of a sweep or comparison: every row, the first cell linked to the case's page. */
static void case_index(FILE *f, const char *dir, const char *casedir, const char *name,
                       const char *top_name)
{
    /* read line by line: the index shows INDEX_ROWS rows, and the memory of the summary
     * must not grow with the number of cases (cases.csv of 100,000 cases is ~20 MB) */
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *in = fopen(path, "rb");
    if (!in)
        return;
    fputs("<section id=\"cases\"><h2>", f);
    esc(f, top_name);
    fputs("</h2><p>Every case with its headline figures (from <a href=\"", f);
    href(f, name);
    fputs("\">", f);
    esc(f, name);
    fputs("</a>); the first column links to the case's own page.</p>\n"
          "<div class=\"scroll\"><table>\n", f);
    const int sweep = !strcmp(name, "cases.csv");
    char *line = NULL;
    size_t cap = 0;
    int more = 0;
    for (size_t i = 0; (more = getline(&line, &cap, in) > 0) != 0 && i <= INDEX_ROWS; i++) {
        char first[256], link[300];
        csv_field(line, first, sizeof first);
        if (sweep)
            snprintf(link, sizeof link, "case-%03ld/report.html", strtol(first, NULL, 10));
        else
            snprintf(link, sizeof link, "%s/report.html", first);
        const int linked = i > 0 && !strchr(first, '/') && strcmp(first, "..") &&
                           exists(casedir, link);
        csv_row(f, line, i == 0 ? "th" : "td", linked ? link : NULL);
    }
    free(line);
    fclose(in);
    if (more)
        fprintf(f, "</table></div><p>(the first %d cases; all of them in the CSV)</p>", INDEX_ROWS);
    else
        fputs("</table></div>", f);
    fputs("</section>\n", f);
}

/* ---- plots, figures, study, provenance ----------------------------------------------------------- */

static void plot(FILE *f, const char *dir, const char *svg)
{
    size_t len;
    char *text = slurp(dir, svg, &len);
    if (!text)
        return;
    char png[512];
    snprintf(png, sizeof png, "%.*s.png", (int)(strlen(svg) - 4), svg);
    fputs("<figure><img alt=\"", f);
    esc(f, svg);
    fputs("\" src=\"data:image/svg+xml;base64,", f);
    base64(f, (const unsigned char *)text, len);
    fputs("\"><figcaption>", f);
    esc(f, svg);
    fputs(": <a href=\"", f);
    href(f, svg);
    fputs("\">SVG</a>", f);
    if (exists(dir, png)) {
        fputs(", <a href=\"", f);
        href(f, png);
        fputs("\">PNG</a>", f);
    }
    fputs("</figcaption></figure>\n", f);
    free(text);
}

/* The meaning of a figure from the catalogue (a pattern's <...> matches any text). */
static const char *meaning_of(const char *name)
{
    size_t n;
    const ft_figure_entry *e = ft_figure_catalogue(&n);
    for (size_t i = 0; i < n; i++) {
        const char *lt = strchr(e[i].pattern, '<'), *gt = lt ? strchr(lt, '>') : NULL;
        if (!lt && !strcmp(e[i].pattern, name))
            return e[i].meaning;
        if (gt && !strncmp(name, e[i].pattern, (size_t)(lt - e[i].pattern)) &&
            ends_with(name, gt + 1) && strlen(name) > strlen(e[i].pattern) - strlen(lt) + strlen(gt + 1))
            return e[i].meaning;
    }
    return "";
}

static void figures(FILE *f, struct json_object *run)
{
    struct json_object *a;
    if (!json_object_object_get_ex(run, "figures", &a) || !json_object_array_length(a))
        return;
    fputs("<section id=\"figures\"><h2>Headline figures</h2><table>\n"
          "<tr><th>figure</th><th>value</th><th>unit</th><th>meaning</th></tr>\n", f);
    for (size_t i = 0; i < json_object_array_length(a); i++) {
        struct json_object *g = json_object_array_get_idx(a, i), *name, *unit, *value;
        if (!json_object_object_get_ex(g, "name", &name) ||
            !json_object_object_get_ex(g, "value", &value))
            continue;
        json_object_object_get_ex(g, "unit", &unit);
        fputs("<tr><td><code>", f);
        esc(f, json_object_get_string(name));
        fprintf(f, "</code></td><td class=\"num\">%.6g</td><td>", json_object_get_double(value));
        const char *u = unit ? json_object_get_string(unit) : "";
        esc(f, strcmp(u, "1") ? u : "");
        fputs("</td><td>", f);
        esc(f, meaning_of(json_object_get_string(name)));
        fputs("</td></tr>\n", f);
    }
    fputs("</table></section>\n", f);
}

/* A JSON object as rows "key.path | value" (arrays of scalars on one row). */
static void flat(FILE *f, struct json_object *o, const char *prefix, int depth)
{
    if (depth > 8)
        return;
    json_object_object_foreach(o, key, val) {
        char path[512];
        const int w = snprintf(path, sizeof path, "%.250s%s%.250s", prefix, prefix[0] ? "." : "",
                               key);
        (void)w;
        if (json_object_is_type(val, json_type_object)) {
            flat(f, val, path, depth + 1);
            continue;
        }
        fputs("<tr><td><code>", f);
        esc(f, path);
        fputs("</code></td><td>", f);
        esc(f, json_object_is_type(val, json_type_string)
                   ? json_object_get_string(val)
                   : json_object_to_json_string_ext(val, JSON_C_TO_STRING_PLAIN |
                                                             JSON_C_TO_STRING_NOSLASHESCAPE));
        fputs("</td></tr>\n", f);
    }
}

static void keyed(FILE *f, struct json_object *run, const char *key, const char *id,
                  const char *heading, const char *text)
{
    struct json_object *o;
    if (!json_object_object_get_ex(run, key, &o) || !json_object_is_type(o, json_type_object))
        return;
    fprintf(f, "<section id=\"%s\"><h2>%s</h2><p>%s</p><table>\n", id, heading, text);
    flat(f, o, "", 0);
    fputs("</table></section>\n", f);
}

static const char style[] =
    "body{font-family:sans-serif;max-width:1250px;margin:1em auto;padding:0 1em;color:#222}"
    "h1{font-size:1.5em}h2{border-bottom:1px solid #ccc;margin-top:1.6em}"
    "table{border-collapse:collapse;font-size:.9em}td,th{border:1px solid #ddd;padding:2px 6px;"
    "text-align:left}th{background:#f2f2f2}td.num{text-align:right;font-family:monospace}"
    ".scroll{overflow-x:auto}figure{margin:1em 0}figure img{width:100%;max-width:1200px;"
    "border:1px solid #eee}nav a{margin-right:1em}code{font-size:.95em}";

static void page(FILE *f, const char *dir, struct json_object *run, const char *title,
                 const char *index_csv, const char *casedir, char **names, size_t n)
{
    const char *nl = strchr(title, '\n');
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
          "<meta name=\"viewport\" content=\"width=device-width\"><title>", f);
    char *first = strndup(title, nl ? (size_t)(nl - title) : strlen(title));
    esc(f, first ? first : "");
    free(first);
    fprintf(f, "</title><style>%s</style></head><body>\n<h1>", style);
    if (nl) {
        char *t = strndup(title, (size_t)(nl - title));
        esc(f, t);
        free(t);
        fputs("</h1><p>", f);
        esc(f, nl + 1);
        fputs("</p>\n", f);
    } else {
        esc(f, title);
        fputs("</h1>\n", f);
    }
    /* the sections this page has */
    struct json_object *o;
    const int has_figures = json_object_object_get_ex(run, "figures", &o) &&
                            json_object_array_length(o) > 0;
    const int has_study = json_object_object_get_ex(run, "study", &o);
    fputs("<nav>", f);
    if (index_csv)
        fputs("<a href=\"#cases\">cases</a>", f);
    if (has_figures)
        fputs("<a href=\"#figures\">figures</a>", f);
    fputs("<a href=\"#plots\">plots</a><a href=\"#tables\">tables</a>", f);
    if (has_study)
        fputs("<a href=\"#study\">study</a>", f);
    fputs("<a href=\"#provenance\">provenance</a><a href=\"#files\">files</a></nav>\n", f);
    /* what the results must not be taken for, and plots that failed, before anything else */
    struct json_object *w, *pl, *failed;
    if (json_object_object_get_ex(run, "warnings", &w) && json_object_array_length(w) > 0) {
        fputs("<section id=\"warnings\"><h2>Warnings</h2><ul>\n", f);
        for (size_t i = 0; i < json_object_array_length(w); i++) {
            fputs("<li>", f);
            esc(f, json_object_get_string(json_object_array_get_idx(w, i)));
            fputs("</li>\n", f);
        }
        fputs("</ul></section>\n", f);
    }
    if (json_object_object_get_ex(run, "plots", &pl) &&
        json_object_object_get_ex(pl, "failed", &failed) && json_object_array_length(failed)) {
        fputs("<p><strong>Plots not drawn:</strong> ", f);
        for (size_t i = 0; i < json_object_array_length(failed); i++) {
            esc(f, json_object_get_string(json_object_array_get_idx(failed, i)));
            fputs(i + 1 < json_object_array_length(failed) ? ", " : " (see the run's messages)</p>\n", f);
        }
    }
    if (index_csv)
        case_index(f, dir, casedir ? casedir : dir, index_csv, !strcmp(index_csv, "cases.csv") ? "Cases" : "Variants");
    figures(f, run);
    fputs("<section id=\"plots\"><h2>Plots</h2>\n", f);
    size_t n_plots = 0;
    for (size_t i = 0; i < n; i++)
        if (ends_with(names[i], ".svg")) {
            plot(f, dir, names[i]);
            n_plots++;
        }
    if (!n_plots)
        fputs("<p>No plots (run without --no-plot, with gnuplot installed, to draw them).</p>\n",
              f);
    fputs("</section>\n<section id=\"tables\"><h2>Tables</h2>\n<p>Every column is described in "
          "docs/outputs.md.</p>\n", f);
    for (size_t i = 0; i < n; i++)
        if (ends_with(names[i], ".csv"))
            table_preview(f, dir, names[i]);
    fputs("</section>\n", f);
    keyed(f, run, "study", "study", "The study as understood",
          "Every key with the value the run used (defaults filled in, overrides applied).");
    keyed(f, run, "provenance", "provenance", "Provenance",
          "The build, the machine and the command line of this run.");
    fputs("<section id=\"files\"><h2>Files</h2><ul>\n", f);
    for (size_t i = 0; i < n; i++) {
        fputs("<li><a href=\"", f);
        href(f, names[i]);
        fputs("\">", f);
        esc(f, names[i]);
        fputs("</a></li>\n", f);
    }
    if (exists(dir, "optimum/report.html"))
        fputs("<li><a href=\"optimum/report.html\">optimum/report.html</a> (the optimum's "
              "own page)</li>\n", f);
    fputs("<li><a href=\"run.json\">run.json</a> (sizes and SHA-256 of every file)</li>\n"
          "</ul></section>\n</body></html>\n", f);
}

/* What the page is drawn from (emit_page). */
typedef struct page_ctx {
    const char *dir, *title, *index_csv, *casedir;
    struct json_object *run;
    char **names;
    size_t n;
} page_ctx;

/* A write of the page's FILE: through ft__output_write_all, so that the atomic writer hashes
 * the page as it is written (run.json does not read it back). */
static ssize_t page_write(void *cookie, const char *buf, size_t size)
{
    const int e = ft__output_write_all(*(const int *)cookie, buf, size);
    if (e != 0) {
        errno = e;
        return -1;
    }
    return (ssize_t)size;
}

/* The page written straight into its staged file: a sweep's index of 2,000 rows is not held
 * in memory (the memory of a sweep's summary does not grow with its cases). */
static ft_status emit_page(int fd, const void *ctx, char *err, size_t errlen)
{
    const page_ctx *x = ctx;
    int cookie = fd;
    FILE *f = fopencookie(&cookie, "w", (cookie_io_functions_t){NULL, page_write, NULL, NULL});
    if (!f) {
        snprintf(err, errlen, "cannot write report.html");
        return FT_ERR_IO;
    }
    page(f, x->dir, x->run, x->title, x->index_csv, x->casedir, x->names, x->n);
    errno = 0;
    if (fclose(f) != 0) {
        snprintf(err, errlen, "%s", errno ? strerror(errno) : "cannot write report.html");
        return FT_ERR_IO;
    }
    return FT_OK;
}

int ft__write_report_html(const char *dir, struct json_object *run, const char *title,
                          const char *index_csv, const char *casedir, char *err, size_t errlen)
{
    size_t n = 0;
    char **names = files_of(dir, &n);
    if (!names) {
        snprintf(err, errlen, "out of memory writing report.html");
        return -1;
    }
    const page_ctx x = {dir, title ? title : "floqtrack", index_csv, casedir, run, names, n};
    ft__stage *stage = ft__stage_create(dir);
    const int rc = stage && ft__stage_emit(stage, "report.html", emit_page, &x, err, errlen) ==
                                FT_OK && ft__stage_commit(stage, err, errlen) == FT_OK
                       ? 0
                       : -1;
    ft__stage_destroy(stage);
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
    return rc;
}
