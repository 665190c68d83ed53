/* kernel_bench.c: times eaw_filter on a synthetic 1920x1080 frame (colour + normal + position)
 * per ISA and thread count, and prints medians; a standalone program, not a test.
 * usage: kernel_bench [RUNS [WIDTH HEIGHT [LEVELS]]]   (env KERNEL_BENCH_REF=0 skips the
 * literal reference, which takes seconds per run) */
#include "eaw.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint32_t rng = 7u;
static float frand(void)
{
    rng = rng * 1664525u + 1013904223u;
    return (float)(rng >> 8) / 16777216.0f;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median seconds_filter of runs calls; 0 when the ISA is not available. */
static double bench(const eaw_frame *f, float *const out[3], eaw_isa isa, int threads, int levels,
                    int runs)
{
    eaw_params p;
    eaw_params_default(&p);
    p.levels = levels;
    p.isa = isa;
    p.threads = threads;
    p.sigma_color = 0.5f;
    p.sigma_normal = 0.2f;
    p.sigma_position = 0.3f;
    double t[64];
    for (int r = 0; r < runs; r++) {
        eaw_report rep;
        eaw_result res = eaw_filter(f, out, &p, &rep);
        if (res != EAW_OK) return res == EAW_ERR_ISA ? 0 : -1;
        t[r] = rep.seconds_filter;
    }
    qsort(t, (size_t)runs, sizeof t[0], cmp);
    return t[runs / 2];
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 7;
    int w = argc > 3 ? atoi(argv[2]) : 1920, h = argc > 3 ? atoi(argv[3]) : 1080;
    int levels = argc > 4 ? atoi(argv[4]) : 5;
    if (runs < 1 || runs > 63 || w < 1 || h < 1) return 2;
    size_t n = (size_t)w * h;
    float *mem = malloc(12 * n * sizeof(float));
    if (!mem) return 1;
    eaw_frame f;
    memset(&f, 0, sizeof f);
    f.width = w;
    f.height = h;
    float *out[3];
    /* A scene-like frame: three surfaces split by edges, shading gradients, Monte Carlo-like
     * noise in colour, unit normals and world positions per surface. */
    for (int c = 0; c < 3; c++) {
        f.color[c] = mem + c * n;
        f.normal[c] = mem + (3 + c) * n;
        f.position[c] = mem + (6 + c) * n;
        out[c] = mem + (9 + c) * n;
    }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            int surf = x < w / 3 ? 0 : y < h / 2 ? 1 : 2;
            float shade = 0.2f + 0.6f * (float)x / w;
            for (int c = 0; c < 3; c++) {
                float noise = frand() < 0.05f ? 4.0f * frand() : frand() * 0.3f;
                ((float *)f.color[c])[i] = shade * (0.3f + 0.3f * ((surf + c) % 3)) + noise;
                ((float *)f.normal[c])[i] = c == surf ? 1.0f : 0.0f;
            }
            ((float *)f.position[0])[i] = surf == 0 ? 1.0f : (float)x / w * 4.0f;
            ((float *)f.position[1])[i] = surf == 1 ? 2.0f : (float)y / h * 3.0f;
            ((float *)f.position[2])[i] = surf == 2 ? 3.0f : 5.0f + (float)x / w;
        }
    printf("kernel_bench: %dx%d, %d levels, colour+normal+position, median of %d runs "
           "(seconds_filter)\n",
           w, h, levels, runs);
    printf("best ISA on this CPU: %s\n", eaw_isa_name(eaw_isa_detect()));
    const eaw_isa isas[] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    double fast2 = 0, fast1 = 0;
    for (int k = 0; k < 3; k++) {
        double t1 = bench(&f, out, isas[k], 1, levels, runs);
        double t2 = bench(&f, out, isas[k], 2, levels, runs);
        if (t1 == 0) {
            printf("%-9s not supported by this CPU\n", eaw_isa_name(isas[k]));
            continue;
        }
        printf("%-9s 1 thread %8.1f ms   2 threads %8.1f ms   scaling %.2fx   %.2f ns/pixel/level "
               "(2 threads)\n",
               eaw_isa_name(isas[k]), 1e3 * t1, 1e3 * t2, t1 / t2, 1e9 * t2 / ((double)n * levels));
        if (t2 > 0 && isas[k] == eaw_isa_detect()) {
            fast1 = t1;
            fast2 = t2;
        }
    }
    const char *ref = getenv("KERNEL_BENCH_REF");
    if (!ref || strcmp(ref, "0")) {
        int rr = runs < 3 ? runs : 3;
        double tr = bench(&f, out, EAW_ISA_REFERENCE, 2, levels, rr);
        printf("reference 2 threads %8.1f ms (median of %d)   speed-up of %s: %.1fx\n", 1e3 * tr,
               rr, eaw_isa_name(eaw_isa_detect()), fast2 > 0 ? tr / fast2 : 0);
    }
    (void)fast1;
    free(mem);
    return 0;
}
