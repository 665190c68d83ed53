/* metrics.c: pointwise error metrics, SSIM and LDR-FLIP of a test image against a reference. */
#include "metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Below this many pixels, waking the OpenMP team costs more than the work (small crops, tests). */
#define PAR_MIN 65536

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void eaw_metrics_opts_default(eaw_metrics_opts *o)
{
    o->peak = 1.0;
    o->ssim = 1;
    o->flip = 1;
    o->flip_ppd = EAW_FLIP_DEFAULT_PPD;
}

static float clamp01(float v)
{
    /* NaN compares false both ways and would survive; callers pass finite values only. */
    return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
}

float eaw_srgb_encode(float linear)
{
    float c = clamp01(linear);
    if (!(c == c)) return 0.0f;
    /* IEC 61966-2-1:1999, the piecewise sRGB transfer function. */
    return c <= 0.0031308f ? 12.92f * c : 1.055f * powf(c, 1.0f / 2.4f) - 0.055f;
}

static int region_ok(const eaw_rect *r, int width, int height)
{
    return r->w > 0 && r->h > 0 && r->x >= 0 && r->y >= 0 && r->x + r->w <= width &&
           r->y + r->h <= height;
}

/* Per-row partial results, combined in row order so that sums do not depend on threads. */
typedef struct row_acc {
    double se, ae, rel, mrse, smape;
    long long used, nf_ref, nf_test, nan_r, inf_r, nan_t, inf_t;
    double max_abs;
    int max_x, max_c;
} row_acc;

static void pointwise(const float *const *ref, const float *const *test, int nchan, int width,
                      const eaw_rect *rg, unsigned char *valid, eaw_metrics *m)
{
    row_acc *rows = calloc((size_t)rg->h, sizeof *rows);
    if (!rows) return;
#pragma omp parallel for schedule(static) if ((long long)rg->w * rg->h >= PAR_MIN)
    for (int j = 0; j < rg->h; j++) {
        row_acc a;
        memset(&a, 0, sizeof a);
        a.max_abs = -1.0;
        size_t row = (size_t)(rg->y + j) * (size_t)width;
        for (int i = 0; i < rg->w; i++) {
            size_t k = row + (size_t)(rg->x + i);
            int bad_r = 0, bad_t = 0;
            for (int c = 0; c < nchan; c++) {
                float r = ref[c][k], t = test[c][k];
                if (isnan(r))
                    a.nan_r++, bad_r = 1;
                else if (isinf(r))
                    a.inf_r++, bad_r = 1;
                if (isnan(t))
                    a.nan_t++, bad_t = 1;
                else if (isinf(t))
                    a.inf_t++, bad_t = 1;
            }
            a.nf_ref += bad_r;
            a.nf_test += bad_t;
            valid[(size_t)j * (size_t)rg->w + (size_t)i] = !(bad_r || bad_t);
            if (bad_r || bad_t) continue;
            a.used++;
            for (int c = 0; c < nchan; c++) {
                double r = ref[c][k], t = test[c][k];
                double d = t - r, ad = fabs(d), d2 = d * d;
                a.se += d2;
                a.ae += ad;
                a.rel += d2 / (r * r + 0.01);
                a.mrse += d2 / ((r + 0.01) * (r + 0.01));
                a.smape += ad / (fabs(t) + fabs(r) + 0.01);
                if (ad > a.max_abs) a.max_abs = ad, a.max_x = i, a.max_c = c;
            }
        }
        rows[j] = a;
    }
    double se = 0, ae = 0, rel = 0, mrse = 0, smape = 0;
    m->max_abs = NAN;
    m->max_x = m->max_y = m->max_c = -1;
    for (int j = 0; j < rg->h; j++) {
        const row_acc *a = &rows[j];
        se += a->se, ae += a->ae, rel += a->rel, mrse += a->mrse, smape += a->smape;
        m->used += a->used;
        m->nonfinite_ref += a->nf_ref;
        m->nonfinite_test += a->nf_test;
        m->nan_ref += a->nan_r, m->inf_ref += a->inf_r;
        m->nan_test += a->nan_t, m->inf_test += a->inf_t;
        /* Strictly greater: the first maximum in scan order wins, as in OIIO's compare. */
        if (a->used && (isnan(m->max_abs) || a->max_abs > m->max_abs)) {
            m->max_abs = a->max_abs;
            m->max_x = rg->x + a->max_x;
            m->max_y = rg->y + j;
            m->max_c = a->max_c;
        }
    }
    free(rows);
    double n = (double)m->used * nchan;
    if (m->used == 0) {
        m->mse = m->rmse = m->mae = m->relmse = m->mrse = m->smape = m->psnr = NAN;
        return;
    }
    m->mse = se / n;
    m->rmse = sqrt(m->mse);
    m->mae = ae / n;
    m->relmse = rel / n;
    m->mrse = mrse / n;
    m->smape = smape / n;
}

/* SSIM (Wang, Bovik, Sheikh, Simoncelli, IEEE TIP 13(4), 2004, eq. 13 with the Gaussian window
 * of sec. III-C): R = 5 gives the 11x11 window, weights normalised to sum 1, only windows that
 * lie wholly inside the region (as in the authors' MATLAB ssim_index with 'valid' filtering). */
#define SSIM_R 5
#define SSIM_N (2 * SSIM_R + 1)

double eaw_ssim_plane(const float *ref, const float *test, const unsigned char *valid, int width,
                      int height, const eaw_rect *region, long long *nwin)
{
    eaw_rect rg = region ? *region : (eaw_rect){0, 0, width, height};
    if (nwin) *nwin = 0;
    if (!region_ok(&rg, width, height) || rg.w < SSIM_N || rg.h < SSIM_N) return NAN;
    double g[SSIM_N], gs = 0;
    for (int i = 0; i < SSIM_N; i++) {
        double x = i - SSIM_R;
        g[i] = exp(-x * x / (2.0 * 1.5 * 1.5));
        gs += g[i];
    }
    for (int i = 0; i < SSIM_N; i++)
        g[i] /= gs;
    const double C1 = (0.01 * 1.0) * (0.01 * 1.0), C2 = (0.03 * 1.0) * (0.03 * 1.0);
    int ow = rg.w - 2 * SSIM_R, oh = rg.h - 2 * SSIM_R;
    double *rowsum = calloc((size_t)oh, sizeof *rowsum);
    long long *rowcnt = calloc((size_t)oh, sizeof *rowcnt);
    int alloc_fail = !rowsum || !rowcnt;
    if (!alloc_fail) {
#pragma omp parallel if ((long long)rg.w * rg.h >= PAR_MIN)
        {
            /* Vertical sums of the five moments per column, then horizontal per window. */
            double *v = malloc(sizeof(double) * 5 * (size_t)rg.w);
            int *vbad = malloc(sizeof(int) * (size_t)rg.w);
            if (!v || !vbad) {
#pragma omp atomic write
                alloc_fail = 1;
            }
#pragma omp for schedule(static)
            for (int oy = 0; oy < oh; oy++) {
                if (!v || !vbad) continue;
                for (int i = 0; i < rg.w; i++) {
                    double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
                    int bad = 0;
                    for (int t = 0; t < SSIM_N; t++) {
                        int py = oy + t; /* region-relative */
                        size_t k = (size_t)(rg.y + py) * (size_t)width + (size_t)(rg.x + i);
                        if (valid && !valid[(size_t)py * (size_t)rg.w + (size_t)i]) {
                            bad = 1;
                            continue;
                        }
                        double a = clamp01(ref[k]), b = clamp01(test[k]), w = g[t];
                        mx += w * a, my += w * b;
                        xx += w * a * a, yy += w * b * b, xy += w * a * b;
                    }
                    v[5 * i] = mx, v[5 * i + 1] = my, v[5 * i + 2] = xx;
                    v[5 * i + 3] = yy, v[5 * i + 4] = xy;
                    vbad[i] = bad;
                }
                double sum = 0;
                long long cnt = 0;
                for (int ox = 0; ox < ow; ox++) {
                    double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
                    int bad = 0;
                    for (int t = 0; t < SSIM_N; t++) {
                        const double *p = &v[5 * (ox + t)];
                        double w = g[t];
                        bad |= vbad[ox + t];
                        mx += w * p[0], my += w * p[1], xx += w * p[2];
                        yy += w * p[3], xy += w * p[4];
                    }
                    if (bad) continue;
                    double sx = xx - mx * mx, sy = yy - my * my, sxy = xy - mx * my;
                    sum += ((2 * mx * my + C1) * (2 * sxy + C2)) /
                           ((mx * mx + my * my + C1) * (sx + sy + C2));
                    cnt++;
                }
                rowsum[oy] = sum;
                rowcnt[oy] = cnt;
            }
            free(v);
            free(vbad);
        }
    }
    double total = 0;
    long long n = 0;
    if (!alloc_fail)
        for (int oy = 0; oy < oh; oy++)
            total += rowsum[oy], n += rowcnt[oy];
    free(rowsum);
    free(rowcnt);
    if (alloc_fail || n == 0) return NAN;
    if (nwin) *nwin = n;
    return total / n;
}

/* ---- LDR-FLIP: Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström, Fairchild, "FLIP: A
 * Difference Evaluator for Alternating Images", Proc. ACM CGIT 3(2), HPG 2020. Section numbers
 * below are the paper's; constants are those of the authors' reference code. */

/* sRGB to XYZ (D65) matrix and its inverse, and the D65 white of that matrix. */
static const double RGB2XYZ[3][3] = {
    {10135552.0 / 24577794, 8788810.0 / 24577794, 4435075.0 / 24577794},
    {2613072.0 / 12288897, 8788810.0 / 12288897, 887015.0 / 12288897},
    {1425312.0 / 73733382, 8788810.0 / 73733382, 70074185.0 / 73733382}};
static const double XYZ2RGB[3][3] = {{3.241003275, -1.537398934, -0.498615861},
                                     {-0.969224334, 1.875930071, 0.041554224},
                                     {0.055639423, -0.204011202, 1.057148933}};
static const double WHITE[3] = {0.950428545, 1.0, 1.088900371};

static double srgb_decode(double c)
{
    return c > 0.04045 ? pow((c + 0.055) / 1.055, 2.4) : c / 12.92;
}

static void mat3(const double m[3][3], const double in[3], double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = m[i][0] * in[0] + m[i][1] * in[1] + m[i][2] * in[2];
}

/* Linear RGB to Hunt-adjusted CIELAB (sec. 4.1: a and b scaled by 0.01 L). */
static void linrgb_to_hunt_lab(const double rgb[3], double lab[3])
{
    double xyz[3], f[3];
    mat3(RGB2XYZ, rgb, xyz);
    const double d = 6.0 / 29.0;
    for (int i = 0; i < 3; i++) {
        double t = xyz[i] / WHITE[i];
        f[i] = t > d * d * d ? cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
    }
    double L = 116 * f[1] - 16;
    lab[0] = L;
    lab[1] = 0.01 * L * 500 * (f[0] - f[1]);
    lab[2] = 0.01 * L * 200 * (f[1] - f[2]);
}

static double hyab(const double a[3], const double b[3])
{
    double dl = a[0] - b[0], da = a[1] - b[1], db = a[2] - b[2];
    return fabs(dl) + sqrt(da * da + db * db);
}

/* Correlate each row (dir 0) or column (dir 1) of src (w x h) with kernel k of radius r, with
 * clamp-to-edge borders as in the reference code. */
static void conv1d(const float *src, float *dst, int w, int h, const double *k, int r, int dir)
{
#pragma omp parallel for schedule(static) if ((long long)w * h >= PAR_MIN)
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double s = 0;
            for (int t = -r; t <= r; t++) {
                int xx = x, yy = y;
                if (dir == 0)
                    xx = x + t < 0 ? 0 : (x + t >= w ? w - 1 : x + t);
                else
                    yy = y + t < 0 ? 0 : (y + t >= h ? h - 1 : y + t);
                s += k[t + r] * src[(size_t)yy * (size_t)w + (size_t)xx];
            }
            dst[(size_t)y * (size_t)w + (size_t)x] = (float)s;
        }
}

/* Separable 2D filter: rows with kx, then columns with ky. tmp is w*h scratch. */
static void conv2d(const float *src, float *dst, float *tmp, int w, int h, const double *kx,
                   const double *ky, int r)
{
    conv1d(src, tmp, w, h, kx, r, 0);
    conv1d(tmp, dst, w, h, ky, r, 1);
}

/* Contrast sensitivity filters (sec. 3.1.1, eq. 2): a sum of Gaussians in visual degrees. */
typedef struct csf {
    double a1, b1, a2, b2;
} csf;
static const csf CSF[3] = {{1, 0.0047, 0, 1e-5}, {1, 0.0053, 0, 1e-5}, {34.1, 0.04, 13.5, 0.025}};

typedef struct flip_work {
    int w, h, r_csf, r_feat;
    double *csf_k[3][2]; /* per channel, per Gaussian term: normalised 1D kernel */
    double csf_wt[3][2]; /* weight of each separable term in the 2D kernel (sum 1) */
    double *edge_k, *point_k, *gauss_k;
} flip_work;

static void flip_work_free(flip_work *fw)
{
    for (int c = 0; c < 3; c++)
        free(fw->csf_k[c][0]), free(fw->csf_k[c][1]);
    free(fw->edge_k), free(fw->point_k), free(fw->gauss_k);
}

static int flip_kernels(flip_work *fw, double ppd)
{
    double bmax = 0.04; /* largest b of all three CSFs: the filters share one radius */
    fw->r_csf = (int)ceil(3 * sqrt(bmax / (2 * M_PI * M_PI)) * ppd);
    int n = 2 * fw->r_csf + 1;
    for (int c = 0; c < 3; c++) {
        double a[2] = {CSF[c].a1, CSF[c].a2}, b[2] = {CSF[c].b1, CSF[c].b2}, tot = 0, s[2];
        for (int t = 0; t < 2; t++) {
            fw->csf_k[c][t] = malloc(sizeof(double) * (size_t)n);
            if (!fw->csf_k[c][t]) return 0;
            s[t] = 0;
            for (int i = 0; i < n; i++) {
                double x = (i - fw->r_csf) / ppd;
                fw->csf_k[c][t][i] = exp(-M_PI * M_PI * x * x / b[t]);
                s[t] += fw->csf_k[c][t][i];
            }
            for (int i = 0; i < n; i++)
                fw->csf_k[c][t][i] /= s[t];
            /* 2D sum of this term before normalisation: a sqrt(pi/b) (sum of 1D)^2 */
            fw->csf_wt[c][t] = a[t] * sqrt(M_PI / b[t]) * s[t] * s[t];
            tot += fw->csf_wt[c][t];
        }
        fw->csf_wt[c][0] /= tot;
        fw->csf_wt[c][1] /= tot;
    }
    /* Edge and point detectors (sec. 3.2, eqs. 8-9): first and second derivative of a Gaussian
     * with sd = w/2 degrees, w = 0.082; positive and negative weights each normalised to 1. */
    double sd = 0.5 * 0.082 * ppd;
    fw->r_feat = (int)ceil(3 * sd);
    int m = 2 * fw->r_feat + 1;
    fw->edge_k = malloc(sizeof(double) * (size_t)m);
    fw->point_k = malloc(sizeof(double) * (size_t)m);
    fw->gauss_k = malloc(sizeof(double) * (size_t)m);
    if (!fw->edge_k || !fw->point_k || !fw->gauss_k) return 0;
    double ep = 0, en = 0, pp = 0, pn = 0, gs = 0;
    for (int i = 0; i < m; i++) {
        double x = i - fw->r_feat, g = exp(-x * x / (2 * sd * sd));
        fw->gauss_k[i] = g;
        fw->edge_k[i] = -x * g;
        fw->point_k[i] = (x * x / (sd * sd) - 1) * g;
        gs += g;
        if (fw->edge_k[i] > 0)
            ep += fw->edge_k[i];
        else
            en -= fw->edge_k[i];
        if (fw->point_k[i] > 0)
            pp += fw->point_k[i];
        else
            pn -= fw->point_k[i];
    }
    /* The 2D kernel is f(x) g(y): its positive (negative) part sums to P_f (N_f) times sum g. */
    for (int i = 0; i < m; i++) {
        fw->edge_k[i] /= fw->edge_k[i] > 0 ? ep : en;
        fw->point_k[i] /= fw->point_k[i] > 0 ? pp : pn;
        fw->gauss_k[i] /= gs;
    }
    return 1;
}

/* sRGB planes of the region to YCxCz (sec. 3.1: the linearised CIELAB of Flohr et al.). */
static void to_ycxcz(const float *const in[3], const unsigned char *valid, int width,
                     const eaw_rect *rg, float *out[3])
{
#pragma omp parallel for schedule(static) if ((long long)rg->w * rg->h >= PAR_MIN)
    for (int j = 0; j < rg->h; j++)
        for (int i = 0; i < rg->w; i++) {
            size_t k = (size_t)(rg->y + j) * (size_t)width + (size_t)(rg->x + i);
            size_t o = (size_t)j * (size_t)rg->w + (size_t)i;
            double rgb[3] = {0, 0, 0}, xyz[3];
            if (!valid || valid[o])
                for (int c = 0; c < 3; c++)
                    rgb[c] = srgb_decode(clamp01(in[c][k]));
            mat3(RGB2XYZ, rgb, xyz);
            double X = xyz[0] / WHITE[0], Y = xyz[1] / WHITE[1], Z = xyz[2] / WHITE[2];
            out[0][o] = (float)(116 * Y - 16);
            out[1][o] = (float)(500 * (X - Y));
            out[2][o] = (float)(200 * (Y - Z));
        }
}

/* Colour pipeline filtering (sec. 3.1.1) of one YCxCz image into filt[3]. */
static void csf_filter(const flip_work *fw, float *const ycc[3], float *filt[3], float *tmp,
                       float *tmp2)
{
    size_t n = (size_t)fw->w * (size_t)fw->h;
    for (int c = 0; c < 3; c++) {
        conv2d(ycc[c], filt[c], tmp, fw->w, fw->h, fw->csf_k[c][0], fw->csf_k[c][0], fw->r_csf);
        if (fw->csf_wt[c][1] > 0) {
            conv2d(ycc[c], tmp2, tmp, fw->w, fw->h, fw->csf_k[c][1], fw->csf_k[c][1], fw->r_csf);
            for (size_t k = 0; k < n; k++)
                filt[c][k] = (float)(fw->csf_wt[c][0] * filt[c][k] + fw->csf_wt[c][1] * tmp2[k]);
        }
    }
}

/* Filtered YCxCz to Hunt-adjusted L*a*b*, through linear RGB clamped to [0,1] (sec. 3.1.2). */
static void ycc_to_lab(const float *const ycc, const float *const cx, const float *const cz,
                       size_t k, double lab[3])
{
    double y = (ycc[k] + 16.0) / 116.0;
    double xyz[3] = {(y + cx[k] / 500.0) * WHITE[0], y * WHITE[1], (y - cz[k] / 200.0) * WHITE[2]};
    double rgb[3];
    mat3(XYZ2RGB, xyz, rgb);
    for (int c = 0; c < 3; c++)
        rgb[c] = rgb[c] < 0 ? 0 : (rgb[c] > 1 ? 1 : rgb[c]);
    linrgb_to_hunt_lab(rgb, lab);
}

/* Feature magnitudes of normalised luminance yn: |edge| into e, |point| into p. */
static void features(const flip_work *fw, const float *yn, float *e, float *p, float *tmp,
                     float *gx, float *gy)
{
    size_t n = (size_t)fw->w * (size_t)fw->h;
    conv2d(yn, gx, tmp, fw->w, fw->h, fw->edge_k, fw->gauss_k, fw->r_feat);
    conv2d(yn, gy, tmp, fw->w, fw->h, fw->gauss_k, fw->edge_k, fw->r_feat);
    for (size_t k = 0; k < n; k++)
        e[k] = hypotf(gx[k], gy[k]);
    conv2d(yn, gx, tmp, fw->w, fw->h, fw->point_k, fw->gauss_k, fw->r_feat);
    conv2d(yn, gy, tmp, fw->w, fw->h, fw->gauss_k, fw->point_k, fw->r_feat);
    for (size_t k = 0; k < n; k++)
        p[k] = hypotf(gx[k], gy[k]);
}

eaw_result eaw_flip_ldr(const float *const ref[3], const float *const test[3],
                        const unsigned char *valid, int width, int height, const eaw_rect *region,
                        double ppd, float *map, double *mean)
{
    eaw_rect rg = region ? *region : (eaw_rect){0, 0, width, height};
    if (!region_ok(&rg, width, height) || !(ppd > 0) || !mean) return EAW_ERR_ARG;
    flip_work fw;
    memset(&fw, 0, sizeof fw);
    fw.w = rg.w, fw.h = rg.h;
    size_t n = (size_t)rg.w * (size_t)rg.h;
    enum { NBUF = 16 };
    float *buf[NBUF] = {0};
    eaw_result res = EAW_ERR_NOMEM;
    if (!flip_kernels(&fw, ppd)) goto done;
    for (int i = 0; i < NBUF; i++)
        if (!(buf[i] = malloc(sizeof(float) * n))) goto done;
    float *ycr[3] = {buf[0], buf[1], buf[2]}, *yct[3] = {buf[3], buf[4], buf[5]};
    float *fr[3] = {buf[6], buf[7], buf[8]}, *ft[3] = {buf[9], buf[10], buf[11]};
    float *tmp = buf[12], *tmp2 = buf[13], *t3 = buf[14], *t4 = buf[15];
    to_ycxcz(ref, valid, width, &rg, ycr);
    to_ycxcz(test, valid, width, &rg, yct);
    csf_filter(&fw, ycr, fr, tmp, tmp2);
    csf_filter(&fw, yct, ft, tmp, tmp2);

    /* Colour difference, redistributed (sec. 3.1.3, eq. 5): cmax is the HyAB distance between
     * pure green and pure blue, both to the power qc = 0.7; pc = 0.4, pt = 0.95. */
    const double qc = 0.7, qf = 0.5, pc = 0.4, pt = 0.95;
    double green[3], blue[3];
    linrgb_to_hunt_lab((const double[3]){0, 1, 0}, green);
    linrgb_to_hunt_lab((const double[3]){0, 0, 1}, blue);
    double cmax = pow(hyab(green, blue), qc), pccmax = pc * cmax;
    /* The colour error goes into tmp2 (fr/ft are no longer needed after this loop). */
#pragma omp parallel for schedule(static) if ((long long)n >= PAR_MIN)
    for (size_t k = 0; k < n; k++) {
        double a[3], b[3];
        ycc_to_lab(fr[0], fr[1], fr[2], k, a);
        ycc_to_lab(ft[0], ft[1], ft[2], k, b);
        double dc = pow(hyab(a, b), qc);
        tmp2[k] = (float)(dc < pccmax ? pt / pccmax * dc
                                      : pt + (dc - pccmax) / (cmax - pccmax) * (1.0 - pt));
    }

    /* Feature pipeline (sec. 3.2) on the unfiltered luminance, normalised as (Y + 16) / 116. */
    for (size_t k = 0; k < n; k++) {
        ycr[1][k] = (ycr[0][k] + 16.0f) / 116.0f;
        yct[1][k] = (yct[0][k] + 16.0f) / 116.0f;
    }
    float *er = fr[0], *pr = fr[1], *et = ft[0], *ptst = ft[1];
    features(&fw, ycr[1], er, pr, tmp, t3, t4);
    features(&fw, yct[1], et, ptst, tmp, t3, t4);

    double sum = 0;
    long long cnt = 0;
    for (size_t k = 0; k < n; k++) {
        double df = fmax(fabs((double)er[k] - et[k]), fabs((double)pr[k] - ptst[k]));
        df = pow(df / sqrt(2.0), qf);
        double e = pow(tmp2[k], 1.0 - df); /* eq. 10 */
        int ok = !valid || valid[k];
        if (map) map[k] = ok ? (float)e : NAN;
        if (ok) sum += e, cnt++;
    }
    *mean = cnt ? sum / cnt : NAN;
    res = EAW_OK;
done:
    for (int i = 0; i < NBUF; i++)
        free(buf[i]);
    flip_work_free(&fw);
    return res;
}

void eaw_metrics_error_map(const float *const *ref, const float *const *test, int nchan, int width,
                           int height, const eaw_rect *region, float *out)
{
    eaw_rect rg = region ? *region : (eaw_rect){0, 0, width, height};
    if (!region_ok(&rg, width, height) || nchan < 1) return;
#pragma omp parallel for schedule(static) if ((long long)rg.w * rg.h >= PAR_MIN)
    for (int j = 0; j < rg.h; j++)
        for (int i = 0; i < rg.w; i++) {
            size_t k = (size_t)(rg.y + j) * (size_t)width + (size_t)(rg.x + i);
            double s = 0;
            int bad = 0;
            for (int c = 0; c < nchan; c++) {
                float r = ref[c][k], t = test[c][k];
                if (!isfinite(r) || !isfinite(t))
                    bad = 1;
                else
                    s += fabs((double)t - r);
            }
            out[(size_t)j * (size_t)rg.w + (size_t)i] = bad ? NAN : (float)(s / nchan);
        }
}

eaw_result eaw_metrics_compute(const float *const *ref, const float *const *test, int nchan,
                               int width, int height, const eaw_rect *region,
                               const eaw_display_planes *display, const eaw_metrics_opts *opts,
                               eaw_metrics *out)
{
    eaw_metrics_opts def;
    if (!opts) {
        eaw_metrics_opts_default(&def);
        opts = &def;
    }
    if (!ref || !test || !out || nchan < 1 || nchan > EAW_METRICS_MAX_CHANNELS || width < 1 ||
        height < 1)
        return EAW_ERR_ARG;
    for (int c = 0; c < nchan; c++)
        if (!ref[c] || !test[c]) return EAW_ERR_ARG;
    eaw_rect rg = region ? *region : (eaw_rect){0, 0, width, height};
    if (!region_ok(&rg, width, height)) return EAW_ERR_ARG;
    memset(out, 0, sizeof *out);
    out->nchan = nchan;
    out->pixels = (long long)rg.w * rg.h;
    out->ssim = out->flip = NAN;
    size_t n = (size_t)rg.w * (size_t)rg.h;
    unsigned char *valid = malloc(n);
    if (!valid) return EAW_ERR_NOMEM;
    pointwise(ref, test, nchan, width, &rg, valid, out);
    if (out->used && !isnan(out->mse))
        out->psnr = out->mse > 0 ? 10.0 * log10(opts->peak * opts->peak / out->mse) : INFINITY;
    else
        out->psnr = NAN;
    int have_disp = display && display->ref[0] && display->ref[1] && display->ref[2] &&
                    display->test[0] && display->test[1] && display->test[2];
    if (opts->ssim && out->used) {
        /* Mean over channels of the per-channel mean SSIM. */
        const float *const *sr = have_disp ? display->ref : ref;
        const float *const *st = have_disp ? display->test : test;
        int sc = have_disp ? 3 : nchan;
        double s = 0;
        long long w = 0;
        for (int c = 0; c < sc; c++) {
            s += eaw_ssim_plane(sr[c], st[c], valid, width, height, &rg, &w);
        }
        out->ssim = s / sc;
        out->ssim_windows = w;
        out->ssim_display = have_disp;
    }
    eaw_result res = EAW_OK;
    if (opts->flip && out->used && (have_disp || nchan == 1 || nchan == 3)) {
        /* Without display planes, FLIP sees the built-in sRGB encoding of the linear values
         * (a single channel as grey). */
        const float *fr[3], *ft[3];
        float *enc = NULL;
        if (have_disp) {
            for (int c = 0; c < 3; c++)
                fr[c] = display->ref[c], ft[c] = display->test[c];
        } else {
            int ec = nchan;
            enc = malloc(sizeof(float) * n * 2 * (size_t)ec);
            if (!enc) {
                free(valid);
                return EAW_ERR_NOMEM;
            }
            for (int c = 0; c < ec; c++)
                for (int j = 0; j < rg.h; j++)
                    for (int i = 0; i < rg.w; i++) {
                        size_t k = (size_t)(rg.y + j) * (size_t)width + (size_t)(rg.x + i);
                        size_t o = (size_t)j * (size_t)rg.w + (size_t)i;
                        float a = ref[c][k], b = test[c][k];
                        enc[(2 * (size_t)c) * n + o] = isfinite(a) ? eaw_srgb_encode(a) : 0.0f;
                        enc[(2 * (size_t)c + 1) * n + o] = isfinite(b) ? eaw_srgb_encode(b) : 0.0f;
                    }
            for (int c = 0; c < 3; c++) {
                int s = ec == 1 ? 0 : c;
                fr[c] = enc + (2 * (size_t)s) * n;
                ft[c] = enc + (2 * (size_t)s + 1) * n;
            }
        }
        double fm = NAN;
        if (have_disp)
            res = eaw_flip_ldr(fr, ft, valid, width, height, &rg, opts->flip_ppd, NULL, &fm);
        else
            res = eaw_flip_ldr(fr, ft, valid, rg.w, rg.h, NULL, opts->flip_ppd, NULL, &fm);
        free(enc);
        out->flip = fm;
        out->flip_display = have_disp;
    }
    free(valid);
    return res;
}
