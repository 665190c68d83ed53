/* eaw.c: result strings, version, ISA names and parameter defaults of libeaw. */
#include "eaw.h"

#include <string.h>

const char *eaw_result_string(eaw_result r)
{
    switch (r) {
    case EAW_OK:
        return "success";
    case EAW_ERR_NOMEM:
        return "out of memory";
    case EAW_ERR_ARG:
        return "invalid argument";
    case EAW_ERR_IO:
        return "input/output error";
    case EAW_ERR_FORMAT:
        return "not a valid OpenEXR file";
    case EAW_ERR_UNSUPPORTED:
        return "unsupported content";
    case EAW_ERR_CHANNELS:
        return "channels missing or ambiguous";
    case EAW_ERR_SIZE:
        return "sizes do not match";
    case EAW_ERR_LIMIT:
        return "exceeds the memory limit";
    case EAW_ERR_INTERRUPTED:
        return "interrupted";
    case EAW_ERR_ISA:
        return "instruction set not supported by this CPU";
    }
    return "unknown error";
}

const char *eaw_version(void)
{
    return EAW_VERSION_STRING;
}

const char *eaw_isa_name(eaw_isa isa)
{
    switch (isa) {
    case EAW_ISA_AUTO:
        return "auto";
    case EAW_ISA_REFERENCE:
        return "reference";
    case EAW_ISA_SCALAR:
        return "scalar";
    case EAW_ISA_AVX2:
        return "avx2";
    case EAW_ISA_AVX512:
        return "avx512";
    }
    return "unknown";
}

void eaw_params_default(eaw_params *p)
{
    memset(p, 0, sizeof *p); /* every field added later starts at 0, its default */
    p->levels = 5;
    p->sigma_color = 1.0f;
    p->sigma_normal = 0.1f;
    p->sigma_position = 1.0f;
    p->mode = EAW_MODE_LITERAL;
    p->isa = EAW_ISA_AUTO;
    p->threads = 0;
    p->levels_auto = 0;
    p->sigma_luminance = 0;
    p->auto_sigma_normal = 0;
    p->position_scale = 0;
    p->variance_estimator = 0;
    p->no_skip = 0;
    p->force_albedo = 0;
    p->all_taps = 0;
    p->color_distance = EAW_COLOR_DISTANCE_LINEAR;
}
