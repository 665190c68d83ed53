/* oiio_module.c: the OpenImageIO/OpenColorIO entry points, loaded from eaw-oiio.so on first use. */
/* Linked into the programs, OpenImageIO and OpenColorIO pull in some 260 shared libraries whose
 * symbol lookup and relocation cost every run about 0.27 s and 125 MB before main, EXR-only runs
 * included. So oiio_io.cpp, preview.cpp and colorspace.cpp are built as a module that these
 * wrappers dlopen when a non-EXR format, a display transform or --colorspace is first used.
 * The wrappers are weak: a program that links those objects itself (the unit tests, libeaw.so,
 * the fuzz targets) calls them directly and never loads the module. */
#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "colorspace.h"
#include "imageio.h"
#include "oiio_io.h"
#include "preview.h"

#define MODULE_NAME "eaw-oiio.so"
#ifndef EAW_MODULE_DIR /* the install directory, set by the build (mk/oiio_module.part.mk) */
#define EAW_MODULE_DIR "/usr/local/lib/eaw"
#endif
#define WEAK __attribute__((weak))
#define WHAT "OpenImageIO/OpenColorIO module " MODULE_NAME

static pthread_once_t once = PTHREAD_ONCE_INIT;
static void *handle;
static char why[PATH_MAX * 3 + 256]; /* why the module is not there, when it is not */

/* 1 loaded, 0 no such file (when it need not exist), -1 there but unusable (why says so). */
static int try_open(const char *path, int must_exist)
{
    if (!must_exist && access(path, F_OK) != 0) return 0;
    handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (handle) {
        /* A module of another release could disagree on these signatures. */
        const char *v = dlsym(handle, "eaw_oiio_module_version");
        if (v && !strcmp(v, EAW_VERSION_STRING)) return 1;
        snprintf(why, sizeof why, "the " WHAT ", but %s is of version %s, not %s; reinstall it",
                 path, v ? v : "unknown", EAW_VERSION_STRING);
        dlclose(handle);
        handle = NULL;
        return -1;
    }
    const char *e = dlerror();
    snprintf(why, sizeof why, "the " WHAT ", but %s does not load (%s)", path,
             e ? e : "unknown reason");
    return -1;
}

/* $EAW_OIIO_MODULE (a path) if set; else next to the program (the build tree), then
 * BINDIR/../lib/eaw (an install under any prefix), then the configured install directory. */
static void load(void)
{
    const char *env = getenv("EAW_OIIO_MODULE");
    if (env && *env) {
        try_open(env, 1);
        return;
    }
    char exe[PATH_MAX], dirs[2][PATH_MAX + 16], path[PATH_MAX + 32];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    int ndirs = 0;
    if (n > 0) {
        exe[n] = 0;
        char *slash = strrchr(exe, '/');
        if (slash) *slash = 0;
        snprintf(dirs[ndirs++], sizeof dirs[0], "%s", exe);
        snprintf(dirs[ndirs++], sizeof dirs[0], "%s/../lib/eaw", exe);
    }
    for (int i = 0; i < ndirs; i++) {
        int k = snprintf(path, sizeof path, "%s/" MODULE_NAME, dirs[i]);
        if (k > 0 && (size_t)k < sizeof path && try_open(path, 0)) return;
    }
    if (try_open(EAW_MODULE_DIR "/" MODULE_NAME, 0)) return;
    snprintf(why, sizeof why,
             "the " WHAT ", which is not installed (looked in %s%s%s%s" EAW_MODULE_DIR
             "); run make install, or set EAW_OIIO_MODULE to its path",
             ndirs ? dirs[0] : "", ndirs ? ", " : "", ndirs ? dirs[1] : "", ndirs ? " and " : "");
}

/* The module's definition of name, or NULL with err saying what needs it and why it is missing. */
static void *entry(const char *name, const char *feature, char *err, size_t errlen)
{
    pthread_once(&once, load);
    void *f = handle ? dlsym(handle, name) : NULL;
    if (!f && err && errlen) {
        if (handle)
            snprintf(err, errlen, "%s: " MODULE_NAME " has no %s; reinstall eawdenoise", feature,
                     name);
        else
            snprintf(err, errlen, "%s needs %s", feature, why);
    }
    return f;
}

/* Calls the module's `name` with args, or returns EAW_ERR_UNSUPPORTED (exit status 1). */
#define FORWARD(type, name, feature, err, errlen, args)                                            \
    do {                                                                                           \
        type f_ = (type)entry(#name, feature, err, errlen);                                        \
        return f_ ? f_ args : EAW_ERR_UNSUPPORTED;                                                 \
    } while (0)

typedef eaw_result (*oiio_read_fn)(const char *, size_t, int *, int *, int *, float *[4],
                                   eaw_image_meta *, char *, size_t);
WEAK eaw_result eaw_oiio_read(const char *path, size_t max_bytes, int *width, int *height, int *nch,
                              float *planes[4], eaw_image_meta *meta, char *err, size_t errlen)
{
    char what[64];
    snprintf(what, sizeof what, "reading %s files",
             eaw_image_format_name(eaw_image_format_of(path)));
    FORWARD(oiio_read_fn, eaw_oiio_read, what, err, errlen,
            (path, max_bytes, width, height, nch, planes, meta, err, errlen));
}

typedef eaw_result (*oiio_write_fn)(const char *, eaw_image_format, int, int, int,
                                    const float *const[], int, const eaw_image_meta *, char *,
                                    size_t);
WEAK eaw_result eaw_oiio_write(const char *path, eaw_image_format fmt, int w, int h, int nch,
                               const float *const planes[], int bits, const eaw_image_meta *meta,
                               char *err, size_t errlen)
{
    char what[64];
    snprintf(what, sizeof what, "writing %s files", eaw_image_format_name(fmt));
    FORWARD(oiio_write_fn, eaw_oiio_write, what, err, errlen,
            (path, fmt, w, h, nch, planes, bits, meta, err, errlen));
}

#define DISPLAY "a display transform (previews, display metrics, pictures)"

typedef eaw_result (*display_open_fn)(const char *, const char *, const char *, eaw_display **,
                                      char *, size_t);
WEAK eaw_result eaw_display_open(const char *config, const char *display, const char *view,
                                 eaw_display **out, char *err, size_t errlen)
{
    *out = NULL;
    FORWARD(display_open_fn, eaw_display_open, DISPLAY, err, errlen,
            (config, display, view, out, err, errlen));
}

/* The calls below take an object that only the module can have made: it is loaded. */
typedef const char *(*display_describe_fn)(const eaw_display *);
WEAK const char *eaw_display_describe(const eaw_display *d)
{
    display_describe_fn f = (display_describe_fn)entry("eaw_display_describe", DISPLAY, NULL, 0);
    return f ? f(d) : "built-in linear to sRGB";
}

typedef eaw_result (*display_apply_fn)(const eaw_display *, const float *const[3], float *const[3],
                                       size_t, char *, size_t);
WEAK eaw_result eaw_display_apply(const eaw_display *d, const float *const in[3],
                                  float *const out[3], size_t n, char *err, size_t errlen)
{
    FORWARD(display_apply_fn, eaw_display_apply, DISPLAY, err, errlen,
            (d, in, out, n, err, errlen));
}

typedef void (*display_close_fn)(eaw_display *);
WEAK void eaw_display_close(eaw_display *d)
{
    if (!d) return;
    display_close_fn f = (display_close_fn)entry("eaw_display_close", DISPLAY, NULL, 0);
    if (f) f(d);
}

typedef eaw_result (*error_map_fn)(const char *, const float *, int, int, double, const char *,
                                   char *, size_t);
WEAK eaw_result eaw_write_error_map(const char *path, const float *err, int w, int h, double vmax,
                                    const char *what, char *errbuf, size_t errlen)
{
    FORWARD(error_map_fn, eaw_write_error_map, "error pictures", errbuf, errlen,
            (path, err, w, h, vmax, what, errbuf, errlen));
}

typedef eaw_result (*montage_fn)(const char *, const float *const[3], const float *const[3],
                                 const float *, int, int, double, const char *const[3], char *,
                                 size_t);
WEAK eaw_result eaw_write_montage(const char *path, const float *const ref[3],
                                  const float *const test[3], const float *err, int w, int h,
                                  double vmax, const char *const labels[3], char *errbuf,
                                  size_t errlen)
{
    FORWARD(montage_fn, eaw_write_montage, "montages", errbuf, errlen,
            (path, ref, test, err, w, h, vmax, labels, errbuf, errlen));
}

#define COLORSPACE "--colorspace"

typedef eaw_result (*cs_open_fn)(const char *, const char *, eaw_colorspace **, char *, size_t);
WEAK eaw_result eaw_colorspace_open(const char *config, const char *name, eaw_colorspace **out,
                                    char *err, size_t errlen)
{
    *out = NULL;
    FORWARD(cs_open_fn, eaw_colorspace_open, COLORSPACE, err, errlen,
            (config, name, out, err, errlen));
}

typedef const char *(*cs_describe_fn)(const eaw_colorspace *);
WEAK const char *eaw_colorspace_describe(const eaw_colorspace *cs)
{
    cs_describe_fn f = (cs_describe_fn)entry("eaw_colorspace_describe", COLORSPACE, NULL, 0);
    return f ? f(cs) : "";
}

typedef eaw_result (*cs_convert_fn)(const eaw_colorspace *, float *const[3], size_t, char *,
                                    size_t);
WEAK eaw_result eaw_colorspace_to_linear(const eaw_colorspace *cs, float *const rgb[3], size_t n,
                                         char *err, size_t errlen)
{
    FORWARD(cs_convert_fn, eaw_colorspace_to_linear, COLORSPACE, err, errlen,
            (cs, rgb, n, err, errlen));
}

WEAK eaw_result eaw_colorspace_from_linear(const eaw_colorspace *cs, float *const rgb[3], size_t n,
                                           char *err, size_t errlen)
{
    FORWARD(cs_convert_fn, eaw_colorspace_from_linear, COLORSPACE, err, errlen,
            (cs, rgb, n, err, errlen));
}

typedef void (*cs_close_fn)(eaw_colorspace *);
WEAK void eaw_colorspace_close(eaw_colorspace *cs)
{
    if (!cs) return;
    cs_close_fn f = (cs_close_fn)entry("eaw_colorspace_close", COLORSPACE, NULL, 0);
    if (f) f(cs);
}
