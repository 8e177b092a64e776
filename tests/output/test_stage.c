/* tests/output — commit sets: nothing visible before commit, everything after; abort and
 * part-way failure leave no new result file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "floqtrack/table.h"
#include "output/output.h"
#include "testutil.h"

static ft_table *make_table(double bad)
{
    const char *const names[] = {"f_hz", "wave", "kind"};
    const ft_column_type types[] = {FT_COL_DOUBLE, FT_COL_INT, FT_COL_TEXT};
    ft_table *t = NULL;
    if (ft_table_create(&t, 3, names, types) != FT_OK)
        return NULL;
    for (int r = 0; r < 3; ++r) {
        double dv[3] = {r == 1 ? bad : 10.0 * r, 0, 0};
        long iv[3] = {0, r + 1, 0};
        const char *sv[3] = {NULL, NULL, "stop"};
        ft_table_add_row(t, dv, iv, sv);
    }
    return t;
}

/* Whether every entry of dir has a name starting with one of the given prefixes followed by
 * a '.' and six characters (a temporary). */
static int only_temporaries(const char *dir, int expected)
{
    char list[2048];
    int n = tu_count_entries(dir, list, sizeof list);
    if (n != expected)
        return 0;
    char *save = NULL;
    for (char *tok = strtok_r(list, "|", &save); tok; tok = strtok_r(NULL, "|", &save)) {
        char *dot = strrchr(tok, '.');
        if (!dot || strlen(dot) != 7)
            return 0;
    }
    return 1;
}

static void test_commit(const char *dir)
{
    char err[512] = "", path[4096];
    ft_table *t = make_table(10.0);
    ft__stage *s = ft__stage_create(dir);
    CHECK(s != NULL);
    /* an old result file is replaced only at commit */
    tu_path(path, sizeof path, dir, "run.json");
    CHECK(tu_write_file(path, "old\n") == 0);

    CHECK_MSG(ft__stage_table(s, "bands.csv", t, err, sizeof err) == FT_OK, err);
    CHECK_MSG(ft__stage_text(s, "run.json", "{}\n", 3, err, sizeof err) == FT_OK, err);
    CHECK(ft__stage_count(s) == 2);
    tu_path(path, sizeof path, dir, "bands.csv");
    CHECK(!tu_exists(path));
    tu_path(path, sizeof path, dir, "run.json");
    char *text = tu_read_file(path, NULL);
    CHECK(text && strcmp(text, "old\n") == 0);
    free(text);
    CHECK(tu_count_entries(dir, NULL, 0) == 3); /* old run.json + 2 temporaries */

    /* staging rules */
    CHECK(ft__stage_text(s, "run.json", "x", 1, err, sizeof err) == FT_ERR_INVALID);
    CHECK_MSG(strstr(err, "twice") != NULL, err);
    CHECK(ft__stage_text(s, "a/b", "x", 1, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__stage_text(s, "..", "x", 1, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__stage_text(s, "", "x", 1, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__stage_table(s, "t.csv", NULL, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__stage_count(s) == 2);

    CHECK_MSG(ft__stage_commit(s, err, sizeof err) == FT_OK, err);
    text = tu_read_file(path, NULL);
    CHECK(text && strcmp(text, "{}\n") == 0);
    free(text);
    tu_path(path, sizeof path, dir, "bands.csv");
    text = tu_read_file(path, NULL);
    CHECK(text && strcmp(text, "f_hz,wave,kind\n0,1,stop\n10,2,stop\n20,3,stop\n") == 0);
    free(text);
    char list[1024];
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 2, list);

    /* a committed stage is spent */
    CHECK(ft__stage_commit(s, err, sizeof err) == FT_ERR_INVALID);
    CHECK(ft__stage_text(s, "more.txt", "x", 1, err, sizeof err) == FT_ERR_INVALID);
    ft__stage_destroy(s);
    CHECK(tu_count_entries(dir, NULL, 0) == 2);
    ft_table_destroy(t);
}

static void test_abort(const char *dir)
{
    char err[512] = "";
    ft_table *t = make_table(1.0);
    ft__stage *s = ft__stage_create(dir);
    CHECK(ft__stage_table(s, "bands.csv", t, err, sizeof err) == FT_OK);
    CHECK(ft__stage_text(s, "run.json", "{}", 2, err, sizeof err) == FT_OK);
    CHECK(only_temporaries(dir, 2));
    ft__stage_destroy(s); /* no commit: nothing stays */
    CHECK(tu_count_entries(dir, NULL, 0) == 0);
    ft_table_destroy(t);
    ft__stage_destroy(NULL);
}

static void test_failure_part_way(const char *dir)
{
    char err[512] = "";
    ft_table *good = make_table(1.0);
    ft_table *bad = make_table(NAN);
    ft__stage *s = ft__stage_create(dir);
    CHECK(ft__stage_table(s, "bands.csv", good, err, sizeof err) == FT_OK);
    CHECK(ft__stage_table(s, "band_edges.csv", bad, err, sizeof err) == FT_ERR_NUMERIC);
    CHECK_MSG(strstr(err, "band_edges.csv") && strstr(err, "'f_hz'") && strstr(err, "row 2"),
              err);
    CHECK(ft__stage_count(s) == 1);
    CHECK(only_temporaries(dir, 1));
    /* the caller gives up: destroy without commit */
    ft__stage_destroy(s);
    CHECK(tu_count_entries(dir, NULL, 0) == 0);

    /* staging into a folder that does not exist fails cleanly */
    char missing[4096];
    tu_path(missing, sizeof missing, dir, "no/such");
    s = ft__stage_create(missing);
    CHECK(s != NULL);
    CHECK(ft__stage_table(s, "bands.csv", good, err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "No such file or directory") != NULL, err);
    CHECK(ft__stage_count(s) == 0);
    CHECK(ft__stage_commit(s, err, sizeof err) == FT_OK); /* empty commit */
    ft__stage_destroy(s);
    CHECK(tu_count_entries(dir, NULL, 0) == 0);

    CHECK(ft__stage_create(NULL) == NULL && ft__stage_create("") == NULL);
    ft_table_destroy(good);
    ft_table_destroy(bad);
}

static void test_rename_failure(const char *dir)
{
    char err[512] = "", path[4096], list[1024];
    ft__stage *s = ft__stage_create(dir);
    CHECK(ft__stage_text(s, "a.txt", "a", 1, err, sizeof err) == FT_OK);
    CHECK(ft__stage_text(s, "b.txt", "b", 1, err, sizeof err) == FT_OK);
    CHECK(ft__stage_text(s, "c.txt", "c", 1, err, sizeof err) == FT_OK);
    /* something external puts a folder where b.txt should go */
    tu_path(path, sizeof path, dir, "b.txt");
    CHECK(mkdir(path, 0755) == 0);
    CHECK(ft__stage_commit(s, err, sizeof err) == FT_ERR_IO);
    CHECK_MSG(strstr(err, "b.txt") && strstr(err, "1 of 3"), err);
    ft__stage_destroy(s);
    /* a.txt was in place already; b's and c's temporaries are gone */
    CHECK_MSG(tu_count_entries(dir, list, sizeof list) == 2, list);
    tu_path(path, sizeof path, dir, "a.txt");
    CHECK(tu_exists(path));
    tu_path(path, sizeof path, dir, "b.txt");
    rmdir(path);
    tu_path(path, sizeof path, dir, "a.txt");
    unlink(path);
}

int main(void)
{
    umask(022);
    char dir[4096];
    tu_mkdtemp(dir, sizeof dir, "stage");
    test_commit(dir);
    tu_rmtree(dir);
    tu_mkdtemp(dir, sizeof dir, "stage");
    test_abort(dir);
    test_failure_part_way(dir);
    test_rename_failure(dir);
    tu_rmtree(dir);
    return ftt_summary("test_stage");
}
