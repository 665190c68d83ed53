// exrio_imf.cpp: DWAA/DWAB decoding through OpenEXR's C++ library (OpenEXRCore 3.1 lacks it).
#include "exrio_imf.h"

#include "eaw.h"

#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <ImfThreading.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

// The C++ library's messages name the file; ours must not (the CLI prefixes it).
static void set_err(char *err, size_t errlen, const char *what, const char *path)
{
    if (!err || errlen == 0) return;
    std::string m = what ? what : "unknown error";
    if (path && *path) {
        const std::string forms[] = {std::string("image file \"") + path + "\"",
                                     std::string("\"") + path + "\"", path};
        for (const std::string &f : forms)
            for (size_t at; (at = m.find(f)) != std::string::npos;)
                m.replace(at, f.size(), "the file");
    }
    for (char &c : m)
        if (c == '\n' || c == '\r') c = ' ';
    std::snprintf(err, errlen, "corrupt or truncated DWA data: %s", m.c_str());
}

extern "C" int eaw_imf_decode_part(const char *path, int part, int nch, const char *const *names,
                                   const int *is_uint, void *const *planes, int xmin, int ymin,
                                   int width, int height, int threads, char *err, size_t errlen)
{
    try {
        if (threads > 0 && Imf::globalThreadCount() < threads) Imf::setGlobalThreadCount(threads);
        Imf::MultiPartInputFile file(path, Imf::globalThreadCount());
        Imf::InputPart in(file, part);
        Imf::FrameBuffer fb;
        const size_t xs = 4, ys = 4 * (size_t)width;
        for (int c = 0; c < nch; c++) {
            if (!planes[c]) continue;
            // Slice base is the address of pixel (0, 0) in data-window coordinates.
            char *base = (char *)planes[c] - (ptrdiff_t)xmin * (ptrdiff_t)xs -
                         (ptrdiff_t)ymin * (ptrdiff_t)ys;
            fb.insert(names[c], Imf::Slice(is_uint[c] ? Imf::UINT : Imf::FLOAT, base, xs, ys));
        }
        in.setFrameBuffer(fb);
        in.readPixels(ymin, ymin + height - 1);
        return EAW_OK;
    } catch (const std::bad_alloc &) {
        if (err && errlen) std::snprintf(err, errlen, "out of memory decoding");
        return EAW_ERR_NOMEM;
    } catch (const std::exception &e) {
        set_err(err, errlen, e.what(), path);
        return EAW_ERR_FORMAT;
    }
}
