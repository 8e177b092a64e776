/* floqtrack — output folders (see output.h, "output folders"): a lock, a manifest of what
 * floqtrack wrote there, private staging folders, commits of whole case folders and of
 * top-level file sets, and the clean-up of what an interrupted run left.
 *
 * Layout of an output folder OUT:
 *   OUT/.floqtrack/lock       flock(2)ed by the one run that writes OUT (holds its pid)
 *   OUT/.floqtrack/manifest   the top-level files floqtrack wrote, each with the hash of the
 *                             study it was written for (rewritten atomically on each commit)
 *   OUT/.floqtrack/journal    a top-level commit in progress (rolled forward on the next open)
 *   OUT/.floqtrack/manifest.new, journal.new  a top-level commit before its commit
 *                             point (removed on the next open)
 *   OUT/.floqtrack/tmp-*      staging folders: everything is written there first
 *   OUT/<case>/.floqtrack-case  the record of a case folder (written with it, renamed with it)
 *
 * A case folder appears by rename(2) of its complete staging folder (or renameat2's
 * RENAME_EXCHANGE over the old one), so it is always complete; the top-level files of one
 * commit (a single case's tables and plots, a sweep's summary) are renamed one by one under a
 * journal, so that a kill in the middle is completed by the next run (the flushes, the
 * journal and the commit order: commit.c). Nothing outside .floqtrack is ever removed unless
 * the manifest or a case record lists it.
 */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <unistd.h>

#include "output/outdir_impl.h"
#include "util/util.h"

/* _GNU_SOURCE (above) gives the GNU strerror_r, which returns the text (in buf or static);
 * read as the XSI one it printed "error 2" for every error (tests/cli/faults.sh) */
const char *ft__outdir_errtext(int e, char *buf, size_t n)
{
    const char *m = strerror_r(e, buf, n);
    return m ? m : "unknown error";
}

/* A directory stream on a copy of fd, from the start (a dup shares the read position with fd
 * and every earlier stream on it). */
DIR *ft__outdir_dir_stream(int fd)
{
    const int d = dup(fd);
    DIR *s = d >= 0 ? fdopendir(d) : NULL;
    if (!s && d >= 0)
        close(d);
    if (s)
        rewinddir(s);
    return s;
}

/* ---- removal of what is ours ------------------------------------------------------------- */

/* Remove the folder name (in dirfd) and everything in it; never follows a link (a link is
 * removed as a name). Only used on staging folders and old case folders whose content is
 * floqtrack's. */
void ft__outdir_remove_tree_at(int dirfd, const char *name)
{
    int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        (void)unlinkat(dirfd, name, 0);
        return;
    }
    DIR *d = fdopendir(fd);
    if (!d) {
        close(fd);
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        struct stat st;
        if (fstatat(fd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(st.st_mode))
            ft__outdir_remove_tree_at(fd, e->d_name);
        else
            (void)unlinkat(fd, e->d_name, 0);
    }
    closedir(d);
    (void)unlinkat(dirfd, name, AT_REMOVEDIR);
}

void ft__outdir_remove_stage(ft__outdir *od, const char *stage)
{
    if (od && stage)
        ft__outdir_remove_tree_at(od->statefd, stage);
}

/* ---- the manifest ------------------------------------------------------------------------ */

static manifest_entry *manifest_find(const ft__outdir *od, const char *name)
{
    for (size_t i = 0; i < od->n; i++)
        if (!strcmp(od->m[i].name, name))
            return &od->m[i];
    return NULL;
}

int ft__outdir_manifest_set(ft__outdir *od, const char *name, const char *hash)
{
    manifest_entry *e = manifest_find(od, name);
    if (!e) {
        manifest_entry *m = ft__reserve_one(od->m, od->n, &od->cap, sizeof *m, 16);
        if (!m)
            return -1;
        od->m = m;
        e = &od->m[od->n];
        if (!(e->name = ft__strdup(name)))
            return -1;
        od->n++;
    }
    snprintf(e->hash, sizeof e->hash, "%s", hash);
    return 0;
}

void ft__outdir_manifest_drop(ft__outdir *od, const char *name)
{
    manifest_entry *e = manifest_find(od, name);
    if (!e)
        return;
    free(e->name);
    *e = od->m[--od->n];
}

/* The state file name of od's state folder opened for reading, or NULL (missing, a link). */
FILE *ft__outdir_state_open_read(const ft__outdir *od, const char *name)
{
    const int fd = openat(od->statefd, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    FILE *f = fd >= 0 ? fdopen(fd, "r") : NULL;
    if (!f && fd >= 0)
        close(fd);
    return f;
}

static void manifest_read(ft__outdir *od)
{
    FILE *f = ft__outdir_state_open_read(od, "manifest");
    if (!f)
        return;
    char line[1200];
    while (fgets(line, sizeof line, f)) {
        char name[1024], hash[64];
        if (sscanf(line, "file %1023s %63s", name, hash) == 2 && strlen(hash) <= FT_OUTDIR_HASH_LEN)
            (void)ft__outdir_manifest_set(od, name, hash);
    }
    fclose(f);
}

/* Write the small text file name in the state folder (created or truncated; no flush). */
int ft__outdir_state_put(ft__outdir *od, const char *name, const char *text, size_t len)
{
    int fd = openat(od->statefd, name, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC,
                    0644);
    int e = fd < 0 ? errno : ft__output_write_all(fd, text, len);
    if (fd >= 0 && close(fd) != 0 && e == 0 && errno != EINTR)
        e = errno;
    return e;
}

/* Write a small text file in the state folder atomically (temporary, fsync, rename). */
static ft_status state_write(ft__outdir *od, const char *name, const char *text, size_t len,
                             char *err, size_t errlen)
{
    char tmp[64], eb[128];
    snprintf(tmp, sizeof tmp, "%s.new", name);
    int e = ft__outdir_state_put(od, tmp, text, len);
    if (e == 0) {
        const int fd = openat(od->statefd, tmp, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
        if (fd < 0 || fsync(fd) != 0)
            e = errno;
        if (fd >= 0)
            close(fd);
    }
    if (e == 0 && renameat(od->statefd, tmp, od->statefd, name) != 0)
        e = errno;
    if (e != 0) {
        (void)unlinkat(od->statefd, tmp, 0);
        ft__output_seterr(err, errlen, "cannot write '%s/" STATE "/%s': %s", od->path, name,
                         ft__outdir_errtext(e, eb, sizeof eb));
        return FT_ERR_IO;
    }
    (void)fsync(od->statefd);
    return FT_OK;
}

/* The manifest's text (malloc'd, its length in *len), or NULL when out of memory. */
char *ft__outdir_manifest_text(const ft__outdir *od, size_t *len)
{
    size_t cap = 64;
    for (size_t i = 0; i < od->n; i++)
        cap += strlen(od->m[i].name) + FT_OUTDIR_HASH_LEN + 8;
    char *text = malloc(cap);
    if (!text)
        return NULL;
    *len = (size_t)snprintf(text, cap, "floqtrack-output 1\n");
    for (size_t i = 0; i < od->n; i++)
        *len += (size_t)snprintf(text + *len, cap - *len, "file %s %s\n", od->m[i].name,
                                 od->m[i].hash);
    return text;
}

static ft_status manifest_write(ft__outdir *od, char *err, size_t errlen)
{
    size_t len = 0;
    char *text = ft__outdir_manifest_text(od, &len);
    if (!text) {
        ft__output_seterr(err, errlen, "out of memory");
        return FT_ERR_NOMEM;
    }
    const ft_status st = state_write(od, "manifest", text, len, err, errlen);
    free(text);
    return st;
}

/* ---- case records ------------------------------------------------------------------------ */

int ft__outdir_parse_record(char *text, size_t len, ft__outdir_record_fn fn, void *user)
{
    /* line by line, as getline(3) would give them: the newline cut off, an empty last piece
     * after the final newline no line */
    int rc = -1, first = 1;
    char *p = text, *end = text + len;
    while (p < end) {
        char *nl = memchr(p, '\n', (size_t)(end - p));
        char *line = p;
        if (nl)
            *nl = '\0';
        p = nl ? nl + 1 : end;
        if (first) {
            first = 0;
            if (strcmp(line, "floqtrack-case 1") != 0)
                break;
            rc = 0;
            continue;
        }
        if (fn && fn(line, user) != 0) {
            rc = -1;
            break;
        }
    }
    return rc;
}

int ft__outdir_read_record(int dirfd, const char *dir, ft__outdir_record_fn fn, void *user)
{
    int dfd = openat(dirfd, dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (dfd < 0)
        return -1;
    int fd = openat(dfd, FT_OUTDIR_RECORD, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    close(dfd);
    if (fd < 0)
        return -1;
    /* read whole (a record is about 1 kB; it can grow while read: read until the end) and
     * parsed in memory: cases.csv reads one a case */
    size_t len = 0, cap = 4096;
    char *text = malloc(cap + 1);
    ssize_t got = 0;
    while (text && (got = read(fd, text + len, cap - len)) > 0) {
        len += (size_t)got;
        if (len == cap) {
            char *t = realloc(text, 2 * cap + 1);
            if (!t) {
                free(text);
                text = NULL;
                break;
            }
            text = t;
            cap *= 2;
        }
    }
    close(fd);
    const int rc = text && got >= 0 ? ft__outdir_parse_record(text, len, fn, user) : -1;
    free(text);
    return rc;
}

/* The entries of an existing case folder that its record does not list. */
typedef struct listing {
    size_t n, cap;
    char **names;
    char hash[FT_OUTDIR_HASH_LEN + 1];
} listing;

static int listing_line(const char *line, void *user)
{
    listing *l = user;
    if (!strncmp(line, "hash ", 5)) {
        snprintf(l->hash, sizeof l->hash, "%s", line + 5);
        return 0;
    }
    if (strncmp(line, "file ", 5) != 0)
        return 0;
    if (l->n == l->cap) {
        const size_t cap = l->cap ? 2 * l->cap : 16;
        char **p = realloc(l->names, cap * sizeof *p);
        if (!p)
            return -1;
        l->names = p;
        l->cap = cap;
    }
    return (l->names[l->n] = ft__strdup(line + 5)) ? (l->n++, 0) : -1;
}

static void listing_free(listing *l)
{
    for (size_t i = 0; i < l->n; i++)
        free(l->names[i]);
    free(l->names);
}

static int listed(const listing *l, const char *rel)
{
    for (size_t i = 0; i < l->n; i++)
        if (!strcmp(l->names[i], rel))
            return 1;
    return 0;
}

/* Walk folder fd (path prefix rel): call found(rel/name) for each entry the listing does not
 * hold (folders that hold listed files are walked into). Returns the number found. */
static size_t foreign_in(int fd, const char *rel, const listing *l,
                         void (*found)(const char *path, void *u), void *u)
{
    DIR *d = ft__outdir_dir_stream(fd);
    if (!d)
        return 0;
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..") ||
            (!rel[0] && !strcmp(e->d_name, FT_OUTDIR_RECORD)))
            continue;
        char path[1024];
        snprintf(path, sizeof path, "%s%s%s", rel, rel[0] ? "/" : "", e->d_name);
        struct stat st;
        if (fstatat(fd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(st.st_mode)) {
            int sub = openat(fd, e->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (sub >= 0) {
                n += foreign_in(sub, path, l, found, u);
                close(sub);
            }
        } else if (!S_ISREG(st.st_mode) || !listed(l, path)) {
            found(path, u);
            n++;
        }
    }
    closedir(d);
    return n;
}

/* Remove the listed files of a case folder (and the record), then the folders left empty. */
static void remove_case_files(int dirfd, const char *dir, const listing *l)
{
    int fd = openat(dirfd, dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0)
        return;
    for (size_t i = 0; i < l->n; i++)
        (void)unlinkat(fd, l->names[i], 0);
    for (size_t i = l->n; i-- > 0;) { /* sub-folders (optimum/) once empty */
        char sub[1024];
        snprintf(sub, sizeof sub, "%s", l->names[i]);
        char *slash = strrchr(sub, '/');
        if (slash) {
            *slash = '\0';
            (void)unlinkat(fd, sub, AT_REMOVEDIR);
        }
    }
    (void)unlinkat(fd, FT_OUTDIR_RECORD, 0);
    close(fd);
    (void)unlinkat(dirfd, dir, AT_REMOVEDIR);
}

/* ---- opening: lock, roll forward, clean up ----------------------------------------------- */

/* Remove the staging folders and temporaries earlier runs left: everything in .floqtrack but
 * the lock and the manifest; in OUT, files named like the temporaries of floqtrack 0.1
 * ("bands.csv.Ab12Cd": a result name, a dot and six letters or digits) and empty case
 * folders. */
static void clean_orphans(ft__outdir *od)
{
    DIR *d = ft__outdir_dir_stream(od->statefd);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL)
        if (!strncmp(e->d_name, "tmp-", 4) || strstr(e->d_name, ".new"))
            ft__outdir_remove_tree_at(od->statefd, e->d_name);
    if (d)
        closedir(d);
    d = ft__outdir_dir_stream(od->dirfd);
    while (d && (e = readdir(d)) != NULL) {
        const size_t n = strlen(e->d_name);
        if (ft__output_is_temp_name(e->d_name)) {
            (void)unlinkat(od->dirfd, e->d_name, 0);
        } else if (n > 5 && !strncmp(e->d_name, "case-", 5)) {
            (void)unlinkat(od->dirfd, e->d_name, AT_REMOVEDIR); /* only if empty */
        }
    }
    if (d)
        closedir(d);
}

int ft__output_is_temp_name(const char *name)
{
    static const char *const ext[] = {".csv.", ".png.", ".svg.", ".json.", ".yaml."};
    const size_t n = strlen(name);
    if (n < 8 || name[n - 7] != '.')
        return 0;
    for (size_t i = n - 6; i < n; i++) {
        const char c = name[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')))
            return 0;
    }
    for (size_t k = 0; k < sizeof ext / sizeof ext[0]; k++) {
        const size_t m = strlen(ext[k]);
        if (n - 6 >= m && !strncmp(name + n - 6 - m, ext[k], m))
            return 1;
    }
    return 0;
}

static ft_status open_state(ft__outdir *od, int primary, char *err, size_t errlen)
{
    char eb[128];
    if (mkdirat(od->dirfd, STATE, 0755) != 0 && errno != EEXIST) {
        ft__output_seterr(err, errlen, "cannot create '%s/" STATE "': %s", od->path,
                         ft__outdir_errtext(errno, eb, sizeof eb));
        return FT_ERR_IO;
    }
    od->statefd = openat(od->dirfd, STATE, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (od->statefd < 0) {
        ft__output_seterr(err, errlen, "'%s/" STATE "' is not a folder (%s): floqtrack keeps its "
                         "lock and manifest there", od->path, ft__outdir_errtext(errno, eb, sizeof eb));
        return FT_ERR_IO;
    }
    if (!primary)
        return FT_OK;
    od->lockfd = openat(od->statefd, "lock", O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (od->lockfd < 0) {
        ft__output_seterr(err, errlen, "cannot open the lock of '%s': %s", od->path,
                         ft__outdir_errtext(errno, eb, sizeof eb));
        return FT_ERR_IO;
    }
    if (flock(od->lockfd, LOCK_EX | LOCK_NB) != 0) {
        char pid[32] = "";
        const ssize_t r = pread(od->lockfd, pid, sizeof pid - 1, 0);
        pid[r > 0 ? r : 0] = '\0';
        pid[strcspn(pid, "\n")] = '\0';
        ft__output_seterr(err, errlen, "'%s' is being written by another floqtrack run%s%s%s: "
                         "wait for it to finish, or write to another folder", od->path,
                         pid[0] ? " (process " : "", pid, pid[0] ? ")" : "");
        close(od->lockfd);
        od->lockfd = -1;
        return FT_ERR_IO;
    }
    /* the pid over the old one, then the length cut to it: a truncation to 0 frees the
     * file's block, which waits for its discard on this machine's file system (0.3-3.5 ms,
     * perf trace); a reader in between reads up to the first newline, this pid's */
    char pid[32];
    const int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (pwrite(od->lockfd, pid, (size_t)n, 0) == n)
        (void)!ftruncate(od->lockfd, n);
    ft__outdir_roll_forward(od);
    clean_orphans(od);
    manifest_read(od);
    return FT_OK;
}

ft_status ft__outdir_open(ft__outdir **out, const char *path, int primary, char *err, size_t errlen)
{
    char eb[128];
    *out = NULL;
    ft__outdir *od = calloc(1, sizeof *od);
    if (!od || !(od->path = ft__strdup(path))) {
        free(od);
        ft__output_seterr(err, errlen, "out of memory");
        return FT_ERR_NOMEM;
    }
    od->dirfd = od->statefd = od->lockfd = -1;
    struct stat st;
    od->created = stat(path, &st) != 0;
    ft_status s = ft__output_mkdirs(path, err, errlen);
    if (s == FT_OK) {
        od->dirfd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (od->dirfd < 0) {
            ft__output_seterr(err, errlen, "cannot open folder '%s': %s", path,
                             ft__outdir_errtext(errno, eb, sizeof eb));
            s = FT_ERR_IO;
        }
    }
    if (s == FT_OK)
        s = open_state(od, primary, err, errlen);
    if (s != FT_OK) {
        ft__outdir_close(od, 1);
        return s;
    }
    *out = od;
    return FT_OK;
}

const char *ft__outdir_path(const ft__outdir *od) { return od->path; }
int ft__outdir_fd(const ft__outdir *od) { return od->dirfd; }
int ft__outdir_state_fd(const ft__outdir *od) { return od->statefd; }

void ft__outdir_close(ft__outdir *od, int failed)
{
    if (!od)
        return;
    /* a folder this run created and never committed into goes again; only by the run that
     * holds the lock: two runs may both have seen no folder, and the one refused must not
     * remove the lock and state of the one writing (tests/cli/faults.sh) */
    if (failed && od->created && !od->committed && od->statefd >= 0 && od->lockfd >= 0) {
        (void)unlinkat(od->statefd, "lock", 0);
        (void)unlinkat(od->statefd, "manifest", 0);
        (void)unlinkat(od->dirfd, STATE, AT_REMOVEDIR);
        (void)rmdir(od->path);
    }
    if (od->lockfd >= 0)
        close(od->lockfd); /* releases the flock */
    if (od->statefd >= 0)
        close(od->statefd);
    if (od->dirfd >= 0)
        close(od->dirfd);
    for (size_t i = 0; i < od->n; i++)
        free(od->m[i].name);
    free(od->m);
    free(od->path);
    free(od);
}

/* ---- what the folder holds against what this run writes ---------------------------------- */

typedef struct problems {
    char text[700];
    size_t n;
} problems;

static void add_problem(const char *path, void *u)
{
    problems *p = u;
    const size_t used = strlen(p->text);
    if (p->n < 5 && used < sizeof p->text - 1)
        snprintf(p->text + used, sizeof p->text - used, "%s'%.200s'", p->n ? ", " : "", path);
    p->n++;
}

ft_status ft__outdir_check(ft__outdir *od, const char *hash, ft__outdir_writes_fn writes,
                          void *user, int force, char *err, size_t errlen)
{
    problems stale = {"", 0}, foreign = {"", 0}, links = {"", 0};
    size_t dropped = 0;
    DIR *d = ft__outdir_dir_stream(od->dirfd);
    if (!d) {
        ft__output_seterr(err, errlen, "cannot read folder '%s'", od->path);
        return FT_ERR_IO;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        const char *name = e->d_name;
        if (!strcmp(name, ".") || !strcmp(name, "..") || !strcmp(name, STATE))
            continue;
        struct stat st;
        if (fstatat(od->dirfd, name, &st, AT_SYMLINK_NOFOLLOW) != 0)
            continue;
        const int w = writes(name, S_ISDIR(st.st_mode), user);
        if (S_ISLNK(st.st_mode)) {
            if (w)
                add_problem(name, &links);
            else
                add_problem(name, &foreign);
            continue;
        }
        if (S_ISDIR(st.st_mode)) {
            listing l = {0, 0, NULL, ""};
            if (ft__outdir_read_record(od->dirfd, name, listing_line, &l) != 0) {
                add_problem(name, &foreign); /* not a case folder of floqtrack's */
            } else {
                int fd = openat(od->dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
                problems here = {"", 0};
                if (fd >= 0) { /* a user's file inside one of our folders */
                    foreign_in(fd, "", &l, add_problem, &here);
                    close(fd);
                }
                if (here.n) {
                    char p[1024];
                    snprintf(p, sizeof p, "%s/ (%zu file%s floqtrack did not write there)", name,
                             here.n, here.n == 1 ? "" : "s");
                    add_problem(p, &foreign);
                } else if (!w && strcmp(l.hash, hash) != 0) {
                    if (force)
                        remove_case_files(od->dirfd, name, &l);
                    else
                        add_problem(name, &stale);
                }
            }
            listing_free(&l);
            continue;
        }
        const manifest_entry *m = manifest_find(od, name);
        if (!m)
            add_problem(name, &foreign);
        else if (!w && strcmp(m->hash, hash) != 0) {
            if (force) {
                (void)unlinkat(od->dirfd, name, 0);
                ft__outdir_manifest_drop(od, name);
                dropped++;
            } else {
                add_problem(name, &stale);
            }
        }
    }
    closedir(d);
    if (links.n) {
        ft__output_seterr(err, errlen, "'%s': %s %s a symbolic link: floqtrack does not write "
                         "through links (remove %s)", od->path, links.text,
                         links.n == 1 ? "is" : "are", links.n == 1 ? "it" : "them");
        return FT_ERR_IO;
    }
    if (stale.n && !force) {
        ft__output_seterr(err, errlen, "'%s' holds results of another study: %s%s (write to "
                         "another folder, or --force to remove them)", od->path, stale.text,
                         stale.n > 5 ? ", ..." : "");
        return FT_ERR_IO;
    }
    if (foreign.n && !force) {
        ft__output_seterr(err, errlen, "'%s' holds files floqtrack did not write: %s%s (write to "
                         "another folder, or --force to write beside them: they are kept)",
                         od->path, foreign.text, foreign.n > 5 ? ", ..." : "");
        return FT_ERR_IO;
    }
    /* the manifest rewritten (a temporary, its fsync, a rename and the folder's fsync: two
     * device flushes, 1-9 ms here) only when a file it lists was removed above: otherwise it
     * is the one read at the open (a rerun of the same study with --force) */
    return force && dropped ? manifest_write(od, err, errlen) : FT_OK;
}

/* ---- staging and commits ----------------------------------------------------------------- */

ft_status ft__outdir_stage(ft__outdir *od, char *name, size_t len, char *err, size_t errlen)
{
    char eb[128];
    for (int attempt = 0; attempt < 100; attempt++) {
        static const char set[] = "abcdefghijklmnopqrstuvwxyz0123456789";
        char tmpl[] = "tmp-XXXXXXXX";
        /* the name need not be unpredictable (the folder is ours and mkdirat refuses an
         * existing name), only distinct between the threads and ranks writing here */
        unsigned long long v = (unsigned long long)getpid() * 2654435761ull
                               ^ ((unsigned long long)(uintptr_t)name << 7)
                               ^ (unsigned long long)attempt * 0x9E3779B97F4A7C15ull
                               ^ (unsigned long long)(ft__now_seconds() * 1e9);
        for (int i = 4; i < 12; i++, v /= 36)
            tmpl[i] = set[v % 36];
        if (mkdirat(od->statefd, tmpl, 0755) == 0) {
            snprintf(name, len, "%s", tmpl);
            return FT_OK;
        }
        if (errno != EEXIST) {
            ft__output_seterr(err, errlen, "cannot create a staging folder in '%s/" STATE "': %s",
                             od->path, ft__outdir_errtext(errno, eb, sizeof eb));
            return FT_ERR_IO;
        }
    }
    ft__output_seterr(err, errlen, "cannot create a staging folder in '%s/" STATE "'", od->path);
    return FT_ERR_IO;
}

char *ft__outdir_stage_path(const ft__outdir *od, const char *stage)
{
    const size_t n = strlen(od->path) + strlen(stage) + sizeof STATE + 3;
    char *p = malloc(n);
    if (p)
        snprintf(p, n, "%s/" STATE "/%s", od->path, stage);
    return p;
}

static int exchange(int fd1, const char *a, int fd2, const char *b)
{
#if defined(__linux__) && defined(SYS_renameat2)
    return (int)syscall(SYS_renameat2, fd1, a, fd2, b, 2 /* RENAME_EXCHANGE */);
#else
    (void)fd1, (void)a, (void)fd2, (void)b;
    errno = ENOSYS;
    return -1;
#endif
}

/* After a swap, what is left in the old case folder (now the staging folder stage) was not
 * floqtrack's: move it into the new folder, or keep the old folder aside in .floqtrack. */
static void keep_foreign(ft__outdir *od, const char *stage, const char *name)
{
    if (unlinkat(od->statefd, stage, AT_REMOVEDIR) == 0 || errno == ENOENT)
        return;
    int from = openat(od->statefd, stage, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    int to = openat(od->dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    DIR *d = from >= 0 && to >= 0 ? ft__outdir_dir_stream(from) : NULL;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
            faccessat(to, e->d_name, F_OK, AT_SYMLINK_NOFOLLOW) != 0)
            (void)renameat(from, e->d_name, to, e->d_name);
    if (d)
        closedir(d);
    if (from >= 0)
        close(from);
    if (to >= 0)
        close(to);
    if (unlinkat(od->statefd, stage, AT_REMOVEDIR) != 0) {
        char kept[64];
        snprintf(kept, sizeof kept, "kept-%s", stage + 4);
        (void)renameat(od->statefd, stage, od->statefd, kept);
    }
}

ft_status ft__outdir_commit_dir(ft__outdir *od, const char *stage, const char *name, char *err,
                               size_t errlen)
{
    char eb[128];
    if (renameat(od->statefd, stage, od->dirfd, name) == 0) {
        od->committed = 1;
        return FT_OK;
    }
    int e = errno;
    if (e == EEXIST || e == ENOTEMPTY) {
        /* the old case folder: its record lists what it holds (ft__outdir_check refused a
         * folder holding anything else); swapped out in one step, then removed */
        listing l = {0, 0, NULL, ""};
        if (ft__outdir_read_record(od->dirfd, name, listing_line, &l) != 0) {
            listing_free(&l);
            ft__output_seterr(err, errlen, "'%s/%s' exists and is not a case folder of "
                             "floqtrack's: not replaced", od->path, name);
            return FT_ERR_IO;
        }
        if (exchange(od->statefd, stage, od->dirfd, name) == 0) {
            remove_case_files(od->statefd, stage, &l);
            keep_foreign(od, stage, name); /* --force: a user's files stay in the folder */
            listing_free(&l);
            od->committed = 1;
            return FT_OK;
        }
        /* no RENAME_EXCHANGE (another OS or file system): out with the old, in with the new */
        remove_case_files(od->dirfd, name, &l);
        listing_free(&l);
        if (renameat(od->statefd, stage, od->dirfd, name) == 0) {
            od->committed = 1;
            return FT_OK;
        }
        e = errno;
    }
    ft__output_seterr(err, errlen, "cannot commit '%s/%s': %s", od->path, name,
                     ft__outdir_errtext(e, eb, sizeof eb));
    return FT_ERR_IO;
}

int ft__outdir_listed(const ft__outdir *od, const char *name)
{
    return manifest_find(od, name) != NULL;
}
