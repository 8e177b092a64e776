/* tests/output — small helpers shared by the output tests (header-only); the checks (CHECK,
 * ftt_summary) are those of tests/common/ft_test.h. */
#ifndef FT_TESTS_OUTPUT_TESTUTIL_H
#define FT_TESTS_OUTPUT_TESTUTIL_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ft_test.h"

/* CHECK with a message printed on failure. */
#define CHECK_MSG(cond, msg)                                                              \
    do {                                                                                  \
        if (!(cond)) {                                                                    \
            fprintf(stderr, "%s:%d: check failed: %s (%s)\n", __FILE__, __LINE__, #cond,  \
                    (msg));                                                               \
            ftt_count(0);                                                                 \
        } else {                                                                          \
            ftt_count(1);                                                                 \
        }                                                                                 \
    } while (0)

/* Create a fresh empty folder under $TMPDIR (or /tmp); its name goes into buf. */
static inline char *tu_mkdtemp(char *buf, size_t n, const char *tag)
{
    const char *base = getenv("TMPDIR");
    if (!base || !base[0])
        base = "/tmp";
    int len = snprintf(buf, n, "%s/ft-%s-XXXXXX", base, tag);
    if (len < 0 || (size_t)len >= n || !mkdtemp(buf)) {
        perror("mkdtemp");
        exit(1);
    }
    return buf;
}

static inline char *tu_path(char *buf, size_t n, const char *dir, const char *name)
{
    int len = snprintf(buf, n, "%s/%s", dir, name);
    if (len < 0 || (size_t)len >= n) {
        fprintf(stderr, "path too long: %s/%s\n", dir, name);
        exit(1);
    }
    return buf;
}

/* Number of entries in dir other than . and ..; names are joined, '|'-separated, into
 * list (if non-NULL) in no particular order. */
static inline int tu_count_entries(const char *dir, char *list, size_t n)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int count = 0;
    if (list && n)
        list[0] = '\0';
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        count++;
        if (list && n) {
            size_t l = strlen(list);
            if (snprintf(list + l, n - l, "%s%s", l ? "|" : "", e->d_name) < 0)
                break;
        }
    }
    closedir(d);
    return count;
}

/* Whole file into a malloc'd, NUL-terminated buffer (NULL if unreadable). */
static inline char *tu_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (!buf)
            break;
        if (n + 4096 + 1 > cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t r = fread(buf + n, 1, 4096, f);
        n += r;
        if (r < 4096)
            break;
    }
    fclose(f);
    if (buf) {
        buf[n] = '\0';
        if (len)
            *len = n;
    }
    return buf;
}

static inline int tu_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    size_t n = strlen(text);
    int ok = fwrite(text, 1, n, f) == n;
    return (fclose(f) == 0 && ok) ? 0 : -1;
}

/* 1 when path has the mode of a new output file, 0644 & ~umask (a file it replaced hands
 * over no mode of its own). */
static inline int tu_has_new_file_mode(const char *path)
{
    struct stat sb;
    const mode_t mask = umask(022);
    umask(mask);
    return stat(path, &sb) == 0 && (sb.st_mode & 07777) == (0644 & ~mask);
}

static inline int tu_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Remove a folder and the plain files in it, and its subfolders one level deep. */
static inline void tu_rmtree(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    char p[4096];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        tu_path(p, sizeof p, dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
            tu_rmtree(p);
        else
            unlink(p);
    }
    closedir(d);
    rmdir(dir);
}

#endif
