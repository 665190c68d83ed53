/* bench.c: `make bench`: filter time against error on the tracer scenes, side by side with the
 * literal path, plain à-trous, a Gaussian blur, the unfiltered input and (when installed)
 * Open Image Denoise; writes results.csv and the data for the time-vs-relMSE plot. */
#include <malloc.h>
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
    const float *col[3], *nrm[3], *pos[3], *alb[3], *var, *depth;
    float *emi[3], *bg; /* auto mode: Emit + Env, background from Depth (as eawdenoise does) */
} img;

static const float *plane(eaw_exr *f, const char *name)
{
    int i = eaw_exr_find(&f->parts[0], name);
    return i < 0 ? NULL : f->parts[0].channels[i].data;
}

static const char *const PASSES[] = {"Combined",         "Normal", "Position",
                                     "Denoising Albedo", "Emit",   "Env"};
static const char *const SUFFIX[] = {"RGB", "XYZ", "XYZ", "RGB", "RGB", "RGB"};

/* One decode of every channel used: each eaw_exr_load call inflates every chunk of the part. */
static int load(const char *path, img *m)
{
    char err[256], names[20][128];
    const char *np[20];
    int n = 0;
    memset(m, 0, sizeof *m);
    if (eaw_exr_open(path, 0, &m->f, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "bench: %s: %s\n", path, err);
        return 0;
    }
    m->w = m->f->parts[0].width;
    m->h = m->f->parts[0].height;
    for (int k = 0; k < 6; k++)
        for (int c = 0; c < 3; c++)
            snprintf(names[n++], sizeof names[0], LAYER "%s.%c", PASSES[k], SUFFIX[k][c]);
    snprintf(names[n++], sizeof names[0], LAYER "Variance.V");
    snprintf(names[n++], sizeof names[0], LAYER "Depth.Z");
    int have = 0;
    for (int i = 0; i < n; i++)
        if (eaw_exr_find(&m->f->parts[0], names[i]) >= 0) np[have++] = names[i];
    if (eaw_exr_load(m->f, 0, np, have, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "bench: %s: %s\n", path, err);
        return 0;
    }
    const float **dst[4] = {m->col, m->nrm, m->pos, m->alb};
    for (int k = 0; k < 4; k++)
        for (int c = 0; c < 3; c++)
            dst[k][c] = plane(m->f, names[3 * k + c]);
    m->var = plane(m->f, names[18]);
    m->depth = plane(m->f, names[19]);
    size_t np_ = (size_t)m->w * m->h;
    for (int c = 0; c < 3; c++) {
        const float *e = plane(m->f, names[12 + c]), *v = plane(m->f, names[15 + c]);
        if (!e && !v) continue;
        m->emi[c] = calloc(np_, sizeof(float));
        for (size_t i = 0; m->emi[c] && i < np_; i++)
            m->emi[c][i] = (e ? e[i] : 0.f) + (v ? v[i] : 0.f);
    }
    if (m->depth && (m->bg = malloc(np_ * sizeof(float))))
        for (size_t i = 0; i < np_; i++)
            m->bg[i] = m->depth[i] >= 1e9f;
    if (!m->col[0] || !m->col[1] || !m->col[2]) {
        fprintf(stderr, "bench: %s: no " LAYER "Combined.RGB\n", path);
        return 0;
    }
    return 1;
}

static void unload(img *m)
{
    for (int c = 0; c < 3; c++)
        free(m->emi[c]);
    free(m->bg);
    eaw_exr_close(m->f);
}

/* The frame for literal mode (colour, normal, position) or for auto mode (all the AOVs). */
static void frame_of(const img *m, eaw_frame *fr, int automode)
{
    memset(fr, 0, sizeof *fr);
    fr->width = m->w;
    fr->height = m->h;
    for (int c = 0; c < 3; c++) {
        fr->color[c] = m->col[c];
        fr->normal[c] = m->nrm[0] ? m->nrm[c] : NULL;
        fr->position[c] = m->pos[0] ? m->pos[c] : NULL;
        if (automode) {
            fr->albedo[c] = m->alb[0] ? m->alb[c] : NULL;
            fr->emission[c] = m->emi[0] ? m->emi[c] : NULL;
        }
    }
    if (automode) {
        fr->variance = m->var;
        fr->background = m->bg;
    }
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

/* One 1-D pass along a line of n samples spaced by stride: a truncated Gaussian (taps to 3σ)
 * or a box of radius r, each renormalised where the window leaves the image. */
static void line_gauss(const float *in, float *out, int n, size_t stride, const double *k, int r)
{
    for (int x = 0; x < n; x++) {
        double s = 0, sw = 0;
        int a = x - r < 0 ? -x : -r, b = x + r >= n ? n - 1 - x : r;
        for (int i = a; i <= b; i++) {
            s += k[i + r] * in[(size_t)(x + i) * stride];
            sw += k[i + r];
        }
        out[(size_t)x * stride] = (float)(s / sw);
    }
}

static void line_box(const float *in, float *out, int n, size_t stride, int r, double *acc)
{
    acc[0] = 0;
    for (int x = 0; x < n; x++)
        acc[x + 1] = acc[x] + in[(size_t)x * stride];
    for (int x = 0; x < n; x++) {
        int a = x - r < 0 ? 0 : x - r, b = x + r >= n ? n - 1 : x + r;
        out[(size_t)x * stride] = (float)((acc[b + 1] - acc[a]) / (b - a + 1));
    }
}

/* Separable Gaussian blur of standard deviation sigma (pixels). Up to σ = 20 (levels <= 5 of
 * the matched radius) the exact truncated kernel; above, three box passes per axis whose
 * variances sum to σ² (Kovesi 2010, "Fast almost-Gaussian filtering"), which costs O(1) per
 * pixel: the exact kernel at level 8 (σ = 148, 889 taps) took minutes per input. */
static void gauss(const float *const in[3], float *const out[3], int w, int h, double sigma,
                  float *tmp)
{
    int boxes = sigma > 20, r = boxes ? 0 : (int)ceil(3 * sigma), rad[3] = {0, 0, 0};
    double *k = malloc((size_t)(2 * r + 1) * sizeof(double));
    for (int i = -r; i <= r; i++)
        k[i + r] = exp(-0.5 * i * i / (sigma * sigma));
    if (boxes) {
        /* widths wl (odd) for m passes and wl + 2 for the rest: variance (w²-1)/12 each */
        double wi = sqrt(12 * sigma * sigma / 3 + 1);
        int wl = (int)floor(wi);
        if (wl % 2 == 0) wl--;
        int m = (int)lround((12 * sigma * sigma - 3.0 * wl * wl - 12.0 * wl - 9) / (-4.0 * wl - 4));
        for (int i = 0; i < 3; i++)
            rad[i] = ((i < m ? wl : wl + 2) - 1) / 2;
    }
    int big = w > h ? w : h;
    for (int c = 0; c < 3; c++) {
        /* horizontal into tmp, vertical into out */
#pragma omp parallel
        {
            double *acc = malloc((size_t)(big + 1) * sizeof(double));
            float *line = malloc((size_t)big * sizeof(float));
#pragma omp for schedule(static)
            for (int y = 0; y < h; y++) {
                const float *src = in[c] + (size_t)y * w;
                float *dst = tmp + (size_t)y * w;
                if (!boxes) {
                    line_gauss(src, dst, w, 1, k, r);
                } else {
                    line_box(src, dst, w, 1, rad[0], acc);
                    line_box(dst, dst, w, 1, rad[1], acc);
                    line_box(dst, dst, w, 1, rad[2], acc);
                }
            }
#pragma omp for schedule(static)
            for (int x = 0; x < w; x++) {
                const float *src = tmp + x;
                float *dst = out[c] + x;
                if (!boxes) {
                    line_gauss(src, dst, h, (size_t)w, k, r);
                } else {
                    /* a column at a time through contiguous lines (line_box reads its
                     * whole input before writing, so in place is safe) */
                    for (int y = 0; y < h; y++)
                        line[y] = src[(size_t)y * w];
                    for (int i = 0; i < 3; i++)
                        line_box(line, line, h, 1, rad[i], acc);
                    for (int y = 0; y < h; y++)
                        dst[(size_t)y * w] = line[y];
                }
            }
            free(acc);
            free(line);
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
    fprintf(csv, "%s,%s,%d,%g,%g,%g,%.4f,%.4f,%.6g,%.6g,%.6g,,,\n", input, method, levels, sc, sn,
            sp, 1e3 * t, 1e3 * e2e, m.rmse, m.relmse, m.ssim);
    fflush(csv);
}

/* One end-to-end eawdenoise run: wall time (< 0 on failure), its own read/filter/write split
 * from -v, and the child's peak RSS. The colour only is written (--only-color, zip float): the
 * end-to-end target of issue 5. */
typedef struct cli_run {
    double wall, read, filter, write;
    double rss_mb;
} cli_run;

static int run_cli(const char *eawdenoise, const char *path, const char *outdir, const char *mode,
                   cli_run *cr)
{
    char out[1024], log[1024];
    snprintf(out, sizeof out, "%s/bench_out.exr", outdir);
    snprintf(log, sizeof log, "%s/bench_cli.log", outdir);
    fflush(stdout);
    fflush(csv);
    /* The child's ru_maxrss starts at this process's RSS at the fork (Linux carries the old
     * address space's high-water mark across exec), so the heap is handed back first: with the
     * freed planes of the 1080p frames still mapped, the Blender-style copy's runs once read
     * 378 MB where eawdenoise itself peaks at 158 (the next run; /usr/bin/time on an all-half
     * copy: 162). */
    malloc_trim(0);
    double t0 = now_s();
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen(log, "w", stderr)) _exit(127);
        execl(eawdenoise, eawdenoise, path, "-o", out, "--only-color", "--mode", mode, "-v",
              (char *)NULL);
        _exit(127);
    }
    int st = 0;
    struct rusage ru;
    if (pid < 0 || wait4(pid, &st, 0, &ru) < 0 || !WIFEXITED(st) || WEXITSTATUS(st)) return 0;
    cr->wall = now_s() - t0;
    cr->rss_mb = ru.ru_maxrss / 1024.0;
    cr->read = cr->filter = cr->write = NAN;
    FILE *f = fopen(log, "r");
    char line[512];
    while (f && fgets(line, sizeof line, f)) {
        const char *t = strstr(line, "read ");
        if (strstr(line, "time") && t)
            sscanf(t, "read %lf s, filter %lf s, write %lf s", &cr->read, &cr->filter, &cr->write);
    }
    if (f) fclose(f);
    return 1;
}

/* Median of runs end-to-end runs in --mode mode, per field; wall NaN on failure. */
static cli_run e2e_median_mode(const char *eawdenoise, const char *path, const char *outdir,
                               const char *mode)
{
    double t[5][32];
    cli_run c = {NAN, NAN, NAN, NAN, NAN};
    for (int r = 0; r < runs; r++) {
        cli_run one;
        if (!run_cli(eawdenoise, path, outdir, mode, &one)) return c;
        t[0][r] = one.wall, t[1][r] = one.read, t[2][r] = one.filter, t[3][r] = one.write;
        t[4][r] = one.rss_mb;
    }
    c.wall = median(t[0], runs), c.read = median(t[1], runs), c.filter = median(t[2], runs);
    c.write = median(t[3], runs), c.rss_mb = median(t[4], runs);
    return c;
}

static cli_run e2e_median(const char *eawdenoise, const char *path, const char *outdir)
{
    return e2e_median_mode(eawdenoise, path, outdir, "literal");
}

/* A Blender-style copy of src at dst: Blender's "half" EXR option keeps Position, Normal and
 * Depth (and the Denoising Normal/Depth) float and writes every other pass as half; zip. */
static int make_blender_half(const char *src, const char *dst, int *nfloat, int *nhalf)
{
    char err[256] = "";
    eaw_exr *f = NULL;
    int ok = eaw_exr_open(src, 0, &f, err, sizeof err) == EAW_OK &&
             eaw_exr_load(f, 0, NULL, 0, err, sizeof err) == EAW_OK;
    static const char *const keep_float[] = {".Position.", ".Normal.", ".Depth.",
                                             ".Denoising Normal.", ".Denoising Depth."};
    for (int c = 0; ok && c < f->parts[0].nchannels; c++) {
        eaw_channel *ch = &f->parts[0].channels[c];
        int fl = 0;
        for (size_t k = 0; k < sizeof keep_float / sizeof keep_float[0]; k++)
            fl |= strstr(ch->name, keep_float[k]) != NULL;
        if (ch->type == EAW_PIXEL_FLOAT && !fl) ch->type = EAW_PIXEL_HALF;
        *nfloat += ch->type == EAW_PIXEL_FLOAT;
        *nhalf += ch->type == EAW_PIXEL_HALF;
    }
    if (ok) ok = eaw_exr_write(dst, f->parts, 1, f, NULL, NULL, 0, err, sizeof err) == EAW_OK;
    if (!ok) fprintf(stderr, "bench: %s from %s: %s\n", dst, src, err);
    eaw_exr_close(f);
    return ok;
}

/* One summary line of an end-to-end run; its peak RSS against the decoded channels used. */
static void e2e_summary(const char *what, const char *mode, const cli_run *c, int used,
                        double decoded_mb)
{
    printf("  end to end, %s, --mode %s --only-color (zip, the input's precision): %.0f ms wall, "
           "median of %d "
           "(its own split: read %.0f, filter %.0f, write %.0f ms; the rest is process start-up "
           "and exit); peak RSS %.0f MB = %.2fx the %d decoded float channels it uses (%.0f MB)\n",
           what, mode, 1e3 * c->wall, runs, 1e3 * c->read, 1e3 * c->filter, 1e3 * c->write,
           c->rss_mb, c->rss_mb / decoded_mb, used, decoded_mb);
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

static double relmse_of(const img *ref, float *const o[3])
{
    eaw_metrics mm;
    eaw_metrics_opts mo;
    eaw_metrics_opts_default(&mo);
    return eaw_metrics_compute(ref->col, (const float *const *)o, 3, ref->w, ref->h, NULL, NULL,
                               &mo, &mm) == EAW_OK
               ? mm.relmse
               : NAN;
}

static void e2e_row_as(const char *name, const char *method, const cli_run *c)
{
    fprintf(csv, "%s,%s,5,1,0.1,1,%.4f,%.4f,,,,%.4f,%.4f,%.1f\n", name, method, 1e3 * c->filter,
            1e3 * c->wall, 1e3 * c->read, 1e3 * c->write, c->rss_mb);
}

static void e2e_row(const char *name, const cli_run *c)
{
    e2e_row_as(name, "eawdenoise_default", c);
}

int main(int argc, char **argv)
{
    if (argc != 5) {
        fprintf(stderr, "usage: bench TESTDATA EAWDENOISE OUTDIR QUICK(0|1)\n");
        return 2;
    }
    const char *dir = argv[1], *eawdenoise = argv[2], *outdir = argv[3];
    int quick = atoi(argv[4]);
    double t_start = now_s();
    const char *scenes_all[] = {"box", "atrium", "shadows", "sky", "glossy"};
    const int spp_all[] = {1, 4, 16};
    int nscenes = quick ? 1 : 5, nspp = quick ? 1 : 3;
    const int *spps = quick ? spp_all + 1 : spp_all;
    int lv_lo = quick ? 3 : 1, lv_hi = quick ? 5 : 8, lv_step = quick ? 2 : 1;
    /* A coarse sigma grid (3 x 2 x 2, octaves apart) at 5 levels; levels 1-8 at its middle. */
    const double sc_grid[] = {0.25, 1.0, 4.0}, sn_grid[] = {0.1, 0.5}, sp_grid[] = {0.1, 1.0};
    int nsc = quick ? 2 : 3, nsn = quick ? 1 : 2, nsp = quick ? 1 : 2;
    runs = quick ? 3 : 5;

    char path[1024];
    snprintf(path, sizeof path, "%s/results.csv", outdir);
    csv = fopen(path, "w");
    if (!csv) {
        perror(path);
        return 1;
    }
    fprintf(csv, "input,method,levels,sigma_color,sigma_normal,sigma_position,filter_ms,"
                 "end_to_end_ms,rmse,relmse,ssim,read_ms,write_ms,peak_rss_mb\n");
    const char *oidn = oidn_tool();
    if (!oidn)
        printf("bench: Open Image Denoise: not available (no oidnDenoise on PATH and "
               "OIDN_DENOISE unset); its rows are marked 'absent' in results.csv\n");
    printf("bench: %d inputs, levels %d..%d, sigma grid %dx%dx%d at 5 levels, median of %d runs "
           "each\n",
           nscenes * nspp, lv_lo, lv_hi, nsc, nsn, nsp, runs);
    double speedups[16];
    int nspeed = 0;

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
            eaw_frame fr, fa;
            frame_of(&m, &fr, 0);
            frame_of(&m, &fa, 1);
            printf("bench: %s (%dx%d)\n", name, m.w, m.h);
            row(name, "unfiltered", 0, 0, 0, 0, 0, 0, &ref, (const float *const *)m.col);
            eaw_params p;
            double best = INFINITY, bt = 0, bsc = 1, bsn = 0.1, bsp = 1;
            int blv = 5;
            for (int lv = lv_lo; lv <= lv_hi; lv += lv_step) {
                /* The sigma grid at 5 levels (3 in the quick run); the other level counts at
                 * the grid's middle setting, which keeps the full run in minutes. */
                int grid = lv == (quick ? 3 : 5);
                for (int a = 0; a < nsc; a++)
                    for (int b = 0; b < nsn; b++)
                        for (int c = 0; c < nsp; c++) {
                            if (!grid && !(a == 1 && b == 0 && c == 1) && !quick) continue;
                            params_of(&p, lv, sc_grid[a], sn_grid[b], sp_grid[c], EAW_ISA_AUTO);
                            double t = time_filter(&fr, &p, o, runs);
                            row(name, "eaw", lv, sc_grid[a], sn_grid[b], sp_grid[c], t, NAN, &ref,
                                (const float *const *)o);
                            double e = relmse_of(&ref, o);
                            if (e < best) {
                                best = e;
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
                /* Auto mode (demodulation, variance guidance, automatic sigmas) at this level
                 * count; the sigma columns are 0 = chosen automatically. */
                if (!quick && lv != 3 && lv != 5 && lv != 8) continue;
                params_of(&p, lv, 1, 0.1, 1, EAW_ISA_AUTO);
                p.mode = EAW_MODE_AUTO;
                t = time_filter(&fa, &p, o, runs);
                row(name, "auto", lv, 0, 0, 0, t, NAN, &ref, (const float *const *)o);
            }
            /* Auto mode with --levels auto (at most 8). */
            params_of(&p, 8, 1, 0.1, 1, EAW_ISA_AUTO);
            p.mode = EAW_MODE_AUTO;
            p.levels_auto = 1;
            double ta = time_filter(&fa, &p, o, runs);
            row(name, "auto_levels_auto", 8, 0, 0, 0, ta, NAN, &ref, (const float *const *)o);
            double ea = relmse_of(&ref, o);
            /* The literal reference at the best setting, same run. */
            params_of(&p, blv, bsc, bsn, bsp, EAW_ISA_REFERENCE);
            double tl = time_filter(&fr, &p, o, runs);
            row(name, "literal", blv, bsc, bsn, bsp, tl, NAN, &ref, (const float *const *)o);
            if (nspeed < 16) speedups[nspeed++] = tl / bt;
            cli_run e2e = e2e_median(eawdenoise, path, outdir);
            e2e_row(name, &e2e);
            printf("  best eaw: levels %d sigma %g/%g/%g relMSE %.4g in %.2f ms; literal %.1f ms "
                   "(%.0fx); auto (levels auto) relMSE %.4g in %.1f ms; unfiltered relMSE %.4g; "
                   "end to end %.0f ms\n",
                   blv, bsc, bsn, bsp, best, 1e3 * bt, 1e3 * tl, tl / bt, ea, 1e3 * ta,
                   relmse_of(&ref, (float *const *)m.col), 1e3 * e2e.wall);
            if (oidn) {
                double t = run_oidn(oidn, &m, outdir, o);
                if (t >= 0)
                    row(name, "oidn", 0, 0, 0, 0, t, t, &ref, (const float *const *)o);
                else
                    fprintf(csv, "%s,oidn_failed,0,0,0,0,,,,,,,,\n", name);
            } else {
                fprintf(csv, "%s,oidn_absent,0,0,0,0,,,,,,,,\n", name);
            }
            free(buf);
            unload(&m);
            unload(&ref);
        }

    /* 1080p: ns per pixel per level, thread scaling, speed-up over the literal path, auto mode,
     * end to end with its split and peak memory. */
    snprintf(path, sizeof path, "%s/atrium_1080p_4spp.exr", dir);
    img m;
    if (!quick && load(path, &m)) {
        size_t n = (size_t)m.w * m.h;
        float *buf = malloc(3 * n * sizeof(float));
        float *o[3] = {buf, buf + n, buf + 2 * n};
        eaw_frame fr, fa;
        frame_of(&m, &fr, 0);
        frame_of(&m, &fa, 1);
        eaw_params p;
        params_of(&p, 5, 0.5, 0.2, 0.3, EAW_ISA_AUTO);
        p.threads = 1;
        double t1 = time_filter(&fr, &p, o, runs);
        p.threads = 2;
        double t2 = time_filter(&fr, &p, o, runs);
        params_of(&p, 5, 0.5, 0.2, 0.3, EAW_ISA_REFERENCE);
        p.threads = 2;
        double tl = time_filter(&fr, &p, o, runs);
        params_of(&p, 5, 1, 0.1, 1, EAW_ISA_AUTO);
        p.mode = EAW_MODE_AUTO;
        double tauto = time_filter(&fa, &p, o, runs);
        /* What eawdenoise decodes with --only-color: literal, colour + alpha, normal, position,
         * albedo; auto also Depth, Emit and Env (and a variance AOV, which these files lack). */
        int used = 0, used_auto = 0;
        for (int c = 0; c < m.f->parts[0].nchannels; c++) {
            const char *cn = m.f->parts[0].channels[c].name;
            int lit = strncmp(cn, LAYER "Combined.", 19) == 0 ||
                      strncmp(cn, LAYER "Normal.", 17) == 0 ||
                      strncmp(cn, LAYER "Position.", 19) == 0 ||
                      strncmp(cn, LAYER "Denoising Albedo.", 27) == 0;
            used += lit;
            used_auto += lit || strcmp(cn, LAYER "Depth.Z") == 0 ||
                         strncmp(cn, LAYER "Emit.", 15) == 0 || strncmp(cn, LAYER "Env.", 14) == 0;
        }
        double mb = (double)n * 4 / (1024.0 * 1024.0);
        free(buf);
        unload(&m);
        cli_run e2e = e2e_median(eawdenoise, path, outdir);
        cli_run e2e_auto = e2e_median_mode(eawdenoise, path, outdir, "auto");
        /* The same scene as Blender writes it with its half option, made here from the file. */
        char half[1100];
        snprintf(half, sizeof half, "%s/atrium_1080p_blender_half.exr", outdir);
        int nfloat = 0, nhalf = 0, have_half = make_blender_half(path, half, &nfloat, &nhalf);
        cli_run h = {NAN, NAN, NAN, NAN, NAN}, h_auto = h;
        if (have_half) {
            h = e2e_median(eawdenoise, half, outdir);
            h_auto = e2e_median_mode(eawdenoise, half, outdir, "auto");
            remove(half);
        }
        fprintf(csv, "atrium_1080p_4spp,eaw_1thread,5,0.5,0.2,0.3,%.4f,,,,,,,\n", 1e3 * t1);
        fprintf(csv, "atrium_1080p_4spp,eaw_2threads,5,0.5,0.2,0.3,%.4f,,,,,,,\n", 1e3 * t2);
        fprintf(csv, "atrium_1080p_4spp,literal_2threads,5,0.5,0.2,0.3,%.4f,,,,,,,\n", 1e3 * tl);
        fprintf(csv, "atrium_1080p_4spp,auto_2threads,5,0,0,0,%.4f,,,,,,,\n", 1e3 * tauto);
        e2e_row("atrium_1080p_4spp", &e2e);
        e2e_row_as("atrium_1080p_4spp", "eawdenoise_auto", &e2e_auto);
        if (have_half) {
            e2e_row_as("atrium_1080p_blender_half", "eawdenoise_default", &h);
            e2e_row_as("atrium_1080p_blender_half", "eawdenoise_auto", &h_auto);
        }
        printf("\nsummary, 1920x1080 atrium 4 spp, 5 levels, colour+normal+position:\n"
               "  fast filter (%s): 1 thread %.1f ms, 2 threads %.1f ms (median of %d); "
               "%.2f ns/pixel/level at 2 threads\n"
               "  thread scaling 1->2: %.2fx\n"
               "  literal path, 2 threads: %.0f ms; speed-up %.1fx\n"
               "  auto mode, 5 levels, 2 threads: %.0f ms\n",
               eaw_isa_name(eaw_isa_detect()), 1e3 * t1, 1e3 * t2, runs, 1e9 * t2 / ((double)n * 5),
               t1 / t2, 1e3 * tl, tl / t2, 1e3 * tauto);
        e2e_summary("atrium 1080p, 43 float channels", "literal", &e2e, used, used * mb);
        e2e_summary("atrium 1080p, 43 float channels", "auto", &e2e_auto, used_auto,
                    used_auto * mb);
        if (have_half) {
            char what[128];
            snprintf(what, sizeof what, "the same as Blender's half EXR (%d float, %d half)",
                     nfloat, nhalf);
            e2e_summary(what, "literal", &h, used, used * mb);
            e2e_summary(what, "auto", &h_auto, used_auto, used_auto * mb);
        } else {
            printf("  end to end, Blender-style half copy: not made (see above)\n");
        }
    }
    if (nspeed) {
        double sp[16];
        memcpy(sp, speedups, sizeof sp);
        printf("  speed-up of the fast path over the literal one at each scene's best setting: "
               "median %.1fx over %d inputs\n",
               median(sp, nspeed), nspeed);
    }
    printf("  Open Image Denoise: %s\n", oidn ? oidn : "absent (rows 'oidn_absent')");
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("  peak RSS of the bench process: %.0f MB; bench took %.0f s\n", ru.ru_maxrss / 1024.0,
           now_s() - t_start);
    fclose(csv);
    snprintf(path, sizeof path, "%s/bench_out.exr", outdir);
    remove(path);
    snprintf(path, sizeof path, "%s/bench_cli.log", outdir);
    remove(path);
    return 0;
}
