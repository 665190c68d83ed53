/* auto_moments_avx512.c: the local-moments variance row loop (auto_moments.h) compiled for
 * AVX-512F/DQ/VL. */
#define MOMENTS_ROW_FN eaw_auto_moments_row_avx512
#include "auto_moments.h"
