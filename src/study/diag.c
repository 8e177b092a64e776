/* floqtrack — study diagnostics: filling and rendering one "FILE:LINE:COL: path: message". */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_internal.h"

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
    if (!diag)
        return;
    copy_trunc(diag->file, sizeof diag->file, file);
    diag->line = line > 0 ? line : 0;
    /* A column without a line says nothing; keep the pair consistent. */
    diag->column = diag->line && column > 0 ? column : 0;
    copy_trunc(diag->path, sizeof diag->path, path);
    vsnprintf(diag->message, sizeof diag->message, fmt, ap);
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
    const char *file, *path;

    if (!diag)
        return snprintf(buf, len, "%s", "");
    file = diag->file;
    path = diag->path;
    if (diag->line > 0 && diag->column > 0)
        snprintf(where, sizeof where, "%d:%d", diag->line, diag->column);
    else if (diag->line > 0)
        snprintf(where, sizeof where, "%d", diag->line);
    /* Each part is followed by ": " only when present, so that a diagnostic without position
     * or path still reads as "FILE: message". */
    return snprintf(buf, len, "%s%s%s%s%s%s%s%s", file, file[0] ? ":" : "", where,
                    where[0] ? ":" : "", (file[0] || where[0]) ? " " : "", path,
                    path[0] ? ": " : "", diag->message);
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
