/* exrio_imf.h: DWAA/DWAB decoding through OpenEXR's C++ library, for exrio.c only. */
#ifndef EAW_EXRIO_IMF_H
#define EAW_EXRIO_IMF_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Decodes the channels of part `part` of the file at path whose planes[c] is not NULL into
 * them (width*height 4-byte values over the data window starting at xmin, ymin; float for
 * HALF/FLOAT channels, uint32 where is_uint[c]). names[c] are the part's channels.
 * OpenEXRCore 3.1 cannot decompress DWAA/DWAB; the C++ library of the same release can.
 * Returns an eaw_result; err gets a one-line reason without the file name. */
int eaw_imf_decode_part(const char *path, int part, int nch, const char *const *names,
                        const int *is_uint, void *const *planes, int xmin, int ymin, int width,
                        int height, int threads, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
