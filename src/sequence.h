/* sequence.h: denoising a frame sequence: frame list, shards, resume, pipelining, reports. */
#ifndef EAW_SEQUENCE_H
#define EAW_SEQUENCE_H

#include <stdio.h>

#include "denoise.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct eaw_seq_opts {
    eaw_denoise_opts frame; /* per-frame options; input, output, aov_file[] are patterns */
    const char *frames;     /* --frames spec; NULL = the range of the input files that exist */
    int shard_k, shard_n;   /* --shard K/N (0/1 = everything) */
    int shard_auto;         /* --shard auto: from Slurm's array variables */
    int shard_block;        /* --shard-mode block */
    int missing_skip;       /* --missing skip (default error) */
    int skip_existing;      /* --skip-existing */
    int depth;              /* frames in flight: 3 overlaps read, filter and write; 1 = serial */
    int json, verbose, quiet;
    int progress; /* 1: a progress line (TTY); 0: one log line per frame */
} eaw_seq_opts;

void eaw_seq_opts_default(eaw_seq_opts *o);

typedef struct eaw_seq_summary {
    int total, done, skipped, missing, failed, abandoned;
    double seconds;
    int signal; /* the SIGINT/SIGTERM/SIGHUP that stopped the run, or 0 */
} eaw_seq_summary;

/* Runs the sequence; per-frame lines and the summary go to stderr, --json objects to stdout.
 * EAW_ERR_ARG (reason in err) for usage errors found before any frame ran, another error for a
 * sequence that could not start (no input files); EAW_OK otherwise, frames failed or not. */
eaw_result eaw_sequence_run(const eaw_seq_opts *o, eaw_seq_summary *sum, char *err, size_t errlen);

/* 1 if the options name a sequence (a frame token in the input or --frames given). */
int eaw_sequence_wanted(const char *input, const char *frames);

#ifdef __cplusplus
}
#endif

#endif
