/* auto_kernel.c: the auto-mode row kernel (auto_kernel.h) in portable 4-lane GCC vectors without
 * FMA, and the variance blur auto.c uses outside the levels. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec_scalar.h"
#define ROW_FN eaw_auto_row_scalar
#define ALPHA_FN eaw_auto_alpha_scalar
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"

int eaw_auto_blur3(const float *src, int w, int h, int threads, float *dst)
{
    int nomem = 0;
#pragma omp parallel num_threads(threads) reduction(| : nomem)
    {
        float *v = malloc((size_t)(w + 2) * sizeof *v);
        nomem = v == NULL;
#pragma omp for schedule(static)
        for (int y = 0; y < h; y++)
            if (v) ak_blur_row(src, w, h, y, v, dst + (size_t)y * w);
        free(v);
    }
    return nomem ? -1 : 0;
}

void eaw_auto_blur3_row(const float *src, int w, int h, int y, float *v, float *dst)
{
    ak_blur_row(src, w, h, y, v, dst);
}
