/* floqtrack — the command-line tool: where a run's results come from (run.json's provenance
 * section) and what it wrote (every file with its size and SHA-256).
 *
 * The revision is the git description of the source tree the tool was built from (meson's
 * vcs_tag at build time: cli/ft_revision.h), or the version where the build had no git. */
#include <cholmod.h>
#include <fcntl.h>
#include <dirent.h>
#include <gsl/gsl_version.h>
#include <json-c/json.h>
#include <libfyaml.h>
#include <nlopt.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include "output/ft_revision.h"
#include "output/output.h"
#include "output/present.h"

/* LAPACK's own version (Fortran: every argument by reference). */
extern void ilaver_(int *major, int *minor, int *patch);

static void add_str(struct json_object *o, const char *key, const char *v)
{
    json_object_object_add(o, key, json_object_new_string(v ? v : ""));
}

static struct json_object *libraries(void)
{
    struct json_object *l = json_object_new_object();
    char v[64];
    add_str(l, "json-c", json_c_version());
    add_str(l, "libfyaml", fy_library_version());
    add_str(l, "gsl", gsl_version);
    int a = 0, b = 0, c = 0;
    nlopt_version(&a, &b, &c);
    snprintf(v, sizeof v, "%d.%d.%d", a, b, c);
    add_str(l, "nlopt", v);
    int cv[3] = {0, 0, 0};
    cholmod_version(cv);
    snprintf(v, sizeof v, "%d.%d.%d", cv[0], cv[1], cv[2]);
    add_str(l, "cholmod", v);
    ilaver_(&a, &b, &c);
    snprintf(v, sizeof v, "%d.%d.%d", a, b, c);
    add_str(l, "lapack", v);
    return l;
}

/* gnuplot's version, asked once per process (every case folder's run.json names it). */
static char gnuplot_version[128];
static int gnuplot_asked;
static pthread_mutex_t gnuplot_lock = PTHREAD_MUTEX_INITIALIZER;

static void gnuplot_text(char *buf, size_t len)
{
    pthread_mutex_lock(&gnuplot_lock);
    if (!gnuplot_asked) {
        if (ft__plot_gnuplot_version(gnuplot_version, sizeof gnuplot_version) != FT_OK)
            snprintf(gnuplot_version, sizeof gnuplot_version, "%s", "not found");
        gnuplot_asked = 1;
    }
    snprintf(buf, len, "%s", gnuplot_version);
    pthread_mutex_unlock(&gnuplot_lock);
}

struct json_object *ft__provenance(const ft_batch_options *o, int plots)
{
    struct json_object *p = json_object_new_object();
    add_str(p, "revision", FT_REVISION);
    add_str(p, "version", ft_version());
    char date[64];
    const time_t now = time(NULL);
    struct tm tm;
    if (gmtime_r(&now, &tm))
        strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    else
        snprintf(date, sizeof date, "unknown");
    add_str(p, "date", date);
    struct json_object *cmd = json_object_new_array();
    for (int i = 0; o && i < o->argc; i++)
        json_object_array_add(cmd, json_object_new_string(o->argv[i]));
    json_object_object_add(p, "command_line", cmd);
    char cwd[4096];
    add_str(p, "working_directory", getcwd(cwd, sizeof cwd) ? cwd : "");
    struct utsname u;
    struct json_object *host = json_object_new_object();
    if (uname(&u) == 0) {
        add_str(host, "name", u.nodename);
        add_str(host, "system", u.sysname);
        add_str(host, "release", u.release);
        add_str(host, "machine", u.machine);
    }
    json_object_object_add(p, "host", host);
    json_object_object_add(p, "libraries", libraries());
    if (plots) {
        char g[128];
        gnuplot_text(g, sizeof g);
        add_str(p, "gnuplot", g);
    }
    return p;
}

/* ---- the files of a folder ---------------------------------------------------------------- */

/* The files of folder fd (path rel below dir) into a. A file's digest is the one taken as it
 * was written where there is one (ft__output_known_hash), else it is read back. */
static void list(int fd, const char *dir, const char *rel, struct json_object *a, int depth)
{
    const int dfd = dup(fd);
    DIR *d = dfd >= 0 ? fdopendir(dfd) : NULL;
    if (!d) {
        if (dfd >= 0)
            close(dfd);
        return;
    }
    rewinddir(d);
    /* in name order, so that run.json does not depend on the file system's order */
    struct dirent **names = NULL;
    size_t n = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || (depth == 0 && !strcmp(e->d_name, "run.json")))
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 32;
            struct dirent **g = realloc(names, cap * sizeof *names);
            if (!g)
                break;
            names = g;
        }
        names[n] = malloc(sizeof *e);
        if (!names[n])
            break;
        memcpy(names[n++], e, sizeof *e);
    }
    closedir(d);
    for (size_t i = 1; i < n; i++) /* insertion sort: a folder holds few files */
        for (size_t j = i; j > 0 && strcmp(names[j - 1]->d_name, names[j]->d_name) > 0; j--) {
            struct dirent *t = names[j];
            names[j] = names[j - 1];
            names[j - 1] = t;
        }
    for (size_t i = 0; i < n; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s%s%.400s", rel, rel[0] ? "/" : "", names[i]->d_name);
        struct stat st;
        if (fstatat(fd, names[i]->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(st.st_mode)) {
            const int sub = openat(fd, names[i]->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
            if (sub >= 0 && depth < 4)
                list(sub, dir, path, a, depth + 1);
            if (sub >= 0)
                close(sub);
        } else if (S_ISREG(st.st_mode)) {
            char hex[65];
            uint64_t size = 0;
            char full[2100];
            snprintf(full, sizeof full, "%.1000s/%s", dir, path);
            const int known = ft__output_known_hash(full, &st, hex);
            if (known)
                size = (uint64_t)st.st_size;
            if (known || ft__sha256_file(fd, names[i]->d_name, hex, &size) == 0) {
                struct json_object *f = json_object_new_object();
                add_str(f, "path", path);
                json_object_object_add(f, "size", json_object_new_int64((int64_t)size));
                add_str(f, "sha256", hex);
                json_object_array_add(a, f);
            }
        }
        free(names[i]);
    }
    free(names);
}

struct json_object *ft__files_json(const char *dir)
{
    struct json_object *a = json_object_new_array();
    const int fd = open(dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
    if (fd >= 0) {
        list(fd, dir, "", a, 0);
        close(fd);
    }
    return a;
}
