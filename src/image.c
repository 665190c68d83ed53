/* image.c: building and freeing the in-memory planar parts that exrio reads into and writes from.
 */
#include "exrio.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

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
    void *plane = type == EAW_PIXEL_UINT ? calloc(n, sizeof(uint32_t)) : calloc(n, sizeof(float));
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
