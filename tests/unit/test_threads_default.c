/* test_threads_default.c: threads 0 (all cores) gives small frames one thread per
 * EAW_PIXELS_PER_THREAD pixels at most, an explicit count is honoured, and the output is the
 * same bits whichever count runs, in literal and auto mode. */
#include <omp.h>
#include <stdint.h>
#include <string.h>

#include "check.h"
#include "eaw.h"

static float lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (float)(*s >> 8) / 16777216.0f;
}

static void one(int w, int h, int mode)
{
    size_t n = (size_t)w * (size_t)h;
    float *buf = malloc(n * 3 * 6 * sizeof(float));
    CHECK(buf != NULL);
    if (!buf) return;
    uint32_t seed = 7;
    for (size_t i = 0; i < n * 3 * 2; i++)
        buf[i] = lcg(&seed);
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = w;
    f.height = h;
    for (int c = 0; c < 3; c++) {
        f.color[c] = buf + c * n;
        f.normal[c] = buf + (3 + c) * n;
    }
    float *outs[4][3];
    for (int t = 0; t < 4; t++)
        for (int c = 0; c < 3; c++)
            outs[t][c] = t < 1 ? buf + (6 + c) * n : malloc(n * sizeof(float));
    int all = omp_get_max_threads();
    size_t most = n / EAW_PIXELS_PER_THREAD;
    int want0 = most < 1 ? 1 : most < (size_t)all ? (int)most : all;
    for (int t = 0; t < 4; t++) {
        eaw_params p;
        eaw_params_default(&p);
        p.mode = mode;
        p.threads = t; /* 0, then 1, 2, 3 explicitly */
        eaw_report r;
        memset(&r, 0, sizeof r);
        CHECK(outs[t][0] && outs[t][1] && outs[t][2]);
        if (!outs[t][0] || !outs[t][1] || !outs[t][2]) continue;
        CHECK(eaw_filter(&f, outs[t], &p, &r) == EAW_OK);
        CHECK(r.threads_used == (t ? t : want0));
        if (t)
            for (int c = 0; c < 3; c++)
                CHECK(memcmp(outs[t][c], outs[0][c], n * sizeof(float)) == 0);
    }
    for (int t = 1; t < 4; t++)
        for (int c = 0; c < 3; c++)
            free(outs[t][c]);
    free(buf);
}

int main(void)
{
    for (int mode = EAW_MODE_LITERAL; mode <= EAW_MODE_AUTO; mode++) {
        one(64, 40, mode);   /* 2560 pixels: threads 0 runs one */
        one(200, 200, mode); /* 40000: two at most */
    }
    /* The rule itself, whatever this machine's core count. */
    CHECK(2560 / EAW_PIXELS_PER_THREAD == 0 && 40000 / EAW_PIXELS_PER_THREAD == 2);
    CHECK_DONE();
}
