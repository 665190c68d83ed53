/* tmpfiles.h: recognising and removing the temporaries of exrio.c's atomic writes. */
#ifndef EAW_TMPFILES_H
#define EAW_TMPFILES_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* eaw_exr_write writes TARGET through "DIR/.KEY.eawtmp-PID-N" and renames it into place, KEY
 * the target's base name or, for one longer than EAW_TMP_KEY_MAX bytes, a shorter key of it
 * (eaw_tmp_key, imageio.h). Parses such a base name: 1 with KEY in target and the writer's pid. */
int eaw_tmp_parse(const char *name, char *target, size_t tlen, long *pid);

/* 1 when target ("DIR/KEY" as eaw_tmp_clean_stale passes it to mine) is the target of path's
 * temporaries: the same directory as spelled, and KEY path's key. */
int eaw_tmp_same_target(const char *target, const char *path);

/* 1 if no process pid runs here any more (or pid is this process, which has not written yet
 * when it cleans: a pid reused after a reboot or in a container). */
int eaw_tmp_writer_gone(long pid);

/* Removes the leftovers in dir of writers that are gone, for targets that mine() accepts (full
 * path "dir/target"; mine NULL = all). Each removal is logged on log (may be NULL). Returns the
 * number removed, -1 if dir cannot be read. */
int eaw_tmp_clean_stale(const char *dir, int (*mine)(const char *path, void *ctx), void *ctx,
                        FILE *log);

/* For a signal handler: opens dir now, so that eaw_tmp_remove_own() can later remove this
 * process's temporaries there with async-signal-safe calls only. At most 64 directories. */
void eaw_tmp_watch_dir(const char *dir);
void eaw_tmp_unwatch_all(void);
/* Async-signal-safe. */
void eaw_tmp_remove_own(void);

/* For one write to path: removes the leftovers of killed runs for path, and until the process
 * ends makes SIGINT and SIGTERM remove this process's temporaries before they end it. */
void eaw_tmp_guard(const char *path, FILE *log);

#ifdef __cplusplus
}
#endif

#endif
