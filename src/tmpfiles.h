/* tmpfiles.h: recognising and removing the temporaries of exrio.c's atomic writes. */
#ifndef EAW_TMPFILES_H
#define EAW_TMPFILES_H

#include <stddef.h>
#include <stdio.h>

#include "imageio.h"

#ifdef __cplusplus
extern "C" {
#endif

/* eaw_exr_write writes TARGET through "DIR/.KEY.eawtmp-WHERE-PID-START-N" and renames it into
 * place, KEY the target's base name or, for one longer than EAW_TMP_KEY_MAX bytes, a shorter
 * key of it, and WHERE-PID-START its writer (eaw_tmp_key, eaw_tmp_id, imageio.h). Parses such a
 * base name, or one of the earlier form ".KEY.eawtmp-PID-N": 1 with KEY in target and the
 * writer in w (where "" for the earlier form). target and w may be NULL. */
int eaw_tmp_parse(const char *name, char *target, size_t tlen, eaw_tmp_id *w);

/* 1 when target ("DIR/KEY" as eaw_tmp_clean_stale passes it to mine) is the target of path's
 * temporaries: the same directory as spelled, and KEY path's key (or its earlier-form key). */
int eaw_tmp_same_target(const char *target, const char *path);

/* What can be told of a temporary's writer from here. */
enum eaw_tmp_writer {
    EAW_TMP_WRITER_LIVE,   /* it runs: this process, or its pid with its start time */
    EAW_TMP_WRITER_GONE,   /* on this host and in this PID namespace, and no longer running */
    EAW_TMP_WRITER_UNKNOWN /* another host or namespace, the earlier form, or unverifiable */
};
enum eaw_tmp_writer eaw_tmp_writer_state(const eaw_tmp_id *w);
/* eaw_tmp_writer_state(w) == EAW_TMP_WRITER_GONE */
int eaw_tmp_writer_gone(const eaw_tmp_id *w);

/* A temporary whose writer cannot be checked from here is left alone until it has not been
 * modified for this long: a write, even of a stopped process on another host, is long done. */
#define EAW_TMP_UNKNOWN_AGE (24 * 3600)

/* Removes the leftovers in dir, for targets that mine() accepts (full path "dir/target"; mine
 * NULL = all), of writers that are gone, or that cannot be checked and are unmodified for
 * EAW_TMP_UNKNOWN_AGE seconds. Each removal is logged on log (may be NULL). Returns the number
 * removed, -1 if dir cannot be read. */
int eaw_tmp_clean_stale(const char *dir, int (*mine)(const char *path, void *ctx), void *ctx,
                        FILE *log);

/* For a signal handler: notes dir now, so that eaw_tmp_remove_own() can later remove this
 * process's temporaries there with async-signal-safe calls only. Any number of directories;
 * none is held open. Not from a signal handler. */
void eaw_tmp_watch_dir(const char *dir);
void eaw_tmp_unwatch_all(void);
/* Removes the temporaries named with this process's identity (eaw_tmp_self) in the watched
 * directories, and no other file. Async-signal-safe. */
void eaw_tmp_remove_own(void);

/* For one write to path: removes the leftovers of killed runs for path, and until the process
 * ends makes SIGINT, SIGTERM, SIGHUP and SIGQUIT remove this process's temporaries before they
 * take their default action (SIGQUIT's dumps core). */
void eaw_tmp_guard(const char *path, FILE *log);

#ifdef __cplusplus
}
#endif

#endif
