// oiio_io.cpp: HDR, TIFF, PNG and JPEG reading and atomic writing through OpenImageIO.
#include "oiio_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <mutex>
#include <string>
#include <sys/statvfs.h>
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

namespace
{

// An IOProxy over the temporary's descriptor: every byte goes through a checked pwrite(2) here.
// OIIO 2.4's plugins do not all look at what their writes return (the PNG writer left
// a truncated file on a full disk and reported success), and libjpeg's writer exit()s the
// process on a short write. So the plugin is always told that its write succeeded; the first
// failure is kept in err_ and fails the write once the plugin is done. Streaming to the file,
// not into memory (Filesystem::IOVecOutput), keeps no second copy of the encoded image.
class FdOutput final : public OIIO::Filesystem::IOProxy
{
  public:
    FdOutput(const std::string &name, int fd) : IOProxy(name, Write), fd_(fd) {}
    const char *proxytype() const override
    {
        return "eawfd";
    }
    bool seek(int64_t offset) override
    {
        if (offset < 0) return false;
        m_pos = offset;
        return true;
    }
    size_t write(const void *buf, size_t size) override
    {
        size_t n = pwrite(buf, size, m_pos);
        m_pos += (int64_t)n;
        return n;
    }
    size_t pwrite(const void *buf, size_t size, int64_t offset) override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (size_t done = 0; !err_ && done < size;) {
            ssize_t k = ::pwrite(fd_, (const char *)buf + done, size - done, offset + done);
            if (k < 0 && errno == EINTR) continue;
            if (k <= 0)
                err_ = k < 0 ? errno : ENOSPC;
            else
                done += (size_t)k;
        }
        if (!err_) end_ = std::max(end_, (size_t)offset + size);
        return size;
    }
    size_t size() const override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return end_;
    }
    int error_number() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return err_;
    }

  private:
    int fd_;
    size_t end_ = 0;
    int err_ = 0;
    mutable std::mutex mutex_;
};

// OIIO's messages may repeat themselves over lines: the first says it.
std::string first_line(const std::string &s)
{
    return one_line(s.substr(0, s.find('\n')));
}

// What OIIO wrote to path by itself: fsync'd, and decoded in full by format's reader, since a
// short write may have gone unreported (libtiff's TIFFClose returns no status) and only a read
// shows it. Empty if good.
std::string verify_written(const char *path, const char *format, const OIIO::ImageSpec &spec)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return std::strerror(errno);
    int e = fsync(fd) != 0 ? errno : 0;
    if (close(fd) != 0 && !e) e = errno;
    if (e) return std::strerror(e);
    auto in = OIIO::ImageInput::create(format);
    OIIO::ImageSpec got;
    std::vector<unsigned char> px(spec.image_bytes());
    if (!in || !in->open(path, got) || got.width != spec.width || got.height != spec.height ||
        !in->read_image(0, 0, 0, spec.nchannels, spec.format, px.data()) || in->has_error())
        return "the file written does not read back whole: " +
               first_line(in ? in->geterror() : OIIO::geterror());
    return "";
}

// Whether the file system of path has no space left: OIIO's own writes fail with a message of
// the library's, not the errno, and this is what a full disk looks like in it.
bool fs_full(const char *path)
{
    std::string dir(path);
    size_t slash = dir.rfind('/');
    dir = slash == std::string::npos ? "." : slash == 0 ? "/" : dir.substr(0, slash);
    struct statvfs sv;
    return statvfs(dir.c_str(), &sv) == 0 && (sv.f_bavail == 0 || sv.f_bfree == 0);
}

// The plugins that only stream out. OIIO 2.4's TIFF writer reads through no IOProxy (its
// readproc returns 0), and libtiff reads back its directory to add an Exif one (Exif:ColorSpace
// of an sRGB output): such a TIFF came out without its ImageLength.
bool streams_out(const char *format)
{
    for (const char *f : {"png", "jpeg", "hdr"})
        if (!std::strcmp(format, f)) return true;
    return false;
}

} // namespace

eaw_result eaw_oiio_write_pixels(const char *path, const char *format, const OIIO::ImageSpec &spec,
                                 OIIO::TypeDesc type, const void *pixels, std::string &why)
{
    char tmp[4096];
    if (eaw_image_tmp_path(path, tmp, sizeof tmp) != EAW_OK) {
        why = "the path is too long";
        return EAW_ERR_ARG;
    }
    int fd = -1;
    bool ok = false;
    try {
        auto out = OIIO::ImageOutput::create(format);
        if (!out) {
            why = one_line(OIIO::geterror());
            return EAW_ERR_IO;
        }
        // EAW_OIIO_NO_IOPROXY=1 takes the way of the other plugins (for tests).
        const char *noproxy = std::getenv("EAW_OIIO_NO_IOPROXY");
        bool use_proxy = out->supports("ioproxy") && streams_out(format) &&
                         !(noproxy && !std::strcmp(noproxy, "1"));
        if (use_proxy && (fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666)) < 0) {
            why = std::strerror(errno);
            return EAW_ERR_IO;
        }
        FdOutput proxy(tmp, fd);
        ok = (!use_proxy || out->set_ioproxy(&proxy)) && out->open(tmp, spec) &&
             out->write_image(type, pixels) && out->close();
        why = out->geterror();
        out.reset(); // done with the proxy before its descriptor is closed
        if (use_proxy) {
            if (ok && proxy.error_number()) ok = false, why = std::strerror(proxy.error_number());
            // The data is on the disk before the rename, so that a crash after it (or a power
            // cut) never leaves a partial file under the target's name.
            if (ok && fsync(fd) != 0) ok = false, why = std::strerror(errno);
        } else {
            if (ok) why = verify_written(tmp, format, spec), ok = why.empty();
            if (!ok && fs_full(tmp)) why = "No space left on device (" + first_line(why) + ")";
        }
    } catch (const std::exception &e) {
        ok = false, why = std::string("OpenImageIO: ") + e.what();
    }
    if (fd >= 0 && close(fd) != 0 && ok) ok = false, why = std::strerror(errno);
    if (ok && std::rename(tmp, path) != 0) ok = false, why = std::strerror(errno);
    if (!ok) {
        unlink(tmp);
        why = one_line(why);
        return EAW_ERR_IO;
    }
    eaw_sync_dir_of(path);
    return EAW_OK;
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
        std::string why;
        eaw_result r = eaw_oiio_write_pixels(path, names[fmt - EAW_FMT_HDR], spec,
                                             OIIO::TypeDesc::FLOAT, px.data(), why);
        if (r == EAW_ERR_ARG)
            set_err(err, errlen, "the output path is too long");
        else if (r != EAW_OK)
            set_err(err, errlen, "cannot write: " + why);
        return r;
    } catch (const std::exception &e) {
        set_err(err, errlen, std::string("OpenImageIO: ") + e.what());
        return EAW_ERR_IO;
    }
}
