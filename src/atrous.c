/* atrous.c: eaw_filter (argument checks, dispatch, report) and the literal reference loop. */
#include "atrous_internal.h"
#include "auto.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

/*
 * Semantics shared by every path (literal reference and fast kernels), beyond the DESIGN
 * filter contract (Dammertz et al. 2010, eq. 2-4 as written in DESIGN.md):
 *
 * - A term is "on" when its AOV planes are given and its σ is finite; σ = INFINITY turns it
 *   off (not evaluated at all, so non-finite values in that AOV are ignored). σ <= 0 or NaN,
 *   levels outside 1..30, width/height < 1, a NULL colour plane, a partial AOV set (some of
 *   its three planes NULL) or out[] overlapping an input plane: EAW_ERR_ARG.
 * - Non-finite input (NaN, +-Inf), applied at every level to that level's colour c_i:
 *   * a neighbour q != p whose colour is non-finite in any channel gets weight 0;
 *   * a neighbour q whose normal (position) is non-finite in any component gets weight 0,
 *     when that term is on;
 *   * a centre p whose colour is non-finite is repaired: c_{i+1}(p) is the mean of its
 *     finite-colour in-image neighbours q != p with the spatial weights h only (no edge
 *     stopping: the centre colour is unknown); with none, c_i(p) passes through unchanged;
 *   * a centre p with finite colour but a non-finite normal (position), that term on, keeps
 *     its colour: c_{i+1}(p) = c_i(p) (the edge-stopping distance is undefined for every q);
 *   * report->nonfinite_in counts the non-finite input colour samples (per channel).
 *   So a NaN never spreads: it is either replaced from finite data or stays where it was.
 * - Colour distance EAW_COLOR_DISTANCE_LOG: w_c = exp(-|T(c_i(p)) - T(c_i(q))|^2 / σ_c^2),
 *   T(c) = sign(c) log(1 + |c|) per channel on the current level's (finite) colour; the
 *   weighted mean is still of the linear c_i, and the non-finite rules are unchanged (T is
 *   only ever applied to finite colour).
 * - The normal term divides by s^2 σ_n^2 as the seed's GLSL does; guide differences
 *   P(p) - P(q) are taken directly between the stored values, so large world positions
 *   (1e6 and more) lose nothing beyond the float quantisation already in the input.
 * - Each output pixel depends only on the previous level, with a fixed tap order, so results
 *   are identical for any thread count.
 *
 * The reference loop below is the oracle: it evaluates the formula literally, each term with
 * its own exp, in double precision (inputs widened, intermediate levels kept in double, the
 * result rounded to float once).
 */

/* B3-spline taps k(d), d = -2..2 (Dammertz et al. 2010, section 3). */
static const double kb3[5] = {1.0 / 16, 1.0 / 4, 3.0 / 8, 1.0 / 4, 1.0 / 16};

static int finite3(const float *const pl[3], size_t i)
{
    return isfinite(pl[0][i]) && isfinite(pl[1][i]) && isfinite(pl[2][i]);
}

static double dist2f(const float *const pl[3], size_t a, size_t b)
{
    double s = 0;
    for (int c = 0; c < 3; c++) {
        double d = (double)pl[c][a] - (double)pl[c][b];
        s += d * d;
    }
    return s;
}

/* T(c) = sign(c) log(1 + |c|), the log colour distance's compression. */
static double tlog(double c)
{
    return c < 0 ? -log1p(-c) : log1p(c);
}

/* One level of the literal filter: src -> dst (double planes), step s. */
static void reference_level(const eaw_job *job, double *const src[3], double *const dst[3],
                            long long s)
{
    const long long w = job->width, h = job->height;
    const double sc2 = job->sigma_c * job->sigma_c;
    const double sn2 = (double)s * (double)s * job->sigma_n * job->sigma_n;
    const double sp2 = job->sigma_p * job->sigma_p;

#pragma omp parallel for num_threads(job->threads) schedule(static)
    for (long long y = 0; y < h; y++) {
        for (long long x = 0; x < w; x++) {
            size_t p = (size_t)(y * w + x);
            double cp[3] = {src[0][p], src[1][p], src[2][p]}, gp[3];
            for (int c = 0; c < 3; c++)
                gp[c] = job->color_log ? tlog(cp[c]) : cp[c];
            int centre_finite = isfinite(cp[0]) && isfinite(cp[1]) && isfinite(cp[2]);
            int guide_bad = (job->normal && !finite3(job->normal, p)) ||
                            (job->position && !finite3(job->position, p));
            if (centre_finite && guide_bad) {
                for (int c = 0; c < 3; c++)
                    dst[c][p] = cp[c];
                continue;
            }
            double sum[3] = {0, 0, 0}, sumw = 0;
            for (int dy = -2; dy <= 2; dy++) {
                long long qy = y + dy * s;
                if (qy < 0 || qy >= h) continue;
                for (int dx = -2; dx <= 2; dx++) {
                    long long qx = x + dx * s;
                    if (qx < 0 || qx >= w) continue;
                    size_t q = (size_t)(qy * w + qx);
                    double cq[3] = {src[0][q], src[1][q], src[2][q]};
                    double hw = kb3[dx + 2] * kb3[dy + 2];
                    double wgt;
                    if (q == p) {
                        if (!centre_finite) continue;
                        wgt = hw; /* w(p,p) = 1 */
                    } else {
                        if (!(isfinite(cq[0]) && isfinite(cq[1]) && isfinite(cq[2]))) continue;
                        if (!centre_finite) {
                            wgt = hw; /* repair: spatial weights only */
                        } else {
                            if ((job->normal && !finite3(job->normal, q)) ||
                                (job->position && !finite3(job->position, q)))
                                continue;
                            double wc = 1, wn = 1, wp = 1;
                            if (job->use_color) {
                                double d2 = 0;
                                for (int c = 0; c < 3; c++) {
                                    double g = job->color_log ? tlog(cq[c]) : cq[c];
                                    d2 += (gp[c] - g) * (gp[c] - g);
                                }
                                wc = exp(-d2 / sc2);
                            }
                            if (job->normal) wn = exp(-dist2f(job->normal, p, q) / sn2);
                            if (job->position) wp = exp(-dist2f(job->position, p, q) / sp2);
                            wgt = hw * wc * wn * wp;
                        }
                    }
                    sumw += wgt;
                    for (int c = 0; c < 3; c++)
                        sum[c] += wgt * cq[c];
                }
            }
            for (int c = 0; c < 3; c++)
                dst[c][p] = sumw > 0 ? sum[c] / sumw : cp[c];
        }
    }
}

eaw_result eaw_atrous_reference(const eaw_job *job)
{
    size_t n = (size_t)job->width * (size_t)job->height;
    double *mem = malloc(6 * n * sizeof(double));
    if (!mem) return EAW_ERR_NOMEM;
    double *a[3] = {mem, mem + n, mem + 2 * n};
    double *b[3] = {mem + 3 * n, mem + 4 * n, mem + 5 * n};
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            a[c][i] = job->color[c][i];
    for (int i = 0; i < job->levels; i++) {
        reference_level(job, a, b, 1LL << i);
        for (int c = 0; c < 3; c++) {
            double *t = a[c];
            a[c] = b[c];
            b[c] = t;
        }
    }
    for (int c = 0; c < 3; c++)
        for (size_t i = 0; i < n; i++)
            job->out[c][i] = (float)a[c][i];
    free(mem);
    return EAW_OK;
}

/* A σ must be > 0 (finite, or INFINITY = term off). */
static int sigma_ok(float s)
{
    return !isnan(s) && s > 0;
}

/* 0 = all three NULL, 1 = all three set, -1 = partial. */
static int plane_set(const float *const pl[3])
{
    int k = (pl[0] != NULL) + (pl[1] != NULL) + (pl[2] != NULL);
    return k == 0 ? 0 : k == 3 ? 1 : -1;
}

static int overlaps(const float *a, const float *b, size_t n)
{
    uintptr_t ua = (uintptr_t)a, ub = (uintptr_t)b, len = n * sizeof(float);
    return a && b && ua < ub + len && ub < ua + len;
}

static int out_aliases(const eaw_frame *f, float *const out[3], size_t n)
{
    const float *in[12] = {f->color[0],    f->color[1],  f->color[2],    f->normal[0],
                           f->normal[1],   f->normal[2], f->position[0], f->position[1],
                           f->position[2], f->albedo[0], f->albedo[1],   f->albedo[2]};
    for (int c = 0; c < 3; c++) {
        for (int k = 0; k < 12; k++)
            if (overlaps(out[c], in[k], n)) return 1;
        if (overlaps(out[c], f->variance, n) || overlaps(out[c], f->background, n)) return 1;
        for (int d = 0; d < c; d++)
            if (overlaps(out[c], out[d], n)) return 1;
    }
    return 0;
}

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static long long count_nonfinite(const float *const pl[3], size_t n, int threads)
{
    long long k = 0;
    for (int c = 0; c < 3; c++) {
        const float *v = pl[c];
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : k)
        for (size_t i = 0; i < n; i++)
            k += !isfinite(v[i]);
    }
    return k;
}

eaw_result eaw_filter(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                      eaw_report *report)
{
    return eaw_filter_ws(frame, out, params, report, NULL);
}

static eaw_result filter_checked(const eaw_frame *frame, float *const out[3],
                                 const eaw_params *params, eaw_report *report, eaw_workspace *ws);

eaw_result eaw_filter_ws(const eaw_frame *frame, float *const out[3], const eaw_params *params,
                         eaw_report *report, eaw_workspace *ws)
{
    if (!eaw_ws_enter(ws)) return EAW_ERR_ARG; /* in use by another call */
    eaw_result r = filter_checked(frame, out, params, report, ws);
    eaw_ws_leave(ws);
    return r;
}

static eaw_result filter_checked(const eaw_frame *frame, float *const out[3],
                                 const eaw_params *params, eaw_report *report, eaw_workspace *ws)
{
    if (!frame || !out || !params || !out[0] || !out[1] || !out[2]) return EAW_ERR_ARG;
    if (frame->width < 1 || frame->height < 1 || params->levels < 1 || params->levels > 30)
        return EAW_ERR_ARG;
    if (plane_set(frame->color) != 1 || plane_set(frame->normal) < 0 ||
        plane_set(frame->position) < 0 || plane_set(frame->albedo) < 0)
        return EAW_ERR_ARG;
    if (!sigma_ok(params->sigma_color) || !sigma_ok(params->sigma_normal) ||
        !sigma_ok(params->sigma_position) || params->threads < 0)
        return EAW_ERR_ARG;
    if (params->color_distance != EAW_COLOR_DISTANCE_LINEAR &&
        params->color_distance != EAW_COLOR_DISTANCE_LOG)
        return EAW_ERR_ARG;
    size_t n = (size_t)frame->width * (size_t)frame->height;
    if (n / (size_t)frame->width != (size_t)frame->height || n > SIZE_MAX / (6 * sizeof(double)))
        return EAW_ERR_ARG;
    if (out_aliases(frame, out, n)) return EAW_ERR_ARG;
    /* threads 0 (all cores) on a small frame: fewer threads. A level is a few hundred
     * microseconds of work there, less than what each OpenMP barrier can cost on a loaded
     * machine (a 64x40 frame took 80-340 ms with 2 threads at load 5, 1 ms with one). The
     * output does not depend on the thread count, and an explicit count is always honoured. */
    eaw_params pt = *params;
    if (pt.threads == 0) {
        size_t most = n / EAW_PIXELS_PER_THREAD;
        int all = omp_get_max_threads();
        pt.threads = most < 1 ? 1 : most < (size_t)all ? (int)most : all;
    }
    params = &pt;
    if (params->mode == EAW_MODE_AUTO) {
        eaw_result ra = eaw_auto_filter(frame, out, params, report, ws);
        if (ra == EAW_OK && report) report->threads_used = params->threads;
        return ra;
    }
    if (params->mode != EAW_MODE_LITERAL) return EAW_ERR_ARG;

    eaw_isa isa = params->isa;
    switch (isa) {
    case EAW_ISA_AUTO:
        isa = eaw_isa_detect();
        break;
    case EAW_ISA_REFERENCE:
    case EAW_ISA_SCALAR:
    case EAW_ISA_AVX2:
    case EAW_ISA_AVX512:
        if (!eaw_isa_supported(isa)) return EAW_ERR_ISA;
        break;
    default:
        return EAW_ERR_ARG;
    }

    eaw_job job = {0};
    job.width = frame->width;
    job.height = frame->height;
    job.levels = params->levels;
    job.threads = params->threads; /* > 0: resolved above */
    job.use_color = isfinite(params->sigma_color);
    job.color_log = job.use_color && params->color_distance == EAW_COLOR_DISTANCE_LOG;
    job.sigma_c = params->sigma_color;
    job.sigma_n = params->sigma_normal;
    job.sigma_p = params->sigma_position;
    job.color = frame->color;
    job.normal = plane_set(frame->normal) && isfinite(params->sigma_normal) ? frame->normal : NULL;
    job.position =
        plane_set(frame->position) && isfinite(params->sigma_position) ? frame->position : NULL;
    job.out = out;
    job.ws = ws;

    double t0 = now_seconds();
    job.nonfinite_in = -1;
    eaw_result r;
    switch (isa) {
    case EAW_ISA_SCALAR:
        r = eaw_atrous_fast_run(&job, eaw_row_scalar, eaw_tlog_scalar);
        break;
    case EAW_ISA_AVX2:
        r = eaw_atrous_fast_run(&job, eaw_row_avx2, eaw_tlog_avx2);
        break;
    case EAW_ISA_AVX512:
        r = eaw_atrous_fast_run(&job, eaw_row_avx512, eaw_tlog_avx512);
        break;
    default:
        r = eaw_atrous_reference(&job);
        break;
    }
    double t1 = now_seconds();
    if (r != EAW_OK) return r;
    if (report) {
        report->isa_used = isa;
        report->threads_used = job.threads;
        report->levels_run = job.levels;
        report->nonfinite_in =
            job.nonfinite_in >= 0 ? job.nonfinite_in : count_nonfinite(job.color, n, job.threads);
        report->seconds_filter = t1 - t0;
        report->sigma_color = params->sigma_color;
        report->sigma_normal = params->sigma_normal;
        report->sigma_position = params->sigma_position;
        report->used_normal = job.normal != NULL;
        report->used_position = job.position != NULL;
        report->used_albedo = 0;
        report->used_variance = 0;
        report->albedo_rejected = 0;
    }
    return EAW_OK;
}
