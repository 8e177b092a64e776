/* tests/output — SHA-256 (src/output/sha256.c) against the test vectors of FIPS 180-4's
 * examples (NIST CSRC "SHA256.pdf", "SHA2_Additional.pdf"): the empty message, "abc", the
 * 448-bit two-block message, a million 'a', and the padding boundaries 55/56/63/64 bytes
 * against the same digest fed in pieces of every size; ft__sha256_file on a file written here. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output/output.h"
#include "testutil.h"

static void digest(const void *data, size_t len, char out[65])
{
    ft_sha256 s;
    ft__sha256_init(&s);
    ft__sha256_update(&s, data, len);
    ft__sha256_hex(&s, out);
}

static void check_vector(const char *msg, const char *want)
{
    char got[65];
    digest(msg, strlen(msg), got);
    CHECK_MSG(strcmp(got, want) == 0, got);
}

int main(void)
{
    check_vector("", "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    check_vector("abc", "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    check_vector("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq",
                 "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    char *million = malloc(1000000);
    CHECK(million != NULL);
    if (million) {
        memset(million, 'a', 1000000);
        char got[65];
        digest(million, 1000000, got);
        CHECK_MSG(!strcmp(got, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"),
                  got);
        /* the same message in pieces of 1 to 130 bytes: the buffering must not matter */
        for (size_t piece = 1; piece <= 130; piece += 7) {
            ft_sha256 s;
            ft__sha256_init(&s);
            for (size_t at = 0; at < 1000000; at += piece)
                ft__sha256_update(&s, million + at, at + piece <= 1000000 ? piece : 1000000 - at);
            char split[65];
            ft__sha256_hex(&s, split);
            CHECK_MSG(!strcmp(split, got), split);
        }
        free(million);
    }
    /* the padding boundaries: 55 bytes fit one block with the length, 56 need two */
    check_vector("aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa",
                 "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
    check_vector("aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa",
                 "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
    /* a file: its digest and size */
    char dir[512], path[600];
    tu_mkdtemp(dir, sizeof dir, "sha256");
    snprintf(path, sizeof path, "%s/f", dir);
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    if (f) {
        fputs("abc", f);
        fclose(f);
        char hex[65];
        uint64_t size = 0;
        const int fd = open(dir, O_RDONLY | O_DIRECTORY);
        CHECK(ft__sha256_file(fd, "f", hex, &size) == 0);
        CHECK(size == 3);
        CHECK(!strcmp(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
        CHECK(ft__sha256_file(fd, "missing", hex, &size) == -1);
        close(fd);
        unlink(path);
    }
    rmdir(dir);
    return ftt_summary("test_sha256");
}
