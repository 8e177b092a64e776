/* floqtrack — study diagnostics: filling and rendering one "FILE:LINE:COL: path: message". */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_internal.h"
#include "util/util.h"

static void copy_trunc(char *dst, size_t cap, const char *src)
{
    size_t len = src ? strlen(src) : 0;
    if (len >= cap)
        len = cap - 1;
    if (len)
        memcpy(dst, src, len);
    dst[len] = '\0';
}

void ft__diag_vset(ft_diag *diag, const char *file, int line, int column, const char *path,
                   const char *fmt, va_list ap)
{
    char raw[sizeof diag->message];
    if (!diag)
        return;
    copy_trunc(diag->file, sizeof diag->file, file);
    diag->line = line > 0 ? line : 0;
    /* A column without a line says nothing; keep the pair consistent. */
    diag->column = diag->line && column > 0 ? column : 0;
    /* Key paths and messages quote the study's own text: keep them one printable line. */
    ft__escape(diag->path, sizeof diag->path, path ? path : "", path ? strlen(path) : 0);
    vsnprintf(raw, sizeof raw, fmt, ap);
    ft__escape(diag->message, sizeof diag->message, raw, strlen(raw));
}

void ft__diag_set(ft_diag *diag, const char *file, int line, int column, const char *path,
                  const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft__diag_vset(diag, file, line, column, path, fmt, ap);
    va_end(ap);
}

int ft_diag_format(const ft_diag *diag, char *buf, size_t len)
{
    char where[64] = "";
    const char *parts[8];
    size_t total = 0;

    if (!diag)
        return snprintf(buf, len, "%s", "");
    if (diag->line > 0 && diag->column > 0)
        snprintf(where, sizeof where, "%d:%d", diag->line, diag->column);
    else if (diag->line > 0)
        snprintf(where, sizeof where, "%d", diag->line);
    /* Each part is followed by ": " only when present, so that a diagnostic without position
     * or path still reads as "FILE: message". */
    parts[0] = diag->file;
    parts[1] = diag->file[0] ? ":" : "";
    parts[2] = where;
    parts[3] = where[0] ? ":" : "";
    parts[4] = (diag->file[0] || where[0]) ? " " : "";
    parts[5] = diag->path;
    parts[6] = diag->path[0] ? ": " : "";
    parts[7] = diag->message;
    if (len)
        buf[0] = '\0';
    /* Every part is escaped (a file name, or a diagnostic filled by hand, may hold control
     * characters): what is printed is one line, and no escape sequence reaches a terminal. */
    for (size_t i = 0; i < 8; i++) {
        const size_t used = total < len ? total : (len ? len - 1 : 0);
        total += ft__escape(buf ? buf + used : NULL, len > used ? len - used : 0, parts[i],
                            strnlen(parts[i], i == 7 ? sizeof diag->message
                                                     : i == 5 ? sizeof diag->path
                                                     : i == 0 ? sizeof diag->file
                                                              : sizeof where));
    }
    return total > (size_t)2147483647 ? 2147483647 : (int)total;
}

void ft__fmt_double(char *buf, size_t len, double value)
{
    char fixed[352];
    /* The shortest %g text that reads back exactly: "0.55" rather than 0.55000000000000004. */
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, len, "%.*g", prec, value);
        if (strtod(buf, NULL) == value)
            break;
    }
    /* %g switches to an exponent early ("6e+01"); plain digits read better when they are no
     * longer ("60", "3000"), while 1.2e+08 and 1e-12 keep the exponent. */
    if (!strchr(buf, 'e'))
        return;
    for (int prec = 0; prec <= 20; prec++) {
        snprintf(fixed, sizeof fixed, "%.*f", prec, value);
        if (strtod(fixed, NULL) == value) {
            if (strlen(fixed) <= strlen(buf) && strlen(fixed) < len)
                memcpy(buf, fixed, strlen(fixed) + 1);
            return;
        }
    }
}
