/* floqtrack — durability and commits of an output folder (see outdir.c for its layout and
 * output.h): the flushes of staged case folders, the commit of a set of top-level files under
 * a journal, and the roll-forward of a commit a kill interrupted. */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "output/outdir_impl.h"
#include "util/parallel.h"
#include "util/util.h"

/* Start the writeback of fd's file, waiting for nothing but a full device queue (atomic.c:
 * a large batched file). Best effort: a system or file system without it changes nothing. */
void ft__output_start_writeback(int fd)
{
#ifdef SYNC_FILE_RANGE_WRITE
    (void)sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
#else
    (void)fd;
#endif
}

/* Make everything written on the output folder's file system so far durable: one syncfs(2),
 * one device flush (it also writes other programs' dirty files: early, not wrongly). 0 on
 * success; -1 where it is missing or failed, and the caller flushes what it wrote itself. */
static int sync_fs(const ft__outdir *od)
{
#if defined(__linux__)
    return syncfs(od->statefd);
#else
    (void)od;
    errno = ENOSYS;
    return -1;
#endif
}

/* ---- system calls at once ------------------------------------------------------------------
 * The flushes, renames and removals of a commit are independent of each other within each of
 * its steps, and each waits for the device, not the CPU: on this project's virtual machine
 * (ext4 without a journal, mounted with discard) an fdatasync costs one device flush, ~4 ms,
 * and so does every rename over an old file or removal (freeing the old file's blocks waits
 * for their discard). Issued from one thread each they overlap: measured (issue 12, load 10),
 * 7 fdatasyncs 6-7 ms at once against 25-28 ms one after the other, 5 renames over old files
 * 2.3-6.5 ms against 12-20 ms. The steps stay in order (each waits for all its calls). */

enum { IO_DATASYNC, IO_FSYNC, IO_RENAME, IO_UNLINK };
enum { IO_NAME = 1300, IO_MAX_THREADS = 32 };

typedef struct io_op {
    int kind;
    int fd;    /* the file or folder flushed; the folder of from                             */
    int to_fd; /* IO_RENAME: the folder of to; IO_UNLINK: unlinkat's flags                   */
    int err;   /* out: 0 or the errno                                                         */
    int owned; /* close fd after the step                                                     */
    char from[IO_NAME], to[IO_NAME];
} io_op;

typedef struct io_step {
    io_op *op;
    size_t n, cap;
} io_step;

static void io_do(io_op *o)
{
    int r = 0;
    switch (o->kind) {
    case IO_DATASYNC:
        r = fdatasync(o->fd);
        break;
    case IO_FSYNC:
        r = fsync(o->fd);
        break;
    case IO_RENAME:
        r = renameat(o->fd, o->from, o->to_fd, o->to);
        break;
    default:
        r = unlinkat(o->fd, o->from, o->to_fd);
        break;
    }
    o->err = r != 0 ? errno : 0;
}

/* One call of a step (ft__parallel_for's body). */
static int io_point(void *ctx, size_t i, int worker)
{
    (void)worker;
    io_do(&((io_step *)ctx)->op[i]);
    return 0;
}

/* Add a call to the step; when out of memory it is made at once (the step's calls have no
 * order among them). Returns its index, or (size_t)-1 when it was made at once. */
static size_t io_add(io_step *s, int kind, int fd, int to_fd, const char *from, const char *to,
                     int owned)
{
    io_op one;
    if (s->n == s->cap) {
        io_op *g = ft__reserve_one(s->op, s->n, &s->cap, sizeof *g, 16);
        if (g)
            s->op = g;
    }
    io_op *o = s->n < s->cap ? &s->op[s->n] : &one;
    o->kind = kind;
    o->fd = fd;
    o->to_fd = to_fd;
    o->err = 0;
    o->owned = owned;
    snprintf(o->from, sizeof o->from, "%s", from ? from : "");
    snprintf(o->to, sizeof o->to, "%s", to ? to : "");
    if (o == &one) {
        io_do(o);
        if (owned)
            close(fd);
        return (size_t)-1;
    }
    return s->n++;
}

/* Make every call of the step, at most IO_MAX_THREADS at a time, and wait for all: the calls
 * handed out one at a time (ft__parallel_for) to this thread and to a thread for each other
 * call, so that a call whose thread starts late (0.3-4 ms for a new thread to get a core at
 * load 2, h47) is made by one that runs, and the step does not wait for a thread that found
 * no call left. The descriptors the step owns are closed. The calls' errors stay in
 * op[].err until io_free. */
static void io_run(io_step *s)
{
    ft__parallel par = {.n = s->n, .n_threads = IO_MAX_THREADS, .body = io_point, .ctx = s};
    (void)ft__parallel_for(&par);
    for (size_t i = 0; i < s->n; i++)
        if (s->op[i].owned) {
            close(s->op[i].fd);
            s->op[i].owned = 0;
        }
}

static void io_free(io_step *s)
{
    free(s->op);
    s->op = NULL;
    s->n = s->cap = 0;
}

/* The renames and removals the journal lists (the commit point has passed: see
 * ft__outdir_commit_top). A journal whose staging folder is gone belongs to a commit that
 * was completed (the folder is removed last): nothing to do. */
static void journal_apply(ft__outdir *od)
{
    FILE *f = ft__outdir_state_open_read(od, "journal");
    if (!f)
        return;
    char line[1200], stage[256] = "";
    int gone = 0;
    io_step step = {NULL, 0, 0};
    /* ENOENT of a rename: it was done already (a roll-forward repeats the whole list) */
    while (!gone && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        if (!strncmp(line, "stage ", 6)) {
            struct stat st;
            snprintf(stage, sizeof stage, "%.200s", line + 6);
            gone = fstatat(od->statefd, stage, &st, AT_SYMLINK_NOFOLLOW) != 0;
        } else if (!strcmp(line, "manifest")) {
            (void)io_add(&step, IO_RENAME, od->statefd, od->statefd, "manifest.new", "manifest", 0);
        } else if (!strncmp(line, "file ", 5) && stage[0]) {
            char from[IO_NAME];
            snprintf(from, sizeof from, "%s/%s", stage, line + 5);
            (void)io_add(&step, IO_RENAME, od->statefd, od->dirfd, from, line + 5, 0);
        } else if (!strncmp(line, "remove ", 7)) {
            (void)io_add(&step, IO_UNLINK, od->dirfd, 0, line + 7, NULL, 0);
        }
    }
    fclose(f);
    io_run(&step);
    io_free(&step);
}

/* Flush the renames of a commit (OUT and the state folder) before its journal goes: an fsync
 * of each folder (not syncfs: that would also wait for every other program's dirty data on
 * the file system, 30-70 ms on a busy machine; issue 12). 0, or the errno of a failed flush
 * of OUT (EINVAL, EROFS: a file system that cannot flush folders, nothing to wait for). */
static int sync_renames(ft__outdir *od)
{
    io_step step = {NULL, 0, 0};
    const size_t out = io_add(&step, IO_FSYNC, od->dirfd, 0, NULL, NULL, 0);
    (void)io_add(&step, IO_FSYNC, od->statefd, 0, NULL, NULL, 0);
    io_run(&step);
    const int e = out != (size_t)-1 ? step.op[out].err : 0;
    io_free(&step);
    return e != EINVAL && e != EROFS ? e : 0;
}

/* Finish a top-level commit a kill interrupted: the journal names the staging folder whose
 * files still have to be renamed into OUT, and old files to remove. */
void ft__outdir_roll_forward(ft__outdir *od)
{
    if (faccessat(od->statefd, "journal", F_OK, AT_SYMLINK_NOFOLLOW) != 0)
        return;
    journal_apply(od);
    (void)sync_renames(od);
    (void)unlinkat(od->statefd, "journal", 0);
}

/* Add to step an fdatasync of every file of folder fd (recursively) and an fsync of every
 * folder in it (not of fd itself: the caller's). */
static void sync_tree(io_step *step, int fd)
{
    DIR *d = ft__outdir_dir_stream(fd);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        const int f = openat(fd, e->d_name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        struct stat st;
        if (f < 0)
            continue;
        if (fstat(f, &st) != 0) {
            close(f);
            continue;
        }
        if (S_ISDIR(st.st_mode))
            sync_tree(step, f);
        if (S_ISDIR(st.st_mode) || S_ISREG(st.st_mode))
            (void)io_add(step, S_ISDIR(st.st_mode) ? IO_FSYNC : IO_DATASYNC, f, 0, NULL, NULL, 1);
        else
            close(f);
    }
    if (d)
        closedir(d);
}

/* Add the flushes of the staging folders to step: each file's data, each folder's names (all
 * at once, see io_run: a device flush each, overlapped). */
static void sync_stages_by_file(ft__outdir *od, io_step *step, const char *const *stages,
                                size_t n)
{
    for (size_t i = 0; i < n; i++) {
        const int fd = openat(od->statefd, stages[i],
                              O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (fd >= 0) {
            sync_tree(step, fd);
            (void)io_add(step, IO_FSYNC, fd, 0, NULL, NULL, 1);
        }
    }
}

int ft__outdir_sync_batch(ft__outdir *od, const char *const *stages, size_t n)
{
    /* the files of staged folders, flushed together just before they are committed: a crash
     * then leaves each complete folder or none. Several folders: syncfs(2), one call that
     * writes the file system's dirty data and metadata in merged requests and flushes the
     * device once. It also writes other programs' dirty files (early, not wrongly), which is
     * why one folder alone is flushed file by file. Measured (issue 12, 1,000-case sweep of
     * 7 ms cases, batches of about 30 folders): the main thread's CPU 0.78 s file by file,
     * 0.22 s with syncfs; an fdatasync is a device flush each, about 45 us of CPU on a
     * virtual machine, and there are 7 files and folders to a case. */
    if (n > 1 && sync_fs(od) == 0)
        return 1;
    io_step step = {NULL, 0, 0};
    sync_stages_by_file(od, &step, stages, n);
    io_run(&step);
    io_free(&step);
    return 0;
}

void ft__outdir_sync(ft__outdir *od, const char *stage) { ft__outdir_sync_batch(od, &stage, 1); }

/* Append the journal line "word name" to *j (len bytes of cap, grown as needed); nonzero when
 * out of memory (*j unchanged). */
static int journal_line(char **j, size_t *len, size_t *cap, const char *word, const char *name)
{
    const size_t need = strlen(word) + strlen(name) + 4;
    if (*len + need >= *cap) {
        char *p = realloc(*j, 2 * *cap + need);
        if (!p)
            return -1;
        *j = p;
        *cap = 2 * *cap + need;
    }
    *len += (size_t)snprintf(*j + *len, *cap - *len, "%s %s\n", word, name);
    return 0;
}

/* Flush the data of a top-level commit before its journal is named: the staging folder's
 * files and the folder, manifest.new and journal.new, and the state folder (which holds the
 * staging folder and both), all at once (io_run). File by file, not syncfs(2): a commit then
 * waits for its own few files only, not for whatever other programs left dirty on the file
 * system (issue 12: syncfs took 30-70 ms of a single 10,000-frequency run at load 10). */
static void sync_staged(ft__outdir *od, const char *stage)
{
    static const char *const mine[] = {"manifest.new", "journal.new"};
    io_step step = {NULL, 0, 0};
    sync_stages_by_file(od, &step, &stage, 1);
    for (size_t i = 0; i < 2; i++) {
        const int fd = openat(od->statefd, mine[i], O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (fd >= 0)
            (void)io_add(&step, IO_DATASYNC, fd, 0, NULL, NULL, 1);
    }
    (void)io_add(&step, IO_FSYNC, od->statefd, 0, NULL, NULL, 0);
    io_run(&step);
    io_free(&step);
}

/* The journal of a top-level commit (malloc'd, its length in *len): the staging folder, the
 * new manifest, each file that goes in, each old one that goes; the manifest (in memory)
 * updated to match. NULL when out of memory. */
static char *journal_text(ft__outdir *od, DIR *d, const char *stage, const char *hash,
                          const char *const *remove, size_t n_remove, size_t *len)
{
    size_t cap = 256;
    char *j = malloc(cap);
    if (!j)
        return NULL;
    *len = (size_t)snprintf(j, cap, "stage %s\nmanifest\n", stage);
    struct dirent *e;
    int bad = 0;
    while (!bad && (e = readdir(d)) != NULL)
        if (e->d_name[0] != '.')
            bad = journal_line(&j, len, &cap, "file", e->d_name) != 0
                  || ft__outdir_manifest_set(od, e->d_name, hash) != 0;
    for (size_t i = 0; !bad && i < n_remove; i++) {
        bad = journal_line(&j, len, &cap, "remove", remove[i]) != 0;
        ft__outdir_manifest_drop(od, remove[i]);
    }
    if (bad) {
        free(j);
        return NULL;
    }
    return j;
}

/* The commit of a set of top-level files, in this order (three flushes, each of this commit's
 * own files and folders only, never syncfs: see sync_staged):
 *   1. the files are complete in the staging folder (written without a flush each);
 *      manifest.new (the manifest with them) and journal.new are written beside it;
 *   2. flush 1: fdatasync of each of them (data and size), then fsync of the staging folder
 *      (the files' names) and of the state folder (the staging folder's name and the .new
 *      files'): what the journal will name is durable before the journal can be;
 *   3. journal.new is renamed to journal and flush 2 (fsync of the state folder) makes the
 *      name durable: the commit point. Before it, a kill or a power cut leaves the old output
 *      and the next open removes the staging folder and the .new files; after it, the next
 *      open finishes the commit from the journal (roll_forward: renames whose source is gone
 *      are done already);
 *   4. manifest.new and the files are renamed into place, the old files removed;
 *   5. flush 3 (fsync of OUT and of the state folder): the renames are durable, and only
 *      then the journal and the emptied staging folder go (their removal needs no flush: a
 *      journal whose staging folder is gone is a completed commit, and one that outlives a
 *      crash here only repeats renames already done).
 * A kill -9 needs none of the flushes (the page cache survives it, and each rename is atomic);
 * they are for a power cut, in which each file renamed into OUT is the old file or the new one
 * whole, because its data was durable (flush 1) before its rename could be.
 * Flush 2 cannot join flush 1: the journal must not be durable before the files it renames
 * (a file system may write one file's name before another file's data), nor may a rename
 * into OUT be durable before the journal is (a mix no journal could finish). */
ft_status ft__outdir_commit_top(ft__outdir *od, const char *stage, const char *hash,
                               const char *const *remove, size_t n_remove, char *err,
                               size_t errlen)
{
    char eb[128];
    int sfd = openat(od->statefd, stage, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    DIR *d = sfd >= 0 ? fdopendir(sfd) : NULL;
    if (!d) {
        if (sfd >= 0)
            close(sfd);
        ft__output_seterr(err, errlen, "cannot read the staging folder of '%s'", od->path);
        return FT_ERR_IO;
    }
    size_t len = 0, mlen = 0;
    char *j = journal_text(od, d, stage, hash, remove, n_remove, &len);
    closedir(d);
    char *m = j ? ft__outdir_manifest_text(od, &mlen) : NULL;
    ft_status st = FT_OK;
    int e = 0;
    if (!m) {
        ft__output_seterr(err, errlen, "out of memory");
        st = FT_ERR_NOMEM;
    } else if ((e = ft__outdir_state_put(od, "manifest.new", m, mlen)) != 0
               || (e = ft__outdir_state_put(od, "journal.new", j, len)) != 0) {
        ft__output_seterr(err, errlen, "cannot write '%s/" STATE "/journal': %s", od->path,
                         ft__outdir_errtext(e, eb, sizeof eb));
        st = FT_ERR_IO;
    }
    if (st == FT_OK) {
        sync_staged(od, stage);                                   /* flush 1 */
        if (renameat(od->statefd, "journal.new", od->statefd, "journal") != 0) {
            ft__output_seterr(err, errlen, "cannot write '%s/" STATE "/journal': %s", od->path,
                             ft__outdir_errtext(errno, eb, sizeof eb));
            st = FT_ERR_IO;
        }
    }
    const int committed = st == FT_OK;
    if (committed) {
        (void)fsync(od->statefd);                                 /* flush 2: committed */
        journal_apply(od);
        od->committed = 1;
        if ((e = sync_renames(od)) != 0) {                        /* flush 3 */
            ft__output_seterr(err, errlen, "cannot sync '%s': %s", od->path,
                             ft__outdir_errtext(e, eb, sizeof eb));
            st = FT_ERR_IO;
        }
    }
    /* the journal (committed) or the .new files (not) and the staging folder, emptied by the
     * renames, go at once: in either order a crash leaves a finished commit (a journal whose
     * staging folder is gone changes nothing; a staging folder without a journal is an
     * orphan the next run removes) */
    io_step step = {NULL, 0, 0};
    if (committed) {
        (void)io_add(&step, IO_UNLINK, od->statefd, 0, "journal", NULL, 0);
        (void)io_add(&step, IO_UNLINK, od->statefd, AT_REMOVEDIR, stage, NULL, 0);
    } else {
        (void)io_add(&step, IO_UNLINK, od->statefd, 0, "manifest.new", NULL, 0);
        (void)io_add(&step, IO_UNLINK, od->statefd, 0, "journal.new", NULL, 0);
    }
    io_run(&step);
    io_free(&step);
    free(m);
    free(j);
    ft__outdir_remove_tree_at(od->statefd, stage); /* what is left of it (ENOENT: nothing) */
    return st;
}

