"""mkpairs.py: writes the EXR reference/test pairs the eawdiff tests compare (numpy + OpenImageIO).

Usage: /usr/bin/python3 mkpairs.py DIR
Writes into DIR:
  ref.exr        48x40 RGB float, smooth gradients with texture, values up to ~1.6
  noisy.exr      ref + Gaussian noise (sd 0.05), and pixel (17,9) channel G raised by 3.0
  half.exr       noisy stored as half floats
  offset.exr     ref + 0.25 everywhere (a constant offset)
  nan.exr        noisy with NaN at (3,4) R and +Inf at (30,20) B, -Inf at (31,20) G
  small.exr      24x20 (a different size)
  gray.exr       one channel Y (to ask for missing channels)
  layers.exr     Blender-style multilayer names: ViewLayer.Combined.RGBA and ViewLayer.DiffDir.RGB
  layers_test.exr the same layout, Combined = noisy, DiffDir = ref * 0.5 + 0.01
  dw.exr         noisy with a data window offset by (5,7) (same size, other origin)
  dwref.exr      ref with that data window
  notexr.exr     not an EXR file
  mp_ref.exr, mp_test.exr  two-part files, parts "rgba" and "diffuse" (R,G,B each); the test's
                 rgba is ref + 0.125, its diffuse ref + 0.5
"""
import sys

import numpy as np
import OpenImageIO as oiio

W, H = 48, 40


def write(path, pix, names, fmt="float", origin=(0, 0)):
    spec = oiio.ImageSpec(pix.shape[1], pix.shape[0], pix.shape[2], fmt)
    spec.channelnames = tuple(names)
    spec.x, spec.y = origin
    spec.attribute("compression", "zip")
    out = oiio.ImageOutput.create(path)
    if not out or not out.open(path, spec):
        sys.exit("cannot write " + path + ": " + oiio.geterror())
    out.write_image(np.ascontiguousarray(pix, dtype=np.float32))
    out.close()


def write_parts(path, a, b):
    s1 = oiio.ImageSpec(W, H, 3, "float")
    s1.attribute("name", "rgba")
    s2 = oiio.ImageSpec(W, H, 3, "float")
    s2.attribute("name", "diffuse")
    out = oiio.ImageOutput.create(path)
    if not out.open(path, (s1, s2)):
        sys.exit("cannot write " + path + ": " + oiio.geterror())
    out.write_image(a)
    out.open(path, s2, "AppendSubimage")
    out.write_image(b)
    out.close()


def main():
    d = sys.argv[1]
    rng = np.random.default_rng(20261213)
    y, x = np.mgrid[0:H, 0:W].astype(np.float64)
    ref = np.stack([0.2 + 0.8 * x / W + 0.1 * np.sin(y / 3.0),
                    0.1 + 0.6 * y / H + 0.05 * np.cos(x / 2.0),
                    0.5 + 0.4 * np.sin((x + y) / 7.0) + 0.7 * ((x // 8 + y // 8) % 2)], axis=2)
    ref = ref.astype(np.float32)
    noisy = (ref + rng.normal(0, 0.05, ref.shape)).astype(np.float32)
    noisy[9, 17, 1] += 3.0
    write(d + "/ref.exr", ref, "RGB")
    write(d + "/noisy.exr", noisy, "RGB")
    write(d + "/half.exr", noisy, "RGB", "half")
    write(d + "/offset.exr", ref + np.float32(0.25), "RGB")
    bad = noisy.copy()
    bad[4, 3, 0] = np.nan
    bad[20, 30, 2] = np.inf
    bad[20, 31, 1] = -np.inf
    write(d + "/nan.exr", bad, "RGB")
    write(d + "/small.exr", ref[:20, :24], "RGB")
    write(d + "/gray.exr", ref[:, :, 1:2], ["Y"])
    alpha = np.ones((H, W, 1), np.float32)
    names = ["ViewLayer.Combined." + c for c in "RGBA"] + ["ViewLayer.DiffDir." + c for c in "RGB"]
    write(d + "/layers.exr", np.concatenate([ref, alpha, ref * 0.5], axis=2), names)
    write(d + "/layers_test.exr",
          np.concatenate([noisy, alpha, ref * 0.5 + np.float32(0.01)], axis=2), names)
    write(d + "/dw.exr", noisy, "RGB", origin=(5, 7))
    write(d + "/dwref.exr", ref, "RGB", origin=(5, 7))
    write_parts(d + "/mp_ref.exr", ref, ref * 0.5)
    write_parts(d + "/mp_test.exr", ref + np.float32(0.125), ref * 0.5 + np.float32(0.5))
    with open(d + "/notexr.exr", "wb") as f:
        f.write(b"this is not an OpenEXR file\n" * 4)


main()
