/* floqtrack — atomic file writes and mkdir -p (see output.h). */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "output/output.h"

void ft__output_seterr(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || errlen == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

/* strerror text for e, thread-safe (XSI strerror_r). */
static const char *errtext(int e, char *buf, size_t n)
{
    if (strerror_r(e, buf, n) != 0)
        snprintf(buf, n, "error %d", e);
    return buf;
}

int ft__output_write_all(int fd, const void *data, size_t len)
{
    const char *p = data;
    while (len > 0) {
        ssize_t w = write(fd, p, len);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return errno;
        }
        if (w == 0)
            return EIO;
        p += w;
        len -= (size_t)w;
    }
    return 0;
}

/* Batched durability (ft__output_set_batched_sync): no fsync per file or folder, the caller
 * flushes a whole batch at once. */
static int batched;

/* The size from which a batched file's writeback starts as soon as it is written. */
enum { EARLY_WRITEBACK_BYTES = 1 << 18 };

void ft__output_set_batched_sync(int on) { batched = on; }
int ft__output_batched_sync(void) { return batched; }

/* The umask, read once: it can only be read by setting it, which is not safe while other
 * threads create files. */
static pthread_once_t umask_once = PTHREAD_ONCE_INIT;
static mode_t umask_value;

static void read_umask(void)
{
    umask_value = umask(077);
    umask(umask_value);
}

/* Mode for a new file: 0644 & ~umask, always. The mode of an existing file at path is never
 * copied (stat(2) would follow a link there: a link bands.csv -> a setuid file would make the
 * new bands.csv setuid). */
static mode_t new_file_mode(void)
{
    pthread_once(&umask_once, read_umask);
    return 0644 & ~umask_value;
}

ft_status ft__output_make_temp(const char *path, char **tmp_path, int *fd, char *err,
                              size_t errlen)
{
    char eb[128];
    if (!path || path[0] == '\0' || !tmp_path || !fd) {
        ft__output_seterr(err, errlen, "ft__output_make_temp: invalid argument");
        return FT_ERR_INVALID;
    }
    *tmp_path = NULL;
    *fd = -1;
    size_t n = strlen(path);
    char *tmp = malloc(n + 8);
    if (!tmp) {
        ft__output_seterr(err, errlen, "%s: out of memory", path);
        return FT_ERR_NOMEM;
    }
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".XXXXXX", 8);
    mode_t mode = new_file_mode();
    int f = mkstemp(tmp);
    if (f < 0) {
        int e = errno;
        ft__output_seterr(err, errlen, "cannot create a temporary file for '%s': %s", path,
                         errtext(e, eb, sizeof eb));
        free(tmp);
        return FT_ERR_IO;
    }
    if (fchmod(f, mode) != 0) {
        int e = errno;
        ft__output_seterr(err, errlen, "cannot set the mode of '%s': %s", tmp,
                         errtext(e, eb, sizeof eb));
        close(f);
        unlink(tmp);
        free(tmp);
        return FT_ERR_IO;
    }
    *tmp_path = tmp;
    *fd = f;
    return FT_OK;
}

ft_status ft__output_write_temp(const char *path, ft__output_emit_fn emit, const void *ctx,
                               char **tmp_path, char *err, size_t errlen)
{
    char eb[128];
    if (tmp_path)
        *tmp_path = NULL;
    if (!path || path[0] == '\0' || !emit || !tmp_path) {
        ft__output_seterr(err, errlen, "ft__output_write_temp: invalid argument");
        return FT_ERR_INVALID;
    }
    char *tmp;
    int fd;
    ft_status st = ft__output_make_temp(path, &tmp, &fd, err, errlen);
    if (st != FT_OK)
        return st;
    {
        char msg[512];
        msg[0] = '\0';
        st = emit(fd, ctx, msg, sizeof msg);
        if (st != FT_OK)
            ft__output_seterr(err, errlen, "cannot write '%s': %s", path, msg);
    }
    /* Batched: the caller's one syncfs makes the file durable later. A large file's writeback
     * is started now (SYNC_FILE_RANGE_WRITE waits for nothing but a full device queue), so that
     * the device writes it while the report page, the hashes and run.json are made and that
     * syncfs has less left to wait for (issue 12: bands.csv of a 10,000-frequency run, 1.5 MB).
     * Best effort: a refusal (another system, a file system without it) changes nothing. */
    if (st == FT_OK && batched && lseek(fd, 0, SEEK_CUR) >= EARLY_WRITEBACK_BYTES)
        ft__output_start_writeback(fd);
    if (st == FT_OK && !batched && fsync(fd) != 0) {
        int e = errno;
        ft__output_seterr(err, errlen, "cannot write '%s' (fsync): %s", path,
                         errtext(e, eb, sizeof eb));
        st = FT_ERR_IO;
    }
    /* close(2) can report a deferred write error (e.g. on NFS); EINTR leaves the descriptor
     * state unspecified, so it is not retried, but it is not counted as a failure either. */
    if (close(fd) != 0 && errno != EINTR && st == FT_OK) {
        int e = errno;
        ft__output_seterr(err, errlen, "cannot write '%s' (close): %s", path,
                         errtext(e, eb, sizeof eb));
        st = FT_ERR_IO;
    }
    if (st != FT_OK) {
        unlink(tmp);
        free(tmp);
        return st;
    }
    *tmp_path = tmp;
    return FT_OK;
}

/* fsync the folder holding path so that a rename into it is durable. Best effort: some file
 * systems refuse fsync on folders, and the rename itself has already succeeded. */
static void sync_parent_dir(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir;
    if (!slash) {
        dir = malloc(2);
        if (dir)
            memcpy(dir, ".", 2);
    } else {
        size_t n = slash == path ? 1 : (size_t)(slash - path);
        dir = malloc(n + 1);
        if (dir) {
            memcpy(dir, path, n);
            dir[n] = '\0';
        }
    }
    if (!dir)
        return;
    int fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        (void)fsync(fd);
        (void)close(fd);
    }
    free(dir);
}

int ft__output_no_space(const char *dir)
{
    char *probe = dir ? malloc(strlen(dir) + 32) : NULL;
    if (!probe)
        return 0;
    sprintf(probe, "%s/.floqtrack-probe.XXXXXX", dir);
    const int fd = mkstemp(probe);
    int full = 0;
    if (fd < 0) {
        full = errno == ENOSPC || errno == EDQUOT;
    } else {
        static const char zeros[4096];
        for (int i = 0; i < 16 && !full; i++) {
            const int e = ft__output_write_all(fd, zeros, sizeof zeros);
            full = e == ENOSPC || e == EDQUOT;
        }
        /* tmpfs and others reserve blocks at close or fsync only */
        if (!full && fsync(fd) != 0)
            full = errno == ENOSPC || errno == EDQUOT;
        close(fd);
        unlink(probe);
    }
    free(probe);
    return full;
}

ft_status ft__output_rename_into_place(const char *tmp_path, const char *path, char *err,
                                      size_t errlen)
{
    char eb[128];
    if (!tmp_path || !path) {
        ft__output_seterr(err, errlen, "ft__output_rename_into_place: invalid argument");
        return FT_ERR_INVALID;
    }
    if (rename(tmp_path, path) != 0) {
        int e = errno;
        ft__output_seterr(err, errlen, "cannot rename '%s' to '%s': %s", tmp_path, path,
                         errtext(e, eb, sizeof eb));
        unlink(tmp_path);
        return FT_ERR_IO;
    }
    if (!batched)
        sync_parent_dir(path);
    return FT_OK;
}

ft_status ft__output_emit_text(int fd, const void *ctx, char *err, size_t errlen)
{
    const ft__output_text *t = ctx;
    int e = ft__output_write_all(fd, t->text, t->len);
    if (e != 0) {
        char eb[128];
        ft__output_seterr(err, errlen, "write failed: %s", errtext(e, eb, sizeof eb));
        return FT_ERR_IO;
    }
    return FT_OK;
}

ft_status ft__output_write_text_atomic(const char *path, const char *text, size_t len, char *err,
                                      size_t errlen)
{
    if (!path || path[0] == '\0' || (!text && len > 0)) {
        ft__output_seterr(err, errlen, "ft__output_write_text_atomic: invalid argument");
        return FT_ERR_INVALID;
    }
    ft__output_text ctx = {text ? text : "", len};
    char *tmp = NULL;
    ft_status st = ft__output_write_temp(path, ft__output_emit_text, &ctx, &tmp, err, errlen);
    if (st != FT_OK)
        return st;
    st = ft__output_rename_into_place(tmp, path, err, errlen);
    free(tmp);
    return st;
}

/* Create one folder; an existing folder is fine. */
static ft_status mkdir_one(const char *path, const char *full, char *err, size_t errlen)
{
    char eb[128];
    if (mkdir(path, 0777) == 0)
        return FT_OK;
    int e = errno;
    struct stat st;
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode))
            return FT_OK;
        ft__output_seterr(err, errlen, "cannot create folder '%s': '%s' exists and is not a folder",
                         full, path);
        return FT_ERR_IO;
    }
    ft__output_seterr(err, errlen, "cannot create folder '%s': %s: %s", full, path,
                     errtext(e, eb, sizeof eb));
    return FT_ERR_IO;
}

ft_status ft__output_mkdirs(const char *dir, char *err, size_t errlen)
{
    if (!dir || dir[0] == '\0') {
        ft__output_seterr(err, errlen, "ft__output_mkdirs: empty folder name");
        return FT_ERR_INVALID;
    }
    size_t n = strlen(dir);
    char *p = malloc(n + 1);
    if (!p) {
        ft__output_seterr(err, errlen, "%s: out of memory", dir);
        return FT_ERR_NOMEM;
    }
    memcpy(p, dir, n + 1);
    while (n > 1 && p[n - 1] == '/')
        p[--n] = '\0';
    ft_status st = FT_OK;
    for (size_t i = 1; i < n && st == FT_OK; ++i) {
        if (p[i] != '/' || p[i - 1] == '/')
            continue;
        p[i] = '\0';
        st = mkdir_one(p, dir, err, errlen);
        p[i] = '/';
    }
    if (st == FT_OK)
        st = mkdir_one(p, dir, err, errlen);
    free(p);
    return st;
}
