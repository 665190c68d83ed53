/* workspace.c: scratch memory that eaw_filter_ws keeps between calls (eaw_workspace). */
#include <stdatomic.h>
#include <stdlib.h>

#include "atrous_internal.h"

/*
 * Auto mode at 1080p takes about 70 MB of scratch planes per call. Fresh from the system they are
 * zeroed by the kernel on first touch, which cost auto mode about a tenth of its filter time in a
 * loop over frames (tests/bench/auto, --time-1080 with and without a workspace); literal mode's
 * smaller planes, from the C library's heap, came back already mapped only some of the time. A
 * workspace keeps each slot's block for the next call instead; the values a call computes never
 * depend on what a block held before (every plane is written before it is read).
 */
struct eaw_workspace {
    void *block[EAW_WS_SLOTS];
    size_t size[EAW_WS_SLOTS];
    atomic_flag busy; /* set while a call uses it */
};

eaw_result eaw_workspace_new(eaw_workspace **ws)
{
    if (!ws) return EAW_ERR_ARG;
    *ws = calloc(1, sizeof **ws);
    if (!*ws) return EAW_ERR_NOMEM;
    atomic_flag_clear(&(*ws)->busy);
    return EAW_OK;
}

void eaw_workspace_free(eaw_workspace *ws)
{
    if (!ws) return;
    for (int i = 0; i < EAW_WS_SLOTS; i++)
        free(ws->block[i]);
    free(ws);
}

size_t eaw_workspace_bytes(const eaw_workspace *ws)
{
    size_t b = 0;
    for (int i = 0; ws && i < EAW_WS_SLOTS; i++)
        b += ws->size[i];
    return b;
}

int eaw_ws_enter(eaw_workspace *ws)
{
    return !ws || !atomic_flag_test_and_set(&ws->busy);
}

void eaw_ws_leave(eaw_workspace *ws)
{
    if (ws) atomic_flag_clear(&ws->busy);
}

void *eaw_ws_get(eaw_workspace *ws, int slot, size_t bytes)
{
    /* Without a workspace every block is fresh, huge-page advised. Literal's came from malloc
     * once, on the grounds that a loop over frames gets it back from the heap, but a single-frame
     * run (the command line) never does, and bench_auto's loop did not either: literal took
     * 0.069-0.075 s per call against 0.052 s with a workspace, and 0.053-0.055 s advised; its
     * filter on the command line 0.097 -> 0.055 s (1080p, 2 threads, medians). */
    if (!ws) return eaw_alloc_planes(bytes, NULL);
    if (ws->block[slot] && ws->size[slot] >= bytes) return ws->block[slot];
    free(ws->block[slot]);
    ws->block[slot] = eaw_alloc_planes(bytes, &ws->size[slot]);
    if (!ws->block[slot]) ws->size[slot] = 0;
    return ws->block[slot];
}

void eaw_ws_put(eaw_workspace *ws, void *block)
{
    if (!ws) free(block);
}
