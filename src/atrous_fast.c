/* atrous_fast.c: the fast filter's level loop (buffers, row order, threads, non-finite repair)
 * and its portable row kernel. */
/*
 * The algorithm (same result semantics as the reference loop in atrous.c):
 * - planar rows; per tap one exponential: w = h w_c w_n w_p = 2^t with
 *   t = log2 h - log2(e) (|dc|^2/σ_c^2 + |dn|^2/(s^2 σ_n^2) + |dp|^2/σ_p^2), evaluated by
 *   vexp2 in atrous_kernel.h (2^floor(t) times a degree-5 polynomial for 2^(t - floor(t));
 *   relative error <= 2.4e-7 against 2^t for t in [-125.5, 0], i.e. exp over [-87, 0],
 *   tested in tests/unit/test_atrous_fast.c);
 * - w(p, q) = w(q, p): each pair's weight is evaluated once and used for both pixels (a
 *   ring of weight rows per thread, see atrous_kernel.h), so 12 exponentials per pixel;
 * - the centre pixel's 9 values stay in registers over the taps; interior vectors run
 *   without bounds checks, the border band and the row end with per-tap checks;
 * - rows are visited in the order r, r+s, r+2s, ... for r = 0..s-1, so the five source rows
 *   a row needs were mostly just used by the previous row of the same order (at s = 16 a
 *   plain top-down order streams every source row from memory five times);
 * - OpenMP splits that order into contiguous blocks; each output depends only on the level
 *   before and a fixed tap order, so any thread count gives identical bits;
 * - the kernel runs with FTZ/DAZ set (weights below 2^-126 become 0; a denormal product
 *   would otherwise cost a microcode assist per operation), restored afterwards.
 * - log colour distance: w_c reads a per-level guide g = T(c_i) (log_guide below, vtlog of
 *   atrous_kernel.h: the same bits on every ISA); in linear mode g is c and nothing extra runs.
 * ISAs: this file's kernel uses 4-lane GCC vectors without FMA (plain C, any target);
 * atrous_avx2.c and atrous_avx512.c compile the same kernel with FMA. AVX2 and AVX-512 give
 * identical bits; scalar differs from them by FMA rounding only (bound in the tests).
 */
#include "atrous_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vec_scalar.h"
#define ROW_FN eaw_row_scalar
#define EXP2_FN eaw_exp2_scalar
#define TLOG_FN eaw_tlog_scalar
#include "atrous_kernel.h"

static const float kb3f[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};

static int finite3(const float *const *pl, size_t i)
{
    return isfinite(pl[0][i]) && isfinite(pl[1][i]) && isfinite(pl[2][i]);
}

static float clampk(double k)
{
    return k > 3.0e38 ? 3.0e38f : (float)k;
}

/* g = T(c) per channel (the colour distance's guide for one level), in row-sized blocks so
 * that any thread count computes the same elements the same way. */
static void log_guide(eaw_tlog_fn tlog, const float *const c[3], float *const g[3], size_t n,
                      int threads)
{
    const size_t blk = 4096, nb = (n + blk - 1) / blk;
    for (int ch = 0; ch < 3; ch++) {
        const float *src = c[ch];
        float *dst = g[ch];
#pragma omp parallel for num_threads(threads) schedule(static)
        for (size_t b = 0; b < nb; b++)
            tlog(src + b * blk, dst + b * blk, b + 1 < nb ? blk : n - b * blk);
    }
}

/* Per pixel: bit 0 = colour not finite at this level, bit 1 = an active guide not finite. */
enum { BAD_COLOR = 1, BAD_GUIDE = 2 };

/* The centres the kernel cannot do (DESIGN non-finite rules, see atrous.c): repair a
 * non-finite colour from finite neighbours with h only, keep a centre with a bad guide.
 * Returns nonzero when some output stays non-finite. */
static int fixup(const eaw_level *L, const unsigned char *flags, const float *const src[3],
                 int threads)
{
    const int w = L->w, h = L->h;
    const long long s = L->s;
    int bad = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(| : bad)
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            if (!flags[p]) continue;
            float out[3] = {src[0][p], src[1][p], src[2][p]};
            if (flags[p] & BAD_COLOR) {
                float sum[3] = {0, 0, 0}, sw = 0;
                for (int j = 0; j < 5; j++) {
                    long long qy = y + (j - 2) * s;
                    if (qy < 0 || qy >= h) continue;
                    for (int i = 0; i < 5; i++) {
                        long long qx = x + (i - 2) * s;
                        size_t q = (size_t)(qy * w + qx);
                        if (qx < 0 || qx >= w || q == p || L->ok[q] == 0) continue;
                        float hw = kb3f[i] * kb3f[j];
                        sw += hw;
                        for (int c = 0; c < 3; c++)
                            sum[c] += hw * L->c[c][q];
                    }
                }
                if (sw > 0)
                    for (int c = 0; c < 3; c++)
                        out[c] = sum[c] / sw;
            }
            for (int c = 0; c < 3; c++) {
                L->o[c][p] = out[c];
                bad |= !isfinite(out[c]);
            }
        }
    }
    return bad;
}

/* Marks non-finite colour (bit 0, recomputed) and fills the clean copy and ok plane. */
static void mark_color(const float *const src[3], float *clean[3], float *ok, unsigned char *flags,
                       size_t n, int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
    for (size_t i = 0; i < n; i++) {
        int fin = isfinite(src[0][i]) && isfinite(src[1][i]) && isfinite(src[2][i]);
        for (int c = 0; c < 3; c++)
            clean[c][i] = fin ? src[c][i] : 0.0f;
        ok[i] = fin ? 1.0f : 0.0f;
        flags[i] = (unsigned char)((flags[i] & BAD_GUIDE) | (fin ? 0 : BAD_COLOR));
    }
}

/* Runs every row of a level; returns -1 when out of memory, else whether an output is not
 * finite. */
static int run_rows(const eaw_level *L, eaw_row_fn row, const int *order, int threads)
{
    int bad = 0, nomem = 0;
#pragma omp parallel num_threads(threads) reduction(| : bad, nomem)
    {
        eaw_ring ring = eaw_ring_new(L->w);
        nomem = ring.w == NULL;
        unsigned csr = eaw_fp_enter();
#pragma omp for schedule(static)
        for (int k = 0; k < L->h; k++)
            if (ring.w) bad |= row(L, order[k], &ring);
        eaw_fp_leave(csr);
        free(ring.w);
    }
    return nomem ? -1 : bad;
}

/* Counts the non-finite colour samples (per row, summed in order) and marks the pixels whose
 * active guides are not finite; returns -1 when out of memory, else whether any guide is bad.
 * *flags is allocated when something non-finite is found. */
static int scan_input(const eaw_job *job, long long *nf, unsigned char **flags)
{
    const int w = job->width, h = job->height, T = job->threads;
    const size_t n = (size_t)w * h;
    long long *rownf = malloc((size_t)h * sizeof(long long));
    if (!rownf) return -1;
    int guide_bad = 0;
#pragma omp parallel for num_threads(T) schedule(static) reduction(| : guide_bad)
    for (int y = 0; y < h; y++) {
        long long k = 0;
        for (size_t i = (size_t)y * w; i < (size_t)(y + 1) * w; i++) {
            k += !isfinite(job->color[0][i]) + !isfinite(job->color[1][i]) +
                 !isfinite(job->color[2][i]);
            if ((job->normal && !finite3(job->normal, i)) ||
                (job->position && !finite3(job->position, i)))
                guide_bad = 1;
        }
        rownf[y] = k;
    }
    *nf = 0;
    for (int y = 0; y < h; y++)
        *nf += rownf[y];
    free(rownf);
    if (!guide_bad && !*nf) return 0;
    *flags = calloc(n, 1);
    if (!*flags) return -1;
    if (guide_bad) {
#pragma omp parallel for num_threads(T) schedule(static)
        for (size_t i = 0; i < n; i++)
            if ((job->normal && !finite3(job->normal, i)) ||
                (job->position && !finite3(job->position, i)))
                (*flags)[i] = BAD_GUIDE;
    }
    return guide_bad;
}

eaw_result eaw_atrous_fast_run(eaw_job *job, eaw_row_fn row, eaw_tlog_fn tlog)
{
    const int w = job->width, h = job->height, T = job->threads;
    const size_t n = (size_t)w * h;
    float *tmp = eaw_ws_get(job->ws, EAW_WS_LIT_TMP, 3 * n * sizeof(float));
    int *order = malloc((size_t)h * sizeof(int));
    unsigned char *flags = NULL;
    float *clean = NULL; /* 3 clean colour planes + the ok plane, when colour has non-finite */
    float *guide = job->color_log ? eaw_ws_get(job->ws, EAW_WS_LIT_GUIDE, 3 * n * sizeof(float))
                                  : NULL; /* T(c_i) */
    eaw_result r = EAW_OK;
    if (!tmp || !order || (job->color_log && !guide)) {
        r = EAW_ERR_NOMEM;
        goto done;
    }

    /* Non-finite input is rare, so it is not looked for up front: level 0 runs the clean
     * kernel and also flags non-finite centres (every pixel is one); only then is the input
     * scanned, counted, and level 0 redone with the non-finite rules. A 1x1 image has no
     * kernel run at level 0 and is scanned at once. */
    int scanned = 0, color_bad = 0;
    long long nf = 0;
    if (w == 1 && h == 1) {
        if (scan_input(job, &nf, &flags) < 0) {
            r = EAW_ERR_NOMEM;
            goto done;
        }
        scanned = 1;
        color_bad = nf > 0;
    }

    const float *src[3] = {job->color[0], job->color[1], job->color[2]};
    const double log2e = 1.4426950408889634;
    for (int i = 0; i < job->levels; i++) {
        const long long s = 1LL << i;
        float *dst[3];
        for (int c = 0; c < 3; c++)
            dst[c] = (job->levels - 1 - i) % 2 == 0 ? job->out[c] : tmp + c * n;
        if (s >= w && s >= h) {
            /* Every tap but the centre is outside: the level is the identity. */
            for (int c = 0; c < 3; c++)
                memcpy(dst[c], src[c], n * sizeof(float));
        } else {
            eaw_level L;
            memset(&L, 0, sizeof L);
            L.w = w;
            L.h = h;
            L.s = s;
            L.scan = !scanned;
            L.kc = job->use_color ? clampk(log2e / (job->sigma_c * job->sigma_c)) : 0.0f;
            L.kn = job->normal ? clampk(log2e / ((double)s * s * job->sigma_n * job->sigma_n)) : 0;
            L.kp = job->position ? clampk(log2e / (job->sigma_p * job->sigma_p)) : 0.0f;
            for (int c = 0; c < 3; c++) {
                L.c[c] = src[c];
                L.n[c] = job->normal ? job->normal[c] : NULL;
                L.p[c] = job->position ? job->position[c] : NULL;
                L.o[c] = dst[c];
            }
            if (color_bad && !flags) flags = calloc(n, 1);
            if (color_bad && !clean) clean = malloc(4 * n * sizeof(float));
            if (color_bad && (!flags || !clean)) {
                r = EAW_ERR_NOMEM;
                goto done;
            }
            if (color_bad) {
                float *cl[3] = {clean, clean + n, clean + 2 * n};
                mark_color(src, cl, clean + 3 * n, flags, n, T);
                for (int c = 0; c < 3; c++)
                    L.c[c] = cl[c];
                L.ok = clean + 3 * n;
            } else if (flags) {
#pragma omp parallel for num_threads(T) schedule(static)
                for (size_t k = 0; k < n; k++)
                    flags[k] &= BAD_GUIDE;
            }
            for (int c = 0; c < 3; c++)
                L.g[c] = L.c[c];
            if (guide) {
                float *g[3] = {guide, guide + n, guide + 2 * n};
                log_guide(tlog, L.c, g, n, T);
                for (int c = 0; c < 3; c++)
                    L.g[c] = g[c];
            }
            /* Rows in the order r, r+s, r+2s, ...: see the top of this file. */
            int k = 0;
            for (long long r0 = 0; r0 < s && r0 < h; r0++)
                for (long long y = r0; y < h; y += s)
                    order[k++] = (int)y;
            int out_bad = run_rows(&L, row, order, T);
            if (out_bad < 0) {
                r = EAW_ERR_NOMEM;
                goto done;
            }
            if (!scanned) {
                scanned = 1;
                if (out_bad) {
                    int g = scan_input(job, &nf, &flags);
                    if (g < 0) {
                        r = EAW_ERR_NOMEM;
                        goto done;
                    }
                    if (g || nf) {
                        color_bad = nf > 0;
                        i--; /* redo level 0 with the non-finite rules */
                        continue;
                    }
                }
            }
            if (flags) out_bad |= fixup(&L, flags, src, T);
            color_bad = out_bad;
        }
        for (int c = 0; c < 3; c++)
            src[c] = dst[c];
    }
    job->nonfinite_in = nf;
done:
    free(flags);
    free(clean);
    eaw_ws_put(job->ws, guide);
    eaw_ws_put(job->ws, tmp);
    free(order);
    return r;
}
