/* floqtrack — the data files a study names (rail_surface.file, fit.measured[].file): resolved
 * against the study file's folder, and with a data root (ft_study_set_data_root, the CLI's
 * --data-root) refused unless they lie inside it once every symbolic link is resolved (issue 10
 * item 12: a study from an untrusted source must not read /etc/shadow or a private key, nor
 * quote them in its messages). */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/study.h"
#include "study/schema.h"
#include "util/error.h"
#include "util/util.h"

/* The data root as realpath(3) gave it; "" for none. Process-wide by design: it is a policy of
 * the program (set once from its command line), not of one load. */
static char data_root[PATH_MAX];

ft_status ft_study_set_data_root(const char *dir)
{
    if (!dir) {
        data_root[0] = '\0';
        return FT_OK;
    }
    char *real = realpath(dir, NULL);
    if (!real)
        return ft__fail(FT_ERR_IO, "cannot resolve %s: %s", dir, strerror(errno));
    const size_t n = strlen(real);
    if (n >= sizeof data_root) {
        free(real);
        return ft__fail(FT_ERR_IO, "cannot resolve %s: path too long", dir);
    }
    memcpy(data_root, real, n + 1);
    free(real);
    return FT_OK;
}

/* 1 when real (an absolute path without links) lies inside the data root. */
static int inside_root(const char *real)
{
    const size_t n = strlen(data_root);
    if (n == 1) /* "/" holds everything */
        return 1;
    return strncmp(real, data_root, n) == 0 && (real[n] == '/' || real[n] == '\0');
}

ft_status ft__data_path(ft__vctx *c, const ft__ynode *v, const char *what, char *out,
                        size_t outlen)
{
    const char *study_path = c->study_path ? c->study_path : "";
    char got[64];
    if (v->kind != FT__Y_SCALAR || v->len == 0)
        return ft__node_fail(c, v, "expected a file name (got %s)",
                             ft__describe(v, got, sizeof got));
    if (ft__escape(NULL, 0, v->text, v->len) != v->len)
        return ft__node_fail(c, v, "a file name holds no control characters");
    /* relative to the folder of the study file, not to the working directory */
    const char *slash = strrchr(study_path, '/');
    const int dir = slash && v->text[0] != '/' ? (int)(slash - study_path) + 1 : 0;
    if ((size_t)dir + v->len >= outlen)
        return ft__node_fail(c, v, "file name too long");
    snprintf(out, outlen, "%.*s%s", dir, study_path, v->text);
    if (!data_root[0])
        return FT_OK;
    char *real = realpath(out, NULL);
    if (!real)
        return ft__node_fail(c, v, "cannot read the %s %s: %s", what, out, strerror(errno));
    ft_status st = FT_OK;
    if (!inside_root(real))
        st = ft__node_fail(c, v, "the %s %s is outside the data root %s (--data-root: a study "
                           "may name data files inside it only, links resolved)", what, out,
                           data_root);
    else if (strlen(real) >= outlen)
        st = ft__node_fail(c, v, "file name too long");
    else /* the checked file, without links, is the one read */
        memcpy(out, real, strlen(real) + 1);
    free(real);
    return st;
}
