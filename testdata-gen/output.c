/* output.c: writing a film as a Blender 3.x multilayer EXR, and the camera matrices. */
#include "output.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void eaw_tr_matrices(const eaw_tr_view *v, float w2c[16], float w2n[16])
{
    const v3 ax[3] = {v->right, v->up, v->fwd};
    memset(w2c, 0, 16 * sizeof(float));
    for (int j = 0; j < 3; j++) {
        w2c[0 * 4 + j] = ax[j].x;
        w2c[1 * 4 + j] = ax[j].y;
        w2c[2 * 4 + j] = ax[j].z;
        w2c[3 * 4 + j] = -vdot(v->pos, ax[j]);
    }
    w2c[15] = 1.0f;
    /* Camera to NDC: x_ndc = (x / (z a t) + 1) / 2, y_ndc = (1 - y / (z t)) / 2, w = z; the
     * third column gives z_ndc = 1 / z (inverse depth). */
    float P[16] = {0};
    P[0 * 4 + 0] = 0.5f / (v->aspect * v->tan_y);
    P[1 * 4 + 1] = -0.5f / v->tan_y;
    P[2 * 4 + 0] = 0.5f;
    P[2 * 4 + 1] = 0.5f;
    P[2 * 4 + 3] = 1.0f;
    P[3 * 4 + 2] = 1.0f;
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += (double)w2c[r * 4 + k] * P[k * 4 + c];
            w2n[r * 4 + c] = (float)s;
        }
}

float eaw_tr_variance_of_mean(const eaw_tr_film *f, size_t i)
{
    int n = f->samples;
    return n > 1 ? (float)(f->lum_m2[i] / ((double)(n - 1) * n)) : 0.0f;
}

typedef struct chan_src {
    const char *name;
    int plane;   /* film plane, or -1 for a constant */
    int divide;  /* film plane of the colour pass to divide by, or -1 */
    float value; /* the constant */
} chan_src;

eaw_result eaw_tr_write(const char *path, const eaw_tr_film *f, const eaw_tr_view *v,
                        const eaw_attr *extra, int nextra, char *err, size_t errlen)
{
    static const struct {
        const char *pass, *chans;
        int plane, divide;
    } passes[] = {
        {"Combined", "RGB", EAW_TR_COMBINED, -1},
        {"DiffDir", "RGB", EAW_TR_DIFF_DIR, EAW_TR_DIFF_COL},
        {"DiffInd", "RGB", EAW_TR_DIFF_IND, EAW_TR_DIFF_COL},
        {"DiffCol", "RGB", EAW_TR_DIFF_COL, -1},
        {"GlossDir", "RGB", EAW_TR_GLOSS_DIR, EAW_TR_GLOSS_COL},
        {"GlossInd", "RGB", EAW_TR_GLOSS_IND, EAW_TR_GLOSS_COL},
        {"GlossCol", "RGB", EAW_TR_GLOSS_COL, -1},
        {"Emit", "RGB", EAW_TR_EMIT, -1},
        {"Env", "RGB", EAW_TR_ENV, -1},
        {"Normal", "XYZ", EAW_TR_NORMAL, -1},
        {"Denoising Normal", "XYZ", EAW_TR_DN_NORMAL, -1},
        {"Denoising Albedo", "RGB", EAW_TR_DN_ALBEDO, -1},
        {"Denoising Depth", "Z", EAW_TR_DN_DEPTH, -1},
        {"Position", "XYZ", EAW_TR_POSITION, -1},
        {"Depth", "Z", EAW_TR_DEPTH, -1},
    };
    enum { NPASS = sizeof passes / sizeof passes[0] };
    chan_src src[64];
    int n = 0;
    char names[64][64];
    for (int p = 0; p < NPASS; p++)
        for (int c = 0; passes[p].chans[c]; c++) {
            snprintf(names[n], sizeof names[n], "ViewLayer.%s.%c", passes[p].pass,
                     passes[p].chans[c]);
            src[n] = (chan_src){names[n], passes[p].plane + c,
                                passes[p].divide >= 0 ? passes[p].divide + c : -1, 0.0f};
            n++;
        }
    /* Blender's film is opaque unless "transparent" is set: alpha 1 everywhere. */
    src[n++] = (chan_src){"ViewLayer.Combined.A", -1, -1, 1.0f};
    src[n++] = (chan_src){"ViewLayer.Variance.V", -2, -1, 0.0f};

    eaw_part part;
    eaw_result r = eaw_part_init(&part, NULL, f->width, f->height, n);
    if (r != EAW_OK) {
        snprintf(err, errlen, "out of memory");
        return r;
    }
    size_t np = (size_t)f->width * (size_t)f->height;
    for (int c = 0; c < n && r == EAW_OK; c++) {
        r = eaw_part_set_channel(&part, c, src[c].name, EAW_PIXEL_FLOAT);
        if (r != EAW_OK) break;
        float *o = part.channels[c].data;
        if (src[c].plane == -1) {
            for (size_t i = 0; i < np; i++)
                o[i] = src[c].value;
        } else if (src[c].plane == -2) {
            for (size_t i = 0; i < np; i++)
                o[i] = eaw_tr_variance_of_mean(f, i);
        } else if (src[c].divide >= 0) {
            /* Blender's light passes are the mean contribution over the mean colour, so that
             * (Dir + Ind) * Col gives the contribution back; 0 where the colour is 0. */
            const float *a = f->plane[src[c].plane], *b = f->plane[src[c].divide];
            for (size_t i = 0; i < np; i++)
                o[i] = b[i] != 0.0f ? a[i] / b[i] : 0.0f;
        } else {
            memcpy(o, f->plane[src[c].plane], np * sizeof(float));
        }
    }
    if (r != EAW_OK) {
        eaw_part_free(&part);
        snprintf(err, errlen, "out of memory");
        return r;
    }
    eaw_attr attrs[32];
    int na = 0;
    attrs[na] = (eaw_attr){.name = "worldToCamera", .kind = 0};
    attrs[na + 1] = (eaw_attr){.name = "worldToNDC", .kind = 0};
    eaw_tr_matrices(v, attrs[na].m, attrs[na + 1].m);
    na += 2;
    for (int i = 0; i < nextra && na < 32; i++)
        attrs[na++] = extra[i];
    eaw_write_options o;
    eaw_write_options_default(&o);
    r = eaw_exr_write(path, &part, 1, NULL, &o, attrs, na, err, errlen);
    eaw_part_free(&part);
    return r;
}
