# check_output.py: compares an eawdenoise output with its input through OpenImageIO.
# Usage: check_output.py INPUT OUTPUT COLOR_PREFIX [--only-color] [--half]
# Checks: same channel list (or only colour+alpha), same windows, attributes kept, every
# non-colour channel bit-identical, colour finite and changed but close in mean.
import sys
import subprocess
import numpy as np
import OpenImageIO as oiio

inp, outp, prefix = sys.argv[1:4]
only = "--only-color" in sys.argv
half = "--half" in sys.argv
errors = []


def read(path):
    b = oiio.ImageBuf(path)
    assert not b.has_error, b.geterror()
    return b


bi, bo = read(inp), read(outp)
si, so = bi.spec(), bo.spec()
names_i, names_o = list(si.channelnames), list(so.channelnames)
colour = [prefix + c for c in ("R", "G", "B")]
alpha = prefix + "A"
want = [n for n in names_i if n in colour or n == alpha] if only else names_i
if sorted(names_o) != sorted(want):
    errors.append(f"channels differ: {sorted(set(names_o) ^ set(want))}")
for a in ("x", "y", "width", "height", "full_x", "full_y", "full_width", "full_height"):
    if getattr(si, a) != getattr(so, a):
        errors.append(f"{a}: {getattr(si, a)} -> {getattr(so, a)}")
skip = {"compression", "oiio:subimages", "Date", "openexr:chunkCount", "oiio:ColorSpace"}
for p in si.extra_attribs:
    if p.name in skip or p.name.startswith("openexr:"):
        continue
    q = so.getattribute(p.name)
    if q is None:
        errors.append(f"attribute {p.name} lost")
    elif str(q) != str(p.value):
        errors.append(f"attribute {p.name}: {p.value!r} -> {q!r}")


def exr_types(path):
    """Channel types as OpenEXR's own exrheader reports them (OIIO may widen mixed types)."""
    types = {}
    for line in subprocess.run(["exrheader", path], capture_output=True, text=True).stdout.split("\n"):
        line = line.strip()
        if ", sampling" in line and "-bit" in line:
            name, rest = line.rsplit(", ", 2)[0], line.rsplit(", ", 2)[1]
            types[name] = rest
    return types


ti_all, to_all = exr_types(inp), exr_types(outp)
pi = bi.get_pixels(oiio.FLOAT)
po = bo.get_pixels(oiio.FLOAT)
for n in want:
    a = pi[..., names_i.index(n)]
    b = po[..., names_o.index(n)]
    if n in colour:
        if not np.all(np.isfinite(b)):
            errors.append(f"{n}: non-finite output")
        if np.array_equal(a, b):
            errors.append(f"{n}: colour not denoised (identical to input)")
        if abs(float(a.mean()) - float(b.mean())) > 0.1 * abs(float(a.mean())) + 1e-3:
            errors.append(f"{n}: mean moved {a.mean()} -> {b.mean()}")
        t = to_all.get(n)
        if half and t != "16-bit floating-point":
            errors.append(f"{n}: not half with --half: {t}")
    elif not np.array_equal(a.view(np.uint32), b.view(np.uint32)):
        errors.append(f"{n}: not bit-identical ({np.count_nonzero(a != b)} pixels differ)")
    if n not in colour:
        ti, to = ti_all.get(n), to_all.get(n)
        if ti is None or ti != to:
            errors.append(f"{n}: type {ti} -> {to}")
for e in errors:
    print("FAIL:", e)
print(f"checked {len(want)} channels of {outp}")
sys.exit(1 if errors else 0)
