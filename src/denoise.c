/* denoise.c: one frame end to end: open, map AOVs, decode, filter, write atomically. */
#include "denoise.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "auto.h"
#include "colorspace.h"
#include "frames.h"
#include "imageio.h"
#include "json.h"
#include "planes.h"
#include "preview_out.h"
#include "tmpfiles.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void eaw_denoise_opts_default(eaw_denoise_opts *o)
{
    memset(o, 0, sizeof *o);
    eaw_params_default(&o->params);
    eaw_write_options_default(&o->wopts);
    o->max_memory = eaw_default_max_memory();
}

size_t eaw_default_max_memory(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || size <= 0) return (size_t)4 << 30;
    return (size_t)pages * (size_t)size / 2;
}

/* Where a write of path lands. Outputs are replaced by renaming a temporary over them: a
 * symbolic link would itself be replaced by a regular file (farms link outputs to storage), so
 * the link's target is written instead; a FIFO, device or directory cannot be replaced that way
 * and is refused (check_paths does it before the input is read). */
static eaw_result write_target(const char *path, char *buf, size_t len, const char **target,
                               char *err, size_t errlen)
{
    struct stat sb;
    *target = path;
    if (lstat(path, &sb) != 0) return EAW_OK; /* a new file */
    if (S_ISLNK(sb.st_mode)) {
        char *real = realpath(path, NULL);
        if (real) {
            snprintf(buf, len, "%s", real);
            free(real);
        } else {
            /* A dangling link: its target, relative to the link's directory, is created. */
            char link[4096];
            ssize_t n = readlink(path, link, sizeof link - 1);
            if (n < 0) return EAW_OK;
            link[n] = 0;
            const char *slash = strrchr(path, '/');
            int k = link[0] == '/' || !slash
                        ? snprintf(buf, len, "%s", link)
                        : snprintf(buf, len, "%.*s%s", (int)(slash - path + 1), path, link);
            if (k < 0 || (size_t)k >= len) return EAW_OK; /* too long: the link is replaced */
        }
        *target = buf;
        /* The temporary goes beside the target: a signal must find it there too. */
        char dir[4096];
        if (eaw_dir_of(buf, dir, sizeof dir)) eaw_tmp_watch_dir(dir);
        if (stat(buf, &sb) != 0) return EAW_OK;
    }
    if (!S_ISREG(sb.st_mode)) {
        snprintf(err, errlen,
                 "is not a regular file (%s); outputs are replaced by rename, so give a file name",
                 S_ISFIFO(sb.st_mode)                         ? "a FIFO"
                 : S_ISDIR(sb.st_mode)                        ? "a directory"
                 : S_ISCHR(sb.st_mode) || S_ISBLK(sb.st_mode) ? "a device"
                                                              : "a special file");
        return EAW_ERR_IO;
    }
    return EAW_OK;
}

/* Neither -o nor --preview may replace an input, nor each other: the preview is written first,
 * so an output of the same name would replace it without a word. */
static eaw_result check_paths(const eaw_denoise_opts *o, char *err, size_t errlen,
                              const char **errfile)
{
    static const char *const what[2] = {"output", "preview"}, *const opt[2] = {"-o", "--preview"};
    const char *path[2] = {o->output, o->output ? o->preview : NULL};
    for (int w = 0; w < 2; w++) {
        if (!path[w]) continue;
        *errfile = path[w];
        if (eaw_same_path(o->input, path[w])) {
            snprintf(err, errlen, "%s would overwrite the input; choose another %s", what[w],
                     opt[w]);
            return EAW_ERR_ARG;
        }
        for (int k = 1; k < EAW_AOV_COUNT; k++)
            if (o->aov_file[k] && eaw_same_path(o->aov_file[k], path[w])) {
                snprintf(err, errlen, "%s would overwrite the %s input; choose another %s", what[w],
                         eaw_aov_kind_name((eaw_aov_kind)k), opt[w]);
                return EAW_ERR_ARG;
            }
    }
    if (path[1] && eaw_same_path(o->output, o->preview)) {
        snprintf(err, errlen, "preview would overwrite the output; choose another --preview");
        return EAW_ERR_ARG;
    }
    /* A FIFO or directory in the way is found before the input is read (exit 1, as at write). */
    for (int w = 0; w < 2; w++) {
        char buf[4096];
        const char *t;
        *errfile = path[w];
        if (path[w] && write_target(path[w], buf, sizeof buf, &t, err, errlen) != EAW_OK)
            return EAW_ERR_IO;
    }
    *errfile = o->input;
    return EAW_OK;
}

/* The data window of an AOV file must be the colour's, pixel for pixel. */
static eaw_result check_window(const eaw_part *c, const eaw_part *a, char *err, size_t errlen)
{
    if (c->width != a->width || c->height != a->height) {
        snprintf(err, errlen, "size %dx%d differs from the colour image's %dx%d", a->width,
                 a->height, c->width, c->height);
        return EAW_ERR_SIZE;
    }
    if (memcmp(c->data_window, a->data_window, sizeof c->data_window) != 0) {
        snprintf(err, errlen,
                 "data window (%d,%d)-(%d,%d) differs from the colour image's (%d,%d)-(%d,%d)",
                 a->data_window[0], a->data_window[1], a->data_window[2], a->data_window[3],
                 c->data_window[0], c->data_window[1], c->data_window[2], c->data_window[3]);
        return EAW_ERR_SIZE;
    }
    return EAW_OK;
}

/* Loads the channels of ref from f and points planes[] at them. */
static eaw_result load_ref(eaw_exr *f, const eaw_aov_ref *ref, const float *planes[3], char *err,
                           size_t errlen)
{
    const char *names[3];
    int n = eaw_aov_channel_names(f, ref, names);
    if (!n) return EAW_OK;
    eaw_result r = eaw_exr_load(f, ref->part, names, n, err, errlen);
    if (r != EAW_OK) return r;
    for (int i = 0; i < n; i++) {
        const eaw_channel *ch = &f->parts[ref->part].channels[ref->chan[i]];
        if (!ch->data) {
            snprintf(err, errlen, "channel %s is of type uint and cannot be used as %s", ch->name,
                     "an AOV");
            return EAW_ERR_CHANNELS;
        }
        planes[i] = ch->data;
    }
    return EAW_OK;
}

/* A frame between stages: the open inputs, the planes the filter reads, its output. */
struct eaw_denoise_job {
    const eaw_denoise_opts *o;
    eaw_denoise_stats *st;
    eaw_exr *files[EAW_AOV_COUNT]; /* [0] main input; [k] separate AOV file of kind k */
    eaw_frame frame;
    float *out[3];
    double t0;
    eaw_image_meta meta; /* of the colour input: kept by the output */
    eaw_colorspace *cs;  /* --colorspace, or NULL */
    float *background;   /* auto mode: 1 where Depth says there is no geometry (owned) */
    float *emission[3];  /* auto mode and --passes: Emit + Env of the colour's layer (owned) */
    eaw_passes passes;   /* --passes: the light passes and their filtered planes */
};

void eaw_denoise_job_free(eaw_denoise_job *j)
{
    if (!j) return;
    for (int i = 0; i < 3; i++)
        free(j->out[i]);
    for (int k = 0; k < EAW_AOV_COUNT; k++)
        eaw_exr_close(j->files[k]);
    eaw_colorspace_close(j->cs);
    free(j->background);
    for (int i = 0; i < 3; i++)
        free(j->emission[i]);
    eaw_passes_free(&j->passes);
    free(j);
}

/* Auto mode's background mask (DESIGN: Blender 3.4 writes Depth 1e10 there, Denoising Depth 0).
 * A zero Denoising Depth marks background only where the normal is zero too, once loaded. */
static eaw_result background_from_depth(eaw_denoise_job *j, const float *depth, int zero_is_bg,
                                        char *err, size_t errlen)
{
    size_t n = (size_t)j->frame.width * (size_t)j->frame.height;
    free(j->background);
    j->background = eaw_alloc_planes(n * sizeof(float), NULL);
    if (!j->background) {
        snprintf(err, errlen, "out of memory");
        return EAW_ERR_NOMEM;
    }
    const float *const *nr = j->frame.normal;
    for (size_t i = 0; i < n; i++) {
        int bg = zero_is_bg ? depth[i] == 0 : depth[i] >= 1e9f;
        if (bg && zero_is_bg && nr[0]) bg = nr[0][i] == 0 && nr[1][i] == 0 && nr[2][i] == 0;
        j->background[i] = (float)bg;
    }
    j->frame.background = j->background;
    return EAW_OK;
}

/* Auto mode: Blender's noise-free emission passes of the colour's layer (3.x Emit/Env, 4.x
 * Emission/Environment), summed into j->emission; absent passes are no error. */
static eaw_result load_emission(eaw_denoise_job *j, eaw_exr *in, int part, const char *layer,
                                int found[2], char *err, size_t errlen)
{
    static const char *const passes[2][2] = {{"Emit", "Emission"}, {"Env", "Environment"}};
    size_t n = (size_t)j->frame.width * (size_t)j->frame.height;
    for (int k = 0; k < 2; k++)
        for (int v = 0; v < 2; v++) {
            char nm[3][300];
            const char *names[3];
            for (int c = 0; c < 3; c++) {
                snprintf(nm[c], sizeof nm[c], "%s%s%s.%c", layer, layer[0] ? "." : "", passes[k][v],
                         "RGB"[c]);
                names[c] = nm[c];
                if (eaw_exr_find(&in->parts[part], nm[c]) < 0) names[0] = NULL;
            }
            if (!names[0]) continue;
            if (found) found[k] = 1;
            eaw_result r = eaw_exr_load(in, part, names, 3, err, errlen);
            if (r != EAW_OK) return r;
            for (int c = 0; c < 3; c++) {
                const float *d =
                    in->parts[part].channels[eaw_exr_find(&in->parts[part], nm[c])].data;
                if (!d) continue;
                if (!j->emission[c]) {
                    j->emission[c] = eaw_calloc_planes(n, sizeof(float));
                    if (!j->emission[c]) {
                        snprintf(err, errlen, "out of memory");
                        return EAW_ERR_NOMEM;
                    }
                }
                for (size_t i = 0; i < n; i++)
                    j->emission[c][i] += d[i];
            }
            break;
        }
    if (j->emission[0] && j->emission[1] && j->emission[2])
        for (int c = 0; c < 3; c++)
            j->frame.emission[c] = j->emission[c];
    return EAW_OK;
}

void eaw_denoise_warn(FILE *out, const eaw_denoise_opts *o, const eaw_denoise_stats *st)
{
    eaw_aov_warn(out, o->input, &st->map); /* AOVs left out: their channels are UINT */
    /* A --pass-sigma for a pass the file lacks did nothing: said, as the options that would do
     * nothing everywhere are (there a usage error; here it depends on the file). */
    for (int k = 0; o->passes && st->passes.enabled && k < EAW_LIGHT_COUNT; k++)
        if (o->pass_sigma[k] > 0 && st->passes.pass[k].status == EAW_PASS_ABSENT)
            fprintf(out, "eawdenoise: warning: %s: --pass-sigma %s: the file has no %s pass\n",
                    o->input, eaw_light_name(k), eaw_light_name(k));
    if (o->params.mode != EAW_MODE_AUTO || !st->report.albedo_rejected) return;
    const char *f = st->map_file[EAW_AOV_ALBEDO] ? st->map_file[EAW_AOV_ALBEDO] : o->input;
    fprintf(
        out,
        "eawdenoise: warning: %s: the albedo (%s, %s, %s in %s) does not explain the colour (its "
        "relative detail is %.2fx with it, more than %.2fx): not demodulated; "
        "--force-albedo uses it anyway\n",
        o->input, st->map_names[EAW_AOV_ALBEDO][0], st->map_names[EAW_AOV_ALBEDO][1],
        st->map_names[EAW_AOV_ALBEDO][2], f, st->report.albedo_detail, EAW_AUTO_ALBEDO_RATIO);
}
/* The names of the emission passes load_emission reads, appended to names; returns the count. */
static int emission_names(const eaw_exr *in, int part, const char *layer, char nm[12][300],
                          const char **names, int n)
{
    static const char *const passes[4] = {"Emit", "Emission", "Env", "Environment"};
    for (int k = 0; k < 4; k++)
        for (int c = 0; c < 3; c++) {
            char *d = nm[3 * k + c];
            snprintf(d, 300, "%s%s%s.%c", layer, layer[0] ? "." : "", passes[k], "RGB"[c]);
            if (eaw_exr_find(&in->parts[part], d) >= 0) names[n++] = d;
        }
    return n;
}

eaw_result eaw_denoise_read(const eaw_denoise_opts *o, eaw_denoise_stats *st,
                            eaw_denoise_job **jobp, char *err, size_t errlen, const char **errfile)
{
    eaw_result r = EAW_OK;
    double t0 = now();

    *jobp = NULL;
    memset(st, 0, sizeof *st);
    err[0] = 0;
    *errfile = o->input;
    r = check_paths(o, err, errlen, errfile);
    if (r != EAW_OK) return r;
    if (o->output && eaw_image_format_of(o->output) == EAW_FMT_UNKNOWN) {
        *errfile = o->output;
        snprintf(err, errlen,
                 "unknown output format: name the file .exr, .pfm, .hdr, .tif, .tiff or .png");
        return EAW_ERR_ARG;
    }
    if (o->output && o->preview) {
        eaw_preview_opts po = {o->preview, o->ocio, o->display, o->view, o->preview_compare};
        *errfile = o->preview;
        r = eaw_preview_check(&po, err, errlen);
        if (r != EAW_OK) return r;
        *errfile = o->input;
    }
    eaw_denoise_job *j = calloc(1, sizeof *j);
    if (!j) {
        snprintf(err, errlen, "out of memory");
        return EAW_ERR_NOMEM;
    }
    j->o = o;
    j->st = st;
    j->t0 = t0;
    eaw_exr **files = j->files;
    if (o->colorspace && o->output) {
        r = eaw_colorspace_open(o->ocio, o->colorspace, &j->cs, err, errlen);
        if (r != EAW_OK) goto fail;
    }

    r = eaw_image_open(o->input, o->max_memory, &files[0], &j->meta, err, errlen);
    if (r != EAW_OK) goto fail;
    eaw_exr *in = files[0];
    r = eaw_aov_detect(in, &o->ov, &st->map, err, errlen);
    if (r != EAW_OK) goto fail;
    const eaw_part *cpart = &in->parts[st->map.aov[EAW_AOV_COLOR].part];
    st->width = cpart->width;
    st->height = cpart->height;
    for (int k = 0; k < EAW_AOV_COUNT; k++)
        st->map_file[k] = o->input;

    for (int k = 1; k < EAW_AOV_COUNT; k++) {
        if (!o->aov_file[k]) continue;
        *errfile = o->aov_file[k];
        r = eaw_image_open(o->aov_file[k], o->max_memory, &files[k], NULL, err, errlen);
        if (r != EAW_OK) goto fail;
        eaw_aov_ref ref;
        r = eaw_aov_detect_one(files[k], (eaw_aov_kind)k, o->ov.pass[k], &ref, err, errlen);
        if (r != EAW_OK) goto fail;
        r = check_window(cpart, &files[k]->parts[ref.part], err, errlen);
        if (r != EAW_OK) goto fail;
        st->map.aov[k] = ref;
        st->map_file[k] = o->aov_file[k];
    }
    *errfile = o->input;
    if (o->passes) {
        r = eaw_passes_detect(in, st->map.layer, &j->passes, &st->passes, err, errlen);
        if (r != EAW_OK) goto fail;
    }
    if (o->list_out) {
        eaw_aov_print(o->list_out, in, &st->map);
        eaw_passes_list(o->list_out, in, st->map.layer);
        for (int k = 1; k < EAW_AOV_COUNT; k++)
            if (files[k])
                fprintf(o->list_out, "  %s from %s\n", eaw_aov_kind_name((eaw_aov_kind)k),
                        o->aov_file[k]);
        goto fail; /* nothing more to do: not a failure, r is EAW_OK */
    }

    /* Decode: everything when carrying the other passes to the output, else only what is used. */
    eaw_frame *frame = &j->frame;
    frame->width = st->width;
    frame->height = st->height;
    if (o->output && !o->only_color && eaw_image_format_of(o->output) == EAW_FMT_EXR) {
        for (int p = 0; p < in->nparts; p++) {
            r = eaw_exr_load(in, p, NULL, 0, err, errlen);
            if (r != EAW_OK) goto fail;
        }
    } else {
        /* One decode per part for every channel used: each eaw_exr_load call inflates every
         * chunk of the part again, whatever channels it keeps. */
        for (int p = 0; p < in->nparts; p++) {
            enum { MAXN = 3 * (EAW_AOV_COUNT + EAW_LIGHT_COUNT + EAW_LIGHT_GROUPS + 4) };
            const char *names[MAXN];
            int n = 0;
            for (int k = 0; k < EAW_AOV_COUNT; k++) {
                const eaw_aov_ref *ref = &st->map.aov[k];
                /* files[0] is this input itself: only k > 0 may come from a file of its own */
                if ((k && files[k]) || ref->part != p) continue;
                if (o->params.mode == EAW_MODE_LITERAL &&
                    (k == EAW_AOV_DEPTH || k == EAW_AOV_VARIANCE))
                    continue;
                if (k == EAW_AOV_ALPHA && !o->output && o->params.mode != EAW_MODE_AUTO) continue;
                n += eaw_aov_channel_names(in, ref, names + n);
            }
            if (o->passes) n = eaw_passes_channel_names(in, &j->passes, p, names, n, MAXN);
            /* Emit and Env in the same decode (load_emission then finds them loaded). */
            char emnm[12][300];
            if ((o->params.mode == EAW_MODE_AUTO || o->passes) &&
                p == st->map.aov[EAW_AOV_COLOR].part)
                n = emission_names(in, p, st->map.prefix, emnm, names, n);
            if (!n) continue;
            r = eaw_exr_load(in, p, names, n, err, errlen);
            if (r != EAW_OK) goto fail;
        }
    }
    const float *dummy[3];
    const float **slot[EAW_AOV_COUNT] = {
        frame->color, frame->normal, frame->position, frame->albedo, dummy, dummy, dummy};
    for (int k = 0; k < EAW_AOV_COUNT; k++) {
        const eaw_aov_ref *ref = &st->map.aov[k];
        eaw_exr *f = files[k] ? files[k] : in;
        if (ref->part < 0) continue;
        *errfile = st->map_file[k];
        /* Depth and variance are read for the report and the auto modes, not literal. */
        if (slot[k] == dummy && o->params.mode == EAW_MODE_LITERAL) continue;
        const float *planes[3] = {0};
        r = load_ref(f, ref, planes, err, errlen);
        if (r != EAW_OK) goto fail;
        if (slot[k] != dummy)
            for (int i = 0; i < ref->nchan; i++)
                slot[k][i] = planes[i];
        if (k == EAW_AOV_VARIANCE) frame->variance = planes[0];
        if (k == EAW_AOV_DEPTH && ref->nchan >= 1 && planes[0]) {
            r = background_from_depth(j, planes[0], ref->background_zero, err, errlen);
            if (r != EAW_OK) goto fail;
        }
        const char *names[3];
        int n = eaw_aov_channel_names(f, ref, names);
        for (int i = 0; i < n; i++)
            snprintf(st->map_names[k][i], sizeof st->map_names[k][i], "%s", names[i]);
    }
    *errfile = o->input;
    if (o->params.mode == EAW_MODE_AUTO || o->passes) {
        int found[2] = {0, 0};
        r = load_emission(j, in, st->map.aov[EAW_AOV_COLOR].part, st->map.prefix, found, err,
                          errlen);
        if (r != EAW_OK) goto fail;
        st->passes.has_emit = found[0];
        st->passes.has_env = found[1];
    }
    if (o->passes) {
        r = eaw_passes_bind(in, &j->passes, err, errlen);
        if (r != EAW_OK) goto fail;
    }
    {
        const char *names[3];
        int n = eaw_aov_channel_names(in, &st->map.aov[EAW_AOV_ALPHA], names);
        if (n)
            snprintf(st->map_names[EAW_AOV_ALPHA][0], sizeof st->map_names[0][0], "%s", names[0]);
        if (n && (o->output || o->params.mode == EAW_MODE_AUTO)) {
            r = eaw_exr_load(in, st->map.aov[EAW_AOV_ALPHA].part, names, 1, err, errlen);
            if (r != EAW_OK) goto fail;
            /* Auto mode passes alpha-0 pixels through untouched (eaw_frame.alpha). */
            const eaw_part *ap = &in->parts[st->map.aov[EAW_AOV_ALPHA].part];
            int ac = eaw_exr_find(ap, names[0]);
            if (o->params.mode == EAW_MODE_AUTO && ac >= 0) frame->alpha = ap->channels[ac].data;
        }
    }
    if (j->cs) {
        /* Filtering needs linear radiance; the output goes back to the input's encoding. */
        size_t npix = (size_t)st->width * (size_t)st->height;
        float *rgb[3] = {(float *)frame->color[0], (float *)frame->color[1],
                         (float *)frame->color[2]};
        r = eaw_colorspace_to_linear(j->cs, rgb, npix, err, errlen);
        if (r != EAW_OK) goto fail;
        if (!j->meta.colorspace[0]) /* the output is in that space too: say so */
            snprintf(j->meta.colorspace, sizeof j->meta.colorspace, "%s", o->colorspace);
    }
    if (o->passes) {
        r = eaw_passes_check(&j->passes, frame->color, (const float *const *)j->emission,
                             (size_t)st->width * (size_t)st->height, &st->passes, err, errlen);
        if (r != EAW_OK) goto fail;
    }
    st->t_read = now() - t0;
    st->t_total = now() - t0;
    if (!o->output) goto fail; /* read only: done */
    *jobp = j;
    return EAW_OK;

fail:
    st->t_total = now() - t0;
    eaw_denoise_job_free(j);
    return r;
}

eaw_result eaw_denoise_filter(eaw_denoise_job *j, char *err, size_t errlen, const char **errfile)
{
    const eaw_denoise_opts *o = j->o;
    eaw_denoise_stats *st = j->st;
    double t1 = now();
    *errfile = o->input;
    size_t npix = (size_t)st->width * (size_t)st->height;
    for (int i = 0; i < 3; i++) {
        j->out[i] = eaw_alloc_planes(npix * sizeof(float), NULL);
        if (!j->out[i]) {
            snprintf(err, errlen, "out of memory for a %dx%d image", st->width, st->height);
            return EAW_ERR_NOMEM;
        }
    }
    eaw_result r;
    if (o->passes) {
        r = eaw_passes_run(&j->passes, &j->frame, (const float *const *)j->emission, &o->params,
                           o->pass_sigma, o->ws, j->out, &st->passes, &st->report, err, errlen);
        if (r != EAW_OK) return r;
        st->t_filter = now() - t1;
        return EAW_OK;
    }
    r = eaw_filter_ws(&j->frame, j->out, &o->params, &st->report, o->ws);
    if (r != EAW_OK) {
        snprintf(err, errlen, "filter failed: %s", eaw_result_string(r));
        return r;
    }
    st->t_filter = now() - t1;
    return EAW_OK;
}

eaw_result eaw_denoise_write(eaw_denoise_job *j, char *err, size_t errlen, const char **errfile)
{
    const eaw_denoise_opts *o = j->o;
    eaw_denoise_stats *st = j->st;
    eaw_exr *in = j->files[0];
    eaw_result r = EAW_OK;
    double t2 = now();
    size_t npix = (size_t)st->width * (size_t)st->height;
    int preview_written = 0;
    char outbuf[4096], pvbuf[4096];
    const char *outpath = o->output, *pvpath = o->preview;
    *errfile = o->output;
    r = write_target(o->output, outbuf, sizeof outbuf, &outpath, err, errlen);
    if (r != EAW_OK) return r;
    if (o->preview) {
        *errfile = o->preview;
        r = write_target(o->preview, pvbuf, sizeof pvbuf, &pvpath, err, errlen);
        if (r != EAW_OK) return r;
    }
    if (o->preview) {
        eaw_preview_opts po = {pvpath, o->ocio, o->display, o->view, o->preview_compare};
        *errfile = o->preview;
        r = eaw_preview_write(&po, st->width, st->height, j->frame.color,
                              (const float *const *)j->out, err, errlen);
        if (r != EAW_OK) return r;
        preview_written = 1;
    }
    if (j->cs) {
        *errfile = o->output;
        r = eaw_colorspace_from_linear(j->cs, j->out, npix, err, errlen);
        if (r != EAW_OK) return r;
    }

    /* Write: the input's parts with the colour replaced in place, or the colour alone. */
    const eaw_aov_ref *c = &st->map.aov[EAW_AOV_COLOR];
    const eaw_aov_ref *a = &st->map.aov[EAW_AOV_ALPHA];
    const eaw_part *cpart = &in->parts[c->part];
    int nw = o->only_color ? 1 : in->nparts;
    eaw_part *wparts = calloc((size_t)nw, sizeof *wparts);
    if (!wparts) {
        r = EAW_ERR_NOMEM;
        goto done;
    }
    for (int p = 0; p < nw; p++) {
        const eaw_part *src = o->only_color ? cpart : &in->parts[p];
        wparts[p] = *src;
        wparts[p].channels = calloc((size_t)src->nchannels, sizeof(eaw_channel));
        if (!wparts[p].channels) {
            r = EAW_ERR_NOMEM;
            goto done;
        }
        int m = 0;
        for (int ch = 0; ch < src->nchannels; ch++) {
            int part = o->only_color ? c->part : p;
            int is_color = -1;
            for (int i = 0; i < 3; i++)
                if (part == c->part && ch == c->chan[i]) is_color = i;
            int is_alpha = part == a->part && ch == a->chan[0];
            if (o->only_color && is_color < 0 && !is_alpha) continue;
            eaw_channel cc = src->channels[ch];
            const float *pass = o->passes ? eaw_passes_output(&j->passes, part, ch) : NULL;
            if (is_color >= 0 || pass) {
                cc.data = is_color >= 0 ? j->out[is_color] : (float *)pass;
                cc.udata = NULL;
                cc.type = o->half ? EAW_PIXEL_HALF : EAW_PIXEL_FLOAT;
                if (!o->half && src->channels[ch].type == EAW_PIXEL_HALF)
                    cc.type = EAW_PIXEL_HALF; /* keep the input's precision */
            }
            wparts[p].channels[m++] = cc;
        }
        wparts[p].nchannels = m;
    }
    *errfile = o->output;
    const float *alpha = NULL;
    if (a->part >= 0 && in->parts[a->part].channels[a->chan[0]].data)
        alpha = in->parts[a->part].channels[a->chan[0]].data;
    eaw_image_out io = {.parts = wparts,
                        .nparts = nw,
                        .src = in,
                        .wopts = &o->wopts,
                        .width = st->width,
                        .height = st->height,
                        .rgb = {j->out[0], j->out[1], j->out[2]},
                        .alpha = alpha,
                        .meta = &j->meta};
    r = eaw_image_write(outpath, &io, err, errlen);
    if (r != EAW_OK) goto done;
    st->t_write = now() - t2;

done:
    /* The preview is written first (before the output's colour space conversion, in place): a
     * failed output takes it back, so that exit 1 leaves no file of this frame behind. */
    if (r != EAW_OK && preview_written) unlink(pvpath);
    st->t_total = now() - j->t0;
    if (wparts)
        for (int p = 0; p < nw; p++)
            free(wparts[p].channels);
    free(wparts);
    return r;
}

eaw_result eaw_denoise_file(const eaw_denoise_opts *o, eaw_denoise_stats *st, char *err,
                            size_t errlen, const char **errfile)
{
    eaw_denoise_job *j = NULL;
    eaw_result r = eaw_denoise_read(o, st, &j, err, errlen, errfile);
    if (r != EAW_OK || !j) return r;
    r = eaw_denoise_filter(j, err, errlen, errfile);
    if (r == EAW_OK) r = eaw_denoise_write(j, err, errlen, errfile);
    st->t_total = now() - j->t0;
    eaw_denoise_job_free(j);
    return r;
}

void eaw_denoise_json(FILE *out, const eaw_denoise_opts *o, const eaw_denoise_stats *st)
{
    const eaw_params *p = &o->params;
    fputs("{\"input\": ", out);
    eaw_json_str(out, o->input);
    fputs(", \"output\": ", out);
    eaw_json_str(out, o->output);
    fprintf(out, ", \"width\": %d, \"height\": %d, \"layer\": ", st->width, st->height);
    eaw_json_str(out, st->map.layer);
    fputs(", \"mapping\": {", out);
    for (int k = 0; k < EAW_AOV_COUNT; k++) {
        fprintf(out, "%s\"%s\": ", k ? ", " : "", eaw_aov_kind_name((eaw_aov_kind)k));
        if (!st->map_names[k][0][0]) {
            fputs("null", out);
            continue;
        }
        fputs("{\"file\": ", out);
        eaw_json_str(out, st->map_file[k]);
        fputs(", \"channels\": [", out);
        for (int i = 0; i < 3 && st->map_names[k][i][0]; i++) {
            if (i) fputs(", ", out);
            eaw_json_str(out, st->map_names[k][i]);
        }
        fputs("]", out);
        if (k == EAW_AOV_NORMAL)
            fprintf(out, ", \"space\": \"%s\"", st->map.aov[k].camera_space ? "camera" : "world");
        fputs("}", out);
    }
    fprintf(out, "}, \"params\": {\"mode\": \"%s\", \"levels\": %d, \"sigma_color\": ",
            p->mode == EAW_MODE_LITERAL ? "literal" : "auto", p->levels);
    eaw_json_num(out, st->report.sigma_color);
    fputs(", \"sigma_normal\": ", out);
    eaw_json_num(out, st->report.sigma_normal);
    fputs(", \"sigma_position\": ", out);
    eaw_json_num(out, st->report.sigma_position);
    fprintf(out, ", \"isa\": \"%s\", \"threads\": %d, \"color_distance\": \"%s\"}",
            eaw_isa_name(st->report.isa_used),
            st->report.threads_used > 0 ? st->report.threads_used : p->threads,
            p->color_distance == EAW_COLOR_DISTANCE_LOG ? "log" : "linear");
    fprintf(out, ", \"levels_run\": %d, \"nonfinite_in\": %lld", st->report.levels_run,
            st->report.nonfinite_in);
    if (p->mode == EAW_MODE_AUTO) {
        static const char *const vs[] = {"none", "aov", "moments", "mad"};
        const eaw_report *r = &st->report;
        fputs(", \"auto\": {\"sigma_luminance\": ", out);
        eaw_json_num(out, r->sigma_luminance);
        fputs(", \"position_footprint\": ", out);
        eaw_json_num(out, r->position_footprint);
        fprintf(out, ", \"clamped_pixels\": %lld, \"albedo_rejected\": %s, \"albedo_detail\": ",
                r->pixels_clamped, r->albedo_rejected ? "true" : "false");
        eaw_json_num(out, r->albedo_detail);
        fprintf(out,
                ", \"variance\": \"%s\", \"levels_auto\": %s, \"skipped\": {\"background_pixels\": "
                "%lld, \"noise_free_pixels\": %lld, \"tiles\": %lld, \"tiles_total\": %lld, "
                "\"normal_term\": %s, \"position_term\": %s, \"albedo\": %s, \"levels\": %d, "
                "\"alpha_zero_pixels\": %lld, \"outer_ring_levels\": %d}}",
                vs[r->variance_source & 3], p->levels_auto ? "true" : "false", r->pixels_background,
                r->pixels_noise_free, r->tiles_skipped, r->tiles_total,
                r->terms_skipped & 1 ? "true" : "false", r->terms_skipped & 2 ? "true" : "false",
                r->terms_skipped & 4 ? "true" : "false", p->levels - r->levels_run,
                r->pixels_alpha_zero, r->levels_inner);
    }
    eaw_passes_json(out, &st->passes);
    fputs(", \"seconds\": {\"read\": ", out);
    eaw_json_num(out, st->t_read);
    fputs(", \"filter\": ", out);
    eaw_json_num(out, st->t_filter);
    fputs(", \"write\": ", out);
    eaw_json_num(out, st->t_write);
    fputs(", \"total\": ", out);
    eaw_json_num(out, st->t_total);
    fputs("}}\n", out);
}
