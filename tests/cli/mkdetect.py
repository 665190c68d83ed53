# mkdetect.py: EXRs with the channel naming schemes eawdenoise must recognise, written by
# OpenImageIO: Blender 4.x long pass names, "Noisy Image", generic lower-case AOVs, multi-part.
# Usage: /usr/bin/python3 mkdetect.py OUTDIR
import sys
import numpy as np
import OpenImageIO as oiio

out = sys.argv[1]
w, h = 16, 8
rng = np.random.default_rng(1)


def write(path, names, parts=None):
    if parts is None:
        parts = [(None, names)]
    specs = []
    for pname, chans in parts:
        s = oiio.ImageSpec(w, h, len(chans), oiio.FLOAT)
        s.channelnames = tuple(chans)
        if pname:
            s.attribute("name", pname)
        specs.append(s)
    o = oiio.ImageOutput.create(path)
    assert o.open(path, tuple(specs)), oiio.geterror()
    for i, s in enumerate(specs):
        if i:
            assert o.open(path, s, "AppendSubimage"), o.geterror()
        assert o.write_image(rng.random((h, w, s.nchannels), dtype=np.float32)), o.geterror()
    o.close()


vec = lambda p, sfx="XYZ": [f"{p}.{c}" for c in sfx]
# Blender 4.x: long pass names (several over 31 characters with the layer prefix).
L = "ViewLayer"
write(f"{out}/blender4.exr",
      vec(f"{L}.Combined", "RGBA") + vec(f"{L}.Normal") + vec(f"{L}.Position") +
      vec(f"{L}.Diffuse Color", "RGB") + vec(f"{L}.Diffuse Direct", "RGB") +
      vec(f"{L}.Diffuse Indirect", "RGB") + vec(f"{L}.Glossy Indirect", "RGB") +
      [f"{L}.Depth.Z"])
# Denoising data written by Blender when its denoiser runs: Noisy Image is the input.
write(f"{out}/noisy.exr",
      vec(f"{L}.Combined", "RGBA") + vec(f"{L}.Noisy Image", "RGB") +
      vec(f"{L}.Denoising Normal") + vec(f"{L}.Denoising Albedo", "RGB") +
      [f"{L}.Denoising Depth.Z"])
# Generic single-layer with lower-case AOV names and a root Z.
write(f"{out}/generic_lower.exr",
      ["R", "G", "B", "A", "Z"] + vec("normal") + vec("position") + vec("albedo", "RGB"))
# Multi-part: parts named after layers, channels without the layer prefix.
write(f"{out}/multipart.exr", None,
      parts=[("beauty", vec("Combined", "RGBA")), ("aux", vec("Normal") + vec("Position"))])
