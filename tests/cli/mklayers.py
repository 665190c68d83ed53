# mklayers.py: EXRs for the view-layer and part rules, written by OpenImageIO: two Blender view
# layers one of which has a dot in its name, a multi-part file with a part per view layer, and
# UINT channels where an AOV or the colour would be.
# Usage: /usr/bin/python3 mklayers.py OUTDIR
import os
import sys
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from exrparts import write_parts

out = sys.argv[1]
w, h = 16, 8
rng = np.random.default_rng(2)
vec = lambda p, sfx="XYZ": [f"{p}.{c}" for c in sfx]
# A layer's passes as Blender 3.x writes them (Emit for auto mode, Variance for its term).
passes = (vec("Combined", "RGBA") + vec("Normal") + vec("Position") +
          vec("Denoising Albedo", "RGB") + vec("Emit", "RGB") + ["Depth.Z", "Variance.V"])


def write(path, parts):
    """parts: [(part name or None, channel names, uint channel names)]"""
    write_parts(path, parts, w, h, rng, 0.5)


# Blender names a second view layer "ViewLayer.001": its channels are ViewLayer.001.Combined.R.
write(f"{out}/two_layers.exr",
      [(None, [f"ViewLayer.{p}" for p in passes] + [f"ViewLayer.001.{p}" for p in passes], ())])
write(f"{out}/dot_layer.exr", [(None, [f"ViewLayer.001.{p}" for p in passes], ())])
# A part per view layer, channels without the layer prefix; the second has only its colour.
write(f"{out}/part_layers.exr",
      [("ViewLayer", passes, ()), ("Other", vec("Combined", "RGBA"), ())])
# A part per view layer, both complete, plus an aux part of neither layer's.
write(f"{out}/part_layers_aux.exr",
      [("Front", vec("Combined", "RGBA"), ()), ("Back", vec("Combined", "RGBA"), ()),
       ("aux", vec("Normal") + vec("Position"), ())])
# A part per pass of bare channels (Nuke's rgba, a renderer's part per AOV): not view layers.
write(f"{out}/part_passes.exr",
      [("rgba", ["R", "G", "B", "A"], ()), ("diffuse", ["R", "G", "B"], ()),
       ("N", ["X", "Y", "Z"], ())])
# UINT where an AOV would be (an ID stored under N), and where the colour would be.
write(f"{out}/uint_normal.exr", [(None, ["R", "G", "B"] + vec("N"), vec("N"))])
write(f"{out}/uint_color.exr", [(None, ["R", "G", "B"] + vec("N"), ("R", "G", "B"))])
