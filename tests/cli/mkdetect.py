# mkdetect.py: EXRs with the channel naming schemes eawdenoise must recognise, written by
# OpenImageIO: Blender 4.x long pass names, "Noisy Image", generic lower-case AOVs, multi-part.
# Usage: /usr/bin/python3 mkdetect.py OUTDIR
import os
import sys
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from exrparts import write_parts

out = sys.argv[1]
w, h = 16, 8
rng = np.random.default_rng(1)


def write(path, names, parts=None):
    parts = [(None, names)] if parts is None else parts
    write_parts(path, [(p, c, ()) for p, c in parts], w, h, rng)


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
