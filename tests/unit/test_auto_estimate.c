/* test_auto_estimate.c: eaw_auto_var_moments (auto mode's variance estimate without a variance
 * AOV: moments of a guided high-pass, capped per tile) against a plain double loop of its
 * documented rule (auto.h) with libm exp, on sizes from 1x1 to wider than a column block and
 * taller than a tile, invalid pixels carrying NaN, edges in the guides, a large mean, each choice
 * of guides, and threads 1-3; then the properties it is for, on noise of known sigma: flat
 * noise, a smooth gradient (which the plain 5x5 moments took for noise) and a highlight. */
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

/* The guide similarity of p and q by the rule: exp(-e), 0 below 2^-126 (the estimator's exp2
 * flushes what no float sum could notice). */
static double guide_w(const float *const nrm[3], const float *const pos[3], const float *ipfoot,
                      size_t p, size_t q)
{
    double e = guide_e(nrm, pos, ipfoot, p, q);
    return e * 1.4426950408889634 > 126 ? 0 : exp(-e);
}

/* The high-pass of auto.h at p: r = l(p) minus the 3x3 binomial mean (centre 1/4, neighbours
 * h_q w(p, q)), r^2 into *r2 and its gain on unit white noise, (1 - c_p)^2 + sum c_q^2 with
 * the normalised weights c, into *g; both 0 where p is not valid. */
static void ref_highpass(const float *lum, const float *valid, const float *const nrm[3],
                         const float *const pos[3], const float *ipfoot, int w, int h, int x, int y,
                         double *r2, double *g)
{
    size_t p = (size_t)y * w + x;
    *r2 = *g = 0;
    if (!valid[p]) return;
    double c[9], v[9];
    int k = 0;
    c[k] = 0.25;
    v[k++] = lum[p];
    for (int qy = y - 1; qy <= y + 1; qy++)
        for (int qx = x - 1; qx <= x + 1; qx++) {
            if (qx < 0 || qy < 0 || qx >= w || qy >= h || (qx == x && qy == y)) continue;
            size_t q = (size_t)qy * w + qx;
            if (!valid[q]) continue;
            double hq = (qx != x && qy != y) ? 1.0 / 16 : 1.0 / 8;
            c[k] = hq * guide_w(nrm, pos, ipfoot, p, q);
            v[k++] = lum[q];
        }
    double sw = 0, sv = 0;
    for (int i = 0; i < k; i++)
        sw += c[i], sv += c[i] * v[i];
    double r = lum[p] - sv / sw, gg = (1 - c[0] / sw) * (1 - c[0] / sw);
    for (int i = 1; i < k; i++)
        gg += (c[i] / sw) * (c[i] / sw);
    *r2 = r * r;
    *g = gg;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The whole rule of auto.h (the cap's quantile over the pixels at even x and y) into ref (and, when
 * den is not NULL, the 5x5 sum of k g per pixel, so that the test can leave out pixels at the
 * threshold); capped 0: without the tile cap. */
static void ref_var(const float *lum, const float *valid, const float *const nrm[3],
                    const float *const pos[3], const float *ipfoot, int w, int h, int capped,
                    double *ref, double *den)
{
    size_t n = (size_t)w * h;
    double *r2 = malloc(n * sizeof *r2), *g = malloc(n * sizeof *g);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            ref_highpass(lum, valid, nrm, pos, ipfoot, w, h, x, y, &r2[(size_t)y * w + x],
                         &g[(size_t)y * w + x]);
    const int T = EAW_AUTO_VAR_TILE, tw = (w + T - 1) / T, th = (h + T - 1) / T;
    double *cap = malloc((size_t)tw * th * sizeof *cap), *buf = malloc((size_t)T * T * 8);
    for (int t = 0; t < tw * th; t++) {
        int m = 0;
        for (int y = t / tw * T; y < (t / tw + 1) * T && y < h; y += 2)
            for (int x = t % tw * T; x < (t % tw + 1) * T && x < w; x += 2)
                if (g[(size_t)y * w + x] > 0)
                    buf[m++] = r2[(size_t)y * w + x] / g[(size_t)y * w + x];
        qsort(buf, (size_t)m, sizeof *buf, cmp_double);
        /* Phi^-1(0.95)^2: the 0.9 quantile of chi-square with 1 degree of freedom. */
        const double q90 = 1.6448536269514722 * 1.6448536269514722;
        cap[t] = capped && m >= T / 4 ? EAW_AUTO_VAR_CAP / q90 * buf[(int)(0.9 * (m - 1) + 0.5)]
                                      : INFINITY;
    }
    static const double k[5] = {1, 4, 6, 4, 1};
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double a = 0, b = 0;
            for (int qy = y - 2; qy <= y + 2; qy++)
                for (int qx = x - 2; qx <= x + 2; qx++) {
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    size_t q = (size_t)qy * w + qx;
                    a += k[qx - x + 2] * k[qy - y + 2] * r2[q];
                    b += k[qx - x + 2] * k[qy - y + 2] * g[q];
                }
            size_t p = (size_t)y * w + x;
            double v = b > 1e-6 ? a / b : 0, c = cap[(y / T) * tw + x / T];
            ref[p] = valid[p] ? (v < c ? v : c) : 0;
            if (den) den[p] = b;
        }
    free(r2);
    free(g);
    free(cap);
    free(buf);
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
    CHECK(eaw_auto_var_moments(lum, valid, np, pp, pp ? ip : NULL, w, h, 1, var) == EAW_OK);
    double *ref = malloc(n * sizeof *ref), *den = malloc(n * sizeof *den);
    ref_var(lum, valid, np, pp, pp ? ip : NULL, w, h, 1, ref, den);
    double worst = 0;
    int skipped = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            double r = ref[i];
            if (!valid[i]) {
                CHECK(var[i] == 0.0f);
                continue;
            }
            if (den[i] > 0.5e-6 && den[i] < 2e-6) {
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
    free(ref);
    free(den);
    for (int t = 2; t <= 3; t++) {
        CHECK(eaw_auto_var_moments(lum, valid, np, pp, pp ? ip : NULL, w, h, t, v2) == EAW_OK);
        CHECK(memcmp(var, v2, n * sizeof *var) == 0);
    }
    /* Every ISA's copy of the row loop this CPU runs: the same bits (auto_moments.h); with the
     * caller's scratch too, whatever it held (NaN bytes). */
    static const eaw_isa isas[] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    float *scratch = malloc(2 * n * sizeof *scratch);
    for (int k = 0; k < 3; k++) {
        if (!eaw_isa_supported(isas[k])) continue;
        CHECK(eaw_auto_var_moments_isa(lum, valid, np, pp, pp ? ip : NULL, w, h, 2, isas[k], v2,
                                       NULL) == EAW_OK);
        CHECK(memcmp(var, v2, n * sizeof *var) == 0);
        memset(scratch, 0xff, 2 * n * sizeof *scratch);
        CHECK(eaw_auto_var_moments_isa(lum, valid, np, pp, pp ? ip : NULL, w, h, 2, isas[k], v2,
                                       scratch) == EAW_OK);
        CHECK(memcmp(var, v2, n * sizeof *var) == 0);
    }
    free(scratch);
    printf("%4dx%-4d mean %-6g invalid %.2f guides %d: max rel %.3g (%d at the threshold)\n", w, h,
           mean, pinv, guides, worst, skipped);
    free(lum);
    free(valid);
    free(ip);
    free(var);
    free(v2);
    free(g);
}

/* The plain 5x5 moments (the rule before the high-pass) without guides, in double: the weighted
 * variance with the unbiased correction, here with unit weights. */
static double old_moments(const float *lum, int w, int h, int x, int y)
{
    double s1 = 0, s2 = 0;
    int k = 0;
    for (int qy = y - 2; qy <= y + 2; qy++)
        for (int qx = x - 2; qx <= x + 2; qx++) {
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            double v = lum[(size_t)qy * w + qx];
            s1 += v, s2 += v * v, k++;
        }
    return k > 1 ? (s2 - s1 * s1 / k) / (k - 1) : 0;
}

/* Noise of known sigma on a flat value, then on a smooth gradient, with flat guides (normal
 * (0, 0, 1), a plane of positions 0.01 apart, so the guide weights are 0.61 to 0.78): the mean
 * estimate is within 10% of sigma^2 both times, where the plain 5x5 moments count the gradient's
 * own spread 2 (a^2 + b^2) as noise. */
static void test_known_sigma(void)
{
    enum { W = 256, H = 256 };
    const size_t n = (size_t)W * H;
    const double sigma = 0.05, slope[2][2] = {{0, 0}, {0.05, 0.03}};
    float *lum = malloc(n * 4), *valid = malloc(n * 4), *ip = malloc(n * 4), *var = malloc(n * 4),
          *g = malloc(6 * n * 4);
    const float *nrm[3] = {g, g + n, g + 2 * n}, *pos[3] = {g + 3 * n, g + 4 * n, g + 5 * n};
    for (int c = 0; c < 2; c++) {
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                size_t i = (size_t)y * W + x;
                lum[i] = (float)(0.5 + slope[c][0] * x + slope[c][1] * y + sigma * nrand());
                valid[i] = 1;
                ip[i] = 1e4f;
                g[i] = g[n + i] = 0;
                g[2 * n + i] = 1;
                g[3 * n + i] = 0.01f * x;
                g[4 * n + i] = 0.01f * y;
                g[5 * n + i] = 0;
            }
        CHECK(eaw_auto_var_moments(lum, valid, nrm, pos, ip, W, H, 2, var) == EAW_OK);
        double m = 0, mo = 0;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                m += var[(size_t)y * W + x];
                mo += old_moments(lum, W, H, x, y);
            }
        m /= n, mo /= n;
        const double s2 = sigma * sigma;
        printf("noise sigma^2 %g, gradient (%g, %g): mean estimate %.6g (%.3f x), plain 5x5 "
               "moments %.6g (%.3f x)\n",
               s2, slope[c][0], slope[c][1], m, m / s2, mo, mo / s2);
        CHECK(fabs(m / s2 - 1) < 0.10);
        if (c) CHECK(mo / s2 > 2.5); /* what the high-pass is for: the ramp adds 3.4 sigma^2 */
    }
    free(lum), free(valid), free(ip), free(var), free(g);
}

/* A highlight 100 sigma above flat noise (a 4x4 square the guides do not see): the high-pass
 * moments next to it are many times sigma^2 (uncapped rule, in double), and the tile cap holds
 * the estimate to about EAW_AUTO_VAR_CAP sigma^2: for Gaussian noise r^2 / g is sigma^2 times a
 * chi-square with 1 degree of freedom, whose 0.9 quantile the cap divides by. */
static void test_highlight_cap(void)
{
    enum { W = 128, H = 128 };
    const size_t n = (size_t)W * H;
    const double sigma = 0.05, s2 = sigma * sigma;
    float *lum = malloc(n * 4), *valid = malloc(n * 4), *var = malloc(n * 4);
    double *unc = malloc(n * 8);
    for (size_t i = 0; i < n; i++) {
        int x = (int)(i % W), y = (int)(i / W);
        int lit = x >= 30 && x < 34 && y >= 30 && y < 34;
        lum[i] = (float)(0.5 + (lit ? 100 * sigma : 0) + sigma * nrand());
        valid[i] = 1;
    }
    CHECK(eaw_auto_var_moments(lum, valid, NULL, NULL, NULL, W, H, 1, var) == EAW_OK);
    /* The capped rule itself, in double, where the cap binds. */
    ref_var(lum, valid, NULL, NULL, NULL, W, H, 1, unc, NULL);
    double worst = 0;
    for (size_t i = 0; i < n; i++)
        worst = fmax(worst, fabs(var[i] - unc[i]) / unc[i]);
    CHECK(worst <= 1e-4);
    ref_var(lum, valid, NULL, NULL, NULL, W, H, 0, unc, NULL);
    double vmax = 0, umax = 0;
    for (int y = 24; y < 40; y++)
        for (int x = 24; x < 40; x++) {
            size_t i = (size_t)y * W + x;
            if (var[i] > vmax) vmax = var[i];
            if (unc[i] > umax) umax = unc[i];
        }
    printf("highlight: estimate at most %.3f sigma^2 (cap %g), uncapped %.1f sigma^2\n", vmax / s2,
           EAW_AUTO_VAR_CAP, umax / s2);
    CHECK(umax / s2 > 100);
    CHECK(vmax / s2 > 0.8 * EAW_AUTO_VAR_CAP && vmax / s2 < 1.2 * EAW_AUTO_VAR_CAP);
    free(lum), free(valid), free(var), free(unc);
}

int main(void)
{
    static const int sz[][2] = {{1, 1}, {2, 3},   {5, 5},   {7, 1},
                                {1, 9}, {37, 23}, {600, 9}, {150, 131}};
    for (size_t s = 0; s < sizeof sz / sizeof sz[0]; s++)
        for (int guides = 0; guides < 4; guides++) {
            run_case(sz[s][0], sz[s][1], 0.5, 0.15, guides);
            run_case(sz[s][0], sz[s][1], 1e3, 0.0, guides);
        }
    run_case(300, 40, 20, 0.6, 3);
    test_known_sigma();
    test_highlight_cap();

    /* A valid pixel whose neighbours are all invalid has no spread to measure: 0. */
    float lum[9] = {NAN, NAN, NAN, NAN, 3, NAN, NAN, NAN, NAN},
          valid[9] = {0, 0, 0, 0, 1, 0, 0, 0, 0};
    float var[9];
    CHECK(eaw_auto_var_moments(lum, valid, NULL, NULL, NULL, 3, 3, 2, var) == EAW_OK);
    for (int i = 0; i < 9; i++)
        CHECK(var[i] == 0.0f);
    /* An overflowed luminance (+inf, valid) leaves no NaN or infinity behind: the level kernel
     * is built with finite math. */
    {
        float li[81], vi[81], ri[81];
        for (int i = 0; i < 81; i++)
            li[i] = (float)(0.5 + 0.05 * nrand()), vi[i] = 1;
        li[40] = li[41] = INFINITY;
        CHECK(eaw_auto_var_moments(li, vi, NULL, NULL, NULL, 9, 9, 1, ri) == EAW_OK);
        int fin = 1;
        for (int i = 0; i < 81; i++)
            fin &= isfinite(ri[i]) && ri[i] >= 0;
        CHECK(fin);
    }
    /* Two valid pixels 0 and 2, by hand: at each, S = 1/4 + 1/8, r = (1/8) 2 / S = 2/3 and
     * g = 2 (1/8)^2 / S^2 = 2/9, so var = (4/9) / (2/9) = 2, the unbiased variance of {0, 2}. */
    float l2[2] = {0, 2}, v2[2] = {1, 1}, r2[2];
    CHECK(eaw_auto_var_moments(l2, v2, NULL, NULL, NULL, 2, 1, 1, r2) == EAW_OK);
    CHECK_NEAR(r2[0], 2.0, 1e-6);
    CHECK_NEAR(r2[1], 2.0, 1e-6);
    CHECK_DONE();
}
