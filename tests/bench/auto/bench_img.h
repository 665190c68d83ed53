/* bench_img.h: the tracer scenes as the auto-mode benches read them (tests/bench/auto:
 * bench_auto.c, var_probe.c): every channel of a file decoded once, the AOVs auto mode uses, and
 * the frame. */
#ifndef EAW_BENCH_IMG_H
#define EAW_BENCH_IMG_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "eaw.h"
#include "exrio.h"

#define L "ViewLayer."

typedef struct img {
    int w, h;
    eaw_exr *f;
    const float *col[3], *nrm[3], *pos[3], *alb[3], *var, *depth, *emit[3], *env[3];
    float *bg, *emi[3];
} img;

/* The file's channels are all decoded once by load(): one decode per channel would inflate every
 * zip chunk again each time (most of the bench's run time). */
static const float *chan(eaw_exr *f, const char *name)
{
    int i = eaw_exr_find(&f->parts[0], name);
    return i < 0 ? NULL : f->parts[0].channels[i].data;
}

static void chan3(eaw_exr *f, const char *pass, const char *sfx, const float *out[3])
{
    for (int c = 0; c < 3; c++) {
        char n[128];
        snprintf(n, sizeof n, L "%s.%c", pass, sfx[c]);
        out[c] = chan(f, n);
    }
}

/* prog names the program in its messages; aovs 0 reads the colour only. */
static int load(const char *prog, const char *path, img *m, int aovs)
{
    char err[256];
    memset(m, 0, sizeof *m);
    if (eaw_exr_open(path, 0, &m->f, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "%s: %s: %s\n", prog, path, err);
        return 0;
    }
    if (eaw_exr_load(m->f, 0, NULL, 0, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "%s: %s: %s\n", prog, path, err);
        return 0;
    }
    m->w = m->f->parts[0].width;
    m->h = m->f->parts[0].height;
    chan3(m->f, "Combined", "RGB", m->col);
    if (!m->col[0]) return 0;
    if (!aovs) return 1;
    chan3(m->f, "Normal", "XYZ", m->nrm);
    chan3(m->f, "Position", "XYZ", m->pos);
    chan3(m->f, "Denoising Albedo", "RGB", m->alb);
    m->var = chan(m->f, L "Variance.V");
    chan3(m->f, "Emit", "RGB", m->emit);
    chan3(m->f, "Env", "RGB", m->env);
    m->depth = chan(m->f, L "Depth.Z");
    size_t n = (size_t)m->w * m->h;
    if (m->depth) {
        m->bg = malloc(n * sizeof(float));
        for (size_t i = 0; i < n; i++)
            m->bg[i] = m->depth[i] >= 1e9f;
    }
    for (int c = 0; c < 3 && m->emit[0] && m->env[0]; c++) {
        m->emi[c] = malloc(n * sizeof(float));
        for (size_t i = 0; i < n; i++)
            m->emi[c][i] = m->emit[c][i] + m->env[c][i];
    }
    return 1;
}

static void frame_of(const img *m, eaw_frame *fr, int with_albedo)
{
    memset(fr, 0, sizeof *fr);
    fr->width = m->w;
    fr->height = m->h;
    for (int c = 0; c < 3; c++) {
        fr->color[c] = m->col[c];
        fr->normal[c] = m->nrm[c];
        fr->position[c] = m->pos[c];
        if (with_albedo) fr->albedo[c] = m->alb[c];
        fr->emission[c] = m->emi[c];
    }
    fr->variance = m->var;
    fr->background = m->bg;
}

#endif
