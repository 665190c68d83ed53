/* scenes.c: the built-in procedural scenes (box, atrium, shadows, sky, glossy, furnace, obj room).
 */
#include "scenes.h"

#include <stdio.h>
#include <string.h>

#include "geom.h"

const eaw_tr_scene_info eaw_tr_scene_list[] = {
    {"box", "Cornell box with a ceiling area light (after the seed paper's Box)"},
    {"atrium", "Sponza-like courtyard: two storeys of columns and arches, cloth, sun and sky"},
    {"shadows", "point lights and a small area light behind thin rods: hard shadow edges"},
    {"sky", "outdoor objects under a sky gradient and sun; the upper frame is background"},
    {"glossy", "mirror and rough GGX spheres on a glossy checker floor, area lights"},
    {"furnace", "closed diffuse cube, uniform albedo rho and emission le (params rho, le)"},
    {NULL, NULL}};

#define TRY(x)                                                                                     \
    do {                                                                                           \
        eaw_result r_ = (x);                                                                       \
        if (r_ != EAW_OK) return r_;                                                               \
    } while (0)

static eaw_tr_material diffuse(v3 c)
{
    return (eaw_tr_material){.bsdf = EAW_TR_DIFFUSE, .color = c};
}

static eaw_tr_material textured(v3 c, v3 c2, eaw_tr_tex t, float scale)
{
    return (eaw_tr_material){
        .bsdf = EAW_TR_DIFFUSE, .color = c, .color2 = c2, .tex = t, .tex_scale = scale};
}

static eaw_tr_material glossy(v3 c, float rough)
{
    return (eaw_tr_material){.bsdf = EAW_TR_GLOSSY, .color = c, .roughness = rough};
}

static eaw_tr_material emitter(v3 le)
{
    return (eaw_tr_material){.bsdf = EAW_TR_DIFFUSE, .emission = le};
}

/* Adds a material; on failure the scene's error is out of memory. */
#define MAT(var, m)                                                                                \
    int var = eaw_tr_add_material(s, (m));                                                         \
    if (var < 0) return EAW_ERR_NOMEM;

static eaw_result build_box(eaw_tr_scene *s)
{
    MAT(white, diffuse(v3_(0.73f, 0.73f, 0.73f)));
    MAT(red, diffuse(v3_(0.63f, 0.065f, 0.05f)));
    MAT(green, diffuse(v3_(0.14f, 0.45f, 0.091f)));
    MAT(light, emitter(v3_(17.0f, 12.0f, 4.0f)));
    MAT(tex, textured(v3_(0.75f, 0.73f, 0.7f), v3_(0.35f, 0.33f, 0.3f), EAW_TR_TEX_CHECKER, 4.0f));
    /* Room [-1,1] x [0,2] x [-1,1], open towards +z where the camera is. */
    TRY(eaw_tr_quad(s, v3_(-1, 0, 1), v3_(1, 0, 1), v3_(1, 0, -1), v3_(-1, 0, -1), tex));
    TRY(eaw_tr_quad(s, v3_(-1, 2, -1), v3_(1, 2, -1), v3_(1, 2, 1), v3_(-1, 2, 1), white));
    TRY(eaw_tr_quad(s, v3_(-1, 0, -1), v3_(1, 0, -1), v3_(1, 2, -1), v3_(-1, 2, -1), white));
    TRY(eaw_tr_quad(s, v3_(-1, 0, 1), v3_(-1, 0, -1), v3_(-1, 2, -1), v3_(-1, 2, 1), red));
    TRY(eaw_tr_quad(s, v3_(1, 0, -1), v3_(1, 0, 1), v3_(1, 2, 1), v3_(1, 2, -1), green));
    /* The light hangs just below the ceiling, facing down. */
    float l = 0.23f, y = 1.995f;
    TRY(eaw_tr_quad(s, v3_(-l, y, -l), v3_(l, y, -l), v3_(l, y, l), v3_(-l, y, l), light));
    TRY(eaw_tr_box_rot(s, v3_(0.33f, 0, 0.35f), v3_(0.6f, 0.6f, 0.6f), -17.0f, white));
    TRY(eaw_tr_box_rot(s, v3_(-0.35f, 0, -0.3f), v3_(0.6f, 1.2f, 0.6f), 18.0f, white));
    s->cam = (eaw_tr_camera){v3_(0, 1, 3.9f), v3_(0, 1, 0), v3_(0, 1, 0), 38.0f, 16.0f, 0.15f};
    s->background = v3s(0.0f);
    return EAW_OK;
}

static eaw_result build_atrium(eaw_tr_scene *s)
{
    MAT(stone,
        textured(v3_(0.62f, 0.57f, 0.48f), v3_(0.45f, 0.40f, 0.33f), EAW_TR_TEX_NOISE, 1.3f));
    MAT(floor,
        textured(v3_(0.60f, 0.55f, 0.46f), v3_(0.28f, 0.24f, 0.20f), EAW_TR_TEX_CHECKER, 1.0f));
    MAT(column, diffuse(v3_(0.66f, 0.62f, 0.55f)));
    MAT(red, diffuse(v3_(0.55f, 0.08f, 0.06f)));
    MAT(green, diffuse(v3_(0.10f, 0.40f, 0.12f)));
    MAT(blue, diffuse(v3_(0.08f, 0.14f, 0.50f)));
    MAT(bronze, glossy(v3_(0.80f, 0.55f, 0.30f), 0.35f));
    const float X = 10.0f, Z = 7.0f, ZC = 4.0f, H1 = 4.0f, H2 = 7.6f, slab = 0.25f;
    const float colr = 0.22f, span = 2.0f, archr = span * 0.5f - colr, spring = 2.6f;
    /* Floor, outer walls, end walls and the gallery roofs; the courtyard |z| < ZC is open. */
    TRY(eaw_tr_quad(s, v3_(-X, 0, Z), v3_(X, 0, Z), v3_(X, 0, -Z), v3_(-X, 0, -Z), floor));
    TRY(eaw_tr_quad(s, v3_(-X, 0, -Z), v3_(X, 0, -Z), v3_(X, H2, -Z), v3_(-X, H2, -Z), stone));
    TRY(eaw_tr_quad(s, v3_(X, 0, Z), v3_(-X, 0, Z), v3_(-X, H2, Z), v3_(X, H2, Z), stone));
    TRY(eaw_tr_quad(s, v3_(-X, 0, Z), v3_(-X, 0, -Z), v3_(-X, H2, -Z), v3_(-X, H2, Z), stone));
    TRY(eaw_tr_quad(s, v3_(X, 0, -Z), v3_(X, 0, Z), v3_(X, H2, Z), v3_(X, H2, -Z), stone));
    for (int side = -1; side <= 1; side += 2) {
        float zc = side * ZC, zo = side * Z;
        /* Gallery slab between the storeys and the roof over the upper gallery. */
        TRY(eaw_tr_box(s, v3_(-X, H1 - slab, fminf(zc, zo)), v3_(X, H1, fmaxf(zc, zo)), 0, stone));
        TRY(eaw_tr_box(s, v3_(-X, H2 - slab, fminf(zc, zo)), v3_(X, H2, fmaxf(zc, zo)), 0, stone));
        for (int storey = 0; storey < 2; storey++) {
            float y0 = storey ? H1 : 0.0f, y1 = storey ? H2 - slab : H1 - slab;
            float sp = storey ? spring * 0.8f : spring;
            for (int i = 0; i <= 9; i++) {
                float x = -X + 1.0f + span * i;
                TRY(eaw_tr_cylinder(s, v3_(x, y0, zc), colr, sp, 20, column));
                /* Capital: a square block on the column. */
                TRY(eaw_tr_box(s, v3_(x - colr * 1.4f, y0 + sp, zc - 0.25f),
                               v3_(x + colr * 1.4f, y0 + sp + 0.12f, zc + 0.25f), 0, stone));
                if (i < 9)
                    TRY(eaw_tr_arch(s, v3_(x + span * 0.5f, y0 + sp + 0.12f, zc - 0.25f),
                                    v3_(1, 0, 0), v3_(0, 0, 1), archr, span * 0.5f,
                                    y1 - y0 - sp - 0.12f, 0.5f, 24, stone));
            }
            /* Parapet on the upper gallery. */
            if (storey)
                TRY(eaw_tr_box(s, v3_(-X, H1, zc - 0.1f), v3_(X, H1 + 0.9f, zc + 0.1f), 0, stone));
        }
        /* Cloth hanging from the upper parapets into the courtyard. */
        int cm[3] = {red, green, blue};
        for (int k = 0; k < 4; k++) {
            float x = -7.0f + 4.0f * k;
            TRY(eaw_tr_cloth(s, v3_(x, H1 + 0.9f, zc - side * 0.15f), v3_(1, 0, 0),
                             v3_(0, 0, -side), 1.6f, 3.2f, 0.07f, 3, cm[(k + (side > 0)) % 3]));
        }
    }
    /* A fountain-like centrepiece to catch the sun. */
    TRY(eaw_tr_cylinder(s, v3_(2.0f, 0, 0), 1.1f, 0.5f, 32, stone));
    TRY(eaw_tr_sphere(s, v3_(2.0f, 0.95f, 0), 0.45f, 32, bronze));
    s->has_sun = 1;
    s->sun_dir = vnorm(v3_(0.35f, 1.0f, 0.28f));
    s->sun_irradiance = v3_(9.0f, 8.1f, 6.8f);
    s->has_sky = 1;
    s->sky_zenith = v3_(0.35f, 0.55f, 1.0f);
    s->sky_horizon = v3_(0.9f, 0.95f, 1.05f);
    s->sky_ground = v3_(0.3f, 0.27f, 0.22f);
    s->cam = (eaw_tr_camera){
        v3_(-9.0f, 1.7f, 1.2f), v3_(4.0f, 3.0f, -0.4f), v3_(0, 1, 0), 55.0f, 10.0f, 0.2f};
    return EAW_OK;
}

static eaw_result build_shadows(eaw_tr_scene *s)
{
    MAT(floor, textured(v3_(0.7f, 0.7f, 0.7f), v3_(0.5f, 0.5f, 0.52f), EAW_TR_TEX_NOISE, 3.0f));
    MAT(wall, diffuse(v3_(0.7f, 0.68f, 0.65f)));
    MAT(rod, diffuse(v3_(0.5f, 0.45f, 0.4f)));
    MAT(light, emitter(v3_(40.0f, 40.0f, 40.0f)));
    TRY(eaw_tr_quad(s, v3_(-4, 0, 3), v3_(4, 0, 3), v3_(4, 0, -2), v3_(-4, 0, -2), floor));
    TRY(eaw_tr_quad(s, v3_(-4, 0, -2), v3_(4, 0, -2), v3_(4, 4, -2), v3_(-4, 4, -2), wall));
    /* A fence of thin rods and a lattice above it: fine geometry casting sharp shadows. */
    for (int i = 0; i < 13; i++) {
        float x = -1.5f + 0.25f * i;
        TRY(eaw_tr_rod(s, v3_(x, 0, 0), v3_(x, 1.2f, 0), 0.025f, 8, rod));
    }
    TRY(eaw_tr_rod(s, v3_(-1.6f, 1.2f, 0), v3_(1.6f, 1.2f, 0), 0.03f, 8, rod));
    for (int i = 0; i < 9; i++) {
        float z = -1.0f + 0.25f * i;
        TRY(eaw_tr_rod(s, v3_(-1.2f, 2.0f, z), v3_(1.2f, 2.0f, z + 0.3f), 0.02f, 8, rod));
    }
    TRY(eaw_tr_sphere(s, v3_(1.9f, 0.4f, 0.6f), 0.4f, 32, wall));
    /* A small area light (slightly soft edges) and two point lights (hard edges): the main one
     * behind the fence throws its shadow across the floor towards the camera. */
    float l = 0.08f;
    TRY(eaw_tr_quad(s, v3_(-2.0f - l, 3.0f, -l), v3_(-2.0f + l, 3.0f, -l), v3_(-2.0f + l, 3.0f, l),
                    v3_(-2.0f - l, 3.0f, l), light));
    TRY(eaw_tr_add_point_light(s, v3_(0.3f, 2.4f, -0.9f), v3_(8.0f, 6.4f, 4.8f)));
    TRY(eaw_tr_add_point_light(s, v3_(3.2f, 0.9f, 1.8f), v3_(1.5f, 2.5f, 4.0f)));
    s->cam =
        (eaw_tr_camera){v3_(0.3f, 1.5f, 4.2f), v3_(0, 0.6f, 0), v3_(0, 1, 0), 45.0f, 20.0f, 0.15f};
    return EAW_OK;
}

static eaw_result build_sky(eaw_tr_scene *s)
{
    MAT(grass,
        textured(v3_(0.20f, 0.32f, 0.10f), v3_(0.35f, 0.40f, 0.15f), EAW_TR_TEX_NOISE, 0.8f));
    MAT(white, diffuse(v3_(0.8f, 0.8f, 0.78f)));
    MAT(brick,
        textured(v3_(0.6f, 0.25f, 0.15f), v3_(0.75f, 0.7f, 0.65f), EAW_TR_TEX_CHECKER, 3.0f));
    MAT(gold, glossy(v3_(1.0f, 0.78f, 0.34f), 0.25f));
    TRY(eaw_tr_quad(s, v3_(-60, 0, 60), v3_(60, 0, 60), v3_(60, 0, -60), v3_(-60, 0, -60), grass));
    TRY(eaw_tr_box_rot(s, v3_(-1.4f, 0, -1.0f), v3_(1.2f, 1.8f, 1.2f), 30.0f, brick));
    TRY(eaw_tr_box_rot(s, v3_(1.6f, 0, -2.0f), v3_(0.8f, 3.2f, 0.8f), -10.0f, white));
    TRY(eaw_tr_sphere(s, v3_(0.3f, 0.6f, 0.4f), 0.6f, 48, gold));
    TRY(eaw_tr_cylinder(s, v3_(3.2f, 0, 0.5f), 0.3f, 1.0f, 24, white));
    s->has_sun = 1;
    s->sun_dir = vnorm(v3_(-0.5f, 0.6f, 0.45f));
    s->sun_irradiance = v3_(6.0f, 5.6f, 4.8f);
    s->has_sky = 1;
    s->sky_zenith = v3_(0.25f, 0.45f, 0.95f);
    s->sky_horizon = v3_(0.85f, 0.9f, 1.0f);
    s->sky_ground = v3_(0.2f, 0.2f, 0.18f);
    s->cam = (eaw_tr_camera){v3_(0, 1.4f, 6.0f), v3_(0, 1.6f, 0), v3_(0, 1, 0), 45.0f, 30.0f, 0.2f};
    return EAW_OK;
}

static eaw_result build_glossy(eaw_tr_scene *s)
{
    MAT(floor, ((eaw_tr_material){.bsdf = EAW_TR_GLOSSY,
                                  .color = v3_(0.9f, 0.9f, 0.9f),
                                  .color2 = v3_(0.3f, 0.3f, 0.35f),
                                  .tex = EAW_TR_TEX_CHECKER,
                                  .tex_scale = 2.0f,
                                  .roughness = 0.3f}));
    MAT(wall, textured(v3_(0.65f, 0.6f, 0.55f), v3_(0.4f, 0.45f, 0.5f), EAW_TR_TEX_NOISE, 2.0f));
    MAT(mirror, ((eaw_tr_material){.bsdf = EAW_TR_MIRROR, .color = v3_(0.95f, 0.95f, 0.95f)}));
    MAT(g1, glossy(v3_(0.95f, 0.64f, 0.54f), 0.08f));
    MAT(g2, glossy(v3_(0.9f, 0.9f, 0.9f), 0.25f));
    MAT(g3, glossy(v3_(0.56f, 0.57f, 0.58f), 0.5f));
    MAT(dif, diffuse(v3_(0.2f, 0.35f, 0.7f)));
    MAT(light, emitter(v3_(5.0f, 5.0f, 5.0f)));
    TRY(eaw_tr_box(s, v3_(-4, 0, -3), v3_(4, 3, 4), 1, wall));
    TRY(eaw_tr_quad(s, v3_(-4, 0.001f, 4), v3_(4, 0.001f, 4), v3_(4, 0.001f, -3),
                    v3_(-4, 0.001f, -3), floor));
    TRY(eaw_tr_sphere(s, v3_(-1.8f, 0.6f, -0.5f), 0.6f, 48, mirror));
    TRY(eaw_tr_sphere(s, v3_(-0.3f, 0.5f, 0.3f), 0.5f, 48, g1));
    TRY(eaw_tr_sphere(s, v3_(1.0f, 0.5f, -0.2f), 0.5f, 48, g2));
    TRY(eaw_tr_sphere(s, v3_(2.2f, 0.5f, 0.5f), 0.5f, 48, g3));
    TRY(eaw_tr_box_rot(s, v3_(0.5f, 0, -1.8f), v3_(0.8f, 1.4f, 0.8f), 25.0f, dif));
    /* A flat mirror on the back wall. */
    TRY(eaw_tr_quad(s, v3_(-3.0f, 0.6f, -2.99f), v3_(-1.0f, 0.6f, -2.99f), v3_(-1.0f, 2.2f, -2.99f),
                    v3_(-3.0f, 2.2f, -2.99f), mirror));
    for (int k = -1; k <= 1; k += 2) {
        float x = 1.8f * k, l = 0.8f, y = 2.99f;
        TRY(eaw_tr_quad(s, v3_(x - l, y, -l), v3_(x + l, y, -l), v3_(x + l, y, l), v3_(x - l, y, l),
                        light));
    }
    s->cam = (eaw_tr_camera){
        v3_(0.2f, 1.5f, 3.8f), v3_(0, 0.6f, -0.4f), v3_(0, 1, 0), 50.0f, 20.0f, 0.15f};
    return EAW_OK;
}

static float param(const eaw_tr_param *p, int n, const char *name, float def)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(p[i].name, name)) return p[i].value;
    return def;
}

static eaw_result build_furnace(eaw_tr_scene *s, float rho, float le)
{
    MAT(m, ((eaw_tr_material){.bsdf = EAW_TR_DIFFUSE,
                              .color = v3s(rho),
                              .emission = v3s(le),
                              .two_sided_emission = 1}));
    TRY(eaw_tr_box(s, v3_(-1, 0, -1), v3_(1, 2, 1), 1, m));
    s->cam = (eaw_tr_camera){v3_(0, 1, 0.8f), v3_(0, 1, -1), v3_(0, 1, 0), 70.0f, 40.0f, 0.0f};
    /* Every bounce carries rho^k of the answer: do not cut paths short (Russian roulette alone
     * ends them, unbiased). */
    s->max_depth = 10000;
    return EAW_OK;
}

static eaw_result build_obj_room(eaw_tr_scene *s, const char *path, char *err, size_t errlen)
{
    eaw_result r = eaw_tr_load_obj(s, path, 1.6f, err, errlen);
    if (r != EAW_OK) return r;
    MAT(white, diffuse(v3_(0.75f, 0.75f, 0.75f)));
    MAT(light, emitter(v3_(10.0f, 9.5f, 9.0f)));
    TRY(eaw_tr_box(s, v3_(-3, 0, -3), v3_(3, 3, 3), 1, white));
    float l = 0.5f, y = 2.99f;
    TRY(eaw_tr_quad(s, v3_(-l, y, -l), v3_(l, y, -l), v3_(l, y, l), v3_(-l, y, l), light));
    s->cam = (eaw_tr_camera){v3_(0, 1.4f, 2.9f), v3_(0, 0.7f, 0), v3_(0, 1, 0), 50.0f, 40.0f, 0.1f};
    return EAW_OK;
}

eaw_result eaw_tr_build_scene(eaw_tr_scene *s, const char *name, const char *obj_path,
                              const eaw_tr_param *params, int nparams, char *err, size_t errlen)
{
    eaw_result r;
    if (obj_path) return build_obj_room(s, obj_path, err, errlen);
    if (!strcmp(name, "box"))
        r = build_box(s);
    else if (!strcmp(name, "atrium"))
        r = build_atrium(s);
    else if (!strcmp(name, "shadows"))
        r = build_shadows(s);
    else if (!strcmp(name, "sky"))
        r = build_sky(s);
    else if (!strcmp(name, "glossy"))
        r = build_glossy(s);
    else if (!strcmp(name, "furnace")) {
        float rho = param(params, nparams, "rho", 0.5f), le = param(params, nparams, "le", 1.0f);
        if (!(rho >= 0.0f && rho < 1.0f) || !(le >= 0.0f)) {
            snprintf(err, errlen, "furnace needs 0 <= rho < 1 and le >= 0");
            return EAW_ERR_ARG;
        }
        r = build_furnace(s, rho, le);
    } else {
        snprintf(err, errlen, "unknown scene '%s' (see --list-scenes)", name);
        return EAW_ERR_ARG;
    }
    if (r != EAW_OK) snprintf(err, errlen, "out of memory building scene '%s'", name);
    return r;
}
