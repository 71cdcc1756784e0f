#!/usr/bin/python3
"""kernel_packing.py - what the MPS number density and the sum-form gradient make of a packing,
on exact point sets (no simulation).  Two questions behind the 3-D static column's deficit
(docs/results.md, "Why the 3-D fluid packs denser"):

1. Does another packing of the same density hold n = n0 at a smaller volume?  n / n0 of the
   face-centred and body-centred cubic lattices, a cubic one with every second layer offset by
   (l0/2, l0/2), the cubic lattice with Gaussian jitter, and a relaxed disordered packing
   (soft spheres of diameter l0, deterministic seed), all at one particle per l0^3; and the
   volume change that brings each back to n0, (n0 / n - 1) / beta with beta = d ln n / d ln rho.
2. What holds a free-surface particle up?  Its pressure is 0 (Dirichlet), so the sum form's
   acceleration is (d / n0) sum_j P_j (r_i - r_j) / r^2 W / rho, from the neighbours below;
   with the hydrostatic pressures of the layers under it (rho g (k - 1) l0 in layer k, the
   top layer k = 1) it is printed in units of g against the top layer's height h above the
   second, standing on top of a particle or in the hollow between four (2: between two).

The kernel is the code's, W(r) = re / (0.85 r + 0.15 re) - 1 (solver/kernel.h), re = 2.1 l0
unless --re.  Usage: kernel_packing.py [--re RE] [--liquid N]   (N: particles per side of the
disordered packing, 8 by default; its relaxation takes about a minute at 8)."""
import argparse
import numpy as np


def kern(r, re):
    return np.where(r < re, re / (0.85 * r + 0.15 * re) - 1, 0.0)


def lattice(kind, L=6):
    r = np.arange(-L, L + 1)
    g = np.array(np.meshgrid(r, r, r, indexing="ij")).reshape(3, -1).T.astype(float)
    if kind == "sc":
        return g
    if kind == "fcc":
        b = np.array([[0, 0, 0], [.5, .5, 0], [.5, 0, .5], [0, .5, .5]])
        return (g[:, None, :] + b[None]).reshape(-1, 3) * 4 ** (1 / 3)
    if kind == "bcc":
        b = np.array([[0, 0, 0], [.5, .5, .5]])
        return (g[:, None, :] + b[None]).reshape(-1, 3) * 2 ** (1 / 3)
    if kind == "offset":  # square layers, every second one shifted by (1/2, 1/2)
        return g + 0.5 * (np.abs(g[:, 2:3]) % 2) * np.array([1.0, 1.0, 0.0])
    raise ValueError(kind)


def n_at_centre(pts, re, samples=8, rng=None, sigma=0.0):
    """mean number density of the `samples` points nearest the origin (they must lie re inside
    the point set's edge)"""
    if sigma > 0:
        pts = pts + rng.normal(0.0, sigma, pts.shape)
    idx = np.argsort(np.linalg.norm(pts, axis=1))[:samples]
    out = []
    for i in idx:
        d = np.linalg.norm(pts - pts[i], axis=1)
        d[i] = np.inf
        out.append(kern(d, re).sum())
    return float(np.mean(out))


def relaxed(B, rng):
    """B^3 soft spheres of diameter 1 in a periodic box of side B, pushed apart from random
    places, then shaken and relaxed again; returns the points and their pair distances"""
    x = rng.uniform(0, B, (B ** 3, 3))

    def dists(x):
        D = x[:, None, :] - x[None, :, :]
        D -= B * np.round(D / B)
        R = np.linalg.norm(D, axis=2)
        np.fill_diagonal(R, np.inf)
        return D, R

    for it in range(400):
        D, R = dists(x)
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.where(R < 1.0, (1.0 - R) / R, 0.0) * 0.5
        x = (x + (c[:, :, None] * D).sum(1) + (rng.normal(0, 0.03, x.shape) if 150 <= it < 300 else 0)) % B
    return dists(x)[1]


def surface_push(dim, h, off, re, n0):
    L = 3
    r = np.arange(-L, L + 1)
    tot = 0.0
    for k in range(2, 2 + int(np.ceil(re)) + 1):
        dy = -(k - 2) - h
        if dim == 3:
            X, Z = np.meshgrid(r + off, r + off, indexing="ij")
            d = np.sqrt(X ** 2 + Z ** 2 + dy ** 2)
        else:
            d = np.sqrt((r + off) ** 2 + dy ** 2)
        tot += ((k - 1) * (-dy) / d ** 2 * kern(d, re)).sum()
    return dim / n0 * tot


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--re", type=float, default=2.1)
    ap.add_argument("--liquid", type=int, default=8)
    a = ap.parse_args()
    re, rng = a.re, np.random.default_rng(1)
    n0 = n_at_centre(lattice("sc"), re, samples=1)
    beta = np.log(n_at_centre(lattice("sc") * 0.995 ** (1 / 3), re, samples=1) / n0) / np.log(1 / 0.995)
    print("re = %g l0: cubic lattice n0 = %.4f, beta = d ln n / d ln rho = %.3f" % (re, n0, beta))
    print("1. packings of one particle per l0^3: n / n0, and the volume change back to n0")
    rows = [("face-centred cubic", n_at_centre(lattice("fcc"), re)),
            ("body-centred cubic", n_at_centre(lattice("bcc"), re)),
            ("cubic, every second layer offset (l0/2, l0/2)", n_at_centre(lattice("offset"), re)),
            ("cubic, jitter 0.05 l0 rms per axis", n_at_centre(lattice("sc", 12), re, 2000, rng, 0.05)),
            ("cubic, jitter 0.10 l0 rms per axis", n_at_centre(lattice("sc", 12), re, 2000, rng, 0.10))]
    R = relaxed(a.liquid, rng)
    rows.append(("relaxed disordered, %d particles (nearest neighbour median %.3f l0)" % (a.liquid ** 3, np.median(R.min(1))),
                 float(kern(R, re).sum(1).mean())))
    for name, n in rows:
        print("   %-66s n/n0 %.4f   volume %+.2f %%" % (name, n / n0, -100 * (n0 / n - 1) / beta))
    print("2. the sum form's upward acceleration of a free-surface particle, g, against its height h above the layer below")
    for dim in (2, 3):
        n0d = n0 if dim == 3 else n_at_centre(lattice("sc")[:, :2][np.abs(lattice("sc")[:, 2]) < 0.5], re, samples=1)
        for off, where in ((0.0, "on top"), (0.5, "in the hollow")):
            print("   %d-D, %-14s " % (dim, where) + "  ".join("h %.1f: %.3f" % (h, surface_push(dim, h, off, re, n0d))
                                                         for h in (1.0, 0.9, 0.8, 0.7, 0.6, 0.5)))


if __name__ == "__main__":
    main()
