/* exrio.h: reading and writing OpenEXR files as planar float images (internal API). */
#ifndef EAW_EXRIO_H
#define EAW_EXRIO_H

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Values match OpenEXR's exr_pixel_type_t. */
typedef enum eaw_pixel_type {
    EAW_PIXEL_UINT = 0,
    EAW_PIXEL_HALF = 1,
    EAW_PIXEL_FLOAT = 2
} eaw_pixel_type;

/* One channel of one part. HALF and FLOAT channels decode to `data` (float, widened exactly);
 * UINT channels decode to `udata`. A channel that was not asked for has both NULL. */
typedef struct eaw_channel {
    char *name; /* full EXR channel name, e.g. "ViewLayer.Combined.R" */
    eaw_pixel_type type;
    int x_sampling, y_sampling;
    int p_linear;
    float *data;     /* width*height, or NULL */
    uint32_t *udata; /* width*height, or NULL */
} eaw_channel;

typedef struct eaw_part {
    char *name;         /* part name attribute, or NULL for single-part files */
    int data_window[4]; /* xmin, ymin, xmax, ymax (inclusive, as in EXR) */
    int display_window[4];
    int width, height; /* of the data window */
    int tiled;         /* storage in the input file */
    int compression;   /* exr_compression_t of the input */
    int nchannels;
    eaw_channel *channels; /* sorted by name, as EXR stores them */
} eaw_part;

/* An opened EXR file. Keeps the source header open so that a write can copy its attributes. */
typedef struct eaw_exr {
    char *path;
    int nparts;
    eaw_part *parts;
    void *ctx; /* exr_context_t of the open input; opaque to everyone but exrio.c */
} eaw_exr;

/* Open and parse the header. Refuses deep, multi-view and subsampled parts (EAW_ERR_UNSUPPORTED)
 * and any header whose decoded size (all channels as float) exceeds max_bytes (EAW_ERR_LIMIT;
 * 0 = no limit), before allocating pixel memory. Open failures are EAW_ERR_IO ("cannot open:
 * <strerror>"), not-EXR and corrupt headers EAW_ERR_FORMAT. On failure *out is NULL and err (if
 * given) holds a one-line reason, lower-case, without the file name. Nothing is printed. */
eaw_result eaw_exr_open(const char *path, size_t max_bytes, eaw_exr **out, char *err,
                        size_t errlen);

/* Decode the named channels of one part (NULL names = all channels of the part); only those are
 * decoded. Channels already decoded are skipped. Chunks decode in parallel with OpenMP (thread
 * count: the OpenMP default, omp_set_num_threads). Tiled parts give level 0. DWAA/DWAB parts,
 * which OpenEXRCore 3.1 cannot decompress, go through OpenEXR's C++ library. An unknown name is
 * EAW_ERR_CHANNELS; corrupt or truncated data EAW_ERR_FORMAT, and the part's new planes are
 * freed again. */
eaw_result eaw_exr_load(eaw_exr *f, int part, const char *const *names, int nnames, char *err,
                        size_t errlen);

/* Index of a channel by exact name in a part, or -1. */
int eaw_exr_find(const eaw_part *p, const char *name);

void eaw_exr_close(eaw_exr *f);

/* A scanline image to write: parts with channels holding data. */
typedef struct eaw_write_options {
    int compression; /* exr_compression_t; default ZIP (3) */
    int half;        /* 1: write HALF/FLOAT float channels as HALF (UINT stays UINT) */
    int threads;     /* encode threads, 0 = default */
    int zip_level;   /* ZIP/ZIPS deflate level 1..9, 0 = EAW_ZIP_LEVEL_DEFAULT */
} eaw_write_options;

/* Chosen from measurements on 1080p float render passes (eawdenoise(1), --zip-level). */
#define EAW_ZIP_LEVEL_DEFAULT 1

void eaw_write_options_default(eaw_write_options *o);

/* Extra attributes a writer may add (used by eawtrace): a 4x4 row-major matrix, or a string. */
typedef struct eaw_attr {
    const char *name;
    /* 0 = m44f, 1 = string, 2 = float, 3 = chromaticities (m[0..7]: rx ry gx gy bx by wx wy) */
    int kind;
    float m[16];
    const char *s;
    float f;
} eaw_attr;

/* Write parts to path atomically as scanline parts: a temporary ".<basename>.eawtmp-<pid>-<n>"
 * in the same directory, renamed over path when complete; on any failure (ENOSPC, EFBIG, ...:
 * EAW_ERR_IO "cannot write: <strerror>") the temporary is removed and path is untouched.
 * A path that is the same file as src's input is refused (EAW_ERR_ARG "output would overwrite
 * the input"). Every channel must have data (or udata for UINT); parts share one display
 * window; names over 31 characters set the long-names flag. Channel types are kept, except
 * that opts->half writes FLOAT as HALF. DWAA/DWAB cannot be written (EAW_ERR_UNSUPPORTED).
 * If src is not NULL, the header attributes of src's part of the same index (or part 0) are
 * copied (chromaticities, worldToCamera, pixelAspectRatio, screen window, custom ones), except
 * those that describe the source's storage (tiles, chunkCount, compression, lineOrder, type,
 * version, preview, dwaCompressionLevel unless writing DWA). attrs (may be NULL) are added to
 * part 0 and win over copied ones. Chunks compress in parallel (opts->threads) and are written
 * in order, so the bytes do not depend on the thread count. Channels are written sorted by
 * name whatever their order here. */
eaw_result eaw_exr_write(const char *path, const eaw_part *parts, int nparts, const eaw_exr *src,
                         const eaw_write_options *opts, const eaw_attr *attrs, int nattrs,
                         char *err, size_t errlen);

/* Reads a header attribute of an open file's part into out (kind 0 = m44f, 1 = string,
 * 2 = float, 3 = chromaticities; out->name = name; out->s stays valid until eaw_exr_close).
 * EAW_ERR_CHANNELS if there is no such attribute, EAW_ERR_UNSUPPORTED if it has another type. */
eaw_result eaw_exr_get_attr(const eaw_exr *f, int part, const char *name, eaw_attr *out);

/* 1 if ZIP/ZIPS chunks are inflated and deflated by libdeflate (loaded at run time, see
 * exrio_zip.c), 0 if by OpenEXRCore's zlib. The bytes read are the same either way. */
int eaw_exr_uses_libdeflate(void);
/* on = 0 switches to OpenEXRCore's zlib path for the rest of the process (tests, bench). */
void eaw_exr_use_libdeflate(int on);

/* 1 if name (a path or a base name) is one of eaw_exr_write's temporaries,
 * ".<key>.eawtmp-<where>-<pid>-<start>-<n>", or of the form of earlier versions,
 * ".<basename>.eawtmp-<pid>-<n>": what a run killed mid-write leaves behind. */
int eaw_exr_is_temp_name(const char *name);

/* Helpers to build parts for writing (tracer, tests). */
eaw_result eaw_part_init(eaw_part *p, const char *name, int width, int height, int nchannels);
/* Sets channel i's name and type and allocates its zeroed plane. */
eaw_result eaw_part_set_channel(eaw_part *p, int i, const char *name, eaw_pixel_type type);
void eaw_part_free(eaw_part *p);

#ifdef __cplusplus
}
#endif

#endif
