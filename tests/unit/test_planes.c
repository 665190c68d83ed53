/* test_planes.c: eaw_alloc_planes' sizes, alignment and huge-page advice (the tail rule of
 * planes.c, read back from /proc/self/smaps where the kernel has THP), and eaw_calloc_planes'
 * zero fill and overflow checks. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

#include "check.h"
#include "planes.h"

#define MIB ((size_t)1 << 20)

/* 1 when the mapping holding address a carries the huge-page advice (VmFlags "hg"), 0 when it
 * does not, -1 when smaps cannot tell. */
static int advised(const void *a)
{
    FILE *f = fopen("/proc/self/smaps", "r");
    if (!f) return -1;
    char line[512];
    int in = 0, res = -1;
    const uintptr_t p = (uintptr_t)a;
    while (fgets(line, sizeof line, f)) {
        unsigned long lo, hi;
        if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2 && strchr(line, '-') < strchr(line, ' ')) {
            in = p >= lo && p < hi;
            continue;
        }
        if (in && !strncmp(line, "VmFlags:", 8)) {
            res = strstr(line, " hg") != NULL;
            break;
        }
    }
    fclose(f);
    return res;
}

int main(void)
{
    size_t got = 0;
    /* Small blocks: an ordinary allocation of exactly the bytes asked. */
    void *s = eaw_alloc_planes(1000, &got);
    CHECK(s != NULL);
    CHECK(got == 1000);
    free(s);

    /* From 2 MiB: 2 MiB-aligned, rounded up to whole huge pages. */
    const size_t sizes[4] = {2 * MIB, 2 * MIB + 1, (size_t)1920 * 1080 * 4, 3 * MIB};
    const size_t want[4] = {2 * MIB, 4 * MIB, 8 * MIB, 4 * MIB};
    for (int k = 0; k < 4; k++) {
        unsigned char *m = eaw_alloc_planes(sizes[k], &got);
        CHECK(m != NULL);
        if (!m) continue;
        CHECK(got == want[k]);
        CHECK((uintptr_t)m % (2 * MIB) == 0);
        memset(m, 0x5a, sizes[k]); /* every byte asked for is usable */
        CHECK(m[sizes[k] - 1] == 0x5a);
        const int head = advised(m);
#ifdef MADV_HUGEPAGE
        if (head < 0) fprintf(stderr, "test_planes: no VmFlags in /proc/self/smaps\n");
        if (head >= 0) {
            /* A tail of at least half a huge page is advised with the rest (1080p: 1.9 of 2 MiB
             * used), a smaller one is not (2 MiB + 1 byte: the tail page would be backed whole). */
            CHECK(head == 1);
            /* The tail's own huge page (for 1080p the fourth, not just any past the first). */
            const size_t full = sizes[k] & ~(2 * MIB - 1);
            if (sizes[k] > full) CHECK(advised(m + full) == (k == 1 ? 0 : 1));
        }
#else
        CHECK(head != 1);
#endif
        free(m);
    }
    CHECK(eaw_alloc_planes(SIZE_MAX - 4096, &got) == NULL);

    /* Zero-filled even where the block reuses memory that held other values. */
    const size_t n = (size_t)1920 * 1080;
    float *a = eaw_alloc_planes(n * sizeof(float), NULL);
    CHECK(a != NULL);
    if (a) {
        for (size_t i = 0; i < n; i++)
            a[i] = 1.0f;
        free(a);
    }
    float *z = eaw_calloc_planes(n, sizeof(float));
    CHECK(z != NULL);
    if (z) {
        size_t nz = 0;
        for (size_t i = 0; i < n; i++)
            nz += z[i] != 0.0f;
        CHECK(nz == 0);
        free(z);
    }
    CHECK(eaw_calloc_planes(SIZE_MAX / 2, 4) == NULL);
    void *z0 = eaw_calloc_planes(0, 4); /* like malloc(1): a block that can be freed */
    CHECK(z0 != NULL);
    free(z0);
    CHECK_DONE();
}
