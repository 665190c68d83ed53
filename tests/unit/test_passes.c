/* test_passes.c: passes.c on in-memory planes: Blender's recombination against a direct sum,
 * Col = 0 contributes nothing even under a non-finite pass, empty passes are skipped with the
 * same result, and --pass-sigma parsing. */
#include <string.h>

#include "check.h"
#include "passes.h"

enum { W = 24, H = 16, N = W * H };

static float planes[EAW_LIGHT_COUNT + EAW_LIGHT_GROUPS + 3][3][N];

/* Pixel i's value of pass k, channel c: constant over the image so the filter is the identity,
 * except that pixels with x < 4 have no surface (Col 0) and a huge or infinite pass there;
 * GlossInd is 0 everywhere. The volume passes have no Col: constant everywhere. */
static float light_value(int k, int c, int i)
{
    if (k == EAW_LIGHT_GLOSS_IND) return 0.0f; /* empty: skipped */
    if (k >= EAW_LIGHT_COLOURED) return 0.05f * (float)(k + 1) + 0.01f * (float)c;
    if (i % W < 4) return (i & 1) ? INFINITY : 1e30f;
    return 0.1f * (float)(k + 1) + 0.03f * (float)c;
}

static float col_value(int g, int c, int i)
{
    if (i % W < 4) return 0.0f;
    return 0.2f + 0.1f * (float)g + 0.05f * (float)c + 0.3f * (float)(((i % W) / 3 + i / W) % 2);
}

static void setup(eaw_passes *ps)
{
    memset(ps, 0, sizeof *ps);
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        ps->light[k].part = 0;
        for (int c = 0; c < 3; c++) {
            ps->light[k].chan[c] = 3 * k + c;
            for (int i = 0; i < N; i++)
                planes[k][c][i] = light_value(k, c, i);
            ps->in[k][c] = planes[k][c];
        }
    }
    for (int g = 0; g < EAW_LIGHT_GROUPS; g++) {
        ps->col[g].part = 0;
        for (int c = 0; c < 3; c++) {
            float *p = planes[EAW_LIGHT_COUNT + g][c];
            for (int i = 0; i < N; i++)
                p[i] = col_value(g, c, i);
            ps->colp[g][c] = p;
        }
    }
}

static void run(int mode, int no_skip, float *comb[3], eaw_passes_report *rep)
{
    static float emit[3][N];
    const float *em[3] = {emit[0], emit[1], emit[2]};
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++)
            emit[c][i] = (i % 7 == 0) ? 2.0f + (float)c : 0.0f;
    eaw_passes ps;
    setup(&ps);
    eaw_frame guides;
    memset(&guides, 0, sizeof guides);
    guides.width = W;
    guides.height = H;
    eaw_params p;
    eaw_params_default(&p);
    p.mode = mode;
    p.no_skip = no_skip;
    p.threads = 1;
    memset(rep, 0, sizeof *rep);
    char err[256];
    CHECK(eaw_passes_run(&ps, &guides, em, &p, NULL, NULL, comb, rep, NULL, err, sizeof err) ==
          EAW_OK);
    /* The reference: Blender's formula summed directly, in double. */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < N; i++) {
            double want = emit[c][i];
            for (int g = 0; g < EAW_LIGHT_GROUPS; g++)
                if (col_value(g, c, i) != 0)
                    want += (double)col_value(g, c, i) *
                            ((double)light_value(2 * g, c, i) + light_value(2 * g + 1, c, i));
            for (int k = EAW_LIGHT_COLOURED; k < EAW_LIGHT_COUNT; k++)
                want += light_value(k, c, i); /* volume light: no Col */
            CHECK(isfinite(comb[c][i]));
            CHECK_NEAR(comb[c][i], want, 1e-6 * fabs(want) + 1e-7);
        }
    /* Filtered passes kept their constant value; no-surface pixels are passed through. */
    for (int k = 0; k < EAW_LIGHT_COUNT; k++) {
        if (!ps.out[k][0]) continue;
        for (int i = 0; i < N; i++) {
            float a = ps.out[k][1][i], b = light_value(k, 1, i);
            if (isinf(b))
                CHECK(isinf(a));
            else
                CHECK_NEAR(a, b, 1e-6 * fabs(b));
        }
    }
    eaw_passes_free(&ps);
}

int main(void)
{
    static float cbuf[2][3][N];
    float *a[3] = {cbuf[0][0], cbuf[0][1], cbuf[0][2]},
          *b[3] = {cbuf[1][0], cbuf[1][1], cbuf[1][2]};
    for (int mode = EAW_MODE_LITERAL; mode <= EAW_MODE_AUTO; mode++) {
        eaw_passes_report r1, r2;
        run(mode, 0, a, &r1);
        run(mode, 1, b, &r2);
        CHECK(r1.pass[EAW_LIGHT_GLOSS_IND].status == EAW_PASS_SKIPPED_EMPTY);
        CHECK(r2.pass[EAW_LIGHT_GLOSS_IND].status == EAW_PASS_FILTERED);
        CHECK(r1.pass[EAW_LIGHT_DIFF_DIR].status == EAW_PASS_FILTERED);
        CHECK(r1.pass[EAW_LIGHT_DIFF_DIR].pixels_no_col == 4 * H);
        CHECK(r1.pass[EAW_LIGHT_VOLUME_DIR].status == EAW_PASS_FILTERED);
        CHECK(r1.pass[EAW_LIGHT_VOLUME_DIR].pixels_no_col == 0);
        CHECK(memcmp(cbuf[0], cbuf[1], sizeof cbuf[0]) == 0); /* skip = no skip, bit-exact */
    }

    float s[EAW_LIGHT_COUNT] = {0};
    char err[256];
    CHECK(eaw_pass_sigma_parse("DiffInd=2,glossy direct=0.5", s, err, sizeof err) == EAW_OK);
    CHECK(s[EAW_LIGHT_DIFF_IND] == 2.0f && s[EAW_LIGHT_GLOSS_DIR] == 0.5f && s[0] == 0);
    CHECK(eaw_pass_sigma_parse("volumeind=3,Volume Direct=0.25", s, err, sizeof err) == EAW_OK);
    CHECK(s[EAW_LIGHT_VOLUME_IND] == 3.0f && s[EAW_LIGHT_VOLUME_DIR] == 0.25f);
    CHECK(eaw_pass_sigma_parse("DiffInd=0", s, err, sizeof err) == EAW_ERR_ARG);
    CHECK(eaw_pass_sigma_parse("DiffInd=2x", s, err, sizeof err) == EAW_ERR_ARG);
    CHECK(eaw_pass_sigma_parse("DiffInd=inf", s, err, sizeof err) == EAW_ERR_ARG);
    CHECK(eaw_pass_sigma_parse("Volume=1", s, err, sizeof err) == EAW_ERR_ARG);
    CHECK(strstr(err, "unknown light pass 'Volume'") != NULL);
    CHECK(eaw_pass_sigma_parse("DiffInd=1,", s, err, sizeof err) == EAW_ERR_ARG);
    CHECK(eaw_pass_sigma_parse("=1", s, err, sizeof err) == EAW_ERR_ARG);
    CHECK_DONE();
}
