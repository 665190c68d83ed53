/* auto_footprint.h: the row loop of the per-pixel world footprint (eaw_auto_footprint_raw),
 * included once by each per-ISA source file (auto_estimate.c: baseline SSE2;
 * auto_footprint_avx2.c, auto_footprint_avx512.c). */
#ifndef EAW_AUTO_FOOTPRINT_H
#define EAW_AUTO_FOOTPRINT_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "auto.h"

/* Row y of the raw footprints into foot (every column). sqrt is exact and C11 does not contract
 * a * b + c, so every copy gives the same bits. */
typedef void (*eaw_auto_footprint_row_fn)(const float *const position[3], const float *valid,
                                          int width, int height, int y, float *foot);
void eaw_auto_footprint_row_scalar(const float *const position[3], const float *valid, int width,
                                   int height, int y, float *foot);
void eaw_auto_footprint_row_avx2(const float *const position[3], const float *valid, int width,
                                 int height, int y, float *foot);
void eaw_auto_footprint_row_avx512(const float *const position[3], const float *valid, int width,
                                   int height, int y, float *foot);

#ifdef FOOTPRINT_ROW_FN
static inline float dist3(const float *const p[3], size_t a, size_t b)
{
    float dx = p[0][a] - p[0][b], dy = p[1][a] - p[1][b], dz = p[2][a] - p[2][b];
    return sqrtf(dx * dx + dy * dy + dz * dz);
}

/* The bits of a float and back. */
static inline uint32_t fbits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static inline float bitsf(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* The bits d where c is 1, those of +inf where c is 0 (a mask: see the footprint loop). */
static inline uint32_t or_inf(uint32_t c, uint32_t d)
{
    uint32_t m = 0u - c;
    return (d & m) | (0x7f800000u & ~m);
}

/* dist3 on row pointers (the vectorised loop). */
static inline float dist3f(const float *p0, const float *p1, const float *p2, ptrdiff_t a,
                           ptrdiff_t b)
{
    float dx = p0[a] - p0[b], dy = p1[a] - p1[b], dz = p2[a] - p2[b];
    return sqrtf(dx * dx + dy * dy + dz * dz);
}

/* The raw footprint of pixel (x, y) (-1 = none), the rule of eaw_auto_footprint. */
static float footprint_at(const float *const position[3], const float *valid, int width, int height,
                          int x, int y)
{
    size_t p = (size_t)y * width + x;
    float fx = INFINITY, fy = INFINITY, d;
    if (valid[p]) {
        if (x > 0 && valid[p - 1]) fx = dist3(position, p, p - 1);
        if (x + 1 < width && valid[p + 1] && (d = dist3(position, p, p + 1)) < fx) fx = d;
        if (y > 0 && valid[p - width]) fy = dist3(position, p, p - width);
        if (y + 1 < height && valid[p + width] && (d = dist3(position, p, p + width)) < fy) fy = d;
    }
    float f = isinf(fx) ? fy : isinf(fy) ? fx : fmaxf(fx, fy);
    return isfinite(f) ? f : -1.0f;
}

void FOOTPRINT_ROW_FN(const float *const position[3], const float *valid, int width, int height,
                      int y, float *foot)
{
    const size_t o = (size_t)y * width;
    /* Row ends by the plain rule; between them a loop without branches (it vectorises):
     * each neighbour's distance, infinite where it or the pixel is not valid, then the
     * smaller per axis. dist3 is symmetric to the bit, so the result is the same. */
    const int up = y > 0, dn = y + 1 < height;
    const float *vr = valid + o, *vu = up ? vr - width : vr, *vd = dn ? vr + width : vr;
    const float *p0 = position[0] + o, *p1 = position[1] + o, *p2 = position[2] + o;
    const ptrdiff_t du = up ? -(ptrdiff_t)width : 0, dd = dn ? width : 0;
    float *ip = foot + o;
    for (int x = 0; x < width; x += x == 0 && width > 1 ? width - 1 : 1)
        ip[x] = footprint_at(position, valid, width, height, x, y);
#pragma omp simd
    for (int x = 1; x < width - 1; x++) {
        /* Distances are >= +0 or +inf, ordered as their bit patterns: integer selects and
         * masks, which vectorise where float compares and float selects do not (with
         * trapping math GCC sinks the float arithmetic into branches). */
        const uint32_t inf = 0x7f800000u;
        uint32_t dl = fbits(dist3f(p0, p1, p2, x, x - 1));
        uint32_t dr = fbits(dist3f(p0, p1, p2, x, x + 1));
        uint32_t dU = fbits(dist3f(p0, p1, p2, x, x + du));
        uint32_t dD = fbits(dist3f(p0, p1, p2, x, x + dd));
        uint32_t ok = fbits(vr[x]) != 0;
        dl = or_inf(ok & (fbits(vr[x - 1]) != 0), dl);
        dr = or_inf(ok & (fbits(vr[x + 1]) != 0), dr);
        dU = or_inf(ok & up & (fbits(vu[x]) != 0), dU);
        dD = or_inf(ok & dn & (fbits(vd[x]) != 0), dD);
        uint32_t fx = dr < dl ? dr : dl, fy = dD < dU ? dD : dU;
        uint32_t f = fx == inf ? fy : fy == inf ? fx : fx > fy ? fx : fy;
        ip[x] = f < inf ? bitsf(f) : -1.0f;
    }
}
#endif /* FOOTPRINT_ROW_FN */

#endif
