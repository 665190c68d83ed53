/* pfm.c: Portable Float Map reader and atomic writer (Debian's OpenImageIO 2.4 writes no PFM). */
#include "pfm.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "imageio.h"
#include "planes.h"

static void set_err(char *err, size_t len, const char *fmt, const char *a)
{
    if (err && len) snprintf(err, len, fmt, a);
}

static int host_little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

static int is_space(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

/* The next whitespace-separated header token (at most len-1 characters) and the single
 * whitespace character that ends it, which the raster follows for the last token. */
static int header_token(FILE *f, char *tok, size_t len)
{
    int c;
    while ((c = getc(f)) != EOF && is_space(c))
        ;
    size_t n = 0;
    while (c != EOF && !is_space(c)) {
        if (n + 1 >= len) return 0;
        tok[n++] = (char)c;
        c = getc(f);
    }
    tok[n] = 0;
    return n > 0 && c != EOF;
}

static int parse_dim(const char *s, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || *end || end == s || v < 1 || v > (1 << 24)) return 0;
    *out = (int)v;
    return 1;
}

eaw_result eaw_pfm_read(const char *path, size_t max_bytes, int *width, int *height, int *nch,
                        float *planes[3], char *err, size_t errlen)
{
    planes[0] = planes[1] = planes[2] = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        set_err(err, errlen, "cannot open: %s", strerror(errno));
        return EAW_ERR_IO;
    }
    char magic[4], ws[16], hs[16], ss[64];
    eaw_result r = EAW_ERR_FORMAT;
    float *rows = NULL;
    if (!header_token(f, magic, sizeof magic) || (strcmp(magic, "PF") && strcmp(magic, "Pf"))) {
        set_err(err, errlen, "not a PFM file (it does not start with PF or Pf)%s", "");
        goto done;
    }
    int w, h, c = magic[1] == 'F' ? 3 : 1;
    if (!header_token(f, ws, sizeof ws) || !header_token(f, hs, sizeof hs) || !parse_dim(ws, &w) ||
        !parse_dim(hs, &h)) {
        set_err(err, errlen, "PFM header: bad width or height%s", "");
        goto done;
    }
    char *end = NULL;
    const int have = header_token(f, ss, sizeof ss);
    ss[sizeof ss - 1] = 0; /* a token too long for ss is left unterminated */
    double scale = have ? strtod(ss, &end) : 0;
    if (!have || *end || scale == 0 || !isfinite(scale)) {
        /* Without a scale line the token is raster bytes: shown only as far as printable. */
        char shown[24];
        size_t k = 0;
        for (; ss[k] && k < 20; k++)
            shown[k] = ss[k] > 0x20 && ss[k] < 0x7f ? ss[k] : '?';
        snprintf(shown + k, sizeof shown - k, "%s", ss[k] ? "..." : "");
        set_err(err, errlen, "PFM header: the scale '%s' is not a finite non-zero number", shown);
        goto done;
    }
    size_t n = (size_t)w * (size_t)h, total = n * (size_t)c;
    if (max_bytes && total * sizeof(float) > max_bytes) {
        set_err(err, errlen, "the image needs more memory than --max-memory allows%s", "");
        r = EAW_ERR_LIMIT;
        goto done;
    }
    rows = malloc(total * sizeof(float));
    for (int i = 0; i < c; i++)
        planes[i] = eaw_alloc_planes(n * sizeof(float), NULL); /* as EXR channels are */
    if (!rows || !planes[0] || (c == 3 && (!planes[1] || !planes[2]))) {
        set_err(err, errlen, "out of memory%s", "");
        r = EAW_ERR_NOMEM;
        goto done;
    }
    if (fread(rows, sizeof(float), total, f) != total) {
        set_err(err, errlen, "the PFM is truncated: fewer pixels than its header says%s", "");
        goto done;
    }
    int swap = (scale < 0) != host_little_endian();
    for (size_t k = 0; k < total; k++) {
        if (!swap) break;
        unsigned char b[4], t;
        memcpy(b, &rows[k], 4);
        t = b[0], b[0] = b[3], b[3] = t;
        t = b[1], b[1] = b[2], b[2] = t;
        memcpy(&rows[k], b, 4);
    }
    /* PFM rows run from the bottom of the picture up; planes run from the top down. */
    for (int y = 0; y < h; y++) {
        const float *src = rows + (size_t)(h - 1 - y) * (size_t)w * (size_t)c;
        for (int x = 0; x < w; x++)
            for (int i = 0; i < c; i++)
                planes[i][(size_t)y * (size_t)w + (size_t)x] =
                    src[(size_t)x * (size_t)c + (size_t)i];
    }
    *width = w, *height = h, *nch = c;
    r = EAW_OK;
done:
    if (r != EAW_OK)
        for (int i = 0; i < 3; i++) {
            free(planes[i]);
            planes[i] = NULL;
        }
    free(rows);
    fclose(f);
    return r;
}

eaw_result eaw_pfm_write(const char *path, int width, int height, int nch,
                         const float *const planes[], char *err, size_t errlen)
{
    if (width < 1 || height < 1 || (nch != 1 && nch != 3) || !planes) {
        set_err(err, errlen, "PFM: bad image size or channel count%s", "");
        return EAW_ERR_ARG;
    }
    char tmp[4096];
    if (eaw_image_tmp_path(path, tmp, sizeof tmp) != EAW_OK) {
        set_err(err, errlen, "the output path is too long%s", "");
        return EAW_ERR_ARG;
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    FILE *f = fd >= 0 ? fdopen(fd, "wb") : NULL;
    if (!f) {
        set_err(err, errlen, "cannot create the output file: %s", strerror(errno));
        if (fd >= 0) close(fd);
        return EAW_ERR_IO;
    }
    size_t rowlen = (size_t)width * (size_t)nch;
    float *row = malloc(rowlen * sizeof(float));
    int ok = row && fprintf(f, "%s\n%d %d\n%s\n", nch == 3 ? "PF" : "Pf", width, height,
                            host_little_endian() ? "-1.0" : "1.0") > 0;
    for (int y = height - 1; ok && y >= 0; y--) {
        for (int x = 0; x < width; x++)
            for (int i = 0; i < nch; i++)
                row[(size_t)x * (size_t)nch + (size_t)i] =
                    planes[i][(size_t)y * (size_t)width + (size_t)x];
        ok = fwrite(row, sizeof(float), rowlen, f) == rowlen;
    }
    free(row);
    int e = errno;
    if (fflush(f) != 0 || fsync(fileno(f)) != 0) ok = 0, e = errno;
    if (fclose(f) != 0 && ok) ok = 0, e = errno;
    if (ok && rename(tmp, path) != 0) ok = 0, e = errno;
    if (!ok) {
        unlink(tmp);
        set_err(err, errlen, "cannot write the PFM: %s", strerror(e ? e : EIO));
        return EAW_ERR_IO;
    }
    eaw_sync_dir_of(path);
    return EAW_OK;
}
