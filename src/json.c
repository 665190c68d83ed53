/* json.c: JSON string escaping and number formatting for --json reports. */
#include "json.h"

#include <math.h>

/* The length of the well-formed UTF-8 sequence at p (RFC 3629: no overlong forms, no
 * surrogates, nothing above U+10FFFF), or 0 when the byte at p does not start one. */
static int utf8_len(const unsigned char *p)
{
    const unsigned char c = p[0];
    if (c < 0x80) return 1;
    /* The second byte's range depends on the first (RFC 3629, section 4). */
    unsigned char lo = 0x80, hi = 0xbf;
    int n;
    if (c >= 0xc2 && c <= 0xdf)
        n = 2;
    else if (c >= 0xe0 && c <= 0xef) {
        n = 3;
        if (c == 0xe0) lo = 0xa0;
        if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
        n = 4;
        if (c == 0xf0) lo = 0x90;
        if (c == 0xf4) hi = 0x8f;
    } else
        return 0;
    if (p[1] < lo || p[1] > hi) return 0; /* also stops at the terminating 0 */
    for (int i = 2; i < n; i++)
        if (p[i] < 0x80 || p[i] > 0xbf) return 0;
    return n;
}

void eaw_json_str(FILE *out, const char *s)
{
    if (!s) {
        fputs("null", out);
        return;
    }
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"':
            fputs("\\\"", out);
            break;
        case '\\':
            fputs("\\\\", out);
            break;
        case '\n':
            fputs("\\n", out);
            break;
        case '\r':
            fputs("\\r", out);
            break;
        case '\t':
            fputs("\\t", out);
            break;
        default:
            if (*p < 0x20) {
                fprintf(out, "\\u%04x", *p);
            } else {
                /* File names are bytes, JSON text is UTF-8: a byte that is not part of a
                 * well-formed sequence is written as the lone surrogate U+DC00 + byte, as
                 * Python's surrogateescape (PEP 383) decodes it, so that a script gets the
                 * name's bytes back with os.fsencode and the report stays valid JSON. */
                int n = utf8_len(p);
                if (n == 0) {
                    fprintf(out, "\\udc%02x", *p);
                } else {
                    fwrite(p, 1, (size_t)n, out);
                    p += n - 1;
                }
            }
        }
    }
    fputc('"', out);
}

void eaw_json_num(FILE *out, double v)
{
    if (!isfinite(v))
        fputs("null", out);
    else
        fprintf(out, "%.9g", v);
}
