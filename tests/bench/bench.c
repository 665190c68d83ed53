/* bench.c: `make bench`: filter time against error on the tracer scenes, side by side with the
 * literal path, plain à-trous, a Gaussian blur, the unfiltered input and (when installed)
 * Open Image Denoise; writes results.csv and the data for the time-vs-relMSE plot. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "eaw.h"
#include "exrio.h"
#include "metrics.h"
#include "pfm.h"

#define LAYER "ViewLayer."

static FILE *csv; /* results.csv */

typedef struct img {
    int w, h;
    eaw_exr *f;
    const float *col[3], *nrm[3], *pos[3], *alb[3];
} img;

static const float *chan(eaw_exr *f, const char *name)
{
    const char *names[1] = {name};
    char err[256];
    if (eaw_exr_load(f, 0, names, 1, err, sizeof err) != EAW_OK) return NULL;
    int i = eaw_exr_find(&f->parts[0], name);
    return i < 0 ? NULL : f->parts[0].channels[i].data;
}

static void chan3(eaw_exr *f, const char *pass, const char *sfx, const float *out[3])
{
    for (int c = 0; c < 3; c++) {
        char n[128];
        snprintf(n, sizeof n, LAYER "%s.%c", pass, sfx[c]);
        out[c] = chan(f, n);
    }
}

static int load(const char *path, img *m)
{
    char err[256];
    memset(m, 0, sizeof *m);
    if (eaw_exr_open(path, 0, &m->f, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "bench: %s: %s\n", path, err);
        return 0;
    }
    m->w = m->f->parts[0].width;
    m->h = m->f->parts[0].height;
    chan3(m->f, "Combined", "RGB", m->col);
    chan3(m->f, "Normal", "XYZ", m->nrm);
    chan3(m->f, "Position", "XYZ", m->pos);
    chan3(m->f, "Denoising Albedo", "RGB", m->alb);
    if (!m->col[0] || !m->col[1] || !m->col[2]) {
        fprintf(stderr, "bench: %s: no " LAYER "Combined.RGB\n", path);
        return 0;
    }
    return 1;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof t[0], cmpd);
    return t[n / 2];
}

/* Median filter time (report.seconds_filter) of runs calls; < 0 on failure. */
static double time_filter(const eaw_frame *fr, const eaw_params *p, float *const o[3], int runs)
{
    double t[32];
    for (int r = 0; r < runs; r++) {
        eaw_report rep;
        if (eaw_filter(fr, o, p, &rep) != EAW_OK) return -1;
        t[r] = rep.seconds_filter;
    }
    return median(t, runs);
}

/* Separable Gaussian blur (σ in pixels, taps to 3σ, renormalised at the border). */
static void gauss(const float *const in[3], float *const out[3], int w, int h, double sigma,
                  float *tmp)
{
    int r = (int)ceil(3 * sigma);
    double *k = malloc((size_t)(2 * r + 1) * sizeof(double));
    for (int i = -r; i <= r; i++)
        k[i + r] = exp(-0.5 * i * i / (sigma * sigma));
    for (int c = 0; c < 3; c++) {
#pragma omp parallel for schedule(static)
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                double s = 0, sw = 0;
                for (int i = -r; i <= r; i++)
                    if (x + i >= 0 && x + i < w) {
                        s += k[i + r] * in[c][(size_t)y * w + x + i];
                        sw += k[i + r];
                    }
                tmp[(size_t)y * w + x] = (float)(s / sw);
            }
#pragma omp parallel for schedule(static)
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                double s = 0, sw = 0;
                for (int i = -r; i <= r; i++)
                    if (y + i >= 0 && y + i < h) {
                        s += k[i + r] * tmp[(size_t)(y + i) * w + x];
                        sw += k[i + r];
                    }
                out[c][(size_t)y * w + x] = (float)(s / sw);
            }
    }
    free(k);
}

static int runs = 5;

static void row(const char *input, const char *method, int levels, double sc, double sn, double sp,
                double t, double e2e, const img *ref, const float *const *o)
{
    eaw_metrics m;
    eaw_metrics_opts mo;
    eaw_metrics_opts_default(&mo);
    mo.ssim = 1;
    if (eaw_metrics_compute(ref->col, o, 3, ref->w, ref->h, NULL, NULL, &mo, &m) != EAW_OK) {
        m.rmse = m.relmse = m.ssim = NAN;
    }
    fprintf(csv, "%s,%s,%d,%g,%g,%g,%.4f,%.4f,%.6g,%.6g,%.6g\n", input, method, levels, sc, sn, sp,
            1e3 * t, 1e3 * e2e, m.rmse, m.relmse, m.ssim);
    fflush(csv);
}

/* Wall time of one eawdenoise run on path (end to end: read, filter, write); < 0 on failure. */
static double run_cli(const char *eawdenoise, const char *path, const char *outdir)
{
    char out[1024];
    snprintf(out, sizeof out, "%s/bench_out.exr", outdir);
    fflush(stdout);
    fflush(csv);
    double t0 = now_s();
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout)) _exit(127);
        execl(eawdenoise, eawdenoise, path, "-o", out, "-q", (char *)NULL);
        _exit(127);
    }
    int st = 0;
    if (pid < 0 || waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st)) return -1;
    return now_s() - t0;
}

static double e2e_median(const char *eawdenoise, const char *path, const char *outdir)
{
    double t[32];
    for (int r = 0; r < runs; r++)
        if ((t[r] = run_cli(eawdenoise, path, outdir)) < 0) return NAN;
    return median(t, runs);
}

/* Open Image Denoise through its oidnDenoise tool, on PFM copies of colour, albedo, normal. */
static const char *oidn_tool(void)
{
    static char found[1024];
    const char *env = getenv("OIDN_DENOISE");
    if (env && *env) return access(env, X_OK) == 0 ? env : NULL;
    const char *path = getenv("PATH");
    if (!path) return NULL;
    char *dup = strdup(path), *save = NULL;
    for (char *d = strtok_r(dup, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
        snprintf(found, sizeof found, "%s/oidnDenoise", d);
        if (access(found, X_OK) == 0) {
            free(dup);
            return found;
        }
    }
    free(dup);
    return NULL;
}

static double run_oidn(const char *tool, const img *m, const char *dir, float *const o[3])
{
    char c[1024], a[1024], n[1024], out[1024], err[256], cmd[8192];
    snprintf(c, sizeof c, "%s/oidn_color.pfm", dir);
    snprintf(a, sizeof a, "%s/oidn_albedo.pfm", dir);
    snprintf(n, sizeof n, "%s/oidn_normal.pfm", dir);
    snprintf(out, sizeof out, "%s/oidn_out.pfm", dir);
    if (eaw_pfm_write(c, m->w, m->h, 3, m->col, err, sizeof err) != EAW_OK) return -1;
    int aux = m->alb[0] && m->nrm[0];
    if (aux && (eaw_pfm_write(a, m->w, m->h, 3, m->alb, err, sizeof err) != EAW_OK ||
                eaw_pfm_write(n, m->w, m->h, 3, m->nrm, err, sizeof err) != EAW_OK))
        return -1;
    snprintf(cmd, sizeof cmd, "'%s' --hdr '%s' %s%s%s%s%s -o '%s' >/dev/null 2>&1", tool, c,
             aux ? "--alb '" : "", aux ? a : "", aux ? "' --nrm '" : "", aux ? n : "",
             aux ? "'" : "", out);
    double t0 = now_s();
    if (system(cmd) != 0) return -1;
    double t = now_s() - t0;
    int w, h, nch;
    float *pl[3] = {0};
    if (eaw_pfm_read(out, 0, &w, &h, &nch, pl, err, sizeof err) != EAW_OK || w != m->w ||
        h != m->h || nch != 3)
        return -1;
    for (int ch = 0; ch < 3; ch++) {
        memcpy(o[ch], pl[ch], (size_t)w * h * sizeof(float));
        free(pl[ch]);
    }
    return t;
}

static void params_of(eaw_params *p, int levels, double sc, double sn, double sp, eaw_isa isa)
{
    eaw_params_default(p);
    p->levels = levels;
    p->sigma_color = (float)sc;
    p->sigma_normal = (float)sn;
    p->sigma_position = (float)sp;
    p->isa = isa;
}

int main(int argc, char **argv)
{
    if (argc != 5) {
        fprintf(stderr, "usage: bench TESTDATA EAWDENOISE OUTDIR QUICK(0|1)\n");
        return 2;
    }
    const char *dir = argv[1], *eawdenoise = argv[2], *outdir = argv[3];
    int quick = atoi(argv[4]);
    const char *scenes_all[] = {"box", "atrium", "shadows", "sky", "glossy"};
    const int spp_all[] = {1, 4, 16};
    int nscenes = quick ? 1 : 5, nspp = quick ? 1 : 3;
    const int *spps = quick ? spp_all + 1 : spp_all;
    int lv_lo = quick ? 3 : 1, lv_hi = quick ? 5 : 8, lv_step = quick ? 2 : 1;
    const double sc_grid[] = {0.25, 0.5, 1.0, 2.0}, sn_grid[] = {0.1, 0.3}, sp_grid[] = {0.25, 1.0};
    int nsc = quick ? 2 : 4, nsn = quick ? 1 : 2, nsp = quick ? 1 : 2;
    runs = quick ? 3 : 5;

    char path[1024];
    snprintf(path, sizeof path, "%s/results.csv", outdir);
    csv = fopen(path, "w");
    if (!csv) {
        perror(path);
        return 1;
    }
    fprintf(csv, "input,method,levels,sigma_color,sigma_normal,sigma_position,filter_ms,"
                 "end_to_end_ms,rmse,relmse,ssim\n");
    const char *oidn = oidn_tool();
    if (!oidn)
        printf("bench: Open Image Denoise: not available (no oidnDenoise on PATH and "
               "OIDN_DENOISE unset); its rows are marked 'absent' in results.csv\n");

    for (int si = 0; si < nscenes; si++)
        for (int pi = 0; pi < nspp; pi++) {
            char name[64], rpath[1024];
            snprintf(name, sizeof name, "%s_%dspp", scenes_all[si], spps[pi]);
            snprintf(path, sizeof path, "%s/%s.exr", dir, name);
            snprintf(rpath, sizeof rpath, "%s/%s_ref.exr", dir, scenes_all[si]);
            img m, ref;
            if (!load(path, &m) || !load(rpath, &ref) || m.w != ref.w || m.h != ref.h) {
                fprintf(stderr, "bench: %s: missing or mismatched (run make testdata)\n", name);
                return 1;
            }
            size_t n = (size_t)m.w * m.h;
            float *buf = malloc(4 * n * sizeof(float));
            float *o[3] = {buf, buf + n, buf + 2 * n};
            eaw_frame fr;
            memset(&fr, 0, sizeof fr);
            fr.width = m.w;
            fr.height = m.h;
            for (int c = 0; c < 3; c++) {
                fr.color[c] = m.col[c];
                fr.normal[c] = m.nrm[0] ? m.nrm[c] : NULL;
                fr.position[c] = m.pos[0] ? m.pos[c] : NULL;
            }
            printf("bench: %s (%dx%d)\n", name, m.w, m.h);
            row(name, "unfiltered", 0, 0, 0, 0, 0, 0, &ref, (const float *const *)m.col);
            eaw_params p;
            double best = INFINITY, bt = 0, bsc = 1, bsn = 0.1, bsp = 1;
            int blv = 5;
            for (int lv = lv_lo; lv <= lv_hi; lv += lv_step) {
                for (int a = 0; a < nsc; a++)
                    for (int b = 0; b < nsn; b++)
                        for (int c = 0; c < nsp; c++) {
                            params_of(&p, lv, sc_grid[a], sn_grid[b], sp_grid[c], EAW_ISA_AUTO);
                            double t = time_filter(&fr, &p, o, runs);
                            row(name, "eaw", lv, sc_grid[a], sn_grid[b], sp_grid[c], t, NAN, &ref,
                                (const float *const *)o);
                            eaw_metrics mm;
                            eaw_metrics_opts mo;
                            eaw_metrics_opts_default(&mo);
                            if (eaw_metrics_compute(ref.col, (const float *const *)o, 3, m.w, m.h,
                                                    NULL, NULL, &mo, &mm) == EAW_OK &&
                                mm.relmse < best) {
                                best = mm.relmse;
                                bt = t;
                                blv = lv;
                                bsc = sc_grid[a];
                                bsn = sn_grid[b];
                                bsp = sp_grid[c];
                            }
                        }
                params_of(&p, lv, INFINITY, INFINITY, INFINITY, EAW_ISA_AUTO);
                double t = time_filter(&fr, &p, o, runs);
                row(name, "atrous_plain", lv, INFINITY, INFINITY, INFINITY, t, NAN, &ref,
                    (const float *const *)o);
                /* Matched radius: the à-trous B3 cascade has variance sum 4^i = (4^N-1)/3. */
                double sg = sqrt((pow(4, lv) - 1) / 3), tg[32];
                for (int r = 0; r < runs; r++) {
                    double t0 = now_s();
                    gauss(m.col, o, m.w, m.h, sg, buf + 3 * n);
                    tg[r] = now_s() - t0;
                }
                row(name, "gaussian", lv, sg, 0, 0, median(tg, runs), NAN, &ref,
                    (const float *const *)o);
            }
            /* The literal reference at the best setting, same run. */
            params_of(&p, blv, bsc, bsn, bsp, EAW_ISA_REFERENCE);
            double tl = time_filter(&fr, &p, o, quick ? 1 : 3);
            row(name, "literal", blv, bsc, bsn, bsp, tl, NAN, &ref, (const float *const *)o);
            double e2e = e2e_median(eawdenoise, path, outdir);
            fprintf(csv, "%s,eawdenoise_default,5,1,0.1,1,,%.4f,,,\n", name, 1e3 * e2e);
            printf("  best eaw: levels %d sigma %g/%g/%g relMSE %.4g in %.2f ms; literal %.1f ms "
                   "(%.0fx); end to end (defaults) %.1f ms\n",
                   blv, bsc, bsn, bsp, best, 1e3 * bt, 1e3 * tl, tl / bt, 1e3 * e2e);
            if (oidn) {
                double t = run_oidn(oidn, &m, outdir, o);
                if (t >= 0)
                    row(name, "oidn", 0, 0, 0, 0, t, t, &ref, (const float *const *)o);
                else
                    fprintf(csv, "%s,oidn_failed,0,0,0,0,,,,,\n", name);
            } else {
                fprintf(csv, "%s,oidn_absent,0,0,0,0,,,,,\n", name);
            }
            free(buf);
            eaw_exr_close(m.f);
            eaw_exr_close(ref.f);
        }

    /* 1080p: ns per pixel per level, thread scaling, speed-up over the literal path. */
    snprintf(path, sizeof path, "%s/atrium_1080p_4spp.exr", dir);
    img m;
    if (!quick && load(path, &m)) {
        size_t n = (size_t)m.w * m.h;
        float *buf = malloc(3 * n * sizeof(float));
        float *o[3] = {buf, buf + n, buf + 2 * n};
        eaw_frame fr;
        memset(&fr, 0, sizeof fr);
        fr.width = m.w;
        fr.height = m.h;
        for (int c = 0; c < 3; c++) {
            fr.color[c] = m.col[c];
            fr.normal[c] = m.nrm[c];
            fr.position[c] = m.pos[c];
        }
        eaw_params p;
        params_of(&p, 5, 0.5, 0.2, 0.3, EAW_ISA_AUTO);
        p.threads = 1;
        double t1 = time_filter(&fr, &p, o, runs);
        p.threads = 2;
        double t2 = time_filter(&fr, &p, o, runs);
        params_of(&p, 5, 0.5, 0.2, 0.3, EAW_ISA_REFERENCE);
        p.threads = 2;
        double tl = time_filter(&fr, &p, o, 1);
        double e2e = e2e_median(eawdenoise, path, outdir);
        fprintf(csv, "atrium_1080p_4spp,eaw_1thread,5,0.5,0.2,0.3,%.4f,,,,\n", 1e3 * t1);
        fprintf(csv, "atrium_1080p_4spp,eaw_2threads,5,0.5,0.2,0.3,%.4f,%.4f,,,\n", 1e3 * t2,
                1e3 * e2e);
        fprintf(csv, "atrium_1080p_4spp,literal_2threads,5,0.5,0.2,0.3,%.4f,,,,\n", 1e3 * tl);
        printf("\nsummary, 1920x1080 atrium 4 spp, 5 levels, colour+normal+position:\n"
               "  fast filter (%s): 1 thread %.1f ms, 2 threads %.1f ms (median of %d); "
               "%.2f ns/pixel/level at 2 threads\n"
               "  thread scaling 1->2: %.2fx\n"
               "  literal path, 2 threads: %.0f ms; speed-up %.1fx\n"
               "  end to end (eawdenoise defaults, read + filter + write zip): %.0f ms\n",
               eaw_isa_name(eaw_isa_detect()), 1e3 * t1, 1e3 * t2, runs, 1e9 * t2 / ((double)n * 5),
               t1 / t2, 1e3 * tl, tl / t2, 1e3 * e2e);
        free(buf);
        eaw_exr_close(m.f);
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("  peak RSS of the bench process: %.0f MB\n", ru.ru_maxrss / 1024.0);
    fclose(csv);
    return 0;
}
