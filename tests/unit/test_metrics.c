/* test_metrics.c: every metric of metrics.c against values worked out by hand on tiny images. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "metrics.h"

#define W 16
#define H 16

static float *plane(float v)
{
    float *p = malloc(sizeof(float) * W * H);
    for (int i = 0; i < W * H; i++)
        p[i] = v;
    return p;
}

static void free3(float *p[3])
{
    for (int c = 0; c < 3; c++)
        free(p[c]);
}

/* ref 0.5, test 0.75 in three channels: d = 0.25 exactly in float. */
static void test_constant_offset(void)
{
    float *r[3] = {plane(0.5f), plane(0.5f), plane(0.5f)};
    float *t[3] = {plane(0.75f), plane(0.75f), plane(0.75f)};
    eaw_metrics_opts o;
    eaw_metrics_opts_default(&o);
    eaw_metrics m;
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, NULL, NULL,
                              &o, &m) == EAW_OK);
    CHECK(m.pixels == W * H && m.used == W * H);
    CHECK(m.nonfinite_ref == 0 && m.nonfinite_test == 0);
    CHECK_NEAR(m.mse, 0.0625, 1e-15);
    CHECK_NEAR(m.rmse, 0.25, 1e-15);
    CHECK_NEAR(m.mae, 0.25, 1e-15);
    CHECK_NEAR(m.max_abs, 0.25, 1e-15);
    CHECK(m.max_x == 0 && m.max_y == 0 && m.max_c == 0); /* first in scan order */
    CHECK_NEAR(m.relmse, 0.0625 / 0.26, 1e-14);          /* r^2 + 0.01 = 0.26 */
    CHECK_NEAR(m.mrse, 0.0625 / (0.51 * 0.51), 1e-14);   /* (r + 0.01)^2 */
    CHECK_NEAR(m.smape, 0.25 / 1.26, 1e-14);             /* |x| + |r| + 0.01 = 1.26 */
    CHECK_NEAR(m.psnr, 10 * log10(1 / 0.0625), 1e-12);   /* 12.0412 dB */
    CHECK_NEAR(m.psnr, 12.041199826559248, 1e-9);
    /* Constant windows: sigma = 0, so SSIM = (2 mx my + C1) / (mx^2 + my^2 + C1). */
    CHECK_NEAR(m.ssim, (2 * 0.5 * 0.75 + 1e-4) / (0.25 + 0.5625 + 1e-4), 1e-12);
    CHECK(m.ssim_windows == (W - 10) * (H - 10));

    /* The same with an explicit peak of 2: PSNR grows by 20 log10(2). */
    o.peak = 2.0;
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, NULL, NULL,
                              &o, &m) == EAW_OK);
    CHECK_NEAR(m.psnr, 12.041199826559248 + 6.020599913279624, 1e-9);

    /* A region: only its pixels count, the maximum location is in plane coordinates. */
    t[1][5 * W + 7] = 2.0f;
    eaw_rect rg = {4, 3, 6, 5};
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, &rg, NULL,
                              &o, &m) == EAW_OK);
    CHECK(m.pixels == 30 && m.used == 30);
    CHECK(m.max_x == 7 && m.max_y == 5 && m.max_c == 1);
    CHECK_NEAR(m.max_abs, 1.5, 1e-15);
    CHECK_NEAR(m.mse, (89 * 0.0625 + 2.25) / 90, 1e-15);
    rg.x = 12; /* outside the planes */
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, &rg, NULL,
                              &o, &m) == EAW_ERR_ARG);
    free3(r);
    free3(t);
}

/* One channel, ref 0, two pixels off by 1: the first in scan order is the reported maximum. */
static void test_bad_pixel(void)
{
    float *r = plane(0.0f), *t = plane(0.0f);
    t[1 * W + 2] = 1.0f;
    t[2 * W + 3] = -1.0f;
    eaw_metrics m;
    const float *rr[1] = {r}, *tt[1] = {t};
    eaw_metrics_opts o;
    eaw_metrics_opts_default(&o);
    CHECK(eaw_metrics_compute(rr, tt, 1, W, H, NULL, NULL, &o, &m) == EAW_OK);
    double n = W * H;
    CHECK_NEAR(m.mse, 2 / n, 1e-15);
    CHECK_NEAR(m.mae, 2 / n, 1e-15);
    CHECK_NEAR(m.max_abs, 1.0, 0);
    CHECK(m.max_x == 2 && m.max_y == 1 && m.max_c == 0);
    CHECK_NEAR(m.relmse, 2 * (1 / 0.01) / n, 1e-12); /* r = 0: 1 / 0.01 */
    CHECK_NEAR(m.mrse, 2 * (1 / 0.0001) / n, 1e-9);  /* 1 / (0.01)^2 */
    CHECK_NEAR(m.smape, 2 * (1 / 1.01) / n, 1e-14);
    CHECK_NEAR(m.psnr, 10 * log10(n / 2), 1e-12);

    /* Identical images: zero error, infinite PSNR, SSIM 1, FLIP 0. */
    CHECK(eaw_metrics_compute(rr, rr, 1, W, H, NULL, NULL, &o, &m) == EAW_OK);
    CHECK(m.mse == 0 && m.max_abs == 0 && isinf(m.psnr) && m.psnr > 0);
    CHECK_NEAR(m.ssim, 1.0, 1e-12);
    CHECK_NEAR(m.flip, 0.0, 1e-12);
    free(r);
    free(t);
}

/* NaN and Inf: counted per image, the whole pixel left out of every mean. */
static void test_nonfinite(void)
{
    float *r[3] = {plane(0.5f), plane(0.5f), plane(0.5f)};
    float *t[3] = {plane(0.75f), plane(0.75f), plane(0.75f)};
    t[0][0] = NAN;            /* pixel (0,0), one channel only */
    t[2][W + 1] = INFINITY;   /* pixel (1,1) */
    t[1][W + 1] = -INFINITY;  /* same pixel, second sample */
    r[1][3 * W + 4] = NAN;    /* pixel (4,3) of the reference */
    t[0][5 * W + 5] = 100.0f; /* a finite outlier that must count */
    eaw_metrics_opts o;
    eaw_metrics_opts_default(&o);
    eaw_metrics m;
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, NULL, NULL,
                              &o, &m) == EAW_OK);
    CHECK(m.nonfinite_test == 2 && m.nonfinite_ref == 1);
    CHECK(m.nan_test == 1 && m.inf_test == 2 && m.nan_ref == 1 && m.inf_ref == 0);
    CHECK(m.used == W * H - 3);
    double n = 3.0 * (W * H - 3);
    double d = 99.5;
    CHECK_NEAR(m.mse, ((n - 1) * 0.0625 + d * d) / n, 1e-12);
    CHECK_NEAR(m.mae, ((n - 1) * 0.25 + d) / n, 1e-12);
    CHECK(m.max_x == 5 && m.max_y == 5 && m.max_c == 0);
    CHECK_NEAR(m.max_abs, d, 0);
    CHECK(isfinite(m.relmse) && isfinite(m.mrse) && isfinite(m.smape) && isfinite(m.psnr));
    CHECK_NEAR(m.smape, ((n - 1) * (0.25 / 1.26) + d / (100.5 + 0.01)) / n, 1e-12);
    /* SSIM: every window touching (0,0), (1,1) or (4,3) is left out. Window (ox,oy) covers
     * x in [ox, ox+10]: (4,3) is in ox 0..4, oy 0..3, which holds the windows of the other two.
     * 6x6 windows in all. */
    CHECK(m.ssim_windows == 36 - 20);
    CHECK(isfinite(m.ssim) && isfinite(m.flip));

    /* Nothing finite at all: every mean is NaN, never a number made up. */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < W * H; i++)
            t[c][i] = NAN;
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, NULL, NULL,
                              &o, &m) == EAW_OK);
    CHECK(m.used == 0 && m.nonfinite_test == W * H);
    CHECK(isnan(m.mse) && isnan(m.rmse) && isnan(m.psnr) && isnan(m.ssim) && isnan(m.flip));
    CHECK(isnan(m.max_abs) && m.max_x == -1);

    /* The error map marks non-finite pixels as NaN and averages |x - r| over channels. */
    t[0][0] = 1.0f, t[1][0] = 0.5f, t[2][0] = 0.25f;
    float map[W * H];
    eaw_metrics_error_map((const float *const *)r, (const float *const *)t, 3, W, H, NULL, map);
    CHECK_NEAR(map[0], (0.5 + 0.0 + 0.25) / 3, 1e-7);
    CHECK(isnan(map[1]));
    free3(r);
    free3(t);
}

/* SSIM on a region smaller than the window is undefined (NaN), not a guess. */
static void test_ssim_small(void)
{
    float *r = plane(0.2f), *t = plane(0.3f);
    eaw_rect rg = {0, 0, 10, 16};
    long long nw = -1;
    CHECK(isnan(eaw_ssim_plane(r, t, NULL, W, H, &rg, &nw)) && nw == 0);
    rg.w = 11;
    CHECK_NEAR(eaw_ssim_plane(r, t, NULL, W, H, &rg, &nw),
               (2 * 0.2 * 0.3 + 1e-4) / (0.04 + 0.09 + 1e-4), 1e-6);
    CHECK(nw == 6);
    /* Values are clamped to [0,1] first: 5 and 1 are the same white. */
    float *a = plane(5.0f), *b = plane(1.0f);
    CHECK_NEAR(eaw_ssim_plane(a, b, NULL, W, H, NULL, &nw), 1.0, 1e-12);
    free(r), free(t), free(a), free(b);
}

/* LDR-FLIP of flat images: no features, so FLIP is the redistributed colour term alone.
 * Expected values from the CIE definitions: grey of linear luminance Y has L* = 116 Y^(1/3) - 16
 * and a* = b* = 0, so HyAB = |dL*|; cmax from the published CIELAB (D65) coordinates of the sRGB
 * primaries, green (87.7350, -86.1827, 83.1793) and blue (32.2970, 79.1875, -107.8602), after
 * the Hunt adjustment (a, b scaled by L/100), to the power 0.7; pc 0.4, pt 0.95. */
static void test_flip_flat(void)
{
    double gL = 87.7350, ga = -86.1827 * 0.877350, gb = 83.1793 * 0.877350;
    double bL = 32.2970, ba = 79.1875 * 0.322970, bb = -107.8602 * 0.322970;
    double cmax = pow(fabs(gL - bL) + hypot(ga - ba, gb - bb), 0.7), pcc = 0.4 * cmax;
    /* grey 0.5 against grey 0.25 (linear): below the knee */
    double dL = (116 * cbrt(0.5) - 16) - (116 * cbrt(0.25) - 16);
    double want = 0.95 / pcc * pow(dL, 0.7);
    float *r[3] = {plane(0.5f), plane(0.5f), plane(0.5f)};
    float *t[3] = {plane(0.25f), plane(0.25f), plane(0.25f)};
    eaw_metrics_opts o;
    eaw_metrics_opts_default(&o);
    eaw_metrics m;
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, NULL, NULL,
                              &o, &m) == EAW_OK);
    CHECK_NEAR(m.flip, want, 1e-3 * want);
    CHECK(m.flip_display == 0);
    /* black against white: above the knee, HyAB = 100 */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < W * H; i++)
            r[c][i] = 0.0f, t[c][i] = 1.0f;
    want = 0.95 + (pow(100, 0.7) - pcc) / (cmax - pcc) * 0.05;
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, NULL, NULL,
                              &o, &m) == EAW_OK);
    CHECK_NEAR(m.flip, want, 1e-3 * want);
    /* The display planes, when given, are what FLIP and SSIM see. Encoded sRGB 1 and 0. */
    eaw_display_planes dp = {{r[0], r[1], r[2]}, {r[0], r[1], r[2]}};
    CHECK(eaw_metrics_compute((const float *const *)r, (const float *const *)t, 3, W, H, NULL, &dp,
                              &o, &m) == EAW_OK);
    CHECK(m.flip_display == 1 && m.ssim_display == 1);
    CHECK_NEAR(m.flip, 0.0, 1e-12);
    CHECK_NEAR(m.ssim, 1.0, 1e-12);
    free3(r);
    free3(t);
}

static void test_srgb(void)
{
    /* IEC 61966-2-1 reference points. */
    CHECK_NEAR(eaw_srgb_encode(0.0f), 0.0, 0);
    CHECK_NEAR(eaw_srgb_encode(1.0f), 1.0, 1e-6);
    CHECK_NEAR(eaw_srgb_encode(0.0031308f), 0.04045, 1e-5);
    CHECK_NEAR(eaw_srgb_encode(0.18f), 0.461356, 1e-5);
    CHECK_NEAR(eaw_srgb_encode(2.0f), 1.0, 1e-6);
    CHECK_NEAR(eaw_srgb_encode(-1.0f), 0.0, 0);
}

int main(void)
{
    test_constant_offset();
    test_bad_pixel();
    test_nonfinite();
    test_ssim_small();
    test_flip_flat();
    test_srgb();
    CHECK_DONE();
}
