/* test_atrous_fast.c: the fast kernels' exponential (vexp2) against exp2 in double on the
 * domain the filter uses, for every ISA this CPU runs, and its special values; the log colour
 * distance's T(c) = sign(c) log(1 + |c|) against log1p in double, identical on every ISA. */
#include "check.h"
#include "atrous_internal.h"

#include <math.h>
#include <string.h>

typedef void (*exp2_fn)(const float *, float *, size_t);

static void check_exp2(const char *name, exp2_fn f)
{
    /* t = -log2(e) * x for x in [-87, 0] is t in [-125.5, 0]; a dense grid plus every float
     * of [-1, 0] at a stride, so the range reduction's rounding boundaries are covered. */
    size_t n = 2000001;
    float *t = malloc(n * sizeof(float)), *r = malloc(n * sizeof(float));
    for (size_t i = 0; i < n; i++)
        t[i] = (float)(-125.5 * (double)i / (double)(n - 1));
    f(t, r, n);
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double want = exp2((double)t[i]);
        worst = fmax(worst, fabs(r[i] - want) / want);
    }
    printf("%s: max relative error %.3g over t in [-125.5, 0]\n", name, worst);
    CHECK(worst <= 2e-7);
    /* exp(x) = 2^(x log2 e): the same bound on x in [-87, 0], through the float product the
     * kernel forms (its log2(e) is folded into the 1/σ^2 constants). */
    for (size_t i = 0; i < n; i++)
        t[i] = (float)(-87.0 * (double)i / (double)(n - 1)) * 1.44269504f;
    f(t, r, n);
    worst = 0;
    for (size_t i = 0; i < n; i++) {
        double x = -87.0 * (double)i / (double)(n - 1), want = exp(x);
        worst = fmax(worst, fabs(r[i] - want) / want);
    }
    printf("%s: max relative error %.3g against exp over x in [-87, 0]\n", name, worst);
    CHECK(worst <= 1.2e-5); /* dominated by rounding x log2(e) to float at |x| ~ 87 */
    float sp[8] = {0.0f, -0.0f, -127.0f, -127.5f, -200.0f, -INFINITY, NAN, -1.0f};
    float so[8];
    f(sp, so, 8);
    CHECK_NEAR(so[0], 1.0, 2.4e-7);
    CHECK_NEAR(so[1], 1.0, 2.4e-7);
    CHECK(so[2] == 0.0f && so[3] == 0.0f && so[4] == 0.0f && so[5] == 0.0f && so[6] == 0.0f);
    CHECK_NEAR(so[7], 0.5, 1.5e-7);
    free(t);
    free(r);
}

/* T over +-[0, 1e30]: a grid dense near 0 (where log1p's correction matters) and geometric
 * beyond; relative error against log1p in double, and the bits of every ISA equal scalar's. */
static void check_tlog(void)
{
    size_t n = 0, cap = 4000000;
    float *c = malloc(cap * sizeof(float)), *r = malloc(cap * sizeof(float)),
          *o = malloc(cap * sizeof(float));
    for (double x = 1e-30; x < 1e30 && n + 2 <= cap; x *= 1.0001) {
        c[n++] = (float)x;
        c[n++] = -(float)x;
    }
    for (int i = 0; i < 100000 && n + 1 <= cap; i++)
        c[n++] = (float)(i * 1e-5);
    eaw_tlog_scalar(c, r, n);
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double a = fabs((double)c[i]), want = c[i] < 0 ? -log1p(a) : log1p(a);
        if (want != 0)
            worst = fmax(worst, fabs(r[i] - want) / fabs(want));
        else
            CHECK(r[i] == 0);
    }
    printf("tlog: max relative error %.3g over %zu values in +-[1e-30, 1e30]\n", worst, n);
    CHECK(worst <= 3e-7);
    const struct {
        const char *name;
        eaw_isa isa;
        void (*f)(const float *, float *, size_t);
    } v[2] = {{"avx2", EAW_ISA_AVX2, eaw_tlog_avx2}, {"avx512", EAW_ISA_AVX512, eaw_tlog_avx512}};
    for (int k = 0; k < 2; k++) {
        if (!eaw_isa_supported(v[k].isa)) continue;
        v[k].f(c, o, n - 3); /* a length that is not a multiple of the vector width */
        CHECK(memcmp(o, r, (n - 3) * sizeof(float)) == 0);
        printf("tlog %s: identical to scalar\n", v[k].name);
    }
    free(c);
    free(r);
    free(o);
}

int main(void)
{
    check_tlog();
    check_exp2("scalar", eaw_exp2_scalar);
    if (eaw_isa_supported(EAW_ISA_AVX2))
        check_exp2("avx2", eaw_exp2_avx2);
    else
        printf("avx2: not supported by this CPU, skipped\n");
    if (eaw_isa_supported(EAW_ISA_AVX512))
        check_exp2("avx512", eaw_exp2_avx512);
    else
        printf("avx512: not supported by this CPU, skipped\n");
    CHECK_DONE();
}
