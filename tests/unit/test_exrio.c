/* test_exrio.c: EXR write/read round trips, refusals and atomic-write failures of src/exrio.c. */
#include "check.h"
#include "exrio.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <dirent.h>
#include <unistd.h>

/* OpenEXR compression ids (exr_compression_t), spelled out here on purpose: the test must not
 * include openexr.h, and the numbers are fixed by the file format. */
enum { C_NONE, C_RLE, C_ZIPS, C_ZIP, C_PIZ, C_PXR24, C_B44, C_B44A, C_DWAA, C_DWAB };

static uint32_t rng = 12345u;
static uint32_t rnd(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
}

/* A float exactly representable as half, built from random half bits by the IEEE 754 binary16
 * definition (value = (-1)^s * 2^(e-15) * (1 + m/1024), subnormals 2^-14 * m/1024). */
static float random_half_value(void)
{
    for (;;) {
        uint32_t h = rnd() & 0xffffu;
        uint32_t e = (h >> 10) & 31u, m = h & 1023u;
        if (e == 31) continue; /* skip inf/nan: compared separately */
        double v = e ? ldexp(1.0 + m / 1024.0, (int)e - 15) : ldexp(m / 1024.0, -14);
        return (float)((h & 0x8000u) ? -v : v);
    }
}

static float random_float(void)
{
    /* full-precision floats over several octaves, both signs */
    float v = (float)((double)rnd() / 4294967296.0 * 8.0 - 4.0);
    return v * (float)ldexp(1.0, (int)(rnd() % 16) - 8);
}

static int bits_equal(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static void check_msg(const char *err, const char *must, const char *path);

static const char *LONG = "ViewLayer.Denoising Albedo With A Long Pass Name.R"; /* > 31 chars */

/* A part with an offset data window, one channel of each type, and a long name. */
static void make_part(eaw_part *p, const char *name, int w, int h, int x0, int y0)
{
    CHECK(eaw_part_init(p, name, w, h, 4) == EAW_OK);
    p->data_window[0] = x0;
    p->data_window[1] = y0;
    p->data_window[2] = x0 + w - 1;
    p->data_window[3] = y0 + h - 1;
    p->display_window[0] = 0;
    p->display_window[1] = 0;
    p->display_window[2] = 63;
    p->display_window[3] = 47;
    /* Given out of order on purpose: EXR sorts channels by name. */
    CHECK(eaw_part_set_channel(p, 0, "Z", EAW_PIXEL_FLOAT) == EAW_OK);
    CHECK(eaw_part_set_channel(p, 1, "A", EAW_PIXEL_HALF) == EAW_OK);
    CHECK(eaw_part_set_channel(p, 2, "id", EAW_PIXEL_UINT) == EAW_OK);
    CHECK(eaw_part_set_channel(p, 3, LONG, EAW_PIXEL_FLOAT) == EAW_OK);
    size_t n = (size_t)w * h;
    for (size_t i = 0; i < n; i++) {
        p->channels[0].data[i] = random_float();
        p->channels[1].data[i] = random_half_value();
        p->channels[2].udata[i] = rnd();
        p->channels[3].data[i] = (float)(i % 97) * 0.25f - 3.0f;
    }
    p->channels[0].data[0] = INFINITY;
    p->channels[0].data[1] = -0.0f;
    p->channels[1].data[0] = -INFINITY;
}

/* Compares a decoded part with what was written: exact for every channel of lossless writes. */
static void compare_part(const eaw_part *got, const eaw_part *want, int exact_float, int exact_half,
                         int half_forced)
{
    CHECK(got->width == want->width && got->height == want->height);
    CHECK(memcmp(got->data_window, want->data_window, sizeof got->data_window) == 0);
    CHECK(memcmp(got->display_window, want->display_window, sizeof got->display_window) == 0);
    CHECK(got->nchannels == want->nchannels);
    /* sorted by name */
    for (int c = 1; c < got->nchannels; c++)
        CHECK(strcmp(got->channels[c - 1].name, got->channels[c].name) < 0);
    size_t n = (size_t)want->width * want->height;
    for (int c = 0; c < want->nchannels; c++) {
        const eaw_channel *wc = &want->channels[c];
        int gi = eaw_exr_find(got, wc->name);
        CHECK(gi >= 0);
        if (gi < 0) continue;
        const eaw_channel *gc = &got->channels[gi];
        eaw_pixel_type wt = wc->type == EAW_PIXEL_FLOAT && half_forced ? EAW_PIXEL_HALF : wc->type;
        CHECK(gc->type == wt);
        if (wc->type == EAW_PIXEL_UINT) {
            CHECK(gc->udata && !gc->data);
            if (gc->udata) CHECK(memcmp(gc->udata, wc->udata, n * 4) == 0);
            continue;
        }
        CHECK(gc->data && !gc->udata);
        if (!gc->data) continue;
        int exact = wt == EAW_PIXEL_HALF ? (exact_half && !half_forced) : exact_float;
        size_t bad = 0;
        for (size_t i = 0; i < n; i++) {
            float a = gc->data[i], b = wc->data[i];
            if (exact) {
                if (!bits_equal(a, b)) bad++;
            } else if (half_forced && wt == EAW_PIXEL_HALF) {
                /* nearest half: relative error at most 2^-11 in the normal range */
                if (!(fabsf(a - b) <= fabsf(b) * 0x1p-11f + 0x1p-25f) && !(isinf(a) && a == b))
                    bad++;
            }
        }
        if (bad) fprintf(stderr, "channel %s: %zu of %zu values differ\n", wc->name, bad, n);
        CHECK(bad == 0);
    }
}

static eaw_exr *open_ok(const char *path)
{
    char err[256];
    eaw_exr *f = NULL;
    eaw_result r = eaw_exr_open(path, 0, &f, err, sizeof err);
    if (r != EAW_OK) fprintf(stderr, "open %s: %s\n", path, err);
    CHECK(r == EAW_OK && f);
    return f;
}

static void test_roundtrip_compressions(void)
{
    static const int lossless[] = {C_NONE, C_RLE, C_ZIPS, C_ZIP, C_PIZ};
    eaw_part p;
    make_part(&p, NULL, 37, 41, -5, 7);
    for (size_t k = 0; k < sizeof lossless / sizeof lossless[0]; k++) {
        char err[256];
        eaw_write_options o;
        eaw_write_options_default(&o);
        CHECK(o.compression == C_ZIP);
        o.compression = lossless[k];
        CHECK(eaw_exr_write("rt.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err) == EAW_OK);
        eaw_exr *f = open_ok("rt.exr");
        if (!f) continue;
        CHECK(f->nparts == 1);
        CHECK(f->parts[0].compression == lossless[k]);
        CHECK(!f->parts[0].tiled);
        CHECK(f->parts[0].name == NULL);
        /* header only: no planes yet */
        for (int c = 0; c < f->parts[0].nchannels; c++)
            CHECK(!f->parts[0].channels[c].data && !f->parts[0].channels[c].udata);
        CHECK(eaw_exr_load(f, 0, NULL, 0, err, sizeof err) == EAW_OK);
        compare_part(&f->parts[0], &p, 1, 1, 0);
        eaw_exr_close(f);
    }
    /* Lossy for some types only: PXR24 rounds FLOAT to 24 bits but keeps HALF and UINT;
     * B44(A) compress HALF only. */
    static const int lossy[] = {C_PXR24, C_B44, C_B44A};
    for (size_t k = 0; k < sizeof lossy / sizeof lossy[0]; k++) {
        char err[256];
        eaw_write_options o;
        eaw_write_options_default(&o);
        o.compression = lossy[k];
        eaw_result wr = eaw_exr_write("rt.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err);
        if (wr != EAW_OK) fprintf(stderr, "write compression %d: %s\n", lossy[k], err);
        CHECK(wr == EAW_OK);
        eaw_exr *f = wr == EAW_OK ? open_ok("rt.exr") : NULL;
        if (!f) continue;
        CHECK(f->parts[0].compression == lossy[k]);
        CHECK(eaw_exr_load(f, 0, NULL, 0, err, sizeof err) == EAW_OK);
        int b44 = lossy[k] == C_B44 || lossy[k] == C_B44A;
        compare_part(&f->parts[0], &p, b44, lossy[k] == C_PXR24, 0);
        eaw_exr_close(f);
    }
    /* OpenEXRCore 3.1 has no DWA encoder: a clear refusal, and no file */
    for (int dwa = C_DWAA; dwa <= C_DWAB; dwa++) {
        char err[256];
        eaw_write_options o;
        eaw_write_options_default(&o);
        o.compression = dwa;
        CHECK(eaw_exr_write("dwa.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err) ==
              EAW_ERR_UNSUPPORTED);
        CHECK(strstr(err, "DWA") != NULL);
        CHECK(access("dwa.exr", F_OK) != 0);
    }
    eaw_part_free(&p);
}

static void test_half_option(void)
{
    eaw_part p;
    make_part(&p, NULL, 20, 9, 0, 0);
    char err[256];
    eaw_write_options o;
    eaw_write_options_default(&o);
    o.half = 1;
    CHECK(eaw_exr_write("half.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err) == EAW_OK);
    eaw_exr *f = open_ok("half.exr");
    if (f) {
        CHECK(eaw_exr_load(f, 0, NULL, 0, err, sizeof err) == EAW_OK);
        compare_part(&f->parts[0], &p, 0, 1, 1);
        /* -0 and inf survive the narrowing */
        int z = eaw_exr_find(&f->parts[0], "Z");
        CHECK(z >= 0 && isinf(f->parts[0].channels[z].data[0]));
        CHECK(z >= 0 && signbit(f->parts[0].channels[z].data[1]));
        eaw_exr_close(f);
    }
    eaw_part_free(&p);
}

static void test_multipart_and_partial_load(void)
{
    eaw_part parts[2];
    make_part(&parts[0], "beauty", 33, 17, 3, -2);
    make_part(&parts[1], "ViewLayer.aovs", 12, 40, 0, 0);
    char err[256];
    parts[1].display_window[2] = 10;
    CHECK(eaw_exr_write("mp.exr", parts, 2, NULL, NULL, NULL, 0, err, sizeof err) == EAW_ERR_ARG);
    check_msg(err, "display window", NULL);
    CHECK(access("mp.exr", F_OK) != 0);
    parts[1].display_window[2] = parts[0].display_window[2];
    CHECK(eaw_exr_write("mp.exr", parts, 2, NULL, NULL, NULL, 0, err, sizeof err) == EAW_OK);
    eaw_exr *f = open_ok("mp.exr");
    if (f) {
        CHECK(f->nparts == 2);
        CHECK(f->parts[0].name && strcmp(f->parts[0].name, "beauty") == 0);
        CHECK(f->parts[1].name && strcmp(f->parts[1].name, "ViewLayer.aovs") == 0);
        /* only two channels of part 1, then the rest: already loaded ones are kept */
        const char *names[] = {"Z", LONG};
        CHECK(eaw_exr_load(f, 1, names, 2, err, sizeof err) == EAW_OK);
        int a = eaw_exr_find(&f->parts[1], "A"), z = eaw_exr_find(&f->parts[1], "Z");
        CHECK(a >= 0 && !f->parts[1].channels[a].data);
        CHECK(z >= 0 && f->parts[1].channels[z].data);
        float *zp = z >= 0 ? f->parts[1].channels[z].data : NULL;
        CHECK(eaw_exr_load(f, 1, NULL, 0, err, sizeof err) == EAW_OK);
        CHECK(z >= 0 && f->parts[1].channels[z].data == zp);
        compare_part(&f->parts[1], &parts[1], 1, 1, 0);
        CHECK(eaw_exr_load(f, 0, NULL, 0, err, sizeof err) == EAW_OK);
        compare_part(&f->parts[0], &parts[0], 1, 1, 0);
        const char *missing[] = {"nope"};
        CHECK(eaw_exr_load(f, 0, missing, 1, err, sizeof err) == EAW_ERR_CHANNELS);
        CHECK(strstr(err, "nope") != NULL);
        CHECK(eaw_exr_load(f, 2, NULL, 0, err, sizeof err) == EAW_ERR_ARG);
        eaw_exr_close(f);
    }
    eaw_part_free(&parts[0]);
    eaw_part_free(&parts[1]);
}

/* Parts of 3 or 4 channels (POV-Ray's half R,G,B; R,G,B half + Z float) decoding only some
 * channels: OpenEXRCore 3.1.5 crashes here unless exrio works around it (DESIGN). */
static void test_partial_small_parts(int nch, eaw_pixel_type last)
{
    eaw_part p;
    CHECK(eaw_part_init(&p, NULL, 300, 300, nch) == EAW_OK);
    const char *rgb[] = {"B", "G", "R", "Z"}; /* file order */
    for (int c = 0; c < nch; c++) {
        CHECK(eaw_part_set_channel(&p, c, rgb[c], c == 3 ? last : EAW_PIXEL_HALF) == EAW_OK);
        for (int i = 0; i < 300 * 300; i++)
            p.channels[c].data[i] = random_half_value();
    }
    char err[256];
    CHECK(eaw_exr_write("small.exr", &p, 1, NULL, NULL, NULL, 0, err, sizeof err) == EAW_OK);
    for (int subset = 1; subset < (1 << nch); subset++) {
        eaw_exr *f = open_ok("small.exr");
        if (!f) continue;
        const char *names[4];
        int nn = 0;
        for (int c = 0; c < nch; c++)
            if (subset & (1 << c)) names[nn++] = rgb[c];
        CHECK(eaw_exr_load(f, 0, names, nn, err, sizeof err) == EAW_OK);
        for (int c = 0; c < nch; c++) {
            int gi = eaw_exr_find(&f->parts[0], rgb[c]);
            CHECK(gi == c);
            const float *d = f->parts[0].channels[gi].data;
            if (!(subset & (1 << c))) {
                CHECK(d == NULL);
                continue;
            }
            CHECK(d && memcmp(d, p.channels[c].data, 300 * 300 * 4) == 0);
        }
        eaw_exr_close(f);
    }
    eaw_part_free(&p);
}

static long file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static unsigned char *slurp(const char *path, long *n)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    *n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)*n + 1);
    if (b && fread(b, 1, (size_t)*n, fp) != (size_t)*n) {
        free(b);
        b = NULL;
    }
    fclose(fp);
    return b;
}

static void spit(const char *path, const void *b, long n)
{
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    if (!fp) return;
    CHECK(fwrite(b, 1, (size_t)n, fp) == (size_t)n);
    fclose(fp);
}

static long find_bytes(const unsigned char *b, long n, const void *pat, long m)
{
    for (long i = 0; i + m <= n; i++)
        if (memcmp(b + i, pat, (size_t)m) == 0) return i;
    return -1;
}

static void put_i32(unsigned char *b, int32_t v)
{
    uint32_t u = (uint32_t)v;
    for (int i = 0; i < 4; i++)
        b[i] = (unsigned char)(u >> (8 * i));
}

/* One-line reason, lower-case start, without the file name (the CLI prefixes it). */
static void check_msg(const char *err, const char *must, const char *path)
{
    CHECK(err[0] >= 'a' && err[0] <= 'z');
    CHECK(strchr(err, '\n') == NULL);
    if (path) CHECK(strstr(err, path) == NULL);
    if (must && !strstr(err, must)) fprintf(stderr, "message '%s' lacks '%s'\n", err, must);
    if (must) CHECK(strstr(err, must) != NULL);
}

static void write_simple(const char *path, int w, int h, int compression)
{
    eaw_part p;
    make_part(&p, NULL, w, h, 0, 0);
    eaw_write_options o;
    eaw_write_options_default(&o);
    o.compression = compression;
    char err[256];
    CHECK(eaw_exr_write(path, &p, 1, NULL, &o, NULL, 0, err, sizeof err) == EAW_OK);
    eaw_part_free(&p);
}

static void test_open_errors(void)
{
    char err[256];
    eaw_exr *f = (eaw_exr *)1;
    CHECK(eaw_exr_open("missing.exr", 0, &f, err, sizeof err) == EAW_ERR_IO);
    CHECK(f == NULL);
    check_msg(err, "No such file or directory", "missing.exr");
    CHECK(eaw_exr_open(".", 0, &f, err, sizeof err) == EAW_ERR_IO);
    check_msg(err, "directory", NULL);
    spit("text.exr", "this is not an image at all\n", 28);
    CHECK(eaw_exr_open("text.exr", 0, &f, err, sizeof err) == EAW_ERR_FORMAT);
    check_msg(err, "not an OpenEXR file", "text.exr");
    spit("empty.exr", "", 0);
    CHECK(eaw_exr_open("empty.exr", 0, &f, err, sizeof err) == EAW_ERR_FORMAT);
    check_msg(err, "not an OpenEXR file", "empty.exr");

    write_simple("good.exr", 64, 64, C_ZIP);
    long n = 0;
    unsigned char *b = slurp("good.exr", &n);
    CHECK(b && n > 1000);
    if (!b) return;
    /* header cut short */
    spit("cut_header.exr", b, 60);
    CHECK(eaw_exr_open("cut_header.exr", 0, &f, err, sizeof err) == EAW_ERR_FORMAT);
    check_msg(err, NULL, "cut_header.exr");
    /* pixel data cut short: the header opens, decoding fails */
    spit("cut_data.exr", b, n * 6 / 10);
    eaw_result r = eaw_exr_open("cut_data.exr", 0, &f, err, sizeof err);
    if (r == EAW_OK) {
        r = eaw_exr_load(f, 0, NULL, 0, err, sizeof err);
        for (int c = 0; c < f->parts[0].nchannels; c++)
            CHECK(!f->parts[0].channels[c].data && !f->parts[0].channels[c].udata);
        eaw_exr_close(f);
    }
    CHECK(r == EAW_ERR_FORMAT);
    check_msg(err, NULL, "cut_data.exr");
    /* garbage inside the compressed data of the last chunks */
    for (long i = n - 400; i < n - 40; i++)
        b[i] ^= 0x5a;
    spit("garbled.exr", b, n);
    r = eaw_exr_open("garbled.exr", 0, &f, err, sizeof err);
    if (r == EAW_OK) {
        r = eaw_exr_load(f, 0, NULL, 0, err, sizeof err);
        eaw_exr_close(f);
    }
    CHECK(r == EAW_ERR_FORMAT);
    check_msg(err, NULL, "garbled.exr");
    free(b);
}

/* Rewrites the dataWindow of a file written by us (box2i: 4 little-endian int32). */
static void patch_data_window(const char *in, const char *out, int32_t x0, int32_t y0, int32_t x1,
                              int32_t y1)
{
    long n = 0;
    unsigned char *b = slurp(in, &n);
    CHECK(b != NULL);
    if (!b) return;
    long at = find_bytes(b, n, "dataWindow\0box2i\0", 17);
    CHECK(at > 0);
    if (at > 0) {
        unsigned char *v = b + at + 17 + 4;
        put_i32(v, x0);
        put_i32(v + 4, y0);
        put_i32(v + 8, x1);
        put_i32(v + 12, y1);
        spit(out, b, n);
    }
    free(b);
}

static void test_limits(void)
{
    char err[256];
    eaw_exr *f = NULL;
    write_simple("lim.exr", 64, 32, C_ZIP); /* 4 channels: 64*32*4*4 = 32768 bytes as float */
    CHECK(eaw_exr_open("lim.exr", 32767, &f, err, sizeof err) == EAW_ERR_LIMIT);
    CHECK(f == NULL);
    check_msg(err, "data window 64x32 needs", "lim.exr");
    CHECK(strstr(err, "--max-memory") != NULL);
    CHECK(eaw_exr_open("lim.exr", 32768, &f, err, sizeof err) == EAW_OK);
    eaw_exr_close(f);

    patch_data_window("lim.exr", "huge.exr", 0, 0, 999999, 999999);
    f = NULL;
    CHECK(eaw_exr_open("huge.exr", (size_t)4 << 30, &f, err, sizeof err) == EAW_ERR_LIMIT);
    check_msg(err, "data window 1000000x1000000 needs", "huge.exr");
    /* 1e12 pixels * 4 channels * 4 bytes = 16e12 bytes = 14901 GiB */
    CHECK(strstr(err, "1.49e+04 GiB") != NULL);
    CHECK(f == NULL);

    /* a window whose width overflows int */
    patch_data_window("lim.exr", "overflow.exr", INT32_MIN + 1, 0, INT32_MAX - 1, 31);
    eaw_result r = eaw_exr_open("overflow.exr", 0, &f, err, sizeof err);
    CHECK(r == EAW_ERR_LIMIT || r == EAW_ERR_FORMAT);
    CHECK(f == NULL);
    check_msg(err, NULL, "overflow.exr");
    patch_data_window("lim.exr", "inverted.exr", 10, 0, 5, 31);
    r = eaw_exr_open("inverted.exr", 0, &f, err, sizeof err);
    CHECK(r == EAW_ERR_FORMAT);
    CHECK(f == NULL);
}

static void test_refusals(void)
{
    char err[256];
    eaw_exr *f = NULL;
    /* subsampled channel: patch xSampling of the first channel entry to 2 */
    write_simple("sub.exr", 64, 32, C_ZIP);
    long n = 0;
    unsigned char *b = slurp("sub.exr", &n);
    CHECK(b != NULL);
    if (b) {
        long at = find_bytes(b, n, "channels\0chlist\0", 16);
        CHECK(at > 0);
        /* size, then name "A\0", pixel type (4), pLinear + reserved (4), xSampling (4) */
        unsigned char *e = b + at + 16 + 4;
        CHECK(e[0] == 'A' && e[1] == 0);
        put_i32(e + 2 + 8, 2);
        spit("sub2.exr", b, n);
        free(b);
        CHECK(eaw_exr_open("sub2.exr", 0, &f, err, sizeof err) == EAW_ERR_UNSUPPORTED);
        check_msg(err, "subsampled", "sub2.exr");
        CHECK(f == NULL);
    }
    /* a view attribute marks one view of a multi-view set */
    eaw_part p;
    make_part(&p, NULL, 8, 8, 0, 0);
    eaw_attr view = {.name = "view", .kind = 1, .s = "left"};
    CHECK(eaw_exr_write("view.exr", &p, 1, NULL, NULL, &view, 1, err, sizeof err) == EAW_OK);
    CHECK(eaw_exr_open("view.exr", 0, &f, err, sizeof err) == EAW_ERR_UNSUPPORTED);
    check_msg(err, "multi-view", "view.exr");
    eaw_part_free(&p);
}

static void test_attributes(void)
{
    char err[256];
    eaw_part p;
    make_part(&p, NULL, 16, 8, 2, 3);
    const char *longattr = "a.very.long.attribute.name.over.31.characters";
    eaw_attr in[5] = {
        {.name = "worldToCamera", .kind = 0},
        {.name = "owner", .kind = 1, .s = "eaw test"},
        {.name = "exposure", .kind = 2, .f = 1.5f},
        {.name = longattr, .kind = 1, .s = "kept"},
        /* Rec.709 primaries, D65 white (ITU-R BT.709) */
        {.name = "chromaticities",
         .kind = 3,
         .m = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f}},
    };
    for (int i = 0; i < 16; i++)
        in[0].m[i] = (float)i * 0.5f - 2.0f;
    CHECK(eaw_exr_write("src.exr", &p, 1, NULL, NULL, in, 5, err, sizeof err) == EAW_OK);
    eaw_exr *src = open_ok("src.exr");
    if (!src) return;
    eaw_attr a;
    CHECK(eaw_exr_get_attr(src, 0, "owner", &a) == EAW_OK && a.kind == 1 &&
          strcmp(a.s, "eaw test") == 0);
    /* copy to a new file, one attribute overridden, another compression, two parts */
    eaw_attr over = {.name = "owner", .kind = 1, .s = "override"};
    eaw_part parts[2];
    make_part(&parts[0], "a", 16, 8, 2, 3);
    make_part(&parts[1], "b", 5, 5, 0, 0);
    eaw_write_options o;
    eaw_write_options_default(&o);
    o.compression = C_PIZ;
    CHECK(eaw_exr_write("copy.exr", parts, 2, src, &o, &over, 1, err, sizeof err) == EAW_OK);
    eaw_exr *f = open_ok("copy.exr");
    if (f) {
        CHECK(f->parts[0].compression == C_PIZ);
        CHECK(eaw_exr_get_attr(f, 0, "worldToCamera", &a) == EAW_OK && a.kind == 0 &&
              memcmp(a.m, in[0].m, sizeof a.m) == 0);
        CHECK(eaw_exr_get_attr(f, 0, "owner", &a) == EAW_OK && strcmp(a.s, "override") == 0);
        CHECK(eaw_exr_get_attr(f, 1, "owner", &a) == EAW_OK && strcmp(a.s, "eaw test") == 0);
        CHECK(eaw_exr_get_attr(f, 0, "exposure", &a) == EAW_OK && a.kind == 2 && a.f == 1.5f);
        CHECK(eaw_exr_get_attr(f, 1, longattr, &a) == EAW_OK && strcmp(a.s, "kept") == 0);
        CHECK(eaw_exr_get_attr(f, 0, "chromaticities", &a) == EAW_OK && a.kind == 3 &&
              memcmp(a.m, in[4].m, 8 * sizeof(float)) == 0);
        CHECK(eaw_exr_get_attr(f, 0, "nothere", &a) == EAW_ERR_CHANNELS);
        CHECK(eaw_exr_get_attr(f, 0, "dataWindow", &a) == EAW_ERR_UNSUPPORTED);
        CHECK(eaw_exr_load(f, 1, NULL, 0, err, sizeof err) == EAW_OK);
        compare_part(&f->parts[1], &parts[1], 1, 1, 0);
        eaw_exr_close(f);
    }
    eaw_exr_close(src);
    eaw_part_free(&p);
    eaw_part_free(&parts[0]);
    eaw_part_free(&parts[1]);
}

static int count_temps(void)
{
    int n = 0;
    DIR *d = opendir(".");
    if (!d) return -1;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".eawtmp-")) {
            n++;
            fprintf(stderr, "left behind: %s\n", e->d_name);
        }
    closedir(d);
    return n;
}

static void test_temp_names(void)
{
    CHECK(eaw_exr_is_temp_name(".out.exr.eawtmp-123-0"));
    CHECK(eaw_exr_is_temp_name("dir/sub/.frame_0001.exr.eawtmp-99999-17"));
    CHECK(!eaw_exr_is_temp_name("out.exr"));
    CHECK(!eaw_exr_is_temp_name(".out.exr"));
    CHECK(!eaw_exr_is_temp_name(".out.exr.eawtmp-12"));
    CHECK(!eaw_exr_is_temp_name(".out.exr.eawtmp-12-"));
    CHECK(!eaw_exr_is_temp_name(".out.exr.eawtmp-1x-2"));
    CHECK(!eaw_exr_is_temp_name("..eawtmp-1-2"));
    CHECK(!eaw_exr_is_temp_name(NULL));
}

static void test_same_file(void)
{
    char err[256];
    write_simple("in.exr", 16, 16, C_ZIP);
    long n0 = 0, n1 = 0;
    unsigned char *before = slurp("in.exr", &n0);
    CHECK(symlink("in.exr", "alias.exr") == 0);
    CHECK(link("in.exr", "hard.exr") == 0);
    eaw_exr *src = open_ok("in.exr");
    if (!src) return;
    CHECK(eaw_exr_load(src, 0, NULL, 0, err, sizeof err) == EAW_OK);
    const char *same[] = {"in.exr", "./in.exr", "alias.exr", "hard.exr"};
    for (int i = 0; i < 4; i++) {
        CHECK(eaw_exr_write(same[i], src->parts, 1, src, NULL, NULL, 0, err, sizeof err) ==
              EAW_ERR_ARG);
        check_msg(err, "output would overwrite the input", same[i]);
    }
    unsigned char *after = slurp("in.exr", &n1);
    CHECK(before && after && n0 == n1 && memcmp(before, after, (size_t)n0) == 0);
    CHECK(eaw_exr_write("other.exr", src->parts, 1, src, NULL, NULL, 0, err, sizeof err) == EAW_OK);
    CHECK(count_temps() == 0);
    eaw_exr_close(src);
    free(before);
    free(after);
}

static void test_atomic_failures(void)
{
    char err[256];
    eaw_part p;
    make_part(&p, NULL, 128, 128, 0, 0);
    CHECK(eaw_exr_write("nodir/out.exr", &p, 1, NULL, NULL, NULL, 0, err, sizeof err) ==
          EAW_ERR_IO);
    check_msg(err, "No such file or directory", "out.exr");
    CHECK(access("nodir", F_OK) != 0);

    /* A full disk, simulated by a file size limit: the old file stays, no temporary is left. */
    spit("keep.exr", "old", 3);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        /* exec, not just fork: OpenMP's thread pool does not survive a fork */
        execl("/proc/self/exe", "test_exrio", "fsize-child", (char *)NULL);
        _exit(4);
    }
    int st = -1;
    CHECK(pid > 0 && waitpid(pid, &st, 0) == pid);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    long n = 0;
    unsigned char *b = slurp("keep.exr", &n);
    CHECK(b && n == 3 && memcmp(b, "old", 3) == 0);
    free(b);
    CHECK(count_temps() == 0);

    /* success replaces the old file */
    CHECK(eaw_exr_write("keep.exr", &p, 1, NULL, NULL, NULL, 0, err, sizeof err) == EAW_OK);
    CHECK(file_size("keep.exr") > 1000);
    CHECK(count_temps() == 0);
    eaw_part_free(&p);
}

/* Chunks compress on several threads but must land in order: same bytes for any count. */
static void test_thread_invariance(void)
{
    eaw_part p;
    make_part(&p, NULL, 200, 300, 0, 0);
    char err[256];
    eaw_write_options o;
    eaw_write_options_default(&o);
    long n1 = 0, n2 = 0;
    o.threads = 1;
    CHECK(eaw_exr_write("t1.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err) == EAW_OK);
    o.threads = 2;
    CHECK(eaw_exr_write("t2.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err) == EAW_OK);
    unsigned char *a = slurp("t1.exr", &n1), *b = slurp("t2.exr", &n2);
    CHECK(a && b && n1 == n2 && memcmp(a, b, (size_t)n1) == 0);
    free(a);
    free(b);
    eaw_exr *f = open_ok("t2.exr");
    if (f) {
        CHECK(eaw_exr_load(f, 0, NULL, 0, err, sizeof err) == EAW_OK);
        compare_part(&f->parts[0], &p, 1, 1, 0);
        eaw_exr_close(f);
    }
    eaw_part_free(&p);
}

/* Run in a fresh process by test_atomic_failures: a write hitting RLIMIT_FSIZE (EFBIG). */
static int fsize_child(void)
{
    char err[256];
    eaw_part p;
    make_part(&p, NULL, 128, 128, 0, 0);
    struct rlimit rl = {20000, 20000};
    signal(SIGXFSZ, SIG_IGN);
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0) return 3;
    eaw_write_options o;
    eaw_write_options_default(&o);
    o.compression = C_NONE;
    eaw_result r = eaw_exr_write("keep.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err);
    eaw_part_free(&p);
    if (r != EAW_ERR_IO) return 1;
    if (!strstr(err, "cannot write: File too large")) {
        fprintf(stderr, "child message: %s\n", err);
        return 2;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "fsize-child") == 0) return fsize_child();
    test_roundtrip_compressions();
    test_half_option();
    test_multipart_and_partial_load();
    test_partial_small_parts(3, EAW_PIXEL_HALF);
    test_partial_small_parts(4, EAW_PIXEL_HALF);
    test_partial_small_parts(4, EAW_PIXEL_FLOAT);
    test_open_errors();
    test_limits();
    test_refusals();
    test_attributes();
    test_same_file();
    test_atomic_failures();
    test_thread_invariance();
    test_temp_names();
    CHECK_DONE();
}
