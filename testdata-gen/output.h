/* output.h: writing a film as a Blender 3.x multilayer EXR, and the camera matrices. */
#ifndef EAW_TR_OUTPUT_H
#define EAW_TR_OUTPUT_H

#include "exrio.h"
#include "render.h"

/* worldToCamera and worldToNDC in OpenEXR's convention (Imath row vectors, p' = p M, stored row
 * by row; camera x right, y up, z forward; NDC (0,0) top left, (1,1) bottom right after the
 * division by w). */
void eaw_tr_matrices(const eaw_tr_view *v, float world_to_camera[16], float world_to_ndc[16]);

/* Per-pixel variance of the mean of Combined's luminance: sample variance / spp (0 at 1 spp). */
float eaw_tr_variance_of_mean(const eaw_tr_film *f, size_t i);

/* Writes the film with Blender's channel names (ViewLayer.Combined.R, ...), the light passes
 * divided by their colour passes, Variance.V and the camera matrices, plus `extra` attributes. */
eaw_result eaw_tr_write(const char *path, const eaw_tr_film *f, const eaw_tr_view *v,
                        const eaw_attr *extra, int nextra, char *err, size_t errlen);

#endif
