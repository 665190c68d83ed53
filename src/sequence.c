/* sequence.c: denoising a frame sequence: frame list, shards, resume, pipelining, reports. */
#include "sequence.h"

#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "frames.h"
#include "imageio.h"
#include "json.h"
#include "preview_out.h"
#include "tmpfiles.h"

#define PROG "eawdenoise"
#define PATHLEN 4096

enum job_state { J_NEW, J_READY, J_FILTERED, J_DONE, J_SKIPPED, J_MISSING, J_FAILED, J_ABANDONED };

/* One frame on its way through the three stages. */
typedef struct job {
    int frame;
    enum job_state state;
    char in[PATHLEN], out[PATHLEN], aov[EAW_AOV_COUNT][PATHLEN];
    char preview[PATHLEN]; /* --preview of this frame */
    const char *missing;   /* the input that does not exist */
    eaw_denoise_opts o;    /* the sequence's options with this frame's paths */
    eaw_denoise_stats st;
    eaw_denoise_job *dj;
    char err[2048];
    const char *errfile;
    struct job *next;
} job;

/* A FIFO between two stages; its length is bounded by the frames-in-flight count. */
typedef struct queue {
    job *head, *tail;
    int closed;
    pthread_mutex_t mu;
    pthread_cond_t cv;
} queue;

static void q_init(queue *q)
{
    memset(q, 0, sizeof *q);
    pthread_mutex_init(&q->mu, NULL);
    pthread_cond_init(&q->cv, NULL);
}

static void q_destroy(queue *q)
{
    pthread_mutex_destroy(&q->mu);
    pthread_cond_destroy(&q->cv);
}

static void q_push(queue *q, job *j)
{
    pthread_mutex_lock(&q->mu);
    j->next = NULL;
    if (q->tail)
        q->tail->next = j;
    else
        q->head = j;
    q->tail = j;
    pthread_cond_signal(&q->cv);
    pthread_mutex_unlock(&q->mu);
}

static void q_close(queue *q)
{
    pthread_mutex_lock(&q->mu);
    q->closed = 1;
    pthread_cond_broadcast(&q->cv);
    pthread_mutex_unlock(&q->mu);
}

/* NULL when the queue is closed and empty. */
static job *q_pop(queue *q)
{
    pthread_mutex_lock(&q->mu);
    while (!q->head && !q->closed)
        pthread_cond_wait(&q->cv, &q->mu);
    job *j = q->head;
    if (j) {
        q->head = j->next;
        if (!q->head) q->tail = NULL;
    }
    pthread_mutex_unlock(&q->mu);
    return j;
}

/* Signals: the first SIGINT, SIGTERM or SIGHUP (the ssh or tmux session gone) stops the run
 * after the write in flight; a second one removes this process's temporaries and exits at once.
 * SIGQUIT removes them and quits at once with its default action (a core dump), and so do
 * SIGPIPE, SIGXFSZ and SIGXCPU (a reader gone, a file-size or CPU-time limit: tmpfiles.c). */
static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU};
#define NSTOP ((int)(sizeof stop_signals / sizeof *stop_signals))
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig)
{
    if (sig == SIGQUIT || sig == SIGPIPE || sig == SIGXFSZ || sig == SIGXCPU) {
        eaw_tmp_remove_own();
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    if (stop_signal) {
        eaw_tmp_remove_own();
        _exit(128 + sig);
    }
    stop_signal = sig;
}

static const char *signal_name(int sig)
{
    return sig == SIGINT ? "SIGINT" : sig == SIGHUP ? "SIGHUP" : "SIGTERM";
}

typedef struct run {
    const eaw_seq_opts *o;
    eaw_pattern in, out, aov[EAW_AOV_COUNT];
    int aov_pat[EAW_AOV_COUNT]; /* aov_file[k] has a frame token */
    eaw_pattern preview;        /* --preview, when given */
    eaw_frames frames;
    queue q_read, q_filtered; /* reader -> filter -> writer */
    pthread_mutex_t mu;       /* frames in flight, for the reader to wait on */
    pthread_cond_t cv;
    int inflight;
    /* Reporting (writer thread only, after the threads start). */
    eaw_seq_summary sum;
    double t0;
    int progress_shown;
    int *failed_frames;
    size_t nfailed_frames;
} run;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int eaw_sequence_wanted(const char *input, const char *frames)
{
    return frames != NULL || eaw_pattern_has_token(input);
}

void eaw_seq_opts_default(eaw_seq_opts *o)
{
    memset(o, 0, sizeof *o);
    eaw_denoise_opts_default(&o->frame);
    o->shard_n = 1;
    o->depth = 3;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 || errno != ENOENT;
}

static int is_file(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* Fills j's paths and options for its frame. */
static int job_paths(run *r, job *j)
{
    const eaw_seq_opts *o = r->o;
    if (eaw_pattern_format(&r->in, j->frame, j->in, PATHLEN) >= PATHLEN ||
        eaw_pattern_format(&r->out, j->frame, j->out, PATHLEN) >= PATHLEN)
        return 0;
    j->o = o->frame;
    j->o.input = j->in;
    j->o.output = j->out;
    j->o.list_out = NULL;
    for (int k = 1; k < EAW_AOV_COUNT; k++) {
        if (!o->frame.aov_file[k]) continue;
        if (r->aov_pat[k]) {
            if (eaw_pattern_format(&r->aov[k], j->frame, j->aov[k], PATHLEN) >= PATHLEN) return 0;
        } else {
            snprintf(j->aov[k], PATHLEN, "%s", o->frame.aov_file[k]);
        }
        j->o.aov_file[k] = j->aov[k];
    }
    if (o->frame.preview) {
        if (eaw_pattern_format(&r->preview, j->frame, j->preview, PATHLEN) >= PATHLEN) return 0;
        j->o.preview = j->preview;
    }
    return 1;
}

static void inflight_add(run *r, int d)
{
    pthread_mutex_lock(&r->mu);
    r->inflight += d;
    pthread_cond_broadcast(&r->cv);
    pthread_mutex_unlock(&r->mu);
}

/* Stage 1: decide skip/missing and decode, at most depth frames ahead of the writer. */
static void *reader(void *arg)
{
    run *r = arg;
    const eaw_seq_opts *o = r->o;
    for (size_t i = 0; i < r->frames.n && !stop_signal; i++) {
        pthread_mutex_lock(&r->mu);
        while (r->inflight >= o->depth && !stop_signal)
            pthread_cond_wait(&r->cv, &r->mu);
        pthread_mutex_unlock(&r->mu);
        if (stop_signal) break;
        job *j = calloc(1, sizeof *j);
        if (!j) break;
        j->frame = r->frames.v[i];
        inflight_add(r, 1);
        if (!job_paths(r, j)) {
            j->state = J_FAILED;
            j->errfile = o->frame.output;
            snprintf(j->err, sizeof j->err, "the path of frame %d is too long", j->frame);
        } else if (o->skip_existing && is_file(j->out)) {
            j->state = J_SKIPPED;
        } else {
            if (!exists(j->in)) j->missing = j->in;
            for (int k = 1; k < EAW_AOV_COUNT && !j->missing; k++)
                if (j->o.aov_file[k] && !exists(j->aov[k])) j->missing = j->aov[k];
            if (j->missing) {
                j->state = J_MISSING;
            } else {
                eaw_result e =
                    eaw_denoise_read(&j->o, &j->st, &j->dj, j->err, sizeof j->err, &j->errfile);
                j->state = e == EAW_OK && j->dj ? J_READY : J_FAILED;
                if (e == EAW_OK && !j->dj) snprintf(j->err, sizeof j->err, "nothing to write");
            }
        }
        q_push(&r->q_read, j);
    }
    q_close(&r->q_read);
    return NULL;
}

static void fmt_duration(char *buf, size_t n, double s)
{
    if (s < 0 || s > 1e7) {
        snprintf(buf, n, "?");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, n, "%ldh%02ldm", t / 3600, t / 60 % 60);
    else if (t >= 60)
        snprintf(buf, n, "%ldm%02lds", t / 60, t % 60);
    else
        snprintf(buf, n, "%lds", t);
}

static void clear_progress(run *r)
{
    if (r->progress_shown) {
        fputs("\r\033[K", stderr);
        r->progress_shown = 0;
    }
}

static void show_progress(run *r, int frame)
{
    const eaw_seq_summary *s = &r->sum;
    int handled = s->done + s->skipped + s->missing + s->failed;
    int worked = s->done + s->failed;
    double el = now() - r->t0;
    double fps = el > 0 ? worked / el : 0;
    int left = s->total - handled;
    char eta[32] = "?";
    if (fps > 0) fmt_duration(eta, sizeof eta, left / fps);
    fprintf(stderr, "\r\033[K" PROG ": %d/%d frames (%d%%), %.2f frames/s, ETA %s, frame %d",
            handled, s->total, s->total ? 100 * handled / s->total : 100, fps, eta, frame);
    if (s->failed) fprintf(stderr, ", %d failed", s->failed);
    fflush(stderr);
    r->progress_shown = 1;
}

static void json_frame(run *r, job *j, const char *status)
{
    printf("{\"frame\": %d, \"status\": \"%s\", \"input\": ", j->frame, status);
    eaw_json_str(stdout, j->in);
    fputs(", \"output\": ", stdout);
    eaw_json_str(stdout, j->out);
    if (j->state == J_FAILED || j->state == J_MISSING) {
        fputs(", \"file\": ", stdout);
        eaw_json_str(stdout, j->state == J_MISSING ? j->missing : j->errfile ? j->errfile : j->in);
        fputs(", \"error\": ", stdout);
        eaw_json_str(stdout, j->state == J_MISSING ? "No such file or directory" : j->err);
    }
    if (j->state == J_DONE) {
        /* The single-frame report, inlined: one line per frame. */
        char *buf = NULL;
        size_t len = 0;
        FILE *m = open_memstream(&buf, &len);
        if (m) {
            eaw_denoise_json(m, &j->o, &j->st);
            fclose(m);
            while (len && (buf[len - 1] == '\n'))
                buf[--len] = 0;
            printf(", \"report\": %s", buf);
        }
        free(buf);
    }
    fputs("}\n", stdout);
    fflush(stdout);
    (void)r;
}

/* Counts and reports one finished frame (writer thread). */
static void report(run *r, job *j)
{
    const eaw_seq_opts *o = r->o;
    eaw_seq_summary *s = &r->sum;
    const char *status = "done";
    int is_error = 0;
    switch (j->state) {
    case J_DONE:
        s->done++;
        break;
    case J_SKIPPED:
        s->skipped++;
        status = "skipped";
        break;
    case J_MISSING:
        if (o->missing_skip) {
            s->missing++;
            status = "missing";
        } else {
            s->failed++;
            status = "failed";
            is_error = 1;
        }
        break;
    case J_ABANDONED:
        s->abandoned++;
        status = "abandoned";
        break;
    default:
        s->failed++;
        status = "failed";
        is_error = 1;
        break;
    }
    if (is_error) {
        int *nf = realloc(r->failed_frames, (r->nfailed_frames + 1) * sizeof *nf);
        if (nf) {
            r->failed_frames = nf;
            r->failed_frames[r->nfailed_frames++] = j->frame;
        }
    }
    if (o->json && j->state != J_ABANDONED) json_frame(r, j, status);

    /* Errors always; the rest as a log line, or in the progress line on a terminal. */
    if (is_error) {
        clear_progress(r);
        if (j->state == J_MISSING)
            fprintf(stderr,
                    PROG ": %s: No such file or directory (frame %d; --missing skip "
                         "passes over absent frames)\n",
                    j->missing, j->frame);
        else
            fprintf(stderr, PROG ": %s: %s (frame %d)\n", j->errfile ? j->errfile : j->in,
                    j->err[0] ? j->err : "failed", j->frame);
    } else if (!o->quiet && !o->progress && j->state != J_ABANDONED) {
        if (j->state == J_DONE)
            fprintf(stderr,
                    PROG ": frame %d: %s -> %s (%dx%d, read %.2f s, filter %.2f s, write "
                         "%.2f s)\n",
                    j->frame, j->in, j->out, j->st.width, j->st.height, j->st.t_read,
                    j->st.t_filter, j->st.t_write);
        else if (j->state == J_SKIPPED)
            fprintf(stderr, PROG ": frame %d: skipped, %s exists\n", j->frame, j->out);
        else
            fprintf(stderr, PROG ": frame %d: skipped, %s does not exist\n", j->frame, j->missing);
        fflush(stderr);
    }
    if (!o->quiet && j->state == J_DONE && j->st.report.albedo_rejected) {
        clear_progress(r);
        eaw_denoise_warn(stderr, &j->o, &j->st);
    }
    if (!o->quiet && o->progress) show_progress(r, j->frame);
}

/* Stage 3: write, report in frame order, free. */
static void *writer(void *arg)
{
    run *r = arg;
    job *j;
    while ((j = q_pop(&r->q_filtered))) {
        if (j->state == J_FILTERED) {
            if (stop_signal) {
                j->state = J_ABANDONED;
            } else {
                eaw_result e = eaw_denoise_write(j->dj, j->err, sizeof j->err, &j->errfile);
                j->state = e == EAW_OK ? J_DONE : J_FAILED;
            }
        }
        report(r, j);
        eaw_denoise_job_free(j->dj);
        free(j);
        inflight_add(r, -1);
    }
    return NULL;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* A temporary's target is ours if it is the output of one of this run's frames. */
static int is_our_output(const char *path, void *ctx)
{
    run *r = ctx;
    int fr;
    if (eaw_pattern_match(&r->out, path, &fr))
        return bsearch(&fr, r->frames.v, r->frames.n, sizeof fr, cmp_int) != NULL;
    /* A long output name is in its temporaries' names only as a key (imageio.h): compared
     * frame by frame, for such names only. */
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    if (!eaw_tmp_key_is_cut(b)) return 0;
    char out[PATHLEN];
    for (size_t i = 0; i < r->frames.n; i++)
        if (eaw_pattern_format(&r->out, r->frames.v[i], out, sizeof out) < PATHLEN &&
            eaw_tmp_same_target(path, out))
            return 1;
    return 0;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The directories the outputs go to: leftovers of killed runs are removed there, and they are
 * watched so that a second signal can remove this run's own temporaries. */
static void prepare_dirs(run *r)
{
    size_t n = 0;
    char **dirs = calloc(r->frames.n ? r->frames.n : 1, sizeof *dirs);
    if (!dirs) return;
    char path[PATHLEN];
    for (size_t i = 0; i < r->frames.n; i++) {
        if (eaw_pattern_format(&r->out, r->frames.v[i], path, sizeof path) >= PATHLEN) continue;
        char *slash = strrchr(path, '/');
        const char *d = slash ? (slash[1] = 0, path) : ".";
        if (n && strcmp(dirs[n - 1], d) == 0) continue;
        dirs[n] = strdup(d);
        if (dirs[n]) n++;
    }
    qsort(dirs, n, sizeof *dirs, cmp_str);
    for (size_t i = 0; i < n; i++) {
        if (i && strcmp(dirs[i], dirs[i - 1]) == 0) continue;
        eaw_tmp_clean_stale(dirs[i], is_our_output, r, r->o->quiet ? NULL : stderr);
        eaw_tmp_watch_dir(dirs[i]);
    }
    for (size_t i = 0; i < n; i++)
        free(dirs[i]);
    free(dirs);
}

/* Collisions, found before any frame runs: no frame's output or preview may replace an input
 * of any frame (colour or AOV file), nor a preview another frame's output. Files are compared by
 * normalised name (eaw_path_normalize; a file to be written need not exist) and, for files that
 * exist, by device and inode, each through a sorted array: thousands of frames stay fast. */
/* Kinds of file: the colour input, the AOV file of kind 1 .. EAW_AOV_COUNT - 1, the writes. */
enum { K_INPUT = 0, K_OUTPUT = EAW_AOV_COUNT, K_PREVIEW, K_COUNT };

typedef struct fkey {
    uint64_t a, b; /* (name hash, 0) or (st_dev, st_ino) */
    int frame, kind;
} fkey;

typedef struct keyset {
    fkey *v;
    size_t n, cap;
} keyset;

static int key_add(keyset *s, uint64_t a, uint64_t b, int frame, int kind)
{
    if (s->n == s->cap) {
        size_t nc = s->cap ? 2 * s->cap : 256;
        fkey *nv = realloc(s->v, nc * sizeof *nv);
        if (!nv) return 0;
        s->v = nv;
        s->cap = nc;
    }
    s->v[s->n++] = (fkey){a, b, frame, kind};
    return 1;
}

static int cmp_key(const void *x, const void *y)
{
    const fkey *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return (p->b > q->b) - (p->b < q->b);
}

/* The first of the keys equal to (a, b), or NULL. */
static const fkey *key_find(const keyset *s, uint64_t a, uint64_t b)
{
    size_t lo = 0, hi = s->n;
    fkey k = {a, b, 0, 0};
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (cmp_key(&s->v[mid], &k) < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < s->n && cmp_key(&s->v[lo], &k) == 0 ? &s->v[lo] : NULL;
}

static uint64_t hash_str(const char *s)
{
    uint64_t h = 14695981039346656037ull; /* FNV-1a */
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h;
}

/* The path of one frame's file of a kind; 0 if there is none or it is too long. */
static int kind_path(const run *r, int frame, int kind, char *out)
{
    const eaw_pattern *p = kind == K_INPUT     ? &r->in
                           : kind == K_OUTPUT  ? &r->out
                           : kind == K_PREVIEW ? &r->preview
                           : r->aov_pat[kind]  ? &r->aov[kind]
                                               : NULL;
    if (kind == K_PREVIEW && !r->o->frame.preview) return 0;
    if (kind > K_INPUT && kind < K_OUTPUT && !r->o->frame.aov_file[kind]) return 0;
    int n = p ? eaw_pattern_format(p, frame, out, PATHLEN)
              : snprintf(out, PATHLEN, "%s", r->o->frame.aov_file[kind]);
    return n >= 0 && n < PATHLEN;
}

static const char *kind_name(int kind)
{
    return kind < K_OUTPUT ? "input" : kind == K_OUTPUT ? "output" : "preview";
}

static eaw_result collision(const run *r, int frame, int kind, const char *path, const fkey *hit,
                            char *err, size_t errlen)
{
    char hpath[PATHLEN], whose[128];
    if (!kind_path(r, hit->frame, hit->kind, hpath)) hpath[0] = 0;
    int aov = hit->kind > K_INPUT && hit->kind < K_OUTPUT;
    const char *aname = aov ? eaw_aov_kind_name((eaw_aov_kind)hit->kind) : "";
    if (aov && !r->aov_pat[hit->kind])
        snprintf(whose, sizeof whose, "every frame's %s input", aname);
    else
        snprintf(whose, sizeof whose, "frame %d's %s%s%s", hit->frame, aname, aov ? " " : "",
                 kind_name(hit->kind));
    snprintf(err, errlen, "frame %d's %s '%s' would overwrite %s '%s'; choose another %s", frame,
             kind_name(kind), path, whose, hpath, kind == K_OUTPUT ? "-o" : "--preview");
    return EAW_ERR_ARG;
}

/* What a file written as kind must not replace: any input; for a preview, an output too. */
static int may_not_replace(int kind, int k)
{
    return k < K_OUTPUT || (kind == K_PREVIEW && k == K_OUTPUT);
}

/* Scratch of check_collisions, too big for the stack. */
typedef struct checks {
    eaw_path_cache cache[K_COUNT];  /* one per kind: their directories differ */
    char prefix[K_OUTPUT][PATHLEN]; /* the input patterns' prefixes, normalised */
    eaw_pattern pat[K_OUTPUT];      /* those patterns; prefix NULL = not checked */
} checks;

/* An existing file that is a frame of an input pattern, though of a frame outside --frames: it
 * is a file of the input sequence all the same. Returns its kind and sets *frame, or -1. */
static int input_frame(const run *r, checks *c, const char *norm, int *frame)
{
    for (int k = K_INPUT; k < K_OUTPUT; k++) {
        const eaw_pattern *p = k == K_INPUT ? &r->in : r->aov_pat[k] ? &r->aov[k] : NULL;
        /* A token in a directory name is normalised away with it: such patterns are left out. */
        if (!p || strchr(p->suffix, '/')) continue;
        if (!c->pat[k].prefix) {
            if (!eaw_path_normalize(p->prefix, c->prefix[k], PATHLEN, NULL)) continue;
            c->pat[k] = (eaw_pattern){c->prefix[k], p->suffix, p->width};
        }
        if (eaw_pattern_match(&c->pat[k], norm, frame)) return k;
    }
    return -1;
}

static eaw_result check_collisions(const run *r, char *err, size_t errlen)
{
    eaw_result e = EAW_OK;
    keyset names = {0}, inodes = {0};
    checks *c = calloc(1, sizeof *c);
    eaw_path_cache *cache = c ? c->cache : NULL;
    char path[PATHLEN], norm[PATHLEN], hpath[PATHLEN], hnorm[PATHLEN];
    struct stat sb;
    if (!c) goto nomem;
    /* The files not to replace: every frame's inputs, and its output when there are previews. */
    for (size_t i = 0; i < r->frames.n; i++)
        for (int k = K_INPUT; k < K_PREVIEW; k++) {
            int f = r->frames.v[i];
            if (k == K_OUTPUT && !r->o->frame.preview) continue;
            if (k > K_INPUT && k < K_OUTPUT && !r->aov_pat[k] && i) continue; /* one file */
            if (!kind_path(r, f, k, path)) continue;
            if (eaw_path_normalize(path, norm, sizeof norm, &cache[k]) &&
                !key_add(&names, hash_str(norm), 0, f, k))
                goto nomem;
            if (stat(path, &sb) == 0 &&
                !key_add(&inodes, (uint64_t)sb.st_dev, (uint64_t)sb.st_ino, f, k))
                goto nomem;
        }
    if (names.n) qsort(names.v, names.n, sizeof *names.v, cmp_key);
    if (inodes.n) qsort(inodes.v, inodes.n, sizeof *inodes.v, cmp_key);
    /* The files to write: every frame's output and preview, in frame order. */
    for (size_t i = 0; i < r->frames.n; i++)
        for (int kind = K_OUTPUT; kind <= K_PREVIEW; kind++) {
            int f = r->frames.v[i];
            if (!kind_path(r, f, kind, path)) continue;
            if (eaw_path_normalize(path, norm, sizeof norm, &cache[kind])) {
                uint64_t h = hash_str(norm);
                for (const fkey *q = key_find(&names, h, 0);
                     q && q < names.v + names.n && q->a == h; q++) {
                    if (!may_not_replace(kind, q->kind)) continue;
                    /* The hash says maybe; the names say yes. */
                    if (kind_path(r, q->frame, q->kind, hpath) &&
                        eaw_path_normalize(hpath, hnorm, sizeof hnorm, NULL) &&
                        strcmp(hnorm, norm) == 0) {
                        e = collision(r, f, kind, path, q, err, errlen);
                        goto out;
                    }
                }
            }
            if (stat(path, &sb) == 0) {
                uint64_t d = (uint64_t)sb.st_dev, ino = (uint64_t)sb.st_ino;
                for (const fkey *q = key_find(&inodes, d, ino);
                     q && q < inodes.v + inodes.n && q->a == d && q->b == ino; q++)
                    if (may_not_replace(kind, q->kind)) {
                        e = collision(r, f, kind, path, q, err, errlen);
                        goto out;
                    }
                fkey q = {0, 0, 0, 0};
                if (eaw_path_normalize(path, norm, sizeof norm, &cache[kind]) &&
                    (q.kind = input_frame(r, c, norm, &q.frame)) >= 0) {
                    e = collision(r, f, kind, path, &q, err, errlen);
                    goto out;
                }
            }
        }
    goto out;
nomem:
    snprintf(err, errlen, "out of memory");
    e = EAW_ERR_NOMEM;
out:
    free(names.v);
    free(inodes.v);
    free(c);
    return e;
}

/* Pattern a names the same files as pattern b once their directories are resolved. */
static int same_pattern(const eaw_pattern *a, const eaw_pattern *b)
{
    if (strcmp(a->suffix, b->suffix) != 0) return 0;
    if (strcmp(a->prefix, b->prefix) == 0) return 1;
    char na[PATHLEN], nb[PATHLEN];
    return eaw_path_normalize(a->prefix, na, sizeof na, NULL) &&
           eaw_path_normalize(b->prefix, nb, sizeof nb, NULL) && strcmp(na, nb) == 0;
}

/* -o and --preview patterns that are the input's or an AOV file's: usage errors, said at once
 * in the terms the user wrote (check_collisions would find them frame by frame). */
static eaw_result check_patterns(const run *r, char *err, size_t errlen)
{
    const eaw_denoise_opts *o = &r->o->frame;
    const eaw_pattern *w[2] = {&r->out, o->preview ? &r->preview : NULL};
    const char *wname[2] = {o->output, o->preview};
    static const char *const what[2] = {"output", "preview"}, *const opt[2] = {"-o", "--preview"};
    for (int i = 0; i < 2; i++) {
        if (!w[i]) continue;
        if (same_pattern(w[i], &r->in)) {
            snprintf(err, errlen, "%s '%s' would overwrite the input '%s'; choose another %s",
                     what[i], wname[i], o->input, opt[i]);
            return EAW_ERR_ARG;
        }
        for (int k = 1; k < EAW_AOV_COUNT; k++)
            if (r->aov_pat[k] && same_pattern(w[i], &r->aov[k])) {
                snprintf(err, errlen,
                         "%s '%s' would overwrite the %s input '%s'; choose another %s", what[i],
                         wname[i], eaw_aov_kind_name((eaw_aov_kind)k), o->aov_file[k], opt[i]);
                return EAW_ERR_ARG;
            }
    }
    if (w[1] && same_pattern(w[1], w[0])) {
        snprintf(err, errlen,
                 "preview '%s' would overwrite the output '%s'; choose another "
                 "--preview",
                 o->preview, o->output);
        return EAW_ERR_ARG;
    }
    return EAW_OK;
}

static eaw_result setup(run *r, char *err, size_t errlen)
{
    const eaw_seq_opts *o = r->o;
    eaw_result e;
    if (!eaw_pattern_has_token(o->frame.input)) {
        snprintf(err, errlen,
                 "--frames needs a frame number in the input name, such as f_####.exr; '%s' has "
                 "none",
                 o->frame.input);
        return EAW_ERR_ARG;
    }
    e = eaw_pattern_parse(o->frame.input, &r->in, err, errlen);
    if (e != EAW_OK) return e;
    if (!eaw_pattern_has_token(o->frame.output)) {
        snprintf(err, errlen,
                 "the output '%s' has no frame number, so every frame would overwrite it; use a "
                 "pattern such as out_####.exr",
                 o->frame.output);
        return EAW_ERR_ARG;
    }
    e = eaw_pattern_parse(o->frame.output, &r->out, err, errlen);
    if (e != EAW_OK) return e;
    for (int k = 1; k < EAW_AOV_COUNT; k++) {
        if (!o->frame.aov_file[k] || !eaw_pattern_has_token(o->frame.aov_file[k])) continue;
        e = eaw_pattern_parse(o->frame.aov_file[k], &r->aov[k], err, errlen);
        if (e != EAW_OK) return e;
        r->aov_pat[k] = 1;
    }
    if (o->frame.preview) {
        if (!eaw_pattern_has_token(o->frame.preview)) {
            snprintf(err, errlen,
                     "the preview '%s' has no frame number, so every frame would overwrite it; "
                     "use a pattern such as preview_####.png",
                     o->frame.preview);
            return EAW_ERR_ARG;
        }
        e = eaw_pattern_parse(o->frame.preview, &r->preview, err, errlen);
        if (e != EAW_OK) return e;
    }
    e = check_patterns(r, err, errlen);
    if (e != EAW_OK) return e;
    if (o->frame.preview) {
        /* Its name and display, once: every frame would fail the same way. */
        const eaw_denoise_opts *f = &o->frame;
        eaw_preview_opts po = {f->preview, f->ocio, f->display, f->view, f->preview_compare};
        char why[1024];
        e = eaw_preview_check(&po, why, sizeof why);
        if (e != EAW_OK) {
            snprintf(err, errlen, "%s: %s", f->preview, why);
            return e;
        }
    }
    if (o->frames) {
        e = eaw_frames_parse(o->frames, &r->frames, err, errlen);
        if (e != EAW_OK) return e;
    } else {
        char why[1024];
        e = eaw_frames_scan(&r->in, &r->frames, why, sizeof why);
        if (e != EAW_OK) {
            snprintf(err, errlen, "%s: %s", o->frame.input, why);
            return e == EAW_ERR_ARG ? EAW_ERR_IO : e; /* nothing to do is not a usage error */
        }
    }
    /* Over every frame, not only this shard's: all shards of a job refuse alike. */
    e = check_collisions(r, err, errlen);
    if (e != EAW_OK) return e;
    int k = o->shard_k, n = o->shard_n;
    if (o->shard_auto) {
        int found;
        e = eaw_shard_from_env(&k, &n, &found, err, errlen);
        if (e != EAW_OK) return e;
        if (o->verbose && !o->quiet) {
            if (found)
                fprintf(stderr, PROG ": --shard auto: Slurm array task %s is shard %d/%d\n",
                        getenv("SLURM_ARRAY_TASK_ID"), k, n);
            else
                fprintf(stderr, PROG ": --shard auto: not in a Slurm job array; all frames\n");
        }
    }
    eaw_frames_shard(&r->frames, k, n, o->shard_block);
    return EAW_OK;
}

eaw_result eaw_sequence_run(const eaw_seq_opts *o, eaw_seq_summary *sum, char *err, size_t errlen)
{
    run r;
    memset(&r, 0, sizeof r);
    memset(sum, 0, sizeof *sum);
    r.o = o;
    err[0] = 0;
    eaw_result e = setup(&r, err, errlen);
    if (e != EAW_OK) goto out;

    r.t0 = now();
    r.sum.total = (int)r.frames.n;
    prepare_dirs(&r);
    q_init(&r.q_read);
    q_init(&r.q_filtered);
    pthread_mutex_init(&r.mu, NULL);
    pthread_cond_init(&r.cv, NULL);

    struct sigaction sa, old_sa[NSTOP];
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    stop_signal = 0;
    /* A signal ignored by whoever started us (nohup, a shell's background job) stays ignored. */
    for (int i = 0; i < NSTOP; i++) {
        sigaction(stop_signals[i], NULL, &old_sa[i]);
        if (old_sa[i].sa_handler != SIG_IGN) sigaction(stop_signals[i], &sa, NULL);
    }

    pthread_t rt, wt;
    int have_r = pthread_create(&rt, NULL, reader, &r) == 0;
    int have_w = have_r && pthread_create(&wt, NULL, writer, &r) == 0;
    if (!have_r || !have_w) {
        snprintf(err, errlen, "cannot start threads");
        e = EAW_ERR_NOMEM;
        if (have_r) {
            stop_signal = SIGTERM;
            inflight_add(&r, 0);
            job *j;
            while ((j = q_pop(&r.q_read))) {
                eaw_denoise_job_free(j->dj);
                free(j);
                inflight_add(&r, -1);
            }
            pthread_join(rt, NULL);
        }
        goto restore;
    }
    /* Stage 2, here: the filter, with all the OpenMP threads asked for, and one workspace for
     * every frame (its scratch planes are allocated once; without it, the frames run as
     * well). */
    eaw_workspace *ws = NULL;
    if (eaw_workspace_new(&ws) != EAW_OK) ws = NULL;
    job *j;
    while ((j = q_pop(&r.q_read))) {
        if (j->state == J_READY) {
            if (stop_signal) {
                j->state = J_ABANDONED;
            } else {
                j->o.ws = ws;
                eaw_result fe = eaw_denoise_filter(j->dj, j->err, sizeof j->err, &j->errfile);
                j->state = fe == EAW_OK ? J_FILTERED : J_FAILED;
            }
        }
        /* A signal wakes the reader so that it stops waiting for room. */
        if (stop_signal) inflight_add(&r, 0);
        q_push(&r.q_filtered, j);
    }
    q_close(&r.q_filtered);
    eaw_workspace_free(ws);
    pthread_join(rt, NULL);
    pthread_join(wt, NULL);
    clear_progress(&r);

restore:
    for (int i = 0; i < NSTOP; i++)
        sigaction(stop_signals[i], &old_sa[i], NULL);
    /* Frames abandoned mid-way leave no temporary: the writer never started them, and a write
     * in flight ran to its rename. This is the backstop for anything else. */
    eaw_tmp_remove_own();
    eaw_tmp_unwatch_all();
    r.sum.seconds = now() - r.t0;
    r.sum.signal = stop_signal;
    r.sum.abandoned = r.sum.total - r.sum.done - r.sum.skipped - r.sum.missing - r.sum.failed;
    *sum = r.sum;

    if (e == EAW_OK && !o->quiet) {
        const eaw_seq_summary *s = &r.sum;
        fprintf(stderr, PROG ": %d frame%s: %d done, %d skipped (existing), %d missing, %d failed",
                s->total, s->total == 1 ? "" : "s", s->done, s->skipped, s->missing, s->failed);
        if (s->signal)
            fprintf(stderr, ", %d not done (stopped by %s)", s->abandoned, signal_name(s->signal));
        fprintf(stderr, "; %.2f s", s->seconds);
        if (s->done && s->seconds > 0) fprintf(stderr, ", %.2f frames/s", s->done / s->seconds);
        fputc('\n', stderr);
        if (r.nfailed_frames) {
            fprintf(stderr, PROG ": failed frames:");
            for (size_t i = 0; i < r.nfailed_frames; i++)
                fprintf(stderr, "%s%d", i ? "," : " ", r.failed_frames[i]);
            fputc('\n', stderr);
        }
    }
    if (e == EAW_OK && o->json) {
        const eaw_seq_summary *s = &r.sum;
        printf("{\"summary\": {\"frames\": %d, \"done\": %d, \"skipped\": %d, \"missing\": %d, "
               "\"failed\": %d, \"not_done\": %d, \"failed_frames\": [",
               s->total, s->done, s->skipped, s->missing, s->failed, s->abandoned);
        for (size_t i = 0; i < r.nfailed_frames; i++)
            printf("%s%d", i ? ", " : "", r.failed_frames[i]);
        if (s->signal)
            printf("], \"signal\": \"%s\", \"seconds\": ", signal_name(s->signal));
        else
            fputs("], \"signal\": null, \"seconds\": ", stdout);
        eaw_json_num(stdout, s->seconds);
        fputs(", \"frames_per_second\": ", stdout);
        eaw_json_num(stdout, s->seconds > 0 ? s->done / s->seconds : 0);
        fputs("}}\n", stdout);
        fflush(stdout);
    }
    q_destroy(&r.q_read);
    q_destroy(&r.q_filtered);
    pthread_mutex_destroy(&r.mu);
    pthread_cond_destroy(&r.cv);
out:
    free(r.failed_frames);
    eaw_frames_free(&r.frames);
    eaw_pattern_free(&r.in);
    eaw_pattern_free(&r.out);
    eaw_pattern_free(&r.preview);
    for (int k = 0; k < EAW_AOV_COUNT; k++)
        if (r.aov_pat[k]) eaw_pattern_free(&r.aov[k]);
    return e;
}
