/* geom.c: procedural shapes (quads, boxes, cylinders, spheres, arcades, cloth) for the scenes. */
#include "geom.h"

#define TRY(x)                                                                                     \
    do {                                                                                           \
        eaw_result r_ = (x);                                                                       \
        if (r_ != EAW_OK) return r_;                                                               \
    } while (0)

eaw_result eaw_tr_quad(eaw_tr_scene *s, v3 a, v3 b, v3 c, v3 d, int mat)
{
    TRY(eaw_tr_add_tri(s, a, b, c, NULL, NULL, NULL, mat));
    return eaw_tr_add_tri(s, a, c, d, NULL, NULL, NULL, mat);
}

/* Quad given by a corner and two edges; `flip` reverses the front side. */
static eaw_result quad_e(eaw_tr_scene *s, v3 o, v3 e1, v3 e2, int flip, int mat)
{
    v3 a = o, b = vadd(o, e1), c = vadd(vadd(o, e1), e2), d = vadd(o, e2);
    return flip ? eaw_tr_quad(s, a, d, c, b, mat) : eaw_tr_quad(s, a, b, c, d, mat);
}

/* Box from a corner and three edge vectors forming a right-handed frame. */
static eaw_result box_frame(eaw_tr_scene *s, v3 o, v3 ex, v3 ey, v3 ez, int inward, int mat)
{
    v3 ox = vadd(o, ex), oy = vadd(o, ey), oz = vadd(o, ez);
    int f = inward;
    TRY(quad_e(s, o, ez, ey, f, mat));    /* -x */
    TRY(quad_e(s, ox, ey, ez, f, mat));   /* +x */
    TRY(quad_e(s, o, ex, ez, f, mat));    /* -y */
    TRY(quad_e(s, oy, ez, ex, f, mat));   /* +y */
    TRY(quad_e(s, o, ey, ex, f, mat));    /* -z */
    return quad_e(s, oz, ex, ey, f, mat); /* +z */
}

eaw_result eaw_tr_box(eaw_tr_scene *s, v3 lo, v3 hi, int inward, int mat)
{
    v3 d = vsub(hi, lo);
    return box_frame(s, lo, v3_(d.x, 0, 0), v3_(0, d.y, 0), v3_(0, 0, d.z), inward, mat);
}

eaw_result eaw_tr_box_rot(eaw_tr_scene *s, v3 c, v3 size, float yaw_deg, int mat)
{
    float a = yaw_deg * EAW_TR_PI / 180.0f, ca = cosf(a), sa = sinf(a);
    v3 ex = v3_(ca * size.x, 0, -sa * size.x), ez = v3_(sa * size.z, 0, ca * size.z);
    v3 ey = v3_(0, size.y, 0);
    v3 o = vsub(vsub(c, vscale(ex, 0.5f)), vscale(ez, 0.5f));
    return box_frame(s, o, ex, ey, ez, 0, mat);
}

/* Tube around axis a->b with radius r; smooth normals. */
static eaw_result tube(eaw_tr_scene *s, v3 a, v3 b, float r, int seg, int mat)
{
    v3 ax = vnorm(vsub(b, a)), t, bt;
    onb(ax, &t, &bt);
    for (int i = 0; i < seg; i++) {
        float a0 = 2.0f * EAW_TR_PI * i / seg, a1 = 2.0f * EAW_TR_PI * (i + 1) / seg;
        v3 n0 = vadd(vscale(t, cosf(a0)), vscale(bt, sinf(a0)));
        v3 n1 = vadd(vscale(t, cosf(a1)), vscale(bt, sinf(a1)));
        v3 p0 = vmad(a, n0, r), p1 = vmad(a, n1, r), q0 = vmad(b, n0, r), q1 = vmad(b, n1, r);
        TRY(eaw_tr_add_tri(s, p0, p1, q1, &n0, &n1, &n1, mat));
        TRY(eaw_tr_add_tri(s, p0, q1, q0, &n0, &n1, &n0, mat));
    }
    return EAW_OK;
}

eaw_result eaw_tr_rod(eaw_tr_scene *s, v3 a, v3 b, float r, int seg, int mat)
{
    return tube(s, a, b, r, seg, mat);
}

eaw_result eaw_tr_cylinder(eaw_tr_scene *s, v3 base, float r, float h, int seg, int mat)
{
    v3 top = vadd(base, v3_(0, h, 0));
    TRY(tube(s, base, top, r, seg, mat));
    for (int i = 0; i < seg; i++) {
        float a0 = 2.0f * EAW_TR_PI * i / seg, a1 = 2.0f * EAW_TR_PI * (i + 1) / seg;
        v3 d0 = v3_(r * cosf(a0), 0, r * sinf(a0)), d1 = v3_(r * cosf(a1), 0, r * sinf(a1));
        TRY(eaw_tr_add_tri(s, top, vadd(top, d1), vadd(top, d0), NULL, NULL, NULL, mat));
        TRY(eaw_tr_add_tri(s, base, vadd(base, d0), vadd(base, d1), NULL, NULL, NULL, mat));
    }
    return EAW_OK;
}

eaw_result eaw_tr_sphere(eaw_tr_scene *s, v3 c, float r, int seg, int mat)
{
    int rings = seg / 2;
    for (int j = 0; j < rings; j++) {
        float t0 = EAW_TR_PI * j / rings, t1 = EAW_TR_PI * (j + 1) / rings;
        for (int i = 0; i < seg; i++) {
            float p0 = 2.0f * EAW_TR_PI * i / seg, p1 = 2.0f * EAW_TR_PI * (i + 1) / seg;
            v3 n00 = v3_(sinf(t0) * cosf(p0), cosf(t0), sinf(t0) * sinf(p0));
            v3 n01 = v3_(sinf(t0) * cosf(p1), cosf(t0), sinf(t0) * sinf(p1));
            v3 n10 = v3_(sinf(t1) * cosf(p0), cosf(t1), sinf(t1) * sinf(p0));
            v3 n11 = v3_(sinf(t1) * cosf(p1), cosf(t1), sinf(t1) * sinf(p1));
            v3 a = vmad(c, n00, r), b = vmad(c, n01, r), d = vmad(c, n10, r), e = vmad(c, n11, r);
            if (j > 0) TRY(eaw_tr_add_tri(s, a, e, b, &n00, &n11, &n01, mat));
            if (j < rings - 1) TRY(eaw_tr_add_tri(s, a, d, e, &n00, &n10, &n11, mat));
        }
    }
    return EAW_OK;
}

/* Where the ray from the arch centre at angle th leaves the panel rectangle [-w, w] x [0, h]. */
static void panel_edge(float r, float h, float th, float *x, float *y)
{
    float c = cosf(th), sn = sinf(th);
    float t = fabsf(c) > 1e-6f ? r / fabsf(c) : 1e30f;
    if (sn > 1e-6f && h / sn < t) t = h / sn;
    *x = c * t;
    *y = sn * t;
}

eaw_result eaw_tr_arch(eaw_tr_scene *s, v3 c, v3 along, v3 across, float r, float half_w,
                       float top_h, float thick, int seg, int mat)
{
    /* Angles from pi down to 0 with the two panel corners included exactly. */
    float corner = atan2f(top_h, half_w);
    float th[256];
    int n = 0;
    for (int i = 0; i <= seg && n < 250; i++) {
        float a = EAW_TR_PI * (1.0f - (float)i / seg);
        float prev = n ? th[n - 1] : 10.0f;
        if (prev > EAW_TR_PI - corner && a < EAW_TR_PI - corner) th[n++] = EAW_TR_PI - corner;
        if (prev > corner && a < corner) th[n++] = corner;
        th[n++] = a;
    }
    v3 up = v3_(0, 1, 0), back = vscale(across, thick);
    for (int i = 0; i + 1 < n; i++) {
        v3 a0 = vadd(c, vadd(vscale(along, r * cosf(th[i])), vscale(up, r * sinf(th[i]))));
        v3 a1 = vadd(c, vadd(vscale(along, r * cosf(th[i + 1])), vscale(up, r * sinf(th[i + 1]))));
        float x0, y0, x1, y1;
        panel_edge(half_w, top_h, th[i], &x0, &y0);
        panel_edge(half_w, top_h, th[i + 1], &x1, &y1);
        v3 e0 = vadd(c, vadd(vscale(along, x0), vscale(up, y0)));
        v3 e1 = vadd(c, vadd(vscale(along, x1), vscale(up, y1)));
        TRY(eaw_tr_quad(s, a0, e0, e1, a1, mat));
        TRY(eaw_tr_quad(s, vadd(a1, back), vadd(e1, back), vadd(e0, back), vadd(a0, back), mat));
        /* The intrados: the curved underside of the arch. */
        v3 n0 = vnorm(vsub(c, a0)), n1 = vnorm(vsub(c, a1));
        n0 = vsub(n0, vscale(across, vdot(n0, across)));
        n1 = vsub(n1, vscale(across, vdot(n1, across)));
        TRY(eaw_tr_add_tri(s, a0, a1, vadd(a1, back), &n0, &n1, &n1, mat));
        TRY(eaw_tr_add_tri(s, a0, vadd(a1, back), vadd(a0, back), &n0, &n1, &n0, mat));
    }
    return EAW_OK;
}

eaw_result eaw_tr_cloth(eaw_tr_scene *s, v3 top, v3 along, v3 across, float w, float h, float amp,
                        int folds, int mat)
{
    enum { NX = 48, NY = 24 };
    v3 up = v3_(0, 1, 0);
    v3 P[NY + 1][NX + 1], N[NY + 1][NX + 1];
    for (int j = 0; j <= NY; j++)
        for (int i = 0; i <= NX; i++) {
            float u = (float)i / NX, v = (float)j / NY;
            /* Folds deepen towards the hem, as in cloth hung from a rod. */
            float k = 2.0f * EAW_TR_PI * folds, a = amp * (0.3f + 0.7f * v);
            float off = a * sinf(k * u);
            P[j][i] = vadd(
                top, vadd(vadd(vscale(along, u * w), vscale(up, -v * h)), vscale(across, off)));
            v3 du = vadd(along, vscale(across, a * k * cosf(k * u) / w));
            v3 dv = vadd(vscale(up, -1.0f), vscale(across, amp * 0.7f * sinf(k * u) / h));
            N[j][i] = vnorm(vcross(du, dv));
        }
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            TRY(eaw_tr_add_tri(s, P[j][i], P[j][i + 1], P[j + 1][i + 1], &N[j][i], &N[j][i + 1],
                               &N[j + 1][i + 1], mat));
            TRY(eaw_tr_add_tri(s, P[j][i], P[j + 1][i + 1], P[j + 1][i], &N[j][i], &N[j + 1][i + 1],
                               &N[j + 1][i], mat));
        }
    return EAW_OK;
}
