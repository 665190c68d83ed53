/* eawtrace.c: command line of the path tracer that makes the test scenes and their references. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exrio.h"
#include "output.h"
#include "render.h"
#include "rng.h"
#include "scenes.h"

#define MAX_PARAMS 16

typedef struct options {
    const char *scene, *obj, *out, *ref_check;
    int spp, width, height, frames, max_depth, threads, stats, quiet;
    uint64_t seed;
    float ref_ratio;
    int ref_max_spp;
    eaw_tr_param params[MAX_PARAMS];
    int nparams;
} options;

static void usage(FILE *f)
{
    fprintf(f, "usage: eawtrace --scene NAME [options] -o OUT.exr\n"
               "       eawtrace --obj FILE.obj [options] -o OUT.exr\n"
               "Path-traces a built-in scene into a Blender-style multilayer EXR (noisy input or\n"
               "reference) with Combined, light passes, AOVs and the per-pixel variance.\n\n"
               "  --scene NAME        built-in scene (see --list-scenes)\n"
               "  --obj FILE.obj      a Wavefront mesh (with .mtl Kd/Ke) in an empty lit room\n"
               "  --spp N             samples per pixel (default 16)\n"
               "  --size WxH          image size (default 256x256)\n"
               "  --seed S            random seed, unsigned 64-bit (default 1)\n"
               "  -o, --output FILE   output EXR; with --frames, FILE_0001.exr ...\n"
               "  --frames N          N frames along the scene's camera path, a seed per frame\n"
               "  --max-depth N       longest path in bounces (default: the scene's, 12)\n"
               "  --threads N         OpenMP threads (default: all); the output does not change\n"
               "  --scene-param K=V   scene parameter (furnace: rho, le)\n"
               "  --ref-check FILE    reference mode: keep doubling spp until the reference's\n"
               "                      standard error <= RATIO x the luminance RMSE of FILE\n"
               "  --ref-ratio R       the RATIO above (default 0.1)\n"
               "  --ref-max-spp N     give up (exit 1) beyond N spp (default 65536)\n"
               "  --stats             print rays, seconds and rays/s to stderr\n"
               "  -q, --quiet         no progress line\n"
               "  --list-scenes       print the built-in scenes and exit\n"
               "  --help, --version\n\n"
               "Exit status: 0 done, 1 a render or write failed, 2 usage error.\n"
               "See eawtrace(1).\n");
}

static int bad(const char *msg, const char *arg)
{
    fprintf(stderr, "eawtrace: %s%s%s; see eawtrace --help\n", msg, arg ? ": " : "",
            arg ? arg : "");
    return 2;
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *e;
    errno = 0;
    long v = strtol(s, &e, 10);
    if (errno || e == s || *e || v < lo || v > hi) return 0;
    *out = (int)v;
    return 1;
}

/* Returns -1 to go on, or the exit status. */
static int parse(int argc, char **argv, options *o)
{
    *o = (options){.spp = 16,
                   .width = 256,
                   .height = 256,
                   .frames = 0,
                   .seed = 1,
                   .ref_ratio = 0.1f,
                   .ref_max_spp = 65536};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED_VALUE()                                                                               \
    do {                                                                                           \
        if (!v) return bad("option needs a value", a);                                             \
        i++;                                                                                       \
    } while (0)
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--version")) {
            printf("eawtrace %s (libeaw %s, Embree %d.%d.%d)\n", EAW_VERSION_STRING, eaw_version(),
                   RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH);
            return 0;
        } else if (!strcmp(a, "--list-scenes")) {
            for (int k = 0; eaw_tr_scene_list[k].name; k++)
                printf("%-8s %s\n", eaw_tr_scene_list[k].name, eaw_tr_scene_list[k].summary);
            return 0;
        } else if (!strcmp(a, "--scene")) {
            NEED_VALUE();
            o->scene = v;
        } else if (!strcmp(a, "--obj")) {
            NEED_VALUE();
            o->obj = v;
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            NEED_VALUE();
            o->out = v;
        } else if (!strcmp(a, "--spp")) {
            NEED_VALUE();
            if (!parse_int(v, 1, 1 << 20, &o->spp))
                return bad("--spp wants an integer from 1 to 1048576", v);
        } else if (!strcmp(a, "--size")) {
            NEED_VALUE();
            char *e;
            long w = strtol(v, &e, 10), h = 0;
            if (*e == 'x' || *e == 'X') h = strtol(e + 1, &e, 10);
            if (*e || w < 1 || h < 1 || w > 16384 || h > 16384)
                return bad("--size wants WxH, each from 1 to 16384", v);
            o->width = (int)w, o->height = (int)h;
        } else if (!strcmp(a, "--seed")) {
            NEED_VALUE();
            char *e;
            errno = 0;
            unsigned long long s = strtoull(v, &e, 0);
            if (errno || e == v || *e || v[0] == '-')
                return bad("--seed wants an unsigned integer", v);
            o->seed = (uint64_t)s;
        } else if (!strcmp(a, "--frames")) {
            NEED_VALUE();
            if (!parse_int(v, 1, 9999, &o->frames))
                return bad("--frames wants an integer from 1 to 9999", v);
        } else if (!strcmp(a, "--max-depth")) {
            NEED_VALUE();
            if (!parse_int(v, 1, 100000, &o->max_depth))
                return bad("--max-depth wants an integer >= 1", v);
        } else if (!strcmp(a, "--threads")) {
            NEED_VALUE();
            if (!parse_int(v, 1, 4096, &o->threads))
                return bad("--threads wants an integer >= 1", v);
        } else if (!strcmp(a, "--scene-param")) {
            NEED_VALUE();
            const char *eq = strchr(v, '=');
            char *e = NULL;
            float val = eq ? strtof(eq + 1, &e) : 0.0f;
            if (!eq || eq == v || e == eq + 1 || *e || o->nparams == MAX_PARAMS || !isfinite(val))
                return bad("--scene-param wants NAME=NUMBER", v);
            static char keys[MAX_PARAMS][32];
            snprintf(keys[o->nparams], sizeof keys[0], "%.*s", (int)(eq - v), v);
            o->params[o->nparams] = (eaw_tr_param){keys[o->nparams], val};
            o->nparams++;
        } else if (!strcmp(a, "--ref-check")) {
            NEED_VALUE();
            o->ref_check = v;
        } else if (!strcmp(a, "--ref-ratio")) {
            NEED_VALUE();
            char *e;
            o->ref_ratio = strtof(v, &e);
            if (*e || !(o->ref_ratio > 0.0f)) return bad("--ref-ratio wants a positive number", v);
        } else if (!strcmp(a, "--ref-max-spp")) {
            NEED_VALUE();
            if (!parse_int(v, 1, 1 << 24, &o->ref_max_spp))
                return bad("--ref-max-spp wants a positive integer", v);
        } else if (!strcmp(a, "--stats")) {
            o->stats = 1;
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            o->quiet = 1;
        } else {
            return bad("unknown option", a);
        }
#undef NEED_VALUE
    }
    if (!o->scene && !o->obj) return bad("no scene: give --scene NAME or --obj FILE", NULL);
    if (o->scene && o->obj) return bad("--scene and --obj exclude each other", NULL);
    if (!o->out) return bad("no output: give -o OUT.exr", NULL);
    return -1;
}

/* OUT.exr -> OUT_0001.exr for frame 1. */
static void frame_path(char *dst, size_t n, const char *out, int frame)
{
    size_t len = strlen(out);
    const char *ext = len > 4 && !strcmp(out + len - 4, ".exr") ? out + len - 4 : out + len;
    snprintf(dst, n, "%.*s_%04d%s", (int)(ext - out), out, frame, *ext ? ext : ".exr");
}

/* Luminance RMSE of the film's Combined against FILE's Combined (same size). */
static eaw_result check_rmse(const char *path, const eaw_tr_film *f, double *rmse, char *err,
                             size_t errlen)
{
    eaw_exr *x = NULL;
    eaw_result r = eaw_exr_open(path, 0, &x, err, errlen);
    if (r != EAW_OK) return r;
    static const char *const names[3] = {"ViewLayer.Combined.R", "ViewLayer.Combined.G",
                                         "ViewLayer.Combined.B"};
    r = eaw_exr_load(x, 0, names, 3, err, errlen);
    const eaw_part *p = x->nparts ? &x->parts[0] : NULL;
    int ic[3] = {-1, -1, -1};
    if (r == EAW_OK && p)
        for (int c = 0; c < 3; c++)
            ic[c] = eaw_exr_find(p, names[c]);
    if (r == EAW_OK && (!p || ic[0] < 0 || ic[1] < 0 || ic[2] < 0)) {
        snprintf(err, errlen, "no ViewLayer.Combined.RGB");
        r = EAW_ERR_CHANNELS;
    }
    if (r == EAW_OK && (p->width != f->width || p->height != f->height)) {
        snprintf(err, errlen, "size %dx%d differs from the reference's %dx%d", p->width, p->height,
                 f->width, f->height);
        r = EAW_ERR_SIZE;
    }
    if (r == EAW_OK) {
        size_t n = (size_t)f->width * (size_t)f->height;
        double s = 0.0;
        for (size_t i = 0; i < n; i++) {
            v3 a = v3_(p->channels[ic[0]].data[i], p->channels[ic[1]].data[i],
                       p->channels[ic[2]].data[i]);
            v3 b = v3_(f->plane[EAW_TR_COMBINED][i], f->plane[EAW_TR_COMBINED + 1][i],
                       f->plane[EAW_TR_COMBINED + 2][i]);
            double d = (double)vlum(a) - (double)vlum(b);
            s += d * d;
        }
        *rmse = sqrt(s / (double)n);
    }
    eaw_exr_close(x);
    return r;
}

static double mean_std_error(const eaw_tr_film *f)
{
    size_t n = (size_t)f->width * (size_t)f->height;
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += eaw_tr_variance_of_mean(f, i);
    return sqrt(s / (double)n);
}

static int render_frame(const options *o, const eaw_tr_scene *s, int frame, int nframes,
                        const char *path)
{
    char err[512] = "", label[64], seedstr[32], sppstr[16];
    eaw_tr_film film;
    if (eaw_tr_film_init(&film, o->width, o->height) != EAW_OK) {
        fprintf(stderr, "eawtrace: %s: out of memory for a %dx%d film\n", path, o->width,
                o->height);
        return 1;
    }
    /* Each frame of a sequence gets its own seed, so noise is independent between frames. */
    uint64_t seed = nframes ? mix64(o->seed ^ mix64((uint64_t)frame)) : o->seed;
    eaw_tr_view view = eaw_tr_view_for(&s->cam, o->width, o->height, nframes ? frame - 1 : 0,
                                       nframes ? nframes : 1);
    if (nframes)
        snprintf(label, sizeof label, "eawtrace: frame %d/%d", frame, nframes);
    else
        snprintf(label, sizeof label, "eawtrace:");
    eaw_tr_stats st = {0};
    eaw_tr_render(s, &view, seed, o->spp, &film, !o->quiet, label, &st);
    double rmse = 0.0, se = 0.0, ratio = 0.0;
    int status = 0;
    if (o->ref_check) {
        for (;;) {
            if (check_rmse(o->ref_check, &film, &rmse, err, sizeof err) != EAW_OK) {
                fprintf(stderr, "eawtrace: %s: %s\n", o->ref_check, err);
                eaw_tr_film_free(&film);
                return 1;
            }
            se = mean_std_error(&film);
            ratio = rmse > 0.0 ? se / rmse : INFINITY;
            if (!o->quiet)
                fprintf(
                    stderr,
                    "eawtrace: %s: %d spp: reference std error %.4g, %s RMSE %.4g, ratio %.3f\n",
                    path, film.samples, se, o->ref_check, rmse, ratio);
            if (ratio <= o->ref_ratio) break;
            if (2LL * film.samples > o->ref_max_spp) {
                fprintf(stderr,
                        "eawtrace: %s: std error ratio %.3f still above %.3f at %d spp "
                        "(--ref-max-spp %d); writing it anyway\n",
                        path, ratio, o->ref_ratio, film.samples, o->ref_max_spp);
                status = 1;
                break;
            }
            eaw_tr_render(s, &view, seed, film.samples, &film, !o->quiet, label, &st);
        }
    }
    snprintf(seedstr, sizeof seedstr, "%llu", (unsigned long long)seed);
    snprintf(sppstr, sizeof sppstr, "%d", film.samples);
    eaw_attr extra[12];
    int ne = 0;
    extra[ne++] = (eaw_attr){.name = "eawtrace:scene", .kind = 1, .s = o->obj ? o->obj : o->scene};
    extra[ne++] = (eaw_attr){.name = "eawtrace:seed", .kind = 1, .s = seedstr};
    extra[ne++] = (eaw_attr){.name = "eawtrace:spp", .kind = 1, .s = sppstr};
    extra[ne++] = (eaw_attr){.name = "eawtrace:version", .kind = 1, .s = EAW_VERSION_STRING};
    extra[ne++] = (eaw_attr){.name = "eawtrace:variance",
                             .kind = 1,
                             .s = "Variance.V = variance of the pixel mean of Combined luminance "
                                  "(Rec.709) = unbiased sample variance / spp; 0 at 1 spp"};
    if (nframes) extra[ne++] = (eaw_attr){.name = "eawtrace:frame", .kind = 2, .f = (float)frame};
    if (o->ref_check) {
        extra[ne++] = (eaw_attr){.name = "eawtrace:refCheckFile", .kind = 1, .s = o->ref_check};
        extra[ne++] = (eaw_attr){.name = "eawtrace:refStdError", .kind = 2, .f = (float)se};
        extra[ne++] = (eaw_attr){.name = "eawtrace:refCheckRMSE", .kind = 2, .f = (float)rmse};
        extra[ne++] = (eaw_attr){.name = "eawtrace:refStdErrorRatio", .kind = 2, .f = (float)ratio};
        extra[ne++] = (eaw_attr){.name = "eawtrace:refRatioTarget", .kind = 2, .f = o->ref_ratio};
    }
    eaw_result r = eaw_tr_write(path, &film, &view, extra, ne, err, sizeof err);
    eaw_tr_film_free(&film);
    if (r != EAW_OK) {
        fprintf(stderr, "eawtrace: %s: %s\n", path, err);
        return 1;
    }
    if (o->stats)
        fprintf(stderr, "eawtrace: %s: %dx%d, %s spp, %llu rays in %.2f s, %.2f Mrays/s\n", path,
                o->width, o->height, sppstr, (unsigned long long)st.rays, st.seconds,
                st.seconds > 0.0 ? (double)st.rays / st.seconds * 1e-6 : 0.0);
    return status;
}

int main(int argc, char **argv)
{
    options o;
    int rc = parse(argc, argv, &o);
    if (rc >= 0) return rc;
    if (o.threads) omp_set_num_threads(o.threads);
    eaw_tr_scene s;
    eaw_tr_scene_init(&s);
    char err[512] = "";
    eaw_result r = eaw_tr_build_scene(&s, o.scene, o.obj, o.params, o.nparams, err, sizeof err);
    if (r == EAW_OK) {
        if (o.max_depth) s.max_depth = o.max_depth;
        r = eaw_tr_scene_commit(&s, err, sizeof err);
    }
    if (r != EAW_OK) {
        fprintf(stderr, "eawtrace: %s\n", err);
        eaw_tr_scene_free(&s);
        /* A scene that does not exist is a usage error; a file that fails to load is not. */
        return r == EAW_ERR_ARG && !o.obj ? 2 : 1;
    }
    if (!o.frames) {
        rc = render_frame(&o, &s, 0, 0, o.out);
    } else {
        rc = 0;
        char path[4096];
        for (int f = 1; f <= o.frames; f++) {
            frame_path(path, sizeof path, o.out, f);
            rc |= render_frame(&o, &s, f, o.frames, path);
        }
    }
    eaw_tr_scene_free(&s);
    return rc;
}
