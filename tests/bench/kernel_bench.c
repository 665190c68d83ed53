/* kernel_bench.c: times eaw_filter on a synthetic 1920x1080 frame (colour + normal + position)
 * per ISA and thread count and prints medians; a standalone program, not a test.
 * usage: kernel_bench [RUNS [WIDTH HEIGHT [LEVELS]]]   (KERNEL_BENCH_REF=0 skips the literal
 * reference, which takes seconds per run) */
#include "eaw.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct timing {
    double wall, cpu; /* medians: seconds_filter, and CPU seconds of all threads */
} timing;

/* Medians over runs calls; wall = 0 when the ISA is not available, < 0 on error. */
static timing bench_cd(const eaw_frame *f, float *const out[3], eaw_isa isa, int threads,
                       int levels, int runs, eaw_color_distance cd)
{
    eaw_params p;
    eaw_params_default(&p);
    p.levels = levels;
    p.isa = isa;
    p.threads = threads;
    p.sigma_color = 0.5f;
    p.sigma_normal = 0.2f;
    p.sigma_position = 0.3f;
    p.color_distance = cd;
    double t[64], c[64];
    timing r = {0, 0};
    for (int k = 0; k < runs; k++) {
        eaw_report rep;
        double c0 = cpu_now();
        eaw_result res = eaw_filter(f, out, &p, &rep);
        c[k] = cpu_now() - c0;
        if (res != EAW_OK) {
            r.wall = res == EAW_ERR_ISA ? 0 : -1;
            return r;
        }
        t[k] = rep.seconds_filter;
    }
    qsort(t, (size_t)runs, sizeof t[0], cmp);
    qsort(c, (size_t)runs, sizeof c[0], cmp);
    r.wall = t[runs / 2];
    r.cpu = c[runs / 2];
    return r;
}

static timing bench(const eaw_frame *f, float *const out[3], eaw_isa isa, int threads, int levels,
                    int runs)
{
    return bench_cd(f, out, isa, threads, levels, runs, EAW_COLOR_DISTANCE_LINEAR);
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
    float *out[3], *col[3], *nrm[3], *pos[3];
    for (int c = 0; c < 3; c++) {
        f.color[c] = col[c] = mem + c * n;
        f.normal[c] = nrm[c] = mem + (3 + c) * n;
        f.position[c] = pos[c] = mem + (6 + c) * n;
        out[c] = mem + (9 + c) * n;
    }
    /* Scene-like: three surfaces split by edges, a shading gradient, Monte Carlo-like noise
     * with fireflies, one normal and a world position per surface. */
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            int surf = x < w / 3 ? 0 : y < h / 2 ? 1 : 2;
            float shade = 0.2f + 0.6f * (float)x / w;
            for (int c = 0; c < 3; c++) {
                float noise = frand() < 0.05f ? 4.0f * frand() : frand() * 0.3f;
                col[c][i] = shade * (0.3f + 0.3f * ((surf + c) % 3)) + noise;
                nrm[c][i] = c == surf ? 1.0f : 0.0f;
            }
            pos[0][i] = surf == 0 ? 1.0f : (float)x / w * 4.0f;
            pos[1][i] = surf == 1 ? 2.0f : (float)y / h * 3.0f;
            pos[2][i] = surf == 2 ? 3.0f : 5.0f + (float)x / w;
        }
    char load[64] = "?\n";
    FILE *la = fopen("/proc/loadavg", "r");
    if (la) {
        if (!fgets(load, sizeof load, la)) strcpy(load, "?\n");
        fclose(la);
    }
    printf("kernel_bench: %dx%d, %d levels, colour+normal+position, medians of %d runs\n", w, h,
           levels, runs);
    printf("best ISA on this CPU: %s; load average at start: %s", eaw_isa_name(eaw_isa_detect()),
           load);
    printf("(wall = report.seconds_filter; cpu = CPU time of all threads: on a busy machine the "
           "wall time of 2 threads overstates the filter's own cost)\n");
    const eaw_isa isas[] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    double best2 = 0;
    for (int k = 0; k < 3; k++) {
        timing t1 = bench(&f, out, isas[k], 1, levels, runs);
        timing t2 = bench(&f, out, isas[k], 2, levels, runs);
        if (t1.wall == 0) {
            printf("%-9s not supported by this CPU\n", eaw_isa_name(isas[k]));
            continue;
        }
        if (t1.wall < 0 || t2.wall < 0) {
            printf("%-9s failed\n", eaw_isa_name(isas[k]));
            continue;
        }
        printf("%-9s 1 thread: wall %7.1f ms cpu %7.1f ms | 2 threads: wall %7.1f ms cpu %7.1f "
               "ms | scaling %.2fx | %.2f ns/pixel/level (2 threads)\n",
               eaw_isa_name(isas[k]), 1e3 * t1.wall, 1e3 * t1.cpu, 1e3 * t2.wall, 1e3 * t2.cpu,
               t1.wall / t2.wall, 1e9 * t2.wall / ((double)n * levels));
        if (isas[k] == eaw_isa_detect()) best2 = t2.wall;
    }
    if (best2 > 0) { /* the log colour distance (issue 9): T(c) planes per level */
        timing tl = bench_cd(&f, out, eaw_isa_detect(), 2, levels, runs, EAW_COLOR_DISTANCE_LOG);
        printf("%-9s --color-distance log, 2 threads: wall %7.1f ms cpu %7.1f ms (%.2fx linear)\n",
               eaw_isa_name(eaw_isa_detect()), 1e3 * tl.wall, 1e3 * tl.cpu, tl.wall / best2);
    }
    const char *ref = getenv("KERNEL_BENCH_REF");
    if (!ref || strcmp(ref, "0")) {
        int rr = runs < 3 ? runs : 3;
        timing tr = bench(&f, out, EAW_ISA_REFERENCE, 2, levels, rr);
        printf("reference 2 threads: wall %7.1f ms cpu %7.1f ms (median of %d) | speed-up of %s "
               "(2 threads): %.1fx\n",
               1e3 * tr.wall, 1e3 * tr.cpu, rr, eaw_isa_name(eaw_isa_detect()),
               best2 > 0 ? tr.wall / best2 : 0);
    }
    free(mem);
    return 0;
}
