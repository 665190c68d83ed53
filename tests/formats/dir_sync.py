# dir_sync.py TARGET TRACE...: exit 0 when, in the strace -ff file of the thread that renames a
# temporary into TARGET (rename, renameat or renameat2, as the architecture has them), the
# temporary was opened as fd A and fsync(A) = 0 before A's close and the rename; and after the
# rename TARGET's directory was opened as fd D and fsync(D) = 0 before D's close. Else exit 1,
# the reason in ./why (test_dir_sync.sh).
import re
import sys

target = sys.argv[1]
d = target.rsplit("/", 1)[0] if "/" in target else "."
why = open("why", "w")
ren = re.compile(r'rename(?:at2?)?\((?:AT_FDCWD, )?"([^"]*)", (?:AT_FDCWD, )?"%s"[^)]*\)\s*= 0$'
                 % re.escape(target))


def opened(line, path):
    """The fd of an open of path on this line, else None."""
    m = re.match(r'open(?:at)?\((?:AT_FDCWD, )?"%s/?", [^)]*\)\s*= (\d+)$' % re.escape(path), line)
    return m.group(1) if m else None


def synced(lines, i, fd):
    """After the open at line i: fsync(fd) = 0 before fd's close."""
    for line in lines[i + 1:]:
        if re.match(r"fsync\(%s\)\s*= 0$" % fd, line):
            return True
        if re.match(r"close\(%s\)" % fd, line):
            return False
    return False


for f in sys.argv[2:]:
    lines = open(f).read().splitlines()
    at = [i for i, line in enumerate(lines) if ren.match(line)]
    if not at:
        continue
    r = at[-1]
    tmp = ren.match(lines[r]).group(1)
    before = lines[:r]
    if not any(synced(before, i, fd) for i, line in enumerate(before)
               for fd in [opened(line, tmp)] if fd):
        why.write("the temporary %s is not fsync'd before its rename" % tmp)
        sys.exit(1)
    if any(synced(lines, i, fd) for i in range(r + 1, len(lines))
           for fd in [opened(lines[i], d)] if fd):
        sys.exit(0)
    why.write("its directory %s is not opened and fsync'd after the rename" % d)
    sys.exit(1)
why.write("no rename into the target")
sys.exit(1)
