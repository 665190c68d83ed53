/* auto_kernel_avx512.c: the auto-mode level kernel (auto_kernel.h) compiled for avx512 (ISA flags
 * from the Makefile). */
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"

long long eaw_auto_level_avx512(const eaw_auto_level *L)
{
    return level_impl(L);
}
