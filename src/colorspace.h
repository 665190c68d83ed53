/* colorspace.h: --colorspace: an input's colour space to scene-linear and back (OpenColorIO). */
#ifndef EAW_COLORSPACE_H
#define EAW_COLORSPACE_H

#include <stddef.h>

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eaw_colorspace eaw_colorspace;

/* name is a colour space (or alias, or role) of the config: the path config, else $OCIO; the
 * working space is the config's scene_linear role. Without any config only the built-in names
 * exist: "sRGB" (IEC 61966-2-1 encoding of Rec.709 primaries) and "linear" (no change). On
 * failure err says what is wrong and which names exist; EAW_ERR_ARG for an unknown name,
 * EAW_ERR_FORMAT for a config that does not load. */
eaw_result eaw_colorspace_open(const char *config, const char *name, eaw_colorspace **out,
                               char *err, size_t errlen);

/* e.g. "sRGB -> scene_linear (OCIO /path/config.ocio)". */
const char *eaw_colorspace_describe(const eaw_colorspace *cs);

/* In place, n pixels of three planes: to_linear from the named space to scene-linear,
 * from_linear back. Non-finite samples stay as they are. */
eaw_result eaw_colorspace_to_linear(const eaw_colorspace *cs, float *const rgb[3], size_t n,
                                    char *err, size_t errlen);
eaw_result eaw_colorspace_from_linear(const eaw_colorspace *cs, float *const rgb[3], size_t n,
                                      char *err, size_t errlen);

void eaw_colorspace_close(eaw_colorspace *cs);

#ifdef __cplusplus
}
#endif

#endif
