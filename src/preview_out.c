/* preview_out.c: --preview pictures: OCIO view of the denoised colour, optionally beside the noisy.
 */
#include "preview_out.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "imageio.h"
#include "oiio_io.h"
#include "preview.h"

eaw_result eaw_preview_check(const eaw_preview_opts *p, char *err, size_t errlen)
{
    eaw_image_format f = eaw_image_format_of(p->path);
    if (f != EAW_FMT_PNG && f != EAW_FMT_JPEG) {
        snprintf(err, errlen, "a preview is a .png, .jpg or .jpeg picture");
        return EAW_ERR_ARG;
    }
    eaw_display *d = NULL;
    eaw_result r = eaw_display_open(p->ocio, p->display, p->view, &d, err, errlen);
    eaw_display_close(d);
    return r;
}

eaw_result eaw_preview_write(const eaw_preview_opts *p, int w, int h, const float *const noisy[3],
                             const float *const denoised[3], char *err, size_t errlen)
{
    eaw_display *d = NULL;
    eaw_result r = eaw_display_open(p->ocio, p->display, p->view, &d, err, errlen);
    if (r != EAW_OK) return r;
    int panels = p->compare ? 2 : 1, W = panels * w;
    size_t n = (size_t)w * (size_t)h;
    float *pic[3] = {0}, *disp[3] = {0};
    for (int c = 0; c < 3; c++) {
        pic[c] = malloc((size_t)panels * n * sizeof(float));
        disp[c] = malloc(n * sizeof(float));
        if (!pic[c] || !disp[c]) r = EAW_ERR_NOMEM;
    }
    if (r != EAW_OK) snprintf(err, errlen, "out of memory for the preview");
    for (int k = 0; r == EAW_OK && k < panels; k++) {
        const float *const *src = p->compare && k == 0 ? noisy : denoised;
        r = eaw_display_apply(d, src, disp, n, err, errlen);
        /* Quantised here, round to nearest, so that the picture is what the transform gave. */
        for (int c = 0; r == EAW_OK && c < 3; c++)
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++)
                    pic[c][(size_t)y * (size_t)W + (size_t)(k * w + x)] =
                        roundf(disp[c][(size_t)y * (size_t)w + (size_t)x] * 255.0f) / 255.0f;
    }
    if (r == EAW_OK) {
        eaw_image_meta meta = {.format = eaw_image_format_of(p->path)};
        if (!p->display || !strcmp(p->display, "sRGB")) /* tagged only when it is known */
            snprintf(meta.colorspace, sizeof meta.colorspace, "sRGB");
        const float *planes[3] = {pic[0], pic[1], pic[2]};
        r = eaw_oiio_write(p->path, meta.format, W, h, 3, planes, 8, &meta, err, errlen);
    }
    for (int c = 0; c < 3; c++) {
        free(pic[c]);
        free(disp[c]);
    }
    eaw_display_close(d);
    return r;
}
