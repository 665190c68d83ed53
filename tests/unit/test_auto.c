/* test_auto.c: EAW_MODE_AUTO: demodulation round trip, variance estimators on noise of known σ,
 * scale-free position term, background isolation, every skip against its non-skip path, and the
 * firefly clamp's bound. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "auto.h"
#include "check.h"
#include "testrand.h"
#include "eaw.h"

enum { W = 96, H = 80, N = W * H };

static uint64_t rng = 88172645463325252ull;

static double urand(void)
{
    return test_urand(&rng);
}

/* Standard normal deviate (Box-Muller). */
static double nrand(void)
{
    double u = urand(), v = urand();
    if (u < 1e-300) u = 1e-300;
    return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

/* A test scene: a floor (y < H/2) and a wall, normals and world positions of a box corner,
 * checkerboard albedo, smooth illumination plus Gaussian noise of deviation sigma. */
typedef struct scene {
    float col[3][N], nrm[3][N], pos[3][N], alb[3][N], var[N], bg[N];
} scene;

static void make_scene(scene *s, double sigma, double unit)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int i = y * W + x, floor_ = y >= H / 2;
            double px = x * 0.01, py = floor_ ? 0 : (H / 2 - y) * 0.01,
                   pz = floor_ ? (y - H / 2) * 0.01 : 0;
            s->pos[0][i] = (float)(px * unit);
            s->pos[1][i] = (float)(py * unit);
            s->pos[2][i] = (float)(pz * unit);
            s->nrm[0][i] = 0;
            s->nrm[1][i] = floor_ ? 1.0f : 0.0f;
            s->nrm[2][i] = floor_ ? 0.0f : 1.0f;
            double a = ((x / 8 + y / 8) % 2) ? 0.8 : 0.2;
            double light = floor_ ? 0.6 + 0.3 * x / W : 0.3 + 0.2 * y / H;
            for (int c = 0; c < 3; c++) {
                s->alb[c][i] = (float)(a * (1 - 0.1 * c));
                s->col[c][i] = (float)(light * s->alb[c][i] * (1 + sigma * nrand()));
            }
            s->var[i] = (float)(sigma * sigma * light * light * a * a);
            s->bg[i] = 0;
        }
}

static void frame_of(scene *s, eaw_frame *f, int aovs)
{
    memset(f, 0, sizeof *f);
    f->width = W;
    f->height = H;
    for (int c = 0; c < 3; c++) {
        f->color[c] = s->col[c];
        if (aovs) {
            f->normal[c] = s->nrm[c];
            f->position[c] = s->pos[c];
            f->albedo[c] = s->alb[c];
        }
    }
}

/* Auto mode's defaults (the library's eaw_params_default is literal). */
static eaw_params auto_params(void)
{
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    return p;
}

static float out0[3][N], out1[3][N];
static float *o0[3] = {out0[0], out0[1], out0[2]}, *o1[3] = {out1[0], out1[1], out1[2]};

static double maxdiff(void)
{
    double m = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++) {
            double d = fabs((double)out0[c][i] - out1[c][i]);
            if (!(d <= m)) m = d;
        }
    return m;
}

static scene sa, sb;

/* Constant illumination, noise-free: the demodulated image is flat, so the texture comes back
 * exactly (black texels keep their colour). With noise and black texels: nothing blows up. */
static void test_demod_round_trip(void)
{
    make_scene(&sa, 0, 1);
    for (int i = 0; i < N; i++)
        for (int c = 0; c < 3; c++) {
            if (i % 97 == 0) sa.alb[c][i] = 0; /* black texels */
            sa.col[c][i] = 0.7f * sa.alb[c][i];
        }
    eaw_frame f;
    frame_of(&sa, &f, 1);
    eaw_params p = auto_params();
    eaw_report rep;
    CHECK(eaw_filter(&f, o0, &p, &rep) == EAW_OK);
    CHECK(rep.used_albedo == 1);
    CHECK(rep.variance_source == 2);
    double worst = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++) {
            double d = fabs(out0[c][i] - sa.col[c][i]) / (sa.col[c][i] + 1e-30);
            if (sa.col[c][i] == 0) d = fabs(out0[c][i]);
            if (!(d <= worst)) worst = d;
        }
    printf("demodulation round trip: max relative error %.3g\n", worst);
    /* Float rounding only: each level's normalised sum of equal values is within a few ulps
     * (1.2e-7 each) of the value, over 5 levels and the multiply back. */
    CHECK(worst <= 2e-6);
    /* Noisy with black texels: no blow-up (every output finite and within the input's range). */
    make_scene(&sa, 0.3, 1);
    for (int i = 0; i < N; i += 13)
        for (int c = 0; c < 3; c++)
            sa.alb[c][i] = 0;
    frame_of(&sa, &f, 1);
    CHECK(eaw_filter(&f, o0, &p, NULL) == EAW_OK);
    float hi = 0, ohi = 0;
    int finite = 1;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++) {
            hi = fmaxf(hi, sa.col[c][i]);
            ohi = fmaxf(ohi, out0[c][i]);
            finite &= isfinite(out0[c][i]);
            if (sa.alb[c][i] == 0 && sa.alb[0][i] == 0) finite &= out0[c][i] == sa.col[c][i];
        }
    CHECK(finite && ohi <= hi);
}

/* Both estimators on a flat image with Gaussian noise of known σ: the mean estimate is within
 * 10% of σ^2. */
static void test_variance_estimators(void)
{
    static float lum[N], valid[N], var[N];
    const double sigma = 0.05;
    for (int i = 0; i < N; i++) {
        lum[i] = (float)(0.5 + sigma * nrand());
        valid[i] = 1;
    }
    eaw_auto_var_moments(lum, valid, NULL, NULL, NULL, W, H, 2, var);
    double m = 0;
    for (int i = 0; i < N; i++)
        m += var[i];
    m /= N;
    printf("local moments: mean variance %.6g, true %.6g\n", m, sigma * sigma);
    CHECK(fabs(m / (sigma * sigma) - 1) < 0.10);
    eaw_auto_var_mad(lum, valid, W, H, 2, var);
    m = 0;
    for (int i = 0; i < N; i++)
        m += var[i];
    m /= N;
    printf("tile MAD: mean variance %.6g, true %.6g\n", m, sigma * sigma);
    CHECK(fabs(m / (sigma * sigma) - 1) < 0.10);
    /* Through the filter: without a variance AOV the report names the estimator. */
    make_scene(&sa, 0.2, 1);
    eaw_frame f;
    frame_of(&sa, &f, 1);
    eaw_params p = auto_params();
    p.variance_estimator = 2;
    eaw_report rep;
    CHECK(eaw_filter(&f, o0, &p, &rep) == EAW_OK && rep.variance_source == 3);
}

/* σ_p follows the scene's units: positions x1000 give the same output. */
static void test_position_scale(void)
{
    make_scene(&sa, 0.2, 1);
    rng = 88172645463325252ull;
    make_scene(&sa, 0.2, 1);
    rng = 88172645463325252ull;
    make_scene(&sb, 0.2, 1000);
    eaw_frame fa, fb;
    frame_of(&sa, &fa, 1);
    frame_of(&sb, &fb, 1);
    eaw_params p = auto_params();
    eaw_report ra, rb;
    CHECK(eaw_filter(&fa, o0, &p, &ra) == EAW_OK);
    CHECK(eaw_filter(&fb, o1, &p, &rb) == EAW_OK);
    printf("footprint %g vs %g; max output difference %.3g\n", ra.position_footprint,
           rb.position_footprint, maxdiff());
    CHECK_NEAR(rb.position_footprint / ra.position_footprint, 1000, 1e-2);
    CHECK(maxdiff() <= 1e-5);
    /* The position term matters here: without it the floor/wall edge blurs differently. */
    fb.position[0] = fb.position[1] = fb.position[2] = NULL;
    fb.normal[0] = fb.normal[1] = fb.normal[2] = NULL;
    CHECK(eaw_filter(&fb, o1, &p, NULL) == EAW_OK);
    CHECK(maxdiff() > 1e-3);
}

/* Background never blends with geometry: background pixels keep their value, and the geometry's
 * output does not change whatever the background holds. */
static void test_background(void)
{
    rng = 1;
    make_scene(&sa, 0.2, 1);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            if (x > 2 * W / 3 && y < H / 2) sa.bg[y * W + x] = 1;
    eaw_frame f;
    frame_of(&sa, &f, 1);
    f.background = sa.bg;
    eaw_params p = auto_params();
    eaw_report rep;
    CHECK(eaw_filter(&f, o0, &p, &rep) == EAW_OK);
    int same = 1;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++)
            if (sa.bg[i] && out0[c][i] != sa.col[c][i]) same = 0;
    CHECK(same);
    CHECK(rep.pixels_background == (long long)(W - 2 * W / 3 - 1) * (H / 2));
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++)
            if (sa.bg[i]) sa.col[c][i] = 100.0f * (float)urand();
    CHECK(eaw_filter(&f, o1, &p, NULL) == EAW_OK);
    double d = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++)
            if (!sa.bg[i]) d = fmax(d, fabs(out0[c][i] - out1[c][i]));
    CHECK(d == 0);
}

/* Each skip gives the non-skipping path's result: zero-variance pixels and tiles (exactly, and
 * tiles were skipped), constant AOV terms (within 1e-6), --levels auto (exactly the fixed-level
 * result with the levels it ran). */
static void test_skips(void)
{
    rng = 7;
    make_scene(&sa, 0.2, 1);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            if (x <= 2 * W / 3 && y < H / 2) { /* a noise-free emitter-like region */
                int i = y * W + x;
                sa.var[i] = 0;
                for (int c = 0; c < 3; c++)
                    sa.col[c][i] = 0.9f * sa.alb[c][i];
            }
    eaw_frame f;
    frame_of(&sa, &f, 1);
    f.variance = sa.var;
    eaw_params p = auto_params();
    eaw_report r0, r1;
    CHECK(eaw_filter(&f, o0, &p, &r0) == EAW_OK);
    p.no_skip = 1;
    CHECK(eaw_filter(&f, o1, &p, &r1) == EAW_OK);
    printf("noise-free skip: %lld pixels, %lld of %lld tiles skipped; max difference %.3g\n",
           r0.pixels_noise_free, r0.tiles_skipped, r0.tiles_total, maxdiff());
    CHECK(r0.pixels_noise_free > 0 && r1.pixels_noise_free == r0.pixels_noise_free);
    CHECK(r0.tiles_skipped > 0 && r1.tiles_skipped == 0);
    CHECK(maxdiff() <= 1e-6);

    /* A constant normal plane (everything faces the camera): term dropped vs evaluated. */
    rng = 9;
    make_scene(&sa, 0.2, 1);
    for (int i = 0; i < N; i++) {
        sa.nrm[0][i] = 0;
        sa.nrm[1][i] = 0;
        sa.nrm[2][i] = 1;
    }
    frame_of(&sa, &f, 1);
    p.no_skip = 0;
    CHECK(eaw_filter(&f, o0, &p, &r0) == EAW_OK);
    p.no_skip = 1;
    CHECK(eaw_filter(&f, o1, &p, &r1) == EAW_OK);
    CHECK(r0.terms_skipped == 1 && r1.terms_skipped == 0);
    printf("constant normal skip: max difference %.3g\n", maxdiff());
    CHECK(maxdiff() <= 1e-6);

    /* --levels auto at 16 levels max stops early and equals that many fixed levels. */
    rng = 11;
    make_scene(&sa, 0.05, 1);
    frame_of(&sa, &f, 1);
    p.no_skip = 0;
    p.levels = 16;
    p.levels_auto = 1;
    CHECK(eaw_filter(&f, o0, &p, &r0) == EAW_OK);
    printf("levels auto: %d of 16 levels\n", r0.levels_run);
    CHECK(r0.levels_run >= 1 && r0.levels_run < 16);
    p.levels = r0.levels_run;
    p.levels_auto = 0;
    CHECK(eaw_filter(&f, o1, &p, &r1) == EAW_OK);
    CHECK(maxdiff() == 0);
}

/* Same output for any thread count, and a noisy image actually gets closer to its clean self. */
static void test_threads_and_denoising(void)
{
    rng = 3;
    make_scene(&sa, 0.3, 1);
    rng = 3;
    make_scene(&sb, 0, 1);
    eaw_frame f;
    frame_of(&sa, &f, 1);
    f.variance = sa.var;
    eaw_params p = auto_params();
    p.threads = 1;
    CHECK(eaw_filter(&f, o0, &p, NULL) == EAW_OK);
    p.threads = 3;
    CHECK(eaw_filter(&f, o1, &p, NULL) == EAW_OK);
    CHECK(maxdiff() == 0);
    double ein = 0, eout = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++) {
            ein += pow(sa.col[c][i] - sb.col[c][i], 2);
            eout += pow(out0[c][i] - sb.col[c][i], 2);
        }
    printf("MSE input %.4g, output %.4g\n", ein / (3 * N), eout / (3 * N));
    CHECK(eout < 0.2 * ein);
}

/* Alpha 0 is skipped like background: those pixels come out untouched, and the result is
 * bit-identical to marking the same pixels as background, with or without the other skips. */
static void test_alpha_zero(void)
{
    rng = 5;
    make_scene(&sa, 0.2, 1);
    static float alpha[N], mask[N];
    for (int i = 0; i < N; i++) {
        int x = i % W, y = i / W;
        int hole = (x - 30) * (x - 30) + (y - 50) * (y - 50) < 100 || x < 7;
        alpha[i] = hole ? 0.0f : 1.0f;
        mask[i] = hole ? 1.0f : 0.0f;
    }
    eaw_frame f;
    frame_of(&sa, &f, 1);
    f.variance = sa.var;
    f.alpha = alpha;
    eaw_params p = auto_params();
    eaw_report r0, r1;
    CHECK(eaw_filter(&f, o0, &p, &r0) == EAW_OK);
    long long holes = 0;
    int same = 1;
    for (int i = 0; i < N; i++) {
        holes += mask[i] != 0;
        for (int c = 0; c < 3; c++)
            if (mask[i] != 0 && out0[c][i] != sa.col[c][i]) same = 0;
    }
    CHECK(same);
    CHECK(r0.pixels_alpha_zero == holes && r0.pixels_background == 0);
    f.alpha = NULL;
    f.background = mask;
    p.no_skip = 1;
    CHECK(eaw_filter(&f, o1, &p, &r1) == EAW_OK);
    printf("alpha 0: %lld pixels; against background with no skips: max difference %.3g\n", holes,
           maxdiff());
    CHECK(maxdiff() == 0);
    CHECK(r1.pixels_background == holes && r1.pixels_alpha_zero == 0);
}

/* The firefly clamp: on noise-free illumination whose variance AOV claims a deviation of 5%, one
 * pixel at 50x its value. Every auto-mode output is a convex combination of the clamped level-0
 * values, so the firefly's demodulated luminance must come out at most the brightest
 * illumination in the image plus EAW_AUTO_CLAMP_K of the largest claimed deviations (computed
 * here from the scene, not from the filter), and not below its neighbours' darkest. Without
 * the clamp it stays near 50x (its neighbours reject it). */
static void test_firefly_clamp(void)
{
    make_scene(&sa, 0, 1);
    double lmax = 0, sdmax = 0, lmin = INFINITY;
    const int fx = W / 2, fy = 3 * H / 4, fp = fy * W + fx;
    for (int i = 0; i < N; i++) {
        double lf = eaw_luma(sa.alb[0][i], sa.alb[1][i], sa.alb[2][i]);
        double l = eaw_luma(sa.col[0][i] / sa.alb[0][i], sa.col[1][i] / sa.alb[1][i],
                            sa.col[2][i] / sa.alb[2][i]);
        sa.var[i] = (float)pow(0.05 * eaw_luma(sa.col[0][i], sa.col[1][i], sa.col[2][i]), 2);
        if (l > lmax) lmax = l;
        if (sqrt(sa.var[i]) / lf > sdmax) sdmax = sqrt(sa.var[i]) / lf;
        int x = i % W, y = i / W;
        if (abs(x - fx) <= 2 && abs(y - fy) <= 2 && i != fp && l < lmin) lmin = l;
    }
    for (int c = 0; c < 3; c++)
        sa.col[c][fp] *= 50;
    eaw_frame f;
    frame_of(&sa, &f, 1);
    f.variance = sa.var;
    eaw_params p = auto_params();
    CHECK(eaw_filter(&f, o0, &p, NULL) == EAW_OK);
    double lo = eaw_luma(out0[0][fp] / sa.alb[0][fp], out0[1][fp] / sa.alb[1][fp],
                         out0[2][fp] / sa.alb[2][fp]);
    double bound = lmax + EAW_AUTO_CLAMP_K * sdmax;
    printf("firefly clamp: x50 pixel comes out at %.4f (bound %.4f, neighbours from %.4f)\n", lo,
           bound, lmin);
    CHECK(lo <= bound * (1 + 1e-5));
    CHECK(lo >= lmin * (1 - 1e-5));
}

int main(void)
{
    test_demod_round_trip();
    test_variance_estimators();
    test_position_scale();
    test_background();
    test_skips();
    test_threads_and_denoising();
    test_alpha_zero();
    test_firefly_clamp();
    CHECK_DONE();
}
