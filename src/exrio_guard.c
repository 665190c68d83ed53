/* exrio_guard.c: checks that the sizes an EXR header declares fit the file, before OpenEXR's C++
 * reader (the DWA fallback) allocates them. */
#include "exrio_internal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int64_t rd(int fd, void *buf, uint64_t n, uint64_t off)
{
    uint8_t *p = buf;
    uint64_t done = 0;
    while (done < n) {
        ssize_t k = pread(fd, p + done, (size_t)(n - done), (off_t)(off + done));
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        done += (uint64_t)k;
    }
    return (int64_t)done;
}

/* Reads the NUL-terminated string at *off (at most max bytes with the NUL); 0 if it does not fit.
 */
static int header_str(int fd, int64_t *off, int max, int *empty)
{
    char c[256];
    int64_t n = rd(fd, c, (uint64_t)max, (uint64_t)*off);
    for (int64_t i = 0; i < n; i++)
        if (!c[i]) {
            *empty = i == 0;
            *off += i + 1;
            return 1;
        }
    return 0;
}

static int64_t header_i32(int fd, int64_t off, int *ok)
{
    uint8_t b[4];
    *ok = rd(fd, b, 4, (uint64_t)off) == 4;
    return *ok ? (int32_t)((uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 |
                           (uint32_t)b[3] << 24)
               : 0;
}

/* Bytes OpenEXR 3.1's C++ reader takes for a value of a fixed-size type, whatever size the
 * attribute declares (TypedAttribute::readValueFrom reads the type, not the declared size);
 * 0 for the variable-size and unknown types. */
static int imf_fixed_size(const char *type)
{
    static const struct {
        const char *name;
        int size;
    } t[] = {{"box2i", 16},      {"box2f", 16},   {"chromaticities", 32},
             {"compression", 1}, {"double", 8},   {"envmap", 1},
             {"float", 4},       {"int", 4},      {"keycode", 28},
             {"lineOrder", 1},   {"m33f", 36},    {"m33d", 72},
             {"m44f", 64},       {"m44d", 128},   {"rational", 8},
             {"tiledesc", 9},    {"timecode", 8}, {"v2i", 8},
             {"v2f", 8},         {"v2d", 16},     {"v3i", 12},
             {"v3f", 12},        {"v3d", 24},     {"deepImageState", 1}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (strcmp(type, t[i].name) == 0) return t[i].size;
    return 0;
}

/* FNV-1a of the attribute name at [off, off + n): names are compared by hash (a false
 * "duplicate" needs a 64-bit collision between two names of one header). */
static uint64_t name_hash(int fd, int64_t off, int64_t n)
{
    char c[256];
    uint64_t h = 1469598103934665603ull;
    if (n > (int64_t)sizeof c || rd(fd, c, (uint64_t)n, (uint64_t)off) != n) return 0;
    for (int64_t i = 0; i < n; i++)
        h = (h ^ (uint8_t)c[i]) * 1099511628211ull;
    return h;
}

/* Whether h is in seen[0..n); adds it otherwise. Returns -1 when out of memory. */
static int seen_before(uint64_t **seen, size_t *n, size_t *cap, uint64_t h)
{
    for (size_t i = 0; i < *n; i++)
        if ((*seen)[i] == h) return 1;
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 64;
        uint64_t *g = realloc(*seen, c * sizeof *g);
        if (!g) return -1;
        *seen = g;
        *cap = c;
    }
    (*seen)[(*n)++] = h;
    return 0;
}

/* OpenEXR 3.1.5's C++ header reader allocates what a header declares before it reads it: an
 * unknown-type attribute's size (OpaqueAttribute::readValueFrom: 1.1 GB and 1.9 GB for fuzzed
 * files of 305 and 1350 bytes that OpenEXRCore opens; tests/fuzz/corpus), a string's size, a
 * preview's width*height*4. Walk the header(s) as it reads them (fixed-size types take their
 * own size, a channel list runs to its empty name) and refuse any such amount that runs past
 * the end of the file, so that it never allocates more than the file holds.
 * The C++ reader must also see the header OpenEXRCore saw, whose data window the memory limit
 * was checked against: it lets a repeated attribute overwrite the first (OpenEXRCore keeps the
 * first) and steps over a fixed-size value by its type's size, not the declared one (OpenEXRCore
 * by the declared one). A fuzzed 767-byte file with a second dataWindow of 4325377x2 made it
 * allocate 830 MB for an image OpenEXRCore read as 8x8. Both are refused. */
int eaw_exr_header_fits_file(int fd, int64_t fsize)
{
    uint8_t v[4];
    if (rd(fd, v, 4, 4) != 4) return 0;
    int multipart = (v[1] & 0x10) != 0, longnames = (v[1] & 0x04) != 0;
    int maxname = longnames ? 256 : 32, ok, fits = 0;
    int64_t off = 8;
    uint64_t *seen = NULL;
    size_t nseen = 0, cap = 0;
    for (;;) {
        nseen = 0;
        for (;;) {
            int empty = 0;
            char type[256];
            int64_t noff = off;
            if (!header_str(fd, &off, maxname, &empty)) goto done;
            if (empty) break; /* end of this header */
            if (seen_before(&seen, &nseen, &cap, name_hash(fd, noff, off - noff)) != 0) goto done;
            int64_t toff = off;
            if (!header_str(fd, &off, maxname, &empty) || empty) goto done;
            if (rd(fd, type, (uint64_t)(off - toff), (uint64_t)toff) != off - toff) goto done;
            int64_t size = header_i32(fd, off, &ok);
            off += 4;
            if (!ok || size < 0 || size > fsize - off) goto done;
            int fixed = imf_fixed_size(type);
            if (fixed && size != fixed) goto done;
            if (fixed) {
                off += fixed;
            } else if (strcmp(type, "chlist") == 0) {
                int64_t end = off + size;
                for (;;) { /* name, then pixel type, pLinear + 3 reserved, x and y sampling */
                    if (!header_str(fd, &off, maxname, &empty)) goto done;
                    if (empty) break;
                    off += 16;
                }
                if (off != end) goto done;
            } else if (strcmp(type, "preview") == 0) {
                int64_t w = (uint32_t)header_i32(fd, off, &ok), h;
                if (!ok) goto done;
                h = (uint32_t)header_i32(fd, off + 4, &ok);
                if (!ok || (w && h > (fsize - off) / 4 / w) || 8 + 4 * w * h != size) goto done;
                off += 8 + 4 * w * h;
            } else {
                off += size; /* string, vectors, opaque: read as declared */
            }
            if (off > fsize) goto done;
        }
        if (!multipart) break;
        uint8_t c;
        if (rd(fd, &c, 1, (uint64_t)off) != 1) goto done;
        if (!c) break; /* the empty header that ends a multi-part list */
    }
    fits = 1;
done:
    free(seen);
    return fits;
}
