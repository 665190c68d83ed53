/* auto_filter_avx2.c: auto mode's run (auto_filter.h) compiled for AVX2 and FMA. */
#define AUTO_FILTER_FN eaw_auto_filter_avx2
#include "auto_filter.h"
