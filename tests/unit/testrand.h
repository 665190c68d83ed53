/* testrand.h: the unit tests' xorshift64 uniform deviate in [0, 1), one state per test. */
#ifndef EAW_TEST_RAND_H
#define EAW_TEST_RAND_H

#include <stdint.h>

static inline double test_urand(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return (double)(*s >> 11) / 9007199254740992.0;
}

#endif
