/* tests/fuzz — the study loader: any bytes as a study file (ft_study_load). A load either
 * succeeds or fails with one diagnostic that formats to one printable line; nothing it does may
 * crash, hang, leak or read out of bounds (run under AddressSanitizer and UBSan). */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_load(fz_write("study.yaml", data, size), NULL, 0);
    return 0;
}
