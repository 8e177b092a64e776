/* tests/fuzz — what the three fuzz targets share (header-only): a private folder for the
 * files an input becomes, and the invariant every message must keep (issue 10 item 12: one
 * line, safe to print).
 *
 * The loader and the data readers take file names, so an input is written to a file in a
 * folder made once per process (libFuzzer runs one input after another in one process; each
 * input overwrites the last). The folder is removed at exit.
 */
#ifndef FT_TESTS_FUZZ_COMMON_H
#define FT_TESTS_FUZZ_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "floqtrack/study.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fz_dir[256];
static char fz_names[8][320];
static size_t fz_n_names;

static void fz_cleanup(void)
{
    for (size_t i = 0; i < fz_n_names; i++)
        remove(fz_names[i]);
    if (fz_dir[0])
        rmdir(fz_dir);
}

/* The path of file name in the private folder (made on first use). */
static const char *fz_path(const char *name)
{
    if (!fz_dir[0]) {
        const char *tmp = getenv("TMPDIR");
        snprintf(fz_dir, sizeof fz_dir, "%s/ft-fuzz-XXXXXX", tmp && *tmp ? tmp : "/tmp");
        if (!mkdtemp(fz_dir)) {
            perror("fuzz: mkdtemp");
            abort();
        }
        atexit(fz_cleanup);
    }
    for (size_t i = 0; i < fz_n_names; i++)
        if (!strcmp(strrchr(fz_names[i], '/') + 1, name))
            return fz_names[i];
    if (fz_n_names == sizeof fz_names / sizeof fz_names[0])
        abort();
    snprintf(fz_names[fz_n_names], sizeof fz_names[0], "%s/%s", fz_dir, name);
    return fz_names[fz_n_names++];
}

/* Write n bytes to name in the private folder; returns its path. */
static const char *fz_write(const char *name, const void *data, size_t n)
{
    const char *path = fz_path(name);
    FILE *f = fopen(path, "wb");
    if (!f || (n && fwrite(data, 1, n, f) != n) || fclose(f) != 0) {
        perror("fuzz: write");
        abort();
    }
    return path;
}

/* A message is one line of printable text: no byte below 0x20, no DEL, no C1 control (its
 * UTF-8 form C2 80..9F). Anything else is a finding: abort so that libFuzzer keeps the input. */
static void fz_check_message(const char *what, const char *msg)
{
    const unsigned char *s = (const unsigned char *)msg;
    for (size_t i = 0; s[i]; i++)
        if (s[i] < 0x20 || s[i] == 0x7F || (s[i] == 0xC2 && s[i + 1] >= 0x80 && s[i + 1] < 0xA0)) {
            fprintf(stderr, "fuzz: %s holds the control byte 0x%02x at %zu: %s\n", what, s[i], i,
                    msg);
            abort();
        }
}

/* Load the study at path with its overrides: it loads, or its diagnostic is one printable line. */
static void fz_load(const char *path, const ft_override *ov, size_t n_ov)
{
    ft_study_set set;
    ft_diag diag;
    char line[2048];
    if (ft_study_load(path, ov, n_ov, &set, &diag) == FT_OK) {
        ft_study_set_free(&set);
    } else {
        ft_diag_format(&diag, line, sizeof line);
        fz_check_message("diagnostic", line);
    }
}

#endif
