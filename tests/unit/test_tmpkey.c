/* test_tmpkey.c: the key of a target in its temporaries' names (eaw_tmp_key, imageio.h): a base
 * name up to EAW_TMP_KEY_MAX bytes is itself, a longer one is cut and hashed so that the
 * temporary's whole name fits in 255 bytes; eaw_tmp_parse gives the key back and
 * eaw_tmp_same_target matches it to the output's path. */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "imageio.h"
#include "tmpfiles.h"

int main(void)
{
    char key[EAW_TMP_KEY_MAX + 1], key2[EAW_TMP_KEY_MAX + 1], name[600], tmp[1024];
    eaw_tmp_key("out.exr", key);
    CHECK(strcmp(key, "out.exr") == 0);
    /* Exactly the limit: unchanged. */
    memset(name, 'a', EAW_TMP_KEY_MAX);
    strcpy(name + EAW_TMP_KEY_MAX - 4, ".exr");
    eaw_tmp_key(name, key);
    CHECK(strcmp(key, name) == 0);
    /* One byte over: the first 211 bytes, "~" and 16 hex digits. */
    memset(name, 'a', 300);
    strcpy(name + 296, ".exr");
    eaw_tmp_key(name, key);
    CHECK(strlen(key) == EAW_TMP_KEY_MAX);
    CHECK(strncmp(key, name, EAW_TMP_KEY_MAX - 17) == 0);
    CHECK(key[EAW_TMP_KEY_MAX - 17] == '~');
    for (int i = EAW_TMP_KEY_MAX - 16; i < EAW_TMP_KEY_MAX; i++)
        CHECK(strchr("0123456789abcdef", key[i]) != NULL);
    /* Two long names alike in their first 211 bytes get different keys. */
    strcpy(name + 296, ".pfm");
    eaw_tmp_key(name, key2);
    CHECK(strcmp(key, key2) != 0);
    /* eaw_tmp_key_is_cut tells a cut key from a name of the same length. */
    CHECK(eaw_tmp_key_is_cut(key) && eaw_tmp_key_is_cut(key2));
    memset(name, 'a', EAW_TMP_KEY_MAX);
    name[EAW_TMP_KEY_MAX] = 0;
    CHECK(!eaw_tmp_key_is_cut(name));
    CHECK(!eaw_tmp_key_is_cut("out.exr"));

    /* A temporary of a long name fits in 255 bytes, parses back to its key, and matches the
     * output it is for (and not the other one). */
    strcpy(name, "dir/");
    memset(name + 4, 'b', 250);
    strcpy(name + 254, ".exr");
    CHECK(eaw_image_tmp_path(name, tmp, sizeof tmp) == EAW_OK);
    const char *tb = strrchr(tmp, '/') + 1;
    CHECK(strlen(tb) <= 255);
    char target[512];
    eaw_tmp_id who;
    CHECK(eaw_tmp_parse(tb, target, sizeof target, &who));
    CHECK(who.pid == (long)getpid());
    eaw_tmp_key(name + 4, key);
    CHECK(strcmp(target, key) == 0);
    char full[600];
    snprintf(full, sizeof full, "dir/%s", target);
    CHECK(eaw_tmp_same_target(full, name));
    name[254] = '_'; /* another long name: another key */
    CHECK(!eaw_tmp_same_target(full, name));
    CHECK(!eaw_tmp_same_target(target, "dir/x.exr"));
    /* Short names as before: the directory as spelled, then the base name. */
    CHECK(eaw_tmp_same_target("out/a.exr", "out/a.exr"));
    CHECK(!eaw_tmp_same_target("out/a.exr", "./out/a.exr"));
    CHECK(!eaw_tmp_same_target("a.exr", "out/a.exr"));
    CHECK(eaw_tmp_same_target("a.exr", "a.exr"));
    CHECK_DONE();
}
