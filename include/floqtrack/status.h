/* floqtrack — status codes shared by every module.
 *
 * Every library call that can fail returns an ft_status. Objects that carry state keep the
 * detailed text of their last error (see e.g. ft_bands_errmsg); ft_status_string gives the
 * generic text of a code. The library never prints and never exits.
 */
#ifndef FLOQTRACK_STATUS_H
#define FLOQTRACK_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ft_status {
    FT_OK = 0,
    FT_ERR_INVALID = 1,      /* bad argument or inconsistent model (a user error)       */
    FT_ERR_NOMEM = 2,        /* allocation failed                                       */
    FT_ERR_NUMERIC = 3,      /* singular matrix, NaN, non-convergence                  */
    FT_ERR_IO = 4,           /* file could not be read or written                      */
    FT_ERR_STUDY = 5,        /* study file is invalid (details in the diagnostic)      */
    FT_ERR_UNSUPPORTED = 6   /* valid request that this version cannot compute        */
} ft_status;

/* Generic, static text for a status code ("ok", "invalid argument", ...). */
const char *ft_status_string(ft_status status);

#ifdef __cplusplus
}
#endif

#endif
