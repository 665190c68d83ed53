/* tmath.h: small float vector helpers for the path tracer (header-only, all static inline). */
#ifndef EAW_TR_TMATH_H
#define EAW_TR_TMATH_H

#include <math.h>

#define EAW_TR_PI 3.14159265358979323846f

typedef struct v3 {
    float x, y, z;
} v3;

static inline v3 v3_(float x, float y, float z)
{
    return (v3){x, y, z};
}
static inline v3 v3s(float s)
{
    return (v3){s, s, s};
}
static inline v3 vadd(v3 a, v3 b)
{
    return (v3){a.x + b.x, a.y + b.y, a.z + b.z};
}
static inline v3 vsub(v3 a, v3 b)
{
    return (v3){a.x - b.x, a.y - b.y, a.z - b.z};
}
static inline v3 vmul(v3 a, v3 b)
{
    return (v3){a.x * b.x, a.y * b.y, a.z * b.z};
}
static inline v3 vscale(v3 a, float s)
{
    return (v3){a.x * s, a.y * s, a.z * s};
}
static inline v3 vmad(v3 a, v3 b, float s)
{
    return (v3){a.x + b.x * s, a.y + b.y * s, a.z + b.z * s};
}
static inline float vdot(v3 a, v3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline v3 vcross(v3 a, v3 b)
{
    return (v3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
static inline float vlen(v3 a)
{
    return sqrtf(vdot(a, a));
}
static inline v3 vnorm(v3 a)
{
    float l = vlen(a);
    return l > 0.0f ? vscale(a, 1.0f / l) : a;
}
static inline float vmaxc(v3 a)
{
    return fmaxf(a.x, fmaxf(a.y, a.z));
}
static inline int vzero(v3 a)
{
    return a.x == 0.0f && a.y == 0.0f && a.z == 0.0f;
}
/* Rec. 709 luminance, the weights Blender and OpenEXR use for linear sRGB primaries. */
static inline float vlum(v3 a)
{
    return 0.2126f * a.x + 0.7152f * a.y + 0.0722f * a.z;
}
static inline v3 vlerp(v3 a, v3 b, float t)
{
    return vadd(vscale(a, 1.0f - t), vscale(b, t));
}

/* Orthonormal basis around unit n, branchless (Duff et al., JCGT 2017). */
static inline void onb(v3 n, v3 *t, v3 *b)
{
    float s = copysignf(1.0f, n.z);
    float a = -1.0f / (s + n.z);
    float c = n.x * n.y * a;
    *t = (v3){1.0f + s * n.x * n.x * a, s * c, -s * n.x};
    *b = (v3){c, s + n.y * n.y * a, -n.y};
}

/* Local (tangent-space) vector to world, with basis t, b, n. */
static inline v3 to_world(v3 l, v3 t, v3 b, v3 n)
{
    return vadd(vadd(vscale(t, l.x), vscale(b, l.y)), vscale(n, l.z));
}

#endif
