/* tests/output — ft_table: API, CSV round trip with exact doubles, the digest taken while a
 * table is written, refusal of non-finite values, atomic replacement, missing folder. */
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>

#include "floqtrack/table.h"
#include "output/output.h"
#include "testutil.h"

/* ---- a minimal RFC 4180 reader for the check ----------------------------------------- */

typedef struct csv_doc {
    size_t n_rows; /* including the header */
    size_t n_fields[64];
    char *fields[64][8]; /* malloc'd */
} csv_doc;

/* Parse text; returns 0 on success. Supports quoted fields with "" and embedded newlines. */
static int csv_parse(const char *text, csv_doc *doc)
{
    memset(doc, 0, sizeof *doc);
    const char *p = text;
    while (*p) {
        if (doc->n_rows >= 64)
            return -1;
        size_t r = doc->n_rows++;
        for (;;) {
            char buf[512];
            size_t n = 0;
            if (*p == '"') {
                ++p;
                for (;;) {
                    if (*p == '\0')
                        return -1;
                    if (*p == '"') {
                        if (p[1] == '"') {
                            buf[n++] = '"';
                            p += 2;
                            continue;
                        }
                        ++p;
                        break;
                    }
                    buf[n++] = *p++;
                    if (n >= sizeof buf - 1)
                        return -1;
                }
            } else {
                while (*p && *p != ',' && *p != '\n') {
                    if (*p == '"')
                        return -1; /* a bare quote must not occur */
                    buf[n++] = *p++;
                    if (n >= sizeof buf - 1)
                        return -1;
                }
            }
            buf[n] = '\0';
            if (doc->n_fields[r] >= 8)
                return -1;
            char *f = malloc(n + 1);
            memcpy(f, buf, n + 1);
            doc->fields[r][doc->n_fields[r]++] = f;
            if (*p == ',') {
                ++p;
                continue;
            }
            if (*p == '\n') {
                ++p;
                break;
            }
            return -1; /* every line must end with \n */
        }
    }
    return 0;
}

static void csv_free(csv_doc *doc)
{
    for (size_t r = 0; r < doc->n_rows; ++r)
        for (size_t c = 0; c < doc->n_fields[r]; ++c)
            free(doc->fields[r][c]);
}

static int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* ---- tests ---------------------------------------------------------------------------- */

static const char *const names5[] = {"f_hz", "wave", "label", "mu_re", "decay_db_per_m"};
static const ft_column_type types5[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_TEXT, FT_COL_DOUBLE,
                                        FT_COL_DOUBLE};

static void test_api(void)
{
    ft_table *t = NULL;
    CHECK(ft_table_create(&t, 0, names5, types5) == FT_ERR_INVALID && t == NULL);
    CHECK(ft_table_create(NULL, 5, names5, types5) == FT_ERR_INVALID);
    const char *const dup[] = {"a", "b", "a"};
    const ft_column_type t3[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    CHECK(ft_table_create(&t, 3, dup, t3) == FT_ERR_INVALID && t == NULL);
    const char *const empty[] = {"a", "", "c"};
    CHECK(ft_table_create(&t, 3, empty, t3) == FT_ERR_INVALID && t == NULL);
    const ft_column_type bad[] = {FT_COL_DOUBLE, (ft_column_type)7, FT_COL_DOUBLE};
    const char *const abc[] = {"a", "b", "c"};
    CHECK(ft_table_create(&t, 3, abc, bad) == FT_ERR_INVALID && t == NULL);

    CHECK(ft_table_create(&t, 5, names5, types5) == FT_OK && t != NULL);
    CHECK(ft_table_cols(t) == 5 && ft_table_rows(t) == 0);
    CHECK(strcmp(ft_table_column_name(t, 3), "mu_re") == 0);
    CHECK(ft_table_column_name(t, 5) == NULL);
    CHECK(ft_table_column_type(t, 2) == FT_COL_TEXT && ft_table_column_type(t, 1) == FT_COL_INT);
    size_t col = 99;
    CHECK(ft_table_find_column(t, "label", &col) == FT_OK && col == 2);
    CHECK(ft_table_find_column(t, "nope", &col) == FT_ERR_INVALID);

    double dv[5] = {1.5, 0, 0, -2.25, 3.0};
    long iv[5] = {0, 7, 0, 0, 0};
    const char *sv[5] = {NULL, NULL, "x", NULL, NULL};
    CHECK(ft_table_add_row(t, NULL, iv, sv) == FT_ERR_INVALID);
    CHECK(ft_table_add_row(t, dv, NULL, sv) == FT_ERR_INVALID);
    CHECK(ft_table_add_row(t, dv, iv, NULL) == FT_ERR_INVALID);
    const char *sv_null[5] = {NULL, NULL, NULL, NULL, NULL};
    CHECK(ft_table_add_row(t, dv, iv, sv_null) == FT_ERR_INVALID);
    CHECK(ft_table_rows(t) == 0);
    CHECK(ft_table_add_row(t, dv, iv, sv) == FT_OK);
    sv[2] = "y";
    CHECK(ft_table_add_row(t, dv, iv, sv) == FT_OK);
    CHECK(ft_table_rows(t) == 2);
    CHECK(ft_table_get_double(t, 0, 3) == -2.25);
    CHECK(isnan(ft_table_get_double(t, 0, 1))); /* wrong type */
    CHECK(isnan(ft_table_get_double(t, 2, 0))); /* no such row */
    CHECK(ft_table_get_int(t, 1, 1) == 7);
    CHECK(strcmp(ft_table_get_text(t, 1, 2), "y") == 0);
    CHECK(ft_table_get_text(t, 1, 0) == NULL);
    ft_table_destroy(t);
    ft_table_destroy(NULL);

    /* a table with only double columns takes NULL ivals/svals */
    const char *const two[] = {"x_m", "y_m"};
    const ft_column_type dd[] = {FT_COL_DOUBLE, FT_COL_DOUBLE};
    CHECK(ft_table_create(&t, 2, two, dd) == FT_OK);
    for (int i = 0; i < 1000; ++i) {
        double v[2] = {i, -i};
        CHECK(ft_table_add_row(t, v, NULL, NULL) == FT_OK);
    }
    CHECK(ft_table_rows(t) == 1000 && ft_table_get_double(t, 999, 1) == -999.0);
    ft_table_destroy(t);
}

/* A double of random bits (a 64-bit LCG, Knuth's MMIX constants), drawn again until finite. */
static double random_finite(uint64_t *seed)
{
    double x;
    do {
        *seed = *seed * UINT64_C(6364136223846793005) + 1442695040888963407u;
        memcpy(&x, seed, sizeof x);
    } while (!isfinite(x));
    return x;
}

static void test_round_trip(const char *dir)
{
    static const double values[] = {0.0,
                                    -0.0,
                                    0.1,
                                    1.0 / 3.0,
                                    -2.0 / 3.0,
                                    3.141592653589793,
                                    1e-300,
                                    -1e300,
                                    DBL_MAX,
                                    DBL_MIN,
                                    DBL_TRUE_MIN,
                                    4.9406564584124654e-324,
                                    123456789.123456789,
                                    1e17,
                                    9007199254740993.0,
                                    2.98023223876953125e-08,
                                    0.0001,
                                    5e-5,
                                    1234.5,
                                    -7.25e-12};
    static const long ints[] = {0, 1, -1, LONG_MAX, LONG_MIN, 42};
    static const char *const texts[] = {"plain",         "with,comma", "with \"quote\"",
                                        "two\nlines",    "",           "pass",
                                        "cr\rhere",      "\"",         ",",
                                        "trailing space "};
    const size_t n_rows = 40;
    uint64_t seed = 12345;

    ft_table *t = NULL;
    CHECK(ft_table_create(&t, 5, names5, types5) == FT_OK);
    double expect_d[40][2];
    for (size_t r = 0; r < n_rows; ++r) {
        double d0, d1;
        if (r < sizeof values / sizeof values[0]) {
            d0 = values[r];
            d1 = -values[r] * 0.7;
        } else {
            d0 = random_finite(&seed); /* random bit patterns, kept finite */
            d1 = ldexp((double)(seed >> 11), -40);
        }
        expect_d[r][0] = d0;
        expect_d[r][1] = d1;
        double dv[5] = {d0, 0, 0, d1, (double)r * 0.1};
        long iv[5] = {0, ints[r % 6], 0, 0, 0};
        const char *sv[5] = {NULL, NULL, texts[r % 10], NULL, NULL};
        CHECK(ft_table_add_row(t, dv, iv, sv) == FT_OK);
    }

    char path[4096], err[512] = "";
    tu_path(path, sizeof path, dir, "round.csv");
    ft_status st = ft_table_write_csv(t, path, err, sizeof err);
    CHECK_MSG(st == FT_OK, err);

    size_t len = 0;
    char *text = tu_read_file(path, &len);
    CHECK(text != NULL);
    if (!text) {
        ft_table_destroy(t);
        return;
    }
    CHECK(strncmp(text, "f_hz,wave,label,mu_re,decay_db_per_m\n", 37) == 0);
    csv_doc doc;
    CHECK(csv_parse(text, &doc) == 0);
    CHECK(doc.n_rows == n_rows + 1);
    for (size_t r = 0; r < doc.n_rows && r <= n_rows; ++r) {
        CHECK(doc.n_fields[r] == 5);
        if (doc.n_fields[r] != 5 || r == 0)
            continue;
        size_t i = r - 1;
        char *end;
        double d0 = strtod(doc.fields[r][0], &end);
        CHECK(*end == '\0' && same_bits(d0, expect_d[i][0]));
        double d1 = strtod(doc.fields[r][3], &end);
        CHECK(*end == '\0' && same_bits(d1, expect_d[i][1]));
        CHECK(same_bits(strtod(doc.fields[r][4], NULL), (double)i * 0.1));
        /* the text is exactly printf's %.17g */
        char want[64];
        snprintf(want, sizeof want, "%.17g", expect_d[i][0]);
        CHECK_MSG(strcmp(doc.fields[r][0], want) == 0, want);
        errno = 0;
        long l = strtol(doc.fields[r][1], &end, 10);
        CHECK(errno == 0 && *end == '\0' && l == ints[i % 6]);
        CHECK_MSG(strcmp(doc.fields[r][2], texts[i % 10]) == 0, texts[i % 10]);
    }
    csv_free(&doc);
    /* plain text stays unquoted, special text is quoted */
    CHECK(strstr(text, ",plain,") != NULL);
    CHECK(strstr(text, ",\"with,comma\",") != NULL);
    CHECK(strstr(text, ",\"with \"\"quote\"\"\",") != NULL);
    CHECK(strstr(text, ",,") != NULL); /* empty text */
    free(text);

    /* mode of a new file: 0666 & ~umask (the test runs with umask 022) */
    struct stat sb;
    CHECK(stat(path, &sb) == 0 && (sb.st_mode & 0777) == 0644);
    CHECK(tu_count_entries(dir, NULL, 0) == 1);

    /* an empty table is a header line */
    ft_table *e = NULL;
    CHECK(ft_table_create(&e, 5, names5, types5) == FT_OK);
    tu_path(path, sizeof path, dir, "empty.csv");
    CHECK(ft_table_write_csv(e, path, err, sizeof err) == FT_OK);
    text = tu_read_file(path, NULL);
    CHECK(text && strcmp(text, "f_hz,wave,label,mu_re,decay_db_per_m\n") == 0);
    free(text);
    ft_table_destroy(e);
    ft_table_destroy(t);
}

static void test_nonfinite(const char *dir)
{
    const char *const names[] = {"f_hz", "mu_re", "mu_im"};
    const ft_column_type types[] = {FT_COL_DOUBLE, FT_COL_DOUBLE, FT_COL_DOUBLE};
    const double bad_values[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; ++k) {
        ft_table *t = NULL;
        CHECK(ft_table_create(&t, 3, names, types) == FT_OK);
        for (int r = 0; r < 5; ++r) {
            double dv[3] = {100.0 * r, r == 2 ? bad_values[k] : 0.5, 1.0};
            CHECK(ft_table_add_row(t, dv, NULL, NULL) == FT_OK);
        }
        char path[4096], err[512] = "";
        tu_path(path, sizeof path, dir, "bad.csv");
        CHECK(ft_table_write_csv(t, path, err, sizeof err) == FT_ERR_NUMERIC);
        CHECK_MSG(strstr(err, "'mu_re'") != NULL && strstr(err, "row 3") != NULL, err);
        CHECK(!tu_exists(path));
        CHECK(tu_count_entries(dir, NULL, 0) == 0);

        /* an existing file stays as it was */
        CHECK(tu_write_file(path, "old\n") == 0);
        CHECK(ft_table_write_csv(t, path, err, sizeof err) == FT_ERR_NUMERIC);
        char *text = tu_read_file(path, NULL);
        CHECK(text && strcmp(text, "old\n") == 0);
        free(text);
        CHECK(tu_count_entries(dir, NULL, 0) == 1);
        unlink(path);
        ft_table_destroy(t);
    }
    if (ftt_failed == 0)
        printf("non-finite refusal ok\n");
}

static void test_replace_and_errors(const char *dir)
{
    const char *const names[] = {"x"};
    const ft_column_type types[] = {FT_COL_INT};
    ft_table *t = NULL;
    CHECK(ft_table_create(&t, 1, names, types) == FT_OK);
    long one = 1;
    CHECK(ft_table_add_row(t, NULL, &one, NULL) == FT_OK);

    char path[4096], err[512] = "", list[1024];
    /* existing file replaced with 0644 & ~umask (its mode is not copied), nothing else left */
    tu_path(path, sizeof path, dir, "r.csv");
    CHECK(tu_write_file(path, "old content that is longer than the new one\n") == 0);
    CHECK(chmod(path, 0640) == 0);
    CHECK(ft_table_write_csv(t, path, err, sizeof err) == FT_OK);
    char *text = tu_read_file(path, NULL);
    CHECK(text && strcmp(text, "x\n1\n") == 0);
    free(text);
    CHECK(tu_has_new_file_mode(path));
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 1, list);
    unlink(path);

    /* missing folder: FT_ERR_IO with the system's reason, nothing created */
    tu_path(path, sizeof path, dir, "missing/sub/r.csv");
    err[0] = '\0';
    CHECK(ft_table_write_csv(t, path, err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "No such file or directory") != NULL && strstr(err, "r.csv"), err);
    CHECK(tu_count_entries(dir, NULL, 0) == 0);

    /* destination is a folder: the rename fails and the temporary is removed */
    tu_path(path, sizeof path, dir, "adir");
    CHECK(mkdir(path, 0755) == 0);
    CHECK(ft_table_write_csv(t, path, err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "rename") != NULL, err);
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 1, list);
    rmdir(path);

    /* bad arguments */
    CHECK(ft_table_write_csv(NULL, path, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft_table_write_csv(t, "", err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft_table_write_csv(t, NULL, NULL, 0) == FT_ERR_INVALID);
    ft_table_destroy(t);
}

/* The lines of the file at path as a line reader counts them, byte by byte: its newlines,
 * and one more for a last line without one (the report page's count, html.c). */
static uint64_t count_lines(const char *path)
{
    FILE *f = fopen(path, "rb");
    uint64_t n = 0;
    int c, last = '\n';
    while (f && (c = fgetc(f)) != EOF) {
        n += c == '\n';
        last = c;
    }
    if (f)
        fclose(f);
    return n + (last != '\n');
}

/* The newline count the atomic writer keeps for the page (ft__output_known_lines): texts
 * with and without a last newline, empty lines, a newline inside a quoted CSV field (one
 * row, two lines), lengths around the eight-byte steps of its count. */
static void test_known_lines(const char *dir)
{
    static const char *const texts[] = {"", "\n", "a", "a\n", "\n\n\n", "a\nb", "a\nb\n",
                                        "0123456\n", "01234567\n89", "\n0123456789abcdef\n\n",
                                        "x\"two\nlines\",y\n\n\n\n\n\n\n\n\n\nz"};
    char path[4096], err[512] = "";
    tu_path(path, sizeof path, dir, "lines.txt");
    const uint64_t expect[] = {0, 1, 1, 1, 3, 2, 2, 1, 2, 3, 12}; /* counted by hand */
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        CHECK_MSG(ft__output_write_text_atomic(path, texts[i], strlen(texts[i]), err,
                                               sizeof err) == FT_OK, err);
        struct stat st;
        uint64_t lines = 99;
        CHECK(stat(path, &st) == 0 && ft__output_known_lines(path, &st, &lines) == 1);
        CHECK_MSG(lines == count_lines(path) && lines == expect[i], texts[i]);
    }
    /* another file at the path since: not answered */
    FILE *f = fopen(path, "a");
    CHECK(f && fputc('\n', f) != EOF && fclose(f) == 0);
    struct stat st;
    uint64_t lines = 0;
    CHECK(stat(path, &st) == 0 && ft__output_known_lines(path, &st, &lines) == 0);
}

/* The digest taken while a table was written (atomic.c, run.json's files) is the SHA-256 of
 * the file read back: a table of 10,007 rows (0.8 MB: several of the writer's 256 kB buffers,
 * text cells with quotes and random doubles among them), written twice to the same path (the
 * second digest replaces the first). */
static void test_hash_while_written(const char *dir)
{
    static const char *const texts[] = {"a", "with,comma", "q\"uote", ""};
    ft_table *t = NULL;
    CHECK(ft_table_create(&t, 5, names5, types5) == FT_OK);
    uint64_t seed = 777;
    for (size_t r = 0; r < 10007 && t; ++r) {
        const double x = random_finite(&seed);
        double dv[5] = {x, 0, 0, (double)r * 0.37, -ldexp((double)(seed >> 11), -60)};
        long iv[5] = {0, (long)(seed >> 3) - (long)r, 0, 0, 0};
        const char *sv[5] = {NULL, NULL, texts[r % 4], NULL, NULL};
        CHECK(ft_table_add_row(t, dv, iv, sv) == FT_OK);
    }
    char path[4096], err[512] = "";
    tu_path(path, sizeof path, dir, "hashed.csv");
    for (int pass = 0; pass < 2 && t; pass++) {
        if (pass == 1) { /* a different table at the same path */
            const double dv[5] = {1.5, 0, 0, 2.5, 3.5};
            const long iv[5] = {0, 9, 0, 0, 0};
            const char *sv[5] = {NULL, NULL, "z", NULL, NULL};
            CHECK(ft_table_add_row(t, dv, iv, sv) == FT_OK);
        }
        CHECK_MSG(ft_table_write_csv(t, path, err, sizeof err) == FT_OK, err);
        struct stat st;
        char known[65] = "", read_back[65] = "";
        uint64_t size = 0;
        CHECK(stat(path, &st) == 0 && st.st_size > 700000);
        uint64_t lines = 0;
        CHECK(ft__output_known_lines(path, &st, &lines) == 1);
        CHECK(lines == count_lines(path) && lines == ft_table_rows(t) + 1);
        CHECK(ft__output_known_lines(path, &st, &lines) == 1); /* asked again */
        CHECK(ft__output_known_hash(path, &st, known) == 1);
        CHECK(ft__sha256_file(AT_FDCWD, path, read_back, &size) == 0 &&
              size == (uint64_t)st.st_size);
        CHECK_MSG(strcmp(known, read_back) == 0, path);
        CHECK(ft__output_known_hash(path, &st, known) == 0); /* given once */
    }
    /* a file that is no longer the one hashed (another inode at the path) is not answered */
    CHECK_MSG(ft_table_write_csv(t, path, err, sizeof err) == FT_OK, err);
    char copy[4096], known[65];
    tu_path(copy, sizeof copy, dir, "hashed.copy");
    struct stat st;
    CHECK(rename(path, copy) == 0 && link(copy, path) == 0 && unlink(copy) == 0);
    CHECK(stat(path, &st) == 0 && ft__output_known_hash(path, &st, known) == 1);
    CHECK_MSG(ft_table_write_csv(t, path, err, sizeof err) == FT_OK, err);
    FILE *f = fopen(path, "a"); /* the same inode, written to since: its size changes */
    CHECK(f && fputc('9', f) != EOF && fclose(f) == 0);
    CHECK(stat(path, &st) == 0 && ft__output_known_hash(path, &st, known) == 0);
    ft_table_destroy(t);
}

int main(void)
{
    umask(022);
    char dir[4096];
    tu_mkdtemp(dir, sizeof dir, "table");
    test_api();
    test_round_trip(dir);
    test_hash_while_written(dir);
    test_known_lines(dir);
    tu_rmtree(dir);
    tu_mkdtemp(dir, sizeof dir, "table");
    test_nonfinite(dir);
    test_replace_and_errors(dir);
    tu_rmtree(dir);
    return ftt_summary("test_table");
}
