/* tmpfiles.c: recognising and removing the temporaries of exrio.c's atomic writes. */
#include "tmpfiles.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <sched.h>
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

/* The watched directories, for eaw_tmp_remove_own in a signal handler: an array grown outside
 * the handler and published with atomic stores (the array, then each new count). A replaced
 * array is freed once no handler is in eaw_tmp_remove_own (busy counts them), so a handler
 * never reads freed memory. Paths, not open descriptors: a sequence with a directory per frame
 * would run out of descriptors (the 64 descriptors before left the 65th directory on). */
typedef struct watch_set {
    size_t cap, n;
    char *path[];
} watch_set;
static watch_set *watch;
static int busy;
static pthread_mutex_t watch_mu = PTHREAD_MUTEX_INITIALIZER;
/* (dev, ino) of the watched directories, open addressing: every guarded output and picture
 * watches its directory (eawdiff's numbered pictures share one), and a sequence thousands. */
typedef struct seen_dir {
    dev_t dev;
    ino_t ino;
    int used;
} seen_dir;
static seen_dir *seen;
static size_t seen_cap, seen_n;
static char own_mark[sizeof MARK + EAW_TMP_ID_LEN + 32]; /* ".eawtmp-WHERE-PID-START-" */
static size_t own_len;

static void wait_idle(void)
{
    while (__atomic_load_n(&busy, __ATOMIC_SEQ_CST))
        sched_yield();
}

static size_t seen_slot(const seen_dir *v, size_t cap, dev_t dev, ino_t ino)
{
    size_t i = (size_t)(((uint64_t)dev * 0x9e3779b97f4a7c15ull) ^ (uint64_t)ino) & (cap - 1);
    while (v[i].used && (v[i].dev != dev || v[i].ino != ino))
        i = (i + 1) & (cap - 1);
    return i;
}

/* 1 if (dev, ino) was not seen and is now, 0 if seen before, -1 out of memory. */
static int seen_add(dev_t dev, ino_t ino)
{
    if (2 * (seen_n + 1) > seen_cap) {
        size_t cap = seen_cap ? 2 * seen_cap : 64;
        seen_dir *v = calloc(cap, sizeof *v);
        if (!v) return -1;
        for (size_t i = 0; i < seen_cap; i++)
            if (seen[i].used) v[seen_slot(v, cap, seen[i].dev, seen[i].ino)] = seen[i];
        free(seen);
        seen = v;
        seen_cap = cap;
    }
    size_t i = seen_slot(seen, seen_cap, dev, ino);
    if (seen[i].used) return 0;
    seen[i] = (seen_dir){dev, ino, 1};
    seen_n++;
    return 1;
}

/* dir as an absolute path, so that a later chdir does not change what it names (malloc'd). */
static char *absolute(const char *dir)
{
    char cwd[4096];
    if (dir[0] == '/' || !getcwd(cwd, sizeof cwd)) return strdup(dir);
    size_t len = strlen(cwd) + strlen(dir) + 2;
    char *p = malloc(len);
    if (p) snprintf(p, len, "%s/%s", cwd, dir);
    return p;
}

void eaw_tmp_watch_dir(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) return;
    pthread_mutex_lock(&watch_mu);
    if (!own_len) {
        /* Once, before the first directory is published: the handler reads it unlocked. */
        eaw_tmp_id me;
        eaw_tmp_self(&me);
        snprintf(own_mark, sizeof own_mark, "%s%s-%ld-%llu-", MARK, me.where, me.pid, me.start);
        own_len = strlen(own_mark);
    }
    char *p = NULL;
    if (seen_add(st.st_dev, st.st_ino) != 1 || !(p = absolute(dir))) goto out;
    watch_set *s = watch;
    if (!s || s->n == s->cap) {
        size_t cap = s ? 2 * s->cap : 16;
        watch_set *ns = malloc(sizeof *ns + cap * sizeof *ns->path);
        if (!ns) goto out;
        ns->cap = cap;
        ns->n = s ? s->n : 0;
        if (s) memcpy(ns->path, s->path, s->n * sizeof *s->path);
        __atomic_store_n(&watch, ns, __ATOMIC_SEQ_CST);
        if (s) {
            wait_idle();
            free(s);
        }
        s = ns;
    }
    s->path[s->n] = p;
    p = NULL;
    __atomic_store_n(&s->n, s->n + 1, __ATOMIC_RELEASE);
out:
    free(p);
    pthread_mutex_unlock(&watch_mu);
}

void eaw_tmp_unwatch_all(void)
{
    pthread_mutex_lock(&watch_mu);
    watch_set *s = watch;
    __atomic_store_n(&watch, NULL, __ATOMIC_SEQ_CST);
    wait_idle();
    for (size_t i = 0; s && i < s->n; i++)
        free(s->path[i]);
    free(s);
    free(seen);
    seen = NULL;
    seen_cap = seen_n = 0;
    pthread_mutex_unlock(&watch_mu);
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
    int saved = errno;
    __atomic_add_fetch(&busy, 1, __ATOMIC_SEQ_CST);
    watch_set *s = __atomic_load_n(&watch, __ATOMIC_SEQ_CST);
    size_t n = s ? __atomic_load_n(&s->n, __ATOMIC_ACQUIRE) : 0;
    char buf[8192] __attribute__((aligned(8)));
    for (size_t w = 0; w < n; w++) {
        int fd = open(s->path[w], O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (fd < 0) continue;
        for (;;) {
            long got = syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (got <= 0) break;
            for (long off = 0; off < got;) {
                struct dirent64_k *e = (struct dirent64_k *)(buf + off);
                if (is_own(e->name)) unlinkat(fd, e->name, 0);
                off += e->reclen;
            }
        }
        close(fd);
    }
    __atomic_sub_fetch(&busy, 1, __ATOMIC_SEQ_CST);
    errno = saved;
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

/* The signals that end a process by default and that a user, a session or a limit sends: SIGHUP
 * when the ssh or tmux session goes, SIGQUIT (the terminal's quit key), whose core dump comes
 * after the removal, SIGPIPE (a --json or -v reader gone), SIGXFSZ (ulimit -f reached by the
 * write itself) and SIGXCPU (a CPU-time limit, as batch schedulers set). Each still ends the
 * process as it would have, by the signal. */
static const int guarded[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU};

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
    for (size_t i = 0; i < sizeof guarded / sizeof *guarded; i++) {
        /* A signal ignored by whoever started us (nohup) stays ignored. */
        if (sigaction(guarded[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
            sigaction(guarded[i], &sa, NULL);
    }
}
