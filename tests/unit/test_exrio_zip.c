/* test_exrio_zip.c: the libdeflate ZIP/ZIPS path of exrio (src/exrio_zip.c) against
 * OpenEXRCore's own zlib coder: files written by either are read back bit-exactly by the other. */
#include "check.h"
#include "exrio.h"
#include "exrio_internal.h"

#include <stdint.h>
#include <string.h>
#include <unistd.h>

enum { C_ZIPS = 2, C_ZIP = 3 }; /* exr_compression_t values, fixed by the file format */

static uint32_t rng = 987654321u;
static uint32_t rnd(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
}

/* Smooth channels compress; a noise channel (float bits at random) makes chunks that deflate
 * no smaller, which the format stores raw: both chunk kinds occur. */
static void make_part(eaw_part *p, int w, int h, int noisy)
{
    CHECK(eaw_part_init(p, NULL, w, h, 4) == EAW_OK);
    CHECK(eaw_part_set_channel(p, 0, "B", EAW_PIXEL_HALF) == EAW_OK);
    CHECK(eaw_part_set_channel(p, 1, "G", EAW_PIXEL_FLOAT) == EAW_OK);
    CHECK(eaw_part_set_channel(p, 2, "R", EAW_PIXEL_FLOAT) == EAW_OK);
    CHECK(eaw_part_set_channel(p, 3, "id", EAW_PIXEL_UINT) == EAW_OK);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            p->channels[0].data[i] = (float)((x + 2 * y) % 64) * 0.125f; /* exact in half */
            p->channels[1].data[i] = (float)x / (float)w + (float)y * 0.001f;
            uint32_t b = rnd();
            float f;
            memcpy(&f, &b, 4);
            if (!noisy || f != f) f = (float)((x * y) % 7);
            p->channels[2].data[i] = f;
            p->channels[3].udata[i] = (uint32_t)(i / 3);
        }
}

static int same_bits(const eaw_part *a, const eaw_part *b)
{
    size_t n = (size_t)a->width * a->height;
    for (int c = 0; c < b->nchannels; c++) {
        int k = eaw_exr_find(a, b->channels[c].name);
        if (k < 0) return 0;
        const void *x = a->channels[k].data ? (const void *)a->channels[k].data
                                            : (const void *)a->channels[k].udata;
        const void *y = b->channels[c].data ? (const void *)b->channels[c].data
                                            : (const void *)b->channels[c].udata;
        if (!x || !y || memcmp(x, y, n * 4) != 0) return 0;
    }
    return 1;
}

/* Write with one coder, read with each; also a read of one channel only. */
static void cross(int w, int h, int comp, int noisy, int level)
{
    eaw_part p;
    make_part(&p, w, h, noisy);
    for (int wlib = 0; wlib < 2; wlib++) {
        char err[256];
        eaw_write_options o;
        eaw_write_options_default(&o);
        o.compression = comp;
        o.zip_level = level;
        eaw_exr_use_libdeflate(wlib);
        eaw_result r = eaw_exr_write("z.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err);
        if (r != EAW_OK) fprintf(stderr, "write: %s\n", err);
        CHECK(r == EAW_OK);
        for (int rlib = 0; rlib < 2; rlib++) {
            eaw_exr_use_libdeflate(rlib);
            eaw_exr *f = NULL;
            CHECK(eaw_exr_open("z.exr", 0, &f, err, sizeof err) == EAW_OK);
            if (!f) continue;
            CHECK(f->parts[0].compression == comp);
            const char *one[] = {"R"};
            CHECK(eaw_exr_load(f, 0, one, 1, err, sizeof err) == EAW_OK);
            int k = eaw_exr_find(&f->parts[0], "R");
            CHECK(k >= 0 && f->parts[0].channels[k].data &&
                  memcmp(f->parts[0].channels[k].data, p.channels[2].data, (size_t)w * h * 4) == 0);
            CHECK(eaw_exr_load(f, 0, NULL, 0, err, sizeof err) == EAW_OK);
            int ok = same_bits(&f->parts[0], &p);
            if (!ok)
                fprintf(stderr, "%dx%d comp %d noisy %d level %d: written by %s, read by %s\n", w,
                        h, comp, noisy, level, wlib ? "libdeflate" : "zlib",
                        rlib ? "libdeflate" : "zlib");
            CHECK(ok);
            eaw_exr_close(f);
        }
    }
    eaw_exr_use_libdeflate(1);
    unlink("z.exr");
    eaw_part_free(&p);
}

/* Parts of more than 4 channels decode only the channels asked for, and exrio undoes the zip
 * predictor only where those lie: every subset of 6 channels of mixed types, read with
 * libdeflate from a file OpenEXRCore's zlib wrote, equals what was written. Widths make odd
 * line sizes in half channels, and chunks of smooth and random data (stored raw) occur. */
static void test_subsets(void)
{
    static const int sizes[][2] = {{1, 3}, {33, 20}, {130, 37}};
    static const char *const names[6] = {"A", "B", "G", "R", "Z", "id"};
    static const eaw_pixel_type types[6] = {EAW_PIXEL_HALF,  EAW_PIXEL_FLOAT, EAW_PIXEL_HALF,
                                            EAW_PIXEL_FLOAT, EAW_PIXEL_FLOAT, EAW_PIXEL_UINT};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (int comp = C_ZIPS; comp <= C_ZIP; comp++) {
            int w = sizes[s][0], h = sizes[s][1];
            eaw_part p;
            CHECK(eaw_part_init(&p, NULL, w, h, 6) == EAW_OK);
            for (int c = 0; c < 6; c++)
                CHECK(eaw_part_set_channel(&p, c, names[c], types[c]) == EAW_OK);
            for (size_t i = 0; i < (size_t)w * h; i++) {
                p.channels[0].data[i] = (float)(i % 13) * 0.25f; /* exact in half */
                p.channels[1].data[i] = (float)i * 0.001f;
                p.channels[2].data[i] = (float)(rnd() % 2048); /* integers < 2048: exact */
                uint32_t b = rnd() & 0x7F7FFFFFu;              /* finite, random: incompressible */
                memcpy(&p.channels[3].data[i], &b, 4);
                p.channels[4].data[i] = i < (size_t)w * h / 2 ? 1.0f : -2.5f;
                p.channels[5].udata[i] = rnd();
            }
            char err[256];
            eaw_write_options o;
            eaw_write_options_default(&o);
            o.compression = comp;
            eaw_exr_use_libdeflate(0);
            CHECK(eaw_exr_write("s.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err) == EAW_OK);
            eaw_exr_use_libdeflate(1);
            for (int mask = 1; mask < 64; mask++) {
                eaw_exr *f = NULL;
                CHECK(eaw_exr_open("s.exr", 0, &f, err, sizeof err) == EAW_OK);
                if (!f) continue;
                const char *want[6];
                int n = 0;
                for (int c = 0; c < 6; c++)
                    if (mask & (1 << c)) want[n++] = names[c];
                CHECK(eaw_exr_load(f, 0, want, n, err, sizeof err) == EAW_OK);
                for (int c = 0; c < 6; c++) {
                    const eaw_channel *ch =
                        &f->parts[0].channels[eaw_exr_find(&f->parts[0], names[c])];
                    const void *got = ch->data ? (const void *)ch->data : (const void *)ch->udata;
                    const void *ref = p.channels[c].data ? (const void *)p.channels[c].data
                                                         : (const void *)p.channels[c].udata;
                    if (!(mask & (1 << c))) {
                        CHECK(got == NULL);
                        continue;
                    }
                    int same = got && memcmp(got, ref, (size_t)w * h * 4) == 0;
                    if (!same)
                        fprintf(stderr, "%dx%d comp %d mask %d: channel %s differs\n", w, h, comp,
                                mask, names[c]);
                    CHECK(same);
                }
                eaw_exr_close(f);
            }
            unlink("s.exr");
            eaw_part_free(&p);
        }
}

/* The transform's vector loops and their tails: every length 0..300 round-trips. */
static void test_lengths(void)
{
    void *e = eaw_zip_encoder_new(1), *d = eaw_zip_decoder_new();
    CHECK(e && d);
    unsigned char in[300], back[300], scratch[300], out[1024];
    for (size_t n = 0; n <= sizeof in && e && d; n++) {
        for (size_t i = 0; i < n; i++)
            in[i] = (unsigned char)(i % 5 == 0 ? rnd() : i * 7);
        size_t got = 0;
        CHECK(eaw_zip_bound(e, n) <= sizeof out);
        CHECK(eaw_zip_apply(e, in, n, out, sizeof out, &got, scratch) == EAW_OK);
        memset(back, 0xAA, sizeof back);
        CHECK(eaw_zip_undo(d, out, got, back, n, scratch) == EAW_OK);
        if (memcmp(back, in, n) != 0) fprintf(stderr, "length %zu does not round-trip\n", n);
        CHECK(memcmp(back, in, n) == 0);
        /* a stream that inflates to a different size is corrupt */
        if (n > 0) CHECK(eaw_zip_undo(d, out, got, back, n - 1, scratch) == EAW_ERR_FORMAT);
    }
    eaw_zip_encoder_free(e);
    eaw_zip_decoder_free(d);
}

/* One flipped byte inside a chunk's deflate stream is a format error on both paths. */
static void test_corrupt(void)
{
    eaw_part p;
    make_part(&p, 64, 32, 0);
    char err[256];
    CHECK(eaw_exr_write("c.exr", &p, 1, NULL, NULL, NULL, 0, err, sizeof err) == EAW_OK);
    FILE *fp = fopen("c.exr", "r+b");
    CHECK(fp != NULL);
    if (fp) {
        fseek(fp, 0, SEEK_END);
        long sz = ftell(fp);
        /* the last chunk's data ends the file */
        fseek(fp, sz - 40, SEEK_SET);
        int c = fgetc(fp);
        fseek(fp, sz - 40, SEEK_SET);
        fputc(c ^ 0x5A, fp);
        fclose(fp);
    }
    for (int lib = 0; lib < 2; lib++) {
        eaw_exr_use_libdeflate(lib);
        eaw_exr *f = NULL;
        CHECK(eaw_exr_open("c.exr", 0, &f, err, sizeof err) == EAW_OK);
        if (!f) continue;
        eaw_result r = eaw_exr_load(f, 0, NULL, 0, err, sizeof err);
        if (r != EAW_ERR_FORMAT) fprintf(stderr, "lib %d: %d %s\n", lib, (int)r, err);
        CHECK(r == EAW_ERR_FORMAT);
        CHECK(strstr(err, "corrupt") != NULL);
        for (int k = 0; k < f->parts[0].nchannels; k++)
            CHECK(!f->parts[0].channels[k].data && !f->parts[0].channels[k].udata);
        eaw_exr_close(f);
    }
    eaw_exr_use_libdeflate(1);
    unlink("c.exr");
    eaw_part_free(&p);
}

int main(void)
{
    if (!eaw_exr_uses_libdeflate()) {
        printf("libdeflate.so.0 not loadable (or EAW_NO_LIBDEFLATE set): nothing to compare\n");
        return 77;
    }
    test_lengths();
    static const int sizes[][2] = {{1, 1}, {3, 17}, {17, 33}, {64, 16}, {257, 40}};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (int comp = C_ZIPS; comp <= C_ZIP; comp++)
            for (int noisy = 0; noisy < 2; noisy++)
                cross(sizes[s][0], sizes[s][1], comp, noisy, s % 2 ? 1 : 9);
    test_corrupt();
    test_subsets();
    /* levels outside 1..9 are refused */
    eaw_part p;
    make_part(&p, 4, 4, 0);
    eaw_write_options o;
    eaw_write_options_default(&o);
    o.zip_level = 10;
    char err[256];
    CHECK(eaw_exr_write("l.exr", &p, 1, NULL, &o, NULL, 0, err, sizeof err) == EAW_ERR_ARG);
    CHECK(access("l.exr", F_OK) != 0);
    eaw_part_free(&p);
    CHECK_DONE();
}
