/* vec_scalar.h: the vector vocabulary of the row kernels (atrous_kernel.h, auto_kernel.h) in
 * portable 4-lane GCC vectors without FMA: plain C for any target. */
#ifndef EAW_VEC_SCALAR_H
#define EAW_VEC_SCALAR_H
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
    vf r = (t + V_SET1(ROUND_MAGIC)) - V_SET1(ROUND_MAGIC); /* nearest */
    vi up = r > t;                                          /* then one less */
    return r - (vf)(up & (vi)V_SET1(1.0f));
}
#define V_FLOOR(t) v_floor(t)
static inline vf v_scale(vf p, vf n)
{
    /* bits(n + M) - bits(M) = n; (n + 127) << 23 is the float 2^n (0 for n = -127). */
    vi e = ((vi)(n + V_SET1(ROUND_MAGIC)) - (vi)V_SET1(ROUND_MAGIC) + 127) << 23;
    return p * (vf)e;
}
#define V_SCALE(p, n) v_scale((p), (n))

#endif
