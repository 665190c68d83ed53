/* eawdenoise.c: the command line: parse options, denoise, report, exit status. */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "denoise.h"
#include "frames.h"
#include "imageio.h"
#include "json.h"
#include "sequence.h"
#include "tmpfiles.h"

#define PROG "eawdenoise"

enum { EXIT_OK = 0, EXIT_FAILED = 1, EXIT_USAGE = 2 };

static void usage(FILE *out)
{
    fputs("Usage: " PROG " INPUT.exr -o OUTPUT.exr [options]\n"
          "       " PROG " 'IN_####.exr' -o 'OUT_####.exr' [--frames SPEC] [options]\n"
          "       " PROG " --list INPUT.exr\n"
          "Denoise a path-traced OpenEXR frame with the edge-avoiding a-trous wavelet filter\n"
          "(Dammertz et al. 2010), guided by the normal and position AOVs found in the file.\n"
          "\n"
          "Filter:\n"
          "  -l, --levels N           a-trous levels, step 2^i (default 5)\n"
          "      --mode auto          albedo demodulation, variance-guided weights and automatic\n"
          "                           sigmas (default; SVGF-style; AUTO MODE in eawdenoise(1))\n"
          "      --mode literal       the seed's filter exactly, with the literal sigmas below\n"
          "      --sigma-color S      literal: colour sigma; GLSL c_phi = S^2 (default 1)\n"
          "      --sigma-normal S     literal: normal sigma, divided by the step (default 0.1)\n"
          "      --sigma-position S   literal: position sigma, in scene units (default 1)\n"
          "                           a sigma of 'inf' switches that term off\n"
          "      --color-distance linear|log  literal: colour distance on c (default) or on\n"
          "                           sign(c) log(1+|c|), so highlights weigh less\n"
          "  -l, --levels auto        auto: stop when a level changes less than the noise\n"
          "                           floor (at most 8 levels)\n"
          "      --sigma-luminance S  auto: luminance sigma, in noise deviations (default 4)\n"
          "      --auto-sigma-normal S  auto: normal sigma (default 0.5)\n"
          "      --position-scale K   auto: position sigma in pixel footprints x step (default 4)\n"
          "      --variance-estimator moments|mad  auto, without a variance AOV (default moments)\n"
          "      --no-skip            auto, --passes: filter every pixel and pass (no\n"
          "                           noise-free/tile/term/empty-pass skips)\n"
          "      --force-albedo       auto: demodulate even by an albedo that does not explain\n"
          "                           the colour (by default it is then not used; a warning)\n"
          "      --isa NAME           auto, reference, scalar, avx2, avx512 (default auto)\n"
          "      --passes             filter Blender's light passes (DiffDir ... VolumeInd) apart\n"
          "                           and recombine them into the colour (see PASSES)\n"
          "      --pass-sigma P=S[,P=S...]  with --passes: colour sigma of light pass P\n"
          "                           (literal: --sigma-color, auto: --sigma-luminance)\n"
          "  -j, --threads N          worker threads (default: all cores)\n"
          "\n"
          "Channels (detected; these override):\n"
          "      --layer NAME         view layer to use when there are several\n"
          "      --color PASS         colour pass, as LAYER.PASS or PASS (e.g. Combined)\n"
          "      --normal PASS, --position PASS, --albedo PASS\n"
          "      --normal-file F, --position-file F, --albedo-file F\n"
          "                           AOVs in separate files (the POV-Ray workflow)\n"
          "      --list               print the parts, channels and mapping; write nothing\n"
          "\n"
          "Output:\n"
          "  -o, --output FILE        output EXR (written atomically; never the input)\n"
          "      --compression C      none, rle, zips, zip, piz, pxr24, b44, b44a (default\n"
          "                           zip); DWAA/DWAB inputs are read, but OpenEXR 3.1 cannot\n"
          "                           write them\n"
          "      --zip-level N        deflate level 1..9 for zip/zips (default 1)\n"
          "      --half               write the denoised colour as half floats\n"
          "      --only-color         write only the colour (and alpha), not the other passes\n"
          "      --max-memory SIZE    refuse inputs needing more (e.g. 8G; default half of RAM)\n"
          "                           the output format follows its name: .exr, .pfm, .hdr,\n"
          "                           .tif, .png (inputs may be any of these too)\n"
          "\n"
          "Colour and previews:\n"
          "      --colorspace NAME    the colour input's space (OCIO name); filtered in the\n"
          "                           config's scene_linear, written back in NAME\n"
          "      --preview FILE       a .png/.jpg of the denoised colour through the OCIO view\n"
          "      --preview-compare    the preview shows noisy | denoised side by side\n"
          "      --ocio CONFIG        OpenColorIO config (default $OCIO, else built-in sRGB)\n"
          "      --display NAME, --view NAME   display and view (default: the config's)\n"
          "      --hdr F, --ldr F, --alb F, --nrm F   Open Image Denoise spellings of INPUT,\n"
          "                           INPUT with --colorspace sRGB, --albedo-file, --normal-file\n"
          "\n"
          "Sequences (a frame number in the names: #### one # per digit, @, %04d):\n"
          "      --frames SPEC        e.g. 1-240, 1-240x2, 1-240:2, 1-240y2, 1,3,5-9\n"
          "                           (default: the range of the input files that exist)\n"
          "      --missing error|skip an absent input frame fails (default) or is passed over\n"
          "      --skip-existing      leave outputs that exist alone (resume a run)\n"
          "      --shard K/N          every N-th frame from the K-th (0 <= K < N)\n"
          "      --shard auto         the shard of this Slurm array task\n"
          "      --shard-mode M       roundrobin (default) or block (contiguous runs)\n"
          "      --pipeline-depth N   frames in flight, 1 to 8 (default 3: read, filter and\n"
          "                           write overlap; 1 = one stage at a time)\n"
          "\n"
          "Reporting:\n"
          "  -v, --verbose            mapping, parameters and times on stderr\n"
          "  -q, --quiet              errors only\n"
          "      --json               a JSON report on stdout\n"
          "  -h, --help               this help\n"
          "  -V, --version            version\n"
          "\n"
          "Exit status: 0 done, 1 an input or frame failed, 2 usage error, 128+N stopped by\n"
          "signal N (SIGINT, SIGTERM, SIGHUP). See eawdenoise(1).\n",
          out);
}

static int usage_error(const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, PROG ": ");
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "; see '" PROG " --help'\n");
    return EXIT_USAGE;
}

/* " (--is is taken as --isa)" when the option whose value optarg is was typed as a prefix of
 * full (getopt_long accepts unique prefixes: a user of another tool's --is should see why an
 * instruction set was expected), else "". argv[optind - 1] is the value itself or --name=value. */
static const char *abbrev_note(char **argv, const char *full)
{
    static char note[160];
    const char *tok = argv[optind - 1];
    size_t len;
    if (tok == optarg) tok = argv[optind - 2];
    if (strncmp(tok, "--", 2) != 0) return "";
    const char *eq = strchr(tok, '=');
    len = eq ? (size_t)(eq - tok) : strlen(tok);
    if (len == strlen(full) && strncmp(tok, full, len) == 0) return "";
    snprintf(note, sizeof note, " (%.*s is taken as %s)", (int)(len > 64 ? 64 : len), tok, full);
    return note;
}

static int parse_int(const char *opt, const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi) {
        char range[64];
        snprintf(range, sizeof range, "%d to %d", lo, hi);
        fprintf(stderr, PROG ": %s: '%s' is not a whole number from %s; see '" PROG " --help'\n",
                opt, s, range);
        return 0;
    }
    *out = (int)v;
    return 1;
}

static int parse_sigma(const char *opt, const char *s, float *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno == ERANGE && isinf(v)) errno = 0;
    if (errno || end == s || *end || isnan(v) || v <= 0) {
        fprintf(stderr,
                PROG ": %s: '%s' is not a positive number (or 'inf'); see '" PROG " --help'\n", opt,
                s);
        return 0;
    }
    *out = (float)v;
    return 1;
}

static int parse_size(const char *opt, const char *s, size_t *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    double mul = 1;
    if (end != s && *end) {
        switch (*end) {
        case 'k':
        case 'K':
            mul = 1024.0;
            break;
        case 'm':
        case 'M':
            mul = 1024.0 * 1024;
            break;
        case 'g':
        case 'G':
            mul = 1024.0 * 1024 * 1024;
            break;
        case 't':
        case 'T':
            mul = 1024.0 * 1024 * 1024 * 1024;
            break;
        default:
            mul = -1;
        }
        if (mul > 0 && end[1] && !(end[1] == 'B' && !end[2]) &&
            !(end[1] == 'i' && end[2] == 'B' && !end[3]))
            mul = -1;
    }
    if (errno || end == s || mul < 0 || !(v > 0) || v * mul > 1e18) {
        fprintf(stderr, PROG ": %s: '%s' is not a size such as 512M or 8G; see '" PROG " --help'\n",
                opt, s);
        return 0;
    }
    *out = (size_t)(v * mul);
    return 1;
}

/* exr_compression_t values, the order of parse_compression's names. */
enum { COMP_ZIPS = 2, COMP_ZIP = 3, COMP_DWAA = 8, COMP_DWAB = 9 };

static int parse_compression(const char *s, int *out)
{
    static const char *const names[] = {"none",  "rle", "zips", "zip",  "piz",
                                        "pxr24", "b44", "b44a", "dwaa", "dwab"};
    for (int i = 0; i < (int)(sizeof names / sizeof names[0]); i++)
        if (strcasecmp(s, names[i]) == 0) {
            *out = i;
            return 1;
        }
    return 0;
}

static int parse_isa(const char *s, eaw_isa *out)
{
    for (int i = EAW_ISA_AUTO; i <= EAW_ISA_AVX512; i++)
        if (strcasecmp(s, eaw_isa_name((eaw_isa)i)) == 0) {
            *out = (eaw_isa)i;
            return 1;
        }
    return 0;
}

enum {
    OPT_SIGMA_C = 256,
    OPT_SIGMA_N,
    OPT_SIGMA_P,
    OPT_MODE,
    OPT_ISA,
    OPT_LAYER,
    OPT_COLOR,
    OPT_NORMAL,
    OPT_POSITION,
    OPT_ALBEDO,
    OPT_NORMAL_FILE,
    OPT_POSITION_FILE,
    OPT_ALBEDO_FILE,
    OPT_LIST,
    OPT_COMPRESSION,
    OPT_HALF,
    OPT_ONLY_COLOR,
    OPT_MAX_MEMORY,
    OPT_JSON,
    OPT_FRAMES,
    OPT_MISSING,
    OPT_SKIP_EXISTING,
    OPT_SHARD,
    OPT_SHARD_MODE,
    OPT_PIPELINE_DEPTH
};

/* Formats, colour and previews; numbered apart so that other option blocks cannot collide. */
enum {
    OPT_PREVIEW = 1100,
    OPT_PREVIEW_COMPARE,
    OPT_OCIO,
    OPT_DISPLAY,
    OPT_VIEW,
    OPT_COLORSPACE,
    OPT_HDR,
    OPT_LDR,
};

/* --color-distance (atrous.c). */
enum { OPT_COLOR_DISTANCE = 1400 };

/* --passes (passes.c). */
enum { OPT_PASSES = 1300, OPT_PASS_SIGMA };

/* Auto mode (auto.c). */
enum {
    OPT_SIGMA_L = 1200,
    OPT_AUTO_SIGMA_N,
    OPT_POS_SCALE,
    OPT_VAR_EST,
    OPT_NO_SKIP,
    OPT_FORCE_ALBEDO
};
/* EXR output (exrio.c). */
enum { OPT_ZIP_LEVEL = 1500 };

static const struct option long_opts[] = {
    {"levels", required_argument, 0, 'l'},
    {"sigma-color", required_argument, 0, OPT_SIGMA_C},
    {"sigma-colour", required_argument, 0, OPT_SIGMA_C},
    {"sigma-normal", required_argument, 0, OPT_SIGMA_N},
    {"sigma-position", required_argument, 0, OPT_SIGMA_P},
    {"color-distance", required_argument, 0, OPT_COLOR_DISTANCE},
    {"colour-distance", required_argument, 0, OPT_COLOR_DISTANCE},
    {"mode", required_argument, 0, OPT_MODE},
    {"isa", required_argument, 0, OPT_ISA},
    {"sigma-luminance", required_argument, 0, OPT_SIGMA_L},
    {"auto-sigma-normal", required_argument, 0, OPT_AUTO_SIGMA_N},
    {"position-scale", required_argument, 0, OPT_POS_SCALE},
    {"variance-estimator", required_argument, 0, OPT_VAR_EST},
    {"no-skip", no_argument, 0, OPT_NO_SKIP},
    {"force-albedo", no_argument, 0, OPT_FORCE_ALBEDO},
    {"passes", no_argument, 0, OPT_PASSES},
    {"pass-sigma", required_argument, 0, OPT_PASS_SIGMA},
    {"threads", required_argument, 0, 'j'},
    {"layer", required_argument, 0, OPT_LAYER},
    {"color", required_argument, 0, OPT_COLOR},
    {"colour", required_argument, 0, OPT_COLOR},
    {"normal", required_argument, 0, OPT_NORMAL},
    {"position", required_argument, 0, OPT_POSITION},
    {"albedo", required_argument, 0, OPT_ALBEDO},
    {"normal-file", required_argument, 0, OPT_NORMAL_FILE},
    {"position-file", required_argument, 0, OPT_POSITION_FILE},
    {"albedo-file", required_argument, 0, OPT_ALBEDO_FILE},
    {"list", no_argument, 0, OPT_LIST},
    {"output", required_argument, 0, 'o'},
    {"compression", required_argument, 0, OPT_COMPRESSION},
    {"zip-level", required_argument, 0, OPT_ZIP_LEVEL},
    {"half", no_argument, 0, OPT_HALF},
    {"only-color", no_argument, 0, OPT_ONLY_COLOR},
    {"only-colour", no_argument, 0, OPT_ONLY_COLOR},
    {"max-memory", required_argument, 0, OPT_MAX_MEMORY},
    {"verbose", no_argument, 0, 'v'},
    {"quiet", no_argument, 0, 'q'},
    {"json", no_argument, 0, OPT_JSON},
    {"frames", required_argument, 0, OPT_FRAMES},
    {"missing", required_argument, 0, OPT_MISSING},
    {"skip-existing", no_argument, 0, OPT_SKIP_EXISTING},
    {"shard", required_argument, 0, OPT_SHARD},
    {"shard-mode", required_argument, 0, OPT_SHARD_MODE},
    {"pipeline-depth", required_argument, 0, OPT_PIPELINE_DEPTH},
    {"preview", required_argument, 0, OPT_PREVIEW},
    {"preview-compare", no_argument, 0, OPT_PREVIEW_COMPARE},
    {"ocio", required_argument, 0, OPT_OCIO},
    {"display", required_argument, 0, OPT_DISPLAY},
    {"view", required_argument, 0, OPT_VIEW},
    {"colorspace", required_argument, 0, OPT_COLORSPACE},
    {"colourspace", required_argument, 0, OPT_COLORSPACE},
    /* Open Image Denoise's oidnDenoise spellings (eawdenoise(1), OIDN COMPATIBILITY). */
    {"hdr", required_argument, 0, OPT_HDR},
    {"ldr", required_argument, 0, OPT_LDR},
    {"alb", required_argument, 0, OPT_ALBEDO_FILE},
    {"nrm", required_argument, 0, OPT_NORMAL_FILE},
    {"help", no_argument, 0, 'h'},
    {"version", no_argument, 0, 'V'},
    {0, 0, 0, 0}};

static void print_verbose(const eaw_denoise_opts *o, const eaw_denoise_stats *st)
{
    fprintf(stderr, PROG ": %s: %dx%d, layer \"%s\"\n", o->input, st->width, st->height,
            st->map.layer);
    for (int k = 0; k < EAW_AOV_COUNT; k++) {
        if (!st->map_names[k][0][0]) continue;
        fprintf(stderr, "  %-9s %s", eaw_aov_kind_name((eaw_aov_kind)k), st->map_names[k][0]);
        for (int i = 1; i < 3 && st->map_names[k][i][0]; i++)
            fprintf(stderr, ", %s", st->map_names[k][i]);
        if (st->map_file[k] != o->input) fprintf(stderr, "  (from %s)", st->map_file[k]);
        fputc('\n', stderr);
    }
    fprintf(stderr,
            "  params    mode %s, %d levels, sigma colour %g, normal %g, position %g, isa %s, "
            "colour distance %s\n",
            o->params.mode == EAW_MODE_LITERAL ? "literal" : "auto", o->params.levels,
            st->report.sigma_color, st->report.sigma_normal, st->report.sigma_position,
            eaw_isa_name(st->report.isa_used),
            o->params.color_distance == EAW_COLOR_DISTANCE_LOG ? "log" : "linear");
    if (o->params.mode == EAW_MODE_AUTO) {
        static const char *const vs[] = {"none", "variance AOV", "local moments", "tile MAD"};
        const eaw_report *r = &st->report;
        fprintf(stderr,
                "  auto      %d levels run, sigma luminance %g, normal %g, position %g (footprint "
                "%g), variance from %s, %lld pixels clamped as fireflies\n  skipped   %lld "
                "background and "
                "%lld noise-free pixels, %lld of %lld row tiles, terms 0x%x (1 normal, 2 "
                "position, 4 albedo), the outer taps of %d levels\n",
                r->levels_run, r->sigma_luminance, r->sigma_normal, r->sigma_position,
                r->position_footprint, vs[r->variance_source & 3], r->pixels_clamped,
                r->pixels_background, r->pixels_noise_free, r->tiles_skipped, r->tiles_total,
                r->terms_skipped, r->levels_inner);
    }
    eaw_passes_print(stderr, &st->passes);
    if (st->report.nonfinite_in)
        fprintf(stderr, "  non-finite colour samples in the input: %lld\n",
                st->report.nonfinite_in);
    fprintf(stderr, "  time      read %.3f s, filter %.3f s, write %.3f s, total %.3f s\n",
            st->t_read, st->t_filter, st->t_write, st->t_total);
}

/* The parsed command line. */
typedef struct cli {
    eaw_denoise_opts o;
    int verbose, quiet, json, list;
    const char *frames; /* --frames, checked here, expanded by sequence.c */
    int missing_skip, skip_existing, shard_given, shard_auto, shard_k, shard_n, shard_block;
    int depth;
} cli;

/* Parses argv into *out (a function of its own so that tests/fuzz can drive it without main);
 * returns -1 to go on, else the exit status main returns. */
static int parse_args(int argc, char **argv, cli *out)
{
    eaw_denoise_opts o;
    eaw_denoise_opts_default(&o);
    /* The CLI's default is auto mode (issue 6); the library's eaw_params_default stays literal,
     * so a program built against libeaw keeps the seed's formula unless it asks. */
    o.params.mode = EAW_MODE_AUTO;
    int verbose = 0, quiet = 0, json = 0, list = 0, pass_sigma_given = 0, mode_given = 0;
    const char *seq_only = NULL; /* the last option given that only a sequence uses */
    /* The first option given that belongs to one mode only, to refuse it in the other. */
    const char *literal_opt = NULL, *auto_opt = NULL;
    int no_skip_given = 0, zip_level_given = 0;
    const char *output = NULL, *oidn_input = NULL; /* --hdr/--ldr FILE */
    memset(out, 0, sizeof *out);
    out->shard_n = 1;
    out->depth = 3;
    char err[1024];

    opterr = 0;
    optind = 0; /* glibc: 0 re-initialises getopt, so repeated calls parse afresh */
    int c;
    while ((c = getopt_long(argc, argv, ":l:j:o:vqhV", long_opts, NULL)) != -1) {
        const char *optname = argv[optind - 1];
        switch (c) {
        case 'l':
            if (strcmp(optarg, "auto") == 0) {
                if (!auto_opt) auto_opt = "--levels auto";
                o.params.levels_auto = 1;
                o.params.levels = 8; /* the most --levels auto runs */
                break;
            }
            if (!parse_int("--levels", optarg, 1, 30, &o.params.levels)) return EXIT_USAGE;
            o.params.levels_auto = 0;
            break;
        case OPT_SIGMA_L:
            if (!auto_opt) auto_opt = "--sigma-luminance";
            if (!parse_sigma("--sigma-luminance", optarg, &o.params.sigma_luminance))
                return EXIT_USAGE;
            break;
        case OPT_AUTO_SIGMA_N:
            if (!auto_opt) auto_opt = "--auto-sigma-normal";
            if (!parse_sigma("--auto-sigma-normal", optarg, &o.params.auto_sigma_normal))
                return EXIT_USAGE;
            break;
        case OPT_POS_SCALE:
            if (!auto_opt) auto_opt = "--position-scale";
            if (!parse_sigma("--position-scale", optarg, &o.params.position_scale))
                return EXIT_USAGE;
            break;
        case OPT_VAR_EST:
            if (!auto_opt) auto_opt = "--variance-estimator";
            if (strcmp(optarg, "moments") == 0)
                o.params.variance_estimator = 1;
            else if (strcmp(optarg, "mad") == 0)
                o.params.variance_estimator = 2;
            else
                return usage_error("--variance-estimator: '%s' is neither 'moments' nor 'mad'%s",
                                   optarg, abbrev_note(argv, "--variance-estimator"));
            break;
        case OPT_NO_SKIP:
            o.params.no_skip = 1;
            no_skip_given = 1;
            break;
        case OPT_FORCE_ALBEDO:
            if (!auto_opt) auto_opt = "--force-albedo";
            o.params.force_albedo = 1;
            break;
        case OPT_PASSES:
            o.passes = 1;
            break;
        case OPT_PASS_SIGMA:
            if (eaw_pass_sigma_parse(optarg, o.pass_sigma, err, sizeof err) != EAW_OK) {
                fprintf(stderr, PROG ": %s; see '" PROG " --help'\n", err);
                return EXIT_USAGE;
            }
            pass_sigma_given = 1;
            break;
        case 'j':
            if (!parse_int("--threads", optarg, 1, 1024, &o.params.threads)) return EXIT_USAGE;
            o.wopts.threads = o.params.threads;
            break;
        case OPT_SIGMA_C:
            if (!literal_opt) literal_opt = "--sigma-color";
            if (!parse_sigma("--sigma-color", optarg, &o.params.sigma_color)) return EXIT_USAGE;
            break;
        case OPT_COLOR_DISTANCE:
            if (!literal_opt) literal_opt = "--color-distance";
            if (strcmp(optarg, "linear") == 0)
                o.params.color_distance = EAW_COLOR_DISTANCE_LINEAR;
            else if (strcmp(optarg, "log") == 0)
                o.params.color_distance = EAW_COLOR_DISTANCE_LOG;
            else
                return usage_error("--color-distance: '%s' is neither 'linear' nor 'log'%s", optarg,
                                   abbrev_note(argv, "--color-distance"));
            break;
        case OPT_SIGMA_N:
            if (!literal_opt) literal_opt = "--sigma-normal";
            if (!parse_sigma("--sigma-normal", optarg, &o.params.sigma_normal)) return EXIT_USAGE;
            break;
        case OPT_SIGMA_P:
            if (!literal_opt) literal_opt = "--sigma-position";
            if (!parse_sigma("--sigma-position", optarg, &o.params.sigma_position))
                return EXIT_USAGE;
            break;
        case OPT_MODE:
            mode_given = 1;
            if (strcmp(optarg, "literal") == 0)
                o.params.mode = EAW_MODE_LITERAL;
            else if (strcmp(optarg, "auto") == 0)
                o.params.mode = EAW_MODE_AUTO;
            else
                return usage_error("--mode: unknown mode '%s'%s (known: literal, auto)", optarg,
                                   abbrev_note(argv, "--mode"));
            break;
        case OPT_ISA:
            if (!parse_isa(optarg, &o.params.isa))
                return usage_error("--isa: unknown instruction set '%s'%s (known: auto, "
                                   "reference, scalar, avx2, avx512)",
                                   optarg, abbrev_note(argv, "--isa"));
            break;
        case OPT_LAYER:
            o.ov.layer = optarg;
            break;
        case OPT_COLOR:
            o.ov.pass[EAW_AOV_COLOR] = optarg;
            break;
        case OPT_NORMAL:
            o.ov.pass[EAW_AOV_NORMAL] = optarg;
            break;
        case OPT_POSITION:
            o.ov.pass[EAW_AOV_POSITION] = optarg;
            break;
        case OPT_ALBEDO:
            o.ov.pass[EAW_AOV_ALBEDO] = optarg;
            break;
        case OPT_NORMAL_FILE:
            o.aov_file[EAW_AOV_NORMAL] = optarg;
            break;
        case OPT_POSITION_FILE:
            o.aov_file[EAW_AOV_POSITION] = optarg;
            break;
        case OPT_ALBEDO_FILE:
            o.aov_file[EAW_AOV_ALBEDO] = optarg;
            break;
        case OPT_LIST:
            list = 1;
            break;
        case 'o':
            output = optarg;
            break;
        case OPT_COMPRESSION:
            if (!parse_compression(optarg, &o.wopts.compression))
                return usage_error("--compression: unknown compression '%s'%s (known: none, rle, "
                                   "zips, zip, piz, pxr24, b44, b44a)",
                                   optarg, abbrev_note(argv, "--compression"));
            /* Refused here, not file by file at write time (every frame of a sequence). */
            if (o.wopts.compression == COMP_DWAA || o.wopts.compression == COMP_DWAB)
                return usage_error("--compression %s: %s compression cannot be written by "
                                   "OpenEXRCore 3.1; use zip or piz",
                                   optarg, o.wopts.compression == COMP_DWAA ? "DWAA" : "DWAB");
            break;
        case OPT_ZIP_LEVEL:
            if (!parse_int("--zip-level", optarg, 1, 9, &o.wopts.zip_level)) return EXIT_USAGE;
            zip_level_given = 1;
            break;
        case OPT_HALF:
            o.half = 1;
            break;
        case OPT_ONLY_COLOR:
            o.only_color = 1;
            break;
        case OPT_MAX_MEMORY:
            if (!parse_size("--max-memory", optarg, &o.max_memory)) return EXIT_USAGE;
            break;
        case 'v':
            verbose = 1;
            break;
        case 'q':
            quiet = 1;
            break;
        case OPT_JSON:
            json = 1;
            break;
        case OPT_FRAMES: {
            /* Checked now for a usage error before anything runs; expanded again later. */
            eaw_frames f;
            eaw_result r = eaw_frames_parse(optarg, &f, err, sizeof err);
            if (r != EAW_OK) {
                fprintf(stderr, PROG ": %s; see '" PROG " --help'\n", err);
                return EXIT_USAGE;
            }
            eaw_frames_free(&f);
            out->frames = optarg;
            break;
        }
        case OPT_MISSING:
            seq_only = "--missing";
            if (strcmp(optarg, "error") == 0)
                out->missing_skip = 0;
            else if (strcmp(optarg, "skip") == 0)
                out->missing_skip = 1;
            else
                return usage_error("--missing: '%s' is neither 'error' nor 'skip'%s", optarg,
                                   abbrev_note(argv, "--missing"));
            break;
        case OPT_SKIP_EXISTING:
            out->skip_existing = 1;
            break;
        case OPT_SHARD:
            out->shard_given = 1;
            out->shard_auto = strcmp(optarg, "auto") == 0;
            if (!out->shard_auto &&
                eaw_shard_parse(optarg, &out->shard_k, &out->shard_n, err, sizeof err) != EAW_OK) {
                fprintf(stderr, PROG ": %s; see '" PROG " --help'\n", err);
                return EXIT_USAGE;
            }
            break;
        case OPT_SHARD_MODE:
            seq_only = "--shard-mode";
            if (strcmp(optarg, "roundrobin") == 0 || strcmp(optarg, "round-robin") == 0)
                out->shard_block = 0;
            else if (strcmp(optarg, "block") == 0)
                out->shard_block = 1;
            else
                return usage_error("--shard-mode: '%s' is neither 'roundrobin' nor 'block'%s",
                                   optarg, abbrev_note(argv, "--shard-mode"));
            break;
        case OPT_PIPELINE_DEPTH:
            seq_only = "--pipeline-depth";
            if (!parse_int("--pipeline-depth", optarg, 1, 8, &out->depth)) return EXIT_USAGE;
            break;
        case OPT_PREVIEW:
            o.preview = optarg;
            break;
        case OPT_PREVIEW_COMPARE:
            o.preview_compare = 1;
            break;
        case OPT_OCIO:
            o.ocio = optarg;
            break;
        case OPT_DISPLAY:
            o.display = optarg;
            break;
        case OPT_VIEW:
            o.view = optarg;
            break;
        case OPT_COLORSPACE:
            o.colorspace = optarg;
            break;
        case OPT_HDR:
        case OPT_LDR:
            if (oidn_input)
                return usage_error("one input at a time; '%s' is extra ('%s' came first)", optarg,
                                   oidn_input);
            oidn_input = optarg;
            if (c == OPT_LDR && !o.colorspace) o.colorspace = "sRGB";
            break;
        case 'h':
            usage(stdout);
            return EXIT_OK;
        case 'V':
            printf(PROG " %s\n", eaw_version());
            return EXIT_OK;
        case ':':
            return usage_error("option '%s' needs a value%s", optname, "");
        default:
            return usage_error("unknown option '%s'%s", optname, "");
        }
    }
    int nin = argc - optind + (oidn_input != NULL);
    if (nin == 0) return usage_error("no input file%s%s", "", "");
    if (nin > 1)
        return usage_error("one input at a time; '%s' is extra%s",
                           argv[oidn_input ? optind : optind + 1], "");
    o.input = oidn_input ? oidn_input : argv[optind];
    if (literal_opt && o.params.mode != EAW_MODE_LITERAL)
        return usage_error(mode_given ? "%s is a literal-mode option: it needs --mode literal%s"
                                      : "%s is a literal-mode option: add --mode literal (auto, "
                                        "the default, chooses its own sigmas%s)",
                           literal_opt, mode_given ? "" : "; see --sigma-luminance");
    if (auto_opt && o.params.mode != EAW_MODE_AUTO)
        return usage_error("%s is an auto-mode option: it does nothing with --mode literal%s",
                           auto_opt, "");
    /* Auto mode's skips and --passes' empty-pass skip: literal mode alone has none to turn off. */
    if (no_skip_given && o.params.mode != EAW_MODE_AUTO && !o.passes)
        return usage_error("--no-skip does nothing with --mode literal (it turns off auto mode's "
                           "skips, and with --passes the skip of empty passes)%s%s",
                           "", "");
    /* Options that would do nothing: said, not ignored (as for the modes' options). */
    if (zip_level_given && o.wopts.compression != COMP_ZIP && o.wopts.compression != COMP_ZIPS)
        return usage_error("--zip-level applies to zip and zips compression only; drop it or add "
                           "--compression zip%s%s",
                           "", "");
    if ((o.display || o.view) && !o.preview)
        return usage_error("%s sets the preview's display transform: it needs --preview "
                           "FILE.png%s",
                           o.display ? "--display" : "--view", "");
    if (list && json)
        return usage_error("--list prints the channel mapping as text; drop --json%s%s", "", "");
    if (pass_sigma_given && !o.passes)
        return usage_error("--pass-sigma needs --passes%s%s", "", "");
    if (o.preview_compare && !o.preview)
        return usage_error("--preview-compare needs --preview FILE.png%s%s", "", "");
    /* A pattern's extension is its files' (a sequence would fail every frame on it). */
    if (output && eaw_image_format_of(output) == EAW_FMT_UNKNOWN)
        return usage_error("'%s': unknown output format; name it .exr, .pfm, .hdr, .tif, .tiff "
                           "or .png%s",
                           output, "");
    if (!list && !output) return usage_error("no output: give -o OUTPUT.exr%s%s", "", "");
    if (list && output) return usage_error("--list writes nothing; drop -o %s%s", output, "");
    o.output = list ? NULL : output;
    if (list) o.list_out = stdout;
    if (eaw_sequence_wanted(o.input, out->frames)) {
        if (list)
            return usage_error("--list takes one file, not the sequence '%s'; give one frame's "
                               "file%s",
                               o.input, "");
    } else if (out->shard_given) {
        return usage_error("--shard needs a sequence: a frame number in '%s' (####) or "
                           "--frames%s",
                           o.input, "");
    } else if (seq_only) {
        /* Options that would do nothing are usage errors (as --zip-level without zip). */
        return usage_error("%s applies to sequences: '%s' has no frame number (####); drop it",
                           seq_only, o.input);
    } else if (!list && eaw_pattern_has_token(output)) {
        /* One input, a pattern output: the file would be named '####' literally. */
        return usage_error("the output '%s' has a frame number but the input '%s' has none; "
                           "give a pattern input (f_####.exr) or a plain output",
                           output, o.input);
    } else if (!list && o.preview && eaw_pattern_has_token(o.preview)) {
        return usage_error("the preview '%s' has a frame number but the input '%s' has none",
                           o.preview, o.input);
    }
    out->o = o;
    out->verbose = verbose;
    out->quiet = quiet;
    out->json = json;
    out->list = list;
    return -1;
}

/* A report that stdout did not take (a full disk, a closed pipe's reader gone without SIGPIPE)
 * fails the run: a script reading --json would otherwise take silence for success. */
static int report_flushed(int rc)
{
    if (fflush(stdout) == 0 && !ferror(stdout)) return rc;
    fprintf(stderr, PROG ": stdout: could not write the report: %s\n", strerror(errno));
    return rc == EXIT_OK ? EXIT_FAILED : rc;
}

/* The failure object of a run that fails once its options are accepted (eawdenoise(1), --json). */
static void json_failed(const char *input, const char *output, const char *file, const char *msg)
{
    fputs("{\"status\": \"failed\", \"input\": ", stdout);
    eaw_json_str(stdout, input);
    fputs(", \"output\": ", stdout);
    eaw_json_str(stdout, output);
    fputs(", \"file\": ", stdout);
    eaw_json_str(stdout, file);
    fputs(", \"error\": ", stdout);
    eaw_json_str(stdout, msg);
    fputs("}\n", stdout);
}

#ifndef EAW_CLI_NO_MAIN
static int run_sequence(const cli *a)
{
    /* Without --frames each shard splits the files present when it starts: shards started
     * while frames are still arriving split different lists (frames missed or done twice). */
    if (a->shard_given && !a->frames && !a->quiet)
        fprintf(stderr, PROG ": warning: --shard without --frames splits the frames found at "
                             "start; give --frames so that every shard splits the same list\n");
    eaw_seq_opts so;
    eaw_seq_opts_default(&so);
    so.frame = a->o;
    so.frames = a->frames;
    so.shard_k = a->shard_k;
    so.shard_n = a->shard_n;
    so.shard_auto = a->shard_auto;
    so.shard_block = a->shard_block;
    so.missing_skip = a->missing_skip;
    so.skip_existing = a->skip_existing;
    so.depth = a->depth;
    so.json = a->json;
    so.verbose = a->verbose;
    so.quiet = a->quiet;
    so.progress = isatty(STDERR_FILENO);
    eaw_seq_summary sum;
    char err[2048];
    eaw_result r = eaw_sequence_run(&so, &sum, err, sizeof err);
    if (r != EAW_OK) {
        if (r == EAW_ERR_ARG) {
            fprintf(stderr, PROG ": %s; see '" PROG " --help'\n", err);
            return EXIT_USAGE;
        }
        const char *msg = err[0] ? err : eaw_result_string(r);
        fprintf(stderr, PROG ": %s\n", msg);
        /* Failed before any frame (no input matches, a directory that cannot be read): the
         * patterns stand for the files. */
        if (a->json) json_failed(a->o.input, a->o.output, a->o.input, msg);
        return a->json ? report_flushed(EXIT_FAILED) : EXIT_FAILED;
    }
    int rc = sum.signal ? 128 + sum.signal : sum.failed || sum.abandoned ? EXIT_FAILED : EXIT_OK;
    return a->json ? report_flushed(rc) : rc;
}

int main(int argc, char **argv)
{
    cli a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    if (eaw_sequence_wanted(a.o.input, a.frames)) return run_sequence(&a);
    eaw_denoise_opts o = a.o;
    int verbose = a.verbose, quiet = a.quiet, json = a.json, list = a.list;

    if (!list && a.skip_existing && access(o.output, F_OK) == 0) {
        struct stat sb;
        if (stat(o.output, &sb) == 0 && S_ISREG(sb.st_mode)) {
            if (!quiet) fprintf(stderr, PROG ": %s exists; skipped (--skip-existing)\n", o.output);
            if (!json) return EXIT_OK;
            /* As a sequence reports a skipped frame. */
            fputs("{\"status\": \"skipped\", \"input\": ", stdout);
            eaw_json_str(stdout, o.input);
            fputs(", \"output\": ", stdout);
            eaw_json_str(stdout, o.output);
            fputs("}\n", stdout);
            return report_flushed(EXIT_OK);
        }
    }
    /* Leftovers of a killed run into this output go; a signal now leaves none of ours. */
    if (!list) eaw_tmp_guard(o.output, quiet ? NULL : stderr);
    if (!list && o.preview) eaw_tmp_guard(o.preview, quiet ? NULL : stderr);

    eaw_denoise_stats st;
    char err[2048];
    const char *errfile = o.input;
    eaw_result r = eaw_denoise_file(&o, &st, err, sizeof err, &errfile);
    if (r != EAW_OK) {
        const char *msg = err[0] ? err : eaw_result_string(r);
        fprintf(stderr, PROG ": %s: %s\n", errfile, msg);
        /* A script reading --json gets an object either way (as a sequence's failed frame). */
        if (json && !list && r != EAW_ERR_ARG) {
            json_failed(o.input, o.output, errfile, msg);
            return report_flushed(EXIT_FAILED);
        }
        return r == EAW_ERR_ARG ? EXIT_USAGE : EXIT_FAILED;
    }
    if (list) return report_flushed(EXIT_OK);
    if (!quiet) eaw_denoise_warn(stderr, &o, &st);
    if (verbose && !quiet) print_verbose(&o, &st);
    if (json) eaw_denoise_json(stdout, &o, &st);
    if (!quiet && !verbose && isatty(STDERR_FILENO))
        fprintf(stderr, PROG ": %s -> %s (%dx%d, %d levels, %.2f s)\n", o.input, o.output, st.width,
                st.height, o.params.levels, st.t_total);
    return json ? report_flushed(EXIT_OK) : EXIT_OK;
}
#endif
