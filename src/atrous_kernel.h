/* atrous_kernel.h: the fast à-trous row kernel, included once by each per-ISA source file. */
/*
 * The includer defines, before including this file:
 *   VW                 lanes per vector
 *   vf                 a GCC vector type of VW floats (operators + - * / work lane-wise)
 *   V_LOAD(p)          unaligned load of VW floats     V_STORE(p, v)  unaligned store
 *   V_SET1(x)          broadcast
 *   V_FMA(a, b, c)     a*b + c        V_FNMA(a, b, c)   c - a*b
 *   V_MAX(a, c)        a > c ? a : c lane-wise (c where a is NaN)
 *   V_FLOOR(t)         floor, or V_FRAC(t) = t - floor(t) (exact)
 *   V_SCALE(p, n)      p * 2^floor(n) for n in [-127, 0] (n integral unless V_FRAC)
 *   ROW_FN             the name of the eaw_row_fn to define (see eaw_row_fn)
 *   EXP2_FN            the name of the eaw_exp2_* test entry to define
 *   TLOG_FN            the name of the eaw_tlog_fn to define
 *   V_LOAD_PART(p, lo, hi)  optional: lanes lo <= l < hi of p, 0 elsewhere, without touching
 *                      the memory of the other lanes (masked load)
 * With FMA the fused forms round once; without, twice: the only arithmetic difference
 * between the ISAs (see atrous_fast.c).
 */
#include "atrous_internal.h"

#include <string.h>

#define ALWAYS_INLINE inline __attribute__((always_inline))
/* Loops over the three channels must be unrolled completely, so that their vectors live in
 * registers: GCC -O2 leaves some of them rolled (arrays of vectors on the stack), which cost
 * about 12% of the kernel's time (measured; -fpeel-loops has the same effect). */
#define EAW_UNROLL3 _Pragma("GCC unroll 3")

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

/* 2^f on f in [0, 1): degree-5 polynomial fitted for relative error (iterated weighted least
 * squares on Chebyshev nodes); 7.5e-8 exact, 1.8e-7 evaluated in float. */
#define EXP2_C0 0.99999994f
#define EXP2_C1 0.693153083f
#define EXP2_C2 0.240153611f
#define EXP2_C3 0.0558263175f
#define EXP2_C4 0.00898934063f
#define EXP2_C5 0.00187757646f

/* 2^t for t <= 0 as 2^floor(t) * 2^(t - floor(t)); t < -127, -inf and NaN give 0 (under FTZ,
 * see atrous_fast.c). */
static ALWAYS_INLINE vf vexp2(vf t)
{
    t = V_MAX(t, V_SET1(-127.0f));
#ifdef V_FRAC
    vf f = V_FRAC(t), n = t; /* V_SCALE floors n itself */
#else
    vf n = V_FLOOR(t), f = t - n;
#endif
    vf p = V_FMA(V_SET1(EXP2_C5), f, V_SET1(EXP2_C4));
    p = V_FMA(p, f, V_SET1(EXP2_C3));
    p = V_FMA(p, f, V_SET1(EXP2_C2));
    p = V_FMA(p, f, V_SET1(EXP2_C1));
    p = V_FMA(p, f, V_SET1(EXP2_C0));
    return V_SCALE(p, n);
}

/* T(c) = sign(c) log(1 + |c|) for the log colour distance: 1 + |c| = m 2^e with m in
 * [sqrt(1/2), sqrt(2)); log m = 2 atanh(r), r = (m - 1) / (m + 1), |r| < 0.1716, by its series
 * to r^9 (truncation < 1e-9), plus the log1p correction (|c| - (u - 1)) / u for the rounding of
 * u = 1 + |c|; relative error <= 3e-7 (tests/unit/test_atrous_fast.c). Plain vector operators,
 * no FMA (ISO C mode does not contract), so every ISA gives the same bits. Finite c only:
 * non-finite colour never reaches w_c. */
typedef int vti __attribute__((vector_size(sizeof(vf))));
static ALWAYS_INLINE vf vtlog(vf c)
{
    const vti sign = (vti)V_SET1(-0.0f);
    vf a = (vf)((vti)c & ~sign), u = V_SET1(1.0f) + a;
    vti b = (vti)u;
    vti e = (b >> 23) - 127;
    vf m = (vf)((b & 0x007fffff) | 0x3f800000);
    vti big = m > V_SET1(1.41421356f); /* -1 where true */
    m = (vf)(((vti)(V_SET1(0.5f) * m) & big) | ((vti)m & ~big));
    e = e - big;
    vf r = (m - V_SET1(1.0f)) / (m + V_SET1(1.0f)), r2 = r * r;
    vf poly = V_SET1(1.0f / 9) * r2 + V_SET1(1.0f / 7);
    poly = poly * r2 + V_SET1(1.0f / 5);
    poly = poly * r2 + V_SET1(1.0f / 3);
    poly = poly * r2 + V_SET1(1.0f);
    vf v = __builtin_convertvector(e, vf) * V_SET1(0.693147181f) +
           (V_SET1(2.0f) * r * poly + (a - (u - V_SET1(1.0f))) / u);
    return (vf)((vti)v | ((vti)c & sign));
}

/* Lanes x = qa..qa+VW-1 of row, 0 outside [0, w). */
static inline vf load_part(const float *row, long long qa, long long w)
{
#ifdef V_LOAD_PART
    long long lo = qa < 0 ? -qa : 0, hi = w - qa;
    return V_LOAD_PART(row + qa, (int)(lo < VW ? lo : VW), (int)(hi < 0 ? 0 : hi < VW ? hi : VW));
#endif
    float t[VW];
    for (int l = 0; l < VW; l++)
        t[l] = qa + l >= 0 && qa + l < w ? row[qa + l] : 0.0f;
    vf v;
    memcpy(&v, t, sizeof v);
    return v;
}

/* 1 for lanes qa..qa+VW-1 inside [0, w) whose centre x0+l is inside too, else 0. */
static inline vf mask_part(long long qa, long long x0, long long w)
{
    float t[VW];
    for (int l = 0; l < VW; l++)
        t[l] = qa + l >= 0 && qa + l < w && x0 + l < w ? 1.0f : 0.0f;
    vf v;
    memcpy(&v, t, sizeof v);
    return v;
}

/* |g(p) - g(q)|^2 over three channels. */
static ALWAYS_INLINE vf dist3(const vf g[3], const vf q[3])
{
    vf da = g[0] - q[0], db = g[1] - q[1], dc = g[2] - q[2];
    return V_FMA(dc, dc, V_FMA(db, db, da * da));
}

/*
 * Symmetry: w(p, q) = w(q, p) (h is symmetric, and so is each distance), so each pair's
 * weight is evaluated once. Of the 24 non-centre offsets o, the 12 "forward" ones (dy > 0,
 * or dy = 0 and dx > 0) are computed at p and stored in a ring of weight rows, W_o(p) =
 * w(p, p + o); the other 12 are read back from there: w(p, p - o) = W_o(p - o), from the
 * rows y - s and y - 2s (the previous rows of the interleaved order, so they are usually
 * in the ring already) and from this row at x - dx s (stored moments before).
 */
static const int FDX[12] = {1, 2, -2, -1, 0, 1, 2, -2, -1, 0, 1, 2};
static const int FDY[12] = {0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2};

typedef struct rowctx {
    const eaw_level *L;
    long long s, w, y, yo;
    long long fro[3]; /* offsets of rows y, y+s, y+2s (forward taps) */
    long long bro[3]; /* offsets of rows y, y-s, y-2s (backward taps) */
    int fok[3], bok[3];
    float *fw;          /* weight slot of row y: fw + k*stride + x is W_k(y, x) */
    const float *bw[3]; /* weight slots of rows y, y-s, y-2s */
    long long stride;
} rowctx;

typedef struct centre {
    vf c[3], g[3], n[3], p[3], ok; /* g: the colour distance's T(c), when UG */
    vf sw, s[3];
    vf chk; /* NaN where a centre input is not finite (L->scan only) */
} centre;

static ALWAYS_INLINE void load_centre(const rowctx *R, centre *C, long long x0, int part, int ug,
                                      int hn, int hp, int hok)
{
    const eaw_level *L = R->L;
    EAW_UNROLL3
    for (int ch = 0; ch < 3; ch++) {
        const long long o = R->yo;
        C->c[ch] = part ? load_part(L->c[ch] + o, x0, R->w) : V_LOAD(L->c[ch] + o + x0);
        C->g[ch] = !ug    ? C->c[ch]
                   : part ? load_part(L->g[ch] + o, x0, R->w)
                          : V_LOAD(L->g[ch] + o + x0);
        C->n[ch] = !hn    ? V_SET1(0.0f)
                   : part ? load_part(L->n[ch] + o, x0, R->w)
                          : V_LOAD(L->n[ch] + o + x0);
        C->p[ch] = !hp    ? V_SET1(0.0f)
                   : part ? load_part(L->p[ch] + o, x0, R->w)
                          : V_LOAD(L->p[ch] + o + x0);
    }
    C->ok = hok ? load_part(L->ok + R->yo, x0, R->w) : V_SET1(1.0f);
    C->chk = V_SET1(0.0f);
    if (L->scan) /* x - x is NaN exactly when x is not finite */
        EAW_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        C->chk = C->chk + (C->c[ch] - C->c[ch]) + (C->n[ch] - C->n[ch]) + (C->p[ch] - C->p[ch]);
    const vf h00 = V_SET1(EAW_H00);
    C->sw = h00;
    EAW_UNROLL3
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

/* Forward tap k of lanes x0..: computes and stores W_k; accumulates it when acc.
 * CK: the tap or the lanes may leave the image (checked and masked). ug: w_c reads L->g. */
static ALWAYS_INLINE void tap_fwd(const rowctx *R, centre *C, long long x0, int k, const int CK,
                                  int part0, int uc, int ug, int hn, int hp, int hok, int acc)
{
    const eaw_level *L = R->L;
    const int dy = FDY[k];
    if (!R->fok[dy]) return;
    const long long qa = x0 + FDX[k] * R->s, ro = R->fro[dy];
    int part = 0;
    if (CK) {
        if (qa + VW <= 0 || qa >= R->w)
            return; /* W_k here is read only for lanes outside the image */
        part = part0 || qa < 0 || qa + VW > R->w;
    }
    vf qc[3], qn[3], qp[3];
    vf t = V_SET1(eaw_log2h[dy + 2][FDX[k] + 2]);
    EAW_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        qc[ch] = part ? load_part(L->c[ch] + ro, qa, R->w) : V_LOAD(L->c[ch] + ro + qa);
    if (uc && ug) {
        vf qg[3];
        EAW_UNROLL3
        for (int ch = 0; ch < 3; ch++)
            qg[ch] = part ? load_part(L->g[ch] + ro, qa, R->w) : V_LOAD(L->g[ch] + ro + qa);
        t = V_FNMA(V_SET1(L->kc), dist3(C->g, qg), t);
    } else if (uc) {
        t = V_FNMA(V_SET1(L->kc), dist3(C->c, qc), t);
    }
    if (hn) {
        EAW_UNROLL3
        for (int ch = 0; ch < 3; ch++)
            qn[ch] = part ? load_part(L->n[ch] + ro, qa, R->w) : V_LOAD(L->n[ch] + ro + qa);
        t = V_FNMA(V_SET1(L->kn), dist3(C->n, qn), t);
    }
    if (hp) {
        EAW_UNROLL3
        for (int ch = 0; ch < 3; ch++)
            qp[ch] = part ? load_part(L->p[ch] + ro, qa, R->w) : V_LOAD(L->p[ch] + ro + qa);
        t = V_FNMA(V_SET1(L->kp), dist3(C->p, qp), t);
    }
    vf wt = vexp2(t);
    if (hok) wt = wt * (C->ok * load_part(L->ok + ro, qa, R->w));
    if (CK && part) wt = wt * mask_part(qa, x0, R->w);
    V_STORE(R->fw + k * R->stride + x0, wt);
    if (acc) accumulate(C, wt, qc);
}

/* Backward tap k: w(p, p - o_k) = W_k(p - o_k), read from the ring. */
static ALWAYS_INLINE void tap_bwd(const rowctx *R, centre *C, long long x0, int k, const int CK)
{
    const eaw_level *L = R->L;
    const int dy = FDY[k];
    if (!R->bok[dy]) return;
    const long long qa = x0 - FDX[k] * R->s, ro = R->bro[dy];
    int part = 0;
    if (CK) {
        if (qa + VW <= 0 || qa >= R->w) return;
        part = qa < 0 || qa + VW > R->w;
    }
    /* The ring's zero pads make W_k = 0 for qa outside the row. */
    vf wt = V_LOAD(R->bw[dy] + k * R->stride + qa), qc[3];
    EAW_UNROLL3
    for (int ch = 0; ch < 3; ch++)
        qc[ch] = part ? load_part(L->c[ch] + ro, qa, R->w) : V_LOAD(L->c[ch] + ro + qa);
    accumulate(C, wt, qc);
}

/* Writes lanes (all, or the first nl) and returns a vector that is NaN where an output is
 * not finite (x - x is NaN exactly then). */
static ALWAYS_INLINE vf finish(const rowctx *R, centre *C, long long x0, long long nl)
{
    /* One division (a zmm vdivps is several times the cost of a multiply): 0.5 ulp more
     * rounding than three. */
    const vf r = V_SET1(1.0f) / C->sw;
    vf o[3] = {C->s[0] * r, C->s[1] * r, C->s[2] * r};
    EAW_UNROLL3
    for (int ch = 0; ch < 3; ch++) {
        float *dst = R->L->o[ch] + R->yo + x0;
        if (nl < VW) {
            float t[VW];
            memcpy(t, &o[ch], sizeof t);
            memcpy(dst, t, (size_t)nl * sizeof(float));
        } else {
            V_STORE(dst, o[ch]);
        }
    }
    return (o[0] - o[0]) + (o[1] - o[1]) + (o[2] - o[2]) + C->chk;
}

/* Prefetch distance in floats (1 KiB; 2 KiB measured no better). */
#define EAW_PREFETCH 256

/* Interior lanes x0..x0+VW-1: every tap inside, nothing checked, fully unrolled. */
static ALWAYS_INLINE vf pixels_inside(const rowctx *R, long long x0, const int UC, const int UG,
                                      const int HN, const int HP)
{
    centre C;
    /* The one source row per plane that this row is the first of its chain to read (y + 2s in
     * the interleaved order), and the output row: a quarter row ahead, so that the loads of
     * the 9 streams overlap (the kernel is memory-latency bound at 1080p otherwise). */
    if (R->fok[2]) {
        const eaw_level *L = R->L;
        const long long pf = R->fro[2] + x0 + EAW_PREFETCH;
        EAW_UNROLL3
        for (int ch = 0; ch < 3; ch++) {
            __builtin_prefetch(L->c[ch] + pf, 0, 3);
            if (HN) __builtin_prefetch(L->n[ch] + pf, 0, 3);
            if (HP) __builtin_prefetch(L->p[ch] + pf, 0, 3);
            __builtin_prefetch(L->o[ch] + R->yo + x0 + EAW_PREFETCH, 1, 3);
        }
    }
    load_centre(R, &C, x0, 0, UG, HN, HP, 0);
#pragma GCC unroll 12
    for (int k = 0; k < 12; k++)
        tap_fwd(R, &C, x0, k, 0, 0, UC, UG, HN, HP, 0, 1);
#pragma GCC unroll 12
    for (int k = 0; k < 12; k++)
        tap_bwd(R, &C, x0, k, 0);
    return finish(R, &C, x0, VW);
}

/* Lanes x0..x0+VW-1 where taps may leave the image, or of levels with non-finite colour:
 * the same arithmetic as pixels_inside, out-of-image taps skipped or masked to weight 0.
 * acc = 0: only the forward weights (to refill the ring). */
__attribute__((noinline)) static vf pixels_border(const rowctx *R, long long x0, int acc)
{
    const eaw_level *L = R->L;
    const int hn = L->n[0] != NULL, hp = L->p[0] != NULL, uc = L->kc > 0, hok = L->ok != NULL;
    const int ug = L->g[0] != L->c[0], part0 = x0 + VW > R->w;
    centre C;
    load_centre(R, &C, x0, part0, ug, hn, hp, hok);
    for (int k = 0; k < 12; k++)
        tap_fwd(R, &C, x0, k, 1, part0, uc, ug, hn, hp, hok, acc);
    if (!acc) return V_SET1(0.0f);
    for (int k = 0; k < 12; k++)
        tap_bwd(R, &C, x0, k, 1);
    return finish(R, &C, x0, part0 ? R->w - x0 : VW);
}

static void rowctx_init(rowctx *R, const eaw_level *L, eaw_ring *G, long long y, int slot,
                        const int slots[3])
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
    }
    R->fw = G->w + (size_t)slot * G->slot + G->pad;
}

/* Fills ring slot `slot` with the forward weights of row y (no output). */
static void refill(const eaw_level *L, eaw_ring *G, long long y, int slot)
{
    const int none[3] = {-1, -1, -1};
    rowctx R;
    rowctx_init(&R, L, G, y, slot, none);
    for (long long x0 = 0; x0 < L->w; x0 += VW)
        pixels_border(&R, x0, 0);
    G->row[slot] = y;
}

static ALWAYS_INLINE int row_body(const rowctx *R, const int UC, const int UG, const int HN,
                                  const int HP, const int INSIDE)
{
    const long long w = R->w, s = R->s;
    const long long xlo = 2 * s < w ? 2 * s : w, xhi = w - 2 * s;
    vf acc = V_SET1(0.0f);
    long long x0 = 0;
    for (; x0 < xlo; x0 += VW)
        acc = acc + pixels_border(R, x0, 1);
    if (INSIDE) {
        /* Private copies whose address never escapes: the weight-row stores (may_alias vector
         * stores) then cannot alias them, so the plane pointers stay in registers instead of
         * being reloaded at every tap. */
        eaw_level Li = *R->L;
        rowctx Ri = *R;
        Ri.L = &Li;
        for (; x0 + VW <= xhi; x0 += VW)
            acc = acc + pixels_inside(&Ri, x0, UC, UG, HN, HP);
    }
    for (; x0 < w; x0 += VW)
        acc = acc + pixels_border(R, x0, 1);
    float a[VW];
    memcpy(a, &acc, sizeof a);
    int bad = 0;
    for (int l = 0; l < VW; l++)
        bad |= a[l] != a[l];
    return bad;
}

/* One instantiation per combination of terms, so the inner loop carries no flags; levels
 * with non-finite colour (L->ok set) take the checked path throughout. */
int ROW_FN(const eaw_level *L, int y, eaw_ring *G)
{
    const long long s = L->s;
    int slots[3], need[3];
    eaw_ring_claim(G, y, s, slots, need);
    for (int d = 1; d < 3; d++)
        if (need[d]) refill(L, G, y - d * s, slots[d]);
    const int slot = slots[0];
    rowctx R;
    rowctx_init(&R, L, G, y, slot, slots);
    G->row[slot] = y;
    if (L->ok) return row_body(&R, 0, 0, 0, 0, 0);
    const int UC = L->kc > 0, HN = L->n[0] != NULL, HP = L->p[0] != NULL;
    const int UG = UC && L->g[0] != L->c[0]; /* log colour distance */
    switch (UC | HN << 1 | HP << 2 | UG << 3) {
#define CASE(k)                                                                                    \
    case k:                                                                                        \
        return row_body(&R, k & 1, (k >> 3) & 1, (k >> 1) & 1, (k >> 2) & 1, 1);
        CASE(0)
        CASE(1)
        CASE(2)
        CASE(3)
        CASE(4)
        CASE(5)
        CASE(6)
        CASE(7)
        CASE(9)
        CASE(11)
        CASE(13)
        CASE(15)
#undef CASE
    }
    return 1;
}

void EXP2_FN(const float *t, float *r, size_t n)
{
    unsigned csr = eaw_fp_enter();
    for (size_t i = 0; i < n; i += VW) {
        vf v = vexp2(load_part(t + i, 0, n - i < VW ? (long long)(n - i) : VW));
        float o[VW];
        memcpy(o, &v, sizeof o);
        memcpy(r + i, o, (n - i < VW ? n - i : VW) * sizeof(float));
    }
    eaw_fp_leave(csr);
}

void TLOG_FN(const float *c, float *g, size_t n)
{
    size_t i = 0;
    for (; i + VW <= n; i += VW)
        V_STORE(g + i, vtlog(V_LOAD(c + i)));
    if (i < n) {
        float t[VW] = {0};
        memcpy(t, c + i, (n - i) * sizeof(float));
        vf v = vtlog(V_LOAD(t));
        memcpy(t, &v, sizeof t);
        memcpy(g + i, t, (n - i) * sizeof(float));
    }
}
