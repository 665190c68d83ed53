/* exrio_path.c: file names for atomic EXR writes: temporaries, leftovers, same-file checks. */
#include "exrio_internal.h"
#include "imageio.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static unsigned long tmp_counter;

char *eaw_exr_temp_path(const char *path)
{
    /* Next to the target: rename() is atomic only within one file system. */
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char key[EAW_TMP_KEY_MAX + 1];
    eaw_tmp_key(slash ? slash + 1 : path, key); /* a long name's is shorter (imageio.h) */
    size_t tlen = strlen(path) + 64;
    char *tmp = malloc(tlen);
    if (!tmp) return NULL;
    unsigned long n = __atomic_fetch_add(&tmp_counter, 1, __ATOMIC_RELAXED);
    snprintf(tmp, tlen, "%.*s.%s.eawtmp-%ld-%lu", (int)dirlen, path, key, (long)getpid(), n);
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
    /* ".<basename>.eawtmp-<pid>-<n>", as eaw_exr_write names its temporaries */
    const char *b = name ? strrchr(name, '/') : NULL;
    b = b ? b + 1 : name;
    if (!b || b[0] != '.') return 0;
    const char *t = strstr(b + 1, ".eawtmp-");
    if (!t || t == b + 1) return 0;
    t += 8;
    int digits = 0, dash = 0;
    for (; *t; t++) {
        if (*t >= '0' && *t <= '9')
            digits++;
        else if (*t == '-' && digits && !dash)
            dash = 1, digits = 0;
        else
            return 0;
    }
    return dash && digits > 0;
}
