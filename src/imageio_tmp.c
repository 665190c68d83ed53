/* imageio_tmp.c: atomic writes' temporaries: their names (target keys, writer identity) and the
 * directory sync after their rename. */
/* Its own file because the OpenImageIO module (eaw-oiio.so) links it too, and nothing else of
 * imageio.c. The module's copy has its own counter: the names of the program's PFM writes and of
 * the module's writes can repeat only for one target written twice at once, which the callers
 * never do (one output per path per run). Its copy works out the same identity as the
 * program's, from the same facts of the same process: a signal removes both copies' files. */
#include "imageio.h"

#include <fcntl.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

static uint64_t fnv1a(const char *s, size_t n)
{
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (unsigned char)s[i]) * 1099511628211ull;
    return h;
}

/* base's key when keys are at most max bytes. */
static void key_of(const char *base, char *key, int max)
{
    size_t n = strlen(base);
    if (n <= (size_t)max) {
        memcpy(key, base, n + 1);
        return;
    }
    /* FNV-1a of the whole name: two long names with the same first max - 17 bytes get apart. */
    snprintf(key, (size_t)max + 1, "%.*s~%016llx", max - 17, base,
             (unsigned long long)fnv1a(base, n));
}

void eaw_tmp_key(const char *base, char key[EAW_TMP_KEY_MAX + 1])
{
    key_of(base, key, EAW_TMP_KEY_MAX);
}

void eaw_tmp_key_old(const char *base, char key[EAW_TMP_KEY_MAX_OLD + 1])
{
    key_of(base, key, EAW_TMP_KEY_MAX_OLD);
}

int eaw_tmp_key_is_cut(const char *key)
{
    size_t n = strlen(key);
    return (n == EAW_TMP_KEY_MAX && key[EAW_TMP_KEY_MAX - 17] == '~') ||
           (n == EAW_TMP_KEY_MAX_OLD && key[EAW_TMP_KEY_MAX_OLD - 17] == '~');
}

/* The first line of a small file, without its newline; 0 if unreadable or empty. */
static int read_line(const char *path, char *buf, size_t len)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return 0;
    ssize_t n = read(fd, buf, len - 1);
    close(fd);
    if (n <= 0) return 0;
    buf[n] = 0;
    buf[strcspn(buf, "\n")] = 0;
    return buf[0] != 0;
}

/* The pid, state and start time of /proc/PID/stat ("pid (comm) state ppid ... starttime ..."). */
static int read_stat(const char *path, long *pid, char *state, unsigned long long *start)
{
    char buf[1024];
    if (!read_line(path, buf, sizeof buf)) return 0;
    /* comm may hold spaces and parentheses: the fields go on after the last ')'. */
    char *p = strrchr(buf, ')');
    if (!p || p[1] != ' ' || !p[2]) return 0;
    if (pid && sscanf(buf, "%ld", pid) != 1) return 0;
    if (state) *state = p[2];
    p += 2;
    /* starttime is field 22; state, after the ')', is field 3. */
    for (int field = 3; field < 22; field++) {
        p = strchr(p, ' ');
        if (!p) return 0;
        p++;
    }
    return !start || sscanf(p, "%llu", start) == 1;
}

int eaw_tmp_proc_stat(long pid, char *state, unsigned long long *start)
{
    char path[64];
    if (pid)
        snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    else
        snprintf(path, sizeof path, "/proc/self/stat");
    return read_stat(path, NULL, state, start);
}

/* dev:ino of a namespace's file under /proc/self/ns, "-" if there is none. */
static int ns_id(const char *name, char *buf, size_t len)
{
    char path[64];
    struct stat st;
    snprintf(path, sizeof path, "/proc/self/ns/%s", name);
    if (stat(path, &st) != 0) {
        snprintf(buf, len, "-");
        return 0;
    }
    snprintf(buf, len, "%llu:%llu", (unsigned long long)st.st_dev, (unsigned long long)st.st_ino);
    return 1;
}

static pthread_mutex_t self_mu = PTHREAD_MUTEX_INITIALIZER;
static eaw_tmp_id self_id;
static int self_flags;

/* Reads the facts of this process. The hashed text, "HOST\nBOOT\nPIDNS\nTIMENS\n" ("-" for a
 * fact missing), is what tests/lib.sh's tmpname makes too. */
static void find_self(eaw_tmp_id *id, int *flags)
{
    struct utsname u;
    char boot[128], pidns[64], timens[64], text[512];
    if (uname(&u) != 0) snprintf(u.nodename, sizeof u.nodename, "-");
    int known = read_line("/proc/sys/kernel/random/boot_id", boot, sizeof boot);
    if (!known) snprintf(boot, sizeof boot, "-");
    known &= ns_id("pid", pidns, sizeof pidns);
    ns_id("time", timens, sizeof timens); /* kernels before 5.6 have none: one for all */
    int n = snprintf(text, sizeof text, "%s\n%s\n%s\n%s\n", u.nodename, boot, pidns, timens);
    snprintf(id->where, sizeof id->where, "%016llx",
             (unsigned long long)fnv1a(text, n > 0 && (size_t)n < sizeof text ? (size_t)n : 0));
    id->pid = (long)getpid();
    long seen = 0;
    id->start = 0;
    read_stat("/proc/self/stat", &seen, NULL, &id->start);
    /* A /proc mounted for another PID namespace (unshare -p without a /proc of its own) shows
     * this process under another pid, and other pids' files are other processes'. */
    *flags = (known ? EAW_TMP_WHERE_KNOWN : 0) | (seen == id->pid ? EAW_TMP_PROC_OURS : 0);
}

int eaw_tmp_self(eaw_tmp_id *id)
{
    pthread_mutex_lock(&self_mu);
    /* Once per process: a forked child is another writer. */
    if (self_id.pid != (long)getpid()) find_self(&self_id, &self_flags);
    *id = self_id;
    int f = self_flags;
    pthread_mutex_unlock(&self_mu);
    return f;
}

eaw_result eaw_tmp_name(const char *path, unsigned long n, char *tmp, size_t len)
{
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
    char key[EAW_TMP_KEY_MAX + 1];
    eaw_tmp_key(slash ? slash + 1 : path, key);
    eaw_tmp_id me;
    eaw_tmp_self(&me);
    int k = snprintf(tmp, len, "%.*s.%s.eawtmp-%s-%ld-%llu-%lu", (int)dirlen, path, key, me.where,
                     me.pid, me.start, n);
    return k > 0 && (size_t)k < len ? EAW_OK : EAW_ERR_ARG;
}

eaw_result eaw_image_tmp_path(const char *path, char *tmp, size_t len)
{
    static unsigned long counter;
    unsigned long n = __atomic_fetch_add(&counter, 1, __ATOMIC_RELAXED);
    /* 1000000 + n keeps the names apart from exrio.c's own counter for the same target. */
    return eaw_tmp_name(path, 1000000ul + n, tmp, len);
}

int eaw_dir_of(const char *path, char *dir, size_t len)
{
    const char *slash = strrchr(path, '/');
    int k = !slash          ? snprintf(dir, len, ".")
            : slash == path ? snprintf(dir, len, "/")
                            : snprintf(dir, len, "%.*s", (int)(slash - path), path);
    return k > 0 && (size_t)k < len;
}

void eaw_sync_dir_of(const char *path)
{
    char dir[4096];
    if (!eaw_dir_of(path, dir, sizeof dir)) return;
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    (void)fsync(fd);
    close(fd);
}
