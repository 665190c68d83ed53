/* test_frames_tmp_watch.c: the signal-path removal of this process's temporaries reaches every
 * watched directory, however many (a sequence with a directory per frame: the first 64 only,
 * before), and its growth holds no descriptor per directory. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "testfds.h"
#include "imageio.h"
#include "tmpfiles.h"

#define NDIR 200

int main(void)
{
    char root[] = "/tmp/eawwatchXXXXXX";
    CHECK(mkdtemp(root) != NULL);
    static char tmp[NDIR][512], dir[NDIR][128];
    const int fds0 = count_fds();
    for (int i = 0; i < NDIR; i++) {
        snprintf(dir[i], sizeof dir[i], "%s/o_%04d", root, i + 1);
        CHECK(mkdir(dir[i], 0777) == 0);
        char out[160];
        const int k = snprintf(out, sizeof out, "%s/f.exr", dir[i]);
        CHECK(k > 0 && (size_t)k < sizeof out);
        /* The name this process gives its temporary of that output: one of its own. */
        CHECK(eaw_image_tmp_path(out, tmp[i], sizeof tmp[i]) == EAW_OK);
        FILE *f = fopen(tmp[i], "w");
        CHECK(f != NULL);
        if (f) fclose(f);
        eaw_tmp_watch_dir(dir[i]);
    }
    CHECK(count_fds() <= fds0 + 1);
    eaw_tmp_remove_own();
    int left = 0;
    for (int i = 0; i < NDIR; i++)
        if (access(tmp[i], F_OK) == 0) {
            if (!left) fprintf(stderr, "first directory left: %s\n", dir[i]);
            left++;
        }
    fprintf(stderr, "%d of %d temporaries left\n", left, NDIR);
    CHECK(left == 0);
    eaw_tmp_unwatch_all();
    CHECK(count_fds() == fds0);
    for (int i = 0; i < NDIR; i++) {
        unlink(tmp[i]);
        CHECK(rmdir(dir[i]) == 0);
    }
    CHECK(rmdir(root) == 0);
    CHECK_DONE();
}
