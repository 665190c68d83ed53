/* auto_kernel.c: the auto-mode row kernel (auto_kernel.h) in portable 4-lane GCC vectors without
 * FMA, and the variance blur auto.c uses outside the levels. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define VW 4
typedef float vf __attribute__((vector_size(16)));
typedef int vi __attribute__((vector_size(16)));
#define V_SET1(x) ((vf){(x), (x), (x), (x)})
#define V_FMA(a, b, c) ((a) * (b) + (c))
#define V_FNMA(a, b, c) ((c) - (a) * (b))
static inline vf v_load(const float *p)
{
    vf v;
    memcpy(&v, p, sizeof v);
    return v;
}
static inline void v_store(float *p, vf v)
{
    memcpy(p, &v, sizeof v);
}
#define V_LOAD(p) v_load(p)
#define V_STORE(p, v) v_store((p), (v))
static inline vf v_max(vf a, vf c)
{
    vi m = a > c;
    return (vf)(((vi)a & m) | ((vi)c & ~m));
}
#define V_MAX(a, c) v_max((a), (c))
/* 1.5 * 2^23: adding it rounds to an integer (ties to even) for |t| < 2^22. */
#define ROUND_MAGIC 12582912.0f
static inline vf v_floor(vf t)
{
    vf r = (t + V_SET1(ROUND_MAGIC)) - V_SET1(ROUND_MAGIC);
    vi up = r > t;
    return r - (vf)(up & (vi)V_SET1(1.0f));
}
#define V_FLOOR(t) v_floor(t)
static inline vf v_scale(vf p, vf n)
{
    /* (n + 127) << 23 is the float 2^n (0 for n = -127). */
    vi e = ((vi)(n + V_SET1(ROUND_MAGIC)) - (vi)V_SET1(ROUND_MAGIC) + 127) << 23;
    return p * (vf)e;
}
#define V_SCALE(p, n) v_scale((p), (n))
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
