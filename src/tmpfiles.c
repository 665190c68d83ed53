/* tmpfiles.c: recognising and removing the temporaries of exrio.c's atomic writes. */
#include "tmpfiles.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "imageio.h"

static const char MARK[] = ".eawtmp-";

int eaw_tmp_parse(const char *name, char *target, size_t tlen, long *pid)
{
    if (name[0] != '.') return 0;
    /* The last mark: a target may itself contain ".eawtmp-". */
    const char *m = NULL;
    for (const char *q = strstr(name + 1, MARK); q; q = strstr(q + 1, MARK))
        m = q;
    if (!m || m == name + 1) return 0;
    const char *c = m + sizeof MARK - 1;
    long p = 0;
    if (*c < '0' || *c > '9') return 0;
    while (*c >= '0' && *c <= '9') {
        p = p * 10 + (*c++ - '0');
        if (p > 1L << 40) return 0;
    }
    if (*c++ != '-' || *c < '0' || *c > '9') return 0;
    while (*c >= '0' && *c <= '9')
        c++;
    if (*c) return 0;
    size_t n = (size_t)(m - (name + 1));
    if (n + 1 > tlen) return 0;
    memcpy(target, name + 1, n);
    target[n] = 0;
    *pid = p;
    return 1;
}

int eaw_tmp_writer_gone(long pid)
{
    if (pid <= 0 || pid == (long)getpid()) return 1;
    return kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

int eaw_tmp_clean_stale(const char *dir, int (*mine)(const char *path, void *ctx), void *ctx,
                        FILE *log)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int removed = 0;
    size_t dl = strlen(dir);
    int slash = dl && dir[dl - 1] == '/';
    struct dirent *e;
    while ((e = readdir(d))) {
        char target[1024], path[4096], tmp[4096];
        long pid;
        if (!eaw_tmp_parse(e->d_name, target, sizeof target, &pid)) continue;
        if (!eaw_tmp_writer_gone(pid)) continue;
        /* The path as the caller spells its outputs: "." stands for names without a directory. */
        if (strcmp(dir, ".") == 0)
            snprintf(path, sizeof path, "%s", target);
        else
            snprintf(path, sizeof path, "%s%s%s", dir, slash ? "" : "/", target);
        if (mine && !mine(path, ctx)) continue;
        snprintf(tmp, sizeof tmp, "%s%s%s", dir, slash ? "" : "/", e->d_name);
        if (unlink(tmp) == 0) {
            removed++;
            if (log)
                fprintf(log, "eawdenoise: %s: removed the temporary of a run that was killed\n",
                        tmp);
        }
    }
    closedir(d);
    return removed;
}

#define MAX_WATCH 64
static int watch_fd[MAX_WATCH];
static dev_t watch_dev[MAX_WATCH];
static ino_t watch_ino[MAX_WATCH];
static volatile sig_atomic_t nwatch;
static char own_mark[64]; /* ".eawtmp-PID-" */
static size_t own_len;

void eaw_tmp_watch_dir(const char *dir)
{
    if (!own_len) {
        snprintf(own_mark, sizeof own_mark, "%s%ld-", MARK, (long)getpid());
        own_len = strlen(own_mark);
    }
    if (nwatch >= MAX_WATCH) return;
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    /* A directory watched already (every guarded output and picture calls this; eawdiff's
     * numbered pictures share one directory) is not watched twice: one descriptor each. */
    struct stat st;
    if (fstat(fd, &st) == 0)
        for (int i = 0; i < nwatch; i++)
            if (watch_dev[i] == st.st_dev && watch_ino[i] == st.st_ino) {
                close(fd);
                return;
            }
    watch_dev[nwatch] = st.st_dev;
    watch_ino[nwatch] = st.st_ino;
    watch_fd[nwatch] = fd;
    nwatch = nwatch + 1;
}

void eaw_tmp_unwatch_all(void)
{
    int n = nwatch;
    nwatch = 0;
    for (int i = 0; i < n; i++)
        close(watch_fd[i]);
}

/* The kernel's record for getdents64 (glibc 2.36 has no getdents64 wrapper in POSIX mode). */
struct dirent64_k {
    uint64_t ino;
    int64_t off;
    unsigned short reclen;
    unsigned char type;
    char name[];
};

static int has_own_mark(const char *name)
{
    if (name[0] != '.') return 0;
    for (const char *c = name; *c; c++) {
        size_t i = 0;
        while (i < own_len && c[i] == own_mark[i])
            i++;
        if (i == own_len) return 1;
    }
    return 0;
}

void eaw_tmp_remove_own(void)
{
    char buf[8192] __attribute__((aligned(8)));
    for (int w = 0; w < nwatch; w++) {
        int fd = watch_fd[w];
        lseek(fd, 0, SEEK_SET);
        for (;;) {
            long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (n <= 0) break;
            for (long off = 0; off < n;) {
                struct dirent64_k *e = (struct dirent64_k *)(buf + off);
                if (has_own_mark(e->name)) unlinkat(fd, e->name, 0);
                off += e->reclen;
            }
        }
    }
}

/* The leftover's target (its directory as the output spells it, then the key) is the output's:
 * a long base name is in the temporary's name only as its key (imageio.h). */
static int same_path(const char *path, void *ctx)
{
    return eaw_tmp_same_target(path, (const char *)ctx);
}

int eaw_tmp_same_target(const char *target, const char *path)
{
    const char *ts = strrchr(target, '/'), *ps = strrchr(path, '/');
    size_t td = ts ? (size_t)(ts - target) + 1 : 0, pd = ps ? (size_t)(ps - path) + 1 : 0;
    if (td != pd || strncmp(target, path, td) != 0) return 0;
    char key[EAW_TMP_KEY_MAX + 1];
    eaw_tmp_key(path + pd, key);
    return strcmp(target + td, key) == 0;
}

static void guard_handler(int sig)
{
    eaw_tmp_remove_own();
    signal(sig, SIG_DFL);
    raise(sig);
}

void eaw_tmp_guard(const char *path, FILE *log)
{
    const char *slash = strrchr(path, '/');
    char dir[4096];
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path) + 1, path);
    else
        snprintf(dir, sizeof dir, ".");
    eaw_tmp_clean_stale(dir, same_path, (void *)path, log);
    eaw_tmp_watch_dir(dir);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = guard_handler;
    sigemptyset(&sa.sa_mask);
    struct sigaction old;
    for (int i = 0; i < 2; i++) {
        int sig = i ? SIGTERM : SIGINT;
        /* A signal ignored by whoever started us stays ignored. */
        if (sigaction(sig, NULL, &old) == 0 && old.sa_handler != SIG_IGN) sigaction(sig, &sa, NULL);
    }
}
