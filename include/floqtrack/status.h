/* floqtrack — status codes and the one way to fail.
 *
 * The rule, for every library call:
 *   - A call that can fail returns an ft_status; FT_OK is success, anything else failure.
 *   - A create or plan function ft_X_create(ft_X **out, ...) sets *out to a new object on
 *     success; on failure it sets *out to NULL and frees everything it built: there is never a
 *     half-built object to inspect or destroy.
 *   - A failure leaves a one-line message for the calling thread (what failed, the offending
 *     value and the rule it breaks): ft_errmsg() returns it, valid until the next failing call
 *     on the same thread. ft_status_string gives the generic text of a code.
 *   - The library never prints and never exits.
 * The per-object message functions (ft_bands_errmsg, ...) and the (err, errlen) buffers of
 * some calls carry the same text (given NULL, the object functions return ft_errmsg()): they
 * stay for existing code; new code reads ft_errmsg(). tests/run/test_failure.c checks the rule
 * for every create and plan function, with bad input and with out of memory at every
 * allocation.
 */
#ifndef FLOQTRACK_STATUS_H
#define FLOQTRACK_STATUS_H

/* A complex double in the public structs and calls: C's double complex, C++'s
 * std::complex<double> (the same two doubles, real part first, in both languages). */
#ifdef __cplusplus
#include <complex>
typedef std::complex<double> ft_complex;
#else
#include <complex.h>
typedef double complex ft_complex;
#endif

/* The library's public symbols: every declaration between FT_API_BEGIN and FT_API_END (the
 * public headers) is exported from the shared library, which is built with hidden visibility:
 * the ft__ internals stay inside it. */
#if defined(__GNUC__) || defined(__clang__)
#define FT_API_BEGIN _Pragma("GCC visibility push(default)")
#define FT_API_END _Pragma("GCC visibility pop")
#else
#define FT_API_BEGIN
#define FT_API_END
#endif

#ifdef __cplusplus
extern "C" {
#endif

FT_API_BEGIN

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

/* The message of the last failure on the calling thread ("" if none yet). Thread-local storage
 * owned by the library; copy it if it must outlive the next failing call. */
const char *ft_errmsg(void);

FT_API_END

#ifdef __cplusplus
}
#endif

#endif
