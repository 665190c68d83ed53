# exrparts.py: an EXR of one or more parts of random float (or UINT) channels, written by
# OpenImageIO, for the test inputs of mkdetect.py and mklayers.py.
import numpy as np
import OpenImageIO as oiio


def write_parts(path, parts, w, h, rng, offset=0.0):
    """parts: [(part name or None, channel names, UINT channel names)]; pixels rng.random() +
    offset, drawn part by part."""
    specs = []
    for pname, chans, uints in parts:
        s = oiio.ImageSpec(w, h, len(chans), oiio.FLOAT)
        s.channelnames = tuple(chans)
        s.channelformats = tuple(oiio.UINT32 if c in uints else oiio.FLOAT for c in chans)
        if pname:
            s.attribute("name", pname)
        specs.append(s)
    o = oiio.ImageOutput.create(path)
    assert o.open(path, tuple(specs)), oiio.geterror()
    for i, s in enumerate(specs):
        if i:
            assert o.open(path, s, "AppendSubimage"), o.geterror()
        px = rng.random((h, w, s.nchannels), dtype=np.float32) + offset
        assert o.write_image(px), o.geterror()
    o.close()
