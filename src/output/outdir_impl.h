/* floqtrack — what outdir.c (the folder, its lock, manifest and case records) and commit.c
 * (flushes and commits) share; private to src/output. */
#ifndef FT_OUTPUT_OUTDIR_IMPL_H
#define FT_OUTPUT_OUTDIR_IMPL_H

#include <dirent.h>
#include <stdio.h>

#include "output/output.h"

#define STATE ".floqtrack"

typedef struct manifest_entry {
    char *name;
    char hash[FT_OUTDIR_HASH_LEN + 1];
} manifest_entry;

struct ft__outdir {
    char *path;
    int dirfd, statefd, lockfd;
    int created;       /* OUT did not exist before this run            */
    int committed;     /* something was committed into OUT             */
    size_t n, cap;     /* the manifest                                 */
    manifest_entry *m;
};

/* strerror text for e (thread-safe). */
const char *ft__outdir_errtext(int e, char *buf, size_t n);
/* A directory stream on a copy of fd, from the start. */
DIR *ft__outdir_dir_stream(int fd);
/* Remove the folder name (in dirfd) and everything in it; never follows a link. */
void ft__outdir_remove_tree_at(int dirfd, const char *name);
/* The state file name opened for reading, or NULL (missing, a link). */
FILE *ft__outdir_state_open_read(const ft__outdir *od, const char *name);
/* Write the state file name (created or truncated; no flush): 0 or an errno. */
int ft__outdir_state_put(ft__outdir *od, const char *name, const char *text, size_t len);
/* The manifest in memory: set or drop an entry (set: 0, -1 when out of memory); its text
 * (malloc'd, length in *len; NULL when out of memory). */
int ft__outdir_manifest_set(ft__outdir *od, const char *name, const char *hash);
void ft__outdir_manifest_drop(ft__outdir *od, const char *name);
char *ft__outdir_manifest_text(const ft__outdir *od, size_t *len);
/* Finish a top-level commit a kill interrupted after its commit point (commit.c). */
void ft__outdir_roll_forward(ft__outdir *od);

#endif
