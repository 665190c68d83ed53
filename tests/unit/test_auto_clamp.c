/* test_auto_clamp.c: eaw_report.pixels_clamped counts exactly the fireflies the clamp scales
 * down: isolated x50 pixels on flat, noise-free illumination are clamped and counted, and a
 * flat image without them has nothing clamped. */
#include <string.h>

#include "check.h"
#include "auto.h"
#include "eaw.h"

enum { W = 48, H = 40, N = W * H };

static float col[3][N], var[N], out[3][N];

static long long run(int nfly, const int (*fly)[2])
{
    for (int i = 0; i < N; i++) {
        col[0][i] = 0.4f, col[1][i] = 0.5f, col[2][i] = 0.6f;
        /* Luminance deviation 5% of the pixel mean: the clamp's bound is EAW_AUTO_CLAMP_K
         * deviations above the neighbours' mean. */
        var[i] = 0.025f * 0.025f;
    }
    for (int k = 0; k < nfly; k++)
        for (int c = 0; c < 3; c++)
            col[c][fly[k][1] * W + fly[k][0]] *= 50;
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = W;
    f.height = H;
    for (int c = 0; c < 3; c++)
        f.color[c] = col[c];
    f.variance = var;
    float *o[3] = {out[0], out[1], out[2]};
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    eaw_report r;
    CHECK(eaw_filter(&f, o, &p, &r) == EAW_OK);
    /* Every output is a convex combination of clamped values, and a clamped firefly keeps its
     * chroma at luminance l + k deviations: no green above 0.5 (l + k 0.025) / l. */
    const double l = eaw_luma(0.4f, 0.5f, 0.6f), gmax = 0.5 * (l + EAW_AUTO_CLAMP_K * 0.025) / l;
    for (int k = 0; k < nfly; k++)
        CHECK(out[1][fly[k][1] * W + fly[k][0]] <= gmax * (1 + 1e-5));
    return r.pixels_clamped;
}

int main(void)
{
    /* 6 or more pixels apart: no firefly lies in another's 5x5 window. The corner one has only
     * its in-image neighbours. */
    static const int fly[5][2] = {{8, 8}, {20, 8}, {32, 8}, {8, 24}, {0, 0}};
    long long none = run(0, fly), five = run(5, fly);
    printf("clamped: %lld without fireflies, %lld with 5\n", none, five);
    CHECK(none == 0);
    CHECK(five == 5);
    CHECK_DONE();
}
