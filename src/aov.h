/* aov.h: which channels of an EXR are colour, normal, position, albedo, depth, variance. */
#ifndef EAW_AOV_H
#define EAW_AOV_H

#include <stdio.h>

#include "exrio.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum eaw_aov_kind {
    EAW_AOV_COLOR = 0,
    EAW_AOV_NORMAL,
    EAW_AOV_POSITION,
    EAW_AOV_ALBEDO,
    EAW_AOV_DEPTH,
    EAW_AOV_VARIANCE,
    EAW_AOV_ALPHA,
    EAW_AOV_COUNT
} eaw_aov_kind;

/* Where one AOV lives: a part and up to three channel indices in it. */
typedef struct eaw_aov_ref {
    int part;            /* -1 = absent */
    int nchan;           /* 3 for colour/normal/position/albedo, 1 for depth/variance/alpha */
    int chan[3];         /* channel indices within the part, -1 = unused */
    char pass[160];      /* what was matched, e.g. "ViewLayer.Combined" or "(R,G,B)" */
    int camera_space;    /* normals: 1 = camera space (Denoising Normal), 0 = world or unknown */
    int background_zero; /* depth: 1 when background is written as 0 (Denoising Depth) */
} eaw_aov_ref;

typedef struct eaw_aov_map {
    eaw_aov_ref aov[EAW_AOV_COUNT];
    char layer[128];  /* the view layer used, "" for single-layer files */
    char prefix[128]; /* what precedes Pass.Chan in the colour's part: the layer, or "" when
                         the part stands for the layer (its name) or the file has none */
    char left_out[EAW_AOV_COUNT][160]; /* found only as UINT channels, so absent: their names */
} eaw_aov_map;

/* Explicit choices from the command line; NULL = detect. A pass may be given as "Layer.Pass" or
 * as "Pass" within the chosen layer. */
typedef struct eaw_aov_overrides {
    const char *layer;
    const char *pass[EAW_AOV_COUNT];
} eaw_aov_overrides;

const char *eaw_aov_kind_name(eaw_aov_kind kind);

/* Detect every AOV of f. Colour is required: without it, or with several candidate view layers
 * and no --layer, the result is EAW_ERR_CHANNELS and err lists what was found and which option
 * says which one is meant. UINT colour is an error; an AOV found only as UINT channels is left
 * out (absent, named in map->left_out). */
eaw_result eaw_aov_detect(const eaw_exr *f, const eaw_aov_overrides *ov, eaw_aov_map *map,
                          char *err, size_t errlen);

/* For a separate AOV file (--normal-file ...): find `kind` in f, or fall back to the file's
 * colour channels (a POV-Ray or OIDN-style AOV image stores the vector as R,G,B). */
eaw_result eaw_aov_detect_one(const eaw_exr *f, eaw_aov_kind kind, const char *pass,
                              eaw_aov_ref *ref, char *err, size_t errlen);

/* The first of names[] (NULL-terminated: a pass's 3.x short and 4.x long names) found as R,G,B
 * in layer of f; 1 and ref filled when found, else 0. For Blender's light and colour passes. */
int eaw_aov_find_rgb(const eaw_exr *f, const char *layer, const char *const names[],
                     eaw_aov_ref *ref);

/* One warning per AOV left out of map because its channels are UINT (map->left_out). */
void eaw_aov_warn(FILE *out, const char *path, const eaw_aov_map *map);

/* --list: the parts, their passes and channel types, then the mapping. */
void eaw_aov_print(FILE *out, const eaw_exr *f, const eaw_aov_map *map);

/* The channel names of ref, for eaw_exr_load; returns how many were stored in names. */
int eaw_aov_channel_names(const eaw_exr *f, const eaw_aov_ref *ref, const char *names[3]);

#ifdef __cplusplus
}
#endif

#endif
