/* rng.h: the tracer's counter-seeded PCG32 generator, one independent stream per pixel sample. */
#ifndef EAW_TR_RNG_H
#define EAW_TR_RNG_H

#include <stdint.h>

typedef struct eaw_tr_rng {
    uint64_t state, inc;
} eaw_tr_rng;

/* SplitMix64 finaliser (Steele et al. 2014): decorrelates nearby counters. */
static inline uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* PCG-XSH-RR 32 (O'Neill 2014). */
static inline uint32_t rng_u32(eaw_tr_rng *r)
{
    uint64_t old = r->state;
    r->state = old * 6364136223846793005ULL + r->inc;
    uint32_t xs = (uint32_t)(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = (uint32_t)(old >> 59u);
    return (xs >> rot) | (xs << ((-rot) & 31));
}

/* Uniform in [0, 1): 24 random mantissa bits, so 1.0f is never returned. */
static inline float rng_f(eaw_tr_rng *r)
{
    return (float)(rng_u32(r) >> 8) * 0x1p-24f;
}

/* The stream of one sample depends only on (seed, pixel, sample index), never on which thread
 * renders it or in which order: this is what makes the output independent of the thread count. */
static inline eaw_tr_rng rng_for(uint64_t seed, uint32_t x, uint32_t y, uint32_t sample)
{
    eaw_tr_rng r;
    uint64_t k = mix64(seed + 0x9e3779b97f4a7c15ULL);
    k = mix64(k ^ (((uint64_t)y << 32) | x));
    r.state = mix64(k ^ (uint64_t)sample);
    r.inc = (mix64(k + sample + 1) << 1) | 1u;
    rng_u32(&r);
    return r;
}

#endif
