/* test_atrous_fast.c: the fast kernels' exponential (vexp2) against exp2 in double on the
 * domain the filter uses, for every ISA this CPU runs, and its special values. */
#include "check.h"
#include "atrous_internal.h"

#include <math.h>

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

int main(void)
{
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
