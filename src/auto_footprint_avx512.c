/* auto_footprint_avx512.c: the footprint row loop (auto_footprint.h) compiled for AVX-512. */
#define FOOTPRINT_ROW_FN eaw_auto_footprint_row_avx512
#include "auto_footprint.h"
