/* driver.c: runs eaw_filter on raw float32 planes, for the script tests of the filter kernel.
 * usage: driver W H LEVELS SIGMA_C SIGMA_N SIGMA_P HAS_N HAS_P IN OUTPREFIX ISA:THREADS...
 * IN holds R,G,B planes, then the normal planes if HAS_N, then the position planes if HAS_P.
 * For the k-th ISA:THREADS (ISA = auto|reference|scalar|avx2|avx512) it writes the R,G,B
 * planes to OUTPREFIX.k.raw and prints "k result CODE [isa NAME nonfinite N ...]". */
#include "eaw.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *isa_names[] = {"auto", "reference", "scalar", "avx2", "avx512"};

int main(int argc, char **argv)
{
    if (argc < 12) {
        fprintf(stderr, "usage: driver W H LEVELS SC SN SP HAS_N HAS_P IN OUTPREFIX ISA:T...\n");
        return 100;
    }
    int w = atoi(argv[1]), h = atoi(argv[2]);
    eaw_params par;
    eaw_params_default(&par);
    par.levels = atoi(argv[3]);
    par.sigma_color = strtof(argv[4], NULL);
    par.sigma_normal = strtof(argv[5], NULL);
    par.sigma_position = strtof(argv[6], NULL);
    int has_n = atoi(argv[7]), has_p = atoi(argv[8]);
    size_t n = (size_t)w * (size_t)h;
    size_t planes = 3 + 3 * (size_t)has_n + 3 * (size_t)has_p;
    float *in = malloc(planes * n * sizeof(float)), *out = malloc(3 * n * sizeof(float));
    FILE *f = fopen(argv[9], "rb");
    if (!in || !out || !f || fread(in, sizeof(float), planes * n, f) != planes * n) {
        fprintf(stderr, "driver: cannot read %s\n", argv[9]);
        return 101;
    }
    fclose(f);
    eaw_frame fr;
    memset(&fr, 0, sizeof fr);
    fr.width = w;
    fr.height = h;
    for (int c = 0; c < 3; c++) {
        fr.color[c] = in + c * n;
        if (has_n) fr.normal[c] = in + (3 + c) * n;
        if (has_p) fr.position[c] = in + (3 + 3 * has_n + c) * n;
    }
    float *o[3] = {out, out + n, out + 2 * n};
    for (int k = 11; k < argc; k++) {
        char name[32] = "";
        int threads = 0;
        if (sscanf(argv[k], "%31[a-z0-9]:%d", name, &threads) != 2) {
            fprintf(stderr, "driver: bad ISA:THREADS '%s'\n", argv[k]);
            return 100;
        }
        par.isa = (eaw_isa)-1;
        for (int i = 0; i < 5; i++)
            if (!strcmp(name, isa_names[i])) par.isa = (eaw_isa)i;
        par.threads = threads;
        memset(out, 0xff, 3 * n * sizeof(float)); /* NaN: nothing left from the last run */
        eaw_report rep;
        eaw_result r = eaw_filter(&fr, o, &par, &rep);
        if (r != EAW_OK) {
            printf("%d result %d %s\n", k - 11, (int)r, eaw_result_string(r));
            continue;
        }
        printf("%d result 0 isa %s nonfinite %lld levels %d normal %d position %d\n", k - 11,
               eaw_isa_name(rep.isa_used), rep.nonfinite_in, rep.levels_run, rep.used_normal,
               rep.used_position);
        char path[4096];
        snprintf(path, sizeof path, "%s.%d.raw", argv[10], k - 11);
        f = fopen(path, "wb");
        if (!f || fwrite(out, sizeof(float), 3 * n, f) != 3 * n || fclose(f)) {
            fprintf(stderr, "driver: cannot write %s\n", path);
            return 102;
        }
    }
    free(in);
    free(out);
    return 0;
}
