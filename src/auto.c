/* auto.c: EAW_MODE_AUTO's entry: the run of auto_filter.h for the kernel's ISA (this file holds
 * the baseline copy). */
#include "auto.h"

#include "atrous_internal.h"

#define AUTO_FILTER_FN eaw_auto_filter_sse2
#include "auto_filter.h"

eaw_result eaw_auto_filter(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                           eaw_report *report, eaw_workspace *ws)
{
    eaw_isa isa = params->isa == EAW_ISA_AUTO ? eaw_isa_detect() : params->isa;
#if defined(__x86_64__) || defined(__i386__)
    /* The AVX-512 copy is built with AVX-512BW as well (auto.part.mk). */
    if (isa == EAW_ISA_AVX512 && eaw_isa_supported(EAW_ISA_AVX512) &&
        __builtin_cpu_supports("avx512bw"))
        return eaw_auto_filter_avx512(frame, out, params, report, ws);
    if ((isa == EAW_ISA_AVX512 || isa == EAW_ISA_AVX2) && eaw_isa_supported(EAW_ISA_AVX2))
        return eaw_auto_filter_avx2(frame, out, params, report, ws);
#endif
    /* Scalar, the reference loop, and an ISA this CPU lacks (the copy reports EAW_ERR_ISA). */
    return eaw_auto_filter_sse2(frame, out, params, report, ws);
}
