/* preview_out.h: --preview: a display-referred picture of a denoised frame (PNG or JPEG). */
#ifndef EAW_PREVIEW_OUT_H
#define EAW_PREVIEW_OUT_H

#include <stddef.h>

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eaw_preview_opts {
    const char *path;                  /* .png, .jpg or .jpeg */
    const char *ocio, *display, *view; /* as eaw_display_open: NULL = $OCIO / defaults */
    int compare;                       /* 1: noisy | denoised side by side, 2w x h */
} eaw_preview_opts;

/* Checks the name and the display transform before any work, so that a typo fails at once. */
eaw_result eaw_preview_check(const eaw_preview_opts *p, char *err, size_t errlen);

/* Draws the scene-linear planes through the display transform, 8 bit, written atomically.
 * noisy is needed only with compare. */
eaw_result eaw_preview_write(const eaw_preview_opts *p, int w, int h, const float *const noisy[3],
                             const float *const denoised[3], char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
