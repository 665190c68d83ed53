/* atrous_internal.h: the validated filter job shared by eaw_filter's dispatch and its kernels. */
#ifndef EAW_ATROUS_INTERNAL_H
#define EAW_ATROUS_INTERNAL_H

#include "eaw.h"
#include "planes.h"

#include <stdlib.h>

/* Scratch blocks of eaw_workspace (workspace.c): one slot per allocation of a call. */
enum {
    EAW_WS_AUTO_PLANES,
    EAW_WS_AUTO_BYTES,
    EAW_WS_AUTO_GUIDES,
    EAW_WS_LIT_TMP,
    EAW_WS_LIT_GUIDE,
    EAW_WS_SLOTS
};
/* A block of at least bytes for slot: the workspace's (kept by it), or with ws NULL a fresh
 * one that eaw_ws_put frees; NULL when out of memory. Contents are unspecified. */
void *eaw_ws_get(eaw_workspace *ws, int slot, size_t bytes);
void eaw_ws_put(eaw_workspace *ws, void *block);
/* 1 when the call may use ws (NULL, or not in use by another call); eaw_ws_leave releases it. */
int eaw_ws_enter(eaw_workspace *ws);
void eaw_ws_leave(eaw_workspace *ws);

/* One filter run after argument checking. A guide plane set is NULL when its term is off
 * (AOV absent or σ = INFINITY); then that term is not evaluated at all. */
typedef struct eaw_job {
    int width, height, levels, threads; /* threads >= 1 */
    const float *const *color;          /* the frame's three colour planes */
    const float *const *normal;         /* the frame's normal planes; NULL when the term is off */
    const float *const *position;       /* the frame's position planes; NULL when the term is off */
    int use_color;                      /* 0 when σ_c = INFINITY */
    int color_log;                      /* w_c on T(c) = sign(c) log(1+|c|) (use_color only) */
    double sigma_c, sigma_n, sigma_p;
    float *const *out;
    long long nonfinite_in; /* set by a path that counts them while it runs; else -1 */
    eaw_workspace *ws;      /* NULL: scratch is allocated and freed by the call */
} eaw_job;

/* The literal reference loop (atrous.c). */
eaw_result eaw_atrous_reference(const eaw_job *job);

/* One level of the fast algorithm as its row kernels see it. */
typedef struct eaw_level {
    int w, h;
    long long s;       /* step 2^i */
    int scan;          /* also report non-finite centre colour and guides (level 0) */
    const float *c[3]; /* colour c_i (non-finite samples replaced by 0 when ok is set) */
    const float *g[3]; /* what w_c measures: T(c_i) in log mode, else g[k] == c[k] */
    const float *ok;   /* NULL, or per pixel 1 = colour finite, 0 = not (weight dropped) */
    const float *n[3]; /* normal planes, NULL when the term is off */
    const float *p[3]; /* position planes, NULL when the term is off */
    float kc;          /* log2(e) / σ_c^2; 0 = colour term off */
    float kn;          /* log2(e) / (s^2 σ_n^2) */
    float kp;          /* log2(e) / σ_p^2 */
    float *o[3];       /* c_{i+1} */
} eaw_level;

/* A thread's ring of forward-weight rows (see atrous_kernel.h): 3 slots of 12 rows of
 * stride floats, each row with pad zero floats before and after the w weights. */
typedef struct eaw_ring {
    float *w;
    long long stride, pad, slot; /* slot = 12 * stride */
    long long row[3];            /* image row held by each slot, -1 = none */
} eaw_ring;

/* A thread's ring for rows of width w; ring.w is NULL when out of memory (free it with free).
 * The pads take the widest vector (16 lanes) read past either end of a weight row. */
static inline eaw_ring eaw_ring_new(long long w)
{
    const long long pad = 32, stride = w + 2 * pad;
    eaw_ring r = {
        calloc((size_t)(3 * 12 * stride), sizeof(float)), stride, pad, 12 * stride, {-1, -1, -1}};
    return r;
}

/* The ring slots for row y at step s: slots[0] receives row y's forward weights, slots[1] and
 * slots[2] hold those of rows y - s and y - 2s (-1 when above the image). need[d] is set when
 * row y - d*s is not in the ring and must be refilled into slots[d] before row y is filtered. */
static inline void eaw_ring_claim(const eaw_ring *G, long long y, long long s, int slots[3],
                                  int need[3])
{
    int found[3] = {-1, -1, -1};
    for (int d = 1; d < 3; d++)
        for (int i = 0; i < 3 && y - d * s >= 0; i++)
            if (G->row[i] == y - d * s && found[d] < 0) found[d] = i;
    int s1 = found[1], s2 = found[2];
    need[0] = 0;
    need[1] = y - s >= 0 && s1 < 0;
    need[2] = y - 2 * s >= 0 && s2 < 0;
    /* a slot that is neither a nor b */
#define EAW_RING_OTHER(a, b) ((a) != 0 && (b) != 0 ? 0 : (a) != 1 && (b) != 1 ? 1 : 2)
    if (need[1]) s1 = EAW_RING_OTHER(s2, -1);
    if (need[2]) s2 = EAW_RING_OTHER(s1, -1);
    slots[0] = EAW_RING_OTHER(s1, s2);
#undef EAW_RING_OTHER
    slots[1] = s1;
    slots[2] = s2;
}

/* Filters row y of one level into L->o, with this thread's ring (rows of one level, visited
 * in any order; fastest in the interleaved order); returns nonzero when an output is not
 * finite or, with L->scan, a centre's colour or active guide is not finite. */
typedef int (*eaw_row_fn)(const eaw_level *L, int y, eaw_ring *ring);
int eaw_row_scalar(const eaw_level *L, int y, eaw_ring *ring); /* atrous_fast.c */
int eaw_row_avx2(const eaw_level *L, int y, eaw_ring *ring);   /* atrous_avx2.c */
int eaw_row_avx512(const eaw_level *L, int y, eaw_ring *ring); /* atrous_avx512.c */

/* vexp2 of atrous_kernel.h over an array, with FTZ/DAZ as in the kernel (for the tests). */
void eaw_exp2_scalar(const float *t, float *r, size_t n);
void eaw_exp2_avx2(const float *t, float *r, size_t n);
void eaw_exp2_avx512(const float *t, float *r, size_t n);

/* T(c) = sign(c) log(1 + |c|) over an array (vtlog of atrous_kernel.h: identical bits on every
 * ISA), the log colour distance's guide; also the tests' entry. */
typedef void (*eaw_tlog_fn)(const float *c, float *g, size_t n);
void eaw_tlog_scalar(const float *c, float *g, size_t n);
void eaw_tlog_avx2(const float *c, float *g, size_t n);
void eaw_tlog_avx512(const float *c, float *g, size_t n);

/* MXCSR with FTZ and DAZ set for the calling thread (x86); returns the old value. */
unsigned eaw_fp_enter(void);
void eaw_fp_leave(unsigned old);

/* The fast algorithm's level loop (atrous_fast.c), with the row kernel of one ISA. */
eaw_result eaw_atrous_fast_run(eaw_job *job, eaw_row_fn row, eaw_tlog_fn tlog);

/* Whether this CPU can run isa (cpu.c); AUTO, REFERENCE and SCALAR always can. */
int eaw_isa_supported(eaw_isa isa);

#endif
