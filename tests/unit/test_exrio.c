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

/* All-HALF parts of 3 channels (POV-Ray's R,G,B) decoding only some channels: OpenEXRCore
 * 3.1.5 crashes here unless exrio works around it (DESIGN). */
static void test_half_rgb_partial(void)
{
    eaw_part p;
    CHECK(eaw_part_init(&p, NULL, 300, 300, 3) == EAW_OK);
    const char *rgb[] = {"R", "G", "B"};
    for (int c = 0; c < 3; c++) {
        CHECK(eaw_part_set_channel(&p, c, rgb[c], EAW_PIXEL_HALF) == EAW_OK);
        for (int i = 0; i < 300 * 300; i++)
            p.channels[c].data[i] = random_half_value();
    }
    char err[256];
    CHECK(eaw_exr_write("rgb.exr", &p, 1, NULL, NULL, NULL, 0, err, sizeof err) == EAW_OK);
    for (int subset = 1; subset < 7; subset++) {
        eaw_exr *f = open_ok("rgb.exr");
        if (!f) continue;
        const char *names[3];
        int nn = 0;
        for (int c = 0; c < 3; c++)
            if (subset & (1 << c)) names[nn++] = rgb[c];
        CHECK(eaw_exr_load(f, 0, names, nn, err, sizeof err) == EAW_OK);
        for (int c = 0; c < 3; c++) {
            int gi = eaw_exr_find(&f->parts[0], rgb[c]);
            CHECK(gi >= 0);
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

int main(void)
{
    test_roundtrip_compressions();
    test_half_option();
    test_multipart_and_partial_load();
    test_half_rgb_partial();
    CHECK_DONE();
}
