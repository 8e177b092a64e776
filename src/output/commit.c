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
    while (!gone && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        if (!strncmp(line, "stage ", 6)) {
            struct stat st;
            snprintf(stage, sizeof stage, "%.200s", line + 6);
            gone = fstatat(od->statefd, stage, &st, AT_SYMLINK_NOFOLLOW) != 0;
        } else if (!strcmp(line, "manifest")) {
            (void)renameat(od->statefd, "manifest.new", od->statefd, "manifest"); /* ENOENT: done */
        } else if (!strncmp(line, "file ", 5) && stage[0]) {
            char from[1300];
            snprintf(from, sizeof from, "%s/%s", stage, line + 5);
            (void)renameat(od->statefd, from, od->dirfd, line + 5); /* ENOENT: already done */
        } else if (!strncmp(line, "remove ", 7)) {
            (void)unlinkat(od->dirfd, line + 7, 0);
        }
    }
    fclose(f);
}

/* Flush the renames of a commit (OUT and the state folder) before its journal goes: one
 * syncfs, or a folder at a time. 0, or the errno of a failed flush of OUT. */
static int sync_renames(ft__outdir *od)
{
    if (sync_fs(od) == 0)
        return 0;
    const int e = fsync(od->dirfd) != 0 && errno != EINVAL && errno != EROFS ? errno : 0;
    (void)fsync(od->statefd);
    return e;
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

/* Every file of folder fd (recursively): pass 0 starts their writeback (sync_file_range
 * SYNC_FILE_RANGE_WRITE: queued, not waited for), pass 1 waits for each (fdatasync) and
 * flushes the folders. The device then has every file of the case in flight at once: one
 * round trip for the folder instead of one per file (a sweep's cases are small files, and a
 * flush each cost as much wall time as computing the case). */
static void sync_tree(int fd, int pass)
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
        if (fstat(f, &st) == 0 && S_ISDIR(st.st_mode))
            sync_tree(f, pass);
        else if (S_ISREG(st.st_mode) && pass == 0)
            (void)sync_file_range(f, 0, 0, SYNC_FILE_RANGE_WRITE);
        else if (S_ISREG(st.st_mode))
            (void)fdatasync(f);
        close(f);
    }
    if (d)
        closedir(d);
    if (pass == 1)
        (void)fsync(fd);
}

/* file by file: every file's writeback is started before the first is waited for, so that a
 * batch costs a few round trips to the device, not one per file (on ext4 the inodes of files
 * created together share blocks: the first wait writes them for the others). */
static void sync_stages_by_file(ft__outdir *od, const char *const *stages, size_t n)
{
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < n; i++) {
            const int fd = openat(od->statefd, stages[i],
                                  O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (fd >= 0) {
                sync_tree(fd, pass);
                close(fd);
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
    sync_stages_by_file(od, stages, n);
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
 * files, manifest.new and journal.new. One syncfs; else file by file, then the state folder
 * (which holds the staging folder and both). */
static void sync_staged(ft__outdir *od, const char *stage)
{
    if (sync_fs(od) == 0)
        return;
    sync_stages_by_file(od, &stage, 1);
    static const char *const mine[] = {"manifest.new", "journal.new"};
    for (size_t i = 0; i < 2; i++) {
        const int fd = openat(od->statefd, mine[i], O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (fd >= 0) {
            (void)fdatasync(fd);
            close(fd);
        }
    }
    (void)fsync(od->statefd);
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

/* The commit of a set of top-level files, in this order (three device flushes):
 *   1. the files are complete in the staging folder (written without a flush each);
 *      manifest.new (the manifest with them) and journal.new are written beside it;
 *   2. flush 1: one syncfs(2) makes all of it durable (the data before its names);
 *   3. journal.new is renamed to journal and flush 2 (fsync of the state folder) makes the
 *      name durable: the commit point. Before it, a kill or a power cut leaves the old output
 *      and the next open removes the staging folder and the .new files; after it, the next
 *      open finishes the commit from the journal (roll_forward: renames whose source is gone
 *      are done already);
 *   4. manifest.new and the files are renamed into place, the old files removed;
 *   5. flush 3 (syncfs, else OUT and the state folder): the renames are durable, and only
 *      then the journal and the emptied staging folder go (their removal needs no flush: a
 *      journal whose staging folder is gone is a completed commit, and one that outlives a
 *      crash here only repeats renames already done).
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
    if (st == FT_OK) {
        (void)fsync(od->statefd);                                 /* flush 2: committed */
        journal_apply(od);
        od->committed = 1;
        if ((e = sync_renames(od)) != 0) {                        /* flush 3 */
            ft__output_seterr(err, errlen, "cannot sync '%s': %s", od->path,
                             ft__outdir_errtext(e, eb, sizeof eb));
            st = FT_ERR_IO;
        }
        (void)unlinkat(od->statefd, "journal", 0);
    } else {
        (void)unlinkat(od->statefd, "manifest.new", 0);
        (void)unlinkat(od->statefd, "journal.new", 0);
    }
    free(m);
    free(j);
    ft__outdir_remove_tree_at(od->statefd, stage);
    return st;
}

