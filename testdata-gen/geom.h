/* geom.h: procedural shapes (quads, boxes, cylinders, spheres, arcades, cloth) for the scenes. */
#ifndef EAW_TR_GEOM_H
#define EAW_TR_GEOM_H

#include "scene.h"

/* Quad a-b-c-d (planar, in order); the front side is (b-a) x (c-a). */
eaw_result eaw_tr_quad(eaw_tr_scene *s, v3 a, v3 b, v3 c, v3 d, int mat);
/* Axis-aligned box; inward = 1 gives the inside faces the front side (rooms). */
eaw_result eaw_tr_box(eaw_tr_scene *s, v3 lo, v3 hi, int inward, int mat);
/* Box of size (sx, sy, sz), base centred at c, rotated by yaw_deg about the vertical (y) axis. */
eaw_result eaw_tr_box_rot(eaw_tr_scene *s, v3 c, v3 size, float yaw_deg, int mat);
/* Vertical cylinder with smooth normals and caps. */
eaw_result eaw_tr_cylinder(eaw_tr_scene *s, v3 base, float r, float h, int seg, int mat);
/* Cylinder between two arbitrary points (thin rods), no caps. */
eaw_result eaw_tr_rod(eaw_tr_scene *s, v3 a, v3 b, float r, int seg, int mat);
eaw_result eaw_tr_sphere(eaw_tr_scene *s, v3 c, float r, int seg, int mat);
/* A wall panel with a semicircular opening: the span between two columns. The panel lies in the
 * plane through c spanned by `along` (unit, horizontal) and y, is `thick` deep along `across`;
 * c is the centre of the arch's springing line; the panel is 2 half_w wide (>= 2 r) and reaches
 * height top_h above it. */
eaw_result eaw_tr_arch(eaw_tr_scene *s, v3 c, v3 along, v3 across, float r, float half_w,
                       float top_h, float thick, int seg, int mat);
/* A hanging cloth: top edge from `top` along `along` (width w), falling h, with folds of
 * amplitude amp along `across`; smooth normals. */
eaw_result eaw_tr_cloth(eaw_tr_scene *s, v3 top, v3 along, v3 across, float w, float h, float amp,
                        int folds, int mat);

#endif
