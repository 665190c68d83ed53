# mkinputs.py: small EXR inputs for the CLI tests, written by OpenImageIO (a writer no one here wrote).
# Usage: /usr/bin/python3 mkinputs.py OUTDIR
import sys
import numpy as np
import OpenImageIO as oiio

out = sys.argv[1]
rng = np.random.default_rng(5)


def write(path, w, h, names, data, fmt=oiio.FLOAT, attrs=None, dw=None):
    spec = oiio.ImageSpec(w, h, len(names), fmt)
    spec.channelnames = tuple(names)
    spec.attribute("compression", "zip")
    if dw:
        spec.x, spec.y = dw
        spec.full_x, spec.full_y, spec.full_width, spec.full_height = 0, 0, w + dw[0], h + dw[1]
    for k, v in (attrs or {}).items():
        spec.attribute(k, v)
    o = oiio.ImageOutput.create(path)
    assert o.open(path, spec), oiio.geterror()
    assert o.write_image(np.ascontiguousarray(data, dtype=np.float32)), o.geterror()
    o.close()


w, h = 40, 24
col = rng.random((h, w, 3), dtype=np.float32)
nrm = rng.standard_normal((h, w, 3)).astype(np.float32)
pos = rng.random((h, w, 3), dtype=np.float32) * 10
# Generic single-layer names: R,G,B plus N.* and P.* AOVs.
write(f"{out}/generic.exr", w, h, ["R", "G", "B", "N.X", "N.Y", "N.Z", "P.X", "P.Y", "P.Z"],
      np.concatenate([col, nrm, pos], axis=2), attrs={"Owner": "eawtest"})
# AOVs alone, as separate files (POV-Ray style: vector in R,G,B).
write(f"{out}/color.exr", w, h, ["R", "G", "B"], col)
write(f"{out}/normal.exr", w, h, ["R", "G", "B"], nrm)
write(f"{out}/position.exr", w, h, ["R", "G", "B"], pos)
write(f"{out}/normal_small.exr", 20, 12, ["R", "G", "B"], nrm[:12, :20])
write(f"{out}/normal_offset.exr", w, h, ["R", "G", "B"], nrm, dw=(3, 2))
# No colour at all.
write(f"{out}/nocolor.exr", w, h, ["N.X", "N.Y", "N.Z"], nrm)
# Single channels only (a grey render, a depth map): nothing --color could name.
write(f"{out}/grey.exr", w, h, ["Y", "Z"], np.concatenate([col[:, :, :1], pos[:, :, :1]], axis=2))
# Two view layers with colour: ambiguous without --layer.
two = np.concatenate([col, col * 0.5], axis=2)
write(f"{out}/twolayers.exr", w, h,
      ["Fg.Combined.R", "Fg.Combined.G", "Fg.Combined.B",
       "Bg.Combined.R", "Bg.Combined.G", "Bg.Combined.B"], two)
