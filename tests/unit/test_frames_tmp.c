/* test_frames_tmp.c: temporaries of atomic writes: names (this form and the earlier one)
 * parsed, writers judged (this process, dead, live, a pid reused, another host or namespace),
 * leftovers removed or kept (by age when their writer cannot be checked), and the signal-path
 * removal of exactly this process's own. */
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "testfds.h"
#include "exrio.h"
#include "tmpfiles.h"

static const char OTHER[] = "0123456789abcdef"; /* another host's or namespace's where */

static void touch(const char *dir, const char *name)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (f) fclose(f);
}

/* Sets a file's times to days ago. */
static void age(const char *dir, const char *name, int days)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    struct timespec t[2] = {{time(NULL) - days * 86400, 0}, {time(NULL) - days * 86400, 0}};
    utimensat(AT_FDCWD, p, t, 0);
}

static int there(const char *dir, const char *name)
{
    char p[512];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &sb) == 0;
}

static void drop(const char *dir, const char *name)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    unlink(p);
}

static int only_f1(const char *path, void *ctx)
{
    const char *want = ctx;
    size_t l = strlen(path), w = strlen(want);
    return l >= w && strcmp(path + l - w, want) == 0;
}

/* A temporary's base name of this form. */
static void tname(char *buf, size_t len, const char *target, const char *where, long pid,
                  unsigned long long start, int n)
{
    snprintf(buf, len, ".%s.eawtmp-%s-%ld-%llu-%d", target, where, pid, start, n);
}

static enum eaw_tmp_writer state(const char *where, long pid, unsigned long long start)
{
    eaw_tmp_id w;
    snprintf(w.where, sizeof w.where, "%s", where);
    w.pid = pid;
    w.start = start;
    return eaw_tmp_writer_state(&w);
}

int main(void)
{
    char t[256];
    eaw_tmp_id w;
    /* The earlier form: a pid, no where, no start. */
    CHECK(eaw_tmp_parse(".f_0001.exr.eawtmp-1234-0", t, sizeof t, &w) && w.pid == 1234 &&
          !w.where[0] && w.start == 0 && strcmp(t, "f_0001.exr") == 0);
    CHECK(eaw_tmp_parse("..hidden.exr.eawtmp-7-12", t, sizeof t, &w) && w.pid == 7 &&
          strcmp(t, ".hidden.exr") == 0);
    /* A target whose own name holds the mark: the last one counts. */
    CHECK(eaw_tmp_parse(".a.eawtmp-1-2.eawtmp-3-4", t, sizeof t, &w) && w.pid == 3 &&
          strcmp(t, "a.eawtmp-1-2") == 0);
    CHECK(!eaw_tmp_parse("f_0001.exr.eawtmp-1234-0", t, sizeof t, &w)); /* no leading dot */
    /* This form: where, pid, start time, counter. */
    CHECK(eaw_tmp_parse(".f_0001.exr.eawtmp-0123456789abcdef-1234-5678-0", t, sizeof t, &w) &&
          strcmp(w.where, OTHER) == 0 && w.pid == 1234 && w.start == 5678 &&
          strcmp(t, "f_0001.exr") == 0);
    CHECK(eaw_tmp_parse(".a.eawtmp-1-2.eawtmp-0123456789abcdef-1-0-1000000", t, sizeof t, &w) &&
          w.pid == 1 && strcmp(t, "a.eawtmp-1-2") == 0);
    CHECK(eaw_tmp_parse(".f.exr.eawtmp-0123456789abcdef-1-2-3", NULL, 0, NULL));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-0123456789ABCDEF-1-2-3", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-0123456789abcde-1-2-3", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-0123456789abcdef-1-2", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-0123456789abcdef-1-2-3x", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-0123456789abcdef--2-3", t, sizeof t, &w));
    /* The same verdicts as the writer's own recogniser (exrio.c), which owns the naming. */
    CHECK(eaw_exr_is_temp_name(".f_0001.exr.eawtmp-1234-0"));
    CHECK(eaw_exr_is_temp_name("dir/.f_0001.exr.eawtmp-1234-0"));
    CHECK(eaw_exr_is_temp_name("dir/.f_0001.exr.eawtmp-0123456789abcdef-1234-5678-0"));
    CHECK(!eaw_exr_is_temp_name("f_0001.exr.eawtmp-1234-0"));
    CHECK(!eaw_exr_is_temp_name(".f.exr.eawtmp-0123456789abcdef-1-2"));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-12x-0", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-12-", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-12-3a", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp--0", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse("..eawtmp-1-0", t, sizeof t, &w)); /* no target */
    CHECK(!eaw_tmp_parse(".f.exr", t, sizeof t, &w));
    CHECK(!eaw_tmp_parse(".f.exr.eawtmp-1-0", t, 3, &w)); /* target does not fit */

    /* This process's names carry its identity, and parse back to it. */
    eaw_tmp_id me;
    int flags = eaw_tmp_self(&me);
    CHECK(me.pid == (long)getpid() && strlen(me.where) == 16);
    CHECK(flags & EAW_TMP_WHERE_KNOWN); /* Linux with /proc */
    unsigned long long start = 0;
    CHECK(eaw_tmp_proc_stat(0, NULL, &start) && start == me.start && start > 0);
    char tmp[512];
    CHECK(eaw_image_tmp_path("d/f.exr", tmp, sizeof tmp) == EAW_OK);
    CHECK(strncmp(tmp, "d/.f.exr.eawtmp-", 16) == 0);
    CHECK(eaw_tmp_parse(tmp + 2, t, sizeof t, &w) && strcmp(t, "f.exr") == 0 &&
          strcmp(w.where, me.where) == 0 && w.pid == me.pid && w.start == me.start);
    CHECK(strlen(strrchr(tmp, '-') + 1) >= 7); /* the counter from 1000000 */

    /* Judged from here: this process lives; a child that has exited and been reaped is gone;
     * the parent lives with its own start time, and is another (later) process with any other;
     * a pid beyond Linux's pid_max is gone. */
    pid_t c = fork();
    if (c == 0) _exit(0);
    waitpid(c, NULL, 0);
    unsigned long long pstart = 0;
    CHECK(eaw_tmp_proc_stat((long)getppid(), NULL, &pstart));
    CHECK(state(me.where, me.pid, me.start) == EAW_TMP_WRITER_LIVE);
    CHECK(state(me.where, me.pid, me.start + 1) == EAW_TMP_WRITER_GONE); /* pid reused by us */
    CHECK(state(me.where, (long)c, me.start) == EAW_TMP_WRITER_GONE);
    CHECK(state(me.where, 4194400, 1) == EAW_TMP_WRITER_GONE);
    if (flags & EAW_TMP_PROC_OURS) {
        CHECK(state(me.where, (long)getppid(), pstart) == EAW_TMP_WRITER_LIVE);
        CHECK(state(me.where, (long)getppid(), pstart + 1) == EAW_TMP_WRITER_GONE);
    } else {
        CHECK(state(me.where, (long)getppid(), pstart + 1) == EAW_TMP_WRITER_UNKNOWN);
    }
    /* Another host's or PID namespace's writers, and the earlier form's (no host in the name),
     * cannot be checked here, whatever their pid does here: not even this process's pid. */
    CHECK(state(OTHER, (long)c, 1) == EAW_TMP_WRITER_UNKNOWN);
    CHECK(state(OTHER, me.pid, me.start) == EAW_TMP_WRITER_UNKNOWN);
    CHECK(state("", (long)c, 0) == EAW_TMP_WRITER_UNKNOWN);
    CHECK(state("", me.pid, 0) == EAW_TMP_WRITER_UNKNOWN);
    CHECK(state("", 4194400, 0) == EAW_TMP_WRITER_UNKNOWN);
    eaw_tmp_id wd = {"", (long)c, 0};
    snprintf(wd.where, sizeof wd.where, "%s", me.where);
    CHECK(eaw_tmp_writer_gone(&wd));
    wd.where[0] = 0;
    CHECK(!eaw_tmp_writer_gone(&wd));

    char dir[] = "/tmp/eawtmpXXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char dead[128], live[128], dead2[128], foreign[128], foreign_old[128], oldform[128],
        oldform_old[128], reused[128];
    tname(dead, sizeof dead, "f1.exr", me.where, (long)c, 5, 0);
    tname(live, sizeof live, "f1.exr", me.where, (long)getppid(), pstart, 1);
    tname(dead2, sizeof dead2, "f2.exr", me.where, (long)c, 5, 0);
    tname(foreign, sizeof foreign, "f1.exr", OTHER, (long)c, 5, 2);
    tname(foreign_old, sizeof foreign_old, "f1.exr", OTHER, (long)c, 5, 3);
    tname(reused, sizeof reused, "f1.exr", me.where, me.pid, me.start + 7, 4);
    snprintf(oldform, sizeof oldform, ".f1.exr.eawtmp-%ld-5", (long)c);
    snprintf(oldform_old, sizeof oldform_old, ".f1.exr.eawtmp-%ld-6", (long)c);
    const char *all[] = {dead, live, dead2, foreign, foreign_old, reused, oldform, oldform_old};
    for (size_t i = 0; i < sizeof all / sizeof *all; i++)
        touch(dir, all[i]);
    touch(dir, "f1.exr");
    age(dir, foreign_old, 2);
    age(dir, oldform_old, 2);
    if (flags & EAW_TMP_PROC_OURS) age(dir, live, 30); /* a live writer's is kept however old */
    /* f1's: the dead writer's, the pid reused by this process, and the two that cannot be
     * checked and are two days old; not the live one, nor the fresh ones that cannot be
     * checked. */
    CHECK(eaw_tmp_clean_stale(dir, only_f1, "/f1.exr", NULL) == 4);
    CHECK(!there(dir, dead) && !there(dir, reused) && !there(dir, foreign_old) &&
          !there(dir, oldform_old));
    CHECK(there(dir, live) && there(dir, dead2) && there(dir, foreign) && there(dir, oldform) &&
          there(dir, "f1.exr"));
    age(dir, foreign, 1); /* 24 hours and a little: the limit is EAW_TMP_UNKNOWN_AGE */
    CHECK(eaw_tmp_clean_stale(dir, NULL, NULL, NULL) == 2);
    CHECK(!there(dir, dead2) && !there(dir, foreign) && there(dir, live) && there(dir, oldform));
    CHECK(eaw_tmp_clean_stale("/nonexistent/eaw", NULL, NULL, NULL) == -1);

    /* The signal path removes exactly this process's temporaries in watched directories: not
     * the earlier form's with this pid (a container's other pid 1), nor another namespace's
     * with this pid and start, nor a name that only holds the mark. */
    char own[512], own_other[128], own_old[128], own_inside[600];
    CHECK(eaw_image_tmp_path("x/f3.exr", own, sizeof own) == EAW_OK);
    memmove(own, own + 2, strlen(own + 2) + 1);
    tname(own_other, sizeof own_other, "f3.exr", OTHER, me.pid, me.start, 0);
    snprintf(own_old, sizeof own_old, ".f3.exr.eawtmp-%ld-5", me.pid);
    snprintf(own_inside, sizeof own_inside, "%s.bak", own);
    touch(dir, own);
    touch(dir, own_other);
    touch(dir, own_old);
    touch(dir, own_inside);
    const int fds0 = count_fds();
    eaw_tmp_watch_dir(dir);
    /* The same directory again, also spelled otherwise: watched once; no descriptor held. */
    char again[600];
    snprintf(again, sizeof again, "%s/.", dir);
    for (int i = 0; i < 10; i++)
        eaw_tmp_watch_dir(i % 2 ? again : dir);
    CHECK(count_fds() == fds0);
    eaw_tmp_remove_own();
    CHECK(!there(dir, own));
    CHECK(there(dir, own_other) && there(dir, own_old) && there(dir, own_inside) &&
          there(dir, live) && there(dir, "f1.exr"));
    eaw_tmp_unwatch_all();
    CHECK(count_fds() == fds0);
    /* Unwatched: nothing is removed any more. */
    touch(dir, own);
    eaw_tmp_remove_own();
    CHECK(there(dir, own));

    const char *rest[] = {own, own_other, own_old, own_inside, live, oldform, "f1.exr"};
    for (size_t i = 0; i < sizeof rest / sizeof *rest; i++)
        drop(dir, rest[i]);
    CHECK(rmdir(dir) == 0);
    CHECK_DONE();
}
