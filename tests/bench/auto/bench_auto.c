/* bench_auto.c: literal mode over an oracle sigma grid against auto mode, on the tracer scenes:
 * relMSE and SSIM against the references, and filter times. */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "auto.h"
#include "eaw.h"
#include "exrio.h"
#include "metrics.h"

#include "bench_img.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void metrics(const img *ref, const float *const t[3], double *rel, double *ssim)
{
    eaw_metrics_opts o;
    eaw_metrics_opts_default(&o);
    o.ssim = 1;
    eaw_metrics mm;
    eaw_metrics_compute(ref->col, t, 3, ref->w, ref->h, NULL, NULL, &o, &mm);
    *rel = mm.relmse;
    *ssim = mm.ssim;
}

/* Runs the filter `reps` times (best time kept); returns 0 on failure. */
static int run(const eaw_frame *fr, const eaw_params *p, float *out[3], eaw_report *rep, int reps,
               double *secs)
{
    *secs = INFINITY;
    for (int r = 0; r < reps; r++) {
        double t0 = now_s();
        eaw_result e = eaw_filter(fr, out, p, rep);
        double t = now_s() - t0;
        if (e != EAW_OK) {
            fprintf(stderr, "bench_auto: filter: %s\n", eaw_result_string(e));
            return 0;
        }
        if (t < *secs) *secs = t;
    }
    return 1;
}

/* Auto-mode variants from "key=value,key=value" (levels, sl, sn, kp, est, lauto, noalb, novar,
 * noskip, falb, alltaps, ws, isa) into p and the VF_* bits of *frm: noalb 1 leaves the albedo out
 * of the frame, novar 1 the variance AOV (so that auto mode estimates the variance, as for a
 * Blender file), ws 1 (--time-1080 only) runs auto mode with one eaw_workspace kept across the
 * rounds, as a sequence of frames does; falb 1 is force_albedo (no detail test). */
enum { VF_NOALB = 1, VF_NOVAR = 2, VF_WS = 4 };

static void apply_variant(const char *v, eaw_params *p, int *frm)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", v);
    char *sv = NULL;
    for (char *tok = strtok_r(buf, ",", &sv); tok; tok = strtok_r(NULL, ",", &sv)) {
        char *eq = strchr(tok, '=');
        if (!eq) continue;
        *eq = 0;
        double x = atof(eq + 1);
        if (!strcmp(tok, "levels")) p->levels = (int)x;
        if (!strcmp(tok, "sl")) p->sigma_luminance = (float)x;
        if (!strcmp(tok, "sn")) p->auto_sigma_normal = (float)x;
        if (!strcmp(tok, "kp")) p->position_scale = (float)x;
        if (!strcmp(tok, "est")) p->variance_estimator = (int)x;
        if (!strcmp(tok, "lauto")) p->levels_auto = (int)x;
        if (!strcmp(tok, "noalb")) *frm = x != 0 ? *frm | VF_NOALB : *frm & ~VF_NOALB;
        if (!strcmp(tok, "novar")) *frm = x != 0 ? *frm | VF_NOVAR : *frm & ~VF_NOVAR;
        if (!strcmp(tok, "noskip")) p->no_skip = (int)x;
        if (!strcmp(tok, "falb")) p->force_albedo = (int)x;
        if (!strcmp(tok, "alltaps")) p->all_taps = (int)x;
        if (!strcmp(tok, "ws")) *frm = x != 0 ? *frm | VF_WS : *frm & ~VF_WS;
        if (!strcmp(tok, "isa")) p->isa = (eaw_isa)x; /* the eaw_isa number: 3 AVX2, 4 AVX-512 */
    }
}

static double cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double thread_cpu_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_of(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void print_load(const char *when)
{
    FILE *f = fopen("/proc/loadavg", "r");
    char buf[128] = "?";
    if (f) {
        if (!fgets(buf, sizeof buf, f)) buf[0] = 0;
        fclose(f);
    }
    buf[strcspn(buf, "\n")] = 0;
    printf("  load average (%s): %s\n", when, buf);
}

/* 1080p timing: literal (EAW_ISA_AUTO, the same 5 levels) and each auto variant run in turn,
 * reps rounds, so that the machine's load hits all of them alike; medians of wall and CPU
 * (all threads) seconds, and the median of the per-round ratios. When a variant keeps a
 * workspace, literal mode runs with one of its own too (the row "literal ws"), and those
 * variants' ratios are against it: literal's scratch from the heap is reused memory in a warm
 * loop but not always (fresh pages when the heap was trimmed, on a machine whose page faults
 * were slow they cost literal up to a third of its time), so like is compared with like. */
static int time_1080(const char *dir, const char *const *variants, int nvar, int reps, int cold,
                     int threads)
{
    char path[512];
    snprintf(path, sizeof path, "%s/atrium_1080p_4spp.exr", dir);
    img m;
    if (!load("bench_auto", path, &m, 1)) return 1;
    size_t n = (size_t)m.w * m.h;
    float *o[3] = {malloc(n * 4), malloc(n * 4), malloc(n * 4)};
    enum { MAXV = 18, MAXR = 64 };
    int any_ws = 0;
    for (int v = 0; v < nvar; v++) {
        eaw_params p;
        int frm = 0;
        eaw_params_default(&p);
        apply_variant(variants[v], &p, &frm);
        any_ws |= (frm & VF_WS) != 0;
    }
    const int lws = any_ws ? nvar + 1 : -1; /* the index of literal with a workspace */
    int uses_ws[MAXV] = {0};
    if (reps < 1) reps = 1;
    if (reps > MAXR) reps = MAXR;
    static double wall[MAXV][MAXR], cpu[MAXV][MAXR], ratio[MAXV][MAXR];
    eaw_workspace *ws[MAXV] = {NULL};
    int lv[MAXV] = {0};
    eaw_isa isa[MAXV];
    char nth[32] = "all threads";
    if (threads) snprintf(nth, sizeof nth, "%d thread%s", threads, threads > 1 ? "s" : "");
    printf("1080p timing (%dx%d, 5 levels, %d interleaved rounds, medians, %s%s)\n", m.w, m.h, reps,
           nth, cold ? "; cold: the heap trimmed before every call, as in a single-frame run" : "");
    print_load("start");
    for (int r = 0; r < reps; r++)
        for (int v = 0; v <= nvar + any_ws; v++) {
            eaw_params p;
            eaw_params_default(&p);
            p.threads = threads;
            eaw_frame fr;
            int frm = v == lws ? VF_WS : 0;
            if (v == 0 || v == lws) {
                p.sigma_color = 0.5f;
                p.sigma_position = 0.25f;
                p.sigma_normal = 0.3f;
            } else {
                p.mode = EAW_MODE_AUTO;
                apply_variant(variants[v - 1], &p, &frm);
            }
            frame_of(&m, &fr, !(frm & VF_NOALB));
            if (frm & VF_NOVAR) fr.variance = NULL;
            if ((frm & VF_WS) && !ws[v] && eaw_workspace_new(&ws[v]) != EAW_OK) return 1;
            /* Cold: scratch memory comes fresh from the system, zeroed on first touch, for
             * literal mode too (its planes otherwise come back from the heap). */
            if (cold) malloc_trim(0);
            eaw_report rep;
            double c0 = cpu_s(), t0 = now_s();
            if (eaw_filter_ws(&fr, o, &p, &rep, ws[v]) != EAW_OK) return 1;
            wall[v][r] = now_s() - t0;
            cpu[v][r] = cpu_s() - c0;
            uses_ws[v] = (frm & VF_WS) != 0;
            lv[v] = rep.levels_run;
            isa[v] = rep.isa_used;
        }
    print_load("end");
    for (int r = 0; r < reps; r++)
        for (int v = 0; v <= nvar + any_ws; v++)
            ratio[v][r] = wall[v][r] / wall[uses_ws[v] && v != lws ? lws : 0][r];
    double wl = median_of(wall[0], reps), cl = median_of(cpu[0], reps);
    printf("  literal  %-8s wall %.3f s  cpu %.3f s\n", eaw_isa_name(isa[0]), wl, cl);
    double wlw = wl, clw = cl;
    if (any_ws) {
        wlw = median_of(wall[lws], reps), clw = median_of(cpu[lws], reps);
        printf("  literal  %-8s wall %.3f s  cpu %.3f s  wall/literal %.2fx (per-round median "
               "%.2fx)  [ws=1]\n",
               eaw_isa_name(isa[lws]), wlw, clw, wlw / wl, median_of(ratio[lws], reps));
    }
    for (int v = 1; v <= nvar; v++) {
        double wa = median_of(wall[v], reps), ca = median_of(cpu[v], reps);
        const double bw = uses_ws[v] ? wlw : wl, bc = uses_ws[v] ? clw : cl;
        printf("  auto     %-8s wall %.3f s  cpu %.3f s  wall/literal%s %.2fx (per-round median "
               "%.2fx)  cpu/literal %.2fx  levels_run %d  [%s]\n",
               eaw_isa_name(isa[v]), wa, ca, uses_ws[v] ? " ws" : "", wa / bw,
               median_of(ratio[v], reps), ca / bc, lv[v], variants[v - 1]);
    }
    for (int c = 0; c < 3; c++)
        free(o[c]);
    for (int v = 0; v <= nvar + any_ws; v++)
        eaw_workspace_free(ws[v]);
    return 0;
}

/* The skips, per scene and spp: auto mode with its skips, with --no-skip (tile and constant-term
 * skips off), and --levels auto (at most the same 5 levels) against 5 fixed levels; medians of
 * reps interleaved runs (CPU time of one thread), and the relative change of relMSE. */
static int skips_table(const char *dir, const char *scenes, const char *spps, int reps)
{
    enum { MAXR = 64 };
    if (reps < 1) reps = 1;
    if (reps > MAXR) reps = MAXR;
    printf("%-8s %4s %9s %9s %9s %7s %9s %8s %9s %9s %8s\n", "scene", "spp", "t.skip", "t.noskip",
           "saved", "tiles", "relMSE.d", "terms", "t.lauto", "saved", "relMSE.d");
    char sc[512];
    snprintf(sc, sizeof sc, "%s", scenes);
    char *ssv = NULL;
    for (char *s = strtok_r(sc, ",", &ssv); s; s = strtok_r(NULL, ",", &ssv)) {
        char path[512], sp[64];
        snprintf(path, sizeof path, "%s/%s_ref.exr", dir, s);
        img ref;
        if (!load("bench_auto", path, &ref, 0)) return 1;
        snprintf(sp, sizeof sp, "%s", spps);
        char *psv = NULL;
        for (char *q = strtok_r(sp, ",", &psv); q; q = strtok_r(NULL, ",", &psv)) {
            int spp = atoi(q);
            snprintf(path, sizeof path, "%s/%s_%dspp.exr", dir, s, spp);
            img m;
            if (!load("bench_auto", path, &m, 1)) return 1;
            size_t n = (size_t)m.w * m.h;
            float *o[3] = {malloc(n * 4), malloc(n * 4), malloc(n * 4)};
            eaw_frame fr;
            frame_of(&m, &fr, 1);
            double t[3][MAXR], rel[3], ss;
            eaw_report rep[3];
            for (int r = 0; r < reps; r++)
                for (int v = 0; v < 3; v++) {
                    eaw_params p;
                    eaw_params_default(&p);
                    p.mode = EAW_MODE_AUTO;
                    p.no_skip = v == 1;
                    p.levels_auto = v == 2;
                    /* One thread, timed in its own CPU seconds: at 256x256 two threads'
                     * barriers and wall time on a shared machine would time the scheduler. */
                    p.threads = 1;
                    double t0 = thread_cpu_s();
                    if (eaw_filter(&fr, o, &p, &rep[v]) != EAW_OK) return 1;
                    t[v][r] = thread_cpu_s() - t0;
                    if (r == 0) metrics(&ref, (const float *const *)o, &rel[v], &ss);
                }
            double ta = median_of(t[0], reps), tb = median_of(t[1], reps),
                   tc = median_of(t[2], reps);
            printf(
                "%-8s %4d %7.2fms %7.2fms %8.1f%% %6.1f%% %+8.3f%% %8d %7.2fms %8.1f%% %+8.3f%%  "
                "(levels run %d)\n",
                s, spp, 1e3 * ta, 1e3 * tb, 100 * (tb - ta) / tb,
                100.0 * rep[0].tiles_skipped / (rep[0].tiles_total ? rep[0].tiles_total : 1),
                100 * (rel[0] - rel[1]) / rel[1], rep[0].terms_skipped, 1e3 * tc,
                100 * (ta - tc) / ta, 100 * (rel[2] - rel[0]) / rel[0], rep[2].levels_run);
            for (int c = 0; c < 3; c++)
                free(o[c]);
            free(m.bg);
            eaw_exr_close(m.f);
        }
        eaw_exr_close(ref.f);
    }
    return 0;
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    const char *dir = "testdata";
    const char *scenes = "box,atrium,shadows,sky,glossy";
    const char *spps = "1,4,16";
    const char *variants[16] = {""};
    int nvar = 1, grid = 1, time1080 = 0, given = 0, reps = 7, skips = 0, cold = 0, threads = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--dir") && i + 1 < argc)
            dir = argv[++i];
        else if (!strcmp(argv[i], "--scenes") && i + 1 < argc)
            scenes = argv[++i];
        else if (!strcmp(argv[i], "--spp") && i + 1 < argc)
            spps = argv[++i];
        else if (!strcmp(argv[i], "--variant") && i + 1 < argc && nvar < 16) {
            if (!given++) nvar = 0;
            variants[nvar++] = argv[++i];
        } else if (!strcmp(argv[i], "--no-grid"))
            grid = 0;
        else if (!strcmp(argv[i], "--time-1080"))
            time1080 = 1;
        else if (!strcmp(argv[i], "--cold"))
            cold = 1;
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc)
            threads = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--skips"))
            skips = 1;
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc)
            reps = atoi(argv[++i]);
        else {
            fprintf(
                stderr,
                "usage: bench_auto [--dir D] [--scenes a,b] [--spp 1,4,16] "
                "[--variant k=v,...]... [--no-grid] [--time-1080 [--cold] [--threads N]] [--skips] "
                "[--reps N]\n");
            return 2;
        }
    }
    if (time1080) return time_1080(dir, variants, nvar, reps, cold, threads);
    if (skips) return skips_table(dir, scenes, spps, reps);

    printf("%-8s %4s %10s %10s %10s %8s %8s  %s\n", "scene", "spp", "input", "lit.best", "auto",
           "auto/in", "auto/lit", "SSIM in/lit/auto, literal best sigmas; auto variant");
    double lsum[64] = {0}, asum[16][64] = {{0}};
    int cnt[64] = {0};
    char sc[512], sp[64];
    snprintf(sc, sizeof sc, "%s", scenes);
    char *ssv = NULL;
    for (char *s = strtok_r(sc, ",", &ssv); s; s = strtok_r(NULL, ",", &ssv)) {
        char scene[64];
        snprintf(scene, sizeof scene, "%s", s);
        char path[512];
        snprintf(path, sizeof path, "%s/%s_ref.exr", dir, scene);
        img ref;
        if (!load("bench_auto", path, &ref, 0)) return 1;
        snprintf(sp, sizeof sp, "%s", spps);
        int k = 0;
        for (char *q = sp; *q;) {
            int spp = atoi(q);
            while (*q && *q != ',')
                q++;
            if (*q) q++;
            snprintf(path, sizeof path, "%s/%s_%dspp.exr", dir, scene, spp);
            img m;
            if (!load("bench_auto", path, &m, 1)) return 1;
            size_t n = (size_t)m.w * m.h;
            float *o[3] = {malloc(n * 4), malloc(n * 4), malloc(n * 4)};
            double rin, sin;
            metrics(&ref, m.col, &rin, &sin);
            eaw_frame fr;
            eaw_report rep;
            eaw_params p;
            double t, best = INFINITY, bssim = NAN, bc = 0, bn = 0, bp = 0;
            if (grid) {
                /* The oracle grid: every combination, the best relMSE kept per case. */
                static const float gc[] = {0.15f, 0.5f, 1.5f};
                static const float gn[] = {0.1f, 0.5f};
                static const float gp[] = {0.1f, 0.5f};
                frame_of(&m, &fr, 0);
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 2; b++)
                        for (int c = 0; c < 2; c++) {
                            eaw_params_default(&p);
                            p.sigma_color = gc[a];
                            p.sigma_normal = gn[b];
                            p.sigma_position = gp[c];
                            if (!run(&fr, &p, o, &rep, 1, &t)) return 1;
                            double r, ss;
                            metrics(&ref, (const float *const *)o, &r, &ss);
                            if (r < best) best = r, bssim = ss, bc = gc[a], bn = gn[b], bp = gp[c];
                        }
            }
            for (int v = 0; v < nvar; v++) {
                eaw_params_default(&p);
                p.mode = EAW_MODE_AUTO;
                int frm = 0;
                apply_variant(variants[v], &p, &frm);
                frame_of(&m, &fr, !(frm & VF_NOALB));
                if (frm & VF_NOVAR) fr.variance = NULL;
                if (!run(&fr, &p, o, &rep, 1, &t)) return 1;
                double r, ss;
                metrics(&ref, (const float *const *)o, &r, &ss);
                printf("%-8s %4d %10.5f %10.5f %10.5f %8.3f %8.3f  %.4f/%.4f/%.4f c%g n%g p%g; "
                       "[%s] L%d %.3fs\n",
                       scene, spp, rin, best, r, r / rin, r / best, sin, bssim, ss, bc, bn, bp,
                       variants[v], rep.levels_run, t);
                asum[v][k] += log(r);
            }
            lsum[k] += log(best);
            cnt[k]++;
            k++;
            for (int c = 0; c < 3; c++)
                free(o[c]);
            free(m.bg);
            eaw_exr_close(m.f);
        }
        eaw_exr_close(ref.f);
    }
    snprintf(sp, sizeof sp, "%s", spps);
    int k = 0;
    for (char *q = sp; *q; k++) {
        int spp = atoi(q);
        while (*q && *q != ',')
            q++;
        if (*q) q++;
        for (int v = 0; v < nvar; v++)
            printf("geomean %2d spp: literal best %.5f, auto %.5f, auto/literal %.3f  [%s]\n", spp,
                   exp(lsum[k] / cnt[k]), exp(asum[v][k] / cnt[k]),
                   exp((asum[v][k] - lsum[k]) / cnt[k]), variants[v]);
    }
    return 0;
}
