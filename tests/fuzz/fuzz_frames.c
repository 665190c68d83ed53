/* fuzz_frames.c: libFuzzer target: frame specs, frame-number patterns and shard specs. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "frames.h"

/* The input is up to three NUL-separated strings: a frame spec, a pattern, a shard "K/N". */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 3);
    if (!buf) return 0;
    memcpy(buf, data, size);
    memset(buf + size, 0, 3);
    const char *spec = buf;
    const char *pat = spec + strlen(spec) + 1;
    if (pat > buf + size) pat = buf + size;
    const char *shard = pat + strlen(pat) + 1;
    if (shard > buf + size + 1) shard = buf + size + 1;
    char err[512];

    eaw_frames fr;
    memset(&fr, 0, sizeof fr);
    if (eaw_frames_parse(spec, &fr, err, sizeof err) == EAW_OK) {
        /* The documented result: ascending, no duplicates, at most EAW_FRAMES_MAX. */
        if (fr.n > EAW_FRAMES_MAX) abort();
        for (size_t i = 1; i < fr.n; i++)
            if (fr.v[i - 1] >= fr.v[i]) abort();
        int k, n;
        if (eaw_shard_parse(shard, &k, &n, err, sizeof err) == EAW_OK) {
            if (!(k >= 0 && k < n)) abort();
            size_t before = fr.n;
            int lo = fr.n ? fr.v[0] : 0, hi = fr.n ? fr.v[fr.n - 1] : 0;
            eaw_frames_shard(&fr, k, n, (int)(size & 1));
            if (fr.n > before) abort();
            for (size_t i = 0; i < fr.n; i++)
                if (fr.v[i] < lo || fr.v[i] > hi || (i && fr.v[i - 1] >= fr.v[i])) abort();
        }
    }
    eaw_pattern p;
    memset(&p, 0, sizeof p);
    if (eaw_pattern_parse(pat, &p, err, sizeof err) == EAW_OK) {
        if (!eaw_pattern_has_token(pat)) abort();
        /* What a pattern formats, it matches, with the same frame. */
        static const int probe[] = {0, 1, -1, 7, 42, -42, 1001, 99999, 123456789, -2147483647};
        for (size_t i = 0; i < sizeof probe / sizeof probe[0] + (fr.n < 8 ? fr.n : 8); i++) {
            int f = i < sizeof probe / sizeof probe[0] ? probe[i]
                                                       : fr.v[i - sizeof probe / sizeof probe[0]];
            char name[4096];
            int len = eaw_pattern_format(&p, f, name, sizeof name);
            if (len < 0 || (size_t)len >= sizeof name) continue;
            int g = 0;
            if (!eaw_pattern_match(&p, name, &g) || g != f) abort();
        }
        eaw_pattern_free(&p);
    }
    eaw_frames_free(&fr);
    free(buf);
    return 0;
}
