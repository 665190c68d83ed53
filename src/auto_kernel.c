/* auto_kernel.c: the auto-mode row kernel (auto_kernel.h) in portable 4-lane GCC vectors without
 * FMA, and the 3x3 blur row auto.c uses outside the levels. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec_scalar.h"
#define ROW_FN eaw_auto_row_scalar
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"

void eaw_auto_blur3_row(const float *src, int w, int h, int y, float *v, float *dst)
{
    ak_blur_row(src, w, h, y, v, dst);
}

void eaw_auto_den_row(const float *ok, int w, int h, int y, float *v, unsigned char *den)
{
    unsigned char *d = den + (size_t)y * w;
    const float *k = ok + (size_t)y * w;
    float *b = v + w + 2;
    ak_blur_row(ok, w, h, y, v, b);
    /* Sums of sixteenths in [0, 1], each exact in float. */
    for (int x = 0; x < w; x++)
        d[x] = k[x] > 0 ? (unsigned char)(b[x] * 16.0f) : 0;
}

void eaw_auto_var_smooth_row(const float *var, const unsigned char *den, int w, int h, int y,
                             float *v, float *dst)
{
    const unsigned char *d = den + (size_t)y * w;
    float *g = v + w + 2;
    ak_blur_row(var, w, h, y, v, g);
    /* Both sides of the select computed (the loop vectorises); d / 16 is exact. */
#pragma omp simd
    for (int x = 0; x < w; x++) {
        const int di = d[x];
        const float q = g[x] / (di ? (float)di * 0.0625f : 1.0f);
        dst[x] = di ? q : 0.0f;
    }
}
