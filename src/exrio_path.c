/* exrio_path.c: file names for atomic EXR writes: temporaries, leftovers, same-file checks. */
#include "exrio_internal.h"
#include "imageio.h"
#include "tmpfiles.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static unsigned long tmp_counter;

char *eaw_exr_temp_path(const char *path)
{
    /* Next to the target: rename() is atomic only within one file system. The name says which
     * process writes it (imageio.h), so that no other process takes it for its own or for a
     * dead one's. */
    size_t tlen = strlen(path) + 16 + EAW_TMP_ID_LEN + 24;
    char *tmp = malloc(tlen);
    if (!tmp) return NULL;
    unsigned long n = __atomic_fetch_add(&tmp_counter, 1, __ATOMIC_RELAXED);
    if (eaw_tmp_name(path, n, tmp, tlen) != EAW_OK) {
        free(tmp);
        return NULL;
    }
    return tmp;
}

int eaw_exr_same_file(const char *path, int src_fd, const char *src_path)
{
    struct stat a, b;
    if (stat(path, &a) != 0) return 0;
    if (src_fd >= 0 && fstat(src_fd, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino)
        return 1;
    if (src_path && stat(src_path, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino)
        return 1;
    int same = 0;
    char *ra = realpath(path, NULL), *rb = src_path ? realpath(src_path, NULL) : NULL;
    if (ra && rb && strcmp(ra, rb) == 0) same = 1;
    free(ra);
    free(rb);
    return same;
}

int eaw_exr_is_temp_name(const char *name)
{
    /* ".<key>.eawtmp-<where>-<pid>-<start>-<n>", as eaw_exr_write names its temporaries, or
     * ".<basename>.eawtmp-<pid>-<n>" as earlier versions did: one parser for both (tmpfiles.c) */
    const char *b = name ? strrchr(name, '/') : NULL;
    b = b ? b + 1 : name;
    return b && eaw_tmp_parse(b, NULL, 0, NULL);
}
