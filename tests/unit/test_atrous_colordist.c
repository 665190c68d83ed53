/* test_atrous_colordist.c: the log colour distance (EAW_COLOR_DISTANCE_LOG) of eaw_filter, on
 * real scene data, against an independent double-precision loop of its definition; fast paths
 * against the reference, thread and ISA bit-identity, argument checks, non-finite colour. */
#include "check.h"
#include "aov.h"
#include "eaw.h"
#include "imageio.h"

#include <string.h>

typedef struct scene {
    int w, h;
    const float *pl[3][3]; /* colour, normal, position planes (NULL when absent) */
    eaw_exr *f;
} scene;

static int load(const char *path, scene *s)
{
    char err[1024];
    eaw_aov_overrides ov;
    eaw_aov_map m;
    memset(&ov, 0, sizeof ov);
    memset(s, 0, sizeof *s);
    if (eaw_image_open(path, 0, &s->f, NULL, err, sizeof err) != EAW_OK ||
        eaw_aov_detect(s->f, &ov, &m, err, sizeof err) != EAW_OK) {
        printf("%s: %s\n", path, err);
        return 0;
    }
    for (int k = 0; k < 3; k++) {
        const eaw_aov_ref *r = &m.aov[k];
        if (r->part < 0) continue;
        const char *names[3];
        int nn = eaw_aov_channel_names(s->f, r, names);
        if (eaw_exr_load(s->f, r->part, names, nn, err, sizeof err) != EAW_OK) {
            printf("%s: %s\n", path, err);
            return 0;
        }
        for (int i = 0; i < 3; i++)
            s->pl[k][i] = s->f->parts[r->part].channels[r->chan[i]].data;
    }
    s->w = s->f->parts[m.aov[0].part].width;
    s->h = s->f->parts[m.aov[0].part].height;
    return 1;
}

/* The definition, written out independently: DESIGN filter contract with
 * w_c = exp(-sum_k (T(c_k(p)) - T(c_k(q)))^2 / sc^2), T(c) = sign(c) ln(1 + |c|), averaging the
 * linear colour; finite input only. */
static double T(double c)
{
    return c < 0 ? -log(1.0 + -c) : log(1.0 + c);
}

static void oracle(const scene *s, const float *col[3], int levels, double sc, double sn, double sp,
                   float *out[3])
{
    static const double k[5] = {0.0625, 0.25, 0.375, 0.25, 0.0625};
    const int w = s->w, h = s->h;
    const size_t n = (size_t)w * h;
    double *a = malloc(3 * n * sizeof(double)), *b = malloc(3 * n * sizeof(double));
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            a[c * n + i] = col[c][i];
    for (int lv = 0; lv < levels; lv++) {
        const int st = 1 << lv;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                const size_t p = (size_t)y * w + x;
                double num[3] = {0, 0, 0}, den = 0;
                for (int j = -2; j <= 2; j++)
                    for (int i = -2; i <= 2; i++) {
                        const int qx = x + i * st, qy = y + j * st;
                        if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                        const size_t q = (size_t)qy * w + qx;
                        double e = 0;
                        for (int c = 0; c < 3; c++) {
                            double d = T(a[c * n + p]) - T(a[c * n + q]);
                            e += d * d / (sc * sc);
                            if (s->pl[1][0]) {
                                d = (double)s->pl[1][c][p] - s->pl[1][c][q];
                                e += d * d / ((double)st * st * sn * sn);
                            }
                            if (s->pl[2][0]) {
                                d = (double)s->pl[2][c][p] - s->pl[2][c][q];
                                e += d * d / (sp * sp);
                            }
                        }
                        const double wt = k[i + 2] * k[j + 2] * exp(-e);
                        den += wt;
                        for (int c = 0; c < 3; c++)
                            num[c] += wt * a[c * n + q];
                    }
                for (int c = 0; c < 3; c++)
                    b[c * n + p] = num[c] / den;
            }
        double *t = a;
        a = b;
        b = t;
    }
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            out[c][i] = (float)a[c * n + i];
    free(a);
    free(b);
}

static eaw_result run(const scene *s, const float *col[3], eaw_isa isa, int threads,
                      eaw_color_distance cd, float sc, float *out[3], eaw_report *rep)
{
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = s->w;
    f.height = s->h;
    for (int c = 0; c < 3; c++) {
        f.color[c] = col[c];
        f.normal[c] = s->pl[1][c];
        f.position[c] = s->pl[2][c];
    }
    eaw_params p;
    eaw_params_default(&p);
    p.isa = isa;
    p.threads = threads;
    p.color_distance = cd;
    p.sigma_color = sc;
    p.sigma_normal = 0.2f;
    p.sigma_position = 0.5f;
    return eaw_filter(&f, out, &p, rep);
}

typedef struct planes {
    float *o[3];
} planes;

static planes planes_new(size_t n)
{
    planes p;
    for (int c = 0; c < 3; c++)
        p.o[c] = malloc(n * sizeof(float));
    return p;
}

static void planes_free(planes *p)
{
    for (int c = 0; c < 3; c++)
        free(p->o[c]);
}

static double maxdiff(const planes *a, const planes *b, size_t n)
{
    double m = 0;
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            m = fmax(m, fabs((double)a->o[c][i] - b->o[c][i]));
    return m;
}

static int same_bits(const planes *a, const planes *b, size_t n)
{
    for (int c = 0; c < 3; c++)
        if (memcmp(a->o[c], b->o[c], n * sizeof(float))) return 0;
    return 1;
}

/* Finite colour range max - min, the tolerance's scale (issue 5). */
static double range(const float *const col[3], size_t n)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            if (isfinite(col[c][i])) lo = fmin(lo, col[c][i]), hi = fmax(hi, col[c][i]);
    return hi - lo;
}

static const eaw_isa fast[3] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};

static void test_scene(const char *path, int levels, int nsig)
{
    scene s;
    if (!load(path, &s)) {
        CHECK(0);
        return;
    }
    const size_t n = (size_t)s.w * s.h;
    const float **col = s.pl[0];
    const double tol = 1e-5 * range(col, n);
    planes want = planes_new(n), got = planes_new(n), lin = planes_new(n), ref = planes_new(n);
    const float sigmas[2] = {0.25f, 1.0f};
    for (int si = 0; si < nsig; si++) {
        const float sc = sigmas[si];
        oracle(&s, col, levels, sc, 0.2, 0.5, want.o);
        CHECK(run(&s, col, EAW_ISA_REFERENCE, 2, EAW_COLOR_DISTANCE_LOG, sc, ref.o, NULL) ==
              EAW_OK);
        double d = maxdiff(&ref, &want, n);
        printf("%s sigma_c %g: reference vs oracle %.3g (range %.3g)\n", path, sc, d, tol * 1e5);
        CHECK(d <= 1e-6 * tol * 1e5);
        /* The option changes the result: log against linear, reference path. */
        CHECK(run(&s, col, EAW_ISA_REFERENCE, 2, EAW_COLOR_DISTANCE_LINEAR, sc, lin.o, NULL) ==
              EAW_OK);
        d = maxdiff(&lin, &want, n);
        printf("  linear vs log: %.3g\n", d);
        CHECK(d > 100 * tol);
        for (int k = 0; k < 3; k++) {
            eaw_report rep;
            eaw_result r = run(&s, col, fast[k], 1, EAW_COLOR_DISTANCE_LOG, sc, got.o, &rep);
            if (r == EAW_ERR_ISA) continue;
            CHECK(r == EAW_OK && rep.isa_used == fast[k]);
            d = maxdiff(&got, &want, n);
            printf("  %s vs oracle %.3g (tol %.3g)\n", eaw_isa_name(fast[k]), d, tol);
            CHECK(d <= tol);
            for (int t = 2; t <= 3; t++) {
                CHECK(run(&s, col, fast[k], t, EAW_COLOR_DISTANCE_LOG, sc, lin.o, NULL) == EAW_OK);
                CHECK(same_bits(&got, &lin, n));
            }
            if (fast[k] == EAW_ISA_AVX512) { /* same arithmetic as AVX2 (both FMA) */
                CHECK(run(&s, col, EAW_ISA_AVX2, 2, EAW_COLOR_DISTANCE_LOG, sc, lin.o, NULL) ==
                      EAW_OK);
                CHECK(same_bits(&got, &lin, n));
            }
        }
    }
    planes_free(&want);
    planes_free(&got);
    planes_free(&lin);
    planes_free(&ref);
    eaw_exr_close(s.f);
}

/* σ_c = INFINITY: no colour term, so the distance is irrelevant and the bits equal linear's. */
static void test_off_and_args(const char *path)
{
    scene s;
    if (!load(path, &s)) {
        CHECK(0);
        return;
    }
    const size_t n = (size_t)s.w * s.h;
    planes a = planes_new(n), b = planes_new(n);
    for (int k = 0; k < 3; k++) {
        if (run(&s, s.pl[0], fast[k], 2, EAW_COLOR_DISTANCE_LOG, INFINITY, a.o, NULL) ==
            EAW_ERR_ISA)
            continue;
        CHECK(run(&s, s.pl[0], fast[k], 2, EAW_COLOR_DISTANCE_LINEAR, INFINITY, b.o, NULL) ==
              EAW_OK);
        CHECK(same_bits(&a, &b, n));
    }
    CHECK(run(&s, s.pl[0], EAW_ISA_AUTO, 2, (eaw_color_distance)2, 1.0f, a.o, NULL) == EAW_ERR_ARG);
    CHECK(run(&s, s.pl[0], EAW_ISA_REFERENCE, 2, (eaw_color_distance)-1, 1.0f, a.o, NULL) ==
          EAW_ERR_ARG);
    eaw_params p;
    eaw_params_default(&p);
    CHECK(p.color_distance == EAW_COLOR_DISTANCE_LINEAR);
    planes_free(&a);
    planes_free(&b);
    eaw_exr_close(s.f);
}

/* Non-finite colour follows the same rules as in linear mode: fast paths match the reference
 * (whose rules the numpy test checks) and the count is the same. */
static void test_nonfinite(const char *path)
{
    scene s;
    if (!load(path, &s)) {
        CHECK(0);
        return;
    }
    const size_t n = (size_t)s.w * s.h;
    planes c = planes_new(n), ref = planes_new(n), got = planes_new(n);
    for (int k = 0; k < 3; k++)
        memcpy(c.o[k], s.pl[0][k], n * sizeof(float));
    c.o[0][5 * s.w + 7] = NAN;
    c.o[1][17 * s.w + 30] = INFINITY;
    c.o[2][s.h / 2 * s.w + s.w - 1] = -INFINITY;
    c.o[1][0] = NAN;
    const float *col[3] = {c.o[0], c.o[1], c.o[2]};
    const double tol = 1e-5 * range(col, n);
    eaw_report rep;
    CHECK(run(&s, col, EAW_ISA_REFERENCE, 2, EAW_COLOR_DISTANCE_LOG, 0.5f, ref.o, &rep) == EAW_OK);
    CHECK(rep.nonfinite_in == 4);
    for (int k = 0; k < 3; k++) {
        if (run(&s, col, fast[k], 2, EAW_COLOR_DISTANCE_LOG, 0.5f, got.o, &rep) == EAW_ERR_ISA)
            continue;
        CHECK(rep.nonfinite_in == 4);
        int finite = 1;
        for (int ch = 0; ch < 3; ch++)
            for (size_t i = 0; i < n; i++)
                finite &= isfinite(got.o[ch][i]) != 0;
        CHECK(finite);
        double d = maxdiff(&got, &ref, n);
        printf("non-finite input, %s vs reference %.3g (tol %.3g)\n", eaw_isa_name(fast[k]), d,
               tol);
        CHECK(d <= tol);
    }
    planes_free(&c);
    planes_free(&ref);
    planes_free(&got);
    eaw_exr_close(s.f);
}

int main(void)
{
    const char *root = getenv("ROOT");
    char path[4096];
    snprintf(path, sizeof path, "%s/tests/data/blender34_4spp.exr", root ? root : ".");
    test_scene(path, 5, 2);
    test_off_and_args(path);
    test_nonfinite(path);
    /* A tracer scene (make testdata) when present: larger, so every level has an interior. */
    snprintf(path, sizeof path, "%s/testdata/box_4spp.exr", root ? root : ".");
    FILE *f = fopen(path, "rb");
    if (f) {
        fclose(f);
        test_scene(path, 5, 1); /* one sigma: the oracle is slow under sanitizers */
    } else {
        printf("%s absent (make testdata): tracer scene skipped\n", path);
    }
    CHECK_DONE();
}
