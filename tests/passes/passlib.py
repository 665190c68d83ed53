# passlib.py: Blender light-pass EXRs for the --passes tests, written and read by OpenImageIO
# (not our writer), and Blender's recombination formula written out independently of passes.c.
# Usage: /usr/bin/python3 passlib.py COMMAND ARGS (see the commands at the bottom).
import sys

import numpy as np
import OpenImageIO as oiio

L = "ViewLayer."
GROUPS = {"Diff": "DiffCol", "Gloss": "GlossCol", "Trans": "TransCol"}


def load(path):
    b = oiio.ImageBuf(path)
    assert not b.has_error, b.geterror()
    px = b.get_pixels(oiio.FLOAT)
    return {n: px[:, :, i].astype(np.float32) for i, n in enumerate(b.spec().channelnames)}


def rgb(d, p):
    if L + p + ".R" not in d:
        return None
    return np.stack([d[L + p + "." + c] for c in "RGB"])


def blender_combined(d):
    """Blender's compositor: sum over groups of Col*(Dir+Ind), plus the volume light (which has
    no Col), Emit and Env."""
    h, w = next(iter(d.values())).shape
    s = np.zeros((3, h, w), np.float64)
    for g, col in GROUPS.items():
        c = rgb(d, col)
        light = [rgb(d, g + k) for k in ("Dir", "Ind")]
        if c is None:
            continue
        for x in light:
            if x is not None:
                s += c.astype(np.float64) * x
    for p in ("VolumeDir", "VolumeInd", "Emit", "Env"):
        x = rgb(d, p)
        if x is not None:
            s += x
    return s


def write(path, d, half=()):
    names = sorted(d)  # EXR order; OIIO keeps what we give
    h, w = d[names[0]].shape
    spec = oiio.ImageSpec(w, h, len(names), oiio.FLOAT)
    spec.channelnames = tuple(names)
    spec.attribute("compression", "zip")
    o = oiio.ImageOutput.create(path)
    assert o.open(path, spec), oiio.geterror()
    assert o.write_image(np.stack([d[n] for n in names], axis=2).astype(np.float32)), o.geterror()
    o.close()


def synth(path, drop=(), gloss_ind_zero=True):
    """A 48x32 frame: checker-textured Col passes, constant light passes over the geometry,
    sky (Col 0, passes 0, Env) in the top rows, an emitter patch; Combined by the formula."""
    w, h = 48, 32
    y, x = np.mgrid[0:h, 0:w]
    sky = y < 8
    geo = ~sky
    chk = ((x // 4 + y // 4) % 2).astype(np.float32)
    d = {}

    def put(p, v):
        for i, c in enumerate("RGB"):
            d[L + p + "." + c] = np.ascontiguousarray(v[i], np.float32)

    tex = {"DiffCol": (0.8, 0.5, 0.2), "GlossCol": (0.3, 0.3, 0.3), "TransCol": (0.1, 0.6, 0.9)}
    for k, (r, g, b) in tex.items():
        base = np.stack([np.full((h, w), v, np.float32) for v in (r, g, b)])
        put(k, base * (0.25 + 0.75 * chk) * geo)
    const = {"DiffDir": (2.0, 1.8, 1.5), "DiffInd": (0.4, 0.3, 0.2), "GlossDir": (0.9, 0.9, 1.0),
             "GlossInd": (0.05, 0.04, 0.03), "TransDir": (0.6, 0.7, 0.8), "TransInd": (0.2, 0.2, 0.1)}
    for k, v in const.items():
        if k == "GlossInd" and gloss_ind_zero:
            v = (0.0, 0.0, 0.0)
        put(k, np.stack([np.full((h, w), c, np.float32) for c in v]) * geo)
    emit = np.zeros((3, h, w), np.float32)
    emit[:, 20:24, 30:36] = 5.0
    put("Emit", emit)
    put("Env", np.stack([np.full((h, w), c, np.float32) for c in (0.3, 0.4, 0.6)]) * sky)
    # Guides: a floor (normal +z, positions on a grid), sky with Blender 3.4's zeros.
    nz = np.float32(1.0) * geo
    put("Normal", np.stack([np.zeros((h, w), np.float32), np.zeros((h, w), np.float32), nz]))
    put("Position", np.stack([x * 0.1 * geo, y * 0.1 * geo, np.zeros((h, w))]).astype(np.float32))
    d[L + "Depth.Z"] = np.where(geo, 5.0 + 0.01 * y, 1e10).astype(np.float32)
    comb = blender_combined(d).astype(np.float32)
    put("Combined", comb)
    d[L + "Combined.A"] = np.where(geo, 1.0, 0.75).astype(np.float32)
    for p in drop:
        for c in "RGB":
            d.pop(L + p + "." + c, None)
    write(path, d)


def zero_pass(src, dst, p):
    """The fixture with pass p set to 0 and Combined adjusted so it still closes."""
    d = load(src)
    g = p[:-3]
    c = rgb(d, GROUPS[g])
    comb = rgb(d, "Combined").astype(np.float64) - c * rgb(d, p)
    for i, ch in enumerate("RGB"):
        d[L + "Combined." + ch] = comb[i].astype(np.float32)
        d[L + p + "." + ch] = np.zeros_like(d[L + p + "." + ch])
    write(dst, d)


def closure(path, tol):
    """Blender's own passes recombine to its Combined: max |C - S| <= tol * max(|C|, 1e-3)."""
    d = load(path)
    c = rgb(d, "Combined").astype(np.float64)
    s = blender_combined(d)
    rel = np.abs(c - s) / np.maximum(np.abs(c), 1e-3)
    print(f"{path}: max relative |Combined - formula| = {rel.max():.3g}")
    return rel.max() <= tol


def compare(a, b, tol, channels):
    """Channels (Pass or Pass.C, prefixed by the layer) of a and b agree within tol relative."""
    da, db = load(a), load(b)
    worst = 0.0
    for ch in channels:
        names = [n for n in da if n == L + ch or n.startswith(L + ch + ".")]
        assert names, f"{ch} not in {a}"
        for n in names:
            assert n in db, f"{n} not in {b}"
            x, y = da[n].astype(np.float64), db[n].astype(np.float64)
            e = np.abs(x - y) / np.maximum(np.abs(x), 1e-3)
            worst = max(worst, float(e.max()))
    print(f"{a} vs {b} on {','.join(channels)}: max relative difference {worst:.3g}")
    return worst <= tol


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "synth":  # OUT [drop=P,P] [glossind=zero|const]
        opts = dict(a.split("=", 1) for a in args[1:])
        drop = tuple(filter(None, opts.get("drop", "").split(",")))
        synth(args[0], drop=drop, gloss_ind_zero=opts.get("glossind", "zero") == "zero")
        return 0
    if cmd == "zero":  # SRC DST PASS
        zero_pass(*args)
        return 0
    if cmd == "closure":  # FILE TOL
        return 0 if closure(args[0], float(args[1])) else 1
    if cmd == "compare":  # A B TOL CH[,CH...]
        return 0 if compare(args[0], args[1], float(args[2]), args[3].split(",")) else 1
    raise SystemExit(f"unknown command {cmd}")


if __name__ == "__main__":
    sys.exit(main())
