"""flip_ref.py: a second, plain numpy/scipy LDR-FLIP (Andersson et al. 2020) for the tests.

It follows the paper's pipeline with full 2D kernels built on a grid and scipy's correlate with
edge replication, in float64, to check src/metrics.c's separable float implementation.
flip(ref, test, ppd) takes HxWx3 sRGB-encoded arrays in [0,1] and returns the error map.
"""
import numpy as np
from scipy import ndimage

M = np.array([[0.4123908, 0.3575843, 0.1804808],
              [0.2126390, 0.7151687, 0.0721923],
              [0.0193308, 0.1191948, 0.9505322]])
# sRGB (IEC 61966-2-1) primaries and D65 white; white = M @ (1,1,1)
WHITE = M.sum(axis=1)


def lin(c):
    return np.where(c > 0.04045, ((c + 0.055) / 1.055) ** 2.4, c / 12.92)


def to_ycxcz(srgb):
    xyz = lin(np.clip(srgb, 0, 1)) @ M.T / WHITE
    return np.stack([116 * xyz[..., 1] - 16, 500 * (xyz[..., 0] - xyz[..., 1]),
                     200 * (xyz[..., 1] - xyz[..., 2])], axis=-1)


def hunt_lab(rgb):
    t = rgb @ M.T / WHITE
    d = 6 / 29
    f = np.where(t > d ** 3, np.cbrt(t), t / (3 * d * d) + 4 / 29)
    L = 116 * f[..., 1] - 16
    return np.stack([L, 0.01 * L * 500 * (f[..., 0] - f[..., 1]),
                     0.01 * L * 200 * (f[..., 1] - f[..., 2])], axis=-1)


def hyab(a, b):
    d = a - b
    return np.abs(d[..., 0]) + np.hypot(d[..., 1], d[..., 2])


def csf_kernels(ppd):
    params = [(1, 0.0047, 0, 1e-5), (1, 0.0053, 0, 1e-5), (34.1, 0.04, 13.5, 0.025)]
    r = int(np.ceil(3 * np.sqrt(0.04 / (2 * np.pi ** 2)) * ppd))
    y, x = np.mgrid[-r:r + 1, -r:r + 1] / ppd
    z = x * x + y * y
    ks = []
    for a1, b1, a2, b2 in params:
        k = a1 * np.sqrt(np.pi / b1) * np.exp(-np.pi ** 2 * z / b1) + \
            a2 * np.sqrt(np.pi / b2) * np.exp(-np.pi ** 2 * z / b2)
        ks.append(k / k.sum())
    return ks


def feature_kernels(ppd):
    sd = 0.5 * 0.082 * ppd
    r = int(np.ceil(3 * sd))
    y, x = np.mgrid[-r:r + 1, -r:r + 1].astype(np.float64)
    g = np.exp(-(x * x + y * y) / (2 * sd * sd))
    out = []
    for k in (-x * g, (x * x / (sd * sd) - 1) * g):
        k = np.where(k < 0, k / -k[k < 0].sum(), k / k[k > 0].sum())
        out.append(k)
    return out  # edge, point (x direction; transpose for y)


def flip(ref, test, ppd=67.02064327658226):
    ks = csf_kernels(ppd)
    imgs = [to_ycxcz(ref), to_ycxcz(test)]
    labs = []
    for img in imgs:
        f = np.stack([ndimage.correlate(img[..., c], ks[c], mode="nearest") for c in range(3)], -1)
        y = (f[..., 0] + 16) / 116
        xyz = np.stack([y + f[..., 1] / 500, y, y - f[..., 2] / 200], -1) * WHITE
        rgb = np.clip(xyz @ np.linalg.inv(M).T, 0, 1)
        labs.append(hunt_lab(rgb))
    cmax = hyab(hunt_lab(np.array([0.0, 1, 0])), hunt_lab(np.array([0.0, 0, 1]))) ** 0.7
    dc = hyab(labs[0], labs[1]) ** 0.7
    pc, pt = 0.4 * cmax, 0.95
    ec = np.where(dc < pc, pt / pc * dc, pt + (dc - pc) / (cmax - pc) * (1 - pt))
    edge, point = feature_kernels(ppd)
    feats = []
    for img in imgs:
        yn = (img[..., 0] + 16) / 116
        e = np.hypot(ndimage.correlate(yn, edge, mode="nearest"),
                     ndimage.correlate(yn, edge.T, mode="nearest"))
        p = np.hypot(ndimage.correlate(yn, point, mode="nearest"),
                     ndimage.correlate(yn, point.T, mode="nearest"))
        feats.append((e, p))
    df = np.maximum(np.abs(feats[0][0] - feats[1][0]), np.abs(feats[0][1] - feats[1][1]))
    df = (df / np.sqrt(2)) ** 0.5
    return ec ** (1 - df)
