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

And how far a column at rest is from rest: the speed of the interior fluid particles (as
above, and more than M spacings below the water's initial top and above the floor) and of the
free-surface ones, over the same snapshots (from their velocity and surface fields), and how
far the fluid particles are from their starting places at the last snapshot (model order).

With --walls, over the same snapshots:
  - per lattice layer of the fluid, its mean vertical displacement (l0), the particles matched
    by model index to the first snapshot, the model state (a Lagrangian mean: the particles
    of a static column wander by about l0 in a second, so a layer's particles mix with its
    neighbours' and only their mean displacement is read here);
  - per wall (the floor, the sides in x and z), how far the fluid's first layer beside it
    stands off it (l0; < 0: towards it): per snapshot, the mean distance from the wall's face
    of the fluid particles now within l0 of it, less l0/2;
  - at the wall of largest x (the elastic plate of the static cases), the pressure of its
    first two particle layers (w1 at l0/2 behind the fluid's face, w2 at 3 l0/2; wall
    particles do not wander) and of the fluid's first two layers before it (f1: the fluid
    particles now within l0 of the face, f2: between l0 and 2 l0; selected per snapshot by
    where they are, not where they started), against rho g (h - y): per lattice height (a
    band l0 high, each pressure reduced to the band's centre by rho g), and the mean of those
    below 0.8 h; the middle 60 % of the width.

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
    fl0 = first['type'][:] == 0
    x0 = first['position'][:][fl0]
    l0 = float(np.min(np.diff(np.unique(np.round(x0[:, 0], 9)))))
    h = x0[:, 1].max() + l0 / 2
    ymean0 = x0[:, 1].mean()
    lo, hi = x0.min(axis=0) - l0 / 2 + a.margin * l0, x0.max(axis=0) + l0 / 2 - a.margin * l0
    heights = [0.25 * h, 0.5 * h, 0.75 * h]
    print('# %s: dim %d, l0 %g m, water top %.4g m' % (a.run, dim, l0, h))
    print('# t s, shrink, G/(rho g), (h - y0)/l0, P/hydro at y = ' + ' '.join('%.3g' % y for y in heights))
    rows, every = [], []  # every: all particles' positions and pressures, for --walls
    speed, wander = [], None  # interior / surface speeds (m/s); the last snapshot's distances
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
        if 'velocity' in f:
            v = np.linalg.norm(f['velocity'][:][fl], axis=1)
            deep = inner & (x[:, 1] > lo[1]) & (x[:, 1] < h - a.margin * l0)
            sf = f['surface'][:][fl] == 1 if 'surface' in f else np.zeros(len(v), bool)
            speed.append((v[deep], v[sf]))
        wander = np.linalg.norm(xa[fl0] - x0, axis=1)  # the first snapshot's fluid, by model index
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
    if speed:
        vi = np.concatenate([d for d, _ in speed])
        vs = np.concatenate([q for _, q in speed])
        print('# at rest: interior speed rms %.1f mm/s (median %.1f), free-surface particles %s; sqrt(g l0) %.0f mm/s'
              % (1e3 * np.sqrt(np.mean(vi ** 2)), 1e3 * np.median(vi),
                 '%.1f mm/s' % (1e3 * np.sqrt(np.mean(vs ** 2))) if len(vs) else 'none', 1e3 * np.sqrt(g * l0)))
    if wander is not None:
        print('# the fluid particles\' distance from where they started, last snapshot: median %.2f l0, 90 %% %.2f l0'
              % (np.median(wander) / l0, np.percentile(wander, 90) / l0))
    if a.walls:
        walls(first['position'][:], first['type'][:], every, dim, l0, h, rho * g)


def signed(v):
    return '%+.3f' % (v if abs(v) >= 5e-4 else 0.0)  # no '-0.000'


def walls(X0, ty, every, dim, l0, h, rg):
    """--walls: X0, ty of the first snapshot; every: (positions, pressures) of the snapshots
    from T on, in model order."""
    if not every:
        return
    D = np.mean([x for x, _ in every], axis=0) - X0
    P = np.mean([p for _, p in every], axis=0)
    fl = ty == 0
    xf = X0[fl]
    layer = np.rint((xf[:, 1] - xf[:, 1].min()) / l0).astype(int)
    print('# vertical displacement per fluid layer (l0), bottom first:')
    print(' '.join(signed(D[fl][layer == k, 1].mean() / l0) for k in range(layer.max() + 1)))
    # each wall's face (the fluid's initial extent + l0/2) and the fluid's stand-off from it
    faces = [('floor', 1, xf[:, 1].min() - l0 / 2, 1)]
    for ax, nm in ([(0, 'x'), (2, 'z')] if dim == 3 else [(0, 'x')]):
        faces += [(nm + ' low', ax, xf[:, ax].min() - l0 / 2, 1), (nm + ' high', ax, xf[:, ax].max() + l0 / 2, -1)]
    out = []
    for nm, ax, face, sgn in faces:
        off = []
        for x, _ in every:
            d = sgn * (x[fl, ax] - face)  # distance into the fluid
            near = (d > -0.5 * l0) & (d < l0)
            off.append(d[near].mean() / l0 - 0.5 if near.any() else np.nan)
        out.append('%s %s' % (nm, signed(np.nanmean(off))))
    print('# the fluid\'s first layer beside each wall, its stand-off less l0/2 (l0): ' + ', '.join(out))
    face = xf[:, 0].max() + l0 / 2
    zc, zhalf = xf[:, 2].mean(), 0.6 * (xf[:, 2].max() - xf[:, 2].min()) / 2 + 0.1 * l0
    zmid = np.abs(X0[:, 2] - zc) < zhalf if dim == 3 else np.ones(len(ty), bool)
    heights = np.unique(np.round(xf[:, 1], 9))
    heights = heights[heights < h - l0]
    print('# pressure / rho g (h - y) at the x-high wall: mean below 0.8 h; heights ' +
          ' '.join('%.3g' % y for y in heights))

    def row(nm, vals):
        r = [v / (rg * (h - y)) for v, y in zip(vals, heights)]
        low = np.nanmean([v for v, y in zip(r, heights) if y < 0.8 * h])
        print('%s %.3f: %s' % (nm, low, ' '.join('%.3f' % v for v in r)))

    for nm, xc in (('w2', face + 1.5 * l0), ('w1', face + 0.5 * l0)):  # walls: by model index
        m = (ty == 1) & zmid & (np.abs(X0[:, 0] - xc) < 0.1 * l0)
        row(nm, [P[m & (np.abs(X0[:, 1] - y) < 0.1 * l0)].mean() for y in heights])
    for nm, a in (('f1', 0.0), ('f2', 1.0)):  # fluid: by where each particle is in each snapshot
        acc = [[] for _ in heights]
        for x, p in every:
            xs, ps = x[fl], p[fl]
            d = face - xs[:, 0]
            m = (d > a * l0) & (d <= (a + 1) * l0)
            if dim == 3:
                m &= np.abs(xs[:, 2] - zc) < zhalf
            for k, y in enumerate(heights):
                b = m & (np.abs(xs[:, 1] - y) <= 0.5 * l0)
                acc[k].extend(ps[b] + rg * (xs[b, 1] - y))
        row(nm, [np.mean(v) if v else np.nan for v in acc])


if __name__ == '__main__':
    main()
