#!/usr/bin/python3
"""surface_flicker.py - how often fluid particles change their free-surface flag from one step to
the next, and how the pressure near a point alternates with it (docs/results.md, "Sampling the
probes at every step").  Needs a snapshot at every step (RUNDIR/snap, from a run with
--set time.snapshot_interval=DT, DT below the smallest step).

Over the snapshots with T0 <= t <= T1:
  flips      fluid particles whose flag differs from the snapshot before, per step, and the
             share of those undone at the next step (flicker)
  alternation at the point X Y: A_k = |P_k+1 - 2 P_k + P_k-1| / 4, P_k the mean pressure of the
             fluid particles within R of the point; its mean over the steps by the number of
             flips within D of the point (0, 1-2, 3-5, 6 or more)

Usage: surface_flicker.py RUNDIR T0 T1 [X Y [R D]]   (2-D; X Y 0 0.03 m, R 0.03 m, D 0.15 m:
the left wall of the 2-D tank, 30 mm above the floor).  Exit 2 on bad usage."""
import glob
import sys

import h5py
import numpy


def main(argv):
    if len(argv) not in (4, 6, 8):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        run, t0, t1 = argv[1], float(argv[2]), float(argv[3])
        x0, y0 = (float(argv[4]), float(argv[5])) if len(argv) >= 6 else (0.0, 0.03)
        rad, near = (float(argv[6]), float(argv[7])) if len(argv) == 8 else (0.03, 0.15)
    except ValueError:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    T, P, flips, local, surf = [], [], [], [], []
    prev = None
    for fn in sorted(glob.glob(run + "/snap/snap_*.h5")):
        with h5py.File(fn, "r") as f:
            t = float(f.attrs["time"][0])
            if t < t0 or t > t1:
                continue
            x, p, sf, ty = f["position"][:], f["pressure"][:], f["surface"][:] != 0, f["type"][:]
        fl = ty == 0
        d2 = (x[:, 0] - x0) ** 2 + (x[:, 1] - y0) ** 2
        m = fl & (d2 < rad * rad)
        T.append(t)
        P.append(p[m].mean() if m.any() else numpy.nan)
        ch = fl & (sf != prev) if prev is not None else numpy.zeros(len(sf), bool)
        flips.append(ch)
        local.append(int((ch & (d2 < near * near)).sum()))
        surf.append(int((fl & sf).sum()))
        prev = sf
    if len(T) < 5:
        print("surface_flicker.py: fewer than 5 snapshots in %g..%g s under %s/snap" % (t0, t1, run), file=sys.stderr)
        return 2
    ch = numpy.array(flips[1:])
    n = int(ch.sum())
    undone = int((ch[:-1] & ch[1:]).sum())
    steps = numpy.diff(T)
    print("snapshots %d, %.3g..%.3g s, median interval %.3g s" % (len(T), T[0], T[-1], numpy.median(steps)))
    print("fluid particles on the surface: %.1f a snapshot; flag changes: %.2f a step, %.0f %% undone at the next step"
          % (numpy.mean(surf), n / len(ch), 100.0 * undone / n if n else 0.0))
    P, loc = numpy.array(P), numpy.array(local)
    A, loc = numpy.abs(P[2:] - 2 * P[1:-1] + P[:-2]) / 4, loc[1:-1]
    print("alternation at (%g, %g) m (fluid within %g m) against the flag changes within %g m:" % (x0, y0, rad, near))
    for lo, hi in ((0, 0), (1, 2), (3, 5), (6, 10 ** 9)):
        s = (loc >= lo) & (loc <= hi) & numpy.isfinite(A)
        if s.any():
            print("  %s changes: %5d steps, mean alternation %.1f Pa"
                  % ("%d" % lo if lo == hi else "%d-%d" % (lo, hi) if hi < 10 ** 9 else "%d+" % lo, s.sum(), A[s].mean()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
