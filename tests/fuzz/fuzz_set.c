/* tests/fuzz — command-line overrides: any bytes as up to 8 `--set PATH=VALUE` arguments (one
 * per line, split at the first '=') applied to the classic study. The override parser (key
 * paths, YAML values, sweep entries) either applies them or fails with one printable line. */
#include "fuzz_common.h"

static const char base[] =
    "rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, A: 7.69e-3, G: 8.1e10,\n"
    "       kappa: 0.4, loss_factor: 0.02}\n"
    "support:\n"
    "  pad:     {stiffness: 120e6, loss_factor: 0.25}\n"
    "  sleeper: {mass: 140}\n"
    "  ballast: {stiffness: 50e6, loss_factor: 1.0}\n"
    "layout: {kind: classic, spacing: 0.6}\n"
    "analyses: {bands: {f_min: 10, f_max: 3000, f_step: 50}}\n";

#define MAX_OV 8

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *path;
    if (!path)
        path = fz_write("classic.yaml", base, sizeof base - 1);
    /* one NUL-terminated copy, cut into lines; the value may be empty, a line without '='
     * is a path with the value "" */
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    ft_override ov[MAX_OV];
    size_t n = 0;
    for (char *p = text; n < MAX_OV && p && *p;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        char *eq = strchr(p, '=');
        if (eq)
            *eq = '\0';
        ov[n].path = p;
        ov[n].value = eq ? eq + 1 : "";
        n++;
        p = nl ? nl + 1 : NULL;
    }
    fz_load(path, ov, n);
    free(text);
    return 0;
}
