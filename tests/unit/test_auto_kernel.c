/* test_auto_kernel.c: the vectorised auto-mode kernels against the double-precision reference
 * loop of the same formulas, bit-identity over thread counts and between AVX2 and AVX-512, the
 * rule for levels of 3x3 taps, and the non-finite colour rules of auto mode. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "testrand.h"
#include "eaw.h"

/* Odd sizes: partial vectors at the row end, steps 8 and 16 beyond the borders. */
enum { W = 133, H = 71, N = W * H };

static uint64_t rng = 0x9e3779b97f4a7c15ull;

static double urand(void)
{
    return test_urand(&rng);
}

static float col[3][N], nrm[3][N], pos[3][N], alb[3][N], var[N], bg[N];
static float ref[3][N], out[3][N], out2[3][N];
static float *pref[3] = {ref[0], ref[1], ref[2]}, *pout[3] = {out[0], out[1], out[2]},
             *pout2[3] = {out2[0], out2[1], out2[2]};

/* A floor and a tilted wall with a sphere-like bump, textured albedo, noisy illumination with a
 * per-pixel variance AOV, a background corner, black texels, a lamp (zero variance). */
static void make_frame(eaw_frame *f)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int i = y * W + x, fl = y > H / 2;
            float px = 0.02f * x, py = fl ? 0.0f : 0.02f * (H / 2 - y), pz = fl ? 0.02f * y : 0;
            float bump = 0.3f * expf(-((x - 40) * (x - 40) + (y - 20) * (y - 20)) / 60.0f);
            pos[0][i] = px;
            pos[1][i] = py + bump;
            pos[2][i] = pz;
            nrm[0][i] = bump;
            nrm[1][i] = fl ? 1.0f : 0.2f;
            nrm[2][i] = fl ? 0.0f : 0.98f;
            double a = ((x / 5 + y / 7) % 3) ? 0.7 : 0.15;
            double light = fl ? 0.4 + 0.5 * x / W : 1.5 - y / (double)H;
            double sd = 0.3 * light;
            for (int c = 0; c < 3; c++) {
                alb[c][i] = (float)(a * (1 - 0.2 * c));
                col[c][i] = (float)(alb[c][i] * (light + sd * (2 * urand() - 1) * 1.732));
            }
            var[i] = (float)(sd * sd * a * a);
            bg[i] = x > W - 20 && y < 15;
            if (i % 211 == 0)
                for (int c = 0; c < 3; c++)
                    alb[c][i] = 0;
            if (x < 12 && y < 9) var[i] = 0; /* a noise-free lamp */
        }
    memset(f, 0, sizeof *f);
    f->width = W;
    f->height = H;
    for (int c = 0; c < 3; c++) {
        f->color[c] = col[c];
        f->normal[c] = nrm[c];
        f->position[c] = pos[c];
        f->albedo[c] = alb[c];
    }
    f->variance = var;
    f->background = bg;
}

/* Largest |a - b| over the finite pixels, relative to the largest |b|; infinite when one is
 * finite and the other is not. */
static double rel_diff(float a[3][N], float b[3][N])
{
    double m = 0, range = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++) {
            if (isfinite(b[c][i])) range = fmax(range, fabs(b[c][i]));
            if (isfinite(a[c][i]) != isfinite(b[c][i])) return INFINITY;
            if (isfinite(b[c][i])) m = fmax(m, fabs((double)a[c][i] - b[c][i]));
        }
    return m / range;
}

static int identical(float a[3][N], float b[3][N])
{
    return memcmp(a, b, sizeof(float) * 3 * N) == 0;
}

static int all_taps; /* eaw_params.all_taps of every run() */

static eaw_result run(const eaw_frame *f, float *o[3], eaw_isa isa, int threads, int levels)
{
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    p.isa = isa;
    p.threads = threads;
    p.levels = levels;
    p.all_taps = all_taps;
    return eaw_filter(f, o, &p, NULL);
}

/* Every ISA against the reference, with and without each guide term, with the 3x3 taps (auto
 * mode's) and with all 25 (all_taps); 1, 2, 3 threads give the same bits; AVX2 and AVX-512 (both
 * FMA) give the same bits. */
static void test_against_reference(void)
{
    static const eaw_isa isas[3] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    /* The bound: float sums and the polynomial exp2 against double and exp(), over 5 levels
     * (measured worst 6e-7 of the range, see the printout); about 10x that. */
    const double tol = 5e-6;
    for (int tv = 0; tv < 8; tv++) {
        const int terms = tv & 3;
        all_taps = tv >= 4;
        eaw_frame f;
        rng = 12345 + terms;
        make_frame(&f);
        if (!(terms & 1)) f.normal[0] = f.normal[1] = f.normal[2] = NULL;
        if (!(terms & 2)) f.position[0] = f.position[1] = f.position[2] = NULL;
        CHECK(run(&f, pref, EAW_ISA_REFERENCE, 2, 5) == EAW_OK);
        int have_avx2 = 0;
        for (int k = 0; k < 3; k++) {
            eaw_result r = run(&f, pout, isas[k], 1, 5);
            if (r == EAW_ERR_ISA) {
                printf("terms %d: %s not supported here, skipped\n", terms, eaw_isa_name(isas[k]));
                continue;
            }
            CHECK(r == EAW_OK);
            double d = rel_diff(out, ref);
            printf("terms %d (normal %d position %d%s): %-7s vs reference: %.3g of the range\n",
                   terms, terms & 1, terms >> 1, all_taps ? ", all taps" : "",
                   eaw_isa_name(isas[k]), d);
            CHECK(d <= tol);
            for (int t = 2; t <= 3; t++) {
                CHECK(run(&f, pout2, isas[k], t, 5) == EAW_OK);
                CHECK(identical(out, out2));
            }
            if (isas[k] == EAW_ISA_AVX2) {
                have_avx2 = 1;
                memcpy(out2, out, sizeof out);
            }
            if (isas[k] == EAW_ISA_AVX512 && have_avx2) {
                CHECK(run(&f, pout2, EAW_ISA_AVX2, 2, 5) == EAW_OK);
                CHECK(identical(out, out2));
            }
        }
    }
    all_taps = 0;
}

/* Auto mode's levels take the 3x3 taps (auto.h), with or without guides and whatever the position
 * scale, unless all_taps; the report counts them, and the outer ring's weight is not negligible on
 * this frame (the two outputs differ), so the count is not a label only. */
static void test_inner_levels(void)
{
    eaw_frame f;
    rng = 4242;
    make_frame(&f);
    static const struct {
        float kp;
        int pos, all, want;
    } cases[] = {{0, 1, 0, 5}, {16, 1, 0, 5}, {0, 0, 0, 5}, {0, 1, 1, 0}, {0, 0, 1, 0}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        eaw_frame g = f;
        if (!cases[i].pos) g.position[0] = g.position[1] = g.position[2] = NULL;
        eaw_params p;
        eaw_params_default(&p);
        p.mode = EAW_MODE_AUTO;
        p.position_scale = cases[i].kp;
        p.all_taps = cases[i].all;
        eaw_report r;
        memset(&r, 0xff, sizeof r);
        CHECK(eaw_filter(&g, pout, &p, &r) == EAW_OK);
        printf("k %g position %d all_taps %d: %d of 5 levels with 3x3 taps\n", cases[i].kp,
               cases[i].pos, cases[i].all, r.levels_inner);
        CHECK(r.levels_inner == cases[i].want && r.levels_run == 5);
    }
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    CHECK(eaw_filter(&f, pout, &p, NULL) == EAW_OK);
    p.all_taps = 1;
    CHECK(eaw_filter(&f, pout2, &p, NULL) == EAW_OK);
    const double d = rel_diff(out, out2);
    printf("3x3 taps against all 25: %.3g of the range\n", d);
    CHECK(d > 1e-4);
}

/* A deliberately wrong reference would be caught: one level more, or the luminance term off
 * (sigma_luminance huge), moves the output far beyond the tolerance. */
static void test_tolerance_is_tight(void)
{
    eaw_frame f;
    rng = 777;
    make_frame(&f);
    CHECK(run(&f, pref, EAW_ISA_REFERENCE, 2, 5) == EAW_OK);
    CHECK(run(&f, pout, EAW_ISA_AUTO, 2, 4) == EAW_OK);
    CHECK(rel_diff(out, ref) > 1e-3);
    eaw_params p;
    eaw_params_default(&p);
    p.mode = EAW_MODE_AUTO;
    p.sigma_luminance = 1e6f;
    CHECK(eaw_filter(&f, pout, &p, NULL) == EAW_OK);
    CHECK(rel_diff(out, ref) > 1e-3);
}

/* Non-finite colour in auto mode: an isolated NaN/Inf pixel with finite neighbours is repaired
 * (finite, within its neighbours' range) and does not spread; one whose every tap at every level
 * is background or non-finite passes through unchanged, as in literal mode. */
static void test_nonfinite(void)
{
    eaw_frame f;
    rng = 99;
    make_frame(&f);
    const int a = 30 * W + 70, b = 50 * W + 20;
    col[0][a] = NAN;
    col[1][b] = INFINITY;
    /* Pixel c sits in the background corner: a hole in the background with no geometry within
     * the reach of 3 levels (8 pixels), its own guides finite. */
    const int c = 5 * W + (W - 10);
    for (int k = 0; k < 3; k++)
        col[k][c] = -INFINITY;
    bg[c] = 0;
    CHECK(run(&f, pout, EAW_ISA_AUTO, 2, 3) == EAW_OK);
    int finite = 1;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < N; i++)
            if (i != c) finite &= isfinite(out[k][i]) != 0;
    CHECK(finite);
    for (int k = 0; k < 3; k++)
        CHECK(isinf(out[k][c]) && out[k][c] < 0);
    CHECK(run(&f, pref, EAW_ISA_REFERENCE, 2, 3) == EAW_OK);
    printf("non-finite: fast vs reference %.3g of the range\n", rel_diff(out, ref));
    CHECK(rel_diff(out, ref) <= 5e-6);
    /* The repaired values lie within the range of the 5x5 neighbourhood's outputs. */
    for (int k = 0; k < 3; k++) {
        int p = k == 1 ? b : a;
        float lo = INFINITY, hi = -INFINITY;
        for (int dy = -2; dy <= 2; dy++)
            for (int dx = -2; dx <= 2; dx++) {
                int q = p + dy * W + dx;
                if (q == p) continue;
                lo = fminf(lo, out[k][q]);
                hi = fmaxf(hi, out[k][q]);
            }
        CHECK(out[k][p] >= lo - 0.2f * (hi - lo) && out[k][p] <= hi + 0.2f * (hi - lo));
    }
    /* A failed render bucket, a 40x40 block of NaN: its centre is 20 pixels from finite ones,
     * beyond the 3x3 taps' reach of five levels (16 at step 16), within the 25 taps' (32) that
     * the repair looks at, so every pixel of it comes out finite. */
    rng = 99;
    make_frame(&f);
    for (int y = 15; y < 55; y++)
        for (int x = 40; x < 80; x++)
            col[0][y * W + x] = NAN;
    CHECK(run(&f, pout, EAW_ISA_AUTO, 2, 5) == EAW_OK);
    int holes = 0;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < N; i++)
            holes += !isfinite(out[k][i]) && !bg[i];
    printf("40x40 NaN block, 5 levels: %d non-finite outputs\n", holes);
    CHECK(holes == 0);
    /* An all-NaN image stays NaN and nothing fails. */
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < N; i++)
            col[k][i] = NAN;
    CHECK(run(&f, pout, EAW_ISA_AUTO, 2, 3) == EAW_OK);
    int nan = 1;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < N; i++)
            nan &= isnan(out[k][i]) || bg[i];
    CHECK(nan);
}

int main(void)
{
    test_against_reference();
    test_inner_levels();
    test_tolerance_is_tight();
    test_nonfinite();
    CHECK_DONE();
}
