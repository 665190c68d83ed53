/* auto_kernel.c: the auto-mode level kernel (auto_kernel.h) compiled for scalar (baseline x86-64).
 */
#define EAW_AUTO_KERNEL_IMPL
#include "auto_kernel.h"

long long eaw_auto_level_scalar(const eaw_auto_level *L)
{
    return level_impl(L);
}
