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

/* The view layer a channel belongs to, split as Blender splits a multilayer name, from the end:
 * the channel after the last dot, the pass before it, and all that precedes as the layer, dots
 * and all (Blender source/blender/imbuf/intern/openexr/openexr_api.cpp,
 * imb_exr_split_channel_name: "all preceding tokens combined as layer name"). So Blender's
 * second view layer "ViewLayer.001" gives ViewLayer.001.Combined.R. "" for Pass.Chan and bare
 * names. */
static void channel_layer(const char *name, char *layer, size_t n)
{
    const char *last = strrchr(name, '.');
    const char *pass = last;
    layer[0] = 0;
    if (!last) return;
    while (pass > name && pass[-1] != '.')
        pass--;
    if (pass > name + 1) snprintf(layer, n, "%.*s", (int)(pass - 1 - name), name);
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

/* Whether part p holds a colour pass of its own under no view-layer prefix (Combined.R,G,B or
 * another colour pass name). Bare R,G,B do not count: a part of bare channels is a pass named
 * after the part (Nuke's "rgba", a renderer's part per AOV, "diffuse" of R,G,B), whose colour
 * is the first such part's unless --color names another part. */
static int part_has_colour(const eaw_part *p)
{
    char name[256];
    for (int k = 0; color_passes[k]; k++) {
        if (!color_passes[k][0]) continue;
        int c;
        for (c = 0; c < 3; c++) {
            snprintf(name, sizeof name, "%s.%s", color_passes[k], rgb[c]);
            if (eaw_exr_find(p, name) < 0) break;
        }
        if (c == 3) return 1;
    }
    return 0;
}

/* The view layer a part of a multi-part file stands for, or NULL. OpenEXR's SplitChannels
 * (ImfPartHelper.h) and Blender keep the full Layer.Pass.Chan names in every part, so a
 * channel's prefix says its layer wherever it is; a part named after an EXR layer (Nuke's and
 * OpenEXR's part per "N", "P" ...) holds a pass, not a view layer. But a part whose channels
 * carry no view-layer prefix (Combined.R in a part "ViewLayer") can only say its layer by its
 * name: so a named part with a colour pass of its own under no prefix (part_has_colour) is the
 * view layer of that name, and two such parts are two layers that --layer chooses between. */
static const char *part_layer(const eaw_exr *f, int part)
{
    const eaw_part *p = &f->parts[part];
    if (f->nparts < 2 || !p->name || !p->name[0] || aov_part(p)) return NULL;
    return part_has_colour(p) ? p->name : NULL;
}

/* Channel index of (pass, suffix) with no layer prefix in `part`, or -1. A part named after the
 * pass may store its channels with the bare suffix (X, Y, Z). */
static int lookup_bare(const eaw_exr *f, int part, const char *pass, const char *suffix)
{
    char name[512];
    const eaw_part *p = &f->parts[part];
    if (!pass[0]) return aov_part(p) ? -1 : eaw_exr_find(p, suffix);
    snprintf(name, sizeof name, "%s.%s", pass, suffix);
    int i = eaw_exr_find(p, name);
    if (i < 0 && f->nparts > 1 && p->name && strcasecmp(p->name, pass) == 0)
        i = eaw_exr_find(p, suffix);
    return i;
}

/* Channel index of (layer, pass, suffix) in `part`, or -1: Layer.Pass.Suffix in any part, or
 * Pass.Suffix in the part that stands for the layer; with no layer, Pass.Suffix in a part that
 * stands for none. */
static int lookup(const eaw_exr *f, int part, const char *layer, const char *pass,
                  const char *suffix)
{
    const char *pl = part_layer(f, part);
    if (!layer[0]) return pl ? -1 : lookup_bare(f, part, pass, suffix);
    if (pass[0]) {
        char name[512];
        snprintf(name, sizeof name, "%s.%s.%s", layer, pass, suffix);
        int i = eaw_exr_find(&f->parts[part], name);
        if (i >= 0) return i;
    }
    return pl && strcmp(pl, layer) == 0 ? lookup_bare(f, part, pass, suffix) : -1;
}

/* Whether any channel of ref is UINT: the filter reads half and float only (image.c widens
 * half to float; a uint plane has no float data). */
static int ref_is_uint(const eaw_exr *f, const eaw_aov_ref *ref)
{
    for (int i = 0; i < ref->nchan; i++)
        if (f->parts[ref->part].channels[ref->chan[i]].type == EAW_PIXEL_UINT) return 1;
    return 0;
}

/* Names what ref matched, for --list and the messages. */
static void ref_label(eaw_aov_ref *ref, const char *layer, const char *pass)
{
    if (!pass[0])
        snprintf(ref->pass, sizeof ref->pass, "(root channels)");
    else if (layer[0])
        snprintf(ref->pass, sizeof ref->pass, "%.79s.%.79s", layer, pass);
    else
        snprintf(ref->pass, sizeof ref->pass, "%s", pass);
}

/* Try one pass name in one layer for a kind; fills ref on success. A match with a UINT channel
 * is no match (it cannot be filtered, and a float one may follow): the first such is kept in
 * *uint_ref (when not NULL and still empty) so that the caller can say why it was left out. */
static int try_pass(const eaw_exr *f, eaw_aov_kind kind, const char *layer, const char *pass,
                    eaw_aov_ref *ref, eaw_aov_ref *uint_ref)
{
    const int scalar = kind == EAW_AOV_DEPTH || kind == EAW_AOV_VARIANCE;
    const char *const *const *sets = (kind == EAW_AOV_NORMAL || kind == EAW_AOV_POSITION)
                                         ? vec_suffixes_xyz_first
                                         : vec_suffixes;
    for (int part = 0; part < f->nparts; part++) {
        int nsets = 0;
        while (scalar ? scalar_suffixes[nsets] != NULL : sets[nsets] != NULL)
            nsets++;
        for (int s = 0; s < nsets; s++) {
            eaw_aov_ref cand;
            ref_clear(&cand);
            cand.part = part;
            cand.nchan = scalar ? 1 : 3;
            int k;
            for (k = 0; k < cand.nchan; k++) {
                const char *suffix = scalar ? scalar_suffixes[s] : sets[s][k];
                /* A root "R" or "Y" is colour or luminance, not depth: only Z at the root. */
                if (scalar && !pass[0] && strcmp(suffix, "Z") != 0) break;
                cand.chan[k] = lookup(f, part, layer, pass, suffix);
                if (cand.chan[k] < 0) break;
            }
            if (k < cand.nchan) continue;
            cand.background_zero = scalar && strcasecmp(pass, "Denoising Depth") == 0;
            cand.camera_space = !scalar && strcasecmp(pass, "Denoising Normal") == 0;
            ref_label(&cand, layer, pass);
            if (ref_is_uint(f, &cand)) {
                if (uint_ref && uint_ref->part < 0) *uint_ref = cand;
                continue;
            }
            *ref = cand;
            return 1;
        }
    }
    return 0;
}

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

/* Distinct "Layer.Pass" prefixes of the file, comma-separated, for error messages. */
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

/* Adds layer to layers[] unless there already; returns the new count. */
static int add_layer(char layers[][128], int n, int max, const char *layer)
{
    for (int i = 0; i < n; i++)
        if (strcmp(layers[i], layer) == 0) return n;
    if (n < max) snprintf(layers[n++], 128, "%s", layer);
    return n;
}

/* The view layers that hold a colour pass: those the channel names say, and the parts that
 * stand for a layer (part_layer). */
static int color_layers(const eaw_exr *f, char layers[][128], int max)
{
    char seen[64][128];
    int nseen = 0, n = 0;
    for (int p = 0; p < f->nparts; p++) {
        const char *pl = part_layer(f, p);
        if (pl) nseen = add_layer(seen, nseen, 64, pl);
        for (int c = 0; c < f->parts[p].nchannels; c++) {
            char layer[128];
            channel_layer(f->parts[p].channels[c].name, layer, sizeof layer);
            nseen = add_layer(seen, nseen, 64, layer);
        }
    }
    for (int i = 0; i < nseen; i++) {
        eaw_aov_ref r;
        int has = 0;
        for (int k = 0; color_passes[k] && !has; k++)
            has = try_pass(f, EAW_AOV_COLOR, seen[i], color_passes[k], &r, NULL);
        if (has) n = add_layer(layers, n, max, seen[i]);
    }
    return n;
}

/* Resolve an explicit pass: as written (a full Layer.Pass, or Pass within layer), else split at
 * its last dot into Layer and Pass as Blender splits names (channel_layer), so that
 * "ViewLayer.001.Combined" is pass Combined of layer ViewLayer.001 or of a part of that name. */
static int resolve_override(const eaw_exr *f, eaw_aov_kind kind, const char *layer,
                            const char *spec, eaw_aov_ref *ref, eaw_aov_ref *uint_ref)
{
    if (try_pass(f, kind, layer, spec, ref, uint_ref)) return 1;
    const char *dot = strrchr(spec, '.');
    if (dot && dot > spec) {
        char l[128];
        size_t len = (size_t)(dot - spec);
        if (len >= sizeof l) len = sizeof l - 1;
        memcpy(l, spec, len);
        l[len] = 0;
        if (try_pass(f, kind, l, dot + 1, ref, uint_ref)) return 1;
    }
    return try_pass(f, kind, "", spec, ref, uint_ref);
}

/* "a, b, c": the channel names of ref. */
static void ref_names(const eaw_exr *f, const eaw_aov_ref *ref, char *out, size_t n)
{
    out[0] = 0;
    for (int i = 0; i < ref->nchan; i++)
        snprintf(out + strlen(out), n - strlen(out), "%s%s", i ? ", " : "",
                 f->parts[ref->part].channels[ref->chan[i]].name);
}

/* Detects one kind in layer (or resolves its override). Nothing found is EAW_OK with ref->part
 * -1; when only UINT channels matched, *uint_ref holds the first of them. An override that
 * matches only UINT channels is an error: it was asked for and cannot be used. */
static eaw_result detect_kind(const eaw_exr *f, eaw_aov_kind kind, const char *layer,
                              const char *override, eaw_aov_ref *ref, eaw_aov_ref *uint_ref,
                              char *err, size_t errlen)
{
    ref_clear(ref);
    ref_clear(uint_ref);
    if (override) {
        if (resolve_override(f, kind, layer, override, ref, uint_ref)) return EAW_OK;
        if (uint_ref->part >= 0) {
            char names[512];
            ref_names(f, uint_ref, names, sizeof names);
            fmt(err, errlen, "%s channels '%s' (%s) are of type uint; the %s must be half or float",
                eaw_aov_kind_name(kind), override, names, kind == EAW_AOV_COLOR ? "colour" : "AOV");
            return EAW_ERR_CHANNELS;
        }
        char passes[2048];
        list_passes(f, passes, sizeof passes);
        fmt(err, errlen, "no %s channels '%s' (.R/.G/.B or .X/.Y/.Z); passes in the file: %s",
            eaw_aov_kind_name(kind), override, passes);
        return EAW_ERR_CHANNELS;
    }
    const char *const *cands = passes_of[kind];
    for (int k = 0; cands && cands[k]; k++)
        if (try_pass(f, kind, layer, cands[k], ref, uint_ref)) return EAW_OK;
    /* A part of a multi-part file that stands for no layer (an "aux" part of Normal, Position,
     * or Nuke's part per pass) holds AOVs for the layers of the other parts. */
    if (layer[0] && f->nparts > 1 && kind != EAW_AOV_COLOR)
        for (int k = 0; cands && cands[k]; k++)
            if (try_pass(f, kind, "", cands[k], ref, uint_ref)) return EAW_OK;
    return EAW_OK; /* absent is fine for everything but colour; the caller checks */
}

/* "A, B, C" of the layers, "(root)" for "". */
static void layer_list(char layers[][128], int nl, char *list, size_t n)
{
    list[0] = 0;
    for (int i = 0; i < nl; i++) {
        strncat(list, i ? ", " : "", n - strlen(list) - 1);
        strncat(list, layers[i][0] ? layers[i] : "(root)", n - strlen(list) - 1);
    }
}

/* An AOV matched only by UINT channels is left out: the run goes on without its term, and
 * --list and the warning say why. */
static void left_out(const eaw_exr *f, eaw_aov_map *map, eaw_aov_kind k, const eaw_aov_ref *u)
{
    if (u->part < 0) return;
    ref_names(f, u, map->left_out[k], sizeof map->left_out[k]);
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

    char layers[16][128], list[1024];
    int nl = color_layers(f, layers, 16);
    layer_list(layers, nl, list, sizeof list);
    if (ov->layer) {
        int found = 0;
        for (int i = 0; i < nl; i++)
            found |= strcmp(layers[i], ov->layer) == 0;
        if (!found && !ov->pass[EAW_AOV_COLOR]) {
            fmt(err, errlen, "no view layer '%s' with colour; layers with colour: %s", ov->layer,
                nl ? list : "none");
            return EAW_ERR_CHANNELS;
        }
        snprintf(map->layer, sizeof map->layer, "%s", ov->layer);
    } else if (nl > 1 && !ov->pass[EAW_AOV_COLOR]) {
        fmt(err, errlen, "%d view layers with colour (%s); pick one with --layer NAME", nl, list);
        return EAW_ERR_CHANNELS;
    } else if (nl == 1) {
        snprintf(map->layer, sizeof map->layer, "%s", layers[0]);
    }

    eaw_aov_ref *c = &map->aov[EAW_AOV_COLOR], u;
    eaw_result r =
        detect_kind(f, EAW_AOV_COLOR, map->layer, ov->pass[EAW_AOV_COLOR], c, &u, err, errlen);
    if (r != EAW_OK) return r;
    if (c->part < 0) {
        char passes[2048];
        if (u.part >= 0) {
            ref_names(f, &u, passes, sizeof passes);
            fmt(err, errlen,
                "the colour channels (%s) are of type uint; the colour must be half or float%s",
                passes, has_triplet(f) ? " (say which with --color LAYER.PASS)" : "");
            return EAW_ERR_CHANNELS;
        }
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
    /* The AOVs are those of the colour's layer: the prefix of its channel names, or the part
     * it stands for (so --color ViewLayer.001.Combined brings that layer's AOVs). */
    const char *rname = f->parts[c->part].channels[c->chan[0]].name;
    channel_layer(rname, map->prefix, sizeof map->prefix);
    if (!ov->layer) {
        const char *pl = part_layer(f, c->part);
        snprintf(map->layer, sizeof map->layer, "%s", map->prefix[0] ? map->prefix : pl ? pl : "");
    }

    for (int k = EAW_AOV_NORMAL; k < EAW_AOV_ALPHA; k++) {
        r = detect_kind(f, (eaw_aov_kind)k, map->layer, ov->pass[k], &map->aov[k], &u, err, errlen);
        if (r != EAW_OK) return r;
        if (map->aov[k].part < 0) left_out(f, map, (eaw_aov_kind)k, &u);
    }
    /* Alpha sits beside the colour channels: same prefix, suffix A. */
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
        if (ref_is_uint(f, ar)) {
            left_out(f, map, EAW_AOV_ALPHA, ar);
            ref_clear(ar);
        }
    }
    return EAW_OK;
}

eaw_result eaw_aov_detect_one(const eaw_exr *f, eaw_aov_kind kind, const char *pass,
                              eaw_aov_ref *ref, char *err, size_t errlen)
{
    char layers[16][128];
    int nl = color_layers(f, layers, 16);
    const char *layer = nl == 1 ? layers[0] : "";
    eaw_aov_ref u, u2;
    eaw_result r = detect_kind(f, kind, layer, pass, ref, &u, err, errlen);
    if (r != EAW_OK || ref->part >= 0) return r;
    /* An AOV image of its own, as POV-Ray or OIDN users make them: the vector is its colour. */
    if (kind != EAW_AOV_COLOR) {
        r = detect_kind(f, EAW_AOV_COLOR, layer, NULL, ref, &u2, err, errlen);
        if (r != EAW_OK) return r;
        if (ref->part >= 0) return EAW_OK;
        if (u.part < 0) u = u2;
    }
    char passes[2048];
    if (u.part >= 0) {
        /* The file was named for this AOV: a uint one is an error, not left out. */
        ref_names(f, &u, passes, sizeof passes);
        fmt(err, errlen, "the %s channels (%s) are of type uint; an AOV must be half or float",
            eaw_aov_kind_name(kind), passes);
        return EAW_ERR_CHANNELS;
    }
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
        if (try_pass(f, EAW_AOV_ALBEDO, layer ? layer : "", names[i], ref, NULL)) return 1;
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
        if (r->part < 0 && map->left_out[k][0]) {
            fprintf(out, "(left out: %s %s of type uint)\n", map->left_out[k],
                    strchr(map->left_out[k], ',') ? "are" : "is");
            continue;
        }
        if (r->part < 0) {
            fprintf(out, "(absent)\n");
            continue;
        }
        for (int i = 0; i < r->nchan; i++)
            fprintf(out, "%s%s", i ? ", " : "", f->parts[r->part].channels[r->chan[i]].name);
        if (k == EAW_AOV_NORMAL) fprintf(out, "  [%s space]", r->camera_space ? "camera" : "world");
        if (k == EAW_AOV_DEPTH && r->background_zero) fprintf(out, "  [background 0]");
        /* Parts may hold the same names (Combined.R in a part per view layer). */
        if (f->nparts > 1) fprintf(out, "  [part %d]", r->part);
        fprintf(out, "\n");
    }
}

void eaw_aov_warn(FILE *out, const char *path, const eaw_aov_map *map)
{
    for (int k = 0; k < EAW_AOV_COUNT; k++)
        if (map->left_out[k][0])
            fprintf(out,
                    "eawdenoise: warning: %s: %s channels %s are of type uint: left out (an AOV "
                    "must be half or float)\n",
                    path, eaw_aov_kind_name((eaw_aov_kind)k), map->left_out[k]);
}
