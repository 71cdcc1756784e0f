#!/usr/bin/python3
"""cycle_stats.py - per roll cycle statistics of a run's probes (RUNDIR/probes.h5):
for every whole roll period [k T, (k + 1) T): the largest pressure at each pressure probe, the
wave height range (max - min) at each wave probe, the deflection amplitude (max |w|) at each
displacement probe.  Usage: cycle_stats.py RUNDIR PERIOD [CYCLES]  (prints a table; exit 2 on
bad usage)."""
import sys

import h5py
import numpy


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    run, period = argv[1], float(argv[2])
    f = h5py.File(run + "/probes.h5", "r")
    t = f["time"][:]
    cols = []  # (index, name, kind 0 pressure / 1 wave / 2 displacement, values)
    for n, d in f["probes"].items():
        ty = d.attrs["type"]
        ty = ty.decode() if isinstance(ty, bytes) else str(ty)
        cols.append((int(d.attrs["index"][0]), n, ("pressure", "wave", "displacement").index(ty), d[:]))
    cols.sort(key=lambda c: c[0])
    ncyc = int(t[-1] / period + 1e-9)
    if len(argv) == 4:
        ncyc = min(ncyc, int(argv[3]))
    head = "cycle  " + "  ".join("%14s" % ("%s %s" % (n, ("Pmax Pa", "range m", "|w|max mm")[k])) for j, n, k, v in cols)
    print(head)
    for c in range(ncyc):
        sel = (t >= c * period) & (t < (c + 1) * period)
        row = []
        for j, n, k, v in cols:
            v = v[sel]
            row.append(v.max() if k == 0 else (v.max() - v.min()) if k == 1 else 1e3 * numpy.abs(v).max())
        print("%5d  " % (c + 1) + "  ".join("%14.4g" % x for x in row))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
