/* test_auto_estimate.c: eaw_auto_var_moments (auto mode's local-moments variance) against a plain
 * double loop of its documented rule (auto.h) with libm exp, on sizes from 1x1 to wider than
 * a column block, invalid pixels carrying NaN, edges in the guides, a large mean, each choice
 * of guides, and threads 1-3. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "atrous_internal.h"
#include "auto.h"
#include "check.h"
#include "testrand.h"

static uint64_t rng = 0x9e3779b97f4a7c15ull;

static double urand(void)
{
    return test_urand(&rng);
}

static double nrand(void)
{
    double u = urand() + 1e-12, v = urand();
    return sqrt(-2 * log(u)) * cos(6.283185307179586 * v);
}

/* The exponent of the guide similarity of p and q, exp(-e), by the rule in double. */
static double guide_e(const float *const nrm[3], const float *const pos[3], const float *ipfoot,
                      size_t p, size_t q)
{
    double e = 0;
    for (int c = 0; c < 3 && nrm; c++) {
        double d = (double)nrm[c][p] - nrm[c][q];
        e += d * d / ((double)EAW_AUTO_MOMENTS_SIGMA_N * EAW_AUTO_MOMENTS_SIGMA_N);
    }
    for (int c = 0; c < 3 && pos; c++) {
        double d = (double)pos[c][p] - pos[c][q];
        e += d * d * ipfoot[p] / ((double)EAW_AUTO_MOMENTS_POS_SCALE * EAW_AUTO_MOMENTS_POS_SCALE);
    }
    return e;
}

/* The rule of auto.h: 5x5 window, weight valid[q] x exp(-(|dN|^2 / sn^2 + |dP|^2 ipfoot[p] /
 * ps^2)), unbiased reliability-weight correction, 0 where valid[p] is 0 or the denominator is
 * <= 1e-6. Also returns the denominator (so the test can leave out pixels at the threshold). */
static double ref_at(const float *lum, const float *valid, const float *const nrm[3],
                     const float *const pos[3], const float *ipfoot, int w, int h, int x, int y,
                     double *den_out)
{
    size_t p = (size_t)y * w + x;
    *den_out = 0;
    if (!valid[p]) return 0;
    /* The window's weights and values once, then the sums over them. */
    double wt[25], v[25];
    int k = 0;
    for (int qy = y - 2; qy <= y + 2; qy++)
        for (int qx = x - 2; qx <= x + 2; qx++) {
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            size_t q = (size_t)qy * w + qx;
            if (!valid[q]) continue;
            wt[k] = exp(-guide_e(nrm, pos, ipfoot, p, q));
            v[k++] = lum[q];
        }
    double sw = 0, sw2 = 0, s1 = 0;
    for (int i = 0; i < k; i++) {
        sw += wt[i];
        sw2 += wt[i] * wt[i];
        s1 += wt[i] * v[i];
    }
    double m = s1 / sw, den = sw - sw2 / sw;
    *den_out = den;
    /* Two-pass form of the same variance, so the reference itself has no cancellation. */
    double ss = 0;
    for (int i = 0; i < k; i++)
        ss += wt[i] * (v[i] - m) * (v[i] - m);
    return den > 1e-6 ? ss / den : 0;
}

/* One image: w x h, mean `mean`, noise sigma 1 with a step of 8 in luminance, normals and depth
 * across a vertical edge, a share `pinv` of invalid pixels holding NaN everywhere. */
static void run_case(int w, int h, double mean, double pinv, int guides)
{
    size_t n = (size_t)w * h;
    float *lum = malloc(n * sizeof *lum), *valid = malloc(n * sizeof *valid),
          *ip = malloc(n * sizeof *ip), *var = malloc(n * sizeof *var),
          *v2 = malloc(n * sizeof *v2), *g = malloc(6 * n * sizeof *g);
    const float *nrm[3] = {g, g + n, g + 2 * n}, *pos[3] = {g + 3 * n, g + 4 * n, g + 5 * n};
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            int side = x > w / 2;
            lum[i] = (float)(mean + 8 * (y > h / 3) + nrand());
            double a = side ? 0.9 : 0.1 * urand();
            g[i] = (float)sin(a);
            g[n + i] = (float)cos(a);
            g[2 * n + i] = (float)(0.05 * nrand());
            g[3 * n + i] = (float)(0.01 * x);
            g[4 * n + i] = (float)(0.01 * y);
            g[5 * n + i] = (float)(side ? 5.0 : 0.003 * nrand());
            ip[i] = (float)(1e4 * (0.5 + urand()));
            valid[i] = urand() >= pinv;
            if (!valid[i]) {
                lum[i] = NAN;
                for (int c = 0; c < 6; c++)
                    g[c * n + i] = NAN;
            }
        }
    const float *const *np = guides & 1 ? nrm : NULL, *const *pp = guides & 2 ? pos : NULL;
    eaw_auto_var_moments(lum, valid, np, pp, pp ? ip : NULL, w, h, 1, var);
    double worst = 0;
    int skipped = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            double den, r = ref_at(lum, valid, np, pp, ip, w, h, x, y, &den);
            if (!valid[i]) {
                CHECK(var[i] == 0.0f);
                continue;
            }
            if (den > 0.5e-6 && den < 2e-6) {
                skipped++; /* at the threshold either side is right */
                continue;
            }
            double e = fabs(var[i] - r) / (r > 0 ? r : 1);
            if (!(e <= 1e-4)) {
                fprintf(stderr, "%dx%d mean %g guides %d at (%d,%d): %.9g, reference %.9g\n", w, h,
                        mean, guides, x, y, var[i], r);
                CHECK(e <= 1e-4);
            }
            if (e > worst) worst = e;
        }
    for (int t = 2; t <= 3; t++) {
        eaw_auto_var_moments(lum, valid, np, pp, pp ? ip : NULL, w, h, t, v2);
        CHECK(memcmp(var, v2, n * sizeof *var) == 0);
    }
    /* Every ISA's copy of the row loop this CPU runs: the same bits (auto_moments.h). */
    static const eaw_isa isas[] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    for (int k = 0; k < 3; k++) {
        if (!eaw_isa_supported(isas[k])) continue;
        eaw_auto_var_moments_isa(lum, valid, np, pp, pp ? ip : NULL, w, h, 2, isas[k], v2);
        CHECK(memcmp(var, v2, n * sizeof *var) == 0);
    }
    printf("%4dx%-4d mean %-6g invalid %.2f guides %d: max rel %.3g (%d at the threshold)\n", w, h,
           mean, pinv, guides, worst, skipped);
    free(lum);
    free(valid);
    free(ip);
    free(var);
    free(v2);
    free(g);
}

int main(void)
{
    static const int sz[][2] = {{1, 1}, {2, 3}, {5, 5}, {7, 1}, {1, 9}, {37, 23}, {600, 9}};
    for (size_t s = 0; s < sizeof sz / sizeof sz[0]; s++)
        for (int guides = 0; guides < 4; guides++) {
            run_case(sz[s][0], sz[s][1], 0.5, 0.15, guides);
            run_case(sz[s][0], sz[s][1], 1e3, 0.0, guides);
        }
    run_case(300, 40, 20, 0.6, 3);

    /* A valid pixel whose neighbours are all invalid has no spread to measure: 0. */
    float lum[9] = {NAN, NAN, NAN, NAN, 3, NAN, NAN, NAN, NAN},
          valid[9] = {0, 0, 0, 0, 1, 0, 0, 0, 0};
    float var[9];
    eaw_auto_var_moments(lum, valid, NULL, NULL, NULL, 3, 3, 2, var);
    for (int i = 0; i < 9; i++)
        CHECK(var[i] == 0.0f);
    /* Two valid pixels 0 and 2 with weight 1: mean 1, unbiased variance (1 + 1) / (2 - 1) = 2. */
    float l2[2] = {0, 2}, v2[2] = {1, 1}, r2[2];
    eaw_auto_var_moments(l2, v2, NULL, NULL, NULL, 2, 1, 1, r2);
    CHECK_NEAR(r2[0], 2.0, 1e-6);
    CHECK_NEAR(r2[1], 2.0, 1e-6);
    CHECK_DONE();
}
