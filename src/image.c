/* image.c: building and freeing the in-memory planar parts that exrio reads into and writes from.
 */
#include "exrio_internal.h"
#include "planes.h"

#include <stdarg.h>
#include <stdio.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define set_err eaw_exr_set_err

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

eaw_result eaw_part_init(eaw_part *p, const char *name, int width, int height, int nchannels)
{
    if (!p) return EAW_ERR_ARG;
    memset(p, 0, sizeof *p);
    if (width <= 0 || height <= 0 || nchannels < 0) return EAW_ERR_ARG;
    if (name) {
        p->name = dup_str(name);
        if (!p->name) return EAW_ERR_NOMEM;
    }
    p->width = width;
    p->height = height;
    p->data_window[0] = 0;
    p->data_window[1] = 0;
    p->data_window[2] = width - 1;
    p->data_window[3] = height - 1;
    memcpy(p->display_window, p->data_window, sizeof p->data_window);
    p->compression = 3; /* ZIP: what a part built here would be written with by default */
    if (nchannels > 0) {
        p->channels = calloc((size_t)nchannels, sizeof *p->channels);
        if (!p->channels) {
            free(p->name);
            p->name = NULL;
            return EAW_ERR_NOMEM;
        }
    }
    p->nchannels = nchannels;
    for (int i = 0; i < nchannels; i++) {
        p->channels[i].x_sampling = 1;
        p->channels[i].y_sampling = 1;
    }
    return EAW_OK;
}

eaw_result eaw_part_set_channel(eaw_part *p, int i, const char *name, eaw_pixel_type type)
{
    if (!p || !name || !*name || i < 0 || i >= p->nchannels || p->width <= 0 || p->height <= 0)
        return EAW_ERR_ARG;
    if (type != EAW_PIXEL_UINT && type != EAW_PIXEL_HALF && type != EAW_PIXEL_FLOAT)
        return EAW_ERR_ARG;
    eaw_channel *c = &p->channels[i];
    size_t n = (size_t)p->width * (size_t)p->height;
    char *nm = dup_str(name);
    void *plane = eaw_calloc_planes(n, type == EAW_PIXEL_UINT ? sizeof(uint32_t) : sizeof(float));
    if (!nm || !plane) {
        free(nm);
        free(plane);
        return EAW_ERR_NOMEM;
    }
    free(c->name);
    free(c->data);
    free(c->udata);
    c->name = nm;
    c->type = type;
    c->x_sampling = c->y_sampling = 1;
    c->p_linear = 0;
    c->data = type == EAW_PIXEL_UINT ? NULL : plane;
    c->udata = type == EAW_PIXEL_UINT ? plane : NULL;
    return EAW_OK;
}

void eaw_part_free(eaw_part *p)
{
    if (!p) return;
    for (int i = 0; i < p->nchannels; i++) {
        free(p->channels[i].name);
        free(p->channels[i].data);
        free(p->channels[i].udata);
    }
    free(p->channels);
    free(p->name);
    memset(p, 0, sizeof *p);
}

int eaw_exr_find(const eaw_part *p, const char *name)
{
    if (!p || !name) return -1;
    for (int i = 0; i < p->nchannels; i++)
        if (p->channels[i].name && strcmp(p->channels[i].name, name) == 0) return i;
    return -1;
}

eaw_result eaw_parts_check(const eaw_part *parts, int nparts, char *err, size_t errlen)
{
    if (!parts || nparts < 1) {
        set_err(err, errlen, "nothing to write");
        return EAW_ERR_ARG;
    }
    for (int i = 0; i < nparts; i++) {
        const eaw_part *p = &parts[i];
        const int *dw = p->data_window;
        if (p->width < 1 || p->height < 1 || p->nchannels < 1 || !p->channels ||
            (int64_t)dw[2] - dw[0] + 1 != p->width || (int64_t)dw[3] - dw[1] + 1 != p->height) {
            set_err(err, errlen, "part %d: bad size, data window or channel count", i);
            return EAW_ERR_ARG;
        }
        if (p->display_window[2] < p->display_window[0] ||
            p->display_window[3] < p->display_window[1]) {
            set_err(err, errlen, "part %d: bad display window", i);
            return EAW_ERR_ARG;
        }
        for (int c = 0; c < p->nchannels; c++) {
            const eaw_channel *ch = &p->channels[c];
            if (!ch->name || !*ch->name || strlen(ch->name) > 255) {
                set_err(err, errlen, "part %d: channel %d has no usable name", i, c);
                return EAW_ERR_ARG;
            }
            if ((ch->type == EAW_PIXEL_UINT && !ch->udata) ||
                (ch->type != EAW_PIXEL_UINT && !ch->data) ||
                (ch->type != EAW_PIXEL_UINT && ch->type != EAW_PIXEL_HALF &&
                 ch->type != EAW_PIXEL_FLOAT)) {
                set_err(err, errlen, "channel '%s' has no data of its type", ch->name);
                return EAW_ERR_ARG;
            }
            for (int d = 0; d < c; d++)
                if (strcmp(p->channels[d].name, ch->name) == 0) {
                    set_err(err, errlen, "channel '%s' appears twice", ch->name);
                    return EAW_ERR_ARG;
                }
        }
        for (int j = 0; j < i && nparts > 1; j++)
            if (p->name && parts[j].name && strcmp(p->name, parts[j].name) == 0) {
                set_err(err, errlen, "part name '%s' appears twice", p->name);
                return EAW_ERR_ARG;
            }
        /* OpenEXR: displayWindow is shared by all parts of a file (the C++ library refuses
         * files where they differ). */
        if (memcmp(p->display_window, parts[0].display_window, sizeof p->display_window)) {
            set_err(err, errlen, "parts of one file must share the display window");
            return EAW_ERR_ARG;
        }
    }
    return EAW_OK;
}
