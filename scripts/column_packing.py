"""column_packing.py RUN [--from T] [--margin M]: how a column of water at rest settles, from a
run's particle snapshots (time.snapshot_interval > 0); for the static cases
(cases/fsi_static2d.spec, fsi_static3d.spec, hydrostatic*.spec).

Per snapshot from T on (default 0.2 s), and their mean:
  - shrink: 1 - (mean height of all fluid particles) / (its initial value): a column that
    keeps its mass on a fixed floor and packs denser by a fraction e lowers its mean height
    by e (the load on a side wall, rho g h^2 / 2 at the same mass, falls by e too);
  - the interior fluid particles' pressure (more than M spacings, default 3, from the fluid's
    initial sides in x and z; below 0.8 h, h the initial top of the water, the top lattice
    layer plus l0/2) fitted by least squares as P = G (y0 - y): G / (rho g), the gradient
    against hydrostatic, and h - y0, how far below the water's initial top the fitted
    pressure reaches 0 (in l0);
  - P/hydro: the fit against rho g (h - y) at y = h/4, h/2 and 3h/4.

With --walls, over the same snapshots (particles matched by model index to the first
snapshot, the model state):
  - per lattice layer of the fluid, its mean vertical displacement (l0);
  - per wall (the floor, the sides in x and z), how far the fluid's first lattice layer beside
    it has moved away from it (l0; < 0: towards it);
  - at the wall of largest x, the pressure of its first two particle layers (w1 at l0/2 behind
    the fluid's face, w2 at 3 l0/2) and of the fluid's first two layers before it (f1, f2),
    against rho g (h - y), per lattice height and their mean below 0.8 h, the middle 60 % of
    the width.

Needs h5py and numpy (Debian: python3-h5py).
"""
import argparse
import glob
import os
import sys

import h5py
import numpy as np


def spec_keys(path):
    sec, keys = '', {}
    for line in open(path):
        line = line.split('#')[0].strip()
        if line.startswith('['):
            sec = line.strip('[]').split()[0]
        elif '=' in line:
            k, v = line.split('=', 1)
            keys.setdefault(sec + '.' + k.strip(), v.strip())
    return keys


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('run')
    ap.add_argument('--from', dest='t0', type=float, default=0.2)
    ap.add_argument('--margin', type=float, default=3.0)
    ap.add_argument('--walls', action='store_true')
    a = ap.parse_args()
    snaps = sorted(glob.glob(os.path.join(a.run, 'snap', 'snap_*.h5')))
    if not snaps:
        sys.exit('column_packing: %s: no snapshots (run with --set time.snapshot_interval=...)' % a.run)
    keys = spec_keys(os.path.join(a.run, 'spec.txt'))
    rho, g = float(keys['fluid.density']), float(keys['fluid.gravity'])
    first = h5py.File(snaps[0], 'r')
    dim = int(first.attrs['dim'][0])
    x0 = first['position'][:][first['type'][:] == 0]
    l0 = float(np.min(np.diff(np.unique(np.round(x0[:, 0], 9)))))
    h = x0[:, 1].max() + l0 / 2
    ymean0 = x0[:, 1].mean()
    lo, hi = x0.min(axis=0) - l0 / 2 + a.margin * l0, x0.max(axis=0) + l0 / 2 - a.margin * l0
    heights = [0.25 * h, 0.5 * h, 0.75 * h]
    print('# %s: dim %d, l0 %g m, water top %.4g m' % (a.run, dim, l0, h))
    print('# t s, shrink, G/(rho g), (h - y0)/l0, P/hydro at y = ' + ' '.join('%.3g' % y for y in heights))
    rows, every = [], []  # every: all particles' positions and pressures, for --walls
    for fn in snaps:
        f = h5py.File(fn, 'r')
        t = float(f.attrs['time'][0])
        if t < a.t0:
            continue
        fl = f['type'][:] == 0
        xa, Pa = f['position'][:], f['pressure'][:]
        if a.walls:
            every.append((xa, Pa))
        x, P = xa[fl], Pa[fl]
        inner = (x[:, 0] > lo[0]) & (x[:, 0] < hi[0])
        if dim == 3:
            inner &= (x[:, 2] > lo[2]) & (x[:, 2] < hi[2])
        m = inner & (x[:, 1] < 0.8 * h)
        b, c = np.polyfit(x[m, 1], P[m], 1)  # P = b y + c = G (y0 - y)
        G, y0 = -b, -c / b
        r = [1 - x[:, 1].mean() / ymean0, G / (rho * g), (h - y0) / l0]
        r += [G * (y0 - y) / (rho * g * (h - y)) for y in heights]
        rows.append([t] + r)
        print('%.3f %.4f %.4f %.3f ' % tuple([t] + r[:3]) + ' '.join('%.4f' % v for v in r[3:]))
    if rows:
        m = np.mean(np.array(rows), axis=0)
        print('mean: shrink %.4f  G/(rho g) %.4f  (h - y0)/l0 %.3f  P/hydro ' % tuple(m[1:4]) +
              ' '.join('%.4f' % v for v in m[4:]))
    if a.walls:
        walls(first['position'][:], first['type'][:], every, dim, l0, h, rho * g)


def signed(v):
    return '%+.3f' % (v if abs(v) >= 5e-4 else 0.0)  # no '-0.000'


def walls(X0, ty, every, dim, l0, h, rg):
    """--walls: X0, ty of the first snapshot; every: (positions, pressures) of the snapshots
    from T on."""
    if not every:
        return
    D = np.mean([x for x, _ in every], axis=0) - X0
    P = np.mean([p for _, p in every], axis=0)
    fl = ty == 0
    xf = X0[fl]
    layer = np.rint((xf[:, 1] - xf[:, 1].min()) / l0).astype(int)
    print('# vertical displacement per fluid layer (l0), bottom first:')
    print(' '.join(signed(D[fl][layer == k, 1].mean() / l0) for k in range(layer.max() + 1)))
    axes = [(0, 'x'), (2, 'z')] if dim == 3 else [(0, 'x')]
    out = ['floor ' + signed(D[fl][layer == 0, 1].mean() / l0)]
    for ax, nm in axes:
        c = xf[:, ax]
        for side, sel, sgn in (('low', np.abs(c - c.min()) < 0.1 * l0, 1), ('high', np.abs(c - c.max()) < 0.1 * l0, -1)):
            out.append('%s %s %s' % (nm, side, signed(sgn * D[fl][sel, ax].mean() / l0)))
    print('# the fluid\'s first layer beside each wall, moved away from it (l0): ' + ', '.join(out))
    face = xf[:, 0].max() + l0 / 2
    zmid = np.abs(X0[:, 2] - xf[:, 2].mean()) < 0.6 * (xf[:, 2].max() - xf[:, 2].min()) / 2 + 0.1 * l0 \
        if dim == 3 else np.ones(len(ty), bool)
    heights = np.unique(np.round(xf[:, 1], 9))
    heights = heights[heights < h - l0]
    print('# pressure / rho g (h - y) at the x-high wall: mean below 0.8 h; heights ' +
          ' '.join('%.3g' % y for y in heights))
    for nm, xc, kind in (('w2', face + 1.5 * l0, ty == 1), ('w1', face + 0.5 * l0, ty == 1),
                         ('f1', face - 0.5 * l0, fl), ('f2', face - 1.5 * l0, fl)):
        m = kind & zmid & (np.abs(X0[:, 0] - xc) < 0.1 * l0)
        r = [P[m & (np.abs(X0[:, 1] - y) < 0.1 * l0)].mean() / (rg * (h - y)) for y in heights]
        low = np.mean([v for v, y in zip(r, heights) if y < 0.8 * h])
        print('%s %.3f: %s' % (nm, low, ' '.join('%.3f' % v for v in r)))


if __name__ == '__main__':
    main()
