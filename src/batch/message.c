/* floqtrack — the command-line tool: every error line it prints is one line, safe to print
 * (issue 10 item 12). A message may quote the command line (a study's or a folder's name),
 * the study (through the library's messages), a data file or gnuplot's own error: newline,
 * tab, carriage return, ESC and the other control characters, and bytes that are not UTF-8,
 * are written escaped (ft__escape: \n, \t, \r, \xHH, \u00HH), so no escape sequence reaches a
 * terminal and a log reads one message a line. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "batch/batch.h"
#include "util/util.h"

void ft__eprint(const char *fmt, ...)
{
    char raw[4096], safe[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
    size_t n = strlen(raw);
    if (n && raw[n - 1] == '\n') /* the line's own end */
        raw[--n] = '\0';
    ft__escape(safe, sizeof safe, raw, n);
    fprintf(stderr, "%s\n", safe);
}
