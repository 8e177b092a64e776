/* floqtrack — rendering the gnuplot scripts in plots/ to PNG and SVG.
 *
 * gnuplot is run with fork(2) + execve(2) on the executable found on PATH (the search execvp
 * would do, done by hand so that the child gets a prepared environment), never through a shell.
 *
 * How values reach the script. The user-controlled strings (the output folder, the temporary
 * output file and the title) are never put into gnuplot's command language: they are passed
 * as environment variables FT_PLOT_DIR, FT_PLOT_OUTFILE and FT_PLOT_TITLE, and a fixed -e
 * prologue assigns them to the script's variables:
 *
 *     dir = system('printenv FT_PLOT_DIR'); term = 'png'; outfile = ...; title = ...
 *
 * and so are the scripts' folder (plotdir, where the shared style.gp is) and any further
 * variables a caller names (ft__plot_render_vars: FT_PLOT_VAR_<name>, assigned to <name>).
 *
 * system() runs the constant command "printenv NAME" and returns its output as a string
 * value, so quotes, semicolons, backquotes or newlines in a title stay plain characters (the
 * scripts also draw the title with "noenhanced", so '_' or '^' are not taken as markup).
 * Escaping into a gnuplot string literal would also work but depends on gnuplot's quoting
 * rules being applied exactly right; the environment has no quoting rules at all.
 *
 * Everything the child needs (argv, envp, paths) is built before fork, so the child only
 * calls async-signal-safe functions (open, dup2, execve, write, _exit).
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ft_config.h"
#include "output/output.h"

extern char **environ;

const char *ft__plot_scripts_dir(void)
{
    const char *env = getenv("FLOQTRACK_PLOTS_DIR");
    if (env && env[0] != '\0')
        return env;
    struct stat st;
    if (stat(FT_SOURCE_PLOTS_DIR, &st) == 0 && S_ISDIR(st.st_mode))
        return FT_SOURCE_PLOTS_DIR;
    return FT_INSTALL_PLOTS_DIR;
}

static char *join3(const char *a, const char *b, const char *c)
{
    size_t la = strlen(a), lb = strlen(b), lc = strlen(c);
    char *s = malloc(la + lb + lc + 1);
    if (!s)
        return NULL;
    memcpy(s, a, la);
    memcpy(s + la, b, lb);
    memcpy(s + la + lb, c, lc + 1);
    return s;
}

static int is_executable_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) && access(path, X_OK) == 0;
}

/* Full path of gnuplot on PATH (malloc'd) or NULL. An empty PATH entry means ".". */
static char *find_gnuplot(void)
{
    const char *path = getenv("PATH");
    if (!path)
        path = "/usr/local/bin:/usr/bin:/bin";
    const char *p = path;
    for (;;) {
        const char *end = strchr(p, ':');
        size_t n = end ? (size_t)(end - p) : strlen(p);
        char *entry = malloc(n + 2);
        if (!entry)
            return NULL;
        if (n == 0) {
            memcpy(entry, ".", 2);
        } else {
            memcpy(entry, p, n);
            entry[n] = '\0';
        }
        char *cand = join3(entry, "/", "gnuplot");
        free(entry);
        if (!cand)
            return NULL;
        if (is_executable_file(cand))
            return cand;
        free(cand);
        if (!end)
            return NULL;
        p = end + 1;
    }
}

/* environ without FT_PLOT_* entries, plus the given ones (NULL-terminated, malloc'd array;
 * the strings are borrowed except the extras, which the caller owns). */
static char **make_envp(char *const *extra, size_t n_extra)
{
    size_t n = 0;
    for (char **e = environ; e && *e; ++e)
        ++n;
    char **envp = malloc((n + n_extra + 1) * sizeof *envp);
    if (!envp)
        return NULL;
    size_t k = 0;
    for (char **e = environ; e && *e; ++e)
        if (strncmp(*e, "FT_PLOT_", 8) != 0)
            envp[k++] = *e;
    for (size_t i = 0; i < n_extra; ++i)
        envp[k++] = extra[i];
    envp[k] = NULL;
    return envp;
}

/* The line of gnuplot's stderr worth reporting: the first non-empty line that is not a
 * warning, else the first non-empty line. Written into out. */
static void pick_message(const char *text, char *out, size_t outlen)
{
    const char *first = NULL, *chosen = NULL;
    size_t first_n = 0, chosen_n = 0;
    const char *p = text;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        while (n > 0 && (p[n - 1] == '\r' || p[n - 1] == ' '))
            --n;
        if (n > 0) {
            if (!first) {
                first = p;
                first_n = n;
            }
            int warning = 0;
            for (size_t i = 0; i + 8 <= n; ++i)
                if (memcmp(p + i, "warning:", 8) == 0)
                    warning = 1;
            if (!warning) {
                chosen = p;
                chosen_n = n;
                break;
            }
        }
        if (!nl)
            break;
        p = nl + 1;
    }
    if (!chosen) {
        chosen = first;
        chosen_n = first_n;
    }
    if (!chosen)
        snprintf(out, outlen, "(no message)");
    else
        snprintf(out, outlen, "%.*s", (int)(chosen_n > 400 ? 400 : chosen_n), chosen);
}

/* Run gnuplot once, rendering to outfile; FT_OK, or an error with its message in err. */
static ft_status run_gnuplot(const char *gnuplot, const char *script, const char *dir,
                             const char *title, const ft__plot_var *vars, size_t n_vars,
                             const char *term, const char *outfile, char *err, size_t errlen)
{
    char eb[128];
    /* the fixed part, then one "; NAME = system('printenv FT_PLOT_VAR_NAME')" per variable
     * (names are checked identifiers of at most FT_PLOT_VAR_NAME_MAX characters) */
    char prologue[512 + FT_PLOT_MAX_VARS * (2 * FT_PLOT_VAR_NAME_MAX + 48)];
    int pn = snprintf(prologue, sizeof prologue,
                      "dir = system('printenv FT_PLOT_DIR'); term = '%s'; "
                      "outfile = system('printenv FT_PLOT_OUTFILE'); "
                      "plotdir = system('printenv FT_PLOT_SCRIPTS')%s",
                      term, title ? "; title = system('printenv FT_PLOT_TITLE')" : "");
    for (size_t i = 0; i < n_vars && pn > 0 && (size_t)pn < sizeof prologue; i++)
        pn += snprintf(prologue + pn, sizeof prologue - (size_t)pn,
                       "; %s = system('printenv FT_PLOT_VAR_%s')", vars[i].name, vars[i].name);

    char *extra[4 + FT_PLOT_MAX_VARS] = {join3("FT_PLOT_DIR", "=", dir),
                                         join3("FT_PLOT_OUTFILE", "=", outfile),
                                         join3("FT_PLOT_SCRIPTS", "=", ft__plot_scripts_dir()),
                                         title ? join3("FT_PLOT_TITLE", "=", title) : NULL};
    size_t n_extra = title ? 4 : 3;
    int extra_ok = extra[0] && extra[1] && extra[2] && (!title || extra[3]);
    for (size_t i = 0; i < n_vars; i++) {
        char name[FT_PLOT_VAR_NAME_MAX + 16];
        snprintf(name, sizeof name, "FT_PLOT_VAR_%s", vars[i].name);
        extra[n_extra] = join3(name, "=", vars[i].value);
        extra_ok &= extra[n_extra++] != NULL;
    }
    /* A relative script path is passed as "./path": a name starting with '-' would be read as
     * an option, one starting with '<' as a command. */
    char *script_arg = script[0] == '/' ? join3(script, "", "") : join3("./", script, "");
    char **envp = NULL;
    ft_status st = FT_OK;
    int pfd[2] = {-1, -1};
    int devnull = -1;

    if (!extra_ok || !script_arg) {
        ft__output_seterr(err, errlen, "out of memory");
        st = FT_ERR_NOMEM;
        goto done;
    }
    envp = make_envp(extra, n_extra);
    if (!envp) {
        ft__output_seterr(err, errlen, "out of memory");
        st = FT_ERR_NOMEM;
        goto done;
    }
    devnull = open("/dev/null", O_RDWR);
    if (devnull < 0 || pipe(pfd) != 0) {
        ft__output_seterr(err, errlen, "cannot start gnuplot: %s",
                         strerror_r(errno, eb, sizeof eb) == 0 ? eb : "error");
        st = FT_ERR_IO;
        goto done;
    }
    (void)fcntl(pfd[0], F_SETFD, FD_CLOEXEC);
    (void)fcntl(pfd[1], F_SETFD, FD_CLOEXEC);
    (void)fcntl(devnull, F_SETFD, FD_CLOEXEC);

    char *argv[] = {(char *)"gnuplot", (char *)"-e", prologue, script_arg, NULL};
    pid_t pid = fork();
    if (pid < 0) {
        ft__output_seterr(err, errlen, "cannot start gnuplot: fork: %s",
                         strerror_r(errno, eb, sizeof eb) == 0 ? eb : "error");
        st = FT_ERR_IO;
        goto done;
    }
    if (pid == 0) {
        /* child: stdin and stdout from/to /dev/null, stderr into the pipe */
        if (dup2(devnull, 0) < 0 || dup2(devnull, 1) < 0 || dup2(pfd[1], 2) < 0)
            _exit(127);
        execve(gnuplot, argv, envp);
        static const char msg[] = "floqtrack: cannot execute gnuplot\n";
        ssize_t w = write(2, msg, sizeof msg - 1);
        (void)w;
        _exit(127);
    }
    close(pfd[1]);
    pfd[1] = -1;

    /* Keep the first 8 KiB of stderr, drain the rest. */
    char text[8192];
    size_t len = 0;
    for (;;) {
        char chunk[4096];
        ssize_t r = read(pfd[0], chunk, sizeof chunk);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        size_t take = (size_t)r;
        if (take > sizeof text - 1 - len)
            take = sizeof text - 1 - len;
        memcpy(text + len, chunk, take);
        len += take;
    }
    text[len] = '\0';

    int wstatus = 0;
    pid_t w;
    do {
        w = waitpid(pid, &wstatus, 0);
    } while (w < 0 && errno == EINTR);
    if (w < 0) {
        ft__output_seterr(err, errlen, "gnuplot (%s): waitpid: %s", term,
                         strerror_r(errno, eb, sizeof eb) == 0 ? eb : "error");
        st = FT_ERR_IO;
        goto done;
    }
    char line[512];
    pick_message(text, line, sizeof line);
    if (WIFSIGNALED(wstatus)) {
        ft__output_seterr(err, errlen, "gnuplot (%s) killed by signal %d rendering '%s'", term,
                         WTERMSIG(wstatus), script);
        st = FT_ERR_IO;
    } else if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
        ft__output_seterr(err, errlen, "gnuplot (%s) failed rendering '%s': %s", term, script,
                         line);
        st = FT_ERR_IO;
    } else {
        struct stat sb;
        if (stat(outfile, &sb) != 0 || sb.st_size == 0) {
            ft__output_seterr(err, errlen, "gnuplot (%s) wrote no image rendering '%s': %s",
                             term, script, line);
            st = FT_ERR_IO;
        }
    }

done:
    if (pfd[0] >= 0)
        close(pfd[0]);
    if (pfd[1] >= 0)
        close(pfd[1]);
    if (devnull >= 0)
        close(devnull);
    free(envp);
    for (size_t i = 0; i < n_extra; ++i)
        free(extra[i]);
    free(script_arg);
    return st;
}

/* fsync a finished image before it is renamed into place. */
static ft_status sync_file(const char *path, char *err, size_t errlen)
{
    char eb[128];
    int fd = open(path, O_RDONLY);
    if (fd < 0 || fsync(fd) != 0) {
        int e = errno;
        if (fd >= 0)
            close(fd);
        ft__output_seterr(err, errlen, "cannot sync '%s': %s", path,
                         strerror_r(e, eb, sizeof eb) == 0 ? eb : "error");
        return FT_ERR_IO;
    }
    close(fd);
    return FT_OK;
}

/* A variable name the prologue can assign: a letter, then letters, digits or '_'. */
static int valid_var_name(const char *s)
{
    size_t n = 0;
    if (!s || !((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z')))
        return 0;
    for (; s[n]; n++)
        if (!((s[n] >= 'a' && s[n] <= 'z') || (s[n] >= 'A' && s[n] <= 'Z') ||
              (s[n] >= '0' && s[n] <= '9') || s[n] == '_'))
            return 0;
    return n <= FT_PLOT_VAR_NAME_MAX;
}

ft_status ft__plot_render(const char *script, const char *dir, const char *title,
                         const char *basename, char *err, size_t errlen)
{
    return ft__plot_render_vars(script, dir, title, NULL, 0, basename, err, errlen);
}

ft_status ft__plot_render_vars(const char *script, const char *dir, const char *title,
                              const ft__plot_var *vars, size_t n_vars, const char *basename,
                              char *err, size_t errlen)
{
    int vars_ok = n_vars <= FT_PLOT_MAX_VARS && (vars || n_vars == 0);
    for (size_t i = 0; vars_ok && i < n_vars; i++)
        vars_ok = valid_var_name(vars[i].name) && vars[i].value;
    if (!script || !script[0] || !dir || !dir[0] || !basename || !basename[0] ||
        strchr(basename, '/') || !vars_ok) {
        ft__output_seterr(err, errlen, "ft__plot_render: invalid argument");
        return FT_ERR_INVALID;
    }
    char *script_path =
        strchr(script, '/') ? join3(script, "", "") : join3(ft__plot_scripts_dir(), "/", script);
    if (!script_path) {
        ft__output_seterr(err, errlen, "out of memory");
        return FT_ERR_NOMEM;
    }
    if (access(script_path, R_OK) != 0) {
        char eb[128];
        ft__output_seterr(err, errlen, "plot script '%s': %s", script_path,
                         strerror_r(errno, eb, sizeof eb) == 0 ? eb : "error");
        free(script_path);
        return FT_ERR_INVALID;
    }
    char *gnuplot = find_gnuplot();
    if (!gnuplot) {
        ft__output_seterr(err, errlen,
                         "gnuplot not found on PATH: plots not drawn (install gnuplot, e.g. "
                         "the Debian package gnuplot-nox, to draw them)");
        free(script_path);
        return FT_ERR_UNSUPPORTED;
    }

    /* gnuplot reads a file name starting with '<' as a command to run (and an output name
     * starting with '|' likewise), so a relative folder is always passed as "./dir". */
    char *dir_arg = dir[0] == '/' ? join3(dir, "", "") : join3("./", dir, "");
    if (!dir_arg) {
        free(gnuplot);
        free(script_path);
        ft__output_seterr(err, errlen, "out of memory");
        return FT_ERR_NOMEM;
    }
    static const char *const terms[2] = {"png", "svg"};
    char *finals[2] = {NULL, NULL};
    char *tmps[2] = {NULL, NULL};
    ft_status st = FT_OK;
    for (int i = 0; i < 2 && st == FT_OK; ++i) {
        char *stem = join3(dir_arg, "/", basename);
        finals[i] = stem ? join3(stem, ".", terms[i]) : NULL;
        free(stem);
        if (!finals[i]) {
            ft__output_seterr(err, errlen, "out of memory");
            st = FT_ERR_NOMEM;
            break;
        }
        int fd;
        st = ft__output_make_temp(finals[i], &tmps[i], &fd, err, errlen);
        if (st != FT_OK)
            break;
        close(fd);
        st = run_gnuplot(gnuplot, script_path, dir_arg, title, vars, n_vars, terms[i], tmps[i],
                         err, errlen);
        /* gnuplot exits 0 when a write fails: the image is checked before it is kept */
        if (st == FT_OK)
            st = ft__plot_verify(tmps[i], err, errlen);
        /* a plot cut short by a full disk (probed while the cut file still holds its blocks):
         * an I/O failure of the output, said as such */
        if (st != FT_OK && ft__output_no_space(dir_arg))
            ft__output_seterr(err, errlen, FT_OUTPUT_NO_SPACE " (the plot '%s.%s' was cut short)",
                             basename, terms[i]);
        if (st == FT_OK && !ft__output_batched_sync())
            st = sync_file(tmps[i], err, errlen);
    }
    for (int i = 0; i < 2; ++i) {
        if (tmps[i] && st == FT_OK)
            st = ft__output_rename_into_place(tmps[i], finals[i], err, errlen);
        else if (tmps[i])
            unlink(tmps[i]);
        free(tmps[i]);
        free(finals[i]);
    }
    free(dir_arg);
    free(gnuplot);
    free(script_path);
    return st;
}

ft_status ft__plot_gnuplot_version(char *buf, size_t len)
{
    if (len)
        buf[0] = '\0';
    char *gnuplot = find_gnuplot();
    if (!gnuplot)
        return FT_ERR_UNSUPPORTED;
    int pfd[2];
    if (pipe(pfd) != 0) {
        free(gnuplot);
        return FT_ERR_IO;
    }
    (void)fcntl(pfd[0], F_SETFD, FD_CLOEXEC);
    char *argv[] = {(char *)"gnuplot", (char *)"--version", NULL};
    const pid_t pid = fork();
    if (pid == 0) {
        if (dup2(pfd[1], 1) < 0)
            _exit(127);
        execve(gnuplot, argv, environ);
        _exit(127);
    }
    close(pfd[1]);
    size_t n = 0;
    for (;;) {
        char chunk[256];
        const ssize_t r = pid > 0 ? read(pfd[0], chunk, sizeof chunk) : 0;
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        for (ssize_t i = 0; i < r; i++)
            if (n + 1 < len && chunk[i] != '\n')
                buf[n++] = chunk[i];
    }
    if (len)
        buf[n < len ? n : len - 1] = '\0';
    close(pfd[0]);
    int ws = 0;
    while (pid > 0 && waitpid(pid, &ws, 0) < 0 && errno == EINTR)
        ;
    free(gnuplot);
    return pid > 0 && WIFEXITED(ws) && WEXITSTATUS(ws) == 0 && n > 0 ? FT_OK : FT_ERR_IO;
}
