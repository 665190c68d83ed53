# mkseeds.py: writes the seed corpus of the fuzz targets (small EXRs by OpenImageIO, argv lists).
# Usage: /usr/bin/python3 tests/fuzz/mkseeds.py   (from the repository root; rewrites the seeds)
import os
import numpy as np
import OpenImageIO as oiio

EXR = "tests/fuzz/corpus/fuzz_exr"
CLI = "tests/fuzz/corpus/fuzz_cli"
os.makedirs(EXR, exist_ok=True)
os.makedirs(CLI, exist_ok=True)
rng = np.random.default_rng(7)


def write(name, w, h, chans, fmt=oiio.FLOAT, comp="zip", tile=None, attrs=None, data=None):
    spec = oiio.ImageSpec(w, h, len(chans), fmt)
    spec.channelnames = tuple(chans)
    spec.attribute("compression", comp)
    if tile:
        spec.tile_width, spec.tile_height = tile
    for k, v in (attrs or {}).items():
        spec.attribute(k, v)
    if data is None:
        data = rng.random((h, w, len(chans)), dtype=np.float32)
    path = f"{EXR}/{name}.exr"
    o = oiio.ImageOutput.create(path)
    assert o.open(path, spec), oiio.geterror()
    assert o.write_image(np.ascontiguousarray(data, dtype=np.float32)), o.geterror()
    o.close()


write("rgb_float_zip", 8, 6, ["R", "G", "B"])
write("rgba_half_piz", 7, 5, ["R", "G", "B", "A"], fmt=oiio.HALF, comp="piz")
write("rgb_half_rle", 9, 4, ["R", "G", "B"], fmt=oiio.HALF, comp="rle")
write("rgb_none", 5, 5, ["R", "G", "B"], comp="none")
write("rgb_pxr24", 6, 6, ["R", "G", "B"], comp="pxr24")
write("rgb_b44", 8, 8, ["R", "G", "B"], fmt=oiio.HALF, comp="b44")
write("rgb_dwaa", 8, 8, ["R", "G", "B"], fmt=oiio.HALF, comp="dwaa")
write("rgb_zips", 4, 3, ["R", "G", "B"], comp="zips")
write("tiled_rgb", 10, 7, ["R", "G", "B"], tile=(4, 4))
write("generic_aovs", 6, 5, ["R", "G", "B", "N.X", "N.Y", "N.Z", "P.X", "P.Y", "P.Z"],
      attrs={"Owner": "eawfuzz"})
write("blender_names", 5, 4,
      ["ViewLayer.Combined.R", "ViewLayer.Combined.G", "ViewLayer.Combined.B",
       "ViewLayer.Combined.A", "ViewLayer.Normal.X", "ViewLayer.Normal.Y", "ViewLayer.Normal.Z",
       "ViewLayer.Position.X", "ViewLayer.Position.Y", "ViewLayer.Position.Z",
       "ViewLayer.Depth.Z", "ViewLayer.Denoising Albedo.R", "ViewLayer.Denoising Albedo.G",
       "ViewLayer.Denoising Albedo.B"])
write("nonfinite", 4, 4, ["R", "G", "B"],
      data=np.array([np.nan, np.inf, -np.inf, 0.0] * 12, dtype=np.float32).reshape(4, 4, 3))
write("uint_id", 4, 4, ["R", "G", "B", "id"], fmt=oiio.FLOAT)

# Multi-part: two parts named after layers.
path = f"{EXR}/multipart.exr"
specs = []
for name in ("Fg", "Bg"):
    s = oiio.ImageSpec(4, 3, 3, oiio.FLOAT)
    s.channelnames = ("R", "G", "B")
    s.attribute("name", name)
    s.attribute("compression", "zip")
    specs.append(s)
o = oiio.ImageOutput.create(path)
assert o.open(path, tuple(specs)), oiio.geterror()
for i in range(2):
    if i:
        assert o.open(path, specs[i], "AppendSubimage"), o.geterror()
    assert o.write_image(rng.random((3, 4, 3), dtype=np.float32)), o.geterror()
o.close()

args = [
    ["in.exr", "-o", "out.exr"],
    ["in.exr", "-o", "out.exr", "-l", "3", "--mode", "literal", "--sigma-color", "0.5", "--sigma-normal", "inf",
     "--sigma-position=2", "--isa", "avx2", "-j", "2", "--half", "--compression", "piz"],
    ["--list", "in.exr", "--layer", "ViewLayer", "--color", "Combined", "--normal", "Normal"],
    ["in.exr", "-o", "o.exr", "--normal-file", "n.exr", "--position-file", "p.exr",
     "--albedo-file", "a.exr", "--max-memory", "512MiB", "--only-color", "-vq", "--json"],
    ["in.exr", "-o"],
    ["--levels", "31", "x"],
    ["--mode", "literal", "--max-memory", "1.5G", "in.exr", "-oout.exr"],
    ["--help"],
    ["-V"],
]
for i, a in enumerate(args):
    with open(f"{CLI}/args{i}", "wb") as f:
        f.write(b"\0".join(s.encode() for s in a))
