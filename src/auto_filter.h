/* auto_filter.h: EAW_MODE_AUTO's whole run (albedo demodulation, variance-guided à-trous levels
 * (SVGF), automatic parameters, background and skips) around the level kernel of auto_kernel.h,
 * included once by each per-ISA source file so that its set-up loops vectorise at that ISA. */
#ifndef EAW_AUTO_FILTER_H
#define EAW_AUTO_FILTER_H

#include "auto.h"

/* One copy of the run per ISA; eaw_auto_filter (auto.c) picks the one of the kernel's ISA.
 * C11 does not contract a * b + c into an FMA, the loops sum floats only in order, and sqrt and
 * division are exact, so every copy gives the same bits (bench_auto, 42 outputs compared; the
 * set-up loops were SSE2 only and took about 0.6x of literal mode's filter time at 1080p). */
eaw_result eaw_auto_filter_sse2(const eaw_frame *frame, float *const out[3],
                                const eaw_params *params, eaw_report *report, eaw_workspace *ws);
eaw_result eaw_auto_filter_avx2(const eaw_frame *frame, float *const out[3],
                                const eaw_params *params, eaw_report *report, eaw_workspace *ws);
eaw_result eaw_auto_filter_avx512(const eaw_frame *frame, float *const out[3],
                                  const eaw_params *params, eaw_report *report, eaw_workspace *ws);

#ifdef AUTO_FILTER_FN
#include <float.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "atrous_internal.h"
#include "auto_kernel.h"

/*
 * What auto mode does (the per-pixel formulas are in auto_kernel.h):
 *
 * - Background pixels (frame->background nonzero) and pixels whose used normal/position is not
 *   finite are passed through unchanged and are never anyone's neighbour.
 * - Emitted light (frame->emission: Blender's Emit + Env, noise-free) is taken out before and
 *   added back after filtering: at 4 spp a pixel half on a lamp has a huge variance that would
 *   otherwise spread the lamp into the surfaces around it (box scene: 9x the relMSE).
 * - Colour is demodulated by max(albedo, EAW_AUTO_ALBEDO_EPS) per channel and multiplied back
 *   after the last level.
 * - The luminance variance of the pixel mean comes from frame->variance (scaled by the
 *   demodulation), or, when that is absent or zero everywhere (a 1-spp render), from the
 *   local moments of a guided high-pass of the demodulated luminance, capped per tile
 *   (eaw_auto_var_moments, auto.h), or a tile-wise MAD of its finest wavelet detail. A variance
 *   AOV is smoothed once more by g3x3 after the clamp (eaw_auto_var_smooth_row; why: at that
 *   pass below).
 * - Before level 0, fireflies are clamped to EAW_AUTO_CLAMP_K noise deviations above their 5x5
 *   neighbours' mean (clamp_fireflies).
 * - Each level i (step 2^i) weights a tap by h(q) exp(-(l(p)-l(q))^2 / (D(p) D(q))
 *   - |N(p)-N(q)|^2/σ_n^2 - |P(p)-P(q)|^2 / (k^2 2^i f(p) f(q))), D = σ_l sqrt(g3x3(Var)) + ε,
 *   f the pixel's world footprint (Schied et al. 2017, eq. 3-5, with Dammertz's position term
 *   made scale-free), and carries the variance as Var' = sum (h w)^2 Var(q) / (sum h w)^2.
 *   SVGF scales the luminance distance by p's deviation alone; the geometric mean of p's and
 *   q's makes w(p, q) = w(q, p), so the row kernel evaluates each pair's exponential once
 *   (12 instead of 24 per pixel, as the literal fast path does). SVGF's luminance term is
 *   exponential, exp(-|dl| / D); the Gaussian one here accepts differences within the noise
 *   more readily and rejects larger ones much more (at |dl| = D/2: e^-0.25 against e^-0.5, at
 *   D: e^-1 both, at 2D: e^-4 against e^-2). Over 4 realisations of each tracer scene at
 *   16 spp, two thirds of the exponential's error on shadows and glossy was bias (hard shadow
 *   and reflection edges blurred); the Gaussian took auto/literal from 0.177/0.259/0.270 to
 *   0.168/0.248/0.246 at 1/4/16 spp at the same σ_l (figures in eawdenoise(1), AUTO MODE).
 * - A non-finite colour (not background) is repaired at each level from its ok neighbours,
 *   weighted by h and the guide terms (it has no luminance), and is nobody's neighbour; one
 *   that no level reaches keeps its input value (as in literal mode).
 * - Pixels whose variance AOV is 0 over their 3x3 neighbourhood (noise-free: emitters, flat
 *   fills) and black texels keep their value and are nobody's neighbour.
 * - Skips (reported): constant normal/position/albedo planes are not evaluated; 64-pixel row
 *   segments with nothing to filter are not computed at any level; levels_auto stops after a
 *   level whose change of the luminance (summed squares) is below EAW_AUTO_LEVEL_TAU times the
 *   propagated variance of its output.
 * Deterministic for any thread count: every pixel is computed alone in a fixed order, and the
 * levels_auto sums are added row by row in order.
 */

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* isfinite() without a branch (the pixel loops vectorise). */
static inline int finite_f(float x)
{
    union {
        float f;
        uint32_t u;
    } v = {x};
    return (v.u & 0x7f800000u) != 0x7f800000u;
}

/* v saturated at +-FLT_MAX: finite illumination times a finite albedo (or plus an emission)
 * can overflow, and finite input gives finite output. */
static inline float sat_f(float v)
{
    v = v < FLT_MAX ? v : FLT_MAX;
    return v > -FLT_MAX ? v : -FLT_MAX;
}

/* Background in auto mode: flagged by frame->background, or alpha 0. */
static inline int is_bg(const float *bgm, const float *alm, size_t i)
{
    return (bgm && bgm[i] != 0) || (alm && alm[i] == 0);
}

/* 1 when plane set pl[0..nc) takes one value over the pixels that are not background. */
static int constant_planes(const float *const *pl, int nc, const float *bgm, const float *alm,
                           size_t n)
{
    for (int c = 0; c < nc; c++) {
        size_t first = n;
        for (size_t i = 0; i < n; i++)
            if (!is_bg(bgm, alm, i)) {
                first = i;
                break;
            }
        if (first == n) return 1;
        float v = pl[c][first];
        if (!isfinite(v)) return 0;
        for (size_t i = first + 1; i < n; i++)
            if (!is_bg(bgm, alm, i) && pl[c][i] != v) return 0;
    }
    return 1;
}

/* The row kernel of an ISA; NULL for EAW_ISA_REFERENCE (the double-precision level loop). */
static eaw_auto_row_fn pick_kernel(eaw_isa want, eaw_isa *used)
{
    if (want == EAW_ISA_AUTO) want = eaw_isa_detect();
    switch (want) {
    case EAW_ISA_REFERENCE:
        *used = EAW_ISA_REFERENCE;
        return NULL;
    case EAW_ISA_AVX512:
        *used = EAW_ISA_AVX512;
        return eaw_auto_row_avx512;
    case EAW_ISA_AVX2:
        *used = EAW_ISA_AVX2;
        return eaw_auto_row_avx2;
    default:
        *used = EAW_ISA_SCALAR;
        return eaw_auto_row_scalar;
    }
}

/* The output pass: the filtered illumination (ir) times the demodulation factor plus the
 * emission; fixed pixels, and pixels to repair that no level reached, keep their input colour.
 * Both sides of each select are loaded unconditionally, or the loops do not vectorise; without
 * albedo the factor is read from a row of ones (eaw_demod_factor(1) = 1). */
typedef struct outpass {
    int w;
    const float *const *col, *const *emi, *const *alb, *ones, *valid;
    const float *ir[3];
    const unsigned char *bg, *fixed, *done;
    float *const *out;
} outpass;

static void output_row(const outpass *P, int y)
{
    const int w = P->w;
    const size_t o = (size_t)y * w;
    /* The three channels in one loop: the masks are read once per pixel, not once per channel.
     * Plain pointers, not arrays of them, or the loop does not vectorise. */
    const float *c0 = P->col[0] + o, *c1 = P->col[1] + o, *c2 = P->col[2] + o;
    const float *r0 = P->ir[0] + o, *r1 = P->ir[1] + o, *r2 = P->ir[2] + o;
    const float *a0 = P->alb ? P->alb[0] + o : P->ones, *a1 = P->alb ? P->alb[1] + o : P->ones,
                *a2 = P->alb ? P->alb[2] + o : P->ones;
    const unsigned char *bgr = P->bg + o, *fxr = P->fixed + o, *dn = P->done + o;
    const float *vr = P->valid + o;
    float *d0 = P->out[0] + o, *d1 = P->out[1] + o, *d2 = P->out[2] + o;
    if (P->emi) {
        const float *e0 = P->emi[0] + o, *e1 = P->emi[1] + o, *e2 = P->emi[2] + o;
#pragma omp simd
        for (int x = 0; x < w; x++) {
            float g0 = a0[x], ex0 = e0[x], cv0 = c0[x];
            float g1 = a1[x], ex1 = e1[x], cv1 = c1[x];
            float g2 = a2[x], ex2 = e2[x], cv2 = c2[x];
            float f0 = bgr[x] ? 1.0f : eaw_demod_factor(g0);
            float f1 = bgr[x] ? 1.0f : eaw_demod_factor(g1);
            float f2 = bgr[x] ? 1.0f : eaw_demod_factor(g2);
            float v0 = r0[x] * f0 + (finite_f(ex0) ? ex0 : 0.0f);
            float v1 = r1[x] * f1 + (finite_f(ex1) ? ex1 : 0.0f);
            float v2 = r2[x] * f2 + (finite_f(ex2) ? ex2 : 0.0f);
            d0[x] = fxr[x] | (!(vr[x] > 0) & !dn[x]) ? cv0 : sat_f(v0);
            d1[x] = fxr[x] | (!(vr[x] > 0) & !dn[x]) ? cv1 : sat_f(v1);
            d2[x] = fxr[x] | (!(vr[x] > 0) & !dn[x]) ? cv2 : sat_f(v2);
        }
    } else {
#pragma omp simd
        for (int x = 0; x < w; x++) {
            float g0 = a0[x], cv0 = c0[x], g1 = a1[x], cv1 = c1[x], g2 = a2[x], cv2 = c2[x];
            float f0 = bgr[x] ? 1.0f : eaw_demod_factor(g0);
            float f1 = bgr[x] ? 1.0f : eaw_demod_factor(g1);
            float f2 = bgr[x] ? 1.0f : eaw_demod_factor(g2);
            float v0 = r0[x] * f0, v1 = r1[x] * f1, v2 = r2[x] * f2;
            d0[x] = fxr[x] | (!(vr[x] > 0) & !dn[x]) ? cv0 : sat_f(v0);
            d1[x] = fxr[x] | (!(vr[x] > 0) & !dn[x]) ? cv1 : sat_f(v1);
            d2[x] = fxr[x] | (!(vr[x] > 0) & !dn[x]) ? cv2 : sat_f(v2);
        }
    }
}

/* Runs every row of a level (rows in the order r, r+s, r+2s, ... as in atrous_fast.c, so the
 * source rows and weight rows a row needs were mostly just used by the row before); returns the
 * row segments skipped, or -1 when out of memory. Each output depends only on the level's input
 * and a fixed tap order, so any thread count gives the same bits. With fin, each row's output
 * pass follows its kernel row at once, reading the row the kernel just wrote (a row's kernel
 * writes only that row of the level's output). */
static long long run_level(const eaw_auto_level *L, eaw_auto_row_fn row, const outpass *fin,
                           int *order, int threads)
{
    if (!row) {
        eaw_auto_level_reference(L, threads);
        return 0;
    }
    int k = 0;
    for (long long r0 = 0; r0 < L->s && r0 < L->h; r0++)
        for (long long y = r0; y < L->h; y += L->s)
            order[k++] = (int)y;
    long long skipped = 0;
    int nomem = 0;
#pragma omp parallel num_threads(threads) reduction(+ : skipped) reduction(| : nomem)
    {
        eaw_ring ring = eaw_ring_new(L->w);
        eaw_auto_arows arows = eaw_auto_arows_new(L->w);
        nomem = ring.w == NULL || arows.buf == NULL;
        unsigned csr = eaw_fp_enter();
#pragma omp for schedule(static)
        for (int i = 0; i < L->h; i++)
            if (!nomem) {
                skipped += row(L, order[i], &ring, &arows);
                if (fin) output_row(fin, order[i]);
            }
        eaw_fp_leave(csr);
        free(ring.w);
        free(arows.buf);
    }
    return nomem ? -1 : skipped;
}

/* The median of v over the pixels with ok > 0, on an even sample of at most ~4k of them (enough
 * for a cap; it is taken at every level). */
static float sampled_median(const float *v, const float *ok, size_t n)
{
    size_t m = 0, stride = n > 4096 ? n / 4096 : 1;
    float *smp = malloc((n / stride + 1) * sizeof *smp);
    if (!smp) return INFINITY; /* no cap */
    for (size_t i = 0; i < n; i += stride)
        if (ok[i] > 0) smp[m++] = v[i];
    float med = eaw_auto_median(smp, m);
    free(smp);
    return med;
}

/* A pixel whose colour is not finite (its guides are) takes the level's ok neighbours, weighted
 * by h and the guide terms only (it has no luminance of its own), and stays nobody's neighbour;
 * with no ok neighbour at this step it keeps what it had (the kernel passed it through). It looks
 * at all 25 taps even where the level takes 3x3 (auto.h), so that five levels repair a hole of
 * non-finite pixels about 64 wide, not 32: a repaired pixel is never a neighbour, so only its own
 * taps can reach finite ones. */
static void repair(const eaw_auto_level *L, const size_t *idx, size_t nrep, unsigned char *done,
                   int threads)
{
    static const double k[5] = {1.0 / 16, 1.0 / 4, 3.0 / 8, 1.0 / 4, 1.0 / 16};
    const int w = L->w, h = L->h;
    const long long s = L->s;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (size_t r = 0; r < nrep; r++) {
        size_t p = idx[r];
        int x = (int)(p % (size_t)w), y = (int)(p / (size_t)w);
        double sw = 0, sc[3] = {0, 0, 0};
        for (int j = 0; j < 5; j++) {
            long long qy = y + (j - 2) * s;
            if (qy < 0 || qy >= h) continue;
            for (int i = 0; i < 5; i++) {
                long long qx = x + (i - 2) * s;
                if (qx < 0 || qx >= w) continue;
                size_t q = (size_t)(qy * w + qx);
                if (!(L->ok[q] > 0)) continue;
                double wt = k[i] * k[j] * exp(-eaw_auto_guide_exponent(L, p, q));
                sw += wt;
                for (int c = 0; c < 3; c++)
                    sc[c] += wt * L->c[c][q];
            }
        }
        if (sw > 0) {
            for (int c = 0; c < 3; c++)
                L->o[c][p] = (float)(sc[c] / sw);
            L->ovar[p] = 0;
            done[p] = 1;
        }
    }
}

/* The firefly clamp (before level 0): a pixel whose demodulated luminance lies more than
 * EAW_AUTO_CLAMP_K noise deviations above the mean of its 5x5 neighbours (binomial weights
 * (1 4 6 4 1)/16 squared, ok pixels only, taps outside the image dropped, the pixel itself left
 * out; the deviation is the square root of the neighbours' mean variance) is scaled down to
 * that bound, colour and variance alike, keeping its chroma. A firefly's own variance, spread by
 * g3x3, otherwise widens its neighbours' luminance tolerance, and the levels smear it into a
 * blotch; the clamp trades that for a small loss of energy (figures in eawdenoise(1), AUTO
 * MODE). One sweep takes the sums row by row into fac (the scale, 1 where nothing is clamped),
 * a second applies it (also to lum when given), so every pixel sees the unclamped image and any
 * thread count gives the same bits. va is 0 where ok is 0. The first sweep, which reads ok's
 * rows anyway, also writes den (auto_kernel.h). */
static int clamp_fireflies(float *const c[3], float *va, float *lum, const float *ok, int w, int h,
                           int threads, float k, float *fac, unsigned char *den,
                           long long *nclamped)
{
    static const float k5[5] = {1.0f / 16, 4.0f / 16, 6.0f / 16, 4.0f / 16, 1.0f / 16};
    const size_t n = (size_t)w * (size_t)h;
    const size_t B = (size_t)w + 4; /* a row buffer with two pads at each end */
    long long nc = 0;
    int nomem = 0;
#pragma omp parallel num_threads(threads) reduction(+ : nc) reduction(| : nomem)
    {
        /* vl, vv, vo: the other rows' column sums; cl, cv, co: the pixel's own row; then den's
         * scratch (2 w + 2). */
        float *buf = calloc(8 * B, sizeof *buf);
        nomem = buf == NULL;
        float *vl = buf, *vv = buf ? buf + B : NULL, *vo = buf ? buf + 2 * B : NULL;
        float *cl = buf ? buf + 5 * B : NULL, *cv = buf ? buf + 6 * B : NULL,
              *co = buf ? buf + 7 * B : NULL;
#pragma omp for schedule(static)
        for (int y = 0; y < h; y++) {
            if (!buf) continue;
            eaw_auto_den_row(ok, w, h, y, buf + 3 * B, den);
            /* Down the columns, the pixel's own row apart (the pads at both ends stay 0): the
             * neighbours' sums are taken without the pixel itself, not as the whole window's
             * minus its own share, which a firefly of 1e19 cancels to rounding noise (its bound
             * then came out at 1e11, or negative, and it was not clamped). */
            for (int x = 0; x < w; x++)
                vl[x + 2] = vv[x + 2] = vo[x + 2] = 0;
            for (int j = -2; j <= 2; j++) {
                if (y + j < 0 || y + j >= h) continue;
                const size_t o = (size_t)(y + j) * w;
                const float g = k5[j + 2];
                const float *c0 = c[0] + o, *c1 = c[1] + o, *c2 = c[2] + o, *okr = ok + o,
                            *var = va + o;
                float *pl = (j ? vl : cl) + 2, *pv = (j ? vv : cv) + 2, *po = (j ? vo : co) + 2;
                if (j) {
#pragma omp simd
                    for (int x = 0; x < w; x++) {
                        float q = okr[x] > 0 ? 1.0f : 0.0f;
                        pl[x] += g * q * eaw_luma(c0[x], c1[x], c2[x]);
                        pv[x] += g * var[x];
                        po[x] += g * q;
                    }
                } else {
#pragma omp simd
                    for (int x = 0; x < w; x++) {
                        float q = okr[x] > 0 ? 1.0f : 0.0f;
                        pl[x] = q * eaw_luma(c0[x], c1[x], c2[x]);
                        pv[x] = var[x];
                        po[x] = q;
                    }
                }
            }
            /* Along the row, and the bound (selects, so that the loop vectorises). */
            const size_t o = (size_t)y * w;
            const float *c0 = c[0] + o, *c1 = c[1] + o, *c2 = c[2] + o, *okr = ok + o;
            float *fr = fac + o;
            const float g0 = k5[2];
#pragma omp simd
            for (int x = 0; x < w; x++) {
                const float sl = k5[0] * vl[x] + k5[1] * vl[x + 1] + k5[2] * vl[x + 2] +
                                 k5[3] * vl[x + 3] + k5[4] * vl[x + 4] +
                                 g0 * (k5[0] * cl[x] + k5[1] * cl[x + 1] + k5[3] * cl[x + 3] +
                                       k5[4] * cl[x + 4]);
                const float sv = k5[0] * vv[x] + k5[1] * vv[x + 1] + k5[2] * vv[x + 2] +
                                 k5[3] * vv[x + 3] + k5[4] * vv[x + 4] +
                                 g0 * (k5[0] * cv[x] + k5[1] * cv[x + 1] + k5[3] * cv[x + 3] +
                                       k5[4] * cv[x + 4]);
                const float dn = k5[0] * vo[x] + k5[1] * vo[x + 1] + k5[2] * vo[x + 2] +
                                 k5[3] * vo[x + 3] + k5[4] * vo[x + 4] +
                                 g0 * (k5[0] * co[x] + k5[1] * co[x + 1] + k5[3] * co[x + 3] +
                                       k5[4] * co[x + 4]); /* the neighbours' weight */
                const int use = (okr[x] > 0) & (dn > 1.0f / 32);
                const float d = use ? dn : 1.0f;
                const float lp = eaw_luma(c0[x], c1[x], c2[x]);
                const float mean = sl / d, vn = sv / d;
                const float bound = mean + k * sqrtf(vn > 0 ? vn : 0.0f);
                const int cl_ = use & (lp > bound) & (bound > 0);
                fr[x] = cl_ ? bound / (cl_ ? lp : 1.0f) : 1.0f;
            }
        }
#pragma omp for schedule(static)
        for (size_t i = 0; i < n; i++) {
            const float f = fac[i];
            if (f == 1.0f) continue;
            for (int ch = 0; ch < 3; ch++)
                c[ch][i] *= f;
            va[i] *= f * f;
            if (lum) lum[i] *= f;
            nc++;
        }
        free(buf);
    }
    *nclamped = nc;
    return nomem ? -1 : 0;
}

eaw_result AUTO_FILTER_FN(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                          eaw_report *report, eaw_workspace *ws)
{
    const int w = frame->width, h = frame->height;
    const size_t n = (size_t)w * (size_t)h;
    const int threads = params->threads; /* > 0: eaw_filter resolved 0 */
    const int skip = !params->no_skip;
    if (params->isa != EAW_ISA_AUTO && !eaw_isa_supported(params->isa)) return EAW_ERR_ISA;
    if (params->sigma_luminance < 0 || params->auto_sigma_normal < 0 ||
        params->position_scale < 0 || params->variance_estimator < 0 ||
        params->variance_estimator > 2)
        return EAW_ERR_ARG;
    eaw_isa isa_used;
    eaw_auto_row_fn kernel = pick_kernel(params->isa, &isa_used);
    double t0 = now_s();

    /* 8 planes (9 with levels_auto), one of them touched only when β needs its own: first
     * touching fresh memory costs (page faults, page clearing), so the demodulation factors are
     * recomputed rather than kept, α is computed per row inside the level kernel, planes not
     * live at the same time are shared, and the caller's output planes serve as one of the two
     * sets of level planes (below). */
    const size_t NF = params->levels_auto ? 9 : 8;
    const int ntile = (w + EAW_AUTO_TILE - 1) / EAW_AUTO_TILE;
    float *mem = eaw_ws_get(ws, EAW_WS_AUTO_PLANES, NF * n * sizeof(float));
    unsigned char *bytes = eaw_ws_get(ws, EAW_WS_AUTO_BYTES, 4 * n + (size_t)ntile * h);
    int *order = malloc((size_t)h * sizeof *order);
    /* Allocated further on; every exit goes through done:, which frees them all. */
    float *gcopy = NULL, *ones = NULL;
    size_t *repidx = NULL;
    double *rowsum = NULL;
    eaw_result res = EAW_OK;
    if (!mem || !bytes || !order) goto nomem;
    /* Level i reads ia and writes ib, then they swap: out (which may not alias the input, eaw.h)
     * is the set the last level writes, so the output pass works in place on pages the caller
     * owns (a levels_auto stop on the other parity reads ia into out: the same values). */
    float *ia[3], *ib[3];
    for (int c = 0; c < 3; c++) {
        ia[c] = params->levels % 2 ? mem + (size_t)c * n : out[c];
        ib[c] = params->levels % 2 ? out[c] : mem + (size_t)c * n;
    }
    /* vb and β's own plane are next to each other: the moments estimator's scratch. */
    float *va = mem + 3 * n, *valid = mem + 4 * n, *ipfoot = mem + 5 * n;
    float *vb = mem + 6 * n, *beta = mem + 7 * n;
    /* The luminance is needed by the estimators (before level 0 writes ib) and by levels_auto. */
    float *lum = params->levels_auto ? mem + 8 * n : ib[1];
    unsigned char *fixed = bytes, *bg = bytes + n, *done = bytes + 2 * n, *den = bytes + 3 * n;
    unsigned char *active = bytes + 4 * n;

    /* Which terms run: an absent or (with skips) constant AOV is not evaluated. */
    /* Alpha 0 is handled as background: untouched, and nobody's neighbour. */
    const float *bgm = frame->background, *alm = frame->alpha;
    int terms_skipped = 0;
    const float *const *nrm = frame->normal[0] ? frame->normal : NULL;
    const float *const *pos = frame->position[0] ? frame->position : NULL;
    const float *const *alb = frame->albedo[0] ? frame->albedo : NULL;
    const float *const *emi = frame->emission[0] ? frame->emission : NULL;
    if (nrm && skip && constant_planes(nrm, 3, bgm, alm, n)) nrm = NULL, terms_skipped |= 1;
    if (pos && skip && constant_planes(pos, 3, bgm, alm, n)) pos = NULL, terms_skipped |= 2;
    if (alb && skip && constant_planes(alb, 3, bgm, alm, n)) alb = NULL, terms_skipped |= 4;
    /* An albedo that does not explain the colour would shift its mean (auto_albedo.c). */
    double albdetail = 0;
    int albrejected = 0;
    if (alb && !params->force_albedo) {
        if (eaw_auto_albedo_detail(frame, alb, threads, &albdetail) != EAW_OK) goto nomem;
        if (!(albdetail <= EAW_AUTO_ALBEDO_RATIO)) alb = NULL, albrejected = 1;
    }

    /* Per pixel: fixed (background, guide not finite, black texel), valid (= ok: filtered and
     * a neighbour), the demodulation factor and the demodulated colour; in the same sweep the
     * variance AOV scaled by the demodulation (to va), whether it has any positive sample, and
     * the report's count of non-finite colour samples. Rows without an AOV read a row of zeros
     * (or ones) instead, so the inner loop has no branches. The luminance plane is written
     * only when it may be needed (levels_auto, or no variance AOV: the estimators). Alpha 0 is
     * handled as background: untouched, and nobody's neighbour. */
    const float *fv = frame->variance;
    const int need_lum = params->levels_auto || !fv;
    long long nbg = 0, nbadg = 0, lcount = 0, nonfinite = 0, nalpha0 = 0, nrep0 = 0;
    double lsum = 0;
    int nomem = 0, vany = 0, eany = 0;
#pragma omp parallel num_threads(threads)                                                          \
    reduction(+ : nbg, lsum, lcount, nbadg, nonfinite, nalpha0, nrep0)                              \
    reduction(| : nomem, vany, eany)
    {
        float *zrow = calloc((size_t)w, sizeof *zrow), *orow = malloc((size_t)w * sizeof *orow);
        float *lrow = malloc((size_t)w * sizeof *lrow);
        nomem = !zrow || !orow || !lrow;
        for (int x = 0; x < w && orow; x++)
            orow[x] = 1.0f;
#pragma omp for schedule(static)
        for (int y = 0; y < h; y++) {
            if (nomem) continue;
            const size_t o = (size_t)y * w;
            /* Plain pointers, not arrays of them, or the loop does not vectorise. */
            const float *c0r = frame->color[0] + o, *c1r = frame->color[1] + o,
                        *c2r = frame->color[2] + o;
            const float *n0r = nrm ? nrm[0] + o : zrow, *n1r = nrm ? nrm[1] + o : zrow,
                        *n2r = nrm ? nrm[2] + o : zrow;
            const float *p0r = pos ? pos[0] + o : zrow, *p1r = pos ? pos[1] + o : zrow,
                        *p2r = pos ? pos[2] + o : zrow;
            const float *a0r = alb ? alb[0] + o : orow, *a1r = alb ? alb[1] + o : orow,
                        *a2r = alb ? alb[2] + o : orow;
            const float *e0r = emi ? emi[0] + o : zrow, *e1r = emi ? emi[1] + o : zrow,
                        *e2r = emi ? emi[2] + o : zrow;
            const float *bmr = bgm ? bgm + o : zrow, *amr = alm ? alm + o : orow;
            const int useb = alb != NULL;
            unsigned char *bgr = bg + o, *fxr = fixed + o, *dn = done + o, *bad = done + o;
            float *vr = valid + o, *lr = need_lum ? lum + o : lrow;
            float *i0 = ia[0] + o, *i1 = ia[1] + o, *i2 = ia[2] + o;
#pragma omp simd
            for (int x = 0; x < w; x++) {
                int gf = finite_f(n0r[x]) & finite_f(n1r[x]) & finite_f(n2r[x]) & finite_f(p0r[x]) &
                         finite_f(p1r[x]) & finite_f(p2r[x]);
                int cf = finite_f(c0r[x]) & finite_f(c1r[x]) & finite_f(c2r[x]);
                int b = (bmr[x] != 0) | (amr[x] == 0);
                bgr[x] = (unsigned char)b;
                const float eps = EAW_AUTO_ALBEDO_EPS;
                int black = !(a0r[x] >= eps) & !(a1r[x] >= eps) & !(a2r[x] >= eps);
                /* An albedo that is not finite says nothing of the texture (and Inf times the
                 * filtered illumination would be Inf or NaN): the pixel keeps its colour. */
                int af = finite_f(a0r[x]) & finite_f(a1r[x]) & finite_f(a2r[x]);
                float a0 = b ? 1.0f : eaw_demod_factor(a0r[x]);
                float a1 = b ? 1.0f : eaw_demod_factor(a1r[x]);
                float a2 = b ? 1.0f : eaw_demod_factor(a2r[x]);
                float e0 = finite_f(e0r[x]) ? e0r[x] : 0.0f;
                float e1 = finite_f(e1r[x]) ? e1r[x] : 0.0f;
                float e2 = finite_f(e2r[x]) ? e2r[x] : 0.0f;
                float q0 = (c0r[x] - e0) / a0, q1 = (c1r[x] - e1) / a1, q2 = (c2r[x] - e2) / a2;
                /* A finite colour whose illumination is beyond +-EAW_AUTO_LUMA_MAX (1e37 over an
                 * albedo of 0.02 overflows; FLT_MAX minus a negative emission) keeps its colour
                 * too: then every luminance, difference of two, weighted mean and level output
                 * of the kernel stays finite without a test there (an Inf neighbour turned every
                 * sum it entered into NaN, a constant FLT_MAX image's luminance overflowed). */
                const float M = EAW_AUTO_LUMA_MAX;
                int df = (q0 <= M) & (q0 >= -M) & (q1 <= M) & (q1 >= -M) & (q2 <= M) & (q2 >= -M);
                int fx = b | !gf | (cf & black & useb) | (cf & useb & !af) | (cf & !df);
                int vd = (fx == 0) & cf;
                float c0 = vd ? q0 : 0.0f;
                float c1 = vd ? q1 : 0.0f;
                float c2 = vd ? q2 : 0.0f;
                float l = eaw_luma(c0, c1, c2);
                fxr[x] = (unsigned char)fx;
                vr[x] = vd ? 1.0f : 0.0f;
                i0[x] = c0;
                i1[x] = c1;
                i2[x] = c2;
                lr[x] = l;
                bad[x] = (unsigned char)(gf == 0);
            }
            /* Var(l / lf) = Var(l) / lf^2, lf the luminance of the demodulation factors. */
            const float *fvr = fv ? fv + o : zrow;
            if (fv) {
                float *var = va + o;
#pragma omp simd
                for (int x = 0; x < w; x++) {
                    int b = bgr[x];
                    float r0 = a0r[x], r1 = a1r[x], r2 = a2r[x]; /* loaded either way */
                    float a0 = b ? 1.0f : eaw_demod_factor(r0);
                    float a1 = b ? 1.0f : eaw_demod_factor(r1);
                    float a2 = b ? 1.0f : eaw_demod_factor(r2);
                    float lf = eaw_luma(a0, a1, a2), v = fvr[x];
                    float q = v / (lf * lf);
                    q = q < EAW_AUTO_VAR_MAX ? q : EAW_AUTO_VAR_MAX;
                    var[x] = ((vr[x] > 0) & finite_f(v) & (v > 0)) ? q : 0.0f;
                }
            }
            /* The sums apart: reductions in the loops above stop them vectorising. The integer
             * ones in a vectorised loop of their own (any order gives the same sums), the float
             * sum in order (its bits set ε). */
            int rbg = 0, rbad = 0, rcount = 0, rnf = 0, rany = 0, ra0 = 0, rrep = 0, remi = 0;
#pragma omp simd reduction(+ : rbg, rbad, rcount, rnf, ra0, rrep) reduction(| : rany, remi)
            for (int x = 0; x < w; x++) {
                rbg += bgr[x];
                rbad += bad[x];
                rcount += vr[x] > 0;
                rnf += !finite_f(c0r[x]) + !finite_f(c1r[x]) + !finite_f(c2r[x]);
                rany |= (vr[x] > 0) & (fvr[x] > 0) & finite_f(fvr[x]);
                ra0 += (amr[x] == 0) & !(bmr[x] != 0); /* reported apart from the background */
                rrep += !(vr[x] > 0) & !fxr[x];        /* to repair: the sweep below keeps them */
                remi |= (vr[x] > 0) & ((e0r[x] != 0) | (e1r[x] != 0) | (e2r[x] != 0));
            }
            float rsum = 0;
            for (int x = 0; x < w; x++)
                rsum += vr[x] > 0 ? fabsf(lr[x]) : 0.0f;
            memset(dn, 0, (size_t)w);
            nbg += rbg;
            nbadg += rbad;
            lsum += rsum;
            lcount += rcount;
            nonfinite += rnf;
            vany |= rany;
            eany |= remi;
            nalpha0 += ra0;
            nrep0 += rrep;
        }
        free(zrow);
        free(orow);
        free(lrow);
    }
    if (nomem) goto nomem;

    /* The kernel is built with finite math (auto.part.mk): non-finite guide values, whose pixels
     * are already excluded, are replaced by 0 in private copies. */
    const float *nrm_s[3], *pos_s[3];
    if (nbadg) {
        gcopy = eaw_ws_get(ws, EAW_WS_AUTO_GUIDES, 6 * n * sizeof(float));
        if (!gcopy) goto nomem;
        for (int c = 0; c < 3; c++) {
            float *dn = gcopy + (size_t)c * n, *dp = gcopy + (size_t)(3 + c) * n;
            for (size_t i = 0; i < n; i++) {
                if (nrm) dn[i] = isfinite(nrm[c][i]) ? nrm[c][i] : 0.0f;
                if (pos) dp[i] = isfinite(pos[c][i]) ? pos[c][i] : 0.0f;
            }
            nrm_s[c] = dn;
            pos_s[c] = dp;
        }
        if (nrm) nrm = nrm_s;
        if (pos) pos = pos_s;
    }

    /* Variance of the demodulated luminance. */
    int vsrc = vany ? 1 : 0;
    if (!vsrc && !need_lum) {
        /* A variance AOV without a positive sample: the estimators need the luminance. */
#pragma omp parallel for simd num_threads(threads) schedule(static)
        for (size_t i = 0; i < n; i++)
            lum[i] = eaw_luma(ia[0][i], ia[1][i], ia[2][i]);
    }
    /* 1 / f^2 is kept only where it is read later: by the moments estimator (just below), the
     * reference levels and the repair. Otherwise the fixed-pixel sweep turns the raw footprint
     * into β in place (the same values: eaw_auto_ipfoot, then β from it). */
    const int est = params->variance_estimator ? params->variance_estimator : 1;
    const int ip_now = vsrc != 1 && est == 1, keep_ip = !kernel || nrep0 > 0;
    float ffoot = 0;
    if (pos)
        ffoot = ip_now ? eaw_auto_footprint_isa(pos, valid, w, h, threads, isa_used, ipfoot)
                       : eaw_auto_footprint_raw_isa(pos, valid, w, h, threads, isa_used, ipfoot);
    /* β in place of 1 / f^2 when that is not kept (its own plane is then never touched, and
     * untouched pages cost nothing). */
    if (!keep_ip) beta = ipfoot;
    if (vsrc != 1) {
        vsrc = est == 1 ? 2 : 3;
        if (est == 1) {
            /* vb and β's own plane are written only later: the estimator's scratch. */
            if (eaw_auto_var_moments_isa(lum, valid, nrm, pos, ipfoot, w, h, threads, isa_used, va,
                                         vb) != EAW_OK)
                goto nomem;
        } else
            eaw_auto_var_mad(lum, valid, w, h, threads, va);
    }
    /* A lamp's edge without an emission pass that takes it out (none, or zero wherever filtered:
     * Env kept and Emit dropped): see EAW_AUTO_AOV_VAR_CAP. */
    if (vsrc == 1 && !eany && eaw_auto_var_cap_aov(va, valid, w, h, threads) != EAW_OK) goto nomem;
    /* Noise-free pixels: zero variance all around (only when the variance is measured). A
     * measured noise-free pixel (an emitter, mostly) keeps its value and is nobody's neighbour:
     * next to a noisy surface it would be accepted by that surface's wide luminance tolerance
     * and bleed. The skip is in not computing it (tile skip below). Then the kernel's invariant:
     * no variance where ok is 0 (so g3x3 of var needs only that of ok). Pixels to repair (colour
     * not finite, guides finite) are the ones neither ok nor fixed. In the same sweep: β (below).
     * The 3x3 blur of va is taken row by row as the sweep needs it; the sweep's writes to va leave
     * its values as they were where the blur is taken (vsrc 1: va is already 0, and >= 0, where
     * ok is 0 or its blur is 0), so no row's blur sees another row's update.
     * β = sqrt(log2 e) / (k_p f), the position scale of auto_kernel.h. */
    const float sl = params->sigma_luminance > 0 ? params->sigma_luminance : EAW_AUTO_SIGMA_L;
    const float sn = params->auto_sigma_normal > 0 ? params->auto_sigma_normal : EAW_AUTO_SIGMA_N;
    const float kp = params->position_scale > 0 ? params->position_scale : EAW_AUTO_POS_SCALE;
    const float log2e = 1.44269504f;
    const float bs = sqrtf(log2e) / kp;
    long long nfree = 0, nrep = 0;
#pragma omp parallel num_threads(threads) reduction(+ : nfree, nrep) reduction(| : nomem)
    {
        float *g = vsrc == 1 ? malloc((size_t)(2 * w + 2) * sizeof *g) : NULL;
        nomem = vsrc == 1 && !g;
#pragma omp for schedule(static)
        for (int y = 0; y < h; y++) {
            const size_t o = (size_t)y * w;
            if (g) eaw_auto_blur3_row(va, w, h, y, g + w, g);
            float *vr = valid + o, *var = va + o;
            unsigned char *fxr = fixed + o;
            int rfree = 0, rrep = 0;
            if (g) {
#pragma omp simd reduction(+ : rfree)
                for (int x = 0; x < w; x++) {
                    int z = (vr[x] > 0) & (g[x] == 0);
                    float v = vr[x];
                    vr[x] = z ? 0.0f : v;
                    fxr[x] = (unsigned char)(fxr[x] | z);
                    rfree += z;
                }
            }
            /* va is written only where it changes (other rows' blurs read it). */
            for (int x = 0; x < w; x++)
                if (!(vr[x] > 0) && var[x] != 0) var[x] = 0;
#pragma omp simd reduction(+ : rrep)
            for (int x = 0; x < w; x++)
                rrep += !(vr[x] > 0) & !fxr[x];
            nfree += rfree;
            nrep += rrep;
            for (int t = 0; t < ntile; t++) {
                unsigned char a = 0;
                for (int x = t * EAW_AUTO_TILE; x < (t + 1) * EAW_AUTO_TILE && x < w && !a; x++)
                    a = !fxr[x];
                active[(size_t)y * ntile + t] = a;
            }
            if (pos && !ip_now) {
                float *ip = ipfoot + o, *br = beta + o;
#pragma omp simd
                for (int x = 0; x < w; x++) {
                    float v = eaw_auto_ipfoot(ip[x], ffoot);
                    ip[x] = v;
                    br[x] = bs * sqrtf(v);
                }
            } else if (pos) {
                const float *ip = ipfoot + o;
                float *br = beta + o;
#pragma omp simd
                for (int x = 0; x < w; x++)
                    br[x] = bs * sqrtf(ip[x]);
            }
        }
        free(g);
    }
    repidx = malloc((nrep ? (size_t)nrep : 1) * sizeof *repidx);
    if (!repidx || nomem) goto nomem;
    if (nrep) {
        nrep = 0;
        for (size_t i = 0; i < n; i++)
            if (!(valid[i] > 0) && !fixed[i]) repidx[nrep++] = i;
    }
    /* vb is free until level 0; lum holds the input luminance only for levels_auto. */
    long long nclamped = 0;
    /* A σ_l below the default asks for less smoothing: the luminance weight then spreads an
     * outlier less, so the clamp backs off in proportion (a tiny --pass-sigma leaves its pass
     * as read); at and above the default it is the bench-tuned k. */
    const float kclamp =
        sl < EAW_AUTO_SIGMA_L ? EAW_AUTO_CLAMP_K * (EAW_AUTO_SIGMA_L / sl) : EAW_AUTO_CLAMP_K;
    /* The variance AOV is a per-pixel sample variance, of as few samples as the pixel had: at
     * 4 spp its relative error is about 0.8, and SVGF's g3x3 before α (plus its temporal
     * accumulation, which a single frame lacks) leaves much of that. It is smoothed once more
     * by the same blur over ok pixels (renormalised by den) before level 0, so level 0 sees a
     * 5x5 binomial in effect: auto/literal at 4 spp 0.247 -> 0.239 on the bench seeds, 0.238
     * -> 0.231 and 0.274 -> 0.264 on two unseen seed sets, 16 spp 0.247 -> 0.245, 0.228 ->
     * 0.226, 0.213 -> 0.212. The estimate (vsrc 2, 3) is smooth already (a 5x5 window).
     * After the clamp, so that a clamped firefly's variance is not spread (its neighbours'
     * tolerance would widen: see clamp_fireflies); into vb, free until level 0. */
    if (clamp_fireflies(ia, va, params->levels_auto ? lum : NULL, valid, w, h, threads, kclamp, vb,
                        den, &nclamped) < 0)
        goto nomem;
    if (vsrc == 1) {
#pragma omp parallel num_threads(threads) reduction(| : nomem)
        {
            float *g = malloc((size_t)(2 * w + 2) * sizeof *g);
            nomem = !g;
#pragma omp for schedule(static)
            for (int y = 0; y < h; y++)
                if (g) eaw_auto_var_smooth_row(va, den, w, h, y, g, vb + (size_t)y * w);
            free(g);
        }
        if (nomem) goto nomem;
        float *t = va;
        va = vb;
        vb = t;
    }

    /* ε keeps the denominator positive where the variance is 0, relative to the image's level
     * so that the weight does not depend on the units of the colour. */
    const float eps = (float)(1e-6 * (lcount ? lsum / lcount : 1.0) + 1e-30);

    eaw_auto_level L;
    memset(&L, 0, sizeof L);
    L.w = w;
    L.h = h;
    L.ok = valid;
    L.den = den;
    L.b = beta;
    L.kn = log2e / (sn * sn);
    L.ipfoot = ipfoot;
    L.sl = sl;
    L.eps = eps;
    L.sn = sn;
    L.kp = kp;
    L.tile_active = skip ? active : NULL;
    for (int c = 0; c < 3; c++) {
        L.n[c] = nrm ? nrm[c] : NULL;
        L.p[c] = pos ? pos[c] : NULL;
    }
    rowsum = malloc(2 * (size_t)h * sizeof *rowsum);
    ones = malloc((size_t)w * sizeof *ones);
    if (!rowsum || !ones) goto nomem;
    for (int x = 0; x < w; x++)
        ones[x] = 1.0f;
    outpass P = {w, frame->color, emi, alb, ones, valid, {NULL}, bg, fixed, done, out};
    long long tiles_skipped = 0;
    int run = 0, folded = 0;
    L.inner = !params->all_taps; /* 3x3 taps: auto.h */
    for (int lv = 0; lv < params->levels; lv++) {
        L.s = 1LL << lv;
        L.kps = 1.0f / (float)L.s; /* σ_p ∝ sqrt(step): EAW_AUTO_POS_SCALE in auto.h */
        for (int c = 0; c < 3; c++) {
            L.c[c] = ia[c];
            L.o[c] = ib[c];
        }
        L.var = va;
        L.ovar = vb;
        /* The variance feeds the next level's α only; the reference always writes it. */
        L.want_var = lv + 1 < params->levels || !kernel;
        /* The last level runs the output pass row by row behind the kernel (the level's output
         * is read back from cache, not memory) unless a repair must change it first; the
         * reference loop has no rows to follow. */
        const int fold = kernel && lv + 1 == params->levels && nrep == 0;
        for (int c = 0; c < 3; c++)
            P.ir[c] = ib[c];
        long long sk = run_level(&L, kernel, fold ? &P : NULL, order, threads);
        if (sk < 0) {
            res = EAW_ERR_NOMEM;
            break;
        }
        tiles_skipped += sk;
        folded = fold;
        if (nrep) repair(&L, repidx, (size_t)nrep, done, threads);
        run++;
        for (int c = 0; c < 3; c++) {
            float *t = ia[c];
            ia[c] = ib[c];
            ib[c] = t;
        }
        float *t = va;
        va = vb;
        vb = t;
        /* levels_auto: the level's change of the luminance against the noise left in its
         * output (the propagated variance, each pixel's capped at 4x the level's median: lamp
         * edges and fireflies carry 1e4x the rest), row sums added in order. A level that
         * changes the image by less than the noise still in it has stopped smoothing; the old
         * floor, a share of the input's noise power, stopped box 1 spp after 3 levels at +11.6%
         * relMSE (bench figures in eawdenoise(1), AUTO MODE). */
        if (params->levels_auto && lv + 1 < params->levels) {
            const float cap = 4 * sampled_median(va, valid, n);
#pragma omp parallel for num_threads(threads) schedule(static)
            for (int y = 0; y < h; y++) {
                double d = 0, v = 0;
                for (int x = 0; x < w; x++) {
                    size_t i = (size_t)y * w + x;
                    float l = eaw_luma(ia[0][i], ia[1][i], ia[2][i]);
                    if (valid[i] > 0) {
                        d += (double)(l - lum[i]) * (l - lum[i]);
                        v += va[i] < cap ? va[i] : cap;
                    }
                    lum[i] = l;
                }
                rowsum[y] = d;
                rowsum[h + y] = v;
            }
            double d = 0, v = 0;
            for (int y = 0; y < h; y++)
                d += rowsum[y], v += rowsum[h + y];
            if (d < EAW_AUTO_LEVEL_TAU * v) break;
        }
    }
    if (res != EAW_OK) goto done;

    if (!folded) {
        for (int c = 0; c < 3; c++)
            P.ir[c] = ia[c];
#pragma omp parallel for num_threads(threads) schedule(static)
        for (int y = 0; y < h; y++)
            output_row(&P, y);
    }
    double t1 = now_s();

    if (report) {
        report->isa_used = isa_used;
        report->levels_run = run;
        report->nonfinite_in = nonfinite;
        report->seconds_filter = t1 - t0;
        report->sigma_color = sl;
        report->sigma_normal = nrm ? sn : INFINITY;
        report->sigma_position = pos ? kp * ffoot : INFINITY;
        report->used_normal = nrm != NULL;
        report->used_position = pos != NULL;
        report->used_albedo = alb != NULL;
        report->used_variance = vsrc == 1;
        report->variance_source = vsrc;
        report->sigma_luminance = sl;
        report->position_footprint = ffoot;
        report->pixels_background = nbg - nalpha0;
        report->pixels_noise_free = nfree;
        report->pixels_alpha_zero = nalpha0;
        report->pixels_clamped = nclamped;
        report->albedo_rejected = albrejected;
        report->albedo_detail = (float)albdetail;
        report->tiles_skipped = tiles_skipped;
        report->tiles_total = (long long)run * ntile * h;
        report->terms_skipped = terms_skipped;
        report->levels_inner = L.inner ? run : 0;
    }
    goto done;
nomem:
    res = EAW_ERR_NOMEM;
done:
    free(rowsum);
    free(ones);
    free(repidx);
    eaw_ws_put(ws, gcopy);
    eaw_ws_put(ws, mem);
    eaw_ws_put(ws, bytes);
    free(order);
    return res;
}

#endif /* AUTO_FILTER_FN */

#endif
