/* auto_filter_avx512.c: auto mode's run (auto_filter.h) compiled for AVX-512 (with BW). */
#define AUTO_FILTER_FN eaw_auto_filter_avx512
#include "auto_filter.h"
