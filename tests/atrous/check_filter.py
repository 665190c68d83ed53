# check_filter.py: compares eaw_filter (through driver) with an independent numpy evaluation of
# the DESIGN "filter contract (literal mode)" and the documented non-finite rules.
# usage: /usr/bin/python3 check_filter.py DRIVER ISA[,ISA...] [THREADS [SAME]]
# Exit 0 when every case is within 1e-5 x (finite input colour range) for every ISA that the
# CPU supports, 1 otherwise. SAME = groups of ISA:THREADS,ISA:THREADS,... separated by "/":
# the runs of each group must also give byte-identical output on every case.
import math
import os
import subprocess
import sys

import numpy as np

K = np.array([1.0, 4.0, 6.0, 4.0, 1.0]) / 16.0  # B3 spline (Dammertz et al. 2010)
EAW_ERR_ISA = 10


def shifted(a, oy, ox):
    """out[..., y, x] = a[..., y + oy, x + ox] where that is inside, and an inside-mask."""
    H, W = a.shape[-2:]
    out = np.zeros_like(a)
    inside = np.zeros((H, W), bool)
    y0, y1 = max(0, -oy), min(H, H - oy)
    x0, x1 = max(0, -ox), min(W, W - ox)
    if y0 < y1 and x0 < x1:
        out[..., y0:y1, x0:x1] = a[..., y0 + oy:y1 + oy, x0 + ox:x1 + ox]
        inside[y0:y1, x0:x1] = True
    return out, inside


def eaw_numpy(c, nrm, pos, levels, sc, sn, sp):
    c = c.astype(np.float64)
    use_c = math.isfinite(sc)
    nrm = nrm.astype(np.float64) if nrm is not None and math.isfinite(sn) else None
    pos = pos.astype(np.float64) if pos is not None and math.isfinite(sp) else None
    guides = [g for g in (nrm, pos) if g is not None]
    gfin = np.ones(c.shape[1:], bool)
    for g in guides:
        gfin &= np.isfinite(g).all(0)
    for i in range(levels):
        s = 2 ** i
        cfin = np.isfinite(c).all(0)
        num = np.zeros_like(c)
        den = np.zeros(c.shape[1:])
        rnum = np.zeros_like(c)
        rden = np.zeros(c.shape[1:])
        for dy in range(-2, 3):
            for dx in range(-2, 3):
                hw = K[dy + 2] * K[dx + 2]
                cq, inside = shifted(c, dy * s, dx * s)
                cqfin = np.isfinite(cq).all(0) & inside
                if dx == 0 and dy == 0:
                    w = np.where(cfin, hw, 0.0)
                else:
                    ok = cqfin & cfin
                    lw = np.zeros(c.shape[1:])  # log of w_c * w_n * w_p
                    if use_c:
                        lw -= ((c - cq) ** 2).sum(0) / sc ** 2
                    if nrm is not None:
                        nq, _ = shifted(nrm, dy * s, dx * s)
                        ok &= np.isfinite(nq).all(0)
                        lw -= ((nrm - nq) ** 2).sum(0) / (s * s * sn * sn)
                    if pos is not None:
                        pq, _ = shifted(pos, dy * s, dx * s)
                        ok &= np.isfinite(pq).all(0)
                        lw -= ((pos - pq) ** 2).sum(0) / sp ** 2
                    w = np.where(ok, hw * np.exp(np.where(ok, lw, 0.0)), 0.0)
                    rw = np.where(cqfin, hw, 0.0)
                    rnum += rw * np.where(cqfin, cq, 0.0)
                    rden += rw
                num += w * np.where(w > 0, cq, 0.0)
                den += w
        filt = num / np.where(den > 0, den, 1.0)
        rep = np.where(rden > 0, rnum / np.where(rden > 0, rden, 1.0), c)
        keep = cfin & ~gfin  # finite colour, undefined guide distance: passes through
        c = np.where(cfin & gfin, filt, np.where(keep, c, rep))
    return c


def make_case(rng, name, W, H, kind="random", has_n=True, has_p=True, nonfinite=False,
              big_pos=False):
    if kind == "random":
        col = rng.random((3, H, W)) * 2.0
    elif kind == "hdr":
        col = np.exp(rng.normal(0, 2, (3, H, W)))
    else:  # structured: two regions with an edge, a bright spot, plus noise
        yy, xx = np.mgrid[0:H, 0:W]
        edge = (xx + 0.5 * yy > W * 0.6).astype(float)
        col = np.stack([0.2 + 0.7 * edge, 0.5 - 0.3 * edge, 0.1 + 0.2 * edge])
        col[:, H // 3, W // 4] = 8.0
        col = col + rng.normal(0, 0.05, col.shape)
    nrm = pos = None
    if has_n:
        nrm = rng.normal(0, 1, (3, H, W))
        nrm /= np.linalg.norm(nrm, axis=0)
        if kind == "structured":
            yy, xx = np.mgrid[0:H, 0:W]
            nrm = np.where((xx + 0.5 * yy > W * 0.6)[None], [[[0.0]], [[0.0]], [[1.0]]],
                           [[[0.0]], [[1.0]], [[0.0]]])
    if has_p:
        pos = rng.normal(0, 1, (3, H, W))
        if big_pos:
            pos = 1.0e6 + 0.3 * pos
    if nonfinite:
        for a in [col] + ([nrm] if nrm is not None else []) + ([pos] if pos is not None else []):
            flat = a.reshape(-1)
            idx = rng.choice(flat.size, max(1, flat.size // 40), replace=False)
            flat[idx[0::3]] = np.nan
            flat[idx[1::3]] = np.inf
            flat[idx[2::3]] = -np.inf
        col[:, 0:3, 0:3] = np.nan  # a corner block: repaired at later levels
    f32 = lambda a: None if a is None else a.astype(np.float32)
    return name, W, H, f32(col), f32(nrm), f32(pos)


def cases():
    rng = np.random.default_rng(20261213)
    out = []
    for W, H in [(17, 13), (32, 29)]:
        for lv, sig in [(1, (0.5, 0.3, 1.0)), (3, (1.0, 0.1, 0.7)), (5, (0.4, 0.2, 2.0))]:
            out.append((make_case(rng, f"rand{W}x{H}", W, H), lv, sig))
    out.append((make_case(rng, "noaov", 32, 29, has_n=False, has_p=False), 4, (0.6, 0.1, 1.0)))
    out.append((make_case(rng, "normal-only", 17, 13, has_p=False), 5, (0.8, 0.3, 1.0)))
    out.append((make_case(rng, "position-only", 17, 13, has_n=False), 5, (0.8, 0.3, 0.5)))
    out.append((make_case(rng, "atrous-plain", 32, 29, has_n=False, has_p=False), 5,
                (math.inf, 0.1, 1.0)))
    out.append((make_case(rng, "all-inf", 17, 13), 4, (math.inf, math.inf, math.inf)))
    out.append((make_case(rng, "c-inf", 17, 13), 3, (math.inf, 0.2, 1.0)))
    out.append((make_case(rng, "step>image", 7, 5), 6, (1.0, 0.2, 1.0)))
    out.append((make_case(rng, "1x9", 1, 9), 3, (0.7, 0.2, 1.0)))
    out.append((make_case(rng, "9x1", 9, 1), 3, (0.7, 0.2, 1.0)))
    out.append((make_case(rng, "1x1", 1, 1), 2, (0.7, 0.2, 1.0)))
    out.append((make_case(rng, "hdr", 32, 29, kind="hdr"), 5, (2.0, 0.2, 1.0)))
    out.append((make_case(rng, "edges", 40, 33, kind="structured"), 5, (0.3, 0.2, 1.5)))
    out.append((make_case(rng, "big-position", 17, 13, big_pos=True), 4, (1.0, 0.3, 0.4)))
    out.append((make_case(rng, "nonfinite", 32, 29, nonfinite=True), 4, (0.7, 0.2, 1.0)))
    out.append((make_case(rng, "nonfinite-noaov", 17, 13, has_n=False, has_p=False,
                          nonfinite=True), 3, (0.7, 0.2, 1.0)))
    # Wide enough that the fast kernels' unchecked interior runs at every level.
    out.append((make_case(rng, "rand150x61", 150, 61), 5, (0.5, 0.2, 1.0)))
    out.append((make_case(rng, "edges201x150", 201, 150, kind="structured"), 5, (0.2, 0.1, 1.0)))
    out.append((make_case(rng, "hdr160x90", 160, 90, kind="hdr"), 4, (1.0, 0.3, 2.0)))
    out.append((make_case(rng, "c-only130x40", 130, 40, has_n=False, has_p=False), 5,
                (0.3, 0.1, 1.0)))
    out.append((make_case(rng, "nonfinite131x70", 131, 70, nonfinite=True), 4, (0.7, 0.2, 1.0)))
    return out


def main():
    driver, isas = sys.argv[1], sys.argv[2].split(",")
    threads = sys.argv[3] if len(sys.argv) > 3 else "2"
    groups = [g.split(",") for g in sys.argv[4].split("/")] if len(sys.argv) > 4 else []
    checked = [f"{isa}:{threads}" for isa in isas]
    configs = checked + [c for g in groups for c in g if c not in checked]
    fails = 0
    for (name, W, H, col, nrm, pos), levels, (sc, sn, sp) in cases():
        planes = [col] + [a for a in (nrm, pos) if a is not None]
        np.concatenate([a.reshape(-1) for a in planes]).astype("<f4").tofile("in.raw")
        with np.errstate(all="ignore"):
            want = eaw_numpy(col, nrm, pos, levels, sc, sn, sp)
        fin = col[np.isfinite(col)]
        rng_ = float(fin.max() - fin.min()) if fin.size else 1.0
        tol = 1e-5 * max(rng_, 1e-30)
        args = [driver, str(W), str(H), str(levels), repr(sc), repr(sn), repr(sp),
                str(int(nrm is not None)), str(int(pos is not None)), "in.raw", "out"] + configs
        p = subprocess.run(args, capture_output=True, text=True)
        if p.returncode != 0:
            print(f"FAIL {name}: driver exit {p.returncode}: {p.stdout}{p.stderr}")
            fails += 1
            continue
        status = {}
        for line in p.stdout.splitlines():
            k, rest = line.split(" ", 1)
            status[configs[int(k)]] = (int(k), rest)
        outs = {}
        for cfg in configs:
            k, rest = status[cfg]
            code = int(rest.split()[1])
            if code == EAW_ERR_ISA:
                print(f"skip {name} {cfg}: not supported by this CPU")
                continue
            if code != 0:
                print(f"FAIL {name} {cfg}: {rest}")
                fails += 1
                continue
            raw = open(f"out.{k}.raw", "rb").read()
            outs[cfg] = raw
            if cfg not in checked:
                continue
            got = np.frombuffer(raw, "<f4").reshape(3, H, W).astype(np.float64)
            nf_want = int((~np.isfinite(col)).sum())
            nf_got = int(rest.split("nonfinite ")[1].split()[0])
            same_nonfinite = np.array_equal(np.isfinite(got), np.isfinite(want))
            both = np.isfinite(got) & np.isfinite(want)
            err = float(np.abs(got - want)[both].max()) if both.any() else 0.0
            ok = err <= tol and same_nonfinite and nf_got == nf_want
            print(f"{'ok  ' if ok else 'FAIL'} {name:16s} {cfg:11s} levels {levels} "
                  f"sigma {sc},{sn},{sp}: max|diff| {err:.3g} (tol {tol:.3g}), "
                  f"nonfinite in {nf_got}/{nf_want}, non-finite out "
                  f"{int((~np.isfinite(got)).sum())}/{int((~np.isfinite(want)).sum())}")
            fails += not ok
        for g in groups:
            group = [c for c in g if c in outs]
            if group:
                differ = [c for c in group if outs[c] != outs[group[0]]]
                print(f"{'ok  ' if not differ else 'FAIL'} {name:16s} identical bytes: "
                      f"{', '.join(group)}" +
                      (f"; differ from {group[0]}: {differ}" if differ else ""))
                fails += bool(differ)
    os.remove("in.raw")
    print(f"{fails} failure(s)")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
