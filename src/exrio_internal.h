/* exrio_internal.h: helpers shared by the exrio files only (exrio.c, exrio_path.c,
 * exrio_guard.c, image.c); not an API for other modules. */
#ifndef EAW_EXRIO_INTERNAL_H
#define EAW_EXRIO_INTERNAL_H

#include "exrio.h"

#include <stddef.h>
#include <stdint.h>

/* Formats a one-line reason into err (newlines folded to spaces, so a message from a library
 * cannot break the "eawdenoise: FILE: reason" line); NULL or empty err is ignored. */
void eaw_exr_set_err(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Checks parts to be written: sizes against data windows, channel names (unique, <= 255
 * bytes), data present for each channel's type, unique part names, one display window. */
eaw_result eaw_parts_check(const eaw_part *parts, int nparts, char *err, size_t errlen);

/* The temporary that eaw_exr_write writes before renaming over path:
 * "<dir>/.<key>.eawtmp-<where>-<pid>-<start>-<n>" (eaw_tmp_name, imageio.h), n counting up in
 * this process (malloc'd; NULL if out of memory). */
char *eaw_exr_temp_path(const char *path);

/* 1 if path names the same file as the open input (its descriptor src_fd, its src_path):
 * same device and inode, or the same real path. */
int eaw_exr_same_file(const char *path, int src_fd, const char *src_path);

/* 1 if every size the EXR header(s) of the file declare fits in its fsize bytes, as OpenEXR's
 * C++ reader will read them. */
int eaw_exr_header_fits_file(int fd, int64_t fsize);

/* exrio_zip.c: ZIP/ZIPS chunk coding with libdeflate when libdeflate.so.0 can be loaded
 * (and EAW_NO_LIBDEFLATE is not set); otherwise eaw_zip_available() is 0 and exrio leaves zip
 * to OpenEXRCore's zlib. Coders are per thread. undo: in (insz bytes) -> out (exactly outsz
 * bytes, else EAW_ERR_FORMAT) through scratch of outsz bytes. apply: n bytes -> out (cap bytes,
 * at least eaw_zip_bound), *outn set, through scratch of n bytes. */
int eaw_zip_available(void);
void *eaw_zip_decoder_new(void);
void eaw_zip_decoder_free(void *d);
void *eaw_zip_encoder_new(int level); /* libdeflate's scale 1..12; < 0: default */
void eaw_zip_encoder_free(void *e);
size_t eaw_zip_bound(void *e, size_t n);
eaw_result eaw_zip_undo(void *d, const void *in, size_t insz, void *out, size_t outsz,
                        unsigned char *scratch);
/* eaw_zip_undo writing only the nranges byte ranges [ranges[2r], ranges[2r+1]) of out, in
 * increasing order (they may share a byte pair); the other bytes of out are left as they are.
 * ranges NULL: all of out. */
eaw_result eaw_zip_undo_ranges(void *d, const void *in, size_t insz, void *out, size_t outsz,
                               unsigned char *scratch, const size_t *ranges, int nranges);
eaw_result eaw_zip_apply(void *e, const void *in, size_t n, void *out, size_t cap, size_t *outn,
                         unsigned char *scratch);

#endif
