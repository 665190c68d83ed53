/* auto_kernel_avx512.c: the auto-mode row kernel (auto_kernel.h) compiled for AVX-512F/DQ. */
#include "vec_avx512.h"

#define ROW_FN eaw_auto_row_avx512
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"
