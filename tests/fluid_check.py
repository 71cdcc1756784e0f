"""fluid_check.py - verification of fluid runs against references (used by test_fluid.sh).

Reads a run directory (snapshots, probes.h5) with h5py and prints PASS/FAIL lines plus '# '
lines with the measured numbers.  Run with Debian's /usr/bin/python3 (python3-h5py).

  hydro RUNDIR H L T0 TOL_L2 TOL_F   column at rest: over snapshots with t >= T0, the time-averaged
                                      pressure of each fluid particle against rho g (H - y) (relative
                                      L2 error) and the pressure force on the floor against the weight
  dambreak RUNDIR A TOL               surge front x(t) / a against Martin & Moyce Table 2
  slosh RUNDIR T1 TOL T0              first-mode period from the wave probe after T0 against T1
  contained RUNDIR X0 X1 Y0 MARGIN    every fluid particle of every snapshot within the tank
"""
import glob
import math
import sys

import h5py
import numpy as np

RHO, G = 998.0, 9.81


def snaps(run):
    for f in sorted(glob.glob(run + "/snap/snap_*.h5")):
        with h5py.File(f, "r") as h:
            yield (float(np.ravel(h.attrs["time"])[0]), h["position"][:], h["velocity"][:], h["pressure"][:],
                   h["type"][:], h["surface"][:])


def report(ok, name, detail):
    print(("PASS " if ok else "FAIL ") + name + ("" if ok else ": " + detail))


def hydro(run, H, L, t0, tol_l2, tol_f):
    acc, n, force, nf = None, 0, 0.0, 0
    for t, x, v, p, ty, s in snaps(run):
        if t < t0:
            continue
        fl = ty == 0
        acc = p[fl].copy() if acc is None else acc + p[fl]
        y = x[fl, 1]
        n += 1
        # floor force per unit width: P(0) of each bottom column from the lowest fluid particle
        # and the wall particle below it (mean of y = +l0/2 and -l0/2), times the spacing
        wall = (ty == 1) & (x[:, 1] < 0) & (x[:, 1] > -l0(x, ty)) & (x[:, 0] > 0) & (x[:, 0] < L)
        force += p[wall].sum() * l0(x, ty)
        nf += 1
    if n == 0:
        report(False, "hydrostatic: settled snapshots", "none after t = %g" % t0)
        return
    pm = acc / n
    ph = RHO * G * (H - y)
    e = math.sqrt(np.mean((pm - ph) ** 2) / np.mean(ph ** 2))
    weight = RHO * G * H * L
    # wall particles sit at y = -l0/2: their pressure is rho g (H + l0/2); the floor sees rho g H
    f = force / nf * H / (H + 0.5 * l0(x, ty))
    print("# hydrostatic: time-averaged pressure over %d snapshots (t >= %g s): relative L2 error %.4f" % (n, t0, e))
    print("# hydrostatic: floor force %.3f N/m, weight rho g h L %.3f N/m: %+.2f %%" % (f, weight, 100 * (f / weight - 1)))
    report(e < tol_l2, "hydrostatic pressure L2 error < %g" % tol_l2, "%.4f" % e)
    report(abs(f / weight - 1) < tol_f, "floor force equals the weight within %g %%" % (100 * tol_f), "%+.2f %%" % (100 * (f / weight - 1)))


_l0 = {}


def l0(x, ty):
    if "v" not in _l0:
        w = np.sort(np.unique(np.round(x[ty != 0, 1], 9)))
        _l0["v"] = float(np.min(np.diff(w)))
    return _l0["v"]


def dambreak(run, a, tol):
    ref = []
    for line in open(sys.path[0] + "/../../shared/refdata/martin_moyce_1952.csv"):
        if line.startswith("surge,"):
            _, T, Z = line.strip().split(",")
            ref.append((float(T), float(Z)))
    ts, zs = [], []
    for t, x, v, p, ty, s in snaps(run):
        fl = ty == 0
        front = x[fl, 0].max()
        ts.append(t * math.sqrt(2 * G / a))
        zs.append(front / a)
    worst, rows = 0.0, 0
    for T, Z in ref:
        if T > ts[-1]:
            continue
        zi = float(np.interp(T, ts, zs))
        worst = max(worst, abs(zi / Z - 1))
        rows += 1
        print("# dam break T = %.2f: Z = %.3f (Martin & Moyce %.2f, %+.1f %%)" % (T, zi, Z, 100 * (zi / Z - 1)))
    report(rows >= 10 and worst < tol, "dam-break surge front within %g %% of Martin & Moyce" % (100 * tol),
           "worst %.1f %% over %d rows" % (100 * worst, rows))


def slosh(run, T1, tol, t0):
    with h5py.File(run + "/probes.h5", "r") as h:
        t = h["time"][:]
        w = h["probes/W"][:]
    sel = t >= t0
    t, w = t[sel], w[sel]
    m = w.mean()
    z = [t[i - 1] + (m - w[i - 1]) / (w[i] - w[i - 1]) * (t[i] - t[i - 1]) for i in range(1, len(w)) if w[i - 1] < m <= w[i]]
    if len(z) < 2:
        report(False, "sloshing period", "fewer than 2 up-crossings")
        return
    T = (z[-1] - z[0]) / (len(z) - 1)
    print("# sloshing: first-mode period %.4f s from %d up-crossings after t = %g s; linear theory %.4f s: %+.2f %%; amplitude %.4f m"
          % (T, len(z), t0, T1, 100 * (T / T1 - 1), (w.max() - w.min()) / 2))
    report(abs(T / T1 - 1) < tol, "first-mode sloshing period within %g %% of linear theory" % (100 * tol), "%+.2f %%" % (100 * (T / T1 - 1)))


def contained(run, x0, x1, y0, margin):
    worst, n, count0, same = 0.0, 0, None, True
    for t, x, v, p, ty, s in snaps(run):
        fl = ty == 0
        count = len(ty)
        count0 = count if count0 is None else count0
        same &= count == count0 and (ty == 3).sum() == 0
        out = np.maximum.reduce([x0 - x[fl, 0], x[fl, 0] - x1, y0 - x[fl, 1]])
        worst = max(worst, float(out.max()))
        n += 1
    if n == 0:
        report(False, "particle count constant, none escaped", "no snapshots in " + run)
        report(False, "no fluid particle leaks through a wall", "no snapshots in " + run)
        return
    report(same, "particle count constant, none escaped", "count or escapes changed")
    report(worst <= margin, "no fluid particle leaks through a wall", "%.4g m beyond the wall surface" % worst)


if __name__ == "__main__":
    mode, args = sys.argv[1], sys.argv[2:]
    if mode == "hydro":
        hydro(args[0], *map(float, args[1:]))
    elif mode == "dambreak":
        dambreak(args[0], *map(float, args[1:]))
    elif mode == "slosh":
        slosh(args[0], *map(float, args[1:]))
    elif mode == "contained":
        contained(args[0], *map(float, args[1:]))
