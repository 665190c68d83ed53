/* auto_moments.h: the variance estimator's guided high-pass row loop, included once by each
 * per-ISA source file (auto_estimate.c: baseline SSE2; auto_moments_avx2.c, auto_moments_avx512.c).
 */
#ifndef EAW_AUTO_MOMENTS_H
#define EAW_AUTO_MOMENTS_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "auto.h"

/* One row y of the high-pass stage of eaw_auto_var_moments (auto.h): each pixel's squared
 * residual against its guided 3x3 binomial mean into r2, and that residual's gain on unit white
 * noise into g (both 0 where valid is 0). The per-ISA copies give the same bits: each pixel's
 * sums run over its taps in the same order whatever the vector width, and C11 (-std=c11) does
 * not contract a * b + c into an FMA, so -mfma changes nothing. */
typedef void (*eaw_auto_moments_row_fn)(const float *lum, const float *valid,
                                        const float *const normal[3],
                                        const float *const position[3], const float *ipfoot,
                                        int width, int height, int y, float *r2, float *g);
void eaw_auto_moments_row_scalar(const float *lum, const float *valid, const float *const normal[3],
                                 const float *const position[3], const float *ipfoot, int width,
                                 int height, int y, float *r2, float *g);
void eaw_auto_moments_row_avx2(const float *lum, const float *valid, const float *const normal[3],
                               const float *const position[3], const float *ipfoot, int width,
                               int height, int y, float *r2, float *g);
void eaw_auto_moments_row_avx512(const float *lum, const float *valid, const float *const normal[3],
                                 const float *const position[3], const float *ipfoot, int width,
                                 int height, int y, float *r2, float *g);

#ifdef MOMENTS_ROW_FN
/* The bits of a float and back. */
static inline float am_bitsf(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* The high-pass window's guide similarity exp(-e) (normal and position terms at step 1 with the
 * estimator's own sigmas, auto.h) is evaluated as 2^(-e log2 e). */
#define LOG2E 1.4426950408889634
/* Columns per block: the row's accumulators live on the stack (4 x 4 x 256 bytes). */
#define MBLK 256

/* 2^t for t <= 0, the degree-5 fit of atrous_kernel.h (EXP2_C*) in plain C: relative error
 * <= 1.81e-7 (measured on every float in [-1, 0] and a 3e-6 grid down to -126); t < -127 and
 * NaN give 0 (expf gave denormals below 2^-126: weights no sum can notice). Written so that GCC
 * vectorises it for baseline SSE2 with the same bits on any CPU: no FMA (ISO C does not
 * contract), floor by the 1.5 * 2^23 rounding trick (floorf needs SSE4.1), 2^n through the
 * exponent field. */
static inline float exp2_poly(float t)
{
    t = t > -127.0f ? t : -127.0f;
    float r = (t + 12582912.0f) - 12582912.0f; /* nearest integer */
    float n = r > t ? r - 1.0f : r;            /* floor */
    float f = t - n;
    float p = 0.00187757646f * f + 0.00898934063f;
    p = p * f + 0.0558263175f;
    p = p * f + 0.240153611f;
    p = p * f + 0.693153083f;
    p = p * f + 0.99999994f;
    int32_t e = ((int32_t)n + 127) * 8388608; /* << 23; 0 for n = -127 */
    return p * am_bitsf((uint32_t)e);
}

/* The high-pass stage for one block of columns [x0, x1) of row y, for a compile-time choice of
 * guides (so each of the four variants has a branch-free inner loop over x, which vectorises).
 * With the centre's tap H = 1/4 and the neighbours' c_q = h_q w(p, q) (h the 3x3 binomial, w the
 * guide similarity, 0 for an invalid q), S = H + u, u = sum c_q: the residual is
 * r = l(p) - (H l(p) + sum c_q l(q)) / S = -(sum c_q (l(q) - l(p))) / S, and on white noise of
 * unit variance E[r^2] = ((S - H)^2 + sum c_q^2) / S^2 = (u^2 + sum c_q^2) / S^2 exactly: the
 * differences are taken against the centre in float, so a large mean does not cancel. */
static inline __attribute__((always_inline)) void
moments_block(const float *lum, const float *valid, const float *const normal[3],
              const float *const position[3], const float *ipfoot, int width, int height, int y,
              int x0, int x1, int use_n, int use_p, float *r2, float *g)
{
    float su[MBLK], su2[MBLK], s1[MBLK], kp[MBLK];
    const int nb = x1 - x0;
    const size_t o = (size_t)y * width + x0;
    const float kn = (float)(LOG2E / ((double)EAW_AUTO_MOMENTS_SIGMA_N * EAW_AUTO_MOMENTS_SIGMA_N));
    const float kpos =
        (float)(LOG2E / ((double)EAW_AUTO_MOMENTS_POS_SCALE * EAW_AUTO_MOMENTS_POS_SCALE));
    for (int i = 0; i < nb; i++) {
        su[i] = su2[i] = s1[i] = 0;
        kp[i] = use_p ? ipfoot[o + i] * kpos : 0.0f;
    }
    const float *lc = lum + o, *vc = valid + o;
    const float *n0 = use_n ? normal[0] + o : NULL, *n1 = use_n ? normal[1] + o : NULL,
                *n2 = use_n ? normal[2] + o : NULL;
    const float *p0 = use_p ? position[0] + o : NULL, *p1 = use_p ? position[1] + o : NULL,
                *p2 = use_p ? position[2] + o : NULL;
    /* The 8 taps other than the centre, dy outer, dx inner; a tap outside the image leaves the
     * block's edge columns out of its range [lo, hi). */
    for (int dy = -1; dy <= 1; dy++) {
        if (y + dy < 0 || y + dy >= height) continue;
        for (int dx = -1; dx <= 1; dx++) {
            if (!dx && !dy) continue;
            const ptrdiff_t dq = (ptrdiff_t)dy * width + dx;
            const float h = dx && dy ? 0.0625f : 0.125f; /* (1 2 1) x (1 2 1) / 16 */
            const int lo = x0 + dx < 0 ? -dx - x0 : 0;
            const int hi = x1 + dx > width ? width - dx - x0 : nb;
#pragma omp simd
            for (int i = lo; i < hi; i++) {
                float e = 0;
                if (use_n) {
                    float a = n0[i] - n0[i + dq], b = n1[i] - n1[i + dq], c = n2[i] - n2[i + dq];
                    e = (a * a + b * b + c * c) * kn;
                }
                if (use_p) {
                    float a = p0[i] - p0[i + dq], b = p1[i] - p1[i + dq], c = p2[i] - p2[i + dq];
                    e += (a * a + b * b + c * c) * kp[i];
                }
                /* Selects after the arithmetic: an invalid neighbour's guides or value may be
                 * anything, NaN included, and must not reach the sums. */
                const int ok = vc[i + dq] != 0;
                float w = h * exp2_poly(-e), d = lc[i + dq] - lc[i];
                w = ok ? w : 0.0f;
                d = ok ? d : 0.0f;
                su[i] += w;
                su2[i] += w * w;
                s1[i] += w * d;
            }
        }
    }
#pragma omp simd
    for (int i = 0; i < nb; i++) {
        float is = 1.0f / (0.25f + su[i]), r = s1[i] * is;
        float gi = (su[i] * su[i] + su2[i]) * is * is;
        const int ok = vc[i] != 0;
        const float rr = r * r; /* Inf or NaN fail the test: saturated */
        r2[o + i] = ok ? (rr < EAW_AUTO_VAR_MAX ? rr : EAW_AUTO_VAR_MAX) : 0.0f;
        g[o + i] = ok ? gi : 0.0f;
    }
}

void MOMENTS_ROW_FN(const float *lum, const float *valid, const float *const normal[3],
                    const float *const position[3], const float *ipfoot, int width, int height,
                    int y, float *r2, float *g)
{
    const int use_n = normal != NULL, use_p = position != NULL;
    for (int x0 = 0; x0 < width; x0 += MBLK) {
        int x1 = x0 + MBLK < width ? x0 + MBLK : width;
        if (use_n && use_p)
            moments_block(lum, valid, normal, position, ipfoot, width, height, y, x0, x1, 1, 1, r2,
                          g);
        else if (use_n)
            moments_block(lum, valid, normal, position, ipfoot, width, height, y, x0, x1, 1, 0, r2,
                          g);
        else if (use_p)
            moments_block(lum, valid, normal, position, ipfoot, width, height, y, x0, x1, 0, 1, r2,
                          g);
        else
            moments_block(lum, valid, normal, position, ipfoot, width, height, y, x0, x1, 0, 0, r2,
                          g);
    }
}
#endif /* MOMENTS_ROW_FN */

#endif
