/* exrio.c: OpenEXR reading and writing through OpenEXRCore (the only file that includes openexr.h).
 */
#include "exrio_imf.h"
#include "exrio_internal.h"
#include "imageio.h"
#include "planes.h"

#include <openexr.h>

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <omp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The file behind a context: our own pread/pwrite stream, so that failures keep their errno,
 * and the last message OpenEXRCore reported, so that nothing goes to stderr. */
typedef struct stream {
    int fd;
    int64_t size;
    int io_errno; /* first failed read/write */
    char msg[256];
} stream;

/* What eaw_exr.ctx points to. */
typedef struct reader {
    exr_context_t ctx;
    stream st;
} reader;

#define EXR_MAGIC 20000630 /* OpenEXR file layout: first 4 bytes, little-endian */

void eaw_exr_set_err(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || errlen == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    for (char *c = err; *c; c++)
        if (*c == '\n' || *c == '\r') *c = ' ';
}

#define set_err eaw_exr_set_err

/* Sets the one-line reason and returns the result: for early refusals. */
#define REFUSE(code, ...)                                                                          \
    do {                                                                                           \
        set_err(err, errlen, __VA_ARGS__);                                                         \
        return code;                                                                               \
    } while (0)

/* The library's message made to fit ours: one line, lower-case start. */
static const char *lib_msg(stream *st, exr_result_t rv)
{
    if (!st->msg[0]) snprintf(st->msg, sizeof st->msg, "%s", exr_get_default_error_message(rv));
    for (char *c = st->msg; *c; c++)
        if (*c == '\n' || *c == '\r') *c = ' ';
    if (st->msg[0] >= 'A' && st->msg[0] <= 'Z' && !(st->msg[1] >= 'A' && st->msg[1] <= 'Z'))
        st->msg[0] = (char)(st->msg[0] - 'A' + 'a');
    return st->msg;
}

static void on_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    void *ud = NULL;
    if (exr_get_user_data(ctxt, &ud) != EXR_ERR_SUCCESS || !ud) return;
    stream *st = ud;
#pragma omp critical(eaw_exr_msg)
    {
        /* The first message of an operation is the cause; later ones are consequences. */
        if (!st->msg[0])
            snprintf(st->msg, sizeof st->msg, "%s",
                     msg ? msg : exr_get_default_error_message(code));
    }
}

/* pread/pwrite until done, end of file or error; the first errno is kept for the message. */
static int64_t xfer(stream *st, void *buf, uint64_t sz, uint64_t off, int wr)
{
    uint64_t done = 0;
    while (done < sz) {
        size_t n = (size_t)(sz - done);
        off_t at = (off_t)(off + done);
        ssize_t k = wr ? pwrite(st->fd, (uint8_t *)buf + done, n, at)
                       : pread(st->fd, (uint8_t *)buf + done, n, at);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0 || (k == 0 && wr)) {
            if (!st->io_errno) st->io_errno = k < 0 ? errno : ENOSPC;
            return -1;
        }
        if (k == 0) break;
        done += (uint64_t)k;
    }
    return (int64_t)done;
}

static int64_t stream_read(exr_const_context_t ctxt, void *ud, void *buf, uint64_t sz, uint64_t off,
                           exr_stream_error_func_ptr_t ecb)
{
    (void)ctxt;
    (void)ecb;
    return xfer(ud, buf, sz, off, 0);
}

static int64_t stream_write(exr_const_context_t ctxt, void *ud, const void *buf, uint64_t sz,
                            uint64_t off, exr_stream_error_func_ptr_t ecb)
{
    (void)ctxt;
    (void)ecb;
    return xfer(ud, (void *)buf, sz, off, 1);
}

static int64_t stream_size(exr_const_context_t ctxt, void *ud)
{
    (void)ctxt;
    return ((stream *)ud)->size;
}

/* An OpenEXRCore failure as our result and one-line reason: the stream's errno first. */
static eaw_result lib_fail(stream *st, exr_result_t rv, int writing, const char *what, char *err,
                           size_t errlen)
{
    if (st->io_errno)
        REFUSE(EAW_ERR_IO, "cannot %s: %s", writing ? "write" : "read", strerror(st->io_errno));
    if (rv == EXR_ERR_OUT_OF_MEMORY)
        REFUSE(EAW_ERR_NOMEM, "out of memory %s", writing ? "writing" : "reading");
    set_err(err, errlen, "%s: %s", what, lib_msg(st, rv));
    if (!writing) return EAW_ERR_FORMAT;
    return rv == EXR_ERR_INVALID_ARGUMENT || rv == EXR_ERR_ARGUMENT_OUT_OF_RANGE ? EAW_ERR_ARG
                                                                                 : EAW_ERR_IO;
}

static exr_context_initializer_t initializer(stream *st)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = on_error;
    init.user_data = st;
    init.read_fn = stream_read;
    init.size_fn = stream_size;
    init.write_fn = stream_write;
    return init;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* ---------------------------------------------------------------- reading */

static int has_attr(exr_const_context_t ctx, int part, const char *name)
{
    const exr_attribute_t *a = NULL;
    return exr_get_attribute_by_name(ctx, part, name, &a) == EXR_ERR_SUCCESS && a;
}

/* Checks one part's header; fills its size figures without allocating. */
static eaw_result check_part(exr_const_context_t ctx, stream *st, int i, int nparts, int64_t *w,
                             int64_t *h, int *nch, char *err, size_t errlen)
{
    exr_storage_t storage;
    exr_result_t rv = exr_get_storage(ctx, i, &storage);
    if (rv != EXR_ERR_SUCCESS) REFUSE(EAW_ERR_FORMAT, "corrupt header: %s", lib_msg(st, rv));
    if (storage == EXR_STORAGE_DEEP_SCANLINE || storage == EXR_STORAGE_DEEP_TILED)
        REFUSE(EAW_ERR_UNSUPPORTED, "part %d holds deep data, which is not supported", i);
    if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
        REFUSE(EAW_ERR_FORMAT, "part %d has an unknown storage type", i);
    if (has_attr(ctx, i, "multiView")) {
        set_err(err, errlen,
                "multi-view file (multiView attribute), which is not supported; split the views "
                "into separate files");
        return EAW_ERR_UNSUPPORTED;
    }
    if (has_attr(ctx, i, "view")) {
        set_err(err, errlen,
                "multi-view file (%s has a view attribute), which is not supported; split the "
                "views into separate files",
                nparts > 1 ? "a part" : "the image");
        return EAW_ERR_UNSUPPORTED;
    }
    exr_attr_box2i_t dw;
    const exr_attr_chlist_t *cl = NULL;
    if ((rv = exr_get_data_window(ctx, i, &dw)) != EXR_ERR_SUCCESS ||
        (rv = exr_get_channels(ctx, i, &cl)) != EXR_ERR_SUCCESS || !cl)
        REFUSE(EAW_ERR_FORMAT, "corrupt header: %s", lib_msg(st, rv));
    *w = (int64_t)dw.max.x - dw.min.x + 1;
    *h = (int64_t)dw.max.y - dw.min.y + 1;
    if (*w < 1 || *h < 1)
        REFUSE(EAW_ERR_FORMAT, "corrupt header: empty or inverted data window in part %d", i);
    if (*w > INT_MAX || *h > INT_MAX)
        REFUSE(EAW_ERR_LIMIT, "data window %lldx%lld is too large", (long long)*w, (long long)*h);
    for (int c = 0; c < cl->num_channels; c++) {
        const exr_attr_chlist_entry_t *e = &cl->entries[c];
        if (e->x_sampling != 1 || e->y_sampling != 1) {
            set_err(err, errlen,
                    "channel '%s' is subsampled (x/y sampling %d/%d), which is not supported",
                    e->name.str, e->x_sampling, e->y_sampling);
            return EAW_ERR_UNSUPPORTED;
        }
        if (e->pixel_type != EXR_PIXEL_UINT && e->pixel_type != EXR_PIXEL_HALF &&
            e->pixel_type != EXR_PIXEL_FLOAT)
            REFUSE(EAW_ERR_FORMAT, "corrupt header: channel '%s' has an unknown pixel type",
                   e->name.str);
    }
    *nch = cl->num_channels;
    return EAW_OK;
}

static eaw_result fill_part(exr_const_context_t ctx, int i, eaw_part *p)
{
    const char *name = NULL;
    exr_attr_box2i_t dw, dispw;
    const exr_attr_chlist_t *cl = NULL;
    exr_storage_t storage;
    exr_compression_t comp = EXR_COMPRESSION_NONE;
    exr_get_storage(ctx, i, &storage);
    exr_get_data_window(ctx, i, &dw);
    if (exr_get_display_window(ctx, i, &dispw) != EXR_ERR_SUCCESS) dispw = dw;
    exr_get_channels(ctx, i, &cl);
    exr_get_compression(ctx, i, &comp);
    if (exr_get_name(ctx, i, &name) == EXR_ERR_SUCCESS && name) {
        p->name = dup_str(name);
        if (!p->name) return EAW_ERR_NOMEM;
    }
    p->data_window[0] = dw.min.x;
    p->data_window[1] = dw.min.y;
    p->data_window[2] = dw.max.x;
    p->data_window[3] = dw.max.y;
    p->display_window[0] = dispw.min.x;
    p->display_window[1] = dispw.min.y;
    p->display_window[2] = dispw.max.x;
    p->display_window[3] = dispw.max.y;
    p->width = dw.max.x - dw.min.x + 1;
    p->height = dw.max.y - dw.min.y + 1;
    p->tiled = storage == EXR_STORAGE_TILED;
    p->compression = (int)comp;
    p->channels = calloc((size_t)(cl->num_channels ? cl->num_channels : 1), sizeof *p->channels);
    if (!p->channels) return EAW_ERR_NOMEM;
    p->nchannels = cl->num_channels;
    for (int c = 0; c < cl->num_channels; c++) {
        const exr_attr_chlist_entry_t *e = &cl->entries[c];
        eaw_channel *ch = &p->channels[c];
        ch->name = dup_str(e->name.str);
        if (!ch->name) return EAW_ERR_NOMEM;
        ch->type = (eaw_pixel_type)e->pixel_type;
        ch->x_sampling = e->x_sampling;
        ch->y_sampling = e->y_sampling;
        ch->p_linear = e->p_linear;
    }
    return EAW_OK;
}

eaw_result eaw_exr_open(const char *path, size_t max_bytes, eaw_exr **out, char *err, size_t errlen)
{
#define FAIL(code, ...)                                                                            \
    do {                                                                                           \
        set_err(err, errlen, __VA_ARGS__);                                                         \
        res = code;                                                                                \
        goto fail;                                                                                 \
    } while (0)
    if (err && errlen) err[0] = '\0';
    if (!out) return EAW_ERR_ARG;
    *out = NULL;
    if (!path || !*path) REFUSE(EAW_ERR_ARG, "no file name given");
    reader *r = calloc(1, sizeof *r);
    eaw_exr *f = calloc(1, sizeof *f);
    if (!r || !f) {
        free(r);
        free(f);
        set_err(err, errlen, "out of memory");
        return EAW_ERR_NOMEM;
    }
    f->ctx = r;
    eaw_result res = EAW_OK;
    struct stat sb;
    if ((r->st.fd = open(path, O_RDONLY | O_CLOEXEC)) < 0 || fstat(r->st.fd, &sb) != 0)
        FAIL(EAW_ERR_IO, "cannot open: %s", strerror(errno));
    if (S_ISDIR(sb.st_mode)) FAIL(EAW_ERR_IO, "cannot read: %s", strerror(EISDIR));
    if (!S_ISREG(sb.st_mode)) FAIL(EAW_ERR_IO, "cannot read: not a regular file");
    r->st.size = (int64_t)sb.st_size;
    uint8_t mb[4];
    int64_t n = xfer(&r->st, mb, 4, 0, 0);
    if (n < 0) FAIL(EAW_ERR_IO, "cannot read: %s", strerror(r->st.io_errno));
    if (n < 4 || ((uint32_t)mb[0] | (uint32_t)mb[1] << 8 | (uint32_t)mb[2] << 16 |
                  (uint32_t)mb[3] << 24) != EXR_MAGIC)
        FAIL(EAW_ERR_FORMAT, "not an OpenEXR file (%s)",
             n < 4 ? "shorter than the magic number" : "bad magic number");
    if (!(f->path = dup_str(path))) FAIL(EAW_ERR_NOMEM, "out of memory");
    exr_context_initializer_t init = initializer(&r->st);
    init.write_fn = NULL;
    exr_result_t rv = exr_start_read(&r->ctx, path, &init);
    if (rv != EXR_ERR_SUCCESS) {
        res = lib_fail(&r->st, rv, 0, "corrupt or truncated header", err, errlen);
        goto fail;
    }
    int nparts = 0;
    if (exr_get_count(r->ctx, &nparts) != EXR_ERR_SUCCESS || nparts < 1)
        FAIL(EAW_ERR_FORMAT, "corrupt header: no parts");
    /* First pass: validate and size everything before allocating any pixel-sized memory. */
    uint64_t total = 0;
    int64_t bw = 0, bh = 0;
    for (int i = 0; i < nparts; i++) {
        int64_t w, h;
        int nch;
        res = check_part(r->ctx, &r->st, i, nparts, &w, &h, &nch, err, errlen);
        if (res != EAW_OK) goto fail;
        uint64_t bytes;
        if (__builtin_mul_overflow((uint64_t)w, (uint64_t)h, &bytes) ||
            __builtin_mul_overflow(bytes, (uint64_t)nch * 4u, &bytes) ||
            __builtin_add_overflow(total, bytes, &total))
            total = UINT64_MAX;
        if (w * h > bw * bh) bw = w, bh = h;
    }
    const double gib = 1024.0 * 1024.0 * 1024.0;
    if (max_bytes && total > max_bytes)
        FAIL(EAW_ERR_LIMIT, "data window %lldx%lld%s needs %.3g GiB, above --max-memory %.3g GiB",
             (long long)bw, (long long)bh, nparts > 1 ? " (largest part)" : "", (double)total / gib,
             (double)max_bytes / gib);
    if (total > (uint64_t)SIZE_MAX / 2)
        FAIL(EAW_ERR_LIMIT, "data window %lldx%lld is too large", (long long)bw, (long long)bh);
    if (!(f->parts = calloc((size_t)nparts, sizeof *f->parts)))
        FAIL(EAW_ERR_NOMEM, "out of memory");
    f->nparts = nparts;
    for (int i = 0; i < nparts; i++)
        if ((res = fill_part(r->ctx, i, &f->parts[i])) != EAW_OK) FAIL(res, "out of memory");
    *out = f;
    return EAW_OK;
#undef FAIL
fail:
    eaw_exr_close(f);
    return res;
}

/* Per-thread state of the libdeflate zip path (exrio_zip.c). */
typedef struct zip_state {
    void *coder;
    unsigned char *scratch;
    size_t cap;
    size_t *ranges; /* of the unpacked chunk that channels with a decode_to_ptr occupy */
    size_t rcap;    /* ranges has room for rcap ranges */
} zip_state;

static int grow(zip_state *z, size_t n)
{
    if (n <= z->cap) return 1;
    unsigned char *b = realloc(z->scratch, n);
    if (!b) return 0;
    z->scratch = b;
    z->cap = n;
    return 1;
}

/* The byte ranges of an unpacked chunk of n bytes that the channels to decode occupy: line by
 * line, each channel's width * bytes in the part's channel order (the EXR chunk layout;
 * subsampled parts are refused at open). -1: every byte is wanted (or the layout is not that
 * simple), so undo all; -2: out of memory. */
static int wanted_ranges(const exr_decode_pipeline_t *d, zip_state *z, size_t n)
{
    size_t line = 0;
    int skip = 0, lines = d->chunk.height;
    for (int c = 0; c < d->channel_count; c++) {
        const exr_coding_channel_info_t *cc = &d->channels[c];
        if (cc->height != lines || cc->width != d->chunk.width) return -1;
        line += (size_t)cc->width * (size_t)cc->bytes_per_element;
        skip |= cc->decode_to_ptr == NULL;
    }
    if (!skip || lines < 1 || line * (size_t)lines != n) return -1;
    size_t need = (size_t)lines * (size_t)d->channel_count;
    if (need > z->rcap) {
        size_t *r = realloc(z->ranges, need * 2 * sizeof *r);
        if (!r) return -2;
        z->ranges = r;
        z->rcap = need;
    }
    int k = 0;
    size_t off = 0;
    for (int y = 0; y < lines; y++)
        for (int c = 0; c < d->channel_count; c++) {
            size_t bytes = (size_t)d->channels[c].width * (size_t)d->channels[c].bytes_per_element;
            if (d->channels[c].decode_to_ptr) {
                if (k && z->ranges[2 * k - 1] == off)
                    z->ranges[2 * k - 1] += bytes; /* adjacent: one range */
                else
                    z->ranges[2 * k] = off, z->ranges[2 * k + 1] = off + bytes, k++;
            }
            off += bytes;
        }
    return k;
}

/* decompress_fn of the decode pipeline for ZIP/ZIPS parts: exr_decoding_run has read the
 * chunk into packed_buffer and sized unpacked_buffer (or aliased it, for a chunk stored raw).
 * Inflating needs the whole stream; the predictor is undone only where a wanted channel lies
 * (the unpacker skips channels without a decode_to_ptr). */
static exr_result_t zip_decompress(exr_decode_pipeline_t *d)
{
    zip_state *z = d->decoding_user_data;
    size_t pk = (size_t)d->chunk.packed_size, n = (size_t)d->chunk.unpacked_size;
    if (pk == 0) return EXR_ERR_SUCCESS;
    if (pk == n) {
        if (d->unpacked_buffer != d->packed_buffer) memcpy(d->unpacked_buffer, d->packed_buffer, n);
        return EXR_ERR_SUCCESS;
    }
    if (!grow(z, n)) return EXR_ERR_OUT_OF_MEMORY;
    int nr = wanted_ranges(d, z, n);
    if (nr == -2) return EXR_ERR_OUT_OF_MEMORY;
    return eaw_zip_undo_ranges(z->coder, d->packed_buffer, pk, d->unpacked_buffer, n, z->scratch,
                               nr >= 0 ? z->ranges : NULL, nr >= 0 ? nr : 0) == EAW_OK
               ? EXR_ERR_SUCCESS
               : EXR_ERR_CORRUPT_CHUNK;
}

/* Decodes the chunks of one part into the planes of the channels flagged in want.
 * OpenEXRCore 3.1.5 picks specialised unpackers for parts of 3 or 4 channels when every
 * channel it fills is HALF decoded to FLOAT with one pixel stride; they assume every channel is
 * filled and crash (SIGSEGV, DESIGN) on decode_to_ptr == NULL, e.g. POV-Ray's R,G,B with one
 * channel asked for, or R,G,B half + Z float asking for R only. In 3- and 4-channel parts,
 * channel 0 is therefore decoded with a pixel stride of 8 into a scratch buffer (then copied)
 * and unwanted channels into scratch, which always selects the generic unpacker. */
static eaw_result decode_part(reader *r, int pi, eaw_part *p, const unsigned char *want, char *err,
                              size_t errlen)
{
    exr_context_t ctx = r->ctx;
    exr_storage_t storage;
    exr_get_storage(ctx, pi, &storage);
    int tiled = storage == EXR_STORAGE_TILED;
    int lpc = 1, tw = 0, th = 0, ntx = 1, nty = 1;
    long nchunks;
    exr_result_t rv;
    if (tiled) {
        if ((rv = exr_get_tile_sizes(ctx, pi, 0, 0, &tw, &th)) != EXR_ERR_SUCCESS || tw < 1 ||
            th < 1)
            REFUSE(EAW_ERR_FORMAT, "corrupt header: bad tile description");
        ntx = (int)(((int64_t)p->width + tw - 1) / tw);
        nty = (int)(((int64_t)p->height + th - 1) / th);
        nchunks = (long)ntx * nty;
    } else {
        if (exr_get_scanlines_per_chunk(ctx, pi, &lpc) != EXR_ERR_SUCCESS || lpc < 1)
            REFUSE(EAW_ERR_FORMAT, "corrupt header: bad scanlines per chunk");
        nchunks = (long)(((int64_t)p->height + lpc - 1) / lpc);
    }
    int special = p->nchannels == 3 || p->nchannels == 4;
    int zip = (p->compression == EXR_COMPRESSION_ZIP || p->compression == EXR_COMPRESSION_ZIPS) &&
              eaw_zip_available();
    size_t chunk_px = tiled ? (size_t)tw * (size_t)th : (size_t)lpc * (size_t)p->width;
    const size_t W = (size_t)p->width;
    int failed = 0;
    eaw_result res = EAW_OK;
    r->st.msg[0] = '\0';

#pragma omp parallel
    {
        exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
        int inited = 0;
        float *scratch0 = NULL, *scratchu = NULL;
        zip_state z = {0};
        if (zip && !(z.coder = eaw_zip_decoder_new())) {
#pragma omp atomic write
            failed = 1;
        }
        if (special) {
            scratch0 = malloc(chunk_px * 2 * sizeof(float));
            scratchu = malloc(chunk_px * sizeof(float));
            if (!scratch0 || !scratchu) {
#pragma omp atomic write
                failed = 1;
            }
        }
#pragma omp for schedule(dynamic, 1)
        for (long k = 0; k < nchunks; k++) {
            int stop;
#pragma omp atomic read
            stop = failed;
            if (stop) continue;
            exr_chunk_info_t ci;
            size_t x0, y0;
            if (tiled) {
                int tx = (int)(k % ntx), ty = (int)(k / ntx);
                rv = exr_read_tile_chunk_info(ctx, pi, tx, ty, 0, 0, &ci);
                x0 = (size_t)tx * (size_t)tw;
                y0 = (size_t)ty * (size_t)th;
            } else {
                rv = exr_read_scanline_chunk_info(ctx, pi, p->data_window[1] + (int)(k * lpc), &ci);
                x0 = 0;
                y0 = (size_t)k * (size_t)lpc;
            }
            if (rv == EXR_ERR_SUCCESS) {
                if (!inited) {
                    rv = exr_decoding_initialize(ctx, pi, &ci, &dec);
                    inited = rv == EXR_ERR_SUCCESS;
                } else {
                    rv = exr_decoding_update(ctx, pi, &ci, &dec);
                }
            }
            /* never trust a chunk to stay inside the planes and scratch buffers */
            if (rv == EXR_ERR_SUCCESS &&
                (ci.width < 1 || ci.height < 1 || (size_t)ci.width * (size_t)ci.height > chunk_px ||
                 x0 + (size_t)ci.width > W || y0 + (size_t)ci.height > (size_t)p->height))
                rv = EXR_ERR_CORRUPT_CHUNK;
            if (rv == EXR_ERR_SUCCESS) {
                for (int c = 0; c < dec.channel_count && c < p->nchannels; c++) {
                    exr_coding_channel_info_t *cc = &dec.channels[c];
                    eaw_channel *ch = &p->channels[c];
                    cc->user_bytes_per_element = 4;
                    cc->user_data_type =
                        ch->type == EAW_PIXEL_UINT ? EXR_PIXEL_UINT : EXR_PIXEL_FLOAT;
                    if (special && c == 0) {
                        cc->decode_to_ptr = (uint8_t *)scratch0;
                        cc->user_pixel_stride = 8;
                        cc->user_line_stride = 8 * ci.width;
                    } else if (want[c]) {
                        void *plane =
                            ch->type == EAW_PIXEL_UINT ? (void *)ch->udata : (void *)ch->data;
                        cc->decode_to_ptr = (uint8_t *)plane + 4 * (y0 * W + x0);
                        cc->user_pixel_stride = 4;
                        cc->user_line_stride = (int32_t)(4 * W);
                    } else if (special) {
                        cc->decode_to_ptr = (uint8_t *)scratchu;
                        cc->user_pixel_stride = 4;
                        cc->user_line_stride = 4 * ci.width;
                    } else {
                        cc->decode_to_ptr = NULL;
                    }
                }
                /* Every chunk: a chunk stored uncompressed picks a different read path. */
                rv = exr_decoding_choose_default_routines(ctx, pi, &dec);
                if (rv == EXR_ERR_SUCCESS && zip && dec.decompress_fn) {
                    dec.decompress_fn = zip_decompress;
                    dec.decoding_user_data = &z;
                }
            }
            if (rv == EXR_ERR_SUCCESS) rv = exr_decoding_run(ctx, pi, &dec);
            if (rv == EXR_ERR_SUCCESS && special && want[0]) {
                /* 4-byte values of either type, copied as bits */
                uint32_t *dst = p->channels[0].type == EAW_PIXEL_UINT
                                    ? p->channels[0].udata
                                    : (uint32_t *)(void *)p->channels[0].data;
                const uint32_t *src = (const uint32_t *)(void *)scratch0;
                for (int y = 0; y < ci.height; y++)
                    for (int x = 0; x < ci.width; x++)
                        dst[(y0 + (size_t)y) * W + x0 + (size_t)x] =
                            src[2 * ((size_t)y * (size_t)ci.width + (size_t)x)];
            }
            if (rv != EXR_ERR_SUCCESS) {
#pragma omp critical(eaw_exr_fail)
                {
                    if (!failed) {
                        char what[64];
                        snprintf(what, sizeof what, "corrupt or truncated data in part %d", pi);
                        /* OpenEXRCore 3.1.5 answers some corrupt PIZ chunks (bitmap range
                         * minNonZero > maxNonZero) with OUT_OF_MEMORY; a chunk's buffers are
                         * small next to the planes already allocated: it is corruption
                         * (tests/bad-input corrupt_piz.exr). */
                        if (rv == EXR_ERR_OUT_OF_MEMORY) rv = EXR_ERR_CORRUPT_CHUNK;
                        res = lib_fail(&r->st, rv, 0, what, err, errlen);
                    }
#pragma omp atomic write
                    failed = 1;
                }
            }
        }
        if (inited) exr_decoding_destroy(ctx, &dec);
        free(scratch0);
        free(scratchu);
        eaw_zip_decoder_free(z.coder);
        free(z.scratch);
        free(z.ranges);
    }
    if (failed && res == EAW_OK) {
        set_err(err, errlen, "out of memory decoding");
        res = EAW_ERR_NOMEM;
    }
    return res;
}

/* OpenEXRCore 3.1 cannot decompress DWAA/DWAB ("not yet implemented in C"): such parts go
 * through the C++ library of the same OpenEXR release. */
static eaw_result decode_part_imf(eaw_exr *f, int pi, const unsigned char *want, char *err,
                                  size_t errlen)
{
    eaw_part *p = &f->parts[pi];
    size_t n = (size_t)(p->nchannels ? p->nchannels : 1);
    const char **names = malloc(n * sizeof *names);
    int *is_uint = malloc(n * sizeof *is_uint);
    void **planes = malloc(n * sizeof *planes);
    eaw_result res = EAW_ERR_NOMEM;
    uint64_t tile_bytes = 0, part_bytes = 0;
    if (p->tiled) {
        /* The C++ TiledInputFile allocates whole-tile buffers from the tile description, which
         * OpenEXRCore does not clip to the data window for us here: an 850-byte DWAA file
         * claiming 10000x10000 tiles of a 4x4 image asked for 600 MB (found by fuzz_exr). A
         * tile is refused when it alone is larger than both the image and 16 MiB. */
        uint32_t tx = 0, ty = 0;
        uint64_t bpp = 0;
        for (int c = 0; c < p->nchannels; c++)
            bpp += p->channels[c].type == EAW_PIXEL_HALF ? 2u : 4u;
        if (exr_get_tile_descriptor(((reader *)f->ctx)->ctx, pi, &tx, &ty, NULL, NULL) ==
            EXR_ERR_SUCCESS)
            tile_bytes = (uint64_t)tx * ty * bpp;
        part_bytes = (uint64_t)p->width * (uint64_t)p->height * bpp;
    }
    if (!eaw_exr_header_fits_file(((reader *)f->ctx)->st.fd, ((reader *)f->ctx)->st.size)) {
        set_err(err, errlen,
                "corrupt header: an attribute runs past the end of the file, repeats, "
                "or does not have its type's size");
        res = EAW_ERR_FORMAT;
    } else if (tile_bytes > part_bytes && tile_bytes > (16u << 20)) {
        set_err(err, errlen,
                "corrupt header: DWA tiles of %.3g MiB each for a %dx%d image (tile size larger "
                "than the data window)",
                (double)tile_bytes / (1024.0 * 1024.0), p->width, p->height);
        res = EAW_ERR_FORMAT;
    } else if (names && is_uint && planes) {
        for (int c = 0; c < p->nchannels; c++) {
            eaw_channel *ch = &p->channels[c];
            names[c] = ch->name;
            is_uint[c] = ch->type == EAW_PIXEL_UINT;
            planes[c] = !want[c] ? NULL : is_uint[c] ? (void *)ch->udata : (void *)ch->data;
        }
        res = (eaw_result)eaw_imf_decode_part(f->path, pi, p->nchannels, names, is_uint, planes,
                                              p->data_window[0], p->data_window[1], p->width,
                                              p->height, omp_get_max_threads(), err, errlen);
    } else {
        set_err(err, errlen, "out of memory");
    }
    free(names);
    free(is_uint);
    free(planes);
    return res;
}

eaw_result eaw_exr_load(eaw_exr *f, int part, const char *const *names, int nnames, char *err,
                        size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (!f || part < 0 || part >= f->nparts || (names && nnames < 0))
        REFUSE(EAW_ERR_ARG, "invalid arguments to the EXR loader");
    reader *r = f->ctx;
    eaw_part *p = &f->parts[part];
    unsigned char *want = calloc((size_t)(p->nchannels ? p->nchannels : 1), 1);
    if (!want) REFUSE(EAW_ERR_NOMEM, "out of memory");
    if (!names) {
        memset(want, 1, (size_t)p->nchannels);
    } else {
        for (int i = 0; i < nnames; i++) {
            int c = eaw_exr_find(p, names[i]);
            if (c < 0) {
                set_err(err, errlen, "no channel '%s' in %s%s", names[i],
                        p->name ? "part " : "the file", p->name ? p->name : "");
                free(want);
                return EAW_ERR_CHANNELS;
            }
            want[c] = 1;
        }
    }
    int any = 0;
    size_t n = (size_t)p->width * (size_t)p->height;
    eaw_result res = EAW_OK;
    for (int c = 0; c < p->nchannels; c++) {
        eaw_channel *ch = &p->channels[c];
        if (!want[c]) continue;
        if (ch->data || ch->udata) {
            want[c] = 0;
            continue;
        }
        if (ch->type == EAW_PIXEL_UINT)
            ch->udata = eaw_alloc_planes(n * sizeof(uint32_t), NULL);
        else
            ch->data = eaw_alloc_planes(n * sizeof(float), NULL);
        if (!ch->data && !ch->udata) {
            res = EAW_ERR_NOMEM;
            set_err(err, errlen, "out of memory for channel '%s'", ch->name);
            break;
        }
        any = 1;
    }
    if (res == EAW_OK && any && !r) {
        /* An in-memory image (imageio.c, ctx NULL) has every channel decoded already. */
        set_err(err, errlen, "channel data missing in an image that has no file to decode");
        res = EAW_ERR_ARG;
    } else if (res == EAW_OK && any) {
        if (p->compression == EXR_COMPRESSION_DWAA || p->compression == EXR_COMPRESSION_DWAB)
            res = decode_part_imf(f, part, want, err, errlen);
        else
            res = decode_part(r, part, p, want, err, errlen);
    }
    if (res != EAW_OK) {
        for (int c = 0; c < p->nchannels; c++) {
            if (!want[c]) continue;
            free(p->channels[c].data);
            free(p->channels[c].udata);
            p->channels[c].data = NULL;
            p->channels[c].udata = NULL;
        }
    }
    free(want);
    return res;
}

void eaw_exr_close(eaw_exr *f)
{
    if (!f) return;
    reader *r = f->ctx;
    if (r) {
        if (r->ctx) exr_finish(&r->ctx);
        if (r->st.fd >= 0) close(r->st.fd);
        free(r);
    }
    for (int i = 0; i < f->nparts; i++)
        eaw_part_free(&f->parts[i]);
    free(f->parts);
    free(f->path);
    free(f);
}

/* ---------------------------------------------------------------- writing */

void eaw_write_options_default(eaw_write_options *o)
{
    if (!o) return;
    o->compression = EXR_COMPRESSION_ZIP;
    o->half = 0;
    o->threads = 0;
    o->zip_level = 0;
}

/* Attributes the writer sets itself or that describe the source's storage, not the image. */
static int attr_not_copied(const char *name, int out_compression)
{
    static const char *const skip[] = {
        "channels",
        "compression",
        "dataWindow",
        "displayWindow",
        "lineOrder",
        "pixelAspectRatio",
        "screenWindowCenter",
        "screenWindowWidth",
        "tiles",
        "chunkCount",
        "type",
        "name",
        "version",
        "maxSamplesPerPixel",
        "view",
        "multiView",
        "preview",
    };
    for (size_t i = 0; i < sizeof skip / sizeof skip[0]; i++)
        if (strcmp(name, skip[i]) == 0) return 1;
    if (strcmp(name, "dwaCompressionLevel") == 0)
        return out_compression != EXR_COMPRESSION_DWAA && out_compression != EXR_COMPRESSION_DWAB;
    return 0;
}

static exr_result_t copy_attr(exr_context_t ctx, int pi, const exr_attribute_t *a)
{
    const char *n = a->name;
#define COPY(T, FN, V)                                                                             \
    case T:                                                                                        \
        return FN(ctx, pi, n, V)
    switch (a->type) {
        COPY(EXR_ATTR_BOX2I, exr_attr_set_box2i, a->box2i);
        COPY(EXR_ATTR_BOX2F, exr_attr_set_box2f, a->box2f);
        COPY(EXR_ATTR_CHROMATICITIES, exr_attr_set_chromaticities, a->chromaticities);
        COPY(EXR_ATTR_DOUBLE, exr_attr_set_double, a->d);
        COPY(EXR_ATTR_ENVMAP, exr_attr_set_envmap, (exr_envmap_t)a->uc);
        COPY(EXR_ATTR_FLOAT, exr_attr_set_float, a->f);
        COPY(EXR_ATTR_INT, exr_attr_set_int, a->i);
        COPY(EXR_ATTR_KEYCODE, exr_attr_set_keycode, a->keycode);
        COPY(EXR_ATTR_M33F, exr_attr_set_m33f, a->m33f);
        COPY(EXR_ATTR_M33D, exr_attr_set_m33d, a->m33d);
        COPY(EXR_ATTR_M44F, exr_attr_set_m44f, a->m44f);
        COPY(EXR_ATTR_M44D, exr_attr_set_m44d, a->m44d);
        COPY(EXR_ATTR_RATIONAL, exr_attr_set_rational, a->rational);
        COPY(EXR_ATTR_STRING, exr_attr_set_string, a->string->str ? a->string->str : "");
        COPY(EXR_ATTR_TIMECODE, exr_attr_set_timecode, a->timecode);
        COPY(EXR_ATTR_V2I, exr_attr_set_v2i, a->v2i);
        COPY(EXR_ATTR_V2F, exr_attr_set_v2f, a->v2f);
        COPY(EXR_ATTR_V2D, exr_attr_set_v2d, a->v2d);
        COPY(EXR_ATTR_V3I, exr_attr_set_v3i, a->v3i);
        COPY(EXR_ATTR_V3F, exr_attr_set_v3f, a->v3f);
        COPY(EXR_ATTR_V3D, exr_attr_set_v3d, a->v3d);
#undef COPY
    case EXR_ATTR_FLOAT_VECTOR:
        return exr_attr_set_float_vector(ctx, pi, n, a->floatvector->length, a->floatvector->arr);
    case EXR_ATTR_STRING_VECTOR: {
        int32_t ns = a->stringvector->n_strings;
        const char **sv = malloc(sizeof(char *) * (size_t)(ns > 0 ? ns : 1));
        if (!sv) return EXR_ERR_OUT_OF_MEMORY;
        for (int32_t s = 0; s < ns; s++)
            sv[s] = a->stringvector->strings[s].str ? a->stringvector->strings[s].str : "";
        exr_result_t rv = exr_attr_set_string_vector(ctx, pi, n, ns, sv);
        free(sv);
        return rv;
    }
    case EXR_ATTR_OPAQUE:
        if (a->opaque && a->opaque->packed_data && a->opaque->size > 0)
            return exr_attr_set_user(ctx, pi, n, a->type_name, a->opaque->size,
                                     a->opaque->packed_data);
        return EXR_ERR_SUCCESS;
    default: /* chlist, compression, lineorder, tiledesc, preview: storage, not image */
        return EXR_ERR_SUCCESS;
    }
}

static exr_result_t copy_attrs(exr_context_t ctx, int pi, exr_const_context_t sctx, int spi,
                               int compression)
{
    int32_t na = 0;
    exr_result_t rv = exr_get_attribute_count(sctx, spi, &na);
    if (rv != EXR_ERR_SUCCESS) return rv;
    for (int32_t i = 0; i < na; i++) {
        const exr_attribute_t *a = NULL, *have = NULL;
        if (exr_get_attribute_by_index(sctx, spi, EXR_ATTR_LIST_FILE_ORDER, i, &a) !=
                EXR_ERR_SUCCESS ||
            !a)
            continue;
        if (attr_not_copied(a->name, compression)) continue;
        if (exr_get_attribute_by_name(ctx, pi, a->name, &have) == EXR_ERR_SUCCESS && have)
            continue; /* set already: ours win */
        rv = copy_attr(ctx, pi, a);
        if (rv != EXR_ERR_SUCCESS) return rv;
    }
    return EXR_ERR_SUCCESS;
}

/* A compressed chunk that is ready before the chunks above it are written. */
typedef struct pending_chunk {
    void *buf; /* malloc'd copy of the chunk's bytes */
    uint64_t bytes;
    int y;
} pending_chunk;

/* Chunks compress in parallel, each thread with its own pipeline, and are written in order:
 * OpenEXRCore writes INCREASING_Y chunks only in sequence (DESIGN). No thread waits for its
 * turn (an ordered loop spun ~25 % of the write's CPU away, and stalled on any preemption):
 * the thread that finishes the next chunk to write writes it and every later one that is ready;
 * a chunk finished early is copied aside for it. */
static exr_result_t encode_part(exr_context_t ctx, int pi, const eaw_part *p, int nthreads,
                                int compression, int zip_level)
{
    int zip = (compression == EXR_COMPRESSION_ZIP || compression == EXR_COMPRESSION_ZIPS) &&
              eaw_zip_available();
    const exr_attr_chlist_t *cl = NULL;
    exr_result_t rv = exr_get_channels(ctx, pi, &cl);
    if (rv != EXR_ERR_SUCCESS) return rv;
    int32_t lpc = 1;
    if ((rv = exr_get_scanlines_per_chunk(ctx, pi, &lpc)) != EXR_ERR_SUCCESS) return rv;
    int *map = malloc(sizeof(int) * (size_t)cl->num_channels);
    if (!map) return EXR_ERR_OUT_OF_MEMORY;
    for (int c = 0; c < cl->num_channels; c++) {
        map[c] = eaw_exr_find(p, cl->entries[c].name.str);
        if (map[c] < 0) {
            free(map);
            return EXR_ERR_INVALID_ARGUMENT;
        }
    }
    long nchunks = (long)(((int64_t)p->height + lpc - 1) / lpc);
    const size_t W = (size_t)p->width;
    exr_result_t first = EXR_ERR_SUCCESS;
    int failed = 0;
    long next = 0; /* the next chunk to write */
    pending_chunk *pend = calloc((size_t)(nchunks > 0 ? nchunks : 1), sizeof *pend);
    if (!pend) {
        free(map);
        return EXR_ERR_OUT_OF_MEMORY;
    }

#pragma omp parallel num_threads(nthreads)
    {
        exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
        int inited = 0;
        zip_state z = {0};
        unsigned char *zout = NULL;
        size_t zcap = 0;
        if (zip && !(z.coder = eaw_zip_encoder_new(zip_level))) {
#pragma omp critical(eaw_exr_encode_fail)
            first = EXR_ERR_OUT_OF_MEMORY;
#pragma omp atomic write
            failed = 1;
        }
#pragma omp for schedule(dynamic, 1)
        for (long k = 0; k < nchunks; k++) {
            exr_result_t lrv = EXR_ERR_SUCCESS;
            exr_chunk_info_t ci = {0};
            const void *wbuf = NULL;
            uint64_t wbytes = 0;
            int stop;
#pragma omp atomic read
            stop = failed;
            if (!stop) {
                lrv =
                    exr_write_scanline_chunk_info(ctx, pi, p->data_window[1] + (int)(k * lpc), &ci);
                if (lrv == EXR_ERR_SUCCESS) {
                    if (!inited) {
                        lrv = exr_encoding_initialize(ctx, pi, &ci, &enc);
                        inited = lrv == EXR_ERR_SUCCESS;
                    } else {
                        lrv = exr_encoding_update(ctx, pi, &ci, &enc);
                    }
                }
                if (lrv == EXR_ERR_SUCCESS) {
                    size_t y0 = (size_t)k * (size_t)lpc;
                    for (int c = 0; c < enc.channel_count; c++) {
                        exr_coding_channel_info_t *cc = &enc.channels[c];
                        const eaw_channel *ch = &p->channels[map[c]];
                        const void *plane = ch->type == EAW_PIXEL_UINT ? (const void *)ch->udata
                                                                       : (const void *)ch->data;
                        cc->encode_from_ptr = (const uint8_t *)plane + 4 * y0 * W;
                        cc->user_bytes_per_element = 4;
                        cc->user_data_type =
                            ch->type == EAW_PIXEL_UINT ? EXR_PIXEL_UINT : EXR_PIXEL_FLOAT;
                        cc->user_pixel_stride = 4;
                        cc->user_line_stride = (int32_t)(4 * W);
                    }
                    lrv = exr_encoding_choose_default_routines(ctx, pi, &enc);
                }
                if (lrv == EXR_ERR_SUCCESS) {
                    /* Compress only; the ordered section below writes. With libdeflate the
                     * pipeline only packs (no compress_fn: compressed_buffer is the packed
                     * bytes) and the chunk is deflated here. */
                    enc.yield_until_ready_fn = NULL;
                    enc.write_fn = NULL;
                    if (zip) enc.compress_fn = NULL;
                    lrv = exr_encoding_run(ctx, pi, &enc);
                }
                wbuf = enc.compressed_buffer;
                wbytes = enc.compressed_bytes;
                if (lrv == EXR_ERR_SUCCESS && zip && enc.packed_bytes > 0) {
                    size_t n = (size_t)enc.packed_bytes, need = eaw_zip_bound(z.coder, n), got = 0;
                    if (need > zcap) {
                        free(zout);
                        zcap = 0;
                        if ((zout = malloc(need))) zcap = need;
                    }
                    if (!zout || !grow(&z, n)) {
                        lrv = EXR_ERR_OUT_OF_MEMORY;
                    } else if (eaw_zip_apply(z.coder, enc.packed_buffer, n, zout, zcap, &got,
                                             z.scratch) != EAW_OK) {
                        lrv = EXR_ERR_OUT_OF_MEMORY;
                    } else if (got < n) { /* else stored raw, as the format requires */
                        wbuf = zout;
                        wbytes = got;
                    }
                }
            }
#pragma omp critical(eaw_exr_encode_write)
            {
#pragma omp atomic read
                stop = failed;
                if (stop) {
                    /* nothing more is written */
                } else if (lrv == EXR_ERR_SUCCESS && k == next) {
                    lrv = exr_write_scanline_chunk(ctx, pi, ci.start_y, wbuf, wbytes);
                    for (next++; lrv == EXR_ERR_SUCCESS && next < nchunks && pend[next].buf;
                         next++) {
                        lrv = exr_write_scanline_chunk(ctx, pi, pend[next].y, pend[next].buf,
                                                       pend[next].bytes);
                        free(pend[next].buf);
                        pend[next].buf = NULL;
                    }
                } else if (lrv == EXR_ERR_SUCCESS) {
                    pend[k].buf = malloc(wbytes ? (size_t)wbytes : 1);
                    if (pend[k].buf) {
                        memcpy(pend[k].buf, wbuf, (size_t)wbytes);
                        pend[k].bytes = wbytes;
                        pend[k].y = ci.start_y;
                    } else {
                        lrv = EXR_ERR_OUT_OF_MEMORY;
                    }
                }
                if (!stop && lrv != EXR_ERR_SUCCESS) {
                    first = lrv;
#pragma omp atomic write
                    failed = 1;
                }
            }
        }
        if (inited) exr_encoding_destroy(ctx, &enc);
        eaw_zip_encoder_free(z.coder);
        free(z.scratch);
        free(zout);
    }
    for (long k = 0; k < nchunks; k++) /* left by a failure */
        free(pend[k].buf);
    free(pend);
    free(map);
    if (first == EXR_ERR_SUCCESS && next != nchunks) first = EXR_ERR_UNKNOWN;
    return first;
}

eaw_result eaw_exr_write(const char *path, const eaw_part *parts, int nparts, const eaw_exr *src,
                         const eaw_write_options *opts, const eaw_attr *attrs, int nattrs,
                         char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    eaw_write_options o;
    eaw_write_options_default(&o);
    if (opts) o = *opts;
    if (!path || !*path) REFUSE(EAW_ERR_ARG, "no output file name given");
    if (o.compression < 0 || o.compression >= EXR_COMPRESSION_LAST_TYPE)
        REFUSE(EAW_ERR_ARG, "unknown compression %d", o.compression);
    if (nattrs < 0 || (nattrs > 0 && !attrs)) REFUSE(EAW_ERR_ARG, "invalid extra attributes");
    if (o.zip_level < 0 || o.zip_level > 9)
        REFUSE(EAW_ERR_ARG, "zip level %d is outside 1..9", o.zip_level);
    int zip_level = o.zip_level == 0 ? EAW_ZIP_LEVEL_DEFAULT : o.zip_level;
    if (o.compression == EXR_COMPRESSION_DWAA || o.compression == EXR_COMPRESSION_DWAB) {
        set_err(err, errlen, "%s compression cannot be written by OpenEXRCore 3.1; use zip or piz",
                o.compression == EXR_COMPRESSION_DWAA ? "DWAA" : "DWAB");
        return EAW_ERR_UNSUPPORTED;
    }
    eaw_result res = eaw_parts_check(parts, nparts, err, errlen);
    if (res != EAW_OK) return res;
    if (src &&
        eaw_exr_same_file(path, src->ctx ? ((const reader *)src->ctx)->st.fd : -1, src->path))
        REFUSE(EAW_ERR_ARG, "output would overwrite the input");
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
        REFUSE(EAW_ERR_IO, "cannot write: %s", strerror(EISDIR));

    /* A recognisable name, so that leftovers of a killed run can be cleaned. */
    char *tmp = eaw_exr_temp_path(path);
    if (!tmp) REFUSE(EAW_ERR_NOMEM, "out of memory");
    stream st = {.fd = -1};
    st.fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (st.fd < 0) {
        set_err(err, errlen, "cannot create the output file: %s", strerror(errno));
        free(tmp);
        return EAW_ERR_IO;
    }

    exr_context_t ctx = NULL;
    exr_context_initializer_t init = initializer(&st);
    init.read_fn = NULL;
    init.size_fn = NULL;
    exr_result_t rv = exr_start_write(&ctx, tmp, EXR_WRITE_FILE_DIRECTLY, &init);
    int longnames = 0;
    for (int i = 0; i < nparts; i++)
        for (int c = 0; c < parts[i].nchannels; c++)
            if (strlen(parts[i].channels[c].name) > 31) longnames = 1;
    for (int a = 0; a < nattrs; a++)
        if (attrs[a].name && strlen(attrs[a].name) > 31) longnames = 1;
    if (src) {
        const reader *sr = src->ctx;
        for (int i = 0; sr && sr->ctx && i < src->nparts; i++) {
            int32_t na = 0;
            exr_get_attribute_count(sr->ctx, i, &na);
            for (int32_t k = 0; k < na; k++) {
                const exr_attribute_t *at = NULL;
                if (exr_get_attribute_by_index(sr->ctx, i, EXR_ATTR_LIST_FILE_ORDER, k, &at) ==
                        EXR_ERR_SUCCESS &&
                    at && (strlen(at->name) > 31 || strlen(at->type_name) > 31))
                    longnames = 1;
            }
        }
    }
    if (rv == EXR_ERR_SUCCESS && longnames) rv = exr_set_longname_support(ctx, 1);

    for (int i = 0; rv == EXR_ERR_SUCCESS && i < nparts; i++) {
        const eaw_part *p = &parts[i];
        char pname[32];
        const char *name = p->name;
        if (!name && nparts > 1) {
            snprintf(pname, sizeof pname, "part%d", i);
            name = pname;
        }
        int pi = -1;
        rv = exr_add_part(ctx, name, EXR_STORAGE_SCANLINE, &pi);
        if (rv != EXR_ERR_SUCCESS) break;
        exr_attr_box2i_t dw = {{{{p->data_window[0], p->data_window[1]}}},
                               {{{p->data_window[2], p->data_window[3]}}}};
        exr_attr_box2i_t disp = {{{{p->display_window[0], p->display_window[1]}}},
                                 {{{p->display_window[2], p->display_window[3]}}}};
        float par = 1.f, sww = 1.f;
        exr_attr_v2f_t swc = {{{0.f, 0.f}}};
        const reader *sr = src ? src->ctx : NULL;
        int spi = src && i < src->nparts ? i : 0;
        if (sr && sr->ctx) {
            float v;
            exr_attr_v2f_t c2;
            if (exr_get_pixel_aspect_ratio(sr->ctx, spi, &v) == EXR_ERR_SUCCESS) par = v;
            if (exr_get_screen_window_width(sr->ctx, spi, &v) == EXR_ERR_SUCCESS) sww = v;
            if (exr_get_screen_window_center(sr->ctx, spi, &c2) == EXR_ERR_SUCCESS) swc = c2;
        }
        rv = exr_initialize_required_attr(ctx, pi, &disp, &dw, par, &swc, sww,
                                          EXR_LINEORDER_INCREASING_Y,
                                          (exr_compression_t)o.compression);
        if (rv == EXR_ERR_SUCCESS) rv = exr_set_zip_compression_level(ctx, pi, zip_level);
        for (int c = 0; rv == EXR_ERR_SUCCESS && c < p->nchannels; c++) {
            const eaw_channel *ch = &p->channels[c];
            exr_pixel_type_t t = (exr_pixel_type_t)ch->type;
            if (o.half && t == EXR_PIXEL_FLOAT) t = EXR_PIXEL_HALF;
            rv = exr_add_channel(
                ctx, pi, ch->name, t,
                ch->p_linear ? EXR_PERCEPTUALLY_LINEAR : EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
        }
        for (int a = 0; rv == EXR_ERR_SUCCESS && i == 0 && a < nattrs; a++) {
            const eaw_attr *at = &attrs[a];
            if (!at->name || !*at->name) {
                rv = EXR_ERR_INVALID_ARGUMENT;
            } else if (at->kind == 0) {
                exr_attr_m44f_t m;
                memcpy(m.m, at->m, sizeof m.m);
                rv = exr_attr_set_m44f(ctx, pi, at->name, &m);
            } else if (at->kind == 1) {
                rv = exr_attr_set_string(ctx, pi, at->name, at->s ? at->s : "");
            } else if (at->kind == 2) {
                rv = exr_attr_set_float(ctx, pi, at->name, at->f);
            } else if (at->kind == 3) {
                exr_attr_chromaticities_t c;
                memcpy(&c, at->m, sizeof c);
                rv = exr_attr_set_chromaticities(ctx, pi, at->name, &c);
            } else {
                rv = EXR_ERR_INVALID_ARGUMENT;
            }
        }
        if (rv == EXR_ERR_SUCCESS && sr && sr->ctx)
            rv = copy_attrs(ctx, pi, sr->ctx, spi, o.compression);
    }
    if (rv == EXR_ERR_SUCCESS) rv = exr_write_header(ctx);
    int nthreads = o.threads > 0 ? o.threads : omp_get_max_threads();
    for (int i = 0; rv == EXR_ERR_SUCCESS && i < nparts; i++)
        rv = encode_part(ctx, i, &parts[i], nthreads, o.compression, zip_level);
    /* exr_finish writes the chunk offset tables; its failure is a write failure too. */
    if (ctx) {
        exr_result_t frv = exr_finish(&ctx);
        if (rv == EXR_ERR_SUCCESS) rv = frv;
    }
    if (rv == EXR_ERR_SUCCESS && st.io_errno) rv = EXR_ERR_WRITE_IO;
    /* The data is on the disk before the rename: after a crash or a power cut the target's name
     * holds the old file or the whole new one, never a part (what --skip-existing trusts). */
    if (rv == EXR_ERR_SUCCESS && fsync(st.fd) != 0) {
        st.io_errno = errno;
        rv = EXR_ERR_WRITE_IO;
    }
    int cerr = close(st.fd);
    if (rv == EXR_ERR_SUCCESS && cerr != 0) {
        st.io_errno = errno;
        rv = EXR_ERR_WRITE_IO;
    }
    if (rv == EXR_ERR_SUCCESS && rename(tmp, path) != 0) {
        set_err(err, errlen, "cannot rename the temporary file into place: %s", strerror(errno));
        unlink(tmp);
        free(tmp);
        return EAW_ERR_IO;
    }
    if (rv != EXR_ERR_SUCCESS) {
        unlink(tmp);
        res = lib_fail(&st, rv, 1, "cannot write", err, errlen);
    } else {
        eaw_sync_dir_of(path);
    }
    free(tmp);
    return res;
}

eaw_result eaw_exr_get_attr(const eaw_exr *f, int part, const char *name, eaw_attr *out)
{
    if (!f || !f->ctx || !name || !out || part < 0 || part >= f->nparts) return EAW_ERR_ARG;
    const reader *r = f->ctx;
    const exr_attribute_t *a = NULL;
    memset(out, 0, sizeof *out);
    out->name = name;
    if (exr_get_attribute_by_name(r->ctx, part, name, &a) != EXR_ERR_SUCCESS || !a)
        return EAW_ERR_CHANNELS;
    switch (a->type) {
    case EXR_ATTR_M44F:
        out->kind = 0;
        memcpy(out->m, a->m44f->m, sizeof out->m);
        return EAW_OK;
    case EXR_ATTR_STRING:
        out->kind = 1;
        out->s = a->string->str ? a->string->str : "";
        return EAW_OK;
    case EXR_ATTR_FLOAT:
        out->kind = 2;
        out->f = a->f;
        return EAW_OK;
    case EXR_ATTR_CHROMATICITIES:
        out->kind = 3;
        memcpy(out->m, a->chromaticities, 8 * sizeof(float));
        return EAW_OK;
    default:
        return EAW_ERR_UNSUPPORTED;
    }
}
