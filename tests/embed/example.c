/* example.c: a host application embedding libeaw through its installed header and pkg-config. */
#include <eaw.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* A flat grey square on black with deterministic noise; filtering must bring it back towards the
 * clean image while keeping the edge (the normals differ across it). */
int main(void)
{
    enum { W = 64, H = 48 };
    static float col[3][W * H], nrm[3][W * H], clean[W * H], out[3][W * H];
    unsigned s = 12345;
    for (int i = 0; i < W * H; i++) {
        int inside = (i % W) >= 16 && (i % W) < 48;
        clean[i] = inside ? 0.5f : 0.0f;
        for (int c = 0; c < 3; c++) {
            s = s * 1664525u + 1013904223u;
            col[c][i] = clean[i] + 0.1f * ((float)(s >> 8) / 16777216.0f - 0.5f);
            nrm[c][i] = c == 2 ? 1.0f : (c == 0 ? (inside ? 1.0f : -1.0f) : 0.0f);
        }
    }
    eaw_frame f = {0};
    f.width = W;
    f.height = H;
    for (int c = 0; c < 3; c++) {
        f.color[c] = col[c];
        f.normal[c] = nrm[c];
    }
    eaw_params p;
    eaw_params_default(&p);
    p.sigma_color = 0.5f;
    float *const o[3] = {out[0], out[1], out[2]};
    eaw_report rep;
    eaw_result r = eaw_filter(&f, o, &p, &rep);
    if (r != EAW_OK) {
        fprintf(stderr, "eaw_filter: %s\n", eaw_result_string(r));
        return 1;
    }
    /* A host filtering many frames keeps one workspace for them: the same bits. */
    static float again[3][W * H];
    float *const o2[3] = {again[0], again[1], again[2]};
    eaw_workspace *ws = NULL;
    if (eaw_workspace_new(&ws) != EAW_OK) return 1;
    for (int k = 0; k < 2 && r == EAW_OK; k++)
        r = eaw_filter_ws(&f, o2, &p, NULL, ws);
    eaw_workspace_free(ws);
    for (int i = 0; i < W * H && r == EAW_OK; i++)
        if (again[0][i] != out[0][i] || again[1][i] != out[1][i] || again[2][i] != out[2][i]) {
            fprintf(stderr, "eaw_filter_ws: pixel %d differs from eaw_filter\n", i);
            return 1;
        }
    if (r != EAW_OK) {
        fprintf(stderr, "eaw_filter_ws: %s\n", eaw_result_string(r));
        return 1;
    }
    double e_in = 0, e_out = 0;
    for (int i = 0; i < W * H; i++) {
        e_in += (col[0][i] - clean[i]) * (col[0][i] - clean[i]);
        e_out += (out[0][i] - clean[i]) * (out[0][i] - clean[i]);
    }
    printf("libeaw %s (header %s), isa %s: rmse %.5f -> %.5f\n", eaw_version(), EAW_VERSION_STRING,
           eaw_isa_name(rep.isa_used), sqrt(e_in / (W * H)), sqrt(e_out / (W * H)));
    return e_out < 0.25 * e_in ? 0 : 1;
}
