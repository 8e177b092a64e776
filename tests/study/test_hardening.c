/* tests/study — the loader against adversarial input (issue 10): key paths of 400,000 parts
 * (--set and sweep), YAML directives and invalid UTF-8 in --set values, data files that are
 * FIFOs, devices or too large, deep trees freed without recursion, messages that stay one
 * printable line and quote at most 16 bytes of a data file, and the data root
 * (ft_study_set_data_root: data files outside it refused, links resolved). Each case hung or crashed before the fix; an alarm turns a hang into a
 * failure.
 */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>

#include "floqtrack/run.h"
#include "floqtrack/time_domain.h"
#include "study/study_internal.h"
#include "study_test.h"
#include "util/util.h"

static char tmpdir[512];

/* A file of n bytes under the test's folder; returns its path in a static buffer. */
static const char *write_file(const char *name, const char *data, size_t n)
{
    static char paths[8][1024];
    static int next = 0;
    char *path = paths[next++ % 8];
    snprintf(path, 1024, "%s/%s", tmpdir, name);
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(data, 1, n, fp) != n) {
        perror(path);
        exit(1);
    }
    fclose(fp);
    return path;
}

#define TRACK                                                                                      \
    "rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}\n"                           \
    "support: {pad: {stiffness: 120e6}, sleeper: {mass: 140}, ballast: {stiffness: 50e6}}\n"      \
    "layout: {kind: classic, spacing: 0.6}\n"
static const char classic[] = TRACK "analyses: {bands: {f_min: 10, f_max: 3000, f_step: 5}}\n";

/* A load that must fail at file:line:col with substring in its message. */
static void fails(const char *path, const ft_override *ov, size_t n_ov, const char *file,
                  int line, int col, const char *substring)
{
    ft_study_set set;
    ft_diag d;
    char text[2048];
    const int before = ftt_failed;
    CHECK(ft_study_load(path, ov, n_ov, &set, &d) == FT_ERR_STUDY);
    CHECK(set.n_cases == 0 && set.cases == NULL);
    CHECK_STR(d.file, file);
    CHECK(d.line == line && d.column == col);
    CHECK(strstr(d.message, substring) != NULL);
    ft_diag_format(&d, text, sizeof text);
    CHECK(strchr(text, '\n') == NULL && strchr(text, '\033') == NULL);
    if (ftt_failed != before) {
        fprintf(stderr, "  expected %s:%d:%d: ...%s...\n", file, line, col, substring);
        st_print_diag(&d);
    }
    ft_study_set_free(&set);
}

/* "a.a.a...." of parts parts, malloc'ed. */
static char *long_path(const char *prefix, size_t parts)
{
    const size_t lp = strlen(prefix);
    char *p = malloc(lp + 2 * parts);
    if (!p)
        exit(1);
    memcpy(p, prefix, lp);
    for (size_t i = 0; i < parts; i++) {
        p[lp + 2 * i] = 'a';
        p[lp + 2 * i + 1] = i + 1 < parts ? '.' : '\0';
    }
    return p;
}

static void test_key_paths(void)
{
    const char *path = write_file("classic.yaml", classic, strlen(classic));
    char *deep = long_path("", 400000), *deep_sweep = long_path("sweep.", 400000);
    ft_override ov = {deep, "1"};
    /* the 65th part is refused: 64 parts, 63 dots and the dot before it = byte 128 */
    fails(path, &ov, 1, "--set", 1, 129, "key path too deep (at most 64 parts)");
    ov.path = deep_sweep;
    ov.value = "[1, 2]";
    fails(path, &ov, 1, "--set", 1, 133, "key path too deep"); /* "sweep" is a part */

    /* the same key path as a sweep key in the file */
    const size_t n = strlen(classic) + strlen(deep) + 64;
    char *text = malloc(n);
    if (!text)
        exit(1);
    snprintf(text, n, "%ssweep:\n  %s: [1, 2]\n", classic, deep);
    const char *swept = write_file("deep-sweep.yaml", text, strlen(text));
    fails(swept, NULL, 0, swept, 6, 131, "key path too deep");
    free(text);

    /* 64 parts are a key path like any other (here an unknown key) */
    char *ok64 = long_path("", 64);
    ov.path = ok64;
    ov.value = "1";
    fails(path, &ov, 1, "--set", 1, 1, "unknown key");
    free(ok64);
    free(deep);
    free(deep_sweep);
}

static void test_deep_free(void)
{
    /* A million nested mappings, built by hand: ft__ynode_free must not recurse. */
    ft__ynode *root = ft__ynode_new(FT__Y_MAP, "t", 1, 1), *node = root;
    for (size_t i = 0; node && i < 1000000; i++) {
        ft__ynode *key = ft__yscalar_new("a", 1, "t", 1, 1);
        ft__ynode *child = ft__ynode_new(FT__Y_MAP, "t", 1, 1);
        if (!key || !child || ft__ynode_append(node, key, child) != 0)
            exit(1);
        node = child;
    }
    ft__ynode_free(root);
    CHECK(1);
}

static void test_text(void)
{
    const char *path = write_file("classic.yaml", classic, strlen(classic));
    ft_override ov = {"title", "%\xbb"};
    fails(path, &ov, 1, "--set", 1, 7, "yaml directive");
    ov.value = "caf\xe9";
    fails(path, &ov, 1, "--set", 1, 10, "invalid UTF-8 (byte 0xe9");
    ov.value = "\"a\\x1bb\"";
    fails(path, &ov, 1, "--set", 1, 7, "no control characters");
    ov.value = "plain \xc3\xa9t\xc3\xa9"; /* well-formed UTF-8 is a title like any other */
    ft_study_set set;
    CHECK(ft_study_load(path, &ov, 1, &set, NULL) == FT_OK);
    if (set.n_cases == 1)
        CHECK_STR(set.cases[0].study.title, "plain \xc3\xa9t\xc3\xa9");
    ft_study_set_free(&set);

    /* overlong forms, surrogates and code points above U+10FFFF are not UTF-8 */
    static const char *const bad[] = {"\xc0\xaf",         "\xe0\x80\xaf",         "\xed\xa0\x80",
                                      "\xf4\x90\x80\x80", "\xf8\x88\x80\x80\x80", "\xe2\x82"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ov.value = bad[i];
        fails(path, &ov, 1, "--set", 1, 7, "invalid UTF-8");
    }

    /* everything after a NUL used to be ignored */
    char text[512];
    const size_t n = (size_t)snprintf(text, sizeof text, "%s", classic);
    memcpy(text + n, "\0rail: 1\n", 9);
    const char *nul = write_file("nul.yaml", text, n + 9);
    fails(nul, NULL, 0, nul, 5, 1, "NUL byte");
}

/* The text of a study whose measured profile is file (as written in the study). */
static void profile_text(char *text, size_t len, const char *file)
{
    snprintf(text, len,
             TRACK "analyses:\n"
             "  time_domain:\n"
             "    speeds: {min: 40, max: 60, step: 10, unit: km/h}\n"
             "    vehicle: {wheel_mass: 586, hertz_constant: 9.3e10}\n"
             "    rail_surface: {kind: measured, file: %s}\n"
             "    track_length: 60\n",
             file);
}

/* A study whose measured profile is file (its text as written in the study). */
static const char *profile_study(const char *file)
{
    char text[1024];
    profile_text(text, sizeof text, file);
    return write_file("profile.yaml", text, strlen(text));
}

static void test_data_files(void)
{
    char fifo[1024], big[1024], text[128];
    snprintf(fifo, sizeof fifo, "%s/fifo.csv", tmpdir);
    snprintf(big, sizeof big, "%s/big.csv", tmpdir);
    CHECK(mkfifo(fifo, 0600) == 0);
    /* a FIFO blocked check (waiting for a writer); relative to the study's folder */
    const char *path = profile_study("fifo.csv");
    fails(path, NULL, 0, path, 8, 42, "not a regular file (a FIFO)");
    path = profile_study("/dev/zero");
    fails(path, NULL, 0, path, 8, 42, "not a regular file (a character device)");
    /* 64 MiB + 1 byte, sparse */
    int fd = open(big, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    CHECK(fd >= 0 && ftruncate(fd, (off_t)FT__DATA_MAX_BYTES + 1) == 0);
    if (fd >= 0)
        close(fd);
    path = profile_study("big.csv");
    fails(path, NULL, 0, path, 8, 42, "too large (67108865 bytes, at most 64 MiB)");
    path = profile_study("\"a\\eb.csv\"");
    fails(path, NULL, 0, path, 8, 42, "no control characters");

    /* the profile reader itself: the same refusals, and a short escaped excerpt of a file
     * that is not CSV */
    ft_time_domain_profile prof;
    char err[512];
    CHECK(ft_time_domain_profile_read_csv(fifo, &prof, err, sizeof err) == FT_ERR_IO);
    CHECK(strstr(err, "a FIFO") != NULL);
    CHECK(ft_time_domain_profile_read_csv("/dev/zero", &prof, err, sizeof err) == FT_ERR_IO);
    CHECK(ft_time_domain_profile_read_csv(big, &prof, err, sizeof err) == FT_ERR_IO);
    snprintf(text, sizeof text, "x_m,z_m\nroot:x:0:0:secret-password-of-root:/root:\033[31m\n");
    const char *passwd = write_file("passwd.csv", text, strlen(text));
    CHECK(ft_time_domain_profile_read_csv(passwd, &prof, err, sizeof err) == FT_ERR_INVALID);
    /* (its ESC makes the line not text: nothing of it is quoted) */
    CHECK(strstr(err, "(got a line that is not text)") != NULL);
    CHECK(strstr(err, "password") == NULL && strchr(err, '\033') == NULL);
    snprintf(text, sizeof text, "x_m,z_m\nroot:x:0:0:secret-password-of-root:/root:\n");
    write_file("passwd.csv", text, strlen(text));
    CHECK(ft_time_domain_profile_read_csv(passwd, &prof, err, sizeof err) == FT_ERR_INVALID);
    CHECK(strstr(err, "(got \"root:x:0:0:secre...\")") != NULL);
    CHECK(strstr(err, "password") == NULL);
    /* a line that is not text: not one byte of it */
    static const char binary[] = "x_m,z_m\nPK\003\004key=\377\376hunter2\n";
    const char *bin = write_file("binary.csv", binary, sizeof binary - 1);
    CHECK(ft_time_domain_profile_read_csv(bin, &prof, err, sizeof err) == FT_ERR_INVALID);
    CHECK(strstr(err, "(got a line that is not text)") != NULL && strstr(err, "PK") == NULL);
    remove(bin);
    /* the measured data of a fit: the header of a password file is quoted to 16 bytes */
    snprintf(text, sizeof text, "root:x:0:0:root:/root:/bin/bash\n");
    write_file("sub-m.csv", text, strlen(text));
    char fit[1024];
    snprintf(fit, sizeof fit,
             TRACK "analyses: {receptance: {f_min: 30, f_max: 2000, points: 20}}\n"
                   "fit: {parameters: {support.pad.stiffness: {min: 30e6, max: 1e9}},\n"
                   "      measured: [{file: sub-m.csv}]}\n");
    ft_study_set set;
    ft_diag d;
    CHECK(ft_study_load(write_file("fit.yaml", fit, strlen(fit)), NULL, 0, &set, &d)
          == FT_ERR_STUDY);
    CHECK(strstr(d.message, "(got \"root:x:0:0:root:...\")") != NULL);
    CHECK(strstr(d.message, "bash") == NULL);
    write_file("sub-m.csv", binary + 8, sizeof binary - 9);
    CHECK(ft_study_load(write_file("fit.yaml", fit, strlen(fit)), NULL, 0, &set, &d)
          == FT_ERR_STUDY);
    CHECK(strstr(d.message, "(got a line that is not text)") != NULL);
    CHECK(strstr(d.message, "PK") == NULL);
    remove(fifo);
    remove(big);
    remove(passwd);
}

/* A study in tmpdir/sub/ whose profile (or measured receptance, fit 1) is file. */
static const char *root_study(const char *file, int fit)
{
    char text[1536];
    if (fit)
        snprintf(text, sizeof text,
                 TRACK "analyses: {receptance: {f_min: 30, f_max: 2000, points: 20}}\n"
                       "fit:\n"
                       "  parameters: {support.pad.stiffness: {min: 30e6, max: 1e9}}\n"
                       "  measured: [{file: %s}]\n",
                 file);
    else
        profile_text(text, sizeof text, file);
    return write_file("sub/root.yaml", text, strlen(text));
}

/* The load must fail at the file key, naming the key path, without quoting the file. */
static void refused(const char *path, int fit)
{
    ft_study_set set;
    ft_diag d;
    CHECK(ft_study_load(path, NULL, 0, &set, &d) == FT_ERR_STUDY);
    CHECK_STR(d.path, fit ? "fit.measured[0].file" : "analyses.time_domain.rail_surface.file");
    CHECK(strstr(d.message, "outside the data root") != NULL);
    CHECK(strstr(d.message, "secret") == NULL);
    ft_study_set_free(&set);
}

/* A profile inside the data root, and a file outside it that must never be read. */
static const char profile[] = "x_m,z_m\n0,0\n0.5,1e-5\n1,0\n";
static const char secret[] = "x_m,z_m\nsecret\n";

static void test_data_root(void)
{
    char sub[1024], link[1024], linkdir[1024];
    snprintf(sub, sizeof sub, "%s/sub", tmpdir);
    snprintf(link, sizeof link, "%s/sub/link.csv", tmpdir);
    snprintf(linkdir, sizeof linkdir, "%s/sub/up", tmpdir);
    CHECK(mkdir(sub, 0700) == 0);
    static const char measured[] = "f_hz,re_m_per_n,im_m_per_n\n100,1e-9,-1e-9\n200,1e-9,-2e-9\n";
    write_file("sub/in.csv", profile, strlen(profile));
    write_file("sub/m.csv", measured, strlen(measured));
    write_file("m.csv", measured, strlen(measured));
    write_file("out.csv", secret, strlen(secret));
    CHECK(symlink("../out.csv", link) == 0 && symlink("..", linkdir) == 0);

    /* without a root: relative names are read from the study's folder, whatever they reach */
    ft_study_set set;
    const char *path = root_study("../out.csv", 0);
    CHECK(ft_study_load(path, NULL, 0, &set, NULL) == FT_OK);
    ft_study_set_free(&set);

    CHECK(ft_study_set_data_root("/no/such/folder") == FT_ERR_IO);
    CHECK(strstr(ft_errmsg(), "/no/such/folder") != NULL);
    CHECK(ft_study_set_data_root(sub) == FT_OK);
    path = root_study("in.csv", 0); /* inside: read, and kept without links */
    CHECK(ft_study_load(path, NULL, 0, &set, NULL) == FT_OK);
    if (set.n_cases == 1)
        CHECK(strstr(set.cases[0].study.time_domain.profile_file, "/sub/in.csv") != NULL);
    ft_study_set_free(&set);
    path = root_study("m.csv", 1);
    CHECK(ft_study_load(path, NULL, 0, &set, NULL) == FT_OK);
    ft_study_set_free(&set);
    refused(root_study("../out.csv", 0), 0);  /* a parent folder */
    refused(root_study("link.csv", 0), 0);    /* a link inside pointing out */
    refused(root_study("up/out.csv", 0), 0);  /* a folder link pointing out */
    char abs[1200];
    snprintf(abs, sizeof abs, "%s/out.csv", tmpdir);
    refused(root_study(abs, 0), 0);           /* an absolute name */
    refused(root_study("/etc/passwd", 0), 0);
    refused(root_study("../m.csv", 1), 1);    /* the measured data of a fit */
    /* a name that does not exist says so without resolving anything outside */
    ft_diag d;
    CHECK(ft_study_load(root_study("none.csv", 0), NULL, 0, &set, &d) == FT_ERR_STUDY);
    CHECK(strstr(d.message, "No such file") != NULL);
    /* a root that is a prefix of another folder's name does not hold it: sub vs sub2 */
    char sub2[1024];
    snprintf(sub2, sizeof sub2, "%s/sub2", tmpdir);
    CHECK(mkdir(sub2, 0700) == 0);
    write_file("sub2/p.csv", profile, strlen(profile));
    refused(root_study("../sub2/p.csv", 0), 0);
    CHECK(ft_study_set_data_root(NULL) == FT_OK);
    CHECK(ft_study_load(root_study("../out.csv", 0), NULL, 0, &set, NULL) == FT_OK);
    ft_study_set_free(&set);

    static const char *const names[] = {"sub/in.csv", "sub/m.csv", "sub/link.csv", "sub/up",
                                        "sub/root.yaml", "sub2/p.csv", "m.csv", "out.csv", NULL};
    char p[1200];
    for (size_t i = 0; names[i]; i++) {
        snprintf(p, sizeof p, "%s/%s", tmpdir, names[i]);
        remove(p);
    }
    rmdir(sub);
    rmdir(sub2);
}

/* What is read under a data root is what was checked: a file (or a folder on its way) swapped
 * for a link that points out, after the load checked it, is refused by the run's read
 * (ft_run_check reads the profile again); and a thread that keeps swapping a file for such a
 * link while it is opened never lets the outside file be read (ft__data_open: realpath, the
 * check, then a walk that follows no link). */
typedef struct swapper {
    char inside[1200], link_tmp[1200], file_tmp[1200], target[1200];
    volatile int stop;
} swapper;

static void *swap_loop(void *arg)
{
    swapper *w = arg;
    while (!w->stop) {
        if (symlink("../out.csv", w->link_tmp) == 0)
            (void)rename(w->link_tmp, w->target);
        if (link(w->inside, w->file_tmp) == 0)
            (void)rename(w->file_tmp, w->target);
    }
    return NULL;
}

static void test_data_root_swap(void)
{
    char sub[1024], d[1024], o[1024], p[1200], q[1200];
    snprintf(sub, sizeof sub, "%s/sub", tmpdir);
    snprintf(d, sizeof d, "%s/sub/d", tmpdir);
    snprintf(o, sizeof o, "%s/o", tmpdir);
    CHECK(mkdir(sub, 0700) == 0 && mkdir(d, 0700) == 0 && mkdir(o, 0700) == 0);
    write_file("sub/in.csv", profile, strlen(profile));
    write_file("sub/d/in.csv", profile, strlen(profile));
    write_file("out.csv", secret, strlen(secret));
    write_file("o/in.csv", secret, strlen(secret));
    CHECK(ft_study_set_data_root(sub) == FT_OK);
    /* the file, then a folder on its way, swapped for a link out between the load and the run */
    static const char *const names[2] = {"in.csv", "d/in.csv"};
    for (int k = 0; k < 2; k++) {
        ft_study_set set;
        CHECK(ft_study_load(root_study(names[k], 0), NULL, 0, &set, NULL) == FT_OK);
        CHECK(set.n_cases == 1 && ft_run_check(&set.cases[0].study) == FT_OK);
        snprintf(p, sizeof p, "%s/sub/%s", tmpdir, k ? "d" : "in.csv");
        snprintf(q, sizeof q, "%s/sub/%s", tmpdir, k ? "d.old" : "in.old");
        CHECK(rename(p, q) == 0 && symlink(k ? "../o" : "../out.csv", p) == 0);
        CHECK(set.n_cases == 1 && ft_run_check(&set.cases[0].study) != FT_OK);
        CHECK(strstr(ft_errmsg(), "outside the data root") != NULL);
        CHECK(strstr(ft_errmsg(), "secret") == NULL);
        CHECK(unlink(p) == 0 && rename(q, p) == 0);
        ft_study_set_free(&set);
    }
    /* a swap while it is opened: never the outside file, both kinds of refusal seen or not */
    swapper w = {.stop = 0};
    snprintf(w.inside, sizeof w.inside, "%s/sub/in.csv", tmpdir);
    snprintf(w.link_tmp, sizeof w.link_tmp, "%s/sub/l.tmp", tmpdir);
    snprintf(w.file_tmp, sizeof w.file_tmp, "%s/sub/f.tmp", tmpdir);
    snprintf(w.target, sizeof w.target, "%s/sub/swap.csv", tmpdir);
    CHECK(link(w.inside, w.target) == 0);
    pthread_t th;
    CHECK(pthread_create(&th, NULL, swap_loop, &w) == 0);
    int opened = 0, refused_n = 0, leaked = 0;
    enum { N_OPENS = 10000 }; /* a check-then-reopen leaked about once in 3e4 here */
    for (int i = 0; i < N_OPENS; i++) {
        char why[128], line[64] = "";
        FILE *f = ft__fopen_data(w.target, FT__DATA_MAX_BYTES, why, sizeof why);
        if (!f) {
            refused_n++;
            continue;
        }
        opened++;
        while (fgets(line, sizeof line, f))
            leaked |= strstr(line, "secret") != NULL;
        fclose(f);
    }
    w.stop = 1;
    pthread_join(th, NULL);
    printf("data root under a swap: %d opened (inside), %d refused, %d outside\n", opened,
           refused_n, leaked);
    CHECK(!leaked);
    CHECK(opened + refused_n == N_OPENS);
    CHECK(ft_study_set_data_root(NULL) == FT_OK);
    static const char *const left[] = {"sub/in.csv", "sub/d/in.csv", "sub/swap.csv", "sub/l.tmp",
                                       "sub/f.tmp", "sub/root.yaml", "out.csv", "o/in.csv",
                                       NULL};
    for (size_t i = 0; left[i]; i++) {
        snprintf(p, sizeof p, "%s/%s", tmpdir, left[i]);
        remove(p);
    }
    rmdir(d);
    rmdir(o);
    rmdir(sub);
}

static void test_format_escapes(void)
{
    /* a diagnostic filled by hand: a file name with ESC, a message with every kind of byte */
    ft_diag d = {.file = "a\033b.yaml", .line = 2, .column = 3, .path = "rail.beam",
                 .message = "x\ny\tz\r\x7f\xc2\x9b\xff \xc3\xa9"};
    char buf[512];
    const int n = ft_diag_format(&d, buf, sizeof buf);
    CHECK_STR(buf, "a\\x1bb.yaml:2:3: rail.beam: x\\ny\\tz\\r\\x7f\\u009b\\xff \xc3\xa9");
    CHECK(n == (int)strlen(buf));
    /* truncation never cuts an escape, and still reports the whole length */
    CHECK(ft_diag_format(&d, buf, 3) == n && strcmp(buf, "a") == 0);
}

static void on_alarm(int sig)
{
    (void)sig;
    static const char msg[] = "study_hardening: timed out (a load hung)\n";
    if (write(2, msg, sizeof msg - 1) < 0)
        _exit(1);
    _exit(1);
}

int main(void)
{
    st_mkdtemp(tmpdir, sizeof tmpdir, "ft-hard");
    signal(SIGALRM, on_alarm);
    alarm(60);
    test_format_escapes();
    test_key_paths();
    test_deep_free();
    test_text();
    test_data_files();
    test_data_root();
    test_data_root_swap();
    static const char *const names[] = {"classic.yaml", "deep-sweep.yaml", "nul.yaml",
                                        "profile.yaml", "fit.yaml", "sub-m.csv", NULL};
    st_remove_all(tmpdir, names);
    return ftt_summary("study_hardening");
}
