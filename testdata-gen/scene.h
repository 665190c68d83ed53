/* scene.h: the tracer's scene: one triangle mesh with materials, lights, sky and camera. */
#ifndef EAW_TR_SCENE_H
#define EAW_TR_SCENE_H

#include <embree3/rtcore.h>
#include <stdint.h>

#include "eaw.h"
#include "tmath.h"

typedef enum eaw_tr_bsdf {
    EAW_TR_DIFFUSE = 0, /* Lambertian */
    EAW_TR_GLOSSY = 1,  /* GGX microfacet reflection, Schlick Fresnel tinted by color */
    EAW_TR_MIRROR = 2   /* perfect specular reflection (a delta lobe) */
} eaw_tr_bsdf;

typedef enum eaw_tr_tex {
    EAW_TR_TEX_NONE = 0,
    EAW_TR_TEX_CHECKER = 1,
    EAW_TR_TEX_NOISE = 2
} eaw_tr_tex;

typedef struct eaw_tr_material {
    eaw_tr_bsdf bsdf;
    v3 color;        /* albedo (diffuse) or F0 tint (glossy, mirror) */
    v3 color2;       /* second texture colour */
    eaw_tr_tex tex;  /* procedural texture blending color and color2 */
    float tex_scale; /* texture features per world unit */
    float roughness; /* GGX alpha = roughness^2 */
    v3 emission;     /* emitted radiance, on the front side only (both if two_sided) */
    int two_sided_emission;
} eaw_tr_material;

typedef struct eaw_tr_point_light {
    v3 pos;
    v3 intensity; /* radiant intensity, W/sr per channel */
} eaw_tr_point_light;

typedef struct eaw_tr_camera {
    v3 pos, target, up;
    float fov_y;     /* vertical field of view, degrees */
    float orbit_deg; /* --frames: total orbit angle about the target's vertical axis */
    float dolly;     /* --frames: fraction of the distance to the target covered on the path */
} eaw_tr_camera;

typedef struct eaw_tr_scene {
    /* geometry, one mesh: per-vertex position and shading normal, per-triangle material */
    float *pos, *nrm; /* 3 floats per vertex (+1 float of padding Embree reads past the end) */
    uint32_t *idx;    /* 3 per triangle */
    int *tmat;
    int nv, nt, capv, capt;
    eaw_tr_material *mats;
    int nmats, capmats;
    /* lights */
    eaw_tr_point_light *points;
    int npoints, cappoints;
    int has_sun;
    v3 sun_dir;        /* unit, towards the sun */
    v3 sun_irradiance; /* on a surface facing the sun, W/m^2 per channel (a delta light) */
    int has_sky;
    v3 sky_zenith, sky_horizon, sky_ground;
    v3 background; /* constant background when there is no sky (often 0) */
    /* emissive triangles, sampled by emitted power */
    int *emit_tri;
    float *emit_cdf; /* cumulative, normalised to 1 */
    float emit_total;
    int nemit;
    eaw_tr_camera cam;
    int max_depth;
    /* Embree */
    RTCDevice device;
    RTCScene rtc;
} eaw_tr_scene;

void eaw_tr_scene_init(eaw_tr_scene *s);
void eaw_tr_scene_free(eaw_tr_scene *s);
/* Returns the material index, or -1 when out of memory. */
int eaw_tr_add_material(eaw_tr_scene *s, eaw_tr_material m);
eaw_result eaw_tr_add_point_light(eaw_tr_scene *s, v3 pos, v3 intensity);
/* A triangle with per-vertex normals (NULL = the face normal). */
eaw_result eaw_tr_add_tri(eaw_tr_scene *s, v3 a, v3 b, v3 c, const v3 *na, const v3 *nb,
                          const v3 *nc, int mat);
/* Builds the Embree BVH and the emitter table. err gets a reason on failure. */
eaw_result eaw_tr_scene_commit(eaw_tr_scene *s, char *err, size_t errlen);

/* Shading helpers used by the integrator. */
v3 eaw_tr_albedo(const eaw_tr_material *m, v3 p);
v3 eaw_tr_sky(const eaw_tr_scene *s, v3 dir);

#endif
