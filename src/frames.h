/* frames.h: frame-number patterns in file names, frame specs, sharding of a frame list. */
#ifndef EAW_FRAMES_H
#define EAW_FRAMES_H

#include <stddef.h>

#include "eaw.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A path with one frame-number token: a run of '#' or '@' (one digit per character, as Blender
 * writes them), or printf's %d / %0Nd. The number is zero-padded to `width` digits and may be
 * longer (frame 12345 in f_####.exr is f_12345.exr); negative frames get a '-' inside the width,
 * as printf does. */
typedef struct eaw_pattern {
    char *prefix; /* text before the token (directory included) */
    char *suffix; /* text after it */
    int width;    /* minimum digits, 0 for %d */
} eaw_pattern;

/* 1 if s holds a frame-number token (so it names a sequence, not one file). */
int eaw_pattern_has_token(const char *s);

/* Splits s at its token. EAW_ERR_ARG (with a reason in err) for no token or more than one. */
eaw_result eaw_pattern_parse(const char *s, eaw_pattern *p, char *err, size_t errlen);

/* The file name of one frame; returns what snprintf returns. */
int eaw_pattern_format(const eaw_pattern *p, int frame, char *out, size_t outlen);

/* 1 and *frame if path is exactly what p formats for some frame, else 0. */
int eaw_pattern_match(const eaw_pattern *p, const char *path, int *frame);

void eaw_pattern_free(eaw_pattern *p);

/* The last directory eaw_path_normalize resolved: the files of a sequence mostly share one. */
typedef struct eaw_path_cache {
    char dir[4096], real[4096];
    int valid;
} eaw_path_cache;

/* path made comparable with another, for the checks that an output never replaces an input: its
 * directory resolved by realpath (symbolic links, "..", "." and doubled slashes gone), then the
 * last component as written, so that a file that does not exist yet compares too. A directory
 * that does not exist is cleaned up lexically from the working directory instead. Also works on
 * a pattern's prefix ("seq/../seq/f_" gives "/abs/seq/f_"). cache may be NULL. Returns 0 if out
 * is too short. */
int eaw_path_normalize(const char *path, char *out, size_t outlen, eaw_path_cache *cache);

/* 1 when a and b name the same file: the same string, the same device and inode (both exist),
 * or the same name once normalised (eaw_path_normalize: for a file not written yet). */
int eaw_same_path(const char *a, const char *b);

/* A set of frames, ascending, no duplicates. */
typedef struct eaw_frames {
    int *v;
    size_t n;
} eaw_frames;

/* Most frames one spec may name: a typo such as 1-10000000 is refused, not ground through. */
#define EAW_FRAMES_MAX 1000000

/* Parses a frame spec: items separated by commas (or blanks), each one of
 *   N          a single frame (may be negative: -5)
 *   A-B        every frame from A to B (B < A counts down from A)
 *   A-BxS      every S-th frame from A  (oiiotool, OpenCue, Nuke)
 *   A-B:S      the same                  (Open Job Description; S < 0 allowed when B < A)
 *   A-ByS      the frames of A-B that A-BxS leaves out (OpenCue's and oiiotool's "fill")
 * EAW_ERR_ARG with a reason in err for anything else. */
eaw_result eaw_frames_parse(const char *spec, eaw_frames *out, char *err, size_t errlen);

/* The frames of files that exist for p: from the lowest to the highest found, every frame in
 * between (a hole in a rendered sequence then shows up as a missing frame). The token must be in
 * the file name, not in a directory. EAW_ERR_IO if the directory cannot be read, EAW_ERR_ARG if
 * nothing matches. */
eaw_result eaw_frames_scan(const eaw_pattern *p, eaw_frames *out, char *err, size_t errlen);

/* Keeps shard k of n: every n-th frame from index k (round robin), or with block = 1 the k-th of n
 * contiguous runs whose lengths differ by at most one. */
void eaw_frames_shard(eaw_frames *f, int k, int n, int block);

void eaw_frames_free(eaw_frames *f);

/* "K/N" with 0 <= K < N. */
eaw_result eaw_shard_parse(const char *s, int *k, int *n, char *err, size_t errlen);

/* --shard auto: the shard of this Slurm array task, from SLURM_ARRAY_TASK_ID,
 * SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_STEP (arrays such as
 * --array=1-8 or 0-15:3 need not start at 0). Outside a job array: 0/1, *found = 0. */
eaw_result eaw_shard_from_env(int *k, int *n, int *found, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
