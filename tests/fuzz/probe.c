/* tests/fuzz — the smallest libFuzzer program: meson links it with clang at configure time to
 * learn whether clang's libFuzzer and sanitizer runtimes are installed (Debian packages clang
 * and libclang-rt-dev) before it plans the clang build of the fuzz targets (clang_build.sh). */
#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    (void)data;
    (void)size;
    return 0;
}
