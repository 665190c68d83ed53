/* auto_kernel_avx2.c: the auto-mode level kernel (auto_kernel.h) compiled for avx2 (ISA flags from
 * the Makefile). */
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"

long long eaw_auto_level_avx2(const eaw_auto_level *L)
{
    return level_impl(L);
}
