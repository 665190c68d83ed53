/* pfm.h: Portable Float Map (PFM) reading and writing, the format of Open Image Denoise's tools. */
#ifndef EAW_PFM_H
#define EAW_PFM_H

#include <stddef.h>

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads a PFM: "PF" (RGB) or "Pf" (grey), width, height, a scale whose sign gives the byte
 * order (negative = little-endian), then float rows from the bottom of the image to the top.
 * planes[0..nch-1] get width*height floats each, planar and top row first (as EXR data
 * windows are); the caller frees them. A file needing more than max_bytes of floats is refused
 * (EAW_ERR_LIMIT; 0 = no limit). EAW_ERR_IO if it cannot be read, EAW_ERR_FORMAT for anything
 * that is not a complete PFM; err gets a one-line reason without the file name. */
eaw_result eaw_pfm_read(const char *path, size_t max_bytes, int *width, int *height, int *nch,
                        float *planes[3], char *err, size_t errlen);

/* Writes nch (1 or 3) planar, top-row-first planes as a little-endian PFM (scale -1.0),
 * atomically: a temporary next to path (".KEY.eawtmp-WHERE-PID-START-N", see tmpfiles.h), renamed when
 * complete. */
eaw_result eaw_pfm_write(const char *path, int width, int height, int nch,
                         const float *const planes[], char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
