/* auto_estimate.c: the per-pixel noise variance and position footprint that EAW_MODE_AUTO derives
 * from the frame itself. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "atrous_internal.h"
#include "auto.h"

/* The k-th smallest of v[0..n) by Wirth's selection (Hoare partitions around v[k]), O(n)
 * expected where sorting 2 M footprints took a tenth of auto mode's time at 1080p; afterwards
 * v[0..k) <= v[k] <= v[k+1..n). */
static float select_k(float *v, size_t n, size_t k)
{
    ptrdiff_t l = 0, r = (ptrdiff_t)n - 1, kk = (ptrdiff_t)k;
    while (l < r) {
        float x = v[kk];
        ptrdiff_t i = l, j = r;
        do {
            while (v[i] < x)
                i++;
            while (x < v[j])
                j--;
            if (i <= j) {
                float t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                j--;
            }
        } while (i <= j);
        if (j < kk) l = i;
        if (kk < i) r = j;
    }
    return v[kk];
}

float eaw_auto_median(float *v, size_t n)
{
    if (!n) return 0;
    float hi = select_k(v, n, n / 2);
    if (n % 2) return hi;
    /* The lower middle is the largest of v[0..n/2). */
    float lo = v[0];
    for (size_t i = 1; i < n / 2; i++)
        if (v[i] > lo) lo = v[i];
    return 0.5f * (lo + hi);
}

#define FOOTPRINT_ROW_FN eaw_auto_footprint_row_scalar
#include "auto_footprint.h"

float eaw_auto_footprint(const float *const position[3], const float *valid, int width, int height,
                         int threads, float *ipfoot)
{
    return eaw_auto_footprint_isa(position, valid, width, height, threads, EAW_ISA_AUTO, ipfoot);
}

float eaw_auto_footprint_raw(const float *const position[3], const float *valid, int width,
                             int height, int threads, float *foot)
{
    return eaw_auto_footprint_raw_isa(position, valid, width, height, threads, EAW_ISA_AUTO, foot);
}

float eaw_auto_footprint_isa(const float *const position[3], const float *valid, int width,
                             int height, int threads, eaw_isa isa, float *ipfoot)
{
    const size_t n = (size_t)width * (size_t)height;
    float med = eaw_auto_footprint_raw_isa(position, valid, width, height, threads, isa, ipfoot);
#pragma omp parallel for simd num_threads(threads) schedule(static)
    for (size_t i = 0; i < n; i++)
        ipfoot[i] = eaw_auto_ipfoot(ipfoot[i], med);
    return med;
}

float eaw_auto_footprint_raw_isa(const float *const position[3], const float *valid, int width,
                                 int height, int threads, eaw_isa isa, float *ipfoot)
{
    const size_t n = (size_t)width * (size_t)height;
    /* First the raw footprint (-1 = none), then the median (the caller or
     * eaw_auto_footprint_isa takes the clamped inverse square). A copy of the row loop at the
     * kernel's ISA: the same bits. */
    eaw_auto_footprint_row_fn row = eaw_auto_footprint_row_scalar;
#if defined(__x86_64__) || defined(__i386__)
    if (isa == EAW_ISA_AUTO) isa = eaw_isa_detect();
    if (isa == EAW_ISA_AVX512 && eaw_isa_supported(EAW_ISA_AVX512))
        row = eaw_auto_footprint_row_avx512;
    else if (isa == EAW_ISA_AVX2 && eaw_isa_supported(EAW_ISA_AVX2))
        row = eaw_auto_footprint_row_avx2;
#endif
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int y = 0; y < height; y++)
        row(position, valid, width, height, y, ipfoot);
    /* The median of at most ~256k pixels, evenly spaced (all of them up to 512x512). */
    size_t m = 0, stride = n > 262144 ? n / 262144 : 1;
    float *tmp = malloc((n / stride + 1) * sizeof *tmp);
    float med = 0;
    if (tmp) {
        for (size_t i = 0; i < n; i += stride)
            if (ipfoot[i] > 0) tmp[m++] = ipfoot[i];
        med = eaw_auto_median(tmp, m);
        free(tmp);
    }
    return med;
}

#define MOMENTS_ROW_FN eaw_auto_moments_row_scalar
#include "auto_moments.h"

eaw_result eaw_auto_var_moments(const float *lum, const float *valid, const float *const normal[3],
                                const float *const position[3], const float *ipfoot, int width,
                                int height, int threads, float *var)
{
    return eaw_auto_var_moments_isa(lum, valid, normal, position, ipfoot, width, height, threads,
                                    EAW_ISA_AUTO, var, NULL);
}

/* The 0.9 quantile of a unit normal's square (chi-square, 1 degree of freedom): Phi^-1(0.95)^2.
 * A tile's 0.9 quantile of r^2 / g over this is the variance of Gaussian noise that would give
 * it; its upper tail is the part an edge or a highlight fills first. */
#define CHI2_1_Q90 2.7055435

/* The 0.9 quantile of num / den over tile (tx, ty)'s pixels at even x and y with den > 0 (and
 * num > 0 when pos), through buf ((EAW_AUTO_VAR_TILE / 2)^2 floats); +inf where fewer than
 * EAW_AUTO_VAR_TILE / 4 pixels qualify. Every other pixel of every other row: the selection was
 * a third of the estimator's time at 1080p with all of them. For Gaussian noise 1024 samples
 * give the 0.9 quantile to 5.5% (one standard error, sqrt(0.9 0.1 / m) / f(q) with f the
 * chi-square(1) density there; 2.8% with all 4096), well inside the caps' factors. */
static float tile_q90(const float *num, const float *den, int pos, int width, int height, int tx,
                      int ty, float *buf)
{
    const int T = EAW_AUTO_VAR_TILE;
    size_t m = 0;
    for (int y = ty * T; y < ty * T + T && y < height; y += 2)
        for (int x = tx * T; x < tx * T + T && x < width; x += 2) {
            size_t p = (size_t)y * width + x;
            if (den[p] > 0 && (!pos || num[p] > 0)) buf[m++] = num[p] / den[p];
        }
    if (m < (size_t)T / 4) return INFINITY;
    /* Selection reorders buf; the k-th smallest is the same whatever the order. */
    return select_k(buf, m, (size_t)(0.9 * (double)(m - 1) + 0.5));
}

/* Per tile of EAW_AUTO_VAR_TILE^2 pixels: factor times the 0.9 quantile of num / den over the
 * tile (tile_q90), or +inf. Returns 0, or -1 when out of memory. */
static int tile_caps(const float *num, const float *den, int pos, double factor, int width,
                     int height, int threads, float *cap)
{
    const int T = EAW_AUTO_VAR_TILE, tw = (width + T - 1) / T, th = (height + T - 1) / T;
    int nomem = 0;
#pragma omp parallel num_threads(threads) reduction(| : nomem)
    {
        float *buf = malloc((size_t)(T / 2) * (T / 2) * sizeof *buf);
        nomem = !buf;
#pragma omp for schedule(dynamic, 4)
        for (int t = 0; t < tw * th; t++) {
            if (!buf) continue;
            const float q = tile_q90(num, den, pos, width, height, t % tw, t / tw, buf);
            cap[t] = isinf(q) ? INFINITY : (float)(factor * q);
        }
        free(buf);
    }
    return nomem ? -1 : 0;
}

eaw_result eaw_auto_var_cap_aov(float *var, const float *valid, int width, int height, int threads)
{
    const int T = EAW_AUTO_VAR_TILE, tw = (width + T - 1) / T, th = (height + T - 1) / T;
    float *cap = malloc(((size_t)tw * th + 1) * sizeof *cap);
    /* valid is 0 or 1: the quantile of the ok pixels' positive variances. */
    if (!cap || tile_caps(var, valid, 1, EAW_AUTO_AOV_VAR_CAP, width, height, threads, cap) < 0) {
        free(cap);
        return EAW_ERR_NOMEM;
    }
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int y = 0; y < height; y++) {
        float *vr = var + (size_t)y * width;
        const float *cr = cap + (size_t)(y / T) * tw;
        for (int x = 0; x < width; x++)
            vr[x] = vr[x] < cr[x / T] ? vr[x] : cr[x / T];
    }
    free(cap);
    return EAW_OK;
}

eaw_result eaw_auto_var_moments_isa(const float *lum, const float *valid,
                                    const float *const normal[3], const float *const position[3],
                                    const float *ipfoot, int width, int height, int threads,
                                    eaw_isa isa, float *var, float *scratch)
{
    /* A copy compiled for the kernel's ISA (same bits, auto_moments.h): at 1080p without a
     * variance AOV (every Blender file) the baseline SSE2 loop was the largest single cost of
     * auto mode. */
    if (isa == EAW_ISA_AUTO) isa = eaw_isa_detect();
    eaw_auto_moments_row_fn row = eaw_auto_moments_row_scalar;
#if defined(__x86_64__) || defined(__i386__)
    if (isa == EAW_ISA_AVX512 && eaw_isa_supported(EAW_ISA_AVX512))
        row = eaw_auto_moments_row_avx512;
    else if (isa == EAW_ISA_AVX2 && eaw_isa_supported(EAW_ISA_AVX2))
        row = eaw_auto_moments_row_avx2;
#endif
    const size_t n = (size_t)width * (size_t)height;
    const int T = EAW_AUTO_VAR_TILE, tw = (width + T - 1) / T, th = (height + T - 1) / T;
    float *own = scratch ? NULL : malloc((2 * n + 1) * sizeof *own);
    float *r2 = scratch ? scratch : own, *cap = malloc(((size_t)tw * th + 1) * sizeof *cap);
    float *g = r2 ? r2 + n : NULL;
    if (!r2 || !cap) {
        free(own);
        free(cap);
        return EAW_ERR_NOMEM;
    }
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int y = 0; y < height; y++)
        row(lum, valid, normal, position, ipfoot, width, height, y, r2, g);
    if (tile_caps(r2, g, 0, EAW_AUTO_VAR_CAP / CHI2_1_Q90, width, height, threads, cap) < 0) {
        free(own);
        free(cap);
        return EAW_ERR_NOMEM;
    }
    /* var = sum k r2 / sum k g over the 5x5 binomial k: E[r2] = g sigma^2 for white noise of
     * variance sigma^2 whatever the guides did to each residual, so the ratio estimates sigma^2
     * with each residual counted by its gain; invalid pixels (r2 = g = 0) and taps outside the
     * image drop out of both sums. Vertical then horizontal, in float in a fixed order (the same
     * bits for any thread count). */
    int nomem = 0;
#pragma omp parallel num_threads(threads) reduction(| : nomem)
    {
        float *vr = malloc((2 * (size_t)width + 8) * sizeof *vr), *vg = vr ? vr + width + 4 : NULL;
        nomem = !vr;
#pragma omp for schedule(static)
        for (int y = 0; y < height; y++) {
            if (!vr) continue;
            static const float k[5] = {1, 4, 6, 4, 1};
            /* Two columns of zeros either side stand for the taps outside the image. */
            for (int i = 0; i < 2; i++)
                vr[i] = vg[i] = vr[width + 2 + i] = vg[width + 2 + i] = 0;
            for (int x = 0; x < width; x++)
                vr[x + 2] = vg[x + 2] = 0;
            for (int dy = -2; dy <= 2; dy++) {
                if (y + dy < 0 || y + dy >= height) continue;
                const float *rr = r2 + (size_t)(y + dy) * width, *gr = g + (size_t)(y + dy) * width;
                const float kk = k[dy + 2];
#pragma omp simd
                for (int x = 0; x < width; x++) {
                    vr[x + 2] += kk * rr[x];
                    vg[x + 2] += kk * gr[x];
                }
            }
            const float *vv = valid + (size_t)y * width, *cr = cap + (size_t)(y / T) * tw;
            float *out = var + (size_t)y * width;
#pragma omp simd
            for (int x = 0; x < width; x++) {
                float a = vr[x] + 4 * vr[x + 1] + 6 * vr[x + 2] + 4 * vr[x + 3] + vr[x + 4];
                float b = vg[x] + 4 * vg[x + 1] + 6 * vg[x + 2] + 4 * vg[x + 3] + vg[x + 4];
                float v = b > 1e-6f ? a / b : 0.0f, c = cr[x / T];
                v = v < c ? v : c;
                /* NaN or infinity (from a luminance that overflowed) gives 0, as NaN did in the
                 * plain moments: the level kernel is built with finite math. */
                out[x] = vv[x] != 0 && v > 0 && v <= FLT_MAX ? v : 0.0f;
            }
        }
        free(vr);
    }
    free(own);
    free(cap);
    return nomem ? EAW_ERR_NOMEM : EAW_OK;
}

/* Gain of x - B3(x) on unit white noise: 1 - 2 h(0,0) + sum h^2, h(0,0) = (3/8)^2 and
 * sum h^2 = (sum k^2)^2 = (35/128)^2. */
#define DETAIL_GAIN (1.0 - 2.0 * 0.140625 + (35.0 / 128) * (35.0 / 128))

void eaw_auto_var_mad(const float *lum, const float *valid, int width, int height, int threads,
                      float *var)
{
    static const float k[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};
    const size_t n = (size_t)width * (size_t)height;
    float *det = malloc((n ? n : 1) * sizeof *det);
    if (!det) {
        memset(var, 0, n * sizeof *var);
        return;
    }
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int y = 0; y < height; y++) {
        for (int x = 0; x < width; x++) {
            size_t p = (size_t)y * width + x;
            det[p] = NAN;
            if (!valid[p]) continue;
            /* Interior pixels only: at a border or next to invalid pixels the gain differs. */
            if (x < 2 || y < 2 || x + 2 >= width || y + 2 >= height) continue;
            float s = 0;
            int ok = 1;
            for (int dy = -2; dy <= 2 && ok; dy++)
                for (int dx = -2; dx <= 2; dx++) {
                    size_t q = (size_t)(y + dy) * width + (x + dx);
                    if (!valid[q]) {
                        ok = 0;
                        break;
                    }
                    s += k[dx + 2] * k[dy + 2] * lum[q];
                }
            if (ok) det[p] = fabsf(lum[p] - s);
        }
    }
    const int T = 16;
    int tw = (width + T - 1) / T, th = (height + T - 1) / T;
    float *tile = malloc((size_t)tw * th * sizeof *tile);
    float *all = malloc((n ? n : 1) * sizeof *all);
    if (!tile || !all) {
        memset(var, 0, n * sizeof *var);
        free(tile);
        free(all);
        free(det);
        return;
    }
    size_t na = 0;
    for (size_t i = 0; i < n; i++)
        if (!isnan(det[i])) all[na++] = det[i];
    float gmed = eaw_auto_median(all, na);
    const double scale = 1.0 / (0.6745 * 0.6745 * DETAIL_GAIN);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int t = 0; t < tw * th; t++) {
        float buf[16 * 16];
        int m = 0, ty = t / tw, tx = t % tw;
        for (int y = ty * T; y < ty * T + T && y < height; y++)
            for (int x = tx * T; x < tx * T + T && x < width; x++) {
                float d = det[(size_t)y * width + x];
                if (!isnan(d)) buf[m++] = d;
            }
        float med = m >= 16 ? eaw_auto_median(buf, (size_t)m) : gmed;
        const double v = (double)med * med * scale;
        tile[t] = v < EAW_AUTO_VAR_MAX ? (float)v : EAW_AUTO_VAR_MAX;
    }
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            size_t p = (size_t)y * width + x;
            var[p] = valid[p] ? tile[(y / T) * tw + x / T] : 0.0f;
        }
    free(tile);
    free(all);
    free(det);
}
