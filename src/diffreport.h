/* diffreport.h: eawdiff's metric names, thresholds and its table, JSON and CSV reports. */
#ifndef EAW_DIFFREPORT_H
#define EAW_DIFFREPORT_H

#include <stdio.h>

#include "metrics.h"

#ifdef __cplusplus
extern "C" {
#endif

#define EAW_DIFF_MAX_FAIL 32

/* The metrics as --fail and the reports name them. */
typedef enum eaw_diff_metric {
    EAW_DIFF_MSE,
    EAW_DIFF_RMSE,
    EAW_DIFF_MAE,
    EAW_DIFF_MAX,
    EAW_DIFF_RELMSE,
    EAW_DIFF_MRSE,
    EAW_DIFF_SMAPE,
    EAW_DIFF_PSNR,
    EAW_DIFF_SSIM,
    EAW_DIFF_FLIP,
    EAW_DIFF_NONFINITE, /* pixels left out */
    EAW_DIFF_COUNT
} eaw_diff_metric;

extern const char *const EAW_DIFF_METRIC_NAME[EAW_DIFF_COUNT];

/* 1 for PSNR and SSIM, whose thresholds are lower bounds. */
int eaw_diff_higher_better(eaw_diff_metric m);
double eaw_diff_value(const eaw_metrics *m, eaw_diff_metric id);
/* Index of a metric by case-insensitive name of length n, or -1. */
int eaw_diff_metric_find(const char *name, size_t n);

typedef struct eaw_diff_threshold {
    eaw_diff_metric id;
    double value;
} eaw_diff_threshold;

/* One test image's results. The file may be closed: its channel names are copied here. */
typedef struct eaw_diff_row {
    const char *path;
    eaw_metrics m;
    int nchan;
    char chan[EAW_METRICS_MAX_CHANNELS][96];
    int above[EAW_DIFF_MAX_FAIL]; /* indices into the thresholds it fails */
    int nabove;
} eaw_diff_row;

typedef struct eaw_diff_report {
    const char *reference;
    const char *ref_desc; /* what was selected, e.g. "ViewLayer.Combined" */
    int ref_nchan;
    const char *ref_chan[EAW_METRICS_MAX_CHANNELS];
    eaw_rect region; /* in plane coordinates */
    int origin[2];   /* data window origin: added to every reported coordinate */
    double peak, ppd;
    int ssim, flip, display_metrics;
    const char *display_desc;
    const eaw_diff_threshold *fail;
    int nfail;
    const eaw_diff_row *rows;
    int nrows;
    int status; /* 0 within, 1 above */
} eaw_diff_report;

/* A number as the table prints it: %.6g, "n/a" for NaN, "inf". */
void eaw_diff_fmt(char *buf, size_t len, double v);

void eaw_diff_print_table(FILE *out, const eaw_diff_report *r);
void eaw_diff_print_json(FILE *out, const eaw_diff_report *r);
void eaw_diff_print_csv(FILE *out, const eaw_diff_report *r);

#ifdef __cplusplus
}
#endif

#endif
