/* colordist.c: measures the literal filter with the colour distance taken on log(1+c) against
 * linear c, over a sigma sweep, by relMSE and SSIM against a reference (issue 9, item 4).
 *
 *   colordist NOISY.exr REF.exr   prints one line per (distance, sigma_c)
 *
 * The filter here is the DESIGN contract evaluated literally in double (as atrous.c's reference
 * loop), except that w_c = exp(-|T(c_i(p)) - T(c_i(q))|^2 / sigma_c^2) with T applied to the
 * current level's linear colour; the averaged values stay linear. With T = identity it must
 * equal eaw_filter(EAW_ISA_REFERENCE), and with T = log that with EAW_COLOR_DISTANCE_LOG on the
 * reference and the fast path: the first lines printed check that (exit 1 when they differ). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aov.h"
#include "eaw.h"
#include "imageio.h"
#include "metrics.h"

static const double kb3[5] = {1.0 / 16, 1.0 / 4, 3.0 / 8, 1.0 / 4, 1.0 / 16};

static double tlog(double x)
{
    return x >= 0 ? log1p(x) : -log1p(-x);
}

/* One literal run; dist 0 = linear, 1 = log(1+x). Finite inputs only (the scenes are). */
static void filter(int w, int h, const float *const col[3], const float *const nrm[3],
                   const float *const pos[3], int levels, double sc, double sn, double sp, int dist,
                   float *out[3])
{
    size_t n = (size_t)w * (size_t)h;
    double *c[3], *d[3], *g[3];
    for (int k = 0; k < 3; k++) {
        c[k] = malloc(n * sizeof(double));
        d[k] = malloc(n * sizeof(double));
        g[k] = malloc(n * sizeof(double));
        for (size_t i = 0; i < n; i++)
            c[k][i] = col[k][i];
    }
    for (int lv = 0; lv < levels; lv++) {
        long s = 1L << lv;
        for (int k = 0; k < 3; k++)
            for (size_t i = 0; i < n; i++)
                g[k][i] = dist ? tlog(c[k][i]) : c[k][i];
        double sc2 = sc * sc, sn2 = (double)s * s * sn * sn, sp2 = sp * sp;
#pragma omp parallel for schedule(static)
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                size_t p = (size_t)y * w + x;
                double sum[3] = {0, 0, 0}, sw = 0;
                for (int dy = -2; dy <= 2; dy++)
                    for (int dx = -2; dx <= 2; dx++) {
                        long qx = x + dx * s, qy = y + dy * s;
                        if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                        size_t q = (size_t)qy * w + (size_t)qx;
                        double dc = 0, dn = 0, dp = 0;
                        for (int k = 0; k < 3; k++) {
                            double t = g[k][p] - g[k][q];
                            dc += t * t;
                            if (nrm[0]) t = (double)nrm[k][p] - nrm[k][q], dn += t * t;
                            if (pos[0]) t = (double)pos[k][p] - pos[k][q], dp += t * t;
                        }
                        double wt = kb3[dx + 2] * kb3[dy + 2] * exp(-dc / sc2);
                        if (nrm[0]) wt *= exp(-dn / sn2);
                        if (pos[0]) wt *= exp(-dp / sp2);
                        for (int k = 0; k < 3; k++)
                            sum[k] += wt * c[k][q];
                        sw += wt;
                    }
                for (int k = 0; k < 3; k++)
                    d[k][p] = sum[k] / sw;
            }
        for (int k = 0; k < 3; k++) {
            double *t = c[k];
            c[k] = d[k];
            d[k] = t;
        }
    }
    for (int k = 0; k < 3; k++) {
        for (size_t i = 0; i < n; i++)
            out[k][i] = (float)c[k][i];
        free(c[k]);
        free(d[k]);
        free(g[k]);
    }
}

static int load(const char *path, eaw_exr **f, eaw_aov_map *m, const float *pl[3][3])
{
    char err[1024];
    eaw_aov_overrides ov;
    memset(&ov, 0, sizeof ov);
    if (eaw_image_open(path, 0, f, NULL, err, sizeof err) != EAW_OK ||
        eaw_aov_detect(*f, &ov, m, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "colordist: %s: %s\n", path, err);
        return 0;
    }
    for (int k = 0; k < 3; k++) {
        const eaw_aov_ref *r = &m->aov[k];
        pl[k][0] = pl[k][1] = pl[k][2] = NULL;
        if (r->part < 0) continue;
        const char *names[3];
        int nn = eaw_aov_channel_names(*f, r, names);
        if (eaw_exr_load(*f, r->part, names, nn, err, sizeof err) != EAW_OK) {
            fprintf(stderr, "colordist: %s: %s\n", path, err);
            return 0;
        }
        for (int i = 0; i < 3; i++)
            pl[k][i] = (*f)->parts[r->part].channels[r->chan[i]].data;
    }
    return 1;
}

static void score(const float *const ref[3], float *const test[3], int w, int h, double *rel,
                  double *ssim)
{
    size_t n = (size_t)w * (size_t)h;
    float *dr[3], *dt[3];
    for (int k = 0; k < 3; k++) {
        dr[k] = malloc(n * sizeof(float));
        dt[k] = malloc(n * sizeof(float));
        for (size_t i = 0; i < n; i++) {
            dr[k][i] = eaw_srgb_encode(ref[k][i]);
            dt[k][i] = eaw_srgb_encode(test[k][i]);
        }
    }
    eaw_display_planes dp = {{dr[0], dr[1], dr[2]}, {dt[0], dt[1], dt[2]}};
    eaw_metrics_opts mo;
    eaw_metrics_opts_default(&mo);
    mo.ssim = 1;
    eaw_metrics m;
    eaw_metrics_compute(ref, (const float *const *)test, 3, w, h, NULL, &dp, &mo, &m);
    *rel = m.relmse;
    *ssim = m.ssim;
    for (int k = 0; k < 3; k++)
        free(dr[k]), free(dt[k]);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: colordist NOISY.exr REF.exr\n");
        return 2;
    }
    eaw_exr *fn = NULL, *fr = NULL;
    eaw_aov_map mn, mr;
    const float *pn[3][3], *pr[3][3];
    if (!load(argv[1], &fn, &mn, pn) || !load(argv[2], &fr, &mr, pr)) return 1;
    const eaw_part *cp = &fn->parts[mn.aov[0].part];
    int w = cp->width, h = cp->height;
    size_t n = (size_t)w * (size_t)h;
    float *out[3], *chk[3];
    for (int k = 0; k < 3; k++)
        out[k] = malloc(n * sizeof(float)), chk[k] = malloc(n * sizeof(float));
    eaw_params p;
    eaw_params_default(&p);
    /* The identity transform is the contract: compare with the library's reference loop. */
    p.isa = EAW_ISA_REFERENCE;
    eaw_frame fr0 = {.width = w, .height = h};
    for (int i = 0; i < 3; i++)
        fr0.color[i] = pn[0][i], fr0.normal[i] = pn[1][i], fr0.position[i] = pn[2][i];
    double lo = INFINITY, hi = -INFINITY, worst = 0;
    for (int k = 0; k < 3; k++)
        for (size_t i = 0; i < n; i++)
            lo = fmin(lo, pn[0][k][i]), hi = fmax(hi, pn[0][k][i]);
    /* Library against this file's loop: identity and reference, log and reference, log and the
     * fast path (whose bound is 1e-5 of the image range, issue 5). */
    static const struct {
        int dist;
        eaw_isa isa;
        float sc;
    } cmp[] = {{0, EAW_ISA_REFERENCE, 1.0f},
               {0, EAW_ISA_AUTO, 0.25f},
               {1, EAW_ISA_REFERENCE, 0.25f},
               {1, EAW_ISA_AUTO, 0.25f}};
    for (size_t j = 0; j < sizeof cmp / sizeof cmp[0]; j++) {
        p.isa = cmp[j].isa;
        p.sigma_color = cmp[j].sc;
        p.color_distance = cmp[j].dist ? EAW_COLOR_DISTANCE_LOG : EAW_COLOR_DISTANCE_LINEAR;
        eaw_report rep;
        eaw_filter(&fr0, chk, &p, &rep);
        filter(w, h, pn[0], pn[1], pn[2], p.levels, p.sigma_color, p.sigma_normal, p.sigma_position,
               cmp[j].dist, out);
        double md = 0;
        for (int k = 0; k < 3; k++)
            for (size_t i = 0; i < n; i++)
                md = fmax(md, fabs((double)out[k][i] - chk[k][i]));
        md /= hi - lo;
        printf("# %s sigma_c %g vs eaw_filter %s: max diff %.3g of the range\n",
               cmp[j].dist ? "log" : "identity", cmp[j].sc, eaw_isa_name(rep.isa_used), md);
        worst = fmax(worst, md);
    }
    eaw_params_default(&p);
    double rel, ssim;
    score(pr[0], (float *const *)pn[0], w, h, &rel, &ssim);
    printf("# %s: noisy input relMSE %.5f SSIM %.4f\n", argv[1], rel, ssim);
    static const double sig[] = {0.03, 0.06, 0.125, 0.25, 0.5, 1, 2, 4, 8, 16};
    for (int dist = 0; dist < 2; dist++)
        for (size_t i = 0; i < sizeof sig / sizeof sig[0]; i++) {
            filter(w, h, pn[0], pn[1], pn[2], p.levels, sig[i], p.sigma_normal, p.sigma_position,
                   dist, out);
            score(pr[0], out, w, h, &rel, &ssim);
            printf("%s %g relmse %.5f ssim %.4f\n", dist ? "log" : "linear", sig[i], rel, ssim);
        }
    eaw_exr_close(fn);
    eaw_exr_close(fr);
    return worst <= 1e-5 ? 0 : 1;
}
