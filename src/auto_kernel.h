/* auto_kernel.h: one level of the variance-guided à-trous filter (SVGF, Schied et al. 2017, eq.
 * 1-5) as a hand-vectorised row kernel, included once by each per-ISA source file. */
#ifndef EAW_AUTO_KERNEL_H
#define EAW_AUTO_KERNEL_H

#include <stddef.h>

#include "atrous_internal.h"
#include "auto.h"

/*
 * The weight of a pair (p, q) at step s (auto.c explains the choices):
 *   w(p, q) = h(q - p) ok(p) ok(q) exp(-(l(p) - l(q))^2 / (D(p) D(q))
 *                                    - |N(p) - N(q)|^2 / σ_n^2
 *                                    - |P(p) - P(q)|^2 / (k_p^2 s f(p) f(q)))
 *   D = σ_l sqrt(g3x3(Var l)) + ε,  f = the pixel's world footprint,  l = Rec. 709 luminance.
 * The luminance term is Gaussian in dl / D where SVGF's is exponential (|dl| / D; auto.c).
 * Both per-pixel scales enter as geometric means of p's and q's, so w(p, q) = w(q, p) and, as
 * in the literal fast path (atrous_kernel.h), each pair's weight is evaluated once. In base 2:
 *   w = 2^t,  t = log2 h - (dl α(p) α(q))^2 - kn |dN|^2 - kps β(p) β(q) |dP|^2
 *   α = (log2 e)^(1/4) / sqrt(D),  β = sqrt(log2 e) / (k_p f),  kn = log2 e / σ_n^2,
 *   kps = 1 / s.
 * Outputs: c' = Σ w c(q) / Σ w, Var' = Σ w^2 Var(q) / (Σ w)^2 (SVGF eq. 5); a pixel with
 * ok = 0 passes through (colour and variance) and is nobody's neighbour.
 * A level with inner set (auto mode's default, auto.h) takes the 9 taps of |dx|, |dy| <= 1 only
 * (h unchanged, renormalised by Σ w): the outer ring's 16 taps are not evaluated.
 */
typedef struct eaw_auto_level {
    int w, h;
    long long s;       /* step 2^i */
    const float *c[3]; /* demodulated colour of this level (finite) */
    const float *var;  /* its luminance variance (finite; 0 where ok is 0) */
    const float *ok;   /* 1 = filtered and a neighbour, 0 = neither */
    /* 16 g3x3(ok) where ok is 1, else 0: α's denominator (every level); g3x3's weights are
     * sixteenths, so a byte holds it exactly. */
    const unsigned char *den;
    const float *b;           /* β per pixel, read only with the position term */
    const float *n[3], *p[3]; /* guide planes (finite); NULL = term off */
    float kn, kps;
    int want_var;                     /* 0: ovar is not written (the last level) */
    int inner;                        /* 1: the 3x3 taps only (above) */
    const unsigned char *tile_active; /* per row, per EAW_AUTO_TILE pixels; NULL = all active */
    /* The quantities α and β are made of: sl and eps also for the row kernels' α, the rest for
     * the reference loop (auto_reference.c). */
    const float *ipfoot; /* 1 / f^2 */
    float sl, eps, sn, kp;
    float *o[3];
    float *ovar;
} eaw_auto_level;

/* A thread's rows of α for one level: α is computed row by row as the row kernel reaches it
 * (from var and ok, see the α pass below), kept in 5 slots keyed by image row (a row's taps
 * read rows y, y+s, y+2s; a refill at a block start two more). Instead of a pass and two planes
 * per level: the same values. */
typedef struct eaw_auto_arows {
    float *buf;       /* 5 rows of w floats, then 2 w + 2 of scratch; NULL when out of memory */
    long long row[5]; /* image row held by each slot, -1 = none */
} eaw_auto_arows;

static inline eaw_auto_arows eaw_auto_arows_new(long long w)
{
    eaw_auto_arows a = {malloc((size_t)(7 * w + 2) * sizeof(float)), {-1, -1, -1, -1, -1}};
    return a;
}

/* Filters row y of one level with this thread's ring of forward weights (eaw_ring of
 * atrous_internal.h, rows of one level in any order; fastest in the interleaved order) and
 * its α rows (a fresh set per level); returns how many EAW_AUTO_TILE segments of the row were
 * passed through untouched. */
typedef long long (*eaw_auto_row_fn)(const eaw_auto_level *L, int y, eaw_ring *ring,
                                     eaw_auto_arows *A);
long long eaw_auto_row_scalar(const eaw_auto_level *L, int y, eaw_ring *ring, eaw_auto_arows *A);
long long eaw_auto_row_avx2(const eaw_auto_level *L, int y, eaw_ring *ring, eaw_auto_arows *A);
long long eaw_auto_row_avx512(const eaw_auto_level *L, int y, eaw_ring *ring, eaw_auto_arows *A);

/* The same level by the formulas above in double, 9 or 25 taps per pixel with exp(), no symmetry or
 * vectors: the oracle the row kernels are tested against (EAW_ISA_REFERENCE in auto mode).
 * g3x3 is recomputed here from var and ok, α and β from ipfoot and the sigmas. */
void eaw_auto_level_reference(const eaw_auto_level *L, int threads);

/* The guide terms of the pair (p, q) at L's step in double, |N(p)-N(q)|^2/σ_n^2 +
 * |P(p)-P(q)|^2 / (k_p^2 s f(p) f(q)) (0 for a term that is off): the reference loop's and the
 * repair's (auto_filter.h) weight exp(-...) of it. */
double eaw_auto_guide_exponent(const eaw_auto_level *L, size_t p, size_t q);

/* α of a row, computed by the row kernels (kept as -α, see ak_alpha_row): α = 0 where ok is 0, else
 * from g3x3(var) / den with den = g3x3(ok) (g3x3: the binomial 3x3 blur (1/4, 1/2, 1/4)^2, taps
 * outside the image dropped, so var / den is the blur over ok pixels renormalised: var is 0 where
 * ok is 0). ok does not change between levels, so den is one byte plane that the clamp sweep
 * (auto_filter.h) computes once (eaw_auto_den_row) where each level's α rows blurred ok again. */

/* Row y of g3x3(src), unnormalised, into dst[0..w), through the caller's buffer v of w + 2
 * floats (auto_kernel.c; for passes that use the blur of a row at once). */
void eaw_auto_blur3_row(const float *src, int w, int h, int y, float *v, float *dst);

/* Row y of den (eaw_auto_level) from ok, through v (2 w + 2 floats). */
void eaw_auto_den_row(const float *ok, int w, int h, int y, float *v, unsigned char *den);

/* Row y of the variance AOV's extra smoothing before level 0 (auto_filter.h): g3x3(var) / den
 * where den is nonzero (the blur over ok pixels renormalised; var is 0 where ok is 0), else 0,
 * into dst[0..w), through v (2 w + 2 floats). */
void eaw_auto_var_smooth_row(const float *var, const unsigned char *den, int w, int h, int y,
                             float *v, float *dst);

#ifdef EAW_AUTO_KERNEL_IMPL
/*
 * The includer defines VW, vf and the V_* operations exactly as for atrous_kernel.h (lanes,
 * GCC vector type, loads, FMA, max, floor or frac, scale) and ROW_FN. With FMA the fused forms
 * round once; without, twice: the only arithmetic difference between the ISAs.
 */
#include <string.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#define ALWAYS_INLINE inline __attribute__((always_inline))
/* The loops over the three channels unrolled completely, as in atrous_kernel.h (EAW_UNROLL3): left
 * rolled, GCC 12 kept the centre's vectors and sums in memory (about 30 stack accesses per
 * 16-pixel block at AVX-512) and the level kernel took 7% longer (measured). */
#define AK_UNROLL3 _Pragma("GCC unroll 3")
/* GCC vectorises these plain loops when told to; clang vectorises them where it can by itself
 * and warns (-Wpass-failed) about the inlined copies it cannot. */
#if defined(__clang__)
#define AK_SIMD
#else
#define AK_SIMD _Pragma("omp simd")
#endif

/* Row y of the binomial 3x3 blur of src into dst, through the row buffer v (w + 2 floats):
 * down the column, then along the row; the taps outside the image are weighted 0. */
static ALWAYS_INLINE void ak_blur_row(const float *src, int w, int h, int y, float *v, float *dst)
{
    const float *r0 = src + (size_t)y * w;
    const float *rm = y > 0 ? r0 - w : r0, *rp = y + 1 < h ? r0 + w : r0;
    const float km = y > 0 ? 0.25f : 0.0f, kp = y + 1 < h ? 0.25f : 0.0f;
    v[0] = v[w + 1] = 0;
    AK_SIMD
    for (int x = 0; x < w; x++)
        v[x + 1] = km * rm[x] + 0.5f * r0[x] + kp * rp[x];
    AK_SIMD
    for (int x = 0; x < w; x++)
        dst[x] = 0.25f * v[x] + 0.5f * v[x + 1] + 0.25f * v[x + 2];
}

/* Row y of α into ar, through scratch (2 w + 2 floats): from den and g3x3(var) (above),
 * stored as -α where ok is 1 and +0 where it is 0, so that its sign bit is ok and a tap needs
 * no ok(q) load of its own (α(p) α(q) is the same product; zero-filled lanes outside the image
 * read as not ok, as ok's did). Sign and select on the bits: -fno-signed-zeros is on here. */
static void ak_alpha_row(const eaw_auto_level *L, long long y, float *scratch, float *ar)
{
    const float sqrt_log2e = 1.20112241f, sl = L->sl, eps = L->eps;
    const int w = L->w, h = L->h;
    float *v = scratch, *g = v + w + 2;
    const unsigned char *e = L->den + (size_t)y * w;
    ak_blur_row(L->var, w, h, (int)y, v, g);
    /* 16 den >= 4 at an ok pixel (its own tap), 0 elsewhere; e / 16 is exact. */
#pragma omp simd
    for (int x = 0; x < w; x++) {
        const int ei = e[x];
        const uint32_t m = 0u - (uint32_t)(ei != 0);
        float d = ei ? (float)ei * 0.0625f : 1.0f;
        float a = sqrtf(sqrt_log2e / (sl * sqrtf(g[x] / d) + eps));
        uint32_t u;
        memcpy(&u, &a, sizeof u);
        u = (u | 0x80000000u) & m;
        memcpy(&ar[x], &u, sizeof u);
    }
}

/* The α row of image row y from this thread's slots, computed when missing; the slot it takes
 * is never one of rows y0, y0 + s, y0 + 2s (those a row's taps read at once). */
static const float *ak_arow(const eaw_auto_level *L, eaw_auto_arows *A, long long y, long long y0)
{
    const long long s = L->s;
    const size_t w = (size_t)L->w;
    int vic = -1;
    for (int i = 0; i < 5; i++)
        if (A->row[i] == y) return A->buf + (size_t)i * w;
    for (int i = 0; i < 5 && vic < 0; i++)
        if (A->row[i] < 0) vic = i;
    for (int i = 0; i < 5 && vic < 0; i++) {
        long long r = A->row[i];
        if (r != y0 && r != y0 + s && r != y0 + 2 * s) vic = i;
    }
    float *ar = A->buf + (size_t)vic * w;
    ak_alpha_row(L, y, A->buf + 5 * w, ar);
    A->row[vic] = y;
    return ar;
}

/* B3 spline weights h(dx, dy) = k(dx) k(dy) (Dammertz et al. 2010): centre, and log2 h. */
#define AK_H00 0.140625f
#define AK_L3 (-1.4150374992788438) /* log2(3/8) */
static const float ak_log2h[5][5] = {{-8, -6, (float)(AK_L3 - 4), -6, -8},
                                     {-6, -4, (float)(AK_L3 - 2), -4, -6},
                                     {(float)(AK_L3 - 4), (float)(AK_L3 - 2),
                                      (float)(AK_L3 + AK_L3), (float)(AK_L3 - 2),
                                      (float)(AK_L3 - 4)},
                                     {-6, -4, (float)(AK_L3 - 2), -4, -6},
                                     {-8, -6, (float)(AK_L3 - 4), -6, -8}};

/* 2^f on f in [0, 1): the degree-5 fit of atrous_kernel.h (relative error 1.8e-7 in float). */
static ALWAYS_INLINE vf ak_exp2(vf t)
{
    t = V_MAX(t, V_SET1(-127.0f));
#ifdef V_FRAC
    vf f = V_FRAC(t), n = t;
#else
    vf n = V_FLOOR(t), f = t - n;
#endif
    vf p = V_FMA(V_SET1(0.00187757646f), f, V_SET1(0.00898934063f));
    p = V_FMA(p, f, V_SET1(0.0558263175f));
    p = V_FMA(p, f, V_SET1(0.240153611f));
    p = V_FMA(p, f, V_SET1(0.693153083f));
    p = V_FMA(p, f, V_SET1(0.99999994f));
    return V_SCALE(p, n);
}

/* Lanes x = qa..qa+VW-1 of row, 0 outside [0, w). */
static inline vf ak_load_part(const float *row, long long qa, long long w)
{
#ifdef V_LOAD_PART
    long long lo = qa < 0 ? -qa : 0, hi = w - qa;
    return V_LOAD_PART(row + qa, (int)(lo < VW ? lo : VW), (int)(hi < 0 ? 0 : hi < VW ? hi : VW));
#else
    float t[VW];
    for (int l = 0; l < VW; l++)
        t[l] = qa + l >= 0 && qa + l < w ? row[qa + l] : 0.0f;
    vf v;
    memcpy(&v, t, sizeof v);
    return v;
#endif
}

/* ok(q) from the sign bit of the stored α(q): exactly 1.0f or 0.0f, as the ok plane holds. */
typedef int ak_vi __attribute__((vector_size(sizeof(vf))));
static ALWAYS_INLINE vf ak_okbit(vf aq)
{
    return (vf)(((ak_vi)aq >> 31) & 0x3f800000);
}

static ALWAYS_INLINE vf ak_dist3(const vf g[3], const vf q[3])
{
    vf da = g[0] - q[0], db = g[1] - q[1], dc = g[2] - q[2];
    return V_FMA(dc, dc, V_FMA(db, db, da * da));
}

static ALWAYS_INLINE vf ak_lum(const vf c[3])
{
    return V_FMA(V_SET1(0.0722f), c[2], V_FMA(V_SET1(0.7152f), c[1], V_SET1(0.2126f) * c[0]));
}

/* The 12 forward offsets (dy > 0, or dy = 0 and dx > 0), as in atrous_kernel.h. */
static const int AK_FDX[12] = {1, 2, -2, -1, 0, 1, 2, -2, -1, 0, 1, 2};
static const int AK_FDY[12] = {0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2};

/* Forward tap k lies on the outer ring (|dx| = 2 or dy = 2): skipped by an inner level. */
static ALWAYS_INLINE int ak_outer(int k)
{
    return AK_FDY[k] == 2 || AK_FDX[k] == 2 || AK_FDX[k] == -2;
}

typedef struct akrow {
    const eaw_auto_level *L;
    long long s, w, y, yo;
    long long fro[3], bro[3]; /* offsets of rows y, y+s, y+2s and y, y-s, y-2s */
    int fok[3], bok[3];
    float *fw;          /* weight slot of row y */
    const float *bw[3]; /* weight slots of rows y, y-s, y-2s */
    const float *ar[3]; /* α of rows y, y+s, y+2s (NULL below the image) */
    long long stride;
} akrow;

/* The centre's state across its 8 (or 24) taps: only what the taps read, and the sums. Its colour,
 * variance and ok are read again by ak_finish (ok from α's sign bit) rather than kept: with
 * them live across the taps the registers ran out and the taps spilled (measured). */
typedef struct akctr {
    vf n[3], p[3], l, a, bk;
    vf sw, s[3], sv;
} akctr;

#define AK_LD(plane, ro, x, part)                                                                  \
    ((part) ? ak_load_part((plane) + (ro), (x), R->w) : V_LOAD((plane) + (ro) + (x)))

static ALWAYS_INLINE void ak_centre(const akrow *R, akctr *C, long long x0, int part, int hn,
                                    int hp)
{
    const eaw_auto_level *L = R->L;
    const long long o = R->yo;
    vf c[3];
    AK_UNROLL3
    for (int ch = 0; ch < 3; ch++) {
        c[ch] = AK_LD(L->c[ch], o, x0, part);
        C->n[ch] = C->p[ch] = V_SET1(0.0f);
        if (hn) C->n[ch] = AK_LD(L->n[ch], o, x0, part);
        if (hp) C->p[ch] = AK_LD(L->p[ch], o, x0, part);
    }
    C->a = AK_LD(R->ar[0], 0, x0, part);
    C->bk = V_SET1(0.0f);
    if (hp) C->bk = V_SET1(L->kps) * AK_LD(L->b, o, x0, part);
    C->l = ak_lum(c);
    C->sw = V_SET1(AK_H00) * ak_okbit(C->a);
    AK_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        C->s[ch] = C->sw * c[ch];
    C->sv = C->sw * C->sw * AK_LD(L->var, o, x0, part);
}

static ALWAYS_INLINE void ak_acc(akctr *C, vf wt, const vf q[3], const float *qvp, long long ro,
                                 long long qa, int part, long long w, int wv)
{
    C->sw = C->sw + wt;
    C->s[0] = V_FMA(wt, q[0], C->s[0]);
    C->s[1] = V_FMA(wt, q[1], C->s[1]);
    C->s[2] = V_FMA(wt, q[2], C->s[2]);
    if (wv) {
        vf qv = part ? ak_load_part(qvp + ro, qa, w) : V_LOAD(qvp + ro + qa);
        C->sv = V_FMA(wt * wt, qv, C->sv);
    }
}

/* Forward tap k: computes and stores W_k(p) = w(p, p + o_k); accumulates it when acc.
 * CK: the tap or the lanes may leave the image (zero-filled loads: ok = 0 there). */
static ALWAYS_INLINE void ak_fwd(const akrow *R, akctr *C, long long x0, int k, const int CK,
                                 int part0, int hn, int hp, int acc, int wv)
{
    const eaw_auto_level *L = R->L;
    const int dy = AK_FDY[k];
    if (!R->fok[dy]) return;
    const long long qa = x0 + AK_FDX[k] * R->s, ro = R->fro[dy];
    int part = 0;
    if (CK) {
        if (qa + VW <= 0 || qa >= R->w) {
            /* Every q outside: the weights are 0 (read back by centres outside only). */
            V_STORE(R->fw + k * R->stride + x0, V_SET1(0.0f));
            return;
        }
        part = part0 || qa < 0 || qa + VW > R->w;
    }
    vf qc[3], qn[3], qp[3];
    AK_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        qc[ch] = AK_LD(L->c[ch], ro, qa, part);
    vf t = V_SET1(ak_log2h[dy + 2][AK_FDX[k] + 2]);
    const vf aq = AK_LD(R->ar[dy], 0, qa, part);
    const vf u = (C->a * aq) * (C->l - ak_lum(qc));
    t = V_FNMA(u, u, t);
    if (hn) {
        AK_UNROLL3
        for (int ch = 0; ch < 3; ch++)
            qn[ch] = AK_LD(L->n[ch], ro, qa, part);
        t = V_FNMA(V_SET1(L->kn), ak_dist3(C->n, qn), t);
    }
    if (hp) {
        AK_UNROLL3
        for (int ch = 0; ch < 3; ch++)
            qp[ch] = AK_LD(L->p[ch], ro, qa, part);
        t = V_FNMA(C->bk * AK_LD(L->b, ro, qa, part), ak_dist3(C->p, qp), t);
    }
    /* ok(p) ok(q): both sign bits of the stored α set. Selecting the bits of 2^t is the
     * product by 1 or 0 that it replaces, exactly (2^t >= 0), in fewer operations. */
    const ak_vi both = ((ak_vi)C->a & (ak_vi)aq) >> 31;
    const vf wt = (vf)((ak_vi)ak_exp2(t) & both);
    V_STORE(R->fw + k * R->stride + x0, wt);
    if (acc) ak_acc(C, wt, qc, L->var, ro, qa, part, R->w, wv);
}

/* Backward tap k: w(p, p - o_k) = W_k(p - o_k), read from the ring. */
static ALWAYS_INLINE void ak_bwd(const akrow *R, akctr *C, long long x0, int k, const int CK,
                                 int wv)
{
    const eaw_auto_level *L = R->L;
    const int dy = AK_FDY[k];
    if (!R->bok[dy]) return;
    const long long qa = x0 - AK_FDX[k] * R->s, ro = R->bro[dy];
    int part = 0;
    if (CK) {
        if (qa + VW <= 0 || qa >= R->w) return;
        part = qa < 0 || qa + VW > R->w;
    }
    /* The ring's zero pads make W_k = 0 for qa outside the row. */
    vf wt = V_LOAD(R->bw[dy] + k * R->stride + qa), qc[3];
    AK_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        qc[ch] = AK_LD(L->c[ch], ro, qa, part);
    ak_acc(C, wt, qc, L->var, ro, qa, part, R->w, wv);
}

static ALWAYS_INLINE void ak_store(float *dst, vf v, long long nl)
{
    if (nl < VW) {
        float t[VW];
        memcpy(t, &v, sizeof t);
        memcpy(dst, t, (size_t)nl * sizeof(float));
    } else {
        V_STORE(dst, v);
    }
}

/* Writes the lanes: ok = 1 gives the normalised sums (Σ w >= h00 > 0), ok = 0 gives the input
 * back exactly (every sum is 0 there). */
static ALWAYS_INLINE void ak_finish(const akrow *R, akctr *C, long long x0, long long nl, int part,
                                    int wv)
{
    const eaw_auto_level *L = R->L;
    const long long o = R->yo;
    const vf off = V_SET1(1.0f) - ak_okbit(C->a);
    const vf inv = V_SET1(1.0f) / (C->sw + off);
    AK_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        ak_store(L->o[ch] + o + x0, V_FMA(off, AK_LD(L->c[ch], o, x0, part), C->s[ch] * inv), nl);
    if (wv)
        ak_store(L->ovar + o + x0, V_FMA(off, AK_LD(L->var, o, x0, part), C->sv * (inv * inv)), nl);
}

static ALWAYS_INLINE void ak_inside(const akrow *R, long long x0, const int HN, const int HP,
                                    const int WV, const int IN)
{
    akctr C;
    ak_centre(R, &C, x0, 0, HN, HP);
#pragma GCC unroll 12
    for (int k = 0; k < 12; k++)
        if (!(IN && ak_outer(k))) ak_fwd(R, &C, x0, k, 0, 0, HN, HP, 1, WV);
#pragma GCC unroll 12
    for (int k = 0; k < 12; k++)
        if (!(IN && ak_outer(k))) ak_bwd(R, &C, x0, k, 0, WV);
    ak_finish(R, &C, x0, VW, 0, WV);
}

/* Lanes where taps may leave the image; acc = 0: only the forward weights (ring refill). */
__attribute__((noinline)) static void ak_border(const akrow *R, long long x0, int acc)
{
    const eaw_auto_level *L = R->L;
    const int hn = L->n[0] != NULL, hp = L->p[0] != NULL, wv = L->want_var, in = L->inner;
    const int part0 = x0 + VW > R->w;
    akctr C;
    ak_centre(R, &C, x0, part0, hn, hp);
    for (int k = 0; k < 12; k++)
        if (!(in && ak_outer(k))) ak_fwd(R, &C, x0, k, 1, part0, hn, hp, acc, wv);
    if (!acc) return;
    for (int k = 0; k < 12; k++)
        if (!(in && ak_outer(k))) ak_bwd(R, &C, x0, k, 1, wv);
    ak_finish(R, &C, x0, part0 ? R->w - x0 : VW, part0, wv);
}

static void ak_rowinit(akrow *R, const eaw_auto_level *L, eaw_ring *G, eaw_auto_arows *A,
                       long long y, int slot, const int slots[3])
{
    R->L = L;
    R->s = L->s;
    R->w = L->w;
    R->y = y;
    R->yo = y * L->w;
    R->stride = G->stride;
    for (int d = 0; d < 3; d++) {
        long long fy = y + d * L->s, by = y - d * L->s;
        R->fok[d] = fy < L->h;
        R->bok[d] = by >= 0;
        R->fro[d] = R->fok[d] ? fy * L->w : 0;
        R->bro[d] = R->bok[d] ? by * L->w : 0;
        R->bw[d] = slots[d] >= 0 ? G->w + (size_t)slots[d] * G->slot + G->pad : NULL;
        /* An inner level's taps reach rows y +- s only. */
        R->ar[d] = R->fok[d] && !(L->inner && d == 2) ? ak_arow(L, A, fy, y) : NULL;
    }
    R->fw = G->w + (size_t)slot * G->slot + G->pad;
}

static void ak_refill(const eaw_auto_level *L, eaw_ring *G, eaw_auto_arows *A, long long y,
                      int slot)
{
    const int none[3] = {-1, -1, -1};
    akrow R;
    ak_rowinit(&R, L, G, A, y, slot, none);
    for (long long x0 = 0; x0 < L->w; x0 += VW)
        ak_border(&R, x0, 0);
    G->row[slot] = y;
}

/* A block of lanes in a skipped segment: nothing there is ok, so its forward weights are 0
 * and its outputs are its inputs. */
static void ak_skip(const akrow *R, long long x0)
{
    const eaw_auto_level *L = R->L;
    for (int k = 0; k < 12; k++)
        V_STORE(R->fw + k * R->stride + x0, V_SET1(0.0f));
    long long nl = x0 + VW > R->w ? R->w - x0 : VW;
    size_t bytes = (size_t)nl * sizeof(float);
    AK_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        memcpy(L->o[ch] + R->yo + x0, L->c[ch] + R->yo + x0, bytes);
    if (L->want_var) memcpy(L->ovar + R->yo + x0, L->var + R->yo + x0, bytes);
}

static ALWAYS_INLINE long long ak_row_body(const akrow *R, const int HN, const int HP, const int WV,
                                           const int IN)
{
    enum { T = EAW_AUTO_TILE };
    const long long w = R->w, s = R->s;
    const long long xlo = (IN ? 1 : 2) * s, xhi = w - (IN ? 1 : 2) * s;
    const unsigned char *act =
        R->L->tile_active ? R->L->tile_active + R->y * ((w + T - 1) / T) : NULL;
    long long skipped = 0;
    for (long long x0 = 0; x0 < w; x0 += VW) {
        if (act && !act[x0 / T]) {
            skipped += x0 % T == 0;
            ak_skip(R, x0);
        } else if (x0 >= xlo && x0 + VW <= xhi) {
            ak_inside(R, x0, HN, HP, WV, IN);
        } else {
            ak_border(R, x0, 1);
        }
    }
    return skipped;
}

/* One instantiation per combination of guide terms, so the inner loop carries no flags. */
long long ROW_FN(const eaw_auto_level *L, int y, eaw_ring *G, eaw_auto_arows *A)
{
    const long long s = L->s;
    int slots[3], need[3];
    eaw_ring_claim(G, y, s, slots, need);
    for (int d = 1; d < (L->inner ? 2 : 3); d++)
        if (need[d]) ak_refill(L, G, A, y - d * s, slots[d]);
    const int slot = slots[0];
    akrow R;
    ak_rowinit(&R, L, G, A, y, slot, slots);
    G->row[slot] = y;
    const int HN = L->n[0] != NULL, HP = L->p[0] != NULL, WV = L->want_var != 0;
    const int IN = L->inner != 0;
    switch (HN | HP << 1 | WV << 2 | IN << 3) {
#define AK_CASE(k)                                                                                 \
    case k:                                                                                        \
        return ak_row_body(&R, k & 1, (k >> 1) & 1, (k >> 2) & 1, (k >> 3) & 1);
        AK_CASE(0)
        AK_CASE(1)
        AK_CASE(2)
        AK_CASE(3)
        AK_CASE(4)
        AK_CASE(5)
        AK_CASE(6)
        AK_CASE(7)
        AK_CASE(8)
        AK_CASE(9)
        AK_CASE(10)
        AK_CASE(11)
        AK_CASE(12)
        AK_CASE(13)
        AK_CASE(14)
    default:
        return ak_row_body(&R, 1, 1, 1, 1);
#undef AK_CASE
    }
}

#endif /* EAW_AUTO_KERNEL_IMPL */

#endif
