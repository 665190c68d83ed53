/* atrous_avx2.c: the fast à-trous row kernel (atrous_kernel.h) compiled for AVX2 + FMA. */
#include "vec_avx2.h"

#define ROW_FN eaw_row_avx2
#define EXP2_FN eaw_exp2_avx2
#define TLOG_FN eaw_tlog_avx2
#include "atrous_kernel.h"
