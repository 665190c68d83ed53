/* imageio.c: the format dispatch: EXR to exrio.c, PFM to pfm.c, the rest to OpenImageIO. */
#include "imageio.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "oiio_io.h"
#include "pfm.h"
#include "planes.h"

static const struct {
    const char *ext;
    eaw_image_format f;
} EXTS[] = {{"exr", EAW_FMT_EXR},  {"pfm", EAW_FMT_PFM},   {"hdr", EAW_FMT_HDR},
            {"tif", EAW_FMT_TIFF}, {"tiff", EAW_FMT_TIFF}, {"png", EAW_FMT_PNG},
            {"jpg", EAW_FMT_JPEG}, {"jpeg", EAW_FMT_JPEG}};

eaw_image_format eaw_image_format_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(slash ? slash : path, '.');
    if (!dot) return EAW_FMT_UNKNOWN;
    for (size_t i = 0; i < sizeof EXTS / sizeof EXTS[0]; i++)
        if (strcasecmp(dot + 1, EXTS[i].ext) == 0) return EXTS[i].f;
    return EAW_FMT_UNKNOWN;
}

const char *eaw_image_format_name(eaw_image_format f)
{
    static const char *const names[] = {"EXR", "PFM", "HDR", "TIFF", "PNG", "JPEG"};
    return f >= EAW_FMT_EXR && f <= EAW_FMT_JPEG ? names[f] : "unknown";
}

/* By content for the two formats whose magic is certain, so that an EXR without its suffix
 * still takes the fast path. */
static eaw_image_format sniff(const char *path)
{
    unsigned char m[4] = {0};
    FILE *f = fopen(path, "rb");
    if (!f) return EAW_FMT_UNKNOWN;
    size_t n = fread(m, 1, 4, f);
    fclose(f);
    if (n == 4 && m[0] == 0x76 && m[1] == 0x2f && m[2] == 0x31 && m[3] == 0x01) return EAW_FMT_EXR;
    if (n >= 3 && m[0] == 'P' && (m[1] == 'F' || m[1] == 'f') &&
        (m[2] == '\n' || m[2] == ' ' || m[2] == '\r' || m[2] == '\t'))
        return EAW_FMT_PFM;
    return EAW_FMT_UNKNOWN;
}

/* An in-memory eaw_exr of one part owning planes: R, G, B from 1 or 3 colour planes, A from the
 * last plane of 2 or 4. Channels in EXR's sorted order (A, B, G, R). Takes the planes. */
static eaw_result wrap(const char *path, int w, int h, int nch, float *planes[4], eaw_exr **out)
{
    eaw_exr *f = calloc(1, sizeof *f);
    eaw_part *p = f ? calloc(1, sizeof *p) : NULL;
    int alpha = nch == 2 || nch == 4;
    int ncol = nch - alpha;
    size_t n = (size_t)w * (size_t)h;
    float *rgb[3] = {planes[0], ncol == 3 ? planes[1] : NULL, ncol == 3 ? planes[2] : NULL};
    float *a = alpha ? planes[nch - 1] : NULL;
    for (int i = 1; i < 3 && f && p; i++)
        if (!rgb[i] && (rgb[i] = eaw_alloc_planes(n * sizeof(float), NULL)))
            memcpy(rgb[i], planes[0], n * sizeof(float));
    if (f) f->path = strdup(path);
    if (!f || !p || !f->path || !rgb[1] || !rgb[2] ||
        eaw_part_init(p, NULL, w, h, 3 + alpha) != EAW_OK) {
        for (int i = 0; i < 3; i++)
            if (i == 0 || rgb[i] != planes[i]) free(rgb[i]);
        free(a);
        if (f) free(f->path);
        free(p);
        free(f);
        return EAW_ERR_NOMEM;
    }
    const char *names[4] = {"A", "B", "G", "R"};
    float *data[4] = {a, rgb[2], rgb[1], rgb[0]};
    int m = 0;
    for (int i = alpha ? 0 : 1; i < 4; i++, m++) {
        eaw_channel *ch = &p->channels[m];
        ch->name = strdup(names[i]);
        ch->type = EAW_PIXEL_FLOAT;
        ch->x_sampling = ch->y_sampling = 1;
        ch->data = data[i];
    }
    f->nparts = 1;
    f->parts = p;
    *out = f;
    for (int i = 0; i < m; i++)
        if (!p->channels[i].name) {
            eaw_exr_close(f);
            *out = NULL;
            return EAW_ERR_NOMEM;
        }
    return EAW_OK;
}

eaw_result eaw_image_open(const char *path, size_t max_bytes, eaw_exr **out, eaw_image_meta *meta,
                          char *err, size_t errlen)
{
    *out = NULL;
    eaw_image_meta m;
    memset(&m, 0, sizeof m);
    eaw_image_format fmt = sniff(path);
    if (fmt == EAW_FMT_UNKNOWN) fmt = eaw_image_format_of(path);
    if (fmt == EAW_FMT_UNKNOWN && access(path, R_OK) != 0) fmt = EAW_FMT_EXR; /* its error */
    m.format = fmt;
    eaw_result r;
    if (fmt == EAW_FMT_EXR) {
        r = eaw_exr_open(path, max_bytes, out, err, errlen);
        if (r == EAW_OK) {
            eaw_attr a;
            if (eaw_exr_get_attr(*out, 0, "oiio:ColorSpace", &a) == EAW_OK && a.kind == 1)
                snprintf(m.colorspace, sizeof m.colorspace, "%s", a.s);
            if (eaw_exr_get_attr(*out, 0, "chromaticities", &a) == EAW_OK && a.kind == 3) {
                m.has_chromaticities = 1;
                memcpy(m.chromaticities, a.m, sizeof m.chromaticities);
            }
            m.bits = 32;
        }
    } else if (fmt == EAW_FMT_UNKNOWN) {
        const char *slash = strrchr(path, '/');
        const char *dot = strrchr(slash ? slash : path, '.');
        snprintf(err, errlen,
                 "unknown image format%s%s%s: not EXR or PFM, and eawdenoise reads only .exr, "
                 ".pfm, .hdr, .tif, .tiff and .png files",
                 dot ? " '" : "", dot ? dot : "", dot ? "'" : "");
        r = EAW_ERR_FORMAT;
    } else {
        float *planes[4] = {0};
        int w = 0, h = 0, nch = 0;
        if (fmt == EAW_FMT_PFM) {
            r = eaw_pfm_read(path, max_bytes, &w, &h, &nch, planes, err, errlen);
            m.bits = 32;
        } else {
            r = eaw_oiio_read(path, max_bytes, &w, &h, &nch, planes, &m, err, errlen);
            m.format = fmt;
        }
        if (r == EAW_OK) {
            r = wrap(path, w, h, nch, planes, out);
            if (r != EAW_OK) snprintf(err, errlen, "out of memory");
        }
    }
    if (meta) *meta = m;
    return r;
}

eaw_result eaw_image_write(const char *path, const eaw_image_out *img, char *err, size_t errlen)
{
    eaw_image_format fmt = eaw_image_format_of(path);
    const eaw_image_meta *meta = img->meta;
    if (fmt == EAW_FMT_EXR) {
        /* An EXR source copies its own attributes; others hand over what they said. */
        eaw_attr attrs[2];
        int na = 0;
        if (meta && (!img->src || !img->src->ctx)) {
            if (meta->colorspace[0])
                attrs[na++] =
                    (eaw_attr){.name = "oiio:ColorSpace", .kind = 1, .s = meta->colorspace};
            if (meta->has_chromaticities) {
                attrs[na] = (eaw_attr){.name = "chromaticities", .kind = 3};
                memcpy(attrs[na++].m, meta->chromaticities, sizeof meta->chromaticities);
            }
        }
        return eaw_exr_write(path, img->parts, img->nparts, img->src, img->wopts, attrs, na, err,
                             errlen);
    }
    if (fmt == EAW_FMT_UNKNOWN) {
        snprintf(err, errlen,
                 "unknown output format: name the file .exr, .pfm, .hdr, .tif, .tiff or .png");
        return EAW_ERR_ARG;
    }
    if (!img->rgb[0] || !img->rgb[1] || !img->rgb[2]) {
        snprintf(err, errlen, "nothing to write");
        return EAW_ERR_ARG;
    }
    if (fmt == EAW_FMT_PFM)
        return eaw_pfm_write(path, img->width, img->height, 3, img->rgb, err, errlen);
    const float *planes[4] = {img->rgb[0], img->rgb[1], img->rgb[2], img->alpha};
    /* Integer formats keep an integer input's depth; float data goes to 16 bit PNG, float TIFF. */
    int bits = meta && meta->bits && meta->bits <= 16 ? meta->bits : 32;
    return eaw_oiio_write(path, fmt, img->width, img->height, img->alpha ? 4 : 3, planes, bits,
                          meta, err, errlen);
}
