/* passes.h: --passes: Blender's light passes filtered one by one and recombined into Combined. */
#ifndef EAW_PASSES_H
#define EAW_PASSES_H

#include <stdio.h>

#include "aov.h"
#include "eaw.h"
#include "exrio.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The light passes, in Blender's order; pass k < EAW_LIGHT_COLOURED belongs to colour group
 * k / 2; the volume passes have no colour pass (Blender adds them to Combined as they are). */
enum {
    EAW_LIGHT_DIFF_DIR = 0,
    EAW_LIGHT_DIFF_IND,
    EAW_LIGHT_GLOSS_DIR,
    EAW_LIGHT_GLOSS_IND,
    EAW_LIGHT_TRANS_DIR,
    EAW_LIGHT_TRANS_IND,
    EAW_LIGHT_VOLUME_DIR,
    EAW_LIGHT_VOLUME_IND,
    EAW_LIGHT_COUNT
};
#define EAW_LIGHT_COLOURED EAW_LIGHT_VOLUME_DIR /* passes below this have a Col */
#define EAW_LIGHT_GROUPS 3                      /* DiffCol, GlossCol, TransCol */

/* A Col below this in every channel is no surface of that kind: the pass is passed through. */
#define EAW_PASSES_COL_EPS 1e-4f
/* The input's passes must explain its colour to this share of the energy (closure check). */
#define EAW_PASSES_CLOSURE_TOL 0.01

typedef enum eaw_pass_status {
    EAW_PASS_ABSENT = 0,
    EAW_PASS_FILTERED,
    EAW_PASS_SKIPPED_EMPTY /* all zero: not filtered, written as read */
} eaw_pass_status;

/* Short (3.x) name of light pass k, e.g. "DiffDir"; of colour group g, e.g. "DiffCol". */
const char *eaw_light_name(int k);
const char *eaw_light_group_name(int g);
const char *eaw_pass_status_name(eaw_pass_status s);

/* --pass-sigma NAME=S[,NAME=S...]: NAME a light pass (short or 4.x long name, any case), S a
 * positive number; sets sigma[k]. EAW_ERR_ARG with a one-line reason otherwise. */
eaw_result eaw_pass_sigma_parse(const char *spec, float sigma[EAW_LIGHT_COUNT], char *err,
                                size_t errlen);

/* What --passes did with each pass, for -v and --json. */
typedef struct eaw_pass_stat {
    eaw_pass_status status;
    char pass[160];          /* matched "Layer.Pass", "" when absent */
    float sigma;             /* colour sigma used: σ_c (literal) or σ_l (auto) */
    int levels_run;          /* 0 when not filtered */
    long long pixels_no_col; /* passed through: Col below EAW_PASSES_COL_EPS */
    double seconds;
} eaw_pass_stat;

typedef struct eaw_passes_report {
    int enabled;
    eaw_pass_stat pass[EAW_LIGHT_COUNT];
    int has_emit, has_env;
    double closure;       /* Σ|C − recombined input| / Σ|C| of the input, finite pixels */
    double seconds_total; /* filtering and recombining every pass */
} eaw_passes_report;

/* The light passes of one frame: where they are, the planes, the filtered results. */
typedef struct eaw_passes {
    eaw_aov_ref light[EAW_LIGHT_COUNT], col[EAW_LIGHT_GROUPS];
    const float *in[EAW_LIGHT_COUNT][3], *colp[EAW_LIGHT_GROUPS][3];
    float *out[EAW_LIGHT_COUNT][3]; /* owned; NULL unless filtered */
} eaw_passes;

/* Finds the light passes and their Col passes in layer of f. EAW_ERR_CHANNELS with a one-line
 * message when there is no light pass, or a present pass lacks its Col. */
eaw_result eaw_passes_detect(const eaw_exr *f, const char *layer, eaw_passes *ps,
                             eaw_passes_report *rep, char *err, size_t errlen);

/* Appends the channel names of part's passes to names (room for max); returns the new count. */
int eaw_passes_channel_names(const eaw_exr *f, const eaw_passes *ps, int part, const char **names,
                             int n, int max);

/* After loading: points in/colp at the decoded planes. */
eaw_result eaw_passes_bind(const eaw_exr *f, eaw_passes *ps, char *err, size_t errlen);

/* Closure: the input's passes, recombined by Blender's formula, must give its colour within
 * EAW_PASSES_CLOSURE_TOL, or recombining would drop light (a light pass not enabled). */
eaw_result eaw_passes_check(const eaw_passes *ps, const float *const color[3],
                            const float *const emission[3], size_t npix, eaw_passes_report *rep,
                            char *err, size_t errlen);

/* Filters every present, non-empty pass with guides' normal/position/background and params
 * (sigma[k] > 0 replaces the mode's colour sigma for pass k), then writes
 * Σ_g Col_g·(Dir_g + Ind_g) + emission into combined (emission planes may be NULL). first
 * (may be NULL) gets the eaw_report of the first pass filtered. The passes share ws's scratch
 * (NULL: a workspace of their own for the call). */
eaw_result eaw_passes_run(eaw_passes *ps, const eaw_frame *guides, const float *const emission[3],
                          const eaw_params *params, const float sigma[EAW_LIGHT_COUNT],
                          eaw_workspace *ws, float *const combined[3], eaw_passes_report *rep,
                          eaw_report *first, char *err, size_t errlen);

/* The filtered plane that replaces channel chan of part in the output, or NULL. */
const float *eaw_passes_output(const eaw_passes *ps, int part, int chan);

void eaw_passes_free(eaw_passes *ps);

/* --json: `, "passes": {...}`; -v: one line per pass. */
void eaw_passes_json(FILE *out, const eaw_passes_report *rep);
void eaw_passes_print(FILE *out, const eaw_passes_report *rep);
/* --list: the light passes of the layer and their Col passes, one line in the mapping's
 * format, whether or not --passes was given. */
void eaw_passes_list(FILE *out, const eaw_exr *f, const char *layer);

#ifdef __cplusplus
}
#endif

#endif
