/* floqtrack — output stage, internal interface (not installed).
 *
 * Every result file is written atomically: the bytes go to a temporary file created with
 * mkstemp(3) next to the destination ("path.XXXXXX"), which is flushed, fsync(2)ed, closed and
 * only then rename(2)d over the destination. A reader therefore sees either the old file or the
 * complete new one, never a partial file; on any error the temporary is removed.
 *
 * A stage (ft__stage) extends this to a set of files: each staged file is fully written to its
 * temporary at once, but nothing is renamed until ft__stage_commit. Destroying a stage that was
 * not committed removes all its temporaries, so a run that fails part-way leaves no new result
 * file behind.
 *
 * All functions that take (err, errlen) write a one-line message there on failure (err may be
 * NULL). Nothing here prints or exits.
 */
#ifndef FT_OUTPUT_OUTPUT_H
#define FT_OUTPUT_OUTPUT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "floqtrack/status.h"
#include "floqtrack/table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- atomic files (atomic.c) ------------------------------------------------------------- */

/* Write len bytes of text to path atomically. FT_ERR_IO (with strerror text) on failure. */
ft_status ft__output_write_text_atomic(const char *path, const char *text, size_t len, char *err,
                                      size_t errlen);

/* mkdir -p: create dir and any missing parents (mode 0777 & ~umask). An existing directory is
 * fine; an existing non-directory is FT_ERR_IO. */
ft_status ft__output_mkdirs(const char *dir, char *err, size_t errlen);

/* Callback that writes the content of a file to fd (use ft__output_write_all). */
typedef ft_status (*ft__output_emit_fn)(int fd, const void *ctx, char *err, size_t errlen);

/* Create the temporary "path.XXXXXX" with mkstemp and give it the mode the final file should
 * have: 0644 & ~umask (never the mode of a file already at path). On success *tmp_path is
 * its malloc'd name and *fd is open for writing; on failure nothing is left behind. */
ft_status ft__output_make_temp(const char *path, char **tmp_path, int *fd, char *err,
                              size_t errlen);

/* Create "path.XXXXXX", let emit fill it, fsync and close it. On success *tmp_path is the
 * malloc'd name of the finished temporary (the caller renames or unlinks it and frees the
 * name); on failure the temporary is already removed and *tmp_path is NULL. */
ft_status ft__output_write_temp(const char *path, ft__output_emit_fn emit, const void *ctx,
                               char **tmp_path, char *err, size_t errlen);

/* rename(2) tmp_path over path, then fsync the containing folder (best effort). On failure
 * tmp_path is unlinked. */
ft_status ft__output_rename_into_place(const char *tmp_path, const char *path, char *err,
                                      size_t errlen);

/* Emitter for ft__output_write_temp writing a ft__output_text. */
typedef struct ft__output_text {
    const char *text;
    size_t len;
} ft__output_text;
ft_status ft__output_emit_text(int fd, const void *ctx, char *err, size_t errlen);

/* write(2) all len bytes, retrying on EINTR and short writes. 0 on success, else errno. */
int ft__output_write_all(int fd, const void *data, size_t len);

/* 1 when the file system of folder dir has no room left: a 64 KiB probe file cannot be written
 * there (ENOSPC or EDQUOT); it is removed at once. gnuplot exits 0 when its writes fail, so a
 * plot cut short is told from a full disk by this (issue 10: a full disk leaves the old output
 * intact and says so). */
int ft__output_no_space(const char *dir);
/* ft__plot_render's message for a plot a full disk cut short begins with this. */
#define FT_OUTPUT_NO_SPACE "No space left on device"


/* snprintf into err if err is non-NULL and errlen > 0. */
void ft__output_seterr(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Batched durability: with on = 1 the atomic writes, stages and plots no longer fsync each
 * file and folder (rename(2) still makes every file appear complete or not at all to other
 * processes, and after a kill -9); the caller then calls ft__outdir_sync once per batch before
 * its commit, for durability across a system crash. Set once, before any thread writes. */
void ft__output_set_batched_sync(int on);
int ft__output_batched_sync(void);
/* Start the writeback of a written file's pages now (commit.c; best effort, no wait). */
void ft__output_start_writeback(int fd);

/* 1 if name looks like a temporary of floqtrack 0.1's atomic writer: a result file name
 * (.csv, .png, .svg, .json, .yaml), a dot and six letters or digits. */
int ft__output_is_temp_name(const char *name);

/* ---- output folders (outdir.c) ----------------------------------------------------------- */

/* An output folder being written (see outdir.c for its layout): locked against a second
 * writer, its manifest of what floqtrack wrote there read, what an interrupted run left
 * cleaned up. Case folders are staged under a private name and swapped in whole; top-level
 * files are committed as one set under a journal. */
typedef struct ft__outdir ft__outdir;

enum { FT_OUTDIR_HASH_LEN = 16 };
#define FT_OUTDIR_RECORD ".floqtrack-case"

/* Open (creating it and its parents) the output folder path. primary = 1: take the lock
 * (FT_ERR_IO with a message naming the other run's process if it is held), finish an
 * interrupted top-level commit, remove staging folders and temporaries of earlier runs, read
 * the manifest. primary = 0 (the other ranks of an MPI run): only open it for staging. */
ft_status ft__outdir_open(ft__outdir **od, const char *path, int primary, char *err,
                         size_t errlen);
const char *ft__outdir_path(const ft__outdir *od);
int ft__outdir_fd(const ft__outdir *od);
int ft__outdir_state_fd(const ft__outdir *od);
/* 1 if the manifest lists the top-level file name. */
int ft__outdir_listed(const ft__outdir *od, const char *name);

/* Close (releasing the lock). failed = 1 and the folder was created by this open and nothing
 * was committed: the folder is removed again. */
void ft__outdir_close(ft__outdir *od, int failed);

/* Will this run write the top-level entry name (a folder if is_dir)? */
typedef int (*ft__outdir_writes_fn)(const char *name, int is_dir, void *user);

/* Check what the folder holds before writing: every entry must be floqtrack's (in the
 * manifest, or a folder with a case record listing all it holds), and one this run will not
 * write again must have been written for the same study (hash). Otherwise FT_ERR_IO with a
 * message naming them, unless force: then floqtrack's stale entries are removed (only the
 * files the manifest or a case record lists) and anything else is kept. A symbolic link where
 * this run writes is always refused. */
ft_status ft__outdir_check(ft__outdir *od, const char *hash, ft__outdir_writes_fn writes,
                          void *user, int force, char *err, size_t errlen);

/* Create a private staging folder in the state folder; its name (in .floqtrack) goes to name
 * (len >= 16). ft__outdir_stage_path gives its path (malloc'd). */
ft_status ft__outdir_stage(ft__outdir *od, char *name, size_t len, char *err, size_t errlen);
char *ft__outdir_stage_path(const ft__outdir *od, const char *stage);
void ft__outdir_remove_stage(ft__outdir *od, const char *stage);

/* Flush the files of the staging folder stage (fdatasync each and fsync the folders, all at
 * once) just before it is committed: once per folder, not once per file as it is written. */
void ft__outdir_sync(ft__outdir *od, const char *stage);
/* The same for n staging folders together: n > 1 (Linux) one syncfs(2) of the output folder's
 * file system (returns 1: everything written there before is durable too), else file by file
 * (all at once; returns 0). */
int ft__outdir_sync_batch(ft__outdir *od, const char *const *stages, size_t n);

/* Make the staging folder stage the case folder OUT/name (which must hold a case record): a
 * rename, or an exchange with the old folder of that name, which is then removed (its
 * record's files; anything else in it is moved into the new folder). */
ft_status ft__outdir_commit_dir(ft__outdir *od, const char *stage, const char *name, char *err,
                               size_t errlen);

/* Commit every file of the staging folder stage into OUT as one set (manifest, journal,
 * renames; a kill midway is completed by the next ft__outdir_open), and remove the top-level
 * files remove[0..n_remove) that the manifest lists. The stage is removed. */
ft_status ft__outdir_commit_top(ft__outdir *od, const char *stage, const char *hash,
                               const char *const *remove, size_t n_remove, char *err,
                               size_t errlen);

/* Read the case record of folder dir (in dirfd): fn gets every line after the header
 * ("floqtrack-case 1"); lines "hash H" and "file PATH" are the folder's. 0, or -1 if there is
 * no valid record or fn returned non-zero. */
typedef int (*ft__outdir_record_fn)(const char *line, void *user);
int ft__outdir_read_record(int dirfd, const char *dir, ft__outdir_record_fn fn, void *user);
/* The same for a record's text (modified: its newlines become NULs). */
int ft__outdir_parse_record(char *text, size_t len, ft__outdir_record_fn fn, void *user);

/* ---- commit set (stage.c) ---------------------------------------------------------------- */

typedef struct ft__stage ft__stage;

/* A stage writing into folder dir (which must exist when files are staged). NULL only when
 * out of memory or dir is NULL/empty. */
ft__stage *ft__stage_create(const char *dir);

/* Write table as CSV (same rules as ft_table_write_csv) / text to a temporary for dir/name.
 * name is a plain file name (no '/', not "." or ".."), staged at most once per stage. */
ft_status ft__stage_table(ft__stage *stage, const char *name, const ft_table *table, char *err,
                         size_t errlen);
ft_status ft__stage_text(ft__stage *stage, const char *name, const char *text, size_t len,
                        char *err, size_t errlen);

/* Stage a file whose content emit writes to the temporary (for content too large to hold in
 * memory, e.g. copied from a stream). */
ft_status ft__stage_emit(ft__stage *stage, const char *name, ft__output_emit_fn emit,
                        const void *ctx, char *err, size_t errlen);

/* Number of files staged so far. */
size_t ft__stage_count(const ft__stage *stage);

/* Rename every staged temporary into place, in staging order, then fsync the folder. After
 * commit the stage is spent (further staging is FT_ERR_INVALID). If a rename fails (which
 * needs an external cause: the folder removed or made read-only meanwhile), the files already
 * renamed stay, the rest are removed, and the message names the failing file. */
ft_status ft__stage_commit(ft__stage *stage, char *err, size_t errlen);

/* Free the stage; temporaries not committed are removed. NULL is a no-op. */
void ft__stage_destroy(ft__stage *stage);

/* ---- CSV (table.c) ----------------------------------------------------------------------- */

/* Check that every double of table is finite: FT_ERR_NUMERIC with a message naming the
 * column and the (1-based) data row of the first offender. */
ft_status ft__table_check_finite(const ft_table *table, char *err, size_t errlen);

/* One CSV field as the tables write text: verbatim, or in double quotes with inner quotes
 * doubled when it holds ',', '"', '\n' or '\r' (RFC 4180). */
void ft__output_csv_field(FILE *f, const char *s);

/* Write table as CSV to fd (no finiteness check; see ft__table_check_finite). */
ft_status ft__table_emit_csv(int fd, const void *table, char *err, size_t errlen);

/* ---- sets of tables (table.c), for the analyses' *_tables.c ------------------------------ */

/* The columns of one result table. */
typedef struct ft_table_columns {
    size_t n_cols;
    const char *const *names;
    const ft_column_type *types;
} ft_table_columns;

/* Create n empty tables from their column specs; on failure none is left (all NULL). */
ft_status ft__tables_create(ft_table **tables, const ft_table_columns *spec, size_t n);

/* Make room for n_rows rows in all (one allocation before a known number of ft_table_add_row
 * calls, instead of doubling: a 20,000-row bands table grew through 9 reallocations). */
ft_status ft__table_reserve(ft_table *table, size_t n_rows);

/* Destroy n tables and set them to NULL. */
void ft__tables_destroy(ft_table **tables, size_t n);

/* ---- number formatting (numfmt.c) -------------------------------------------------------- */

enum { FT_FMT_DOUBLE_MAX = 32 };

/* Write v to buf exactly as snprintf(buf, n, "%.17g", v) does in the default rounding mode
 * (byte for byte), without the terminating NUL; returns the length (< FT_FMT_DOUBLE_MAX).
 * buf must have room for FT_FMT_DOUBLE_MAX bytes. */
size_t ft__fmt_double17(double v, char *buf);

/* Write v as "%ld" would; returns the length (<= 20). buf needs 21 bytes. */
size_t ft__fmt_long(long v, char *buf);

/* ---- checksums (sha256.c) --------------------------------------------------------------- */

/* SHA-256 (FIPS 180-4): init, update with any number of bytes, then the digest as 64 lower-case
 * hex digits (the state is spent). */
typedef struct ft_sha256 {
    uint32_t h[8];
    uint64_t len;
    unsigned char buf[64];
    size_t n;
} ft_sha256;
void ft__sha256_init(ft_sha256 *s);
void ft__sha256_update(ft_sha256 *s, const void *data, size_t len);
void ft__sha256_hex(ft_sha256 *s, char out[65]);
/* The digest and size of the file path (relative to dirfd; links not followed): 0, or -1. */
int ft__sha256_file(int dirfd, const char *path, char out[65], uint64_t *size);

/* The SHA-256 of the file at path (a final path as given to ft__output_write_temp, which
 * hashed its bytes as they were written), if st (its fstatat) is still that file: 1 and the
 * digest in out, else 0 (read the file). Each digest is given once. */
struct stat;
int ft__output_known_hash(const char *path, const struct stat *st, char out[65]);

/* The number of lines of that file (its '\n' bytes, and one more for a last line without
 * one), counted as it was written, if st is still that file: 1 and *lines, else 0. Asked any
 * number of times (before its digest is). */
int ft__output_known_lines(const char *path, const struct stat *st, uint64_t *lines);

/* ---- plots (plot.c) ---------------------------------------------------------------------- */

/* Folder holding the gnuplot scripts: $FLOQTRACK_PLOTS_DIR if set and non-empty, else
 * FT_SOURCE_PLOTS_DIR if that folder exists, else FT_INSTALL_PLOTS_DIR. */
const char *ft__plot_scripts_dir(void);

/* Render a gnuplot script to dir/basename.png (pngcairo 1200x900) and dir/basename.svg (svg
 * 1200x900). script is a path, or, if it contains no '/', a file name in
 * ft__plot_scripts_dir(). The script reads its inputs from the folder dir and gets the gnuplot
 * variables dir, term ('png' or 'svg'), outfile and, if title is non-NULL, title. Both images
 * are rendered to temporaries first, verified (ft__plot_verify) and renamed into place only when
 * both succeeded.
 * FT_ERR_UNSUPPORTED if gnuplot is not on PATH; FT_ERR_IO with gnuplot's error message if it
 * fails, or FT_OUTPUT_NO_SPACE first when a full disk cut the plot short; FT_ERR_INVALID for
 * bad arguments or a missing script. */
/* Check that an image file is complete: a PNG's chunks and CRCs through IEND, which ends the
 * file; an SVG well-formed with one closed svg root (verify.c). FT_ERR_IO with what is wrong. */
ft_status ft__plot_verify(const char *path, char *err, size_t errlen);

ft_status ft__plot_render(const char *script, const char *dir, const char *title,
                         const char *basename, char *err, size_t errlen);

/* A further string variable of a script: name (a letter, then letters, digits or '_', at most
 * FT_PLOT_VAR_NAME_MAX characters) = value, passed like the title (never parsed by gnuplot as
 * code). Every script also gets plotdir, the folder of the scripts. */
enum { FT_PLOT_MAX_VARS = 20, FT_PLOT_VAR_NAME_MAX = 24 };
typedef struct ft__plot_var {
    const char *name;
    const char *value;
} ft__plot_var;
/* The first line of `gnuplot --version` ("gnuplot 5.4 patchlevel 4") into buf;
 * FT_ERR_UNSUPPORTED if gnuplot is not on PATH. */
ft_status ft__plot_gnuplot_version(char *buf, size_t len);
ft_status ft__plot_render_vars(const char *script, const char *dir, const char *title,
                              const ft__plot_var *vars, size_t n_vars, const char *basename,
                              char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
