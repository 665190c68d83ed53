# exr_util.py: reads eawtrace/Blender EXRs for the trace tests (Debian's /usr/bin/python3 + OIIO).
import sys

import numpy as np
import OpenImageIO as oiio


def load(path):
    """Returns (dict channel name -> 2-D float64 array, ImageSpec)."""
    inp = oiio.ImageInput.open(path)
    if inp is None:
        sys.exit("cannot open %s: %s" % (path, oiio.geterror()))
    spec = inp.spec()
    px = inp.read_image(oiio.FLOAT)
    inp.close()
    if px is None:
        sys.exit("cannot read %s" % path)
    px = np.asarray(px, dtype=np.float64).reshape(spec.height, spec.width, spec.nchannels)
    return {n: px[:, :, i] for i, n in enumerate(spec.channelnames)}, spec


def vec(ch, pas, comps):
    return np.stack([ch["ViewLayer.%s.%s" % (pas, c)] for c in comps], axis=-1)


def lum(rgb):
    # Rec. 709 weights: the luminance eawtrace's Variance.V is defined on.
    return 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]


def matrix(spec, name):
    v = spec.getattribute(name)
    if v is None:
        sys.exit("no %s attribute" % name)
    return np.array(v, dtype=np.float64).reshape(4, 4)
