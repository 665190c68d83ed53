/* test_atrous.c: invariants of eaw_filter on every instruction set this CPU runs: constants,
 * convexity, linear ramps, edges, symmetry, non-finite input, argument errors, thread counts. */
#include "check.h"
#include "eaw.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

static const eaw_isa isas[] = {EAW_ISA_REFERENCE, EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
#define NISA (int)(sizeof isas / sizeof isas[0])

typedef struct img {
    int w, h;
    float *c[3], *n[3], *p[3], *o[3];
} img;

static uint32_t rng_state = 12345u;
static float frand(void) /* [0,1) */
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return (float)(rng_state >> 8) / 16777216.0f;
}

static img img_new(int w, int h)
{
    img m = {w, h, {0}, {0}, {0}, {0}};
    size_t n = (size_t)w * h;
    for (int c = 0; c < 3; c++) {
        m.c[c] = calloc(n, sizeof(float));
        m.n[c] = calloc(n, sizeof(float));
        m.p[c] = calloc(n, sizeof(float));
        m.o[c] = calloc(n, sizeof(float));
        for (size_t i = 0; i < n; i++) {
            m.c[c][i] = frand();
            m.n[c][i] = frand() * 2 - 1;
            m.p[c][i] = frand() * 3;
        }
    }
    return m;
}

static void img_free(img *m)
{
    for (int c = 0; c < 3; c++) {
        free(m->c[c]);
        free(m->n[c]);
        free(m->p[c]);
        free(m->o[c]);
    }
}

static eaw_frame frame_of(const img *m, int with_n, int with_p)
{
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = m->w;
    f.height = m->h;
    for (int c = 0; c < 3; c++) {
        f.color[c] = m->c[c];
        f.normal[c] = with_n ? m->n[c] : NULL;
        f.position[c] = with_p ? m->p[c] : NULL;
    }
    return f;
}

static eaw_params params(eaw_isa isa, int levels, float sc, float sn, float sp)
{
    eaw_params p;
    eaw_params_default(&p);
    p.isa = isa;
    p.levels = levels;
    p.sigma_color = sc;
    p.sigma_normal = sn;
    p.sigma_position = sp;
    p.threads = 1; /* test_threads covers 1-3 */
    return p;
}

/* Runs the filter into m->o; returns the result. */
static eaw_result run(img *m, eaw_params p, int with_n, int with_p, eaw_report *rep)
{
    eaw_frame f = frame_of(m, with_n, with_p);
    return eaw_filter(&f, m->o, &p, rep);
}

static void test_constant(eaw_isa isa)
{
    img m = img_new(37, 23);
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < m.w * m.h; i++)
            m.c[c][i] = 0.25f + 0.5f * c;
    CHECK(run(&m, params(isa, 5, 0.3f, 0.2f, 0.5f), 1, 1, NULL) == EAW_OK);
    double maxd = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < m.w * m.h; i++)
            maxd = fmax(maxd, fabs(m.o[c][i] - (0.25 + 0.5 * c)));
    CHECK_NEAR(maxd, 0, 1e-6);
    img_free(&m);
}

/* One level: each output is a convex combination of the 5x5 taps it used. */
static void test_convex(eaw_isa isa)
{
    img m = img_new(29, 31);
    CHECK(run(&m, params(isa, 1, 0.4f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    int bad = 0;
    for (int c = 0; c < 3; c++)
        for (int y = 0; y < m.h; y++)
            for (int x = 0; x < m.w; x++) {
                float lo = INFINITY, hi = -INFINITY;
                for (int dy = -2; dy <= 2; dy++)
                    for (int dx = -2; dx <= 2; dx++) {
                        int qx = x + dx, qy = y + dy;
                        if (qx < 0 || qy < 0 || qx >= m.w || qy >= m.h) continue;
                        lo = fminf(lo, m.c[c][qy * m.w + qx]);
                        hi = fmaxf(hi, m.c[c][qy * m.w + qx]);
                    }
                float v = m.o[c][y * m.w + x];
                bad += !(v >= lo - 1e-6f && v <= hi + 1e-6f);
            }
    CHECK(bad == 0);
    img_free(&m);
}

/* Plain à-trous (all σ = INFINITY): the symmetric normalised B3 kernel keeps a linear ramp
 * exactly wherever all taps are inside; at 3 levels that is 2*(1+2+4) = 14 pixels in. */
static void test_ramp(eaw_isa isa)
{
    img m = img_new(40, 36);
    for (int y = 0; y < m.h; y++)
        for (int x = 0; x < m.w; x++)
            for (int c = 0; c < 3; c++)
                m.c[c][y * m.w + x] = 0.1f * x - 0.05f * y + c;
    CHECK(run(&m, params(isa, 3, INFINITY, INFINITY, INFINITY), 1, 1, NULL) == EAW_OK);
    double maxd = 0;
    for (int y = 14; y < m.h - 14; y++)
        for (int x = 14; x < m.w - 14; x++)
            for (int c = 0; c < 3; c++)
                maxd = fmax(maxd, fabs(m.o[c][y * m.w + x] - (0.1 * x - 0.05 * y + c)));
    CHECK_NEAR(maxd, 0, 2e-6);
    /* Next to the border the dropped taps pull the ramp: it must not be preserved there. */
    CHECK(fabs(m.o[0][0] - 0.0) > 0.05);
    img_free(&m);
}

/* A colour step far above σ_c: no weight crosses it, so both flat sides stay exact. */
static void test_edge(eaw_isa isa)
{
    img m = img_new(33, 17);
    for (int y = 0; y < m.h; y++)
        for (int x = 0; x < m.w; x++)
            for (int c = 0; c < 3; c++)
                m.c[c][y * m.w + x] = x < 16 ? 0.2f : 1.2f;
    CHECK(run(&m, params(isa, 4, 0.01f, INFINITY, INFINITY), 0, 0, NULL) == EAW_OK);
    double maxd = 0;
    for (int i = 0; i < m.w * m.h; i++)
        maxd = fmax(maxd, fabs(m.o[1][i] - (i % m.w < 16 ? 0.2 : 1.2)));
    CHECK_NEAR(maxd, 0, 1e-6);
    /* The same step with the colour term off is blurred across. */
    CHECK(run(&m, params(isa, 4, INFINITY, INFINITY, INFINITY), 0, 0, NULL) == EAW_OK);
    CHECK(m.o[1][8 * m.w + 16] < 1.0f && m.o[1][8 * m.w + 15] > 0.4f);
    img_free(&m);
}

/* Filtering the transposed image gives the transposed result (the kernel is symmetric);
 * covers 1xN against Nx1 and a 1x1 image (only the centre tap: unchanged). */
static void test_transpose(eaw_isa isa, int w, int h)
{
    img a = img_new(w, h), b = img_new(h, w);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int c = 0; c < 3; c++) {
                b.c[c][x * h + y] = a.c[c][y * w + x];
                b.n[c][x * h + y] = a.n[c][y * w + x];
                b.p[c][x * h + y] = a.p[c][y * w + x];
            }
    eaw_params p = params(isa, 4, 0.5f, 0.3f, 1.0f);
    CHECK(run(&a, p, 1, 1, NULL) == EAW_OK);
    CHECK(run(&b, p, 1, 1, NULL) == EAW_OK);
    double maxd = 0, moved = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int c = 0; c < 3; c++) {
                maxd = fmax(maxd, fabs(a.o[c][y * w + x] - b.o[c][x * h + y]));
                moved = fmax(moved, fabs(a.o[c][y * w + x] - a.c[c][y * w + x]));
            }
    CHECK_NEAR(maxd, 0, 1e-6);
    if (w * h == 1)
        CHECK(moved == 0);
    else
        CHECK(moved > 1e-3); /* it did filter */
    img_free(&a);
    img_free(&b);
}

static int all_finite(const img *m)
{
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < m->w * m->h; i++)
            if (!isfinite(m->o[c][i])) return 0;
    return 1;
}

/* NaN/Inf in colour, normal and position do not spread; colour ones are counted. */
static void test_nonfinite(eaw_isa isa)
{
    img m = img_new(31, 27), ref = img_new(31, 27);
    for (int c = 0; c < 3; c++) {
        memcpy(ref.c[c], m.c[c], 31 * 27 * sizeof(float));
        memcpy(ref.n[c], m.n[c], 31 * 27 * sizeof(float));
        memcpy(ref.p[c], m.p[c], 31 * 27 * sizeof(float));
    }
    m.c[0][5 * 31 + 7] = NAN;
    m.c[2][5 * 31 + 7] = INFINITY;
    m.c[1][20 * 31 + 30] = -INFINITY;
    m.n[1][12 * 31 + 20] = NAN;
    m.p[2][3 * 31 + 25] = INFINITY;
    eaw_report rep;
    memset(&rep, 0, sizeof rep);
    CHECK(run(&m, params(isa, 3, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(all_finite(&m));
    CHECK(rep.nonfinite_in == 3);
    /* Beyond the reach of the bad pixels (3 levels: 14 px) the result is untouched by them. */
    CHECK(run(&ref, params(isa, 3, 0.5f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    CHECK(m.o[0][26 * 31 + 0] == ref.o[0][26 * 31 + 0]);
    /* The colour-NaN centre is repaired into the range of the image. */
    float v = m.o[0][5 * 31 + 7];
    CHECK(v >= 0 && v < 1);
    /* A centre with a NaN normal keeps its colour, at every level. */
    CHECK(m.o[1][12 * 31 + 20] == m.c[1][12 * 31 + 20]);
    /* With the normal term off, that NaN is ignored and the pixel is filtered. */
    CHECK(run(&m, params(isa, 3, 0.5f, INFINITY, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(m.o[1][12 * 31 + 20] != m.c[1][12 * 31 + 20]);
    /* An all-NaN image passes through and stays NaN (nothing to repair from). */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 31 * 27; i++)
            m.c[c][i] = NAN;
    CHECK(run(&m, params(isa, 2, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(rep.nonfinite_in == 3 * 31 * 27);
    CHECK(isnan(m.o[0][0]) && isnan(m.o[2][31 * 27 - 1]));
    img_free(&m);
    img_free(&ref);
}

/* Only guides non-finite (colour all finite): found although no output turns non-finite. */
static void test_nonfinite_guides(eaw_isa isa)
{
    img m = img_new(53, 41), r = img_new(53, 41);
    for (int c = 0; c < 3; c++) {
        memcpy(r.c[c], m.c[c], 53 * 41 * sizeof(float));
        memcpy(r.n[c], m.n[c], 53 * 41 * sizeof(float));
        memcpy(r.p[c], m.p[c], 53 * 41 * sizeof(float));
    }
    m.n[0][20 * 53 + 30] = r.n[0][20 * 53 + 30] = NAN;
    m.p[1][7 * 53 + 2] = r.p[1][7 * 53 + 2] = -INFINITY;
    eaw_report rep;
    CHECK(run(&m, params(isa, 4, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(rep.nonfinite_in == 0);
    CHECK(all_finite(&m));
    for (int c = 0; c < 3; c++) {
        CHECK(m.o[c][20 * 53 + 30] == m.c[c][20 * 53 + 30]);
        CHECK(m.o[c][7 * 53 + 2] == m.c[c][7 * 53 + 2]);
    }
    CHECK(run(&r, params(EAW_ISA_REFERENCE, 4, 0.5f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    double maxd = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 53 * 41; i++)
            maxd = fmax(maxd, fabs(m.o[c][i] - r.o[c][i]));
    CHECK_NEAR(maxd, 0, 1e-5);
    img_free(&m);
    img_free(&r);
}

static void test_args(eaw_isa isa)
{
    img m = img_new(8, 6);
    eaw_frame f = frame_of(&m, 1, 1);
    eaw_params p = params(isa, 3, 0.5f, 0.3f, 1.0f);
    CHECK(eaw_filter(&f, m.o, &p, NULL) == EAW_OK);
    eaw_params q = p;
    q.levels = 0;
    CHECK(eaw_filter(&f, m.o, &q, NULL) == EAW_ERR_ARG);
    q.levels = 31;
    CHECK(eaw_filter(&f, m.o, &q, NULL) == EAW_ERR_ARG);
    q = p;
    q.sigma_color = 0;
    CHECK(eaw_filter(&f, m.o, &q, NULL) == EAW_ERR_ARG);
    q = p;
    q.sigma_normal = -1;
    CHECK(eaw_filter(&f, m.o, &q, NULL) == EAW_ERR_ARG);
    q = p;
    q.sigma_position = NAN;
    CHECK(eaw_filter(&f, m.o, &q, NULL) == EAW_ERR_ARG);
    q = p;
    q.threads = -1;
    CHECK(eaw_filter(&f, m.o, &q, NULL) == EAW_ERR_ARG);
    q = p;
    q.isa = (eaw_isa)99;
    CHECK(eaw_filter(&f, m.o, &q, NULL) == EAW_ERR_ARG);
    eaw_frame g = f;
    g.width = 0;
    CHECK(eaw_filter(&g, m.o, &p, NULL) == EAW_ERR_ARG);
    g = f;
    g.height = -3;
    CHECK(eaw_filter(&g, m.o, &p, NULL) == EAW_ERR_ARG);
    g = f;
    g.color[1] = NULL;
    CHECK(eaw_filter(&g, m.o, &p, NULL) == EAW_ERR_ARG);
    g = f;
    g.normal[2] = NULL; /* partial AOV set */
    CHECK(eaw_filter(&g, m.o, &p, NULL) == EAW_ERR_ARG);
    CHECK(eaw_filter(NULL, m.o, &p, NULL) == EAW_ERR_ARG);
    CHECK(eaw_filter(&f, m.o, NULL, NULL) == EAW_ERR_ARG);
    float *alias[3] = {m.o[0], m.c[1], m.o[2]};
    CHECK(eaw_filter(&f, alias, &p, NULL) == EAW_ERR_ARG);
    float *alias2[3] = {m.o[0], m.p[0] + 3, m.o[2]}; /* overlapping, not equal */
    CHECK(eaw_filter(&f, alias2, &p, NULL) == EAW_ERR_ARG);
    float *same[3] = {m.o[0], m.o[0], m.o[2]};
    CHECK(eaw_filter(&f, same, &p, NULL) == EAW_ERR_ARG);
    img_free(&m);
}

/* Output is bit-identical for 1, 2 and 3 threads. */
static void test_threads(eaw_isa isa)
{
    img m = img_new(67, 45);
    size_t n = (size_t)m.w * m.h;
    float *first = malloc(3 * n * sizeof(float));
    for (int t = 1; t <= 3; t++) {
        eaw_params p = params(isa, 5, 0.4f, 0.2f, 0.8f);
        p.threads = t;
        CHECK(run(&m, p, 1, 1, NULL) == EAW_OK);
        for (int c = 0; c < 3; c++) {
            if (t == 1)
                memcpy(first + c * n, m.o[c], n * sizeof(float));
            else
                CHECK(memcmp(first + c * n, m.o[c], n * sizeof(float)) == 0);
        }
    }
    free(first);
    img_free(&m);
}

static void test_report(eaw_isa isa)
{
    img m = img_new(9, 9);
    eaw_report rep;
    memset(&rep, 0xff, sizeof rep);
    CHECK(run(&m, params(isa, 2, 0.5f, INFINITY, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(rep.isa_used == isa);
    CHECK(rep.levels_run == 2);
    CHECK(rep.nonfinite_in == 0);
    CHECK(rep.used_normal == 0 && rep.used_position == 1);
    CHECK(rep.seconds_filter >= 0 && rep.seconds_filter < 10);
    CHECK(run(&m, params(isa, 2, 0.5f, 0.2f, 1.0f), 0, 0, &rep) == EAW_OK);
    CHECK(rep.used_normal == 0 && rep.used_position == 0);
    img_free(&m);
}

int main(void)
{
    eaw_isa best = eaw_isa_detect();
    CHECK(best == EAW_ISA_SCALAR || best == EAW_ISA_AVX2 || best == EAW_ISA_AVX512);
    for (int k = 0; k < NISA; k++) {
        eaw_isa isa = isas[k];
        img m = img_new(4, 4);
        eaw_result r = run(&m, params(isa, 1, 1, 1, 1), 0, 0, NULL);
        img_free(&m);
        if (r == EAW_ERR_ISA) {
            CHECK(isa == EAW_ISA_AVX2 || isa == EAW_ISA_AVX512);
            CHECK(isa > best);
            printf("isa %s: not supported by this CPU, skipped\n", eaw_isa_name(isa));
            continue;
        }
        CHECK(r == EAW_OK);
        printf("isa %s\n", eaw_isa_name(isa));
        test_constant(isa);
        test_convex(isa);
        test_ramp(isa);
        test_edge(isa);
        test_transpose(isa, 1, 1);
        test_transpose(isa, 1, 19);
        test_transpose(isa, 23, 14);
        test_nonfinite(isa);
        test_nonfinite_guides(isa);
        test_args(isa);
        test_threads(isa);
        test_report(isa);
    }
    CHECK_DONE();
}
