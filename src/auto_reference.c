/* auto_reference.c: one auto-mode level by its formulas (auto_kernel.h) in double, tap by tap:
 * the oracle for the vectorised row kernels. */
#include <math.h>

#include "auto_kernel.h"

static const double kb3[5] = {1.0 / 16, 1.0 / 4, 3.0 / 8, 1.0 / 4, 1.0 / 16};

static double lum(const eaw_auto_level *L, size_t i)
{
    return 0.2126 * L->c[0][i] + 0.7152 * L->c[1][i] + 0.0722 * L->c[2][i];
}

/* g3x3(Var)(p) over ok pixels, taps outside the image dropped. */
static double blurred_var(const eaw_auto_level *L, int x, int y)
{
    double s = 0, sw = 0;
    for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
            int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= L->w || qy >= L->h) continue;
            size_t q = (size_t)qy * L->w + qx;
            double k = (dx ? 0.25 : 0.5) * (dy ? 0.25 : 0.5) * L->ok[q];
            s += k * L->var[q];
            sw += k;
        }
    return sw > 0 ? s / sw : 0;
}

double eaw_auto_guide_exponent(const eaw_auto_level *L, size_t p, size_t q)
{
    double e = 0;
    if (L->n[0]) {
        double d2 = 0;
        for (int c = 0; c < 3; c++)
            d2 += pow((double)L->n[c][p] - L->n[c][q], 2);
        e += d2 / ((double)L->sn * L->sn);
    }
    if (L->p[0]) {
        double d2 = 0;
        for (int c = 0; c < 3; c++)
            d2 += pow((double)L->p[c][p] - L->p[c][q], 2);
        e +=
            d2 * sqrt((double)L->ipfoot[p] * L->ipfoot[q]) / ((double)L->kp * L->kp * (double)L->s);
    }
    return e;
}

void eaw_auto_level_reference(const eaw_auto_level *L, int threads)
{
    const int w = L->w, h = L->h;
    const long long s = L->s;
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            if (!(L->ok[p] > 0)) {
                for (int c = 0; c < 3; c++)
                    L->o[c][p] = L->c[c][p];
                L->ovar[p] = L->var[p];
                continue;
            }
            double dp = L->sl * sqrt(blurred_var(L, x, y)) + L->eps, lp = lum(L, p);
            double sw = 0, sc[3] = {0, 0, 0}, sv = 0;
            for (int j = 0; j < 5; j++) {
                long long qy = y + (j - 2) * s;
                if (qy < 0 || qy >= h) continue;
                for (int i = 0; i < 5; i++) {
                    long long qx = x + (i - 2) * s;
                    if (qx < 0 || qx >= w) continue;
                    if (L->inner && (i % 4 == 0 || j % 4 == 0)) continue; /* the outer ring */
                    size_t q = (size_t)(qy * w + qx);
                    if (!(L->ok[q] > 0)) continue;
                    double wt = kb3[i] * kb3[j];
                    if (q != p) {
                        double dq = L->sl * sqrt(blurred_var(L, (int)qx, (int)qy)) + L->eps;
                        double dl = lp - lum(L, q), e = dl * dl / (dp * dq);
                        wt *= exp(-(e + eaw_auto_guide_exponent(L, p, q)));
                    }
                    sw += wt;
                    for (int c = 0; c < 3; c++)
                        sc[c] += wt * L->c[c][q];
                    sv += wt * wt * L->var[q];
                }
            }
            for (int c = 0; c < 3; c++)
                L->o[c][p] = (float)(sc[c] / sw);
            L->ovar[p] = (float)(sv / (sw * sw));
        }
}
