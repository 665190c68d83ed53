/* vec_avx2.h: the vector vocabulary of the row kernels (atrous_kernel.h, auto_kernel.h) for
 * AVX2 + FMA (8 lanes). */
#ifndef EAW_VEC_AVX2_H
#define EAW_VEC_AVX2_H
#include <immintrin.h>

#define VW 8
typedef __m256 vf;
#define V_SET1(x) _mm256_set1_ps(x)
#define V_LOAD(p) _mm256_loadu_ps(p)
#define V_STORE(p, v) _mm256_storeu_ps((p), (v))
#define V_FMA(a, b, c) _mm256_fmadd_ps((a), (b), (c))
#define V_FNMA(a, b, c) _mm256_fnmadd_ps((a), (b), (c))
#define V_MAX(a, c) _mm256_max_ps((a), (c)) /* returns c where a is NaN */
#define V_FLOOR(t) _mm256_floor_ps(t)
/* p * 2^n through the exponent field: (n + 127) << 23 is 2^n, and 0.0 for n = -127. */
#define V_SCALE(p, n)                                                                              \
    ((p)*_mm256_castsi256_ps(                                                                      \
        _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23)))
/* Lanes lo <= l < hi (masked load: the other lanes' memory is not touched). */
static inline __m256 load_lanes(const float *p, int lo, int hi)
{
    const __m256i idx = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    __m256i m = _mm256_andnot_si256(_mm256_cmpgt_epi32(_mm256_set1_epi32(lo), idx),
                                    _mm256_cmpgt_epi32(_mm256_set1_epi32(hi), idx));
    return _mm256_maskload_ps(p, m);
}
#define V_LOAD_PART(p, lo, hi) load_lanes((p), (lo), (hi))
#endif
