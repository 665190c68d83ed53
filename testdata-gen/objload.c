/* objload.c: a Wavefront OBJ/MTL reader for --obj (positions, normals, polygons, Kd and Ke). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenes.h"

typedef struct vec_f {
    float *v;
    size_t n, cap;
} vec_f;

typedef struct vec_i {
    int *v;
    size_t n, cap;
} vec_i;

static int push_f(vec_f *a, float x)
{
    if (a->n == a->cap) {
        size_t nc = a->cap ? 2 * a->cap : 256;
        float *p = realloc(a->v, nc * sizeof *p);
        if (!p) return 0;
        a->v = p, a->cap = nc;
    }
    a->v[a->n++] = x;
    return 1;
}

static int push_i(vec_i *a, int x)
{
    if (a->n == a->cap) {
        size_t nc = a->cap ? 2 * a->cap : 256;
        int *p = realloc(a->v, nc * sizeof *p);
        if (!p) return 0;
        a->v = p, a->cap = nc;
    }
    a->v[a->n++] = x;
    return 1;
}

typedef struct mtl {
    char name[128];
    v3 kd, ke;
} mtl;

typedef struct mtl_set {
    mtl *m;
    int n, cap;
} mtl_set;

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = 0;
    return s;
}

/* Reads newmtl/Kd/Ke from an MTL file; a missing file is not an error (the OBJ keeps grey). */
static int read_mtl(const char *path, mtl_set *ms)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    char line[1024];
    while (fgets(line, sizeof line, f)) {
        char *s = trim(line);
        if (!strncmp(s, "newmtl", 6) && (s[6] == ' ' || s[6] == '\t')) {
            if (ms->n == ms->cap) {
                int nc = ms->cap ? 2 * ms->cap : 16;
                mtl *p = realloc(ms->m, (size_t)nc * sizeof *p);
                if (!p) {
                    fclose(f);
                    return -1;
                }
                ms->m = p, ms->cap = nc;
            }
            mtl *m = &ms->m[ms->n++];
            snprintf(m->name, sizeof m->name, "%s", trim(s + 7));
            m->kd = v3s(0.7f);
            m->ke = v3s(0.0f);
        } else if (ms->n && !strncmp(s, "Kd ", 3)) {
            v3 *c = &ms->m[ms->n - 1].kd;
            sscanf(s + 3, "%f %f %f", &c->x, &c->y, &c->z);
        } else if (ms->n && !strncmp(s, "Ke ", 3)) {
            v3 *c = &ms->m[ms->n - 1].ke;
            sscanf(s + 3, "%f %f %f", &c->x, &c->y, &c->z);
        }
    }
    fclose(f);
    return 0;
}

/* OBJ index (1-based, or negative from the end) to 0-based; -1 when out of range. */
static int fix_index(long i, size_t n)
{
    if (i > 0 && (size_t)i <= n) return (int)(i - 1);
    if (i < 0 && (size_t)(-i) <= n) return (int)((long)n + i);
    return -1;
}

eaw_result eaw_tr_load_obj(eaw_tr_scene *s, const char *path, float size, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return EAW_ERR_IO;
    }
    vec_f vp = {0}, vn = {0};
    vec_i fv = {0}, fn = {0}, fm = {0}; /* per face corner: position, normal; per triangle: mtl */
    mtl_set ms = {0};
    int cur = -1, ok = 1;
    long lineno = 0;
    eaw_result r = EAW_OK;
    char line[4096];
    while (ok && fgets(line, sizeof line, f)) {
        lineno++;
        char *s = trim(line);
        if (s[0] == 'v' && s[1] == ' ') {
            float x, y, z;
            if (sscanf(s + 2, "%f %f %f", &x, &y, &z) != 3) {
                snprintf(err, errlen, "%s:%ld: bad vertex", path, lineno);
                r = EAW_ERR_FORMAT;
                break;
            }
            ok = push_f(&vp, x) && push_f(&vp, y) && push_f(&vp, z);
        } else if (s[0] == 'v' && s[1] == 'n' && s[2] == ' ') {
            float x, y, z;
            if (sscanf(s + 3, "%f %f %f", &x, &y, &z) == 3)
                ok = push_f(&vn, x) && push_f(&vn, y) && push_f(&vn, z);
        } else if (s[0] == 'f' && s[1] == ' ') {
            int pv[64], pn[64], k = 0;
            char *save = NULL, *tok = strtok_r(s + 2, " \t", &save);
            while (tok && k < 64) {
                char *e;
                long iv = strtol(tok, &e, 10), in = 0;
                if (*e == '/') {
                    char *e2;
                    strtol(e + 1, &e2, 10); /* texture coordinates are not used */
                    if (*e2 == '/') in = strtol(e2 + 1, NULL, 10);
                }
                pv[k] = fix_index(iv, vp.n / 3);
                pn[k] = in ? fix_index(in, vn.n / 3) : -1;
                if (pv[k] < 0) {
                    snprintf(err, errlen, "%s:%ld: face index out of range", path, lineno);
                    r = EAW_ERR_FORMAT;
                    break;
                }
                k++;
                tok = strtok_r(NULL, " \t", &save);
            }
            if (r != EAW_OK) break;
            for (int t = 1; ok && t + 1 < k; t++) /* fan triangulation */
                ok = push_i(&fv, pv[0]) && push_i(&fv, pv[t]) && push_i(&fv, pv[t + 1]) &&
                     push_i(&fn, pn[0]) && push_i(&fn, pn[t]) && push_i(&fn, pn[t + 1]) &&
                     push_i(&fm, cur);
        } else if (!strncmp(s, "mtllib ", 7)) {
            char dir[2048], mp[4096];
            snprintf(dir, sizeof dir, "%s", path);
            char *slash = strrchr(dir, '/');
            if (slash)
                slash[1] = 0;
            else
                dir[0] = 0;
            snprintf(mp, sizeof mp, "%s%s", dir, trim(s + 7));
            if (read_mtl(mp, &ms) < 0) ok = 0;
        } else if (!strncmp(s, "usemtl ", 7)) {
            char *name = trim(s + 7);
            cur = -1;
            for (int i = 0; i < ms.n; i++)
                if (!strcmp(ms.m[i].name, name)) cur = i;
        }
    }
    fclose(f);
    if (!ok) {
        snprintf(err, errlen, "%s: out of memory", path);
        r = EAW_ERR_NOMEM;
    }
    if (r == EAW_OK && fm.n == 0) {
        snprintf(err, errlen, "%s: no faces", path);
        r = EAW_ERR_FORMAT;
    }
    if (r == EAW_OK) {
        /* Fit into a cube of edge `size` standing on the floor, centred in x and z. */
        v3 lo = v3s(1e30f), hi = v3s(-1e30f);
        for (size_t i = 0; i < fv.n; i++) {
            const float *p = vp.v + 3 * fv.v[i];
            lo = v3_(fminf(lo.x, p[0]), fminf(lo.y, p[1]), fminf(lo.z, p[2]));
            hi = v3_(fmaxf(hi.x, p[0]), fmaxf(hi.y, p[1]), fmaxf(hi.z, p[2]));
        }
        float ext = vmaxc(vsub(hi, lo));
        float sc = ext > 0.0f ? size / ext : 1.0f;
        v3 off = v3_(-0.5f * (lo.x + hi.x), -lo.y, -0.5f * (lo.z + hi.z));
        int base = s->nmats, grey = -1;
        for (int i = 0; i < ms.n && r == EAW_OK; i++) {
            eaw_tr_material m = {
                .bsdf = EAW_TR_DIFFUSE, .color = ms.m[i].kd, .emission = ms.m[i].ke};
            if (eaw_tr_add_material(s, m) < 0) r = EAW_ERR_NOMEM;
        }
        if (r == EAW_OK &&
            (grey = eaw_tr_add_material(s, (eaw_tr_material){.color = v3s(0.7f)})) < 0)
            r = EAW_ERR_NOMEM;
        for (size_t t = 0; r == EAW_OK && t < fm.n; t++) {
            v3 P[3], N[3];
            int hasn = 1;
            for (int k = 0; k < 3; k++) {
                const float *p = vp.v + 3 * fv.v[3 * t + k];
                P[k] = vscale(vadd(v3_(p[0], p[1], p[2]), off), sc);
                int ni = fn.v[3 * t + k];
                if (ni < 0)
                    hasn = 0;
                else
                    N[k] = v3_(vn.v[3 * ni], vn.v[3 * ni + 1], vn.v[3 * ni + 2]);
            }
            int mat = fm.v[t] >= 0 ? base + fm.v[t] : grey;
            r = eaw_tr_add_tri(s, P[0], P[1], P[2], hasn ? &N[0] : NULL, hasn ? &N[1] : NULL,
                               hasn ? &N[2] : NULL, mat);
        }
        if (r == EAW_ERR_NOMEM) snprintf(err, errlen, "%s: out of memory", path);
    }
    free(vp.v);
    free(vn.v);
    free(fv.v);
    free(fn.v);
    free(fm.v);
    free(ms.m);
    return r;
}
