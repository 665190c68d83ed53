/* eaw.h: public C API of libeaw, the edge-avoiding à-trous wavelet filter. */
/*
 * Embedding libeaw
 *   Build:      cc app.c $(pkg-config --cflags --libs eaw)   (or --static with libeaw.a)
 *   Images:     planar float32, one plane per channel, width*height values row-major with no
 *               padding. The caller owns every plane it passes in and every output plane; the
 *               library keeps no pointer after a call returns and allocates only scratch memory
 *               that it frees before returning (about 7 planes of width*height floats in literal
 *               mode), unless the caller hands it an eaw_workspace to keep it in.
 *   Threads:    no global state is written after the first call; eaw_filter() may run on
 *               different frames from several threads at once. Each call uses OpenMP internally
 *               (params.threads, 0 = OpenMP's default); results are bit-identical for any
 *               thread count.
 *   Cost:       eaw_filter() is O(width * height * levels * 25) exp() evaluations (9 in auto
 *               mode, whose levels take 3x3 taps unless params.all_taps); the fast
 *               paths (EAW_ISA_SCALAR/AVX2/AVX512) do one exp per tap. eaw_params_default(),
 *               eaw_result_string(), eaw_version() and eaw_isa_name() are constant time and
 *               never fail.
 *   Errors:     every call that can fail returns an eaw_result; nothing is printed, nothing
 *               exits.
 */
#ifndef EAW_H
#define EAW_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define EAW_VERSION_MAJOR 0
#define EAW_VERSION_MINOR 2
#define EAW_VERSION_PATCH 0
#define EAW_VERSION_STRING "0.2.0"
/* Before 1.0 the structs of this header may change between minor versions (0.2 added
 * eaw_params.all_taps and eaw_report.levels_inner), so the shared library's soname carries the
 * minor version too (libeaw.so.0.2): a program built against another 0.x does not load it. */

/* Every libeaw function that can fail returns one of these. */
typedef enum eaw_result {
    EAW_OK = 0,
    EAW_ERR_NOMEM,       /* allocation failed */
    EAW_ERR_ARG,         /* invalid argument (bad size, NULL plane, bad parameter) */
    EAW_ERR_IO,          /* open/read/write/rename failed (see errno) */
    EAW_ERR_FORMAT,      /* not an EXR file, or corrupt data */
    EAW_ERR_UNSUPPORTED, /* valid but unsupported content (deep, multi-view, subsampled) */
    EAW_ERR_CHANNELS,    /* required channel missing or mapping ambiguous */
    EAW_ERR_SIZE,        /* sizes or data windows do not match */
    EAW_ERR_LIMIT,       /* would need more memory than the configured limit */
    EAW_ERR_INTERRUPTED, /* stopped by a signal */
    EAW_ERR_ISA          /* requested instruction set not supported by this CPU */
} eaw_result;

const char *eaw_result_string(eaw_result r);

/* Version of the library actually linked, as "MAJOR.MINOR.PATCH". */
const char *eaw_version(void);

typedef enum eaw_mode {
    EAW_MODE_LITERAL = 0, /* exactly the DESIGN contract (Dammertz et al. 2010) */
    EAW_MODE_AUTO = 1     /* demodulation, variance guidance, automatic sigmas */
} eaw_mode;

typedef enum eaw_isa {
    EAW_ISA_AUTO = 0,      /* best the CPU supports */
    EAW_ISA_REFERENCE = 1, /* the literal scalar reference loop (slow, the oracle) */
    EAW_ISA_SCALAR = 2,    /* fast algorithm, plain C */
    EAW_ISA_AVX2 = 3,      /* fast algorithm, AVX2+FMA */
    EAW_ISA_AVX512 = 4     /* fast algorithm, AVX-512F */
} eaw_isa;

const char *eaw_isa_name(eaw_isa isa);

/* The space of the colour distance in w_c (EAW_MODE_LITERAL). LOG measures it on
 * T(c) = sign(c) log(1 + |c|) of the current level's linear colour, so that highlights do not
 * dominate the weight on HDR input; the filtered values stay linear either way. */
typedef enum eaw_color_distance {
    EAW_COLOR_DISTANCE_LINEAR = 0, /* |c(p) - c(q)|^2, the DESIGN contract (default) */
    EAW_COLOR_DISTANCE_LOG = 1     /* |T(c(p)) - T(c(q))|^2; on the fast paths 3 more scratch
                                      planes and one pass per level computing T, about 1.2-1.5x
                                      the linear time at 1080p */
} eaw_color_distance;

/* Filter parameters. Sigmas are the standard deviations σ of the DESIGN contract; the seed
 * GLSL's c_phi/n_phi/p_phi are σ². A sigma of INFINITY disables that term (its AOV is then
 * ignored); a sigma <= 0 or NaN is EAW_ERR_ARG. */
typedef struct eaw_params {
    int levels;           /* number of à-trous levels N, >= 1; default 5 */
    float sigma_color;    /* σ_c, default 1.0 */
    float sigma_normal;   /* σ_n, default 0.1 (divided by step per level, as in the seed) */
    float sigma_position; /* σ_p, default 1.0 */
    eaw_mode mode;        /* default EAW_MODE_LITERAL in the library */
    eaw_isa isa;          /* default EAW_ISA_AUTO */
    int threads;          /* 0 = OpenMP default, but one thread per EAW_PIXELS_PER_THREAD
                             pixels at most (small frames) */
    /* EAW_MODE_AUTO only (auto.c); 0 = chosen automatically (the defaults in eawdenoise(1)). */
    int levels_auto;         /* 1: stop early when a level changes less than the noise floor;
                                levels is then the maximum */
    float sigma_luminance;   /* σ_l of the variance-guided luminance weight */
    float auto_sigma_normal; /* σ_n of exp(-|N(p)-N(q)|^2/σ_n^2) (not divided by the step) */
    float position_scale;    /* σ_p = position_scale * step * local pixel footprint */
    int variance_estimator;  /* without a variance AOV: 1 local moments, 2 tile MAD */
    int no_skip;             /* 1: evaluate every pixel (for testing the skips) */
    int force_albedo;        /* 1: demodulate even by an albedo that does not explain the colour
                                (the detail test of auto_albedo.c, EAW_AUTO_ALBEDO_RATIO) */
    eaw_color_distance color_distance; /* EAW_MODE_LITERAL; default LINEAR */
    int all_taps; /* EAW_MODE_AUTO, 1: every level takes the 25 taps of the B3 kernel, not the
                     inner 3x3 (auto.h) */
} eaw_params;

void eaw_params_default(eaw_params *p);

/* Scratch memory kept between calls. eaw_filter allocates its scratch planes (in auto mode about
 * 8 planes of width*height floats and 4 of bytes) and frees them before returning; fresh pages
 * from the system are zeroed on first touch, which in a loop over frames or light passes is a
 * tenth of auto mode's filter time at 1080p. eaw_filter_ws with a workspace takes its scratch from
 * the workspace instead and leaves it there, grown to the largest call so far, for the next call;
 * results are bit-identical with or without one. A workspace serves one call at a time: a call
 * that finds it in use by another returns EAW_ERR_ARG (use one per thread). */
typedef struct eaw_workspace eaw_workspace;
eaw_result eaw_workspace_new(eaw_workspace **ws);    /* EAW_ERR_ARG for NULL, EAW_ERR_NOMEM */
void eaw_workspace_free(eaw_workspace *ws);          /* NULL is ignored */
size_t eaw_workspace_bytes(const eaw_workspace *ws); /* memory it holds now (0 for NULL) */

/* With threads 0, eaw_filter uses at most one thread per this many pixels. */
#define EAW_PIXELS_PER_THREAD 16384

/* One frame to filter: planar float32 rows, width*height each, row-major.
 * color is required; every other plane set is optional (all three NULL = absent). */
typedef struct eaw_frame {
    int width, height;
    const float *color[3];
    const float *normal[3];
    const float *position[3];
    const float *albedo[3];   /* used by EAW_MODE_AUTO */
    const float *variance;    /* per-pixel variance of colour luminance, optional */
    const float *background;  /* optional mask: nonzero = no geometry */
    const float *emission[3]; /* optional, EAW_MODE_AUTO: noise-free emitted light (Blender Emit
                                 + Env) in color, passed through unfiltered */
    const float *alpha;       /* optional, EAW_MODE_AUTO: pixels with alpha 0 are passed through
                                 untouched and are nobody's neighbour, like background */
} eaw_frame;

/* What a run did, for -v and --json. */
typedef struct eaw_report {
    eaw_isa isa_used;
    int threads_used; /* after the small-frame rule of eaw_params.threads */
    int levels_run;
    long long nonfinite_in; /* colour samples that were NaN or Inf on input */
    double seconds_filter;
    float sigma_color, sigma_normal, sigma_position; /* the values used */
    int used_normal, used_position, used_albedo, used_variance;
    /* EAW_MODE_AUTO only. */
    int variance_source;         /* 0 none, 1 variance AOV, 2 local moments, 3 tile MAD */
    float sigma_luminance;       /* σ_l used */
    float position_footprint;    /* median world distance between neighbouring pixels */
    long long pixels_background; /* passed through: no geometry */
    long long pixels_noise_free; /* passed through: zero variance in their 3x3 neighbourhood */
    long long pixels_alpha_zero; /* passed through: alpha 0 (frame->alpha), not background */
    long long pixels_clamped;    /* fireflies scaled down to the clamp's bound before level 0 */
    int albedo_rejected;         /* 1: an albedo was given but not used: it does not explain the
                                    colour (see eaw_params.force_albedo) */
    float albedo_detail;         /* the test's ratio (auto_albedo.c); 0 when not measured */
    long long tiles_skipped;     /* 64-pixel row segments with nothing to filter, summed over
                                    levels */
    long long tiles_total;       /* the same segments, filtered or not */
    int terms_skipped;           /* bit 0 normal, 1 position, 2 albedo: constant AOV, not used */
    int levels_inner;            /* levels run with the 3x3 taps only (all but with all_taps) */
} eaw_report;

/* Filter frame->color into out[0..2] (width*height floats each, may not alias the input).
 * report may be NULL. Thread safe: calls on different frames may run concurrently. */
eaw_result eaw_filter(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                      eaw_report *report);
/* The same with its scratch from ws (NULL: as eaw_filter; see eaw_workspace). */
eaw_result eaw_filter_ws(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                         eaw_report *report, eaw_workspace *ws);

/* The best ISA this CPU supports (never EAW_ISA_AUTO). */
eaw_isa eaw_isa_detect(void);

#ifdef __cplusplus
}
#endif

#endif
