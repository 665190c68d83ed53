/* testfds.h: the unit tests' count of this process's open file descriptors. */
#ifndef EAW_TEST_FDS_H
#define EAW_TEST_FDS_H

#include <dirent.h>

/* Open file descriptors of this process (-1 when /proc cannot tell); includes ".", "..", and the
 * directory's own descriptor, alike in every call. */
static inline int count_fds(void)
{
    DIR *d = opendir("/proc/self/fd");
    if (!d) return -1;
    int n = 0;
    while (readdir(d))
        n++;
    closedir(d);
    return n;
}

#endif
