/* passes.c: --passes: filter Blender's light passes one by one and recombine them into Combined. */
#include "passes.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "json.h"
#include "planes.h"

/*
 * Blender's light passes are already demodulated: "BSDF color is not included in this pass"
 * (Blender manual, Render Passes, Light), and its compositor rebuilds the image as
 *     Combined = DiffCol·(DiffDir + DiffInd) + GlossCol·(GlossDir + GlossInd)
 *              + TransCol·(TransDir + TransInd) + VolumeDir + VolumeInd + Emit + Env.
 * So DiffDir is exactly the radiance DiffCol·DiffDir divided by its own Col, the texture-free
 * signal the filter should see: each pass is filtered as it is and multiplied by its Col when
 * recombined. Where Col is 0 (no surface of that kind, or the sky) Blender writes the pass as 0:
 * that 0 is no illumination sample, so those pixels are passed through, and in auto mode they
 * are nobody's neighbour (the background mask), which keeps a glossy-only object from
 * darkening the diffuse light around it.
 */

static const char *const light_names[EAW_LIGHT_COUNT][3] = {
    {"DiffDir", "Diffuse Direct", NULL},       {"DiffInd", "Diffuse Indirect", NULL},
    {"GlossDir", "Glossy Direct", NULL},       {"GlossInd", "Glossy Indirect", NULL},
    {"TransDir", "Transmission Direct", NULL}, {"TransInd", "Transmission Indirect", NULL},
    {"VolumeDir", "Volume Direct", NULL},      {"VolumeInd", "Volume Indirect", NULL}};
static const char *const col_names[EAW_LIGHT_GROUPS][3] = {
    {"DiffCol", "Diffuse Color", NULL},
    {"GlossCol", "Glossy Color", NULL},
    {"TransCol", "Transmission Color", NULL}};

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *eaw_light_name(int k)
{
    return k >= 0 && k < EAW_LIGHT_COUNT ? light_names[k][0] : "?";
}

const char *eaw_light_group_name(int g)
{
    return g >= 0 && g < EAW_LIGHT_GROUPS ? col_names[g][0] : "?";
}

const char *eaw_pass_status_name(eaw_pass_status s)
{
    return s == EAW_PASS_FILTERED        ? "filtered"
           : s == EAW_PASS_SKIPPED_EMPTY ? "skipped-empty"
                                         : "absent";
}

eaw_result eaw_pass_sigma_parse(const char *spec, float sigma[EAW_LIGHT_COUNT], char *err,
                                size_t errlen)
{
    const char *s = spec;
    while (1) {
        const char *eq = strchr(s, '='), *comma = strchr(s, ',');
        const char *end = comma ? comma : s + strlen(s);
        if (!eq || eq > end || eq == s) {
            snprintf(err, errlen, "--pass-sigma: '%.*s' is not PASS=SIGMA (e.g. DiffInd=2)",
                     (int)(end - s), s);
            return EAW_ERR_ARG;
        }
        int k = -1;
        for (int i = 0; i < EAW_LIGHT_COUNT && k < 0; i++)
            for (int v = 0; light_names[i][v]; v++)
                if (strlen(light_names[i][v]) == (size_t)(eq - s) &&
                    strncasecmp(s, light_names[i][v], (size_t)(eq - s)) == 0)
                    k = i;
        if (k < 0) {
            snprintf(err, errlen,
                     "--pass-sigma: unknown light pass '%.*s' (known: DiffDir, DiffInd, GlossDir, "
                     "GlossInd, TransDir, TransInd, VolumeDir, VolumeInd)",
                     (int)(eq - s), s);
            return EAW_ERR_ARG;
        }
        char num[64];
        size_t len = (size_t)(end - eq - 1);
        char *stop = NULL;
        double v = NAN;
        if (len > 0 && len < sizeof num) {
            memcpy(num, eq + 1, len);
            num[len] = 0;
            errno = 0;
            v = strtod(num, &stop);
            if (errno || stop == num || *stop) v = NAN;
        }
        if (!(v > 0) || !isfinite(v)) {
            snprintf(err, errlen, "--pass-sigma: %s: '%.*s' is not a positive number",
                     light_names[k][0], (int)len, eq + 1);
            return EAW_ERR_ARG;
        }
        sigma[k] = (float)v;
        if (!comma) return EAW_OK;
        s = comma + 1;
    }
}

eaw_result eaw_passes_detect(const eaw_exr *f, const char *layer, eaw_passes *ps,
                             eaw_passes_report *rep, char *err, size_t errlen)
{
    memset(ps, 0, sizeof *ps);
    memset(rep, 0, sizeof *rep);
    rep->enabled = 1;
    int any = 0;
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        if (eaw_aov_find_rgb(f, layer, light_names[k], &ps->light[k])) {
            any = 1;
            snprintf(rep->pass[k].pass, sizeof rep->pass[k].pass, "%s", ps->light[k].pass);
        }
    }
    for (int g = 0; g < EAW_LIGHT_GROUPS; g++)
        eaw_aov_find_rgb(f, layer, col_names[g], &ps->col[g]);
    if (!any) {
        snprintf(err, errlen,
                 "--passes: no light passes (DiffDir, DiffInd, GlossDir, GlossInd, TransDir, "
                 "TransInd, VolumeDir, VolumeInd) in layer '%s'; enable them under View Layer > "
                 "Passes > Light, or drop "
                 "--passes",
                 layer ? layer : "");
        return EAW_ERR_CHANNELS;
    }
    for (int k = 0; k < EAW_LIGHT_COLOURED; k++)
        if (ps->light[k].part >= 0 && ps->col[k / 2].part < 0) {
            snprintf(err, errlen,
                     "--passes: %s has no %s pass to multiply it by; enable %s in Blender, or drop "
                     "--passes",
                     ps->light[k].pass, col_names[k / 2][0], col_names[k / 2][0]);
            return EAW_ERR_CHANNELS;
        }
    return EAW_OK;
}

int eaw_passes_channel_names(const eaw_exr *f, const eaw_passes *ps, int part, const char **names,
                             int n, int max)
{
    const eaw_aov_ref *refs[EAW_LIGHT_COUNT + EAW_LIGHT_GROUPS];
    for (int k = 0; k < EAW_LIGHT_COUNT; k++)
        refs[k] = &ps->light[k];
    for (int g = 0; g < EAW_LIGHT_GROUPS; g++)
        refs[EAW_LIGHT_COUNT + g] = &ps->col[g];
    for (int r = 0; r < EAW_LIGHT_COUNT + EAW_LIGHT_GROUPS; r++) {
        if (refs[r]->part != part || n + 3 > max) continue;
        n += eaw_aov_channel_names(f, refs[r], names + n);
    }
    return n;
}

static eaw_result bind_ref(const eaw_exr *f, const eaw_aov_ref *ref, const float *planes[3],
                           char *err, size_t errlen)
{
    if (ref->part < 0) return EAW_OK;
    for (int i = 0; i < 3; i++) {
        const eaw_channel *ch = &f->parts[ref->part].channels[ref->chan[i]];
        if (!ch->data) {
            snprintf(err, errlen, "--passes: channel %s is of type uint, not a light pass",
                     ch->name);
            return EAW_ERR_CHANNELS;
        }
        planes[i] = ch->data;
    }
    return EAW_OK;
}

eaw_result eaw_passes_bind(const eaw_exr *f, eaw_passes *ps, char *err, size_t errlen)
{
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        eaw_result r = bind_ref(f, &ps->light[k], ps->in[k], err, errlen);
        if (r != EAW_OK) return r;
    }
    for (int g = 0; g < EAW_LIGHT_GROUPS; g++) {
        eaw_result r = bind_ref(f, &ps->col[g], ps->colp[g], err, errlen);
        if (r != EAW_OK) return r;
    }
    return EAW_OK;
}

/* Blender's formula at pixel i, channel c, with light[k] the planes of pass k (NULL = 0). */
static float recombine(const eaw_passes *ps, const float *const light[EAW_LIGHT_COUNT][3],
                       const float *const emission[3], int c, size_t i)
{
    float sum = emission && emission[c] ? emission[c][i] : 0.0f;
    for (int g = 0; g < EAW_LIGHT_GROUPS; g++) {
        /* Col 0 contributes 0 whatever the pass holds there (even a non-finite value). */
        if (!ps->colp[g][c] || ps->colp[g][c][i] == 0) continue;
        float l = 0;
        for (int k = 2 * g; k < 2 * g + 2; k++)
            if (light[k][c]) l += light[k][c][i];
        sum += ps->colp[g][c][i] * l;
    }
    for (int k = EAW_LIGHT_COLOURED; k < EAW_LIGHT_COUNT; k++)
        if (light[k][c]) sum += light[k][c][i];
    return sum;
}

eaw_result eaw_passes_check(const eaw_passes *ps, const float *const color[3],
                            const float *const emission[3], size_t npix, eaw_passes_report *rep,
                            char *err, size_t errlen)
{
    double dsum = 0, csum = 0;
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < npix; i++) {
            float v = color[c][i], s = recombine(ps, ps->in, emission, c, i);
            if (!isfinite(v) || !isfinite(s)) continue;
            dsum += fabs((double)v - s);
            csum += fabs((double)v);
        }
    rep->closure = csum > 0 ? dsum / csum : (dsum > 0 ? INFINITY : 0.0);
    if (!(rep->closure <= EAW_PASSES_CLOSURE_TOL)) {
        char absent[200] = "";
        for (int k = 0; k < EAW_LIGHT_COUNT; k++)
            if (ps->light[k].part < 0) {
                if (absent[0]) strncat(absent, ", ", sizeof absent - strlen(absent) - 1);
                strncat(absent, light_names[k][0], sizeof absent - strlen(absent) - 1);
            }
        if (!rep->has_emit) strncat(absent, ", Emit", sizeof absent - strlen(absent) - 1);
        if (!rep->has_env) strncat(absent, ", Env", sizeof absent - strlen(absent) - 1);
        snprintf(err, errlen,
                 "--passes: the light passes add up to the colour only within %.3g%% of its "
                 "energy (absent: %s); enable the missing passes in Blender, or drop --passes",
                 100.0 * rep->closure,
                 absent[0] == ',' ? absent + 2
                 : absent[0]      ? absent
                                  : "none");
        return EAW_ERR_CHANNELS;
    }
    return EAW_OK;
}

static int all_zero(const float *const p[3], size_t n)
{
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            if (p[c][i] != 0) return 0;
    return 1;
}

static eaw_result run_passes(eaw_passes *ps, const eaw_frame *guides,
                             const float *const emission[3], const eaw_params *params,
                             const float sigma[EAW_LIGHT_COUNT], eaw_workspace *ws,
                             float *const combined[3], eaw_passes_report *rep, eaw_report *first,
                             char *err, size_t errlen);

eaw_result eaw_passes_run(eaw_passes *ps, const eaw_frame *guides, const float *const emission[3],
                          const eaw_params *params, const float sigma[EAW_LIGHT_COUNT],
                          eaw_workspace *ws, float *const combined[3], eaw_passes_report *rep,
                          eaw_report *first, char *err, size_t errlen)
{
    /* Up to eight filter calls on one frame: their scratch planes are allocated once. */
    eaw_workspace *own = NULL;
    if (!ws && eaw_workspace_new(&own) != EAW_OK) {
        snprintf(err, errlen, "out of memory");
        return EAW_ERR_NOMEM;
    }
    eaw_result r = run_passes(ps, guides, emission, params, sigma, ws ? ws : own, combined, rep,
                              first, err, errlen);
    eaw_workspace_free(own);
    return r;
}

static eaw_result run_passes(eaw_passes *ps, const eaw_frame *guides,
                             const float *const emission[3], const eaw_params *params,
                             const float sigma[EAW_LIGHT_COUNT], eaw_workspace *ws,
                             float *const combined[3], eaw_passes_report *rep, eaw_report *first,
                             char *err, size_t errlen)
{
    double t0 = now();
    const size_t n = (size_t)guides->width * (size_t)guides->height;
    float *mask = malloc(n * sizeof *mask);
    if (!mask) {
        snprintf(err, errlen, "out of memory");
        return EAW_ERR_NOMEM;
    }
    int nfiltered = 0;
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        eaw_pass_stat *st = &rep->pass[k];
        if (ps->light[k].part < 0) {
            st->status = EAW_PASS_ABSENT;
            continue;
        }
        if (!params->no_skip && all_zero(ps->in[k], n)) {
            st->status = EAW_PASS_SKIPPED_EMPTY;
            continue;
        }
        double t1 = now();
        long long nocol = 0;
        if (k < EAW_LIGHT_COLOURED) {
            const float *const *col = ps->colp[k / 2];
            for (size_t i = 0; i < n; i++) {
                int none = !(col[0][i] >= EAW_PASSES_COL_EPS) &&
                           !(col[1][i] >= EAW_PASSES_COL_EPS) && !(col[2][i] >= EAW_PASSES_COL_EPS);
                nocol += none;
                mask[i] = (float)(none || (guides->background && guides->background[i] != 0));
            }
        } else {
            /* Volume light has no Col and lies in front of the sky as well as of surfaces, so
             * no pixel is held out: the background is filtered too (guided by the surfaces
             * behind, which is all the guides there are). */
            memset(mask, 0, n * sizeof *mask);
        }
        eaw_frame fr = *guides;
        for (int c = 0; c < 3; c++) {
            fr.color[c] = ps->in[k][c];
            fr.albedo[c] = NULL;   /* the pass is demodulated already */
            fr.emission[c] = NULL; /* Emit and Env are added back whole */
            ps->out[k][c] = eaw_alloc_planes(n * sizeof(float), NULL);
            if (!ps->out[k][c]) {
                free(mask);
                snprintf(err, errlen, "out of memory");
                return EAW_ERR_NOMEM;
            }
        }
        fr.variance = NULL; /* a variance AOV is the colour's, not this pass's */
        fr.background = mask;
        eaw_params p = *params;
        if (sigma && sigma[k] > 0) {
            if (p.mode == EAW_MODE_LITERAL)
                p.sigma_color = sigma[k];
            else
                p.sigma_luminance = sigma[k];
        }
        eaw_report r;
        memset(&r, 0, sizeof r);
        eaw_result res = eaw_filter_ws(&fr, ps->out[k], &p, &r, ws);
        if (res != EAW_OK) {
            free(mask);
            snprintf(err, errlen, "filtering %s failed: %s", ps->light[k].pass,
                     eaw_result_string(res));
            return res;
        }
        /* Literal mode has no mask: its no-Col pixels are put back here (auto keeps them). */
        for (size_t i = 0; i < n; i++)
            if (mask[i] != 0)
                for (int c = 0; c < 3; c++)
                    ps->out[k][c][i] = ps->in[k][c][i];
        if (first && !nfiltered++) *first = r;
        st->status = EAW_PASS_FILTERED;
        st->sigma = p.mode == EAW_MODE_LITERAL ? p.sigma_color : r.sigma_luminance;
        st->levels_run = r.levels_run;
        st->pixels_no_col = nocol;
        st->seconds = now() - t1;
    }
    free(mask);

    const float *light[EAW_LIGHT_COUNT][3];
    for (int k = 0; k < EAW_LIGHT_COUNT; k++)
        for (int c = 0; c < 3; c++)
            light[k][c] = ps->out[k][c] ? ps->out[k][c] : ps->in[k][c];
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            combined[c][i] = recombine(ps, (const float *const(*)[3])light, emission, c, i);
    rep->seconds_total = now() - t0;
    return EAW_OK;
}

const float *eaw_passes_output(const eaw_passes *ps, int part, int chan)
{
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        if (ps->light[k].part != part || !ps->out[k][0]) continue;
        for (int c = 0; c < 3; c++)
            if (ps->light[k].chan[c] == chan) return ps->out[k][c];
    }
    return NULL;
}

void eaw_passes_free(eaw_passes *ps)
{
    if (!ps) return;
    for (int k = 0; k < EAW_LIGHT_COUNT; k++)
        for (int c = 0; c < 3; c++) {
            free(ps->out[k][c]);
            ps->out[k][c] = NULL;
        }
}

void eaw_passes_json(FILE *out, const eaw_passes_report *rep)
{
    if (!rep->enabled) return;
    fputs(", \"passes\": {\"closure\": ", out);
    eaw_json_num(out, rep->closure);
    fprintf(out, ", \"emit\": %s, \"env\": %s, \"seconds\": ", rep->has_emit ? "true" : "false",
            rep->has_env ? "true" : "false");
    eaw_json_num(out, rep->seconds_total);
    fputs(", \"light\": [", out);
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        const eaw_pass_stat *s = &rep->pass[k];
        fprintf(out, "%s{\"name\": \"%s\", \"pass\": ", k ? ", " : "", light_names[k][0]);
        eaw_json_str(out, s->pass[0] ? s->pass : NULL);
        fprintf(out, ", \"status\": \"%s\"", eaw_pass_status_name(s->status));
        if (s->status == EAW_PASS_FILTERED) {
            fputs(", \"sigma\": ", out);
            eaw_json_num(out, s->sigma);
            fprintf(out, ", \"levels_run\": %d, \"no_col_pixels\": %lld", s->levels_run,
                    s->pixels_no_col);
        }
        fputs(", \"seconds\": ", out);
        eaw_json_num(out, s->seconds);
        fputs("}", out);
    }
    fputs("]}", out);
}

void eaw_passes_print(FILE *out, const eaw_passes_report *rep)
{
    if (!rep->enabled) return;
    fprintf(out, "  passes    closure of the input %.3g%%, Emit %s, Env %s, %.3f s\n",
            100.0 * rep->closure, rep->has_emit ? "yes" : "no", rep->has_env ? "yes" : "no",
            rep->seconds_total);
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        const eaw_pass_stat *s = &rep->pass[k];
        fprintf(out, "    %-9s %s", light_names[k][0], eaw_pass_status_name(s->status));
        if (s->status == EAW_PASS_FILTERED)
            fprintf(out, ", sigma %g, %d levels, %lld no-Col pixels passed through, %.3f s",
                    s->sigma, s->levels_run, s->pixels_no_col, s->seconds);
        if (s->status == EAW_PASS_SKIPPED_EMPTY) fputs(" (all zero: not filtered)", out);
        fputc('\n', out);
    }
}

void eaw_passes_list(FILE *out, const eaw_exr *f, const char *layer)
{
    eaw_aov_ref ref;
    int n = 0;
    fprintf(out, "  %-9s ", "passes");
    for (int k = 0; k < EAW_LIGHT_COUNT; k++)
        if (eaw_aov_find_rgb(f, layer, light_names[k], &ref))
            fprintf(out, "%s%s", n++ ? ", " : "", light_names[k][0]);
    if (!n) {
        fputs("(no light passes: --passes needs DiffDir ... VolumeInd)\n", out);
        return;
    }
    int missing = 0;
    fputs("; ", out);
    for (int g = 0, m = 0; g < EAW_LIGHT_GROUPS; g++) {
        int used = eaw_aov_find_rgb(f, layer, light_names[2 * g], &ref) ||
                   eaw_aov_find_rgb(f, layer, light_names[2 * g + 1], &ref);
        if (!used) continue;
        int have = eaw_aov_find_rgb(f, layer, col_names[g], &ref);
        missing += !have;
        fprintf(out, "%s%s%s", m++ ? ", " : "", col_names[g][0], have ? "" : " (absent)");
    }
    fputs(missing ? "  [--passes would fail: a Col is absent]\n" : "  [for --passes]\n", out);
}
