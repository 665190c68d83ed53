# mkinputs.py: EXR inputs with extreme values for the stability CLI tests, written by OpenImageIO.
# Usage: /usr/bin/python3 mkinputs.py OUTDIR
import sys
import numpy as np
import OpenImageIO as oiio

out = sys.argv[1]
rng = np.random.default_rng(11)


def write(path, data, names=("R", "G", "B"), fmt=oiio.FLOAT):
    h, w, _ = data.shape
    spec = oiio.ImageSpec(w, h, len(names), fmt)
    spec.channelnames = tuple(names)
    spec.attribute("compression", "zip")
    o = oiio.ImageOutput.create(path)
    assert o.open(path, spec), oiio.geterror()
    assert o.write_image(np.ascontiguousarray(data, dtype=np.float32)), o.geterror()
    o.close()


# Non-finite samples: 2 NaN, 1 +Inf, 1 -Inf, isolated (repairable at level 1).
c = rng.random((20, 24, 3), dtype=np.float32)
c[3, 4, 0] = np.nan
c[10, 12, 1] = np.nan
c[15, 20, 2] = np.inf
c[6, 18, 0] = -np.inf
write(f"{out}/nonfinite.exr", c)
# Constant colour per channel, beyond the half range in R and G (half max is 65504).
k = np.empty((8, 10, 3), np.float32)
k[..., 0], k[..., 1], k[..., 2] = 1.0e6, 70000.0, 65504.0
write(f"{out}/overhalf.exr", k)
# Random colour for the plain a-trous comparison, and degenerate sizes.
write(f"{out}/plain.exr", rng.random((17, 23, 3), dtype=np.float32))
write(f"{out}/one.exr", np.array([[[0.25, 0.5, 0.75]]], np.float32))
write(f"{out}/row.exr", rng.random((1, 13, 3), dtype=np.float32))
write(f"{out}/col.exr", rng.random((11, 1, 3), dtype=np.float32))
