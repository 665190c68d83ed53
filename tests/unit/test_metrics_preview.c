/* test_metrics_preview.c: the error colour scale and the display transforms of preview.cpp. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "metrics.h"
#include "preview.h"

#define BLENDER_OCIO "/usr/share/blender/datafiles/colormanagement/config.ocio"

static void test_scale(void)
{
    unsigned char c[3], prev[3];
    /* matplotlib magma at 0 and 1, in 8 bits */
    eaw_error_colour(0.0, c);
    CHECK(c[0] == 0 && c[1] == 0 && c[2] == 4);
    eaw_error_colour(1.0, c);
    CHECK(c[0] == 252 && c[1] == 253 && c[2] == 191);
    eaw_error_colour(7.0, c); /* above the scale: clamped to the hottest */
    CHECK(c[0] == 252 && c[1] == 253 && c[2] == 191);
    eaw_error_colour(NAN, c);
    CHECK(c[0] == EAW_NONFINITE_R && c[1] == EAW_NONFINITE_G && c[2] == EAW_NONFINITE_B);
    /* brighter all the way up (Rec. 709 luma), so the hottest colour is the maximum */
    eaw_error_colour(0.0, prev);
    for (int i = 1; i <= 100; i++) {
        eaw_error_colour(i / 100.0, c);
        double a = 0.2126 * prev[0] + 0.7152 * prev[1] + 0.0722 * prev[2];
        double b = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        CHECK(b >= a);
        memcpy(prev, c, 3);
    }
}

static void test_builtin(void)
{
    eaw_display *d = NULL;
    char err[512] = "";
    unsetenv("OCIO");
    CHECK(eaw_display_open(NULL, NULL, NULL, &d, err, sizeof err) == EAW_OK && d);
    CHECK(strstr(eaw_display_describe(d), "built-in") != NULL);
    float r[4] = {0.0f, 0.18f, 1.0f, NAN}, g[4] = {0.5f, 2.0f, -1.0f, 0.0f}, b[4] = {0, 0, 0, 0};
    float o0[4], o1[4], o2[4];
    const float *in[3] = {r, g, b};
    float *out[3] = {o0, o1, o2};
    CHECK(eaw_display_apply(d, in, out, 4, err, sizeof err) == EAW_OK);
    CHECK_NEAR(o0[1], 0.461356, 1e-5); /* IEC 61966-2-1 at 0.18 */
    CHECK_NEAR(o0[2], 1.0, 1e-6);
    CHECK_NEAR(o0[3], 0.0, 0); /* NaN treated as 0 */
    CHECK_NEAR(o1[0], 0.735357, 1e-5);
    CHECK_NEAR(o1[1], 1.0, 1e-6);
    CHECK_NEAR(o1[2], 0.0, 0);
    eaw_display_close(d);
    /* Without a config only sRGB / Standard exist, and asking for more says what to do. */
    d = NULL;
    CHECK(eaw_display_open(NULL, "sRGB", "Filmic", &d, err, sizeof err) != EAW_OK && !d);
    CHECK(strstr(err, "--ocio") != NULL);
    CHECK(eaw_display_open(NULL, "sRGB", "Standard", &d, err, sizeof err) == EAW_OK);
    eaw_display_close(d);
}

static void test_blender(void)
{
    if (access(BLENDER_OCIO, R_OK) != 0) {
        printf("no %s: OCIO part skipped\n", BLENDER_OCIO);
        return;
    }
    eaw_display *d = NULL;
    char err[512] = "";
    CHECK(eaw_display_open(BLENDER_OCIO, "sRGB", "Bogus", &d, err, sizeof err) != EAW_OK);
    CHECK(strstr(err, "Filmic") != NULL); /* lists the views there are */
    CHECK(eaw_display_open(BLENDER_OCIO, "Nope", NULL, &d, err, sizeof err) != EAW_OK);
    CHECK(strstr(err, "sRGB") != NULL);
    /* Standard is the sRGB transfer function (Blender's config: a 1D LUT of it) */
    CHECK(eaw_display_open(BLENDER_OCIO, "sRGB", "Standard", &d, err, sizeof err) == EAW_OK);
    float v[3] = {0.05f, 0.18f, 0.8f}, o[3][3];
    const float *in[3] = {v, v, v};
    float *out[3] = {o[0], o[1], o[2]};
    CHECK(eaw_display_apply(d, in, out, 3, err, sizeof err) == EAW_OK);
    for (int i = 0; i < 3; i++)
        CHECK_NEAR(o[0][i], eaw_srgb_encode(v[i]), 2e-3);
    eaw_display_close(d);
    /* Filmic maps scene middle grey 0.18 to about display 0.5 and compresses highlights: 4
     * (two stops over 1) stays below white and above 1. */
    CHECK(eaw_display_open(BLENDER_OCIO, "sRGB", "Filmic", &d, err, sizeof err) == EAW_OK);
    float h[3] = {0.18f, 1.0f, 4.0f};
    const float *hin[3] = {h, h, h};
    CHECK(eaw_display_apply(d, hin, out, 3, err, sizeof err) == EAW_OK);
    CHECK_NEAR(o[0][0], 0.5, 0.01);
    CHECK(o[0][2] < 0.99f && o[0][2] > o[0][1] && o[0][1] > o[0][0]);
    CHECK(strstr(eaw_display_describe(d), "Filmic") != NULL);
    eaw_display_close(d);
}

int main(void)
{
    test_scale();
    test_builtin();
    test_blender();
    CHECK_DONE();
}
