/* Version and status texts. */
#include "floqtrack/floqtrack.h"

const char *ft_version(void) { return FLOQTRACK_VERSION; }

const char *ft_status_string(ft_status status)
{
    switch (status) {
    case FT_OK: return "ok";
    case FT_ERR_INVALID: return "invalid argument";
    case FT_ERR_NOMEM: return "out of memory";
    case FT_ERR_NUMERIC: return "numerical failure";
    case FT_ERR_IO: return "input/output error";
    case FT_ERR_STUDY: return "invalid study file";
    case FT_ERR_UNSUPPORTED: return "not supported";
    }
    return "unknown status";
}
