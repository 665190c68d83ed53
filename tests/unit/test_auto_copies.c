/* test_auto_copies.c: the per-ISA copies of auto mode's run (auto_filter.h: baseline, AVX2,
 * AVX-512BW) give the same bits for the same kernel, on a frame with every kind of pixel and on
 * the paths with their own loops (no variance AOV, levels_auto, emission, no albedo). */
#include <stdint.h>
#include <string.h>

#include "atrous_internal.h"
#include "auto_filter.h"
#include "check.h"
#include "eaw.h"

enum { W = 173, H = 91, N = W * H };

static uint32_t rng = 777u;
static float frand(void)
{
    rng = rng * 1664525u + 1013904223u;
    return (float)(rng >> 8) / 16777216.0f;
}

static float pl[19][N];

typedef eaw_result (*copy_fn)(const eaw_frame *, float *const[3], const eaw_params *, eaw_report *,
                              eaw_workspace *);

static int same_bits(const eaw_frame *f, const eaw_params *p, copy_fn a, copy_fn b)
{
    static float oa[3][N], ob[3][N];
    float *pa[3] = {oa[0], oa[1], oa[2]}, *pb[3] = {ob[0], ob[1], ob[2]};
    eaw_report ra, rb;
    memset(&ra, 0, sizeof ra);
    memset(&rb, 0, sizeof rb);
    if (a(f, pa, p, &ra, NULL) != EAW_OK || b(f, pb, p, &rb, NULL) != EAW_OK) return 0;
    return !memcmp(oa, ob, sizeof oa) && ra.levels_run == rb.levels_run &&
           ra.pixels_clamped == rb.pixels_clamped && ra.tiles_skipped == rb.tiles_skipped &&
           ra.position_footprint == rb.position_footprint;
}

int main(void)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int i = y * W + x;
            float alb = (x / 5 + y / 3) % 3 ? 0.7f : 0.2f;
            for (int c = 0; c < 3; c++) {
                pl[c][i] =
                    alb * (0.3f + 0.2f * c) * (0.4f + 1.2f * frand()) * (1 + 20 * (i % 97 == 0));
                pl[3 + c][i] = c == 1 ? 1.0f : x < W / 3 ? 0.0f : 0.5f;
                pl[6 + c][i] = c == 0 ? 0.02f * x : c == 1 ? 0.02f * y : 2.0f + (x > W / 2);
                pl[9 + c][i] = y > H - 5 ? 0.0f : alb; /* black texels at the bottom */
                pl[15 + c][i] = x < 4 ? 0.25f : 0.0f;  /* emission on the left */
            }
            pl[12][i] = 0.001f * (0.5f + frand()) * (y < 10 ? 0.0f : 1.0f); /* noise-free top */
            pl[13][i] = x > W - 4 ? 1.0f : 0.0f;                            /* background */
            pl[14][i] = y == H / 2 && x < 20 ? 0.0f : 1.0f;                 /* alpha 0 */
        }
    pl[1][40 * W + 50] = NAN;
    pl[7][30 * W + 60] = INFINITY;
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = W;
    f.height = H;
    for (int c = 0; c < 3; c++) {
        f.color[c] = pl[c];
        f.normal[c] = pl[3 + c];
        f.position[c] = pl[6 + c];
        f.albedo[c] = pl[9 + c];
        f.emission[c] = pl[15 + c];
    }
    f.variance = pl[12];
    f.background = pl[13];
    f.alpha = pl[14];

    const int has2 = eaw_isa_supported(EAW_ISA_AVX2);
    const int has512 = eaw_isa_supported(EAW_ISA_AVX512) && __builtin_cpu_supports("avx512bw");
    if (!has2) {
        printf("no AVX2 on this CPU: nothing to compare\n");
        return 77;
    }
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    p.threads = 2;
    const char *what[4] = {"variance AOV", "local moments", "levels_auto", "no albedo"};
    for (int v = 0; v < 4; v++) {
        eaw_frame g = f;
        eaw_params q = p;
        if (v == 1) g.variance = NULL;
        if (v == 2) q.levels_auto = 1, q.levels = 8;
        if (v == 3)
            for (int c = 0; c < 3; c++)
                g.albedo[c] = NULL;
        /* The kernel is the same for a given params.isa; only the set-up copy differs. */
        q.isa = EAW_ISA_SCALAR;
        int s2 = same_bits(&g, &q, eaw_auto_filter_sse2, eaw_auto_filter_avx2);
        q.isa = EAW_ISA_AVX2;
        int s2b = same_bits(&g, &q, eaw_auto_filter_sse2, eaw_auto_filter_avx2);
        int s5 = 1;
        if (has512) {
            q.isa = EAW_ISA_AVX512;
            s5 = same_bits(&g, &q, eaw_auto_filter_avx2, eaw_auto_filter_avx512) &&
                 same_bits(&g, &q, eaw_auto_filter_sse2, eaw_auto_filter_avx512);
        }
        printf("%-14s sse2 = avx2 copy: %s / %s, = avx512 copy: %s\n", what[v], s2 ? "yes" : "NO",
               s2b ? "yes" : "NO", has512 ? (s5 ? "yes" : "NO") : "n/a");
        CHECK(s2 && s2b && s5);
    }
    CHECK_DONE();
}
