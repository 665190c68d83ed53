/* auto_footprint_avx2.c: the footprint row loop (auto_footprint.h) compiled for AVX2 (+FMA, which
 * C11 does not contract). */
#define FOOTPRINT_ROW_FN eaw_auto_footprint_row_avx2
#include "auto_footprint.h"
