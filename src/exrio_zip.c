/* exrio_zip.c: EXR ZIP/ZIPS chunk coding through libdeflate, loaded at run time when present. */
/* OpenEXRCore 3.1 inflates and deflates with zlib, which takes ~80 % of the time to read a
 * zip-compressed multilayer EXR; libdeflate's whole-buffer coder is 2-3x faster and produces
 * standard zlib streams. It is not a build dependency: libdeflate.so.0 (Debian's libdeflate0) is
 * opened with dlopen on first use and, when it is missing or EAW_NO_LIBDEFLATE is set in the
 * environment, exrio keeps OpenEXRCore's own zlib path. */
#include "exrio_internal.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* libdeflate's ABI (libdeflate.h, stable since 1.0); declared here so that only the runtime
 * library is needed. The result enum is an int; 0 is LIBDEFLATE_SUCCESS. */
typedef void *(*alloc_dec_fn)(void);
typedef void (*free_dec_fn)(void *);
typedef int (*zlib_dec_fn)(void *, const void *, size_t, void *, size_t, size_t *);
typedef void *(*alloc_enc_fn)(int);
typedef void (*free_enc_fn)(void *);
typedef size_t (*zlib_enc_fn)(void *, const void *, size_t, void *, size_t);
typedef size_t (*zlib_bound_fn)(void *, size_t);

static struct {
    alloc_dec_fn alloc_dec;
    free_dec_fn free_dec;
    zlib_dec_fn dec;
    alloc_enc_fn alloc_enc;
    free_enc_fn free_enc;
    zlib_enc_fn enc;
    zlib_bound_fn bound;
    int ok;
} lib;

static pthread_once_t once = PTHREAD_ONCE_INIT;
static int enabled = 1;

static void load(void)
{
    const char *off = getenv("EAW_NO_LIBDEFLATE");
    if (off && *off && strcmp(off, "0") != 0) return;
    void *h = dlopen("libdeflate.so.0", RTLD_NOW | RTLD_LOCAL);
    if (!h) return;
        /* POSIX: a data pointer from dlsym converts to a function pointer through memcpy. */
#define SYM(field, name)                                                                           \
    do {                                                                                           \
        void *s = dlsym(h, name);                                                                  \
        if (!s) return;                                                                            \
        memcpy(&lib.field, &s, sizeof s);                                                          \
    } while (0)
    SYM(alloc_dec, "libdeflate_alloc_decompressor");
    SYM(free_dec, "libdeflate_free_decompressor");
    SYM(dec, "libdeflate_zlib_decompress");
    SYM(alloc_enc, "libdeflate_alloc_compressor");
    SYM(free_enc, "libdeflate_free_compressor");
    SYM(enc, "libdeflate_zlib_compress");
    SYM(bound, "libdeflate_zlib_compress_bound");
#undef SYM
    lib.ok = 1; /* the handle stays open for the life of the process */
}

int eaw_zip_available(void)
{
    pthread_once(&once, load);
    return lib.ok && enabled;
}

int eaw_exr_uses_libdeflate(void)
{
    return eaw_zip_available();
}

void eaw_exr_use_libdeflate(int on)
{
    enabled = on != 0;
}

void *eaw_zip_decoder_new(void)
{
    return eaw_zip_available() ? lib.alloc_dec() : NULL;
}

void eaw_zip_decoder_free(void *d)
{
    if (d) lib.free_dec(d);
}

void *eaw_zip_encoder_new(int level)
{
    return eaw_zip_available() ? lib.alloc_enc(level < 0 ? 4 : level) : NULL;
}

void eaw_zip_encoder_free(void *e)
{
    if (e) lib.free_enc(e);
}

size_t eaw_zip_bound(void *e, size_t n)
{
    return lib.bound(e, n);
}

#if defined(__SSE2__)
/* 16 bytes of the delta code undone: each byte minus the bias, running sum (log-step, byte
 * lanes), plus the running value carried in from the previous block in every lane. */
static inline __m128i undo16(__m128i x, __m128i carry)
{
    x = _mm_sub_epi8(x, _mm_set1_epi8((char)128));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 1));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 2));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 4));
    x = _mm_add_epi8(x, _mm_slli_si128(x, 8));
    return _mm_add_epi8(x, carry);
}

/* Byte 15 in all lanes (SSE2 has no byte shuffle). */
static inline __m128i last_byte(__m128i x)
{
    x = _mm_unpackhi_epi8(x, x);
    x = _mm_shufflehi_epi16(x, 0xFF);
    return _mm_unpackhi_epi64(x, x);
}
#endif

/* Sum of n bytes (the caller reduces it mod 256). */
static size_t byte_sum(const unsigned char *p, size_t n)
{
    size_t sum = 0, j = 0;
#if defined(__SSE2__)
    __m128i acc = _mm_setzero_si128();
    for (; j + 16 <= n; j += 16)
        acc = _mm_add_epi64(
            acc, _mm_sad_epu8(_mm_loadu_si128((const __m128i *)(p + j)), _mm_setzero_si128()));
    sum = (size_t)_mm_cvtsi128_si64(acc) + (size_t)_mm_cvtsi128_si64(_mm_unpackhi_epi64(acc, acc));
#endif
    for (; j < n; j++)
        sum += p[j];
    return sum;
}

/* n pairs of output bytes o[2i] = running value of t1, o[2i+1] = of t2, from *v1, *v2 on. */
static void undo_pairs(const unsigned char *t1, const unsigned char *t2, unsigned char *o, size_t n,
                       unsigned char *v1p, unsigned char *v2p)
{
    unsigned char v1 = *v1p, v2 = *v2p;
    size_t i = 0;
#if defined(__SSE2__)
    __m128i c1 = _mm_set1_epi8((char)v1), c2 = _mm_set1_epi8((char)v2);
    for (; i + 16 <= n; i += 16) {
        __m128i a = undo16(_mm_loadu_si128((const __m128i *)(t1 + i)), c1);
        __m128i b = undo16(_mm_loadu_si128((const __m128i *)(t2 + i)), c2);
        _mm_storeu_si128((__m128i *)(o + 2 * i), _mm_unpacklo_epi8(a, b));
        _mm_storeu_si128((__m128i *)(o + 2 * i + 16), _mm_unpackhi_epi8(a, b));
        c1 = last_byte(a);
        c2 = last_byte(b);
    }
    v1 = (unsigned char)_mm_cvtsi128_si32(c1);
    v2 = (unsigned char)_mm_cvtsi128_si32(c2);
#endif
    for (; i < n; i++) {
        v1 = (unsigned char)(v1 + t1[i] - 128);
        v2 = (unsigned char)(v2 + t2[i] - 128);
        o[2 * i] = v1;
        o[2 * i + 1] = v2;
    }
    *v1p = v1;
    *v2p = v2;
}

/* The ZIP scheme of OpenEXR (ImfZip.cpp; "OpenEXR file layout", ZIP compression): the chunk's
 * bytes are split into even and odd positions (two halves), delta-coded with a +128 bias, then
 * deflated into a zlib stream. Undone in one pass: t[i] = t[i-1] + d[i] - 128 with t[-1] = 128
 * (so t[0] = d[0]) runs over both halves at once, the second starting from the first half's
 * last value, which a byte sum of the first half gives; the halves are re-interleaved on the
 * way out. Only the output ranges asked for are undone: the running values at a range's start
 * are a byte sum (psadbw, several times faster than the running sum) of what lies before. */
eaw_result eaw_zip_undo_ranges(void *d, const void *in, size_t insz, void *out, size_t outsz,
                               unsigned char *scratch, const size_t *ranges, int nranges)
{
    size_t got = 0;
    if (lib.dec(d, in, insz, scratch, outsz, &got) != 0 || got != outsz) return EAW_ERR_FORMAT;
    const unsigned char *t = scratch;
    unsigned char *o = out;
    size_t h = (outsz + 1) / 2, pairs = outsz / 2;
    unsigned char v1 = 128, v2 = (unsigned char)(128u + byte_sum(t, h) - 128u * h);
    size_t pos = 0; /* pairs before pos are accounted for in v1, v2 */
    size_t whole[2] = {0, outsz};
    if (!ranges) ranges = whole, nranges = 1;
    for (int r = 0; r < nranges; r++) {
        size_t i0 = ranges[2 * r] / 2, i1 = (ranges[2 * r + 1] + 1) / 2;
        if (i1 > pairs) i1 = pairs;
        if (i0 < pos) i0 = pos; /* ranges sharing a pair */
        if (i0 > pos) {
            v1 = (unsigned char)(v1 + byte_sum(t + pos, i0 - pos) - 128u * (i0 - pos));
            v2 = (unsigned char)(v2 + byte_sum(t + h + pos, i0 - pos) - 128u * (i0 - pos));
            pos = i0;
        }
        if (i1 > i0) {
            undo_pairs(t + i0, t + h + i0, o + 2 * i0, i1 - i0, &v1, &v2);
            pos = i1;
        }
    }
    /* An odd size ends with a byte of the first half alone. */
    if ((outsz & 1) && nranges && ranges[2 * nranges - 1] >= outsz) {
        v1 = (unsigned char)(v1 + byte_sum(t + pos, pairs - pos) - 128u * (pairs - pos));
        o[outsz - 1] = (unsigned char)(v1 + t[pairs] - 128);
    }
    return EAW_OK;
}

eaw_result eaw_zip_undo(void *d, const void *in, size_t insz, void *out, size_t outsz,
                        unsigned char *scratch)
{
    return eaw_zip_undo_ranges(d, in, insz, out, outsz, scratch, NULL, 0);
}

/* The inverse of eaw_zip_undo, then deflate: even/odd split and delta code in one pass. */
eaw_result eaw_zip_apply(void *e, const void *in, size_t n, void *out, size_t cap, size_t *outn,
                         unsigned char *scratch)
{
    const unsigned char *r = in;
    size_t h = (n + 1) / 2, pairs = n / 2, i = 0;
    unsigned char *t1 = scratch, *t2 = scratch + h;
    /* previous byte of each half in the concatenated buffer: t[-1] = 128 codes t[0] as itself;
     * the second half follows the first half's last (even-position) byte */
    unsigned char p1 = 128, p2 = n ? r[2 * (h - 1)] : 0;
#if defined(__SSE2__)
    const __m128i lo8 = _mm_set1_epi16(0xFF), bias = _mm_set1_epi8((char)128);
    __m128i c1 = _mm_set1_epi8((char)p1), c2 = _mm_set1_epi8((char)p2);
    for (; i + 16 <= pairs; i += 16) {
        __m128i a = _mm_loadu_si128((const __m128i *)(r + 2 * i));
        __m128i b = _mm_loadu_si128((const __m128i *)(r + 2 * i + 16));
        __m128i ev = _mm_packus_epi16(_mm_and_si128(a, lo8), _mm_and_si128(b, lo8));
        __m128i od = _mm_packus_epi16(_mm_srli_epi16(a, 8), _mm_srli_epi16(b, 8));
        __m128i pe = _mm_or_si128(_mm_slli_si128(ev, 1), _mm_srli_si128(c1, 15));
        __m128i po = _mm_or_si128(_mm_slli_si128(od, 1), _mm_srli_si128(c2, 15));
        _mm_storeu_si128((__m128i *)(t1 + i), _mm_add_epi8(_mm_sub_epi8(ev, pe), bias));
        _mm_storeu_si128((__m128i *)(t2 + i), _mm_add_epi8(_mm_sub_epi8(od, po), bias));
        c1 = ev;
        c2 = od;
    }
    if (i) {
        p1 = r[2 * i - 2];
        p2 = r[2 * i - 1];
    }
#endif
    for (; i < pairs; i++) {
        unsigned char ev = r[2 * i], od = r[2 * i + 1];
        t1[i] = (unsigned char)(ev - p1 + 128);
        t2[i] = (unsigned char)(od - p2 + 128);
        p1 = ev;
        p2 = od;
    }
    if (n & 1) t1[pairs] = (unsigned char)(r[n - 1] - p1 + 128);
    size_t k = lib.enc(e, scratch, n, out, cap);
    if (k == 0) return EAW_ERR_NOMEM; /* did not fit cap */
    *outn = k;
    return EAW_OK;
}
