/* vec_avx512.h: the vector vocabulary of the row kernels (atrous_kernel.h, auto_kernel.h) for
 * AVX-512F/DQ (16 lanes). */
#ifndef EAW_VEC_AVX512_H
#define EAW_VEC_AVX512_H
#include <immintrin.h>

#define VW 16
typedef __m512 vf;
#define V_SET1(x) _mm512_set1_ps(x)
#define V_LOAD(p) _mm512_loadu_ps(p)
#define V_STORE(p, v) _mm512_storeu_ps((p), (v))
#define V_FMA(a, b, c) _mm512_fmadd_ps((a), (b), (c))
#define V_FNMA(a, b, c) _mm512_fnmadd_ps((a), (b), (c))
#define V_MAX(a, c) _mm512_max_ps((a), (c)) /* returns c where a is NaN */
/* t - floor(t), exact (AVX512DQ vreduceps); scalef below floors its exponent itself. */
#define V_FRAC(t) _mm512_reduce_ps((t), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)
/* p * 2^floor(n); a result below 2^-126 is flushed to 0 under FTZ, exactly as the AVX2
 * kernel's exponent-field construction gives, so both kernels produce the same bits. */
#define V_SCALE(p, n) _mm512_scalef_ps((p), (n))
/* Lanes lo <= l < hi (masked load: the other lanes' memory is not touched). */
#define V_LOAD_PART(p, lo, hi)                                                                     \
    _mm512_maskz_loadu_ps((__mmask16)(((1u << (hi)) - 1u) & ~((1u << (lo)) - 1u)), (p))
#endif
