/* Allocation failures on demand, for the out-of-memory tests (tests/run/test_failure.c,
 * tests/study/test_nomem.c): the library's malloc, calloc and realloc are wrapped at link time
 * (-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc in the test's link arguments) so that the
 * allocation `countdown` calls ahead fails. Include this header in one file of the test only:
 * it defines the wrappers. */
#ifndef FT_NOMEM_H
#define FT_NOMEM_H

#include <stddef.h>

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);

static long countdown = -1; /* allocations left before one fails; -1: never fail */
static int failed;          /* an allocation failed since the test last set this to 0 */

static int fail_now(void)
{
    if (countdown < 0)
        return 0;
    if (countdown-- == 0) {
        failed = 1;
        return 1;
    }
    return 0;
}

void *__wrap_malloc(size_t size) { return fail_now() ? NULL : __real_malloc(size); }
void *__wrap_calloc(size_t n, size_t size) { return fail_now() ? NULL : __real_calloc(n, size); }
void *__wrap_realloc(void *p, size_t size)
{
    return fail_now() ? NULL : __real_realloc(p, size);
}

#endif
