/* fuzz_exr.c: libFuzzer target: an arbitrary file through the reader, AOV detection, filter,
 * writer. */
#define _GNU_SOURCE /* memfd_create */
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aov.h"
#include "eaw.h"
#include "exrio.h"

/* Small, so that a header may claim far more than the input holds without the run going out of
 * memory: what is above it must be refused before allocation (EAW_ERR_LIMIT). */
#define FUZZ_MAX_BYTES (8u << 20)
/* The filter and the writer run on small images only, to keep executions fast. */
#define FUZZ_MAX_FILTER_PIXELS 4096

static char in_path[64];
static char out_dir[64];
static int in_fd = -1;
static FILE *devnull;

static int setup(void)
{
    /* A memfd is a regular file with a path (/proc/self/fd/N): eaw_exr_open reads it like any. */
    in_fd = memfd_create("eaw_fuzz_exr", 0);
    if (in_fd < 0) return -1;
    snprintf(in_path, sizeof in_path, "/proc/self/fd/%d", in_fd);
    snprintf(out_dir, sizeof out_dir, "/dev/shm/eaw_fuzz_%d", (int)getpid());
    mkdir(out_dir, 0700);
    devnull = fopen("/dev/null", "w");
    return devnull ? 0 : -1;
}

static void run_filter_and_write(eaw_exr *f, const eaw_aov_map *map)
{
    const eaw_aov_ref *c = &map->aov[EAW_AOV_COLOR];
    const eaw_part *p = &f->parts[c->part];
    size_t n = (size_t)p->width * (size_t)p->height;
    if (n > FUZZ_MAX_FILTER_PIXELS) return;
    eaw_frame fr;
    memset(&fr, 0, sizeof fr);
    fr.width = p->width;
    fr.height = p->height;
    const float **slot[3] = {fr.color, fr.normal, fr.position};
    for (int k = 0; k < 3; k++) {
        const eaw_aov_ref *r = &map->aov[k];
        if (r->part < 0 || r->nchan != 3 || f->parts[r->part].width != p->width ||
            f->parts[r->part].height != p->height)
            continue;
        int ok = 1;
        for (int i = 0; i < 3; i++)
            ok = ok && r->chan[i] >= 0 && f->parts[r->part].channels[r->chan[i]].data;
        if (!ok) continue;
        for (int i = 0; i < 3; i++)
            slot[k][i] = f->parts[r->part].channels[r->chan[i]].data;
    }
    if (!fr.color[0]) return;
    float *out[3];
    for (int i = 0; i < 3; i++)
        out[i] = malloc(n * sizeof(float));
    eaw_params prm;
    eaw_params_default(&prm);
    prm.levels = 3;
    prm.threads = 1;
    eaw_report rep;
    if (out[0] && out[1] && out[2] && eaw_filter(&fr, out, &prm, &rep) == EAW_OK) {
        /* Write the colour part back with the input's attributes copied, as eawdenoise does. */
        eaw_part w = *p;
        eaw_channel ch[3];
        static const char *names[3] = {"B", "G", "R"};
        for (int i = 0; i < 3; i++) {
            memset(&ch[i], 0, sizeof ch[i]);
            ch[i].name = (char *)names[i];
            ch[i].type = EAW_PIXEL_HALF;
            ch[i].x_sampling = ch[i].y_sampling = 1;
            ch[i].data = out[2 - i];
        }
        w.channels = ch;
        w.nchannels = 3;
        eaw_write_options wo;
        eaw_write_options_default(&wo);
        wo.threads = 1;
        char path[128], err[512];
        snprintf(path, sizeof path, "%s/out.exr", out_dir);
        eaw_exr_write(path, &w, 1, f, &wo, NULL, 0, err, sizeof err);
        unlink(path);
    }
    for (int i = 0; i < 3; i++)
        free(out[i]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (in_fd < 0 && setup() != 0) abort();
    if (ftruncate(in_fd, 0) != 0) abort();
    for (size_t done = 0; done < size;) {
        ssize_t k = pwrite(in_fd, data + done, size - done, (off_t)done);
        if (k <= 0) abort();
        done += (size_t)k;
    }
    eaw_exr *f = NULL;
    char err[1024];
    eaw_result r = eaw_exr_open(in_path, FUZZ_MAX_BYTES, &f, err, sizeof err);
    if (r != EAW_OK) {
        if (f) abort();                            /* the contract: *out is NULL on failure */
        if (!err[0] || strchr(err, '\n')) abort(); /* a one-line reason is always given */
        return 0;
    }
    eaw_aov_overrides ov;
    memset(&ov, 0, sizeof ov);
    eaw_aov_map map;
    int mapped = eaw_aov_detect(f, &ov, &map, err, sizeof err) == EAW_OK;
    if (mapped) eaw_aov_print(devnull, f, &map);
    eaw_aov_ref one;
    eaw_aov_detect_one(f, EAW_AOV_NORMAL, NULL, &one, err, sizeof err);
    int loaded = 1;
    for (int p = 0; p < f->nparts; p++)
        if (eaw_exr_load(f, p, NULL, 0, err, sizeof err) != EAW_OK) loaded = 0;
    if (mapped && loaded) run_filter_and_write(f, &map);
    eaw_exr_close(f);
    return 0;
}
