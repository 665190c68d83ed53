/* cpu.c: run-time detection of the instruction sets the fast filter kernels can use, and
 * their floating-point mode. */
#include "atrous_internal.h"

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

/* FTZ (bit 15) and DAZ (bit 6) of MXCSR: the fast kernels' weights below 2^-126 become 0
 * instead of denormals, each of which would cost a microcode assist. */
#define MXCSR_FTZ_DAZ 0x8040u

unsigned eaw_fp_enter(void)
{
#if defined(__SSE__)
    unsigned old = _mm_getcsr();
    _mm_setcsr(old | MXCSR_FTZ_DAZ);
    return old;
#else
    return 0;
#endif
}

void eaw_fp_leave(unsigned old)
{
#if defined(__SSE__)
    _mm_setcsr(old);
#else
    (void)old;
#endif
}

int eaw_isa_supported(eaw_isa isa)
{
    switch (isa) {
    case EAW_ISA_AUTO:
    case EAW_ISA_REFERENCE:
    case EAW_ISA_SCALAR:
        return 1;
#if defined(__x86_64__) || defined(__i386__)
    case EAW_ISA_AVX2:
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case EAW_ISA_AVX512:
        /* atrous_avx512.c is compiled with -mavx512f -mavx512dq -mavx512vl (Makefile). */
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2") &&
               __builtin_cpu_supports("fma");
#endif
    default:
        return 0;
    }
}

eaw_isa eaw_isa_detect(void)
{
    if (eaw_isa_supported(EAW_ISA_AVX512)) return EAW_ISA_AVX512;
    if (eaw_isa_supported(EAW_ISA_AVX2)) return EAW_ISA_AVX2;
    return EAW_ISA_SCALAR;
}
