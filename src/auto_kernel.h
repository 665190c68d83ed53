/* auto_kernel.h: one level of the variance-guided à-trous filter (SVGF, Schied et al. 2017, eq.
 * 1-5), written once and compiled per instruction set by auto_kernel*.c. */
#ifndef EAW_AUTO_KERNEL_H
#define EAW_AUTO_KERNEL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "auto.h"

/* Everything one level reads and writes; planes are width*height floats. */
typedef struct eaw_auto_level {
    int width, height, step, threads;
    const float *in[3];         /* demodulated colour of this level (0 where invalid) */
    const float *lum;           /* its luminance */
    const float *var;           /* its luminance variance */
    const float *ilden;         /* 1 / (σ_l sqrt(g3x3(var)) + ε); 0 = luminance term off */
    const float *valid;         /* 1 = may be a neighbour, 0 = never (background, non-finite) */
    const float *centre;        /* centre tap weight factor: 1, or 0 for a colour to repair */
    const unsigned char *fixed; /* 1 = passed through unchanged (never filtered) */
    const float *normal[3];     /* NULL = term off */
    const float *position[3];   /* NULL = term off */
    const float *ipfoot;        /* 1/footprint^2 per pixel (position term) */
    float inv_sn2;              /* 1/σ_n^2 */
    float inv_sp2;              /* 1/(position_scale * step)^2 */
    const unsigned char *tile_active; /* per row, per EAW_AUTO_TILE segment; NULL = all */
    float *out[3];
    float *out_var;
} eaw_auto_level;

typedef long long (*eaw_auto_level_fn)(const eaw_auto_level *L);

long long eaw_auto_level_scalar(const eaw_auto_level *L);
long long eaw_auto_level_avx2(const eaw_auto_level *L);
long long eaw_auto_level_avx512(const eaw_auto_level *L);

#ifdef EAW_AUTO_KERNEL_IMPL

/* exp(-e) for e >= 0, in float: 2^n by the exponent bits, 2^f (f in (-1,0]) by a degree-7
 * Taylor polynomial of exp(f ln 2) (relative error < 2e-6). Plain arithmetic, so the loops
 * that call it vectorise, and the result is the same wherever it is computed. */
static inline __attribute__((always_inline)) float kexp_neg(float e)
{
    e = fminf(e, 87.0f);
    float t = -e * 1.44269504f;
    int n = (int)t; /* toward zero: f = t - n in (-1, 0] */
    float g = (t - (float)n) * 0.693147181f;
    float p = 1.0f / 5040;
    p = p * g + 1.0f / 720;
    p = p * g + 1.0f / 120;
    p = p * g + 1.0f / 24;
    p = p * g + 1.0f / 6;
    p = p * g + 0.5f;
    p = p * g + 1.0f;
    p = p * g + 1.0f;
    union {
        int32_t i;
        float f;
    } u;
    u.i = (n + 127) << 23;
    return p * u.f;
}

/* B3-spline taps (Dammertz et al. 2010, sec. 3). */
static const float kb3f[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};

/* One row segment [x0, x1) of row y. Flags are compile-time constants after inlining. */
static inline __attribute__((always_inline)) void seg(const eaw_auto_level *L, int y, int x0,
                                                      int x1, int use_n, int use_p)
{
    enum { T = EAW_AUTO_TILE };
    const int w = L->width, h = L->height, s = L->step;
    float sw[T], s0[T], s1[T], s2[T], sv[T];
    const size_t row = (size_t)y * w;
    const float hc = kb3f[2] * kb3f[2];
    for (int x = x0; x < x1; x++) {
        size_t p = row + x;
        float wc = hc * L->centre[p];
        int i = x - x0;
        sw[i] = wc;
        s0[i] = wc * L->in[0][p];
        s1[i] = wc * L->in[1][p];
        s2[i] = wc * L->in[2][p];
        sv[i] = wc * wc * L->var[p];
    }
    const float *lum = L->lum, *ild = L->ilden, *val = L->valid, *ipf = L->ipfoot;
    const float *c0 = L->in[0], *c1 = L->in[1], *c2 = L->in[2], *var = L->var;
    /* An absent guide is never read, but offsetting a NULL pointer is undefined behaviour
     * (UBSan stops on it): point absent planes at the luminance instead. */
    const float *n0 = use_n ? L->normal[0] : lum, *n1 = use_n ? L->normal[1] : lum,
                *n2 = use_n ? L->normal[2] : lum;
    const float *p0 = use_p ? L->position[0] : lum, *p1 = use_p ? L->position[1] : lum,
                *p2 = use_p ? L->position[2] : lum;
    const float isn = L->inv_sn2, isp = L->inv_sp2;
    for (int dy = -2; dy <= 2; dy++) {
        int qy = y + dy * s;
        if (qy < 0 || qy >= h) continue;
        for (int dx = -2; dx <= 2; dx++) {
            if (!dx && !dy) continue;
            const float hw = kb3f[dx + 2] * kb3f[dy + 2];
            const ptrdiff_t off = (ptrdiff_t)dy * s * w + (ptrdiff_t)dx * s;
            int xa = x0, xb = x1;
            if (dx < 0 && xa < -dx * s) xa = -dx * s;
            if (dx > 0 && xb > w - dx * s) xb = w - dx * s;
            /* Row pointers at the tap's offset: unit-stride accesses the loop vectorises. */
            const float *lq = lum + row + off, *lp = lum + row, *ildp = ild + row;
            const float *vq = val + row + off, *ipp = ipf + row;
            const float *c0q = c0 + row + off, *c1q = c1 + row + off, *c2q = c2 + row + off;
            const float *varq = var + row + off;
            const float *n0p = n0 + row, *n1p = n1 + row, *n2p = n2 + row;
            const float *n0q = n0 + row + off, *n1q = n1 + row + off, *n2q = n2 + row + off;
            const float *p0p = p0 + row, *p1p = p1 + row, *p2p = p2 + row;
            const float *p0q = p0 + row + off, *p1q = p1 + row + off, *p2q = p2 + row + off;
#pragma omp simd
            for (int x = xa; x < xb; x++) {
                int i = x - x0;
                float e = fabsf(lp[x] - lq[x]) * ildp[x];
                if (use_n) {
                    float a = n0p[x] - n0q[x], b = n1p[x] - n1q[x], c = n2p[x] - n2q[x];
                    e += (a * a + b * b + c * c) * isn;
                }
                if (use_p) {
                    float a = p0p[x] - p0q[x], b = p1p[x] - p1q[x], c = p2p[x] - p2q[x];
                    e += (a * a + b * b + c * c) * isp * ipp[x];
                }
                float wt = hw * vq[x] * kexp_neg(e);
                sw[i] += wt;
                s0[i] += wt * c0q[x];
                s1[i] += wt * c1q[x];
                s2[i] += wt * c2q[x];
                sv[i] += wt * wt * varq[x];
            }
        }
    }
    for (int x = x0; x < x1; x++) {
        size_t p = row + x;
        int i = x - x0;
        if (sw[i] > 0 && !L->fixed[p]) {
            float inv = 1.0f / sw[i];
            L->out[0][p] = s0[i] * inv;
            L->out[1][p] = s1[i] * inv;
            L->out[2][p] = s2[i] * inv;
            L->out_var[p] = sv[i] * inv * inv;
        } else {
            L->out[0][p] = L->in[0][p];
            L->out[1][p] = L->in[1][p];
            L->out[2][p] = L->in[2][p];
            L->out_var[p] = L->var[p];
        }
    }
}

/* Runs the level; returns how many row segments were passed through untouched. */
static long long level_impl(const eaw_auto_level *L)
{
    enum { T = EAW_AUTO_TILE };
    const int w = L->width, ntile = (w + T - 1) / T;
    const int use_n = L->normal[0] != NULL, use_p = L->position[0] != NULL;
    long long skipped = 0;
#pragma omp parallel for num_threads(L->threads) schedule(static) reduction(+ : skipped)
    for (int y = 0; y < L->height; y++) {
        for (int t = 0; t < ntile; t++) {
            int x0 = t * T, x1 = x0 + T < w ? x0 + T : w;
            if (L->tile_active && !L->tile_active[(size_t)y * ntile + t]) {
                size_t p = (size_t)y * w + x0, k = (size_t)(x1 - x0);
                for (int c = 0; c < 3; c++)
                    memcpy(L->out[c] + p, L->in[c] + p, k * sizeof(float));
                memcpy(L->out_var + p, L->var + p, k * sizeof(float));
                skipped++;
                continue;
            }
            if (use_n && use_p)
                seg(L, y, x0, x1, 1, 1);
            else if (use_n)
                seg(L, y, x0, x1, 1, 0);
            else if (use_p)
                seg(L, y, x0, x1, 0, 1);
            else
                seg(L, y, x0, x1, 0, 0);
        }
    }
    return skipped;
}

#endif /* EAW_AUTO_KERNEL_IMPL */

#endif
