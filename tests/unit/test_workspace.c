/* test_workspace.c: eaw_filter_ws gives the same bits as eaw_filter whatever a workspace held
 * before (larger and smaller frames, auto and literal mode, the paths with their own scratch:
 * non-finite guides, no variance AOV, levels_auto, the log colour distance), holds memory once
 * used, and refuses a workspace that is in use. Its blocks start filled with NaN bytes. */
#include <stdint.h>
#include <string.h>

#include "atrous_internal.h"
#include "check.h"
#include "eaw.h"

static uint32_t rng = 12345u;
static float frand(void)
{
    rng = rng * 1664525u + 1013904223u;
    return (float)(rng >> 8) / 16777216.0f;
}

typedef struct img {
    int w, h;
    float *pl[16]; /* colour 3, normal 3, position 3, albedo 3, variance, background, alpha */
    eaw_frame f;
} img;

/* A frame with every kind of pixel auto mode sorts out: background, alpha 0, NaN colour, a
 * NaN normal (the guide copies), texture, noise. */
static void make(img *m, int w, int h, int with_var)
{
    const size_t n = (size_t)w * h;
    m->w = w;
    m->h = h;
    for (int k = 0; k < 15; k++)
        m->pl[k] = malloc(n * sizeof(float));
    memset(&m->f, 0, sizeof m->f);
    m->f.width = w;
    m->f.height = h;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            int left = x < w / 2;
            float alb = (x / 4 + y / 4) % 2 ? 0.8f : 0.3f;
            for (int c = 0; c < 3; c++) {
                m->pl[c][i] = alb * (0.5f + 0.1f * c) * (0.6f + 0.8f * frand());
                m->pl[3 + c][i] = c == 2 ? 1.0f : left ? 0.0f : 0.3f;
                m->pl[6 + c][i] = c == 0 ? 0.01f * x : c == 1 ? 0.01f * y : left ? 1.0f : 1.5f;
                m->pl[9 + c][i] = alb;
            }
            m->pl[12][i] = 0.002f * (0.5f + frand());
            m->pl[13][i] = y < 3 ? 1.0f : 0.0f;     /* background rows */
            m->pl[14][i] = x > w - 3 ? 0.0f : 1.0f; /* alpha 0 columns */
        }
    m->pl[0][(size_t)(h / 2) * w + w / 3] = NAN;
    m->pl[4][(size_t)(h / 3) * w + w / 4] = NAN;
    for (int c = 0; c < 3; c++) {
        m->f.color[c] = m->pl[c];
        m->f.normal[c] = m->pl[3 + c];
        m->f.position[c] = m->pl[6 + c];
        m->f.albedo[c] = m->pl[9 + c];
    }
    m->f.variance = with_var ? m->pl[12] : NULL;
    m->f.background = m->pl[13];
    m->f.alpha = m->pl[14];
}

static void drop(img *m)
{
    for (int k = 0; k < 15; k++)
        free(m->pl[k]);
}

/* eaw_filter_ws with ws against eaw_filter, bit for bit. */
static void same(const img *m, const eaw_params *p, eaw_workspace *ws, const char *what)
{
    const size_t n = (size_t)m->w * m->h;
    float *a[3], *b[3];
    for (int c = 0; c < 3; c++) {
        a[c] = malloc(n * sizeof(float));
        b[c] = malloc(n * sizeof(float));
    }
    eaw_report ra, rb;
    memset(&ra, 0, sizeof ra);
    memset(&rb, 0, sizeof rb);
    CHECK(eaw_filter(&m->f, a, p, &ra) == EAW_OK);
    CHECK(eaw_filter_ws(&m->f, b, p, &rb, ws) == EAW_OK);
    int diff = 0;
    for (int c = 0; c < 3; c++)
        diff |= memcmp(a[c], b[c], n * sizeof(float)) != 0;
    printf("%-36s %dx%d: %s\n", what, m->w, m->h, diff ? "DIFFERENT" : "same bits");
    CHECK(!diff);
    CHECK(ra.levels_run == rb.levels_run && ra.pixels_clamped == rb.pixels_clamped);
    for (int c = 0; c < 3; c++) {
        free(a[c]);
        free(b[c]);
    }
}

int main(void)
{
    CHECK(eaw_workspace_new(NULL) == EAW_ERR_ARG);
    eaw_workspace_free(NULL);
    CHECK(eaw_workspace_bytes(NULL) == 0);

    img big, small, novar;
    make(&big, 210, 150, 1);
    make(&small, 97, 61, 1);
    make(&novar, 131, 77, 0);
    eaw_params au, lit, lg;
    eaw_params_default(&au);
    au.mode = EAW_MODE_AUTO;
    au.threads = 2;
    lit = au;
    lit.mode = EAW_MODE_LITERAL;
    lg = lit;
    lg.color_distance = EAW_COLOR_DISTANCE_LOG;
    eaw_params la = au;
    la.levels_auto = 1;
    la.levels = 8;

    eaw_workspace *ws = NULL;
    CHECK(eaw_workspace_new(&ws) == EAW_OK);
    CHECK(eaw_workspace_bytes(ws) == 0);
    /* Every block starts as NaN bytes: a plane read before it is written shows. */
    for (int k = 0; k < EAW_WS_SLOTS; k++) {
        const size_t sz = 10 * (size_t)210 * 150 * sizeof(float);
        void *blk = eaw_ws_get(ws, k, sz);
        CHECK(blk != NULL);
        if (blk) memset(blk, 0xff, sz);
    }
    /* Largest first, so that every later call runs on blocks holding another frame's data. */
    same(&big, &au, ws, "auto, variance AOV");
    const size_t held = eaw_workspace_bytes(ws);
    CHECK(held >= EAW_WS_SLOTS * 10 * (size_t)210 * 150 * sizeof(float));
    same(&small, &au, ws, "auto, after a larger frame");
    same(&novar, &au, ws, "auto, local moments");
    same(&small, &la, ws, "auto, levels_auto");
    same(&big, &lit, ws, "literal");
    same(&small, &lg, ws, "literal, log distance");
    same(&novar, &lit, ws, "literal, after log");
    same(&small, &au, ws, "auto, after literal");
    CHECK(eaw_workspace_bytes(ws) >= held);

    /* A workspace in use by another call is refused, and usable again once free. */
    const size_t n = (size_t)small.w * small.h;
    float *o[3] = {malloc(n * 4), malloc(n * 4), malloc(n * 4)};
    CHECK(eaw_ws_enter(ws) == 1);
    CHECK(eaw_filter_ws(&small.f, o, &au, NULL, ws) == EAW_ERR_ARG);
    eaw_ws_leave(ws);
    CHECK(eaw_filter_ws(&small.f, o, &au, NULL, ws) == EAW_OK);
    /* A failing call (bad argument) leaves the workspace free. */
    eaw_params bad = au;
    bad.levels = 0;
    CHECK(eaw_filter_ws(&small.f, o, &bad, NULL, ws) == EAW_ERR_ARG);
    CHECK(eaw_filter_ws(&small.f, o, &au, NULL, ws) == EAW_OK);
    for (int c = 0; c < 3; c++)
        free(o[c]);
    eaw_workspace_free(ws);
    drop(&big);
    drop(&small);
    drop(&novar);
    CHECK_DONE();
}
