# trace_check.py: numerical checks of eawtrace output, one subcommand per test (exit 1 on failure).
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exr_util as u  # noqa: E402

LIGHT = ["DiffDir", "DiffInd", "DiffCol", "GlossDir", "GlossInd", "GlossCol", "Emit", "Env"]
failures = 0


def check(cond, msg):
    global failures
    print(("ok: " if cond else "FAIL: ") + msg)
    if not cond:
        failures += 1


def done():
    sys.exit(1 if failures else 0)


def channels(path, blender_path):
    """Our channel list is a genuine Blender 3.4 file's list plus Variance.V."""
    ch, _ = u.load(path)
    bl, _ = u.load(blender_path)
    # The list below was read from tests/trace/data/blender34_passes.exr (Blender 3.4.1, Cycles,
    # every pass of the issue enabled); the file itself is compared too.
    ref = ["Combined.R", "Combined.G", "Combined.B", "Combined.A", "Denoising Albedo.R",
           "Denoising Albedo.G", "Denoising Albedo.B", "Denoising Depth.Z", "Denoising Normal.X",
           "Denoising Normal.Y", "Denoising Normal.Z", "Depth.Z", "DiffCol.R", "DiffCol.G",
           "DiffCol.B", "DiffDir.R", "DiffDir.G", "DiffDir.B", "DiffInd.R", "DiffInd.G",
           "DiffInd.B", "Emit.R", "Emit.G", "Emit.B", "Env.R", "Env.G", "Env.B", "GlossCol.R",
           "GlossCol.G", "GlossCol.B", "GlossDir.R", "GlossDir.G", "GlossDir.B", "GlossInd.R",
           "GlossInd.G", "GlossInd.B", "Normal.X", "Normal.Y", "Normal.Z", "Position.X",
           "Position.Y", "Position.Z"]
    ref = set("ViewLayer." + n for n in ref)
    check(set(bl) == ref, "the stored Blender file has the listed channels")
    check(set(ch) == ref | {"ViewLayer.Variance.V"},
          "channels = Blender's + Variance.V (extra %s, missing %s)"
          % (sorted(set(ch) - ref), sorted(ref - set(ch))))
    done()


def composition(path):
    ch, _ = u.load(path)
    c = u.vec(ch, "Combined", "RGB")
    v = {p: u.vec(ch, p, "RGB") for p in LIGHT}
    s = ((v["DiffDir"] + v["DiffInd"]) * v["DiffCol"] + (v["GlossDir"] + v["GlossInd"]) * v["GlossCol"]
         + v["Emit"] + v["Env"])
    err = np.abs(c - s) / (1e-3 + np.abs(c))
    check(err.max() < 1e-4, "%s: Combined = light passes composed, max rel. error %.2e"
          % (os.path.basename(path), err.max()))
    check(np.isfinite(c).all() and c.min() >= 0.0, "Combined finite and non-negative")
    check(float((c > 0).mean()) > 0.5, "most pixels lit")
    done()


def geometry(path, diffuse_only):
    """AOVs against the camera matrices: an independent check of Position, Depth, Normal and the
    camera-space conventions."""
    ch, spec = u.load(path)
    w2c = u.matrix(spec, "worldToCamera")
    w2n = u.matrix(spec, "worldToNDC")
    H, W = spec.height, spec.width
    P = u.vec(ch, "Position", "XYZ")
    depth = ch["ViewLayer.Depth.Z"]
    bg = depth >= 1e10
    fg = ~bg
    check(fg.any(), "some geometry")
    Ph = np.concatenate([P, np.ones((H, W, 1))], axis=-1)
    pc = Ph @ w2c
    check(np.allclose(pc[..., 2][fg], depth[fg], rtol=1e-4, atol=1e-4),
          "Depth.Z = planar camera depth of Position (worldToCamera z)")
    pn = Ph @ w2n
    x = pn[..., 0] / pn[..., 3]
    y = pn[..., 1] / pn[..., 3]
    xs, ys = np.meshgrid((np.arange(W) + 0.5) / W, (np.arange(H) + 0.5) / H)
    ex = np.abs(x - xs)[fg].max() * W
    ey = np.abs(y - ys)[fg].max() * H
    check(ex < 1e-2 and ey < 1e-2,
          "Position projects through worldToNDC to the pixel centre (max %.2g, %.2g px)" % (ex, ey))
    N = u.vec(ch, "Normal", "XYZ")
    n = np.linalg.norm(N, axis=-1)
    check(n.max() <= 1.0 + 1e-4, "Normal is an average of unit normals (|N| <= 1)")
    if diffuse_only:
        # The box is flat faces only: most pixels see one face, whose normal is unit.
        check(float((np.abs(n[fg] - 1) < 1e-3).mean()) > 0.5, "Normal is unit where a pixel sees one face")
        # Without mirrors the first non-specular surface is the first hit, so Denoising Normal
        # is Normal rotated into camera space (averaging commutes with the rotation).
        dn = u.vec(ch, "Denoising Normal", "XYZ")
        rot = N @ w2c[:3, :3]
        e = np.abs(dn - rot).max()
        check(e < 1e-4, "Denoising Normal = Normal in camera space (x right, y up, z forward), max %.2g" % e)
        # Visible surfaces face the camera, so no normal points along the view axis (z > 0);
        # walls parallel to the axis have z = 0.
        check(dn[..., 2][fg].max() < 1e-5, "Denoising Normal z <= 0 on visible surfaces")
        check(float((dn[..., 2][fg] < -0.5).mean()) > 0.2, "the back wall has z < 0: z points into the scene")
        a = u.vec(ch, "Denoising Albedo", "RGB")
        dc = u.vec(ch, "DiffCol", "RGB")
        e = np.abs(a - dc)[fg].max()
        check(e < 1e-5, "Denoising Albedo = DiffCol on diffuse geometry, max %.2g" % e)
    done()


def background(path):
    """Pixels that see no geometry hold what Blender 3.4 writes there."""
    ch, _ = u.load(path)
    depth = ch["ViewLayer.Depth.Z"]
    bg = depth >= 1e10
    check(float(bg.mean()) > 0.1, "a good part of the frame is background (%.0f%%)" % (100 * bg.mean()))
    check(np.all(depth[bg] == np.float32(1e10)), "Depth is exactly 1e10 there, not inf")
    # Pure background: the pixel centre and every sample missed (use the row above the horizon).
    env = u.vec(ch, "Env", "RGB")
    pure = bg & (u.vec(ch, "DiffCol", "RGB").max(axis=-1) == 0) & (u.vec(ch, "GlossCol", "RGB").max(axis=-1) == 0)
    check(float(pure.mean()) > 0.1, "pure background pixels exist")
    zero = ["Position", "Normal", "Denoising Normal"]
    for p in zero:
        check(np.all(u.vec(ch, p, "XYZ")[pure] == 0), "%s is 0 on background" % p)
    check(np.all(ch["ViewLayer.Denoising Depth.Z"][pure] == 0), "Denoising Depth is 0 on background")
    for p in ["DiffDir", "DiffInd", "DiffCol", "GlossDir", "GlossInd", "GlossCol", "Emit"]:
        check(np.all(u.vec(ch, p, "RGB")[pure] == 0), "%s is 0 on background" % p)
    c = u.vec(ch, "Combined", "RGB")
    a = u.vec(ch, "Denoising Albedo", "RGB")
    check(np.all(env[pure] > 0), "Env holds the (non-zero) background radiance")
    check(np.array_equal(c[pure], env[pure]) and np.array_equal(a[pure], env[pure]),
          "Combined = Denoising Albedo = Env on background")
    check(np.all(ch["ViewLayer.Combined.A"] == 1), "alpha is 1 (opaque film, Blender's default)")
    check(np.all(ch["ViewLayer.Variance.V"][pure] >= 0), "variance defined on background")
    done()


def furnace(path, rho, le):
    """Closed diffuse enclosure: every pixel sees Le / (1 - rho) (the Neumann series)."""
    ch, _ = u.load(path)
    c = u.vec(ch, "Combined", "RGB")
    L = u.lum(c)
    var = ch["ViewLayer.Variance.V"]
    want = le / (1.0 - rho)
    n = L.size
    se = np.sqrt(var.sum()) / n
    mean = L.mean()
    check(abs(mean - want) < 4 * se + 1e-6,
          "image mean %.5f vs analytic %.5f: %.2f standard errors (se %.2g)"
          % (mean, want, (mean - want) / se, se))
    z = (L - want) / np.sqrt(var)
    check(np.abs(z).max() < 6, "every pixel within 6 sigma (max %.2f)" % np.abs(z).max())
    check(0.7 < (z ** 2).mean() < 1.5, "per-pixel z^2 averages to ~1: %.3f (variance estimate sound)"
          % (z ** 2).mean())
    check(np.allclose(c[..., 0], c[..., 1]) and np.allclose(c[..., 1], c[..., 2]), "grey stays grey")
    done()


def mean_match(a_path, b_path):
    """Two independent renders at different spp estimate the same image: per-pixel differences
    are consistent with the variances they report."""
    a, _ = u.load(a_path)
    b, _ = u.load(b_path)
    la, lb = u.lum(u.vec(a, "Combined", "RGB")), u.lum(u.vec(b, "Combined", "RGB"))
    va, vb = a["ViewLayer.Variance.V"], b["ViewLayer.Variance.V"]
    ok = (va + vb) > 0
    z = (la - lb)[ok] / np.sqrt(va + vb)[ok]
    n = z.size
    gz = (la - lb).sum() / np.sqrt((va + vb).sum())
    check(abs(gz) < 4, "image means agree: %.2f standard errors" % gz)
    check(float((np.abs(z) < 3).mean()) > 0.97, "%.1f%% of pixels within 3 sigma" % (100 * (np.abs(z) < 3).mean()))
    # Heavy-tailed path samples make the 64-spp variance estimate itself noisy: accept z^2 in
    # a band around 1 rather than a chi-square quantile.
    check(0.6 < (z ** 2).mean() < 1.6, "mean z^2 = %.3f over %d pixels" % ((z ** 2).mean(), n))
    done()


def convergence(ref_path, *groups):
    """RMSE against the reference halves (+-20%) for every 4x spp. Each group is a comma list of
    renders at one spp with different seeds: their MSEs are averaged, since one tiny image's RMSE
    is itself too noisy to compare. The reference's own variance is subtracted from the MSE so
    that its noise does not flatten the last step. Pixels that see an emitter are left out: the
    anti-aliasing noise of an edge 25x brighter than the room dominates a tiny image's MSE in a
    handful of pixels, which makes the MSE itself too noisy to compare."""
    ref, _ = u.load(ref_path)
    keep = u.lum(u.vec(ref, "Emit", "RGB")) == 0
    lr = u.lum(u.vec(ref, "Combined", "RGB"))[keep]
    vref = ref["ViewLayer.Variance.V"][keep].mean()
    rm = []
    for g in groups:
        mses = []
        for p in g.split(","):
            ch, _ = u.load(p)
            mses.append(((u.lum(u.vec(ch, "Combined", "RGB"))[keep] - lr) ** 2).mean())
        rm.append(np.sqrt(max(np.mean(mses) - vref, 0.0)))
        print("%s (+%d more): RMSE %.5f" % (os.path.basename(g.split(",")[0]), len(mses) - 1, rm[-1]))
    for i in range(len(rm) - 1):
        r = rm[i] / rm[i + 1]
        check(1.6 <= r <= 2.4, "RMSE ratio group %d / group %d = %.3f (want 2 +- 20%%)" % (i, i + 1, r))
    done()


def attrs(path, *need):
    _, spec = u.load(path)
    for name in need:
        check(spec.getattribute(name) is not None, "attribute %s present" % name)
    for name in ("worldToCamera", "worldToNDC"):
        m = u.matrix(spec, name)
        check(m.shape == (4, 4) and np.isfinite(m).all(), "%s is a finite 4x4 matrix" % name)
    r = u.matrix(spec, "worldToCamera")[:3, :3]
    check(np.allclose(r @ r.T, np.eye(3), atol=1e-5), "worldToCamera's rotation is orthonormal")
    done()


def differ(a_path, b_path):
    a, _ = u.load(a_path)
    b, _ = u.load(b_path)
    la, lb = u.lum(u.vec(a, "Combined", "RGB")), u.lum(u.vec(b, "Combined", "RGB"))
    frac = float((la != lb).mean())
    check(frac > 0.5, "%.0f%% of pixels differ" % (100 * frac))
    done()


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    fn = {"channels": channels, "composition": composition, "geometry": geometry,
          "background": background, "furnace": furnace, "mean-match": mean_match,
          "convergence": convergence, "attrs": attrs, "differ": differ}[cmd]
    if cmd == "furnace":
        args = [args[0], float(args[1]), float(args[2])]
    if cmd == "geometry":
        args = [args[0], args[1] == "1"]
    fn(*args)
