/* metrics.h: image error metrics of a test image against a reference (eawdiff, bench). */
#ifndef EAW_METRICS_H
#define EAW_METRICS_H

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EAW_METRICS_MAX_CHANNELS 16

/* Pixels per degree of FLIP's default viewing condition: a 0.7 m wide 3840-pixel monitor seen
 * from 0.7 m (Andersson et al. 2020, sec. 5). */
#define EAW_FLIP_DEFAULT_PPD 67.02064327658226

/* A region of the planes, in plane coordinates (0,0 = first sample of each plane). */
typedef struct eaw_rect {
    int x, y, w, h;
} eaw_rect;

typedef struct eaw_metrics_opts {
    double peak; /* PSNR peak value; default 1 */
    int ssim;    /* 1: compute SSIM (needs a region of at least 11x11) */
    int flip;    /* 1: compute LDR-FLIP (needs 1 or 3 channels, or display planes) */
    double flip_ppd;
} eaw_metrics_opts;

void eaw_metrics_opts_default(eaw_metrics_opts *o);

/* Display-referred planes for SSIM and FLIP: three planes (R,G,B) laid out like the linear
 * input, values expected in [0,1] (they are clamped). Absent: SSIM uses the linear values
 * clamped to [0,1], FLIP their built-in sRGB encoding (eaw_srgb_encode). */
typedef struct eaw_display_planes {
    const float *ref[3];
    const float *test[3];
} eaw_display_planes;

typedef struct eaw_metrics {
    int nchan;
    long long pixels;         /* in the region */
    long long used;           /* pixels finite in every channel of both images */
    long long nonfinite_ref;  /* pixels with a NaN or Inf in some channel of the reference */
    long long nonfinite_test; /* the same for the test image */
    long long nan_test, inf_test, nan_ref, inf_ref; /* samples (pixel x channel) */
    /* Means over used pixels and all channels (NaN when used == 0). */
    double mse, rmse, mae;
    double max_abs; /* largest |x - r| over used samples; first one in scan order wins */
    int max_x, max_y, max_c;
    double relmse;                  /* mean((x-r)^2 / (r^2 + 0.01)) */
    double mrse;                    /* mean((x-r)^2 / (r + 0.01)^2), pbrt's form */
    double smape;                   /* mean(|x-r| / (|x| + |r| + 0.01)) */
    double psnr;                    /* 10 log10(peak^2 / mse); +inf when mse == 0 */
    double ssim;                    /* NaN when not computed or undefined */
    long long ssim_windows;         /* windows that entered the SSIM mean */
    double flip;                    /* mean LDR-FLIP error; NaN when not computed */
    int ssim_display, flip_display; /* 1 when computed on the display planes given */
} eaw_metrics;

/* Compare test against ref: nchan planes each, width*height floats, row-major; region NULL =
 * whole planes. display may be NULL. Pixels with a non-finite sample in either image are counted
 * and left out of every mean; for SSIM, any window that touches one is left out; for FLIP their
 * error is not counted and they enter the filters as 0 in both images. */
eaw_result eaw_metrics_compute(const float *const *ref, const float *const *test, int nchan,
                               int width, int height, const eaw_rect *region,
                               const eaw_display_planes *display, const eaw_metrics_opts *opts,
                               eaw_metrics *out);

/* Mean SSIM of one channel pair over the region (Wang et al. 2004: 11x11 Gaussian window
 * sigma 1.5, K1 0.01, K2 0.03, dynamic range 1), values clamped to [0,1]. valid (may be NULL)
 * marks pixels that may enter a window (nonzero = usable). *nwin receives the window count;
 * the result is NaN when no window fits. */
double eaw_ssim_plane(const float *ref, const float *test, const unsigned char *valid, int width,
                      int height, const eaw_rect *region, long long *nwin);

/* LDR-FLIP (Andersson et al. 2020) of two sRGB-encoded images (planes in [0,1], clamped),
 * region-sized error map into map (w*h floats, may be NULL); returns the mean over valid pixels
 * (valid may be NULL = all). */
eaw_result eaw_flip_ldr(const float *const ref[3], const float *const test[3],
                        const unsigned char *valid, int width, int height, const eaw_rect *region,
                        double ppd, float *map, double *mean);

/* The sRGB transfer function (IEC 61966-2-1) of a linear value clamped to [0,1]. */
float eaw_srgb_encode(float linear);

/* Per-pixel error for the error map: |x - r| averaged over channels, or NaN when a sample of
 * either image is not finite. out has region w*h floats. */
void eaw_metrics_error_map(const float *const *ref, const float *const *test, int nchan, int width,
                           int height, const eaw_rect *region, float *out);

#ifdef __cplusplus
}
#endif

#endif
