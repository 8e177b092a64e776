/* The library's one error channel (src/util/error.h, include/floqtrack/status.h). */
#include "util/error.h"

#include <stdio.h>
#include <string.h>

/* 1 kB: a message names the key, the value and the rule it breaks, never a whole data file. */
static _Thread_local char last_message[1024];

ft_status ft__vfail(ft_status st, const char *fmt, va_list ap)
{
    /* through a local buffer: an argument may be ft_errmsg() itself (a message that wraps the
     * last one) */
    char buf[sizeof last_message];
    vsnprintf(buf, sizeof buf, fmt, ap);
    memcpy(last_message, buf, sizeof buf);
    return st;
}

ft_status ft__fail(ft_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft__vfail(st, fmt, ap);
    va_end(ap);
    return st;
}

ft_status ft__fail_status(ft_status st)
{
    if (last_message[0] == '\0')
        snprintf(last_message, sizeof last_message, "%s", ft_status_string(st));
    return st;
}

void ft__set_err(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft__vfail(FT_OK, fmt, ap);
    va_end(ap);
    if (err && errlen)
        snprintf(err, errlen, "%s", last_message);
}

ft_status ft__publish(ft_status st, const char *object_message)
{
    if (st == FT_OK)
        return st;
    if (object_message && object_message[0]) {
        if (object_message != last_message)
            snprintf(last_message, sizeof last_message, "%s", object_message);
    } else {
        snprintf(last_message, sizeof last_message, "%s", ft_status_string(st));
    }
    return st;
}

void ft__error_clear(void) { last_message[0] = '\0'; }

const char *ft_errmsg(void) { return last_message; }

ft_status ft__vfail_into(char *msg, size_t msglen, pthread_mutex_t *lock, ft_status st,
                         const char *fmt, va_list ap)
{
    char buf[1024];
    vsnprintf(buf, msglen < sizeof buf ? msglen : sizeof buf, fmt, ap);
    if (lock)
        pthread_mutex_lock(lock);
    memcpy(msg, buf, strlen(buf) + 1);
    if (lock)
        pthread_mutex_unlock(lock);
    return ft__fail(st, "%s", buf);
}
