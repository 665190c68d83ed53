/* exrcmp.c: test helper for tests/exrio: compares exrio's decode with OpenImageIO's dump, copies
 * files through exrio, and checks refusals. Built by the test scripts against libeaw.
 *
 *   exrcmp check FILE.exr FILE.txt FILE.ref   decode (partially, then fully) and compare exactly
 *   exrcmp subsets FILE.exr                   decode 1 and 2 of the channels of part 0 (fresh
 *                                             opens) and compare with a full decode
 *   exrcmp copy IN OUT [COMPRESSION [half]]   read every part of IN, write OUT with IN as source
 *   exrcmp refuse FILE CODE TEXT              open+load must fail with eaw_result CODE, TEXT in
 *                                             the one-line message, the file name not
 *   exrcmp names FILE                         print part names, one per line ("-" for none)
 */
#include "exrio.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char *slurp(const char *path, long *n)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    *n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)*n + 1);
    if (b && fread(b, 1, (size_t)*n, fp) != (size_t)*n) {
        free(b);
        b = NULL;
    }
    fclose(fp);
    return b;
}

typedef struct entry {
    int part, w, h, x0, y0;
    char type;
    long off;
    char name[256];
} entry;

static int read_manifest(const char *path, entry **out)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    int n = 0, cap = 64;
    entry *e = malloc(sizeof *e * (size_t)cap);
    char line[512];
    while (fgets(line, sizeof line, fp)) {
        if (n == cap) e = realloc(e, sizeof *e * (size_t)(cap *= 2));
        entry *x = &e[n];
        char *tab = strchr(line, '\t');
        if (!tab) continue;
        x->part = atoi(line);
        char *nm = tab + 1, *t2 = strchr(nm, '\t');
        if (!t2 || t2 - nm >= (long)sizeof x->name) continue;
        memcpy(x->name, nm, (size_t)(t2 - nm));
        x->name[t2 - nm] = 0;
        if (sscanf(t2 + 1, "%c\t%d\t%d\t%d\t%d\t%ld", &x->type, &x->w, &x->h, &x->x0, &x->y0,
                   &x->off) == 6)
            n++;
    }
    fclose(fp);
    *out = e;
    return n;
}

static int compare_channel(const eaw_part *p, const entry *e, const unsigned char *ref)
{
    int c = eaw_exr_find(p, e->name);
    if (c < 0) {
        printf("FAIL: channel '%s' not found in part %d\n", e->name, e->part);
        return 1;
    }
    const eaw_channel *ch = &p->channels[c];
    if (p->width != e->w || p->height != e->h || p->data_window[0] != e->x0 ||
        p->data_window[1] != e->y0) {
        printf("FAIL: part %d window %dx%d at %d,%d, OIIO says %dx%d at %d,%d\n", e->part, p->width,
               p->height, p->data_window[0], p->data_window[1], e->w, e->h, e->x0, e->y0);
        return 1;
    }
    const void *got = e->type == 'u' ? (const void *)ch->udata : (const void *)ch->data;
    if ((e->type == 'u') != (ch->type == EAW_PIXEL_UINT) || !got) {
        printf("FAIL: channel '%s': type or data missing\n", e->name);
        return 1;
    }
    size_t n = (size_t)e->w * (size_t)e->h;
    if (memcmp(got, ref + e->off, n * 4) != 0) {
        size_t bad = 0, first = 0;
        for (size_t i = 0; i < n; i++)
            if (memcmp((const char *)got + 4 * i, ref + e->off + 4 * i, 4)) {
                if (!bad) first = i;
                bad++;
            }
        printf("FAIL: channel '%s' (part %d): %zu of %zu values differ, first at %zu\n", e->name,
               e->part, bad, n, first);
        return 1;
    }
    return 0;
}

static int check(const char *exr, const char *txt, const char *refp)
{
    entry *e = NULL;
    int n = read_manifest(txt, &e);
    long rn = 0;
    unsigned char *ref = slurp(refp, &rn);
    if (n <= 0 || !ref) {
        printf("FAIL: cannot read %s or %s\n", txt, refp);
        return 1;
    }
    char err[256];
    eaw_exr *f = NULL;
    if (eaw_exr_open(exr, 0, &f, err, sizeof err) != EAW_OK) {
        printf("FAIL: open %s: %s\n", exr, err);
        return 1;
    }
    int fails = 0;
    /* first only the first listed channel of each part, compared alone (partial decode) */
    for (int i = 0; i < n; i++) {
        if (i > 0 && e[i].part == e[i - 1].part) continue;
        const char *names[1] = {e[i].name};
        if (e[i].part >= f->nparts ||
            eaw_exr_load(f, e[i].part, names, 1, err, sizeof err) != EAW_OK) {
            printf("FAIL: load %s part %d: %s\n", e[i].name, e[i].part, err);
            fails++;
            continue;
        }
        fails += compare_channel(&f->parts[e[i].part], &e[i], ref);
        const eaw_part *p = &f->parts[e[i].part];
        for (int c = 0; c < p->nchannels; c++)
            if (strcmp(p->channels[c].name, e[i].name) &&
                (p->channels[c].data || p->channels[c].udata)) {
                printf("FAIL: '%s' decoded though not asked for\n", p->channels[c].name);
                fails++;
            }
    }
    /* then everything */
    for (int pi = 0; pi < f->nparts; pi++)
        if (eaw_exr_load(f, pi, NULL, 0, err, sizeof err) != EAW_OK) {
            printf("FAIL: load part %d: %s\n", pi, err);
            fails++;
        }
    int counted = 0;
    for (int i = 0; i < n; i++) {
        if (e[i].part >= f->nparts) continue;
        fails += compare_channel(&f->parts[e[i].part], &e[i], ref);
        counted++;
    }
    int total = 0;
    for (int pi = 0; pi < f->nparts; pi++)
        total += f->parts[pi].nchannels;
    if (total != counted) {
        printf("FAIL: %d channels decoded, OIIO lists %d\n", total, counted);
        fails++;
    }
    printf("%s %s: %d channel(s) in %d part(s) match OIIO%s\n", fails ? "FAIL" : "ok", exr, counted,
           f->nparts, f->parts[0].tiled ? " (tiled)" : "");
    eaw_exr_close(f);
    free(e);
    free(ref);
    return fails != 0;
}

static int subsets(const char *exr)
{
    char err[256];
    eaw_exr *full = NULL;
    if (eaw_exr_open(exr, 0, &full, err, sizeof err) != EAW_OK ||
        eaw_exr_load(full, 0, NULL, 0, err, sizeof err) != EAW_OK) {
        printf("FAIL: %s: %s\n", exr, err);
        return 1;
    }
    const eaw_part *fp = &full->parts[0];
    int nch = fp->nchannels, fails = 0;
    size_t n = (size_t)fp->width * fp->height;
    for (int mask = 1; mask < (1 << nch) - 1 && nch <= 4; mask++) {
        eaw_exr *f = NULL;
        const char *names[4];
        int nn = 0;
        for (int c = 0; c < nch; c++)
            if (mask & (1 << c)) names[nn++] = fp->channels[c].name;
        if (nn > 2) continue; /* 1 or 2 of 3 (or 4) channels: the crashing case */
        if (eaw_exr_open(exr, 0, &f, err, sizeof err) != EAW_OK ||
            eaw_exr_load(f, 0, names, nn, err, sizeof err) != EAW_OK) {
            printf("FAIL: subset %d: %s\n", mask, err);
            fails++;
            eaw_exr_close(f);
            continue;
        }
        for (int c = 0; c < nch; c++) {
            const float *d = f->parts[0].channels[c].data;
            if (!(mask & (1 << c))) {
                if (d) fails++, printf("FAIL: subset %d decoded channel %d\n", mask, c);
            } else if (!d || memcmp(d, fp->channels[c].data, n * 4)) {
                fails++;
                printf("FAIL: subset %d channel %s differs from the full decode\n", mask,
                       fp->channels[c].name);
            }
        }
        eaw_exr_close(f);
    }
    printf("%s %s: partial decodes of part 0 match the full decode\n", fails ? "FAIL" : "ok", exr);
    eaw_exr_close(full);
    return fails != 0;
}

static int copy(const char *in, const char *out, int compression, int half)
{
    char err[256];
    eaw_exr *f = NULL;
    if (eaw_exr_open(in, 0, &f, err, sizeof err) != EAW_OK) {
        printf("FAIL: open %s: %s\n", in, err);
        return 1;
    }
    for (int pi = 0; pi < f->nparts; pi++)
        if (eaw_exr_load(f, pi, NULL, 0, err, sizeof err) != EAW_OK) {
            printf("FAIL: load %s: %s\n", in, err);
            return 1;
        }
    eaw_write_options o;
    eaw_write_options_default(&o);
    if (compression >= 0) o.compression = compression;
    o.half = half;
    eaw_result r = eaw_exr_write(out, f->parts, f->nparts, f, &o, NULL, 0, err, sizeof err);
    if (r != EAW_OK) printf("FAIL: write %s: %s\n", out, err);
    eaw_exr_close(f);
    return r != EAW_OK;
}

static int refuse(const char *path, int code, const char *text)
{
    char err[256] = "";
    eaw_exr *f = NULL;
    eaw_result r = eaw_exr_open(path, 0, &f, err, sizeof err);
    for (int pi = 0; r == EAW_OK && pi < f->nparts; pi++)
        r = eaw_exr_load(f, pi, NULL, 0, err, sizeof err);
    eaw_exr_close(f);
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    if ((int)r != code || !strstr(err, text) || strstr(err, base) || strchr(err, '\n')) {
        printf("FAIL: %s: result %d '%s', wanted %d with '%s'\n", path, r, err, code, text);
        return 1;
    }
    printf("ok %s refused: %s\n", path, err);
    return 0;
}

static int names(const char *path)
{
    char err[256];
    eaw_exr *f = NULL;
    if (eaw_exr_open(path, 0, &f, err, sizeof err) != EAW_OK) {
        printf("FAIL: %s\n", err);
        return 1;
    }
    for (int pi = 0; pi < f->nparts; pi++)
        printf("%s\n", f->parts[pi].name ? f->parts[pi].name : "-");
    eaw_exr_close(f);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 5 && !strcmp(argv[1], "check")) return check(argv[2], argv[3], argv[4]);
    if (argc == 3 && !strcmp(argv[1], "subsets")) return subsets(argv[2]);
    if (argc >= 4 && !strcmp(argv[1], "copy"))
        return copy(argv[2], argv[3], argc > 4 ? atoi(argv[4]) : -1,
                    argc > 5 && !strcmp(argv[5], "half"));
    if (argc == 5 && !strcmp(argv[1], "refuse")) return refuse(argv[2], atoi(argv[3]), argv[4]);
    if (argc == 3 && !strcmp(argv[1], "names")) return names(argv[2]);
    fprintf(stderr, "usage: see the top of exrcmp.c\n");
    return 2;
}
