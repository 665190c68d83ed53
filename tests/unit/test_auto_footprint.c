/* test_auto_footprint.c: eaw_auto_footprint (auto mode's per-pixel world footprint) against a
 * plain loop of its documented rule, on small and odd sizes, invalid pixels, coincident
 * neighbours and silhouettes, for several thread counts. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "atrous_internal.h"
#include "auto.h"
#include "check.h"
#include "testrand.h"

static uint64_t rng = 0x2545f4914f6cdd1dull;

static double urand(void)
{
    return test_urand(&rng);
}

static int cmpf(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* Distance between pixels a and b, in double (the reference's own arithmetic). */
static double dist(const float *const p[3], size_t a, size_t b)
{
    double s = 0;
    for (int c = 0; c < 3; c++)
        s += ((double)p[c][a] - p[c][b]) * ((double)p[c][a] - p[c][b]);
    return sqrt(s);
}

/* The rule of auto.h: per axis the distance to the nearer valid neighbour, the larger of the two
 * axes (one axis alone where the other has none), the median over pixels that have one, and
 * 1 / f^2 with f below 1e-3 x median (or none) replaced by the median. Returns the median. */
static double reference(const float *const p[3], const float *valid, int w, int h, double *ip)
{
    const size_t n = (size_t)w * h;
    double *f = malloc(n * sizeof *f);
    float *all = malloc((n ? n : 1) * sizeof *all);
    size_t m = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            double fx = INFINITY, fy = INFINITY;
            if (valid[i]) {
                if (x > 0 && valid[i - 1]) fx = fmin(fx, dist(p, i, i - 1));
                if (x + 1 < w && valid[i + 1]) fx = fmin(fx, dist(p, i, i + 1));
                if (y > 0 && valid[i - w]) fy = fmin(fy, dist(p, i, i - w));
                if (y + 1 < h && valid[i + w]) fy = fmin(fy, dist(p, i, i + w));
            }
            f[i] = isinf(fx) ? fy : isinf(fy) ? fx : fmax(fx, fy);
            if (isfinite(f[i]) && f[i] > 0) all[m++] = (float)f[i];
        }
    qsort(all, m, sizeof *all, cmpf);
    double med = m == 0 ? 0 : m % 2 ? all[m / 2] : 0.5 * ((double)all[m / 2 - 1] + all[m / 2]);
    for (size_t i = 0; i < n; i++) {
        double g = isfinite(f[i]) && f[i] > 1e-3 * med ? f[i] : med;
        ip[i] = g > 0 ? 1.0 / (g * g) : 0.0;
    }
    free(f);
    free(all);
    return med;
}

static void one_case(int w, int h, double pinvalid, double pdup)
{
    const size_t n = (size_t)w * h;
    float *pl[3], *valid = malloc(n * sizeof *valid), *ip = malloc(n * sizeof *ip);
    double *ref = malloc(n * sizeof *ref);
    for (int c = 0; c < 3; c++)
        pl[c] = malloc(n * sizeof(float));
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            /* A tilted plane with a step (silhouette) at x = w/2, jittered; some pixels land on
             * the spot of their left neighbour. */
            double z = x < w / 2 ? 1.0 : 40.0;
            pl[0][i] = (float)(0.01 * x + 1e-3 * urand());
            pl[1][i] = (float)(0.01 * y + 1e-3 * urand());
            pl[2][i] = (float)(z + 0.003 * x + 0.002 * y);
            if (x > 0 && urand() < pdup)
                for (int c = 0; c < 3; c++)
                    pl[c][i] = pl[c][i - 1];
            valid[i] = urand() < pinvalid ? 0.0f : 1.0f;
        }
    const float *const pos[3] = {pl[0], pl[1], pl[2]};
    double rmed = reference(pos, valid, w, h, ref);
    float med1 = 0;
    for (int t = 1; t <= 3; t++) {
        float med = eaw_auto_footprint(pos, valid, w, h, t, ip);
        if (t == 1) med1 = med;
        CHECK(med == med1);
        CHECK_NEAR(med, rmed, 1e-6 * rmed);
        int bad = 0;
        for (size_t i = 0; i < n; i++)
            bad += !(fabs(ip[i] - ref[i]) <= 1e-5 * ref[i]);
        if (bad) fprintf(stderr, "%dx%d threads %d: %d pixels differ\n", w, h, t, bad);
        CHECK(bad == 0);
    }
    /* Every ISA's copy of the row loop this CPU runs (auto_footprint.h): the same bits. */
    static const eaw_isa isas[] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    float *ip2 = malloc(n * sizeof *ip2), *raw = malloc(n * sizeof *raw);
    eaw_auto_footprint(pos, valid, w, h, 2, ip);
    const float rawmed = eaw_auto_footprint_raw(pos, valid, w, h, 1, raw);
    for (int k = 0; k < 3; k++) {
        if (!eaw_isa_supported(isas[k])) continue;
        CHECK(eaw_auto_footprint_isa(pos, valid, w, h, 2, isas[k], ip2) == med1);
        CHECK(memcmp(ip, ip2, n * sizeof *ip) == 0);
        CHECK(eaw_auto_footprint_raw_isa(pos, valid, w, h, 2, isas[k], ip2) == rawmed);
        CHECK(memcmp(raw, ip2, n * sizeof *raw) == 0);
    }
    free(ip2);
    free(raw);
    for (int c = 0; c < 3; c++)
        free(pl[c]);
    free(valid);
    free(ip);
    free(ref);
}

int main(void)
{
    static const int sizes[][2] = {{1, 1}, {2, 1},   {1, 2},   {2, 3},    {3, 2},
                                   {5, 4}, {37, 23}, {130, 7}, {301, 211}};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        one_case(sizes[k][0], sizes[k][1], 0.0, 0.0);
        one_case(sizes[k][0], sizes[k][1], 0.3, 0.05);
    }
    printf("footprint: %zu sizes against the plain rule, threads 1-3, every ISA's bits\n",
           sizeof sizes / sizeof sizes[0]);
    CHECK_DONE();
}
