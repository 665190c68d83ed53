/* planes.h: allocation of pixel planes, advised for transparent huge pages. */
#ifndef EAW_PLANES_H
#define EAW_PLANES_H

#include <stddef.h>

/* A fresh block for planes, freed with free(): from 2 MiB it is 2 MiB-aligned and advised for
 * huge pages (planes.c says why); *got (may be NULL) is the bytes the block holds, at least
 * bytes. NULL when out of memory. Contents are unspecified. */
void *eaw_alloc_planes(size_t bytes, size_t *got);

/* The same, zero-filled (calloc's contract, for n elements of size bytes). */
void *eaw_calloc_planes(size_t n, size_t size);

#endif
