/* test_auto_varsmooth.c: the variance AOV's extra smoothing before level 0 of auto mode: the row
 * rule (eaw_auto_var_smooth_row) against a direct double computation over ok pixels, and its
 * effect through eaw_filter: a variance AOV alternating between two values along x gives, away
 * from the borders, the same output bits as its constant mean, which it does only when the AOV
 * is smoothed once before level 0 (level 0 carries each tap's own variance to level 1). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "atrous_internal.h"
#include "auto.h"
#include "auto_kernel.h"
#include "check.h"
#include "eaw.h"
#include "testrand.h"

enum { W = 67, H = 41, N = W * H };

static uint64_t rng = 0x2545f4914f6cdd1dull;

/* The row rule over the whole plane, against sums in double taken tap by tap. */
static void check_rule(void)
{
    static float ok[N], var[N], got[N];
    static unsigned char den[N];
    float *v = malloc((2 * W + 2) * sizeof *v);
    for (int i = 0; i < N; i++) {
        ok[i] = test_urand(&rng) < 0.8 ? 1.0f : 0.0f;
        /* var is 0 where ok is 0 (the invariant auto mode keeps); a wide range of values. */
        var[i] = ok[i] > 0 ? (float)exp(8 * test_urand(&rng) - 6) : 0.0f;
    }
    for (int y = 0; y < H; y++)
        eaw_auto_den_row(ok, W, H, y, v, den);
    for (int y = 0; y < H; y++)
        eaw_auto_var_smooth_row(var, den, W, H, y, v, got + (size_t)y * W);
    static const double k[3] = {0.25, 0.5, 0.25};
    double worst = 0;
    int zeros_ok = 1;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const int p = y * W + x;
            if (!(ok[p] > 0)) {
                zeros_ok &= got[p] == 0.0f;
                continue;
            }
            double sv = 0, so = 0;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    const int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qx >= W || qy < 0 || qy >= H) continue;
                    const double kk = k[dx + 1] * k[dy + 1];
                    sv += kk * var[qy * W + qx];
                    so += kk * ok[qy * W + qx];
                }
            const double want = sv / so, err = fabs(got[p] - want) / want;
            if (err > worst) worst = err;
        }
    CHECK(zeros_ok);
    CHECK(worst < 1e-6);
    /* A constant over the ok pixels stays that constant (dyadic: every step exact). */
    for (int i = 0; i < N; i++)
        var[i] = ok[i] > 0 ? 0.375f : 0.0f;
    int exact = 1;
    for (int y = 0; y < H; y++) {
        eaw_auto_var_smooth_row(var, den, W, H, y, v, got + (size_t)y * W);
        for (int x = 0; x < W; x++)
            exact &= got[y * W + x] == var[y * W + x];
    }
    CHECK(exact);
    free(v);
}

/* Two levels of auto mode on a smooth, noise-free-looking colour with a variance AOV a then b;
 * returns the pixels clamped (none expected). */
static long long run(const float *var, float *const out[3])
{
    static float col[3][N], nrm[3][N], pos[3][N];
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const int i = y * W + x;
            const double l = 0.3 + 0.4 * x / W + 0.2 * sin(0.3 * y);
            for (int c = 0; c < 3; c++)
                col[c][i] = (float)(l * (1 - 0.15 * c));
            nrm[0][i] = 0, nrm[1][i] = 0, nrm[2][i] = 1;
            pos[0][i] = 0.01f * x, pos[1][i] = 0.01f * y, pos[2][i] = 0.002f * (float)(x % 7);
        }
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = W;
    f.height = H;
    for (int c = 0; c < 3; c++) {
        f.color[c] = col[c];
        f.normal[c] = nrm[c];
        f.position[c] = pos[c];
    }
    f.variance = var;
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    p.levels = 2;
    p.threads = 1;
    eaw_report r;
    CHECK(eaw_filter(&f, out, &p, &r) == EAW_OK);
    CHECK(r.variance_source == 1);
    return r.pixels_clamped;
}

static void check_effect(void)
{
    static float va[N], vc[N], oa[3][N], oc[3][N];
    float *pa[3] = {oa[0], oa[1], oa[2]}, *pc[3] = {oc[0], oc[1], oc[2]};
    /* Dyadic values, 2^-9 and 3 2^-9: the 3x3 blur of the alternation is exactly their mean
     * 2^-8, with no rounding anywhere in the smoothing. */
    const float a = 1.0f / 512, b = 3.0f / 512, m = 1.0f / 256;
    for (int i = 0; i < N; i++) {
        va[i] = (i % W) % 2 ? b : a;
        vc[i] = m;
    }
    CHECK(run(va, pa) == 0);
    CHECK(run(vc, pc) == 0);
    /* Borders: the renormalised blur of the alternation is not its mean within 1 pixel of
     * them, and two levels carry that 1 + 2 + 4 + 1 pixels in (taps at steps 1 and 2, g3x3). */
    const int M = 12;
    int same = 1, differs_somewhere = 0;
    for (int y = M; y < H - M; y++)
        for (int x = M; x < W - M; x++)
            for (int c = 0; c < 3; c++)
                same &= oa[c][y * W + x] == oc[c][y * W + x];
    for (int i = 0; i < N; i++)
        differs_somewhere |= oa[0][i] != oc[0][i];
    CHECK(same);
    /* The border pixels do differ: the comparison sees the variance at all. */
    CHECK(differs_somewhere);
}

int main(void)
{
    check_rule();
    check_effect();
    CHECK_DONE();
}
