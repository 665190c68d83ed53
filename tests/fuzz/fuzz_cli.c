/* fuzz_cli.c: libFuzzer target: eawdenoise's option parsing on an argv made of the input. */
#define EAW_CLI_NO_MAIN
#include "../../src/eawdenoise.c"

#include <stdint.h>

#define FUZZ_MAX_ARGS 64

/* The input is the arguments after argv[0], separated by NUL bytes. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 1);
    if (!buf) return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    char *argv[FUZZ_MAX_ARGS + 2];
    int argc = 0;
    argv[argc++] = (char *)PROG;
    for (size_t i = 0; i <= size && argc <= FUZZ_MAX_ARGS;) {
        argv[argc++] = buf + i;
        i += strlen(buf + i) + 1;
    }
    argv[argc] = NULL;
    cli c;
    int rc = parse_args(argc, argv, &c);
    if (rc != -1 && rc != EXIT_OK && rc != EXIT_USAGE) abort();
    if (rc == -1) {
        /* Whatever was accepted is a usable configuration. */
        if (!c.o.input || (!c.list && !c.o.output)) abort();
        if (c.o.params.levels < 1 || c.o.params.levels > 30) abort();
        if (!(c.o.params.sigma_color > 0) || !(c.o.params.sigma_normal > 0) ||
            !(c.o.params.sigma_position > 0))
            abort();
    }
    free(buf);
    return 0;
}
