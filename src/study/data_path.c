/* floqtrack — the data files a study names (rail_surface.file, fit.measured[].file): resolved
 * against the study file's folder, and with a data root (ft_study_set_data_root, the CLI's
 * --data-root) refused unless they lie inside it once every symbolic link is resolved (issue 10
 * item 12: a study from an untrusted source must not read /etc/shadow or a private key, nor
 * quote them in its messages). The root itself, and the open that reads from the checked file,
 * are util/data_root.c's. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floqtrack/study.h"
#include "study/schema.h"
#include "util/error.h"
#include "util/util.h"

ft_status ft_study_set_data_root(const char *dir)
{
    if (!dir) {
        ft__data_root_set(NULL);
        return FT_OK;
    }
    char *real = realpath(dir, NULL);
    if (!real)
        return ft__fail(FT_ERR_IO, "cannot resolve %s: %s", dir, strerror(errno));
    const int bad = ft__data_root_set(real);
    free(real);
    if (bad)
        return ft__fail(FT_ERR_IO, "cannot resolve %s: path too long", dir);
    return FT_OK;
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
    const char *data_root = ft__data_root();
    if (!data_root)
        return FT_OK;
    char *real = realpath(out, NULL);
    if (!real)
        return ft__node_fail(c, v, "cannot read the %s %s: %s", what, out, strerror(errno));
    ft_status st = FT_OK;
    if (!ft__data_root_holds(real))
        st = ft__node_fail(c, v, "the %s %s is outside the data root %s (--data-root: a study "
                           "may name data files inside it only, links resolved)", what, out,
                           data_root);
    else if (strlen(real) >= outlen)
        st = ft__node_fail(c, v, "file name too long");
    else /* the checked file, without links; every reader opens it again under the root
            (ft__fopen_data), so that a link swapped in later is refused there */
        memcpy(out, real, strlen(real) + 1);
    free(real);
    return st;
}
