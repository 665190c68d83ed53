/* var_probe.c: candidate variance estimates (no variance AOV) against the tracer's Variance.V,
 * and auto mode's relMSE when each candidate is handed to it in place of the AOV.
 *
 * Per scene and spp it prints auto mode's relMSE and SSIM with the candidate as its variance,
 * the median over pixels of estimate / AOV (raw and both through g3x3) and the ratio of their
 * sums. Candidates: the library's estimator (default), --truth 1 (the AOV itself), or a double
 * loop: --hp 1|2 (residual against the guided 3x3 binomial | 5x5 B3 mean; 0 the plain moments),
 * --agg R (window radius of the mean of r^2/g), --binw 1 (binomial weights there), --aug 1
 * (unguided), --gw 1 (sum k r^2 / sum k g over the 5x5 binomial: the library's rule), --ug 1
 * (unguided residual), --min 1 (the smaller of it and the plain moments), --cap K --q Q --tile T
 * (cap at K times a tile's Gaussian-equivalent variance of its Q quantile of r^2/g), --s X
 * (scale), --sl X (auto mode's sigma_l). --suffix S reads SCENE_Nspp S.exr; PROBE_DUMP=prefix
 * writes lum, AOV variance, estimate and validity as raw floats. --time FILE REPS times the
 * library's estimator on one thread per ISA. */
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

/* Estimator under test: "lib" (the library's eaw_auto_var_moments) or a double-precision
 * candidate: hp (0 none = plain moments, 1 guided 3x3 binomial residual, 2 guided 5x5 B3),
 * agg (window radius of the aggregation), mn (1: min with the plain moments), s (scale). */
typedef struct cand {
    int lib, hp, agg, mn, binw, tile, ug, aug, gw;
    double s, cap, sl, q;
} cand;

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double guide_w(const img *m, const float *ip, size_t p, size_t q)
{
    double e = 0;
    for (int c = 0; c < 3; c++) {
        double d = (double)m->nrm[c][p] - m->nrm[c][q];
        e += d * d / ((double)EAW_AUTO_MOMENTS_SIGMA_N * EAW_AUTO_MOMENTS_SIGMA_N);
        d = (double)m->pos[c][p] - m->pos[c][q];
        e += d * d * ip[p] / ((double)EAW_AUTO_MOMENTS_POS_SCALE * EAW_AUTO_MOMENTS_POS_SCALE);
    }
    return exp(-e);
}

static void estimate(const img *m, const cand *c, const float *lum, const float *valid,
                     const float *ip, float *est)
{
    int w = m->w, h = m->h;
    size_t n = (size_t)w * h;
    const float *const nrm[3] = {m->nrm[0], m->nrm[1], m->nrm[2]};
    const float *const pos[3] = {m->pos[0], m->pos[1], m->pos[2]};
    float *mom = malloc(n * sizeof *mom);
    eaw_auto_var_moments(lum, valid, nrm, pos, ip, w, h, 1, mom);
    if (c->lib) {
        for (size_t i = 0; i < n; i++)
            est[i] = (float)(c->s * mom[i]);
        free(mom);
        return;
    }
    static const double k3[3] = {0.25, 0.5, 0.25};
    static const double k5[5] = {1.0 / 16, 0.25, 0.375, 0.25, 1.0 / 16};
    double *r2 = malloc(n * sizeof *r2); /* r^2 / gain, NAN = none */
    double *rr = calloc(n, sizeof *rr), *gg = calloc(n, sizeof *gg);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            r2[p] = NAN;
            if (!valid[p]) continue;
            if (c->hp == 0) {
                r2[p] = 0;
                continue;
            }
            int R = c->hp == 1 ? 1 : 2;
            const double *k = c->hp == 1 ? k3 : k5;
            double cw[25], sv = 0, sw = 0;
            size_t qs[25];
            int nq = 0;
            for (int dy = -R; dy <= R; dy++)
                for (int dx = -R; dx <= R; dx++) {
                    int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    size_t q = (size_t)qy * w + qx;
                    if (!valid[q]) continue;
                    double wt =
                        k[dx + R] * k[dy + R] * (q == p || c->ug ? 1.0 : guide_w(m, ip, p, q));
                    cw[nq] = wt;
                    qs[nq++] = q;
                    sw += wt;
                    sv += wt * lum[q];
                }
            double mean = sv / sw, g = 0;
            for (int i = 0; i < nq; i++) {
                double ci = cw[i] / sw;
                g += qs[i] == p ? (1 - ci) * (1 - ci) : ci * ci;
            }
            double r = lum[p] - mean;
            r2[p] = g > (c->gw ? 0 : 0.05) ? r * r / g : NAN;
            rr[p] = r * r;
            gg[p] = g;
        }
    double *tmed = NULL;
    int T = c->tile, tw = (w + T - 1) / T, th = (h + T - 1) / T;
    if (c->cap > 0 && c->hp) {
        tmed = malloc((size_t)tw * th * sizeof *tmed);
        double *buf = malloc((size_t)T * T * sizeof *buf);
        for (int t = 0; t < tw * th; t++) {
            int m = 0, ty = t / tw, tx = t % tw;
            for (int y = ty * T; y < ty * T + T && y < h; y++)
                for (int x = tx * T; x < tx * T + T && x < w; x++) {
                    double d = r2[(size_t)y * w + x];
                    if (!isnan(d)) buf[m++] = d;
                }
            qsort(buf, (size_t)m, sizeof *buf, cmpd);
            {
                /* The chi-square(1) quantile of a unit normal's square at q. */
                double cq = c->q <= 0.5 ? 0.4549 : c->q <= 0.75 ? 1.3233 : 2.7055;
                tmed[t] = m >= 16 ? buf[(int)(c->q * (m - 1) + 0.5)] / cq : INFINITY;
            }
        }
        free(buf);
    }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            est[p] = 0;
            if (!valid[p]) continue;
            if (c->hp == 0) {
                est[p] = (float)(c->s * mom[p]);
                continue;
            }
            int R = c->agg;
            double sw = 0, s = 0;
            for (int dy = -R; dy <= R; dy++)
                for (int dx = -R; dx <= R; dx++) {
                    int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    size_t q = (size_t)qy * w + qx;
                    if (!valid[q] || isnan(r2[q])) continue;
                    double wt = q == p || c->aug ? 1.0 : guide_w(m, ip, p, q);
                    if (c->binw) wt *= (R == 1 ? k3[dx + 1] * k3[dy + 1] : k5[dx + 2] * k5[dy + 2]);
                    sw += wt;
                    s += wt * r2[q];
                }
            double v = sw > 0 ? s / sw : mom[p];
            if (c->gw) {
                double a = 0, b = 0;
                for (int dy = -2; dy <= 2; dy++)
                    for (int dx = -2; dx <= 2; dx++) {
                        int qx = x + dx, qy = y + dy;
                        if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                        size_t q = (size_t)qy * w + qx;
                        a += k5[dx + 2] * k5[dy + 2] * rr[q];
                        b += k5[dx + 2] * k5[dy + 2] * gg[q];
                    }
                v = b > 1e-6 ? a / b : 0;
            }
            if (c->mn && mom[p] < v) v = mom[p];
            if (tmed && v > c->cap * tmed[(y / T) * tw + x / T])
                v = c->cap * tmed[(y / T) * tw + x / T];
            est[p] = (float)(c->s * v);
        }
    free(r2);
    free(rr);
    free(gg);
    free(tmed);
    free(mom);
}

static void blur3(const float *v, const float *valid, int w, int h, double *out)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double s = 0, sw = 0;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    size_t q = (size_t)qy * w + qx;
                    if (!valid[q]) continue;
                    double k = (2 - abs(dx)) * (2 - abs(dy));
                    s += k * v[q];
                    sw += k;
                }
            out[(size_t)y * w + x] = sw > 0 ? s / sw : 0;
        }
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* One thread's time of the library's estimator per ISA on FILE (medians of reps, interleaved). */
static int time_estimator(const char *path, int reps)
{
    img m;
    if (!load("var_probe", path, &m, 1)) return 1;
    int w = m.w, h = m.h;
    size_t n = (size_t)w * h;
    float *lum = malloc(n * 4), *valid = malloc(n * 4), *ip = malloc(n * 4), *var = malloc(n * 4);
    for (size_t i = 0; i < n; i++) {
        int b = m.bg && m.bg[i] != 0;
        float a[3];
        for (int k = 0; k < 3; k++)
            a[k] = b ? 1.0f : eaw_demod_factor(m.alb[k][i]);
        valid[i] = !b;
        lum[i] = eaw_luma(m.col[0][i] / a[0], m.col[1][i] / a[1], m.col[2][i] / a[2]);
    }
    const float *const pos[3] = {m.pos[0], m.pos[1], m.pos[2]};
    const float *const nrm[3] = {m.nrm[0], m.nrm[1], m.nrm[2]};
    eaw_auto_footprint(pos, valid, w, h, 1, ip);
    static const eaw_isa isas[] = {EAW_ISA_SCALAR, EAW_ISA_AVX2, EAW_ISA_AVX512};
    static const char *names[] = {"SSE2", "AVX2", "AVX-512"};
    double t[3][64];
    if (reps > 64) reps = 64;
    for (int r = 0; r < reps; r++)
        for (int k = 0; k < 3; k++) {
            double t0 = now_s();
            eaw_auto_var_moments_isa(lum, valid, nrm, pos, ip, w, h, 1, isas[k], var, NULL);
            t[k][r] = now_s() - t0;
        }
    for (int k = 0; k < 3; k++) {
        qsort(t[k], (size_t)reps, sizeof(double), cmpd);
        printf("estimator %dx%d one thread %-8s median %.1f ms (min %.1f) over %d\n", w, h,
               names[k], 1e3 * t[k][reps / 2], 1e3 * t[k][0], reps);
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 4 && !strcmp(argv[1], "--time")) return time_estimator(argv[2], atoi(argv[3]));
    const char *dir = "testdata", *scenes = "box,atrium,shadows,sky,glossy", *spps = "1,4,16";
    const char *sfx = "";
    cand c = {1, 0, 2, 0, 0, 16, 0, 0, 0, 1.0, 0, 0, 0.5};
    for (int i = 1; i + 1 < argc; i += 2) {
        const char *k = argv[i], *v = argv[i + 1];
        if (!strcmp(k, "--dir"))
            dir = v;
        else if (!strcmp(k, "--scenes"))
            scenes = v;
        else if (!strcmp(k, "--spp"))
            spps = v;
        else if (!strcmp(k, "--suffix"))
            sfx = v; /* e.g. "_s7": box_4spp_s7.exr */
        else if (!strcmp(k, "--hp"))
            c.hp = atoi(v), c.lib = 0;
        else if (!strcmp(k, "--agg"))
            c.agg = atoi(v);
        else if (!strcmp(k, "--min"))
            c.mn = atoi(v);
        else if (!strcmp(k, "--binw"))
            c.binw = atoi(v);
        else if (!strcmp(k, "--s"))
            c.s = atof(v);
        else if (!strcmp(k, "--cap"))
            c.cap = atof(v);
        else if (!strcmp(k, "--tile"))
            c.tile = atoi(v);
        else if (!strcmp(k, "--q"))
            c.q = atof(v);
        else if (!strcmp(k, "--ug"))
            c.ug = atoi(v);
        else if (!strcmp(k, "--aug"))
            c.aug = atoi(v);
        else if (!strcmp(k, "--gw"))
            c.gw = atoi(v);
        else if (!strcmp(k, "--sl"))
            c.sl = atof(v);
        else if (!strcmp(k, "--truth"))
            c.lib = atoi(v) ? -1 : c.lib;
    }
    char sc[256];
    snprintf(sc, sizeof sc, "%s", scenes);
    char *sv1 = NULL;
    for (char *s = strtok_r(sc, ",", &sv1); s; s = strtok_r(NULL, ",", &sv1)) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s_ref.exr", dir, s);
        img ref;
        if (!load("var_probe", path, &ref, 1)) return 1;
        char sp[64];
        snprintf(sp, sizeof sp, "%s", spps);
        char *sv2 = NULL;
        for (char *q = strtok_r(sp, ",", &sv2); q; q = strtok_r(NULL, ",", &sv2)) {
            int spp = atoi(q);
            snprintf(path, sizeof path, "%s/%s_%dspp%s.exr", dir, s, spp, sfx);
            img m;
            if (!load("var_probe", path, &m, 1)) return 1;
            int w = m.w, h = m.h;
            size_t n = (size_t)w * h;
            eaw_frame fr;
            frame_of(&m, &fr, 1);
            float *o[3] = {malloc(n * 4), malloc(n * 4), malloc(n * 4)};
            eaw_params p;
            eaw_params_default(&p);
            p.mode = EAW_MODE_AUTO;
            if (c.sl > 0) p.sigma_luminance = (float)c.sl;
            eaw_report rep;
            fr.variance = NULL;
            if (eaw_filter(&fr, o, &p, &rep) != EAW_OK) return 1;
            int use_alb = !rep.albedo_rejected;
            /* auto.c's demodulated luminance, validity and the AOV's variance of it. */
            float *lum = malloc(n * 4), *valid = malloc(n * 4), *ip = malloc(n * 4),
                  *tv = malloc(n * 4), *lf2 = malloc(n * 4), *est = malloc(n * 4),
                  *var = malloc(n * 4);
            for (size_t i = 0; i < n; i++) {
                int b = m.bg && m.bg[i] != 0;
                double a[3], cc[3];
                for (int k = 0; k < 3; k++) {
                    a[k] = b || !use_alb ? 1.0 : eaw_demod_factor(m.alb[k][i]);
                    cc[k] = (m.col[k][i] - (m.emi[0] ? m.emi[k][i] : 0)) / a[k];
                }
                int black = use_alb && !(m.alb[0][i] >= EAW_AUTO_ALBEDO_EPS) &&
                            !(m.alb[1][i] >= EAW_AUTO_ALBEDO_EPS) &&
                            !(m.alb[2][i] >= EAW_AUTO_ALBEDO_EPS);
                valid[i] = !b && !black && isfinite(cc[0] + cc[1] + cc[2]);
                lum[i] = valid[i] ? eaw_luma((float)cc[0], (float)cc[1], (float)cc[2]) : 0;
                double l = eaw_luma((float)a[0], (float)a[1], (float)a[2]);
                lf2[i] = (float)(l * l);
                tv[i] = m.var && valid[i] ? m.var[i] / lf2[i] : 0;
            }
            const float *const pos[3] = {m.pos[0], m.pos[1], m.pos[2]};
            eaw_auto_footprint(pos, valid, w, h, 1, ip);
            if (c.lib == -1)
                memcpy(est, tv, n * 4);
            else
                estimate(&m, &c, lum, valid, ip, est);
            if (getenv("PROBE_DUMP")) {
                char dp[600];
                snprintf(dp, sizeof dp, "%s_%s_%d.f32", getenv("PROBE_DUMP"), s, spp);
                FILE *df = fopen(dp, "wb");
                if (df) {
                    fwrite(lum, 4, n, df), fwrite(tv, 4, n, df), fwrite(est, 4, n, df);
                    fwrite(valid, 4, n, df), fclose(df);
                }
            }
            /* Bias against the AOV, raw and through g3x3 (what the filter uses). */
            double *gt = malloc(n * 8), *ge = malloc(n * 8), *rr = malloc(n * 8),
                   *rg = malloc(n * 8);
            blur3(tv, valid, w, h, gt);
            blur3(est, valid, w, h, ge);
            size_t nv = 0;
            double se = 0, st = 0, sge = 0, sgt = 0;
            for (size_t i = 0; i < n; i++)
                if (valid[i] && tv[i] > 0 && gt[i] > 0) {
                    rr[nv] = est[i] / tv[i];
                    rg[nv] = ge[i] / gt[i];
                    se += est[i];
                    st += tv[i];
                    sge += ge[i];
                    sgt += gt[i];
                    nv++;
                }
            double mr = 0, mg = 0;
            if (nv) {
                qsort(rr, nv, 8, cmpd);
                qsort(rg, nv, 8, cmpd);
                mr = rr[nv / 2];
                mg = rg[nv / 2];
            }
            /* auto mode with the candidate in place of the AOV (a positive floor so that no
             * pixel counts as measured noise-free, as on the moments path). */
            for (size_t i = 0; i < n; i++)
                var[i] = (est[i] > 1e-20f ? est[i] : 1e-20f) * lf2[i];
            fr.variance = var;
            if (eaw_filter(&fr, o, &p, &rep) != EAW_OK) return 1;
            eaw_metrics_opts mo;
            eaw_metrics_opts_default(&mo);
            mo.ssim = 1;
            eaw_metrics mm;
            eaw_metrics_compute(ref.col, (const float *const *)o, 3, w, h, NULL, NULL, &mo, &mm);
            printf("%-8s %3d relMSE %.5f ssim %.4f  med(e/t) %.3f med(g/g) %.3f  sum e/t %.3f "
                   "g %.3f\n",
                   s, spp, mm.relmse, mm.ssim, mr, mg, st > 0 ? se / st : 0,
                   sgt > 0 ? sge / sgt : 0);
            free(gt), free(ge), free(rr), free(rg);
            free(lum), free(valid), free(ip), free(tv), free(lf2), free(est), free(var);
            for (int k = 0; k < 3; k++)
                free(o[k]), free(m.emi[k]);
            free(m.bg);
            eaw_exr_close(m.f);
        }
        eaw_exr_close(ref.f);
    }
    return 0;
}
