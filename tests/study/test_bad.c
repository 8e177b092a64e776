/* tests/study — the bad-input corpus: every file in bad/ must fail with the diagnostic its
 * first line announces.
 *
 * Usage: test_study_bad BAD_DIR. Each file starts with
 *     # expect: LINE:COL: key.path: substring of the message
 * (no "key.path: " part when the diagnostic has no path; a path never holds a space). The
 * test loads the file and compares line, column and path exactly, and looks for the
 * substring in the message.
 */
#include <ctype.h>
#include <dirent.h>

#include "study_test.h"

typedef struct expect {
    int line, column;
    char path[256];
    char substring[512];
} expect;

static int read_expect(const char *file, expect *ex)
{
    char first[1024], *p, *colon;
    FILE *fp = fopen(file, "r");
    if (!fp)
        return -1;
    if (!fgets(first, sizeof first, fp)) {
        fclose(fp);
        return -1;
    }
    fclose(fp);
    first[strcspn(first, "\n")] = '\0';
    if (strncmp(first, "# expect: ", 10) != 0)
        return -1;
    p = first + 10;
    if (sscanf(p, "%d:%d: ", &ex->line, &ex->column) != 2)
        return -1;
    p = strstr(p, ": ");
    if (!p)
        return -1;
    p += 2;
    colon = strstr(p, ": ");
    ex->path[0] = '\0';
    if (colon && memchr(p, ' ', (size_t)(colon - p)) == NULL) {
        snprintf(ex->path, sizeof ex->path, "%.*s", (int)(colon - p), p);
        p = colon + 2;
    }
    snprintf(ex->substring, sizeof ex->substring, "%s", p);
    return 0;
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void check_file(const char *path)
{
    expect ex;
    ft_study_set set;
    ft_diag d;
    ft_status st;
    char line[2048], prefix[1400];
    int before = ftt_failed;

    if (read_expect(path, &ex) != 0) {
        fprintf(stderr, "%s: no '# expect: LINE:COL: path: message' first line\n", path);
        ftt_count(0);
        return;
    }
    st = ft_study_load(path, NULL, 0, &set, &d);
    CHECK(st == FT_ERR_STUDY);
    /* A failed load leaves nothing behind to free or to use by mistake. */
    CHECK(set.n_cases == 0 && set.cases == NULL && set.path == NULL);
    CHECK_STR(d.file, path);
    CHECK(d.line == ex.line);
    CHECK(d.column == ex.column);
    CHECK_STR(d.path, ex.path);
    CHECK(strstr(d.message, ex.substring) != NULL);
    CHECK(d.message[0] && !isupper((unsigned char)d.message[0]));
    CHECK(strchr(d.message, '\n') == NULL);

    ft_diag_format(&d, line, sizeof line);
    if (ex.path[0])
        snprintf(prefix, sizeof prefix, "%s:%d:%d: %s: ", path, ex.line, ex.column, ex.path);
    else
        snprintf(prefix, sizeof prefix, "%s:%d:%d: ", path, ex.line, ex.column);
    CHECK(strncmp(line, prefix, strlen(prefix)) == 0);

    if (ftt_failed != before) {
        fprintf(stderr, "  in %s (expected %d:%d: %s: ...%s...)\n", path, ex.line, ex.column,
                ex.path, ex.substring);
        st_print_diag(&d);
    }
    ft_study_set_free(&set);
}

int main(int argc, char **argv)
{
    DIR *dir;
    struct dirent *e;
    char **names = NULL;
    size_t n = 0, cap = 0;

    if (argc != 2) {
        fprintf(stderr, "usage: %s BAD_DIR\n", argv[0]);
        return 2;
    }
    dir = opendir(argv[1]);
    if (!dir) {
        perror(argv[1]);
        return 1;
    }
    while ((e = readdir(dir)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".yaml") != 0)
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            names = realloc(names, cap * sizeof *names);
            if (!names)
                return 1;
        }
        names[n] = malloc(strlen(argv[1]) + len + 2);
        if (!names[n])
            return 1;
        sprintf(names[n], "%s/%s", argv[1], e->d_name);
        n++;
    }
    closedir(dir);
    if (n)
        qsort(names, n, sizeof *names, cmp_names);
    CHECK(n >= 16);
    for (size_t i = 0; i < n; i++) {
        check_file(names[i]);
        free(names[i]);
    }
    free(names);
    printf("checked %zu bad studies\n", n);
    return ftt_summary("study_bad");
}
