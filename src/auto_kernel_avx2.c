/* auto_kernel_avx2.c: the auto-mode row kernel (auto_kernel.h) compiled for AVX2 + FMA. */
#include "vec_avx2.h"

#define ROW_FN eaw_auto_row_avx2
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"
