/* test_json.c: eaw_json_str's escapes and its rule for bytes that are not UTF-8 (each one as the
 * lone surrogate U+DC00 + byte, Python's surrogateescape), and eaw_json_num's null for non-finite
 * numbers. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "json.h"

/* What one eaw_json_* call writes, as a string (static buffer): start() opens the stream,
 * take() closes it and returns its text. */
static char *mem;
static size_t memlen;

static FILE *start(void)
{
    return open_memstream(&mem, &memlen);
}

static const char *take(FILE *f)
{
    static char buf[256];
    if (!f) return "";
    fclose(f);
    snprintf(buf, sizeof buf, "%s", mem);
    free(mem);
    mem = NULL;
    return buf;
}

static const char *str_of(const char *s)
{
    FILE *f = start();
    if (f) eaw_json_str(f, s);
    return take(f);
}

static const char *num_of(double v)
{
    FILE *f = start();
    if (f) eaw_json_num(f, v);
    return take(f);
}

#define SAME(got, want)                                                                            \
    do {                                                                                           \
        const char *g_ = (got), *w_ = (want);                                                      \
        if (strcmp(g_, w_)) fprintf(stderr, "  got  %s\n  want %s\n", g_, w_);                     \
        CHECK(strcmp(g_, w_) == 0);                                                                \
    } while (0)

int main(void)
{
    SAME(str_of(NULL), "null");
    SAME(str_of(""), "\"\"");
    SAME(str_of("a\"b\\c\n\r\t\x01\x1f"), "\"a\\\"b\\\\c\\n\\r\\t\\u0001\\u001f\"");
    /* Well-formed UTF-8 of 2, 3 and 4 bytes, and the extremes of the ranges, pass unchanged. */
    SAME(str_of("\xc3\xa9\xe2\x82\xac\xf0\x9d\x84\x9e"),
         "\"\xc3\xa9\xe2\x82\xac\xf0\x9d\x84\x9e\"");
    SAME(
        str_of(
            "\xc2\x80\xdf\xbf\xe0\xa0\x80\xed\x9f\xbf\xee\x80\x80\xf0\x90\x80\x80\xf4\x8f\xbf\xbf"),
        "\"\xc2\x80\xdf\xbf\xe0\xa0\x80\xed\x9f\xbf\xee\x80\x80\xf0\x90\x80\x80\xf4\x8f\xbf\xbf\"");
    /* Not UTF-8: a stray byte, a sequence cut by the end or by an ASCII byte, overlong forms, a
     * surrogate, a code point above U+10FFFF, a lone continuation byte. */
    SAME(str_of("bad\xff.exr"), "\"bad\\udcff.exr\"");
    SAME(str_of("x\xc3"), "\"x\\udcc3\"");
    SAME(str_of("\xe2\x82"
                "A"),
         "\"\\udce2\\udc82A\"");
    SAME(str_of("\xc0\xaf\xc1\xbf"), "\"\\udcc0\\udcaf\\udcc1\\udcbf\"");
    SAME(str_of("\xe0\x9f\xbf"), "\"\\udce0\\udc9f\\udcbf\"");
    SAME(str_of("\xed\xa0\x80"), "\"\\udced\\udca0\\udc80\"");
    SAME(str_of("\xf4\x90\x80\x80"), "\"\\udcf4\\udc90\\udc80\\udc80\"");
    SAME(str_of("\xf5\x80"), "\"\\udcf5\\udc80\"");
    SAME(str_of("\x80"
                "a"),
         "\"\\udc80a\"");
    /* A valid sequence right after an invalid byte is still kept whole. */
    SAME(str_of("\xff\xc3\xa9"), "\"\\udcff\xc3\xa9\"");

    SAME(num_of(1.5), "1.5");
    SAME(num_of(-0.25), "-0.25");
    SAME(num_of(NAN), "null");
    SAME(num_of(INFINITY), "null");
    SAME(num_of(-INFINITY), "null");
    CHECK_DONE();
}
