/* tests/output — ft__output_write_text_atomic and ft__output_mkdirs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "output/output.h"
#include "testutil.h"

static void test_write_text(const char *dir)
{
    char path[4096], err[512] = "", list[1024];
    tu_path(path, sizeof path, dir, "run.json");

    const char *a = "{\"a\": 1}\n";
    CHECK_MSG(ft__output_write_text_atomic(path, a, strlen(a), err, sizeof err) == FT_OK, err);
    char *text = tu_read_file(path, NULL);
    CHECK(text && strcmp(text, a) == 0);
    free(text);
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 1, list);

    /* replace an existing file (shorter content; the new file gets 0644 & ~umask, never the
     * old file's mode: a link there would hand over its target's mode, issue 10) */
    CHECK(chmod(path, 0600) == 0);
    const char *b = "{}\n";
    CHECK_MSG(ft__output_write_text_atomic(path, b, strlen(b), err, sizeof err) == FT_OK, err);
    text = tu_read_file(path, NULL);
    CHECK(text && strcmp(text, b) == 0);
    free(text);
    CHECK(tu_has_new_file_mode(path));
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 1, list);

    /* embedded NUL bytes and an exact length */
    const char bin[] = {'x', '\0', 'y'};
    CHECK(ft__output_write_text_atomic(path, bin, 3, err, sizeof err) == FT_OK);
    size_t len = 0;
    text = tu_read_file(path, &len);
    CHECK(text && len == 3 && memcmp(text, bin, 3) == 0);
    free(text);

    /* empty content */
    CHECK(ft__output_write_text_atomic(path, NULL, 0, err, sizeof err) == FT_OK);
    text = tu_read_file(path, &len);
    CHECK(text && len == 0);
    free(text);
    unlink(path);

    /* a path without a folder part writes into the working folder */
    /* (not exercised: the test must not write outside its temporary folder) */

    /* missing folder */
    tu_path(path, sizeof path, dir, "nope/run.json");
    CHECK(ft__output_write_text_atomic(path, a, strlen(a), err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "No such file or directory") != NULL, err);
    CHECK(tu_count_entries(dir, NULL, 0) == 0);

    /* destination is a folder */
    tu_path(path, sizeof path, dir, "d");
    CHECK(mkdir(path, 0755) == 0);
    CHECK(ft__output_write_text_atomic(path, a, strlen(a), err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 1, list);
    rmdir(path);

    /* bad arguments */
    CHECK(ft__output_write_text_atomic(NULL, a, 1, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__output_write_text_atomic(path, NULL, 5, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__output_write_text_atomic("", a, 1, NULL, 0) == FT_ERR_INVALID);
}

static void test_mkdirs(const char *dir)
{
    char path[4096], err[512] = "";
    struct stat sb;

    tu_path(path, sizeof path, dir, "a/b//c/");
    CHECK_MSG(ft__output_mkdirs(path, err, sizeof err) == FT_OK, err);
    tu_path(path, sizeof path, dir, "a/b/c");
    CHECK(stat(path, &sb) == 0 && S_ISDIR(sb.st_mode));
    CHECK_MSG(ft__output_mkdirs(path, err, sizeof err) == FT_OK, err); /* exists: fine */
    CHECK(ft__output_mkdirs(dir, err, sizeof err) == FT_OK);
    CHECK(ft__output_mkdirs("/", err, sizeof err) == FT_OK);

    /* a plain file in the way */
    tu_path(path, sizeof path, dir, "a/file");
    CHECK(tu_write_file(path, "x") == 0);
    CHECK(ft__output_mkdirs(path, err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "not a folder") != NULL, err);
    tu_path(path, sizeof path, dir, "a/file/sub");
    CHECK(ft__output_mkdirs(path, err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "a/file") != NULL, err);

    CHECK(ft__output_mkdirs("", err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__output_mkdirs(NULL, NULL, 0) == FT_ERR_INVALID);
}

int main(void)
{
    umask(022);
    char dir[4096];
    tu_mkdtemp(dir, sizeof dir, "atomic");
    test_write_text(dir);
    test_mkdirs(dir);
    tu_rmtree(dir);
    return ftt_summary("test_atomic");
}
