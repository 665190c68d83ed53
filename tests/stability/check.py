# check.py: checks on eawdenoise outputs for test_numeric.sh, computed independently in numpy.
# Usage: check.py LISTFILE, each line "NAME CHECK ARGS..." with CHECK one of
#   finite OUT | half OUT | plain IN OUT LEVELS | same IN OUT
# prints "ok: NAME" or "FAIL: NAME ..." per line; exit 1 if any failed (one interpreter start).
import sys
import numpy as np
import OpenImageIO as oiio


def read(path):
    i = oiio.ImageInput.open(path)
    assert i, oiio.geterror()
    spec = i.spec()
    px = i.read_image(oiio.FLOAT)
    fmts = [str(f) for f in spec.channelformats] or [str(spec.format)] * spec.nchannels
    names = list(spec.channelnames)
    i.close()
    return {n: px[..., k] for k, n in enumerate(names)}, dict(zip(names, fmts))


def plain_atrous(img, levels):
    """B3 a-trous without edge stopping; out-of-image taps dropped and the rest renormalised."""
    k = np.array([1, 4, 6, 4, 1], float) / 16
    a = img.astype(float)
    for lev in range(levels):
        s = 2 ** lev
        for axis in (1, 0):
            n = a.shape[axis]
            acc = np.zeros_like(a)
            ws = np.zeros(n)
            for i, kv in zip(range(-2, 3), k):
                idx = np.arange(n) + i * s
                ok = (idx >= 0) & (idx < n)
                src = np.take(a, np.clip(idx, 0, n - 1), axis=axis)
                shape = [1, 1]
                shape[axis] = n
                acc += kv * src * ok.reshape(shape)
                ws += kv * ok
            shape = [1, 1]
            shape[axis] = n
            a = acc / ws.reshape(shape)
    return a


def check(argv):
    mode = argv[0]
    if mode == "finite":
        ch, _ = read(argv[1])
        bad = sum(int((~np.isfinite(ch[n])).sum()) for n in "RGB")
        return bad == 0, f"non-finite output samples: {bad}"
    if mode == "half":
        ch, fmt = read(argv[1])
        ok = all(fmt[n] == "half" for n in "RGB")
        r, g, b = ch["R"], ch["G"], ch["B"]
        # IEEE round-to-nearest float->half: >= 65520 is +Inf, 65504 is the largest finite half.
        ok = ok and np.all(np.isposinf(r)) and np.all(np.isposinf(g)) and np.all(b == 65504)
        return bool(ok), f"types {fmt} R {r.flat[0]} G {g.flat[0]} B {b.flat[0]}"
    if mode == "plain":
        src, _ = read(argv[1])
        out, _ = read(argv[2])
        levels = int(argv[3])
        worst = 0.0
        for n in "RGB":
            ref = plain_atrous(src[n], levels)
            worst = max(worst, float(np.max(np.abs(out[n] - ref) / (np.abs(ref) + 1e-3))))
        return worst <= 1e-4, f"max relative difference to numpy plain a-trous {worst:.3g}"
    if mode == "same":
        a, _ = read(argv[1])
        b, _ = read(argv[2])
        worst = max(float(np.max(np.abs(a[n] - b[n]))) for n in "RGB")
        return worst <= 1e-6, f"max difference {worst:.3g}"
    return False, "unknown check"


failed = 0
for line in open(sys.argv[1]):
    f = line.split()
    if not f:
        continue
    try:
        good, msg = check(f[1:])
    except Exception as e:  # a missing or unreadable output is a failure of that check
        good, msg = False, repr(e)
    print(("ok: " if good else "FAIL: ") + f[0] + ": " + msg)
    failed += not good
sys.exit(1 if failed else 0)
