/* frames.c: frame-number patterns in file names, frame specs, sharding of a frame list. */
#include "frames.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Finds the next token at or after s: returns its start and sets *len and *width, or NULL. */
static const char *find_token(const char *s, size_t *len, int *width)
{
    for (const char *c = s; *c; c++) {
        if (*c == '#' || *c == '@') {
            const char *e = c;
            while (*e == *c)
                e++;
            *len = (size_t)(e - c);
            *width = (int)*len;
            return c;
        }
        if (*c == '%' && c[1] == '%') {
            c++; /* printf's %%, one '%' of the name (unescape) */
            continue;
        }
        if (*c == '%') {
            /* %d or %0Nd; any other '%' is an ordinary character of the name. */
            const char *e = c + 1;
            int w = 0;
            if (*e == '0') {
                e++;
                if (!isdigit((unsigned char)*e)) continue;
                while (isdigit((unsigned char)*e) && w < 1000)
                    w = w * 10 + (*e++ - '0');
            }
            if (*e != 'd') continue;
            *len = (size_t)(e + 1 - c);
            *width = w;
            return c;
        }
    }
    return NULL;
}

/* The n bytes at s with printf's %% as one '%', into a new string (NULL: out of memory). */
static char *unescape(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    size_t o = 0;
    for (size_t i = 0; d && i < n; i++) {
        d[o++] = s[i];
        if (s[i] == '%' && i + 1 < n && s[i + 1] == '%') i++;
    }
    if (d) d[o] = 0;
    return d;
}

int eaw_pattern_has_token(const char *s)
{
    size_t len;
    int w;
    return s && find_token(s, &len, &w) != NULL;
}

eaw_result eaw_pattern_parse(const char *s, eaw_pattern *p, char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    size_t len, len2;
    int w, w2;
    const char *t = find_token(s, &len, &w);
    if (!t) {
        snprintf(err, errlen,
                 "no frame number in '%s'; mark it with #### (one # per digit), @ or %%04d", s);
        return EAW_ERR_ARG;
    }
    const char *t2 = find_token(t + len, &len2, &w2);
    if (t2) {
        snprintf(err, errlen, "more than one frame number in '%s' ('%.*s' and '%.*s'); use one", s,
                 (int)len, t, (int)len2, t2);
        return EAW_ERR_ARG;
    }
    if (w > 12) {
        snprintf(err, errlen, "frame number of %d digits in '%s'; at most 12", w, s);
        return EAW_ERR_ARG;
    }
    p->prefix = unescape(s, (size_t)(t - s));
    p->suffix = unescape(t + len, strlen(t + len));
    if (!p->prefix || !p->suffix) {
        eaw_pattern_free(p);
        snprintf(err, errlen, "out of memory");
        return EAW_ERR_NOMEM;
    }
    p->width = w;
    return EAW_OK;
}

int eaw_pattern_format(const eaw_pattern *p, int frame, char *out, size_t outlen)
{
    return snprintf(out, outlen, "%s%0*d%s", p->prefix, p->width, frame, p->suffix);
}

int eaw_pattern_match(const eaw_pattern *p, const char *path, int *frame)
{
    size_t lp = strlen(p->prefix), ls = strlen(p->suffix), l = strlen(path);
    if (l <= lp + ls || strncmp(path, p->prefix, lp) != 0 || strcmp(path + l - ls, p->suffix) != 0)
        return 0;
    const char *d = path + lp, *e = path + l - ls;
    const char *q = d + (*d == '-');
    if (q == e) return 0;
    long long v = 0;
    for (; q < e; q++) {
        if (!isdigit((unsigned char)*q)) return 0;
        v = v * 10 + (*q - '0');
        if (v > INT_MAX) return 0;
    }
    if (*d == '-') v = -v;
    /* Same padding as the pattern writes it: f_01.exr is not frame 1 of f_####.exr. */
    char buf[32];
    snprintf(buf, sizeof buf, "%0*d", p->width, (int)v);
    if (strlen(buf) != (size_t)(e - d) || strncmp(buf, d, (size_t)(e - d)) != 0) return 0;
    *frame = (int)v;
    return 1;
}

void eaw_pattern_free(eaw_pattern *p)
{
    free(p->prefix);
    free(p->suffix);
    p->prefix = p->suffix = NULL;
}

/* An absolute form of path with "", "." and ".." components removed by their text alone. */
static int lexical(const char *path, char *out, size_t outlen)
{
    char buf[8192] = "";
    if (path[0] != '/' && !getcwd(buf, sizeof buf)) return 0;
    size_t n = strlen(buf);
    if ((size_t)snprintf(buf + n, sizeof buf - n, "/%s", path) >= sizeof buf - n) return 0;
    size_t o = 0;
    for (const char *s = buf; *s;) {
        while (*s == '/')
            s++;
        const char *e = s;
        while (*e && *e != '/')
            e++;
        size_t len = (size_t)(e - s);
        if (len == 2 && s[0] == '.' && s[1] == '.') {
            while (o > 0 && out[o - 1] != '/')
                o--;
            if (o > 0) o--;
        } else if (len && !(len == 1 && s[0] == '.')) {
            if (o + len + 2 > outlen) return 0;
            out[o++] = '/';
            memcpy(out + o, s, len);
            o += len;
        }
        s = e;
    }
    if (!o) {
        if (outlen < 2) return 0;
        out[o++] = '/';
    }
    out[o] = 0;
    return 1;
}

int eaw_path_normalize(const char *path, char *out, size_t outlen, eaw_path_cache *cache)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    char dir[4096], rbuf[4096];
    size_t dl = slash ? (size_t)(slash - path) : 0;
    if (dl >= sizeof dir) return 0;
    if (!slash)
        strcpy(dir, ".");
    else if (!dl)
        strcpy(dir, "/");
    else {
        memcpy(dir, path, dl);
        dir[dl] = 0;
    }
    const char *real = rbuf;
    if (cache && cache->valid && strcmp(cache->dir, dir) == 0) {
        real = cache->real;
    } else {
        char *rp = realpath(dir, NULL);
        int fits = rp ? (size_t)snprintf(rbuf, sizeof rbuf, "%s", rp) < sizeof rbuf
                      : lexical(dir, rbuf, sizeof rbuf);
        free(rp);
        if (!fits) return 0;
        if (cache) {
            memcpy(cache->dir, dir, strlen(dir) + 1);
            memcpy(cache->real, rbuf, strlen(rbuf) + 1);
            cache->valid = 1;
        }
    }
    const char *sep = real[strlen(real) - 1] == '/' ? "" : "/";
    if ((size_t)snprintf(out, outlen, "%s%s%s", real, sep, base) >= outlen) return 0;
    /* "dir/.." names a directory, not a file to write: its text is resolved too. */
    if (strcmp(base, ".") == 0 || strcmp(base, "..") == 0) {
        char tmp[8192];
        if ((size_t)snprintf(tmp, sizeof tmp, "%s", out) >= sizeof tmp) return 0;
        return lexical(tmp, out, outlen);
    }
    return 1;
}

void eaw_frames_free(eaw_frames *f)
{
    free(f->v);
    f->v = NULL;
    f->n = 0;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

static void sort_unique(eaw_frames *f)
{
    if (!f->n) return;
    qsort(f->v, f->n, sizeof *f->v, cmp_int);
    size_t m = 1;
    for (size_t i = 1; i < f->n; i++)
        if (f->v[i] != f->v[m - 1]) f->v[m++] = f->v[i];
    f->n = m;
}

/* Parses an optionally negative integer at *s; advances *s. 0 if there is none or it overflows. */
static int parse_num(const char **s, long long *out)
{
    const char *c = *s;
    int neg = 0;
    if (*c == '-') {
        neg = 1;
        c++;
    }
    if (!isdigit((unsigned char)*c)) return 0;
    long long v = 0;
    while (isdigit((unsigned char)*c)) {
        v = v * 10 + (*c++ - '0');
        if (v > INT_MAX) return 0;
    }
    *out = neg ? -v : v;
    *s = c;
    return 1;
}

#define SPEC_FORMS "forms: 7, 1-240, 1-240x2, 1-240:2, 1-240y2, lists such as 1,3,5-9"

static eaw_result spec_error(const char *spec, const char *at, const char *what, char *err,
                             size_t errlen)
{
    /* A number where one was expected failed parse_num only by its size: say that. */
    const char *c = at + (*at == '-');
    if (isdigit((unsigned char)*c)) {
        long long v = 0;
        while (isdigit((unsigned char)*c) && v <= INT_MAX)
            v = v * 10 + (*c++ - '0');
        if (v > INT_MAX) what = "a number beyond 2147483647 in magnitude";
    }
    snprintf(err, errlen, "--frames: '%s' is not a frame spec: %s at '%s' (" SPEC_FORMS ")", spec,
             what, *at ? at : "the end");
    return EAW_ERR_ARG;
}

static int push(eaw_frames *f, size_t *cap, long long v)
{
    if (f->n == *cap) {
        size_t nc = *cap ? *cap * 2 : 64;
        int *nv = realloc(f->v, nc * sizeof *nv);
        if (!nv) return 0;
        f->v = nv;
        *cap = nc;
    }
    f->v[f->n++] = (int)v;
    return 1;
}

eaw_result eaw_frames_parse(const char *spec, eaw_frames *out, char *err, size_t errlen)
{
    eaw_frames f = {0};
    size_t cap = 0;
    const char *s = spec;
    int items = 0;
    out->v = NULL;
    out->n = 0;
    for (;;) {
        while (*s == ' ' || *s == '\t')
            s++;
        if (!*s) break;
        if (items && *s == ',') {
            s++;
            while (*s == ' ' || *s == '\t')
                s++;
            if (!*s || *s == ',') {
                eaw_frames_free(&f);
                return spec_error(spec, s, "expected a frame after ','", err, errlen);
            }
        }
        long long a, b, step = 1;
        const char *at = s;
        if (!parse_num(&s, &a)) {
            eaw_frames_free(&f);
            return spec_error(spec, at, "expected a frame number", err, errlen);
        }
        b = a;
        int fill = 0;
        if (*s == '-') {
            s++;
            at = s;
            if (!parse_num(&s, &b)) {
                eaw_frames_free(&f);
                return spec_error(spec, at, "expected the last frame after '-'", err, errlen);
            }
            if (*s == 'x' || *s == ':' || *s == 'y') {
                fill = *s == 'y';
                char sep = *s++;
                at = s;
                if (!parse_num(&s, &step) || step == 0) {
                    eaw_frames_free(&f);
                    char what[64];
                    snprintf(what, sizeof what, "expected a non-zero step after '%c'", sep);
                    return spec_error(spec, at, what, err, errlen);
                }
                if (step < 0 && (sep != ':' || b >= a)) {
                    eaw_frames_free(&f);
                    return spec_error(spec, at,
                                      "a negative step only counts down, with ':' (10-1:-1)", err,
                                      errlen);
                }
                if (step < 0) step = -step;
            }
        }
        if (*s && *s != ',' && *s != ' ' && *s != '\t') {
            eaw_frames_free(&f);
            return spec_error(spec, s, "unexpected character", err, errlen);
        }
        long long dir = b >= a ? 1 : -1;
        long long count = (b - a) * dir + 1;
        long long adds = fill ? count - (count + step - 1) / step : (count + step - 1) / step;
        if ((long long)f.n + adds > EAW_FRAMES_MAX) {
            eaw_frames_free(&f);
            snprintf(err, errlen, "--frames: '%s' names more than %d frames; split the job", spec,
                     EAW_FRAMES_MAX);
            return EAW_ERR_ARG;
        }
        for (long long i = 0; adds > 0 && i < count; i += fill ? 1 : step) { /* y1: none */
            if (fill && i % step == 0) continue;
            if (!push(&f, &cap, a + dir * i)) {
                eaw_frames_free(&f);
                snprintf(err, errlen, "out of memory");
                return EAW_ERR_NOMEM;
            }
        }
        items++;
    }
    if (!items) return spec_error(spec, s, "no frames", err, errlen);
    sort_unique(&f);
    if (!f.n) {
        snprintf(err, errlen, "--frames: '%s' names no frame", spec);
        return EAW_ERR_ARG;
    }
    *out = f;
    return EAW_OK;
}

eaw_result eaw_frames_scan(const eaw_pattern *p, eaw_frames *out, char *err, size_t errlen)
{
    out->v = NULL;
    out->n = 0;
    if (strchr(p->suffix, '/')) {
        snprintf(err, errlen,
                 "the frame number is in a directory name; list the frames with --frames");
        return EAW_ERR_ARG;
    }
    const char *slash = strrchr(p->prefix, '/');
    char *dir = slash ? strndup(p->prefix, (size_t)(slash - p->prefix) + 1) : strdup(".");
    if (!dir) return EAW_ERR_NOMEM;
    DIR *d = opendir(dir);
    if (!d) {
        snprintf(err, errlen, "cannot read the directory %s: %s", dir, strerror(errno));
        free(dir);
        return EAW_ERR_IO;
    }
    /* Match full paths so that the prefix's directory part compares as written. */
    size_t dl = slash ? strlen(dir) : 0;
    int lo = INT_MAX, hi = INT_MIN, found = 0;
    struct dirent *e;
    char path[4096];
    while ((e = readdir(d))) {
        if (dl + strlen(e->d_name) + 1 > sizeof path) continue;
        memcpy(path, dir, dl);
        strcpy(path + dl, e->d_name);
        int fr;
        if (!eaw_pattern_match(p, path, &fr)) continue;
        found = 1;
        if (fr < lo) lo = fr;
        if (fr > hi) hi = fr;
    }
    closedir(d);
    free(dir);
    if (!found) {
        snprintf(err, errlen, "no files match; give the frames with --frames");
        return EAW_ERR_ARG;
    }
    if ((long long)hi - lo + 1 > EAW_FRAMES_MAX) {
        snprintf(err, errlen, "frames %d to %d are more than %d; give --frames", lo, hi,
                 EAW_FRAMES_MAX);
        return EAW_ERR_ARG;
    }
    out->n = (size_t)((long long)hi - lo + 1);
    out->v = malloc(out->n * sizeof *out->v);
    if (!out->v) {
        out->n = 0;
        return EAW_ERR_NOMEM;
    }
    for (size_t i = 0; i < out->n; i++)
        out->v[i] = lo + (int)i;
    return EAW_OK;
}

void eaw_frames_shard(eaw_frames *f, int k, int n, int block)
{
    if (n <= 1) return;
    size_t m = 0;
    if (block) {
        /* Run k is [k*len/n, (k+1)*len/n): lengths differ by at most one, all frames covered. */
        size_t a = (size_t)((uint64_t)k * f->n / (uint64_t)n);
        size_t b = (size_t)((uint64_t)(k + 1) * f->n / (uint64_t)n);
        for (size_t i = a; i < b; i++)
            f->v[m++] = f->v[i];
    } else {
        for (size_t i = (size_t)k; i < f->n; i += (size_t)n)
            f->v[m++] = f->v[i];
    }
    f->n = m;
}

static int parse_whole(const char *s, long long *out)
{
    const char *c = s;
    if (!parse_num(&c, out) || *c) return 0;
    return 1;
}

eaw_result eaw_shard_parse(const char *s, int *k, int *n, char *err, size_t errlen)
{
    const char *slash = strchr(s, '/');
    long long kk, nn;
    char a[32];
    if (slash && (size_t)(slash - s) < sizeof a) {
        memcpy(a, s, (size_t)(slash - s));
        a[slash - s] = 0;
        if (parse_whole(a, &kk) && parse_whole(slash + 1, &nn) && nn >= 1 && kk >= 0 && kk < nn) {
            *k = (int)kk;
            *n = (int)nn;
            return EAW_OK;
        }
    }
    snprintf(err, errlen, "--shard: '%s' is not K/N with 0 <= K < N (e.g. 0/4 ... 3/4) nor 'auto'",
             s);
    return EAW_ERR_ARG;
}

static int env_int(const char *name, long long *v)
{
    const char *s = getenv(name);
    return s && *s && parse_whole(s, v);
}

eaw_result eaw_shard_from_env(int *k, int *n, int *found, char *err, size_t errlen)
{
    long long id, count, min = 0, step = 1, max;
    *k = 0;
    *n = 1;
    *found = 0;
    if (!getenv("SLURM_ARRAY_TASK_ID")) return EAW_OK;
    if (!env_int("SLURM_ARRAY_TASK_ID", &id)) {
        snprintf(err, errlen, "--shard auto: SLURM_ARRAY_TASK_ID='%s' is not a number",
                 getenv("SLURM_ARRAY_TASK_ID"));
        return EAW_ERR_ARG;
    }
    env_int("SLURM_ARRAY_TASK_MIN", &min);
    if (getenv("SLURM_ARRAY_TASK_STEP") && (!env_int("SLURM_ARRAY_TASK_STEP", &step) || step < 1))
        step = 1;
    if (!env_int("SLURM_ARRAY_TASK_COUNT", &count)) {
        if (!env_int("SLURM_ARRAY_TASK_MAX", &max)) {
            snprintf(err, errlen,
                     "--shard auto: SLURM_ARRAY_TASK_ID is set but neither "
                     "SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MAX; give --shard K/N");
            return EAW_ERR_ARG;
        }
        count = (max - min) / step + 1;
    }
    if (count < 1 || id < min || (id - min) % step != 0 || (id - min) / step >= count) {
        snprintf(err, errlen,
                 "--shard auto: array task %lld is not one of %lld tasks from %lld in steps of "
                 "%lld (an irregular --array list?); give --shard K/N",
                 id, count, min, step);
        return EAW_ERR_ARG;
    }
    *k = (int)((id - min) / step);
    *n = (int)count;
    *found = 1;
    return EAW_OK;
}

int eaw_same_path(const char *a, const char *b)
{
    if (strcmp(a, b) == 0) return 1;
    struct stat sa, sb;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino)
        return 1;
    char na[4096], nb[4096];
    return eaw_path_normalize(a, na, sizeof na, NULL) &&
           eaw_path_normalize(b, nb, sizeof nb, NULL) && strcmp(na, nb) == 0;
}
