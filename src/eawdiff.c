/* eawdiff.c: the command line of the error tool: compare test images to a reference, report,
 * gate on thresholds, draw where the error sits. */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aov.h"
#include "eaw.h"
#include "exrio.h"
#include "frames.h"
#include "diffreport.h"
#include "json.h"
#include "metrics.h"
#include "preview.h"
#include "tmpfiles.h"

#define PROG "eawdiff"
#define MAX_FAIL EAW_DIFF_MAX_FAIL
#define MAXC EAW_METRICS_MAX_CHANNELS
/* The largest --ppd. FLIP's widest filter (the CSF's) has a radius of about 0.135 ppd pixels,
 * so its cost per pixel and its kernels grow with ppd: 1e9 asked for 18 GB. The densest real
 * viewing is far below 1000: a 600 dpi print at 50 cm is ~206 ppd, an 8K 32" monitor at 1 m
 * ~190, a 460 ppi phone at 25 cm ~80. At 1000 the filter is 273 taps wide and a 1080p frame
 * takes 10 s instead of 1.8 s at the default (2 threads, --no-ssim): slow but bounded; any
 * larger value can only be a typo. */
#define MAX_PPD 1000.0

enum { EXIT_WITHIN = 0, EXIT_ABOVE = 1, EXIT_TROUBLE = 2 };

static void usage(FILE *out)
{
    fputs(
        "Usage: " PROG " [options] REFERENCE.exr TEST.exr...\n"
        "Compare one or more test images with a reference: error metrics, an exit status for\n"
        "scripts and CI, and pictures of where the error is.\n"
        "\n"
        "Channels (default: the colour the AOV detection finds, e.g. Combined RGB):\n"
        "      --layer NAME         view layer to use when there are several\n"
        "      --channels SPEC      a pass (DiffDir, ViewLayer.Normal), or channel names\n"
        "                           separated by commas; REF=TEST pairs compare a pass or\n"
        "                           channel with a differently named counterpart\n"
        "      --color PASS         the same as --channels PASS (as in eawdenoise)\n"
        "      --crop X,Y,W,H       only this region (pixel coordinates of the image)\n"
        "\n"
        "Metrics (all of them are always reported):\n"
        "      --peak P             PSNR peak value (default 1): 10 log10(P^2 / MSE)\n"
        "      --ppd N              FLIP pixels per degree, 1 to 1000 (default 67.02)\n"
        "      --no-ssim, --no-flip skip the costly spatial metrics\n"
        "\n"
        "Display transform (montage; SSIM and FLIP when any of these is given):\n"
        "      --ocio CONFIG        OpenColorIO config (default $OCIO; none: built-in sRGB)\n"
        "      --display NAME       OCIO display (default: the config's default)\n"
        "      --view NAME          OCIO view, e.g. Filmic (default: the display's default)\n"
        "\n"
        "Output:\n"
        "      --json, --csv        machine-readable report on stdout instead of the table\n"
        "      --fail METRIC=VALUE  exit 1 when METRIC is worse than VALUE (repeatable):\n"
        "                           above it for mse rmse mae max relmse mrse smape flip\n"
        "                           nonfinite, below it for psnr ssim\n"
        "      --diff-image FILE    false-colour PNG of the per-pixel error, with a scale\n"
        "                           (FILE ends in .png and is none of the inputs)\n"
        "      --diff-max V         top of the error scale (default: the largest error)\n"
        "      --montage FILE       PNG of reference | test | error, labelled\n"
        "                           (with several tests: FILE gets .1, .2, ... before .png;\n"
        "                           a run that exits 2 removes the pictures it wrote)\n"
        "      --max-memory SIZE    refuse inputs needing more (e.g. 8G; default half of RAM)\n"
        "  -h, --help               this help\n"
        "  -V, --version            version\n"
        "\n"
        "Exit status: 0 within all --fail thresholds, 1 above one, 2 trouble (an unreadable file,\n"
        "sizes that differ, channels missing, bad usage). See eawdiff(1).\n",
        out);
}

typedef struct options {
    const char *layer, *channels, *ocio, *display, *view;
    const char *diff_image, *montage;
    int crop_given;
    int crop[4];
    int json, csv, ssim, flip, display_metrics;
    double peak, ppd, diff_max;
    size_t max_memory;
    eaw_diff_threshold fail[MAX_FAIL];
    int nfail;
} options;

/* "eawdiff: WHAT; see 'eawdiff --help'": every usage error, one line, exit status 2. */
__attribute__((format(printf, 1, 2))) static int usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, PROG ": ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "; see '" PROG " --help'\n");
    va_end(ap);
    return EXIT_TROUBLE;
}

/* A number in [lo, hi]; the message says the range the option takes. */
static int parse_double(const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v) || v < lo || v > hi) {
        if (isinf(lo) && isinf(hi))
            usage_error("%s: '%s' is not a number", opt, s);
        else if (isinf(hi))
            usage_error("%s: '%s' is not a number of at least %g", opt, s, lo);
        else
            usage_error("%s: '%s' is not a number from %g to %g", opt, s, lo, hi);
        return 0;
    }
    *out = v;
    return 1;
}

/* A number above 0 (a scale or a peak: 0 would divide by it). */
static int parse_positive(const char *opt, const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v) || !(v > 0)) {
        usage_error("%s: '%s' is not a number above 0", opt, s);
        return 0;
    }
    *out = v;
    return 1;
}

static int parse_size(const char *s, size_t *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end), mul = 1;
    if (end != s && *end) {
        const char *u = "kmgt", *p = strchr(u, end[0] | 0x20);
        mul = p ? pow(1024.0, (double)(p - u + 1)) : -1;
        if (p && end[1] && strcmp(end + 1, "B") && strcmp(end + 1, "iB")) mul = -1;
    }
    if (errno || end == s || mul < 0 || !(v > 0) || v * mul > 1e18) {
        usage_error("--max-memory: '%s' is not a size such as 512M or 8G", s);
        return 0;
    }
    *out = (size_t)(v * mul);
    return 1;
}

/* X,Y,W,H, each field checked for range: sscanf's %d is undefined on overflow and wrapped
 * 4294967297 to 1, and X + W must not overflow int where the region is checked. */
static int parse_crop(const char *s, int crop[4])
{
    const char *p = s;
    for (int i = 0; i < 4; i++) {
        char *end;
        errno = 0;
        long long v = strtoll(p, &end, 10);
        if (end == p || *end != (i < 3 ? ',' : '\0') || (i >= 2 && v < 1 && errno != ERANGE)) {
            usage_error("--crop: '%s' is not X,Y,W,H with W and H at least 1", s);
            return 0;
        }
        long long lo = i < 2 ? INT_MIN : 1;
        if (errno == ERANGE || v < lo || v > INT_MAX) {
            usage_error("--crop: '%.*s' in '%s' is out of range (X and Y from %d to %d, W and H "
                        "from 1 to %d)",
                        (int)(end - p), p, s, INT_MIN, INT_MAX, INT_MAX);
            return 0;
        }
        crop[i] = (int)v;
        p = end + 1;
    }
    return 1;
}

static int parse_fail(const char *s, options *o)
{
    const char *eq = strchr(s, '=');
    if (!eq) {
        usage_error("--fail: '%s' is not METRIC=VALUE (e.g. rmse=0.01)", s);
        return 0;
    }
    size_t n = (size_t)(eq - s);
    int id = eaw_diff_metric_find(s, n);
    if (id < 0) {
        usage_error("--fail: unknown metric in '%s' (known: mse rmse mae max relmse mrse smape "
                    "psnr ssim flip nonfinite)",
                    s);
        return 0;
    }
    if (o->nfail == MAX_FAIL) {
        usage_error("--fail: more than %d thresholds", MAX_FAIL);
        return 0;
    }
    double v;
    if (!parse_double("--fail", eq + 1, -INFINITY, INFINITY, &v)) return 0;
    o->fail[o->nfail].id = (eaw_diff_metric)id;
    o->fail[o->nfail].value = v;
    o->nfail++;
    return 1;
}

static size_t default_max_memory(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || size <= 0) return 0;
    return (size_t)pages * (size_t)size / 2;
}

/* ---- channel selection */

typedef struct selection {
    int part;
    int nchan;
    int chan[MAXC];
    char desc[256]; /* for the report: "ViewLayer.Combined.{R,G,B}" or the list */
} selection;

static int find_in_file(const eaw_exr *f, const char *name, int *part, int *chan)
{
    for (int p = 0; p < f->nparts; p++) {
        int c = eaw_exr_find(&f->parts[p], name);
        if (c >= 0) return *part = p, *chan = c, 1;
        /* multi-part files: "partname.channel" */
        const char *pn = f->parts[p].name;
        size_t l = pn ? strlen(pn) : 0;
        if (l && !strncmp(name, pn, l) && name[l] == '.') {
            c = eaw_exr_find(&f->parts[p], name + l + 1);
            if (c >= 0) return *part = p, *chan = c, 1;
        }
    }
    return 0;
}

/* A channel by exact name, LAYER.name, or as the unique channel ending in ".name". */
static int find_channel(const eaw_exr *f, const char *layer, const char *name, int *part, int *chan)
{
    char buf[512];
    if (find_in_file(f, name, part, chan)) return 1;
    if (layer) {
        snprintf(buf, sizeof buf, "%s.%s", layer, name);
        if (find_in_file(f, buf, part, chan)) return 1;
    }
    int found = 0;
    size_t l = strlen(name);
    for (int p = 0; p < f->nparts; p++)
        for (int c = 0; c < f->parts[p].nchannels; c++) {
            const char *cn = f->parts[p].channels[c].name;
            size_t cl = strlen(cn);
            if (cl > l + 1 && cn[cl - l - 1] == '.' && !strcmp(cn + cl - l, name))
                found++, *part = p, *chan = c;
        }
    return found == 1;
}

/* A pass: its R,G,B (or X,Y,Z, or single) channels, by prefix. */
static int find_pass(const eaw_exr *f, const char *layer, const char *pass, selection *s)
{
    static const char *const sets[][3] = {{"R", "G", "B"}, {"X", "Y", "Z"}, {"U", "V", NULL}};
    static const char *const singles[] = {"V", "Z", "Y", "A", "R", NULL};
    char nm[512];
    for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
        int p[3], c[3], n = 0, ok = 1;
        for (int i = 0; i < 3 && sets[k][i]; i++, n++) {
            snprintf(nm, sizeof nm, "%s.%s", pass, sets[k][i]);
            if (!find_channel(f, layer, nm, &p[i], &c[i]) || p[i] != p[0]) ok = 0;
        }
        if (ok) {
            s->part = p[0], s->nchan = n;
            for (int i = 0; i < n; i++)
                s->chan[i] = c[i];
            return 1;
        }
    }
    for (int i = 0; singles[i]; i++) {
        snprintf(nm, sizeof nm, "%s.%s", pass, singles[i]);
        if (find_channel(f, layer, nm, &s->part, &s->chan[0])) return s->nchan = 1, 1;
    }
    return 0;
}

static void list_channels(const eaw_exr *f, char *out, size_t len)
{
    size_t used = 0;
    out[0] = 0;
    for (int p = 0; p < f->nparts; p++)
        for (int c = 0; c < f->parts[p].nchannels && used + 1 < len; c++) {
            int w = snprintf(out + used, len - used, "%s%s", used ? ", " : "",
                             f->parts[p].channels[c].name);
            if (w < 0 || (size_t)w >= len - used) {
                snprintf(out + (len > 5 ? len - 5 : 0), 5, "...");
                return;
            }
            used += (size_t)w;
        }
}

/* side 0: reference, 1: test (the part of a REF=TEST item that applies). */
static eaw_result select_channels(const eaw_exr *f, const options *o, int side, selection *s,
                                  char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    if (!o->channels) {
        /* The colour the AOV detection finds, exactly as eawdenoise would read it. */
        eaw_aov_overrides ov;
        memset(&ov, 0, sizeof ov);
        ov.layer = o->layer;
        eaw_aov_map map;
        eaw_result r = eaw_aov_detect(f, &ov, &map, err, errlen);
        if (r != EAW_OK) return r;
        const eaw_aov_ref *c = &map.aov[EAW_AOV_COLOR];
        s->part = c->part;
        s->nchan = c->nchan;
        for (int i = 0; i < c->nchan; i++)
            s->chan[i] = c->chan[i];
        snprintf(s->desc, sizeof s->desc, "%s", c->pass);
        return EAW_OK;
    }
    char spec[1024];
    snprintf(spec, sizeof spec, "%s", o->channels);
    char *save = NULL;
    int n = 0;
    size_t dl = 0;
    for (char *item = strtok_r(spec, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        while (*item == ' ')
            item++;
        for (char *e = item + strlen(item); e > item && e[-1] == ' ';)
            *--e = 0;
        char *eq = strchr(item, '=');
        const char *name = item;
        if (eq) {
            *eq = 0;
            if (side == 1) name = eq + 1;
        }
        selection one;
        int p, c;
        if (find_channel(f, o->layer, name, &p, &c)) {
            one.part = p, one.nchan = 1, one.chan[0] = c;
        } else if (!find_pass(f, o->layer, name, &one)) {
            char found[600];
            list_channels(f, found, sizeof found);
            snprintf(err, errlen,
                     "no channel or pass '%s'%s%s; the file has: %s; give --channels with one of "
                     "these",
                     name, o->layer ? " in layer " : "", o->layer ? o->layer : "", found);
            return EAW_ERR_CHANNELS;
        }
        if (n && one.part != s->part) {
            snprintf(err, errlen,
                     "'%s' is in another part than the channels before it; compare channels of "
                     "one part at a time",
                     name);
            return EAW_ERR_CHANNELS;
        }
        if (n + one.nchan > MAXC) {
            snprintf(err, errlen, "more than %d channels in --channels; compare fewer at a time",
                     MAXC);
            return EAW_ERR_CHANNELS;
        }
        s->part = one.part;
        for (int i = 0; i < one.nchan; i++) {
            s->chan[n++] = one.chan[i];
            int w = snprintf(s->desc + dl, sizeof s->desc - dl, "%s%s", dl ? "," : "",
                             f->parts[one.part].channels[one.chan[i]].name);
            if (w > 0 && (size_t)w < sizeof s->desc - dl) dl += (size_t)w;
        }
        s->nchan = n;
    }
    if (n == 0) {
        snprintf(err, errlen, "--channels names nothing");
        return EAW_ERR_CHANNELS;
    }
    return EAW_OK;
}

/* ---- one image: open, select, load */

typedef struct image {
    const char *path;
    eaw_exr *f;
    selection sel;
    const eaw_part *part;
    const float *plane[MAXC];
} image;

/* The last trouble, for --json's error object (the run stops at its first). */
static char trouble_file[4096], trouble_what[2048];

static int trouble(const char *file, const char *what, const char *hint)
{
    fprintf(stderr, PROG ": %s: %s%s%s\n", file, what, hint ? "; " : "", hint ? hint : "");
    snprintf(trouble_file, sizeof trouble_file, "%s", file);
    snprintf(trouble_what, sizeof trouble_what, "%s", what);
    return EXIT_TROUBLE;
}

static int load_image(image *im, const options *o, int side)
{
    char err[1024] = "";
    eaw_result r = eaw_exr_open(im->path, o->max_memory, &im->f, err, sizeof err);
    if (r != EAW_OK) {
        const char *hint = r == EAW_ERR_LIMIT ? "raise --max-memory if the file is genuine"
                           : r == EAW_ERR_IO  ? "check the path and permissions"
                                              : "give an OpenEXR image";
        return trouble(im->path, err[0] ? err : eaw_result_string(r), hint);
    }
    r = select_channels(im->f, o, side, &im->sel, err, sizeof err);
    if (r != EAW_OK) return trouble(im->path, err[0] ? err : eaw_result_string(r), NULL);
    im->part = &im->f->parts[im->sel.part];
    const char *names[MAXC];
    for (int i = 0; i < im->sel.nchan; i++) {
        const eaw_channel *c = &im->part->channels[im->sel.chan[i]];
        if (c->type == EAW_PIXEL_UINT) {
            char what[300];
            snprintf(what, sizeof what, "channel '%s' holds integers (an ID pass), not colour",
                     c->name);
            return trouble(im->path, what, "choose float channels with --channels");
        }
        names[i] = c->name;
    }
    r = eaw_exr_load(im->f, im->sel.part, names, im->sel.nchan, err, sizeof err);
    if (r != EAW_OK)
        return trouble(im->path, err[0] ? err : eaw_result_string(r), "the file may be damaged");
    for (int i = 0; i < im->sel.nchan; i++) {
        im->plane[i] = im->part->channels[im->sel.chan[i]].data;
        if (!im->plane[i]) return trouble(im->path, "channel did not decode", NULL);
    }
    return EXIT_WITHIN;
}

static const char *chan_name(const image *im, int c)
{
    return im->part->channels[im->sel.chan[c]].name;
}

/* ---- pictures */

/* "err.png" -> "err.3.png" for the third of several tests. */
static void numbered_path(const char *path, int index, int count, char *out, size_t len)
{
    if (count <= 1) {
        snprintf(out, len, "%s", path);
        return;
    }
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash)) dot = path + strlen(path);
    snprintf(out, len, "%.*s.%d%s", (int)(dot - path), path, index + 1, dot);
}

/* NAME.png, any case, with a NAME: the writer is PNG only, and numbered_path puts the test's
 * number before the last dot. */
static int png_name(const char *path)
{
    const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
    size_t n = strlen(base);
    return n > 4 && !strcasecmp(base + n - 4, ".png");
}

/* Before any work: a picture must not replace an input or the other picture, and must be a
 * .png. Every numbered name is checked, since err.2.png may well be a test image. The inputs
 * are stat()ed once: a long sequence would otherwise stat n^2 times. */
static int check_pictures(const options *o, const char *ref, const char *const *tests, int ntests)
{
    const char *opt[2] = {"--diff-image", "--montage"}, *name[2] = {o->diff_image, o->montage};
    for (int k = 0; k < 2; k++)
        if (name[k] && !png_name(name[k]))
            return usage_error("%s: '%s' is not NAME.png (pictures are PNG files)", opt[k],
                               name[k]);
    if (name[0] && name[1] && eaw_same_path(name[0], name[1]))
        return usage_error("--diff-image '%s' and --montage '%s' are the same file; give each "
                           "its own",
                           name[0], name[1]);
    if (!name[0] && !name[1]) return EXIT_WITHIN;
    int nin = ntests + 1;
    struct stat *in = malloc(sizeof *in * (size_t)nin);
    char *exists = malloc((size_t)nin);
    if (!in || !exists) {
        free(in), free(exists);
        return trouble(PROG, "out of memory", NULL);
    }
    for (int i = 0; i < nin; i++)
        exists[i] = stat(i ? tests[i - 1] : ref, &in[i]) == 0;
    int rc = EXIT_WITHIN;
    for (int k = 0; k < 2 && !rc; k++)
        for (int t = 0; name[k] && t < ntests && !rc; t++) {
            char path[4096];
            struct stat st;
            numbered_path(name[k], t, ntests, path, sizeof path);
            int e = stat(path, &st) == 0;
            for (int i = 0; i < nin && !rc; i++) {
                const char *ip = i ? tests[i - 1] : ref;
                if (strcmp(path, ip) &&
                    !(e && exists[i] && st.st_dev == in[i].st_dev && st.st_ino == in[i].st_ino))
                    continue;
                if (ntests > 1)
                    rc = usage_error("%s %s: '%s' would overwrite the %s '%s'", opt[k], name[k],
                                     path, i ? "test image" : "reference", ip);
                else
                    rc = usage_error("%s: '%s' would overwrite the %s '%s'", opt[k], path,
                                     i ? "test image" : "reference", ip);
            }
        }
    free(in), free(exists);
    return rc;
}

/* The pictures this run has put in place: a run that ends in trouble removes them, so that it
 * never leaves the pictures of some tests of a set it did not finish. */
typedef struct written {
    char **path;
    int n;
} written;

static int remember(written *w, const char *path)
{
    char *p = strdup(path);
    if (!p) {
        unlink(path);
        return trouble(path, "out of memory", NULL);
    }
    w->path[w->n++] = p;
    return EXIT_WITHIN;
}

static void forget(written *w, int remove)
{
    for (int i = 0; i < w->n; i++) {
        if (remove) unlink(w->path[i]);
        free(w->path[i]);
    }
    free(w->path);
}

static int display_planes(const eaw_display *d, const image *im, const eaw_rect *rg, float *out[3],
                          char *err, size_t errlen)
{
    int w = im->part->width;
    size_t n = (size_t)rg->w * (size_t)rg->h;
    for (int c = 0; c < 3; c++) {
        int src = im->sel.nchan == 1 ? 0 : c;
        for (int j = 0; j < rg->h; j++)
            memcpy(out[c] + (size_t)j * (size_t)rg->w,
                   im->plane[src] + (size_t)(rg->y + j) * (size_t)w + (size_t)rg->x,
                   sizeof(float) * (size_t)rg->w);
    }
    return eaw_display_apply(d, (const float *const *)out, out, n, err, errlen) == EAW_OK;
}

/* ---- main */

enum {
    OPT_LAYER = 256,
    OPT_CHANNELS,
    OPT_CROP,
    OPT_PEAK,
    OPT_PPD,
    OPT_NO_SSIM,
    OPT_NO_FLIP,
    OPT_OCIO,
    OPT_DISPLAY,
    OPT_VIEW,
    OPT_JSON,
    OPT_CSV,
    OPT_FAIL,
    OPT_DIFF_IMAGE,
    OPT_DIFF_MAX,
    OPT_MONTAGE,
    OPT_MAX_MEMORY
};

static const struct option LONGOPTS[] = {{"layer", required_argument, 0, OPT_LAYER},
                                         {"channels", required_argument, 0, OPT_CHANNELS},
                                         {"color", required_argument, 0, OPT_CHANNELS},
                                         {"crop", required_argument, 0, OPT_CROP},
                                         {"peak", required_argument, 0, OPT_PEAK},
                                         {"ppd", required_argument, 0, OPT_PPD},
                                         {"no-ssim", no_argument, 0, OPT_NO_SSIM},
                                         {"no-flip", no_argument, 0, OPT_NO_FLIP},
                                         {"ocio", required_argument, 0, OPT_OCIO},
                                         {"display", required_argument, 0, OPT_DISPLAY},
                                         {"view", required_argument, 0, OPT_VIEW},
                                         {"json", no_argument, 0, OPT_JSON},
                                         {"csv", no_argument, 0, OPT_CSV},
                                         {"fail", required_argument, 0, OPT_FAIL},
                                         {"diff-image", required_argument, 0, OPT_DIFF_IMAGE},
                                         {"diff-max", required_argument, 0, OPT_DIFF_MAX},
                                         {"montage", required_argument, 0, OPT_MONTAGE},
                                         {"max-memory", required_argument, 0, OPT_MAX_MEMORY},
                                         {"help", no_argument, 0, 'h'},
                                         {"version", no_argument, 0, 'V'},
                                         {0, 0, 0, 0}};

static int parse_args(int argc, char **argv, options *o, int *first)
{
    memset(o, 0, sizeof *o);
    o->peak = 1.0;
    o->ppd = EAW_FLIP_DEFAULT_PPD;
    o->ssim = o->flip = 1;
    o->max_memory = default_max_memory();
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":hV", LONGOPTS, NULL)) != -1) {
        switch (c) {
        case OPT_LAYER:
            o->layer = optarg;
            break;
        case OPT_CHANNELS:
            o->channels = optarg;
            break;
        case OPT_CROP:
            if (!parse_crop(optarg, o->crop)) return EXIT_TROUBLE;
            o->crop_given = 1;
            break;
        case OPT_PEAK:
            if (!parse_positive("--peak", optarg, &o->peak)) return EXIT_TROUBLE;
            break;
        case OPT_PPD:
            if (!parse_double("--ppd", optarg, 1, MAX_PPD, &o->ppd)) return EXIT_TROUBLE;
            break;
        case OPT_NO_SSIM:
            o->ssim = 0;
            break;
        case OPT_NO_FLIP:
            o->flip = 0;
            break;
        case OPT_OCIO:
            o->ocio = optarg, o->display_metrics = 1;
            break;
        case OPT_DISPLAY:
            o->display = optarg, o->display_metrics = 1;
            break;
        case OPT_VIEW:
            o->view = optarg, o->display_metrics = 1;
            break;
        case OPT_JSON:
            o->json = 1;
            break;
        case OPT_CSV:
            o->csv = 1;
            break;
        case OPT_FAIL:
            if (!parse_fail(optarg, o)) return EXIT_TROUBLE;
            break;
        case OPT_DIFF_IMAGE:
            o->diff_image = optarg;
            break;
        case OPT_DIFF_MAX:
            if (!parse_positive("--diff-max", optarg, &o->diff_max)) return EXIT_TROUBLE;
            break;
        case OPT_MONTAGE:
            o->montage = optarg;
            break;
        case OPT_MAX_MEMORY:
            if (!parse_size(optarg, &o->max_memory)) return EXIT_TROUBLE;
            break;
        case 'h':
            usage(stdout);
            return -1;
        case 'V':
            printf(PROG " %s (libeaw %s)\n", EAW_VERSION_STRING, eaw_version());
            return -1;
        case ':':
            return usage_error("option '%s' needs a value", argv[optind - 1]);
        default:
            return usage_error("unknown option '%s'", argv[optind - 1]);
        }
    }
    if (o->json && o->csv) return usage_error("--json and --csv: choose one");
    /* A threshold on a metric that is turned off has no value, and n/a fails: the run could
     * only ever exit 1, so the combination is a usage error. */
    for (int k = 0; k < o->nfail; k++) {
        eaw_diff_metric id = o->fail[k].id;
        if ((id == EAW_DIFF_SSIM && !o->ssim) || (id == EAW_DIFF_FLIP && !o->flip))
            return usage_error("--fail %s and --no-%s: the metric is not computed, so the "
                               "threshold could never pass; drop one of them",
                               EAW_DIFF_METRIC_NAME[id], id == EAW_DIFF_SSIM ? "ssim" : "flip");
    }
    if (argc - optind < 2)
        return usage_error(argc - optind == 0 ? "no reference or test image"
                                              : "no test image after the reference");
    *first = optind;
    return EXIT_WITHIN;
}

/* Test images from the command line. Frame patterns (REF.####.exr) will expand here. */
static int collect_tests(int argc, char **argv, int first, const char ***tests, int *ntests)
{
    *ntests = argc - first;
    *tests = (const char **)&argv[first];
    return EXIT_WITHIN;
}

static int check_geometry(const image *ref, const image *t)
{
    const eaw_part *a = ref->part, *b = t->part;
    char what[700];
    if (ref->sel.nchan != t->sel.nchan) {
        snprintf(what, sizeof what, "%d channels selected here (%s), %d in the reference (%s)",
                 t->sel.nchan, t->sel.desc, ref->sel.nchan, ref->sel.desc);
        return trouble(t->path, what, "name the same number of channels with --channels");
    }
    if (a->width != b->width || a->height != b->height) {
        snprintf(what, sizeof what, "size %dx%d differs from the reference's %dx%d", b->width,
                 b->height, a->width, a->height);
        return trouble(t->path, what, "compare images of the same resolution");
    }
    if (memcmp(a->data_window, b->data_window, sizeof a->data_window)) {
        snprintf(what, sizeof what,
                 "data window (%d,%d)-(%d,%d) differs from the reference's (%d,%d)-(%d,%d)",
                 b->data_window[0], b->data_window[1], b->data_window[2], b->data_window[3],
                 a->data_window[0], a->data_window[1], a->data_window[2], a->data_window[3]);
        return trouble(t->path, what, "crop both to the same window (oiiotool --crop)");
    }
    return EXIT_WITHIN;
}

/* The hint after a picture could not be written: the directory only when writing failed (the
 * module that writes pictures may be missing instead, and its message says what to do). */
/* A hint for a picture that could not be written: the directory's, unless the message already
 * names another cause (a full disk is not helped by checking the directory). */
static const char *write_hint(eaw_result e, const char *err)
{
    if (e != EAW_ERR_IO) return NULL;
    if (strstr(err, "No space left") || strstr(err, "quota") || strstr(err, "Input/output"))
        return NULL;
    return "check the directory exists and is writable";
}

static int write_pictures(const options *o, const eaw_display *disp, const image *ref,
                          const image *t, const eaw_rect *rg, int index, int count, written *w)
{
    char err[1024] = "", path[4096];
    size_t n = (size_t)rg->w * (size_t)rg->h;
    float *map = malloc(sizeof(float) * n);
    if (!map) return trouble(t->path, "out of memory for the error map", NULL);
    eaw_metrics_error_map(ref->plane, t->plane, ref->sel.nchan, ref->part->width, ref->part->height,
                          rg, map);
    double vmax = o->diff_max;
    if (!(vmax > 0)) {
        vmax = 0;
        for (size_t k = 0; k < n; k++)
            if (map[k] > vmax) vmax = map[k];
        if (!(vmax > 0)) vmax = 1; /* no error at all: any scale shows black */
    }
    int rc = EXIT_WITHIN;
    if (o->diff_image) {
        numbered_path(o->diff_image, index, count, path, sizeof path);
        eaw_result e = eaw_write_error_map(path, map, rg->w, rg->h, vmax,
                                           "mean |test - ref| over channels", err, sizeof err);
        if (e != EAW_OK)
            rc = trouble(path, err, write_hint(e, err));
        else
            rc = remember(w, path);
    }
    if (o->montage && rc == EXIT_WITHIN) {
        float *buf = malloc(sizeof(float) * n * 6);
        if (!buf) {
            free(map);
            return trouble(t->path, "out of memory for the montage", NULL);
        }
        float *rp[3] = {buf, buf + n, buf + 2 * n},
              *tp[3] = {buf + 3 * n, buf + 4 * n, buf + 5 * n};
        if (!display_planes(disp, ref, rg, rp, err, sizeof err) ||
            !display_planes(disp, t, rg, tp, err, sizeof err)) {
            rc = trouble(o->montage, err, NULL);
        } else {
            const char *rb = strrchr(ref->path, '/'), *tb = strrchr(t->path, '/');
            char l0[300], l1[300], l2[100];
            snprintf(l0, sizeof l0, "ref: %s", rb ? rb + 1 : ref->path);
            snprintf(l1, sizeof l1, "test: %s", tb ? tb + 1 : t->path);
            snprintf(l2, sizeof l2, "error: mean |test - ref|");
            const char *const labels[3] = {l0, l1, l2};
            numbered_path(o->montage, index, count, path, sizeof path);
            eaw_result e =
                eaw_write_montage(path, (const float *const *)rp, (const float *const *)tp, map,
                                  rg->w, rg->h, vmax, labels, err, sizeof err);
            if (e != EAW_OK)
                rc = trouble(path, err, write_hint(e, err));
            else
                rc = remember(w, path);
        }
        free(buf);
    }
    free(map);
    return rc;
}

int main(int argc, char **argv)
{
    options o;
    int first = 0;
    int rc = parse_args(argc, argv, &o, &first);
    if (rc < 0) return EXIT_WITHIN; /* --help, --version */
    if (rc) return rc;
    const char **tests;
    int ntests;
    if ((rc = collect_tests(argc, argv, first + 1, &tests, &ntests))) return rc;
    if ((rc = check_pictures(&o, argv[first], tests, ntests))) return rc;
    /* Leftovers of a killed run into these pictures go, and a signal now leaves none of ours. */
    for (int i = 0; i < ntests; i++)
        for (int k = 0; k < 2; k++) {
            const char *pic = k ? o.montage : o.diff_image;
            char path[4096];
            if (!pic) continue;
            numbered_path(pic, i, ntests, path, sizeof path);
            eaw_tmp_guard(path, NULL);
        }

    /* The display transform is set up first: a bad --view is trouble before any work. */
    eaw_display *disp = NULL;
    char err[1024] = "";
    int need_disp = o.display_metrics || o.montage;
    if (need_disp &&
        eaw_display_open(o.ocio, o.display, o.view, &disp, err, sizeof err) != EAW_OK) {
        const char *cfg = o.ocio ? o.ocio : getenv("OCIO");
        return trouble(cfg && *cfg ? cfg : "display", err,
                       strstr(err, "OpenColorIO:")
                           ? "check that --ocio or $OCIO names a readable config.ocio"
                           : NULL);
    }
    const char *disp_desc = disp ? eaw_display_describe(disp) : "built-in linear to sRGB";

    image ref;
    memset(&ref, 0, sizeof ref);
    ref.path = argv[first];
    image *timg = calloc((size_t)ntests, sizeof *timg);
    eaw_diff_row *rows = calloc((size_t)ntests, sizeof *rows);
    written pics = {calloc(2 * (size_t)ntests, sizeof(char *)), 0};
    float *dbuf = NULL;
    if (!timg || !rows || !pics.path) {
        rc = trouble(PROG, "out of memory", NULL);
        goto out;
    }
    if ((rc = load_image(&ref, &o, 0))) goto out;
    const eaw_part *rp = ref.part;
    int origin[2] = {rp->data_window[0], rp->data_window[1]};
    eaw_rect rg = {0, 0, rp->width, rp->height};
    if (o.crop_given) {
        /* In 64 bits: X - origin and X + W overflow int for X near INT_MAX (that crashed). */
        long long x = (long long)o.crop[0] - origin[0], y = (long long)o.crop[1] - origin[1];
        if (x < 0 || y < 0 || x + o.crop[2] > rp->width || y + o.crop[3] > rp->height) {
            char what[300];
            snprintf(what, sizeof what,
                     "--crop %d,%d,%d,%d is not inside the data window (%d,%d)-(%d,%d)", o.crop[0],
                     o.crop[1], o.crop[2], o.crop[3], rp->data_window[0], rp->data_window[1],
                     rp->data_window[2], rp->data_window[3]);
            rc = trouble(ref.path, what, "give a region inside it");
            goto out;
        }
        rg = (eaw_rect){(int)x, (int)y, o.crop[2], o.crop[3]};
    }
    if ((o.display_metrics || o.montage) && ref.sel.nchan != 1 && ref.sel.nchan != 3) {
        rc = trouble(ref.path, "a display transform (and so the montage) needs 1 or 3 channels",
                     "select 1 or 3 with --channels, or drop --display/--view/--ocio/--montage");
        goto out;
    }
    eaw_metrics_opts mo;
    eaw_metrics_opts_default(&mo);
    mo.peak = o.peak, mo.ssim = o.ssim, mo.flip = o.flip, mo.flip_ppd = o.ppd;
    size_t n = (size_t)rg.w * (size_t)rg.h;
    float *rd[3] = {0}, *td[3] = {0};
    if (o.display_metrics) {
        dbuf = malloc(sizeof(float) * n * 6);
        if (!dbuf) {
            rc = trouble(PROG, "out of memory for the display planes", NULL);
            goto out;
        }
        for (int c = 0; c < 3; c++)
            rd[c] = dbuf + (size_t)c * n, td[c] = dbuf + (size_t)(3 + c) * n;
        if (!display_planes(disp, &ref, &rg, rd, err, sizeof err)) {
            rc = trouble(ref.path, err, NULL);
            goto out;
        }
    }
    int status = EXIT_WITHIN;
    for (int i = 0; i < ntests; i++) {
        image *t = &timg[i];
        t->path = tests[i];
        rows[i].path = tests[i];
        if ((rc = load_image(t, &o, 1)) || (rc = check_geometry(&ref, t))) goto out;
        eaw_display_planes dp, *dpp = NULL;
        if (o.display_metrics) {
            if (!display_planes(disp, t, &rg, td, err, sizeof err)) {
                rc = trouble(t->path, err, NULL);
                goto out;
            }
            /* The display planes are region-sized: metrics sees them through a full region. */
            for (int c = 0; c < 3; c++)
                dp.ref[c] = rd[c], dp.test[c] = td[c];
            dpp = &dp;
        }
        eaw_result r;
        if (dpp) {
            /* Crop the linear planes into region-sized copies so both inputs share a layout. */
            int nc = ref.sel.nchan;
            float *lin = malloc(sizeof(float) * n * 2 * (size_t)nc);
            if (!lin) {
                rc = trouble(t->path, "out of memory", NULL);
                goto out;
            }
            const float *lr[MAXC], *lt[MAXC];
            for (int c = 0; c < nc; c++) {
                float *a = lin + (size_t)(2 * c) * n, *b = lin + (size_t)(2 * c + 1) * n;
                for (int j = 0; j < rg.h; j++) {
                    size_t off = (size_t)(rg.y + j) * (size_t)rp->width + (size_t)rg.x;
                    memcpy(a + (size_t)j * (size_t)rg.w, ref.plane[c] + off,
                           sizeof(float) * (size_t)rg.w);
                    memcpy(b + (size_t)j * (size_t)rg.w, t->plane[c] + off,
                           sizeof(float) * (size_t)rg.w);
                }
                lr[c] = a, lt[c] = b;
            }
            r = eaw_metrics_compute(lr, lt, nc, rg.w, rg.h, NULL, dpp, &mo, &rows[i].m);
            rows[i].m.max_x += rows[i].m.max_x >= 0 ? rg.x : 0;
            rows[i].m.max_y += rows[i].m.max_y >= 0 ? rg.y : 0;
            free(lin);
        } else {
            r = eaw_metrics_compute(ref.plane, t->plane, ref.sel.nchan, rp->width, rp->height, &rg,
                                    NULL, &mo, &rows[i].m);
        }
        if (r != EAW_OK) {
            rc = trouble(t->path, eaw_result_string(r), NULL);
            goto out;
        }
        for (int k = 0; k < o.nfail; k++) {
            double v = eaw_diff_value(&rows[i].m, o.fail[k].id), th = o.fail[k].value;
            /* NaN (nothing finite to measure) is never within a threshold. */
            int bad = isnan(v) || (eaw_diff_higher_better(o.fail[k].id) ? v < th : v > th);
            if (bad) {
                rows[i].above[rows[i].nabove++] = k;
                status = EXIT_ABOVE;
                char b[64];
                eaw_diff_fmt(b, sizeof b, v);
                fprintf(stderr, PROG ": %s: %s = %s is %s the threshold %g\n", t->path,
                        EAW_DIFF_METRIC_NAME[o.fail[k].id], b,
                        eaw_diff_higher_better(o.fail[k].id) ? "below" : "above", th);
            }
        }
        if ((o.diff_image || o.montage) &&
            (rc = write_pictures(&o, disp, &ref, t, &rg, i, ntests, &pics)))
            goto out;
        /* A sequence must not hold every frame: keep the names, close the file. */
        rows[i].nchan = t->sel.nchan;
        for (int c = 0; c < t->sel.nchan; c++)
            snprintf(rows[i].chan[c], sizeof rows[i].chan[c], "%s", chan_name(t, c));
        eaw_exr_close(t->f);
        t->f = NULL;
    }
    eaw_diff_report rep = {.reference = ref.path,
                           .ref_desc = ref.sel.desc,
                           .ref_nchan = ref.sel.nchan,
                           .region = rg,
                           .origin = {origin[0], origin[1]},
                           .peak = o.peak,
                           .ppd = o.ppd,
                           .ssim = o.ssim,
                           .flip = o.flip,
                           .display_metrics = o.display_metrics,
                           .display_desc = disp_desc,
                           .fail = o.fail,
                           .nfail = o.nfail,
                           .rows = rows,
                           .nrows = ntests,
                           .status = status};
    for (int c = 0; c < ref.sel.nchan; c++)
        rep.ref_chan[c] = chan_name(&ref, c);
    if (o.json)
        eaw_diff_print_json(stdout, &rep);
    else if (o.csv)
        eaw_diff_print_csv(stdout, &rep);
    else
        eaw_diff_print_table(stdout, &rep);
    if (fflush(stdout) || ferror(stdout)) {
        rc = trouble("stdout", "could not write the report", NULL);
        goto out;
    }
    rc = status;
out:
    /* A script reading --json gets an object either way; usage errors (before this) get none. */
    if (rc == EXIT_TROUBLE && o.json && trouble_what[0]) {
        fputs("{\"status\": \"error\", \"file\": ", stdout);
        eaw_json_str(stdout, trouble_file);
        fputs(", \"error\": ", stdout);
        eaw_json_str(stdout, trouble_what);
        fputs("}\n", stdout);
    }
    forget(&pics, rc == EXIT_TROUBLE);
    free(dbuf);
    if (timg)
        for (int i = 0; i < ntests; i++)
            if (timg[i].f) eaw_exr_close(timg[i].f);
    if (ref.f) eaw_exr_close(ref.f);
    free(timg);
    free(rows);
    eaw_display_close(disp);
    return rc;
}
