"""fmt.py: test helpers for other image formats: PFM bytes by hand (per the PFM spec), EXR/TIFF/HDR
through OpenImageIO, and exact comparisons. Usage: fmt.py COMMAND ARGS (see the functions)."""
import struct
import sys

import numpy as np
import OpenImageIO as oiio

W, H = 48, 32


def scene(seed=1):
    """A colour with edges and noise, a normal and an albedo with a step: the AOVs matter."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:H, 0:W]
    left = x < W // 2
    col = np.where(left[..., None], [0.8, 0.3, 0.1], [0.1, 0.4, 2.5]).astype(np.float32)
    col = col * (1 + 0.6 * rng.standard_normal((H, W, 3))).astype(np.float32)
    col[4, 5] = [40.0, 30.0, 20.0]  # a firefly
    nrm = np.where(left[..., None], [0, 0, 1], [1, 0, 0]).astype(np.float32)
    alb = np.where((y < H // 2)[..., None], [0.9, 0.9, 0.9], [0.2, 0.5, 0.2]).astype(np.float32)
    return col.astype(np.float32), nrm, alb


def write_pfm(path, img, big_endian=False):
    """The PFM spec: "PF" (RGB) or "Pf" (grey), "W H", a scale whose sign is the byte order
    (negative: little-endian), one whitespace, then rows from the bottom up."""
    img = np.asarray(img, np.float32)
    grey = img.ndim == 2
    h, w = img.shape[:2]
    with open(path, "wb") as f:
        f.write(b"Pf\n" if grey else b"PF\n")
        f.write(b"%d %d\n" % (w, h))
        f.write(b"1.0\n" if big_endian else b"-1.0\n")
        fmt = ">f" if big_endian else "<f"
        for row in img[::-1]:
            for v in row.reshape(-1):
                f.write(struct.pack(fmt, float(v)))


def read_pfm(path):
    """An independent PFM parser: returns (header lines, image top row first)."""
    data = open(path, "rb").read()
    parts = data.split(b"\n", 3)
    magic, dims, scale, raster = parts[0], parts[1], parts[2], parts[3]
    w, h = map(int, dims.split())
    c = 3 if magic == b"PF" else 1
    dt = "<f4" if float(scale) < 0 else ">f4"
    a = np.frombuffer(raster, dt, count=w * h * c).reshape(h, w, c)[::-1]
    if len(raster) != w * h * c * 4:
        raise SystemExit("%s: %d raster bytes, want %d" % (path, len(raster), w * h * c * 4))
    return (magic, dims, scale), a.astype(np.float32)


def write_oiio(path, img, fmt="float", attrs=()):
    img = np.ascontiguousarray(img, np.float32)
    spec = oiio.ImageSpec(img.shape[1], img.shape[0], img.shape[2], fmt)
    for k, t, v in attrs:
        spec.attribute(k, t, v) if t else spec.attribute(k, v)
    out = oiio.ImageOutput.create(path)
    assert out and out.open(path, spec), oiio.geterror()
    assert out.write_image(img), out.geterror()
    out.close()


def read_oiio(path, chans=None):
    inp = oiio.ImageInput.open(path)
    assert inp, oiio.geterror()
    spec = inp.spec()
    a = inp.read_image(0, 0, 0, spec.nchannels, "float")
    names = list(spec.channelnames)
    inp.close()
    if chans:
        a = np.stack([a[..., names.index(c)] for c in chans], -1)
    return a, spec


def read_any(path):
    if path.endswith(".pfm"):
        return read_pfm(path)[1]
    return read_oiio(path, ["R", "G", "B"])[0]


def cmd_make(prefix):
    """Writes PREFIX_{c,n,a}.pfm by hand and the same values as EXRs (R,G,B) and float TIFFs."""
    col, nrm, alb = scene()
    for name, img in (("c", col), ("n", nrm), ("a", alb)):
        write_pfm("%s_%s.pfm" % (prefix, name), img)
        write_oiio("%s_%s.exr" % (prefix, name), img)
        write_oiio("%s_%s.tif" % (prefix, name), img)
    write_pfm("%s_c_be.pfm" % prefix, col, big_endian=True)
    write_pfm("%s_grey.pfm" % prefix, col[..., 1])


def cmd_same(a, b, tol="0"):
    """Exit 0 if the colour of a and b agree within tol (absolute, 0 = bit for bit)."""
    x, y = read_any(a), read_any(b)
    if x.shape != y.shape:
        raise SystemExit("shapes differ: %s %s" % (x.shape, y.shape))
    d = float(np.max(np.abs(x.astype(np.float64) - y)))
    print("max |%s - %s| = %g" % (a, b, d))
    raise SystemExit(0 if d <= float(tol) else 1)


def cmd_differ(a, b, mind):
    """Exit 0 if the colours of a and b differ somewhere by more than mind."""
    d = float(np.max(np.abs(read_any(a).astype(np.float64) - read_any(b))))
    print("max |%s - %s| = %g" % (a, b, d))
    raise SystemExit(0 if d > float(mind) else 1)


def cmd_is(path, ref_kind):
    """Exit 0 if the colour of path equals the hand-made scene (c), or its grey (grey: G in all
    three), to float rounding (the filter with a tiny colour sigma is the identity but for the
    rounding of its normalisation): the reader's orientation and byte order."""
    col = scene()[0]
    want = np.repeat(col[..., 1:2], 3, -1) if ref_kind == "grey" else col
    got = read_any(path)
    ok = got.shape == want.shape and np.allclose(got, want, rtol=1e-6, atol=0)
    print("%s equals the hand-made %s: %s" % (path, ref_kind, ok))
    raise SystemExit(0 if ok else 1)


def cmd_pfmheader(path):
    """Prints the header lines of a PFM as Python bytes reprs."""
    print(*[repr(x) for x in read_pfm(path)[0]])


if __name__ == "__main__":
    globals()["cmd_" + sys.argv[1]](*sys.argv[2:])
