/* The data root (util.h, ft__data_root_*): the folder a study's data files must lie in when the
 * program says so (ft_study_set_data_root, the CLI's --data-root; issue 10 item 12), and the
 * one way a data file is opened under it (ft__data_open): its path resolved, checked against
 * the root, then opened one component at a time without following a link, so that what is
 * read is what was checked. A check on the path and a second open by name would let a link
 * swapped in between (a component, or the file itself) reach anything outside the root. */
#define _GNU_SOURCE /* O_PATH: a folder walked through needs search permission only */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "util/util.h"

#ifndef O_PATH
#define O_PATH O_RDONLY
#endif

/* The root as realpath(3) gave it; "" for none. Process-wide by design: it is a policy of the
 * program (set once from its command line), not of one load. */
static char root[PATH_MAX];

int ft__data_root_set(const char *real)
{
    if (!real) {
        root[0] = '\0';
        return 0;
    }
    const size_t n = strlen(real);
    if (n >= sizeof root)
        return -1;
    memcpy(root, real, n + 1);
    return 0;
}

const char *ft__data_root(void) { return root[0] ? root : NULL; }

int ft__data_root_holds(const char *real)
{
    const size_t n = strlen(root);
    if (n == 0 || (n == 1 && root[0] == '/')) /* no root, or "/": everything */
        return 1;
    return strncmp(real, root, n) == 0 && (real[n] == '/' || real[n] == '\0');
}

/* Open real (absolute, without links, "." or "..": realpath's) from "/" one component at a
 * time, refusing a link at every step (O_NOFOLLOW): a component that became a link after
 * realpath fails with ELOOP or ENOTDIR instead of being followed. */
static int open_walk(const char *real, int flags)
{
    int dir = open("/", O_PATH | O_DIRECTORY | O_CLOEXEC);
    const char *p = real + 1;
    while (dir >= 0) {
        const char *slash = strchr(p, '/');
        if (!slash) {
            const int fd = openat(dir, *p ? p : ".", flags | O_NOFOLLOW | O_CLOEXEC);
            const int e = errno;
            close(dir);
            errno = e;
            return fd;
        }
        char comp[NAME_MAX + 1];
        const size_t n = (size_t)(slash - p);
        int next = -1;
        if (n > NAME_MAX) {
            errno = ENAMETOOLONG;
        } else {
            memcpy(comp, p, n);
            comp[n] = '\0';
            next = n ? openat(dir, comp, O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC) : dup(dir);
        }
        const int e = errno;
        close(dir);
        errno = e;
        dir = next;
        p = slash + 1;
    }
    return -1;
}

int ft__data_open(const char *path, int flags, char *why, size_t whylen)
{
    if (!root[0]) {
        const int fd = open(path, flags | O_CLOEXEC);
        if (fd < 0)
            snprintf(why, whylen, "%s", strerror(errno));
        return fd;
    }
    char *real = realpath(path, NULL);
    if (!real) {
        snprintf(why, whylen, "%s", strerror(errno));
        return -1;
    }
    int fd = -1;
    if (!ft__data_root_holds(real)) {
        snprintf(why, whylen, "outside the data root (--data-root)");
    } else if ((fd = open_walk(real, flags)) < 0) {
        const int e = errno;
        if (e == ELOOP || e == ENOTDIR)
            snprintf(why, whylen, "a symbolic link was put in its way while it was opened "
                                  "(--data-root)");
        else
            snprintf(why, whylen, "%s", strerror(e));
    }
    free(real);
    return fd;
}
