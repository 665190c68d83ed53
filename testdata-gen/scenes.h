/* scenes.h: the built-in procedural scenes and the --obj room, by name. */
#ifndef EAW_TR_SCENES_H
#define EAW_TR_SCENES_H

#include "scene.h"

/* A scene parameter from --scene-param NAME=VALUE (only the furnace reads them today). */
typedef struct eaw_tr_param {
    const char *name;
    float value;
} eaw_tr_param;

typedef struct eaw_tr_scene_info {
    const char *name;
    const char *summary;
} eaw_tr_scene_info;

/* The table of built-in scenes, terminated by a NULL name. */
extern const eaw_tr_scene_info eaw_tr_scene_list[];

/* Builds scene `name` (or the room around obj_path when obj_path is not NULL) into s, which must
 * be initialised. err receives a one-line reason on failure. */
eaw_result eaw_tr_build_scene(eaw_tr_scene *s, const char *name, const char *obj_path,
                              const eaw_tr_param *params, int nparams, char *err, size_t errlen);

/* Loads a Wavefront OBJ (v, vn, f with any vertex/uv/normal form, usemtl, mtllib Kd/Ke) into s,
 * scaled and moved so that it stands on y = 0, centred, with its largest extent `size`. */
eaw_result eaw_tr_load_obj(eaw_tr_scene *s, const char *path, float size, char *err, size_t errlen);

#endif
