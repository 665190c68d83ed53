/* test_auto_albedo.c: the albedo detail test of auto_albedo.c against a double-precision
 * computation of its formula, the same bits for 1 and 2 threads, and its verdicts: a true
 * albedo (texture x smooth illumination) and a constant one pass, an unrelated one fails. */
#include <math.h>
#include <string.h>

#include "auto.h"
#include "check.h"
#include "eaw.h"
#include "testrand.h"

enum { NMAX = 40 * 700 };

static int W, H, N;
static float col[3][NMAX], alb[3][NMAX], emi[3][NMAX], bgm[NMAX];

static int black(int i)
{
    return alb[0][i] < 0.01f && alb[1][i] < 0.01f && alb[2][i] < 0.01f;
}

/* The formula of auto_albedo.c, literally, in double, over its rows (every s-th and the one
 * below each). */
static double detail(int demod)
{
    double s = 0, k = 0;
    for (int y = 0; y < H; y += eaw_auto_albedo_stride(H))
        for (int x = 0; x < W; x++)
            for (int d = 0; d < 2; d++) {
                int x2 = x + (d == 0), y2 = y + (d == 1);
                if (x2 >= W || y2 >= H) continue;
                int p = y * W + x, q = y2 * W + x2;
                if (bgm[p] != 0 || bgm[q] != 0 || black(p) || black(q)) continue;
                double v[2];
                for (int i = 0; i < 2; i++) {
                    int t = i ? q : p;
                    double c[3];
                    for (int ch = 0; ch < 3; ch++) {
                        c[ch] = (double)col[ch][t] - emi[ch][t];
                        if (demod) c[ch] /= alb[ch][t] >= 0.01f ? alb[ch][t] : 0.01f;
                    }
                    v[i] = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
                }
                double den = fabs(v[0]) + fabs(v[1]);
                if (!(den > 0)) continue;
                s += pow((v[0] - v[1]) / den, 2);
                k++;
            }
    return s / k;
}

static double ratio(int threads)
{
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = W;
    f.height = H;
    for (int c = 0; c < 3; c++) {
        f.color[c] = col[c];
        f.emission[c] = emi[c];
    }
    f.background = bgm;
    const float *a[3] = {alb[0], alb[1], alb[2]};
    double r = -1;
    CHECK(eaw_auto_albedo_detail(&f, a, threads, &r) == EAW_OK);
    return r;
}

/* kind 0: the true albedo (a texture) of smooth noisy illumination; 1: a constant; 2: uniform
 * noise unrelated to the colour. */
static double scene(int kind, int w, int h, uint64_t *rs)
{
    W = w, H = h, N = w * h;
    for (int i = 0; i < N; i++) {
        int x = i % W, y = i / W;
        double il = 0.5 + 0.4 * sin(0.07 * x) * cos(0.05 * y);
        double tex = ((x / 4 + y / 4) % 2) ? 0.8 : 0.15;
        bgm[i] = x < 3 && y < 5; /* a background corner, left out */
        for (int c = 0; c < 3; c++) {
            double a = tex * (0.6 + 0.15 * c);
            double noise = 1 + 0.3 * (test_urand(rs) - 0.5);
            emi[c][i] = (x == 30 && y == 20) ? 2.0f : 0.0f; /* a lamp pixel: taken out */
            col[c][i] = (float)(a * il * noise) + emi[c][i];
            alb[c][i] = kind == 0 ? (float)a : kind == 1 ? 0.5f : (float)test_urand(rs);
            /* Black texels with light on them (left out, as the filter keeps them). */
            if (i % 89 == 0) alb[c][i] = 0;
        }
    }
    double r1 = ratio(1), r2 = ratio(2), ref = detail(1) / detail(0);
    printf("albedo kind %d, %dx%d, row stride %d: ratio %.6f (1 thread) %.6f (2 threads), "
           "reference %.6f\n",
           kind, w, h, eaw_auto_albedo_stride(h), r1, r2, ref);
    CHECK(memcmp(&r1, &r2, sizeof r1) == 0);
    CHECK_NEAR(r1, ref, 1e-4 * ref);
    return r1;
}

int main(void)
{
    uint64_t rs = 0x9e3779b97f4a7c15ull;
    /* Every row, and (700 rows) every second one. */
    for (int t = 0; t < 2; t++) {
        const int w = t ? 40 : 61, h = t ? 700 : 47;
        double tr = scene(0, w, h, &rs), c = scene(1, w, h, &rs), u = scene(2, w, h, &rs);
        CHECK(tr < 1.0);
        CHECK_NEAR(c, 1.0, 1e-5);
        CHECK(u > EAW_AUTO_ALBEDO_RATIO);
    }
    CHECK(eaw_auto_albedo_stride(511) == 1 && eaw_auto_albedo_stride(1080) == 4);
    CHECK_DONE();
}
