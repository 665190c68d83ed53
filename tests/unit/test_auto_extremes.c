/* test_auto_extremes.c: auto mode gives finite output from finite input at the extremes of
 * float, on every ISA: colours at and near ±FLT_MAX (constant and random fields, with and
 * without albedo), an illumination that overflows in the demodulation, albedo that is not
 * finite, and fireflies of every magnitude without a variance AOV (each clamped, none spread). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "atrous_internal.h"
#include "auto.h"
#include "check.h"
#include "eaw.h"
#include "testrand.h"

enum { W = 40, H = 32, N = W * H };

static float col[3][N], alb[3][N], nrm[3][N], pos[3][N], var[N], out[3][N];

static const eaw_isa isas[] = {EAW_ISA_REFERENCE, EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
static const char *const isa_names[] = {"reference", "scalar", "avx2", "avx512"};

/* Filters in auto mode at isa; guides and albedo and variance as asked. */
static eaw_result run(eaw_isa isa, int with_albedo, int with_guides, int with_var)
{
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = W;
    f.height = H;
    for (int c = 0; c < 3; c++) {
        f.color[c] = col[c];
        if (with_albedo) f.albedo[c] = alb[c];
        if (with_guides) f.normal[c] = nrm[c], f.position[c] = pos[c];
    }
    if (with_var) f.variance = var;
    float *o[3] = {out[0], out[1], out[2]};
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    p.isa = isa;
    p.threads = 2;
    p.force_albedo = 1; /* the random scenes' albedo does not explain their colour */
    return eaw_filter(&f, o, &p, NULL);
}

static int count_nonfinite(void)
{
    int k = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++)
            k += !isfinite(out[c][i]);
    return k;
}

static void fill_scene(uint64_t *s, float lo, float hi)
{
    for (int i = 0; i < N; i++) {
        int x = i % W, y = i / W;
        for (int c = 0; c < 3; c++) {
            const float u = (float)test_urand(s);
            col[c][i] = lo * (1 - u) + hi * u; /* hi - lo would overflow */
            alb[c][i] = 0.2f + 0.6f * (float)test_urand(s);
        }
        nrm[0][i] = 0, nrm[1][i] = 0, nrm[2][i] = 1;
        pos[0][i] = (float)x, pos[1][i] = (float)y, pos[2][i] = x < W / 2 ? 0.0f : 5.0f;
        var[i] = 0.01f;
    }
}

int main(void)
{
    uint64_t s = 12345;
    for (size_t k = 0; k < sizeof isas / sizeof isas[0]; k++) {
        const eaw_isa isa = isas[k];
        if (isa != EAW_ISA_REFERENCE && !eaw_isa_supported(isa)) continue;
        printf("%s\n", isa_names[k]);

        /* A constant field at ±FLT_MAX stays itself (within 1e-6), with and without albedo. */
        for (int sign = -1; sign <= 1; sign += 2)
            for (int a = 0; a <= 1; a++) {
                fill_scene(&s, 0, 1);
                for (int c = 0; c < 3; c++)
                    for (int i = 0; i < N; i++)
                        col[c][i] = (float)sign * FLT_MAX, alb[c][i] = 1.0f;
                CHECK(run(isa, a, 1, 1) == EAW_OK);
                CHECK(count_nonfinite() == 0);
                int far = 0;
                for (int c = 0; c < 3; c++)
                    for (int i = 0; i < N; i++)
                        far += !(fabs(out[c][i] / ((double)sign * FLT_MAX) - 1) <= 1e-6);
                CHECK(far == 0);
            }

        /* Random fields over ±FLT_MAX and ±FLT_MAX / 2: finite everywhere, every configuration. */
        for (int a = 0; a <= 1; a++)
            for (int g = 0; g <= 1; g++)
                for (int v = 0; v <= 1; v++)
                    for (int half = 0; half <= 1; half++) {
                        const float m = half ? FLT_MAX / 2 : FLT_MAX;
                        fill_scene(&s, -m, m);
                        CHECK(run(isa, a, g, v) == EAW_OK);
                        const int bad = count_nonfinite();
                        if (bad)
                            printf("  random field +-%g, albedo %d, guides %d, variance %d: %d"
                                   " non-finite\n",
                                   m, a, g, v, bad);
                        CHECK(bad == 0);
                    }

        /* An illumination that overflows (1e37 over an albedo of 0.02) keeps its colour, and no
         * NaN spreads from it; an albedo of Inf or NaN keeps that pixel's colour too. */
        fill_scene(&s, 0.1f, 1);
        const int p = 12 * W + 20, q = 20 * W + 8, r = 5 * W + 30;
        for (int c = 0; c < 3; c++) {
            alb[c][p] = 0.02f;
            col[c][p] = 1e37f;
            alb[c][q] = INFINITY;
            alb[c][r] = NAN;
        }
        CHECK(run(isa, 1, 1, 1) == EAW_OK);
        CHECK(count_nonfinite() == 0);
        for (int c = 0; c < 3; c++) {
            CHECK(out[c][p] == col[c][p]);
            CHECK(out[c][q] == col[c][q]);
            CHECK(out[c][r] == col[c][r]);
        }

        /* A firefly of any magnitude, without a variance AOV (the moments estimate, whose
         * squares once overflowed between 5e19 and 1e20): clamped, and its neighbours stay
         * within a small multiple of the image's range. */
        static const float mags[] = {1e3f, 1e19f, 2e19f, 5e19f, 1e20f, 1e21f, 1e30f, 1e37f, 3e38f};
        for (size_t m = 0; m < sizeof mags / sizeof mags[0]; m++) {
            fill_scene(&s, 0.1f, 1);
            for (int c = 0; c < 3; c++)
                col[c][p] = mags[m];
            CHECK(run(isa, 1, 1, 0) == EAW_OK);
            CHECK(count_nonfinite() == 0);
            /* 3e38 over its albedo overflows: that pixel keeps its colour (above). */
            float top = 0;
            for (int c = 0; c < 3; c++)
                for (int i = 0; i < N; i++)
                    if (i != p || mags[m] < 1e38f) top = out[c][i] > top ? out[c][i] : top;
            if (!(top < 100)) printf("  firefly %g: largest output %g\n", mags[m], top);
            CHECK(top < 100);
        }
    }
    CHECK_DONE();
}
