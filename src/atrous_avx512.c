/* atrous_avx512.c: the fast à-trous row kernel (atrous_kernel.h) compiled for AVX-512F. */
#include "vec_avx512.h"

#define ROW_FN eaw_row_avx512
#define EXP2_FN eaw_exp2_avx512
#define TLOG_FN eaw_tlog_avx512
#include "atrous_kernel.h"
