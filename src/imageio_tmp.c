/* imageio_tmp.c: the temporary names of atomic writes outside exrio.c (PFM, OpenImageIO). */
/* Its own file because the OpenImageIO module (eaw-oiio.so) links it too, and nothing else of
 * imageio.c. The module's copy has its own counter: the names of the program's PFM writes and of
 * the module's writes can repeat only for one target written twice at once, which the callers
 * never do (one output per path per run). */
#include "imageio.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

void eaw_tmp_key(const char *base, char key[EAW_TMP_KEY_MAX + 1])
{
    size_t n = strlen(base);
    if (n <= EAW_TMP_KEY_MAX) {
        memcpy(key, base, n + 1);
        return;
    }
    /* FNV-1a of the whole name: two long names with the same first 211 bytes get apart. */
    uint64_t h = 14695981039346656037ull;
    for (const unsigned char *c = (const unsigned char *)base; *c; c++)
        h = (h ^ *c) * 1099511628211ull;
    snprintf(key, EAW_TMP_KEY_MAX + 1, "%.*s~%016llx", EAW_TMP_KEY_MAX - 17, base,
             (unsigned long long)h);
}

int eaw_tmp_key_is_cut(const char *key)
{
    return strlen(key) == EAW_TMP_KEY_MAX && key[EAW_TMP_KEY_MAX - 17] == '~';
}

eaw_result eaw_image_tmp_path(const char *path, char *tmp, size_t len)
{
    static unsigned long counter;
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char key[EAW_TMP_KEY_MAX + 1];
    eaw_tmp_key(slash ? slash + 1 : path, key);
    unsigned long n = __atomic_fetch_add(&counter, 1, __ATOMIC_RELAXED);
    /* 1000000 + n keeps the names apart from exrio.c's own counter for the same target. */
    int k = snprintf(tmp, len, "%.*s.%s.eawtmp-%ld-%lu", (int)dirlen, path, key, (long)getpid(),
                     1000000ul + n);
    return k > 0 && (size_t)k < len ? EAW_OK : EAW_ERR_ARG;
}
