// colorspace.cpp: --colorspace conversions to and from scene-linear through OpenColorIO.
#include "colorspace.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <strings.h>
#include <string>
#include <vector>

namespace OCIO = OCIO_NAMESPACE;

namespace
{
enum Builtin { OCIO_CONFIG, BUILTIN_SRGB, BUILTIN_LINEAR };
}

struct eaw_colorspace {
    Builtin kind;
    OCIO::ConstCPUProcessorRcPtr to_lin, from_lin;
    std::string desc;
};

static void set_err(char *err, size_t len, const std::string &s)
{
    if (err && len) std::snprintf(err, len, "%s", s.c_str());
}

// IEC 61966-2-1 piecewise sRGB, mirrored for negative values and not clamped above 1, so that
// out-of-gamut and HDR values survive the round trip.
static float srgb_decode(float v)
{
    float a = std::fabs(v);
    float l = a <= 0.04045f ? a / 12.92f : std::pow((a + 0.055f) / 1.055f, 2.4f);
    return std::copysign(l, v);
}

static float srgb_encode(float v)
{
    float a = std::fabs(v);
    float e = a <= 0.0031308f ? 12.92f * a : 1.055f * std::pow(a, 1.0f / 2.4f) - 0.055f;
    return std::copysign(e, v);
}

extern "C" eaw_result eaw_colorspace_open(const char *config, const char *name,
                                          eaw_colorspace **out, char *err, size_t errlen)
{
    *out = nullptr;
    const char *env = std::getenv("OCIO");
    if (!config && env && *env) config = env;
    if (!config) {
        if (!strcasecmp(name, "sRGB")) {
            *out = new eaw_colorspace{BUILTIN_SRGB, nullptr, nullptr,
                                      "sRGB -> linear (built-in IEC 61966-2-1)"};
            return EAW_OK;
        }
        if (!strcasecmp(name, "linear") || !strcasecmp(name, "scene_linear")) {
            *out = new eaw_colorspace{BUILTIN_LINEAR, nullptr, nullptr, "linear (no change)"};
            return EAW_OK;
        }
        set_err(err, errlen,
                std::string("colour space '") + name +
                    "' needs an OpenColorIO config; give --ocio CONFIG or set $OCIO (without "
                    "one only the built-in sRGB and linear exist)");
        return EAW_ERR_ARG;
    }
    try {
        OCIO::ConstConfigRcPtr cfg = OCIO::Config::CreateFromFile(config);
        if (!cfg->getColorSpace(name)) {
            std::string names;
            for (int i = 0; i < cfg->getNumColorSpaces(); i++)
                names += std::string(i ? ", " : "") + cfg->getColorSpaceNameByIndex(i);
            set_err(err, errlen,
                    std::string("no colour space '") + name + "' in " + config +
                        "; colour spaces: " + names);
            return EAW_ERR_ARG;
        }
        auto to = cfg->getProcessor(name, OCIO::ROLE_SCENE_LINEAR);
        auto from = cfg->getProcessor(OCIO::ROLE_SCENE_LINEAR, name);
        *out = new eaw_colorspace{OCIO_CONFIG, to->getDefaultCPUProcessor(),
                                  from->getDefaultCPUProcessor(),
                                  std::string(name) + " -> scene_linear (OCIO " + config + ")"};
        return EAW_OK;
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("OpenColorIO: ") + e.what());
        return EAW_ERR_FORMAT;
    }
}

extern "C" const char *eaw_colorspace_describe(const eaw_colorspace *cs)
{
    return cs ? cs->desc.c_str() : "";
}

static eaw_result convert(const eaw_colorspace *cs, bool to_linear, float *const rgb[3], size_t n,
                          char *err, size_t errlen)
{
    if (cs->kind == BUILTIN_LINEAR) return EAW_OK;
    if (cs->kind == BUILTIN_SRGB) {
        for (int c = 0; c < 3; c++)
            for (size_t k = 0; k < n; k++)
                if (std::isfinite(rgb[c][k]))
                    rgb[c][k] = to_linear ? srgb_decode(rgb[c][k]) : srgb_encode(rgb[c][k]);
        return EAW_OK;
    }
    try {
        const OCIO::ConstCPUProcessorRcPtr &p = to_linear ? cs->to_lin : cs->from_lin;
        const size_t chunk = 1 << 16;
        std::vector<float> px(3 * std::min(n, chunk));
        for (size_t k0 = 0; k0 < n; k0 += chunk) {
            size_t m = std::min(chunk, n - k0);
            for (size_t k = 0; k < m; k++)
                for (int c = 0; c < 3; c++)
                    px[3 * k + c] = rgb[c][k0 + k];
            OCIO::PackedImageDesc img(px.data(), (long)m, 1, 3);
            p->apply(img);
            for (size_t k = 0; k < m; k++) {
                bool finite = true;
                for (int c = 0; c < 3; c++)
                    finite = finite && std::isfinite(rgb[c][k0 + k]);
                for (int c = 0; c < 3 && finite; c++)
                    rgb[c][k0 + k] = px[3 * k + c];
            }
        }
        return EAW_OK;
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("OpenColorIO: ") + e.what());
        return EAW_ERR_FORMAT;
    }
}

extern "C" eaw_result eaw_colorspace_to_linear(const eaw_colorspace *cs, float *const rgb[3],
                                               size_t n, char *err, size_t errlen)
{
    return convert(cs, true, rgb, n, err, errlen);
}

extern "C" eaw_result eaw_colorspace_from_linear(const eaw_colorspace *cs, float *const rgb[3],
                                                 size_t n, char *err, size_t errlen)
{
    return convert(cs, false, rgb, n, err, errlen);
}

extern "C" void eaw_colorspace_close(eaw_colorspace *cs)
{
    delete cs;
}
