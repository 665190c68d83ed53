/* atrous_internal.h: the validated filter job shared by eaw_filter's dispatch and its kernels. */
#ifndef EAW_ATROUS_INTERNAL_H
#define EAW_ATROUS_INTERNAL_H

#include "eaw.h"

/* One filter run after argument checking. A guide plane set is NULL when its term is off
 * (AOV absent or σ = INFINITY); then that term is not evaluated at all. */
typedef struct eaw_job {
    int width, height, levels, threads; /* threads >= 1 */
    const float *const *color;          /* the frame's three colour planes */
    const float *const *normal;         /* the frame's normal planes; NULL when the term is off */
    const float *const *position;       /* the frame's position planes; NULL when the term is off */
    int use_color;                      /* 0 when σ_c = INFINITY */
    double sigma_c, sigma_n, sigma_p;
    float *const *out;
} eaw_job;

/* The literal reference loop (atrous.c). */
eaw_result eaw_atrous_reference(const eaw_job *job);

/* The fast algorithm, one entry per instruction set (atrous_fast.c, _avx2.c, _avx512.c). */
eaw_result eaw_atrous_fast_scalar(const eaw_job *job);
eaw_result eaw_atrous_fast_avx2(const eaw_job *job);
eaw_result eaw_atrous_fast_avx512(const eaw_job *job);

/* Whether this CPU can run isa (cpu.c); EAW_ISA_AUTO and REFERENCE/SCALAR always can. */
int eaw_isa_supported(eaw_isa isa);

#endif
