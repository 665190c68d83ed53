/* cpu.c: run-time detection of the instruction sets the fast filter kernels can use. */
#include "atrous_internal.h"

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
