/* test_frames.c: patterns, frame specs (good and bad), scanning, shards and Slurm's variables. */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "frames.h"

static char err[512];

/* Parses spec and compares with the n frames that follow (written out by hand). */
static int spec_is(const char *spec, int n, ...)
{
    eaw_frames f;
    if (eaw_frames_parse(spec, &f, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "'%s' refused: %s\n", spec, err);
        return 0;
    }
    int ok = f.n == (size_t)n;
    va_list ap;
    va_start(ap, n);
    for (int i = 0; i < n && ok; i++)
        ok = f.v[i] == va_arg(ap, int);
    va_end(ap);
    if (!ok) {
        fprintf(stderr, "'%s' gave %zu frames:", spec, f.n);
        for (size_t i = 0; i < f.n && i < 20; i++)
            fprintf(stderr, " %d", f.v[i]);
        fputc('\n', stderr);
    }
    eaw_frames_free(&f);
    return ok;
}

/* The spec is refused with EAW_ERR_ARG and the message names the spec and contains want. */
static int spec_bad(const char *spec, const char *want)
{
    eaw_frames f = {0};
    err[0] = 0;
    eaw_result r = eaw_frames_parse(spec, &f, err, sizeof err);
    int ok = r == EAW_ERR_ARG && f.v == NULL && strstr(err, spec) && strstr(err, want);
    if (!ok) fprintf(stderr, "bad spec '%s': result %d, message '%s'\n", spec, r, err);
    return ok;
}

static void test_specs(void)
{
    CHECK(spec_is("7", 1, 7));
    CHECK(spec_is("-5", 1, -5));
    CHECK(spec_is("1-5", 5, 1, 2, 3, 4, 5));
    CHECK(spec_is("5-1", 5, 1, 2, 3, 4, 5));
    CHECK(spec_is("1-10x3", 4, 1, 4, 7, 10));
    CHECK(spec_is("1-10:3", 4, 1, 4, 7, 10));
    CHECK(spec_is("1-9x3", 3, 1, 4, 7));
    CHECK(spec_is("1-10y3", 6, 2, 3, 5, 6, 8, 9));
    CHECK(spec_is("10-1:-3", 4, 1, 4, 7, 10));
    CHECK(spec_is("10-2x3", 3, 4, 7, 10));
    CHECK(spec_is("1,3,5-9", 7, 1, 3, 5, 6, 7, 8, 9));
    CHECK(spec_is("1-4 8-10", 7, 1, 2, 3, 4, 8, 9, 10));
    CHECK(spec_is("-3-2", 6, -3, -2, -1, 0, 1, 2));
    CHECK(spec_is("-8--5", 4, -8, -7, -6, -5));
    CHECK(spec_is("3,1-4,2", 4, 1, 2, 3, 4)); /* overlaps: each frame once */
    CHECK(spec_is("1001-1003", 3, 1001, 1002, 1003));
    CHECK(spec_is("1-1", 1, 1));
    CHECK(spec_is(" 2 , 4 ", 2, 2, 4));

    CHECK(spec_bad("", "no frames"));
    CHECK(spec_bad("abc", "expected a frame number"));
    CHECK(spec_bad("1-", "expected the last frame"));
    CHECK(spec_bad("1-x", "expected the last frame"));
    CHECK(spec_bad("1-10x", "non-zero step after 'x'"));
    CHECK(spec_bad("1-10x0", "non-zero step"));
    CHECK(spec_bad("1-10:-1", "negative step"));
    CHECK(spec_bad("1-10x-2", "negative step"));
    CHECK(spec_bad("1,,3", "expected a frame after ','"));
    CHECK(spec_bad("1,", "expected a frame after ','"));
    CHECK(spec_bad("1-5z2", "unexpected character"));
    CHECK(spec_bad("1.5", "unexpected character"));
    CHECK(spec_bad("99999999999", "a number beyond 2147483647 in magnitude"));
    CHECK(spec_bad("1-3000000", "more than 1000000 frames"));
    CHECK(spec_bad("1-2000000x2,1", "more than 1000000 frames"));
    /* A big range with a big step is few frames: allowed. */
    CHECK(spec_is("0-2000000000x1000000000", 3, 0, 1000000000, 2000000000));
}

static int fmt_is(const char *pat, int frame, const char *want)
{
    eaw_pattern p;
    char buf[256];
    if (eaw_pattern_parse(pat, &p, err, sizeof err) != EAW_OK) {
        fprintf(stderr, "pattern '%s' refused: %s\n", pat, err);
        return 0;
    }
    eaw_pattern_format(&p, frame, buf, sizeof buf);
    int ok = strcmp(buf, want) == 0;
    int back = 0;
    ok = ok && eaw_pattern_match(&p, want, &back) && back == frame;
    if (!ok)
        fprintf(stderr, "'%s' frame %d gave '%s' (back %d), wanted '%s'\n", pat, frame, buf, back,
                want);
    eaw_pattern_free(&p);
    return ok;
}

static void test_patterns(void)
{
    CHECK(fmt_is("shot/f_####.exr", 7, "shot/f_0007.exr"));
    CHECK(fmt_is("f_####.exr", 12345, "f_12345.exr"));
    CHECK(fmt_is("f_####.exr", -3, "f_-003.exr"));
    CHECK(fmt_is("f.%04d.exr", 42, "f.0042.exr"));
    CHECK(fmt_is("f.%d.exr", 42, "f.42.exr"));
    CHECK(fmt_is("f.%06d.exr", 42, "f.000042.exr"));
    CHECK(fmt_is("f.@.exr", 3, "f.3.exr"));
    CHECK(fmt_is("f.@@@.exr", 3, "f.003.exr"));
    CHECK(fmt_is("#", 5, "5"));
    CHECK(fmt_is("50%_grey_##.exr", 5, "50%_grey_05.exr")); /* a lone % is a character */
    /* printf's %% is one '%' (and %%04d is no token, as printf prints it) */
    CHECK(fmt_is("50%%_grey_%04d_%%.exr", 5, "50%_grey_0005_%.exr"));
    CHECK(fmt_is("a%%%04d.exr", 5, "a%0005.exr"));

    CHECK(eaw_pattern_has_token("a_####.exr"));
    CHECK(eaw_pattern_has_token("a_%04d.exr"));
    CHECK(eaw_pattern_has_token("a_@.exr"));
    CHECK(!eaw_pattern_has_token("plain.exr"));
    CHECK(!eaw_pattern_has_token("50%_grey.exr"));
    CHECK(!eaw_pattern_has_token("a%0d.exr"));
    CHECK(!eaw_pattern_has_token("f_%%04d.exr"));
    CHECK(!eaw_pattern_has_token("f_%%d.exr"));

    eaw_pattern p;
    CHECK(eaw_pattern_parse("a_##_b_##.exr", &p, err, sizeof err) == EAW_ERR_ARG &&
          strstr(err, "more than one frame number"));
    CHECK(eaw_pattern_parse("a_%04d_#.exr", &p, err, sizeof err) == EAW_ERR_ARG &&
          strstr(err, "'%04d' and '#'"));
    CHECK(eaw_pattern_parse("plain.exr", &p, err, sizeof err) == EAW_ERR_ARG &&
          strstr(err, "no frame number"));
    CHECK(eaw_pattern_parse("f_#############.exr", &p, err, sizeof err) == EAW_ERR_ARG &&
          strstr(err, "13 digits"));

    /* Matching wants the exact padding and only digits. */
    CHECK(eaw_pattern_parse("d/f_####.exr", &p, err, sizeof err) == EAW_OK);
    int fr = 99;
    CHECK(!eaw_pattern_match(&p, "d/f_001.exr", &fr));
    CHECK(!eaw_pattern_match(&p, "d/f_00001.exr", &fr));
    CHECK(!eaw_pattern_match(&p, "d/f_00a1.exr", &fr));
    CHECK(!eaw_pattern_match(&p, "d/f_.exr", &fr));
    CHECK(!eaw_pattern_match(&p, "e/f_0001.exr", &fr));
    CHECK(!eaw_pattern_match(&p, "d/f_0001.exr.eawtmp-1-0", &fr));
    CHECK(eaw_pattern_match(&p, "d/f_10000.exr", &fr) && fr == 10000);
    CHECK(fr == 10000);
    eaw_pattern_free(&p);
}

static void touch(const char *path)
{
    FILE *f = fopen(path, "w");
    if (f) fclose(f);
}

static void test_scan(void)
{
    char dir[] = "/tmp/eawframesXXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[512], pat[512];
    const int have[] = {3, 4, 6, 9};
    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/f_%04d.exr", dir, have[i]);
        touch(path);
    }
    snprintf(path, sizeof path, "%s/f_12.exr", dir); /* wrong padding: not one of them */
    touch(path);
    snprintf(path, sizeof path, "%s/.f_0001.exr.eawtmp-1-0", dir);
    touch(path);
    snprintf(pat, sizeof pat, "%s/f_####.exr", dir);
    eaw_pattern p;
    CHECK(eaw_pattern_parse(pat, &p, err, sizeof err) == EAW_OK);
    eaw_frames f;
    CHECK(eaw_frames_scan(&p, &f, err, sizeof err) == EAW_OK);
    /* 3..9 including the holes 5, 7, 8: they are missing frames of the sequence. */
    CHECK(f.n == 7 && f.v[0] == 3 && f.v[6] == 9);
    eaw_frames_free(&f);
    eaw_pattern_free(&p);

    snprintf(pat, sizeof pat, "%s/g_####.exr", dir);
    CHECK(eaw_pattern_parse(pat, &p, err, sizeof err) == EAW_OK);
    CHECK(eaw_frames_scan(&p, &f, err, sizeof err) == EAW_ERR_ARG && strstr(err, "no files match"));
    eaw_pattern_free(&p);
    snprintf(pat, sizeof pat, "%s/nodir/g_####.exr", dir);
    CHECK(eaw_pattern_parse(pat, &p, err, sizeof err) == EAW_OK);
    CHECK(eaw_frames_scan(&p, &f, err, sizeof err) == EAW_ERR_IO && strstr(err, "nodir"));
    eaw_pattern_free(&p);
    snprintf(pat, sizeof pat, "%s/####/g.exr", dir);
    CHECK(eaw_pattern_parse(pat, &p, err, sizeof err) == EAW_OK);
    CHECK(eaw_frames_scan(&p, &f, err, sizeof err) == EAW_ERR_ARG && strstr(err, "directory"));
    eaw_pattern_free(&p);

    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/f_%04d.exr", dir, have[i]);
        unlink(path);
    }
    snprintf(path, sizeof path, "%s/f_12.exr", dir);
    unlink(path);
    snprintf(path, sizeof path, "%s/.f_0001.exr.eawtmp-1-0", dir);
    unlink(path);
    rmdir(dir);
}

/* Every frame in exactly one of n shards, for both modes and awkward sizes. */
static void test_shards(void)
{
    for (int block = 0; block <= 1; block++)
        for (int len = 0; len <= 13; len++)
            for (int n = 1; n <= 6; n++) {
                int seen[13] = {0};
                for (int k = 0; k < n; k++) {
                    eaw_frames f = {malloc(sizeof(int) * 13), (size_t)len};
                    for (int i = 0; i < len; i++)
                        f.v[i] = 100 + i;
                    eaw_frames_shard(&f, k, n, block);
                    /* Sizes differ by at most one between shards. */
                    CHECK(f.n == (size_t)(len / n) || f.n == (size_t)(len / n + 1));
                    for (size_t i = 0; i < f.n; i++) {
                        seen[f.v[i] - 100]++;
                        if (i) CHECK(f.v[i] > f.v[i - 1]);
                        if (block && i) CHECK(f.v[i] == f.v[i - 1] + 1);
                        if (!block) CHECK((f.v[i] - 100) % n == k);
                    }
                    eaw_frames_free(&f);
                }
                for (int i = 0; i < len; i++)
                    CHECK(seen[i] == 1);
            }
    /* By hand: 10 frames, 3 shards. */
    eaw_frames f;
    CHECK(eaw_frames_parse("1-10", &f, err, sizeof err) == EAW_OK);
    eaw_frames_shard(&f, 1, 3, 0);
    CHECK(f.n == 3 && f.v[0] == 2 && f.v[1] == 5 && f.v[2] == 8);
    eaw_frames_free(&f);
    CHECK(eaw_frames_parse("1-10", &f, err, sizeof err) == EAW_OK);
    eaw_frames_shard(&f, 1, 3, 1);
    CHECK(f.n == 3 && f.v[0] == 4 && f.v[2] == 6);
    eaw_frames_free(&f);

    int k = -1, n = -1, found = -1;
    CHECK(eaw_shard_parse("2/5", &k, &n, err, sizeof err) == EAW_OK && k == 2 && n == 5);
    CHECK(eaw_shard_parse("0/1", &k, &n, err, sizeof err) == EAW_OK && k == 0 && n == 1);
    const char *bad[] = {"5/5", "-1/3", "1/0", "1", "a/b", "1/2/3", "/2", "1/", ""};
    for (int i = 0; i < (int)(sizeof bad / sizeof bad[0]); i++)
        CHECK(eaw_shard_parse(bad[i], &k, &n, err, sizeof err) == EAW_ERR_ARG &&
              strstr(err, "K/N"));

    unsetenv("SLURM_ARRAY_TASK_ID");
    unsetenv("SLURM_ARRAY_TASK_COUNT");
    unsetenv("SLURM_ARRAY_TASK_MIN");
    unsetenv("SLURM_ARRAY_TASK_MAX");
    unsetenv("SLURM_ARRAY_TASK_STEP");
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_OK && k == 0 && n == 1 &&
          found == 0);
    /* sbatch --array=0-3, task 2. */
    setenv("SLURM_ARRAY_TASK_ID", "2", 1);
    setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
    setenv("SLURM_ARRAY_TASK_MIN", "0", 1);
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_OK && k == 2 && n == 4 &&
          found == 1);
    /* --array=1-8: ids 1..8 are shards 0..7. */
    setenv("SLURM_ARRAY_TASK_ID", "8", 1);
    setenv("SLURM_ARRAY_TASK_COUNT", "8", 1);
    setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_OK && k == 7 && n == 8);
    /* --array=10-22:4: ids 10, 14, 18, 22; 18 is shard 2 of 4. */
    setenv("SLURM_ARRAY_TASK_ID", "18", 1);
    setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
    setenv("SLURM_ARRAY_TASK_MIN", "10", 1);
    setenv("SLURM_ARRAY_TASK_STEP", "4", 1);
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_OK && k == 2 && n == 4);
    /* No COUNT: derived from MIN, MAX and STEP. */
    unsetenv("SLURM_ARRAY_TASK_COUNT");
    setenv("SLURM_ARRAY_TASK_MAX", "22", 1);
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_OK && k == 2 && n == 4);
    /* An id off the grid (irregular list 10,14,19) is refused, not guessed. */
    setenv("SLURM_ARRAY_TASK_ID", "19", 1);
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_ERR_ARG &&
          strstr(err, "--shard K/N"));
    setenv("SLURM_ARRAY_TASK_ID", "x", 1);
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_ERR_ARG &&
          strstr(err, "not a number"));
    unsetenv("SLURM_ARRAY_TASK_MAX");
    setenv("SLURM_ARRAY_TASK_ID", "3", 1);
    CHECK(eaw_shard_from_env(&k, &n, &found, err, sizeof err) == EAW_ERR_ARG &&
          strstr(err, "SLURM_ARRAY_TASK_COUNT"));
}

int main(void)
{
    test_specs();
    test_patterns();
    test_scan();
    test_shards();
    CHECK_DONE();
}
