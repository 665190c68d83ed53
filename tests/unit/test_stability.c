/* test_stability.c: eaw_filter under extreme and non-finite values, degenerate AOVs and sizes,
 * sigma limits and invariants, on every instruction set this CPU runs, against an independent
 * double-precision oracle of the documented contract (DESIGN.md, src/atrous.c's header). */
#include "check.h"
#include "eaw.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

/* ------------------------------------------------------------------------------------------ */
/* Images. */

typedef struct img {
    int w, h;
    float *c[3], *n[3], *p[3], *o[3];
} img;

static uint32_t rng = 99u;
static double urand(void) /* [0,1) */
{
    rng = rng * 1664525u + 1013904223u;
    return (double)(rng >> 8) / 16777216.0;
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
            m.c[c][i] = (float)urand();
            m.n[c][i] = (float)(urand() * 2 - 1);
            m.p[c][i] = (float)(urand() * 3);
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

static eaw_params prm(eaw_isa isa, int levels, float sc, float sn, float sp)
{
    eaw_params p;
    eaw_params_default(&p);
    p.isa = isa;
    p.levels = levels;
    p.sigma_color = sc;
    p.sigma_normal = sn;
    p.sigma_position = sp;
    p.threads = 2;
    return p;
}

static eaw_result run(img *m, eaw_params p, int use_n, int use_p, eaw_report *rep)
{
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = m->w;
    f.height = m->h;
    for (int c = 0; c < 3; c++) {
        f.color[c] = m->c[c];
        f.normal[c] = use_n ? m->n[c] : NULL;
        f.position[c] = use_p ? m->p[c] : NULL;
    }
    return eaw_filter(&f, m->o, &p, rep);
}

/* ------------------------------------------------------------------------------------------ */
/* The oracle: one level of the contract, written from the documentation, in double. Planes
 * are double; guides are the float inputs (NULL = term off). */

static const double K[5] = {1.0 / 16, 1.0 / 4, 3.0 / 8, 1.0 / 4, 1.0 / 16};

static int fin3d(double *const v[3], size_t i)
{
    return isfinite(v[0][i]) && isfinite(v[1][i]) && isfinite(v[2][i]);
}

static int fin3f(float *const v[3], size_t i)
{
    return isfinite(v[0][i]) && isfinite(v[1][i]) && isfinite(v[2][i]);
}

static double d2f(float *const v[3], size_t a, size_t b)
{
    double s = 0;
    for (int c = 0; c < 3; c++)
        s += ((double)v[c][a] - v[c][b]) * ((double)v[c][a] - v[c][b]);
    return s;
}

static void oracle_level(int w, int h, long long s, double *const in[3], double *const out[3],
                         float *const *nrm, float *const *pos, double sc, double sn, double sp)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            int cfin = fin3d(in, p);
            if (cfin && ((nrm && !fin3f(nrm, p)) || (pos && !fin3f(pos, p)))) {
                for (int c = 0; c < 3; c++)
                    out[c][p] = in[c][p]; /* edge-stopping distance undefined: kept */
                continue;
            }
            double acc[3] = {0, 0, 0}, wsum = 0;
            for (int j = -2; j <= 2; j++)
                for (int i = -2; i <= 2; i++) {
                    long long qx = x + i * s, qy = y + j * s;
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    size_t q = (size_t)qy * w + (size_t)qx;
                    double wt = K[i + 2] * K[j + 2];
                    if (q == p) {
                        if (!cfin) continue;
                    } else {
                        if (!fin3d(in, q)) continue;
                        if (cfin) { /* a non-finite centre is repaired with h alone */
                            if ((nrm && !fin3f(nrm, q)) || (pos && !fin3f(pos, q))) continue;
                            double dc = 0;
                            for (int c = 0; c < 3; c++)
                                dc += (in[c][p] - in[c][q]) * (in[c][p] - in[c][q]);
                            if (isfinite(sc)) wt *= exp(-dc / (sc * sc));
                            if (nrm) wt *= exp(-d2f(nrm, p, q) / ((double)s * s * sn * sn));
                            if (pos) wt *= exp(-d2f(pos, p, q) / (sp * sp));
                        }
                    }
                    wsum += wt;
                    for (int c = 0; c < 3; c++)
                        acc[c] += wt * in[c][q];
                }
            for (int c = 0; c < 3; c++)
                out[c][p] = wsum > 0 ? acc[c] / wsum : in[c][p];
        }
}

/* Full oracle run into ref[3] (float). */
static void oracle(const img *m, int levels, float sc, float sn, float sp, int use_n, int use_p,
                   float *ref[3])
{
    size_t n = (size_t)m->w * m->h;
    double *a[3], *b[3];
    for (int c = 0; c < 3; c++) {
        a[c] = malloc(n * sizeof(double));
        b[c] = malloc(n * sizeof(double));
        for (size_t i = 0; i < n; i++)
            a[c][i] = m->c[c][i];
    }
    float *const *nrm = use_n && isfinite(sn) ? m->n : NULL;
    float *const *pos = use_p && isfinite(sp) ? m->p : NULL;
    for (int l = 0; l < levels; l++) {
        oracle_level(m->w, m->h, 1LL << l, a, b, nrm, pos, sc, sn, sp);
        for (int c = 0; c < 3; c++) {
            double *t = a[c];
            a[c] = b[c];
            b[c] = t;
        }
    }
    for (int c = 0; c < 3; c++) {
        for (size_t i = 0; i < n; i++)
            ref[c][i] = (float)a[c][i];
        free(a[c]);
        free(b[c]);
    }
}

/* Plain à-trous (no edge stopping), separably: taps outside the image are dropped and the rest
 * renormalised, which for a rectangle factors into a normalised row pass and column pass. */
static void plain_atrous(const img *m, int levels, float *ref[3])
{
    int w = m->w, h = m->h;
    size_t n = (size_t)w * h;
    double *a = malloc(n * sizeof(double)), *t = malloc(n * sizeof(double));
    for (int c = 0; c < 3; c++) {
        for (size_t i = 0; i < n; i++)
            a[i] = m->c[c][i];
        for (int l = 0; l < levels; l++) {
            long long s = 1LL << l;
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++) {
                    double acc = 0, ws = 0;
                    for (int i = -2; i <= 2; i++) {
                        long long qx = x + i * s;
                        if (qx < 0 || qx >= w) continue;
                        acc += K[i + 2] * a[(size_t)y * w + qx];
                        ws += K[i + 2];
                    }
                    t[(size_t)y * w + x] = acc / ws;
                }
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++) {
                    double acc = 0, ws = 0;
                    for (int j = -2; j <= 2; j++) {
                        long long qy = y + j * s;
                        if (qy < 0 || qy >= h) continue;
                        acc += K[j + 2] * t[(size_t)qy * w + x];
                        ws += K[j + 2];
                    }
                    a[(size_t)y * w + x] = acc / ws;
                }
        }
        for (size_t i = 0; i < n; i++)
            ref[c][i] = (float)a[i];
    }
    free(a);
    free(t);
}

/* ------------------------------------------------------------------------------------------ */
/* Comparison. The reference path is held to float rounding of a double result (a few ulp, as
 * summation order may differ from the oracle's); the fast paths to the fast-vs-reference
 * tolerance of the man page (NUMERICAL BEHAVIOUR): 1e-4 of the neighbourhood's scale. */

static eaw_isa cur_isa;
static double tol_rel(void)
{
    return cur_isa == EAW_ISA_REFERENCE ? 4 * FLT_EPSILON : 1e-4;
}

static float *buf3[3];
static void bufs(size_t n)
{
    for (int c = 0; c < 3; c++) {
        free(buf3[c]);
        buf3[c] = malloc(n * sizeof(float));
    }
}

/* Counts the samples of m->o that differ from ref beyond tol_rel()*(|ref| + scale); NaN must
 * match NaN and Inf the same Inf. */
static int mismatches(const img *m, float *const ref[3], double scale)
{
    int bad = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < m->w * m->h; i++) {
            float a = m->o[c][i], b = ref[c][i];
            if (isnan(b) || isinf(b)) {
                if (!(isnan(b) ? isnan(a) : a == b)) bad++;
            } else if (!(fabs((double)a - b) <= tol_rel() * (fabs(b) + scale))) {
                if (bad < 5)
                    fprintf(stderr, "  mismatch c%d px %d: got %.9g want %.9g\n", c, i, a, b);
                bad++;
            }
        }
    return bad;
}

/* For the checks that a change is visible: mismatches expected, not worth printing. */
static int differs(const img *m, float *const ref[3], double scale)
{
    int k = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < m->w * m->h; i++)
            k += !(fabs((double)m->o[c][i] - ref[c][i]) <= tol_rel() * (fabs(ref[c][i]) + scale));
    return k;
}

static int count_nonfinite_out(const img *m)
{
    int k = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < m->w * m->h; i++)
            k += !isfinite(m->o[c][i]);
    return k;
}

static int ncases;
#define CASE(name) (ncases++, printf("  case %s\n", name))

/* ------------------------------------------------------------------------------------------ */

/* NaN, +Inf, -Inf in one colour channel of one pixel, of a 3x3 block and of a block too large
 * to repair at level 1: no spreading, repaired from neighbours, counted. */
static void test_nonfinite_colour(eaw_isa isa)
{
    const float bad[3] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
        CASE(k == 0 ? "nan pixel" : k == 1 ? "+inf pixel" : "-inf pixel");
        img m = img_new(17, 13);
        const int px = 6 * 17 + 8;
        m.c[1][px] = bad[k];
        eaw_report rep;
        memset(&rep, 0, sizeof rep);
        bufs(17 * 13);
        /* One level: the repaired value is the h-weighted mean of the 24 finite neighbours. */
        CHECK(run(&m, prm(isa, 1, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
        CHECK(rep.nonfinite_in == 1);
        CHECK(count_nonfinite_out(&m) == 0);
        for (int c = 0; c < 3; c++) {
            double acc = 0, ws = 0;
            for (int j = -2; j <= 2; j++)
                for (int i = -2; i <= 2; i++) {
                    if (!i && !j) continue;
                    acc += K[i + 2] * K[j + 2] * m.c[c][px + j * 17 + i];
                    ws += K[i + 2] * K[j + 2];
                }
            CHECK_NEAR(m.o[c][px], acc / ws, tol_rel() * (acc / ws + 1));
        }
        oracle(&m, 1, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
        CHECK(mismatches(&m, buf3, 1) == 0);
        /* Four levels, against the oracle everywhere. */
        CHECK(run(&m, prm(isa, 4, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
        CHECK(count_nonfinite_out(&m) == 0);
        oracle(&m, 4, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
        CHECK(mismatches(&m, buf3, 1) == 0);
        img_free(&m);
    }

    CASE("3x3 nan block, all channels");
    img m = img_new(21, 19);
    for (int c = 0; c < 3; c++)
        for (int y = 8; y < 11; y++)
            for (int x = 9; x < 12; x++)
                m.c[c][y * 21 + x] = NAN;
    eaw_report rep;
    bufs(21 * 19);
    CHECK(run(&m, prm(isa, 3, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(rep.nonfinite_in == 27);
    CHECK(count_nonfinite_out(&m) == 0);
    oracle(&m, 3, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    img_free(&m);

    /* A 9x9 Inf block: at level 1 (taps +-2) its 5x5 core has no finite tap and stays Inf (the
     * documented pass-through); level 2 (taps +-4) reaches finite pixels for all of it. */
    CASE("9x9 inf block: pass-through at level 1, repaired at level 2");
    m = img_new(25, 25);
    for (int c = 0; c < 3; c++)
        for (int y = 8; y < 17; y++)
            for (int x = 8; x < 17; x++)
                m.c[c][y * 25 + x] = INFINITY;
    bufs(25 * 25);
    CHECK(run(&m, prm(isa, 1, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(count_nonfinite_out(&m) == 3 * 25);
    for (int y = 10; y < 15; y++)
        for (int x = 10; x < 15; x++)
            CHECK(m.o[0][y * 25 + x] == INFINITY);
    oracle(&m, 1, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    CHECK(run(&m, prm(isa, 2, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(count_nonfinite_out(&m) == 0);
    oracle(&m, 2, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    img_free(&m);

    CASE("all +inf image passes through");
    m = img_new(6, 5);
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 30; i++)
            m.c[c][i] = c == 1 ? -INFINITY : INFINITY;
    CHECK(run(&m, prm(isa, 3, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(rep.nonfinite_in == 90);
    CHECK(m.o[0][7] == INFINITY && m.o[1][7] == -INFINITY && m.o[2][29] == INFINITY);
    img_free(&m);
}

/* -0, subnormals, FLT_MAX, negative radiance, 1e-8..1e8 in one image. */
static void test_extreme_values(eaw_isa isa)
{
    eaw_report rep;
    CASE("-0 image gives zeros");
    img m = img_new(9, 8);
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 72; i++)
            m.c[c][i] = -0.0f;
    CHECK(run(&m, prm(isa, 3, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(rep.nonfinite_in == 0);
    int nz = 0;
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 72; i++)
            nz += m.o[c][i] != 0.0f;
    CHECK(nz == 0);
    img_free(&m);

    /* The reference keeps subnormals; the fast paths run with FTZ/DAZ (src/atrous_fast.c) and
     * may flush them to 0: an absolute error below FLT_MIN (1.2e-38), never more. */
    CASE("subnormal constant: kept (reference), |error| < FLT_MIN (fast)");
    m = img_new(11, 7);
    const float sub = FLT_MIN / 64; /* 1.8e-40, subnormal */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 77; i++)
            m.c[c][i] = sub * (float)(c + 1);
    CHECK(run(&m, prm(isa, 3, 0.5f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 77; i++)
            if (isa == EAW_ISA_REFERENCE)
                CHECK(m.o[c][i] == sub * (float)(c + 1));
            else
                CHECK(m.o[c][i] >= 0 && m.o[c][i] <= sub * (float)(c + 1) * (1 + 1e-4));

    CASE("random subnormals: oracle (reference), |error| < FLT_MIN (fast)");
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 77; i++)
            m.c[c][i] = (float)(urand() * FLT_MIN);
    bufs(77);
    CHECK(run(&m, prm(isa, 3, 0.5f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    oracle(&m, 3, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
    if (isa == EAW_ISA_REFERENCE) {
        CHECK(mismatches(&m, buf3, FLT_MIN * 1e-3) == 0);
    } else {
        int bad = 0;
        for (int c = 0; c < 3; c++)
            for (int i = 0; i < 77; i++)
                bad += !(fabsf(m.o[c][i] - buf3[c][i]) < FLT_MIN);
        CHECK(bad == 0);
    }
    img_free(&m);

    /* Up to FLT_MAX/2 every path stays finite. At FLT_MAX itself the reference does, but the
     * fast paths' weights (2^t by a polynomial, relative error 3e-7) can sum to a hair above 1,
     * and FLT_MAX times that rounds to Inf: documented (NUMERICAL BEHAVIOUR), never NaN and
     * never of the other sign. */
    CASE("+-FLT_MAX/2 constants stay finite; +-FLT_MAX: finite (reference), no NaN (fast)");
    for (int big = 0; big < 2; big++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            m = img_new(10, 9);
            float v = sgn * (big ? FLT_MAX : FLT_MAX / 2);
            for (int c = 0; c < 3; c++)
                for (int i = 0; i < 90; i++)
                    m.c[c][i] = v;
            for (int term = 0; term < 2; term++) {
                CHECK(run(&m,
                          term ? prm(isa, 4, 0.5f, 0.3f, 1.0f)
                               : prm(isa, 4, INFINITY, INFINITY, INFINITY),
                          1, 1, NULL) == EAW_OK);
                int bad = 0;
                for (int c = 0; c < 3; c++)
                    for (int i = 0; i < 90; i++) {
                        float o = m.o[c][i];
                        if (!big || isa == EAW_ISA_REFERENCE)
                            bad += !(isfinite(o) && fabs(o / v - 1) <= tol_rel());
                        else
                            bad +=
                                !(isinf(o) ? (o > 0) == (sgn > 0) : fabs(o / v - 1) <= tol_rel());
                    }
                CHECK(bad == 0);
            }
            img_free(&m);
        }

    CASE("FLT_MAX impulse: edge-stopped with a finite sigma, blurred finitely without");
    m = img_new(13, 11);
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 143; i++)
            m.c[c][i] = 0;
    for (int c = 0; c < 3; c++)
        m.c[c][5 * 13 + 6] = FLT_MAX;
    CHECK(run(&m, prm(isa, 3, 1.0f, INFINITY, INFINITY), 0, 0, NULL) == EAW_OK);
    CHECK(fabs(m.o[0][5 * 13 + 6] / FLT_MAX - 1) <= tol_rel() && m.o[2][5 * 13 + 7] == 0 &&
          m.o[1][0] == 0);
    CHECK(count_nonfinite_out(&m) == 0);
    bufs(143);
    CHECK(run(&m, prm(isa, 3, INFINITY, INFINITY, INFINITY), 0, 0, NULL) == EAW_OK);
    CHECK(count_nonfinite_out(&m) == 0);
    plain_atrous(&m, 3, buf3);
    CHECK(mismatches(&m, buf3, FLT_MAX * 1e-3) == 0);
    img_free(&m);

    CASE("+-FLT_MAX checkerboard");
    m = img_new(12, 12);
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 144; i++)
            m.c[c][i] = ((i / 12 + i % 12) & 1) ? FLT_MAX : -FLT_MAX;
    bufs(144);
    CHECK(run(&m, prm(isa, 3, INFINITY, INFINITY, INFINITY), 0, 0, NULL) == EAW_OK);
    CHECK(count_nonfinite_out(&m) == 0);
    plain_atrous(&m, 3, buf3);
    CHECK(mismatches(&m, buf3, FLT_MAX) == 0);
    img_free(&m);

    CASE("negative radiance filtered like any value");
    m = img_new(23, 17);
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 23 * 17; i++)
            m.c[c][i] = (float)(urand() * 2 - 1.5);
    bufs(23 * 17);
    CHECK(run(&m, prm(isa, 4, 0.7f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    oracle(&m, 4, 0.7f, 0.3f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    int neg = 0;
    for (int i = 0; i < 23 * 17; i++)
        neg += m.o[0][i] < 0;
    CHECK(neg > 23 * 17 / 2); /* not clamped */
    img_free(&m);

    CASE("dynamic range 1e-8..1e8 in one image");
    for (int term = 0; term < 2; term++) {
        m = img_new(23, 19);
        for (int c = 0; c < 3; c++)
            for (int i = 0; i < 23 * 19; i++)
                m.c[c][i] = (float)pow(10.0, -8 + 16 * urand());
        float sc = term ? 1.0f : INFINITY;
        CHECK(run(&m, prm(isa, 4, sc, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
        CHECK(rep.nonfinite_in == 0 && count_nonfinite_out(&m) == 0);
        bufs(23 * 19);
        oracle(&m, 4, sc, 0.3f, 1.0f, 1, 1, buf3);
        /* Relative to each pixel's own value: small values next to 1e8 must not be swamped. */
        CHECK(mismatches(&m, buf3, 0) == 0);
        img_free(&m);
    }
}

/* Non-finite normals and positions: the pixel keeps its colour, neighbours ignore it. */
static void test_nonfinite_guides(eaw_isa isa)
{
    CASE("nan normal and inf position pixels");
    img m = img_new(19, 15);
    m.n[0][7 * 19 + 9] = NAN;
    m.p[2][3 * 19 + 4] = INFINITY;
    m.p[1][12 * 19 + 15] = -INFINITY;
    bufs(19 * 15);
    eaw_report rep;
    CHECK(run(&m, prm(isa, 4, 0.5f, 0.3f, 1.0f), 1, 1, &rep) == EAW_OK);
    CHECK(rep.nonfinite_in == 0); /* counts colour only */
    CHECK(count_nonfinite_out(&m) == 0);
    for (int c = 0; c < 3; c++) {
        CHECK(m.o[c][7 * 19 + 9] == m.c[c][7 * 19 + 9]);
        CHECK(m.o[c][3 * 19 + 4] == m.c[c][3 * 19 + 4]);
    }
    oracle(&m, 4, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    /* With that term off the non-finite guide is not looked at. */
    CHECK(run(&m, prm(isa, 4, 0.5f, INFINITY, INFINITY), 1, 1, &rep) == EAW_OK);
    oracle(&m, 4, 0.5f, INFINITY, INFINITY, 0, 0, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    img_free(&m);

    /* Background with infinite positions (right part): it keeps its colour, and the foreground
     * is filtered exactly as if the image ended at its edge. */
    CASE("inf-position background is a separate image");
    const int W = 24, H = 14, FG = 15;
    m = img_new(W, H);
    img fg = img_new(FG, H);
    for (int c = 0; c < 3; c++)
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                if (x >= FG) {
                    m.p[c][y * W + x] = INFINITY;
                    continue;
                }
                fg.c[c][y * FG + x] = m.c[c][y * W + x];
                fg.n[c][y * FG + x] = m.n[c][y * W + x];
                fg.p[c][y * FG + x] = m.p[c][y * W + x];
            }
    CHECK(run(&m, prm(isa, 4, 0.6f, 0.4f, 1.5f), 1, 1, NULL) == EAW_OK);
    CHECK(run(&fg, prm(isa, 4, 0.6f, 0.4f, 1.5f), 1, 1, NULL) == EAW_OK);
    int bad = 0;
    for (int c = 0; c < 3; c++)
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                float got = m.o[c][y * W + x];
                float want = x >= FG ? m.c[c][y * W + x] : fg.o[c][y * FG + x];
                bad += !(fabs((double)got - want) <= tol_rel() * (fabs(want) + 1));
            }
    CHECK(bad == 0);
    img_free(&m);
    img_free(&fg);

    /* A colour-NaN centre whose normal is NaN as well: still repaired (spatial weights only). */
    CASE("nan colour and nan normal on the same pixel");
    m = img_new(11, 11);
    m.c[0][60] = NAN;
    m.n[1][60] = NAN;
    bufs(121);
    CHECK(run(&m, prm(isa, 2, 0.5f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    CHECK(count_nonfinite_out(&m) == 0);
    oracle(&m, 2, 0.5f, 0.3f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    img_free(&m);
}

/* Zero-length and unnormalised normals; positions of magnitude 1e6 and 1e8. */
static void test_degenerate_guides(eaw_isa isa)
{
    CASE("zero normals everywhere = no normal term");
    img m = img_new(16, 12);
    size_t n = 16 * 12;
    for (int c = 0; c < 3; c++)
        memset(m.n[c], 0, n * sizeof(float));
    bufs(n);
    CHECK(run(&m, prm(isa, 4, 0.5f, 0.01f, 1.0f), 1, 1, NULL) == EAW_OK);
    for (int c = 0; c < 3; c++)
        memcpy(buf3[c], m.o[c], n * sizeof(float));
    CHECK(run(&m, prm(isa, 4, 0.5f, INFINITY, 1.0f), 1, 1, NULL) == EAW_OK);
    for (int c = 0; c < 3; c++)
        CHECK(memcmp(buf3[c], m.o[c], n * sizeof(float)) == 0);
    img_free(&m);

    CASE("half zero normals, half unit: the zero ones are a surface of their own");
    m = img_new(16, 12);
    for (int i = 0; i < (int)n; i++) {
        int zero = i % 16 < 8;
        m.n[0][i] = 0;
        m.n[1][i] = 0;
        m.n[2][i] = zero ? 0 : 1;
    }
    CHECK(run(&m, prm(isa, 3, 0.5f, 0.1f, 1.0f), 1, 1, NULL) == EAW_OK);
    CHECK(count_nonfinite_out(&m) == 0);
    oracle(&m, 3, 0.5f, 0.1f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);
    img_free(&m);

    /* Normals are used as given (not normalised): scaling every normal by 5 and σ_n by 5 is
     * the same filter. */
    CASE("unnormalised normals: length is used as given");
    m = img_new(16, 12);
    CHECK(run(&m, prm(isa, 4, 0.5f, 0.2f, 1.0f), 1, 1, NULL) == EAW_OK);
    for (int c = 0; c < 3; c++)
        memcpy(buf3[c], m.o[c], n * sizeof(float));
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            m.n[c][i] *= 4; /* exact in float */
    CHECK(run(&m, prm(isa, 4, 0.5f, 0.8f, 1.0f), 1, 1, NULL) == EAW_OK);
    CHECK(mismatches(&m, buf3, 1) == 0);
    /* ... and not the same filter at the old σ_n (the test can tell). */
    CHECK(run(&m, prm(isa, 4, 0.5f, 0.2f, 1.0f), 1, 1, NULL) == EAW_OK);
    CHECK(differs(&m, buf3, 1) > 0);
    img_free(&m);

    /* Positions near 1e6 (ulp 0.0625) and 1e8 (ulp 8): a shift by a constant that keeps every
     * value exact must not change the result, i.e. differences lose nothing beyond the input's
     * own quantisation. The grid steps are multiples of the ulp so both sets are exact. */
    const double base[2] = {1.0e6, 1.0e8}, q[2] = {0.0625, 8.0};
    for (int k = 0; k < 2; k++) {
        CASE(k ? "positions of magnitude 1e8" : "positions of magnitude 1e6");
        m = img_new(20, 16);
        img far = img_new(20, 16);
        n = 20 * 16;
        for (int c = 0; c < 3; c++)
            for (size_t i = 0; i < n; i++) {
                double v = q[k] * (double)(int)(urand() * 24); /* 0..23 quanta */
                m.p[c][i] = (float)v;
                far.p[c][i] = (float)(base[k] + v);
                CHECK((double)far.p[c][i] == base[k] + v); /* representable, so exact */
                far.c[c][i] = m.c[c][i];
                far.n[c][i] = m.n[c][i];
            }
        float sp = (float)(6 * q[k]);
        CHECK(run(&m, prm(isa, 4, 0.5f, 0.3f, sp), 1, 1, NULL) == EAW_OK);
        CHECK(run(&far, prm(isa, 4, 0.5f, 0.3f, sp), 1, 1, NULL) == EAW_OK);
        CHECK(mismatches(&far, m.o, 1) == 0);
        /* The position term is active at this σ: turning it off changes the result. */
        CHECK(run(&far, prm(isa, 4, 0.5f, 0.3f, INFINITY), 1, 1, NULL) == EAW_OK);
        CHECK(differs(&far, m.o, 1) > 0);
        img_free(&m);
        img_free(&far);
    }
}

/* σ = ∞ is plain à-trous; huge σ the same; tiny σ the identity; σ ≤ 0 an argument error. */
static void test_sigma_limits(eaw_isa isa)
{
    CASE("all sigmas inf = plain B3 a-trous (separable reference)");
    img m = img_new(27, 21);
    size_t n = 27 * 21;
    bufs(n);
    CHECK(run(&m, prm(isa, 5, INFINITY, INFINITY, INFINITY), 1, 1, NULL) == EAW_OK);
    plain_atrous(&m, 5, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);

    CASE("sigma 1e30 = sigma inf");
    CHECK(run(&m, prm(isa, 5, 1e30f, 1e30f, 1e30f), 1, 1, NULL) == EAW_OK);
    CHECK(mismatches(&m, buf3, 1) == 0);

    CASE("sigma_color inf alone");
    CHECK(run(&m, prm(isa, 3, INFINITY, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
    oracle(&m, 3, INFINITY, 0.3f, 1.0f, 1, 1, buf3);
    CHECK(mismatches(&m, buf3, 1) == 0);

    /* Tiny σ: every neighbour of a different colour (normal, position) has weight exp(-huge) =
     * 0, so the result is the input. σ = 1e-45 has σ² = 0 in float: 0/0 must not appear. */
    const float tiny[2] = {1e-30f, 1e-45f};
    for (int k = 0; k < 2; k++) {
        CASE(k ? "sigma 1e-45 (sigma^2 underflows): identity" : "sigma 1e-30: identity");
        for (int term = 0; term < 3; term++) {
            float s[3] = {INFINITY, INFINITY, INFINITY};
            s[term] = tiny[k];
            CHECK(run(&m, prm(isa, 3, s[0], s[1], s[2]), 1, 1, NULL) == EAW_OK);
            /* exact on the reference; h c / h rounds in float on the fast paths */
            if (isa == EAW_ISA_REFERENCE) {
                int diff = 0;
                for (int c = 0; c < 3; c++)
                    diff += memcmp(m.o[c], m.c[c], n * sizeof(float)) != 0;
                CHECK(diff == 0);
            } else {
                CHECK(mismatches(&m, m.c, 0) == 0);
            }
        }
        /* A constant image under tiny σ: all distances are 0, weights 1, still constant. */
        img k2 = img_new(9, 9);
        for (int c = 0; c < 3; c++)
            for (int i = 0; i < 81; i++)
                k2.c[c][i] = 0.5f, k2.n[c][i] = 0.25f, k2.p[c][i] = 2.0f;
        CHECK(run(&k2, prm(isa, 3, tiny[k], tiny[k], tiny[k]), 1, 1, NULL) == EAW_OK);
        CHECK(count_nonfinite_out(&k2) == 0);
        CHECK_NEAR(k2.o[1][40], 0.5, tol_rel());
        img_free(&k2);
    }

    CASE("sigma 0, negative, nan, -inf: argument error");
    const float badv[4] = {0.0f, -1.0f, NAN, -INFINITY};
    for (int k = 0; k < 4; k++)
        for (int term = 0; term < 3; term++) {
            float s[3] = {1, 1, 1};
            s[term] = badv[k];
            CHECK(run(&m, prm(isa, 3, s[0], s[1], s[2]), 1, 1, NULL) == EAW_ERR_ARG);
        }
    img_free(&m);
}

/* 1x1, 1xN, Nx1, odd, prime; levels whose step exceeds the image. */
static void test_sizes(eaw_isa isa)
{
    static const int sz[][2] = {{1, 1}, {1, 37}, {37, 1}, {2, 2}, {7, 5}, {31, 29}, {3, 64}};
    for (size_t k = 0; k < sizeof sz / sizeof sz[0]; k++) {
        char name[64];
        snprintf(name, sizeof name, "size %dx%d", sz[k][0], sz[k][1]);
        CASE(name);
        img m = img_new(sz[k][0], sz[k][1]);
        size_t n = (size_t)m.w * m.h;
        bufs(n);
        CHECK(run(&m, prm(isa, 5, INFINITY, INFINITY, INFINITY), 1, 1, NULL) == EAW_OK);
        plain_atrous(&m, 5, buf3);
        CHECK(mismatches(&m, buf3, 1) == 0);
        CHECK(run(&m, prm(isa, 5, 0.4f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
        oracle(&m, 5, 0.4f, 0.3f, 1.0f, 1, 1, buf3);
        CHECK(mismatches(&m, buf3, 1) == 0);
        if (n == 1) {
            CHECK(run(&m, prm(isa, 30, 0.4f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
            CHECK(m.o[0][0] == m.c[0][0] && m.o[1][0] == m.c[1][0] && m.o[2][0] == m.c[2][0]);
        }
        /* Once 2^i >= max(w, h), level i has only the centre tap in the image: it is the
         * identity, so more levels change nothing (at most 1 ulp each on the fast paths). */
        int i0 = 0;
        while ((1 << i0) < (m.w > m.h ? m.w : m.h))
            i0++;
        CHECK(run(&m, prm(isa, i0 + 1 > 30 ? 30 : i0 + 1, 0.4f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
        for (int c = 0; c < 3; c++)
            memcpy(buf3[c], m.o[c], n * sizeof(float));
        CHECK(run(&m, prm(isa, 30, 0.4f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
        CHECK(mismatches(&m, buf3, 0) == 0);
        img_free(&m);
    }
}

/* Constant stays constant; mean kept on smooth input; output within the neighbourhood range. */
static void test_invariants(eaw_isa isa)
{
    CASE("constant image stays constant (reference: exactly)");
    img m = img_new(33, 26);
    size_t n = 33 * 26;
    const float cv[3] = {0.1f, 3.0f, 12345.678f};
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            m.c[c][i] = cv[c];
    CHECK(run(&m, prm(isa, 5, 0.3f, 0.2f, 0.5f), 1, 1, NULL) == EAW_OK);
    double worst = 0;
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            worst = fmax(worst, fabs((double)m.o[c][i] - cv[c]) / cv[c]);
    if (isa == EAW_ISA_REFERENCE)
        CHECK(worst == 0);
    else
        CHECK(worst <= 1e-6);
    img_free(&m);

    /* Smooth input, plain a-trous: away from the borders the normalised symmetric kernel keeps
     * the mean of a smooth field; over the whole frame the dropped border taps shift it by at
     * most the field's variation across a border strip. The stated bound: 1e-3 relative for a
     * field varying by 10% over the frame, 64x48, 4 levels. */
    CASE("mean preserved on smooth input within 1e-3");
    m = img_new(64, 48);
    n = 64 * 48;
    for (int c = 0; c < 3; c++)
        for (int y = 0; y < 48; y++)
            for (int x = 0; x < 64; x++) {
                m.c[c][y * 64 + x] =
                    (float)(1.0 + 0.05 * sin(2 * M_PI * x / 64.0) * cos(2 * M_PI * y / 48.0));
                m.n[c][y * 64 + x] = c == 2 ? 1.0f : 0.0f;
                m.p[c][y * 64 + x] = (float)(c == 0 ? x * 0.01 : c == 1 ? y * 0.01 : 0);
            }
    for (int term = 0; term < 2; term++) {
        CHECK(run(&m,
                  term ? prm(isa, 4, 0.5f, 0.2f, 1.0f) : prm(isa, 4, INFINITY, INFINITY, INFINITY),
                  1, 1, NULL) == EAW_OK);
        for (int c = 0; c < 3; c++) {
            double a = 0, b = 0;
            for (size_t i = 0; i < n; i++)
                a += m.c[c][i], b += m.o[c][i];
            CHECK(fabs(b / a - 1) <= 1e-3);
        }
    }
    img_free(&m);

    /* N levels reach 2*(2^N - 1) pixels each way; every level is a convex combination, so the
     * output lies within the input's range over that box (exactly, for the reference: rounding
     * a double inside [lo, hi] to float cannot leave it, lo and hi being floats). */
    CASE("output within the range of the input neighbourhood");
    m = img_new(40, 30);
    n = 40 * 30;
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            m.c[c][i] = (float)pow(10.0, 4 * urand() - 2) * (urand() < 0.5 ? -1 : 1);
    for (int levels = 1; levels <= 3; levels++) {
        CHECK(run(&m, prm(isa, levels, 0.8f, 0.3f, 1.0f), 1, 1, NULL) == EAW_OK);
        int reach = 2 * ((1 << levels) - 1), bad = 0;
        for (int c = 0; c < 3; c++)
            for (int y = 0; y < 30; y++)
                for (int x = 0; x < 40; x++) {
                    float lo = INFINITY, hi = -INFINITY;
                    for (int yy = y - reach; yy <= y + reach; yy++)
                        for (int xx = x - reach; xx <= x + reach; xx++) {
                            if (xx < 0 || yy < 0 || xx >= 40 || yy >= 30) continue;
                            lo = fminf(lo, m.c[c][yy * 40 + xx]);
                            hi = fmaxf(hi, m.c[c][yy * 40 + xx]);
                        }
                    float v = m.o[c][y * 40 + x];
                    double slack = isa == EAW_ISA_REFERENCE ? 0 : 1e-5 * (hi - lo);
                    bad += !(v >= lo - slack && v <= hi + slack);
                }
        CHECK(bad == 0);
    }
    img_free(&m);
}

int main(void)
{
    static const eaw_isa all[] = {EAW_ISA_REFERENCE, EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    int ran = 0;
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) {
        cur_isa = all[k];
        img probe = img_new(4, 4);
        eaw_result r = run(&probe, prm(cur_isa, 1, 1, 1, 1), 1, 1, NULL);
        img_free(&probe);
        if (r == EAW_ERR_ISA) {
            printf("isa %s: this CPU lacks it, skipped\n", eaw_isa_name(cur_isa));
            continue;
        }
        if (r == EAW_ERR_UNSUPPORTED) {
            printf("isa %s: not implemented in this build, skipped\n", eaw_isa_name(cur_isa));
            continue;
        }
        CHECK(r == EAW_OK);
        printf("isa %s\n", eaw_isa_name(cur_isa));
        int before = ncases;
        test_nonfinite_colour(cur_isa);
        test_extreme_values(cur_isa);
        test_nonfinite_guides(cur_isa);
        test_degenerate_guides(cur_isa);
        test_sigma_limits(cur_isa);
        test_sizes(cur_isa);
        test_invariants(cur_isa);
        printf("isa %s: %d cases\n", eaw_isa_name(cur_isa), ncases - before);
        ran++;
    }
    CHECK(ran >= 1);
    printf("%d stability cases over %d instruction set(s)\n", ncases, ran);
    for (int c = 0; c < 3; c++)
        free(buf3[c]);
    CHECK_DONE();
}
