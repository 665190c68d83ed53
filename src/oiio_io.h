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

/* Writes nch (1, 3 or 4) planes of w x h to path in format fmt, atomically (as
 * eaw_oiio_write_pixels). bits: 8, 16 or 32
 * (float); formats that cannot hold it take their closest (HDR is always RGBE, JPEG 8 bit).
 * Integer outputs are clamped to [0,1] and rounded. meta (may be NULL) is stored as
 * oiio:ColorSpace and chromaticities metadata. */
eaw_result eaw_oiio_write(const char *path, eaw_image_format fmt, int w, int h, int nch,
                          const float *const planes[], int bits, const eaw_image_meta *meta,
                          char *err, size_t errlen);

#ifdef __cplusplus
}

#include <OpenImageIO/imageio.h>
#include <string>

/* For the module's C++ (preview.cpp too): writes pixels (interleaved, of type, spec's size and
 * channels) to path in format ("png", "jpeg", ...) through a temporary beside it that is
 * fsync'd and renamed into place: a full disk, a crash or a power cut never leaves a partial
 * file. PNG, JPEG and HDR plugins write every byte through a checked write(2) of ours (an
 * IOProxy); the others (TIFF) write the temporary themselves and it is read back in full before
 * the rename. On
 * failure nothing is left and why says what went wrong: EAW_ERR_ARG for a path too long for its
 * temporary's name, EAW_ERR_IO for the rest. */
eaw_result eaw_oiio_write_pixels(const char *path, const char *format, const OIIO::ImageSpec &spec,
                                 OIIO::TypeDesc type, const void *pixels, std::string &why);
#endif

#endif
