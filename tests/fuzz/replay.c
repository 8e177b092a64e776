/* tests/fuzz — a stand-in for libFuzzer's main where the compiler has no libFuzzer (gcc): runs
 * every file named on the command line (or every file of every folder named) once through
 * LLVMFuzzerTestOneInput, so the seed corpus and every input a fuzz run has found are checked
 * in every build. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static size_t n_run;

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: cannot read %s\n", path);
        return 1;
    }
    uint8_t *buf = NULL;
    size_t used = 0, cap = 0;
    for (;;) {
        if (used == cap) {
            cap = cap ? 2 * cap : 4096;
            uint8_t *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(f);
                return 1;
            }
            buf = nb;
        }
        const size_t got = fread(buf + used, 1, cap - used, f);
        if (got == 0)
            break;
        used += got;
    }
    fclose(f);
    /* libFuzzer hands over a copy of exactly size bytes; so does this */
    uint8_t *exact = malloc(used ? used : 1);
    if (!exact) {
        free(buf);
        return 1;
    }
    if (used)
        memcpy(exact, buf, used);
    free(buf);
    LLVMFuzzerTestOneInput(exact, used);
    free(exact);
    n_run++;
    return 0;
}

static int run_path(const char *path)
{
    struct stat sb;
    if (stat(path, &sb) != 0) {
        fprintf(stderr, "replay: no such file or folder %s\n", path);
        return 1;
    }
    if (!S_ISDIR(sb.st_mode))
        return run_file(path);
    DIR *d = opendir(path);
    if (!d)
        return 1;
    int rc = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char sub[4096];
        snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        rc |= run_path(sub);
    }
    closedir(d);
    return rc;
}

int main(int argc, char **argv)
{
    int rc = 0;
    for (int i = 1; i < argc; i++)
        rc |= run_path(argv[i]);
    printf("replay: %zu inputs, no crash\n", n_run);
    return rc;
}
