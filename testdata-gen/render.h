/* render.h: the path tracer's film (per-pixel means of every pass) and the tile renderer. */
#ifndef EAW_TR_RENDER_H
#define EAW_TR_RENDER_H

#include <stdint.h>

#include "scene.h"

/* Planes of the film, each a per-pixel mean over the samples rendered so far. The light passes
 * hold contributions (colour included); the Blender-style division by DiffCol/GlossCol happens
 * when the file is written. */
enum {
    EAW_TR_COMBINED = 0, /* 3 planes each from here on */
    EAW_TR_DIFF_DIR = 3,
    EAW_TR_DIFF_IND = 6,
    EAW_TR_GLOSS_DIR = 9,
    EAW_TR_GLOSS_IND = 12,
    EAW_TR_EMIT = 15,
    EAW_TR_ENV = 18,
    EAW_TR_DIFF_COL = 21,
    EAW_TR_GLOSS_COL = 24,
    EAW_TR_NORMAL = 27,
    EAW_TR_DN_NORMAL = 30,
    EAW_TR_DN_ALBEDO = 33,
    EAW_TR_DN_DEPTH = 36, /* 1 plane */
    EAW_TR_POSITION = 37, /* 3 planes, pixel-centre ray */
    EAW_TR_DEPTH = 40,    /* 1 plane, pixel-centre ray */
    EAW_TR_NPLANES = 41
};

typedef struct eaw_tr_view {
    v3 pos, right, up, fwd; /* camera frame, unit vectors */
    float tan_y, aspect;    /* tan(fov_y / 2), width / height */
} eaw_tr_view;

typedef struct eaw_tr_film {
    int width, height;
    int samples; /* samples per pixel accumulated so far */
    float *plane[EAW_TR_NPLANES];
    double *lum_mean, *lum_m2; /* Welford statistics of Combined luminance over the samples */
} eaw_tr_film;

typedef struct eaw_tr_stats {
    uint64_t rays; /* closest-hit plus shadow rays */
    double seconds;
} eaw_tr_stats;

eaw_result eaw_tr_film_init(eaw_tr_film *f, int width, int height);
void eaw_tr_film_free(eaw_tr_film *f);

/* Camera frame for frame index `frame` of `nframes` along the scene camera's path. */
eaw_tr_view eaw_tr_view_for(const eaw_tr_camera *c, int width, int height, int frame, int nframes);

/* Renders samples [f->samples, f->samples + spp) of every pixel and merges them into f. The
 * result depends only on (scene, view, seed, sample indices): not on threads or tile order.
 * progress: print a progress line to stderr (when it is a terminal), label prefixes it. */
eaw_result eaw_tr_render(const eaw_tr_scene *s, const eaw_tr_view *v, uint64_t seed, int spp,
                         eaw_tr_film *f, int progress, const char *label, eaw_tr_stats *st);

#endif
