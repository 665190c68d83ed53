/* diffreport.c: eawdiff's metric names, thresholds and its table, JSON and CSV reports. */
#include "diffreport.h"

#include <math.h>
#include <string.h>
#include <strings.h>

#include "eaw.h"
#include "json.h"

const char *const EAW_DIFF_METRIC_NAME[EAW_DIFF_COUNT] = {
    "mse", "rmse", "mae", "max", "relmse", "mrse", "smape", "psnr", "ssim", "flip", "nonfinite"};

/* Higher is better for PSNR and SSIM: their thresholds are lower bounds. */
int eaw_diff_higher_better(eaw_diff_metric m)
{
    return m == EAW_DIFF_PSNR || m == EAW_DIFF_SSIM;
}

double eaw_diff_value(const eaw_metrics *m, eaw_diff_metric id)
{
    switch (id) {
    case EAW_DIFF_MSE:
        return m->mse;
    case EAW_DIFF_RMSE:
        return m->rmse;
    case EAW_DIFF_MAE:
        return m->mae;
    case EAW_DIFF_MAX:
        return m->max_abs;
    case EAW_DIFF_RELMSE:
        return m->relmse;
    case EAW_DIFF_MRSE:
        return m->mrse;
    case EAW_DIFF_SMAPE:
        return m->smape;
    case EAW_DIFF_PSNR:
        return m->psnr;
    case EAW_DIFF_SSIM:
        return m->ssim;
    case EAW_DIFF_FLIP:
        return m->flip;
    case EAW_DIFF_NONFINITE:
        return (double)(m->pixels - m->used);
    default:
        return NAN;
    }
}

int eaw_diff_metric_find(const char *name, size_t n)
{
    for (int i = 0; i < EAW_DIFF_COUNT; i++)
        if (strlen(EAW_DIFF_METRIC_NAME[i]) == n && !strncasecmp(name, EAW_DIFF_METRIC_NAME[i], n))
            return i;
    return -1;
}

void eaw_diff_fmt(char *buf, size_t len, double v)
{
    if (isnan(v))
        snprintf(buf, len, "n/a");
    else if (isinf(v))
        snprintf(buf, len, v > 0 ? "inf" : "-inf");
    else
        snprintf(buf, len, "%.6g", v);
}

static void aggregate(const eaw_diff_row *rows, int n, eaw_diff_metric id, double *mean,
                      double *max)
{
    double s = 0, mx = -INFINITY;
    int cnt = 0;
    for (int i = 0; i < n; i++) {
        double v = eaw_diff_value(&rows[i].m, id);
        if (isnan(v)) continue;
        s += v, cnt++;
        if (v > mx) mx = v;
    }
    *mean = cnt ? s / cnt : NAN;
    *max = cnt ? mx : NAN;
}

static const char *row_chan(const eaw_diff_row *row, int c)
{
    return c >= 0 && c < row->nchan ? row->chan[c] : "?";
}

void eaw_diff_print_table(FILE *out, const eaw_diff_report *r)
{
    const eaw_diff_row *rows = r->rows;
    int n = r->nrows;
    const eaw_rect *rg = &r->region;
    const int *origin = r->origin;
    (void)rg;

    fprintf(out, "reference  %s\nchannels   %s\nregion     %d,%d %dx%d\n", r->reference,
            r->ref_desc, rg->x + origin[0], rg->y + origin[1], rg->w, rg->h);
    fprintf(out, "PSNR peak  %g\n", r->peak);
    fprintf(out, "SSIM on    %s\n",
            !r->ssim             ? "(off)"
            : r->display_metrics ? r->display_desc
                                 : "linear values clamped to [0,1]");
    fprintf(out, "FLIP on    %s, %.4g ppd\n\n",
            !r->flip             ? "(off)"
            : r->display_metrics ? r->display_desc
                                 : "built-in linear to sRGB",
            r->ppd);
    fprintf(out, "%-24s %11s %11s %11s %11s %-16s %11s %11s %11s %9s %9s %9s %s\n", "test", "MSE",
            "RMSE", "MAE", "max_err", "at (x,y,chan)", "relMSE", "MRSE", "SMAPE", "PSNR", "SSIM",
            "FLIP", "non-finite");
    const eaw_diff_metric cols[] = {EAW_DIFF_MSE, EAW_DIFF_RMSE, EAW_DIFF_MAE, EAW_DIFF_MAX};
    const eaw_diff_metric cols2[] = {EAW_DIFF_RELMSE, EAW_DIFF_MRSE, EAW_DIFF_SMAPE,
                                     EAW_DIFF_PSNR,   EAW_DIFF_SSIM, EAW_DIFF_FLIP};
    char b[64];
    for (int i = 0; i < n; i++) {
        const eaw_metrics *m = &rows[i].m;
        const char *base = strrchr(rows[i].path, '/');
        base = base ? base + 1 : rows[i].path;
        fprintf(out, "%-24s", base);
        for (size_t k = 0; k < 4; k++) {
            eaw_diff_fmt(b, sizeof b, eaw_diff_value(m, cols[k]));
            fprintf(out, " %11s", b);
        }
        char at[64] = "-";
        if (m->max_x >= 0) {
            const char *cn = row_chan(&rows[i], m->max_c), *dot = strrchr(cn, '.');
            snprintf(at, sizeof at, "(%d,%d,%s)", m->max_x + origin[0], m->max_y + origin[1],
                     dot ? dot + 1 : cn);
        }
        fprintf(out, " %-16s", at);
        for (size_t k = 0; k < 6; k++) {
            eaw_diff_fmt(b, sizeof b, eaw_diff_value(m, cols2[k]));
            fprintf(out, k < 3 ? " %11s" : " %9s", b);
        }
        fprintf(out, " %lld ref, %lld test%s\n", m->nonfinite_ref, m->nonfinite_test,
                rows[i].nabove ? "  ABOVE" : "");
    }
    if (n > 1) {
        for (int a = 0; a < 2; a++) {
            fprintf(out, "%-24s", a ? "(max)" : "(mean)");
            for (size_t k = 0; k < 4; k++) {
                double mean, max;
                aggregate(rows, n, cols[k], &mean, &max);
                eaw_diff_fmt(b, sizeof b, a ? max : mean);
                fprintf(out, " %11s", b);
            }
            fprintf(out, " %-16s", "");
            for (size_t k = 0; k < 6; k++) {
                double mean, max;
                aggregate(rows, n, cols2[k], &mean, &max);
                eaw_diff_fmt(b, sizeof b, a ? max : mean);
                fprintf(out, k < 3 ? " %11s" : " %9s", b);
            }
            double mean, max;
            aggregate(rows, n, EAW_DIFF_NONFINITE, &mean, &max);
            eaw_diff_fmt(b, sizeof b, a ? max : mean);
            fprintf(out, " %s excluded\n", b);
        }
    }
}

static void json_metrics(FILE *out, const eaw_metrics *m)
{
    for (int k = 0; k < EAW_DIFF_COUNT; k++) {
        if (k == EAW_DIFF_MAX || k == EAW_DIFF_NONFINITE) continue;
        fprintf(out, "\"%s\": ", EAW_DIFF_METRIC_NAME[k]);
        eaw_json_num(out, eaw_diff_value(m, (eaw_diff_metric)k));
        fprintf(out, ", ");
    }
}

void eaw_diff_print_json(FILE *out, const eaw_diff_report *r)
{
    const eaw_diff_row *rows = r->rows;
    int n = r->nrows;
    const eaw_rect *rg = &r->region;
    const int *origin = r->origin;
    (void)rg;

    fprintf(out, "{\"tool\": \"eawdiff\", \"version\": ");
    eaw_json_str(out, eaw_version());
    fprintf(out, ",\n \"reference\": ");
    eaw_json_str(out, r->reference);
    fprintf(out, ",\n \"channels\": [");
    for (int c = 0; c < r->ref_nchan; c++) {
        fprintf(out, c ? ", " : "");
        eaw_json_str(out, r->ref_chan[c]);
    }
    fprintf(out, "],\n \"region\": {\"x\": %d, \"y\": %d, \"w\": %d, \"h\": %d},\n",
            rg->x + origin[0], rg->y + origin[1], rg->w, rg->h);
    fprintf(out, " \"peak\": ");
    eaw_json_num(out, r->peak);
    fprintf(out, ", \"ppd\": ");
    eaw_json_num(out, r->ppd);
    fprintf(out, ", \"display\": ");
    eaw_json_str(out, r->display_metrics ? r->display_desc : NULL);
    fprintf(out, ",\n \"tests\": [\n");
    for (int i = 0; i < n; i++) {
        const eaw_metrics *m = &rows[i].m;
        fprintf(out, "  {\"file\": ");
        eaw_json_str(out, rows[i].path);
        fprintf(out, ", \"channels\": [");
        for (int c = 0; c < rows[i].nchan; c++) {
            fprintf(out, c ? ", " : "");
            eaw_json_str(out, row_chan(&rows[i], c));
        }
        fprintf(out, "],\n   ");
        json_metrics(out, m);
        fprintf(out, "\n   \"max\": {\"value\": ");
        eaw_json_num(out, m->max_abs);
        if (m->max_x >= 0) {
            fprintf(out, ", \"x\": %d, \"y\": %d, \"channel\": ", m->max_x + origin[0],
                    m->max_y + origin[1]);
            eaw_json_str(out, row_chan(&rows[i], m->max_c));
        }
        fprintf(out,
                "},\n   \"pixels\": %lld, \"used\": %lld, \"nonfinite\": {\"reference_pixels\": "
                "%lld, \"test_pixels\": %lld, \"test_nan\": %lld, \"test_inf\": %lld, "
                "\"reference_nan\": %lld, \"reference_inf\": %lld},\n",
                m->pixels, m->used, m->nonfinite_ref, m->nonfinite_test, m->nan_test, m->inf_test,
                m->nan_ref, m->inf_ref);
        fprintf(out, "   \"above\": [");
        for (int k = 0; k < rows[i].nabove; k++) {
            fprintf(out, k ? ", " : "");
            eaw_json_str(out, EAW_DIFF_METRIC_NAME[r->fail[rows[i].above[k]].id]);
        }
        fprintf(out, "]}%s\n", i + 1 < n ? "," : "");
    }
    fprintf(out, " ],\n \"aggregate\": {");
    for (int a = 0; a < 2; a++) {
        fprintf(out, "%s\"%s\": {", a ? ", " : "", a ? "max" : "mean");
        for (int k = 0; k < EAW_DIFF_COUNT; k++) {
            double mean, max;
            aggregate(rows, n, (eaw_diff_metric)k, &mean, &max);
            fprintf(out, "%s\"%s\": ", k ? ", " : "", EAW_DIFF_METRIC_NAME[k]);
            eaw_json_num(out, a ? max : mean);
        }
        fprintf(out, "}");
    }
    fprintf(out, "},\n \"thresholds\": [");
    for (int k = 0; k < r->nfail; k++) {
        fprintf(out, "%s{\"metric\": \"%s\", \"value\": ", k ? ", " : "",
                EAW_DIFF_METRIC_NAME[r->fail[k].id]);
        eaw_json_num(out, r->fail[k].value);
        fprintf(out, ", \"fails_when\": \"%s\"}",
                eaw_diff_higher_better(r->fail[k].id) ? "below" : "above");
    }
    fprintf(out, "],\n \"status\": \"%s\"}\n", r->status ? "above" : "within");
}

static void csv_num(FILE *out, double v)
{
    if (isnan(v))
        fprintf(out, ",");
    else if (isinf(v))
        fprintf(out, ",%s", v > 0 ? "inf" : "-inf");
    else
        fprintf(out, ",%.9g", v);
}

void eaw_diff_print_csv(FILE *out, const eaw_diff_report *r)
{
    const eaw_diff_row *rows = r->rows;
    int n = r->nrows;
    const eaw_rect *rg = &r->region;
    const int *origin = r->origin;
    (void)rg;

    fprintf(out, "file");
    for (int k = 0; k < EAW_DIFF_COUNT; k++)
        fprintf(out, ",%s", EAW_DIFF_METRIC_NAME[k]);
    fprintf(out, ",max_x,max_y,max_channel,nonfinite_ref,nonfinite_test,above\n");
    for (int i = 0; i < n; i++) {
        const char *p = rows[i].path;
        int quote = strpbrk(p, ",\"\n") != NULL;
        if (quote) {
            fputc('"', out);
            for (; *p; p++) {
                if (*p == '"') fputc('"', out);
                fputc(*p, out);
            }
            fputc('"', out);
        } else {
            fputs(p, out);
        }
        for (int k = 0; k < EAW_DIFF_COUNT; k++)
            csv_num(out, eaw_diff_value(&rows[i].m, (eaw_diff_metric)k));
        if (rows[i].m.max_x >= 0)
            fprintf(out, ",%d,%d,%s", rows[i].m.max_x + origin[0], rows[i].m.max_y + origin[1],
                    row_chan(&rows[i], rows[i].m.max_c));
        else
            fprintf(out, ",,,");
        fprintf(out, ",%lld,%lld,%d\n", rows[i].m.nonfinite_ref, rows[i].m.nonfinite_test,
                rows[i].nabove > 0);
    }
    if (n > 1)
        for (int a = 0; a < 2; a++) {
            fprintf(out, "%s", a ? "(max)" : "(mean)");
            for (int k = 0; k < EAW_DIFF_COUNT; k++) {
                double mean, max;
                aggregate(rows, n, (eaw_diff_metric)k, &mean, &max);
                csv_num(out, a ? max : mean);
            }
            fprintf(out, ",,,,,,\n");
        }
}
