/* render.c: the unidirectional path tracer (NEE + MIS, Russian roulette) and the tiled film loop.
 */
#include "render.h"

#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "rng.h"

#define TILE 16
/* Below this GGX roughness a lobe counts as specular for the denoising features, as Cycles
 * does: the features are then taken from what the near-mirror reflects. */
#define SPECULAR_ROUGHNESS 0.075f
#define RR_START 3

eaw_result eaw_tr_film_init(eaw_tr_film *f, int width, int height)
{
    memset(f, 0, sizeof *f);
    f->width = width;
    f->height = height;
    size_t n = (size_t)width * (size_t)height;
    for (int i = 0; i < EAW_TR_NPLANES; i++)
        if (!(f->plane[i] = calloc(n, sizeof(float)))) {
            eaw_tr_film_free(f);
            return EAW_ERR_NOMEM;
        }
    f->lum_mean = calloc(n, sizeof(double));
    f->lum_m2 = calloc(n, sizeof(double));
    if (!f->lum_mean || !f->lum_m2) {
        eaw_tr_film_free(f);
        return EAW_ERR_NOMEM;
    }
    return EAW_OK;
}

void eaw_tr_film_free(eaw_tr_film *f)
{
    for (int i = 0; i < EAW_TR_NPLANES; i++)
        free(f->plane[i]);
    free(f->lum_mean);
    free(f->lum_m2);
    memset(f, 0, sizeof *f);
}

eaw_tr_view eaw_tr_view_for(const eaw_tr_camera *c, int width, int height, int frame, int nframes)
{
    v3 pos = c->pos;
    if (nframes > 1) {
        /* The path: an orbit about the target's vertical axis while dollying in. */
        float t = (float)frame / (float)(nframes - 1);
        float a = (t - 0.5f) * c->orbit_deg * EAW_TR_PI / 180.0f;
        v3 r = vsub(pos, c->target);
        r = v3_(cosf(a) * r.x + sinf(a) * r.z, r.y, -sinf(a) * r.x + cosf(a) * r.z);
        pos = vadd(c->target, vscale(r, 1.0f - c->dolly * t));
    }
    eaw_tr_view v;
    v.pos = pos;
    v.fwd = vnorm(vsub(c->target, pos));
    v.right = vnorm(vcross(v.fwd, c->up));
    v.up = vcross(v.right, v.fwd);
    v.tan_y = tanf(0.5f * c->fov_y * EAW_TR_PI / 180.0f);
    v.aspect = (float)width / (float)height;
    return v;
}

/* ---- ray queries ---- */

typedef struct hit {
    float t;
    v3 p, ng, ns; /* ng: unit geometric normal of the triangle's winding; ns: shading normal */
    int mat;
} hit;

static int intersect(const eaw_tr_scene *s, v3 o, v3 d, hit *h)
{
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    struct RTCRayHit rh;
    rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = INFINITY;
    rh.ray.mask = 0xffffffffu;
    rh.ray.flags = 0;
    rh.ray.time = 0.0f;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(s->rtc, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return 0;
    unsigned prim = rh.hit.primID;
    const uint32_t *ix = s->idx + 3 * prim;
    const float *a = s->pos + 3 * ix[0], *b = s->pos + 3 * ix[1], *c = s->pos + 3 * ix[2];
    v3 A = v3_(a[0], a[1], a[2]), B = v3_(b[0], b[1], b[2]), C = v3_(c[0], c[1], c[2]);
    h->t = rh.ray.tfar;
    h->p = vmad(o, d, rh.ray.tfar);
    h->ng = vnorm(vcross(vsub(B, A), vsub(C, A)));
    float u = rh.hit.u, w = rh.hit.v; /* Embree: P = (1-u-v) v0 + u v1 + v v2 */
    const float *na = s->nrm + 3 * ix[0], *nb = s->nrm + 3 * ix[1], *nc = s->nrm + 3 * ix[2];
    float k0 = 1.0f - u - w;
    h->ns = vnorm(v3_(k0 * na[0] + u * nb[0] + w * nc[0], k0 * na[1] + u * nb[1] + w * nc[1],
                      k0 * na[2] + u * nb[2] + w * nc[2]));
    h->mat = s->tmat[prim];
    return 1;
}

static int occluded(const eaw_tr_scene *s, v3 o, v3 d, float tmax)
{
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    struct RTCRay r;
    r.org_x = o.x, r.org_y = o.y, r.org_z = o.z;
    r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
    r.tnear = 0.0f;
    r.tfar = tmax;
    r.mask = 0xffffffffu;
    r.flags = 0;
    r.time = 0.0f;
    rtcOccluded1(s->rtc, &ctx, &r);
    return r.tfar < 0.0f; /* Embree sets tfar to -inf on a hit */
}

/* Self-intersection offset along the geometric normal, scaled with the coordinates' magnitude. */
static v3 offset(v3 p, v3 n)
{
    float m = fmaxf(fabsf(p.x), fmaxf(fabsf(p.y), fabsf(p.z)));
    return vmad(p, n, 1e-4f * (1.0f + m));
}

/* ---- BSDFs ---- */

typedef struct bsdf {
    eaw_tr_bsdf kind;
    v3 color;
    float alpha; /* GGX alpha = roughness^2 */
    v3 n, t, b;  /* shading frame, n on the side of wo */
    v3 ng;       /* geometric normal on the side of wo */
    v3 wo;
} bsdf;

static float ggx_d(float a2, float cosh)
{
    float k = cosh * cosh * (a2 - 1.0f) + 1.0f;
    return a2 / (EAW_TR_PI * k * k);
}

/* Smith's uncorrelated masking for GGX (Walter et al., EGSR 2007, eq. 34). */
static float ggx_g1(float a2, float c)
{
    return 2.0f * c / (c + sqrtf(a2 + (1.0f - a2) * c * c));
}

static v3 schlick(v3 f0, float c)
{
    float k = 1.0f - fmaxf(c, 0.0f), k5 = k * k * k * k * k;
    return vadd(f0, vscale(vsub(v3s(1.0f), f0), k5));
}

/* f(wo, wi) * cos(n, wi), and the pdf of bsdf_sample choosing wi (solid angle). */
static v3 bsdf_eval(const bsdf *m, v3 wi, float *pdf)
{
    *pdf = 0.0f;
    float ci = vdot(m->n, wi);
    if (m->kind == EAW_TR_MIRROR || ci <= 0.0f || vdot(m->ng, wi) <= 0.0f) return v3s(0.0f);
    if (m->kind == EAW_TR_DIFFUSE) {
        *pdf = ci / EAW_TR_PI;
        return vscale(m->color, ci / EAW_TR_PI);
    }
    float co = vdot(m->n, m->wo);
    v3 h = vnorm(vadd(m->wo, wi));
    float ch = vdot(m->n, h), oh = vdot(m->wo, h);
    if (co <= 0.0f || ch <= 0.0f || oh <= 0.0f) return v3s(0.0f);
    float a2 = m->alpha * m->alpha, D = ggx_d(a2, ch);
    float G = ggx_g1(a2, co) * ggx_g1(a2, ci);
    *pdf = D * ch / (4.0f * oh);
    return vscale(schlick(m->color, oh), D * G / (4.0f * co));
}

/* Draws wi; *weight = f cos / pdf. Returns 0 when the path is absorbed. */
static int bsdf_sample(const bsdf *m, eaw_tr_rng *rng, v3 *wi, v3 *weight, float *pdf, int *delta)
{
    float u1 = rng_f(rng), u2 = rng_f(rng);
    *delta = 0;
    if (m->kind == EAW_TR_MIRROR) {
        *wi = vsub(vscale(m->n, 2.0f * vdot(m->n, m->wo)), m->wo);
        *weight = m->color;
        *pdf = 0.0f;
        *delta = 1;
        return vdot(*wi, m->ng) > 0.0f;
    }
    if (m->kind == EAW_TR_DIFFUSE) {
        /* Cosine-weighted hemisphere (Malley's method). */
        float r = sqrtf(u1), ph = 2.0f * EAW_TR_PI * u2;
        v3 l = v3_(r * cosf(ph), r * sinf(ph), sqrtf(fmaxf(0.0f, 1.0f - u1)));
        *wi = to_world(l, m->t, m->b, m->n);
        if (vdot(*wi, m->ng) <= 0.0f || l.z <= 0.0f) return 0;
        *weight = m->color;
        *pdf = l.z / EAW_TR_PI;
        return 1;
    }
    /* GGX: half vector from D(h) cos(h) (Walter et al. 2007, eqs. 35-36). */
    float a2 = m->alpha * m->alpha;
    float t2 = a2 * u1 / fmaxf(1.0f - u1, 1e-7f), ch = 1.0f / sqrtf(1.0f + t2);
    float sh = sqrtf(fmaxf(0.0f, 1.0f - ch * ch)), ph = 2.0f * EAW_TR_PI * u2;
    v3 h = to_world(v3_(sh * cosf(ph), sh * sinf(ph), ch), m->t, m->b, m->n);
    float oh = vdot(m->wo, h);
    if (oh <= 0.0f) return 0;
    *wi = vsub(vscale(h, 2.0f * oh), m->wo);
    float ci = vdot(m->n, *wi), co = vdot(m->n, m->wo);
    if (ci <= 0.0f || co <= 0.0f || vdot(*wi, m->ng) <= 0.0f) return 0;
    float G = ggx_g1(a2, co) * ggx_g1(a2, ci);
    *pdf = ggx_d(a2, ch) * ch / (4.0f * oh);
    *weight = vscale(schlick(m->color, oh), G * oh / (co * ch));
    return 1;
}

/* Power heuristic, beta = 2 (Veach 1997, ch. 9). */
static float mis(float a, float b)
{
    a *= a;
    b *= b;
    return a + b > 0.0f ? a / (a + b) : 0.0f;
}

/* Solid-angle pdf of NEE picking direction wi from the sky (cosine about +y, upper half). */
static float sky_pdf(v3 wi)
{
    return wi.y > 0.0f ? wi.y / EAW_TR_PI : 0.0f;
}

static v3 emitted(const eaw_tr_material *m, v3 ng, v3 dir)
{
    if (vzero(m->emission) || (!m->two_sided_emission && vdot(ng, dir) >= 0.0f)) return v3s(0.0f);
    return m->emission;
}

/* Solid-angle pdf of NEE choosing the emitter point p (normal ng) seen from o. */
static float area_pdf(const eaw_tr_scene *s, const eaw_tr_material *m, v3 o, v3 p, v3 ng)
{
    v3 d = vsub(p, o);
    float d2 = vdot(d, d), c = fabsf(vdot(ng, d)) / sqrtf(d2);
    if (c <= 0.0f || s->emit_total <= 0.0f) return 0.0f;
    return fmaxf(vlum(m->emission), 1e-6f) / s->emit_total * d2 / c;
}

/* ---- one path ---- */

typedef struct sample_out {
    v3 L, dd, di, gd, gi, emit, env, dcol, gcol, nrm, dn_n, dn_a;
    float dn_d;
    int rays;
} sample_out;

/* Adds a contribution to Combined and to the pass its first bounce decides: light arriving at
 * the first surface is direct, anything later indirect (Cycles' convention). */
static void contribute(sample_out *o, int glossy, int at_first, v3 c)
{
    o->L = vadd(o->L, c);
    v3 *dst = glossy ? (at_first ? &o->gd : &o->gi) : (at_first ? &o->dd : &o->di);
    *dst = vadd(*dst, c);
}

static void next_event(const eaw_tr_scene *s, const bsdf *m, v3 p, v3 beta, eaw_tr_rng *rng,
                       sample_out *o, int glossy, int at_first)
{
    v3 po = offset(p, m->ng);
    float pdf_b;
    if (s->nemit) {
        float u = rng_f(rng), u1 = rng_f(rng), u2 = rng_f(rng);
        int lo = 0, hi = s->nemit - 1;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (s->emit_cdf[mid] > u)
                hi = mid;
            else
                lo = mid + 1;
        }
        int tri = s->emit_tri[lo];
        const uint32_t *ix = s->idx + 3 * tri;
        const float *a = s->pos + 3 * ix[0], *b = s->pos + 3 * ix[1], *c = s->pos + 3 * ix[2];
        v3 A = v3_(a[0], a[1], a[2]), B = v3_(b[0], b[1], b[2]), C = v3_(c[0], c[1], c[2]);
        float su = sqrtf(u1), b0 = 1.0f - su, b1 = u2 * su;
        v3 q = vadd(vadd(vscale(A, b0), vscale(B, b1)), vscale(C, 1.0f - b0 - b1));
        v3 ng = vnorm(vcross(vsub(B, A), vsub(C, A)));
        const eaw_tr_material *lm = &s->mats[s->tmat[tri]];
        v3 d = vsub(q, po);
        float dist = vlen(d);
        v3 wi = vscale(d, 1.0f / dist);
        v3 le = emitted(lm, ng, wi);
        if (!vzero(le)) {
            v3 f = bsdf_eval(m, wi, &pdf_b);
            float pdf_l = area_pdf(s, lm, po, q, ng);
            if (!vzero(f) && pdf_l > 0.0f) {
                o->rays++;
                if (!occluded(s, po, wi, dist * (1.0f - 1e-4f)))
                    contribute(o, glossy, at_first,
                               vscale(vmul(vmul(beta, f), le), mis(pdf_l, pdf_b) / pdf_l));
            }
        }
    }
    for (int i = 0; i < s->npoints; i++) {
        v3 d = vsub(s->points[i].pos, po);
        float d2 = vdot(d, d), dist = sqrtf(d2);
        v3 wi = vscale(d, 1.0f / dist);
        v3 f = bsdf_eval(m, wi, &pdf_b);
        if (vzero(f)) continue;
        o->rays++;
        if (!occluded(s, po, wi, dist))
            contribute(o, glossy, at_first,
                       vscale(vmul(vmul(beta, f), s->points[i].intensity), 1.0f / d2));
    }
    if (s->has_sun) {
        v3 f = bsdf_eval(m, s->sun_dir, &pdf_b);
        if (!vzero(f)) {
            o->rays++;
            if (!occluded(s, po, s->sun_dir, INFINITY))
                contribute(o, glossy, at_first, vmul(vmul(beta, f), s->sun_irradiance));
        }
    }
    if (s->has_sky) {
        float u1 = rng_f(rng), u2 = rng_f(rng), r = sqrtf(u1), ph = 2.0f * EAW_TR_PI * u2;
        v3 wi = v3_(r * cosf(ph), sqrtf(fmaxf(0.0f, 1.0f - u1)), r * sinf(ph));
        float pdf_e = sky_pdf(wi);
        v3 f = bsdf_eval(m, wi, &pdf_b);
        if (!vzero(f) && pdf_e > 0.0f) {
            o->rays++;
            if (!occluded(s, po, wi, INFINITY))
                contribute(
                    o, glossy, at_first,
                    vscale(vmul(vmul(beta, f), eaw_tr_sky(s, wi)), mis(pdf_e, pdf_b) / pdf_e));
        }
    }
}

static void trace_path(const eaw_tr_scene *s, const eaw_tr_view *v, v3 d, eaw_tr_rng *rng,
                       sample_out *o)
{
    memset(o, 0, sizeof *o);
    v3 orig = v->pos, beta = v3s(1.0f), feat_beta = v3s(1.0f), p_prev = v->pos;
    int glossy = 0, delta_prev = 1, feat_done = 0;
    float pdf_prev = 0.0f, path_len = 0.0f;
    for (int bounce = 0;; bounce++) {
        hit h;
        o->rays++;
        if (!intersect(s, orig, d, &h)) {
            v3 le = eaw_tr_sky(s, d);
            if (bounce == 0) {
                o->env = le;
                o->L = le;
                o->dn_a = le;
            } else {
                float w = (!delta_prev && s->has_sky) ? mis(pdf_prev, sky_pdf(d)) : 1.0f;
                contribute(o, glossy, bounce == 1, vscale(vmul(beta, le), w));
                if (!feat_done) o->dn_a = vmul(feat_beta, le);
            }
            return;
        }
        path_len += h.t;
        const eaw_tr_material *mat = &s->mats[h.mat];
        v3 le = emitted(mat, h.ng, d);
        if (!vzero(le)) {
            if (bounce == 0) {
                o->emit = le;
                o->L = le;
            } else {
                float w = delta_prev ? 1.0f : mis(pdf_prev, area_pdf(s, mat, p_prev, h.p, h.ng));
                contribute(o, glossy, bounce == 1, vscale(vmul(beta, le), w));
            }
        }
        bsdf m;
        m.kind = mat->bsdf;
        m.color = eaw_tr_albedo(mat, h.p);
        m.alpha = fmaxf(mat->roughness * mat->roughness, 1e-3f);
        m.wo = vscale(d, -1.0f);
        m.ng = vdot(h.ng, m.wo) >= 0.0f ? h.ng : vscale(h.ng, -1.0f);
        m.n = vdot(h.ns, m.ng) >= 0.0f ? h.ns : vscale(h.ns, -1.0f);
        if (vdot(m.n, m.wo) <= 1e-4f)
            m.n = m.ng; /* interpolated normal faces away from the viewer: use the true one */
        onb(m.n, &m.t, &m.b);
        int specular = m.kind == EAW_TR_MIRROR ||
                       (m.kind == EAW_TR_GLOSSY && mat->roughness < SPECULAR_ROUGHNESS);
        if (bounce == 0) {
            o->nrm = m.n;
            glossy = m.kind != EAW_TR_DIFFUSE;
            if (glossy)
                o->gcol = m.color;
            else
                o->dcol = m.color;
        }
        if (!feat_done) {
            if (specular) {
                feat_beta = vmul(feat_beta, m.color);
            } else {
                o->dn_n = v3_(vdot(m.n, v->right), vdot(m.n, v->up), vdot(m.n, v->fwd));
                o->dn_a = vmul(feat_beta, m.color);
                o->dn_d = path_len;
                feat_done = 1;
            }
        }
        if (bounce + 1 >= s->max_depth) return;
        if (m.kind != EAW_TR_MIRROR) next_event(s, &m, h.p, beta, rng, o, glossy, bounce == 0);
        v3 wi, wgt;
        if (!bsdf_sample(&m, rng, &wi, &wgt, &pdf_prev, &delta_prev)) return;
        beta = vmul(beta, wgt);
        if (bounce + 1 >= RR_START) {
            /* Russian roulette on the throughput keeps the estimator unbiased (Arvo & Kirk 1990).
             */
            float q = fminf(0.95f, vmaxc(beta));
            if (!(rng_f(rng) < q)) return;
            beta = vscale(beta, 1.0f / q);
        }
        p_prev = h.p;
        orig = offset(h.p, m.ng);
        d = wi;
    }
}

static v3 camera_dir(const eaw_tr_view *v, float px, float py, int w, int h)
{
    float sx = (2.0f * px / (float)w - 1.0f) * v->tan_y * v->aspect;
    float sy = (1.0f - 2.0f * py / (float)h) * v->tan_y;
    return vnorm(vadd(v->fwd, vadd(vscale(v->right, sx), vscale(v->up, sy))));
}

static void put3(eaw_tr_film *f, int plane, size_t i, const double *a, double inv_n, double old_w)
{
    for (int c = 0; c < 3; c++)
        f->plane[plane + c][i] = (float)(old_w * f->plane[plane + c][i] + a[c] * inv_n);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* All samples of one pixel, merged into the film. Returns rays cast. */
static uint64_t render_pixel(const eaw_tr_scene *s, const eaw_tr_view *v, uint64_t seed, int x,
                             int y, int s0, int spp, eaw_tr_film *f)
{
    enum { NACC = 37 };
    double acc[NACC] = {0};
    double mean = 0.0, m2 = 0.0;
    uint64_t rays = 0;
    int w = f->width, h = f->height;
    for (int k = 0; k < spp; k++) {
        eaw_tr_rng rng = rng_for(seed, (uint32_t)x, (uint32_t)y, (uint32_t)(s0 + k));
        float jx = rng_f(&rng), jy = rng_f(&rng);
        sample_out o;
        trace_path(s, v, camera_dir(v, (float)x + jx, (float)y + jy, w, h), &rng, &o);
        rays += (uint64_t)o.rays;
        const v3 *vs[12] = {&o.L,   &o.dd,   &o.di,   &o.gd,  &o.gi,   &o.emit,
                            &o.env, &o.dcol, &o.gcol, &o.nrm, &o.dn_n, &o.dn_a};
        for (int q = 0; q < 12; q++) {
            acc[3 * q] += vs[q]->x;
            acc[3 * q + 1] += vs[q]->y;
            acc[3 * q + 2] += vs[q]->z;
        }
        acc[36] += o.dn_d;
        double lum = vlum(o.L), dl = lum - mean;
        mean += dl / (k + 1);
        m2 += dl * (lum - mean);
    }
    size_t i = (size_t)y * (size_t)w + (size_t)x;
    int n0 = f->samples, n = n0 + spp;
    double inv_n = 1.0 / n, old_w = (double)n0 / n;
    for (int q = 0; q < 12; q++)
        put3(f, 3 * q, i, acc + 3 * q, inv_n, old_w);
    f->plane[EAW_TR_DN_DEPTH][i] = (float)(old_w * f->plane[EAW_TR_DN_DEPTH][i] + acc[36] * inv_n);
    /* Chan et al.'s pairwise merge of the running mean and squared deviations. */
    double d = mean - f->lum_mean[i];
    f->lum_m2[i] += m2 + d * d * (double)n0 * spp / n;
    f->lum_mean[i] += d * spp / n;
    if (n0 == 0) {
        /* Position and Depth come from the pixel-centre ray only, as in Blender. */
        v3 dc = camera_dir(v, (float)x + 0.5f, (float)y + 0.5f, w, h);
        hit hc;
        rays++;
        if (intersect(s, v->pos, dc, &hc)) {
            f->plane[EAW_TR_POSITION][i] = hc.p.x;
            f->plane[EAW_TR_POSITION + 1][i] = hc.p.y;
            f->plane[EAW_TR_POSITION + 2][i] = hc.p.z;
            f->plane[EAW_TR_DEPTH][i] = vdot(vsub(hc.p, v->pos), v->fwd);
        } else {
            f->plane[EAW_TR_DEPTH][i] = 1e10f;
        }
    }
    return rays;
}

eaw_result eaw_tr_render(const eaw_tr_scene *s, const eaw_tr_view *v, uint64_t seed, int spp,
                         eaw_tr_film *f, int progress, const char *label, eaw_tr_stats *st)
{
    if (spp <= 0) return EAW_ERR_ARG;
    int tx = (f->width + TILE - 1) / TILE, ty = (f->height + TILE - 1) / TILE, nt = tx * ty;
    int show = progress && isatty(2), done = 0;
    uint64_t rays = 0;
    double t0 = now(), last = t0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : rays)
    for (int t = 0; t < nt; t++) {
        int x0 = (t % tx) * TILE, y0 = (t / tx) * TILE;
        int x1 = x0 + TILE < f->width ? x0 + TILE : f->width;
        int y1 = y0 + TILE < f->height ? y0 + TILE : f->height;
        for (int y = y0; y < y1; y++)
            for (int x = x0; x < x1; x++)
                rays += render_pixel(s, v, seed, x, y, f->samples, spp, f);
        if (show) {
#pragma omp critical(eaw_tr_progress)
            {
                done++;
                double tn = now();
                if (tn - last > 0.25 || done == nt) {
                    last = tn;
                    fprintf(stderr, "\r%s %3d%%  %.1fs",
                            label ? label : "eawtrace:", 100 * done / nt, tn - t0);
                    fflush(stderr);
                }
            }
        }
    }
    if (show) fprintf(stderr, "\r\033[K");
    f->samples += spp;
    if (st) {
        st->rays += rays;
        st->seconds += now() - t0;
    }
    return EAW_OK;
}
