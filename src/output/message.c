/* floqtrack — what a batch run says goes to the caller's message function (present.h), one
 * message a call and one call at a time (workers say things too: a case's warnings, a plot
 * that failed). Every error line is one line, safe to print (issue 10 item 12): a message may
 * quote the command line (a study's or a folder's name), the study (through the library's
 * messages), a data file or gnuplot's own error: newline, tab, carriage return, ESC and the
 * other control characters, and bytes that are not UTF-8, are written escaped (ft__escape:
 * \n, \t, \r, \xHH, \u00HH), so no escape sequence reaches a terminal and a log reads one
 * message a line. */
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/present.h"
#include "util/util.h"

static pthread_mutex_t say_lock = PTHREAD_MUTEX_INITIALIZER;

static void deliver(const ft_batch_options *o, ft_batch_message_kind kind, const char *text)
{
    pthread_mutex_lock(&say_lock);
    o->message(kind, text, o->user);
    pthread_mutex_unlock(&say_lock);
}

/* An error or a warning is one line without its newline (the caller ends it). */
static int is_line(ft_batch_message_kind kind)
{
    return kind == FT_BATCH_MSG_ERROR || kind == FT_BATCH_MSG_WARNING;
}

void ft__say(const ft_batch_options *o, ft_batch_message_kind kind, const char *fmt, ...)
{
    if (!o || !o->message)
        return;
    /* a report has as many lines as the case has figures: the text is as long as it is */
    va_list ap, aq;
    va_start(ap, fmt);
    va_copy(aq, ap);
    const int len = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *text = len >= 0 ? malloc((size_t)len + 1) : NULL;
    if (text) {
        vsnprintf(text, (size_t)len + 1, fmt, aq);
        if (is_line(kind) && len > 0 && text[len - 1] == '\n')
            text[len - 1] = '\0';
        deliver(o, kind, text);
    }
    va_end(aq);
    free(text);
}

static void veprint(const ft_batch_options *o, ft_batch_message_kind kind, const char *fmt,
                    va_list ap)
{
    if (!o || !o->message)
        return;
    char raw[4096], safe[8192];
    vsnprintf(raw, sizeof raw, fmt, ap);
    size_t n = strlen(raw);
    if (n && raw[n - 1] == '\n') /* the line's own end */
        raw[--n] = '\0';
    ft__escape(safe, sizeof safe, raw, n);
    deliver(o, kind, safe);
}

void ft__eprint(const ft_batch_options *o, ft_batch_message_kind kind, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    veprint(o, kind, fmt, ap);
    va_end(ap);
}

void ft_batch_error(const ft_batch_options *o, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    veprint(o, FT_BATCH_MSG_ERROR, fmt, ap);
    va_end(ap);
}
