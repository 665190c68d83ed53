/* denoise.h: one frame end to end: read EXR(s) (or PFM/HDR/TIFF/PNG), map AOVs, filter, write. */
#ifndef EAW_DENOISE_H
#define EAW_DENOISE_H

#include <stdio.h>

#include "aov.h"
#include "eaw.h"
#include "exrio.h"
#include "passes.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eaw_denoise_opts {
    const char *input;                   /* colour (and usually every AOV) */
    const char *output;                  /* NULL with list_only */
    const char *aov_file[EAW_AOV_COUNT]; /* separate AOV files (--normal-file ...), NULL = none */
    eaw_aov_overrides ov;
    eaw_params params;
    eaw_write_options wopts;
    int only_color;    /* write just the colour (+alpha) channels */
    int half;          /* write the denoised colour channels as HALF */
    size_t max_memory; /* bytes of decoded data allowed, 0 = no limit */
    FILE *list_out;    /* --list: print parts, channels and the mapping here; decode nothing */
    /* Formats, colour and previews (imageio.h, colorspace.h, preview_out.h). */
    const char *preview;               /* --preview PNG/JPEG of the denoised colour, NULL = none */
    int preview_compare;               /* --preview-compare: noisy | denoised */
    const char *ocio, *display, *view; /* the preview's OCIO config and view; NULL = defaults */
    const char *colorspace; /* --colorspace of the colour input and output, NULL = linear */
    /* --passes (passes.h): filter Blender's light passes apart, recombine them into the colour. */
    int passes;
    float pass_sigma[EAW_LIGHT_COUNT]; /* --pass-sigma; 0 = the mode's colour sigma */
    eaw_workspace *ws; /* scratch kept between filter calls (a sequence's frames); NULL = none */
} eaw_denoise_opts;

void eaw_denoise_opts_default(eaw_denoise_opts *o);

typedef struct eaw_denoise_stats {
    int width, height;
    double t_read, t_filter, t_write, t_total; /* seconds */
    eaw_report report;
    eaw_aov_map map;
    char map_names[EAW_AOV_COUNT][3][256]; /* channel names used, "" = absent */
    const char *map_file[EAW_AOV_COUNT];   /* which file each AOV came from */
    eaw_passes_report passes;              /* --passes; report is then the first filtered pass's */
} eaw_denoise_stats;

/* Runs one frame. On failure, err holds a one-line reason and *errfile the path it concerns. */
eaw_result eaw_denoise_file(const eaw_denoise_opts *o, eaw_denoise_stats *st, char *err,
                            size_t errlen, const char **errfile);

/* The same in three stages, so that a sequence can read one frame while it filters another and
 * writes a third (sequence.c). read opens, maps and decodes; with o->list_out or no o->output it
 * does all there is to do and leaves *job NULL. filter and write keep pointers to o and st, which
 * must outlive the job. Stages of different jobs may run concurrently. */
typedef struct eaw_denoise_job eaw_denoise_job;
eaw_result eaw_denoise_read(const eaw_denoise_opts *o, eaw_denoise_stats *st, eaw_denoise_job **job,
                            char *err, size_t errlen, const char **errfile);
eaw_result eaw_denoise_filter(eaw_denoise_job *job, char *err, size_t errlen, const char **errfile);
eaw_result eaw_denoise_write(eaw_denoise_job *job, char *err, size_t errlen, const char **errfile);
void eaw_denoise_job_free(eaw_denoise_job *job);

/* Warnings about a finished frame (an albedo auto mode did not use), one line each, to out. */
void eaw_denoise_warn(FILE *out, const eaw_denoise_opts *o, const eaw_denoise_stats *st);

/* --json: one object describing a finished frame. */
void eaw_denoise_json(FILE *out, const eaw_denoise_opts *o, const eaw_denoise_stats *st);

/* A default --max-memory for this machine: half of physical RAM. */
size_t eaw_default_max_memory(void);

#ifdef __cplusplus
}
#endif

#endif
