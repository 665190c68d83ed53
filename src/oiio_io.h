/* oiio_io.h: reading and writing HDR, TIFF, PNG and JPEG through OpenImageIO, in C. */
#ifndef EAW_OIIO_IO_H
#define EAW_OIIO_IO_H

#include <stddef.h>

#include "imageio.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads the first subimage as float planes (caller frees planes[0..*nch-1], nch <= 4: channels
 * beyond the fourth are dropped). meta gets oiio:ColorSpace, chromaticities and the bits per
 * sample. EAW_ERR_LIMIT above max_bytes (0 = no limit), EAW_ERR_IO if the file cannot be opened,
 * EAW_ERR_FORMAT if OpenImageIO cannot decode it. */
eaw_result eaw_oiio_read(const char *path, size_t max_bytes, int *width, int *height, int *nch,
                         float *planes[4], eaw_image_meta *meta, char *err, size_t errlen);

/* Writes nch (1, 3 or 4) planes of w x h to path in format fmt, atomically. bits: 8, 16 or 32
 * (float); formats that cannot hold it take their closest (HDR is always RGBE, JPEG 8 bit).
 * Integer outputs are clamped to [0,1] and rounded. meta (may be NULL) is stored as
 * oiio:ColorSpace and chromaticities metadata. */
eaw_result eaw_oiio_write(const char *path, eaw_image_format fmt, int w, int h, int nch,
                          const float *const planes[], int bits, const eaw_image_meta *meta,
                          char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
