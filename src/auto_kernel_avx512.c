/* auto_kernel_avx512.c: the auto-mode row kernel (auto_kernel.h) compiled for AVX-512F/DQ. */
#include <immintrin.h>

#define VW 16
typedef __m512 vf;
#define V_SET1(x) _mm512_set1_ps(x)
#define V_LOAD(p) _mm512_loadu_ps(p)
#define V_STORE(p, v) _mm512_storeu_ps((p), (v))
#define V_FMA(a, b, c) _mm512_fmadd_ps((a), (b), (c))
#define V_FNMA(a, b, c) _mm512_fnmadd_ps((a), (b), (c))
#define V_MAX(a, c) _mm512_max_ps((a), (c))
/* t - floor(t), exact; scalef floors its exponent itself and, under FTZ, gives the AVX2
 * kernel's bits (as in atrous_avx512.c). */
#define V_FRAC(t) _mm512_reduce_ps((t), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)
#define V_SCALE(p, n) _mm512_scalef_ps((p), (n))
#define V_LOAD_PART(p, lo, hi)                                                                     \
    _mm512_maskz_loadu_ps((__mmask16)(((1u << (hi)) - 1u) & ~((1u << (lo)) - 1u)), (p))
#define ROW_FN eaw_auto_row_avx512
#define ALPHA_FN eaw_auto_alpha_avx512
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"
