/* driver.c: runs eaw_filter on raw float32 planes, for the script tests of the filter kernel.
 * usage: driver W H LEVELS SIGMA_C SIGMA_N SIGMA_P HAS_N HAS_P ISA THREADS IN OUT
 * IN holds R,G,B planes, then the normal planes if HAS_N, then the position planes if HAS_P;
 * OUT receives R,G,B planes. ISA is auto|reference|scalar|avx2|avx512. Prints a status line
 * and exits with the eaw_result code. */
#include "eaw.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *isa_names[] = {"auto", "reference", "scalar", "avx2", "avx512"};

int main(int argc, char **argv)
{
    if (argc != 13) {
        fprintf(stderr, "usage: driver W H LEVELS SC SN SP HAS_N HAS_P ISA THREADS IN OUT\n");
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
    par.isa = (eaw_isa)-1;
    for (int i = 0; i < 5; i++)
        if (!strcmp(argv[9], isa_names[i])) par.isa = (eaw_isa)i;
    par.threads = atoi(argv[10]);
    size_t n = (size_t)w * (size_t)h;
    int planes = 3 + 3 * has_n + 3 * has_p;
    float *in = malloc(planes * n * sizeof(float)), *out = malloc(3 * n * sizeof(float));
    FILE *f = fopen(argv[11], "rb");
    if (!in || !out || !f || fread(in, sizeof(float), planes * n, f) != planes * n) {
        fprintf(stderr, "driver: cannot read %s\n", argv[11]);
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
    eaw_report rep;
    eaw_result r = eaw_filter(&fr, o, &par, &rep);
    if (r != EAW_OK) {
        printf("result %d %s\n", (int)r, eaw_result_string(r));
        return (int)r;
    }
    printf("result 0 isa %s nonfinite %lld levels %d normal %d position %d\n",
           eaw_isa_name(rep.isa_used), rep.nonfinite_in, rep.levels_run, rep.used_normal,
           rep.used_position);
    f = fopen(argv[12], "wb");
    if (!f || fwrite(out, sizeof(float), 3 * n, f) != 3 * n || fclose(f)) {
        fprintf(stderr, "driver: cannot write %s\n", argv[12]);
        return 102;
    }
    free(in);
    free(out);
    return 0;
}
