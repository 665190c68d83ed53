// preview.cpp: OpenColorIO display transforms and OpenImageIO error pictures behind preview.h.
#include "preview.h"

#include "imageio.h"
#include "oiio_io.h"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "metrics.h"

namespace OCIO = OCIO_NAMESPACE;

struct eaw_display {
    OCIO::ConstCPUProcessorRcPtr cpu; // null: built-in sRGB
    std::string desc;
};

static void set_err(char *err, size_t len, const std::string &s)
{
    if (err && len) std::snprintf(err, len, "%s", s.c_str());
}

extern "C" eaw_result eaw_display_open(const char *config, const char *display, const char *view,
                                       eaw_display **out, char *err, size_t errlen)
{
    *out = nullptr;
    const char *env = std::getenv("OCIO");
    if (!config && env && *env) config = env;
    if (!config) {
        if ((display && std::strcmp(display, "sRGB")) || (view && std::strcmp(view, "Standard"))) {
            set_err(err, errlen,
                    std::string("display '") + (display ? display : "sRGB") + "', view '" +
                        (view ? view : "Standard") +
                        "' need an OpenColorIO config; give --ocio CONFIG or set $OCIO (without "
                        "one only the built-in sRGB / Standard exists)");
            return EAW_ERR_ARG;
        }
        *out = new eaw_display{nullptr, "built-in linear to sRGB"};
        return EAW_OK;
    }
    try {
        OCIO::ConstConfigRcPtr cfg = OCIO::Config::CreateFromFile(config);
        const char *d = display ? display : cfg->getDefaultDisplay();
        bool found = false;
        std::string names;
        for (int i = 0; i < cfg->getNumDisplays(); i++) {
            names += std::string(i ? ", " : "") + cfg->getDisplay(i);
            if (!std::strcmp(cfg->getDisplay(i), d)) found = true;
        }
        if (!found) {
            set_err(err, errlen,
                    std::string("no display '") + d + "' in this config; displays: " + names);
            return EAW_ERR_ARG;
        }
        const char *v = view ? view : cfg->getDefaultView(d);
        found = false;
        names.clear();
        for (int i = 0; i < cfg->getNumViews(d); i++) {
            names += std::string(i ? ", " : "") + cfg->getView(d, i);
            if (!std::strcmp(cfg->getView(d, i), v)) found = true;
        }
        if (!found) {
            set_err(err, errlen,
                    std::string("no view '") + v + "' for display '" + d + "'; views: " + names);
            return EAW_ERR_ARG;
        }
        // Renders are scene-linear: the config's scene_linear role is the source space.
        OCIO::ConstProcessorRcPtr proc =
            cfg->getProcessor(OCIO::ROLE_SCENE_LINEAR, d, v, OCIO::TRANSFORM_DIR_FORWARD);
        *out = new eaw_display{proc->getDefaultCPUProcessor(),
                               std::string("OCIO ") + config + ", display " + d + ", view " + v};
        return EAW_OK;
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("OpenColorIO: ") + e.what());
        return EAW_ERR_FORMAT;
    }
}

extern "C" const char *eaw_display_describe(const eaw_display *d)
{
    return d ? d->desc.c_str() : "built-in linear to sRGB";
}

extern "C" eaw_result eaw_display_apply(const eaw_display *d, const float *const in[3],
                                        float *const out[3], size_t n, char *err, size_t errlen)
{
    if (!d || !d->cpu) {
        for (int c = 0; c < 3; c++)
            for (size_t k = 0; k < n; k++)
                out[c][k] = std::isfinite(in[c][k]) ? eaw_srgb_encode(in[c][k]) : 0.0f;
        return EAW_OK;
    }
    try {
        const size_t chunk = 1 << 16;
        std::vector<float> rgb(3 * std::min(n, chunk));
        for (size_t k0 = 0; k0 < n; k0 += chunk) {
            size_t m = std::min(chunk, n - k0);
            for (size_t k = 0; k < m; k++)
                for (int c = 0; c < 3; c++) {
                    float v = in[c][k0 + k];
                    rgb[3 * k + c] = std::isfinite(v) ? v : 0.0f;
                }
            OCIO::PackedImageDesc img(rgb.data(), (long)m, 1, 3);
            d->cpu->apply(img);
            for (size_t k = 0; k < m; k++)
                for (int c = 0; c < 3; c++) {
                    float v = rgb[3 * k + c];
                    out[c][k0 + k] = std::isfinite(v) ? std::min(1.0f, std::max(0.0f, v)) : 0.0f;
                }
        }
        return EAW_OK;
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("OpenColorIO: ") + e.what());
        return EAW_ERR_FORMAT;
    }
}

extern "C" void eaw_display_close(eaw_display *d)
{
    delete d;
}

namespace
{

const int LABEL_H = 20;  // text strip above the montage panels
const int LEGEND_H = 60; // legend: bar, numbers, a line of text
const int FONT_PX = 13;

struct Canvas {
    int w, h;
    std::vector<unsigned char> px; // RGB8
    Canvas(int w_, int h_, unsigned char grey) : w(w_), h(h_), px((size_t)w_ * h_ * 3, grey) {}
    unsigned char *at(int x, int y)
    {
        return &px[((size_t)y * w + x) * 3];
    }
};

void draw_error(Canvas &cv, int x0, int y0, const float *err, int w, int h, double vmax)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            float e = err[(size_t)y * w + x];
            eaw_error_colour(std::isfinite(e) ? e / vmax : NAN, cv.at(x0 + x, y0 + y));
        }
}

void draw_rgb(Canvas &cv, int x0, int y0, const float *const p[3], int w, int h)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char *o = cv.at(x0 + x, y0 + y);
            for (int c = 0; c < 3; c++) {
                float v = p[c][(size_t)y * w + x];
                v = std::isfinite(v) ? std::min(1.0f, std::max(0.0f, v)) : 0.0f;
                o[c] = (unsigned char)std::lround(v * 255.0f);
            }
        }
}

// Text goes through OIIO's FreeType renderer with DejaVu Sans (Debian fonts-dejavu-core).
const char *font()
{
    static const char *chosen = nullptr;
    static bool tried = false;
    if (!tried) {
        tried = true;
        for (const char *f : {"DejaVuSans", "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"})
            if (OIIO::ImageBufAlgo::text_size("0", FONT_PX, f).defined()) {
                chosen = f;
                break;
            }
    }
    return chosen;
}

int text_width(const std::string &s)
{
    OIIO::ROI r = font() ? OIIO::ImageBufAlgo::text_size(s, FONT_PX, font()) : OIIO::ROI();
    return r.defined() ? r.width() : 8 * (int)s.size();
}

// s shortened with "..." until it fits in w pixels.
std::string fit(std::string s, int w)
{
    if (text_width(s) <= w) return s;
    while (!s.empty() && text_width(s + "...") > w)
        s.pop_back();
    return s.empty() ? "" : s + "...";
}

std::string num(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

struct Text {
    int x, y; // left end of the baseline
    std::string s;
};

// Legend at (x0, y0), w wide: the colour bar from 0 (left) to vmax (right), its end values, and
// a line saying what is shown.
void legend(Canvas &cv, std::vector<Text> &t, int x0, int y0, int w, double vmax,
            const std::string &what)
{
    int bw = std::max(16, w - 16), bx = x0 + 8;
    for (int x = 0; x < bw; x++) {
        unsigned char c[3];
        eaw_error_colour((double)x / (bw - 1), c);
        for (int y = y0 + 4; y < y0 + 18; y++)
            std::memcpy(cv.at(bx + x, y), c, 3);
    }
    std::string top = num(vmax);
    t.push_back({bx, y0 + 33, "0"});
    t.push_back({bx + bw - text_width(top), y0 + 33, top});
    t.push_back({bx, y0 + 52, fit(what, w - 16)});
}

eaw_result save(const char *path, Canvas &cv, const std::vector<Text> &texts, char *errbuf,
                size_t errlen)
{
    OIIO::ImageSpec spec(cv.w, cv.h, 3, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf buf(spec, cv.px.data());
    OIIO::ImageBuf own;
    own.copy(buf);
    bool text_ok = font() != nullptr;
    float col[3] = {0.92f, 0.92f, 0.92f};
    for (const Text &t : texts)
        if (text_ok && !t.s.empty())
            text_ok &= OIIO::ImageBufAlgo::render_text(own, t.x, t.y, t.s, FONT_PX, font(), col);
    if (!text_ok)
        std::fprintf(stderr,
                     "eawdiff: %s: labels not drawn (OpenImageIO found no font); install "
                     "fonts-dejavu-core\n",
                     path);
    // Atomic and durable as every output (oiio_io.cpp): the temporary is named as every atomic
    // write's (imageio_tmp.c), so that a killed run's leftover is recognised and removed
    // (tmpfiles.c), and a full disk fails the write instead of leaving a truncated picture.
    std::vector<unsigned char> px(own.spec().image_bytes());
    if (!own.get_pixels(own.roi(), OIIO::TypeDesc::UINT8, px.data())) {
        set_err(errbuf, errlen, "cannot draw the picture: " + own.geterror());
        return EAW_ERR_NOMEM;
    }
    std::string why;
    eaw_result r =
        eaw_oiio_write_pixels(path, "png", own.spec(), OIIO::TypeDesc::UINT8, px.data(), why);
    if (r == EAW_ERR_ARG)
        set_err(errbuf, errlen, "the picture's path is too long");
    else if (r != EAW_OK)
        set_err(errbuf, errlen, "cannot write the PNG: " + why);
    return r;
}

} // namespace

extern "C" eaw_result eaw_write_error_map(const char *path, const float *err, int w, int h,
                                          double vmax, const char *what, char *errbuf,
                                          size_t errlen)
{
    if (!path || !err || w < 1 || h < 1 || !(vmax > 0)) return EAW_ERR_ARG;
    try {
        // The map keeps its pixel size at the top left; the legend goes below it.
        int cw = std::max(w, 320);
        Canvas cv(cw, h + LEGEND_H, 40);
        draw_error(cv, 0, 0, err, w, h, vmax);
        std::vector<Text> t;
        legend(cv, t, 0, h, cw, vmax, std::string(what ? what : "error") + "; cyan = NaN/Inf");
        return save(path, cv, t, errbuf, errlen);
    } catch (const std::exception &e) {
        set_err(errbuf, errlen, e.what());
        return EAW_ERR_NOMEM;
    }
}

extern "C" eaw_result eaw_write_montage(const char *path, const float *const ref[3],
                                        const float *const test[3], const float *err, int w, int h,
                                        double vmax, const char *const labels[3], char *errbuf,
                                        size_t errlen)
{
    if (!path || !err || w < 1 || h < 1 || !(vmax > 0)) return EAW_ERR_ARG;
    try {
        const int gap = 4;
        int cw = std::max(3 * w + 2 * gap, 320);
        Canvas cv(cw, LABEL_H + h + LEGEND_H, 40);
        draw_rgb(cv, 0, LABEL_H, ref, w, h);
        draw_rgb(cv, w + gap, LABEL_H, test, w, h);
        draw_error(cv, 2 * (w + gap), LABEL_H, err, w, h, vmax);
        std::vector<Text> t;
        for (int i = 0; i < 3; i++)
            t.push_back({i * (w + gap) + 2, LABEL_H - 6, fit(labels[i], w - 4)});
        legend(cv, t, 0, LABEL_H + h, cw, vmax, std::string(labels[2]) + "; cyan = NaN/Inf");
        return save(path, cv, t, errbuf, errlen);
    } catch (const std::exception &e) {
        set_err(errbuf, errlen, e.what());
        return EAW_ERR_NOMEM;
    }
}
