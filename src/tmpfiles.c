/* tmpfiles.c: recognising and removing the temporaries of exrio.c's atomic writes. */
#include "tmpfiles.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

static const char MARK[] = ".eawtmp-";

/* Decimal digits at *c, at most max: 1 with the value in v and *c past them. */
static int digits(const char **c, unsigned long long max, unsigned long long *v)
{
    const char *p = *c;
    unsigned long long x = 0;
    if (*p < '0' || *p > '9') return 0;
    while (*p >= '0' && *p <= '9') {
        unsigned d = (unsigned)(*p++ - '0');
        if (x > (max - d) / 10) return 0;
        x = x * 10 + d;
    }
    *v = x;
    *c = p;
    return 1;
}

/* "WHERE-PID-START-N" (WHERE 16 lowercase hex digits) or the earlier form's "PID-N", to the end
 * of the name. */
static int parse_writer(const char *c, eaw_tmp_id *w)
{
    unsigned long long pid, start, n;
    const char *q = c + 16;
    int hex = 1;
    for (int i = 0; i < 16 && hex; i++)
        hex = (c[i] >= '0' && c[i] <= '9') || (c[i] >= 'a' && c[i] <= 'f');
    if (hex && *q++ == '-' && digits(&q, 1ull << 40, &pid) && *q++ == '-' &&
        digits(&q, ULLONG_MAX, &start) && *q++ == '-' && digits(&q, ULLONG_MAX, &n) && !*q) {
        memcpy(w->where, c, 16);
        w->where[16] = 0;
        w->pid = (long)pid;
        w->start = start;
        return 1;
    }
    q = c;
    if (digits(&q, 1ull << 40, &pid) && *q++ == '-' && digits(&q, ULLONG_MAX, &n) && !*q) {
        w->where[0] = 0;
        w->pid = (long)pid;
        w->start = 0;
        return 1;
    }
    return 0;
}

int eaw_tmp_parse(const char *name, char *target, size_t tlen, eaw_tmp_id *w)
{
    if (name[0] != '.') return 0;
    /* The last mark: a target may itself contain ".eawtmp-". */
    const char *m = NULL;
    for (const char *q = strstr(name + 1, MARK); q; q = strstr(q + 1, MARK))
        m = q;
    if (!m || m == name + 1) return 0;
    eaw_tmp_id id;
    if (!parse_writer(m + sizeof MARK - 1, &id)) return 0;
    size_t n = (size_t)(m - (name + 1));
    if (target) {
        if (n + 1 > tlen) return 0;
        memcpy(target, name + 1, n);
        target[n] = 0;
    }
    if (w) *w = id;
    return 1;
}

enum eaw_tmp_writer eaw_tmp_writer_state(const eaw_tmp_id *w)
{
    eaw_tmp_id me;
    int f = eaw_tmp_self(&me);
    /* Only on this host, in this boot and PID namespace, is the writer's pid its pid here:
     * elsewhere (a render node sharing the directory over NFS, a container where every process
     * is pid 1) it is some other process or none, which tells nothing. */
    if (!w->where[0] || !(f & EAW_TMP_WHERE_KNOWN) || strcmp(w->where, me.where) != 0)
        return EAW_TMP_WRITER_UNKNOWN;
    if (w->pid == me.pid) return w->start == me.start ? EAW_TMP_WRITER_LIVE : EAW_TMP_WRITER_GONE;
    if (w->pid <= 0 || w->pid > INT_MAX || (kill((pid_t)w->pid, 0) != 0 && errno == ESRCH))
        return EAW_TMP_WRITER_GONE;
    /* Its pid runs: the writer, or a later process that was given its pid (or a zombie). */
    char state;
    unsigned long long start;
    if (!(f & EAW_TMP_PROC_OURS) || !w->start || !eaw_tmp_proc_stat(w->pid, &state, &start))
        return EAW_TMP_WRITER_UNKNOWN;
    return start != w->start || state == 'Z' || state == 'X' ? EAW_TMP_WRITER_GONE
                                                             : EAW_TMP_WRITER_LIVE;
}

int eaw_tmp_writer_gone(const eaw_tmp_id *w)
{
    return eaw_tmp_writer_state(w) == EAW_TMP_WRITER_GONE;
}

int eaw_tmp_clean_stale(const char *dir, int (*mine)(const char *path, void *ctx), void *ctx,
                        FILE *log)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int removed = 0;
    size_t dl = strlen(dir);
    int slash = dl && dir[dl - 1] == '/';
    time_t now = time(NULL);
    struct dirent *e;
    while ((e = readdir(d))) {
        char target[1024], path[4096], tmp[4096];
        eaw_tmp_id w;
        if (!eaw_tmp_parse(e->d_name, target, sizeof target, &w)) continue;
        /* The path as the caller spells its outputs: "." stands for names without a directory. */
        if (strcmp(dir, ".") == 0)
            snprintf(path, sizeof path, "%s", target);
        else
            snprintf(path, sizeof path, "%s%s%s", dir, slash ? "" : "/", target);
        if (mine && !mine(path, ctx)) continue;
        enum eaw_tmp_writer s = eaw_tmp_writer_state(&w);
        if (s == EAW_TMP_WRITER_LIVE) continue;
        struct stat st;
        if (s == EAW_TMP_WRITER_UNKNOWN &&
            (fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 ||
             now - st.st_mtime < EAW_TMP_UNKNOWN_AGE))
            continue;
        snprintf(tmp, sizeof tmp, "%s%s%s", dir, slash ? "" : "/", e->d_name);
        if (unlink(tmp) == 0) {
            removed++;
            if (log && s == EAW_TMP_WRITER_GONE)
                fprintf(log, "eawdenoise: %s: removed the temporary of a run that was killed\n",
                        tmp);
            else if (log)
                fprintf(log,
                        "eawdenoise: %s: removed a temporary unmodified for over %d hours (its "
                        "writer, on another host, in another PID namespace or of an earlier "
                        "version, cannot be checked from here)\n",
                        tmp, EAW_TMP_UNKNOWN_AGE / 3600);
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
static char own_mark[sizeof MARK + EAW_TMP_ID_LEN + 32]; /* ".eawtmp-WHERE-PID-START-" */
static size_t own_len;

void eaw_tmp_watch_dir(const char *dir)
{
    if (!own_len) {
        eaw_tmp_id me;
        eaw_tmp_self(&me);
        snprintf(own_mark, sizeof own_mark, "%s%s-%ld-%llu-", MARK, me.where, me.pid, me.start);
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

/* ".KEY" then this process's mark and the counter's digits to the end. */
static int is_own(const char *name)
{
    if (name[0] != '.' || !name[1]) return 0;
    for (const char *c = name + 2; *c; c++) {
        size_t i = 0;
        while (i < own_len && c[i] == own_mark[i])
            i++;
        if (i < own_len) continue;
        const char *d = c + own_len;
        if (*d < '0' || *d > '9') continue;
        while (*d >= '0' && *d <= '9')
            d++;
        if (!*d) return 1;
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
                if (is_own(e->name)) unlinkat(fd, e->name, 0);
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
    char key[EAW_TMP_KEY_MAX_OLD + 1];
    eaw_tmp_key(path + pd, key);
    if (strcmp(target + td, key) == 0) return 1;
    /* An earlier version's leftover of a long name: its key was cut elsewhere. */
    eaw_tmp_key_old(path + pd, key);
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
