/* preview.h: display transforms (OpenColorIO) and PNG pictures of errors (OpenImageIO), in C. */
#ifndef EAW_PREVIEW_H
#define EAW_PREVIEW_H

#include <stddef.h>

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A scene-linear to display transform: an OpenColorIO display/view, or the built-in
 * linear-to-sRGB encoding (IEC 61966-2-1) when there is no config. */
typedef struct eaw_display eaw_display;

/* config: path of a config.ocio, or NULL for $OCIO, or NULL with $OCIO unset or empty for the
 * built-in transform. display/view NULL: the config's defaults. Without a config, display may
 * only be "sRGB" and view "Standard" (what the built-in transform is). On failure err says what
 * is wrong and which names exist. */
eaw_result eaw_display_open(const char *config, const char *display, const char *view,
                            eaw_display **out, char *err, size_t errlen);

/* e.g. "OCIO /path/config.ocio, display sRGB, view Filmic" or "built-in linear to sRGB". */
const char *eaw_display_describe(const eaw_display *d);

/* Transform n pixels of three planes (in may equal out). Non-finite input samples are treated
 * as 0. Output is clamped to [0,1]. */
eaw_result eaw_display_apply(const eaw_display *d, const float *const in[3], float *const out[3],
                             size_t n, char *err, size_t errlen);

void eaw_display_close(eaw_display *d);

/* The false-colour scale of the error pictures: t in [0,1] to 8-bit sRGB; t = 1 is the hottest
 * colour. Non-finite errors are drawn in EAW_NONFINITE_RGB, which is not on the scale. */
void eaw_error_colour(double t, unsigned char rgb[3]);
#define EAW_NONFINITE_R 0
#define EAW_NONFINITE_G 255
#define EAW_NONFINITE_B 255

/* Error map PNG: err (w*h, NaN = non-finite) scaled linearly from 0 to vmax (> 0), with a legend
 * bar below labelled with the scale and `what`. Written atomically (temporary + rename). */
eaw_result eaw_write_error_map(const char *path, const float *err, int w, int h, double vmax,
                               const char *what, char *errbuf, size_t errlen);

/* Montage PNG: reference | test | error side by side, each w x h, with a label above each panel.
 * ref and test are display-referred planes in [0,1]; the error map is drawn as in
 * eaw_write_error_map. labels[0..2] are the panel titles. */
eaw_result eaw_write_montage(const char *path, const float *const ref[3],
                             const float *const test[3], const float *err, int w, int h,
                             double vmax, const char *const labels[3], char *errbuf, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
