/* atrous_kernel.h: the fast à-trous row kernel, included once by each per-ISA source file. */
/*
 * The includer defines, before including this file:
 *   VW                 lanes per vector
 *   vf                 a GCC vector type of VW floats (operators + - * / work lane-wise)
 *   V_LOAD(p)          unaligned load of VW floats     V_STORE(p, v)  unaligned store
 *   V_SET1(x)          broadcast
 *   V_FMA(a, b, c)     a*b + c        V_FNMA(a, b, c)   c - a*b
 *   V_MAX(a, c)        a > c ? a : c lane-wise (c where a is NaN)
 *   V_ROUND(t)         round to nearest, ties to even
 *   V_SCALE(p, n)      p * 2^n for integral n in [-127, 0]
 *   ROW_FN             the name of the eaw_row_fn to define
 *   EXP2_FN            the name of the eaw_exp2_* test entry to define
 * With FMA the fused forms round once; without, twice: the only arithmetic difference
 * between the ISAs (see atrous_fast.c).
 */
#include "atrous_internal.h"

#include <string.h>

#define ALWAYS_INLINE inline __attribute__((always_inline))

/* B3 spline weights h(dx, dy) = k(dx) k(dy) (Dammertz et al. 2010): centre, and log2 h. */
#define EAW_H00 0.140625f
#define EAW_L3 (-1.4150374992788438) /* log2(3/8) */
static const float eaw_log2h[5][5] = {{-8, -6, (float)(EAW_L3 - 4), -6, -8},
                                      {-6, -4, (float)(EAW_L3 - 2), -4, -6},
                                      {(float)(EAW_L3 - 4), (float)(EAW_L3 - 2),
                                       (float)(EAW_L3 + EAW_L3), (float)(EAW_L3 - 2),
                                       (float)(EAW_L3 - 4)},
                                      {-6, -4, (float)(EAW_L3 - 2), -4, -6},
                                      {-8, -6, (float)(EAW_L3 - 4), -6, -8}};

/* Whether this CPU can run isa (cpu.c); EAW_ISA_AUTO and REFERENCE/SCALAR always can. */
int eaw_isa_supported(eaw_isa isa);

/* 2^f on f in [-1/2, 1/2]: degree-5 polynomial fitted for relative error (Remez-like
 * iteration); 2.4e-7 relative error evaluated in float, 7.5e-8 exact. */
#define EXP2_C0 1.00000012f
#define EXP2_C1 0.693146944f
#define EXP2_C2 0.240221202f
#define EXP2_C3 0.0555071346f
#define EXP2_C4 0.00967554096f
#define EXP2_C5 0.00132764643f

/* 2^t for t <= 0; t < -127, -inf and NaN give 0 (under FTZ, see atrous_fast.c). */
static ALWAYS_INLINE vf vexp2(vf t)
{
    t = V_MAX(t, V_SET1(-127.0f));
    vf n = V_ROUND(t);
    vf f = t - n;
    vf p = V_FMA(V_SET1(EXP2_C5), f, V_SET1(EXP2_C4));
    p = V_FMA(p, f, V_SET1(EXP2_C3));
    p = V_FMA(p, f, V_SET1(EXP2_C2));
    p = V_FMA(p, f, V_SET1(EXP2_C1));
    p = V_FMA(p, f, V_SET1(EXP2_C0));
    return V_SCALE(p, n);
}

/* Lanes x = qa..qa+VW-1 of row, 0 outside [0, w). */
static inline vf load_part(const float *row, long long qa, int w)
{
    float t[VW];
    for (int l = 0; l < VW; l++)
        t[l] = qa + l >= 0 && qa + l < w ? row[qa + l] : 0.0f;
    vf v;
    memcpy(&v, t, sizeof v);
    return v;
}

/* One tap's squared guide distance |g(p) - g(q)|^2, and q's values through *q. */
static ALWAYS_INLINE vf dist3(const vf g[3], const vf q[3])
{
    vf da = g[0] - q[0], db = g[1] - q[1], dc = g[2] - q[2];
    return V_FMA(dc, dc, V_FMA(db, db, da * da));
}

/* The weight of one tap from its colour and guide distances (the single exponential). */
static ALWAYS_INLINE vf tap_weight(vf t, vf dc, vf dn, vf dp, vf kc, vf kn, vf kp, int uc, int hn,
                                   int hp)
{
    if (uc) t = V_FNMA(kc, dc, t);
    if (hn) t = V_FNMA(kn, dn, t);
    if (hp) t = V_FNMA(kp, dp, t);
    return vexp2(t);
}

typedef struct centre {
    vf c[3], n[3], p[3];
    vf sw, s[3];
} centre;

static ALWAYS_INLINE void centre_start(centre *C)
{
    const vf h00 = V_SET1(EAW_H00);
    C->sw = h00;
    for (int ch = 0; ch < 3; ch++)
        C->s[ch] = h00 * C->c[ch];
}

static ALWAYS_INLINE void accumulate(centre *C, vf wt, const vf q[3])
{
    C->sw = C->sw + wt;
    C->s[0] = V_FMA(wt, q[0], C->s[0]);
    C->s[1] = V_FMA(wt, q[1], C->s[1]);
    C->s[2] = V_FMA(wt, q[2], C->s[2]);
}

/* Writes lanes (all, or the first nl) and returns a vector that is NaN where an output is
 * not finite (x - x is NaN exactly then). */
static ALWAYS_INLINE vf finish(const eaw_level *L, centre *C, long long at, int nl)
{
    vf o[3] = {C->s[0] / C->sw, C->s[1] / C->sw, C->s[2] / C->sw};
    for (int ch = 0; ch < 3; ch++) {
        if (nl < VW) {
            float t[VW];
            memcpy(t, &o[ch], sizeof t);
            memcpy(L->o[ch] + at, t, (size_t)nl * sizeof(float));
        } else {
            V_STORE(L->o[ch] + at, o[ch]);
        }
    }
    return (o[0] - o[0]) + (o[1] - o[1]) + (o[2] - o[2]);
}

/* Interior lanes x0..x0+VW-1 of a row: every tap inside, no checks, fully unrolled.
 * UC/HN/HP: colour, normal, position terms on. */
static ALWAYS_INLINE vf pixels_inside(const eaw_level *L, const long long *rowoff, const int *rowok,
                                      long long yo, long long x0, const int UC, const int HN,
                                      const int HP)
{
    const long long s = L->s;
    centre C;
    for (int ch = 0; ch < 3; ch++) {
        C.c[ch] = V_LOAD(L->c[ch] + yo + x0);
        C.n[ch] = HN ? V_LOAD(L->n[ch] + yo + x0) : V_SET1(0.0f);
        C.p[ch] = HP ? V_LOAD(L->p[ch] + yo + x0) : V_SET1(0.0f);
    }
    centre_start(&C);
    const vf kc = V_SET1(L->kc), kn = V_SET1(L->kn), kp = V_SET1(L->kp);
#pragma GCC unroll 5
    for (int j = 0; j < 5; j++) {
        if (!rowok[j]) continue;
#pragma GCC unroll 5
        for (int i = 0; i < 5; i++) {
            if (i == 2 && j == 2) continue;
            const long long q = rowoff[j] + x0 + (i - 2) * s;
            vf qc[3], qn[3], qp[3], dn = V_SET1(0.0f), dp = V_SET1(0.0f);
            for (int ch = 0; ch < 3; ch++)
                qc[ch] = V_LOAD(L->c[ch] + q);
            if (HN) {
                for (int ch = 0; ch < 3; ch++)
                    qn[ch] = V_LOAD(L->n[ch] + q);
                dn = dist3(C.n, qn);
            }
            if (HP) {
                for (int ch = 0; ch < 3; ch++)
                    qp[ch] = V_LOAD(L->p[ch] + q);
                dp = dist3(C.p, qp);
            }
            vf wt =
                tap_weight(V_SET1(eaw_log2h[j][i]), dist3(C.c, qc), dn, dp, kc, kn, kp, UC, HN, HP);
            accumulate(&C, wt, qc);
        }
    }
    return finish(L, &C, yo + x0, VW);
}

/* Lanes x0..x0+VW-1 where taps may leave the image (border band, row end): the same
 * arithmetic as pixels_inside, with out-of-image taps skipped or masked to weight 0. */
__attribute__((noinline)) static vf pixels_border(const eaw_level *L, const long long *rowoff,
                                                  const int *rowok, long long yo, long long x0)
{
    const int w = L->w, hn = L->n[0] != NULL, hp = L->p[0] != NULL, uc = L->kc > 0;
    const long long s = L->s;
    const int nl = x0 + VW > w ? (int)(w - x0) : VW;
    centre C;
    for (int ch = 0; ch < 3; ch++) {
        C.c[ch] = load_part(L->c[ch] + yo, x0, w);
        C.n[ch] = hn ? load_part(L->n[ch] + yo, x0, w) : V_SET1(0.0f);
        C.p[ch] = hp ? load_part(L->p[ch] + yo, x0, w) : V_SET1(0.0f);
    }
    centre_start(&C);
    const vf kc = V_SET1(L->kc), kn = V_SET1(L->kn), kp = V_SET1(L->kp);
    for (int j = 0; j < 5; j++) {
        if (!rowok[j]) continue;
        const long long ro = rowoff[j];
        for (int i = 0; i < 5; i++) {
            if (i == 2 && j == 2) continue;
            const long long qa = x0 + (i - 2) * s;
            if (qa + VW <= 0 || qa >= w) continue;
            vf qc[3], qn[3], qp[3], dn = V_SET1(0.0f), dp = V_SET1(0.0f);
            for (int ch = 0; ch < 3; ch++)
                qc[ch] = load_part(L->c[ch] + ro, qa, w);
            if (hn) {
                for (int ch = 0; ch < 3; ch++)
                    qn[ch] = load_part(L->n[ch] + ro, qa, w);
                dn = dist3(C.n, qn);
            }
            if (hp) {
                for (int ch = 0; ch < 3; ch++)
                    qp[ch] = load_part(L->p[ch] + ro, qa, w);
                dp = dist3(C.p, qp);
            }
            vf wt =
                tap_weight(V_SET1(eaw_log2h[j][i]), dist3(C.c, qc), dn, dp, kc, kn, kp, uc, hn, hp);
            if (L->ok) wt = wt * load_part(L->ok + ro, qa, w);
            if (qa < 0 || qa + VW > w) {
                float m[VW];
                for (int l = 0; l < VW; l++)
                    m[l] = qa + l >= 0 && qa + l < w ? 1.0f : 0.0f;
                vf mv;
                memcpy(&mv, m, sizeof mv);
                wt = wt * mv;
            }
            accumulate(&C, wt, qc);
        }
    }
    return finish(L, &C, yo + x0, nl);
}

/* HOK < 0: every vector through pixels_border (the rare non-finite colour levels). */
static ALWAYS_INLINE int row_body(const eaw_level *L, int y, const int UC, const int HN,
                                  const int HP, const int HOK)
{
    const int w = L->w;
    const long long s = L->s, yo = (long long)y * w;
    long long rowoff[5];
    int rowok[5];
    for (int j = 0; j < 5; j++) {
        long long qy = y + (long long)(j - 2) * s;
        rowok[j] = qy >= 0 && qy < L->h;
        rowoff[j] = rowok[j] ? qy * w : 0;
    }
    const long long xlo = 2 * s < w ? 2 * s : w, xhi = w - 2 * s;
    vf acc = V_SET1(0.0f);
    long long x0 = 0;
    for (; x0 < xlo; x0 += VW)
        acc = acc + pixels_border(L, rowoff, rowok, yo, x0);
    if (HOK >= 0)
        for (; x0 + VW <= xhi; x0 += VW)
            acc = acc + pixels_inside(L, rowoff, rowok, yo, x0, UC, HN, HP);
    for (; x0 < w; x0 += VW)
        acc = acc + pixels_border(L, rowoff, rowok, yo, x0);
    float a[VW];
    memcpy(a, &acc, sizeof a);
    int bad = 0;
    for (int l = 0; l < VW; l++)
        bad |= a[l] != a[l];
    return bad;
}

void EXP2_FN(const float *t, float *r, size_t n)
{
    unsigned csr = eaw_fp_enter();
    for (size_t i = 0; i < n; i += VW) {
        vf v = vexp2(load_part(t + i, 0, n - i < VW ? (int)(n - i) : VW));
        float o[VW];
        memcpy(o, &v, sizeof o);
        memcpy(r + i, o, (n - i < VW ? n - i : VW) * sizeof(float));
    }
    eaw_fp_leave(csr);
}

/* One instantiation per combination of terms, so the inner loop carries no flags; levels
 * with non-finite colour (L->ok set) take the checked path throughout. */
int ROW_FN(const eaw_level *L, int y)
{
    if (L->ok) return row_body(L, y, 0, 0, 0, -1);
    const int UC = L->kc > 0, HN = L->n[0] != NULL, HP = L->p[0] != NULL;
    switch (UC | HN << 1 | HP << 2) {
#define CASE(k)                                                                                    \
    case k:                                                                                        \
        return row_body(L, y, k & 1, (k >> 1) & 1, (k >> 2) & 1, 0);
        CASE(0)
        CASE(1)
        CASE(2)
        CASE(3)
        CASE(4)
        CASE(5)
        CASE(6)
        CASE(7)
#undef CASE
    }
    return 1;
}
