// oiio_io.cpp: HDR, TIFF, PNG and JPEG reading and atomic writing through OpenImageIO.
#include "oiio_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

// What oiio_module.c checks before it uses this module (eaw-oiio.so) loaded at run time.
extern "C" const char eaw_oiio_module_version[] = EAW_VERSION_STRING;

static void set_err(char *err, size_t len, const std::string &s)
{
    if (err && len) std::snprintf(err, len, "%s", s.c_str());
}

// OIIO's messages may span lines; ours are one line.
static std::string one_line(std::string s)
{
    while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
        s.pop_back();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s.empty() ? "unknown OpenImageIO error" : s;
}

extern "C" eaw_result eaw_oiio_read(const char *path, size_t max_bytes, int *width, int *height,
                                    int *nch, float *planes[4], eaw_image_meta *meta, char *err,
                                    size_t errlen)
{
    for (int i = 0; i < 4; i++)
        planes[i] = nullptr;
    if (access(path, R_OK) != 0) {
        set_err(err, errlen, std::string("cannot open: ") + std::strerror(errno));
        return EAW_ERR_IO;
    }
    try {
        auto in = OIIO::ImageInput::open(path);
        if (!in) {
            set_err(err, errlen, "cannot decode: " + one_line(OIIO::geterror()));
            return EAW_ERR_FORMAT;
        }
        const OIIO::ImageSpec &spec = in->spec();
        int w = spec.width, h = spec.height, c = std::min(spec.nchannels, 4);
        if (w < 1 || h < 1 || c < 1 || spec.depth > 1) {
            set_err(err, errlen, "an empty or volume image cannot be denoised");
            return EAW_ERR_UNSUPPORTED;
        }
        size_t n = (size_t)w * (size_t)h;
        if (max_bytes && n * (size_t)c * sizeof(float) * 2 > max_bytes) {
            set_err(err, errlen, "the image needs more memory than --max-memory allows");
            return EAW_ERR_LIMIT;
        }
        std::vector<float> px(n * (size_t)c);
        if (!in->read_image(0, 0, 0, c, OIIO::TypeDesc::FLOAT, px.data())) {
            set_err(err, errlen, "cannot decode: " + one_line(in->geterror()));
            return EAW_ERR_FORMAT;
        }
        if (meta) {
            std::memset(meta, 0, sizeof *meta);
            std::string cs = spec.get_string_attribute("oiio:ColorSpace");
            std::snprintf(meta->colorspace, sizeof meta->colorspace, "%s", cs.c_str());
            const OIIO::ParamValue *ch = spec.find_attribute("chromaticities");
            if (ch && ch->type() == OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8)) {
                meta->has_chromaticities = 1;
                std::memcpy(meta->chromaticities, ch->data(), 8 * sizeof(float));
            }
            meta->bits = (int)spec.format.size() * 8;
        }
        for (int i = 0; i < c; i++) {
            planes[i] = (float *)std::malloc(n * sizeof(float));
            if (!planes[i]) {
                for (int k = 0; k < i; k++)
                    std::free(planes[k]), planes[k] = nullptr;
                set_err(err, errlen, "out of memory");
                return EAW_ERR_NOMEM;
            }
            for (size_t k = 0; k < n; k++)
                planes[i][k] = px[k * (size_t)c + (size_t)i];
        }
        *width = w, *height = h, *nch = c;
        return EAW_OK;
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("OpenImageIO: ") + e.what());
        return EAW_ERR_FORMAT;
    }
}

extern "C" eaw_result eaw_oiio_write(const char *path, eaw_image_format fmt, int w, int h, int nch,
                                     const float *const planes[], int bits,
                                     const eaw_image_meta *meta, char *err, size_t errlen)
{
    const char *names[] = {"hdr", "tiff", "png", "jpeg"};
    if (fmt < EAW_FMT_HDR || fmt > EAW_FMT_JPEG || w < 1 || h < 1 ||
        (nch != 1 && nch != 3 && nch != 4)) {
        set_err(err, errlen, "bad arguments to the image writer");
        return EAW_ERR_ARG;
    }
    // What each format can hold: RGBE is float-ish and has no alpha; JPEG is 8-bit RGB.
    OIIO::TypeDesc type = bits == 8    ? OIIO::TypeDesc::UINT8
                          : bits == 16 ? OIIO::TypeDesc::UINT16
                                       : OIIO::TypeDesc::FLOAT;
    if (fmt == EAW_FMT_HDR) type = OIIO::TypeDesc::FLOAT, nch = std::min(nch, 3);
    if (fmt == EAW_FMT_JPEG) type = OIIO::TypeDesc::UINT8, nch = std::min(nch, 3);
    if (fmt == EAW_FMT_PNG && type == OIIO::TypeDesc::FLOAT) type = OIIO::TypeDesc::UINT16;
    char tmp[4096];
    if (eaw_image_tmp_path(path, tmp, sizeof tmp) != EAW_OK) {
        set_err(err, errlen, "the output path is too long");
        return EAW_ERR_ARG;
    }
    try {
        size_t n = (size_t)w * (size_t)h;
        std::vector<float> px(n * (size_t)nch);
        bool integer = type != OIIO::TypeDesc::FLOAT;
        for (size_t k = 0; k < n; k++)
            for (int i = 0; i < nch; i++) {
                float v = planes[i][k];
                if (integer) v = std::isfinite(v) ? std::min(1.0f, std::max(0.0f, v)) : 0.0f;
                px[k * (size_t)nch + (size_t)i] = v;
            }
        OIIO::ImageSpec spec(w, h, nch, type);
        if (meta && meta->colorspace[0]) spec.attribute("oiio:ColorSpace", meta->colorspace);
        if (meta && meta->has_chromaticities)
            spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8),
                           meta->chromaticities);
        if (fmt == EAW_FMT_JPEG) spec.attribute("Compression", "jpeg:95");
        auto out = OIIO::ImageOutput::create(names[fmt - EAW_FMT_HDR]);
        bool ok = out && out->open(tmp, spec) &&
                  out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close();
        std::string why = out ? out->geterror() : OIIO::geterror();
        if (ok && std::rename(tmp, path) != 0) ok = false, why = std::strerror(errno);
        if (!ok) {
            std::remove(tmp);
            set_err(err, errlen, "cannot write: " + one_line(why));
            return EAW_ERR_IO;
        }
        return EAW_OK;
    } catch (const std::exception &e) {
        std::remove(tmp);
        set_err(err, errlen, std::string("OpenImageIO: ") + e.what());
        return EAW_ERR_IO;
    }
}
