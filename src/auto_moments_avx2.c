/* auto_moments_avx2.c: the local-moments variance row loop (auto_moments.h) compiled for AVX2
 * (+FMA, which C11 does not contract). */
#define MOMENTS_ROW_FN eaw_auto_moments_row_avx2
#include "auto_moments.h"
