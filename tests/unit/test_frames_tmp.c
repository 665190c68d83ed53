/* test_frames_tmp.c: temporaries of atomic writes: names parsed, dead writers' files removed,
 * live writers' and other targets' kept, and the signal-path removal of this process's own. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "exrio.h"
#include "tmpfiles.h"

static void touch(const char *dir, const char *name)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (f) fclose(f);
}

static int there(const char *dir, const char *name)
{
    char p[512];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &sb) == 0;
}

static int only_f1(const char *path, void *ctx)
{
    const char *want = ctx;
    size_t l = strlen(path), w = strlen(want);
    return l >= w && strcmp(path + l - w, want) == 0;
}

/* Open file descriptors of this process (-1 when /proc cannot tell). */
static int count_fds(void)
{
    DIR *d = opendir("/proc/self/fd");
    if (!d) return -1;
    int n = 0;
    while (readdir(d))
        n++;
    closedir(d);
    return n; /* includes ".", "..", and d's own descriptor, alike in every call */
}

int main(void)
{
    char t[256];
    long pid = 0;
    CHECK(eaw_tmp_parse(".f_0001.exr.eawtmp-1234-0", t, sizeof t, &pid) && pid == 1234 &&
          strcmp(t, "f_0001.exr") == 0);
    CHECK(eaw_tmp_parse("..hidden.exr.eawtmp-7-12", t, sizeof t, &pid) && pid == 7 &&
          strcmp(t, ".hidden.exr") == 0);
    /* A target whose own name holds the mark: the last one counts. */
    CHECK(eaw_tmp_parse(".a.eawtmp-1-2.eawtmp-3-4", t, sizeof t, &pid) && pid == 3 &&
          strcmp(t, "a.eawtmp-1-2") == 0);
    CHECK(!eaw_tmp_parse("f_0001.exr.eawtmp-1234-0", t, sizeof t, &pid)); /* no leading dot */
    /* The same verdicts as the writer's own recogniser (exrio.c), which owns the naming. */
    CHECK(eaw_exr_is_temp_name(".f_0001.exr.eawtmp-1234-0"));
    CHECK(eaw_exr_is_temp_name("dir/.f_0001.exr.eawtmp-1234-0"));
    CHECK(!eaw_exr_is_temp_name("f_0001.exr.eawtmp-1234-0"));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-12x-0", t, sizeof t, &pid));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-12-", t, sizeof t, &pid));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-12-3a", t, sizeof t, &pid));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp--0", t, sizeof t, &pid));
    CHECK(!eaw_tmp_parse("..eawtmp-1-0", t, sizeof t, &pid)); /* no target */
    CHECK(!eaw_tmp_parse(".f.exr", t, sizeof t, &pid));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-1-0", t, 3, &pid)); /* target does not fit */

    /* A child that has exited and been reaped is gone; this process's parent is not. */
    pid_t c = fork();
    if (c == 0) _exit(0);
    waitpid(c, NULL, 0);
    CHECK(eaw_tmp_writer_gone((long)c));
    CHECK(!eaw_tmp_writer_gone((long)getppid()));
    CHECK(eaw_tmp_writer_gone((long)getpid())); /* a cleaner has written nothing yet */
    CHECK(eaw_tmp_writer_gone(4194400));        /* above Linux's pid_max */

    char dir[] = "/tmp/eawtmpXXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char dead[64], live[64], dead2[64], own[64];
    snprintf(dead, sizeof dead, ".f1.exr.eawtmp-%ld-0", (long)c);
    snprintf(live, sizeof live, ".f1.exr.eawtmp-%ld-1", (long)getppid());
    snprintf(dead2, sizeof dead2, ".f2.exr.eawtmp-%ld-0", (long)c);
    touch(dir, dead);
    touch(dir, live);
    touch(dir, dead2);
    touch(dir, "f1.exr");
    CHECK(eaw_tmp_clean_stale(dir, only_f1, "/f1.exr", NULL) == 1);
    CHECK(!there(dir, dead) && there(dir, live) && there(dir, dead2) && there(dir, "f1.exr"));
    CHECK(eaw_tmp_clean_stale(dir, NULL, NULL, NULL) == 1);
    CHECK(!there(dir, dead2) && there(dir, live));
    CHECK(eaw_tmp_clean_stale("/nonexistent/eaw", NULL, NULL, NULL) == -1);

    /* The signal path removes exactly this process's temporaries in watched directories. */
    snprintf(own, sizeof own, ".f3.exr.eawtmp-%ld-5", (long)getpid());
    touch(dir, own);
    const int fds0 = count_fds();
    eaw_tmp_watch_dir(dir);
    /* The same directory again, also spelled otherwise: still one descriptor. */
    char again[600];
    snprintf(again, sizeof again, "%s/.", dir);
    for (int i = 0; i < 10; i++)
        eaw_tmp_watch_dir(i % 2 ? again : dir);
    CHECK(count_fds() == fds0 + 1);
    eaw_tmp_remove_own();
    CHECK(!there(dir, own) && there(dir, live) && there(dir, "f1.exr"));
    eaw_tmp_unwatch_all();
    CHECK(count_fds() == fds0);

    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, live);
    unlink(p);
    snprintf(p, sizeof p, "%s/f1.exr", dir);
    unlink(p);
    CHECK(rmdir(dir) == 0);
    CHECK_DONE();
}
