/* tests/fuzz — the study loader: any bytes as a study file (ft_study_load). A load either
 * succeeds or fails with one diagnostic that formats to one printable line; nothing it does may
 * crash, hang, leak or read out of bounds (run under AddressSanitizer and UBSan). */
#include "floqtrack/study.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_write("study.yaml", data, size);
    ft_study_set set;
    ft_diag diag;
    char line[2048];
    if (ft_study_load(path, NULL, 0, &set, &diag) == FT_OK) {
        ft_study_set_free(&set);
    } else {
        ft_diag_format(&diag, line, sizeof line);
        fz_check_message("diagnostic", line);
    }
    return 0;
}
