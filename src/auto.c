/* auto.c: EAW_MODE_AUTO: albedo demodulation, variance-guided à-trous levels (SVGF), automatic
 * parameters, background and skips, around the level kernel of auto_kernel.h. */
#include "auto.h"

#include <math.h>
#include <omp.h>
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
 *   demodulation), or, when that is absent or zero everywhere (a 1-spp render), from local
 *   moments of the demodulated luminance or a tile-wise MAD of its finest wavelet detail.
 * - Each level i (step 2^i) weights a tap by h(q) exp(-|l(p)-l(q)| / (σ_l sqrt(g3x3(Var)(p)) + ε)
 *   - |N(p)-N(q)|^2/σ_n^2 - |P(p)-P(q)|^2 / (k 2^i f(p))^2), f(p) the pixel's world footprint
 *   (Schied et al. 2017, eq. 3-5, with Dammertz's position term made scale-free), and carries
 *   the variance as Var' = sum (h w)^2 Var(q) / (sum h w)^2.
 * - A non-finite colour (not background) is repaired from its neighbours by the guides alone.
 * - Pixels whose variance AOV is 0 over their 3x3 neighbourhood (noise-free: emitters, flat
 *   fills) and black texels keep their value and are nobody's neighbour.
 * - Skips (reported): constant normal/position/albedo planes are not evaluated; 64-pixel row
 *   segments with nothing to filter are not computed at any level; levels_auto stops after a level
 * that changed the luminance by less than EAW_AUTO_LEVEL_TAU of the input's noise power.
 * Deterministic for any thread count: every pixel is computed alone in a fixed order, and the
 * levels_auto sums are added row by row in order.
 */

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* 1 when plane set pl[0..nc) takes one value over the pixels with mask[p] nonzero. */
static int constant_planes(const float *const *pl, int nc, const unsigned char *skipmask, size_t n)
{
    for (int c = 0; c < nc; c++) {
        size_t first = n;
        for (size_t i = 0; i < n; i++)
            if (!skipmask[i]) {
                first = i;
                break;
            }
        if (first == n) return 1;
        float v = pl[c][first];
        if (!isfinite(v)) return 0;
        for (size_t i = first + 1; i < n; i++)
            if (!skipmask[i] && pl[c][i] != v) return 0;
    }
    return 1;
}

/* g3x3: the 3x3 binomial blur (1/4, 1/2, 1/4)^2 over valid pixels, renormalised. */
static void blur3(const float *src, const float *valid, int w, int h, int threads, float *dst)
{
    static const float k[3] = {0.25f, 0.5f, 0.25f};
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            float s = 0, sw = 0;
            for (int dy = -1; dy <= 1; dy++) {
                int qy = y + dy;
                if (qy < 0 || qy >= h) continue;
                for (int dx = -1; dx <= 1; dx++) {
                    int qx = x + dx;
                    if (qx < 0 || qx >= w) continue;
                    size_t q = (size_t)qy * w + qx;
                    float wt = k[dx + 1] * k[dy + 1] * valid[q];
                    s += wt * src[q];
                    sw += wt;
                }
            }
            dst[(size_t)y * w + x] = sw > 0 ? s / sw : 0.0f;
        }
}

static eaw_auto_level_fn pick_kernel(eaw_isa want, eaw_isa *used)
{
    if (want == EAW_ISA_AUTO) want = eaw_isa_detect();
    switch (want) {
    case EAW_ISA_AVX512:
        *used = EAW_ISA_AVX512;
        return eaw_auto_level_avx512;
    case EAW_ISA_AVX2:
        *used = EAW_ISA_AVX2;
        return eaw_auto_level_avx2;
    default:
        *used = EAW_ISA_SCALAR;
        return eaw_auto_level_scalar;
    }
}

eaw_result eaw_auto_filter(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                           eaw_report *report)
{
    const int w = frame->width, h = frame->height;
    const size_t n = (size_t)w * (size_t)h;
    const int threads = params->threads > 0 ? params->threads : omp_get_max_threads();
    const int skip = !params->no_skip;
    if (params->isa != EAW_ISA_AUTO && !eaw_isa_supported(params->isa)) return EAW_ERR_ISA;
    if (params->sigma_luminance < 0 || params->auto_sigma_normal < 0 ||
        params->position_scale < 0 || params->variance_estimator < 0 ||
        params->variance_estimator > 2)
        return EAW_ERR_ARG;
    eaw_isa isa_used;
    eaw_auto_level_fn kernel = pick_kernel(params->isa, &isa_used);
    double t0 = now_s();

    enum { NF = 16 };
    const int ntile = (w + EAW_AUTO_TILE - 1) / EAW_AUTO_TILE;
    float *mem = malloc(NF * n * sizeof(float));
    unsigned char *bytes = malloc(2 * n + (size_t)ntile * h);
    if (!mem || !bytes) {
        free(mem);
        free(bytes);
        return EAW_ERR_NOMEM;
    }
    float *ia[3] = {mem, mem + n, mem + 2 * n}, *ib[3] = {mem + 3 * n, mem + 4 * n, mem + 5 * n};
    float *fac[3] = {mem + 6 * n, mem + 7 * n, mem + 8 * n};
    float *va = mem + 9 * n, *vb = mem + 10 * n, *lum = mem + 11 * n, *ilden = mem + 12 * n;
    float *valid = mem + 13 * n, *centre = mem + 14 * n, *ipfoot = mem + 15 * n;
    unsigned char *fixed = bytes, *bg = bytes + n, *active = bytes + 2 * n;

    /* Which terms run: an absent or (with skips) constant AOV is not evaluated. */
    for (size_t i = 0; i < n; i++)
        bg[i] = frame->background && frame->background[i] != 0;
    int terms_skipped = 0;
    const float *const *nrm = frame->normal[0] ? frame->normal : NULL;
    const float *const *pos = frame->position[0] ? frame->position : NULL;
    const float *const *alb = frame->albedo[0] ? frame->albedo : NULL;
    const float *const *emi = frame->emission[0] ? frame->emission : NULL;
    if (nrm && skip && constant_planes(nrm, 3, bg, n)) nrm = NULL, terms_skipped |= 1;
    if (pos && skip && constant_planes(pos, 3, bg, n)) pos = NULL, terms_skipped |= 2;
    if (alb && skip && constant_planes(alb, 3, bg, n)) alb = NULL, terms_skipped |= 4;

    long long nbg = 0, nbadg = 0;
    double lsum = 0;
    long long lcount = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : nbg, lsum, lcount, nbadg)
    for (size_t i = 0; i < n; i++) {
        int cfin = isfinite(frame->color[0][i]) && isfinite(frame->color[1][i]) &&
                   isfinite(frame->color[2][i]);
        int gfin = 1;
        for (int c = 0; c < 3; c++) {
            if (nrm && !isfinite(nrm[c][i])) gfin = 0;
            if (pos && !isfinite(pos[c][i])) gfin = 0;
        }
        fixed[i] = bg[i] || !gfin;
        valid[i] = !fixed[i] && cfin;
        centre[i] = cfin;
        nbg += bg[i];
        nbadg += !gfin;
        for (int c = 0; c < 3; c++) {
            fac[c][i] = alb && !bg[i] ? eaw_demod_factor(alb[c][i]) : 1.0f;
            float e = emi && isfinite(emi[c][i]) ? emi[c][i] : 0.0f;
            ia[c][i] = valid[i] ? (frame->color[c][i] - e) / fac[c][i] : 0.0f;
        }
        lum[i] = eaw_luma(ia[0][i], ia[1][i], ia[2][i]);
        if (valid[i]) {
            lsum += fabsf(lum[i]);
            lcount++;
        }
    }

    /* The kernel is built with finite math (auto.part.mk): non-finite guide values, whose pixels
     * are already excluded, are replaced by 0 in private copies. */
    float *gcopy = NULL;
    const float *nrm_s[3], *pos_s[3];
    if (nbadg) {
        gcopy = malloc(6 * n * sizeof(float));
        if (!gcopy) {
            free(mem);
            free(bytes);
            return EAW_ERR_NOMEM;
        }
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
    int vsrc = 0;
    if (frame->variance) {
        int any = 0;
        for (size_t i = 0; i < n && !any; i++)
            any = valid[i] && frame->variance[i] > 0 && isfinite(frame->variance[i]);
        if (any) vsrc = 1;
    }
    float ffoot = 0;
    if (pos) ffoot = eaw_auto_footprint(pos, valid, w, h, threads, ipfoot);
    if (vsrc == 1) {
#pragma omp parallel for num_threads(threads) schedule(static)
        for (size_t i = 0; i < n; i++) {
            float v = frame->variance[i];
            float lf = eaw_luma(fac[0][i], fac[1][i], fac[2][i]);
            va[i] = valid[i] && isfinite(v) && v > 0 ? v / (lf * lf) : 0.0f;
        }
    } else {
        int est = params->variance_estimator ? params->variance_estimator : 1;
        vsrc = est == 1 ? 2 : 3;
        if (est == 1)
            eaw_auto_var_moments(lum, valid, nrm, pos, ipfoot, w, h, threads, va);
        else
            eaw_auto_var_mad(lum, valid, w, h, threads, va);
    }
    /* The noise floor of levels_auto: the input's noise power, with each pixel's variance capped
     * at 4x the median (lamp edges and fireflies carry variances 1e4x the rest at 4 spp and
     * would make the floor meaningless; box scene: 1 level run instead of 5). */
    double vsum0 = 0;
    if (params->levels_auto) {
        size_t m = 0, stride = n > 65536 ? n / 65536 : 1;
        float *smp = malloc((n / stride + 1) * sizeof *smp);
        if (smp) {
            for (size_t i = 0; i < n; i += stride)
                if (valid[i]) smp[m++] = va[i];
            float med = eaw_auto_median(smp, m);
            free(smp);
            for (size_t i = 0; i < n; i++)
                if (valid[i]) vsum0 += va[i] < 4 * med ? va[i] : 4 * med;
        }
    }

    /* Noise-free pixels: zero variance all around (only when the variance is measured). */
    long long nfree = 0;
    blur3(va, valid, w, h, threads, vb);
    /* A measured noise-free pixel (an emitter, mostly) keeps its value and is nobody's
     * neighbour: next to a noisy surface it would be accepted by that surface's wide luminance
     * tolerance and bleed. The skip is in not computing it (tile skip below). */
    if (vsrc == 1)
        for (size_t i = 0; i < n; i++)
            if (valid[i] && vb[i] == 0) valid[i] = 0, fixed[i] = 1, nfree++;
    /* A black texel (albedo < ε in every channel) has no illumination to recover: it keeps its
     * value and is nobody's neighbour (its colour / ε would be an outlier). */
    if (alb)
        for (size_t i = 0; i < n; i++)
            if (valid[i] && !(alb[0][i] >= EAW_AUTO_ALBEDO_EPS) &&
                !(alb[1][i] >= EAW_AUTO_ALBEDO_EPS) && !(alb[2][i] >= EAW_AUTO_ALBEDO_EPS))
                valid[i] = 0, fixed[i] = 1;
    for (int y = 0; y < h; y++)
        for (int t = 0; t < ntile; t++) {
            unsigned char a = 0;
            for (int x = t * EAW_AUTO_TILE; x < (t + 1) * EAW_AUTO_TILE && x < w && !a; x++)
                a = !fixed[(size_t)y * w + x];
            active[(size_t)y * ntile + t] = a;
        }

    const float sl = params->sigma_luminance > 0 ? params->sigma_luminance : EAW_AUTO_SIGMA_L;
    const float sn = params->auto_sigma_normal > 0 ? params->auto_sigma_normal : EAW_AUTO_SIGMA_N;
    const float kp = params->position_scale > 0 ? params->position_scale : EAW_AUTO_POS_SCALE;
    /* ε keeps the denominator positive where the variance is 0, relative to the image's level
     * so that the weight does not depend on the units of the colour. */
    const float eps = (float)(1e-6 * (lcount ? lsum / lcount : 1.0) + 1e-30);

    eaw_auto_level L;
    memset(&L, 0, sizeof L);
    L.width = w;
    L.height = h;
    L.threads = threads;
    L.lum = lum;
    L.ilden = ilden;
    L.valid = valid;
    L.centre = centre;
    L.fixed = fixed;
    L.ipfoot = ipfoot;
    L.inv_sn2 = 1.0f / (sn * sn);
    L.tile_active = skip ? active : NULL;
    for (int c = 0; c < 3; c++) {
        L.normal[c] = nrm ? nrm[c] : NULL;
        L.position[c] = pos ? pos[c] : NULL;
    }
    float *rowsum = malloc((size_t)h * sizeof *rowsum);
    if (!rowsum) {
        free(gcopy);
        free(mem);
        free(bytes);
        return EAW_ERR_NOMEM;
    }
    long long tiles_skipped = 0;
    int run = 0;
    for (int lv = 0; lv < params->levels; lv++) {
        /* vb holds g3x3(va) here (computed above for level 0, below for the next ones). */
#pragma omp parallel for num_threads(threads) schedule(static)
        for (size_t i = 0; i < n; i++)
            ilden[i] = centre[i] ? 1.0f / (sl * sqrtf(vb[i]) + eps) : 0.0f;
        L.step = 1 << lv;
        L.inv_sp2 = 1.0f / (kp * kp * (float)L.step * (float)L.step);
        for (int c = 0; c < 3; c++) {
            L.in[c] = ia[c];
            L.out[c] = ib[c];
        }
        L.var = va;
        L.out_var = vb;
        tiles_skipped += kernel(&L);
        run++;
        for (int c = 0; c < 3; c++) {
            float *t = ia[c];
            ia[c] = ib[c];
            ib[c] = t;
        }
        float *t = va;
        va = vb;
        vb = t;
        /* New luminance; with levels_auto, the level's change in row sums added in order. */
#pragma omp parallel for num_threads(threads) schedule(static)
        for (int y = 0; y < h; y++) {
            double d = 0;
            for (int x = 0; x < w; x++) {
                size_t i = (size_t)y * w + x;
                float l = eaw_luma(ia[0][i], ia[1][i], ia[2][i]);
                if (valid[i] && !fixed[i]) d += (double)(l - lum[i]) * (l - lum[i]);
                lum[i] = l;
            }
            rowsum[y] = (float)d;
        }
        if (params->levels_auto && lv + 1 < params->levels) {
            double d = 0;
            for (int y = 0; y < h; y++)
                d += rowsum[y];
            if (d < EAW_AUTO_LEVEL_TAU * vsum0) break;
        }
        if (lv + 1 < params->levels) blur3(va, valid, w, h, threads, vb);
    }
    free(rowsum);

#pragma omp parallel for num_threads(threads) schedule(static)
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
            out[c][i] =
                fixed[i] ? frame->color[c][i]
                         : ia[c][i] * fac[c][i] + (emi && isfinite(emi[c][i]) ? emi[c][i] : 0.0f);
    double t1 = now_s();

    if (report) {
        long long nonfinite = 0;
        for (int c = 0; c < 3; c++)
            for (size_t i = 0; i < n; i++)
                nonfinite += !isfinite(frame->color[c][i]);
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
        report->pixels_background = nbg;
        report->pixels_noise_free = nfree;
        report->tiles_skipped = tiles_skipped;
        report->tiles_total = (long long)run * ntile * h;
        report->terms_skipped = terms_skipped;
    }
    free(gcopy);
    free(mem);
    free(bytes);
    return EAW_OK;
}
