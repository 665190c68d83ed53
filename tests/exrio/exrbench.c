/* exrbench.c: times exrio on a big file (not part of make test): open+decode of the named
 * channels, encode+write of all channels and of the 4 Combined channels, for one thread count.
 * Usage: exrbench FILE.exr THREADS REPEATS [CHANNEL...]; FILE from `oiio_files.py bench`. */
#include "exrio.h"

#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    if (argc < 4) return 2;
    int threads = atoi(argv[2]), reps = atoi(argv[3]);
    const char *const *names = (const char *const *)argv + 4;
    int nn = argc - 4;
    omp_set_num_threads(threads);
    char err[256];
    double best_read = 1e30, best_write_all = 1e30, best_write4 = 1e30;
    double cpu_read = 1e30, cpu_write_all = 1e30, cpu_write4 = 1e30;
    for (int r = 0; r < reps; r++) {
        double t0 = omp_get_wtime(), c0 = cpu(), c1;
        eaw_exr *f = NULL;
        if (eaw_exr_open(argv[1], 0, &f, err, sizeof err) ||
            eaw_exr_load(f, 0, nn ? names : NULL, nn, err, sizeof err)) {
            fprintf(stderr, "read: %s\n", err);
            return 1;
        }
        double t1 = omp_get_wtime();
        c1 = cpu();
        if (t1 - t0 < best_read) best_read = t1 - t0;
        if (c1 - c0 < cpu_read) cpu_read = c1 - c0;
        /* all channels for the write test */
        if (eaw_exr_load(f, 0, NULL, 0, err, sizeof err)) return 1;
        eaw_write_options o;
        eaw_write_options_default(&o);
        o.threads = threads;
        t0 = omp_get_wtime();
        c0 = cpu();
        if (eaw_exr_write("bench_out.exr", f->parts, 1, f, &o, NULL, 0, err, sizeof err)) {
            fprintf(stderr, "write: %s\n", err);
            return 1;
        }
        t1 = omp_get_wtime();
        c1 = cpu();
        if (t1 - t0 < best_write_all) best_write_all = t1 - t0;
        if (c1 - c0 < cpu_write_all) cpu_write_all = c1 - c0;
        /* 4 colour channels, as the denoiser writes them */
        eaw_part p = f->parts[0];
        eaw_channel four[4];
        int k = 0;
        for (int c = 0; c < p.nchannels && k < 4; c++)
            if (strstr(p.channels[c].name, "Combined.")) four[k++] = p.channels[c];
        p.channels = four;
        p.nchannels = k;
        t0 = omp_get_wtime();
        c0 = cpu();
        if (eaw_exr_write("bench_out4.exr", &p, 1, f, &o, NULL, 0, err, sizeof err)) return 1;
        t1 = omp_get_wtime();
        c1 = cpu();
        if (t1 - t0 < best_write4) best_write4 = t1 - t0;
        if (c1 - c0 < cpu_write4) cpu_write4 = c1 - c0;
        eaw_exr_close(f);
    }
    printf("threads %d (wall ms / process CPU ms, best of %d): open+decode %d channels %.0f / "
           "%.0f; encode+write all channels %.0f / %.0f; encode+write 4 colour channels %.0f / "
           "%.0f\n",
           threads, reps, nn, best_read * 1e3, cpu_read * 1e3, best_write_all * 1e3,
           cpu_write_all * 1e3, best_write4 * 1e3, cpu_write4 * 1e3);
    remove("bench_out.exr");
    remove("bench_out4.exr");
    return 0;
}
