/* aov.c: maps EXR channel names to the AOVs the filter needs (DESIGN "channel conventions"). */
#include "aov.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* Candidate pass names per kind, in order of preference. Blender 3.x short names and 4.x long
 * names both appear; "" is a single-layer file's root channels (R,G,B / Z). "Noisy Image" comes
 * before "Combined" because when Blender writes it, Combined has already been denoised. */
static const char *const color_passes[] = {"Noisy Image", "Combined", "",       "rgba",
                                           "rgb",         "color",    "beauty", NULL};
static const char *const normal_passes[] = {"Normal", "Denoising Normal", "N", "normal",
                                            "nrm",    "normals",          NULL};
static const char *const position_passes[] = {"Position", "P", "position", "pos", "Pworld", NULL};
static const char *const albedo_passes[] = {"Denoising Albedo", "DiffCol", "Diffuse Color",
                                            "albedo",           "alb",     NULL};
static const char *const depth_passes[] = {"Depth", "", "Denoising Depth", "depth", "Z", NULL};
static const char *const variance_passes[] = {"Variance", "variance", "var", NULL};

static const char *const *const passes_of[EAW_AOV_COUNT] = {
    color_passes,    normal_passes, position_passes, albedo_passes, depth_passes,
    variance_passes, NULL};

/* Suffix sets tried for each kind; a 3-vector may be stored as X,Y,Z or R,G,B. */
static const char *const rgb[] = {"R", "G", "B"};
static const char *const xyz[] = {"X", "Y", "Z"};
static const char *const lrgb[] = {"r", "g", "b"};
static const char *const lxyz[] = {"x", "y", "z"};
static const char *const *const vec_suffixes[] = {rgb, xyz, lrgb, lxyz, NULL};
static const char *const *const vec_suffixes_xyz_first[] = {xyz, rgb, lxyz, lrgb, NULL};
static const char *const scalar_suffixes[] = {"Z", "V", "Y", "R", "z", "v", "y", "r", NULL};

const char *eaw_aov_kind_name(eaw_aov_kind kind)
{
    static const char *const names[EAW_AOV_COUNT] = {"color", "normal",   "position", "albedo",
                                                     "depth", "variance", "alpha"};
    return (kind >= 0 && kind < EAW_AOV_COUNT) ? names[kind] : "?";
}

static void fmt(char *err, size_t errlen, const char *f, ...)
{
    if (!err || !errlen) return;
    va_list ap;
    va_start(ap, f);
    vsnprintf(err, errlen, f, ap);
    va_end(ap);
}

static void ref_clear(eaw_aov_ref *r)
{
    memset(r, 0, sizeof *r);
    r->part = -1;
    r->chan[0] = r->chan[1] = r->chan[2] = -1;
}

/* The view layer a channel belongs to: the text before the first dot of a Layer.Pass.Chan name;
 * "" for Pass.Chan and bare names. Parts of a multi-part file are passes, not view layers. */
static void channel_layer(const char *name, char *layer, size_t n)
{
    const char *last = strrchr(name, '.');
    const char *first = strchr(name, '.');
    layer[0] = 0;
    if (last && first && first != last) snprintf(layer, n, "%.*s", (int)(first - name), name);
}

/* Whether a part's name says it holds some AOV other than colour (a part per pass). */
static int aov_part(const eaw_part *p)
{
    if (!p->name) return 0;
    for (int k = EAW_AOV_NORMAL; k < EAW_AOV_ALPHA; k++)
        for (int i = 0; passes_of[k][i]; i++)
            if (passes_of[k][i][0] && strcasecmp(p->name, passes_of[k][i]) == 0) return 1;
    return 0;
}

/* Channel index of (layer, pass, suffix) in `part`, or -1. A part named after the pass may
 * store its channels with the bare suffix (X, Y, Z). */
static int lookup(const eaw_exr *f, int part, const char *layer, const char *pass,
                  const char *suffix)
{
    char name[512];
    const eaw_part *p = &f->parts[part];
    if (!pass[0]) return layer[0] || aov_part(p) ? -1 : eaw_exr_find(p, suffix);
    if (layer[0]) {
        snprintf(name, sizeof name, "%s.%s.%s", layer, pass, suffix);
        return eaw_exr_find(p, name);
    }
    snprintf(name, sizeof name, "%s.%s", pass, suffix);
    int i = eaw_exr_find(p, name);
    if (i < 0 && f->nparts > 1 && p->name && strcasecmp(p->name, pass) == 0)
        i = eaw_exr_find(p, suffix);
    return i;
}

/* Try one pass name in one layer for a kind; fills ref on success. */
static int try_pass(const eaw_exr *f, eaw_aov_kind kind, const char *layer, const char *pass,
                    eaw_aov_ref *ref)
{
    for (int part = 0; part < f->nparts; part++) {
        if (kind == EAW_AOV_DEPTH || kind == EAW_AOV_VARIANCE) {
            for (int s = 0; scalar_suffixes[s]; s++) {
                /* A root "R" or "Y" is colour or luminance, not depth: only Z at the root. */
                if (!pass[0] && strcmp(scalar_suffixes[s], "Z") != 0) continue;
                int c = lookup(f, part, layer, pass, scalar_suffixes[s]);
                if (c < 0) continue;
                ref_clear(ref);
                ref->part = part;
                ref->nchan = 1;
                ref->chan[0] = c;
                ref->background_zero = strcasecmp(pass, "Denoising Depth") == 0;
                goto found;
            }
            continue;
        }
        const char *const *const *sets = (kind == EAW_AOV_NORMAL || kind == EAW_AOV_POSITION)
                                             ? vec_suffixes_xyz_first
                                             : vec_suffixes;
        for (int s = 0; sets[s]; s++) {
            int c[3];
            int k;
            for (k = 0; k < 3; k++) {
                c[k] = lookup(f, part, layer, pass, sets[s][k]);
                if (c[k] < 0) break;
            }
            if (k < 3) continue;
            ref_clear(ref);
            ref->part = part;
            ref->nchan = 3;
            memcpy(ref->chan, c, sizeof c);
            ref->camera_space = strcasecmp(pass, "Denoising Normal") == 0;
            goto found;
        }
    }
    return 0;
found:
    if (!pass[0])
        snprintf(ref->pass, sizeof ref->pass, "(root channels)");
    else if (layer[0])
        snprintf(ref->pass, sizeof ref->pass, "%s.%s", layer, pass);
    else
        snprintf(ref->pass, sizeof ref->pass, "%s", pass);
    return 1;
}

/* Distinct "Layer.Pass" prefixes of the file, comma-separated, for error messages. */
/* 1 when some channel NAME.R (or .X) has its NAME.G and NAME.B (.Y and .Z) in the same part. */
static int has_triplet(const eaw_exr *f)
{
    static const char *const sets[2][3] = {{"R", "G", "B"}, {"X", "Y", "Z"}};
    for (int p = 0; p < f->nparts; p++)
        for (int c = 0; c < f->parts[p].nchannels; c++) {
            const char *name = f->parts[p].channels[c].name, *last = strrchr(name, '.');
            const char *comp = last ? last + 1 : name;
            for (int s = 0; s < 2; s++) {
                if (strcasecmp(comp, sets[s][0]) != 0) continue;
                int found = 1;
                for (int k = 1; k < 3 && found; k++) {
                    char other[512];
                    snprintf(other, sizeof other, "%.*s%s", (int)(comp - name), name, sets[s][k]);
                    found = eaw_exr_find(&f->parts[p], other) >= 0;
                    if (!found && comp[0] >= 'a') { /* lower case: beauty.r, beauty.g */
                        snprintf(other, sizeof other, "%.*s%c", (int)(comp - name), name,
                                 sets[s][k][0] - 'A' + 'a');
                        found = eaw_exr_find(&f->parts[p], other) >= 0;
                    }
                }
                if (found) return 1;
            }
        }
    return 0;
}

static void list_passes(const eaw_exr *f, char *out, size_t n)
{
    enum { MAXSEEN = 40 };
    char seen[MAXSEEN][128];
    int count = 0;
    out[0] = 0;
    for (int p = 0; p < f->nparts; p++) {
        for (int c = 0; c < f->parts[p].nchannels; c++) {
            const char *name = f->parts[p].channels[c].name;
            const char *last = strrchr(name, '.');
            char prefix[128];
            if (last)
                snprintf(prefix, sizeof prefix, "%.*s", (int)(last - name), name);
            else
                snprintf(prefix, sizeof prefix, "%s", name);
            int dup = 0;
            for (int i = 0; i < count && !dup; i++)
                dup = strcmp(seen[i], prefix) == 0;
            if (dup) continue;
            if (count == MAXSEEN) {
                strncat(out, ", ...", n - strlen(out) - 1);
                return;
            }
            snprintf(seen[count], sizeof seen[count], "%s", prefix);
            if (count) strncat(out, ", ", n - strlen(out) - 1);
            strncat(out, prefix, n - strlen(out) - 1);
            count++;
        }
    }
}

/* The view layers that hold a colour pass. */
static int color_layers(const eaw_exr *f, char layers[][128], int max)
{
    int n = 0;
    for (int p = 0; p < f->nparts; p++) {
        for (int c = 0; c < f->parts[p].nchannels; c++) {
            char layer[128];
            channel_layer(f->parts[p].channels[c].name, layer, sizeof layer);
            int seen = 0;
            for (int i = 0; i < n; i++)
                seen |= strcmp(layers[i], layer) == 0;
            if (seen) continue;
            eaw_aov_ref r;
            int has = 0;
            for (int k = 0; color_passes[k] && !has; k++)
                has = try_pass(f, EAW_AOV_COLOR, layer, color_passes[k], &r);
            if (has && n < max) snprintf(layers[n++], 128, "%s", layer);
        }
    }
    return n;
}

/* Resolve an explicit pass: "Layer.Pass" as written, else "Pass" within layer. */
static int resolve_override(const eaw_exr *f, eaw_aov_kind kind, const char *layer,
                            const char *spec, eaw_aov_ref *ref)
{
    if (try_pass(f, kind, layer, spec, ref)) return 1;
    const char *dot = strchr(spec, '.');
    if (dot) {
        char l[128];
        size_t len = (size_t)(dot - spec);
        if (len >= sizeof l) len = sizeof l - 1;
        memcpy(l, spec, len);
        l[len] = 0;
        if (try_pass(f, kind, l, dot + 1, ref)) return 1;
    }
    return try_pass(f, kind, "", spec, ref);
}

static eaw_result detect_kind(const eaw_exr *f, eaw_aov_kind kind, const char *layer,
                              const char *override, eaw_aov_ref *ref, char *err, size_t errlen)
{
    ref_clear(ref);
    if (override) {
        if (resolve_override(f, kind, layer, override, ref)) return EAW_OK;
        char passes[2048];
        list_passes(f, passes, sizeof passes);
        fmt(err, errlen, "no %s channels '%s' (.R/.G/.B or .X/.Y/.Z); passes in the file: %s",
            eaw_aov_kind_name(kind), override, passes);
        return EAW_ERR_CHANNELS;
    }
    const char *const *cands = passes_of[kind];
    for (int k = 0; cands && cands[k]; k++)
        if (try_pass(f, kind, layer, cands[k], ref)) return EAW_OK;
    return EAW_OK; /* absent is fine for everything but colour; the caller checks */
}

eaw_result eaw_aov_detect(const eaw_exr *f, const eaw_aov_overrides *ov, eaw_aov_map *map,
                          char *err, size_t errlen)
{
    static const eaw_aov_overrides none;
    if (!f || !map) return EAW_ERR_ARG;
    if (!ov) ov = &none;
    memset(map, 0, sizeof *map);
    for (int k = 0; k < EAW_AOV_COUNT; k++)
        ref_clear(&map->aov[k]);

    char layers[16][128];
    int nl = color_layers(f, layers, 16);
    if (ov->layer) {
        int found = 0;
        for (int i = 0; i < nl; i++)
            found |= strcmp(layers[i], ov->layer) == 0;
        if (!found && !ov->pass[EAW_AOV_COLOR]) {
            char list[1024] = "";
            for (int i = 0; i < nl; i++) {
                strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, layers[i][0] ? layers[i] : "(root)", sizeof list - strlen(list) - 1);
            }
            fmt(err, errlen, "no view layer '%s' with colour; layers with colour: %s", ov->layer,
                nl ? list : "none");
            return EAW_ERR_CHANNELS;
        }
        snprintf(map->layer, sizeof map->layer, "%s", ov->layer);
    } else if (nl > 1 && !ov->pass[EAW_AOV_COLOR]) {
        char list[1024] = "";
        for (int i = 0; i < nl; i++) {
            strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
            strncat(list, layers[i][0] ? layers[i] : "(root)", sizeof list - strlen(list) - 1);
        }
        fmt(err, errlen, "%d view layers with colour (%s); pick one with --layer NAME", nl, list);
        return EAW_ERR_CHANNELS;
    } else if (nl == 1) {
        snprintf(map->layer, sizeof map->layer, "%s", layers[0]);
    }

    for (int k = 0; k < EAW_AOV_ALPHA; k++) {
        eaw_result r =
            detect_kind(f, (eaw_aov_kind)k, map->layer, ov->pass[k], &map->aov[k], err, errlen);
        if (r != EAW_OK) return r;
    }
    eaw_aov_ref *c = &map->aov[EAW_AOV_COLOR];
    if (c->part < 0) {
        char passes[2048];
        list_passes(f, passes, sizeof passes);
        /* --color helps only if some pass has three components to be the colour. */
        fmt(err, errlen,
            "no colour channels (Combined.R/G/B, Noisy Image or R,G,B); passes in the file: %s; "
            "%s",
            passes,
            has_triplet(f) ? "say which with --color LAYER.PASS"
                           : "none has three channels (.R/.G/.B or .X/.Y/.Z) to be the colour");
        return EAW_ERR_CHANNELS;
    }
    /* Alpha sits beside the colour channels: same prefix, suffix A. */
    const char *rname = f->parts[c->part].channels[c->chan[0]].name;
    char aname[512];
    snprintf(aname, sizeof aname, "%s", rname);
    char *dot = strrchr(aname, '.');
    size_t off = dot ? (size_t)(dot - aname + 1) : 0;
    snprintf(aname + off, sizeof aname - off, "%s", (rname[off] == 'r') ? "a" : "A");
    int a = eaw_exr_find(&f->parts[c->part], aname);
    if (a >= 0) {
        eaw_aov_ref *ar = &map->aov[EAW_AOV_ALPHA];
        ar->part = c->part;
        ar->nchan = 1;
        ar->chan[0] = a;
        snprintf(ar->pass, sizeof ar->pass, "%.159s", aname);
    }
    return EAW_OK;
}

eaw_result eaw_aov_detect_one(const eaw_exr *f, eaw_aov_kind kind, const char *pass,
                              eaw_aov_ref *ref, char *err, size_t errlen)
{
    char layers[16][128];
    int nl = color_layers(f, layers, 16);
    const char *layer = nl == 1 ? layers[0] : "";
    eaw_result r = detect_kind(f, kind, layer, pass, ref, err, errlen);
    if (r != EAW_OK || ref->part >= 0) return r;
    /* An AOV image of its own, as POV-Ray or OIDN users make them: the vector is its colour. */
    if (kind != EAW_AOV_COLOR) {
        r = detect_kind(f, EAW_AOV_COLOR, layer, NULL, ref, err, errlen);
        if (r != EAW_OK) return r;
        if (ref->part >= 0) return EAW_OK;
    }
    char passes[2048];
    list_passes(f, passes, sizeof passes);
    fmt(err, errlen, "no %s channels found; channels in the file: %s", eaw_aov_kind_name(kind),
        passes);
    return EAW_ERR_CHANNELS;
}

int eaw_aov_find_rgb(const eaw_exr *f, const char *layer, const char *const names[],
                     eaw_aov_ref *ref)
{
    ref_clear(ref);
    for (int i = 0; names[i]; i++)
        if (try_pass(f, EAW_AOV_ALBEDO, layer ? layer : "", names[i], ref)) return 1;
    return 0;
}

int eaw_aov_channel_names(const eaw_exr *f, const eaw_aov_ref *ref, const char *names[3])
{
    if (!ref || ref->part < 0) return 0;
    for (int i = 0; i < ref->nchan; i++)
        names[i] = f->parts[ref->part].channels[ref->chan[i]].name;
    return ref->nchan;
}

static const char *type_name(eaw_pixel_type t)
{
    return t == EAW_PIXEL_HALF ? "half" : t == EAW_PIXEL_FLOAT ? "float" : "uint";
}

void eaw_aov_print(FILE *out, const eaw_exr *f, const eaw_aov_map *map)
{
    fprintf(out, "%s: %d part%s\n", f->path, f->nparts, f->nparts == 1 ? "" : "s");
    for (int p = 0; p < f->nparts; p++) {
        const eaw_part *pt = &f->parts[p];
        fprintf(out,
                "  part %d%s%s%s: %dx%d, data window (%d,%d)-(%d,%d), display window "
                "(%d,%d)-(%d,%d), %s, %d channels\n",
                p, pt->name ? " \"" : "", pt->name ? pt->name : "", pt->name ? "\"" : "", pt->width,
                pt->height, pt->data_window[0], pt->data_window[1], pt->data_window[2],
                pt->data_window[3], pt->display_window[0], pt->display_window[1],
                pt->display_window[2], pt->display_window[3], pt->tiled ? "tiled" : "scanline",
                pt->nchannels);
        for (int c = 0; c < pt->nchannels; c++)
            fprintf(out, "    %-40s %s\n", pt->channels[c].name, type_name(pt->channels[c].type));
    }
    fprintf(out, "mapping%s%s%s:\n", map->layer[0] ? " (layer \"" : "", map->layer,
            map->layer[0] ? "\")" : "");
    for (int k = 0; k < EAW_AOV_COUNT; k++) {
        const eaw_aov_ref *r = &map->aov[k];
        fprintf(out, "  %-9s ", eaw_aov_kind_name((eaw_aov_kind)k));
        if (r->part < 0) {
            fprintf(out, "(absent)\n");
            continue;
        }
        for (int i = 0; i < r->nchan; i++)
            fprintf(out, "%s%s", i ? ", " : "", f->parts[r->part].channels[r->chan[i]].name);
        if (k == EAW_AOV_NORMAL) fprintf(out, "  [%s space]", r->camera_space ? "camera" : "world");
        if (k == EAW_AOV_DEPTH && r->background_zero) fprintf(out, "  [background 0]");
        fprintf(out, "\n");
    }
}
