# mkcorpus.py: the bad-input corpus: valid EXRs written by OpenImageIO (a writer no one here
# wrote), then truncated, overwritten or patched byte by byte. Prints "NAME<TAB>EXPECTATION" per
# broken file (for test_bad_input.sh). Usage: /usr/bin/python3 mkcorpus.py OUTDIR
import struct
import sys
import numpy as np
import OpenImageIO as oiio

out = sys.argv[1]
rng = np.random.default_rng(3)
cases = []


def write(name, w, h, chans, comp="zip", fmt=oiio.FLOAT, attrs=None, tile=None, data=None):
    spec = oiio.ImageSpec(w, h, len(chans), fmt)
    spec.channelnames = tuple(chans)
    spec.attribute("compression", comp)
    if tile:
        spec.tile_width, spec.tile_height = tile
    for k, v in (attrs or {}).items():
        spec.attribute(k, *v) if isinstance(v, tuple) else spec.attribute(k, v)
    path = f"{out}/{name}"
    o = oiio.ImageOutput.create(path)
    assert o.open(path, spec), oiio.geterror()
    if data is None:
        data = rng.random((h, w, len(chans)), dtype=np.float32)
    assert o.write_image(np.ascontiguousarray(data, dtype=np.float32)), o.geterror()
    o.close()
    return open(path, "rb").read()


def save(name, data, expect):
    open(f"{out}/{name}", "wb").write(data)
    cases.append((name, expect))


def header_end(b):
    """Offset just past the (single-part) header: after the attribute list's terminating NUL."""
    off = 8
    while b[off] != 0:
        off = b.index(b"\0", off) + 1  # name
        off = b.index(b"\0", off) + 1  # type
        (size,) = struct.unpack_from("<i", b, off)
        off += 4 + size
    return off + 1


def patch_attr(b, name, value):
    """Overwrites the value of attribute `name` (same size) in a single-part header."""
    key = name.encode() + b"\0"
    at = b.index(key)
    off = b.index(b"\0", at + len(key)) + 1
    (size,) = struct.unpack_from("<i", b, off)
    assert size == len(value), (name, size, len(value))
    return b[: off + 4] + value + b[off + 4 + size:]


# The good inputs: RGB + N + P, zip (chunks of 16 scanlines), 48x40 float.
good = write("good.exr", 48, 40, ["R", "G", "B", "N.X", "N.Y", "N.Z", "P.X", "P.Y", "P.Z"])
# Chunks that do not compress are stored raw (no checksum in EXR: overwritten raw data is just
# other pixel values), so the files to corrupt hold smooth, compressible data.
yy, xx = np.mgrid[0:40, 0:48].astype(np.float32)
smooth = np.stack([xx / 48, yy / 40, (xx + yy) / 88], axis=2)
zipped = write("good_zip.exr", 48, 40, ["R", "G", "B"], data=smooth)
piz = write("good_piz.exr", 48, 40, ["R", "G", "B"], comp="piz", data=smooth)
tiled = write("good_tiled.exr", 48, 40, ["R", "G", "B"], tile=(16, 16))
hend = header_end(good)
table = hend + 8 * ((40 + 15) // 16)  # after the chunk offset table

# Truncations: empty, inside the magic, after magic+version, inside the header, at its end,
# inside the offset table, inside the first chunk, the last byte missing.
for k, n in enumerate([0, 3, 8, 40, hend, hend + 5, table + 30, len(good) - 1]):
    what = "not an OpenEXR file" if n < 4 else "corrupt or truncated"
    save(f"trunc_{k}_{n}.exr", good[:n], what)
save("trunc_tiled.exr", tiled[: len(tiled) * 2 // 3], "corrupt or truncated")
save("garbage.exr", rng.integers(0, 256, 3000, dtype=np.uint8).tobytes(), "not an OpenEXR file")
save("wrong_magic.exr", b"\x77" + good[1:], "not an OpenEXR file (bad magic number)")
save("text.exr", b"P3\n4 4\n255\n" + b"0 " * 48, "not an OpenEXR file")
# Valid header, corrupt chunks: zip and piz data overwritten, offsets pointing past the end,
# a chunk claiming another scanline, a chunk with a huge packed size.
ztab = header_end(zipped) + 8 * ((40 + 15) // 16)
save("corrupt_zip.exr", zipped[:ztab + 12] + bytes(rng.integers(0, 256, 200, dtype=np.uint8)) +
     zipped[ztab + 212:], "corrupt or truncated data")
ptab = header_end(piz) + 8 * ((40 + 31) // 32)
# PIZ has no check either: random bytes inside its Huffman stream may decode; a broken bitmap
# range (minNonZero > maxNonZero) at the start of the chunk data is detected.
save("corrupt_piz.exr", piz[:ptab + 8] + struct.pack("<HH", 0x2000, 0x0010) + piz[ptab + 12:],
     "corrupt or truncated data")
# Offsets past the end: OpenEXRCore rebuilds the table from the chunk leaders (recovered, 0).
save("bad_offsets.exr", good[:hend] + struct.pack("<Q", len(good) + 1000) * 3 + good[table:],
     "RECOVERED")
(first,) = struct.unpack_from("<Q", good, hend)
save("bad_chunk_y.exr", good[:first] + struct.pack("<i", 7777) + good[first + 4:],
     "corrupt or truncated")
save("bad_chunk_size.exr", good[:first + 4] + struct.pack("<i", 0x7FFFFFF0) + good[first + 8:],
     "corrupt or truncated")
# A data window of 1e6 x 1e6: refused by the default --max-memory before any allocation.
save("huge_window.exr", patch_attr(good, "dataWindow", struct.pack("<4i", 0, 0, 999999, 999999)),
     "data window 1000000x1000000 needs")
save("inverted_window.exr", patch_attr(good, "dataWindow", struct.pack("<4i", 10, 10, 2, 2)),
     "corrupt")
# Subsampled channels (patched: x/y sampling 2 in every entry of the channel list).
sub = bytearray(patch_attr(good, "dataWindow", struct.pack("<4i", 0, 0, 47, 39)))
key = sub.index(b"channels\0chlist\0") + len(b"channels\0chlist\0") + 4
while sub[key] != 0:
    key = sub.index(b"\0", key) + 1
    struct.pack_into("<ii", sub, key + 8, 2, 2)
    key += 16
save("subsampled.exr", bytes(sub), "subsampled")

# Deep, multi-view: valid files of kinds that are refused.
spec = oiio.ImageSpec(8, 6, 1, oiio.FLOAT)
spec.channelnames = ("Z",)
spec.deep = True
o = oiio.ImageOutput.create(f"{out}/deep.exr")
assert o.open(f"{out}/deep.exr", spec)
dd = oiio.DeepData()
dd.init(48, 1, (oiio.FLOAT,), ("Z",))
for i in range(48):
    dd.set_samples(i, 1)
    dd.set_deep_value(i, 0, 0, 1.0)
assert o.write_deep_image(dd)
o.close()
cases.append(("deep.exr", "holds deep data, which is not supported"))
write("multiview.exr", 8, 6, ["R", "G", "B"],
      attrs={"multiView": (oiio.TypeDesc("string[2]"), ("left", "right"))})
cases.append(("multiview.exr", "multi-view file (multiView attribute), which is not supported"))
# Missing channels: only R and G; only alpha.
write("only_rg.exr", 8, 6, ["R", "G"])
cases.append(("only_rg.exr", "no colour channels"))
write("only_a.exr", 8, 6, ["A"])
cases.append(("only_a.exr", "no colour channels"))
# AOV files that do not fit good.exr (48x40).
write("aov_small.exr", 47, 40, ["R", "G", "B"])
write("aov_tall.exr", 48, 41, ["R", "G", "B"])

with open(f"{out}/cases.tsv", "w") as f:
    for name, expect in cases:
        f.write(f"{name}\t{expect}\n")
