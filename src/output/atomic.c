/* floqtrack — atomic file writes and mkdir -p (see output.h). */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "output/output.h"
#include "util/util.h"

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

/* ---- hashing while writing ------------------------------------------------------------------
 * run.json lists every file of a folder with its SHA-256 (provenance.c). A file written by
 * ft__output_write_temp through ft__output_write_all is hashed from the bytes as they are
 * written, on the writing thread, instead of being read back later (issue 12: the 1.5 MB
 * bands.csv of a 10,000-frequency run). The digest is kept under the file's final path with
 * its identity (device, inode, size, modification time); ft__output_known_hash gives it back
 * only while the file at that path is still that file, else the caller reads the file. A
 * file whose emitter wrote some bytes another way (a FILE on a dup of the descriptor: the
 * report page before h47) is told by its size differing from what was hashed, and is not kept.
 * The same pass counts the file's newlines, for the report page's "N rows" of a table (html.c:
 * it read the whole CSV back to count them, 1.5 MB for that bands.csv). */
static _Thread_local struct {
    int fd; /* the file being hashed, -1 for none */
    uint64_t size;
    uint64_t newlines;
    int last_nl; /* the last byte written was a newline */
    ft_sha256 sha;
} hashing = {-1, 0, 0, 0, {{0}, 0, {0}, 0}};

/* The number of '\n' bytes in p[0..n): eight bytes a step, each byte that equals '\n' made
 * 0x80 exactly (x = w ^ 0x0a..0a is zero there; ((x & 0x7f) + 0x7f) | x has the high bit of
 * every non-zero byte and no carry between bytes), the eight flags summed by one multiply,
 * the rest byte by byte. */
static uint64_t count_newlines(const unsigned char *p, size_t n)
{
    const uint64_t nl = UINT64_C(0x0a0a0a0a0a0a0a0a), low = UINT64_C(0x7f7f7f7f7f7f7f7f);
    uint64_t count = 0;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t w;
        memcpy(&w, p + i, sizeof w);
        const uint64_t x = w ^ nl;
        const uint64_t zero = ~(((x & low) + low) | x | low);
        count += ((zero >> 7) * UINT64_C(0x0101010101010101)) >> 56; /* the bytes' 0/1 summed */
    }
    for (; i < n; i++)
        count += p[i] == '\n';
    return count;
}

enum { KNOWN_MAX = 64 };
typedef struct known_hash {
    char *path;
    dev_t dev;
    ino_t ino;
    off_t size;
    struct timespec mtime;
    uint64_t lines; /* as a line reader counts them: a last line without '\n' is one */
    char hex[65];
} known_hash;
static known_hash known[KNOWN_MAX]; /* a ring: an entry not asked for is overwritten later */
static size_t known_next;
static pthread_mutex_t known_lock = PTHREAD_MUTEX_INITIALIZER;

static int same_file(const known_hash *k, const struct stat *st)
{
    return k->dev == st->st_dev && k->ino == st->st_ino && k->size == st->st_size &&
           k->mtime.tv_sec == st->st_mtim.tv_sec && k->mtime.tv_nsec == st->st_mtim.tv_nsec;
}

static void known_put(const char *path, const struct stat *st, const char *hex, uint64_t lines)
{
    char *copy = ft__strdup(path);
    if (!copy)
        return;
    pthread_mutex_lock(&known_lock);
    size_t at = known_next;
    for (size_t i = 0; i < KNOWN_MAX; i++) /* a rewrite of the same path replaces its entry */
        if (known[i].path && !strcmp(known[i].path, path))
            at = i;
    if (at == known_next)
        known_next = (known_next + 1) % KNOWN_MAX;
    free(known[at].path);
    known[at] = (known_hash){copy, st->st_dev, st->st_ino, st->st_size, st->st_mtim, lines, ""};
    memcpy(known[at].hex, hex, sizeof known[at].hex);
    pthread_mutex_unlock(&known_lock);
}

/* The entry of path (known_lock held), or -1. */
static int known_index(const char *path)
{
    for (int i = 0; i < KNOWN_MAX; i++)
        if (known[i].path && !strcmp(known[i].path, path))
            return i;
    return -1;
}

int ft__output_known_hash(const char *path, const struct stat *st, char out[65])
{
    pthread_mutex_lock(&known_lock);
    const int i = known_index(path);
    const int found = i >= 0 && same_file(&known[i], st);
    if (found)
        memcpy(out, known[i].hex, sizeof known[i].hex);
    if (i >= 0) {
        free(known[i].path);
        known[i].path = NULL; /* asked once: run.json is made once per folder */
    }
    pthread_mutex_unlock(&known_lock);
    return found;
}

int ft__output_known_lines(const char *path, const struct stat *st, uint64_t *lines)
{
    pthread_mutex_lock(&known_lock);
    const int i = known_index(path);
    const int found = i >= 0 && same_file(&known[i], st);
    if (found)
        *lines = known[i].lines;
    pthread_mutex_unlock(&known_lock);
    return found;
}

int ft__output_write_all(int fd, const void *data, size_t len)
{
    if (fd == hashing.fd) {
        ft__sha256_update(&hashing.sha, data, len);
        hashing.size += len; /* a failed write fails the file: the digest is then not kept */
        if (len > 0) {
            hashing.newlines += count_newlines(data, len);
            hashing.last_nl = ((const unsigned char *)data)[len - 1] == '\n';
        }
    }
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
    char hex[65] = "";
    struct stat fst;
    {
        char msg[512];
        msg[0] = '\0';
        hashing.fd = fd;
        hashing.size = 0;
        hashing.newlines = 0;
        hashing.last_nl = 0;
        ft__sha256_init(&hashing.sha);
        st = emit(fd, ctx, msg, sizeof msg);
        hashing.fd = -1;
        if (st != FT_OK)
            ft__output_seterr(err, errlen, "cannot write '%s': %s", path, msg);
        else if (fstat(fd, &fst) == 0 && fst.st_size >= 0 &&
                 (uint64_t)fst.st_size == hashing.size &&
                 lseek(fd, 0, SEEK_CUR) == fst.st_size)
            ft__sha256_hex(&hashing.sha, hex); /* every byte of the file went through the hash */
    }
    /* Batched: the caller's flush before its commit makes the file durable later. A large
     * file's writeback is started now (SYNC_FILE_RANGE_WRITE waits for nothing but a full
     * device queue), so that the device writes it while the report page and run.json are made
     * and that flush has less left to wait for (issue 12: bands.csv of a 10,000-frequency run,
     * 1.5 MB).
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
    if (hex[0]) /* the inode keeps its identity through the rename */
        known_put(path, &fst, hex,
                  hashing.newlines + (hashing.size > 0 && !hashing.last_nl ? 1 : 0));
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
