#!/usr/bin/python3
"""oiio_files.py: EXR test files written by OpenImageIO (a writer we did not write), with OIIO's
own decode dumped as the reference, and checks of files our writer made, read back by OIIO.

  oiio_files.py gen DIR           write DIR/*.exr, DIR/*.ref (raw values) and DIR/*.txt (manifest)
  oiio_files.py bench FILE.exr     a 1920x1080 Blender-style file, 31 noisy float channels, zip
                                  (for tests/exrio/exrbench.c; not used by make test)
  oiio_files.py dump FILE.exr      write FILE.ref and FILE.txt for a file made elsewhere
  oiio_files.py verify SRC,OUT[,half] ...   each OUT (written by eaw) matches SRC as OIIO reads it

Manifest line: part TAB channel TAB f|u TAB width TAB height TAB xmin TAB ymin TAB byte offset.
"""
import os
import sys

import numpy as np
import OpenImageIO as oiio

rng = np.random.default_rng(20100629)


def render_like(h, w, n, scale=1.0):
    """Smooth gradients plus noise plus a few extreme values, like a noisy render pass."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float32)
    out = np.empty((h, w, n), np.float32)
    for c in range(n):
        base = np.sin(x * (0.07 + 0.01 * c)) * np.cos(y * 0.05) * 0.5 + 0.5
        noise = rng.standard_normal((h, w)).astype(np.float32) * 0.2
        out[:, :, c] = (base + noise) * scale
    out[0, 0, :] = 65000.0 * scale  # near half max
    out[0, 1, :] = -1e-6  # half subnormal range
    return out


def spec_for(w, h, names, formats, compression, x=0, y=0, full=None, tile=None, name=None):
    s = oiio.ImageSpec(w, h, len(names), oiio.FLOAT)
    s.channelnames = tuple(names)
    s.channelformats = tuple(oiio.TypeDesc(f) for f in formats)
    s.x, s.y = x, y
    if full:
        s.full_x, s.full_y, s.full_width, s.full_height = full
    else:
        s.full_x, s.full_y, s.full_width, s.full_height = x, y, w, h
    if tile:
        s.tile_width, s.tile_height = tile
    s.attribute("compression", compression)
    if name:
        s.attribute("oiio:subimagename", name)
    return s


def add_header_attrs(s):
    s.attribute("worldToCamera", oiio.TypeDesc("matrix"),
                tuple(float(i) * 0.25 - 1.0 for i in range(16)))
    s.attribute("chromaticities", oiio.TypeDesc("float[8]"),
                (0.64, 0.33, 0.30, 0.60, 0.15, 0.06, 0.3127, 0.3290))
    s.attribute("PixelAspectRatio", 1.25)
    s.attribute("cycles.ViewLayer.samples", "64")
    s.attribute("eaw.test.float", 0.5)


def write_file(path, subs, mip_levels=0):
    """subs: list of (spec, float32 array h x w x n). Uint parts get uint32 arrays."""
    out = oiio.ImageOutput.create(path)
    specs = [s for s, _ in subs]
    ok = out.open(path, specs) if len(specs) > 1 else out.open(path, specs[0], "create")
    if not ok:
        raise SystemExit("open %s: %s" % (path, out.geterror()))
    for i, (s, data) in enumerate(subs):
        if i > 0 and not out.open(path, s, "appendsubimage"):
            raise SystemExit("append %s: %s" % (path, out.geterror()))
        if not out.write_image(data):
            raise SystemExit("write %s: %s" % (path, out.geterror()))
        lvl, d, ls = 0, data, s
        while lvl < mip_levels:
            d = d[::2, ::2, :].copy()
            ls = oiio.ImageSpec(ls)
            ls.width, ls.height = d.shape[1], d.shape[0]
            ls.full_width, ls.full_height = ls.width, ls.height
            if not out.open(path, ls, "appendmiplevel") or not out.write_image(d):
                raise SystemExit("mip %s: %s" % (path, out.geterror()))
            lvl += 1
    out.close()


def read_channel(inp, sub, c, spec):
    fmt = spec.channelformat(c)
    want = "uint" if fmt == oiio.TypeDesc("uint") else "float"
    a = inp.read_image(sub, 0, c, c + 1, want)
    if a is None:
        raise SystemExit("read: " + inp.geterror())
    a = np.asarray(a).reshape(spec.height, spec.width)
    return a.astype(np.uint32 if want == "uint" else np.float32), want


def dump(path):
    """OIIO's decode of every channel of every part, as the reference for our decoder."""
    inp = oiio.ImageInput.open(path)
    if not inp:
        raise SystemExit("oiio cannot open " + path)
    lines, blobs, off, sub = [], [], 0, 0
    while inp.seek_subimage(sub, 0):
        spec = inp.spec()
        for c in range(spec.nchannels):
            a, want = read_channel(inp, sub, c, spec)
            lines.append("%d\t%s\t%s\t%d\t%d\t%d\t%d\t%d" % (
                sub, spec.channelnames[c], want[0], spec.width, spec.height, spec.x, spec.y, off))
            b = a.astype("<u4" if want == "uint" else "<f4").tobytes()
            blobs.append(b)
            off += len(b)
        sub += 1
    inp.close()
    base = os.path.splitext(path)[0]
    with open(base + ".ref", "wb") as f:
        for b in blobs:
            f.write(b)
    with open(base + ".txt", "w") as f:
        f.write("\n".join(lines) + "\n")


def gen(d):
    os.makedirs(d, exist_ok=True)
    files = []

    # Blender 3.x multilayer naming, one part, half colour and float geometry, offset window.
    names3 = (["ViewLayer.Combined." + c for c in "RGBA"] +
              ["ViewLayer.Normal." + c for c in "XYZ"] +
              ["ViewLayer.Position." + c for c in "XYZ"] +
              ["ViewLayer.Denoising Normal." + c for c in "XYZ"] +
              ["ViewLayer.Denoising Albedo." + c for c in "RGB"] +
              ["ViewLayer.Depth.Z"])
    fmts3 = ["half"] * 4 + ["float"] * 6 + ["half"] * 6 + ["float"]
    s = spec_for(67, 45, names3, fmts3, "zip", x=5, y=3, full=(0, 0, 80, 50))
    add_header_attrs(s)
    files.append(("blender3_zip.exr", [(s, render_like(45, 67, len(names3)))], 0))

    # Blender 4.x long pass names; one name over 31 characters (long-name flag).
    names4 = (["ViewLayer.Combined." + c for c in "RGBA"] +
              ["ViewLayer.Diffuse Indirect." + c for c in "RGB"] +
              ["ViewLayer.Denoising Albedo." + c for c in "RGB"] +
              ["ViewLayer.Transmission Indirect." + c for c in "RGB"] +
              ["ViewLayer.Denoising Normal." + c for c in "XYZ"])
    assert max(len(n) for n in names4) > 31
    fmts4 = ["float"] * 4 + ["half"] * 9 + ["float"] * 3
    s = spec_for(50, 33, names4, fmts4, "piz")
    files.append(("blender4_piz.exr", [(s, render_like(33, 50, len(names4)))], 0))

    # Generic single-layer names in every compression OpenEXR 3.1 has.
    gnames = ["R", "G", "B", "A", "N.X", "N.Y", "N.Z", "P.X", "P.Y", "P.Z", "albedo.R"]
    gfmts = ["half"] * 4 + ["float"] * 6 + ["half"]
    for comp in ["none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"]:
        s = spec_for(61, 37, gnames, gfmts, comp, x=-3, y=2, full=(0, 0, 64, 40))
        files.append(("generic_%s.exr" % comp, [(s, render_like(37, 61, len(gnames)))], 0))

    # Tiled: one level, and mip-mapped (level 0 is the image), and DWA tiles.
    tn, tf = ["R", "G", "B", "Z"], ["half", "half", "half", "float"]
    s = spec_for(50, 35, tn, tf, "zip", x=7, y=-4, full=(0, 0, 64, 32), tile=(16, 16))
    files.append(("tiled_zip.exr", [(s, render_like(35, 50, 4))], 0))
    s = spec_for(64, 48, tn, tf, "piz", tile=(16, 16))
    s.attribute("openexr:levelmode", 1)  # MIPMAP_LEVELS
    s.attribute("textureformat", "Plain Texture")
    files.append(("tiled_mip_piz.exr", [(s, render_like(48, 64, 4))], 3))
    s = spec_for(45, 40, tn, tf, "dwaa", tile=(32, 32))
    files.append(("tiled_dwaa.exr", [(s, render_like(40, 45, 4))], 0))

    # Multi-part: named parts, own windows and compressions; uint ids in their own part
    # (OIIO converts float to uint by normalising, so uint data is written as uint).
    s0 = spec_for(40, 30, ["R", "G", "B", "A"], ["half"] * 4, "zip", name="beauty")
    s1 = spec_for(40, 30, ["N.X", "N.Y", "N.Z"], ["float"] * 3, "piz", x=2, y=1,
                  full=(0, 0, 40, 30), name="normal")
    s2 = spec_for(21, 11, ["id", "object"], ["uint"] * 2, "zip", full=(0, 0, 40, 30), name="ids")
    ids = rng.integers(0, 2**32 - 1, size=(11, 21, 2), dtype=np.uint64).astype(np.uint32)
    files.append(("multipart.exr", [(s0, render_like(30, 40, 4)), (s1, render_like(30, 40, 3)),
                                    (s2, ids)], 0))

    # POV-Ray's layout: half R,G,B, 300x300, zip (the OpenEXRCore 3.1.5 partial-decode crash).
    s = spec_for(300, 300, ["R", "G", "B"], ["half"] * 3, "zip")
    files.append(("rgb_half_zip.exr", [(s, render_like(300, 300, 3))], 0))

    for name, subs, mips in files:
        p = os.path.join(d, name)
        write_file(p, subs, mips)
        dump(p)

    # Content we refuse: multi-view (multiView attribute).
    s = spec_for(8, 8, ["R", "G", "B"], ["half"] * 3, "zip")
    s.attribute("multiView", oiio.TypeDesc("string[2]"), ("left", "right"))
    write_file(os.path.join(d, "multiview.exr"), [(s, render_like(8, 8, 3))])


def bench_file(path):
    names = (["ViewLayer.Combined." + c for c in "RGBA"] +
             ["ViewLayer.Normal." + c for c in "XYZ"] +
             ["ViewLayer.Position." + c for c in "XYZ"] +
             ["ViewLayer.Denoising Normal." + c for c in "XYZ"] +
             ["ViewLayer.Denoising Albedo." + c for c in "RGB"] + ["ViewLayer.Depth.Z"] +
             ["ViewLayer.%s.%s" % (p, c) for p in ["DiffCol", "DiffDir", "DiffInd", "GlossCol"]
              for c in "RGB"] + ["ViewLayer.Emit." + c for c in "RG"])
    h, w = 1080, 1920
    y, x = np.mgrid[0:h, 0:w].astype(np.float32)
    base = np.sin(x * 0.01) * np.cos(y * 0.013) * 0.5 + 0.5
    a = np.empty((h, w, len(names)), np.float32)
    for c in range(len(names)):
        a[:, :, c] = base * (1 + 0.1 * c) + rng.standard_normal((h, w)).astype(np.float32) * 0.05
    s = spec_for(w, h, names, ["float"] * len(names), "zip")
    write_file(path, [(s, a)])


def attrs_of(spec):
    return {a.name: a.value for a in spec.extra_attribs}


def verify(src, out, half):
    """OUT, written by eaw from SRC, as OIIO sees it: same parts, channels, windows, attributes,
    values; stored as scanlines; float channels narrowed to half only when asked."""
    a, b = oiio.ImageInput.open(src), oiio.ImageInput.open(out)
    if not a or not b:
        raise SystemExit("cannot open")
    fails, sub = 0, 0
    while a.seek_subimage(sub, 0):
        if not b.seek_subimage(sub, 0):
            print("FAIL: output lacks part", sub)
            return 1
        sa, sb = a.spec(), b.spec()
        for k in ["x", "y", "width", "height", "full_x", "full_y", "full_width", "full_height"]:
            if getattr(sa, k) != getattr(sb, k):
                print("FAIL: part %d %s %s != %s" % (sub, k, getattr(sa, k), getattr(sb, k)))
                fails += 1
        if sb.tile_width != 0:
            print("FAIL: output is tiled")
            fails += 1
        if sorted(sa.channelnames) != sorted(sb.channelnames):
            print("FAIL: channels", sa.channelnames, sb.channelnames)
            fails += 1
            break
        na, nb = attrs_of(sa), attrs_of(sb)
        for k, v in na.items():
            if k in ("compression", "openexr:lineOrder", "oiio:subimages", "openexr:chunkCount",
                     "openexr:levelmode", "openexr:roundingmode", "textureformat",
                     "wrapmodes", "fovcot", "oiio:ColorSpace",
                     # kept only when the output is DWA too
                     "openexr:dwaCompressionLevel"):
                continue
            if k not in nb or (nb[k] != v and not (isinstance(v, float) and abs(nb[k] - v) < 1e-7)):
                print("FAIL: part %d attribute %s: %r -> %r" % (sub, k, v, nb.get(k)))
                fails += 1
        for c, name in enumerate(sa.channelnames):
            cb = list(sb.channelnames).index(name)
            fa, fb = sa.channelformat(c), sb.channelformat(cb)
            want = oiio.TypeDesc("half") if half and fa == oiio.TypeDesc("float") else fa
            if fb != want:
                print("FAIL: %s stored as %s, wanted %s" % (name, fb, want))
                fails += 1
            va, _ = read_channel(a, sub, c, sa)
            vb, _ = read_channel(b, sub, cb, sb)
            if half and fa == oiio.TypeDesc("float"):
                va = va.astype(np.float16).astype(np.float32)
            if va.tobytes() != vb.tobytes():
                print("FAIL: %s: %d values differ" % (name, int(np.sum(va.view(np.uint32) !=
                                                                          vb.view(np.uint32)))))
                fails += 1
        sub += 1
    if b.seek_subimage(sub, 0):
        print("FAIL: output has more parts than the input")
        fails += 1
    print("verified %s: %d part(s), %d failure(s)" % (out, sub, fails))
    return 1 if fails else 0


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "gen":
        gen(sys.argv[2])
    elif len(sys.argv) == 3 and sys.argv[1] == "bench":
        bench_file(sys.argv[2])
    elif len(sys.argv) == 3 and sys.argv[1] == "dump":
        dump(sys.argv[2])
    elif len(sys.argv) >= 3 and sys.argv[1] == "verify":
        bad = 0
        for arg in sys.argv[2:]:
            f = arg.split(",")
            bad += verify(f[0], f[1], len(f) > 2 and f[2] == "half")
        sys.exit(1 if bad else 0)
    else:
        sys.exit(__doc__)
