/* auto.h: EAW_MODE_AUTO internals: demodulation, variance estimates, automatic parameters. */
#ifndef EAW_AUTO_H
#define EAW_AUTO_H

#include <stddef.h>

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Defaults of the automatic parameters (chosen by tests/bench/auto on the tracer scenes; the
 * figures are in eawdenoise(1), AUTO MODE). */
#define EAW_AUTO_SIGMA_L 4.0f /* σ_l, as in SVGF (Schied et al. 2017, sec. 4.3) */
#define EAW_AUTO_SIGMA_N 0.5f /* σ_n on |N(p)-N(q)| */
/* σ_p = k sqrt(step) f, f the pixel footprint. Growing with the step itself (as before) gave
 * auto/literal 0.173/0.265/0.283 at 1/4/16 spp (geomeans, with the 5x5 clamp); sqrt(step)
 * 0.177/0.259/0.270; step^0.75 and step^0.25 were between or worse at 4 spp. */
#define EAW_AUTO_POS_SCALE 4.0f
/* Auto mode's levels take the 9 taps of |dx|, |dy| <= 1 of the B3 kernel (auto_kernel.h), not
 * its 25 (eaw_params.all_taps): without the outer ring every relMSE geomean was lower, and a level
 * costs about half. Bench (eawdenoise(1), AUTO MODE, tenth round), auto/literal geomeans at
 * 1/4/16 spp: 0.152/0.238/0.244 -> 0.151/0.233/0.238, on two unseen seed sets 0.121/0.215/0.226
 * -> 0.120/0.210/0.221 and 0.105/0.217/0.211 -> 0.104/0.213/0.207, SSIM up on every case but
 * shadows 1 spp (0.9087 -> 0.9086); the 3x3 taps only from level 1 on (where the position term
 * alone leaves the outer ring under 17% of the weight) 0.153/0.238/0.243; the 3x3 binomial (1/4,
 * 1/2, 1/4) instead of B3's inner (1/4, 3/8, 1/4) 0.166/0.242/0.239. Without a position AOV too:
 * relMSE geomeans 0.01932/0.00782/0.00330 -> 0.01894/0.00753/0.00321. */
/* The guide similarity of the local-moments variance window (auto_estimate.c): the filter's
 * defaults before the symmetric kernel, kept apart so the estimator is tuned on its own. */
#define EAW_AUTO_MOMENTS_SIGMA_N 0.25f
#define EAW_AUTO_MOMENTS_POS_SCALE 2.0f
/* The estimate's cap against edges and highlights (eaw_auto_var_moments): tile side in pixels
 * and the multiple of the tile's Gaussian-equivalent variance. Chosen by the bench without the
 * variance AOV (figures in eawdenoise(1), AUTO MODE: Variance). */
#define EAW_AUTO_VAR_TILE 64
#define EAW_AUTO_VAR_CAP 8.0
/* Firefly clamp (auto.c): noise deviations above the 5x5 neighbours' mean. Without it
 * auto/literal was 0.220/0.298/0.307 at 1/4/16 spp; 3x3 window k 1.5: 0.171/0.284/0.293, 2:
 * 0.167/0.274/0.286, 3: 0.176/0.269/0.284; 5x5 (with sqrt(step)) k 2.5: 0.170/0.259/0.271, 3:
 * 0.177/0.259/0.270, 3.5: 0.188/0.261/0.270. With the Gaussian luminance weight (auto_kernel.h)
 * k 2.5: 0.159/0.247/0.247, 2.75: 0.163/0.248/0.247, 3: 0.168/0.248/0.246 (box 1 spp SSIM 0.960,
 * below literal's 0.962), 3.5: 0.190/0.250/0.247. */
#define EAW_AUTO_CLAMP_K 2.5f
#define EAW_AUTO_ALBEDO_EPS 0.01f /* albedo floor of the demodulation */
#define EAW_AUTO_TILE 64          /* pixels per row segment for the tile skip */
/* levels_auto: stop after a level whose change of the luminance, summed over the image, is below
 * this many times the summed (capped) propagated variance of its output. Bench, tracer scenes at
 * 1/4/16 spp, at most 5 levels: 0.01 (the old floor, a share of the input's noise power) moved
 * relMSE by +11.6% on box 1 spp; 1 leaves every case within 0.000% but box and shadows at 16 spp
 * (4 levels: -2.5% and -0.36%, better); 2 (before sqrt(step)) stopped shadows 16 spp early at
 * -1.3%. */
#define EAW_AUTO_LEVEL_TAU 1.0

/* Rec. 709 luminance, the ℓ of the variance-guided weight. Illumination beyond
 * ±EAW_AUTO_LUMA_MAX is not filtered (the pixel keeps its colour, auto_filter.h), so the level
 * kernel's luminances and their differences stay finite; the set-up loops also meet raw colour,
 * and there the result is saturated at the bound (a constant FLT_MAX image's overflowed). */
#define EAW_AUTO_LUMA_MAX 8.5e37f
/* The largest luminance variance auto mode holds (a deviation of 7.7e17): every variance (the
 * AOV's, each estimate, and so every propagated one) is saturated there, so that the 5x5 sums
 * of the estimators (weights up to 256) and the products with weights stay finite; a variance
 * that overflowed to Inf used to read as 0, no noise, next to a firefly of 5e19. */
#define EAW_AUTO_VAR_MAX 6e35f
static inline float eaw_luma(float r, float g, float b)
{
    float l = 0.2126f * r + 0.7152f * g + 0.0722f * b;
    l = l < EAW_AUTO_LUMA_MAX ? l : EAW_AUTO_LUMA_MAX;
    return l > -EAW_AUTO_LUMA_MAX ? l : -EAW_AUTO_LUMA_MAX;
}

/* EAW_MODE_AUTO behind eaw_filter_ws (arguments already checked there, params->threads > 0;
 * scratch from ws, which may be NULL). */
eaw_result eaw_auto_filter(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                           eaw_report *report, eaw_workspace *ws);

/* Demodulation factor of one albedo sample: max(a, EAW_AUTO_ALBEDO_EPS). Illumination is
 * colour / factor, and the result is multiplied back by the same factor, so a constant
 * illumination round-trips exactly wherever the filter leaves it constant. */
static inline float eaw_demod_factor(float a)
{
    return a >= EAW_AUTO_ALBEDO_EPS ? a : EAW_AUTO_ALBEDO_EPS; /* NaN -> eps too */
}

/* Per-pixel variance of lum[] without a variance AOV, from local moments of a high-passed
 * luminance (auto_estimate.c): r(p) = l(p) minus its guided 3x3 binomial mean (neighbours
 * weighted by valid[q] (0/1) and the guide similarity, NULL guides = 1), g(p) the gain of that
 * high-pass on unit white noise; var = sum k r^2 / sum k g over the 5x5 binomial k, capped per
 * EAW_AUTO_VAR_TILE tile at EAW_AUTO_VAR_CAP times the Gaussian-equivalent variance of the
 * 0.9 quantile of r^2 / g over the tile's pixels at even x and y (none where it has fewer than
 * EAW_AUTO_VAR_TILE / 4 of them with g > 0). Pixels with valid 0 (and non-finite results) get 0.
 * EAW_ERR_NOMEM if its scratch (two planes) cannot be allocated. */
eaw_result eaw_auto_var_moments(const float *lum, const float *valid, const float *const normal[3],
                                const float *const position[3], const float *ipfoot, int width,
                                int height, int threads, float *var);
/* The same with the row loop compiled for isa (EAW_ISA_AUTO: the CPU's best; REFERENCE and
 * SCALAR: baseline SSE2); every ISA gives the same bits. scratch: 2 width*height floats the
 * call may overwrite (auto mode's free planes, so that a workspace serves them too), or NULL
 * to allocate them. */
eaw_result eaw_auto_var_moments_isa(const float *lum, const float *valid,
                                    const float *const normal[3], const float *const position[3],
                                    const float *ipfoot, int width, int height, int threads,
                                    eaw_isa isa, float *var, float *scratch);

/* A variance AOV without emission to take out (no Emit/Env pass, or one that is 0 at every
 * filtered pixel) is capped per EAW_AUTO_VAR_TILE tile at this many times the 0.9 quantile of its
 * positive values there (pixels at even x and y, ok ones only; no cap where a tile has fewer
 * than EAW_AUTO_VAR_TILE / 4 of them). A pixel half on a lamp has a sample variance of 10 to 13
 * where the ceiling beside it has 0.004; with the lamp's light left in the colour (no Emit to
 * take out) that variance widened the luminance tolerance between the two, and the lamp's edge
 * and the ceiling blended: box 4 spp without Emit 0.0449 against 0.00218 with it. Capped:
 * 0.00246 (16 spp 0.00241 -> 0.00135); over the five tracer scenes without Emit and Env at 1, 4
 * and 16 spp the rest moves by -4% (glossy 4 spp) to +8% (sky 16 spp). On the bench, shadows
 * and glossy (Emit and Env all 0) are capped: glossy 4 spp 0.0376 -> 0.0362, 16 spp 0.0157 ->
 * 0.0154, shadows unchanged; box (Emit), atrium and sky (Env) are not. */
#define EAW_AUTO_AOV_VAR_CAP 64.0f
/* Applies that cap to var[] in place (EAW_ERR_NOMEM if its scratch cannot be allocated). */
eaw_result eaw_auto_var_cap_aov(float *var, const float *valid, int width, int height, int threads);

/* Per-pixel variance from the finest B3 wavelet detail of lum[]: per 16x16 tile, the robust
 * sigma MAD/0.6745 of the detail over valid pixels, corrected for the detail's gain on white
 * noise (Donoho & Johnstone 1994). */
void eaw_auto_var_mad(const float *lum, const float *valid, int width, int height, int threads,
                      float *var);

/* 1 / footprint^2 per pixel, where the footprint is the world distance to the nearest
 * neighbour along x, the same along y, the larger of the two (so a silhouette, where one side
 * jumps, does not count). Returns the median footprint over valid pixels (0 if none; over an
 * evenly spaced sample of at most ~256k pixels in larger images). */
float eaw_auto_footprint(const float *const position[3], const float *valid, int width, int height,
                         int threads, float *ipfoot);

/* The same in two steps: the raw footprint of each pixel (-1 = none) into foot, returning the
 * median, then eaw_auto_ipfoot per pixel (so a later sweep can do the second step). */
float eaw_auto_footprint_raw(const float *const position[3], const float *valid, int width,
                             int height, int threads, float *foot);
/* Both with the row loop compiled for isa (EAW_ISA_AUTO: the CPU's best; REFERENCE and SCALAR:
 * baseline SSE2); every ISA gives the same bits. */
float eaw_auto_footprint_isa(const float *const position[3], const float *valid, int width,
                             int height, int threads, eaw_isa isa, float *ipfoot);
float eaw_auto_footprint_raw_isa(const float *const position[3], const float *valid, int width,
                                 int height, int threads, eaw_isa isa, float *foot);

/* 1 / f^2 of a raw footprint f against the median med: a pixel whose neighbours sit on the
 * same spot (or that has none) takes the median, since a zero footprint would make every other
 * surface point infinitely far. */
static inline float eaw_auto_ipfoot(float f, float med)
{
    if (!(f > 1e-3f * med)) f = med;
    return f > 0 ? 1.0f / (f * f) : 0.0f;
}

/* Auto mode demodulates by an albedo only when the ratio below is at most this: the relative
 * detail of the illumination grows by more than 10% when divided by an albedo that does not
 * explain it (auto_albedo.c; every tracer scene and Blender file measured at most 0.999). */
#define EAW_AUTO_ALBEDO_RATIO 1.1

/* The rows the albedo test samples: every s-th (with the row below each), s = 1 up to 511 rows,
 * else h / 256. */
static inline int eaw_auto_albedo_stride(int h)
{
    return h < 512 ? 1 : h / 256;
}

/* The relative detail of the illumination's luminance (colour minus emission) demodulated by
 * alb over that of the illumination itself, over the pixels that are not background
 * (auto_albedo.c gives the measure); 1 for an image without detail. */
eaw_result eaw_auto_albedo_detail(const eaw_frame *frame, const float *const alb[3], int threads,
                                  double *ratio);

/* Median of v[0..n) (reorders v); 0 for n = 0. */
float eaw_auto_median(float *v, size_t n);

#ifdef __cplusplus
}
#endif

#endif
