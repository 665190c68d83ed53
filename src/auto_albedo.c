/* auto_albedo.c: whether an albedo AOV explains the colour (auto mode demodulates only then). */
#include <math.h>
#include <stdlib.h>

#include "auto.h"

/*
 * Demodulation assumes colour = albedo x illumination, with the illumination smoother than the
 * colour. An albedo that does not explain the colour (a wrong --albedo-file, a pass of another
 * frame, data from another scene) breaks that: the filter then averages colour/albedo and
 * multiplies back by the pixel's own albedo, and the mean of those ratios is not the ratio of
 * the means (uniform noise in colour and albedo doubled the colour's mean). The test compares
 * the relative detail of the illumination's luminance before and after demodulation,
 *     D(v) = mean of ((v(p) - v(q)) / (|v(p)| + |v(q)|))^2
 * over horizontal and vertical neighbour pairs of pixels that are neither background nor black
 * texels, with a finite, nonzero sum. Dividing by a true albedo takes texture out and leaves the
 * noise's relative size alone, so D does not grow; dividing by an unrelated one adds its variation.
 * Measured ratios D(demodulated) / D(colour) in eawdenoise(1), AUTO MODE: 0.63-0.996 on every
 * tracer scene (1, 4, 16 spp and references) and Blender 3.4 file, 1.19-53 with a uniform random
 * albedo, up to 2.5 with another scene's. Row sums are added in row order: the same bits for any
 * thread count. D is taken over pairs of rows 0, s, 2s, ... and the row below each
 * (eaw_auto_albedo_stride).
 */

/* Luminance of row y of the illumination (colour minus emission, z: a row of zeros when there is
 * none) and of it demodulated, and 1 where the pixel is neither background nor a black texel
 * (the filter keeps those as they are, whatever the albedo). */
static void lum_row(const eaw_frame *f, const float *const alb[3], const float *z, int y, float *lr,
                    float *ld, float *okr)
{
    const int w = f->width;
    const size_t o = (size_t)y * (size_t)w;
    const float *c0 = f->color[0] + o, *c1 = f->color[1] + o, *c2 = f->color[2] + o;
    const float *e0 = f->emission[0] ? f->emission[0] + o : z;
    const float *e1 = f->emission[1] ? f->emission[1] + o : z;
    const float *e2 = f->emission[2] ? f->emission[2] + o : z;
    const float *a0 = alb[0] + o, *a1 = alb[1] + o, *a2 = alb[2] + o;
    const float *bg = f->background ? f->background + o : z;
    const float *al = f->alpha ? f->alpha + o : NULL;
#pragma omp simd
    for (int x = 0; x < w; x++) {
        const float r = c0[x] - e0[x], g = c1[x] - e1[x], b = c2[x] - e2[x];
        lr[x] = eaw_luma(r, g, b);
        ld[x] = eaw_luma(r / eaw_demod_factor(a0[x]), g / eaw_demod_factor(a1[x]),
                         b / eaw_demod_factor(a2[x]));
        const float eps = EAW_AUTO_ALBEDO_EPS;
        const int black = !(a0[x] >= eps) & !(a1[x] >= eps) & !(a2[x] >= eps);
        okr[x] = (bg[x] != 0) | black ? 0.0f : 1.0f;
    }
    if (al)
        for (int x = 0; x < w; x++)
            if (al[x] == 0) okr[x] = 0.0f;
}

/* Sums over the pairs (a[x], b[x]) usable where both ok: the squared relative difference into
 * s[0], the count into s[1]. */
static void pairs(const float *a, const float *b, const float *oa, const float *ob, int n,
                  float s[2])
{
    float sum = 0, cnt = 0;
#pragma omp simd reduction(+ : sum, cnt)
    for (int x = 0; x < n; x++) {
        const float den = fabsf(a[x]) + fabsf(b[x]);
        const int use = (oa[x] > 0) & (ob[x] > 0) & (den > 0) & (den < INFINITY);
        const float r = (a[x] - b[x]) / (use ? den : 1.0f);
        sum += use ? r * r : 0.0f;
        cnt += use ? 1.0f : 0.0f;
    }
    s[0] = sum, s[1] = cnt;
}

eaw_result eaw_auto_albedo_detail(const eaw_frame *f, const float *const alb[3], int threads,
                                  double *ratio)
{
    const int w = f->width, h = f->height;
    /* Rows 0, s, 2s, ...: their horizontal pairs and the vertical ones to the row below. A
     * quarter of a 1080p frame's rows still gives a million pairs, at a quarter of the cost
     * (the 1080p atrium: 0.9949 for s = 1, 2 and 4; with a random albedo 1.6497, 1.6489,
     * 1.6474). */
    const int s = eaw_auto_albedo_stride(h), nr = (h + s - 1) / s;
    double *rows = calloc((size_t)nr * 4, sizeof *rows);
    if (!rows) return EAW_ERR_NOMEM;
    int nomem = 0;
#pragma omp parallel num_threads(threads) reduction(| : nomem)
    {
        float *buf = calloc((size_t)w * 7, sizeof *buf);
        nomem = buf == NULL;
        float *cur = buf, *nxt = buf ? buf + 3 * (size_t)w : NULL;
        float *z = buf ? buf + 6 * (size_t)w : NULL;
        int have = -1; /* the image row held in cur (s = 1: the last one's lower row) */
#pragma omp for schedule(static)
        for (int k = 0; k < nr; k++) {
            if (!buf) continue;
            const int y = k * s;
            if (have != y) lum_row(f, alb, z, y, cur, cur + w, cur + 2 * w);
            if (y + 1 < h) lum_row(f, alb, z, y + 1, nxt, nxt + w, nxt + 2 * w);
            float hr[2], hd[2], vr[2] = {0, 0}, vd[2] = {0, 0};
            const float *ok = cur + 2 * w, *ok1 = nxt + 2 * w;
            pairs(cur, cur + 1, ok, ok + 1, w - 1, hr);
            pairs(cur + w, cur + w + 1, ok, ok + 1, w - 1, hd);
            if (y + 1 < h) {
                pairs(cur, nxt, ok, ok1, w, vr);
                pairs(cur + w, nxt + w, ok, ok1, w, vd);
            }
            double *r = rows + 4 * (size_t)k;
            r[0] = (double)hr[0] + vr[0], r[1] = (double)hr[1] + vr[1];
            r[2] = (double)hd[0] + vd[0], r[3] = (double)hd[1] + vd[1];
            float *t = cur;
            cur = nxt, nxt = t;
            have = y + 1;
        }
        free(buf);
    }
    double t[4] = {0, 0, 0, 0};
    for (int k = 0; k < nr; k++)
        for (int i = 0; i < 4; i++)
            t[i] += rows[4 * (size_t)k + i];
    free(rows);
    if (nomem) return EAW_ERR_NOMEM;
    const double dr = t[1] > 0 ? t[0] / t[1] : 0, dd = t[3] > 0 ? t[2] / t[3] : 0;
    /* No detail without demodulation (a flat or empty image): nothing to tell, and dividing by
     * a constant albedo is harmless; detail only with it means the albedo brought it. */
    *ratio = dr > 0 ? dd / dr : dd > 0 ? INFINITY : 1.0;
    return EAW_OK;
}
