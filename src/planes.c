/* planes.c: allocation of pixel planes, advised for transparent huge pages. */
#include "planes.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

/*
 * A 1080p float plane is 8 MB: in 4 KiB pages its first touch is ~2000 page faults, each with a
 * page to clear. In auto mode's scratch planes that took about a third of the set-up passes
 * (26k faults at 1080p); in huge pages it is a few faults per plane. The decoded EXR channels
 * are the same kind of memory: reading the 20 channels of the 1080p atrium took 1.0 s with them
 * from malloc and 0.59 s advised (eawdenoise -v, median of 5 alternating runs; the machine's
 * faults are slow, but the count falls 500-fold anywhere THP is on, as Linux's default
 * "madvise" leaves it). A huge page is backed whole once touched, so a tail of less than half
 * a huge page is left out of the advice: at most 1 MiB per plane is then in small pages, and
 * no plane is backed by more than 1 MiB beyond its bytes. Elsewhere (no MADV_HUGEPAGE) this is
 * an ordinary aligned allocation.
 */
void *eaw_alloc_planes(size_t bytes, size_t *got)
{
    const size_t huge = (size_t)1 << 21;
    if (bytes < huge) {
        if (got) *got = bytes;
        return malloc(bytes ? bytes : 1);
    }
    if (bytes > SIZE_MAX - huge) return NULL;
    const size_t full = bytes & ~(huge - 1), tail = bytes - full;
    const size_t rounded = tail ? full + huge : full;
    void *m = aligned_alloc(huge, rounded);
#ifdef MADV_HUGEPAGE
    const size_t advised = tail >= huge / 2 ? rounded : full;
    if (m) madvise(m, advised, MADV_HUGEPAGE); /* advice only: failure changes nothing */
#endif
    if (got) *got = rounded;
    return m;
}

void *eaw_calloc_planes(size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size) return NULL;
    void *m = eaw_alloc_planes(n * size, NULL);
    if (m) memset(m, 0, n * size);
    return m;
}
