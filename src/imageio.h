/* imageio.h: inputs and outputs of any supported format (EXR, PFM, HDR, TIFF, PNG) by name. */
#ifndef EAW_IMAGEIO_H
#define EAW_IMAGEIO_H

#include <stddef.h>

#include "exrio.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum eaw_image_format {
    EAW_FMT_UNKNOWN = -1,
    EAW_FMT_EXR = 0, /* OpenEXRCore (exrio.c), every channel and part */
    EAW_FMT_PFM,     /* our own reader and writer (pfm.c) */
    EAW_FMT_HDR,     /* Radiance RGBE, through OpenImageIO */
    EAW_FMT_TIFF,    /* through OpenImageIO (float TIFF out) */
    EAW_FMT_PNG,     /* through OpenImageIO (8 or 16 bit) */
    EAW_FMT_JPEG     /* previews only */
} eaw_image_format;

/* By the file name's extension, case-insensitive (.exr .pfm .hdr .tif .tiff .png .jpg .jpeg). */
eaw_image_format eaw_image_format_of(const char *path);
const char *eaw_image_format_name(eaw_image_format f);

/* Colour facts of an input that its output keeps (EXR copies its header attributes itself). */
typedef struct eaw_image_meta {
    eaw_image_format format;
    char colorspace[64];     /* OpenImageIO's oiio:ColorSpace (or the EXR's attribute), "" */
    int has_chromaticities;  /* EXR chromaticities (or OIIO's "chromaticities" float[8]) */
    float chromaticities[8]; /* red xy, green xy, blue xy, white xy */
    int bits;                /* bits per sample of the input (8, 16, 32) */
} eaw_image_meta;

/* Opens any supported image as an eaw_exr. EXR files (recognised by their magic number,
 * whatever the name) go through eaw_exr_open and decode lazily with eaw_exr_load. Every other
 * format is decoded here in full into one part with channels R, G, B (a grey image is copied
 * to all three) and A when it has alpha, data window at the origin, ctx NULL; eaw_exr_load on it
 * is a no-op and eaw_exr_close frees it. meta (may be NULL) gets the colour facts.
 * EAW_ERR_FORMAT with "unknown image format" for a name and content that fit none. */
eaw_result eaw_image_open(const char *path, size_t max_bytes, eaw_exr **out, eaw_image_meta *meta,
                          char *err, size_t errlen);

/* What to write. EXR outputs take parts/src/wopts as eaw_exr_write does; other formats take
 * the colour planes (and alpha, NULL = none; PFM has no alpha). */
typedef struct eaw_image_out {
    const eaw_part *parts;
    int nparts;
    const eaw_exr *src;
    const eaw_write_options *wopts;
    int width, height;
    const float *rgb[3];
    const float *alpha;
    const eaw_image_meta *meta; /* of the colour input, or NULL */
} eaw_image_out;

/* Writes by path's extension, atomically (temporary + rename). An EXR output whose source is
 * not an EXR gets meta's colour space (string attribute oiio:ColorSpace) and chromaticities;
 * OpenImageIO outputs get them as oiio:ColorSpace / chromaticities metadata. */
eaw_result eaw_image_write(const char *path, const eaw_image_out *img, char *err, size_t errlen);

/* The writer of a temporary, as its name says (tmpfiles.h). where is 16 hex digits of a hash of
 * the host name, the boot (/proc/sys/kernel/random/boot_id) and the PID and time namespaces
 * (their inodes under /proc/self/ns): processes on another host or in another container, whose
 * pid is another process's, are told apart. start is the writer's start time, clock ticks after
 * boot (/proc/PID/stat field 22; 0 = unknown): a pid reused by a later process is told apart
 * too. The three make a name no live process shares with another, on any host. A name of the
 * form of earlier versions (".KEY.eawtmp-PID-N") has where "" and start 0. */
#define EAW_TMP_ID_LEN 36 /* "WHERE-PID-START": 16 + 1 + 7 (pid_max <= 2^22) + 1 + 11 */
typedef struct eaw_tmp_id {
    char where[17];
    long pid;
    unsigned long long start;
} eaw_tmp_id;

enum {
    EAW_TMP_WHERE_KNOWN = 1, /* boot id and PID namespace were read: where may be compared */
    EAW_TMP_PROC_OURS = 2    /* /proc is this PID namespace's: other pids' start times readable */
};
/* This process's identity (worked out once per process; any thread); returns EAW_TMP_* flags. */
int eaw_tmp_self(eaw_tmp_id *id);
/* State ('R', 'S', 'Z', ...) and start time of process pid (0 = this one) from /proc/PID/stat;
 * 1 if read. */
int eaw_tmp_proc_stat(long pid, char *state, unsigned long long *start);

/* Temporary number n of an atomic write of path: "DIR/.KEY.eawtmp-WHERE-PID-START-N" (this
 * process's identity). Every atomic write is named so, each writer counting its own n. */
eaw_result eaw_tmp_name(const char *path, unsigned long n, char *tmp, size_t len);
/* The temporary name of an atomic write of path outside exrio.c (n from 1000000 up). */
eaw_result eaw_image_tmp_path(const char *path, char *tmp, size_t len);
/* After an atomic write's rename into path: fsync of path's directory, so that a power cut
 * after the call leaves the new file under its name, not the old one or none (the file's own
 * data was synced before the rename). Best effort: a directory that cannot be opened or synced
 * (some file systems refuse fsync on one) changes nothing of the write's result. */
void eaw_sync_dir_of(const char *path);
/* The directory of path into dir: "." for a bare name, "/" for one at the root, else path up to
 * its last '/'. 0 when it does not fit in len bytes. */
int eaw_dir_of(const char *path, char *dir, size_t len);

/* The target's part of its temporaries' names (every atomic write's, exrio.c's too): the base
 * name itself up to EAW_TMP_KEY_MAX bytes; a longer one is cut to EAW_TMP_KEY_MAX - 17 bytes
 * and "~" and 16 hex digits of a hash of the whole name are appended, so that the temporary's
 * name (1 + the key + 8 bytes of ".eawtmp-" + EAW_TMP_ID_LEN + 1 + up to 10 digits of the
 * counter) stays within the 255 bytes a file name may have. */
#define EAW_TMP_KEY_MAX 199
/* Earlier versions, whose names had no identity, cut keys at 228 bytes (211 + "~" + 16). */
#define EAW_TMP_KEY_MAX_OLD 228
void eaw_tmp_key(const char *base, char key[EAW_TMP_KEY_MAX + 1]);
/* The key of base as earlier versions made it (for their leftovers). */
void eaw_tmp_key_old(const char *base, char key[EAW_TMP_KEY_MAX_OLD + 1]);
/* 1 when key has the shape of a cut key (EAW_TMP_KEY_MAX bytes, or EAW_TMP_KEY_MAX_OLD, "~"
 * before the 16 hex digits): its target can be found only by computing the keys of candidate
 * names. */
int eaw_tmp_key_is_cut(const char *key);

#ifdef __cplusplus
}
#endif

#endif
