/* floqtrack — is a rendered image complete? gnuplot exits 0 when a write fails (a full disk
 * leaves 8 kB of an SVG), so every image is checked before it is committed:
 *
 * PNG (ISO/IEC 15948, 5.2-5.3): the 8-byte signature, then chunks (length, type, data, CRC-32
 * of type and data), IHDR first, IEND last and ending the file; every CRC is checked.
 * SVG: well-formed XML as far as an image needs: every start tag closed by its own end tag in
 * order, one root element svg, nothing but white space, comments or processing instructions
 * after it; comments, CDATA sections, processing instructions and the doctype are skipped as
 * wholes, quoted attribute values may hold '>'.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/output.h"

/* ---- PNG --------------------------------------------------------------------------------- */

/* CRC-32 of ISO 3309 / ITU-T V.42 as the PNG standard defines it (Annex D): reflected
 * polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF. Table built on first use. */
static uint32_t crc_update(uint32_t crc, const unsigned char *p, size_t n)
{
    static uint32_t table[256];
    static int ready;
    if (!ready) { /* benign if two threads build it at once: both write the same values */
        for (uint32_t i = 0; i < 256; i++) {
            uint32_t c = i;
            for (int k = 0; k < 8; k++)
                c = c & 1u ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            table[i] = c;
        }
        ready = 1;
    }
    for (size_t i = 0; i < n; i++)
        crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return crc;
}

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static const char *check_png(const unsigned char *b, size_t n)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (n < 8 || memcmp(b, sig, 8) != 0)
        return "not a PNG file (no signature)";
    size_t at = 8;
    int first = 1;
    while (at + 12 <= n) {
        const uint32_t len = be32(b + at);
        if (len > 0x7FFFFFFFu || len > n - at - 12)
            return "truncated PNG (a chunk runs past the end of the file)";
        const unsigned char *type = b + at + 4;
        const uint32_t crc = crc_update(0xFFFFFFFFu, type, 4 + (size_t)len) ^ 0xFFFFFFFFu;
        if (crc != be32(type + 4 + len))
            return "damaged PNG (a chunk's CRC does not match)";
        if (first && memcmp(type, "IHDR", 4) != 0)
            return "damaged PNG (IHDR is not the first chunk)";
        first = 0;
        at += 12 + (size_t)len;
        if (!memcmp(type, "IEND", 4))
            return at == n ? NULL : "damaged PNG (data after IEND)";
    }
    return "truncated PNG (no IEND chunk)";
}

/* ---- SVG --------------------------------------------------------------------------------- */

/* Skip from p (just after "<!--", "<?", ...) past the terminator; NULL if it is missing. */
static const char *skip_past(const char *p, const char *end, const char *term)
{
    const size_t t = strlen(term);
    for (; p + t <= end; p++)
        if (!memcmp(p, term, t))
            return p + t;
    return NULL;
}

/* The end of a tag starting at p ('<' already passed): '>' outside quoted values. */
static const char *tag_end(const char *p, const char *end)
{
    char q = 0;
    for (; p < end; p++) {
        if (q) {
            if (*p == q)
                q = 0;
        } else if (*p == '"' || *p == '\'') {
            q = *p;
        } else if (*p == '>') {
            return p;
        }
    }
    return NULL;
}

static int name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == ':' || c == '_' || c == '-' || c == '.' || (unsigned char)c >= 0x80;
}

enum { SVG_MAX_DEPTH = 256 };

static const char *check_svg(const char *p, size_t n)
{
    const char *end = p + n;
    const char *open[SVG_MAX_DEPTH];
    size_t olen[SVG_MAX_DEPTH];
    int depth = 0, roots = 0;
    while (p < end) {
        if (*p != '<') {
            if (depth == 0 && *p != ' ' && *p != '\n' && *p != '\r' && *p != '\t')
                return "damaged SVG (text outside the root element)";
            p++;
            continue;
        }
        p++;
        if (end - p >= 3 && !memcmp(p, "!--", 3)) {
            if (!(p = skip_past(p + 3, end, "-->")))
                return "truncated SVG (an unclosed comment)";
        } else if (end - p >= 8 && !memcmp(p, "![CDATA[", 8)) {
            if (!(p = skip_past(p + 8, end, "]]>")))
                return "truncated SVG (an unclosed CDATA section)";
        } else if (p < end && *p == '?') {
            if (!(p = skip_past(p + 1, end, "?>")))
                return "truncated SVG (an unclosed processing instruction)";
        } else if (p < end && *p == '!') {
            const char *e = tag_end(p, end); /* <!DOCTYPE ...> without an internal subset */
            if (!e)
                return "truncated SVG (an unclosed doctype)";
            p = e + 1;
        } else {
            const int closing = p < end && *p == '/';
            const char *name = p + closing, *q = name;
            while (q < end && name_char(*q))
                q++;
            const char *e = tag_end(q, end);
            if (q == name)
                return "damaged SVG (a tag without a name)";
            if (!e)
                return "truncated SVG (an unclosed tag)";
            const size_t len = (size_t)(q - name);
            if (closing) {
                if (depth == 0 || olen[depth - 1] != len || memcmp(open[depth - 1], name, len))
                    return "damaged SVG (an end tag that closes no open element)";
                depth--;
            } else if (e[-1] != '/') {
                if (depth == 0 && (roots++ || len != 3 || memcmp(name, "svg", 3)))
                    return "damaged SVG (the root element is not one svg element)";
                if (depth == SVG_MAX_DEPTH)
                    return "SVG nested too deeply";
                open[depth] = name;
                olen[depth++] = len;
            } else if (depth == 0) {
                return "damaged SVG (an empty root element)";
            }
            p = e + 1;
        }
    }
    if (depth > 0)
        return "truncated SVG (elements left open at the end of the file)";
    return roots == 1 ? NULL : "damaged SVG (no svg element)";
}

/* ---- files ------------------------------------------------------------------------------- */

ft_status ft__plot_verify(const char *path, char *err, size_t errlen)
{
    /* the kind from the name: "dispersion.png", or its temporary "dispersion.png.Ab12Cd" */
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    const int png = strstr(base, ".png") != NULL;
    const int svg = !png && strstr(base, ".svg") != NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        ft__output_seterr(err, errlen, "%s: no image", path);
        return FT_ERR_IO;
    }
    size_t cap = 1 << 16, len = 0, got;
    char *b = malloc(cap);
    while (b && (got = fread(b + len, 1, cap - len, f)) > 0) {
        len += got;
        if (len == cap) {
            char *nb = cap < ((size_t)256 << 20) ? realloc(b, cap *= 2) : NULL;
            if (!nb) {
                free(b);
                b = NULL;
            }
            b = nb;
        }
    }
    const int bad_read = ferror(f);
    fclose(f);
    if (!b || bad_read) {
        free(b);
        ft__output_seterr(err, errlen, "%s: cannot read the image back", path);
        return FT_ERR_IO;
    }
    const char *why = png   ? check_png((const unsigned char *)b, len)
                      : svg ? check_svg(b, len)
                            : (len ? NULL : "empty image");
    free(b);
    if (why) {
        ft__output_seterr(err, errlen, "%s: %s", path, why);
        return FT_ERR_IO;
    }
    return FT_OK;
}
