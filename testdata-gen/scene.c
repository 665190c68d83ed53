/* scene.c: scene storage, the Embree build, the emitter table, textures and the sky model. */
#include "scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void eaw_tr_scene_init(eaw_tr_scene *s)
{
    memset(s, 0, sizeof *s);
    s->max_depth = 12;
    s->cam = (eaw_tr_camera){v3_(0, 1, 4), v3_(0, 1, 0), v3_(0, 1, 0), 40.0f, 20.0f, 0.0f};
}

void eaw_tr_scene_free(eaw_tr_scene *s)
{
    if (s->rtc) rtcReleaseScene(s->rtc);
    if (s->device) rtcReleaseDevice(s->device);
    free(s->pos);
    free(s->nrm);
    free(s->idx);
    free(s->tmat);
    free(s->mats);
    free(s->points);
    free(s->emit_tri);
    free(s->emit_cdf);
    memset(s, 0, sizeof *s);
}

/* Grows *p to hold at least n elements of size sz (+pad spare elements). */
static int grow(void **p, int *cap, int n, size_t sz, int pad)
{
    if (n <= *cap) return 1;
    int nc = *cap ? *cap : 64;
    while (nc < n)
        nc *= 2;
    void *q = realloc(*p, (size_t)(nc + pad) * sz);
    if (!q) return 0;
    *p = q;
    *cap = nc;
    return 1;
}

int eaw_tr_add_material(eaw_tr_scene *s, eaw_tr_material m)
{
    if (!grow((void **)&s->mats, &s->capmats, s->nmats + 1, sizeof m, 0)) return -1;
    if (m.tex_scale <= 0.0f) m.tex_scale = 1.0f;
    s->mats[s->nmats] = m;
    return s->nmats++;
}

eaw_result eaw_tr_add_point_light(eaw_tr_scene *s, v3 pos, v3 intensity)
{
    if (!grow((void **)&s->points, &s->cappoints, s->npoints + 1, sizeof *s->points, 0))
        return EAW_ERR_NOMEM;
    s->points[s->npoints++] = (eaw_tr_point_light){pos, intensity};
    return EAW_OK;
}

eaw_result eaw_tr_add_tri(eaw_tr_scene *s, v3 a, v3 b, v3 c, const v3 *na, const v3 *nb,
                          const v3 *nc, int mat)
{
    v3 fn = vnorm(vcross(vsub(b, a), vsub(c, a)));
    if (vzero(fn)) return EAW_OK; /* degenerate: nothing to hit */
    int cv = s->capv, ct = s->capt;
    /* Embree reads 16 bytes from the last vertex: keep one spare vertex allocated. */
    if (!grow((void **)&s->pos, &cv, s->nv + 3, 3 * sizeof(float), 1)) return EAW_ERR_NOMEM;
    cv = s->capv;
    if (!grow((void **)&s->nrm, &cv, s->nv + 3, 3 * sizeof(float), 1)) return EAW_ERR_NOMEM;
    s->capv = cv;
    if (!grow((void **)&s->idx, &ct, s->nt + 1, 3 * sizeof(uint32_t), 0)) return EAW_ERR_NOMEM;
    ct = s->capt;
    if (!grow((void **)&s->tmat, &ct, s->nt + 1, sizeof(int), 0)) return EAW_ERR_NOMEM;
    s->capt = ct;
    const v3 *P[3] = {&a, &b, &c}, *N[3] = {na, nb, nc};
    for (int k = 0; k < 3; k++) {
        v3 n = N[k] ? vnorm(*N[k]) : fn;
        float *pp = s->pos + 3 * (s->nv + k), *pn = s->nrm + 3 * (s->nv + k);
        pp[0] = P[k]->x, pp[1] = P[k]->y, pp[2] = P[k]->z;
        pn[0] = n.x, pn[1] = n.y, pn[2] = n.z;
    }
    uint32_t *t = s->idx + 3 * s->nt;
    t[0] = (uint32_t)s->nv, t[1] = (uint32_t)s->nv + 1, t[2] = (uint32_t)s->nv + 2;
    s->tmat[s->nt] = mat;
    s->nv += 3;
    s->nt++;
    return EAW_OK;
}

static v3 vtx(const eaw_tr_scene *s, uint32_t i)
{
    return v3_(s->pos[3 * i], s->pos[3 * i + 1], s->pos[3 * i + 2]);
}

static eaw_result build_emitters(eaw_tr_scene *s)
{
    int n = 0;
    for (int t = 0; t < s->nt; t++)
        n += vmaxc(s->mats[s->tmat[t]].emission) > 0.0f;
    s->nemit = n;
    s->emit_total = 0.0f;
    if (!n) return EAW_OK;
    s->emit_tri = malloc((size_t)n * sizeof(int));
    s->emit_cdf = malloc((size_t)n * sizeof(float));
    if (!s->emit_tri || !s->emit_cdf) return EAW_ERR_NOMEM;
    double acc = 0.0;
    int k = 0;
    for (int t = 0; t < s->nt; t++) {
        const eaw_tr_material *m = &s->mats[s->tmat[t]];
        if (vmaxc(m->emission) <= 0.0f) continue;
        const uint32_t *ix = s->idx + 3 * t;
        v3 a = vtx(s, ix[0]), b = vtx(s, ix[1]), c = vtx(s, ix[2]);
        float area = 0.5f * vlen(vcross(vsub(b, a), vsub(c, a)));
        /* Select by emitted power so bright small lights get their share of shadow rays. */
        acc += (double)area * (double)fmaxf(vlum(m->emission), 1e-6f);
        s->emit_tri[k] = t;
        s->emit_cdf[k] = (float)acc;
        k++;
    }
    s->emit_total = (float)acc;
    for (k = 0; k < n; k++)
        s->emit_cdf[k] = (float)(s->emit_cdf[k] / acc);
    s->emit_cdf[n - 1] = 1.0f;
    return EAW_OK;
}

eaw_result eaw_tr_scene_commit(eaw_tr_scene *s, char *err, size_t errlen)
{
    if (s->nt == 0) {
        snprintf(err, errlen, "scene has no triangles");
        return EAW_ERR_ARG;
    }
    for (int t = 0; t < s->nt; t++)
        if (s->tmat[t] < 0 || s->tmat[t] >= s->nmats) {
            snprintf(err, errlen, "triangle %d has no material", t);
            return EAW_ERR_ARG;
        }
    eaw_result r = build_emitters(s);
    if (r != EAW_OK) {
        snprintf(err, errlen, "out of memory building the light table");
        return r;
    }
    /* One build thread: the BVH, and so every tie between equal hit distances, is then the same
     * whatever the machine; the build of our scenes takes milliseconds anyway. */
    s->device = rtcNewDevice("threads=1");
    if (!s->device) {
        snprintf(err, errlen, "embree: cannot create a device (error %d)",
                 (int)rtcGetDeviceError(NULL));
        return EAW_ERR_UNSUPPORTED;
    }
    s->rtc = rtcNewScene(s->device);
    rtcSetSceneFlags(s->rtc, RTC_SCENE_FLAG_NONE);
    rtcSetSceneBuildQuality(s->rtc, RTC_BUILD_QUALITY_MEDIUM);
    RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, s->pos, 0,
                               3 * sizeof(float), (size_t)s->nv);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, s->idx, 0,
                               3 * sizeof(uint32_t), (size_t)s->nt);
    rtcCommitGeometry(g);
    rtcAttachGeometry(s->rtc, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(s->rtc);
    enum RTCError e = rtcGetDeviceError(s->device);
    if (e != RTC_ERROR_NONE) {
        snprintf(err, errlen, "embree: scene build failed (error %d)", (int)e);
        return EAW_ERR_UNSUPPORTED;
    }
    return EAW_OK;
}

/* Integer lattice hash to [0, 1) for value noise. */
static float lattice(int x, int y, int z)
{
    uint32_t h = (uint32_t)x * 73856093u ^ (uint32_t)y * 19349663u ^ (uint32_t)z * 83492791u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return (float)(h & 0xffffffu) * 0x1p-24f;
}

static float smooth(float t)
{
    return t * t * (3.0f - 2.0f * t);
}

static float value_noise(v3 p)
{
    float fx = floorf(p.x), fy = floorf(p.y), fz = floorf(p.z);
    int ix = (int)fx, iy = (int)fy, iz = (int)fz;
    float tx = smooth(p.x - fx), ty = smooth(p.y - fy), tz = smooth(p.z - fz);
    float c[2][2];
    for (int dz = 0; dz < 2; dz++)
        for (int dy = 0; dy < 2; dy++) {
            float a = lattice(ix, iy + dy, iz + dz), b = lattice(ix + 1, iy + dy, iz + dz);
            c[dz][dy] = a + (b - a) * tx;
        }
    float c0 = c[0][0] + (c[0][1] - c[0][0]) * ty, c1 = c[1][0] + (c[1][1] - c[1][0]) * ty;
    return c0 + (c1 - c0) * tz;
}

v3 eaw_tr_albedo(const eaw_tr_material *m, v3 p)
{
    if (m->tex == EAW_TR_TEX_NONE) return m->color;
    v3 q = vscale(p, m->tex_scale);
    float t;
    if (m->tex == EAW_TR_TEX_CHECKER) {
        /* The quarter-cell offset keeps axis-aligned surfaces at whole coordinates (the floor
         * at y = 0) away from a cell boundary, where rounding noise would flip the parity. */
        long k = (long)floorf(q.x + 0.25f) + (long)floorf(q.y + 0.25f) + (long)floorf(q.z + 0.25f);
        t = (float)(k & 1);
    } else {
        /* Four octaves of value noise: detail at every scale the camera sees. */
        float amp = 0.5f, sum = 0.0f;
        for (int o = 0; o < 4; o++) {
            sum += amp * value_noise(q);
            q = vscale(q, 2.03f);
            amp *= 0.5f;
        }
        t = fminf(fmaxf((sum - 0.4667f) * 2.5f + 0.5f, 0.0f), 1.0f);
    }
    return vlerp(m->color, m->color2, t);
}

v3 eaw_tr_sky(const eaw_tr_scene *s, v3 d)
{
    if (!s->has_sky) return s->background;
    if (d.y >= 0.0f) return vlerp(s->sky_horizon, s->sky_zenith, sqrtf(d.y));
    return vlerp(s->sky_horizon, s->sky_ground, fminf(1.0f, -d.y * 4.0f));
}
