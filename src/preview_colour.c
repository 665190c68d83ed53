/* preview_colour.c: the false-colour scale of the error pictures (eaw_error_colour). */
/* In C, apart from preview.cpp, so that callers of the scale need no OpenImageIO module. */
#include <math.h>

#include "preview.h"

/* Matplotlib's "magma" at five stops (van der Walt and Smith, 2015), perceptually uniform and
 * readable in greyscale; linear interpolation between stops in 8-bit sRGB. */
static const double MAGMA[5][3] = {{0.001462, 0.000466, 0.013866},
                                   {0.316654, 0.071690, 0.485380},
                                   {0.716387, 0.214982, 0.474720},
                                   {0.986700, 0.535582, 0.382210},
                                   {0.987053, 0.991438, 0.749504}};

void eaw_error_colour(double t, unsigned char rgb[3])
{
    if (!isfinite(t)) {
        rgb[0] = EAW_NONFINITE_R, rgb[1] = EAW_NONFINITE_G, rgb[2] = EAW_NONFINITE_B;
        return;
    }
    t = fmin(1.0, fmax(0.0, t));
    double s = t * 4;
    int i = s < 3 ? (int)s : 3;
    double f = s - i;
    for (int c = 0; c < 3; c++) {
        double v = MAGMA[i][c] + f * (MAGMA[i + 1][c] - MAGMA[i][c]);
        rgb[c] = (unsigned char)lround(v * 255.0);
    }
}
