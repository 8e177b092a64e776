/* The library's one error channel, internal side (include/floqtrack/status.h states the rule).
 *
 * A failing library call records a one-line message for the calling thread with ft__fail and
 * returns the status; ft_errmsg() reads it. Thread-local, so concurrent plans on different
 * threads (the time domain's speed sweep, a parallel study) keep their own messages.
 */
#ifndef FT_UTIL_ERROR_H
#define FT_UTIL_ERROR_H

#include <pthread.h>
#include <stdarg.h>
#include <stddef.h>

#include "floqtrack/status.h"

/* Record the message (printf format) for this thread and return st. */
ft_status ft__fail(ft_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The same with a va_list. */
ft_status ft__vfail(ft_status st, const char *fmt, va_list ap)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 0)))
#endif
    ;

/* The failure of an object that keeps its own message (a plan shared by threads): the message
 * (printf format, cut to msglen bytes) copied into msg under lock (NULL: the object has no
 * lock) and recorded for this thread; returns st. */
ft_status ft__vfail_into(char *msg, size_t msglen, pthread_mutex_t *lock, ft_status st,
                         const char *fmt, va_list ap);

/* Record st with its generic text (ft_status_string) unless a message was recorded since the
 * last ft__error_clear: for failures deep inside (out of memory) that have nothing to add. */
ft_status ft__fail_status(ft_status st);

/* Write the message (printf format) into err (errlen bytes; err may be NULL) and into the
 * thread's channel: the message functions of the (err, errlen) calls. */
void ft__set_err(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The end of a public call on an object that keeps its own message: st unchanged; on failure
 * the object's message (or, empty or NULL, the status's text) becomes the thread's. */
ft_status ft__publish(ft_status st, const char *object_message);

/* The end of a public create whose object keeps its own message in ->errmsg (the one way to
 * fail, status.h): on failure that message (or the thread's, where nothing was built) is
 * published and the half-built object destroyed; *out is the object or NULL. */
#define FT__FINISH_CREATE(out, st, obj, destroy)                                               \
    do {                                                                                       \
        if ((st) != FT_OK) {                                                                   \
            ft__publish((st), (obj) ? (obj)->errmsg : NULL);                                   \
            destroy(obj);                                                                      \
            (obj) = NULL;                                                                      \
        }                                                                                      \
        *(out) = (obj);                                                                        \
    } while (0)

/* Forget this thread's message (at the start of a public call that may set it). */
void ft__error_clear(void);

#endif
